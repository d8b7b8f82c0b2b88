//! Virtual point lights (VPLs) for indirect light (instant radiosity; Lightcuts §1): particles
//! traced from the emitters through diffuse, glossy and delta bounces leave an oriented light
//! at every surface with a diffuse part, and a volume light wherever they scatter in a medium.
//!
//! **What a VPL carries.** A particle is a flux sample: emitter chosen ∝ power, ray sampled by
//! its [`EmissionSampler`], flux Φ = (ray flux) / (p_emitter · paths), so that summed over the
//! paths its expectation is the light reaching each vertex. A particle arriving at x with flux
//! Φ from direction ω_i makes, by the rendering equation, reflected radiance whose contribution
//! to a receiver y (BSDF f_y, cosine cos θ_y there, distance d) is
//!
//!   Φ · f_x(ω_i, x→y) · cos φ · f_y · cos θ_y · V / d²,   φ = angle between n_x and y − x.
//!
//! With the diffuse part f_x = ρ/π this is an oriented light at x, normal n_x on the side the
//! particle came from, with G = cos φ / d², M = f_y cos θ_y and **I = Φ · ρ / π**. The diffuse
//! albedo is [`Bsdf::diffuse_reflectance`]; BSDFs without a diffuse part (or dark on the side hit)
//! leave no VPL, and glossy reflection *at* the VPL is not represented (that light is lost;
//! paths still continue through glossy lobes to later vertices).
//!
//! **Depth.** Mitsuba's `max_depth` counts path segments (2 = direct light only, −1 =
//! unlimited). A VPL at the k-th particle vertex closes a path of k (light → vertex k) + 1
//! (VPL → shading point) + 1 (shading point → eye) = k + 2 segments, so VPLs are kept for
//! k ≤ max_depth − 2. A scattering event in a medium is a vertex as a surface bounce is (as in
//! Mitsuba's `volpath`). Each VPL keeps its k ([`Vpls::surface_vertex`]): a shading point
//! behind a chain of delta bounces (eye vertex v > 1) may use only the VPLs with
//! k + v + 1 ≤ max_depth ([`max_vertex_at`]; the `max_depth` they were traced for, kept in
//! [`super::VplVertices`]), which the light trees select
//! ([`crate::lighttree::LightTrees::for_eye_vertex`]).
//!
//! **Continuation.** The next direction is chosen by the delta lobe ([`Bsdf::sample_delta`],
//! probability 1/2 for BSDFs with both kinds, 1 for delta-only ones) or cosine-sampled on the
//! side of the incident particle (either side, 1/2 each, for transmissive BSDFs) and weighted
//! by eval · π / |cos θ_o| (reciprocity: eval(ω_i, ω_o) = f · |cos θ_o|). In a medium it is
//! sampled from the phase function (weight 1). Russian roulette from the third vertex, surface
//! or medium, keeps the throughput's expectation.
//!
//! **Media.** Particles track the medium they travel in as eye rays do (starting in the
//! camera's medium, the one the scene's lights are assumed to be in too) and pass `null`
//! surfaces. Inside a medium each segment gets a free flight
//! ([`Homogeneous::free_flight`](crate::media::Homogeneous::free_flight)): a distance drawn
//! from the exponential of one colour channel picked uniformly (density the channel mixture),
//! and either the particle reaches the surface with its flux times T / P(pass), so that VPLs on
//! surfaces carry what media let through, or it scatters first, its flux times T σ_s / pdf
//! (the albedo for grey media), and leaves a **volume VPL** there ([`VolumeLight`]: flux Φ, the
//! direction it travelled, the medium's phase function), which lights a receiver y with
//! Φ · p(x→y, −travel) · T · V / d² times the receiver's BSDF·cos or phase. Both weights keep
//! each channel's expectation (unbiased) and stay below 3. Media that do not scatter
//! (albedo 0) attenuate only and leave no volume VPL.
//!
//! Deterministic for a seed: path i draws from its own stream, whatever the thread count.

use std::f32::consts::{FRAC_1_PI, PI};

use rayon::prelude::*;

use super::emission::{sources_at, EmissionSampler};
use super::{DirectionalLight, LightTimes, OrientedLight, VolumeLight};
use crate::color::Rgb;
use crate::integrators::eye_path::surface;
use crate::math::distribution::Distribution1D;
use crate::math::sampling::{hash64, square_to_cosine_hemisphere, Rng};
use crate::math::{offset_origin, Ray, Vec3};
use crate::media::FreeFlight;
use crate::scene::Scene;

/// Mask pass-throughs followed along one particle segment before giving up.
const MAX_PASS_THROUGH: usize = 32;
/// Russian roulette starts at this vertex (as Mitsuba's rr_depth, counted from the light).
const RR_VERTEX: usize = 3;

#[derive(Clone, Copy, Debug)]
pub struct VplOptions {
    /// Particle paths traced (each leaves one VPL per diffuse vertex).
    pub paths: usize,
    /// Mitsuba's convention: 2 = direct only (no VPLs), k + 2 = k indirect bounces, −1 = all.
    pub max_depth: i64,
    pub seed: u64,
}

/// The particle vertex deepest a VPL may sit at (0: none), from `max_depth`.
pub fn max_vertex(max_depth: i64) -> usize {
    max_vertex_at(max_depth, 1)
}

/// The particle vertex deepest a VPL may sit at to light a point at eye vertex `eye_vertex`
/// (1: the camera ray's first hit, one more per delta bounce before it): the path camera →
/// eye vertices → VPL → its k − 1 particle vertices → emitter has eye_vertex + k + 1
/// segments, at most `max_depth` (−1: unbounded, `usize::MAX`).
pub fn max_vertex_at(max_depth: i64, eye_vertex: u16) -> usize {
    if max_depth < 0 {
        usize::MAX
    } else {
        (max_depth - 1 - i64::from(eye_vertex)).max(0) as usize
    }
}

/// What the particles leave: VPLs on surfaces and in media.
#[derive(Clone, Debug, Default)]
pub struct Vpls {
    pub surface: Vec<OrientedLight>,
    pub volume: Vec<VolumeLight>,
    /// With motion, the instant of each light (parallel to the lists; empty otherwise).
    pub surface_times: Vec<u32>,
    pub volume_times: Vec<u32>,
    /// The particle vertex k (1 = the first hit from the emitter) of each light, parallel to
    /// the lists.
    pub surface_vertex: Vec<u16>,
    pub volume_vertex: Vec<u16>,
}

impl Vpls {
    fn extend(&mut self, other: Vpls) {
        self.surface.extend(other.surface);
        self.volume.extend(other.volume);
        self.surface_vertex.extend(other.surface_vertex);
        self.volume_vertex.extend(other.volume_vertex);
    }
}

/// Traces `opts.paths` particle paths and returns their VPLs.
/// `distant`: the scene's directional point lights (directional emitters, sun, environment).
pub fn trace(scene: &Scene, opts: &VplOptions, distant: &[DirectionalLight]) -> Vpls {
    trace_at(scene, opts, distant, 0)
}

/// [`trace`] for a scene with motion: the paths are shared out over the instants, each traced
/// in the geometry and from the emitters of its instant, so that its VPLs exist at that
/// instant only and each instant's VPLs carry the full indirect light. Returns the VPLs with
/// their instants (empty lists without motion). `distant_times`: the instants of
/// `distant` (as `PointLights::times`).
pub fn trace_timed(
    scene: &Scene,
    opts: &VplOptions,
    distant: &[DirectionalLight],
    distant_times: &[u32],
) -> Vpls {
    if !scene.motion.is_moving() {
        return trace(scene, opts, distant);
    }
    let count = scene.instants() as usize;
    let mut vpls = Vpls::default();
    for k in 0..count {
        let at_k: Vec<DirectionalLight> = (0..distant.len())
            .filter(|&i| LightTimes::present(distant_times, i, k as u32))
            .map(|i| distant[i])
            .collect();
        let opts_k = VplOptions {
            paths: opts.paths / count + usize::from(k < opts.paths % count),
            seed: opts.seed ^ hash64(k as u64 + 1),
            ..*opts
        };
        let v = trace_at(scene, &opts_k, &at_k, k as u32);
        let (ns, nv) = (vpls.surface.len(), vpls.volume.len());
        vpls.surface_times.resize(ns + v.surface.len(), k as u32);
        vpls.volume_times.resize(nv + v.volume.len(), k as u32);
        vpls.extend(v);
    }
    vpls
}

/// [`trace`] at time instant `time`.
fn trace_at(scene: &Scene, opts: &VplOptions, distant: &[DirectionalLight], time: u32) -> Vpls {
    let last = max_vertex(opts.max_depth);
    let srcs = sources_at(scene, distant, time);
    let powers: Vec<f64> = srcs.iter().map(|s| s.power().luminance() as f64).collect();
    let Some(pick) = Distribution1D::new(&powers) else {
        return Vpls::default();
    };
    if last == 0 || opts.paths == 0 {
        return Vpls::default();
    }
    let key = hash64(opts.seed ^ 0x7e1_u64);
    const CHUNK: usize = 1024;
    let chunks: Vec<Vpls> = (0..opts.paths.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut out = Vpls::default();
            for i in c * CHUNK..((c + 1) * CHUNK).min(opts.paths) {
                let mut rng = Rng::new(key, i as u64);
                let (e, _) = pick.sample(rng.next_f32() as f64);
                let p_e = pick.pmf(e) as f32;
                trace_path(
                    scene,
                    srcs[e].as_ref(),
                    (p_e * opts.paths as f32, time),
                    last,
                    &mut rng,
                    &mut out,
                );
            }
            out
        })
        .collect();
    let mut all = Vpls::default();
    for c in chunks {
        all.extend(c);
    }
    all
}

/// One particle path from `src` at instant `time`, its flux divided by `norm` (= p_emitter ·
/// paths).
fn trace_path(
    scene: &Scene,
    src: &dyn EmissionSampler,
    (norm, time): (f32, u32),
    last: usize,
    rng: &mut Rng,
    out: &mut Vpls,
) {
    let (u_pos, u_dir) = (rng.next_2d(), rng.next_2d());
    let Some(er) = src.sample(u_pos, u_dir) else {
        return;
    };
    let start = er.flux * (1.0 / norm);
    let mut flux = start;
    let mut ray = Ray::new(er.origin, er.dir);
    let mut vertex = 1;
    let mut passes = 0;
    let mut medium = scene.media.camera;
    while vertex <= last {
        let hit = surface(scene, &ray, f32::INFINITY, time);
        if let Some(m) = scene.media.get(medium) {
            let len = ray.d.length();
            let d_max = hit.as_ref().map_or(f32::INFINITY, |h| h.t * len);
            match m.model.free_flight(d_max, rng.next_f32(), rng.next_f32()) {
                FreeFlight::Pass { weight } => flux *= weight,
                FreeFlight::Scatter { t, weight } => {
                    // A medium vertex: a volume VPL, then on in a direction from the phase.
                    flux *= weight;
                    let travel = ray.d * (1.0 / len);
                    let p = ray.o + travel * t;
                    if flux.is_finite() && !flux.is_black() {
                        out.volume.push(VolumeLight {
                            position: p,
                            travel,
                            intensity: flux,
                            phase: m.model.phase,
                        });
                        out.volume_vertex.push(vertex_u16(vertex));
                    }
                    if vertex == last {
                        return;
                    }
                    // Sampled ∝ the phase (weight 1): p(ω_o, −travel), to_view = −travel.
                    let d = m.model.phase.sample(-travel, rng.next_2d());
                    if !next_vertex(&mut flux, start, &mut vertex, rng) {
                        return;
                    }
                    passes = 0;
                    ray = Ray::new(p, d);
                    continue;
                }
            }
            if flux.is_black() {
                return;
            }
        }
        let Some(hit) = hit else {
            return;
        };
        let bsdf = &scene.bsdfs[scene.shapes[hit.shape].bsdf];
        let opacity = bsdf.opacity(hit.uv);
        if opacity < 1.0 {
            // As on the eye path: through with probability 1 − α; eval already carries α.
            if rng.next_f32() >= opacity {
                passes += 1;
                if passes > MAX_PASS_THROUGH {
                    return;
                }
                medium = scene.media.after_crossing(hit.shape, hit.ng, ray.d, medium);
                ray = Ray::new(offset_origin(hit.p, hit.ng, ray.d), ray.d);
                continue;
            }
            flux *= 1.0 / opacity;
        }
        passes = 0;
        let frame = hit.frame();
        let wi_world = -ray.d;
        let wi = frame.to_local(wi_world);
        if !bsdf.is_delta_only() {
            // Reflects diffusely on the side it was hit from (one-sided BSDFs are black behind).
            let side = if wi.z >= 0.0 { 1.0 } else { -1.0 };
            let probe = bsdf.eval(hit.uv, wi, Vec3::new(0.0, 0.0, side));
            let rho = bsdf.diffuse_reflectance(hit.uv);
            if !probe.is_black() && !rho.is_black() {
                let normal = if hit.ng.dot(wi_world) > 0.0 {
                    hit.ng
                } else {
                    -hit.ng
                };
                let intensity = flux * rho * FRAC_1_PI;
                if intensity.is_finite() {
                    out.surface.push(OrientedLight {
                        position: hit.p,
                        normal,
                        intensity,
                    });
                    out.surface_vertex.push(vertex_u16(vertex));
                }
            }
        }
        if vertex == last {
            return;
        }
        let Some((wo, weight)) = continue_path(bsdf, hit.uv, wi, rng) else {
            return;
        };
        flux *= weight;
        if !next_vertex(&mut flux, start, &mut vertex, rng) {
            return;
        }
        let d = frame.to_world(wo).normalize();
        if d.dot(hit.ng) * ray.d.dot(hit.ng) > 0.0 {
            medium = scene.media.after_crossing(hit.shape, hit.ng, d, medium);
        }
        ray = Ray::new(offset_origin(hit.p, hit.ng, d), d);
    }
}

/// A particle vertex as stored (paths deeper than 65535 vertices, which Russian roulette
/// makes vanishingly rare, count as that).
fn vertex_u16(vertex: usize) -> u16 {
    u16::try_from(vertex).unwrap_or(u16::MAX)
}

/// Moves on to the next vertex: Russian roulette from [`RR_VERTEX`] on (survival ∝ the flux
/// left of the start, dividing by it keeps the expectation); false where the path ends.
fn next_vertex(flux: &mut Rgb, start: Rgb, vertex: &mut usize, rng: &mut Rng) -> bool {
    *vertex += 1;
    if *vertex >= RR_VERTEX {
        let q = (flux.max_component() / start.max_component().max(1e-30)).min(0.95);
        if !(q > 0.0) || rng.next_f32() >= q {
            return false;
        }
        *flux *= 1.0 / q;
    }
    !flux.is_black() && flux.is_finite()
}

/// The next direction (local) and the flux weight f · |cos θ_o| / pdf.
fn continue_path(
    bsdf: &crate::bsdfs::Bsdf,
    uv: crate::math::Vec2,
    wi: Vec3,
    rng: &mut Rng,
) -> Option<(Vec3, Rgb)> {
    let p_delta = if bsdf.is_delta_only() {
        1.0
    } else if bsdf.has_delta() {
        0.5
    } else {
        0.0
    };
    let (u_lobe, u) = (rng.next_f32(), rng.next_2d());
    if u_lobe < p_delta {
        let (wo, w) = bsdf.sample_delta(uv, wi, u)?;
        return Some((wo, w * (1.0 / p_delta)));
    }
    let mut side = if wi.z >= 0.0 { 1.0 } else { -1.0 };
    let mut p_side = 1.0;
    if bsdf.has_transmission() {
        p_side = 0.5;
        if rng.next_f32() < 0.5 {
            side = -side;
        }
    }
    let h = square_to_cosine_hemisphere(u);
    let wo = Vec3::new(h.x, h.y, h.z * side);
    if !(h.z > 0.0) {
        return None;
    }
    let w = bsdf.eval(uv, wi, wo) * (PI / (h.z * p_side * (1.0 - p_delta)));
    (!w.is_black()).then_some((wo, w))
}

/// Sum of the VPLs' emitted power, π · I over all of them (what the light they represent
/// carries, ∫ I cos φ dω), for energy checks.
pub fn total_power(vpls: &[OrientedLight]) -> Rgb {
    vpls.iter().fold(Rgb::ZERO, |acc, v| acc + v.intensity * PI)
}

#[cfg(test)]
mod tests;
