//! Point lights: every kind of illumination becomes lights of three types (Lightcuts §1):
//! omni (point and spot lights), oriented (area-light samples, later diffuse VPLs) and
//! directional (distant lights, later environment maps and sky). They are plain data; the
//! integrators and light trees read them.

mod conversion;
mod environment;
mod point_light;

pub use conversion::{from_scene, LightOptions};
pub use point_light::{DirectionalLight, Geometry, Incident, OmniLight, OrientedLight};

/// All point lights of a scene, one list per type (each type gets its own light tree).
#[derive(Clone, Debug, Default)]
pub struct PointLights {
    pub omni: Vec<OmniLight>,
    pub oriented: Vec<OrientedLight>,
    pub directional: Vec<DirectionalLight>,
}

impl PointLights {
    pub fn len(&self) -> usize {
        self.omni.len() + self.oriented.len() + self.directional.len()
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Memory held by the light lists.
    pub fn bytes(&self) -> usize {
        use std::mem::size_of;
        self.omni.capacity() * size_of::<OmniLight>()
            + self.oriented.capacity() * size_of::<OrientedLight>()
            + self.directional.capacity() * size_of::<DirectionalLight>()
    }
}
