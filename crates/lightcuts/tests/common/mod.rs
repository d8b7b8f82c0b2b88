//! Helpers shared by the integration tests (included with `mod common;`).
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

use lightcuts::film::Image;
use lightcuts::integrators::{Brute, Integrator};
use lightcuts::lights::{self, LightOptions};
use lightcuts::render::{self, RenderOptions, RenderOutput};
use lightcuts::scene::{self, LoadOptions, Scene};
use lightcuts::Diagnostics;

pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The public test scenes, from `LIGHTCUTS_SCENES` or `../shared/scenes` beside the repo.
/// `None` (with a message) when absent, so such tests skip rather than fail.
pub fn shared_scenes() -> Option<PathBuf> {
    let dir = std::env::var_os("LIGHTCUTS_SCENES")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo_root().join("../shared/scenes"));
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "skipping: shared scenes not found at {} (set LIGHTCUTS_SCENES)",
            dir.display()
        );
        None
    }
}

/// A file under the shared scenes, `None` (with a message) when it or the folder is absent.
pub fn shared_file(relative: &str) -> Option<PathBuf> {
    let path = shared_scenes()?.join(relative);
    if path.is_file() {
        Some(path)
    } else {
        eprintln!("skipping: {} not found", path.display());
        None
    }
}

pub fn load(
    path: &std::path::Path,
    defines: &[(&str, &str)],
    size: Option<(usize, usize)>,
) -> Scene {
    let diag = Diagnostics::new(false);
    let opts = LoadOptions {
        defines: defines
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect(),
        width: size.map(|s| s.0),
        height: size.map(|s| s.1),
        filter: None,
        crop: None,
        time_samples: None,
    };
    scene::load(path, &opts, &diag).unwrap_or_else(|e| panic!("{e}"))
}

/// Panics unless an image's mean relative error is at most `mean` and its brightness bias
/// within ±`bias` of the reference (`what` names it in the message).
pub fn assert_close(s: &lightcuts::film::CompareStats, mean: f64, bias: f64, what: &str) {
    assert!(
        s.mean_rel_error <= mean,
        "{what}: mean relative error {} > {mean}",
        s.mean_rel_error
    );
    assert!(
        s.brightness_bias.abs() <= bias,
        "{what}: brightness bias {} beyond ±{bias}",
        s.brightness_bias
    );
}

/// `spp` samples per pixel, this seed, every core.
fn all_cores(spp: u32, seed: u64) -> RenderOptions {
    RenderOptions {
        spp,
        seed,
        threads: 0,
    }
}

/// Renders the scene's window with `integrator` (all cores), panicking on error.
pub fn render_with(
    scene: &Scene,
    integrator: &dyn Integrator,
    spp: u32,
    seed: u64,
) -> RenderOutput {
    let opts = all_cores(spp, seed);
    render::render(
        scene,
        integrator,
        &opts,
        &|_, _| {},
        &AtomicBool::new(false),
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// Renders the scene's window with multidimensional lightcuts (all cores; one cut per pixel),
/// panicking on error.
pub fn render_mdlc_with(
    scene: &Scene,
    mdlc: &lightcuts::integrators::Mdlc,
    spp: u32,
    seed: u64,
) -> RenderOutput {
    let opts = all_cores(spp, seed);
    render::render_pixels(scene, mdlc, &opts, &|_, _| {}, &AtomicBool::new(false))
        .unwrap_or_else(|e| panic!("{e}"))
}

pub fn render_brute(scene: &Scene, spp: u32, area_samples: usize, threads: usize) -> Image {
    let lights = lights::from_scene(
        scene,
        &LightOptions {
            area_samples,
            seed: 0,
            ..Default::default()
        },
    );
    let integrator = Brute { lights: &lights };
    let opts = RenderOptions {
        spp,
        seed: 1,
        threads,
    };
    render::render(
        scene,
        &integrator,
        &opts,
        &|_, _| {},
        &AtomicBool::new(false),
    )
    .unwrap_or_else(|e| panic!("{e}"))
    .image
}

/// A generated room (`lightcuts generate room`) written to a temp file and loaded, with its
/// point lights and default light trees.
pub fn generated_room(
    opts: &lightcuts::generate::RoomOptions,
) -> (Scene, lights::PointLights, lightcuts::lighttree::LightTrees) {
    use lightcuts::lighttree::{BuildOptions, LightTrees};
    let dir = std::env::temp_dir().join(format!(
        "lightcuts-room-{}-{}-{}",
        opts.kind.name(),
        opts.lights,
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("room.xml");
    lightcuts::generate::write_room_file(&path, opts).unwrap();
    let scene = scene::load(&path, &LoadOptions::default(), &Diagnostics::new(true))
        .unwrap_or_else(|e| panic!("{e}"));
    let lights = lights::from_scene(&scene, &LightOptions::default());
    let trees = LightTrees::build(
        &lights,
        &BuildOptions::agglomerative(scene.bounds.diagonal().length()),
    );
    (scene, lights, trees)
}

/// Lightcuts with the default options (trees, cuts, `auto` representatives) over `lights`.
pub fn render_lightcuts(scene: &Scene, lights: &lights::PointLights, spp: u32) -> Image {
    use lightcuts::cuts::CutOptions;
    use lightcuts::integrators::Lightcuts;
    let trees = light_trees(scene, lights);
    let lc = Lightcuts {
        lights,
        trees: &trees,
        options: CutOptions::default(),
    };
    render_with(scene, &lc, spp, 1).image
}

/// The default light trees (agglomerative, seed 0) of `lights` in `scene`.
pub fn light_trees(
    scene: &Scene,
    lights: &lights::PointLights,
) -> lightcuts::lighttree::LightTrees {
    lightcuts::lighttree::LightTrees::build(
        lights,
        &lightcuts::lighttree::BuildOptions::agglomerative(scene.bounds.diagonal().length()),
    )
}

/// A lightcut at `sp` (with no BSDF samples beside it), asserting that its error against the
/// exact sum `exact` stays within the sum of its clusters' bounds; `at` names the point in
/// the message.
#[allow(clippy::too_many_arguments)]
pub fn cut_within_its_bound(
    scene: &Scene,
    lights: &lightcuts::lights::PointLights,
    trees: &lightcuts::lighttree::LightTrees,
    sp: &lightcuts::integrators::ShadingPoint,
    opts: &lightcuts::cuts::CutOptions,
    exact: lightcuts::color::Rgb,
    rng: &mut lightcuts::math::sampling::Rng,
    at: &str,
) -> lightcuts::cuts::CutResult {
    let mut st = lightcuts::integrators::SampleStats::default();
    let cut = lightcuts::cuts::lightcut(
        scene,
        lights,
        trees,
        sp,
        opts,
        lightcuts::color::Rgb::ZERO,
        rng,
        &mut st,
    );
    let err = (cut.value.luminance() - exact.luminance()).abs();
    assert!(
        err <= cut.bound_sum * 1.0001 + 1e-6,
        "error {err} exceeds the bound sum {} at {at}",
        cut.bound_sum
    );
    cut
}
