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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_devices_and_directories() {
        for p in ["/dev/zero", "/dev/null", "/"] {
            let p = Path::new(p);
            if p.exists() {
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
