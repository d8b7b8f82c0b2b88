//! Volume lights: the VPLs that particles leave where they scatter inside a medium
//! ([`super::vpl`]). A particle of flux Φ travelling along `travel` and scattered at x makes
//! in-scattered radiance whose contribution to a receiver y (material term M there) is
//!
//!   Φ · p(x→y, −travel) · T(x, y) · V · M / d²,
//!
//! p the medium's phase function (per steradian; Φ already carries the free-flight weight
//! T σ_s / pdf). So a volume light is an omni light whose intensity profile is the phase
//! function about its direction of incidence: G = p / d², I = Φ. Near the light, d² is clamped
//! from below as for surface VPLs ([`super::clamped_geometry`], `PointLights::indirect_min_dist2`).
//!
//! In the light tree ([`crate::lighttree::LightType::Volume`]) each light stands at its
//! position with the phase's [`peak`](Phase::peak) as its "normal": a node's cone bounds the
//! peaks, and the bound on p over a cluster is the phase's value at the smallest angle the cone
//! allows between a peak and the directions to the receiver (`cuts::bounds::volume_bound`).

use super::point_light::{clamp_distance, towards, Geometry};
use crate::color::Rgb;
use crate::math::Vec3;
use crate::media::Phase;

#[derive(Clone, Copy, Debug)]
pub struct VolumeLight {
    pub position: Vec3,
    /// Unit direction the particle travelled in when it scattered here.
    pub travel: Vec3,
    /// Flux Φ scattered here (W); the light's intensity towards ω is Φ · p(ω, −travel).
    pub intensity: Rgb,
    /// The phase function of the medium it scattered in.
    pub phase: Phase,
}

impl VolumeLight {
    /// G = p(x→receiver, −travel) / d² at receiver `x`.
    pub fn geometry(&self, x: Vec3) -> Option<Geometry> {
        let (wi, dist, d2) = towards(self.position, x)?;
        // Phase conventions (media::phase): to_view = towards the receiver, to_light = where
        // the particle came from.
        let g = self.phase.eval(-wi, -self.travel) / d2;
        (g > 0.0 && g.is_finite()).then_some(Geometry { wi, dist, g })
    }

    /// [`geometry`](Self::geometry) with d² clamped from below at `min_dist2` (as surface
    /// VPLs, [`super::clamped_geometry`]), and the unclamped G beside it.
    pub fn clamped_geometry(&self, x: Vec3, min_dist2: f32) -> Option<(Geometry, f32)> {
        Some(clamp_distance(self.geometry(x)?, min_dist2))
    }
}

/// Sum of the volume lights' power, Σ Φ (the phase function integrates to 1), for energy
/// checks.
pub fn total_power(lights: &[VolumeLight]) -> Rgb {
    lights.iter().fold(Rgb::ZERO, |acc, l| acc + l.intensity)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intensity_profile_is_the_phase_about_the_incidence() {
        let hg = Phase::HenyeyGreenstein { g: 0.7 };
        let l = VolumeLight {
            position: Vec3::ZERO,
            travel: Vec3::X,
            intensity: Rgb::ONE,
            phase: hg,
        };
        // A receiver straight ahead sees the forward peak, one behind the backward tail.
        let ahead = l.geometry(Vec3::new(2.0, 0.0, 0.0)).unwrap();
        let behind = l.geometry(Vec3::new(-2.0, 0.0, 0.0)).unwrap();
        let peak = hg.eval(Vec3::X, -Vec3::X);
        assert!((ahead.g - peak / 4.0).abs() < 1e-6 * peak);
        assert!(behind.g < ahead.g * 0.05);
        assert!((ahead.wi + Vec3::X).length() < 1e-6 && ahead.dist == 2.0);
        // The clamp: G = p / max(d², min_dist2), the unclamped value beside it.
        let (c, raw) = l.clamped_geometry(Vec3::new(0.1, 0.0, 0.0), 0.04).unwrap();
        assert!((raw / c.g - 4.0).abs() < 1e-4, "{raw} {}", c.g);
        assert!(l.geometry(Vec3::ZERO).is_none());
    }
}
