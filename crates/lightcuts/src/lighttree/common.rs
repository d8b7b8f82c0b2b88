//! What both builders share: the per-light input records, leaf and interior node
//! construction (with the representative choice), normal-cone unions and the cluster metric.

use super::{LightNode, LightType, LEAF};
use crate::color::Rgb;
use crate::lights::{PointLights, VolumeLight};
use crate::math::sampling::Rng;
use crate::math::{Bounds3, Vec3};
use crate::media::Phase;

/// One light as the builders see it (40 bytes): its point in the tree's space (position, or
/// the unit direction towards a directional light), its normal (oriented lights; zero
/// otherwise), its intensity and its index in its type's list.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Prim {
    pub p: Vec3,
    pub n: Vec3,
    /// cos of the leaf cone's half-angle: 1 for an oriented light's normal; for omni lights the
    /// emission cone (a spot's cutoff, or -1 = every direction), so that clusters of spots know
    /// where they cannot shine.
    pub cos: f32,
    pub intensity: Rgb,
    pub id: u32,
}

impl Prim {
    /// The scalar intensity of the metric and of the representative choice: `Rgb::sum()`,
    /// with negative or non-finite values counted as 0.
    #[inline]
    pub fn weight(&self) -> f32 {
        weight(self.intensity)
    }
    pub fn leaf(&self) -> LightNode {
        LightNode {
            bounds: Bounds3::from_point(self.p),
            intensity: self.intensity,
            cone_axis: self.n,
            cone_cos: self.cos,
            rep: self.id,
            children: LEAF,
            count: 1,
        }
    }
}

/// Scalar intensity used throughout the tree: the channel sum, clamped to finite, ≥ 0.
#[inline]
pub(crate) fn weight(i: Rgb) -> f32 {
    let s = i.sum();
    if s.is_finite() && s > 0.0 {
        s
    } else {
        0.0
    }
}

/// The inputs of one type's tree.
pub(crate) fn prims(lights: &PointLights, kind: LightType) -> Vec<Prim> {
    match kind {
        LightType::Omni => lights
            .omni
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let (n, cos) = match &l.spot {
                    Some((axis, profile)) => match axis.try_normalize() {
                        Some(a) => (a, profile.cos_cutoff),
                        None => (Vec3::ZERO, -1.0),
                    },
                    None => (Vec3::ZERO, -1.0),
                };
                Prim {
                    p: l.position,
                    n,
                    cos,
                    intensity: l.intensity,
                    id: i as u32,
                }
            })
            .collect(),
        LightType::Oriented | LightType::Indirect => if kind == LightType::Oriented {
            &lights.oriented
        } else {
            &lights.indirect
        }
        .iter()
        .enumerate()
        .map(|(i, l)| Prim {
            p: l.position,
            n: l.normal.try_normalize().unwrap_or(Vec3::Z),
            cos: 1.0,
            intensity: l.intensity,
            id: i as u32,
        })
        .collect(),
        LightType::Directional => lights
            .directional
            .iter()
            .enumerate()
            .map(|(i, l)| Prim {
                p: (-l.direction).try_normalize().unwrap_or(Vec3::Z),
                n: Vec3::ZERO,
                cos: 1.0,
                intensity: l.intensity,
                id: i as u32,
            })
            .collect(),
        // The phase peak stands for the normal: the node's cone bounds where clusters scatter
        // most (isotropic lights all share +z, a point cone).
        LightType::Volume => lights
            .volume
            .iter()
            .enumerate()
            .map(|(i, l)| Prim {
                p: l.position,
                n: l.phase.peak(l.travel).try_normalize().unwrap_or(Vec3::Z),
                cos: 1.0,
                intensity: l.intensity,
                id: i as u32,
            })
            .collect(),
    }
}

/// The different phase functions among `lights` (a scene has a few media at most).
pub(crate) fn distinct_phases(lights: &[VolumeLight]) -> Vec<Phase> {
    let mut out: Vec<Phase> = Vec::new();
    for l in lights {
        if !out.contains(&l.phase) {
            out.push(l.phase);
        }
    }
    out
}

/// The instants of one type's lights (`PointLights::times`; empty without motion).
pub(crate) fn times(lights: &PointLights, kind: LightType) -> &[u32] {
    let t = &lights.times;
    match kind {
        LightType::Omni => &t.omni,
        LightType::Oriented => &t.oriented,
        LightType::Directional => &t.directional,
        LightType::Indirect => &t.indirect,
        LightType::Volume => &t.volume,
    }
}

/// Picks child `a`'s representative with probability w_a / (w_a + w_b), 50/50 only when
/// both weights are zero.
#[inline]
pub(crate) fn pick_rep(rep_a: u32, w_a: f32, rep_b: u32, w_b: f32, rng: &mut Rng) -> u32 {
    let total = w_a + w_b;
    let p_a = if total > 0.0 { w_a / total } else { 0.5 };
    if rng.next_f32() < p_a {
        rep_a
    } else {
        rep_b
    }
}

/// The parent of `a` and `b` (its `children` field is left to the caller).
pub(crate) fn combine(a: &LightNode, b: &LightNode, oriented: bool, rng: &mut Rng) -> LightNode {
    // Oriented lights: the normal cone. Omni lights: the emission cone (spots), which stays
    // unbounded (-1) as soon as an isotropic light joins. Directional lights: none.
    let has_cones = oriented || a.cone_cos < 1.0 || b.cone_cos < 1.0;
    let (cone_axis, cone_cos) = if has_cones {
        cone_union(a.cone_axis, a.cone_cos, b.cone_axis, b.cone_cos)
    } else {
        (Vec3::ZERO, 1.0)
    };
    LightNode {
        bounds: a.bounds.union(b.bounds),
        intensity: a.intensity + b.intensity,
        cone_axis,
        cone_cos,
        rep: pick_rep(a.rep, weight(a.intensity), b.rep, weight(b.intensity), rng),
        children: LEAF,
        count: a.count + b.count,
    }
}

/// Angular padding added to every merged cone so that rounding never leaves a normal outside.
const CONE_PAD: f32 = 2e-6;

#[inline]
fn acos_clamped(c: f32) -> f32 {
    c.clamp(-1.0, 1.0).acos()
}

/// Half-angle of the smallest cone (of the family used by [`cone_union`]) containing cones
/// (a, θa) and (b, θb); π when unbounded. Cheap: no axis is computed.
#[inline]
pub(crate) fn cone_union_angle(a: Vec3, theta_a: f32, b: Vec3, theta_b: f32) -> f32 {
    let theta_d = acos_clamped(a.dot(b));
    if theta_d + theta_b <= theta_a {
        return theta_a;
    }
    if theta_d + theta_a <= theta_b {
        return theta_b;
    }
    (0.5 * (theta_a + theta_d + theta_b) + CONE_PAD).min(std::f32::consts::PI)
}

/// A cone containing cones (a, cos_a) and (b, cos_b): its axis lies between the two in their
/// plane and its half-angle covers both (pbrt-v4's `Union`). cos = -1 when it exceeds π.
/// Computed in f64: near-antiparallel axes make the rotation ill-conditioned in f32.
pub(crate) fn cone_union(a: Vec3, cos_a: f32, b: Vec3, cos_b: f32) -> (Vec3, f32) {
    if cos_a <= -1.0 || cos_b <= -1.0 {
        return (a, -1.0);
    }
    let (ad, bd) = (a.as_dvec3(), b.as_dvec3());
    let theta_a = (cos_a as f64).clamp(-1.0, 1.0).acos();
    let theta_b = (cos_b as f64).clamp(-1.0, 1.0).acos();
    let theta_d = ad.dot(bd).clamp(-1.0, 1.0).acos();
    if theta_d + theta_b <= theta_a {
        return (a, cos_a);
    }
    if theta_d + theta_a <= theta_b {
        return (b, cos_b);
    }
    let theta_o = 0.5 * (theta_a + theta_d + theta_b) + CONE_PAD as f64;
    if theta_o >= std::f64::consts::PI {
        return (a, -1.0);
    }
    let theta_r = theta_o - theta_a;
    // Unit vector perpendicular to a, in the plane of a and b, towards b. For (nearly)
    // antiparallel axes what one projection leaves is mostly the inputs' rounding, which lies
    // along a (b = −a of an f32 unit vector whose |a|² is 1 − 6e-8 leaves 6e-8 · a): a second
    // projection removes it, and below 1e-6 any perpendicular will do (the pad covers it).
    // Taking that rounding for the direction turned the axis onto a itself, and a cone
    // around the one normal that left the other 180° outside (`cone_union_of_opposite_normals`).
    let u = bd - ad * ad.dot(bd);
    let u = u - ad * ad.dot(u);
    let u = if u.length_squared() > 1e-12 {
        u.normalize()
    } else {
        ad.any_orthonormal_vector()
    };
    let axis = (ad * theta_r.cos() + u * theta_r.sin()).normalize();
    (axis.as_vec3().normalize_or(a), theta_o.cos() as f32)
}

/// The geometric part of the metric: α² + c² (1 − cos β)².
#[inline]
pub(crate) fn geometric(diag2: f32, cone_cos: f32, c: f32) -> f32 {
    let k = 1.0 - cone_cos;
    diag2 + c * c * k * k
}
