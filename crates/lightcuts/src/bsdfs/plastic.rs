//! Mitsuba's `plastic` and `roughplastic`: a diffuse base under a dielectric coating
//! (smooth, or a Beckmann/GGX microfacet interface), with internal scattering between the
//! two accounted for in closed form (Mitsuba's model, after Weidlich & Wilkie 2007).

use std::f32::consts::FRAC_1_PI;

use super::fresnel::{fresnel_dielectric, fresnel_diffuse_reflectance, reflect, reflect_about};
use super::ior::lookup_ior;
use super::microfacet::{MicrofacetDistribution, MicrofacetType};
use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;
use crate::textures::{color_param, Texture};

fn mean_value(t: &Texture) -> f32 {
    t.mean().sum() / 3.0
}

fn read_eta(plugin: &Plugin) -> Result<f32> {
    let int_ior = lookup_ior(plugin, "int_ior", "polypropylene")?;
    let ext_ior = lookup_ior(plugin, "ext_ior", "air")?;
    if int_ior == ext_ior {
        return Err(plugin.error("int_ior and ext_ior must differ"));
    }
    Ok(int_ior / ext_ior)
}

/// The diffuse base seen through the coating, before the transmission factors:
/// ρ / (1 - F_int) (or ρ / (1 - ρ F_int) when `nonlinear`) / η², per unit projected solid
/// angle over π.
fn coated_diffuse(rho: Rgb, fdr_int: f32, nonlinear: bool, inv_eta2: f32) -> Rgb {
    let denom = if nonlinear {
        Rgb::ONE - rho * fdr_int
    } else {
        Rgb::splat(1.0 - fdr_int)
    };
    Rgb(std::array::from_fn(|i| rho.0[i] / denom.0[i])) * (inv_eta2 * FRAC_1_PI)
}

/// Smooth `plastic`: a delta specular coat over a diffuse base.
#[derive(Clone, Debug)]
pub struct Plastic {
    pub diffuse_reflectance: Texture,
    /// `None` when absent: Mitsuba then skips the factor (value 1).
    pub specular_reflectance: Option<Texture>,
    pub eta: f32,
    pub nonlinear: bool,
    fdr_int: f32,
    specular_sampling_weight: f32,
}

impl Plastic {
    /// `diffuse_reflectance` (0.5), `specular_reflectance` (1), `int_ior`
    /// ("polypropylene", 1.49), `ext_ior` ("air"), `nonlinear` (false).
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<Plastic> {
        let eta = read_eta(plugin)?;
        let diffuse_reflectance =
            color_param(plugin, "diffuse_reflectance", Rgb::splat(0.5), diag)?;
        let specular_reflectance = if plugin.has("specular_reflectance") {
            Some(color_param(plugin, "specular_reflectance", Rgb::ONE, diag)?)
        } else {
            None
        };
        let nonlinear = plugin.bool("nonlinear", false)?;
        Ok(Plastic::new(
            diffuse_reflectance,
            specular_reflectance,
            eta,
            nonlinear,
        ))
    }

    pub fn new(
        diffuse_reflectance: Texture,
        specular_reflectance: Option<Texture>,
        eta: f32,
        nonlinear: bool,
    ) -> Plastic {
        let d_mean = mean_value(&diffuse_reflectance);
        let s_mean = specular_reflectance.as_ref().map_or(1.0, mean_value);
        let total = d_mean + s_mean;
        Plastic {
            diffuse_reflectance,
            specular_reflectance,
            eta,
            nonlinear,
            fdr_int: fresnel_diffuse_reflectance(1.0 / eta),
            specular_sampling_weight: if total > 0.0 { s_mean / total } else { 0.5 },
        }
    }

    pub fn eval(&self, uv: Vec2, to_view: Vec3, to_light: Vec3) -> Rgb {
        let (ci, co) = (to_view.z, to_light.z);
        if ci <= 0.0 || co <= 0.0 {
            return Rgb::ZERO;
        }
        let f_i = fresnel_dielectric(ci, self.eta).r;
        let f_o = fresnel_dielectric(co, self.eta).r;
        let rho = self.diffuse_reflectance.eval(uv);
        let inv_eta2 = 1.0 / (self.eta * self.eta);
        coated_diffuse(rho, self.fdr_int, self.nonlinear, inv_eta2)
            * (co * (1.0 - f_i) * (1.0 - f_o))
    }

    /// The coat's mirror reflection, chosen with Mitsuba's probability (Fresnel times the
    /// specular sampling weight, against the diffuse base).
    pub fn sample_delta(&self, uv: Vec2, to_view: Vec3, u: Vec2) -> Option<(Vec3, Rgb)> {
        let ci = to_view.z;
        if ci <= 0.0 {
            return None;
        }
        let f_i = fresnel_dielectric(ci, self.eta).r;
        let ps = f_i * self.specular_sampling_weight;
        let pd = (1.0 - f_i) * (1.0 - self.specular_sampling_weight);
        let prob = if ps + pd > 0.0 { ps / (ps + pd) } else { 0.0 };
        if u.x >= prob || prob <= 0.0 {
            return None;
        }
        let spec = self
            .specular_reflectance
            .as_ref()
            .map_or(Rgb::ONE, |t| t.eval(uv));
        Some((reflect(to_view), spec * (f_i / prob)))
    }

    pub fn diffuse_reflectance(&self, uv: Vec2) -> Rgb {
        self.diffuse_reflectance.eval(uv)
    }
}

/// Resolution of the precomputed transmittance table, as Mitsuba's.
const TRANSMITTANCE_RES: usize = 64;
/// Per-angle quadrature: SAMPLES² stratified microfacet normals.
const SAMPLES: usize = 24;

/// `roughplastic`: an isotropic microfacet coat over a diffuse base.
///
/// Mitsuba precomputes, at load, the rough coat's external transmittance 1 - R(cos θ) at 64
/// angles and its cosine-weighted internal reflectance. Mitsuba integrates R with a
/// Gauss-Legendre rule; here R(cos θ) = ∫ F D G / (4 cos θ) dω is integrated by importance
/// sampling D(m) cos θ_m on a fixed stratified grid (deterministic, unbiased in the limit,
/// accurate to well under 1% for every alpha since the sampling follows the lobe). The
/// internal reflectance is the same table's cosine-weighted mean for 1/η, as Mitsuba.
#[derive(Clone, Debug)]
pub struct RoughPlastic {
    pub diffuse_reflectance: Texture,
    pub specular_reflectance: Texture,
    pub distribution: MicrofacetDistribution,
    pub eta: f32,
    pub nonlinear: bool,
    external_transmittance: Vec<f32>,
    internal_reflectance: f32,
}

impl RoughPlastic {
    /// `distribution` ("beckmann"), `alpha` (0.1, a float: Mitsuba allows no texture and no
    /// anisotropy here), `diffuse_reflectance` (0.5), `specular_reflectance` (1),
    /// `int_ior` (1.49), `ext_ior` ("air"), `nonlinear` (false), `sample_visible` (sampling
    /// only).
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<RoughPlastic> {
        if plugin.has("alpha_u") || plugin.has("alpha_v") {
            return Err(plugin.error(
                "roughplastic does not support anisotropic roughness (alpha_u/alpha_v), as in Mitsuba",
            ));
        }
        let kind = MicrofacetType::from_plugin(plugin)?;
        let alpha = plugin.float("alpha", 0.1)?;
        if !(alpha >= 0.0 && alpha.is_finite()) {
            return Err(plugin.error(format!("\"alpha\" must be ≥ 0, found {alpha}")));
        }
        let _ = plugin.bool("sample_visible", true)?;
        let eta = read_eta(plugin)?;
        Ok(RoughPlastic::new(
            color_param(plugin, "diffuse_reflectance", Rgb::splat(0.5), diag)?,
            color_param(plugin, "specular_reflectance", Rgb::ONE, diag)?,
            MicrofacetDistribution::isotropic(kind, alpha),
            eta,
            plugin.bool("nonlinear", false)?,
        ))
    }

    pub fn new(
        diffuse_reflectance: Texture,
        specular_reflectance: Texture,
        distribution: MicrofacetDistribution,
        eta: f32,
        nonlinear: bool,
    ) -> RoughPlastic {
        let mus: Vec<f32> = (0..TRANSMITTANCE_RES)
            .map(|i| (i as f32 / (TRANSMITTANCE_RES - 1) as f32).max(1e-6))
            .collect();
        let external_transmittance = mus
            .iter()
            .map(|&mu| 1.0 - rough_reflectance(&distribution, mu, eta))
            .collect();
        let internal_reflectance = 2.0
            * mus
                .iter()
                .map(|&mu| rough_reflectance(&distribution, mu, 1.0 / eta) * mu)
                .sum::<f32>()
            / TRANSMITTANCE_RES as f32;
        RoughPlastic {
            diffuse_reflectance,
            specular_reflectance,
            distribution,
            eta,
            nonlinear,
            external_transmittance,
            internal_reflectance,
        }
    }

    fn transmittance(&self, cos: f32) -> f32 {
        let x = cos.clamp(0.0, 1.0) * (TRANSMITTANCE_RES - 1) as f32;
        let i = (x as usize).min(TRANSMITTANCE_RES - 2);
        let w1 = x - i as f32;
        let t = &self.external_transmittance;
        (1.0 - w1) * t[i] + w1 * t[i + 1]
    }

    pub fn eval(&self, uv: Vec2, to_view: Vec3, to_light: Vec3) -> Rgb {
        let (ci, co) = (to_view.z, to_light.z);
        if ci <= 0.0 || co <= 0.0 {
            return Rgb::ZERO;
        }
        let spec = self.eval_specular(uv, to_view, to_light);
        let rho = self.diffuse_reflectance.eval(uv);
        let inv_eta2 = 1.0 / (self.eta * self.eta);
        let diff = coated_diffuse(rho, self.internal_reflectance, self.nonlinear, inv_eta2)
            * (co * self.transmittance(ci) * self.transmittance(co));
        spec + diff
    }

    pub fn diffuse_reflectance(&self, uv: Vec2) -> Rgb {
        self.diffuse_reflectance.eval(uv)
    }
    /// The coat's reflection lobe alone (the first term of [`eval`](Self::eval)).
    pub fn eval_specular(&self, uv: Vec2, to_view: Vec3, to_light: Vec3) -> Rgb {
        let (ci, co) = (to_view.z, to_light.z);
        if ci <= 0.0 || co <= 0.0 {
            return Rgb::ZERO;
        }
        let d = &self.distribution;
        let h = (to_view + to_light).normalize();
        let f = fresnel_dielectric(to_view.dot(h), self.eta).r;
        self.specular_reflectance.eval(uv) * (f * d.d(h) * d.g(to_view, to_light, h) / (4.0 * ci))
    }
}

/// Directional albedo of a rough dielectric interface's reflection lobe,
/// ∫ F(wi·m) D(m) G(wi, wo, m) / (4 cos θ_i) dω_o, for wi at cosine `mu` (see
/// [`RoughPlastic`] for the quadrature).
pub fn rough_reflectance(d: &MicrofacetDistribution, mu: f32, eta: f32) -> f32 {
    let wi = Vec3::new((1.0 - mu * mu).max(0.0).sqrt(), 0.0, mu);
    let mut sum = 0.0f64;
    for a in 0..SAMPLES {
        for b in 0..SAMPLES {
            let u = Vec2::new(
                (a as f32 + 0.5) / SAMPLES as f32,
                (b as f32 + 0.5) / SAMPLES as f32,
            );
            let m = d.sample(u);
            let wi_m = wi.dot(m);
            if wi_m <= 0.0 {
                continue;
            }
            let wo = reflect_about(wi, m);
            if wo.z <= 0.0 {
                continue;
            }
            // value dω_o / (D cos θ_m dω_m), with dω_o = 4 (wo·m) dω_m and wo·m = wi·m.
            let f = fresnel_dielectric(wi_m, eta).r;
            sum += (f * d.g(wi, wo, m) * wi_m / (mu * m.z)) as f64;
        }
    }
    ((sum / (SAMPLES * SAMPLES) as f64) as f32).clamp(0.0, 1.0)
}
