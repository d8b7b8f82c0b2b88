//! Emitters → point lights.
//!
//! Point, spot and directional emitters map one-to-one. Area emitters are discretised into
//! oriented lights: the sample budget is shared between emitters in proportion to their power
//! (area × mean radiance), and each emitter's samples are stratified over its surface
//! (a stratified coordinate picks the triangle by area and one barycentric axis, a radical
//! inverse the other), each carrying I = L_e · A / n. Environments become directional
//! lights (`environment.rs`).

use super::{
    DirectionalLight, LightTimes, OmniLight, OrientedLight, PointLights, VplVertices, ALWAYS,
};
use crate::color::Rgb;
use crate::emitters::{AreaEmitter, Emitter};
use crate::math::sampling::{radical_inverse_2, Rng};
use crate::scene::Scene;
use crate::shapes::{AreaSampler, SurfacePoint, TriangleMesh};

#[derive(Clone, Debug)]
pub struct LightOptions {
    /// Oriented lights shared by all area emitters (each emitter gets at least one).
    pub area_samples: usize,
    /// Directional lights an environment map is split into.
    pub env_lights: usize,
    pub seed: u64,
    /// Particle paths traced for indirect light (`--vpls`); each leaves a VPL per diffuse vertex.
    pub vpl_paths: usize,
    /// Mitsuba's `max_depth` (the scene's, or `--max-depth`): 2 = direct only, −1 = unlimited.
    pub max_depth: i64,
    /// The VPLs' minimum distance in G, as a fraction of the scene's bounding-box diagonal.
    pub vpl_min_distance: f32,
    /// BSDF samples per shading point that share area and environment lights with their points at
    /// glossy receivers (`--bsdf-samples`, as Mitsuba's `direct`; 0: the points alone).
    pub bsdf_samples: u32,
    /// Directions per shading point for caustics (`--caustic-samples`; 0: none), traced only
    /// where the scene can have them ([`crate::integrators::caustics`]).
    pub caustic_samples: u32,
}

impl Default for LightOptions {
    fn default() -> Self {
        LightOptions {
            area_samples: 4096,
            env_lights: 4096,
            seed: 0,
            vpl_paths: 100_000,
            max_depth: 2,
            vpl_min_distance: DEFAULT_VPL_MIN_DISTANCE,
            bsdf_samples: 1,
            caustic_samples: crate::integrators::caustics::DEFAULT_SAMPLES,
        }
    }
}

/// Default VPL clamp distance relative to the scene diagonal: small enough that the energy
/// removed stays ~1% in a Cornell box, large enough to remove the splotches next to VPLs.
pub const DEFAULT_VPL_MIN_DISTANCE: f32 = 0.01;

/// With motion, lights of moving emitters exist at one instant each: a moving point, spot or
/// directional emitter becomes one light per instant at full intensity; an area emitter on a
/// moving shape spreads its samples over the instants (about n/T each, at least one), each
/// instant's samples carrying the emitter's full power. Their instants go to
/// `PointLights::times`; lights of static emitters are present at every instant.
pub fn from_scene(scene: &Scene, opts: &LightOptions) -> PointLights {
    let mut lights = PointLights::default();
    let mut areas = Vec::new();
    let mut o = super::Origins::default();
    let moving = scene.motion.is_moving();
    for (i, e0) in scene.emitters.iter().enumerate() {
        let (omni, dirs) = (lights.omni.len(), lights.directional.len());
        // Area emitters are sampled below; others convert once, or once per instant.
        let per_instant = scene.emitter_moves(i) && !matches!(e0, Emitter::Area(_));
        let copies = if per_instant { scene.instants() } else { 1 };
        for k in (0..copies).map(|k| if per_instant { k } else { ALWAYS }) {
            let e = if per_instant {
                scene.emitter_at(i, k)
            } else {
                e0
            };
            convert(e, opts, &mut lights, &mut areas);
            if moving {
                LightTimes::tag(&mut lights.times.omni, lights.omni.len(), k);
                LightTimes::tag(&mut lights.times.directional, lights.directional.len(), k);
            }
        }
        let (omni, dirs) = (lights.omni.len() - omni, lights.directional.len() - dirs);
        match e0 {
            Emitter::Point(_) => o.point += omni,
            Emitter::Spot(_) | Emitter::Projector(_) => o.spot += omni,
            Emitter::Directional(_) => o.directional += dirs,
            Emitter::SunSky(_) => o.sun += dirs,
            Emitter::Environment(env) if env.is_sky => o.sky += dirs,
            Emitter::Environment(_) => o.env += dirs,
            Emitter::Area(_) => {}
        }
    }
    let powers: Vec<f64> = areas
        .iter()
        .map(|a| {
            scene.meshes[a.shape].total_area() as f64
                * a.radiance.mean().luminance().max(0.0) as f64
        })
        .collect();
    let counts = allocate(&powers, opts.area_samples);
    let t_count = scene.instants();
    lights.mis.bsdf_samples = opts.bsdf_samples;
    lights.caustics =
        crate::integrators::caustics::Caustics::for_scene(scene, opts.caustic_samples);
    lights.mis.shape_area = vec![Vec::new(); scene.meshes.len()];
    for (k, (a, n)) in areas.iter().zip(counts).enumerate() {
        let seed = opts.seed ^ (k as u64).wrapping_mul(0x9e37_79b9);
        if !scene.shape_moves(a.shape) {
            let area = sample_area(&scene.meshes[a.shape], a, n, seed, &mut lights);
            lights.mis.shape_area[a.shape] = area.into_iter().collect();
            if moving {
                LightTimes::tag(&mut lights.times.oriented, lights.oriented.len(), ALWAYS);
            }
            continue;
        }
        let per_instant = if n == 0 {
            0
        } else {
            (n as f64 / t_count as f64).round().max(1.0) as usize
        };
        for t in 0..t_count {
            let mesh = scene.mesh_at(a.shape, t);
            let seed = seed ^ (t as u64).wrapping_mul(0x2545_f491_4f6c_dd1d);
            let area = sample_area(&mesh, a, per_instant, seed, &mut lights);
            lights.mis.shape_area[a.shape].push(area.unwrap_or(0.0));
            LightTimes::tag(&mut lights.times.oriented, lights.oriented.len(), t);
        }
    }
    if moving {
        lights.times.instants = t_count;
    }
    // Directional lights after the environment's (the sun, `directional` emitters) have no
    // density.
    if lights.mis.env.is_some() {
        lights.mis.dir_pdf.resize(lights.directional.len(), 0.0);
    }
    let vpls = super::vpl::trace_timed(
        scene,
        &super::vpl::VplOptions {
            paths: opts.vpl_paths,
            max_depth: opts.max_depth,
            seed: opts.seed,
        },
        &lights.directional,
        &lights.times.directional,
    );
    lights.indirect = vpls.surface;
    lights.times.indirect = vpls.surface_times;
    lights.volume = vpls.volume;
    lights.times.volume = vpls.volume_times;
    lights.vpl_vertex = VplVertices {
        indirect: vpls.surface_vertex,
        volume: vpls.volume_vertex,
        max_depth: opts.max_depth,
    };
    let diag = scene.bounds.diagonal().length();
    let d_min = if diag.is_finite() {
        opts.vpl_min_distance.max(0.0) * diag
    } else {
        0.0
    };
    lights.indirect_min_dist2 = d_min * d_min;
    o.area = lights.oriented.len();
    o.indirect = lights.indirect.len();
    o.volume = lights.volume.len();
    lights.origins = o;
    lights
}

/// The lights of one (non-area) emitter; area emitters are collected into `areas`, sampled
/// once their budget is known.
fn convert<'s>(
    e: &'s Emitter,
    opts: &LightOptions,
    lights: &mut PointLights,
    areas: &mut Vec<&'s AreaEmitter>,
) {
    match e {
        Emitter::Point(p) => lights.omni.push(OmniLight {
            position: p.position,
            intensity: p.intensity,
            spot: None,
        }),
        Emitter::Spot(s) => {
            let light = OmniLight {
                position: s.position(),
                intensity: s.intensity,
                spot: Some((s.axis(), s.profile)),
            };
            match super::OmniTint::spot(s) {
                Some((texture, max)) => push_tinted(lights, light, max, texture),
                None => lights.omni.push(light),
            }
        }
        Emitter::Projector(p) => {
            let (texture, max, profile) = super::OmniTint::projector(p);
            let light = OmniLight {
                position: p.position(),
                intensity: Rgb::ONE,
                spot: Some((p.axis(), profile)),
            };
            push_tinted(lights, light, max, texture);
        }
        Emitter::Directional(d) => lights.directional.push(DirectionalLight {
            direction: d.direction,
            intensity: d.irradiance,
        }),
        Emitter::Area(a) => areas.push(a),
        // The sky is an environment of its own (the loader adds it); the sun is here.
        Emitter::SunSky(s) => lights
            .directional
            .extend(s.sun_lights(crate::emitters::sunsky::SUN_LIGHTS)),
        Emitter::Environment(env) => {
            let Some(density) = super::environment::EnvironmentDensity::new(env) else {
                return;
            };
            let start = lights.directional.len();
            let pdfs = density.sample(
                opts.env_lights,
                opts.seed ^ 0xe471_e4f1,
                &mut lights.directional,
            );
            if !pdfs.is_empty() {
                // The density stays for the BSDF samples that escape to it.
                lights.mis.dir_pdf.resize(start, 0.0);
                lights.mis.dir_pdf.extend(pdfs);
                lights.mis.env = Some(density);
            }
        }
    }
}

/// Adds `light`, whose colour depends on direction, with its intensity scaled to the bound
/// `max` and its tint ([`super::OmniTint`]) beside it.
fn push_tinted(lights: &mut PointLights, mut light: OmniLight, max: Rgb, tint: super::OmniTint) {
    light.intensity *= max;
    let at = lights.omni.len();
    lights.omni_tint_index.resize(at, super::NO_TINT);
    lights.omni_tint_index.push(lights.omni_tints.len() as u32);
    lights.omni_tints.push(tint);
    lights.omni.push(light);
}

/// Splits `total` samples ∝ power (largest remainder), at least one per emitter with power.
fn allocate(powers: &[f64], total: usize) -> Vec<usize> {
    let sum: f64 = powers.iter().sum();
    let live = powers.iter().filter(|&&p| p > 0.0).count();
    if !(sum > 0.0) || live == 0 {
        return vec![0; powers.len()];
    }
    let total = total.max(live);
    let ideal: Vec<f64> = powers.iter().map(|p| p / sum * total as f64).collect();
    let mut counts: Vec<usize> = ideal
        .iter()
        .zip(powers)
        .map(|(x, &p)| {
            if p > 0.0 {
                (x.floor() as usize).max(1)
            } else {
                0
            }
        })
        .collect();
    let mut order: Vec<usize> = (0..powers.len()).filter(|&i| powers[i] > 0.0).collect();
    order.sort_by(|&a, &b| (ideal[b] - ideal[b].floor()).total_cmp(&(ideal[a] - ideal[a].floor())));
    // Hand out the remainder by largest fractional part.
    let assigned: usize = counts.iter().sum();
    for &i in order.iter().cycle().take(total.saturating_sub(assigned)) {
        counts[i] += 1;
    }
    counts
}

/// Adds `n` oriented lights stratified over `mesh` (each with 1 / area beside it, for the
/// MIS weights); returns the area, `None` where no light was added.
fn sample_area(
    mesh: &TriangleMesh,
    a: &AreaEmitter,
    n: usize,
    seed: u64,
    lights: &mut PointLights,
) -> Option<f32> {
    let sampler = AreaSampler::new(mesh)?;
    if n == 0 {
        return None;
    }
    let total_area = sampler.total_area();
    let inv_area = (1.0 / total_area) as f32;
    let out = &mut lights.oriented;
    let mut rng = Rng::new(seed, 0x5eed);
    for i in 0..n {
        let u = (i as f64 + rng.next_f32() as f64) / n as f64;
        let v = (radical_inverse_2(i as u32) + rng.next_f32() / n as f32).fract();
        let SurfacePoint {
            triangle: t,
            b1,
            b2,
            position,
        } = sampler.sample(mesh, u, v);
        let Some(normal) = mesh.face_normal(t).try_normalize() else {
            continue;
        };
        let uv = mesh.uv(t, b1, b2);
        let radiance = a.radiance.eval(uv);
        if radiance.is_black() {
            continue;
        }
        out.push(OrientedLight {
            position,
            normal,
            intensity: radiance * (total_area as f32 / n as f32),
        });
        lights.mis.inv_area.push(inv_area);
    }
    Some(total_area as f32)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn allocation_is_proportional_and_complete() {
        let c = allocate(&[1.0, 3.0, 0.0], 100);
        assert_eq!(c, vec![25, 75, 0]);
        let c = allocate(&[1.0, 1e-9], 10);
        assert_eq!(c.iter().sum::<usize>(), 10);
        assert!(c[1] >= 1);
        assert_eq!(allocate(&[0.0], 10), vec![0]);
    }
}
