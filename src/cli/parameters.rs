//! `wrist parameters`: the variable table, for people writing rig settings.

use crate::variables::{self, Causality};

/// List every parameter (name, unit, default, range, meaning) and every input and output.
#[derive(Debug, clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> Result<(), String> {
    match print_table(&mut std::io::stdout().lock()) {
        // A closed pipe (`wrist parameters | head`) is the reader's choice, not an error.
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(format!("cannot print: {e}")),
        _ => Ok(()),
    }
}

fn print_table(out: &mut impl std::io::Write) -> std::io::Result<()> {
    for (title, causality) in [
        ("Parameters (rig-settings keys)", Causality::Parameter),
        ("Inputs (data columns)", Causality::Input),
        ("Outputs (data and result columns)", Causality::Output),
    ] {
        writeln!(out, "{title}:")?;
        for v in variables::of_causality(causality) {
            let start = v.start().map_or(String::new(), |s| format!("{s:e}"));
            let range = if v.min.is_finite() || v.max.is_finite() {
                format!("[{:e}, {:e}]", v.min, v.max)
            } else {
                String::new()
            };
            println!(
                "  {:<26} {:<9} {:>12} {:<22} {}",
                v.name, v.unit, start, range, v.description
            );
        }
        writeln!(out)?;
    }
    Ok(())
}
