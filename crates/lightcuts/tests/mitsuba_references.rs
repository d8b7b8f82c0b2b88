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

/// mdlc's light seen directly from more eye samples than gather points: at 4 gather points
/// per pixel the bundled box's lamp has edges in quarter steps of its coverage; the default
/// 32 emission samples (8 per gather point) bring the window around the lamp at least twice
/// as close to Mitsuba's 16384-spp image.
#[test]
fn mdlc_resolves_the_lamps_edges_with_emission_samples() {
    use lightcuts::cuts::ProductOptions;
    use lightcuts::integrators::Mdlc;
    use lightcuts::lights::{self, LightOptions};
    use lightcuts::lighttree::{BuildOptions, LightTrees};
    use lightcuts::scene::{self, LoadOptions};
    let root = common::repo_root();
    let reference = film::read_image(&root.join("scenes/cornell-box/reference.exr"))
        .unwrap_or_else(|e| panic!("{e}"));
    // The lamp (x 105–150, y 31–40 of 256×256) with the ceiling and wall tops around it.
    let (x0, y0, w, h) = (96, 24, 64, 24);
    let opts = LoadOptions {
        width: Some(reference.width),
        height: Some(reference.height),
        crop: Some((x0, y0, w, h)),
        ..Default::default()
    };
    let path = root.join("scenes/cornell-box/scene.xml");
    let scene = scene::load(&path, &opts, &lightcuts::Diagnostics::new(false))
        .unwrap_or_else(|e| panic!("{e}"));
    let lights = lights::from_scene(
        &scene,
        &LightOptions {
            area_samples: 256,
            ..Default::default()
        },
    );
    let trees = LightTrees::build(
        &lights,
        &BuildOptions::agglomerative(scene.bounds.diagonal().length()),
    );
    let want = reference.rgb().unwrap();
    let rel_rmse = |n: Option<u32>| {
        let mut m = Mdlc::new(&lights, &trees, ProductOptions::default(), false);
        m.emission_samples = n;
        let got = common::render_mdlc_with(&scene, &m, 4, 1)
            .image
            .rgb()
            .unwrap();
        let (mut se, mut sum) = (0.0f64, 0.0f64);
        for y in 0..h {
            for x in 0..w {
                let (a, b) = (got[y * w + x], want[(y0 + y) * reference.width + x0 + x]);
                let d = a - b;
                se += (d.r() * d.r() + d.g() * d.g() + d.b() * d.b()) as f64 / 3.0;
                sum += (b.r() + b.g() + b.b()) as f64 / 3.0;
            }
        }
        (se / (w * h) as f64).sqrt() / (sum / (w * h) as f64)
    };
    let (own, more) = (rel_rmse(Some(4)), rel_rmse(None));
    eprintln!("lamp window, mdlc 4 spp: rel. RMSE {own:.4} with the gather points' emission, {more:.4} with 32 emission samples");
    assert!(more <= 0.5 * own, "{more} against {own}");
}
