//! Shadow rays through media and `null` surfaces: the transmittance between two points.

use crate::bsdfs::Bsdf;
use crate::color::Rgb;
use crate::math::{offset_origin, Ray, Vec3};
use crate::scene::Scene;

/// Null surfaces a shadow ray crosses before it is declared blocked (guards against rays
/// trapped in degenerate geometry).
const MAX_CROSSINGS: usize = 64;

/// True when `shape` has the `null` BSDF: rays pass it untouched.
pub fn is_null(scene: &Scene, shape: usize) -> bool {
    matches!(scene.bsdfs[scene.shapes[shape].bsdf], Bsdf::Null)
}

/// Transmittance along `ray` over (0, t_max) (units of `ray.d`) for a ray starting in
/// `medium`: 0 where a surface other than `null` is in the way, else the product of
/// exp(−σ_t · length) over the medium segments between the null surfaces it crosses (each
/// crossing of a medium transition switches the medium, as Mitsuba).
pub fn transmittance(scene: &Scene, ray: &Ray, t_max: f32, time: u32, medium: Option<u32>) -> Rgb {
    let media = &scene.media;
    // Attenuation in medium `m` between two points.
    let segment = |m: Option<u32>, a: Vec3, b: Vec3| {
        media
            .get(m)
            .map_or(Rgb::ONE, |md| md.model.transmittance((b - a).length()))
    };
    if !media.has_null {
        // Every surface blocks: one occlusion query, then the start medium all the way.
        if scene.occluded_at(ray, t_max, time) {
            return Rgb::ZERO;
        }
        return segment(medium, ray.o, ray.at(t_max));
    }
    // The end stays fixed while the origin hops over null surfaces: each hop's offset must
    // not eat the margin that keeps the ray short of the light's own surface.
    // Segments are measured between the crossing points themselves, not the offset origins.
    let (end, dir) = (ray.at(t_max), ray.d);
    let mut last = ray.o;
    let (mut ray, mut t_left, mut medium, mut tr) = (*ray, t_max, medium, Rgb::ONE);
    for _ in 0..MAX_CROSSINGS {
        let Some((hit, mesh)) = scene.intersect_at(&ray, t_left, time) else {
            return tr * segment(medium, last, end);
        };
        let shape = hit.mesh as usize;
        if !is_null(scene, shape) {
            return Rgb::ZERO;
        }
        let p = ray.at(hit.t);
        tr *= segment(medium, last, p);
        last = p;
        if tr.is_black() {
            return Rgb::ZERO;
        }
        let Some(ng) = mesh.face_normal(hit.tri as usize).try_normalize() else {
            return Rgb::ZERO;
        };
        medium = media.after_crossing(shape, ng, ray.d, medium);
        let o = offset_origin(p, ng, ray.d);
        if !((end - o).dot(dir) > 0.0) {
            // The hop went past the end: nothing left to cross.
            return tr;
        }
        ray = Ray::new(o, end - o);
        t_left = 1.0;
    }
    Rgb::ZERO
}
