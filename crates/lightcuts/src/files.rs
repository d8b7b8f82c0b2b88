//! Reading the files a scene names. Only regular files are read: a scene (or a command line)
//! naming `/dev/zero`, a FIFO or a directory would otherwise read forever, run out of memory or
//! fail with a confusing message.

use std::path::Path;

use crate::error::{Error, Result};

/// Errors unless `path` is a regular file (symlinks are followed).
pub fn ensure_regular(path: &Path) -> Result<()> {
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
    if meta.is_file() {
        Ok(())
    } else {
        Err(Error::format(path, "not a regular file"))
    }
}

/// Reads a whole regular file.
pub fn read(path: &Path) -> Result<Vec<u8>> {
    ensure_regular(path)?;
    std::fs::read(path).map_err(|e| Error::io(path, e))
}

/// Reads a whole regular file as UTF-8 text.
pub fn read_to_string(path: &Path) -> Result<String> {
    ensure_regular(path)?;
    std::fs::read_to_string(path).map_err(|e| Error::io(path, e))
}

/// No image format packs more than about 16k samples into a byte (1-bit PNG or a constant EXR
/// at deflate's best ratio), so a small file claiming a huge image is corrupt: refuse it
/// rather than allocate gigabytes for it (a 397-byte EXR asked for 2.3 GB). `claim` describes
/// the size for the message.
pub fn ensure_plausible_size(path: &Path, samples: u128, claim: &str) -> Result<()> {
    let file_len = std::fs::metadata(path).map_or(u64::MAX, |m| m.len());
    if samples > 1 << 16 && samples / 16384 > file_len as u128 {
        return Err(Error::format(
            path,
            format!("{claim}, more than its {file_len} bytes can hold"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_devices_and_directories() {
        for p in ["/dev/zero", "/dev/null", "/"] {
            let p = Path::new(p);
            // Only what really is not a regular file here (a sandbox may replace /dev/null).
            if std::fs::metadata(p).is_ok_and(|m| !m.is_file()) {
                let e = read(p).unwrap_err().to_string();
                assert!(e.contains("not a regular file"), "{e}");
                assert!(e.contains(&p.display().to_string()), "{e}");
            }
        }
        let e = read_to_string(Path::new("/nonexistent/x.xml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("/nonexistent/x.xml"), "{e}");
    }
}
