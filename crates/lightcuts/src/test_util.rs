//! Helpers shared by the library's unit tests.

use std::path::PathBuf;

/// The public test scenes (`LIGHTCUTS_SCENES`, default `../shared/scenes` beside the repo),
/// or `None` after saying so when the folder is absent, so that such tests skip.
pub fn scenes_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("LIGHTCUTS_SCENES")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/scenes")
        });
    if dir.is_dir() {
        Some(dir)
    } else {
        println!(
            "skipping: scenes folder {} not found (set LIGHTCUTS_SCENES)",
            dir.display()
        );
        None
    }
}
