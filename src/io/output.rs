//! Simulation results as CSV: `time` and every FMU output, in the order of the variable
//! table, SI units.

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
    let outputs: Vec<_> = variables::of_causality(Causality::Output).collect();
    write!(w, "time")?;
    for v in &outputs {
        write!(w, ",{}", v.name)?;
    }
    writeln!(w)?;
    for (t, o) in trajectory.times.iter().zip(&trajectory.outputs) {
        write!(w, "{t}")?;
        for v in &outputs {
            write!(w, ",{}", v.output(o).expect("an output"))?;
        }
        writeln!(w)?;
    }
    Ok(())
}
