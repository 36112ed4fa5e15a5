//! `wrist design`: the carrier frequencies (and orifice areas) that find a hole fastest.

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use super::search::{check_search, check_settle, configuration, write_json, MAX_TRIALS};
use crate::cli::error::{fail, CliError};
use crate::io::{check_output_path, rig, write_atomically};
use crate::plot::search as plots;
use crate::search::design::{self, Candidate, DesignGrid, DesignProblem};
use crate::search::offsets;

/// Grid search over the carrier frequencies (fx, fy), and optionally the orifice areas, for
/// the smallest 90th percentile time-to-find of a hole of clearance C within an error
/// radius R.
///
/// Lists are comma separated values (`12,14,16`) or ranges `FROM:TO:STEP` (`8:24:2`,
/// both ends included). Every candidate is scored on the same random offsets. Writes a heat
/// map of the p90 over (fx, fy) and the best settings as a rig TOML.
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Rig settings the candidates start from (TOML); defaults: the paper.
    #[arg(long, value_name = "RIG.toml")]
    pub config: Option<PathBuf>,
    /// Radial clearance c, m.
    #[arg(long, allow_hyphen_values = true, value_name = "C")]
    pub clearance: f64,
    /// Radius R of the disc of initial position errors, m.
    #[arg(long, allow_hyphen_values = true, value_name = "R")]
    pub error_radius: f64,
    /// x carrier frequencies, Hz.
    #[arg(long, value_name = "LIST", default_value = "8:24:2")]
    pub fx: String,
    /// y carrier frequencies, Hz.
    #[arg(long, value_name = "LIST", default_value = "8:24:2")]
    pub fy: String,
    /// x effective orifice areas, m^2 (default: the rig's).
    #[arg(long, value_name = "LIST")]
    pub x_orifice_areas: Option<String>,
    /// y effective orifice areas, m^2 (default: the rig's).
    #[arg(long, value_name = "LIST")]
    pub y_orifice_areas: Option<String>,
    /// Insertion force F_i, N.
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "F",
        default_value_t = 0.0
    )]
    pub insertion_force: f64,
    /// Coefficient of sliding friction between peg and surface.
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
    /// Vibration in the air before the peg touches the surface, s (as `wrist search`).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "S",
        default_value_t = 0.0
    )]
    pub settle: f64,
    /// Monte-Carlo offsets per candidate.
    #[arg(long, value_name = "N", default_value_t = 4000)]
    pub trials: usize,
    /// Seed of the random offsets.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,
    /// Heat map of the p90 time-to-find over (fx, fy) (PNG).
    #[arg(long, value_name = "FILE.png")]
    pub heat_map: PathBuf,
    /// Best settings as rig TOML.
    #[arg(long, value_name = "FILE.toml")]
    pub best: PathBuf,
    /// Every candidate's figures as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub report: Option<PathBuf>,
}

/// Most candidates in one grid.
const MAX_CANDIDATES: usize = 100_000;

/// Parses `a,b,c` or `from:to:step` into positive finite values.
pub fn parse_list(option: &str, text: &str) -> Result<Vec<f64>, CliError> {
    let bad = |why: &str| -> CliError {
        format!("{option} \"{text}\": {why} (use a,b,c or FROM:TO:STEP)").into()
    };
    let number = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v > 0.0)
            .ok_or_else(|| bad(&format!("\"{}\" is not a number > 0", s.trim())))
    };
    let values: Vec<f64> = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() != 3 {
            return Err(bad("a range has three parts"));
        }
        let (from, to, step) = (number(parts[0])?, number(parts[1])?, number(parts[2])?);
        if to < from {
            return Err(bad("the range ends before it starts"));
        }
        let n = ((to - from) / step + 1e-9).floor() as usize + 1;
        if n > MAX_CANDIDATES {
            return Err(bad("too many values"));
        }
        (0..n).map(|i| from + i as f64 * step).collect()
    } else {
        text.split(',').map(number).collect::<Result<_, _>>()?
    };
    if values.is_empty() {
        return Err(bad("no values"));
    }
    Ok(values)
}

#[derive(Debug, Serialize)]
struct Report<'a> {
    clearance_m: f64,
    error_radius_m: f64,
    settle_s: f64,
    duration_s: f64,
    trials: usize,
    seed: u64,
    best: Option<&'a Candidate>,
    candidates: &'a [Candidate],
}

pub fn run(args: Args) -> Result<(), CliError> {
    let friction = check_search(
        args.clearance,
        args.error_radius,
        args.insertion_force,
        args.surface_friction,
        args.duration,
    )?;
    if !(1..=MAX_TRIALS).contains(&args.trials) {
        return fail(format!(
            "--trials must be between 1 and {MAX_TRIALS}, got {}",
            args.trials
        ));
    }
    check_settle(args.settle)?;
    check_output_path("--heat-map", &args.heat_map)?;
    check_output_path("--best", &args.best)?;
    if let Some(file) = &args.report {
        check_output_path("--report", file)?;
    }
    let optional = |option: &str, text: &Option<String>| {
        text.as_ref()
            .map_or(Ok(Vec::new()), |t| parse_list(option, t))
    };
    let grid = DesignGrid {
        fx: parse_list("--fx", &args.fx)?,
        fy: parse_list("--fy", &args.fy)?,
        x_orifice_areas: optional("--x-orifice-areas", &args.x_orifice_areas)?,
        y_orifice_areas: optional("--y-orifice-areas", &args.y_orifice_areas)?,
    };
    let base = configuration(&args.config)?;
    let count = design::candidates(&base, &grid).len();
    if count > MAX_CANDIDATES {
        return fail(format!(
            "{count} candidates: at most {MAX_CANDIDATES} in one grid"
        ));
    }
    check_ranges(&grid)?;
    let problem = DesignProblem {
        clearance: args.clearance,
        settle: args.settle,
        duration: args.duration,
        friction,
        offsets: offsets::uniform_on_disc(args.trials, args.error_radius, args.seed),
    };
    let bar = ProgressBar::new(count as u64).with_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} candidates, {elapsed} (eta {eta})")
            .expect("a valid template"),
    );
    let candidates = design::evaluate(&base, &grid, &problem, &|| bar.inc(1));
    bar.finish_and_clear();
    let best = design::best(&candidates);
    let title = format!(
        "p90 time to find, c = {} um, R = {} mm, S = {} s",
        args.clearance * 1e6,
        args.error_radius * 1e3,
        args.duration
    );
    crate::io::drawn_atomically(&args.heat_map, |file| {
        plots::design_heat_map(file, &candidates, best, &title)
    })?;
    let best = best.ok_or("no candidate")?;
    let s = &best.summary;
    let figures = format!(
        "probability {:.4} (95 % CI [{:.4}, {:.4}]), p90 {}",
        s.probability,
        s.probability_ci[0],
        s.probability_ci[1],
        s.p90_time_s
            .map_or("not reached".into(), |t| format!("{t:.4} s"))
    );
    let comment = format!(
        "Best of {count} candidates of `wrist design` for clearance {} m, error radius {} m, {} s:\n\
         fx = {} Hz, fy = {} Hz, x.orifice_area = {:e} m^2, y.orifice_area = {:e} m^2\n{figures}",
        args.clearance, args.error_radius, args.duration, best.fx, best.fy,
        best.x_orifice_area, best.y_orifice_area
    );
    let toml = rig::to_toml(&best.configure(&base), &comment);
    write_atomically(&args.best, |w| w.write_all(toml.as_bytes()))?;
    if let Some(file) = &args.report {
        write_json(
            file,
            &Report {
                clearance_m: args.clearance,
                error_radius_m: args.error_radius,
                settle_s: args.settle,
                duration_s: args.duration,
                trials: args.trials,
                seed: args.seed,
                best: Some(best),
                candidates: &candidates,
            },
        )?;
    }
    println!("{comment}");
    Ok(())
}

/// Every grid value must be a valid value of its FMU parameter (the variable table's range).
fn check_ranges(grid: &DesignGrid) -> Result<(), CliError> {
    let lists = [
        ("--fx", "x.carrier_frequency", &grid.fx),
        ("--fy", "y.carrier_frequency", &grid.fy),
        ("--x-orifice-areas", "x.orifice_area", &grid.x_orifice_areas),
        ("--y-orifice-areas", "y.orifice_area", &grid.y_orifice_areas),
    ];
    for (option, name, values) in lists {
        let variable = crate::variables::by_name(name).expect("a parameter of the table");
        for &v in values.iter() {
            variable
                .check(v)
                .map_err(|m| format!("{option}: {v} for {name}: {m}"))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::parse_list;

    #[test]
    fn lists_and_ranges() {
        let range = parse_list("--fx", "8:24:2").unwrap();
        assert_eq!(
            range,
            vec![8.0, 10.0, 12.0, 14.0, 16.0, 18.0, 20.0, 22.0, 24.0]
        );
        assert_eq!(parse_list("--fx", "14, 16").unwrap(), vec![14.0, 16.0]);
        assert_eq!(parse_list("--fx", "1e-8:3e-8:1e-8").unwrap().len(), 3);
        for bad in [
            "", "14,,16", "0,14", "-1", "8:24", "24:8:1", "8:24:0", "a:b:c",
        ] {
            let e = parse_list("--fx", bad).unwrap_err().to_string();
            assert!(e.starts_with("--fx"), "{e}");
        }
    }
}
