//! Environment emitters (`envmap`, `constant`) end to end: escaping rays, directional lights
//! from the map, and direct light against Mitsuba 3 references of the same files
//! (`scripts/envmap_references.sh`: `path`, max_depth 2, box filter, 16384 spp).

mod common;

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use lightcuts::cuts::ProductOptions;
use lightcuts::error::Diagnostics;
use lightcuts::film::{self, RFilter};
use lightcuts::integrators::{Brute, Mdlc};
use lightcuts::lights::{self, LightOptions};
use lightcuts::render::{self, RenderOptions};
use lightcuts::scene::{self, LoadOptions, Scene};

fn load(path: &Path, defines: &[(&str, &str)], size: (usize, usize)) -> Scene {
    let opts = LoadOptions {
        defines: defines
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect(),
        width: Some(size.0),
        height: Some(size.1),
        // The reference is box-filtered whatever the file says.
        filter: Some(RFilter::Box),
        crop: None,
        time_samples: None,
    };
    scene::load(path, &opts, &Diagnostics::new(false)).unwrap_or_else(|e| panic!("{e}"))
}

fn render_lightcuts(scene: &Scene, spp: u32, env_lights: usize) -> film::Image {
    let lights = lights::from_scene(
        scene,
        &LightOptions {
            env_lights,
            ..Default::default()
        },
    );
    assert_eq!(lights.directional.len(), env_lights);
    // Default `auto` representatives: drawn per sample for these directional lights. Fixed
    // ones make one cluster's error the same in every pixel, which over a whole sky added up
    // to a coherent bias (−0.7% on the spheres scene at 16 spp, per sample −0.04%).
    common::render_lightcuts(scene, &lights, spp)
}

/// Multidimensional lightcuts over the same 4096 directional lights, `spp` gather points per
/// pixel (per-pair representatives).
fn render_mdlc(scene: &Scene, spp: u32) -> film::Image {
    let lights = lights::from_scene(scene, &LightOptions::default());
    let trees = common::light_trees(scene, &lights);
    let mdlc = Mdlc::new(&lights, &trees, ProductOptions::default(), false);
    common::render_mdlc_with(scene, &mdlc, spp, 0).image
}

fn check(scene: &Scene, reference: &str, spp: u32) -> film::CompareStats {
    check_with(scene, reference, spp, false)
}

/// [`check`] with lightcuts (one cut per eye sample) or mdlc (`mdlc`: one per pixel).
fn check_with(scene: &Scene, reference: &str, spp: u32, mdlc: bool) -> film::CompareStats {
    let reference =
        film::read_image(&common::repo_root().join(reference)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (reference.width, reference.height),
        (scene.film.width, scene.film.height)
    );
    let ours = match mdlc {
        true => render_mdlc(scene, spp),
        false => render_lightcuts(scene, spp, 4096),
    };
    let s = film::compare_images(&ours, &reference).unwrap_or_else(|e| panic!("{e}"));
    eprintln!("{}: {s:?}", scene.source.display());
    // 3%: the acceptance bound; Mitsuba's reference keeps ~1.2% noise, our 32 spp eye
    // samples add aliasing noise on checker edges and mirror reflections.
    common::assert_close(&s, 0.03, 0.015, &scene.source.display().to_string());
    s
}

#[test]
fn matpreview_matches_mitsuba_direct_light() {
    let Some(path) = common::shared_file("mitsuba3-matpreview/scenes/matpreview/matpreview.xml")
    else {
        return;
    };
    check(
        // The reference's max_depth (scripts/envmap_references.sh); the file's own −1 also
        // asks for caustics through the plastic coat.
        &load(&path, &[("max_depth", "2")], (128, 96)),
        "scenes/references/matpreview-direct.exr",
        32,
    );
}

/// The same with multidimensional lightcuts (the museum map's 4096 directional lights against
/// every gather point of a pixel at once): 1.83% at 32 spp in a quarter of lightcuts' time.
#[test]
fn matpreview_mdlc_matches_mitsuba_direct_light() {
    let Some(path) = common::shared_file("mitsuba3-matpreview/scenes/matpreview/matpreview.xml")
    else {
        return;
    };
    check_with(
        // The reference's max_depth (scripts/envmap_references.sh); the file's own −1 also
        // asks for caustics through the plastic coat.
        &load(&path, &[("max_depth", "2")], (128, 96)),
        "scenes/references/matpreview-direct.exr",
        32,
        true,
    );
}

#[test]
fn hdr_envmap_scene_matches_mitsuba_direct_light() {
    let Some(map) =
        common::shared_file("envmaps-hdr/examples/textures/equirectangular/royal_esplanade_1k.hdr")
    else {
        return;
    };
    let scene_path = common::repo_root().join("scenes/envmap-spheres/scene.xml");
    let map = map.to_string_lossy().into_owned();
    let scene = load(&scene_path, &[("envmap", &map)], (128, 128));
    check(&scene, "scenes/references/envmap-spheres-direct.exr", 32);
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lightcuts-env-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const CAMERA: &str = r#"
    <sensor type="perspective">
        <float name="fov" value="30"/>
        <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="1"/></sampler>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
            <rfilter type="box"/></film>
    </sensor>"#;

fn scene_from(name: &str, body: &str) -> lightcuts::Result<Scene> {
    let dir = temp_dir(name);
    let xml = format!("<scene version=\"3.0.0\">{CAMERA}{body}</scene>");
    scene::load_str(
        &xml,
        &dir.join("scene.xml"),
        &LoadOptions::default(),
        &Diagnostics::new(false),
    )
}

/// A diffuse square facing the camera under a constant environment L reflects ρ·L (the
/// lights behind it give nothing); the background shows L itself.
#[test]
fn constant_environment_gives_the_analytic_radiance() {
    let scene = scene_from(
        "constant",
        r#"<emitter type="constant"><rgb name="radiance" value="2, 1, 0.5"/></emitter>
           <shape type="rectangle"><transform name="to_world"><scale value="0.5"/></transform>
               <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf></shape>"#,
    )
    .unwrap();
    let lights = lights::from_scene(
        &scene,
        &LightOptions {
            env_lights: 4096,
            ..Default::default()
        },
    );
    let brute = Brute { lights: &lights };
    let opts = RenderOptions {
        spp: 1,
        seed: 1,
        threads: 1,
    };
    let img = render::render(&scene, &brute, &opts, &|_, _| {}, &AtomicBool::new(false))
        .unwrap()
        .image;
    let rgb = img.rgb().unwrap();
    let (centre, corner) = (rgb[4 * 8 + 4], rgb[0]);
    for (c, want) in [(0, 1.0), (1, 0.5), (2, 0.25)] {
        assert!(
            (centre.0[c] - want).abs() < 0.005 * want,
            "centre {centre:?}"
        );
    }
    assert_eq!(corner.0, [2.0, 1.0, 0.5], "background sees the environment");
}

/// Eye rays that leave through a delta bounce (a perfect mirror) also see the environment.
#[test]
fn rays_escaping_after_a_mirror_see_the_environment() {
    let scene = scene_from(
        "mirror",
        r#"<emitter type="constant"><rgb name="radiance" value="3"/></emitter>
           <shape type="rectangle"><transform name="to_world"><scale value="5"/></transform>
               <bsdf type="conductor"/></shape>"#,
    )
    .unwrap();
    let lights = lights::from_scene(&scene, &LightOptions::default());
    let brute = Brute { lights: &lights };
    let opts = RenderOptions {
        spp: 1,
        seed: 1,
        threads: 1,
    };
    let img = render::render(&scene, &brute, &opts, &|_, _| {}, &AtomicBool::new(false))
        .unwrap()
        .image;
    for p in img.rgb().unwrap() {
        assert!((p.0[0] - 3.0).abs() < 1e-4, "{p:?}");
    }
}

#[test]
fn a_second_environment_is_refused_like_mitsuba() {
    let err = scene_from(
        "two",
        r#"<emitter type="constant"/>
           <emitter type="constant"/>"#,
    )
    .err()
    .expect("two environments must fail");
    let msg = err.to_string();
    assert!(
        msg.contains("only one environment") && msg.contains("constant"),
        "{msg}"
    );
}

#[test]
fn a_missing_envmap_file_names_the_element() {
    let err = scene_from(
        "missing",
        r#"<emitter type="envmap"><string name="filename" value="nope.exr"/></emitter>"#,
    )
    .err()
    .expect("a missing file must fail");
    let msg = err.to_string();
    assert!(msg.contains("envmap") && msg.contains("nope.exr"), "{msg}");
}
