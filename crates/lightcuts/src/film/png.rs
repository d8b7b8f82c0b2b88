//! 8-bit sRGB output (PNG) and input of display-referred images (PNG, JPEG, ...).

use std::path::Path;

use super::atomic::write_atomic;
use super::image::Image;
use crate::color::Rgb;
use crate::error::{Error, Result};

/// The sRGB transfer function (IEC 61966-2-1), linear → encoded, on [0, 1].
pub fn linear_to_srgb(x: f32) -> f32 {
    if x <= 0.0031308 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// Inverse of [`linear_to_srgb`].
pub fn srgb_to_linear(x: f32) -> f32 {
    if x <= 0.04045 {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

/// One linear value to an 8-bit sRGB code; NaN gives 0, values are clamped to [0, 1].
pub fn encode_srgb8(x: f32) -> u8 {
    if x.is_nan() {
        return 0;
    }
    (linear_to_srgb(x.clamp(0.0, 1.0)) * 255.0).round() as u8
}

/// Writes an 8-bit RGB PNG of `rgb * 2^exposure` through the sRGB curve. Atomic.
pub fn write_png(path: &Path, rgb: &[Rgb], w: usize, h: usize, exposure: f32) -> Result<()> {
    if rgb.len() != w * h {
        return Err(Error::format(
            path,
            format!("{} pixels given for a {w}×{h} image", rgb.len()),
        ));
    }
    let scale = 2f32.powf(exposure);
    let bytes: Vec<u8> = rgb
        .iter()
        .flat_map(|c| c.0.map(|v| encode_srgb8(v * scale)))
        .collect();
    write_rgb8_png(path, &bytes, w, h)
}

/// Writes already-encoded 8-bit RGB bytes (3 per pixel) as a PNG. Atomic.
pub(crate) fn write_rgb8_png(path: &Path, bytes: &[u8], w: usize, h: usize) -> Result<()> {
    let (Ok(w32), Ok(h32)) = (u32::try_from(w), u32::try_from(h)) else {
        return Err(Error::format(path, format!("{w}×{h} is too large for PNG")));
    };
    if w == 0 || h == 0 || bytes.len() != 3 * w * h {
        return Err(Error::format(
            path,
            format!("cannot write {} bytes as a {w}×{h} RGB PNG", bytes.len()),
        ));
    }
    write_atomic(path, |tmp| {
        image::save_buffer_with_format(
            tmp,
            bytes,
            w32,
            h32,
            image::ExtendedColorType::Rgb8,
            image::ImageFormat::Png,
        )
        .map_err(|e| Error::format(path, format!("writing PNG: {e}")))
    })
}

/// Reads an image through the `image` crate as linear RGB: integer formats (PNG, JPEG, BMP,
/// TGA) are taken as sRGB-encoded and decoded; float formats (Radiance HDR) are already
/// linear. Alpha is dropped.
pub fn read_ldr_or_hdr(path: &Path) -> Result<Image> {
    let img = image::ImageReader::open(path)
        .map_err(|e| Error::io(path, e))?
        .with_guessed_format()
        .map_err(|e| Error::io(path, e))?
        .decode()
        .map_err(|e| Error::format(path, format!("decoding image: {e}")))?;
    let linear = matches!(
        img.color(),
        image::ColorType::Rgb32F | image::ColorType::Rgba32F
    );
    let (w, h) = (img.width() as usize, img.height() as usize);
    let rgb: Vec<Rgb> = img
        .to_rgb32f()
        .pixels()
        .map(|p| {
            let c = Rgb(p.0);
            if linear {
                c
            } else {
                c.map(srgb_to_linear)
            }
        })
        .collect();
    Ok(Image::from_rgb(w, h, &rgb))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::test_util::scratch_dir;

    #[test]
    fn srgb_encoding_of_known_values() {
        assert_eq!(encode_srgb8(0.0), 0);
        assert_eq!(encode_srgb8(1.0), 255);
        assert_eq!(encode_srgb8(7.0), 255);
        assert_eq!(encode_srgb8(-1.0), 0);
        assert_eq!(encode_srgb8(f32::NAN), 0);
        // 18% grey encodes to 0.46136 (117.65).
        assert_eq!(encode_srgb8(0.18), 118);
        // 0.5 linear → 0.73536 (187.52); 0.2 → 0.48453 (123.55).
        assert_eq!(encode_srgb8(0.5), 188);
        assert_eq!(encode_srgb8(0.2), 124);
        // Linear segment: 0.001 * 12.92 * 255 = 3.29.
        assert_eq!(encode_srgb8(0.001), 3);
        for code in 0..=255u8 {
            let lin = srgb_to_linear(code as f32 / 255.0);
            assert_eq!(encode_srgb8(lin), code);
        }
    }

    #[test]
    fn png_round_trip_with_exposure() {
        let dir = scratch_dir("png-rt");
        let path = dir.join("a.png");
        let px = [
            Rgb::new(0.0, 0.09, 0.25),
            Rgb::new(1.0, f32::NAN, 100.0),
            Rgb::new(0.5, 0.107, 0.05),
        ];
        write_png(&path, &px, 3, 1, 1.0).expect("write");
        let back = read_ldr_or_hdr(&path).expect("read");
        assert_eq!((back.width, back.height), (3, 1));
        let rgb = back.rgb().expect("rgb");
        let want: Vec<[u8; 3]> = px
            .iter()
            .map(|c| c.0.map(|v| encode_srgb8(v * 2.0)))
            .collect();
        let got: Vec<[u8; 3]> = rgb.iter().map(|c| c.0.map(encode_srgb8)).collect();
        assert_eq!(got, want);
        assert_eq!(want[1], [255, 0, 255]);
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn wrong_pixel_count_is_an_error_naming_the_file() {
        let dir = scratch_dir("png-bad");
        let path = dir.join("b.png");
        let err = write_png(&path, &[Rgb::ONE; 3], 2, 2, 0.0)
            .err()
            .map(|e| e.to_string());
        assert!(
            err.as_deref().is_some_and(|m| m.contains("b.png")),
            "{err:?}"
        );
        assert!(!path.exists());
        std::fs::remove_dir_all(&dir).ok();
    }
}
