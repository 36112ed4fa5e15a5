//! Synthetic rig data for the identification tests (issue 4): a wrist of HIGHER fidelity
//! than the model, with one undeclared effect in it, sampled like the paper's rig (3 ms) with
//! sensor noise, written as the measured-data CSV of `docs/formats.md` section 1.
//!
//! The generator reuses the model's parts (orifice law, valves with delays, PWM, PI,
//! Fig. 4 friction, stick/slip) but implements every effect's "true" physics here, and never
//! as the equation of the library's candidate, so that an identification test proves that
//! the tool traces an effect rather than replays it:
//!
//! | true physics here | library candidate |
//! |---|---|
//! | regulator valve opening with the pressure error, fed from an 8 bar line, into a supply volume | `supply_dynamics`: fixed regulator orifice from Ps |
//! | turbulent leak through an orifice across the piston (eq. 8) | `internal_leakage`: laminar C_i (P1 - P2) |
//! | turbulent leak through an orifice to the atmosphere (eq. 8) | `external_leakage`: laminar C_e (P - Patm) |
//! | energy balance per flow (each inflow at its source's temperature, outflow at T), wall heat flow with a convection coefficient growing with the flow, h A (1 + |m| / m_ref) | `heat_transfer`: polytropic exponent, or constant h A with the net flow's temperature |
//! | line of four volumes and four resistances (an RC ladder) | `tube_dynamics`: one lumped line |
//! | linear spool ramp, closing delay growing with chamber pressure | `valve_dynamics`: first-order spool |
//! | second-order sensor (40 Hz, damping 0.8) | `sensor_lag`: first-order |
//! | gravity on a 15 degree tilt plus a hose spring of 300 N/m stiffening with the displacement, k x (1 + (x / 1.5 mm)^2) | `constant_load`: a constant force, or a linear spring |
//! | Coulomb ~ gauge^0.8 and stiction ~ gauge, per chamber | `pressure_dependent_friction`: Coulomb linear in the gauge sum |
//! | exponents 1.3 for each flow in, 1.1 for each flow out, their mean for the volume work | `heat_transfer`: one polytropic n, or charging/discharging exponents on the net flow with a free volume-work exponent |
//! | an orifice (eq. 8) from chamber 1 to the atmosphere | `external_leakage` `chamber_1`: laminar |
//!
//! Every case also has the baseline parameters off the paper's defaults (Coulomb +12 %,
//! stiction -10 %, viscous +25 %), position noise 2 um and pressure noise 500 Pa (seeded),
//! and the inputs are exactly what the CSV holds (the truth is driven by the linear
//! interpolation of the written 3 ms samples, as the model will be). The null case has
//! no effect: only those offsets, a slow drift of the Coulomb friction (+3 % over the
//! record) and noise. With one axis recorded the y axis still runs at `y.ref = 0` (as the
//! model assumes for a record without `y.ref`); it shares the supply.

// Each test binary uses a part of the generator; axes and sides index parallel arrays.
#![allow(dead_code, clippy::needless_range_loop)]

use std::fmt::Write as _;
use std::path::Path;

use rand::SeedableRng;
use rand_distr::{Distribution, Normal};
use vibratory_wrist::model::chamber;
use vibratory_wrist::model::controller::PiController;
use vibratory_wrist::model::friction::FrictionLaw;
use vibratory_wrist::model::orifice::OrificeLaw;
use vibratory_wrist::model::piston::{Mode, Piston};
use vibratory_wrist::model::pwm;
use vibratory_wrist::model::valve::Valve;
use vibratory_wrist::model::{AxisInput, AxisParams, Inputs, WristParams};
use vibratory_wrist::simulation::{InputSignal, InputTable};
use vibratory_wrist::solver::rk4;

/// The undeclared effect a case carries, as the true physics of this generator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrueEffect {
    RegulatorSupply,
    OrificeInternalLeak,
    OrificeExternalLeak,
    WallHeatTransfer,
    SegmentedLine,
    RampedValve,
    SecondOrderSensor,
    TiltAndSpring,
    NonlinearPressureFriction,
    /// Heat exchange as different polytropic exponents for filling and for exhausting
    /// (charging is near adiabatic, discharging nearer isothermal), applied per flow.
    DirectionalPolytropic,
    /// An orifice (eq. 8) from chamber 1 alone to the atmosphere: a worn fitting.
    OneChamberOrificeLeak,
}

impl TrueEffect {
    pub const ALL: [TrueEffect; 9] = [
        TrueEffect::RegulatorSupply,
        TrueEffect::OrificeInternalLeak,
        TrueEffect::OrificeExternalLeak,
        TrueEffect::WallHeatTransfer,
        TrueEffect::SegmentedLine,
        TrueEffect::RampedValve,
        TrueEffect::SecondOrderSensor,
        TrueEffect::TiltAndSpring,
        TrueEffect::NonlinearPressureFriction,
    ];

    /// Every effect the generator has: the survey's (`survey.rs`): [`TrueEffect::ALL`] and
    /// the two forms added after it.
    pub const SURVEYED: [TrueEffect; 11] = {
        let mut every = [TrueEffect::DirectionalPolytropic; 11];
        let mut k = 0;
        while k < TrueEffect::ALL.len() {
            every[k] = TrueEffect::ALL[k];
            k += 1;
        }
        every[10] = TrueEffect::OneChamberOrificeLeak;
        every
    };

    /// The name of the library candidate that should explain it (`docs/formats.md` section 3).
    pub fn candidate(self) -> &'static str {
        match self {
            TrueEffect::RegulatorSupply => "supply_dynamics",
            TrueEffect::OrificeInternalLeak => "internal_leakage",
            TrueEffect::OrificeExternalLeak => "external_leakage",
            TrueEffect::WallHeatTransfer => "heat_transfer",
            TrueEffect::SegmentedLine => "tube_dynamics",
            TrueEffect::RampedValve => "valve_dynamics",
            TrueEffect::SecondOrderSensor => "sensor_lag",
            TrueEffect::TiltAndSpring => "constant_load",
            TrueEffect::NonlinearPressureFriction => "pressure_dependent_friction",
            TrueEffect::DirectionalPolytropic => "heat_transfer",
            TrueEffect::OneChamberOrificeLeak => "external_leakage",
        }
    }
}

/// Strengths of the true effects (SI).
pub mod truth {
    /// Regulator: upstream line pressure, Pa; its widest effective area, m^2; the pressure
    /// error over which it opens fully, Pa; the supply volume, m^3.
    pub const REGULATOR_UPSTREAM: f64 = 8.0e5;
    pub const REGULATOR_AREA: f64 = 6e-8;
    pub const REGULATOR_BAND: f64 = 0.5e5;
    pub const SUPPLY_VOLUME: f64 = 3e-5;
    /// Leak orifices (effective areas), m^2.
    pub const INTERNAL_LEAK_AREA: f64 = 4e-9;
    pub const EXTERNAL_LEAK_AREA: f64 = 3e-9;
    /// Wall heat conductance h A of each chamber at rest, W/K, and the mass flow that
    /// doubles it (forced convection), kg/s.
    pub const WALL_CONDUCTANCE: f64 = 0.05;
    pub const WALL_FLOW_REFERENCE: f64 = 2e-5;
    /// Line: volume (taken out of V0), RC time constant of the whole line, s; segments.
    pub const LINE_VOLUME: f64 = 0.4e-6;
    pub const LINE_TIME_CONSTANT: f64 = 2.5e-3;
    pub const LINE_SEGMENTS: usize = 4;
    /// Valve: spool ramp time, s; growth of the closing delay at full chamber gauge, s.
    pub const VALVE_RAMP: f64 = 3e-3;
    pub const VALVE_CLOSING_PRESSURE_DELAY: f64 = 3e-3;
    /// Sensor: natural frequency, rad/s, and damping.
    pub const SENSOR_OMEGA: f64 = 2.0 * std::f64::consts::PI * 40.0;
    pub const SENSOR_DAMPING: f64 = 0.8;
    /// Tilt, rad, and hose spring, N/m.
    pub const TILT: f64 = 15.0 * std::f64::consts::PI / 180.0;
    pub const HOSE_SPRING: f64 = 300.0;
    /// The displacement over which the hose's stiffness doubles, m.
    pub const HOSE_STIFFENING: f64 = 1.5e-3;
    /// Friction: Coulomb growth a gauge^0.8 (N/Pa^0.8) and stiction growth b gauge (N/Pa),
    /// per chamber.
    pub const FRICTION_COULOMB_GROWTH: f64 = 2.5e-5;
    pub const FRICTION_STICTION_GROWTH: f64 = 1.5e-6;
    /// Polytropic exponents of the air let in and of the air let out (their mean 1.2).
    pub const FILLING_EXPONENT: f64 = 1.3;
    pub const EXHAUST_EXPONENT: f64 = 1.1;
    /// The one-chamber leak's orifice, m^2.
    pub const ONE_CHAMBER_LEAK_AREA: f64 = 4e-9;
}

/// One synthetic record.
#[derive(Debug, Clone)]
pub struct Case {
    pub name: String,
    pub effect: Option<TrueEffect>,
    /// Axes recorded: 1 (x) or 2 (x and y).
    pub axes: usize,
    /// Whether chamber pressures are recorded.
    pub pressures: bool,
    pub seed: u64,
    /// Record length, s.
    pub duration: f64,
    /// Sampling interval, s (the paper's 3 ms).
    pub interval: f64,
    /// Integration step of the truth, s.
    pub step: f64,
    /// Noise standard deviations: position (m), pressure (Pa).
    pub position_noise: f64,
    pub pressure_noise: f64,
    /// Relative growth of the Coulomb friction over the record (the null case's drift).
    pub friction_drift: f64,
    /// A second undeclared effect acting together with `effect`.
    pub second: Option<TrueEffect>,
    /// The rig's true flow-control orifice over the declared one (a needle valve set
    /// otherwise than the experimenter wrote down): a setting that is off, not an effect.
    pub orifice_scale: f64,
    /// The true effects' strength over the nominal of [`truth`]: leak areas, wall
    /// conductance, line time constant, valve ramp and closing delay, tilt and spring and the
    /// friction growth scale with it; the sensor's bandwidth and the regulator's area with
    /// its inverse; the heat exponents' departures from k with it (down to 1). From about
    /// 0.25 (barely visible) to 2 (clearly).
    pub strength: f64,
    /// The carrier frequency of both axes, Hz, as run and as declared in the rig TOML
    /// (`None`: the paper's, undeclared).
    pub carrier_frequency: Option<f64>,
}

impl Case {
    pub fn new(effect: Option<TrueEffect>, axes: usize, pressures: bool, seed: u64) -> Self {
        let kind = effect.map_or("null", TrueEffect::candidate);
        let axes_name = if axes == 1 { "x" } else { "xy" };
        let measured = if pressures { "pressures" } else { "position" };
        Self {
            name: format!("{kind}-{axes_name}-{measured}"),
            effect,
            axes,
            pressures,
            seed,
            duration: 3.999,
            interval: 3e-3,
            step: 2e-5,
            position_noise: 2e-6,
            pressure_noise: 500.0,
            friction_drift: if effect.is_none() { 0.03 } else { 0.0 },
            second: None,
            orifice_scale: 1.0,
            strength: 1.0,
            carrier_frequency: None,
        }
    }

    /// The effects the truth has.
    pub fn effects(&self) -> Vec<TrueEffect> {
        self.effect.into_iter().chain(self.second).collect()
    }

    /// The rig settings the experimenter declares (TOML of `docs/formats.md` section 2): the
    /// paper's settings, which is all the experimenter knows; the truth differs from them.
    pub fn rig_toml(&self) -> String {
        let mut text = "# Synthetic rig (build-tools/src/rig_generator.rs): the paper's Fig. 7 \
             settings.\n[parameters]\n\"x.kp\" = 1.54\n\"y.kp\" = 1.54\n"
            .to_string();
        if let Some(f) = self.carrier_frequency {
            let _ = writeln!(
                text,
                "\"x.carrier_frequency\" = {f}\n\"y.carrier_frequency\" = {f}"
            );
        }
        text
    }

    /// The case's true parameters: `baseline` with the carrier it runs and the flow-control
    /// orifice it really has.
    fn true_params(&self, mut params: WristParams) -> WristParams {
        for a in [&mut params.x, &mut params.y] {
            a.orifice_area *= self.orifice_scale;
            if let Some(f) = self.carrier_frequency {
                a.carrier_frequency = f;
            }
        }
        params
    }
}

/// Every standard case: each true effect with one axis and position only, and with two axes
/// and pressures; the null case both ways.
pub fn standard_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    for (k, effect) in TrueEffect::ALL.iter().enumerate() {
        cases.push(Case::new(Some(*effect), 1, false, 100 + k as u64));
        cases.push(Case::new(Some(*effect), 2, true, 200 + k as u64));
    }
    cases.push(Case::new(None, 1, false, 300));
    cases.push(Case::new(None, 2, true, 301));
    cases
}

/// The true baseline parameters: the paper's with friction and viscous coefficients off
/// their defaults.
pub fn true_baseline() -> WristParams {
    let mut p = WristParams::default();
    for a in [&mut p.x, &mut p.y] {
        a.coulomb_friction *= 1.12;
        a.stiction_friction *= 0.90;
        a.viscous_friction *= 1.25;
    }
    p
}

/// The reference inputs of a case at the sample times: steps of the reference, and on two
/// axes a declared load step on x.
pub fn sampled_inputs(case: &Case) -> (Vec<f64>, Vec<Inputs>) {
    let n = (case.duration / case.interval).round() as usize;
    // The grid of `simulation::simulate`, so that the truth's steps can be the model's.
    let times: Vec<f64> = (0..=n)
        .map(|k| case.duration * k as f64 / n as f64)
        .collect();
    let x_steps = [(0.5, 1.5e-3), (1.5, -1.0e-3), (2.5, 0.5e-3), (3.3, -1.5e-3)];
    let y_steps = [(0.8, -1.2e-3), (1.8, 1.0e-3), (2.8, 0.0), (3.5, 1.5e-3)];
    // The 4 s pattern repeats on longer records, so that 4x the record is 4x the same
    // experiment.
    let level = |steps: &[(f64, f64)], t: f64| {
        let t = t % 4.0;
        steps
            .iter()
            .rev()
            .find(|(at, _)| t >= *at)
            .map_or(0.0, |(_, r)| *r)
    };
    let inputs = times
        .iter()
        .map(|&t| {
            let mut i = Inputs::default();
            i.axes[0].reference = level(&x_steps, t);
            if case.axes == 2 {
                i.axes[1].reference = level(&y_steps, t);
                i.axes[0].load = if t % 4.0 >= 2.0 { 2.0 } else { 0.0 };
            }
            i
        })
        .collect();
    (times, inputs)
}

// ---- the truth ----------------------------------------------------------------------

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
/// Line segment pressures: chamber 1's line at `LINE..LINE + SEG`, chamber 2's after it;
/// segment 0 is at the valve.
const LINE: usize = 9;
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
}

impl TrueWrist {
    fn axis(&self, i: usize) -> &AxisParams {
        self.params.axis(i)
    }

    /// The filling and exhaust exponents of [`TrueEffect::DirectionalPolytropic`]: their
    /// departures from k scaled by the strength, never below 1 (isothermal).
    fn directional_exponents(&self) -> (f64, f64) {
        let k = self.params.gas.heat_capacity_ratio;
        let n = |nominal: f64| (k - self.strength * (k - nominal)).max(1.0);
        (n(truth::FILLING_EXPONENT), n(truth::EXHAUST_EXPONENT))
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
        let o = i * PER_AXIS;
        if self.is(TrueEffect::SecondOrderSensor) {
            y[o + SENSOR]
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

    /// Derivatives of one axis; returns the mass flow drawn from the supply.
    fn axis_rhs(
        &self,
        i: usize,
        t: f64,
        y: &[f64; N],
        d: &AxisDiscrete,
        input: AxisInput,
        dy: &mut [f64; N],
    ) -> f64 {
        let a = self.axis(i);
        let o = i * PER_AXIS;
        let g = &self.params.gas;
        let patm = self.params.atmospheric_pressure;
        let supply = self.supply(y);
        let (x, v) = (y[o + X], y[o + V]);
        let piston = self.piston(i, t, y);
        let (acceleration, velocity) = match d.mode {
            Mode::Stick => (0.0, 0.0),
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
            let port = if lined { y[line] } else { chamber_p };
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
            let m = self.orifice.mass_flow(
                self.strength * truth::INTERNAL_LEAK_AREA,
                y[o + P1],
                y[o + P2],
            );
            flows[0][1] = -m;
            flows[1][1] = m;
        }
        if self.is(TrueEffect::OneChamberOrificeLeak) {
            flows[0][2] = -self.orifice.mass_flow(
                self.strength * truth::ONE_CHAMBER_LEAK_AREA,
                y[o + P1],
                patm,
            );
        }
        if self.is(TrueEffect::OrificeExternalLeak) {
            for side in 0..2 {
                flows[side][2] = -self.orifice.mass_flow(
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

    fn rhs(&self, t: f64, y: &[f64; N], d: &[AxisDiscrete; 2], inputs: &Inputs, dy: &mut [f64; N]) {
        let mut drawn = 0.0;
        for i in 0..2 {
            drawn += self.axis_rhs(i, t, y, &d[i], inputs.axes[i], dy);
        }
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
            if self.piston(i, t, y).sticks(before[o + V], y[o + V], drive) {
                y[o + V] = 0.0;
                d[i].mode = Mode::Stick;
            }
        }
    }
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

/// The measured-data CSV (`docs/formats.md` section 1) of a case: the truth with the case's
/// baseline offsets, its effect, and seeded noise.
pub fn generate_csv(case: &Case) -> String {
    generate_csv_with(case, true_baseline())
}

/// [`generate_csv`] with other true parameters (e.g. other initial pressures).
pub fn generate_csv_with(case: &Case, params: WristParams) -> String {
    let truth = simulate_truth(case, params, true);
    let mut rng = rand::rngs::StdRng::seed_from_u64(case.seed);
    let position_noise = Normal::new(0.0, case.position_noise).expect("sigma");
    let pressure_noise = Normal::new(0.0, case.pressure_noise).expect("sigma");
    let mut header = vec!["time".to_string()];
    for prefix in ["x", "y"].iter().take(case.axes) {
        header.extend([format!("{prefix}.ref"), format!("{prefix}.load")]);
        header.push(format!("{prefix}.position"));
        if case.pressures {
            header.extend([format!("{prefix}.p1"), format!("{prefix}.p2")]);
        }
    }
    let mut text = header.join(",");
    text.push('\n');
    for (k, t) in truth.times.iter().enumerate() {
        let mut row = vec![*t];
        for i in 0..case.axes {
            let input = truth.inputs[k].axes[i];
            row.extend([input.reference, input.load]);
            row.push(truth.position[i][k] + position_noise.sample(&mut rng));
            if case.pressures {
                row.push(truth.p1[i][k] + pressure_noise.sample(&mut rng));
                row.push(truth.p2[i][k] + pressure_noise.sample(&mut rng));
            }
        }
        let cells: Vec<String> = row.iter().map(|v| format!("{v}")).collect();
        let _ = writeln!(text, "{}", cells.join(","));
    }
    text
}

/// Writes a case's CSV and its rig TOML (`NAME.csv`, `NAME.toml`) into `dir`.
pub fn write_case(
    case: &Case,
    dir: &Path,
) -> std::io::Result<(std::path::PathBuf, std::path::PathBuf)> {
    std::fs::create_dir_all(dir)?;
    let csv = dir.join(format!("{}.csv", case.name));
    let toml = dir.join(format!("{}.toml", case.name));
    std::fs::write(&csv, generate_csv(case))?;
    std::fs::write(&toml, case.rig_toml())?;
    Ok((csv, toml))
}
