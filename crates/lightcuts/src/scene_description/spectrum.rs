//! Spectra → linear sRGB (Rec. 709), following what Mitsuba 3's RGB variants do when they read a
//! `<spectrum>` (its `spectrum_list_to_srgb`):
//!
//! * reflectance-like values (the default) are integrated against the CIE 1931 curves *times the
//!   D65 illuminant* normalised to unit luminance, so a flat spectrum `v` gives grey `v`; the
//!   result is clamped to [0, 1];
//! * unbounded values (`eta`, `k`, `int_ior`, `ext_ior`) use the same weighting but are only
//!   clamped below at 0;
//! * emission (a spectrum directly inside an `<emitter>`) is integrated against the CIE curves
//!   alone, normalised so a flat unit spectrum has unit luminance. Equal-energy white is not the
//!   sRGB white, so a flat emission spectrum comes out slightly purple, as in Mitsuba.

use crate::error::{Error, Result};
use std::path::Path;

/// How a spectrum is used, which decides its weighting and clamping (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpectrumUse {
    Reflectance,
    Unbounded,
    Emission,
}

impl SpectrumUse {
    /// The rule Mitsuba applies to a property `name` found directly inside an element `tag`.
    pub fn for_property(parent_tag: &str, name: &str) -> SpectrumUse {
        if parent_tag == "emitter" {
            SpectrumUse::Emission
        } else if matches!(name, "eta" | "k" | "int_ior" | "ext_ior") {
            SpectrumUse::Unbounded
        } else {
            SpectrumUse::Reflectance
        }
    }
}

pub const CIE_MIN: f64 = 360.0;
pub const CIE_MAX: f64 = 830.0;
const CIE_SAMPLES: usize = 95;

/// CIE 1931 2° colour matching functions, 360..=830 nm in 5 nm steps (CIE 15:2004 table).
#[rustfmt::skip]
const CIE_X: [f64; CIE_SAMPLES] = [
    0.0001299, 0.0002321, 0.0004149, 0.0007416, 0.001368, 0.002236, 0.004243, 0.00765,
    0.01431, 0.02319, 0.04351, 0.07763, 0.13438, 0.21477, 0.2839, 0.3285, 0.34828, 0.34806,
    0.3362, 0.3187, 0.2908, 0.2511, 0.19536, 0.1421, 0.09564, 0.05795001, 0.03201, 0.0147,
    0.0049, 0.0024, 0.0093, 0.0291, 0.06327, 0.1096, 0.1655, 0.2257499, 0.2904, 0.3597,
    0.4334499, 0.5120501, 0.5945, 0.6784, 0.7621, 0.8425, 0.9163, 0.9786, 1.0263, 1.0567,
    1.0622, 1.0456, 1.0026, 0.9384, 0.8544499, 0.7514, 0.6424, 0.5419, 0.4479, 0.3608,
    0.2835, 0.2187, 0.1649, 0.1212, 0.0874, 0.0636, 0.04677, 0.0329, 0.0227, 0.01584,
    0.01135916, 0.008110916, 0.005790346, 0.004109457, 0.002899327, 0.00204919, 0.001439971,
    0.0009999493, 0.0006900786, 0.0004760213, 0.0003323011, 0.0002348261, 0.0001661505,
    0.000117413, 0.00008307527, 0.00005870652, 0.00004150994, 0.00002935326, 0.00002067383,
    0.00001455977, 0.00001025398, 0.000007221456, 0.000005085868, 0.000003581652,
    0.000002522525, 0.000001776509, 0.000001251141,
];
#[rustfmt::skip]
const CIE_Y: [f64; CIE_SAMPLES] = [
    0.000003917, 0.000006965, 0.00001239, 0.00002202, 0.000039, 0.000064, 0.00012, 0.000217,
    0.000396, 0.00064, 0.00121, 0.00218, 0.004, 0.0073, 0.0116, 0.01684, 0.023, 0.0298, 0.038,
    0.048, 0.06, 0.0739, 0.09098, 0.1126, 0.13902, 0.1693, 0.20802, 0.2586, 0.323, 0.4073,
    0.503, 0.6082, 0.71, 0.7932, 0.862, 0.9148501, 0.954, 0.9803, 0.9949501, 1.0, 0.995,
    0.9786, 0.952, 0.9154, 0.87, 0.8163, 0.757, 0.6949, 0.631, 0.5668, 0.503, 0.4412, 0.381,
    0.321, 0.265, 0.217, 0.175, 0.1382, 0.107, 0.0816, 0.061, 0.04458, 0.032, 0.0232, 0.017,
    0.01192, 0.00821, 0.005723, 0.004102, 0.002929, 0.002091, 0.001484, 0.001047, 0.00074,
    0.00052, 0.0003611, 0.0002492, 0.0001719, 0.00012, 0.0000848, 0.00006, 0.0000424,
    0.00003, 0.0000212, 0.00001499, 0.0000106, 0.0000074657, 0.0000052578, 0.0000037029,
    0.0000026078, 0.0000018366, 0.0000012934, 0.00000091093, 0.00000064153, 0.00000045181,
];
#[rustfmt::skip]
const CIE_Z: [f64; CIE_SAMPLES] = [
    0.0006061, 0.001086, 0.001946, 0.003486, 0.006450001, 0.01054999, 0.02005001, 0.03621,
    0.06785001, 0.1102, 0.2074, 0.3713, 0.6456, 1.0390501, 1.3856, 1.62296, 1.74706, 1.7826,
    1.77211, 1.7441, 1.6692, 1.5281, 1.28764, 1.0419, 0.8129501, 0.6162, 0.46518, 0.3533,
    0.272, 0.2123, 0.1582, 0.1117, 0.07824999, 0.05725001, 0.04216, 0.02984, 0.0203, 0.0134,
    0.008749999, 0.005749999, 0.0039, 0.002749999, 0.0021, 0.0018, 0.001650001, 0.0014,
    0.0011, 0.001, 0.0008, 0.0006, 0.00034, 0.00024, 0.00019, 0.0001, 0.00004999999, 0.00003,
    0.00002, 0.00001, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.0, 0.0, 0.0, 0.0, 0.0,
];
/// CIE standard illuminant D65, relative spectral power, 360..=830 nm in 5 nm steps.
#[rustfmt::skip]
const D65: [f64; CIE_SAMPLES] = [
    46.6383, 49.3637, 52.0891, 51.0323, 49.9755, 52.3118, 54.6482, 68.7015, 82.7549, 87.1204,
    91.486, 92.4589, 93.4318, 90.057, 86.6823, 95.7736, 104.865, 110.936, 117.008, 117.41,
    117.812, 116.336, 114.861, 115.392, 115.923, 112.367, 108.811, 109.082, 109.354, 108.578,
    107.802, 106.296, 104.79, 106.239, 107.689, 106.047, 104.405, 104.225, 104.046, 102.023,
    100.0, 98.1671, 96.3342, 96.0611, 95.788, 92.2368, 88.6856, 89.3459, 90.0062, 89.8026,
    89.5991, 88.6489, 87.6987, 85.4936, 83.2886, 83.4939, 83.6992, 81.863, 80.0268, 80.1207,
    80.2146, 81.2462, 82.2778, 80.281, 78.2842, 74.0027, 69.7213, 70.6652, 71.6091, 72.979,
    74.349, 67.9765, 61.604, 65.7448, 69.8856, 72.4863, 75.087, 69.3398, 63.5927, 55.0054,
    46.4182, 56.6118, 66.8054, 65.0941, 63.3828, 63.8434, 64.304, 61.8779, 59.4519, 55.7054,
    51.959, 54.6998, 57.4406, 58.8765, 60.3125,
];

fn lerp_table(table: &[f64; CIE_SAMPLES], w: f64) -> f64 {
    if !(CIE_MIN..=CIE_MAX).contains(&w) {
        return 0.0;
    }
    let t = (w - CIE_MIN) / 5.0;
    let i0 = (t as usize).min(CIE_SAMPLES - 2);
    let f = t - i0 as f64;
    table[i0] * (1.0 - f) + table[i0 + 1] * f
}

/// CIE 1931 XYZ matching functions at `w` nanometres (0 outside 360..830).
pub fn cie1931_xyz(w: f64) -> [f64; 3] {
    [
        lerp_table(&CIE_X, w),
        lerp_table(&CIE_Y, w),
        lerp_table(&CIE_Z, w),
    ]
}

/// Mitsuba integrates with this many evenly spaced wavelengths over [360, 830].
const STEPS: usize = 1000;

fn wavelength(i: usize) -> f64 {
    CIE_MIN + (i as f64 / (STEPS - 1) as f64) * (CIE_MAX - CIE_MIN)
}

/// ∫ ȳ(λ) dλ and ∫ ȳ(λ) D65(λ) dλ with the same quadrature as the conversion, so that a flat
/// unit spectrum has luminance exactly 1 under either weighting.
fn normalisations() -> (f64, f64) {
    let dl = (CIE_MAX - CIE_MIN) / STEPS as f64;
    let (mut y, mut yd) = (0.0, 0.0);
    for i in 0..STEPS {
        let w = wavelength(i);
        let cy = lerp_table(&CIE_Y, w);
        y += cy * dl;
        yd += cy * lerp_table(&D65, w) * dl;
    }
    (y, yd)
}

/// XYZ → linear sRGB (Rec. 709 primaries, D65 white), the matrix Mitsuba uses.
pub fn xyz_to_srgb(xyz: [f64; 3]) -> [f64; 3] {
    let [x, y, z] = xyz;
    [
        3.240479 * x - 1.537150 * y - 0.498535 * z,
        -0.969256 * x + 1.875991 * y + 0.041556 * z,
        0.055648 * x - 0.204043 * y + 1.057311 * z,
    ]
}

/// The result of a conversion; `clamped` says the colour was outside the gamut and was clipped
/// (Mitsuba warns about it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Converted {
    pub rgb: [f64; 3],
    pub clamped: bool,
}

fn clamp(rgb: [f64; 3], usage: SpectrumUse) -> Converted {
    let bounded = usage == SpectrumUse::Reflectance;
    let mut out = rgb;
    let mut clamped = false;
    for c in &mut out {
        let lim = if bounded {
            c.clamp(0.0, 1.0)
        } else {
            c.max(0.0)
        };
        if lim != *c {
            clamped = true;
            *c = lim;
        }
    }
    Converted { rgb: out, clamped }
}

/// A piecewise-linear spectrum (`wavelengths` strictly increasing, in nm; zero outside its
/// range) → linear sRGB, following Mitsuba's `spectrum_list_to_srgb`.
pub fn spectrum_list_to_srgb(wavelengths: &[f64], values: &[f64], usage: SpectrumUse) -> Converted {
    let n = wavelengths.len().min(values.len());
    if n < 2 {
        return clamp([0.0; 3], usage);
    }
    let (norm_y, norm_yd65) = normalisations();
    let dl = (CIE_MAX - CIE_MIN) / STEPS as f64;
    let mut xyz = [0.0f64; 3];
    let mut seg = 0;
    for i in 0..STEPS {
        let w = wavelength(i);
        if w < wavelengths[0] || w > wavelengths[n - 1] {
            continue;
        }
        while seg + 2 < n && wavelengths[seg + 1] <= w {
            seg += 1;
        }
        let (w0, w1) = (wavelengths[seg], wavelengths[seg + 1]);
        let (v0, v1) = (values[seg], values[seg + 1]);
        let v = v0 + (v1 - v0) * (w - w0) / (w1 - w0);
        let weight = match usage {
            SpectrumUse::Emission => 1.0 / norm_y,
            _ => lerp_table(&D65, w) / norm_yd65,
        };
        let cmf = cie1931_xyz(w);
        for k in 0..3 {
            xyz[k] += cmf[k] * v * weight * dl;
        }
    }
    clamp(xyz_to_srgb(xyz), usage)
}

/// A constant spectrum `v` (`<spectrum value="v"/>`): grey for reflectances; for emission the
/// colour of equal-energy light in sRGB, as Mitsuba's RGB variants do.
pub fn constant_to_srgb(v: f64, usage: SpectrumUse) -> [f64; 3] {
    match usage {
        SpectrumUse::Emission => xyz_to_srgb([v, v, v]),
        _ => [v; 3],
    }
}

/// Planck's law: spectral radiance of a black body in W·m⁻²·sr⁻¹·nm⁻¹ at `wavelength_nm`.
pub fn blackbody(wavelength_nm: f64, temperature_k: f64) -> f64 {
    const H: f64 = 6.62607015e-34;
    const C: f64 = 2.99792458e8;
    const KB: f64 = 1.380649e-23;
    let l = wavelength_nm * 1e-9;
    let c1 = 2.0 * H * C * C;
    let c2 = H * C / KB;
    1e-9 * c1 / (l.powi(5) * ((c2 / (l * temperature_k)).exp_m1()))
}

/// A black body of the given temperature, sampled at 1 nm over the CIE range and converted.
pub fn blackbody_to_srgb(temperature_k: f64, usage: SpectrumUse) -> Converted {
    let wl: Vec<f64> = (0..=((CIE_MAX - CIE_MIN) as usize))
        .map(|i| CIE_MIN + i as f64)
        .collect();
    let vals: Vec<f64> = wl.iter().map(|&w| blackbody(w, temperature_k)).collect();
    spectrum_list_to_srgb(&wl, &vals, usage)
}

/// sRGB transfer function, encoded [0, 1] → linear.
pub fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Reads a `.spd` file: one `wavelength value` pair per line, `#` starts a comment.
pub fn read_spd(path: &Path) -> Result<(Vec<f64>, Vec<f64>)> {
    let text = crate::files::read_to_string(path)?;
    parse_spd(&text, path)
}

/// Parses the text of a `.spd` file; `path` is only used in messages.
pub fn parse_spd(text: &str, path: &Path) -> Result<(Vec<f64>, Vec<f64>)> {
    let (mut wl, mut vals) = (Vec::new(), Vec::new());
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let nums: Vec<&str> = line
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|s| !s.is_empty())
            .collect();
        let parse = |s: &str| -> Result<f64> {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| Error::format(path, format!("line {}: bad number \"{s}\"", i + 1)))
        };
        if nums.len() != 2 {
            return Err(Error::format(
                path,
                format!(
                    "line {}: expected \"wavelength value\", found \"{line}\"",
                    i + 1
                ),
            ));
        }
        wl.push(parse(nums[0])?);
        vals.push(parse(nums[1])?);
    }
    Ok((wl, vals))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_reflectance_is_grey() {
        let c = spectrum_list_to_srgb(&[360.0, 830.0], &[0.5, 0.5], SpectrumUse::Reflectance);
        for v in c.rgb {
            assert!((v - 0.5).abs() < 0.01, "{:?}", c.rgb);
        }
        assert!(!c.clamped);
    }

    #[test]
    fn flat_emission_matches_constant_emission() {
        let c = spectrum_list_to_srgb(&[360.0, 830.0], &[2.0, 2.0], SpectrumUse::Emission);
        let k = constant_to_srgb(2.0, SpectrumUse::Emission);
        for i in 0..3 {
            assert!((c.rgb[i] - k[i]).abs() < 0.02, "{:?} vs {k:?}", c.rgb);
        }
        // Equal-energy light is not sRGB white: red above blue.
        assert!(k[0] > k[2]);
    }

    #[test]
    fn red_spectrum_is_reddish() {
        let c = spectrum_list_to_srgb(
            &[400.0, 580.0, 600.0, 620.0, 700.0],
            &[0.0, 0.0, 1.0, 0.0, 0.0],
            SpectrumUse::Reflectance,
        );
        assert!(c.rgb[0] > c.rgb[1] && c.rgb[0] > c.rgb[2], "{:?}", c.rgb);
    }

    #[test]
    fn reflectance_clamps_to_one_unbounded_does_not() {
        let r = spectrum_list_to_srgb(&[360.0, 830.0], &[3.0, 3.0], SpectrumUse::Reflectance);
        assert!(r.clamped && r.rgb.iter().all(|&v| v <= 1.0));
        let u = spectrum_list_to_srgb(&[360.0, 830.0], &[3.0, 3.0], SpectrumUse::Unbounded);
        assert!(u.rgb.iter().all(|&v| (v - 3.0).abs() < 0.05), "{:?}", u.rgb);
    }

    #[test]
    fn blackbody_colours() {
        // Hot bodies are bluer than cool ones.
        let warm = blackbody_to_srgb(2700.0, SpectrumUse::Emission).rgb;
        let cool = blackbody_to_srgb(10000.0, SpectrumUse::Emission).rgb;
        assert!(warm[0] / warm[2] > cool[0] / cool[2]);
        // Planck at 5000 K, 456 nm (Mitsuba's own spot check: ≈ 10997.9).
        assert!((blackbody(456.0, 5000.0) - 10997.9).abs() < 5.0);
    }

    #[test]
    fn spd_parsing() {
        let p = Path::new("x.spd");
        let (w, v) = parse_spd("# comment\n400 0.5\n500 0.25 # tail\n\n", p).unwrap();
        assert_eq!(w, vec![400.0, 500.0]);
        assert_eq!(v, vec![0.5, 0.25]);
        let e = parse_spd("400 abc\n", p).unwrap_err().to_string();
        assert!(e.contains("x.spd") && e.contains("line 1"), "{e}");
    }

    #[test]
    fn srgb_decode() {
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-12);
        assert!((srgb_to_linear(0.5) - 0.214).abs() < 1e-3);
    }
}
