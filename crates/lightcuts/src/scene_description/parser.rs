//! Mitsuba XML → [`Plugin`] tree. (Being written.)
use super::Plugin;
use crate::error::Result;
use std::path::{Path, PathBuf};

/// What the caller adds to the file: `-D name=value` definitions and a strictness flag.
#[derive(Clone, Debug, Default)]
pub struct ParseOptions {
    pub defines: Vec<(String, String)>,
    pub strict: bool,
    /// Extra folders searched for relative paths after the scene's own folder.
    pub search_paths: Vec<PathBuf>,
}

pub fn parse_file(
    _path: &Path,
    _opts: &ParseOptions,
    _diag: &crate::error::Diagnostics,
) -> Result<Plugin> {
    Err(crate::error::Error::Other(
        "XML parser not yet written".into(),
    ))
}

pub fn parse_str(
    _xml: &str,
    _base: &Path,
    _opts: &ParseOptions,
    _diag: &crate::error::Diagnostics,
) -> Result<Plugin> {
    Err(crate::error::Error::Other(
        "XML parser not yet written".into(),
    ))
}
