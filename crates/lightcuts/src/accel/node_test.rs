//! Ray against the eight quantised child boxes of a CWBVH node.
//!
//! We do not use `CwBvhNode::intersect_ray`: it clamps the entry distance to a fixed
//! `EPSILON = 1e-4` (obvhs `cwbvh/node.rs`, `cwbvh/simd.rs`: `tmin.max(EPSILON)`), in units
//! of the ray direction, so any box the ray leaves before t = 1e-4 is culled. A shadow ray
//! with `d = light - o` of length 10 would then lose every occluder within 1e-3 of its
//! origin. Here the entry is clamped at 0 instead, and each box is widened by a small
//! world-space margin so that rounding in the slab arithmetic never culls a box holding a
//! hit with t > 0 (the triangle test decides t > 0 exactly).

use glam::Vec3A;
use obvhs::cwbvh::node::{extract_byte64, CwBvhNode};

/// Per-ray constants for the box tests.
#[derive(Clone, Copy, Debug)]
pub(super) struct NodeRay {
    pub o: Vec3A,
    /// 1/d with near-zero components clamped to a large finite value, so slab distances
    /// never become 0 * inf = NaN.
    pub inv_d: Vec3A,
    /// Box widening in t units per axis: margin * |inv_d|.
    pub pad: Vec3A,
    pub neg: [bool; 3],
    pub oct_inv4: u32,
}

impl NodeRay {
    /// `margin`: world-space widening of every box (see module docs).
    pub fn new(o: Vec3A, d: Vec3A, margin: f32) -> Self {
        // Relative to the largest component so the clamp is scale-free; 2^-40 leaves
        // slab distances finite for any scene whose coordinates fit in ~1e20.
        let tiny = d.abs().max_element() * (1.0 / (1u64 << 40) as f32);
        let inv = |x: f32| {
            if x.abs() > tiny {
                1.0 / x
            } else {
                (1.0 / tiny).copysign(x)
            }
        };
        let inv_d = Vec3A::new(inv(d.x), inv(d.y), inv(d.z));
        // Signs from inv_d, not d: for d = -0.0 the clamp gives a negative inverse, and
        // the slab planes must be swapped to match it (`-0.0 < 0.0` is false).
        NodeRay {
            o,
            inv_d,
            pad: inv_d.abs() * margin,
            neg: [inv_d.x < 0.0, inv_d.y < 0.0, inv_d.z < 0.0],
            oct_inv4: octant_inv4(inv_d),
        }
    }
}

/// The child-order key the CWBVH traversal expects (obvhs keeps its own private).
fn octant_inv4(d: Vec3A) -> u32 {
    (if d.x < 0.0 { 0 } else { 0x0404_0404 })
        | (if d.y < 0.0 { 0 } else { 0x0202_0202 })
        | (if d.z < 0.0 { 0 } else { 0x0101_0101 })
}

/// Hit mask in the layout `obvhs::traverse!` consumes: children with a box overlapping
/// `[0, t_max]` along the ray.
#[inline(always)]
pub(super) fn intersect_node(node: &CwBvhNode, ray: &NodeRay, t_max: f32) -> u32 {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    {
        intersect_node_sse(node, ray, t_max)
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
    {
        intersect_node_scalar(node, ray, t_max)
    }
}

#[inline(always)]
fn slab_constants(node: &CwBvhNode, ray: &NodeRay) -> (Vec3A, Vec3A, Vec3A) {
    let scale = node.compute_extent() * ray.inv_d;
    let orig = (Vec3A::from(node.p) - ray.o) * ray.inv_d;
    (scale, orig - ray.pad, orig + ray.pad)
}

/// Portable version; on x86-64 it is the reference the SSE version is tested against.
#[cfg_attr(all(target_arch = "x86_64", not(test)), allow(dead_code))]
#[inline(always)]
fn intersect_node_scalar(node: &CwBvhNode, ray: &NodeRay, t_max: f32) -> u32 {
    let (scale, near_orig, far_orig) = slab_constants(node, ray);
    let (child_bits8, bit_index8) = node.get_child_and_index_bits(ray.oct_inv4);
    let lo = [&node.child_min_x, &node.child_min_y, &node.child_min_z];
    let hi = [&node.child_max_x, &node.child_max_y, &node.child_max_z];
    let mut hit_mask = 0;
    for child in 0..8 {
        let mut t0 = 0.0f32;
        let mut t1 = t_max;
        for a in 0..3 {
            let (qn, qf) = if ray.neg[a] {
                (hi[a][child], lo[a][child])
            } else {
                (lo[a][child], hi[a][child])
            };
            t0 = t0.max(qn as f32 * scale[a] + near_orig[a]);
            t1 = t1.min(qf as f32 * scale[a] + far_orig[a]);
        }
        if t0 <= t1 {
            hit_mask |= extract_byte64(child_bits8, child) << extract_byte64(bit_index8, child);
        }
    }
    hit_mask
}

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
#[inline(always)]
fn intersect_node_sse(node: &CwBvhNode, ray: &NodeRay, t_max: f32) -> u32 {
    use std::arch::x86_64::*;

    /// The 8 min and 8 max quantised planes of one axis as four vectors of 4 floats:
    /// [min 0-3, min 4-7, max 0-3, max 4-7]. Widening bytes with unpacks costs far less
    /// than building each float from a scalar.
    #[inline(always)]
    fn planes(min: &[u8; 8], max: &[u8; 8]) -> [__m128; 4] {
        let (min, max) = (u64::from_le_bytes(*min), u64::from_le_bytes(*max));
        // SAFETY: SSE2 is enabled (cfg above); register operations only.
        unsafe {
            let bytes = _mm_set_epi64x(max as i64, min as i64);
            let zero = _mm_setzero_si128();
            let lo16 = _mm_unpacklo_epi8(bytes, zero);
            let hi16 = _mm_unpackhi_epi8(bytes, zero);
            [
                _mm_cvtepi32_ps(_mm_unpacklo_epi16(lo16, zero)),
                _mm_cvtepi32_ps(_mm_unpackhi_epi16(lo16, zero)),
                _mm_cvtepi32_ps(_mm_unpacklo_epi16(hi16, zero)),
                _mm_cvtepi32_ps(_mm_unpackhi_epi16(hi16, zero)),
            ]
        }
    }

    let (scale, near_orig, far_orig) = slab_constants(node, ray);
    let (child_bits8, bit_index8) = node.get_child_and_index_bits(ray.oct_inv4);
    let axes = [
        (&node.child_min_x, &node.child_max_x),
        (&node.child_min_y, &node.child_max_y),
        (&node.child_min_z, &node.child_max_z),
    ];
    let mut hit_mask = 0u32;
    // SAFETY: SSE2 is enabled (cfg above); only register arithmetic, no memory access.
    unsafe {
        let mut t0 = [_mm_setzero_ps(); 2];
        let mut t1 = [_mm_set1_ps(t_max); 2];
        for (a, (lo, hi)) in axes.into_iter().enumerate() {
            let [lo0, lo1, hi0, hi1] = planes(lo, hi);
            let (qn, qf) = if ray.neg[a] {
                ([hi0, hi1], [lo0, lo1])
            } else {
                ([lo0, lo1], [hi0, hi1])
            };
            let s = _mm_set1_ps(scale[a]);
            let on = _mm_set1_ps(near_orig[a]);
            let of = _mm_set1_ps(far_orig[a]);
            for i in 0..2 {
                t0[i] = _mm_max_ps(t0[i], _mm_add_ps(_mm_mul_ps(qn[i], s), on));
                t1[i] = _mm_min_ps(t1[i], _mm_add_ps(_mm_mul_ps(qf[i], s), of));
            }
        }
        for i in 0..2 {
            let mut mask = _mm_movemask_ps(_mm_cmple_ps(t0[i], t1[i])) as u32;
            while mask != 0 {
                let j = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let c = i * 4 + j;
                hit_mask |= extract_byte64(child_bits8, c) << extract_byte64(bit_index8, c);
            }
        }
    }
    hit_mask
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::vec3a;

    #[test]
    fn inverse_direction_is_finite_and_signed() {
        let r = NodeRay::new(Vec3A::ZERO, vec3a(0.0, -0.0, 2.0), 0.0);
        assert!(r.inv_d.is_finite());
        assert!(r.inv_d.x > 1e10 && r.inv_d.y < -1e10);
        assert_eq!(r.inv_d.z, 0.5);
        assert_eq!(r.neg, [false, true, false]);
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn sse_matches_scalar() {
        use crate::math::sampling::Rng;
        let mut rng = Rng::new(7, 1);
        let mut node = CwBvhNode::default();
        let mut nonzero = 0;
        for trial in 0..2000 {
            let mut r = || rng.next_f32();
            node.p = glam::Vec3::new(r() - 0.5, r() - 0.5, r() - 0.5);
            node.e = [120, 121, 119];
            for c in 0..8 {
                let b = |x: f32| (x * 255.0) as u8;
                let (a0, a1) = (b(r()), b(r()));
                node.child_min_x[c] = a0.min(a1);
                node.child_max_x[c] = a0.max(a1);
                let (a0, a1) = (b(r()), b(r()));
                node.child_min_y[c] = a0.min(a1);
                node.child_max_y[c] = a0.max(a1);
                let (a0, a1) = (b(r()), b(r()));
                node.child_min_z[c] = a0.min(a1);
                node.child_max_z[c] = a0.max(a1);
                // Alternate leaves (one primitive each) and inner children.
                node.child_meta[c] = if c % 2 == 0 {
                    0b0010_0000 | c as u8
                } else {
                    24 + c as u8
                };
            }
            node.imask = 0b1010_1010;
            let o = vec3a(r() - 0.5, r() - 0.5, r() - 0.5) * 4.0;
            // Aim near the node so that hits and misses are both common.
            let target = Vec3A::from(node.p) + vec3a(r(), r(), r()) * 2.0;
            let d = (target - o) * (0.1 + r());
            let ray = NodeRay::new(o, d, 1e-6);
            let t_max = if trial % 3 == 0 {
                f32::INFINITY
            } else {
                r() * 5.0
            };
            let mask = intersect_node_sse(&node, &ray, t_max);
            assert_eq!(mask, intersect_node_scalar(&node, &ray, t_max));
            nonzero += (mask != 0) as u32;
        }
        // Both outcomes must be exercised for the comparison to mean anything.
        assert!(nonzero > 200 && nonzero < 1800, "{nonzero}");
    }
}
