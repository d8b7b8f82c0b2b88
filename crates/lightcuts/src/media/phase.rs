//! Phase functions, Mitsuba's `isotropic` and `hg` (Henyey–Greenstein), and their bound over a
//! box of directions for the cuts.
//!
//! Conventions as the BSDFs ([`crate::bsdfs`]): `to_view` (Mitsuba's `wi`) and `to_light` (its
//! `wo`) both point away from the scattering point. Light arriving from `to_light` and going on
//! towards the viewer is scattered forward when `to_light = −to_view`; Mitsuba's
//! `hg(dot(wo, wi))` with `(1 + g² + 2g·cos)` in the denominator peaks there for g > 0.

use std::f32::consts::PI;

use crate::cuts::bounds::cos_bound;
use crate::error::Result;
use crate::math::{Bounds3, Frame, Vec2, Vec3};
use crate::scene_description::Plugin;

const INV_4PI: f32 = 1.0 / (4.0 * PI);

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Phase {
    Isotropic,
    /// Henyey–Greenstein with mean cosine `g` in (−1, 1) (> 0: forward scattering).
    HenyeyGreenstein {
        g: f32,
    },
}

impl Phase {
    /// `<phase type="isotropic"/>` or `<phase type="hg"><float name="g" value=".."/></phase>`
    /// (g default 0.8, as Mitsuba); other types are errors naming the element.
    pub fn from_plugin(p: &Plugin) -> Result<Phase> {
        match p.kind.as_str() {
            "isotropic" => Ok(Phase::Isotropic),
            "hg" => {
                let g = p.float("g", 0.8)?;
                if !(g > -1.0 && g < 1.0) {
                    return Err(p.error(format!("g must lie strictly between -1 and 1, got {g}")));
                }
                Ok(Phase::HenyeyGreenstein { g })
            }
            other => Err(p.error(format!(
                "unsupported phase function \"{other}\" (isotropic and hg are)"
            ))),
        }
    }

    /// p(to_view, to_light) per steradian; integrates to 1 over the sphere of `to_light`.
    pub fn eval(&self, to_view: Vec3, to_light: Vec3) -> f32 {
        match *self {
            Phase::Isotropic => INV_4PI,
            Phase::HenyeyGreenstein { g } => hg(g, to_view.dot(to_light)),
        }
    }

    /// Samples `to_light` with density exactly [`eval`](Self::eval) (so the weight is 1);
    /// `u` in [0,1)².
    pub fn sample(&self, to_view: Vec3, u: Vec2) -> Vec3 {
        let cos = match *self {
            Phase::Isotropic => 1.0 - 2.0 * u.x,
            Phase::HenyeyGreenstein { g } if g.abs() < 1e-3 => 1.0 - 2.0 * u.x,
            Phase::HenyeyGreenstein { g } => {
                // Inverse CDF of HG in the cosine with the forward axis (pbrt, Mitsuba).
                let s = (1.0 - g * g) / (1.0 + g - 2.0 * g * u.x);
                ((1.0 + g * g - s * s) / (2.0 * g)).clamp(-1.0, 1.0)
            }
        };
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        let phi = 2.0 * PI * u.y;
        // `cos` is measured from the forward direction −to_view.
        Frame::from_normal(-to_view).to_world(Vec3::new(sin * phi.cos(), sin * phi.sin(), cos))
    }

    /// Upper bound of `eval(to_view, w)` over unit `w` in the directions of `dirs` (a box of
    /// non-normalised vectors, same frame as `to_view`). Isotropic: 1/4π. HG: its value at the
    /// smallest angle to the lobe's peak (−to_view for g > 0, +to_view for g < 0) that the
    /// box allows, since HG decreases monotonically away from its peak.
    pub fn eval_bound(&self, to_view: Vec3, dirs: &Bounds3) -> f32 {
        if dirs.is_empty() {
            return 0.0;
        }
        match *self {
            Phase::Isotropic => INV_4PI,
            Phase::HenyeyGreenstein { g } => {
                let peak = if g >= 0.0 { -to_view } else { to_view };
                let c = cos_bound(peak.normalize(), dirs).clamp(-1.0, 1.0);
                // hg in terms of the cosine to the peak: (1 + g² − 2|g|·c).
                hg(g.abs(), -c)
            }
        }
    }
}

impl Phase {
    /// The direction light travelling along `travel` is scattered into most (unit): `travel`
    /// itself for forward scattering (g ≥ 0), its opposite for g < 0. Isotropic phases have no
    /// peak: +z, the same for all, so that clusters of isotropic volume lights keep a point cone.
    pub fn peak(&self, travel: Vec3) -> Vec3 {
        match *self {
            Phase::Isotropic | Phase::HenyeyGreenstein { g: 0.0 } => Vec3::Z,
            Phase::HenyeyGreenstein { g } if g < 0.0 => -travel,
            Phase::HenyeyGreenstein { .. } => travel,
        }
    }

    /// Upper bound of the phase value over scattered directions whose cosine to the
    /// [`peak`](Self::peak) is at most `cos_to_peak` (HG decreases monotonically away from its
    /// peak: its value at that cosine; isotropic: 1/4π). For the volume lights' cluster bound.
    pub fn bound_within(&self, cos_to_peak: f32) -> f32 {
        match *self {
            Phase::Isotropic => INV_4PI,
            Phase::HenyeyGreenstein { g } => hg(g.abs(), -cos_to_peak.clamp(-1.0, 1.0)),
        }
    }
}

/// Mitsuba's Henyey–Greenstein value for cos = dot(to_view, to_light).
fn hg(g: f32, cos: f32) -> f32 {
    let denom = 1.0 + g * g + 2.0 * g * cos;
    INV_4PI * (1.0 - g * g) / (denom * denom.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::sampling::Rng;

    fn phases() -> Vec<Phase> {
        vec![
            Phase::Isotropic,
            Phase::HenyeyGreenstein { g: 0.0 },
            Phase::HenyeyGreenstein { g: 0.3 },
            Phase::HenyeyGreenstein { g: 0.8 },
            Phase::HenyeyGreenstein { g: -0.6 },
        ]
    }

    fn uniform_sphere(u: Vec2) -> Vec3 {
        let z = 1.0 - 2.0 * u.x;
        let r = (1.0 - z * z).max(0.0).sqrt();
        let phi = 2.0 * PI * u.y;
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    }

    #[test]
    fn phase_functions_integrate_to_one() {
        let to_view = Vec3::new(0.3, -0.4, 0.866).normalize();
        let n = 400_000;
        let mut rng = Rng::new(3, 1);
        for p in phases() {
            let sum: f64 = (0..n)
                .map(|_| p.eval(to_view, uniform_sphere(rng.next_2d())) as f64 * 4.0 * PI as f64)
                .sum();
            let mean = sum / n as f64;
            assert!((mean - 1.0).abs() < 0.01, "{p:?}: {mean}");
        }
    }

    #[test]
    fn sampling_matches_the_density() {
        // Histogram of the cosine with −to_view against ∫ of eval over each bin.
        let to_view = Vec3::new(-0.2, 0.9, 0.1).normalize();
        let bins = 20;
        let n = 200_000;
        for p in phases() {
            let mut rng = Rng::new(5, 2);
            let mut hist = vec![0f64; bins];
            let mut mean_cos = 0.0f64;
            for _ in 0..n {
                let w = p.sample(to_view, rng.next_2d());
                assert!((w.length() - 1.0).abs() < 1e-4);
                let c = w.dot(-to_view).clamp(-1.0, 1.0);
                mean_cos += c as f64;
                let b = (((c + 1.0) * 0.5 * bins as f32) as usize).min(bins - 1);
                hist[b] += 1.0 / n as f64;
            }
            for (b, h) in hist.iter().enumerate() {
                // Expected mass: 2π ∫ p dc over the bin (midpoint rule on a fine grid).
                let (lo, hi) = (
                    -1.0 + 2.0 * b as f64 / bins as f64,
                    -1.0 + 2.0 * (b + 1) as f64 / bins as f64,
                );
                let steps = 200;
                let want: f64 = (0..steps)
                    .map(|k| {
                        let c = lo + (hi - lo) * (k as f64 + 0.5) / steps as f64;
                        let s = (1.0 - c * c).max(0.0).sqrt();
                        // A direction at cosine c from −to_view.
                        let f = Frame::from_normal(-to_view);
                        let w = f.to_world(Vec3::new(s as f32, 0.0, c as f32));
                        p.eval(to_view, w) as f64 * 2.0 * PI as f64 * (hi - lo) / steps as f64
                    })
                    .sum();
                assert!(
                    (h - want).abs() < 0.02 * want + 1e-3,
                    "{p:?} bin {b}: {h} vs {want}"
                );
            }
            // HG's g is the mean cosine of the scattering angle.
            let g = match p {
                Phase::Isotropic => 0.0,
                Phase::HenyeyGreenstein { g } => g as f64,
            };
            assert!((mean_cos / n as f64 - g).abs() < 0.01, "{p:?}");
        }
    }

    #[test]
    fn bound_holds_over_random_boxes() {
        let mut rng = Rng::new(17, 4);
        let mut tight = 0;
        for p in phases() {
            for case in 0..3000 {
                let to_view = uniform_sphere(rng.next_2d());
                let c = (Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) - 0.5) * 4.0;
                let e = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 0.8;
                let dirs = Bounds3 {
                    min: c - e,
                    max: c + e,
                };
                let bound = p.eval_bound(to_view, &dirs);
                let mut best = 0.0f32;
                for _ in 0..32 {
                    let t = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
                    let v = dirs.min + (dirs.max - dirs.min) * t;
                    if v.length_squared() < 1e-12 {
                        continue;
                    }
                    let val = p.eval(to_view, v.normalize());
                    best = best.max(val);
                    assert!(
                        val <= bound * (1.0 + 1e-4),
                        "{p:?} case {case}: {val} > {bound} (view {to_view:?}, {dirs:?})"
                    );
                }
                if best > 0.5 * bound {
                    tight += 1;
                }
            }
        }
        // Not vacuous: the bound is usually within a factor 2 of what the box reaches.
        assert!(tight > 5 * 3000 / 2, "{tight}");
        // A box holding the peak gives the peak value.
        let hgp = Phase::HenyeyGreenstein { g: 0.8 };
        let b = Bounds3 {
            min: Vec3::new(-0.1, -0.1, -2.0),
            max: Vec3::new(0.1, 0.1, -1.0),
        };
        assert!((hgp.eval_bound(Vec3::Z, &b) - hgp.eval(Vec3::Z, -Vec3::Z)).abs() < 1e-3);
    }

    #[test]
    fn parse_errors_name_the_element() {
        use crate::scene_description::Value;
        use crate::textures::test_util::*;
        let bad = with(plugin("phase", "hg"), "g", Value::Float(1.5));
        assert!(Phase::from_plugin(&bad)
            .unwrap_err()
            .to_string()
            .contains("test.xml"));
        assert!(Phase::from_plugin(&plugin("phase", "rayleigh")).is_err());
        assert_eq!(
            Phase::from_plugin(&plugin("phase", "hg")).unwrap(),
            Phase::HenyeyGreenstein { g: 0.8 }
        );
    }
}
