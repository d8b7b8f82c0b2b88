//! Lightcuts against Mitsuba 3's own regression references: the scenes of Mitsuba's render
//! tests (`mitsuba-data/tests/scenes`, in `../shared/scenes/mitsuba3-test-scenes-with-refs`)
//! rendered as they are written — integrator, `max_depth`, film — against the
//! `refs/*_ref_rgb.exr` images Mitsuba rendered from them (32000 spp). Skips when the shared
//! scenes are absent.
//!
//! What these guard: Mitsuba's path length (`max_depth` 2 is direct light; a glass sphere's
//! refraction is a vertex, so behind it nothing is lit), the integrator types (`moment`
//! wrapping `direct` or `path`), and the emitters, BSDFs and textures these scenes use.

mod common;

use lightcuts::film::{self, CompareStats};
use lightcuts::lights::{self, LightOptions};

/// Renders `scene_rel` (under the Mitsuba test scenes) with lightcuts at `spp` and compares it
/// with its reference `refs/<test>_ref_rgb.exr`.
fn against_reference(scene_rel: &str, test: &str, spp: u32) -> Option<CompareStats> {
    let root = common::shared_scenes()?.join("mitsuba3-test-scenes-with-refs/tests/scenes");
    let path = root.join(scene_rel);
    let dir = path.parent().expect("scene in a folder");
    let reference = film::read_image(&dir.join(format!("refs/{test}_ref_rgb.exr")))
        .unwrap_or_else(|e| panic!("{e}"));
    let scene = common::load(&path, &[], None);
    assert_eq!(
        (scene.film.width, scene.film.height),
        (reference.width, reference.height),
        "{scene_rel}: film and reference differ in size"
    );
    let lights = lights::from_scene(
        &scene,
        &LightOptions {
            max_depth: scene.integrator.max_depth,
            ..Default::default()
        },
    );
    let ours = common::render_lightcuts(&scene, &lights, spp);
    let stats = film::compare_images(&ours, &reference).unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "{scene_rel} (max_depth {}, {spp} spp): {stats:?}",
        scene.integrator.max_depth
    );
    Some(stats)
}

/// Mean relative error at most 5% and brightness within 2%: without Mitsuba's path length
/// the glass and rough-glass spheres of `bsdf_spheres` show the lit spheres behind them
/// (mean errors of 7.5% to 230%, brightness +2.5% to +3.9%).
fn assert_matches(scene_rel: &str, test: &str, spp: u32) {
    let Some(s) = against_reference(scene_rel, test, spp) else {
        return;
    };
    common::assert_close(&s, 0.05, 0.02, scene_rel);
}

/// The sphere grid (diffuse, textured, diamond, plastic, rough glass, conductors) under each
/// light of Mitsuba's BSDF tests, `path` with max_depth 2 inside `moment`. The point light's
/// highlights in the near-smooth glass are single-sample spikes: it takes more samples.
#[test]
fn bsdf_spheres_match_mitsubas_references() {
    for (test, spp) in [
        ("test_pointlight", 256),
        ("test_arealight", 64),
        ("test_envmap", 64),
        ("test_constant", 64),
        ("test_textured_diffuse", 64),
    ] {
        assert_matches(&format!("bsdf_spheres/{test}_path.xml"), test, spp);
    }
}

/// `moment` around `direct`: direct light only. The spot projects a de Bruijn pattern
/// (`texture`) onto a wall; ignoring it gave 73% mean error and +128% brightness. Projectors
/// were skipped (black images).
#[test]
fn direct_scenes_match_mitsubas_references() {
    assert_matches("spot_light/test_spot_direct.xml", "test_spot", 64);
    // A projector (fov 165°) casting a constant image and a picture onto a plane.
    assert_matches(
        "projector/test_projector_constant_direct.xml",
        "test_projector_constant",
        64,
    );
    assert_matches(
        "projector/test_projector_textured_direct.xml",
        "test_projector_textured",
        64,
    );
    assert_matches(
        "floating_sphere/test_directional_direct.xml",
        "test_directional",
        64,
    );
    assert_matches(
        "texture_interp/test_texture_interp_direct.xml",
        "test_texture_interp",
        64,
    );
}

/// Two facing mirrors, `path` with max_depth 8: the light between them through up to six
/// reflections, and VPLs for the diffuse bounces.
#[test]
fn infinite_mirrors_match_mitsubas_reference() {
    assert_matches("infinite_mirrors/scene_path.xml", "scene", 64);
}
