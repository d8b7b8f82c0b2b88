//! Point lights whose colour depends on the direction they shine in: textured spots
//! (Mitsuba's spot `texture`, an image projected over the cone) and projectors. The omni light
//! carries an upper bound of the intensity over all directions, and each direction reads
//! the actual intensity over that bound: a tint in [0, 1] per channel, so that every bound
//! built from light intensities still holds, while a light alone (a leaf, brute force) gets
//! exactly its intensity.

use crate::color::Rgb;
use crate::emitters::{ProjectorEmitter, SpotEmitter, SpotProfile};
use crate::math::{Transform, Vec3};

/// [`super::PointLights::omni_tint_index`] of an omni light whose colour is the same in every
/// direction.
pub const NO_TINT: u32 = u32::MAX;

/// How one omni light's intensity varies with direction, relative to the bound it carries.
#[derive(Clone, Debug)]
pub struct OmniTint {
    /// World to the light's own frame (+z its axis), for directions.
    to_local: Transform,
    source: Source,
    /// 1 / the bound the omni light carries, per channel (0 where that is 0).
    inv_max: Rgb,
}

#[derive(Clone, Debug)]
enum Source {
    Spot(SpotEmitter),
    Projector(ProjectorEmitter),
}

fn inverse(max: Rgb) -> Rgb {
    max.map(|m| if m > 0.0 { 1.0 / m } else { 0.0 })
}

impl OmniTint {
    /// The spot's texture, if it has one, and the factor its omni light's intensity carries.
    pub fn spot(spot: &SpotEmitter) -> Option<(OmniTint, Rgb)> {
        let max = spot.texture.as_ref()?.max();
        let t = OmniTint {
            to_local: spot.to_world.inverse(),
            source: Source::Spot(spot.clone()),
            inv_max: inverse(max),
        };
        Some((t, max))
    }

    /// A projector as an omni light: the tint, the intensity bound the light carries, and
    /// the hard-edged cone around its frustum (the bounds' spot cone).
    pub fn projector(p: &ProjectorEmitter) -> (OmniTint, Rgb, SpotProfile) {
        let max = p.max_intensity();
        let cutoff = p.cos_corner().clamp(-1.0, 1.0).acos().to_degrees();
        let t = OmniTint {
            to_local: p.to_world.inverse(),
            source: Source::Projector(p.clone()),
            inv_max: inverse(max),
        };
        (t, max, SpotProfile::new(cutoff, cutoff))
    }

    /// The intensity towards `dir` (world) over the bound the light carries.
    pub fn tint(&self, dir: Vec3) -> Rgb {
        let local = self.to_local.vector(dir);
        if !(local.z > 0.0) {
            return Rgb::ZERO;
        }
        let own = match &self.source {
            Source::Spot(s) => s.texture_at(local),
            Source::Projector(p) => p.intensity_towards(local.normalize()),
        };
        own * self.inv_max
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::emitters::SpotProfile;
    use crate::math::{Mat4, Vec2};
    use crate::textures::{Checkerboard, Texture, UvTransform};
    use std::sync::Arc;

    /// A spot along +z, 20° cutoff, with a 2×2 checkerboard of 0.2 and 1.0: the four
    /// quadrants of the cone read the four cells, as Mitsuba's uv (0.5 + 0.5 x / (z tan θ)).
    #[test]
    fn quadrants_of_the_cone_read_the_cells_of_the_texture() {
        let board = Checkerboard {
            color0: Texture::Constant(Rgb::splat(0.2)),
            color1: Texture::Constant(Rgb::splat(1.0)),
            to_uv: UvTransform::from_transform(&Transform::new(Mat4::IDENTITY)),
        };
        let spot = SpotEmitter {
            to_world: Transform::new(Mat4::IDENTITY),
            intensity: Rgb::splat(3.0),
            profile: SpotProfile::new(20.0, 15.0),
            texture: Some(Texture::Checkerboard(Arc::new(board.clone()))),
        };
        let (t, max) = OmniTint::spot(&spot).unwrap();
        assert_eq!(max, Rgb::splat(1.0));
        let d = |x: f32, y: f32| Vec3::new(x, y, 1.0).normalize();
        for (x, y) in [(0.1, 0.1), (-0.1, 0.1), (0.1, -0.1), (-0.1, -0.1)] {
            let uv = Vec2::new(
                0.5 + 0.5 * x / 20f32.to_radians().tan(),
                0.5 + 0.5 * y / 20f32.to_radians().tan(),
            );
            let want = board.eval(uv);
            assert_eq!(t.tint(d(x, y)), want, "({x}, {y})");
            assert_eq!(spot.texture_at(d(x, y)), want);
        }
        // Cells differ across the axis, and nothing leaves backwards.
        assert_ne!(t.tint(d(0.1, 0.1)), t.tint(d(-0.1, 0.1)));
        assert_eq!(t.tint(-Vec3::Z), Rgb::ZERO);
    }

    /// What keeps the bounds valid: for any direction and a coloured texture, the tint lies in
    /// [0, 1] per channel, and the light's intensity (× max) times it is the spot's own
    /// intensity times the texture, so the light alone is exact.
    #[test]
    fn tints_stay_within_one_and_restore_the_texture() {
        let board = Checkerboard {
            color0: Texture::Constant(Rgb::new(0.2, 0.5, 0.9)),
            color1: Texture::Constant(Rgb::new(1.0, 0.1, 0.3)),
            to_uv: UvTransform::from_transform(&Transform::new(Mat4::from_scale(Vec3::splat(7.0)))),
        };
        let to_world = Transform::new(Mat4::from_rotation_x(0.7) * Mat4::from_rotation_z(0.3));
        let spot = SpotEmitter {
            to_world,
            intensity: Rgb::new(2.0, 3.0, 4.0),
            profile: SpotProfile::new(40.0, 30.0),
            texture: Some(Texture::Checkerboard(Arc::new(board))),
        };
        let (t, max) = OmniTint::spot(&spot).unwrap();
        assert_eq!(max, Rgb::new(1.0, 0.5, 0.9));
        let mut rng = crate::math::sampling::Rng::new(5, 0);
        for _ in 0..10_000 {
            // A direction in the forward half of the cone's frame, mostly inside the cone.
            let u = rng.next_2d();
            let d = to_world
                .vector(Vec3::new(2.0 * u.x - 1.0, 2.0 * u.y - 1.0, 1.2))
                .normalize();
            let tint = t.tint(d);
            for c in [tint.r(), tint.g(), tint.b()] {
                assert!((0.0..=1.0 + 1e-6).contains(&c), "{tint:?} towards {d:?}");
            }
            let (light, own) = (
                spot.intensity * max * tint,
                spot.intensity * spot.texture_at(to_world.inverse().vector(d)),
            );
            assert!(
                (light - own).luminance().abs() < 1e-5,
                "{light:?} vs {own:?}"
            );
        }
    }
}
