//! Scene description → [`Scene`]: walks the plugin tree, builds each shape, BSDF, emitter and
//! the sensor through its plugin module, and warns (or, with `--strict`, fails) on anything it
//! does not use, naming file, line and element.

use std::collections::HashMap;
use std::path::Path;

use super::integrator;
use super::motion::{self, Pending};
use super::{FilmSpec, IntegratorSpec, Scene, ShapeInfo};
use crate::accel::Accel;
use crate::bsdfs::{self, Bsdf};
use crate::emitters::{self, AreaEmitter, Emitter};
use crate::error::{Diagnostics, Error, Result};
use crate::film::RFilter;
use crate::math::{AnimatedTransform, Transform};
use crate::scene_description::{self, ParseOptions, Plugin};
use crate::sensors::{self, Camera};
use crate::shapes::{self, TriangleMesh};

/// What the command line adds to the file.
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// `-D name=value`, overriding the scene's `<default>`s.
    pub defines: Vec<(String, String)>,
    /// Film size overrides (`--width`, `--height`); the projection follows the new aspect.
    pub width: Option<usize>,
    pub height: Option<usize>,
    /// Pixel filter override (`--rfilter`), e.g. a box filter to compare with a reference.
    pub filter: Option<RFilter>,
    /// Crop window override (x, y, width, height) in pixels of the (possibly resized) film.
    pub crop: Option<(usize, usize, usize, usize)>,
    /// Time instants the shutter is split into (`--time-samples`); `None`: 256 when something
    /// is animated, else 1.
    pub time_samples: Option<u32>,
}

pub fn load(path: &Path, opts: &LoadOptions, diag: &Diagnostics) -> Result<Scene> {
    let popts = ParseOptions {
        defines: opts.defines.clone(),
        strict: diag.strict,
        search_paths: vec![],
    };
    let root = scene_description::parse_file(path, &popts, diag)?;
    build(&root, path, opts, diag)
}

/// Loads a scene from a string; `base` names it in messages and anchors relative paths.
pub fn load_str(xml: &str, base: &Path, opts: &LoadOptions, diag: &Diagnostics) -> Result<Scene> {
    let popts = ParseOptions {
        defines: opts.defines.clone(),
        strict: diag.strict,
        search_paths: vec![],
    };
    let root = scene_description::parse_str(xml, base, &popts, diag)?;
    build(&root, base, opts, diag)
}

/// Plugin tags that only matter through `<ref>`s from elsewhere.
const REFERENCED_ONLY: &[&str] = &["bsdf", "texture", "spectrum", "medium"];
/// Tags that later issues will handle (heterogeneous media's volume grids; phase functions
/// outside a medium).
const NOT_YET: &[&str] = &["phase", "volume"];

struct Builder<'a> {
    diag: &'a Diagnostics,
    meshes: Vec<TriangleMesh>,
    shapes: Vec<ShapeInfo>,
    bsdfs: Vec<Bsdf>,
    bsdf_index: HashMap<*const Plugin, usize>,
    default_bsdf: Option<usize>,
    emitters: Vec<Emitter>,
    media: crate::media::SceneMedia,
    /// Media already built, by plugin (`None`: an unsupported type, treated as vacuum).
    medium_index: HashMap<*const Plugin, Option<u32>>,
    /// Plugins we built from, checked afterwards for properties nobody read.
    consumed: Vec<&'a Plugin>,
    /// The meshes of shapegroups' shapes in the group's space, read once for all instances.
    group_meshes: HashMap<*const Plugin, Option<TriangleMesh>>,
    /// What is animated (motion blur).
    pending: Pending<'a>,
}

fn build<'a>(
    root: &'a Plugin,
    source: &Path,
    opts: &LoadOptions,
    diag: &'a Diagnostics,
) -> Result<Scene> {
    let mut b: Builder<'a> = Builder {
        diag,
        meshes: Vec::new(),
        shapes: Vec::new(),
        bsdfs: Vec::new(),
        bsdf_index: HashMap::new(),
        default_bsdf: None,
        emitters: Vec::new(),
        media: crate::media::SceneMedia {
            samples: crate::media::DEFAULT_MEDIUM_SAMPLES,
            ..Default::default()
        },
        medium_index: HashMap::new(),
        consumed: Vec::new(),
        group_meshes: HashMap::new(),
        pending: Pending::default(),
    };
    let mut sensor: Option<&'a Plugin> = None;
    let mut integrator = IntegratorSpec {
        kind: "path".into(),
        max_depth: -1,
    };
    for child in &root.children {
        let p = child.plugin.as_ref();
        match p.tag.as_str() {
            "shape" if p.kind == "shapegroup" => b.shapegroup(p)?,
            "shape" if p.kind == "instance" => b.instance(p)?,
            "shape" => b.shape(p, None)?,
            // A top-level area emitter with an id is a definition that shapes `<ref>`.
            "emitter" if p.kind == "area" && p.id.is_some() => {}
            "emitter" => {
                warn_emitter_medium(p, diag)?;
                // Skipped emitters were already warned about: no "unused property" noise.
                if let Some(e) = b.emitter(p)? {
                    let is_env = |e: &Emitter| matches!(e, Emitter::Environment(_));
                    if is_env(&e) && b.emitters.iter().any(is_env) {
                        // Mitsuba refuses such scenes too.
                        return Err(
                            p.error("only one environment emitter can be specified per scene")
                        );
                    }
                    b.consumed.push(p);
                    let sky = match &e {
                        Emitter::SunSky(s) => s.sky_environment(),
                        _ => None,
                    };
                    b.emitters.push(e);
                    if let Some(env) = sky {
                        // Mitsuba's sunsky is an environment emitter: one per scene, too.
                        if b.emitters.iter().any(is_env) {
                            return Err(p.error(
                                "only one environment emitter can be specified per scene \
                                 (the sky is one)",
                            ));
                        }
                        b.emitters.push(Emitter::Environment(env));
                    }
                }
            }
            "sensor" => {
                if sensor.is_some() {
                    diag.warn_at(
                        &p.loc,
                        format!("{}: only the first sensor is used", p.describe()),
                    )?;
                } else {
                    sensor = Some(p);
                }
            }
            "integrator" => integrator = integrator::spec(p, &mut b.consumed, diag)?,
            t if REFERENCED_ONLY.contains(&t) => {}
            t if NOT_YET.contains(&t) => diag.warn_at(
                &p.loc,
                format!(
                    "{}: only phase functions nested in a <medium> are supported, ignored",
                    p.describe()
                ),
            )?,
            _ => diag.warn_at(
                &p.loc,
                format!("{}: unknown element, ignored", p.describe()),
            )?,
        }
    }
    let sensor = sensor.ok_or_else(|| Error::scene(&root.loc, "the scene has no <sensor>"))?;
    let (mut camera, film, spp) = b.sensor(sensor, opts)?;
    let pending = std::mem::take(&mut b.pending);
    let motion = motion::finish(
        pending,
        sensor,
        opts.time_samples,
        &mut b.meshes,
        &mut b.emitters,
        &mut camera,
        diag,
    )?;

    for p in &b.consumed {
        for prop in p.unused_props() {
            if matches!(prop.value, scene_description::Value::Animation(_)) {
                return Err(Error::scene(
                    &prop.loc,
                    format!(
                        "{}: property \"{}\" cannot be animated",
                        p.describe(),
                        prop.name
                    ),
                ));
            }
            diag.warn_at(
                &prop.loc,
                format!("{}: property \"{}\" is not used", p.describe(), prop.name),
            )?;
        }
    }

    b.media.has_null = b
        .shapes
        .iter()
        .any(|s| matches!(b.bsdfs[s.bsdf], Bsdf::Null));
    let accel = Accel::build_masked(&b.meshes, |i| !motion.moves(i));
    let bounds = b
        .meshes
        .iter()
        .fold(motion.bounds(), |acc, m| acc.union(m.bounds()));
    Ok(Scene {
        source: source.to_path_buf(),
        meshes: b.meshes,
        shapes: b.shapes,
        bsdfs: b.bsdfs,
        emitters: b.emitters,
        camera,
        film,
        spp,
        integrator,
        accel,
        bounds,
        media: b.media,
        motion,
    })
}

impl<'a> Builder<'a> {
    /// A `shapegroup`: a definition that renders nothing by itself, checked here as Mitsuba
    /// does (shapes only, no emitters, no nesting); its `instance`s place copies of it.
    fn shapegroup(&mut self, p: &'a Plugin) -> Result<()> {
        self.consumed.push(p);
        for c in &p.children {
            let s = c.plugin.as_ref();
            if s.tag != "shape" {
                return Err(s.error(format!(
                    "a shapegroup holds only shapes, found {}",
                    s.describe()
                )));
            }
            if matches!(s.kind.as_str(), "shapegroup" | "instance") {
                return Err(s.error("nested instancing is not supported (as in Mitsuba)"));
            }
            if s.children_tagged("emitter").next().is_some() {
                return Err(s.error("instancing of emitters is not supported (as in Mitsuba)"));
            }
            if s.animation("to_world").is_some() {
                return Err(s.error(
                    "a shape in a shapegroup cannot be animated (animate the instance instead)",
                ));
            }
        }
        if p.id.is_none() {
            self.diag.warn_at(
                &p.loc,
                format!(
                    "{}: a shapegroup without an id cannot be instanced",
                    p.describe()
                ),
            )?;
        }
        Ok(())
    }

    /// An `instance`: every shape of the shapegroup it refers to, placed by its `to_world`
    /// (animated: per instant, as a moving shape). The copies are flattened into world-space
    /// meshes (the group's files are read once): memory grows with the instances.
    fn instance(&mut self, p: &'a Plugin) -> Result<()> {
        self.consumed.push(p);
        let mut refs = p.children.iter().filter(|c| c.plugin.tag == "shape");
        let group = match (refs.next(), refs.next()) {
            (Some(g), None) if g.plugin.kind == "shapegroup" => g.plugin.as_ref(),
            (Some(g), None) => {
                return Err(p.error(format!(
                    "an instance must refer to a shapegroup, found {}",
                    g.plugin.describe()
                )))
            }
            (None, _) => return Err(p.error("an instance needs a <ref> to a shapegroup")),
            (Some(_), Some(_)) => return Err(p.error("an instance refers to one shapegroup")),
        };
        if let Some(c) = p.children.iter().find(|c| c.plugin.tag != "shape") {
            return Err(c.plugin.error(format!(
                "an instance holds only its shapegroup's <ref>, found {}",
                c.plugin.describe()
            )));
        }
        let (place, anim) = match motion::animated(p, true) {
            None => (p.transform("to_world")?, None),
            Some((copy, anim, _)) => {
                let t = copy.transform("to_world")?;
                p.adopt_used(&copy);
                (t, anim)
            }
        };
        for c in group.children_tagged("shape") {
            self.shape(&c.plugin, Some((&place, anim.as_ref())))?;
        }
        Ok(())
    }

    /// A shape; `placed`: a shapegroup's shape, by its instance's transform (and animation).
    fn shape(
        &mut self,
        p: &'a Plugin,
        placed: Option<(&Transform, Option<&AnimatedTransform>)>,
    ) -> Result<()> {
        self.consumed.push(p);
        let index = self.meshes.len();
        let loaded = match placed {
            Some((place, anim)) => {
                let key = p as *const Plugin;
                if !self.group_meshes.contains_key(&key) {
                    let m = shapes::load(p, self.diag)?;
                    self.group_meshes.insert(key, m);
                }
                let mut m = self.group_meshes[&key].clone();
                if let Some(m) = &mut m {
                    // Mitsuba's instance moves normals as normals, so they stay outward for
                    // every shape kind.
                    m.transform(place, true);
                    if let Some(a) = anim {
                        self.pending.shapes.push((index, a.clone(), true));
                    }
                }
                m
            }
            // A moving shape is loaded in object space and placed per instant later.
            None => match motion::animated(p, true) {
                None => shapes::load(p, self.diag)?,
                Some((copy, anim, _)) => {
                    let m = shapes::load(&copy, self.diag)?;
                    p.adopt_used(&copy);
                    if let (Some(a), Some(_)) = (anim, &m) {
                        let outward = shapes::keeps_outward(&p.kind);
                        self.pending.shapes.push((index, a, outward));
                    }
                    m
                }
            },
        };
        let Some(mesh) = loaded else {
            return Ok(());
        };
        let bsdf = match p.child_tagged("bsdf") {
            Some(bp) => self.bsdf(bp)?,
            None => self.default_bsdf(),
        };
        let mut emitter = None;
        for c in p.children_tagged("emitter") {
            let ep = c.plugin.as_ref();
            self.consumed.push(ep);
            if ep.kind != "area" {
                self.diag.warn_at(
                    &ep.loc,
                    format!(
                        "{}: only `area` emitters can be nested in a shape, ignored",
                        ep.describe()
                    ),
                )?;
                continue;
            }
            warn_emitter_medium(ep, self.diag)?;
            emitter = Some(self.emitters.len());
            self.emitters.push(Emitter::Area(AreaEmitter::from_plugin(
                ep, index, self.diag,
            )?));
        }
        let (mut interior, mut exterior) = (None, None);
        for c in &p.children {
            let side = matches!(c.name.as_deref(), Some("interior" | "exterior"));
            if side && c.plugin.tag != "medium" {
                return Err(c.plugin.error(format!(
                    "{} must be a <medium>, found <{}>",
                    c.name.as_deref().unwrap_or_default(),
                    c.plugin.tag
                )));
            }
        }
        for c in p.children_tagged("medium") {
            let m = self.medium(&c.plugin)?;
            match c.name.as_deref() {
                Some("interior") => interior = m,
                Some("exterior") => exterior = m,
                other => {
                    return Err(c.plugin.error(format!(
                        "a medium in a shape needs name=\"interior\" or name=\"exterior\", \
                         found {}",
                        other.map_or("no name".to_string(), |n| format!("name=\"{n}\""))
                    )))
                }
            }
        }
        self.media.boundaries.push((interior, exterior));
        let mut name = match &p.id {
            Some(id) => id.clone(),
            None => format!("{} at {}", p.describe(), p.loc),
        };
        if placed.is_some() {
            name = format!("{name} (instanced)");
        }
        self.meshes.push(mesh);
        self.shapes.push(ShapeInfo {
            bsdf,
            emitter,
            name,
        });
        Ok(())
    }

    /// A free-standing emitter; an animated one is built at its first key here and per
    /// instant by `motion::finish`.
    fn emitter(&mut self, p: &'a Plugin) -> Result<Option<Emitter>> {
        let Some((copy, anim, _)) = motion::animated(p, false) else {
            return emitters::from_plugin(p, self.diag);
        };
        let e = emitters::from_plugin(&copy, self.diag)?;
        p.adopt_used(&copy);
        if let (Some(a), Some(_)) = (anim, &e) {
            self.pending.emitters.push((self.emitters.len(), p, a));
        }
        Ok(e)
    }

    fn bsdf(&mut self, p: &'a Plugin) -> Result<usize> {
        let key = p as *const Plugin;
        if let Some(&i) = self.bsdf_index.get(&key) {
            return Ok(i);
        }
        let bsdf = bsdfs::from_plugin(p, self.diag)?;
        // Fallbacks were warned about already: their properties are not reported as unused.
        if bsdfs::PLUGINS.contains(&p.kind.as_str()) {
            self.consumed.push(p);
        }
        let i = self.bsdfs.len();
        self.bsdfs.push(bsdf);
        self.bsdf_index.insert(key, i);
        Ok(i)
    }

    /// Builds (once per plugin, also through `<ref>`s) a `<medium>` and its phase function's
    /// `Bsdf::Phase`; `None` for unsupported types (warned about).
    fn medium(&mut self, p: &'a Plugin) -> Result<Option<u32>> {
        let key = p as *const Plugin;
        if let Some(&i) = self.medium_index.get(&key) {
            return Ok(i);
        }
        let index = match crate::media::from_plugin(p, self.diag)? {
            Some(model) => {
                self.consumed.push(p);
                if let Some(ph) = p.child_tagged("phase") {
                    self.consumed.push(ph);
                }
                let phase_bsdf = self.bsdfs.len();
                self.bsdfs.push(Bsdf::Phase(model.phase));
                let name = match &p.id {
                    Some(id) => id.clone(),
                    None => format!("{} at {}", p.describe(), p.loc),
                };
                self.media.media.push(crate::media::Medium {
                    name,
                    model,
                    phase_bsdf,
                });
                Some(self.media.media.len() as u32 - 1)
            }
            None => None,
        };
        self.medium_index.insert(key, index);
        Ok(index)
    }

    fn default_bsdf(&mut self) -> usize {
        *self.default_bsdf.get_or_insert_with(|| {
            self.bsdfs.push(bsdfs::default_bsdf());
            self.bsdfs.len() - 1
        })
    }

    fn sensor(&mut self, s: &'a Plugin, opts: &LoadOptions) -> Result<(Camera, FilmSpec, u32)> {
        self.consumed.push(s);
        let mut width = 768;
        let mut height = 576;
        let mut crop = None;
        let mut filter = RFilter::Gaussian { stddev: 0.5 };
        if let Some(f) = s.child_tagged("film") {
            self.consumed.push(f);
            if f.kind != "hdrfilm" {
                self.diag
                    .warn_at(&f.loc, format!("{}: treated as hdrfilm", f.describe()))?;
            }
            width = positive(f, "width", f.int("width", 768)?)?;
            height = positive(f, "height", f.int("height", 576)?)?;
            if f.has("crop_width")
                || f.has("crop_height")
                || f.has("crop_offset_x")
                || f.has("crop_offset_y")
            {
                let cx = f.int("crop_offset_x", 0)?;
                let cy = f.int("crop_offset_y", 0)?;
                let cw = f.int("crop_width", width as i64 - cx)?;
                let ch = f.int("crop_height", height as i64 - cy)?;
                if cx < 0
                    || cy < 0
                    || cw <= 0
                    || ch <= 0
                    || cx + cw > width as i64
                    || cy + ch > height as i64
                {
                    return Err(f.error(format!(
                        "crop window {cx},{cy} {cw}×{ch} does not fit the {width}×{height} film"
                    )));
                }
                crop = Some((cx as usize, cy as usize, cw as usize, ch as usize));
            }
            for ignored in [
                "file_format",
                "pixel_format",
                "component_format",
                "banner",
                "high_quality_edges",
                "rfilter",
                "sample_border",
            ] {
                f.prop(ignored);
            }
            if let Some(rf) = f.child_tagged("rfilter") {
                self.consumed.push(rf);
                filter = RFilter::from_plugin(rf)?;
            }
        }
        if let (Some(w), Some(h)) = (opts.width, opts.height) {
            if w == 0 || h == 0 {
                return Err(Error::Other("--width and --height must be positive".into()));
            }
            // A new resolution drops the crop window: it was given in the old pixels.
            width = w;
            height = h;
            crop = None;
        } else if opts.width.is_some() != opts.height.is_some() {
            return Err(Error::Other("give both --width and --height".into()));
        }
        if let Some((cx, cy, cw, ch)) = opts.crop {
            if cw == 0 || ch == 0 || cx + cw > width || cy + ch > height {
                return Err(Error::Other(format!(
                    "--crop {cx},{cy},{cw},{ch} does not fit the {width}×{height} film"
                )));
            }
            crop = Some((cx, cy, cw, ch));
        }
        if let Some(f) = opts.filter {
            filter = f;
        }
        let mut spp = 4;
        if let Some(sm) = s.child_tagged("sampler") {
            self.consumed.push(sm);
            spp = positive(sm, "sample_count", sm.int("sample_count", 4)?)? as u32;
            for ignored in ["seed", "jitter", "scramble_type", "dimension"] {
                sm.prop(ignored);
            }
        }
        s.prop("srf");
        // As Mitsuba, a sensor holds at most one medium (conventionally name="exterior"):
        // the one the camera is in.
        let mut nested = s.children_tagged("medium");
        if let Some(c) = nested.next() {
            self.media.camera = self.medium(&c.plugin)?;
        }
        if let Some(c) = nested.next() {
            return Err(c
                .plugin
                .error("only a single medium can be specified per sensor"));
        }
        let camera = match motion::animated(s, false) {
            None => sensors::from_plugin(s, width, height, self.diag)?,
            Some((copy, anim, _)) => {
                let c = sensors::from_plugin(&copy, width, height, self.diag)?;
                s.adopt_used(&copy);
                self.pending.sensor = anim;
                c
            }
        };
        Ok((
            camera,
            FilmSpec {
                width,
                height,
                crop,
                filter,
                emission_samples: None,
            },
            spp,
        ))
    }
}

/// Media nested in emitters are not used: particles and shadow rays take the lights to be in
/// the sensor's medium (see `lights/vpl.rs`).
fn warn_emitter_medium(p: &Plugin, diag: &Diagnostics) -> Result<()> {
    for c in p.children_tagged("medium") {
        diag.warn_at(
            &c.plugin.loc,
            format!(
                "{}: a medium in an emitter is ignored (lights are taken to be in the \
                 sensor's medium)",
                c.plugin.describe()
            ),
        )?;
    }
    Ok(())
}

fn positive(p: &Plugin, name: &str, v: i64) -> Result<usize> {
    if v <= 0 || v > 1 << 16 {
        return Err(p.error(format!("{name} must be between 1 and 65536, got {v}")));
    }
    Ok(v as usize)
}
