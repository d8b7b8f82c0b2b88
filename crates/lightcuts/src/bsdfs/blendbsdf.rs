//! Mitsuba's `blendbsdf`: a linear blend of two nested BSDFs by `weight` (float or texture
//! in [0, 1]; 0 selects the first, 1 the second).

use super::Bsdf;
use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;
use crate::textures::{float_param, Texture};

#[derive(Clone, Debug)]
pub struct BlendBsdf {
    pub weight: Texture,
    pub first: Bsdf,
    pub second: Bsdf,
}

impl BlendBsdf {
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<BlendBsdf> {
        let nested: Vec<_> = plugin.children_tagged("bsdf").collect();
        if nested.len() != 2 {
            return Err(plugin.error(format!(
                "needs exactly two nested <bsdf> elements, found {}",
                nested.len()
            )));
        }
        if !plugin.has("weight") {
            return Err(plugin.error("missing property \"weight\""));
        }
        Ok(BlendBsdf {
            weight: float_param(plugin, "weight", 0.5, diag)?,
            first: super::from_plugin(&nested[0].plugin, diag)?,
            second: super::from_plugin(&nested[1].plugin, diag)?,
        })
    }

    fn w(&self, uv: Vec2) -> f32 {
        self.weight.eval_1(uv).clamp(0.0, 1.0)
    }

    pub fn eval(&self, uv: Vec2, to_view: Vec3, to_light: Vec3) -> Rgb {
        let w = self.w(uv);
        self.first.eval(uv, to_view, to_light) * (1.0 - w)
            + self.second.eval(uv, to_view, to_light) * w
    }

    /// Picks a component with probability equal to its blend weight (so the weights need
    /// no rescaling), then one of its delta lobes; `u.x` is reused after rescaling.
    pub fn sample_delta(&self, uv: Vec2, to_view: Vec3, u: Vec2) -> Option<(Vec3, Rgb)> {
        let w = self.w(uv);
        if u.x < w {
            let u = Vec2::new((u.x / w).min(1.0 - f32::EPSILON), u.y);
            self.second.sample_delta(uv, to_view, u)
        } else {
            let u = Vec2::new(((u.x - w) / (1.0 - w)).min(1.0 - f32::EPSILON), u.y);
            self.first.sample_delta(uv, to_view, u)
        }
    }

    pub fn opacity(&self, uv: Vec2) -> f32 {
        let w = self.w(uv);
        self.first.opacity(uv) * (1.0 - w) + self.second.opacity(uv) * w
    }

    pub fn diffuse_reflectance(&self, uv: Vec2) -> Rgb {
        let w = self.w(uv);
        self.first.diffuse_reflectance(uv) * (1.0 - w) + self.second.diffuse_reflectance(uv) * w
    }

    #[cfg(test)]
    pub fn weight_at(&self, uv: Vec2) -> f32 {
        self.w(uv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_description::Value;
    use crate::textures::test_util::*;

    #[test]
    fn blends_values_and_delta_lobes() {
        let d = Diagnostics::new(true);
        let diffuse = with(
            plugin("bsdf", "diffuse"),
            "reflectance",
            Value::Rgb(Rgb::splat(0.8)),
        );
        let p = with_child(
            with_child(
                with(plugin("bsdf", "blendbsdf"), "weight", Value::Float(0.25)),
                None,
                diffuse.clone(),
            ),
            None,
            plugin("bsdf", "conductor"),
        );
        let b = super::super::from_plugin(&p, &d).unwrap();
        let Bsdf::Blend(blend) = &b else { panic!() };
        assert_eq!(blend.weight_at(Vec2::ZERO), 0.25);
        let dif = super::super::from_plugin(&diffuse, &d).unwrap();
        let (a, c) = (Vec3::Z, Vec3::new(0.6, 0.0, 0.8));
        assert!(
            (b.eval(Vec2::ZERO, a, c).r() - 0.75 * dif.eval(Vec2::ZERO, a, c).r()).abs() < 1e-7
        );
        assert!(!b.is_delta_only() && b.has_delta());
        // The mirror is chosen for u.x < 0.25 with weight 1 (expected 0.25 overall).
        let n = 10_000;
        let mut sum = 0.0f64;
        for i in 0..n {
            let u = Vec2::new((i as f32 + 0.5) / n as f32, 0.5);
            if let Some((dir, w)) = b.sample_delta(Vec2::ZERO, c, u) {
                assert!((dir - Vec3::new(-0.6, 0.0, 0.8)).length() < 1e-6);
                sum += w.r() as f64 / n as f64;
            }
        }
        assert!((sum - 0.25).abs() < 1e-3, "{sum}");
        assert!((b.diffuse_reflectance(Vec2::ZERO).r() - 0.6).abs() < 1e-6);
        let missing = with_child(plugin("bsdf", "blendbsdf"), None, diffuse);
        assert!(super::super::from_plugin(&missing, &d).is_err());
    }
}
