//! One axis of the wrist: PI controller (eq. 1), PWM modulator (eqs. 2-3), two 3-way valves
//! with delays, two orifice paths (eq. 8), two chambers (eq. 7) and the piston (eq. 9).
//!
//! The continuous state of an axis is `[x, v, P1, P2, I]` (see the index constants); the
//! discrete state (comparator output, spools, stick mode) is [`AxisDiscrete`]. Derivatives
//! hold the discrete state fixed; the solver calls the discrete updates at the instants the
//! discrete state may change.

use super::chamber;
use super::controller::PiController;
use super::friction::FrictionLaw;
use super::orifice::OrificeLaw;
use super::params::{AxisParams, Gas};
use super::piston::{Mode, Piston};
use super::pwm;
use super::valve::Valve;

/// Number of continuous states of one axis.
pub const AXIS_STATES: usize = 5;
/// Index of the position x (m).
pub const X: usize = 0;
/// Index of the velocity v (m/s).
pub const V: usize = 1;
/// Index of the chamber 1 pressure (Pa).
pub const P1: usize = 2;
/// Index of the chamber 2 pressure (Pa).
pub const P2: usize = 3;
/// Index of the PI integral `integral Ks (xd - x) dt` (V s).
pub const INTEGRAL: usize = 4;

/// Continuous state of one axis.
pub type AxisState = [f64; AXIS_STATES];

/// What the outside world applies to an axis.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisInput {
    /// Reference position x_d, m.
    pub reference: f64,
    /// External load F_l of eq. (9), N, positive pushes towards +x.
    pub load: f64,
}

/// Discrete state of one axis: plain data, copied by value.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct AxisDiscrete {
    /// Comparator output S1 (eq. 3): true is +1 (valve 1 commanded on, valve 2 off).
    pub s1: bool,
    pub valve1: Valve,
    pub valve2: Valve,
    pub mode: Mode,
}

/// Signals of an axis that are not states, for outputs and analysis.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisSignals {
    /// Control input u of eq. (1), V.
    pub control: f64,
    /// Mass flows into chambers 1 and 2, kg/s.
    pub mass_flow1: f64,
    pub mass_flow2: f64,
    /// Friction force acting on the piston (against the motion), N.
    pub friction: f64,
}

/// One axis with its constants precomputed from [`AxisParams`]: built once per parameter
/// set, so the right-hand side converts nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisModel {
    pub piston: Piston,
    pub controller: PiController,
    orifice: OrificeLaw,
    orifice_area: f64,
    dead_volume: f64,
    k: f64,
    k_r_ts: f64,
    supply_pressure: f64,
    atmospheric_pressure: f64,
    carrier_amplitude: f64,
    carrier_frequency: f64,
    tau_on: f64,
    tau_off: f64,
    p1_initial: f64,
    p2_initial: f64,
}

impl AxisModel {
    pub fn new(p: &AxisParams, gas: &Gas, supply_pressure: f64, atmospheric_pressure: f64) -> Self {
        Self {
            piston: Piston {
                mass: p.mass,
                area: p.piston_area,
                viscous: p.viscous_friction,
                half_stroke: 0.5 * p.stroke,
                friction: FrictionLaw {
                    coulomb: p.coulomb_friction,
                    stiction: p.stiction_friction,
                    decay_rate: p.stribeck_rate,
                    plateau_velocity: p.stribeck_velocity,
                },
            },
            controller: PiController {
                kp: p.kp,
                ki: p.ki,
                tau_i: p.tau_i,
                sensor_gain: p.sensor_gain,
            },
            orifice: OrificeLaw::new(gas),
            orifice_area: p.orifice_area,
            dead_volume: p.dead_volume,
            k: gas.heat_capacity_ratio,
            k_r_ts: gas.heat_capacity_ratio * gas.gas_constant * gas.supply_temperature,
            supply_pressure,
            atmospheric_pressure,
            carrier_amplitude: p.carrier_amplitude,
            carrier_frequency: p.carrier_frequency,
            tau_on: p.valve_delay_on,
            tau_off: p.valve_delay_off,
            p1_initial: p.p1_initial,
            p2_initial: p.p2_initial,
        }
    }

    /// Initial state: x at the reference, at rest, chambers at their initial pressures, PI
    /// integral zero, valves settled in the state the comparator asks for at `t0`.
    pub fn initial_state(&self, t0: f64, input: AxisInput) -> (AxisState, AxisDiscrete) {
        let x0 = input
            .reference
            .clamp(-self.piston.half_stroke, self.piston.half_stroke);
        let y = [x0, 0.0, self.p1_initial, self.p2_initial, 0.0];
        let s1 = pwm::s1(self.control(&y, input), self.carrier(t0));
        let mut discrete = AxisDiscrete {
            s1,
            valve1: Valve::settled(s1),
            valve2: Valve::settled(!s1),
            mode: Mode::Slip,
        };
        if self.piston.sticks(0.0, 0.0, self.drive(&y, input)) {
            discrete.mode = Mode::Stick;
        }
        (y, discrete)
    }

    /// Carrier E(t) of eq. (2), V.
    #[inline]
    pub fn carrier(&self, t: f64) -> f64 {
        pwm::carrier(t, self.carrier_amplitude, self.carrier_frequency)
    }

    /// Control input u of eq. (1), V.
    #[inline]
    pub fn control(&self, y: &AxisState, input: AxisInput) -> f64 {
        self.controller.output(input.reference, y[X], y[INTEGRAL])
    }

    /// Driving force `A (P1 - P2) + Fl` of eq. (9), N.
    #[inline]
    pub fn drive(&self, y: &AxisState, input: AxisInput) -> f64 {
        self.piston.drive(y[P1], y[P2], input.load)
    }

    /// Mass flow into a chamber at pressure `p` through its valve (eq. 8): from the supply
    /// when the valve is open, from the atmosphere (negative: exhaust) when it is closed.
    #[inline]
    fn chamber_inflow(&self, valve_open: bool, p: f64) -> f64 {
        let source = if valve_open {
            self.supply_pressure
        } else {
            self.atmospheric_pressure
        };
        self.orifice.mass_flow(self.orifice_area, source, p)
    }

    /// Right-hand side of the axis with the discrete state held: eqs. (1), (7), (8), (9).
    #[inline]
    pub fn derivatives(
        &self,
        y: &AxisState,
        d: &AxisDiscrete,
        input: AxisInput,
        dy: &mut AxisState,
    ) {
        let (x, v) = (y[X], y[V]);
        let (acceleration, velocity) = match d.mode {
            Mode::Stick => (0.0, 0.0),
            Mode::Slip => (self.piston.acceleration(v, self.drive(y, input)), v),
        };
        let area = self.piston.area;
        let m1 = self.chamber_inflow(d.valve1.open, y[P1]);
        let m2 = self.chamber_inflow(d.valve2.open, y[P2]);
        let v1 = chamber::volume(self.dead_volume, area, 1.0, x);
        let v2 = chamber::volume(self.dead_volume, area, -1.0, x);
        dy[X] = velocity;
        dy[V] = acceleration;
        dy[P1] = chamber::pressure_rate(self.k, self.k_r_ts, y[P1], v1, area * velocity, m1);
        dy[P2] = chamber::pressure_rate(self.k, self.k_r_ts, y[P2], v2, -area * velocity, m2);
        dy[INTEGRAL] = self.controller.integral_rate(input.reference, x);
    }

    /// Applies the spool movements due at or before `t`. Returns whether a spool moved.
    pub fn advance_valves(&self, t: f64, d: &mut AxisDiscrete) -> bool {
        let moved1 = d.valve1.advance(t);
        let moved2 = d.valve2.advance(t);
        moved1 || moved2
    }

    /// Samples the comparator of eq. (3) at `t` and commands the valves (S2 = -S1).
    /// Returns whether S1 changed.
    pub fn sample_comparator(
        &self,
        t: f64,
        y: &AxisState,
        input: AxisInput,
        d: &mut AxisDiscrete,
    ) -> bool {
        let s1 = pwm::s1(self.control(y, input), self.carrier(t));
        if s1 == d.s1 {
            return false;
        }
        d.s1 = s1;
        d.valve1.command(t, s1, self.tau_on, self.tau_off);
        d.valve2.command(t, !s1, self.tau_on, self.tau_off);
        true
    }

    /// Stick -> slip when the driving force exceeds the breakaway force. Returns whether the
    /// mode changed.
    pub fn release_if_driven(&self, y: &AxisState, input: AxisInput, d: &mut AxisDiscrete) -> bool {
        if d.mode == Mode::Stick && self.piston.breaks_loose(y[X], self.drive(y, input)) {
            d.mode = Mode::Slip;
            return true;
        }
        false
    }

    /// After a step from `v_before`: an end stop reached is an inelastic impact, and a
    /// velocity that passed through zero under a force static friction can hold sticks.
    /// Returns whether the mode changed.
    pub fn settle_after_step(
        &self,
        v_before: f64,
        y: &mut AxisState,
        input: AxisInput,
        d: &mut AxisDiscrete,
    ) -> bool {
        if d.mode == Mode::Stick {
            return false;
        }
        let h = self.piston.half_stroke;
        if y[X].abs() >= h {
            y[X] = y[X].clamp(-h, h);
            y[V] = 0.0;
            d.mode = Mode::Stick;
            return true;
        }
        if self.piston.sticks(v_before, y[V], self.drive(y, input)) {
            y[V] = 0.0;
            d.mode = Mode::Stick;
            return true;
        }
        false
    }

    /// Signals that are not states: control input, mass flows, friction force.
    pub fn signals(&self, y: &AxisState, d: &AxisDiscrete, input: AxisInput) -> AxisSignals {
        let drive = self.drive(y, input);
        let friction = match d.mode {
            // Static friction holds whatever drives the piston, up to the stop's reaction.
            Mode::Stick => drive.clamp(
                -self.piston.friction.breakaway(),
                self.piston.friction.breakaway(),
            ),
            Mode::Slip => self.piston.friction.sliding_force(y[V], drive),
        };
        AxisSignals {
            control: self.control(y, input),
            mass_flow1: self.chamber_inflow(d.valve1.open, y[P1]),
            mass_flow2: self.chamber_inflow(d.valve2.open, y[P2]),
            friction,
        }
    }

    /// Earliest spool movement under way, if any (a time event).
    pub fn next_valve_transition(&self, d: &AxisDiscrete) -> Option<f64> {
        match (d.valve1.next_transition(), d.valve2.next_transition()) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }
}
