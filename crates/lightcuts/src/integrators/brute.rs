//! The exact reference: every point light, one shadow ray each.

use super::{Integrator, SampleStats, ShadingPoint};
use crate::color::Rgb;
use crate::cuts::response::light_response;
use crate::lights::{
    clamped_geometry, Geometry, LightTimes, OrientedLight, PointLights, VplVertices,
};
use crate::lighttree::LightType::{Directional, Oriented};
use crate::math::sampling::Rng;
use crate::math::{Ray, Vec3};
use crate::scene::Scene;

/// Shadow rays stop this far short of a light (relative to the distance), so that the
/// emitting surface an area-light sample lies on does not shadow itself.
pub const SHADOW_EPSILON: f32 = 1e-4;

pub struct Brute<'a> {
    pub lights: &'a PointLights,
}

/// M · G · V of one light at unit intensity (per channel, M is coloured), casting the shadow
/// ray only when M·G is non-zero. `light_pos` is `None` for directional lights.
pub fn response(
    scene: &Scene,
    sp: &ShadingPoint,
    geom: Option<Geometry>,
    light_pos: Option<Vec3>,
    stats: &mut SampleStats,
) -> Rgb {
    let Some((mg, ray)) = unshadowed(scene, sp, geom, light_pos) else {
        return Rgb::ZERO;
    };
    mg * visible(scene, sp, ray, stats)
}

/// Casts one shadow ray from `sp` (as [`unshadowed`] built it), counting it: the fraction of
/// light that arrives per channel (0 blocked, 1 free; in between through media), see
/// [`Scene::transmittance`]. The ray starts in `sp`'s medium.
pub fn visible(
    scene: &Scene,
    sp: &ShadingPoint,
    (ray, t_max): (Ray, f32),
    stats: &mut SampleStats,
) -> Rgb {
    stats.shadow_rays += 1;
    scene.transmittance(&ray, t_max, sp.time, sp.medium)
}

/// M · G of one light at unit intensity and the shadow ray (with its t_max) that would test
/// its visibility; `None` where M·G is zero.
pub fn unshadowed(
    scene: &Scene,
    sp: &ShadingPoint,
    geom: Option<Geometry>,
    light_pos: Option<Vec3>,
) -> Option<(Rgb, (Ray, f32))> {
    let geom = geom?;
    let bsdf = &scene.bsdfs[sp.bsdf];
    if !sp.same_side(geom.wi) && !bsdf.has_transmission() {
        return None;
    }
    let mg = bsdf.eval(sp.uv, sp.to_view, sp.frame.to_local(geom.wi)) * geom.g;
    if mg.is_black() {
        return None;
    }
    let o = sp.ray_origin(geom.wi);
    let ray = match light_pos {
        Some(y) => (Ray::new(o, y - o), 1.0 - SHADOW_EPSILON),
        None => (Ray::new(o, geom.wi), scene.ray_far()),
    };
    Some((mg, ray))
}

/// [`response`] of a VPL with its G clamped at `min_dist2`, and the ratio unclamped / clamped
/// G (≥ 1; 1 where the clamp did nothing), from which the energy the clamp removed follows.
pub fn indirect_response(
    scene: &Scene,
    sp: &ShadingPoint,
    l: &OrientedLight,
    min_dist2: f32,
    stats: &mut SampleStats,
) -> (Rgb, f32) {
    let Some((geom, unclamped)) = clamped_geometry(l, sp.p, min_dist2) else {
        return (Rgb::ZERO, 1.0);
    };
    let r = response(scene, sp, Some(geom), Some(l.position), stats);
    (r, unclamped / geom.g)
}

/// Adds an indirect estimate and what its clamp removed to the sample's counters.
pub fn count_indirect(stats: &mut SampleStats, estimate: Rgb, clamp_ratio: f32) {
    let lum = estimate.luminance();
    stats.indirect += lum;
    stats.clamped += lum * (clamp_ratio - 1.0);
}

/// The VPLs of `list` present at instant `time` (`times` as in `PointLights::times`) whose
/// particle vertex (`vertices`, as in `PointLights::vpl_vertex`) is at most `deepest`.
fn present<'l, L>(
    list: &'l [L],
    (times, time): (&'l [u32], u32),
    (vertices, deepest): (&'l [u16], usize),
) -> impl Iterator<Item = &'l L> {
    list.iter()
        .enumerate()
        .filter(move |(i, _)| {
            LightTimes::present(times, *i, time) && VplVertices::of(vertices, *i) <= deepest
        })
        .map(|(_, l)| l)
}

impl Integrator for Brute<'_> {
    fn name(&self) -> &'static str {
        "brute"
    }

    fn shade(
        &self,
        scene: &Scene,
        sp: &ShadingPoint,
        rng: &mut Rng,
        stats: &mut SampleStats,
    ) -> Rgb {
        // The BSDF samples' share of the shared lights and the caustics first (the same draws
        // as lightcuts').
        let shared = super::bsdf_mis::bsdf_samples(scene, self.lights, sp, rng, stats);
        let caustic =
            super::caustics::caustic_samples(scene, &self.lights.caustics, sp, rng, stats);
        shared + caustic + self.shade_points(scene, sp, stats)
    }
}

impl Brute<'_> {
    /// The exact sum over the point lights alone (area and environment lights weighted by their MIS share;
    /// the BSDF samples' share is the caller's).
    pub fn shade_points(&self, scene: &Scene, sp: &ShadingPoint, stats: &mut SampleStats) -> Rgb {
        let mut sum = Rgb::ZERO;
        // Only the lights that exist at the sample's instant (all of them without motion).
        let (ls, times, t) = (self.lights, &self.lights.times, sp.time);
        for (i, l) in ls.omni.iter().enumerate() {
            if !LightTimes::present(&times.omni, i, t) {
                continue;
            }
            let tint = ls.omni_tint(i, sp.p);
            if tint.is_black() {
                continue;
            }
            sum += response(scene, sp, l.geometry(sp.p), Some(l.position), stats)
                * (l.intensity * tint);
        }
        // Area and environment lights through the cuts' own light response, which weights
        // their share at sharp glossy receivers as the cuts do.
        for (i, l) in ls.oriented.iter().enumerate() {
            if LightTimes::present(&times.oriented, i, t) {
                sum += light_response(scene, ls, sp, Oriented, i as u32, stats).0 * l.intensity;
            }
        }
        for (i, l) in ls.directional.iter().enumerate() {
            if LightTimes::present(&times.directional, i, t) {
                sum += light_response(scene, ls, sp, Directional, i as u32, stats).0 * l.intensity;
            }
        }
        let min_d2 = self.lights.indirect_min_dist2;
        // Behind delta bounces, with a bounded max_depth, only the VPLs that keep the path short
        // enough (as `LightTrees::for_eye_vertex`).
        let deepest = ls.vpl_vertex.deepest_at(sp.eye_vertex);
        let at = (&times.indirect[..], t);
        for l in present(&ls.indirect, at, (&ls.vpl_vertex.indirect, deepest)) {
            let (r, ratio) = indirect_response(scene, sp, l, min_d2, stats);
            let v = r * l.intensity;
            count_indirect(stats, v, ratio);
            sum += v;
        }
        let at = (&times.volume[..], t);
        for l in present(&ls.volume, at, (&ls.vpl_vertex.volume, deepest)) {
            let Some((geom, unclamped)) = l.clamped_geometry(sp.p, min_d2) else {
                continue;
            };
            let v = response(scene, sp, Some(geom), Some(l.position), stats) * l.intensity;
            count_indirect(stats, v, unclamped / geom.g);
            sum += v;
        }
        stats.cut_size += self.lights.len() as u64;
        sum
    }
}
