//! The Preetham sky model: A. J. Preetham, P. Shirley, B. Smits, "A practical analytic model for
//! daylight", SIGGRAPH 1999. Sky luminance Y and chromaticity x, y each follow Perez's
//! all-weather formula
//!
//! ```text
//! F(θ, γ) = (1 + A e^(B / cos θ)) (1 + C e^(D γ) + E cos² γ),   Y(θ, γ) = Y_z F(θ, γ) / F(0, θ_s)
//! ```
//!
//! (θ view zenith angle, γ angle to the sun, θ_s sun zenith angle), with coefficients linear in
//! turbidity T and zenith values from the paper's appendix. The sun's spectral radiance is the
//! extraterrestrial sun attenuated along the air mass by Rayleigh and aerosol (Ångström)
//! scattering, the paper's appendix 2, with two simplifications: the extraterrestrial spectrum is
//! a 5772 K black body (the Sun's effective temperature; it reproduces the solar constant,
//! 1361 W/m²), and the ozone, water-vapour and mixed-gas absorption bands are left out.

use crate::color::Rgb;
use crate::scene_description::spectrum::{self, SpectrumUse};

/// ∫ ȳ(λ) dλ in nm (CIE 1931): an RGB emitter's luminance is ∫ L(λ) ȳ(λ) dλ divided by it, as
/// in [`spectrum::spectrum_list_to_srgb`] and Mitsuba's RGB variants.
const CIE_Y_INTEGRAL: f64 = 106.856_895;
/// lm/W at 555 nm: photometric → radiometric.
const LUMINOUS_EFFICACY: f64 = 683.0;

/// Perez coefficients A..E for one of Y, x, y.
type Perez = [f64; 5];

fn perez(c: &Perez, cos_theta: f64, gamma: f64) -> f64 {
    let [a, b, cc, d, e] = *c;
    let cos_gamma = gamma.cos();
    (1.0 + a * (b / cos_theta.max(1e-4)).exp())
        * (1.0 + cc * (d * gamma).exp() + e * cos_gamma * cos_gamma)
}

/// Zenith luminance in kcd/m² (Preetham's appendix, eq. A.2).
pub fn zenith_luminance(turbidity: f64, sun_zenith: f64) -> f64 {
    let chi = (4.0 / 9.0 - turbidity / 120.0) * (std::f64::consts::PI - 2.0 * sun_zenith);
    (4.0453 * turbidity - 4.9710) * chi.tan() - 0.2155 * turbidity + 2.4192
}

/// Zenith chromaticity (x, y) (eq. A.3): [T² T 1] · M · [θ_s³ θ_s² θ_s 1]ᵀ.
pub fn zenith_chromaticity(turbidity: f64, sun_zenith: f64) -> (f64, f64) {
    const MX: [[f64; 4]; 3] = [
        [0.00166, -0.00375, 0.00209, 0.0],
        [-0.02903, 0.06377, -0.03202, 0.00394],
        [0.11693, -0.21196, 0.06052, 0.25886],
    ];
    const MY: [[f64; 4]; 3] = [
        [0.00275, -0.00610, 0.00317, 0.0],
        [-0.04214, 0.08970, -0.04153, 0.00516],
        [0.15346, -0.26756, 0.06670, 0.26688],
    ];
    let t = [turbidity * turbidity, turbidity, 1.0];
    let s = sun_zenith;
    let th = [s * s * s, s * s, s, 1.0];
    let eval = |m: &[[f64; 4]; 3]| -> f64 {
        (0..3)
            .map(|i| t[i] * (0..4).map(|j| m[i][j] * th[j]).sum::<f64>())
            .sum()
    };
    (eval(&MX), eval(&MY))
}

/// The sky for one turbidity and sun position, in the sky's own frame (+Z up).
#[derive(Clone, Debug)]
pub struct PreethamSky {
    /// Perez coefficients for Y, x, y.
    coeffs: [Perez; 3],
    /// Zenith Y (kcd/m²), x, y divided by F(0, θ_s).
    zenith_over_f0: [f64; 3],
}

impl PreethamSky {
    /// `turbidity` should lie in the model's fitted range, about [2, 10].
    pub fn new(turbidity: f64, sun_zenith: f64) -> Self {
        let t = turbidity;
        let coeffs = [
            [
                0.1787 * t - 1.4630,
                -0.3554 * t + 0.4275,
                -0.0227 * t + 5.3251,
                0.1206 * t - 2.5771,
                -0.0670 * t + 0.3703,
            ],
            [
                -0.0193 * t - 0.2592,
                -0.0665 * t + 0.0008,
                -0.0004 * t + 0.2125,
                -0.0641 * t - 0.8989,
                -0.0033 * t + 0.0452,
            ],
            [
                -0.0167 * t - 0.2608,
                -0.0950 * t + 0.0092,
                -0.0079 * t + 0.2102,
                -0.0441 * t - 1.6537,
                -0.0109 * t + 0.0529,
            ],
        ];
        let (xz, yz) = zenith_chromaticity(t, sun_zenith);
        let zenith = [zenith_luminance(t, sun_zenith), xz, yz];
        let mut zenith_over_f0 = [0.0; 3];
        for k in 0..3 {
            zenith_over_f0[k] = zenith[k] / perez(&coeffs[k], 1.0, sun_zenith);
        }
        PreethamSky {
            coeffs,
            zenith_over_f0,
        }
    }

    /// Luminance (kcd/m²) and chromaticity x, y of the sky at view zenith cosine `cos_theta`
    /// (≥ 0) and angle `gamma` from the sun.
    pub fn y_xy(&self, cos_theta: f64, gamma: f64) -> [f64; 3] {
        std::array::from_fn(|k| self.zenith_over_f0[k] * perez(&self.coeffs[k], cos_theta, gamma))
    }

    /// Linear sRGB radiance in the project's emission units (see [`CIE_Y_INTEGRAL`]).
    pub fn radiance(&self, cos_theta: f64, gamma: f64) -> Rgb {
        let [lum_kcd, x, y] = self.y_xy(cos_theta, gamma);
        if !(y > 0.0) || !(lum_kcd > 0.0) {
            return Rgb::splat(0.0);
        }
        let big_y = lum_kcd * 1000.0 / (LUMINOUS_EFFICACY * CIE_Y_INTEGRAL);
        let xyz = [x / y * big_y, big_y, (1.0 - x - y) / y * big_y];
        let [r, g, b] = spectrum::xyz_to_srgb(xyz);
        Rgb::new(r.max(0.0) as f32, g.max(0.0) as f32, b.max(0.0) as f32)
    }
}

/// The Sun's effective temperature (IAU 2015 nominal value).
const SUN_TEMPERATURE_K: f64 = 5772.0;

/// Relative optical air mass at sun zenith angle `sun_zenith` (Kasten's formula, as in the paper).
pub fn air_mass(sun_zenith: f64) -> f64 {
    let deg = sun_zenith.to_degrees();
    1.0 / (sun_zenith.cos() + 0.15 * (93.885 - deg).max(1e-3).powf(-1.253))
}

/// Spectral radiance of the sun's disk (W m⁻² sr⁻¹ nm⁻¹) at `wavelength_nm` after the atmosphere.
pub fn sun_spectral_radiance(wavelength_nm: f64, turbidity: f64, sun_zenith: f64) -> f64 {
    let m = air_mass(sun_zenith);
    let l_um = wavelength_nm * 1e-3;
    let rayleigh = (-0.008735 * l_um.powf(-4.08) * m).exp();
    // Ångström's turbidity formula with α = 1.3 and β from the paper's fit to T.
    let beta = 0.04608 * turbidity - 0.04586;
    let aerosol = (-beta * l_um.powf(-1.3) * m).exp();
    spectrum::blackbody(wavelength_nm, SUN_TEMPERATURE_K) * rayleigh * aerosol
}

/// [`sun_spectral_radiance`] over 360–830 nm, converted to linear sRGB like any emission
/// spectrum in a scene.
pub fn sun_radiance(turbidity: f64, sun_zenith: f64) -> Rgb {
    let wl: Vec<f64> = (0..=94).map(|i| 360.0 + 5.0 * i as f64).collect();
    let v: Vec<f64> = wl
        .iter()
        .map(|&w| sun_spectral_radiance(w, turbidity, sun_zenith))
        .collect();
    let c = spectrum::spectrum_list_to_srgb(&wl, &v, SpectrumUse::Emission);
    Rgb::new(c.rgb[0] as f32, c.rgb[1] as f32, c.rgb[2] as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. A.2 evaluated separately (Python) for T = 3, θ_s = 45°: χ = (4/9 − 1/40) π/2 =
    /// 0.658862, tan χ = 0.774283, Y_z = 7.1649 · 0.774283 − 0.6465 + 2.4192 = 7.32036 kcd/m².
    #[test]
    fn zenith_luminance_by_hand() {
        let y = zenith_luminance(3.0, 45f64.to_radians());
        assert!((y - 7.32036).abs() < 1e-4, "{y}");
    }

    /// The normalisation makes the sky at the zenith equal the zenith values.
    #[test]
    fn zenith_is_zenith_value() {
        let ts = 0.7;
        let sky = PreethamSky::new(4.0, ts);
        let [y, x, yy] = sky.y_xy(1.0, ts);
        let (xz, yz) = zenith_chromaticity(4.0, ts);
        assert!((y - zenith_luminance(4.0, ts)).abs() < 1e-9);
        assert!((x - xz).abs() < 1e-12 && (yy - yz).abs() < 1e-12);
        // A clear sky's zenith is bluish: x, y below the equal-energy white's 1/3.
        assert!(xz < 0.3 && yz < 0.33, "{xz} {yz}");
    }

    /// Clear sky: the circumsolar region is brighter than the zenith 30° from the sun (the
    /// scattering term 1 + C e^(Dγ) + E cos²γ alone gives ≈ 5.9 against ≈ 2.9 at T = 3).
    #[test]
    fn sky_shape() {
        let sky = PreethamSky::new(3.0, 30f64.to_radians());
        let near_sun = sky.y_xy(30f64.to_radians().cos(), 0.05)[0];
        let away = sky.y_xy(1.0, 30f64.to_radians())[0];
        assert!(near_sun > 2.0 * away, "{near_sun} vs {away}");
        let rgb = sky.radiance(1.0, 30f64.to_radians());
        assert!(rgb.b() > rgb.r(), "zenith should be blue: {rgb:?}");
    }

    /// Without atmosphere the black body gives the solar constant, 1361 W/m², over the Sun's
    /// disk at 1 AU (angular radius 959.6″ = 0.26656°), within 1%. (Mitsuba's default aperture,
    /// 0.5358°, is 0.5% wider, so our default sun is 1.1% brighter than the solar constant.)
    #[test]
    fn black_body_sun_gives_solar_constant() {
        let half = 0.26656f64.to_radians();
        let omega = std::f64::consts::TAU * (1.0 - half.cos());
        let total: f64 = (100..100_000)
            .map(|i| spectrum::blackbody(i as f64, SUN_TEMPERATURE_K))
            .sum();
        let e = total * omega;
        assert!((e - 1361.0).abs() < 14.0, "{e}");
    }

    /// The atmosphere reddens and dims the sun as it sets.
    #[test]
    fn sun_reddens_towards_horizon() {
        let high = sun_radiance(3.0, 20f64.to_radians());
        let low = sun_radiance(3.0, 85f64.to_radians());
        assert!(low.luminance() < 0.5 * high.luminance());
        assert!(low.r() / low.b() > high.r() / high.b());
    }
}
