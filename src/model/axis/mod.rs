//! One axis of the wrist: PI controller (eq. 1), PWM modulator (eqs. 2-3), two 3-way valves
//! with delays, two orifice paths (eq. 8), two chambers (eq. 7) and the piston (eq. 9).
//!
//! The continuous state of an axis is `[x, v, P1, P2, I, x_s, x_f, Pt1, Pt2, xi1, xi2, T1,
//! T2]` (see the index constants): the paper's five states, then the states of the optional
//! effects (issue 4), which keep their initial values while their effect is off: the sensor
//! reading and its filter stage (`sensor_lag`), the line pressures (`tube_dynamics`), the spool openings
//! (`valve_dynamics`) and the chamber temperatures (`heat_transfer`, wall form). The discrete state (comparator output, spools, stick mode) is
//! [`AxisDiscrete`]. Derivatives hold the discrete state fixed; the solver calls the
//! discrete updates at the instants the discrete state may change.
//!
//! Here: the state layout, the axis's parameters precomputed, its controller, drive and
//! signals. The right-hand side is in `rhs.rs`, the discrete updates in `discrete.rs`, the
//! event interface (indicators, held friction branches, carrier kinks) in `events.rs`.

use super::chamber;
use super::controller::PiController;
use super::dual::Real;
use super::effects::AxisEffects;
use super::friction::{self, FrictionLaw};
use super::orifice::OrificeLaw;
use super::params::{AxisParams, Gas};
use super::piston::{Mode, Piston};
use super::sensor::Reading;
use super::valve::Valve;
use super::{heat_transfer, leakage, load, pwm, sensor, spool};

mod discrete;
mod events;
mod rhs;

pub use events::{SlipHold, AXIS_INDICATORS, INDICATOR_SWITCHES_DYNAMICS};

/// Number of continuous states of one axis.
pub const AXIS_STATES: usize = 13;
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
/// Index of the gap sensor reading x_s (m), effect `sensor_lag` (`sensor.rs`).
pub const SENSOR: usize = 5;
/// Index of the sensor's filter stage x_f (m), effect `sensor_lag`, second-order form
/// (`sensor.rs`).
pub const SENSOR_FILTER: usize = 6;
/// Index of the pressure in the line to chamber 1 (Pa), effect `tube_dynamics` (`tube.rs`).
pub const LINE1: usize = 7;
/// Index of the pressure in the line to chamber 2 (Pa).
pub const LINE2: usize = 8;
/// Index of the opening of valve 1's spool (0..1), effect `valve_dynamics` (`spool.rs`).
pub const SPOOL1: usize = 9;
/// Index of the opening of valve 2's spool (0..1).
pub const SPOOL2: usize = 10;
/// Index of the air temperature of chamber 1 (K), effect `heat_transfer` (wall form).
pub const T1: usize = 11;
/// Index of the air temperature of chamber 2 (K).
pub const T2: usize = 12;

/// Continuous state of one axis.
pub type AxisState = [f64; AXIS_STATES];

/// What the outside world applies to an axis, in the model's scalar (`f64`, or a dual
/// number for derivatives with respect to the inputs).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct AxisInput<S = f64> {
    /// Reference position x_d, m.
    pub reference: S,
    /// External load F_l of eq. (9), N, positive pushes towards +x.
    pub load: S,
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
    /// Mass flows through valves 1 and 2 into their ports with the supply at Ps, kg/s (the
    /// flows of the optional effects, leaks, lines, spool travel, supply sag, are not in
    /// them).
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
    /// The sensor's reading of the position it senses (`sensor.rs`).
    pub reading: Reading,
    orifice: OrificeLaw,
    orifice_area: f64,
    dead_volume: f64,
    k: f64,
    k_r_ts: f64,
    /// `n R Ts` of the air let in and of the air let out of a chamber: `k_r_ts` both,
    /// unless the charging/discharging form of `heat_transfer` gives them their own.
    flow_r_ts: [f64; 2],
    gas_constant: f64,
    temperature: f64,
    supply_pressure: f64,
    atmospheric_pressure: f64,
    carrier_amplitude: f64,
    carrier_frequency: f64,
    tau_on: f64,
    tau_off: f64,
    p1_initial: f64,
    p2_initial: f64,
    pub effects: AxisEffects,
}

impl AxisModel {
    /// The axis of `p`, its valves' flow by `orifice` (eq. 8 for `gas`, made once for the
    /// wrist).
    pub fn new(
        p: &AxisParams,
        gas: &Gas,
        orifice: OrificeLaw,
        supply_pressure: f64,
        atmospheric_pressure: f64,
    ) -> Self {
        // Effect `heat_transfer`: a polytropic exponent replaces k in eq. (7), once, here.
        let n = heat_transfer::exponent(p.polytropic_exponent, gas.heat_capacity_ratio);
        let n_r_ts = n * gas.gas_constant * gas.supply_temperature;
        let flow_r_ts = [p.charging_exponent, p.discharging_exponent]
            .map(|e| heat_transfer::exponent(e, n) * gas.gas_constant * gas.supply_temperature);
        let effects = AxisEffects::new(p, n_r_ts);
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
            reading: Reading {
                scale: p.sensor_scale,
                offset: p.sensor_offset,
            },
            orifice,
            orifice_area: p.orifice_area,
            // V0 of the chamber itself: V0 less the line volume when the line is modelled.
            dead_volume: p.dead_volume - effects.line.map_or(0.0, |line| line.volume),
            k: n,
            k_r_ts: n_r_ts,
            flow_r_ts,
            gas_constant: gas.gas_constant,
            temperature: gas.supply_temperature,
            supply_pressure,
            atmospheric_pressure,
            carrier_amplitude: p.carrier_amplitude,
            carrier_frequency: p.carrier_frequency,
            tau_on: p.valve_delay_on,
            tau_off: p.valve_delay_off,
            p1_initial: p.p1_initial,
            p2_initial: p.p2_initial,
            effects,
        }
    }

    /// Initial state: x at the reference, at rest, chambers at their initial pressures, PI
    /// integral zero, valves settled in the state the comparator asks for at `t0`.
    pub fn initial_state(&self, t0: f64, input: AxisInput) -> (AxisState, AxisDiscrete) {
        let x0 = self
            .reading
            .position(input.reference)
            .clamp(-self.piston.half_stroke, self.piston.half_stroke);
        let (p1, p2) = (self.p1_initial, self.p2_initial);
        let ts = self.temperature;
        let mut y = [x0, 0.0, p1, p2, 0.0, x0, x0, p1, p2, 0.0, 0.0, ts, ts];
        let s1 = pwm::s1(self.control(&y, input), self.carrier(t0));
        y[SPOOL1] = f64::from(u8::from(s1));
        y[SPOOL2] = f64::from(u8::from(!s1));
        let mut discrete = AxisDiscrete {
            s1,
            valve1: Valve::settled(s1),
            valve2: Valve::settled(!s1),
            mode: Mode::Slip,
        };
        if self.piston_at(&y).sticks(0.0, 0.0, self.drive(&y, input)) {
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
        self.controller
            .output(input.reference, self.sensed_position(y), y[INTEGRAL])
    }

    /// The position the gap sensor reports and the PI controller sees, m: the reading
    /// ([`Reading`]) of x itself, or of the lagging x_s under `sensor_lag`.
    #[inline]
    pub fn sensed_position<S: Real>(&self, y: &[S; AXIS_STATES]) -> S {
        let sensed = if self.effects.sensor_time_constant > 0.0 {
            y[SENSOR]
        } else {
            y[X]
        };
        self.reading.of(sensed)
    }

    /// Driving force `A (P1 - P2) + Fl` of eq. (9), N (with `constant_load` in Fl).
    #[inline]
    pub fn drive<S: Real>(&self, y: &[S; AXIS_STATES], input: AxisInput<S>) -> S {
        let e = &self.effects;
        let load = load::total(input.load, e.constant_load, e.load_stiffness, y[X]);
        self.piston.drive(y[P1], y[P2], load)
    }

    /// The piston with the friction of the chamber pressures in `y`: the paper's, or the
    /// pressure-loaded one under `pressure_dependent_friction`.
    #[inline(always)]
    pub fn piston_at(&self, y: &AxisState) -> Piston {
        Piston {
            friction: self.friction_at(y),
            ..self.piston
        }
    }

    /// The Fig. 4 friction law at the chamber pressures in `y` (see `piston_at`).
    #[inline(always)]
    pub fn friction_at<S: Real>(&self, y: &[S; AXIS_STATES]) -> FrictionLaw<S> {
        let c = self.effects.friction_pressure_coefficient;
        let s = self.effects.stiction_pressure_coefficient;
        if c == 0.0 && s == 0.0 {
            return self.piston.friction.constant();
        }
        let gauge = friction::gauge_load(
            y[P1] - self.atmospheric_pressure,
            y[P2] - self.atmospheric_pressure,
            self.effects.friction_pressure_exponent,
        );
        self.piston.friction.pressure_loaded(c, s, gauge)
    }

    /// Signals that are not states: control input, mass flows, friction force.
    pub fn signals(&self, y: &AxisState, d: &AxisDiscrete, input: AxisInput) -> AxisSignals {
        let drive = self.drive(y, input);
        let law = self.piston_at(y).friction;
        let friction = match d.mode {
            // Static friction holds whatever drives the piston, up to the stop's reaction.
            Mode::Stick => drive.clamp(-law.breakaway(), law.breakaway()),
            Mode::Slip => law.sliding_force(y[V], drive),
        };
        AxisSignals {
            control: self.control(y, input),
            mass_flow1: self.chamber_inflow(d.valve1.open, y[P1]),
            mass_flow2: self.chamber_inflow(d.valve2.open, y[P2]),
            friction,
        }
    }
}

impl AxisModel {
    /// How many leading states of the layout move: the states of an effect that is off
    /// keep their values (zero derivative), and the layout puts the paper's five first,
    /// then the effects' (sensor, lines, spools, temperatures). A solver may leave the
    /// states past this count out of its arithmetic.
    pub fn moving_states(&self) -> usize {
        let e = &self.effects;
        if e.wall_heat_conductance > 0.0 {
            T2 + 1
        } else if e.valve_time_constant > 0.0 {
            SPOOL2 + 1
        } else if e.line.is_some() {
            LINE2 + 1
        } else if e.sensor_filter_time_constant > 0.0 {
            SENSOR_FILTER + 1
        } else if e.sensor_time_constant > 0.0 {
            SENSOR + 1
        } else {
            INTEGRAL + 1
        }
    }

    /// Nominal magnitude of each state, for the solver's absolute tolerances: the half
    /// stroke for x (and the sensor reading), the half stroke per carrier period for v, the
    /// supply pressure for the chambers and lines, `Ks` times the half stroke over one
    /// carrier period for the PI integral, 1 for the spool openings, Ts for the chamber
    /// temperatures.
    pub fn state_scales(&self) -> AxisState {
        let h = self.piston.half_stroke;
        let f = self.carrier_frequency;
        let mut s = [self.supply_pressure; AXIS_STATES];
        s[X] = h;
        s[V] = h * f;
        s[INTEGRAL] = self.controller.sensor_gain * h / f;
        s[SENSOR] = h;
        s[SENSOR_FILTER] = h;
        s[SPOOL1] = 1.0;
        s[SPOOL2] = 1.0;
        s[T1] = self.temperature;
        s[T2] = self.temperature;
        s
    }
}
