//! Top-down binned builder (as pbrt-v4's and Cycles' light BVHs): each range of lights is
//! split at the bin boundary, along any of the three axes of its centroid box, that
//! minimises the summed cluster metric of the two sides; ranges whose points all coincide are
//! split at the median. Iterative (explicit stack), O(N log N) for balanced splits.

use super::common::{combine, cone_union, geometric, Prim};
use super::LightNode;
use crate::math::sampling::Rng;
use crate::math::{Bounds3, Vec3};

const BINS: usize = 16;

#[derive(Clone, Copy)]
struct Bin {
    count: u32,
    w: f32,
    bounds: Bounds3,
    nsum: Vec3,
    axis: Vec3,
    cos: f32,
}

impl Bin {
    const EMPTY: Bin = Bin {
        count: 0,
        w: 0.0,
        bounds: Bounds3::EMPTY,
        nsum: Vec3::ZERO,
        axis: Vec3::ZERO,
        cos: 1.0,
    };
}

/// Running union of bins for the split sweeps.
#[derive(Clone, Copy)]
struct Acc {
    count: u32,
    w: f32,
    bounds: Bounds3,
    axis: Vec3,
    cos: f32,
}

impl Acc {
    const EMPTY: Acc = Acc {
        count: 0,
        w: 0.0,
        bounds: Bounds3::EMPTY,
        axis: Vec3::ZERO,
        cos: 1.0,
    };
    fn add(&mut self, b: &Bin, oriented: bool) {
        if b.count == 0 {
            return;
        }
        if oriented {
            if self.count == 0 {
                self.axis = b.axis;
                self.cos = b.cos;
            } else {
                (self.axis, self.cos) = cone_union(self.axis, self.cos, b.axis, b.cos);
            }
        }
        self.count += b.count;
        self.w += b.w;
        self.bounds = self.bounds.union(b.bounds);
    }
    fn size(&self, c: f32, by_count: bool) -> f32 {
        let w = if by_count { self.count as f32 } else { self.w };
        w * geometric(self.bounds.diagonal().length_squared(), self.cos, c)
    }
}

/// Builds the nodes of one tree; `c` is the metric's orientation constant (0 unless oriented).
pub(crate) fn build(mut prims: Vec<Prim>, oriented: bool, c: f32, rng: &mut Rng) -> Vec<LightNode> {
    let n = prims.len();
    if n == 0 {
        return Vec::new();
    }
    let mut nodes: Vec<LightNode> = Vec::with_capacity(2 * n - 1);
    nodes.push(prims[0].leaf());
    // (node, start, end): the node covering prims[start..end].
    let mut stack: Vec<(usize, usize, usize)> = vec![(0, 0, n)];
    while let Some((node, start, end)) = stack.pop() {
        if end - start == 1 {
            nodes[node] = prims[start].leaf();
            continue;
        }
        let mid = split(&mut prims[start..end], oriented, c) + start;
        let first = nodes.len();
        nodes.push(prims[start].leaf());
        nodes.push(prims[mid].leaf());
        nodes[node].children = first as u32;
        stack.push((first + 1, mid, end));
        stack.push((first, start, mid));
    }
    drop(prims);
    // Children always come after their parent: one backwards pass fills the interiors.
    for i in (0..nodes.len()).rev() {
        let ch = nodes[i].children;
        if ch != super::LEAF {
            let ch = ch as usize;
            let mut parent = combine(&nodes[ch], &nodes[ch + 1], oriented, rng);
            parent.children = ch as u32;
            nodes[i] = parent;
        }
    }
    nodes
}

/// Reorders `prims` (at least 2) and returns the split index, in 1..len.
fn split(prims: &mut [Prim], oriented: bool, c: f32) -> usize {
    let len = prims.len();
    let cb = Bounds3::from_points(prims.iter().map(|p| p.p));
    let ext = cb.diagonal();
    let total_w: f32 = prims.iter().map(|p| p.weight()).sum();
    // With no intensity at all, split as if every light weighed 1 so that the tree stays
    // balanced.
    let by_count = !(total_w > 0.0);
    let mut best: Option<(f32, usize, usize)> = None; // (cost, axis, last bin on the left)
    let mut bins = [Bin::EMPTY; BINS];
    for axis in 0..3 {
        if !(ext[axis] > 0.0) {
            continue;
        }
        let lo = cb.min[axis];
        let scale = BINS as f32 / ext[axis];
        let bin_of = |p: &Prim| (((p.p[axis] - lo) * scale) as usize).min(BINS - 1);
        bins.fill(Bin::EMPTY);
        for p in prims.iter() {
            let b = &mut bins[bin_of(p)];
            b.count += 1;
            b.w += p.weight();
            b.bounds = b.bounds.union_point(p.p);
            b.nsum += p.n;
        }
        if oriented {
            for b in bins.iter_mut() {
                b.axis = b.nsum.normalize_or(Vec3::Z);
            }
            for p in prims.iter() {
                let b = &mut bins[bin_of(p)];
                b.cos = b.cos.min(p.n.dot(b.axis));
            }
            for b in bins.iter_mut() {
                // Rounding margin; cones only steer the split here.
                b.cos = (b.cos - 1e-6).max(-1.0);
            }
        }
        let mut right = [0.0f32; BINS];
        let mut acc = Acc::EMPTY;
        for i in (1..BINS).rev() {
            acc.add(&bins[i], oriented);
            right[i] = acc.size(c, by_count);
        }
        let mut acc = Acc::EMPTY;
        for i in 0..BINS - 1 {
            acc.add(&bins[i], oriented);
            if acc.count == 0 || acc.count as usize == len {
                continue;
            }
            let cost = acc.size(c, by_count) + right[i + 1];
            if best.is_none_or(|(b, _, _)| cost < b) {
                best = Some((cost, axis, i));
            }
        }
    }
    if let Some((_, axis, last)) = best {
        let lo = cb.min[axis];
        let scale = BINS as f32 / ext[axis];
        let mid = partition(prims, |p| {
            (((p.p[axis] - lo) * scale) as usize).min(BINS - 1) <= last
        });
        if mid > 0 && mid < len {
            return mid;
        }
    }
    // Median split along the longest axis (or any order when all points coincide).
    let mid = len / 2;
    let axis = ext.max_position();
    if ext[axis] > 0.0 {
        prims.select_nth_unstable_by(mid, |a, b| a.p[axis].total_cmp(&b.p[axis]));
    }
    mid
}

/// Moves the elements satisfying `left` to the front; returns how many there are.
fn partition(v: &mut [Prim], left: impl Fn(&Prim) -> bool) -> usize {
    let mut i = 0;
    let mut j = v.len();
    loop {
        while i < j && left(&v[i]) {
            i += 1;
        }
        while i < j && !left(&v[j - 1]) {
            j -= 1;
        }
        if i >= j {
            return i;
        }
        v.swap(i, j - 1);
        i += 1;
        j -= 1;
    }
}
