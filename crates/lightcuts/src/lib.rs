//! # lightcuts
//!
//! A CPU renderer for scenes lit by thousands to millions of lights, implementing Lightcuts
//! (Walter et al. 2005) and Multidimensional Lightcuts (Walter et al. 2006).
//!
//! The modules follow the data flow, one way:
//!
//! ```text
//! scene_description (Mitsuba XML) → scene (shapes, bsdfs, textures, emitters, sensors, accel)
//!   → lights (omni / oriented / directional point lights) → light trees → cuts (per point;
//!   per pixel over gather trees, `gather`) → integrators → film (EXR, PNG)
//! ```

// `!(x > 0.0)` is deliberate throughout: it is also true for NaN, which must be rejected too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod accel;
pub mod bsdfs;
pub mod color;
pub mod cuts;
pub mod emitters;
pub mod error;
pub mod files;
pub mod film;
pub mod gather;
pub mod generate;
pub mod integrators;
pub mod lights;
pub mod lighttree;
pub mod math;
pub mod media;
pub mod render;
pub mod scene;
pub mod scene_description;
pub mod sensors;
pub mod shapes;
pub mod stats;
pub mod textures;

#[cfg(test)]
mod test_util;

pub use color::Rgb;
pub use error::{Diagnostics, Error, Location, Result};
