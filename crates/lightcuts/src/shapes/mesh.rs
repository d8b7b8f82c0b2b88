use crate::math::{Bounds3, Transform, Vec2, Vec3};

/// Normals shorter than this (or not finite) are treated as missing.
const MIN_NORMAL_LENGTH_SQ: f32 = 1e-20;

/// An indexed triangle mesh. Normals and UVs are per vertex and optional, as in the files.
#[derive(Clone, Debug, Default)]
pub struct TriangleMesh {
    pub positions: Vec<Vec3>,
    /// Shading normals (per vertex), when the file has them and `face_normals` is off.
    pub normals: Option<Vec<Vec3>>,
    pub uvs: Option<Vec<Vec2>>,
    pub indices: Vec<[u32; 3]>,
    /// Mitsuba's `flip_normals`: both geometric and shading normals point the other way.
    pub flip_normals: bool,
}

/// ∂p/∂u of a triangle with corners `p` and texture coordinates `uv` (Mitsuba's mesh
/// tangent: (Δv₂ Δp₁ − Δv₁ Δp₂) / det); `None` for degenerate UVs.
pub(crate) fn dp_du_of(p: [Vec3; 3], uv: [Vec2; 3]) -> Option<Vec3> {
    let (duv10, duv20) = (uv[1] - uv[0], uv[2] - uv[0]);
    let det = duv10.x * duv20.y - duv10.y * duv20.x;
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let d = ((p[1] - p[0]) * duv20.y - (p[2] - p[0]) * duv10.y) / det;
    (d.length_squared() > 0.0 && d.is_finite()).then_some(d)
}

/// [`TriangleMesh::face_normal`] of a triangle with corners `[a, b, c]`.
pub(crate) fn face_normal_of([a, b, c]: [Vec3; 3], flip_normals: bool) -> Vec3 {
    let n = (b - a).cross(c - a);
    if flip_normals {
        -n
    } else {
        n
    }
}

/// [`TriangleMesh::shading_normal`] from a triangle's vertex normals (if any) and its face
/// normal.
pub(crate) fn shading_normal_of(
    normals: Option<[Vec3; 3]>,
    face: Vec3,
    flip_normals: bool,
    b1: f32,
    b2: f32,
) -> Vec3 {
    let n = match normals {
        Some([na, nb, nc]) => {
            let n = (na * (1.0 - b1 - b2) + nb * b1 + nc * b2).normalize_or_zero();
            if flip_normals {
                -n
            } else {
                n
            }
        }
        None => face.normalize_or_zero(),
    };
    if n == Vec3::ZERO {
        face.normalize_or_zero()
    } else {
        n
    }
}

impl TriangleMesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    pub fn bounds(&self) -> Bounds3 {
        Bounds3::from_points(self.positions.iter().copied())
    }

    /// Applies an object-to-world transform in place (normals by the inverse transpose).
    ///
    /// `keep_outward`: Mitsuba's analytic shapes (rectangle, cube, disk, sphere) transform their
    /// normal by the inverse transpose, so a mirroring transform keeps it outward; for them we
    /// swap the winding. Loaded meshes take the face normal from the world-space winding, as
    /// Mitsuba does, so a mirror flips it.
    pub fn transform(&mut self, t: &Transform, keep_outward: bool) {
        for p in &mut self.positions {
            *p = t.point(*p);
        }
        if let Some(ns) = &mut self.normals {
            for n in ns.iter_mut() {
                *n = t.normal(*n).normalize_or_zero();
            }
        }
        if keep_outward && t.flips_handedness() {
            for tri in &mut self.indices {
                tri.swap(1, 2);
            }
        }
    }

    pub fn vertices(&self, tri: usize) -> [Vec3; 3] {
        let [a, b, c] = self.indices[tri];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Unnormalised geometric normal (length = 2 × area), honouring `flip_normals`.
    pub fn face_normal(&self, tri: usize) -> Vec3 {
        face_normal_of(self.vertices(tri), self.flip_normals)
    }

    /// The vertex normals of `tri`, when the mesh has them.
    pub fn vertex_normals(&self, tri: usize) -> Option<[Vec3; 3]> {
        let ns = self.normals.as_ref()?;
        Some(self.indices[tri].map(|i| ns[i as usize]))
    }

    pub fn area(&self, tri: usize) -> f32 {
        0.5 * self.face_normal(tri).length()
    }

    pub fn total_area(&self) -> f32 {
        (0..self.indices.len()).map(|i| self.area(i)).sum()
    }

    /// Interpolated shading normal at barycentrics (`b1`, `b2`) of `tri`, normalised and
    /// honouring `flip_normals`; the normalised face normal when the mesh has none.
    pub fn shading_normal(&self, tri: usize, b1: f32, b2: f32) -> Vec3 {
        shading_normal_of(
            self.vertex_normals(tri),
            self.face_normal(tri),
            self.flip_normals,
            b1,
            b2,
        )
    }

    /// ∂p/∂u over triangle `tri` from its texture coordinates: the tangent Mitsuba orients
    /// the shading frame by (its `s` axis, what anisotropic BSDFs' `alpha_u` runs along).
    /// `None` without UVs or where they are degenerate (Mitsuba then takes the frame of the
    /// geometric normal).
    pub fn dp_du(&self, tri: usize) -> Option<Vec3> {
        let uvs = self.uvs.as_ref()?;
        let [a, b, c] = self.indices[tri];
        dp_du_of(
            self.vertices(tri),
            [uvs[a as usize], uvs[b as usize], uvs[c as usize]],
        )
    }

    /// Interpolated texture coordinates at barycentrics (`b1`, `b2`) of `tri`. Without UVs,
    /// Mitsuba's default: (0,0), (1,0), (1,1) at the three corners.
    pub fn uv(&self, tri: usize, b1: f32, b2: f32) -> Vec2 {
        let [t0, t1, t2] = match &self.uvs {
            Some(uvs) => {
                let [a, b, c] = self.indices[tri];
                [uvs[a as usize], uvs[b as usize], uvs[c as usize]]
            }
            None => [Vec2::ZERO, Vec2::new(1.0, 0.0), Vec2::ONE],
        };
        t0 * (1.0 - b1 - b2) + t1 * b1 + t2 * b2
    }

    /// Checks what a renderer relies on: indices in range, attribute arrays as long as the
    /// position array, finite positions and UVs. The message says what is wrong, for the
    /// caller to prefix with the file name.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.positions.len();
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(format!(
                "vertex {i} has a non-finite position {:?}",
                self.positions[i]
            ));
        }
        if let Some(ns) = &self.normals {
            if ns.len() != n {
                return Err(format!("{} normals for {n} vertices", ns.len()));
            }
        }
        if let Some(uvs) = &self.uvs {
            if uvs.len() != n {
                return Err(format!(
                    "{} texture coordinates for {n} vertices",
                    uvs.len()
                ));
            }
            if let Some(i) = uvs.iter().position(|t| !t.is_finite()) {
                return Err(format!(
                    "vertex {i} has non-finite texture coordinates {:?}",
                    uvs[i]
                ));
            }
        }
        for (t, tri) in self.indices.iter().enumerate() {
            if let Some(&i) = tri.iter().find(|&&i| i as usize >= n) {
                return Err(format!(
                    "triangle {t} refers to vertex {i}, but there are only {n} vertices"
                ));
            }
        }
        Ok(())
    }

    /// Smooth vertex normals from the (world-space) winding, each face weighted by its angle
    /// at the vertex (Thürmer & Wüthrich), which is what Mitsuba computes for meshes without
    /// normals. A vertex touching only degenerate faces gets +z.
    pub fn compute_vertex_normals(&mut self) {
        self.normals = Some(self.angle_weighted_normals());
    }

    fn angle_weighted_normals(&self) -> Vec<Vec3> {
        let mut acc = vec![Vec3::ZERO; self.positions.len()];
        for tri in &self.indices {
            let p = tri.map(|i| self.positions[i as usize]);
            let n = (p[1] - p[0]).cross(p[2] - p[0]);
            if n.length_squared() < MIN_NORMAL_LENGTH_SQ || !n.is_finite() {
                continue;
            }
            let n = n.normalize();
            for k in 0..3 {
                let e1 = (p[(k + 1) % 3] - p[k]).normalize_or_zero();
                let e2 = (p[(k + 2) % 3] - p[k]).normalize_or_zero();
                let angle = e1.dot(e2).clamp(-1.0, 1.0).acos();
                acc[tri[k] as usize] += n * angle;
            }
        }
        acc.into_iter()
            .map(|n| {
                let n = n.normalize_or_zero();
                if n == Vec3::ZERO {
                    Vec3::Z
                } else {
                    n
                }
            })
            .collect()
    }

    /// Replaces zero-length or non-finite shading normals (which files do contain) by the
    /// angle-weighted face normal at that vertex, and normalises the rest.
    pub fn repair_normals(&mut self) {
        let Some(ns) = &self.normals else { return };
        let bad = |n: &Vec3| !n.is_finite() || n.length_squared() < MIN_NORMAL_LENGTH_SQ;
        if !ns.iter().any(bad) {
            if let Some(ns) = &mut self.normals {
                for n in ns.iter_mut() {
                    *n = n.normalize();
                }
            }
            return;
        }
        let fallback = self.angle_weighted_normals();
        if let Some(ns) = &mut self.normals {
            for (n, f) in ns.iter_mut().zip(fallback) {
                *n = if bad(n) { f } else { n.normalize() };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> TriangleMesh {
        TriangleMesh {
            positions: vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
            ],
            indices: vec![[0, 1, 2], [0, 2, 3]],
            ..Default::default()
        }
    }

    /// ∂p/∂u follows the UVs (u along x here, then swapped to run along y), and is absent
    /// without UVs or where they collapse.
    #[test]
    fn dp_du_follows_the_uvs() {
        let mut m = quad();
        assert!(m.dp_du(0).is_none());
        let uv = |u: f32, v: f32| Vec2::new(u, v);
        m.uvs = Some(vec![uv(0.0, 0.0), uv(2.0, 0.0), uv(2.0, 1.0), uv(0.0, 1.0)]);
        for t in 0..2 {
            let d = m.dp_du(t).unwrap();
            assert!((d - Vec3::new(0.5, 0.0, 0.0)).length() < 1e-6, "{d}");
        }
        m.uvs = Some(vec![uv(0.0, 0.0), uv(0.0, 1.0), uv(1.0, 1.0), uv(1.0, 0.0)]);
        assert!((m.dp_du(0).unwrap() - Vec3::Y).length() < 1e-6);
        m.uvs = Some(vec![uv(0.5, 0.5); 4]);
        assert!(m.dp_du(0).is_none());
    }

    #[test]
    fn computed_normals_follow_winding() {
        let mut m = quad();
        m.compute_vertex_normals();
        for n in m.normals.as_ref().unwrap() {
            assert!((*n - Vec3::Z).length() < 1e-6, "{n:?}");
        }
        m.indices = vec![[0, 2, 1], [0, 3, 2]];
        m.compute_vertex_normals();
        assert!((m.normals.as_ref().unwrap()[0] + Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn angle_weighting_on_a_corner() {
        // Two faces of a cube corner at vertex 0: one with a 90° angle, one with 45°.
        let mut m = TriangleMesh {
            positions: vec![
                Vec3::ZERO,
                Vec3::X,
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 1.0),
            ],
            indices: vec![[0, 1, 2], [0, 2, 3]],
            ..Default::default()
        };
        m.compute_vertex_normals();
        let n0 = m.normals.as_ref().unwrap()[0];
        let expect = (Vec3::Z * std::f32::consts::FRAC_PI_2
            + Vec3::X * std::f32::consts::FRAC_PI_4)
            .normalize();
        assert!((n0 - expect).length() < 1e-5, "{n0:?} vs {expect:?}");
    }

    #[test]
    fn repair_replaces_zero_and_nan_normals_only() {
        let mut m = quad();
        m.normals = Some(vec![
            Vec3::ZERO,
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::NAN,
            Vec3::new(0.0, 3.0, 0.0),
        ]);
        m.repair_normals();
        let ns = m.normals.as_ref().unwrap();
        assert_eq!(ns[0], Vec3::Z);
        assert_eq!(ns[1], Vec3::Z);
        assert_eq!(ns[2], Vec3::Z);
        assert_eq!(ns[3], Vec3::Y);
    }

    #[test]
    fn degenerate_only_vertex_gets_a_unit_normal() {
        let mut m = TriangleMesh {
            positions: vec![Vec3::ZERO, Vec3::ZERO, Vec3::ZERO],
            indices: vec![[0, 1, 2]],
            ..Default::default()
        };
        m.compute_vertex_normals();
        assert!(m
            .normals
            .as_ref()
            .unwrap()
            .iter()
            .all(|n| (n.length() - 1.0).abs() < 1e-6));
    }

    #[test]
    fn validate_reports_problems() {
        let mut m = quad();
        assert!(m.validate().is_ok());
        m.indices.push([0, 1, 4]);
        assert!(m.validate().unwrap_err().contains("vertex 4"));
        let mut m = quad();
        m.positions[2].y = f32::INFINITY;
        assert!(m.validate().unwrap_err().contains("non-finite"));
    }

    #[test]
    fn shading_normal_honours_flip() {
        let mut m = quad();
        m.compute_vertex_normals();
        assert!((m.shading_normal(0, 0.3, 0.3) - Vec3::Z).length() < 1e-6);
        m.flip_normals = true;
        assert!((m.shading_normal(0, 0.3, 0.3) + Vec3::Z).length() < 1e-6);
        assert!((m.face_normal(0).normalize() + Vec3::Z).length() < 1e-6);
        m.normals = None;
        assert!((m.shading_normal(1, 0.3, 0.3) + Vec3::Z).length() < 1e-6);
    }
}

/// Uniform points on a mesh's surface: triangles chosen ∝ area, then a point in the triangle.
#[derive(Clone, Debug)]
pub struct AreaSampler {
    triangles: crate::math::distribution::Distribution1D,
}

/// A point sampled on a mesh: its triangle, barycentrics (b1, b2) and position.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint {
    pub triangle: usize,
    pub b1: f32,
    pub b2: f32,
    pub position: Vec3,
}

impl AreaSampler {
    /// `None` for a mesh without area.
    pub fn new(mesh: &TriangleMesh) -> Option<Self> {
        let areas: Vec<f64> = (0..mesh.triangle_count())
            .map(|t| mesh.area(t) as f64)
            .collect();
        crate::math::distribution::Distribution1D::new(&areas)
            .map(|triangles| AreaSampler { triangles })
    }

    pub fn total_area(&self) -> f64 {
        self.triangles.total()
    }

    /// `ux` picks the triangle (and, remapped, one barycentric axis), `uy` the other, so
    /// stratified inputs give stratified points.
    pub fn sample(&self, mesh: &TriangleMesh, ux: f64, uy: f32) -> SurfacePoint {
        let (t, ux) = self.triangles.sample(ux);
        let (b1, b2) = crate::math::sampling::square_to_triangle(Vec2::new(ux as f32, uy));
        let [p0, p1, p2] = mesh.vertices(t);
        SurfacePoint {
            triangle: t,
            b1,
            b2,
            position: p0 * (1.0 - b1 - b2) + p1 * b1 + p2 * b2,
        }
    }
}
