//! Mitsuba's `diffuse`: the ideal Lambertian reflector, one-sided.

use std::f32::consts::FRAC_1_PI;

use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;
use crate::textures::{color_param, Texture};

#[derive(Clone, Debug)]
pub struct Diffuse {
    pub reflectance: Texture,
}

impl Diffuse {
    /// `reflectance` (colour or texture, default 0.5).
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<Diffuse> {
        Ok(Diffuse {
            reflectance: color_param(plugin, "reflectance", Rgb::splat(0.5), diag)?,
        })
    }

    pub fn eval(&self, uv: Vec2, to_view: Vec3, to_light: Vec3) -> Rgb {
        if to_view.z <= 0.0 || to_light.z <= 0.0 {
            return Rgb::ZERO;
        }
        self.reflectance.eval(uv) * (FRAC_1_PI * to_light.z)
    }

    pub fn diffuse_reflectance(&self, uv: Vec2) -> Rgb {
        self.reflectance.eval(uv)
    }
}
