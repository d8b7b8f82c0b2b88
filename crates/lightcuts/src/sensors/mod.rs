//! Sensors, one file per Mitsuba plugin: `perspective` (pinhole), `thinlens` (depth of
//! field) and `orthographic` (parallel rays). Each becomes a [`Camera`] that maps film
//! positions and lens samples to eye rays.

mod orthographic;
mod perspective;
mod thinlens;

pub use perspective::{fov_x_degrees, Camera, Projection};

use crate::error::{Diagnostics, Result};
use crate::scene_description::Plugin;

/// Builds the camera for a `<sensor>`; `width`/`height` are the full film size (the crop
/// window does not change the projection).
pub fn from_plugin(p: &Plugin, width: usize, height: usize, diag: &Diagnostics) -> Result<Camera> {
    match p.kind.as_str() {
        "perspective" => perspective::from_plugin(p, width, height),
        "thinlens" => thinlens::from_plugin(p, width, height),
        "orthographic" => orthographic::from_plugin(p, width, height),
        other => {
            diag.warn_at(
                &p.loc,
                format!(
                    "{}: sensor type \"{other}\" not supported, using a perspective camera",
                    p.describe()
                ),
            )?;
            perspective::from_plugin(p, width, height)
        }
    }
}
