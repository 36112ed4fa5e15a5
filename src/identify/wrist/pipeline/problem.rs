//! The fitting problem every step shares: the records with their windows, the prediction
//! of a parameter set by multiple shooting ([`crate::identify::wrist::shooting::predict`]),
//! its noise-normalised residuals, Levenberg-Marquardt from several starts, and the
//! standard errors at an optimum.

use rayon::prelude::*;

use super::setup;
use super::{IdentifyError, Options};
use crate::identify::fit::{self, least_squares_with, Parameter};
use crate::identify::report::Values;
use crate::identify::wrist::axis_cache::AxisCache;
use crate::identify::wrist::names::{range_of, with_values};
use crate::identify::wrist::records::Part;
use crate::identify::wrist::shooting::{Observed, Prediction};
use crate::identify::wrist::Observation;
use crate::io::data::Record;
use crate::model::WristParams;

/// Forward-difference step of the fits, in units of each parameter's magnitude.
pub(crate) const STEP: f64 = 0.02;

/// Evaluation budget of a candidate's Levenberg-Marquardt fit, in units of (parameters + 1):
/// about this many Jacobians. 3 stopped the joint fits of a leak or a line with the baseline
/// before the baseline friction had moved back from where the calibration without the
/// effect had put it. Position only: 3, as the prediction there also runs the pressure
/// observer over the whole record (`shooting.rs`), several times the cost.
pub(crate) const PATIENCE: usize = 6;

/// Relative change of the sum of squares, and of the parameters, that ends a fit: the
/// residuals are noise-normalised, so their sum of squares is about their count (thousands)
/// and 1e-4 of it is below one unit of chi-square, far under what the decision rule can
/// tell apart; the parameters' standard errors are per cents. The crate's default (a few
/// machine epsilons) spent every fit's whole budget.
pub(crate) const TOLERANCE: f64 = 1e-4;
pub(crate) const PATIENCE_POSITION_ONLY: usize = 3;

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

/// Noise level of a measured column ([`crate::identify::wrist::noise::level`]: the median absolute
/// difference of the least contaminated order, scaled to a standard deviation).
pub fn noise_level(values: &[f64]) -> f64 {
    crate::identify::wrist::noise::level(values)
}

/// Bounds of parameters by name: (name, lowest, highest).
pub(super) type Bounds = Vec<(String, f64, f64)>;

/// The parameters of `names` whose `values` sit at one of `bounds`.
pub(super) fn at_bounds(bounds: &Bounds, names: &[String], values: &[f64]) -> Vec<String> {
    names
        .iter()
        .zip(values)
        .filter(|(n, &v)| {
            bounds
                .iter()
                .any(|b| b.0 == **n && (v <= b.1 * (1.0 + 1e-9) || v >= b.2 * (1.0 - 1e-9)))
        })
        .map(|(n, _)| n.clone())
        .collect()
}

/// The records, their windows and noise levels, and the bounds of the calibrated
/// parameters: what every fit and score of the identification runs on.
pub(crate) struct Problem<'a> {
    /// The records fitted together, each with its windows (`records.rs`).
    pub(super) parts: Vec<Part<'a>>,
    /// Each record's observations, prepared once (`shooting.rs`).
    observed: Vec<Observed>,
    /// Recent one-axis fit-window predictions (`axis_cache.rs`).
    cache: AxisCache,
    pub(super) options: &'a Options,
    /// The measured columns the residuals compare, and each one's noise level (SI).
    pub(super) columns: Vec<String>,
    pub(super) noise: Vec<f64>,
    pub(crate) n_fit: usize,
    /// Bounds of the calibrated baseline parameters, by name.
    pub(super) bounds: Bounds,
    /// Whether every measured axis has its pressures.
    pub(crate) observation: Observation,
    /// The rig settings calibrated as uncertain, with their declared values.
    pub(crate) declared: Vec<(String, f64)>,
}

impl<'a> Problem<'a> {
    /// The problem of `records` with their settings `rigs` (initial pressures from the
    /// data, `initial_pressures.rs`): their windows, observations and each measured
    /// column's noise level, from all records joined (one jump per record boundary among
    /// thousands of samples: the median of the differences does not see it). No bounds
    /// yet: the calibration sets them.
    pub(super) fn new(
        records: &[(&'a Record, WristParams)],
        rigs: &[(WristParams, Vec<String>)],
        options: &'a Options,
        observation: Observation,
    ) -> Result<Self, IdentifyError> {
        let rig = &rigs[0].0;
        let parts = setup::parts(records, rigs, options, observation)?;
        let observed = parts
            .iter()
            .map(|p| Observed::new(p.record, &p.params(rig), &options.shooting))
            .collect();
        let mut problem = Problem {
            parts,
            observed,
            cache: AxisCache::default(),
            options,
            columns: Vec::new(),
            noise: Vec::new(),
            n_fit: 0,
            bounds: Vec::new(),
            observation,
            declared: Vec::new(),
        };
        let at_rig = problem
            .predict(rig, false)
            .ok_or(IdentifyError::NotJoined)?;
        problem.noise = at_rig
            .columns
            .iter()
            .map(|c| {
                let joined: Vec<f64> = records
                    .iter()
                    .flat_map(|r| r.0.column(c).expect("a measured column").iter().copied())
                    .collect();
                noise_level(&joined)
            })
            .collect();
        problem.n_fit = at_rig.residuals.iter().map(Vec::len).sum();
        problem.columns = at_rig.columns;
        Ok(problem)
    }
}

impl Problem<'_> {
    /// `theta` (values of `names`) with every calibrated baseline parameter inside its
    /// bounds and every effect's parameter inside its candidate's range. An accepted
    /// effect refitted without its range (the backward check, the second calibration) once
    /// took a spool lag to 1.5 us, a hundredth of its range's floor, where the adaptive
    /// solver takes steps of the lag: predictions at 5e7 evaluations per simulated second,
    /// a survey record of 3.3 s running for hours.
    pub(crate) fn bounded(&self, names: &[String], theta: &[f64]) -> Vec<f64> {
        self.clamped(names, theta, 1.0)
    }

    /// The parameters of `names` whose `values` sit at a bound.
    pub(super) fn at_bound(&self, names: &[String], values: &[f64]) -> Vec<String> {
        at_bounds(&self.bounds, names, values)
    }

    /// `theta` clamped to the bounds, the upper ones scaled by `upper`.
    fn clamped(&self, names: &[String], theta: &[f64], upper: f64) -> Vec<f64> {
        names
            .iter()
            .zip(theta)
            .map(|(n, &v)| match self.bounds.iter().find(|b| b.0 == *n) {
                Some(b) => v.clamp(b.1, b.2 * upper),
                None => range_of(n).map_or(v, |r| v.clamp(r.0, r.1)),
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
    pub(crate) fn interior(&self, names: &[String], theta: &[f64]) -> Vec<f64> {
        // A non-negative parameter's step of STEP in its scaled square root moves it by
        // about 2 STEP; twice that as margin.
        let margin = if self.observation.pressures() {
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
    pub(super) fn predict(&self, params: &WristParams, validation: bool) -> Option<Prediction> {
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
                    crate::identify::wrist::axis_cache::merge(per_axis?)?
                };
                Some((p, part.offset))
            })
            .collect();
        crate::identify::wrist::records::join(parts?)
    }

    /// Normalised fit-window residuals of `params` into `out` (large where the simulation
    /// fails, so the fit backs off).
    pub(crate) fn residuals(&self, params: &WristParams, out: &mut [f64]) {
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

    pub(crate) fn sum_of_squares(&self, params: &WristParams) -> f64 {
        let mut out = vec![0.0; self.n_fit];
        self.residuals(params, &mut out);
        out.iter().map(|e| e * e).sum()
    }

    pub(crate) fn score(&self, params: WristParams, values: Values) -> Option<Scored> {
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
    pub(crate) fn standard_errors(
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
    pub(super) fn calibrate(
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
