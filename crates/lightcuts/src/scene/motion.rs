//! Motion blur: the shutter interval split into T discrete time instants, and the geometry,
//! emitters and camera at each instant.
//!
//! Shapes, point/spot/directional emitters and the sensor may have an `<animation
//! name="to_world">` (Mitsuba 0.6). Instant k is at time t_k = open + (k + ½)/T · (close −
//! open). Static shapes stay in the scene's one BVH. A moving shape whose every instant is an
//! invertible affine map of its object-space mesh (any keyframed `to_world`) is traced in
//! object space: one BVH, the ray taken there by the instant's inverse (an affine map keeps
//! the ray parameter t and the barycentrics: the hits are the same up to rounding). Other
//! moving shapes get a BVH per instant over their world-space meshes. A ray at instant k sees
//! the closest hit of all of them. With T = 1 (nothing animated, or a shutter of zero length)
//! every animation is evaluated once and the scene is static: nothing here is then used.

use crate::accel::{Accel, Hit};
use crate::emitters::{self, Emitter};
use crate::error::{Diagnostics, Error, Location, Result};
use crate::math::{AnimatedTransform, Bounds3, Ray, Transform, Vec2, Vec3, Vec4};
use crate::scene::Scene;
use crate::scene_description::Plugin;
use crate::sensors::Camera;
use crate::shapes::TriangleMesh;
use crate::shapes::{face_normal_of, shading_normal_of};
use glam::Affine3A;
use std::borrow::Cow;

/// Instants used when the scene moves and `--time-samples` is not given.
pub const DEFAULT_TIME_SAMPLES: u32 = 256;
/// Most instants accepted: a moving shape that is not [`Rigid`] is stored once per instant.
pub const MAX_TIME_SAMPLES: u32 = 1 << 16;

/// The scene's instants and what moves (see the module notes). Empty without motion.
#[derive(Default)]
pub struct Motion {
    /// Time of each instant (the scene's time unit, within the shutter interval).
    pub times: Vec<f32>,
    /// Shape index of each moving shape ("slot").
    moving_shapes: Vec<usize>,
    /// World-space mesh of each moving shape at each instant, `meshes[instant][slot]`; an
    /// empty mesh for [`Rigid`] shapes, which keep only their object-space one.
    meshes: Vec<Vec<TriangleMesh>>,
    /// Per instant, a BVH over the moving shapes that are not [`Rigid`] (hits name the slot);
    /// empty when all are.
    accels: Vec<Accel>,
    /// Moving shapes traced in their object space.
    rigid: Vec<Rigid>,
    /// Moving emitters: index in `Scene::emitters` and the emitter at each instant.
    emitters: Vec<(usize, Vec<Emitter>)>,
}

/// A moving shape kept in object space: its mesh and BVH there, and its transform at each
/// instant. A ray at an instant is taken into object space; shading transforms the hit
/// triangle's vertices and normals out (`HitMesh`). Against a world-space mesh and BVH per
/// instant this keeps one of each: on the motion-wheel at 256 instants, set-up 0.25 → 0.01
/// CPU s and peak memory 60 → 8 MiB, and a million-triangle moving mesh no longer needs 256
/// copies.
struct Rigid {
    slot: usize,
    /// Object space, triangles in the world meshes' vertex order (mirrored as
    /// `TriangleMesh::transform` would).
    mesh: TriangleMesh,
    /// Over `mesh` (hits name mesh 0).
    accel: Accel,
    to_world: Vec<Transform>,
    to_object: Vec<Affine3A>,
}

/// Moving shapes traced in object space at most: each one costs every ray at that instant a
/// BVH traversal of its own, where the per-instant BVH holds any number.
const MAX_RIGID: usize = 4;

impl Rigid {
    /// `None` unless every instant's transform is affine with a finite inverse, and mirrors
    /// the mesh at all of them or at none (the world meshes' vertex order must be one).
    fn new(slot: usize, mesh: &TriangleMesh, at: &[Transform], outward: bool) -> Option<Rigid> {
        let flips = at.first()?.flips_handedness();
        let mut to_object = Vec::with_capacity(at.len());
        for t in at {
            let affine = t.m.row(3) == Vec4::W && t.inv.row(3) == Vec4::W;
            if !affine || !t.inv.is_finite() || t.flips_handedness() != flips {
                return None;
            }
            to_object.push(Affine3A::from_mat4(t.inv));
        }
        let mut local = mesh.clone();
        if outward && flips {
            // As `TriangleMesh::transform` orders the world meshes' vertices.
            for tri in &mut local.indices {
                tri.swap(1, 2);
            }
        }
        Some(Rigid {
            slot,
            accel: Accel::build(std::slice::from_ref(&local)),
            mesh: local,
            to_world: at.to_vec(),
            to_object,
        })
    }

    /// The world-space mesh at instant `time`: what `TriangleMesh::transform` makes of the
    /// object-space one (the vertex order is already the world's).
    fn world_mesh(&self, time: u32) -> TriangleMesh {
        let mut m = self.mesh.clone();
        m.transform(&self.to_world[time as usize], false);
        m
    }

    /// The ray at instant `time` in object space (the same parameter t).
    fn ray(&self, ray: &Ray, time: u32) -> Option<Ray> {
        let m = self.to_object.get(time as usize)?;
        Some(Ray::new(
            m.transform_point3(ray.o),
            m.transform_vector3(ray.d),
        ))
    }
}

/// The mesh a hit is on, for its shading: a world-space mesh, or a [`Rigid`] shape's
/// object-space mesh with the instant's transform, applied to the hit triangle alone exactly
/// as `TriangleMesh::transform` applies it to every vertex (the same normals either way).
pub struct HitMesh<'a> {
    mesh: &'a TriangleMesh,
    to_world: Option<&'a Transform>,
}

impl<'a> HitMesh<'a> {
    fn world(mesh: &'a TriangleMesh) -> Self {
        HitMesh {
            mesh,
            to_world: None,
        }
    }
    /// Unnormalised geometric normal in world space ([`TriangleMesh::face_normal`]).
    pub fn face_normal(&self, tri: usize) -> Vec3 {
        match self.to_world {
            None => self.mesh.face_normal(tri),
            Some(t) => face_normal_of(
                self.mesh.vertices(tri).map(|p| t.point(p)),
                self.mesh.flip_normals,
            ),
        }
    }
    /// Shading normal in world space ([`TriangleMesh::shading_normal`]).
    pub fn shading_normal(&self, tri: usize, b1: f32, b2: f32) -> Vec3 {
        match self.to_world {
            None => self.mesh.shading_normal(tri, b1, b2),
            Some(t) => shading_normal_of(
                self.mesh
                    .vertex_normals(tri)
                    .map(|ns| ns.map(|n| t.normal(n).normalize_or_zero())),
                self.face_normal(tri),
                self.mesh.flip_normals,
                b1,
                b2,
            ),
        }
    }
    /// ∂p/∂u in world space ([`TriangleMesh::dp_du`]).
    pub fn dp_du(&self, tri: usize) -> Option<Vec3> {
        let d = self.mesh.dp_du(tri)?;
        match self.to_world {
            None => Some(d),
            Some(t) => Some(t.vector(d)),
        }
    }
    /// Texture coordinates ([`TriangleMesh::uv`]; no transform changes them).
    pub fn uv(&self, tri: usize, b1: f32, b2: f32) -> Vec2 {
        self.mesh.uv(tri, b1, b2)
    }
}

impl Motion {
    /// Number of instants (1 without motion).
    pub fn instants(&self) -> u32 {
        self.times.len().max(1) as u32
    }
    /// True when something moves over the instants.
    pub fn is_moving(&self) -> bool {
        !self.moving_shapes.is_empty() || !self.emitters.is_empty()
    }
    /// Triangles of the moving shapes summed over all instants.
    pub fn triangle_count(&self) -> usize {
        let rigid: usize = self.rigid.iter().map(|r| r.mesh.triangle_count()).sum();
        let stored: usize = self
            .meshes
            .iter()
            .flatten()
            .map(|m| m.triangle_count())
            .sum();
        stored + rigid * self.times.len()
    }
    /// True when shape `shape` moves (for the static BVH, which leaves it out).
    pub fn moves(&self, shape: usize) -> bool {
        self.slot(shape).is_some()
    }
    /// Bounds of the moving shapes over all instants.
    pub fn bounds(&self) -> Bounds3 {
        let stored = self
            .meshes
            .iter()
            .flatten()
            .fold(Bounds3::EMPTY, |b, m| b.union(m.bounds()));
        // Rigid shapes: their vertices at every instant, as the world meshes would have them.
        self.rigid.iter().fold(stored, |b, r| {
            r.to_world.iter().fold(b, |b, t| {
                r.mesh
                    .positions
                    .iter()
                    .fold(b, |b, &p| b.union_point(t.point(p)))
            })
        })
    }
    fn rigid_of(&self, slot: usize) -> Option<&Rigid> {
        self.rigid.iter().find(|r| r.slot == slot)
    }
    fn slot(&self, shape: usize) -> Option<usize> {
        self.moving_shapes.iter().position(|&s| s == shape)
    }
}

impl Scene {
    /// Times of the instants (one entry per instant; `[open]`-like single entry when static).
    pub fn instant_times(&self) -> &[f32] {
        &self.motion.times
    }
    /// True when shape `shape` moves (its mesh differs per instant).
    pub fn shape_moves(&self, shape: usize) -> bool {
        self.motion.slot(shape).is_some()
    }
    /// True when emitter `index` moves: an animated point/spot/directional emitter, or an
    /// area emitter on a moving shape.
    pub fn emitter_moves(&self, index: usize) -> bool {
        match &self.emitters[index] {
            Emitter::Area(a) => self.shape_moves(a.shape),
            _ => self.motion.emitters.iter().any(|(i, _)| *i == index),
        }
    }
    /// The world-space mesh of shape `shape` at instant `time` (computed for a [`Rigid`] one:
    /// for per-instant uses such as sampling an area light, not per ray).
    pub fn mesh_at(&self, shape: usize, time: u32) -> Cow<'_, TriangleMesh> {
        let Some(slot) = self.motion.slot(shape) else {
            return Cow::Borrowed(&self.meshes[shape]);
        };
        match self.motion.rigid_of(slot) {
            Some(r) => Cow::Owned(r.world_mesh(time)),
            None => Cow::Borrowed(&self.motion.meshes[time as usize][slot]),
        }
    }
    /// Emitter `index` at instant `time` (area emitters: their shape is [`Scene::mesh_at`]).
    pub fn emitter_at(&self, index: usize, time: u32) -> &Emitter {
        match self.motion.emitters.iter().find(|(i, _)| *i == index) {
            Some((_, per_instant)) => &per_instant[time as usize],
            None => &self.emitters[index],
        }
    }
    /// Closest hit at instant `time` among static and moving shapes, with the mesh it is on
    /// (`hit.mesh` is the shape index).
    pub fn intersect_at(&self, ray: &Ray, t_max: f32, time: u32) -> Option<(Hit, HitMesh<'_>)> {
        let fixed = self.accel.intersect(ray, t_max);
        let motion = &self.motion;
        // The closest moving hit so far: (hit naming the slot).
        let mut moving: Option<Hit> = None;
        let limit =
            |fixed: &Option<Hit>, moving: &Option<Hit>| moving.or(*fixed).map_or(t_max, |h| h.t);
        if let Some(a) = motion.accels.get(time as usize) {
            moving = a.intersect(ray, limit(&fixed, &moving)).or(moving);
        }
        for r in &motion.rigid {
            let Some(local) = r.ray(ray, time) else {
                continue;
            };
            if let Some(h) = r.accel.intersect(&local, limit(&fixed, &moving)) {
                moving = Some(Hit {
                    mesh: r.slot as u32,
                    ..h
                });
            }
        }
        match moving {
            Some(h) => {
                let slot = h.mesh as usize;
                let hit = Hit {
                    mesh: motion.moving_shapes[slot] as u32,
                    ..h
                };
                let mesh = match motion.rigid_of(slot) {
                    Some(r) => HitMesh {
                        mesh: &r.mesh,
                        to_world: Some(&r.to_world[time as usize]),
                    },
                    None => HitMesh::world(&motion.meshes[time as usize][slot]),
                };
                Some((hit, mesh))
            }
            None => fixed.map(|h| (h, HitMesh::world(&self.meshes[h.mesh as usize]))),
        }
    }
    /// Whether geometry at instant `time` blocks `ray` before `t_max`.
    pub fn occluded_at(&self, ray: &Ray, t_max: f32, time: u32) -> bool {
        let motion = &self.motion;
        self.accel.occluded(ray, t_max)
            || motion
                .accels
                .get(time as usize)
                .is_some_and(|a| a.occluded(ray, t_max))
            || motion.rigid.iter().any(|r| {
                r.ray(ray, time)
                    .is_some_and(|local| r.accel.occluded(&local, t_max))
            })
    }
}

/// `shutter_open` and `shutter_close` of a `<sensor>` (Mitsuba 3), or Mitsuba 0.6's
/// `shutterOpen` and `shutterOpenTime` (a duration; upgraded to `shutter_open_time`).
pub fn shutter(s: &Plugin) -> Result<(f32, f32)> {
    let open = s.float("shutter_open", 0.0)?;
    let close = match (
        s.float_opt("shutter_close")?,
        s.float_opt("shutter_open_time")?,
    ) {
        (Some(c), _) => c,
        (None, Some(d)) => open + d,
        (None, None) => open,
    };
    if !(open.is_finite() && close >= open && close.is_finite()) {
        return Err(s.error(format!(
            "need a finite shutter interval with close >= open, got [{open}, {close}]"
        )));
    }
    Ok((open, close))
}

/// The animation of `p`'s `to_world`, if it has one: the copy of `p` to build from now (with
/// the animation replaced by the transform at its first key, or by the identity for shapes,
/// which are moved per instant later), and the animation when it really moves.
pub(crate) fn animated(
    p: &Plugin,
    identity: bool,
) -> Option<(Plugin, Option<AnimatedTransform>, &Location)> {
    let (a, loc) = p.animation("to_world")?;
    let moving = !a.is_constant();
    let t = if identity && moving {
        Transform::IDENTITY
    } else {
        a.eval(a.time_range().0)
    };
    Some((
        p.with_transform("to_world", t),
        moving.then(|| a.clone()),
        loc,
    ))
}

/// What moves, collected while the scene is built, turned into a [`Motion`] by [`finish`].
#[derive(Default)]
pub(crate) struct Pending<'a> {
    /// Shape index, object-space mesh stays in `meshes[shape]` until `finish`, animation,
    /// whether normals are kept outward under mirroring (analytic shapes).
    pub shapes: Vec<(usize, AnimatedTransform, bool)>,
    /// Emitter index, its plugin and animation.
    pub emitters: Vec<(usize, &'a Plugin, AnimatedTransform)>,
    pub sensor: Option<AnimatedTransform>,
}

impl Pending<'_> {
    fn any(&self) -> bool {
        !self.shapes.is_empty() || !self.emitters.is_empty() || self.sensor.is_some()
    }
}

/// Chooses the instants (from `sensor`'s shutter) and moves everything that is animated to them: meshes (for moving
/// shapes, `meshes[shape]` holds the object-space mesh on entry and the first instant's on
/// return), emitters and camera.
pub(crate) fn finish(
    pending: Pending,
    sensor: &Plugin,
    time_samples: Option<u32>,
    meshes: &mut [TriangleMesh],
    emitters: &mut [Emitter],
    camera: &mut Camera,
    diag: &Diagnostics,
) -> Result<Motion> {
    if let Some(n) = time_samples.filter(|n| !(1..=MAX_TIME_SAMPLES).contains(n)) {
        return Err(Error::Other(format!(
            "--time-samples must be between 1 and {MAX_TIME_SAMPLES}, got {n}"
        )));
    }
    let (open, close) = shutter(sensor)?;
    let mut count = time_samples.unwrap_or(DEFAULT_TIME_SAMPLES);
    if !pending.any() {
        if count > 1 && time_samples.is_some() {
            diag.warn("nothing in the scene is animated: --time-samples is ignored".to_string())?;
        }
        count = 1;
    } else if count > 1 && close == open {
        diag.warn_at(
            &sensor.loc,
            format!(
                "{}: the scene is animated but the shutter interval has zero length \
                 (set shutter_open and shutter_close): rendering one instant",
                sensor.describe()
            ),
        )?;
        count = 1;
    }
    let times: Vec<f32> = (0..count)
        .map(|k| open + (k as f32 + 0.5) / count as f32 * (close - open))
        .collect();
    // Emitters are rebuilt per instant; their warnings were given once already.
    let mut quiet = Diagnostics::new(false);
    quiet.quiet = true;
    let emitter_at = |p: &Plugin, a: &AnimatedTransform, t: f32| -> Result<Emitter> {
        let copy = p.with_transform("to_world", a.eval(t as f64));
        emitters::from_plugin(&copy, &quiet)?
            .ok_or_else(|| p.error("emitter could not be built at an instant"))
    };
    if count == 1 {
        // One instant: evaluate every animation there; the scene is static.
        let t = times[0];
        for (shape, a, outward) in &pending.shapes {
            meshes[*shape].transform(&a.eval(t as f64), *outward);
        }
        for (i, p, a) in &pending.emitters {
            emitters[*i] = emitter_at(p, a, t)?;
        }
        if let Some(a) = &pending.sensor {
            camera.to_world = a.eval(t as f64);
        }
        return Ok(Motion {
            times,
            ..Motion::default()
        });
    }
    let moving_shapes: Vec<usize> = pending.shapes.iter().map(|s| s.0).collect();
    let transforms: Vec<Vec<Transform>> = pending
        .shapes
        .iter()
        .map(|(_, a, _)| times.iter().map(|&t| a.eval(t as f64)).collect())
        .collect();
    // Object-space tracing for the largest shapes that allow it (they gain the most).
    let mut by_size: Vec<usize> = (0..moving_shapes.len()).collect();
    by_size.sort_by_key(|&slot| std::cmp::Reverse(meshes[moving_shapes[slot]].triangle_count()));
    let mut rigid = Vec::new();
    for slot in by_size {
        if rigid.len() == MAX_RIGID {
            break;
        }
        let (shape, _, outward) = &pending.shapes[slot];
        if let Some(r) = Rigid::new(slot, &meshes[*shape], &transforms[slot], *outward) {
            rigid.push(r);
        }
    }
    let is_rigid = |slot: usize| rigid.iter().any(|r| r.slot == slot);
    // World meshes per instant for the others (an empty placeholder in a rigid one's slot).
    let per_instant: Vec<Vec<TriangleMesh>> = (0..times.len())
        .map(|k| {
            (pending.shapes.iter().enumerate())
                .map(|(slot, (shape, _, outward))| {
                    if is_rigid(slot) {
                        return TriangleMesh::default();
                    }
                    let mut m = meshes[*shape].clone();
                    m.transform(&transforms[slot][k], *outward);
                    m
                })
                .collect()
        })
        .collect();
    for (slot, &shape) in moving_shapes.iter().enumerate() {
        meshes[shape] = match rigid.iter().find(|r| r.slot == slot) {
            Some(r) => r.world_mesh(0),
            None => per_instant[0][slot].clone(),
        };
    }
    let accels = if rigid.len() == moving_shapes.len() {
        Vec::new()
    } else {
        per_instant
            .iter()
            .map(|m| Accel::build_masked(m, |slot| !is_rigid(slot)))
            .collect()
    };
    let mut moving_emitters = Vec::new();
    for (i, p, a) in &pending.emitters {
        let list = times
            .iter()
            .map(|&t| emitter_at(p, a, t))
            .collect::<Result<Vec<_>>>()?;
        emitters[*i] = list[0].clone();
        moving_emitters.push((*i, list));
    }
    if let Some(a) = &pending.sensor {
        camera.motion = times.iter().map(|&t| a.eval(t as f64)).collect();
        camera.to_world = camera.motion[0];
    }
    Ok(Motion {
        times,
        moving_shapes,
        meshes: per_instant,
        accels,
        rigid,
        emitters: moving_emitters,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Mat4, Vec3};
    use crate::shapes::cube;

    fn moved(x: f32) -> Transform {
        Transform::new(Mat4::from_translation(Vec3::new(x, 0.0, 0.0)))
    }

    #[test]
    fn only_invertible_affine_motions_without_a_change_of_handedness_are_rigid() {
        let mesh = cube();
        let ok = [moved(0.0), moved(1.0)];
        assert!(Rigid::new(0, &mesh, &ok, true).is_some());
        // Mirrored at every instant: still one vertex order.
        let mirror = Transform::new(Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)));
        assert!(Rigid::new(0, &mesh, &[mirror, mirror.then(&moved(1.0))], true).is_some());
        // Mirrored at one instant only: the world meshes' vertex orders differ.
        assert!(Rigid::new(0, &mesh, &[moved(0.0), mirror], true).is_none());
        // Flattened (no inverse) and projective transforms.
        let flat = Transform::new(Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0)));
        assert!(Rigid::new(0, &mesh, &[moved(0.0), flat], true).is_none());
        let mut p = Mat4::IDENTITY;
        p.w_axis.w = 2.0;
        p.z_axis.w = 0.5;
        assert!(Rigid::new(0, &mesh, &[moved(0.0), Transform::new(p)], true).is_none());
    }

    #[test]
    fn a_rigid_ray_keeps_its_parameter() {
        let mesh = cube();
        let at = [
            moved(0.0),
            Transform::new(Mat4::from_scale_rotation_translation(
                Vec3::new(2.0, 1.0, 0.5),
                glam::Quat::from_rotation_y(0.7),
                Vec3::new(3.0, -1.0, 2.0),
            )),
        ];
        let r = Rigid::new(0, &mesh, &at, true).unwrap();
        let ray = Ray::new(Vec3::new(0.3, 5.0, -2.0), Vec3::new(1.0, -2.0, 0.5));
        let local = r.ray(&ray, 1).unwrap();
        for t in [0.0, 0.5, 1.7] {
            let back = at[1].point(local.at(t));
            assert!(
                (back - ray.at(t)).length() < 1e-5,
                "{back:?} {:?}",
                ray.at(t)
            );
        }
        assert!(r.ray(&ray, 2).is_none());
    }
}
