//! The gather tree of one pixel: a binary tree over its gather points, split top-down at the
//! middle of the widest dimension of (position, c · normal), c the scene diagonal — the light
//! tree's metric α² + c²(1 − cos β)² for gather clusters, where a few hundred points make a
//! simple top-down build good enough and cheap. Each node keeps what the pair bounds of
//! `cuts::product` need: summed strength, box, the cone of normals of its diffuse points and
//! their largest albedo/π, the largest material value of its other points over all
//! directions, and the instants present. Representatives are drawn per pair by the cut
//! (∝ strength, descending the tree; see `cuts::product`).

use std::f32::consts::FRAC_1_PI;

use super::GatherPoint;
use crate::bsdfs::Bsdf;
use crate::color::Rgb;
use crate::lighttree::LEAF;
use crate::math::{Bounds3, Vec2, Vec3};
use crate::media::Phase;

/// One node; children of an interior node are adjacent (`nodes[children]`, `+ 1`) and its
/// points are `points[start .. start + count]` of the tree's (reordered) point list.
#[derive(Clone, Copy, Debug)]
pub struct GatherNode {
    pub bounds: Bounds3,
    /// Σ strength of the points below.
    pub strength: Rgb,
    /// Cone (unit axis, cos half-angle; -1 = unbounded) holding the normals that the diffuse
    /// points' cosine is taken about (flipped for the back of a `twosided`).
    pub normal_axis: Vec3,
    pub normal_cos: f32,
    /// Largest albedo/π over the diffuse points: M ≤ this × max(0, cos) there.
    pub diffuse_max: Rgb,
    /// Largest M over every direction for the other (glossy) points.
    pub glossy_max: Rgb,
    /// True when some point below is neither diffuse nor direction-free (isotropic phase):
    /// its material bound is the direction-free maximum, which splitting tightens.
    pub glossy: bool,
    /// Smallest and largest time instant below.
    pub time_min: u32,
    pub time_max: u32,
    pub children: u32,
    pub start: u32,
    pub count: u32,
}

impl GatherNode {
    pub fn is_leaf(&self) -> bool {
        self.children == LEAF
    }
}

pub struct GatherTree {
    /// The pixel's gather points, in tree order.
    pub points: Vec<GatherPoint>,
    /// `nodes[0]` is the root; empty without gather points.
    pub nodes: Vec<GatherNode>,
    /// Per node (`nodes[k]` ↔ `instants[spans[k].0 .. spans[k].0 + spans[k].1]`): its points'
    /// summed strength per instant, sorted by instant. Empty when all points share an
    /// instant. Lights of moving emitters meet only the points of their instant: pair bounds
    /// and estimates use Σ_t S_G(t) ⊙ I_L(t) (`cuts::product`).
    pub instants: Vec<(u32, Rgb)>,
    pub spans: Vec<(u32, u32)>,
    /// Prefix sums of the points' strength luminance (`cdf[i]` = Σ over points before i):
    /// a node's points are contiguous, so a draw ∝ strength below any node is one search.
    cdf: Vec<f32>,
}

/// Where a diffuse point's M is bounded by k · max(0, n · ω): (k = albedo/π, n), or `None`
/// for a point whose BSDF is not (two-sided) diffuse. Follows `Diffuse::eval` (zero when the
/// viewer is below) and `TwoSided::eval` (mirrors both directions).
fn diffuse_form(bsdf: &Bsdf, uv: Vec2, to_view_z: f32, n: Vec3) -> Option<(Rgb, Vec3)> {
    match bsdf {
        Bsdf::Diffuse(d) if to_view_z > 0.0 => Some((d.reflectance.eval(uv) * FRAC_1_PI, n)),
        Bsdf::Diffuse(_) => Some((Rgb::ZERO, n)),
        Bsdf::TwoSided(t) if to_view_z > 0.0 => diffuse_form(&t.front, uv, to_view_z, n),
        Bsdf::TwoSided(t) if to_view_z < 0.0 => diffuse_form(&t.back, uv, -to_view_z, -n),
        _ => None,
    }
}

/// A point's material data for the node bounds: its diffuse form, else its largest value
/// over all directions and whether that value depends on the direction (not for an
/// isotropic phase function, whose value it is exactly).
type Form = (Option<(Rgb, Vec3)>, Rgb, bool);

/// Appends (t, s) to the sorted list that starts at `first`, adding to its last entry when
/// that has the same instant.
fn push_merged(list: &mut Vec<(u32, Rgb)>, first: usize, t: u32, s: Rgb) {
    let n = list.len();
    if n > first && list[n - 1].0 == t {
        list[n - 1].1 += s;
    } else {
        list.push((t, s));
    }
}

/// Componentwise max.
pub(crate) fn max_rgb(a: Rgb, b: Rgb) -> Rgb {
    Rgb::new(a.r().max(b.r()), a.g().max(b.g()), a.b().max(b.b()))
}

/// Every direction: the material bound over it is the BSDF's largest value.
const ALL_DIRECTIONS: Bounds3 = Bounds3 {
    min: Vec3::splat(-1.0),
    max: Vec3::splat(1.0),
};

impl GatherTree {
    /// Builds the tree; `scale` is the weight of normals against positions (the scene
    /// diagonal).
    pub fn build(points: Vec<GatherPoint>, bsdfs: &[Bsdf], scale: f32) -> Self {
        let mut tree = GatherTree {
            points,
            nodes: Vec::new(),
            instants: Vec::new(),
            spans: Vec::new(),
            cdf: Vec::new(),
        };
        let n = tree.points.len();
        if n == 0 {
            return tree;
        }
        let scale = if scale.is_finite() && scale > 0.0 {
            scale
        } else {
            1.0
        };
        // Per point: the material data the node bounds are made of.
        let forms: Vec<Form> = tree
            .points
            .iter()
            .map(|g| {
                let bsdf = &bsdfs[g.sp.bsdf];
                match diffuse_form(bsdf, g.sp.uv, g.sp.to_view.z, g.sp.frame.n) {
                    Some(f) => (Some(f), Rgb::ZERO, false),
                    None => (
                        None,
                        bsdf.eval_bound(g.sp.uv, g.sp.to_view, &ALL_DIRECTIONS),
                        !matches!(bsdf, Bsdf::Phase(Phase::Isotropic)),
                    ),
                }
            })
            .collect();
        // Each point's split key (position, scale · normal) next to its index, permuted with
        // it: the passes over a node's points then read one contiguous slice instead of
        // gathering from the (much larger) points.
        let mut items: Vec<([f32; 6], u32)> = tree
            .points
            .iter()
            .enumerate()
            .map(|(i, g)| {
                let (p, n) = (g.sp.p, g.sp.frame.n * scale);
                ([p.x, p.y, p.z, n.x, n.y, n.z], i as u32)
            })
            .collect();
        tree.nodes.push(tree.leaf_placeholder());
        // (node, start, count) still to split.
        let mut stack = vec![(0usize, 0usize, n)];
        while let Some((node, start, count)) = stack.pop() {
            let idx = &mut items[start..start + count];
            if count > 1 {
                // The six extents in one pass; the widest (the first of equals) is split.
                let (mut lo6, mut hi6) = ([f32::MAX; 6], [f32::MIN; 6]);
                for (k, _) in idx.iter() {
                    for a in 0..6 {
                        lo6[a] = lo6[a].min(k[a]);
                        hi6[a] = hi6[a].max(k[a]);
                    }
                }
                let (axis, lo, hi) =
                    (0..6)
                        .map(|a| (a, lo6[a], hi6[a]))
                        .fold(
                            (0, 0.0, -1.0f32),
                            |b, c| if c.2 - c.1 > b.2 - b.1 { c } else { b },
                        );
                // At the middle of the widest extent, not the median: a few points on another
                // surface (an edge pixel) get a cluster of their own instead of joining, and
                // representing, the others. The median where that would leave a side empty.
                // A partition, not a sort: the order within each side does not matter.
                let mid = 0.5 * (lo + hi);
                let mut half = 0;
                for j in 0..count {
                    if idx[j].0[axis] < mid {
                        idx.swap(j, half);
                        half += 1;
                    }
                }
                if half == 0 || half == count {
                    half = count / 2;
                    idx.select_nth_unstable_by(half, |a, b| a.0[axis].total_cmp(&b.0[axis]));
                }
                let c = tree.nodes.len();
                tree.nodes.push(tree.leaf_placeholder());
                tree.nodes.push(tree.leaf_placeholder());
                tree.nodes[node].children = c as u32;
                stack.push((c, start, half));
                stack.push((c + 1, start + half, count - half));
            }
            tree.nodes[node].start = start as u32;
            tree.nodes[node].count = count as u32;
        }
        let order: Vec<u32> = items.iter().map(|&(_, i)| i).collect();
        // Points in tree order, so that every node's points are contiguous.
        let points: Vec<GatherPoint> = order.iter().map(|&i| tree.points[i as usize]).collect();
        let forms: Vec<_> = order.iter().map(|&i| forms[i as usize]).collect();
        tree.points = points;
        tree.cdf = Vec::with_capacity(n + 1);
        let mut acc = 0.0f32;
        tree.cdf.push(acc);
        for g in &tree.points {
            acc += g.strength.luminance().max(0.0);
            tree.cdf.push(acc);
        }
        // Children come after their parent: fill bottom-up, leaves from their points,
        // interior nodes from their children (the normal cone from the points again: its
        // axis is the mean of the normals below, its angle the widest from that axis).
        let mut normal_sums = vec![(Vec3::ZERO, None::<Vec3>); tree.nodes.len()];
        for k in (0..tree.nodes.len()).rev() {
            let nd = tree.nodes[k];
            let range = nd.start as usize..(nd.start + nd.count) as usize;
            let mut out = if nd.is_leaf() {
                let (out, sums) = tree.summary(range.clone(), &forms[range]);
                normal_sums[k] = sums;
                out
            } else {
                let (c0, c1) = (nd.children as usize, nd.children as usize + 1);
                let (a, b) = (&tree.nodes[c0], &tree.nodes[c1]);
                let (sa, sb) = (normal_sums[c0], normal_sums[c1]);
                normal_sums[k] = (sa.0 + sb.0, sa.1.or(sb.1));
                let mut out = GatherNode {
                    bounds: a.bounds.union(b.bounds),
                    strength: a.strength + b.strength,
                    diffuse_max: max_rgb(a.diffuse_max, b.diffuse_max),
                    glossy_max: max_rgb(a.glossy_max, b.glossy_max),
                    glossy: a.glossy || b.glossy,
                    time_min: a.time_min.min(b.time_min),
                    time_max: a.time_max.max(b.time_max),
                    ..tree.leaf_placeholder()
                };
                out.set_normal_cone(normal_sums[k], &forms[range]);
                out
            };
            out.children = nd.children;
            out.start = nd.start;
            out.count = nd.count;
            tree.nodes[k] = out;
        }
        if tree.nodes[0].time_min != tree.nodes[0].time_max {
            tree.per_instant_strengths();
        }
        tree
    }

    /// Fills `instants`/`spans`: per node, its points' strength summed per instant. Bottom-up
    /// (children come after their parent): a node's list merges its children's sorted lists.
    fn per_instant_strengths(&mut self) {
        let n = self.nodes.len();
        self.spans = vec![(0, 0); n];
        self.instants.clear();
        for k in (0..n).rev() {
            let nd = self.nodes[k];
            let first = self.instants.len();
            if nd.is_leaf() {
                // Leaves hold one point each (`build` splits down to single points).
                debug_assert_eq!(nd.count, 1);
                let g = &self.points[nd.start as usize];
                self.instants.push((g.sp.time, g.strength));
            } else {
                let (a, b) = (
                    self.spans[nd.children as usize],
                    self.spans[nd.children as usize + 1],
                );
                let (mut i, mut j) = (a.0 as usize, b.0 as usize);
                let (ia, ib) = (i + a.1 as usize, j + b.1 as usize);
                while i < ia || j < ib {
                    let take_a = j >= ib || (i < ia && self.instants[i].0 <= self.instants[j].0);
                    let (t, s) = if take_a {
                        i += 1;
                        self.instants[i - 1]
                    } else {
                        j += 1;
                        self.instants[j - 1]
                    };
                    push_merged(&mut self.instants, first, t, s);
                }
            }
            self.spans[k] = (first as u32, (self.instants.len() - first) as u32);
        }
    }

    /// A point below node `n` drawn ∝ strength luminance with `u` ∈ [0, 1) (uniformly when
    /// all its points are black): the index into `points`.
    pub fn draw(&self, n: u32, u: f32) -> u32 {
        let nd = &self.nodes[n as usize];
        let (start, count) = (nd.start as usize, nd.count as usize);
        if count <= 1 {
            return nd.start;
        }
        let cdf = &self.cdf[start..=start + count];
        let (lo, hi) = (cdf[0], cdf[count]);
        if !(hi > lo) {
            return nd.start + ((u * count as f32) as usize).min(count - 1) as u32;
        }
        let x = lo + u * (hi - lo);
        // The first point whose interval [cdf[k], cdf[k+1]) holds x; black points have
        // empty intervals and are never found (rounding at the top end steps back to the last
        // point with weight).
        let mut k = cdf[1..].partition_point(|&c| c <= x).min(count - 1);
        while k > 0 && !(cdf[k + 1] > cdf[k]) {
            k -= 1;
        }
        (start + k) as u32
    }

    /// Node `n`'s strength per instant (empty when the tree has a single instant).
    pub fn instants_of(&self, n: u32) -> &[(u32, Rgb)] {
        match self.spans.get(n as usize) {
            Some(&(first, len)) => &self.instants[first as usize..(first + len) as usize],
            None => &[],
        }
    }

    fn leaf_placeholder(&self) -> GatherNode {
        GatherNode {
            bounds: Bounds3::EMPTY,
            strength: Rgb::ZERO,
            normal_axis: Vec3::Z,
            normal_cos: 1.0,
            diffuse_max: Rgb::ZERO,
            glossy_max: Rgb::ZERO,
            glossy: false,
            time_min: 0,
            time_max: 0,
            children: LEAF,
            start: 0,
            count: 0,
        }
    }

    /// A node's summary over its points, and the sum and first of its diffuse points'
    /// normals (for its parent's cone).
    fn summary(
        &self,
        range: std::ops::Range<usize>,
        forms: &[Form],
    ) -> (GatherNode, (Vec3, Option<Vec3>)) {
        let pts = &self.points[range];
        let mut nd = self.leaf_placeholder();
        nd.time_min = u32::MAX;
        let mut normal_sum = Vec3::ZERO;
        let mut first_normal = None;
        for (g, (form, glossy, directional)) in pts.iter().zip(forms) {
            nd.bounds = nd.bounds.union_point(g.sp.p);
            nd.strength += g.strength;
            nd.time_min = nd.time_min.min(g.sp.time);
            nd.time_max = nd.time_max.max(g.sp.time);
            match form {
                Some((k, n)) => {
                    nd.diffuse_max = max_rgb(nd.diffuse_max, *k);
                    normal_sum += *n;
                    first_normal.get_or_insert(*n);
                }
                None => {
                    // A direction-free material (isotropic phase) is bounded exactly by its
                    // value: splitting the node cannot tighten it.
                    nd.glossy |= *directional;
                    nd.glossy_max = max_rgb(nd.glossy_max, *glossy);
                }
            }
        }
        nd.set_normal_cone((normal_sum, first_normal), forms);
        (nd, (normal_sum, first_normal))
    }
}

impl GatherNode {
    /// The cone of the diffuse normals in `forms` (this node's points): axis their mean
    /// (`sums`: their sum and the first of them), half-angle the widest from it.
    fn set_normal_cone(
        &mut self,
        (normal_sum, first_normal): (Vec3, Option<Vec3>),
        forms: &[Form],
    ) {
        if let Some(n0) = first_normal {
            let axis = normal_sum.try_normalize().unwrap_or(n0);
            let c = forms
                .iter()
                .filter_map(|f| f.0.map(|(_, n)| axis.dot(n)))
                .fold(1.0f32, f32::min);
            self.normal_axis = axis;
            // Rounding margin: the cone must hold every normal.
            self.normal_cos = if c < -0.999 {
                -1.0
            } else {
                (c - 1e-6).max(-1.0)
            };
        }
    }
}
