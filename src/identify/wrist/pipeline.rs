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
use super::candidates::{Candidate, Free, Scale, LIBRARY};
use super::equation_error::{piston_forces, AxisSignals, Settings as EquationSettings};
use super::records::Part;
use super::shooting::{predict, Observed, Prediction, Settings};
use crate::identify::fit::{self, least_squares_with, Parameter};
use crate::identify::report::{self, Criteria, Score, Values};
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
    pub shooting: Settings,
    pub criteria: Criteria,
    /// Whether [`CALIBRATION_EXTRAS`] are tried in the calibration.
    pub calibrate_extras: bool,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            fit_fraction: 0.7,
            shooting: Settings::default(),
            criteria: Criteria::default(),
            calibrate_extras: false,
        }
    }
}

/// The baseline parameters calibrated on each measured axis.
pub const CALIBRATED: [&str; 3] = ["coulomb_friction", "stiction_friction", "viscous_friction"];

/// Baseline parameters the paper gives for its rig but another rig may not match, each
/// with the factors of the rig value it may take (`params.rs` documents them as
/// uncertain): the flow control valve's effective orifice area (a throttle set by hand;
/// +-30 %, more would let it stand in for a leak or a line) and the valve delays (Table 1
/// gives one value for a batch of solenoid valves). They are tried together as an extra
/// of the calibration, from the calibrated friction, and kept only if the fit window's
/// BIC says so. Opt-in ([`Options::calibrate_extras`], `--calibrate-extras`): on the
/// synthetic records of tests/common/rig_generator.rs, which have the paper's orifice and
/// delays, the BIC kept them and they took up part of the effects (a 4-segment line was
/// then named an external leak, a null position-only record a sensor lag), at 3-4 times
/// the run time (the initial pressures are not: multiple shooting restarts from the
/// measured pressures, and on position-only axes the observer forgets its start within a
/// few carrier periods).
pub const CALIBRATION_EXTRAS: [(&str, f64, f64); 3] = [
    ("orifice_area", 0.7, 1.3),
    ("valve_delay_on", 0.5, 2.0),
    ("valve_delay_off", 0.5, 2.0),
];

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
const STEP: f64 = 0.02;

/// Evaluation budget of a candidate's Levenberg-Marquardt fit, in units of (parameters + 1):
/// about this many Jacobians. 3 stopped the joint fits of a leak or a line with the baseline
/// before the baseline friction had moved back from where the calibration without the
/// effect had put it. Position only: 3, as the prediction there also runs the pressure
/// observer over the whole record (`shooting.rs`), several times the cost.
const PATIENCE: usize = 6;
const PATIENCE_POSITION_ONLY: usize = 3;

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
    pub candidates: Vec<FittedCandidate>,
    /// Index into `candidates` of the accepted one.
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

struct Problem<'a> {
    /// The records fitted together, each with its windows (`records.rs`).
    parts: Vec<Part<'a>>,
    /// Each record's observations, prepared once (`shooting.rs`).
    observed: Vec<Observed>,
    /// Recent one-axis fit-window predictions (`axis_cache.rs`).
    cache: AxisCache,
    options: &'a Options,
    noise: Vec<f64>,
    n_fit: usize,
    /// Bounds of the calibrated baseline parameters, by name.
    bounds: Vec<(String, f64, f64)>,
    /// Whether every measured axis has its pressures.
    pressures: bool,
}

impl Problem<'_> {
    /// `theta` (values of `names`) with every calibrated baseline parameter inside its
    /// bounds.
    fn bounded(&self, names: &[String], theta: &[f64]) -> Vec<f64> {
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
    fn interior(&self, names: &[String], theta: &[f64]) -> Vec<f64> {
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
    fn residuals(&self, params: &WristParams, out: &mut [f64]) {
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

    fn sum_of_squares(&self, params: &WristParams) -> f64 {
        let mut out = vec![0.0; self.n_fit];
        self.residuals(params, &mut out);
        out.iter().map(|e| e * e).sum()
    }

    fn score(&self, params: WristParams, values: Values) -> Option<Scored> {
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
    fn standard_errors(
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
                    .map(|(n, &s)| Parameter::non_negative(n, s, s.abs().max(1e-12)))
                    .collect();
                least_squares_with(&residual, self.n_fit, &parameters, STEP, patience)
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
fn measured_axes(record: &Record) -> (Vec<usize>, bool) {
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
/// `fit_fraction`, less the first [`OBSERVER_WARM_UP`]) and validation window (the rest),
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
        let split = index_at(times, t0 + options.fit_fraction * (t1 - t0));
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
        || CALIBRATION_EXTRAS.iter().any(|e| e.0 == base)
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
fn candidate_names(candidate: &Candidate, axes: &[usize]) -> Vec<String> {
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
        Scale::Linear => 0.1 * hi,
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
             record with its own settings ({}), fit on its first {:.0} %, validated on the rest",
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
            100.0 * options.fit_fraction
        ));
    }

    // Step 2: the baseline.
    let names: Vec<String> = axes
        .iter()
        .flat_map(|&i| CALIBRATED.map(|p| format!("{}.{p}", AXIS_NAMES[i])))
        .collect();
    let nominal: Vec<f64> = names.iter().map(|n| value_of(rig, n)).collect();
    problem.bounds = names
        .iter()
        .zip(&nominal)
        .map(|(n, &v)| (n.clone(), BOUND_LOW * v, BOUND_HIGH * v))
        .collect();
    let second = if pressures {
        mean_start(problem.parts.iter().filter_map(|part| {
            equation_error_start(part.record, part.fit.end, &part.params(rig), &names)
        }))
    } else {
        None
    }
    .unwrap_or_else(|| nominal.iter().map(|v| 1.2 * v).collect());
    let baseline_start: Values = names.iter().cloned().zip(second.clone()).collect();
    let (calibrated, values) = problem.calibrate(rig, &names, &[nominal.clone(), second], 12);
    method.push(format!(
        "baseline calibrated on the fit window (bounds {BOUND_LOW}-{BOUND_HIGH} x the rig \
         values): {}",
        names
            .iter()
            .zip(nominal.iter().zip(&values))
            .map(|(n, (a, b))| format!("{n} {a:.4} -> {b:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    // The uncertain extras, kept only if the BIC of the fit window falls.
    let (calibrated, names, values) = if !options.calibrate_extras {
        (calibrated, names, values)
    } else {
        let extras: Vec<(String, f64, f64)> = axes
            .iter()
            .flat_map(|&i| {
                CALIBRATION_EXTRAS.map(|(p, lo, hi)| (format!("{}.{p}", AXIS_NAMES[i]), lo, hi))
            })
            .collect();
        let mut wider = problem.bounds.clone();
        wider.extend(extras.iter().map(|(n, lo, hi)| {
            let v = value_of(rig, n);
            (n.clone(), lo * v, hi * v)
        }));
        let mut all_names = names.clone();
        all_names.extend(extras.iter().map(|e| e.0.clone()));
        let mut start = values.clone();
        start.extend(extras.iter().map(|e| value_of(rig, &e.0)));
        let mut extended = problem;
        extended.bounds = wider;
        let (with_extras, extra_values) = extended.calibrate(rig, &all_names, &[start], 6);
        let bic =
            |p: &WristParams, k: usize| fit::bic(extended.sum_of_squares(p), extended.n_fit, k);
        let (before, after) = (
            bic(&calibrated, names.len()),
            bic(&with_extras, all_names.len()),
        );
        let keep = after < before;
        method.push(format!(
            "calibration extras (orifice area, valve delays): BIC {before:.1} -> {after:.1}, {}",
            if keep {
                format!(
                    "kept: {}",
                    extras
                        .iter()
                        .zip(&extra_values[names.len()..])
                        .map(|(e, v)| format!("{} {:.4e} -> {v:.4e}", e.0, value_of(rig, &e.0)))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            } else {
                "not kept (rig values)".to_string()
            }
        ));
        problem = extended;
        if keep {
            (with_extras, all_names, extra_values)
        } else {
            (calibrated, names, values)
        }
    };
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
    let residual_at = |p: &WristParams| {
        let mut out = vec![0.0; problem.n_fit];
        problem.residuals(p, &mut out);
        out
    };
    let r0 = residual_at(&calibrated);
    let base_sens: Vec<Vec<f64>> = (0..names.len())
        .into_par_iter()
        .map(|j| {
            let mut v = values.clone();
            v[j] *= 1.0 + 5.0 * STEP;
            let r = residual_at(&with_values(&calibrated, &names, &v));
            r.iter().zip(&r0).map(|(a, b)| a - b).collect()
        })
        .collect();
    let explained_base = residual::explained_fraction(&r0, &base_sens);
    let scores: Vec<f64> = LIBRARY
        .par_iter()
        .map(|c| {
            let cnames = candidate_names(c, &axes);
            let p = with_fixed(c, &calibrated, &cnames, probe(c));
            let r = residual_at(&p);
            let mut regressors = base_sens.clone();
            regressors.push(r.iter().zip(&r0).map(|(a, b)| a - b).collect());
            (residual::explained_fraction(&r0, &regressors) - explained_base).max(0.0)
        })
        .collect();
    let mut order: Vec<usize> = (0..LIBRARY.len()).collect();
    order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
    let mut ranks = vec![0; LIBRARY.len()];
    for (r, &i) in order.iter().enumerate() {
        ranks[i] = r + 1;
    }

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
    let fitted: Vec<FittedCandidate> = LIBRARY
        .par_iter()
        .zip(scores.par_iter())
        .filter_map(|(c, &score)| {
            let (scored, fit_note) = fit_candidate(
                &problem,
                c,
                &axes,
                (&calibrated, &names, &values),
                starts.get(c.effect),
            )?;
            Some(FittedCandidate {
                candidate: *c,
                scored,
                fit_note,
                residual_score: score,
            })
        })
        .collect();
    method.extend(fitted.iter().map(|f| f.fit_note.clone()));
    let fitted_ranks: Vec<usize> = fitted
        .iter()
        .map(|f| {
            ranks[LIBRARY
                .iter()
                .position(|c| c.effect == f.candidate.effect)
                .expect("from the library")]
        })
        .collect();

    // Step 5: decide.
    let base_score = score_of(&baseline, &noise, options.criteria.whiteness_lags);
    let candidate_scores: Vec<Score> = fitted
        .iter()
        .map(|f| score_of(&f.scored, &noise, options.criteria.whiteness_lags))
        .collect();
    let criteria = criteria_for(&options.criteria, pressures);
    let (accepted, mut verdicts) = report::decide(&criteria, &base_score, &candidate_scores);
    // Named only if no other effect validates nearly as well: with pressures a supply sag
    // and an external leak both lower the chamber pressures (on the supply record the
    // leak validated 53 %, the supply 49.5 % lower). The fit-window BIC rule and the lag
    // aliases hold only through the position: with pressures the supply's free volume
    // fits the fit window of the leak record better (BIC) yet validates 4 % against the
    // leak's 65 %, and the validation window is the judge.
    let passed = accepted;
    let effects: Vec<&str> = fitted.iter().map(|f| f.candidate.effect).collect();
    let (aliases, max_bic_deficit): (&[(&str, &str)], f64) = if pressures {
        (&[], f64::INFINITY)
    } else {
        (
            &super::estimate::POSITION_ALIASES,
            super::estimate::MAX_BIC_DEFICIT,
        )
    };
    let (accepted, rivals) = super::estimate::separate(
        &base_score,
        &candidate_scores,
        &effects,
        accepted,
        aliases,
        max_bic_deficit,
    );
    let mut not_distinguishable: Vec<&'static str> = Vec::new();
    if let (Some(best), false) = (passed, rivals.is_empty()) {
        not_distinguishable.push(fitted[best].candidate.effect);
        not_distinguishable.extend(rivals.iter().map(|&j| fitted[j].candidate.effect));
        verdicts[best] = format!(
            "not distinguishable from {} (estimate.rs): {}",
            not_distinguishable[1..].join(", "),
            verdicts[best].trim_start_matches("accepted: ")
        );
    }
    method.push(
        "decision: validation RMSE = mean over columns of RMSE / noise level; 'whiter' = \
         the residual's autocovariance at lags 1..=L in units of the noise variance has a \
         lower mean square and, where it is nearly white (mean square within 10 x white \
         noise's 1/N), no more than one lag fewer inside the 99 % band of white noise"
            .to_string(),
    );
    if !pressures {
        method.push(format!(
            "position only: the effect is named only if no other candidate validates within \
             {:.0} % of the baseline's error of it, none has a fit-window BIC more than {} \
             below it, and, for sensor_lag or valve_dynamics, the other lag does not lower \
             the validation error too (estimate.rs); otherwise null, with the effects left \
             open in confidence.not_distinguishable",
            100.0 * super::estimate::MIN_VALIDATION_MARGIN,
            super::estimate::MAX_BIC_DEFICIT
        ));
    }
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

/// The acceptance rule for this record. Position only: a candidate must lower the
/// validation error by at least 30 %. With the pressures estimated by the model, the
/// baseline has slack that any leak-like candidate takes up: on the null record of the
/// synthetic rig (tests/identify_wrist_data.rs) `external_leakage` gains 23 %, while the
/// effects that act on the motion itself (sensor lag, an undeclared load) gain 70-90 %.
pub fn criteria_for(criteria: &Criteria, pressures: bool) -> Criteria {
    if pressures {
        criteria.clone()
    } else {
        Criteria {
            min_validation_improvement: criteria.min_validation_improvement.max(0.30),
            ..criteria.clone()
        }
    }
}

/// `params` with candidate `c` at `value` on `names` (and its fixed companions); an axis
/// without a measured position keeps its strength as it was.
fn with_fixed(c: &Candidate, params: &WristParams, names: &[String], value: f64) -> WristParams {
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

/// Candidate `c`: a grid over its strength with the baseline held, then Levenberg-Marquardt
/// on its strength and the baseline parameters together, from the best grid point and, if
/// given, from the equation-error start `from` (values by name; the others as at the grid
/// point), in parallel; the lower fit-window error is kept. `baseline`: the calibrated
/// parameters, the names of the calibrated ones and their values.
fn fit_candidate(
    problem: &Problem,
    c: &Candidate,
    axes: &[usize],
    baseline: (&WristParams, &[String], &[f64]),
    from: Option<&Values>,
) -> Option<(Scored, String)> {
    let (calibrated, names, values) = baseline;
    let cnames = candidate_names(c, axes);
    let (lo, hi) = c.range;
    let points = 7;
    let grid: Vec<f64> = (0..points)
        .map(|k| {
            let u = k as f64 / (points - 1) as f64;
            match c.scale {
                Scale::Logarithmic => (lo.ln() + u * (hi.ln() - lo.ln())).exp(),
                Scale::Linear => lo + u * (hi - lo),
            }
        })
        .collect();
    // A companion is per axis when the candidate is, else wrist-wide (the supply's volume).
    let prefixes: Vec<String> = if c.per_axis {
        axes.iter()
            .map(|&i| format!("{}.", AXIS_NAMES[i]))
            .collect()
    } else {
        vec![String::new()]
    };
    let companions: Vec<(String, f64, (f64, f64))> = c
        .free
        .iter()
        .flat_map(|f| {
            prefixes
                .iter()
                .map(move |p| (format!("{p}{}", f.name), f.start, f.range))
        })
        .collect();
    let companion_names: Vec<String> = companions.iter().map(|c| c.0.clone()).collect();
    // The grid runs over the strength and over every bounded companion (same value on
    // every axis): on a position-only line record the joint fit from the companion's
    // start alone stopped with the time constant at its floor and the line's error above
    // the baseline's.
    let at = |v: f64, combo: &[f64]| -> WristParams {
        let per_axis: Vec<f64> = combo
            .iter()
            .flat_map(|&u| std::iter::repeat_n(u, prefixes.len()))
            .collect();
        with_values(
            &with_fixed(c, calibrated, &cnames, v),
            &companion_names,
            &per_axis,
        )
    };
    let (best, best_combo) = companion_grid(c.free)
        .into_iter()
        .flat_map(|combo| grid.iter().map(move |&v| (v, combo.clone())))
        .map(|(v, combo)| {
            let ss = problem.sum_of_squares(&at(v, &combo));
            (v, combo, ss)
        })
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .map(|(v, combo, _)| (v, combo))?;
    let start_params = at(best, &best_combo);
    let mut all_names: Vec<String> = cnames.clone();
    all_names.extend(companions.iter().map(|c| c.0.clone()));
    all_names.extend(names.iter().cloned());
    let mut start = vec![best; cnames.len()];
    start.extend(
        best_combo
            .iter()
            .flat_map(|&u| std::iter::repeat_n(u, prefixes.len())),
    );
    start.extend_from_slice(values);
    // The candidate's strength and its free companions stay in their plausible ranges (a
    // line volume beyond the dead volume has no meaning, and the model would not run; a
    // line time constant near the solver's floor makes it crawl).
    let ranges: Vec<(f64, f64)> = std::iter::repeat_n((lo, hi), cnames.len())
        .chain(companions.iter().map(|c| c.2))
        .collect();
    let clamp = |theta: &[f64]| -> Vec<f64> {
        let bounded = problem.bounded(&all_names, theta);
        bounded
            .iter()
            .enumerate()
            .map(|(j, &v)| ranges.get(j).map_or(v, |r| v.clamp(r.0, r.1)))
            .collect()
    };
    let residual = |theta: &[f64], out: &mut [f64]| {
        problem.residuals(&with_values(&start_params, &all_names, &clamp(theta)), out);
    };
    let typical = match c.scale {
        Scale::Logarithmic => best,
        Scale::Linear => 0.1 * (hi - lo),
    };
    let parameters: Vec<Parameter> = all_names
        .iter()
        .zip(&start)
        .enumerate()
        .map(|(j, (n, &s))| {
            if j < cnames.len() && c.scale == Scale::Linear {
                Parameter::free(n, s, typical)
            } else if j < cnames.len() {
                Parameter::non_negative(n, s, typical)
            } else {
                Parameter::non_negative(n, s, s.abs().max(1e-12))
            }
        })
        .collect();
    let mut starts = vec![start.clone()];
    if let Some(from) = from {
        starts.push(
            all_names
                .iter()
                .zip(&start)
                .map(|(n, &s)| from.get(n).copied().unwrap_or(s))
                .collect(),
        );
    }
    let starts: Vec<Vec<f64>> = starts
        .iter()
        .map(|s| problem.interior(&all_names, s))
        .collect();
    let (which, fit) = starts
        .par_iter()
        .enumerate()
        .map(|(k, s)| {
            let parameters: Vec<Parameter> = parameters
                .iter()
                .zip(s)
                .map(|(p, &v)| Parameter {
                    start: v,
                    ..p.clone()
                })
                .collect();
            let patience = if problem.pressures {
                PATIENCE
            } else {
                PATIENCE_POSITION_ONLY
            };
            (
                k,
                least_squares_with(&residual, problem.n_fit, &parameters, STEP, patience),
            )
        })
        .min_by(|a, b| a.1.sum_of_squares.total_cmp(&b.1.sum_of_squares))
        .expect("a start");
    let note = format!(
        "{} fit: {} parameters, from the {} start, {} evaluations, {}",
        c.effect,
        all_names.len(),
        if which == 0 {
            "calibrated-baseline"
        } else {
            "equation-error"
        },
        fit.evaluations,
        if fit.termination == "LostPatience" {
            "stopped at the evaluation budget".to_string()
        } else {
            format!("stopped: {}", fit.termination)
        }
    );
    let theta = clamp(&fit.params);
    let theta_for_errors = theta.clone();
    let params = with_values(&start_params, &all_names, &theta);
    let values: Values = all_names.iter().cloned().zip(theta).collect();
    let mut scored = problem.score(params, values)?;
    scored.fitted_count = all_names.len();
    let scales: Vec<f64> = parameters.iter().map(|p| p.scale).collect();
    scored.standard_errors = problem.standard_errors(
        &start_params,
        &all_names,
        &theta_for_errors,
        &scales,
        &clamp,
    );
    Some((scored, note))
}

/// The companion values the grid of a candidate tries, one entry per combination of its
/// free companions (in order): each companion's start and, over a bounded positive range,
/// its ends and their geometric middle.
fn companion_grid(free: &[Free]) -> Vec<Vec<f64>> {
    let mut combos = vec![Vec::new()];
    for f in free {
        let (lo, hi) = f.range;
        let mut values = vec![f.start];
        if lo > 0.0 && hi.is_finite() {
            values.extend([lo, (lo * hi).sqrt(), hi]);
        }
        combos = combos
            .iter()
            .flat_map(|combo| {
                values.iter().map(move |&v| {
                    let mut next = combo.clone();
                    next.push(v);
                    next
                })
            })
            .collect();
    }
    combos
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

/// The decision rule's view of a model: noise-normalised validation RMSE averaged over the
/// columns, BIC on the fit window, and the residual's whiteness measured against the noise
/// floor: its autocovariance at lags 1..=L in units of the noise variance, `r_k s^2 /
/// sigma^2` (`s^2` the residual's variance, `sigma` the column's noise level), as the
/// fraction of lags inside the 99 % band of white noise (+-2.576/sqrt(N)) and as its mean
/// square. Not the normalised `r_k` of the report: once a candidate removes the large
/// systematic part of a prediction error, what is left is small but its normalised
/// autocorrelation can be as high (half the size and the same shape has the same r_k); its
/// coloured part against the noise floor is what a missing effect leaves and a right one
/// removes.
pub fn score_of(s: &Scored, noise: &[f64], lags: usize) -> Score {
    let rms = s.validation.rms();
    let validation_rmse =
        rms.iter().zip(noise).map(|((_, e), n)| e / n).sum::<f64>() / rms.len().max(1) as f64;
    let (_, _, acf) = whiteness(&s.validation, lags);
    let columns = noise.len().max(1) as f64;
    let (mut inside, mut coloured, mut white) = (0.0, 0.0, 0.0);
    for ((name, r), sigma) in s
        .validation
        .columns
        .iter()
        .zip(&s.validation.residuals)
        .zip(noise)
    {
        let n = r.len().max(1) as f64;
        let m = r.iter().sum::<f64>() / n;
        let variance = r.iter().map(|e| (e - m) * (e - m)).sum::<f64>() / n;
        let scale = variance / (sigma * sigma);
        let band = residual::band_99(r.len());
        let tail = &acf[name][1..];
        let count = tail.len().max(1) as f64;
        inside += tail.iter().filter(|rk| (*rk * scale).abs() <= band).count() as f64 / count;
        coloured += tail.iter().map(|rk| (rk * scale).powi(2)).sum::<f64>() / count;
        white += 1.0 / n;
    }
    let n: usize = s.fit.residuals.iter().map(Vec::len).sum();
    Score {
        validation_rmse,
        bic: fit::bic(s.fit_sum_of_squares, n, s.fitted_count),
        whiteness: inside / columns,
        mean_square_autocorrelation: coloured / columns,
        white_mean_square: white / columns,
    }
}
