//! Runs the model: inputs -> model -> solver -> outputs. Knows nothing of files or FMI.

use crate::model::axis::{AxisInput, INTEGRAL, P1, P2, V, X};
use crate::model::wrist::{AXES, STATES};
use crate::model::{Inputs, Wrist, WristParams, WristState};
use crate::solver::event::EventIntegrator;
use crate::solver::{rk4, OutOfDomain, SolverKind, SolverSettings};

/// Everything that configures a run: the model's parameters and the solver's settings.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Configuration {
    pub params: WristParams,
    pub solver: SolverSettings,
}

pub use crate::solver::InputSignal;

/// Inputs given at sample times, linearly interpolated between them and held constant
/// before the first and after the last sample. Two rows at the same time are a step: the
/// first holds up to that instant, the second from it on (as fmpy reads input tables).
#[derive(Debug, Clone, PartialEq)]
pub struct InputTable {
    times: Vec<f64>,
    values: Vec<Inputs>,
    /// The sample times where the interpolated signal has a kink (its slope changes): the
    /// only instants the event solver has to stop at. Constant stretches and straight
    /// ramps through several samples cost no event.
    kinks: Vec<f64>,
    /// The sample interval when the samples are evenly spaced (a logger's fixed rate, to
    /// 1e-9 of it): the row of a time is then computed, not searched for. An identification
    /// asks for the inputs at every solver step, and the search was a sixth of its time.
    /// Kept as its reciprocal: a product where a quotient was (the step's stages ask for
    /// the inputs seven times).
    inverse_step: Option<f64>,
}

impl InputTable {
    /// `times` non-decreasing (a repeated time is a step), one `Inputs` per time, at least
    /// one row.
    pub fn new(times: Vec<f64>, values: Vec<Inputs>) -> Self {
        assert_eq!(times.len(), values.len(), "one input row per time");
        assert!(!times.is_empty(), "an input table needs a row");
        let kinks = kinks(&times, &values);
        let inverse_step = uniform_step(&times).map(|h| 1.0 / h);
        Self {
            times,
            values,
            kinks,
            inverse_step,
        }
    }

    /// The number of samples at or before `t`.
    fn rows_up_to(&self, t: f64) -> usize {
        let n = self.times.len();
        if let Some(inverse) = self.inverse_step {
            let guess = (t - self.times[0]) * inverse;
            // (NaN fails both comparisons.)
            if guess >= 0.0 && guess < (n - 1) as f64 {
                // Rounding can put the guess one row off either way; the rows around it
                // decide. (Truncation is the floor of a non-negative number.)
                let mut i = guess as usize + 1;
                while i > 0 && self.times[i - 1] > t {
                    i -= 1;
                }
                while i < n && self.times[i] <= t {
                    i += 1;
                }
                return i;
            }
        }
        self.times.partition_point(|&ti| ti <= t)
    }

    pub fn times(&self) -> &[f64] {
        &self.times
    }
}

impl InputSignal for InputTable {
    fn at(&self, t: f64) -> Inputs {
        let i = self.rows_up_to(t);
        if i == 0 {
            return self.values[0];
        }
        if i == self.times.len() {
            return self.values[i - 1];
        }
        let (t0, t1) = (self.times[i - 1], self.times[i]);
        let w = (t - t0) / (t1 - t0);
        let (a, b) = (&self.values[i - 1], &self.values[i]);
        Inputs {
            axes: std::array::from_fn(|k| AxisInput {
                reference: a.axes[k].reference + w * (b.axes[k].reference - a.axes[k].reference),
                load: a.axes[k].load + w * (b.axes[k].load - a.axes[k].load),
            }),
        }
    }

    fn next_change_after(&self, t: f64) -> Option<f64> {
        let i = self.kinks.partition_point(|&ti| ti <= t);
        self.kinks.get(i).copied()
    }
}

/// The common interval of evenly spaced `times` (each within 1e-9 of it), if they are.
fn uniform_step(times: &[f64]) -> Option<f64> {
    let n = times.len();
    if n < 2 {
        return None;
    }
    let step = (times[n - 1] - times[0]) / (n - 1) as f64;
    let even = times
        .windows(2)
        .all(|w| ((w[1] - w[0]) - step).abs() <= 1e-9 * step);
    (step > 0.0 && even).then_some(step)
}

/// Sample times where the slope of the piecewise-linear signal changes (held constant
/// before the first and after the last sample, so those two are kinks unless the signal
/// is flat next to them).
fn kinks(times: &[f64], values: &[Inputs]) -> Vec<f64> {
    let step = |i: usize| i > 0 && i < times.len() && times[i] == times[i - 1];
    let slope = |i: usize| -> [f64; 4] {
        if i == 0 || i >= times.len() || step(i) {
            return [0.0; 4];
        }
        let dt = times[i] - times[i - 1];
        let (a, b) = (&values[i - 1].axes, &values[i].axes);
        [
            (b[0].reference - a[0].reference) / dt,
            (b[0].load - a[0].load) / dt,
            (b[1].reference - a[1].reference) / dt,
            (b[1].load - a[1].load) / dt,
        ]
    };
    let mut kinks: Vec<f64> = (0..times.len())
        .filter(|&i| step(i) || slope(i) != slope(i + 1))
        .map(|i| times[i])
        .collect();
    kinks.dedup();
    kinks
}

/// Outputs of one axis at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisOutputs {
    pub position: f64,
    pub velocity: f64,
    pub p1: f64,
    pub p2: f64,
    /// Control input u, V.
    pub control: f64,
    /// PI integral state, V s.
    pub integral: f64,
    /// Spool states, 1 = open to supply, 0 = open to atmosphere.
    pub valve1: f64,
    pub valve2: f64,
    /// Friction force on the piston, N.
    pub friction: f64,
    /// What the gap sensor reads, m: the position, or its lagging reading under
    /// `sensor_lag`.
    pub sensor_position: f64,
    /// Pressure at the valves' supply ports, Pa: Ps, or the supply volume's under
    /// `supply_dynamics` (the same for both axes).
    pub p_supply: f64,
}

/// Outputs of the wrist at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outputs {
    pub axes: [AxisOutputs; AXES],
}

/// A simulation in progress: the model, its state and the solver.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub wrist: Wrist,
    pub state: WristState,
    pub time: f64,
    pub solver: SolverSettings,
    rhs_evaluations: u64,
    /// The event solver's integration between calls (unused by RK4).
    event: EventIntegrator,
}

impl Simulation {
    /// A simulation at `t0` in the default initial state for the inputs at `t0`.
    pub fn new(params: WristParams, solver: SolverSettings, t0: f64, inputs: &Inputs) -> Self {
        let wrist = Wrist::new(params);
        let state = wrist.initial_state(t0, inputs);
        Self {
            wrist,
            state,
            time: t0,
            solver,
            rhs_evaluations: 0,
            event: EventIntegrator::new(),
        }
    }

    /// Right-hand-side evaluations so far (RK4: four per step; event solver: six per step
    /// attempt plus one per event).
    pub fn rhs_evaluations(&self) -> u64 {
        self.rhs_evaluations
    }

    /// Leaves the axes marked `true` out of the event solver's integration, their states
    /// held, where the axes are independent (no `supply_dynamics`; coupled they are
    /// integrated together all the same). For a caller that reads one axis only, such as
    /// an identification fitting one axis's parameters: half the work on two axes.
    pub fn skip_axes(&mut self, skipped: [bool; AXES]) {
        self.event.skip_axes(skipped);
    }

    /// The event solver's integrator (event and Zeno-guard counts).
    pub fn event_integrator(&self) -> &EventIntegrator {
        &self.event
    }

    /// Puts the simulation back where a snapshot of it was: time, model state and the event
    /// solver's integration in progress, so it continues bit for bit.
    pub fn restore(&mut self, time: f64, state: WristState, event: EventIntegrator) {
        self.time = time;
        self.state = state;
        self.event = event;
    }

    /// Advances to `t_end` with the solver of `self.solver.kind`. When the state leaves the
    /// model's domain, time and state stay where they were.
    pub fn advance_to(&mut self, t_end: f64, inputs: &impl InputSignal) -> Result<(), OutOfDomain> {
        match self.solver.kind {
            SolverKind::Rk4 => self.advance_rk4(t_end, inputs),
            SolverKind::Event => self.advance_event(t_end, inputs),
        }
    }

    /// The event solver: `t_end` is an output point of one continuous integration.
    fn advance_event(&mut self, t_end: f64, inputs: &impl InputSignal) -> Result<(), OutOfDomain> {
        if t_end <= self.time {
            return Ok(());
        }
        let before = self.event.evaluations();
        let tolerance = self.solver.tolerance;
        let advanced = self.event.advance(
            &self.wrist,
            tolerance,
            self.time,
            &mut self.state,
            inputs,
            t_end,
        );
        self.rhs_evaluations += self.event.evaluations() - before;
        advanced?;
        self.time = t_end;
        Ok(())
    }

    /// Advances to `t_end` with the paper's RK4: equal steps no longer than `step_size`
    /// ending exactly at `t_end`; discrete updates at every grid point. A fixed step has no
    /// error estimate to see the domain left: a state no longer finite at the end is.
    fn advance_rk4(&mut self, t_end: f64, inputs: &impl InputSignal) -> Result<(), OutOfDomain> {
        let span = t_end - self.time;
        if span <= 0.0 {
            return Ok(());
        }
        let before = self.state;
        let n = rk4::steps_for(span, self.solver.step_size);
        let h = span / n as f64;
        let t0 = self.time;
        let wrist = &self.wrist;
        for k in 0..n {
            let t = t0 + k as f64 * h;
            let at_t = inputs.at(t);
            wrist.update_discrete(t, &mut self.state, &at_t);
            let discrete = self.state.discrete;
            let y_before = self.state.y;
            let mut f = |ts: f64, y: &[f64; STATES], dy: &mut [f64; STATES]| {
                wrist.derivatives(y, &discrete, &inputs.at(ts), dy);
            };
            rk4::step(&mut f, t, &mut self.state.y, h);
            let t_next = if k + 1 == n { t_end } else { t + h };
            wrist.settle_after_step(&y_before, &mut self.state, &inputs.at(t_next));
        }
        self.rhs_evaluations += 4 * n as u64;
        if !self.state.y.iter().all(|v| v.is_finite()) {
            let error = OutOfDomain {
                time: self.time,
                step: h,
                state: before.y.to_vec(),
            };
            self.state = before;
            return Err(error);
        }
        self.time = t_end;
        Ok(())
    }

    /// The outputs at the current time for the inputs at that time.
    pub fn outputs(&self, inputs: &Inputs) -> Outputs {
        let signals = self.wrist.signals(&self.state, inputs);
        Outputs {
            axes: std::array::from_fn(|i| {
                let y = self.state.axis(i);
                let d = &self.state.discrete[i];
                AxisOutputs {
                    position: y[X],
                    velocity: y[V],
                    p1: y[P1],
                    p2: y[P2],
                    control: signals[i].control,
                    integral: y[INTEGRAL],
                    valve1: f64::from(u8::from(d.valve1.open)),
                    valve2: f64::from(u8::from(d.valve2.open)),
                    friction: signals[i].friction,
                    sensor_position: self.wrist.axes[i].sensed_position(y),
                    p_supply: self.wrist.supply_pressure_of(&self.state.y),
                }
            }),
        }
    }
}

/// Inputs and outputs sampled at uniform times.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    pub times: Vec<f64>,
    /// The inputs applied at each time (part of the record: a simulated run can be read
    /// back as data).
    pub inputs: Vec<Inputs>,
    pub outputs: Vec<Outputs>,
}

impl Trajectory {
    /// One signal of one axis over time.
    pub fn signal(&self, axis: usize, pick: impl Fn(&AxisOutputs) -> f64) -> Vec<f64> {
        self.outputs.iter().map(|o| pick(&o.axes[axis])).collect()
    }
}

/// Simulates from t = 0 to `duration`, recording the outputs every `interval` (and at 0).
pub fn simulate(
    params: WristParams,
    solver: SolverSettings,
    inputs: &impl InputSignal,
    duration: f64,
    interval: f64,
) -> Result<Trajectory, OutOfDomain> {
    simulate_with_progress(params, solver, inputs, duration, interval, |_| true)
        .map(|run| run.expect("never stopped"))
}

/// Like [`simulate`], calling `progress` with the simulated time after every output sample;
/// when it returns `false` the run stops and `Ok(None)` is returned (nothing of it is kept).
pub fn simulate_with_progress(
    params: WristParams,
    solver: SolverSettings,
    inputs: &impl InputSignal,
    duration: f64,
    interval: f64,
    mut progress: impl FnMut(f64) -> bool,
) -> Result<Option<Trajectory>, OutOfDomain> {
    let mut sim = Simulation::new(params, solver, 0.0, &inputs.at(0.0));
    let samples = rk4::steps_for(duration, interval);
    let mut trajectory = Trajectory {
        times: Vec::with_capacity(samples + 1),
        inputs: Vec::with_capacity(samples + 1),
        outputs: Vec::with_capacity(samples + 1),
    };
    let record = |trajectory: &mut Trajectory, sim: &Simulation, t: f64| {
        let at = inputs.at(t);
        trajectory.times.push(t);
        trajectory.inputs.push(at);
        trajectory.outputs.push(sim.outputs(&at));
    };
    record(&mut trajectory, &sim, 0.0);
    for k in 1..=samples {
        let t = duration * k as f64 / samples as f64;
        sim.advance_to(t, inputs)?;
        record(&mut trajectory, &sim, t);
        if !progress(t) {
            return Ok(None);
        }
    }
    Ok(Some(trajectory))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inputs(r: f64) -> Inputs {
        let mut i = Inputs::default();
        i.axes[0].reference = r;
        i
    }

    /// The computed row of an evenly sampled table is the searched one: interpolation at
    /// and between samples, before the first and after the last, equals the definition.
    #[test]
    fn evenly_spaced_samples_interpolate_as_searched_ones() {
        let times: Vec<f64> = (0..400).map(|k| 0.1 + k as f64 * 0.003).collect();
        let values: Vec<Inputs> = (0..400).map(|k| inputs((k as f64 * 0.7).sin())).collect();
        let table = InputTable::new(times.clone(), values.clone());
        assert!(table.inverse_step.is_some());
        for k in 0..4000 {
            let t = 0.05 + k as f64 * 0.000_31;
            let i = times.partition_point(|&ti| ti <= t);
            assert_eq!(table.rows_up_to(t), i, "t = {t}");
        }
        for (k, &t) in times.iter().enumerate() {
            assert_eq!(table.at(t), values[k], "at sample {k}");
        }
        // Uneven samples are searched.
        let mut uneven = times;
        uneven[7] += 0.001;
        assert!(InputTable::new(uneven, values).inverse_step.is_none());
    }
}
