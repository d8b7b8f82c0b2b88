//! Light trees (Lightcuts §2): one binary tree per point-light type, leaves are single lights,
//! interior nodes are clusters with their summed intensity, bounding box (of positions; of
//! directions for directional lights), normal cone (oriented lights) and a representative
//! light chosen at build time with probability ∝ intensity.
//!
//! Builders: `agglomerative` (bottom-up, minimising the cluster metric) and `topdown`
//! (binned splits under the same metric).

mod agglomerative;
mod common;
#[cfg(test)]
mod tests;
mod time;
mod topdown;

use crate::color::Rgb;
use std::sync::{Arc, OnceLock};

use crate::lights::{PointLights, VplVertices};
use crate::math::sampling::Rng;
use crate::math::{Bounds3, Vec3};
use crate::media::Phase;

/// The point-light types; each gets its own tree. `Indirect` holds the VPLs: oriented lights
/// like `Oriented`, in a tree of their own so that every node knows its lights' G is clamped
/// (`PointLights::indirect_min_dist2`) and its bound may use the clamp. `Volume` holds the
/// volume VPLs (`PointLights::volume`): omni lights shaped by a phase function, clamped too.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum LightType {
    Omni,
    Oriented,
    Directional,
    Indirect,
    Volume,
}

impl LightType {
    pub const ALL: [LightType; 5] = [
        LightType::Omni,
        LightType::Oriented,
        LightType::Directional,
        LightType::Indirect,
        LightType::Volume,
    ];
    /// Lights with a direction each that their tree bounds by a cone: the normals of oriented
    /// lights (cosine falloff), the phase peaks of volume lights.
    pub fn is_oriented(self) -> bool {
        matches!(
            self,
            LightType::Oriented | LightType::Indirect | LightType::Volume
        )
    }
    /// Indirect light (VPLs on surfaces and in media): clamped, and counted in the stats.
    pub fn is_indirect(self) -> bool {
        matches!(self, LightType::Indirect | LightType::Volume)
    }
}

/// `children` value of a leaf.
pub const LEAF: u32 = u32::MAX;

/// One tree node (64 bytes). The two children of an interior node are adjacent:
/// `nodes[children]` and `nodes[children + 1]`.
#[derive(Clone, Copy, Debug)]
#[repr(C)]
pub struct LightNode {
    /// Positions of the lights below (omni, oriented), or their directions *towards the light*
    /// (unit vectors, directional lights).
    pub bounds: Bounds3,
    /// Sum of the intensities below. With motion, a light present at one of T instants counts
    /// 1/T here (the mean over the instants, which the builders' metric uses); receivers at an
    /// instant use [`LightTree::intensity_at`].
    pub intensity: Rgb,
    /// Oriented lights: unit axis of the cone bounding the light normals. Omni lights: axis of
    /// the cone bounding the spots' emission cones (zero when unbounded). Directional: zero.
    pub cone_axis: Vec3,
    /// cos of the cone's half-angle β (oriented: 1 for one normal; omni: a spot's cos cutoff;
    /// -1 = unbounded, e.g. any isotropic light below; directional: 1).
    pub cone_cos: f32,
    /// Index of the representative light in this type's list in `PointLights` (with motion,
    /// for the mean over instants; receivers use [`LightTree::rep_at`]).
    pub rep: u32,
    /// Index of the first child, or [`LEAF`].
    pub children: u32,
    /// Number of lights below (1 for a leaf).
    pub count: u32,
}

impl LightNode {
    pub fn is_leaf(&self) -> bool {
        self.children == LEAF
    }
    /// The scalar intensity I_C of the metric and of the representative choice:
    /// `intensity.sum()` (negative or non-finite sums count as 0).
    pub fn weight(&self) -> f32 {
        common::weight(self.intensity)
    }
    /// Walter 2005's cluster size I_C · (α_C² + c² (1 − cos β_C)²), α = box diagonal,
    /// β = cone half-angle; pass c = the scene diagonal for oriented lights, 0 otherwise.
    pub fn size(&self, c: f32) -> f32 {
        self.weight() * common::geometric(self.bounds.diagonal().length_squared(), self.cone_cos, c)
    }
}

const _: () = assert!(std::mem::size_of::<LightNode>() <= 64);

#[derive(Clone, Debug)]
pub struct LightTree {
    pub kind: LightType,
    /// `nodes[0]` is the root; empty when the scene has no light of this type.
    pub nodes: Vec<LightNode>,
    /// Per-instant sums and representatives of nodes with timed lights below (motion blur);
    /// empty for a static tree.
    time: time::TimeTables,
    /// Volume tree: the distinct phase functions of its lights (their cluster bound is the
    /// largest of them); empty for the other types.
    pub phases: Vec<Phase>,
    /// The leaves in depth-first order (first child first): the leaves below a node are the
    /// positions `first_leaf[node] .. first_leaf[node] + count`.
    first_leaf: Vec<u32>,
    /// Per leaf position, its light (the leaf's `rep`).
    leaf_light: Vec<u32>,
    /// Per leaf position, the summed weight of the leaves before it (one more entry: the
    /// total): a draw ∝ intensity below any node of static lights is one binary search over
    /// its range, instead of a load per level of a descent (a third of an mdlc render with
    /// 200k VPLs, whose trees are dozens of levels deep).
    leaf_cdf: Vec<f64>,
    /// Oriented and directional trees with the MIS on: per node, the largest p_L' of the
    /// lights below (the density of one sample of a light's emitter per unit area, 1 / A,
    /// or per solid angle for an environment's light; infinite where a light below is not
    /// shared, the sun), for the clusters' MIS bound ([`crate::integrators::bsdf_mis`]);
    /// empty otherwise.
    mis_max: Vec<f32>,
}

impl LightTree {
    pub fn root(&self) -> Option<&LightNode> {
        self.nodes.first()
    }
    /// Summed intensity of the lights below `node` that are present at time instant `time`
    /// (lights of static emitters are present at every instant). What a receiver at that
    /// instant sees of the cluster: its estimate and its error bound use this.
    pub fn intensity_at(&self, node: u32, time: u32) -> Rgb {
        self.time
            .intensity_at(node, time)
            .unwrap_or(self.nodes[node as usize].intensity)
    }
    /// True when lights of moving emitters lie below `node` (its intensity depends on the
    /// instant).
    pub fn is_timed(&self, node: u32) -> bool {
        self.time.is_timed(node)
    }
    /// Σ_t S(t) ⊙ [`LightTree::intensity_at`](node, t) over receivers with strength S(t) at
    /// instant t (`strengths` sorted by instant, `total` their sum); `None` where that is
    /// just `total ⊙ intensity` (no light of a moving emitter below `node`).
    pub fn matched(&self, node: u32, strengths: &[(u32, Rgb)], total: Rgb) -> Option<Rgb> {
        self.time.matched(node, strengths, total)
    }
    /// The representative of `node` for receivers at instant `time`: a light present then,
    /// chosen ∝ intensity among those (fixed at build time).
    pub fn rep_at(&self, node: u32, time: u32) -> u32 {
        self.time
            .rep_at(node, time)
            .unwrap_or(self.nodes[node as usize].rep)
    }
    /// The depth-first position of leaf `leaf` (a node index).
    pub fn leaf_position(&self, leaf: u32) -> u32 {
        self.first_leaf[leaf as usize]
    }
    /// The light at leaf position `pos`.
    pub fn leaf_light(&self, pos: u32) -> u32 {
        self.leaf_light[pos as usize]
    }
    /// True when leaf position `pos` lies below `node`.
    #[inline]
    pub fn holds(&self, node: u32, pos: u32) -> bool {
        pos.wrapping_sub(self.first_leaf[node as usize]) < self.nodes[node as usize].count
    }
    /// The largest p_L' of the lights below `node` (see `mis_max`), `None` without the MIS
    /// or where a light below is not shared.
    pub fn mis_density_max(&self, node: u32) -> Option<f32> {
        let m = *self.mis_max.get(node as usize)?;
        m.is_finite().then_some(m)
    }
    /// The leaf position below `node` (of static lights) that `u` ∈ [0, 1) picks ∝ weight,
    /// as a descent choosing each child ∝ its weight would (uniformly where all are black).
    pub fn draw_static(&self, node: u32, u: f32) -> u32 {
        let lo = self.first_leaf[node as usize] as usize;
        let n = self.nodes[node as usize].count as usize;
        if n == 1 {
            return lo as u32;
        }
        let (a, b) = (self.leaf_cdf[lo], self.leaf_cdf[lo + n]);
        if !(b > a) {
            return (lo + ((u * n as f32) as usize).min(n - 1)) as u32;
        }
        let target = a + u as f64 * (b - a);
        // The last position whose running sum is ≤ target (black leaves have a zero width).
        let k = self.leaf_cdf[lo + 1..lo + n].partition_point(|&c| c <= target);
        (lo + k) as u32
    }
    /// [`LightNode::weight`] of the lights present at `time`.
    pub fn weight_at(&self, node: u32, time: u32) -> f32 {
        common::weight(self.intensity_at(node, time))
    }
    /// Bytes of the per-instant tables (0 for a tree without lights of moving emitters).
    pub fn time_bytes(&self) -> usize {
        self.time.bytes()
    }
    pub fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<LightNode>()
            + (self.first_leaf.len() + self.leaf_light.len()) * 4
            + self.leaf_cdf.len() * 8
            + self.time.bytes()
    }
    /// Sum of [`LightNode::size`] over all nodes (the quality measure the builders minimise),
    /// with c = `scene_diagonal` for the oriented tree and 0 for the others.
    pub fn total_size(&self, scene_diagonal: f32) -> f64 {
        let c = if self.kind.is_oriented() {
            scene_diagonal
        } else {
            0.0
        };
        self.nodes.iter().map(|n| n.size(c) as f64).sum()
    }
}

/// Depth-first leaf order of a tree (root `nodes[0]`): per node its first leaf's position,
/// per position the leaf's light and the running sum of the leaves' weights before it.
fn leaf_order(nodes: &[LightNode]) -> (Vec<u32>, Vec<u32>, Vec<f64>) {
    let mut first_leaf = vec![0u32; nodes.len()];
    let leaves = nodes.first().map_or(0, |r| r.count as usize);
    let (mut light, mut cdf) = (Vec::with_capacity(leaves), Vec::with_capacity(leaves + 1));
    let mut sum = 0.0f64;
    let mut stack = if nodes.is_empty() { vec![] } else { vec![0u32] };
    while let Some(n) = stack.pop() {
        let nd = &nodes[n as usize];
        first_leaf[n as usize] = light.len() as u32;
        if nd.is_leaf() {
            light.push(nd.rep);
            cdf.push(sum);
            sum += nd.weight() as f64;
        } else {
            // The first child is visited first.
            stack.extend([nd.children + 1, nd.children]);
        }
    }
    if !nodes.is_empty() {
        cdf.push(sum);
    }
    (first_leaf, light, cdf)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum BuildMethod {
    Agglomerative,
    TopDown,
}

#[derive(Clone, Debug)]
pub struct BuildOptions {
    pub method: BuildMethod,
    /// Seeds the random choice of representatives.
    pub seed: u64,
    /// The constant c of the cluster metric for oriented lights (the scene's diagonal).
    pub scene_diagonal: f32,
}

impl BuildOptions {
    /// The default build (agglomerative, seed 0) for a scene of this diagonal.
    pub fn agglomerative(scene_diagonal: f32) -> Self {
        BuildOptions {
            method: BuildMethod::Agglomerative,
            seed: 0,
            scene_diagonal,
        }
    }
}

/// The trees of all types.
///
/// With a bounded `max_depth`, a point behind a chain of delta bounces may use only the
/// shallower VPLs ([`crate::lights::vpl::max_vertex_at`]); [`LightTrees::for_eye_vertex`]
/// gives it trees whose VPL trees hold just those, built on first use and sharing the other
/// trees.
#[derive(Clone, Debug)]
pub struct LightTrees {
    pub omni: Arc<LightTree>,
    pub oriented: Arc<LightTree>,
    pub directional: Arc<LightTree>,
    pub indirect: LightTree,
    pub volume: LightTree,
    /// How these were built, for the VPL-limited trees.
    build: BuildOptions,
    /// Index k: the trees whose VPLs sit at particle vertices ≤ k, for k below the deepest
    /// VPL's vertex (empty in the limited trees themselves).
    limited: Vec<OnceLock<LightTrees>>,
}

impl LightTrees {
    /// One tree per light type, built with `opts.method`; deterministic for a given
    /// `opts.seed`. Leaves: one light each (`rep` = its index in its type's list). Interior
    /// nodes: summed intensity, box union, cone union (oriented), and the representative of
    /// one child picked with probability ∝ that child's `Rgb::sum()` intensity.
    pub fn build(lights: &PointLights, opts: &BuildOptions) -> LightTrees {
        let all = |_: usize| true;
        let deepest = lights.vpl_vertex.deepest(lights);
        LightTrees {
            omni: Arc::new(build_tree(lights, opts, LightType::Omni, &all)),
            oriented: Arc::new(build_tree(lights, opts, LightType::Oriented, &all)),
            directional: Arc::new(build_tree(lights, opts, LightType::Directional, &all)),
            indirect: build_tree(lights, opts, LightType::Indirect, &all),
            volume: build_tree(lights, opts, LightType::Volume, &all),
            build: opts.clone(),
            limited: (0..deepest).map(|_| OnceLock::new()).collect(),
        }
    }
    /// The trees for a point at eye vertex `eye_vertex`: these, or (behind delta bounces,
    /// with the VPLs' `max_depth` bounded) the same trees with VPL trees of only the VPLs
    /// that may light it ([`VplVertices::deepest_at`]). `lights` must be the lights these
    /// were built from.
    pub fn for_eye_vertex(&self, lights: &PointLights, eye_vertex: u16) -> &LightTrees {
        let k = lights.vpl_vertex.deepest_at(eye_vertex);
        match self.limited.get(k) {
            None => self,
            Some(cell) => cell.get_or_init(|| {
                let vertices = &lights.vpl_vertex;
                let surface = |i: usize| VplVertices::of(&vertices.indirect, i) <= k;
                let volume = |i: usize| VplVertices::of(&vertices.volume, i) <= k;
                LightTrees {
                    omni: Arc::clone(&self.omni),
                    oriented: Arc::clone(&self.oriented),
                    directional: Arc::clone(&self.directional),
                    indirect: build_tree(lights, &self.build, LightType::Indirect, &surface),
                    volume: build_tree(lights, &self.build, LightType::Volume, &volume),
                    build: self.build.clone(),
                    limited: Vec::new(),
                }
            }),
        }
    }
    /// The VPL-limited trees built so far ([`LightTrees::for_eye_vertex`]): how many sets and
    /// the bytes of their own (VPL) trees.
    pub fn limited_built(&self) -> (usize, usize) {
        let built = self.limited.iter().filter_map(|c| c.get());
        built.fold((0, 0), |(n, b), t| {
            (n + 1, b + t.indirect.bytes() + t.volume.bytes())
        })
    }
    pub fn bytes(&self) -> usize {
        self.iter().map(|t| t.bytes()).sum()
    }
    pub fn iter(&self) -> impl Iterator<Item = &LightTree> {
        [
            &self.omni,
            &self.oriented,
            &self.directional,
            &self.indirect,
            &self.volume,
        ]
        .into_iter()
    }
    pub fn get(&self, kind: LightType) -> &LightTree {
        match kind {
            LightType::Omni => &self.omni,
            LightType::Oriented => &self.oriented,
            LightType::Directional => &self.directional,
            LightType::Indirect => &self.indirect,
            LightType::Volume => &self.volume,
        }
    }
}

/// The tree of type `kind` over the lights `keep` accepts (by index in the type's list).
fn build_tree(
    lights: &PointLights,
    opts: &BuildOptions,
    kind: LightType,
    keep: &dyn Fn(usize) -> bool,
) -> LightTree {
    let stream = match kind {
        LightType::Omni => 0x11,
        LightType::Oriented => 0x22,
        LightType::Directional => 0x33,
        LightType::Indirect => 0x44,
        LightType::Volume => 0x55,
    };
    let oriented = kind.is_oriented();
    let c = if oriented && opts.scene_diagonal.is_finite() {
        opts.scene_diagonal
    } else {
        0.0
    };
    let mut prims = common::prims(lights, kind);
    let times = common::times(lights, kind);
    // Lights present at one instant weigh 1/T in the build (their mean intensity); the
    // per-instant tables take the true ones, by light index.
    let timed = !times.is_empty() && lights.times.instants > 1;
    let true_intensity: Vec<Rgb> = if timed {
        prims.iter().map(|p| p.intensity).collect()
    } else {
        Vec::new()
    };
    prims.retain(|p| keep(p.id as usize));
    if timed {
        let inv = 1.0 / lights.times.instants as f32;
        for p in prims.iter_mut() {
            if times
                .get(p.id as usize)
                .is_some_and(|&t| t != crate::lights::ALWAYS)
            {
                p.intensity *= Rgb::splat(inv);
            }
        }
    }
    let mut rng = Rng::new(opts.seed, stream);
    let nodes = match opts.method {
        BuildMethod::TopDown => topdown::build(prims, oriented, c, &mut rng),
        BuildMethod::Agglomerative => agglomerative::build(prims, oriented, c, &mut rng),
    };
    let time = if timed {
        let mut rng = Rng::new(opts.seed, stream ^ 0x7117);
        time::TimeTables::build(&nodes, times, &true_intensity, &mut rng)
    } else {
        time::TimeTables::default()
    };
    let phases = if kind == LightType::Volume {
        common::distinct_phases(&lights.volume)
    } else {
        Vec::new()
    };
    let (first_leaf, leaf_light, leaf_cdf) = leaf_order(&nodes);
    let mis_max = match kind {
        _ if !lights.mis.is_on() => Vec::new(),
        LightType::Oriented => largest_below(&nodes, &lights.mis.inv_area),
        LightType::Directional if lights.mis.env.is_some() => {
            largest_below(&nodes, &lights.mis.dir_pdf)
        }
        _ => Vec::new(),
    };
    LightTree {
        kind,
        nodes,
        time,
        phases,
        first_leaf,
        leaf_light,
        leaf_cdf,
        mis_max,
    }
}

/// Per node, the largest `p[light]` over the lights below (infinite where one has none: p
/// ≤ 0 or missing).
fn largest_below(nodes: &[LightNode], p: &[f32]) -> Vec<f32> {
    let mut out = vec![0.0f32; nodes.len()];
    if nodes.is_empty() {
        return out;
    }
    // Post-order: children before their parent.
    let mut stack = vec![(0u32, false)];
    while let Some((n, done)) = stack.pop() {
        let node = &nodes[n as usize];
        if node.is_leaf() {
            let x = p.get(node.rep as usize).copied().unwrap_or(0.0);
            out[n as usize] = if x > 0.0 { x } else { f32::INFINITY };
        } else if !done {
            stack.extend([
                (n, true),
                (node.children, false),
                (node.children + 1, false),
            ]);
        } else {
            let (a, b) = (out[node.children as usize], out[node.children as usize + 1]);
            out[n as usize] = a.max(b);
        }
    }
    out
}
