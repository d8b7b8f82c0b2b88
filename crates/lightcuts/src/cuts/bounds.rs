//! Geometric bounds of a light cluster seen from a receiver point (Lightcuts §3): upper
//! bounds on G over every light a node may contain, and the cosine-over-a-box bound they
//! (and the material bounds in `bsdfs::bounds`) are built on.
//!
//! Every function here returns an *upper* bound: a value ever smaller than the true one
//! would break the cut's error guarantee, so rounding is absorbed by tiny margins.

use crate::lighttree::{LightNode, LightTree, LightType};
use crate::math::{Bounds3, Frame, Vec3};
use crate::media::Phase;

/// Absolute margin added to cosine bounds to absorb f32 rounding (the frame rotation and the
/// normalisations done by the exact evaluations).
const COS_MARGIN: f32 = 1e-6;

/// Upper bound on cos(angle) between unit `axis` and any non-zero vector in box `b` (vectors
/// need not be unit). 1 if b contains the origin. Rotates the box into a frame whose z is
/// `axis` (AABB of the 8 rotated corners), then z_max / sqrt(x²_min + y²_min + z²_max) with
/// x²_min = 0 when the box straddles x = 0 (same for y); when z_max ≤ 0, the largest (least
/// negative) value z_max / sqrt(x²_maxabs + y²_maxabs + z_max²). An empty box gives -1
/// (there is no vector to bound).
pub fn cos_bound(axis: Vec3, b: &Bounds3) -> f32 {
    if b.is_empty() {
        return -1.0;
    }
    if b.contains(Vec3::ZERO) {
        return 1.0;
    }
    if axis == Vec3::Z {
        return cos_bound_z(b);
    }
    let local = to_local_box(&Frame::from_normal(axis), b);
    cos_bound_z(&local)
}

/// [`cos_bound`] about +z for a box already expressed in the axis' frame (no rotation).
pub fn cos_bound_z(b: &Bounds3) -> f32 {
    if b.is_empty() {
        return -1.0;
    }
    let zmax = b.max.z;
    let sq_min = |lo: f32, hi: f32| {
        if lo <= 0.0 && hi >= 0.0 {
            0.0
        } else {
            let m = lo.abs().min(hi.abs());
            m * m
        }
    };
    let sq_max = |lo: f32, hi: f32| {
        let m = lo.abs().max(hi.abs());
        m * m
    };
    let c = if zmax > 0.0 {
        let r2 = sq_min(b.min.x, b.max.x) + sq_min(b.min.y, b.max.y);
        zmax / (r2 + zmax * zmax).sqrt()
    } else {
        let r2 = sq_max(b.min.x, b.max.x) + sq_max(b.min.y, b.max.y);
        let den = (r2 + zmax * zmax).sqrt();
        if den > 0.0 {
            zmax / den
        } else {
            // Only the zero vector: nothing to bound, any value is valid.
            1.0
        }
    };
    (c + COS_MARGIN).min(1.0)
}

/// The box of (unnormalised) directions from receiver x towards the node's lights:
/// node.bounds − x for omni/oriented; node.bounds itself (unit directions) for directional.
pub fn direction_box(kind: LightType, node: &LightNode, x: Vec3) -> Bounds3 {
    match kind {
        LightType::Omni | LightType::Oriented | LightType::Indirect | LightType::Volume => {
            if node.bounds.is_empty() {
                Bounds3::EMPTY
            } else {
                Bounds3 {
                    min: node.bounds.min - x,
                    max: node.bounds.max - x,
                }
            }
        }
        LightType::Directional => node.bounds,
    }
}

/// Upper bound on G over every light the node may contain, seen from x. Omni: 1/d²_min
/// (d_min = distance from x to the box; +inf if x is inside; spot falloff ≤ 1). Oriented:
/// cos-bound of φ / d²_min, where the angle between the cone axis and vectors x − y (y in
/// box) is bounded by [`cos_bound`], then widened by the cone half-angle β
/// (cos(max(0, θ_min − β)), 0 if ≥ π/2). Directional: 1. Volume: ∞, since the node does not
/// know its lights' phase functions (the tree does: [`light_bound`]).
pub fn geometric_bound(kind: LightType, node: &LightNode, x: Vec3) -> f32 {
    match kind {
        LightType::Volume => f32::INFINITY,
        LightType::Directional => 1.0,
        LightType::Omni => {
            if node.bounds.is_empty() {
                return 0.0;
            }
            // Spots: if every direction from the lights to x lies outside the cone that holds
            // all their emission cones, none of them shines on x (falloff is 0 there).
            if node.cone_cos > -1.0 && node.cone_axis != Vec3::ZERO {
                let towards_x = Bounds3 {
                    min: x - node.bounds.max,
                    max: x - node.bounds.min,
                };
                if cos_bound(node.cone_axis, &towards_x) < node.cone_cos {
                    return 0.0;
                }
            }
            inv_dist2(node, x)
        }
        // Without the clamp: also an upper bound on clamped VPLs (clamping only lowers G).
        LightType::Oriented | LightType::Indirect => clamped_oriented_bound(node, x, 0.0),
    }
}

/// Upper bound on the clamped G = max(0, cos φ) / max(d², min_dist2) of every oriented light
/// in the node (min_dist2 = 0: the exact G): the cosine bound over 1 / max(d²_min, min_dist2),
/// since every light's d² ≥ d²_min (distance from x to the box). Finite whenever min_dist2 > 0,
/// even with x inside the box: a VPL cluster next to the receiver need not be refined to its
/// leaves.
pub fn clamped_oriented_bound(node: &LightNode, x: Vec3, min_dist2: f32) -> f32 {
    if node.bounds.is_empty() {
        return 0.0;
    }
    let c = oriented_cos_bound(node, x);
    if c <= 0.0 {
        return 0.0;
    }
    let d2 = node.bounds.distance_squared(x).max(min_dist2);
    if d2 > 0.0 {
        // Relative margin: the exact evaluation rounds its own d² differently.
        c * (1.0 + 1e-6) / d2
    } else {
        f32::INFINITY
    }
}

/// Upper bound on G over every light of node `index` of tree `t` seen from x, with the
/// indirect lights' clamp `min_dist2` (`PointLights::indirect_min_dist2`): what the cuts use.
pub fn light_bound(t: &LightTree, node: &LightNode, x: Vec3, min_dist2: f32) -> f32 {
    match t.kind {
        LightType::Indirect => clamped_oriented_bound(node, x, min_dist2),
        LightType::Volume => volume_bound(node, x, min_dist2, &t.phases),
        kind => geometric_bound(kind, node, x),
    }
}

/// Upper bound on the clamped G = p / max(d², min_dist2) of every volume light in the node
/// (`lights::VolumeLight`), whose phase functions are among `phases`: the largest
/// [`Phase::bound_within`] at the cosine bound between the cone of phase peaks and the
/// directions y → x (the peak cone widened as for oriented lights, here keeping negative
/// cosines, since phase functions do not vanish behind), over 1 / max(d²_min, min_dist2).
pub fn volume_bound(node: &LightNode, x: Vec3, min_dist2: f32, phases: &[Phase]) -> f32 {
    if node.bounds.is_empty() || phases.is_empty() {
        return 0.0;
    }
    let c = cone_cos_bound(node, x);
    let p = phases
        .iter()
        .map(|ph| ph.bound_within(c))
        .fold(0.0f32, f32::max);
    let d2 = node.bounds.distance_squared(x).max(min_dist2);
    if d2 > 0.0 {
        // Relative margin: the exact evaluation rounds its own p and d² differently.
        p * (1.0 + 1e-5) / d2
    } else {
        f32::INFINITY
    }
}

fn inv_dist2(node: &LightNode, x: Vec3) -> f32 {
    let d2 = node.bounds.distance_squared(x);
    if d2 > 0.0 {
        // Relative margin: the exact evaluation rounds its own d² differently.
        (1.0 + 1e-6) / d2
    } else {
        f32::INFINITY
    }
}

/// Upper bound on max(0, cos φ) over the node's oriented lights, φ the angle between a
/// light's normal and x − y.
fn oriented_cos_bound(node: &LightNode, x: Vec3) -> f32 {
    let c = cone_cos_bound(node, x);
    if c <= 0.0 {
        0.0
    } else {
        c
    }
}

/// Upper bound on cos φ (in [−1, 1]) over the node's lights, φ the angle between a light's
/// direction in the node's cone and x − y, y in the box.
fn cone_cos_bound(node: &LightNode, x: Vec3) -> f32 {
    let cos_beta = node.cone_cos;
    if cos_beta <= -1.0 || node.cone_axis == Vec3::ZERO {
        return 1.0;
    }
    // Vectors from the lights to the receiver: x − y, y in the box.
    let from_lights = Bounds3 {
        min: x - node.bounds.max,
        max: x - node.bounds.min,
    };
    let c = cos_bound(node.cone_axis, &from_lights).clamp(-1.0, 1.0);
    let cb = cos_beta.min(1.0);
    if c >= cb {
        // θ_min ≤ β: some normal in the cone may point straight at x.
        return 1.0;
    }
    // cos(θ − β) for θ ≥ β, both in [0, π]; the margin absorbs rounding.
    let s = (1.0 - c * c).max(0.0).sqrt();
    let sb = (1.0 - cb * cb).max(0.0).sqrt();
    let v = c * cb + s * sb;
    (v + COS_MARGIN).clamp(-1.0, 1.0)
}

/// A world-space box of vectors expressed in a local frame (AABB of the 8 rotated corners).
pub fn to_local_box(frame: &Frame, b: &Bounds3) -> Bounds3 {
    if b.is_empty() {
        return Bounds3::EMPTY;
    }
    // Per output axis, the extremes of a linear function over a box are found per input
    // component (same as rotating the 8 corners, in 9 products instead of 24).
    let rows = [frame.s, frame.t, frame.n];
    let mut min = [0.0f32; 3];
    let mut max = [0.0f32; 3];
    for (k, r) in rows.iter().enumerate() {
        let (mut lo, mut hi) = (0.0f32, 0.0f32);
        for i in 0..3 {
            let a = r[i] * b.min[i];
            let c = r[i] * b.max[i];
            lo += a.min(c);
            hi += a.max(c);
        }
        // Pad by a relative epsilon so that rounding never shrinks the box.
        let pad = 4.0 * f32::EPSILON * (lo.abs().max(hi.abs()));
        min[k] = lo - pad;
        max[k] = hi + pad;
    }
    Bounds3 {
        min: Vec3::from(min),
        max: Vec3::from(max),
    }
}

#[cfg(test)]
mod tests {
    //! Seeded-`Rng` property tests (no proptest): thousands of random cases each.
    use super::*;
    use crate::color::Rgb;
    use crate::emitters::SpotProfile;
    use crate::lights::{DirectionalLight, OmniLight, OrientedLight};
    use crate::lighttree::LEAF;
    use crate::math::sampling::Rng;

    fn unit(rng: &mut Rng) -> Vec3 {
        loop {
            let v = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - Vec3::ONE;
            let l = v.length_squared();
            if l > 1e-4 && l <= 1.0 {
                return v / l.sqrt();
            }
        }
    }

    /// Boxes of every kind: straddling axes, tiny, containing the origin, far behind.
    fn random_box(rng: &mut Rng) -> Bounds3 {
        let kind = rng.next_u32() % 5;
        let scale = [0.01f32, 0.3, 1.0, 5.0, 50.0][(rng.next_u32() % 5) as usize];
        let c = match kind {
            0 => Vec3::ZERO,
            _ => unit(rng) * scale * (0.2 + 3.0 * rng.next_f32()),
        };
        let half = match kind {
            1 => Vec3::splat(1e-5 * scale),
            2 => Vec3::new(rng.next_f32(), 0.0, rng.next_f32()) * scale,
            _ => Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * scale,
        };
        Bounds3 {
            min: c - half,
            max: c + half,
        }
    }

    fn point_in(rng: &mut Rng, b: &Bounds3) -> Vec3 {
        let u = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
        // Corners and faces matter most: snap some coordinates.
        let u = u.to_array().map(|t| {
            let r = rng.next_f32();
            if r < 0.2 {
                0.0
            } else if r < 0.4 {
                1.0
            } else {
                t
            }
        });
        b.min + (b.max - b.min) * Vec3::from(u)
    }

    #[test]
    fn cos_bound_holds_for_random_boxes_axes_and_points() {
        let mut rng = Rng::new(7, 1);
        let mut below = 0;
        for _ in 0..20_000 {
            let b = random_box(&mut rng);
            let axis = match rng.next_u32() % 4 {
                0 => Vec3::Z,
                1 => -Vec3::X,
                _ => unit(&mut rng),
            };
            let cb = cos_bound(axis, &b);
            if cb < 0.0 {
                below += 1;
            }
            for _ in 0..20 {
                let v = point_in(&mut rng, &b);
                if v.length_squared() < 1e-30 {
                    continue;
                }
                let c = axis.dot(v.normalize());
                assert!(c <= cb + 1e-5, "{axis:?} {b:?} {v:?}: {c} > {cb}");
            }
        }
        // Boxes entirely behind the axis occur, so negative bounds were exercised.
        assert!(below > 100, "{below}");
    }

    #[test]
    fn cos_bound_is_exact_for_simple_cases() {
        let b = Bounds3::from_point(Vec3::new(1.0, 0.0, 1.0));
        assert!((cos_bound(Vec3::Z, &b) - 0.5f32.sqrt()).abs() < 1e-5);
        // Contains the origin.
        let b = Bounds3 {
            min: Vec3::splat(-1.0),
            max: Vec3::splat(1.0),
        };
        assert_eq!(cos_bound(Vec3::new(0.6, 0.0, 0.8), &b), 1.0);
        // Entirely behind: a point at (0, 1, -1) makes 135° with +z.
        let b = Bounds3::from_point(Vec3::new(0.0, 1.0, -1.0));
        assert!((cos_bound(Vec3::Z, &b) + 0.5f32.sqrt()).abs() < 1e-5);
        // A tiny box around a rotated direction: bound within 1e-4 of the true cosine.
        let axis = Vec3::new(0.3, -0.4, 0.5).normalize();
        let d = Vec3::new(-0.2, 0.9, 0.1).normalize();
        let b = Bounds3 {
            min: d * 3.0 - Vec3::splat(1e-5),
            max: d * 3.0 + Vec3::splat(1e-5),
        };
        let cb = cos_bound(axis, &b);
        assert!(cb >= axis.dot(d) && cb - axis.dot(d) < 1e-4, "{cb}");
        // A box straddling the axis gives 1.
        let b = Bounds3 {
            min: Vec3::new(-0.1, -0.1, 1.0),
            max: Vec3::new(0.1, 0.1, 2.0),
        };
        assert_eq!(cos_bound(Vec3::Z, &b), 1.0);
    }

    #[test]
    fn to_local_box_contains_rotated_points() {
        let mut rng = Rng::new(3, 9);
        for _ in 0..5_000 {
            let b = random_box(&mut rng);
            let f = Frame::from_normal(unit(&mut rng));
            let l = to_local_box(&f, &b);
            for _ in 0..10 {
                let p = f.to_local(point_in(&mut rng, &b));
                assert!(
                    p.cmpge(l.min - Vec3::splat(1e-6)).all()
                        && p.cmple(l.max + Vec3::splat(1e-6)).all(),
                    "{p:?} {l:?}"
                );
            }
        }
    }

    fn node(bounds: Bounds3, axis: Vec3, cone_cos: f32) -> LightNode {
        LightNode {
            bounds,
            intensity: Rgb::ONE,
            cone_axis: axis,
            cone_cos,
            rep: 0,
            children: LEAF,
            count: 1,
        }
    }

    /// A cone covering unit normals: axis = normalised mean (or any direction), half-angle =
    /// the largest angle to it.
    fn cover(normals: &[Vec3]) -> (Vec3, f32) {
        let sum: Vec3 = normals.iter().copied().sum();
        let axis = if sum.length() > 1e-3 {
            sum.normalize()
        } else {
            normals[0]
        };
        let c = normals
            .iter()
            .map(|n| n.dot(axis))
            .fold(1.0f32, f32::min)
            .max(-1.0);
        (axis, c)
    }

    /// 1 to 8 light positions around a random centre, their box, and a receiver: inside the
    /// box, next to a light, or well away (by `case`).
    fn random_cluster(rng: &mut Rng, case: usize) -> (Vec<Vec3>, Bounds3, Vec3) {
        let n = 1 + (rng.next_u32() % 8) as usize;
        let spread = [0.01f32, 0.5, 3.0][(rng.next_u32() % 3) as usize];
        let centre = unit(rng) * 4.0 * rng.next_f32();
        let positions: Vec<Vec3> = (0..n)
            .map(|_| centre + unit(rng) * spread * rng.next_f32())
            .collect();
        let bounds = Bounds3::from_points(positions.iter().copied());
        let x = match case % 3 {
            0 => point_in(rng, &bounds) + unit(rng) * 1e-3,
            1 => positions[0] + unit(rng) * 0.05 * rng.next_f32(),
            _ => centre + unit(rng) * (0.5 + 8.0 * rng.next_f32()),
        };
        (positions, bounds, x)
    }

    /// `n` unit normals clustered around a random direction (tight to nearly arbitrary).
    fn random_normals(rng: &mut Rng, n: usize) -> Vec<Vec3> {
        let base = unit(rng);
        let jitter = [0.0f32, 0.2, 1.0, 3.0][(rng.next_u32() % 4) as usize];
        (0..n)
            .map(|_| (base + unit(rng) * jitter * rng.next_f32()).normalize())
            .collect()
    }

    #[test]
    fn geometric_bound_holds_for_random_nodes_of_each_type() {
        let mut rng = Rng::new(42, 2);
        let mut nonzero_oriented = 0;
        for case in 0..6_000 {
            let (positions, bounds, x) = random_cluster(&mut rng, case);
            let n = positions.len();
            // Omni (some spots).
            let nd = node(bounds, Vec3::ZERO, 1.0);
            let g = geometric_bound(LightType::Omni, &nd, x);
            for &p in &positions {
                let spot = (rng.next_u32() % 2 == 0)
                    .then(|| (unit(&mut rng), SpotProfile::new(40.0, 30.0)));
                let l = OmniLight {
                    position: p,
                    intensity: Rgb::splat(3.0),
                    spot,
                };
                if let Some(i) = l.incident(x) {
                    let exact = i.value.r() / 3.0;
                    assert!(exact <= g, "omni {x:?} {bounds:?}: {exact} > {g}");
                }
            }
            // Oriented: normals clustered around a random direction.
            let normals = random_normals(&mut rng, n);
            let (axis, cc) = cover(&normals);
            let nd = node(bounds, axis, cc);
            let g = geometric_bound(LightType::Oriented, &nd, x);
            for (&p, &nrm) in positions.iter().zip(&normals) {
                let l = OrientedLight {
                    position: p,
                    normal: nrm,
                    intensity: Rgb::splat(2.0),
                };
                if let Some(i) = l.incident(x) {
                    let exact = i.value.g() / 2.0;
                    nonzero_oriented += 1;
                    assert!(
                        exact <= g,
                        "oriented {x:?} {bounds:?} cone {axis:?} {cc}: {exact} > {g}"
                    );
                }
            }
            // Directional.
            let dirs: Vec<Vec3> = (0..n).map(|_| unit(&mut rng)).collect();
            let nd = node(Bounds3::from_points(dirs.iter().copied()), Vec3::ZERO, 1.0);
            let g = geometric_bound(LightType::Directional, &nd, x);
            for &d in &dirs {
                let l = DirectionalLight {
                    direction: -d,
                    intensity: Rgb::splat(5.0),
                };
                let i = l.incident(x).unwrap();
                assert!(i.value.b() / 5.0 <= g);
                // The direction box holds the direction towards the light.
                let db = direction_box(LightType::Directional, &nd, x);
                assert!(db.contains(i.wi) || (db.distance_squared(i.wi) < 1e-12));
            }
        }
        assert!(nonzero_oriented > 5_000, "{nonzero_oriented}");
    }

    /// Spot clusters from the real tree builders: the emission-cone test must never zero a
    /// node that holds a spot shining on the receiver, and it must actually cull some nodes.
    #[test]
    fn spot_cluster_bounds_hold_and_cull() {
        use crate::lights::PointLights;
        use crate::lighttree::{BuildMethod, BuildOptions, LightTrees};
        let mut rng = Rng::new(77, 5);
        let mut culled = 0;
        let mut lit = 0;
        for round in 0..40 {
            let mut lights = PointLights::default();
            let n = 2 + round % 30;
            for _ in 0..n {
                let p = Vec3::new(
                    rng.next_f32() * 4.0 - 2.0,
                    2.0 + rng.next_f32(),
                    rng.next_f32() * 4.0 - 2.0,
                );
                // Mostly downward spots, some isotropic lights in a third of the rounds.
                let spot = if round % 3 == 0 && rng.next_f32() < 0.2 {
                    None
                } else {
                    let axis = (Vec3::new(0.0, -1.0, 0.0) + unit(&mut rng) * 0.6).normalize();
                    let cutoff = 5.0 + rng.next_f32() * 60.0;
                    Some((axis, SpotProfile::new(cutoff, cutoff * rng.next_f32())))
                };
                lights.omni.push(OmniLight {
                    position: p,
                    intensity: Rgb::ONE,
                    spot,
                });
            }
            for method in [BuildMethod::Agglomerative, BuildMethod::TopDown] {
                let trees = LightTrees::build(
                    &lights,
                    &BuildOptions {
                        method,
                        seed: round as u64,
                        scene_diagonal: 5.0,
                    },
                );
                let nodes = &trees.omni.nodes;
                for _ in 0..20 {
                    let x = Vec3::new(
                        rng.next_f32() * 8.0 - 4.0,
                        rng.next_f32() * 4.0 - 1.0,
                        rng.next_f32() * 8.0 - 4.0,
                    );
                    for (k, nd) in nodes.iter().enumerate() {
                        let bound = geometric_bound(LightType::Omni, nd, x);
                        // Every light below node k.
                        let mut stack = vec![k];
                        while let Some(j) = stack.pop() {
                            let m = &nodes[j];
                            if m.is_leaf() {
                                let l = &lights.omni[m.rep as usize];
                                let g = l.incident(x).map_or(0.0, |i| i.value.r());
                                assert!(
                                    g <= bound * (1.0 + 1e-5) + 1e-12,
                                    "G {g} > bound {bound} (node {k})"
                                );
                                if g > 0.0 {
                                    lit += 1;
                                }
                            } else {
                                stack.push(m.children as usize);
                                stack.push(m.children as usize + 1);
                            }
                        }
                        if bound == 0.0 {
                            culled += 1;
                        }
                    }
                }
            }
        }
        assert!(
            culled > 1000 && lit > 1000,
            "culled {culled}, lit {lit}: the test proved little"
        );
    }

    #[test]
    fn geometric_bound_easy_cases_are_tight() {
        // One omni light at distance 2: exactly 1/4.
        let p = Vec3::new(0.0, 0.0, 2.0);
        let nd = node(Bounds3::from_point(p), Vec3::ZERO, 1.0);
        assert!((geometric_bound(LightType::Omni, &nd, Vec3::ZERO) - 0.25).abs() < 1e-6);
        // Receiver inside the box: unbounded.
        let nd = node(
            Bounds3 {
                min: Vec3::splat(-1.0),
                max: Vec3::splat(1.0),
            },
            Vec3::ZERO,
            1.0,
        );
        assert_eq!(
            geometric_bound(LightType::Omni, &nd, Vec3::ZERO),
            f32::INFINITY
        );
        // One oriented light facing the receiver obliquely: cos/d² within 1e-4.
        let nrm = Vec3::new(0.5, 0.0, -1.0).normalize();
        let l = OrientedLight {
            position: Vec3::new(0.0, 0.0, 1.0),
            normal: nrm,
            intensity: Rgb::ONE,
        };
        let x = Vec3::new(1.0, 0.0, 0.0);
        let exact = l.incident(x).unwrap().value.r();
        let nd = node(Bounds3::from_point(l.position), nrm, 1.0);
        let g = geometric_bound(LightType::Oriented, &nd, x);
        assert!(g >= exact && g - exact < 1e-4 * exact, "{g} {exact}");
        // Facing away (cone of 30° around a normal pointing away): exactly 0.
        let nd = node(
            Bounds3::from_point(Vec3::new(0.0, 0.0, 1.0)),
            Vec3::Z,
            30f32.to_radians().cos(),
        );
        assert_eq!(geometric_bound(LightType::Oriented, &nd, Vec3::ZERO), 0.0);
        // Unbounded cone: plain 1/d².
        let nd = node(Bounds3::from_point(Vec3::new(0.0, 0.0, 1.0)), Vec3::Z, -1.0);
        assert!((geometric_bound(LightType::Oriented, &nd, Vec3::ZERO) - 1.0).abs() < 1e-5);
        // Omni direction box is the shifted position box.
        let db = direction_box(LightType::Omni, &nd, Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(db.min, Vec3::new(-1.0, 0.0, 1.0));
    }

    /// VPL clusters: the clamped bound is never below any light's clamped G, also for
    /// receivers inside or right next to the box, where it stays finite (the point of the
    /// clamp) and at most cos/min_dist2.
    #[test]
    fn clamped_oriented_bound_holds_and_stays_finite() {
        use crate::lights::clamped_geometry;
        let mut rng = Rng::new(17, 4);
        let mut clamped_cases = 0;
        for case in 0..6_000 {
            let (positions, bounds, x) = random_cluster(&mut rng, case);
            let n = positions.len();
            let min_d = [0.0f32, 1e-3, 0.05, 0.5][(rng.next_u32() % 4) as usize];
            let min_d2 = min_d * min_d;
            let normals = random_normals(&mut rng, n);
            let (axis, cc) = cover(&normals);
            let nd = node(bounds, axis, cc);
            let g = clamped_oriented_bound(&nd, x, min_d2);
            if min_d2 > 0.0 {
                assert!(g.is_finite() && g <= (1.0 + 1e-5) / min_d2, "{g} {min_d2}");
            }
            for (&p, &nrm) in positions.iter().zip(&normals) {
                let l = OrientedLight {
                    position: p,
                    normal: nrm,
                    intensity: Rgb::ONE,
                };
                if let Some((geom, unclamped)) = clamped_geometry(&l, x, min_d2) {
                    assert!(geom.g <= unclamped);
                    clamped_cases += (geom.g < unclamped) as usize;
                    assert!(
                        geom.g <= g,
                        "{x:?} {bounds:?} cone {axis:?} {cc} min_d {min_d}: {} > {g}",
                        geom.g
                    );
                }
            }
        }
        assert!(clamped_cases > 1_000, "{clamped_cases}");
    }

    /// Volume lights (isotropic, HG g = ±0.7, and mixes of them in one node): the clamped
    /// G = p / max(d², min_dist2) of every light never exceeds [`volume_bound`] over the
    /// node's box and its cone of phase peaks; and the bound is not vacuous for receivers away
    /// from tight clusters.
    #[test]
    fn volume_bound_holds_for_isotropic_and_hg_phases() {
        use crate::lights::VolumeLight;
        let sets: [&[Phase]; 5] = [
            &[Phase::Isotropic],
            &[Phase::HenyeyGreenstein { g: 0.7 }],
            &[Phase::HenyeyGreenstein { g: -0.7 }],
            &[Phase::Isotropic, Phase::HenyeyGreenstein { g: 0.7 }],
            &[
                Phase::HenyeyGreenstein { g: 0.7 },
                Phase::HenyeyGreenstein { g: -0.7 },
                Phase::Isotropic,
            ],
        ];
        let mut rng = Rng::new(2005, 6);
        let (mut checked, mut tight, mut far) = (0usize, 0usize, 0usize);
        for case in 0..8_000 {
            let phases = sets[case % sets.len()];
            let (positions, bounds, x) = random_cluster(&mut rng, case);
            let travels = random_normals(&mut rng, positions.len());
            let lights: Vec<VolumeLight> = positions
                .iter()
                .zip(&travels)
                .enumerate()
                .map(|(k, (&position, &travel))| VolumeLight {
                    position,
                    travel,
                    intensity: Rgb::ONE,
                    phase: phases[k % phases.len()],
                })
                .collect();
            let peaks: Vec<Vec3> = lights.iter().map(|l| l.phase.peak(l.travel)).collect();
            let (axis, cc) = cover(&peaks);
            let nd = node(bounds, axis, cc);
            let min_d2 = [0.0f32, 1e-4, 0.04][(rng.next_u32() % 3) as usize];
            let bound = volume_bound(&nd, x, min_d2, phases);
            let mut best = 0.0f32;
            for l in &lights {
                if let Some((geom, _)) = l.clamped_geometry(x, min_d2) {
                    checked += 1;
                    best = best.max(geom.g);
                    assert!(
                        geom.g <= bound,
                        "case {case} {phases:?}: {} > {bound} ({x:?}, {bounds:?}, cone {axis:?} \
                         {cc})",
                        geom.g
                    );
                }
            }
            if case % 3 == 2 && bound.is_finite() {
                far += 1;
                tight += (best > 0.25 * bound) as usize;
            }
        }
        assert!(checked > 20_000, "{checked}");
        assert!(tight * 2 > far, "{tight} of {far} within 4x");
    }
}
