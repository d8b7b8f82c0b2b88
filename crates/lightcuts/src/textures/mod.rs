//! Textures: `bitmap` (PNG, JPEG, BMP, TGA, EXR, HDR) and `checkerboard`, plus constants.
//! One file per Mitsuba plugin.
//!
//! UV convention (as Mitsuba 3): after the optional `to_uv` transform, uv = (0, 0) is the
//! top-left corner of the image as stored in the file (its first row), u grows to the right
//! and v downwards. Mitsuba's mesh loaders flip v (`flip_tex_coords`, default on) so that
//! OBJ/PLY files authored with v up still look right.

pub mod bitmap;
pub mod checkerboard;

use std::sync::Arc;

use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::math::{Transform, Vec2};
use crate::scene_description::{ColorParam, Plugin};

pub use bitmap::{Bitmap, FilterType, Image, WrapMode};
pub use checkerboard::Checkerboard;

/// A spatially varying colour, evaluated at a surface UV.
#[derive(Clone, Debug)]
pub enum Texture {
    Constant(Rgb),
    Bitmap(Arc<Bitmap>),
    Checkerboard(Arc<Checkerboard>),
}

impl Texture {
    pub fn eval(&self, uv: Vec2) -> Rgb {
        match self {
            Texture::Constant(c) => *c,
            Texture::Bitmap(b) => b.eval(uv),
            Texture::Checkerboard(c) => c.eval(uv),
        }
    }

    /// A scalar value (roughness, opacity): grey values as they are, colours as luminance,
    /// as Mitsuba's `eval_1`.
    pub fn eval_1(&self, uv: Vec2) -> f32 {
        let c = self.eval(uv);
        if c.r() == c.g() && c.g() == c.b() {
            c.r()
        } else {
            c.luminance()
        }
    }

    /// Average over [0,1]² (for light power).
    pub fn mean(&self) -> Rgb {
        match self {
            Texture::Constant(c) => *c,
            Texture::Bitmap(b) => b.mean(),
            Texture::Checkerboard(c) => c.mean(),
        }
    }

    /// Componentwise upper bound over all uv (for error bounds).
    pub fn max(&self) -> Rgb {
        match self {
            Texture::Constant(c) => *c,
            Texture::Bitmap(b) => b.max(),
            Texture::Checkerboard(c) => c.max(),
        }
    }

    pub fn is_constant(&self) -> bool {
        matches!(self, Texture::Constant(_))
    }
}

/// Builds a `<texture>` plugin. Unknown types give a warning (an error under --strict) and a
/// grey 0.5 constant, so that a scene still renders.
pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<Texture> {
    if plugin.tag != "texture" {
        return Err(plugin.error(format!("expected a <texture>, found <{}> here", plugin.tag)));
    }
    match plugin.kind.as_str() {
        "bitmap" => Ok(Texture::Bitmap(Arc::new(Bitmap::from_plugin(
            plugin, diag,
        )?))),
        "checkerboard" => Ok(Texture::Checkerboard(Arc::new(Checkerboard::from_plugin(
            plugin, diag,
        )?))),
        other => {
            diag.warn_at(
                &plugin.loc,
                format!(
                    "{}: unsupported texture type \"{other}\" (supported: bitmap, checkerboard); using a constant 0.5",
                    plugin.describe()
                ),
            )?;
            Ok(Texture::Constant(Rgb::splat(0.5)))
        }
    }
}

/// A colour parameter that may be a constant or a nested texture (uses
/// `plugin.color_param(name)`); `default` when absent.
pub fn color_param(
    plugin: &Plugin,
    name: &str,
    default: Rgb,
    diag: &Diagnostics,
) -> Result<Texture> {
    match plugin.color_param(name)? {
        None => Ok(Texture::Constant(default)),
        Some(ColorParam::Constant(c)) => Ok(Texture::Constant(c)),
        Some(ColorParam::Texture(p)) => from_plugin(p, diag),
    }
}

/// A scalar parameter that may be a float or a nested texture (read it with
/// [`Texture::eval_1`]); `default` when absent.
pub fn float_param(
    plugin: &Plugin,
    name: &str,
    default: f32,
    diag: &Diagnostics,
) -> Result<Texture> {
    if let Some(c) = plugin
        .children
        .iter()
        .find(|c| c.name.as_deref() == Some(name))
    {
        return from_plugin(&c.plugin, diag);
    }
    Ok(Texture::Constant(Rgb::splat(plugin.float(name, default)?)))
}

/// The 2D affine part of a `to_uv` transform. Mitsuba accepts a 4×4 matrix and drops its
/// third row and column (z), keeping the translation column.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    /// Rows of the 2×3 matrix [a b tx; c d ty].
    pub rows: [[f32; 3]; 2],
}

impl UvTransform {
    pub const IDENTITY: UvTransform = UvTransform {
        rows: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
    };

    pub fn from_transform(t: &Transform) -> Self {
        let m = t.m;
        UvTransform {
            rows: [
                [m.x_axis.x, m.y_axis.x, m.w_axis.x],
                [m.x_axis.y, m.y_axis.y, m.w_axis.y],
            ],
        }
    }

    /// Reads the optional `to_uv` property of a texture plugin.
    pub fn from_plugin(plugin: &Plugin) -> Result<Self> {
        Ok(Self::from_transform(&plugin.transform("to_uv")?))
    }

    pub fn apply(&self, uv: Vec2) -> Vec2 {
        let [r0, r1] = self.rows;
        Vec2::new(
            r0[0] * uv.x + r0[1] * uv.y + r0[2],
            r1[0] * uv.x + r1[1] * uv.y + r1[2],
        )
    }
}

#[cfg(test)]
pub(crate) mod test_util {
    use std::cell::Cell;
    use std::path::Path;
    use std::rc::Rc;

    use crate::error::Location;
    use crate::scene_description::{Child, Plugin, Property, Value};

    pub fn plugin(tag: &str, kind: &str) -> Plugin {
        Plugin::new(tag, kind, Location::file(Path::new("test.xml")))
    }

    pub fn with(mut p: Plugin, name: &str, value: Value) -> Plugin {
        p.props.push(Property {
            name: name.into(),
            value,
            loc: Location::file(Path::new("test.xml")),
            used: Cell::new(false),
        });
        p
    }

    pub fn with_child(mut p: Plugin, name: Option<&str>, child: Plugin) -> Plugin {
        p.children.push(Child {
            name: name.map(Into::into),
            plugin: Rc::new(child),
        });
        p
    }

    pub use crate::test_util::scenes_dir;
}

#[cfg(test)]
mod tests {
    use super::test_util::*;
    use super::*;
    use crate::math::{Mat4, Vec3};
    use crate::scene_description::Value;

    #[test]
    fn color_param_constant_texture_and_default() {
        let d = Diagnostics::new(false);
        let p = with(
            plugin("bsdf", "diffuse"),
            "reflectance",
            Value::Rgb(Rgb::new(0.1, 0.2, 0.3)),
        );
        let t = color_param(&p, "reflectance", Rgb::splat(0.5), &d).unwrap();
        assert_eq!(t.eval(Vec2::ZERO), Rgb::new(0.1, 0.2, 0.3));
        let t = color_param(&p, "other", Rgb::splat(0.5), &d).unwrap();
        assert_eq!(t.eval(Vec2::ZERO), Rgb::splat(0.5));

        let checker = with(
            plugin("texture", "checkerboard"),
            "color0",
            Value::Rgb(Rgb::splat(1.0)),
        );
        let p = with_child(plugin("bsdf", "diffuse"), Some("reflectance"), checker);
        let t = color_param(&p, "reflectance", Rgb::splat(0.5), &d).unwrap();
        assert!(matches!(t, Texture::Checkerboard(_)));
        assert_eq!(t.max(), Rgb::splat(1.0));
    }

    #[test]
    fn float_param_reads_floats_and_textures() {
        let d = Diagnostics::new(false);
        let p = with(plugin("bsdf", "roughconductor"), "alpha", Value::Float(0.3));
        assert_eq!(
            float_param(&p, "alpha", 0.1, &d)
                .unwrap()
                .eval_1(Vec2::ZERO),
            0.3
        );
        assert_eq!(
            float_param(&p, "alpha_u", 0.1, &d)
                .unwrap()
                .eval_1(Vec2::ZERO),
            0.1
        );
        let p = with(
            plugin("bsdf", "roughconductor"),
            "alpha",
            Value::String("x".into()),
        );
        assert!(float_param(&p, "alpha", 0.1, &d).is_err());
    }

    #[test]
    fn unknown_texture_warns_or_errors_under_strict() {
        let p = plugin("texture", "noise");
        let mut d = Diagnostics::new(false);
        d.quiet = true;
        assert_eq!(from_plugin(&p, &d).unwrap().mean(), Rgb::splat(0.5));
        assert_eq!(d.warnings().len(), 1);
        assert!(from_plugin(&p, &Diagnostics::new(true)).is_err());
    }

    #[test]
    fn uv_transform_keeps_translation_and_drops_z() {
        let m = Mat4::from_translation(Vec3::new(0.5, 1.0, 7.0))
            * Mat4::from_scale(Vec3::new(2.0, 3.0, 5.0));
        let t = UvTransform::from_transform(&Transform::new(m));
        assert_eq!(t.apply(Vec2::new(1.0, 1.0)), Vec2::new(2.5, 4.0));
        assert_eq!(
            UvTransform::IDENTITY.apply(Vec2::new(0.3, 0.7)),
            Vec2::new(0.3, 0.7)
        );
    }
}
