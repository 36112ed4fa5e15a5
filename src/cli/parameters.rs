//! `wrist parameters`: the variable table, for people writing rig settings.

use crate::cli::error::{fail, CliError};
use crate::variables::{self, Causality};

/// List every parameter (name, unit, default, range, meaning) and every input and output.
#[derive(Debug, clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> Result<(), CliError> {
    match print_table(&mut std::io::stdout().lock()) {
        // A closed pipe (`wrist parameters | head`) is the reader's choice, not an error.
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => fail(format!("cannot print: {e}")),
        _ => Ok(()),
    }
}

fn print_table(out: &mut impl std::io::Write) -> std::io::Result<()> {
    use crate::io::short_number;
    for (title, causality) in [
        ("Parameters (rig-settings keys)", Causality::Parameter),
        ("Inputs (data columns)", Causality::Input),
        ("Outputs (data and result columns)", Causality::Output),
    ] {
        writeln!(out, "{title}:")?;
        writeln!(
            out,
            "  {:<34} {:<10} {:>12}  {:<24} description",
            "name", "unit", "default", "range"
        )?;
        for v in variables::of_causality(causality) {
            let start = v.start().map_or(String::new(), short_number);
            let range = if v.min.is_finite() || v.max.is_finite() {
                format!("[{}, {}]", short_number(v.min), short_number(v.max))
            } else {
                String::new()
            };
            writeln!(
                out,
                "  {:<34} {:<10} {:>12}  {:<24} {}",
                v.name, v.unit, start, range, v.description
            )?;
        }
        writeln!(out)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_table_prints_short_numbers_in_aligned_columns() {
        let mut text = Vec::new();
        super::print_table(&mut text).unwrap();
        let text = String::from_utf8(text).unwrap();
        let area = text
            .lines()
            .find(|l| l.trim_start().starts_with("x.piston_area "))
            .unwrap();
        assert!(area.contains(" 1.131e-4 "), "{area}");
        assert!(!text.contains("0000000"), "binary noise printed");
        // The description column starts at the same place on every row.
        let header = text.lines().find(|l| l.contains("description")).unwrap();
        let column = header.find("description").unwrap();
        let rows: Vec<&str> = text.lines().filter(|l| l.starts_with("  x.")).collect();
        assert!(rows.len() > 20);
        for row in &rows {
            let (before, after) = row.split_at(column);
            assert!(before.ends_with(' ') && !after.starts_with(' '), "{row}");
        }
    }
}
