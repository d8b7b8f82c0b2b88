//! `lightcuts`: the command-line front end. Thin by design: argument parsing, progress,
//! files. Everything else lives in the `lightcuts` library.

mod generate;
mod interrupt;
mod sky;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use lightcuts::cuts::{CutOptions, ProductOptions, RefineRule, Representatives};
use lightcuts::film::{self, RFilter};
use lightcuts::integrators::{Brute, Integrator, Lightcuts, Mdlc};
use lightcuts::lights::{self, LightOptions, PointLights};
use lightcuts::lighttree::{BuildMethod, BuildOptions, LightTrees};
use lightcuts::render::{self, RenderOptions};
use lightcuts::scene::{self, LoadOptions, Scene};
use lightcuts::{Diagnostics, Error, Result};
use serde_json::json;

#[derive(Parser)]
#[command(
    name = "lightcuts",
    version,
    about = "Many-light rendering of Mitsuba 3 scenes with Lightcuts"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a Mitsuba XML scene to EXR or PNG.
    Render(RenderArgs),
    /// Compare two images: relative RMSE, mean and 99th-percentile relative error, share over 2%.
    Compare(CompareArgs),
    /// Describe a scene: shapes, triangles, emitters, point lights by type.
    Info(InfoArgs),
    /// Write a benchmark scene (Mitsuba 3 XML) lit by N generated lights.
    Generate(generate::GenerateArgs),
    /// Write a sun-and-sky's sky (no sun) as a lat-long EXR in Mitsuba's envmap layout.
    Sky(sky::SkyArgs),
}

#[derive(Clone, Copy, ValueEnum)]
enum IntegratorKind {
    /// Exact sum over all point lights, one shadow ray each (the reference).
    Brute,
    /// Lightcuts: clusters of lights with bounded error (--max-error, --max-cut).
    Lightcuts,
    /// Multidimensional Lightcuts: per pixel, its --spp gather points (sub-pixel, lens, time)
    /// in a gather tree, one product cut over gather × light clusters (--max-error, --max-cut).
    Mdlc,
    /// The exact sum over every pair of mdlc's gather points and the lights (its reference).
    MdlcBrute,
}

#[derive(Clone, Copy, ValueEnum)]
enum RefineKind {
    /// The cluster that looks larger from the other (size over distance, normal spread).
    Angular,
    /// Always the light tree while possible (for comparison).
    AlwaysLight,
}

#[derive(Clone, Copy, ValueEnum)]
enum RepKind {
    Fixed,
    PerSample,
    /// Per sample for directional lights (environment, sky, sun), fixed for the others.
    Auto,
}

#[derive(Clone, Copy, ValueEnum)]
enum TreeKind {
    /// Bottom-up, minimising the cluster metric (better trees).
    Agglomerative,
    /// Top-down binned splits under the same metric (faster build).
    Topdown,
}

#[derive(Clone, Copy, ValueEnum)]
enum FilterKind {
    Box,
    Tent,
    Gaussian,
    Mitchell,
    Catmullrom,
    Lanczos,
}

impl FilterKind {
    fn filter(self) -> RFilter {
        match self {
            FilterKind::Box => RFilter::Box,
            FilterKind::Tent => RFilter::Tent { radius: 1.0 },
            FilterKind::Gaussian => RFilter::Gaussian { stddev: 0.5 },
            FilterKind::Mitchell => RFilter::Mitchell {
                b: 1.0 / 3.0,
                c: 1.0 / 3.0,
            },
            FilterKind::Catmullrom => RFilter::Mitchell { b: 0.0, c: 0.5 },
            FilterKind::Lanczos => RFilter::Lanczos { lobes: 3 },
        }
    }
}

#[derive(Args)]
struct SceneArgs {
    /// The Mitsuba XML scene file.
    scene: PathBuf,
    /// Override a scene parameter (`<default name=..>` / `$name`), e.g. -D spp=64.
    #[arg(short = 'D', value_name = "NAME=VALUE", value_parser = parse_define)]
    define: Vec<(String, String)>,
    /// Oriented point lights that area emitters are split into (shared ∝ power).
    #[arg(long, default_value_t = 4096)]
    area_samples: usize,
    /// BSDF samples per shading point that share area lights and environment maps with their
    /// point lights at sharp glossy receivers (rough conductors and rough plastics, α ≤
    /// 0.075), by multiple importance sampling, as Mitsuba's `direct` integrator's
    /// bsdf_samples; 0: the point lights alone (dotted highlights where a sharp lobe
    /// reflects a large lamp or a bright sky).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(0..=64))]
    bsdf_samples: u32,
    /// Directions sampled per shading point for caustics: light that reaches it through
    /// glass, mirrors or other delta surfaces from an area emitter or the environment, which
    /// no point light gives (as Mitsuba's path tracer finds it, by BSDF sampling). Traced only
    /// in scenes with delta surfaces and max_depth of 3 or more; 0: none.
    #[arg(long, default_value_t = lightcuts::integrators::caustics::DEFAULT_SAMPLES,
          value_parser = clap::value_parser!(u32).range(0..=1024))]
    caustic_samples: u32,
    /// Particle paths traced from the emitters for indirect light; each path leaves one
    /// virtual point light per diffuse bounce (used when max_depth > 2 or -1).
    #[arg(long, default_value_t = 100_000)]
    vpls: usize,
    /// Longest path in segments, as Mitsuba's integrator max_depth (2 = direct light only,
    /// -1 = unlimited); overrides the scene's, even when written as a literal.
    #[arg(long, allow_negative_numbers = true, value_parser = clap::value_parser!(i64).range(-1..))]
    max_depth: Option<i64>,
    /// Virtual point lights' minimum distance in G (clamp against the 1/d² singularity), as a
    /// fraction of the scene's bounding-box diagonal.
    #[arg(long, default_value_t = lights::DEFAULT_VPL_MIN_DISTANCE)]
    vpl_min_distance: f32,
    /// Directional point lights that an environment map (`envmap`, `constant`) is split into.
    #[arg(long, default_value_t = lightcuts::lights::LightOptions::default().env_lights)]
    env_lights: usize,
    /// Volume gather points sampled along each eye-ray segment inside a participating medium
    /// (distance sampling ∝ transmittance; each is shaded like a surface point).
    #[arg(long, default_value_t = lightcuts::media::DEFAULT_MEDIUM_SAMPLES)]
    medium_samples: u32,
    /// Motion blur: time instants the shutter interval is split into (default: 256 when
    /// something in the scene is animated, else 1).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    time_samples: Option<u32>,
    /// Treat every warning (unknown plugin, unused property, ...) as an error.
    #[arg(long)]
    strict: bool,
    /// Do not print warnings.
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Args)]
struct RenderArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Output image (.exr: RGB plus AOV channels; .png: sRGB). Default, as Mitsuba's: the
    /// scene's file name with .exr, next to it.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// How each pixel is shaded: lightcuts unless asked otherwise, since brute force costs a
    /// shadow ray per light per sample (Bitterli's Cornell box: 200k lights with its VPLs).
    #[arg(long, value_enum, default_value = "lightcuts")]
    integrator: IntegratorKind,
    /// Eye samples per pixel (default: the scene's sampler sample_count).
    #[arg(long)]
    spp: Option<u32>,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Write render statistics as JSON.
    #[arg(long, value_name = "STATS.json")]
    stats: Option<PathBuf>,
    /// Film width override (with --height).
    #[arg(long)]
    width: Option<usize>,
    /// Film height override (with --width).
    #[arg(long)]
    height: Option<usize>,
    /// Refine until every cluster's (lightcuts) or pair's (mdlc) error bound is below this
    /// fraction of the total [default: 0.015 for lightcuts, 0.008 for mdlc].
    #[arg(long)]
    max_error: Option<f32>,
    /// Most nodes in a cut: per shading point (lightcuts); mdlc: per gather point of the
    /// pixel, up to four (a pixel of N gather points stops at min(N, 4) × this many pairs, or
    /// at this many while its estimate is zero).
    #[arg(long, default_value_t = 1000)]
    max_cut: usize,
    /// Lightcuts: how the light trees are built.
    #[arg(long, value_enum, default_value = "agglomerative")]
    light_tree: TreeKind,
    /// Representatives fixed at build time (Lightcuts 2005), or drawn per sample (lightcuts:
    /// per shading point; mdlc: per pair node), which decorrelates the cluster errors into
    /// noise that averages out; auto: lightcuts per sample for directional lights only, mdlc
    /// per pair for all.
    #[arg(long, value_enum, default_value = "auto")]
    representatives: RepKind,
    /// Lightcuts, fixed representatives: each cluster of the final cut is estimated from the
    /// representatives of its nodes this many levels down (up to 2^N of them, a shadow ray
    /// each); 0 = its representative alone (Lightcuts 2005). mdlc: the final pairs' levels
    /// on the gather side (at most 2, a shadow ray each), at most 1 on the light side.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(0..=4))]
    estimate_depth: u8,
    /// Eye samples per pixel for the light it sees directly (emitters, the environment and
    /// their images in mirrors and glass), traced beside the `--spp` shaded samples when
    /// more; they need no cut, and resolve lamp edges the shaded samples leave in 1/spp steps
    /// (default: 8 × spp, at most 64).
    #[arg(long)]
    emission_samples: Option<u32>,
    /// Lightcuts: where a cut stops at --max-cut (in shadow), its clusters are estimated from
    /// the lights this many levels down, each with its own shadow ray (0 = as other cuts).
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u8).range(0..=4))]
    max_cut_shadow_depth: u8,
    /// mdlc: which tree a pair of clusters is refined in.
    #[arg(long, value_enum, default_value = "angular")]
    refine: RefineKind,
    /// Write the false-colour cut-size picture (with a colour bar) as PNG.
    #[arg(long, value_name = "CUT.png")]
    cut_image: Option<PathBuf>,
    /// Render only this window of the film: X,Y,W,H in pixels (e.g. to sample a slow reference).
    #[arg(long, value_name = "X,Y,W,H", value_parser = parse_crop)]
    crop: Option<(usize, usize, usize, usize)>,
    /// Override the scene's pixel filter (Mitsuba defaults: tent radius 1, gaussian stddev 0.5,
    /// mitchell B = C = 1/3, lanczos 3 lobes; the last three have negative lobes, which mdlc
    /// refuses).
    #[arg(long, value_enum)]
    rfilter: Option<FilterKind>,
    /// PNG exposure in stops.
    #[arg(long, default_value_t = 0.0)]
    exposure: f32,
}

#[derive(Args)]
struct CompareArgs {
    test: PathBuf,
    reference: PathBuf,
    /// Print the figures as JSON.
    #[arg(long)]
    json: bool,
    /// Write a false-colour picture of the per-pixel relative error as PNG.
    #[arg(long, value_name = "ERR.png")]
    heatmap: Option<PathBuf>,
    /// Relative error shown at the top of the heatmap's colour scale.
    #[arg(long, default_value_t = 0.05)]
    heatmap_scale: f32,
}

#[derive(Args)]
struct InfoArgs {
    #[command(flatten)]
    scene: SceneArgs,
    #[arg(long)]
    json: bool,
}

fn parse_define(s: &str) -> std::result::Result<(String, String), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.is_empty() => Ok((k.to_string(), v.to_string())),
        _ => Err(format!("expected NAME=VALUE, got \"{s}\"")),
    }
}

fn parse_crop(s: &str) -> std::result::Result<(usize, usize, usize, usize), String> {
    let v: Vec<usize> = s
        .split(',')
        .map(|p| p.trim().parse::<usize>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|e| format!("\"{s}\": {e}"))?;
    match v[..] {
        [x, y, w, h] => Ok((x, y, w, h)),
        _ => Err(format!("expected X,Y,W,H, got \"{s}\"")),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(a) => cmd_render(a),
        Command::Compare(a) => cmd_compare(a),
        Command::Info(a) => cmd_info(a),
        Command::Generate(a) => generate::cmd_generate(a),
        Command::Sky(a) => sky::cmd_sky(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn load(
    a: &SceneArgs,
    width: Option<usize>,
    height: Option<usize>,
    filter: Option<RFilter>,
    crop: Option<(usize, usize, usize, usize)>,
) -> Result<(Scene, Diagnostics)> {
    let mut diag = Diagnostics::new(a.strict);
    diag.quiet = a.quiet;
    let opts = LoadOptions {
        defines: a.define.clone(),
        width,
        height,
        filter,
        crop,
        time_samples: a.time_samples,
    };
    let mut scene = scene::load(&a.scene, &opts, &diag)?;
    if let Some(d) = a.max_depth {
        scene.integrator.max_depth = d;
    }
    scene.media.samples = a.medium_samples;
    Ok((scene, diag))
}

fn light_options(a: &SceneArgs, seed: u64, scene: &Scene) -> LightOptions {
    LightOptions {
        area_samples: a.area_samples,
        env_lights: a.env_lights,
        seed,
        vpl_paths: a.vpls,
        max_depth: scene.integrator.max_depth,
        vpl_min_distance: a.vpl_min_distance,
        bsdf_samples: a.bsdf_samples,
        caustic_samples: a.caustic_samples,
    }
}

fn cmd_render(mut a: RenderArgs) -> Result<()> {
    let output = a
        .output
        .take()
        .unwrap_or_else(|| a.scene.scene.with_extension("exr"));
    check_output_extension(&output)?;
    // From the start, so that a signal during loading also ends in a partial file.
    interrupt::install();
    let load_start = std::time::Instant::now();
    let (mut scene, diag) = load(
        &a.scene,
        a.width,
        a.height,
        a.rfilter.map(FilterKind::filter),
        a.crop,
    )?;
    scene.film.emission_samples = a.emission_samples;
    let lights = lights::from_scene(&scene, &light_options(&a.scene, a.seed, &scene));
    let load_seconds = load_start.elapsed().as_secs_f64();
    let mut tree_info = serde_json::Value::Null;
    let needs_trees = matches!(
        a.integrator,
        IntegratorKind::Lightcuts | IntegratorKind::Mdlc
    );
    let max_error = a.max_error.unwrap_or(match a.integrator {
        IntegratorKind::Mdlc | IntegratorKind::MdlcBrute => ProductOptions::default().max_error,
        _ => CutOptions::default().max_error,
    });
    if needs_trees && (max_error.is_nan() || max_error <= 0.0 || a.max_cut == 0) {
        return Err(Error::Other(
            "--max-error must be > 0 and --max-cut at least 1".into(),
        ));
    }
    let trees = if needs_trees {
        let method = match a.light_tree {
            TreeKind::Agglomerative => BuildMethod::Agglomerative,
            TreeKind::Topdown => BuildMethod::TopDown,
        };
        let build_opts = BuildOptions {
            method,
            seed: a.seed,
            scene_diagonal: scene.bounds.diagonal().length(),
        };
        let (c0, t0) = (lightcuts::stats::cpu_seconds(), std::time::Instant::now());
        let trees = LightTrees::build(&lights, &build_opts);
        let nodes: usize = trees.iter().map(|t| t.nodes.len()).sum();
        tree_info = json!({
                "method": method,
                "build_wall_seconds": t0.elapsed().as_secs_f64(),
                "build_cpu_seconds": lightcuts::stats::cpu_seconds() - c0,
                "nodes": nodes,
                "bytes": trees.bytes(),
                "bytes_per_node": std::mem::size_of::<lightcuts::lighttree::LightNode>(),
        });
        trees
    } else {
        LightTrees::build(&PointLights::default(), &BuildOptions::agglomerative(1.0))
    };
    let mdlc = Mdlc::new(
        &lights,
        &trees,
        ProductOptions {
            max_error,
            max_cut: a.max_cut,
            rule: match a.refine {
                RefineKind::Angular => RefineRule::Angular,
                RefineKind::AlwaysLight => RefineRule::AlwaysLight,
            },
            estimate_depth: a.estimate_depth,
            representatives: rep_kind(a.representatives),
        },
        matches!(a.integrator, IntegratorKind::MdlcBrute),
    );
    let integrator: Box<dyn Integrator + '_> = match a.integrator {
        IntegratorKind::Brute | IntegratorKind::Mdlc | IntegratorKind::MdlcBrute => {
            Box::new(Brute { lights: &lights })
        }
        IntegratorKind::Lightcuts => Box::new(Lightcuts {
            lights: &lights,
            trees: &trees,
            options: CutOptions {
                max_error,
                max_cut: a.max_cut,
                representatives: rep_kind(a.representatives),
                estimate_depth: a.estimate_depth,
                max_cut_shadow_depth: a.max_cut_shadow_depth,
            },
        }),
    };
    let opts = RenderOptions {
        spp: a.spp.unwrap_or(scene.spp),
        seed: a.seed,
        threads: a.threads,
    };
    let bar = ProgressBar::new(1);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} rendering [{bar:40}] {pos}/{len} tiles, {elapsed} (eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let per_pixel = matches!(
        a.integrator,
        IntegratorKind::Mdlc | IntegratorKind::MdlcBrute
    );
    let out = if per_pixel {
        render::render_pixels(&scene, &mdlc, &opts, &progress, &interrupt::CANCEL)?
    } else {
        render::render(
            &scene,
            integrator.as_ref(),
            &opts,
            &progress,
            &interrupt::CANCEL,
        )?
    };
    let integrator_name = if per_pixel {
        mdlc.name()
    } else {
        integrator.name()
    };
    bar.finish_and_clear();
    if interrupt::requested() {
        // Never over the requested output: finished tiles go to OUT.partial.EXT.
        let partial = partial_path(&output);
        film::write_image(&partial, &out.image, a.exposure)?;
        return Err(Error::Other(format!(
            "interrupted: the finished tiles were written to {} ({} left untouched)",
            partial.display(),
            output.display()
        )));
    }
    film::write_image(&output, &out.image, a.exposure)?;
    if let Some(path) = &a.cut_image {
        let cuts = out.image.channel("cut_size").unwrap_or(&[]);
        let max = cuts.iter().fold(1.0f32, |m, &c| m.max(c));
        film::write_false_color_png(path, cuts, out.image.width, out.image.height, max, true)?;
    }
    let s = &out.stats;
    eprintln!(
        "{}: {}×{} px, {} spp, {} point lights, {:.2} s wall, {:.2} s CPU, {} shadow rays",
        output.display(),
        out.image.width,
        out.image.height,
        opts.spp,
        lights.len(),
        s.wall_seconds,
        s.cpu_seconds,
        s.shadow_rays
    );
    if let Some(path) = &a.stats {
        // VPL trees for points behind delta bounces, built during the render.
        let (sets, bytes) = trees.limited_built();
        if let Some(info) = tree_info.as_object_mut() {
            info.insert("vpl_depth_limited_sets".into(), json!(sets));
            info.insert("vpl_depth_limited_bytes".into(), json!(bytes));
        }
        let j = json!({
            "scene": scene.source,
            "output": output,
            "integrator": integrator_name,
            "width": out.image.width,
            "height": out.image.height,
            "spp": opts.spp,
            "seed": opts.seed,
            "load_seconds": load_seconds,
            "render": s,
            "wall_seconds": s.wall_seconds,
            "cpu_seconds": s.cpu_seconds,
            "pixels": s.pixels,
            "samples": s.samples,
            "shadow_rays": s.shadow_rays,
            "point_lights": light_counts(&lights),
            "light_tree": tree_info,
            "light_bytes": lights.bytes(),
            "avg_cut_size": s.avg_cut_size,
            "max_cut_size": s.max_cut_size,
            "frac_max_cut_hit": s.frac_max_cut_hit,
            "indirect": {
                "max_depth": scene.integrator.max_depth,
                "vpl_paths": a.scene.vpls,
                "vpls": lights.indirect.len(),
                "volume_vpls": lights.volume.len(),
                "min_distance": lights.indirect_min_dist2.sqrt(),
                "luminance": s.indirect_luminance,
                "clamped_luminance": s.clamped_luminance,
                "clamped_fraction": s.clamped_fraction,
            },
            "triangles": scene.triangle_count(),
            "time": {
                "instants": scene.instants(),
                "times": scene.instant_times(),
                "moving_triangles": scene.motion.triangle_count(),
            },
            "peak_rss_bytes": lightcuts::stats::peak_rss_bytes(),
            "warnings": diag.warnings(),
        });
        write_text_atomic(path, &serde_json::to_string_pretty(&j).unwrap_or_default())?;
    }
    Ok(())
}

fn light_counts(l: &PointLights) -> serde_json::Value {
    json!({ "omni": l.omni.len(), "oriented": l.oriented.len(), "directional": l.directional.len(), "indirect": l.indirect.len(), "volume": l.volume.len(), "total": l.len(), "by_origin": l.origins })
}

/// `out.exr` → `out.partial.exr`.
fn partial_path(out: &Path) -> PathBuf {
    let stem = out.file_stem().and_then(|s| s.to_str()).unwrap_or("out");
    let ext = out.extension().and_then(|s| s.to_str()).unwrap_or("exr");
    out.with_file_name(format!("{stem}.partial.{ext}"))
}

fn check_output_extension(p: &Path) -> Result<()> {
    match p
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
    {
        Some(e) if e == "exr" || e == "png" => Ok(()),
        _ => Err(Error::Other(format!(
            "{}: output must end in .exr or .png",
            p.display()
        ))),
    }
}

/// Writes next to the target and renames, so a failed write never leaves half a file.
fn write_text_atomic(path: &Path, text: &str) -> Result<()> {
    film::write_atomic(path, |tmp| {
        std::fs::write(tmp, text).map_err(|e| Error::io(path, e))
    })
}

fn cmd_compare(a: CompareArgs) -> Result<()> {
    let t = film::read_image(&a.test)?;
    let r = film::read_image(&a.reference)?;
    let s = film::compare_images(&t, &r)?;
    if let Some(path) = &a.heatmap {
        let (tr, rr) = (rgb_of(&t, &a.test)?, rgb_of(&r, &a.reference)?);
        film::write_heatmap(path, &tr, &rr, t.width, t.height, a.heatmap_scale)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&s).unwrap_or_default());
    } else {
        println!("size              {}×{}", s.width, s.height);
        println!("relative RMSE     {:.5}", s.rel_rmse);
        println!("mean rel. error   {:.5}", s.mean_rel_error);
        println!("99th pct error    {:.5}", s.p99_rel_error);
        println!("pixels over 2%    {:.3}%", 100.0 * s.frac_over_2pct);
        println!("brightness bias   {:+.4}%", 100.0 * s.brightness_bias);
    }
    Ok(())
}

fn rgb_of(img: &film::Image, path: &Path) -> Result<Vec<lightcuts::Rgb>> {
    img.rgb()
        .ok_or_else(|| Error::Other(format!("{}: no R, G, B channels", path.display())))
}

fn cmd_info(a: InfoArgs) -> Result<()> {
    let (scene, diag) = load(&a.scene, None, None, None, None)?;
    let lights = lights::from_scene(&scene, &light_options(&a.scene, 0, &scene));
    let mut kinds = std::collections::BTreeMap::<&str, usize>::new();
    for e in &scene.emitters {
        let k = match e {
            lightcuts::emitters::Emitter::Area(_) => "area",
            lightcuts::emitters::Emitter::Point(_) => "point",
            lightcuts::emitters::Emitter::Spot(_) => "spot",
            lightcuts::emitters::Emitter::Projector(_) => "projector",
            lightcuts::emitters::Emitter::Directional(_) => "directional",
            lightcuts::emitters::Emitter::SunSky(_) => "sunsky",
            lightcuts::emitters::Emitter::Environment(_) => "environment",
        };
        *kinds.entry(k).or_default() += 1;
    }
    let (x, y, w, h) = scene.film.window();
    let j = json!({
        "scene": scene.source,
        "shapes": scene.meshes.len(),
        "triangles": scene.triangle_count(),
        "bsdfs": scene.bsdfs.len(),
        "emitters": kinds,
        "point_lights": light_counts(&lights),
        "film": { "width": scene.film.width, "height": scene.film.height, "window": [x, y, w, h] },
        "spp": scene.spp,
        "time_instants": scene.instant_times(),
        "moving_triangles": scene.motion.triangle_count(),
        "integrator": { "type": scene.integrator.kind, "max_depth": scene.integrator.max_depth },
        "media": scene.media.media.iter().map(|m| m.name.clone()).collect::<Vec<_>>(),
        "warnings": diag.warnings().len(),
    });
    if a.json {
        println!("{}", serde_json::to_string_pretty(&j).unwrap_or_default());
    } else {
        println!("scene        {}", scene.source.display());
        println!(
            "shapes       {} ({} triangles)",
            scene.meshes.len(),
            scene.triangle_count()
        );
        println!("bsdfs        {}", scene.bsdfs.len());
        println!(
            "emitters     {}",
            kinds
                .iter()
                .map(|(k, n)| format!("{n} {k}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        println!(
            "point lights {} omni, {} oriented, {} directional, {} indirect, {} volume ({} total)",
            lights.omni.len(),
            lights.oriented.len(),
            lights.directional.len(),
            lights.indirect.len(),
            lights.volume.len(),
            lights.len()
        );
        println!(
            "film         {}×{} (window {w}×{h} at {x},{y}), {} spp",
            scene.film.width, scene.film.height, scene.spp
        );
        println!(
            "integrator   {} (max_depth {})",
            scene.integrator.kind, scene.integrator.max_depth
        );
        if !scene.media.media.is_empty() {
            let names: Vec<&str> = scene.media.media.iter().map(|m| m.name.as_str()).collect();
            println!(
                "media        {} ({}{})",
                names.len(),
                names.join(", "),
                if scene.media.camera.is_some() {
                    "; the camera is in one"
                } else {
                    ""
                }
            );
        }
        let times = scene.instant_times();
        if let (Some(first), Some(last)) = (times.first(), times.last()) {
            println!(
                "time         {} instants, t = {first} .. {last} ({} moving triangles in all)",
                times.len(),
                scene.motion.triangle_count()
            );
        }
        println!("warnings     {}", diag.warnings().len());
    }
    Ok(())
}

fn rep_kind(r: RepKind) -> Representatives {
    match r {
        RepKind::Fixed => Representatives::Fixed,
        RepKind::PerSample => Representatives::PerSample,
        RepKind::Auto => Representatives::Auto,
    }
}
