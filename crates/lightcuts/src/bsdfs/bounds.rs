//! Material bounds M_ub for Lightcuts (§3): for a receiver's BSDF, an upper bound of
//! `eval(uv, to_view, wi)` over every unit `wi` whose direction lies in a box of
//! (non-normalised) vectors in the local shading frame.
//!
//! Built from cosine-over-a-box bounds ([`cos_bound`]): about +z for the cosine factors,
//! about the mirror direction of `to_view` and on the half-vector box for microfacet lobes
//! (θ_h ≥ angle(wi, mirror)/2, and h ∝ to_view + wi with wi in the box of unit directions),
//! then pushed through the exact shape of D (Beckmann is not monotone for α > 1/√2; GGX
//! rises for α > 1), with G ≤ G1(to_view) and the Fresnel term bounded over the range of
//! to_view·h that the box allows. Textured parameters are evaluated at `uv` (the bound is
//! per receiver).

use std::cell::RefCell;
use std::f32::consts::{FRAC_1_PI, PI};
use std::rc::Rc;

use super::fresnel::{fresnel_dielectric, fresnel_diffuse_reflectance};
use super::microfacet::{MicrofacetDistribution, MicrofacetType};
use super::plastic::rough_reflectance;
use super::principled::{clearcoat_alpha, gtr1, schlick_weight, smith_ggx1, tint, Principled};
use super::{Bsdf, Plastic, RoughConductor, RoughDielectric, RoughPlastic};
use crate::color::Rgb;
use crate::cuts::bounds::{cos_bound, cos_bound_z, to_local_box};
use crate::math::{Bounds3, Frame, Vec2, Vec3};

/// Relative margin applied to every non-zero glossy bound (f32 rounding of the exact
/// evaluation, whose D is very steep for small α).
const REL_MARGIN: f32 = 2e-5;

impl Bsdf {
    /// Upper bound (per channel) of eval(uv, to_view, wi) over every unit wi whose
    /// direction lies in `dirs`, a box of non-normalised vectors in the local shading frame.
    /// Delta lobes are excluded (as `eval` excludes them): smooth conductors and
    /// dielectrics give 0, smooth plastic its diffuse base only.
    pub fn eval_bound(&self, uv: Vec2, to_view: Vec3, dirs: &Bounds3) -> Rgb {
        if dirs.is_empty() {
            return Rgb::ZERO;
        }
        match self {
            Bsdf::Diffuse(b) => {
                if to_view.z <= 0.0 {
                    return Rgb::ZERO;
                }
                match clip_upper(dirs) {
                    Some(up) => b.reflectance.eval(uv) * (FRAC_1_PI * cos_bound_z(&up).max(0.0)),
                    None => Rgb::ZERO,
                }
            }
            Bsdf::TwoSided(b) => {
                if to_view.z > 0.0 {
                    b.front.eval_bound(uv, to_view, dirs)
                } else if to_view.z < 0.0 {
                    b.back.eval_bound(uv, flip(to_view), &flip_box(dirs))
                } else {
                    Rgb::ZERO
                }
            }
            Bsdf::Plastic(b) => plastic_bound(b, uv, to_view, dirs),
            Bsdf::RoughPlastic(b) => rough_plastic_bound(b, uv, to_view, dirs),
            Bsdf::RoughConductor(b) => rough_conductor_bound(b, uv, to_view, dirs),
            Bsdf::RoughDielectric(b) => rough_dielectric_bound(b, uv, to_view, dirs),
            Bsdf::Principled(b) => principled_bound(b, uv, to_view, dirs),
            Bsdf::Mask(m) => {
                m.nested.eval_bound(uv, to_view, dirs) * m.opacity.eval_1(uv).clamp(0.0, 1.0)
            }
            Bsdf::Blend(b) => {
                let w = b.weight.eval_1(uv).clamp(0.0, 1.0);
                b.first.eval_bound(uv, to_view, dirs) * (1.0 - w)
                    + b.second.eval_bound(uv, to_view, dirs) * w
            }
            Bsdf::Phase(p) => Rgb::splat(p.eval_bound(to_view, dirs)),
            Bsdf::Conductor(_) | Bsdf::Dielectric(_) | Bsdf::ThinDielectric(_) | Bsdf::Null => {
                Rgb::ZERO
            }
        }
    }
}

fn flip(v: Vec3) -> Vec3 {
    Vec3::new(v.x, v.y, -v.z)
}

fn flip_box(b: &Bounds3) -> Bounds3 {
    Bounds3 {
        min: Vec3::new(b.min.x, b.min.y, -b.max.z),
        max: Vec3::new(b.max.x, b.max.y, -b.min.z),
    }
}

/// The part of the box with z ≥ 0 (`None` if it has none with z > 0).
fn clip_upper(b: &Bounds3) -> Option<Bounds3> {
    if b.is_empty() || b.max.z <= 0.0 || b.max.z.is_nan() {
        return None;
    }
    Some(Bounds3 {
        min: Vec3::new(b.min.x, b.min.y, b.min.z.max(0.0)),
        max: b.max,
    })
}

/// Upper bound of the cosine with ±e_axis, by permuting the box so that the axis is z.
fn cos_bound_axis(b: &Bounds3, axis: usize, negative: bool) -> f32 {
    let perm = |v: Vec3| match axis {
        0 => Vec3::new(v.y, v.z, v.x),
        1 => Vec3::new(v.x, v.z, v.y),
        _ => v,
    };
    let (lo, hi) = if negative {
        (-b.max, -b.min)
    } else {
        (b.min, b.max)
    };
    cos_bound_z(&Bounds3 {
        min: perm(lo),
        max: perm(hi),
    })
}

/// A box containing every unit vector v/|v| for v in `b`.
fn unit_direction_box(b: &Bounds3) -> Bounds3 {
    if b.contains(Vec3::ZERO) {
        return Bounds3 {
            min: Vec3::splat(-1.0),
            max: Vec3::splat(1.0),
        };
    }
    let mut min = [0.0f32; 3];
    let mut max = [0.0f32; 3];
    for i in 0..3 {
        max[i] = cos_bound_axis(b, i, false).min(1.0);
        min[i] = (-cos_bound_axis(b, i, true)).max(-1.0);
    }
    Bounds3 {
        min: Vec3::from(min),
        max: Vec3::from(max),
    }
}

/// [lower, upper] bounds of the cosine between unit `v` and the directions of box `b`: the
/// upper bounds about v and about −v ([`cos_bound`]) from one rotation of the box, −v's
/// frame being v's with z negated.
fn cos_range(v: Vec3, b: &Bounds3) -> (f32, f32) {
    if b.is_empty() {
        return (1.0, -1.0);
    }
    if b.contains(Vec3::ZERO) {
        return (-1.0, 1.0);
    }
    let local = match v == Vec3::Z {
        true => *b,
        false => to_local_box(&Frame::from_normal(v), b),
    };
    let hi = cos_bound_z(&local).clamp(-1.0, 1.0);
    let lo = (-cos_bound_z(&flip_box(&local))).clamp(-1.0, 1.0);
    (lo, hi)
}

/// Range of to_view·h for the reflection half vector h of to_view and wi in `b`:
/// cos(θ/2) = sqrt((1 + cos θ)/2) with θ = angle(to_view, wi).
fn half_cos_range(wi: Vec3, b: &Bounds3) -> (f32, f32) {
    let (lo, hi) = cos_range(wi, b);
    (
        (0.5 * (1.0 + lo)).max(0.0).sqrt(),
        (0.5 * (1.0 + hi)).max(0.0).sqrt().min(1.0),
    )
}

/// Upper bound of h.z for h = normalize(wi + wo), wi (unit, upper) fixed, wo in `up`
/// (clipped to z ≥ 0). The minimum of two valid bounds: θ_h ≥ angle(wo, mirror(wi))/2
/// (reflections about h and about z differ by a rotation of 2θ_h), and the cosine bound of
/// the box wi + (unit directions of the box).
fn half_vector_cos_bound(wi: Vec3, up: &Bounds3) -> f32 {
    let r = Vec3::new(-wi.x, -wi.y, wi.z);
    let c_r = cos_bound(r, up).clamp(-1.0, 1.0);
    let via_mirror = (0.5 * (1.0 + c_r)).max(0.0).sqrt();
    let u = unit_direction_box(up);
    let h = Bounds3 {
        min: u.min + wi,
        max: u.max + wi,
    };
    let direct = cos_bound_z(&h);
    via_mirror.min(direct).min(1.0)
}

/// Upper bound of D(m) over every microfacet normal with m.z ≤ `cos_max` (and > 0).
fn d_bound(d: &MicrofacetDistribution, cos_max: f32) -> f32 {
    if cos_max <= 0.0 || cos_max.is_nan() {
        return 0.0;
    }
    let c = cos_max.min(1.0);
    // t = tan²θ_m; anisotropy: (x/α_u)² + (y/α_v)² ≥ (x² + y²)/α_max² = t cos²θ / α_max².
    let t_lo = ((1.0 - c * c).max(0.0) / (c * c)).max(0.0);
    let (au, av) = (d.alpha_u, d.alpha_v);
    let a_max = au.max(av);
    let inv_a2 = 1.0 / (a_max * a_max);
    let norm = 1.0 / (PI * au * av);
    let v = match d.kind {
        // D = (1+t)² exp(-t A) / (π α_u α_v), A ≥ 1/α²_max; peak at t = 2α²_max - 1.
        MicrofacetType::Beckmann => {
            let t = t_lo.max(2.0 * a_max * a_max - 1.0);
            (1.0 + t) * (1.0 + t) * (-t * inv_a2).exp() * norm
        }
        // D = ((1+t) / (1 + t A))² / (π α_u α_v): falls with t if α_max ≤ 1, else rises to
        // α²_max.
        MicrofacetType::Ggx => {
            let g = if inv_a2 >= 1.0 {
                (1.0 + t_lo) / (1.0 + t_lo * inv_a2)
            } else {
                a_max * a_max
            };
            g * g * norm
        }
    };
    v * (1.0 + REL_MARGIN)
}

/// Upper bound of G(wi, wo, m) ≤ G1(wi, m) ≤ G1 of wi alone.
fn g_bound(d: &MicrofacetDistribution, wi: Vec3) -> f32 {
    d.g1(wi, wi).min(1.0)
}

/// Upper bound of the dielectric Fresnel reflectance for a signed cosine whose magnitude
/// lies in [lo, hi] (`inside`: arriving from inside). F has a single shallow minimum in
/// |cos| (Brewster; for large η it dips just below F(0) near normal incidence) and rises to 1
/// at grazing or total internal reflection, so its maximum is at an end (tested below).
fn fresnel_dielectric_max(lo: f32, hi: f32, inside: bool, eta: f32) -> f32 {
    let f = |c: f32| {
        let c = c.clamp(0.0, 1.0);
        fresnel_dielectric(if inside { -c } else { c }, eta).r
    };
    // The margin covers f32 noise where F is flat (near normal incidence).
    (f(lo).max(f(hi)) + 1e-5).min(1.0)
}

/// Upper bound per channel of the conductor Fresnel term for cos in [lo, hi]: the largest of
/// the end points and 7 interior samples, plus a margin, capped at 1 (a conductor never
/// reflects more than everything). F is smooth with one shallow minimum (pseudo-Brewster),
/// so the samples catch its maximum; not a proof, checked densely in the tests.
fn fresnel_conductor_max(b: &RoughConductor, uv: Vec2, lo: f32, hi: f32) -> Rgb {
    let (lo, hi) = (lo.clamp(0.0, 1.0), hi.clamp(0.0, 1.0));
    let mut m = b.ior.fresnel(uv, lo);
    const N: usize = 8;
    for k in 1..=N {
        let c = lo + (hi - lo) * (k as f32 / N as f32);
        let f = b.ior.fresnel(uv, c);
        for i in 0..3 {
            m.0[i] = m.0[i].max(f.0[i]);
        }
    }
    m.map(|v| (v * 1.001 + 1e-4).min(1.0).max(v))
}

fn rough_conductor_bound(b: &RoughConductor, uv: Vec2, wi: Vec3, dirs: &Bounds3) -> Rgb {
    if wi.z <= 0.0 {
        return Rgb::ZERO;
    }
    let Some(up) = clip_upper(dirs) else {
        return Rgb::ZERO;
    };
    let d = b.roughness.at(uv);
    let dv = d_bound(&d, half_vector_cos_bound(wi, &up)) * g_bound(&d, wi);
    if dv == 0.0 {
        return Rgb::ZERO;
    }
    let (lo, hi) = half_cos_range(wi, &up);
    let f = fresnel_conductor_max(b, uv, lo, hi);
    b.specular_reflectance.eval(uv) * f * (dv / (4.0 * wi.z))
}

/// `principled`: the sum of its lobes' bounds. With c = cos θ_o ≤ c_max over the box and
/// to_view · h (= h · wo) in the half-vector range [h_lo, h_hi]:
/// - specular: its Fresnel term is linear in the Schlick weight w ∈ [w(h_hi), w(h_lo)], so
///   bounded at an end, times D over the half-vector cone and G ≤ G1(to_view);
/// - clearcoat: Schlick ≤ its value at h_lo, GTR1 (rising with cos θ_h) at the cone's
///   bound, G ≤ G1(to_view), times c_max;
/// - diffuse: f_diff ≤ (1 − F_i/2)(1 − F_o,min/2), f_retro nondecreasing in F_o ≤ 1 and in
///   R_r ≤ 2 roughness h_hi², so ≤ R_r,max (1 + F_i R_r,max); the flatness term
///   c · f_ss ≤ 1.25 (Fss_max c_max / (c_max + cos θ_i) + c_max / 2), Fss ≤ max(1, R_r,max/2)²;
/// - sheen: Schlick of h · wo ≤ its value at h_lo, times c_max;
/// - the glass lobe: its `roughdielectric`'s bound (refraction from the front; everything
///   from inside).
fn principled_bound(b: &Principled, uv: Vec2, wi: Vec3, dirs: &Bounds3) -> Rgb {
    if wi.z == 0.0 {
        return Rgb::ZERO;
    }
    let p = b.params(uv);
    let glass = Principled::glass_weight(&p);
    let through = if glass != 0.0 {
        let reflect = if wi.z < 0.0 { glass } else { 0.0 };
        rough_dielectric_bound(&b.glass(&p, reflect), uv, wi, dirs)
    } else {
        Rgb::ZERO
    };
    if wi.z < 0.0 {
        return through;
    }
    principled_front_bound(b, &p, wi, dirs) + through
}

/// [`principled_bound`]'s lobes above the surface (`wi` up).
fn principled_front_bound(
    b: &Principled,
    p: &super::principled::Params,
    wi: Vec3,
    dirs: &Bounds3,
) -> Rgb {
    let Some(up) = clip_upper(dirs) else {
        return Rgb::ZERO;
    };
    let c_max = cos_bound_z(&up).clamp(0.0, 1.0);
    if c_max <= 0.0 {
        return Rgb::ZERO;
    }
    let (h_lo, h_hi) = half_cos_range(wi, &up);
    let cos_h_max = half_vector_cos_bound(wi, &up);
    let mut total = Rgb::ZERO;
    // Main specular lobe.
    let d = Principled::distribution(p);
    let dv = d_bound(&d, cos_h_max) * g_bound(&d, wi);
    if dv > 0.0 {
        let f_max = fresnel_dielectric_max(h_lo, h_hi, false, b.eta);
        // The weight uses the refracted angle when η < 1: any w in [0, 1] then.
        let (w_lo, w_hi) = if b.eta > 1.0 {
            (schlick_weight(h_hi), schlick_weight(h_lo))
        } else {
            (0.0, 1.0)
        };
        let (a, c) = (
            b.fresnel_from(p, f_max, w_lo),
            b.fresnel_from(p, f_max, w_hi),
        );
        let f = Rgb(std::array::from_fn(|i| a.0[i].max(c.0[i])));
        total += f * (dv / (4.0 * wi.z));
    }
    // Clearcoat.
    if p.clearcoat > 0.0 {
        let f_cc = if b.eta > 1.0 {
            0.04 + 0.96 * schlick_weight(h_lo)
        } else {
            1.0
        };
        let d_cc = gtr1(
            clearcoat_alpha(p.clearcoat_gloss),
            cos_h_max.clamp(0.0, 1.0),
        );
        let g_cc = smith_ggx1(wi, wi, 0.25);
        total += Rgb::splat(p.clearcoat * 0.25 * f_cc * d_cc * g_cc * c_max);
    }
    let one_m = 1.0 - p.metallic;
    if one_m > 0.0 {
        let f_i = schlick_weight(wi.z);
        let f_o_min = schlick_weight(c_max);
        let f_diff = (1.0 - 0.5 * f_i) * (1.0 - 0.5 * f_o_min);
        let rr = 2.0 * p.roughness.max(0.0) * h_hi * h_hi;
        let f_retro = rr * (1.0 + f_i * rr);
        let plain = c_max * (f_diff + f_retro);
        let lobe = if p.flatness != 0.0 {
            let fss = (0.5 * rr).max(1.0).powi(2);
            let ss = 1.25 * (fss * c_max / (c_max + wi.z) + 0.5 * c_max);
            // Both terms are ≥ 0 (f_ss ≥ 5/8): a weight outside [0, 1] only drops one.
            let fl = p.flatness;
            ((1.0 - fl) * plain).max(0.0) + (fl * ss).max(0.0)
        } else {
            plain
        };
        let brdf = one_m * (1.0 - p.spec_trans);
        total += p.base * (brdf * FRAC_1_PI * lobe);
        if p.sheen > 0.0 {
            let c = tint(p.base);
            let sheen = Rgb(std::array::from_fn(|i| 1.0 + p.sheen_tint * (c.0[i] - 1.0)));
            total += sheen * (p.sheen * one_m * schlick_weight(h_lo) * c_max);
        }
    }
    total.map(|v| v.max(0.0) * (1.0 + REL_MARGIN) + 1e-7)
}

/// Mitsuba's coated-diffuse factor, as `plastic.rs` computes it.
fn coated_diffuse(rho: Rgb, fdr_int: f32, nonlinear: bool, inv_eta2: f32) -> Rgb {
    Rgb(std::array::from_fn(|i| {
        let denom = if nonlinear {
            1.0 - rho.0[i] * fdr_int
        } else {
            1.0 - fdr_int
        };
        rho.0[i] / denom * (inv_eta2 * FRAC_1_PI)
    }))
}

fn plastic_bound(b: &Plastic, uv: Vec2, wi: Vec3, dirs: &Bounds3) -> Rgb {
    let ci = wi.z;
    if ci <= 0.0 {
        return Rgb::ZERO;
    }
    let Some(up) = clip_upper(dirs) else {
        return Rgb::ZERO;
    };
    let c_hi = cos_bound_z(&up).clamp(0.0, 1.0);
    let f_i = fresnel_dielectric(ci, b.eta).r;
    // co (1 - F(co)) grows with co (F is non-increasing in co).
    let f_o = fresnel_dielectric(c_hi, b.eta).r;
    let fdr_int = fresnel_diffuse_reflectance(1.0 / b.eta);
    let inv_eta2 = 1.0 / (b.eta * b.eta);
    coated_diffuse(
        b.diffuse_reflectance.eval(uv),
        fdr_int,
        b.nonlinear,
        inv_eta2,
    ) * (c_hi * (1.0 - f_i) * (1.0 - f_o) * (1.0 + REL_MARGIN))
}

/// `roughplastic`'s load-time tables, recomputed here exactly as `RoughPlastic::new` does
/// (they are private to it) and cached per thread by (distribution, η).
struct PlasticTables {
    external_transmittance: Vec<f32>,
    internal_reflectance: f32,
    /// Range maxima of the pieces' bounds of c T(c) (piece i = [i/n, (i+1)/n]):
    /// `piece_max[k][i]` = max over pieces i .. i + 2^k (a sparse table, so that a bound over
    /// any range of cosines costs two look-ups instead of a pass over the table).
    piece_max: Vec<Vec<f32>>,
}

const TRANSMITTANCE_RES: usize = 64;

type TableKey = (bool, u32, u32, u32);

thread_local! {
    static TABLES: RefCell<Vec<(TableKey, Rc<PlasticTables>)>> = const { RefCell::new(Vec::new()) };
}

fn plastic_tables(d: &MicrofacetDistribution, eta: f32) -> Rc<PlasticTables> {
    let key = (
        d.kind == MicrofacetType::Ggx,
        d.alpha_u.to_bits(),
        d.alpha_v.to_bits(),
        eta.to_bits(),
    );
    TABLES.with(|t| {
        if let Some((_, v)) = t.borrow().iter().find(|(k, _)| *k == key) {
            return v.clone();
        }
        let mus: Vec<f32> = (0..TRANSMITTANCE_RES)
            .map(|i| (i as f32 / (TRANSMITTANCE_RES - 1) as f32).max(1e-6))
            .collect();
        let external_transmittance = mus
            .iter()
            .map(|&mu| 1.0 - rough_reflectance(d, mu, eta))
            .collect();
        let internal_reflectance = 2.0
            * mus
                .iter()
                .map(|&mu| rough_reflectance(d, mu, 1.0 / eta) * mu)
                .sum::<f32>()
            / TRANSMITTANCE_RES as f32;
        let mut v = PlasticTables {
            external_transmittance,
            internal_reflectance,
            piece_max: Vec::new(),
        };
        v.piece_max = v.sparse_piece_maxima();
        let v = Rc::new(v);
        let mut t = t.borrow_mut();
        if t.len() >= 64 {
            t.remove(0);
        }
        t.push((key, v.clone()));
        v
    })
}

impl PlasticTables {
    fn transmittance(&self, cos: f32) -> f32 {
        let x = cos.clamp(0.0, 1.0) * (TRANSMITTANCE_RES - 1) as f32;
        let i = (x as usize).min(TRANSMITTANCE_RES - 2);
        let w1 = x - i as f32;
        let t = &self.external_transmittance;
        (1.0 - w1) * t[i] + w1 * t[i + 1]
    }

    /// The bound of piece i over its whole interval (see [`Self::piece`]).
    fn sparse_piece_maxima(&self) -> Vec<Vec<f32>> {
        let pieces = TRANSMITTANCE_RES - 1;
        let mut levels = vec![(0..pieces)
            .map(|i| self.piece(i, 0.0, 1.0))
            .collect::<Vec<_>>()];
        let mut width = 1;
        while 2 * width <= pieces {
            let prev = &levels[levels.len() - 1];
            let next = (0..=pieces - 2 * width)
                .map(|i| prev[i].max(prev[i + width]))
                .collect();
            levels.push(next);
            width *= 2;
        }
        levels
    }

    /// Bound of c T(c) on piece i clipped to [lo, hi]: T is linear between table nodes, so
    /// c T(c) ≤ (the piece's top c) · (its larger end value); 0 where the piece lies above hi.
    fn piece(&self, i: usize, lo: f32, hi: f32) -> f32 {
        let n = (TRANSMITTANCE_RES - 1) as f32;
        let a = (i as f32 / n).max(lo);
        let b = ((i + 1) as f32 / n).min(hi);
        if a > hi {
            return 0.0;
        }
        b.max(a) * self.transmittance(a).max(self.transmittance(b))
    }

    /// max of c T(c) for c in [lo, hi]: the two end pieces clipped, the ones between from
    /// the sparse table.
    fn max_cos_transmittance(&self, lo: f32, hi: f32) -> f32 {
        let (lo, hi) = (lo.clamp(0.0, 1.0), hi.clamp(0.0, 1.0));
        let n = (TRANSMITTANCE_RES - 1) as f32;
        let first = ((lo * n) as usize).min(TRANSMITTANCE_RES - 2);
        let last = ((hi * n) as usize).clamp(first, TRANSMITTANCE_RES - 2);
        let mut best = self.piece(first, lo, hi).max(self.piece(last, lo, hi));
        if last > first + 1 {
            let (i, j) = (first + 1, last - 1);
            let k = (usize::BITS - 1 - (j - i + 1).leading_zeros()) as usize;
            let level = &self.piece_max[k];
            best = best.max(level[i]).max(level[j + 1 - (1 << k)]);
        }
        best
    }

    /// [`Self::max_cos_transmittance`] as one pass over every piece (the definition the
    /// sparse table must reproduce).
    #[cfg(test)]
    fn max_cos_transmittance_scan(&self, lo: f32, hi: f32) -> f32 {
        let (lo, hi) = (lo.clamp(0.0, 1.0), hi.clamp(0.0, 1.0));
        let n = (TRANSMITTANCE_RES - 1) as f32;
        let first = ((lo * n) as usize).min(TRANSMITTANCE_RES - 2);
        (first..TRANSMITTANCE_RES - 1)
            .map(|i| self.piece(i, lo, hi))
            .fold(0.0, f32::max)
    }
}

fn rough_plastic_bound(b: &RoughPlastic, uv: Vec2, wi: Vec3, dirs: &Bounds3) -> Rgb {
    let ci = wi.z;
    if ci <= 0.0 {
        return Rgb::ZERO;
    }
    let Some(up) = clip_upper(dirs) else {
        return Rgb::ZERO;
    };
    let d = &b.distribution;
    // Glossy coat.
    let dv = d_bound(d, half_vector_cos_bound(wi, &up)) * g_bound(d, wi);
    let spec = if dv > 0.0 {
        let (lo, hi) = half_cos_range(wi, &up);
        b.specular_reflectance.eval(uv)
            * (fresnel_dielectric_max(lo, hi, false, b.eta) * dv / (4.0 * ci))
    } else {
        Rgb::ZERO
    };
    // Diffuse base through the coat.
    let tables = plastic_tables(d, b.eta);
    let c_hi = cos_bound_z(&up).clamp(0.0, 1.0);
    // About −z: the box mirrored in z, about +z.
    let c_lo = (-cos_bound_z(&flip_box(&up))).clamp(0.0, 1.0);
    let inv_eta2 = 1.0 / (b.eta * b.eta);
    let diff = coated_diffuse(
        b.diffuse_reflectance.eval(uv),
        tables.internal_reflectance,
        b.nonlinear,
        inv_eta2,
    ) * (tables.transmittance(ci)
        * tables.max_cos_transmittance(c_lo, c_hi)
        * (1.0 + REL_MARGIN));
    spec + diff
}

fn rough_dielectric_bound(b: &RoughDielectric, uv: Vec2, wi: Vec3, dirs: &Bounds3) -> Rgb {
    let ci = wi.z;
    if ci == 0.0 {
        return Rgb::ZERO;
    }
    // Work with the viewer above: D and G are symmetric under mirroring both directions.
    let inside = ci < 0.0;
    let (wi, dirs) = if inside {
        (flip(wi), flip_box(dirs))
    } else {
        (wi, *dirs)
    };
    let eta = if inside { 1.0 / b.eta } else { b.eta };
    let d = b.roughness.at(uv);
    let g1 = g_bound(&d, wi);
    let mut total = Rgb::ZERO;
    // Reflection: wo on the viewer's side.
    if let Some(up) = clip_upper(&dirs) {
        let dv = d_bound(&d, half_vector_cos_bound(wi, &up)) * g1;
        if dv > 0.0 {
            let (lo, hi) = half_cos_range(wi, &up);
            let f = fresnel_dielectric_max(lo, hi, inside, b.eta);
            total += b.specular_reflectance.eval(uv) * (f * dv / (4.0 * wi.z));
        }
    }
    // Transmission: wo on the other side. With c = wi·wo and L = |wi + η wo|, eval is
    // (1 - F) D G |1 + η c| |c + η| / (|cos θ_i| L⁴).
    if let Some(down) = clip_upper(&flip_box(&dirs)).map(|b| flip_box(&b)) {
        let u = unit_direction_box(&down);
        let m = Bounds3 {
            min: wi + u.min * eta,
            max: wi + u.max * eta,
        };
        let mz = cos_bound_z(&m).max(cos_bound_z(&flip_box(&m)));
        let dv = d_bound(&d, mz) * g1;
        if dv > 0.0 {
            let (c_lo, c_hi) = cos_range(wi, &down);
            let p = |c: f32| ((1.0 + eta * c) * (c + eta)).abs();
            let num = p(c_lo).max(p(c_hi));
            let l2 = (1.0 + 2.0 * eta * c_lo + eta * eta).max((1.0 - eta) * (1.0 - eta));
            let v = dv * num / (wi.z * l2 * l2) * (1.0 + REL_MARGIN);
            total += b.specular_transmittance.eval(uv) * v;
        }
    }
    total
}

#[cfg(test)]
mod tests {
    //! Seeded-`Rng` property tests (no proptest): thousands of random boxes per variant,
    //! each checked at many unit directions inside it.
    use super::*;
    use crate::bsdfs::fresnel::reflect;
    use crate::bsdfs::{
        BlendBsdf, Conductor, ConductorIor, Diffuse, Mask, Roughness, ThinDielectric, TwoSided,
    };
    use crate::math::sampling::Rng;
    use crate::textures::Texture;

    fn unit(rng: &mut Rng) -> Vec3 {
        loop {
            let v = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - Vec3::ONE;
            let l = v.length_squared();
            if l > 1e-4 && l <= 1.0 {
                return v / l.sqrt();
            }
        }
    }

    /// The sparse-table maximum of c T(c) equals the scan over every piece, for random
    /// ranges (including empty-width, whole and single-piece ones) of several tables.
    #[test]
    fn plastic_cos_transmittance_maximum_matches_the_scan() {
        let mut rng = Rng::new(11, 2);
        for (ggx, alpha, eta) in [
            (true, 0.1f32, 1.49f32),
            (false, 0.3, 1.33),
            (true, 0.6, 2.0),
        ] {
            let d = MicrofacetDistribution {
                kind: if ggx {
                    MicrofacetType::Ggx
                } else {
                    MicrofacetType::Beckmann
                },
                alpha_u: alpha,
                alpha_v: alpha,
            };
            let t = plastic_tables(&d, eta);
            let mut ranges = vec![(0.0f32, 1.0f32), (0.5, 0.5), (0.0, 0.0), (1.0, 1.0)];
            for _ in 0..2000 {
                let (a, b) = (rng.next_f32(), rng.next_f32());
                ranges.push((a.min(b), a.max(b)));
                ranges.push((a, (a + 0.01 * b).min(1.0)));
            }
            for (lo, hi) in ranges {
                let (fast, scan) = (
                    t.max_cos_transmittance(lo, hi),
                    t.max_cos_transmittance_scan(lo, hi),
                );
                assert_eq!(fast, scan, "{lo} .. {hi}");
            }
        }
    }

    /// `cos_range` brackets the cosine between v and every direction of the box (both
    /// ends from one rotation of the box), including v = ±z and boxes near the origin.
    #[test]
    fn cos_range_brackets_every_direction_in_the_box() {
        let mut rng = Rng::new(21, 4);
        for i in 0..5_000 {
            let v = match i % 7 {
                0 => Vec3::Z,
                1 => -Vec3::Z,
                _ => unit(&mut rng),
            };
            let (a, b) = (
                unit(&mut rng) * 2.0,
                unit(&mut rng) * (0.05 + rng.next_f32()),
            );
            let bx = Bounds3 {
                min: a.min(a + b),
                max: a.max(a + b),
            };
            let (lo, hi) = cos_range(v, &bx);
            for _ in 0..20 {
                let t = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
                let p = bx.min + (bx.max - bx.min) * t;
                if p.length_squared() < 1e-12 {
                    continue;
                }
                let c = v.dot(p.normalize());
                assert!(
                    lo <= c + 1e-5 && c <= hi + 1e-5,
                    "{v:?} {bx:?} {p:?}: {c} not in {lo}..{hi}"
                );
            }
        }
    }

    fn upper(rng: &mut Rng) -> Vec3 {
        let mut v = unit(rng);
        v.z = v.z.abs().max(1e-3);
        v.normalize()
    }

    fn rgb(rng: &mut Rng, lo: f32, hi: f32) -> Rgb {
        Rgb::new(
            lo + (hi - lo) * rng.next_f32(),
            lo + (hi - lo) * rng.next_f32(),
            lo + (hi - lo) * rng.next_f32(),
        )
    }

    fn c(v: Rgb) -> Texture {
        Texture::Constant(v)
    }

    fn alpha(rng: &mut Rng) -> f32 {
        0.05 + 0.95 * rng.next_f32()
    }

    fn kind(rng: &mut Rng) -> MicrofacetType {
        if rng.next_u32() % 2 == 0 {
            MicrofacetType::Beckmann
        } else {
            MicrofacetType::Ggx
        }
    }

    fn roughness(rng: &mut Rng) -> Roughness {
        let au = alpha(rng);
        let av = if rng.next_u32() % 2 == 0 {
            au
        } else {
            alpha(rng)
        };
        Roughness {
            kind: kind(rng),
            alpha_u: c(Rgb::splat(au)),
            alpha_v: c(Rgb::splat(av)),
            sample_visible: true,
        }
    }

    fn rough_conductor(rng: &mut Rng) -> Bsdf {
        let ior = if rng.next_u32() % 4 == 0 {
            ConductorIor {
                eta: c(Rgb::ZERO),
                k: c(Rgb::ONE),
            }
        } else {
            ConductorIor {
                eta: c(rgb(rng, 0.05, 3.0)),
                k: c(rgb(rng, 0.0, 6.0)),
            }
        };
        Bsdf::RoughConductor(RoughConductor {
            ior,
            specular_reflectance: c(rgb(rng, 0.2, 1.0)),
            roughness: roughness(rng),
        })
    }

    fn eta(rng: &mut Rng) -> f32 {
        if rng.next_u32() % 4 == 0 {
            0.4 + 0.5 * rng.next_f32()
        } else {
            1.1 + 1.5 * rng.next_f32()
        }
    }

    /// Every variant with random parameters (nested ones pick non-nesting variants).
    fn random_bsdf(rng: &mut Rng, which: u32) -> Bsdf {
        match which {
            0 => Bsdf::Diffuse(Diffuse {
                reflectance: c(rgb(rng, 0.0, 1.0)),
            }),
            1 => Bsdf::Plastic(Plastic::new(
                c(rgb(rng, 0.0, 1.0)),
                None,
                eta(rng),
                rng.next_u32() % 2 == 0,
            )),
            2 => {
                let a = alpha(rng);
                Bsdf::RoughPlastic(RoughPlastic::new(
                    c(rgb(rng, 0.0, 1.0)),
                    c(rgb(rng, 0.3, 1.0)),
                    MicrofacetDistribution::isotropic(kind(rng), a),
                    // Table building is slow: a few fixed IORs (cached per distribution).
                    [1.49, 1.2, 2.0][(rng.next_u32() % 3) as usize],
                    rng.next_u32() % 2 == 0,
                ))
            }
            3 => rough_conductor(rng),
            4 => Bsdf::RoughDielectric(RoughDielectric {
                eta: eta(rng),
                specular_reflectance: c(rgb(rng, 0.3, 1.0)),
                specular_transmittance: c(rgb(rng, 0.3, 1.0)),
                roughness: roughness(rng),
            }),
            5 => {
                let (wf, wb) = (rng.next_u32() % 4, rng.next_u32() % 4);
                let f = random_bsdf(rng, wf);
                let b = random_bsdf(rng, wb);
                Bsdf::TwoSided(Box::new(TwoSided { front: f, back: b }))
            }
            6 => {
                let (o, w) = (rng.next_f32(), rng.next_u32() % 5);
                Bsdf::Mask(Box::new(Mask {
                    opacity: c(Rgb::splat(o)),
                    nested: random_bsdf(rng, w),
                }))
            }
            7 => {
                let (wt, w1, w2) = (rng.next_f32(), rng.next_u32() % 5, rng.next_u32() % 5);
                let first = random_bsdf(rng, w1);
                let second = random_bsdf(rng, w2);
                Bsdf::Blend(Box::new(BlendBsdf {
                    weight: c(Rgb::splat(wt)),
                    first,
                    second,
                }))
            }
            8 => Bsdf::Conductor(Conductor {
                ior: ConductorIor {
                    eta: c(Rgb::ZERO),
                    k: c(Rgb::ONE),
                },
                specular_reflectance: c(Rgb::ONE),
            }),
            10 => {
                let mut f = || c(Rgb::splat(rng.next_f32()));
                let (roughness, anisotropic, metallic, spec_tint) = (f(), f(), f(), f());
                let (sheen, sheen_tint, flatness, clearcoat, clearcoat_gloss) =
                    (f(), f(), f(), f(), f());
                let spec_trans = f();
                // Half the cases without the glass lobe (one-sided).
                let spec_trans = match rng.next_u32() % 2 {
                    0 => spec_trans,
                    _ => c(Rgb::ZERO),
                };
                Bsdf::Principled(Box::new(Principled {
                    base_color: c(rgb(rng, 0.0, 1.0)),
                    roughness,
                    anisotropic,
                    metallic,
                    spec_tint,
                    sheen,
                    sheen_tint,
                    flatness,
                    clearcoat,
                    clearcoat_gloss,
                    spec_trans,
                    eta: eta(rng),
                }))
            }
            _ => Bsdf::ThinDielectric(ThinDielectric {
                eta: 1.5,
                specular_reflectance: c(Rgb::ONE),
                specular_transmittance: c(Rgb::ONE),
            }),
        }
    }

    /// Boxes of directions: around the mirror direction (the glossy peak), the normal, or
    /// anywhere; tiny to huge, straddling the horizon, below it, containing the origin.
    fn random_dirs(rng: &mut Rng, to_view: Vec3) -> Bounds3 {
        let centre = match rng.next_u32() % 4 {
            0 => reflect(to_view),
            1 => Vec3::Z,
            2 => -to_view,
            _ => unit(rng),
        };
        let jitter = [0.0f32, 0.05, 0.3][(rng.next_u32() % 3) as usize];
        let centre = (centre + unit(rng) * jitter).normalize_or_zero();
        let dist = [1.0f32, 3.0, 0.3][(rng.next_u32() % 3) as usize];
        let size = [1e-4f32, 0.02, 0.2, 1.0, 3.0][(rng.next_u32() % 5) as usize] * dist;
        let half = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * size;
        Bounds3 {
            min: centre * dist - half,
            max: centre * dist + half,
        }
    }

    fn check_variant(which: u32, cases: usize, seed: u64) {
        let mut rng = Rng::new(seed, which as u64);
        let uv = Vec2::new(0.3, 0.7);
        let mut positive = 0usize;
        for case in 0..cases {
            let b = random_bsdf(&mut rng, which);
            for _ in 0..4 {
                let to_view = if rng.next_u32() % 4 == 0 {
                    -upper(&mut rng)
                } else {
                    upper(&mut rng)
                };
                let dirs = random_dirs(&mut rng, to_view);
                let bound = b.eval_bound(uv, to_view, &dirs);
                for _ in 0..24 {
                    let t = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
                    let v = dirs.min + (dirs.max - dirs.min) * t;
                    if v.length_squared() < 1e-12 {
                        continue;
                    }
                    let wo = v.normalize();
                    let e = b.eval(uv, to_view, wo);
                    for ch in 0..3 {
                        if e.0[ch] > 0.0 {
                            positive += 1;
                        }
                        assert!(
                            e.0[ch] <= bound.0[ch] * (1.0 + 1e-4),
                            "case {case}: {b:?}\nview {to_view:?} dirs {dirs:?} wo {wo:?}\n\
                             channel {ch}: eval {} > bound {}",
                            e.0[ch],
                            bound.0[ch]
                        );
                    }
                }
            }
        }
        // Non-delta variants must actually have been exercised with non-zero values.
        if which < 8 || which == 10 {
            assert!(positive > cases * 10, "{which}: {positive}");
        }
    }

    #[test]
    fn diffuse_bound_holds() {
        check_variant(0, 3_000, 1);
    }
    #[test]
    fn plastic_bound_holds() {
        check_variant(1, 3_000, 2);
    }
    #[test]
    fn rough_plastic_bound_holds() {
        check_variant(2, 2_000, 3);
    }
    #[test]
    fn rough_conductor_bound_holds() {
        check_variant(3, 4_000, 4);
    }
    #[test]
    fn rough_dielectric_bound_holds() {
        check_variant(4, 4_000, 5);
    }
    #[test]
    fn principled_bound_holds() {
        check_variant(10, 4_000, 11);
    }
    #[test]
    fn twosided_mask_blend_bounds_hold() {
        check_variant(5, 1_500, 6);
        check_variant(6, 1_500, 7);
        check_variant(7, 1_500, 8);
    }
    #[test]
    fn delta_only_bounds_are_zero() {
        check_variant(8, 200, 9);
        check_variant(9, 200, 10);
        let mut rng = Rng::new(1, 1);
        let b = random_bsdf(&mut rng, 8);
        let d = Bounds3 {
            min: Vec3::splat(-1.0),
            max: Vec3::splat(1.0),
        };
        assert_eq!(b.eval_bound(Vec2::ZERO, Vec3::Z, &d), Rgb::ZERO);
    }

    #[test]
    fn diffuse_bound_is_tight_for_a_tiny_box() {
        let b = Bsdf::Diffuse(Diffuse {
            reflectance: c(Rgb::new(0.2, 0.5, 0.9)),
        });
        let mut rng = Rng::new(5, 5);
        for _ in 0..1000 {
            let mut d = upper(&mut rng);
            d.z = d.z.max(0.01);
            let d = d.normalize();
            let v = upper(&mut rng);
            let bx = Bounds3 {
                min: d * 2.0 - Vec3::splat(1e-5),
                max: d * 2.0 + Vec3::splat(1e-5),
            };
            let bound = b.eval_bound(Vec2::ZERO, v, &bx);
            let exact = b.eval(Vec2::ZERO, v, d);
            for ch in 0..3 {
                assert!(bound.0[ch] >= exact.0[ch], "{d:?}");
                assert!(
                    bound.0[ch] <= exact.0[ch] * 1.01 + 1e-6,
                    "{d:?} {bound:?} {exact:?}"
                );
            }
        }
    }

    #[test]
    fn glossy_bounds_are_reasonably_tight_at_the_peak() {
        // Normal view, tiny box at the mirror direction: D, F and G are all at their values
        // there, so the bound is the exact value up to G(wo) and the box width.
        let mut rng = Rng::new(8, 8);
        for k in [MicrofacetType::Beckmann, MicrofacetType::Ggx] {
            for a in [0.05f32, 0.2, 0.6] {
                let b = Bsdf::RoughConductor(RoughConductor {
                    ior: ConductorIor {
                        eta: c(Rgb::new(0.2, 0.9, 1.1)),
                        k: c(Rgb::new(3.9, 2.4, 2.2)),
                    },
                    specular_reflectance: c(Rgb::ONE),
                    roughness: Roughness {
                        kind: k,
                        alpha_u: c(Rgb::splat(a)),
                        alpha_v: c(Rgb::splat(a)),
                        sample_visible: true,
                    },
                });
                for _ in 0..50 {
                    let mut v = upper(&mut rng);
                    v.z = v.z.max(0.5);
                    let v = v.normalize();
                    let r = reflect(v);
                    let bx = Bounds3 {
                        min: r - Vec3::splat(1e-4),
                        max: r + Vec3::splat(1e-4),
                    };
                    let bound = b.eval_bound(Vec2::ZERO, v, &bx);
                    let exact = b.eval(Vec2::ZERO, v, r);
                    for ch in 0..3 {
                        let ratio = bound.0[ch] / exact.0[ch];
                        assert!((1.0..1.3).contains(&ratio), "{k:?} {a} {v:?}: {ratio}");
                    }
                }
            }
        }
    }

    #[test]
    fn boxes_below_the_horizon_give_zero_for_one_sided_bsdfs() {
        let mut rng = Rng::new(4, 4);
        for which in [0u32, 1, 2, 3] {
            for _ in 0..200 {
                let b = random_bsdf(&mut rng, which);
                let d = -upper(&mut rng);
                let bx = Bounds3 {
                    min: d - Vec3::new(0.3, 0.3, 0.0),
                    max: d + Vec3::new(0.3, 0.3, 0.0),
                }
                .union_point(Vec3::new(d.x, d.y, 0.0));
                let bound = b.eval_bound(Vec2::ZERO, upper(&mut rng), &bx);
                assert_eq!(bound, Rgb::ZERO, "{which}");
                // And the viewer below the surface sees nothing of a one-sided BSDF.
                let all = Bounds3 {
                    min: Vec3::splat(-1.0),
                    max: Vec3::splat(1.0),
                };
                assert_eq!(b.eval_bound(Vec2::ZERO, -upper(&mut rng), &all), Rgb::ZERO);
            }
        }
    }

    #[test]
    fn half_vector_angle_is_at_least_half_the_angle_to_the_mirror_direction() {
        let mut rng = Rng::new(12, 1);
        for _ in 0..100_000 {
            let wi = upper(&mut rng);
            let wo = unit(&mut rng);
            let s = wi + wo;
            if s.length_squared() < 1e-6 {
                continue;
            }
            let h = s.normalize();
            let theta_h = h.z.clamp(-1.0, 1.0).acos();
            let to_mirror = wo.dot(reflect(wi)).clamp(-1.0, 1.0).acos();
            assert!(theta_h >= 0.5 * to_mirror - 1e-3, "{wi:?} {wo:?}");
        }
    }

    #[test]
    fn dielectric_fresnel_max_bounds_every_cosine_in_the_range() {
        // fresnel_dielectric_max takes the larger end value: F must be quasi-convex in cos.
        let mut rng = Rng::new(6, 6);
        for _ in 0..4_000 {
            let eta = 0.3 + 4.0 * rng.next_f32();
            let inside = rng.next_u32() % 2 == 0;
            let (a, b) = (rng.next_f32(), rng.next_f32());
            let (lo, hi) = (a.min(b), a.max(b));
            let bound = fresnel_dielectric_max(lo, hi, inside, eta);
            for k in 0..=200 {
                let c = lo + (hi - lo) * k as f32 / 200.0;
                let f = fresnel_dielectric(if inside { -c } else { c }, eta).r;
                assert!(
                    f <= bound,
                    "eta {eta} inside {inside} [{lo}, {hi}] at {c}: {f} > {bound}"
                );
            }
        }
    }

    #[test]
    fn plastic_cos_times_transmission_peaks_at_the_largest_cosine() {
        // plastic_bound bounds co (1 - F(co)) over co ≤ c_hi by its value at c_hi.
        for i in 0..400 {
            let eta = 0.3 + 4.0 * i as f32 / 400.0;
            let g = |c: f32| c * (1.0 - fresnel_dielectric(c, eta).r);
            let mut run_max = 0.0f32;
            for k in 0..=2000 {
                let c = k as f32 / 2000.0;
                run_max = run_max.max(g(c));
                assert!(run_max <= g(c) * (1.0 + REL_MARGIN), "eta {eta} cos {c}");
            }
        }
    }

    #[test]
    fn conductor_fresnel_max_bounds_every_cosine_in_the_range() {
        let mut rng = Rng::new(9, 9);
        for _ in 0..3_000 {
            let Bsdf::RoughConductor(b) = rough_conductor(&mut rng) else {
                unreachable!()
            };
            let (x, y) = (rng.next_f32(), rng.next_f32());
            let (lo, hi) = if rng.next_u32() % 3 == 0 {
                // Narrow ranges near grazing, where F varies fastest.
                (0.05 * x.min(y), 0.05 * x.max(y))
            } else {
                (x.min(y), x.max(y))
            };
            let bound = fresnel_conductor_max(&b, Vec2::ZERO, lo, hi);
            for k in 0..=400 {
                let c = lo + (hi - lo) * k as f32 / 400.0;
                let f = b.ior.fresnel(Vec2::ZERO, c);
                for ch in 0..3 {
                    assert!(
                        f.0[ch] <= bound.0[ch],
                        "[{lo}, {hi}] at {c}: {f:?} > {bound:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn d_bound_holds_for_every_normal_below_the_cap() {
        let mut rng = Rng::new(3, 3);
        for _ in 0..2_000 {
            let (au, av) = (0.02 + 1.5 * rng.next_f32(), 0.02 + 1.5 * rng.next_f32());
            let d = MicrofacetDistribution::new(kind(&mut rng), au, av);
            let cap = rng.next_f32();
            let b = d_bound(&d, cap);
            for _ in 0..50 {
                let m = upper(&mut rng);
                if m.z <= cap {
                    assert!(d.d(m) <= b, "{d:?} cap {cap} {m:?}: {} > {b}", d.d(m));
                }
            }
        }
    }
}
