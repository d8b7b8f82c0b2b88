use super::*;
use crate::emitters::Emitter;
use crate::scene::{self, LoadOptions};
use std::path::Path;

/// Sky frame +Z → world +Y (local X → X, local Y → −Z), the usual Y-up scene.
fn z_to_y() -> Transform {
    Transform::new(Mat4::from_mat3(Mat3::from_cols(Vec3::X, -Vec3::Z, Vec3::Y)))
}

fn y_up_sky(sun_elevation_deg: f32) -> SunSky {
    let e = sun_elevation_deg.to_radians();
    SunSky::new(SunSkyParams {
        sun: SunPosition::Direction(Vec3::new(0.0, e.sin(), -e.cos())),
        to_world: z_to_y(),
        ..Default::default()
    })
    .unwrap()
}

#[test]
fn sun_lights_carry_the_model_irradiance() {
    let sky = y_up_sky(35.0);
    let sun = sky.sun().unwrap();
    let omega = std::f64::consts::TAU * (1.0 - sun.angular_radius.cos());
    let zenith = (55f64).to_radians();
    let model = preetham::sun_radiance(3.0, zenith) * omega as f32;
    for c in 0..3 {
        assert!((sun.irradiance.0[c] / model.0[c] - 1.0).abs() < 1e-4);
    }
    for k in [1, SUN_LIGHTS, 16] {
        let lights = sky.sun_lights(k);
        assert_eq!(lights.len(), k);
        let mut facing = Rgb::ZERO;
        for l in &lights {
            // Each light lies inside the disk and its irradiance on a surface facing the sun's
            // centre differs from the full value by cos(< 0.27°).
            let off = (-l.direction).dot(sun.direction).clamp(-1.0, 1.0).acos() as f64;
            assert!(off <= sun.angular_radius * 1.0001, "{off}");
            facing += l.intensity * (-l.direction).dot(sun.direction);
        }
        for c in 0..3 {
            assert!(
                (facing.0[c] / sun.irradiance.0[c] - 1.0).abs() < 2e-5,
                "k={k}"
            );
        }
    }
}

/// The atmosphere's value of the sun's irradiance, independently integrated: the spectral
/// irradiance ∫ L(λ) dλ Ω over the visible range lies between the clear-sky direct-normal
/// values of a bright day, and widening the disk keeps the irradiance.
#[test]
fn sun_irradiance_is_physical_and_aperture_independent() {
    let half = (0.5 * SUN_APERTURE_DEG).to_radians();
    let omega = std::f64::consts::TAU * (1.0 - half.cos());
    let zenith = 30f64.to_radians();
    let visible: f64 = (380..=780)
        .map(|l| preetham::sun_spectral_radiance(l as f64, 3.0, zenith))
        .sum::<f64>()
        * omega;
    // Direct-normal irradiance in 380–780 nm on a clear day is roughly 400–600 W/m².
    assert!((350.0..650.0).contains(&visible), "{visible}");
    let base = y_up_sky(60.0).sun().unwrap().irradiance;
    let wide = SunSky::new(SunSkyParams {
        sun_aperture_deg: 5.0,
        sun: SunPosition::Direction(Vec3::new(
            0.0,
            60f32.to_radians().sin(),
            -60f32.to_radians().cos(),
        )),
        to_world: z_to_y(),
        ..Default::default()
    })
    .unwrap()
    .sun()
    .unwrap();
    for c in 0..3 {
        assert!((wide.irradiance.0[c] / base.0[c] - 1.0).abs() < 1e-4);
    }
}

/// Horizontal irradiance from the lat-long image (texel solid angles of Mitsuba's layout) equals
/// a fine direct quadrature of the sky over the upper hemisphere, and the image is mirror
/// symmetric about the sun's vertical plane (x = 0 here, sun towards −Z).
#[test]
fn sky_image_irradiance_and_symmetry() {
    let sky = y_up_sky(30.0);
    let (w, h) = (256u32, 129u32);
    let img = sky.sky_latlong(w, h);
    let mut e_img = 0.0f64;
    for y in 0..h {
        for x in 0..w {
            let d = latlong::pixel_direction(x, y, w, h);
            let l = img.texel(x, y).luminance() as f64;
            assert!(l.is_finite() && l >= 0.0);
            e_img += l * (d.y.max(0.0) as f64) * latlong::texel_solid_angle(y, w, h);
            let m = img.texel(w - 1 - x, y);
            let t = img.texel(x, y);
            for c in 0..3 {
                assert!(
                    (m.0[c] - t.0[c]).abs() <= 1e-4 * t.0[c].abs().max(1e-3),
                    "{x},{y}"
                );
            }
        }
    }
    // Midpoint rule in (cos θ, φ) over the hemisphere: dω = d(cos θ) dφ.
    let n = 800;
    let mut e_ref = 0.0f64;
    for i in 0..n {
        let mu = (i as f64 + 0.5) / n as f64;
        for j in 0..2 * n {
            let phi = (j as f64 + 0.5) / (2 * n) as f64 * std::f64::consts::TAU;
            let s = (1.0 - mu * mu).sqrt();
            let d = Vec3::new((s * phi.cos()) as f32, mu as f32, (s * phi.sin()) as f32);
            e_ref += sky.sky_radiance(d).luminance() as f64 * mu;
        }
    }
    e_ref *= std::f64::consts::TAU / (n * 2 * n) as f64;
    assert!(e_ref > 0.0 && e_ref.is_finite());
    assert!((e_img / e_ref - 1.0).abs() < 0.01, "{e_img} vs {e_ref}");
    // Nothing below the horizon.
    assert!(img.texel(3, h - 1).is_black());
}

fn load(xml: &str) -> (scene::Scene, Diagnostics) {
    let diag = Diagnostics::new(false);
    let xml = xml.replace("</scene>", r#"<sensor type="perspective"/></scene>"#);
    let s = scene::load_str(
        &xml,
        Path::new("sky-test.xml"),
        &LoadOptions::default(),
        &diag,
    )
    .unwrap();
    (s, diag)
}

fn sunsky_of(s: &scene::Scene) -> &SunSky {
    s.emitters
        .iter()
        .find_map(|e| match e {
            Emitter::SunSky(s) => Some(s.as_ref()),
            _ => None,
        })
        .expect("a sunsky emitter")
}

/// Mitsuba 3 `sunsky` with defaults puts the sun where Mitsuba does (its printed
/// `sun_direction`), and its lights reach the point-light conversion.
#[test]
fn mitsuba3_sunsky_from_xml() {
    let (s, diag) = load(
        r#"<scene version="3.0.0"><emitter type="sunsky"><float name="sky_scale" value="2"/></emitter></scene>"#,
    );
    let sky = sunsky_of(&s);
    let d = sky.sun().unwrap().direction;
    assert!(
        (d - Vec3::new(0.0513854, 0.691748, 0.720308)).length() < 2e-4,
        "{d:?}"
    );
    assert_eq!(sky.params().sky_scale, 2.0);
    let opts = crate::lights::LightOptions::default();
    let lights = crate::lights::from_scene(&s, &opts);
    // The sun as its directional lights, the sky as an environment's.
    assert_eq!(lights.origins.sun, SUN_LIGHTS);
    assert_eq!(lights.origins.sky, opts.env_lights);
    assert_eq!(lights.directional.len(), SUN_LIGHTS + opts.env_lights);
    assert!(s.environment().is_some_and(|e| e.is_sky));
    let w = diag.warnings();
    assert!(w.is_empty(), "{w:?}");
}

/// Mitsuba 0.6 forms: `sun` is the sun alone, `sky` the sky alone, both in 0.6's +Y-up frame.
#[test]
fn mitsuba06_sun_and_sky_from_xml() {
    let (s, _) = load(
        r#"<scene version="0.6.0"><emitter type="sun"><vector name="sunDirection" x="0" y="1" z="1"/><float name="sunRadiusScale" value="2"/></emitter></scene>"#,
    );
    let sun = sunsky_of(&s).sun().unwrap();
    assert!((sun.direction - Vec3::new(0.0, 1.0, 1.0).normalize()).length() < 1e-5);
    assert!((sun.angular_radius - SUN_APERTURE_DEG.to_radians()).abs() < 1e-9);
    assert!(sunsky_of(&s).sky_radiance(Vec3::Y).is_black());

    let (s, _) = load(
        r#"<scene version="0.6.0"><emitter type="sky"><float name="turbidity" value="4"/></emitter></scene>"#,
    );
    let sky = sunsky_of(&s);
    assert!(sky.sun().is_none());
    assert!(!sky.sky_radiance(Vec3::Y).is_black(), "0.6's zenith is +Y");
    assert!(sky.sky_radiance(-Vec3::Y).is_black());
}

#[test]
fn bad_parameters_name_the_element() {
    let diag = Diagnostics::new(false);
    let xml = "<scene version=\"3.0.0\">\n<emitter type=\"sunsky\"><float name=\"turbidity\" value=\"11\"/></emitter></scene>";
    let Err(err) = scene::load_str(xml, Path::new("bad.xml"), &LoadOptions::default(), &diag)
    else {
        panic!("turbidity 11 accepted");
    };
    let err = err.to_string();
    assert!(
        err.contains("bad.xml") && err.contains("sunsky") && err.contains("turbidity"),
        "{err}"
    );
    let xml = r#"<scene version="3.0.0"><emitter type="sunsky"><integer name="month" value="13"/></emitter></scene>"#;
    assert!(scene::load_str(xml, Path::new("bad.xml"), &LoadOptions::default(), &diag).is_err());
}

/// Night: Mitsuba emits nothing; we warn and give no lights.
#[test]
fn sun_below_horizon_emits_nothing() {
    let (s, diag) = load(
        r#"<scene version="3.0.0"><emitter type="sunsky"><float name="hour" value="2"/></emitter></scene>"#,
    );
    let sky = sunsky_of(&s);
    assert!(sky.sun().is_none() && sky.sun_lights(4).is_empty());
    assert!(sky.sky_latlong(16, 8).texels.iter().all(|t| t.is_black()));
    assert!(diag
        .warnings()
        .iter()
        .any(|w| w.contains("below the horizon")));
}
