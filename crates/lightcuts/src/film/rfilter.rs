//! Pixel reconstruction filters with Mitsuba 3's definitions (`src/rfilters/*.cpp`): each is
//! separable, `eval(dx, dy) = f(dx) f(dy)`, with `d` the offset from the pixel centre to the
//! sample.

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
            other => Err(p.error(format!(
                "unsupported reconstruction filter \"{other}\" (supported: box, tent, gaussian)"
            ))),
        }
    }

    /// Beyond this distance from a sample (per axis) the weight is 0.
    pub fn radius(&self) -> f32 {
        match *self {
            RFilter::Box => 0.5,
            RFilter::Tent { radius } => radius,
            RFilter::Gaussian { stddev } => 4.0 * stddev,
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

    #[test]
    fn bad_parameters_and_kinds_are_errors_naming_the_file() {
        for p in [
            plugin("tent", &[("radius", 0.0)]),
            plugin("gaussian", &[("stddev", -1.0)]),
            plugin("lanczos", &[]),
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
