//! Mitsuba 3's `projector`: a pinhole that projects an image (`irradiance`, on the virtual
//! image plane at z = 1) into the scene, the reciprocal of the perspective camera: the same
//! fov rules and pixel-to-direction mapping. Towards local direction ω (unit, +z the axis)
//! inside the frustum its intensity is π · scale · E(uv) / cos³θ, so that a constant image
//! lights a plane facing it at z = 1 evenly.

use std::f32::consts::PI;

use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::math::{Transform, Vec2, Vec3};
use crate::scene_description::Plugin;
use crate::sensors::fov_x_degrees;
use crate::textures::{self, Texture};

#[derive(Clone, Debug)]
pub struct ProjectorEmitter {
    pub to_world: Transform,
    pub scale: f32,
    pub irradiance: Texture,
    /// tan of half the field of view along x and y (the image's aspect).
    pub tan_half: Vec2,
}

impl ProjectorEmitter {
    pub fn from_plugin(p: &Plugin, diag: &Diagnostics) -> Result<Self> {
        let to_world = p.transform("to_world")?;
        let scale = p.float("scale", 1.0)?;
        let irradiance = textures::color_param(p, "irradiance", Rgb::ONE, diag)?;
        // The fov applies to the image's own shape, as a camera's to its film.
        let (w, h) = match &irradiance {
            Texture::Bitmap(b) => b.resolution(),
            _ => (1, 1),
        };
        let aspect = w as f32 / h as f32;
        let tan_x = (0.5 * fov_x_degrees(p, aspect)?.to_radians()).tan();
        Ok(ProjectorEmitter {
            to_world,
            scale,
            irradiance,
            tan_half: Vec2::new(tan_x, tan_x / aspect),
        })
    }

    pub fn position(&self) -> Vec3 {
        self.to_world.point(Vec3::ZERO)
    }

    pub fn axis(&self) -> Vec3 {
        self.to_world.vector(Vec3::Z).normalize_or_zero()
    }

    /// The image's uv for light leaving along `local` (the camera's mapping inverted:
    /// u = (1 − x / (z tan_x)) / 2, v likewise); `None` outside the frustum.
    pub fn uv(&self, local: Vec3) -> Option<Vec2> {
        if !(local.z > 0.0) {
            return None;
        }
        let u = 0.5 * (1.0 - local.x / (local.z * self.tan_half.x));
        let v = 0.5 * (1.0 - local.y / (local.z * self.tan_half.y));
        ((0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v)).then_some(Vec2::new(u, v))
    }

    /// Intensity (W/sr) towards `local` (unit, in the projector's frame).
    pub fn intensity_towards(&self, local: Vec3) -> Rgb {
        match self.uv(local) {
            Some(uv) => self.irradiance.eval(uv) * (PI * self.scale / local.z.powi(3)),
            None => Rgb::ZERO,
        }
    }

    /// cos of the angle between the axis and the frustum's corners: the cone that holds it.
    pub fn cos_corner(&self) -> f32 {
        1.0 / (1.0 + self.tan_half.length_squared()).sqrt()
    }

    /// An upper bound on [`ProjectorEmitter::intensity_towards`] per channel: the image's
    /// maximum at the corners, where 1/cos³θ is largest.
    pub fn max_intensity(&self) -> Rgb {
        self.irradiance.max() * (PI * self.scale / self.cos_corner().powi(3))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Mat4;

    fn projector(fov_x: f32, aspect: f32) -> ProjectorEmitter {
        let tan_x = (0.5 * fov_x.to_radians()).tan();
        ProjectorEmitter {
            to_world: Transform::new(Mat4::IDENTITY),
            scale: 2.0,
            irradiance: Texture::Constant(Rgb::splat(0.5)),
            tan_half: Vec2::new(tan_x, tan_x / aspect),
        }
    }

    /// A constant image lights the plane z = 1 evenly: intensity / d² · cos(incidence) is
    /// π · scale · E everywhere inside the frustum, nothing outside.
    #[test]
    fn constant_image_gives_even_irradiance_at_unit_depth() {
        let p = projector(90.0, 2.0);
        for (x, y) in [(0.0, 0.0), (0.9, 0.4), (-0.7, -0.45), (0.3, 0.2)] {
            let q = Vec3::new(x, y, 1.0);
            let (d, dir) = (q.length(), q.normalize());
            let e = p.intensity_towards(dir) * (dir.z / (d * d));
            assert!((e.r() - PI * 2.0 * 0.5).abs() < 1e-4, "({x}, {y}): {e:?}");
            assert!(e.r() <= p.max_intensity().r() + 1e-4);
        }
        // Outside the frustum (|x| > 1, |y| > 0.5 at z = 1) and behind: dark.
        assert!(p
            .intensity_towards(Vec3::new(1.1, 0.0, 1.0).normalize())
            .is_black());
        assert!(p
            .intensity_towards(Vec3::new(0.0, 0.6, 1.0).normalize())
            .is_black());
        assert!(p.intensity_towards(-Vec3::Z).is_black());
    }

    /// The image's corners are the frustum's: u runs from +x (0) to −x (1) and v from +y to
    /// −y, as the perspective camera maps its film.
    #[test]
    fn uv_inverts_the_cameras_mapping() {
        let p = projector(60.0, 1.5);
        let (tx, ty) = (p.tan_half.x, p.tan_half.y);
        for (u, v) in [(0.0f32, 0.0f32), (1.0, 1.0), (0.25, 0.8), (0.5, 0.5)] {
            let local = Vec3::new((1.0 - 2.0 * u) * tx, (1.0 - 2.0 * v) * ty, 1.0).normalize();
            let uv = p.uv(local).unwrap();
            assert!(
                (uv - Vec2::new(u, v)).length() < 1e-5,
                "{uv:?} for ({u}, {v})"
            );
        }
        assert!(
            (p.cos_corner() - 1.0 / (1.0 + tx * tx + ty * ty).sqrt()).abs() < 1e-7,
            "corner"
        );
    }
}
