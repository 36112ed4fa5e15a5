//! Files: rig settings (TOML), measured or input data (CSV), outputs (CSV). The formats are
//! those of `docs/formats.md`. Every error names the file and
//! the line or key; every output file is written whole or not at all.

pub mod data;
pub mod output;
pub mod rig;

use std::fmt;
use std::path::{Path, PathBuf};

/// `x` for people to read: at most 15 significant digits (every f64 has them exact), trailing
/// zeros dropped, plain between 1e-3 and 1e6 and in exponent form outside. So a computed
/// 1.1310000000000001e-4 (1.131 cm^2 in m^2) reads `1.131e-4`, while every value given in a
/// file or on a command line, which has fewer digits, reads exactly as it was written.
pub fn short_number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let exponent_form = format!("{x:.14e}");
    let (mantissa, exponent) = exponent_form.split_once('e').expect("exponent form");
    let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
    let exponent: i32 = exponent.parse().expect("an integer exponent");
    if (-3..6).contains(&exponent) {
        let value: f64 = format!("{mantissa}e{exponent}").parse().expect("a number");
        let fraction_digits = mantissa.split_once('.').map_or(0, |(_, f)| f.len() as i32);
        let decimals = (fraction_digits - exponent).max(0);
        format!("{value:.*}", decimals as usize)
    } else {
        format!("{mantissa}e{exponent}")
    }
}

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

/// Checks, before a run, that `path` can be written: its folder exists and takes a file, and
/// `path` is not a folder. So a bad `--output` or `--plot` fails at once with one line, not
/// after the run (and not after another output was written). `flag` names the option.
pub fn check_output_path(flag: &str, path: &Path) -> Result<(), OutputPathError> {
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let fail = |why: String| {
        Err(OutputPathError {
            flag: flag.to_string(),
            path: path.to_path_buf(),
            why,
        })
    };
    if path.is_dir() {
        return fail("is a folder, not a file".into());
    }
    if !folder.is_dir() {
        return fail(format!(
            "the folder {} does not exist (create it first)",
            folder.display()
        ));
    }
    if path.file_name().is_none() {
        return fail("not a file name".into());
    }
    match probe(folder) {
        Ok(()) => Ok(()),
        Err(e) => fail(format!("cannot write in {}: {e}", folder.display())),
    }
}

/// An output path or folder a run could not write, found before the run: the option, its
/// value, and why.
#[derive(Debug, thiserror::Error)]
#[error("{flag} {}: {why}", path.display())]
pub struct OutputPathError {
    pub flag: String,
    pub path: PathBuf,
    pub why: String,
}

/// Whether a file can be made in `folder` (made and removed at once).
fn probe(folder: &Path) -> std::io::Result<()> {
    let probe = folder.join(format!(".wrist-probe-{}", std::process::id()));
    std::fs::File::create(&probe)?;
    std::fs::remove_file(&probe)
}

/// Checks, before a run, that `dir` is a folder files can be written in, making it when it
/// is missing. `flag` names the option.
pub fn prepare_output_dir(flag: &str, dir: &Path) -> Result<(), OutputPathError> {
    let fail = |why: String| OutputPathError {
        flag: flag.to_string(),
        path: dir.to_path_buf(),
        why,
    };
    std::fs::create_dir_all(dir).map_err(|e| fail(format!("cannot create the folder: {e}")))?;
    probe(dir).map_err(|e| fail(format!("cannot write in it: {e}")))
}

/// Writes `path` atomically: `write` fills a temporary file beside it, which replaces
/// `path` only when `write` succeeded. On failure `path` is untouched and no temporary file
/// is left.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<(), FileError> {
    filled_beside(path, ".partial", |temporary| {
        let written = (|| {
            let mut buffered = std::io::BufWriter::new(temporary.as_file_mut());
            write(&mut buffered)?;
            buffered
                .into_inner()
                .map_err(|e| e.into_error())?
                .sync_all()
        })();
        written.map_err(|e| cannot_write(path, e))
    })
}

/// Runs `draw` on a temporary PNG beside `file` (plotters takes the format from the
/// extension) and moves it to `file` only when drawing succeeded: a failed plot leaves
/// neither a partial `file` nor the temporary behind.
pub fn drawn_atomically(
    file: &Path,
    draw: impl FnOnce(&Path) -> Result<(), FileError>,
) -> Result<(), FileError> {
    filled_beside(file, ".partial.png", |temporary| {
        draw(temporary.path()).map_err(|e| FileError {
            path: file.to_path_buf(),
            ..e
        })
    })
}

/// `fill` on a temporary file beside `path` (named after it with `suffix`), persisted as
/// `path` when `fill` succeeds; removed otherwise (`tempfile` drops it).
fn filled_beside(
    path: &Path,
    suffix: &str,
    fill: impl FnOnce(&mut tempfile::NamedTempFile) -> Result<(), FileError>,
) -> Result<(), FileError> {
    let mut temporary = temporary_beside(path, suffix).map_err(|e| cannot_write(path, e))?;
    fill(&mut temporary)?;
    temporary
        .persist(path)
        .map_err(|e| cannot_write(path, e.error))?;
    Ok(())
}

/// The error of a write to `path` that failed with `e`.
fn cannot_write(path: &Path, e: std::io::Error) -> FileError {
    FileError::new(path, Location::File, format!("cannot write: {e}"))
}

/// A temporary file in `path`'s folder, named after it with `suffix`; removed when dropped
/// unless persisted (`tempfile`).
fn temporary_beside(path: &Path, suffix: &str) -> std::io::Result<tempfile::NamedTempFile> {
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = path.file_name().map_or_else(
        || "output".to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(suffix)
        .tempfile_in(folder)
}

#[cfg(test)]
mod tests {
    use super::short_number;

    #[test]
    fn short_numbers_drop_the_binary_noise_and_keep_what_was_written() {
        assert_eq!(short_number(1.131e-4 * (1.0 + f64::EPSILON)), "1.131e-4");
        assert_eq!(short_number(1.131 * 1e-4), "1.131e-4");
        assert_eq!(short_number(0.1 + 0.2), "0.3");
        assert_eq!(short_number(2.15), "2.15");
        assert_eq!(short_number(14.0), "14");
        assert_eq!(short_number(-0.005), "-0.005");
        assert_eq!(short_number(588399.0), "588399");
        assert_eq!(short_number(1e6), "1e6");
        assert_eq!(short_number(98066.5), "98066.5");
        assert_eq!(short_number(5.089e-8), "5.089e-8");
        assert_eq!(short_number(0.0), "0");
        assert_eq!(short_number(f64::INFINITY), "inf");
        assert_eq!(short_number(123456.789), "123456.789");
        for x in [2.15, 5.089e-8, 1e300, -3.25e-7, 0.001, 999999.0] {
            assert_eq!(short_number(x).parse::<f64>().unwrap(), x, "{x}");
        }
    }
}
