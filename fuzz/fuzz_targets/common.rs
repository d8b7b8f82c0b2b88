//! Shared helper: the loaders take paths, so each input is written to a per-process file.
#![allow(dead_code)]

use std::path::PathBuf;

/// Writes `data` to `<tmp>/lightcuts-fuzz-<pid>/input.<ext>` and returns the path.
pub fn write_input(data: &[u8], ext: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lightcuts-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(format!("input.{ext}"));
    std::fs::write(&path, data).expect("write input");
    path
}

/// Every error a user sees must name the file.
pub fn check_err<T>(r: lightcuts::Result<T>, path: &std::path::Path) {
    if let Err(e) = r {
        let msg = e.to_string();
        let name = path.file_name().unwrap().to_string_lossy();
        assert!(msg.contains(&*name), "error does not name the file: {msg}");
    }
}
