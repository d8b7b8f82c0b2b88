//! A keyframed transform, as Mitsuba 0.6's `AnimatedTransform`: each key is split into a
//! translation, a rotation (quaternion) and a stretch, which are interpolated separately
//! (linearly, by slerp, linearly), so that a wheel turning 90° between two keys keeps its size
//! halfway (interpolating the matrices would shrink it by cos 45°). Times outside the keys are
//! clamped to the first or last key.
//!
//! The split is the polar decomposition M₃ = R·S (R a rotation, S symmetric). Mitsuba 0.6 keeps
//! only S's diagonal; we keep the whole S, which is the same for keys without shear and
//! reproduces sheared keys exactly instead of dropping the shear.

use glam::{DMat3, DMat4, DQuat, DVec3};

use super::Transform;

/// One key, decomposed.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Key {
    time: f64,
    translation: DVec3,
    rotation: DQuat,
    stretch: DMat3,
}

/// A transform that changes over time; at least one key, times strictly increasing.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimatedTransform {
    keys: Vec<Key>,
}

impl AnimatedTransform {
    /// From (time, transform) keys; `Err` with a reason when they are empty, not strictly
    /// increasing in time, non-finite or singular.
    pub fn new(keys: &[(f64, Transform)]) -> Result<Self, String> {
        if keys.is_empty() {
            return Err("an animation needs at least one keyframe".into());
        }
        let mut out = Vec::with_capacity(keys.len());
        for (i, (time, t)) in keys.iter().enumerate() {
            if !time.is_finite() {
                return Err(format!("keyframe {i}: time is not finite"));
            }
            if let Some(prev) = out.last().map(|k: &Key| k.time) {
                if !(*time > prev) {
                    return Err(format!(
                        "keyframe times must increase: {time} follows {prev}"
                    ));
                }
            }
            let m = t.m.as_dmat4();
            let (rotation, stretch) = polar(DMat3::from_mat4(m))
                .filter(|(r, s)| r.is_finite() && s.is_finite() && m.w_axis.is_finite())
                .ok_or_else(|| format!("keyframe {i} (time {time}) is singular"))?;
            out.push(Key {
                time: *time,
                translation: m.w_axis.truncate(),
                rotation,
                stretch,
            });
        }
        Ok(AnimatedTransform { keys: out })
    }

    /// The transform at `time` (clamped to the key range).
    pub fn eval(&self, time: f64) -> Transform {
        let first = &self.keys[0];
        let last = &self.keys[self.keys.len() - 1];
        let key = if !(time > first.time) {
            *first
        } else if time >= last.time {
            *last
        } else {
            // First key after `time`; the one before it exists since time > first.time.
            let j = self.keys.partition_point(|k| k.time <= time);
            let (a, b) = (&self.keys[j - 1], &self.keys[j]);
            let s = (time - a.time) / (b.time - a.time);
            Key {
                time,
                translation: a.translation.lerp(b.translation, s),
                rotation: slerp(a.rotation, b.rotation, s),
                stretch: a.stretch * (1.0 - s) + b.stretch * s,
            }
        };
        let m3 = DMat3::from_quat(key.rotation) * key.stretch;
        let mut m = DMat4::from_mat3(m3);
        m.w_axis = key.translation.extend(1.0);
        Transform::new(m.as_mat4())
    }

    /// Times of the first and last keys.
    pub fn time_range(&self) -> (f64, f64) {
        (self.keys[0].time, self.keys[self.keys.len() - 1].time)
    }

    /// True when every key is the same transform (nothing moves).
    pub fn is_constant(&self) -> bool {
        let k0 = &self.keys[0];
        self.keys.iter().all(|k| {
            k.translation == k0.translation
                && k.stretch == k0.stretch
                && (k.rotation == k0.rotation || k.rotation == -k0.rotation)
        })
    }
}

/// Slerp along the shorter arc (q and −q are the same rotation).
fn slerp(a: DQuat, b: DQuat, s: f64) -> DQuat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    a.slerp(b, s).normalize()
}

/// Polar decomposition A = R·S with R a proper rotation and S symmetric, by Higham's
/// averaging iteration R ← (R + R⁻ᵀ)/2. A mirroring A (det < 0) gives R = −(orthogonal part)
/// and S = −(stretch), as Mitsuba does, so that R stays a rotation. `None` for singular A.
fn polar(a: DMat3) -> Option<(DQuat, DMat3)> {
    let det = a.determinant();
    if !(det.abs() > 1e-300) || !det.is_finite() {
        return None;
    }
    let mut r = a;
    for _ in 0..100 {
        let next = (r + r.inverse().transpose()) * 0.5;
        let diff = (next - r)
            .to_cols_array()
            .iter()
            .map(|x| x.abs())
            .fold(0.0, f64::max);
        r = next;
        if diff < 1e-14 {
            break;
        }
    }
    if r.determinant() < 0.0 {
        r = -r;
    }
    let s = r.transpose() * a;
    // Symmetrise away rounding.
    let s = (s + s.transpose()) * 0.5;
    Some((DQuat::from_mat3(&r).normalize(), s))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Mat4, Vec3};

    fn t(m: DMat4) -> Transform {
        Transform::new(m.as_mat4())
    }

    fn close(a: &Transform, b: &Transform) -> bool {
        a.m.abs_diff_eq(b.m, 1e-5)
    }

    #[test]
    fn keys_are_reproduced_and_times_clamped() {
        let k0 = t(DMat4::from_scale_rotation_translation(
            DVec3::new(1.0, 2.0, 3.0),
            DQuat::from_rotation_y(0.3),
            DVec3::new(1.0, -2.0, 0.5),
        ));
        // A sheared key too: kept exactly (Mitsuba 0.6 would drop the shear).
        let shear = DMat4::from_cols_array(&[
            1.0, 0.0, 0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 2.0, 0.0, 0.0, 1.0,
        ]);
        let k1 = t(shear);
        let a = AnimatedTransform::new(&[(0.0, k0), (1.0, k1)]).unwrap();
        assert!(close(&a.eval(0.0), &k0));
        assert!(close(&a.eval(1.0), &k1));
        assert!(close(&a.eval(-5.0), &k0));
        assert!(close(&a.eval(7.0), &k1));
        assert_eq!(a.time_range(), (0.0, 1.0));
    }

    #[test]
    fn a_quarter_turn_does_not_shrink() {
        let a = AnimatedTransform::new(&[
            (0.0, Transform::IDENTITY),
            (1.0, t(DMat4::from_rotation_z(90f64.to_radians()))),
        ])
        .unwrap();
        let mid = a.eval(0.5);
        let p = mid.point(Vec3::X);
        // Halfway is a 45° rotation: unit length kept (a matrix lerp gives 0.707).
        assert!((p.length() - 1.0).abs() < 1e-6, "{p}");
        let h = std::f32::consts::FRAC_1_SQRT_2;
        assert!(p.abs_diff_eq(Vec3::new(h, h, 0.0), 1e-6), "{p}");
    }

    #[test]
    fn translation_and_scale_are_linear() {
        let a = AnimatedTransform::new(&[
            (1.0, t(DMat4::from_translation(DVec3::ZERO))),
            (2.0, t(DMat4::from_translation(DVec3::new(4.0, 0.0, 0.0)))),
            (
                4.0,
                t(DMat4::from_scale_rotation_translation(
                    DVec3::splat(3.0),
                    DQuat::IDENTITY,
                    DVec3::new(4.0, 0.0, 0.0),
                )),
            ),
        ])
        .unwrap();
        assert!(a
            .eval(1.25)
            .point(Vec3::ZERO)
            .abs_diff_eq(Vec3::new(1.0, 0.0, 0.0), 1e-6));
        // Halfway between the last two keys: scale 2.
        let m = a.eval(3.0);
        assert!(m
            .vector(Vec3::X)
            .abs_diff_eq(Vec3::new(2.0, 0.0, 0.0), 1e-5));
        assert!(!a.is_constant());
    }

    #[test]
    fn mirroring_keys_stay_mirrored() {
        let mirror = t(DMat4::from_scale(DVec3::new(-1.0, 1.0, 1.0)));
        let a = AnimatedTransform::new(&[(0.0, mirror), (1.0, mirror)]).unwrap();
        assert!(close(&a.eval(0.5), &mirror));
        assert!(a.eval(0.5).flips_handedness());
        assert!(a.is_constant());
    }

    #[test]
    fn bad_keys_are_rejected() {
        assert!(AnimatedTransform::new(&[]).is_err());
        let i = Transform::IDENTITY;
        assert!(AnimatedTransform::new(&[(1.0, i), (1.0, i)]).is_err());
        assert!(AnimatedTransform::new(&[(1.0, i), (0.5, i)]).is_err());
        assert!(AnimatedTransform::new(&[(f64::NAN, i)]).is_err());
        let flat = Transform::new(Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0)));
        assert!(AnimatedTransform::new(&[(0.0, flat)]).is_err());
        // Ill-conditioned: the iteration would overflow rather than converge.
        let wild = Transform::new(Mat4::from_scale(Vec3::new(1e30, 1e-30, 1.0)));
        if let Ok(a) = AnimatedTransform::new(&[(0.0, wild)]) {
            assert!(a.eval(0.0).m.is_finite());
        }
    }
}
