//! Light trees (Lightcuts §2): one binary tree per point-light type, leaves are single lights,
//! interior nodes are clusters with their summed intensity, bounding box (of positions; of
//! directions for directional lights), normal cone (oriented lights) and a representative
//! light chosen at build time with probability ∝ intensity.
//!
//! Builders: `agglomerative` (bottom-up, minimising the cluster metric) and `topdown`
//! (binned splits under the same metric).

use crate::color::Rgb;
use crate::lights::PointLights;
use crate::math::{Bounds3, Vec3};

/// The three point-light types; each gets its own tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum LightType {
    Omni,
    Oriented,
    Directional,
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
    /// Sum of the intensities below.
    pub intensity: Rgb,
    /// Oriented lights: unit axis of the cone bounding the light normals; zero otherwise.
    pub cone_axis: Vec3,
    /// cos of the cone's half-angle β (1 for one normal; -1 = unbounded).
    pub cone_cos: f32,
    /// Index of the representative light in this type's list in `PointLights`.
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
}

#[derive(Clone, Debug)]
pub struct LightTree {
    pub kind: LightType,
    /// `nodes[0]` is the root; empty when the scene has no light of this type.
    pub nodes: Vec<LightNode>,
}

impl LightTree {
    pub fn root(&self) -> Option<&LightNode> {
        self.nodes.first()
    }
    pub fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<LightNode>()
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

/// The trees of all three types.
#[derive(Clone, Debug)]
pub struct LightTrees {
    pub omni: LightTree,
    pub oriented: LightTree,
    pub directional: LightTree,
}

impl LightTrees {
    pub fn bytes(&self) -> usize {
        self.omni.bytes() + self.oriented.bytes() + self.directional.bytes()
    }
    pub fn iter(&self) -> impl Iterator<Item = &LightTree> {
        [&self.omni, &self.oriented, &self.directional].into_iter()
    }
}
