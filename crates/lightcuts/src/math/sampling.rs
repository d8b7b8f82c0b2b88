//! Deterministic random numbers and the warps the renderer uses.

use glam::{Vec2, Vec3};

/// PCG32 (O'Neill 2014): small, fast, and seedable per pixel so that renders are identical
/// whatever the thread count.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
    inc: u64,
}

impl Rng {
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut r = Rng {
            state: 0,
            inc: (stream << 1) | 1,
        };
        r.next_u32();
        r.state = r.state.wrapping_add(seed);
        r.next_u32();
        r
    }
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(6364136223846793005).wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }
    /// Uniform in [0, 1).
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
    }
    pub fn next_2d(&mut self) -> Vec2 {
        Vec2::new(self.next_f32(), self.next_f32())
    }
}

/// Mixes a 64-bit key (splitmix64 finaliser); used to derive per-pixel seeds.
pub fn hash64(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9e3779b97f4a7c15);
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58476d1ce4e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d049bb133111eb);
    x ^ (x >> 31)
}

/// The draw after `u` in a golden-ratio sequence u_k = frac(u_0 + k / φ): started at a random
/// u_0, each u_k is uniform on its own, and any n successive ones leave gaps of at most three
/// lengths in [0, 1) (the three-distance theorem), so they spread like stratified samples
/// whatever n turns out to be.
pub fn golden_next(u: f32) -> f32 {
    const INV_PHI: f32 = 0.618_034;
    let v = u + INV_PHI;
    if v >= 1.0 {
        v - 1.0
    } else {
        v
    }
}

/// The base-2 radical inverse (van der Corput) of `i`, in [0, 1).
pub fn radical_inverse_2(i: u32) -> f32 {
    (i.reverse_bits() >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// Sample `i` of an `n`-point jittered grid (n rounded to a near-square grid by the caller).
pub fn stratified_2d(i: u32, nx: u32, ny: u32, jitter: Vec2) -> Vec2 {
    let x = i % nx;
    let y = i / nx;
    Vec2::new(
        (x as f32 + jitter.x) / nx as f32,
        (y as f32 + jitter.y) / ny as f32,
    )
}

/// Sample `i` of `n` stratified over [0, 1)²: a jittered grid when `n` is a square-ish
/// `nx × ny` exactly, else N-rooks (stratum i in x, `rooks[i]` in y, `rooks` a permutation
/// of 0..n), which covers the square evenly for any `n` where a partly filled grid would
/// leave its last row short (and part of every pixel unsampled).
pub fn stratum(i: u32, n: u32, rooks: &[u32], jitter: Vec2) -> Vec2 {
    let (gx, gy) = grid_for(n);
    if gx * gy == n {
        stratified_2d(i, gx, gy, jitter)
    } else {
        Vec2::new(
            (i as f32 + jitter.x) / n as f32,
            (rooks[i as usize] as f32 + jitter.y) / n as f32,
        )
    }
}

/// The N-rooks permutation [`stratum`] needs for `n` samples that fill no grid exactly
/// (empty, drawing nothing, when they do). Before it, `s % (nx·ny)` over a partly filled
/// grid left part of every pixel unsampled: at 8 spp its bottom-right ninth, at 32 most of
/// its bottom sixth, so a lamp's horizontal edges came out up to 16% off at 32 spp.
pub fn rooks_for(n: u32, rng: &mut Rng) -> Vec<u32> {
    let (gx, gy) = grid_for(n);
    if gx * gy == n {
        Vec::new()
    } else {
        permutation(n, rng)
    }
}

/// A random permutation of 0..n (Fisher–Yates).
pub fn permutation(n: u32, rng: &mut Rng) -> Vec<u32> {
    let mut p: Vec<u32> = (0..n).collect();
    for i in (1..n as usize).rev() {
        let j = (rng.next_u32() as usize) % (i + 1);
        p.swap(i, j);
    }
    p
}

/// A near-square grid `nx × ny` with `nx * ny >= n`.
pub fn grid_for(n: u32) -> (u32, u32) {
    let nx = (n as f32).sqrt().ceil().max(1.0) as u32;
    let ny = n.div_ceil(nx).max(1);
    (nx, ny)
}

/// Uniform direction in the cone about +z of half-angle acos(`cos_max`) (pdf 1 / (2π(1 − cos_max))).
pub fn square_to_uniform_cone(u: Vec2, cos_max: f32) -> Vec3 {
    let cos = 1.0 - u.x * (1.0 - cos_max);
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let phi = 2.0 * std::f32::consts::PI * u.y;
    Vec3::new(sin * phi.cos(), sin * phi.sin(), cos)
}

/// Concentric map of the unit square to the unit disk (Shirley & Chiu).
pub fn square_to_disk(u: Vec2) -> Vec2 {
    let o = u * 2.0 - Vec2::ONE;
    if o.x == 0.0 && o.y == 0.0 {
        return Vec2::ZERO;
    }
    let (r, theta) = if o.x.abs() > o.y.abs() {
        (o.x, std::f32::consts::FRAC_PI_4 * (o.y / o.x))
    } else {
        (
            o.y,
            std::f32::consts::FRAC_PI_2 - std::f32::consts::FRAC_PI_4 * (o.x / o.y),
        )
    };
    Vec2::new(r * theta.cos(), r * theta.sin())
}

/// Uniform point on a triangle as barycentrics (b1, b2) (Heitz 2019 low-distortion map).
pub fn square_to_triangle(u: Vec2) -> (f32, f32) {
    let (mut b0, mut b1) = (u.x / 2.0, u.y / 2.0);
    let offset = b1 - b0;
    if offset > 0.0 {
        b1 += offset;
    } else {
        b0 -= offset;
    }
    (1.0 - b0 - b1, b1)
}

/// Cosine-weighted hemisphere around +z.
pub fn square_to_cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = square_to_disk(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn radical_inverse_is_van_der_corput() {
        assert_eq!(radical_inverse_2(1), 0.5);
        assert_eq!(radical_inverse_2(2), 0.25);
        assert_eq!(radical_inverse_2(3), 0.75);
    }
    #[test]
    fn golden_sequences_spread_over_the_interval() {
        let mut r = Rng::new(3, 9);
        for _ in 0..20 {
            let mut u = r.next_f32();
            let mut seen = Vec::new();
            for n in 1..=300usize {
                assert!((0.0..1.0).contains(&u), "{u}");
                seen.push(u);
                u = golden_next(u);
                // The widest gap (wrapping around) of the first n: under 3/n, where n
                // independent uniform draws leave one of about ln(n)/n.
                let mut s = seen.clone();
                s.sort_by(f32::total_cmp);
                let wrap = s[0] + 1.0 - s[n - 1];
                let gap = s.windows(2).map(|w| w[1] - w[0]).fold(wrap, f32::max);
                assert!(gap < 3.0 / n as f32 + 1e-5, "n {n}: gap {gap}");
            }
        }
    }
    #[test]
    fn rng_is_deterministic_and_uniform() {
        let mut a = Rng::new(7, 3);
        let mut b = Rng::new(7, 3);
        let mut sum = 0.0;
        for _ in 0..10_000 {
            let x = a.next_f32();
            assert_eq!(x, b.next_f32());
            assert!((0.0..1.0).contains(&x));
            sum += x as f64;
        }
        assert!((sum / 10_000.0 - 0.5).abs() < 0.02);
        assert_ne!(Rng::new(7, 4).next_u32(), Rng::new(7, 3).next_u32());
    }
    #[test]
    fn triangle_map_stays_inside() {
        let mut r = Rng::new(1, 1);
        for _ in 0..1000 {
            let (b1, b2) = square_to_triangle(r.next_2d());
            assert!(b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0 + 1e-6);
        }
    }

    /// Every sample count covers the square evenly: each column and row band (of the grid,
    /// or 1/n wide for N-rooks) holds its share, so no part of a pixel goes unsampled.
    #[test]
    fn strata_cover_the_square_evenly_for_every_count() {
        let mut rng = Rng::new(4, 2);
        for n in 1..=70u32 {
            let rooks = rooks_for(n, &mut rng);
            let (gx, gy) = grid_for(n);
            let (bx, by) = if gx * gy == n { (gx, gy) } else { (n, n) };
            let (mut cols, mut rows) = (vec![0u32; bx as usize], vec![0u32; by as usize]);
            for i in 0..n {
                let p = stratum(i, n, &rooks, rng.next_2d());
                assert!(
                    (0.0..1.0).contains(&p.x) && (0.0..1.0).contains(&p.y),
                    "{n}: {p:?}"
                );
                cols[(p.x * bx as f32) as usize] += 1;
                rows[(p.y * by as f32) as usize] += 1;
            }
            assert!(cols.iter().all(|&c| c == n / bx), "n {n}: columns {cols:?}");
            assert!(rows.iter().all(|&c| c == n / by), "n {n}: rows {rows:?}");
        }
    }
}
