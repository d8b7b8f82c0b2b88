//! Mitsuba's `conductor` (smooth mirror) and `roughconductor` (Beckmann/GGX microfacets),
//! with the conductor Fresnel term of a complex IOR eta + i k. Both are one-sided.

use super::fresnel::{fresnel_conductor, reflect};
use super::ior::{conductor_ior, CONDUCTOR_IORS};
use super::microfacet::Roughness;
use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;
use crate::textures::{color_param, Texture};

/// Complex IOR as Mitsuba reads it: `material` (default "none": a perfect mirror, eta 0,
/// k 1), or `eta` and `k` (colours or textures), not both.
#[derive(Clone, Debug)]
pub struct ConductorIor {
    pub eta: Texture,
    pub k: Texture,
}

impl ConductorIor {
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<ConductorIor> {
        let material = plugin.string_opt("material")?.unwrap_or("none").to_string();
        if plugin.has("eta") || plugin.has("k") || material == "none" {
            if material != "none" {
                return Err(plugin.error("give either \"material\" or \"eta\"/\"k\", not both"));
            }
            return Ok(ConductorIor {
                eta: color_param(plugin, "eta", Rgb::ZERO, diag)?,
                k: color_param(plugin, "k", Rgb::ONE, diag)?,
            });
        }
        let (eta, k) = conductor_ior(&material).ok_or_else(|| {
            let names: Vec<&str> = CONDUCTOR_IORS.iter().map(|(n, _, _)| *n).collect();
            plugin.error(format!(
                "conductor material \"{material}\" has no RGB data here (known: none, {}); give \"eta\" and \"k\" instead",
                names.join(", ")
            ))
        })?;
        Ok(ConductorIor {
            eta: Texture::Constant(eta),
            k: Texture::Constant(k),
        })
    }

    pub fn fresnel(&self, uv: Vec2, cos_theta_i: f32) -> Rgb {
        fresnel_conductor(cos_theta_i, self.eta.eval(uv), self.k.eval(uv))
    }
}

/// Smooth `conductor`: a delta mirror.
#[derive(Clone, Debug)]
pub struct Conductor {
    pub ior: ConductorIor,
    pub specular_reflectance: Texture,
}

impl Conductor {
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<Conductor> {
        Ok(Conductor {
            ior: ConductorIor::from_plugin(plugin, diag)?,
            specular_reflectance: color_param(plugin, "specular_reflectance", Rgb::ONE, diag)?,
        })
    }

    pub fn sample_delta(&self, uv: Vec2, to_view: Vec3) -> Option<(Vec3, Rgb)> {
        let ci = to_view.z;
        if ci <= 0.0 {
            return None;
        }
        let w = self.specular_reflectance.eval(uv) * self.ior.fresnel(uv, ci);
        Some((reflect(to_view), w))
    }
}

/// `roughconductor`: `distribution` ("beckmann"), `alpha` or `alpha_u`/`alpha_v` (0.1,
/// textures allowed), plus the [`ConductorIor`] and `specular_reflectance` of `conductor`.
#[derive(Clone, Debug)]
pub struct RoughConductor {
    pub ior: ConductorIor,
    pub specular_reflectance: Texture,
    pub roughness: Roughness,
}

impl RoughConductor {
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<RoughConductor> {
        Ok(RoughConductor {
            ior: ConductorIor::from_plugin(plugin, diag)?,
            specular_reflectance: color_param(plugin, "specular_reflectance", Rgb::ONE, diag)?,
            roughness: Roughness::from_plugin(plugin, diag)?,
        })
    }

    pub fn eval(&self, uv: Vec2, to_view: Vec3, to_light: Vec3) -> Rgb {
        let (ci, co) = (to_view.z, to_light.z);
        if ci <= 0.0 || co <= 0.0 {
            return Rgb::ZERO;
        }
        let h = (to_view + to_light).normalize();
        let d = self.roughness.at(uv);
        let dg = d.d(h) * d.g(to_view, to_light, h);
        if dg == 0.0 {
            return Rgb::ZERO;
        }
        let f = self.ior.fresnel(uv, to_view.dot(h));
        self.specular_reflectance.eval(uv) * f * (dg / (4.0 * ci))
    }
}
