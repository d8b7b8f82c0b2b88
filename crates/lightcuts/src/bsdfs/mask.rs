//! Mitsuba's `mask`: a nested BSDF made partly transparent by an `opacity` (float or
//! texture, default 0.5), as for cut-out leaves.
//!
//! As in Mitsuba, the nested BSDF's value is scaled by the opacity α; the remaining 1 - α is
//! a "null" lobe that lets light pass straight through, which integrators handle with
//! [`Bsdf::opacity`](super::Bsdf::opacity) (they must not scale `eval` by α again).

use super::Bsdf;
use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;
use crate::textures::{float_param, Texture};

#[derive(Clone, Debug)]
pub struct Mask {
    pub opacity: Texture,
    pub nested: Bsdf,
}

impl Mask {
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<Mask> {
        let nested: Vec<_> = plugin.children_tagged("bsdf").collect();
        if nested.len() != 1 {
            return Err(plugin.error(format!(
                "needs exactly one nested <bsdf>, found {}",
                nested.len()
            )));
        }
        Ok(Mask {
            opacity: float_param(plugin, "opacity", 0.5, diag)?,
            nested: super::from_plugin(&nested[0].plugin, diag)?,
        })
    }

    /// This mask's own α, clamped to [0, 1].
    fn alpha(&self, uv: Vec2) -> f32 {
        self.opacity.eval_1(uv).clamp(0.0, 1.0)
    }

    /// Total opacity, including that of a nested mask.
    pub fn opacity(&self, uv: Vec2) -> f32 {
        self.alpha(uv) * self.nested.opacity(uv)
    }

    pub fn eval(&self, uv: Vec2, to_view: Vec3, to_light: Vec3) -> Rgb {
        self.nested.eval(uv, to_view, to_light) * self.alpha(uv)
    }

    pub fn sample_delta(&self, uv: Vec2, to_view: Vec3, u: Vec2) -> Option<(Vec3, Rgb)> {
        let a = self.alpha(uv);
        self.nested
            .sample_delta(uv, to_view, u)
            .map(|(d, w)| (d, w * a))
    }

    pub fn diffuse_reflectance(&self, uv: Vec2) -> Rgb {
        self.nested.diffuse_reflectance(uv) * self.alpha(uv)
    }
}
