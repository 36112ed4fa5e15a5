//! What the event loop needs from the system it integrates ([`EventModel`]) and the
//! state it carries.

use super::*;

/// Continuous and discrete state of a system of `N` states and `A` axes.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct State<const N: usize, const A: usize> {
    #[serde(with = "dopri::array")]
    pub(super) y: [f64; N],
    #[serde(with = "dopri::array")]
    pub(super) discrete: [AxisDiscrete; A],
}

/// What the event loop needs from the system it integrates (`N` continuous states, `M`
/// event indicators, `A` axes): the model's functions of the same names, on this system's
/// part of the wrist. Two systems: the whole wrist (the axes coupled through the supply
/// volume under `supply_dynamics`) and one axis alone (otherwise the axes are independent,
/// and each is integrated with its own steps, so the events of one do not cut the steps
/// of the other).
pub(super) trait EventModel<const N: usize, const M: usize, const A: usize> {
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
