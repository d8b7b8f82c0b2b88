//! Mitsuba's `bitmap` texture: an image file looked up with bilinear or nearest filtering.
//!
//! Lookups follow Mitsuba 3 (Dr.Jit textures): uv (0,0) is the top-left corner of the first
//! stored row; bilinear filtering centres texels at (i + 0.5) / res and wraps each of the four
//! fetched texel indices on its own, so `repeat` blends across the seam.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, Weak};

use image::{DynamicImage, ImageReader, Limits};

use super::UvTransform;
use crate::color::Rgb;
use crate::error::{Diagnostics, Result};
use crate::math::Vec2;
use crate::scene_description::Plugin;

/// Images claiming more pixels than this are refused before decoding (a corrupt or hostile
/// header would otherwise ask for terabytes).
pub const MAX_PIXELS: u64 = 1 << 28;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilterType {
    Bilinear,
    Nearest,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WrapMode {
    Repeat,
    Mirror,
    Clamp,
}

impl WrapMode {
    /// Maps any integer texel index into [0, n).
    pub fn wrap(self, i: i64, n: i64) -> i64 {
        match self {
            WrapMode::Clamp => i.clamp(0, n - 1),
            WrapMode::Repeat => i.rem_euclid(n),
            WrapMode::Mirror => {
                // Reflect about the edges: ..., 1, 0 | 0, 1, ..., n-1 | n-1, n-2, ...
                let i = if i < 0 { !i } else { i }; // !i = -i - 1 without overflow
                let period = i / n;
                let r = i % n;
                if period % 2 == 1 {
                    n - 1 - r
                } else {
                    r
                }
            }
        }
    }
}

/// Decoded linear RGB texels, row-major, row 0 first as stored in the file (top row).
#[derive(Clone, Debug)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<Rgb>,
}

impl Image {
    pub fn texel(&self, x: u32, y: u32) -> Rgb {
        self.texels[y as usize * self.width as usize + x as usize]
    }

    /// Loads an image as linear RGB. 8- and 16-bit images are sRGB-decoded unless `raw`;
    /// float images (EXR, HDR) are taken as linear. Alpha is dropped. Non-finite texels
    /// become 0 with a warning. Errors name the file.
    pub fn load(path: &Path, raw: bool, diag: &Diagnostics) -> Result<Image> {
        let msg = |m: String| crate::error::Error::format(path, m);
        crate::files::ensure_regular(path)?;
        let open = || {
            ImageReader::open(path)
                .map_err(|e| crate::error::Error::io(path, e))?
                .with_guessed_format()
                .map_err(|e| crate::error::Error::io(path, e))
        };
        let reader = open()?;
        // The decoder sizes its buffers by the EXR data window, which the dimensions below
        // need not show: refuse an implausible one first, as the film reader does.
        if reader.format() == Some(image::ImageFormat::OpenExr) {
            crate::film::check_exr_size(path)?;
        }
        let (w, h) = reader
            .into_dimensions()
            .map_err(|e| msg(format!("cannot read image header: {e}")))?;
        let pixels = w as u64 * h as u64;
        if pixels == 0 || pixels > MAX_PIXELS {
            return Err(msg(format!(
                "image claims {w}×{h} pixels; refusing sizes of 0 or more than 2^28 pixels"
            )));
        }
        crate::files::ensure_plausible_size(
            path,
            pixels as u128,
            &format!("image claims {w}×{h} pixels"),
        )?;
        let mut reader = open()?;
        let mut limits = Limits::default();
        // Room for the largest accepted image as RGBA f32, plus decoder scratch.
        limits.max_alloc = Some(MAX_PIXELS * 16 + (64 << 20));
        reader.limits(limits);
        let img = reader
            .decode()
            .map_err(|e| msg(format!("cannot decode image: {e}")))?;
        let mut image = Image::from_dynamic(img, raw);
        let bad = image.texels.iter().filter(|t| !t.is_finite()).count();
        if bad > 0 {
            for t in image.texels.iter_mut() {
                *t = t.map(|c| if c.is_finite() { c } else { 0.0 });
            }
            diag.warn(format!(
                "{}: {bad} texel(s) are NaN or infinite; replaced by 0",
                path.display()
            ))?;
        }
        Ok(image)
    }

    /// [`load`](Self::load), sharing the decoded texels with any other live texture that
    /// loaded the same file with the same `raw` flag (scenes often repeat a texture inline).
    pub fn load_shared(path: &Path, raw: bool, diag: &Diagnostics) -> Result<Arc<Image>> {
        type Cache = Mutex<HashMap<(PathBuf, bool), Weak<Image>>>;
        static CACHE: std::sync::OnceLock<Cache> = std::sync::OnceLock::new();
        let key = (
            std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()),
            raw,
        );
        let cache = CACHE.get_or_init(Default::default);
        // Held across the decode so that a file is decoded once even if requested twice.
        let mut map = cache.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(image) = map.get(&key).and_then(Weak::upgrade) {
            return Ok(image);
        }
        let image = Arc::new(Image::load(path, raw, diag)?);
        map.retain(|_, w| w.strong_count() > 0);
        map.insert(key, Arc::downgrade(&image));
        Ok(image)
    }

    fn from_dynamic(img: DynamicImage, raw: bool) -> Image {
        let (width, height) = (img.width(), img.height());
        let texels = match img {
            DynamicImage::ImageRgb32F(_) | DynamicImage::ImageRgba32F(_) => {
                img.to_rgb32f().pixels().map(|p| Rgb(p.0)).collect()
            }
            DynamicImage::ImageLuma8(_)
            | DynamicImage::ImageLumaA8(_)
            | DynamicImage::ImageRgb8(_)
            | DynamicImage::ImageRgba8(_) => {
                let lut: Vec<f32> = (0..256)
                    .map(|i| {
                        let c = i as f32 / 255.0;
                        if raw {
                            c
                        } else {
                            srgb_to_linear(c)
                        }
                    })
                    .collect();
                img.to_rgb8()
                    .pixels()
                    .map(|p| Rgb(p.0.map(|c| lut[c as usize])))
                    .collect()
            }
            // 16-bit integer images: sRGB-encoded as the 8-bit ones.
            _ => img
                .to_rgb32f()
                .pixels()
                .map(|p| Rgb(p.0.map(|c| if raw { c } else { srgb_to_linear(c) })))
                .collect(),
        };
        Image {
            width,
            height,
            texels,
        }
    }
}

/// The sRGB electro-optical transfer function (IEC 61966-2-1).
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A bitmap texture: an [`Image`] with its lookup settings.
#[derive(Clone, Debug)]
pub struct Bitmap {
    pub path: PathBuf,
    image: Arc<Image>,
    pub filter: FilterType,
    pub wrap: WrapMode,
    pub to_uv: UvTransform,
    mean: Rgb,
    max: Rgb,
}

impl Bitmap {
    /// Width and height in texels.
    pub fn resolution(&self) -> (usize, usize) {
        (self.image.width as usize, self.image.height as usize)
    }

    pub fn new(
        path: PathBuf,
        image: Arc<Image>,
        filter: FilterType,
        wrap: WrapMode,
        to_uv: UvTransform,
    ) -> Bitmap {
        let n = image.texels.len().max(1) as f64;
        let mut sum = [0f64; 3];
        let mut max = Rgb::splat(f32::NEG_INFINITY);
        for t in &image.texels {
            for ((s, m), v) in sum.iter_mut().zip(max.0.iter_mut()).zip(t.0) {
                *s += v as f64;
                *m = m.max(v);
            }
        }
        let mean = Rgb(sum.map(|s| (s / n) as f32));
        Bitmap {
            path,
            image,
            filter,
            wrap,
            to_uv,
            mean,
            max,
        }
    }

    /// `<texture type="bitmap">`: `filename` (absolute), `filter_type`, `wrap_mode`, `raw`,
    /// `to_uv`. Errors name the scene element and the image file.
    pub fn from_plugin(plugin: &Plugin, diag: &Diagnostics) -> Result<Bitmap> {
        let filename = plugin
            .string_opt("filename")?
            .ok_or_else(|| plugin.error("missing property \"filename\""))?;
        let filter = match plugin.string_opt("filter_type")?.unwrap_or("bilinear") {
            "bilinear" => FilterType::Bilinear,
            "nearest" => FilterType::Nearest,
            other => {
                return Err(plugin.error(format!(
                    "invalid filter_type \"{other}\" (expected \"bilinear\" or \"nearest\")"
                )))
            }
        };
        let wrap = match plugin.string_opt("wrap_mode")?.unwrap_or("repeat") {
            "repeat" => WrapMode::Repeat,
            "mirror" => WrapMode::Mirror,
            "clamp" => WrapMode::Clamp,
            other => {
                return Err(plugin.error(format!(
                    "invalid wrap_mode \"{other}\" (expected \"repeat\", \"mirror\" or \"clamp\")"
                )))
            }
        };
        let raw = plugin.bool("raw", false)?;
        let to_uv = UvTransform::from_plugin(plugin)?;
        // Mitsuba-only storage hints that do not change the result here.
        let _ = plugin.string_opt("format")?;
        let _ = plugin.bool("accel", true)?;
        let path = PathBuf::from(filename);
        let image = Image::load_shared(&path, raw, diag).map_err(|e| plugin.error(e))?;
        Ok(Bitmap::new(path, image, filter, wrap, to_uv))
    }

    pub fn image(&self) -> &Image {
        &self.image
    }
    pub fn mean(&self) -> Rgb {
        self.mean
    }
    pub fn max(&self) -> Rgb {
        self.max
    }

    fn fetch(&self, x: i64, y: i64) -> Rgb {
        let (w, h) = (self.image.width as i64, self.image.height as i64);
        let x = self.wrap.wrap(x, w);
        let y = self.wrap.wrap(y, h);
        self.image.texels[(y * w + x) as usize]
    }

    pub fn eval(&self, uv: Vec2) -> Rgb {
        let uv = self.to_uv.apply(uv);
        if !uv.is_finite() {
            return Rgb::ZERO;
        }
        let res = Vec2::new(self.image.width as f32, self.image.height as f32);
        // Far-out uvs carry no sub-texel precision anyway; bounding them keeps the integer
        // texel arithmetic below from overflowing.
        let uv = uv.clamp(Vec2::splat(-1e12), Vec2::splat(1e12));
        match self.filter {
            FilterType::Nearest => {
                let p = (uv * res).floor();
                self.fetch(p.x as i64, p.y as i64)
            }
            FilterType::Bilinear => {
                let p = uv * res - Vec2::splat(0.5);
                let p0 = p.floor();
                let w1 = p - p0;
                let w0 = Vec2::ONE - w1;
                let (x, y) = (p0.x as i64, p0.y as i64);
                let top = self.fetch(x, y) * w0.x + self.fetch(x + 1, y) * w1.x;
                let bottom = self.fetch(x, y + 1) * w0.x + self.fetch(x + 1, y + 1) * w1.x;
                top * w0.y + bottom * w1.y
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_description::Value;
    use crate::textures::test_util::*;

    fn tiny(filter: FilterType, wrap: WrapMode) -> Bitmap {
        // 2×2: top row 0, 1; bottom row 2, 3 (red channel), green = 10 × red.
        let texels = [0.0, 1.0, 2.0, 3.0]
            .iter()
            .map(|&v| Rgb::new(v, 10.0 * v, 0.0))
            .collect();
        let image = Image {
            width: 2,
            height: 2,
            texels,
        };
        Bitmap::new(
            "tiny".into(),
            Arc::new(image),
            filter,
            wrap,
            UvTransform::IDENTITY,
        )
    }

    #[test]
    fn wrap_modes_map_indices() {
        let n = 3;
        let got: Vec<i64> = (-4..7).map(|i| WrapMode::Repeat.wrap(i, n)).collect();
        assert_eq!(got, [2, 0, 1, 2, 0, 1, 2, 0, 1, 2, 0]);
        let got: Vec<i64> = (-4..7).map(|i| WrapMode::Mirror.wrap(i, n)).collect();
        assert_eq!(got, [2, 2, 1, 0, 0, 1, 2, 2, 1, 0, 0]);
        let got: Vec<i64> = (-4..7).map(|i| WrapMode::Clamp.wrap(i, n)).collect();
        assert_eq!(got, [0, 0, 0, 0, 0, 1, 2, 2, 2, 2, 2]);
        for mode in [WrapMode::Repeat, WrapMode::Mirror, WrapMode::Clamp] {
            for i in [i64::MIN, i64::MAX] {
                assert!((0..n).contains(&mode.wrap(i, n)));
            }
        }
    }

    #[test]
    fn extreme_uvs_do_not_panic() {
        for wrap in [WrapMode::Repeat, WrapMode::Mirror, WrapMode::Clamp] {
            for filter in [FilterType::Bilinear, FilterType::Nearest] {
                let b = tiny(filter, wrap);
                for uv in [
                    Vec2::splat(1e30),
                    Vec2::splat(-1e30),
                    Vec2::new(f32::NAN, 0.0),
                ] {
                    assert!(b.eval(uv).is_finite());
                }
            }
        }
    }

    #[test]
    fn nearest_lookup_follows_rows_from_the_top() {
        let b = tiny(FilterType::Nearest, WrapMode::Repeat);
        assert_eq!(b.eval(Vec2::new(0.25, 0.25)).r(), 0.0);
        assert_eq!(b.eval(Vec2::new(0.75, 0.25)).r(), 1.0);
        assert_eq!(b.eval(Vec2::new(0.25, 0.75)).r(), 2.0);
        assert_eq!(b.eval(Vec2::new(0.75, 0.75)).r(), 3.0);
        assert_eq!(b.eval(Vec2::new(1.25, -0.25)).r(), 2.0);
    }

    #[test]
    fn bilinear_interpolates_between_texel_centres() {
        let b = tiny(FilterType::Bilinear, WrapMode::Clamp);
        // Texel centres give exact values.
        assert!((b.eval(Vec2::new(0.25, 0.25)).r() - 0.0).abs() < 1e-6);
        assert!((b.eval(Vec2::new(0.75, 0.75)).r() - 3.0).abs() < 1e-6);
        // Centre of the image: average of all four.
        let c = b.eval(Vec2::new(0.5, 0.5));
        assert!((c.r() - 1.5).abs() < 1e-6 && (c.g() - 15.0).abs() < 1e-5);
        // Clamp: beyond the left edge stays at the edge column.
        assert!((b.eval(Vec2::new(0.0, 0.25)).r() - 0.0).abs() < 1e-6);
        // Repeat: at u = 0 the left and right columns blend half and half.
        let r = tiny(FilterType::Bilinear, WrapMode::Repeat);
        assert!((r.eval(Vec2::new(0.0, 0.25)).r() - 0.5).abs() < 1e-6);
        // Mirror: at u = 0 the edge texel meets its own mirror image.
        let m = tiny(FilterType::Bilinear, WrapMode::Mirror);
        assert!((m.eval(Vec2::new(0.0, 0.25)).r() - 0.0).abs() < 1e-6);
        assert!((m.eval(Vec2::new(-0.25, 0.25)).r() - 0.0).abs() < 1e-6);
        assert!((m.eval(Vec2::new(-0.75, 0.25)).r() - 1.0).abs() < 1e-6);
        assert_eq!(b.mean(), Rgb::new(1.5, 15.0, 0.0));
        assert_eq!(b.max(), Rgb::new(3.0, 30.0, 0.0));
    }

    #[test]
    fn to_uv_is_applied_before_lookup() {
        let mut b = tiny(FilterType::Nearest, WrapMode::Repeat);
        b.to_uv = UvTransform {
            rows: [[1.0, 0.0, 0.5], [0.0, 1.0, 0.0]],
        };
        assert_eq!(b.eval(Vec2::new(0.25, 0.25)).r(), 1.0);
    }

    fn temp_path(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("lightcuts-tex-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    #[test]
    fn eight_bit_png_is_srgb_decoded_unless_raw() {
        let path = temp_path("srgb.png");
        let img = image::RgbImage::from_fn(2, 1, |x, _| {
            if x == 0 {
                image::Rgb([0, 128, 255])
            } else {
                image::Rgb([10, 200, 64])
            }
        });
        img.save(&path).unwrap();
        let d = Diagnostics::new(true);
        let lin = Image::load(&path, false, &d).unwrap();
        let t = lin.texel(0, 0);
        assert_eq!(t.r(), 0.0);
        assert!((t.g() - 0.215861).abs() < 1e-5, "{t:?}");
        assert!((t.b() - 1.0).abs() < 1e-6);
        let t = lin.texel(1, 0);
        assert!((t.r() - 10.0 / 255.0 / 12.92).abs() < 1e-6);
        let raw = Image::load(&path, true, &d).unwrap();
        assert!((raw.texel(0, 0).g() - 128.0 / 255.0).abs() < 1e-6);
    }

    #[test]
    fn missing_and_corrupt_images_name_the_file_and_element() {
        let d = Diagnostics::new(false);
        let missing = temp_path("does-not-exist.png");
        let p = with(
            plugin("texture", "bitmap"),
            "filename",
            Value::String(missing.display().to_string()),
        );
        let e = Bitmap::from_plugin(&p, &d).unwrap_err().to_string();
        assert!(e.contains("does-not-exist.png"), "{e}");
        assert!(e.contains("test.xml") && e.contains("bitmap"), "{e}");

        let corrupt = temp_path("corrupt.png");
        let mut bytes = b"\x89PNG\r\n\x1a\n".to_vec();
        bytes.extend_from_slice(&[0u8; 40]);
        std::fs::write(&corrupt, bytes).unwrap();
        let e = Image::load(&corrupt, false, &d).unwrap_err().to_string();
        assert!(e.contains("corrupt.png"), "{e}");
    }

    #[test]
    fn absurd_sizes_are_refused_before_decoding() {
        // A valid PNG header claiming 65535 × 65535 pixels (> 2^28), with no data.
        let path = temp_path("huge.png");
        let mut ihdr = Vec::new();
        ihdr.extend_from_slice(b"IHDR");
        ihdr.extend_from_slice(&65535u32.to_be_bytes());
        ihdr.extend_from_slice(&65535u32.to_be_bytes());
        ihdr.extend_from_slice(&[8, 2, 0, 0, 0]);
        let crc = crc32(&ihdr);
        let mut bytes = b"\x89PNG\r\n\x1a\n".to_vec();
        bytes.extend_from_slice(&13u32.to_be_bytes());
        bytes.extend_from_slice(&ihdr);
        bytes.extend_from_slice(&crc.to_be_bytes());
        for chunk in [&b"IDAT"[..], &b"IEND"[..]] {
            bytes.extend_from_slice(&0u32.to_be_bytes());
            bytes.extend_from_slice(chunk);
            bytes.extend_from_slice(&crc32(chunk).to_be_bytes());
        }
        std::fs::write(&path, bytes).unwrap();
        let e = Image::load(&path, false, &Diagnostics::new(false))
            .unwrap_err()
            .to_string();
        assert!(e.contains("huge.png") && e.contains("2^28"), "{e}");
    }

    fn crc32(data: &[u8]) -> u32 {
        let mut crc = 0xffff_ffffu32;
        for &b in data {
            crc ^= b as u32;
            for _ in 0..8 {
                crc = if crc & 1 == 1 {
                    (crc >> 1) ^ 0xedb8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }

    #[test]
    fn non_finite_texels_become_zero_with_a_warning() {
        let path = temp_path("nan.exr");
        let img = image::Rgb32FImage::from_fn(2, 2, |x, y| {
            if x == 1 && y == 0 {
                image::Rgb([f32::NAN, 1.0, f32::INFINITY])
            } else {
                image::Rgb([0.5, 2.0, 4.0])
            }
        });
        DynamicImage::ImageRgb32F(img).save(&path).unwrap();
        let mut d = Diagnostics::new(false);
        d.quiet = true;
        let im = Image::load(&path, false, &d).unwrap();
        assert_eq!(im.texel(1, 0), Rgb::new(0.0, 1.0, 0.0));
        // Float images stay linear (no sRGB decode) and keep values above 1.
        assert_eq!(im.texel(0, 1), Rgb::new(0.5, 2.0, 4.0));
        assert_eq!(d.warnings().len(), 1);
        assert!(d.warnings()[0].contains("nan.exr"));
        assert!(Image::load(&path, false, &Diagnostics::new(true)).is_err());
    }

    #[test]
    fn loads_real_scene_textures() {
        let Some(dir) = scenes_dir() else { return };
        let d = Diagnostics::new(false);
        let tex = dir.join("mitsuba3-test-scenes-with-refs/common/textures");
        for name in [
            "carrot.png",
            "wood.jpg",
            "flower.bmp",
            "leaf_mask.png",
            "museum.exr",
        ] {
            let path = tex.join(name);
            if !path.exists() {
                println!("skipping {}: not found", path.display());
                continue;
            }
            let p = with(
                plugin("texture", "bitmap"),
                "filename",
                Value::String(path.display().to_string()),
            );
            let b = Bitmap::from_plugin(&p, &d).unwrap();
            let im = b.image();
            assert!(im.width > 1 && im.height > 1, "{name}");
            assert_eq!(im.texels.len(), (im.width * im.height) as usize);
            assert!(
                b.mean().is_finite() && b.mean().max_component() > 0.0,
                "{name}"
            );
            let m = b.max();
            let v = b.eval(Vec2::new(0.37, 0.61));
            assert!((0..3).all(|c| v.0[c] <= m.0[c] + 1e-5), "{name}");
            if !name.ends_with(".exr") {
                assert!(m.max_component() <= 1.0 + 1e-6, "{name}");
            }
        }
        let hdr_root = dir.join("envmaps-hdr");
        let mut hdrs = Vec::new();
        find_ext(&hdr_root, "hdr", &mut hdrs);
        hdrs.sort();
        for path in hdrs.iter().take(2) {
            let im = Image::load(path, false, &d).unwrap();
            assert!(im.width > 1 && im.height > 1);
            assert!(im.texels.iter().all(|t| t.is_finite()));
        }
    }

    #[test]
    fn the_same_file_is_decoded_once() {
        let path = temp_path("shared.png");
        image::RgbImage::from_pixel(3, 2, image::Rgb([50, 60, 70]))
            .save(&path)
            .unwrap();
        let d = Diagnostics::new(false);
        let a = Image::load_shared(&path, false, &d).unwrap();
        let b = Image::load_shared(&path, false, &d).unwrap();
        assert!(Arc::ptr_eq(&a, &b));
        let raw = Image::load_shared(&path, true, &d).unwrap();
        assert!(!Arc::ptr_eq(&a, &raw));
        assert!(raw.texel(0, 0).r() > a.texel(0, 0).r());
    }

    fn find_ext(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                find_ext(&p, ext, out);
            } else if p.extension().and_then(|e| e.to_str()) == Some(ext) {
                out.push(p);
            }
        }
    }
}
