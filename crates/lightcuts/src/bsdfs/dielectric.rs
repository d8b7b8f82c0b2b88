//! Mitsuba's `dielectric` (a smooth interface between two dielectrics, refracting) and
//! `thindielectric` (a thin slab: reflects or passes straight through, with interreflection
//! inside the slab summed in closed form). Both are delta-only and two-sided.

use super::fresnel::{fresnel_dielectric, reflect, refract};
use super::ior::lookup_ior;
use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;
use crate::textures::{color_param, Texture};

fn read_eta(plugin: &Plugin) -> Result<f32> {
    let int_ior = lookup_ior(plugin, "int_ior", "bk7")?;
    let ext_ior = lookup_ior(plugin, "ext_ior", "air")?;
    Ok(int_ior / ext_ior)
}

#[derive(Clone, Debug)]
pub struct Dielectric {
    /// Relative IOR int_ior / ext_ior.
    pub eta: f32,
    pub specular_reflectance: Texture,
    pub specular_transmittance: Texture,
}

impl Dielectric {
    /// `int_ior` ("bk7", 1.5046), `ext_ior` ("air"), `specular_reflectance` (1),
    /// `specular_transmittance` (1).
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<Dielectric> {
        Ok(Dielectric {
            eta: read_eta(plugin)?,
            specular_reflectance: color_param(plugin, "specular_reflectance", Rgb::ONE, diag)?,
            specular_transmittance: color_param(plugin, "specular_transmittance", Rgb::ONE, diag)?,
        })
    }

    /// Reflection with probability F, else refraction. Weights are for radiance (camera)
    /// paths as in Mitsuba: refraction scales radiance by η_ti² (solid-angle compression),
    /// so a closed glass object, entered and left, is energy neutral.
    pub fn sample_delta(&self, uv: Vec2, to_view: Vec3, u: Vec2) -> Option<(Vec3, Rgb)> {
        if to_view.z == 0.0 {
            return None;
        }
        let f = fresnel_dielectric(to_view.z, self.eta);
        if u.x <= f.r {
            Some((reflect(to_view), self.specular_reflectance.eval(uv)))
        } else {
            let wt = refract(to_view, f.cos_theta_t, f.eta_ti);
            let w = self.specular_transmittance.eval(uv) * (f.eta_ti * f.eta_ti);
            Some((wt, w))
        }
    }
}

#[derive(Clone, Debug)]
pub struct ThinDielectric {
    pub eta: f32,
    pub specular_reflectance: Texture,
    pub specular_transmittance: Texture,
}

impl ThinDielectric {
    /// Same parameters and defaults as `dielectric`.
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<ThinDielectric> {
        let d = Dielectric::from_plugin(plugin, diag)?;
        Ok(ThinDielectric {
            eta: d.eta,
            specular_reflectance: d.specular_reflectance,
            specular_transmittance: d.specular_transmittance,
        })
    }

    /// Total slab reflectance R' = R + T² R / (1 - R²), transmittance 1 - R'.
    pub fn reflectance(&self, cos_theta_i: f32) -> f32 {
        let r = fresnel_dielectric(cos_theta_i.abs(), self.eta).r;
        if r < 1.0 {
            let t = 1.0 - r;
            r + t * t * r / (1.0 - r * r)
        } else {
            r
        }
    }

    pub fn sample_delta(&self, uv: Vec2, to_view: Vec3, u: Vec2) -> Option<(Vec3, Rgb)> {
        if to_view.z == 0.0 {
            return None;
        }
        let r = self.reflectance(to_view.z);
        if u.x <= r {
            Some((reflect(to_view), self.specular_reflectance.eval(uv)))
        } else {
            Some((-to_view, self.specular_transmittance.eval(uv)))
        }
    }
}
