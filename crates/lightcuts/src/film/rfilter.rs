//! Pixel reconstruction filters with Mitsuba 3's definitions (`src/rfilters/*.cpp`): each is
//! separable, `eval(dx, dy) = f(dx) f(dy)`, with `d` the offset from the pixel centre to the
//! sample.

use std::f32::consts::PI;

use crate::error::Result;
use crate::scene_description::Plugin;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RFilter {
    /// Mitsuba's `box`: radius fixed at 0.5, half-open `[-0.5, 0.5)` so that each sample lands
    /// in exactly one pixel.
    Box,
    /// `tent`: `max(0, 1 - |x| / radius)`, radius 1 by default.
    Tent { radius: f32 },
    /// `gaussian` (Mitsuba's default): `max(0, exp(-x²/2σ²) - exp(-r²/2σ²))` with σ = `stddev`
    /// (default 0.5) and cut-off radius r = 4σ; the bias makes the filter reach 0 at r.
    Gaussian { stddev: f32 },
    /// `mitchell`: Mitchell–Netravali's cubic, `B` and `C` (default 1/3 each), radius 2;
    /// `catmullrom` is B = 0, C = 1/2. Negative lobes between 1 and 2.
    Mitchell { b: f32, c: f32 },
    /// `lanczos`: sinc(x) · sinc(x / lobes) (the `lobes` parameter, default 3), radius = lobes.
    Lanczos { lobes: u32 },
}

impl Default for RFilter {
    /// Mitsuba's film uses a Gaussian when no `<rfilter>` is given.
    fn default() -> Self {
        RFilter::Gaussian { stddev: 0.5 }
    }
}

impl RFilter {
    /// Builds a filter from an `<rfilter type="...">` element.
    pub fn from_plugin(p: &Plugin) -> Result<RFilter> {
        let positive = |name: &str, default: f32| -> Result<f32> {
            let v = p.float(name, default)?;
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(p.error(format!("\"{name}\" must be positive and finite, got {v}")))
            }
        };
        match p.kind.as_str() {
            "box" => Ok(RFilter::Box),
            "tent" => Ok(RFilter::Tent {
                radius: positive("radius", 1.0)?,
            }),
            "gaussian" => Ok(RFilter::Gaussian {
                stddev: positive("stddev", 0.5)?,
            }),
            "mitchell" => {
                let (b, c) = (p.float("B", 1.0 / 3.0)?, p.float("C", 1.0 / 3.0)?);
                if !(b.is_finite() && c.is_finite()) {
                    return Err(p.error(format!("B and C must be finite, got {b} and {c}")));
                }
                Ok(RFilter::Mitchell { b, c })
            }
            "catmullrom" => Ok(RFilter::Mitchell { b: 0.0, c: 0.5 }),
            "lanczos" => {
                let lobes = p.int("lobes", 3)?;
                if !(1..=16).contains(&lobes) {
                    return Err(p.error(format!("\"lobes\" must be in 1..=16, got {lobes}")));
                }
                Ok(RFilter::Lanczos {
                    lobes: lobes as u32,
                })
            }
            other => Err(p.error(format!(
                "unsupported reconstruction filter \"{other}\" (supported: box, tent, gaussian, \
                 mitchell, catmullrom, lanczos)"
            ))),
        }
    }

    /// Beyond this distance from a sample (per axis) the weight is 0.
    pub fn radius(&self) -> f32 {
        match *self {
            RFilter::Box => 0.5,
            RFilter::Tent { radius } => radius,
            RFilter::Gaussian { stddev } => 4.0 * stddev,
            RFilter::Mitchell { .. } => 2.0,
            RFilter::Lanczos { lobes } => lobes as f32,
        }
    }

    /// True for filters with negative weights somewhere (`mitchell`, `catmullrom`,
    /// `lanczos`): a pixel's eye samples then cannot all be gather points of positive
    /// strength, which multidimensional lightcuts' bounds assume.
    pub fn has_negative_lobes(&self) -> bool {
        match *self {
            RFilter::Box | RFilter::Tent { .. } | RFilter::Gaussian { .. } => false,
            // On [1, 2) the cubic is −B (x − 2)³ / 6 ≥ 0 for C = 0, B ≥ 0; any C ≠ 0 or
            // B < 0 dips below zero somewhere.
            RFilter::Mitchell { b, c } => c != 0.0 || b < 0.0,
            RFilter::Lanczos { lobes } => lobes > 1,
        }
    }

    /// Weight of a sample at offset (`dx`, `dy`) = sample position − pixel centre.
    pub fn eval(&self, dx: f32, dy: f32) -> f32 {
        self.eval_1d(dx) * self.eval_1d(dy)
    }

    /// The 1-D profile; the film evaluates it once per row and column.
    pub fn eval_1d(&self, x: f32) -> f32 {
        match *self {
            RFilter::Box => {
                if (-0.5..0.5).contains(&x) {
                    1.0
                } else {
                    0.0
                }
            }
            RFilter::Tent { radius } => (1.0 - (x / radius).abs()).max(0.0),
            RFilter::Gaussian { stddev } => {
                let alpha = -1.0 / (2.0 * stddev * stddev);
                let r = 4.0 * stddev;
                ((alpha * x * x).exp() - (alpha * r * r).exp()).max(0.0)
            }
            RFilter::Mitchell { b, c } => {
                let x = x.abs();
                let (x2, x3) = (x * x, x * x * x);
                let v = if x < 1.0 {
                    (12.0 - 9.0 * b - 6.0 * c) * x3
                        + (-18.0 + 12.0 * b + 6.0 * c) * x2
                        + (6.0 - 2.0 * b)
                } else if x < 2.0 {
                    (-b - 6.0 * c) * x3
                        + (6.0 * b + 30.0 * c) * x2
                        + (-12.0 * b - 48.0 * c) * x
                        + (8.0 * b + 24.0 * c)
                } else {
                    0.0
                };
                v / 6.0
            }
            RFilter::Lanczos { lobes } => {
                let (x, n) = (x.abs(), lobes as f32);
                if x < 1e-4 {
                    1.0
                } else if x < n {
                    let (a, b) = (PI * x, PI * x / n);
                    (a.sin() / a) * (b.sin() / b)
                } else {
                    0.0
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Location;
    use crate::scene_description::{Property, Value};
    use std::cell::Cell;
    use std::path::Path;

    fn plugin(kind: &str, props: &[(&str, f64)]) -> Plugin {
        let loc = Location::file(Path::new("test.xml"));
        let mut p = Plugin::new("rfilter", kind, loc.clone());
        for (name, v) in props {
            p.props.push(Property {
                name: name.to_string(),
                value: Value::Float(*v),
                loc: loc.clone(),
                used: Cell::new(false),
            });
        }
        p
    }

    #[test]
    fn defaults_and_parameters_follow_mitsuba() {
        assert_eq!(
            RFilter::from_plugin(&plugin("box", &[])).ok(),
            Some(RFilter::Box)
        );
        assert_eq!(
            RFilter::from_plugin(&plugin("tent", &[])).ok(),
            Some(RFilter::Tent { radius: 1.0 })
        );
        assert_eq!(
            RFilter::from_plugin(&plugin("tent", &[("radius", 2.5)])).ok(),
            Some(RFilter::Tent { radius: 2.5 })
        );
        let g = RFilter::from_plugin(&plugin("gaussian", &[])).ok();
        assert_eq!(g, Some(RFilter::Gaussian { stddev: 0.5 }));
        assert_eq!(g.map(|f| f.radius()), Some(2.0));
        let g = RFilter::from_plugin(&plugin("gaussian", &[("stddev", 0.25)])).ok();
        assert_eq!(g.map(|f| f.radius()), Some(1.0));
    }

    /// Mitchell–Netravali (B = C = 1/3): (6 − 2B)/6 at 0, B/6 at 1, 0 from 2; Catmull–Rom
    /// (B 0, C 1/2): 1 at 0, −1/16 at 1.5; Lanczos 3: 1 at 0, zero at the integers,
    /// sinc(½)·sinc(⅙) at ½. Only the box, tent and Gaussian have no negative lobes.
    #[test]
    fn negative_lobed_filters_have_their_textbook_values() {
        let m = RFilter::from_plugin(&plugin("mitchell", &[])).unwrap();
        let close = |a: f32, b: f32| (a - b).abs() < 1e-6;
        assert!(close(m.eval_1d(0.0), 8.0 / 9.0) && close(m.eval_1d(-1.0), 1.0 / 18.0));
        assert!(close(m.eval_1d(2.0), 0.0) && m.radius() == 2.0);
        let c = RFilter::from_plugin(&plugin("catmullrom", &[])).unwrap();
        assert!(close(c.eval_1d(0.0), 1.0) && close(c.eval_1d(1.5), -0.0625));
        let l = RFilter::from_plugin(&plugin("lanczos", &[])).unwrap();
        assert_eq!(l, RFilter::Lanczos { lobes: 3 });
        assert!(close(l.eval_1d(0.0), 1.0) && l.eval_1d(1.0).abs() < 1e-6);
        assert!(l.eval_1d(2.0).abs() < 1e-6 && l.eval_1d(1.5) < 0.0 && l.radius() == 3.0);
        let s = |x: f32| (std::f32::consts::PI * x).sin() / (std::f32::consts::PI * x);
        assert!(close(l.eval_1d(0.5), s(0.5) * s(0.5 / 3.0)));
        for (f, negative) in [
            (RFilter::Box, false),
            (RFilter::Tent { radius: 1.0 }, false),
            (RFilter::Gaussian { stddev: 0.5 }, false),
            (m, true),
            (c, true),
            (l, true),
            (RFilter::Mitchell { b: 1.0, c: 0.0 }, false),
        ] {
            assert_eq!(f.has_negative_lobes(), negative, "{f:?}");
            let lowest = (0..=400)
                .map(|i| f.eval_1d(i as f32 / 100.0))
                .fold(f32::INFINITY, f32::min);
            assert_eq!(lowest < -1e-6, negative, "{f:?}: lowest {lowest}");
        }
    }

    #[test]
    fn bad_parameters_and_kinds_are_errors_naming_the_file() {
        for p in [
            plugin("tent", &[("radius", 0.0)]),
            plugin("gaussian", &[("stddev", -1.0)]),
            plugin("blackmanharris", &[]),
            plugin("lanczos", &[("lobes", 0.0)]),
        ] {
            let msg = RFilter::from_plugin(&p).err().map(|e| e.to_string());
            assert!(
                msg.as_deref().is_some_and(|m| m.starts_with("test.xml")),
                "{msg:?}"
            );
        }
    }

    #[test]
    fn box_is_half_open_unit_square() {
        let f = RFilter::Box;
        assert_eq!(f.eval(0.0, 0.0), 1.0);
        assert_eq!(f.eval(-0.5, 0.49), 1.0);
        assert_eq!(f.eval(0.5, 0.0), 0.0);
        assert_eq!(f.eval(0.0, -0.51), 0.0);
    }

    #[test]
    fn tent_is_separable_triangle() {
        let f = RFilter::Tent { radius: 2.0 };
        assert_eq!(f.eval(0.0, 0.0), 1.0);
        assert!((f.eval(1.0, 0.0) - 0.5).abs() < 1e-7);
        assert!((f.eval(1.0, -0.5) - 0.5 * 0.75).abs() < 1e-7);
        assert_eq!(f.eval(2.0, 0.0), 0.0);
        assert_eq!(f.eval(0.0, -3.0), 0.0);
    }

    #[test]
    fn gaussian_matches_windowed_definition() {
        let s = 0.5f64;
        let f = RFilter::Gaussian { stddev: s as f32 };
        let g = |x: f64| (-(x * x) / (2.0 * s * s)).exp() - (-(16.0 * s * s) / (2.0 * s * s)).exp();
        for (dx, dy) in [(0.0, 0.0), (0.3, -0.7), (1.2, 0.1), (-1.9, 1.5)] {
            let want = g(dx) * g(dy);
            let got = f.eval(dx as f32, dy as f32) as f64;
            assert!((got - want).abs() < 1e-6, "({dx},{dy}): {got} vs {want}");
        }
        assert_eq!(f.eval(2.0, 0.0), 0.0);
        assert_eq!(f.eval(0.0, 2.5), 0.0);
    }
}
