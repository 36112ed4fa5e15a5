//! One axis of the wrist: PI controller (eq. 1), PWM modulator (eqs. 2-3), two 3-way valves
//! with delays, two orifice paths (eq. 8), two chambers (eq. 7) and the piston (eq. 9).
//!
//! The continuous state of an axis is `[x, v, P1, P2, I, x_s, Pt1, Pt2, xi1, xi2, T1, T2]`
//! (see the index constants): the paper's five states, then the states of the optional
//! effects (issue 4), which keep their initial values while their effect is off: the sensor
//! reading (`sensor_lag`), the line pressures (`tube_dynamics`), the spool openings
//! (`valve_dynamics`) and the chamber temperatures (`heat_transfer`, wall form). The discrete state (comparator output, spools, stick mode) is
//! [`AxisDiscrete`]. Derivatives hold the discrete state fixed; the solver calls the
//! discrete updates at the instants the discrete state may change.

use super::chamber;
use super::controller::PiController;
use super::effects::AxisEffects;
use super::friction::{self, FrictionLaw};
use super::orifice::OrificeLaw;
use super::params::{AxisParams, Gas};
use super::piston::{Mode, Piston};
use super::valve::Valve;
use super::{heat_transfer, leakage, load, pwm, sensor, spool};

/// Number of continuous states of one axis.
pub const AXIS_STATES: usize = 12;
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
/// Index of the pressure in the line to chamber 1 (Pa), effect `tube_dynamics` (`tube.rs`).
pub const LINE1: usize = 6;
/// Index of the pressure in the line to chamber 2 (Pa).
pub const LINE2: usize = 7;
/// Index of the opening of valve 1's spool (0..1), effect `valve_dynamics` (`spool.rs`).
pub const SPOOL1: usize = 8;
/// Index of the opening of valve 2's spool (0..1).
pub const SPOOL2: usize = 9;
/// Index of the air temperature of chamber 1 (K), effect `heat_transfer` (wall form).
pub const T1: usize = 10;
/// Index of the air temperature of chamber 2 (K).
pub const T2: usize = 11;

/// Continuous state of one axis.
pub type AxisState = [f64; AXIS_STATES];

/// What the outside world applies to an axis.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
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
    pub fn new(p: &AxisParams, gas: &Gas, supply_pressure: f64, atmospheric_pressure: f64) -> Self {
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
            orifice: OrificeLaw::new(gas),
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
        let x0 = input
            .reference
            .clamp(-self.piston.half_stroke, self.piston.half_stroke);
        let (p1, p2) = (self.p1_initial, self.p2_initial);
        let ts = self.temperature;
        let mut y = [x0, 0.0, p1, p2, 0.0, x0, p1, p2, 0.0, 0.0, ts, ts];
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

    /// The position the gap sensor reports and the PI controller sees, m: x itself, or the
    /// lagging reading x_s under `sensor_lag`.
    #[inline]
    pub fn sensed_position(&self, y: &AxisState) -> f64 {
        if self.effects.sensor_time_constant > 0.0 {
            y[SENSOR]
        } else {
            y[X]
        }
    }

    /// Driving force `A (P1 - P2) + Fl` of eq. (9), N (with `constant_load` in Fl).
    #[inline]
    pub fn drive(&self, y: &AxisState, input: AxisInput) -> f64 {
        let e = &self.effects;
        let load = load::total(input.load, e.constant_load, e.load_stiffness, y[X]);
        self.piston.drive(y[P1], y[P2], load)
    }

    /// The piston with the friction of the chamber pressures in `y`: the paper's, or the
    /// pressure-loaded one under `pressure_dependent_friction`.
    #[inline(always)]
    pub fn piston_at(&self, y: &AxisState) -> Piston {
        let c = self.effects.friction_pressure_coefficient;
        let s = self.effects.stiction_pressure_coefficient;
        if c == 0.0 && s == 0.0 {
            return self.piston;
        }
        let gauge = friction::gauge_load(
            y[P1] - self.atmospheric_pressure,
            y[P2] - self.atmospheric_pressure,
            self.effects.friction_pressure_exponent,
        );
        Piston {
            friction: self.piston.friction.pressure_loaded(c, s, gauge),
            ..self.piston
        }
    }

    /// Mass flow into a chamber at pressure `p` through its valve (eq. 8): from the supply
    /// when the valve is open, from the atmosphere (negative: exhaust) when it is closed.
    #[inline]
    fn chamber_inflow(&self, valve_open: bool, p: f64) -> f64 {
        self.valve_inflow(valve_open, self.supply_pressure, p)
    }

    /// As `chamber_inflow`, with the supply at `supply` (Pa).
    #[inline]
    fn valve_inflow(&self, valve_open: bool, supply: f64, p: f64) -> f64 {
        let source = if valve_open {
            supply
        } else {
            self.atmospheric_pressure
        };
        self.orifice.mass_flow(self.orifice_area, source, p)
    }

    /// Mass flow through a valve into its port at pressure `port`, and the part of it drawn
    /// from the supply at `supply`, kg/s. With `valve_dynamics` the spool at `opening`
    /// splits Ae between the supply path and the exhaust path (`spool.rs`).
    #[inline(always)]
    fn valve_flow(&self, open: bool, opening: f64, supply: f64, port: f64) -> (f64, f64) {
        if self.effects.valve_time_constant > 0.0 {
            let xi = opening.clamp(0.0, 1.0);
            let from_supply = self.orifice.mass_flow(xi * self.orifice_area, supply, port);
            let from_atmosphere = self.orifice.mass_flow(
                (1.0 - xi) * self.orifice_area,
                self.atmospheric_pressure,
                port,
            );
            return (from_supply + from_atmosphere, from_supply);
        }
        let flow = self.valve_inflow(open, supply, port);
        (flow, if open { flow } else { 0.0 })
    }

    /// Right-hand side of the axis with the discrete state held: eqs. (1), (7), (8), (9),
    /// with the supply at its constant Ps.
    #[inline]
    pub fn derivatives(
        &self,
        y: &AxisState,
        d: &AxisDiscrete,
        input: AxisInput,
        dy: &mut AxisState,
    ) {
        self.derivatives_supplied(y, d, input, self.supply_pressure, dy);
    }

    /// Right-hand side of the axis with the valves fed at `supply` (Pa): eqs. (1), (7),
    /// (8), (9) and the effects that are on. Returns the mass flow the axis draws from the
    /// supply, kg/s (for `supply_dynamics`).
    #[inline]
    pub fn derivatives_supplied(
        &self,
        y: &AxisState,
        d: &AxisDiscrete,
        input: AxisInput,
        supply: f64,
        dy: &mut AxisState,
    ) -> f64 {
        if self.effects.none {
            return self.paper_derivatives(y, d, input, supply, None, dy);
        }
        let e = &self.effects;
        let (x, v) = (y[X], y[V]);
        let (acceleration, velocity) = match d.mode {
            Mode::Stick => (0.0, 0.0),
            Mode::Slip => (self.piston_at(y).acceleration(v, self.drive(y, input)), v),
        };
        let area = self.piston.area;
        // The valve ports are the chambers, or the lines under `tube_dynamics`.
        let (port1, port2) = match e.line {
            Some(_) => (y[LINE1], y[LINE2]),
            None => (y[P1], y[P2]),
        };
        let (valve1, drawn1) = self.valve_flow(d.valve1.open, y[SPOOL1], supply, port1);
        let (valve2, drawn2) = self.valve_flow(d.valve2.open, y[SPOOL2], supply, port2);
        let (mut m1, mut m2) = (valve1, valve2);
        (dy[LINE1], dy[LINE2]) = (0.0, 0.0);
        if let Some(line) = e.line {
            (m1, m2) = (line.flow(y[LINE1], y[P1]), line.flow(y[LINE2], y[P2]));
            dy[LINE1] = chamber::pressure_rate(
                self.k,
                self.k_r_ts,
                y[LINE1],
                line.volume,
                0.0,
                valve1 - m1,
            );
            dy[LINE2] = chamber::pressure_rate(
                self.k,
                self.k_r_ts,
                y[LINE2],
                line.volume,
                0.0,
                valve2 - m2,
            );
        }
        if e.leaks {
            let across = leakage::laminar_flow(e.internal_leakage, y[P1], y[P2]);
            let patm = self.atmospheric_pressure;
            m1 -= across + leakage::laminar_flow(e.external_leakage[0], y[P1], patm);
            m2 += across - leakage::laminar_flow(e.external_leakage[1], y[P2], patm);
        }
        let v1 = chamber::volume(self.dead_volume, area, 1.0, x);
        let v2 = chamber::volume(self.dead_volume, area, -1.0, x);
        dy[X] = velocity;
        dy[V] = acceleration;
        if e.wall_heat_conductance > 0.0 {
            (dy[P1], dy[T1]) = self.wall_rates(y[P1], y[T1], v1, area * velocity, m1);
            (dy[P2], dy[T2]) = self.wall_rates(y[P2], y[T2], v2, -area * velocity, m2);
        } else {
            let r_ts = |m: f64| heat_transfer::flow_coefficient(self.flow_r_ts, m);
            dy[P1] = chamber::pressure_rate(self.k, r_ts(m1), y[P1], v1, area * velocity, m1);
            dy[P2] = chamber::pressure_rate(self.k, r_ts(m2), y[P2], v2, -area * velocity, m2);
            (dy[T1], dy[T2]) = (0.0, 0.0);
        }
        dy[INTEGRAL] = self
            .controller
            .integral_rate(input.reference, self.sensed_position(y));
        dy[SENSOR] = match e.sensor_time_constant {
            tau if tau > 0.0 => sensor::reading_rate(tau, x, y[SENSOR]),
            _ => 0.0,
        };
        (dy[SPOOL1], dy[SPOOL2]) = match e.valve_time_constant {
            tau if tau > 0.0 => (
                spool::opening_rate(tau, d.valve1.open, y[SPOOL1]),
                spool::opening_rate(tau, d.valve2.open, y[SPOOL2]),
            ),
            _ => (0.0, 0.0),
        };
        drawn1 + drawn2
    }

    /// `derivatives_supplied` with the sliding acceleration of eq. (9) taken on the held
    /// friction branch `hold` (`held_acceleration`), as an event-accurate solver integrates
    /// it: computed once on that branch rather than on the model's and then replaced.
    #[inline]
    pub fn derivatives_held(
        &self,
        y: &AxisState,
        d: &AxisDiscrete,
        input: AxisInput,
        supply: f64,
        hold: &SlipHold,
        dy: &mut AxisState,
    ) -> f64 {
        if self.effects.none {
            return self.paper_derivatives(y, d, input, supply, Some(hold), dy);
        }
        let drawn = self.derivatives_supplied(y, d, input, supply, dy);
        if let Some(a) = self.held_acceleration(y, d, input, hold) {
            dy[V] = a;
        }
        drawn
    }

    /// `derivatives_supplied` with every effect off: eqs. (1), (7), (8), (9) exactly as the
    /// paper has them, the effects' states held; the sliding acceleration on the held
    /// friction branch when `hold` is given. Returns the flow drawn from the supply.
    #[inline(always)]
    fn paper_derivatives(
        &self,
        y: &AxisState,
        d: &AxisDiscrete,
        input: AxisInput,
        supply: f64,
        hold: Option<&SlipHold>,
        dy: &mut AxisState,
    ) -> f64 {
        let (x, v) = (y[X], y[V]);
        let (acceleration, velocity) = match (d.mode, hold) {
            (Mode::Stick, _) => (0.0, 0.0),
            (Mode::Slip, Some(hold)) => {
                let p = &self.piston;
                let friction = Self::held_friction(&p.friction, v, hold);
                let drive = self.drive(y, input);
                ((drive - p.viscous * v - friction) / p.mass, v)
            }
            (Mode::Slip, None) => {
                let drive = self.piston.drive(y[P1], y[P2], input.load);
                (self.piston.acceleration(v, drive), v)
            }
        };
        let area = self.piston.area;
        let m1 = self.valve_inflow(d.valve1.open, supply, y[P1]);
        let m2 = self.valve_inflow(d.valve2.open, supply, y[P2]);
        let v1 = chamber::volume(self.dead_volume, area, 1.0, x);
        let v2 = chamber::volume(self.dead_volume, area, -1.0, x);
        dy[X] = velocity;
        dy[V] = acceleration;
        dy[P1] = chamber::pressure_rate(self.k, self.k_r_ts, y[P1], v1, area * velocity, m1);
        dy[P2] = chamber::pressure_rate(self.k, self.k_r_ts, y[P2], v2, -area * velocity, m2);
        dy[INTEGRAL] = self.controller.integral_rate(input.reference, x);
        dy[SENSOR..].fill(0.0);
        let drawn = |open: bool, m: f64| if open { m } else { 0.0 };
        drawn(d.valve1.open, m1) + drawn(d.valve2.open, m2)
    }

    /// Pressure and temperature rates of a chamber under wall heat flow (`heat_transfer.rs`).
    #[inline]
    fn wall_rates(&self, p: f64, t: f64, volume: f64, volume_rate: f64, m: f64) -> (f64, f64) {
        heat_transfer::wall_rates(
            self.k,
            self.gas_constant,
            self.temperature,
            self.effects.wall_heat_conductance,
            p,
            t,
            volume,
            volume_rate,
            m,
        )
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
        if d.mode == Mode::Stick && self.piston_at(y).breaks_loose(y[X], self.drive(y, input)) {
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
        if self
            .piston_at(y)
            .sticks(v_before, y[V], self.drive(y, input))
        {
            y[V] = 0.0;
            d.mode = Mode::Stick;
            return true;
        }
        false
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

    /// Earliest spool movement under way, if any (a time event).
    pub fn next_valve_transition(&self, d: &AxisDiscrete) -> Option<f64> {
        match (d.valve1.next_transition(), d.valve2.next_transition()) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }
}

/// Number of event indicators of one axis (see [`AxisModel::event_indicators`]).
pub const AXIS_INDICATORS: usize = 4;

/// Whether the event of each indicator changes the right-hand side at once: the comparator
/// (`[0]`) only commands the valves, whose spools move tau_on / tau_off later; the others
/// switch the friction branch or the stick/slip mode where they cross.
pub const INDICATOR_SWITCHES_DYNAMICS: [bool; AXIS_INDICATORS] = [false, true, true, true];

/// The branch of the Fig. 4 friction law a sliding piston is on, held over a solver step
/// so the right-hand side is smooth within it: the direction of the friction (sign of v)
/// and whether the speed is on the plateau `|v| <= fv` of the breakaway force. Leaving
/// either branch is an event (indicators `[1]` and `[3]`).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct SlipHold {
    /// +1 or -1: the sign of v, or at v = 0 (breakaway) the sign of the drive.
    pub direction: f64,
    /// Whether `|v| <= fv`: the full breakaway force acts.
    pub plateau: bool,
}

/// What an event-accurate solver needs from an axis: indicators whose sign change marks a
/// switch of the discrete state or of a branch of the right-hand side, the carrier's kinks,
/// the right-hand side on held branches, and the discrete updates at an event. The physics
/// of each switch stays here; the solver only locates the zero crossings.
impl AxisModel {
    /// The friction branch at the start of a step (see [`SlipHold`]).
    pub fn slip_hold(&self, y: &AxisState, input: AxisInput) -> SlipHold {
        let direction = if y[V] != 0.0 {
            y[V].signum()
        } else {
            self.drive(y, input).signum()
        };
        SlipHold {
            direction,
            plateau: y[V].abs() <= self.piston_at(y).friction.plateau_velocity,
        }
    }

    /// Fig. 4 friction on a held branch (the law `law` of the current chamber pressures):
    /// the analytic continuation of that branch, so a step that overshoots a branch change
    /// by a little stays smooth until the event.
    #[inline]
    fn held_friction(law: &FrictionLaw, v: f64, hold: &SlipHold) -> f64 {
        let magnitude = if hold.plateau {
            law.breakaway()
        } else {
            // Below fv (past the event, before the solver has found it) the exponential is
            // continued by its 2nd-order Taylor polynomial: C2 at fv, but bounded, where
            // exp(+fs |v|) would overflow on a long step through v = 0.
            let z = -law.decay_rate * (v * hold.direction - law.plateau_velocity);
            let decay = if z <= 0.0 {
                z.exp()
            } else {
                1.0 + z * (1.0 + 0.5 * z)
            };
            law.coulomb + law.stiction * decay
        };
        hold.direction * magnitude
    }

    /// The acceleration of eq. (9) on the held friction branch while sliding (`None` while
    /// stuck: the model's zero stands).
    #[inline]
    pub fn held_acceleration(
        &self,
        y: &AxisState,
        d: &AxisDiscrete,
        input: AxisInput,
        hold: &SlipHold,
    ) -> Option<f64> {
        if d.mode == Mode::Stick {
            return None;
        }
        let p = self.piston_at(y);
        let v = y[V];
        let friction = Self::held_friction(&p.friction, v, hold);
        Some((self.drive(y, input) - p.viscous * v - friction) / p.mass)
    }

    /// Event indicators at `(t, y)` for the discrete state `d` and the branch `hold` of the
    /// step: each is >= 0 while both agree with the continuous state, and an event is where
    /// one falls below zero.
    /// - `[0]` comparator (eq. 3): `u - E(t)` while S1 = +1, `E(t) - u` while S1 = -1;
    /// - `[1]` sliding: `v * direction` (the velocity passes through zero: the piston
    ///   sticks or the friction reverses, Fig. 4); stuck: breakaway force minus the force
    ///   that would free the piston (`Piston::breaks_loose`);
    /// - `[2]` sliding: `half_stroke - |x|` (end stop); stuck: 1 (none);
    /// - `[3]` sliding: the speed leaves the plateau `|v| <= fv` of Fig. 4 or comes back to
    ///   it (a kink of the friction law, no discrete change); stuck: 1 (none).
    pub fn event_indicators(
        &self,
        t: f64,
        y: &AxisState,
        input: AxisInput,
        d: &AxisDiscrete,
        hold: &SlipHold,
    ) -> [f64; AXIS_INDICATORS] {
        let g = self.control(y, input) - self.carrier(t);
        let comparator = if d.s1 { g } else { -g };
        let h = self.piston.half_stroke;
        let friction = &self.piston_at(y).friction;
        match d.mode {
            Mode::Slip => {
                let speed = y[V] * hold.direction;
                let plateau = if hold.plateau {
                    friction.plateau_velocity - speed
                } else {
                    speed - friction.plateau_velocity
                };
                [comparator, speed, h - y[X].abs(), plateau]
            }
            Mode::Stick => {
                let drive = self.drive(y, input);
                // At an end stop only a force pulling away from it frees the piston.
                let freeing = if y[X] >= h {
                    -drive
                } else if y[X] <= -h {
                    drive
                } else {
                    drive.abs()
                };
                [comparator, friction.breakaway() - freeing, 1.0, 1.0]
            }
        }
    }

    /// Discrete updates of the piston at an event, given the branch of the step that led
    /// to it: a stuck piston driven hard enough breaks loose; a sliding one that reached an
    /// end stop stops there (inelastic impact); one whose velocity passed through zero
    /// under a force static friction can hold sticks. Returns whether the mode changed.
    pub fn apply_motion_event(
        &self,
        y: &mut AxisState,
        input: AxisInput,
        d: &mut AxisDiscrete,
        hold: &SlipHold,
    ) -> bool {
        if d.mode == Mode::Stick {
            return self.release_if_driven(y, input, d);
        }
        let h = self.piston.half_stroke;
        let piston = self.piston_at(y);
        if y[X].abs() >= h || piston.sticks(hold.direction, y[V], self.drive(y, input)) {
            y[X] = y[X].clamp(-h, h);
            y[V] = 0.0;
            d.mode = Mode::Stick;
            return true;
        }
        false
    }
    /// The first kink of the carrier E(t) (eq. 2: its peaks at Tc/4 and troughs at 3Tc/4)
    /// strictly after `t`. Between kinks E is linear, so the comparator indicator is as
    /// smooth as u there.
    pub fn next_carrier_kink(&self, t: f64) -> f64 {
        // Kinks sit at phases n/2 + 1/4: integers of q = 2 t f - 1/2.
        let q = 2.0 * t * self.carrier_frequency - 0.5;
        let next = (q.floor() + 1.0 + 0.5) / (2.0 * self.carrier_frequency);
        if next > t {
            next
        } else {
            (q.floor() + 2.0 + 0.5) / (2.0 * self.carrier_frequency)
        }
    }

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
        s[SPOOL1] = 1.0;
        s[SPOOL2] = 1.0;
        s[T1] = self.temperature;
        s[T2] = self.temperature;
        s
    }
}
