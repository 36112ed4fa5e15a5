//! Where the fits begin: equation-error estimates (eqs. 7 and 9 regressed sample by sample
//! where the pressures are measured) for the baseline friction and for the candidates
//! whose terms equation error sees.

use super::calibrated::{BOUND_HIGH, BOUND_LOW, CALIBRATED};
use crate::identify::wrist::names::value_of;
use crate::identify::wrist::records::Part;
use std::collections::BTreeMap;

use super::problem::Problem;
use crate::identify::report::Values;
use crate::identify::wrist::candidates::LIBRARY;
use crate::identify::wrist::equation_error::{
    piston_forces, AxisSignals, Settings as EquationSettings,
};
use crate::io::data::Record;
use crate::model::WristParams;
use crate::variables::AXIS_NAMES;

/// Equation-error start (eq. 9 regression on the fit window) for the baseline friction of
/// each axis, kept within a factor 2 of the rig's values.
pub(super) fn equation_error_start(
    record: &Record,
    fit_end: usize,
    params: &WristParams,
    names: &[String],
) -> Option<Vec<f64>> {
    let mut start: Vec<f64> = names.iter().map(|n| value_of(params, n)).collect();
    for (i, prefix) in AXIS_NAMES.iter().enumerate() {
        let Some(part) = fit_part(record, i, fit_end) else {
            continue;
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
                start[j] =
                    (nominal + term.coefficient).clamp(BOUND_LOW * nominal, BOUND_HIGH * nominal);
            }
        }
    }
    Some(start)
}

/// The element-wise mean of the starts.
pub(super) fn mean_start(starts: impl Iterator<Item = Vec<f64>>) -> Option<Vec<f64>> {
    let starts: Vec<Vec<f64>> = starts.collect();
    let first = starts.first()?;
    Some(
        (0..first.len())
            .map(|j| starts.iter().map(|s| s[j]).sum::<f64>() / starts.len() as f64)
            .collect(),
    )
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
///   orifice-area, leak and heat terms ([`crate::identify::wrist::equation_error::chamber_flows`]).
///
/// Baseline values are kept within the calibration bounds, strengths within the
/// candidate's range; a coefficient of the wrong sign gives no start.
///
/// Several records (`records.rs`): the regressions on the first record, the pressure
/// coefficients from the sliding samples of all records together (across supply pressures
/// is where they are seen).
fn candidate_starts(parts: &[Part], shared: &WristParams) -> Starts {
    use crate::identify::friction_rig::{fit_friction, Effect};
    use crate::identify::wrist::equation_error::{
        chamber_flows, friction_samples, piston_forces_with,
    };
    let mut out = Starts::default();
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
        let with_baseline =
            |analysis: &crate::identify::wrist::equation_error::Analysis| -> Values {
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

/// Start values of the candidate fits by effect, by FMU name.
pub(super) type Starts = BTreeMap<&'static str, Values>;

/// The starts of every candidate's fit beside the calibrated baseline (its parameters
/// `names`, those of them calibrated `at_bound`, and its `second_start`), and what they
/// are for the report's method: with pressures the equation-error estimates
/// ([`candidate_starts`]), from the position alone the rig's friction (`estimate.rs`).
pub(super) fn for_candidates(
    problem: &Problem,
    rig: &WristParams,
    names: &[String],
    at_bound: &[String],
    second_start: &Values,
) -> (Starts, Vec<String>) {
    if !problem.observation.pressures() {
        let note = "candidate fits: Levenberg-Marquardt from the calibrated baseline and from \
                    the rig's friction (estimate.rs); best kept";
        return (
            crate::identify::wrist::estimate::rig_starts(rig, names),
            vec![note.to_string()],
        );
    }
    let mut starts = candidate_starts(&problem.parts, rig);
    let mut notes = Vec::new();
    // A calibrated baseline parameter at its bound has traded itself against something
    // the baseline lacks (on a sensor-lag record: Coulomb friction at twice, viscous at
    // half the rig's); Levenberg-Marquardt cannot bring a clamped parameter back (the
    // residual is flat beyond the bound). The candidates without an equation-error start
    // of their own then also start from the baseline's equation-error estimate, which no
    // prediction error has traded.
    if !at_bound.is_empty() {
        notes.push(format!(
            "calibrated at a bound: {}; candidates without an equation-error start also \
             start from the baseline's equation-error estimate",
            at_bound.join(", ")
        ));
        for c in &LIBRARY {
            starts
                .entry(c.effect)
                .or_insert_with(|| second_start.clone());
        }
    }
    if !starts.is_empty() {
        notes.push(format!(
            "candidate fits: Levenberg-Marquardt from the calibrated baseline and from the \
             equation-error estimate of {}; best kept",
            starts.keys().copied().collect::<Vec<_>>().join(", ")
        ));
    }
    (starts, notes)
}
