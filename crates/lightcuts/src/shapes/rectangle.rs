//! Mitsuba's `rectangle`: the square [-1,1]² in the z=0 plane, normal +z, uv over [0,1]².

use crate::error::Result;
use crate::math::{Vec2, Vec3};
use crate::scene_description::Plugin;

use super::TriangleMesh;

/// The object-space rectangle; uv = ((x+1)/2, (y+1)/2) as in Mitsuba.
pub fn rectangle() -> TriangleMesh {
    let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    TriangleMesh {
        positions: corners.iter().map(|&(x, y)| Vec3::new(x, y, 0.0)).collect(),
        normals: Some(vec![Vec3::Z; 4]),
        uvs: Some(
            corners
                .iter()
                .map(|&(x, y)| Vec2::new(0.5 * (x + 1.0), 0.5 * (y + 1.0)))
                .collect(),
        ),
        // Counter-clockwise seen from +z, so the winding normal is +z.
        indices: vec![[0, 1, 2], [0, 2, 3]],
        flip_normals: false,
    }
}

pub(super) fn load(plugin: &Plugin) -> Result<TriangleMesh> {
    let to_world = plugin.transform("to_world")?;
    super::finish_analytic(plugin, rectangle(), &to_world)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Mat4, Transform};
    use crate::scene_description::Value;
    use crate::shapes::test_util::plugin;

    #[test]
    fn unit_rectangle() {
        let m = rectangle();
        assert_eq!(m.triangle_count(), 2);
        assert!((m.total_area() - 4.0).abs() < 1e-6);
        for t in 0..2 {
            assert!(m.face_normal(t).normalize().abs_diff_eq(Vec3::Z, 1e-6));
        }
        let b = m.bounds();
        assert_eq!(b.min, Vec3::new(-1.0, -1.0, 0.0));
        assert_eq!(b.max, Vec3::new(1.0, 1.0, 0.0));
        // uv (0,0) at (-1,-1), (1,1) at (1,1).
        assert_eq!(m.uv(0, 0.0, 0.0), Vec2::ZERO);
        assert_eq!(m.uv(0, 0.0, 1.0), Vec2::ONE);
    }

    #[test]
    fn mirrored_rectangle_keeps_normal_along_transformed_normal() {
        // Scale x by -2: a mirror. Mitsuba's normal is the inverse transpose of +z: still +z.
        let t = Transform::new(Mat4::from_scale(Vec3::new(-2.0, 1.0, 1.0)));
        let p = plugin("rectangle", vec![("to_world", Value::Transform(t))]);
        let m = load(&p).unwrap();
        assert!((m.total_area() - 8.0).abs() < 1e-5);
        for tri in 0..2 {
            assert!(m.face_normal(tri).normalize().abs_diff_eq(Vec3::Z, 1e-6));
            assert!(m.shading_normal(tri, 0.2, 0.2).abs_diff_eq(Vec3::Z, 1e-6));
        }
    }

    #[test]
    fn flip_normals_points_down() {
        let p = plugin("rectangle", vec![("flip_normals", Value::Boolean(true))]);
        let m = load(&p).unwrap();
        assert!(m.face_normal(0).normalize().abs_diff_eq(-Vec3::Z, 1e-6));
        assert!(m.shading_normal(0, 0.2, 0.2).abs_diff_eq(-Vec3::Z, 1e-6));
    }
}
