//! Reading a rig file: the columns, the checks, the start-up rows dropped.

use super::*;

/// One row of a rig file, SI: s, m, Pa gauge, N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    pub time: f64,
    pub position: f64,
    pub pressure: f64,
    pub force: f64,
}

/// A parsed rig file (start-up rows already dropped).
#[derive(Debug, Clone, PartialEq)]
pub struct RigFile {
    pub path: PathBuf,
    pub rows: Vec<Row>,
}

pub(super) const COLUMNS: usize = 7;
pub(super) const COLUMN_NAMES: &str =
    "time (ms), laser (V), pressure (V), force (V), position (mm), \
                            pressure (bar, gauge), force (N)";

/// Reads and checks one rig file. Lines longer than [`crate::io::MAX_LINE_BYTES`] are
/// refused before they are buffered (a file without line breaks is not rig data).
pub fn load(path: &Path) -> Result<RigFile, FileError> {
    use std::io::BufRead;
    let file = std::fs::File::open(path)
        .map_err(|e| FileError::new(path, Location::File, format!("cannot read: {e}")))?;
    let reader = std::io::BufReader::new(crate::io::LineLimited::new(file));
    parse_lines(path, reader.lines())
}

/// Parses the text of a rig file (see the module documentation for the rules).
pub fn parse(path: &Path, text: &str) -> Result<RigFile, FileError> {
    parse_lines(path, text.lines().map(|l| Ok(l.to_string())))
}

pub(super) fn parse_lines(
    path: &Path,
    lines: impl Iterator<Item = std::io::Result<String>>,
) -> Result<RigFile, FileError> {
    let mut rows = Vec::new();
    let mut previous_time: Option<f64> = None;
    for (index, line) in lines.enumerate() {
        let number = index + 1;
        let error = |message: String| FileError::new(path, Location::Line(number), message);
        let line = line.map_err(|e| {
            match e
                .get_ref()
                .and_then(|e| e.downcast_ref::<crate::io::LineTooLong>())
            {
                Some(too_long) => FileError::new(
                    path,
                    Location::Line(too_long.0),
                    "longer than 1 MiB: not a rig data file",
                ),
                None => error(format!("cannot read: {e}")),
            }
        })?;
        if line.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.split_whitespace().collect();
        if cells.len() != COLUMNS {
            return Err(error(format!(
                "{} columns, expected {COLUMNS}: {COLUMN_NAMES}",
                cells.len()
            )));
        }
        let mut values = [0.0; COLUMNS];
        for (column, (cell, value)) in cells.iter().zip(values.iter_mut()).enumerate() {
            *value = cell
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    error(format!(
                        "column {}: \"{cell}\" is not a finite number",
                        column + 1
                    ))
                })?;
        }
        let time = values[0];
        if let Some(before) = previous_time.filter(|&t| time <= t) {
            return Err(error(format!(
                "time {time} ms does not increase (previous row: {before} ms)"
            )));
        }
        previous_time = Some(time);
        rows.push(Row {
            time: time * 1e-3,
            position: values[4] * 1e-3,
            pressure: values[5] * 1e5,
            force: values[6],
        });
    }
    if rows.len() <= START_UP_SAMPLES + 2 * DERIVATIVE_HALF_WIDTH {
        return Err(FileError::new(
            path,
            Location::File,
            format!(
                "{} data rows: too few (the first {START_UP_SAMPLES} are start-up values)",
                rows.len()
            ),
        ));
    }
    rows.drain(..START_UP_SAMPLES);
    Ok(RigFile {
        path: path.to_path_buf(),
        rows,
    })
}
