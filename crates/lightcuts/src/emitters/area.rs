use crate::error::{Diagnostics, Result};
use crate::scene_description::Plugin;
use crate::textures::{self, Texture};
use crate::Rgb;

/// Mitsuba `area`: emits `radiance` (W/(m² sr)) from the front side of the shape it is nested in.
#[derive(Clone, Debug)]
pub struct AreaEmitter {
    /// Index of the emitting shape in `Scene::meshes`.
    pub shape: usize,
    pub radiance: Texture,
}

impl AreaEmitter {
    pub fn from_plugin(p: &Plugin, shape: usize, diag: &Diagnostics) -> Result<Self> {
        let radiance = textures::color_param(p, "radiance", Rgb::ONE, diag)?;
        Ok(AreaEmitter { shape, radiance })
    }
}
