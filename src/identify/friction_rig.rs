//! The friction-rig experiment (`docs/formats.md` section 4): a cylinder pulled in and out through
//! its stroke by a test machine at constant chamber pressure, one file per pressure level.
//!
//! # File format
//! Whitespace separated, no header, 7 numeric columns: time (ms), laser (V), pressure (V),
//! force (V), position (mm), chamber pressure (bar, gauge), machine force (N). Blank lines
//! are skipped; any other row with a non-numeric or non-finite cell, fewer or more than 7
//! cells, or a time that does not increase is an error naming the file and the line.
//! The first [`START_UP_SAMPLES`] rows are dropped as start-up values, as the data's authors
//! do (Zillen et al., README of the data).
//!
//! # Friction and its sign
//! The data's authors define friction as `p A - F` (A = pi (bore/2)^2, p = bar * 1e5 Pa). On
//! these files `p A - F` is negative while the position increases and positive while it
//! decreases: the machine pushes harder than the air while it drives the piston towards
//! larger positions. The force against the motion (eq. 9's `Fr`, which has the sign of the
//! velocity) is therefore `Fr = F - p A`, and that is the signal fitted here
//! (`pA_minus_F = -Fr`).
//!
//! # Velocity
//! The position (0.001 mm resolution, occasional single-sample spikes) is first median
//! filtered over 5 samples (removes the spikes), then differentiated by a local quadratic
//! least-squares fit over +-8 samples (about +-80 ms) at the actual sample times: the
//! Savitzky-Golay derivative, generalised to the rig's slightly uneven sampling.
//!
//! # What is fitted
//! Samples slower than [`MIN_SPEED`] (default of [`Options::min_speed`]) are left out: they are the reversals at the ends of the
//! stroke, where the seal is in pre-sliding (elastic) deformation and friction is not a
//! function of velocity at all, which no static friction-velocity law (Fig. 4 included) can
//! describe. Runs are found from the position signal (see [`split_runs`]); the last 30 % of
//! the runs of every file (runs 8-10 of ten) are the validation part, never used in a fit.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::evidence::{Evidence, Rule};
use super::fit::{self, Parameter};
use super::report::{
    Candidate, Confidence, Criteria, DataSource, EffectStep, ModelSummary, Report, Values, Window,
};
use super::residual;
use crate::io::{FileError, Location};
use crate::model::friction::FrictionLaw;

/// Rows dropped at the start of every file (the authors' start-up values).
pub const START_UP_SAMPLES: usize = 15;
/// Default slowest speed fitted, m/s (see the module documentation).
pub const MIN_SPEED: f64 = 2e-3;
/// Share of each file's runs held out for validation (rounded, at least one run).
pub const VALIDATION_FRACTION: f64 = 0.3;
/// Half-width of the median filter and of the derivative window, samples.
const MEDIAN_HALF_WIDTH: usize = 2;
const DERIVATIVE_HALF_WIDTH: usize = 8;
/// Name of the fitted column in the report.
pub const COLUMN: &str = "friction";

/// One row of a rig file, SI: s, m, Pa gauge, N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    pub time: f64,
    pub position: f64,
    pub pressure: f64,
    pub force: f64,
}

/// A parsed rig file (start-up rows already dropped).
#[derive(Debug, Clone, PartialEq)]
pub struct RigFile {
    pub path: PathBuf,
    pub rows: Vec<Row>,
}

const COLUMNS: usize = 7;
const COLUMN_NAMES: &str = "time (ms), laser (V), pressure (V), force (V), position (mm), \
                            pressure (bar, gauge), force (N)";

/// Reads and checks one rig file. Lines longer than [`crate::io::MAX_LINE_BYTES`] are
/// refused before they are buffered (a file without line breaks is not rig data).
pub fn load(path: &Path) -> Result<RigFile, FileError> {
    use std::io::BufRead;
    let file = std::fs::File::open(path)
        .map_err(|e| FileError::new(path, Location::File, format!("cannot read: {e}")))?;
    let reader = std::io::BufReader::new(crate::io::LineLimited::new(file));
    parse_lines(path, reader.lines())
}

/// Parses the text of a rig file (see the module documentation for the rules).
pub fn parse(path: &Path, text: &str) -> Result<RigFile, FileError> {
    parse_lines(path, text.lines().map(|l| Ok(l.to_string())))
}

fn parse_lines(
    path: &Path,
    lines: impl Iterator<Item = std::io::Result<String>>,
) -> Result<RigFile, FileError> {
    let mut rows = Vec::new();
    let mut previous_time: Option<f64> = None;
    for (index, line) in lines.enumerate() {
        let number = index + 1;
        let error = |message: String| FileError::new(path, Location::Line(number), message);
        let line = line.map_err(|e| {
            match e
                .get_ref()
                .and_then(|e| e.downcast_ref::<crate::io::LineTooLong>())
            {
                Some(too_long) => FileError::new(
                    path,
                    Location::Line(too_long.0),
                    "longer than 1 MiB: not a rig data file",
                ),
                None => error(format!("cannot read: {e}")),
            }
        })?;
        if line.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.split_whitespace().collect();
        if cells.len() != COLUMNS {
            return Err(error(format!(
                "{} columns, expected {COLUMNS}: {COLUMN_NAMES}",
                cells.len()
            )));
        }
        let mut values = [0.0; COLUMNS];
        for (column, (cell, value)) in cells.iter().zip(values.iter_mut()).enumerate() {
            *value = cell
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    error(format!(
                        "column {}: \"{cell}\" is not a finite number",
                        column + 1
                    ))
                })?;
        }
        let time = values[0];
        if let Some(before) = previous_time.filter(|&t| time <= t) {
            return Err(error(format!(
                "time {time} ms does not increase (previous row: {before} ms)"
            )));
        }
        previous_time = Some(time);
        rows.push(Row {
            time: time * 1e-3,
            position: values[4] * 1e-3,
            pressure: values[5] * 1e5,
            force: values[6],
        });
    }
    if rows.len() <= START_UP_SAMPLES + 2 * DERIVATIVE_HALF_WIDTH {
        return Err(FileError::new(
            path,
            Location::File,
            format!(
                "{} data rows: too few (the first {START_UP_SAMPLES} are start-up values)",
                rows.len()
            ),
        ));
    }
    rows.drain(..START_UP_SAMPLES);
    Ok(RigFile {
        path: path.to_path_buf(),
        rows,
    })
}

/// One prepared sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub time: f64,
    pub position: f64,
    pub velocity: f64,
    /// Gauge pressure, Pa.
    pub pressure: f64,
    /// `Fr = F - p A`, N (the force against the motion).
    pub friction: f64,
    pub file: usize,
    /// Run index within the file, 0-based.
    pub run: usize,
    pub validation: bool,
    /// Fast enough to be fitted (|v| >= Options::min_speed).
    pub used: bool,
}

/// Median of the position over +-MEDIAN_HALF_WIDTH samples (shrinking at the ends).
fn median_filter(x: &[f64]) -> Vec<f64> {
    (0..x.len())
        .map(|i| {
            let lo = i.saturating_sub(MEDIAN_HALF_WIDTH);
            let hi = (i + MEDIAN_HALF_WIDTH + 1).min(x.len());
            let mut w = x[lo..hi].to_vec();
            w.sort_by(f64::total_cmp);
            w[w.len() / 2]
        })
        .collect()
}

/// Derivative at each sample of a local quadratic least-squares fit over
/// +-DERIVATIVE_HALF_WIDTH samples at the actual times (Savitzky-Golay for uneven sampling).
fn local_quadratic_derivative(t: &[f64], x: &[f64]) -> Vec<f64> {
    (0..x.len())
        .map(|i| {
            let lo = i.saturating_sub(DERIVATIVE_HALF_WIDTH);
            let hi = (i + DERIVATIVE_HALF_WIDTH + 1).min(x.len());
            let mut normal = nalgebra::Matrix3::<f64>::zeros();
            let mut rhs = nalgebra::Vector3::<f64>::zeros();
            for j in lo..hi {
                let d = t[j] - t[i];
                let basis = nalgebra::Vector3::new(1.0, d, d * d);
                normal += basis * basis.transpose();
                rhs += basis * x[j];
            }
            normal
                .lu()
                .solve(&rhs)
                .map_or(0.0, |coefficients| coefficients[1])
        })
        .collect()
}

/// Run boundaries (start index of each run, plus the end) from the smoothed position: a run
/// is one stroke up and back down; it ends at the lowest point after the position falls
/// through mid-stroke, i.e. at the lower reversal. The last run ends at the end of the file.
pub fn split_runs(position: &[f64]) -> Vec<usize> {
    let (lo, hi) = position
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let mid = 0.5 * (lo + hi);
    let crossings = |down: bool| -> Vec<usize> {
        (1..position.len())
            .filter(|&i| {
                let (a, b) = (position[i - 1], position[i]);
                if down {
                    a >= mid && b < mid
                } else {
                    a < mid && b >= mid
                }
            })
            .collect()
    };
    let (downs, ups) = (crossings(true), crossings(false));
    let mut bounds = vec![0];
    for &d in downs.iter().take(downs.len().saturating_sub(1)) {
        let next_up = ups
            .iter()
            .copied()
            .find(|&u| u > d)
            .unwrap_or(position.len());
        let lowest = (d..next_up)
            .min_by(|&a, &b| position[a].total_cmp(&position[b]))
            .unwrap_or(d);
        bounds.push(lowest);
    }
    bounds.push(position.len());
    bounds
}

/// Friction, velocity, runs and fit/validation split of one file.
fn prepare(
    file: &RigFile,
    index: usize,
    area: f64,
    min_speed: f64,
) -> Result<(Vec<Sample>, usize), FileError> {
    let t: Vec<f64> = file.rows.iter().map(|r| r.time).collect();
    let x: Vec<f64> = file.rows.iter().map(|r| r.position).collect();
    let smooth = median_filter(&x);
    let v = local_quadratic_derivative(&t, &smooth);
    let bounds = split_runs(&smooth);
    let runs = bounds.len() - 1;
    if runs < 2 {
        return Err(FileError::new(
            &file.path,
            Location::File,
            format!(
                "found {runs} run(s) in the position signal; at least 2 strokes in and out \
                 are needed to hold some out for validation"
            ),
        ));
    }
    let validation_runs = ((runs as f64 * VALIDATION_FRACTION).round() as usize).clamp(1, runs - 1);
    let first_validation = runs - validation_runs;
    let mut samples = Vec::with_capacity(file.rows.len());
    for run in 0..runs {
        let range = bounds[run]..bounds[run + 1];
        for (row, &velocity) in file.rows[range.clone()].iter().zip(&v[range]) {
            samples.push(Sample {
                time: row.time,
                position: row.position,
                velocity,
                pressure: row.pressure,
                friction: row.force - row.pressure * area,
                file: index,
                run,
                validation: run >= first_validation,
                used: velocity.abs() >= min_speed,
            });
        }
    }
    Ok((samples, runs))
}

/// Candidate effects for this experiment. Each adds terms to the Fig. 4 law plus eq. 9's
/// viscous `B v`; `None` is the baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Effect {
    /// Coulomb and stiction levels linear in the chamber gauge pressure:
    /// `Fcoul(p) = Fcoul + c_c p`, `Fstic(p) = Fstic + c_s p`. The seal's normal force is its
    /// pre-squeeze plus the pressure acting on the seal's flank, so Coulomb friction
    /// `mu N` grows linearly with p (Parker O-Ring Handbook ORD 5700: running friction =
    /// compression part + `f_H` times the projected area; Belforte, Mattiazzo, Mauro and
    /// Tokashiki, "Measurement of friction force in pneumatic cylinders", Tribotest 10
    /// (2003): friction of pneumatic seals rises about linearly with pressure). Both levels
    /// get a coefficient because breakaway and running friction need not scale alike.
    /// They are reported under the model's FMU names, `x.friction_pressure_coefficient`
    /// (c_c) and `x.stiction_pressure_coefficient` (c_s): the rig pressurises one chamber
    /// and vents the other, so its p is the model's sum of both chambers' gauge pressures
    /// (`friction.rs`), and the fitted values carry over to the FMU parameters as they are.
    PressureDependentFriction,
    /// An undeclared steady force `F0` (a spring, gravity, a sensor offset). While sliding
    /// it is the same as friction that is stronger in one direction than the other.
    ConstantLoad,
    /// The pressure acts on an area other than the nominal bore: `(A_eff - A) p`, a force
    /// that grows with pressure but does not change sign with the motion (bore tolerance of
    /// a printed cylinder, a gauge error). The honest rival of pressure-dependent friction.
    EffectiveArea,
    /// Coulomb friction varying along the stroke: `Fcoul + c_x (x - x_mid)` (bore taper,
    /// wear, rod bending).
    PositionDependentFriction,
    /// An undeclared spring: `k (x - x_mid)`, a force along the stroke that does not change
    /// sign with the motion (a hose or cable pulling on the rod, a pressure that changes
    /// with the chamber volume faster than the regulator follows).
    SpringLoad,
}

impl Effect {
    pub const ALL: [Effect; 5] = [
        Effect::PressureDependentFriction,
        Effect::ConstantLoad,
        Effect::EffectiveArea,
        Effect::PositionDependentFriction,
        Effect::SpringLoad,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Effect::PressureDependentFriction => "pressure_dependent_friction",
            Effect::ConstantLoad => "constant_load",
            Effect::EffectiveArea => "effective_area",
            Effect::PositionDependentFriction => "position_dependent_friction",
            Effect::SpringLoad => "spring_load",
        }
    }

    /// The form of the effect this candidate takes (the report's `form`).
    pub fn form(self) -> &'static str {
        match self {
            Effect::PressureDependentFriction => "linear",
            Effect::ConstantLoad => "constant",
            Effect::EffectiveArea => "linear",
            Effect::PositionDependentFriction => "linear",
            Effect::SpringLoad => "linear",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            Effect::PressureDependentFriction => {
                "Fcoul + c_c p and Fstic + c_s p in the Fig. 4 law (p gauge chamber pressure)"
            }
            Effect::ConstantLoad => {
                "Fr(v) + F0: a steady undeclared force (or a direction asymmetry)"
            }
            Effect::EffectiveArea => {
                "Fr(v) + dA p: the pressure acts on A + dA, not on the bore area"
            }
            Effect::PositionDependentFriction => "Fcoul + c_x (x - x_mid) in the Fig. 4 law",
            Effect::SpringLoad => "Fr(v) + k (x - x_mid): an undeclared spring along the stroke",
        }
    }

    /// The effect's own parameters (fitted along with the baseline's), starting at "absent".
    /// How many parameters the effect adds (the length of [`Effect::parameters`], without
    /// building their names: [`predict`] asks for it at every sample).
    fn parameter_count(self) -> usize {
        match self {
            Effect::PressureDependentFriction => 2,
            _ => 1,
        }
    }

    fn parameters(self) -> Vec<Parameter> {
        match self {
            Effect::PressureDependentFriction => vec![
                Parameter::free("x.friction_pressure_coefficient", 0.0, 1e-5),
                Parameter::free("x.stiction_pressure_coefficient", 0.0, 1e-5),
            ],
            Effect::ConstantLoad => vec![Parameter::free("constant_load", 0.0, 1.0)],
            Effect::EffectiveArea => vec![Parameter::free("area_correction", 0.0, 1e-5)],
            Effect::PositionDependentFriction => {
                vec![Parameter::free("coulomb_position_coefficient", 0.0, 100.0)]
            }
            Effect::SpringLoad => vec![Parameter::free("spring_stiffness", 0.0, 100.0)],
        }
    }
}

/// Baseline parameters: the Fig. 4 law and eq. 9's viscous coefficient, all >= 0, named as
/// the FMU parameters of an axis.
/// The number of [`baseline_parameters`].
const BASELINE_COUNT: usize = 5;

fn baseline_parameters() -> Vec<Parameter> {
    vec![
        Parameter::non_negative("coulomb_friction", 3.0, 5.0),
        Parameter::non_negative("stiction_friction", 3.0, 5.0),
        Parameter::non_negative("stribeck_rate", 350.0, 300.0),
        Parameter::non_negative("stribeck_velocity", 5.4e-3, 5e-3),
        Parameter::non_negative("viscous_friction", 100.0, 300.0),
    ]
}

/// Model of `Fr = F - p A` for one sample: Fig. 4 (sign of v times the magnitude) + B v
/// (eq. 9), with the terms of every effect in `effects`. `theta` holds the baseline
/// parameters, then each effect's in the order of `effects`.
fn predict(effects: &[Effect], theta: &[f64], s: &Sample, mid_position: f64) -> f64 {
    let mut coulomb = theta[0];
    let mut stiction = theta[1];
    let mut offset = 0.0;
    let mut k = BASELINE_COUNT;
    for effect in effects {
        let own = &theta[k..];
        match effect {
            Effect::PressureDependentFriction => {
                coulomb += own[0] * s.pressure;
                stiction += own[1] * s.pressure;
            }
            Effect::ConstantLoad => offset += own[0],
            Effect::EffectiveArea => offset += own[0] * s.pressure,
            Effect::PositionDependentFriction => coulomb += own[0] * (s.position - mid_position),
            Effect::SpringLoad => offset += own[0] * (s.position - mid_position),
        }
        k += effect.parameter_count();
    }
    let law = FrictionLaw {
        coulomb,
        stiction,
        decay_rate: theta[2],
        plateau_velocity: theta[3],
    };
    law.sliding_force(s.velocity, s.velocity) + theta[4] * s.velocity + offset
}

/// A fitted model's prediction of `Fr` for a sample.
pub fn prediction(model: &Fitted, s: &Sample, mid_position: f64) -> f64 {
    predict(&model.effects, &model.params, s, mid_position)
}

/// Options of the analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Bore diameter, m.
    pub bore: f64,
    /// Slowest speed fitted, m/s (default [`MIN_SPEED`]).
    pub min_speed: f64,
    pub criteria: Criteria,
}

/// A fitted model with its residuals on every sample.
#[derive(Debug, Clone)]
pub struct Fitted {
    /// The effects added to the baseline, in the order they were selected.
    pub effects: Vec<Effect>,
    pub names: Vec<String>,
    pub params: Vec<f64>,
    pub fit: fit::Fit,
    /// Standard error of each of `params` from the fit's Jacobian (`fit::standard_errors`;
    /// NaN where the fit samples do not determine it, e.g. a value held at its bound 0).
    pub standard_errors: Vec<f64>,
    /// `measured - model` for every sample (used or not).
    pub residual: Vec<f64>,
}

/// Everything the analysis found: the report (without file paths of outputs) and what the
/// plots need.
#[derive(Debug, Clone)]
pub struct Identification {
    pub report: Report,
    pub min_speed: f64,
    pub samples: Vec<Sample>,
    pub baseline: Fitted,
    pub after: Fitted,
    pub mid_position: f64,
    pub pressure_levels: Vec<f64>,
}

/// Starts of the multi-start fit: the Fig. 4 law is not convex in (fs, fv) (the plateau
/// edge moves across the data), so a grid over them, the levels from the data.
fn starts(parameters: &[Parameter], friction_level: f64, from: Option<&[f64]>) -> Vec<Vec<f64>> {
    let mut starts = Vec::new();
    for (rate, plateau) in [
        (30.0, 1e-3),
        (30.0, 5e-3),
        (300.0, 1e-3),
        (300.0, 5e-3),
        (3000.0, 5e-3),
    ] {
        {
            let mut s: Vec<f64> = parameters.iter().map(|p| p.start).collect();
            s[0] = 0.5 * friction_level;
            s[1] = 0.5 * friction_level;
            s[2] = rate;
            s[3] = plateau;
            starts.push(s);
        }
    }
    if let Some(previous) = from {
        let mut s: Vec<f64> = parameters.iter().map(|p| p.start).collect();
        s[..previous.len()].copy_from_slice(previous);
        starts.push(s);
    }
    starts
}

/// Whether the fitted value `v` of `p` sits at its bound 0 (within a millionth of its
/// scale): a one-sided estimate without a standard error.
fn at_bound(p: &Parameter, v: f64) -> bool {
    p.non_negative && v <= p.scale * 1e-6
}

/// The unit of a fitted friction-rig parameter (the baseline's and every effect's).
pub fn unit_of(name: &str) -> Option<&'static str> {
    Some(match name {
        "coulomb_friction" | "stiction_friction" | "constant_load" => "N",
        "stribeck_rate" => "s/m",
        "stribeck_velocity" => "m/s",
        "viscous_friction" => "N s/m",
        "area_correction" => "m^2",
        "x.friction_pressure_coefficient" | "x.stiction_pressure_coefficient" => "N/Pa",
        "coulomb_position_coefficient" | "spring_stiffness" => "N/m",
        _ => return None,
    })
}

/// The baseline extended by `effects`, fitted to the fit samples, from the grid of
/// [`starts`] and, if given, from `previous` (the parameters of a model with the first
/// effects of `effects`; the rest start at "absent").
fn fit_model(effects: &[Effect], samples: &[Sample], mid: f64, previous: Option<&[f64]>) -> Fitted {
    let mut parameters = baseline_parameters();
    for e in effects {
        parameters.extend(e.parameters());
    }
    let fitted: Vec<&Sample> = samples.iter().filter(|s| s.used && !s.validation).collect();
    let residual = |theta: &[f64], out: &mut [f64]| {
        for (o, s) in out.iter_mut().zip(&fitted) {
            *o = s.friction - predict(effects, theta, s, mid);
        }
    };
    let level = median(fitted.iter().map(|s| s.friction.abs()).collect());
    // A model that extends a fitted one by a further effect starts where that one ended
    // (its Fig. 4 shape is found; the grid is for the baseline's non-convex (fs, fv)).
    let starts = match previous {
        Some(p) if effects.len() > 1 => {
            let mut s: Vec<f64> = parameters.iter().map(|q| q.start).collect();
            s[..p.len()].copy_from_slice(p);
            vec![s]
        }
        _ => starts(&parameters, level, previous),
    };
    let fit = fit::multi_start(&residual, fitted.len(), &parameters, &starts);
    let steps: Vec<f64> = parameters
        .iter()
        .zip(&fit.params)
        .map(|(p, v)| (v.abs() * 1e-4).max(p.scale * 1e-6))
        .collect();
    let standard_errors = fit::standard_errors(&residual, fitted.len(), &fit.params, &steps);
    let standard_errors = parameters
        .iter()
        .zip(&fit.params)
        .zip(standard_errors)
        .map(|((p, &v), e)| if at_bound(p, v) { f64::NAN } else { e })
        .collect();
    // A value at its bound is the bound (what is left is the transformation's rounding).
    let params: Vec<f64> = parameters
        .iter()
        .zip(&fit.params)
        .map(|(p, &v)| if at_bound(p, v) { 0.0 } else { v })
        .collect();
    let residual = samples
        .iter()
        .map(|s| s.friction - predict(effects, &params, s, mid))
        .collect();
    Fitted {
        effects: effects.to_vec(),
        names: parameters.iter().map(|p| p.name.clone()).collect(),
        params,
        fit,
        standard_errors,
        residual,
    }
}

/// The baseline (Fig. 4 law + B v) and `effect` fitted to friction samples from another
/// source than the rig's files (the sliding samples of a wrist record,
/// `identify/wrist/equation_error.rs`), as [`identify`] fits them: multi-start
/// Levenberg-Marquardt, the effect's fit started from the baseline's. Returns the
/// effect's fit: parameter names (the baseline's, then the effect's) and values.
pub fn fit_friction(effect: Effect, samples: &[Sample]) -> Option<(Vec<String>, Vec<f64>)> {
    let used: Vec<f64> = samples
        .iter()
        .filter(|s| s.used && !s.validation)
        .map(|s| s.position)
        .collect();
    if used.len() < 2 * (baseline_parameters().len() + effect.parameters().len()) {
        return None;
    }
    let mid = used.iter().sum::<f64>() / used.len() as f64;
    let baseline = fit_model(&[], samples, mid, None);
    let fitted = fit_model(&[effect], samples, mid, Some(&baseline.params));
    Some((fitted.names, fitted.params))
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Residual values of the used samples of one part, split into segments (contiguous used
/// samples of one run of one file).
fn segments<'a>(samples: &[Sample], residual: &'a [f64], validation: bool) -> Vec<&'a [f64]> {
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    for i in 0..=samples.len() {
        let inside = i < samples.len() && samples[i].used && samples[i].validation == validation;
        let same = start.is_some_and(|s| {
            i < samples.len()
                && samples[s].file == samples[i].file
                && samples[s].run == samples[i].run
        });
        match (start, inside && (start.is_none() || same)) {
            (None, true) => start = Some(i),
            (Some(_), true) => {}
            (Some(s), false) => {
                out.push(&residual[s..i]);
                start = inside.then_some(i);
            }
            (None, false) => {}
        }
    }
    out
}

fn rmse(samples: &[Sample], residual: &[f64], validation: bool) -> f64 {
    let (sum, n) = samples
        .iter()
        .zip(residual)
        .filter(|(s, _)| s.used && s.validation == validation)
        .fold((0.0, 0usize), |(sum, n), (_, r)| (sum + r * r, n + 1));
    (sum / n.max(1) as f64).sqrt()
}

fn one(value: f64) -> Values {
    Values::from([(COLUMN.to_string(), value)])
}

fn summary(m: &Fitted, samples: &[Sample], lags: usize) -> ModelSummary {
    let validation = segments(samples, &m.residual, true);
    let w = residual::whiteness(&validation, lags);
    let r = residual::autocorrelation(&validation, lags);
    ModelSummary {
        parameters: m
            .names
            .iter()
            .cloned()
            .zip(m.params.iter().copied())
            .collect(),
        standard_errors: m
            .names
            .iter()
            .cloned()
            .zip(m.standard_errors.iter().copied())
            .filter(|(_, e)| e.is_finite())
            .collect(),
        rmse: one(rmse(samples, &m.residual, false)),
        validation_rmse: one(rmse(samples, &m.residual, true)),
        residual_whiteness: one(w.fraction_inside),
        residual_autocorrelation_mean_square: one(w.mean_square),
        residual_autocorrelation: [(COLUMN.to_string(), r)].into(),
        bic: m.fit.bic(),
    }
}

/// Sensitivities of the model output to every parameter of the candidate model (the
/// baseline's and the effect's own) at the fitted baseline with the effect absent, on the
/// used fit samples: the regressors of the score (Lagrange-multiplier) test. The baseline's
/// columns are included so that the effect's terms are judged net of what re-adjusting the
/// baseline parameters could do with them.
fn sensitivities(effect: Effect, baseline: &[f64], samples: &[&Sample], mid: f64) -> Vec<Vec<f64>> {
    let mut parameters = baseline_parameters();
    parameters.extend(effect.parameters());
    let mut theta: Vec<f64> = baseline.to_vec();
    theta.extend(effect.parameters().iter().map(|p| p.start));
    (0..parameters.len())
        .map(|j| {
            let h = parameters[j].scale * 1e-4;
            let mut plus = theta.clone();
            plus[j] += h;
            samples
                .iter()
                .map(|s| {
                    (predict(&[effect], &plus, s, mid) - predict(&[effect], &theta, s, mid)) / h
                })
                .collect()
        })
        .collect()
}

/// Correlations of the baseline residual (used samples, fit and validation) with the
/// signals an engineer would look at first.
fn correlations(samples: &[Sample], residual: &[f64]) -> Values {
    let used: Vec<(&Sample, f64)> = samples
        .iter()
        .zip(residual.iter().copied())
        .filter(|(s, _)| s.used)
        .collect();
    let e: Vec<f64> = used.iter().map(|u| u.1).collect();
    let signal = |f: fn(&Sample) -> f64| -> Vec<f64> { used.iter().map(|u| f(u.0)).collect() };
    let direction = |s: &Sample| s.velocity.signum();
    [
        ("pressure", signal(|s| s.pressure)),
        ("velocity", signal(|s| s.velocity)),
        ("position", signal(|s| s.position)),
        ("direction", signal(direction)),
        (
            "pressure_x_direction",
            signal(|s| s.pressure * s.velocity.signum()),
        ),
        (
            "position_x_direction",
            signal(|s| s.position * s.velocity.signum()),
        ),
    ]
    .into_iter()
    .map(|(name, sig)| (name.to_string(), residual::correlation(&e, &sig)))
    .collect()
}

/// Runs the whole analysis on the files of one seal type (all pressure levels jointly).
pub fn identify(files: &[RigFile], options: &Options) -> Result<Identification, FileError> {
    let area = std::f64::consts::PI * (0.5 * options.bore).powi(2);
    let mut samples = Vec::new();
    let mut method = vec![
        format!("friction Fr = F - p A with A = pi (bore/2)^2 = {area:.4e} m^2 (the force against the motion; the authors' p A - F is -Fr)"),
        format!("first {START_UP_SAMPLES} rows of each file dropped (start-up values)"),
        "velocity: 5-sample median of the position, then the derivative of a local quadratic least-squares fit over +-8 samples".to_string(),
        format!("samples slower than {} mm/s left out (reversals, pre-sliding)", options.min_speed * 1e3),
        "baseline: Fig. 4 law + B v, fitted to all pressure levels jointly; multi-start Levenberg-Marquardt".to_string(),
        format!("whiteness over lags 1..={} of the validation residual, 99 % band 2.576/sqrt(N)", options.criteria.whiteness_lags),
    ];
    let mut all_fit_runs = std::collections::BTreeSet::new();
    let mut all_validation_runs = std::collections::BTreeSet::new();
    for (index, file) in files.iter().enumerate() {
        let (prepared, runs) = prepare(file, index, area, options.min_speed)?;
        let first_validation = prepared
            .iter()
            .find(|s| s.validation)
            .map_or(runs, |s| s.run);
        all_fit_runs.extend(1..=first_validation);
        all_validation_runs.extend(first_validation + 1..=runs);
        method.push(format!(
            "{}: {runs} runs, fit runs 1-{first_validation}, validation runs {}-{runs}, mean pressure {:.3} bar",
            file.path.display(),
            first_validation + 1,
            prepared.iter().map(|s| s.pressure).sum::<f64>() / prepared.len() as f64 * 1e-5
        ));
        samples.extend(prepared);
    }
    let count = |validation: bool| {
        samples
            .iter()
            .filter(|s| s.used && s.validation == validation)
            .count()
    };
    let (fit_samples, validation_samples) = (count(false), count(true));
    let min_samples = 50;
    if fit_samples < min_samples || validation_samples < min_samples {
        let path = files.first().map_or_else(PathBuf::new, |f| f.path.clone());
        return Err(FileError::new(
            &path,
            Location::File,
            format!("only {fit_samples} fit and {validation_samples} validation samples faster than {} mm/s; need {min_samples} of each", options.min_speed * 1e3),
        ));
    }
    let mut speeds: Vec<f64> = samples
        .iter()
        .filter(|s| s.used)
        .map(|s| s.velocity.abs())
        .collect();
    speeds.sort_by(f64::total_cmp);
    let percentile = |q: f64| speeds[((speeds.len() - 1) as f64 * q) as usize] * 1e3;
    method.push(format!(
        "fitted speeds: 5-95 % range {:.1}-{:.1} mm/s; where the data hold few distinct speeds the Fig. 4 shape (fs, fv and the split between Fcoul and Fstic) is weakly identified: read it as a fit, not as the seal's Stribeck curve",
        percentile(0.05),
        percentile(0.95)
    ));
    let used_positions: Vec<f64> = samples
        .iter()
        .filter(|s| s.used)
        .map(|s| s.position)
        .collect();
    let mid = used_positions.iter().sum::<f64>() / used_positions.len() as f64;
    let lags = options.criteria.whiteness_lags;

    let baseline = fit_model(&[], &samples, mid, None);
    let baseline_summary = summary(&baseline, &samples, lags);
    let scores = residual_scores(&baseline, &samples, mid);
    let rule = options.criteria.rule;
    let selection = select(&samples, mid, &baseline, &rule);
    method.push(format!(
        "decision: forward selection, each step the candidate with the lowest validation RMSE among those that pass the blocked test against the model before it (validation runs as blocks; {}), then a backward check that every effect still passes against the model without it; whiteness and spectra are diagnostics only",
        rule_text(&rule)
    ));
    method.extend(selection.notes.iter().cloned());
    let mut order: Vec<usize> = (0..scores.len()).collect();
    order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
    let first = selection.steps.first().map(|s| s.0.effects[0]);
    let candidates: Vec<Candidate> = selection
        .first_round
        .iter()
        .enumerate()
        .map(|(i, (fitted, evidence))| {
            let e = Effect::ALL[i];
            let s = summary(fitted, &samples, lags);
            let verdict = match (Some(e) == first, evidence.verdict(&rule)) {
                (true, Ok(text)) => format!("accepted: {text}"),
                (false, Ok(text)) => {
                    format!("passes the rule but another candidate validates better: {text}")
                }
                (_, Err(text)) => format!("rejected: {text}"),
            };
            Candidate {
                effect: e.name().to_string(),
                form: e.form().to_string(),
                description: e.description().to_string(),
                parameters: s.parameters.clone(),
                standard_errors: s.standard_errors.clone(),
                rmse: s.rmse.clone(),
                validation_rmse: s.validation_rmse.clone(),
                residual_whiteness: s.residual_whiteness.clone(),
                residual_autocorrelation_mean_square: s
                    .residual_autocorrelation_mean_square
                    .clone(),
                bic: s.bic,
                residual_score: scores[i],
                rank: order.iter().position(|&o| o == i).unwrap_or(0) + 1,
                validation_improvement: evidence.gain,
                accepted: Some(e) == first,
                verdict,
                evidence: Some(*evidence),
            }
        })
        .collect();
    let after = selection
        .steps
        .last()
        .map_or_else(|| baseline.clone(), |s| s.0.clone());
    let after_summary = summary(&after, &samples, lags);
    let effects: Vec<EffectStep> = selection
        .steps
        .iter()
        .map(|(model, evidence)| {
            let added = *model.effects.last().expect("a step adds an effect");
            let s = summary(model, &samples, lags);
            let own: Values = added
                .parameters()
                .iter()
                .map(|p| (p.name.clone(), s.parameters[&p.name]))
                .collect();
            EffectStep {
                effect: added.name().to_string(),
                form: added.form().to_string(),
                parameters: own,
                validation_rmse: s.validation_rmse,
                evidence: *evidence,
            }
        })
        .collect();
    let confidence = confidence(&candidates, &effects, &rule);
    let mut pressure_levels: Vec<f64> = (0..files.len())
        .map(|f| {
            let p: Vec<f64> = samples
                .iter()
                .filter(|s| s.file == f)
                .map(|s| s.pressure)
                .collect();
            p.iter().sum::<f64>() / p.len().max(1) as f64
        })
        .collect();
    pressure_levels.sort_by(f64::total_cmp);
    let report = Report {
        kind: "friction_rig".to_string(),
        data: DataSource::Many(files.iter().map(|f| f.path.display().to_string()).collect()),
        samples: fit_samples + validation_samples,
        fit_samples,
        validation_samples,
        fit_window: Window::Runs {
            runs: all_fit_runs.into_iter().collect(),
        },
        validation_window: Window::Runs {
            runs: all_validation_runs.into_iter().collect(),
        },
        method,
        baseline: baseline_summary,
        settings: Vec::new(),
        residual_correlations: [(
            COLUMN.to_string(),
            correlations(&samples, &baseline.residual),
        )]
        .into(),
        residual_spectrum: Default::default(),
        candidates,
        screened_out: Vec::new(),
        criteria: options.criteria.clone(),
        effect: effects.first().map(|e| e.effect.clone()),
        effects,
        after: after_summary,
        confidence,
        suggested_experiment: None,
        calibrated_parameters: None,
    };
    Ok(Identification {
        report,
        min_speed: options.min_speed,
        samples,
        baseline,
        after,
        mid_position: mid,
        pressure_levels,
    })
}

/// The rule's thresholds in words, for the report's method.
pub fn rule_text(rule: &Rule) -> String {
    format!(
        "an effect must lower the pooled validation RMSE by {:.0} %, significantly over the blocks (one-sided paired t test on the log ratio of block sums of squares, p < {}) and in {:.0} % of them",
        100.0 * rule.min_gain,
        rule.alpha,
        100.0 * rule.min_share_improved
    )
}

/// Ranking of the candidates before they are fitted: the share of the baseline residual
/// each candidate's terms explain beyond what the baseline's own sensitivities explain
/// (non-zero for those only through the kinks of the Fig. 4 law and parameters held at
/// their bounds).
fn residual_scores(baseline: &Fitted, samples: &[Sample], mid: f64) -> Vec<f64> {
    let fit_used: Vec<&Sample> = samples.iter().filter(|s| s.used && !s.validation).collect();
    let fit_residual: Vec<f64> = samples
        .iter()
        .zip(&baseline.residual)
        .filter(|(s, _)| s.used && !s.validation)
        .map(|(_, r)| *r)
        .collect();
    let base_columns = baseline_parameters().len();
    let explained = |e: Effect, columns: usize| {
        let mut s = sensitivities(e, &baseline.params, &fit_used, mid);
        s.truncate(columns);
        residual::explained_fraction(&fit_residual, &s)
    };
    let baseline_explained = explained(Effect::ConstantLoad, base_columns);
    Effect::ALL
        .iter()
        .map(|&e| (explained(e, usize::MAX) - baseline_explained).max(0.0))
        .collect()
}

/// Sum of squared residuals of each validation run of each file: the blocks of the
/// decision rule (`evidence.rs`). A stroke is one pass of the seal over the bore, the
/// natural unit of repetition of the experiment.
fn validation_blocks(samples: &[Sample], residual: &[f64]) -> Vec<f64> {
    let mut blocks: std::collections::BTreeMap<(usize, usize), f64> = Default::default();
    for (s, r) in samples.iter().zip(residual) {
        if s.used && s.validation {
            *blocks.entry((s.file, s.run)).or_default() += r * r;
        }
    }
    blocks.into_values().collect()
}

/// Most effects the selection adds: the rig's force balance has two physical corrections
/// to the bore-area model (friction and force offsets that scale with pressure) and one
/// more for a load the experimenter did not declare.
const MAX_EFFECTS: usize = 3;

/// What the forward selection found: each accepted model with its evidence against the
/// model before it, the first round's fits (one per [`Effect::ALL`], against the
/// baseline), and notes for the report's method.
struct Selection {
    steps: Vec<(Fitted, Evidence)>,
    first_round: Vec<(Fitted, Evidence)>,
    notes: Vec<String>,
}

/// Forward selection: from the baseline, each round fits every effect not yet in the model
/// together with it (every parameter refitted), keeps the one with the lowest validation
/// error among those the rule accepts against the current model, and stops when none
/// passes. Then each accepted effect must still pass against the model refitted without
/// it (backward check), or it is dropped.
fn select(samples: &[Sample], mid: f64, baseline: &Fitted, rule: &Rule) -> Selection {
    let blocks = |m: &Fitted| validation_blocks(samples, &m.residual);
    let mut current = baseline.clone();
    let mut steps: Vec<(Fitted, Evidence)> = Vec::new();
    let mut first_round = Vec::new();
    let mut notes = Vec::new();
    while steps.len() < MAX_EFFECTS {
        let remaining: Vec<Effect> = Effect::ALL
            .into_iter()
            .filter(|e| !current.effects.contains(e))
            .collect();
        let reference = blocks(&current);
        let fits: Vec<(Fitted, Evidence)> = remaining
            .par_iter()
            .map(|&e| {
                let mut effects = current.effects.clone();
                effects.push(e);
                let m = fit_model(&effects, samples, mid, Some(&current.params));
                let evidence = Evidence::between(&reference, &blocks(&m));
                (m, evidence)
            })
            .collect();
        if first_round.is_empty() {
            first_round = fits.clone();
        }
        let best = fits
            .iter()
            .filter(|(_, e)| e.verdict(rule).is_ok())
            .min_by(|a, b| a.1.gain.total_cmp(&b.1.gain).reverse());
        let Some(best) = best.cloned() else {
            break;
        };
        notes.push(format!(
            "step {}: {} added ({})",
            steps.len() + 1,
            best.0.effects.last().expect("an effect").name(),
            best.1.describe()
        ));
        current = best.0.clone();
        steps.push(best);
    }
    // Backward check: an effect that a later one made redundant is dropped.
    while steps.len() > 1 {
        let full = &steps.last().expect("steps").0;
        let redundant = full.effects.iter().enumerate().find_map(|(i, e)| {
            let mut without = full.effects.clone();
            without.remove(i);
            let m = fit_model(&without, samples, mid, Some(&params_without(full, i)));
            let evidence = Evidence::between(&blocks(&m), &blocks(full));
            evidence.verdict(rule).err().map(|why| (*e, why))
        });
        let Some((effect, why)) = redundant else {
            break;
        };
        notes.push(format!(
            "backward check: {} dropped, the model without it is as good ({why})",
            effect.name()
        ));
        let kept: Vec<Effect> = full
            .effects
            .iter()
            .copied()
            .filter(|e| *e != effect)
            .collect();
        steps = cumulative(&kept, samples, mid, baseline, &blocks);
    }
    Selection {
        steps,
        first_round,
        notes,
    }
}

/// The parameters of `model` less those of its `i`-th effect: the start of its refit
/// without that effect (every other parameter where the full fit left it).
fn params_without(model: &Fitted, i: usize) -> Vec<f64> {
    let base = baseline_parameters().len();
    let own = |e: &Effect| e.parameters().len();
    let start = base + model.effects[..i].iter().map(own).sum::<usize>();
    let end = start + own(&model.effects[i]);
    [&model.params[..start], &model.params[end..]].concat()
}

/// The models baseline + `effects[..=k]` for every k, refitted in turn, each with its
/// evidence against the one before it.
fn cumulative(
    effects: &[Effect],
    samples: &[Sample],
    mid: f64,
    baseline: &Fitted,
    blocks: &dyn Fn(&Fitted) -> Vec<f64>,
) -> Vec<(Fitted, Evidence)> {
    let mut previous = baseline.clone();
    let mut steps = Vec::new();
    for k in 0..effects.len() {
        let m = fit_model(&effects[..=k], samples, mid, Some(&previous.params));
        let evidence = Evidence::between(&blocks(&previous), &blocks(&m));
        previous = m.clone();
        steps.push((m, evidence));
    }
    steps
}

/// The statement of the report: what was added and how firmly, or why nothing was.
fn confidence(candidates: &[Candidate], effects: &[EffectStep], rule: &Rule) -> Confidence {
    let mut order: Vec<usize> = (0..candidates.len()).collect();
    order.sort_by(|&a, &b| {
        candidates[b]
            .validation_improvement
            .total_cmp(&candidates[a].validation_improvement)
    });
    let best = order.first().map(|&i| &candidates[i]);
    let runner = order.get(1).map(|&i| &candidates[i]);
    let statement = if effects.is_empty() {
        match best {
            Some(b) => format!(
                "no candidate earns its place ({}): the best, {}, {}",
                rule_text(rule),
                b.effect,
                b.verdict
            ),
            None => "no candidates were fitted".to_string(),
        }
    } else {
        let steps: Vec<String> = effects
            .iter()
            .map(|e| format!("{} ({}: {})", e.effect, e.form, e.evidence.describe()))
            .collect();
        format!(
            "added in turn, each against the model before it on runs the fits never saw: {}. BIC values assume white errors and overstate the evidence; the blocked validation test is the one to trust.",
            steps.join("; then ")
        )
    };
    Confidence {
        statement,
        best_improvement: best.map_or(0.0, |c| c.validation_improvement),
        runner_up: runner.map(|r| r.effect.clone()),
        runner_up_improvement: runner.map(|r| r.validation_improvement),
        not_distinguishable: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameter_counts_are_the_lengths_of_the_parameter_lists_and_each_has_a_unit() {
        assert_eq!(BASELINE_COUNT, baseline_parameters().len());
        for p in baseline_parameters() {
            assert!(unit_of(&p.name).is_some(), "{}", p.name);
        }
        for e in Effect::ALL {
            assert_eq!(e.parameter_count(), e.parameters().len(), "{e:?}");
            for p in e.parameters() {
                assert!(unit_of(&p.name).is_some(), "{}", p.name);
            }
        }
    }

    #[test]
    fn parses_si_units_and_drops_the_start_up_rows() {
        let text: String = (0..40)
            .map(|i| {
                format!(
                    "{}\t3.5\t0.5\t1.0\t{}\t2.0\t100.0\n",
                    i * 10,
                    i as f64 * 0.5
                )
            })
            .collect();
        let file = parse(Path::new("f.csv"), &text).unwrap();
        assert_eq!(file.rows.len(), 40 - START_UP_SAMPLES);
        let first = file.rows[0];
        assert!((first.time - 0.15).abs() < 1e-12); // 150 ms
        assert!((first.position - 7.5e-3).abs() < 1e-12); // 7.5 mm
        assert!((first.pressure - 2e5).abs() < 1e-9); // 2 bar gauge
    }

    #[test]
    fn errors_name_the_line() {
        let good = "0 1 1 1 1 1 1\n";
        let e = parse(Path::new("f.csv"), &format!("{good}10 1 1 x 1 1 1\n")).unwrap_err();
        assert_eq!(e.location, Location::Line(2));
        let e = parse(Path::new("f.csv"), &format!("{good}{good}")).unwrap_err();
        assert_eq!(e.location, Location::Line(2));
        let e = parse(Path::new("f.csv"), &format!("{good}\n20 1 1 1 1 1\n")).unwrap_err();
        assert_eq!(e.location, Location::Line(3));
        assert_eq!(
            parse(Path::new("f.csv"), "").unwrap_err().location,
            Location::File
        );
    }

    #[test]
    fn derivative_of_a_parabola_is_exact_at_uneven_times() {
        let t: Vec<f64> = (0..40)
            .map(|i| i as f64 * 0.01 + if i % 3 == 0 { 0.002 } else { 0.0 })
            .collect();
        let x: Vec<f64> = t.iter().map(|t| 1.0 + 2.0 * t - 3.0 * t * t).collect();
        let v = local_quadratic_derivative(&t, &x);
        for (t, v) in t.iter().zip(v) {
            assert!((v - (2.0 - 6.0 * t)).abs() < 1e-9);
        }
    }

    #[test]
    fn finds_every_stroke_of_a_triangle_wave() {
        // Five in-out strokes, starting part-way up the first.
        let x: Vec<f64> = (0..1000)
            .map(|i| {
                let phase = (i as f64 / 200.0 + 0.3).fract();
                if phase < 0.5 {
                    phase
                } else {
                    1.0 - phase
                }
            })
            .collect();
        let bounds = split_runs(&x);
        assert_eq!(bounds.len() - 1, 5, "{bounds:?}");
        for b in &bounds[1..bounds.len() - 1] {
            assert!(x[*b] < 0.01, "boundary at x = {}", x[*b]);
        }
    }
}
