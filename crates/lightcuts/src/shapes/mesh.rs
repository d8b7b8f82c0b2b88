use crate::math::{Bounds3, Transform, Vec2, Vec3};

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
        let [a, b, c] = self.vertices(tri);
        let n = (b - a).cross(c - a);
        if self.flip_normals {
            -n
        } else {
            n
        }
    }

    pub fn area(&self, tri: usize) -> f32 {
        0.5 * self.face_normal(tri).length()
    }

    pub fn total_area(&self) -> f32 {
        (0..self.indices.len()).map(|i| self.area(i)).sum()
    }
}
