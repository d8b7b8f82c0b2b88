use super::perspective::{Camera, Projection};
use crate::error::Result;
use crate::math::Vec2;
use crate::scene_description::Plugin;

/// Mitsuba `orthographic`: parallel rays along local +z from the sensor plane
/// [−1, 1] × [−1/aspect, 1/aspect] at z = `near_clip`; `to_world`'s scale sizes the plane.
pub(super) fn from_plugin(p: &Plugin, width: usize, height: usize) -> Result<Camera> {
    let aspect = width as f32 / height as f32;
    let near_clip = p.float("near_clip", 0.01)?;
    let far_clip = p.float("far_clip", 10000.0)?;
    if !(near_clip >= 0.0 && far_clip > near_clip && far_clip.is_finite()) {
        return Err(p.error(format!(
            "need 0 <= near_clip < far_clip, got {near_clip} and {far_clip}"
        )));
    }
    Ok(Camera {
        projection: Projection::Orthographic,
        to_world: p.transform("to_world")?,
        motion: Vec::new(),
        tan_half: Vec2::new(1.0, 1.0 / aspect),
        width,
        height,
        near_clip,
        far_clip,
        aperture_radius: 0.0,
        focus_distance: 1.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Mat4, Transform, Vec3};
    use crate::scene_description::Value;

    fn sensor(props: &[(&str, Value)]) -> Plugin {
        crate::test_util::plugin("sensor", "orthographic", props.to_vec())
    }

    /// Mitsuba's mapping: film x 0 → local x +1 (the image's left), film y 0 → local
    /// y +1/aspect (top); every ray parallel to +z, starting on the near plane.
    #[test]
    fn rays_are_parallel_from_the_unit_sensor_plane() {
        let cam = from_plugin(&sensor(&[("near_clip", Value::Float(0.5))]), 200, 100).unwrap();
        let (r, far) = cam.generate_ray(Vec2::new(0.0, 0.0), Vec2::new(0.3, 0.7));
        assert!(
            (r.o - Vec3::new(1.0, 0.5, 0.5)).length() < 1e-6,
            "{:?}",
            r.o
        );
        assert!((r.d - Vec3::Z).length() < 1e-6);
        assert!((far - (10000.0 - 0.5)).abs() < 1e-3);
        let (r, _) = cam.generate_ray(Vec2::new(150.0, 75.0), Vec2::ZERO);
        assert!(
            (r.o - Vec3::new(-0.5, -0.25, 0.5)).length() < 1e-6,
            "{:?}",
            r.o
        );
        assert!((r.d - Vec3::Z).length() < 1e-6);
    }

    /// A scaled `to_world` widens the plane and leaves the direction a unit vector.
    #[test]
    fn to_world_scale_sizes_the_plane() {
        let m = Transform::new(Mat4::from_scale(Vec3::new(10.0, 10.0, 1.0)));
        let p = sensor(&[("to_world", Value::Transform(m))]);
        let cam = from_plugin(&p, 100, 100).unwrap();
        let (r, _) = cam.generate_ray(Vec2::new(0.0, 100.0), Vec2::ZERO);
        assert!(
            (r.o - Vec3::new(10.0, -10.0, 0.01)).length() < 1e-4,
            "{:?}",
            r.o
        );
        assert!((r.d.length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn bad_clip_planes_are_errors() {
        let p = sensor(&[
            ("near_clip", Value::Float(2.0)),
            ("far_clip", Value::Float(1.0)),
        ]);
        assert!(from_plugin(&p, 10, 10)
            .unwrap_err()
            .to_string()
            .contains("near_clip"));
    }
}
