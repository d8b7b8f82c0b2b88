//! False-colour images of scalar values (error maps, cut sizes) with an optional colour bar.

use std::path::Path;

use super::font::{draw_text, format_label, text_width, GLYPH_H};
use super::png::write_rgb8_png;
use crate::error::{Error, Result};

/// Viridis (van der Walt & Smith, matplotlib's default; perceptually uniform and readable
/// in grey and by colour-blind viewers) at 11 evenly spaced stops, interpolated linearly.
const VIRIDIS: [[u8; 3]; 11] = [
    [68, 1, 84],
    [72, 36, 117],
    [65, 68, 135],
    [53, 95, 141],
    [42, 120, 142],
    [33, 145, 140],
    [34, 168, 132],
    [68, 191, 112],
    [122, 209, 81],
    [189, 223, 38],
    [253, 231, 37],
];

/// Shown for NaN values so that they stand out from every colour of the map.
const NAN_COLOR: [u8; 3] = [255, 0, 255];

/// Colour of `value` on a scale 0 (dark purple) … `max` (bright yellow), clamped; NaN is
/// magenta. With `max` ≤ 0, positive values are bright and others dark.
pub fn false_color(value: f32, max: f32) -> [u8; 3] {
    if value.is_nan() {
        return NAN_COLOR;
    }
    let t = if max > 0.0 {
        (value / max).clamp(0.0, 1.0)
    } else if value > 0.0 {
        1.0
    } else {
        0.0
    };
    let x = t * (VIRIDIS.len() - 1) as f32;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f32;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    [0, 1, 2].map(|k| (a[k] as f32 + f * (b[k] as f32 - a[k] as f32)).round() as u8)
}

/// Minimum canvas width so that the colour bar's labels fit.
const MIN_BAR_CANVAS: usize = 64;

/// Writes `values` (row-major, `w × h`) as a false-colour PNG, optionally with a colour bar
/// labelled 0 and `max` below the image (the canvas is widened to at least 64 pixels then).
pub fn write_false_color_png(
    path: &Path,
    values: &[f32],
    w: usize,
    h: usize,
    max: f32,
    with_colorbar: bool,
) -> Result<()> {
    if values.len() != w * h || w == 0 || h == 0 {
        return Err(Error::format(
            path,
            format!("{} values given for a {w}×{h} image", values.len()),
        ));
    }
    let (cw, ch, scale) = if with_colorbar {
        let cw = w.max(MIN_BAR_CANVAS);
        let scale = (cw / 200).clamp(1, 4);
        (cw, h + bar_height(scale), scale)
    } else {
        (w, h, 1)
    };
    let mut buf = vec![24u8; 3 * cw * ch];
    for y in 0..h {
        for x in 0..w {
            let c = false_color(values[y * w + x], max);
            buf[3 * (y * cw + x)..][..3].copy_from_slice(&c);
        }
    }
    if with_colorbar {
        draw_colorbar(&mut buf, cw, h, max, scale);
    }
    write_rgb8_png(path, &buf, cw, ch)
}

/// Layout below the image: gap, bar, gap, labels, gap (in pixels, times `scale`).
const GAP: usize = 3;
const BAR: usize = 8;
fn bar_height(scale: usize) -> usize {
    (GAP + BAR + GAP + GLYPH_H + GAP) * scale
}

fn draw_colorbar(buf: &mut [u8], cw: usize, top: usize, max: f32, scale: usize) {
    let margin = 2 * scale;
    let (x0, x1) = (margin, cw - margin);
    let y0 = top + GAP * scale;
    for x in x0..x1 {
        let t = (x - x0) as f32 / (x1 - x0 - 1).max(1) as f32;
        let c = false_color(t, 1.0);
        for y in y0..y0 + BAR * scale {
            buf[3 * (y * cw + x)..][..3].copy_from_slice(&c);
        }
    }
    let ly = y0 + (BAR + GAP) * scale;
    let white = [235, 235, 235];
    draw_text(buf, cw, x0, ly, "0", scale, white);
    let label = format_label(max);
    let lw = text_width(&label, scale);
    draw_text(buf, cw, x1.saturating_sub(lw), ly, &label, scale, white);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::test_util::scratch_dir;

    fn brightness(c: [u8; 3]) -> f32 {
        0.2126 * c[0] as f32 + 0.7152 * c[1] as f32 + 0.0722 * c[2] as f32
    }

    #[test]
    fn map_is_monotone_in_brightness_and_clamped() {
        assert_eq!(false_color(0.0, 2.0), VIRIDIS[0]);
        assert_eq!(false_color(-5.0, 2.0), VIRIDIS[0]);
        assert_eq!(false_color(2.0, 2.0), VIRIDIS[10]);
        assert_eq!(false_color(9.0, 2.0), VIRIDIS[10]);
        assert_eq!(false_color(1.0, 2.0), VIRIDIS[5]);
        assert_eq!(false_color(f32::NAN, 2.0), NAN_COLOR);
        let mut last = -1.0;
        for i in 0..=100 {
            let b = brightness(false_color(i as f32 / 100.0, 1.0));
            assert!(b > last, "step {i}");
            last = b;
        }
    }

    #[test]
    fn png_with_and_without_bar() {
        let dir = scratch_dir("false-color");
        let (w, h) = (300, 20);
        let vals: Vec<f32> = (0..w * h).map(|i| (i % w) as f32 / w as f32).collect();
        let p = dir.join("plain.png");
        write_false_color_png(&p, &vals, w, h, 1.0, false).expect("write");
        let img = crate::film::read_image(&p).expect("read");
        assert_eq!((img.width, img.height), (w, h));

        let p = dir.join("bar.png");
        write_false_color_png(&p, &vals, w, h, 1.0, true).expect("write");
        let img = crate::film::read_image(&p).expect("read");
        assert_eq!((img.width, img.height), (w, h + bar_height(1)));
        // Label pixels are light grey: some must exist in the label rows.
        let r = img.channel("R").expect("R");
        let label_rows = (h + GAP + BAR + GAP)..(h + bar_height(1));
        let lit = label_rows
            .flat_map(|y| (0..w).map(move |x| y * w + x))
            .filter(|&i| r[i] > 0.7)
            .count();
        assert!(lit > 5, "{lit} label pixels");
        assert!(write_false_color_png(&p, &vals[1..], w, h, 1.0, true).is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
