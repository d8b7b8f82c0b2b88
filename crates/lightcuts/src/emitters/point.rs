use crate::color::Rgb;
use crate::error::Result;
use crate::math::Vec3;
use crate::scene_description::Plugin;

/// Mitsuba `point`: an isotropic point light; `intensity` in W/sr.
#[derive(Clone, Debug)]
pub struct PointEmitter {
    pub position: Vec3,
    pub intensity: Rgb,
}

impl PointEmitter {
    pub fn from_plugin(p: &Plugin) -> Result<Self> {
        // `position` wins over `to_world`, as in Mitsuba.
        let position = match p.vector_opt("position")? {
            Some(pos) => pos,
            None => p.transform("to_world")?.point(Vec3::ZERO),
        };
        let intensity = p.rgb_opt("intensity")?.unwrap_or(Rgb::ONE);
        Ok(PointEmitter {
            position,
            intensity,
        })
    }
}
