use crate::color::Rgb;
use crate::emitters::SpotProfile;
use crate::math::Vec3;

/// What a point light delivers at a receiver: the unit direction towards the light, the
/// distance (infinite for directional lights) and G·I, the geometric term times intensity.
#[derive(Clone, Copy, Debug)]
pub struct Incident {
    pub wi: Vec3,
    pub dist: f32,
    pub value: Rgb,
}

/// An isotropic or spot point light. `intensity` in W/sr; G = falloff / d².
#[derive(Clone, Copy, Debug)]
pub struct OmniLight {
    pub position: Vec3,
    pub intensity: Rgb,
    /// Spot axis (unit, direction of emission) and profile; `None` for isotropic lights.
    pub spot: Option<(Vec3, SpotProfile)>,
}

/// A one-sided light with a cosine falloff about `normal`; G = max(0, cos φ) / d². Area-light
/// samples carry I = L_e · A / n.
#[derive(Clone, Copy, Debug)]
pub struct OrientedLight {
    pub position: Vec3,
    pub normal: Vec3,
    pub intensity: Rgb,
}

/// Light from infinitely far away travelling along `direction`; `intensity` is the
/// irradiance on a surface facing it, G = 1.
#[derive(Clone, Copy, Debug)]
pub struct DirectionalLight {
    pub direction: Vec3,
    pub intensity: Rgb,
}

/// The geometric term of one light at a receiver: unit direction towards the light, distance
/// (infinite for directional lights) and G. The lightcut estimate scales M·G·V by a
/// cluster's intensity, so G is kept separate from the light's own intensity.
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    pub wi: Vec3,
    pub dist: f32,
    pub g: f32,
}

impl Geometry {
    fn with(self, intensity: Rgb) -> Incident {
        Incident {
            wi: self.wi,
            dist: self.dist,
            value: intensity * self.g,
        }
    }
}

/// Unit direction from `x` towards a light at `position`, the distance and its square; `None`
/// where they coincide.
pub(crate) fn towards(position: Vec3, x: Vec3) -> Option<(Vec3, f32, f32)> {
    let d = position - x;
    let d2 = d.length_squared();
    if !(d2 > 0.0) {
        return None;
    }
    let dist = d2.sqrt();
    Some((d / dist, dist, d2))
}

impl OmniLight {
    pub fn geometry(&self, x: Vec3) -> Option<Geometry> {
        let (wi, dist, d2) = towards(self.position, x)?;
        let mut g = 1.0 / d2;
        if let Some((axis, profile)) = &self.spot {
            g *= profile.falloff(-wi.dot(*axis));
        }
        (g > 0.0 && g.is_finite()).then_some(Geometry { wi, dist, g })
    }
    pub fn incident(&self, x: Vec3) -> Option<Incident> {
        self.geometry(x).map(|g| g.with(self.intensity))
    }
}

impl OrientedLight {
    pub fn geometry(&self, x: Vec3) -> Option<Geometry> {
        let (wi, dist, d2) = towards(self.position, x)?;
        let cos_phi = -wi.dot(self.normal);
        let g = cos_phi / d2;
        (cos_phi > 0.0 && g.is_finite()).then_some(Geometry { wi, dist, g })
    }
    pub fn incident(&self, x: Vec3) -> Option<Incident> {
        self.geometry(x).map(|g| g.with(self.intensity))
    }
}

/// An oriented light's geometry with d² clamped from below at `min_dist2` (indirect VPLs: the
/// 1/d² singularity next to a VPL would otherwise give bright splotches), G = cos φ / max(d²,
/// min_dist2), and the unclamped G beside it so that the energy removed can be reported.
pub fn clamped_geometry(l: &OrientedLight, x: Vec3, min_dist2: f32) -> Option<(Geometry, f32)> {
    Some(clamp_distance(l.geometry(x)?, min_dist2))
}

/// `geom` with its 1/d² clamped at `min_dist2` (G · d² / max(d², min_dist2)) and the unclamped
/// G: the clamp of every indirect light.
pub(crate) fn clamp_distance(geom: Geometry, min_dist2: f32) -> (Geometry, f32) {
    let d2 = geom.dist * geom.dist;
    if d2 >= min_dist2 {
        return (geom, geom.g);
    }
    let g = geom.g * (d2 / min_dist2);
    (Geometry { g, ..geom }, geom.g)
}

impl DirectionalLight {
    pub fn geometry(&self, _x: Vec3) -> Option<Geometry> {
        Some(Geometry {
            wi: -self.direction,
            dist: f32::INFINITY,
            g: 1.0,
        })
    }
    pub fn incident(&self, x: Vec3) -> Option<Incident> {
        self.geometry(x).map(|g| g.with(self.intensity))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn inverse_square_and_cosine() {
        let o = OmniLight {
            position: Vec3::new(0.0, 0.0, 2.0),
            intensity: Rgb::splat(4.0),
            spot: None,
        };
        let i = o.incident(Vec3::ZERO).unwrap();
        assert_eq!(i.value, Rgb::splat(1.0));
        assert_eq!(i.dist, 2.0);
        let l = OrientedLight {
            position: Vec3::new(0.0, 0.0, 1.0),
            normal: -Vec3::Z,
            intensity: Rgb::ONE,
        };
        assert!((l.incident(Vec3::ZERO).unwrap().value.r() - 1.0).abs() < 1e-6);
        // Behind the light: nothing.
        assert!(l.incident(Vec3::new(0.0, 0.0, 2.0)).is_none());
        let x = Vec3::new(1.0, 0.0, 0.0);
        let expect = (1.0 / 2f32.sqrt()) / 2.0;
        assert!((l.incident(x).unwrap().value.r() - expect).abs() < 1e-6);
    }
}
