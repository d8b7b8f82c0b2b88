//! Microfacet distributions as Mitsuba 3's `microfacet.h`: Beckmann and GGX normal
//! distributions D, isotropic or anisotropic (alpha_u along local x, alpha_v along y), with
//! the uncorrelated Smith shadowing-masking G = G1(wi) G1(wo).

use std::f32::consts::PI;

use crate::error::{Diagnostics, Result};
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;
use crate::textures::{float_param, Texture};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MicrofacetType {
    Beckmann,
    Ggx,
}

impl MicrofacetType {
    /// Mitsuba's `distribution` property; default `beckmann`.
    pub fn from_plugin(plugin: &Plugin) -> Result<Self> {
        match plugin.string_opt("distribution")?.unwrap_or("beckmann") {
            "beckmann" => Ok(MicrofacetType::Beckmann),
            "ggx" => Ok(MicrofacetType::Ggx),
            other => Err(plugin.error(format!(
                "invalid distribution \"{other}\" (expected \"beckmann\" or \"ggx\")"
            ))),
        }
    }
}

/// Mitsuba clamps roughness from below so that D stays finite.
const MIN_ALPHA: f32 = 1e-4;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MicrofacetDistribution {
    pub kind: MicrofacetType,
    pub alpha_u: f32,
    pub alpha_v: f32,
}

impl MicrofacetDistribution {
    pub fn new(kind: MicrofacetType, alpha_u: f32, alpha_v: f32) -> Self {
        MicrofacetDistribution {
            kind,
            alpha_u: alpha_u.max(MIN_ALPHA),
            alpha_v: alpha_v.max(MIN_ALPHA),
        }
    }

    pub fn isotropic(kind: MicrofacetType, alpha: f32) -> Self {
        Self::new(kind, alpha, alpha)
    }

    /// Normal distribution D(m), per unit solid angle of microfacet normals; zero below
    /// the surface. ∫ D(m) cos θ_m dω_m = 1.
    pub fn d(&self, m: Vec3) -> f32 {
        let cos = m.z;
        if cos <= 0.0 {
            return 0.0;
        }
        let (au, av) = (self.alpha_u, self.alpha_v);
        let cos2 = cos * cos;
        let xu = m.x / au;
        let yv = m.y / av;
        let r = match self.kind {
            MicrofacetType::Beckmann => {
                (-(xu * xu + yv * yv) / cos2).exp() / (PI * au * av * cos2 * cos2)
            }
            MicrofacetType::Ggx => {
                let t = xu * xu + yv * yv + cos2;
                1.0 / (PI * au * av * t * t)
            }
        };
        // Mitsuba drops values that underflow to avoid NaNs downstream.
        if r * cos > 1e-20 && r.is_finite() {
            r
        } else {
            0.0
        }
    }

    /// Smith's monodirectional shadowing G1(v, m).
    pub fn g1(&self, v: Vec3, m: Vec3) -> f32 {
        if v.dot(m) * v.z <= 0.0 {
            return 0.0;
        }
        let xy_alpha2 = (self.alpha_u * v.x).powi(2) + (self.alpha_v * v.y).powi(2);
        if xy_alpha2 == 0.0 {
            return 1.0;
        }
        let tan_theta_alpha2 = xy_alpha2 / (v.z * v.z);
        match self.kind {
            MicrofacetType::Beckmann => {
                let a = 1.0 / tan_theta_alpha2.sqrt();
                if a >= 1.6 {
                    1.0
                } else {
                    // Walter et al. 2007's rational fit of the Beckmann Smith term.
                    let a2 = a * a;
                    (3.535 * a + 2.181 * a2) / (1.0 + 2.276 * a + 2.577 * a2)
                }
            }
            MicrofacetType::Ggx => 2.0 / (1.0 + (1.0 + tan_theta_alpha2).sqrt()),
        }
    }

    /// Shadowing-masking for a pair of directions.
    pub fn g(&self, wi: Vec3, wo: Vec3, m: Vec3) -> f32 {
        self.g1(wi, m) * self.g1(wo, m)
    }

    /// Samples a microfacet normal with density D(m) cos θ_m (all normals, not just the
    /// visible ones).
    pub fn sample(&self, u: Vec2) -> Vec3 {
        let (au, av) = (self.alpha_u, self.alpha_v);
        let phi = 2.0 * PI * u.y;
        let (mut sin_phi, mut cos_phi) = phi.sin_cos();
        let alpha2 = if au == av {
            au * au
        } else {
            // tan φ_m = (α_v / α_u) tan φ, and the effective α² along φ_m.
            sin_phi *= av;
            cos_phi *= au;
            let inv = 1.0 / (sin_phi * sin_phi + cos_phi * cos_phi).sqrt();
            sin_phi *= inv;
            cos_phi *= inv;
            1.0 / ((cos_phi / au).powi(2) + (sin_phi / av).powi(2))
        };
        let u1 = u.x.min(1.0 - f32::EPSILON);
        let tan2 = match self.kind {
            MicrofacetType::Beckmann => -alpha2 * (1.0 - u1).ln(),
            MicrofacetType::Ggx => alpha2 * u1 / (1.0 - u1),
        };
        let cos = 1.0 / (1.0 + tan2).sqrt();
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        Vec3::new(sin * cos_phi, sin * sin_phi, cos)
    }

    /// Density of [`sample`](Self::sample) per unit solid angle.
    pub fn pdf(&self, m: Vec3) -> f32 {
        self.d(m) * m.z.max(0.0)
    }

    /// The GGX distribution with these α.
    pub fn as_ggx(&self) -> Self {
        MicrofacetDistribution {
            kind: MicrofacetType::Ggx,
            ..*self
        }
    }

    /// Samples a normal among the GGX (with these α) microfacets visible from `wi`
    /// (wi.z > 0), with the density [`pdf_visible_ggx`](Self::pdf_visible_ggx) (Heitz 2018,
    /// "Sampling the GGX distribution of visible normals"): stretch `wi` to the unit-roughness
    /// configuration, sample the projected hemisphere there, unstretch. Used as the BSDF
    /// strategy's proposal for Beckmann lobes too, whose D is at most 4/e times GGX's.
    pub fn sample_visible_ggx(&self, wi: Vec3, u: Vec2) -> Vec3 {
        let (au, av) = (self.alpha_u, self.alpha_v);
        let vh = Vec3::new(au * wi.x, av * wi.y, wi.z).normalize();
        let len2 = vh.x * vh.x + vh.y * vh.y;
        let t1 = if len2 > 0.0 {
            Vec3::new(-vh.y, vh.x, 0.0) * (1.0 / len2.sqrt())
        } else {
            Vec3::new(1.0, 0.0, 0.0)
        };
        let t2 = vh.cross(t1);
        let r = u.x.sqrt();
        let (sin_phi, cos_phi) = (2.0 * PI * u.y).sin_cos();
        let p1 = r * cos_phi;
        let s = 0.5 * (1.0 + vh.z);
        let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * r * sin_phi;
        let nh = t1 * p1 + t2 * p2 + vh * (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt();
        Vec3::new(au * nh.x, av * nh.y, nh.z.max(0.0)).normalize()
    }

    /// Density per unit solid angle of [`sample_visible_ggx`](Self::sample_visible_ggx):
    /// G1(wi, m) max(0, wi·m) D(m) / cos θ_i, with GGX's D and G1 at these α.
    pub fn pdf_visible_ggx(&self, wi: Vec3, m: Vec3) -> f32 {
        if wi.z <= 0.0 {
            return 0.0;
        }
        let g = self.as_ggx();
        g.g1(wi, m) * wi.dot(m).max(0.0) * g.d(m) / wi.z
    }
}

/// Roughness parameters as Mitsuba reads them: `distribution`, then either `alpha` (default
/// 0.1) or both `alpha_u` and `alpha_v`; each may be a texture. `sample_visible` only
/// changes Mitsuba's sampling, not the BSDF value, and is read for completeness.
#[derive(Clone, Debug)]
pub struct Roughness {
    pub kind: MicrofacetType,
    pub alpha_u: Texture,
    pub alpha_v: Texture,
    pub sample_visible: bool,
}

impl Roughness {
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<Self> {
        let kind = MicrofacetType::from_plugin(plugin)?;
        let sample_visible = plugin.bool("sample_visible", true)?;
        let (alpha_u, alpha_v) = if plugin.has("alpha_u") || plugin.has("alpha_v") {
            if !(plugin.has("alpha_u") && plugin.has("alpha_v")) {
                return Err(plugin.error("both \"alpha_u\" and \"alpha_v\" must be given"));
            }
            if plugin.has("alpha") {
                return Err(
                    plugin.error("give either \"alpha\" or \"alpha_u\"/\"alpha_v\", not both")
                );
            }
            (
                float_param(plugin, "alpha_u", 0.1, diag)?,
                float_param(plugin, "alpha_v", 0.1, diag)?,
            )
        } else {
            let a = float_param(plugin, "alpha", 0.1, diag)?;
            (a.clone(), a)
        };
        Ok(Roughness {
            kind,
            alpha_u,
            alpha_v,
            sample_visible,
        })
    }

    pub fn at(&self, uv: Vec2) -> MicrofacetDistribution {
        MicrofacetDistribution::new(self.kind, self.alpha_u.eval_1(uv), self.alpha_v.eval_1(uv))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sampling::Rng;

    /// ∫ f(m) D(m) cos θ_m dω_m by midpoint quadrature in (θ, φ).
    fn integrate(d: &MicrofacetDistribution, f: impl Fn(Vec3) -> f64) -> f64 {
        let (nt, np) = (4000, 256);
        let (dt, dp) = (
            std::f64::consts::FRAC_PI_2 / nt as f64,
            2.0 * std::f64::consts::PI / np as f64,
        );
        let mut sum = 0.0;
        for i in 0..nt {
            let t = (i as f64 + 0.5) * dt;
            for j in 0..np {
                let p = (j as f64 + 0.5) * dp;
                let m = Vec3::new(
                    (t.sin() * p.cos()) as f32,
                    (t.sin() * p.sin()) as f32,
                    t.cos() as f32,
                );
                sum += f(m) * d.d(m) as f64 * t.cos() * t.sin() * dt * dp;
            }
        }
        sum
    }

    fn projected_area(d: &MicrofacetDistribution) -> f64 {
        integrate(d, |_| 1.0)
    }

    #[test]
    fn d_is_normalised() {
        for kind in [MicrofacetType::Beckmann, MicrofacetType::Ggx] {
            for (au, av) in [(0.05, 0.05), (0.2, 0.2), (0.5, 0.5), (1.0, 1.0), (0.1, 0.4)] {
                let d = MicrofacetDistribution::new(kind, au, av);
                let a = projected_area(&d);
                // GGX has long tails; the quadrature still resolves them at this density.
                assert!((a - 1.0).abs() < 0.01, "{kind:?} {au} {av}: {a}");
            }
        }
    }

    #[test]
    fn sampling_follows_d_cos() {
        // Moments of sampled normals against quadrature of the same moments under D cos θ;
        // m.x² against m.y² tells anisotropic axes apart.
        let moments: [fn(Vec3) -> f64; 3] = [
            |m| m.z as f64,
            |m| (m.x * m.x) as f64,
            |m| (m.y * m.y) as f64,
        ];
        for kind in [MicrofacetType::Beckmann, MicrofacetType::Ggx] {
            for (au, av) in [(0.3, 0.3), (0.1, 0.5)] {
                let d = MicrofacetDistribution::new(kind, au, av);
                let mut rng = Rng::new(3, 7);
                let n = 100_000;
                let mut sums = [0.0f64; 3];
                for _ in 0..n {
                    let m = d.sample(rng.next_2d());
                    assert!((m.length() - 1.0).abs() < 1e-4 && m.z > 0.0);
                    for (s, f) in sums.iter_mut().zip(moments) {
                        *s += f(m) / n as f64;
                    }
                }
                for (s, f) in sums.iter().zip(moments) {
                    let want = integrate(&d, f);
                    assert!(
                        (s - want).abs() < 0.01 * want.max(0.02),
                        "{kind:?} {au} {av}: {s} vs {want}"
                    );
                }
                // pdf is D cos θ.
                let m = Vec3::new(0.3, 0.2, 0.9).normalize();
                assert_eq!(d.pdf(m), d.d(m) * m.z);
            }
        }
    }

    /// The visible-normal sampler against its density: ∫ pdf = 1 and the sampled moments
    /// of m equal the quadrature of the same moments under the pdf, for a view at normal
    /// incidence, an oblique and a grazing one, isotropic and anisotropic.
    #[test]
    fn visible_ggx_sampling_follows_its_pdf() {
        let moments: [fn(Vec3) -> f64; 4] = [
            |_| 1.0,
            |m| m.z as f64,
            |m| m.x as f64,
            |m| (m.y * m.y) as f64,
        ];
        for (au, av) in [(0.3, 0.3), (0.05, 0.05), (0.1, 0.5)] {
            let d = MicrofacetDistribution::new(MicrofacetType::Beckmann, au, av);
            for wi in [
                Vec3::Z,
                Vec3::new(0.6, 0.2, 0.77).normalize(),
                Vec3::new(0.97, 0.0, 0.05).normalize(),
            ] {
                let mut rng = Rng::new(5, 11);
                let n = 100_000;
                let mut sums = [0.0f64; 4];
                for _ in 0..n {
                    let m = d.sample_visible_ggx(wi, rng.next_2d());
                    assert!((m.length() - 1.0).abs() < 1e-4 && m.z >= 0.0, "{m:?}");
                    assert!(wi.dot(m) >= -1e-5, "{m:?} hidden from {wi:?}");
                    for (s, f) in sums.iter_mut().zip(moments) {
                        *s += f(m) / n as f64;
                    }
                }
                // ∫ f(m) pdf(m) dω = ∫ f(m) [pdf / (D cos θ)] D cos θ dω with GGX's D.
                let g = d.as_ggx();
                for (s, f) in sums.iter().zip(moments) {
                    let want = integrate(&g, |m| {
                        f(m) * (d.pdf_visible_ggx(wi, m) / (g.d(m) * m.z)) as f64
                    });
                    assert!(
                        (s - want).abs() < 0.01 * want.abs().max(0.05),
                        "α {au} {av}, wi {wi:?}: {s} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn smith_g1_limits() {
        let d = MicrofacetDistribution::isotropic(MicrofacetType::Ggx, 0.3);
        let n = Vec3::Z;
        assert_eq!(d.g1(n, n), 1.0);
        let grazing = Vec3::new(1.0, 0.0, 1e-3).normalize();
        assert!(d.g1(grazing, n) < 0.01);
        // Backfacing microfacet relative to v.
        assert_eq!(
            d.g1(Vec3::new(0.0, 0.6, 0.8), Vec3::new(0.0, -0.8, 0.6)),
            0.0
        );
        let b = MicrofacetDistribution::isotropic(MicrofacetType::Beckmann, 0.3);
        let v = Vec3::new(0.6, 0.0, 0.8);
        // a = 1 / (α tan θ) = 1 / (0.3 · 0.75) ≈ 4.44 ≥ 1.6 → 1.
        assert_eq!(b.g1(v, n), 1.0);
        let v = Vec3::new(0.95, 0.0, (1.0f32 - 0.9025).sqrt());
        let a = 1.0 / (0.3 * 0.95 / v.z);
        let want = (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a);
        assert!((b.g1(v, n) - want).abs() < 1e-5);
    }

    #[test]
    fn roughness_parameters_follow_mitsuba() {
        use crate::scene_description::Value;
        use crate::textures::test_util::*;
        let d = Diagnostics::new(false);
        let p = plugin("bsdf", "roughconductor");
        let r = Roughness::from_plugin(&p, &d).unwrap();
        assert_eq!(r.kind, MicrofacetType::Beckmann);
        assert_eq!(r.at(Vec2::ZERO).alpha_u, 0.1);
        let p = with(
            with(p, "alpha_u", Value::Float(0.2)),
            "alpha_v",
            Value::Float(0.4),
        );
        let p = with(p, "distribution", Value::String("ggx".into()));
        let r = Roughness::from_plugin(&p, &d).unwrap().at(Vec2::ZERO);
        assert_eq!(
            (r.kind, r.alpha_u, r.alpha_v),
            (MicrofacetType::Ggx, 0.2, 0.4)
        );
        let bad = with(
            plugin("bsdf", "roughconductor"),
            "alpha_u",
            Value::Float(0.2),
        );
        assert!(Roughness::from_plugin(&bad, &d).is_err());
        let bad = with(
            plugin("bsdf", "roughconductor"),
            "distribution",
            Value::String("phong".into()),
        );
        assert!(Roughness::from_plugin(&bad, &d).is_err());
    }
}
