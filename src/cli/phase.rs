//! `wrist phase`: the Fig. 7 study.

use std::io::Write;
use std::path::PathBuf;

use crate::cli::error::CliError;
use crate::io::{output, rig, write_atomically, FileError, Location};
use crate::plot::{self, Series, PALETTE};
use crate::simulation::Trajectory;
use crate::studies::fig6::paper_base;
use crate::studies::fig7;

/// Fig. 7: the x-y search pattern of both axes at different carrier frequencies.
///
/// Both axes vibrating at once (by default x at 14 Hz, 2.15 kg,
/// Ae = 5.089e-4 cm^2 and y at 16 Hz, 1.7 kg, Ae = 8.461e-4 cm^2) for 2 s.
///
/// Writes fig7.csv (time and every output), fig7_time.png (time responses),
/// fig7_phase.png (x-y trajectory) and fig7_summary.csv (dominant frequencies,
/// peak-to-peak, fraction of the bounding box covered).
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Rig settings (TOML); defaults: the paper's Fig. 7.
    #[arg(long, value_name = "RIG.toml")]
    pub config: Option<PathBuf>,
    /// Directory for the files (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub output_dir: PathBuf,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let configuration = match &args.config {
        Some(path) => rig::load(path)?,
        None => paper_base(),
    };
    std::fs::create_dir_all(&args.output_dir)
        .map_err(|e| format!("{}: cannot create: {e}", args.output_dir.display()))?;
    let trajectory =
        fig7::run(&configuration).map_err(|e| format!("{e}; check the rig settings"))?;
    let summary = fig7::summarize(&trajectory);
    let dir = &args.output_dir;
    output::write_csv(&dir.join("fig7.csv"), &trajectory)?;
    write_atomically(&dir.join("fig7_summary.csv"), |w| {
        write_summary(w, &summary)
    })?;
    plot::time_responses(&dir.join("fig7_time.png"), &trajectory)?;
    phase_plot(&dir.join("fig7_phase.png"), &trajectory)?;
    println!(
        "x: {:.2} Hz, {:.3} mm p-p; y: {:.2} Hz, {:.3} mm p-p; covers {:.0} % of its bounding box",
        summary.dominant_frequency[0],
        summary.peak_to_peak[0] * 1e3,
        summary.dominant_frequency[1],
        summary.peak_to_peak[1] * 1e3,
        summary.coverage * 100.0
    );
    eprintln!(
        "wrote fig7.csv, fig7_summary.csv, fig7_time.png, fig7_phase.png in {}",
        dir.display()
    );
    Ok(())
}

fn write_summary(w: &mut dyn Write, s: &fig7::Summary) -> std::io::Result<()> {
    writeln!(
        w,
        "axis,dominant_frequency_hz,peak_to_peak_m,bounding_box_coverage"
    )?;
    for (i, axis) in ["x", "y"].iter().enumerate() {
        writeln!(
            w,
            "{axis},{},{:e},{}",
            s.dominant_frequency[i], s.peak_to_peak[i], s.coverage
        )?;
    }
    Ok(())
}

/// The x-y trajectory after the transient, in mm.
fn phase_plot(path: &std::path::Path, trajectory: &Trajectory) -> Result<(), FileError> {
    let start = trajectory
        .times
        .partition_point(|&t| t < fig7::SETTLED_FROM);
    let x = trajectory.signal(0, |o| o.position);
    let y = trajectory.signal(1, |o| o.position);
    let series = [Series {
        label: "x-y",
        points: x[start..]
            .iter()
            .zip(&y[start..])
            .map(|(a, b)| (a * 1e3, b * 1e3))
            .collect(),
        color: PALETTE[0],
    }];
    plot::lines(
        path,
        "Phase-plane trajectory (t >= 0.5 s)",
        "x (mm)",
        "y (mm)",
        &series,
    )
    .map_err(|e| FileError::new(path, Location::File, e.to_string()))
}
