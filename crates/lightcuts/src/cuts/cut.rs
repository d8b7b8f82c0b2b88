//! Cut selection at one receiver (Lightcuts §4).
//!
//! Start from the roots of all light trees; repeatedly take the cluster with the largest error
//! bound and replace it by its two children, until that bound is at most `max_error` times the
//! total estimate (Weber's law: 2% is about the smallest visible change; 1.5% by default, see
//! [`CutOptions::max_error`]) or the cut holds `max_cut` nodes. One child shares its parent's
//! representative, so its M·G·V is reused: each refinement casts at most one new shadow ray.
//! The final cut's clusters are then resolved from a few lights each, a ray apiece
//! ([`resolve_estimates`]).

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::bounds;
use super::response::{light_response, light_unshadowed};
use crate::color::Rgb;
use crate::integrators::brute::{count_indirect, visible};
use crate::integrators::bsdf_mis;
use crate::integrators::{SampleStats, ShadingPoint};
use crate::lights::PointLights;
use crate::lighttree::{LightTree, LightTrees, LightType};
use crate::math::sampling::Rng;
use crate::scene::Scene;

#[derive(Clone, Copy, Debug)]
pub struct CutOptions {
    /// Refine while the largest bound exceeds this fraction of the total (default 1.5%:
    /// Weber's 2% is per cluster, and a pixel's error sums those of its largest clusters;
    /// with the resolved estimate, 1.5% keeps 99% of pixels within 2% of the exact sum at
    /// 100k lights, docs/eps-sweep-100k-resolved.txt).
    pub max_error: f32,
    /// Most nodes in a cut (default 1000).
    pub max_cut: usize,
    pub representatives: Representatives,
    /// Depth below a cluster whose nodes' representatives estimate it, each with its own
    /// shadow ray (0: the representative alone, as in Lightcuts 2005); see
    /// [`resolve_estimates`].
    pub estimate_depth: u8,
    /// When a cut stops at `max_cut`, its clusters are estimated from this many levels down
    /// instead (0: as any other cut).
    pub max_cut_shadow_depth: u8,
}

/// How a cluster's representative light is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Representatives {
    /// The one chosen at build time (Lightcuts 2005): errors are smooth but correlated over
    /// the image (a whole region shares a cluster's error).
    Fixed,
    /// Drawn again for every shading point ∝ intensity among the cluster's lights (as a
    /// descent choosing children ∝ intensity would): the same distribution, but errors
    /// decorrelate into noise that averages out over samples. The child holding the parent's light still reuses its ray.
    PerSample,
    /// Per sample for directional lights (environment maps, sky, sun), fixed for the others.
    /// A distant cluster is seen alike from the whole image, so a fixed representative's error
    /// becomes image-wide bias (`scenes/envmap-spheres`, 16 spp: −0.72% fixed, −0.04% per
    /// sample); local clusters' errors already vary from pixel to pixel, and per-sample draws
    /// there add noise where visibility is all-or-nothing.
    Auto,
}

impl Representatives {
    fn per_sample(self, kind: LightType) -> bool {
        match self {
            Representatives::Fixed => false,
            Representatives::PerSample => true,
            Representatives::Auto => kind == LightType::Directional,
        }
    }
}

impl Default for CutOptions {
    fn default() -> Self {
        CutOptions {
            max_error: 0.015,
            max_cut: 1000,
            representatives: Representatives::Auto,
            estimate_depth: 2,
            // Full cuts resolved one level deeper cost twice the rays for no measured gain
            // once every cut resolves its clusters (0.68% vs 0.72% of pixels over 2%).
            max_cut_shadow_depth: 0,
        }
    }
}

/// A representative light and, for one drawn per sample ([`descend`]), its leaf's
/// depth-first position in the tree, which tells every node whether it holds the light.
#[derive(Clone, Copy, Debug)]
pub(super) struct RepPath {
    pub(super) rep: u32,
    /// [`NO_LEAF`] for a representative fixed at build time.
    pos: u32,
}

/// `RepPath::pos` of a representative whose leaf is not known.
const NO_LEAF: u32 = u32::MAX;

impl RepPath {
    /// The representative fixed at build time, without its leaf.
    pub(super) fn fixed(t: &LightTree, node: u32, time: u32) -> Self {
        RepPath {
            rep: t.rep_at(node, time),
            pos: NO_LEAF,
        }
    }
    /// The node `levels` below `node` (or the leaf met before) that the light lies under;
    /// `None` where its leaf is not known.
    pub(super) fn node_below(self, t: &LightTree, node: u32, levels: u8) -> Option<u32> {
        if self.pos == NO_LEAF {
            return None;
        }
        let mut n = node;
        for _ in 0..levels {
            let nd = &t.nodes[n as usize];
            if nd.is_leaf() {
                break;
            }
            n = match t.holds(nd.children, self.pos) {
                true => nd.children,
                false => nd.children + 1,
            };
        }
        Some(n)
    }
    /// True when the light's leaf is known (a light drawn by [`descend`]), so that nodes can
    /// tell whether they hold it.
    pub(super) fn has_path(self) -> bool {
        self.pos != NO_LEAF
    }
    /// This representative for node `child` of its node, if the light lies below it.
    pub(super) fn below(self, t: &LightTree, child: u32) -> Option<Self> {
        (self.pos != NO_LEAF && t.holds(child, self.pos)).then_some(self)
    }
}

/// Draws a light below `node` ∝ intensity (at instant `time`), with its leaf.
pub(super) fn descend(t: &LightTree, node: u32, time: u32, rng: &mut Rng) -> RepPath {
    // A leaf is its own draw (no random number, no search).
    if t.nodes[node as usize].is_leaf() {
        return RepPath {
            rep: t.rep_at(node, time),
            pos: t.leaf_position(node),
        };
    }
    if t.is_timed(node) {
        // Per-instant weights: a descent choosing each child ∝ its weight at `time`.
        let mut n = node;
        while !t.nodes[n as usize].is_leaf() {
            n = t.nodes[n as usize].children + step(t, n, time, rng) as u32;
        }
        return RepPath {
            rep: t.rep_at(n, time),
            pos: t.leaf_position(n),
        };
    }
    // Below a node without moving lights every weight holds at every instant: one binary
    // search over the leaves' running sums.
    let pos = t.draw_static(node, rng.next_f32());
    RepPath {
        rep: t.leaf_light(pos),
        pos,
    }
}

/// At interior node `n`, true to go right: children chosen ∝ intensity at `time`.
fn step(t: &LightTree, n: u32, time: u32, rng: &mut Rng) -> bool {
    let c = t.nodes[n as usize].children;
    let (wa, wb) = (t.weight_at(c, time), t.weight_at(c + 1, time));
    let p_a = if wa + wb > 0.0 { wa / (wa + wb) } else { 0.5 };
    rng.next_f32() >= p_a
}

/// A node of the current cut.
#[derive(Clone, Copy, Debug)]
struct Entry {
    kind: LightType,
    node: u32,
    /// M·G·V of the representative at unit intensity.
    response: Rgb,
    /// Indirect lights: unclamped / clamped G of the representative (1 otherwise).
    clamp_ratio: f32,
    /// What the representative's shadow ray found (`None`: M·G was zero, no ray).
    vis: Option<Rgb>,
    /// The representative used (per-sample mode: with its path below the node).
    rep: RepPath,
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
    trees.get(kind)
}

/// The final estimates of the cut's clusters with fixed representatives: M·G·V·I summed
/// over the representatives of its nodes `depth` levels down (fewer where leaves come
/// first), each weighted by its node's intensity and tested by its own shadow ray (the
/// representative's ray, cast during refinement, is reused). Lightcuts 2005 uses the
/// representative alone (depth 0). A converged cut's error comes from its largest clusters
/// (their bounds are near the threshold and within a few times their true light): partly
/// from the cosine, 1/d² and spot profiles varying across them, mostly from clusters that are
/// partly shadowed, which one ray cannot tell (`cut_error_sources`). Resolving both there
/// costs fewer rays than refining the cut until single rays are good enough: at 100k lights,
/// max-error 0.015 with four lights per cluster is more accurate than 0.004 with one, in
/// about half the time (docs/eps-sweep-100k-resolved.txt). Only the final cut's nodes are
/// re-estimated: refinement decisions use the plain representative. Each term is at most
/// the cluster's M_ub·G_ub·I, so the estimate stays within [0, bound] and the error bound
/// holds.
#[allow(clippy::too_many_arguments)]
fn resolve_estimates(
    scene: &Scene,
    lights: &PointLights,
    trees: &LightTrees,
    sp: &ShadingPoint,
    cut: &mut [Entry],
    depth: u8,
    representatives: Representatives,
    stats: &mut SampleStats,
) {
    // In three passes, first the nodes below every cluster, then every M·G, then the rays:
    // the tree's and the lights' memory loads then overlap instead of each waiting behind a
    // ray (they were a fifth of the time at 100k lights).
    let mut below: Vec<(u32, u32)> = Vec::with_capacity(cut.len() << depth.min(4));
    for (i, e) in cut.iter_mut().enumerate() {
        if e.live && e.bound > 0.0 && !representatives.per_sample(e.kind) {
            let (subs, n) = nodes_below(tree(trees, e.kind), e.node, depth);
            below.extend(subs[..n].iter().map(|&s| (i as u32, s)));
            e.estimate = Rgb::ZERO;
        }
    }
    let mut unseen = Vec::with_capacity(below.len());
    for &(i, s) in &below {
        let e = &mut cut[i as usize];
        let t = tree(trees, e.kind);
        let s_rep = t.rep_at(s, sp.time);
        let intensity = t.intensity_at(s, sp.time);
        if s_rep == t.rep_at(e.node, sp.time) && e.vis.is_some() {
            // M·G·V known from refinement.
            e.estimate += e.response * intensity;
            continue;
        }
        if let Some((mg, ray, _)) = light_unshadowed(scene, lights, sp, e.kind, s_rep) {
            unseen.push((i, mg * intensity, ray));
        }
    }
    for (i, v, ray) in unseen {
        cut[i as usize].estimate += v * visible(scene, sp, ray, stats);
    }
}

/// The nodes `depth` levels below `node` (at most 16; a leaf met earlier stands for itself).
fn nodes_below(t: &LightTree, node: u32, depth: u8) -> ([u32; 16], usize) {
    let (mut subs, mut n) = ([node; 16], 1);
    for _ in 0..depth.min(4) {
        let mut next = [0u32; 16];
        let mut m = 0;
        for &s in &subs[..n] {
            let sn = &t.nodes[s as usize];
            if sn.is_leaf() {
                next[m] = s;
                m += 1;
            } else {
                next[m] = sn.children;
                next[m + 1] = sn.children + 1;
                m += 2;
            }
        }
        (subs, n) = (next, m);
    }
    (subs, n)
}

/// Error bound of a cluster: luminance of M_ub ⊙ I_C times G_ub (visibility bounded by 1).
/// Leaves are exact.
fn cluster_bound(
    scene: &Scene,
    lights: &PointLights,
    sp: &ShadingPoint,
    t: &LightTree,
    index: u32,
) -> f32 {
    let kind = t.kind;
    let node = &t.nodes[index as usize];
    if node.is_leaf() {
        return 0.0;
    }
    let g = bounds::light_bound(t, node, sp.p, lights.indirect_min_dist2);
    if !(g > 0.0) {
        return 0.0;
    }
    let dirs = bounds::to_local_box(&sp.frame, &bounds::direction_box(kind, node, sp.p));
    let m = scene.bsdfs[sp.bsdf].eval_bound(sp.uv, sp.to_view, &dirs);
    let intensity = t.intensity_at(index, sp.time);
    let mut b = (m * intensity).luminance() * g;
    // Lights shared with BSDF samples: their weighted terms, and any representative's
    // estimate, have a bound of their own, whatever the distances (tight in sharp lobes).
    if let (Some(p), Some(lobe)) = (t.mis_density_max(index), bsdf_mis::lobe_at(lights, sp)) {
        if lobe.is_whole() {
            b = b.min(bsdf_mis::area_bound(&lobe, intensity * p).luminance());
        }
    }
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

/// Chooses a cut for `sp` and returns the summed cluster estimates. `known` is light found
/// otherwise (BSDF samples): part of the total the clusters' bounds are compared with, not
/// of the value returned.
#[allow(clippy::too_many_arguments)]
pub fn lightcut(
    scene: &Scene,
    lights: &PointLights,
    trees: &LightTrees,
    sp: &ShadingPoint,
    opts: &CutOptions,
    known: Rgb,
    rng: &mut Rng,
    stats: &mut SampleStats,
) -> CutResult {
    lightcut_nodes(scene, lights, trees, sp, opts, known, rng, stats).0
}

/// [`lightcut`], also returning every node it evaluated (`live` marks the final cut).
#[allow(clippy::too_many_arguments)]
fn lightcut_nodes(
    scene: &Scene,
    lights: &PointLights,
    trees: &LightTrees,
    sp: &ShadingPoint,
    opts: &CutOptions,
    known: Rgb,
    rng: &mut Rng,
    stats: &mut SampleStats,
) -> (CutResult, Vec<Entry>) {
    // Behind delta bounces, with a bounded max_depth, only the VPLs that keep the path short
    // enough.
    let trees = trees.for_eye_vertex(lights, sp.eye_vertex);
    let mut cut: Vec<Entry> = Vec::with_capacity(64);
    let mut heap: BinaryHeap<ByBound> = BinaryHeap::with_capacity(64);
    let mut total = known;
    let push = |e: Entry, cut: &mut Vec<Entry>, heap: &mut BinaryHeap<ByBound>| {
        if e.bound > 0.0 {
            heap.push(ByBound(e.bound, cut.len() as u32));
        }
        cut.push(e);
    };
    for kind in LightType::ALL {
        let t = tree(trees, kind);
        if t.root().is_none() {
            continue;
        }
        let rep = if opts.representatives.per_sample(kind) {
            descend(t, 0, sp.time, rng)
        } else {
            RepPath::fixed(t, 0, sp.time)
        };
        let (r, clamp_ratio, vis) = light_response(scene, lights, sp, kind, rep.rep, stats);
        let e = Entry {
            kind,
            node: 0,
            response: r,
            clamp_ratio,
            vis,
            rep,
            estimate: r * t.intensity_at(0, sp.time),
            bound: cluster_bound(scene, lights, sp, t, 0),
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
            // The child that holds the parent's representative reuses its shadow ray.
            let (rep, reuse) = if opts.representatives.per_sample(parent.kind) {
                match parent.rep.below(t, c) {
                    Some(path) => (path, true),
                    None => (descend(t, c, sp.time, rng), false),
                }
            } else {
                (
                    RepPath::fixed(t, c, sp.time),
                    t.rep_at(c, sp.time) == t.rep_at(parent.node, sp.time),
                )
            };
            let (r, clamp_ratio, vis) = if reuse {
                (parent.response, parent.clamp_ratio, parent.vis)
            } else {
                light_response(scene, lights, sp, parent.kind, rep.rep, stats)
            };
            let e = Entry {
                kind: parent.kind,
                node: c,
                response: r,
                clamp_ratio,
                vis,
                rep,
                estimate: r * t.intensity_at(c, sp.time),
                bound: cluster_bound(scene, lights, sp, t, c),
                live: true,
            };
            total += e.estimate;
            push(e, &mut cut, &mut heap);
        }
        cut[idx as usize].live = false;
        size += 1;
    }
    // A full cut is in shadow (the total is small, visibility unbounded): its clusters are
    // resolved deeper.
    let depth = if max_cut_hit && opts.max_cut_shadow_depth > 0 {
        opts.max_cut_shadow_depth
    } else {
        opts.estimate_depth
    };
    if depth > 0 {
        resolve_estimates(
            scene,
            lights,
            trees,
            sp,
            &mut cut,
            depth,
            opts.representatives,
            stats,
        );
    }
    // Re-sum the live nodes: the running total drifts with each subtraction.
    let value = cut
        .iter()
        .filter(|e| e.live)
        .fold(Rgb::ZERO, |acc, e| acc + e.estimate);
    let bound_sum = cut.iter().filter(|e| e.live).map(|e| e.bound).sum();
    for e in cut.iter().filter(|e| e.live && e.kind.is_indirect()) {
        count_indirect(stats, e.estimate, e.clamp_ratio);
    }
    (
        CutResult {
            value,
            bound_sum,
            size,
            max_cut_hit,
        },
        cut,
    )
}

#[cfg(test)]
mod diagnostics {
    //! Where a cut's error comes from (run by hand: `cargo test --release -p lightcuts
    //! cut_error_sources -- --ignored --nocapture`).
    use super::*;
    use crate::generate::{write_room_file, RoomOptions};
    use crate::integrators::trace_eye;
    use crate::lighttree::BuildOptions;
    use crate::math::Vec2;

    fn exact(
        scene: &Scene,
        lights: &PointLights,
        t: &LightTree,
        kind: LightType,
        node: u32,
        sp: &ShadingPoint,
        vis: &mut (u32, u32),
    ) -> Rgb {
        let n = &t.nodes[node as usize];
        if n.is_leaf() {
            let mut st = SampleStats::default();
            let r = light_response(scene, lights, sp, kind, n.rep, &mut st).0;
            if r.luminance() > 0.0 {
                vis.0 += 1;
            } else {
                vis.1 += 1;
            }
            return r * n.intensity;
        }
        exact(scene, lights, t, kind, n.children, sp, vis)
            + exact(scene, lights, t, kind, n.children + 1, sp, vis)
    }

    #[test]
    #[ignore]
    fn cut_error_sources() {
        let n: usize = std::env::var("DIAG_LIGHTS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(10000);
        let eps: f32 = std::env::var("DIAG_EPS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0.02);
        let dir = std::env::temp_dir().join(format!("lc-diag-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("room.xml");
        write_room_file(
            &path,
            &RoomOptions {
                lights: n,
                res: 128,
                ..Default::default()
            },
        )
        .unwrap();
        let diag = crate::Diagnostics::new(false);
        let scene = crate::scene::load(&path, &Default::default(), &diag).unwrap();
        let lights = crate::lights::from_scene(&scene, &Default::default());
        let trees = LightTrees::build(
            &lights,
            &BuildOptions::agglomerative(scene.bounds.diagonal().length()),
        );
        let opts = CutOptions {
            max_error: eps,
            ..Default::default()
        };
        let mut rng = Rng::new(1, 2);
        // Error budget: squared error per category, summed over shading points (relative to total).
        let (mut e_clean, mut e_mixed, mut e_total, mut pts, mut over) = (0f64, 0f64, 0f64, 0, 0);
        let mut ratio_hist = [0u32; 10];
        // Squared error by looseness: bound / exact contribution, in octaves.
        let mut by_loose = [0f64; 12];
        let mut by_size = [0f64; 12];
        for k in 0..400u32 {
            let px = Vec2::new(((k * 37) % 128) as f32 + 0.5, ((k * 53) % 96) as f32 + 0.5);
            let (ray, tmax) = scene.camera.generate_ray(px, Vec2::splat(0.5));
            let eye = trace_eye(&scene, ray, tmax, 0, &mut rng);
            let Some(sp) = eye.shading else { continue };
            let mut st = SampleStats::default();
            let (res, cut) = lightcut_nodes(
                &scene,
                &lights,
                &trees,
                &sp,
                &opts,
                Rgb::ZERO,
                &mut rng,
                &mut st,
            );
            let mut truth = 0f64;
            let mut errs = Vec::new();
            for e in cut.iter().filter(|e| e.live) {
                let mut vis = (0, 0);
                let ex = exact(
                    &scene,
                    &lights,
                    tree(&trees, e.kind),
                    e.kind,
                    e.node,
                    &sp,
                    &mut vis,
                );
                truth += ex.luminance() as f64;
                errs.push((
                    (e.estimate.luminance() - ex.luminance()) as f64,
                    e.bound as f64,
                    vis.0 > 0 && vis.1 > 0,
                    ex.luminance() as f64,
                ));
            }
            if !(truth > 0.0) || res.max_cut_hit {
                continue;
            }
            pts += 1;
            let err: f64 = errs.iter().map(|x| x.0).sum();
            if (err / truth).abs() > 0.02 {
                over += 1;
            }
            e_total += (err / truth).powi(2);
            for (d, b, mixed, ex) in &errs {
                let r = (d / truth).powi(2);
                if *b > 0.0 {
                    let l = (b / ex.max(1e-30)).log2().clamp(0.0, 11.0) as usize;
                    by_loose[l] += r;
                    let sz = (-(b / truth).log2()).clamp(0.0, 11.0) as usize;
                    by_size[sz] += r;
                }
                if *mixed {
                    e_mixed += r
                } else {
                    e_clean += r
                }
                if *b > 0.0 {
                    ratio_hist[((d.abs() / b) * 10.0).min(9.0) as usize] += 1;
                }
            }
        }
        println!("lights {n} eps {eps}: {pts} points (max-cut ones left out), {over} over 2%");
        println!("rms rel error {:.4}; sum of per-node squared errors: clean {:.3e}, mixed-visibility {:.3e} (total {:.3e}; cross terms = rest)",
            (e_total / pts as f64).sqrt(), e_clean, e_mixed, e_total);
        println!("|error|/bound histogram (tenths): {ratio_hist:?}");
        println!(
            "squared error by log2(bound/exact): {:?}",
            by_loose.map(|x| (x * 1e3).round() / 1e3)
        );
        println!(
            "squared error by -log2(bound/total): {:?}",
            by_size.map(|x| (x * 1e3).round() / 1e3)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lights::OmniLight;
    use crate::lighttree::{BuildMethod, BuildOptions};
    use crate::math::Vec3;

    /// A per-pair draw below a node of static lights (`descend`, one search over the leaves'
    /// running sums) picks each light ∝ its intensity (χ² over 24 lights, one of them black
    /// and never drawn), and the nodes holding its leaf lead to the light drawn.
    #[test]
    fn static_descent_draws_lights_proportional_to_intensity() {
        let mut rng = Rng::new(5, 17);
        let mut lights = PointLights::default();
        for k in 0..24 {
            let s = if k == 7 {
                0.0
            } else {
                0.1 + 3.0 * rng.next_f32()
            };
            lights.omni.push(OmniLight {
                position: Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 10.0,
                intensity: Rgb::new(s, 0.5 * s, 0.25 * s),
                spot: None,
            });
        }
        let trees = LightTrees::build(
            &lights,
            &BuildOptions {
                method: BuildMethod::Agglomerative,
                seed: 3,
                scene_diagonal: 10.0,
            },
        );
        let t = &trees.omni;
        let draws = 200_000;
        let mut counts = [0u32; 24];
        for _ in 0..draws {
            let path = descend(t, 0, 0, &mut rng);
            let n = path.node_below(t, 0, 64).unwrap();
            assert!(t.nodes[n as usize].is_leaf(), "the path ends above a leaf");
            assert_eq!(t.nodes[n as usize].rep, path.rep, "path and light disagree");
            counts[path.rep as usize] += 1;
        }
        let total: f32 = lights.omni.iter().map(|l| l.intensity.sum()).sum();
        let mut chi2 = 0.0f64;
        for (k, l) in lights.omni.iter().enumerate() {
            let expected = draws as f64 * (l.intensity.sum() / total) as f64;
            if expected == 0.0 {
                assert_eq!(counts[k], 0, "a black light was drawn");
                continue;
            }
            let d = counts[k] as f64 - expected;
            chi2 += d * d / expected;
        }
        // 22 degrees of freedom: the 0.999 quantile is 48.3.
        assert!(chi2 < 48.3, "χ² = {chi2}");
    }
}
