//! Mitsuba's instancing (`shapegroup` + `instance`): what the loader builds from it — every
//! shape of the group, placed by each instance's transform, normals outward under mirroring,
//! moving with an animated instance — and the errors for what Mitsuba refuses too. The
//! bundled `scenes/instances` against Mitsuba is in `tests/mitsuba_references.rs`.

mod common;

use lightcuts::math::Vec3;
use lightcuts::scene::{self, LoadOptions, Scene};
use lightcuts::Diagnostics;

fn base() -> std::path::PathBuf {
    common::repo_root().join("scenes/instances/test.xml")
}

/// `body` in a scene with a sensor and a point light; `time_samples` for an animated one.
fn load_with(body: &str, time_samples: Option<u32>) -> lightcuts::Result<Scene> {
    let xml = format!(
        r#"<scene version="3.0.0">
    <sensor type="perspective">
        <transform name="to_world"><lookat origin="0, 1, 6" target="0, 0.5, 0" up="0, 1, 0"/></transform>
        <float name="shutter_open" value="0"/><float name="shutter_close" value="1"/>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    <emitter type="point"><point name="position" x="0" y="3" z="2"/><rgb name="intensity" value="1, 1, 1"/></emitter>
    {body}
</scene>"#
    );
    let opts = LoadOptions {
        time_samples,
        ..Default::default()
    };
    scene::load_str(&xml, &base(), &opts, &Diagnostics::new(true))
}

fn load(body: &str) -> lightcuts::Result<Scene> {
    load_with(body, None)
}

const GROUP: &str = r#"
    <shape type="shapegroup" id="g">
        <shape type="obj"><string name="filename" value="gem.obj"/></shape>
        <shape type="rectangle"><transform name="to_world"><translate y="-1"/></transform></shape>
    </shape>"#;

fn instance(transform: &str) -> String {
    format!(
        r#"<shape type="instance"><ref id="g"/><transform name="to_world">{transform}</transform></shape>"#
    )
}

/// Mean of a mesh's vertices.
fn centre(s: &Scene, i: usize) -> Vec3 {
    let p = &s.meshes[i].positions;
    p.iter().copied().sum::<Vec3>() / p.len() as f32
}

#[test]
fn each_instance_places_every_shape_of_its_group() {
    let body = format!(
        "{GROUP}{}{}",
        instance(r#"<translate x="-2"/>"#),
        instance(r#"<scale value="2"/><translate x="3" z="-1"/>"#)
    );
    let s = load(&body).unwrap_or_else(|e| panic!("{e}"));
    // The group itself draws nothing: two shapes per instance.
    assert_eq!(s.meshes.len(), 4);
    let gem =
        lightcuts::shapes::read_obj(&common::repo_root().join("scenes/instances/gem.obj"), false)
            .unwrap_or_else(|e| panic!("{e}"));
    for (k, (scale, offset)) in [
        (1.0, Vec3::new(-2.0, 0.0, 0.0)),
        (2.0, Vec3::new(3.0, 0.0, -1.0)),
    ]
    .into_iter()
    .enumerate()
    {
        let m = &s.meshes[2 * k];
        assert_eq!(m.positions.len(), gem.positions.len());
        for (p, q) in m.positions.iter().zip(&gem.positions) {
            assert!((*p - (*q * scale + offset)).length() < 1e-5, "{p} vs {q}");
        }
        // The rectangle: its own to_world (y − 1) inside the group, then the instance's.
        let c = centre(&s, 2 * k + 1);
        assert!(
            (c - (Vec3::new(0.0, -scale, 0.0) + offset)).length() < 1e-5,
            "{c}"
        );
    }
}

/// Mitsuba's instance transforms normals as normals: under a mirror the gem's faces still
/// face out (a one-sided diffuse gem would otherwise turn black), for a loaded mesh too.
#[test]
fn a_mirrored_instance_keeps_its_normals_outward() {
    let body = format!(
        "{GROUP}{}",
        instance(r#"<scale x="-1"/><translate x="1"/>"#)
    );
    let s = load(&body).unwrap_or_else(|e| panic!("{e}"));
    let gem = &s.meshes[0];
    let c = Vec3::new(1.0, 0.2, 0.0);
    for t in 0..gem.triangle_count() {
        let [a, b, d] = gem.vertices(t);
        let mid = (a + b + d) / 3.0;
        assert!(
            gem.face_normal(t).dot(mid - c) > 0.0,
            "face {t} points inward"
        );
    }
}

#[test]
fn an_animated_instance_moves_its_shapes() {
    let body = format!(
        r#"{GROUP}
    <shape type="instance"><ref id="g"/>
        <animation name="to_world">
            <transform time="0"><translate x="0"/></transform>
            <transform time="1"><translate x="2"/></transform>
        </animation>
    </shape>"#
    );
    let s = load_with(&body, Some(4)).unwrap_or_else(|e| panic!("{e}"));
    assert!(s.motion.moves(0) && s.motion.moves(1));
    let first = s.mesh_at(0, 0).positions[0];
    let last = s.mesh_at(0, 3).positions[0];
    // Four instants at the middle of equal steps of the shutter, or at its ends: 1.5 to 2 m.
    assert!(last.x - first.x > 1.4, "{first} → {last}");
}

/// What Mitsuba refuses: emitters in a group, nested instancing, an instance without its
/// group; each error names the file, line and element.
#[test]
fn what_mitsuba_refuses_is_an_error_naming_the_element() {
    let cases = [
        (
            r#"<shape type="shapegroup" id="g"><shape type="sphere"><emitter type="area"><rgb name="radiance" value="1"/></emitter></shape></shape>"#,
            "instancing of emitters",
        ),
        (
            r#"<shape type="shapegroup" id="h"><shape type="sphere"/></shape>
               <shape type="shapegroup" id="g"><shape type="instance"><ref id="h"/></shape></shape>"#,
            "nested instancing",
        ),
        (
            r#"<shape type="instance"/>"#,
            "needs a <ref> to a shapegroup",
        ),
        (
            r#"<shape type="sphere" id="s"/><shape type="instance"><ref id="s"/></shape>"#,
            "must refer to a shapegroup",
        ),
        (
            r#"<shape type="shapegroup" id="g"><bsdf type="diffuse"/></shape>"#,
            "holds only shapes",
        ),
    ];
    for (body, expect) in cases {
        let e = match load(body) {
            Ok(_) => panic!("loaded: {body}"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains(expect), "{e}");
        assert!(e.contains("test.xml:"), "no file and line: {e}");
    }
}
