//! The scene *description*: a Mitsuba XML file parsed into a tree of plugins with typed
//! properties, before anything is built from it. `parser` reads the XML (defaults, `$name`
//! substitution, `<include>`, `<ref>`, transforms, the version upgrade of old camelCase names);
//! `crate::scene::loader` turns the tree into renderer objects.
//!
//! Every plugin and property keeps its [`Location`] so that later stages can report errors
//! against the line the user wrote.

pub mod parser;
pub mod spectrum;
mod transform;
pub mod upgrade;

use std::cell::Cell;
use std::rc::Rc;

use crate::color::Rgb;
use crate::error::{Error, Location, Result};
use crate::math::{AnimatedTransform, Transform, Vec3};

pub use parser::{parse_file, parse_str, ParseOptions};

/// A property value, already converted to the renderer's units: spectra become linear RGB,
/// `<transform>` becomes a matrix, `point`/`vector` become `Vec3`.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Float(f64),
    Integer(i64),
    Boolean(bool),
    String(String),
    Rgb(Rgb),
    Vector(Vec3),
    Transform(Transform),
    /// `<animation>`: keyframed transforms (Mitsuba 0.6), only where a plugin can move.
    Animation(AnimatedTransform),
}

impl Value {
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Float(_) => "float",
            Value::Integer(_) => "integer",
            Value::Boolean(_) => "boolean",
            Value::String(_) => "string",
            Value::Rgb(_) => "rgb/spectrum",
            Value::Vector(_) => "point/vector",
            Value::Transform(_) => "transform",
            Value::Animation(_) => "animation",
        }
    }
}

#[derive(Clone, Debug)]
pub struct Property {
    pub name: String,
    pub value: Value,
    pub loc: Location,
    /// Set when a consumer reads the property; unread ones are reported as warnings.
    pub used: Cell<bool>,
}

/// A nested plugin as its parent sees it: `name` is the `name=` attribute given in the parent
/// (e.g. `<texture name="reflectance">` or `<ref name="bsdf" id=".."/>`).
#[derive(Clone, Debug)]
pub struct Child {
    pub name: Option<String>,
    pub plugin: Rc<Plugin>,
}

/// One `<shape>`, `<bsdf>`, `<emitter>`, ... element.
#[derive(Clone, Debug)]
pub struct Plugin {
    /// The element name: `scene`, `shape`, `bsdf`, `emitter`, `texture`, `sensor`, `film`,
    /// `rfilter`, `sampler`, `integrator`, `medium`, `phase`, `spectrum`, ...
    pub tag: String,
    /// The `type=` attribute (`diffuse`, `obj`, ...); empty for `scene`.
    pub kind: String,
    pub id: Option<String>,
    pub loc: Location,
    pub props: Vec<Property>,
    pub children: Vec<Child>,
}

/// A colour parameter that Mitsuba allows to be either a constant or a nested texture.
#[derive(Clone, Debug)]
pub enum ColorParam<'a> {
    Constant(Rgb),
    Texture(&'a Plugin),
}

impl Plugin {
    pub fn new(tag: &str, kind: &str, loc: Location) -> Self {
        Plugin {
            tag: tag.into(),
            kind: kind.into(),
            id: None,
            loc,
            props: Vec::new(),
            children: Vec::new(),
        }
    }

    /// `<shape type="obj">` as users wrote it, for messages.
    pub fn describe(&self) -> String {
        match &self.id {
            Some(id) => format!("<{} type=\"{}\" id=\"{}\">", self.tag, self.kind, id),
            None => format!("<{} type=\"{}\">", self.tag, self.kind),
        }
    }

    /// An error at this plugin's location, prefixed with the element.
    pub fn error(&self, msg: impl std::fmt::Display) -> Error {
        Error::scene(&self.loc, format!("{}: {msg}", self.describe()))
    }

    pub fn prop(&self, name: &str) -> Option<&Property> {
        let p = self.props.iter().rev().find(|p| p.name == name)?;
        p.used.set(true);
        Some(p)
    }

    pub fn has(&self, name: &str) -> bool {
        self.props.iter().any(|p| p.name == name)
            || self
                .children
                .iter()
                .any(|c| c.name.as_deref() == Some(name))
    }

    fn type_error(&self, p: &Property, want: &str) -> Error {
        Error::scene(
            &p.loc,
            format!(
                "{}: property \"{}\" should be {want}, found {}",
                self.describe(),
                p.name,
                p.value.type_name()
            ),
        )
    }

    pub fn float_opt(&self, name: &str) -> Result<Option<f32>> {
        match self.prop(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Float(v) => Ok(Some(*v as f32)),
                Value::Integer(v) => Ok(Some(*v as f32)),
                _ => Err(self.type_error(p, "a float")),
            },
        }
    }
    pub fn float(&self, name: &str, default: f32) -> Result<f32> {
        Ok(self.float_opt(name)?.unwrap_or(default))
    }

    pub fn int_opt(&self, name: &str) -> Result<Option<i64>> {
        match self.prop(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Integer(v) => Ok(Some(*v)),
                Value::Float(v) if v.fract() == 0.0 => Ok(Some(*v as i64)),
                _ => Err(self.type_error(p, "an integer")),
            },
        }
    }
    pub fn int(&self, name: &str, default: i64) -> Result<i64> {
        Ok(self.int_opt(name)?.unwrap_or(default))
    }

    pub fn bool(&self, name: &str, default: bool) -> Result<bool> {
        match self.prop(name) {
            None => Ok(default),
            Some(p) => match &p.value {
                Value::Boolean(v) => Ok(*v),
                _ => Err(self.type_error(p, "a boolean")),
            },
        }
    }

    pub fn string_opt(&self, name: &str) -> Result<Option<&str>> {
        match self.prop(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::String(v) => Ok(Some(v.as_str())),
                _ => Err(self.type_error(p, "a string")),
            },
        }
    }

    /// A colour given as `rgb`, `spectrum` or a plain `float` (grey).
    pub fn rgb_opt(&self, name: &str) -> Result<Option<Rgb>> {
        match self.prop(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Rgb(c) => Ok(Some(*c)),
                Value::Float(v) => Ok(Some(Rgb::splat(*v as f32))),
                Value::Integer(v) => Ok(Some(Rgb::splat(*v as f32))),
                _ => Err(self.type_error(p, "a colour (rgb, spectrum or float)")),
            },
        }
    }

    pub fn vector_opt(&self, name: &str) -> Result<Option<Vec3>> {
        match self.prop(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Vector(v) => Ok(Some(*v)),
                _ => Err(self.type_error(p, "a point or vector")),
            },
        }
    }

    /// A `<transform name=..>`; identity when absent. An `<animation>` here is an error:
    /// plugins that can move read [`Plugin::animation`] first.
    pub fn transform(&self, name: &str) -> Result<Transform> {
        match self.prop(name) {
            None => Ok(Transform::IDENTITY),
            Some(p) => match &p.value {
                Value::Transform(t) => Ok(*t),
                Value::Animation(_) => Err(Error::scene(
                    &p.loc,
                    format!(
                        "{}: property \"{}\" cannot be animated",
                        self.describe(),
                        p.name
                    ),
                )),
                _ => Err(self.type_error(p, "a transform")),
            },
        }
    }

    /// The `<animation name=..>` given for `name`, if that is what the file has (`None` for a
    /// plain transform or none). Does not mark the property as used.
    pub fn animation(&self, name: &str) -> Option<(&AnimatedTransform, &Location)> {
        let p = self.props.iter().rev().find(|p| p.name == name)?;
        match &p.value {
            Value::Animation(a) => Some((a, &p.loc)),
            _ => None,
        }
    }

    /// A copy of this plugin with `name` set to the static transform `t` (a moving plugin is
    /// built once per instant from such copies); see [`Plugin::adopt_used`].
    pub fn with_transform(&self, name: &str, t: Transform) -> Plugin {
        let mut p = self.clone();
        for prop in p.props.iter_mut().filter(|q| q.name == name) {
            prop.value = Value::Transform(t);
        }
        p
    }

    /// Marks as used here every property that `copy` (from [`Plugin::with_transform`]) used.
    pub fn adopt_used(&self, copy: &Plugin) {
        for (a, b) in self.props.iter().zip(&copy.props) {
            if b.used.get() {
                a.used.set(true);
            }
        }
    }

    /// A colour that may also be a nested `<texture name=..>` (or a `<ref name=..>` to one).
    pub fn color_param(&self, name: &str) -> Result<Option<ColorParam<'_>>> {
        if let Some(c) = self
            .children
            .iter()
            .find(|c| c.name.as_deref() == Some(name))
        {
            return Ok(Some(ColorParam::Texture(&c.plugin)));
        }
        Ok(self.rgb_opt(name)?.map(ColorParam::Constant))
    }

    /// Nested plugins with the given tag (`bsdf`, `emitter`, ...), in file order.
    pub fn children_tagged<'a>(&'a self, tag: &'a str) -> impl Iterator<Item = &'a Child> + 'a {
        self.children.iter().filter(move |c| c.plugin.tag == tag)
    }

    pub fn child_tagged(&self, tag: &str) -> Option<&Plugin> {
        self.children
            .iter()
            .find(|c| c.plugin.tag == tag)
            .map(|c| c.plugin.as_ref())
    }

    /// Properties nobody read, for "unused property" warnings after loading.
    pub fn unused_props(&self) -> impl Iterator<Item = &Property> {
        self.props.iter().filter(|p| !p.used.get())
    }
}
