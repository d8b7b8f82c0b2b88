//! Errors and warnings. Every message a user sees names the file, and where known the line and
//! the element, as compilers do: `scene.xml:12:5: <shape type="ply">: ...`.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// A place in a scene file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    pub file: Arc<PathBuf>,
    pub line: u32,
    pub col: u32,
}

impl Location {
    pub fn new(file: Arc<PathBuf>, line: u32, col: u32) -> Self {
        Location { file, line, col }
    }
    /// A location naming only a file (line 0 is not printed).
    pub fn file(path: &Path) -> Self {
        Location {
            file: Arc::new(path.to_path_buf()),
            line: 0,
            col: 0,
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}", self.file.display())
        } else {
            write!(f, "{}:{}:{}", self.file.display(), self.line, self.col)
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Something wrong in a scene description, at a known place.
    #[error("{loc}: {msg}")]
    Scene { loc: Location, msg: String },
    /// Something wrong inside a data file (mesh, image), `detail` says where in it.
    #[error("{}: {msg}", path.display())]
    Format { path: PathBuf, msg: String },
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A warning promoted to an error by `--strict`.
    #[error("{0} (an error because of --strict)")]
    Strict(String),
    #[error("{0}")]
    Other(String),
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    pub fn scene(loc: &Location, msg: impl Into<String>) -> Self {
        Error::Scene {
            loc: loc.clone(),
            msg: msg.into(),
        }
    }
    pub fn format(path: &Path, msg: impl Into<String>) -> Self {
        Error::Format {
            path: path.to_path_buf(),
            msg: msg.into(),
        }
    }
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        Error::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Collects warnings while loading and rendering. With `strict`, the first warning becomes an
/// error instead. Warnings are also printed to stderr as they happen unless `quiet`.
#[derive(Debug, Default)]
pub struct Diagnostics {
    pub strict: bool,
    pub quiet: bool,
    warnings: Mutex<Vec<String>>,
}

impl Diagnostics {
    pub fn new(strict: bool) -> Self {
        Diagnostics {
            strict,
            quiet: false,
            warnings: Mutex::new(Vec::new()),
        }
    }
    /// Records a warning; returns `Err` under `--strict`, so callers write `diag.warn(..)?`.
    pub fn warn(&self, msg: impl Into<String>) -> Result<()> {
        let msg = msg.into();
        if self.strict {
            return Err(Error::Strict(msg));
        }
        if !self.quiet {
            eprintln!("warning: {msg}");
        }
        self.warnings
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(msg);
        Ok(())
    }
    pub fn warn_at(&self, loc: &Location, msg: impl fmt::Display) -> Result<()> {
        self.warn(format!("{loc}: {msg}"))
    }
    pub fn warnings(&self) -> Vec<String> {
        self.warnings
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }
}
