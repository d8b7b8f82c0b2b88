//! Every public scene under `../shared/scenes` either loads, or fails with a message naming
//! what is unsupported. The supported ones also render a tiny image with finite pixels.

mod common;

use lightcuts::scene::{self, LoadOptions};
use lightcuts::Diagnostics;

/// Scenes we load fully, with what the loader must warn about (unsupported parts).
const SUPPORTED: &[(&str, &[&str])] = &[
    ("bitterli-cornell-box/scenes/cornell-box/scene.xml", &[]),
    ("bitterli-staircase2/staircase2/scene.xml", &[]),
    ("bitterli-staircase2/staircase2/scene_mi3.xml", &[]),
    ("bitterli-veach-bidir/scenes/veach-bidir/scene.xml", &[]),
    ("bitterli-veach-mis/scenes/veach-mis/scene.xml", &[]),
    ("mitsuba3-cbox/scenes/cbox/cbox.xml", &[]),
    ("mitsuba3-cbox/scenes/cbox/cbox-rgb.xml", &[]),
    ("mitsuba3-cbox/scenes/cbox/cbox-spectral.xml", &[]),
    ("mitsuba3-matpreview/scenes/matpreview/matpreview.xml", &[]),
    ("mitsuba3-veach-mis/docs/scenes/integrator_direct_both.xml", &[]),
    ("mitsuba3-test-scenes-with-refs/tests/scenes/bsdf_spheres/test_arealight_path.xml", &[]),
    ("mitsuba3-test-scenes-with-refs/tests/scenes/bsdf_spheres/test_pointlight_path.xml", &[]),
    ("mitsuba3-test-scenes-with-refs/tests/scenes/bsdf_spheres/test_envmap_path.xml", &[]),
    ("mitsuba3-test-scenes-with-refs/tests/scenes/bsdf_spheres/test_constant_path.xml", &[]),
    ("mitsuba3-test-scenes-with-refs/tests/scenes/bsdf_spheres/test_textured_diffuse_path.xml", &[]),
    ("mitsuba3-test-scenes-with-refs/tests/scenes/floating_sphere/test_directional_direct.xml", &[]),
    ("mitsuba3-test-scenes-with-refs/tests/scenes/infinite_mirrors/scene_path.xml", &[]),
    ("mitsuba3-test-scenes-with-refs/tests/scenes/projector/test_projector_constant_direct.xml", &[]),
    ("mitsuba3-test-scenes-with-refs/tests/scenes/spot_light/test_spot_direct.xml", &[]),
    ("mitsuba3-test-scenes-with-refs/tests/scenes/texture_interp/test_texture_interp_direct.xml", &[]),
    ("mitsuba3-test-scenes-with-refs/tests/scenes/various_emitters/test_various_emitters_ptracer.xml", &[]),
];

#[test]
fn supported_shared_scenes_load_and_render() {
    let Some(root) = common::shared_scenes() else {
        return;
    };
    for (rel, expected_warnings) in SUPPORTED {
        let path = root.join(rel);
        let diag = Diagnostics::new(false);
        let opts = LoadOptions {
            width: Some(24),
            height: Some(16),
            ..Default::default()
        };
        let scene = scene::load(&path, &opts, &diag).unwrap_or_else(|e| panic!("{rel}: {e}"));
        let warnings = diag.warnings();
        for w in *expected_warnings {
            assert!(
                warnings.iter().any(|m| m.contains(w)),
                "{rel}: expected a warning about {w}, got {warnings:?}"
            );
        }
        if expected_warnings.is_empty() {
            assert!(
                warnings.is_empty(),
                "{rel}: unexpected warnings {warnings:?}"
            );
        }
        let img = common::render_brute(&scene, 1, 16, 0);
        let rgb = img.rgb().expect("rgb channels");
        assert!(
            rgb.iter().all(|c| c.is_finite()),
            "{rel}: non-finite pixels"
        );
        eprintln!(
            "{rel}: {} shapes, {} triangles, ok",
            scene.meshes.len(),
            scene.triangle_count()
        );
    }
}

/// A real scene with an unsupported part fails under --strict, naming the plugin, file and
/// line: Mitsuba's projector test scene with its integrator switched, as Mitsuba's tests do
/// (`-D integrator=..`), to ambient occlusion, which is not light transport.
#[test]
fn unsupported_parts_fail_under_strict_naming_the_plugin() {
    let Some(root) = common::shared_scenes() else {
        return;
    };
    let path = root.join(
        "mitsuba3-test-scenes-with-refs/tests/scenes/projector/test_projector_constant_direct.xml",
    );
    let opts = LoadOptions {
        defines: vec![("integrator".into(), "ao".into())],
        ..Default::default()
    };
    let err = scene::load(&path, &opts, &Diagnostics::new(true))
        .err()
        .expect("strict load must fail");
    let msg = err.to_string();
    assert!(
        msg.contains(r#"<integrator type="ao">"#)
            && msg.contains("test_projector_constant_direct.xml:8:"),
        "{msg}"
    );
    // Without --strict the same file loads, with the warning.
    let diag = Diagnostics::new(false);
    scene::load(&path, &opts, &diag).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        diag.warnings().iter().any(|w| w.contains("ao")),
        "{:?}",
        diag.warnings()
    );
}
