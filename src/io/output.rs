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
    let rows = trajectory.times.iter().zip(&trajectory.inputs);
    for ((t, i), o) in rows.zip(&trajectory.outputs) {
        write!(w, "{t}")?;
        for v in &inputs {
            write!(w, ",{}", v.input(i).expect("an input"))?;
        }
        for v in &outputs {
            write!(w, ",{}", v.output(o).expect("an output"))?;
        }
        writeln!(w)?;
    }
    Ok(())
}
