use super::Environment;
use crate::color::Rgb;
use crate::error::Result;
use crate::scene_description::Plugin;

/// Mitsuba `constant`: the same `radiance` (default 1) from every direction.
pub fn from_plugin(p: &Plugin) -> Result<Environment> {
    if p.color_param("radiance")?
        .is_some_and(|c| matches!(c, crate::scene_description::ColorParam::Texture(_)))
    {
        return Err(p.error("radiance must be a constant colour here (a texture has no meaning on a constant environment)"));
    }
    let radiance = p.rgb_opt("radiance")?.unwrap_or(Rgb::ONE);
    if !radiance.is_finite() {
        return Err(p.error("radiance must be finite"));
    }
    Ok(Environment::constant(radiance))
}
