//! End to end: lightcuts against the exact sum over the same point lights, on a small scene
//! with all three light types (point + spot → omni, area → oriented, directional) and glossy
//! materials (rough conductor and rough plastic).

mod common;

use std::sync::atomic::AtomicBool;

use lightcuts::cuts::{CutOptions, Representatives};
use lightcuts::film;
use lightcuts::integrators::{Brute, Lightcuts};
use lightcuts::lights::{self, LightOptions};
use lightcuts::lighttree::{BuildMethod, BuildOptions, LightTrees};
use lightcuts::render::{self, RenderOptions};
use lightcuts::scene::{self, LoadOptions};
use lightcuts::Diagnostics;

fn scene_xml() -> String {
    let mut lights = String::new();
    let mut rng = lightcuts::math::sampling::Rng::new(7, 1);
    for _ in 0..300 {
        let (x, y, z) = (
            rng.next_f32() * 3.6 - 1.8,
            1.2 + rng.next_f32() * 0.6,
            rng.next_f32() * 3.6 - 1.8,
        );
        let (r, g, b) = (
            0.5 + rng.next_f32(),
            0.5 + rng.next_f32(),
            0.5 + rng.next_f32(),
        );
        lights.push_str(&format!(
            "<emitter type=\"point\"><point name=\"position\" x=\"{x}\" y=\"{y}\" z=\"{z}\"/><rgb name=\"intensity\" value=\"{:.3} {:.3} {:.3}\"/></emitter>\n",
            r * 0.02, g * 0.02, b * 0.02
        ));
    }
    format!(
        r#"<scene version="3.0.0">
  <sensor type="perspective">
    <float name="fov" value="60"/>
    <transform name="to_world"><lookat origin="0, 1, 4.5" target="0, 0.3, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/><rfilter type="box"/></film>
  </sensor>
  <bsdf type="twosided" id="wall"><bsdf type="diffuse"><rgb name="reflectance" value="0.6 0.6 0.55"/></bsdf></bsdf>
  <shape type="rectangle"><transform name="to_world"><scale value="2"/><rotate x="1" angle="-90"/></transform>
    <bsdf type="roughplastic"><string name="distribution" value="ggx"/><float name="alpha" value="0.2"/><rgb name="diffuse_reflectance" value="0.4 0.3 0.2"/></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="2"/><translate z="-2" y="1"/></transform><ref id="wall"/></shape>
  <shape type="sphere"><point name="center" x="-0.6" y="0.5" z="0"/><float name="radius" value="0.5"/>
    <bsdf type="roughconductor"><string name="material" value="Cu"/><float name="alpha" value="0.15"/></bsdf></shape>
  <shape type="cube"><transform name="to_world"><scale value="0.35"/><rotate y="1" angle="30"/><translate x="0.8" y="0.35" z="0.3"/></transform><ref id="wall"/></shape>
  <shape type="rectangle"><transform name="to_world"><scale x="0.4" y="0.4"/><rotate x="1" angle="90"/><translate y="1.9" z="0.5"/></transform>
    <emitter type="area"><rgb name="radiance" value="3 3 2.5"/></emitter></shape>
  <emitter type="spot"><transform name="to_world"><lookat origin="1.5, 1.8, 1.5" target="0, 0, 0"/></transform><rgb name="intensity" value="4"/><float name="cutoff_angle" value="25"/></emitter>
  <emitter type="directional"><vector name="direction" x="0.3" y="-1" z="-0.4"/><rgb name="irradiance" value="0.5 0.45 0.4"/></emitter>
  {lights}
</scene>"#
    )
}

#[test]
fn lightcuts_match_brute_force_on_all_light_types_and_glossy_materials() {
    let dir = std::env::temp_dir().join(format!("lightcuts-e2e-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("scene.xml");
    std::fs::write(&path, scene_xml()).unwrap();
    let diag = Diagnostics::new(true);
    let scene =
        scene::load(&path, &LoadOptions::default(), &diag).unwrap_or_else(|e| panic!("{e}"));
    let lights = lights::from_scene(
        &scene,
        &LightOptions {
            area_samples: 400,
            seed: 0,
            ..Default::default()
        },
    );
    assert!(
        lights.omni.len() == 301 && lights.oriented.len() == 400 && lights.directional.len() == 1
    );
    let opts = RenderOptions {
        spp: 2,
        seed: 3,
        threads: 0,
    };
    let cancel = AtomicBool::new(false);
    let brute = render::render(
        &scene,
        &Brute { lights: &lights },
        &opts,
        &|_, _| {},
        &cancel,
    )
    .unwrap();
    for method in [BuildMethod::Agglomerative, BuildMethod::TopDown] {
        let trees = LightTrees::build(
            &lights,
            &BuildOptions {
                method,
                seed: 0,
                scene_diagonal: scene.bounds.diagonal().length(),
            },
        );
        let lc = Lightcuts {
            lights: &lights,
            trees: &trees,
            options: CutOptions::default(),
        };
        let out = render::render(&scene, &lc, &opts, &|_, _| {}, &cancel).unwrap();
        let s = film::compare_images(&out.image, &brute.image).unwrap();
        eprintln!(
            "{method:?}: {s:?}, avg cut {:.1}, shadow rays {} vs {}",
            out.stats.avg_cut_size, out.stats.shadow_rays, brute.stats.shadow_rays
        );
        assert!(
            s.mean_rel_error <= 0.01,
            "{method:?}: mean relative error {}",
            s.mean_rel_error
        );
        // Cluster errors are unbiased on average (representatives ∝ intensity).
        assert!(
            s.brightness_bias.abs() <= 0.005,
            "{method:?}: brightness bias {}",
            s.brightness_bias
        );
        // The cut prunes the lights, and its cost is what the estimate promises: each cluster
        // of the final cut casts at most one ray per light that estimates it (2^estimate_depth;
        // the representative's ray is reused). Against brute force the rays depend on the
        // light count: here, 702 lights, about half as many.
        let depth = CutOptions::default().estimate_depth;
        assert!(
            out.stats.avg_cut_size * 3.0 < lights.len() as f64,
            "{method:?}: average cut {} of {} lights",
            out.stats.avg_cut_size,
            lights.len()
        );
        assert!(
            out.stats.shadow_rays as f64
                <= (1u64 << depth) as f64 * out.stats.avg_cut_size * out.stats.samples as f64,
            "{method:?}: lightcuts cast too many shadow rays"
        );
        assert!(out.stats.shadow_rays < brute.stats.shadow_rays);
    }
}

/// The guarantee itself, at individual receivers: |lightcut − exact| never exceeds the sum of
/// the final cut's bounds, and the cut stops only when every bound is below 2% of the total
/// (or at the maximum cut size).
#[test]
fn every_cut_error_is_within_its_bounds() {
    use lightcuts::integrators::{trace_eye, Integrator, SampleStats};
    use lightcuts::math::{sampling::Rng, Vec2};
    let dir = std::env::temp_dir().join(format!("lightcuts-e2e-bounds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("scene.xml");
    std::fs::write(&path, scene_xml()).unwrap();
    let scene = scene::load(&path, &LoadOptions::default(), &Diagnostics::new(true)).unwrap();
    let lights = lights::from_scene(
        &scene,
        &LightOptions {
            area_samples: 400,
            seed: 0,
            ..Default::default()
        },
    );
    let trees = LightTrees::build(
        &lights,
        &BuildOptions::agglomerative(scene.bounds.diagonal().length()),
    );
    let brute = Brute { lights: &lights };
    let opts = CutOptions::default();
    let mut rng = Rng::new(11, 0);
    let mut checked = 0;
    for _ in 0..3000 {
        let pos = Vec2::new(rng.next_f32() * 64.0, rng.next_f32() * 48.0);
        let (ray, t_max) = scene.camera.generate_ray(pos, Vec2::ZERO);
        let Some(sp) = trace_eye(&scene, ray, t_max, 0, &mut rng).shading else {
            continue;
        };
        let mut st = SampleStats::default();
        let exact = brute.shade(&scene, &sp, &mut rng, &mut st);
        let at = format!("{pos:?}");
        let cut =
            common::cut_within_its_bound(&scene, &lights, &trees, &sp, &opts, exact, &mut rng, &at);
        if !cut.max_cut_hit {
            assert!(cut.size <= opts.max_cut);
        }
        checked += 1;
    }
    assert!(checked > 1000, "too few shading points: {checked}");
}

/// A fixed representative per cluster (Lightcuts 2005) gives one tree's correlated error over
/// the whole image; drawing representatives per sample keeps each estimate unbiased, so the
/// image mean matches the exact sum for a single tree, and the resolved estimate (the
/// representatives two levels down, a shadow ray each) removes most of it without noise. A
/// spot-light room shows it best (spots make responses all-or-nothing).
#[test]
fn per_sample_representatives_remove_the_single_tree_bias() {
    use lightcuts::cuts::Representatives;
    use lightcuts::generate::{LightKind, RoomOptions};
    let (scene, lights, trees) = common::generated_room(&RoomOptions {
        lights: 2000,
        kind: LightKind::Spot,
        res: 48,
        ..Default::default()
    });
    let opts = RenderOptions {
        spp: 4,
        seed: 3,
        threads: 0,
    };
    let cancel = AtomicBool::new(false);
    let exact = render::render(
        &scene,
        &Brute { lights: &lights },
        &opts,
        &|_, _| {},
        &cancel,
    )
    .unwrap();
    // (representatives, estimate depth): Lightcuts 2005, fixed with the resolved estimate
    // (the default for these lights), per sample.
    let variants = [
        (Representatives::Fixed, 0),
        (Representatives::Fixed, 2),
        (Representatives::PerSample, 0),
    ];
    let mut stats = Vec::new();
    for (representatives, estimate_depth) in variants {
        let lc = Lightcuts {
            lights: &lights,
            trees: &trees,
            options: CutOptions {
                representatives,
                estimate_depth,
                ..CutOptions::default()
            },
        };
        let out = render::render(&scene, &lc, &opts, &|_, _| {}, &cancel).unwrap();
        let s = film::compare_images(&out.image, &exact.image).unwrap();
        eprintln!(
            "{representatives:?}, estimate depth {estimate_depth}: bias {:+.4}, mean rel. error {:.4}",
            s.brightness_bias, s.mean_rel_error
        );
        stats.push(s);
    }
    for s in &stats[1..] {
        assert!(s.brightness_bias.abs() < 0.01, "image bias {s:?}");
    }
    // Averaging the spots' profiles over four lights per cluster removes most of the single
    // representative's error (measured 2.5% → 0.3% per pixel), without per-sample noise.
    assert!(
        stats[1].mean_rel_error < 0.5 * stats[0].mean_rel_error,
        "resolved {:?} vs single representative {:?}",
        stats[1],
        stats[0]
    );
}

/// Cuts that stop at `max_cut` are in shadow (the total is small, visibility unbounded): giving
/// each light that estimates a cluster its own shadow ray there (`max_cut_shadow_depth`)
/// must bring those pixels closer to the exact sum than the representatives alone
/// (`estimate_depth` 0). A point-light room with a small max cut makes most shadowed
/// receivers hit it.
#[test]
fn full_cuts_in_shadow_get_per_light_visibility() {
    use lightcuts::generate::RoomOptions;
    let room = RoomOptions {
        lights: 3000,
        res: 32,
        ..Default::default()
    };
    let (scene, lights, trees, opts, exact) = room_and_exact(&room, 3);
    let mut errors = Vec::new();
    for shadow_depth in [0, 3] {
        let options = CutOptions {
            max_error: 0.005,
            max_cut: 60,
            estimate_depth: 0,
            max_cut_shadow_depth: shadow_depth,
            ..CutOptions::default()
        };
        let out = render_cut(&scene, &lights, &trees, &opts, options);
        assert!(
            out.stats.frac_max_cut_hit > 0.2,
            "too few full cuts: {}",
            out.stats.frac_max_cut_hit
        );
        let s = film::compare_images(&out.image, &exact).unwrap();
        eprintln!("max-cut shadow depth {shadow_depth}: {s:?}");
        errors.push(s.mean_rel_error);
    }
    assert!(errors[1] < 0.8 * errors[0], "{errors:?}");
}

/// A generated room, its lights and trees, 1-spp render options and the brute-force image.
fn room_and_exact(
    room: &lightcuts::generate::RoomOptions,
    seed: u64,
) -> (
    lightcuts::scene::Scene,
    lights::PointLights,
    LightTrees,
    RenderOptions,
    film::Image,
) {
    let (scene, lights, trees) = common::generated_room(room);
    let opts = RenderOptions {
        spp: 1,
        seed,
        threads: 0,
    };
    let brute = Brute { lights: &lights };
    let exact = render::render(&scene, &brute, &opts, &|_, _| {}, &AtomicBool::new(false));
    let exact = exact.unwrap().image;
    (scene, lights, trees, opts, exact)
}

fn render_cut(
    scene: &lightcuts::scene::Scene,
    lights: &lights::PointLights,
    trees: &LightTrees,
    opts: &RenderOptions,
    options: CutOptions,
) -> render::RenderOutput {
    let lc = Lightcuts {
        lights,
        trees,
        options,
    };
    render::render(scene, &lc, opts, &|_, _| {}, &AtomicBool::new(false)).unwrap()
}

/// Issue 3's accuracy criterion with the default options, on a point-light room (the
/// generated room, small): mean relative error ≤ 1% and at most 1% of pixels over 2%. Giving
/// each final cluster four lights with their own rays (the default `estimate_depth` 2) is what
/// gets there at this threshold: the representatives alone (depth 0) leave several times the
/// error on the same cuts.
#[test]
fn resolved_clusters_meet_the_per_pixel_criterion() {
    use lightcuts::generate::RoomOptions;
    let room = RoomOptions {
        lights: 20000,
        res: 48,
        ..Default::default()
    };
    let (scene, lights, trees, opts, exact) = room_and_exact(&room, 5);
    let mut stats = Vec::new();
    for estimate_depth in [2, 0] {
        let options = CutOptions {
            estimate_depth,
            ..CutOptions::default()
        };
        let out = render_cut(&scene, &lights, &trees, &opts, options);
        let s = film::compare_images(&out.image, &exact).unwrap();
        let cut = out.stats.avg_cut_size;
        eprintln!("estimate depth {estimate_depth}: {s:?}, avg cut {cut:.1}");
        stats.push(s);
    }
    let (resolved, single) = (&stats[0], &stats[1]);
    assert!(resolved.mean_rel_error <= 0.01, "{resolved:?}");
    assert!(resolved.frac_over_2pct <= 0.01, "{resolved:?}");
    assert!(
        resolved.mean_rel_error < 0.6 * single.mean_rel_error,
        "resolved {resolved:?} vs representatives alone {single:?}"
    );
}

/// Per-sample representatives draw random numbers while shading; the eye samples come from a
/// stream of their own, so a lightcut refined to single lights (threshold 0) is brute force
/// over the same eye samples, pixel for pixel. (With one stream for both, every draw moved the
/// next eye sample: lightcuts against brute force on `scenes/envmap-spheres` at 4 spp measured
/// 2.53% instead of 0.35%.)
#[test]
fn shading_draws_leave_the_eye_samples_alone() {
    let dir = std::env::temp_dir().join(format!("lightcuts-streams-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("scene.xml");
    std::fs::write(&path, scene_xml()).unwrap();
    let scene = common::load(&path, &[], Some((24, 18)));
    let lights = lights::from_scene(
        &scene,
        &LightOptions {
            area_samples: 400,
            ..Default::default()
        },
    );
    let trees = common::light_trees(&scene, &lights);
    let ropts = RenderOptions {
        spp: 2,
        seed: 5,
        threads: 0,
    };
    let cancel = AtomicBool::new(false);
    let brute = render::render(
        &scene,
        &Brute { lights: &lights },
        &ropts,
        &|_, _| {},
        &cancel,
    )
    .unwrap()
    .image;
    let full = Lightcuts {
        lights: &lights,
        trees: &trees,
        options: CutOptions {
            max_error: 0.0,
            max_cut: lights.len() + 1,
            representatives: Representatives::PerSample,
            ..Default::default()
        },
    };
    let out = render::render(&scene, &full, &ropts, &|_, _| {}, &cancel).unwrap();
    // Every cut reached single lights (drawing a representative at each level on the way).
    assert!(
        out.stats.frac_max_cut_hit == 0.0,
        "{}",
        out.stats.frac_max_cut_hit
    );
    let s = film::compare_images(&out.image, &brute).unwrap();
    assert!(s.rel_rmse < 1e-4, "{s:?}");
}
