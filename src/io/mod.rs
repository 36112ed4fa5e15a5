//! Files: rig settings (TOML), measured or input data (CSV), outputs (CSV). The formats are
//! those of `shared/formats.md`, documented in the README. Every error names the file and
//! the line or key; every output file is written whole or not at all.

pub mod data;
pub mod output;
pub mod rig;

use std::fmt;
use std::path::{Path, PathBuf};

/// Where in a file an error is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Location {
    File,
    Line(usize),
    Key(String),
}

/// An error in a file the user gave, with where it is and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileError {
    pub path: PathBuf,
    pub location: Location,
    pub message: String,
}

impl FileError {
    pub fn new(path: &Path, location: Location, message: impl Into<String>) -> Self {
        Self {
            path: path.to_path_buf(),
            location,
            message: message.into(),
        }
    }
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = self.path.display();
        match &self.location {
            Location::File => write!(f, "{path}: {}", self.message),
            Location::Line(line) => write!(f, "{path}, line {line}: {}", self.message),
            Location::Key(key) => write!(f, "{path}, key \"{key}\": {}", self.message),
        }
    }
}

impl std::error::Error for FileError {}

/// Writes `path` atomically: `write` fills a temporary file beside it, which replaces
/// `path` only when `write` succeeded. On failure `path` is untouched and no temporary file
/// is left.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<(), FileError> {
    let fail =
        |e: std::io::Error| FileError::new(path, Location::File, format!("cannot write: {e}"));
    let file_name = path
        .file_name()
        .ok_or_else(|| FileError::new(path, Location::File, "not a file name"))?;
    let mut temporary = path.to_path_buf();
    temporary.set_file_name(format!(
        ".{}.partial-{}",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let file = std::fs::File::create(&temporary)?;
        let mut buffered = std::io::BufWriter::new(file);
        write(&mut buffered)?;
        let file = buffered.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&temporary, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    result.map_err(fail)
}
