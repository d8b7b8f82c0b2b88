//! Ray casting: closest-hit and any-hit (shadow) queries against all scene triangles.
//!
//! A small interface of our own over the `obvhs` compressed wide BVH (CWBVH, 8-wide,
//! 80-byte nodes). We use its builder and its `traverse!` loop, but our own box test
//! (`node_test`: no hidden 1e-4 near cut-off) and triangle test (`triangle`: exact
//! `0 < t < t_max`). Triangles are copied into BVH leaf order so a leaf's triangles sit
//! next to each other in memory.

mod node_test;
mod triangle;

use std::mem::MaybeUninit;
use std::time::Duration;

use glam::{UVec2, Vec3A};
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::cwbvh::CwBvh;
use obvhs::faststack::{FastStack, HeapStack};
use obvhs::BvhBuildParams;

use crate::math::{Bounds3, Ray, Vec3};
use crate::shapes::TriangleMesh;
use node_test::{intersect_node, NodeRay};
use triangle::PreparedTriangle;

/// A ray/triangle intersection. The hit point is `(1-b1-b2) v0 + b1 v1 + b2 v2` with the
/// vertices in the order of `meshes[mesh].indices[tri]`.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    /// Distance in units of the ray's `d`.
    pub t: f32,
    pub mesh: u32,
    pub tri: u32,
    pub b1: f32,
    pub b2: f32,
}

/// Triangles of every mesh of the scene, ready for ray queries. Immutable, `Send + Sync`.
pub struct Accel {
    bvh: CwBvh,
    /// In BVH primitive-slot order.
    tris: Vec<PreparedTriangle>,
    /// (mesh, triangle) of each slot.
    ids: Vec<[u32; 2]>,
    triangle_count: usize,
    bounds: Bounds3,
    /// Largest coordinate magnitude in the scene; scales the box-test rounding margin.
    scene_abs: f32,
    /// Nodes on the longest root-to-leaf path: bounds the traversal stack.
    depth: usize,
}

/// Traversal stacks up to this depth live on the call stack; deeper trees (only for
/// pathological inputs) get a heap stack sized to fit, as a fixed stack would overflow.
const INLINE_STACK: usize = 32;

/// A traversal stack on the call stack whose slots are not zeroed first, unlike obvhs's
/// `StackStack` (its 256-byte memset per query was 4% of an all-effects render, two queries per
/// shadow ray). Holds `INLINE_STACK + 1` entries: a traversal keeps at most one per level of
/// the tree plus the current one, and only trees at most `INLINE_STACK` deep use it.
struct CallStack {
    data: [MaybeUninit<UVec2>; INLINE_STACK + 1],
    /// Slots `0..len` are written; slot 0 always is (see `new`).
    len: usize,
}

impl CallStack {
    fn new() -> Self {
        let mut data = [MaybeUninit::uninit(); INLINE_STACK + 1];
        // `pop_fast` on an empty stack reads slot 0 (the traversal checks `is_empty` first,
        // but a read must never see an unwritten slot).
        data[0].write(UVec2::ZERO);
        CallStack { data, len: 0 }
    }
}

impl FastStack<UVec2> for CallStack {
    #[inline(always)]
    fn push(&mut self, v: UVec2) {
        // Never full for the trees that use it (see the type); a deeper push overwrites the
        // top as `StackStack` does, rather than writing out of bounds.
        let i = self.len.min(INLINE_STACK);
        self.data[i].write(v);
        self.len = i + 1;
    }
    #[inline(always)]
    fn pop_fast(&mut self) -> UVec2 {
        self.len = self.len.saturating_sub(1);
        // SAFETY: slot `len` (< the old len, or 0) has been written: slots below `len` are
        // written by `push`, and slot 0 by `new`.
        unsafe { self.data[self.len].assume_init() }
    }
    #[inline(always)]
    fn pop(&mut self) -> Option<UVec2> {
        (self.len > 0).then(|| self.pop_fast())
    }
    #[inline(always)]
    fn len(&self) -> usize {
        self.len
    }
    #[inline(always)]
    fn is_empty(&self) -> bool {
        self.len == 0
    }
    #[inline(always)]
    fn clear(&mut self) {
        self.len = 0;
    }
}

/// The relative box widening that absorbs rounding in the slab tests (see `node_test`).
const MARGIN_REL: f32 = 1.0 / (1u32 << 20) as f32;

/// Traversal state in the shape `obvhs::traverse!` expects, with a stack of our choice.
struct State<S> {
    stack: S,
    current_group: UVec2,
    primitive_group: UVec2,
    oct_inv4: u32,
    primitive_id: u32,
    hitmask: u32,
}

impl<S> State<S> {
    fn new(stack: S, oct_inv4: u32) -> Self {
        State {
            stack,
            // Root node, as in obvhs's `CwBvh::new_traversal`.
            current_group: UVec2::new(0, 0x8000_0000),
            primitive_group: UVec2::ZERO,
            oct_inv4,
            primitive_id: 0,
            hitmask: 0,
        }
    }
}

/// The query both traversals share, validated and converted once.
struct Query {
    o: Vec3A,
    d: Vec3A,
    node_ray: NodeRay,
}

impl Accel {
    /// Builds over all triangles of `meshes`. Triangles with zero area, non-finite
    /// vertices or out-of-range indices can never be hit and are left out.
    pub fn build(meshes: &[TriangleMesh]) -> Accel {
        Self::build_masked(meshes, |_| true)
    }

    /// [`Accel::build`] over the meshes `include` accepts (hits still name the index in
    /// `meshes`): the static BVH leaves moving shapes out.
    pub fn build_masked(meshes: &[TriangleMesh], include: impl Fn(usize) -> bool) -> Accel {
        let mut tris = Vec::new();
        let mut ids = Vec::new();
        let mut bounds = Bounds3::EMPTY;
        for (m, mesh) in meshes.iter().enumerate().filter(|(m, _)| include(*m)) {
            for (t, idx) in mesh.indices.iter().enumerate() {
                let v = idx.map(|i| mesh.positions.get(i as usize).copied());
                let [Some(a), Some(b), Some(c)] = v else {
                    continue;
                };
                if let Some(tri) = PreparedTriangle::new(a.into(), b.into(), c.into()) {
                    bounds = bounds.union_point(a).union_point(b).union_point(c);
                    tris.push(tri);
                    ids.push([m as u32, t as u32]);
                }
            }
        }
        let triangle_count = tris.len();
        let scene_abs = if bounds.is_empty() {
            0.0
        } else {
            bounds.min.abs().max(bounds.max.abs()).max_element()
        };
        if tris.is_empty() {
            return Accel {
                bvh: CwBvh::default(),
                tris,
                ids,
                triangle_count,
                bounds,
                scene_abs,
                depth: 0,
            };
        }
        let obvhs_tris: Vec<obvhs::triangle::Triangle> = tris
            .iter()
            .map(|t| {
                let [v0, v1, v2] = t.vertices();
                obvhs::triangle::Triangle { v0, v1, v2 }
            })
            .collect();
        let mut core_build_time = Duration::ZERO;
        let bvh = build_cwbvh_from_tris(
            &obvhs_tris,
            // slow_build (spatial pre-splits, wider PLOC search) over medium_build: measured on
            // 1M triangles, +0.6-1.4 s build for 1.2-1.7x faster traversal, and a renderer
            // casts far more rays than it builds.
            BvhBuildParams::slow_build(),
            &mut core_build_time,
        );
        drop(obvhs_tris);
        let (tris, ids) = bvh
            .primitive_indices
            .iter()
            .map(|&i| (tris[i as usize], ids[i as usize]))
            .unzip();
        let depth = tree_depth(&bvh);
        Accel {
            bvh,
            tris,
            ids,
            triangle_count,
            bounds,
            scene_abs,
            depth,
        }
    }

    /// Closest hit with 0 < t < t_max, t in units of `ray.d` (which need not be normalised).
    /// Non-finite rays, a zero direction and t_max ≤ 0 or NaN give `None`.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        let q = self.query(ray, t_max)?;
        if self.depth <= INLINE_STACK {
            self.closest(CallStack::new(), &q, t_max)
        } else {
            self.closest(HeapStack::new_with_capacity(self.depth + 1), &q, t_max)
        }
    }

    /// Whether anything is hit with 0 < t < t_max. For a shadow ray: o = offset surface
    /// point, d = light_pos - o, t_max = 1 - 1e-4 or so.
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        let Some(q) = self.query(ray, t_max) else {
            return false;
        };
        if self.depth <= INLINE_STACK {
            self.any(CallStack::new(), &q, t_max)
        } else {
            self.any(HeapStack::new_with_capacity(self.depth + 1), &q, t_max)
        }
    }

    /// Triangles that can be hit (degenerate input triangles are not counted).
    pub fn triangle_count(&self) -> usize {
        self.triangle_count
    }

    /// Bounds of the hittable triangles; `Bounds3::EMPTY` for an empty scene.
    pub fn bounds(&self) -> Bounds3 {
        self.bounds
    }

    fn query(&self, ray: &Ray, t_max: f32) -> Option<Query> {
        let ok = t_max > 0.0 && ray.o.is_finite() && ray.d.is_finite() && ray.d != Vec3::ZERO;
        if !ok || self.bvh.nodes.is_empty() {
            return None;
        }
        let o = Vec3A::from(ray.o);
        let d = Vec3A::from(ray.d);
        let margin = (self.scene_abs + o.abs().max_element()) * MARGIN_REL;
        Some(Query {
            o,
            d,
            node_ray: NodeRay::new(o, d, margin),
        })
    }

    fn closest<S: FastStack<UVec2>>(&self, stack: S, q: &Query, t_max: f32) -> Option<Hit> {
        let mut state = State::new(stack, q.node_ray.oct_inv4);
        let mut best_t = t_max;
        let mut best = None;
        let mut node;
        obvhs::traverse!(
            self.bvh,
            node,
            state,
            intersect_node(node, &q.node_ray, best_t),
            {
                let slot = state.primitive_id as usize;
                if let Some(h) = self.tris[slot].intersect(q.o, q.d, best_t) {
                    best_t = h.t;
                    best = Some((slot, h));
                }
            }
        );
        best.map(|(slot, h)| Hit {
            t: h.t,
            mesh: self.ids[slot][0],
            tri: self.ids[slot][1],
            b1: h.b1,
            b2: h.b2,
        })
    }

    fn any<S: FastStack<UVec2>>(&self, stack: S, q: &Query, t_max: f32) -> bool {
        let mut state = State::new(stack, q.node_ray.oct_inv4);
        let mut node;
        let mut hit = false;
        'search: {
            obvhs::traverse!(
                self.bvh,
                node,
                state,
                intersect_node(node, &q.node_ray, t_max),
                {
                    let slot = state.primitive_id as usize;
                    if self.tris[slot].intersect(q.o, q.d, t_max).is_some() {
                        hit = true;
                        break 'search;
                    }
                }
            );
        }
        hit
    }
}

/// Nodes on the longest root-to-leaf path of a non-empty CWBVH.
fn tree_depth(bvh: &CwBvh) -> usize {
    let mut max_depth = 0;
    let mut todo = vec![(0u32, 1usize)];
    while let Some((index, depth)) = todo.pop() {
        max_depth = max_depth.max(depth);
        let Some(node) = bvh.nodes.get(index as usize) else {
            continue;
        };
        for child in 0..8 {
            if !node.is_child_empty(child) && !node.is_leaf(child) {
                todo.push((node.child_node_index(child), depth + 1));
            }
        }
    }
    max_depth
}

#[cfg(test)]
mod tests;
