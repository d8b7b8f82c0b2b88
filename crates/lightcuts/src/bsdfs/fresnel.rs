//! Fresnel equations for dielectric and conducting interfaces, unpolarised, as Mitsuba 3's
//! `fresnel.h`, plus the mirror and refraction directions in the local frame.

use crate::color::Rgb;
use crate::math::Vec3;

/// The result of [`fresnel_dielectric`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FresnelDielectric {
    /// Reflectance (1 under total internal reflection).
    pub r: f32,
    /// Cosine of the refracted direction, signed: on the opposite side of the incident one.
    pub cos_theta_t: f32,
    /// Relative IOR across the interface in the direction of travel into the surface
    /// (`eta` from outside, `1/eta` from inside), and its reciprocal.
    pub eta_it: f32,
    pub eta_ti: f32,
}

/// Unpolarised Fresnel reflectance of a dielectric interface with relative IOR
/// `eta` = interior / exterior; `cos_theta_i` is signed (negative: arriving from inside).
pub fn fresnel_dielectric(cos_theta_i: f32, eta: f32) -> FresnelDielectric {
    let outside = cos_theta_i >= 0.0;
    let (eta_it, eta_ti) = if outside {
        (eta, 1.0 / eta)
    } else {
        (1.0 / eta, eta)
    };
    let cos_t_sqr = 1.0 - eta_ti * eta_ti * (1.0 - cos_theta_i * cos_theta_i);
    let cos_i = cos_theta_i.abs();
    let cos_t = cos_t_sqr.max(0.0).sqrt();
    let cos_theta_t = if outside { -cos_t } else { cos_t };
    let r = if cos_t_sqr <= 0.0 {
        1.0
    } else if eta == 1.0 {
        0.0
    } else if cos_i == 0.0 {
        1.0
    } else {
        let a_s = (cos_i - eta_it * cos_t) / (cos_i + eta_it * cos_t);
        let a_p = (cos_t - eta_it * cos_i) / (cos_t + eta_it * cos_i);
        0.5 * (a_s * a_s + a_p * a_p)
    };
    FresnelDielectric {
        r,
        cos_theta_t,
        eta_it,
        eta_ti,
    }
}

/// Unpolarised Fresnel reflectance of a conductor with complex IOR `eta + i k` (relative to
/// the outside), per channel; `cos_theta_i` ≥ 0.
pub fn fresnel_conductor(cos_theta_i: f32, eta: Rgb, k: Rgb) -> Rgb {
    let c = cos_theta_i.clamp(0.0, 1.0);
    Rgb(std::array::from_fn(|i| {
        fresnel_conductor_1(c, eta.0[i], k.0[i])
    }))
}

fn fresnel_conductor_1(cos_i: f32, eta: f32, k: f32) -> f32 {
    // Moeller, "Optics"; the form Mitsuba and pbrt use.
    let cos2 = cos_i * cos_i;
    let sin2 = 1.0 - cos2;
    let sin4 = sin2 * sin2;
    let t1 = eta * eta - k * k - sin2;
    let a2pb2 = (t1 * t1 + 4.0 * k * k * eta * eta).max(0.0).sqrt();
    let a = (0.5 * (a2pb2 + t1)).max(0.0).sqrt();
    let term1 = a2pb2 + cos2;
    let term2 = 2.0 * cos_i * a;
    let r_s = (term1 - term2) / (term1 + term2);
    let term3 = a2pb2 * cos2 + sin4;
    let term4 = term2 * sin2;
    let r_p = r_s * (term3 - term4) / (term3 + term4);
    let r = 0.5 * (r_s + r_p);
    if r.is_finite() {
        r
    } else {
        // 0/0 at grazing incidence on an index-matched, lossless "conductor".
        1.0
    }
}

/// Hemispherical average of the dielectric Fresnel reflectance weighted by cosine,
/// ∫ F(cos θ) 2 cos θ d(cos θ), from the same fits as Mitsuba (Egan and Hilgeman for
/// eta < 1, d'Eon and Irving otherwise).
pub fn fresnel_diffuse_reflectance(eta: f32) -> f32 {
    let inv = 1.0 / eta;
    if eta < 1.0 {
        // Egan and Hilgeman (1973).
        0.0636 * inv + eta * (eta * -1.4399 + 0.7099) + 0.6681
    } else {
        // d'Eon and Irving (2011), a polynomial in 1/eta.
        0.919317
            + inv
                * (-3.4793 + inv * (6.75335 + inv * (-7.80989 + inv * (4.98554 + inv * -1.36881))))
    }
}

/// Mirror direction about the local normal (z).
pub fn reflect(wi: Vec3) -> Vec3 {
    Vec3::new(-wi.x, -wi.y, wi.z)
}

/// Mirror direction about a microfacet normal `m`.
pub fn reflect_about(wi: Vec3, m: Vec3) -> Vec3 {
    m * (2.0 * wi.dot(m)) - wi
}

/// Refraction through the local interface, given [`FresnelDielectric::cos_theta_t`] and
/// `eta_ti`.
pub fn refract(wi: Vec3, cos_theta_t: f32, eta_ti: f32) -> Vec3 {
    Vec3::new(-eta_ti * wi.x, -eta_ti * wi.y, cos_theta_t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_incidence_matches_closed_form() {
        for n in [1.1f32, 1.333, 1.5046, 2.419] {
            let want = ((n - 1.0) / (n + 1.0)).powi(2);
            let f = fresnel_dielectric(1.0, n);
            assert!((f.r - want).abs() < 1e-6, "{n}: {} vs {want}", f.r);
            // From inside at normal incidence: the same reflectance.
            assert!((fresnel_dielectric(-1.0, n).r - want).abs() < 1e-6);
        }
        let (eta, k) = (Rgb::new(0.2, 0.9, 1.1), Rgb::new(3.9, 2.4, 2.1));
        let f = fresnel_conductor(1.0, eta, k);
        for i in 0..3 {
            let (n, k) = (eta.0[i], k.0[i]);
            let want = ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k);
            assert!((f.0[i] - want).abs() < 1e-5);
        }
    }

    #[test]
    fn conductor_with_zero_k_is_a_dielectric() {
        for c in [0.1f32, 0.4, 0.8, 1.0] {
            let d = fresnel_dielectric(c, 1.5).r;
            let m = fresnel_conductor(c, Rgb::splat(1.5), Rgb::ZERO).r();
            assert!((d - m).abs() < 1e-5, "{c}: {d} vs {m}");
        }
        // Mitsuba's "none" preset (eta 0, k 1) is a perfect mirror.
        for c in [0.0f32, 0.3, 1.0] {
            let r = fresnel_conductor(c, Rgb::ZERO, Rgb::ONE);
            assert!((r.r() - 1.0).abs() < 1e-6, "{c}: {r:?}");
        }
    }

    #[test]
    fn total_internal_reflection_and_refraction_direction() {
        let eta = 1.5;
        // Inside, beyond the critical angle (sin > 1/1.5).
        let wi = Vec3::new(0.9, 0.0, -(1.0f32 - 0.81).sqrt());
        assert_eq!(fresnel_dielectric(wi.z, eta).r, 1.0);
        // Snell's law on refraction from outside.
        let wi = Vec3::new(0.6, 0.0, 0.8);
        let f = fresnel_dielectric(wi.z, eta);
        let wt = refract(wi, f.cos_theta_t, f.eta_ti);
        assert!((wt.length() - 1.0).abs() < 1e-5);
        assert!(wt.z < 0.0);
        assert!((wt.x.abs() * eta - 0.6).abs() < 1e-5);
        assert!((fresnel_dielectric(0.7, 1.0).r).abs() < 1e-7);
    }

    #[test]
    fn diffuse_reflectance_fit_matches_quadrature() {
        for eta in [1.0f32 / 1.9, 1.0 / 1.49, 1.0 / 1.33, 1.33, 1.49, 1.9] {
            let n = 20_000;
            let mut sum = 0.0f64;
            for i in 0..n {
                let c = (i as f32 + 0.5) / n as f32;
                sum += (fresnel_dielectric(c, eta).r * 2.0 * c) as f64 / n as f64;
            }
            let fit = fresnel_diffuse_reflectance(eta);
            assert!((fit as f64 - sum).abs() < 0.01, "{eta}: {fit} vs {sum}");
        }
    }
}
