//! Textures: `bitmap` (PNG, JPEG, BMP, EXR, HDR) and `checkerboard`, plus constants.
//! One file per Mitsuba plugin. (Being written.)

use crate::color::Rgb;
use crate::math::Vec2;

/// A spatially varying colour, evaluated at a surface UV.
#[derive(Clone, Debug)]
pub enum Texture {
    Constant(Rgb),
}

impl Texture {
    pub fn eval(&self, _uv: Vec2) -> Rgb {
        match self {
            Texture::Constant(c) => *c,
        }
    }
}
