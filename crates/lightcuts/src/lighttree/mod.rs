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
use crate::lights::PointLights;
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
    /// Per node, the first child's share of the children's weight (0.5 where both are
    /// black; unused at leaves): the static step of a per-pair draw, one load per level.
    left_share: Vec<f32>,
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
    /// The probability that a draw ∝ intensity below interior node `node` of static lights
    /// takes its first child.
    #[inline]
    pub fn left_share(&self, node: u32) -> f32 {
        self.left_share[node as usize]
    }
    /// [`LightNode::weight`] of the lights present at `time`.
    pub fn weight_at(&self, node: u32, time: u32) -> f32 {
        common::weight(self.intensity_at(node, time))
    }
    pub fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<LightNode>()
            + self.left_share.len() * 4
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
#[derive(Clone, Debug)]
pub struct LightTrees {
    pub omni: LightTree,
    pub oriented: LightTree,
    pub directional: LightTree,
    pub indirect: LightTree,
    pub volume: LightTree,
}

impl LightTrees {
    /// One tree per light type, built with `opts.method`; deterministic for a given
    /// `opts.seed`. Leaves: one light each (`rep` = its index in its type's list). Interior
    /// nodes: summed intensity, box union, cone union (oriented), and the representative of
    /// one child picked with probability ∝ that child's `Rgb::sum()` intensity.
    pub fn build(lights: &PointLights, opts: &BuildOptions) -> LightTrees {
        let tree = |kind: LightType, stream: u64| {
            let oriented = kind.is_oriented();
            let c = if oriented && opts.scene_diagonal.is_finite() {
                opts.scene_diagonal
            } else {
                0.0
            };
            let mut prims = common::prims(lights, kind);
            let times = common::times(lights, kind);
            // Lights present at one instant weigh 1/T in the build (their mean intensity).
            let timed = !times.is_empty() && lights.times.instants > 1;
            let true_intensity: Vec<Rgb> = if timed {
                let inv = 1.0 / lights.times.instants as f32;
                let keep = prims.iter().map(|p| p.intensity).collect();
                for (p, &t) in prims.iter_mut().zip(times) {
                    if t != crate::lights::ALWAYS {
                        p.intensity *= Rgb::splat(inv);
                    }
                }
                keep
            } else {
                Vec::new()
            };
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
            let left_share = nodes
                .iter()
                .map(|n| match n.is_leaf() {
                    true => 0.5,
                    false => {
                        let c = n.children as usize;
                        let (wa, wb) = (nodes[c].weight(), nodes[c + 1].weight());
                        if wa + wb > 0.0 {
                            wa / (wa + wb)
                        } else {
                            0.5
                        }
                    }
                })
                .collect();
            LightTree {
                kind,
                nodes,
                time,
                phases,
                left_share,
            }
        };
        LightTrees {
            omni: tree(LightType::Omni, 0x11),
            oriented: tree(LightType::Oriented, 0x22),
            directional: tree(LightType::Directional, 0x33),
            indirect: tree(LightType::Indirect, 0x44),
            volume: tree(LightType::Volume, 0x55),
        }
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
