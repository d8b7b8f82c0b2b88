//! Emitters as the scene describes them, one file per Mitsuba plugin. They are turned into
//! point lights by [`crate::lights`]; nothing here is evaluated during rendering except the
//! radiance an eye ray sees when it hits an area emitter.

mod area;
mod constant;
mod directional;
mod environment;
mod envmap;
mod point;
mod projector;
mod spot;
pub mod sunsky;

pub use area::AreaEmitter;
pub use directional::DirectionalEmitter;
pub use environment::{direction_to_uv, uv_to_direction, Environment};
pub use point::PointEmitter;
pub use projector::ProjectorEmitter;
pub use spot::{SpotEmitter, SpotProfile};
pub use sunsky::SunSky;

use crate::error::{Diagnostics, Result};
use crate::scene_description::Plugin;

#[derive(Clone, Debug)]
pub enum Emitter {
    Area(AreaEmitter),
    Point(PointEmitter),
    Spot(SpotEmitter),
    Projector(ProjectorEmitter),
    Directional(DirectionalEmitter),
    /// Sun (directional lights) and sky (a lat-long image for the environment light).
    SunSky(Box<SunSky>),
    /// `envmap` or `constant`: at most one per scene, as in Mitsuba.
    Environment(Environment),
}

/// Builds a free-standing (non-area) emitter. `Ok(None)` after a warning for kinds we skip.
pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<Option<Emitter>> {
    Ok(Some(match plugin.kind.as_str() {
        "point" => Emitter::Point(PointEmitter::from_plugin(plugin)?),
        "spot" => Emitter::Spot(SpotEmitter::from_plugin(plugin, diag)?),
        "projector" => Emitter::Projector(ProjectorEmitter::from_plugin(plugin, diag)?),
        "directional" => Emitter::Directional(DirectionalEmitter::from_plugin(plugin)?),
        "sunsky" | "sun" | "sky" => Emitter::SunSky(Box::new(SunSky::from_plugin(plugin, diag)?)),
        "envmap" => Emitter::Environment(envmap::from_plugin(plugin, diag)?),
        "constant" => Emitter::Environment(constant::from_plugin(plugin)?),
        "area" => {
            return Err(plugin.error("an area emitter must be nested inside a <shape>"));
        }
        _ => {
            diag.warn_at(
                &plugin.loc,
                format!("{}: unknown emitter, skipped", plugin.describe()),
            )?;
            return Ok(None);
        }
    }))
}
