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
//! are carried over from the end of the previous prediction (Ps and Ts at the record's
//! first), also into a window that starts later in the record.

mod observer;
pub use observer::Observer;

use super::equation_error::AxisSignals;
use super::smoothing::local_quadratic;
use super::valves::{reconstruct, ValveTrack};
use crate::io::data::Record;
use crate::model::axis::{
    AXIS_STATES, INTEGRAL, LINE1, LINE2, P1, P2, SENSOR, SENSOR_FILTER, SPOOL1, SPOOL2, T1, T2, V,
    X,
};
use crate::model::piston::Mode;
use crate::model::WristParams;
use crate::simulation::{InputSignal, Simulation};
use crate::solver::SolverSettings;

/// Settings of the multiple shooting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Samples predicted from each restart where every scored axis has its pressures.
    pub horizon: usize,
    /// Samples predicted from each restart where an axis has its position only.
    pub position_only_horizon: usize,
    /// Half-width of the smoothing window for the restart states, samples.
    pub half_window: usize,
    /// Comparator grid of the valve reconstruction, s.
    pub comparator_grid: f64,
    /// Samples after each restart from which the restart velocity is corrected (0: none);
    /// see [`predict`].
    pub velocity_correction: usize,
    /// How a position-only axis's pressures are estimated for its restarts.
    pub observer: Observer,
}

impl Settings {
    /// The horizon of a record whose scored axes all have their pressures (`pressures`) or
    /// not.
    pub fn horizon_for(&self, pressures: bool) -> usize {
        if pressures {
            self.horizon
        } else {
            self.position_only_horizon
        }
    }
}

impl Default for Settings {
    fn default() -> Self {
        // 30 samples of 3 ms: about 1.3 carrier periods at 14 Hz. Position only, twice
        // that: each restart there starts from the observer's pressures and a velocity
        // smoothed from 2 um noise, whose errors set a floor of about 12 um under every
        // model's 90 ms prediction; over 180 ms an effect on the chambers has grown
        // further above that floor (on the one-axis leak records of
        // tests/identify/identify_wrist_data.rs the leak's validation drop went from 29 % to 50 %).
        Self {
            horizon: 30,
            position_only_horizon: 60,
            half_window: 2,
            comparator_grid: 1e-4,
            velocity_correction: 10,
            observer: Observer::Motion,
        }
    }
}

/// The largest correction of a restart velocity, m/s: ten times the standard error of the
/// smoothed derivative at 2 um noise and 3 ms (about 0.2 mm/s); beyond that the short
/// prediction is off for another reason than the restart state.
const MAX_VELOCITY_CORRECTION: f64 = 2e-3;

/// The most right-hand-side evaluations per simulated second a prediction may take before
/// its parameter set is taken as one that cannot be simulated: 500 times the two-axis
/// Fig. 7 wrist's (about 2 000 per second). Only a trial far from any rig gets there (a lag
/// of microseconds, which the adaptive solver follows step by step); without the limit one
/// such trial of a fit took minutes, where a whole identification takes seconds.
const MAX_EVALUATIONS_PER_SECOND: f64 = 1e6;

/// `Some` while `sim` has spent no more than [`MAX_EVALUATIONS_PER_SECOND`] on the
/// `simulated` seconds since it started.
fn within_budget(sim: &Simulation, simulated: f64) -> Option<()> {
    let budget = MAX_EVALUATIONS_PER_SECOND * simulated;
    (sim.rhs_evaluations() as f64 <= budget).then_some(())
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

#[derive(Clone)]
struct Axis {
    index: usize,
    signals: AxisSignals,
    /// Whether the chamber pressures were measured (scored) or not (estimated by
    /// the observer, `shooting/observer.rs`; the restarts use them all the same).
    pressures: bool,
    x: Vec<super::smoothing::Local>,
    p1: Vec<super::smoothing::Local>,
    p2: Vec<super::smoothing::Local>,
    /// Position only: the observer's line pressures (`tube_dynamics`) at every sample, NaN
    /// where it has none; empty with measured pressures.
    lines: Vec<[f64; 2]>,
    valves: ValveTrack,
    /// What `valves` were reconstructed for.
    control: Option<Control>,
}

/// The short predictions of a multiple-shooting run, per measured column.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// Measured columns scored (`x.position`, `x.p1`, ...).
    pub columns: Vec<String>,
    /// Sample index of every predicted sample (restart samples themselves excluded).
    pub samples: Vec<usize>,
    /// Per column: predicted values at `samples`.
    pub predicted: Vec<Vec<f64>>,
    /// Per column: predicted minus measured at `samples`.
    pub residuals: Vec<Vec<f64>>,
    /// Start of each prediction (segment) in `samples`.
    pub segment_starts: Vec<usize>,
}

impl Prediction {
    /// The residual of column `c` cut into its segments (for autocorrelations that do not
    /// run across restarts).
    pub fn segments(&self, c: usize) -> Vec<&[f64]> {
        let r = &self.residuals[c];
        let mut ends: Vec<usize> = self.segment_starts.iter().skip(1).copied().collect();
        ends.push(r.len());
        self.segment_starts
            .iter()
            .zip(ends)
            .map(|(&a, b)| &r[a..b])
            .collect()
    }

    /// Root-mean-square residual per column.
    pub fn rms(&self) -> Vec<(String, f64)> {
        self.columns
            .iter()
            .zip(&self.residuals)
            .map(|(c, r)| {
                let ms = r.iter().map(|e| e * e).sum::<f64>() / r.len().max(1) as f64;
                (c.clone(), ms.sqrt())
            })
            .collect()
    }
}

/// The multiple-shooting prediction error of `params` on `record`. `None` when no axis has
/// its position measured, or the record is shorter than one horizon.
pub fn prediction_error(
    record: &Record,
    params: &WristParams,
    solver: SolverSettings,
    s: &Settings,
) -> Option<PredictionError> {
    let p = predict(record, params, solver, s, 0..record.times.len())?;
    Some(PredictionError {
        rms: p.rms(),
        samples: p.samples.len(),
    })
}

/// The chamber pressures an observer estimated for one position-only axis.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservedPressures {
    pub axis: usize,
    /// p1 and p2 at every sample, Pa (NaN within the smoothing's half-width of either end,
    /// where no restart falls).
    pub p1: Vec<f64>,
    pub p2: Vec<f64>,
    /// Their standard deviations where the observer has them (the Kalman filter), else
    /// empty.
    pub sigma: Vec<[f64; 2]>,
}

/// The chamber pressures `s.observer` estimates for every position-only axis of `record`
/// with `params`. `None` when the observer cannot simulate `params`.
pub fn observed_pressures(
    record: &Record,
    params: &WristParams,
    solver: SolverSettings,
    s: &Settings,
) -> Option<Vec<ObservedPressures>> {
    let observed = Observed::new(record, params, s);
    let mut axes: Vec<std::borrow::Cow<Axis>> = observed
        .axes
        .iter()
        .filter(|a| !a.pressures)
        .map(std::borrow::Cow::Borrowed)
        .collect();
    let (h, n) = (s.half_window, record.times.len());
    if axes.is_empty() || n < 2 * h + 2 {
        return Some(Vec::new());
    }
    let skipped = std::array::from_fn(|i| !axes.iter().any(|a| a.index == i));
    let inputs = &observed.inputs;
    let estimates = observer::observe(
        record,
        inputs,
        params,
        solver,
        s,
        &mut axes,
        h,
        n - h,
        skipped,
    )?;
    let padded = |v: &[f64]| -> Vec<f64> {
        let mut out = vec![f64::NAN; h];
        out.extend_from_slice(v);
        out.resize(n, f64::NAN);
        out
    };
    Some(
        axes.iter()
            .zip(estimates)
            .map(|(a, e)| ObservedPressures {
                axis: a.index,
                p1: padded(&e.p1),
                p2: padded(&e.p2),
                sigma: if e.sigma.is_empty() {
                    Vec::new()
                } else {
                    let mut out = vec![[f64::NAN; 2]; h];
                    out.extend_from_slice(&e.sigma);
                    out.resize(n, [f64::NAN; 2]);
                    out
                },
            })
            .collect(),
    )
}

/// The signals of axis `i` for shooting: position and pressures, or position only.
fn axis_signals(record: &Record, i: usize) -> Option<(AxisSignals, bool)> {
    if let Some(signals) = AxisSignals::from_record(record, i) {
        return Some((signals, true));
    }
    let prefix = crate::variables::AXIS_NAMES[i];
    let position = record.column(&format!("{prefix}.position"))?.to_vec();
    let signals = AxisSignals {
        reference: record.inputs.iter().map(|u| u.axes[i].reference).collect(),
        load: record.inputs.iter().map(|u| u.axes[i].load).collect(),
        p1: vec![0.0; position.len()],
        p2: vec![0.0; position.len()],
        position,
    };
    Some((signals, false))
}

/// What multiple shooting needs from a record before any parameter is tried: every
/// measured axis's signals, their local quadratic fits (the restart states) and the valve
/// reconstruction, and the input table. Built once per record: a fit evaluates hundreds of
/// parameter sets on the same record, and this part was a third of each evaluation
/// (smoothing 15 %, valves 9 %). The valve reconstruction depends on the controller, the
/// carrier and the valve delays: a parameter set that changes them (a user who declares a
/// delay uncertain) gets its own reconstruction.
pub struct Observed {
    axes: Vec<Axis>,
    inputs: crate::simulation::InputTable,
}

impl Observed {
    /// The observations of `record` with the valves reconstructed for `params`.
    pub fn new(record: &Record, params: &WristParams, s: &Settings) -> Self {
        let times = &record.times;
        let h = s.half_window;
        let axes = (0..2)
            .filter_map(|i| {
                let (signals, pressures) = axis_signals(record, i)?;
                let mut axis = Axis {
                    index: i,
                    pressures,
                    x: local_quadratic(times, &signals.position, h),
                    p1: local_quadratic(times, &signals.p1, h),
                    p2: local_quadratic(times, &signals.p2, h),
                    lines: Vec::new(),
                    control: None,
                    signals,
                    valves: ValveTrack::default(),
                };
                axis.reconstruct_valves(times, params, s.comparator_grid);
                Some(axis)
            })
            .collect();
        Self {
            axes,
            inputs: record.input_table(),
        }
    }

    /// The measured axes' indices.
    pub fn axes(&self) -> Vec<usize> {
        self.axes.iter().map(|a| a.index).collect()
    }

    /// [`predict`] on these observations; `only`: score the axis of that index alone (the
    /// other is not integrated where the axes are independent, see
    /// [`Simulation::skip_axes`]), on the restart grid of all measured axes.
    pub fn predict(
        &self,
        record: &Record,
        params: &WristParams,
        solver: SolverSettings,
        s: &Settings,
        window: std::ops::Range<usize>,
        only: Option<usize>,
    ) -> Option<Prediction> {
        let horizon = s.horizon_for(self.axes.iter().all(|a| a.pressures));
        let chosen = self
            .axes
            .iter()
            .filter(|a| only.is_none_or(|i| a.index == i));
        // A position-only axis gets its own copy (the observer writes its pressures), and so
        // does one whose valves were reconstructed for another controller.
        let mut axes: Vec<std::borrow::Cow<Axis>> = chosen
            .map(|a| {
                let same_valves = a.control == Some(Control::of(params.axis(a.index)));
                if a.pressures && same_valves {
                    return std::borrow::Cow::Borrowed(a);
                }
                let mut own = a.clone();
                if !same_valves {
                    own.reconstruct_valves(&record.times, params, s.comparator_grid);
                }
                std::borrow::Cow::Owned(own)
            })
            .collect();
        let skipped: [bool; crate::model::wrist::AXES] =
            std::array::from_fn(|i| !axes.iter().any(|a| a.index == i));
        predict_axes(
            record,
            &self.inputs,
            params,
            solver,
            s,
            window,
            horizon,
            &mut axes,
            skipped,
        )
    }
}

impl Axis {
    /// The valve states of this axis reconstructed for the controller, carrier and valve
    /// delays of `params`.
    fn reconstruct_valves(&mut self, times: &[f64], params: &WristParams, grid: f64) {
        let a = params.axis(self.index);
        self.valves = reconstruct(
            times,
            &self.signals.reference,
            &self.signals.position,
            a,
            grid,
        );
        self.control = Some(Control::of(a));
    }
}

/// What the valve reconstruction of an axis depends on: the PI controller, the carrier and
/// the valve delays.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Control([f64; 8]);

impl Control {
    fn of(a: &crate::model::AxisParams) -> Self {
        Self([
            a.kp,
            a.ki,
            a.tau_i,
            a.sensor_gain,
            a.carrier_amplitude,
            a.carrier_frequency,
            a.valve_delay_on,
            a.valve_delay_off,
        ])
    }
}

/// Multiple shooting over the samples `window` of `record`: restarts every `horizon`
/// samples from the measured state and predicts until the next restart. Axes with
/// pressures restart from them; on a position-only axis x and v restart from the smoothed
/// position and the chamber pressures (and every other unmeasured state) run on from the
/// previous prediction, from the rig's initial pressures at the first: the model is the
/// observer of what the rig does not measure. The predictions run from the record's start
/// (on the window's restart grid), only the window's samples are scored. `None` when no
/// axis has its position, the window is shorter than one horizon, or `params` take the
/// state out of the model's domain or make the solver crawl (a trial of a fit far from the
/// rig: [`MAX_EVALUATIONS_PER_SECOND`]). A fit that predicts
/// the same record many times builds its [`Observed`] once.
pub fn predict(
    record: &Record,
    params: &WristParams,
    solver: SolverSettings,
    s: &Settings,
    window: std::ops::Range<usize>,
) -> Option<Prediction> {
    Observed::new(record, params, s).predict(record, params, solver, s, window, None)
}

/// [`predict`] of the measured `axes` (the others, `skipped`, not integrated), restarting
/// every `horizon` samples.
#[allow(clippy::too_many_arguments)]
fn predict_axes(
    record: &Record,
    inputs: &crate::simulation::InputTable,
    params: &WristParams,
    solver: SolverSettings,
    s: &Settings,
    window: std::ops::Range<usize>,
    horizon: usize,
    axes: &mut [std::borrow::Cow<Axis>],
    skipped: [bool; crate::model::wrist::AXES],
) -> Option<Prediction> {
    let times = &record.times;
    let h = s.half_window;
    let first = window.start.max(h);
    let last = window.end.min(times.len().saturating_sub(h));
    if axes.is_empty() || last < first + horizon + 1 {
        return None;
    }
    if axes.iter().any(|a| !a.pressures) {
        observer::observe(record, inputs, params, solver, s, axes, h, last, skipped)?;
    }
    let mut columns = Vec::new();
    for axis in axes.iter() {
        let prefix = crate::variables::AXIS_NAMES[axis.index];
        columns.push(format!("{prefix}.position"));
        if axis.pressures {
            columns.push(format!("{prefix}.p1"));
            columns.push(format!("{prefix}.p2"));
        }
    }
    let mut out = Prediction {
        predicted: vec![Vec::new(); columns.len()],
        residuals: vec![Vec::new(); columns.len()],
        columns,
        samples: Vec::new(),
        segment_starts: Vec::new(),
    };
    let axes: &[std::borrow::Cow<Axis>] = axes;
    let mut carried: Option<Vec<f64>> = None;
    // The predictions run from the record's start, so that the states no rig measures
    // (the supply pressure, the chamber temperatures) reach the window carried over from
    // the data before it, as they would on the rig; only the window's samples are scored.
    // Started at the window instead, the validation window's first predictions ran from
    // Ps: a supply that sags by 0.9 bar on the synthetic regulator record took ~0.1 s of
    // the 1.2 s window to sag again, for the supply candidate alone. The restarts fall
    // where they would with the window alone (one at its first sample).
    let mut start = first - horizon * ((first - h) / horizon);
    while start + horizon < last {
        let t0 = times[start];
        let begin = |offsets: &[f64]| {
            let mut sim = Simulation::new(*params, solver, t0, &inputs.at(t0));
            sim.skip_axes(skipped);
            if let Some(y) = &carried {
                sim.state.y.copy_from_slice(y);
            } else {
                let ts = params.gas.supply_temperature;
                for axis in axes {
                    let o = axis.index * AXIS_STATES;
                    (sim.state.y[o + T1], sim.state.y[o + T2]) = (ts, ts);
                }
            }
            for (axis, &dv) in axes.iter().zip(offsets) {
                restart(&mut sim, axis, start, &inputs.at(t0), dv, None);
            }
            sim
        };
        let offsets = velocity_offsets(
            axes,
            inputs,
            times,
            start,
            s.velocity_correction.min(horizon),
            begin(&vec![0.0; axes.len()]),
            params,
        )?;
        let mut sim = begin(&offsets);
        let mut scored = false;
        for (k, &t) in times
            .iter()
            .enumerate()
            .take(start + horizon + 1)
            .skip(start + 1)
        {
            sim.advance_to(t, inputs).ok()?;
            within_budget(&sim, t - t0)?;
            if k < first {
                continue;
            }
            if !scored {
                out.segment_starts.push(out.samples.len());
                scored = true;
            }
            let o = sim.outputs(&inputs.at(t));
            out.samples.push(k);
            let mut c = 0;
            for axis in axes {
                let a = o.axes[axis.index];
                let mut push = |predicted: f64, measured: f64| {
                    out.predicted[c].push(predicted);
                    out.residuals[c].push(predicted - measured);
                    c += 1;
                };
                push(a.sensor_position, axis.signals.position[k]);
                if axis.pressures {
                    push(a.p1, axis.signals.p1[k]);
                    push(a.p2, axis.signals.p2[k]);
                }
            }
        }
        carried = Some(sim.state.y.to_vec());
        start += horizon;
    }
    Some(out)
}

/// The correction of each axis's restart velocity: the smoothed derivative of 2 um noise
/// over 5 samples of 3 ms is off by about 0.2 mm/s, which over a 90 ms prediction is a
/// position error of 10-20 um, ten times the sensor noise and the same for every model
/// (the floor of the baseline's and every candidate's prediction error, under which an
/// effect that moves the position by a few um cannot show). The model's own prediction
/// over the first `samples` samples after the restart, `sim`, is the state estimate: one
/// Gauss-Newton step on the restart velocity with the sensitivity of a mass under viscous
/// damping, `dx/dv0 = tau (1 - exp(-(t - t0) / tau))`, `tau = M / B` (eq. 9 without the
/// pressures' and friction's feedback; an observer that uses those samples, as the
/// smoothing uses its window). Left uncorrected, the calibration prefers a damping at its
/// upper bound, which shortens how long a wrong restart velocity shows (errors in the
/// variables). Zero where `samples` is 0 or the piston is stuck at the restart. On a
/// position-only axis the restart pressures are the observer's own; the correction lowered
/// the validation error of every position-only record tried (null record 13.2 -> 12.2 um,
/// tests/identify/identify_wrist_data.rs survey).
fn velocity_offsets(
    axes: &[std::borrow::Cow<Axis>],
    inputs: &crate::simulation::InputTable,
    times: &[f64],
    start: usize,
    samples: usize,
    mut sim: Simulation,
    params: &WristParams,
) -> Option<Vec<f64>> {
    let mut sums = vec![(0.0, 0.0); axes.len()];
    if samples == 0 {
        return Some(vec![0.0; axes.len()]);
    }
    let sliding: Vec<bool> = axes
        .iter()
        .map(|a| sim.state.discrete[a.index].mode == Mode::Slip)
        .collect();
    let t0 = times[start];
    for (k, &t) in times
        .iter()
        .enumerate()
        .take(start + samples + 1)
        .skip(start + 1)
    {
        sim.advance_to(t, inputs).ok()?;
        within_budget(&sim, t - t0)?;
        let o = sim.outputs(&inputs.at(t));
        for (axis, sum) in axes.iter().zip(sums.iter_mut()) {
            let a = params.axis(axis.index);
            let tau = a.mass / a.viscous_friction.max(f64::MIN_POSITIVE);
            let g = tau * (1.0 - (-(t - t0) / tau).exp());
            // The reading's error as a position error (the sensor's scale).
            let r =
                (o.axes[axis.index].sensor_position - axis.signals.position[k]) / a.sensor_scale;
            sum.0 += r * g;
            sum.1 += g * g;
        }
    }
    let offsets = sums.iter().zip(sliding).map(|(&(rt, tt), slip)| {
        if slip && tt > 0.0 {
            (-rt / tt).clamp(-MAX_VELOCITY_CORRECTION, MAX_VELOCITY_CORRECTION)
        } else {
            0.0
        }
    });
    Some(offsets.collect())
}

/// Puts the measured state of `axis` at sample `k` into the simulation, its velocity
/// corrected by `dv` (see [`velocity_offsets`]), or with the piston's position and
/// velocity `estimated` (the state estimator's, `observer.rs`).
fn restart(
    sim: &mut Simulation,
    axis: &Axis,
    k: usize,
    inputs: &crate::model::Inputs,
    dv: f64,
    estimated: Option<(f64, f64)>,
) {
    let model = &sim.wrist.axes[axis.index];
    let half_stroke = model.piston.half_stroke;
    let snapshot = axis.valves.snapshots[k];
    let o = axis.index * AXIS_STATES;
    let y = &mut sim.state.y;
    // The rig records the sensor's reading, `scale x_s + offset` of the sensed position.
    let reading = model.reading;
    let measured = axis.x[k];
    let measured = super::smoothing::Local {
        value: reading.position(measured.value),
        rate: measured.rate / reading.scale,
        curvature: measured.curvature / reading.scale,
    };
    let tau = model.effects.sensor_time_constant;
    let (x, v) = estimated.unwrap_or_else(|| {
        let (x, v) = piston_of_sensor(&model.effects, measured);
        (x, v + dv)
    });
    let x = x.clamp(-half_stroke, half_stroke);
    y[o + X] = x;
    y[o + V] = v;
    let (p1, p2) = (axis.p1[k].value, axis.p2[k].value);
    if p1 > 0.0 && p2 > 0.0 {
        // No rig measures a line's pressures. On a position-only axis they are the
        // observer's own; with the pressures measured, the previous prediction's (carried
        // into `y`) moved by the correction its chamber gets (at the record's start the
        // model's initial state, where line and chamber are at one pressure: the measured
        // chamber's then). Restarted at the chamber pressure, an equilibrium a line is out
        // of while a valve is open, a line lost or gained its volume times the difference
        // at every restart, an error the chamber kept to the next one: on a position-only
        // 4-segment-line record that cost the tube_dynamics candidate more than the line
        // gained, and with the pressures the lumped line gained 11-12 % where a spool lag
        // and a supply restriction gained 40-50 % (survey records 3-016, 3-176; restarted
        // this way the line gains 70-81 % and is named).
        let shift = [p1 - y[o + P1], p2 - y[o + P2]];
        let carried = [y[o + LINE1] + shift[0], y[o + LINE2] + shift[1]];
        let [l1, l2] = axis
            .lines
            .get(k)
            .copied()
            .filter(|l| l.iter().all(|v| v.is_finite()))
            .unwrap_or(if model.effects.line.is_some() {
                carried
            } else {
                [p1, p2]
            });
        (y[o + P1], y[o + P2]) = (p1, p2);
        (y[o + LINE1], y[o + LINE2]) = (l1, l2);
    }
    y[o + INTEGRAL] = snapshot.integral;
    y[o + SENSOR] = measured.value.clamp(-half_stroke, half_stroke);
    y[o + SENSOR_FILTER] = (measured.value + tau * measured.rate).clamp(-half_stroke, half_stroke);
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

/// The piston's position and velocity under the sensor whose reading, in position units,
/// is `sensed` (value and derivatives): the sensed ones without a sensor lag. Under a
/// first-order lag the piston runs ahead of the sensor, x = x_s + tau dx_s/dt (and v
/// likewise); under the second-order form x_f = x_s + tau dx_s/dt and
/// x = x_s + (tau + tau_f) dx_s/dt + tau tau_f d2x_s/dt2.
fn piston_of_sensor(
    effects: &crate::model::effects::AxisEffects,
    sensed: super::smoothing::Local,
) -> (f64, f64) {
    let tau = effects.sensor_time_constant;
    let filter = effects.sensor_filter_time_constant;
    (
        sensed.value + (tau + filter) * sensed.rate + tau * filter * sensed.curvature,
        sensed.rate + (tau + filter) * sensed.curvature,
    )
}
