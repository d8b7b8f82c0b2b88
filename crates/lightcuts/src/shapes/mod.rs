//! Shapes: every Mitsuba shape plugin becomes a [`TriangleMesh`] in world space.
//! One file per plugin (`obj`, `ply`, `serialized`, `rectangle`, `cube`, `sphere`, `disk`).

mod mesh;

pub use mesh::TriangleMesh;
