//! A 3×5 pixel bitmap font for colour-bar labels: digits, sign, point and exponent only.

/// Rows top to bottom; bit 2 is the left column.
fn glyph(c: char) -> Option<[u8; 5]> {
    Some(match c {
        '0' => [0b111, 0b101, 0b101, 0b101, 0b111],
        '1' => [0b010, 0b110, 0b010, 0b010, 0b111],
        '2' => [0b111, 0b001, 0b111, 0b100, 0b111],
        '3' => [0b111, 0b001, 0b111, 0b001, 0b111],
        '4' => [0b101, 0b101, 0b111, 0b001, 0b001],
        '5' => [0b111, 0b100, 0b111, 0b001, 0b111],
        '6' => [0b111, 0b100, 0b111, 0b101, 0b111],
        '7' => [0b111, 0b001, 0b001, 0b001, 0b001],
        '8' => [0b111, 0b101, 0b111, 0b101, 0b111],
        '9' => [0b111, 0b101, 0b111, 0b001, 0b111],
        '.' => [0b000, 0b000, 0b000, 0b000, 0b010],
        '-' => [0b000, 0b000, 0b111, 0b000, 0b000],
        '+' => [0b000, 0b010, 0b111, 0b010, 0b000],
        'e' => [0b000, 0b111, 0b111, 0b100, 0b111],
        _ => return None,
    })
}

pub(crate) const GLYPH_W: usize = 3;
pub(crate) const GLYPH_H: usize = 5;
/// Horizontal advance per character, in font pixels.
pub(crate) const ADVANCE: usize = GLYPH_W + 1;

/// Width in image pixels of `text` drawn at `scale`.
pub(crate) fn text_width(text: &str, scale: usize) -> usize {
    (text.chars().count() * ADVANCE).saturating_sub(1) * scale
}

/// Draws `text` into an RGB8 buffer of width `w` with its top-left corner at (x, y); pixels
/// outside the buffer are clipped. Characters without a glyph are left blank.
pub(crate) fn draw_text(
    buf: &mut [u8],
    w: usize,
    x: usize,
    y: usize,
    text: &str,
    scale: usize,
    color: [u8; 3],
) {
    let h = buf.len() / (3 * w.max(1));
    for (i, c) in text.chars().enumerate() {
        let Some(rows) = glyph(c) else { continue };
        for (gy, bits) in rows.iter().enumerate() {
            for gx in 0..GLYPH_W {
                if bits & (1 << (GLYPH_W - 1 - gx)) == 0 {
                    continue;
                }
                for sy in 0..scale {
                    for sx in 0..scale {
                        let px = x + (i * ADVANCE + gx) * scale + sx;
                        let py = y + gy * scale + sy;
                        if px < w && py < h {
                            buf[3 * (py * w + px)..][..3].copy_from_slice(&color);
                        }
                    }
                }
            }
        }
    }
}

/// A short label for a colour-bar end: plain decimals in [0.01, 10⁴), else scientific.
pub(crate) fn format_label(v: f32) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            String::new()
        };
    }
    if (0.01..1e4).contains(&v.abs()) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.2e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels() {
        assert_eq!(format_label(0.0), "0");
        assert_eq!(format_label(0.5), "0.5");
        assert_eq!(format_label(0.05), "0.05");
        assert_eq!(format_label(120.0), "120");
        assert_eq!(format_label(2.0e5), "2.00e5");
        assert_eq!(format_label(1.5e-3), "1.50e-3");
        for s in ["0.5", "2.00e5", "1.50e-3", "-7"] {
            assert!(s.chars().all(|c| glyph(c).is_some()), "{s}");
        }
    }

    #[test]
    fn draws_glyph_pixels_and_clips() {
        let (w, h) = (8, 6);
        let mut buf = vec![0u8; 3 * w * h];
        draw_text(&mut buf, w, 0, 0, "1-", 1, [255, 255, 255]);
        let on = |x: usize, y: usize| buf[3 * (y * w + x)] == 255;
        // '1': top row 010, second row 110.
        assert!(!on(0, 0) && on(1, 0) && !on(2, 0));
        assert!(on(0, 1) && on(1, 1));
        // '-' starts at x = 4: middle row lit.
        assert!(on(4, 2) && on(6, 2) && !on(4, 1));
        assert_eq!(text_width("1-", 1), 7);
        // Drawing beyond the edge must not panic.
        draw_text(&mut buf, w, 6, 4, "888", 2, [1, 2, 3]);
    }
}
