//! Global illumination: direct light from the emitters' point lights plus indirect light from
//! VPLs, rendered through the light trees, against Mitsuba 3 `path` references of the same
//! scenes at their own max_depth (scripts/render_gi_references.sh, 128×128, box filter,
//! 16384 spp; Mitsuba's own noise ≈ 0.8% relative RMSE), and lightcuts against brute force
//! over the same VPLs.

mod common;

use std::path::Path;
use std::sync::atomic::AtomicBool;

use lightcuts::cuts::{CutOptions, ProductOptions};
use lightcuts::film::{self, CompareStats, Image, RFilter};
use lightcuts::integrators::{Brute, Integrator, Lightcuts, Mdlc};
use lightcuts::lights::{self, LightOptions, PointLights};
use lightcuts::lighttree::{BuildOptions, LightTrees};
use lightcuts::render::{self, RenderOptions, RenderStats};
use lightcuts::scene::{self, LoadOptions, Scene};
use lightcuts::Diagnostics;

fn load(
    path: &Path,
    defines: &[(&str, &str)],
    size: usize,
    crop: Option<(usize, usize, usize, usize)>,
) -> Scene {
    let opts = LoadOptions {
        defines: defines
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect(),
        width: Some(size),
        height: Some(size),
        filter: Some(RFilter::Box),
        crop,
        time_samples: None,
    };
    scene::load(path, &opts, &Diagnostics::new(false)).unwrap_or_else(|e| panic!("{e}"))
}

fn point_lights(scene: &Scene, vpl_paths: usize) -> PointLights {
    lights::from_scene(
        scene,
        &LightOptions {
            area_samples: 1024,
            vpl_paths,
            max_depth: scene.integrator.max_depth,
            ..Default::default()
        },
    )
}

fn trees(scene: &Scene, lights: &PointLights) -> LightTrees {
    LightTrees::build(
        lights,
        &BuildOptions::agglomerative(scene.bounds.diagonal().length()),
    )
}

fn render_with(scene: &Scene, integrator: &dyn Integrator, spp: u32) -> (Image, RenderStats) {
    let opts = RenderOptions {
        spp,
        seed: 1,
        threads: 0,
    };
    let out = render::render(
        scene,
        integrator,
        &opts,
        &|_, _| {},
        &AtomicBool::new(false),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    (out.image, out.stats)
}

/// Lightcuts GI of `scene_path` against `reference_rel`; prints and returns the comparison.
fn lightcuts_against_reference(
    scene_path: &Path,
    defines: &[(&str, &str)],
    reference_rel: &str,
) -> CompareStats {
    gi_against_reference(scene_path, defines, reference_rel, false)
}

/// [`lightcuts_against_reference`] with one lightcut per eye sample (`mdlc` false) or the
/// product cut per pixel (multidimensional lightcuts, 8 gather points per pixel).
fn gi_against_reference(
    scene_path: &Path,
    defines: &[(&str, &str)],
    reference_rel: &str,
    mdlc: bool,
) -> CompareStats {
    let reference = film::read_image(&common::repo_root().join(reference_rel))
        .unwrap_or_else(|e| panic!("{e}"));
    let scene = load(scene_path, defines, reference.width, None);
    let lights = point_lights(&scene, 100_000);
    assert!(
        lights.indirect.len() > 100_000,
        "{} VPLs",
        lights.indirect.len()
    );
    let trees = trees(&scene, &lights);
    let (img, st) = if mdlc {
        let m = Mdlc::new(&lights, &trees, ProductOptions::default(), false);
        let out = common::render_mdlc_with(&scene, &m, 8, 1);
        (out.image, out.stats)
    } else {
        let lc = Lightcuts {
            lights: &lights,
            trees: &trees,
            options: CutOptions::default(),
        };
        render_with(&scene, &lc, 8)
    };
    let s = film::compare_images(&img, &reference).unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "{} ({}): max_depth {}, {} VPLs, mean rel. error {:.4}, bias {:+.4}, clamped {:.4} of indirect, avg cut {:.1}",
        scene_path.display(),
        if mdlc { "mdlc" } else { "lightcuts" },
        scene.integrator.max_depth,
        lights.indirect.len(),
        s.mean_rel_error,
        s.brightness_bias,
        st.clamped_fraction,
        st.avg_cut_size
    );
    // The clamp must remove something, but little.
    assert!(
        st.clamped_fraction > 0.0 && st.clamped_fraction < 0.02,
        "{}",
        st.clamped_fraction
    );
    s
}

#[test]
fn bundled_cornell_box_full_gi_matches_mitsuba() {
    // The scene's own max_depth is 2 (direct only); full GI is max_depth -1, as the reference.
    let path = common::repo_root().join("scenes/cornell-box/scene.xml");
    let s = lightcuts_against_reference(
        &path,
        &[("max_depth", "-1")],
        "scenes/references/cornell-box-gi.exr",
    );
    assert_within_gi_tolerance(&s);
}

/// The bound for full global illumination against Mitsuba: 5% mean relative error.
fn assert_within_gi_tolerance(s: &lightcuts::film::CompareStats) {
    common::assert_close(s, 0.05, 0.02, "full GI");
}

#[test]
fn bitterli_cornell_box_gi_at_its_max_depth_matches_mitsuba() {
    let Some(path) = common::shared_file("bitterli-cornell-box/scenes/cornell-box/scene.xml")
    else {
        return;
    };
    let s =
        lightcuts_against_reference(&path, &[], "scenes/references/bitterli-cornell-box-gi.exr");
    assert_within_gi_tolerance(&s);
}

/// Multidimensional lightcuts with the same VPLs against the same two references (Mitsuba's
/// `path`, nobody's code here): 2.20% and 1.78% mean error at 8 spp, against 3.00% and 2.26%
/// for one lightcut per eye sample, in less than half its CPU time.
#[test]
fn mdlc_full_gi_matches_mitsuba() {
    let path = common::repo_root().join("scenes/cornell-box/scene.xml");
    let s = gi_against_reference(
        &path,
        &[("max_depth", "-1")],
        "scenes/references/cornell-box-gi.exr",
        true,
    );
    assert_within_gi_tolerance(&s);
    let Some(path) = common::shared_file("bitterli-cornell-box/scenes/cornell-box/scene.xml")
    else {
        return;
    };
    let s = gi_against_reference(
        &path,
        &[],
        "scenes/references/bitterli-cornell-box-gi.exr",
        true,
    );
    assert_within_gi_tolerance(&s);
}

#[test]
fn max_depth_two_is_direct_light_only_and_three_adds_light() {
    let path = common::repo_root().join("scenes/cornell-box/scene.xml");
    let crop = Some((24, 40, 16, 16));
    let direct = load(&path, &[], 64, crop);
    assert_eq!(direct.integrator.max_depth, 2);
    assert!(point_lights(&direct, 1000).indirect.is_empty());
    let one = load(&path, &[("max_depth", "3")], 64, crop);
    let all = load(&path, &[("max_depth", "-1")], 64, crop);
    let mean = |s: &Scene| {
        let l = point_lights(s, 2000);
        let (img, _) = render_with(s, &Brute { lights: &l }, 1);
        img.rgb()
            .unwrap()
            .iter()
            .map(|c| c.luminance() as f64)
            .sum::<f64>()
    };
    let (d, o, a) = (mean(&direct), mean(&one), mean(&all));
    assert!(d < o && o < a, "{d} {o} {a}");
}

#[test]
fn lightcuts_matches_brute_force_over_the_same_vpls() {
    let path = common::repo_root().join("scenes/cornell-box/scene.xml");
    let scene = load(&path, &[("max_depth", "-1")], 128, Some((40, 72, 48, 40)));
    let lights = point_lights(&scene, 3000);
    let trees = trees(&scene, &lights);
    let (exact, bst) = render_with(&scene, &Brute { lights: &lights }, 1);
    let lc = Lightcuts {
        lights: &lights,
        trees: &trees,
        options: CutOptions::default(),
    };
    let (cut, lst) = render_with(&scene, &lc, 1);
    let s = film::compare_images(&cut, &exact).unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "{} VPLs: lightcuts vs brute mean rel. error {:.4}, bias {:+.4}, avg cut {:.1} of {}; clamped {:.4} / {:.4}",
        lights.indirect.len(),
        s.mean_rel_error,
        s.brightness_bias,
        lst.avg_cut_size,
        lights.len(),
        lst.clamped_fraction,
        bst.clamped_fraction
    );
    assert!(s.mean_rel_error <= 0.02, "{}", s.mean_rel_error);
    assert!(
        lst.avg_cut_size < 0.2 * lights.len() as f64,
        "{}",
        lst.avg_cut_size
    );
    assert!(bst.clamped_fraction > 0.0);
}

/// Mean luminance of the `(x, y, w, h)` window of `img` (a full-size image) or of all of
/// `img` (a render of just that window).
fn window_luminance(img: &Image, window: Option<(usize, usize, usize, usize)>) -> f64 {
    let rgb = img.rgb().expect("an RGB image");
    let (x0, y0, w, h) = window.unwrap_or((0, 0, img.width, img.height));
    let mut sum = 0.0;
    for y in y0..y0 + h {
        for x in x0..x0 + w {
            sum += rgb[y * img.width + x].luminance() as f64;
        }
    }
    sum / (w * h) as f64
}

/// A cropped scene (one window of a film) rendered with lightcuts and mdlc at 8 spp, seed 1:
/// each one's mean luminance over `want` (the reference's over the same window) minus 1.
fn window_biases(scene: &Scene, lights: &PointLights, want: f64) -> [(&'static str, f64); 2] {
    let trees = trees(scene, lights);
    let lc = Lightcuts {
        lights,
        trees: &trees,
        options: CutOptions::default(),
    };
    let (img, _) = render_with(scene, &lc, 8);
    let m = Mdlc::new(lights, &trees, ProductOptions::default(), false);
    let mdlc = common::render_mdlc_with(scene, &m, 8, 1).image;
    let bias = |img: &Image| window_luminance(img, None) / want - 1.0;
    [("lightcuts", bias(&img)), ("mdlc", bias(&mdlc))]
}

/// Mitsuba counts every delta bounce as a path vertex: in `scenes/glass-depth` (max_depth 4)
/// the walls seen through the glass cube (two refractions) get direct light only, those seen
/// in the mirror one bounce of indirect light. Before the VPLs were limited by the eye
/// vertex, both got the two bounces of the walls seen directly: the cube's window was 64%
/// too bright against Mitsuba's reference, the mirror's 6.3% (lightcuts, 8 spp).
#[test]
fn vpls_behind_delta_bounces_keep_mitsubas_path_length() {
    let path = common::repo_root().join("scenes/glass-depth/scene.xml");
    let reference =
        film::read_image(&common::repo_root().join("scenes/references/glass-depth-gi.exr"))
            .unwrap_or_else(|e| panic!("{e}"));
    // (x, y, w, h) on the 128×128 film.
    let windows = [
        ("through the cube", (70, 72, 18, 28)),
        ("in the mirror", (18, 42, 26, 22)),
        ("the back wall, seen directly", (50, 30, 40, 30)),
    ];
    for (what, window) in windows {
        let scene = load(&path, &[], reference.width, Some(window));
        assert_eq!(scene.integrator.max_depth, 4);
        let lights = point_lights(&scene, 100_000);
        let want = window_luminance(&reference, Some(window));
        for (name, bias) in window_biases(&scene, &lights, want) {
            eprintln!("glass-depth, {what}: {name} {bias:+.4} against Mitsuba");
            assert!(
                bias.abs() <= 0.03,
                "{what}: {name} {bias:+.4} against Mitsuba"
            );
        }
    }
}

/// Caustics: the lamp's light that the mirror and the glass cube of `scenes/glass-depth`
/// throw onto the floor reaches it through delta surfaces, which shadow rays stop at; only the
/// caustic samples (BSDF directions through the delta chain, `integrators::caustics`) find
/// it. The floor window in front of the cube against Mitsuba's `path` (8 spp, seed 1): with
/// them lightcuts −0.7%, mdlc −0.1%; without, both 27.2% too dark.
#[test]
fn caustics_on_the_floor_match_mitsuba() {
    let path = common::repo_root().join("scenes/glass-depth/scene.xml");
    let reference =
        film::read_image(&common::repo_root().join("scenes/references/glass-depth-gi.exr"))
            .unwrap_or_else(|e| panic!("{e}"));
    let window = (30, 98, 40, 16);
    let want = window_luminance(&reference, Some(window));
    let scene = load(&path, &[], reference.width, Some(window));
    for caustics in [true, false] {
        let mut lights = point_lights(&scene, 100_000);
        if !caustics {
            lights.caustics = Default::default();
        }
        for (name, bias) in window_biases(&scene, &lights, want) {
            eprintln!(
                "glass-depth floor caustic, caustics {caustics}: {name} {bias:+.4} against Mitsuba"
            );
            if caustics {
                assert!(bias.abs() <= 0.03, "{name}: {bias:+.4} against Mitsuba");
            } else {
                assert!(bias < -0.2, "{name} without caustics: {bias:+.4}");
            }
        }
    }
}

/// The exact sum drops the same VPLs as the cut's trees: at points behind delta bounces it
/// equals the exact sum over the lights with the too-deep VPLs removed by hand, and the cut
/// stays within its error bound of it.
#[test]
fn brute_force_behind_glass_sums_only_the_vpls_mitsuba_allows() {
    use lightcuts::integrators::{trace_eye, SampleStats};
    use lightcuts::math::{sampling::Rng, Vec2};
    let path = common::repo_root().join("scenes/glass-depth/scene.xml");
    let scene = load(&path, &[], 64, None);
    let lights = point_lights(&scene, 2000);
    let trees = trees(&scene, &lights);
    // Only the VPLs at particle vertices ≤ `deepest`, by hand.
    let keep = |deepest: usize| {
        let mut l = lights.clone();
        let v = &lights.vpl_vertex;
        let ok = |vs: &[u16], i: usize| usize::from(vs[i]) <= deepest;
        l.indirect = (0..lights.indirect.len())
            .filter(|&i| ok(&v.indirect, i))
            .map(|i| lights.indirect[i])
            .collect();
        l.volume = (0..lights.volume.len())
            .filter(|&i| ok(&v.volume, i))
            .map(|i| lights.volume[i])
            .collect();
        l.vpl_vertex.indirect.retain(|&k| usize::from(k) <= deepest);
        l.vpl_vertex.volume.retain(|&k| usize::from(k) <= deepest);
        l
    };
    assert!(lights.vpl_vertex.indirect.contains(&2));
    let mut rng = Rng::new(3, 0);
    let mut seen = [0usize; 4];
    for _ in 0..4000 {
        let pos = Vec2::new(rng.next_f32() * 64.0, rng.next_f32() * 64.0);
        let (ray, t_max) = scene.camera.generate_ray(pos, Vec2::ZERO);
        let Some(sp) = trace_eye(&scene, ray, t_max, 0, &mut rng).shading else {
            continue;
        };
        let v = usize::from(sp.eye_vertex);
        if seen[v.min(3)] >= 25 {
            continue;
        }
        seen[v.min(3)] += 1;
        // max_depth 4: VPLs at vertices ≤ 4 − 1 − v.
        let by_hand = keep(3usize.saturating_sub(v));
        let mut st = SampleStats::default();
        let exact = Brute { lights: &lights }.shade_points(&scene, &sp, &mut st);
        let want = Brute { lights: &by_hand }.shade_points(&scene, &sp, &mut st);
        assert!(
            (exact - want).map(f32::abs).max_component() <= 1e-5 * want.max_component().max(1e-3),
            "eye vertex {v}: {exact:?} against {want:?}"
        );
        let opts = CutOptions::default();
        let at = format!("eye vertex {v}");
        common::cut_within_its_bound(&scene, &lights, &trees, &sp, &opts, exact, &mut rng, &at);
    }
    assert!(
        seen[1..].iter().all(|&n| n == 25),
        "eye vertices 1, 2, 3+: {seen:?}"
    );
}
