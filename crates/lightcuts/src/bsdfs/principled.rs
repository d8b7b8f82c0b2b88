//! Mitsuba 3's `principled` (Burley's Disney BSDF, 2012/2015): a diffuse lobe with
//! retro-reflection and the "flatness" fake subsurface, a sheen lobe, the main GGX specular
//! lobe (dielectric Fresnel blended with Schlick terms towards the base colour by `metallic`
//! and `spec_tint`), a GTR1 clearcoat and, weighted by (1 − metallic) `spec_trans`, a rough
//! glass lobe. The formulas follow Mitsuba's `principled.cpp` term by term, including where
//! they depart from Burley's notes (the clearcoat is weighted by cos θ_o only); `tests`
//! checks them against values Mitsuba 3.9.1 itself returned.
//!
//! The glass lobe is a `roughdielectric` with the main lobe's GGX and η, transmittance
//! √base_color: refraction from the front; from the back (inside) only it, reflecting and
//! refracting, each weighted by (1 − metallic) `spec_trans` (so with `spec_trans` 0 the back
//! is black, as Mitsuba's).

use std::f32::consts::FRAC_1_PI;

use super::dielectric::RoughDielectric;
use super::fresnel::fresnel_dielectric;
use super::microfacet::{MicrofacetDistribution, MicrofacetType, Roughness};
use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;
use crate::textures::{color_param, float_param, Texture};

#[derive(Clone, Debug)]
pub struct Principled {
    pub base_color: Texture,
    pub roughness: Texture,
    pub anisotropic: Texture,
    pub metallic: Texture,
    pub spec_tint: Texture,
    pub sheen: Texture,
    pub sheen_tint: Texture,
    pub flatness: Texture,
    pub clearcoat: Texture,
    pub clearcoat_gloss: Texture,
    pub spec_trans: Texture,
    /// Interior / exterior IOR (from `eta`, or from `specular` as Mitsuba maps it).
    pub eta: f32,
}

/// The parameters at one surface point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Params {
    pub base: Rgb,
    pub roughness: f32,
    pub anisotropic: f32,
    pub metallic: f32,
    pub spec_tint: f32,
    pub sheen: f32,
    pub sheen_tint: f32,
    pub flatness: f32,
    pub clearcoat: f32,
    pub clearcoat_gloss: f32,
    pub spec_trans: f32,
}

/// Schlick's weight (1 − cos)⁵, cos clamped to [0, 1].
pub(crate) fn schlick_weight(cos: f32) -> f32 {
    let m = (1.0 - cos).clamp(0.0, 1.0);
    let m2 = m * m;
    m2 * m2 * m
}

/// a + t (b − a).
fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + t * (b - a)
}

/// Burley's GTR1 (γ = 1) normal distribution of the clearcoat, D(cos θ_h), α < 1.
pub(crate) fn gtr1(alpha: f32, cos_h: f32) -> f32 {
    let a2 = alpha * alpha;
    let norm = (a2 - 1.0) / (std::f32::consts::PI * a2.ln());
    // As Mitsuba (one rounding): near the peak of a glossy coat the sum cancels to ~α².
    let d = norm / (a2 - 1.0).mul_add(cos_h * cos_h, 1.0);
    if d * cos_h > 1e-20 {
        d
    } else {
        0.0
    }
}

/// The clearcoat's roughness: `clearcoat_gloss` maps it from 0.1 down to 0.001.
pub(crate) fn clearcoat_alpha(gloss: f32) -> f32 {
    lerp(0.1, 0.001, gloss)
}

/// Smith's GGX G1 with a fixed α (0.25 for the clearcoat), zero for a back-facing microfacet.
pub(crate) fn smith_ggx1(v: Vec3, m: Vec3, alpha: f32) -> f32 {
    if v.dot(m) * v.z <= 0.0 {
        return 0.0;
    }
    let c2 = v.z * v.z;
    if c2 >= 1.0 {
        return 1.0;
    }
    let tan2 = (1.0 - c2) / c2;
    2.0 / (1.0 + (1.0 + alpha * alpha * tan2).sqrt())
}

/// Schlick's Fresnel with reflectance `r0` at normal incidence (entering a denser medium).
pub(crate) fn schlick(r0: f32, cos: f32, eta: f32) -> f32 {
    let outside = cos >= 0.0;
    let (eta_it, eta_ti) = if outside {
        (eta, 1.0 / eta)
    } else {
        (1.0 / eta, eta)
    };
    let w = if eta_it > 1.0 {
        schlick_weight(cos.abs())
    } else {
        let cos_t2 = 1.0 - (1.0 - cos * cos) * eta_ti * eta_ti;
        schlick_weight(cos_t2.max(0.0).sqrt())
    };
    lerp(w, 1.0, r0)
}

/// The base colour over its luminance (the tint of `spec_tint` and `sheen_tint`), white for
/// black.
pub(crate) fn tint(base: Rgb) -> Rgb {
    let lum = base.luminance();
    if lum > 0.0 {
        base * (1.0 / lum)
    } else {
        Rgb::ONE
    }
}

impl Principled {
    /// Mitsuba's parameters and defaults; `eta` and `specular` exclude each other.
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<Principled> {
        let f = |name: &str, default: f32| float_param(plugin, name, default, diag);
        let spec_trans = f("spec_trans", 0.0)?;
        // As Mitsuba: a glass lobe needs an interface, η ≠ 1 (specular ≠ 0).
        let glass = spec_trans.max().max_component() > 0.0;
        let eta = match (plugin.float_opt("eta")?, plugin.float_opt("specular")?) {
            (Some(_), Some(_)) => {
                return Err(plugin.error("specify either \"eta\" or \"specular\", not both"))
            }
            (Some(eta), None) if glass && eta == 1.0 => 1.001,
            (Some(eta), None) => eta,
            (None, specular) => {
                let s = match specular.unwrap_or(0.5) {
                    s if glass && s == 0.0 => 1e-3,
                    s => s,
                };
                2.0 / (1.0 - (0.08 * s).sqrt()) - 1.0
            }
        };
        if !(eta > 0.0 && eta.is_finite()) {
            return Err(plugin.error(format!("eta must be positive and finite, got {eta}")));
        }
        // Sampling rates steer Mitsuba's sampling only, not the value.
        for ignored in [
            "diffuse_reflectance_sampling_rate",
            "main_specular_sampling_rate",
            "clearcoat_sampling_rate",
        ] {
            plugin.prop(ignored);
        }
        Ok(Principled {
            base_color: color_param(plugin, "base_color", Rgb::splat(0.5), diag)?,
            roughness: f("roughness", 0.5)?,
            anisotropic: f("anisotropic", 0.0)?,
            metallic: f("metallic", 0.0)?,
            spec_tint: f("spec_tint", 0.0)?,
            sheen: f("sheen", 0.0)?,
            sheen_tint: f("sheen_tint", 0.0)?,
            flatness: f("flatness", 0.0)?,
            clearcoat: f("clearcoat", 0.0)?,
            clearcoat_gloss: f("clearcoat_gloss", 0.0)?,
            spec_trans,
            eta,
        })
    }

    pub(crate) fn params(&self, uv: Vec2) -> Params {
        Params {
            base: self.base_color.eval(uv),
            roughness: self.roughness.eval_1(uv),
            anisotropic: self.anisotropic.eval_1(uv),
            metallic: self.metallic.eval_1(uv),
            spec_tint: self.spec_tint.eval_1(uv),
            sheen: self.sheen.eval_1(uv),
            sheen_tint: self.sheen_tint.eval_1(uv),
            flatness: self.flatness.eval_1(uv),
            clearcoat: self.clearcoat.eval_1(uv),
            clearcoat_gloss: self.clearcoat_gloss.eval_1(uv),
            spec_trans: self.spec_trans.eval_1(uv),
        }
    }

    /// True where some texel has a glass lobe.
    pub fn has_transmission(&self) -> bool {
        self.spec_trans.max().max_component() > 0.0
    }

    /// The glass lobe's weight (1 − metallic) · spec_trans.
    pub(crate) fn glass_weight(p: &Params) -> f32 {
        (1.0 - p.metallic) * p.spec_trans
    }

    /// The glass lobe as a `roughdielectric` with the main lobe's GGX and η, reflectance
    /// `reflect` and transmittance √base · (its weight).
    pub(crate) fn glass(&self, p: &Params, reflect: f32) -> RoughDielectric {
        let d = Self::distribution(p);
        let w = Self::glass_weight(p);
        RoughDielectric {
            eta: self.eta,
            specular_reflectance: Texture::Constant(Rgb::splat(reflect)),
            specular_transmittance: Texture::Constant(p.base.map(|c| c.max(0.0).sqrt()) * w),
            roughness: Roughness {
                kind: MicrofacetType::Ggx,
                alpha_u: Texture::Constant(Rgb::splat(d.alpha_u)),
                alpha_v: Texture::Constant(Rgb::splat(d.alpha_v)),
                sample_visible: true,
            },
        }
    }

    /// The main specular lobe's GGX distribution (Burley's α = roughness², anisotropy
    /// stretching it along x), α ≥ 0.001 as in Mitsuba.
    pub(crate) fn distribution(p: &Params) -> MicrofacetDistribution {
        let r2 = p.roughness * p.roughness;
        let (ax, ay) = if p.anisotropic == 0.0 {
            (r2, r2)
        } else {
            let aspect2 = 1.0 - 0.9 * p.anisotropic;
            let inv = if aspect2 > 0.0 {
                1.0 / aspect2.sqrt()
            } else {
                0.0
            };
            (r2 * inv, r2 * aspect2 * inv)
        };
        MicrofacetDistribution::new(MicrofacetType::Ggx, ax.max(0.001), ay.max(0.001))
    }

    /// The main lobe's Fresnel term for to_view · h = `cos` (front side, outside).
    pub(crate) fn fresnel(&self, p: &Params, cos: f32) -> Rgb {
        let f = fresnel_dielectric(cos, self.eta);
        let w = if f.eta_it > 1.0 {
            schlick_weight(cos.abs())
        } else {
            schlick_weight(f.cos_theta_t.abs())
        };
        self.fresnel_from(p, f.r, w)
    }

    /// The main lobe's Fresnel term from its dielectric reflectance `f_dielectric` and the
    /// Schlick weight `w`: the dielectric part weighted by (1 − metallic)(1 − spec_tint),
    /// plus a Schlick term from R0 = metallic · base + (1 − metallic) spec_tint · tint · r0(η)
    /// to the full weight. Nondecreasing in `f_dielectric`, linear in `w` (the bound's use).
    pub(crate) fn fresnel_from(&self, p: &Params, f_dielectric: f32, w: f32) -> Rgb {
        let one_m = 1.0 - p.metallic;
        let front = one_m * (1.0 - p.spec_tint) * f_dielectric;
        let t = one_m * p.spec_tint;
        let r0 = ((self.eta - 1.0) / (self.eta + 1.0)).powi(2);
        let weight = p.metallic + t;
        let c = tint(p.base);
        Rgb(std::array::from_fn(|i| {
            let r0_i = p.metallic * p.base.0[i] + c.0[i] * t * r0;
            front + lerp(r0_i, weight, w)
        }))
    }

    /// f · cos θ_light (Mitsuba's `eval`).
    pub fn eval(&self, uv: Vec2, to_view: Vec3, to_light: Vec3) -> Rgb {
        let (wi, wo) = (to_view, to_light);
        if wi.z == 0.0 || wo.z == 0.0 {
            return Rgb::ZERO;
        }
        let p = self.params(uv);
        let glass = Self::glass_weight(&p);
        if wi.z < 0.0 || wo.z < 0.0 {
            // Inside: the glass lobe alone, reflecting by its weight; from the front towards
            // the back: its refraction.
            if glass == 0.0 {
                return Rgb::ZERO;
            }
            let reflect = if wi.z < 0.0 { glass } else { 0.0 };
            return self.glass(&p, reflect).eval(uv, wi, wo);
        }
        self.eval_front(&p, wi, wo)
    }

    /// The lobes above the surface, both directions up.
    fn eval_front(&self, p: &Params, wi: Vec3, wo: Vec3) -> Rgb {
        let p = *p;
        let Some(wh) = (wi + wo).try_normalize() else {
            return Rgb::ZERO;
        };
        let mut value = Rgb::ZERO;
        // Main specular reflection.
        let dist = Self::distribution(&p);
        let d = dist.d(wh);
        if d > 0.0 {
            value += self.fresnel(&p, wi.dot(wh)) * (d * dist.g(wi, wo, wh) / (4.0 * wi.z));
        }
        // Clearcoat: GTR1, Schlick with r0 0.04, Smith G with α 0.25.
        if p.clearcoat > 0.0 {
            let f_cc = schlick(0.04, wi.dot(wh), self.eta);
            let d_cc = gtr1(clearcoat_alpha(p.clearcoat_gloss), wh.z);
            let g_cc = smith_ggx1(wi, wh, 0.25) * smith_ggx1(wo, wh, 0.25);
            value += Rgb::splat(p.clearcoat * 0.25 * f_cc * d_cc * g_cc * wo.z);
        }
        let one_m = 1.0 - p.metallic;
        // The diffuse lobe's weight: what the metal and the glass lobes leave.
        let brdf = one_m * (1.0 - p.spec_trans);
        if one_m > 0.0 {
            let (f_o, f_i) = (schlick_weight(wo.z), schlick_weight(wi.z));
            let f_diff = (1.0 - 0.5 * f_i) * (1.0 - 0.5 * f_o);
            let cos_d = wh.dot(wo);
            let rr = 2.0 * p.roughness * cos_d * cos_d;
            let f_retro = rr * (f_o + f_i + f_o * f_i * (rr - 1.0));
            let mut lobe = f_diff + f_retro;
            if p.flatness != 0.0 {
                // Hanrahan–Krueger-like fake subsurface, flattening the retro-reflection.
                let fss90 = 0.5 * rr;
                let fss = lerp(1.0, fss90, f_o) * lerp(1.0, fss90, f_i);
                let f_ss = 1.25 * (fss * (1.0 / (wo.z + wi.z) - 0.5) + 0.5);
                lobe = lerp(lobe, f_ss, p.flatness);
            }
            value += p.base * (brdf * wo.z * FRAC_1_PI * lobe);
            if p.sheen > 0.0 {
                let f_d = schlick_weight(cos_d.abs());
                let c = tint(p.base);
                let sheen = Rgb(std::array::from_fn(|i| lerp(1.0, c.0[i], p.sheen_tint)));
                value += sheen * (p.sheen * one_m * f_d * wo.z);
            }
        }
        value
    }

    /// The diffuse lobe's albedo (1 − metallic)(1 − spec_trans) · base, for indirect-light
    /// VPLs (Burley's retro-reflection and sheen are left out).
    pub fn diffuse_reflectance(&self, uv: Vec2) -> Rgb {
        let p = self.params(uv);
        p.base * ((1.0 - p.metallic) * (1.0 - p.spec_trans)).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_description::Value;
    use crate::textures::test_util::{plugin, with};

    /// A `principled` plugin from one parameter set of the Mitsuba table.
    fn from_params(params: &serde_json::Map<String, serde_json::Value>) -> Principled {
        let mut p = plugin("bsdf", "principled");
        for (name, v) in params {
            p = match v {
                serde_json::Value::Array(c) => {
                    let c: Vec<f32> = c.iter().map(|x| x.as_f64().unwrap() as f32).collect();
                    with(p, name, Value::Rgb(Rgb::new(c[0], c[1], c[2])))
                }
                x => with(p, name, Value::Float(x.as_f64().unwrap())),
            };
        }
        Principled::from_plugin(&p, &Diagnostics::new(true)).unwrap()
    }

    fn vec3(v: &serde_json::Value) -> Vec3 {
        let a: Vec<f32> = v
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap() as f32)
            .collect();
        Vec3::new(a[0], a[1], a[2])
    }

    /// Our eval against what Mitsuba 3.9.1's own `principled` returned
    /// (`scripts/principled_eval_mitsuba.py`): 160 random parameter sets (each lobe present
    /// in about half), 4 direction pairs each, a quarter near the mirror direction; with a glass
    /// lobe also from inside and through the surface.
    #[test]
    fn eval_matches_mitsubas_principled() {
        let table: serde_json::Value =
            serde_json::from_str(include_str!("principled_mitsuba.json")).unwrap();
        let mut worst = 0.0f32;
        let mut n = 0;
        for case in table["cases"].as_array().unwrap() {
            let b = from_params(case["params"].as_object().unwrap());
            for e in case["evals"].as_array().unwrap() {
                let (wi, wo, want) = (vec3(&e[0]), vec3(&e[1]), vec3(&e[2]));
                // Mitsuba's value is f32 too: where 1 ulp of a direction moves it (a sharp
                // peak), allow twice that spread.
                let tol = 2e-3 + 2.0 * e[3].as_f64().unwrap() as f32;
                let got = b.eval(Vec2::new(0.5, 0.5), wi, wo);
                for i in 0..3 {
                    let (g, w) = (got.0[i], want[i]);
                    let err = (g - w).abs() / w.abs().max(1e-3);
                    assert!(
                        err < tol,
                        "{:?} wi {wi} wo {wo}: channel {i} ours {g}, Mitsuba {w}",
                        case["params"]
                    );
                    worst = worst.max(err);
                }
                n += 1;
            }
        }
        assert_eq!(n, 640);
        eprintln!("principled vs Mitsuba: {n} evaluations, worst relative error {worst:e}");
    }

    #[test]
    fn eta_and_specular_exclude_each_other() {
        let p = with(
            with(plugin("bsdf", "principled"), "eta", Value::Float(1.5)),
            "specular",
            Value::Float(0.5),
        );
        let e = Principled::from_plugin(&p, &Diagnostics::new(false)).unwrap_err();
        assert!(
            e.to_string().contains("either \"eta\" or \"specular\""),
            "{e}"
        );
    }

    /// Without the glass lobe, one-sided: nothing from below or towards below.
    #[test]
    fn black_from_the_back_without_spec_trans() {
        let b = from_params(&serde_json::Map::new());
        let (up, down) = (Vec3::new(0.3, 0.0, 0.95), Vec3::new(0.3, 0.0, -0.95));
        assert!(b.eval(Vec2::ZERO, up, up).max_component() > 0.0);
        assert!(b.eval(Vec2::ZERO, down, up).is_black());
        assert!(b.eval(Vec2::ZERO, up, down).is_black());
    }
}
