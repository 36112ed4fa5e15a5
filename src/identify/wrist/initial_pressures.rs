//! The initial chamber pressures of a record, from the data where they were measured.
//!
//! `params.rs` documents `p1_initial` and `p2_initial` as an assumption ((Ps + Patm) / 2);
//! a record with the chamber pressures says what they were. Multiple shooting restarts
//! every prediction from the measured pressures anyway (`shooting.rs`), so the scores do
//! not depend on them; the calibrated rig settings do: `wrist simulate --config` and the
//! FMU start from them. Each is the local quadratic fit of the first samples
//! ([`super::smoothing::local_quadratic`], the smoothing of the restarts) evaluated at the
//! first sample time. A position-only axis keeps the rig's values (nothing measured says
//! otherwise; its observer forgets its start within a few carrier periods).

use super::equation_error::AxisSignals;
use super::smoothing::local_quadratic;
use crate::io::data::Record;
use crate::model::WristParams;
use crate::variables::AXIS_NAMES;

/// Half-width of the smoothing window, samples (as the restarts' default).
const HALF_WINDOW: usize = 2;

/// `params` with the initial pressures of every axis whose pressures `record` has set to
/// the measured ones at its first sample, and a line per axis saying what was set.
pub fn from_record(record: &Record, params: &WristParams) -> (WristParams, Vec<String>) {
    let mut out = *params;
    let mut notes = Vec::new();
    if record.times.len() < 2 * HALF_WINDOW + 1 {
        return (out, notes);
    }
    for (i, prefix) in AXIS_NAMES.iter().enumerate() {
        let Some(signals) = AxisSignals::from_record(record, i) else {
            continue;
        };
        let first = |v: &[f64]| local_quadratic(&record.times, v, HALF_WINDOW)[0].value;
        let (p1, p2) = (first(&signals.p1), first(&signals.p2));
        if !(p1 > 0.0 && p2 > 0.0 && p1.is_finite() && p2.is_finite()) {
            continue;
        }
        let axis = if i == 0 { &mut out.x } else { &mut out.y };
        notes.push(format!(
            "{prefix}.p1_initial {:.0} -> {p1:.0} Pa, {prefix}.p2_initial {:.0} -> {p2:.0} Pa \
             (measured at the first sample)",
            axis.p1_initial, axis.p2_initial
        ));
        (axis.p1_initial, axis.p2_initial) = (p1, p2);
    }
    (out, notes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Inputs;

    fn record(columns: &[(&str, Vec<f64>)]) -> Record {
        let n = columns[0].1.len();
        Record {
            times: (0..n).map(|k| 0.003 * k as f64).collect(),
            inputs: vec![Inputs::default(); n],
            measured: columns
                .iter()
                .map(|(c, v)| (c.to_string(), v.clone()))
                .collect(),
            notices: Vec::new(),
        }
    }

    #[test]
    fn measured_pressures_set_the_start_and_position_only_keeps_the_rig_values() {
        // A chamber pressure rising linearly from 2.5 bar: the value at the first sample
        // is the line's start, whatever the smoothing window.
        let ramp = |p0: f64| (0..10).map(|k| p0 + 1e3 * k as f64).collect::<Vec<f64>>();
        let r = record(&[
            ("x.position", vec![0.0; 10]),
            ("x.p1", ramp(2.5e5)),
            ("x.p2", ramp(4.0e5)),
            ("y.position", vec![0.0; 10]),
        ]);
        let rig = WristParams::default();
        let (p, notes) = from_record(&r, &rig);
        assert!((p.x.p1_initial - 2.5e5).abs() < 1e-6, "{}", p.x.p1_initial);
        assert!((p.x.p2_initial - 4.0e5).abs() < 1e-6, "{}", p.x.p2_initial);
        assert_eq!(p.y.p1_initial, rig.y.p1_initial);
        assert_eq!(p.y.p2_initial, rig.y.p2_initial);
        assert_eq!(notes.len(), 1);
    }
}
