//! BSDFs, one file per Mitsuba plugin: `diffuse`, `twosided`, `plastic`/`roughplastic`,
//! `conductor`/`roughconductor`, `dielectric`/`thindielectric`/`roughdielectric`, `mask`,
//! `blendbsdf`, `principled`, `null` (medium boundaries), with the shared
//! `fresnel`, `microfacet` and `ior` vocabulary.
//!
//! Conventions, as Mitsuba 3: directions are unit vectors in the local shading frame
//! (z = shading normal), both pointing away from the surface; `to_view` is Mitsuba's `wi`,
//! `to_light` its `wo`. `eval` returns f · |cos θ_light| for the non-delta lobes only.

pub mod blendbsdf;
mod bounds;
pub mod conductor;
pub mod dielectric;
pub mod diffuse;
pub mod fresnel;
pub mod ior;
pub mod mask;
pub mod microfacet;
pub mod null;
pub mod plastic;
pub mod principled;
pub mod twosided;

use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::math::{Vec2, Vec3};
use crate::media::Phase;
use crate::scene_description::Plugin;
use crate::textures::Texture;

pub use blendbsdf::BlendBsdf;
pub use conductor::{Conductor, ConductorIor, RoughConductor};
pub use dielectric::{Dielectric, RoughDielectric, ThinDielectric};
pub use diffuse::Diffuse;
pub use mask::Mask;
pub use microfacet::{MicrofacetDistribution, MicrofacetType, Roughness};
pub use plastic::{Plastic, RoughPlastic};
pub use principled::Principled;
pub use twosided::TwoSided;

#[derive(Clone, Debug)]
pub enum Bsdf {
    Diffuse(Diffuse),
    TwoSided(Box<TwoSided>),
    Plastic(Plastic),
    RoughPlastic(RoughPlastic),
    Conductor(Conductor),
    RoughConductor(RoughConductor),
    Dielectric(Dielectric),
    ThinDielectric(ThinDielectric),
    RoughDielectric(RoughDielectric),
    Mask(Box<Mask>),
    Blend(Box<BlendBsdf>),
    Principled(Box<Principled>),
    /// Mitsuba's `null` (see [`null`]).
    Null,
    /// Not a surface: the phase function of a medium, the "material" of volume gather points
    /// ([`crate::media`]). Light from every direction, no cosine: eval is the phase value.
    Phase(Phase),
}

impl Bsdf {
    /// f(to_view, to_light) · |cos θ_light| for the non-delta lobes, in the local shading
    /// frame. Zero where Mitsuba returns zero: one-sided BSDFs need both cosines > 0;
    /// `roughdielectric` also transmits (to_light on the other side, radiance-scaled);
    /// `twosided` mirrors both directions when `to_view.z < 0`; `mask` includes its
    /// opacity factor.
    pub fn eval(&self, uv: Vec2, to_view: Vec3, to_light: Vec3) -> Rgb {
        match self {
            Bsdf::Diffuse(b) => b.eval(uv, to_view, to_light),
            Bsdf::TwoSided(b) => b.eval(uv, to_view, to_light),
            Bsdf::Plastic(b) => b.eval(uv, to_view, to_light),
            Bsdf::RoughPlastic(b) => b.eval(uv, to_view, to_light),
            Bsdf::RoughConductor(b) => b.eval(uv, to_view, to_light),
            Bsdf::RoughDielectric(b) => b.eval(uv, to_view, to_light),
            Bsdf::Mask(b) => b.eval(uv, to_view, to_light),
            Bsdf::Blend(b) => b.eval(uv, to_view, to_light),
            Bsdf::Principled(b) => b.eval(uv, to_view, to_light),
            Bsdf::Phase(p) => Rgb::splat(p.eval(to_view, to_light)),
            Bsdf::Conductor(_) | Bsdf::Dielectric(_) | Bsdf::ThinDielectric(_) | Bsdf::Null => {
                Rgb::ZERO
            }
        }
    }

    /// True when every lobe is a delta (smooth dielectric, thindielectric, smooth
    /// conductor): eye paths continue through it.
    pub fn is_delta_only(&self) -> bool {
        match self {
            Bsdf::Conductor(_) | Bsdf::Dielectric(_) | Bsdf::ThinDielectric(_) => true,
            Bsdf::Null => true,
            Bsdf::TwoSided(b) => b.front.is_delta_only() && b.back.is_delta_only(),
            Bsdf::Mask(b) => b.nested.is_delta_only(),
            Bsdf::Blend(b) => b.first.is_delta_only() && b.second.is_delta_only(),
            _ => false,
        }
    }

    /// True when the BSDF has a delta lobe at all (delta-only ones and smooth `plastic`).
    pub fn has_delta(&self) -> bool {
        match self {
            Bsdf::Conductor(_) | Bsdf::Dielectric(_) | Bsdf::ThinDielectric(_) => true,
            Bsdf::Plastic(_) => true,
            Bsdf::TwoSided(b) => b.front.has_delta() || b.back.has_delta(),
            Bsdf::Mask(b) => b.nested.has_delta(),
            Bsdf::Blend(b) => b.first.has_delta() || b.second.has_delta(),
            _ => false,
        }
    }

    /// True when light can pass to the other side (refraction or straight transmission;
    /// `mask`'s pass-through is reported by [`opacity`](Self::opacity) instead).
    pub fn has_transmission(&self) -> bool {
        match self {
            Bsdf::Dielectric(_) | Bsdf::ThinDielectric(_) | Bsdf::RoughDielectric(_) => true,
            Bsdf::Principled(b) => b.has_transmission(),
            // Volume points receive light from every direction (no side test).
            Bsdf::Phase(_) => true,
            Bsdf::Mask(b) => b.nested.has_transmission(),
            Bsdf::TwoSided(b) => b.front.has_transmission() || b.back.has_transmission(),
            Bsdf::Blend(b) => b.first.has_transmission() || b.second.has_transmission(),
            _ => false,
        }
    }

    /// Picks one delta lobe (reflection or refraction) for a path continuing from
    /// `to_view`; returns (local direction, weight) with the weight already divided by the
    /// selection probability (Fresnel-weighted choice as Mitsuba). `None` if the BSDF has no
    /// delta lobe, or none was chosen (smooth `plastic`, whose coat is a delta lobe over a
    /// diffuse base that `eval` covers). `u` in [0,1)².
    pub fn sample_delta(&self, uv: Vec2, to_view: Vec3, u: Vec2) -> Option<(Vec3, Rgb)> {
        match self {
            Bsdf::Conductor(b) => b.sample_delta(uv, to_view),
            Bsdf::Dielectric(b) => b.sample_delta(uv, to_view, u),
            Bsdf::ThinDielectric(b) => b.sample_delta(uv, to_view, u),
            Bsdf::Plastic(b) => b.sample_delta(uv, to_view, u),
            Bsdf::TwoSided(b) => b.sample_delta(uv, to_view, u),
            Bsdf::Mask(b) => b.sample_delta(uv, to_view, u),
            Bsdf::Blend(b) => b.sample_delta(uv, to_view, u),
            // Straight on, unchanged (the eye path takes it through `opacity` first).
            Bsdf::Null => Some((-to_view, Rgb::ONE)),
            Bsdf::Diffuse(_)
            | Bsdf::RoughPlastic(_)
            | Bsdf::RoughConductor(_)
            | Bsdf::RoughDielectric(_)
            | Bsdf::Principled(_)
            | Bsdf::Phase(_) => None,
        }
    }

    /// Opacity for `mask` (1 for everything else): the fraction of light that interacts;
    /// 1 - opacity passes straight through.
    pub fn opacity(&self, uv: Vec2) -> f32 {
        match self {
            Bsdf::Mask(b) => b.opacity(uv),
            Bsdf::TwoSided(b) => b.opacity(uv),
            Bsdf::Blend(b) => b.opacity(uv),
            Bsdf::Null => 0.0,
            _ => 1.0,
        }
    }

    /// Diffuse albedo estimate (for indirect-light VPLs): the diffuse base's reflectance
    /// (Mitsuba's `eval_diffuse_reflectance`), 0 for purely specular BSDFs.
    pub fn diffuse_reflectance(&self, uv: Vec2) -> Rgb {
        match self {
            Bsdf::Diffuse(b) => b.diffuse_reflectance(uv),
            Bsdf::TwoSided(b) => b.diffuse_reflectance(uv),
            Bsdf::Plastic(b) => b.diffuse_reflectance(uv),
            Bsdf::RoughPlastic(b) => b.diffuse_reflectance(uv),
            Bsdf::Mask(b) => b.diffuse_reflectance(uv),
            Bsdf::Blend(b) => b.diffuse_reflectance(uv),
            Bsdf::Principled(b) => b.diffuse_reflectance(uv),
            Bsdf::Conductor(_)
            | Bsdf::RoughConductor(_)
            | Bsdf::Dielectric(_)
            | Bsdf::ThinDielectric(_)
            | Bsdf::RoughDielectric(_)
            | Bsdf::Null
            | Bsdf::Phase(_) => Rgb::ZERO,
        }
    }
}

/// Diffuse 0.5, for shapes without a bsdf (as Mitsuba's default).
pub fn default_bsdf() -> Bsdf {
    Bsdf::Diffuse(Diffuse {
        reflectance: Texture::Constant(Rgb::splat(0.5)),
    })
}

/// Builds a `<bsdf>` plugin. Unknown types give a warning (an error under --strict) and
/// Mitsuba's default grey diffuse 0.5. `bumpmap` and `normalmap` are not supported: their
/// nested BSDF is used unperturbed, with a warning.
/// The BSDF plugins [`from_plugin`] builds (others fall back to grey diffuse with a warning).
pub const PLUGINS: &[&str] = &[
    "diffuse",
    "twosided",
    "plastic",
    "roughplastic",
    "conductor",
    "roughconductor",
    "dielectric",
    "thindielectric",
    "roughdielectric",
    "mask",
    "blendbsdf",
    "principled",
    "null",
];

pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<Bsdf> {
    if plugin.tag != "bsdf" {
        return Err(plugin.error(format!("expected a <bsdf>, found <{}>", plugin.tag)));
    }
    Ok(match plugin.kind.as_str() {
        "diffuse" => Bsdf::Diffuse(Diffuse::from_plugin(plugin, diag)?),
        "twosided" => Bsdf::TwoSided(Box::new(TwoSided::from_plugin(plugin, diag)?)),
        "plastic" => Bsdf::Plastic(Plastic::from_plugin(plugin, diag)?),
        "roughplastic" => Bsdf::RoughPlastic(RoughPlastic::from_plugin(plugin, diag)?),
        "conductor" => Bsdf::Conductor(Conductor::from_plugin(plugin, diag)?),
        "roughconductor" => Bsdf::RoughConductor(RoughConductor::from_plugin(plugin, diag)?),
        "dielectric" => Bsdf::Dielectric(Dielectric::from_plugin(plugin, diag)?),
        "thindielectric" => Bsdf::ThinDielectric(ThinDielectric::from_plugin(plugin, diag)?),
        "roughdielectric" => Bsdf::RoughDielectric(RoughDielectric::from_plugin(plugin, diag)?),
        "mask" => Bsdf::Mask(Box::new(Mask::from_plugin(plugin, diag)?)),
        "blendbsdf" => Bsdf::Blend(Box::new(BlendBsdf::from_plugin(plugin, diag)?)),
        "principled" => Bsdf::Principled(Box::new(Principled::from_plugin(plugin, diag)?)),
        "null" => null::from_plugin(plugin)?,
        "bumpmap" | "normalmap" => {
            let nested = plugin
                .child_tagged("bsdf")
                .ok_or_else(|| plugin.error("needs a nested <bsdf>"))?;
            diag.warn_at(
                &plugin.loc,
                format!(
                    "{}: {} is not supported; using the nested bsdf without it",
                    plugin.describe(),
                    plugin.kind
                ),
            )?;
            from_plugin(nested, diag)?
        }
        other => {
            diag.warn_at(
                &plugin.loc,
                format!(
                    "{}: unsupported bsdf type \"{other}\"; using a diffuse bsdf with reflectance 0.5",
                    plugin.describe()
                ),
            )?;
            default_bsdf()
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sampling::{square_to_cosine_hemisphere, Rng};
    use crate::scene_description::Value;
    use crate::textures::test_util::*;
    use std::f32::consts::PI;

    fn build(p: Plugin) -> Bsdf {
        from_plugin(&p, &Diagnostics::new(true)).unwrap()
    }

    fn dir(theta: f32, phi: f32) -> Vec3 {
        Vec3::new(
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
            theta.cos(),
        )
    }

    /// ∫ eval(wi, wo) dω_o over the upper hemisphere: half the samples cosine-distributed,
    /// half from the microfacet lobe (if any), combined as a mixture density.
    fn albedo(b: &Bsdf, wi: Vec3, d: Option<MicrofacetDistribution>, n: usize) -> Rgb {
        let mut rng = Rng::new(11, 5);
        let mut sum = [0f64; 3];
        for k in 0..n {
            let u = rng.next_2d();
            let wo = match d {
                Some(d) if k % 2 == 1 => {
                    // Back-facing microfacets generate nothing (the density below assumes so).
                    let m = d.sample(u);
                    if wi.dot(m) <= 0.0 {
                        continue;
                    }
                    fresnel::reflect_about(wi, m)
                }
                _ => square_to_cosine_hemisphere(u),
            };
            if wo.z <= 0.0 {
                continue;
            }
            let mut pdf = wo.z / PI;
            if let Some(d) = d {
                let h = (wi + wo).normalize();
                let pm = d.pdf(h) / (4.0 * wo.dot(h).abs());
                pdf = 0.5 * pdf + 0.5 * pm;
            }
            let f = b.eval(Vec2::ZERO, wi, wo);
            for (s, v) in sum.iter_mut().zip(f.0) {
                *s += (v / pdf) as f64;
            }
        }
        Rgb(sum.map(|s| (s / n as f64) as f32))
    }

    fn views() -> Vec<Vec3> {
        [0.0f32, 0.5, 1.0, 1.3, 1.5]
            .iter()
            .map(|&t| dir(t, 0.7))
            .collect()
    }

    #[test]
    fn diffuse_albedo_equals_reflectance() {
        let b = build(with(
            plugin("bsdf", "diffuse"),
            "reflectance",
            Value::Rgb(Rgb::new(0.2, 0.5, 0.9)),
        ));
        for wi in views() {
            let a = albedo(&b, wi, None, 20_000);
            for (c, want) in [0.2, 0.5, 0.9].iter().enumerate() {
                assert!((a.0[c] - want).abs() < 0.01 * want, "{wi:?}: {a:?}");
            }
        }
        // Default reflectance 0.5; spot value ρ/π cos θ.
        let d = build(plugin("bsdf", "diffuse"));
        let v = d.eval(Vec2::ZERO, Vec3::Z, dir(0.5, 0.0));
        assert!((v.r() - 0.5 / PI * 0.5f32.cos()).abs() < 1e-6);
        assert_eq!(d.diffuse_reflectance(Vec2::ZERO), Rgb::splat(0.5));
    }

    fn rough_conductor(kind: &str, alpha_u: f64, alpha_v: f64) -> Plugin {
        let p = with(
            plugin("bsdf", "roughconductor"),
            "distribution",
            Value::String(kind.into()),
        );
        if alpha_u == alpha_v {
            with(p, "alpha", Value::Float(alpha_u))
        } else {
            with(
                with(p, "alpha_u", Value::Float(alpha_u)),
                "alpha_v",
                Value::Float(alpha_v),
            )
        }
    }

    fn white_rough_plastic(kind: &str, alpha: f64, nonlinear: bool) -> Plugin {
        let p = with(
            plugin("bsdf", "roughplastic"),
            "distribution",
            Value::String(kind.into()),
        );
        let p = with(p, "alpha", Value::Float(alpha));
        let p = with(p, "diffuse_reflectance", Value::Rgb(Rgb::ONE));
        with(p, "nonlinear", Value::Boolean(nonlinear))
    }

    #[test]
    fn white_furnace_rough_bsdfs_conserve_energy() {
        for kind in ["beckmann", "ggx"] {
            for (au, av) in [(0.05, 0.05), (0.2, 0.2), (0.6, 0.6), (0.1, 0.5)] {
                // "none": a perfect mirror's Fresnel term, so only shadowing loses energy.
                let b = build(rough_conductor(kind, au, av));
                let Bsdf::RoughConductor(rc) = &b else {
                    panic!()
                };
                let d = rc.roughness.at(Vec2::ZERO);
                for wi in views() {
                    let a = albedo(&b, wi, Some(d), 40_000).r();
                    assert!(a <= 1.02, "{kind} {au} {av} {wi:?}: {a}");
                    if wi.z > 0.9 && f64::max(au, av) <= 0.2 {
                        // Near-normal incidence on a smooth-ish mirror: little single-scattering loss.
                        assert!(a > 0.9, "{kind} {au} {av} {wi:?}: {a}");
                    }
                }
            }
            for alpha in [0.05, 0.3] {
                for nonlinear in [false, true] {
                    let b = build(white_rough_plastic(kind, alpha, nonlinear));
                    let Bsdf::RoughPlastic(rp) = &b else { panic!() };
                    for wi in views() {
                        let a = albedo(&b, wi, Some(rp.distribution), 40_000).r();
                        assert!(a <= 1.02, "{kind} {alpha} {wi:?}: {a}");
                        // With ρ = 1 a nearly smooth coat redistributes light and absorbs
                        // little. (Rougher coats lose energy to single-scattering shadowing,
                        // in Mitsuba's model too.)
                        if wi.z > 0.3 && !nonlinear && alpha < 0.1 {
                            assert!(a > 0.85, "{kind} {alpha} {wi:?}: {a}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn rough_plastic_transmittance_table_matches_brute_force() {
        // With a black base, roughplastic's eval is the coat's specular lobe alone, whose
        // albedo is what the precomputed table integrates.
        for (kind, alpha) in [("beckmann", 0.1), ("ggx", 0.3), ("ggx", 0.02)] {
            let p = white_rough_plastic(kind, alpha, false);
            let p = with(p, "diffuse_reflectance", Value::Rgb(Rgb::ZERO));
            let b = build(p);
            let Bsdf::RoughPlastic(rp) = &b else { panic!() };
            for wi in views() {
                let brute = albedo(&b, wi, Some(rp.distribution), 100_000).r();
                let table = plastic::rough_reflectance(&rp.distribution, wi.z, rp.eta);
                assert!(
                    (brute - table).abs() < 0.01 * table.max(0.05),
                    "{kind} {alpha} {wi:?}: {brute} vs {table}"
                );
            }
        }
    }

    #[test]
    fn white_furnace_smooth_plastic_including_the_coat() {
        let p = with(
            plugin("bsdf", "plastic"),
            "diffuse_reflectance",
            Value::Rgb(Rgb::ONE),
        );
        let b = build(p);
        for wi in views() {
            let diffuse = albedo(&b, wi, None, 20_000).r();
            // The coat's expected weight over the selection sample is F_i.
            let spec = expected_delta(&b, wi, |_, w| w.r() as f64) as f32;
            let f_i = fresnel::fresnel_dielectric(wi.z, 1.49 / 1.000277).r;
            assert!((spec - f_i).abs() < 0.005 * f_i, "{spec} vs {f_i}");
            let mut any = false;
            for i in 0..100 {
                if let Some((d, _)) =
                    b.sample_delta(Vec2::ZERO, wi, Vec2::new(i as f32 / 100.0, 0.5))
                {
                    assert!((d - fresnel::reflect(wi)).length() < 1e-6);
                    any = true;
                }
            }
            assert!(any);
            let total = diffuse + f_i;
            assert!(total <= 1.01 && total > 0.9, "{wi:?}: {total}");
        }
    }

    /// E_u[g(direction, weight)] over the lobe-selection sample, on a fine stratified grid
    /// (exact up to 1/n, unlike random sampling).
    fn expected_delta(b: &Bsdf, wi: Vec3, g: impl Fn(Vec3, Rgb) -> f64) -> f64 {
        let n = 100_000;
        (0..n)
            .filter_map(|i| {
                b.sample_delta(Vec2::ZERO, wi, Vec2::new((i as f32 + 0.5) / n as f32, 0.5))
            })
            .map(|(d, w)| g(d, w))
            .sum::<f64>()
            / n as f64
    }

    fn reflective_bsdfs() -> Vec<Bsdf> {
        let rgb = |r, g, b| Value::Rgb(Rgb::new(r, g, b));
        vec![
            build(with(
                plugin("bsdf", "diffuse"),
                "reflectance",
                rgb(0.3, 0.6, 0.9),
            )),
            build(with(
                plugin("bsdf", "plastic"),
                "nonlinear",
                Value::Boolean(true),
            )),
            build(white_rough_plastic("ggx", 0.2, false)),
            build(white_rough_plastic("beckmann", 0.4, true)),
            build(with(
                with(rough_conductor("ggx", 0.15, 0.4), "eta", rgb(0.2, 0.9, 1.1)),
                "k",
                rgb(3.9, 2.4, 2.1),
            )),
            build(with(
                rough_conductor("beckmann", 0.3, 0.3),
                "material",
                Value::String("Au".into()),
            )),
        ]
    }

    #[test]
    fn reciprocity_and_one_sidedness() {
        let mut rng = Rng::new(9, 9);
        for b in reflective_bsdfs() {
            for _ in 0..200 {
                let a = square_to_cosine_hemisphere(rng.next_2d());
                let c = square_to_cosine_hemisphere(rng.next_2d());
                if a.z < 1e-3 || c.z < 1e-3 {
                    continue;
                }
                // eval includes cos θ_light, so compare f = eval / cos.
                let f_ac = b.eval(Vec2::ZERO, a, c) / c.z;
                let f_ca = b.eval(Vec2::ZERO, c, a) / a.z;
                for i in 0..3 {
                    let (x, y) = (f_ac.0[i], f_ca.0[i]);
                    assert!(
                        (x - y).abs() <= 1e-4 * x.abs().max(1.0),
                        "{b:?}: {x} vs {y}"
                    );
                }
                let below = |v: Vec3| Vec3::new(v.x, v.y, -v.z);
                assert!(b.eval(Vec2::ZERO, below(a), c).is_black());
                assert!(b.eval(Vec2::ZERO, a, below(c)).is_black());
                assert!(b.eval(Vec2::ZERO, below(a), below(c)).is_black());
            }
        }
    }

    #[test]
    fn twosided_mirrors_the_back_side() {
        let mut rng = Rng::new(4, 1);
        let front = with(
            plugin("bsdf", "diffuse"),
            "reflectance",
            Value::Rgb(Rgb::splat(0.8)),
        );
        let back = with(
            plugin("bsdf", "diffuse"),
            "reflectance",
            Value::Rgb(Rgb::splat(0.2)),
        );
        let single = build(with_child(plugin("bsdf", "twosided"), None, front.clone()));
        let double = build(with_child(
            with_child(plugin("bsdf", "twosided"), None, front),
            None,
            back,
        ));
        for _ in 0..100 {
            let a = square_to_cosine_hemisphere(rng.next_2d());
            let c = square_to_cosine_hemisphere(rng.next_2d());
            let fl = |v: Vec3| Vec3::new(v.x, v.y, -v.z);
            let top = single.eval(Vec2::ZERO, a, c);
            assert!(!top.is_black());
            assert_eq!(single.eval(Vec2::ZERO, fl(a), fl(c)), top);
            // Opposite sides: no transmission.
            assert!(single.eval(Vec2::ZERO, fl(a), c).is_black());
            let back_val = double.eval(Vec2::ZERO, fl(a), fl(c));
            assert!((back_val.r() - top.r() * 0.25).abs() < 1e-6);
        }
        // Delta lobes are mirrored too.
        let mirror = build(with_child(
            plugin("bsdf", "twosided"),
            None,
            plugin("bsdf", "conductor"),
        ));
        let wi = Vec3::new(0.6, 0.0, -0.8);
        let (d, w) = mirror.sample_delta(Vec2::ZERO, wi, Vec2::ZERO).unwrap();
        assert!((d - Vec3::new(-0.6, 0.0, -0.8)).length() < 1e-6);
        assert!((w.r() - 1.0).abs() < 1e-6);
        assert!(mirror.is_delta_only());
        // Transmissive BSDFs cannot be nested (as Mitsuba).
        let glass = with_child(
            plugin("bsdf", "twosided"),
            None,
            plugin("bsdf", "dielectric"),
        );
        assert!(from_plugin(&glass, &Diagnostics::new(false)).is_err());
        assert!(from_plugin(&plugin("bsdf", "twosided"), &Diagnostics::new(false)).is_err());
    }

    #[test]
    fn conductor_spot_values() {
        let (n, k) = (0.789f32, 6.15f32);
        let p = with(
            with(
                plugin("bsdf", "roughconductor"),
                "eta",
                Value::Float(n as f64),
            ),
            "k",
            Value::Float(k as f64),
        );
        let f0 = ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k);
        for (kind, alpha) in [("beckmann", 0.1f32), ("ggx", 0.25)] {
            let p = with(p.clone(), "distribution", Value::String(kind.into()));
            let b = build(with(p, "alpha", Value::Float(alpha as f64)));
            // At wi = wo = n: h = n, D = 1/(π α²), G = 1, F = F0; eval = F0 / (4π α²).
            let v = b.eval(Vec2::ZERO, Vec3::Z, Vec3::Z).r();
            let want = f0 / (4.0 * PI * alpha * alpha);
            assert!((v - want).abs() < 1e-4 * want, "{kind}: {v} vs {want}");
        }
        // Off-specular Beckmann value by hand: wi = (sin 30°, 0, cos 30°), wo = n.
        let b = build(with(p.clone(), "alpha", Value::Float(0.3)));
        let wi = dir(PI / 6.0, 0.0);
        let h = (wi + Vec3::Z).normalize();
        let alpha = 0.3f32;
        let tan2 = (1.0 - h.z * h.z) / (h.z * h.z);
        let d = (-tan2 / (alpha * alpha)).exp() / (PI * alpha * alpha * h.z.powi(4));
        let a = 1.0 / (alpha * (PI / 6.0).tan());
        let g1 = if a >= 1.6 {
            1.0
        } else {
            (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a)
        };
        let f = fresnel::fresnel_conductor(wi.dot(h), Rgb::splat(n), Rgb::splat(k)).r();
        let want = f * d * g1 / (4.0 * wi.z);
        let v = b.eval(Vec2::ZERO, wi, Vec3::Z).r();
        assert!((v - want).abs() < 1e-4 * want, "{v} vs {want}");

        // Smooth conductor: weight = F(cos θ_i) into the mirror direction.
        let c = build(with(
            with(plugin("bsdf", "conductor"), "eta", Value::Float(n as f64)),
            "k",
            Value::Float(k as f64),
        ));
        let (d, w) = c.sample_delta(Vec2::ZERO, Vec3::Z, Vec2::ZERO).unwrap();
        assert_eq!(d, Vec3::Z);
        assert!((w.r() - f0).abs() < 1e-5);
        assert!(c.eval(Vec2::ZERO, Vec3::Z, Vec3::Z).is_black());
        assert!(c.sample_delta(Vec2::ZERO, -Vec3::Z, Vec2::ZERO).is_none());
        // Defaults: material "none", a perfect mirror.
        let m = build(plugin("bsdf", "conductor"));
        let (_, w) = m
            .sample_delta(Vec2::ZERO, dir(1.2, 0.3), Vec2::ZERO)
            .unwrap();
        assert!((w.r() - 1.0).abs() < 1e-6);
        // Named materials, and errors for unknown or conflicting ones.
        let cu = build(with(
            plugin("bsdf", "conductor"),
            "material",
            Value::String("Cu".into()),
        ));
        let (_, w) = cu.sample_delta(Vec2::ZERO, Vec3::Z, Vec2::ZERO).unwrap();
        assert!(w.r() > w.b());
        let d = Diagnostics::new(false);
        let bad = with(
            plugin("bsdf", "conductor"),
            "material",
            Value::String("Xx".into()),
        );
        assert!(from_plugin(&bad, &d)
            .unwrap_err()
            .to_string()
            .contains("Xx"));
        let both = with(
            with(
                plugin("bsdf", "conductor"),
                "material",
                Value::String("Cu".into()),
            ),
            "eta",
            Value::Float(1.0),
        );
        assert!(from_plugin(&both, &d).is_err());
    }

    #[test]
    fn dielectric_delta_sampling_conserves_energy() {
        let b = build(plugin("bsdf", "dielectric"));
        let Bsdf::Dielectric(diel) = &b else { panic!() };
        assert!((diel.eta - 1.5046 / 1.000277).abs() < 1e-6);
        assert!(b.is_delta_only() && b.eval(Vec2::ZERO, Vec3::Z, -Vec3::Z).is_black());
        for wi in [
            dir(0.0, 0.0),
            dir(0.7, 1.0),
            dir(1.4, 2.0),
            -dir(0.3, 0.5),
            -dir(1.2, 0.1),
        ] {
            let f = fresnel::fresnel_dielectric(wi.z, diel.eta);
            for i in 0..200 {
                let (d, _) = b
                    .sample_delta(Vec2::ZERO, wi, Vec2::new(i as f32 / 200.0, 0.5))
                    .unwrap();
                assert!((d.length() - 1.0).abs() < 1e-4);
                if d.z * wi.z > 0.0 {
                    assert!((d - fresnel::reflect(wi)).length() < 1e-5);
                }
            }
            let r = expected_delta(
                &b,
                wi,
                |d, w| if d.z * wi.z > 0.0 { w.r() as f64 } else { 0.0 },
            );
            // Undo the radiance scaling η_ti² to recover the transmitted energy.
            let t = expected_delta(&b, wi, |d, w| {
                if d.z * wi.z > 0.0 {
                    0.0
                } else {
                    (w.r() / (f.eta_ti * f.eta_ti)) as f64
                }
            });
            assert!((r + t - 1.0).abs() < 1e-4, "{wi:?}: R {r} + T {t}");
            assert!((r - f.r as f64).abs() < 1e-4, "{wi:?}: {r} vs {}", f.r);
        }
        // Total internal reflection: always reflected.
        let tir = -dir(1.2, 0.1);
        assert_eq!(fresnel::fresnel_dielectric(tir.z, diel.eta).r, 1.0);
        let (d, w) = b
            .sample_delta(Vec2::ZERO, tir, Vec2::new(0.999, 0.5))
            .unwrap();
        assert!(d.z < 0.0 && w.r() == 1.0);
        // Entering and leaving at corresponding angles: radiance factors cancel.
        let wi = dir(0.6, 0.0);
        let (wt, w_in) = b
            .sample_delta(Vec2::ZERO, wi, Vec2::new(0.99, 0.0))
            .unwrap();
        // Seen from inside along wt, the path refracts back out along wi.
        let (back, w_out) = b
            .sample_delta(Vec2::ZERO, wt, Vec2::new(0.99, 0.0))
            .unwrap();
        assert!((back - wi).length() < 1e-4);
        let f_in = fresnel::fresnel_dielectric(wi.z, diel.eta);
        assert!((w_in.r() * w_out.r() - 1.0).abs() < 1e-4, "{f_in:?}");
        // Named IORs.
        let water = build(with(
            plugin("bsdf", "dielectric"),
            "int_ior",
            Value::String("water".into()),
        ));
        let Bsdf::Dielectric(w) = &water else {
            panic!()
        };
        assert!((w.eta - 1.333 / 1.000277).abs() < 1e-5);
    }

    /// ∫ of roughdielectric's eval over the whole sphere for a viewer outside, with the
    /// radiance scaling of the transmitted part undone, by a four-way mixture of cosine
    /// (both sides) and microfacet reflection/refraction sampling.
    fn rough_dielectric_albedo(b: &Bsdf, wi: Vec3, n: usize) -> f32 {
        let Bsdf::RoughDielectric(rd) = b else {
            panic!()
        };
        let d = rd.roughness.at(Vec2::ZERO);
        let eta = rd.eta;
        let mut rng = Rng::new(21, 3);
        let mut sum = 0.0f64;
        for k in 0..n {
            let u = rng.next_2d();
            let wo = match k % 4 {
                0 => square_to_cosine_hemisphere(u),
                1 => -square_to_cosine_hemisphere(u),
                // Microfacets facing away from wi generate nothing: the densities below
                // account only for front-facing ones.
                2 => {
                    let m = d.sample(u);
                    if wi.dot(m) <= 0.0 {
                        continue;
                    }
                    fresnel::reflect_about(wi, m)
                }
                _ => {
                    let m = d.sample(u);
                    if wi.dot(m) <= 0.0 {
                        continue;
                    }
                    let f = fresnel::fresnel_dielectric(wi.dot(m), eta);
                    if f.r >= 1.0 {
                        continue;
                    }
                    m * (wi.dot(m) * f.eta_ti + f.cos_theta_t) - wi * f.eta_ti
                }
            };
            if wo.z == 0.0 || !wo.is_finite() {
                continue;
            }
            // Every strategy can produce directions on either side, so the mixture density
            // sums all four wherever wo is.
            let mut pdf = wo.z.abs() / PI;
            let h = (wi + wo).normalize();
            if h.z > 0.0 {
                pdf += d.pdf(h) / (4.0 * wo.dot(h).abs());
            }
            let mut m = (wi + wo * eta).normalize();
            if m.z < 0.0 {
                m = -m;
            }
            if wi.dot(m) > 0.0 && wo.dot(m) < 0.0 {
                let denom = wi.dot(m) + eta * wo.dot(m);
                pdf += d.pdf(m) * eta * eta * wo.dot(m).abs() / (denom * denom);
            }
            pdf *= 0.25;
            let mut v = b.eval(Vec2::ZERO, wi, wo).r();
            if wo.z < 0.0 {
                v *= eta * eta;
            }
            if pdf > 0.0 {
                sum += (v / pdf) as f64;
            }
        }
        (sum / n as f64) as f32
    }

    #[test]
    fn rough_dielectric_furnace_and_reciprocity() {
        for kind in ["beckmann", "ggx"] {
            for alpha in [0.1, 0.3] {
                let p = with(
                    plugin("bsdf", "roughdielectric"),
                    "distribution",
                    Value::String(kind.into()),
                );
                let b = build(with(p, "alpha", Value::Float(alpha)));
                assert!(!b.is_delta_only() && b.has_transmission());
                for wi in [dir(0.0, 0.0), dir(0.6, 1.0), dir(1.2, 2.0)] {
                    let a = rough_dielectric_albedo(&b, wi, 200_000);
                    assert!(a <= 1.02, "{kind} {alpha} {wi:?}: {a}");
                    if wi.z > 0.5 {
                        assert!(a > 0.85, "{kind} {alpha} {wi:?}: {a}");
                    }
                }
                // Generalised reciprocity of the radiance-scaled BTDF:
                // f(a, b) / η_a² = f(b, a) / η_b², with η the IOR on each direction's side.
                let Bsdf::RoughDielectric(rd) = &b else {
                    panic!()
                };
                let ior = |v: Vec3| if v.z > 0.0 { 1.0 } else { rd.eta };
                let mut rng = Rng::new(1, 2);
                for _ in 0..200 {
                    let x = square_to_cosine_hemisphere(rng.next_2d());
                    let mut y = square_to_cosine_hemisphere(rng.next_2d());
                    if rng.next_f32() < 0.5 {
                        y.z = -y.z;
                    }
                    let (x, y) = if rng.next_f32() < 0.5 {
                        (x, y)
                    } else {
                        (-x, -y)
                    };
                    if x.z.abs() < 1e-2 || y.z.abs() < 1e-2 {
                        continue;
                    }
                    let f_xy = b.eval(Vec2::ZERO, x, y).r() / y.z.abs() / ior(x).powi(2);
                    let f_yx = b.eval(Vec2::ZERO, y, x).r() / x.z.abs() / ior(y).powi(2);
                    assert!(
                        (f_xy - f_yx).abs() <= 1e-3 * f_xy.abs().max(1e-3),
                        "{x:?} {y:?}: {f_xy} vs {f_yx}"
                    );
                }
            }
        }
    }

    #[test]
    fn thindielectric_reflects_or_passes_straight_through() {
        let b = build(plugin("bsdf", "thindielectric"));
        let Bsdf::ThinDielectric(t) = &b else {
            panic!()
        };
        for wi in [dir(0.0, 0.0), dir(1.0, 0.5), -dir(0.5, 0.2)] {
            for i in 0..100 {
                let (d, _) = b
                    .sample_delta(Vec2::ZERO, wi, Vec2::new(i as f32 / 100.0, 0.5))
                    .unwrap();
                assert!(d.z * wi.z > 0.0 || (d + wi).length() < 1e-6);
            }
            let r = expected_delta(
                &b,
                wi,
                |d, w| if d.z * wi.z > 0.0 { w.r() as f64 } else { 0.0 },
            );
            let total = expected_delta(&b, wi, |_, w| w.r() as f64);
            assert!((total - 1.0).abs() < 1e-4);
            let want = t.reflectance(wi.z) as f64;
            assert!((r - want).abs() < 1e-4, "{r} vs {want}");
        }
        // Slab at normal incidence: R' = 2R / (1 + R).
        let r0 = ((t.eta - 1.0) / (t.eta + 1.0)).powi(2);
        assert!((t.reflectance(1.0) - 2.0 * r0 / (1.0 + r0)).abs() < 1e-6);
    }

    #[test]
    fn mask_scales_by_opacity() {
        let inner = with(
            plugin("bsdf", "diffuse"),
            "reflectance",
            Value::Rgb(Rgb::splat(0.8)),
        );
        let p = with(
            with_child(plugin("bsdf", "mask"), None, inner.clone()),
            "opacity",
            Value::Float(0.25),
        );
        let m = build(p);
        let d = build(inner);
        let (a, c) = (dir(0.3, 0.0), dir(0.9, 2.0));
        assert!((m.eval(Vec2::ZERO, a, c).r() - 0.25 * d.eval(Vec2::ZERO, a, c).r()).abs() < 1e-7);
        assert_eq!(m.opacity(Vec2::ZERO), 0.25);
        assert_eq!(d.opacity(Vec2::ZERO), 1.0);
        assert!((m.diffuse_reflectance(Vec2::ZERO).r() - 0.2).abs() < 1e-6);
        // Default opacity 0.5.
        let m = build(with_child(
            plugin("bsdf", "mask"),
            None,
            plugin("bsdf", "diffuse"),
        ));
        assert_eq!(m.opacity(Vec2::ZERO), 0.5);
        assert!(from_plugin(&plugin("bsdf", "mask"), &Diagnostics::new(false)).is_err());
    }

    #[test]
    fn unknown_types_fall_back_to_grey_diffuse() {
        let mut d = Diagnostics::new(false);
        d.quiet = true;
        let b = from_plugin(&plugin("bsdf", "hair"), &d).unwrap();
        assert_eq!(b.diffuse_reflectance(Vec2::ZERO), Rgb::splat(0.5));
        assert!(d.warnings()[0].contains("hair") && d.warnings()[0].contains("test.xml"));
        assert!(from_plugin(&plugin("bsdf", "hair"), &Diagnostics::new(true)).is_err());
        let bump = with_child(
            plugin("bsdf", "normalmap"),
            None,
            plugin("bsdf", "conductor"),
        );
        assert!(from_plugin(&bump, &d).unwrap().is_delta_only());
        assert!(!default_bsdf().is_delta_only());
    }

    #[test]
    fn textured_parameters_vary_with_uv() {
        let checker = with(
            with(
                plugin("texture", "checkerboard"),
                "color0",
                Value::Rgb(Rgb::splat(0.9)),
            ),
            "color1",
            Value::Rgb(Rgb::splat(0.1)),
        );
        let b = build(with_child(
            plugin("bsdf", "diffuse"),
            Some("reflectance"),
            checker,
        ));
        let (a, c) = (Vec3::Z, Vec3::Z);
        let v0 = b.eval(Vec2::new(0.25, 0.25), a, c).r();
        let v1 = b.eval(Vec2::new(0.75, 0.25), a, c).r();
        assert!((v0 - 0.9 / PI).abs() < 1e-6 && (v1 - 0.1 / PI).abs() < 1e-6);
    }
}
