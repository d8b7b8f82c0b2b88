//! A pixel's gather points: `spp` eye samples stratified over the reconstruction filter's
//! support (sub-pixel position), the lens (an independent permutation of the same strata) and
//! the scene's time instants, each traced through specular chains to its first non-specular
//! point.

use crate::color::Rgb;
use crate::integrators::{trace_eye, EyeVertex, ShadingPoint};
use crate::math::sampling::{permutation, stratum, Rng};
use crate::math::Vec2;
use crate::scene::Scene;

/// One gather point: where the pixel's light is gathered, and how much of the pixel it is.
#[derive(Clone, Copy, Debug)]
pub struct GatherPoint {
    pub sp: ShadingPoint,
    /// Normalised filter weight × specular-chain throughput: the pixel value is
    /// Σ strength ⊙ (light reflected at `sp` towards the viewer).
    pub strength: Rgb,
}

/// Everything one pixel's eye samples found.
#[derive(Clone, Debug, Default)]
pub struct PixelGather {
    pub points: Vec<GatherPoint>,
    /// Emission seen directly (and through specular chains), already weighted: it goes
    /// straight into the pixel.
    pub emitted: Rgb,
    /// Eye samples traced.
    pub samples: u32,
}

/// Adds what one eye sample found with normalised filter weight `w`: its emission goes into
/// the pixel, its shading point becomes a gather point of strength `w` × throughput. Volume
/// points along the eye ray (participating media) become gather points the same way.
pub fn push_eye_vertex(out: &mut PixelGather, eye: &EyeVertex, w: f32) {
    out.emitted += eye.emitted * w;
    // The surface point and the points sampled in media along the eye ray (their weights
    // carry the eye ray's transmittance and, for volume points, σ_s over the sampling pdf):
    // all are receivers of the same pixel, clustered together by the gather tree.
    for sp in eye.shading.iter().chain(&eye.volume) {
        let strength = sp.weight * w;
        if !strength.is_black() && strength.is_finite() {
            out.points.push(GatherPoint { sp: *sp, strength });
        }
    }
}

/// The gather points of pixel (`fx`, `fy`) of the full film from `spp` eye samples.
///
/// Sub-pixel positions are stratified over the filter's support around the pixel centre
/// (the pixel itself for `box`, ±radius for `tent` and `gaussian`), each weighted by the filter
/// and the weights normalised over the pixel's samples: the ratio Σ w L / Σ w converges to
/// what the film's splatting converges to. Lens positions use the same strata under an
/// independent permutation, time instants a third one over `scene.instants()`. Deterministic
/// for a given `rng` state, so the exact reference sees the same gather points.
pub fn gather_points(scene: &Scene, fx: usize, fy: usize, spp: u32, rng: &mut Rng) -> PixelGather {
    let mut eyes = Vec::with_capacity(spp as usize);
    let weight_sum = eye_samples(scene, fx, fy, spp, rng, |eye, w| eyes.push((eye, w)));
    let mut out = PixelGather {
        samples: spp.max(1),
        ..Default::default()
    };
    if weight_sum > 0.0 {
        for (eye, w) in &eyes {
            push_eye_vertex(&mut out, eye, w / weight_sum);
        }
    }
    out
}

/// The light pixel (`fx`, `fy`) sees directly, from `n` eye samples stratified as
/// [`gather_points`] does: emitters and the environment, straight or through specular chains
/// (a mirror's or a smooth coat's image of them), with nothing gathered. Emission needs eye
/// rays alone, so a pixel may take many more of these than gather points: a lamp's edge or a
/// map's mirror image is resolved by them, not by the gather points' few.
pub fn emission(scene: &Scene, fx: usize, fy: usize, n: u32, rng: &mut Rng) -> Rgb {
    let mut sum = Rgb::ZERO;
    let weight_sum = eye_samples(scene, fx, fy, n, rng, |eye, w| sum += eye.emitted * w);
    if !(weight_sum > 0.0) {
        return Rgb::ZERO;
    }
    sum * (1.0 / weight_sum)
}

/// `spp` stratified eye samples of pixel (`fx`, `fy`), each traced and handed to `each` with
/// its filter weight (samples of weight 0 are dropped); returns the sum of the weights.
fn eye_samples(
    scene: &Scene,
    fx: usize,
    fy: usize,
    spp: u32,
    rng: &mut Rng,
    mut each: impl FnMut(EyeVertex, f32),
) -> f32 {
    let spp = spp.max(1);
    let filter = scene.film.filter;
    let radius = filter.radius();
    let centre = Vec2::new(fx as f32 + 0.5, fy as f32 + 0.5);
    let lens_perm = permutation(spp, rng);
    let time_perm = permutation(spp, rng);
    let rooks = [permutation(spp, rng), permutation(spp, rng)];
    let instants = scene.instants().max(1);
    let mut weight_sum = 0.0f32;
    for s in 0..spp {
        let u = stratum(s, spp, &rooks[0], rng.next_2d());
        let offset = (u * 2.0 - Vec2::ONE) * radius;
        let w = filter.eval(offset.x, offset.y);
        let lens = stratum(lens_perm[s as usize], spp, &rooks[1], rng.next_2d());
        // Stratum of the shutter interval, then the instant it falls in.
        let t = (time_perm[s as usize] as f32 + rng.next_f32()) / spp as f32;
        let time = ((t * instants as f32) as u32).min(instants - 1);
        if !(w > 0.0) {
            continue;
        }
        let (ray, t_max) = scene.camera.generate_ray(centre + offset, lens);
        each(trace_eye(scene, ray, t_max, time, rng), w);
        weight_sum += w;
    }
    weight_sum
}
