//! Sample accumulation. Each pixel keeps Σ w·L (per channel) and Σ w, where w is the filter
//! weight of a sample at that pixel's centre.
//!
//! The sums are kept in 128-bit fixed point rather than floats: integer addition is associative,
//! so the film's bits do not depend on the order in which samples or tiles arrive, and hence
//! not on the thread count or the tile split. Each contribution w·L is rounded to a multiple of
//! 2^-60 (about 1e-18) and clamped to ±2^60, far outside any plausible radiance; sums wrap
//! rather than saturate so that even overflow stays order-independent. The cost is 64 bytes per
//! pixel.

use super::rfilter::RFilter;
use crate::color::Rgb;
use crate::math::Vec2;

const FRAC_BITS: i32 = 60;
/// Largest magnitude of one contribution, so that 2^7 of them cannot overflow i128.
const MAX_CONTRIBUTION: f64 = (1u64 << 60) as f64;

/// Σ w·R, Σ w·G, Σ w·B, Σ w.
type Sums = [i128; 4];

fn to_fixed(x: f64) -> i128 {
    (x.clamp(-MAX_CONTRIBUTION, MAX_CONTRIBUTION) * 2f64.powi(FRAC_BITS)).round() as i128
}

fn add_sums(a: &mut Sums, b: &Sums) {
    for k in 0..4 {
        a[k] = a[k].wrapping_add(b[k]);
    }
}

/// The whole image being rendered.
#[derive(Clone, Debug)]
pub struct Film {
    width: usize,
    height: usize,
    filter: RFilter,
    sums: Vec<Sums>,
    invalid_samples: u64,
}

/// Accumulates the samples of one tile: the tile's pixels plus a margin as wide as the filter
/// reaches, clipped to the film.
#[derive(Clone, Debug)]
pub struct TileFilm {
    /// Covered pixel region `[x0, x0 + w) × [y0, y0 + h)` in film pixels.
    x0: usize,
    y0: usize,
    w: usize,
    h: usize,
    filter: RFilter,
    sums: Vec<Sums>,
    invalid_samples: u64,
    /// Per-sample scratch: filter weights along x and y.
    wx: Vec<f64>,
    wy: Vec<f64>,
}

impl Film {
    pub fn new(width: usize, height: usize, filter: RFilter) -> Film {
        Film {
            width,
            height,
            filter,
            sums: vec![[0; 4]; width * height],
            invalid_samples: 0,
        }
    }

    pub fn width(&self) -> usize {
        self.width
    }
    pub fn height(&self) -> usize {
        self.height
    }
    pub fn filter(&self) -> RFilter {
        self.filter
    }

    /// Samples dropped because their value or position was NaN or infinite.
    pub fn invalid_samples(&self) -> u64 {
        self.invalid_samples
    }

    /// An empty tile film for samples inside pixel range `[x0,x1)×[y0,y1)`.
    pub fn tile(&self, x0: usize, y0: usize, x1: usize, y1: usize) -> TileFilm {
        // A sample in [x0, x1) reaches pixel centres within the radius; one extra pixel guards
        // against rounding at the boundary.
        let m = (self.filter.radius() + 0.5).floor() as usize + 1;
        let (x1, y1) = (x1.min(self.width), y1.min(self.height));
        let (cx0, cy0) = (x0.min(x1).saturating_sub(m), y0.min(y1).saturating_sub(m));
        let (cx1, cy1) = (
            (x1 + m).min(self.width).max(cx0),
            (y1 + m).min(self.height).max(cy0),
        );
        let (w, h) = (cx1 - cx0, cy1 - cy0);
        TileFilm {
            x0: cx0,
            y0: cy0,
            w,
            h,
            filter: self.filter,
            sums: vec![[0; 4]; w * h],
            invalid_samples: 0,
            wx: Vec::new(),
            wy: Vec::new(),
        }
    }

    /// Adds a tile's sums. Merging is exact, so any order gives the same film.
    pub fn merge(&mut self, tile: &TileFilm) {
        self.invalid_samples += tile.invalid_samples;
        let w = tile.w.min(self.width.saturating_sub(tile.x0));
        for ty in 0..tile.h {
            let y = tile.y0 + ty;
            if y >= self.height {
                break;
            }
            let dst = &mut self.sums[y * self.width + tile.x0..][..w];
            let src = &tile.sums[ty * tile.w..][..w];
            for (d, s) in dst.iter_mut().zip(src) {
                add_sums(d, s);
            }
        }
    }

    /// Σ w·L / Σ w per pixel, row-major, top row first; 0 where no weight arrived.
    pub fn develop(&self) -> Vec<Rgb> {
        self.sums
            .iter()
            .map(|s| {
                if s[3] <= 0 {
                    return Rgb::ZERO;
                }
                let w = s[3] as f64;
                Rgb::new(
                    (s[0] as f64 / w) as f32,
                    (s[1] as f64 / w) as f32,
                    (s[2] as f64 / w) as f32,
                )
            })
            .collect()
    }

    /// Σ w per pixel (the filter weight that arrived), e.g. to check coverage.
    pub fn weights(&self) -> Vec<f32> {
        let scale = 2f64.powi(-FRAC_BITS);
        self.sums
            .iter()
            .map(|s| (s[3] as f64 * scale) as f32)
            .collect()
    }
}

impl TileFilm {
    /// `pos` in continuous film coordinates: pixel (x, y) covers [x, x+1)×[y, y+1), centre at
    /// +0.5. Samples should lie in the tile's pixel range; weight falling outside the tile's
    /// margin or the film is dropped. Non-finite samples are counted and skipped.
    pub fn add_sample(&mut self, pos: Vec2, value: Rgb) {
        if !value.is_finite() || !pos.is_finite() {
            self.invalid_samples += 1;
            return;
        }
        let Some((ix0, ix1)) = weights_1d(&self.filter, pos.x, self.x0, self.w, &mut self.wx)
        else {
            return;
        };
        let Some((iy0, iy1)) = weights_1d(&self.filter, pos.y, self.y0, self.h, &mut self.wy)
        else {
            return;
        };
        let v = value.0.map(f64::from);
        for (iy, &wy) in (iy0..iy1).zip(&self.wy) {
            let row = &mut self.sums[iy * self.w..][ix0..ix1];
            for (s, &wx) in row.iter_mut().zip(&self.wx) {
                let w = wy * wx;
                if w == 0.0 {
                    continue;
                }
                for k in 0..3 {
                    s[k] = s[k].wrapping_add(to_fixed(w * v[k]));
                }
                s[3] = s[3].wrapping_add(to_fixed(w));
            }
        }
    }
}

/// Filter weights along one axis for a sample at `p`, for local pixels `[i0, i1)` of a region
/// starting at film pixel `origin` with `len` pixels; `None` if the sample reaches none.
fn weights_1d(
    f: &RFilter,
    p: f32,
    origin: usize,
    len: usize,
    out: &mut Vec<f64>,
) -> Option<(usize, usize)> {
    let r = f.radius();
    // Pixels whose centre i + 0.5 lies within r of p.
    let lo = (p - 0.5 - r).ceil().max(origin as f32);
    let hi = ((p - 0.5 + r).floor() + 1.0).min((origin + len) as f32);
    if lo >= hi {
        return None;
    }
    let (lo, hi) = (lo as usize, hi as usize);
    out.clear();
    // f32 offsets, as a per-pixel evaluation would give, so results do not depend on the tile.
    out.extend((lo..hi).map(|i| f.eval_1d(p - (i as f32 + 0.5)) as f64));
    Some((lo - origin, hi - origin))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sampling::Rng;

    const FILTERS: [RFilter; 4] = [
        RFilter::Box,
        RFilter::Tent { radius: 1.0 },
        RFilter::Gaussian { stddev: 0.5 },
        RFilter::Gaussian { stddev: 0.8 },
    ];

    /// `spp` jittered samples per pixel, in a fixed order per pixel.
    fn render_tiles(
        film: &mut Film,
        tile: usize,
        spp: usize,
        shade: impl Fn(Vec2, &mut Rng) -> Rgb,
    ) {
        let (w, h) = (film.width(), film.height());
        for ty in (0..h).step_by(tile) {
            for tx in (0..w).step_by(tile) {
                let mut t = film.tile(tx, ty, tx + tile, ty + tile);
                for y in ty..(ty + tile).min(h) {
                    for x in tx..(tx + tile).min(w) {
                        let mut rng = Rng::new((y * w + x) as u64, 7);
                        for _ in 0..spp {
                            let p = Vec2::new(x as f32 + rng.next_f32(), y as f32 + rng.next_f32());
                            let v = shade(p, &mut rng);
                            t.add_sample(p, v);
                        }
                    }
                }
                film.merge(&t);
            }
        }
    }

    #[test]
    fn constant_value_develops_to_that_value_everywhere() {
        let c = Rgb::new(0.25, 1.5, 3.0);
        for f in FILTERS {
            let mut film = Film::new(13, 9, f);
            render_tiles(&mut film, 4, 3, |_, _| c);
            for (i, px) in film.develop().iter().enumerate() {
                for k in 0..3 {
                    let rel = (px.0[k] - c.0[k]).abs() / c.0[k];
                    assert!(rel < 1e-6, "{f:?} pixel {i}: {px:?}");
                }
            }
        }
    }

    #[test]
    fn identical_bits_for_any_tile_split() {
        let shade = |p: Vec2, rng: &mut Rng| {
            Rgb::new(p.x * 0.37, (p.y * 0.9).sin() + 1.0, rng.next_f32() * 10.0)
        };
        for f in FILTERS {
            let mut a = Film::new(23, 17, f);
            render_tiles(&mut a, 23, 4, shade);
            let reference: Vec<[u32; 3]> =
                a.develop().iter().map(|c| c.0.map(f32::to_bits)).collect();
            for tile in [1, 3, 8, 16] {
                let mut b = Film::new(23, 17, f);
                render_tiles(&mut b, tile, 4, shade);
                let got: Vec<[u32; 3]> =
                    b.develop().iter().map(|c| c.0.map(f32::to_bits)).collect();
                assert!(got == reference, "{f:?} differs with tile size {tile}");
            }
        }
    }

    #[test]
    fn merge_order_does_not_change_bits() {
        let f = RFilter::Gaussian { stddev: 0.5 };
        let (w, h, tile) = (12, 10, 4);
        let mut tiles = Vec::new();
        let base = Film::new(w, h, f);
        for ty in (0..h).step_by(tile) {
            for tx in (0..w).step_by(tile) {
                let mut t = base.tile(tx, ty, tx + tile, ty + tile);
                let mut rng = Rng::new((ty * w + tx) as u64, 3);
                for _ in 0..200 {
                    let p = Vec2::new(
                        tx as f32 + rng.next_f32() * tile as f32,
                        ty as f32 + rng.next_f32() * tile as f32,
                    );
                    t.add_sample(
                        p,
                        Rgb::new(rng.next_f32(), 1e-3 * rng.next_f32(), 1e3 * rng.next_f32()),
                    );
                }
                tiles.push(t);
            }
        }
        let develop = |order: &mut dyn Iterator<Item = &TileFilm>| {
            let mut film = base.clone();
            order.for_each(|t| film.merge(t));
            film.develop()
                .iter()
                .map(|c| c.0.map(f32::to_bits))
                .collect::<Vec<_>>()
        };
        let forward = develop(&mut tiles.iter());
        assert_eq!(forward, develop(&mut tiles.iter().rev()));
        let mut shuffled: Vec<&TileFilm> = tiles.iter().collect();
        shuffled.swap(0, 5);
        shuffled.swap(2, 7);
        assert_eq!(forward, develop(&mut shuffled.into_iter()));
    }

    #[test]
    fn box_sample_lands_in_its_pixel_only() {
        let mut film = Film::new(4, 4, RFilter::Box);
        let mut t = film.tile(0, 0, 4, 4);
        t.add_sample(Vec2::new(2.0, 1.999), Rgb::splat(5.0));
        film.merge(&t);
        let w = film.weights();
        for (i, &wi) in w.iter().enumerate() {
            assert_eq!(wi, if i == 4 + 2 { 1.0 } else { 0.0 }, "pixel {i}");
        }
        assert_eq!(film.develop()[6], Rgb::splat(5.0));
    }

    #[test]
    fn tent_weights_spread_to_neighbours() {
        let f = RFilter::Tent { radius: 1.0 };
        let mut film = Film::new(3, 1, f);
        let mut t = film.tile(0, 0, 3, 1);
        t.add_sample(Vec2::new(1.25, 0.5), Rgb::ONE);
        film.merge(&t);
        // Centres 0.5, 1.5, 2.5 are 0.75, 0.25, 1.25 away.
        let w = film.weights();
        assert!((w[0] - 0.25).abs() < 1e-7, "{w:?}");
        assert!((w[1] - 0.75).abs() < 1e-7, "{w:?}");
        assert_eq!(w[2], 0.0);
    }

    #[test]
    fn invalid_samples_are_skipped_and_counted() {
        let mut film = Film::new(2, 2, RFilter::Box);
        let mut t = film.tile(0, 0, 2, 2);
        t.add_sample(Vec2::new(0.5, 0.5), Rgb::new(f32::NAN, 0.0, 0.0));
        t.add_sample(Vec2::new(f32::INFINITY, 0.5), Rgb::ONE);
        t.add_sample(Vec2::new(0.5, 0.5), Rgb::ONE);
        film.merge(&t);
        assert_eq!(film.invalid_samples(), 2);
        assert_eq!(film.develop()[0], Rgb::ONE);
        assert_eq!(film.develop()[3], Rgb::ZERO);
    }
}
