use glam::{Mat4, Vec3};

/// An affine transform with its inverse kept beside it (normals need the inverse transpose).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    pub m: Mat4,
    pub inv: Mat4,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Transform {
    pub const IDENTITY: Transform = Transform {
        m: Mat4::IDENTITY,
        inv: Mat4::IDENTITY,
    };

    pub fn new(m: Mat4) -> Self {
        Transform {
            m,
            inv: m.inverse(),
        }
    }
    /// `self` first, then `next` (Mitsuba composes each later XML element on the left).
    pub fn then(&self, next: &Transform) -> Transform {
        Transform {
            m: next.m * self.m,
            inv: self.inv * next.inv,
        }
    }
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.m.project_point3(p)
    }
    pub fn vector(&self, v: Vec3) -> Vec3 {
        self.m.transform_vector3(v)
    }
    /// Transforms a normal by the inverse transpose; the result is not normalised.
    pub fn normal(&self, n: Vec3) -> Vec3 {
        self.inv.transpose().transform_vector3(n)
    }
    pub fn inverse(&self) -> Transform {
        Transform {
            m: self.inv,
            inv: self.m,
        }
    }
    /// True when the transform flips handedness (then face normals must be flipped too).
    pub fn flips_handedness(&self) -> bool {
        glam::Mat3::from_mat4(self.m).determinant() < 0.0
    }
}
