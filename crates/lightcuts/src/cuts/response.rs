//! One light's contribution at a receiver, shared by the lightcut (`cut.rs`) and the product
//! cut (`product.rs`): its geometry by light type (VPLs with their distance clamp), M·G at
//! unit intensity, and the shadow ray that tests it.

use crate::color::Rgb;
use crate::integrators::brute::{unshadowed, visible};
use crate::integrators::bsdf_mis;
use crate::integrators::{SampleStats, ShadingPoint};
use crate::lights::{clamped_geometry, Geometry, PointLights};
use crate::lighttree::LightType;
use crate::math::{Ray, Vec3};
use crate::scene::Scene;

/// Geometry of light `index` of type `kind` seen from `x`, its position (`None` for
/// directional lights) and the VPL clamp ratio unclamped / clamped G (1 for other lights).
pub(crate) fn light_geometry(
    lights: &PointLights,
    kind: LightType,
    index: u32,
    x: Vec3,
) -> Option<(Geometry, Option<Vec3>, f32)> {
    let i = index as usize;
    match kind {
        LightType::Omni => {
            let l = &lights.omni[i];
            Some((l.geometry(x)?, Some(l.position), 1.0))
        }
        LightType::Oriented => {
            let l = &lights.oriented[i];
            Some((l.geometry(x)?, Some(l.position), 1.0))
        }
        LightType::Directional => Some((lights.directional[i].geometry(x)?, None, 1.0)),
        LightType::Indirect => {
            let l = &lights.indirect[i];
            let (g, unclamped) = clamped_geometry(l, x, lights.indirect_min_dist2)?;
            Some((g, Some(l.position), unclamped / g.g))
        }
        LightType::Volume => {
            let l = &lights.volume[i];
            let (g, unclamped) = l.clamped_geometry(x, lights.indirect_min_dist2)?;
            Some((g, Some(l.position), unclamped / g.g))
        }
    }
}

/// M·G at unit intensity of light `index` at `sp` without its shadow ray, the ray that
/// would test it, and the VPL clamp ratio; `None` where M·G is zero.
pub(crate) fn light_unshadowed(
    scene: &Scene,
    lights: &PointLights,
    sp: &ShadingPoint,
    kind: LightType,
    index: u32,
) -> Option<(Rgb, (Ray, f32), f32)> {
    let (geom, pos, ratio) = light_geometry(lights, kind, index, sp.p)?;
    let (mut mg, ray) = unshadowed(scene, sp, Some(geom), pos)?;
    // Area and environment lights share sharp glossy receivers with BSDF samples.
    if lights.mis.is_on() {
        mg = bsdf_mis::weighted_mg(scene, lights, sp, kind, index as usize, &geom, mg);
        if mg.is_black() {
            return None;
        }
    }
    if kind == LightType::Omni && !lights.omni_tint_index.is_empty() {
        mg *= lights.omni_tint(index as usize, sp.p);
        if mg.is_black() {
            return None;
        }
    }
    Some((mg, ray, ratio))
}

/// [`light_unshadowed`] with its shadow ray cast: (M·G·V, clamp ratio, what the ray found;
/// `None` where M·G is zero and no ray was cast).
pub(crate) fn light_response(
    scene: &Scene,
    lights: &PointLights,
    sp: &ShadingPoint,
    kind: LightType,
    index: u32,
    stats: &mut SampleStats,
) -> (Rgb, f32, Option<Rgb>) {
    match light_unshadowed(scene, lights, sp, kind, index) {
        Some((mg, ray, ratio)) => {
            let v = visible(scene, sp, ray, stats);
            (mg * v, ratio, Some(v))
        }
        None => (Rgb::ZERO, 1.0, None),
    }
}
