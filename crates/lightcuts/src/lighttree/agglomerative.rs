//! Bottom-up builder: PLOC, parallel locally-ordered clustering (Meister & Bittner 2018).
//!
//! Clusters are kept sorted along a Morton curve (of positions; for oriented lights of
//! position and normal, a 6-D curve, since the metric measures both). Each round, every
//! cluster finds the partner within ±`RADIUS` places in that order whose merged cluster is
//! smallest under the Lightcuts metric; mutually-best pairs merge (the merged cluster takes
//! the left one's place, so the order is kept) and the rest wait for the next round.
//!
//! Why PLOC rather than Walter 2008's kd-tree search: it is the same locally-ordered greedy
//! merge (a pair merges only when each is the other's best, the condition that makes
//! locally-ordered clustering reproduce the greedy global order), but the neighbour search
//! is a fixed window scan over a flat array: no dynamic spatial index to update after each
//! merge, cache-friendly, and each round is O(n · RADIUS). A constant fraction of the clusters
//! merges each round, so the total is near-linear after the O(N log N) sort. The cost is that
//! a partner outside the window is missed; Meister & Bittner report quality close to full
//! agglomerative clustering from radius ≈ 10–16.
//!
//! Ties (equal cost) go to the partner with the lower index, a total order under which the
//! globally best pair is always mutual, so every round merges at least one pair.

use super::common::{combine, cone_union_angle, geometric, Prim};
use super::{LightNode, LEAF};
use crate::math::sampling::Rng;
use crate::math::{Bounds3, Vec3};

const RADIUS: usize = 16;

/// A live cluster: what the metric needs, plus its node in the build-order array.
#[derive(Clone, Copy)]
struct Cluster {
    min: Vec3,
    max: Vec3,
    axis: Vec3,
    theta: f32,
    w: f32,
    node: u32,
}

impl Cluster {
    fn of(n: &LightNode, index: u32) -> Cluster {
        Cluster {
            min: n.bounds.min,
            max: n.bounds.max,
            axis: n.cone_axis,
            theta: n.cone_cos.clamp(-1.0, 1.0).acos(),
            w: n.weight(),
            node: index,
        }
    }
}

/// A total order on candidate pairs (i < j): cost, then the geometric part, then the
/// gap in the curve order, then pairs starting at an even place first, then the place. Being
/// total, the best pair overall is always mutual; the last three make exact ties (coincident
/// or zero-intensity lights) pair up as (0,1), (2,3), … instead of chaining.
#[derive(Clone, Copy)]
struct Key {
    cost: f32,
    geom: f32,
    rest: u64,
}

impl Key {
    const WORST: Key = Key {
        cost: f32::INFINITY,
        geom: f32::INFINITY,
        rest: u64::MAX,
    };
    #[inline]
    fn new(cost: f32, geom: f32, i: usize, j: usize) -> Key {
        let gap = (j - i) as u64;
        let rest = (gap << 33) | (((i & 1) as u64) << 32) | i as u64;
        Key { cost, geom, rest }
    }
    #[inline]
    fn better(&self, o: &Key) -> bool {
        self.cost
            .total_cmp(&o.cost)
            .then(self.geom.total_cmp(&o.geom))
            .then(self.rest.cmp(&o.rest))
            .is_lt()
    }
}

/// (cost, geometric part) of merging `a` and `b`; the geometric part breaks ties between
/// zero-intensity clusters.
#[inline]
fn merge_cost(a: &Cluster, b: &Cluster, oriented: bool, c: f32) -> (f32, f32) {
    let d2 = (a.max.max(b.max) - a.min.min(b.min)).length_squared();
    let cos = if oriented {
        cone_union_angle(a.axis, a.theta, b.axis, b.theta).cos()
    } else {
        1.0
    };
    let g = geometric(d2, cos, c);
    ((a.w + b.w) * g, g)
}

pub(crate) fn build(prims: Vec<Prim>, oriented: bool, c: f32, rng: &mut Rng) -> Vec<LightNode> {
    let n = prims.len();
    if n <= 1 {
        return prims.iter().map(Prim::leaf).collect();
    }
    // Build-order nodes: leaves 0..n in input order, then merges in the order they happen;
    // an interior node's `children` holds its left child, `right[k - n]` its right one.
    let mut temp: Vec<LightNode> = Vec::with_capacity(2 * n - 1);
    temp.extend(prims.iter().map(Prim::leaf));
    let mut right: Vec<u32> = Vec::with_capacity(n - 1);
    let mut clusters: Vec<Cluster> = {
        let order = morton_order(&prims, oriented);
        drop(prims);
        order
            .into_iter()
            .map(|i| Cluster::of(&temp[i as usize], i))
            .collect()
    };
    let mut best: Vec<u32> = vec![0; n];
    let mut best_key: Vec<Key> = vec![Key::WORST; n];
    while clusters.len() > 1 {
        let m = clusters.len();
        best[..m].fill(u32::MAX);
        best_key[..m].fill(Key::WORST);
        for i in 0..m {
            let a = clusters[i];
            for j in i + 1..(i + RADIUS + 1).min(m) {
                let (cost, geom) = merge_cost(&a, &clusters[j], oriented, c);
                let key = Key::new(cost, geom, i, j);
                if key.better(&best_key[i]) {
                    best_key[i] = key;
                    best[i] = j as u32;
                }
                if key.better(&best_key[j]) {
                    best_key[j] = key;
                    best[j] = i as u32;
                }
            }
        }
        let mut k = 0;
        let mut merged = 0usize;
        for i in 0..m {
            let j = best[i] as usize;
            let mutual = j < m && best[j] as usize == i;
            if mutual && j < i {
                continue; // merged into slot ≤ j already
            }
            if mutual {
                let (a, b) = (clusters[i].node, clusters[j].node);
                let mut node = combine(&temp[a as usize], &temp[b as usize], oriented, rng);
                node.children = a;
                let index = temp.len() as u32;
                temp.push(node);
                right.push(b);
                clusters[k] = Cluster::of(&node, index);
                merged += 1;
            } else {
                clusters[k] = clusters[i];
            }
            k += 1;
        }
        debug_assert!(merged > 0);
        if merged == 0 {
            // Unreachable with the tie rule above; merge neighbours rather than loop forever.
            let (a, b) = (clusters[0].node, clusters[1].node);
            let mut node = combine(&temp[a as usize], &temp[b as usize], oriented, rng);
            node.children = a;
            let index = temp.len() as u32;
            temp.push(node);
            right.push(b);
            clusters[0] = Cluster::of(&node, index);
            clusters.remove(1);
            continue;
        }
        clusters.truncate(k);
    }
    let root = clusters[0].node;
    drop(clusters);
    drop(best);
    drop(best_key);
    renumber(&temp, &right, n, root)
}

/// Copies the build-order tree into the final layout: root first, siblings adjacent.
fn renumber(temp: &[LightNode], right: &[u32], leaves: usize, root: u32) -> Vec<LightNode> {
    let mut out: Vec<LightNode> = Vec::with_capacity(temp.len());
    out.push(temp[root as usize]);
    let mut stack: Vec<(u32, usize)> = vec![(root, 0)];
    while let Some((t, o)) = stack.pop() {
        let t = t as usize;
        if t < leaves {
            out[o].children = LEAF;
            continue;
        }
        let (l, r) = (temp[t].children, right[t - leaves]);
        let first = out.len();
        out.push(temp[l as usize]);
        out.push(temp[r as usize]);
        out[o].children = first as u32;
        stack.push((r, first + 1));
        stack.push((l, first));
    }
    out
}

/// Indices of `prims` sorted along a Morton curve: 3-D over the points' box (21 bits per
/// axis), or 6-D over position and normal for oriented lights (10 bits each).
fn morton_order(prims: &[Prim], oriented: bool) -> Vec<u32> {
    let b = Bounds3::from_points(prims.iter().map(|p| p.p));
    let ext = b.diagonal().max_element();
    let inv = if ext > 0.0 { 1.0 / ext } else { 0.0 };
    let quant = |x: f32, bits: u32| -> u64 {
        let top = ((1u64 << bits) - 1) as f32;
        (x.clamp(0.0, 1.0) * top) as u64
    };
    let mut keys: Vec<(u64, u32)> = prims
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let u = (p.p - b.min) * inv;
            let code = if oriented {
                let v = (p.n + Vec3::ONE) * 0.5;
                let coords = [u.x, u.y, u.z, v.x, v.y, v.z].map(|x| quant(x, 10));
                interleave(&coords, 10)
            } else {
                interleave(&[u.x, u.y, u.z].map(|x| quant(x, 21)), 21)
            };
            (code, i as u32)
        })
        .collect();
    keys.sort_unstable();
    keys.into_iter().map(|(_, i)| i).collect()
}

/// Interleaves the low `bits` bits of each coordinate (most significant first).
fn interleave(coords: &[u64], bits: u32) -> u64 {
    let d = coords.len() as u32;
    let mut code = 0u64;
    for bit in (0..bits).rev() {
        for &x in coords {
            code = (code << 1) | ((x >> bit) & 1);
        }
    }
    debug_assert!(bits * d <= 64);
    code
}
