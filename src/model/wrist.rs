//! The two-axis wrist: two independent axes (x and y), each with its own parameters, sharing
//! the supply and the atmosphere. The paper couples nothing else between the axes.

use super::axis::{AxisDiscrete, AxisInput, AxisModel, AxisSignals, AxisState, AXIS_STATES};
use super::params::WristParams;

/// Number of axes.
pub const AXES: usize = 2;
/// Number of continuous states of the wrist.
pub const STATES: usize = AXES * AXIS_STATES;

/// Continuous state: axis x in `[0..5]`, axis y in `[5..10]` (layout of `axis.rs`).
pub type ContinuousState = [f64; STATES];

/// Inputs of the wrist, per axis (index 0 = x, 1 = y).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inputs {
    pub axes: [AxisInput; AXES],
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
pub fn axis_slice(y: &ContinuousState, i: usize) -> &AxisState {
    y[i * AXIS_STATES..(i + 1) * AXIS_STATES]
        .try_into()
        .expect("axis slice has AXIS_STATES elements")
}

#[inline]
fn axis_slice_mut(y: &mut ContinuousState, i: usize) -> &mut AxisState {
    (&mut y[i * AXIS_STATES..(i + 1) * AXIS_STATES])
        .try_into()
        .expect("axis slice has AXIS_STATES elements")
}

/// The wrist model for one parameter set.
#[derive(Debug, Clone, PartialEq)]
pub struct Wrist {
    pub params: WristParams,
    pub axes: [AxisModel; AXES],
}

impl Wrist {
    pub fn new(params: WristParams) -> Self {
        let axis = |p| {
            AxisModel::new(
                p,
                &params.gas,
                params.supply_pressure,
                params.atmospheric_pressure,
            )
        };
        Self {
            axes: [axis(&params.x), axis(&params.y)],
            params,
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
        for (i, axis) in self.axes.iter().enumerate() {
            let mut da = [0.0; AXIS_STATES];
            axis.derivatives(axis_slice(y, i), &discrete[i], inputs.axes[i], &mut da);
            axis_slice_mut(dy, i).copy_from_slice(&da);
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
