//! Mitsuba's `disk`: the unit disk in the z=0 plane, normal +z, uv = (r, φ / 2π).

use std::f32::consts::PI;

use crate::error::Result;
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;

use super::TriangleMesh;

/// Segments around the rim.
pub const DISK_SEGMENTS: u32 = 128;

/// The unit disk as a fan. The centre has one vertex per segment (its φ is undefined) and the
/// seam is duplicated, so uvs stay continuous. The rim is pushed out slightly so that the
/// area is exactly π, keeping an emitter's power.
pub fn disk() -> TriangleMesh {
    let n = DISK_SEGMENTS;
    let polygon_area = 0.5 * n as f64 * (2.0 * std::f64::consts::PI / n as f64).sin();
    let rim = (std::f64::consts::PI / polygon_area).sqrt() as f32;
    let mut m = TriangleMesh::default();
    let mut uvs = Vec::new();
    for j in 0..n {
        m.positions.push(Vec3::ZERO);
        uvs.push(Vec2::new(0.0, (j as f32 + 0.5) / n as f32));
    }
    for j in 0..=n {
        let v = j as f32 / n as f32;
        let (s, c) = (v * 2.0 * PI).sin_cos();
        m.positions.push(Vec3::new(c * rim, s * rim, 0.0));
        uvs.push(Vec2::new(1.0, v));
    }
    for j in 0..n {
        // Counter-clockwise seen from +z.
        m.indices.push([j, n + j, n + j + 1]);
    }
    m.normals = Some(vec![Vec3::Z; m.positions.len()]);
    m.uvs = Some(uvs);
    m
}

pub(super) fn load(plugin: &Plugin) -> Result<TriangleMesh> {
    let to_world = plugin.transform("to_world")?;
    super::finish_analytic(plugin, disk(), &to_world)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Mat4, Transform};
    use crate::scene_description::Value;
    use crate::shapes::test_util::plugin;

    #[test]
    fn unit_disk() {
        let m = disk();
        assert!(m.validate().is_ok());
        assert_eq!(m.triangle_count(), DISK_SEGMENTS as usize);
        assert!((m.total_area() / PI - 1.0).abs() < 1e-5);
        for t in 0..m.triangle_count() {
            assert!(m.face_normal(t).normalize().abs_diff_eq(Vec3::Z, 1e-5));
        }
        let b = m.bounds();
        assert!(b.max.x > 1.0 && b.max.x < 1.001 && b.min.x < -1.0 && b.min.x > -1.001);
        // uv = (r, φ/2π) on the rim.
        let uvs = m.uvs.as_ref().unwrap();
        let k = (DISK_SEGMENTS + DISK_SEGMENTS / 4) as usize; // φ = π/2
        assert!(m.positions[k].abs_diff_eq(Vec3::new(0.0, 1.0, 0.0), 1e-3));
        assert!(uvs[k].abs_diff_eq(Vec2::new(1.0, 0.25), 1e-6));
    }

    #[test]
    fn mirrored_disk_keeps_transformed_normal() {
        // Rotate to face +y, then mirror y: Mitsuba's normal (inverse transpose) is -y.
        let m4 = Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0))
            * Mat4::from_rotation_x(-std::f32::consts::FRAC_PI_2);
        let p = plugin(
            "disk",
            vec![("to_world", Value::Transform(Transform::new(m4)))],
        );
        let m = load(&p).unwrap();
        let expect = Transform::new(m4).normal(Vec3::Z).normalize();
        assert!(expect.abs_diff_eq(-Vec3::Y, 1e-5));
        for t in 0..m.triangle_count() {
            assert!(m.face_normal(t).normalize().abs_diff_eq(expect, 1e-4));
            assert!(m.shading_normal(t, 0.1, 0.1).abs_diff_eq(expect, 1e-4));
        }
    }
}
