//! The product-graph cut of Multidimensional Lightcuts (§5): one cut per pixel over pairs
//! (gather node, light node). The graph is never built: a pair is refined by splitting either
//! its gather node or its light node, from the roots (gather root, each light tree's root).
//!
//! Estimate of a pair: S_G ⊙ M·G·V(g_rep, l_rep) ⊙ I_L(t), t the gather representative's
//! instant and l_rep a light of the light node present then, so only same-instant pairs
//! interact; one shadow ray, reused by the child pair that keeps both representatives. l_rep
//! is drawn per pair ∝ intensity for clusters of static lights (a build-time one is shared by
//! every pair and pixel that meets the cluster, and its error became a −1.1% bias with fog
//! and moving lights), the per-instant build-time one (`rep_at`) where moving lights lie
//! below. The gather representative is drawn per pair (∝ strength, from the gather tree's
//! prefix sums): with one fixed per gather node, every light cluster paired with it
//! would share its visibility, and a pixel across a shadow edge would carry that one point's
//! error in hundreds of pairs at once (measured: 4.9% mean error against the exact pairs on a
//! 1000-light room at 16 spp); drawn per pair, those errors are independent and average out.
//!
//! Bound: luminance of S_G ⊙ I_L ⊙ M_ub times G_ub over both clusters: distances from the
//! origin to the Minkowski difference box L_box − G_box, the receivers' cosine over the
//! gather cluster's normal cone against that box, the light's own cone. Refinement stops
//! when the largest bound is at most `max_error` of the pixel's total estimate.

use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::bounds::{cos_bound, light_bound, to_local_box};
use super::cut::{descend, RepPath, Representatives};
#[cfg(test)]
use super::response::light_geometry;
use super::response::{light_response, light_unshadowed};
use crate::bsdfs::Bsdf;
use crate::color::Rgb;
use crate::gather::tree::max_rgb;
use crate::gather::{GatherNode, GatherTree};
use crate::integrators::brute::{count_indirect, visible};
use crate::integrators::SampleStats;
use crate::lights::PointLights;
use crate::lighttree::{LightNode, LightTree, LightTrees, LightType};
use crate::math::sampling::{golden_next, Rng};
use crate::math::{Bounds3, Vec3};
use crate::scene::Scene;

/// Which tree a pair is refined in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RefineRule {
    /// The cluster that looks larger from the other: box diagonal over the distance between
    /// the boxes, plus the angular spread of its normals (gather) or light normals (oriented
    /// lights) or what a split narrows a spot cluster's cone by (omni); directional lights: the
    /// spread of their directions. A gather node whose bound
    /// uses the direction-free glossy maximum is split first (only that tightens it).
    Angular,
    /// Always the light side while it is not a leaf (the gather side only then): what a
    /// per-gather-point lightcut would do, for comparison.
    AlwaysLight,
}

#[derive(Clone, Copy, Debug)]
pub struct ProductOptions {
    /// Refine while the largest pair bound exceeds this fraction of the pixel's total.
    pub max_error: f32,
    /// Most pair nodes in a cut per gather point of the pixel, up to
    /// [`MAX_CUT_GATHER_POINTS`] of them: a pixel of N gather points stops at
    /// min(N, 4) × `max_cut` pairs, or at `max_cut` while its estimate is zero.
    pub max_cut: usize,
    pub rule: RefineRule,
    /// Levels below each final pair whose unshadowed light estimates it: this many on the
    /// gather side, at most [`LIGHT_ESTIMATE_DEPTH`] on the light side (0: the pair's
    /// representatives alone, as in the 2006 paper); see `Cutter::smoothed`.
    pub estimate_depth: u8,
    /// Light representatives: the build-time ones everywhere (`Fixed`), or, for clusters of
    /// static lights of every type, drawn per pair node ∝ intensity (`PerSample` and `Auto`
    /// alike; clusters with moving lights keep their per-instant build-time ones). Fixed ones
    /// are shared by every gather point of the pixel and by its neighbours, so a cluster's
    /// representative error repeats over the pair nodes and the pixels that use it instead
    /// of averaging out.
    pub representatives: Representatives,
}

impl Default for ProductOptions {
    fn default() -> Self {
        ProductOptions {
            // The 2006 paper's 2% leaves 3–8% of the pixels over 2% error in tests/mdlc.rs
            // (anti-aliasing, motion blur). On the mixed room with a tent filter (64 spp,
            // a 432-pixel window) 1% leaves 0.99% of them over 2% on average (seeds 3–9),
            // 0.8% 0.53% (seeds 3–49; 3 of 47 windows over 1%); with the final estimate's
            // two light-side levels of before, 0.6% gave 0.37% (seeds 3–29, none over 1%, a
            // cut 22% larger). With the stratified draws (`Strata`), seeds 3–159: 0.8% leaves
            // 0.35% over 2% (0.56% without), 1% 0.61% (on the all-effects wheel a cut 14%
            // smaller, 13% less CPU time). `sweep_of_the_accuracy_settings` (tests/mdlc.rs)
            // repeats such sweeps: over seeds 3–42, this default leaves 0.34% over 2% (worst
            // seed 1.2%); depth 1 at 0.6% 0.77% for 6% less CPU time; the paper's depth 0 at
            // 2% 33% (2.3× faster).
            max_error: 0.008,
            max_cut: 1000,
            rule: RefineRule::Angular,
            estimate_depth: 2,
            representatives: Representatives::Auto,
        }
    }
}

/// Gather points whose lightcut budget a pixel's cut may use (`ProductOptions::max_cut`).
/// One lightcut's 1000 pairs per pixel left 42% and 45% of the pixels of Bitterli's
/// veach-bidir and staircase2 (16 spp) short of the threshold, 1.27% mean error against the
/// exact pairs over nine windows of six public scenes; 4 gives 0.84%, 8 0.76%, one per gather
/// point 0.73%. More buys little where cuts never converge: at a shadow's edge the bound
/// (visibility 1) falls only as pairs reach single lights, and the bundled Cornell box at
/// 64 spp took 5.3 CPU s with 1000, 6.0 with 4, 11.0 with one budget per gather point, for
/// 1.77% → 1.23% mean error on those edges.
const MAX_CUT_GATHER_POINTS: usize = 4;

/// Light-side levels of a final pair's estimate (`ProductOptions::estimate_depth` caps it).
/// The gather side's sub-nodes each cast a shadow ray, and visibility across a gather
/// cluster is what the single representative estimates worst; the light side adds M·G
/// evaluations only. One level there (4 × 2 terms) instead of two (4 × 4): on the mixed room
/// over seeds 3–49, pixels over 2% 0.69% → 0.54% and mean error 0.27% → 0.31% (within the
/// seed-to-seed noise both); the all-effects motion-wheel 15% faster.
const LIGHT_ESTIMATE_DEPTH: u8 = 1;

/// A normal cone at least this narrow (cos of its half-angle; 0.26°) counts as one normal.
const FLAT_CONE_COS: f32 = 0.99999;

/// Gather nodes with at most this many points bound their material point by point
/// (`Bsdf::eval_bound` in each point's frame); larger ones use the node's cone and maxima.
const POINTWISE_MATERIAL: u32 = 8;

/// Upper bound on the receiver cosine max(0, n · ω) for normals n in the cone (axis,
/// cos α) and directions ω in the box `dirs`: cos(max(0, θ_min − α)), θ_min the smallest
/// angle between the axis and the box ([`cos_bound`]).
fn receiver_cos(axis: Vec3, cos_alpha: f32, dirs: &Bounds3) -> f32 {
    if cos_alpha <= -1.0 {
        return 1.0;
    }
    let c = cos_bound(axis, dirs).clamp(-1.0, 1.0);
    let ca = cos_alpha.min(1.0);
    if c >= ca {
        return 1.0;
    }
    let v = c * ca + (1.0 - c * c).max(0.0).sqrt() * (1.0 - ca * ca).max(0.0).sqrt();
    (v + 1e-6).clamp(0.0, 1.0)
}

/// max_g M_ub,g over the gather node's points for light directions in `dirs` (world vectors
/// from gather points towards lights, not normalised). The maximum, not the strength-weighted
/// mean: the estimate S_G · M(g_rep) must be within the bound too.
fn material_max(bsdfs: &[Bsdf], gt: &GatherTree, gn: &GatherNode, dirs: &Bounds3) -> Rgb {
    // Only direction-free points (isotropic phase; diffuse ones black): their value, exactly.
    if !gn.glossy && gn.diffuse_max.is_black() {
        return gn.glossy_max;
    }
    // Diffuse points with (nearly) one normal, a flat surface's: the cone's bound is the
    // point-by-point one, computed once.
    if gn.count <= POINTWISE_MATERIAL && (gn.glossy || gn.normal_cos < FLAT_CONE_COS) {
        let range = gn.start as usize..(gn.start + gn.count) as usize;
        let m = gt.points[range].iter().fold(Rgb::ZERO, |acc, g| {
            let local = to_local_box(&g.sp.frame, dirs);
            max_rgb(
                acc,
                bsdfs[g.sp.bsdf].eval_bound(g.sp.uv, g.sp.to_view, &local),
            )
        });
        return m;
    }
    let mut m = gn.glossy_max;
    if !gn.diffuse_max.is_black() {
        let c = receiver_cos(gn.normal_axis, gn.normal_cos, dirs);
        m = max_rgb(m, gn.diffuse_max * c);
    }
    m
}

/// Σ_g S_g ⊙ I_L(t_g) over the gather points below `g` = Σ_t S_G(t) ⊙ I_L(t): the light of
/// cluster `l` that the points of `g` meet, each at its own instant. `None` where it is just
/// S_G ⊙ I_L (one instant, or no light of a moving emitter below `l`).
fn time_matched(gt: &GatherTree, g: u32, lt: &LightTree, l: u32) -> Option<Rgb> {
    let gn = &gt.nodes[g as usize];
    if gn.time_min == gn.time_max {
        return None;
    }
    lt.matched(l, gt.instants_of(g), gn.strength)
}

/// Σ_g S_g ⊙ I_L(t_g) in every case: [`time_matched`] where that applies, else S_G ⊙ I_L at
/// the node's instant (one instant; or static lights, the same at every instant).
fn met_light(gt: &GatherTree, g: u32, lt: &LightTree, l: u32) -> Rgb {
    met_light_from(gt, g, lt, l, time_matched(gt, g, lt, l))
}

/// [`met_light`] with the pair's [`time_matched`] already known.
fn met_light_from(gt: &GatherTree, g: u32, lt: &LightTree, l: u32, matched: Option<Rgb>) -> Rgb {
    matched.unwrap_or_else(|| {
        let gn = &gt.nodes[g as usize];
        gn.strength * lt.intensity_at(l, gn.time_min)
    })
}

/// The largest f32 below 1 (the rescaled u of [`draw_gather_timed`] may round up to 1).
const ONE_BELOW: f32 = 1.0 - f32::EPSILON / 2.0;

/// A gather point below `g` drawn ∝ S_g · I_L(t_g) (luminance), by descending the tree with
/// each child weighted by its time-matched light ([`time_matched`]): with this draw the
/// estimate Σ_t S_G(t) I_L(t) · M·G·V(g, l) is unbiased and within the pair's bound.
/// `matched` is `g`'s own time-matched light. The matched sum being linear in the gather
/// strengths, a node's weight is the sum of its children's: each level computes the child
/// with fewer points and takes the other's as the rest (one search per level, not two).
/// `u` ∈ [0, 1) picks the point, nearby u nearby points in the tree's order.
fn draw_gather_timed(
    gt: &GatherTree,
    mut n: u32,
    lt: &LightTree,
    l: u32,
    matched: Rgb,
    mut u: f32,
) -> u32 {
    let weight = |c: u32| met_light(gt, c, lt, l).luminance().max(0.0);
    let mut w = matched.luminance().max(0.0);
    loop {
        let nd = &gt.nodes[n as usize];
        if nd.is_leaf() {
            return nd.start;
        }
        // A subtree at one instant: its light is one factor, the draw ∝ strength alone.
        if nd.time_min == nd.time_max {
            return gt.draw(n, u);
        }
        let (a, b) = (nd.children, nd.children + 1);
        let a_small = gt.nodes[a as usize].count <= gt.nodes[b as usize].count;
        let ws = weight(if a_small { a } else { b }).min(w);
        let wa = if a_small { ws } else { w - ws };
        // One number for the whole descent, rescaled at each level (the inverse of the
        // points' cumulative weights in tree order), so that nearby u give nearby points.
        let p_a = if w > 0.0 { wa / w } else { 0.5 };
        (n, w, u) = match u < p_a {
            true => (a, wa, u / p_a),
            false => (b, w - wa, (u - p_a) / (1.0 - p_a)),
        };
        u = u.clamp(0.0, ONE_BELOW);
    }
}

/// a / b per channel, 0 where b is (a part of a sum over b's lights: 0 ≤ a ≤ b).
fn ratio(a: Rgb, b: Rgb) -> Rgb {
    let r = |x: f32, y: f32| if y > 0.0 { (x / y).min(1.0) } else { 0.0 };
    Rgb::new(r(a.r(), b.r()), r(a.g(), b.g()), r(a.b(), b.b()))
}

/// The box of vectors from a gather cluster to a light cluster (L_box − G_box); for
/// directional lights, their box of directions.
fn pair_directions(kind: LightType, gn: &GatherNode, ln: &LightNode) -> Bounds3 {
    match kind {
        LightType::Directional => ln.bounds,
        _ if ln.bounds.is_empty() || gn.bounds.is_empty() => Bounds3::EMPTY,
        _ => Bounds3 {
            min: ln.bounds.min - gn.bounds.max,
            max: ln.bounds.max - gn.bounds.min,
        },
    }
}

/// Upper bound (luminance) on Σ_g Σ_l S_g M G I_l over every gather point below `g` and
/// every light below `l`, with visibility bounded by 1; 0 for a pair of leaves (exact).
/// `min_dist2` is the VPL clamp ([`PointLights::indirect_min_dist2`]).
pub fn pair_bound(
    bsdfs: &[Bsdf],
    min_dist2: f32,
    gt: &GatherTree,
    g: u32,
    lt: &LightTree,
    l: u32,
) -> f32 {
    bound_factors(bsdfs, min_dist2, gt, g, lt, l).map_or(0.0, |(m_ub, g_ub)| {
        combine(m_ub, g_ub, met_light(gt, g, lt, l))
    })
}

/// The two factors of a pair's bound: the largest material value M_ub over its gather points
/// and the directions to its lights, and G_ub; `None` where the bound is exactly 0 (a pair of
/// leaves, or G_ub = 0). Both also bound every pair below this one (subsets of its points,
/// lights and directions), which is what [`Cutter::pair`] uses them for.
fn bound_factors(
    bsdfs: &[Bsdf],
    min_dist2: f32,
    gt: &GatherTree,
    g: u32,
    lt: &LightTree,
    l: u32,
) -> Option<(Rgb, f32)> {
    let gn = &gt.nodes[g as usize];
    let ln = &lt.nodes[l as usize];
    if gn.is_leaf() && ln.is_leaf() {
        return None;
    }
    let kind = lt.kind;
    let dirs = pair_directions(kind, gn, ln);
    // The light-side bounds are written for one receiver x and a light box B (x − B, B − x):
    // the difference box seen from the origin is the same over both clusters.
    let g_ub = match kind {
        LightType::Directional => 1.0,
        _ => {
            let diff = LightNode {
                bounds: dirs,
                ..*ln
            };
            light_bound(lt, &diff, Vec3::ZERO, min_dist2)
        }
    };
    if g_ub == 0.0 {
        return None;
    }
    Some((material_max(bsdfs, gt, gn, &dirs), g_ub))
}

/// The bound from its factors and the light the points meet (a light of a moving emitter only
/// the points of its instant).
fn combine(m_ub: Rgb, g_ub: f32, light: Rgb) -> f32 {
    let b = (m_ub * light).luminance() * g_ub;
    // Unbounded (boxes overlap, G_ub infinite): must be refined.
    if b.is_nan() {
        f32::INFINITY
    } else {
        b
    }
}

/// Angle of a cone of half-angle cos⁻¹(c) (π for an unbounded one).
fn cone_angle(c: f32) -> f32 {
    c.clamp(-1.0, 1.0).acos()
}

/// True to refine the pair in the gather tree, false in the light tree (see [`RefineRule`]).
fn refine_gather(rule: RefineRule, lt: &LightTree, gn: &GatherNode, ln: &LightNode) -> bool {
    let kind = lt.kind;
    if gn.is_leaf() {
        return false;
    }
    if ln.is_leaf() {
        return true;
    }
    match rule {
        RefineRule::AlwaysLight => false,
        RefineRule::Angular => {
            if gn.glossy && gn.count > POINTWISE_MATERIAL {
                return true;
            }
            let normals = if gn.diffuse_max.is_black() {
                0.0
            } else {
                cone_angle(gn.normal_cos)
            };
            if kind == LightType::Directional {
                // Positions do not matter to distant light: normals against directions.
                return normals > ln.bounds.diagonal().length();
            }
            let d = pair_directions(kind, gn, ln)
                .distance_squared(Vec3::ZERO)
                .sqrt();
            let (dg, dl) = (gn.bounds.diagonal().length(), ln.bounds.diagonal().length());
            if !(d > 0.0) {
                return dg > dl;
            }
            let light_cone = if kind.is_oriented() {
                cone_angle(ln.cone_cos)
            } else {
                spot_spread(lt, ln)
            };
            dg / d + normals > dl / d + light_cone
        }
    }
}

/// What splitting an omni node narrows its cone of spot emission by: its angle less the wider
/// of its children's. A spot's own cutoff stays in every cluster that holds it, so only the
/// spread of the spots' axes counts: a spot turning over the shutter (one light per instant)
/// is a cluster of one position whose cone spans the whole turn, and a receiver inside that
/// union but outside its instant's cone gets nothing, which only light splits find (with gather
/// splits alone, a back wall's pixel took one pair per gather point for it).
fn spot_spread(lt: &LightTree, ln: &LightNode) -> f32 {
    if ln.cone_cos <= -1.0 || ln.cone_axis == Vec3::ZERO {
        return 0.0;
    }
    let (a, b) = (
        &lt.nodes[ln.children as usize],
        &lt.nodes[ln.children as usize + 1],
    );
    let child = |c: &LightNode| {
        if c.cone_axis == Vec3::ZERO {
            std::f32::consts::PI
        } else {
            cone_angle(c.cone_cos)
        }
    };
    (cone_angle(ln.cone_cos) - child(a).max(child(b))).max(0.0)
}

/// The nodes `depth` (≤ 2) levels below `node` (a leaf met earlier stands for itself), for
/// either tree: `children(n)` is the first child of an interior node.
fn nodes_below(node: u32, depth: u8, children: impl Fn(u32) -> Option<u32>) -> ([u32; 4], usize) {
    let (mut subs, mut n) = ([node; 4], 1);
    for _ in 0..depth.min(2) {
        let mut next = [0u32; 4];
        let mut m = 0;
        for &s in &subs[..n] {
            match children(s) {
                Some(c) => {
                    next[m] = c;
                    next[m + 1] = c + 1;
                    m += 2;
                }
                None => {
                    next[m] = s;
                    m += 1;
                }
            }
        }
        (subs, n) = (next, m);
    }
    (subs, n)
}

/// A pair node of the cut.
#[derive(Clone, Copy, Debug)]
struct Pair {
    kind: LightType,
    g: u32,
    l: u32,
    /// Representatives: gather point index and light index.
    g_rep: u32,
    /// The light representative (`l_path.rep`) and where it lies below `l` (for the child
    /// pairs that keep it).
    l_path: RepPath,
    /// M·G·V of the representatives at unit intensity, the VPL clamp ratio, and what their
    /// shadow ray found (`None`: M·G was zero, no ray).
    response: Rgb,
    clamp_ratio: f32,
    vis: Option<Rgb>,
    estimate: Rgb,
    /// The light its points meet ([`met_light`]): the bound's third factor.
    light: Rgb,
    bound: f32,
    /// The bound's factors ([`bound_factors`]): this pair's own where `tight`, else its
    /// parent's, which bound it too (zero where the bound is exactly 0).
    m_ub: Rgb,
    g_ub: f32,
    tight: bool,
    /// Its gather cluster spans instants and moving lights lie below its light node (the
    /// time-matched estimate and bound).
    timed: bool,
    live: bool,
}

/// Heap key of a pair: its bound's bits (ordered as the values, bounds being positive, +inf
/// included), then the earlier pair first.
fn heap_key(bound: f32, index: usize) -> (u32, Reverse<u32>) {
    (bound.to_bits(), Reverse(index as u32))
}

/// What one pixel's product cut found.
#[derive(Clone, Copy, Debug, Default)]
pub struct ProductResult {
    pub value: Rgb,
    /// Pair nodes in the final cut.
    pub size: usize,
    /// Pair nodes whose estimate was computed (the final cut and every refined one).
    pub evaluated: usize,
    /// Sum of the final cut's pair bounds (luminance): |value − exact| ≤ this.
    pub bound_sum: f32,
    pub max_cut_hit: bool,
}

/// The u of each gather node's next draw within one pixel's cut. The pairs of a cut that
/// share a gather cluster (one per light cluster it meets, and the final estimate's
/// sub-nodes) each draw a representative point from it: successive draws from one node follow
/// a golden-ratio sequence from a random start ([`golden_next`]), mapped through the node's
/// cumulative strengths in tree order. Each draw is still distributed as before, so every
/// pair's estimate is too, but together they cover the cluster evenly: a shadow edge across a
/// pixel is sampled like a stratified pattern rather than by independent points. Pixels over
/// 2% against the exact pairs: mixed room, seeds 3–159, 0.56% → 0.35%; nine VPL-lit windows
/// of public scenes, 9.7% → 6.6%. (The same for light draws below static clusters gained
/// 3% of mean error in the room for 10% more time in a direct-only render, a hash map lookup
/// per draw; not kept.)
struct Strata(Vec<f32>);

impl Strata {
    fn new(gather_nodes: usize) -> Self {
        Strata(vec![-1.0; gather_nodes])
    }
    /// The next u for gather node `n` (in [0, 1): the first one random, each later one
    /// [`golden_next`] of the one before).
    fn next(&mut self, n: u32, rng: &mut Rng) -> f32 {
        let u = &mut self.0[n as usize];
        if *u < 0.0 {
            *u = rng.next_f32();
        }
        let x = *u;
        *u = golden_next(x);
        x
    }
}

struct Cutter<'a> {
    scene: &'a Scene,
    lights: &'a PointLights,
    trees: &'a LightTrees,
    gt: &'a GatherTree,
    /// Representatives of static light clusters drawn per pair (∝ intensity) instead of the
    /// build-time ones; see [`ProductOptions::representatives`].
    per_pair: bool,
    strata: RefCell<Strata>,
}

impl<'a> Cutter<'a> {
    fn new(
        scene: &'a Scene,
        lights: &'a PointLights,
        trees: &'a LightTrees,
        gt: &'a GatherTree,
        per_pair: bool,
    ) -> Self {
        Cutter {
            scene,
            lights,
            trees,
            gt,
            per_pair,
            strata: RefCell::new(Strata::new(gt.nodes.len())),
        }
    }
    /// A gather point below `n` drawn ∝ strength (luminance); see [`GatherTree::draw`].
    fn draw_gather(&self, n: u32, rng: &mut Rng) -> u32 {
        let u = self.strata.borrow_mut().next(n, rng);
        self.gt.draw(n, u)
    }
    /// [`draw_gather_timed`] with the node's next u.
    fn draw_gather_timed(
        &self,
        n: u32,
        lt: &LightTree,
        l: u32,
        matched: Rgb,
        rng: &mut Rng,
    ) -> u32 {
        let u = self.strata.borrow_mut().next(n, rng);
        draw_gather_timed(self.gt, n, lt, l, matched, u)
    }

    /// A pair node's estimate and bound. The child pair holding both of the parent's
    /// representatives keeps them and their response (no new shadow ray); the other draws a
    /// gather representative of its own, so that sibling light clusters do not share one.
    /// `from`: the parent and the cut's threshold when it was split (for the deferred bound).
    /// `None` where the light the points below `g` meet from `l` ([`met_light`]) is zero —
    /// no light below `l` present at their instants (most lights of a moving emitter, seen
    /// from a gather cluster of few instants): the pair's sum is exactly zero, so it costs
    /// neither a ray nor a place in the cut.
    fn pair(
        &self,
        kind: LightType,
        g: u32,
        l: u32,
        from: Option<(&Pair, f32)>,
        rng: &mut Rng,
        stats: &mut SampleStats,
    ) -> Option<Pair> {
        // The parent pair, if any, and the cut's threshold when it was split.
        let (parent, thr) = from.map_or((None, f32::INFINITY), |(p, t)| (Some(p), t));
        let lt = self.trees.get(kind);
        let gn = &self.gt.nodes[g as usize];
        let matched = time_matched(self.gt, g, lt, l);
        let light = met_light_from(self.gt, g, lt, l, matched);
        if light.is_black() {
            return None;
        }
        // Light clusters of static lights draw their representative per pair; those with
        // lights of moving emitters below keep the per-instant ones fixed at build time
        // (already different from instant to instant), which also spares their time tables
        // a search per level of a descent.
        let per_pair = self.per_pair && !lt.is_timed(l);
        // The light path below this pair's light node that the parent's light lies on, if
        // any (the same node after a gather split; one child after a light split).
        let inherited = |p: &Pair| -> Option<RepPath> {
            if p.l == l {
                Some(p.l_path)
            } else if p.l_path.has_path() {
                p.l_path.below(lt, l)
            } else if per_pair {
                None
            } else {
                let t = self.gt.points[p.g_rep as usize].sp.time;
                (lt.rep_at(l, t) == p.l_path.rep).then(|| RepPath::fixed(lt, l, t))
            }
        };
        let keeps =
            |p: &Pair| (gn.start..gn.start + gn.count).contains(&p.g_rep) && inherited(p).is_some();
        let g_rep = match (parent, matched) {
            // A gather split keeps the light cluster: the parent's point, drawn ∝ S_g I_L(t_g)
            // over the parent's points, is so drawn over this child's when it lies here.
            (Some(p), Some(_)) if p.l == l && keeps(p) => p.g_rep,
            // After a light split the parent's point was drawn for the parent's light
            // cluster: with moving lights a new draw for this one (∝ strength × its light at
            // the point's instant).
            (_, Some(m)) => self.draw_gather_timed(g, lt, l, m, rng),
            (Some(p), None) if keeps(p) => p.g_rep,
            _ => self.draw_gather(g, rng),
        };
        let gp = &self.gt.points[g_rep as usize];
        let t = gp.sp.time;
        let l_path = match parent {
            Some(p) if p.g_rep == g_rep => inherited(p),
            _ => None,
        }
        .unwrap_or_else(|| match per_pair {
            true => descend(lt, l, t, rng),
            false => RepPath::fixed(lt, l, t),
        });
        let l_rep = l_path.rep;
        let (response, clamp_ratio, vis) = match parent {
            Some(p) if p.g_rep == g_rep && p.l_path.rep == l_rep => {
                (p.response, p.clamp_ratio, p.vis)
            }
            _ => light_response(self.scene, self.lights, &gp.sp, kind, l_rep, stats),
        };
        // The parent's bound factors bound this pair too: where they already put it under the
        // threshold, its own (the costliest part of a pair: materials point by point) waits
        // until the pair becomes the largest bound of the cut (`Cutter::cut`), if ever.
        // (A pair of leaves is exact: its bound 0 costs nothing.)
        let leaves = gn.is_leaf() && lt.nodes[l as usize].is_leaf();
        let loose = parent
            .filter(|_| !leaves)
            .map(|p| (p.m_ub, p.g_ub, combine(p.m_ub, p.g_ub, light)))
            .filter(|&(_, _, b)| b <= thr);
        let (m_ub, g_ub, bound, tight) = match loose {
            Some((m, gu, b)) => (m, gu, b, false),
            None => {
                let (m, gu) = self.factors(g, lt, l);
                (m, gu, combine(m, gu, light), true)
            }
        };
        Some(Pair {
            kind,
            g,
            l,
            g_rep,
            l_path,
            response,
            clamp_ratio,
            vis,
            estimate: light * response,
            light,
            bound,
            m_ub,
            g_ub,
            tight,
            timed: matched.is_some(),
            live: true,
        })
    }

    /// [`bound_factors`] of (g, l), zeros where the bound is exactly 0.
    fn factors(&self, g: u32, lt: &LightTree, l: u32) -> (Rgb, f32) {
        let (bsdfs, min_dist2) = (&self.scene.bsdfs, self.lights.indirect_min_dist2);
        bound_factors(bsdfs, min_dist2, self.gt, g, lt, l).unwrap_or((Rgb::ZERO, 0.0))
    }

    /// Gives a pair with its parent's bound factors its own (never larger: see
    /// [`bound_factors`]).
    fn tighten(&self, p: &mut Pair) {
        let lt = self.trees.get(p.kind);
        let (m_ub, g_ub) = self.factors(p.g, lt, p.l);
        p.bound = combine(m_ub, g_ub, p.light).min(p.bound);
        (p.m_ub, p.g_ub, p.tight) = (m_ub, g_ub, true);
    }
}

/// The product cut of one pixel over its gather tree `gt` and every light tree.
pub fn product_cut(
    scene: &Scene,
    lights: &PointLights,
    trees: &LightTrees,
    gt: &GatherTree,
    opts: &ProductOptions,
    rng: &mut Rng,
    stats: &mut SampleStats,
) -> ProductResult {
    let per_pair = opts.representatives != Representatives::Fixed;
    let c = Cutter::new(scene, lights, trees, gt, per_pair);
    c.cut(opts, rng, stats).0
}

impl Cutter<'_> {
    /// The final estimate of a pair of the cut: the visibility its representatives' shadow
    /// ray found times the unshadowed S·M·G·I summed over the (gather, light) node pairs
    /// `depth` levels below it on the gather side and up to [`LIGHT_ESTIMATE_DEPTH`] on the
    /// light side (up to 4 × 2), each with its own representatives
    /// (the pair's own where they lie below). The single pair representative leaves the
    /// cosine, distance and material variation across both clusters to one point pair; these
    /// M·G evaluations (no rays) average it. Each term is at most its share of the pair's
    /// bound, so the estimate stays within [0, bound]. Where the pair's representatives got no
    /// ray (M·G zero), the brightest term gets one.
    ///
    /// Timed pairs (moving lights below, gather instants spread): gather sub-node i's point
    /// is drawn ∝ S_g · I_L(t_g) as the pair's was, and carries the sub-node's time-matched
    /// light M_i = Σ_t S_Gi(t) I_L(t), shared among the light sub-nodes j by their part of
    /// the light at the point's instant, I_Lj(t) / I_L(t) (per channel; Σ_j = 1, so the terms
    /// of i sum to at most M_i × its response, within the bound).
    fn smoothed(&self, p: &Pair, depth: u8, rng: &mut Rng, stats: &mut SampleStats) -> Rgb {
        let lt = self.trees.get(p.kind);
        let gt = self.gt;
        let g_children = |n: u32| {
            let nd = &gt.nodes[n as usize];
            (!nd.is_leaf()).then_some(nd.children)
        };
        let l_children = |n: u32| {
            let nd = &lt.nodes[n as usize];
            (!nd.is_leaf()).then_some(nd.children)
        };
        let light_depth = depth.min(LIGHT_ESTIMATE_DEPTH);
        let (gs, ng) = nodes_below(p.g, depth, g_children);
        let (ls, nl) = nodes_below(p.l, light_depth, l_children);
        // Per-pair representatives for sub-clusters of static lights: the one holding the
        // pair's light keeps it, the others draw theirs (the same for every gather sub-node,
        // static lights being present at every instant). Sub-clusters with moving lights use
        // the per-instant representatives fixed at build time, which already differ from
        // instant to instant.
        let own = self
            .per_pair
            .then(|| p.l_path.node_below(lt, p.l, light_depth))
            .flatten();
        let t0 = gt.points[p.g_rep as usize].sp.time;
        let mut static_reps = [None; 4];
        if self.per_pair {
            for (rep, &l) in static_reps.iter_mut().zip(&ls[..nl]) {
                if !lt.is_timed(l) {
                    *rep = Some(if own == Some(l) {
                        p.l_path.rep
                    } else {
                        descend(lt, l, t0, rng).rep
                    });
                }
            }
        }
        let rep_for =
            |k: usize, l: u32, time: u32| static_reps[k].unwrap_or_else(|| lt.rep_at(l, time));
        let mut total = Rgb::ZERO;
        for &g in &gs[..ng] {
            let mut sum = Rgb::ZERO;
            let (mut best, mut best_ray) = (0.0f32, None);
            let gn = &gt.nodes[g as usize];
            // Sub-node i's time-matched light M_i (timed pairs).
            let m_i = p.timed.then(|| met_light(gt, g, lt, p.l));
            let g_rep = if (gn.start..gn.start + gn.count).contains(&p.g_rep) {
                p.g_rep
            } else if let Some(m) = m_i {
                self.draw_gather_timed(g, lt, p.l, m, rng)
            } else {
                self.draw_gather(g, rng)
            };
            let sp = &gt.points[g_rep as usize].sp;
            // What sub-node j's light is multiplied by: S_Gi ⊙ I_Lj(t) (one instant, or static
            // lights), or M_i ⊙ I_Lj(t) / I_L(t) (timed).
            let share = m_i.map(|m| (m, lt.intensity_at(p.l, sp.time)));
            for (k, &l) in ls[..nl].iter().enumerate() {
                let i_l = lt.intensity_at(l, sp.time);
                let weight = match share {
                    None => gn.strength * i_l,
                    Some((m_i, i_all)) => m_i * ratio(i_l, i_all),
                };
                // No light of this sub-cluster present at the point's instant.
                if weight.is_black() {
                    continue;
                }
                let rep = rep_for(k, l, sp.time);
                let Some((mg, ray, _)) = light_unshadowed(self.scene, self.lights, sp, p.kind, rep)
                else {
                    continue;
                };
                let v = weight * mg;
                sum += v;
                if v.luminance() > best {
                    (best, best_ray) = (v.luminance(), Some(ray));
                }
            }
            let seen = match (p.vis, best_ray) {
                (Some(v), _) if g_rep == p.g_rep => v,
                (_, Some(ray)) => visible(self.scene, sp, ray, stats),
                _ => Rgb::ZERO,
            };
            total += sum * seen;
        }
        total
    }

    /// The cut, also returning every pair node it evaluated (`live` marks the final cut).
    fn cut(
        &self,
        opts: &ProductOptions,
        rng: &mut Rng,
        stats: &mut SampleStats,
    ) -> (ProductResult, Vec<Pair>) {
        let (gt, trees) = (self.gt, self.trees);
        let mut out = ProductResult::default();
        if gt.nodes.is_empty() {
            return (out, Vec::new());
        }
        let mut cut: Vec<Pair> = Vec::with_capacity(256);
        let mut heap = BinaryHeap::with_capacity(256);
        let mut total = Rgb::ZERO;
        let push = |p: Pair, cut: &mut Vec<Pair>, heap: &mut BinaryHeap<_>| {
            if p.bound > 0.0 {
                heap.push(heap_key(p.bound, cut.len()));
            }
            cut.push(p);
        };
        for kind in LightType::ALL {
            if trees.get(kind).root().is_none() {
                continue;
            }
            if let Some(p) = self.pair(kind, 0, 0, None, rng, stats) {
                total += p.estimate;
                push(p, &mut cut, &mut heap);
            }
        }
        let mut size = cut.len();
        let max_cut = opts
            .max_cut
            .saturating_mul(gt.points.len().clamp(1, MAX_CUT_GATHER_POINTS));
        while let Some((bits, Reverse(idx))) = heap.pop() {
            let lum = total.luminance();
            let thr = opts.max_error * lum;
            if f32::from_bits(bits) <= thr {
                break;
            }
            // The largest bound, but its parent's: its own decides (it may still be the largest).
            if !cut[idx as usize].tight {
                self.tighten(&mut cut[idx as usize]);
                let p = &cut[idx as usize];
                if p.bound > 0.0 {
                    heap.push(heap_key(p.bound, idx as usize));
                }
                continue;
            }
            // A pixel whose estimate is zero (all in shadow) cannot meet a relative threshold:
            // it stops at one lightcut's budget.
            if size >= max_cut || (size >= opts.max_cut && !(lum > 0.0)) {
                out.max_cut_hit = true;
                break;
            }
            let parent = cut[idx as usize];
            let lt = trees.get(parent.kind);
            let gn = &gt.nodes[parent.g as usize];
            let ln = &lt.nodes[parent.l as usize];
            let children = if refine_gather(opts.rule, lt, gn, ln) {
                [(gn.children, parent.l), (gn.children + 1, parent.l)]
            } else {
                [(parent.g, ln.children), (parent.g, ln.children + 1)]
            };
            total = total - parent.estimate;
            cut[idx as usize].live = false;
            size -= 1;
            for (g, l) in children {
                if let Some(p) = self.pair(parent.kind, g, l, Some((&parent, thr)), rng, stats) {
                    total += p.estimate;
                    push(p, &mut cut, &mut heap);
                    size += 1;
                }
            }
        }
        if opts.estimate_depth > 0 {
            for p in cut.iter_mut().filter(|p| p.live && p.bound > 0.0) {
                p.estimate = self.smoothed(p, opts.estimate_depth, rng, stats);
            }
        }
        // Re-sum the live pairs: the running total drifts with each subtraction.
        for p in cut.iter().filter(|p| p.live) {
            out.value += p.estimate;
            out.bound_sum += p.bound;
            if p.kind.is_indirect() {
                count_indirect(stats, p.estimate, p.clamp_ratio);
            }
        }
        out.size = size;
        out.evaluated = cut.len();
        (out, cut)
    }
}

#[cfg(test)]
mod bound_tests;
#[cfg(test)]
mod tests;
