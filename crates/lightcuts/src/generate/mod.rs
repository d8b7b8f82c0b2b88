//! Benchmark scene generators: deterministic (seeded) Mitsuba 3 XML scenes with thousands to
//! millions of lights, which both this crate and Mitsuba 3 load.
//!
//! The output is streamed through a `BufWriter` with compactly formatted numbers (positions to
//! 0.1 mm, intensities to 4 significant digits), so a million point lights take about a second
//! and ~150 MB. Randomness comes from a SplitMix64 stream per light, keyed by (seed, kind,
//! index): the same options always give the same bytes, independent of the renderer's own
//! samplers, and a light can be regenerated from its index (used to normalise total power in a
//! first pass without holding all lights in memory).

mod room;
mod xml;

pub use room::{write_room, LightKind, RoomOptions, RoomSummary, MAX_LIGHTS};

/// The largest `--lights` the room accepts, for argument parsers.
pub const fn room_max_lights() -> u64 {
    MAX_LIGHTS as u64
}

use std::io::{BufWriter, Write};
use std::path::Path;

use crate::error::{Error, Result};

/// Writes a generated room to `path` (through a temporary file beside it, renamed at the end, so
/// a failed write never leaves half a scene). Errors name the file.
pub fn write_room_file(path: &Path, opts: &RoomOptions) -> Result<RoomSummary> {
    opts.validate()?;
    let mut summary = None;
    crate::film::write_atomic(path, |tmp| {
        let file = std::fs::File::create(tmp).map_err(|e| Error::io(path, e))?;
        let mut w = BufWriter::with_capacity(1 << 20, file);
        summary = Some(write_room(&mut w, opts).map_err(|e| Error::io(path, e))?);
        w.flush().map_err(|e| Error::io(path, e))?;
        Ok(())
    })?;
    summary.ok_or_else(|| Error::Other(format!("{}: nothing written", path.display())))
}

/// SplitMix64 (Steele et al. 2014): tiny, fast, and good enough for placing lights.
#[derive(Clone, Debug)]
pub(crate) struct Rng(u64);

fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    /// An independent stream for (seed, stream).
    pub(crate) fn new(seed: u64, stream: u64) -> Self {
        Rng(mix64(
            seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ mix64(stream.wrapping_add(0x632B_E59B)),
        ))
    }

    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        mix64(self.0)
    }

    /// Uniform in [0, 1).
    pub(crate) fn f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [a, b).
    pub(crate) fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.f64()
    }

    /// Uniform index in 0..n (n > 0).
    pub(crate) fn index(&mut self, n: usize) -> usize {
        ((self.f64() * n as f64) as usize).min(n - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rng_streams_are_deterministic_and_distinct() {
        let a: Vec<u64> = (0..4).map(|_| Rng::new(1, 2).next_u64()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        assert_ne!(Rng::new(1, 2).next_u64(), Rng::new(1, 3).next_u64());
        assert_ne!(Rng::new(1, 2).next_u64(), Rng::new(2, 2).next_u64());
        let mut r = Rng::new(7, 0);
        let mean = (0..10_000).map(|_| r.f64()).sum::<f64>() / 10_000.0;
        assert!((mean - 0.5).abs() < 0.02, "{mean}");
    }
}
