//! Caustics: light that reaches a non-specular point through delta surfaces (glass, mirrors,
//! a smooth plastic's coat, a thin window) from an area emitter or the environment.
//!
//! Why apart from the cuts: point lights are reached by shadow rays, and shadow rays stop at
//! delta surfaces (as Mitsuba's do), so no point light gives a path emitter → delta
//! surfaces → shading point (L S+ D in Heckbert's notation): the floor under a glass block
//! stays in full shadow. Mitsuba's path tracer finds that light by BSDF sampling, a sampled
//! direction that passes through the glass and happens to reach the lamp. So do we:
//! - `samples` directions per shading point, each uniform in the cone of one delta shape's
//!   bounding sphere (a shape chosen uniformly), weighted f · cos over the mixture's density,
//!   the sum over the cones that hold it. Only a direction inside some such cone can meet a
//!   delta surface first, so nothing is missed; where the point is inside a sphere its cone is
//!   replaced by cosine-weighted directions on the viewer's side (uniform over the sphere at a
//!   volume point), and moving delta shapes, which get no sphere, take half the samples from
//!   that base density. The area lamps' images in the delta shapes' flat faces are aimed at
//!   too (a lamp in a mirror, in a glass block's top face). The cones matter: a glass block
//!   seen from the floor under it covers a small solid angle that cosine samples mostly miss
//!   (the disk test below: 1 in 26);
//! - a direction whose first surface has a delta lobe is followed through the chain of delta
//!   bounces (the lobe chosen as the eye path chooses it), and the emission seen at the chain's
//!   surfaces, or the environment it escapes to, counts;
//! - a direction whose first surface has no delta lobe counts nothing: its light is the point
//!   lights' (direct) or the VPLs' (indirect). So no path is counted twice, and no MIS weight
//!   is needed: no other strategy here samples a path with a delta vertex in this place.
//!
//! Path length as Mitsuba's `path`: from a shading point at eye vertex v, the chain's j-th
//! surface is vertex v + j; emission counts there up to `max_depth`, and a delta bounce is
//! followed only if the next vertex is still allowed.
//!
//! Not covered: light that a delta chain brings from a lit non-emitting surface (L D S+ D,
//! which would need a cut at the chain's end), and caustics of point, spot and directional
//! emitters and the sun, which no sampled direction reaches (Mitsuba misses those too).

use crate::bsdfs::Bsdf;
use crate::color::Rgb;
use crate::integrators::eye_path::{
    delta_bounce, emission, escaped, leave, surface, MAX_SPECULAR_CHAIN,
};
use crate::integrators::{SampleStats, ShadingPoint};
use crate::math::sampling::{square_to_cosine_hemisphere, square_to_uniform_cone, Rng};
use crate::math::{Bounds3, Frame, Ray, Vec3};
use crate::scene::Scene;
use std::f32::consts::PI;

/// Directions per shading point by default (`--caustic-samples`).
pub const DEFAULT_SAMPLES: u32 = 16;

/// Delta shapes aimed at one by one; past this many, one sphere bounds them all.
const MAX_TARGETS: usize = 16;
/// Lamp images aimed at; past this many, none.
const MAX_IMAGES: usize = 32;
/// Flat faces per delta shape that lamps are mirrored in; a shape with more (a sphere, a
/// curved mesh) has no images.
const MAX_FACETS: usize = 8;

/// How many caustic directions each shading point traces (0 where the scene can have no
/// caustic) and the delta shapes' bounding spheres the cone samples aim at.
#[derive(Clone, Debug, Default)]
pub struct Caustics {
    pub samples: u32,
    /// Each static delta shape's bounding sphere, then the lamps' images in their flat faces.
    targets: Vec<Target>,
    /// True when some delta shape moves: it has no sphere, and the base density (cosine or
    /// uniform) takes half the samples so that every direction to it can be drawn.
    moving: bool,
}

impl Caustics {
    /// `samples` for `scene`, or 0 where no caustic path fits: no surface with a delta lobe,
    /// no area emitter or environment to end on, or a `max_depth` below 3 (the shortest
    /// caustic path, emitter → delta surface → shading point → camera, has three segments).
    pub fn for_scene(scene: &Scene, samples: u32) -> Caustics {
        let depth = scene.integrator.max_depth;
        let long_enough = !(0..3).contains(&depth);
        let is_delta = |i: usize| {
            let b = &scene.bsdfs[scene.shapes[i].bsdf];
            b.has_delta() && !matches!(b, Bsdf::Null)
        };
        let delta = (0..scene.shapes.len()).any(is_delta);
        let emits = scene.environment().is_some()
            || scene
                .emitters
                .iter()
                .any(|e| matches!(e, crate::emitters::Emitter::Area(_)));
        if !(long_enough && delta && emits) || samples == 0 {
            return Caustics::default();
        }
        let moving = (0..scene.shapes.len()).any(|i| is_delta(i) && scene.shape_moves(i));
        let shapes: Vec<(usize, Bounds3)> = (0..scene.shapes.len())
            .filter(|&i| is_delta(i) && !scene.shape_moves(i))
            .map(|i| (i, scene.meshes[i].bounds()))
            .filter(|(_, b)| !b.is_empty())
            .collect();
        let sphere = |b: &Bounds3| (b.center(), 0.5 * b.diagonal().length());
        if shapes.len() > MAX_TARGETS {
            let all = shapes
                .iter()
                .fold(Bounds3::default(), |a, (_, b)| a.union(*b));
            let (centre, radius) = sphere(&all);
            return Caustics {
                samples,
                targets: vec![Target {
                    centre,
                    radius,
                    inside: None,
                }],
                moving,
            };
        }
        let mut targets: Vec<Target> = shapes
            .iter()
            .map(|(_, b)| {
                let (centre, radius) = sphere(b);
                Target {
                    centre,
                    radius,
                    inside: None,
                }
            })
            .collect();
        // The area lamps' images in the flat faces of delta shapes: where a lamp shows in a
        // mirror (or in a glass face's Fresnel reflection) most of the shape's cone is wasted
        // (glass-depth: a 0.9 × 1.2 mirror throwing a 0.6 × 0.6 lamp onto the floor, the
        // cube's top face throwing it onto the ceiling). More density there; the cones above
        // still cover every caustic direction, and a point inside an image's sphere uses its
        // shape's cone.
        let lamps: Vec<(Vec3, f32)> = (0..scene.shapes.len())
            .filter(|&i| !scene.shape_moves(i))
            .filter(|&i| {
                scene.shapes[i]
                    .emitter
                    .is_some_and(|e| matches!(scene.emitters[e], crate::emitters::Emitter::Area(_)))
            })
            .map(|i| sphere(&scene.meshes[i].bounds()))
            .collect();
        let mut images = Vec::new();
        for (t, &(i, _)) in shapes.iter().enumerate() {
            let two_sided = matches!(scene.bsdfs[scene.shapes[i].bsdf], Bsdf::TwoSided(_));
            for (o, n) in facets_of(&scene.meshes[i]).unwrap_or_default() {
                for &(c, radius) in &lamps {
                    let h = (c - o).dot(n);
                    // In front of the face (behind a one-sided one nothing reflects).
                    if h > 0.0 || (two_sided && h < 0.0) {
                        images.push(Target {
                            centre: c - 2.0 * h * n,
                            radius,
                            inside: Some(t),
                        });
                    }
                }
            }
        }
        if images.len() <= MAX_IMAGES {
            targets.extend(images);
        }
        Caustics {
            samples,
            targets,
            moving,
        }
    }
}

/// A sphere the cone samples aim at.
#[derive(Clone, Debug)]
struct Target {
    centre: Vec3,
    radius: f32,
    /// The target whose cone stands in when the point is inside this sphere; `None`: the
    /// base density (cosine-weighted or uniform).
    inside: Option<usize>,
}

/// The planes of a mesh made of a few flat faces (a rectangle, a cube, a slab): a point on
/// each and its unit normal (outward for a closed mesh), or `None` past [`MAX_FACETS`].
fn facets_of(mesh: &crate::shapes::TriangleMesh) -> Option<Vec<(Vec3, Vec3)>> {
    let tol = 1e-4 * mesh.bounds().diagonal().length();
    let mut planes: Vec<(Vec3, f32)> = Vec::new();
    for t in 0..mesh.triangle_count() {
        let n = mesh.face_normal(t);
        if n.length_squared() == 0.0 {
            continue;
        }
        let n = n.normalize();
        let d = n.dot(mesh.vertices(t)[0]);
        if !planes
            .iter()
            .any(|&(m, e)| m.dot(n) > 1.0 - 1e-5 && (e - d).abs() <= tol)
        {
            if planes.len() == MAX_FACETS {
                return None;
            }
            planes.push((n, d));
        }
    }
    Some(planes.into_iter().map(|(n, d)| (n * d, n)).collect())
}

/// The cone from `p` that holds the sphere `(c, r)`: its unit axis, cos of its half-angle
/// and its solid angle; `None` when `p` is inside the sphere.
fn cone_to(p: Vec3, (c, r): (Vec3, f32)) -> Option<(Vec3, f32, f32)> {
    let d = c - p;
    let dist2 = d.length_squared();
    let ratio = r * r / dist2;
    if !(ratio < 1.0) {
        return None;
    }
    let cos_max = (1.0 - ratio).sqrt();
    // 1 − cos_max without cancellation for small cones.
    let solid = 2.0 * PI * ratio / (1.0 + cos_max);
    Some((d / dist2.sqrt(), cos_max, solid))
}

/// The caustic light reflected towards the viewer at `sp` (not yet weighted by its eye
/// path): the mean over `caustics.samples` directions. No random numbers are drawn where the
/// count is 0 or the point's eye vertex leaves no room for a caustic path. The rays count as
/// shadow rays.
pub fn caustic_samples(
    scene: &Scene,
    caustics: &Caustics,
    sp: &ShadingPoint,
    rng: &mut Rng,
    stats: &mut SampleStats,
) -> Rgb {
    let n = caustics.samples;
    let limit = usize::try_from(scene.integrator.max_depth).unwrap_or(usize::MAX);
    let v = sp.eye_vertex as usize;
    if n == 0 || v.saturating_add(2) > limit {
        return Rgb::ZERO;
    }
    let bsdf = &scene.bsdfs[sp.bsdf];
    let volume = matches!(bsdf, Bsdf::Phase(_));
    // The base density: cosine-weighted on the viewer's side (in the shading frame), or
    // uniform over the sphere in a volume.
    let side = if sp.to_view.z < 0.0 { -1.0 } else { 1.0 };
    let base_pdf = |wi: Vec3| {
        if volume {
            0.25 / PI
        } else {
            (wi.z * side).max(0.0) / PI
        }
    };
    let sample_base = |u| {
        if volume {
            square_to_uniform_cone(u, -1.0)
        } else {
            let w = square_to_cosine_hemisphere(u);
            Vec3::new(w.x, w.y, w.z * side)
        }
    };
    // On the stack: this runs per shading point. A lamp image's stand-in is a delta shape's
    // cone, which comes before it.
    let mut cones = [None; MAX_TARGETS + MAX_IMAGES];
    let k = caustics.targets.len();
    for (i, t) in caustics.targets.iter().enumerate() {
        cones[i] = cone_to(sp.p, (t.centre, t.radius)).or_else(|| t.inside.and_then(|j| cones[j]));
    }
    let cones = &cones[..k];
    // Only a direction inside some delta shape's sphere can reach a caustic, so the cones
    // alone cover every caustic path unless a delta shape moves.
    let p_base = match (k, caustics.moving) {
        (0, _) => 1.0,
        (_, true) => 0.5,
        (_, false) => 0.0,
    };
    let mut sum = Rgb::ZERO;
    for _ in 0..n {
        // One number picks the half and the cone; none is drawn where there is no choice.
        let pick = if (p_base > 0.0 && p_base < 1.0) || k > 1 {
            rng.next_f32()
        } else {
            0.0
        };
        let u = rng.next_2d();
        let wi = if pick < p_base {
            sample_base(u)
        } else {
            let j = (((pick - p_base) / (1.0 - p_base) * k as f32) as usize).min(k - 1);
            match cones[j] {
                Some((axis, cos_max, _)) => sp.frame.to_local(
                    Frame::from_normal(axis).to_world(square_to_uniform_cone(u, cos_max)),
                ),
                // Inside the shape's sphere: it may be anywhere, as the base half samples.
                None => sample_base(u),
            }
        };
        let dir = sp.frame.to_world(wi);
        // The mixture's density at `wi`, whichever half drew it.
        let pdf_base = base_pdf(wi);
        let pdf_cones: f32 = cones
            .iter()
            .map(|c| match c {
                Some((axis, cos_max, solid)) => {
                    if dir.dot(*axis) >= *cos_max {
                        1.0 / solid
                    } else {
                        0.0
                    }
                }
                None => pdf_base,
            })
            .sum();
        let pdf = p_base * pdf_base + (1.0 - p_base) * pdf_cones / k.max(1) as f32;
        if !(pdf > 0.0) {
            continue;
        }
        let f = bsdf.eval(sp.uv, sp.to_view, wi);
        if f.is_black() || !(volume || sp.same_side(dir)) {
            continue;
        }
        stats.shadow_rays += 1;
        let found = through_delta_chain(scene, sp, dir, (v, limit), rng);
        sum += f * found * (1.0 / pdf);
    }
    sum * (1.0 / n as f32)
}

/// Radiance arriving at `sp` from unit `dir` along paths whose first surface has a delta
/// lobe: the emission seen after one or more delta bounces (zero when the first surface is
/// not a delta one). `(v, limit)`: the point's eye vertex and the last vertex allowed.
fn through_delta_chain(
    scene: &Scene,
    sp: &ShadingPoint,
    dir: Vec3,
    (v, limit): (usize, usize),
    rng: &mut Rng,
) -> Rgb {
    let mut ray = Ray::new(sp.ray_origin(dir), dir);
    let mut from = sp.p;
    let mut medium = sp.medium;
    let mut weight = Rgb::ONE;
    let mut found = Rgb::ZERO;
    // The vertex of the next surface hit, and whether a delta bounce came before it.
    let mut vertex = v + 1;
    let mut bounced = false;
    for _ in 0..MAX_SPECULAR_CHAIN {
        let hit = surface(scene, &ray, f32::INFINITY, sp.time);
        if let Some(m) = scene.media.get(medium) {
            let seg = hit
                .as_ref()
                .map_or(f32::INFINITY, |s| (s.p - from).length());
            weight *= m.model.transmittance(seg);
            if weight.is_black() {
                break;
            }
        }
        let Some(s) = hit else {
            if bounced {
                found += weight * escaped(scene, ray.d);
            }
            break;
        };
        if bounced {
            found += weight * emission(scene, &s, -ray.d);
        }
        let bsdf = &scene.bsdfs[scene.shapes[s.shape].bsdf];
        let opacity = bsdf.opacity(s.uv);
        if opacity < 1.0 {
            // As on the eye path: through a `mask` with probability 1 − α (not a vertex).
            if rng.next_f32() >= opacity {
                (ray, medium) = leave(scene, &s, ray.d, ray.d, medium);
                from = s.p;
                continue;
            }
            weight *= 1.0 / opacity;
        }
        if !bsdf.has_delta() || vertex >= limit {
            break;
        }
        // `None` also where a mixed BSDF's non-delta part was chosen: its light is no caustic.
        let Some((next, next_medium, w)) = delta_bounce(scene, &s, bsdf, ray.d, medium, rng) else {
            break;
        };
        weight *= w;
        (ray, medium) = (next, next_medium);
        from = s.p;
        vertex += 1;
        bounced = true;
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Diagnostics;
    use crate::scene::{load_str, LoadOptions};
    use std::path::Path;

    fn scene(xml: &str, max_depth: i64) -> Scene {
        let mut s = load_str(
            xml,
            Path::new("."),
            &LoadOptions::default(),
            &Diagnostics::default(),
        )
        .unwrap();
        s.integrator.max_depth = max_depth;
        s
    }

    /// A scene of a floor at y = 0 facing up (diffuse, reflectance 0.5; `floor_emitter` nested
    /// in it) and `shapes`: the floor is shape 0, what [`floor_point`] shades.
    fn on_floor(floor_emitter: &str, shapes: &str) -> String {
        format!(
            r#"<scene version="3.0.0">
            <sensor type="perspective"><film type="hdrfilm"><integer name="width" value="4"/>
                <integer name="height" value="4"/></film></sensor>
            <shape type="rectangle"><transform name="to_world"><scale value="1000"/>
                <rotate x="1" angle="-90"/></transform>
                <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>{floor_emitter}</shape>
            {shapes}</scene>"#
        )
    }

    /// A big rectangle facing down at height `y` with `inside` (its BSDF, and emitter).
    fn ceiling(y: f32, inside: &str) -> String {
        format!(
            r#"<shape type="rectangle"><transform name="to_world"><scale value="1000"/>
                <rotate x="1" angle="90"/><translate y="{y}"/></transform>{inside}</shape>"#
        )
    }

    const FLOOR_LAMP: &str = r#"<emitter type="area"><rgb name="radiance" value="2"/></emitter>"#;

    /// The floor (radiance 2 upwards) under a ceiling at y = 1: `inside` is its BSDF (and
    /// emitter).
    fn floor_under(inside: &str) -> String {
        on_floor(FLOOR_LAMP, &ceiling(1.0, inside))
    }

    /// The mean red value of `rounds` caustic estimates at `sp`.
    fn mean_caustic(s: &Scene, c: &Caustics, sp: &ShadingPoint, seed: u64, rounds: u32) -> f64 {
        let mut rng = Rng::new(seed, 0);
        let mut st = SampleStats::default();
        let sum: f64 = (0..rounds)
            .map(|_| caustic_samples(s, c, sp, &mut rng, &mut st).r() as f64)
            .sum();
        sum / rounds as f64
    }

    /// ∫ g(F(μ)) 2μ dμ over μ = cos θ in (0, 1] by the midpoint rule, F the Fresnel
    /// reflectance of Mitsuba's default `dielectric` (BK7 inside, air outside): the
    /// cosine-weighted mean of g(F) over the hemisphere.
    fn cosine_mean_of_fresnel(g: impl Fn(f64) -> f64) -> f64 {
        let eta = 1.5046f32 / 1.000277;
        let steps = 20000;
        (0..steps)
            .map(|i| {
                let cos = (i as f32 + 0.5) / steps as f32;
                let f = crate::bsdfs::fresnel::fresnel_dielectric(cos, eta).r as f64;
                g(f) * 2.0 * cos as f64 / steps as f64
            })
            .sum()
    }

    const MIRROR: &str = r#"<bsdf type="conductor"/>"#;

    /// The floor point at the origin, facing up, seen from straight above, at `eye_vertex`.
    fn floor_point(scene: &Scene, eye_vertex: u16) -> ShadingPoint {
        let frame = Frame::from_normal(Vec3::Y);
        ShadingPoint {
            p: Vec3::ZERO,
            ng: Vec3::Y,
            frame,
            uv: crate::math::Vec2::ZERO,
            to_view: frame.to_local(Vec3::Y),
            to_view_world: Vec3::Y,
            bsdf: scene.shapes[0].bsdf,
            weight: Rgb::ONE,
            time: 0,
            medium: None,
            lobe: None,
            eye_vertex,
        }
    }

    fn caustic(ceiling: &str, max_depth: i64, eye_vertex: u16, n: u32) -> (Rgb, u64) {
        let s = scene(&floor_under(ceiling), max_depth);
        let c = Caustics::for_scene(&s, n);
        let sp = floor_point(&s, eye_vertex);
        let mut rng = Rng::new(1, 0);
        let mut st = SampleStats::default();
        (
            caustic_samples(&s, &c, &sp, &mut rng, &mut st),
            st.shadow_rays,
        )
    }

    /// Under a perfect mirror every direction from the floor comes back to the emitting
    /// floor after one delta bounce: the caustic is ρ · L = 0.5 · 2 for every sample.
    #[test]
    fn mirror_over_an_emitting_floor_reflects_its_light() {
        let (v, rays) = caustic(MIRROR, -1, 1, 16);
        assert_eq!(rays, 16);
        for c in [v.r(), v.g(), v.b()] {
            assert!((c - 1.0).abs() < 1e-3, "{v:?}");
        }
    }

    /// Path length: the floor seen directly (vertex 1), mirror (2), floor again (3) needs
    /// max_depth 3; behind one delta bounce (vertex 2) it needs 4.
    #[test]
    fn caustic_paths_respect_max_depth() {
        assert!(caustic(MIRROR, 2, 1, 4).0.is_black());
        assert!(!caustic(MIRROR, 3, 1, 4).0.is_black());
        assert!(caustic(MIRROR, 3, 2, 4).0.is_black());
        assert!(!caustic(MIRROR, 4, 2, 4).0.is_black());
        let s = scene(&floor_under(MIRROR), 2);
        assert_eq!(Caustics::for_scene(&s, 4).samples, 0);
    }

    /// An emitter or a diffuse surface seen straight from the point is not a caustic (the
    /// point lights and VPLs have that light): nothing counts, and a scene without delta
    /// surfaces traces no caustic rays at all.
    #[test]
    fn first_surface_without_a_delta_lobe_counts_nothing() {
        let lamp = r#"<bsdf type="diffuse"/><emitter type="area"><rgb name="radiance" value="5"/></emitter>"#;
        let s = scene(&floor_under(lamp), -1);
        assert_eq!(Caustics::for_scene(&s, 4).samples, 0);
        let c = Caustics {
            samples: 8,
            targets: Vec::new(),
            moving: false,
        };
        let mut st = SampleStats::default();
        let v = caustic_samples(&s, &c, &floor_point(&s, 1), &mut Rng::new(3, 0), &mut st);
        assert!(v.is_black(), "{v:?}");
        assert_eq!(st.shadow_rays, 8);
    }

    /// A smooth dielectric slab's chosen lobe carries the Fresnel weight over its selection
    /// probability: the mean over many samples converges to ρ · L · R̄, where R̄ is the
    /// cosine-weighted mean reflectance of the glass's top face (the refracted part leaves
    /// through the slab and the ceiling's back to nothing).
    #[test]
    fn glass_reflects_the_fresnel_share_on_average() {
        let s = scene(&floor_under(r#"<bsdf type="dielectric"/>"#), -1);
        let c = Caustics::for_scene(&s, 64);
        let mean = mean_caustic(&s, &c, &floor_point(&s, 1), 7, 400);
        let expect = 0.5 * 2.0 * cosine_mean_of_fresnel(|f| f);
        assert!(
            (mean - expect).abs() < 0.03 * expect,
            "mean {mean}, expected {expect}"
        );
    }

    /// A small mirror disk (radius 0.2) facing down at height 1 over the emitting floor: the
    /// caustic at the point under it is ρ · L · F with the disk's form factor
    /// F = r² / (r² + h²). Cone samples and cosine samples alone both converge to it, the cones
    /// with about a fifth of the spread (half of them hit the disk, 1 in 26 cosine samples do).
    #[test]
    fn cones_to_small_delta_shapes_keep_the_mean_and_cut_the_noise() {
        let disk = r#"<shape type="disk"><transform name="to_world"><scale value="0.2"/>
            <rotate x="1" angle="90"/><translate y="1"/></transform><bsdf type="conductor"/></shape>"#;
        let s = scene(&on_floor(FLOOR_LAMP, disk), -1);
        let expect = 0.5 * 2.0 * 0.04 / 1.04;
        let with_cones = Caustics::for_scene(&s, 4);
        // The disk, and the floor's image in it (whose sphere holds the point: the disk's
        // cone stands in).
        assert_eq!(with_cones.targets.len(), 2);
        let cosine_only = Caustics {
            samples: 4,
            targets: Vec::new(),
            moving: false,
        };
        let sp = floor_point(&s, 1);
        let run = |c: &Caustics| {
            let mut rng = Rng::new(11, 0);
            let mut st = SampleStats::default();
            let vals: Vec<f64> = (0..40000)
                .map(|_| caustic_samples(&s, c, &sp, &mut rng, &mut st).r() as f64)
                .collect();
            let mean = vals.iter().sum::<f64>() / vals.len() as f64;
            let var = vals.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / vals.len() as f64;
            (mean, var.sqrt())
        };
        let (m_cone, sd_cone) = run(&with_cones);
        let (m_cos, sd_cos) = run(&cosine_only);
        assert!(
            (m_cone - expect).abs() < 0.015 * expect,
            "cones {m_cone}, expected {expect}"
        );
        // 160 000 samples each: the means' standard errors are 0.3% (cones) and 1.2% (cosine).
        assert!(
            (m_cos - expect).abs() < 0.05 * expect,
            "cosine {m_cos}, expected {expect}"
        );
        assert!(
            sd_cone < 0.3 * sd_cos,
            "spread: cones {sd_cone}, cosine {sd_cos}"
        );
    }

    /// A small lamp (0.2 × 0.2 at height 0.5, facing up) under a big perfect mirror at
    /// height 1: a floor point beside it gets the light of the lamp's image at height 1.5,
    /// facing down, which no shadow ray reaches. The estimate against ρ/π · L ∫ cos cos / r² dA
    /// over the image (midpoint rule); the image's cone is one of the targets.
    #[test]
    fn a_lamp_in_a_flat_mirror_lights_the_floor_as_its_image_would() {
        let lamp = r#"<shape type="rectangle"><transform name="to_world"><scale value="0.1"/>
                <rotate x="1" angle="-90"/><translate y="0.5"/></transform>
                <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
                <emitter type="area"><rgb name="radiance" value="10"/></emitter></shape>"#;
        let mirror = r#"<shape type="rectangle"><transform name="to_world"><scale value="10"/>
                <rotate x="1" angle="90"/><translate y="1"/></transform>
                <bsdf type="conductor"/></shape>"#;
        let s = scene(&on_floor("", &format!("{mirror}{lamp}")), -1);
        let c = Caustics::for_scene(&s, 16);
        // The mirror's sphere, the lamp's image.
        assert_eq!(c.targets.len(), 2);
        let mut sp = floor_point(&s, 1);
        let x0 = 0.5f32;
        sp.p = Vec3::new(x0, 0.0, 0.0);
        let mean = mean_caustic(&s, &c, &sp, 5, 20000);
        let (h, steps) = (1.5f64, 200);
        let mut e = 0.0f64;
        for i in 0..steps {
            for j in 0..steps {
                let x = -0.1 + 0.2 * (i as f64 + 0.5) / steps as f64 - x0 as f64;
                let z = -0.1 + 0.2 * (j as f64 + 0.5) / steps as f64;
                let r2 = x * x + z * z + h * h;
                e += 10.0 * h * h / (r2 * r2) * (0.2 / steps as f64).powi(2);
            }
        }
        let expect = 0.5 / std::f64::consts::PI * e;
        assert!(
            (mean - expect).abs() < 0.01 * expect,
            "mean {mean}, expected {expect}"
        );
    }

    /// A glass slab (thickness 0.2) between the floor point and an emitting ceiling: the light
    /// that comes through is, per direction, T² Σ R²ᵏ = (1 − F) / (1 + F) of the ceiling's
    /// radiance (F the Fresnel reflectance at that angle, the same at both faces of a parallel
    /// slab; the 1/η² of going in and coming out cancel). The mean over the cosine-weighted
    /// hemisphere against ρ · L · ∫ (1 − F)/(1 + F) 2μ dμ.
    #[test]
    fn light_through_a_glass_slab_keeps_what_fresnel_transmits() {
        let slab = r#"<shape type="cube"><transform name="to_world">
                <scale x="1000" y="0.1" z="1000"/><translate y="1"/></transform>
                <bsdf type="dielectric"/></shape>"#;
        let lamp = ceiling(
            2.0,
            r#"<bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
                <emitter type="area"><rgb name="radiance" value="2"/></emitter>"#,
        );
        let s = scene(&on_floor("", &format!("{slab}{lamp}")), -1);
        let c = Caustics::for_scene(&s, 64);
        let mean = mean_caustic(&s, &c, &floor_point(&s, 1), 9, 400);
        let t_bar = cosine_mean_of_fresnel(|f| (1.0 - f) / (1.0 + f));
        let expect = 0.5 * 2.0 * t_bar;
        assert!(
            (mean - expect).abs() < 0.01 * expect,
            "mean {mean}, expected {expect}"
        );
    }
}
