use crate::color::Rgb;
use crate::error::Result;
use crate::math::Vec3;
use crate::scene_description::Plugin;

/// Mitsuba `directional`: light arriving from infinitely far; `irradiance` in W/m² on a surface
/// facing it. `direction` is where the light travels (local +z under `to_world`).
#[derive(Clone, Debug)]
pub struct DirectionalEmitter {
    pub direction: Vec3,
    pub irradiance: Rgb,
}

impl DirectionalEmitter {
    pub fn from_plugin(p: &Plugin) -> Result<Self> {
        let direction = match p.vector_opt("direction")? {
            Some(d) => d,
            None => p.transform("to_world")?.vector(Vec3::Z),
        };
        let direction = direction
            .try_normalize()
            .ok_or_else(|| p.error("direction has zero length"))?;
        let irradiance = p.rgb_opt("irradiance")?.unwrap_or(Rgb::ONE);
        Ok(DirectionalEmitter {
            direction,
            irradiance,
        })
    }
}
