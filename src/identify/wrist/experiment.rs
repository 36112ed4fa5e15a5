//! When a record cannot tell two fitted rivals apart, what experiment would: each rival
//! is simulated under a few alternative experiments on the rig, the first rival's result
//! taken as the record it would give, and the second scored on it by the same multiple
//! shooting the identification uses ([`super::shooting::predict`]). The experiment whose
//! predicted prediction error is largest relative to the noise separates them best.
//!
//! Experiments tried: the same inputs (the reference point), the same inputs with the
//! chamber pressures measured (where they were not), the supply pressure lowered by
//! 1.5 kgf/cm^2, the reference steps doubled (within the stroke), and the carrier
//! frequency 4 Hz higher. Each is a change a rig engineer can make in an afternoon.

use super::shooting::{predict, Settings};
use crate::identify::report::Suggestion;
use crate::io::data::Record;
use crate::model::units::KGF_PER_CM2;
use crate::model::{Inputs, WristParams};
use crate::simulation::{simulate, InputSignal};
use crate::solver::SolverSettings;
use crate::variables::AXIS_NAMES;

/// Noise assumed for a chamber pressure no sensor measured yet, Pa: a 0-10 bar
/// piezoresistive transducer sampled at 3 ms (0.05 % of span).
const PRESSURE_NOISE: f64 = 500.0;

/// Longest stretch of the record simulated, s: the rivals' differences show within a
/// few reference steps, and the suggestion stays cheap beside the fits.
const MAX_DURATION: f64 = 4.0;

/// One alternative experiment: its name, what it does to the rig and to the inputs, and
/// whether it measures the pressures.
struct Alternative {
    name: &'static str,
    rig: fn(&mut WristParams),
    inputs: fn(&mut Inputs),
    pressures: bool,
}

/// The suggestion for rivals `a` and `b` (fitted parameters, named `names`) of `record`;
/// `noise` is the record's position noise level (m) per axis name, `pressures` whether it
/// measured them. `None` when no experiment could be simulated.
pub fn suggest(
    record: &Record,
    names: [&str; 2],
    a: &WristParams,
    b: &WristParams,
    position_noise: f64,
    pressures: bool,
) -> Option<Suggestion> {
    let (axes, _) = super::measured_axes(record);
    let keep = |_: &mut WristParams| {};
    let same = |_: &mut Inputs| {};
    let alternatives = [
        Alternative {
            name: "the same experiment",
            rig: keep,
            inputs: same,
            pressures,
        },
        Alternative {
            name: "the same experiment with both chamber pressures measured",
            rig: keep,
            inputs: same,
            pressures: true,
        },
        Alternative {
            name: "supply pressure 1.5 kgf/cm^2 lower",
            rig: |p| p.supply_pressure -= 1.5 * KGF_PER_CM2,
            inputs: same,
            pressures,
        },
        Alternative {
            name: "reference steps twice as large",
            rig: keep,
            inputs: |i| {
                for axis in &mut i.axes {
                    axis.reference = (2.0 * axis.reference).clamp(-4e-3, 4e-3);
                }
            },
            pressures,
        },
        Alternative {
            name: "carrier frequency 4 Hz higher",
            rig: |p| {
                p.x.carrier_frequency += 4.0;
                p.y.carrier_frequency += 4.0;
            },
            inputs: same,
            pressures,
        },
    ];
    let scored: Vec<(&str, f64)> = alternatives
        .iter()
        .filter(|alt| !(alt.pressures && pressures && alt.name.contains("measured")))
        .filter_map(|alt| {
            let (mut pa, mut pb) = (*a, *b);
            (alt.rig)(&mut pa);
            (alt.rig)(&mut pb);
            let inputs: Vec<Inputs> = record
                .inputs
                .iter()
                .map(|i| {
                    let mut i = *i;
                    (alt.inputs)(&mut i);
                    i
                })
                .collect();
            let end = record
                .times
                .partition_point(|&t| t <= record.times[0] + MAX_DURATION);
            let times = record.times[..end].to_vec();
            let inputs = inputs[..end].to_vec();
            let synthetic = simulated_record(&pa, &times, &inputs, &axes, alt.pressures)?;
            let p = predict(
                &synthetic,
                &pb,
                SolverSettings::default(),
                &Settings::default(),
                0..times.len(),
            )?;
            let separation = p
                .columns
                .iter()
                .zip(p.rms())
                .map(|(c, (_, e))| {
                    let sigma = if c.ends_with("position") {
                        position_noise
                    } else {
                        PRESSURE_NOISE
                    };
                    e / sigma
                })
                .sum::<f64>()
                / p.columns.len().max(1) as f64;
            Some((alt.name, separation))
        })
        .collect();
    let now = scored.first()?.1;
    let best = scored.iter().skip(1).max_by(|x, y| x.1.total_cmp(&y.1))?;
    Some(Suggestion {
        experiment: best.0.to_string(),
        between: [names[0].to_string(), names[1].to_string()],
        separation: best.1,
        separation_now: now,
    })
}

/// The noise-free record that rig `params` would give under `inputs` at `times`: the
/// sensor position of each of `axes`, and the chamber pressures if `pressures`.
pub(super) fn simulated_record(
    params: &WristParams,
    times: &[f64],
    inputs: &[Inputs],
    axes: &[usize],
    pressures: bool,
) -> Option<Record> {
    params.check_consistency().ok()?;
    // The record's own times from 0: `simulate` starts there.
    let t0 = *times.first()?;
    let shifted: Vec<f64> = times.iter().map(|t| t - t0).collect();
    let table = crate::simulation::InputTable::new(shifted.clone(), inputs.to_vec());
    let duration = *shifted.last()?;
    let trajectory = simulate(
        *params,
        SolverSettings::default(),
        &table,
        duration,
        duration / (times.len() - 1) as f64,
    )
    .ok()?;
    let mut measured = Vec::new();
    for &i in axes {
        let prefix = AXIS_NAMES[i];
        measured.push((
            format!("{prefix}.position"),
            trajectory.signal(i, |o| o.sensor_position),
        ));
        if pressures {
            measured.push((format!("{prefix}.p1"), trajectory.signal(i, |o| o.p1)));
            measured.push((format!("{prefix}.p2"), trajectory.signal(i, |o| o.p2)));
        }
    }
    Some(Record {
        inputs: trajectory.times.iter().map(|&t| table.at(t)).collect(),
        times: trajectory.times,
        measured,
        notices: Vec::new(),
    })
}
