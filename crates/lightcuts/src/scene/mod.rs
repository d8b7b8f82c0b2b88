//! The scene the renderer works on: world-space triangle meshes with their BSDFs and
//! emitters, the camera, film settings and the ray-casting structure. Built from a parsed
//! description by [`load`] (see `loader.rs`).

mod integrator;
mod loader;
pub mod motion;

pub use loader::{load, load_str, LoadOptions};
pub use motion::Motion;

use std::path::PathBuf;

use crate::accel::Accel;
use crate::bsdfs::Bsdf;
use crate::emitters::{Emitter, Environment};
use crate::film::RFilter;
use crate::math::Bounds3;
use crate::sensors::Camera;
use crate::shapes::TriangleMesh;

/// What a shape refers to, parallel to `Scene::meshes`.
#[derive(Clone, Debug)]
pub struct ShapeInfo {
    pub bsdf: usize,
    /// Index into `Scene::emitters` of the area emitter nested in this shape.
    pub emitter: Option<usize>,
    /// `id` or `<shape type=..>` with its line, for messages and `info`.
    pub name: String,
}

/// Film settings from `<film>`: full size and an optional crop window (all in pixels).
#[derive(Clone, Debug)]
pub struct FilmSpec {
    pub width: usize,
    pub height: usize,
    /// (x, y, width, height) of the rendered window; the full film when `None`.
    pub crop: Option<(usize, usize, usize, usize)>,
    pub filter: RFilter,
    /// Eye samples per pixel for the light it sees directly (emitters, the environment,
    /// their images in mirrors and glass), traced beside the `spp` samples that are shaded
    /// when more than those (`--emission-samples`); `None`: [`auto_emission_samples`].
    pub emission_samples: Option<u32>,
}

/// [`FilmSpec::emission_samples`] unless set: 8 per shaded eye sample, at most 64 (never
/// fewer than `spp`). A lamp's edge in a pixel of 8 eye samples is 1/8-steps of its
/// coverage, and those few pixels held 99.7% of the squared error of an 8-spp mdlc render of
/// Bitterli's Cornell box against Mitsuba's reference (docs/equal-time-public); 64 took its
/// relative RMSE from 0.241 to 0.091 for 0.39 CPU s more (of 17–20). An eye sample costs a
/// fraction of a shading point's cut, but on a cheap scene at 1 spp 64 of them would add a
/// quarter (the motion wheel, direct light).
pub fn auto_emission_samples(spp: u32) -> u32 {
    spp.saturating_mul(8).min(64).max(spp)
}

impl FilmSpec {
    /// Eye samples per pixel for directly seen light at `spp` shaded samples: more than
    /// `spp` means a separate set ([`crate::gather::emission`], `render::render`).
    pub fn emission_samples_at(&self, spp: u32) -> u32 {
        self.emission_samples
            .unwrap_or_else(|| auto_emission_samples(spp))
    }
    /// The rendered window (x0, y0, width, height).
    pub fn window(&self) -> (usize, usize, usize, usize) {
        self.crop.unwrap_or((0, 0, self.width, self.height))
    }
}

/// `<integrator>` as written: the type name and `max_depth` (-1 = unbounded, Mitsuba's default).
#[derive(Clone, Debug)]
pub struct IntegratorSpec {
    pub kind: String,
    pub max_depth: i64,
}

pub struct Scene {
    pub source: PathBuf,
    pub meshes: Vec<TriangleMesh>,
    pub shapes: Vec<ShapeInfo>,
    pub bsdfs: Vec<Bsdf>,
    pub emitters: Vec<Emitter>,
    pub camera: Camera,
    pub film: FilmSpec,
    /// `<sampler>`'s `sample_count`.
    pub spp: u32,
    pub integrator: IntegratorSpec,
    pub accel: Accel,
    pub bounds: Bounds3,
    /// Participating media, the shapes that bound them and the camera's medium.
    pub media: crate::media::SceneMedia,
    /// Time instants and the moving geometry, emitters and camera (motion blur).
    pub motion: Motion,
}

impl Scene {
    pub fn triangle_count(&self) -> usize {
        self.meshes.iter().map(|m| m.triangle_count()).sum()
    }
    /// The environment emitter (`envmap`, `constant`), if any: what escaping rays see.
    pub fn environment(&self) -> Option<&Environment> {
        self.emitters.iter().find_map(|e| match e {
            Emitter::Environment(env) => Some(env),
            _ => None,
        })
    }
    /// Number of discrete time instants the shutter interval is split into (motion blur):
    /// shading points carry an instant index below this. 1 for a scene without motion.
    pub fn instants(&self) -> u32 {
        self.motion.instants()
    }
    /// The fraction of light (per channel) that travels along `ray` up to `t_max` (units of
    /// `ray.d`) at time instant `time`, for a ray that starts in `medium` (index into
    /// `media.media`): 0 where geometry blocks it, 1 where nothing does; media make it
    /// fractional, `null` surfaces let it pass. Every shadow ray goes through here.
    pub fn transmittance(
        &self,
        ray: &crate::math::Ray,
        t_max: f32,
        time: u32,
        medium: Option<u32>,
    ) -> crate::color::Rgb {
        if self.media.is_trivial() {
            return if self.occluded_at(ray, t_max, time) {
                crate::color::Rgb::ZERO
            } else {
                crate::color::Rgb::ONE
            };
        }
        crate::media::tracking::transmittance(self, ray, t_max, time, medium)
    }
    /// A distance longer than any in the scene, for shadow rays towards directional lights.
    pub fn ray_far(&self) -> f32 {
        let d = self.bounds.diagonal().length();
        if d.is_finite() && d > 0.0 {
            4.0 * d + 1.0
        } else {
            1e6
        }
    }
}
