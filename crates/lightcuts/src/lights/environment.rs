//! Environment → directional lights (Lightcuts §1): `n` directions chosen ∝ luminance × solid
//! angle, stratified, each carrying the radiance there times the solid angle it stands for.
//!
//! The cells are the bilinear patches of the map's sample grid (between four grid samples;
//! see [`Environment`]), weighted by the mean luminance of their corners times their exact
//! solid angle (2π / columns · (cos θ₀ − cos θ₁)). So a cell has weight wherever the bilinear
//! lookup can be non-zero. A Hammersley set (a random toroidal shift per seed) goes through
//! the marginal over rows and the conditional over columns; inside a cell the direction is
//! uniform in solid angle (uniform in φ and cos θ), so pdf = P(cell) / Ω(cell). Each light gets
//! I = L(ω) / (pdf(ω) · n): the sum over lights is a stratified estimate of ∫ L dω (power is
//! preserved in expectation), and lights have nearly equal luminance.

use std::f64::consts::PI;

use super::DirectionalLight;
use crate::emitters::{direction_to_uv, uv_to_direction, Environment};
use crate::math::distribution::Distribution2D;
use crate::math::sampling::{radical_inverse_2, Rng};
use crate::math::{Vec2, Vec3};

/// The map's cells with their distribution and per-row cos θ bounds.
struct Cells {
    dist: Distribution2D,
    /// Columns of cells (the grid's columns minus the periodic one).
    cols: usize,
    /// cos θ at each grid row (rows + 1 entries for the cells' rows).
    cos_theta: Vec<f64>,
}

impl Cells {
    fn new(env: &Environment) -> Option<Cells> {
        let (gc, gr) = env.grid_size();
        let (cols, rows) = (gc - 1, gr - 1);
        let cos_theta: Vec<f64> = (0..gr)
            .map(|y| (PI * y as f64 / rows as f64).cos())
            .collect();
        let lum = |x: usize, y: usize| env.grid_value(x, y).luminance().max(0.0) as f64;
        let mut weights = Vec::with_capacity(cols * rows);
        for y in 0..rows {
            let omega = solid_angle(&cos_theta, cols, y);
            for x in 0..cols {
                let mean = 0.25 * (lum(x, y) + lum(x + 1, y) + lum(x, y + 1) + lum(x + 1, y + 1));
                weights.push(mean * omega);
            }
        }
        Some(Cells {
            dist: Distribution2D::new(&weights, cols)?,
            cols,
            cos_theta,
        })
    }
}

fn solid_angle(cos_theta: &[f64], cols: usize, row: usize) -> f64 {
    2.0 * PI / cols as f64 * (cos_theta[row] - cos_theta[row + 1])
}

/// An environment's cells and their distribution: the sampler of its directional lights and
/// the density (per solid angle) it draws them with, which the BSDF samples' MIS weights
/// need ([`crate::integrators::bsdf_mis`]).
#[derive(Clone)]
pub struct EnvironmentDensity {
    cells: std::sync::Arc<Cells>,
    env: Environment,
}

impl std::fmt::Debug for EnvironmentDensity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EnvironmentDensity").finish_non_exhaustive()
    }
}

impl EnvironmentDensity {
    /// `None` for a black map (no lights).
    pub fn new(env: &Environment) -> Option<Self> {
        Some(EnvironmentDensity {
            cells: std::sync::Arc::new(Cells::new(env)?),
            env: env.clone(),
        })
    }

    /// pdf of the world direction `towards` (pointing at the environment): the cell's
    /// probability over its solid angle, as [`sample`](Self::sample) draws.
    pub fn pdf(&self, towards: Vec3) -> f32 {
        let uv = direction_to_uv(self.env.to_local(towards));
        if !uv.is_finite() {
            return 0.0;
        }
        let c = &self.cells;
        let rows = c.cos_theta.len() - 1;
        let x = ((uv.x - self.env.half_texel()) as f64).rem_euclid(1.0) * c.cols as f64;
        let cx = (x as usize).min(c.cols - 1);
        let cy = ((uv.y as f64 * rows as f64) as usize).min(rows - 1);
        self.cell_pdf(cx, cy) as f32
    }

    fn cell_pdf(&self, cx: usize, cy: usize) -> f64 {
        let c = &self.cells;
        c.dist.pmf(cx, cy) / solid_angle(&c.cos_theta, c.cols, cy)
    }

    /// Appends up to `n` directional lights standing for the map (fewer where it is black),
    /// returning the density each was drawn with.
    pub fn sample(&self, n: usize, seed: u64, out: &mut Vec<DirectionalLight>) -> Vec<f32> {
        let (env, cells) = (&self.env, &self.cells);
        let mut pdfs = Vec::new();
        let mut rng = Rng::new(seed, 0xe4f1);
        let shift = (rng.next_f32() as f64, rng.next_f32() as f64);
        for i in 0..n {
            let s_row = ((i as f64 + 0.5) / n as f64 + shift.0).fract();
            let s_col = (radical_inverse_2(i as u32) as f64 + shift.1).fract();
            let ((cx, cy), (rx, ry)) = cells.dist.sample(s_row, s_col);
            let (c0, c1) = (cells.cos_theta[cy], cells.cos_theta[cy + 1]);
            let cos_theta = (c0 - ry * (c0 - c1)).clamp(-1.0, 1.0);
            let u = (cx as f64 + rx) / cells.cols as f64 + env.half_texel() as f64;
            let v = cos_theta.acos() / PI;
            let local = uv_to_direction(Vec2::new(u as f32, v as f32));
            let pdf = self.cell_pdf(cx, cy);
            let radiance = env.eval_local(local);
            let direction = -env.to_world(local);
            if radiance.is_black() || !(pdf > 0.0) || direction == Vec3::ZERO {
                continue;
            }
            out.push(DirectionalLight {
                direction,
                intensity: radiance * (1.0 / (pdf * n as f64)) as f32,
            });
            pdfs.push(pdf as f32);
        }
        pdfs
    }
}

/// Appends up to `n` directional lights standing for `env` (fewer where the map is black),
/// returning the density each was drawn with ([`EnvironmentDensity::sample`]).
pub fn sample_environment(
    env: &Environment,
    n: usize,
    seed: u64,
    out: &mut Vec<DirectionalLight>,
) -> Vec<f32> {
    EnvironmentDensity::new(env).map_or_else(Vec::new, |d| d.sample(n, seed, out))
}

/// ∫ L dω over the sphere by the midpoint rule on a `k`-times finer grid than the cells,
/// an independent check on the lights' total.
#[cfg(test)]
pub(crate) fn integrate(env: &Environment, k: usize) -> crate::Rgb {
    let (gc, gr) = env.grid_size();
    let (nu, nv) = ((gc - 1) * k, (gr - 1) * k);
    let mut sum = [0.0f64; 3];
    for j in 0..nv {
        let (t0, t1) = (PI * j as f64 / nv as f64, PI * (j + 1) as f64 / nv as f64);
        let omega = 2.0 * PI / nu as f64 * (t0.cos() - t1.cos());
        let v = (0.5 * (t0 + t1) / PI) as f32;
        for i in 0..nu {
            let u = ((i as f64 + 0.5) / nu as f64) as f32;
            let l = env.eval_uv(Vec2::new(u, v));
            for (acc, c) in sum.iter_mut().zip(l.0) {
                *acc += c as f64 * omega;
            }
        }
    }
    crate::Rgb::new(sum[0] as f32, sum[1] as f32, sum[2] as f32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Mat4, Transform};
    use crate::textures::Image;
    use crate::Rgb;

    /// A map with a bright warm blob near the horizon, a dim blue sky and a black ground row.
    fn blob_map() -> Environment {
        let (w, h) = (32u32, 16u32);
        let mut texels = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let (dx, dy) = (x as f32 - 20.0, y as f32 - 6.0);
                let blob = 50.0 * (-(dx * dx + dy * dy) / 4.0).exp();
                let sky = if y < 8 {
                    0.2
                } else if y == h - 1 {
                    0.0
                } else {
                    0.05
                };
                texels.push(Rgb::new(
                    blob + sky * 0.5,
                    blob * 0.7 + sky * 0.8,
                    sky * 1.5,
                ));
            }
        }
        let image = Image {
            width: w,
            height: h,
            texels,
        };
        let m = Mat4::from_rotation_x(0.4) * Mat4::from_rotation_y(1.1);
        Environment::from_lat_long(&image, Transform::new(m), 1.5).unwrap()
    }

    fn total(lights: &[DirectionalLight]) -> Rgb {
        lights.iter().fold(Rgb::ZERO, |a, l| a + l.intensity)
    }

    #[test]
    fn power_is_preserved() {
        let env = blob_map();
        let want = integrate(&env, 8);
        for n in [1024, 4096, 16384] {
            let mut lights = Vec::new();
            sample_environment(&env, n, 3, &mut lights);
            let got = total(&lights);
            // Luminance is what the lights are importance-sampled by: nearly exact.
            let rel = (got.luminance() - want.luminance()).abs() / want.luminance();
            assert!(
                rel < 0.002,
                "n={n} luminance: {got:?} vs ∫ = {want:?} ({rel})"
            );
            // Blue comes mostly from the dim sky, which gets few lights: it converges (about
            // as 1/n, stratified) but slower.
            if n >= 4096 {
                for c in 0..3 {
                    let rel = (got.0[c] - want.0[c]).abs() / want.0[c];
                    assert!(
                        rel < 0.01,
                        "n={n} channel {c}: {} vs ∫ = {} ({rel})",
                        got.0[c],
                        want.0[c]
                    );
                }
            }
        }
        let c = Environment::constant(Rgb::new(1.0, 2.0, 0.5));
        let mut lights = Vec::new();
        sample_environment(&c, 500, 0, &mut lights);
        let got = total(&lights);
        let four_pi = 4.0 * std::f32::consts::PI;
        assert!((got.g() - 2.0 * four_pi).abs() < 1e-3 * four_pi, "{got:?}");
    }

    /// The lights' directions follow luminance × solid angle: binned by cell, their counts
    /// pass a χ² test against the cells' probabilities (bins with < 5 expected merged).
    #[test]
    fn directions_follow_luminance_times_solid_angle() {
        let env = blob_map();
        let cells = Cells::new(&env).unwrap();
        let n = 8192;
        let mut lights = Vec::new();
        sample_environment(&env, n, 11, &mut lights);
        assert_eq!(lights.len(), n);
        let (gc, gr) = env.grid_size();
        let (cols, rows) = (gc - 1, gr - 1);
        let mut counts = vec![0usize; cols * rows];
        for l in &lights {
            let local = env.to_local(-l.direction);
            let uv = crate::emitters::direction_to_uv(local);
            let u = (uv.x - env.half_texel()).rem_euclid(1.0);
            let x = ((u * cols as f32) as usize).min(cols - 1);
            let y = ((uv.y * rows as f32) as usize).min(rows - 1);
            counts[y * cols + x] += 1;
        }
        let (mut chi2, mut dof) = (0.0, 0usize);
        let (mut acc_e, mut acc_o) = (0.0, 0.0);
        for y in 0..rows {
            for x in 0..cols {
                acc_e += cells.dist.pmf(x, y) * n as f64;
                acc_o += counts[y * cols + x] as f64;
                if acc_e >= 5.0 {
                    chi2 += (acc_o - acc_e) * (acc_o - acc_e) / acc_e;
                    dof += 1;
                    (acc_e, acc_o) = (0.0, 0.0);
                }
            }
        }
        // Stratified points sit far closer to the expectation than random ones; the bound is
        // the 99.9% quantile for `dof` degrees of freedom (Wilson–Hilferty), so it can fail.
        let k = dof as f64;
        let z = 3.09;
        let bound = k * (1.0 - 2.0 / (9.0 * k) + z * (2.0 / (9.0 * k)).sqrt()).powi(3);
        assert!(dof > 50, "{dof}");
        assert!(chi2 < bound, "χ² = {chi2} over {dof} bins (bound {bound})");
        // And the lights' luminance is nearly equal (importance ∝ luminance).
        let lum: Vec<f32> = lights.iter().map(|l| l.intensity.luminance()).collect();
        let mean = lum.iter().sum::<f32>() / lum.len() as f32;
        let spread = lum.iter().map(|l| (l - mean).abs()).fold(0.0f32, f32::max) / mean;
        assert!(spread < 1.5, "luminance spread {spread}");
    }

    /// The density the BSDF samples' weights look up is the one each light was drawn
    /// with, and it integrates to one over the sphere.
    #[test]
    fn density_lookup_matches_the_sampler() {
        let env = blob_map();
        let mut lights = Vec::new();
        let pdfs = sample_environment(&env, 500, 3, &mut lights);
        assert_eq!(pdfs.len(), lights.len());
        let d = EnvironmentDensity::new(&env).unwrap();
        for (l, &p) in lights.iter().zip(&pdfs) {
            let got = d.pdf(-l.direction);
            assert!((got - p).abs() <= 1e-3 * p, "{got} vs {p}");
        }
        let (nt, np) = (400, 800);
        let mut sum = 0.0f64;
        for i in 0..nt {
            let t = (i as f64 + 0.5) / nt as f64 * PI;
            for j in 0..np {
                let ph = (j as f64 + 0.5) / np as f64 * 2.0 * PI;
                let w = Vec3::new(
                    (t.sin() * ph.cos()) as f32,
                    t.cos() as f32,
                    (t.sin() * ph.sin()) as f32,
                );
                sum += d.pdf(w) as f64 * t.sin() * (PI / nt as f64) * (2.0 * PI / np as f64);
            }
        }
        assert!((sum - 1.0).abs() < 0.01, "∫ pdf = {sum}");
    }

    #[test]
    fn a_black_map_gives_no_lights() {
        let image = Image {
            width: 4,
            height: 3,
            texels: vec![Rgb::ZERO; 12],
        };
        let env = Environment::from_lat_long(&image, Transform::IDENTITY, 1.0).unwrap();
        let mut lights = Vec::new();
        sample_environment(&env, 100, 0, &mut lights);
        assert!(lights.is_empty());
    }
}
