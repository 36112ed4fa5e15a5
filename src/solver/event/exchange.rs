//! The wrist for an outside integrator (FMI model exchange): the event solver's own model
//! functions ([`EventModel`] of the whole wrist, `wrist.rs`) handed to a master that
//! integrates the states itself and locates the events. Nothing is defined twice: the
//! right-hand side is `derivatives_held`, the indicators are `event_indicators`, the
//! update at an event is `apply_events` followed by new friction branches (`holds`), as
//! in `Core::step`, and the time events are `next_scheduled_event` (the spool movements)
//! and `next_indicator_kink` (the carrier's corners).
//!
//! Between events the friction branches stay held, as over a step of the event solver,
//! so the right-hand side the master integrates is smooth; leaving a branch is an event
//! of its indicator. The directional derivatives of that right-hand side are exact: the
//! same `derivatives_held` in dual numbers (`model::dual`), the discrete state and the
//! branches held.

use super::*;
use crate::model::axis::AxisInput;
use crate::model::dual::Dual;

/// The wrist as its event model (the whole wrist: one state vector, both axes).
fn model(
    wrist: &Wrist,
) -> &impl EventModel<STATES, INDICATORS, AXES, Hold = SlipHold, Discrete = AxisDiscrete, Input = Inputs>
{
    wrist
}

fn state_of(state: &WristState) -> State<STATES, AXES> {
    State {
        y: state.y,
        discrete: state.discrete,
    }
}

/// A direction in the knowns of a directional derivative: the continuous states and the
/// inputs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Seed {
    pub states: [f64; STATES],
    pub inputs: Inputs,
}

/// What an event update did, for `fmi2NewDiscreteStates` / `fmi3UpdateDiscreteStates`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Update {
    /// The continuous state was changed (an end stop or sticking sets the velocity to 0).
    pub states_changed: bool,
    /// A spool movement is due at the event time itself (a zero valve delay): update again.
    pub again: bool,
    /// The next time event: a spool movement or a carrier corner, strictly after `t`.
    pub next_event: f64,
}

/// The friction branches held since the last event: all the model-exchange driver keeps
/// besides the wrist's own state (plain data, part of an FMU state snapshot).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Exchange {
    holds: [SlipHold; AXES],
}

impl Exchange {
    /// The branches the state `state` is on (at the start, or after any discrete change).
    pub fn new(wrist: &Wrist, state: &WristState, inputs: &Inputs) -> Self {
        Self {
            holds: model(wrist).holds(&state_of(state), inputs),
        }
    }

    /// The right-hand side on the held branches.
    pub fn derivatives(&self, wrist: &Wrist, state: &WristState, inputs: &Inputs) -> [f64; STATES] {
        let mut dy = [0.0; STATES];
        model(wrist).derivatives_held(&state.y, &state.discrete, inputs, &self.holds, &mut dy);
        dy
    }

    /// The directional derivative `J seed` of the right-hand side on the held branches
    /// (`derivatives`), `J` its Jacobian with respect to the states and the inputs: one
    /// forward pass in dual numbers, each known carrying its seed component as tangent.
    pub fn directional_derivative(
        &self,
        wrist: &Wrist,
        state: &WristState,
        inputs: &Inputs,
        seed: &Seed,
    ) -> [f64; STATES] {
        let y = std::array::from_fn(|i| Dual::new(state.y[i], seed.states[i]));
        let inputs = Inputs {
            axes: std::array::from_fn(|i| {
                let (value, tangent) = (inputs.axes[i], seed.inputs.axes[i]);
                AxisInput {
                    reference: Dual::new(value.reference, tangent.reference),
                    load: Dual::new(value.load, tangent.load),
                }
            }),
        };
        let mut dy = [Dual::default(); STATES];
        Wrist::derivatives_held(wrist, &y, &state.discrete, &inputs, &self.holds, &mut dy);
        dy.map(|d| d.eps)
    }

    /// The event indicators at `t`: each positive while the discrete state and the held
    /// branches agree with the continuous state; an event where one falls to zero or below.
    ///
    /// The event solver's indicators agree at zero too (an event is where one is negative:
    /// `pwm::s1` takes u = E(t) as S1 = +1), while FMI's domains are z > 0 and z <= 0 (FMI
    /// 2.0 section 3.1), and an integrator's root finder ignores a root function that
    /// starts at zero (CVODE): so zero is handed out as the smallest positive number. At
    /// the Fig. 7 start u = E(0) = 0, and the comparator's first crossing is right after.
    pub fn indicators(
        &self,
        wrist: &Wrist,
        t: f64,
        state: &WristState,
        inputs: &Inputs,
    ) -> [f64; INDICATORS] {
        model(wrist)
            .event_indicators(t, &state.y, &state.discrete, inputs, &self.holds)
            .map(|g| if g == 0.0 { f64::MIN_POSITIVE } else { g })
    }

    /// The discrete updates at an event at `t` (state, time or input event), as the event
    /// solver makes them: `apply_events` with the branches that led here, then the
    /// branches of the new state.
    pub fn update(
        &mut self,
        wrist: &Wrist,
        t: f64,
        state: &mut WristState,
        inputs: &Inputs,
    ) -> Update {
        let model = model(wrist);
        let mut s = state_of(state);
        model.apply_events(t, &mut s, inputs, &self.holds);
        let states_changed = s.y != state.y;
        (state.y, state.discrete) = (s.y, s.discrete);
        self.holds = model.holds(&s, inputs);
        let scheduled = model
            .next_scheduled_event(&state.discrete)
            .unwrap_or(f64::INFINITY);
        Update {
            states_changed,
            again: scheduled <= t,
            next_event: next_after(scheduled, t).min(model.next_indicator_kink(t)),
        }
    }

    /// The nominal magnitude of each state (the event solver's error scales).
    pub fn nominals(wrist: &Wrist) -> [f64; STATES] {
        model(wrist).state_scales()
    }
}

/// `scheduled` when it lies after `t`, else none (infinity).
fn next_after(scheduled: f64, t: f64) -> f64 {
    if scheduled > t {
        scheduled
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::WristParams;

    /// At the Fig. 7 start u = E(0) = 0: the comparator agrees at zero (S1 = +1), and is
    /// handed out positive so that a master sees its crossing; just after, E(t) > u, the
    /// indicator is negative, and the update at that instant flips S1, makes the indicator
    /// positive again and schedules the spool movements exactly tau_on / tau_off later
    /// (Table 1), the first time event.
    #[test]
    fn a_comparator_crossing_is_an_event_whose_valves_move_tau_later() {
        let params = WristParams::default();
        let wrist = Wrist::new(params);
        let inputs = Inputs::default();
        let mut state = wrist.initial_state(0.0, &inputs);
        let mut exchange = Exchange::new(&wrist, &state, &inputs);
        let at_start = exchange.indicators(&wrist, 0.0, &state, &inputs);
        assert!(at_start.iter().all(|&g| g > 0.0), "{at_start:?}");
        let t = 1e-4;
        assert!(exchange.indicators(&wrist, t, &state, &inputs)[0] < 0.0);
        let update = exchange.update(&wrist, t, &mut state, &inputs);
        assert!(!state.discrete[0].s1, "S1 = -1 once E(t) > u (eq. 3)");
        assert!(exchange.indicators(&wrist, t, &state, &inputs)[0] > 0.0);
        assert!(!state.discrete[1].s1, "the y axis crossed too");
        let delay = [&params.x, &params.y]
            .iter()
            .map(|p| p.valve_delay_on.min(p.valve_delay_off))
            .fold(f64::INFINITY, f64::min);
        assert!(
            (update.next_event - (t + delay)).abs() <= 1e-15,
            "{}",
            update.next_event
        );
        assert!(!update.again && !update.states_changed);
    }
}
