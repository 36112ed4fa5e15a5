//! The wrist on the event loop: the wrist as its system ([`EventModel`] for the whole wrist,
//! the axes coupled through the supply volume under `supply_dynamics`, and for one axis
//! alone), and [`EventIntegrator`], which integrates either and hands the state to the
//! simulation at its communication points. The loop itself (`core.rs`, `roots.rs`,
//! `zeno.rs`, `model.rs`) knows nothing of the wrist.

use super::*;

pub(super) fn wrist_state(s: &State<STATES, AXES>) -> WristState {
    WristState {
        y: s.y,
        discrete: s.discrete,
    }
}

/// The whole wrist, both axes and the supply in one state vector.
impl EventModel<STATES, INDICATORS, AXES> for Wrist {
    type Discrete = AxisDiscrete;
    type Hold = SlipHold;
    type Input = Inputs;
    fn active(&self) -> usize {
        STATES
    }
    fn indicator_span(&self, i: usize) -> (usize, usize) {
        let a = i / AXIS_INDICATORS;
        (a * AXIS_STATES, (a + 1) * AXIS_STATES)
    }
    fn holds(&self, s: &State<STATES, AXES>, at: &Inputs) -> [SlipHold; AXES] {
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
    fn next_scheduled_event(&self, d: &[AxisDiscrete; AXES]) -> Option<f64> {
        self.axes
            .iter()
            .zip(d)
            .filter_map(|(axis, d)| axis.next_valve_transition(d))
            .reduce(f64::min)
    }
    fn next_indicator_kink(&self, t: f64) -> f64 {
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
pub(super) struct AxisOf<'a> {
    pub(super) wrist: &'a Wrist,
    pub(super) i: usize,
}

impl AxisOf<'_> {
    pub(super) fn model(&self) -> &axis::AxisModel {
        &self.wrist.axes[self.i]
    }
}

impl EventModel<AXIS_STATES, AXIS_INDICATORS, 1> for AxisOf<'_> {
    type Discrete = AxisDiscrete;
    type Hold = SlipHold;
    type Input = Inputs;
    fn active(&self) -> usize {
        self.model().moving_states()
    }
    fn indicator_span(&self, _i: usize) -> (usize, usize) {
        (0, self.active())
    }
    fn holds(&self, s: &State<AXIS_STATES, 1>, at: &Inputs) -> [SlipHold; 1] {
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
        self.model()
            .event_indicator(i, t, y, at.axes[self.i], &d[0], &holds[0])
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
    fn next_scheduled_event(&self, d: &[AxisDiscrete; 1]) -> Option<f64> {
        self.model().next_valve_transition(&d[0])
    }
    fn next_indicator_kink(&self, t: f64) -> f64 {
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

/// Axis `i` of a wrist state.
pub(super) fn axis_part(state: &WristState, i: usize) -> State<AXIS_STATES, 1> {
    State {
        y: *axis_slice(&state.y, i),
        discrete: [state.discrete[i]],
    }
}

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
