use super::Environment;
use crate::error::{Diagnostics, Result};
use crate::scene_description::Plugin;
use crate::textures::Image;

/// Mitsuba `envmap`: a lat-long radiance image (`filename`: EXR, Radiance HDR, or an 8-bit
/// format, sRGB-decoded), times `scale`, placed by `to_world`.
pub fn from_plugin(p: &Plugin, diag: &Diagnostics) -> Result<Environment> {
    let filename = p
        .string_opt("filename")?
        .ok_or_else(|| p.error("missing property \"filename\""))?;
    let scale = p.float("scale", 1.0)?;
    let to_world = p.transform("to_world")?;
    // Only changes how Mitsuba samples the map, not what it renders.
    let _ = p.bool("mis_compensation", false)?;
    let image =
        Image::load_shared(std::path::Path::new(filename), false, diag).map_err(|e| p.error(e))?;
    Environment::from_lat_long(&image, to_world, scale)
        .map_err(|m| p.error(format!("{filename}: {m}")))
}
