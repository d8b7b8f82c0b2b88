//! Multiple importance sampling at sharp glossy receivers: the point lights of area lights
//! and environment maps against BSDF samples (Veach's balance heuristic).
//!
//! Why: an area light becomes n fixed points, shared by every pixel, and an environment map
//! n directional lights. A microfacet lobe narrower than their spacing (a polished plate
//! reflecting a large lamp, a gold sphere reflecting the sky) sees them one by one: a dotted
//! highlight, which the exact sum over the points has too, so no cut can remove it; and the
//! cut must resolve single lights, since the bounds only know the lobe's peak. So at a
//! receiver with a sharp microfacet lobe (α ≤ [`MAX_ALPHA`]) those lights are shared out:
//! each point light counts its lobe term with w_L = p_L / (p_L + N p_B), and each of N BSDF
//! samples that reaches an area emitter or escapes to the environment with
//! w_B = N p_B / (p_L + N p_B), where
//! - p_L is the density, per solid angle, of *one* sample of the emitter: d² / (A cos θ_l)
//!   for an area light (uniform over its surface), the map's sampling density for an
//!   environment. The point set is weighted as a single light sample (as Mitsuba's `direct`
//!   weighs its one emitter sample), so sharp lobes on large lights go to the BSDF samples
//!   and small lights stay with the points;
//! - p_B is the density of the BSDF sampler (visible GGX normals,
//!   [`MicrofacetDistribution::sample_visible_ggx`]).
//!
//! The weights sum to one in every direction, so the sum is still the lights' integral (what
//! the points converge to). Point and spot lights, the sun, `directional` emitters and VPLs
//! are not shared (BSDF samples cannot hit them).
//!
//! **Bound.** w_L ≤ p_L / p_B, so a light's term I · G · M · w_L is at most I · (p_L G) · M /
//! p_B ≤ I p_L' · W, where p_L' = p_L G is 1 / A for an area light (G = cos θ_l / d²) and p_L
//! for an environment's (G = 1), and W bounds the lobe's sample weight M / p_B
//! ([`Lobe::weight_bound`]). A cluster's terms sum to at most W ⊙ I_C · max p_L' whatever its
//! distances and directions ([`area_bound`]), and so does any of its lights' estimate I_C ·
//! (term / I) — the representative's (the plain sum W ⊙ Σ I p_L' would not hold a
//! representative of larger p_L', one reason environment clusters, whose p_L' varies, were
//! 8% off brute force). Inside a sharp lobe this bound is far tighter than the material bound,
//! and cuts stay small there.

use crate::bsdfs::fresnel::reflect_about;
use crate::bsdfs::{Bsdf, MicrofacetDistribution, MicrofacetType};
use crate::color::Rgb;
use crate::integrators::brute::SHADOW_EPSILON;
use crate::integrators::eye_path::surface_past_null;
use crate::integrators::{SampleStats, ShadingPoint};
use crate::lights::{Geometry, PointLights};
use crate::lighttree::LightType;
use crate::math::sampling::Rng;
use crate::math::{Ray, Vec2, Vec3};
use crate::scene::Scene;

/// D_Beckmann / D_GGX at equal α peaks at 4/e (at tan²θ (cos²φ/α_u² + sin²φ/α_v²) = 1).
const BECKMANN_OVER_GGX: f32 = 1.471_518; // 4 / e, rounded up

/// Lobes up to this roughness (the larger α) share the lights. Rougher ones are wide enough
/// for the points (Veach's α 0.1 plate under 1024 area points, a copper sphere of α 0.1 under
/// 4096 environment points: no dots), and BSDF samples would only add their noise there.
pub const MAX_ALPHA: f32 = 0.075;

/// What the MIS needs of the point lights: the BSDF sample count and the densities the
/// points were drawn with. `bsdf_samples` 0: off, the points carry the lights alone.
#[derive(Clone, Debug, Default)]
pub struct LightMis {
    pub bsdf_samples: u32,
    /// Per oriented light, 1 / area of its emitter (at its instant).
    pub inv_area: Vec<f32>,
    /// Per shape, the area of its emitter's surface per instant (one entry for a static
    /// shape, none for a shape without an area emitter or without points).
    pub shape_area: Vec<Vec<f32>>,
    /// Per directional light, the density its environment map drew it with (0 for the sun
    /// and `directional` emitters, which stay with their lights).
    pub dir_pdf: Vec<f32>,
    /// The environment's density, for BSDF samples that escape.
    pub env: Option<crate::lights::environment::EnvironmentDensity>,
}

impl LightMis {
    pub fn is_on(&self) -> bool {
        self.bsdf_samples > 0 && (!self.inv_area.is_empty() || self.env.is_some())
    }
    fn area_of(&self, shape: usize, time: u32) -> Option<f32> {
        let a = self.shape_area.get(shape)?;
        let x = *a.get(time as usize).or(a.first())?;
        (x > 0.0).then_some(x)
    }
}

/// A receiver's microfacet lobe that shares area and environment lights: its distribution at the
/// receiver, whether the BSDF's back side is seen (a two-sided wrapper mirrors the frame),
/// and the bound of its sample weight.
#[derive(Clone, Copy, Debug)]
pub struct Lobe {
    dist: MicrofacetDistribution,
    flip: bool,
    weight_max: Rgb,
    /// True when the lobe is the whole BSDF (a conductor), false for a plastic's coat over
    /// its diffuse base (which the points keep alone).
    whole: bool,
}

fn flip(v: Vec3) -> Vec3 {
    Vec3::new(v.x, v.y, -v.z)
}

impl Lobe {
    /// The lobe of `bsdf` seen from `to_view` (local frame): a `roughconductor`'s, or a
    /// `roughplastic`'s coat (also inside `twosided`), of roughness up to [`MAX_ALPHA`];
    /// `None` for every other BSDF.
    pub fn of(bsdf: &Bsdf, uv: Vec2, to_view: Vec3) -> Option<Lobe> {
        // M / p_B = s F (D / D_GGX) (G / G1_GGX(wo)) with F ≤ 1 (conductor and dielectric
        // Fresnel alike) and G ≤ G1(wo).
        let lobe = |dist: MicrofacetDistribution, s: Rgb, whole: bool| {
            if dist.alpha_u.max(dist.alpha_v) > MAX_ALPHA {
                return None;
            }
            let ratio = match dist.kind {
                MicrofacetType::Ggx => 1.0,
                MicrofacetType::Beckmann => BECKMANN_OVER_GGX,
            };
            let g1 = dist.g1(to_view, Vec3::Z) / dist.as_ggx().g1(to_view, Vec3::Z);
            g1.is_finite().then(|| Lobe {
                dist,
                flip: false,
                weight_max: s * (ratio * g1 * 1.0001),
                whole,
            })
        };
        match bsdf {
            Bsdf::RoughConductor(b) if to_view.z > 0.0 => {
                lobe(b.roughness.at(uv), b.specular_reflectance.eval(uv), true)
            }
            Bsdf::RoughPlastic(b) if to_view.z > 0.0 => {
                lobe(b.distribution, b.specular_reflectance.eval(uv), false)
            }
            Bsdf::TwoSided(b) if to_view.z > 0.0 => Lobe::of(&b.front, uv, to_view),
            Bsdf::TwoSided(b) if to_view.z < 0.0 => {
                Lobe::of(&b.back, uv, flip(to_view)).map(|l| Lobe { flip: true, ..l })
            }
            _ => None,
        }
    }

    /// True when the lobe is all of the BSDF (then [`area_bound`] bounds a cluster's terms).
    pub fn is_whole(&self) -> bool {
        self.whole
    }

    fn local(&self, v: Vec3) -> Vec3 {
        if self.flip {
            flip(v)
        } else {
            v
        }
    }

    /// Density per solid angle with which the BSDF sampler picks `to_light` (local frame).
    pub fn pdf(&self, to_view: Vec3, to_light: Vec3) -> f32 {
        let (wo, wi) = (self.local(to_view), self.local(to_light));
        if wi.z <= 0.0 {
            return 0.0;
        }
        let Some(h) = (wo + wi).try_normalize() else {
            return 0.0;
        };
        let c = wo.dot(h);
        if c <= 0.0 {
            return 0.0;
        }
        self.dist.pdf_visible_ggx(wo, h) / (4.0 * c)
    }

    /// w_L of a point light towards `to_light` (local frame) whose emitter's one-sample
    /// density there is `p_l`, against `n` BSDF samples.
    pub fn light_weight(&self, to_view: Vec3, to_light: Vec3, p_l: f32, n: u32) -> f32 {
        let p_b = n as f32 * self.pdf(to_view, to_light);
        if !(p_b > 0.0) {
            return 1.0;
        }
        if !p_l.is_finite() {
            return 0.0;
        }
        p_l / (p_l + p_b)
    }

    /// Bound of eval(to_view, ω) / pdf(ω) over all ω, per channel.
    pub fn weight_bound(&self) -> Rgb {
        self.weight_max
    }

    /// A direction drawn with [`pdf`](Self::pdf) (local frame), `None` below the surface.
    fn sample(&self, to_view: Vec3, u: Vec2) -> Option<Vec3> {
        let wo = self.local(to_view);
        let m = self.dist.sample_visible_ggx(wo, u);
        let wi = reflect_about(wo, m);
        (wi.z > 0.0).then(|| self.local(wi))
    }
}

/// The lobe at `sp` when lights are shared there (MIS on, a glossy receiver).
#[inline]
pub fn lobe_at(lights: &PointLights, sp: &ShadingPoint) -> Option<Lobe> {
    sp.lobe.filter(|_| lights.mis.is_on())
}

/// The part of `eval` that the lobe of [`Lobe::of`] stands for: all of a rough conductor's,
/// a rough plastic's coat.
pub fn lobe_eval(bsdf: &Bsdf, uv: Vec2, to_view: Vec3, to_light: Vec3) -> Rgb {
    match bsdf {
        Bsdf::RoughConductor(b) => b.eval(uv, to_view, to_light),
        Bsdf::RoughPlastic(b) => b.eval_specular(uv, to_view, to_light),
        Bsdf::TwoSided(b) if to_view.z > 0.0 => lobe_eval(&b.front, uv, to_view, to_light),
        Bsdf::TwoSided(b) if to_view.z < 0.0 => {
            lobe_eval(&b.back, uv, flip(to_view), flip(to_light))
        }
        _ => Rgb::ZERO,
    }
}

/// The density, per solid angle, of one sample of the emitter that light `index` of type
/// `kind` stands for, seen with `geom`: `None` where the light is not shared.
fn light_density(
    lights: &PointLights,
    kind: LightType,
    index: usize,
    geom: &Geometry,
) -> Option<f32> {
    match kind {
        // G = cos θ_l / d², so p_L = d² / (A cos θ_l) = (1 / A) / G.
        LightType::Oriented => lights.mis.inv_area.get(index).map(|&a| a / geom.g),
        LightType::Directional => lights.mis.dir_pdf.get(index).copied().filter(|&p| p > 0.0),
        _ => None,
    }
}

/// M·G of light `index` of type `kind` at `sp` (`mg`, seen with `geom`) with its lobe part
/// weighted by w_L: `mg` itself where the light is not shared (not an area or environment
/// light, or no sharp lobe at `sp`).
#[allow(clippy::too_many_arguments)]
pub fn weighted_mg(
    scene: &Scene,
    lights: &PointLights,
    sp: &ShadingPoint,
    kind: LightType,
    index: usize,
    geom: &Geometry,
    mg: Rgb,
) -> Rgb {
    let Some(lobe) = lobe_at(lights, sp) else {
        return mg;
    };
    let Some(p_l) = light_density(lights, kind, index, geom) else {
        return mg;
    };
    let to_light = sp.frame.to_local(geom.wi);
    let n = lights.mis.bsdf_samples;
    let w = lobe.light_weight(sp.to_view, to_light, p_l, n);
    if w >= 1.0 {
        return mg;
    }
    if lobe.is_whole() {
        return mg * w;
    }
    let part = lobe_eval(&scene.bsdfs[sp.bsdf], sp.uv, sp.to_view, to_light) * geom.g;
    let m = mg - part * (1.0 - w);
    Rgb::new(m.r().max(0.0), m.g().max(0.0), m.b().max(0.0))
}

/// Bound of Σ w_L · (light term) over a cluster of shared lights, and of its
/// representative's estimate, at a receiver with `lobe`: `radiance_sum` is the cluster's
/// intensity times the largest p_L' below it, or any larger value (see the module notes).
pub fn area_bound(lobe: &Lobe, radiance_sum: Rgb) -> Rgb {
    lobe.weight_bound() * radiance_sum
}

/// The BSDF samples' share of the lights at `sp`: N samples of the lobe, each that reaches
/// an area emitter's front or the environment weighted by w_B (zero where nothing is shared;
/// no random numbers are drawn then). The rays count as shadow rays.
pub fn bsdf_samples(
    scene: &Scene,
    lights: &PointLights,
    sp: &ShadingPoint,
    rng: &mut Rng,
    stats: &mut SampleStats,
) -> Rgb {
    let Some(lobe) = lobe_at(lights, sp) else {
        return Rgb::ZERO;
    };
    let n = lights.mis.bsdf_samples;
    let bsdf = &scene.bsdfs[sp.bsdf];
    let mut sum = Rgb::ZERO;
    for _ in 0..n {
        let u = rng.next_2d();
        let Some(wi) = lobe.sample(sp.to_view, u) else {
            continue;
        };
        let pdf = lobe.pdf(sp.to_view, wi);
        let f = lobe_eval(bsdf, sp.uv, sp.to_view, wi);
        let dir = sp.frame.to_world(wi);
        if !(pdf > 0.0) || f.is_black() || !sp.same_side(dir) {
            continue;
        }
        stats.shadow_rays += 1;
        let Some((radiance, p_l)) = emitter_hit(scene, lights, sp, dir) else {
            continue;
        };
        let p_b = n as f32 * pdf;
        let w = p_b / (p_l + p_b);
        sum += f * radiance * (w / pdf);
    }
    sum * (1.0 / n as f32)
}

/// What a BSDF ray from `sp` along unit `dir` finds of the shared lights: the radiance of
/// the area emitter it reaches (front side) or of the environment it escapes to, times what
/// lies between as a shadow ray finds it (media, null surfaces), and the one-sample density
/// p_L of that emitter in that direction.
fn emitter_hit(
    scene: &Scene,
    lights: &PointLights,
    sp: &ShadingPoint,
    dir: Vec3,
) -> Option<(Rgb, f32)> {
    let r = Ray::new(sp.ray_origin(dir), dir);
    let Some(s) = surface_past_null(scene, &r, sp.time) else {
        // Escaped: the environment, where its lights are shared.
        let p_l = lights.mis.env.as_ref()?.pdf(dir);
        let radiance = scene.environment()?.eval(dir);
        if radiance.is_black() || !(p_l > 0.0) {
            return None;
        }
        let between = scene.transmittance(&r, scene.ray_far(), sp.time, sp.medium);
        return Some((radiance * between, p_l));
    };
    let e = scene.shapes[s.shape].emitter?;
    let crate::emitters::Emitter::Area(a) = &scene.emitters[e] else {
        return None;
    };
    let cos_l = -s.ng.dot(dir);
    let area = lights.mis.area_of(s.shape, sp.time)?;
    let radiance = a.radiance.eval(s.uv);
    if cos_l <= 0.0 || radiance.is_black() {
        return None;
    }
    let between = scene.transmittance(&r, s.t * (1.0 - SHADOW_EPSILON), sp.time, sp.medium);
    Some((radiance * between, s.t * s.t / (area * cos_l)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdfs::{ConductorIor, RoughConductor, RoughPlastic, Roughness, TwoSided};
    use crate::textures::Texture;

    fn conductor(kind: MicrofacetType, au: f32, av: f32) -> Bsdf {
        Bsdf::RoughConductor(RoughConductor {
            // Gold-like: Fresnel below one, coloured.
            ior: ConductorIor {
                eta: Texture::Constant(Rgb::new(0.14, 0.42, 1.37)),
                k: Texture::Constant(Rgb::new(3.98, 2.38, 1.6)),
            },
            specular_reflectance: Texture::Constant(Rgb::new(1.0, 0.9, 0.8)),
            roughness: Roughness {
                kind,
                alpha_u: Texture::Constant(Rgb::splat(au)),
                alpha_v: Texture::Constant(Rgb::splat(av)),
                sample_visible: true,
            },
        })
    }

    fn random_dir(rng: &mut Rng, min_z: f32) -> Vec3 {
        loop {
            let v = Vec3::new(
                rng.next_f32() * 2.0 - 1.0,
                rng.next_f32() * 2.0 - 1.0,
                rng.next_f32() * 2.0 - 1.0,
            );
            if let Some(v) = v.try_normalize() {
                if v.z > min_z {
                    return v;
                }
            }
        }
    }

    fn lobes() -> Vec<Bsdf> {
        let mut v = Vec::new();
        for kind in [MicrofacetType::Beckmann, MicrofacetType::Ggx] {
            for (au, av) in [(0.003, 0.003), (0.02, 0.02), (0.07, 0.07), (0.01, 0.07)] {
                v.push(conductor(kind, au, av));
            }
            for a in [0.005, 0.05, 0.07] {
                v.push(Bsdf::RoughPlastic(RoughPlastic::new(
                    Texture::Constant(Rgb::new(0.07, 0.09, 0.13)),
                    Texture::Constant(Rgb::ONE),
                    MicrofacetDistribution::isotropic(kind, a),
                    2.0,
                    false,
                )));
            }
        }
        v
    }

    /// The sampler's weight eval / pdf never exceeds [`Lobe::weight_bound`] (what the area
    /// bound stands on), for both distributions, views from normal to grazing, and the
    /// back side of a two-sided wrapper.
    #[test]
    fn sample_weights_stay_within_the_bound() {
        let mut rng = Rng::new(1, 2);
        let uv = Vec2::new(0.5, 0.5);
        for bsdf in lobes() {
            let two = Bsdf::TwoSided(Box::new(TwoSided {
                front: bsdf.clone(),
                back: bsdf.clone(),
            }));
            for _ in 0..200 {
                let mut to_view = random_dir(&mut rng, 0.01);
                let b = if rng.next_f32() < 0.5 {
                    &bsdf
                } else {
                    to_view = flip(to_view);
                    &two
                };
                let lobe = Lobe::of(b, uv, to_view).expect("a rough conductor lobe");
                let w_max = lobe.weight_bound();
                for _ in 0..50 {
                    let Some(wi) = lobe.sample(to_view, rng.next_2d()) else {
                        continue;
                    };
                    let pdf = lobe.pdf(to_view, wi);
                    assert!(pdf > 0.0, "{to_view:?} {wi:?}");
                    let w = lobe_eval(b, uv, to_view, wi) * (1.0 / pdf);
                    for (got, max) in [(w.r(), w_max.r()), (w.g(), w_max.g()), (w.b(), w_max.b())] {
                        assert!(got <= max, "{b:?}: weight {got} over bound {max}");
                    }
                }
            }
        }
    }

    /// Lobes rougher than [`MAX_ALPHA`] and BSDFs without a lobe keep the points alone.
    #[test]
    fn only_sharp_lobes_share_the_area_lights() {
        let uv = Vec2::new(0.5, 0.5);
        let v = Vec3::new(0.3, 0.1, 0.9).normalize();
        assert!(Lobe::of(&conductor(MicrofacetType::Ggx, 0.05, 0.05), uv, v).is_some());
        assert!(Lobe::of(&conductor(MicrofacetType::Ggx, 0.05, 0.3), uv, v).is_none());
        assert!(Lobe::of(&conductor(MicrofacetType::Beckmann, 0.2, 0.2), uv, v).is_none());
        assert!(Lobe::of(&crate::bsdfs::default_bsdf(), uv, v).is_none());
        // One-sided from below: nothing.
        assert!(Lobe::of(&conductor(MicrofacetType::Ggx, 0.05, 0.05), uv, flip(v)).is_none());
    }

    /// The clusters' MIS bound as the cut uses it, W ⊙ I_C · max p_L': for random receivers
    /// and random clusters of area lights (positions, normals, intensities; one emitter's
    /// area, or mixed ones), it holds Σ I · G · M · w_L, and also each light's estimate of
    /// the cluster as a representative, I_C ⊙ (its term / I) — and it is not vacuous: inside
    /// sharp lobes it is far below the unweighted sum.
    #[test]
    fn area_bound_never_underestimates() {
        let mut rng = Rng::new(3, 4);
        let uv = Vec2::new(0.5, 0.5);
        let mut tighter = 0;
        for bsdf in lobes() {
            for _ in 0..100 {
                let to_view = random_dir(&mut rng, 0.02);
                let lobe = Lobe::of(&bsdf, uv, to_view).unwrap();
                let n = 1 + rng.next_u32() % 3;
                // A cluster around a point near the mirror direction (where the lobe peaks)
                // or anywhere above the receiver.
                let mirror = Vec3::new(-to_view.x, -to_view.y, to_view.z);
                let centre = if rng.next_f32() < 0.5 {
                    mirror
                } else {
                    random_dir(&mut rng, 0.05)
                } * (0.5 + 5.0 * rng.next_f32());
                let one_emitter = rng.next_f32() < 0.5;
                let emitter_inv_area = 1.0 / (0.01 + 3.0 * rng.next_f32());
                let mut lights = Vec::new();
                for _ in 0..20 {
                    let p = centre + random_dir(&mut rng, -1.0) * (0.3 * rng.next_f32());
                    let normal = random_dir(&mut rng, -1.0);
                    let intensity = Rgb::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 10.0;
                    let inv_area = if one_emitter {
                        emitter_inv_area
                    } else {
                        1.0 / (0.01 + 3.0 * rng.next_f32())
                    };
                    lights.push((p, normal, intensity, inv_area));
                }
                let i_c = lights.iter().fold(Rgb::ZERO, |a, l| a + l.2);
                let p_max = lights.iter().fold(0.0f32, |a, l| a.max(l.3));
                let bound = area_bound(&lobe, i_c * p_max);
                let within = |x: Rgb, what: &str| {
                    for (w, b) in [(x.r(), bound.r()), (x.g(), bound.g()), (x.b(), bound.b())] {
                        assert!(
                            w <= b * (1.0 + 1e-5),
                            "{bsdf:?} n {n}, {what}: {w} over {b}"
                        );
                    }
                };
                let (mut weighted, mut plain) = (Rgb::ZERO, Rgb::ZERO);
                for &(p, normal, intensity, inv_area) in &lights {
                    let d2 = p.length_squared();
                    let wi = p * (1.0 / d2.sqrt());
                    let cos_l = -normal.dot(wi);
                    if cos_l <= 0.0 || wi.z <= 0.0 {
                        continue;
                    }
                    let g = cos_l / d2;
                    let mg = lobe_eval(&bsdf, uv, to_view, wi) * g;
                    let w = lobe.light_weight(to_view, wi, inv_area / g, n);
                    plain += intensity * mg;
                    weighted += intensity * mg * w;
                    within(i_c * mg * w, "a representative's estimate");
                }
                within(weighted, "the cluster's sum");
                tighter += usize::from(bound.luminance() < 0.1 * plain.luminance());
            }
        }
        assert!(
            tighter > 20,
            "the bound is tighter than the plain sum only {tighter} times"
        );
    }
}
