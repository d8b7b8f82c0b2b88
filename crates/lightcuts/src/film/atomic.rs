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
///
/// A `path` that exists but is not a regular file (`/dev/null`, a FIFO, `/dev/stdout`) is
/// written into, not replaced: renaming over it would swap a device node for a plain file
/// (as root, that breaks `/dev/null` for the whole machine). A directory is an error.
pub fn write_atomic(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => return Err(Error::format(path, "is a directory")),
        Ok(m) if !m.is_file() => return write_through(path, write),
        _ => {}
    }
    let tmp = temp_path(path)?;
    let result =
        write(&tmp).and_then(|()| std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e)));
    if result.is_err() {
        // The temporary file may not exist; nothing more to report then.
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Writes to a temporary file in the temp directory, then copies it into the special file.
fn write_through(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let tmp = std::env::temp_dir().join(format!(
        ".lightcuts-{}.tmp-{}",
        name.unwrap_or_default(),
        std::process::id()
    ));
    let result = write(&tmp).and_then(|()| {
        let mut src = std::fs::File::open(&tmp).map_err(|e| Error::io(&tmp, e))?;
        let mut dst = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| Error::io(path, e))?;
        std::io::copy(&mut src, &mut dst).map_err(|e| Error::io(path, e))?;
        Ok(())
    });
    let _ = std::fs::remove_file(&tmp);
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

    #[test]
    fn special_files_are_written_into_not_replaced() {
        let null = Path::new("/dev/null");
        if !std::fs::metadata(null).is_ok_and(|m| !m.is_file()) {
            eprintln!("skipped: /dev/null is not a device here");
            return;
        }
        write_atomic(null, |tmp| {
            std::fs::write(tmp, b"data").map_err(|e| Error::io(tmp, e))
        })
        .unwrap();
        assert!(
            !std::fs::metadata(null).unwrap().is_file(),
            "/dev/null was replaced"
        );
        let dir = scratch("dir");
        let e = write_atomic(&dir, |_| Ok(())).unwrap_err().to_string();
        assert!(e.contains("is a directory"), "{e}");
    }
}
