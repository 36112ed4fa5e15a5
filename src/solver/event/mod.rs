//! The event-accurate integrator: Dormand-Prince 5(4) between events, stepping exactly to
//! each of them; a step that an event cuts far short of the controller's step
//! ([`CHEAP_FRACTION`]) is first tried with Bogacki-Shampine 3(2) (`bogacki.rs`, three
//! evaluations instead of six, cubic Hermite dense output for the root finding), and taken
//! by DP5 if its error test fails. Such a step does not feed the DP5 step controller.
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
//! Two integrations, one for each axis: without `supply_dynamics` the axes share nothing
//! (the paper couples them through nothing but the ideal supply), so each is integrated
//! with its own steps, and the events of one (about 200 a second per axis in the Fig. 7
//! case) do not cut the steps of the other. Under `supply_dynamics` the axes draw from one
//! supply volume and are integrated together, with the supply pressure, in one vector.
//! Either way only the states that move enter the stage arithmetic, the error norm (the
//! RMS over them: the inert states do not dilute it) and the dense output; the states of
//! the effects that are off are carried along unchanged (`AxisModel::moving_states`).
//!
//! Communication points (`Simulation::advance_to(t_end)`) are output points of one
//! continuous integration: the integrator may have stepped past `t_end`, and the state at
//! `t_end` is read from the dense output of the step that covers it (only the moving
//! states interpolated; the discrete state copied only when it is another one than the
//! caller got last, `Written`). It restarts from the
//! caller's state only when that state or the inputs at that time differ from what it
//! reported last (an input change at a communication point is an event).

use super::bogacki;
use super::dopri::{self, Attempt, Controller, Dense};
use super::OutOfDomain;
use crate::model::axis::{self, AxisDiscrete, SlipHold, AXIS_INDICATORS, AXIS_STATES, INTEGRAL, X};
use crate::model::wrist::{axis_slice, AXES, INDICATORS, STATES};
use crate::model::{Inputs, Wrist, WristState};
use crate::solver::InputSignal;

mod core;
mod model;
mod roots;
mod wrist;
mod zeno;

use self::core::*;
use model::*;
use roots::*;
use wrist::*;
use zeno::*;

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
/// A step shortened (by an event) to at most this fraction of the controller's step is
/// first tried with Bogacki-Shampine 3(2) (`bogacki.rs`). Measured in the Fig. 7 case at
/// the default tolerance (callgrind, 2 s): 0.05 saves 2 % of the instructions, 0.1 and 0.2
/// 6 %, 0.5 5 %, 1 4 %: longer steps fail the 3rd-order error test more often (then DP5
/// repeats them).
const CHEAP_FRACTION: f64 = 0.2;
/// Zeno guard: this many events within `ZENO_WINDOW` seconds...
pub const ZENO_EVENTS: u32 = 100;
pub const ZENO_WINDOW: f64 = 1e-6;
/// The paper's five states `[x, v, P1, P2, I]` lead the axis layout (`axis/mod.rs`): with no
/// effect that has states of its own, only they move (`AxisModel::moving_states`).
const PAPER_STATES: usize = INTEGRAL + 1;

/// What the integrator last handed to its caller, to recognise a continuation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
struct Report {
    time: f64,
    state: WristState,
    inputs: Inputs,
}

/// The integrations of the wrist: one for the coupled system, or one per axis.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
enum Integration {
    /// Under `supply_dynamics` the axes share the supply volume: one state vector.
    Coupled(Core<STATES, AXES>),
    /// Otherwise each axis has its own steps and events.
    Split([Core<AXIS_STATES, 1>; AXES]),
}

/// State of the event-accurate integration between calls: plain data (an FMU state
/// snapshot copies it).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EventIntegrator {
    rtol: f64,
    integration: Option<Integration>,
    reported: Option<Report>,
    /// Axes left out of a split integration (`Simulation::skip_axes`).
    #[serde(default)]
    skipped: [bool; AXES],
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
            integration: None,
            reported: None,
            skipped: [false; AXES],
        }
    }

    /// Leaves the axes marked `true` out of a split integration: their states are held.
    pub fn skip_axes(&mut self, skipped: [bool; AXES]) {
        self.skipped = skipped;
    }

    /// The sum of `f` over the integrations.
    fn total(&self, f: impl Fn(u64, u64, u64, u64, u64) -> u64) -> u64 {
        let of = |c: (u64, u64, u64, u64, u64)| f(c.0, c.1, c.2, c.3, c.4);
        match &self.integration {
            None => 0,
            Some(Integration::Coupled(c)) => of(c.counts()),
            Some(Integration::Split(cores)) => cores.iter().map(|c| of(c.counts())).sum(),
        }
    }

    /// Right-hand-side evaluations so far, in evaluations of the whole wrist: with the
    /// axes integrated apart, an evaluation of one axis counts `1 / AXES`.
    pub fn evaluations(&self) -> u64 {
        let n = self.total(|e, _, _, _, _| e);
        match &self.integration {
            Some(Integration::Split(_)) => n / AXES as u64,
            _ => n,
        }
    }

    /// Events located or stepped to so far (time and state events, summed over the
    /// integrations).
    pub fn events(&self) -> u64 {
        self.total(|_, e, _, _, _| e)
    }

    /// Accepted and rejected steps so far (summed over the integrations).
    pub fn steps(&self) -> (u64, u64) {
        (self.total(|_, _, s, _, _| s), self.total(|_, _, _, r, _| r))
    }

    /// Steps taken without state-event detection by the Zeno guard.
    pub fn zeno_steps(&self) -> u64 {
        self.total(|_, _, _, _, z| z)
    }

    /// Advances the caller's `(time, state)` to `t_end` with relative tolerance `rtol`:
    /// continues the integration when the caller's state is the one reported last,
    /// restarts from it otherwise. When the state leaves the model's domain, the caller's
    /// state is left as it was and the integration in progress is dropped.
    pub fn advance(
        &mut self,
        wrist: &Wrist,
        rtol: f64,
        time: f64,
        state: &mut WristState,
        inputs: &impl InputSignal,
        t_end: f64,
    ) -> Result<(), OutOfDomain> {
        self.rtol = rtol;
        let continues = self
            .reported
            .as_ref()
            .is_some_and(|r| r.time == time && r.inputs == inputs.at(time) && r.state == *state);
        if !continues || self.integration.is_none() {
            self.restart(wrist, time, state, inputs);
        }
        let mut copied = [false; AXES];
        let advanced = match self.integration.as_mut().expect("restarted above") {
            Integration::Coupled(core) => core.advance_to(wrist, inputs, rtol, t_end).map(|()| {
                let (y, d) = (&mut state.y, &mut state.discrete);
                core.write_state_at(wrist, t_end, y, d, &mut copied);
            }),
            Integration::Split(cores) => {
                // Every axis first, so that one leaving the domain leaves no axis written.
                let skipped = self.skipped;
                let advanced = cores.iter_mut().enumerate().try_for_each(|(i, core)| {
                    if skipped[i] {
                        return Ok(());
                    }
                    core.advance_to(&AxisOf { wrist, i }, inputs, rtol, t_end)
                });
                advanced.map(|()| {
                    for (i, core) in cores.iter_mut().enumerate() {
                        if skipped[i] {
                            continue;
                        }
                        let model = AxisOf { wrist, i };
                        let y = (&mut state.y[i * AXIS_STATES..(i + 1) * AXIS_STATES])
                            .try_into()
                            .expect("axis slice has AXIS_STATES elements");
                        let d = std::array::from_mut(&mut state.discrete[i]);
                        let copied = std::array::from_mut(&mut copied[i]);
                        core.write_state_at(&model, t_end, y, d, copied);
                    }
                })
            }
        };
        if let Err(e) = advanced {
            self.integration = None;
            return Err(e);
        }
        let at = inputs.at(t_end);
        match &mut self.reported {
            // The report already holds the discrete states not copied this time.
            Some(report) if continues => {
                report.time = t_end;
                report.inputs = at;
                report.state.y = state.y;
                for i in (0..AXES).filter(|&i| copied[i]) {
                    report.state.discrete[i] = state.discrete[i];
                }
            }
            _ => {
                self.reported = Some(Report {
                    time: t_end,
                    state: *state,
                    inputs: at,
                })
            }
        }
        Ok(())
    }

    /// Starts from `(t, state)`: an event (discrete updates at `t` for the inputs at `t`),
    /// keeping the step size and the controller. The caller's `state` is updated when the
    /// integration writes it at the end of `advance`.
    fn restart(&mut self, wrist: &Wrist, t: f64, state: &WristState, inputs: &impl InputSignal) {
        let mut state = *state;
        let at = inputs.at(t);
        wrist.update_discrete(t, &mut state, &at);
        if wrist.supply.is_dynamic() {
            if !matches!(self.integration, Some(Integration::Coupled(_))) {
                self.integration = Some(Integration::Coupled(Core::new()));
            }
            if let Some(Integration::Coupled(core)) = &mut self.integration {
                let s = State {
                    y: state.y,
                    discrete: state.discrete,
                };
                core.restart(wrist, t, s, &at);
            }
        } else {
            if !matches!(self.integration, Some(Integration::Split(_))) {
                self.integration = Some(Integration::Split([Core::new(); AXES]));
            }
            if let Some(Integration::Split(cores)) = &mut self.integration {
                for (i, core) in cores.iter_mut().enumerate() {
                    core.restart(&AxisOf { wrist, i }, t, axis_part(&state, i), &at);
                }
            }
        }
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
