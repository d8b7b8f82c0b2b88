//! Degenerate geometry and lights: tiny renders, brute force and lightcuts (both tree
//! builders), must give no NaN or infinite pixel and no non-finite sample.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use lightcuts::cuts::CutOptions;
use lightcuts::integrators::{Brute, Integrator, Lightcuts};
use lightcuts::lights::{self, LightOptions};
use lightcuts::lighttree::{BuildMethod, BuildOptions, LightTrees};
use lightcuts::render::{self, RenderOptions};
use lightcuts::scene::{self, LoadOptions};
use lightcuts::Diagnostics;

const CAMERA: &str = r#"<sensor type="perspective">
    <float name="fov" value="60"/>
    <transform name="to_world"><lookat origin="0, 1.5, 3.5" target="0, 0.3, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="12"/><rfilter type="box"/></film>
  </sensor>
  <bsdf type="diffuse" id="grey"><rgb name="reflectance" value="0.5"/></bsdf>
  <shape type="rectangle"><transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
    <bsdf type="roughplastic"><float name="alpha" value="0.1"/></bsdf></shape>"#;

fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lightcuts-degenerate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Loads `body` (after a camera and a floor at y = 0) and renders it every way; panics on a
/// non-finite pixel or sample.
fn check(name: &str, body: &str, dir: &Path) {
    let xml = format!("<scene version=\"3.0.0\">{CAMERA}\n{body}\n</scene>");
    let path = dir.join(format!("{name}.xml"));
    std::fs::write(&path, &xml).unwrap();
    let scene = scene::load(&path, &LoadOptions::default(), &Diagnostics::new(false))
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let lights = lights::from_scene(
        &scene,
        &LightOptions {
            area_samples: 64,
            seed: 1,
            ..Default::default()
        },
    );
    let opts = RenderOptions {
        spp: 2,
        seed: 5,
        threads: 0,
    };
    let cancel = AtomicBool::new(false);
    let run = |what: &str, integrator: &dyn Integrator| {
        let out = render::render(&scene, integrator, &opts, &|_, _| {}, &cancel)
            .unwrap_or_else(|e| panic!("{name} / {what}: {e}"));
        let rgb = out.image.rgb().expect("rgb");
        let bad = rgb.iter().filter(|c| !c.is_finite()).count();
        eprintln!(
            "{name:>22} / {what:<13}: {} pixels, {bad} non-finite, {} non-finite samples, \
             {} shadow rays",
            rgb.len(),
            out.stats.nonfinite_samples,
            out.stats.shadow_rays
        );
        assert_eq!(bad, 0, "{name} / {what}: {bad} non-finite pixels");
        assert_eq!(
            out.stats.nonfinite_samples, 0,
            "{name} / {what}: non-finite samples"
        );
    };
    run("brute", &Brute { lights: &lights });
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
        run(&format!("{method:?}"), &lc);
    }
}

const POINT: &str = r#"<emitter type="point"><point name="position" x="0.3" y="1.5" z="0.5"/><rgb name="intensity" value="3"/></emitter>"#;

#[test]
fn zero_area_triangles() {
    let dir = scratch();
    // Coincident corners, collinear corners, and one good triangle.
    std::fs::write(
        dir.join("degenerate.obj"),
        "v 0 0.5 0\nv 0 0.5 0\nv 0 0.5 0\nv -1 0.2 0\nv 0 0.4 0\nv 1 0.6 0\nv -0.5 0.1 0.5\nv 0.5 0.1 0.5\nv 0 0.9 0.5\n\
         f 1 2 3\nf 4 5 6\nf 7 8 9\nf 1 1 4\n",
    )
    .unwrap();
    check(
        "zero_area_triangles",
        &format!(
            r#"<shape type="obj"><string name="filename" value="degenerate.obj"/><ref id="grey"/></shape>
            <shape type="obj"><string name="filename" value="degenerate.obj"/><transform name="to_world"><translate y="0.5"/></transform>
              <emitter type="area"><rgb name="radiance" value="2"/></emitter></shape>
            {POINT}"#
        ),
        &dir,
    );
}

#[test]
fn zero_length_normals() {
    let dir = scratch();
    std::fs::write(
        dir.join("zero_normals.obj"),
        "v -1 0.1 -1\nv 1 0.1 -1\nv 1 1 0\nv -1 1 0\nvn 0 0 0\nvn 0 0 0\nf 1//1 2//1 3//2\nf 1//2 3//1 4//2\n",
    )
    .unwrap();
    // The same through PLY, with normals given as zero.
    std::fs::write(
        dir.join("zero_normals.ply"),
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
         property float nx\nproperty float ny\nproperty float nz\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
         -0.5 0.2 0.8 0 0 0\n0.5 0.2 0.8 0 0 0\n0 0.8 0.8 0 0 0\n3 0 1 2\n",
    )
    .unwrap();
    check(
        "zero_length_normals",
        &format!(
            r#"<shape type="obj"><string name="filename" value="zero_normals.obj"/><ref id="grey"/></shape>
            <shape type="ply"><string name="filename" value="zero_normals.ply"/>
              <bsdf type="roughconductor"><float name="alpha" value="0.2"/></bsdf></shape>
            {POINT}"#
        ),
        &dir,
    );
}

#[test]
fn zero_area_area_light() {
    let dir = scratch();
    check(
        "zero_area_area_light",
        &format!(
            r#"<shape type="rectangle"><transform name="to_world"><scale x="0" y="0.5"/><rotate x="1" angle="90"/><translate y="1.5"/></transform>
              <emitter type="area"><rgb name="radiance" value="5"/></emitter></shape>
            <shape type="disk"><transform name="to_world"><scale value="0"/><translate y="1.2"/></transform>
              <emitter type="area"><rgb name="radiance" value="5"/></emitter></shape>
            <shape type="sphere"><transform name="to_world"><scale value="0"/><translate x="0.5" y="1"/></transform>
              <emitter type="area"><rgb name="radiance" value="5"/></emitter></shape>
            {POINT}"#
        ),
        &dir,
    );
}

#[test]
fn zero_intensity_lights() {
    let dir = scratch();
    // Only black lights: the image must be black, not NaN (0/0 in cluster probabilities).
    check(
        "zero_intensity_lights",
        r#"<emitter type="point"><point name="position" x="0" y="1" z="0"/><rgb name="intensity" value="0"/></emitter>
        <emitter type="point"><point name="position" x="0.5" y="1" z="0"/><rgb name="intensity" value="0"/></emitter>
        <emitter type="spot"><transform name="to_world"><lookat origin="1, 2, 1" target="0, 0, 0"/></transform><rgb name="intensity" value="0"/></emitter>
        <emitter type="directional"><vector name="direction" x="0" y="-1" z="0"/><rgb name="irradiance" value="0"/></emitter>
        <shape type="rectangle"><transform name="to_world"><scale value="0.3"/><rotate x="1" angle="90"/><translate y="1.8"/></transform>
          <emitter type="area"><rgb name="radiance" value="0"/></emitter></shape>
        <shape type="sphere"><float name="radius" value="0.4"/><point name="center" x="-0.5" y="0.4" z="0"/><ref id="grey"/></shape>"#,
        &dir,
    );
}

#[test]
fn many_coincident_point_lights() {
    let dir = scratch();
    let mut body = String::from(
        r#"<shape type="sphere"><float name="radius" value="0.4"/><point name="center" x="-0.5" y="0.4" z="0"/><ref id="grey"/></shape>"#,
    );
    for i in 0..1000 {
        // Same place; intensities equal for most, a few zero.
        let v = if i % 100 == 0 { 0.0 } else { 0.003 };
        body.push_str(&format!(
            r#"<emitter type="point"><point name="position" x="0.2" y="1.2" z="0.3"/><rgb name="intensity" value="{v}"/></emitter>"#
        ));
        // And a second, coincident group of spot lights pointing the same way.
        if i < 200 {
            body.push_str(r#"<emitter type="spot"><transform name="to_world"><lookat origin="-0.5, 1.5, 1" target="0, 0, 0"/></transform><rgb name="intensity" value="0.01"/></emitter>"#);
        }
    }
    check("many_coincident_lights", &body, &dir);
}

#[test]
fn light_exactly_on_a_surface() {
    let dir = scratch();
    // On the floor (y = 0), on a sphere's surface and on the corner of a cube.
    check(
        "light_on_surface",
        r#"<emitter type="point"><point name="position" x="0" y="0" z="0"/><rgb name="intensity" value="2"/></emitter>
        <shape type="sphere"><float name="radius" value="0.5"/><point name="center" x="1" y="0.5" z="0"/><ref id="grey"/></shape>
        <emitter type="point"><point name="position" x="1" y="1" z="0"/><rgb name="intensity" value="2"/></emitter>
        <shape type="cube"><transform name="to_world"><scale value="0.3"/><translate x="-1" y="0.3" z="0"/></transform><ref id="grey"/></shape>
        <emitter type="point"><point name="position" x="-0.7" y="0.6" z="0.3"/><rgb name="intensity" value="2"/></emitter>
        <emitter type="spot"><transform name="to_world"><lookat origin="0.5, 0, 0.5" target="0.5, 1, 0.5"/></transform><rgb name="intensity" value="2"/></emitter>"#,
        &dir,
    );
}

#[test]
fn point_light_inside_a_sphere() {
    let dir = scratch();
    check(
        "light_inside_sphere",
        r#"<shape type="sphere"><float name="radius" value="0.6"/><point name="center" x="0" y="0.6" z="0"/><ref id="grey"/></shape>
        <emitter type="point"><point name="position" x="0" y="0.6" z="0"/><rgb name="intensity" value="10"/></emitter>
        <emitter type="point"><point name="position" x="0.1" y="0.5" z="0.2"/><rgb name="intensity" value="10"/></emitter>
        <shape type="sphere"><float name="radius" value="0.2"/><point name="center" x="0" y="0.6" z="0"/>
          <emitter type="area"><rgb name="radiance" value="3"/></emitter></shape>"#,
        &dir,
    );
}
