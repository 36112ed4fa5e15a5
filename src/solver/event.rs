//! The event-accurate integrator: Dormand-Prince 5(4) between events, stepping exactly to
//! each of them.
//!
//! Events of the wrist (the model defines them; this loop only finds them):
//! - time events: the spool movements already scheduled (`Wrist::next_valve_transition`,
//!   tau_on / tau_off after a command change) and the sample times of a piecewise-linear
//!   input (`InputSignal::next_change_after`): a step is shortened to end on them exactly;
//! - state events: the zero crossings of `Wrist::event_indicators` (PWM comparator
//!   u - E(t), velocity through zero while sliding, breakaway while stuck, end stops),
//!   located on the step's dense output. The indicators are sampled at two points of the
//!   step and at every kink of the carrier E(t) inside it (E is linear between kinks), then
//!   the earliest crossing is bracketed and refined by the Illinois method to
//!   [`ROOT_TOLERANCE`].
//!
//! Over a step the discrete state and the friction branch (`SlipHold`: the sign of v and
//! whether |v| is on the Fig. 4 plateau) are held, so the right-hand side is smooth inside
//! the step; leaving a branch is an event like the others.
//!
//! At an event the state is interpolated to the crossing, the model applies its discrete
//! updates (`Wrist::apply_events`) and the integrator restarts there with the step size the
//! controller proposed (no reset). The event time is the right end of the final bracket,
//! where the indicator has already changed sign, so after the update every indicator is
//! non-negative again and the same root is not found twice at the restart point. An event that
//! leaves the right-hand side as it was (`Wrist::same_dynamics`: a comparator crossing,
//! which only schedules spool movements tau later) does not end the step: it is applied
//! where it lies and the search goes on to the end of the step.
//!
//! Event prediction: before a step, the indicators whose events change the right-hand side
//! are linearised along the current derivative; a step that would cross one ends
//! [`PREDICTION_MARGIN`] past the predicted crossing. Such a step would be cut at the event
//! anyway, and across it the held branch is continued, which inflates its error estimate:
//! without the prediction a third of the steps were rejected near these events.
//!
//! Zeno guard: should more than [`ZENO_EVENTS`] events fall within [`ZENO_WINDOW`] of
//! simulated time (an indicator chattering about zero), the next step is taken without
//! state-event detection (time events stay exact), so the integration cannot stall;
//! such steps are counted by `zeno_steps`. Nothing in the paper's configurations
//! triggers it.
//!
//! Communication points (`Simulation::advance_to(t_end)`) are output points of one
//! continuous integration: the integrator may have stepped past `t_end`, and the state at
//! `t_end` is read from the dense output of the step that covers it. It restarts from the
//! caller's state only when that state or the inputs at that time differ from what it
//! reported last (an input change at a communication point is an event).

use super::dopri::{self, Controller, Dense};
use crate::model::axis::{AxisDiscrete, SlipHold};
use crate::model::wrist::{ContinuousState, AXES, INDICATORS, STATES};
use crate::model::{Inputs, Wrist, WristState};
use crate::simulation::InputSignal;

/// Longest step, s: a safety net for the indicator sampling (two samples per step plus
/// the carrier kinks), far above the steps the tolerances give.
pub const MAX_STEP: f64 = 5e-3;
/// A step this short is accepted whatever its error, so a discontinuity the model does not
/// declare as an event cannot stall the integration.
pub const MIN_STEP: f64 = 1e-12;
/// Width of the final bracket of an event time, s.
pub const ROOT_TOLERANCE: f64 = 1e-12;
/// First step of a fresh integrator, s (the controller adapts it within a few steps).
const FIRST_STEP: f64 = 1e-5;
/// Interior samples of the indicators per step (besides the carrier kinks).
const SAMPLES: usize = 2;
/// Event prediction: a step ends this factor past the predicted crossing...
const PREDICTION_MARGIN: f64 = 1.2;
/// ...but is never shortened below this fraction of the controller's step...
const MIN_PREDICTED: f64 = 0.05;
/// ...and the indicators' rates are probed this fraction of the step ahead.
const PROBE: f64 = 1e-3;
/// Zeno guard: this many events within `ZENO_WINDOW` seconds...
pub const ZENO_EVENTS: u32 = 100;
pub const ZENO_WINDOW: f64 = 1e-6;

/// The last step: its dense output (valid up to where the step ended, an event may have
/// cut it short), the discrete state held at its start and, per axis, a discrete change
/// inside it that left the right-hand side alone (a comparator crossing: the step goes on
/// through it; a second one on the same axis ends the step like any other event).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
struct Segment {
    dense: Dense<STATES>,
    discrete: [AxisDiscrete; AXES],
    switches: [Option<(f64, AxisDiscrete)>; AXES],
}

/// What the integrator last handed to its caller, to recognise a continuation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
struct Report {
    time: f64,
    state: WristState,
    inputs: Inputs,
}

/// State of the event-accurate integration between calls: plain data (an FMU state
/// snapshot copies it).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EventIntegrator {
    rtol: f64,
    /// Where the integration is (may be ahead of the caller's time).
    t: f64,
    state: WristState,
    /// f(t, state) with the current discrete state (first stage of the next step, FSAL).
    k1: ContinuousState,
    /// Friction branches held over the steps until the next event.
    holds: [SlipHold; AXES],
    /// Step the controller proposes next.
    h: f64,
    controller: Controller,
    segment: Option<Segment>,
    reported: Option<Report>,
    evaluations: u64,
    events: u64,
    steps: u64,
    rejected: u64,
    zeno: ZenoGuard,
}

impl Default for EventIntegrator {
    fn default() -> Self {
        Self::new()
    }
}

impl EventIntegrator {
    /// A fresh integrator; it starts at the first `advance`.
    pub fn new() -> Self {
        Self {
            rtol: crate::solver::DEFAULT_TOLERANCE,
            t: 0.0,
            state: WristState {
                y: [0.0; STATES],
                discrete: [AxisDiscrete::default(); AXES],
            },
            k1: [0.0; STATES],
            holds: [SlipHold::default(); AXES],
            h: FIRST_STEP,
            controller: Controller::default(),
            segment: None,
            reported: None,
            evaluations: 0,
            events: 0,
            steps: 0,
            rejected: 0,
            zeno: ZenoGuard::default(),
        }
    }

    /// Right-hand-side evaluations so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Events located or stepped to so far (time and state events).
    pub fn events(&self) -> u64 {
        self.events
    }

    /// Accepted and rejected steps so far.
    pub fn steps(&self) -> (u64, u64) {
        (self.steps, self.rejected)
    }

    /// Steps taken without state-event detection by the Zeno guard.
    pub fn zeno_steps(&self) -> u64 {
        self.zeno.triggered
    }

    /// Advances the caller's `(time, state)` to `t_end` with relative tolerance `rtol`:
    /// continues the integration when the caller's state is the one reported last,
    /// restarts from it otherwise.
    pub fn advance(
        &mut self,
        wrist: &Wrist,
        rtol: f64,
        time: f64,
        state: &mut WristState,
        inputs: &impl InputSignal,
        t_end: f64,
    ) {
        self.rtol = rtol;
        let continues = self
            .reported
            .as_ref()
            .is_some_and(|r| r.time == time && r.inputs == inputs.at(time) && r.state == *state);
        if !continues {
            self.restart(wrist, time, *state, inputs);
        }
        while self.t < t_end {
            self.step(wrist, inputs);
        }
        self.write_state_at(wrist, t_end, state);
        let report = self.reported.get_or_insert(Report {
            time: t_end,
            state: *state,
            inputs: inputs.at(t_end),
        });
        report.time = t_end;
        report.state = *state;
        report.inputs = inputs.at(t_end);
    }

    /// Starts from `(t, state)`: an event (discrete updates at `t` for the inputs at `t`),
    /// keeping the step size and the controller.
    fn restart(&mut self, wrist: &Wrist, t: f64, state: WristState, inputs: &impl InputSignal) {
        self.t = t;
        self.state = state;
        let at = inputs.at(t);
        wrist.update_discrete(t, &mut self.state, &at);
        self.segment = None;
        self.k1 = self.rhs(wrist, &at);
    }

    /// Takes the friction branches from the current state and evaluates the right-hand
    /// side there (after a restart or an event).
    fn rhs(&mut self, wrist: &Wrist, at: &Inputs) -> ContinuousState {
        self.holds = wrist.slip_holds(&self.state, at);
        let mut dy = [0.0; STATES];
        wrist.derivatives_held(
            &self.state.y,
            &self.state.discrete,
            at,
            &self.holds,
            &mut dy,
        );
        self.evaluations += 1;
        dy
    }

    /// Where the step should end, at most `h`: a little past the nearest crossing that
    /// the indicators, linearised along the current derivative, predict for an event that
    /// changes the right-hand side. The step would be cut there anyway, and its error
    /// estimate would see the branch continued beyond the crossing and reject it. Never
    /// below `MIN_PREDICTED` of `h`, so a poor prediction cannot stall the integration.
    /// Also returns the indicators at the start of the step.
    fn predicted_crossing(
        &self,
        wrist: &Wrist,
        inputs: &impl InputSignal,
        h: f64,
    ) -> (f64, [f64; INDICATORS]) {
        let (t, y) = (self.t, &self.state.y);
        let discrete = &self.state.discrete;
        let g0 = wrist.event_indicators(t, y, discrete, &inputs.at(t), &self.holds);
        let dt = PROBE * h;
        let probe: ContinuousState = std::array::from_fn(|i| y[i] + dt * self.k1[i]);
        let at = inputs.at(t + dt);
        let g1 = wrist.event_indicators(t + dt, &probe, discrete, &at, &self.holds);
        let mut limit = h;
        for i in (0..INDICATORS).filter(|&i| Wrist::indicator_switches_dynamics(i)) {
            let rate = (g1[i] - g0[i]) / dt;
            if rate < 0.0 && g0[i] > 0.0 {
                limit = limit.min(PREDICTION_MARGIN * g0[i] / -rate);
            }
        }
        (limit.max(MIN_PREDICTED * h), g0)
    }

    /// Writes the state at `t` in the last step (or the current state at its end). An
    /// interpolated state is confined to the model's domain (`Wrist::confine`).
    fn write_state_at(&self, wrist: &Wrist, t: f64, state: &mut WristState) {
        match &self.segment {
            Some(s) if t < self.t => {
                state.y = s.dense.at(t);
                wrist.confine(&mut state.y);
                for (i, d) in state.discrete.iter_mut().enumerate() {
                    *d = match s.switches[i] {
                        Some((ts, switched)) if ts <= t => switched,
                        _ => s.discrete[i],
                    };
                }
            }
            _ => *state = self.state,
        }
    }

    /// One accepted step, ending at the first event in it, if any.
    fn step(&mut self, wrist: &Wrist, inputs: &impl InputSignal) {
        let t = self.t;
        let time_event = next_time_event(wrist, &self.state, inputs, t);
        let holds = self.holds;
        let discrete = self.state.discrete;
        let mut f = |ts: f64, y: &ContinuousState, dy: &mut ContinuousState| {
            wrist.derivatives_held(y, &discrete, &inputs.at(ts), &holds, dy);
        };
        let scale = wrist.state_scales();
        let mut h = self.h.min(MAX_STEP);
        // Shortened steps (to a predicted crossing or a time event) say nothing against
        // the controller's step, which is kept for the next one.
        let mut shortened = false;
        let (predicted, g_start) = self.predicted_crossing(wrist, inputs, h);
        if predicted < h {
            h = predicted;
            shortened = true;
        }
        let mut to_time_event = false;
        if t + h >= time_event {
            h = time_event - t;
            shortened = true;
            to_time_event = true;
        }
        let mut rejected = false;
        let attempt = loop {
            let a = dopri::attempt(&mut f, t, &self.state.y, &self.k1, h, &scale, self.rtol);
            self.evaluations += 6;
            if a.error <= 1.0 || (h <= MIN_STEP && a.error.is_finite()) {
                break a;
            }
            // Only a state outside the model's domain (a negative pressure or volume)
            // gives a non-finite error even on the shortest step.
            assert!(
                h > MIN_STEP,
                "event solver: non-finite right-hand side at t = {t} s on a {h:e} s step (state {:?})",
                self.state.y
            );
            h = self.controller.rejected(h, a.error).max(MIN_STEP);
            shortened = false;
            to_time_event = false;
            rejected = true;
            self.rejected += 1;
        };
        self.steps += 1;
        let proposed = self.controller.accepted(h, attempt.error);
        self.h = if shortened && !rejected {
            proposed.max(self.h)
        } else {
            proposed
        };
        let dense = attempt.dense();
        let t1 = if to_time_event { time_event } else { t + h };
        let segment = self.segment.insert(Segment {
            dense,
            discrete,
            switches: [None; AXES],
        });
        let detect = !self.zeno.suspended();
        let mut from = (t, self.state.y, g_start);
        let mut current = discrete;
        // The first event that changes the right-hand side ends the step; comparator
        // crossings before it are applied where they are and the search goes on.
        let event = loop {
            let search = Search {
                wrist,
                dense: &dense,
                discrete: &current,
                holds: &holds,
            };
            let Some(te) = detect
                .then(|| search.first_crossing(inputs, from, t1, &attempt.y1))
                .flatten()
            else {
                break None;
            };
            let y = if te < t1 { dense.at(te) } else { attempt.y1 };
            let before = WristState {
                y,
                discrete: current,
            };
            let mut after = before;
            let at = inputs.at(te);
            wrist.apply_events(te, &mut after, &at, &holds);
            self.events += 1;
            self.zeno.record(te);
            let changed: [bool; AXES] = std::array::from_fn(|i| after.discrete[i] != current[i]);
            let goes_on = te < t1
                && (0..AXES).all(|i| !changed[i] || segment.switches[i].is_none())
                && wrist.same_dynamics(&before, &after)
                && wrist.slip_holds(&after, &at) == holds
                && next_time_event(wrist, &after, inputs, te) > t1;
            if !goes_on {
                break Some((te, after));
            }
            for i in (0..AXES).filter(|&i| changed[i]) {
                segment.switches[i] = Some((te, after.discrete[i]));
            }
            current = after.discrete;
            let g = wrist.event_indicators(te, &y, &current, &at, &holds);
            from = (te, y, g);
        };
        match event {
            Some((te, after)) => {
                self.t = te;
                self.state = after;
                self.k1 = self.rhs(wrist, &inputs.at(te));
            }
            None if to_time_event => {
                self.t = t1;
                self.state = WristState {
                    y: attempt.y1,
                    discrete: current,
                };
                let at = inputs.at(t1);
                wrist.apply_events(t1, &mut self.state, &at, &holds);
                self.events += 1;
                self.zeno.record(t1);
                self.k1 = self.rhs(wrist, &at);
            }
            None => {
                self.t = t1;
                self.state = WristState {
                    y: attempt.y1,
                    discrete: current,
                };
                self.k1 = attempt.k[6];
            }
        }
    }
}

/// The earliest time event after `t`: a spool movement or an input sample.
fn next_time_event(wrist: &Wrist, state: &WristState, inputs: &impl InputSignal, t: f64) -> f64 {
    let valve = wrist.next_valve_transition(state).unwrap_or(f64::INFINITY);
    let input = inputs.next_change_after(t).unwrap_or(f64::INFINITY);
    valve.min(input)
}

/// State-event search over one accepted step.
struct Search<'a> {
    wrist: &'a Wrist,
    dense: &'a Dense<STATES>,
    discrete: &'a [AxisDiscrete; AXES],
    holds: &'a [SlipHold; AXES],
}

impl Search<'_> {
    fn indicators(
        &self,
        inputs: &impl InputSignal,
        s: f64,
        y: &ContinuousState,
    ) -> [f64; INDICATORS] {
        self.wrist
            .event_indicators(s, y, self.discrete, &inputs.at(s), self.holds)
    }

    /// The earliest indicator crossing in `(t0, t1]`, if any: the indicators are sampled
    /// at `SAMPLES` points and at each carrier kink, the first sub-interval where one turns
    /// negative is refined.
    /// `from` is the start `(t0, y0, indicators at t0)`.
    fn first_crossing(
        &self,
        inputs: &impl InputSignal,
        from: (f64, ContinuousState, [f64; INDICATORS]),
        t1: f64,
        y1: &ContinuousState,
    ) -> Option<f64> {
        let (t0, _, mut g_prev) = from;
        let mut s_prev = t0;
        let mut sample = 1;
        let mut kink = self.wrist.next_carrier_kink(t0);
        loop {
            let uniform = if sample < SAMPLES {
                t0 + (t1 - t0) * sample as f64 / SAMPLES as f64
            } else {
                t1
            };
            let s = uniform.min(kink).min(t1);
            let y = if s >= t1 { *y1 } else { self.dense.at(s) };
            let g = self.indicators(inputs, s, &y);
            if g.iter().any(|&v| v < 0.0) {
                let mut root = (0..INDICATORS)
                    .filter(|&i| g[i] < 0.0)
                    .map(|i| self.refine(inputs, i, s_prev, g_prev[i], s, g[i]))
                    .fold(s, f64::min);
                // An indicator can dip below zero and come back between two samples (x
                // grazing an end stop reverses v inside the interval): whatever is
                // negative at the root crossed before it, so look again before it.
                for _ in 0..INDICATORS {
                    let y = if root >= t1 { *y1 } else { self.dense.at(root) };
                    let g_root = self.indicators(inputs, root, &y);
                    let earlier = (0..INDICATORS)
                        .filter(|&i| g_root[i] < 0.0 && g_prev[i] >= 0.0)
                        .map(|i| self.refine(inputs, i, s_prev, g_prev[i], root, g_root[i]))
                        .fold(root, f64::min);
                    if earlier >= root - ROOT_TOLERANCE {
                        break;
                    }
                    root = earlier;
                }
                return Some(root);
            }
            if s >= t1 {
                return None;
            }
            if s == kink {
                kink = self.wrist.next_carrier_kink(s);
            }
            if s == uniform {
                sample += 1;
            }
            s_prev = s;
            g_prev = g;
        }
    }

    /// Illinois (modified regula falsi) on indicator `i` over `[a, b]` with `g(a) >= 0 >
    /// g(b)`; returns the right end of the final bracket (the indicator already negative).
    fn refine(
        &self,
        inputs: &impl InputSignal,
        i: usize,
        mut a: f64,
        mut ga: f64,
        mut b: f64,
        mut gb: f64,
    ) -> f64 {
        if ga < 0.0 {
            return a;
        }
        let mut kept = 0i8;
        for _ in 0..200 {
            if b - a <= ROOT_TOLERANCE {
                break;
            }
            let mut c = b - gb * (b - a) / (gb - ga);
            if !(c > a && c < b) {
                c = 0.5 * (a + b);
            }
            let gc = self.wrist.event_indicator(
                i,
                c,
                &self.dense.at(c),
                self.discrete,
                &inputs.at(c),
                self.holds,
            );
            if gc < 0.0 {
                b = c;
                gb = gc;
                if kept == 1 {
                    ga *= 0.5;
                }
                kept = 1;
            } else {
                a = c;
                ga = gc;
                if kept == -1 {
                    gb *= 0.5;
                }
                kept = -1;
            }
        }
        b
    }
}

/// Counts events in short windows of simulated time (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
struct ZenoGuard {
    window_start: f64,
    count: u32,
    suspend: bool,
    triggered: u64,
}

impl ZenoGuard {
    fn record(&mut self, t: f64) {
        if t - self.window_start > ZENO_WINDOW {
            self.window_start = t;
            self.count = 1;
            return;
        }
        self.count += 1;
        if self.count > ZENO_EVENTS {
            self.suspend = true;
            self.triggered += 1;
            self.count = 0;
            self.window_start = t;
        }
    }

    /// Whether this step skips state-event detection (true once per trigger).
    fn suspended(&mut self) -> bool {
        std::mem::take(&mut self.suspend)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// More than `ZENO_EVENTS` events within `ZENO_WINDOW` suspend the state-event search
    /// for exactly one step; events spread wider apart never do.
    #[test]
    fn zeno_guard_suspends_one_step_after_an_event_burst() {
        let mut guard = ZenoGuard::default();
        for k in 0..1000 {
            guard.record(k as f64 * 2.0 * ZENO_WINDOW);
            assert!(!guard.suspended());
        }
        let t = 1.0;
        for k in 0..=ZENO_EVENTS {
            assert!(!guard.suspended(), "suspended after {k} events");
            guard.record(t + k as f64 * 1e-12);
        }
        assert!(guard.suspended());
        assert!(!guard.suspended(), "suspended for more than one step");
        assert_eq!(guard.triggered, 1);
    }
}
