//! Measured wrist data and input signals, `docs/formats.md` section 1: a CSV with a header of
//! FMU variable names, `time` (s, never decreasing; a repeated time is a step) first. Inputs
//! are linearly interpolated between rows and checked against their variables' ranges, as the
//! FMU checks them. `x.ref` is required; a missing `*.load` means zero load, a missing `y.ref`
//! a y axis held at 0. Measured outputs are any output names. Any other column is an error
//! with the nearest name as a suggestion, or, with [`Options::ignore_unknown_columns`], ignored
//! with a notice.

use std::path::Path;

use super::{FileError, LineLimited, LineTooLong, Location};
use crate::model::Inputs;
use crate::simulation::InputTable;
use crate::variables::{self, Causality};

/// A data file: the applied inputs and whatever outputs were measured.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    pub times: Vec<f64>,
    pub inputs: Vec<Inputs>,
    /// Measured output columns: (FMU output name, one value per time).
    pub measured: Vec<(String, Vec<f64>)>,
    /// Columns that were ignored, each with the reason.
    pub notices: Vec<String>,
}

impl Record {
    /// The inputs as a signal for the simulation.
    pub fn input_table(&self) -> InputTable {
        InputTable::new(self.times.clone(), self.inputs.clone())
    }

    /// The measured column named `name`, if present.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.measured
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, values)| values.as_slice())
    }
}

/// How strictly a data file is read.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Options {
    /// Ignore (with a notice) columns that are not FMU inputs or outputs instead of refusing
    /// the file: `wrist simulate --ignore-unknown-columns`.
    pub ignore_unknown_columns: bool,
}

/// What a column of the file holds.
enum Column {
    Time,
    Input(&'static variables::Variable),
    Measured(usize),
    Ignored,
}

/// Reads a data file; an unknown column is an error.
pub fn load(path: &Path) -> Result<Record, FileError> {
    load_with(path, Options::default())
}

/// Reads a data file with `options`.
pub fn load_with(path: &Path, options: Options) -> Result<Record, FileError> {
    let file = std::fs::File::open(path)
        .map_err(|e| FileError::new(path, Location::File, format!("cannot read: {e}")))?;
    parse_with(file, path, options)
}

/// Parses data from `reader` (named `path` in messages); an unknown column is an error.
pub fn parse(reader: impl std::io::Read, path: &Path) -> Result<Record, FileError> {
    parse_with(reader, path, Options::default())
}

/// Parses data from `reader` (named `path` in messages) with `options`.
pub fn parse_with(
    reader: impl std::io::Read,
    path: &Path,
    options: Options,
) -> Result<Record, FileError> {
    parse_limited(LineLimited::new(reader), path, options).map_err(|e| e.into_file_error(path))
}

/// A data error, or a line too long to be data (found by the reader, below csv).
enum ParseError {
    File(FileError),
    Csv(csv::Error, usize),
}

impl From<FileError> for ParseError {
    fn from(e: FileError) -> Self {
        ParseError::File(e)
    }
}

impl ParseError {
    fn into_file_error(self, path: &Path) -> FileError {
        match self {
            ParseError::File(e) => e,
            ParseError::Csv(e, line) => {
                if let csv::ErrorKind::Io(io) = e.kind() {
                    if let Some(LineTooLong(n)) =
                        io.get_ref().and_then(|i| i.downcast_ref::<LineTooLong>())
                    {
                        return FileError::new(
                            path,
                            Location::Line(*n),
                            LineTooLong(*n).to_string(),
                        );
                    }
                }
                FileError::new(path, Location::Line(line), format!("unreadable: {e}"))
            }
        }
    }
}

fn parse_limited(
    reader: impl std::io::Read,
    path: &Path,
    options: Options,
) -> Result<Record, ParseError> {
    let mut csv = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(reader);
    let headers = csv.headers().map_err(|e| ParseError::Csv(e, 1))?.clone();
    if headers.is_empty() || headers.iter().all(str::is_empty) {
        return Err(FileError::new(
            path,
            Location::File,
            "empty file: a header row `time,x.ref,...` is required",
        )
        .into());
    }
    let mut record = Record {
        times: Vec::new(),
        inputs: Vec::new(),
        measured: Vec::new(),
        notices: Vec::new(),
    };
    let columns = classify(&headers, path, options, &mut record)?;
    for (index, row) in csv.records().enumerate() {
        let line = index + 2;
        let row = row.map_err(|e| ParseError::Csv(e, line))?;
        if row.len() < headers.len() {
            return Err(FileError::new(
                path,
                Location::Line(line),
                format!(
                    "{} values where the header has {} columns",
                    row.len(),
                    headers.len()
                ),
            )
            .into());
        }
        read_row(&row, &columns, &headers, line, path, &mut record)?;
    }
    if record.times.is_empty() {
        return Err(FileError::new(path, Location::File, "no data rows after the header").into());
    }
    Ok(record)
}

fn classify(
    headers: &csv::StringRecord,
    path: &Path,
    options: Options,
    record: &mut Record,
) -> Result<Vec<Column>, FileError> {
    if headers.get(0) != Some("time") {
        let first = headers.get(0).unwrap_or("");
        let message = match [';', '\t', '|'].into_iter().find(|&c| first.contains(c)) {
            Some(delimiter) => format!(
                "the header `{first}` is separated by `{}`: columns must be separated by \
                 commas (`time,x.ref,...`)",
                delimiter.escape_default()
            ),
            None => format!("the first column must be `time` (s), found `{first}`"),
        };
        return Err(FileError::new(path, Location::Line(1), message));
    }
    let mut columns = Vec::with_capacity(headers.len());
    for (i, name) in headers.iter().enumerate() {
        if headers.iter().take(i).any(|earlier| earlier == name) {
            return Err(FileError::new(
                path,
                Location::Line(1),
                format!("column `{name}` appears twice"),
            ));
        }
        let column = match variables::by_name(name) {
            _ if i == 0 => Column::Time,
            Some(v) if v.causality() == Causality::Input => Column::Input(v),
            Some(v) if v.causality() == Causality::Output => {
                record.measured.push((name.to_string(), Vec::new()));
                Column::Measured(record.measured.len() - 1)
            }
            _ if options.ignore_unknown_columns => {
                record.notices.push(format!(
                    "{}: column `{name}` is not an FMU input or output; ignored",
                    path.display()
                ));
                Column::Ignored
            }
            Some(_) => {
                return Err(FileError::new(
                    path,
                    Location::Line(1),
                    format!(
                        "column `{name}` is a parameter, not an input or output: set it in the \
                         rig settings (--config RIG.toml, `[parameters]`)"
                    ),
                ))
            }
            None => {
                let hint = match variables::closest_name(name, |v| {
                    matches!(v.causality(), Causality::Input | Causality::Output)
                }) {
                    Some(near) => format!(" (did you mean `{near}`?)"),
                    None => String::new(),
                };
                return Err(FileError::new(
                    path,
                    Location::Line(1),
                    format!(
                        "column `{name}` is not an FMU input or output{hint}; `wrist \
                         parameters` lists them (`wrist simulate --ignore-unknown-columns` \
                         skips such columns)"
                    ),
                ));
            }
        };
        columns.push(column);
    }
    if !headers.iter().any(|h| h == "x.ref") {
        return Err(FileError::new(
            path,
            Location::Line(1),
            "missing required column `x.ref`",
        ));
    }
    Ok(columns)
}

fn read_row(
    row: &csv::StringRecord,
    columns: &[Column],
    headers: &csv::StringRecord,
    line: usize,
    path: &Path,
    record: &mut Record,
) -> Result<(), FileError> {
    let mut inputs = Inputs::default();
    for (i, column) in columns.iter().enumerate() {
        if matches!(column, Column::Ignored) {
            continue;
        }
        let cell = &row[i];
        let value: f64 = cell
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| {
                FileError::new(
                    path,
                    Location::Line(line),
                    format!("column `{}`: `{cell}` is not a finite number", &headers[i]),
                )
            })?;
        match column {
            Column::Time => {
                // A repeated time is a step of the inputs (as fmpy reads its input tables):
                // the row before it holds up to that instant, the row after it from then on.
                if let Some(&last) = record.times.last() {
                    if value < last {
                        return Err(FileError::new(
                            path,
                            Location::Line(line),
                            format!(
                                "time {value} goes back (previous row: {last}); times may \
                                 repeat (a step) but not decrease"
                            ),
                        ));
                    }
                }
                record.times.push(value);
            }
            Column::Input(variable) => {
                // The FMU's own range check, so a file the FMU would refuse is refused here.
                variable
                    .check(value)
                    .map_err(|e| FileError::new(path, Location::Line(line), e.to_string()))?;
                variable.set_input(&mut inputs, value);
            }
            Column::Measured(k) => record.measured[*k].1.push(value),
            Column::Ignored => {}
        }
    }
    record.inputs.push(inputs);
    Ok(())
}
