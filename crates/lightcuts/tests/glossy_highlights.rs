//! Sharp glossy highlights of area lights: Veach's MIS scene (Mitsuba 3's
//! `docs/scenes/integrator_direct_both.xml`, in `../shared/scenes/mitsuba3-veach-mis`), whose
//! plates (rough plastic, α 0.005 to 0.1) reflect four spherical lamps, against Mitsuba 3's
//! own render of the same file (`scenes/references/veach-mis-direct.exr`, `path` max_depth 2,
//! 16384 spp, box filter). Skips when the shared scenes are absent.
//!
//! The points an area light becomes are too far apart for the sharpest plates: their
//! highlights of the large lamps come out dotted and too dark, and no cut can help, since the
//! exact sum over the points has the same dots. With the area lights shared with BSDF samples
//! at those plates (`integrators/bsdf_mis.rs`) they converge to Mitsuba's.

mod common;

use lightcuts::cuts::{CutOptions, Representatives};
use lightcuts::film::{self, Image, RFilter};
use lightcuts::integrators::{Brute, Lightcuts};
use lightcuts::lights::{self, LightOptions, PointLights};
use lightcuts::scene::{self, LoadOptions, Scene};
use lightcuts::Diagnostics;

/// The two sharpest plates (y 44..64 of the 192×128 film) where they reflect the two large
/// lamps (x 96..192); the small lamps' highlights, left, are resolved by the points alone.
const CROP: (usize, usize, usize, usize) = (96, 44, 96, 20);

fn scene() -> Option<Scene> {
    let path = common::shared_file("mitsuba3-veach-mis/docs/scenes/integrator_direct_both.xml")?;
    let opts = LoadOptions {
        width: Some(192),
        height: Some(128),
        filter: Some(RFilter::Box),
        crop: Some(CROP),
        ..Default::default()
    };
    Some(scene::load(&path, &opts, &Diagnostics::new(false)).unwrap_or_else(|e| panic!("{e}")))
}

/// The reference's pixels inside [`CROP`].
fn reference() -> Image {
    let path = common::repo_root().join("scenes/references/veach-mis-direct.exr");
    let full = film::read_image(&path).unwrap_or_else(|e| panic!("{e}"));
    let rgb = full.rgb().expect("an RGB reference");
    let (x0, y0, w, h) = CROP;
    let crop: Vec<_> = (y0..y0 + h)
        .flat_map(|y| (x0..x0 + w).map(move |x| (x, y)))
        .map(|(x, y)| rgb[y * full.width + x])
        .collect();
    Image::from_rgb(w, h, &crop)
}

fn point_lights(scene: &Scene, bsdf_samples: u32) -> PointLights {
    lights::from_scene(
        scene,
        &LightOptions {
            area_samples: 1024,
            bsdf_samples,
            ..Default::default()
        },
    )
}

fn lightcuts(scene: &Scene, lights: &PointLights, spp: u32) -> Image {
    let trees = common::light_trees(scene, lights);
    let lc = Lightcuts {
        lights,
        trees: &trees,
        options: CutOptions::default(),
    };
    common::render_with(scene, &lc, spp, 1).image
}

/// With the BSDF samples the plates' brightness is Mitsuba's; with the points alone (1024
/// over four lamps) their highlights of the large lamps are dots (measured, 16 spp: bias
/// −1.0% and mean error 6.2% with BSDF samples, −14.3% and 22.9% without; Mitsuba's
/// reference has 2.8% noise).
#[test]
fn sharp_plates_match_mitsuba_with_bsdf_samples() {
    let Some(scene) = scene() else {
        return;
    };
    let shared = lightcuts(&scene, &point_lights(&scene, 1), 16);
    let alone = lightcuts(&scene, &point_lights(&scene, 0), 16);
    assert_sharing_matches(&shared, &alone, &reference(), "Veach's plates");
}

/// With BSDF samples (`shared`) within 8% mean error and 2% brightness of `reference`, and at
/// most half the error of the points alone (`alone`).
fn assert_sharing_matches(shared: &Image, alone: &Image, reference: &Image, what: &str) {
    let s = film::compare_images(shared, reference).unwrap();
    let a = film::compare_images(alone, reference).unwrap();
    eprintln!("{what} with BSDF samples: {s:?}\npoints alone: {a:?}");
    common::assert_close(&s, 0.08, 0.02, what);
    assert!(
        s.mean_rel_error < 0.5 * a.mean_rel_error,
        "{what}: mean error {} with BSDF samples, {} without",
        s.mean_rel_error,
        a.mean_rel_error
    );
}

/// The cut keeps its error bound with the shared area lights: lightcuts against the exact
/// sum over the same weighted points plus the same BSDF samples (brute force draws them
/// first, as lightcuts does, so both see the same samples).
#[test]
fn lightcuts_matches_brute_force_with_bsdf_samples() {
    let Some(scene) = scene() else {
        return;
    };
    let lights = point_lights(&scene, 1);
    let cut = lightcuts(&scene, &lights, 2);
    let brute = common::render_with(&scene, &Brute { lights: &lights }, 2, 1).image;
    let s = film::compare_images(&cut, &brute).unwrap();
    eprintln!("lightcuts against brute force: {s:?}");
    common::assert_close(&s, 0.01, 0.005, "veach plates");
}

/// The product cut too: `mdlc` against the exact sum over every gather–light pair
/// (`mdlc-brute`), both with the BSDF samples' share at the plates' gather points.
#[test]
fn mdlc_matches_its_exact_sum_with_bsdf_samples() {
    use lightcuts::cuts::ProductOptions;
    use lightcuts::integrators::Mdlc;
    let Some(scene) = scene() else {
        return;
    };
    let lights = point_lights(&scene, 1);
    let trees = common::light_trees(&scene, &lights);
    let render = |exact: bool| {
        let mdlc = Mdlc::new(&lights, &trees, ProductOptions::default(), exact);
        common::render_mdlc_with(&scene, &mdlc, 4, 1).image
    };
    let s = film::compare_images(&render(false), &render(true)).unwrap();
    eprintln!("mdlc against mdlc-brute: {s:?}");
    common::assert_close(&s, 0.01, 0.005, "veach plates, mdlc");
}

/// `scenes/glossy-envmap`: a gold sphere (GGX, α 0.03) filling the view, lit by the shared
/// HDR map (passed by absolute path, as `-D envmap=` would), `None` without the shared
/// scenes.
fn gold_sphere(width: usize, height: usize) -> Option<Scene> {
    let map = common::shared_file(
        "envmaps-hdr/examples/textures/equirectangular/royal_esplanade_1k.hdr",
    )?;
    let path = common::repo_root().join("scenes/glossy-envmap/scene.xml");
    let map = map.to_string_lossy().into_owned();
    Some(common::load(
        &path,
        &[("envmap", &map)],
        Some((width, height)),
    ))
}

fn env_lights(scene: &Scene, bsdf_samples: u32) -> PointLights {
    lights::from_scene(
        scene,
        &LightOptions {
            bsdf_samples,
            ..Default::default()
        },
    )
}

/// The environment's 4096 directional lights, reflected one by one in the gold, are dots
/// (mean error 22.7% at 8 spp against Mitsuba's 16384-spp render,
/// `scenes/references/glossy-envmap-direct.exr`, noise 3.5%); shared with BSDF samples the
/// reflection is Mitsuba's (4.8%), at half the shadow rays (the cluster bound). The BSDF
/// samples' noise is heavy-tailed (the sun): 4 per shading point keep the 8-spp mean
/// within 1%.
#[test]
fn sharp_environment_reflections_match_mitsuba_with_bsdf_samples() {
    let Some(scene) = gold_sphere(96, 96) else {
        return;
    };
    let path = common::repo_root().join("scenes/references/glossy-envmap-direct.exr");
    let reference = film::read_image(&path).unwrap_or_else(|e| panic!("{e}"));
    let shared = lightcuts(&scene, &env_lights(&scene, 4), 8);
    let alone = lightcuts(&scene, &env_lights(&scene, 0), 8);
    assert_sharing_matches(&shared, &alone, &reference, "gold sphere");
}

/// The directional tree's MIS bound keeps the cut's guarantee: lightcuts against brute force
/// over the same shared environment lights and the same BSDF samples. With fixed
/// representatives: the default draws directional ones per sample, from the stream the BSDF
/// samples draw from, so brute force's later BSDF samples would differ (8% apart at 2 spp,
/// the BSDF samples' noise).
#[test]
fn lightcuts_matches_brute_force_on_environment_reflections() {
    let Some(scene) = gold_sphere(32, 32) else {
        return;
    };
    let lights = env_lights(&scene, 1);
    let trees = common::light_trees(&scene, &lights);
    let lc = Lightcuts {
        lights: &lights,
        trees: &trees,
        options: CutOptions {
            representatives: Representatives::Fixed,
            ..CutOptions::default()
        },
    };
    let cut = common::render_with(&scene, &lc, 2, 1).image;
    let brute = common::render_with(&scene, &Brute { lights: &lights }, 2, 1).image;
    let s = film::compare_images(&cut, &brute).unwrap();
    eprintln!("lightcuts against brute force: {s:?}");
    common::assert_close(&s, 0.01, 0.005, "gold sphere");
}
