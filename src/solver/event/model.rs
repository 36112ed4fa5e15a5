//! What the event loop needs from the system it integrates ([`EventModel`]) and the
//! state it carries. Nothing here is the wrist's: its implementation is `wrist.rs`, and
//! the tests of this folder integrate a bouncing ball.

use super::*;

/// Continuous and discrete state of a system of `N` states and `A` parts, each part with
/// its discrete state `D`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(bound(
    serialize = "D: serde::Serialize",
    deserialize = "D: serde::de::DeserializeOwned"
))]
pub(super) struct State<const N: usize, const A: usize, D = AxisDiscrete> {
    #[serde(with = "dopri::array")]
    pub(super) y: [f64; N],
    #[serde(with = "dopri::array")]
    pub(super) discrete: [D; A],
}

/// What the event loop needs from the system it integrates (`N` continuous states, `M`
/// event indicators, `A` parts with a discrete state each). For the wrist (`wrist.rs`) the
/// model's functions of the same names, on two systems: the whole wrist (the axes coupled
/// through the supply volume under `supply_dynamics`) and one axis alone (otherwise the
/// axes are independent, and each is integrated with its own steps, so the events of one
/// do not cut the steps of the other).
pub(super) trait EventModel<const N: usize, const M: usize, const A: usize> {
    /// A part's discrete state (the wrist: an axis's valves, friction mode, comparator).
    type Discrete: Copy + PartialEq + Default;
    /// The branch of a part's right-hand side held over a step (the wrist: the friction
    /// law's branch, `SlipHold`); leaving it is an event.
    type Hold: Copy + PartialEq + Default;
    /// The inputs at one time.
    type Input;
    /// Components `[0, active)` are integrated; the others have zero derivative and are
    /// carried along (the states of the effects that are off).
    fn active(&self) -> usize;
    /// The components event indicator `i` reads.
    fn indicator_span(&self, i: usize) -> (usize, usize);
    /// The branches the right-hand side holds from state `s` on.
    fn holds(&self, s: &State<N, A, Self::Discrete>, at: &Self::Input) -> [Self::Hold; A];
    fn derivatives_held(
        &self,
        y: &[f64; N],
        d: &[Self::Discrete; A],
        at: &Self::Input,
        holds: &[Self::Hold; A],
        dy: &mut [f64; N],
    );
    fn event_indicators(
        &self,
        t: f64,
        y: &[f64; N],
        d: &[Self::Discrete; A],
        at: &Self::Input,
        holds: &[Self::Hold; A],
    ) -> [f64; M];
    #[allow(clippy::too_many_arguments)]
    fn event_indicator(
        &self,
        i: usize,
        t: f64,
        y: &[f64; N],
        d: &[Self::Discrete; A],
        at: &Self::Input,
        holds: &[Self::Hold; A],
    ) -> f64;
    /// Whether an event of indicator `i` may change the right-hand side (the step then
    /// ends there); one that does not (the wrist's comparator) is applied where it lies.
    fn switches_dynamics(i: usize) -> bool;
    /// The discrete updates at a state event (every indicator that crossed).
    fn apply_events(
        &self,
        t: f64,
        s: &mut State<N, A, Self::Discrete>,
        at: &Self::Input,
        holds: &[Self::Hold; A],
    );
    /// The discrete updates due at `t` (a restart, an input change).
    fn update_discrete(&self, t: f64, s: &mut State<N, A, Self::Discrete>, at: &Self::Input);
    fn same_dynamics(
        &self,
        a: &State<N, A, Self::Discrete>,
        b: &State<N, A, Self::Discrete>,
    ) -> bool;
    /// The next time event the discrete state has scheduled (the wrist: a spool movement).
    fn next_scheduled_event(&self, d: &[Self::Discrete; A]) -> Option<f64>;
    /// The first instant after `t` where the indicators' explicit time dependence is not
    /// smooth (the wrist: a corner of the triangular carrier); the root search samples
    /// there. `f64::INFINITY`: none.
    fn next_indicator_kink(&self, t: f64) -> f64;
    /// Moves an interpolated state back into the model's domain.
    fn confine(&self, y: &mut [f64; N]);
    /// The scales of the error norm per component.
    fn state_scales(&self) -> [f64; N];
}
