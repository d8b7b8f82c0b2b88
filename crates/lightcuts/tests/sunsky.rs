//! The sky end to end: our `sunsky` (Preetham sky, sun off) turned into directional lights and
//! rendered, against Mitsuba 3 rendering the same sky as an `envmap` (the lat-long EXR that
//! `lightcuts sky` writes), on `scenes/sky-check` (`scenes/sky-check/render.sh`; reference
//! `scenes/references/sky-check-envmap.exr`: llvm_ad_rgb, `path` max_depth 2, box filter,
//! 4096 spp, 128×128).

mod common;

use std::sync::atomic::AtomicBool;

use lightcuts::cuts::{CutOptions, Representatives};
use lightcuts::film::{self, RFilter};
use lightcuts::integrators::Lightcuts;
use lightcuts::lights::{self, LightOptions};
use lightcuts::lighttree::{BuildMethod, BuildOptions, LightTrees};
use lightcuts::render::{self, RenderOptions};
use lightcuts::scene::{self, LoadOptions};
use lightcuts::Diagnostics;

#[test]
fn sky_as_directional_lights_matches_mitsuba_rendering_our_sky_exr() {
    let root = common::repo_root();
    let opts = LoadOptions {
        width: Some(128),
        height: Some(128),
        filter: Some(RFilter::Box),
        ..Default::default()
    };
    let scene = scene::load(
        &root.join("scenes/sky-check/scene_sunsky.xml"),
        &opts,
        &Diagnostics::new(true),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let lights = lights::from_scene(&scene, &LightOptions::default());
    // The sky alone (sun_scale 0): every light is one of the sky's.
    assert_eq!(lights.origins.sky, LightOptions::default().env_lights);
    assert_eq!(lights.origins.sun, 0);
    assert_eq!(lights.len(), lights.origins.sky);
    let trees = LightTrees::build(
        &lights,
        &BuildOptions {
            method: BuildMethod::Agglomerative,
            seed: 0,
            scene_diagonal: scene.bounds.diagonal().length(),
        },
    );
    let lc = Lightcuts {
        lights: &lights,
        trees: &trees,
        // Per-sample representatives: a fixed one repeats its error over the whole sky
        // (−0.9% image bias here, +0.2% per sample).
        options: CutOptions {
            representatives: Representatives::PerSample,
            ..Default::default()
        },
    };
    let ropts = RenderOptions {
        spp: 8,
        seed: 1,
        threads: 0,
    };
    let ours = render::render(&scene, &lc, &ropts, &|_, _| {}, &AtomicBool::new(false))
        .unwrap_or_else(|e| panic!("{e}"))
        .image;
    let reference = film::read_image(&root.join("scenes/references/sky-check-envmap.exr"))
        .unwrap_or_else(|e| panic!("{e}"));
    let s = film::compare_images(&ours, &reference).unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "sky-check: mean rel. error {:.4}, bias {:+.4}",
        s.mean_rel_error, s.brightness_bias
    );
    assert!(s.mean_rel_error <= 0.03, "{s:?}");
    assert!(s.brightness_bias.abs() <= 0.01, "{s:?}");
}
