//! Small geometric vocabulary shared by every stage: vectors (glam, f32), rays, boxes,
//! transforms and orthonormal frames.

mod animated_transform;
mod bounds;
pub mod distribution;
mod frame;
pub mod sampling;
mod transform;

pub use animated_transform::AnimatedTransform;
pub use bounds::Bounds3;
pub use frame::Frame;
pub use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
pub use transform::Transform;

/// A ray `o + t d`; `d` need not be normalised unless a caller says so.
#[derive(Clone, Copy, Debug)]
pub struct Ray {
    pub o: Vec3,
    pub d: Vec3,
}

impl Ray {
    pub fn new(o: Vec3, d: Vec3) -> Self {
        Ray { o, d }
    }
    pub fn at(&self, t: f32) -> Vec3 {
        self.o + self.d * t
    }
}

/// Offset a point along its geometric normal so that rays leaving the surface do not hit it
/// again. The offset scales with the point's magnitude because f32 spacing does.
pub fn offset_origin(p: Vec3, ng: Vec3, towards: Vec3) -> Vec3 {
    let eps = 1e-4 * (1.0 + p.abs().max_element());
    let n = if ng.dot(towards) < 0.0 { -ng } else { ng };
    p + n * eps
}
