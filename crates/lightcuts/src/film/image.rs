//! A float image with named channels: the in-memory form of an EXR file.

use crate::color::Rgb;

/// An image of named float channels, row-major, top row first (as EXR).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub channels: Vec<Channel>,
}

/// One channel: `width * height` samples, row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    pub name: String,
    pub data: Vec<f32>,
}

impl Image {
    pub fn new(w: usize, h: usize) -> Self {
        Image {
            width: w,
            height: h,
            channels: Vec::new(),
        }
    }

    /// Adds a channel, replacing one of the same name. Lengths are checked when the image is
    /// written, where the error can name the file.
    pub fn add_channel(&mut self, name: &str, data: Vec<f32>) {
        match self.channels.iter_mut().find(|c| c.name == name) {
            Some(c) => c.data = data,
            None => self.channels.push(Channel {
                name: name.to_string(),
                data,
            }),
        }
    }

    pub fn channel(&self, name: &str) -> Option<&[f32]> {
        self.channels
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.data.as_slice())
    }

    /// The colour of each pixel: from `R`, `G`, `B`; else from the first layer with
    /// `<layer>.R`, `<layer>.G`, `<layer>.B` (multi-layer EXRs); else grey from a luminance
    /// channel `Y`. `None` when no such channels exist or their lengths are wrong.
    pub fn rgb(&self) -> Option<Vec<Rgb>> {
        let n = self.width * self.height;
        let full = |name: &str| self.channel(name).filter(|d| d.len() == n);
        let zip =
            |r: &[f32], g: &[f32], b: &[f32]| (0..n).map(|i| Rgb::new(r[i], g[i], b[i])).collect();
        for prefix in self.rgb_prefixes() {
            let get = |c: &str| full(&format!("{prefix}{c}"));
            if let (Some(r), Some(g), Some(b)) = (get("R"), get("G"), get("B")) {
                return Some(zip(r, g, b));
            }
        }
        let y = full("Y")?;
        Some(y.iter().map(|&v| Rgb::splat(v)).collect())
    }

    /// Channel-name prefixes that may hold colour: "" first, then each `layer.` in file order.
    fn rgb_prefixes(&self) -> Vec<String> {
        let mut out = vec![String::new()];
        for c in &self.channels {
            if let Some(prefix) = c.name.strip_suffix('R').filter(|p| p.ends_with('.')) {
                if !out.iter().any(|p| p == prefix) {
                    out.push(prefix.to_string());
                }
            }
        }
        out
    }

    /// An image with channels `R`, `G`, `B`.
    pub fn from_rgb(w: usize, h: usize, rgb: &[Rgb]) -> Self {
        let mut img = Image::new(w, h);
        for (k, name) in ["R", "G", "B"].into_iter().enumerate() {
            img.add_channel(name, rgb.iter().map(|c| c.0[k]).collect());
        }
        img
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rgb_round_trips_and_channels_replace() {
        let px = [Rgb::new(1.0, 2.0, 3.0), Rgb::new(-4.0, 5.5, 0.25)];
        let mut img = Image::from_rgb(2, 1, &px);
        assert_eq!(img.rgb().as_deref(), Some(&px[..]));
        img.add_channel("G", vec![7.0, 8.0]);
        assert_eq!(img.channels.len(), 3);
        assert_eq!(img.channel("G"), Some(&[7.0, 8.0][..]));
        assert_eq!(img.channel("A"), None);
    }

    #[test]
    fn rgb_from_layered_names_and_luminance() {
        let mut img = Image::new(1, 1);
        img.add_channel("albedo.R", vec![0.1]);
        img.add_channel("image.R", vec![1.0]);
        img.add_channel("image.G", vec![2.0]);
        img.add_channel("image.B", vec![3.0]);
        img.add_channel("albedo.G", vec![0.2]);
        // albedo lacks B, so the first complete layer wins.
        assert_eq!(img.rgb(), Some(vec![Rgb::new(1.0, 2.0, 3.0)]));

        let mut grey = Image::new(2, 1);
        grey.add_channel("Y", vec![0.5, 2.0]);
        assert_eq!(grey.rgb(), Some(vec![Rgb::splat(0.5), Rgb::splat(2.0)]));
    }

    #[test]
    fn rgb_rejects_wrong_lengths() {
        let mut img = Image::new(2, 2);
        img.add_channel("R", vec![0.0; 4]);
        img.add_channel("G", vec![0.0; 4]);
        img.add_channel("B", vec![0.0; 3]);
        assert_eq!(img.rgb(), None);
    }
}
