//! The sky end to end: our `sunsky` (Preetham sky, sun off) turned into directional lights and
//! rendered, against Mitsuba 3 rendering the same sky as an `envmap` (the lat-long EXR that
//! `lightcuts sky` writes), on `scenes/sky-check` (`scenes/sky-check/render.sh`; reference
//! `scenes/references/sky-check-envmap.exr`: llvm_ad_rgb, `path` max_depth 2, box filter,
//! 4096 spp, 128×128); and the room lit only by that kind of sky through its windows
//! (`scenes/sky-room`, `scripts/sky_room_reference.sh`).

mod common;

use lightcuts::film::{self, RFilter};
use lightcuts::lights::{self, LightOptions};
use lightcuts::scene::{self, LoadOptions};
use lightcuts::Diagnostics;

/// Lightcuts with default options over the scene's own lights, at `size` with a box filter.
fn render_lightcuts(
    path: &std::path::Path,
    size: usize,
    spp: u32,
) -> (lights::PointLights, film::Image) {
    let opts = LoadOptions {
        width: Some(size),
        height: Some(size),
        filter: Some(RFilter::Box),
        ..Default::default()
    };
    let scene = scene::load(path, &opts, &Diagnostics::new(true)).unwrap_or_else(|e| panic!("{e}"));
    let lights = lights::from_scene(&scene, &LightOptions::default());
    let image = common::render_lightcuts(&scene, &lights, spp);
    (lights, image)
}

fn compare(ours: &film::Image, reference: &str) -> film::CompareStats {
    let reference =
        film::read_image(&common::repo_root().join(reference)).unwrap_or_else(|e| panic!("{e}"));
    film::compare_images(ours, &reference).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn room_lit_by_the_sky_through_its_windows_matches_mitsuba() {
    let path = common::repo_root().join("scenes/sky-room/scene.xml");
    let (lights, ours) = render_lightcuts(&path, 64, 16);
    assert_eq!(lights.origins.env, lights.len());
    let s = compare(&ours, "scenes/references/sky-room-direct.exr");
    eprintln!(
        "sky-room: mean rel. error {:.4}, bias {:+.4}",
        s.mean_rel_error, s.brightness_bias
    );
    assert!(s.mean_rel_error <= 0.03, "{s:?}");
    assert!(s.brightness_bias.abs() <= 0.01, "{s:?}");
}

#[test]
fn sky_as_directional_lights_matches_mitsuba_rendering_our_sky_exr() {
    let path = common::repo_root().join("scenes/sky-check/scene_sunsky.xml");
    let (lights, ours) = render_lightcuts(&path, 128, 8);
    // The sky alone (sun_scale 0): every light is one of the sky's.
    assert_eq!(lights.origins.sky, LightOptions::default().env_lights);
    assert_eq!(lights.origins.sun, 0);
    assert_eq!(lights.len(), lights.origins.sky);
    // Default (auto) representatives: per sample for these directional lights; a fixed one
    // repeats its error over the whole sky (−0.9% image bias here, +0.2% per sample).
    let s = compare(&ours, "scenes/references/sky-check-envmap.exr");
    eprintln!(
        "sky-check: mean rel. error {:.4}, bias {:+.4}",
        s.mean_rel_error, s.brightness_bias
    );
    assert!(s.mean_rel_error <= 0.03, "{s:?}");
    assert!(s.brightness_bias.abs() <= 0.01, "{s:?}");
}
