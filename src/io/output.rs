//! Simulation results as CSV: `time`, the inputs applied (`x.ref`, `x.load`, `y.ref`,
//! `y.load`) and every FMU output, in the order of the variable table, SI units. With the
//! inputs in it, the file is a record `wrist identify --data` and `wrist simulate --input`
//! read back (`docs/formats.md` sections 1 and 5).

use std::io::Write;
use std::path::Path;

use super::{write_atomically, FileError};
use crate::simulation::Trajectory;
use crate::variables::{self, Causality};

/// Writes `trajectory` to `path` (whole or not at all).
pub fn write_csv(path: &Path, trajectory: &Trajectory) -> Result<(), FileError> {
    write_atomically(path, |w| write_to(w, trajectory))
}

/// The CSV text of `trajectory`.
pub fn write_to(w: &mut dyn Write, trajectory: &Trajectory) -> std::io::Result<()> {
    let inputs: Vec<_> = variables::of_causality(Causality::Input).collect();
    let outputs: Vec<_> = variables::of_causality(Causality::Output).collect();
    write!(w, "time")?;
    for v in inputs.iter().chain(&outputs) {
        write!(w, ",{}", v.name)?;
    }
    writeln!(w)?;
    assert_eq!(
        trajectory.inputs.len(),
        trajectory.times.len(),
        "one input row per time"
    );
    // Numbers in the shortest form that reads back to the same f64 (ryu: `1.0`, `3.5e-7`),
    // a row at a time: formatting is most of a long run's cost (`core::fmt` took over half
    // of a 100 s `wrist simulate`).
    let mut number = ryu::Buffer::new();
    let mut row = Vec::with_capacity(32 * (1 + inputs.len() + outputs.len()));
    let rows = trajectory.times.iter().zip(&trajectory.inputs);
    for ((t, i), o) in rows.zip(&trajectory.outputs) {
        row.clear();
        row.extend_from_slice(number.format(*t).as_bytes());
        let values = inputs.iter().map(|v| v.input(i).expect("an input"));
        for value in values.chain(outputs.iter().map(|v| v.output(o).expect("an output"))) {
            row.push(b',');
            row.extend_from_slice(number.format(value).as_bytes());
        }
        row.push(b'\n');
        w.write_all(&row)?;
    }
    Ok(())
}
