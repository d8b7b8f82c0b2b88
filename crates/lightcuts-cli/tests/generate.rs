//! `lightcuts generate`: the scenes it writes load back with the counts asked for, are
//! deterministic in the seed, keep total power independent of N, and render.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn lightcuts(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lightcuts"))
        .args(args)
        .output()
        .expect("run lightcuts")
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lightcuts-gen-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `lightcuts generate room` with `extra` args into `dir/name`; panics on failure.
fn generate(dir: &Path, name: &str, extra: &[&str]) -> PathBuf {
    let out = dir.join(name);
    let mut args = vec!["generate", "room", "-o", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = lightcuts(&args);
    assert!(
        o.status.success(),
        "generate {extra:?} failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    out
}

fn info(scene: &Path) -> Value {
    let o = lightcuts(&["info", "--strict", "--json", scene.to_str().unwrap()]);
    assert!(
        o.status.success(),
        "info failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("info --json prints JSON")
}

/// Rectangles (floor, ceiling, 4 walls), 16 cubes, 2 spheres.
const ROOM_SHAPES: u64 = 24;

/// Sum over point emitters of the luminance of their `intensity`, read from the XML text.
fn total_point_luminance(xml: &str) -> (usize, f64) {
    let mut n = 0;
    let mut sum = 0.0;
    for line in xml
        .lines()
        .filter(|l| l.contains(r#"<emitter type="point">"#))
    {
        let key = r#"<rgb name="intensity" value=""#;
        let start = line.find(key).expect("point has an rgb intensity") + key.len();
        let end = start + line[start..].find('"').unwrap();
        let v: Vec<f64> = line[start..end]
            .split(',')
            .map(|t| t.trim().parse().unwrap())
            .collect();
        assert_eq!(v.len(), 3, "{line}");
        sum += 0.2126 * v[0] + 0.7152 * v[1] + 0.0722 * v[2];
        n += 1;
    }
    (n, sum)
}

#[test]
fn generate_point_room_has_exactly_n_point_lights_and_the_room_shapes() {
    let d = tmpdir("count");
    let p = generate(&d, "room.xml", &["--lights", "1000", "--seed", "3"]);
    let j = info(&p);
    assert_eq!(j["point_lights"]["omni"], 1000, "{j}");
    assert_eq!(j["point_lights"]["oriented"], 0, "{j}");
    assert_eq!(j["point_lights"]["directional"], 0, "{j}");
    assert_eq!(j["emitters"]["point"], 1000, "{j}");
    assert_eq!(j["emitters"].as_object().unwrap().len(), 1, "{j}");
    assert_eq!(j["shapes"], ROOM_SHAPES, "{j}");
    // 9 diffuse, roughplastic, roughconductor (the lamp material is unused without area lights).
    assert_eq!(j["bsdfs"], 11, "{j}");
    assert_eq!(j["warnings"], 0, "{j}");
    assert_eq!(j["film"]["width"], 256);
    assert_eq!(j["spp"], 64);
    assert_eq!(j["integrator"]["max_depth"], 2);
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(text.contains(r#"<scene version="3.0.0">"#));
    assert!(text.contains(r#"type="roughplastic""#) && text.contains(r#"type="roughconductor""#));
    // About 150 bytes per point light.
    let bytes = text.len() as f64;
    assert!(bytes < 1000.0 * 160.0 + 12_000.0, "{bytes} bytes");
}

#[test]
fn generate_res_and_spp_become_scene_defaults() {
    let d = tmpdir("defaults");
    let p = generate(&d, "r.xml", &["--lights", "5", "--res", "48", "--spp", "3"]);
    let j = info(&p);
    assert_eq!(j["film"]["width"], 48, "{j}");
    assert_eq!(j["film"]["height"], 48, "{j}");
    assert_eq!(j["spp"], 3, "{j}");
}

#[test]
fn generate_same_seed_same_bytes_different_seed_different_bytes() {
    let d = tmpdir("seed");
    for kind in ["point", "mixed"] {
        let a = generate(
            &d,
            "a.xml",
            &["--lights", "300", "--seed", "7", "--kind", kind],
        );
        let a = std::fs::read(a).unwrap();
        let b = generate(
            &d,
            "b.xml",
            &["--lights", "300", "--seed", "7", "--kind", kind],
        );
        let b = std::fs::read(b).unwrap();
        let c = generate(
            &d,
            "c.xml",
            &["--lights", "300", "--seed", "8", "--kind", kind],
        );
        let c = std::fs::read(c).unwrap();
        assert_eq!(a, b, "{kind}: same seed must give identical bytes");
        assert_ne!(a, c, "{kind}: different seeds must differ");
        assert_eq!(a.len() / 1000, c.len() / 1000, "{kind}: same structure");
    }
}

#[test]
fn generate_total_intensity_does_not_depend_on_n() {
    let d = tmpdir("power");
    let mut sums = Vec::new();
    for n in [100, 1000] {
        let p = generate(&d, &format!("n{n}.xml"), &["--lights", &n.to_string()]);
        let (count, sum) = total_point_luminance(&std::fs::read_to_string(p).unwrap());
        assert_eq!(count, n);
        sums.push(sum);
    }
    assert!(
        (sums[0] / sums[1] - 1.0).abs() < 0.01,
        "sum of intensities: {} at N=100, {} at N=1000",
        sums[0],
        sums[1]
    );
    // And each light's is ∝ 1/N: the mean intensity falls tenfold.
    assert!(sums[0] > 1.0);
}

#[test]
fn generate_area_room_has_n_area_emitters() {
    let d = tmpdir("area");
    let p = generate(&d, "a.xml", &["--lights", "1000", "--kind", "area"]);
    let j = info(&p);
    assert_eq!(j["emitters"]["area"], 1000, "{j}");
    assert_eq!(j["emitters"].as_object().unwrap().len(), 1, "{j}");
    assert_eq!(j["shapes"], ROOM_SHAPES + 1000, "{j}");
    // Every emitter gets at least one of the (default 4096) oriented lights.
    assert!(
        j["point_lights"]["oriented"].as_u64().unwrap() >= 1000,
        "{j}"
    );
    assert_eq!(j["point_lights"]["omni"], 0, "{j}");
}

#[test]
fn generate_spot_and_mixed_rooms_have_the_expected_emitters() {
    let d = tmpdir("mixed");
    let p = generate(&d, "s.xml", &["--lights", "250", "--kind", "spot"]);
    let j = info(&p);
    assert_eq!(j["emitters"]["spot"], 250, "{j}");
    assert_eq!(j["point_lights"]["omni"], 250, "{j}");

    let p = generate(&d, "m.xml", &["--lights", "1000", "--kind", "mixed"]);
    let j = info(&p);
    let e = &j["emitters"];
    assert_eq!(e["point"], 600, "{j}");
    assert_eq!(e["spot"], 200, "{j}");
    assert_eq!(e["area"], 200, "{j}");
    assert_eq!(e["directional"], 1, "{j}");
    assert_eq!(j["point_lights"]["directional"], 1, "{j}");
    // The right wall is four panels around the window.
    assert_eq!(j["shapes"], ROOM_SHAPES + 3 + 200, "{j}");
}

#[test]
fn generate_room_renders_and_is_not_black() {
    let d = tmpdir("render");
    for kind in ["point", "mixed"] {
        let p = generate(
            &d,
            &format!("{kind}.xml"),
            &["--lights", "200", "--kind", kind],
        );
        let img = d.join(format!("{kind}.exr"));
        let o = lightcuts(&[
            "render",
            p.to_str().unwrap(),
            "-o",
            img.to_str().unwrap(),
            "-D",
            "res=32",
            "--spp",
            "1",
            "-q",
        ]);
        assert!(
            o.status.success(),
            "render failed:\n{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let im = lightcuts::film::read_image(&img).unwrap();
        assert_eq!((im.width, im.height), (32, 32));
        let rgb = im.rgb().expect("RGB channels");
        let lit = rgb.iter().filter(|c| c.luminance() > 1e-3).count();
        let mean: f32 = rgb.iter().map(|c| c.luminance()).sum::<f32>() / rgb.len() as f32;
        assert!(
            lit > rgb.len() / 2,
            "{kind}: only {lit} of {} pixels lit",
            rgb.len()
        );
        assert!(mean.is_finite() && mean > 0.01, "{kind}: mean {mean}");
    }
}

#[test]
fn generate_bad_arguments_and_unwritable_output_fail_cleanly() {
    let d = tmpdir("bad");
    let o = lightcuts(&["generate", "room", "--lights", "0", "-o", "x.xml"]);
    assert!(!o.status.success());
    let missing = d.join("no-such-dir").join("room.xml");
    let o = lightcuts(&[
        "generate",
        "room",
        "--lights",
        "10",
        "-o",
        missing.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("room.xml"), "error must name the file: {err}");
    assert!(!missing.exists());
}
