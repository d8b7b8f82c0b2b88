//! Multidimensional Lightcuts against the exact sum over all of its gather–light pairs (the
//! same gather points, `mdlc-brute`), with anti-aliasing (a tent filter wider than the pixel,
//! many samples), depth of field (`thinlens`), motion blur (instants) and a participating
//! medium, and against Mitsuba 3 on the DoF and smoke scenes.

mod common;

use std::path::Path;

use lightcuts::cuts::{ProductOptions, RefineRule};
use lightcuts::film::{self, CompareStats, Image, RFilter};
use lightcuts::generate::{write_room_file, LightKind, RoomOptions};
use lightcuts::integrators::Mdlc;
use lightcuts::lights::{self, LightOptions, PointLights};
use lightcuts::lighttree::{BuildOptions, LightTrees};
use lightcuts::render::RenderStats;
use lightcuts::scene::{self, LoadOptions, Scene};
use lightcuts::Diagnostics;

fn load(path: &Path, opts: &LoadOptions, area_samples: usize) -> (Scene, PointLights, LightTrees) {
    let scene = scene::load(path, opts, &Diagnostics::new(false)).unwrap_or_else(|e| panic!("{e}"));
    let lights = lights::from_scene(
        &scene,
        &LightOptions {
            area_samples,
            ..Default::default()
        },
    );
    let trees = LightTrees::build(
        &lights,
        &BuildOptions::agglomerative(scene.bounds.diagonal().length()),
    );
    (scene, lights, trees)
}

fn render_mdlc(
    (scene, lights, trees): &(Scene, PointLights, LightTrees),
    spp: u32,
    options: ProductOptions,
    exact: bool,
) -> (Image, RenderStats) {
    let mdlc = Mdlc::new(lights, trees, options, exact);
    let out = common::render_mdlc_with(scene, &mdlc, spp, 3);
    (out.image, out.stats)
}

fn compare(test: &Image, reference: &Image) -> CompareStats {
    film::compare_images(test, reference).unwrap_or_else(|e| panic!("{e}"))
}

/// The generated mixed room (point, spot, area lights and a sun; a glossy plastic and a rough
/// metal among its materials), 64×48 with a tent filter, a 24×18 crop.
fn mixed_room() -> (Scene, PointLights, LightTrees) {
    mixed_room_seeded(0)
}

/// [`mixed_room`] generated with `seed` (its lights' placement and kinds).
fn mixed_room_seeded(seed: u64) -> (Scene, PointLights, LightTrees) {
    let dir = std::env::temp_dir().join(format!("lightcuts-mdlc-room-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("room{seed}.xml"));
    let room = RoomOptions {
        lights: 200,
        kind: LightKind::Mixed,
        seed,
        ..Default::default()
    };
    write_room_file(&path, &room).unwrap();
    let opts = LoadOptions {
        width: Some(64),
        height: Some(48),
        filter: Some(RFilter::Tent { radius: 1.0 }),
        crop: Some((18, 12, 24, 18)),
        ..Default::default()
    };
    load(&path, &opts, 256)
}

/// The bundled depth-of-field scene (thinlens), at its own 96×64 or smaller.
fn dof_scene(size: Option<(usize, usize)>) -> (Scene, PointLights, LightTrees) {
    let path = common::repo_root().join("scenes/dof-spheres/scene.xml");
    let opts = LoadOptions {
        width: size.map(|s| s.0),
        height: size.map(|s| s.1),
        ..Default::default()
    };
    load(&path, &opts, 512)
}

/// Checks mdlc at the default threshold (0.8%) against the exact pairs: mean
/// relative error ≤ 1% and ≤ 1% of pixels over 2% (issue 5); also at the paper's 2% (mean
/// only); returns the stats of the default render.
fn check_against_exact(s: &(Scene, PointLights, LightTrees), spp: u32, what: &str) -> RenderStats {
    let (exact, exact_stats) = render_mdlc(s, spp, ProductOptions::default(), true);
    let (cut, stats) = render_mdlc(s, spp, ProductOptions::default(), false);
    let c = compare(&cut, &exact);
    let paper = ProductOptions {
        max_error: 0.02,
        ..Default::default()
    };
    let (cut2, _) = render_mdlc(s, spp, paper, false);
    let c2 = compare(&cut2, &exact);
    let m = stats.mdlc.clone().unwrap();
    eprintln!(
        "{what}: default: mean {:.4} over-2% {:.4} bias {:+.4}; 2%: mean {:.4} over-2% {:.4}; gather points/px {:.1}, \
         pairs/px {:.0}, cut {:.1}, evaluated {:.2e}; cpu s mdlc {:.2} exact {:.2}",
        c.mean_rel_error,
        c.frac_over_2pct,
        c.brightness_bias,
        c2.mean_rel_error,
        c2.frac_over_2pct,
        m.gather_points_per_pixel,
        m.pairs_per_pixel,
        m.avg_cut_size,
        m.fraction_pairs_evaluated,
        stats.cpu_seconds,
        exact_stats.cpu_seconds
    );
    assert!(
        c.mean_rel_error <= 0.01 && c.frac_over_2pct <= 0.01,
        "{what} at the default threshold: {c:?}"
    );
    assert!(c2.mean_rel_error <= 0.01, "{what} at 2%: {c2:?}");
    // No systematic error: representatives shared by many pairs once made one (see
    // `mdlc_matches_exact_pairs_with_all_effects`).
    assert!(c.brightness_bias.abs() <= 0.005, "{what}: bias {c:?}");
    // The cut evaluates a small share of the pairs.
    assert!(m.fraction_pairs_evaluated < 0.05, "{m:?}");
    stats
}

#[test]
fn mdlc_matches_exact_pairs_with_antialiasing() {
    let s = mixed_room();
    let stats = check_against_exact(&s, 64, "mixed room, tent filter, 64 spp");
    let m = stats.mdlc.unwrap();
    // Every eye sample hits something inside the room.
    assert!(m.gather_points_per_pixel > 63.0, "{m:?}");
}

#[test]
fn mdlc_matches_exact_pairs_with_depth_of_field() {
    let s = dof_scene(Some((48, 32)));
    check_against_exact(&s, 32, "dof-spheres 48×32, 32 spp");
}

/// The angular rule (refine the cluster that looks larger from the other) against always
/// refining the light tree: fewer pair nodes for the same threshold, same accuracy class.
#[test]
fn refinement_rule_shrinks_the_cut() {
    for (s, spp, what) in [
        (mixed_room(), 32, "mixed room"),
        (dof_scene(Some((48, 32))), 32, "dof-spheres"),
    ] {
        let (_, angular) = render_mdlc(&s, spp, ProductOptions::default(), false);
        let light_first = ProductOptions {
            rule: RefineRule::AlwaysLight,
            ..Default::default()
        };
        let (_, always) = render_mdlc(&s, spp, light_first, false);
        let (a, b) = (angular.mdlc.unwrap(), always.mdlc.unwrap());
        eprintln!(
            "{what}: cut angular {:.1} always-light {:.1}; shadow rays/px {:.1} vs {:.1}",
            a.avg_cut_size, b.avg_cut_size, a.shadow_rays_per_pixel, b.shadow_rays_per_pixel
        );
        assert!(
            a.avg_cut_size < 0.95 * b.avg_cut_size,
            "{what}: {a:?} vs {b:?}"
        );
    }
}

/// Depth of field against Mitsuba 3 (`path`, max_depth 2, thinlens, box filter, 65536 spp;
/// `scripts/dof_reference.sh`).
#[test]
fn mdlc_depth_of_field_matches_mitsuba() {
    let root = common::repo_root();
    let reference = film::read_image(&root.join("scenes/references/dof-spheres-direct.exr"))
        .unwrap_or_else(|e| panic!("{e}"));
    let s = dof_scene(Some((reference.width, reference.height)));
    let (ours, _) = render_mdlc(&s, 64, ProductOptions::default(), false);
    let c = compare(&ours, &reference);
    eprintln!("dof-spheres vs Mitsuba: {c:?}");
    assert!(c.mean_rel_error <= 0.03, "{c:?}");
    assert!(c.brightness_bias.abs() <= 0.01, "{c:?}");
}

/// A bundled scene at a given size and window (`LoadOptions` as the CLI would set them).
fn bundled(name: &str, opts: LoadOptions, area_samples: usize) -> (Scene, PointLights, LightTrees) {
    let path = common::repo_root().join(format!("scenes/{name}/scene.xml"));
    load(&path, &opts, area_samples)
}

/// Motion blur: the spinning wheel with its moving point and spot lights, 32 instants. Each
/// gather point pairs only with the lights present at its instant (the per-instant
/// representatives of the light trees), so the pairs per pixel are fewer than gather points ×
/// all lights.
#[test]
fn mdlc_matches_exact_pairs_with_motion_blur() {
    let s = bundled(
        "motion-wheel",
        LoadOptions {
            width: Some(64),
            height: Some(48),
            crop: Some((24, 14, 16, 12)),
            time_samples: Some(32),
            ..Default::default()
        },
        1024,
    );
    assert_eq!(s.0.instants(), 32);
    let stats = check_against_exact(&s, 32, "motion-wheel 16×12 window, 32 instants, 32 spp");
    let m = stats.mdlc.unwrap();
    // The moving point and spot light exist once per instant (32 copies each), the static
    // lights always: a gather point pairs with all − 2·31 of them.
    let present = s.1.present_per_instant();
    assert!(
        present.iter().all(|&n| n as usize == s.1.len() - 62),
        "{present:?}"
    );
    let expect = m.gather_points_per_pixel * (s.1.len() - 62) as f64;
    assert!((m.pairs_per_pixel - expect).abs() <= 1e-6 * expect, "{m:?}");
}

/// Every effect at once on the wheel: anti-aliasing, depth of field (thinlens), fog (the
/// sensor's medium: volume gather points) and motion blur (256 instants), 64 spp. Moving
/// lights and volume points together: static clusters' build-time representatives, shared
/// by every pair and pixel, made a −1.1% bias in this window (mean error 1.09%) before they
/// were drawn per pair (`--representatives fixed` still shows it).
#[test]
fn mdlc_matches_exact_pairs_with_all_effects() {
    // `scenes/motion-wheel/all-effects.xml`: scene.xml with thinlens and fog
    // (scripts/motion_wheel.py writes both).
    let path = common::repo_root().join("scenes/motion-wheel/all-effects.xml");
    let s = load(
        &path,
        &LoadOptions {
            width: Some(128),
            height: Some(96),
            crop: Some((60, 39, 8, 6)),
            time_samples: Some(256),
            ..Default::default()
        },
        4096,
    );
    let stats = check_against_exact(
        &s,
        64,
        "motion-wheel 8×6 window, DoF + fog + 256 instants, 64 spp",
    );
    // Volume points besides the surface ones.
    assert!(stats.mdlc.unwrap().gather_points_per_pixel > 100.0);
}

/// Participating media: the smoke box (a cube of homogeneous smoke behind a null boundary),
/// whose gather points include points sampled in the smoke along each eye ray.
#[test]
fn mdlc_matches_exact_pairs_in_a_medium() {
    let s = bundled(
        "smoke-box",
        LoadOptions {
            width: Some(64),
            height: Some(64),
            crop: Some((20, 26, 16, 16)),
            filter: Some(RFilter::Box),
            ..Default::default()
        },
        512,
    );
    let stats = check_against_exact(&s, 16, "smoke-box 16×16 window, 16 spp");
    let m = stats.mdlc.unwrap();
    // More gather points than eye samples: the volume points in the smoke.
    assert!(m.gather_points_per_pixel > 17.0, "{m:?}");
}

/// The smoke box against Mitsuba 3 `volpath` (max_depth 2: direct light and single scattering,
/// 16384 spp; `scripts/smoke_box_reference.sh`).
#[test]
fn mdlc_smoke_box_matches_mitsuba_volpath() {
    let root = common::repo_root();
    let reference = film::read_image(&root.join("scenes/references/smoke-box-direct.exr"))
        .unwrap_or_else(|e| panic!("{e}"));
    let s = bundled(
        "smoke-box",
        LoadOptions {
            width: Some(reference.width),
            height: Some(reference.height),
            filter: Some(RFilter::Box),
            ..Default::default()
        },
        1024,
    );
    let (ours, _) = render_mdlc(&s, 16, ProductOptions::default(), false);
    let c = compare(&ours, &reference);
    eprintln!("smoke-box mdlc vs Mitsuba volpath: {c:?}");
    assert!(c.mean_rel_error <= 0.03, "{c:?}");
    assert!(c.brightness_bias.abs() <= 0.02, "{c:?}");
}

/// A real scene lit mostly by VPLs: the glossy floor of Bitterli's staircase2 (max_depth
/// unlimited, 20,000 particle paths: 45k point lights), an 8×8 window at 16 spp. Its cuts
/// need about 1800 pairs; a cap of 1000 pairs per pixel (`max_cut` 250, for 4 gather points'
/// budgets) stops every pixel short, at 2.7× the error (2.40% against 0.89%). Pixels over 2%
/// are 6% here: that criterion is checked on the small scenes above, not on this one.
#[test]
fn mdlc_converges_on_a_floor_lit_by_vpls() {
    let Some(path) = common::shared_file("bitterli-staircase2/staircase2/scene.xml") else {
        return;
    };
    let opts = LoadOptions {
        width: Some(96),
        height: Some(64),
        crop: Some((40, 52, 8, 8)),
        ..Default::default()
    };
    let scene =
        scene::load(&path, &opts, &Diagnostics::new(false)).unwrap_or_else(|e| panic!("{e}"));
    let lights = lights::from_scene(
        &scene,
        &LightOptions {
            vpl_paths: 20_000,
            max_depth: scene.integrator.max_depth,
            ..Default::default()
        },
    );
    let trees = common::light_trees(&scene, &lights);
    let s = (scene, lights, trees);
    let (exact, _) = render_mdlc(&s, 16, ProductOptions::default(), true);
    let (cut, stats) = render_mdlc(&s, 16, ProductOptions::default(), false);
    let c = compare(&cut, &exact);
    let m = stats.mdlc.clone().unwrap();
    let per_pixel = ProductOptions {
        max_cut: 250,
        ..Default::default()
    };
    let (capped, capped_stats) = render_mdlc(&s, 16, per_pixel, false);
    let cc = compare(&capped, &exact);
    eprintln!(
        "staircase2 floor: mean {:.4} over-2% {:.4} bias {:+.4}, cut {:.0}, at the cap {:.3}; \
         1000 per pixel: mean {:.4}, at the cap {:.3}",
        c.mean_rel_error,
        c.frac_over_2pct,
        c.brightness_bias,
        m.avg_cut_size,
        m.frac_max_cut_hit,
        cc.mean_rel_error,
        capped_stats.mdlc.unwrap().frac_max_cut_hit
    );
    assert_eq!(m.frac_max_cut_hit, 0.0, "{m:?}");
    assert!(c.mean_rel_error <= 0.01, "{c:?}");
    assert!(cc.mean_rel_error >= 1.5 * c.mean_rel_error, "{cc:?}");
}

/// The sweep behind `ProductOptions`' defaults (threshold, final-estimate depth): per
/// config, over many mixed rooms against their exact pairs, the mean over seeds of the mean
/// relative error and of the share of pixels over 2% (and the worst seed's), the mean bias,
/// the average cut and the CPU seconds of the cut render. Not a check: minutes long, so
/// ignored; run it with
///
///     SWEEP_SEEDS=3-42 SWEEP_CONFIGS=2:0.008,1:0.006,0:0.02 \
///         cargo test --release --test mdlc sweep -- --ignored --nocapture
///
/// (a config is `estimate_depth:max_error`; room seed k is rendered with seed k).
#[test]
#[ignore = "a sweep for choosing defaults, minutes long; run with --ignored"]
fn sweep_of_the_accuracy_settings() {
    let var = |name: &str, default: &str| std::env::var(name).unwrap_or_else(|_| default.into());
    let seeds = var("SWEEP_SEEDS", "3-22");
    let (first, last) = seeds.split_once('-').expect("SWEEP_SEEDS=first-last");
    let seeds: Vec<u64> = (first.parse().unwrap()..=last.parse().unwrap()).collect();
    let configs: Vec<(u8, f32)> = var("SWEEP_CONFIGS", "2:0.008")
        .split(',')
        .map(|c| {
            let (d, e) = c.split_once(':').expect("estimate_depth:max_error");
            (d.parse().unwrap(), e.parse().unwrap())
        })
        .collect();
    let n = seeds.len() as f64;
    // Per config: mean error, share over 2%, worst share, bias, cut, CPU s.
    let mut totals = vec![[0.0f64; 6]; configs.len()];
    for &seed in &seeds {
        let s = mixed_room_seeded(seed);
        let exact = Mdlc::new(&s.1, &s.2, ProductOptions::default(), true);
        let exact = common::render_mdlc_with(&s.0, &exact, 64, seed).image;
        for (t, &(estimate_depth, max_error)) in totals.iter_mut().zip(&configs) {
            let options = ProductOptions {
                estimate_depth,
                max_error,
                ..Default::default()
            };
            let mdlc = Mdlc::new(&s.1, &s.2, options, false);
            let out = common::render_mdlc_with(&s.0, &mdlc, 64, seed);
            let c = compare(&out.image, &exact);
            t[0] += c.mean_rel_error / n;
            t[1] += c.frac_over_2pct / n;
            t[2] = t[2].max(c.frac_over_2pct);
            t[3] += c.brightness_bias / n;
            t[4] += out.stats.mdlc.as_ref().unwrap().avg_cut_size / n;
            t[5] += out.stats.cpu_seconds / n;
        }
    }
    for (&(d, e), t) in configs.iter().zip(&totals) {
        eprintln!(
            "estimate depth {d}, max error {e}: mean {:.4}, over 2% {:.4} (worst seed {:.4}), \
             bias {:+.4}, cut {:.1}, cpu s {:.3}",
            t[0], t[1], t[2], t[3], t[4], t[5]
        );
    }
}

/// A filter with negative lobes (`mitchell`, `lanczos`) would give gather points negative
/// strengths, which the pair bounds do not allow: mdlc refuses it with an error naming the
/// scene and the way out, instead of dropping the negative samples (a wrong image).
#[test]
fn mdlc_refuses_filters_with_negative_lobes() {
    let path = common::repo_root().join("scenes/orthographic/scene.xml");
    for filter in ["mitchell", "catmullrom", "lanczos"] {
        let s = load(
            &path,
            &LoadOptions {
                defines: vec![("rfilter".into(), filter.into())],
                ..Default::default()
            },
            16,
        );
        let mdlc = Mdlc::new(&s.1, &s.2, ProductOptions::default(), false);
        let e = lightcuts::render::render_pixels(
            &s.0,
            &mdlc,
            &lightcuts::render::RenderOptions {
                spp: 1,
                seed: 0,
                threads: 0,
            },
            &|_, _| {},
            &std::sync::atomic::AtomicBool::new(false),
        )
        .err()
        .unwrap_or_else(|| panic!("{filter}: rendered"));
        let msg = e.to_string();
        assert!(
            msg.contains("orthographic/scene.xml") && msg.contains("negative lobes"),
            "{msg}"
        );
    }
}
