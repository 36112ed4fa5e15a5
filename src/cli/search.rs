//! `wrist search`: how likely and how fast the vibrating wrist finds a chamferless hole.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::cli::error::{fail, CliError};
use crate::io::{
    check_output_path, prepare_output_dir, rig, write_atomically, FileError, Location,
};
use crate::search::{self, offsets, surface, Point, SampledPath, Summary, SurfaceFriction};
use crate::simulation::Configuration;

/// Probability and time of finding a chamferless hole by the wrist's vibration.
///
/// The peg tip is at p(t) + e0 relative to the hole centre, p(t) the wrist's (x, y) path
/// from rest at its reference and e0 the initial position error; the hole is found at the
/// first time |p(t) + e0| <= clearance. Offsets e0 are uniform over the disc of radius
/// --error-radius (seeded Monte Carlo) or read from --offsets. Lengths in m, times in s.
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Rig settings (TOML, `[parameters]` keyed by FMU parameter names); defaults: the paper.
    #[arg(long, value_name = "RIG.toml")]
    pub config: Option<PathBuf>,
    /// Radial clearance c between peg and hole, m.
    #[arg(long, allow_hyphen_values = true, value_name = "C")]
    pub clearance: f64,
    /// Radius R of the disc of initial position errors, m.
    #[arg(long, allow_hyphen_values = true, value_name = "R")]
    pub error_radius: f64,
    /// Insertion force F_i pressing the peg on the surface while it searches, N.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "F",
        default_value_t = 0.0
    )]
    pub insertion_force: f64,
    /// Coefficient of sliding friction mu between peg and surface (0: free wrist).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "MU",
        default_value_t = 0.0
    )]
    pub surface_friction: f64,
    /// Search time S, s.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "S",
        default_value_t = 5.0
    )]
    pub duration: f64,
    /// Vibration in the air before the peg touches the surface, s: 0 searches from rest
    /// (the transient included); about 1 s searches with the steady vibration.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "S",
        default_value_t = 0.0
    )]
    pub settle: f64,
    /// Number of Monte-Carlo offsets.
    #[arg(long, value_name = "N", default_value_t = 10_000)]
    pub trials: usize,
    /// Offsets to use instead of random ones (CSV with columns dx,dy in m).
    #[arg(long, value_name = "OFFSETS.csv")]
    pub offsets: Option<PathBuf>,
    /// Write the figures as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub report: Option<PathBuf>,
    /// Write dx,dy,time_s per offset (empty time: not found).
    #[arg(long, value_name = "FILE.csv")]
    pub times: Option<PathBuf>,
    /// Write trajectory.png and coverage.png into this directory.
    #[arg(long, value_name = "DIR")]
    pub plots: Option<PathBuf>,
    /// Seed of the random offsets.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,
}

/// Longest search accepted, s (memory: one sample per 0.4 ms).
pub const MAX_DURATION: f64 = 3600.0;
/// Most trials accepted.
pub const MAX_TRIALS: usize = 50_000_000;

/// `value` must be a finite number > 0 (or >= 0 when `zero_ok`).
pub fn check_number(option: &str, value: f64, zero_ok: bool, unit: &str) -> Result<(), CliError> {
    let ok = value.is_finite() && (value > 0.0 || (zero_ok && value == 0.0));
    if ok {
        Ok(())
    } else {
        let bound = if zero_ok { ">= 0" } else { "> 0" };
        fail(format!(
            "{option} must be a finite number {bound} ({unit}), got {value}"
        ))
    }
}

/// The checked search settings shared by `search` and `design`.
pub fn check_search(
    clearance: f64,
    error_radius: f64,
    insertion_force: f64,
    mu: f64,
    duration: f64,
) -> Result<SurfaceFriction, CliError> {
    check_number("--clearance", clearance, false, "m")?;
    check_number("--error-radius", error_radius, false, "m")?;
    check_number("--insertion-force", insertion_force, true, "N")?;
    check_number("--surface-friction", mu, true, "friction coefficient")?;
    check_number("--duration", duration, false, "s")?;
    if duration > MAX_DURATION {
        return fail(format!(
            "--duration must be at most {MAX_DURATION} s, got {duration}"
        ));
    }
    if mu > 0.0 && insertion_force == 0.0 {
        return Err(
            "--surface-friction needs --insertion-force: the friction is mu times the insertion force".into(),
        );
    }
    Ok(SurfaceFriction {
        insertion_force,
        coefficient: mu,
    })
}

/// `--settle` must be >= 0 and at most [`MAX_DURATION`].
pub fn check_settle(settle: f64) -> Result<(), CliError> {
    check_number("--settle", settle, true, "s")?;
    if settle > MAX_DURATION {
        return fail(format!(
            "--settle must be at most {MAX_DURATION} s, got {settle}"
        ));
    }
    Ok(())
}

/// The rig settings, or the paper's defaults.
pub fn configuration(path: &Option<PathBuf>) -> Result<Configuration, CliError> {
    match path {
        Some(path) => Ok(rig::load(path)?),
        None => Ok(Configuration::default()),
    }
}

/// The JSON report (field names are fixed; see the README).
#[derive(Debug, Serialize)]
struct Report<'a> {
    trials: usize,
    found: usize,
    probability: f64,
    probability_ci: [f64; 2],
    median_time_s: Option<f64>,
    median_time_ci: [Option<f64>; 2],
    p90_time_s: Option<f64>,
    p90_time_ci: [Option<f64>; 2],
    coverage: f64,
    confidence_level: f64,
    coverage_grid_points: usize,
    peak_to_peak_m: [f64; 2],
    parameters: Parameters<'a>,
}

#[derive(Debug, Serialize)]
struct Parameters<'a> {
    config: Option<&'a Path>,
    offsets: Option<&'a Path>,
    seed: Option<u64>,
    clearance_m: f64,
    error_radius_m: f64,
    settle_s: f64,
    duration_s: f64,
    insertion_force_n: f64,
    surface_friction: f64,
    x_carrier_frequency_hz: f64,
    y_carrier_frequency_hz: f64,
    x_orifice_area_m2: f64,
    y_orifice_area_m2: f64,
    cosimulation_step_s: f64,
    friction_regularisation_speed_m_s: f64,
}

pub fn run(args: Args) -> Result<(), CliError> {
    let friction = check_search(
        args.clearance,
        args.error_radius,
        args.insertion_force,
        args.surface_friction,
        args.duration,
    )?;
    if args.offsets.is_none() && !(1..=MAX_TRIALS).contains(&args.trials) {
        return fail(format!(
            "--trials must be between 1 and {MAX_TRIALS}, got {}",
            args.trials
        ));
    }
    check_settle(args.settle)?;
    let configuration = configuration(&args.config)?;
    let offsets = match &args.offsets {
        Some(path) => read_offsets(path)?,
        None => offsets::uniform_on_disc(args.trials, args.error_radius, args.seed),
    };
    for (flag, file) in [("--report", &args.report), ("--times", &args.times)] {
        if let Some(file) = file {
            check_output_path(flag, file)?;
        }
    }
    if let Some(dir) = &args.plots {
        prepare_output_dir("--plots", dir)?;
    }
    let path = search::search_path(&configuration, &friction, args.settle, args.duration);
    if path.times.last().copied() != Some(args.duration) {
        return Err("the simulation failed (non-finite state); check the rig settings".into());
    }
    for warning in implausible(&path, args.clearance, args.error_radius, &offsets) {
        eprintln!("warning: {warning}");
    }
    let times = search::times_to_find(&path, &offsets, args.clearance);
    let summary = search::summarise(&times);
    let map = search::coverage_map(&path, args.clearance, args.error_radius);
    let peak_to_peak = search::peak_to_peak(&path, 0.5 * args.duration);
    print_summary(&summary, map.coverage(), peak_to_peak, &args);
    if let Some(file) = &args.report {
        let p = &configuration.params;
        let report = Report {
            trials: summary.trials,
            found: summary.found,
            probability: summary.probability,
            probability_ci: summary.probability_ci,
            median_time_s: summary.median_time_s,
            median_time_ci: summary.median_time_ci,
            p90_time_s: summary.p90_time_s,
            p90_time_ci: summary.p90_time_ci,
            coverage: map.coverage(),
            confidence_level: search::statistics::LEVEL,
            coverage_grid_points: map.offsets.len(),
            peak_to_peak_m: peak_to_peak,
            parameters: Parameters {
                config: args.config.as_deref(),
                offsets: args.offsets.as_deref(),
                seed: args.offsets.is_none().then_some(args.seed),
                clearance_m: args.clearance,
                error_radius_m: args.error_radius,
                settle_s: args.settle,
                duration_s: args.duration,
                insertion_force_n: args.insertion_force,
                surface_friction: args.surface_friction,
                x_carrier_frequency_hz: p.x.carrier_frequency,
                y_carrier_frequency_hz: p.y.carrier_frequency,
                x_orifice_area_m2: p.x.orifice_area,
                y_orifice_area_m2: p.y.orifice_area,
                cosimulation_step_s: surface::STEP,
                friction_regularisation_speed_m_s: friction.regularisation_speed(p, surface::STEP),
            },
        };
        write_json(file, &report)?;
    }
    if let Some(file) = &args.times {
        write_times(file, &offsets, &times)?;
    }
    if let Some(dir) = &args.plots {
        plot(dir, &path, &offsets, &times, &map, &args)?;
    }
    Ok(())
}

/// Warnings for settings that cannot mean what they say on this rig: a clearance at least
/// the error radius (every offset is found at once), or an error radius beyond the reach of
/// the vibration (the outer offsets are never found; a length in mm instead of m does it).
pub fn implausible(
    path: &SampledPath,
    clearance: f64,
    error_radius: f64,
    offsets: &[Point],
) -> Vec<String> {
    let mut warnings = Vec::new();
    if clearance >= error_radius {
        warnings.push(format!(
            "--clearance {clearance} m is not smaller than --error-radius {error_radius} m: \
             every offset is within the clearance and found at t = 0"
        ));
    }
    let reach = path
        .points
        .iter()
        .map(|p| p[0].hypot(p[1]))
        .fold(0.0, f64::max);
    let farthest = offsets.iter().map(|o| o[0].hypot(o[1])).fold(0.0, f64::max);
    if farthest > reach + clearance {
        warnings.push(format!(
            "offsets up to {farthest:.3e} m, but the vibration reaches only {reach:.3e} m from \
             its reference (+ clearance {clearance} m): offsets beyond {:.3e} m are never found; \
             lengths are in m (0.5 mm = 0.5e-3)",
            reach + clearance
        ));
    }
    warnings
}

fn print_summary(s: &Summary, coverage: f64, peak_to_peak: [f64; 2], args: &Args) {
    let time = |t: Option<f64>| t.map_or("not reached".to_string(), |t| format!("{t:.4} s"));
    let interval = |i: [Option<f64>; 2]| format!("[{}, {}]", time(i[0]), time(i[1]));
    println!(
        "vibration (peak to peak, second half): x {:.4} mm, y {:.4} mm",
        peak_to_peak[0] * 1e3,
        peak_to_peak[1] * 1e3
    );
    println!(
        "found within {} s: {} of {} trials, probability {:.4} (95 % CI [{:.4}, {:.4}])",
        args.duration, s.found, s.trials, s.probability, s.probability_ci[0], s.probability_ci[1]
    );
    println!(
        "median time to find: {} (95 % CI {})",
        time(s.median_time_s),
        interval(s.median_time_ci)
    );
    println!(
        "p90 time to find:    {} (95 % CI {})",
        time(s.p90_time_s),
        interval(s.p90_time_ci)
    );
    println!(
        "coverage of the disc of radius {} m: {coverage:.4}",
        args.error_radius
    );
}

/// Writes `value` as pretty JSON, atomically.
pub fn write_json(file: &Path, value: &impl Serialize) -> Result<(), CliError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    Ok(write_atomically(file, |w| writeln!(w, "{text}"))?)
}

fn write_times(file: &Path, offsets: &[Point], times: &[Option<f64>]) -> Result<(), FileError> {
    write_atomically(file, |w| {
        writeln!(w, "dx,dy,time_s")?;
        for (e, t) in offsets.iter().zip(times) {
            match t {
                Some(t) => writeln!(w, "{:e},{:e},{t:e}", e[0], e[1])?,
                None => writeln!(w, "{:e},{:e},", e[0], e[1])?,
            }
        }
        Ok(())
    })
}

fn plot(
    dir: &Path,
    path: &SampledPath,
    offsets: &[Point],
    times: &[Option<f64>],
    map: &search::CoverageMap,
    args: &Args,
) -> Result<(), CliError> {
    let settings = format!(
        "c = {} um, R = {} mm, S = {} s",
        args.clearance * 1e6,
        args.error_radius * 1e3,
        args.duration
    );
    crate::io::drawn_atomically(&dir.join("trajectory.png"), |file| {
        crate::plot::search::trajectory(
            file,
            path,
            offsets,
            times,
            &format!("Search path and holes at -e0 ({settings})"),
        )
    })?;
    crate::io::drawn_atomically(&dir.join("coverage.png"), |file| {
        crate::plot::search::coverage(
            file,
            map,
            args.duration,
            &format!("Coverage {:.3} ({settings})", map.coverage()),
        )
    })?;
    Ok(())
}

/// Reads offsets e0 from a CSV with columns `dx` and `dy` (m); other columns are ignored.
pub fn read_offsets(path: &Path) -> Result<Vec<Point>, FileError> {
    let error = |location, message: String| FileError::new(path, location, message);
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| error(Location::File, format!("cannot read: {e}")))?;
    let headers = reader
        .headers()
        .map_err(|e| error(Location::Line(1), format!("cannot read the header: {e}")))?
        .clone();
    let column = |name: &str| {
        headers.iter().position(|h| h == name).ok_or_else(|| {
            error(
                Location::Line(1),
                format!("no column \"{name}\" in the header (need dx,dy in m)"),
            )
        })
    };
    let (ix, iy) = (column("dx")?, column("dy")?);
    let mut offsets = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let line = k + 2;
        let record = record.map_err(|e| error(Location::Line(line), e.to_string()))?;
        let value = |i: usize, name: &str| -> Result<f64, FileError> {
            let text = record.get(i).unwrap_or("");
            text.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    error(
                        Location::Line(line),
                        format!("{name} must be a finite number (m), got \"{text}\""),
                    )
                })
        };
        offsets.push([value(ix, "dx")?, value(iy, "dy")?]);
    }
    if offsets.is_empty() {
        return Err(error(
            Location::File,
            "no offsets (need a header dx,dy and at least one row)".into(),
        ));
    }
    Ok(offsets)
}
