//! One triangle in the layout the traversal wants: a vertex and two edges, so the
//! Möller–Trumbore test needs no subtraction of vertices per ray.

use glam::Vec3A;

#[derive(Clone, Copy, Debug)]
pub(super) struct PreparedTriangle {
    v0: Vec3A,
    e1: Vec3A,
    e2: Vec3A,
}

/// Parametric distance and barycentrics (of v1 and v2) of a ray/triangle hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct TriangleHit {
    pub t: f32,
    pub b1: f32,
    pub b2: f32,
}

impl PreparedTriangle {
    /// `None` for triangles that can never be hit: zero area or non-finite vertices.
    /// Dropping them at build time keeps them out of the BVH builder as well, which
    /// does not expect NaN boxes.
    pub fn new(v0: Vec3A, v1: Vec3A, v2: Vec3A) -> Option<Self> {
        let e1 = v1 - v0;
        let e2 = v2 - v0;
        let n = e1.cross(e2);
        let finite = v0.is_finite() && v1.is_finite() && v2.is_finite() && n.is_finite();
        if !finite || n == Vec3A::ZERO {
            return None;
        }
        Some(PreparedTriangle { v0, e1, e2 })
    }

    pub fn vertices(&self) -> [Vec3A; 3] {
        [self.v0, self.v0 + self.e1, self.v0 + self.e2]
    }

    /// Hit with `0 < t < t_max` (t in units of `d`). Every comparison is written so that a
    /// NaN anywhere rejects the hit.
    #[inline(always)]
    pub fn intersect(&self, o: Vec3A, d: Vec3A, t_max: f32) -> Option<TriangleHit> {
        let p = d.cross(self.e2);
        let det = self.e1.dot(p);
        // det == 0: ray parallel to the plane (or a sliver that rounds flat).
        if det == 0.0 {
            return None;
        }
        let inv_det = 1.0 / det;
        let s = o - self.v0;
        let b1 = s.dot(p) * inv_det;
        if !(0.0..=1.0).contains(&b1) {
            return None;
        }
        let q = s.cross(self.e1);
        let b2 = d.dot(q) * inv_det;
        if !(b2 >= 0.0 && b1 + b2 <= 1.0) {
            return None;
        }
        let t = self.e2.dot(q) * inv_det;
        if t > 0.0 && t < t_max {
            Some(TriangleHit { t, b1, b2 })
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::vec3a;

    fn unit() -> PreparedTriangle {
        PreparedTriangle::new(
            vec3a(0.0, 0.0, 0.0),
            vec3a(1.0, 0.0, 0.0),
            vec3a(0.0, 1.0, 0.0),
        )
        .expect("unit triangle is valid")
    }

    #[test]
    fn barycentrics_reconstruct_the_hit_point() {
        let tri = unit();
        let o = vec3a(0.2, 0.3, 2.0);
        let d = vec3a(0.05, -0.1, -4.0);
        let h = tri.intersect(o, d, f32::INFINITY).expect("hits");
        let [v0, v1, v2] = tri.vertices();
        let p = v0 * (1.0 - h.b1 - h.b2) + v1 * h.b1 + v2 * h.b2;
        assert!((p - (o + d * h.t)).length() < 1e-6, "{p:?}");
        assert!((h.t - 0.5).abs() < 1e-6);
    }

    #[test]
    fn misses_outside_and_behind_and_beyond() {
        let tri = unit();
        let down = vec3a(0.0, 0.0, -1.0);
        assert!(tri.intersect(vec3a(0.8, 0.8, 1.0), down, 10.0).is_none());
        assert!(tri.intersect(vec3a(0.2, 0.2, -1.0), down, 10.0).is_none());
        assert!(tri.intersect(vec3a(0.2, 0.2, 1.0), down, 1.0).is_none());
        assert!(tri.intersect(vec3a(0.2, 0.2, 1.0), down, 1.0001).is_some());
    }

    #[test]
    fn degenerate_and_non_finite_triangles_are_rejected() {
        let a = vec3a(1.0, 2.0, 3.0);
        assert!(PreparedTriangle::new(a, a, vec3a(0.0, 0.0, 1.0)).is_none());
        assert!(PreparedTriangle::new(a, a * 2.0, a * 3.0).is_none());
        assert!(PreparedTriangle::new(a, vec3a(f32::NAN, 0.0, 0.0), a * 3.0).is_none());
        assert!(PreparedTriangle::new(a, vec3a(f32::INFINITY, 0.0, 0.0), -a).is_none());
    }

    #[test]
    fn nan_rays_miss() {
        let tri = unit();
        let nan = vec3a(f32::NAN, 0.0, 0.0);
        assert!(tri.intersect(nan, vec3a(0.0, 0.0, -1.0), 10.0).is_none());
        assert!(tri.intersect(vec3a(0.2, 0.2, 1.0), nan, 10.0).is_none());
        assert!(tri
            .intersect(vec3a(0.2, 0.2, 1.0), vec3a(0.0, 0.0, -1.0), f32::NAN)
            .is_none());
    }
}
