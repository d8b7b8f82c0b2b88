//! Motion blur: the shutter interval split into T discrete time instants, and the geometry,
//! emitters and camera at each instant.
//!
//! Shapes, point/spot/directional emitters and the sensor may have an `<animation
//! name="to_world">` (Mitsuba 0.6). Instant k is at time t_k = open + (k + ½)/T · (close −
//! open). Static shapes stay in the scene's one BVH; each instant has a second BVH over the
//! moving shapes' world-space meshes at that instant, and a ray at instant k sees the closest
//! hit of the two. With T = 1 (nothing animated, or a shutter of zero length) every animation
//! is evaluated once and the scene is static: nothing here is then used.

use crate::accel::{Accel, Hit};
use crate::emitters::{self, Emitter};
use crate::error::{Diagnostics, Error, Location, Result};
use crate::math::{AnimatedTransform, Ray, Transform};
use crate::scene::Scene;
use crate::scene_description::Plugin;
use crate::sensors::Camera;
use crate::shapes::TriangleMesh;

/// Instants used when the scene moves and `--time-samples` is not given.
pub const DEFAULT_TIME_SAMPLES: u32 = 256;
/// Most instants accepted: every moving mesh is stored once per instant.
pub const MAX_TIME_SAMPLES: u32 = 1 << 16;

/// The scene's instants and what moves (see the module notes). Empty without motion.
#[derive(Default)]
pub struct Motion {
    /// Time of each instant (the scene's time unit, within the shutter interval).
    pub times: Vec<f32>,
    /// Shape index of each moving shape ("slot").
    moving_shapes: Vec<usize>,
    /// World-space mesh of each moving shape at each instant: `meshes[instant][slot]`.
    meshes: Vec<Vec<TriangleMesh>>,
    /// BVH over `meshes[instant]` (hits name the slot).
    accels: Vec<Accel>,
    /// Moving emitters: index in `Scene::emitters` and the emitter at each instant.
    emitters: Vec<(usize, Vec<Emitter>)>,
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
        self.meshes
            .iter()
            .flatten()
            .map(|m| m.triangle_count())
            .sum()
    }
    /// True when shape `shape` moves (for the static BVH, which leaves it out).
    pub fn moves(&self, shape: usize) -> bool {
        self.slot(shape).is_some()
    }
    /// Bounds of the moving shapes over all instants.
    pub fn bounds(&self) -> crate::math::Bounds3 {
        self.meshes
            .iter()
            .flatten()
            .fold(crate::math::Bounds3::EMPTY, |b, m| b.union(m.bounds()))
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
    /// The world-space mesh of shape `shape` at instant `time`.
    pub fn mesh_at(&self, shape: usize, time: u32) -> &TriangleMesh {
        match self.motion.slot(shape) {
            Some(slot) => &self.motion.meshes[time as usize][slot],
            None => &self.meshes[shape],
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
    pub fn intersect_at(&self, ray: &Ray, t_max: f32, time: u32) -> Option<(Hit, &TriangleMesh)> {
        let fixed = self.accel.intersect(ray, t_max);
        let Some(moving) = self.motion.accels.get(time as usize) else {
            return fixed.map(|h| (h, &self.meshes[h.mesh as usize]));
        };
        let limit = fixed.map_or(t_max, |h| h.t);
        match moving.intersect(ray, limit) {
            Some(h) => {
                let slot = h.mesh as usize;
                let hit = Hit {
                    mesh: self.motion.moving_shapes[slot] as u32,
                    ..h
                };
                Some((hit, &self.motion.meshes[time as usize][slot]))
            }
            None => fixed.map(|h| (h, &self.meshes[h.mesh as usize])),
        }
    }
    /// Whether geometry at instant `time` blocks `ray` before `t_max`.
    pub fn occluded_at(&self, ray: &Ray, t_max: f32, time: u32) -> bool {
        self.accel.occluded(ray, t_max)
            || self
                .motion
                .accels
                .get(time as usize)
                .is_some_and(|a| a.occluded(ray, t_max))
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
    let per_instant: Vec<Vec<TriangleMesh>> = times
        .iter()
        .map(|&t| {
            pending
                .shapes
                .iter()
                .map(|(shape, a, outward)| {
                    let mut m = meshes[*shape].clone();
                    m.transform(&a.eval(t as f64), *outward);
                    m
                })
                .collect()
        })
        .collect();
    for (slot, &shape) in moving_shapes.iter().enumerate() {
        meshes[shape] = per_instant[0][slot].clone();
    }
    let accels = per_instant.iter().map(|m| Accel::build(m)).collect();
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
        emitters: moving_emitters,
    })
}
