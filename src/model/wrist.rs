//! The two-axis wrist: two independent axes (x and y), each with its own parameters, sharing
//! the supply and the atmosphere. The paper couples nothing else between the axes; the
//! optional `supply_dynamics` effect (issue 4, `supply.rs`) couples them through the supply
//! volume they share.

use super::axis::{
    AxisDiscrete, AxisInput, AxisModel, AxisSignals, AxisState, SlipHold, AXIS_STATES,
};
use super::dual::Real;
use super::orifice::OrificeLaw;
use super::params::WristParams;
use super::supply::Supply;

/// Number of axes.
pub const AXES: usize = 2;
/// Number of continuous states of the wrist.
pub const STATES: usize = AXES * AXIS_STATES + 1;
/// Index of the supply pressure (Pa) in the wrist state, after the axes; it stays at Ps
/// unless `supply_dynamics` is on.
pub const SUPPLY: usize = AXES * AXIS_STATES;

/// Continuous state: axis x in `[0..AXIS_STATES]`, axis y in
/// `[AXIS_STATES..2 AXIS_STATES]` (layout of `axis/mod.rs`), then the supply pressure at
/// [`SUPPLY`].
pub type ContinuousState = [f64; STATES];

/// Inputs of the wrist, per axis (index 0 = x, 1 = y), in the model's scalar.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Inputs<S = f64> {
    pub axes: [AxisInput<S>; AXES],
}

/// Full state: continuous and discrete. Plain data, so a snapshot is a copy.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WristState {
    pub y: ContinuousState,
    pub discrete: [AxisDiscrete; AXES],
}

impl WristState {
    /// The continuous state of axis `i`.
    #[inline]
    pub fn axis(&self, i: usize) -> &AxisState {
        axis_slice(&self.y, i)
    }
}

/// The continuous state of axis `i` within a wrist state vector.
#[inline]
pub fn axis_slice<S>(y: &[S; STATES], i: usize) -> &[S; AXIS_STATES] {
    y[i * AXIS_STATES..(i + 1) * AXIS_STATES]
        .try_into()
        .expect("axis slice has AXIS_STATES elements")
}

#[inline]
fn axis_slice_mut<S>(y: &mut [S; STATES], i: usize) -> &mut [S; AXIS_STATES] {
    (&mut y[i * AXIS_STATES..(i + 1) * AXIS_STATES])
        .try_into()
        .expect("axis slice has AXIS_STATES elements")
}

/// The wrist model for one parameter set.
#[derive(Debug, Clone, PartialEq)]
pub struct Wrist {
    pub params: WristParams,
    pub axes: [AxisModel; AXES],
    pub supply: Supply,
}

impl Wrist {
    pub fn new(params: WristParams) -> Self {
        let gas = &params.gas;
        let orifice = OrificeLaw::new(gas);
        let axis = |p| {
            AxisModel::new(
                p,
                gas,
                orifice,
                params.supply_pressure,
                params.atmospheric_pressure,
            )
        };
        let supply = Supply::new(
            params.supply_pressure,
            params.supply_volume,
            params.supply_orifice_area,
            params.supply_regulator_conductance,
            gas.heat_capacity_ratio * gas.gas_constant * gas.supply_temperature,
            orifice,
        );
        Self {
            axes: [axis(&params.x), axis(&params.y)],
            params,
            supply,
        }
    }

    /// Initial state at `t0` for the inputs at `t0` (see `AxisModel::initial_state`).
    pub fn initial_state(&self, t0: f64, inputs: &Inputs) -> WristState {
        let mut y = [0.0; STATES];
        let mut discrete = [AxisDiscrete::default(); AXES];
        for (i, axis) in self.axes.iter().enumerate() {
            let (ya, da) = axis.initial_state(t0, inputs.axes[i]);
            axis_slice_mut(&mut y, i).copy_from_slice(&ya);
            discrete[i] = da;
        }
        y[SUPPLY] = self.params.supply_pressure;
        WristState { y, discrete }
    }

    /// Right-hand side with the discrete state held.
    #[inline]
    pub fn derivatives(
        &self,
        y: &ContinuousState,
        discrete: &[AxisDiscrete; AXES],
        inputs: &Inputs,
        dy: &mut ContinuousState,
    ) {
        let supply = self.supply_pressure_of(y);
        let mut drawn = 0.0;
        for (i, axis) in self.axes.iter().enumerate() {
            let input = inputs.axes[i];
            let da = axis_slice_mut(dy, i);
            drawn += axis.derivatives_supplied(axis_slice(y, i), &discrete[i], input, supply, da);
        }
        dy[SUPPLY] = if self.supply.is_dynamic() {
            self.supply.pressure_rate(y[SUPPLY], drawn)
        } else {
            0.0
        };
    }

    /// The pressure at the valves' supply ports, Pa: Ps, or the supply volume's pressure
    /// under `supply_dynamics`.
    #[inline]
    pub fn supply_pressure_of<S: Real>(&self, y: &[S; STATES]) -> S {
        if self.supply.is_dynamic() {
            y[SUPPLY]
        } else {
            S::constant(self.params.supply_pressure)
        }
    }

    /// Discrete updates at the instant `t`, in causal order: spools due move, a stuck piston
    /// that is driven hard enough breaks loose, the comparator is sampled and commands the
    /// valves. Returns whether anything changed.
    pub fn update_discrete(&self, t: f64, state: &mut WristState, inputs: &Inputs) -> bool {
        let mut changed = false;
        for (i, axis) in self.axes.iter().enumerate() {
            let y = *axis_slice(&state.y, i);
            let d = &mut state.discrete[i];
            let input = inputs.axes[i];
            changed |= axis.advance_valves(t, d);
            changed |= axis.release_if_driven(&y, input, d);
            changed |= axis.sample_comparator(t, &y, input, d);
        }
        changed
    }

    /// End stops and sticking after a continuous step from `y_before`.
    pub fn settle_after_step(
        &self,
        y_before: &ContinuousState,
        state: &mut WristState,
        inputs: &Inputs,
    ) -> bool {
        let mut changed = false;
        for (i, axis) in self.axes.iter().enumerate() {
            let v_before = axis_slice(y_before, i)[super::axis::V];
            let d = &mut state.discrete[i];
            changed |= axis.settle_after_step(
                v_before,
                axis_slice_mut(&mut state.y, i),
                inputs.axes[i],
                d,
            );
        }
        changed
    }

    /// Non-state signals of each axis.
    pub fn signals(&self, state: &WristState, inputs: &Inputs) -> [AxisSignals; AXES] {
        std::array::from_fn(|i| {
            self.axes[i].signals(state.axis(i), &state.discrete[i], inputs.axes[i])
        })
    }

    /// Earliest spool movement under way on any axis.
    pub fn next_valve_transition(&self, state: &WristState) -> Option<f64> {
        self.axes
            .iter()
            .zip(&state.discrete)
            .filter_map(|(axis, d)| axis.next_valve_transition(d))
            .reduce(f64::min)
    }
}

/// Number of event indicators of the wrist.
pub const INDICATORS: usize = AXES * super::axis::AXIS_INDICATORS;

/// What an event-accurate solver needs from the wrist (see the axis methods of the same
/// names): per-axis indicators, carrier kinks, state scales and the updates at an event.
impl Wrist {
    /// Friction branch of each axis at the start of a step.
    pub fn slip_holds(&self, state: &WristState, inputs: &Inputs) -> [SlipHold; AXES] {
        std::array::from_fn(|i| self.axes[i].slip_hold(state.axis(i), inputs.axes[i]))
    }

    /// Right-hand side with the discrete state and the friction branches held: the model's
    /// `derivatives` (every effect that is on included), with the sliding acceleration of
    /// each axis taken on its held branch of the Fig. 4 law.
    /// In the scalar `S`: `f64`, or a dual number for a directional derivative. Inlined into
    /// its callers, as it was before it was generic: 2 % fewer instructions per evaluation
    /// than an outlined copy (`wrist bench --rhs-only` under callgrind).
    #[inline(always)]
    pub fn derivatives_held<S: Real>(
        &self,
        y: &[S; STATES],
        discrete: &[AxisDiscrete; AXES],
        inputs: &Inputs<S>,
        holds: &[SlipHold; AXES],
        dy: &mut [S; STATES],
    ) {
        let supply = self.supply_pressure_of(y);
        let mut drawn = S::constant(0.0);
        for (i, axis) in self.axes.iter().enumerate() {
            let da = axis_slice_mut(dy, i);
            let (ya, input) = (axis_slice(y, i), inputs.axes[i]);
            drawn = drawn + axis.derivatives_held(ya, &discrete[i], input, supply, &holds[i], da);
        }
        dy[SUPPLY] = if self.supply.is_dynamic() {
            self.supply.pressure_rate(y[SUPPLY], drawn)
        } else {
            S::constant(0.0)
        };
    }

    /// Event indicators of both axes, axis x first; an event is where one falls below zero.
    pub fn event_indicators(
        &self,
        t: f64,
        y: &ContinuousState,
        discrete: &[AxisDiscrete; AXES],
        inputs: &Inputs,
        holds: &[SlipHold; AXES],
    ) -> [f64; INDICATORS] {
        let mut g = [0.0; INDICATORS];
        for (i, axis) in self.axes.iter().enumerate() {
            let ga =
                axis.event_indicators(t, axis_slice(y, i), inputs.axes[i], &discrete[i], &holds[i]);
            g[i * ga.len()..(i + 1) * ga.len()].copy_from_slice(&ga);
        }
        g
    }

    /// Wrist indicator `i` alone (what `event_indicators` returns at `i`), for root
    /// finding: only its axis is evaluated.
    pub fn event_indicator(
        &self,
        i: usize,
        t: f64,
        y: &ContinuousState,
        discrete: &[AxisDiscrete; AXES],
        inputs: &Inputs,
        holds: &[SlipHold; AXES],
    ) -> f64 {
        let n = super::axis::AXIS_INDICATORS;
        let a = i / n;
        self.axes[a].event_indicator(
            i % n,
            t,
            axis_slice(y, a),
            inputs.axes[a],
            &discrete[a],
            &holds[a],
        )
    }

    /// Every discrete update at an event at `t`: the piston's (stick, slip, end stop) with
    /// the friction branches of the step that led here, then `update_discrete` (spools due,
    /// comparator). Returns whether anything changed.
    pub fn apply_events(
        &self,
        t: f64,
        state: &mut WristState,
        inputs: &Inputs,
        holds: &[SlipHold; AXES],
    ) -> bool {
        let mut changed = false;
        for (i, axis) in self.axes.iter().enumerate() {
            changed |= axis.apply_motion_event(
                axis_slice_mut(&mut state.y, i),
                inputs.axes[i],
                &mut state.discrete[i],
                &holds[i],
            );
        }
        self.update_discrete(t, state, inputs) || changed
    }

    /// Whether the event of wrist indicator `i` changes the right-hand side at once
    /// (`axis::INDICATOR_SWITCHES_DYNAMICS`).
    pub fn indicator_switches_dynamics(i: usize) -> bool {
        super::axis::INDICATOR_SWITCHES_DYNAMICS[i % super::axis::AXIS_INDICATORS]
    }

    /// The first carrier kink of either axis strictly after `t`.
    pub fn next_carrier_kink(&self, t: f64) -> f64 {
        self.axes
            .iter()
            .map(|a| a.next_carrier_kink(t))
            .fold(f64::INFINITY, f64::min)
    }

    /// Brings an interpolated state back into the stroke: between a solver's steps the
    /// piston position is read from an interpolant, which may pass an end stop by its
    /// (tolerated) error while the integrated solution does not.
    pub fn confine(&self, y: &mut ContinuousState) {
        for (i, axis) in self.axes.iter().enumerate() {
            let h = axis.piston.half_stroke;
            let x = &mut y[i * AXIS_STATES + super::axis::X];
            *x = x.clamp(-h, h);
        }
    }

    /// Nominal magnitude of every state (for absolute tolerances); the supply's is Ps.
    pub fn state_scales(&self) -> ContinuousState {
        let mut s = [0.0; STATES];
        for (i, axis) in self.axes.iter().enumerate() {
            axis_slice_mut(&mut s, i).copy_from_slice(&axis.state_scales());
        }
        s[SUPPLY] = self.params.supply_pressure;
        s
    }

    /// Whether the right-hand side is the same in both states: same continuous state and,
    /// per axis, the same spool positions and stick/slip mode (what the comparator and the
    /// pending spool movements hold matters only at their own events). An event that
    /// changes nothing here (a comparator crossing) need not restart the integration.
    pub fn same_dynamics(&self, a: &WristState, b: &WristState) -> bool {
        a.y == b.y
            && a.discrete.iter().zip(&b.discrete).all(|(p, q)| {
                p.valve1.open == q.valve1.open && p.valve2.open == q.valve2.open && p.mode == q.mode
            })
    }
}
