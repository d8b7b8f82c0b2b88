//! Mitsuba's `null`: a surface that does not interact with light, used for the boundaries of
//! participating media. Eye, shadow and particle rays pass it straight through (its opacity is
//! 0, so the pass-through paths of `mask` take every ray); it only switches the medium a ray is
//! in ([`crate::media`]).

use crate::error::Result;
use crate::scene_description::Plugin;

/// `<bsdf type="null"/>` has no parameters.
pub fn from_plugin(plugin: &Plugin) -> Result<super::Bsdf> {
    let _ = plugin;
    Ok(super::Bsdf::Null)
}
