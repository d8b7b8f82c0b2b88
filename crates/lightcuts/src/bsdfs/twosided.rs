//! Mitsuba's `twosided`: makes a one-sided reflective BSDF visible from both sides by
//! mirroring both directions into the upper hemisphere when the viewer is below, using a
//! second nested BSDF for the back side when one is given.

use super::Bsdf;
use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;

#[derive(Clone, Debug)]
pub struct TwoSided {
    pub front: Bsdf,
    pub back: Bsdf,
}

fn flip(v: Vec3) -> Vec3 {
    Vec3::new(v.x, v.y, -v.z)
}

impl TwoSided {
    /// One or two nested `<bsdf>`s (front, then back). As Mitsuba, transmissive BSDFs
    /// cannot be nested.
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<TwoSided> {
        let nested: Vec<_> = plugin.children_tagged("bsdf").collect();
        if nested.is_empty() || nested.len() > 2 {
            return Err(plugin.error(format!(
                "needs one or two nested <bsdf> elements, found {}",
                nested.len()
            )));
        }
        let mut sides = Vec::new();
        for child in &nested {
            let b = super::from_plugin(&child.plugin, diag)?;
            if b.has_transmission() {
                return Err(plugin.error(format!(
                    "only BSDFs without transmission can be nested, found {}",
                    child.plugin.describe()
                )));
            }
            sides.push(b);
        }
        let front = sides.remove(0);
        let back = sides.pop().unwrap_or_else(|| front.clone());
        Ok(TwoSided { front, back })
    }

    pub fn eval(&self, uv: Vec2, to_view: Vec3, to_light: Vec3) -> Rgb {
        if to_view.z > 0.0 {
            self.front.eval(uv, to_view, to_light)
        } else if to_view.z < 0.0 {
            self.back.eval(uv, flip(to_view), flip(to_light))
        } else {
            Rgb::ZERO
        }
    }

    pub fn sample_delta(&self, uv: Vec2, to_view: Vec3, u: Vec2) -> Option<(Vec3, Rgb)> {
        if to_view.z > 0.0 {
            self.front.sample_delta(uv, to_view, u)
        } else if to_view.z < 0.0 {
            self.back
                .sample_delta(uv, flip(to_view), u)
                .map(|(d, w)| (flip(d), w))
        } else {
            None
        }
    }

    pub fn opacity(&self, uv: Vec2) -> f32 {
        self.front.opacity(uv)
    }

    /// The front side's: VPLs are placed on lit surfaces without knowing the side.
    pub fn diffuse_reflectance(&self, uv: Vec2) -> Rgb {
        self.front.diffuse_reflectance(uv)
    }
}
