//! Mitsuba's `dielectric` (a smooth interface between two dielectrics, refracting) and
//! `thindielectric` (a thin slab: reflects or passes straight through, with interreflection
//! inside the slab summed in closed form), both delta-only and two-sided, and
//! `roughdielectric`, their microfacet counterpart.

use super::fresnel::{fresnel_dielectric, reflect, refract};
use super::ior::lookup_ior;
use super::microfacet::Roughness;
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

/// `roughdielectric`: a microfacet interface between two dielectrics (Walter et al. 2007),
/// reflecting and refracting, as Mitsuba: `distribution` ("beckmann"), `alpha` or
/// `alpha_u`/`alpha_v` (0.1), `int_ior` ("bk7"), `ext_ior` ("air"),
/// `specular_reflectance`, `specular_transmittance` (1). Two-sided; `eval` with `to_light`
/// on the other side is the transmission lobe, scaled for radiance like [`Dielectric`].
#[derive(Clone, Debug)]
pub struct RoughDielectric {
    pub eta: f32,
    pub specular_reflectance: Texture,
    pub specular_transmittance: Texture,
    pub roughness: Roughness,
}

impl RoughDielectric {
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<RoughDielectric> {
        let d = Dielectric::from_plugin(plugin, diag)?;
        if d.eta == 1.0 {
            return Err(plugin.error("int_ior and ext_ior must differ"));
        }
        Ok(RoughDielectric {
            eta: d.eta,
            specular_reflectance: d.specular_reflectance,
            specular_transmittance: d.specular_transmittance,
            roughness: Roughness::from_plugin(plugin, diag)?,
        })
    }

    pub fn eval(&self, uv: Vec2, to_view: Vec3, to_light: Vec3) -> Rgb {
        let (ci, co) = (to_view.z, to_light.z);
        if ci == 0.0 || co == 0.0 {
            return Rgb::ZERO;
        }
        let reflection = ci * co > 0.0;
        // Relative IOR across the interface as seen from the viewer's side.
        let (eta, inv_eta) = if ci > 0.0 {
            (self.eta, 1.0 / self.eta)
        } else {
            (1.0 / self.eta, self.eta)
        };
        // Generalised half vector, oriented into the upper hemisphere.
        let m = (to_view + to_light * if reflection { 1.0 } else { eta }).normalize();
        let m = if m.z < 0.0 { -m } else { m };
        let (i_m, o_m) = (to_view.dot(m), to_light.dot(m));
        // Each direction must see the front of the microfacet from its own side.
        if !(i_m * ci > 0.0 && o_m * co > 0.0) {
            return Rgb::ZERO;
        }
        let d = self.roughness.at(uv);
        let dg = d.d(m) * d.g(to_view, to_light, m);
        if dg == 0.0 || !dg.is_finite() {
            return Rgb::ZERO;
        }
        let f = fresnel_dielectric(i_m, self.eta).r;
        if reflection {
            self.specular_reflectance.eval(uv) * (f * dg / (4.0 * ci.abs()))
        } else {
            let denom = i_m + eta * o_m;
            // Radiance is compressed by (1/η)² on entering, as Mitsuba's radiance mode.
            let scale = inv_eta * inv_eta;
            let v = (1.0 - f) * (dg * eta * eta * i_m * o_m * scale / (ci * denom * denom)).abs();
            self.specular_transmittance.eval(uv) * v
        }
    }
}
