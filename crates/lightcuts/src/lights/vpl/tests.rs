//! The tracer against closed-form energy: inside a closed box of albedo ρ every particle is
//! absorbed eventually, so the VPLs' total power π Σ I is Φ Σ_{k=1..K} ρ^k (K = max_depth − 2).

use super::*;
use crate::error::Diagnostics;
use crate::scene::{load_str, LoadOptions};

fn closed_box(rho: f32, emitter: &str) -> Scene {
    let xml = format!(
        r#"<scene version="3.0.0">
            <integrator type="path"><integer name="max_depth" value="-1"/></integrator>
            <sensor type="perspective">
                <transform name="to_world"><lookat origin="0,0,0.5" target="0,0,0" up="0,1,0"/></transform>
                <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
            </sensor>
            <shape type="cube">
                <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="{rho}"/></bsdf></bsdf>
            </shape>
            {emitter}
        </scene>"#
    );
    load_str(
        &xml,
        std::path::Path::new("."),
        &LoadOptions::default(),
        &Diagnostics::new(true),
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

/// [`super::trace`] with the scene's own distant lights (directional emitters, sun, env).
fn trace(scene: &Scene, opts: &VplOptions) -> Vec<OrientedLight> {
    trace_all(scene, opts).surface
}

/// [`trace`], surface and volume VPLs.
fn trace_all(scene: &Scene, opts: &VplOptions) -> Vpls {
    let direct = crate::lights::from_scene(
        scene,
        &crate::lights::LightOptions {
            vpl_paths: 0,
            ..Default::default()
        },
    );
    super::trace(scene, opts, &direct.directional)
}

const POINT: &str = r#"<emitter type="point"><point name="position" x="0.1" y="-0.2" z="0.3"/>
    <rgb name="intensity" value="2"/></emitter>"#;

fn power(scene: &Scene, paths: usize, max_depth: i64, seed: u64) -> (usize, f64) {
    let v = trace(
        scene,
        &VplOptions {
            paths,
            max_depth,
            seed,
        },
    );
    (v.len(), total_power(&v).luminance() as f64)
}

#[test]
fn closed_box_power_is_the_geometric_series() {
    let phi = 4.0 * std::f64::consts::PI * 2.0;
    for (rho, max_depth) in [(0.5f64, -1i64), (0.5, 4), (0.8, 3), (0.8, -1)] {
        let scene = closed_box(rho as f32, POINT);
        let k = if max_depth < 0 { 400 } else { max_depth - 2 };
        let expect: f64 = (1..=k).map(|i| phi * rho.powi(i as i32)).sum();
        let (_, got) = power(&scene, 40_000, max_depth, 3);
        let rel = (got - expect) / expect;
        assert!(
            rel.abs() < 0.02,
            "rho {rho} max_depth {max_depth}: {got} vs {expect} ({rel:+.4})"
        );
    }
}

#[test]
fn area_spot_and_projector_emitters_deliver_their_power() {
    // A small area light facing +y inside the box: Φ = π L A (one-sided), A = 0.2².
    let area = r#"<shape type="rectangle">
        <transform name="to_world"><scale x="0.1" y="0.1"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area"><rgb name="radiance" value="3"/></emitter></shape>"#;
    let scene = closed_box(0.5, area);
    let phi = std::f64::consts::PI * 3.0 * 0.04;
    let (_, got) = power(&scene, 40_000, 3, 1);
    // One bounce: ρ Φ (the black light absorbs what comes back, but max_depth 3 stops first).
    assert!(
        (got / (0.5 * phi) - 1.0).abs() < 0.02,
        "{got} vs {}",
        0.5 * phi
    );
    // A spot with no transition (beam = cutoff): Φ = I · 2π (1 − cos θ_c).
    let spot = r#"<emitter type="spot"><float name="cutoff_angle" value="30"/>
        <float name="beam_width" value="30"/><rgb name="intensity" value="2"/>
        <transform name="to_world"><lookat origin="0,0,0" target="0,-1,0" up="0,0,1"/></transform></emitter>"#;
    let scene = closed_box(0.5, spot);
    let phi = 2.0 * 2.0 * std::f64::consts::PI * (1.0 - 30f64.to_radians().cos());
    let (_, got) = power(&scene, 40_000, 3, 1);
    assert!(
        (got / (0.5 * phi) - 1.0).abs() < 0.02,
        "{got} vs {}",
        0.5 * phi
    );
    // A projector of a constant image E (scale s, fov 60°, square): I = π s E / cos³θ over
    // the frustum, dω = cos³θ dA on the plane z = 1, so Φ = π s E · (2 tan 30°)².
    let projector = r#"<emitter type="projector"><float name="fov" value="60"/>
        <rgb name="irradiance" value="1.5"/><float name="scale" value="2"/>
        <transform name="to_world"><lookat origin="0,0,0" target="0,-1,0" up="0,0,1"/></transform></emitter>"#;
    let scene = closed_box(0.5, projector);
    let side = 2.0 * 30f64.to_radians().tan();
    let phi = std::f64::consts::PI * 2.0 * 1.5 * side * side;
    let (_, got) = power(&scene, 40_000, 3, 1);
    assert!(
        (got / (0.5 * phi) - 1.0).abs() < 0.02,
        "projector: {got} vs {}",
        0.5 * phi
    );
}

#[test]
fn max_depth_two_leaves_no_vpls_and_depth_limits_the_count() {
    let scene = closed_box(0.5, POINT);
    assert_eq!(power(&scene, 1000, 2, 0).0, 0);
    assert_eq!(power(&scene, 1000, 0, 0).0, 0);
    // max_depth 3: one VPL per path (every particle hits the closed box once).
    assert_eq!(power(&scene, 1000, 3, 0).0, 1000);
    let (n4, _) = power(&scene, 1000, 4, 0);
    assert!(n4 > 1000 && n4 <= 2000, "{n4}");
    assert!(power(&scene, 1000, -1, 0).0 > n4);
}

#[test]
fn deterministic_per_seed() {
    let scene = closed_box(0.5, POINT);
    let a = trace(
        &scene,
        &VplOptions {
            paths: 3000,
            max_depth: -1,
            seed: 9,
        },
    );
    let b = trace(
        &scene,
        &VplOptions {
            paths: 3000,
            max_depth: -1,
            seed: 9,
        },
    );
    let c = trace(
        &scene,
        &VplOptions {
            paths: 3000,
            max_depth: -1,
            seed: 10,
        },
    );
    let key = |v: &[OrientedLight]| {
        v.iter()
            .map(|l| (l.position.to_array(), l.intensity.sum()))
            .collect::<Vec<_>>()
    };
    assert_eq!(key(&a), key(&b));
    assert_ne!(key(&a), key(&c));
}

#[test]
fn vpls_face_the_side_the_particle_came_from() {
    // Light inside the cube: every VPL's normal points inwards (towards the centre).
    let scene = closed_box(0.5, POINT);
    for l in trace(
        &scene,
        &VplOptions {
            paths: 2000,
            max_depth: -1,
            seed: 1,
        },
    ) {
        assert!(l.normal.dot(-l.position) > 0.0, "{l:?}");
    }
    // A one-sided diffuse box lit from inside reflects nothing (its front faces outwards).
    let xml_one_sided = closed_box(0.5, POINT);
    let mut s = xml_one_sided;
    s.bsdfs[0] = crate::bsdfs::Bsdf::Diffuse(crate::bsdfs::Diffuse {
        reflectance: crate::textures::Texture::Constant(crate::color::Rgb::splat(0.5)),
    });
    assert_eq!(power(&s, 1000, -1, 0).0, 0);
}

/// A scene whose camera and point light sit in medium `fog` (coloured σ_t, albedo `albedo`),
/// the interior of `shape` (a `<shape>` whose body is `{interior}`-substituted).
fn in_fog(albedo: f32, phase: &str, shape: &str) -> Scene {
    let fog = format!(
        r#"<medium type="homogeneous" id="fog">
            <rgb name="sigma_t" value="0.4, 1.5, 3"/><float name="albedo" value="{albedo}"/>{phase}
        </medium>"#
    );
    let shape = shape.replace("{interior}", r#"<ref name="interior" id="fog"/>"#);
    let xml = format!(
        r#"<scene version="3.0.0">
            {fog}
            <sensor type="perspective">
                <transform name="to_world"><lookat origin="0,0,0.5" target="0,0,0" up="0,1,0"/></transform>
                <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
                <ref name="exterior" id="fog"/>
            </sensor>
            {shape}
            {POINT}
        </scene>"#
    );
    let s = load_str(
        &xml,
        std::path::Path::new("."),
        &LoadOptions::default(),
        &Diagnostics::new(true),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.media.media.len(), 1);
    assert_eq!(
        s.media.camera,
        Some(0),
        "the camera (and the light) are in the fog"
    );
    s
}

/// The light the point light `POINT` emits per channel (4π · 2).
const POINT_FLUX: f64 = 4.0 * std::f64::consts::PI * 2.0;

/// A point light at the centre of a ball of coloured fog (radius 1, null boundary, vacuum and
/// nothing beyond): with one particle vertex (max_depth 3) the volume VPLs are the first
/// scattering events, whose power per channel is Φ · albedo · (1 − e^{−σ_t,c}). Every VPL lies
/// in the ball and travels radially; no surface VPLs.
#[test]
fn first_scattering_in_a_ball_of_fog_has_the_analytic_power() {
    let ball = r#"<shape type="sphere"><bsdf type="null"/>{interior}</shape>"#;
    let scene = in_fog(0.8, "", ball);
    let opts = VplOptions {
        paths: 100_000,
        max_depth: 3,
        seed: 4,
    };
    let v = trace_all(&scene, &opts);
    assert!(v.surface.is_empty());
    assert!(v.volume.len() > 50_000, "{}", v.volume.len());
    for l in &v.volume {
        let r = l.position - Vec3::new(0.1, -0.2, 0.3);
        assert!(l.position.length() < 1.0 + 1e-4, "{l:?}");
        assert!((r.normalize() - l.travel).length() < 1e-3, "{l:?}");
        assert_eq!(l.phase, crate::media::Phase::Isotropic);
    }
    // The light is off-centre: mean of 1 − e^{−σ s} over the directions, s the distance to
    // the sphere (quadrature over the sphere of directions).
    let c = [0.1f64, -0.2, 0.3];
    let power = crate::lights::volume_power(&v.volume);
    for (ch, sigma) in [0.4f64, 1.5, 3.0].into_iter().enumerate() {
        let (n, mut mean) = (400, 0.0f64);
        for i in 0..n {
            for j in 0..n {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / n as f64;
                let r = (1.0 - z * z).sqrt();
                let d = [r * phi.cos(), r * phi.sin(), z];
                let b: f64 = (0..3).map(|k| c[k] * d[k]).sum();
                let cc: f64 = (0..3).map(|k| c[k] * c[k]).sum::<f64>() - 1.0;
                let s = -b + (b * b - cc).sqrt();
                mean += (1.0 - (-sigma * s).exp()) / (n * n) as f64;
            }
        }
        let want = POINT_FLUX * 0.8 * mean;
        let got = power.0[ch] as f64;
        assert!(
            (got - want).abs() < 0.01 * want,
            "channel {ch}: {got} vs {want}"
        );
    }
}

/// A closed box of albedo ρ filled with fog of the same albedo (coloured σ_t, HG phase):
/// every particle vertex, on a wall or in the fog, keeps the fraction ρ of what arrives, so
/// the surface VPLs' power π Σ I plus the volume VPLs' Σ Φ is Φ Σ_{k=1..K} ρ^k per channel,
/// whatever mixes of wall and fog vertices the paths take (the free-flight weights and Russian
/// roulette must keep every channel's expectation). Without the fog's VPLs it falls short.
#[test]
fn closed_box_of_fog_keeps_the_geometric_series_per_channel() {
    let hg = r#"<phase type="hg"><float name="g" value="0.6"/></phase>"#;
    let cube = r#"<shape type="cube">
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf></bsdf>
        {interior}</shape>"#;
    let scene = in_fog(0.5, hg, cube);
    for max_depth in [4i64, -1] {
        let opts = VplOptions {
            paths: 40_000,
            max_depth,
            seed: 7,
        };
        let v = trace_all(&scene, &opts);
        assert!(v.volume.len() > 10_000 && v.surface.len() > 10_000);
        let k = if max_depth < 0 { 400 } else { max_depth - 2 };
        let expect: f64 = (1..=k).map(|i| POINT_FLUX * 0.5f64.powi(i as i32)).sum();
        let surface = total_power(&v.surface);
        let volume = crate::lights::volume_power(&v.volume);
        for ch in 0..3 {
            let got = (surface.0[ch] + volume.0[ch]) as f64;
            let rel = got / expect - 1.0;
            assert!(
                rel.abs() < 0.02,
                "max_depth {max_depth} channel {ch}: {got} vs {expect} ({rel:+.4})"
            );
            assert!((surface.0[ch] as f64) < 0.9 * expect);
        }
    }
}
