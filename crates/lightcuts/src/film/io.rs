//! Image files by extension.

use std::path::Path;

use super::exr::{read_exr, write_exr};
use super::image::Image;
use super::png::{read_ldr_or_hdr, write_png};
use crate::error::{Error, Result};

fn extension(path: &Path) -> String {
    path.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default()
}

/// Writes `.exr` (all channels, float) or `.png` (RGB × 2^exposure, sRGB, 8-bit).
pub fn write_image(path: &Path, image: &Image, exposure: f32) -> Result<()> {
    match extension(path).as_str() {
        "exr" => write_exr(path, image),
        "png" => {
            super::exr::validate(path, image)?;
            let rgb = image
                .rgb()
                .ok_or_else(|| Error::format(path, "image has no R, G, B channels to write"))?;
            write_png(path, &rgb, image.width, image.height, exposure)
        }
        ext => Err(Error::format(
            path,
            format!("unsupported output extension \".{ext}\" (use .exr or .png)"),
        )),
    }
}

/// Reads EXR (every channel) or PNG/JPEG/BMP/TGA (sRGB decoded to linear) or Radiance HDR, as
/// an image with at least `R`, `G`, `B` for the non-EXR formats.
pub fn read_image(path: &Path) -> Result<Image> {
    crate::files::ensure_regular(path)?;
    match extension(path).as_str() {
        "exr" => read_exr(path),
        "png" | "jpg" | "jpeg" | "bmp" | "tga" | "hdr" => read_ldr_or_hdr(path),
        ext => Err(Error::format(
            path,
            format!("unsupported image extension \".{ext}\" (use .exr, .png, .jpg, .hdr)"),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::Rgb;
    use crate::film::test_util::{scenes_dir, scratch_dir};

    #[test]
    fn dispatch_by_extension() {
        let dir = scratch_dir("io");
        let img = Image::from_rgb(2, 1, &[Rgb::new(0.5, 0.25, 1.0), Rgb::ZERO]);
        for name in ["a.exr", "b.PNG"] {
            let p = dir.join(name);
            write_image(&p, &img, 0.0).expect("write");
            let back = read_image(&p).expect("read");
            assert_eq!((back.width, back.height), (2, 1));
            let rgb = back.rgb().expect("rgb");
            assert!((rgb[0].g() - 0.25).abs() < 0.01, "{name}: {rgb:?}");
        }
        let err = write_image(&dir.join("c.tiff"), &img, 0.0)
            .err()
            .map(|e| e.to_string());
        assert!(
            err.as_deref()
                .is_some_and(|m| m.contains("c.tiff") && m.contains(".tiff")),
            "{err:?}"
        );
        let err = read_image(&dir.join("missing.exr"))
            .err()
            .map(|e| e.to_string());
        assert!(
            err.as_deref().is_some_and(|m| m.contains("missing.exr")),
            "{err:?}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn tungsten_png_matches_its_exr_roughly() {
        let Some(root) = scenes_dir() else { return };
        let dir = root.join("bitterli-cornell-box/scenes/cornell-box");
        let png = read_image(&dir.join("TungstenRender.png")).expect("png");
        let exr = read_image(&dir.join("TungstenRender.exr")).expect("exr");
        assert_eq!((png.width, png.height), (exr.width, exr.height));
        let (p, e) = (png.rgb().expect("rgb"), exr.rgb().expect("rgb"));
        // The PNG is the clamped, sRGB-encoded EXR: compare where the EXR is in range.
        let mut n = 0usize;
        let mut err = 0.0f64;
        for (a, b) in p.iter().zip(&e) {
            if b.max_component() < 0.9 {
                err += (a.luminance() - b.luminance()).abs() as f64;
                n += 1;
            }
        }
        assert!(
            n > 1000 && err / (n as f64) < 0.02,
            "mean abs diff {}",
            err / n as f64
        );
    }
}
