//! Mitsuba XML → [`Plugin`] tree, following Mitsuba 3's parser (scene versions 0.5 to 3.x).
//!
//! What happens here, so that later stages see one clean vocabulary:
//! * `<default>` and `-D` values are substituted for `$name` in every attribute (longest names
//!   first, `\$` escapes a dollar); `<include>`, `<path>` and `<alias>` are resolved;
//! * `<ref>` becomes a [`Child`] sharing the referenced plugin's `Rc`;
//! * values are converted: spectra and blackbodies to linear sRGB (see [`super::spectrum`]),
//!   `<transform>` to a matrix, `point`/`vector` to `Vec3`;
//! * every string property named `filename` becomes an absolute path (the containing file's
//!   folder first, then `<path>` folders, then [`ParseOptions::search_paths`]);
//! * files older than version 2.0 are upgraded in memory ([`super::upgrade`]).
//!
//! The root plugin has tag `scene` and carries the file's format version as a string property
//! named `version` (as written, e.g. `"0.6.0"`; `"3.0.0"` when the attribute is missing). That
//! property is pre-marked as used, so it never shows up as an unused-property warning.

use super::spectrum::{self, SpectrumUse};
use super::transform as xf;
use super::upgrade::{self, Version};
use super::{Child, Plugin, Property, Value};
use crate::color::Rgb;
use crate::error::{Diagnostics, Error, Location, Result};
use crate::math::{AnimatedTransform, Transform};
use glam::{DMat4, DVec3};
use std::cell::Cell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;

/// What the caller adds to the file: `-D name=value` definitions and a strictness flag.
#[derive(Clone, Debug, Default)]
pub struct ParseOptions {
    pub defines: Vec<(String, String)>,
    pub strict: bool,
    /// Extra folders searched for relative paths after the scene's own folder.
    pub search_paths: Vec<PathBuf>,
}

/// Tag of the placeholder a `<ref>` leaves until references are resolved.
const REF_TAG: &str = "ref";

/// Deepest `<include>` nesting accepted (Mitsuba's limit too).
const MAX_INCLUDE_DEPTH: usize = 32;
/// Most `<include>`s read in all: a file including the next one twice, 30 deep, would
/// otherwise mean 2^30 parses.
const MAX_INCLUDES: usize = 10_000;
/// Most bytes `$name` substitution may add over a whole parse: `<default>` values are
/// themselves substituted, so a few lines can otherwise ask for terabytes.
const MAX_SUBSTITUTED_BYTES: usize = 1 << 28;
/// Deepest element nesting accepted: parsing recurses per level, and 100k levels would
/// overflow the stack (an abort). Real scenes nest fewer than ten.
const MAX_NESTING: usize = 256;

/// Parses the scene file at `path`.
pub fn parse_file(path: &Path, opts: &ParseOptions, diag: &Diagnostics) -> Result<Plugin> {
    let text = crate::files::read_to_string(path)?;
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    parse_str(&text, &abs, opts, diag)
}

/// Parses `xml` as if it were the file `base` (used in messages and to resolve relative paths).
pub fn parse_str(
    xml: &str,
    base: &Path,
    opts: &ParseOptions,
    diag: &Diagnostics,
) -> Result<Plugin> {
    let mut parser = Parser::new(opts, diag);
    parser.include_stack.push(canonical(base));
    let scene = parser.parse_root(xml, base)?;
    for p in parser.params.iter().filter(|p| p.from_cli && !p.used) {
        parser.warn(
            &scene.loc,
            format!("-D {}={} is never used", &p.key[1..], p.value),
        )?;
    }
    Ok(scene)
}

/// A `$name` substitution: `key` includes the dollar.
struct Param {
    key: String,
    value: String,
    used: bool,
    from_cli: bool,
}

struct Parser<'a> {
    opts: &'a ParseOptions,
    diag: &'a Diagnostics,
    /// Sorted by key length, longest first, so `$spp2` is replaced before `$spp`.
    params: Vec<Param>,
    ids: HashMap<String, (Rc<Plugin>, Location)>,
    /// `<path>` folders, most recent first.
    resource_dirs: Vec<PathBuf>,
    include_stack: Vec<PathBuf>,
    /// `<include>`s read so far, and bytes added by `$name` substitution so far.
    includes_read: usize,
    substituted_bytes: usize,
    /// Elements being parsed, outermost first (across includes).
    depth: usize,
}

/// One XML file being read.
struct Source<'d, 'i> {
    file: Arc<PathBuf>,
    dir: PathBuf,
    doc: &'d roxmltree::Document<'i>,
    upgrade: bool,
    /// Byte offset of each line's start. `Document::text_pos_at` scans from the top of the
    /// file on every call, which made loading quadratic (minutes for 100k emitters).
    line_starts: Vec<usize>,
}

/// True when `p` or anything below it is a `<ref>` placeholder.
fn contains_ref(p: &Plugin) -> bool {
    p.children
        .iter()
        .any(|c| c.plugin.tag == REF_TAG || contains_ref(&c.plugin))
}

fn line_starts(text: &str) -> Vec<usize> {
    std::iter::once(0)
        .chain(text.match_indices('\n').map(|(i, _)| i + 1))
        .collect()
}

impl Source<'_, '_> {
    fn loc(&self, pos: usize) -> Location {
        let line = self.line_starts.partition_point(|&s| s <= pos).max(1);
        let start = self.line_starts[line - 1];
        let text = self.doc.input_text();
        let col = text
            .get(start..pos.min(text.len()))
            .map_or(1, |t| t.chars().count() + 1);
        Location::new(self.file.clone(), line as u32, col as u32)
    }
}

/// An element with its attributes after substitution and upgrade.
struct Elem {
    tag: String,
    attrs: Vec<(String, String)>,
    loc: Location,
}

impl Elem {
    fn get(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    fn describe(&self) -> String {
        match self.get("name").or(self.get("id")) {
            Some(n) if self.get("name").is_some() => format!("<{} name=\"{n}\">", self.tag),
            Some(n) => format!("<{} id=\"{n}\">", self.tag),
            None => format!("<{}>", self.tag),
        }
    }

    fn err(&self, msg: impl std::fmt::Display) -> Error {
        Error::scene(&self.loc, format!("{}: {msg}", self.describe()))
    }

    /// Only `allowed` attributes may appear, and all of `required` must.
    fn check(&self, allowed: &[&str], required: &[&str]) -> Result<()> {
        if let Some((k, _)) = self
            .attrs
            .iter()
            .find(|(k, _)| !allowed.contains(&k.as_str()))
        {
            return Err(self.err(format!(
                "unexpected attribute \"{k}\" (allowed: {})",
                allowed.join(", ")
            )));
        }
        if let Some(r) = required.iter().find(|r| self.get(r).is_none()) {
            return Err(self.err(format!("missing attribute \"{r}\"")));
        }
        Ok(())
    }

    fn req(&self, key: &str) -> Result<&str> {
        self.get(key)
            .ok_or_else(|| self.err(format!("missing attribute \"{key}\"")))
    }

    /// A finite floating-point number; NaN and infinities are rejected.
    fn num(&self, s: &str) -> Result<f64> {
        let t = s.trim();
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(self.err(format!("non-finite number \"{t}\" (NaN or infinity)"))),
            Err(_) => Err(self.err(format!("could not parse number \"{t}\""))),
        }
    }

    fn nums(&self, s: &str) -> Result<Vec<f64>> {
        tokens(s).map(|t| self.num(t)).collect()
    }

    /// A vector from `value` (1 or 3 numbers) or `x`/`y`/`z` (each defaulting to `default`).
    fn xyz(&self, default: f64) -> Result<DVec3> {
        if let Some(v) = self.get("value") {
            if ["x", "y", "z"].iter().any(|k| self.get(k).is_some()) {
                return Err(self.err("cannot mix \"value\" with \"x\"/\"y\"/\"z\""));
            }
            return match self.nums(v)?.as_slice() {
                [a] => Ok(DVec3::splat(*a)),
                [a, b, c] => Ok(DVec3::new(*a, *b, *c)),
                n => Err(self.err(format!("\"value\" needs 1 or 3 numbers, found {}", n.len()))),
            };
        }
        let mut out = [default; 3];
        for (i, k) in ["x", "y", "z"].iter().enumerate() {
            if let Some(s) = self.get(k) {
                out[i] = self.num(s)?;
            }
        }
        Ok(DVec3::from_array(out))
    }

    /// Three numbers in one attribute (`origin="0, 0, 1"`).
    fn vec3_attr(&self, key: &str) -> Result<DVec3> {
        match self.nums(self.req(key)?)?.as_slice() {
            [a, b, c] => Ok(DVec3::new(*a, *b, *c)),
            n => Err(self.err(format!("\"{key}\" needs 3 numbers, found {}", n.len()))),
        }
    }
}

/// Mitsuba's tokenizer: numbers are separated by commas and/or whitespace.
fn tokens(s: &str) -> impl Iterator<Item = &str> {
    s.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
}

fn canonical(p: &Path) -> PathBuf {
    p.canonicalize().unwrap_or_else(|_| p.to_path_buf())
}

fn xml_error(file: &Arc<PathBuf>, e: &roxmltree::Error) -> Error {
    let p = e.pos();
    Error::scene(
        &Location::new(file.clone(), p.row, p.col),
        format!("XML syntax error: {e}"),
    )
}

const OBJECT_TAGS: &[&str] = &[
    "shape",
    "bsdf",
    "emitter",
    "texture",
    "sensor",
    "film",
    "rfilter",
    "sampler",
    "integrator",
    "medium",
    "phase",
    "volume",
];

impl<'a> Parser<'a> {
    fn new(opts: &'a ParseOptions, diag: &'a Diagnostics) -> Self {
        let mut p = Parser {
            opts,
            diag,
            params: Vec::new(),
            ids: HashMap::new(),
            resource_dirs: Vec::new(),
            include_stack: Vec::new(),
            includes_read: 0,
            substituted_bytes: 0,
            depth: 0,
        };
        for (k, v) in &opts.defines {
            p.add_param(k, v, true);
        }
        p
    }

    fn warn(&self, loc: &Location, msg: impl std::fmt::Display) -> Result<()> {
        if self.opts.strict && !self.diag.strict {
            return Err(Error::Strict(format!("{loc}: {msg}")));
        }
        self.diag.warn_at(loc, msg)
    }

    /// Adds a parameter unless one of that name exists (`-D` beats `<default>`, first wins).
    fn add_param(&mut self, name: &str, value: &str, from_cli: bool) {
        let key = format!("${name}");
        if self.params.iter().any(|p| p.key == key) {
            return;
        }
        let at = self
            .params
            .iter()
            .position(|p| p.key.len() < key.len())
            .unwrap_or(self.params.len());
        self.params.insert(
            at,
            Param {
                key,
                value: value.to_string(),
                used: false,
                from_cli,
            },
        );
    }

    fn substitute(&mut self, value: &str, loc: &Location, tag: &str, attr: &str) -> Result<String> {
        let mut s = value.to_string();
        for p in &mut self.params {
            if !s.contains(p.key.as_str()) {
                continue;
            }
            // One pass per parameter into a new string: replacing in place shifted the tail
            // each time, quadratic for an attribute holding many references.
            let mut out = String::with_capacity(s.len());
            let mut last = 0;
            for (at, _) in s.match_indices(p.key.as_str()) {
                if at > 0 && s.as_bytes()[at - 1] == b'\\' {
                    continue;
                }
                self.substituted_bytes += p.value.len();
                if self.substituted_bytes > MAX_SUBSTITUTED_BYTES {
                    return Err(Error::scene(
                        loc,
                        format!(
                            "<{tag}>: substituting parameters in attribute {attr} makes \
                             the scene larger than {} MiB",
                            MAX_SUBSTITUTED_BYTES >> 20
                        ),
                    ));
                }
                out.push_str(&s[last..at]);
                out.push_str(&p.value);
                last = at + p.key.len();
                p.used = true;
            }
            out.push_str(&s[last..]);
            s = out;
        }
        let bytes = s.as_bytes();
        for (i, &b) in bytes.iter().enumerate() {
            if b == b'$' && (i == 0 || bytes[i - 1] != b'\\') {
                let name: String = s[i + 1..]
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                return Err(Error::scene(
                    loc,
                    format!(
                        "<{tag}>: attribute {attr}=\"{value}\" uses undefined parameter ${name} \
                         (define it with <default name=\"{name}\" value=\"..\"/> or -D {name}=..)"
                    ),
                ));
            }
        }
        Ok(s.replace("\\$", "$"))
    }

    fn read_elem(&mut self, src: &Source, node: roxmltree::Node) -> Result<Elem> {
        let loc = src.loc(node.range().start);
        let mut tag = node.tag_name().name().to_string();
        if src.upgrade && tag == "lookAt" {
            tag = "lookat".into();
        }
        let mut attrs = Vec::new();
        for a in node.attributes() {
            let name = a.name().to_string();
            let mut v = if a.value().contains('$') {
                self.substitute(a.value(), &loc, &tag, &name)?
            } else {
                a.value().to_string()
            };
            if src.upgrade {
                if name == "name" && tag != "default" {
                    v = upgrade::camel_to_snake(&v);
                } else if name == "id" {
                    v = upgrade::upgrade_id(&v);
                }
            }
            attrs.push((name, v));
        }
        Ok(Elem { tag, attrs, loc })
    }

    /// The folder a relative path is resolved against, in Mitsuba's order.
    fn resolve(&self, dir: &Path, rel: &str) -> PathBuf {
        let p = Path::new(rel);
        if p.is_absolute() {
            return p.to_path_buf();
        }
        let first = dir.join(p);
        if first.exists() {
            return first;
        }
        self.resource_dirs
            .iter()
            .chain(self.opts.search_paths.iter())
            .map(|d| d.join(p))
            .find(|c| c.exists())
            .unwrap_or(first)
    }

    fn parse_root(&mut self, xml: &str, base: &Path) -> Result<Plugin> {
        // Mitsuba's file resolver holds the main scene's folder, so a file that an included
        // fragment names relative to the scene (cbox's `fragments/shapes.xml` naming
        // `meshes/..`) resolves too, after the fragment's own folder.
        if let Some(dir) = base.parent() {
            self.resource_dirs.push(dir.to_path_buf());
        }
        let file = Arc::new(base.to_path_buf());
        let doc = parse_xml(xml, &file)?;
        let root = doc.root_element();
        let loc = {
            let p = doc.text_pos_at(root.range().start);
            Location::new(file.clone(), p.row, p.col)
        };
        if root.tag_name().name() != "scene" {
            return Err(Error::scene(
                &loc,
                format!(
                    "the root element must be <scene>, found <{}>",
                    root.tag_name().name()
                ),
            ));
        }
        let (version_str, version) = match root.attribute("version") {
            Some(v) => (v.trim().to_string(), self.version(v, &loc)?),
            None => {
                self.warn(
                    &loc,
                    "<scene> has no version attribute (Mitsuba requires one); assuming 3.0.0",
                )?;
                ("3.0.0".to_string(), Version::CURRENT)
            }
        };
        let src = Source {
            dir: dir_of(base),
            file,
            doc: &doc,
            upgrade: version.needs_upgrade(),
            line_starts: line_starts(xml),
        };
        let e = self.read_elem(&src, root)?;
        e.check(&["version"], &[])?;
        let mut scene = Plugin::new("scene", "", e.loc.clone());
        scene.props.push(Property {
            name: "version".into(),
            value: Value::String(version_str),
            loc: e.loc.clone(),
            used: Cell::new(true),
        });
        self.parse_children(&src, root, &mut scene)?;
        let mut memo = HashMap::new();
        let mut visiting = Vec::new();
        self.resolve_refs(&scene, &mut memo, &mut visiting)
    }

    /// Rebuilds `p` with every `<ref>` placeholder replaced by the plugin it names. Plugins
    /// shared through ids stay shared: `memo` maps each draft `Rc` to its resolved one.
    fn resolve_refs(
        &self,
        p: &Plugin,
        memo: &mut HashMap<*const Plugin, Rc<Plugin>>,
        visiting: &mut Vec<*const Plugin>,
    ) -> Result<Plugin> {
        let mut out = Plugin {
            tag: p.tag.clone(),
            kind: p.kind.clone(),
            id: p.id.clone(),
            loc: p.loc.clone(),
            props: p.props.clone(),
            children: Vec::with_capacity(p.children.len()),
        };
        for c in &p.children {
            let target = if c.plugin.tag == REF_TAG {
                let id = c.plugin.id.as_deref().unwrap_or("");
                match self.ids.get(id) {
                    Some((t, _)) => t.clone(),
                    None => {
                        return Err(Error::scene(
                            &c.plugin.loc,
                            format!(
                            "<ref id=\"{id}\">: unknown id \"{id}\" (no element has id=\"{id}\")"
                        ),
                        ))
                    }
                }
            } else {
                c.plugin.clone()
            };
            let key = Rc::as_ptr(&target);
            let resolved = match memo.get(&key) {
                Some(r) => r.clone(),
                None => {
                    if visiting.contains(&key) {
                        return Err(Error::scene(
                            &c.plugin.loc,
                            format!("{}: reference cycle", target.describe()),
                        ));
                    }
                    // Nothing to resolve below: share the draft instead of copying it (a
                    // scene with a million emitters would otherwise hold two plugin trees).
                    let r = if contains_ref(&target) {
                        visiting.push(key);
                        let r = Rc::new(self.resolve_refs(&target, memo, visiting)?);
                        visiting.pop();
                        r
                    } else {
                        target.clone()
                    };
                    // Only plugins with an id can be reached twice.
                    if target.id.is_some() {
                        memo.insert(key, r.clone());
                    }
                    r
                }
            };
            out.children.push(Child {
                name: c.name.clone(),
                plugin: resolved,
            });
        }
        Ok(out)
    }

    fn version(&self, v: &str, loc: &Location) -> Result<Version> {
        Version::parse(v).ok_or_else(|| {
            Error::scene(
                loc,
                format!("<scene>: could not parse version \"{v}\" (expected e.g. \"3.0.0\")"),
            )
        })
    }

    fn parse_children(
        &mut self,
        src: &Source,
        node: roxmltree::Node,
        parent: &mut Plugin,
    ) -> Result<()> {
        for ch in node.children() {
            if ch.is_element() {
                self.parse_element(src, ch, parent)?;
            } else if ch.is_text() && ch.text().is_some_and(|t| !t.trim().is_empty()) {
                return Err(Error::scene(
                    &src.loc(text_start(ch)),
                    format!(
                        "unexpected text \"{}\" inside <{}>",
                        ch.text().unwrap_or("").trim(),
                        node.tag_name().name()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Property elements hold no elements (only `<transform>` has children).
    fn no_children(&self, src: &Source, node: roxmltree::Node, e: &Elem) -> Result<()> {
        match node
            .children()
            .find(|c| c.is_element() || (c.is_text() && !c.text().unwrap_or("").trim().is_empty()))
        {
            Some(c) => Err(Error::scene(
                &src.loc(c.range().start),
                format!("{}: a property element cannot have content", e.describe()),
            )),
            None => Ok(()),
        }
    }

    fn push_prop(&self, parent: &mut Plugin, e: &Elem, value: Value) -> Result<()> {
        let name = e.req("name")?;
        if name.is_empty() {
            return Err(e.err("\"name\" must not be empty"));
        }
        parent.props.push(Property {
            name: name.to_string(),
            value,
            loc: e.loc.clone(),
            used: Cell::new(false),
        });
        Ok(())
    }

    fn parse_element(
        &mut self,
        src: &Source,
        node: roxmltree::Node,
        parent: &mut Plugin,
    ) -> Result<()> {
        if self.depth >= MAX_NESTING {
            return Err(Error::scene(
                &src.loc(node.range().start),
                format!("elements nested deeper than {MAX_NESTING} levels"),
            ));
        }
        self.depth += 1;
        let r = self.parse_element_nested(src, node, parent);
        self.depth -= 1;
        r
    }

    fn parse_element_nested(
        &mut self,
        src: &Source,
        node: roxmltree::Node,
        parent: &mut Plugin,
    ) -> Result<()> {
        let e = self.read_elem(src, node)?;
        let tag = e.tag.clone();
        let is_object =
            OBJECT_TAGS.contains(&tag.as_str()) || (tag == "spectrum" && e.get("type").is_some());
        if is_object {
            return self.object(src, node, e, parent);
        }
        match tag.as_str() {
            "float" => {
                self.no_children(src, node, &e)?;
                e.check(&["name", "value"], &["name", "value"])?;
                let v = e.num(e.req("value")?)?;
                self.push_prop(parent, &e, Value::Float(v))
            }
            "integer" => {
                self.no_children(src, node, &e)?;
                e.check(&["name", "value"], &["name", "value"])?;
                let s = e.req("value")?.trim();
                let v = s
                    .parse::<i64>()
                    .map_err(|_| e.err(format!("could not parse integer \"{s}\"")))?;
                self.push_prop(parent, &e, Value::Integer(v))
            }
            "boolean" => {
                self.no_children(src, node, &e)?;
                e.check(&["name", "value"], &["name", "value"])?;
                let s = e.req("value")?.trim();
                let v = match s.to_ascii_lowercase().as_str() {
                    "true" => true,
                    "false" => false,
                    _ => {
                        return Err(e.err(format!(
                            "could not parse boolean \"{s}\" (must be \"true\" or \"false\")"
                        )))
                    }
                };
                self.push_prop(parent, &e, Value::Boolean(v))
            }
            "string" => {
                self.no_children(src, node, &e)?;
                e.check(&["name", "value"], &["name", "value"])?;
                let mut v = e.req("value")?.to_string();
                if e.get("name") == Some("filename") {
                    v = self.resolve(&src.dir, &v).to_string_lossy().into_owned();
                }
                self.push_prop(parent, &e, Value::String(v))
            }
            "rgb" | "srgb" => {
                self.no_children(src, node, &e)?;
                e.check(&["name", "value"], &["name", "value"])?;
                let rgb = parse_rgb(&e, tag == "srgb")?;
                self.push_prop(parent, &e, Value::Rgb(rgb))
            }
            "spectrum" => {
                self.no_children(src, node, &e)?;
                let rgb = self.spectrum(src, &e, parent)?;
                self.push_prop(parent, &e, Value::Rgb(rgb))
            }
            "blackbody" => {
                self.no_children(src, node, &e)?;
                e.check(&["name", "temperature", "scale"], &["name", "temperature"])?;
                let t = e.req("temperature")?.trim();
                let t = e.num(t.strip_suffix(['K', 'k']).unwrap_or(t))?;
                if t <= 0.0 {
                    return Err(e.err("temperature must be positive (in kelvin)"));
                }
                let scale = e.get("scale").map(|s| e.num(s)).transpose()?.unwrap_or(1.0);
                let usage = SpectrumUse::for_property(&parent.tag, e.req("name")?);
                let c = spectrum::blackbody_to_srgb(t, usage);
                if c.clamped {
                    self.warn(
                        &e.loc,
                        format!("{}: clamped out-of-gamut colour", e.describe()),
                    )?;
                }
                let rgb = rgb_of(c.rgb.map(|v| v * scale));
                self.push_prop(parent, &e, Value::Rgb(rgb))
            }
            "point" | "vector" => {
                self.no_children(src, node, &e)?;
                e.check(&["name", "value", "x", "y", "z"], &["name"])?;
                let v = e.xyz(0.0)?.as_vec3();
                self.push_prop(parent, &e, Value::Vector(v))
            }
            "transform" => {
                e.check(&["name"], &["name"])?;
                let t = self.transform(src, node, &e)?;
                self.push_prop(parent, &e, Value::Transform(t))
            }
            "animation" => {
                e.check(&["name"], &["name"])?;
                let a = self.animation(src, node, &e)?;
                self.push_prop(parent, &e, Value::Animation(a))
            }
            "ref" => {
                self.no_children(src, node, &e)?;
                e.check(&["id", "name"], &["id"])?;
                // Mitsuba resolves references once the whole file is read, so a <ref> may
                // name an element further down (or in a later <include>): keep a placeholder.
                let mut placeholder = Plugin::new(REF_TAG, "", e.loc.clone());
                placeholder.id = Some(e.req("id")?.to_string());
                parent.children.push(Child {
                    name: e.get("name").map(str::to_string),
                    plugin: Rc::new(placeholder),
                });
                Ok(())
            }
            "alias" => {
                self.no_children(src, node, &e)?;
                e.check(&["id", "as"], &["id", "as"])?;
                let (id, alias) = (e.req("id")?, e.req("as")?);
                let Some((plugin, _)) = self.ids.get(id) else {
                    return Err(e.err(format!("unknown id \"{id}\"")));
                };
                let plugin = plugin.clone();
                if let Some((_, prev)) = self.ids.get(alias) {
                    return Err(e.err(format!("duplicate id \"{alias}\" (first used at {prev})")));
                }
                self.ids.insert(alias.to_string(), (plugin, e.loc.clone()));
                Ok(())
            }
            "default" => {
                self.no_children(src, node, &e)?;
                e.check(&["name", "value"], &["name", "value"])?;
                let name = e.req("name")?;
                if name.is_empty() {
                    return Err(e.err("\"name\" must not be empty"));
                }
                self.add_param(name, e.req("value")?, false);
                Ok(())
            }
            "path" => {
                self.no_children(src, node, &e)?;
                e.check(&["value"], &["value"])?;
                if parent.tag != "scene" {
                    return Err(e.err("<path> can only appear directly inside <scene>"));
                }
                let v = e.req("value")?;
                let dir = self.resolve(&src.dir, v);
                if !dir.is_dir() {
                    return Err(e.err(format!("folder \"{}\" not found", dir.display())));
                }
                self.resource_dirs.insert(0, dir);
                Ok(())
            }
            "include" => {
                self.no_children(src, node, &e)?;
                e.check(&["filename", "name"], &["filename"])?;
                self.include(src, &e, parent)
            }
            "translate" | "rotate" | "scale" | "matrix" | "lookat" => {
                Err(e.err("transform operations can only appear inside <transform>"))
            }
            "scene" => Err(e.err("<scene> can only be the root element")),
            _ => Err(e.err("unknown element")),
        }
    }

    fn object(
        &mut self,
        src: &Source,
        node: roxmltree::Node,
        e: Elem,
        parent: &mut Plugin,
    ) -> Result<()> {
        // The root of an included file may carry its own version.
        let is_doc_root = node.parent().is_some_and(|p| p.is_root());
        if is_doc_root {
            e.check(&["type", "id", "name", "version"], &["type"])?;
        } else {
            e.check(&["type", "id", "name"], &["type"])?;
        }
        let mut plugin = Plugin::new(&e.tag, e.req("type")?, e.loc.clone());
        plugin.id = e.get("id").map(str::to_string);
        self.parse_children(src, node, &mut plugin)?;
        if src.upgrade {
            upgrade_plugin(&mut plugin);
        }
        let plugin = Rc::new(plugin);
        if let Some(id) = &plugin.id {
            if let Some((_, prev)) = self.ids.get(id) {
                return Err(e.err(format!("duplicate id \"{id}\" (first used at {prev})")));
            }
            self.ids.insert(id.clone(), (plugin.clone(), e.loc.clone()));
        }
        parent.children.push(Child {
            name: e.get("name").map(str::to_string),
            plugin,
        });
        Ok(())
    }

    fn spectrum(&mut self, src: &Source, e: &Elem, parent: &Plugin) -> Result<Rgb> {
        e.check(&["name", "value", "filename"], &["name"])?;
        let usage = SpectrumUse::for_property(&parent.tag, e.req("name")?);
        let (wl, vals) = match (e.get("value"), e.get("filename")) {
            (Some(v), None) => {
                let toks: Vec<&str> = tokens(v).collect();
                if toks.len() == 1 && !toks[0].contains(':') {
                    let c = e.num(toks[0])?;
                    return Ok(rgb_of(spectrum::constant_to_srgb(c, usage)));
                }
                let mut wl = Vec::new();
                let mut vals = Vec::new();
                for t in toks {
                    let Some((a, b)) = t.split_once(':') else {
                        return Err(
                            e.err(format!("expected wavelength:value pairs, found \"{t}\""))
                        );
                    };
                    wl.push(e.num(a)?);
                    vals.push(e.num(b)?);
                }
                (wl, vals)
            }
            (None, Some(f)) => {
                let path = self.resolve(&src.dir, f);
                spectrum::read_spd(&path).map_err(|err| e.err(err))?
            }
            _ => return Err(e.err("needs exactly one of \"value\" or \"filename\"")),
        };
        if wl.len() < 2 {
            return Err(e.err("a sampled spectrum needs at least two wavelength:value pairs"));
        }
        if wl.windows(2).any(|w| w[1] <= w[0]) {
            return Err(e.err("wavelengths must be strictly increasing"));
        }
        let c = spectrum::spectrum_list_to_srgb(&wl, &vals, usage);
        if c.clamped {
            self.warn(
                &e.loc,
                format!(
                    "{}: clamped out-of-gamut colour to {:?}",
                    e.describe(),
                    c.rgb
                ),
            )?;
        }
        Ok(rgb_of(c.rgb))
    }

    fn transform(&mut self, src: &Source, node: roxmltree::Node, e: &Elem) -> Result<Transform> {
        let mut m = DMat4::IDENTITY;
        for ch in element_children(src, node, e)? {
            let op = self.read_elem(src, ch)?;
            self.no_children(src, ch, &op)?;
            // Each later element applies after the earlier ones: it multiplies on the left.
            m = transform_op(&op)? * m;
        }
        let f = m.as_mat4();
        if !f.is_finite() {
            return Err(e.err("transform has non-finite entries"));
        }
        Ok(Transform::new(f))
    }

    /// Mitsuba 0.6's `<animation name=..>`: `<transform time="t">` keyframes, times
    /// strictly increasing.
    fn animation(
        &mut self,
        src: &Source,
        node: roxmltree::Node,
        e: &Elem,
    ) -> Result<AnimatedTransform> {
        let mut keys = Vec::new();
        for ch in element_children(src, node, e)? {
            let k = self.read_elem(src, ch)?;
            if k.tag != "transform" {
                return Err(
                    k.err("only <transform time=\"..\"> keyframes may appear inside <animation>")
                );
            }
            k.check(&["time"], &["time"])?;
            let time = k.num(k.req("time")?)?;
            if let Some(&(prev, _)) = keys.last() {
                if !(time > prev) {
                    return Err(k.err(format!(
                        "keyframe times must increase: {time} follows {prev}"
                    )));
                }
            }
            let t = self.transform(src, ch, &k)?;
            // Checked one by one so that a singular key is reported at its own line.
            AnimatedTransform::new(&[(time, t)]).map_err(|m| k.err(m))?;
            keys.push((time, t));
        }
        if keys.is_empty() {
            return Err(e.err("an animation needs at least one <transform time=\"..\"> keyframe"));
        }
        AnimatedTransform::new(&keys).map_err(|m| e.err(m))
    }

    fn include(&mut self, src: &Source, e: &Elem, parent: &mut Plugin) -> Result<()> {
        let rel = e.req("filename")?;
        let path = self.resolve(&src.dir, rel);
        if !path.is_file() {
            return Err(e.err(format!("included file \"{}\" not found", path.display())));
        }
        if self.include_stack.len() > MAX_INCLUDE_DEPTH {
            return Err(e.err(format!(
                "includes nested deeper than {MAX_INCLUDE_DEPTH} levels"
            )));
        }
        self.includes_read += 1;
        if self.includes_read > MAX_INCLUDES {
            return Err(e.err(format!("more than {MAX_INCLUDES} <include>s in all")));
        }
        let canon = canonical(&path);
        if self.include_stack.contains(&canon) {
            let chain: Vec<String> = self
                .include_stack
                .iter()
                .chain(std::iter::once(&canon))
                .map(|p| p.display().to_string())
                .collect();
            return Err(e.err(format!("include cycle: {}", chain.join(" → "))));
        }
        let text = crate::files::read_to_string(&path).map_err(|err| e.err(err))?;
        let file = Arc::new(path.clone());
        let doc = parse_xml(&text, &file)?;
        let root = doc.root_element();
        let loc = {
            let p = doc.text_pos_at(root.range().start);
            Location::new(file.clone(), p.row, p.col)
        };
        let version = match root.attribute("version") {
            Some(v) => self.version(v, &loc)?,
            None => Version::CURRENT,
        };
        let inc = Source {
            dir: dir_of(&path),
            file,
            doc: &doc,
            upgrade: version.needs_upgrade(),
            line_starts: line_starts(&text),
        };
        self.include_stack.push(canon);
        let r = if root.tag_name().name() == "scene" {
            // An included scene's contents merge into the including element.
            self.read_elem(&inc, root)
                .and_then(|re| re.check(&["version"], &[]))
                .and_then(|_| self.parse_children(&inc, root, parent))
        } else {
            self.parse_element(&inc, root, parent)
        };
        self.include_stack.pop();
        r
    }
}

/// Where the first non-blank character of a text node is.
/// The element children of `node` (`<transform>`, `<animation>`), which may hold no text.
fn element_children<'d, 'i>(
    src: &Source,
    node: roxmltree::Node<'d, 'i>,
    e: &Elem,
) -> Result<Vec<roxmltree::Node<'d, 'i>>> {
    let mut out = Vec::new();
    for ch in node.children() {
        if ch.is_text() && ch.text().is_some_and(|t| !t.trim().is_empty()) {
            return Err(Error::scene(
                &src.loc(ch.range().start),
                format!("{}: unexpected text", e.describe()),
            ));
        }
        if ch.is_element() {
            out.push(ch);
        }
    }
    Ok(out)
}

fn text_start(n: roxmltree::Node) -> usize {
    let t = n.text().unwrap_or("");
    n.range().start + (t.len() - t.trim_start().len())
}

/// An upper bound on the element nesting of `xml`, from its tags alone (quoted attribute
/// values, comments, CDATA and processing instructions skipped; tags inside DTD entity values
/// counted too). roxmltree recurses once per level and has no limit of its own, so a file of
/// 100k nested elements would overflow the stack.
fn nesting_depth(xml: &str) -> usize {
    let b = xml.as_bytes();
    let skip_past = |from: usize, pat: &[u8]| {
        b[from.min(b.len())..]
            .windows(pat.len())
            .position(|w| w == pat)
            .map_or(b.len(), |p| from + p + pat.len())
    };
    let (mut i, mut depth, mut max) = (0, 0usize, 0usize);
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        if rest.starts_with(b"<!--") {
            i = skip_past(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_past(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_past(i + 2, b"?>");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i += 2;
        } else if rest.starts_with(b"<!") {
            i += 2;
        } else {
            // A start tag: find its end, skipping quoted attribute values.
            i += 1;
            let mut quote = None;
            while i < b.len() {
                match (quote, b[i]) {
                    (Some(q), c) if c == q => quote = None,
                    (None, c @ (b'"' | b'\'')) => quote = Some(c),
                    (None, b'>') => break,
                    _ => {}
                }
                i += 1;
            }
            if !(i < b.len() && b[i - 1] == b'/') {
                depth += 1;
                max = max.max(depth);
            }
            i += 1;
        }
    }
    max
}

fn parse_xml<'i>(xml: &'i str, file: &Arc<PathBuf>) -> Result<roxmltree::Document<'i>> {
    if nesting_depth(xml) > MAX_NESTING {
        return Err(Error::format(
            file,
            format!("elements nested deeper than {MAX_NESTING} levels"),
        ));
    }
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    roxmltree::Document::parse_with_options(xml, opts).map_err(|e| xml_error(file, &e))
}

fn dir_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

fn rgb_of(c: [f64; 3]) -> Rgb {
    Rgb::new(c[0] as f32, c[1] as f32, c[2] as f32)
}

/// `value="0.5"`, `"0.1, 0.2, 0.3"`, `"0.1 0.2 0.3"` or `"#ff8800"`. Hex colours are
/// display-encoded sRGB, as in Mitsuba 0.6's `<srgb>`, and are decoded to linear; `srgb`
/// decodes numeric values too.
fn parse_rgb(e: &Elem, encoded: bool) -> Result<Rgb> {
    let v = e.req("value")?.trim();
    if let Some(hex) = v.strip_prefix('#') {
        if hex.len() != 6 || !hex.chars().all(|c| c.is_ascii_hexdigit()) {
            return Err(e.err(format!("bad hexadecimal colour \"{v}\" (expected #rrggbb)")));
        }
        let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).unwrap_or(0) as f64 / 255.0;
        return Ok(rgb_of(
            [byte(0), byte(2), byte(4)].map(spectrum::srgb_to_linear),
        ));
    }
    let c = match e.nums(v)?.as_slice() {
        [a] => [*a; 3],
        [a, b, c] => [*a, *b, *c],
        n => {
            return Err(e.err(format!(
                "needs 1 or 3 numbers, found {} in \"{v}\"",
                n.len()
            )))
        }
    };
    Ok(rgb_of(if encoded {
        c.map(spectrum::srgb_to_linear)
    } else {
        c
    }))
}

fn transform_op(op: &Elem) -> Result<DMat4> {
    match op.tag.as_str() {
        "translate" => {
            op.check(&["x", "y", "z", "value"], &[])?;
            Ok(xf::translate(op.xyz(0.0)?))
        }
        "scale" => {
            op.check(&["x", "y", "z", "value"], &[])?;
            Ok(xf::scale(op.xyz(1.0)?))
        }
        "rotate" => {
            op.check(&["x", "y", "z", "value", "angle"], &["angle"])?;
            let angle = op.num(op.req("angle")?)?;
            xf::rotate(op.xyz(0.0)?, angle).ok_or_else(|| op.err("rotation axis cannot be zero"))
        }
        "matrix" => {
            op.check(&["value"], &["value"])?;
            let v = op.nums(op.req("value")?)?;
            if let Ok(a) = <[f64; 16]>::try_from(v.as_slice()) {
                Ok(xf::from_rows4(&a))
            } else if let Ok(a) = <[f64; 9]>::try_from(v.as_slice()) {
                Ok(xf::from_rows3(&a))
            } else {
                Err(op.err(format!("needs 16 or 9 values, found {}", v.len())))
            }
        }
        "lookat" => {
            op.check(&["origin", "target", "up"], &["origin", "target"])?;
            let origin = op.vec3_attr("origin")?;
            let target = op.vec3_attr("target")?;
            let up = match op.get("up") {
                Some(_) => op.vec3_attr("up")?,
                None => DVec3::ZERO,
            };
            xf::look_at(origin, target, up).ok_or_else(|| {
                op.err("degenerate lookat (origin equals target, or up is parallel to the view)")
            })
        }
        _ => Err(op
            .err("only translate, rotate, scale, matrix and lookat may appear inside <transform>")),
    }
}

/// The parts of Mitsuba's version upgrade that need a whole element (names were already
/// renamed attribute by attribute).
fn upgrade_plugin(p: &mut Plugin) {
    if p.tag == "bsdf" && p.kind == "diffuse" {
        for prop in &mut p.props {
            if prop.name == "diffuse_reflectance" {
                prop.name = "reflectance".into();
            }
        }
        for c in &mut p.children {
            if c.name.as_deref() == Some("diffuse_reflectance") {
                c.name = Some("reflectance".into());
            }
        }
    }
    let mut offset = [0.0f64; 2];
    let mut scale = [1.0f64; 2];
    let mut loc = None;
    p.props.retain(|prop| {
        let slot = match prop.name.as_str() {
            "uoffset" => &mut offset[0],
            "voffset" => &mut offset[1],
            "uscale" => &mut scale[0],
            "vscale" => &mut scale[1],
            _ => return true,
        };
        match prop.value {
            Value::Float(v) => {
                *slot = v;
                loc.get_or_insert_with(|| prop.loc.clone());
                false
            }
            _ => true,
        }
    });
    if let Some(loc) = loc {
        let m = xf::scale(DVec3::new(scale[0], scale[1], 1.0))
            * xf::translate(DVec3::new(offset[0], offset[1], 0.0));
        p.props.push(Property {
            name: "to_uv".into(),
            value: Value::Transform(Transform::new(m.as_mat4())),
            loc,
            used: Cell::new(false),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Mat4, Vec3};

    fn diag() -> Diagnostics {
        let mut d = Diagnostics::new(false);
        d.quiet = true;
        d
    }

    fn parse(xml: &str) -> Result<Plugin> {
        parse_str(
            xml,
            Path::new("/tmp/test.xml"),
            &ParseOptions::default(),
            &diag(),
        )
    }

    fn ok(xml: &str) -> Plugin {
        parse(xml).unwrap_or_else(|e| panic!("{e}"))
    }

    /// The error message, checked to name the pretend file and the given line.
    fn err_at(xml: &str, line: u32) -> String {
        let e = parse(xml).expect_err("should fail").to_string();
        assert!(e.contains(&format!("test.xml:{line}:")), "{e}");
        e
    }

    fn scene(body: &str) -> String {
        format!("<scene version=\"3.0.0\">\n{body}\n</scene>")
    }

    fn first(p: &Plugin) -> &Plugin {
        &p.children[0].plugin
    }

    fn mat_close(a: Mat4, b: Mat4) {
        assert!(a.abs_diff_eq(b, 1e-5), "\n{a}\nvs\n{b}");
    }

    fn tmpdir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("lightcuts-parser-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn plugin_tree_and_version() {
        let s = ok(&scene(
            r#"<shape type="sphere" id="s1">
                 <bsdf type="diffuse" name="mat"><texture type="bitmap" name="reflectance"/></bsdf>
               </shape>"#,
        ));
        assert_eq!(s.tag, "scene");
        assert_eq!(s.kind, "");
        assert_eq!(s.string_opt("version").unwrap(), Some("3.0.0"));
        let shape = first(&s);
        assert_eq!(
            (shape.tag.as_str(), shape.kind.as_str()),
            ("shape", "sphere")
        );
        assert_eq!(shape.id.as_deref(), Some("s1"));
        assert_eq!(shape.loc.line, 2);
        let bsdf = &shape.children[0];
        assert_eq!(bsdf.name.as_deref(), Some("mat"));
        assert_eq!(bsdf.plugin.children[0].name.as_deref(), Some("reflectance"));
        assert!(bsdf.plugin.color_param("reflectance").unwrap().is_some());
        // Every tag Mitsuba knows as an object, including a typed <spectrum>.
        for t in OBJECT_TAGS.iter().chain(["spectrum"].iter()) {
            let s = ok(&scene(&format!("<{t} type=\"x\"/>")));
            assert_eq!(first(&s).tag, *t);
        }
    }

    #[test]
    fn refs_share_the_plugin() {
        let s = ok(&scene(
            r#"<bsdf type="diffuse" id="white"/>
               <shape type="sphere"><ref id="white"/></shape>
               <shape type="cube"><ref name="bsdf" id="white"/></shape>"#,
        ));
        assert_eq!(
            s.children.len(),
            3,
            "the referenced bsdf stays a child of scene"
        );
        let a = &s.children[1].plugin.children[0];
        let b = &s.children[2].plugin.children[0];
        assert!(Rc::ptr_eq(&a.plugin, &s.children[0].plugin));
        assert!(Rc::ptr_eq(&a.plugin, &b.plugin));
        assert_eq!(a.name, None);
        assert_eq!(b.name.as_deref(), Some("bsdf"));
        let e = err_at(
            &scene("<shape type=\"sphere\">\n<ref id=\"nope\"/></shape>"),
            3,
        );
        assert!(e.contains("nope"), "{e}");
        err_at(
            &scene("<bsdf type=\"a\" id=\"x\"/>\n<bsdf type=\"b\" id=\"x\"/>"),
            3,
        );
        // As in Mitsuba, a reference may name an element defined further down.
        let s = ok(&scene(
            r#"<shape type="sphere"><ref id="later"/></shape><emitter type="area" id="later"/>"#,
        ));
        assert!(Rc::ptr_eq(
            &s.children[0].plugin.children[0].plugin,
            &s.children[1].plugin
        ));
        let e = err_at(
            &scene("<bsdf type=\"x\" id=\"a\">\n<ref id=\"b\"/></bsdf><bsdf type=\"y\" id=\"b\"><ref id=\"a\"/></bsdf>"),
            3,
        );
        assert!(e.contains("cycle"), "{e}");
    }

    #[test]
    fn alias() {
        let s = ok(&scene(
            r#"<bsdf type="diffuse" id="a"/><alias id="a" as="b"/>
               <shape type="sphere"><ref id="b"/></shape>"#,
        ));
        assert!(Rc::ptr_eq(
            &s.children[0].plugin,
            &s.children[1].plugin.children[0].plugin
        ));
        err_at(&scene("<alias id=\"zz\" as=\"b\"/>"), 2);
    }

    #[test]
    fn scalar_properties() {
        let s = ok(&scene(
            r#"<integrator type="path">
                 <float name="f" value="-1.5e2"/> <integer name="i" value=" 42 "/>
                 <boolean name="b" value="True"/> <string name="s" value="hello"/>
                 <point name="p" x="1" z="3"/> <vector name="v" value="1, 2 3"/>
                 <point name="q" value="7"/>
               </integrator>"#,
        ));
        let p = first(&s);
        assert_eq!(p.float("f", 0.0).unwrap(), -150.0);
        assert_eq!(p.int("i", 0).unwrap(), 42);
        assert!(p.bool("b", false).unwrap());
        assert_eq!(p.string_opt("s").unwrap(), Some("hello"));
        assert_eq!(p.vector_opt("p").unwrap(), Some(Vec3::new(1.0, 0.0, 3.0)));
        assert_eq!(p.vector_opt("v").unwrap(), Some(Vec3::new(1.0, 2.0, 3.0)));
        assert_eq!(p.vector_opt("q").unwrap(), Some(Vec3::splat(7.0)));
        assert_eq!(p.props[0].loc.line, 3);
    }

    #[test]
    fn rgb_forms() {
        let s = ok(&scene(
            r##"<bsdf type="diffuse">
                 <rgb name="a" value="0.5"/> <rgb name="b" value="0.1, 0.2, 0.3"/>
                 <rgb name="c" value="0.1 0.2 0.3"/> <rgb name="d" value="#ff8000"/>
                 <srgb name="e" value="0.5"/>
               </bsdf>"##,
        ));
        let p = first(&s);
        assert_eq!(p.rgb_opt("a").unwrap(), Some(Rgb::splat(0.5)));
        assert_eq!(p.rgb_opt("b").unwrap(), Some(Rgb::new(0.1, 0.2, 0.3)));
        assert_eq!(p.rgb_opt("c").unwrap(), Some(Rgb::new(0.1, 0.2, 0.3)));
        let d = p.rgb_opt("d").unwrap().unwrap();
        assert_eq!(d.r(), 1.0);
        assert!((d.g() - 0.2158).abs() < 1e-3, "sRGB-decoded 0x80: {d:?}");
        assert_eq!(d.b(), 0.0);
        assert!((p.rgb_opt("e").unwrap().unwrap().r() - 0.214).abs() < 1e-3);
        err_at(
            &scene("<bsdf type=\"x\">\n<rgb name=\"a\" value=\"0.1 0.2\"/></bsdf>"),
            3,
        );
        err_at(
            &scene("<bsdf type=\"x\">\n<rgb name=\"a\" value=\"#12\"/></bsdf>"),
            3,
        );
    }

    #[test]
    fn spectra() {
        let s = ok(&scene(
            r#"<bsdf type="diffuse">
                 <spectrum name="flat" value="0.5"/>
                 <spectrum name="sampled" value="360:0.5, 830:0.5"/>
                 <spectrum name="red" value="400:0, 590:0, 600:1, 610:0, 700:0"/>
                 <spectrum name="eta" value="400:2, 700:2"/>
               </bsdf>
               <emitter type="area"><spectrum name="radiance" value="1"/>
                 <spectrum name="sampled" value="360:1 830:1"/>
                 <blackbody name="bb" temperature="6500K"/></emitter>"#,
        ));
        let b = &s.children[0].plugin;
        assert_eq!(b.rgb_opt("flat").unwrap(), Some(Rgb::splat(0.5)));
        let sampled = b.rgb_opt("sampled").unwrap().unwrap();
        for c in sampled.0 {
            assert!((c - 0.5).abs() < 0.01, "{sampled:?}");
        }
        let red = b.rgb_opt("red").unwrap().unwrap();
        assert!(red.r() > red.g() && red.r() > red.b(), "{red:?}");
        // eta is unbounded: not clamped to 1.
        assert!((b.rgb_opt("eta").unwrap().unwrap().g() - 2.0).abs() < 0.05);
        let em = &s.children[1].plugin;
        let k = em.rgb_opt("radiance").unwrap().unwrap();
        let sm = em.rgb_opt("sampled").unwrap().unwrap();
        assert!(
            k.r() > k.b(),
            "equal-energy emission is purplish in sRGB: {k:?}"
        );
        for i in 0..3 {
            assert!((k.0[i] - sm.0[i]).abs() < 0.02, "{k:?} vs {sm:?}");
        }
        let bb = em.rgb_opt("bb").unwrap().unwrap();
        assert!(bb.is_finite() && bb.g() > 0.0);
        err_at(
            &scene("<bsdf type=\"x\">\n<spectrum name=\"a\" value=\"500:1, 400:1\"/></bsdf>"),
            3,
        );
        err_at(
            &scene("<bsdf type=\"x\">\n<spectrum name=\"a\" value=\"500-1\"/></bsdf>"),
            3,
        );
    }

    #[test]
    fn spectrum_file() {
        let d = tmpdir("spd");
        std::fs::write(d.join("flat.spd"), "# flat\n360 0.25\n830 0.25\n").unwrap();
        let xml =
            scene("<bsdf type=\"diffuse\"><spectrum name=\"r\" filename=\"flat.spd\"/></bsdf>");
        let s = parse_str(&xml, &d.join("s.xml"), &ParseOptions::default(), &diag()).unwrap();
        let r = first(&s).rgb_opt("r").unwrap().unwrap();
        assert!((r.g() - 0.25).abs() < 0.01, "{r:?}");
    }

    #[test]
    fn transform_order_and_ops() {
        let s = ok(&scene(
            r#"<shape type="obj">
                 <transform name="to_world">
                   <translate x="1" y="2" z="3"/>
                   <scale value="2"/>
                   <rotate y="1" angle="90"/>
                 </transform>
                 <transform name="m"><matrix value="1 0 0 5  0 1 0 6  0 0 1 7  0 0 0 1"/></transform>
                 <transform name="m3"><matrix value="0 -1 0 1 0 0 0 0 1"/></transform>
                 <transform name="s3"><scale x="2" y="3"/><translate value="1 1 1"/></transform>
                 <transform name="empty"/>
               </shape>"#,
        ));
        let p = first(&s);
        // M = R * S * T, written out by hand: T moves by (1,2,3), S doubles, R turns 90° about
        // +y (x → -z, z → x).
        let t = Mat4::from_cols_array(&[
            1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 2.0, 3.0, 1.0,
        ]);
        let sc = Mat4::from_cols_array(&[
            2.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ]);
        let r = Mat4::from_cols_array(&[
            0.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ]);
        let m = p.transform("to_world").unwrap();
        mat_close(m.m, r * sc * t);
        // The point (0,0,0) → T (1,2,3) → S (2,4,6) → R (6,4,-2).
        assert!(m
            .point(Vec3::ZERO)
            .abs_diff_eq(Vec3::new(6.0, 4.0, -2.0), 1e-5));
        assert!((m.m * m.inv).abs_diff_eq(Mat4::IDENTITY, 1e-5));
        assert_eq!(
            p.transform("m").unwrap().point(Vec3::ZERO),
            Vec3::new(5.0, 6.0, 7.0)
        );
        let m3 = p.transform("m3").unwrap();
        assert!(m3
            .point(Vec3::X)
            .abs_diff_eq(Vec3::new(0.0, 1.0, 0.0), 1e-6));
        assert!(m3
            .point(Vec3::Y)
            .abs_diff_eq(Vec3::new(-1.0, 0.0, 0.0), 1e-6));
        // Scale with only x, y given keeps z = 1; then translate after.
        let s3 = p.transform("s3").unwrap();
        assert_eq!(s3.point(Vec3::ONE), Vec3::new(3.0, 4.0, 2.0));
        assert_eq!(p.transform("empty").unwrap(), Transform::IDENTITY);
    }

    #[test]
    fn lookat() {
        let s = ok(&scene(
            r#"<sensor type="perspective"><transform name="to_world">
                 <lookat origin="0, 0, 5" target="0 0 0" up="0, 1, 0"/>
               </transform></sensor>"#,
        ));
        let t = first(&s).transform("to_world").unwrap();
        assert!(t
            .point(Vec3::ZERO)
            .abs_diff_eq(Vec3::new(0.0, 0.0, 5.0), 1e-6));
        // Camera +z looks at the target; camera +x is up × forward = (-1, 0, 0) here.
        assert!(t.vector(Vec3::Z).abs_diff_eq(-Vec3::Z, 1e-6));
        assert!(t.vector(Vec3::X).abs_diff_eq(-Vec3::X, 1e-6));
        assert!(t.vector(Vec3::Y).abs_diff_eq(Vec3::Y, 1e-6));
        err_at(
            &scene("<sensor type=\"x\"><transform name=\"t\">\n<lookat origin=\"0 0 0\" target=\"0 0 0\"/></transform></sensor>"),
            3,
        );
    }

    #[test]
    fn defaults_and_substitution() {
        let xml = scene(
            r#"<default name="spp" value="16"/> <default name="spp2" value="99"/>
               <default name="int" value="path"/>
               <integrator type="$int"><integer name="n" value="$spp"/>
                 <integer name="m" value="$spp2"/>
                 <string name="s" value="a_$int-b\$x"/></integrator>"#,
        );
        let s = ok(&xml);
        let p = first(&s);
        assert_eq!(p.kind, "path");
        assert_eq!(p.int("n", 0).unwrap(), 16);
        assert_eq!(p.int("m", 0).unwrap(), 99, "longest name substitutes first");
        assert_eq!(p.string_opt("s").unwrap(), Some("a_path-b$x"));
        let opts = ParseOptions {
            defines: vec![("spp".into(), "4".into())],
            ..Default::default()
        };
        let s = parse_str(&xml, Path::new("/tmp/test.xml"), &opts, &diag()).unwrap();
        assert_eq!(first(&s).int("n", 0).unwrap(), 4, "-D overrides <default>");
        let e = err_at(
            &scene(
                "<integrator type=\"path\">\n<integer name=\"n\" value=\"$nope\"/></integrator>",
            ),
            3,
        );
        assert!(e.contains("$nope"), "{e}");
    }

    #[test]
    fn includes() {
        let d = tmpdir("inc");
        std::fs::create_dir_all(d.join("sub")).unwrap();
        std::fs::write(
            d.join("sub/frag.xml"),
            r#"<scene version="3.0.0"><bsdf type="diffuse" id="w"/>
               <shape type="obj"><string name="filename" value="mesh.obj"/></shape></scene>"#,
        )
        .unwrap();
        std::fs::write(d.join("sub/mesh.obj"), "").unwrap();
        std::fs::write(d.join("sub/one.xml"), r#"<bsdf type="conductor"/>"#).unwrap();
        let main = scene(
            r#"<include filename="sub/frag.xml"/>
               <shape type="sphere"><ref id="w"/><include filename="sub/one.xml"/></shape>"#,
        );
        let s = parse_str(
            &main,
            &d.join("main.xml"),
            &ParseOptions::default(),
            &diag(),
        )
        .unwrap();
        assert_eq!(s.children.len(), 3);
        let obj = &s.children[1].plugin;
        assert_eq!(obj.loc.file.as_path(), d.join("sub/frag.xml"));
        // filename resolves against the folder of the file that contains it.
        assert_eq!(
            obj.string_opt("filename").unwrap(),
            Some(d.join("sub/mesh.obj").to_string_lossy().as_ref())
        );
        assert_eq!(s.children[2].plugin.children[1].plugin.kind, "conductor");

        let e = parse_str(
            &scene("\n<include filename=\"missing.xml\"/>"),
            &d.join("main.xml"),
            &ParseOptions::default(),
            &diag(),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("main.xml:3:") && e.contains("missing.xml"),
            "{e}"
        );

        // A cycle is an error, not a stack overflow.
        std::fs::write(d.join("a.xml"), scene("<include filename=\"b.xml\"/>")).unwrap();
        std::fs::write(d.join("b.xml"), scene("<include filename=\"a.xml\"/>")).unwrap();
        let e = parse_file(&d.join("a.xml"), &ParseOptions::default(), &diag())
            .unwrap_err()
            .to_string();
        assert!(e.contains("cycle") && e.contains("b.xml:2:"), "{e}");
    }

    #[test]
    fn path_and_search_folders() {
        let d = tmpdir("path");
        std::fs::create_dir_all(d.join("common")).unwrap();
        std::fs::create_dir_all(d.join("extra")).unwrap();
        std::fs::write(d.join("common/tex.png"), "").unwrap();
        std::fs::write(d.join("extra/m.ply"), "").unwrap();
        let xml = scene(
            r#"<path value="common"/>
               <texture type="bitmap"><string name="filename" value="tex.png"/></texture>
               <shape type="ply"><string name="filename" value="m.ply"/></shape>
               <shape type="ply"><string name="filename" value="gone.ply"/></shape>"#,
        );
        let opts = ParseOptions {
            search_paths: vec![d.join("extra")],
            ..Default::default()
        };
        let s = parse_str(&xml, &d.join("s.xml"), &opts, &diag()).unwrap();
        let f = |i: usize| {
            s.children[i]
                .plugin
                .string_opt("filename")
                .unwrap()
                .unwrap()
                .to_string()
        };
        assert_eq!(f(0), d.join("common/tex.png").to_string_lossy());
        assert_eq!(f(1), d.join("extra/m.ply").to_string_lossy());
        assert_eq!(f(2), d.join("gone.ply").to_string_lossy());
        let e = parse_str(
            &scene("<path value=\"nowhere\"/>"),
            &d.join("s.xml"),
            &opts,
            &diag(),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("s.xml:2:"), "{e}");
    }

    #[test]
    fn animations_parse_and_interpolate() {
        // Mitsuba 0.6 spelling: `toWorld` is renamed by the upgrade.
        let s = ok(r#"<scene version="0.6.0">
              <shape type="sphere">
                <animation name="toWorld">
                  <transform time="0"><translate x="1"/></transform>
                  <transform time="2"><rotate z="1" angle="90"/><translate x="1"/></transform>
                </animation>
              </shape>
            </scene>"#);
        let sh = first(&s);
        let (a, loc) = sh.animation("to_world").expect("animated");
        assert_eq!(loc.line, 3);
        assert_eq!(a.time_range(), (0.0, 2.0));
        let p = a.eval(1.0).point(Vec3::X);
        let h = std::f32::consts::FRAC_1_SQRT_2;
        // Halfway: turned 45° about z, then translated by x.
        assert!(p.abs_diff_eq(Vec3::new(1.0 + h, h, 0.0), 1e-5), "{p}");
        // A plugin that reads it as a plain transform cannot be animated.
        let e = sh.transform("to_world").unwrap_err().to_string();
        assert!(
            e.contains("cannot be animated") && e.contains("test.xml:3:"),
            "{e}"
        );
        // Mitsuba 3 spelling, one key.
        let s = ok(&scene(
            "<shape type=\"x\"><animation name=\"to_world\"><transform time=\"0.5\"><scale value=\"2\"/></transform></animation></shape>",
        ));
        let (a, _) = first(&s).animation("to_world").unwrap();
        assert!(a
            .eval(9.0)
            .vector(Vec3::X)
            .abs_diff_eq(Vec3::new(2.0, 0.0, 0.0), 1e-6));
    }

    #[test]
    fn malformed_animations_name_file_and_line() {
        let anim = |keys: &str| {
            scene(&format!(
                "<shape type=\"x\"><animation name=\"to_world\">{keys}</animation></shape>"
            ))
        };
        let e = err_at(&anim("\n<transform><translate x=\"1\"/></transform>"), 3);
        assert!(e.contains("time"), "{e}");
        let e = err_at(&anim("\n<transform time=\"soon\"/>"), 3);
        assert!(e.contains("soon"), "{e}");
        let e = err_at(&anim("<transform time=\"1\"/>\n<transform time=\"1\"/>"), 3);
        assert!(e.contains("increase"), "{e}");
        let e = err_at(
            &anim("<transform time=\"1\"/>\n<transform time=\"0.5\"/>"),
            3,
        );
        assert!(e.contains("increase"), "{e}");
        let e = err_at(
            &scene("<shape type=\"x\">\n<animation name=\"to_world\"/></shape>"),
            3,
        );
        assert!(e.contains("at least one"), "{e}");
        let e = err_at(&anim("\n<float name=\"a\" value=\"1\"/>"), 3);
        assert!(e.contains("keyframe"), "{e}");
        let e = err_at(&scene("<shape type=\"x\">\n<animation/></shape>"), 3);
        assert!(e.contains("name"), "{e}");
        let e = err_at(
            &anim("\n<transform time=\"0\"><scale value=\"0\"/></transform>"),
            3,
        );
        assert!(e.contains("singular"), "{e}");
    }

    #[test]
    fn upgrade_of_old_scenes() {
        let s = ok(r#"<scene version="0.6.0">
              <default name="sampleCount" value="8"/>
              <sensor type="perspective">
                <transform name="toWorld"><lookAt origin="0 0 1" target="0 0 0" up="0 1 0"/></transform>
                <sampler type="independent"><integer name="sampleCount" value="$sampleCount"/></sampler>
              </sensor>
              <bsdf type="dielectric" id="_glass"><float name="intIOR" value="1.5"/>
                <string name="extIOR" value="air"/></bsdf>
              <bsdf type="diffuse"><rgb name="diffuseReflectance" value="0.2"/></bsdf>
              <texture type="bitmap"><float name="uscale" value="2"/><float name="uoffset" value="0.5"/></texture>
              <shape type="sphere"><ref id="_glass"/></shape>
            </scene>"#);
        assert_eq!(s.string_opt("version").unwrap(), Some("0.6.0"));
        let sensor = &s.children[0].plugin;
        assert!(sensor.has("to_world"));
        let t = sensor.transform("to_world").unwrap();
        assert!(t.point(Vec3::ZERO).abs_diff_eq(Vec3::Z, 1e-6));
        assert_eq!(sensor.children[0].plugin.int("sample_count", 0).unwrap(), 8);
        let glass = &s.children[1].plugin;
        assert_eq!(glass.id.as_deref(), Some("ID_glass__UPGR"));
        assert_eq!(glass.float("int_ior", 0.0).unwrap(), 1.5);
        assert_eq!(glass.string_opt("ext_ior").unwrap(), Some("air"));
        assert_eq!(
            s.children[2].plugin.rgb_opt("reflectance").unwrap(),
            Some(Rgb::splat(0.2))
        );
        let tex = &s.children[3].plugin;
        assert!(!tex.has("uscale") && !tex.has("uoffset"));
        // to_uv = scale(2, 1) * translate(0.5, 0): u → 2 (u + 0.5).
        let uv = tex.transform("to_uv").unwrap();
        assert_eq!(uv.point(Vec3::ZERO), Vec3::new(1.0, 0.0, 0.0));
        assert!(Rc::ptr_eq(
            &s.children[4].plugin.children[0].plugin,
            &s.children[1].plugin
        ));
        // New scenes are not renamed.
        let n = ok(&scene(
            "<integrator type=\"path\"><integer name=\"maxDepth\" value=\"1\"/></integrator>",
        ));
        assert!(first(&n).has("maxDepth"));
    }

    #[test]
    fn malformed_inputs_name_file_and_line() {
        // XML syntax error: roxmltree's position.
        err_at("<scene version=\"3.0.0\">\n<shape type=\"x\">\n</scene>", 3);
        err_at(&scene("<shap type=\"x\"/>"), 2);
        err_at(
            &scene("<shape type=\"x\">\n<float name=\"r\" value=\"abc\"/></shape>"),
            3,
        );
        err_at(
            &scene("<shape type=\"x\">\n<float name=\"r\" value=\"nan\"/></shape>"),
            3,
        );
        err_at(
            &scene("<shape type=\"x\">\n<integer name=\"r\" value=\"1.5\"/></shape>"),
            3,
        );
        err_at(
            &scene("<shape type=\"x\">\n<boolean name=\"r\" value=\"yes\"/></shape>"),
            3,
        );
        err_at(
            &scene("<shape type=\"x\">\n<point name=\"p\" x=\"inf\"/></shape>"),
            3,
        );
        let e = err_at(
            &scene("<shape type=\"x\"><transform name=\"t\">\n<matrix value=\"1 0 0 0 0 1 0 0 0 0 nan 0 0 0 0 1\"/></transform></shape>"),
            3,
        );
        assert!(e.contains("<matrix>"), "{e}");
        let e = err_at(
            &scene("<shape type=\"x\"><transform name=\"t\">\n<matrix value=\"1 0 0 0 1 0\"/></transform></shape>"),
            3,
        );
        assert!(e.contains("16 or 9"), "{e}");
        err_at(&scene("<shape type=\"x\"><transform name=\"t\">\n<rotate angle=\"3\"/></transform></shape>"), 3);
        err_at(
            &scene("<shape type=\"x\">\n<translate x=\"1\"/></shape>"),
            3,
        );
        err_at(&scene("<shape type=\"x\"><transform name=\"t\">\n<float name=\"a\" value=\"1\"/></transform></shape>"), 3);
        err_at(
            &scene("<shape type=\"x\">\n<float name=\"r\" value=\"1\" extra=\"2\"/></shape>"),
            3,
        );
        err_at(&scene("<shape>\n</shape>"), 2);
        err_at(&scene("<shape type=\"x\">\nstray text</shape>"), 3);
        err_at("<shape type=\"x\"/>", 1);
        err_at("<scene version=\"abc\"/>", 1);
    }

    #[test]
    fn missing_version_warns() {
        let d = diag();
        let s = parse_str(
            "<scene/>",
            Path::new("/tmp/v.xml"),
            &ParseOptions::default(),
            &d,
        )
        .unwrap();
        assert_eq!(s.string_opt("version").unwrap(), Some("3.0.0"));
        assert!(d
            .warnings()
            .iter()
            .any(|w| w.contains("v.xml:1:") && w.contains("version")));
        let strict = ParseOptions {
            strict: true,
            ..Default::default()
        };
        assert!(parse_str("<scene/>", Path::new("/tmp/v.xml"), &strict, &diag()).is_err());
    }

    use crate::test_util::scenes_dir;

    fn xml_files(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(rd) = std::fs::read_dir(dir) else {
            return;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                xml_files(&p, out);
            } else if p.extension().is_some_and(|x| x == "xml") {
                out.push(p);
            }
        }
    }

    #[test]
    fn all_shared_scenes_parse() {
        let Some(dir) = scenes_dir() else {
            println!("skipping: no scenes folder (set LIGHTCUTS_SCENES)");
            return;
        };
        let mut files = Vec::new();
        xml_files(&dir, &mut files);
        assert!(!files.is_empty(), "no .xml under {}", dir.display());
        // Fragments written for <include> may refer to ids their includer defines; on their
        // own only that error is acceptable (they are checked in full through the includer).
        let mut fragments = std::collections::HashSet::new();
        for f in &files {
            let text = std::fs::read_to_string(f).unwrap_or_default();
            for part in text.split("<include").skip(1) {
                if let Some(name) = part.split('"').nth(1) {
                    fragments.insert(canonical(&dir_of(f).join(name)));
                }
            }
        }
        let mut failures = Vec::new();
        for f in &files {
            if let Err(e) = parse_file(f, &ParseOptions::default(), &diag()) {
                let e = e.to_string();
                if !(fragments.contains(&canonical(f)) && e.contains("unknown id")) {
                    failures.push(e);
                }
            }
        }
        assert!(
            failures.is_empty(),
            "{} of {} failed:\n{}",
            failures.len(),
            files.len(),
            failures.join("\n")
        );
    }
}

#[cfg(test)]
mod nesting_tests {
    use super::nesting_depth;

    #[test]
    fn nesting_depth_counts_only_open_elements() {
        assert_eq!(nesting_depth("<a><b/><c x='>' y=\"/>\"><d></d></c></a>"), 3);
        assert_eq!(
            nesting_depth("<?xml version=\"1.0\"?><!-- <x><x><x> --><a><![CDATA[<y><y>]]></a>"),
            1
        );
        assert_eq!(nesting_depth(&"<a>".repeat(1000)), 1000);
        assert_eq!(nesting_depth(&"<a/>".repeat(1000)), 0);
    }
}
