//! Participating media: Mitsuba's `homogeneous` medium with its phase functions
//! (`isotropic`, `hg`), where each medium is in the scene (a shape's interior or exterior, the
//! camera's medium), and how rays track the medium they travel in ([`tracking`]).
//!
//! **How media enter the light sum.** Shadow rays are attenuated by exp(−σ_t d) per medium
//! segment ([`tracking::transmittance`], behind `Scene::transmittance`). Eye rays crossing a
//! medium leave *volume gather points* along the way ([`crate::integrators::eye_path`]): each
//! a `ShadingPoint` whose material is the medium's phase function, a `Bsdf::Phase` entry of
//! `Scene::bsdfs` (eval = phase value, no cosine, no side test; its `eval_bound` bounds the
//! phase over a box of directions), and whose weight carries T · σ_s / pdf. The integrators
//! then shade volume points exactly like surface points; the cuts need nothing new.
//!
//! **Boundaries, as Mitsuba.** A shape with an `interior` or `exterior` medium is a medium
//! transition: a ray crossing it goes into the exterior where its direction is on the side the
//! geometric normal points to, else into the interior. Other shapes leave the medium as it is.
//! Medium boundaries are usually `null` BSDFs, which eye, shadow and particle rays pass
//! straight through.

pub mod homogeneous;
pub mod phase;
pub mod tracking;

pub use homogeneous::{FreeFlight, Homogeneous};
pub use phase::Phase;

use crate::error::{Diagnostics, Result};
use crate::scene_description::Plugin;

/// A medium of the scene.
#[derive(Clone, Debug)]
pub struct Medium {
    /// `id` or `<medium type=..>` with its line, for messages and `info`.
    pub name: String,
    pub model: Homogeneous,
    /// Index into `Scene::bsdfs` of its `Bsdf::Phase`: the material of its volume points.
    pub phase_bsdf: usize,
}

/// Everything about media a scene holds; empty for scenes without media.
#[derive(Clone, Debug, Default)]
pub struct SceneMedia {
    pub media: Vec<Medium>,
    /// (interior, exterior) per shape, parallel to `Scene::shapes`: indices into `media`.
    pub boundaries: Vec<(Option<u32>, Option<u32>)>,
    /// The medium the camera is in (the sensor's nested `<medium>`).
    pub camera: Option<u32>,
    /// True when some shape has a `null` BSDF (shadow rays must then pass through surfaces).
    pub has_null: bool,
    /// Volume gather points sampled per eye-ray segment inside a medium (`--medium-samples`).
    pub samples: u32,
}

/// Default of `--medium-samples`.
pub const DEFAULT_MEDIUM_SAMPLES: u32 = 2;

impl SceneMedia {
    /// True when shadow rays can ignore media and null surfaces altogether.
    pub fn is_trivial(&self) -> bool {
        self.media.is_empty() && !self.has_null
    }

    /// The medium after a ray with direction `d` crosses the surface of `shape` (unit
    /// geometric normal `ng`) while in `current`.
    pub fn after_crossing(
        &self,
        shape: usize,
        ng: crate::math::Vec3,
        d: crate::math::Vec3,
        current: Option<u32>,
    ) -> Option<u32> {
        match self.boundaries.get(shape) {
            Some(&(int, ext)) if int.is_some() || ext.is_some() => {
                if ng.dot(d) > 0.0 {
                    ext
                } else {
                    int
                }
            }
            _ => current,
        }
    }

    pub fn get(&self, m: Option<u32>) -> Option<&Medium> {
        m.and_then(|i| self.media.get(i as usize))
    }
}

/// The medium types [`from_plugin`] builds.
pub const PLUGINS: &[&str] = &["homogeneous"];

/// Builds a `<medium>`'s model; `None` (with a warning, an error under `--strict`) for types
/// other than `homogeneous`.
pub fn from_plugin(p: &Plugin, diag: &Diagnostics) -> Result<Option<Homogeneous>> {
    if p.tag != "medium" {
        return Err(p.error(format!("expected a <medium>, found <{}>", p.tag)));
    }
    match p.kind.as_str() {
        "homogeneous" => Ok(Some(Homogeneous::from_plugin(p, diag)?)),
        other => {
            diag.warn_at(
                &p.loc,
                format!(
                    "{}: medium type \"{other}\" is not supported (only homogeneous), ignored: \
                     rays cross it as vacuum",
                    p.describe()
                ),
            )?;
            Ok(None)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn crossings_switch_media_only_at_transitions() {
        let m = SceneMedia {
            // Shape 0: no media (e.g. a wall); 1: interior 0 only; 2: interior 1, exterior 0.
            boundaries: vec![(None, None), (Some(0), None), (Some(1), Some(0))],
            ..Default::default()
        };
        let (n, into, out) = (Vec3::Z, -Vec3::Z, Vec3::Z);
        // Not a transition: whatever the ray was in, it stays in.
        assert_eq!(m.after_crossing(0, n, into, Some(3)), Some(3));
        assert_eq!(m.after_crossing(0, n, out, None), None);
        // Against the normal: into the interior; along it: into the exterior (None if unset).
        assert_eq!(m.after_crossing(1, n, into, None), Some(0));
        assert_eq!(m.after_crossing(1, n, out, Some(0)), None);
        assert_eq!(m.after_crossing(2, n, into, Some(0)), Some(1));
        assert_eq!(m.after_crossing(2, n, out, Some(1)), Some(0));
        // Shapes beyond the table (none in a scene without media) are not transitions.
        assert_eq!(m.after_crossing(7, n, into, Some(2)), Some(2));
        assert!(SceneMedia::default().is_trivial());
    }
}
