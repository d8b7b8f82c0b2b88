//! Textured area lights: a `bitmap` radiance is sampled where it is, each oriented light
//! carrying the texture's value at its sample's uv.

use lightcuts::error::Diagnostics;
use lightcuts::film::write_png;
use lightcuts::lights::{self, LightOptions};
use lightcuts::scene::{self, LoadOptions};
use lightcuts::Rgb;

/// A 2 m × 2 m rectangle emitting a 2×1 texture, black on the left (u < ½) and white on the
/// right, nearest filtering: every light with power must lie on the right half (x > 0, as
/// Mitsuba's rectangle has u = (x + 1) / 2), carry radiance 1 × A / n, and the total is A / 2.
#[test]
fn bitmap_radiance_is_sampled_where_it_is() {
    let dir = std::env::temp_dir().join(format!("lightcuts-texarea-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("half.png");
    write_png(&png, &[Rgb::ZERO, Rgb::ONE], 2, 1, 0.0).unwrap();
    let xml = format!(
        r#"<scene version="3.0.0">
    <sensor type="perspective">
        <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
    </sensor>
    <shape type="rectangle">
        <emitter type="area">
            <texture type="bitmap" name="radiance">
                <string name="filename" value="{}"/>
                <string name="filter_type" value="nearest"/>
            </texture>
        </emitter>
    </shape>
</scene>"#,
        png.display()
    );
    let scene = scene::load_str(
        &xml,
        &dir.join("scene.xml"),
        &LoadOptions::default(),
        &Diagnostics::new(false),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let n = 1000;
    let lights = lights::from_scene(
        &scene,
        &LightOptions {
            area_samples: n,
            ..Default::default()
        },
    );
    let area = 4.0;
    let lit = &lights.oriented;
    // About half the samples fall on the white half: strata follow each triangle's own
    // (warped) square, which the texel edge x = 0 cuts across, so not exactly half.
    assert!(
        (lit.len() as i64 - n as i64 / 2).abs() <= n as i64 / 50,
        "{}",
        lit.len()
    );
    let mut total = Rgb::ZERO;
    for l in lit {
        assert!(
            l.position.x > 0.0,
            "a light on the black half: {:?}",
            l.position
        );
        let want = area / n as f32;
        assert!(
            (l.intensity.r() - want).abs() < 1e-5 * want,
            "{:?}",
            l.intensity
        );
        total += l.intensity;
    }
    assert!((total.g() - area / 2.0).abs() < 0.01 * area, "{total:?}");
}
