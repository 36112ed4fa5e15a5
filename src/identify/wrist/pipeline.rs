//! The wrist-record identification (issue 4, steps 1-6): calibrate the paper's model on the
//! fit window, rank the candidate effects by what the baseline residual says, fit each with
//! the baseline's parameters, score all on the validation window the fits never saw, accept
//! one only when it clearly earns its place.
//!
//! Every model is scored by multiple shooting ([`super::shooting::predict`]): restarted from
//! the measured state every `horizon` samples (position, and the pressures where measured;
//! on a position-only axis the model carries the pressures over as the observer), so the
//! error stays a smooth function of the parameters although the PWM switch times depend on
//! the state. Residuals of each column are divided by the column's noise level (estimated
//! from second differences), so position and pressure weigh alike.
//!
//! Calibrated baseline parameters, per measured axis: `coulomb_friction`,
//! `stiction_friction`, `viscous_friction` (`params.rs` documents them as the uncertain
//! ones: Fig. 4 gives friction for one rig and the viscous coefficient is not given),
//! bounded to [0.5, 2] times the rig's values.
//! Held at their rig values: orifice area, valve delays and the Stribeck shape (the paper
//! gives them; freeing them lets a baseline absorb leaks and line effects that the
//! candidates must explain). Initial pressures: not fitted; where measured they are set
//! from the record's first sample ([`super::initial_pressures`]: the calibrated settings
//! start there, while multiple shooting restarts from the measured pressures anyway); on
//! position-only data the rig's, which the observer forgets within a few carrier periods.
//!
//! Every fitted parameter has a standard error from the fit's Jacobian at the optimum
//! (`sigma^2 (J^T J)^-1`, [`fit::standard_errors`]); the residuals of a short prediction
//! are correlated, so these are lower bounds on the uncertainty.
//!
//! Starts: the rig's values, and with pressures the equation-error estimate of eq. (9)
//! ([`super::equation_error::piston_forces`]); position only: the rig's values and all
//! three 20 % higher. Levenberg-Marquardt from each (in parallel), best kept.

use rayon::prelude::*;

use super::axis_cache::AxisCache;
use super::candidates::{Candidate, Scale, LIBRARY};
use super::equation_error::{piston_forces, AxisSignals, Settings as EquationSettings};
use super::records::Part;
use super::shooting::{predict, Observed, Prediction, Settings};
use crate::identify::evidence::{Evidence, Rule};
use crate::identify::fit::{self, least_squares_with, Parameter};
use crate::identify::report::{Criteria, Values};
use crate::identify::residual;
use crate::io::data::Record;
use crate::model::WristParams;
use crate::simulation::Configuration;
use crate::variables::{self, AXIS_NAMES};

/// Settings of a wrist identification.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Share of the record (in time, from its start) used for fitting; the rest validates.
    pub fit_fraction: f64,
    /// Longest fit window of one record, s (after the observer's warm-up): a longer record
    /// gives its extra length to the validation window. The fit's cost grows with its
    /// window, every prediction of every fit; the decision's evidence grows with the
    /// validation window, whose prediction is made once per model scored. So a record
    /// recorded longer costs little more and gives a firmer verdict, where fitting 70 % of
    /// it made a 16 s record cost 4.5 times a 4 s one.
    pub max_fit_seconds: f64,
    pub shooting: Settings,
    pub criteria: Criteria,
    /// Relative uncertainties of rig settings declared in the rig TOML, by FMU name
    /// (added to, or replacing, [`DEFAULT_UNCERTAINTY`]).
    pub uncertainty: Vec<(String, f64)>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            fit_fraction: 0.7,
            max_fit_seconds: 3.0,
            shooting: Settings::default(),
            criteria: Criteria::default(),
            uncertainty: Vec::new(),
        }
    }
}

/// The baseline parameters calibrated on each measured axis.
pub const CALIBRATED: [&str; 3] = ["coulomb_friction", "stiction_friction", "viscous_friction"];

/// Rig settings a rig may not match as declared, with the relative uncertainty each is
/// taken to have unless the rig TOML's `[uncertainty]` table says otherwise: the flow
/// control valve's effective orifice area (a needle valve set by hand and read off a scale;
/// +-10 %). Table 1's valve delays, the sensor gain and the supply pressure are taken as
/// declared by default: a user who doubts them declares an uncertainty and they are
/// calibrated too. A setting calibrated outside its uncertainty is reported as such, never
/// as an effect (`Identification::settings`).
pub const DEFAULT_UNCERTAINTY: [(&str, f64); 1] = [("orifice_area", 0.10)];

/// How far beyond its declared uncertainty a setting may be calibrated to explain a record
/// no effect explains better, in units of the uncertainty. The baseline and every
/// candidate calibrate the settings within their uncertainty (a setting free over a wider
/// range stands in for the effects that act on the same flows: an orifice area at 0.8
/// of declared took a line's restriction and most of a leak); when the baseline leaves a
/// setting at the edge of its uncertainty, the settings are calibrated again within this
/// many uncertainties, and that model (no effect, settings off) is a rival every effect
/// must beat significantly (`settings_rival`). When the rival explains the record as well
/// as the first effect named, the selection runs again with the rival as its baseline, so
/// that a setting that is off and an effect can both be found.
pub const SETTING_REACH: f64 = 3.0;

/// The settings calibrated on the measured `axes`: the per-axis defaults of
/// [`DEFAULT_UNCERTAINTY`] (with `defaults`) and every declared one, by FMU name, with
/// their relative uncertainties (a declared one replaces the default; 0 takes a default
/// out).
///
/// From the position alone the defaults are not calibrated with the baseline but make a
/// rival: the orifice area shapes the motion only through the chamber pressures, as every
/// leak, line and heat exchange does. Calibrated within +-10 % in the baseline it took half
/// of a seal leak's gain on the 8 s one-axis record (-26 % instead of -47 %,
/// tests/identify_wrist_data.rs); held at its declared value with no rival, an orifice at
/// 0.8 of declared was named a line (tube_dynamics) on null and leak records of the survey.
/// So the baseline holds it, and the model "no effect, the orifice off" (within
/// [`SETTING_REACH`] uncertainties, `settings_rival`) is a rival every effect named from
/// the position must beat significantly.
fn uncertain_settings(
    declared: &[(String, f64)],
    axes: &[usize],
    defaults: bool,
) -> Vec<(String, f64)> {
    let defaults: &[(&str, f64)] = if defaults { &DEFAULT_UNCERTAINTY } else { &[] };
    let mut out: Vec<(String, f64)> = axes
        .iter()
        .flat_map(|&i| {
            defaults
                .iter()
                .map(move |(p, u)| (format!("{}.{p}", AXIS_NAMES[i]), *u))
        })
        .collect();
    for (name, u) in declared {
        out.retain(|(n, _)| n != name);
        let axis_measured = name
            .split_once('.')
            .is_none_or(|(prefix, _)| axes.iter().any(|&i| AXIS_NAMES[i] == prefix));
        if *u > 0.0 && axis_measured {
            out.push((name.clone(), *u));
        }
    }
    out
}

/// The bounds of the uncertain `settings` (name, relative uncertainty): `reach` times the
/// uncertainty either side of the rig's value.
fn setting_bounds<'s>(
    rig: &'s WristParams,
    settings: &'s [(String, f64)],
    reach: f64,
) -> impl Iterator<Item = (String, f64, f64)> + 's {
    settings.iter().map(move |(n, u)| {
        let v = value_of(rig, n);
        let r = reach * u;
        (n.clone(), v * (1.0 - r).max(0.05), v * (1.0 + r))
    })
}

/// The calibrated baseline parameters stay within these factors of the rig's values: Fig. 4
/// measured the friction on this rig, so a factor 2 either way is generous for another
/// unit, and unbounded the friction and viscous coefficients trade against an undeclared
/// load or leak (a Coulomb level of 0 and a viscous one 8 times the paper's on a tilted
/// record), which the candidate fits then cannot undo.
const BOUND_LOW: f64 = 0.5;
const BOUND_HIGH: f64 = 2.0;

/// The start of the record the fit window leaves out, s: its restarts are wrong for every
/// model alike, and their squares would set the calibration.
/// - Position only, the chamber pressures there are the observer's (`shooting.rs`), which
///   starts from the rig's initial pressures, not the rig's: on the synthetic null record
///   (tests/identify_wrist_data.rs) the first two 90 ms predictions were off by 700 and
///   160 um at the true parameters (15 um after), 95 % of the fit window's squares
///   (friction and viscous coefficients at their bounds on every position-only record).
/// - With pressures, the start transient (the first step of the reference from rest) is
///   where the restart velocity, smoothed over five samples, is furthest off: on the null
///   record the predictions at the true parameters were 57 um rms over the first 0.3 s and
///   8.6 um after it, and the calibration had put the x Coulomb friction at half the rig's,
///   stiction and viscous at twice (truth: 1.12, 0.9 and 1.25 times); without the start it
///   gives 4.20, 2.29 and 88.9 for the truth's 4.06, 2.38 and 91.9 (3 % friction drift).
pub const OBSERVER_WARM_UP: f64 = 0.3;

/// Forward-difference step of the fits, in units of each parameter's magnitude.
pub(super) const STEP: f64 = 0.02;

/// Evaluation budget of a candidate's Levenberg-Marquardt fit, in units of (parameters + 1):
/// about this many Jacobians. 3 stopped the joint fits of a leak or a line with the baseline
/// before the baseline friction had moved back from where the calibration without the
/// effect had put it. Position only: 3, as the prediction there also runs the pressure
/// observer over the whole record (`shooting.rs`), several times the cost.
pub(super) const PATIENCE: usize = 6;

/// Relative change of the sum of squares, and of the parameters, that ends a fit: the
/// residuals are noise-normalised, so their sum of squares is about their count (thousands)
/// and 1e-4 of it is below one unit of chi-square, far under what the decision rule can
/// tell apart; the parameters' standard errors are per cents. The crate's default (a few
/// machine epsilons) spent every fit's whole budget.
pub(super) const TOLERANCE: f64 = 1e-4;
pub(super) const PATIENCE_POSITION_ONLY: usize = 3;

/// One scored model: its parameters and predictions on both windows.
#[derive(Debug, Clone)]
pub struct Scored {
    pub params: WristParams,
    /// Fitted parameters by FMU name.
    pub values: Values,
    pub fit: Prediction,
    pub validation: Prediction,
    /// Standard error of each fitted parameter, by FMU name ([`fit::standard_errors`] on
    /// the noise-normalised fit-window residual).
    pub standard_errors: Values,
    /// Normalised sum of squares on the fit window and its count.
    pub fit_sum_of_squares: f64,
    pub fitted_count: usize,
}

/// A fitted candidate with its scores.
#[derive(Debug, Clone)]
pub struct FittedCandidate {
    pub candidate: Candidate,
    pub scored: Scored,
    /// How its Levenberg-Marquardt fit went (start, evaluations, termination).
    pub fit_note: String,
    pub residual_score: f64,
    /// Against the model it was added to, on the validation blocks.
    pub evidence: Evidence,
}

/// One effect of the forward selection: the candidate added and the model after it.
#[derive(Debug, Clone)]
pub struct Step {
    pub candidate: Candidate,
    pub scored: Scored,
    /// The model with it against the model before it.
    pub evidence: Evidence,
}

/// The result of a wrist identification.
#[derive(Debug, Clone)]
pub struct Identification {
    /// The sample times of the records joined (`records::joined_times`), s.
    pub times: Vec<f64>,
    pub columns: Vec<String>,
    /// Noise level estimated per column (SI).
    pub noise: Vec<f64>,
    /// Every record's fit and validation windows, in its own time, s.
    pub windows: Vec<[[f64; 2]; 2]>,
    pub pressures: bool,
    pub baseline: Scored,
    /// The first round of the selection: the candidates fitted on the baseline.
    pub candidates: Vec<FittedCandidate>,
    /// The first round's candidates the score test left unfitted: each with its score and
    /// rank.
    pub screened_out: Vec<(Candidate, f64, usize)>,
    /// The effects accepted, in order; the last one's model is the one recommended.
    pub steps: Vec<Step>,
    /// The settings calibrated as uncertain: FMU name, declared value, relative
    /// uncertainty.
    pub settings: Vec<(String, f64, f64)>,
    /// When rivals stay: the experiment that would tell the first two apart.
    pub suggested_experiment: Option<crate::identify::report::Suggestion>,
    /// Index into `candidates` of the first accepted one.
    pub accepted: Option<usize>,
    pub verdicts: Vec<String>,
    /// Position only: the effect that passed the decision rule and the others the record
    /// does not tell apart from it (`estimate.rs`), when none is named for that reason.
    pub not_distinguishable: Vec<&'static str>,
    pub ranks: Vec<usize>,
    pub method: Vec<String>,
    /// The signals the residual is compared with, on the joined sample numbering
    /// (`signals.rs`).
    pub signals: Vec<(String, Vec<f64>)>,
}

/// The parameters `names` (FMU names) of `base` set to `values`.
pub fn with_values(base: &WristParams, names: &[String], values: &[f64]) -> WristParams {
    let mut c = Configuration {
        params: *base,
        ..Configuration::default()
    };
    for (name, &v) in names.iter().zip(values) {
        variables::by_name(name)
            .expect("a parameter of the table")
            .set_parameter(&mut c, v);
    }
    c.params
}

fn value_of(params: &WristParams, name: &str) -> f64 {
    let c = Configuration {
        params: *params,
        ..Configuration::default()
    };
    variables::by_name(name)
        .and_then(|v| v.parameter(&c))
        .unwrap_or(f64::NAN)
}

/// Noise level of a measured column ([`super::noise::level`]: the median absolute
/// difference of the least contaminated order, scaled to a standard deviation).
pub fn noise_level(values: &[f64]) -> f64 {
    super::noise::level(values)
}

/// Bounds of parameters by name: (name, lowest, highest).
type Bounds = Vec<(String, f64, f64)>;

pub(super) struct Problem<'a> {
    /// The records fitted together, each with its windows (`records.rs`).
    parts: Vec<Part<'a>>,
    /// Each record's observations, prepared once (`shooting.rs`).
    observed: Vec<Observed>,
    /// Recent one-axis fit-window predictions (`axis_cache.rs`).
    cache: AxisCache,
    options: &'a Options,
    noise: Vec<f64>,
    pub(super) n_fit: usize,
    /// Bounds of the calibrated baseline parameters, by name.
    bounds: Bounds,
    /// Whether every measured axis has its pressures.
    pub(super) pressures: bool,
    /// The rig settings calibrated as uncertain, with their declared values.
    pub(super) declared: Vec<(String, f64)>,
}

impl Problem<'_> {
    /// `theta` (values of `names`) with every calibrated baseline parameter inside its
    /// bounds.
    pub(super) fn bounded(&self, names: &[String], theta: &[f64]) -> Vec<f64> {
        self.clamped(names, theta, 1.0)
    }

    /// `theta` clamped to the bounds, the upper ones scaled by `upper`.
    fn clamped(&self, names: &[String], theta: &[f64], upper: f64) -> Vec<f64> {
        names
            .iter()
            .zip(theta)
            .map(|(n, &v)| {
                self.bounds
                    .iter()
                    .find(|b| b.0 == *n)
                    .map_or(v, |b| v.clamp(b.1, b.2 * upper))
            })
            .collect()
    }

    /// A start `theta` moved inside the bounds by more than the fit's forward-difference
    /// step: at an upper bound the step lands beyond it, where the clamped residual does
    /// not change, so the Jacobian's column is zero and Levenberg-Marquardt could never
    /// move the parameter back (a sensor-lag record's calibration put the Coulomb
    /// friction at twice the rig's, and every candidate fit from there kept it). With
    /// pressures only: on the position-only records of the survey the same fix let
    /// `sensor_lag` take a ramped valve (49 %, the wrong effect, where main misses it);
    /// position-only identification is separate work (its state estimate), so there the
    /// starts stay as they were.
    pub(super) fn interior(&self, names: &[String], theta: &[f64]) -> Vec<f64> {
        // A non-negative parameter's step of STEP in its scaled square root moves it by
        // about 2 STEP; twice that as margin.
        let margin = if self.pressures {
            1.0 - 4.0 * STEP
        } else {
            1.0
        };
        self.clamped(names, theta, margin)
    }

    /// The joined prediction of every record on its fit window (`validation` false) or its
    /// validation window, each record with its own settings. On the fit window, with the
    /// axes independent (no shared supply volume), each axis's prediction comes from the
    /// cache of recent ones where its parameters were tried already.
    fn predict(&self, params: &WristParams, validation: bool) -> Option<Prediction> {
        let parts: Option<Vec<(Prediction, usize)>> = self
            .parts
            .iter()
            .zip(&self.observed)
            .enumerate()
            .map(|(k, (part, observed))| {
                let window = if validation {
                    part.validation.clone()
                } else {
                    part.fit.clone()
                };
                let own = part.params(params);
                let run = |only: Option<usize>| {
                    observed.predict(
                        part.record,
                        &own,
                        crate::solver::SolverSettings::default(),
                        &self.options.shooting,
                        window.clone(),
                        only,
                    )
                };
                let p = if validation || own.supply_volume > 0.0 {
                    run(None)?
                } else {
                    let per_axis: Option<Vec<Prediction>> = observed
                        .axes()
                        .into_iter()
                        .map(|i| self.cache.get_or(k, i, &own, || run(Some(i))))
                        .collect();
                    super::axis_cache::merge(per_axis?)?
                };
                Some((p, part.offset))
            })
            .collect();
        super::records::join(parts?)
    }

    /// Normalised fit-window residuals of `params` into `out` (large where the simulation
    /// fails, so the fit backs off).
    pub(super) fn residuals(&self, params: &WristParams, out: &mut [f64]) {
        match self.predict(params, false) {
            Some(p) => {
                let mut k = 0;
                for (r, sigma) in p.residuals.iter().zip(&self.noise) {
                    for e in r {
                        if k < out.len() {
                            let z = e / sigma;
                            out[k] = if z.is_finite() { z } else { 1e6 };
                        }
                        k += 1;
                    }
                }
            }
            None => out.iter_mut().for_each(|o| *o = 1e6),
        }
    }

    pub(super) fn sum_of_squares(&self, params: &WristParams) -> f64 {
        let mut out = vec![0.0; self.n_fit];
        self.residuals(params, &mut out);
        out.iter().map(|e| e * e).sum()
    }

    pub(super) fn score(&self, params: WristParams, values: Values) -> Option<Scored> {
        let finite = |p: &Prediction| p.residuals.iter().flatten().all(|e| e.is_finite());
        let fit = self.predict(&params, false).filter(finite)?;
        let validation = self.predict(&params, true).filter(finite)?;
        Some(Scored {
            params,
            values,
            fit_sum_of_squares: self.sum_of_squares(&params),
            standard_errors: Values::new(),
            fitted_count: 0,
            fit,
            validation,
        })
    }

    /// Standard errors of the fitted `theta` (values of `names` on `base`, kept in bounds
    /// by `clamp`), by name: the fit's own Jacobian (forward differences of [`STEP`] times
    /// each value, or of `scales` where a value is near 0; downwards at an upper bound).
    pub(super) fn standard_errors(
        &self,
        base: &WristParams,
        names: &[String],
        theta: &[f64],
        scales: &[f64],
        clamp: &(dyn Fn(&[f64]) -> Vec<f64> + Sync),
    ) -> Values {
        let steps: Vec<f64> = theta
            .iter()
            .zip(scales)
            .enumerate()
            .map(|(j, (&v, &s))| {
                let h = STEP * v.abs().max(s.abs()).max(1e-300);
                let mut up = theta.to_vec();
                up[j] += h;
                if clamp(&up)[j] < v + 0.5 * h {
                    -h
                } else {
                    h
                }
            })
            .collect();
        let residual = |t: &[f64], out: &mut [f64]| {
            self.residuals(&with_values(base, names, &clamp(t)), out);
        };
        let errors = fit::standard_errors(&residual, self.n_fit, theta, &steps);
        // A parameter the fit does not determine has no entry (JSON has no NaN).
        names
            .iter()
            .cloned()
            .zip(errors)
            .filter(|(_, e)| e.is_finite())
            .collect()
    }

    /// Levenberg-Marquardt on `names` from each start, best kept.
    fn calibrate(
        &self,
        base: &WristParams,
        names: &[String],
        starts: &[Vec<f64>],
        patience: usize,
    ) -> (WristParams, Vec<f64>) {
        let residual = |theta: &[f64], out: &mut [f64]| {
            self.residuals(&with_values(base, names, &self.bounded(names, theta)), out);
        };
        let fits: Vec<fit::Fit> = starts
            .par_iter()
            .map(|start| {
                let start = self.interior(names, start);
                let parameters: Vec<Parameter> = names
                    .iter()
                    .zip(&start)
                    .map(|(n, &s)| {
                        if range_of(n).is_some_and(|r| r.0 < 0.0) {
                            // An accepted effect of either sign (a constant load).
                            Parameter::free(n, s, s.abs().max(1.0))
                        } else {
                            Parameter::non_negative(n, s, s.abs().max(1e-12))
                        }
                    })
                    .collect();
                least_squares_with(
                    &residual,
                    self.n_fit,
                    &parameters,
                    STEP,
                    patience,
                    Some(TOLERANCE),
                )
            })
            .collect();
        let best = fits
            .into_iter()
            .min_by(|a, b| a.sum_of_squares.total_cmp(&b.sum_of_squares))
            .expect("a start");
        let theta = self.bounded(names, &best.params);
        (with_values(base, names, &theta), theta)
    }
}

/// Sample index of the first time at or after `t`.
fn index_at(times: &[f64], t: f64) -> usize {
    times.partition_point(|&s| s < t)
}

/// The axes of `record` with a measured position, and whether all have pressures.
pub(super) fn measured_axes(record: &Record) -> (Vec<usize>, bool) {
    let axes: Vec<usize> = (0..2)
        .filter(|&i| {
            record
                .column(&format!("{}.position", AXIS_NAMES[i]))
                .is_some()
        })
        .collect();
    let pressures = axes
        .iter()
        .all(|&i| AxisSignals::from_record(record, i).is_some());
    (axes, pressures)
}

/// Equation-error start (eq. 9 regression on the fit window) for the baseline friction of
/// each axis, kept within a factor 2 of the rig's values.
fn equation_error_start(
    record: &Record,
    fit_end: usize,
    params: &WristParams,
    names: &[String],
) -> Option<Vec<f64>> {
    let mut start: Vec<f64> = names.iter().map(|n| value_of(params, n)).collect();
    for (i, prefix) in AXIS_NAMES.iter().enumerate() {
        let Some(signals) = AxisSignals::from_record(record, i) else {
            continue;
        };
        let cut = |v: &[f64]| v[..fit_end].to_vec();
        let part = AxisSignals {
            reference: cut(&signals.reference),
            load: cut(&signals.load),
            position: cut(&signals.position),
            p1: cut(&signals.p1),
            p2: cut(&signals.p2),
        };
        let times = &record.times[..fit_end];
        let analysis = piston_forces(&part.data(times), params, i, &EquationSettings::default())?;
        for base in CALIBRATED {
            let name = format!("{prefix}.{base}");
            let Some(j) = names.iter().position(|n| *n == name) else {
                continue;
            };
            if let Some(term) = analysis.term(&format!("baseline:{base}")) {
                let nominal = start[j];
                start[j] = (nominal + term.coefficient).clamp(0.5 * nominal, 2.0 * nominal);
            }
        }
    }
    Some(start)
}

/// Each record's part of the identification (`records.rs`): its settings beyond the first
/// record's (none of them a parameter the identification fits), its fit window (its first
/// `fit_fraction`, at most [`Options::max_fit_seconds`], less the first [`OBSERVER_WARM_UP`])
/// and validation window (the rest),
/// each long enough for one prediction. `rigs`: the records' settings with their initial
/// pressures.
fn parts<'a>(
    records: &[(&'a Record, WristParams)],
    rigs: &[(WristParams, Vec<String>)],
    options: &Options,
    pressures: bool,
) -> Result<Vec<Part<'a>>, String> {
    let rig = &rigs[0].0;
    let mut parts = Vec::new();
    let mut offset = 0;
    for (k, ((record, _), (own, _))) in records.iter().zip(rigs).enumerate() {
        let overrides = super::records::overrides(rig, own);
        if let Some((name, _)) = overrides.iter().find(|o| is_fitted(&o.0)) {
            return Err(format!(
                "record {}: its rig settings give {name} another value than record 1's; \
                 identify fits {name}, so every record must start from the same value",
                k + 1
            ));
        }
        let times = &record.times;
        let (t0, t1) = (times[0], times[times.len() - 1]);
        let split = index_at(
            times,
            (t0 + options.fit_fraction * (t1 - t0))
                .min(t0 + OBSERVER_WARM_UP + options.max_fit_seconds),
        );
        let warm_up = index_at(times, t0 + OBSERVER_WARM_UP).min(split);
        let part = Part {
            record,
            overrides,
            fit: warm_up..split,
            validation: split..times.len(),
            offset,
        };
        let long_enough = [part.fit.clone(), part.validation.clone()].iter().all(|w| {
            predict(
                record,
                &part.params(rig),
                crate::solver::SolverSettings::default(),
                &options.shooting,
                w.clone(),
            )
            .is_some()
        });
        if !long_enough {
            return Err(format!(
                "{}the record is too short: {} samples, both the fit ({:.0} %) and the \
                 validation window need more than {} samples",
                if records.len() > 1 {
                    format!("record {}: ", k + 1)
                } else {
                    String::new()
                },
                times.len(),
                100.0 * options.fit_fraction,
                options.shooting.horizon_for(pressures) + 2 * options.shooting.half_window + 1
            ));
        }
        offset += times.len();
        parts.push(part);
    }
    Ok(parts)
}

/// An error unless every record measures the columns of the first.
fn same_columns(records: &[(&Record, WristParams)]) -> Result<(), String> {
    let first = records[0].0;
    let measured_names = |r: &Record| r.measured.iter().map(|c| c.0.clone()).collect::<Vec<_>>();
    for (k, (r, _)) in records.iter().enumerate().skip(1) {
        if measured_names(r) != measured_names(first) {
            return Err(format!(
                "record {}: measures {:?}, record 1 {:?}; records identified together \
                 must measure the same columns",
                k + 1,
                measured_names(r),
                measured_names(first)
            ));
        }
    }
    Ok(())
}

/// The element-wise mean of the starts.
fn mean_start(starts: impl Iterator<Item = Vec<f64>>) -> Option<Vec<f64>> {
    let starts: Vec<Vec<f64>> = starts.collect();
    let first = starts.first()?;
    Some(
        (0..first.len())
            .map(|j| starts.iter().map(|s| s[j]).sum::<f64>() / starts.len() as f64)
            .collect(),
    )
}

/// Whether the identification may fit the parameter `name` (a baseline parameter, a
/// calibration extra, or a candidate's strength or companion).
fn is_fitted(name: &str) -> bool {
    let base = name.split_once('.').map_or(name, |(_, b)| b);
    CALIBRATED.contains(&base)
        || DEFAULT_UNCERTAINTY.iter().any(|e| e.0 == base)
        || LIBRARY
            .iter()
            .any(|c| c.parameter == base || c.free.iter().any(|f| f.name == base))
}

/// The fit-window part of axis `i`'s signals, if its pressures were measured.
fn fit_part(record: &Record, i: usize, fit_end: usize) -> Option<AxisSignals> {
    let signals = AxisSignals::from_record(record, i)?;
    let cut = |v: &[f64]| v[..fit_end].to_vec();
    Some(AxisSignals {
        reference: cut(&signals.reference),
        load: cut(&signals.load),
        position: cut(&signals.position),
        p1: cut(&signals.p1),
        p2: cut(&signals.p2),
    })
}

/// Equation-error starts of the candidates whose terms equation error sees (pressures
/// measured), by effect: start values by FMU name, for the candidate's strength on each
/// axis and, for the force terms, the baseline friction estimated jointly with it (the
/// calibrated baseline has traded its friction against the missing term, which a
/// Levenberg-Marquardt run from there cannot always undo):
///
/// - `constant_load`: eq. (9) regressed on 1, sign(v), v and the Stribeck term;
/// - `pressure_dependent_friction`: the baseline friction from eq. (9) with the summed
///   gauge pressure times sign(v), the Coulomb and stiction pressure coefficients from the
///   friction-rig fit of the same sliding samples
///   ([`crate::identify::friction_rig::fit_friction`], which has the breakaway term);
/// - `internal_leakage`, `external_leakage`: eq. (7)'s flow residual regressed on the
///   orifice-area, leak and heat terms ([`super::equation_error::chamber_flows`]).
///
/// Baseline values are kept within the calibration bounds, strengths within the
/// candidate's range; a coefficient of the wrong sign gives no start.
///
/// Several records (`records.rs`): the regressions on the first record, the pressure
/// coefficients from the sliding samples of all records together (across supply pressures
/// is where they are seen).
fn candidate_starts(
    parts: &[Part],
    shared: &WristParams,
) -> std::collections::BTreeMap<&'static str, Values> {
    use super::equation_error::{chamber_flows, friction_samples, piston_forces_with};
    use crate::identify::friction_rig::{fit_friction, Effect};
    let mut out: std::collections::BTreeMap<&'static str, Values> = Default::default();
    let settings = EquationSettings::default();
    let range = |effect: &str| {
        LIBRARY
            .iter()
            .find(|c| c.effect == effect)
            .expect("in the library")
            .range
    };
    let first = &parts[0];
    let (record, fit_end, params) = (first.record, first.fit.end, &first.params(shared));
    for (i, prefix) in AXIS_NAMES.iter().enumerate() {
        let Some(signals) = fit_part(record, i, fit_end) else {
            continue;
        };
        let data = signals.data(&record.times[..fit_end]);
        let baseline_terms = [
            "baseline:coulomb_friction",
            "baseline:viscous_friction",
            "baseline:stiction_friction",
        ];
        let with_baseline = |analysis: &super::equation_error::Analysis| -> Values {
            CALIBRATED
                .iter()
                .filter_map(|base| {
                    let name = format!("{prefix}.{base}");
                    let nominal = value_of(params, &name);
                    let term = analysis.term(&format!("baseline:{base}"))?;
                    let v = (nominal + term.coefficient)
                        .clamp(BOUND_LOW * nominal, BOUND_HIGH * nominal);
                    Some((name, v))
                })
                .collect()
        };
        let mut terms = vec!["constant_load"];
        terms.extend(baseline_terms);
        if let Some(a) = piston_forces_with(&data, params, i, &settings, &terms) {
            let (lo, hi) = range("constant_load");
            let load = a.term("constant_load").expect("a term").coefficient;
            let entry = out.entry("constant_load").or_default();
            entry.extend(with_baseline(&a));
            entry.insert(format!("{prefix}.constant_load"), load.clamp(lo, hi));
        }
        let mut terms = vec!["pressure_dependent_friction"];
        terms.extend(baseline_terms);
        let samples: Vec<_> = parts
            .iter()
            .filter_map(|part| {
                let signals = fit_part(part.record, i, part.fit.end)?;
                let data = signals.data(&part.record.times[..part.fit.end]);
                Some(friction_samples(&data, &part.params(shared), i, &settings))
            })
            .flatten()
            .collect();
        if let (Some(a), Some((names, values))) = (
            piston_forces_with(&data, params, i, &settings, &terms),
            fit_friction(Effect::PressureDependentFriction, &samples),
        ) {
            let (_, hi) = range("pressure_dependent_friction");
            let entry = out.entry("pressure_dependent_friction").or_default();
            entry.extend(with_baseline(&a));
            for coefficient in [
                "friction_pressure_coefficient",
                "stiction_pressure_coefficient",
            ] {
                let j = names
                    .iter()
                    .position(|n| n.ends_with(coefficient))
                    .expect("the effect's parameter");
                // Not exactly 0: a non-negative parameter of the fit cannot leave 0.
                entry.insert(format!("{prefix}.{coefficient}"), values[j].clamp(1e-8, hi));
            }
        }
        if let Some(a) = chamber_flows(&data, params, i, &settings) {
            for effect in ["internal_leakage", "external_leakage"] {
                let (lo, hi) = range(effect);
                let c = a.term(effect).expect("a term").coefficient;
                if c > 0.0 {
                    out.entry(effect)
                        .or_default()
                        .insert(format!("{prefix}.{effect}"), c.clamp(lo, hi));
                }
            }
        }
    }
    out
}

/// The names of `candidate`'s strength parameter on the measured axes.
pub(super) fn candidate_names(candidate: &Candidate, axes: &[usize]) -> Vec<String> {
    if candidate.per_axis {
        axes.iter()
            .map(|&i| format!("{}.{}", AXIS_NAMES[i], candidate.parameter))
            .collect()
    } else {
        vec![candidate.parameter.to_string()]
    }
}

/// A moderate strength of the candidate, where its sensitivity is taken for the ranking:
/// the geometric (or arithmetic) middle of its range, a tenth of the way for rates.
fn probe(candidate: &Candidate) -> f64 {
    let (lo, hi) = candidate.range;
    match candidate.scale {
        Scale::Logarithmic => (lo * hi).sqrt(),
        // A force either way: a tenth of the way from "off" (0); a positive range (the
        // polytropic exponent, off at its upper end k): its middle.
        Scale::Linear if lo < 0.0 => 0.1 * hi,
        Scale::Linear => 0.5 * (lo + hi),
    }
}

/// Runs the identification on `record` from the rig parameters `rig`.
pub fn identify(
    record: &Record,
    rig: &WristParams,
    options: &Options,
) -> Result<Identification, String> {
    identify_records(&[(record, *rig)], options)
}

/// Runs the identification on several records of one rig together (`records.rs`), each
/// with its rig settings; the model's shared parameters are the first record's settings.
/// Errors about one record name it by its place (1-based).
pub fn identify_records(
    records: &[(&Record, WristParams)],
    options: &Options,
) -> Result<Identification, String> {
    let first = records.first().ok_or("no record to identify")?.0;
    let (axes, pressures) = measured_axes(first);
    if axes.is_empty() {
        return Err("no measured position column (x.position or y.position): \
             identification compares the model's sensor position with it"
            .to_string());
    }
    same_columns(records)?;
    // The initial pressures from the data where measured (`initial_pressures.rs`).
    let rigs: Vec<(WristParams, Vec<String>)> = records
        .iter()
        .map(|(r, rig)| super::initial_pressures::from_record(r, rig))
        .collect();
    let rig = &rigs[0].0;
    let parts = parts(records, &rigs, options, pressures)?;
    let all: Vec<&Record> = records.iter().map(|r| r.0).collect();
    let times = super::records::joined_times(&all);
    let observed = parts
        .iter()
        .map(|p| Observed::new(p.record, &p.params(rig), &options.shooting))
        .collect();
    let mut problem = Problem {
        parts,
        observed,
        cache: AxisCache::default(),
        options,
        n_fit: 0,
        noise: Vec::new(),
        bounds: Vec::new(),
        pressures,
        declared: Vec::new(),
    };
    let at_rig = problem
        .predict(rig, false)
        .ok_or("the records' predictions do not join")?;
    let columns = at_rig.columns;
    // Each column's noise level from all records joined (one jump per record boundary
    // among thousands of samples: the median of the differences does not see it).
    let noise: Vec<f64> = columns
        .iter()
        .map(|c| {
            let joined: Vec<f64> = all
                .iter()
                .flat_map(|r| r.column(c).expect("a measured column").iter().copied())
                .collect();
            noise_level(&joined)
        })
        .collect();
    problem.noise = noise.clone();
    problem.n_fit = at_rig.residuals.iter().map(Vec::len).sum();
    let mut method = vec![
        format!(
            "multiple shooting: restart from the measured state every {} samples, prediction \
             error per measured column; residuals divided by each column's noise level \
             (median absolute m-th difference / (0.6745 sqrt C(2m, m)), smallest over m = 2..=6): {}",
            options.shooting.horizon_for(pressures),
            columns
                .iter()
                .zip(&noise)
                .map(|(c, s)| format!("{c} {s:.3e}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        if pressures {
            format!(
                "pressures measured: valves reconstructed from position, reference and \
                 carrier; baseline start from the equation error of eq. (9), then \
                 Levenberg-Marquardt on the multiple-shooting error; the first \
                 {OBSERVER_WARM_UP} s (the start transient) is left out of the fit window"
            )
        } else {
            format!(
                "position only: chamber pressures carried over by the model between restarts \
                 (the model as observer), whose first {OBSERVER_WARM_UP} s (its warm-up from \
                 the rig's initial pressures) the fit window leaves out; Levenberg-Marquardt \
                 from the rig values and from all +20 %"
            )
        },
    ];

    for (k, (_, notes)) in rigs.iter().enumerate() {
        let of = if records.len() > 1 {
            format!(" (record {})", k + 1)
        } else {
            String::new()
        };
        method.extend(notes.iter().map(|n| format!("initial pressures{of}: {n}")));
    }
    if records.len() > 1 {
        method.push(format!(
            "{} records identified together (records.rs): shared model parameters, each \
             record with its own settings ({}), fit on its first {:.0} % (at most {} s after \
             the warm-up), validated on the rest",
            records.len(),
            problem
                .parts
                .iter()
                .enumerate()
                .map(|(k, p)| format!(
                    "record {}: {}",
                    k + 1,
                    if p.overrides.is_empty() {
                        "as record 1".to_string()
                    } else {
                        p.overrides
                            .iter()
                            .map(|(n, v)| format!("{n} = {v:.6e}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    }
                ))
                .collect::<Vec<_>>()
                .join("; "),
            100.0 * options.fit_fraction,
            options.max_fit_seconds
        ));
    }

    // Step 2: the baseline: the uncertain friction and the rig settings declared uncertain.
    let friction: Vec<String> = axes
        .iter()
        .flat_map(|&i| CALIBRATED.map(|p| format!("{}.{p}", AXIS_NAMES[i])))
        .collect();
    let mut settings = uncertain_settings(&options.uncertainty, &axes, pressures);
    let rival_settings = uncertain_settings(&options.uncertainty, &axes, true);
    let names: Vec<String> = friction
        .iter()
        .cloned()
        .chain(settings.iter().map(|s| s.0.clone()))
        .collect();
    let nominal: Vec<f64> = names.iter().map(|n| value_of(rig, n)).collect();
    problem.declared = settings
        .iter()
        .map(|(n, _)| (n.clone(), value_of(rig, n)))
        .collect();
    problem.bounds = friction
        .iter()
        .map(|n| {
            let v = value_of(rig, n);
            (n.clone(), BOUND_LOW * v, BOUND_HIGH * v)
        })
        .chain(setting_bounds(rig, &settings, 1.0))
        .collect();
    let second = if pressures {
        mean_start(problem.parts.iter().filter_map(|part| {
            equation_error_start(part.record, part.fit.end, &part.params(rig), &names)
        }))
    } else {
        None
    }
    .unwrap_or_else(|| {
        names
            .iter()
            .zip(&nominal)
            .map(|(n, v)| if friction.contains(n) { 1.2 * v } else { *v })
            .collect()
    });
    let baseline_start: Values = names.iter().cloned().zip(second.clone()).collect();
    let (calibrated, values) = problem.calibrate(rig, &names, &[nominal.clone(), second], 12);
    method.push(format!(
        "baseline calibrated on the fit window (friction within {BOUND_LOW}-{BOUND_HIGH} x \
         the rig values; each setting declared uncertain within its uncertainty): {}",
        names
            .iter()
            .zip(nominal.iter().zip(&values))
            .map(|(n, (a, b))| format!("{n} {a:.4e} -> {b:.4e}"))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    let base_values: Values = names.iter().cloned().zip(values.clone()).collect();
    let mut baseline = problem
        .score(calibrated, base_values.clone())
        .ok_or("the calibrated baseline cannot be simulated")?;
    baseline.fitted_count = names.len();
    let base_scales: Vec<f64> = names.iter().map(|n| value_of(rig, n)).collect();
    baseline.standard_errors =
        problem.standard_errors(rig, &names, &values, &base_scales, &|t: &[f64]| {
            problem.bounded(&names, t)
        });

    // Step 3: rank by the share of the residual each candidate's sensitivity explains
    // beyond the baseline parameters' own sensitivities (score test, linearised).
    let scores = residual_scores(&problem, &axes, &calibrated, &names, &values, &[]);
    let mut ranks = ranks_of(&scores);

    // Step 4: each candidate, with the baseline's parameters, from the calibrated baseline
    // and, where equation error sees its terms, from the equation-error estimate.
    let mut starts = if pressures {
        candidate_starts(&problem.parts, rig)
    } else {
        super::estimate::rig_starts(rig, &names)
    };
    if !pressures {
        method.push(
            "candidate fits: Levenberg-Marquardt from the calibrated baseline and from the \
             rig's friction (estimate.rs); best kept"
                .to_string(),
        );
    }
    // A calibrated baseline parameter at its bound has traded itself against something
    // the baseline lacks (on a sensor-lag record: Coulomb friction at twice, viscous at
    // half the rig's); Levenberg-Marquardt cannot bring a clamped parameter back (the
    // residual is flat beyond the bound). With pressures, the candidates without an
    // equation-error start of their own then also start from the baseline's equation-error
    // estimate, which no prediction error has traded.
    let at_bound: Vec<&String> = names
        .iter()
        .zip(&values)
        .filter(|(n, &v)| {
            problem
                .bounds
                .iter()
                .any(|b| b.0 == **n && (v <= b.1 * (1.0 + 1e-9) || v >= b.2 * (1.0 - 1e-9)))
        })
        .map(|(n, _)| n)
        .collect();
    if pressures && !at_bound.is_empty() {
        method.push(format!(
            "calibrated at a bound: {}; candidates without an equation-error start also \
             start from the baseline's equation-error estimate",
            at_bound
                .iter()
                .map(|n| n.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ));
        for c in &LIBRARY {
            starts
                .entry(c.effect)
                .or_insert_with(|| baseline_start.clone());
        }
    }
    if pressures && !starts.is_empty() {
        method.push(format!(
            "candidate fits: Levenberg-Marquardt from the calibrated baseline and from the \
             equation-error estimate of {}; best kept",
            starts.keys().copied().collect::<Vec<_>>().join(", ")
        ));
    }
    let rule = criteria_for(&options.criteria, pressures).rule;
    let mut selection = select(
        &problem,
        &axes,
        Current {
            scored: baseline.clone(),
            names: names.clone(),
            values: values.clone(),
            effects: Vec::new(),
            forms: Vec::new(),
        },
        &starts,
        &scores,
        &rule,
    );
    method.extend(selection.notes.iter().cloned());
    let settings_at_bound = settings.iter().any(|(n, _)| at_bound.contains(&n));
    let held = rival_settings.len() > settings.len();
    if settings_at_bound || held {
        let wide = settings_rival(&mut problem, rig, &names, &values, &rival_settings);
        if let Some((wide, wide_bounds)) = wide {
            let blocks = |s: &Scored| validation_blocks(&s.validation, &problem.noise);
            let (wins, against) = match selection.steps.first() {
                Some(first) => (
                    !Evidence::between(&blocks(&first.scored), &blocks(&wide))
                        .significantly_higher(&rule),
                    format!("{} ({})", first.candidate.effect, first.candidate.form),
                ),
                None => (
                    Evidence::between(&blocks(&baseline), &blocks(&wide))
                        .verdict(&rule)
                        .is_ok(),
                    "the baseline".to_string(),
                ),
            };
            method.push(format!(
                "{}: the settings calibrated within {SETTING_REACH} uncertainties, as a rival \
                 without effect: {}",
                if settings_at_bound {
                    "a setting calibrated at the edge of its uncertainty"
                } else {
                    "position only, the orifice areas held at their declared values"
                },
                if wins {
                    format!(
                        "it explains the record as well as {against}: the settings reported, \
                         and the selection run again with it as the baseline"
                    )
                } else {
                    format!("{against} validates significantly better")
                }
            ));
            if wins {
                // A setting that is off and an effect may both be there: every effect must
                // now explain what the settings calibrated within their reach cannot.
                problem.bounds = wide_bounds;
                problem.declared = rival_settings
                    .iter()
                    .map(|(n, _)| (n.clone(), value_of(rig, n)))
                    .collect();
                let (names, values): (Vec<String>, Vec<f64>) =
                    wide.values.iter().map(|(n, v)| (n.clone(), *v)).unzip();
                let scores = residual_scores(&problem, &axes, &wide.params, &names, &values, &[]);
                ranks = ranks_of(&scores);
                selection = select(
                    &problem,
                    &axes,
                    Current {
                        scored: wide.clone(),
                        names,
                        values,
                        effects: Vec::new(),
                        forms: Vec::new(),
                    },
                    &starts,
                    &scores,
                    &rule,
                );
                method.extend(
                    selection
                        .notes
                        .iter()
                        .map(|n| format!("from the settings' rival: {n}")),
                );
                baseline = wide;
                settings = rival_settings;
            }
        }
    }
    let fitted = selection.first_round;

    let first = selection.steps.first().map(|s| s.candidate);
    let accepted = first.and_then(|c| {
        fitted
            .iter()
            .position(|f| f.candidate.effect == c.effect && f.candidate.form == c.form)
    });
    let verdicts: Vec<String> = fitted
        .iter()
        .enumerate()
        .map(
            |(i, f)| match (Some(i) == accepted, f.evidence.verdict(&rule)) {
                (true, Ok(text)) => format!("accepted: {text}"),
                (false, Ok(text))
                    if selection.not_distinguishable.contains(&f.candidate.effect) =>
                {
                    format!("not distinguishable from the best: {text}")
                }
                (false, Ok(text)) => {
                    format!("passes the rule but another candidate validates better: {text}")
                }
                (_, Err(text)) => format!("rejected: {text}"),
            },
        )
        .collect();
    let not_distinguishable = selection.not_distinguishable;
    let rank_of = |c: &Candidate| {
        ranks[LIBRARY
            .iter()
            .position(|l| l.effect == c.effect && l.form == c.form)
            .expect("from the library")]
    };
    let screened_out = selection
        .screened_out
        .iter()
        .map(|&(c, score)| (c, score, rank_of(&c)))
        .collect();
    let fitted_ranks: Vec<usize> = fitted.iter().map(|f| rank_of(&f.candidate)).collect();
    let suggested_experiment = suggestion(&problem, &fitted, &not_distinguishable);
    method.push(format!(
        "decision: forward selection, each step the candidate with the lowest validation error \
         among those that pass the blocked test against the model before it (each \
         multiple-shooting prediction of the validation window is a block; {}), \
         named only if every passing candidate of another effect validates significantly \
         worse in the same test; then a backward check that every effect still passes \
         against the model refitted without it; at most {MAX_EFFECTS} effects; whiteness \
         and spectra are diagnostics only",
        crate::identify::friction_rig::rule_text(&rule)
    ));
    // Each record's windows in its own time.
    let windows: Vec<[[f64; 2]; 2]> = problem
        .parts
        .iter()
        .map(|p| {
            let t = &p.record.times;
            [
                [t[p.fit.start], t[p.fit.end.saturating_sub(1)]],
                [t[p.validation.start.min(t.len() - 1)], t[t.len() - 1]],
            ]
        })
        .collect();
    Ok(Identification {
        times,
        columns,
        noise,
        windows,
        pressures,
        baseline,
        candidates: fitted,
        screened_out,
        steps: selection.steps,
        suggested_experiment,
        settings: settings
            .iter()
            .map(|(n, u)| (n.clone(), value_of(rig, n), *u))
            .collect(),
        accepted,
        verdicts,
        not_distinguishable,
        ranks: fitted_ranks,
        method,
        signals: super::signals::of_records(
            records,
            options.shooting.half_window,
            options.shooting.comparator_grid,
        ),
    })
}

/// The acceptance rule for this record. Position only, the effect-size floor is 30 %: the
/// pressures there are the model's own estimate, whose slack any leak-like candidate takes
/// up a little of everywhere (on the null record of the synthetic rig,
/// tests/identify_wrist_data.rs, `external_leakage` gained 23 %), while the effects that
/// act on the motion gain 70-90 %.
pub fn criteria_for(criteria: &Criteria, pressures: bool) -> Criteria {
    let mut out = criteria.clone();
    if !pressures {
        out.rule.min_gain = out.rule.min_gain.max(0.30);
    }
    out
}

/// The calibrated baseline with its uncertain `settings` (name, relative uncertainty) free
/// within [`SETTING_REACH`] uncertainties instead of one, from the baseline's `values` of
/// `names`: the explanation "no effect, a setting is off" that an effect must beat. Also
/// the wide bounds, for a selection from it; the problem keeps its own.
fn settings_rival(
    problem: &mut Problem,
    rig: &WristParams,
    names: &[String],
    values: &[f64],
    settings: &[(String, f64)],
) -> Option<(Scored, Bounds)> {
    let narrow = problem.bounds.clone();
    let wide: Vec<(String, f64, f64)> = setting_bounds(rig, settings, SETTING_REACH).collect();
    problem.bounds = narrow
        .iter()
        .map(|b| wide.iter().find(|w| w.0 == b.0).unwrap_or(b).clone())
        .collect();
    // A setting the baseline held at its declared value joins the calibration from there.
    let (mut names, mut values) = (names.to_vec(), values.to_vec());
    for w in &wide {
        if !names.contains(&w.0) {
            names.push(w.0.clone());
            values.push(value_of(rig, &w.0));
            problem.bounds.push(w.clone());
        }
    }
    let names = names.as_slice();
    let (params, theta) = problem.calibrate(rig, names, &[values], 12);
    let scored = problem
        .score(
            params,
            names.iter().cloned().zip(theta.iter().copied()).collect(),
        )
        .map(|mut scored| {
            scored.fitted_count = names.len();
            let scales: Vec<f64> = names.iter().map(|n| value_of(rig, n)).collect();
            scored.standard_errors =
                problem.standard_errors(rig, names, &theta, &scales, &|t: &[f64]| {
                    problem.bounded(names, t)
                });
            scored
        });
    let wide = std::mem::replace(&mut problem.bounds, narrow);
    scored.map(|s| (s, wide))
}

/// Each library candidate's rank (1 = the highest residual score).
fn ranks_of(scores: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..scores.len()).collect();
    order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
    let mut ranks = vec![0; scores.len()];
    for (r, &i) in order.iter().enumerate() {
        ranks[i] = r + 1;
    }
    ranks
}

/// Most effects one record is asked to carry: beyond three the fits of a 4 s record have
/// more freedom than its validation window can check.
pub const MAX_EFFECTS: usize = 3;

/// The model the selection stands on: its scores, every fitted parameter (baseline and
/// accepted effects) and the effects it has.
#[derive(Clone)]
struct Current {
    scored: Scored,
    names: Vec<String>,
    values: Vec<f64>,
    effects: Vec<&'static str>,
    /// The forms of the effects, in the order added.
    forms: Vec<&'static str>,
}

impl Current {
    /// Whether `c` is another form of an effect the model has, fitted on top of it (a
    /// refinement): it must be a form the model does not have and share no parameter
    /// with it.
    fn refined_by(&self, c: &Candidate) -> bool {
        self.effects.contains(&c.effect)
            && !self.forms.contains(&c.form)
            && own_names(c, &self.names).is_empty()
            && c.apply(&self.scored.params, probe(c))
                .check_consistency()
                .is_ok()
    }
}

/// The effects the position alone may confuse with `effect`
/// ([`super::estimate::POSITION_ALIASES`]).
fn lag_partners(effect: &str) -> impl Iterator<Item = &'static str> + '_ {
    super::estimate::POSITION_ALIASES
        .iter()
        .filter_map(move |&(a, b)| (effect == a).then_some(b).or((effect == b).then_some(a)))
}

/// The best passing candidate of `fitted` that may be named: from the position alone not
/// a form that needs the pressures, and a form that only refines ([`Candidate::opens`])
/// only where the model has its effect (`current`); both still stand as rivals.
fn best_of<'f>(
    fitted: &'f [FittedCandidate],
    current: &[&str],
    rule: &Rule,
    pressures: bool,
) -> Option<&'f FittedCandidate> {
    fitted
        .iter()
        .filter(|f| f.evidence.verdict(rule).is_ok() && f.candidate.named(pressures))
        .filter(|f| f.candidate.opens() || current.contains(&f.candidate.effect))
        .max_by(|a, b| a.evidence.gain.total_cmp(&b.evidence.gain))
}

/// The library forms not in `fitted` of the effects that contend with the best of it: every
/// other effect with a form that passes the rule and, from the position alone, the lag the
/// best one's may be confused with (`estimate.rs`) if a form of it lowers the validation
/// error at all. Effects the model has already are left to the refinements.
fn untried_forms(
    fitted: &[FittedCandidate],
    current: &[&str],
    rule: &Rule,
    pressures: bool,
) -> Vec<usize> {
    let Some(best) = best_of(fitted, current, rule, pressures) else {
        return Vec::new();
    };
    let e = best.candidate.effect;
    let partner = |f: &FittedCandidate| {
        !pressures && f.evidence.gain > 0.0 && lag_partners(e).any(|p| p == f.candidate.effect)
    };
    let contenders: Vec<&str> = fitted
        .iter()
        .filter(|f| f.candidate.effect != e)
        .filter(|f| f.evidence.verdict(rule).is_ok() || partner(f))
        .map(|f| f.candidate.effect)
        .collect();
    (0..LIBRARY.len())
        .filter(|&i| {
            contenders.contains(&LIBRARY[i].effect) && !current.contains(&LIBRARY[i].effect)
        })
        .filter(|&i| {
            !fitted.iter().any(|f| {
                f.candidate.effect == LIBRARY[i].effect && f.candidate.form == LIBRARY[i].form
            })
        })
        .collect()
}

/// What the forward selection found.
struct Selection {
    steps: Vec<Step>,
    first_round: Vec<FittedCandidate>,
    /// The candidates the first round's score test left unfitted, with their scores.
    screened_out: Vec<(Candidate, f64)>,
    /// The best candidate of a round and the rivals of other effects it was not
    /// significantly better than, when that stopped the selection in its first round.
    not_distinguishable: Vec<&'static str>,
    notes: Vec<String>,
}

/// Noise-normalised sum of squares of each multiple-shooting prediction of `p`: the
/// blocks of the decision rule (`evidence.rs`). Each prediction restarts from the measured
/// state, so its error is its own.
pub fn validation_blocks(p: &Prediction, noise: &[f64]) -> Vec<f64> {
    let mut ends: Vec<usize> = p.segment_starts.iter().skip(1).copied().collect();
    ends.push(p.samples.len());
    p.segment_starts
        .iter()
        .zip(ends)
        .map(|(&a, b)| {
            p.residuals
                .iter()
                .zip(noise)
                .map(|(r, sigma)| r[a..b].iter().map(|e| (e / sigma).powi(2)).sum::<f64>())
                .sum()
        })
        .collect()
}

/// The score test of every library candidate at the model `params` (fitted `names` =
/// `values`): the share of the fit-window residual its sensitivity explains beyond the
/// fitted parameters' own sensitivities (linearised, one simulation per candidate and per
/// parameter). Candidates of the forms in `skip` score 0 without a simulation.
fn residual_scores(
    problem: &Problem,
    axes: &[usize],
    params: &WristParams,
    names: &[String],
    values: &[f64],
    skip: &[&str],
) -> Vec<f64> {
    let residual_at = |p: &WristParams| {
        let mut out = vec![0.0; problem.n_fit];
        problem.residuals(p, &mut out);
        out
    };
    let r0 = residual_at(params);
    let sensitivities: Vec<Vec<f64>> = (0..names.len())
        .into_par_iter()
        .map(|j| {
            let mut v = values.to_vec();
            v[j] *= 1.0 + 5.0 * STEP;
            let r = residual_at(&with_values(params, names, &v));
            r.iter().zip(&r0).map(|(a, b)| a - b).collect()
        })
        .collect();
    let explained = residual::explained_fraction(&r0, &sensitivities);
    LIBRARY
        .par_iter()
        .map(|c| {
            if skip.contains(&c.form) {
                return 0.0;
            }
            let cnames = candidate_names(c, axes);
            let r = residual_at(&with_fixed(c, params, &cnames, probe(c)));
            let mut regressors = sensitivities.clone();
            regressors.push(r.iter().zip(&r0).map(|(a, b)| a - b).collect());
            (residual::explained_fraction(&r0, &regressors) - explained).max(0.0)
        })
        .collect()
}

/// Candidates fitted in the first round: the best of the score test at the calibrated
/// baseline, and the best form of every other effect. The score test costs one simulation per candidate where a fit costs hundreds;
/// on the generator's records of tests/identify_wrist_data.rs the effect that was named
/// ranked first and every candidate that came near it within the first six (of thirteen forms then).
/// The others are reported as screened out, with their scores.
const FIRST_SCREENED: usize = 6;

/// Candidates fitted in each round after the first: a later round asks what the current
/// model still lacks, and only the effects it does not have yet compete.
const SCREENED: usize = 3;

/// Forward selection over the library: each round fits every candidate whose effect the
/// model does not have yet on top of the current model (its strength, companions and every
/// parameter fitted so far together), and adds the one with the lowest validation error
/// among those the rule accepts against the current model, provided every passing
/// candidate of another effect validates significantly worse than it; it stops when none
/// passes, when rivals stay, or at [`MAX_EFFECTS`]. Forms of one effect compete inside
/// the round; the best one is the form reported. A backward check then refits the model
/// without each effect in turn and drops an effect the others made redundant.
fn select(
    problem: &Problem,
    axes: &[usize],
    baseline: Current,
    starts: &std::collections::BTreeMap<&'static str, Values>,
    scores: &[f64],
    rule: &Rule,
) -> Selection {
    let noise = &problem.noise;
    let blocks = |s: &Scored| validation_blocks(&s.validation, noise);
    let mut current = baseline.clone();
    let mut steps: Vec<Step> = Vec::new();
    let mut first_round = Vec::new();
    let mut not_distinguishable = Vec::new();
    let mut notes = Vec::new();
    let mut screened_out = Vec::new();
    while steps.len() < MAX_EFFECTS {
        let reference = blocks(&current.scored);
        let round_scores = if steps.is_empty() {
            scores.to_vec()
        } else {
            residual_scores(
                problem,
                axes,
                &current.scored.params,
                &current.names,
                &current.values,
                &current.forms,
            )
        };
        let mut chosen: Vec<usize> = (0..LIBRARY.len())
            .filter(|&i| LIBRARY[i].opens())
            .filter(|&i| !current.effects.contains(&LIBRARY[i].effect))
            .collect();
        // The best-scoring refinement of each effect the model has competes with the new
        // effects: a new effect must explain what another form of one already named
        // cannot (a ramped valve fitted as a first-order spool left a residual that the
        // charging/discharging heat exchange took, 22 % lower and significant, on a
        // survey record with no heat exchange at all).
        let refinements: Vec<usize> = current
            .effects
            .iter()
            .filter_map(|&effect| {
                (0..LIBRARY.len())
                    .filter(|&i| LIBRARY[i].effect == effect && LIBRARY[i].named(problem.pressures))
                    .filter(|&i| current.refined_by(&LIBRARY[i]) && round_scores[i] > 0.0)
                    .max_by(|&a, &b| round_scores[a].total_cmp(&round_scores[b]))
            })
            .collect();
        chosen.sort_by(|&a, &b| round_scores[b].total_cmp(&round_scores[a]));
        let kept = if steps.is_empty() {
            FIRST_SCREENED
        } else {
            SCREENED
        };
        // The first round fits every effect's best-ranked form besides the best-ranked
        // forms: an effect no form of which is fitted cannot stand as a rival, and the
        // score test, linearised at one probe, ranks some effects low that fit well (a
        // wall heat exchange seen from the position alone ranked below every leak form
        // and the record was named a seal leak).
        let mut fits: Vec<usize> = chosen.iter().copied().take(kept).collect();
        if steps.is_empty() {
            for &i in &chosen {
                if !fits.iter().any(|&j| LIBRARY[j].effect == LIBRARY[i].effect) {
                    fits.push(i);
                }
            }
            screened_out = chosen
                .iter()
                .filter(|i| !fits.contains(i))
                .map(|&i| (LIBRARY[i], round_scores[i]))
                .collect();
        }
        let mut chosen = fits;
        chosen.extend(refinements);
        notes.push(format!(
            "step {}: screened by the score test at the current model, fitted: {}",
            steps.len() + 1,
            chosen
                .iter()
                .map(|&i| format!(
                    "{} ({}) {:.3}",
                    LIBRARY[i].effect, LIBRARY[i].form, round_scores[i]
                ))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        let fit_all = |indices: &[usize]| -> Vec<FittedCandidate> {
            indices
                .par_iter()
                .map(|&i| (&LIBRARY[i], round_scores[i]))
                .filter_map(|(c, score)| {
                    let (scored, fit_note) = super::candidate_fit::fit_candidate(
                        problem,
                        c,
                        axes,
                        (&current.scored.params, &current.names, &current.values),
                        starts.get(c.effect),
                    )?;
                    let evidence = Evidence::between(&reference, &blocks(&scored));
                    Some(FittedCandidate {
                        candidate: *c,
                        scored,
                        fit_note,
                        residual_score: score,
                        evidence,
                    })
                })
                .collect()
        };
        let mut fitted = fit_all(&chosen);
        // An effect is ruled out as a rival of the best only by its best form: the forms
        // of every contending effect not fitted yet are fitted before the decision (on a
        // survey record a tilt with a stiffening spring, fitted in its constant form only,
        // lost to a one-chamber leak, 72.6 % against 75.3 %, and the leak was named).
        loop {
            let missing = untried_forms(&fitted, &current.effects, rule, problem.pressures);
            if missing.is_empty() {
                break;
            }
            notes.push(format!(
                "step {}: the other forms of the contending effects fitted: {}",
                steps.len() + 1,
                missing
                    .iter()
                    .map(|&i| format!("{} ({})", LIBRARY[i].effect, LIBRARY[i].form))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
            fitted.extend(fit_all(&missing));
        }
        notes.extend(fitted.iter().map(|f| {
            format!(
                "step {}: {} ({}) {}",
                steps.len() + 1,
                f.candidate.effect,
                f.candidate.form,
                f.fit_note
            )
        }));
        if first_round.is_empty() {
            first_round = fitted.clone();
        }
        let passing: Vec<&FittedCandidate> = fitted
            .iter()
            .filter(|f| f.evidence.verdict(rule).is_ok())
            .collect();
        let Some(best) = best_of(&fitted, &current.effects, rule, problem.pressures) else {
            break;
        };
        let mut rivals: Vec<&'static str> = passing
            .iter()
            .filter(|f| f.candidate.effect != best.candidate.effect)
            .filter(|f| {
                !Evidence::between(&blocks(&best.scored), &blocks(&f.scored))
                    .significantly_higher(rule)
            })
            .map(|f| f.candidate.effect)
            .collect();
        // Position only, a lag in the loop is a lag in the loop: the other lag is a rival
        // whenever a form of it lowers the validation error at all (`estimate.rs`).
        if !problem.pressures {
            for partner in lag_partners(best.candidate.effect) {
                let open = fitted
                    .iter()
                    .any(|f| f.candidate.effect == partner && f.evidence.gain > 0.0);
                if open && !rivals.contains(&partner) {
                    rivals.push(partner);
                }
            }
        }
        if !rivals.is_empty() {
            notes.push(format!(
                "step {}: {} validates best but not significantly better than {}: stopped",
                steps.len() + 1,
                best.candidate.effect,
                rivals.join(", ")
            ));
            if steps.is_empty() {
                not_distinguishable.push(best.candidate.effect);
                for r in rivals {
                    if !not_distinguishable.contains(&r) {
                        not_distinguishable.push(r);
                    }
                }
            }
            break;
        }
        notes.push(format!(
            "step {}: {} ({}) added: {}",
            steps.len() + 1,
            best.candidate.effect,
            best.candidate.form,
            best.evidence.describe()
        ));
        let (names, values): (Vec<String>, Vec<f64>) = best
            .scored
            .values
            .iter()
            .map(|(n, v)| (n.clone(), *v))
            .unzip();
        current = Current {
            scored: best.scored.clone(),
            names,
            values,
            effects: if current.effects.contains(&best.candidate.effect) {
                current.effects.clone()
            } else {
                [current.effects.as_slice(), &[best.candidate.effect]].concat()
            },
            forms: [current.forms.as_slice(), &[best.candidate.form]].concat(),
        };
        steps.push(Step {
            candidate: best.candidate,
            scored: best.scored.clone(),
            evidence: best.evidence,
        });
    }
    backward_check(problem, &baseline, &mut steps, &mut notes, rule);
    Selection {
        steps,
        first_round,
        screened_out,
        not_distinguishable,
        notes,
    }
}

/// The experiment that would separate the first two of `rivals` (effect names) best, from
/// their best-validating fits of the first round (`experiment.rs`), on the first record.
fn suggestion(
    problem: &Problem,
    fitted: &[FittedCandidate],
    rivals: &[&'static str],
) -> Option<crate::identify::report::Suggestion> {
    let fit_of = |effect: &str| {
        fitted
            .iter()
            .filter(|f| f.candidate.effect == effect)
            .max_by(|a, b| a.evidence.gain.total_cmp(&b.evidence.gain))
    };
    let (a, b) = (fit_of(rivals.first()?)?, fit_of(rivals.get(1)?)?);
    let part = &problem.parts[0];
    let position_noise = problem.noise.first().copied()?;
    super::experiment::suggest(
        part.record,
        [a.candidate.effect, b.candidate.effect],
        &part.params(&a.scored.params),
        &part.params(&b.scored.params),
        position_noise,
        problem.pressures,
    )
}

/// The names of every parameter that `c` fits (strength and companions) on any axis.
pub fn own_names(c: &Candidate, names: &[String]) -> Vec<String> {
    names
        .iter()
        .filter(|n| {
            let base = n.split_once('.').map_or(n.as_str(), |(_, b)| b);
            base == c.parameter || c.free.iter().any(|f| f.name == base)
        })
        .cloned()
        .collect()
}

/// Drops from `steps` each effect the model without it explains as well: the final
/// model's parameters less the effect's (back at their "off" defaults), refitted, must
/// fail the rule against the final model for the effect to be dropped, else it is kept.
fn backward_check(
    problem: &Problem,
    baseline: &Current,
    steps: &mut Vec<Step>,
    notes: &mut Vec<String>,
    rule: &Rule,
) {
    if steps.len() < 2 {
        return;
    }
    let noise = &problem.noise;
    let blocks = |s: &Scored| validation_blocks(&s.validation, noise);
    let last = steps.last().expect("steps").scored.clone();
    // "Off" is the baseline's value: a strength's off value, a delay's declared one.
    let off = baseline.scored.params;
    let redundant: Vec<usize> = (0..steps.len())
        .filter(|&k| {
            let c = &steps[k].candidate;
            let all: Vec<String> = last.values.keys().cloned().collect();
            let own = own_names(c, &all);
            let kept: Vec<String> = all.iter().filter(|n| !own.contains(n)).cloned().collect();
            let defaults: Vec<f64> = own.iter().map(|n| value_of(&off, n)).collect();
            let without = with_values(&last.params, &own, &defaults);
            let start: Vec<f64> = kept.iter().map(|n| last.values[n]).collect();
            let (params, theta) = problem.calibrate(&without, &kept, &[start], PATIENCE);
            let Some(refitted) = problem.score(params, kept.iter().cloned().zip(theta).collect())
            else {
                return false;
            };
            let evidence = Evidence::between(&blocks(&refitted), &blocks(&last));
            match evidence.verdict(rule) {
                Ok(_) => false,
                Err(why) => {
                    notes.push(format!(
                        "backward check: {} dropped, the model refitted without it is as good ({why})",
                        c.effect
                    ));
                    true
                }
            }
        })
        .collect();
    if redundant.is_empty() {
        return;
    }
    // The kept effects' last model carries the dropped one: rebuild the chain from the
    // baseline with the dropped effects switched off in each step's model.
    let mut previous = baseline.scored.clone();
    let dropped: Vec<Candidate> = redundant.iter().map(|&k| steps[k].candidate).collect();
    let mut kept_steps = Vec::new();
    for (k, step) in steps.iter().enumerate() {
        if redundant.contains(&k) {
            continue;
        }
        let all: Vec<String> = step.scored.values.keys().cloned().collect();
        let own: Vec<String> = dropped.iter().flat_map(|c| own_names(c, &all)).collect();
        let defaults: Vec<f64> = own.iter().map(|n| value_of(&off, n)).collect();
        let params = with_values(&step.scored.params, &own, &defaults);
        let values: Values = step
            .scored
            .values
            .iter()
            .filter(|(n, _)| !own.contains(n))
            .map(|(n, v)| (n.clone(), *v))
            .collect();
        let Some(scored) = problem.score(params, values) else {
            continue;
        };
        let evidence = Evidence::between(&blocks(&previous), &blocks(&scored));
        previous = scored.clone();
        kept_steps.push(Step {
            candidate: step.candidate,
            scored,
            evidence,
        });
    }
    *steps = kept_steps;
}

/// The range a fitted parameter stays in: a candidate's strength or companion range, by
/// its name without the axis prefix; `None` for the baseline's (bounded by the problem).
pub(super) fn range_of(name: &str) -> Option<(f64, f64)> {
    let base = name.split_once('.').map_or(name, |(_, b)| b);
    LIBRARY.iter().find_map(|c| {
        if c.parameter == base {
            Some(c.range)
        } else {
            c.free.iter().find(|f| f.name == base).map(|f| f.range)
        }
    })
}

/// `params` with candidate `c` at `value` on `names` (and its fixed companions); an axis
/// without a measured position keeps its strength as it was.
pub(super) fn with_fixed(
    c: &Candidate,
    params: &WristParams,
    names: &[String],
    value: f64,
) -> WristParams {
    let mut out = c.apply(params, value);
    if c.per_axis {
        for prefix in AXIS_NAMES {
            let name = format!("{prefix}.{}", c.parameter);
            if !names.contains(&name) {
                out = with_values(
                    &out,
                    std::slice::from_ref(&name),
                    &[value_of(params, &name)],
                );
            }
        }
    }
    out
}

/// Per-column RMSE of a prediction, SI.
pub fn rmse(p: &Prediction) -> Values {
    p.rms().into_iter().collect()
}

/// Per-column whiteness fraction, mean r_k^2 and autocorrelation of the residual.
pub fn whiteness(
    p: &Prediction,
    lags: usize,
) -> (Values, Values, std::collections::BTreeMap<String, Vec<f64>>) {
    let mut fraction = Values::new();
    let mut mean_square = Values::new();
    let mut acf = std::collections::BTreeMap::new();
    for (c, name) in p.columns.iter().enumerate() {
        let segments = p.segments(c);
        let w = residual::whiteness(&segments, lags);
        fraction.insert(name.clone(), w.fraction_inside);
        mean_square.insert(name.clone(), w.mean_square);
        acf.insert(name.clone(), residual::autocorrelation(&segments, lags));
    }
    (fraction, mean_square, acf)
}
