//! Our brute-force renders against Mitsuba 3 references of the same files (rendered by
//! `scripts/render_references.sh`, `path` integrator with max_depth 2 = direct light only).

mod common;

use lightcuts::film::{self, CompareStats};

fn check_against_reference(
    scene_rel: &str,
    reference_rel: &str,
    spp: u32,
    area_samples: usize,
) -> CompareStats {
    let root = common::repo_root();
    let reference = film::read_image(&root.join(reference_rel)).unwrap_or_else(|e| panic!("{e}"));
    let scene = common::load(
        &root.join(scene_rel),
        &[],
        Some((reference.width, reference.height)),
    );
    let ours = common::render_brute(&scene, spp, area_samples, 0);
    let stats = film::compare_images(&ours, &reference).unwrap_or_else(|e| panic!("{e}"));
    eprintln!("{scene_rel}: {stats:?}");
    stats
}

#[test]
fn bundled_cornell_box_matches_mitsuba_direct_light() {
    let s = check_against_reference(
        "scenes/cornell-box/scene.xml",
        "scenes/cornell-box/reference.exr",
        16,
        1024,
    );
    common::assert_close(&s, 0.02, 0.01, "scenes/cornell-box");
}
