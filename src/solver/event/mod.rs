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

#[cfg(test)]
mod bouncing_ball;
mod core;
mod exchange;
mod model;
mod roots;
mod wrist;
mod zeno;

use self::core::*;
pub use exchange::{Exchange, Seed, Update};
use model::*;
use roots::*;
pub use wrist::EventIntegrator;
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
