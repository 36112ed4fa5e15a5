//! The generator's true physics: its state layout (each axis with its chamber temperatures,
//! a second-order sensor and a four-segment line on each side, then the supply), the
//! ramped spools, the right-hand side of every true effect, and the sampled simulation of
//! a case ([`simulate_truth`]). The cases, their strengths and their records are in
//! `mod.rs`.

use super::*;

const SEG: usize = truth::LINE_SEGMENTS;
const X: usize = 0;
const V: usize = 1;
const INTEGRAL: usize = 2;
const P1: usize = 3;
const P2: usize = 4;
const T1: usize = 5;
const T2: usize = 6;
const SENSOR: usize = 7;
const SENSOR_RATE: usize = 8;
/// The stages of [`TrueEffect::SensorFilterChain`], the last one the reading.
const CHAIN: usize = 9;
const CHAIN_STAGES: usize = 4;
/// Line segment pressures: chamber 1's line at `LINE..LINE + SEG`, chamber 2's after it;
/// segment 0 is at the valve.
const LINE: usize = CHAIN + CHAIN_STAGES;
const PER_AXIS: usize = LINE + 2 * SEG;
const SUPPLY: usize = 2 * PER_AXIS;
const N: usize = SUPPLY + 1;

/// A valve whose spool ramps after each (delayed) transition.
#[derive(Debug, Clone, Copy, Default)]
struct RampedSpool {
    valve: Valve,
    /// Opening at the last transition and its time.
    from: f64,
    since: f64,
}

impl RampedSpool {
    fn opening(&self, t: f64, ramp: Option<f64>) -> f64 {
        let target = f64::from(u8::from(self.valve.open));
        match ramp {
            None => target,
            Some(r) => {
                let travelled = (t - self.since) / r;
                if target > self.from {
                    (self.from + travelled).min(1.0)
                } else {
                    (self.from - travelled).max(0.0)
                }
            }
        }
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct AxisDiscrete {
    s1: bool,
    spools: [RampedSpool; 2],
    mode: Mode,
}

/// The higher-fidelity wrist of one case.
struct TrueWrist {
    params: WristParams,
    effects: Vec<TrueEffect>,
    orifice: OrificeLaw,
    /// Relative Coulomb friction growth over `duration`.
    drift: f64,
    duration: f64,
    /// [`Case::strength`].
    strength: f64,
    /// [`Case::sensor_scale`], [`Case::sensor_offset`].
    sensor: (f64, f64),
    /// [`Case::smooth_friction`].
    smooth_friction: bool,
}

impl TrueWrist {
    fn axis(&self, i: usize) -> &AxisParams {
        self.params.axis(i)
    }

    /// The filling and exhaust exponents of [`TrueEffect::DirectionalPolytropic`]: their
    /// departures from k scaled by the strength, never below 1 (isothermal).
    fn directional_exponents(&self) -> (f64, f64) {
        (
            self.exponent_at_strength(truth::FILLING_EXPONENT),
            self.exponent_at_strength(truth::EXHAUST_EXPONENT),
        )
    }

    /// The exponent of [`TrueEffect::PolytropicProcess`], scaled as the others.
    fn polytropic_exponent(&self) -> f64 {
        self.exponent_at_strength(truth::POLYTROPIC_EXPONENT)
    }

    /// A heat exponent whose `nominal` departure from k is scaled by the strength, never
    /// below 1 (isothermal).
    fn exponent_at_strength(&self, nominal: f64) -> f64 {
        let k = self.params.gas.heat_capacity_ratio;
        (k - self.strength * (k - nominal)).max(1.0)
    }

    fn is(&self, effect: TrueEffect) -> bool {
        self.effects.contains(&effect)
    }

    fn controller(&self, i: usize) -> PiController {
        let a = self.axis(i);
        PiController {
            kp: a.kp,
            ki: a.ki,
            tau_i: a.tau_i,
            sensor_gain: a.sensor_gain,
        }
    }

    /// The piston with the friction the truth has at time `t` and the pressures of `y`.
    fn piston(&self, i: usize, t: f64, y: &[f64; N]) -> Piston {
        let a = self.axis(i);
        let o = i * PER_AXIS;
        let mut friction = FrictionLaw {
            coulomb: a.coulomb_friction,
            stiction: a.stiction_friction,
            decay_rate: a.stribeck_rate,
            plateau_velocity: a.stribeck_velocity,
        };
        if self.drift != 0.0 {
            friction.coulomb *= 1.0 + self.drift * t / self.duration;
        }
        if self.is(TrueEffect::NonlinearPressureFriction) {
            for p in [y[o + P1], y[o + P2]] {
                let gauge = (p - self.params.atmospheric_pressure).max(0.0);
                friction.coulomb +=
                    self.strength * truth::FRICTION_COULOMB_GROWTH * gauge.powf(0.8);
                friction.stiction += self.strength * truth::FRICTION_STICTION_GROWTH * gauge;
            }
        }
        Piston {
            mass: a.mass,
            area: a.piston_area,
            viscous: a.viscous_friction,
            half_stroke: 0.5 * a.stroke,
            friction,
        }
    }

    /// External force: the declared load plus, in the tilt case, gravity and the hose.
    fn load(&self, i: usize, y: &[f64; N], input: AxisInput) -> f64 {
        let mut load = input.load;
        if self.is(TrueEffect::TiltAndSpring) {
            let x = y[i * PER_AXIS + X];
            let s = self.strength;
            let hose = s * truth::HOSE_SPRING * x * (1.0 + (x / truth::HOSE_STIFFENING).powi(2));
            load += -self.axis(i).mass * 9.80665 * (s * truth::TILT).sin() - hose;
        }
        load
    }

    fn drive(&self, i: usize, t: f64, y: &[f64; N], input: AxisInput) -> f64 {
        let o = i * PER_AXIS;
        self.piston(i, t, y)
            .drive(y[o + P1], y[o + P2], self.load(i, y, input))
    }

    fn sensed(&self, i: usize, y: &[f64; N]) -> f64 {
        let (scale, offset) = self.sensor;
        scale * self.sensor_input(i, y) + offset
    }

    /// What the sensor measures: the piston, or its own filter's output.
    fn sensor_input(&self, i: usize, y: &[f64; N]) -> f64 {
        let o = i * PER_AXIS;
        if self.is(TrueEffect::SecondOrderSensor) {
            y[o + SENSOR]
        } else if self.is(TrueEffect::SensorFilterChain) {
            y[o + CHAIN + CHAIN_STAGES - 1]
        } else {
            y[o + X]
        }
    }

    fn control(&self, i: usize, y: &[f64; N], input: AxisInput) -> f64 {
        self.controller(i).output(
            input.reference,
            self.sensed(i, y),
            y[i * PER_AXIS + INTEGRAL],
        )
    }

    fn carrier(&self, i: usize, t: f64) -> f64 {
        let a = self.axis(i);
        pwm::carrier(t, a.carrier_amplitude, a.carrier_frequency)
    }

    fn supply(&self, y: &[f64; N]) -> f64 {
        if self.is(TrueEffect::RegulatorSupply) {
            y[SUPPLY]
        } else {
            self.params.supply_pressure
        }
    }

    fn initial(&self, t0: f64, inputs: &Inputs) -> ([f64; N], [AxisDiscrete; 2]) {
        let mut y = [0.0; N];
        let mut d = [AxisDiscrete::default(); 2];
        for i in 0..2 {
            let a = self.axis(i);
            let o = i * PER_AXIS;
            let x0 = inputs.axes[i].reference;
            y[o + X] = x0;
            y[o + SENSOR] = x0;
            for k in 0..CHAIN_STAGES {
                y[o + CHAIN + k] = x0;
            }
            (y[o + P1], y[o + P2]) = (a.p1_initial, a.p2_initial);
            let ts = self.params.gas.supply_temperature;
            (y[o + T1], y[o + T2]) = (ts, ts);
            for k in 0..SEG {
                y[o + LINE + k] = a.p1_initial;
                y[o + LINE + SEG + k] = a.p2_initial;
            }
            let s1 = pwm::s1(self.control(i, &y, inputs.axes[i]), self.carrier(i, t0));
            d[i].s1 = s1;
            for (spool, open) in d[i].spools.iter_mut().zip([s1, !s1]) {
                spool.valve = Valve::settled(open);
                spool.from = f64::from(u8::from(open));
                spool.since = t0;
            }
            if self
                .piston(i, t0, &y)
                .sticks(0.0, 0.0, self.drive(i, t0, &y, inputs.axes[i]))
            {
                d[i].mode = Mode::Stick;
            }
        }
        y[SUPPLY] = self.params.supply_pressure;
        (y, d)
    }

    /// Mass flow through a valve into its port, and the part drawn from the supply.
    fn valve_flow(
        &self,
        i: usize,
        t: f64,
        spool: &RampedSpool,
        supply: f64,
        port: f64,
    ) -> (f64, f64) {
        let ae = self.axis(i).orifice_area;
        let patm = self.params.atmospheric_pressure;
        if self.is(TrueEffect::RampedValve) {
            let xi = spool.opening(t, Some(self.strength * truth::VALVE_RAMP));
            let from_supply = self.orifice.mass_flow(xi * ae, supply, port);
            let vent = self.orifice.mass_flow((1.0 - xi) * ae, patm, port);
            return (from_supply + vent, from_supply);
        }
        if spool.valve.open {
            let m = self.orifice.mass_flow(ae, supply, port);
            (m, m)
        } else {
            (self.orifice.mass_flow(ae, patm, port), 0.0)
        }
    }

    /// [`leak_flow`] with this wrist's gas.
    fn leak_flow(&self, area: f64, p_a: f64, p_b: f64) -> f64 {
        leak_flow(
            &self.orifice,
            self.params.gas.supply_temperature,
            area,
            p_a,
            p_b,
        )
    }

    /// Pressure rate of a rigid volume `volume` receiving `m` at the supply temperature
    /// (eq. 7 with dV = 0).
    fn rigid_rate(&self, p: f64, volume: f64, m: f64) -> f64 {
        let g = &self.params.gas;
        let k = g.heat_capacity_ratio;
        chamber::pressure_rate(
            k,
            k * g.gas_constant * g.supply_temperature,
            p,
            volume,
            0.0,
            m,
        )
    }

    /// Derivatives of one axis at time `t` with the supply pressure `supply` at its
    /// valves; returns the mass flow drawn from the supply.
    fn axis_rhs(
        &self,
        i: usize,
        (t, supply): (f64, f64),
        y: &[f64; N],
        d: &AxisDiscrete,
        input: AxisInput,
        dy: &mut [f64; N],
    ) -> f64 {
        let a = self.axis(i);
        let o = i * PER_AXIS;
        let g = &self.params.gas;
        let patm = self.params.atmospheric_pressure;
        let (x, v) = (y[o + X], y[o + V]);
        let piston = self.piston(i, t, y);
        let (acceleration, velocity) = match d.mode {
            Mode::Stick => (0.0, 0.0),
            Mode::Slip if self.smooth_friction => {
                let drive = self.drive(i, t, y, input);
                let friction = piston.viscous * v + smooth_friction(&piston.friction, v);
                ((drive - friction) / piston.mass, v)
            }
            Mode::Slip => (piston.acceleration(v, self.drive(i, t, y, input)), v),
        };
        let lined = self.is(TrueEffect::SegmentedLine);
        let mut drawn = 0.0;
        // Flows into the chambers, each with the temperature of the air it carries: the
        // supply temperature for inflow, the chamber's own for outflow.
        let mut flows = [[0.0f64; 3]; 2];
        for side in 0..2 {
            let chamber_p = y[o + P1 + side];
            let line = o + LINE + side * SEG;
            let port = self.port(i, side, y);
            let (valve, from_supply) = self.valve_flow(i, t, &d.spools[side], supply, port);
            drawn += from_supply;
            if lined {
                let conductance = SEG as f64 * truth::LINE_VOLUME
                    / (g.heat_capacity_ratio
                        * g.gas_constant
                        * g.supply_temperature
                        * self.strength
                        * truth::LINE_TIME_CONSTANT);
                let segment_volume = truth::LINE_VOLUME / SEG as f64;
                let mut inflow = valve;
                for k in 0..SEG {
                    let next = if k + 1 < SEG {
                        y[line + k + 1]
                    } else {
                        chamber_p
                    };
                    let out = conductance * (y[line + k] - next);
                    dy[line + k] = self.rigid_rate(y[line + k], segment_volume, inflow - out);
                    inflow = out;
                }
                flows[side][0] = inflow;
            } else {
                flows[side][0] = valve;
                for k in 0..SEG {
                    dy[line + k] = 0.0;
                }
            }
        }
        if self.is(TrueEffect::OrificeInternalLeak) {
            let m = self.leak_flow(
                self.strength * truth::INTERNAL_LEAK_AREA,
                y[o + P1],
                y[o + P2],
            );
            flows[0][1] = -m;
            flows[1][1] = m;
        }
        if self.is(TrueEffect::OneChamberOrificeLeak) {
            flows[0][2] = -self.leak_flow(
                self.strength * truth::ONE_CHAMBER_LEAK_AREA,
                y[o + P1],
                patm,
            );
        }
        if self.is(TrueEffect::OrificeExternalLeak) {
            for side in 0..2 {
                flows[side][2] = -self.leak_flow(
                    self.strength * truth::EXTERNAL_LEAK_AREA,
                    y[o + P1 + side],
                    patm,
                );
            }
        }
        let dead = a.dead_volume - if lined { truth::LINE_VOLUME } else { 0.0 };
        let area = a.piston_area;
        for side in 0..2 {
            let sign = if side == 0 { 1.0 } else { -1.0 };
            let volume = chamber::volume(dead, area, sign, x);
            let volume_rate = sign * area * velocity;
            let (pi, ti) = (o + P1 + side, o + T1 + side);
            let m: f64 = flows[side].iter().sum();
            if self.is(TrueEffect::WallHeatTransfer) {
                (dy[pi], dy[ti]) =
                    self.energy_balance(y[pi], y[ti], volume, volume_rate, &flows[side]);
            } else if self.is(TrueEffect::DirectionalPolytropic) {
                // Each flow with its own exponent; the volume work with their mean.
                let r_ts = g.gas_constant * g.supply_temperature;
                let (n_in, n_out) = self.directional_exponents();
                let n_work = 0.5 * (n_in + n_out);
                let mass_term: f64 = flows[side]
                    .iter()
                    .map(|&m| {
                        let n = if m > 0.0 { n_in } else { n_out };
                        n * r_ts * m
                    })
                    .sum();
                dy[pi] = (mass_term - n_work * y[pi] * volume_rate) / volume;
                dy[ti] = 0.0;
            } else if self.is(TrueEffect::PolytropicProcess) {
                // m = P V / (R T(P)) with T(P) = Ts (P / Ps)^((n-1)/n): differentiated,
                // dP/dt = n (R T(P) m_dot - P dV/dt) / V, every flow at the chamber's T(P).
                let n = self.polytropic_exponent();
                let ps = self.params.supply_pressure;
                let temperature = g.supply_temperature * (y[pi].max(1.0) / ps).powf((n - 1.0) / n);
                dy[pi] = n * (g.gas_constant * temperature * m - y[pi] * volume_rate) / volume;
                dy[ti] = 0.0;
            } else {
                let k = g.heat_capacity_ratio;
                let k_r_ts = k * g.gas_constant * g.supply_temperature;
                dy[pi] = chamber::pressure_rate(k, k_r_ts, y[pi], volume, volume_rate, m);
                dy[ti] = 0.0;
            }
        }
        dy[o + X] = velocity;
        dy[o + V] = acceleration;
        dy[o + INTEGRAL] = self
            .controller(i)
            .integral_rate(input.reference, self.sensed(i, y));
        if self.is(TrueEffect::SecondOrderSensor) {
            let (w, z) = (truth::SENSOR_OMEGA / self.strength, truth::SENSOR_DAMPING);
            dy[o + SENSOR] = y[o + SENSOR_RATE];
            dy[o + SENSOR_RATE] = w * w * (x - y[o + SENSOR]) - 2.0 * z * w * y[o + SENSOR_RATE];
        } else {
            (dy[o + SENSOR], dy[o + SENSOR_RATE]) = (0.0, 0.0);
        }
        let stage_rate = 1.0 / (self.strength * truth::SENSOR_STAGE_TIME_CONSTANT);
        let mut into = x;
        for k in 0..CHAIN_STAGES {
            let s = y[o + CHAIN + k];
            dy[o + CHAIN + k] = if self.is(TrueEffect::SensorFilterChain) {
                stage_rate * (into - s)
            } else {
                0.0
            };
            into = s;
        }
        drawn
    }

    /// First law for an open chamber of ideal gas with wall heat flow: returns (dP/dt,
    /// dT/dt). Inflow carries the supply temperature, outflow the chamber's.
    fn energy_balance(
        &self,
        p: f64,
        temperature: f64,
        volume: f64,
        volume_rate: f64,
        flows: &[f64],
    ) -> (f64, f64) {
        let g = &self.params.gas;
        let (k, r, ts) = (g.heat_capacity_ratio, g.gas_constant, g.supply_temperature);
        let mut enthalpy = 0.0;
        let mut mass_rate = 0.0;
        for &m in flows {
            enthalpy += m * if m > 0.0 { ts } else { temperature };
            mass_rate += m;
        }
        let stirring: f64 = flows.iter().map(|m| m.abs()).sum::<f64>() / truth::WALL_FLOW_REFERENCE;
        let heat = self.strength * truth::WALL_CONDUCTANCE * (1.0 + stirring) * (ts - temperature);
        let dp = (k * r * enthalpy + (k - 1.0) * heat - k * p * volume_rate) / volume;
        let mass = p * volume / (r * temperature);
        let dt = temperature * (dp / p + volume_rate / volume - mass_rate / mass);
        (dp, dt)
    }

    /// The pressure at the port of axis `i`'s valve of chamber `side`: the chamber's, or
    /// with the segmented line its first segment's.
    fn port(&self, i: usize, side: usize, y: &[f64; N]) -> f64 {
        let o = i * PER_AXIS;
        if self.is(TrueEffect::SegmentedLine) {
            y[o + LINE + side * SEG]
        } else {
            y[o + P1 + side]
        }
    }

    /// The mass flow the valves of both axes draw from a supply at `supply`.
    fn drawn_at(&self, t: f64, y: &[f64; N], d: &[AxisDiscrete; 2], supply: f64) -> f64 {
        (0..2)
            .flat_map(|i| (0..2).map(move |side| (i, side)))
            .map(|(i, side)| {
                let port = self.port(i, side, y);
                self.valve_flow(i, t, &d[i].spools[side], supply, port).1
            })
            .sum()
    }

    /// The pressure behind the supply hose of [`TrueEffect::SupplyHoseDrop`]: the root of
    /// `P - Ps + R drawn(P)`, which rises with P (the valves draw more from a higher
    /// pressure), bracketed by the atmosphere (every open valve flows back) and the
    /// highest of Ps and the ports (none does). Bisection: near a port's pressure the flow
    /// is steep in P (eq. 8's subsonic branch), where a fixed-point iteration oscillates.
    fn hose_outlet(&self, t: f64, y: &[f64; N], d: &[AxisDiscrete; 2]) -> f64 {
        let ps = self.params.supply_pressure;
        let r = self.strength * truth::SUPPLY_HOSE_RESISTANCE;
        let ports = (0..2).flat_map(|i| [self.port(i, 0, y), self.port(i, 1, y)]);
        let (mut low, mut high) = (
            self.params.atmospheric_pressure,
            ports.fold(ps, f64::max) + 1.0,
        );
        for _ in 0..60 {
            let mid = 0.5 * (low + high);
            if mid - ps + r * self.drawn_at(t, y, d, mid) > 0.0 {
                high = mid;
            } else {
                low = mid;
            }
        }
        0.5 * (low + high)
    }

    /// The derivatives of the whole wrist, both axes drawing from the supply state, from
    /// Ps, or from behind the hose of [`TrueEffect::SupplyHoseDrop`].
    fn rhs(&self, t: f64, y: &[f64; N], d: &[AxisDiscrete; 2], inputs: &Inputs, dy: &mut [f64; N]) {
        let supply = if self.is(TrueEffect::SupplyHoseDrop) {
            self.hose_outlet(t, y, d)
        } else {
            self.supply(y)
        };
        let drawn: f64 = (0..2)
            .map(|i| self.axis_rhs(i, (t, supply), y, &d[i], inputs.axes[i], dy))
            .sum();
        dy[SUPPLY] = if self.is(TrueEffect::RegulatorSupply) {
            let error = (self.params.supply_pressure - y[SUPPLY]) / truth::REGULATOR_BAND;
            let area = truth::REGULATOR_AREA / self.strength * error.clamp(0.0, 1.0);
            let refill = self
                .orifice
                .mass_flow(area, truth::REGULATOR_UPSTREAM, y[SUPPLY]);
            self.rigid_rate(y[SUPPLY], truth::SUPPLY_VOLUME, refill - drawn)
        } else {
            0.0
        };
    }

    /// Discrete updates at a grid instant, in the model's causal order.
    fn update_discrete(&self, t: f64, y: &[f64; N], d: &mut [AxisDiscrete; 2], inputs: &Inputs) {
        for i in 0..2 {
            let a = self.axis(i);
            let ramp = self
                .is(TrueEffect::RampedValve)
                .then_some(self.strength * truth::VALVE_RAMP);
            for spool in d[i].spools.iter_mut() {
                let from = spool.opening(t, ramp);
                if spool.valve.advance(t) {
                    (spool.from, spool.since) = (from, t);
                }
            }
            let input = inputs.axes[i];
            let drive = self.drive(i, t, y, input);
            if d[i].mode == Mode::Stick
                && self
                    .piston(i, t, y)
                    .breaks_loose(y[i * PER_AXIS + X], drive)
            {
                d[i].mode = Mode::Slip;
            }
            let s1 = pwm::s1(self.control(i, y, input), self.carrier(i, t));
            if s1 != d[i].s1 {
                d[i].s1 = s1;
                for (side, on) in [(0, s1), (1, !s1)] {
                    let mut tau_off = a.valve_delay_off;
                    if self.is(TrueEffect::RampedValve) {
                        // The return spring works against the chamber air on the spool.
                        let p = y[i * PER_AXIS + P1 + side];
                        let gauge = (p - self.params.atmospheric_pressure)
                            / (self.params.supply_pressure - self.params.atmospheric_pressure);
                        tau_off += self.strength
                            * truth::VALVE_CLOSING_PRESSURE_DELAY
                            * gauge.clamp(0.0, 1.0);
                    }
                    d[i].spools[side]
                        .valve
                        .command(t, on, a.valve_delay_on, tau_off);
                }
            }
        }
    }

    fn settle(
        &self,
        t: f64,
        before: &[f64; N],
        y: &mut [f64; N],
        d: &mut [AxisDiscrete; 2],
        inputs: &Inputs,
    ) {
        for i in 0..2 {
            if d[i].mode == Mode::Stick {
                continue;
            }
            let o = i * PER_AXIS;
            let h = 0.5 * self.axis(i).stroke;
            if y[o + X].abs() >= h {
                y[o + X] = y[o + X].clamp(-h, h);
                y[o + V] = 0.0;
                d[i].mode = Mode::Stick;
                continue;
            }
            let drive = self.drive(i, t, y, inputs.axes[i]);
            if !self.smooth_friction && self.piston(i, t, y).sticks(before[o + V], y[o + V], drive)
            {
                y[o + V] = 0.0;
                d[i].mode = Mode::Stick;
            }
        }
    }
}

/// The seal friction of a smooth law, N, signed with `v`: Simscape's translational
/// friction (MathWorks, "Translational Friction"), `sqrt(2e) (Fbrk - Fc) exp(-(v/v_st)^2)
/// v/v_st + Fc tanh(v/v_c)` with `v_st = sqrt(2) v_brk` and `v_c = v_brk / 10`, the
/// breakaway `Fbrk - Fc` the Fig. 4 stiction and `v_brk`
/// [`truth::SMOOTH_BREAKAWAY_VELOCITY`]: no stick phase, the force continuous through
/// v = 0 (the viscous term is the piston's own).
fn smooth_friction(law: &FrictionLaw, v: f64) -> f64 {
    let breakaway = truth::SMOOTH_BREAKAWAY_VELOCITY;
    let stribeck = std::f64::consts::SQRT_2 * breakaway;
    let coulomb = 0.1 * breakaway;
    let r = v / stribeck;
    (2.0 * std::f64::consts::E).sqrt() * law.stiction * (-r * r).exp() * r
        + law.coulomb * (v / coulomb).tanh()
}

/// What the rig recorded: the sampled truth, without noise, per axis (sensor reading,
/// chamber pressures), plus the supply pressure.
#[derive(Debug, Clone)]
pub struct Truth {
    pub times: Vec<f64>,
    pub inputs: Vec<Inputs>,
    /// [axis][sample] sensor reading, m.
    pub position: [Vec<f64>; 2],
    pub p1: [Vec<f64>; 2],
    pub p2: [Vec<f64>; 2],
    pub supply: Vec<f64>,
}

/// Simulates the truth of `case` with parameters `params` (noise-free), sampled at the
/// case's interval; with `drift`, the case's friction drift acts.
/// Mass flow through a leak path of effective area `area` from `p_a` to `p_b` by ISO 6358
/// (negative the other way): `C A pu / sqrt(Ts)`, choked below the critical ratio b
/// ([`truth::LEAK_CRITICAL_RATIO`]), times `sqrt(1 - ((r - b) / (1 - b))^2)` above it, with
/// eq. 8's choked coefficient C of `law` (the same flow as an orifice of that area when
/// choked, not the same law).
pub fn leak_flow(law: &OrificeLaw, ts: f64, area: f64, p_a: f64, p_b: f64) -> f64 {
    let (pu, pd, sign) = if p_a >= p_b {
        (p_a, p_b, 1.0)
    } else {
        (p_b, p_a, -1.0)
    };
    if pu <= 0.0 {
        return 0.0;
    }
    let b = truth::LEAK_CRITICAL_RATIO;
    let r = pd / pu;
    let shape = if r <= b {
        1.0
    } else {
        (1.0 - ((r - b) / (1.0 - b)).powi(2)).max(0.0).sqrt()
    };
    sign * law.choked * area * pu / ts.sqrt() * shape
}

pub fn simulate_truth(case: &Case, mut params: WristParams, drift: bool) -> Truth {
    let (times, inputs) = sampled_inputs(case);
    let table = InputTable::new(times.clone(), inputs.clone());
    params = case.true_params(params);
    let wrist = TrueWrist {
        orifice: OrificeLaw::new(&params.gas),
        params,
        strength: case.strength,
        effects: case.effects(),
        drift: if drift { case.friction_drift } else { 0.0 },
        duration: case.duration,
        sensor: (case.sensor_scale, case.sensor_offset),
        smooth_friction: case.smooth_friction,
    };
    let (mut y, mut d) = wrist.initial(0.0, &table.at(0.0));
    let mut truth = Truth {
        times: times.clone(),
        inputs: inputs.clone(),
        position: [Vec::new(), Vec::new()],
        p1: [Vec::new(), Vec::new()],
        p2: [Vec::new(), Vec::new()],
        supply: Vec::new(),
    };
    let record = |y: &[f64; N], truth: &mut Truth| {
        for i in 0..2 {
            truth.position[i].push(wrist.sensed(i, y));
            truth.p1[i].push(y[i * PER_AXIS + P1]);
            truth.p2[i].push(y[i * PER_AXIS + P2]);
        }
        truth.supply.push(wrist.supply(y));
    };
    record(&y, &mut truth);
    for sample in 1..times.len() {
        // Equal steps no longer than `case.step`, as `Simulation::advance_to` takes them.
        let t_start = times[sample - 1];
        let span = times[sample] - t_start;
        let substeps = rk4::steps_for(span, case.step);
        let h = span / substeps as f64;
        for k in 0..substeps {
            let t = t_start + k as f64 * h;
            wrist.update_discrete(t, &y, &mut d, &table.at(t));
            let before = y;
            let discrete = d;
            let mut f = |ts: f64, ys: &[f64; N], dys: &mut [f64; N]| {
                wrist.rhs(ts, ys, &discrete, &table.at(ts), dys);
            };
            rk4::step(&mut f, t, &mut y, h);
            let t_next = if k + 1 == substeps {
                times[sample]
            } else {
                t + h
            };
            wrist.settle(t_next, &before, &mut y, &mut d, &table.at(t_next));
        }
        record(&y, &mut truth);
    }
    truth
}
