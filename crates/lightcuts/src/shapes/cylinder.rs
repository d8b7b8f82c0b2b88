//! Mitsuba's `cylinder`: an open tube of `radius` from `p0` to `p1` (no caps), normals
//! outward, uv = (φ / 2π, z) in the local frame.

use std::f32::consts::PI;

use crate::error::Result;
use crate::math::{Frame, Mat4, Transform, Vec2, Vec3, Vec4};
use crate::scene_description::Plugin;

use super::TriangleMesh;

/// Segments around the axis.
pub const CYLINDER_SEGMENTS: u32 = 128;

/// The unit tube: radius 1 around +z, from z=0 to z=1, seam duplicated. The polygon is pushed
/// out slightly so that the area is exactly 2π.
pub fn cylinder() -> TriangleMesh {
    let n = CYLINDER_SEGMENTS;
    let rim = (PI as f64 / (n as f64 * (std::f64::consts::PI / n as f64).sin())) as f32;
    let mut m = TriangleMesh::default();
    let (mut normals, mut uvs) = (Vec::new(), Vec::new());
    for z in [0.0f32, 1.0] {
        for j in 0..=n {
            let u = j as f32 / n as f32;
            let (s, c) = (u * 2.0 * PI).sin_cos();
            m.positions.push(Vec3::new(c * rim, s * rim, z));
            normals.push(Vec3::new(c, s, 0.0));
            uvs.push(Vec2::new(u, z));
        }
    }
    let top = n + 1;
    for j in 0..n {
        // +φ then +z, whose cross product points outward.
        m.indices.push([j, j + 1, top + j + 1]);
        m.indices.push([j, top + j + 1, top + j]);
    }
    m.normals = Some(normals);
    m.uvs = Some(uvs);
    m
}

pub(super) fn load(plugin: &Plugin) -> Result<TriangleMesh> {
    let p0 = plugin.vector_opt("p0")?.unwrap_or(Vec3::ZERO);
    let p1 = plugin.vector_opt("p1")?.unwrap_or(Vec3::Z);
    let radius = plugin.float("radius", 1.0)?;
    let axis = p1 - p0;
    let length = axis.length();
    if !(radius.is_finite() && radius > 0.0) {
        return Err(plugin.error(format!("radius must be positive, found {radius}")));
    }
    if !(length.is_finite() && length > 0.0 && p0.is_finite()) {
        return Err(plugin.error("p0 and p1 must be distinct finite points"));
    }
    // As Mitsuba: to_world · translate(p0) · frame(axis) · scale(r, r, length).
    let f = Frame::from_normal(axis / length);
    let frame = Mat4::from_cols(f.s.extend(0.0), f.t.extend(0.0), f.n.extend(0.0), Vec4::W);
    let local = Transform::new(
        Mat4::from_translation(p0) * frame * Mat4::from_scale(Vec3::new(radius, radius, length)),
    );
    let to_world = local.then(&plugin.transform("to_world")?);
    super::finish_analytic(plugin, cylinder(), &to_world)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_description::Value;
    use crate::shapes::test_util::plugin;

    fn assert_outward(m: &TriangleMesh, p0: Vec3, axis: Vec3) {
        for t in 0..m.triangle_count() {
            let [a, b, c] = m.vertices(t);
            let q = (a + b + c) / 3.0 - p0;
            let out = q - axis * q.dot(axis);
            assert!(m.face_normal(t).dot(out) > 0.0, "triangle {t} inward");
            assert!(m.shading_normal(t, 0.3, 0.3).dot(out) > 0.0);
        }
    }

    #[test]
    fn unit_tube() {
        let m = cylinder();
        assert!(m.validate().is_ok());
        assert!((m.total_area() / (2.0 * PI) - 1.0).abs() < 1e-5);
        assert_outward(&m, Vec3::ZERO, Vec3::Z);
    }

    #[test]
    fn endpoints_radius_and_mirror() {
        let mirror = Transform::new(Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0)));
        let p = plugin(
            "cylinder",
            vec![
                ("p0", Value::Vector(Vec3::new(1.0, 0.0, 0.0))),
                ("p1", Value::Vector(Vec3::new(1.0, 3.0, 0.0))),
                ("radius", Value::Float(0.5)),
                ("to_world", Value::Transform(mirror)),
            ],
        );
        let m = load(&p).unwrap();
        // Mirrored in y: the axis runs from (1,0,0) to (1,-3,0).
        assert!((m.total_area() / (2.0 * PI * 0.5 * 3.0) - 1.0).abs() < 1e-4);
        let b = m.bounds();
        assert!(
            (b.min.y + 3.0).abs() < 1e-4 && b.max.y.abs() < 1e-4,
            "{b:?}"
        );
        assert!(
            (b.max.x - 1.5).abs() < 1e-3 && (b.max.z - 0.5).abs() < 1e-3,
            "{b:?}"
        );
        assert_outward(&m, Vec3::new(1.0, 0.0, 0.0), -Vec3::Y);
        let e = load(&plugin("cylinder", vec![("p1", Value::Vector(Vec3::ZERO))])).unwrap_err();
        assert!(e.to_string().contains("distinct"), "{e}");
    }
}
