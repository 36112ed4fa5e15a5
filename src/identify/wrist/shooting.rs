//! Multiple shooting: the model restarted from the measured state every few carrier
//! periods and scored on how well it predicts the samples until the next restart.
//!
//! Over a whole record the simulated PWM switch times drift away from the measured ones
//! and the output error stops measuring the model (issue 4: a 5 % friction error already
//! puts the trajectory seven noise sigmas off). Over a short horizon from a measured state
//! the prediction stays phase-locked, so its error measures the model's physics and is a
//! smooth function of the parameters: the score to compare the baseline with each candidate
//! and to polish the equation-error estimates. Restarting needs the full state, so the
//! record must have the chamber pressures of the axes it scores; the position gives x and
//! (smoothed) v, the valve reconstruction the PI integral and the valves with the
//! transitions under way, and the effects' own states start at their equilibrium with the
//! measured ones (sensor reading at x, line pressures at the chamber's, spools at their
//! valve's state). The supply pressure and the chamber temperatures, which no rig measures,
//! are carried over from the end of the previous prediction (Ps and Ts at the first).

use super::equation_error::AxisSignals;
use super::smoothing::local_quadratic;
use super::valves::{reconstruct, ValveTrack};
use crate::io::data::Record;
use crate::model::axis::{
    AXIS_STATES, INTEGRAL, LINE1, LINE2, P1, P2, SENSOR, SPOOL1, SPOOL2, T1, T2, V, X,
};
use crate::model::piston::Mode;
use crate::model::wrist::SUPPLY;
use crate::model::WristParams;
use crate::simulation::{InputSignal, Simulation};
use crate::solver::SolverSettings;

/// Settings of the multiple shooting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Samples predicted from each restart.
    pub horizon: usize,
    /// Half-width of the smoothing window for the restart states, samples.
    pub half_window: usize,
    /// Comparator grid of the valve reconstruction, s.
    pub comparator_grid: f64,
}

impl Default for Settings {
    fn default() -> Self {
        // 30 samples of 3 ms: about 1.3 carrier periods at 14 Hz.
        Self {
            horizon: 30,
            half_window: 2,
            comparator_grid: 1e-4,
        }
    }
}

/// Root-mean-square prediction error per measured column, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct PredictionError {
    pub rms: Vec<(String, f64)>,
    /// Predicted samples per column.
    pub samples: usize,
}

impl PredictionError {
    pub fn of(&self, column: &str) -> Option<f64> {
        self.rms.iter().find(|(c, _)| c == column).map(|(_, v)| *v)
    }
}

struct Axis {
    index: usize,
    signals: AxisSignals,
    x: Vec<super::smoothing::Local>,
    p1: Vec<super::smoothing::Local>,
    p2: Vec<super::smoothing::Local>,
    valves: ValveTrack,
}

/// The multiple-shooting prediction error of `params` on `record`. `None` when no axis has
/// position and both pressures, or the record is shorter than one horizon.
pub fn prediction_error(
    record: &Record,
    params: &WristParams,
    solver: SolverSettings,
    s: &Settings,
) -> Option<PredictionError> {
    let times = &record.times;
    let h = s.half_window;
    let axes: Vec<Axis> = (0..2)
        .filter_map(|i| {
            let signals = AxisSignals::from_record(record, i)?;
            let valves = reconstruct(
                times,
                &signals.reference,
                &signals.position,
                params.axis(i),
                s.comparator_grid,
            );
            Some(Axis {
                index: i,
                x: local_quadratic(times, &signals.position, h),
                p1: local_quadratic(times, &signals.p1, h),
                p2: local_quadratic(times, &signals.p2, h),
                signals,
                valves,
            })
        })
        .collect();
    if axes.is_empty() || times.len() < 2 * h + s.horizon + 2 {
        return None;
    }
    let inputs = record.input_table();
    let mut squares = vec![[0.0; 3]; axes.len()];
    let mut count = 0;
    let mut start = h;
    let mut supply = params.supply_pressure;
    let ts = params.gas.supply_temperature;
    let mut temperatures = vec![[ts, ts]; axes.len()];
    while start + s.horizon < times.len() - h {
        let t0 = times[start];
        let mut sim = Simulation::new(*params, solver, t0, &inputs.at(t0));
        sim.state.y[SUPPLY] = supply;
        for (axis, t) in axes.iter().zip(&temperatures) {
            restart(&mut sim, axis, start, &inputs.at(t0));
            let o = axis.index * AXIS_STATES;
            (sim.state.y[o + T1], sim.state.y[o + T2]) = (t[0], t[1]);
        }
        let span = start + 1..=start + s.horizon;
        for (k, &t) in times
            .iter()
            .enumerate()
            .take(*span.end() + 1)
            .skip(*span.start())
        {
            sim.advance_to(t, &inputs);
            let out = sim.outputs(&inputs.at(t));
            for (sums, axis) in squares.iter_mut().zip(&axes) {
                let o = out.axes[axis.index];
                let errors = [
                    o.sensor_position - axis.signals.position[k],
                    o.p1 - axis.signals.p1[k],
                    o.p2 - axis.signals.p2[k],
                ];
                for (sum, e) in sums.iter_mut().zip(errors) {
                    *sum += e * e;
                }
            }
            count += 1;
        }
        supply = sim.state.y[SUPPLY];
        for (axis, t) in axes.iter().zip(temperatures.iter_mut()) {
            let o = axis.index * AXIS_STATES;
            *t = [sim.state.y[o + T1], sim.state.y[o + T2]];
        }
        start += s.horizon;
    }
    let mut rms = Vec::new();
    for (a, axis) in axes.iter().enumerate() {
        let prefix = crate::variables::AXIS_NAMES[axis.index];
        for (c, name) in ["position", "p1", "p2"].iter().enumerate() {
            rms.push((
                format!("{prefix}.{name}"),
                (squares[a][c] / count as f64).sqrt(),
            ));
        }
    }
    Some(PredictionError {
        rms,
        samples: count,
    })
}

/// Puts the measured state of `axis` at sample `k` into the simulation.
fn restart(sim: &mut Simulation, axis: &Axis, k: usize, inputs: &crate::model::Inputs) {
    let model = &sim.wrist.axes[axis.index];
    let half_stroke = model.piston.half_stroke;
    let snapshot = axis.valves.snapshots[k];
    let o = axis.index * AXIS_STATES;
    let y = &mut sim.state.y;
    let measured = axis.x[k];
    // The rig records the sensor reading; under a first-order sensor lag the piston runs
    // ahead of it: x = x_s + tau dx_s/dt (and v likewise).
    let tau = model.effects.sensor_time_constant;
    let x = (measured.value + tau * measured.rate).clamp(-half_stroke, half_stroke);
    let v = measured.rate + tau * measured.curvature;
    let (p1, p2) = (axis.p1[k].value, axis.p2[k].value);
    y[o + X] = x;
    y[o + V] = v;
    (y[o + P1], y[o + P2]) = (p1, p2);
    y[o + INTEGRAL] = snapshot.integral;
    y[o + SENSOR] = measured.value.clamp(-half_stroke, half_stroke);
    (y[o + LINE1], y[o + LINE2]) = (p1, p2);
    y[o + SPOOL1] = f64::from(u8::from(snapshot.valves[0].open));
    y[o + SPOOL2] = f64::from(u8::from(snapshot.valves[1].open));
    let d = &mut sim.state.discrete[axis.index];
    d.s1 = snapshot.s1;
    (d.valve1, d.valve2) = (snapshot.valves[0], snapshot.valves[1]);
    let state: [f64; AXIS_STATES] = y[o..o + AXIS_STATES].try_into().expect("axis state");
    let input = inputs.axes[axis.index];
    // A piston that hardly moves and that static friction can hold is stuck.
    let held = model
        .piston_at(&state)
        .sticks(0.0, 0.0, model.drive(&state, input));
    d.mode = if v.abs() < 2e-3 && held {
        y[o + V] = 0.0;
        Mode::Stick
    } else {
        Mode::Slip
    };
}
