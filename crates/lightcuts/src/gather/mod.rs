//! Gather points (Multidimensional Lightcuts §5): the eye samples of one pixel — sub-pixel
//! position, lens position, time instant — followed to their first non-specular point, each
//! with its strength (its share of the pixel times the path's throughput), and the per-pixel
//! gather tree that clusters them for the product cut (`cuts::product`).
//!
//! Everything here lives per pixel: memory stays bounded by the tile being rendered.

mod points;
pub(crate) mod tree;

#[cfg(test)]
mod tests;

pub use points::{emission, gather_points, push_eye_vertex, GatherPoint, PixelGather};
pub use tree::{GatherNode, GatherTree};
