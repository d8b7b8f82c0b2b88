//! Image comparison for `lightcuts compare` and for tests against Mitsuba references.
//!
//! Definitions (over the pixels selected by the mask, all of them without one):
//! - `rel_rmse` = sqrt(mean over pixels and channels of (t − r)²) / mean over pixels and
//!   channels of r.
//! - per-pixel relative error e = |Y(t) − Y(r)| / max(Y(r), 0.01 · mean Y(r)), with Y the
//!   Rec. 709 luminance; the floor keeps near-black reference pixels from dominating.
//!   A non-finite test pixel counts as e = ∞.
//! - `mean_rel_error` = mean e; `p99_rel_error` = 99th percentile of e (nearest rank);
//!   `frac_over_2pct` = share of pixels with e > 0.02.
//! - `mean_test`, `mean_ref` = mean luminances; `brightness_bias` = mean_test / mean_ref − 1.
//!
//! Ratios with a zero denominator are 0 when the numerator is 0 too, else +∞.

use std::path::Path;

use super::false_color::write_false_color_png;
use super::image::Image;
use crate::color::Rgb;
use crate::error::{Error, Result};

#[derive(serde::Serialize, Debug, Clone, PartialEq)]
pub struct CompareStats {
    pub width: usize,
    pub height: usize,
    pub rel_rmse: f64,
    pub mean_rel_error: f64,
    pub p99_rel_error: f64,
    pub frac_over_2pct: f64,
    pub mean_test: f64,
    pub mean_ref: f64,
    /// mean_test / mean_ref − 1.
    pub brightness_bias: f64,
    /// Number of pixels compared (the masked ones).
    pub pixels: usize,
}

fn ratio(num: f64, den: f64) -> f64 {
    if den != 0.0 {
        num / den
    } else if num == 0.0 {
        0.0
    } else {
        f64::INFINITY
    }
}

fn luminance(c: &Rgb) -> f64 {
    c.luminance() as f64
}

/// Per-pixel relative luminance error e (see the module docs); `floor_mean` is the mean
/// reference luminance the floor is taken from.
fn rel_error(t: &Rgb, r: &Rgb, floor_mean: f64) -> f64 {
    if !t.is_finite() {
        return f64::INFINITY;
    }
    let (yt, yr) = (luminance(t), luminance(r));
    let e = ratio((yt - yr).abs(), yr.max(0.01 * floor_mean));
    if e.is_nan() {
        f64::INFINITY
    } else {
        e
    }
}

/// Indices of the pixels to compare.
fn selected(n: usize, mask: Option<&[bool]>) -> Vec<usize> {
    match mask {
        Some(m) => (0..n)
            .filter(|&i| m.get(i).copied().unwrap_or(false))
            .collect(),
        None => (0..n).collect(),
    }
}

/// Compares two `w × h` images (row-major). Pixels beyond either slice's end and mask entries
/// beyond the mask's end are not compared.
pub fn compare(
    test: &[Rgb],
    reference: &[Rgb],
    w: usize,
    h: usize,
    mask: Option<&[bool]>,
) -> CompareStats {
    let n = (w * h).min(test.len()).min(reference.len());
    let idx = selected(n, mask);
    let count = idx.len();
    let mut stats = CompareStats {
        width: w,
        height: h,
        rel_rmse: 0.0,
        mean_rel_error: 0.0,
        p99_rel_error: 0.0,
        frac_over_2pct: 0.0,
        mean_test: 0.0,
        mean_ref: 0.0,
        brightness_bias: 0.0,
        pixels: count,
    };
    if count == 0 {
        return stats;
    }
    let inv = 1.0 / count as f64;
    let (mut sq, mut sum_r) = (0.0f64, 0.0f64);
    let (mut y_t, mut y_r) = (0.0f64, 0.0f64);
    for &i in &idx {
        let (t, r) = (&test[i], &reference[i]);
        for k in 0..3 {
            let d = t.0[k] as f64 - r.0[k] as f64;
            sq += d * d;
            sum_r += r.0[k] as f64;
        }
        y_t += luminance(t);
        y_r += luminance(r);
    }
    stats.rel_rmse = ratio((sq * inv / 3.0).sqrt(), sum_r * inv / 3.0);
    stats.mean_test = y_t * inv;
    stats.mean_ref = y_r * inv;
    stats.brightness_bias = ratio(stats.mean_test - stats.mean_ref, stats.mean_ref);

    let mut e: Vec<f64> = idx
        .iter()
        .map(|&i| rel_error(&test[i], &reference[i], stats.mean_ref))
        .collect();
    stats.mean_rel_error = e.iter().sum::<f64>() * inv;
    stats.frac_over_2pct = e.iter().filter(|&&v| v > 0.02).count() as f64 * inv;
    e.sort_by(f64::total_cmp);
    let rank = ((0.99 * count as f64).ceil() as usize).clamp(1, count);
    stats.p99_rel_error = e[rank - 1];
    stats
}

/// Compares the colour of two images; different sizes or missing colour are errors.
pub fn compare_images(test: &Image, reference: &Image) -> Result<CompareStats> {
    if (test.width, test.height) != (reference.width, reference.height) {
        return Err(Error::Other(format!(
            "cannot compare images of different sizes: test is {}×{}, reference is {}×{}",
            test.width, test.height, reference.width, reference.height
        )));
    }
    let t = test
        .rgb()
        .ok_or_else(|| Error::Other("test image has no R, G, B (or Y) channels".into()))?;
    let r = reference
        .rgb()
        .ok_or_else(|| Error::Other("reference image has no R, G, B (or Y) channels".into()))?;
    Ok(compare(&t, &r, test.width, test.height, None))
}

/// The per-pixel relative error e of every pixel (see the module docs), for heat maps.
pub fn relative_errors(test: &[Rgb], reference: &[Rgb]) -> Vec<f64> {
    let n = test.len().min(reference.len());
    let mean = reference[..n].iter().map(luminance).sum::<f64>() / n.max(1) as f64;
    (0..n)
        .map(|i| rel_error(&test[i], &reference[i], mean))
        .collect()
}

/// False-colour PNG of the per-pixel relative error e: 0 dark, ≥ `scale` bright, with a colour
/// bar labelled 0 … scale.
pub fn write_heatmap(
    path: &Path,
    test: &[Rgb],
    reference: &[Rgb],
    w: usize,
    h: usize,
    scale: f32,
) -> Result<()> {
    if test.len() != w * h || reference.len() != w * h {
        return Err(Error::format(
            path,
            format!(
                "heat map of a {w}×{h} image needs {} pixels, got {} (test) and {} (reference)",
                w * h,
                test.len(),
                reference.len()
            ),
        ));
    }
    let e: Vec<f32> = relative_errors(test, reference)
        .into_iter()
        .map(|v| v as f32)
        .collect();
    write_false_color_png(path, &e, w, h, scale, true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::test_util::scratch_dir;
    use crate::math::sampling::Rng;

    /// A varied image with luminances well above the floor.
    fn image(w: usize, h: usize) -> Vec<Rgb> {
        let mut rng = Rng::new(3, 1);
        (0..w * h)
            .map(|_| {
                Rgb::new(
                    rng.next_f32() + 0.2,
                    rng.next_f32() + 0.1,
                    rng.next_f32() * 3.0 + 0.05,
                )
            })
            .collect()
    }

    #[test]
    fn identical_images_give_zero() {
        let a = image(20, 10);
        let s = compare(&a, &a, 20, 10, None);
        assert_eq!(s.pixels, 200);
        assert_eq!(
            (
                s.rel_rmse,
                s.mean_rel_error,
                s.p99_rel_error,
                s.frac_over_2pct,
                s.brightness_bias
            ),
            (0.0, 0.0, 0.0, 0.0, 0.0)
        );
        assert!(s.mean_ref > 0.0 && s.mean_ref == s.mean_test);
    }

    #[test]
    fn uniformly_brighter_images() {
        let r = image(16, 16);
        let t: Vec<Rgb> = r.iter().map(|&c| c * 1.015).collect();
        let s = compare(&t, &r, 16, 16, None);
        assert!((s.brightness_bias - 0.015).abs() < 1e-5, "{s:?}");
        assert!((s.mean_rel_error - 0.015).abs() < 1e-5, "{s:?}");
        assert!((s.p99_rel_error - 0.015).abs() < 1e-5, "{s:?}");
        assert!(
            (s.rel_rmse - 0.015 * rms(&r) / mean(&r)).abs() < 1e-5,
            "{s:?}"
        );
        assert_eq!(s.frac_over_2pct, 0.0);

        let t: Vec<Rgb> = r.iter().map(|&c| c * 1.03).collect();
        let s = compare(&t, &r, 16, 16, None);
        assert_eq!(s.frac_over_2pct, 1.0);
        assert!((s.brightness_bias - 0.03).abs() < 1e-5, "{s:?}");
    }

    fn mean(a: &[Rgb]) -> f64 {
        a.iter().map(|c| c.sum() as f64).sum::<f64>() / (3 * a.len()) as f64
    }
    fn rms(a: &[Rgb]) -> f64 {
        let s: f64 = a.iter().flat_map(|c| c.0).map(|v| (v as f64).powi(2)).sum();
        (s / (3 * a.len()) as f64).sqrt()
    }

    #[test]
    fn floor_keeps_black_pixels_from_dominating() {
        // Mean reference luminance 0.5 (two pixels, 1 and 0): floor 0.005.
        let r = [Rgb::ONE, Rgb::ZERO];
        let t = [Rgb::ONE, Rgb::splat(0.001)];
        let s = compare(&t, &r, 2, 1, None);
        assert!(
            (s.mean_rel_error - 0.5 * (0.001 / 0.005)).abs() < 1e-6,
            "{s:?}"
        );
        assert!((s.p99_rel_error - 0.2).abs() < 1e-6, "{s:?}");
        assert_eq!(s.frac_over_2pct, 0.5);
    }

    #[test]
    fn mask_restricts_statistics() {
        let r = image(4, 1);
        let mut t = r.clone();
        t[3] *= 2.0;
        let mask = [true, true, true, false];
        let s = compare(&t, &r, 4, 1, Some(&mask));
        assert_eq!(s.pixels, 3);
        assert_eq!((s.mean_rel_error, s.frac_over_2pct), (0.0, 0.0));
        let s = compare(&t, &r, 4, 1, None);
        assert_eq!(s.frac_over_2pct, 0.25);
        assert!((s.p99_rel_error - 1.0).abs() < 1e-6);
    }

    #[test]
    fn non_finite_test_pixels_are_infinite_errors() {
        let r = image(2, 1);
        let t = [r[0], Rgb::new(f32::NAN, 0.0, 0.0)];
        let s = compare(&t, &r, 2, 1, None);
        assert_eq!(s.p99_rel_error, f64::INFINITY);
        assert_eq!(s.frac_over_2pct, 0.5);
    }

    #[test]
    fn compare_images_reports_both_sizes() {
        let a = Image::from_rgb(2, 2, &[Rgb::ONE; 4]);
        let b = Image::from_rgb(4, 1, &[Rgb::ONE; 4]);
        let msg = compare_images(&a, &b)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(msg.contains("2×2") && msg.contains("4×1"), "{msg}");
        let s = compare_images(&a, &a).expect("same size");
        assert_eq!(s.pixels, 4);
        let json = serde_json::to_string(&s).expect("json");
        assert!(json.contains("\"rel_rmse\":0.0"), "{json}");
    }

    #[test]
    fn heatmap_is_written() {
        let dir = scratch_dir("heatmap");
        let r = image(32, 8);
        let t: Vec<Rgb> = r
            .iter()
            .enumerate()
            .map(|(i, &c)| c * (1.0 + i as f32 / 256.0))
            .collect();
        let p = dir.join("heat.png");
        write_heatmap(&p, &t, &r, 32, 8, 0.5).expect("write");
        let img = crate::film::read_image(&p).expect("read");
        assert_eq!(img.width, 64, "widened for the colour bar");
        assert!(img.height > 8, "colour bar below the image");
        assert!(write_heatmap(&p, &t[1..], &r, 32, 8, 0.5).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
