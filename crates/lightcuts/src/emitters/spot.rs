use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::math::Vec2;
use crate::math::{Transform, Vec3};
use crate::scene_description::Plugin;
use crate::textures::{self, Texture};

/// Mitsuba `spot`: a point light shining along local +z with a smooth angular falloff.
/// Intensity (W/sr) is the value on the axis, times `texture` where there is one: an image
/// projected over the cone ([`SpotEmitter::texture_uv`]).
#[derive(Clone, Debug)]
pub struct SpotEmitter {
    pub to_world: Transform,
    pub intensity: Rgb,
    pub profile: SpotProfile,
    pub texture: Option<Texture>,
}

/// Mitsuba's falloff: 1 inside `beam_width`, falling linearly *in angle* to 0 at `cutoff_angle`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotProfile {
    pub cutoff: f32,
    pub cos_cutoff: f32,
    pub cos_beam: f32,
    pub inv_transition: f32,
}

impl SpotProfile {
    pub fn new(cutoff_deg: f32, beam_deg: f32) -> Self {
        let cutoff = cutoff_deg.to_radians();
        let beam = beam_deg.to_radians().min(cutoff);
        SpotProfile {
            cutoff,
            cos_cutoff: cutoff.cos(),
            cos_beam: beam.cos(),
            // A zero-width transition is a hard edge: the linear part is never reached.
            inv_transition: if cutoff > beam {
                1.0 / (cutoff - beam)
            } else {
                0.0
            },
        }
    }

    /// Falloff factor for a unit direction in the spot's local frame.
    pub fn falloff(&self, cos_theta: f32) -> f32 {
        if cos_theta <= self.cos_cutoff {
            0.0
        } else if cos_theta >= self.cos_beam {
            1.0
        } else {
            ((self.cutoff - cos_theta.clamp(-1.0, 1.0).acos()) * self.inv_transition)
                .clamp(0.0, 1.0)
        }
    }
}

impl SpotEmitter {
    pub fn from_plugin(p: &Plugin, diag: &Diagnostics) -> Result<Self> {
        let to_world = p.transform("to_world")?;
        let intensity = p.rgb_opt("intensity")?.unwrap_or(Rgb::ONE);
        let cutoff = p.float("cutoff_angle", 20.0)?;
        let beam = p.float("beam_width", cutoff * 0.75)?;
        if !(cutoff > 0.0 && cutoff <= 180.0) {
            return Err(p.error(format!(
                "cutoff_angle must be in (0, 180] degrees, got {cutoff}"
            )));
        }
        if beam > cutoff {
            return Err(p.error(format!(
                "beam_width ({beam}) exceeds cutoff_angle ({cutoff})"
            )));
        }
        let texture = if p.has("texture") {
            Some(textures::color_param(p, "texture", Rgb::ONE, diag)?)
        } else {
            None
        };
        Ok(SpotEmitter {
            to_world,
            intensity,
            profile: SpotProfile::new(cutoff, beam),
            texture,
        })
    }

    pub fn position(&self) -> Vec3 {
        self.to_world.point(Vec3::ZERO)
    }

    pub fn axis(&self) -> Vec3 {
        self.to_world.vector(Vec3::Z).normalize_or_zero()
    }

    /// Where the texture is read for light leaving along `local` (a direction in the spot's
    /// own frame, +z the axis): as Mitsuba's spot, the cone's tangent plane z = 1 scaled so
    /// that the cutoff circle touches the edges of the unit square.
    pub fn texture_uv(&self, local: Vec3) -> Vec2 {
        let f = self.profile.cutoff.tan() * local.z;
        Vec2::new(0.5 + 0.5 * local.x / f, 0.5 + 0.5 * local.y / f)
    }

    /// The texture's value for light leaving along `local` (spot frame): 1 without a
    /// texture, 0 behind the spot.
    pub fn texture_at(&self, local: Vec3) -> Rgb {
        match &self.texture {
            None => Rgb::ONE,
            Some(_) if !(local.z > 0.0) => Rgb::ZERO,
            Some(t) => t.eval(self.texture_uv(local)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn falloff_matches_mitsuba_profile() {
        let s = SpotProfile::new(20.0, 15.0);
        assert_eq!(s.falloff(1.0), 1.0);
        assert_eq!(s.falloff(14.9f32.to_radians().cos()), 1.0);
        assert_eq!(s.falloff(20.1f32.to_radians().cos()), 0.0);
        let mid = s.falloff(17.5f32.to_radians().cos());
        assert!((mid - 0.5).abs() < 1e-3, "{mid}");
    }
}
