//! Mitsuba's `checkerboard` texture: two colours (or textures) alternating on a unit grid
//! of half-period 0.5 in uv (after `to_uv`).

use super::{color_param, Texture, UvTransform};
use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::math::Vec2;
use crate::scene_description::Plugin;

#[derive(Clone, Debug)]
pub struct Checkerboard {
    pub color0: Texture,
    pub color1: Texture,
    pub to_uv: UvTransform,
}

impl Checkerboard {
    /// `color0` (default 0.4), `color1` (default 0.2), `to_uv`.
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<Checkerboard> {
        Ok(Checkerboard {
            color0: color_param(plugin, "color0", Rgb::splat(0.4), diag)?,
            color1: color_param(plugin, "color1", Rgb::splat(0.2), diag)?,
            to_uv: UvTransform::from_plugin(plugin)?,
        })
    }

    pub fn eval(&self, uv: Vec2) -> Rgb {
        let t = self.to_uv.apply(uv);
        let f = t - t.floor();
        // Mitsuba: colour0 where both fractional parts are on the same side of 1/2. Nested
        // textures see the untransformed uv, as in Mitsuba.
        if (f.x > 0.5) == (f.y > 0.5) {
            self.color0.eval(uv)
        } else {
            self.color1.eval(uv)
        }
    }

    pub fn mean(&self) -> Rgb {
        (self.color0.mean() + self.color1.mean()) * 0.5
    }

    pub fn max(&self) -> Rgb {
        let (a, b) = (self.color0.max(), self.color1.max());
        Rgb([a.r().max(b.r()), a.g().max(b.g()), a.b().max(b.b())])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_description::Value;
    use crate::textures::test_util::*;

    #[test]
    fn pattern_matches_mitsuba() {
        let d = Diagnostics::new(false);
        let p = with(
            plugin("texture", "checkerboard"),
            "color1",
            Value::Rgb(Rgb::new(1.0, 0.0, 0.0)),
        );
        let c = Checkerboard::from_plugin(&p, &d).unwrap();
        let c0 = Rgb::splat(0.4);
        let c1 = Rgb::new(1.0, 0.0, 0.0);
        assert_eq!(c.eval(Vec2::new(0.25, 0.25)), c0);
        assert_eq!(c.eval(Vec2::new(0.75, 0.75)), c0);
        assert_eq!(c.eval(Vec2::new(0.75, 0.25)), c1);
        assert_eq!(c.eval(Vec2::new(0.25, 0.75)), c1);
        // Periodic with period 1, also for negative uv.
        assert_eq!(c.eval(Vec2::new(-0.75, 0.25)), c0);
        assert_eq!(c.eval(Vec2::new(-0.25, 0.25)), c1);
        assert_eq!(c.eval(Vec2::new(3.25, 7.75)), c1);
        assert_eq!(c.mean(), Rgb::new(0.7, 0.2, 0.2));
        assert_eq!(c.max(), Rgb::new(1.0, 0.4, 0.4));
    }

    #[test]
    fn defaults_and_to_uv() {
        let d = Diagnostics::new(false);
        let mut c = Checkerboard::from_plugin(&plugin("texture", "checkerboard"), &d).unwrap();
        assert_eq!(c.eval(Vec2::new(0.1, 0.1)), Rgb::splat(0.4));
        assert_eq!(c.eval(Vec2::new(0.6, 0.1)), Rgb::splat(0.2));
        c.to_uv = UvTransform {
            rows: [[4.0, 0.0, 0.0], [0.0, 4.0, 0.0]],
        };
        // Scaled by 4: uv 0.15 → 0.6, the other colour.
        assert_eq!(c.eval(Vec2::new(0.15, 0.1)), Rgb::splat(0.2));
    }
}
