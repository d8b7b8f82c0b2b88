use crate::error::Result;
use crate::math::{sampling, Ray, Transform, Vec2, Vec3};
use crate::scene_description::Plugin;

/// How film positions become rays in the camera's local frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Projection {
    /// Rays from the origin (or the lens) through the image plane (`perspective`, `thinlens`).
    Perspective,
    /// Parallel rays along +z from the sensor plane z = `near_clip` (`orthographic`).
    Orthographic,
}

/// A pinhole, thin-lens or orthographic camera looking down local +z, with local +x to the
/// image's left and +y up (Mitsuba's convention, so `lookat` and `to_world` matrices mean the
/// same thing).
#[derive(Clone, Debug)]
pub struct Camera {
    pub projection: Projection,
    pub to_world: Transform,
    /// `to_world` at each time instant for an animated sensor; empty when it does not move.
    pub motion: Vec<Transform>,
    /// Perspective: tan(fov/2) along x and y. Orthographic: the sensor plane's half extent in
    /// local units, (1, 1 / aspect) as in Mitsuba (`to_world`'s scale sizes it).
    pub tan_half: Vec2,
    pub width: usize,
    pub height: usize,
    pub near_clip: f32,
    pub far_clip: f32,
    /// 0 for a pinhole.
    pub aperture_radius: f32,
    pub focus_distance: f32,
}

/// Mitsuba's `fov`/`fov_axis`/`focal_length` rules, reduced to the horizontal field of view.
pub fn fov_x_degrees(p: &Plugin, aspect: f32) -> Result<f32> {
    let (fov, axis) = if let Some(fov) = p.float_opt("fov")? {
        (fov, p.string_opt("fov_axis")?.unwrap_or("x").to_string())
    } else {
        // `focal_length` is 35 mm-equivalent and refers to the film diagonal (36 × 24 mm).
        let f = p.string_opt("focal_length")?.unwrap_or("50mm");
        let mm: f32 = f.trim_end_matches("mm").trim().parse().map_err(|_| {
            p.error(format!(
                "focal_length \"{f}\" is not a length like \"50mm\""
            ))
        })?;
        if !(mm > 0.0) {
            return Err(p.error("focal_length must be positive"));
        }
        let diag = (36.0f32 * 36.0 + 24.0 * 24.0).sqrt();
        (
            2.0 * (diag / (2.0 * mm)).atan().to_degrees(),
            "diagonal".to_string(),
        )
    };
    if !(fov > 0.0 && fov < 180.0) {
        return Err(p.error(format!("fov must be in (0, 180) degrees, got {fov}")));
    }
    let t = (0.5 * fov.to_radians()).tan();
    let tan_x = match axis.as_str() {
        "x" => t,
        "y" => t * aspect,
        "diagonal" => t / (1.0 + 1.0 / (aspect * aspect)).sqrt(),
        "smaller" => {
            if aspect > 1.0 {
                t * aspect
            } else {
                t
            }
        }
        "larger" => {
            if aspect > 1.0 {
                t
            } else {
                t * aspect
            }
        }
        other => {
            return Err(p.error(format!(
                "unknown fov_axis \"{other}\" (x, y, diagonal, smaller, larger)"
            )))
        }
    };
    Ok(2.0 * tan_x.atan().to_degrees())
}

pub(super) fn from_plugin(p: &Plugin, width: usize, height: usize) -> Result<Camera> {
    let aspect = width as f32 / height as f32;
    let fov_x = fov_x_degrees(p, aspect)?;
    let tan_x = (0.5 * fov_x.to_radians()).tan();
    let near_clip = p.float("near_clip", 0.01)?;
    let far_clip = p.float("far_clip", 10000.0)?;
    if !(near_clip > 0.0 && far_clip > near_clip) {
        return Err(p.error(format!(
            "need 0 < near_clip < far_clip, got {near_clip} and {far_clip}"
        )));
    }
    for unsupported in ["principal_point_offset_x", "principal_point_offset_y"] {
        if p.float(unsupported, 0.0)? != 0.0 {
            return Err(p.error(format!("{unsupported} is not supported")));
        }
    }
    // Mitsuba's perspective sensor accepts (and ignores) a focus distance.
    p.prop("focus_distance");
    Ok(Camera {
        projection: Projection::Perspective,
        to_world: p.transform("to_world")?,
        motion: Vec::new(),
        tan_half: Vec2::new(tan_x, tan_x / aspect),
        width,
        height,
        near_clip,
        far_clip,
        aperture_radius: 0.0,
        focus_distance: 1.0,
    })
}

impl Camera {
    /// The eye ray through continuous film position `pos` (pixels, top-left origin) and lens
    /// sample `lens` in [0,1)². Returns the world ray (unit direction) and its far limit.
    pub fn generate_ray(&self, pos: Vec2, lens: Vec2) -> (Ray, f32) {
        self.ray_from(&self.to_world, pos, lens)
    }

    /// [`Camera::generate_ray`] at time instant `time` (a moving sensor's pose then).
    pub fn generate_ray_at(&self, pos: Vec2, lens: Vec2, time: u32) -> (Ray, f32) {
        match self.motion.get(time as usize) {
            Some(to_world) => self.ray_from(to_world, pos, lens),
            None => self.generate_ray(pos, lens),
        }
    }

    fn ray_from(&self, to_world: &Transform, pos: Vec2, lens: Vec2) -> (Ray, f32) {
        let u = pos.x / self.width as f32;
        let v = pos.y / self.height as f32;
        if self.projection == Projection::Orthographic {
            return self.orthographic_ray(to_world, u, v);
        }
        let d_local = Vec3::new(
            (1.0 - 2.0 * u) * self.tan_half.x,
            (1.0 - 2.0 * v) * self.tan_half.y,
            1.0,
        );
        let (o_local, d_local) = if self.aperture_radius > 0.0 {
            let l = sampling::square_to_disk(lens) * self.aperture_radius;
            let o = Vec3::new(l.x, l.y, 0.0);
            let focus = d_local * self.focus_distance;
            (o, focus - o)
        } else {
            (Vec3::ZERO, d_local)
        };
        let inv_len = 1.0 / d_local.length();
        let cos_z = d_local.z * inv_len;
        // Clip planes are distances along the optical axis, as in Mitsuba.
        let t_near = self.near_clip / cos_z;
        let t_far = self.far_clip / cos_z;
        let o = to_world.point(o_local);
        let d = to_world.vector(d_local * inv_len);
        let scale = d.length();
        let d = d / scale;
        (
            Ray::new(o + d * (t_near * scale), d),
            (t_far - t_near) * scale,
        )
    }
}

impl Camera {
    /// Mitsuba's `orthographic`: the ray starts on the near plane and, as there, its length
    /// is `far_clip − near_clip` in world units whatever `to_world`'s scale.
    fn orthographic_ray(&self, to_world: &Transform, u: f32, v: f32) -> (Ray, f32) {
        let o_local = Vec3::new(
            (1.0 - 2.0 * u) * self.tan_half.x,
            (1.0 - 2.0 * v) * self.tan_half.y,
            self.near_clip,
        );
        let d = to_world.vector(Vec3::Z).normalize_or_zero();
        (
            Ray::new(to_world.point(o_local), d),
            self.far_clip - self.near_clip,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_description::Value;

    fn sensor(props: &[(&str, Value)]) -> Plugin {
        crate::test_util::plugin("sensor", "perspective", props.to_vec())
    }

    #[test]
    fn image_left_is_local_plus_x_and_top_is_plus_y() {
        let cam = from_plugin(&sensor(&[("fov", Value::Float(90.0))]), 100, 50).unwrap();
        let (r, _) = cam.generate_ray(Vec2::new(0.0, 25.0), Vec2::ZERO);
        assert!(r.d.x > 0.6 && r.d.y.abs() < 1e-6);
        let (r, _) = cam.generate_ray(Vec2::new(50.0, 0.0), Vec2::ZERO);
        assert!(r.d.y > 0.0 && r.d.x.abs() < 1e-6);
        // fov 90 along x: the left edge is at 45 degrees.
        let (r, _) = cam.generate_ray(Vec2::new(0.0, 25.0), Vec2::ZERO);
        assert!((r.d.x - r.d.z).abs() < 1e-5);
    }

    #[test]
    fn fov_axis_y_and_diagonal() {
        let p = sensor(&[
            ("fov", Value::Float(60.0)),
            ("fov_axis", Value::String("y".into())),
        ]);
        let fx = fov_x_degrees(&p, 2.0).unwrap();
        let expect = 2.0 * ((30f32).to_radians().tan() * 2.0).atan().to_degrees();
        assert!((fx - expect).abs() < 1e-4);
        let p = sensor(&[
            ("fov", Value::Float(60.0)),
            ("fov_axis", Value::String("sideways".into())),
        ]);
        assert!(fov_x_degrees(&p, 2.0)
            .unwrap_err()
            .to_string()
            .contains("fov_axis"));
    }
}
