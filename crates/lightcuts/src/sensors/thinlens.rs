use super::perspective::{self, Camera};
use crate::error::Result;
use crate::scene_description::Plugin;

/// Mitsuba `thinlens`: a perspective camera with a circular aperture focused at a plane.
pub(super) fn from_plugin(p: &Plugin, width: usize, height: usize) -> Result<Camera> {
    let mut cam = perspective::from_plugin(p, width, height)?;
    cam.aperture_radius = p.float("aperture_radius", 1.0)?;
    cam.focus_distance = p.float("focus_distance", 1.0)?;
    if !(cam.aperture_radius >= 0.0) || !(cam.focus_distance > 0.0) {
        return Err(p.error("need aperture_radius >= 0 and focus_distance > 0"));
    }
    Ok(cam)
}
