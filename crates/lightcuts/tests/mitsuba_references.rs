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

/// The bundled box's lamp against Mitsuba's 16384-spp image. Eye samples that fill no grid
/// still cover every pixel (its edge rows' means within 6%), and the light seen directly
/// from more eye samples than are shaded: at 4 spp the lamp has edges in quarter steps of
/// its coverage; the default 32 emission samples (8 per shaded sample) bring the window
/// around the lamp at least twice as close, with mdlc (gather points) and with lightcuts (a
/// cut per eye sample).
#[test]
fn the_lamps_edges_match_mitsuba_with_even_strata_and_emission_samples() {
    use lightcuts::cuts::{CutOptions, ProductOptions};
    use lightcuts::integrators::{Lightcuts, Mdlc};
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
    let mut scene = scene::load(&path, &opts, &lightcuts::Diagnostics::new(false))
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
    let rel_rmse = |got: Vec<lightcuts::color::Rgb>| {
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
    // 8 eye samples fill no grid (3 × 3 has 9 cells): N-rooks strata, so that every part of
    // a pixel is sampled. Before, the grid's last cell went unsampled in every pixel, and over
    // 16 seeds the lamp's top-edge row came out 23.7% too dark, its bottom-edge row 5.9% too
    // bright.
    let row_mean = |img: &[lightcuts::color::Rgb], stride: usize, y: usize, x: usize| {
        (x..x + 40)
            .map(|x| img[y * stride + x].luminance() as f64)
            .sum::<f64>()
            / 40.0
    };
    scene.film.emission_samples = Some(8);
    let lc = Lightcuts {
        lights: &lights,
        trees: &trees,
        options: CutOptions::default(),
    };
    let mut sum = vec![lightcuts::color::Rgb::ZERO; w * h];
    for seed in 1..=16 {
        let img = common::render_with(&scene, &lc, 8, seed)
            .image
            .rgb()
            .unwrap();
        sum.iter_mut()
            .zip(img)
            .for_each(|(s, v)| *s += v * (1.0 / 16.0));
    }
    for y in [31, 40] {
        let (got, ref_) = (
            row_mean(&sum, w, y - y0, 12),
            row_mean(&want, reference.width, y, x0 + 12),
        );
        let bias = got / ref_ - 1.0;
        eprintln!("lamp edge row {y}, lightcuts 8 spp × 16 seeds: {bias:+.4} against Mitsuba");
        assert!(bias.abs() <= 0.06, "row {y}: {bias:+.4}");
    }
    for integrator in ["mdlc", "lightcuts"] {
        let mut errors = Vec::new();
        for n in [Some(4), None] {
            scene.film.emission_samples = n;
            let img = if integrator == "mdlc" {
                let m = Mdlc::new(&lights, &trees, ProductOptions::default(), false);
                common::render_mdlc_with(&scene, &m, 4, 1).image
            } else {
                let lc = Lightcuts {
                    lights: &lights,
                    trees: &trees,
                    options: CutOptions::default(),
                };
                common::render_with(&scene, &lc, 4, 1).image
            };
            errors.push(rel_rmse(img.rgb().unwrap()));
        }
        let (own, more) = (errors[0], errors[1]);
        eprintln!("lamp window, {integrator} 4 spp: rel. RMSE {own:.4} with the shaded samples' emission, {more:.4} with 32 emission samples");
        assert!(more <= 0.5 * own, "{integrator}: {more} against {own}");
    }
}

/// `scenes/NAME/scene.xml` by brute force (32 spp, 128 area samples) against
/// `scenes/references/NAME-direct.exr`: mean relative error ≤ 2.5%, bias within 1% (the
/// references' own noise: 0.5–0.7% relative RMSE, 2.4% for principled's few pixels of a light
/// seen through rough glass).
fn matches_at_32_spp(name: &str) {
    let scene = format!("scenes/{name}/scene.xml");
    let s = check_against_reference(
        &scene,
        &format!("scenes/references/{name}-direct.exr"),
        32,
        128,
    );
    common::assert_close(&s, 0.025, 0.01, &scene);
}

/// Mitsuba's `orthographic` sensor (`scenes/orthographic`: parallel rays from a 6 m sensor
/// plane, `to_world` scaled by 3), against its 16384-spp render. Before the sensor existed the
/// file loaded with a warning as a perspective camera: another picture altogether.
#[test]
fn orthographic_sensor_matches_mitsuba() {
    matches_at_32_spp("orthographic");
}

/// Mitsuba's `shapegroup` and `instance` (`scenes/instances`: one group of an OBJ gem, a
/// sphere and a disk, placed four times, once mirrored), against its 16384-spp render.
/// Before, the instances were left out with a warning.
#[test]
fn instances_match_mitsuba() {
    matches_at_32_spp("instances");
}

/// Mitsuba's `principled` (`scenes/principled`: five spheres and the floor, each showing
/// other lobes — retro-reflection, metal, clearcoat, sheen with flatness, anisotropic tinted
/// specular — and a rough-glass pane lit from behind), against its 16384-spp render. Before, `principled` fell back to a grey
/// diffuse with a warning.
#[test]
fn principled_bsdf_matches_mitsuba() {
    matches_at_32_spp("principled");
}

/// Anisotropic lobes oriented as Mitsuba's, along ∂p/∂u (`scenes/anisotropic`: a brushed
/// sphere with its pole towards the camera, a principled one on its side, a cylinder, a
/// brushed floor), against its 16384-spp render. With the tangent of an arbitrary frame
/// around the normal (before 2026-12-24) the sphere's radial streaks came out vertical:
/// 185% mean error, −2.0% bias.
#[test]
fn anisotropic_lobes_follow_dp_du_as_in_mitsuba() {
    matches_at_32_spp("anisotropic");
}

/// Mitsuba's reconstruction filters with negative lobes, `mitchell` and `lanczos`, on the
/// checkered floor of `scenes/orthographic` (`-D rfilter=..`), against Mitsuba's 16384-spp
/// renders with the same filter: relative RMSE at most 3%, and a mean relative error under
/// half that of our box render against the same reference (the ringing at the checker edges
/// is what differs: box gives 6.0% against mitchell's, 16.9% against lanczos'; lanczos' own
/// 32-spp noise keeps its RMSE near half the box's, so the per-pixel error is the test).
#[test]
fn negative_lobed_filters_match_mitsuba() {
    let root = common::repo_root();
    let path = root.join("scenes/orthographic/scene.xml");
    let render = |filter: &str| {
        let scene = common::load(&path, &[("rfilter", filter)], None);
        common::render_brute(&scene, 32, 128, 0)
    };
    let boxed = render("box");
    for filter in ["mitchell", "lanczos"] {
        let reference =
            film::read_image(&root.join(format!("scenes/references/orthographic-{filter}.exr")))
                .unwrap_or_else(|e| panic!("{e}"));
        let ours = film::compare_images(&render(filter), &reference).unwrap();
        let with_box = film::compare_images(&boxed, &reference).unwrap();
        eprintln!("{filter}: ours {ours:?}\n  box {with_box:?}");
        assert!(
            ours.rel_rmse <= 0.03,
            "{filter}: relative RMSE {}",
            ours.rel_rmse
        );
        assert!(
            ours.mean_rel_error < 0.5 * with_box.mean_rel_error,
            "{filter}: {} is not well below the box filter's {}",
            ours.mean_rel_error,
            with_box.mean_rel_error
        );
        assert!(
            ours.brightness_bias.abs() <= 0.01,
            "{filter}: bias {}",
            ours.brightness_bias
        );
    }
}
