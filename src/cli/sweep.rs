//! `wrist sweep`: the Fig. 6 study.

use std::io::Write;
use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};

use crate::cli::error::{fail, CliError};
use crate::io::{rig, write_atomically};
use crate::plot::{self, Series, PALETTE};
use crate::studies::fig6::{self, Point};

/// Fig. 6: vibration magnitude against carrier frequency, orifice area and mass.
///
/// The x axis of the paper for the three
/// orifice areas (2.666, 3.635, 5.089 x 1e-4 cm^2) and both masses (2.15 kg and 3.15 kg, with
/// their Fig. 4 friction rows), Kp = 1.54, Ki = 0, reference at mid-stroke.
///
/// Writes fig6.csv (mass, orifice area, frequency, magnitude = mean peak-to-peak per carrier
/// period, SI) and fig6.png. Runs the grid in parallel.
/// The Fig. 6 frequencies as `--frequencies` takes them (and `--help` shows them).
const DEFAULT_FREQUENCIES: &str = "6,8,10,12,14,16";

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Rig settings applied before the grid values (TOML); defaults: the paper.
    #[arg(long, value_name = "RIG.toml")]
    pub config: Option<PathBuf>,
    /// Carrier frequencies, Hz, comma separated.
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = DEFAULT_FREQUENCIES)]
    pub frequencies: Vec<f64>,
    /// Directory for fig6.csv and fig6.png (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub output_dir: PathBuf,
}

pub fn run(args: Args) -> Result<(), CliError> {
    if let Some(bad) = args
        .frequencies
        .iter()
        .find(|f| !(**f > 0.0 && f.is_finite()))
    {
        return fail(format!("--frequencies: {bad} is not a positive frequency"));
    }
    let base = match &args.config {
        Some(path) => rig::load(path)?,
        None => fig6::paper_base(),
    };
    std::fs::create_dir_all(&args.output_dir)
        .map_err(|e| format!("{}: cannot create: {e}", args.output_dir.display()))?;
    let total = fig6::MASSES.len() * fig6::ORIFICE_AREAS.len() * args.frequencies.len();
    let bar = ProgressBar::new(total as u64).with_style(
        ProgressStyle::with_template("Fig. 6 {bar:40} {pos}/{len} points ({eta})")
            .expect("valid template"),
    );
    let mut points = fig6::sweep(&base, &args.frequencies, || bar.inc(1))?;
    bar.finish_and_clear();
    points.sort_by(|a, b| {
        (a.mass, a.orifice_area, a.carrier_frequency)
            .partial_cmp(&(b.mass, b.orifice_area, b.carrier_frequency))
            .expect("finite grid values")
    });
    let csv = args.output_dir.join("fig6.csv");
    write_atomically(&csv, |w| write_csv(w, &points))?;
    let png = args.output_dir.join("fig6.png");
    plot_points(&png, &points)?;
    print_table(&points);
    eprintln!("wrote {} and {}", csv.display(), png.display());
    Ok(())
}

fn write_csv(w: &mut dyn Write, points: &[Point]) -> std::io::Result<()> {
    writeln!(
        w,
        "mass_kg,orifice_area_m2,carrier_frequency_hz,magnitude_pp_m"
    )?;
    for p in points {
        writeln!(
            w,
            "{},{:e},{},{:e}",
            p.mass, p.orifice_area, p.carrier_frequency, p.magnitude
        )?;
    }
    Ok(())
}

fn print_table(points: &[Point]) {
    println!("mass (kg)  Ae (cm^2)  f (Hz)  magnitude p-p (mm)");
    for p in points {
        println!(
            "{:>9.2}  {:>9.3e}  {:>6.1}  {:>10.4}",
            p.mass,
            p.orifice_area * 1e4,
            p.carrier_frequency,
            p.magnitude * 1e3
        );
    }
}

/// Two panels, (a) 2.15 kg and (b) 3.15 kg as in the paper, one curve per orifice area.
fn plot_points(path: &std::path::Path, points: &[Point]) -> Result<(), crate::io::FileError> {
    let panel = |row| {
        let mass = crate::model::AxisParams::paper_x()
            .with_friction_row(row)
            .mass;
        let series = fig6::ORIFICE_AREAS
            .iter()
            .enumerate()
            .map(|(i, &area)| Series {
                label: [
                    "Ae = 2.666e-4 cm^2",
                    "Ae = 3.635e-4 cm^2",
                    "Ae = 5.089e-4 cm^2",
                ][i],
                points: points
                    .iter()
                    .filter(|p| p.mass == mass && p.orifice_area == area)
                    .map(|p| (p.carrier_frequency, p.magnitude * 1e3))
                    .collect(),
                color: PALETTE[i],
            })
            .collect();
        plot::Panel {
            title: format!("Vibration magnitude, M = {mass} kg"),
            x_label: "carrier frequency (Hz)",
            y_label: "magnitude, peak-to-peak (mm)",
            series,
        }
    };
    let panels: Vec<plot::Panel> = fig6::MASSES.into_iter().map(panel).collect();
    plot::panels(path, (1000, 900), (2, 1), &panels)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_frequencies_are_fig6s_and_help_shows_them_with_commas() {
        let parsed: Vec<f64> = DEFAULT_FREQUENCIES
            .split(',')
            .map(|f| f.parse().unwrap())
            .collect();
        assert_eq!(parsed, fig6::FREQUENCIES);
        let mut command = <crate::cli::Cli as clap::CommandFactory>::command();
        let sweep = command.find_subcommand_mut("sweep").unwrap();
        let help = sweep.render_long_help().to_string();
        assert!(help.contains("[default: 6,8,10,12,14,16]"), "{help}");
    }
}
