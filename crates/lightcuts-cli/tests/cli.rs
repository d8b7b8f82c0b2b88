//! The command line as users call it: exit codes and the messages bad input produces.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn lightcuts(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lightcuts"))
        .args(args)
        .output()
        .expect("run lightcuts")
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lightcuts-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A minimal valid scene around `body`, so each test breaks exactly one thing.
fn scene(body: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film>
    </sensor>
    <emitter type="point"><point name="position" x="0" y="0" z="3"/><rgb name="intensity" value="5"/></emitter>
{body}
</scene>
"#
    )
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Runs `render` and expects failure whose stderr contains every needle.
fn expect_failure(scene: &Path, extra: &[&str], needles: &[&str]) -> String {
    let out_path = scene.with_extension("exr");
    let mut args = vec![
        "render",
        scene.to_str().unwrap(),
        "-o",
        out_path.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = lightcuts(&args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(
        !out.status.success(),
        "expected failure, got success; stderr:\n{err}"
    );
    for n in needles {
        assert!(err.contains(n), "stderr lacks {n:?}:\n{err}");
    }
    assert!(
        !out_path.exists(),
        "a failed render must not write {}",
        out_path.display()
    );
    err
}

#[test]
fn xml_syntax_error_names_file_and_line() {
    let d = tmpdir("syntax");
    let text = scene("<shape type=\"sphere\">\n  <float name=\"radius\" value=\"1\">\n</shape>");
    let p = write(&d, "broken.xml", &text);
    expect_failure(&p, &[], &["broken.xml:"]);
}

#[test]
fn missing_scene_file_is_reported() {
    let d = tmpdir("missing");
    expect_failure(&d.join("nope.xml"), &[], &["nope.xml"]);
}

#[test]
fn scene_and_reference_paths_must_be_regular_files() {
    // A directory or a device as the scene, or as an image to compare, would otherwise hang
    // (a FIFO, /dev/zero) or fail with a confusing message.
    let d = tmpdir("irregular");
    expect_failure(&d, &[], &["not a regular file"]);
    let img = d.join("a.exr");
    let out = lightcuts(&["compare", d.to_str().unwrap(), img.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("not a regular file"), "{err}");
    if Path::new("/dev/zero").exists() {
        let out = lightcuts(&["compare", "/dev/zero", "/dev/zero"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("/dev/zero: not a regular file"), "{err}");
    }
}

#[test]
fn missing_mesh_names_the_element() {
    let d = tmpdir("mesh");
    let p = write(
        &d,
        "scene.xml",
        &scene(r#"<shape type="obj"><string name="filename" value="gone.obj"/></shape>"#),
    );
    expect_failure(&p, &[], &["scene.xml:", "gone.obj"]);
}

#[test]
fn truncated_binary_ply_is_an_error() {
    let d = tmpdir("ply");
    let mut ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n".to_vec();
    ply.extend_from_slice(&[0u8; 20]); // 3 vertices need 36 bytes
    std::fs::write(d.join("cut.ply"), &ply).unwrap();
    let p = write(
        &d,
        "scene.xml",
        &scene(r#"<shape type="ply"><string name="filename" value="cut.ply"/></shape>"#),
    );
    expect_failure(&p, &[], &["cut.ply"]);
}

#[test]
fn unknown_plugin_warns_and_strict_fails() {
    let d = tmpdir("unknown");
    let p = write(
        &d,
        "scene.xml",
        &scene(r#"<shape type="sphere"><bsdf type="fancy_new_bsdf"/></shape>"#),
    );
    let out_path = d.join("ok.exr");
    let out = lightcuts(&[
        "render",
        p.to_str().unwrap(),
        "-o",
        out_path.to_str().unwrap(),
        "--spp",
        "1",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("warning") && err.contains("fancy_new_bsdf") && err.contains("scene.xml:"),
        "{err}"
    );
    assert!(out_path.exists());
    expect_failure(&p, &["--strict"], &["fancy_new_bsdf", "scene.xml:"]);
}

#[test]
fn nan_in_a_matrix_is_an_error_naming_the_element() {
    let d = tmpdir("nan");
    let body = r#"<shape type="rectangle"><transform name="to_world"><matrix value="1 0 0 0 0 nan 0 0 0 0 1 0 0 0 0 1"/></transform></shape>"#;
    let p = write(&d, "scene.xml", &scene(body));
    expect_failure(&p, &[], &["scene.xml:", "matrix"]);
}

#[test]
fn undefined_parameter_is_an_error() {
    let d = tmpdir("param");
    let p = write(
        &d,
        "scene.xml",
        &scene(r#"<shape type="sphere"><float name="radius" value="$r"/></shape>"#),
    );
    expect_failure(&p, &[], &["scene.xml:", "r"]);
    // ... and -D supplies it.
    let out_path = d.join("ok.exr");
    let out = lightcuts(&[
        "render",
        p.to_str().unwrap(),
        "-o",
        out_path.to_str().unwrap(),
        "-D",
        "r=0.5",
        "--spp",
        "1",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `lightcuts render SCENE -o OUT --stats STATS EXTRA..`, which must succeed; the stats.
fn render_with_stats(scene: &Path, out: &Path, stats: &Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--stats",
        stats.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = lightcuts(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(stats).unwrap()).unwrap()
}

/// `lightcuts compare TEST REF --json`, which must succeed; its statistics.
fn compare_json(test: &Path, reference: &Path) -> serde_json::Value {
    let o = lightcuts(&[
        "compare",
        test.to_str().unwrap(),
        reference.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn render_writes_exr_png_and_stats_and_compare_reads_them() {
    let d = tmpdir("render");
    let p = write(
        &d,
        "scene.xml",
        &scene(r#"<shape type="sphere"><bsdf type="diffuse"/></shape>"#),
    );
    let exr = d.join("a.exr");
    let png = d.join("a.png");
    let stats = d.join("stats.json");
    let mut j = serde_json::Value::Null;
    for out in [&exr, &png] {
        j = render_with_stats(&p, out, &stats, &["--spp", "2"]);
    }
    assert_eq!(j["pixels"], 256);
    assert_eq!(j["samples"], 512);
    assert_eq!(j["point_lights"]["omni"], 1);
    assert!(j["shadow_rays"].as_u64().unwrap() > 0);
    assert!(j["cpu_seconds"].as_f64().is_some() && j["wall_seconds"].as_f64().is_some());
    assert_eq!(compare_json(&exr, &exr)["rel_rmse"], 0.0);
}

/// Without `--integrator` a render uses lightcuts (a Mitsuba user's `render scene.xml` must
/// not turn into a shadow ray per light per sample); `--integrator brute` still gives the
/// exact sum. A grid of 1024 point lights in front of a wall (1025 with the helper's):
/// lightcuts casts fewer rays than brute force's 1025 per sample, and agrees with it.
#[test]
fn default_integrator_is_lightcuts() {
    let d = tmpdir("default-integrator");
    let mut lights = String::new();
    for i in 0..1024 {
        let (x, y) = ((i % 32) as f32 * 0.1 - 1.55, (i / 32) as f32 * 0.1 - 1.55);
        lights += &format!(
            r#"<emitter type="point"><point name="position" x="{x}" y="{y}" z="2"/><rgb name="intensity" value="0.02"/></emitter>"#
        );
    }
    let p = write(
        &d,
        "scene.xml",
        &scene(&format!(
            r#"<shape type="rectangle"><transform name="to_world"><scale value="4"/></transform><bsdf type="diffuse"/></shape>{lights}"#
        )),
    );
    let run = |name: &str, extra: &[&str]| {
        let (out, stats) = (
            d.join(format!("{name}.exr")),
            d.join(format!("{name}.json")),
        );
        let j = render_with_stats(&p, &out, &stats, extra);
        (out, j)
    };
    let direct = ["--spp", "1", "--max-depth", "2"];
    let (default_out, default) = run("default", &direct);
    let (brute_out, brute) = run("brute", &[&direct[..], &["--integrator", "brute"]].concat());
    assert_eq!(default["integrator"], "lightcuts", "{default}");
    assert_eq!(brute["integrator"], "brute", "{brute}");
    let rays = |j: &serde_json::Value| j["shadow_rays"].as_u64().unwrap();
    assert_eq!(brute["point_lights"]["omni"], 1025);
    assert_eq!(rays(&brute), 1025 * brute["samples"].as_u64().unwrap());
    assert!(
        rays(&default) < rays(&brute) / 2,
        "{} vs {}",
        rays(&default),
        rays(&brute)
    );
    let err = compare_json(&default_out, &brute_out)["mean_rel_error"]
        .as_f64()
        .unwrap();
    assert!(err > 0.0 && err < 0.02, "mean relative error {err}");
}

/// Without `-o` the image goes where `mitsuba` puts it: the scene's name with .exr, next to
/// the scene (not the working directory).
#[test]
fn output_defaults_to_the_scene_name_next_to_it() {
    let d = tmpdir("default-output");
    let p = write(
        &d,
        "wall.xml",
        &scene(r#"<shape type="rectangle"><bsdf type="diffuse"/></shape>"#),
    );
    let o = lightcuts(&["render", p.to_str().unwrap(), "--spp", "1", "--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let exr = d.join("wall.exr");
    assert!(exr.exists(), "no {}", exr.display());
    assert_eq!(compare_json(&exr, &exr)["rel_rmse"], 0.0);
}

/// `--integrator mdlc` and `mdlc-brute` render per pixel from the same gather points: the
/// stats carry the gather points, pairs and cut sizes, and the two images agree.
#[test]
fn mdlc_renders_with_gather_stats_and_matches_its_exact_pairs() {
    let d = tmpdir("mdlc");
    let p = write(
        &d,
        "scene.xml",
        &scene(r#"<shape type="sphere"><bsdf type="diffuse"/></shape>"#),
    );
    let mut images = vec![];
    for integrator in ["mdlc", "mdlc-brute"] {
        let (out, stats) = (
            d.join(format!("{integrator}.exr")),
            d.join(format!("{integrator}.json")),
        );
        let extra = ["--integrator", integrator, "--spp", "8", "--max-depth", "2"];
        let j = render_with_stats(&p, &out, &stats, &extra);
        assert_eq!(j["integrator"], integrator);
        let m = &j["render"]["mdlc"];
        let gather = m["gather_points_per_pixel"].as_f64().unwrap();
        assert!(gather > 0.0 && gather <= 8.0, "{m}");
        // Direct light only, one light: pairs = gather points.
        assert!(
            (m["pairs_per_pixel"].as_f64().unwrap() - gather).abs() < 1e-9,
            "{m}"
        );
        assert!(m["avg_cut_size"].as_f64().unwrap() > 0.0, "{m}");
        images.push(out);
    }
    let c = compare_json(&images[0], &images[1]);
    assert!(c["mean_rel_error"].as_f64().unwrap() < 0.01, "{c}");
}

#[test]
fn info_counts_point_lights_of_the_bundled_cornell_box() {
    let p = repo().join("scenes/cornell-box/scene.xml");
    let o = lightcuts(&[
        "info",
        p.to_str().unwrap(),
        "--json",
        "--area-samples",
        "100",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["point_lights"]["oriented"], 100);
    assert!(j["triangles"].as_u64().unwrap() > 10);
}

#[test]
fn time_samples_set_the_instants_of_the_bundled_motion_scene() {
    let p = repo().join("scenes/motion-wheel/scene.xml");
    let info = |extra: &[&str]| {
        let mut args = vec![
            "info",
            p.to_str().unwrap(),
            "--json",
            "--area-samples",
            "64",
        ];
        args.extend_from_slice(extra);
        let o = lightcuts(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let j = info(&["--time-samples", "8"]);
    let times = j["time_instants"].as_array().unwrap();
    assert_eq!(times.len(), 8);
    assert_eq!(times[0].as_f64().unwrap(), 1.0 / 16.0);
    // One copy of each moving point and spot light per instant, plus the 192 static ones.
    assert_eq!(j["point_lights"]["omni"], 192 + 2 * 8);
    // Animated: 256 instants unless told otherwise.
    assert_eq!(info(&[])["time_instants"].as_array().unwrap().len(), 256);
    let o = lightcuts(&["info", p.to_str().unwrap(), "--time-samples", "0"]);
    assert!(!o.status.success());
}

#[test]
fn sigint_writes_a_partial_file_and_leaves_the_output_alone() {
    let d = tmpdir("sigint");
    let scene = d.join("room.xml");
    let g = lightcuts(&[
        "generate",
        "room",
        "--lights",
        "20000",
        "--res",
        "96",
        "-o",
        scene.to_str().unwrap(),
    ]);
    assert!(g.status.success(), "{}", String::from_utf8_lossy(&g.stderr));
    let out = d.join("out.exr");
    std::fs::write(&out, b"an earlier good render").unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_lightcuts"))
        .args([
            "render",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--spp",
            "1",
            "--threads",
            "1",
            // Brute force: slow enough (20000 rays per pixel) to be interrupted mid-render.
            "--integrator",
            "brute",
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(2500));
    let k = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(k.success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success(),
        "an interrupted render must exit non-zero: {err}"
    );
    assert!(
        err.contains("interrupted") && err.contains("out.partial.exr"),
        "{err}"
    );
    assert_eq!(
        std::fs::read(&out).unwrap(),
        b"an earlier good render",
        "the requested output was touched"
    );
    let partial =
        lightcuts::film::read_image(&d.join("out.partial.exr")).expect("readable partial EXR");
    assert_eq!((partial.width, partial.height), (96, 96));
}
