//! Atomic file replacement: readers (and a crash mid-write) never see a half-written image.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// `.<name>.tmp-<pid>` beside `path`, so that the final rename stays on one file system.
fn temp_path(path: &Path) -> Result<PathBuf> {
    let name = path
        .file_name()
        .ok_or_else(|| Error::format(path, "not a file name"))?;
    let tmp = format!(".{}.tmp-{}", name.to_string_lossy(), std::process::id());
    Ok(path.with_file_name(tmp))
}

/// Calls `write` with a temporary path, then renames the result over `path`. On error the
/// temporary file is removed and an existing `path` stays untouched.
pub fn write_atomic(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let tmp = temp_path(path)?;
    let result =
        write(&tmp).and_then(|()| std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e)));
    if result.is_err() {
        // The temporary file may not exist; nothing more to report then.
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("lightcuts-atomic-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).ok();
        dir
    }

    #[test]
    fn failure_leaves_target_and_no_temporary() {
        let dir = scratch("fail");
        let target = dir.join("out.bin");
        std::fs::write(&target, b"old").ok();
        let r = write_atomic(&target, |tmp| {
            std::fs::write(tmp, b"partial").map_err(|e| Error::io(tmp, e))?;
            Err(Error::format(tmp, "encoder failed"))
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read(&target).ok().as_deref(), Some(&b"old"[..]));
        let left: Vec<_> = std::fs::read_dir(&dir)
            .into_iter()
            .flatten()
            .flatten()
            .collect();
        assert_eq!(left.len(), 1, "{left:?}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn success_replaces_target() {
        let dir = scratch("ok");
        let target = dir.join("out.bin");
        std::fs::write(&target, b"old").ok();
        let r = write_atomic(&target, |tmp| {
            std::fs::write(tmp, b"new").map_err(|e| Error::io(tmp, e))
        });
        assert!(r.is_ok());
        assert_eq!(std::fs::read(&target).ok().as_deref(), Some(&b"new"[..]));
        std::fs::remove_dir_all(&dir).ok();
    }
}
