//! Mitsuba's `sphere` (`center`, `radius`, `to_world`), tessellated in its own (φ, θ)
//! parametrisation: uv = (φ / 2π, θ / π) with θ measured from +z.

use std::f32::consts::PI;

use crate::error::Result;
use crate::math::{Mat4, Transform, Vec2, Vec3};
use crate::scene_description::Plugin;

use super::TriangleMesh;

/// Segments around the z axis.
pub const SPHERE_SEGMENTS: u32 = 256;
/// Rings from pole to pole.
pub const SPHERE_RINGS: u32 = 128;

fn direction(theta: f32, phi: f32) -> Vec3 {
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    Vec3::new(st * cp, st * sp, ct)
}

/// The unit sphere with exact normals. The seam (φ = 0 = 2π) is duplicated so uvs stay
/// continuous, and each pole has one vertex per segment (u at the segment's middle).
/// Positions are pushed out radially so that the total area is exactly 4π: emitters keep
/// Mitsuba's power.
pub fn sphere() -> TriangleMesh {
    let (ns, nr) = (SPHERE_SEGMENTS, SPHERE_RINGS);
    let mut dirs = Vec::new();
    let mut uvs = Vec::new();
    let mut indices = Vec::new();
    // North pole vertices 0..ns.
    for j in 0..ns {
        dirs.push(Vec3::Z);
        uvs.push(Vec2::new((j as f32 + 0.5) / ns as f32, 0.0));
    }
    // Inner rings i = 1..nr-1, each with ns + 1 vertices.
    let ring = |i: u32, j: u32| ns + (i - 1) * (ns + 1) + j;
    for i in 1..nr {
        let v = i as f32 / nr as f32;
        for j in 0..=ns {
            let u = j as f32 / ns as f32;
            dirs.push(direction(v * PI, u * 2.0 * PI));
            uvs.push(Vec2::new(u, v));
        }
    }
    let south = dirs.len() as u32;
    for j in 0..ns {
        dirs.push(-Vec3::Z);
        uvs.push(Vec2::new((j as f32 + 0.5) / ns as f32, 1.0));
    }
    // Winding: +θ then +φ, whose cross product points outward.
    for j in 0..ns {
        indices.push([j, ring(1, j), ring(1, j + 1)]);
    }
    for i in 1..nr - 1 {
        for j in 0..ns {
            let (a, b, c, d) = (
                ring(i, j),
                ring(i + 1, j),
                ring(i + 1, j + 1),
                ring(i, j + 1),
            );
            indices.push([a, b, c]);
            indices.push([a, c, d]);
        }
    }
    for j in 0..ns {
        indices.push([ring(nr - 1, j), south + j, ring(nr - 1, j + 1)]);
    }
    let mut m = TriangleMesh {
        positions: dirs.clone(),
        normals: Some(dirs),
        uvs: Some(uvs),
        indices,
        flip_normals: false,
    };
    let scale = (4.0 * PI as f64 / m.total_area() as f64).sqrt() as f32;
    for p in &mut m.positions {
        *p *= scale;
    }
    m
}

pub(super) fn load(plugin: &Plugin) -> Result<TriangleMesh> {
    let center = plugin.vector_opt("center")?.unwrap_or(Vec3::ZERO);
    let radius = plugin.float("radius", 1.0)?;
    if !(radius.is_finite() && radius > 0.0) {
        return Err(plugin.error(format!("radius must be positive, found {radius}")));
    }
    if !center.is_finite() {
        return Err(plugin.error(format!("center must be finite, found {center:?}")));
    }
    // As Mitsuba: to_world · translate(center) · scale(radius).
    let local =
        Transform::new(Mat4::from_translation(center) * Mat4::from_scale(Vec3::splat(radius)));
    let to_world = local.then(&plugin.transform("to_world")?);
    super::finish_analytic(plugin, sphere(), &to_world)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_description::Value;
    use crate::shapes::test_util::plugin;

    #[test]
    fn unit_sphere_area_normals_uvs() {
        let m = sphere();
        assert!(m.validate().is_ok());
        let area = m.total_area();
        assert!((area / (4.0 * PI) - 1.0).abs() < 1e-3, "area {area}");
        let ns = m.normals.as_ref().unwrap();
        let uvs = m.uvs.as_ref().unwrap();
        for (k, p) in m.positions.iter().enumerate() {
            assert!((p.length() - 1.0).abs() < 1e-3, "radius {}", p.length());
            assert!(ns[k].abs_diff_eq(p.normalize(), 1e-5));
            // Mitsuba's parametrisation, away from the poles where φ is undefined.
            if p.z.abs() < 0.999 {
                let d = p.normalize();
                let theta = d.z.clamp(-1.0, 1.0).acos() / PI;
                let mut phi = d.y.atan2(d.x);
                if phi < 0.0 {
                    phi += 2.0 * PI;
                }
                let u = phi / (2.0 * PI);
                assert!((uvs[k].y - theta).abs() < 1e-4);
                assert!((uvs[k].x - u).abs() < 1e-4 || (uvs[k].x - u).abs() > 0.9999);
            }
        }
        for t in 0..m.triangle_count() {
            let [a, b, c] = m.vertices(t);
            assert!(m.face_normal(t).dot(a + b + c) > 0.0, "triangle {t} inward");
        }
    }

    #[test]
    fn center_radius_and_mirror() {
        let t = Transform::new(Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)));
        let p = plugin(
            "sphere",
            vec![
                ("center", Value::Vector(Vec3::new(1.0, 2.0, 3.0))),
                ("radius", Value::Float(2.0)),
                ("to_world", Value::Transform(t)),
            ],
        );
        let m = load(&p).unwrap();
        let c = Vec3::new(-1.0, 2.0, 3.0);
        assert!((m.total_area() / (16.0 * PI) - 1.0).abs() < 1e-3);
        let b = m.bounds();
        assert!(b.min.abs_diff_eq(c - 2.0, 1e-2) && b.max.abs_diff_eq(c + 2.0, 1e-2));
        for t in (0..m.triangle_count()).step_by(97) {
            let [a, bb, cc] = m.vertices(t);
            let out = (a + bb + cc) / 3.0 - c;
            assert!(m.face_normal(t).dot(out) > 0.0, "triangle {t} inward");
            assert!(m.shading_normal(t, 0.3, 0.3).dot(out) > 0.0);
        }
    }

    #[test]
    fn bad_radius_is_an_error() {
        let p = plugin("sphere", vec![("radius", Value::Float(-1.0))]);
        assert!(load(&p).unwrap_err().to_string().contains("radius"));
    }
}
