//! Mitsuba's `cube`: [-1,1]³, 12 triangles, outward normals, each face mapped to [0,1]² in uv.

use crate::error::Result;
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;

use super::TriangleMesh;

/// The object-space cube: 24 vertices (4 per face, so normals and uvs are per face).
pub fn cube() -> TriangleMesh {
    // Per face: outward normal n and tangents (s, t) with s × t = n, so that the
    // counter-clockwise corners below wind outward.
    let faces = [
        (Vec3::X, Vec3::Y, Vec3::Z),
        (-Vec3::X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::Z, Vec3::X),
        (-Vec3::Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (-Vec3::Z, Vec3::Y, Vec3::X),
    ];
    let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    let mut m = TriangleMesh {
        normals: Some(Vec::with_capacity(24)),
        uvs: Some(Vec::with_capacity(24)),
        ..Default::default()
    };
    for (n, s, t) in faces {
        let base = m.positions.len() as u32;
        for (a, b) in corners {
            m.positions.push(n + s * a + t * b);
            if let Some(ns) = &mut m.normals {
                ns.push(n);
            }
            if let Some(uvs) = &mut m.uvs {
                uvs.push(Vec2::new(0.5 * (a + 1.0), 0.5 * (b + 1.0)));
            }
        }
        m.indices.push([base, base + 1, base + 2]);
        m.indices.push([base, base + 2, base + 3]);
    }
    m
}

pub(super) fn load(plugin: &Plugin) -> Result<TriangleMesh> {
    let to_world = plugin.transform("to_world")?;
    let mut m = super::finish_analytic(plugin, cube(), &to_world)?;
    // The cube is a mesh in Mitsuba, so it honours `face_normals`.
    if plugin.bool("face_normals", false)? {
        m.normals = None;
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Mat4, Transform};
    use crate::scene_description::Value;
    use crate::shapes::test_util::plugin;

    fn assert_outward(m: &TriangleMesh, center: Vec3) {
        for t in 0..m.triangle_count() {
            let [a, b, c] = m.vertices(t);
            let centroid = (a + b + c) / 3.0;
            let n = m.face_normal(t);
            assert!(n.dot(centroid - center) > 0.0, "triangle {t} points inward");
            let ns = m.shading_normal(t, 1.0 / 3.0, 1.0 / 3.0);
            assert!(
                ns.dot(n.normalize()) > 0.999,
                "triangle {t}: {ns:?} vs {n:?}"
            );
        }
    }

    #[test]
    fn unit_cube() {
        let m = cube();
        assert!(m.validate().is_ok());
        assert_eq!(m.triangle_count(), 12);
        assert!((m.total_area() - 24.0).abs() < 1e-5);
        assert_eq!(m.bounds().min, Vec3::splat(-1.0));
        assert_eq!(m.bounds().max, Vec3::splat(1.0));
        assert_outward(&m, Vec3::ZERO);
        for uv in m.uvs.as_ref().unwrap() {
            assert!(uv.x == 0.0 || uv.x == 1.0);
            assert!(uv.y == 0.0 || uv.y == 1.0);
        }
    }

    #[test]
    fn mirrored_cube_stays_outward() {
        let m4 = Mat4::from_translation(Vec3::new(3.0, 0.0, 0.0))
            * Mat4::from_scale(Vec3::new(1.0, -1.0, 0.5));
        let p = plugin(
            "cube",
            vec![("to_world", Value::Transform(Transform::new(m4)))],
        );
        let m = load(&p).unwrap();
        assert!((m.total_area() - 16.0).abs() < 1e-4);
        assert_outward(&m, Vec3::new(3.0, 0.0, 0.0));
    }

    #[test]
    fn face_normals_drops_shading_normals() {
        let p = plugin("cube", vec![("face_normals", Value::Boolean(true))]);
        assert!(load(&p).unwrap().normals.is_none());
    }
}
