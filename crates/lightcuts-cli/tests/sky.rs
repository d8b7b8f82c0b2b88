//! `lightcuts sky`: the lat-long EXR it writes, read back, is the library's sky.

use std::path::PathBuf;
use std::process::Command;

use lightcuts::emitters::sunsky::{latlong, SunPosition, SunSky, SunSkyParams};
use lightcuts::math::{Mat3, Mat4, Transform, Vec3};

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lightcuts-cli-sky-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn sky_exr_matches_library_sky() {
    let dir = out_dir("elev");
    let out = dir.join("sky.exr");
    let r = Command::new(env!("CARGO_BIN_EXE_lightcuts"))
        .args([
            "sky",
            "--y-up",
            "--sun-elevation",
            "30",
            "--sun-azimuth",
            "180",
            "--turbidity",
            "4",
        ])
        .args(["--width", "64", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let img = lightcuts::film::read_exr(&out).unwrap();
    assert_eq!((img.width, img.height), (64, 33));
    let rgb = img.rgb().unwrap();
    // The same sky built directly: sun due south (sky +X), zenith on world +Y.
    let e = 30f32.to_radians();
    let sky = SunSky::new(SunSkyParams {
        turbidity: 4.0,
        sun: SunPosition::Direction(Vec3::new(e.cos(), e.sin(), 0.0)),
        to_world: Transform::new(Mat4::from_mat3(Mat3::from_cols(Vec3::X, -Vec3::Z, Vec3::Y))),
        ..Default::default()
    })
    .unwrap();
    for (y, x) in [(0u32, 0u32), (8, 10), (15, 40), (16, 63)] {
        let want = sky.sky_radiance(latlong::pixel_direction(x, y, 64, 33));
        let got = rgb[(y * 64 + x) as usize];
        for c in 0..3 {
            assert!(
                (got.0[c] - want.0[c]).abs() <= 1e-5 * want.0[c].max(1e-3),
                "{x},{y}"
            );
        }
        assert!(want.luminance() > 0.0);
    }
    // Lower hemisphere is black.
    assert!(rgb[(32 * 64 + 5) as usize].is_black());
}

#[test]
fn sky_from_scene_and_bad_input() {
    let dir = out_dir("scene");
    let scene =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/sky-check/scene_sunsky.xml");
    let out = dir.join("sky.exr");
    let r = Command::new(env!("CARGO_BIN_EXE_lightcuts"))
        .args(["sky", "--width", "32", "--scene"])
        .arg(&scene)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(out.is_file());
    // A scene without a sky is refused by name.
    let bad = dir.join("nosky.xml");
    std::fs::write(
        &bad,
        r#"<scene version="3.0.0"><sensor type="perspective"/></scene>"#,
    )
    .unwrap();
    let r = Command::new(env!("CARGO_BIN_EXE_lightcuts"))
        .args(["sky", "--scene"])
        .arg(&bad)
        .arg("-o")
        .arg(dir.join("x.exr"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        !r.status.success() && err.contains("nosky.xml") && err.contains("sky"),
        "{err}"
    );
    assert!(!dir.join("x.exr").exists());
}
