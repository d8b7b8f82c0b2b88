//! Participating media: transmittance through homogeneous media and null boundaries (analytic
//! exp(−σ_t d)), medium tracking through nested boundaries, null surfaces that cast no
//! shadow, single scattering along eye rays against a quadrature, loading errors, and
//! `scenes/smoke-box` rendered by brute force and lightcuts against Mitsuba 3's `volpath`
//! (scripts/smoke_box_reference.sh), direct and indirect light (VPLs on surfaces and in the
//! smoke).

mod common;

use lightcuts::color::Rgb;
use lightcuts::film::{self, Image, RFilter};
use lightcuts::integrators::{trace_eye, Brute, Integrator, SampleStats};
use lightcuts::lights::{self, LightOptions, PointLights};
use lightcuts::math::sampling::Rng;
use lightcuts::math::{Ray, Vec3};
use lightcuts::scene::{self, LoadOptions, Scene};
use lightcuts::Diagnostics;

fn load_xml(xml: &str) -> Scene {
    let base = std::env::temp_dir().join("lightcuts-media-test.xml");
    scene::load_str(xml, &base, &LoadOptions::default(), &Diagnostics::new(true))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn wrap(body: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
    <sensor type="perspective">
        <transform name="to_world"><lookat origin="0, 0, -5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
    </sensor>
    {body}
</scene>"#
    )
}

fn medium_index(scene: &Scene, name: &str) -> Option<u32> {
    scene
        .media
        .media
        .iter()
        .position(|m| m.name == name)
        .map(|i| i as u32)
}

/// Transmittance of a shadow ray from `a` to `b` that starts in `medium`.
fn tr(scene: &Scene, a: Vec3, b: Vec3, medium: Option<u32>) -> Rgb {
    scene.transmittance(&Ray::new(a, b - a), 1.0, 0, medium)
}

fn assert_close(got: Rgb, want: [f64; 3], what: &str) {
    for (c, (g, w)) in got.0.iter().zip(want).enumerate() {
        assert!(
            (*g as f64 - w).abs() < 1e-4 * w.max(1e-3),
            "{what}: channel {c}: {g} vs {w}"
        );
    }
}

const NESTED: &str = r#"
    <medium type="homogeneous" id="a">
        <rgb name="sigma_t" value="0.2, 0.5, 0.9"/>
        <float name="scale" value="2"/>
        <spectrum name="albedo" value="0.5"/>
    </medium>
    <medium type="homogeneous" id="b">
        <float name="sigma_t" value="0.3"/>
    </medium>
    <shape type="cube" id="outer">
        <bsdf type="null"/>
        <ref name="interior" id="a"/>
    </shape>
    <shape type="cube" id="inner">
        <transform name="to_world"><scale value="0.5"/></transform>
        <bsdf type="null"/>
        <ref name="interior" id="b"/>
        <ref name="exterior" id="a"/>
    </shape>"#;

#[test]
fn slab_transmittance_is_beer_lambert() {
    let s = load_xml(&wrap(NESTED));
    let (a, b) = (medium_index(&s, "a"), medium_index(&s, "b"));
    assert!(a.is_some() && b.is_some() && a != b);
    assert_eq!(
        s.media.media[a.unwrap() as usize].model.sigma_t,
        Rgb::new(0.4, 1.0, 1.8)
    );
    assert_eq!(
        s.media.media[a.unwrap() as usize].model.sigma_s,
        Rgb::new(0.2, 0.5, 0.9)
    );
    // Vacuum [-3,-1], a [-1,-0.5], b [-0.5,0.5], a [0.5,1], vacuum [1,3]: σ_a·1 + σ_b·1.
    let want = |da: f64, db: f64| [0.4f64, 1.0, 1.8].map(|sa| (-(sa * da) - 0.3 * db).exp());
    let (p, q) = (Vec3::new(-3.0, 0.1, 0.2), Vec3::new(3.0, 0.1, 0.2));
    assert_close(tr(&s, p, q, None), want(1.0, 1.0), "through both, +x");
    assert_close(tr(&s, q, p, None), want(1.0, 1.0), "through both, −x");
    // Obliquely: the path length inside each medium scales with 1/cos.
    let (p2, q2) = (Vec3::new(-3.0, -0.3, 0.0), Vec3::new(3.0, 0.3, 0.0));
    let k = ((6.0f64).powi(2) + 0.36).sqrt() / 6.0;
    assert_close(tr(&s, p2, q2, None), want(k, k), "oblique");
    // Starting inside the inner box, in its medium; ending inside the outer one.
    let (c, e) = (Vec3::new(0.0, 0.1, 0.2), Vec3::new(0.75, 0.1, 0.2));
    assert_close(tr(&s, c, e, b), want(0.25, 0.5), "from inside");
    // A shorter ray stops inside a: only the part up to its end counts.
    let half = Vec3::new(-0.75, 0.1, 0.2);
    assert_close(tr(&s, p, half, None), want(0.25, 0.0), "ending inside");
}

#[test]
fn eye_rays_track_media_through_nested_boundaries() {
    // An eye ray along +z from the camera crosses outer (a), inner (b), then leaves both; with
    // a back wall behind, the surface point behind is in vacuum and sees T = e^{−σ_a −σ_b}.
    let body = format!(
        r#"{NESTED}
    <shape type="rectangle" id="wall">
        <transform name="to_world"><rotate y="1" angle="180"/><translate z="2"/></transform>
    </shape>
    <emitter type="point"><point name="position" x="0" y="0" z="-1.5"/><rgb name="intensity" value="1"/></emitter>"#
    );
    let mut s = load_xml(&wrap(&body));
    s.media.samples = 4;
    let (a, b) = (medium_index(&s, "a"), medium_index(&s, "b"));
    let mut rng = Rng::new(1, 2);
    let ray = Ray::new(Vec3::new(0.05, 0.02, -5.0), Vec3::Z);
    let e = trace_eye(&s, ray, f32::INFINITY, 0, &mut rng);
    let sp = e.shading.expect("the wall");
    assert!((sp.p.z - 2.0).abs() < 1e-4 && sp.medium.is_none());
    assert_close(
        sp.weight,
        [0.4f64, 1.0, 1.8].map(|sa| (-sa - 0.3f64).exp()),
        "wall",
    );
    // Volume points: 4 per medium segment (a, b, a), each in the medium it lies in.
    assert_eq!(e.volume.len(), 12);
    for v in &e.volume {
        let inside_b = v.p.z.abs() <= 0.5;
        assert_eq!(v.medium, if inside_b { b } else { a }, "{:?}", v.p);
        assert!(v.p.z.abs() <= 1.0 + 1e-4);
    }
}

#[test]
fn null_box_casts_no_shadow() {
    let floor_and_light = r#"
    <shape type="rectangle" id="floor">
        <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/></transform>
    </shape>
    <emitter type="point"><point name="position" x="0" y="3" z="0"/><rgb name="intensity" value="5"/></emitter>"#;
    let null_box = r#"
    <shape type="cube"><transform name="to_world"><translate y="1.5"/><scale value="0.5"/></transform>
        <bsdf type="null"/></shape>"#;
    let plain = load_xml(&wrap(floor_and_light));
    let boxed = load_xml(&wrap(&format!("{floor_and_light}{null_box}")));
    assert!(boxed.media.has_null && !plain.media.has_null);
    let (p, light) = (Vec3::new(0.1, 1e-3, 0.05), Vec3::new(0.0, 3.0, 0.0));
    assert_eq!(tr(&boxed, p, light, None), Rgb::ONE);
    // An eye ray straight down through the box shades the floor exactly as without it.
    let shade = |s: &Scene| {
        let l = lights::from_scene(s, &LightOptions::default());
        let mut rng = Rng::new(3, 3);
        let ray = Ray::new(Vec3::new(0.1, 2.9, 0.05), -Vec3::Y);
        let e = trace_eye(s, ray, f32::INFINITY, 0, &mut rng);
        let sp = e.shading.expect("floor");
        assert!(e.volume.is_empty() && sp.weight == Rgb::ONE);
        Brute { lights: &l }.shade(s, &sp, &mut rng, &mut SampleStats::default())
    };
    let (a, b) = (shade(&plain), shade(&boxed));
    assert!(a.luminance() > 0.0 && a == b, "{a:?} vs {b:?}");
}

/// Fog as the camera's medium, one point light, no geometry: the mean over eye samples of
/// Σ volume-point weight × phase × I × T / d² must match a quadrature of the single-scattering
/// integral along the ray, ∫₀^∞ e^{−σ_t s} σ_s p(θ(s)) I e^{−σ_t d(s)} / d(s)² ds.
#[test]
fn single_scattering_along_eye_rays_is_unbiased() {
    let body = r#"
    <emitter type="point"><point name="position" x="0.7" y="0.4" z="1.5"/><rgb name="intensity" value="3"/></emitter>"#;
    let xml = wrap(body).replace(
        "</film>",
        r#"</film>
        <medium type="homogeneous" name="exterior">
            <float name="sigma_t" value="0.8"/><float name="albedo" value="0.7"/>
            <phase type="hg"><float name="g" value="0.5"/></phase>
        </medium>"#,
    );
    let mut s = load_xml(&xml);
    assert!(s.media.camera.is_some());
    s.media.samples = 3;
    let l = lights::from_scene(&s, &LightOptions::default());
    let brute = Brute { lights: &l };
    let (o, d) = (Vec3::new(0.0, 0.0, -1.0), Vec3::Z);
    let (sigma_t, sigma_s, g, light, i) = (0.8f64, 0.56f64, 0.5f64, [0.7f64, 0.4, 1.5], 3.0f64);
    let n = 40_000;
    let mut rng = Rng::new(9, 1);
    let mut sum = 0.0f64;
    for _ in 0..n {
        let e = trace_eye(&s, Ray::new(o, d), f32::INFINITY, 0, &mut rng);
        assert!(e.shading.is_none());
        for v in &e.volume {
            let r = brute.shade(&s, v, &mut rng, &mut SampleStats::default());
            sum += (v.weight * r).r() as f64;
        }
    }
    let got = sum / n as f64;
    let steps = 200_000;
    let s_max = 40.0 / sigma_t;
    let ds = s_max / steps as f64;
    let want: f64 = (0..steps)
        .map(|k| {
            let t = (k as f64 + 0.5) * ds;
            let x = [0.0, 0.0, -1.0 + t];
            let to_l = [light[0] - x[0], light[1] - x[1], light[2] - x[2]];
            let dl = (to_l[0] * to_l[0] + to_l[1] * to_l[1] + to_l[2] * to_l[2]).sqrt();
            // cos between to_view (−z) and to_light, Mitsuba's HG convention.
            let cos = -to_l[2] / dl;
            let denom = 1.0 + g * g + 2.0 * g * cos;
            let p = (1.0 - g * g) / (4.0 * std::f64::consts::PI * denom * denom.sqrt());
            (-sigma_t * t).exp() * sigma_s * p * i * (-sigma_t * dl).exp() / (dl * dl) * ds
        })
        .sum();
    assert!(
        (got - want).abs() < 0.01 * want,
        "volume points {got} vs quadrature {want}"
    );
}

/// The message of a strict load of `xml` (named `base`), which must fail.
fn load_err(xml: &str, base: &std::path::Path) -> String {
    match scene::load_str(xml, base, &LoadOptions::default(), &Diagnostics::new(true)) {
        Ok(_) => panic!("expected a load error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn unsupported_media_are_named_in_warnings_and_errors() {
    let hetero = wrap(
        r#"
    <shape type="cube"><bsdf type="null"/>
        <medium type="heterogeneous" name="interior"><float name="scale" value="2"/></medium>
    </shape>"#,
    );
    let base = std::env::temp_dir().join("hetero.xml");
    let mut diag = Diagnostics::new(false);
    diag.quiet = true;
    let s = scene::load_str(&hetero, &base, &LoadOptions::default(), &diag).unwrap();
    assert!(s.media.media.is_empty() && s.media.has_null);
    let w = diag.warnings().join("\n");
    let line = hetero[..hetero.find("<medium").unwrap()].lines().count();
    let at = format!("hetero.xml:{line}:");
    assert!(
        w.contains("heterogeneous") && w.contains(&at),
        "{w} (want {at})"
    );
    assert!(load_err(&hetero, &base).contains("heterogeneous"));
    // A medium in a shape must say which side it is on.
    let unnamed =
        wrap(r#"<shape type="cube"><bsdf type="null"/><medium type="homogeneous"/></shape>"#);
    let err = load_err(&unnamed, &base);
    assert!(
        err.contains("interior") && err.contains("hetero.xml"),
        "{err}"
    );
    // Bad values are errors naming the element.
    let bad = wrap(
        r#"<shape type="cube"><bsdf type="null"/><medium type="homogeneous" name="interior">
        <float name="albedo" value="1.5"/></medium></shape>"#,
    );
    let err = load_err(&bad, &base);
    assert!(err.contains("albedo") && err.contains("<medium"), "{err}");
    // Something else given as a side's medium is an error, not silently vacuum.
    let not_a_medium = wrap(
        r#"<bsdf type="diffuse" id="grey"/>
    <shape type="cube"><bsdf type="null"/><ref name="interior" id="grey"/></shape>"#,
    );
    let err = load_err(&not_a_medium, &base);
    assert!(err.contains("interior must be a <medium>"), "{err}");
    // A medium in an emitter is not used: a warning says so.
    let in_emitter = wrap(
        r#"<emitter type="point"><point name="position" x="0" y="1" z="0"/>
        <medium type="homogeneous" name="medium"/></emitter>"#,
    );
    let mut diag = Diagnostics::new(false);
    diag.quiet = true;
    scene::load_str(&in_emitter, &base, &LoadOptions::default(), &diag).unwrap();
    let w = diag.warnings().join("\n");
    assert!(w.contains("a medium in an emitter is ignored"), "{w}");
}

// ---------------------------------------------------------------------------------------
// scenes/smoke-box against Mitsuba 3 volpath (max_depth 2: direct light, single scattering).

const SIZE: usize = 64;

fn smoke_box() -> Scene {
    smoke_scene("smoke-box")
}

fn smoke_scene(name: &str) -> Scene {
    smoke_scene_with(name, &[])
}

fn smoke_scene_with(name: &str, defines: &[(&str, &str)]) -> Scene {
    let opts = LoadOptions {
        defines: defines
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect(),
        width: Some(SIZE),
        height: Some(SIZE),
        filter: Some(RFilter::Box),
        ..Default::default()
    };
    let path = common::repo_root().join(format!("scenes/{name}/scene.xml"));
    scene::load(&path, &opts, &Diagnostics::new(true)).unwrap_or_else(|e| panic!("{e}"))
}

fn smoke_lights(scene: &Scene, area_samples: usize) -> PointLights {
    lights::from_scene(
        scene,
        &LightOptions {
            area_samples,
            ..Default::default()
        },
    )
}

fn reference(name: &str) -> Image {
    let path = common::repo_root().join(format!("scenes/references/{name}.exr"));
    film::read_image(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn smoke_box_brute_and_lightcuts_match_mitsuba_volpath() {
    let scene = smoke_box();
    assert_eq!(scene.media.media.len(), 1);
    let reference = reference("smoke-box-direct");
    let lights = smoke_lights(&scene, 1024);
    let lc_img = common::render_lightcuts(&scene, &lights, 16);
    let c = film::compare_images(&lc_img, &reference).unwrap();
    eprintln!("lightcuts vs Mitsuba volpath: {c:?}");
    assert!(c.mean_rel_error < 0.03, "{c:?}");
    assert!(c.brightness_bias.abs() < 0.02, "{c:?}");

    let few = smoke_lights(&scene, 256);
    let brute_img = common::render_with(&scene, &Brute { lights: &few }, 16, 1).image;
    let c = film::compare_images(&brute_img, &reference).unwrap();
    eprintln!("brute vs Mitsuba volpath: {c:?}");
    assert!(c.mean_rel_error < 0.03, "{c:?}");
    assert!(c.brightness_bias.abs() < 0.02, "{c:?}");

    // Without the smoke's light the image is measurably wrong: the test can fail.
    let mut no_scatter = smoke_box();
    no_scatter.media.samples = 0;
    let img = common::render_with(&no_scatter, &Brute { lights: &few }, 16, 1).image;
    let c = film::compare_images(&img, &reference).unwrap();
    assert!(c.mean_rel_error > 0.05, "{c:?}");
}

#[test]
fn smoke_box_lightcuts_match_brute_over_the_same_lights() {
    let scene = smoke_box();
    let lights = smoke_lights(&scene, 1024);
    // A window through the smoke onto the floor and the block behind it (cheap for brute).
    let mut windowed = scene;
    windowed.film.crop = Some((16, 24, 24, 24));
    check_lightcuts_against_brute(&windowed, &lights, 4, "lightcuts vs brute");
}

/// Lightcuts against the exact sum over the same lights and eye samples: mean relative error
/// under 1%, |bias| under 0.5%.
fn check_lightcuts_against_brute(scene: &Scene, lights: &PointLights, spp: u32, what: &str) {
    let a = common::render_lightcuts(scene, lights, spp);
    let b = common::render_with(scene, &Brute { lights }, spp, 1).image;
    let c = film::compare_images(&a, &b).unwrap();
    eprintln!("{what} (same lights, same samples): {c:?}");
    assert!(c.mean_rel_error < 0.01, "{what}: {c:?}");
    assert!(c.brightness_bias.abs() < 0.005, "{what}: {c:?}");
}

/// Particles cross a slab of medium between a point light and a floor: with one bounce
/// (max_depth 3) every surface VPL sits on the floor (particles that scatter in the slab end
/// there as volume VPLs), and its power is the unattenuated one times
/// e^{−σ_t·(slab thickness)/cos θ}. The ratio of total VPL power with and without the medium
/// must match the quadrature of that factor over the floor, weighted by the light's
/// irradiance cos θ / d².
#[test]
fn vpls_are_attenuated_by_the_media_particles_cross() {
    let scene_with = |interior: &str| {
        let xml = wrap(&format!(
            r#"
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <shape type="rectangle"><transform name="to_world"><scale value="50"/><rotate x="1" angle="-90"/></transform></shape>
    <shape type="cube">
        <transform name="to_world"><scale x="50" y="0.5" z="50"/><translate y="1"/></transform>
        <bsdf type="null"/>{interior}
    </shape>
    <emitter type="point"><point name="position" x="0" y="3" z="0"/><rgb name="intensity" value="1"/></emitter>"#
        ));
        load_xml(&xml)
    };
    let power = |s: &Scene| {
        let l = lights::from_scene(
            s,
            &LightOptions {
                vpl_paths: 50_000,
                max_depth: 3,
                ..Default::default()
            },
        );
        assert!(l.indirect.iter().all(|v| v.position.y.abs() < 1e-3));
        l.indirect
            .iter()
            .map(|v| v.intensity.r() as f64)
            .sum::<f64>()
    };
    let sigma = 0.7f64;
    let clear = power(&scene_with(""));
    let smoky = power(&scene_with(&format!(
        r#"<medium type="homogeneous" name="interior"><float name="sigma_t" value="{sigma}"/></medium>"#
    )));
    let (mut num, mut den) = (0.0f64, 0.0f64);
    let n = 800;
    for i in 0..n {
        for j in 0..n {
            let x = -50.0 + 100.0 * (i as f64 + 0.5) / n as f64;
            let z = -50.0 + 100.0 * (j as f64 + 0.5) / n as f64;
            let d2 = x * x + z * z + 9.0;
            let cos = 3.0 / d2.sqrt();
            let e = cos / d2;
            den += e;
            num += e * (-sigma / cos).exp();
        }
    }
    let (got, want) = (smoky / clear, num / den);
    assert!((got - want).abs() < 0.01 * want, "{got} vs {want}");
}

/// Fog as the camera's medium (everything, also escaping rays, is in it) lit by a spot beam,
/// against Mitsuba 3 volpath. Most fog points lie outside the beam, so this needs many
/// samples; one light makes them cheap.
#[test]
fn smoke_fog_matches_mitsuba_volpath() {
    let scene = smoke_scene("smoke-fog");
    assert!(scene.media.camera.is_some() && !scene.media.has_null);
    let lights = smoke_lights(&scene, 1024);
    assert_eq!(lights.len(), 1);
    let img = common::render_with(&scene, &Brute { lights: &lights }, 1024, 1).image;
    let c = film::compare_images(&img, &reference("smoke-fog-direct")).unwrap();
    eprintln!("fog, brute vs Mitsuba volpath: {c:?}");
    assert!(c.mean_rel_error < 0.03, "{c:?}");
    assert!(c.brightness_bias.abs() < 0.02, "{c:?}");
}

/// Indirect light (max_depth 4, VPLs) through the smoke made a pure absorber (albedo 0), where
/// attenuating the particles is the whole story (and no particle scatters: no volume VPLs),
/// against Mitsuba 3 volpath at max_depth 4.
#[test]
fn absorbing_smoke_indirect_light_matches_mitsuba_volpath() {
    let scene = smoke_scene_with("smoke-box", &[("albedo", "0")]);
    assert!(scene.media.media[0].model.sigma_s.is_black());
    let lights = lights::from_scene(
        &scene,
        &LightOptions {
            area_samples: 1024,
            vpl_paths: 100_000,
            max_depth: 4,
            ..Default::default()
        },
    );
    assert!(lights.indirect.len() > 100_000, "{}", lights.indirect.len());
    assert!(lights.volume.is_empty(), "{}", lights.volume.len());
    let img = common::render_lightcuts(&scene, &lights, 16);
    let c = film::compare_images(&img, &reference("smoke-box-absorbing-gi")).unwrap();
    eprintln!("absorbing smoke, GI, lightcuts vs Mitsuba volpath: {c:?}");
    assert!(c.mean_rel_error < 0.03, "{c:?}");
    assert!(c.brightness_bias.abs() < 0.02, "{c:?}");
}

/// The scattering smoke's point lights for indirect light (max_depth 4): surface and volume
/// VPLs from `paths` particle paths.
fn smoke_gi_lights(scene: &Scene, paths: usize) -> PointLights {
    lights::from_scene(
        scene,
        &LightOptions {
            area_samples: 1024,
            vpl_paths: paths,
            max_depth: 4,
            ..Default::default()
        },
    )
}

/// Indirect light (max_depth 4) in the scattering smoke box against Mitsuba 3 volpath: light
/// the smoke scatters reaches the walls and other smoke points through volume VPLs. Lightcuts
/// and Multidimensional Lightcuts over the same lights; without the volume VPLs the image is
/// measurably too dark (the test can fail).
#[test]
fn scattering_smoke_indirect_light_matches_mitsuba_volpath() {
    use lightcuts::cuts::ProductOptions;
    use lightcuts::integrators::Mdlc;
    use lightcuts::lighttree::{BuildOptions, LightTrees};
    let scene = smoke_box();
    let lights = smoke_gi_lights(&scene, 100_000);
    assert!(lights.volume.len() > 10_000, "{}", lights.volume.len());
    let reference = reference("smoke-box-gi");
    let img = common::render_lightcuts(&scene, &lights, 16);
    let c = film::compare_images(&img, &reference).unwrap();
    eprintln!("scattering smoke, GI, lightcuts vs Mitsuba volpath: {c:?}");
    assert!(c.mean_rel_error < 0.03, "{c:?}");
    assert!(c.brightness_bias.abs() < 0.02, "{c:?}");

    let mdlc = |lights: &PointLights| {
        let trees = LightTrees::build(
            lights,
            &BuildOptions::agglomerative(scene.bounds.diagonal().length()),
        );
        let m = Mdlc::new(lights, &trees, ProductOptions::default(), false);
        let opts = lightcuts::render::RenderOptions {
            spp: 16,
            seed: 3,
            threads: 0,
        };
        let stop = std::sync::atomic::AtomicBool::new(false);
        let out = lightcuts::render::render_pixels(&scene, &m, &opts, &|_, _| {}, &stop)
            .unwrap_or_else(|e| panic!("{e}"));
        film::compare_images(&out.image, &reference).unwrap()
    };
    let c = mdlc(&lights);
    eprintln!("scattering smoke, GI, mdlc vs Mitsuba volpath: {c:?}");
    assert!(c.mean_rel_error < 0.03, "{c:?}");
    assert!(c.brightness_bias.abs() < 0.02, "{c:?}");

    let mut surface_only = lights.clone();
    surface_only.volume.clear();
    let c = mdlc(&surface_only);
    eprintln!("scattering smoke, GI without volume VPLs, mdlc: {c:?}");
    assert!(c.brightness_bias < -0.02, "{c:?}");
}

/// Lightcuts against the exact sum over the same surface and volume VPLs (brute force), on a
/// window through the smoke onto the floor and the block behind it.
#[test]
fn scattering_smoke_lightcuts_match_brute_over_the_same_vpls() {
    let mut scene = smoke_box();
    scene.film.crop = Some((20, 28, 12, 12));
    let lights = smoke_gi_lights(&scene, 10_000);
    assert!(lights.volume.len() > 1_000, "{}", lights.volume.len());
    check_lightcuts_against_brute(
        &scene,
        &lights,
        2,
        "scattering smoke GI, lightcuts vs brute",
    );
}
