//! The environment: radiance arriving from infinitely far away, stored as a latitude-longitude
//! map with Mitsuba 3's `envmap` conventions. `envmap` and `constant` both build one; a sky
//! model can too, through [`Environment::from_lat_long`].
//!
//! Conventions (Mitsuba 3 `src/emitters/envmap.cpp`, checked numerically in the tests):
//! - local direction d ↦ u = atan2(d.x, −d.z) / 2π, v = acos(d.y) / π (y is up; u = 0 looks
//!   along −z); world directions go to local ones through the inverse of `to_world`;
//! - the image is extended by one column (a copy of the first) so lookups wrap around;
//!   columns sit at texel centres (u = (x + ½) / width) but rows at vertices: the first row is
//!   the north pole (v = 0), the last row the south pole (v = 1);
//! - values are interpolated bilinearly between the four surrounding grid samples, times
//!   `scale`.

use std::f32::consts::PI;
use std::sync::Arc;

use crate::color::Rgb;
use crate::math::{Transform, Vec2, Vec3};
use crate::textures::Image;

#[derive(Clone, Debug)]
pub struct Environment {
    /// Mitsuba's sample grid, already scaled: `cols = width + 1` columns (the last repeats
    /// the first), `rows = height` rows, row-major from the north pole.
    grid: Arc<[Rgb]>,
    cols: usize,
    rows: usize,
    to_world: Transform,
    /// The sky of a `sunsky` emitter rather than a map (`envmap`, `constant`): for the stats.
    pub is_sky: bool,
}

impl Environment {
    /// An environment from a lat-long image (row 0 = the top of the image = straight up in
    /// local space), placed by `to_world` and multiplied by `scale`. Mitsuba refuses maps
    /// smaller than 2×3 pixels, and so does this.
    pub fn from_lat_long(image: &Image, to_world: Transform, scale: f32) -> Result<Self, String> {
        let (w, h) = (image.width as usize, image.height as usize);
        if w < 2 || h < 3 || image.texels.len() != w * h {
            return Err(format!(
                "the environment map resolution must be at least 2×3 pixels (got {w}×{h})"
            ));
        }
        if !scale.is_finite() {
            return Err(format!("scale must be finite (got {scale})"));
        }
        let cols = w + 1;
        let mut grid = Vec::with_capacity(cols * h);
        for row in image.texels.chunks_exact(w) {
            grid.extend(row.iter().map(|&t| t * scale));
            grid.push(row[0] * scale);
        }
        Ok(Environment {
            grid: grid.into(),
            cols,
            rows: h,
            to_world,
            is_sky: false,
        })
    }

    /// The same radiance from every direction (Mitsuba `constant`).
    pub fn constant(radiance: Rgb) -> Self {
        let image = Image {
            width: 2,
            height: 3,
            texels: vec![radiance; 6],
        };
        Self::from_lat_long(&image, Transform::IDENTITY, 1.0)
            .expect("a 2×3 constant map is always valid")
    }

    /// Radiance arriving from world direction `dir` (pointing away from the scene, e.g. the
    /// direction of an escaping ray; need not be unit length).
    pub fn eval(&self, dir: Vec3) -> Rgb {
        self.eval_local(self.to_local(dir))
    }

    /// Radiance from a direction in the map's own frame.
    pub fn eval_local(&self, d: Vec3) -> Rgb {
        self.eval_uv(direction_to_uv(d))
    }

    /// Bilinear lookup at lat-long coordinates, exactly as Mitsuba's `eval_spectrum`.
    pub fn eval_uv(&self, uv: Vec2) -> Rgb {
        if !uv.is_finite() {
            return Rgb::ZERO;
        }
        let (cols, rows) = (self.cols, self.rows);
        // u wraps around; v is clamped (Mitsuba wraps it too, but only v = 1, the south pole,
        // can reach the wrap, and there it means the last row).
        let u = uv.x - self.half_texel();
        let mut uv = Vec2::new(u - u.floor(), uv.y.clamp(0.0, 1.0));
        uv *= Vec2::new((cols - 1) as f32, (rows - 1) as f32);
        let x = (uv.x as usize).min(cols - 2);
        let y = (uv.y as usize).min(rows - 2);
        let w1 = uv - Vec2::new(x as f32, y as f32);
        let w0 = Vec2::ONE - w1;
        let i = y * cols + x;
        let g = &self.grid;
        let top = g[i] * w0.x + g[i + 1] * w1.x;
        let bottom = g[i + cols] * w0.x + g[i + cols + 1] * w1.x;
        top * w0.y + bottom * w1.y
    }

    /// Half a texel in u: the grid's columns sit at texel centres.
    pub fn half_texel(&self) -> f32 {
        0.5 / (self.cols - 1) as f32
    }

    /// (columns, rows) of the sample grid, the periodic column included.
    pub fn grid_size(&self) -> (usize, usize) {
        (self.cols, self.rows)
    }

    /// A grid sample (scaled), column `x < cols`, row `y < rows`.
    pub fn grid_value(&self, x: usize, y: usize) -> Rgb {
        self.grid[y * self.cols + x]
    }

    /// World direction → unit direction in the map's frame.
    pub fn to_local(&self, dir: Vec3) -> Vec3 {
        // Mitsuba does not normalise here; for the rotations `to_world` normally holds the
        // two agree, and normalising keeps acos meaningful under a scaling transform.
        self.to_world.inverse().vector(dir).normalize_or_zero()
    }

    /// Direction in the map's frame → unit world direction.
    pub fn to_world(&self, local: Vec3) -> Vec3 {
        self.to_world.vector(local).normalize_or_zero()
    }
}

/// Lat-long coordinates of a local direction (Mitsuba's `direction_to_uv`).
pub fn direction_to_uv(d: Vec3) -> Vec2 {
    Vec2::new(
        d.x.atan2(-d.z) * (0.5 / PI),
        d.y.clamp(-1.0, 1.0).acos() * (1.0 / PI),
    )
}

/// The local direction at lat-long coordinates (inverse of [`direction_to_uv`]).
pub fn uv_to_direction(uv: Vec2) -> Vec3 {
    let (sin_theta, cos_theta) = (uv.y * PI).sin_cos();
    let (sin_phi, cos_phi) = (uv.x * 2.0 * PI).sin_cos();
    Vec3::new(sin_phi * sin_theta, cos_theta, -cos_phi * sin_theta)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Mat4;

    /// The 8×5 test image of `scripts/envmap_eval_mitsuba.py`: texel (x, y) =
    /// (1 + x, 1 + 10 y, 1 + x y).
    fn test_image() -> Image {
        let (w, h) = (8u32, 5u32);
        let mut texels = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let (x, y) = (x as f32, y as f32);
                texels.push(Rgb::new(1.0 + x, 1.0 + 10.0 * y, 1.0 + x * y));
            }
        }
        Image {
            width: w,
            height: h,
            texels,
        }
    }

    fn close(a: Rgb, b: [f32; 3]) -> bool {
        (0..3).all(|i| (a.0[i] - b[i]).abs() <= 1e-4 * b[i].abs().max(1.0))
    }

    /// Mitsuba 3.9.1 (`scalar_rgb`), `envmap` built from the image above with `scale` 2,
    /// `eval` with `si.wi = −d` (see `scripts/envmap_eval_mitsuba.py`): d, value, as printed.
    #[allow(clippy::excessive_precision)]
    const MITSUBA_IDENTITY: &[([f32; 3], [f32; 3])] = &[
        ([0.0, 0.0, -1.0], [9.0, 42.0, 16.0]),
        ([1.0, 0.0, 0.0], [5.0, 42.0, 8.0]),
        ([0.0, 1.0, 0.0], [9.0, 2.0, 2.0]),
        ([0.0, -1.0, 0.0], [9.0, 82.0, 30.0]),
        ([0.3, 0.5, -0.8], [2.604790, 28.517149, 2.801866]),
        ([-0.6, -0.2, 0.4], [11.502663, 48.889492, 24.278751]),
        ([0.1, 0.9, 0.2], [7.819331, 8.201213, 3.804346]),
    ];
    /// The same with `to_world` = rotate(z, 90°) · rotate(x, 30°).
    #[allow(clippy::excessive_precision)]
    const MITSUBA_ROTATED: &[([f32; 3], [f32; 3])] = &[
        ([0.0, 0.0, -1.0], [9.0, 55.333328, 20.666666]),
        ([1.0, 0.0, 0.0], [9.0, 68.666664, 25.333334]),
        ([0.0, 1.0, 0.0], [5.0, 42.0, 8.0]),
        ([0.0, -1.0, 0.0], [13.0, 42.0, 24.0]),
        ([0.3, 0.5, -0.8], [2.895496, 60.576885, 4.622768]),
        ([-0.6, -0.2, 0.4], [12.419364, 9.077351, 5.687074]),
        ([0.1, 0.9, 0.2], [5.619052, 41.632099, 9.171532]),
    ];

    #[test]
    fn lookups_match_mitsuba() {
        let env = Environment::from_lat_long(&test_image(), Transform::IDENTITY, 2.0).unwrap();
        for &(d, want) in MITSUBA_IDENTITY {
            let got = env.eval(Vec3::from(d));
            assert!(close(got, want), "{d:?}: {got:?} vs Mitsuba {want:?}");
        }
        let m =
            Mat4::from_rotation_z(90f32.to_radians()) * Mat4::from_rotation_x(30f32.to_radians());
        let env = Environment::from_lat_long(&test_image(), Transform::new(m), 2.0).unwrap();
        for &(d, want) in MITSUBA_ROTATED {
            let got = env.eval(Vec3::from(d));
            assert!(
                close(got, want),
                "rotated {d:?}: {got:?} vs Mitsuba {want:?}"
            );
        }
    }

    #[test]
    fn uv_and_direction_are_inverse() {
        for &(u, v) in &[(0.1, 0.2), (0.7, 0.9), (0.45, 0.5), (0.99, 0.01)] {
            let uv = Vec2::new(u, v);
            let back = direction_to_uv(uv_to_direction(uv));
            let back = Vec2::new(back.x.rem_euclid(1.0), back.y);
            assert!((back - uv).abs().max_element() < 1e-5, "{uv:?} → {back:?}");
        }
    }

    #[test]
    fn constant_is_constant_and_small_maps_are_refused() {
        let env = Environment::constant(Rgb::new(0.5, 1.0, 2.0));
        for d in [Vec3::X, Vec3::Y, -Vec3::Y, Vec3::new(0.3, -0.4, 0.8)] {
            assert!(close(env.eval(d), [0.5, 1.0, 2.0]));
        }
        let tiny = Image {
            width: 2,
            height: 2,
            texels: vec![Rgb::ONE; 4],
        };
        let e = Environment::from_lat_long(&tiny, Transform::IDENTITY, 1.0).unwrap_err();
        assert!(e.contains("2×3"), "{e}");
    }
}
