//! The eye path: camera ray → delta surfaces → first non-specular surface (or out of the
//! scene, into the environment), tracking the medium it travels in: every segment inside a
//! medium leaves volume gather points ([`volume_points`]) and attenuates what lies beyond.

use crate::bsdfs::Bsdf;
use crate::color::Rgb;
use crate::math::sampling::Rng;
use crate::math::{offset_origin, Frame, Ray, Vec2, Vec3};
use crate::scene::Scene;

/// Longest chain of delta bounces (and mask pass-throughs) followed before giving up.
pub(crate) const MAX_SPECULAR_CHAIN: usize = 32;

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
    /// The medium (index into `Scene::media.media`) shadow rays from here start in: for a
    /// surface point the medium its eye ray arrived through (as Mitsuba's volpath), for a
    /// volume point its own. `None`: vacuum.
    pub medium: Option<u32>,
    /// The BSDF's sharp microfacet lobe here, if it has one: where area and environment lights are shared
    /// with BSDF samples ([`crate::integrators::bsdf_mis`]), found once per point.
    pub lobe: Option<crate::integrators::bsdf_mis::Lobe>,
    /// The point's vertex on the eye path, as Mitsuba counts path length: 1 for the camera
    /// ray's first hit, one more per delta bounce before it. With a bounded `max_depth` it
    /// decides which VPLs may light it ([`crate::lights::vpl::max_vertex_at`]).
    pub eye_vertex: u16,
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

/// What an eye sample found: emission seen along the way, the shading point, if any, and the
/// volume gather points sampled in the media the eye ray crossed (each weighted by
/// T · σ_s / pdf times the path's throughput; a phase function as its material). Surface point
/// and emission already carry the transmittance of the media in front of them.
#[derive(Clone, Debug, Default)]
pub struct EyeVertex {
    pub emitted: Rgb,
    pub shading: Option<ShadingPoint>,
    pub volume: Vec<ShadingPoint>,
}

/// A ray's first surface: position, unit geometric and shading normals, uv, shape index,
/// tangent.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SurfaceHit {
    /// Ray parameter of the hit (units of the ray's direction).
    pub t: f32,
    pub p: Vec3,
    pub ng: Vec3,
    pub ns: Vec3,
    pub uv: Vec2,
    pub shape: usize,
    /// ∂p/∂u (world), where the mesh has UVs: the shading frame's tangent.
    pub dp_du: Option<Vec3>,
}

impl SurfaceHit {
    /// The shading frame as Mitsuba's: normal `ns`, tangent ∂p/∂u made orthogonal to it
    /// (Gram–Schmidt), else the tangent of the geometric normal's frame; anisotropic
    /// BSDFs' `alpha_u` runs along it.
    pub fn frame(&self) -> Frame {
        let dp_du = self.dp_du.unwrap_or_else(|| Frame::from_normal(self.ng).s);
        match (dp_du - self.ns * self.ns.dot(dp_du)).try_normalize() {
            Some(s) => Frame {
                s,
                t: self.ns.cross(s),
                n: self.ns,
            },
            None => Frame::from_normal(self.ns),
        }
    }
}

/// `time`: the instant whose geometry the ray sees.
pub(crate) fn surface(scene: &Scene, ray: &Ray, t_max: f32, time: u32) -> Option<SurfaceHit> {
    let (hit, mesh) = scene.intersect_at(ray, t_max, time)?;
    let tri = hit.tri as usize;
    let ng = mesh.face_normal(tri).try_normalize()?;
    let ns = mesh.shading_normal(tri, hit.b1, hit.b2);
    let uv = mesh.uv(tri, hit.b1, hit.b2);
    Some(SurfaceHit {
        t: hit.t,
        p: ray.at(hit.t),
        ng,
        ns,
        uv,
        shape: hit.mesh as usize,
        dp_du: mesh.dp_du(tri),
    })
}

/// The first surface along `r` other than `null` ones that do not emit (`t` from `r`'s
/// origin): what a ray leaving a surface sees, emitters with a `null` BSDF included.
pub(crate) fn surface_past_null(scene: &Scene, r: &Ray, time: u32) -> Option<SurfaceHit> {
    let (mut ray, mut t0) = (*r, 0.0);
    for _ in 0..MAX_SPECULAR_CHAIN {
        let mut s = surface(scene, &ray, f32::INFINITY, time)?;
        let emits = scene.shapes[s.shape].emitter.is_some();
        if emits || !crate::media::tracking::is_null(scene, s.shape) {
            s.t += t0;
            return Some(s);
        }
        t0 += s.t;
        ray = Ray::new(offset_origin(s.p, s.ng, ray.d), ray.d);
    }
    None
}

/// Area emission seen from direction `to_view` at a hit (front side only, as Mitsuba).
pub(crate) fn emission(scene: &Scene, s: &SurfaceHit, to_view: Vec3) -> Rgb {
    match scene.shapes[s.shape].emitter {
        Some(e) if s.ng.dot(to_view) > 0.0 => match &scene.emitters[e] {
            crate::emitters::Emitter::Area(a) => a.radiance.eval(s.uv),
            _ => Rgb::ZERO,
        },
        _ => Rgb::ZERO,
    }
}

/// The ray that leaves surface hit `s` in unit direction `d`, for a path that arrived along
/// `arriving`, and the medium it travels in: switched where `d` crosses the surface (a
/// refraction, a pass through a `mask` or `null`).
pub(crate) fn leave(
    scene: &Scene,
    s: &SurfaceHit,
    arriving: Vec3,
    d: Vec3,
    medium: Option<u32>,
) -> (Ray, Option<u32>) {
    let medium = if d.dot(s.ng) * arriving.dot(s.ng) > 0.0 {
        scene.media.after_crossing(s.shape, s.ng, d, medium)
    } else {
        medium
    };
    (Ray::new(offset_origin(s.p, s.ng, d), d), medium)
}

/// One delta bounce at `s` of a path that arrived along `arriving`: the lobe `sample_delta`
/// chooses, the ray and medium beyond, and the lobe's weight; `None` where nothing continues
/// (or, for a BSDF with other lobes too, a non-delta one was chosen) or the weight is zero.
pub(crate) fn delta_bounce(
    scene: &Scene,
    s: &SurfaceHit,
    bsdf: &Bsdf,
    arriving: Vec3,
    medium: Option<u32>,
    rng: &mut Rng,
) -> Option<(Ray, Option<u32>, Rgb)> {
    let frame = s.frame();
    let (wi, w) = bsdf.sample_delta(s.uv, frame.to_local(-arriving), rng.next_2d())?;
    if w.is_black() {
        return None;
    }
    let d = frame.to_world(wi).normalize();
    let (ray, medium) = leave(scene, s, arriving, d, medium);
    Some((ray, medium, w))
}

/// Radiance along a ray that leaves the scene: the environment, if there is one.
pub(crate) fn escaped(scene: &Scene, dir: Vec3) -> Rgb {
    scene.environment().map_or(Rgb::ZERO, |env| env.eval(dir))
}

/// Follows an eye ray (unit direction) to its first non-specular surface.
///
/// Path length counts as in Mitsuba's `path`: the camera ray's hit is vertex 1, each delta
/// bounce adds one, and with the scene's `max_depth` D ≥ 0 emission is seen at vertices up to D
/// and a vertex shades (its lights add a segment) only below D. So at D = 2 (direct light) a
/// glass sphere shows what its surface reflects or refracts straight from an emitter, not the
/// lit room behind it. Null surfaces and mask pass-throughs are not vertices.
///
/// `time` is the sample's time instant: the geometry it sees and the instant its shading point
/// carries. The ray starts in the camera's medium; crossing medium transitions (through `null`
/// or refracting surfaces) switches it.
pub fn trace_eye(
    scene: &Scene,
    mut ray: Ray,
    mut t_max: f32,
    time: u32,
    rng: &mut Rng,
) -> EyeVertex {
    let mut out = EyeVertex::default();
    let mut weight = Rgb::ONE;
    let mut medium = scene.media.camera;
    // Vertices a path may have (−1: unbounded); `vertex` is the index of the next hit.
    let limit = usize::try_from(scene.integrator.max_depth).unwrap_or(usize::MAX);
    let mut vertex = 1usize;
    // Where the current segment really starts (the surface point, not the offset origin).
    let mut from = ray.o;
    for _ in 0..MAX_SPECULAR_CHAIN {
        if vertex > limit {
            break;
        }
        let hit = surface(scene, &ray, t_max, time);
        if let Some(m) = scene.media.get(medium) {
            let seg = hit.as_ref().map_or(t_max, |s| (s.p - from).length());
            // Volume points on this segment are vertex `vertex` too: they shade below the
            // limit; at it, only the attenuation counts.
            weight = if vertex < limit {
                let r = Ray::new(from, ray.d);
                let at = (time, u16::try_from(vertex).unwrap_or(u16::MAX));
                volume_points(scene, medium, &r, seg, weight, at, rng, &mut out.volume)
            } else {
                weight * m.model.transmittance(seg)
            };
            if weight.is_black() {
                break;
            }
        }
        let Some(s) = hit else {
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
            // Its eval already carries the factor α, which the 1/α here cancels. `null`
            // surfaces (α = 0) are always passed, switching the medium at its boundaries.
            if rng.next_f32() >= opacity {
                (ray, medium) = leave(scene, &s, ray.d, ray.d, medium);
                from = s.p;
                t_max = f32::INFINITY;
                continue;
            }
            weight *= 1.0 / opacity;
        }
        let frame = s.frame();
        let to_view = frame.to_local(to_view_world);
        if bsdf.is_delta_only() {
            let Some((next, next_medium, w)) = delta_bounce(scene, &s, bsdf, ray.d, medium, rng)
            else {
                break;
            };
            weight *= w;
            (ray, medium) = (next, next_medium);
            from = s.p;
            t_max = f32::INFINITY;
            vertex += 1;
            continue;
        }
        if vertex >= limit {
            // Its lights would make the path one segment too long.
            break;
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
            medium,
            lobe: crate::integrators::bsdf_mis::Lobe::of(bsdf, s.uv, to_view),
            eye_vertex: u16::try_from(vertex).unwrap_or(u16::MAX),
        };
        // Mixed BSDFs (smooth plastic's coat) also reflect emitters through their delta lobe.
        if let Some((wi, w)) = bsdf.sample_delta(s.uv, to_view, rng.next_2d()) {
            let d = frame.to_world(wi).normalize();
            let r = Ray::new(offset_origin(s.p, s.ng, d), d);
            let seen = match surface_past_null(scene, &r, time) {
                // What lies between (media, null surfaces) as a shadow ray would find it.
                Some(s2) => {
                    emission(scene, &s2, -d) * scene.transmittance(&r, s2.t * 0.9999, time, medium)
                }
                None => escaped(scene, d) * scene.transmittance(&r, scene.ray_far(), time, medium),
            };
            out.emitted += weight * w * seen;
        }
        out.shading = Some(sp);
        break;
    }
    out
}

/// Volume gather points on the eye-ray segment (0, `t_end`) (unit `ray.d`) inside `medium`,
/// `scene.media.samples` of them, pushed onto `out` with the path weight `weight` times their
/// distance-sampling weight T(t)·σ_s/(n·pdf). Returns `weight` times the segment's
/// transmittance, the throughput of whatever lies beyond (surface or environment).
/// `(time, eye_vertex)`: the sample's instant and the points' vertex on the eye path.
#[allow(clippy::too_many_arguments)]
pub fn volume_points(
    scene: &Scene,
    medium: Option<u32>,
    ray: &Ray,
    t_end: f32,
    weight: Rgb,
    (time, eye_vertex): (u32, u16),
    rng: &mut Rng,
    out: &mut Vec<ShadingPoint>,
) -> Rgb {
    let Some(m) = scene.media.get(medium) else {
        return weight;
    };
    let mut samples = Vec::new();
    m.model
        .sample_distances(t_end, scene.media.samples, rng, &mut samples);
    let to_view_world = -ray.d;
    // Any frame will do for a phase function; z towards the viewer.
    let frame = Frame::from_normal(to_view_world);
    for ds in samples {
        out.push(ShadingPoint {
            p: ray.at(ds.t),
            ng: to_view_world,
            frame,
            uv: Vec2::ZERO,
            to_view: Vec3::Z,
            to_view_world,
            bsdf: m.phase_bsdf,
            weight: weight * ds.weight,
            time,
            medium,
            lobe: None,
            eye_vertex,
        });
    }
    weight * m.model.transmittance(t_end)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Diagnostics;
    use crate::scene::{load_str, LoadOptions};
    use std::path::Path;

    /// A mirror at z = −2 facing the origin and an emitting diffuse wall at z = 2 facing it.
    fn mirror_and_wall(max_depth: i64) -> Scene {
        let xml = r#"<scene version="3.0.0">
            <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="4"/>
            <integer name="height" value="4"/></film></sensor>
            <shape type="rectangle"><transform name="to_world"><translate z="-2"/></transform>
                <bsdf type="conductor"/></shape>
            <shape type="rectangle">
                <transform name="to_world"><rotate y="1" angle="180"/><translate z="2"/></transform>
                <bsdf type="diffuse"/><emitter type="area"><rgb name="radiance" value="3"/></emitter>
            </shape></scene>"#;
        let mut s = load_str(
            xml,
            Path::new("."),
            &LoadOptions::default(),
            &Diagnostics::default(),
        )
        .unwrap();
        s.integrator.max_depth = max_depth;
        s
    }

    /// (emission seen, whether the path got a shading point) along `dir` from the origin.
    fn trace(max_depth: i64, dir: Vec3) -> (bool, bool) {
        let scene = mirror_and_wall(max_depth);
        let mut rng = Rng::new(1, 0);
        let e = trace_eye(
            &scene,
            Ray::new(Vec3::ZERO, dir),
            f32::INFINITY,
            0,
            &mut rng,
        );
        (!e.emitted.is_black(), e.shading.is_some())
    }

    /// The shading frame's tangent is ∂p/∂u made orthogonal to the shading normal (as
    /// Mitsuba's), so anisotropic lobes keep their orientation on curved, smooth-shaded
    /// meshes; a sphere's runs along φ, its u. Without ∂p/∂u: the geometric normal's frame.
    #[test]
    fn the_shading_frame_follows_dp_du() {
        let xml = r#"<scene version="3.0.0">
            <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="4"/>
            <integer name="height" value="4"/></film></sensor>
            <shape type="sphere"><point name="center" x="0" y="0" z="5"/></shape></scene>"#;
        let scene = load_str(
            xml,
            Path::new("."),
            &LoadOptions::default(),
            &Diagnostics::default(),
        )
        .unwrap();
        let dir = Vec3::new(0.1, 0.15, 1.0).normalize();
        let s = surface(&scene, &Ray::new(Vec3::ZERO, dir), f32::INFINITY, 0).unwrap();
        let f = s.frame();
        let local = s.p - Vec3::new(0.0, 0.0, 5.0);
        // The φ direction at the hit: (−y, x, 0), normalised.
        let phi = Vec3::new(-local.y, local.x, 0.0).normalize();
        assert!(f.s.dot(phi) > 0.999, "s {} vs φ {phi}", f.s);
        assert!(f.n.dot(s.ns) > 0.99999 && f.s.dot(f.n).abs() < 1e-5);
        assert!((f.s.cross(f.t) - f.n).length() < 1e-5);
        let without = SurfaceHit { dp_du: None, ..s };
        let g = Frame::from_normal(without.ng);
        let f = without.frame();
        let expect = (g.s - without.ns * without.ns.dot(g.s)).normalize();
        assert!((f.s - expect).length() < 1e-5);
    }

    /// Mitsuba's path length: the wall seen directly is vertex 1, seen in the mirror vertex 2.
    /// Emission counts up to max_depth, shading (one more segment) only below it.
    #[test]
    fn delta_bounces_count_towards_max_depth() {
        let (direct, mirrored) = (Vec3::Z, -Vec3::Z);
        assert_eq!(trace(0, direct), (false, false));
        assert_eq!(trace(1, direct), (true, false));
        assert_eq!(trace(2, direct), (true, true));
        assert_eq!(trace(1, mirrored), (false, false));
        assert_eq!(trace(2, mirrored), (true, false));
        assert_eq!(trace(3, mirrored), (true, true));
        assert_eq!(trace(-1, mirrored), (true, true));
    }
}
