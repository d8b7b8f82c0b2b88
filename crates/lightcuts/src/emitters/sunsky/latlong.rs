//! Mitsuba 3's `envmap` lat-long convention (measured from Mitsuba 3.9.1's `envmap.eval` on a
//! synthetic image, see the test): +Y is up, u = atan2(d.x, −d.z) / 2π (mod 1) with texel
//! centres at (x + ½) / width, and v = acos(d.y) / π with the first and last rows *on* the
//! poles, row y at v = y / (height − 1).

use crate::math::Vec3;

/// World direction of texel (x, y)'s centre.
pub fn pixel_direction(x: u32, y: u32, width: u32, height: u32) -> Vec3 {
    let u = (x as f64 + 0.5) / width.max(1) as f64;
    let v = y as f64 / (height.max(2) - 1) as f64;
    uv_direction(u, v)
}

pub fn uv_direction(u: f64, v: f64) -> Vec3 {
    let phi = std::f64::consts::TAU * u;
    let theta = std::f64::consts::PI * v;
    Vec3::new(
        (theta.sin() * phi.sin()) as f32,
        theta.cos() as f32,
        (-theta.sin() * phi.cos()) as f32,
    )
}

/// (u, v) ∈ [0, 1)² × [0, 1] of a unit direction.
pub fn direction_uv(d: Vec3) -> (f64, f64) {
    let u = (d.x as f64).atan2(-d.z as f64) / std::f64::consts::TAU;
    (
        u.rem_euclid(1.0),
        (d.y as f64).clamp(-1.0, 1.0).acos() / std::f64::consts::PI,
    )
}

/// Solid angle a texel in row y stands for: rows are spaced π/(height − 1) apart with half rows
/// at the poles, so the weights sum to 4π.
pub fn texel_solid_angle(y: u32, width: u32, height: u32) -> f64 {
    use std::f64::consts::{PI, TAU};
    let h = height.max(2);
    let dtheta = PI / (h - 1) as f64;
    let lo = (y as f64 - 0.5).max(0.0) * dtheta;
    let hi = (y as f64 + 0.5).min((h - 1) as f64) * dtheta;
    (lo.cos() - hi.cos()) * TAU / width.max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bilinear lookup as Mitsuba's envmap does it: u wraps around texel centres, v clamps
    /// between rows placed on the poles.
    fn lookup(img: &[[f32; 2]], w: usize, h: usize, d: Vec3) -> [f32; 2] {
        let (u, v) = direction_uv(d.normalize());
        let fx = u * w as f64 - 0.5;
        let fy = v * (h - 1) as f64;
        let (x0, y0) = (fx.floor(), fy.floor().min((h - 2) as f64));
        let (tx, ty) = ((fx - x0) as f32, (fy - y0) as f32);
        let xi = |x: f64| (x as i64).rem_euclid(w as i64) as usize;
        let at = |x: usize, y: usize| img[y * w + x];
        let (xa, xb, ya) = (xi(x0), xi(x0 + 1.0), y0 as usize);
        std::array::from_fn(|c| {
            let top = at(xa, ya)[c] * (1.0 - tx) + at(xb, ya)[c] * tx;
            let bot = at(xa, ya + 1)[c] * (1.0 - tx) + at(xb, ya + 1)[c] * tx;
            top * (1.0 - ty) + bot * ty
        })
    }

    /// An 8×4 image with texel (x, y) = (x + 1, y + 1, 1), evaluated by Mitsuba 3.9.1:
    /// `mi.load_dict({'type': 'envmap', 'bitmap': mi.Bitmap(img)}).eval(si)` with
    /// `si.wi = -d` (scalar_rgb; script in `scripts/sky_compare.py --convention`).
    #[test]
    fn matches_mitsuba_envmap_eval() {
        let (w, h) = (8, 4);
        let img: Vec<[f32; 2]> = (0..h)
            .flat_map(|y| (0..w).map(move |x| [x as f32 + 1.0, y as f32 + 1.0]))
            .collect();
        let cases = [
            (Vec3::new(1.0, 0.0, 0.0), [2.5, 2.5]),
            (Vec3::new(-1.0, 0.0, 0.0), [6.5, 2.5]),
            (Vec3::new(0.0, 0.0, -1.0), [4.5, 2.5]),
            (Vec3::new(0.0, 0.0, 1.0), [4.5, 2.5]),
            (Vec3::new(0.0, -1.0, 0.0), [4.5, 4.0]),
            (Vec3::new(0.7035, 0.1005, -0.7035), [1.5, 2.40386]),
            (Vec3::new(0.303, 0.5051, 0.8081), [4.0432, 1.99439]),
        ];
        for (d, want) in cases {
            let got = lookup(&img, w, h, d);
            for c in 0..2 {
                assert!(
                    (got[c] - want[c]).abs() < 2e-3,
                    "{d:?}: {got:?} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn pixel_directions_round_trip() {
        let (w, h) = (16u32, 9u32);
        for y in 1..h - 1 {
            for x in 0..w {
                let (u, v) = direction_uv(pixel_direction(x, y, w, h));
                assert!((u * w as f64 - 0.5 - x as f64).abs() < 1e-4);
                assert!((v * (h - 1) as f64 - y as f64).abs() < 1e-4);
            }
        }
        let total: f64 = (0..h).map(|y| texel_solid_angle(y, w, h) * w as f64).sum();
        assert!((total - 4.0 * std::f64::consts::PI).abs() < 1e-9);
    }
}
