//! The wrist as the event loop's system: the whole wrist (the axes coupled through the
//! supply volume under `supply_dynamics`) and one axis alone.

use super::*;

pub(super) fn wrist_state(s: &State<STATES, AXES>) -> WristState {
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

/// Axis `i` of a wrist state.
pub(super) fn axis_part(state: &WristState, i: usize) -> State<AXIS_STATES, 1> {
    State {
        y: *axis_slice(&state.y, i),
        discrete: [state.discrete[i]],
    }
}
