//! Integrators: what is computed at the shading point an eye sample reaches.
//!
//! Every integrator shares the eye path ([`eye_path`]): from the camera through delta
//! (specular) surfaces to the first non-specular surface, collecting emission seen on the way.
//! At that point the integrator sums the point lights: `brute` exactly (one shadow ray per
//! light), `lightcuts` through a cut of the light tree, `mdlc` through one cut per pixel over
//! its gather points. At sharp glossy receivers all three share area and environment lights with BSDF
//! samples ([`bsdf_mis`]).

pub mod brute;
pub mod bsdf_mis;
pub mod caustics;
pub mod eye_path;
pub mod lightcuts;
pub mod mdlc;

pub use brute::Brute;
pub use eye_path::{trace_eye, EyeVertex, ShadingPoint};
pub use lightcuts::Lightcuts;
pub use mdlc::Mdlc;

use crate::color::Rgb;
use crate::math::sampling::Rng;
use crate::scene::Scene;

/// Per-sample counters that the film turns into AOV channels and the stats into totals.
#[derive(Clone, Copy, Debug, Default)]
pub struct SampleStats {
    pub shadow_rays: u64,
    /// Nodes in the cut (lightcuts); lights evaluated (brute).
    pub cut_size: u64,
    pub max_cut_hit: bool,
    /// Luminance of the indirect (VPL) part of the estimate, clamped.
    pub indirect: f32,
    /// Luminance the VPL distance clamp removed from it (unclamped − clamped).
    pub clamped: f32,
}

pub trait Integrator: Sync {
    fn name(&self) -> &'static str;
    /// Reflected radiance towards the viewer at `sp` (not yet weighted by the eye path).
    fn shade(
        &self,
        scene: &Scene,
        sp: &ShadingPoint,
        rng: &mut Rng,
        stats: &mut SampleStats,
    ) -> Rgb;
}
