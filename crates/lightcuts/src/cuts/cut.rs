//! Cut selection at one receiver (Lightcuts §4).
//!
//! Start from the roots of all light trees; repeatedly take the cluster with the largest error
//! bound and replace it by its two children, until that bound is at most `max_error` times the
//! total estimate (Weber's law: 2% is about the smallest visible change) or the cut holds
//! `max_cut` nodes. One child shares its parent's representative, so its M·G·V is reused:
//! each refinement casts at most one new shadow ray.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::bounds;
use crate::color::Rgb;
use crate::integrators::brute::response;
use crate::integrators::{SampleStats, ShadingPoint};
use crate::lights::PointLights;
use crate::lighttree::{LightNode, LightTree, LightTrees, LightType};
use crate::scene::Scene;

#[derive(Clone, Copy, Debug)]
pub struct CutOptions {
    /// Refine while the largest bound exceeds this fraction of the total (default 2%).
    pub max_error: f32,
    /// Most nodes in a cut (default 1000).
    pub max_cut: usize,
}

impl Default for CutOptions {
    fn default() -> Self {
        CutOptions {
            max_error: 0.02,
            max_cut: 1000,
        }
    }
}

/// A node of the current cut.
#[derive(Clone, Copy, Debug)]
struct Entry {
    kind: LightType,
    node: u32,
    /// M·G·V of the representative at unit intensity.
    response: Rgb,
    estimate: Rgb,
    /// Upper bound on |true − estimate| (luminance); 0 for leaves.
    bound: f32,
    /// False once refined (replaced by its children).
    live: bool,
}

#[derive(PartialEq)]
struct ByBound(f32, u32);
impl Eq for ByBound {}
impl PartialOrd for ByBound {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for ByBound {
    fn cmp(&self, o: &Self) -> Ordering {
        self.0.total_cmp(&o.0).then(o.1.cmp(&self.1))
    }
}

fn tree(trees: &LightTrees, kind: LightType) -> &LightTree {
    match kind {
        LightType::Omni => &trees.omni,
        LightType::Oriented => &trees.oriented,
        LightType::Directional => &trees.directional,
    }
}

/// M·G·V at unit intensity of light `index` of type `kind`.
fn light_response(
    scene: &Scene,
    lights: &PointLights,
    sp: &ShadingPoint,
    kind: LightType,
    index: u32,
    stats: &mut SampleStats,
) -> Rgb {
    let i = index as usize;
    match kind {
        LightType::Omni => {
            let l = &lights.omni[i];
            response(scene, sp, l.geometry(sp.p), Some(l.position), stats)
        }
        LightType::Oriented => {
            let l = &lights.oriented[i];
            response(scene, sp, l.geometry(sp.p), Some(l.position), stats)
        }
        LightType::Directional => {
            let l = &lights.directional[i];
            response(scene, sp, l.geometry(sp.p), None, stats)
        }
    }
}

/// Error bound of a cluster: luminance of M_ub ⊙ I_C times G_ub (visibility bounded by 1).
/// Leaves are exact.
fn cluster_bound(scene: &Scene, sp: &ShadingPoint, kind: LightType, node: &LightNode) -> f32 {
    if node.is_leaf() {
        return 0.0;
    }
    let g = bounds::geometric_bound(kind, node, sp.p);
    if !(g > 0.0) {
        return 0.0;
    }
    let dirs = bounds::to_local_box(&sp.frame, &bounds::direction_box(kind, node, sp.p));
    let m = scene.bsdfs[sp.bsdf].eval_bound(sp.uv, sp.to_view, &dirs);
    let b = (m * node.intensity).luminance() * g;
    // An unbounded cluster (receiver inside its box) must be refined.
    if b.is_nan() {
        f32::INFINITY
    } else {
        b
    }
}

/// Result of one cut: the estimate and what it cost.
#[derive(Clone, Copy, Debug, Default)]
pub struct CutResult {
    pub value: Rgb,
    /// Sum of the final cut's cluster bounds: |value − exact| ≤ this (luminance), always.
    pub bound_sum: f32,
    pub size: usize,
    pub max_cut_hit: bool,
}

/// Chooses a cut for `sp` and returns the summed cluster estimates.
pub fn lightcut(
    scene: &Scene,
    lights: &PointLights,
    trees: &LightTrees,
    sp: &ShadingPoint,
    opts: &CutOptions,
    stats: &mut SampleStats,
) -> CutResult {
    let mut cut: Vec<Entry> = Vec::with_capacity(64);
    let mut heap: BinaryHeap<ByBound> = BinaryHeap::with_capacity(64);
    let mut total = Rgb::ZERO;
    let push = |e: Entry, cut: &mut Vec<Entry>, heap: &mut BinaryHeap<ByBound>| {
        if e.bound > 0.0 {
            heap.push(ByBound(e.bound, cut.len() as u32));
        }
        cut.push(e);
    };
    for kind in [LightType::Omni, LightType::Oriented, LightType::Directional] {
        let t = tree(trees, kind);
        let Some(root) = t.root() else { continue };
        let r = light_response(scene, lights, sp, kind, root.rep, stats);
        let e = Entry {
            kind,
            node: 0,
            response: r,
            estimate: r * root.intensity,
            bound: cluster_bound(scene, sp, kind, root),
            live: true,
        };
        total += e.estimate;
        push(e, &mut cut, &mut heap);
    }
    let mut size = cut.len();
    let mut max_cut_hit = false;
    while let Some(ByBound(bound, idx)) = heap.pop() {
        if bound <= opts.max_error * total.luminance() {
            break;
        }
        if size >= opts.max_cut {
            max_cut_hit = true;
            break;
        }
        let parent = cut[idx as usize];
        let t = tree(trees, parent.kind);
        let pnode = &t.nodes[parent.node as usize];
        total = total - parent.estimate;
        for c in [pnode.children, pnode.children + 1] {
            let cnode = &t.nodes[c as usize];
            // The child that kept the parent's representative reuses its shadow ray.
            let r = if cnode.rep == pnode.rep {
                parent.response
            } else {
                light_response(scene, lights, sp, parent.kind, cnode.rep, stats)
            };
            let e = Entry {
                kind: parent.kind,
                node: c,
                response: r,
                estimate: r * cnode.intensity,
                bound: cluster_bound(scene, sp, parent.kind, cnode),
                live: true,
            };
            total += e.estimate;
            push(e, &mut cut, &mut heap);
        }
        cut[idx as usize].live = false;
        size += 1;
    }
    // Re-sum the live nodes: the running total drifts with each subtraction.
    let value = cut
        .iter()
        .filter(|e| e.live)
        .fold(Rgb::ZERO, |acc, e| acc + e.estimate);
    let bound_sum = cut.iter().filter(|e| e.live).map(|e| e.bound).sum();
    CutResult {
        value,
        bound_sum,
        size,
        max_cut_hit,
    }
}
