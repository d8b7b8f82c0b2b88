//! The matrices behind `<transform>`'s children, in double precision (composition happens in f64
//! and is rounded to the renderer's f32 once). Conventions are Mitsuba's: angles in degrees,
//! right-handed rotations, and `lookat` builds a camera-to-world matrix whose +z looks at the
//! target and whose +x is `up × forward` (the camera's left).

use glam::{DMat3, DMat4, DVec3, DVec4};

pub fn translate(v: DVec3) -> DMat4 {
    DMat4::from_translation(v)
}

pub fn scale(v: DVec3) -> DMat4 {
    DMat4::from_scale(v)
}

/// Rotation by `angle_deg` about `axis` (normalised here; `None` for a zero axis).
pub fn rotate(axis: DVec3, angle_deg: f64) -> Option<DMat4> {
    let a = axis.try_normalize()?;
    Some(DMat4::from_axis_angle(a, angle_deg.to_radians()))
}

/// A matrix written row by row, as in `<matrix value="m00 m01 m02 m03 m10 ...">`.
pub fn from_rows4(v: &[f64; 16]) -> DMat4 {
    DMat4::from_cols_array(v).transpose()
}

/// A 3×3 matrix written row by row, embedded in a 4×4 with no translation.
pub fn from_rows3(v: &[f64; 9]) -> DMat4 {
    DMat4::from_mat3(DMat3::from_cols_array(v).transpose())
}

/// Mitsuba's `look_at`: columns (left, up', forward, origin). A zero `up` picks any
/// perpendicular one; `None` when the result is degenerate (origin == target, or up parallel to
/// the view direction).
pub fn look_at(origin: DVec3, target: DVec3, up: DVec3) -> Option<DMat4> {
    let dir = (target - origin).try_normalize()?;
    let up = if up == DVec3::ZERO {
        dir.any_orthonormal_vector()
    } else {
        up
    };
    let left = up.cross(dir).try_normalize()?;
    let new_up = dir.cross(left);
    let m = DMat4::from_cols(
        left.extend(0.0),
        new_up.extend(0.0),
        dir.extend(0.0),
        DVec4::new(origin.x, origin.y, origin.z, 1.0),
    );
    m.is_finite().then_some(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DMat4, b: DMat4) -> bool {
        a.abs_diff_eq(b, 1e-9)
    }

    #[test]
    fn rows_are_rows() {
        let m = from_rows4(&[
            1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 0.0, 0.0, 0.0, 1.0,
        ]);
        // Translation column is the last entry of each row.
        assert_eq!(m.w_axis, DVec4::new(4.0, 8.0, 12.0, 1.0));
        assert_eq!(m.x_axis, DVec4::new(1.0, 5.0, 9.0, 0.0));
        let m3 = from_rows3(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
        assert_eq!(m3.x_axis, DVec4::new(1.0, 4.0, 7.0, 0.0));
        assert_eq!(m3.w_axis, DVec4::W);
    }

    #[test]
    fn rotation_is_right_handed_degrees() {
        let r = rotate(DVec3::new(0.0, 0.0, 2.0), 90.0).unwrap();
        let p = r.transform_point3(DVec3::X);
        assert!(p.abs_diff_eq(DVec3::Y, 1e-12), "{p}");
        assert!(rotate(DVec3::ZERO, 10.0).is_none());
    }

    #[test]
    fn lookat_convention() {
        let m = look_at(
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(1.0, 2.0, 10.0),
            DVec3::Y,
        )
        .unwrap();
        // Looking down +z with +y up: left is +x (up × forward = y × z = x).
        let expect = DMat4::from_cols(DVec4::X, DVec4::Y, DVec4::Z, DVec4::new(1.0, 2.0, 3.0, 1.0));
        assert!(close(m, expect), "{m}");
        // Looking down -z: x flips.
        let m = look_at(DVec3::ZERO, -DVec3::Z, DVec3::Y).unwrap();
        assert!(m.x_axis.abs_diff_eq(-DVec4::X, 1e-12));
        assert!(look_at(DVec3::ZERO, DVec3::ZERO, DVec3::Y).is_none());
        assert!(look_at(DVec3::ZERO, DVec3::Y, DVec3::Y).is_none());
    }
}
