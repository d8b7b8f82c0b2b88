//! The exact reference: every point light, one shadow ray each.

use super::{Integrator, SampleStats, ShadingPoint};
use crate::color::Rgb;
use crate::lights::{Incident, PointLights};
use crate::math::sampling::Rng;
use crate::math::{Ray, Vec3};
use crate::scene::Scene;

/// Shadow rays stop this far short of a light (relative to the distance), so that the
/// emitting surface an area-light sample lies on does not shadow itself.
pub const SHADOW_EPSILON: f32 = 1e-4;

pub struct Brute<'a> {
    pub lights: &'a PointLights,
}

/// M · G · V · I for one light, or `None` when it contributes nothing (counted shadow ray
/// included when one was cast).
pub fn contribution(
    scene: &Scene,
    sp: &ShadingPoint,
    inc: Option<Incident>,
    light_pos: Option<Vec3>,
    stats: &mut SampleStats,
) -> Rgb {
    let Some(inc) = inc else { return Rgb::ZERO };
    let bsdf = &scene.bsdfs[sp.bsdf];
    if !sp.same_side(inc.wi) && !bsdf.has_transmission() {
        return Rgb::ZERO;
    }
    let f = bsdf.eval(sp.uv, sp.to_view, sp.frame.to_local(inc.wi));
    let value = f * inc.value;
    if value.is_black() {
        return Rgb::ZERO;
    }
    stats.shadow_rays += 1;
    let o = sp.ray_origin(inc.wi);
    let (ray, t_max) = match light_pos {
        Some(y) => (Ray::new(o, y - o), 1.0 - SHADOW_EPSILON),
        None => (Ray::new(o, inc.wi), scene.ray_far()),
    };
    if scene.accel.occluded(&ray, t_max) {
        Rgb::ZERO
    } else {
        value
    }
}

impl Integrator for Brute<'_> {
    fn name(&self) -> &'static str {
        "brute"
    }

    fn shade(
        &self,
        scene: &Scene,
        sp: &ShadingPoint,
        _rng: &mut Rng,
        stats: &mut SampleStats,
    ) -> Rgb {
        let mut sum = Rgb::ZERO;
        for l in &self.lights.omni {
            sum += contribution(scene, sp, l.incident(sp.p), Some(l.position), stats);
        }
        for l in &self.lights.oriented {
            sum += contribution(scene, sp, l.incident(sp.p), Some(l.position), stats);
        }
        for l in &self.lights.directional {
            sum += contribution(scene, sp, l.incident(sp.p), None, stats);
        }
        stats.cut_size += self.lights.len() as u64;
        sum
    }
}
