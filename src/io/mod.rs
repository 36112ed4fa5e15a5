//! Files: rig settings (TOML), measured or input data (CSV), outputs (CSV). The formats are
//! those of `docs/formats.md`. Every error names the file and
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

/// The longest line a data file may have: a row of every FMU variable is under 2 KiB, so a
/// longer line is not data (a binary file, a file without line breaks) and is refused before
/// it is buffered whole.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// The error a [`LineLimited`] reader gives, with the 1-based number of the offending line.
#[derive(Debug)]
pub struct LineTooLong(pub usize);

impl fmt::Display for LineTooLong {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "line {} is longer than {} bytes: not a data file",
            self.0, MAX_LINE_BYTES
        )
    }
}

impl std::error::Error for LineTooLong {}

/// A reader that fails with [`LineTooLong`] as soon as a line exceeds [`MAX_LINE_BYTES`].
pub struct LineLimited<R> {
    inner: R,
    line: usize,
    line_bytes: usize,
}

impl<R> LineLimited<R> {
    pub fn new(inner: R) -> Self {
        Self {
            inner,
            line: 1,
            line_bytes: 0,
        }
    }
}

impl<R: std::io::Read> std::io::Read for LineLimited<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        for &byte in &buf[..n] {
            if byte == b'\n' {
                self.line += 1;
                self.line_bytes = 0;
            } else {
                self.line_bytes += 1;
                if self.line_bytes > MAX_LINE_BYTES {
                    return Err(std::io::Error::new(
                        std::io::ErrorKind::InvalidData,
                        LineTooLong(self.line),
                    ));
                }
            }
        }
        Ok(n)
    }
}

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
