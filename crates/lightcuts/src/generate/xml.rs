//! Compact number formatting for generated XML, without allocating per number.

use std::fmt::{self, Display, Write as _};

/// A fixed 64-byte buffer implementing `fmt::Write` (numbers never need more).
struct Buf {
    b: [u8; 64],
    n: usize,
}

impl Buf {
    fn new() -> Self {
        Buf { b: [0; 64], n: 0 }
    }
    fn as_str(&self) -> &str {
        // Only ASCII from the float formatter goes in.
        std::str::from_utf8(&self.b[..self.n]).unwrap_or("0")
    }
}

impl fmt::Write for Buf {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let end = self.n + s.len();
        if end > self.b.len() {
            return Err(fmt::Error);
        }
        self.b[self.n..end].copy_from_slice(s.as_bytes());
        self.n = end;
        Ok(())
    }
}

/// Drops trailing zeros of a fixed-point number ("1.2500" → "1.25", "3.0000" → "3", "-0" → "0").
fn trim(s: &str) -> &str {
    let t = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    };
    if t == "-0" || t.is_empty() {
        "0"
    } else {
        t
    }
}

/// At most 4 decimals, trailing zeros dropped: for positions and sizes in metres, angles.
pub(crate) struct F(pub f64);

impl Display for F {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut b = Buf::new();
        write!(b, "{:.4}", self.0)?;
        f.write_str(trim(b.as_str()))
    }
}

/// 4 significant digits: fixed point for 1e-3 ≤ |x| < 1e5, else `1.234e-5` (which Mitsuba and our
/// parser both read). For intensities and radiances, which scale as 1/N.
pub(crate) struct S(pub f64);

impl Display for S {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() {
            return f.write_str("0");
        }
        let mut b = Buf::new();
        write!(b, "{:.3e}", x)?;
        let s = b.as_str();
        let (mant, exp) = s.split_once('e').unwrap_or((s, "0"));
        let e: i32 = exp.parse().unwrap_or(0);
        if (-3..5).contains(&e) {
            let mut c = Buf::new();
            write!(c, "{:.*}", (3 - e).max(0) as usize, x)?;
            f.write_str(trim(c.as_str()))
        } else {
            f.write_str(trim(mant))?;
            write!(f, "e{e}")
        }
    }
}

/// Three comma-separated numbers (a colour or a point).
pub(crate) struct S3(pub [f64; 3]);

impl Display for S3 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{},{},{}", S(self.0[0]), S(self.0[1]), S(self.0[2]))
    }
}

pub(crate) struct F3(pub [f64; 3]);

impl Display for F3 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{},{},{}", F(self.0[0]), F(self.0[1]), F(self.0[2]))
    }
}

/// `s` as XML attribute text (a file path may hold `&`, `<` or quotes).
pub(super) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_is_compact() {
        assert_eq!(F(1.25).to_string(), "1.25");
        assert_eq!(F(3.0).to_string(), "3");
        assert_eq!(F(-0.00001).to_string(), "0");
        assert_eq!(F(2.123456).to_string(), "2.1235");
        assert_eq!(F(-90.0).to_string(), "-90");
    }

    #[test]
    fn significant_digits_keep_small_values() {
        assert_eq!(S(0.5).to_string(), "0.5");
        assert_eq!(S(16.0).to_string(), "16");
        assert_eq!(S(0.0123456).to_string(), "0.01235");
        assert_eq!(S(1.6e-5).to_string(), "1.6e-5");
        assert_eq!(S(1.23456e-7).to_string(), "1.235e-7");
        assert_eq!(S(123456.0).to_string(), "1.235e5");
        assert_eq!(S(0.0).to_string(), "0");
        for x in [1.6e-5, 0.0123456, 3.3, 4321.9, 2.5e7] {
            let back: f64 = S(x).to_string().parse().unwrap();
            assert!((back / x - 1.0).abs() < 5e-4, "{x} -> {back}");
        }
    }
}
