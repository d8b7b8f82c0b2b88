//! Cuts through the light trees and the error bounds that drive them (Lightcuts §3–4).
//!
//! `bounds`: upper bounds on the geometric term G of a cluster as seen from a receiver (the
//! material bound M lives with each BSDF, `bsdfs::bounds`). `cut`: per receiver, refine from
//! the roots while the largest cluster bound exceeds the error ratio times the total estimate.

pub mod bounds;
mod cut;
pub mod product;
pub(crate) mod response;

pub use cut::{lightcut, CutOptions, CutResult, Representatives};
pub use product::{product_cut, ProductOptions, ProductResult, RefineRule};
