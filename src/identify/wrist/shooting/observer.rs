//! The unmeasured chamber pressures of a position-only axis, estimated at every sample for
//! the restarts of multiple shooting: by the motion-driven reconstruction (the model's
//! pressures driven by the measured motion, no feedback) or by the extended Kalman filter
//! of [`crate::identify::wrist::kalman`] (the position's innovations corrected into the
//! pressures through the force balance).

use super::{restart, within_budget, Axis, Settings};
use crate::identify::wrist::kalman::{self, Estimate};
use crate::identify::wrist::noise;
use crate::io::data::Record;
use crate::model::axis::{AXIS_STATES, LINE1, LINE2, P1, P2, V, X};
use crate::model::piston::Mode;
use crate::model::WristParams;
use crate::simulation::{InputSignal, InputTable, Simulation};
use crate::solver::SolverSettings;
use nalgebra::Matrix4;
use std::borrow::Cow;

/// How the pressures of a position-only axis are estimated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Observer {
    /// The model's pressures driven by the measured motion (`Run::reconstruct`).
    Motion,
    /// The extended Kalman filter on x, v, p1, p2 (`Run::filter`).
    Kalman,
}

/// The estimates of the pressures (and the lines') of the position-only `axes` at the
/// samples `from..to`, by `s.observer`, written into the axes (and returned, per axis).
#[allow(clippy::too_many_arguments)]
pub(super) fn observe(
    record: &Record,
    inputs: &InputTable,
    params: &WristParams,
    solver: SolverSettings,
    s: &Settings,
    axes: &mut [Cow<Axis>],
    from: usize,
    to: usize,
    skipped: [bool; crate::model::wrist::AXES],
) -> Option<Estimates> {
    let run = Run {
        record,
        inputs,
        params,
        solver,
        from,
        to,
        skipped,
    };
    let estimates = match s.observer {
        Observer::Motion => run.reconstruct(axes)?,
        Observer::Kalman => run.filter(axes)?,
    };
    for (axis, e) in axes.iter_mut().zip(&estimates) {
        if axis.pressures {
            continue;
        }
        let axis = axis.to_mut();
        axis.lines = vec![[f64::NAN; 2]; record.times.len()];
        for (j, k) in (from..to).enumerate() {
            axis.p1[k].value = e.p1[j];
            axis.p2[k].value = e.p2[j];
            axis.lines[k] = e.lines[j];
        }
    }
    Some(estimates)
}

/// What an observer estimates of one axis at every sample of its run.
#[derive(Debug, Clone, Default)]
pub(super) struct AxisEstimates {
    pub p1: Vec<f64>,
    pub p2: Vec<f64>,
    /// The line pressures (`tube_dynamics`).
    pub lines: Vec<[f64; 2]>,
    /// The standard deviations of p1 and p2 (the Kalman filter's; empty otherwise).
    pub sigma: Vec<[f64; 2]>,
}

type Estimates = Vec<AxisEstimates>;

/// What an observer runs over.
struct Run<'a> {
    record: &'a Record,
    inputs: &'a InputTable,
    params: &'a WristParams,
    solver: SolverSettings,
    from: usize,
    to: usize,
    skipped: [bool; crate::model::wrist::AXES],
}

impl Run<'_> {
    fn simulation(&self) -> Simulation {
        let t0 = self.record.times[self.from];
        let mut sim = Simulation::new(*self.params, self.solver, t0, &self.inputs.at(t0));
        sim.skip_axes(self.skipped);
        sim
    }

    /// The motion-driven reconstruction: the model run over the record from its start with
    /// x, v (and the sensor, the PI integral and the valves) reset to the measured ones at
    /// every sample, its chamber pressures left free: they follow the valve flows and the
    /// volume changes of the measured motion (eq. 7 driven by measurement, a stable system
    /// that forgets its start within a few chamber time constants).
    fn reconstruct(&self, axes: &mut [Cow<Axis>]) -> Option<Estimates> {
        let times = &self.record.times;
        let t0 = times[self.from];
        let mut sim = self.simulation();
        let mut estimates: Estimates = vec![Default::default(); axes.len()];
        for (k, &t) in times.iter().enumerate().take(self.to).skip(self.from) {
            let at = self.inputs.at(t);
            if k > self.from {
                sim.advance_to(t, self.inputs).ok()?;
                within_budget(&sim, t - t0)?;
            }
            for (axis, e) in axes.iter().zip(estimates.iter_mut()) {
                if !axis.pressures {
                    push_chambers(e, &sim, axis.index);
                    restart(&mut sim, axis, k, &at, 0.0, None);
                }
            }
        }
        Some(estimates)
    }

    /// The extended Kalman filter of every position-only axis ([`kalman`]): at every
    /// sample the simulation restarted from the estimate (the sensor, the PI integral and
    /// the valves from the measurement, as the reconstruction has them), advanced to the
    /// next sample for the mean, and once per component of the estimate from a perturbed
    /// start for the Jacobian; the measured position then corrects the estimate. The axes
    /// are filtered apart (a shared supply's coupling left out of the covariance).
    fn filter(&self, axes: &mut [Cow<Axis>]) -> Option<Estimates> {
        let times = &self.record.times;
        let t0 = times[self.from];
        let mut sim = self.simulation();
        let mut estimates: Estimates = vec![Default::default(); axes.len()];
        let mut filters: Vec<Option<Estimate>> = axes
            .iter()
            .map(|a| (!a.pressures).then(|| first_estimate(&sim, a, self.from)))
            .collect();
        let variances: Vec<f64> = axes
            .iter()
            .map(|a| {
                let scale = sim.wrist.axes[a.index].reading.scale;
                (noise::level(&a.signals.position) / scale).powi(2)
            })
            .collect();
        for (k, &t) in times.iter().enumerate().take(self.to).skip(self.from) {
            let at = self.inputs.at(t);
            if k > self.from {
                let dt = t - times[k - 1];
                let start = sim.clone();
                sim.advance_to(t, self.inputs).ok()?;
                within_budget(&sim, t - t0)?;
                let jacobians = self.jacobians(&start, &sim, axes, &filters, t)?;
                for (j, axis) in axes.iter().enumerate() {
                    let Some(e) = filters[j].as_mut() else {
                        continue;
                    };
                    e.predict(state_of(&sim, axis.index), &jacobians[j], dt);
                    e.update(measured_piston(&sim, axis, k), variances[j]);
                }
            }
            for (j, axis) in axes.iter_mut().enumerate() {
                let Some(e) = filters[j] else {
                    continue;
                };
                let (o, m) = (axis.index * AXIS_STATES, e.mean);
                (sim.state.y[o + P1], sim.state.y[o + P2]) = (m[kalman::P1], m[kalman::P2]);
                push_chambers(&mut estimates[j], &sim, axis.index);
                estimates[j]
                    .sigma
                    .push([e.sigma(kalman::P1), e.sigma(kalman::P2)]);
                let own = axis.to_mut();
                (own.p1[k].value, own.p2[k].value) = (m[kalman::P1], m[kalman::P2]);
                restart(
                    &mut sim,
                    own,
                    k,
                    &at,
                    0.0,
                    Some((m[kalman::X], m[kalman::V])),
                );
            }
        }
        Some(estimates)
    }

    /// The Jacobian of one sample's simulation, `start` to `end` at `t`, with respect to
    /// the filtered state of every filtered axis, by forward differences: each component
    /// perturbed on every filtered axis at once (the axes' states do not enter each
    /// other's equations but through a shared supply, left out).
    fn jacobians(
        &self,
        start: &Simulation,
        end: &Simulation,
        axes: &[Cow<Axis>],
        filters: &[Option<Estimate>],
        t: f64,
    ) -> Option<Vec<Matrix4<f64>>> {
        let mut out = vec![Matrix4::zeros(); axes.len()];
        for (c, &step) in PERTURBATION.iter().enumerate() {
            let mut s = start.clone();
            for (axis, f) in axes.iter().zip(filters) {
                let stuck = start.state.discrete[axis.index].mode == Mode::Stick;
                if f.is_some() && !(stuck && c == kalman::V) {
                    s.state.y[axis.index * AXIS_STATES + STATE[c]] += step;
                }
            }
            s.advance_to(t, self.inputs).ok()?;
            for ((axis, f), jac) in axes.iter().zip(filters).zip(out.iter_mut()) {
                let stuck = start.state.discrete[axis.index].mode == Mode::Stick;
                if f.is_none() || (stuck && c == kalman::V) {
                    continue;
                }
                let (a, b) = (state_of(&s, axis.index), state_of(end, axis.index));
                for r in 0..4 {
                    jac[(r, c)] = (a[r] - b[r]) / step;
                }
            }
        }
        Some(out)
    }
}

/// The model's states behind the filter's `z` (x, v, p1, p2).
const STATE: [usize; 4] = [X, V, P1, P2];

/// The forward-difference steps of `z`: large enough against the event solver's
/// tolerance (a relative 1e-6 of 5 bar is 0.5 Pa), small against the noise the filter
/// works in (2 um, some mm/s, some kPa).
const PERTURBATION: [f64; 4] = [1e-6, 1e-5, 100.0, 100.0];

fn state_of(sim: &Simulation, axis: usize) -> [f64; 4] {
    let o = axis * AXIS_STATES;
    STATE.map(|i| sim.state.y[o + i])
}

/// The first estimate of a position-only axis at sample `k`: the measured position and
/// velocity, the pressures the simulation starts from (the rig's initial pressures).
fn first_estimate(sim: &Simulation, axis: &Axis, k: usize) -> Estimate {
    let model = &sim.wrist.axes[axis.index];
    let o = axis.index * AXIS_STATES;
    let rate = axis.x[k].rate / model.reading.scale;
    Estimate::initial([
        measured_piston(sim, axis, k),
        rate,
        sim.state.y[o + P1],
        sim.state.y[o + P2],
    ])
}

/// The piston position the reading at sample `k` implies: the raw reading in position
/// units, ahead of it by a sensor lag's share (the smoothed derivatives').
fn measured_piston(sim: &Simulation, axis: &Axis, k: usize) -> f64 {
    let model = &sim.wrist.axes[axis.index];
    let reading = model.reading;
    let smooth = axis.x[k];
    let sensed = crate::identify::wrist::smoothing::Local {
        value: reading.position(axis.signals.position[k]),
        rate: smooth.rate / reading.scale,
        curvature: smooth.curvature / reading.scale,
    };
    super::piston_of_sensor(&model.effects, sensed).0
}

fn push_chambers(e: &mut AxisEstimates, sim: &Simulation, axis: usize) {
    let o = axis * AXIS_STATES;
    let y = &sim.state.y;
    e.p1.push(y[o + P1]);
    e.p2.push(y[o + P2]);
    e.lines.push([y[o + LINE1], y[o + LINE2]]);
}
