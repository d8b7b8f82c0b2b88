//! Motion blur end to end: a scene with moving shapes and lights rendered over T time
//! instants must equal the mean of T static scenes, each written with every transform at
//! one instant; lightcuts must match brute force on it; shadow rays see the geometry of
//! their instant; bad animations are errors naming file and line.
//!
//! The tolerance of the "equals the mean" tests is measured, not assumed: the same render
//! with another seed gives the noise level, and the motion render must sit within 1.5× of it
//! from the mean of the statics (plus a small floor), while a single static instant sits
//! far outside (which shows the comparison can fail).

mod common;

use std::path::{Path, PathBuf};

use lightcuts::cuts::CutOptions;
use lightcuts::film::{self, Image};
use lightcuts::integrators::{Brute, Lightcuts};
use lightcuts::lights::{self, LightOptions, PointLights, ALWAYS};
use lightcuts::lighttree::{BuildOptions, LightTrees};
use lightcuts::math::{Ray, Vec3};
use lightcuts::scene::{self, LoadOptions, Scene};
use lightcuts::{Diagnostics, Rgb};

/// Box from x = -0.8 to 0.8 and a point light from x = 0.6 to -0.6 over the shutter [0, 1].
const BOX_KEYS: [(f32, f32); 2] = [(0.0, -0.8), (1.0, 0.8)];
const LIGHT_KEYS: [(f32, f32); 2] = [(0.0, 0.6), (1.0, -0.6)];

/// The test scene. `boxes` / `light`: the box's and the moving light's to_world, either an
/// `<animation>` or a static `<transform>` (written by the callers).
fn scene_xml(box_to_world: &str, light_to_world: &str, statics: usize) -> String {
    let mut rng = lightcuts::math::sampling::Rng::new(5, 2);
    let mut lights = String::new();
    for _ in 0..statics {
        let (x, y, z) = (
            rng.next_f32() * 3.0 - 1.5,
            1.4 + rng.next_f32() * 0.4,
            rng.next_f32() * 2.0 - 1.0,
        );
        lights.push_str(&format!(
            "<emitter type=\"point\"><point name=\"position\" x=\"{x}\" y=\"{y}\" z=\"{z}\"/><rgb name=\"intensity\" value=\"0.03\"/></emitter>\n"
        ));
    }
    format!(
        r#"<scene version="3.0.0">
  <sensor type="perspective">
    <float name="fov" value="55"/>
    <float name="shutter_open" value="0"/><float name="shutter_close" value="1"/>
    <transform name="to_world"><lookat origin="0, 2.2, 3.2" target="0, 0.2, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="24"/><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle"><transform name="to_world"><scale value="2"/><rotate x="1" angle="-90"/></transform>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.6 0.55 0.5"/></bsdf></shape>
  <shape type="cube">{box_to_world}<bsdf type="diffuse"><rgb name="reflectance" value="0.3 0.4 0.6"/></bsdf></shape>
  <emitter type="point">{light_to_world}<rgb name="intensity" value="2 1.8 1.5"/></emitter>
  {lights}
</scene>"#
    )
}

/// The box's `<animation>` and its static transform at time t (pure translation: linear).
fn box_anim() -> String {
    anim(BOX_KEYS, "<scale value=\"0.3\"/>", 0.3)
}
fn light_anim() -> String {
    anim(LIGHT_KEYS, "", 1.2)
}
fn anim(keys: [(f32, f32); 2], before: &str, y: f32) -> String {
    let k = |(t, x): (f32, f32)| {
        format!("<transform time=\"{t}\">{before}<translate x=\"{x}\" y=\"{y}\"/></transform>")
    };
    format!(
        "<animation name=\"to_world\">{}{}</animation>",
        k(keys[0]),
        k(keys[1])
    )
}
fn at(keys: [(f32, f32); 2], before: &str, y: f32, t: f32) -> String {
    let s = (t - keys[0].0) / (keys[1].0 - keys[0].0);
    let x = keys[0].1 + s * (keys[1].1 - keys[0].1);
    format!("<transform name=\"to_world\">{before}<translate x=\"{x}\" y=\"{y}\"/></transform>")
}

fn write(name: &str, xml: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lightcuts-motion-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, xml).unwrap();
    path
}

fn load(path: &Path, time_samples: Option<u32>) -> Scene {
    let opts = LoadOptions {
        time_samples,
        ..Default::default()
    };
    scene::load(path, &opts, &Diagnostics::new(true)).unwrap_or_else(|e| panic!("{e}"))
}

fn point_lights(scene: &Scene) -> PointLights {
    lights::from_scene(
        scene,
        &LightOptions {
            area_samples: 64,
            ..Default::default()
        },
    )
}

fn render_brute(scene: &Scene, spp: u32, seed: u64) -> Image {
    let lights = point_lights(scene);
    common::render_with(scene, &Brute { lights: &lights }, spp, seed).image
}

fn mean_of(images: &[Image]) -> Image {
    let w = images[0].width;
    let h = images[0].height;
    let mut sum = vec![Rgb::ZERO; w * h];
    for im in images {
        for (s, p) in sum.iter_mut().zip(im.rgb().unwrap()) {
            *s += p * (1.0 / images.len() as f32);
        }
    }
    Image::from_rgb(w, h, &sum)
}

/// Mean |a − b| over the image, relative to the reference's mean (robust for dark pixels).
fn mean_abs_diff(a: &Image, b: &Image) -> f64 {
    let (a, b) = (a.rgb().unwrap(), b.rgb().unwrap());
    let d: f64 = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (*x - *y).sum().abs() as f64)
        .sum();
    let m: f64 = b.iter().map(|y| y.sum() as f64).sum();
    d / m
}

/// Motion render (T instants, spp = k·T) against the mean of T static renders.
fn check_against_statics(name: &str, moving_box: bool, moving_light: bool) {
    let instants = 4u32;
    let spp = 16 * instants;
    let box_static = |t| at(BOX_KEYS, "<scale value=\"0.3\"/>", 0.3, t);
    let light_static = |t| at(LIGHT_KEYS, "", 1.2, t);
    let xml = scene_xml(
        &if moving_box {
            box_anim()
        } else {
            box_static(0.5)
        },
        &if moving_light {
            light_anim()
        } else {
            light_static(0.5)
        },
        20,
    );
    let scene = load(&write(&format!("{name}.xml"), &xml), Some(instants));
    assert_eq!(scene.instants(), instants);
    let times = scene.instant_times().to_vec();
    assert_eq!(times, vec![0.125, 0.375, 0.625, 0.875]);
    let motion = render_brute(&scene, spp, 1);
    let motion2 = render_brute(&scene, spp, 2);
    let statics: Vec<Image> = times
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            let xml = scene_xml(
                &if moving_box {
                    box_static(t)
                } else {
                    box_static(0.5)
                },
                &if moving_light {
                    light_static(t)
                } else {
                    light_static(0.5)
                },
                20,
            );
            let s = load(&write(&format!("{name}-{k}.xml"), &xml), None);
            assert_eq!(s.instants(), 1);
            render_brute(&s, spp, 10 + k as u64)
        })
        .collect();
    let mean = mean_of(&statics);
    let noise = mean_abs_diff(&motion2, &motion);
    let err = mean_abs_diff(&motion, &mean);
    let one_instant = mean_abs_diff(&statics[0], &mean);
    let bias = film::compare_images(&motion, &mean)
        .unwrap()
        .brightness_bias;
    eprintln!("{name}: |motion − mean of statics| {err:.5}, seed noise {noise:.5}, one instant {one_instant:.5}, bias {bias:+.5}");
    assert!(err <= 1.5 * noise + 0.002, "{name}: {err} vs noise {noise}");
    assert!(bias.abs() < 0.005, "{name}: brightness bias {bias}");
    // The comparison discriminates: one instant alone is far from the mean.
    assert!(
        one_instant > 4.0 * (1.5 * noise + 0.002),
        "{name}: {one_instant}"
    );
}

#[test]
fn moving_box_equals_the_mean_of_static_instants() {
    check_against_statics("box", true, false);
}

#[test]
fn moving_light_equals_the_mean_of_static_instants() {
    check_against_statics("light", false, true);
}

#[test]
fn shadow_rays_see_the_geometry_of_their_instant() {
    let xml = scene_xml(&box_anim(), &light_anim(), 0);
    let scene = load(&write("rays.xml", &xml), Some(4));
    // Straight down through the box's centre at the first instant (x = -0.6).
    let x0 = -0.8 + 0.125 * 1.6;
    let ray = Ray::new(Vec3::new(x0, 2.0, 0.0), Vec3::new(0.0, -1.0, 0.0));
    // Up to just above the floor (y = 0 at t = 2).
    assert!(scene.occluded_at(&ray, 1.9, 0));
    assert!(!scene.occluded_at(&ray, 1.9, 3));
    let (hit, _) = scene.intersect_at(&ray, 10.0, 0).unwrap();
    // The box top (y = 0.6) at instant 0, the floor (y = 0) at instant 3.
    assert!((hit.t - 1.4).abs() < 1e-3, "{}", hit.t);
    let (hit, _) = scene.intersect_at(&ray, 10.0, 3).unwrap();
    assert!((hit.t - 2.0).abs() < 1e-3, "{}", hit.t);
    assert!(!scene.shape_moves(hit.mesh as usize));
    // The moving light: one omni light per instant, at its instant's position.
    let lights = point_lights(&scene);
    assert_eq!(lights.omni.len(), 4);
    assert_eq!(lights.times.omni, vec![0, 1, 2, 3]);
    assert!((lights.omni[0].position.x - (0.6 - 0.125 * 1.2)).abs() < 1e-5);
    // Without a --time-samples, an animated scene gets 256 instants.
    assert_eq!(load(&write("rays.xml", &xml), None).instants(), 256);
}

#[test]
fn static_scenes_keep_empty_time_arrays() {
    let xml = scene_xml(
        &at(BOX_KEYS, "", 0.3, 0.5),
        &at(LIGHT_KEYS, "", 1.2, 0.5),
        50,
    );
    let scene = load(&write("static.xml", &xml), None);
    assert_eq!(scene.instants(), 1);
    let lights = point_lights(&scene);
    assert!(lights.times.omni.is_empty() && lights.times.oriented.is_empty());
    let trees = LightTrees::build(&lights, &BuildOptions::agglomerative(5.0));
    // No time tables.
    assert!(trees.iter().all(|t| t.time_bytes() == 0));
}

/// Lightcuts against brute force on a scene with a moving box, a moving point light, a moving
/// area light (samples spread over the instants) and 300 static point lights.
#[test]
fn lightcuts_match_brute_force_with_motion() {
    let area = r#"<shape type="rectangle">
      <animation name="to_world">
        <transform time="0"><scale value="0.2"/><rotate x="1" angle="90"/><translate x="-0.5" y="1.6"/></transform>
        <transform time="1"><scale value="0.2"/><rotate x="1" angle="90"/><rotate y="1" angle="90"/><translate x="0.5" y="1.6"/></transform>
      </animation>
      <emitter type="area"><rgb name="radiance" value="6 6 5"/></emitter></shape>"#;
    let xml = scene_xml(&box_anim(), &light_anim(), 300)
        .replace("</scene>", &format!("{area}\n</scene>"));
    let scene = load(&write("lc.xml", &xml), Some(8));
    let lights = lights::from_scene(
        &scene,
        &LightOptions {
            area_samples: 256,
            ..Default::default()
        },
    );
    assert_eq!(lights.omni.len(), 300 + 8);
    // 256 area samples over 8 instants: 32 per instant.
    assert_eq!(lights.oriented.len(), 256);
    assert!(lights.times.oriented.iter().all(|&t| t != ALWAYS && t < 8));
    let trees = LightTrees::build(
        &lights,
        &BuildOptions::agglomerative(scene.bounds.diagonal().length()),
    );
    let brute = common::render_with(&scene, &Brute { lights: &lights }, 16, 3);
    let brute2 = common::render_with(&scene, &Brute { lights: &lights }, 16, 4);
    let lc = Lightcuts {
        lights: &lights,
        trees: &trees,
        options: CutOptions::default(),
    };
    let out = common::render_with(&scene, &lc, 16, 3);
    let s = film::compare_images(&out.image, &brute.image).unwrap();
    let noise = film::compare_images(&brute2.image, &brute.image).unwrap();
    eprintln!(
        "lightcuts vs brute: {s:?}\nbrute vs brute (other seed): {noise:?}\navg cut {:.1}, shadow rays {} vs {}",
        out.stats.avg_cut_size, out.stats.shadow_rays, brute.stats.shadow_rays
    );
    // The same seed gives the same eye samples and instants: the difference is the cuts'
    // error alone (2% bound per sample), far below the sampling noise between seeds.
    assert!(s.mean_rel_error <= 0.01, "{s:?}");
    assert!(
        s.mean_rel_error < 0.5 * noise.mean_rel_error,
        "{s:?} vs {noise:?}"
    );
    assert!(s.brightness_bias.abs() <= 0.005, "{s:?}");
    // The cut is what motion changes: under half of the 333 lights present at an instant (300
    // static, 1 moving point light, 32 area samples). Its final clusters are resolved with up to
    // 4 rays each (`CutOptions::estimate_depth`), which at this light count costs nearly as
    // many rays as brute force, so rays are only checked to be fewer.
    assert!(
        out.stats.avg_cut_size * 2.0 < 333.0,
        "{}",
        out.stats.avg_cut_size
    );
    assert!(out.stats.shadow_rays < brute.stats.shadow_rays);
}

#[test]
fn bad_animations_name_file_and_line() {
    let err = |xml: &str| {
        let path = write("bad.xml", xml);
        let e = match scene::load(&path, &LoadOptions::default(), &Diagnostics::new(false)) {
            Ok(_) => panic!("should fail"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains("bad.xml:"), "{e}");
        e
    };
    // An environment map cannot move (nothing reads the property).
    let e = err(&scene_xml(&box_anim(), &light_anim(), 0).replace(
        "</scene>",
        "<emitter type=\"constant\">\n<animation name=\"to_world\"><transform time=\"0\"/><transform time=\"1\"><rotate y=\"1\" angle=\"10\"/></transform></animation></emitter></scene>",
    ));
    assert!(
        e.contains("cannot be animated") && e.contains("bad.xml:14:"),
        "{e}"
    );
    let e = err(&scene_xml(
        "<animation name=\"to_world\"><transform time=\"1\"/>\n<transform time=\"0\"/></animation>",
        "",
        0,
    ));
    assert!(e.contains("increase") && e.contains("bad.xml:11:"), "{e}");
    // --time-samples 0.
    let path = write("zero.xml", &scene_xml(&box_anim(), "", 0));
    let opts = LoadOptions {
        time_samples: Some(0),
        ..Default::default()
    };
    assert!(scene::load(&path, &opts, &Diagnostics::new(false)).is_err());
    let opts = LoadOptions {
        time_samples: Some(u32::MAX),
        ..Default::default()
    };
    let e = match scene::load(&path, &opts, &Diagnostics::new(false)) {
        Ok(_) => panic!("4G instants accepted"),
        Err(e) => e.to_string(),
    };
    assert!(e.contains("--time-samples"), "{e}");
}

#[test]
fn zero_shutter_with_animation_warns_and_renders_one_instant() {
    let xml = scene_xml(&box_anim(), "", 0).replace(
        "<float name=\"shutter_close\" value=\"1\"/>",
        "<float name=\"shutter_close\" value=\"0\"/>",
    );
    let path = write("shutter.xml", &xml);
    let diag = Diagnostics::new(false);
    let scene = scene::load(&path, &LoadOptions::default(), &diag).unwrap();
    assert_eq!(scene.instants(), 1);
    assert!(
        diag.warnings().iter().any(|w| w.contains("zero length")),
        "{:?}",
        diag.warnings()
    );
    assert!(scene::load(&path, &LoadOptions::default(), &Diagnostics::new(true)).is_err());
    // The box sits at its time-0 key: x = -0.8.
    let ray = Ray::new(Vec3::new(-0.8, 2.0, 0.0), Vec3::new(0.0, -1.0, 0.0));
    assert!(scene.occluded_at(&ray, 1.9, 0));
    let ray = Ray::new(Vec3::new(0.8, 2.0, 0.0), Vec3::new(0.0, -1.0, 0.0));
    assert!(!scene.occluded_at(&ray, 1.9, 0));
}

#[test]
fn moving_sensor_and_old_shutter_names() {
    // Mitsuba 0.6: toWorld animation on the sensor, shutterOpen + shutterOpenTime.
    let xml = r#"<scene version="0.6.0">
  <sensor type="perspective">
    <float name="shutterOpen" value="1"/><float name="shutterOpenTime" value="2"/>
    <animation name="toWorld">
      <transform time="1"><translate x="0"/></transform>
      <transform time="3"><translate x="2"/></transform>
    </animation>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
  </sensor>
  <shape type="sphere"/>
</scene>"#;
    let scene = load(&write("sensor.xml", xml), Some(2));
    assert_eq!(scene.instant_times(), &[1.5, 2.5]);
    let c = lightcuts::math::Vec2::splat(4.0);
    let (r0, _) = scene.camera.generate_ray_at(c, c, 0);
    let (r1, _) = scene.camera.generate_ray_at(c, c, 1);
    assert!(
        (r1.o.x - r0.o.x - 1.0).abs() < 1e-4,
        "{:?} {:?}",
        r0.o,
        r1.o
    );
}

/// Indirect light with motion: each particle path is traced at one instant, so each
/// instant's VPLs carry that instant's full indirect light, as the VPLs of the static scene
/// at that instant do (summed intensity within the particle noise).
#[test]
fn vpls_are_traced_per_instant() {
    let indirect = |scene: &Scene, paths: usize| {
        lights::from_scene(
            scene,
            &LightOptions {
                area_samples: 16,
                vpl_paths: paths,
                max_depth: 3,
                ..Default::default()
            },
        )
    };
    let lum = |ls: &[lightcuts::lights::OrientedLight]| -> f64 {
        ls.iter().map(|l| l.intensity.luminance() as f64).sum()
    };
    let xml = scene_xml(&box_anim(), &light_anim(), 0);
    let scene = load(&write("vpl.xml", &xml), Some(2));
    let paths = 40_000;
    let moving = indirect(&scene, paths);
    assert_eq!(moving.times.indirect.len(), moving.indirect.len());
    for (k, &t) in [0.25f32, 0.75].iter().enumerate() {
        let at_k: Vec<_> = (0..moving.indirect.len())
            .filter(|&i| moving.times.indirect[i] == k as u32)
            .map(|i| moving.indirect[i])
            .collect();
        let xml = scene_xml(
            &at(BOX_KEYS, "<scale value=\"0.3\"/>", 0.3, t),
            &at(LIGHT_KEYS, "", 1.2, t),
            0,
        );
        let fixed = indirect(
            &load(&write(&format!("vpl-{k}.xml"), &xml), None),
            paths / 2,
        );
        assert!(fixed.times.indirect.is_empty());
        let (a, b) = (lum(&at_k), lum(&fixed.indirect));
        eprintln!(
            "instant {k}: {} VPLs, luminance {a:.4}; static: {} VPLs, {b:.4}",
            at_k.len(),
            fixed.indirect.len()
        );
        assert!(at_k.len() > 1000);
        assert!((a / b - 1.0).abs() < 0.05, "instant {k}: {a} vs {b}");
    }
}

/// A moving spot and a moving directional emitter: one light per instant, each with the pose
/// of its instant; static lights stay present at every instant.
#[test]
fn spot_and_directional_emitters_move_per_instant() {
    let extra = r#"<emitter type="spot"><animation name="to_world">
        <transform time="0"><lookat origin="0, 2, 0" target="-1, 0, 0"/></transform>
        <transform time="1"><lookat origin="0, 2, 0" target="1, 0, 0"/></transform>
      </animation><float name="cutoff_angle" value="30"/></emitter>
      <emitter type="directional"><animation name="to_world">
        <transform time="0"><rotate x="1" angle="90"/></transform>
        <transform time="1"><rotate x="1" angle="90"/><rotate z="1" angle="60"/></transform>
      </animation></emitter>"#;
    let xml = scene_xml(&box_anim(), &at(LIGHT_KEYS, "", 1.2, 0.5), 3)
        .replace("</scene>", &format!("{extra}\n</scene>"));
    let scene = load(&write("spot.xml", &xml), Some(2));
    let lights = point_lights(&scene);
    // Static point (1) + 3 static + spot at 2 instants, in emitter order.
    assert_eq!(lights.omni.len(), 1 + 3 + 2);
    assert_eq!(
        lights.times.omni,
        vec![ALWAYS, ALWAYS, ALWAYS, ALWAYS, 0, 1]
    );
    let (a0, a1) = (
        lights.omni[4].spot.unwrap().0,
        lights.omni[5].spot.unwrap().0,
    );
    // The spot turns from aiming left-down to right-down, symmetrically.
    assert!(
        a0.x < -0.1 && a1.x > 0.1 && (a0.x + a1.x).abs() < 1e-4,
        "{a0} {a1}"
    );
    assert_eq!(lights.directional.len(), 2);
    assert_eq!(lights.times.directional, vec![0, 1]);
    let (d0, d1) = (
        lights.directional[0].direction,
        lights.directional[1].direction,
    );
    // Instants at t = 0.25 and 0.75: rotated 15° and 45° about z from -y.
    let angle = d0.angle_between(d1).to_degrees();
    assert!((angle - 30.0).abs() < 0.01, "{angle}");
    // Each instant's root representative is that instant's directional light.
    let trees = LightTrees::build(&lights, &BuildOptions::agglomerative(5.0));
    assert!(trees.directional.rep_at(0, 0) == 0 && trees.directional.rep_at(0, 1) == 1);
}

/// Six moving shapes (spheres, with vertex normals, and cubes), each turned, stretched (one
/// sphere mirrored) and moved by its own keyframes: the four largest are kept in object
/// space (`scene::motion`), the rest in the per-instant BVH. Every ray at every instant must
/// find what a BVH over that instant's world-space meshes finds: the same shape, distance and
/// barycentrics (a ray within 1e-4 of a triangle edge may take the neighbouring triangle of
/// the same shape), the same face and shading normals, and the same occlusion.
#[test]
fn object_space_tracing_hits_what_the_world_meshes_do() {
    use lightcuts::accel::Accel;
    let mut shapes = String::new();
    for i in 0..6 {
        let x = -1.2 + 0.5 * i as f32;
        let mirror = if i == 1 { "<scale x=\"-1\"/>" } else { "" };
        let key = |t: f32, angle: f32, dy: f32| {
            format!(
                "<transform time=\"{t}\">{mirror}<scale x=\"0.2\" y=\"{}\" z=\"0.15\"/>\
                 <rotate y=\"1\" z=\"0.3\" angle=\"{angle}\"/><translate x=\"{x}\" y=\"{}\"/></transform>",
                0.1 + 0.05 * i as f32,
                0.4 + dy
            )
        };
        let kind = if i % 2 == 1 { "sphere" } else { "cube" };
        shapes.push_str(&format!(
            "<shape type=\"{kind}\"><animation name=\"to_world\">{}{}</animation>\
             <bsdf type=\"diffuse\"/></shape>\n",
            key(0.0, 10.0 * i as f32, 0.0),
            key(1.0, 10.0 * i as f32 + 70.0, 0.3)
        ));
    }
    let xml = scene_xml(&box_anim(), &light_anim(), 0).replace("</scene>", &(shapes + "</scene>"));
    let instants = 5;
    let scene = load(&write("rigid.xml", &xml), Some(instants));
    let mut rng = lightcuts::math::sampling::Rng::new(11, 3);
    let (mut hits, mut edge) = (0, 0);
    for time in 0..instants {
        let world: Vec<_> = (0..scene.meshes.len())
            .map(|s| scene.mesh_at(s, time).into_owned())
            .collect();
        let reference = Accel::build(&world);
        for _ in 0..2000 {
            let o = Vec3::new(
                rng.next_f32() * 3.0 - 1.5,
                1.5 + rng.next_f32(),
                rng.next_f32() * 2.0 - 1.0,
            );
            let target = Vec3::new(
                rng.next_f32() * 3.0 - 1.5,
                rng.next_f32() * 0.8,
                rng.next_f32() * 0.8 - 0.4,
            );
            let ray = Ray::new(o, target - o);
            let want = reference.intersect(&ray, 1.0);
            let got = scene.intersect_at(&ray, 1.0, time);
            assert_eq!(
                reference.occluded(&ray, 1.0),
                scene.occluded_at(&ray, 1.0, time),
                "{ray:?} at {time}"
            );
            match (want, got) {
                (None, None) => {}
                (Some(w), Some((g, shading))) => {
                    hits += 1;
                    assert_eq!(w.mesh, g.mesh, "{ray:?} at {time}");
                    assert!((w.t - g.t).abs() <= 1e-5 * w.t.max(1.0), "{w:?} {g:?}");
                    // The hit points on the world mesh: the ray taken into object space is
                    // rounded there (about 1e-7 of the coordinates), so barycentrics on the
                    // spheres' millimetre triangles differ by up to ~1e-4, the points by far less.
                    let mesh = &world[w.mesh as usize];
                    let point = |tri: u32, b1: f32, b2: f32| {
                        let [a, b, c] = mesh.vertices(tri as usize);
                        a * (1.0 - b1 - b2) + b * b1 + c * b2
                    };
                    let (pw, pg) = (point(w.tri, w.b1, w.b2), point(g.tri, g.b1, g.b2));
                    assert!((pw - pg).length() < 1e-5, "{w:?} {g:?} at {time}");
                    if w.tri != g.tri {
                        // On an edge between two triangles: either may take the ray.
                        edge += 1;
                        continue;
                    }
                    let tri = w.tri as usize;
                    let face = mesh.face_normal(tri).normalize();
                    assert!((shading.face_normal(tri).normalize() - face).length() < 1e-5);
                    let ns = mesh.shading_normal(tri, g.b1, g.b2);
                    assert!((shading.shading_normal(tri, g.b1, g.b2) - ns).length() < 1e-5);
                }
                (w, g) => panic!(
                    "{ray:?} at {time}: reference {w:?}, scene {:?}",
                    g.map(|g| g.0)
                ),
            }
        }
    }
    // Most rays aim at the cubes' region: the comparison covers many hits.
    assert!(hits > 4000, "{hits} hits");
    eprintln!("{hits} hits, {edge} on edges");
    assert!(edge < 10, "{edge} edge cases");
}
