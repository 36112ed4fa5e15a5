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
use crate::model::axis::{self, AxisDiscrete, SlipHold, AXIS_INDICATORS, AXIS_STATES, INTEGRAL, X};
use crate::model::wrist::{axis_slice, AXES, INDICATORS, STATES};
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

/// Continuous and discrete state of a system of `N` states and `A` axes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
struct State<const N: usize, const A: usize> {
    #[serde(with = "dopri::array")]
    y: [f64; N],
    #[serde(with = "dopri::array")]
    discrete: [AxisDiscrete; A],
}

/// What the event loop needs from the system it integrates (`N` continuous states, `M`
/// event indicators, `A` axes): the model's functions of the same names, on this system's
/// part of the wrist. Two systems: the whole wrist (the axes coupled through the supply
/// volume under `supply_dynamics`) and one axis alone (otherwise the axes are independent,
/// and each is integrated with its own steps, so the events of one do not cut the steps
/// of the other).
trait EventModel<const N: usize, const M: usize, const A: usize> {
    /// Components `[0, active)` are integrated; the others have zero derivative and are
    /// carried along (the states of the effects that are off).
    fn active(&self) -> usize;
    /// The components event indicator `i` reads.
    fn indicator_span(&self, i: usize) -> (usize, usize);
    fn slip_holds(&self, s: &State<N, A>, at: &Inputs) -> [SlipHold; A];
    fn derivatives_held(
        &self,
        y: &[f64; N],
        d: &[AxisDiscrete; A],
        at: &Inputs,
        holds: &[SlipHold; A],
        dy: &mut [f64; N],
    );
    fn event_indicators(
        &self,
        t: f64,
        y: &[f64; N],
        d: &[AxisDiscrete; A],
        at: &Inputs,
        holds: &[SlipHold; A],
    ) -> [f64; M];
    #[allow(clippy::too_many_arguments)]
    fn event_indicator(
        &self,
        i: usize,
        t: f64,
        y: &[f64; N],
        d: &[AxisDiscrete; A],
        at: &Inputs,
        holds: &[SlipHold; A],
    ) -> f64;
    fn switches_dynamics(i: usize) -> bool;
    fn apply_events(&self, t: f64, s: &mut State<N, A>, at: &Inputs, holds: &[SlipHold; A]);
    fn update_discrete(&self, t: f64, s: &mut State<N, A>, at: &Inputs);
    fn same_dynamics(&self, a: &State<N, A>, b: &State<N, A>) -> bool;
    fn next_valve_transition(&self, d: &[AxisDiscrete; A]) -> Option<f64>;
    fn next_carrier_kink(&self, t: f64) -> f64;
    fn confine(&self, y: &mut [f64; N]);
    fn state_scales(&self) -> [f64; N];
}

fn wrist_state(s: &State<STATES, AXES>) -> WristState {
    WristState {
        y: s.y,
        discrete: s.discrete,
    }
}

/// The whole wrist, both axes and the supply in one state vector.
impl EventModel<STATES, INDICATORS, AXES> for Wrist {
    fn active(&self) -> usize {
        STATES
    }
    fn indicator_span(&self, i: usize) -> (usize, usize) {
        let a = i / AXIS_INDICATORS;
        (a * AXIS_STATES, (a + 1) * AXIS_STATES)
    }
    fn slip_holds(&self, s: &State<STATES, AXES>, at: &Inputs) -> [SlipHold; AXES] {
        Wrist::slip_holds(self, &wrist_state(s), at)
    }
    fn derivatives_held(
        &self,
        y: &[f64; STATES],
        d: &[AxisDiscrete; AXES],
        at: &Inputs,
        holds: &[SlipHold; AXES],
        dy: &mut [f64; STATES],
    ) {
        Wrist::derivatives_held(self, y, d, at, holds, dy);
    }
    fn event_indicators(
        &self,
        t: f64,
        y: &[f64; STATES],
        d: &[AxisDiscrete; AXES],
        at: &Inputs,
        holds: &[SlipHold; AXES],
    ) -> [f64; INDICATORS] {
        Wrist::event_indicators(self, t, y, d, at, holds)
    }
    fn event_indicator(
        &self,
        i: usize,
        t: f64,
        y: &[f64; STATES],
        d: &[AxisDiscrete; AXES],
        at: &Inputs,
        holds: &[SlipHold; AXES],
    ) -> f64 {
        Wrist::event_indicator(self, i, t, y, d, at, holds)
    }
    fn switches_dynamics(i: usize) -> bool {
        Wrist::indicator_switches_dynamics(i)
    }
    fn apply_events(
        &self,
        t: f64,
        s: &mut State<STATES, AXES>,
        at: &Inputs,
        holds: &[SlipHold; AXES],
    ) {
        let mut w = wrist_state(s);
        Wrist::apply_events(self, t, &mut w, at, holds);
        (s.y, s.discrete) = (w.y, w.discrete);
    }
    fn update_discrete(&self, t: f64, s: &mut State<STATES, AXES>, at: &Inputs) {
        let mut w = wrist_state(s);
        Wrist::update_discrete(self, t, &mut w, at);
        (s.y, s.discrete) = (w.y, w.discrete);
    }
    fn same_dynamics(&self, a: &State<STATES, AXES>, b: &State<STATES, AXES>) -> bool {
        Wrist::same_dynamics(self, &wrist_state(a), &wrist_state(b))
    }
    fn next_valve_transition(&self, d: &[AxisDiscrete; AXES]) -> Option<f64> {
        self.axes
            .iter()
            .zip(d)
            .filter_map(|(axis, d)| axis.next_valve_transition(d))
            .reduce(f64::min)
    }
    fn next_carrier_kink(&self, t: f64) -> f64 {
        Wrist::next_carrier_kink(self, t)
    }
    fn confine(&self, y: &mut [f64; STATES]) {
        Wrist::confine(self, y);
    }
    fn state_scales(&self) -> [f64; STATES] {
        Wrist::state_scales(self)
    }
}

/// Axis `i` of the wrist alone, its valves fed at the constant supply pressure.
struct AxisOf<'a> {
    wrist: &'a Wrist,
    i: usize,
}

impl AxisOf<'_> {
    fn model(&self) -> &axis::AxisModel {
        &self.wrist.axes[self.i]
    }
}

impl EventModel<AXIS_STATES, AXIS_INDICATORS, 1> for AxisOf<'_> {
    fn active(&self) -> usize {
        self.model().moving_states()
    }
    fn indicator_span(&self, _i: usize) -> (usize, usize) {
        (0, self.active())
    }
    fn slip_holds(&self, s: &State<AXIS_STATES, 1>, at: &Inputs) -> [SlipHold; 1] {
        [self.model().slip_hold(&s.y, at.axes[self.i])]
    }
    fn derivatives_held(
        &self,
        y: &[f64; AXIS_STATES],
        d: &[AxisDiscrete; 1],
        at: &Inputs,
        holds: &[SlipHold; 1],
        dy: &mut [f64; AXIS_STATES],
    ) {
        let supply = self.wrist.params.supply_pressure;
        self.model()
            .derivatives_held(y, &d[0], at.axes[self.i], supply, &holds[0], dy);
    }
    fn event_indicators(
        &self,
        t: f64,
        y: &[f64; AXIS_STATES],
        d: &[AxisDiscrete; 1],
        at: &Inputs,
        holds: &[SlipHold; 1],
    ) -> [f64; AXIS_INDICATORS] {
        self.model()
            .event_indicators(t, y, at.axes[self.i], &d[0], &holds[0])
    }
    fn event_indicator(
        &self,
        i: usize,
        t: f64,
        y: &[f64; AXIS_STATES],
        d: &[AxisDiscrete; 1],
        at: &Inputs,
        holds: &[SlipHold; 1],
    ) -> f64 {
        self.event_indicators(t, y, d, at, holds)[i]
    }
    fn switches_dynamics(i: usize) -> bool {
        axis::INDICATOR_SWITCHES_DYNAMICS[i]
    }
    fn apply_events(
        &self,
        t: f64,
        s: &mut State<AXIS_STATES, 1>,
        at: &Inputs,
        holds: &[SlipHold; 1],
    ) {
        let input = at.axes[self.i];
        self.model()
            .apply_motion_event(&mut s.y, input, &mut s.discrete[0], &holds[0]);
        self.update_discrete(t, s, at);
    }
    /// As `Wrist::update_discrete` for this axis: spools due, breakaway, comparator.
    fn update_discrete(&self, t: f64, s: &mut State<AXIS_STATES, 1>, at: &Inputs) {
        let (axis, input, d) = (self.model(), at.axes[self.i], &mut s.discrete[0]);
        axis.advance_valves(t, d);
        axis.release_if_driven(&s.y, input, d);
        axis.sample_comparator(t, &s.y, input, d);
    }
    fn same_dynamics(&self, a: &State<AXIS_STATES, 1>, b: &State<AXIS_STATES, 1>) -> bool {
        let (p, q) = (&a.discrete[0], &b.discrete[0]);
        a.y == b.y
            && p.valve1.open == q.valve1.open
            && p.valve2.open == q.valve2.open
            && p.mode == q.mode
    }
    fn next_valve_transition(&self, d: &[AxisDiscrete; 1]) -> Option<f64> {
        self.model().next_valve_transition(&d[0])
    }
    fn next_carrier_kink(&self, t: f64) -> f64 {
        self.model().next_carrier_kink(t)
    }
    fn confine(&self, y: &mut [f64; AXIS_STATES]) {
        let h = self.model().piston.half_stroke;
        y[X] = y[X].clamp(-h, h);
    }
    fn state_scales(&self) -> [f64; AXIS_STATES] {
        self.model().state_scales()
    }
}

/// The last step: its dense output (valid up to where the step ended, an event may have
/// cut it short), the discrete state held at its start and, per axis, a discrete change
/// inside it that left the right-hand side alone (a comparator crossing: the step goes on
/// through it; a second one on the same axis ends the step like any other event).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
struct Segment<const N: usize, const A: usize> {
    dense: Dense<N>,
    #[serde(with = "dopri::array")]
    discrete: [AxisDiscrete; A],
    #[serde(with = "dopri::array")]
    switches: [Option<(f64, AxisDiscrete)>; A],
}

/// What the integrator last handed to its caller, to recognise a continuation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
struct Report {
    time: f64,
    state: WristState,
    inputs: Inputs,
}

/// One event-accurate integration of a system of `N` states and `A` axes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
struct Core<const N: usize, const A: usize> {
    /// Where the integration is (may be ahead of the caller's time).
    t: f64,
    state: State<N, A>,
    /// f(t, state) with the current discrete state (first stage of the next step, FSAL).
    #[serde(with = "dopri::array")]
    k1: [f64; N],
    /// Friction branches held over the steps until the next event.
    #[serde(with = "dopri::array")]
    holds: [SlipHold; A],
    /// Step the controller proposes next.
    h: f64,
    controller: Controller,
    segment: Option<Segment<N, A>>,
    evaluations: u64,
    events: u64,
    steps: u64,
    rejected: u64,
    zeno: ZenoGuard,
    /// Per axis, which discrete state the caller was last given. On a continuation the
    /// caller still holds it (`EventIntegrator::advance` checked), and it changes only at
    /// events: an output point inside the same step copies nothing but the continuous
    /// state. Not part of a snapshot: a restored integrator writes afresh.
    #[serde(skip, default = "nothing_written")]
    written: [Option<Written>; A],
}

/// Which discrete state of the integration an output point got: the one held at the
/// start of accepted step `step`, its switch inside that step, or the state at its end.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Written {
    Start(u64),
    Switch(u64),
    End(u64),
}

fn nothing_written<const A: usize>() -> [Option<Written>; A] {
    [None; A]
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
        if !continues || self.integration.is_none() {
            self.restart(wrist, time, state, inputs);
        }
        let mut copied = [false; AXES];
        match self.integration.as_mut().expect("restarted above") {
            Integration::Coupled(core) => {
                core.advance_to(wrist, inputs, rtol, t_end);
                let (y, d) = (&mut state.y, &mut state.discrete);
                core.write_state_at(wrist, t_end, y, d, &mut copied);
            }
            Integration::Split(cores) => {
                for (i, core) in cores.iter_mut().enumerate() {
                    if self.skipped[i] {
                        continue;
                    }
                    let model = AxisOf { wrist, i };
                    core.advance_to(&model, inputs, rtol, t_end);
                    let y = (&mut state.y[i * AXIS_STATES..(i + 1) * AXIS_STATES])
                        .try_into()
                        .expect("axis slice has AXIS_STATES elements");
                    let d = std::array::from_mut(&mut state.discrete[i]);
                    core.write_state_at(&model, t_end, y, d, std::array::from_mut(&mut copied[i]));
                }
            }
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

/// Axis `i` of a wrist state.
fn axis_part(state: &WristState, i: usize) -> State<AXIS_STATES, 1> {
    State {
        y: *axis_slice(&state.y, i),
        discrete: [state.discrete[i]],
    }
}

/// Runs `f` with the number of integrated components; the paper's count as a constant, so
/// the loops of the stage arithmetic and the dense output over it unroll.
#[inline(always)]
fn with_active<R>(active: usize, f: impl FnOnce(usize) -> R) -> R {
    if active == PAPER_STATES {
        f(PAPER_STATES)
    } else {
        f(active)
    }
}

impl<const N: usize, const A: usize> Core<N, A> {
    fn new() -> Self {
        Self {
            t: 0.0,
            state: State {
                y: [0.0; N],
                discrete: [AxisDiscrete::default(); A],
            },
            k1: [0.0; N],
            holds: [SlipHold::default(); A],
            h: FIRST_STEP,
            controller: Controller::default(),
            segment: None,
            evaluations: 0,
            events: 0,
            steps: 0,
            rejected: 0,
            zeno: ZenoGuard::default(),
            written: [None; A],
        }
    }

    /// Evaluations, events, accepted and rejected steps, Zeno-guard steps.
    fn counts(&self) -> (u64, u64, u64, u64, u64) {
        (
            self.evaluations,
            self.events,
            self.steps,
            self.rejected,
            self.zeno.triggered,
        )
    }

    /// Starts from `(t, state)`, its discrete updates at `t` already applied.
    fn restart<const M: usize>(
        &mut self,
        model: &impl EventModel<N, M, A>,
        t: f64,
        state: State<N, A>,
        at: &Inputs,
    ) {
        self.t = t;
        self.state = state;
        self.segment = None;
        self.written = [None; A];
        self.k1 = self.rhs(model, at);
    }

    /// Takes the friction branches from the current state and evaluates the right-hand
    /// side there (after a restart or an event).
    fn rhs<const M: usize>(&mut self, model: &impl EventModel<N, M, A>, at: &Inputs) -> [f64; N] {
        self.holds = model.slip_holds(&self.state, at);
        let mut dy = [0.0; N];
        let s = &self.state;
        model.derivatives_held(&s.y, &s.discrete, at, &self.holds, &mut dy);
        self.evaluations += 1;
        dy
    }

    fn advance_to<const M: usize>(
        &mut self,
        model: &impl EventModel<N, M, A>,
        inputs: &impl InputSignal,
        rtol: f64,
        t_end: f64,
    ) {
        while self.t < t_end {
            self.step(model, inputs, rtol);
        }
    }

    /// Where the step should end, at most `h`: a little past the nearest crossing that
    /// the indicators, linearised along the current derivative, predict for an event that
    /// changes the right-hand side. The step would be cut there anyway, and its error
    /// estimate would see the branch continued beyond the crossing and reject it. Never
    /// below `MIN_PREDICTED` of `h`, so a poor prediction cannot stall the integration.
    /// Also returns the indicators at the start of the step.
    fn predicted_crossing<const M: usize, S: EventModel<N, M, A>>(
        &self,
        model: &S,
        inputs: &impl InputSignal,
        h: f64,
    ) -> (f64, [f64; M]) {
        let (t, y) = (self.t, &self.state.y);
        let discrete = &self.state.discrete;
        let g0 = model.event_indicators(t, y, discrete, &inputs.at(t), &self.holds);
        let dt = PROBE * h;
        let mut probe = *y;
        for (p, k) in probe.iter_mut().zip(&self.k1).take(model.active()) {
            *p += dt * k;
        }
        let at = inputs.at(t + dt);
        let g1 = model.event_indicators(t + dt, &probe, discrete, &at, &self.holds);
        let mut limit = h;
        for i in (0..M).filter(|&i| S::switches_dynamics(i)) {
            let rate = (g1[i] - g0[i]) / dt;
            if rate < 0.0 && g0[i] > 0.0 {
                limit = limit.min(PREDICTION_MARGIN * g0[i] / -rate);
            }
        }
        (limit.max(MIN_PREDICTED * h), g0)
    }

    /// Writes the state at `t` in the last step (or the current state at its end). An
    /// interpolated state is confined to the model's domain (`confine`). `discrete` is
    /// the caller's discrete state as written last (a continuation): only an axis whose
    /// discrete state is another one than the one written last is copied, and it is
    /// marked in `copied`.
    fn write_state_at<const M: usize>(
        &mut self,
        model: &impl EventModel<N, M, A>,
        t: f64,
        y: &mut [f64; N],
        discrete: &mut [AxisDiscrete; A],
        copied: &mut [bool; A],
    ) {
        let step = self.steps;
        for (i, d) in discrete.iter_mut().enumerate() {
            let (which, from) = match &self.segment {
                Some(s) if t < self.t => match &s.switches[i] {
                    Some((ts, switched)) if *ts <= t => (Written::Switch(step), switched),
                    _ => (Written::Start(step), &s.discrete[i]),
                },
                _ => (Written::End(step), &self.state.discrete[i]),
            };
            if self.written[i] != Some(which) {
                *d = *from;
                self.written[i] = Some(which);
                copied[i] = true;
            }
        }
        match &self.segment {
            Some(s) if t < self.t => {
                *y = with_active(model.active(), |n| s.dense.at_active(t, n));
                model.confine(y);
            }
            _ => *y = self.state.y,
        }
    }

    /// One accepted step, ending at the first event in it, if any.
    fn step<const M: usize, S: EventModel<N, M, A>>(
        &mut self,
        model: &S,
        inputs: &impl InputSignal,
        rtol: f64,
    ) {
        let t = self.t;
        let active = model.active();
        let time_event = next_time_event(model, &self.state.discrete, inputs, t);
        let holds = self.holds;
        // Borrowed, not copied: the discrete state is a few hundred bytes (the valves'
        // pending transitions).
        let discrete = &self.state.discrete;
        let mut f = |ts: f64, y: &[f64; N], dy: &mut [f64; N]| {
            model.derivatives_held(y, discrete, &inputs.at(ts), &holds, dy);
        };
        let scale = model.state_scales();
        let mut h = self.h.min(MAX_STEP);
        // Shortened steps (to a predicted crossing or a time event) say nothing against
        // the controller's step, which is kept for the next one.
        let mut shortened = false;
        let (predicted, g_start) = self.predicted_crossing(model, inputs, h);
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
        let mut attempt = Attempt::zeroed();
        // An event-limited step (shortened well below the controller's step) first tries
        // Bogacki-Shampine 3(2): half the evaluations, and at this length its error is
        // within tolerance; if not, the step is taken by DP5 as any other.
        let cheap = shortened && h <= CHEAP_FRACTION * self.h && {
            let (y0, k1) = (&self.state.y, &self.k1);
            with_active(active, |n| {
                bogacki::attempt_into(&mut attempt, &mut f, t, y0, k1, h, &scale, rtol, n);
            });
            self.evaluations += 3;
            attempt.error <= 1.0
        };
        if !cheap {
            loop {
                let y0 = &self.state.y;
                let k1 = &self.k1;
                with_active(active, |n| {
                    dopri::attempt_into(&mut attempt, &mut f, t, y0, k1, h, &scale, rtol, n);
                });
                self.evaluations += 6;
                if attempt.error <= 1.0 || (h <= MIN_STEP && attempt.error.is_finite()) {
                    break;
                }
                // Only a state outside the model's domain (a negative pressure or volume)
                // gives a non-finite error even on the shortest step.
                assert!(
                    h > MIN_STEP,
                    "event solver: non-finite right-hand side at t = {t} s on a {h:e} s step (state {:?})",
                    self.state.y
                );
                h = self.controller.rejected(h, attempt.error).max(MIN_STEP);
                shortened = false;
                to_time_event = false;
                rejected = true;
                self.rejected += 1;
            }
        }
        self.steps += 1;
        // A cheap step says nothing to the DP5 controller: its step stays as it was.
        if !cheap {
            let proposed = self.controller.accepted(h, attempt.error);
            self.h = if shortened && !rejected {
                proposed.max(self.h)
            } else {
                proposed
            };
        }
        let t1 = if to_time_event { time_event } else { t + h };
        let segment = self.segment.get_or_insert_with(|| Segment {
            dense: Dense::zeroed(),
            discrete: *discrete,
            switches: [None; A],
        });
        if cheap {
            with_active(active, |n| {
                bogacki::dense_into(&attempt, &mut segment.dense, n)
            });
        } else {
            with_active(active, |n| attempt.dense_into(&mut segment.dense, n));
        }
        segment.discrete = *discrete;
        segment.switches = [None; A];
        let detect = !self.zeno.suspended();
        let mut from = (t, g_start);
        let mut current = *discrete;
        let mut switched = false;
        // The first event that changes the right-hand side ends the step; comparator
        // crossings before it are applied where they are and the search goes on.
        let event = loop {
            let search = Search {
                model,
                dense: &segment.dense,
                discrete: &current,
                holds: &holds,
                active,
            };
            let Some(te) = detect
                .then(|| search.first_crossing(inputs, from, t1, &attempt.y1))
                .flatten()
            else {
                break None;
            };
            let y = if te < t1 {
                with_active(active, |n| segment.dense.at_active(te, n))
            } else {
                attempt.y1
            };
            let before = State {
                y,
                discrete: current,
            };
            let mut after = before;
            let at = inputs.at(te);
            model.apply_events(te, &mut after, &at, &holds);
            self.events += 1;
            self.zeno.record(te);
            let changed: [bool; A] = std::array::from_fn(|i| after.discrete[i] != current[i]);
            let goes_on = te < t1
                && (0..A).all(|i| !changed[i] || segment.switches[i].is_none())
                && model.same_dynamics(&before, &after)
                && model.slip_holds(&after, &at) == holds
                && next_time_event(model, &after.discrete, inputs, te) > t1;
            if !goes_on {
                break Some((te, after));
            }
            for i in (0..A).filter(|&i| changed[i]) {
                segment.switches[i] = Some((te, after.discrete[i]));
            }
            current = after.discrete;
            switched = true;
            let g = model.event_indicators(te, &y, &current, &at, &holds);
            from = (te, g);
        };
        match event {
            Some((te, after)) => {
                self.t = te;
                self.state = after;
                self.k1 = self.rhs(model, &inputs.at(te));
            }
            None if to_time_event => {
                self.t = t1;
                self.state = State {
                    y: attempt.y1,
                    discrete: current,
                };
                let at = inputs.at(t1);
                model.apply_events(t1, &mut self.state, &at, &holds);
                self.events += 1;
                self.zeno.record(t1);
                self.k1 = self.rhs(model, &at);
            }
            None => {
                self.t = t1;
                self.state.y = attempt.y1;
                if switched {
                    self.state.discrete = current;
                }
                self.k1 = attempt.k[6];
            }
        }
    }
}

/// The earliest time event after `t`: a spool movement or an input sample.
fn next_time_event<const N: usize, const M: usize, const A: usize>(
    model: &impl EventModel<N, M, A>,
    discrete: &[AxisDiscrete; A],
    inputs: &impl InputSignal,
    t: f64,
) -> f64 {
    let valve = model
        .next_valve_transition(discrete)
        .unwrap_or(f64::INFINITY);
    let input = inputs.next_change_after(t).unwrap_or(f64::INFINITY);
    valve.min(input)
}

/// State-event search over one accepted step.
struct Search<'a, S, const N: usize, const M: usize, const A: usize> {
    model: &'a S,
    dense: &'a Dense<N>,
    discrete: &'a [AxisDiscrete; A],
    holds: &'a [SlipHold; A],
    active: usize,
}

impl<const N: usize, const M: usize, const A: usize, S: EventModel<N, M, A>>
    Search<'_, S, N, M, A>
{
    fn indicators(&self, inputs: &impl InputSignal, s: f64, y: &[f64; N]) -> [f64; M] {
        self.model
            .event_indicators(s, y, self.discrete, &inputs.at(s), self.holds)
    }

    fn state_at(&self, s: f64, t1: f64, y1: &[f64; N]) -> [f64; N] {
        if s >= t1 {
            *y1
        } else {
            with_active(self.active, |n| self.dense.at_active(s, n))
        }
    }

    /// The earliest indicator crossing in `(t0, t1]`, if any: the indicators are sampled
    /// at `SAMPLES` points and at each carrier kink, the first sub-interval where one turns
    /// negative is refined.
    /// `from` is the start `(t0, indicators at t0)`.
    fn first_crossing(
        &self,
        inputs: &impl InputSignal,
        from: (f64, [f64; M]),
        t1: f64,
        y1: &[f64; N],
    ) -> Option<f64> {
        let (t0, mut g_prev) = from;
        let mut s_prev = t0;
        let mut sample = 1;
        let mut kink = self.model.next_carrier_kink(t0);
        loop {
            let uniform = if sample < SAMPLES {
                t0 + (t1 - t0) * sample as f64 / SAMPLES as f64
            } else {
                t1
            };
            let s = uniform.min(kink).min(t1);
            let y = self.state_at(s, t1, y1);
            let g = self.indicators(inputs, s, &y);
            if g.iter().any(|&v| v < 0.0) {
                // Where each indicator was last refined to (its crossing at the right end).
                let mut refined = [f64::NAN; M];
                let mut root = s;
                for i in (0..M).filter(|&i| g[i] < 0.0) {
                    refined[i] = self.refine(inputs, i, s_prev, g_prev[i], s, g[i]);
                    root = root.min(refined[i]);
                }
                // An indicator can dip below zero and come back between two samples (x
                // grazing an end stop reverses v inside the interval): whatever is
                // negative at the root crossed before it, so look again before it (not
                // the indicator whose crossing the root is: refined there already).
                for _ in 0..M {
                    let y = self.state_at(root, t1, y1);
                    let g_root = self.indicators(inputs, root, &y);
                    let mut earlier = root;
                    for i in (0..M).filter(|&i| g_root[i] < 0.0 && g_prev[i] >= 0.0) {
                        if refined[i] == root {
                            continue;
                        }
                        refined[i] = self.refine(inputs, i, s_prev, g_prev[i], root, g_root[i]);
                        earlier = earlier.min(refined[i]);
                    }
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
                kink = self.model.next_carrier_kink(s);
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
    /// Only the components the indicator reads are interpolated.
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
        let (from, to) = self.model.indicator_span(i);
        let mut y = self.dense.at_active(a, 0);
        let mut kept = 0i8;
        for _ in 0..200 {
            if b - a <= ROOT_TOLERANCE {
                break;
            }
            // Secant estimates close in on the root from one side while the other end of
            // the bracket stays put: kept half the tolerance inside the bracket, an
            // estimate next to the root crosses it and closes the bracket at once.
            let half = 0.5 * ROOT_TOLERANCE;
            let mut c = (b - gb * (b - a) / (gb - ga)).clamp(a + half, b - half);
            if !(c > a && c < b) {
                c = 0.5 * (a + b);
            }
            self.dense.range_at(c, from, to.min(self.active), &mut y);
            let gc = self
                .model
                .event_indicator(i, c, &y, self.discrete, &inputs.at(c), self.holds);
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
