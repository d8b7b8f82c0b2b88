//! The eye path: camera ray → delta surfaces → first non-specular surface (or out of the
//! scene, into the environment).

use crate::color::Rgb;
use crate::math::sampling::Rng;
use crate::math::{offset_origin, Frame, Ray, Vec2, Vec3};
use crate::scene::Scene;

/// Longest chain of delta bounces (and mask pass-throughs) followed before giving up.
const MAX_SPECULAR_CHAIN: usize = 32;

/// A surface point ready for shading.
#[derive(Clone, Copy, Debug)]
pub struct ShadingPoint {
    pub p: Vec3,
    /// Unit geometric normal (winding order, flipped by `flip_normals`).
    pub ng: Vec3,
    /// Shading frame (interpolated normal where the mesh has one).
    pub frame: Frame,
    pub uv: Vec2,
    /// Unit direction towards the viewer, in the shading frame.
    pub to_view: Vec3,
    /// World-space direction towards the viewer.
    pub to_view_world: Vec3,
    pub bsdf: usize,
    /// Throughput of the specular chain that led here.
    pub weight: Rgb,
    /// Time instant (index into the scene's instants; 0 without motion): shadow rays test the
    /// geometry at this instant and only lights present then shine on it.
    pub time: u32,
}

impl ShadingPoint {
    /// Origin for a ray leaving towards `dir` (offset to the side `dir` is on).
    pub fn ray_origin(&self, dir: Vec3) -> Vec3 {
        offset_origin(self.p, self.ng, dir)
    }
    /// True when `wi` (world) leaves on the same side of the geometric surface as the viewer;
    /// reflection-only BSDFs get nothing from the other side, whatever the shading normal says.
    pub fn same_side(&self, wi: Vec3) -> bool {
        self.ng.dot(wi) * self.ng.dot(self.to_view_world) > 0.0
    }
}

/// What an eye sample found: emission seen along the way and the shading point, if any.
#[derive(Clone, Copy, Debug, Default)]
pub struct EyeVertex {
    pub emitted: Rgb,
    pub shading: Option<ShadingPoint>,
}

/// A ray's first surface: position, unit geometric and shading normals, uv, shape index.
pub(crate) struct SurfaceHit {
    pub p: Vec3,
    pub ng: Vec3,
    pub ns: Vec3,
    pub uv: Vec2,
    pub shape: usize,
}

/// `time`: the instant whose geometry the ray sees.
pub(crate) fn surface(scene: &Scene, ray: &Ray, t_max: f32, time: u32) -> Option<SurfaceHit> {
    let (hit, mesh) = scene.intersect_at(ray, t_max, time)?;
    let tri = hit.tri as usize;
    let ng = mesh.face_normal(tri).try_normalize()?;
    let ns = mesh.shading_normal(tri, hit.b1, hit.b2);
    let uv = mesh.uv(tri, hit.b1, hit.b2);
    Some(SurfaceHit {
        p: ray.at(hit.t),
        ng,
        ns,
        uv,
        shape: hit.mesh as usize,
    })
}

/// Area emission seen from direction `to_view` at a hit (front side only, as Mitsuba).
fn emission(scene: &Scene, s: &SurfaceHit, to_view: Vec3) -> Rgb {
    match scene.shapes[s.shape].emitter {
        Some(e) if s.ng.dot(to_view) > 0.0 => match &scene.emitters[e] {
            crate::emitters::Emitter::Area(a) => a.radiance.eval(s.uv),
            _ => Rgb::ZERO,
        },
        _ => Rgb::ZERO,
    }
}

/// Radiance along a ray that leaves the scene: the environment, if there is one.
fn escaped(scene: &Scene, dir: Vec3) -> Rgb {
    scene.environment().map_or(Rgb::ZERO, |env| env.eval(dir))
}

/// Follows an eye ray (unit direction) to its first non-specular surface.
///
/// `time` is the sample's time instant: the geometry it sees and the instant its shading point
/// carries.
pub fn trace_eye(
    scene: &Scene,
    mut ray: Ray,
    mut t_max: f32,
    time: u32,
    rng: &mut Rng,
) -> EyeVertex {
    let mut out = EyeVertex::default();
    let mut weight = Rgb::ONE;
    for _ in 0..MAX_SPECULAR_CHAIN {
        let Some(s) = surface(scene, &ray, t_max, time) else {
            out.emitted += weight * escaped(scene, ray.d);
            break;
        };
        let to_view_world = -ray.d;
        out.emitted += weight * emission(scene, &s, to_view_world);
        let bsdf_index = scene.shapes[s.shape].bsdf;
        let bsdf = &scene.bsdfs[bsdf_index];
        let opacity = bsdf.opacity(s.uv);
        if opacity < 1.0 {
            // A `mask` is chosen stochastically: through it with probability 1 − α, else shaded.
            // Its eval already carries the factor α, which the 1/α here cancels.
            if rng.next_f32() >= opacity {
                ray = Ray::new(offset_origin(s.p, s.ng, ray.d), ray.d);
                t_max = f32::INFINITY;
                continue;
            }
            weight *= 1.0 / opacity;
        }
        let frame = Frame::from_normal(s.ns);
        let to_view = frame.to_local(to_view_world);
        if bsdf.is_delta_only() {
            let Some((wi, w)) = bsdf.sample_delta(s.uv, to_view, rng.next_2d()) else {
                break;
            };
            weight *= w;
            if weight.is_black() {
                break;
            }
            let d = frame.to_world(wi).normalize();
            ray = Ray::new(offset_origin(s.p, s.ng, d), d);
            t_max = f32::INFINITY;
            continue;
        }
        let sp = ShadingPoint {
            p: s.p,
            ng: s.ng,
            frame,
            uv: s.uv,
            to_view,
            to_view_world,
            bsdf: bsdf_index,
            weight,
            time,
        };
        // Mixed BSDFs (smooth plastic's coat) also reflect emitters through their delta lobe.
        if let Some((wi, w)) = bsdf.sample_delta(s.uv, to_view, rng.next_2d()) {
            let d = frame.to_world(wi).normalize();
            let r = Ray::new(offset_origin(s.p, s.ng, d), d);
            out.emitted += weight
                * w
                * match surface(scene, &r, f32::INFINITY, time) {
                    Some(s2) => emission(scene, &s2, -d),
                    None => escaped(scene, d),
                };
        }
        out.shading = Some(sp);
        break;
    }
    out
}
