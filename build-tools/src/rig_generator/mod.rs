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
//! | leak across the piston through a short passage, ISO 6358 (critical ratio 0.3) | `internal_leakage`: laminar C_i (P1 - P2), or an orifice by eq. 8 (critical ratio 0.528) |
//! | leak to the atmosphere through a short passage, ISO 6358 (critical ratio 0.3) | `external_leakage`: laminar C_e (P - Patm), or an orifice by eq. 8 |
//! | energy balance per flow (each inflow at its source's temperature, outflow at T), wall heat flow with a convection coefficient growing with the flow, h A (1 + |m| / m_ref) | `heat_transfer`: polytropic exponent, or constant h A with the net flow's temperature |
//! | line of four volumes and four resistances (an RC ladder) | `tube_dynamics`: one lumped line |
//! | linear spool ramp, closing delay growing with chamber pressure | `valve_dynamics`: first-order spool, its own closing time constant, or other fixed delays |
//! | second-order sensor (40 Hz, damping 0.8: a complex pair) | `sensor_lag`: first-order, or two real poles |
//! | gravity on a 15 degree tilt plus a hose spring of 300 N/m stiffening with the displacement, k x (1 + (x / 1.5 mm)^2) | `constant_load`: a constant force, or a linear spring |
//! | Coulomb ~ gauge^0.8 and stiction ~ gauge, per chamber | `pressure_dependent_friction`: Coulomb linear in the gauge sum |
//! | exponents 1.3 for each flow in, 1.1 for each flow out, their mean for the volume work | `heat_transfer`: one polytropic n, or charging/discharging exponents on the net flow with a free volume-work exponent |
//! | a leak by ISO 6358 from chamber 1 to the atmosphere | `external_leakage` `chamber_1`: laminar, or an orifice by eq. 8 |
//! | one polytropic process, n = 1.2: the air at `T = Ts (P / Ps)^((n-1)/n)` (at the supply pressure the supply's temperature), so `dP/dt = n (R T m - P dV/dt) / V` | `heat_transfer` `polytropic`: n in place of k in eq. 7, the flow at Ts |
//! | a supply hose without volume: the pressure at the valves `Ps - R m` with m the flow both axes draw | `supply_dynamics`: a supply volume refilled through an orifice or a regulator |
//! | a sensor filter of four equal first-order stages (6 ms in all) | `sensor_lag`: first-order, or two real poles |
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

mod true_wrist;

pub use true_wrist::{leak_flow, simulate_truth, Truth};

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
    /// A leak by ISO 6358 from chamber 1 alone to the atmosphere: a worn fitting.
    OneChamberOrificeLeak,
    /// Heat exchange as one polytropic process of the chamber's air, `T = Ts (P /
    /// Ps)^((n-1)/n)`: the textbook reduced model, with the inflow's energy at the chamber's
    /// temperature that relation gives, not at the supply's.
    PolytropicProcess,
    /// The supply reached through a long hose: a resistance without volume, so that the
    /// pressure at the valves drops in proportion to the flow both axes draw at each
    /// instant (no state, no time constant).
    SupplyHoseDrop,
    /// A position sensor behind a filter of four equal first-order stages (a
    /// converter's and a conditioning amplifier's filters in series): nearly a delay.
    SensorFilterChain,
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
            TrueEffect::PolytropicProcess => "heat_transfer",
            TrueEffect::SupplyHoseDrop => "supply_dynamics",
            TrueEffect::SensorFilterChain => "sensor_lag",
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
    /// Leak paths (effective areas: the sonic conductance of an eq. 8 orifice of that
    /// area), m^2.
    pub const INTERNAL_LEAK_AREA: f64 = 4e-9;
    pub const EXTERNAL_LEAK_AREA: f64 = 3e-9;
    /// Critical pressure ratio b of the leak paths' ISO 6358 law: data sheets of fittings
    /// and short passages give 0.2-0.5; eq. 8's nozzle has 0.528, so the two laws differ
    /// most in the subsonic range, where a chamber near the atmosphere leaks.
    pub const LEAK_CRITICAL_RATIO: f64 = 0.3;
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
    /// Exponent of the polytropic process: the middle of the 1.1-1.3 that fast-cycling
    /// cylinders are reported with, between isothermal (1) and adiabatic (k = 1.4).
    pub const POLYTROPIC_EXPONENT: f64 = 1.2;
    /// The supply hose's resistance, Pa per kg/s: some 0.2 bar at the 1e-4 kg/s both
    /// axes draw on average (a few metres of a 4 mm hose).
    pub const SUPPLY_HOSE_RESISTANCE: f64 = 2e8;
    /// Each of the sensor filter's four stages, s: 6 ms of lag in all, as the 40 Hz pair.
    pub const SENSOR_STAGE_TIME_CONSTANT: f64 = 1.5e-3;
    /// The smooth friction law's breakaway velocity, m/s: the Fig. 4 plateau velocity,
    /// near where the paper's stiction has decayed.
    pub const SMOOTH_BREAKAWAY_VELOCITY: f64 = 5e-3;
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
    /// The rig's true supply gauge pressure over the declared one (a regulator set by a
    /// gauge read otherwise): a setting, not an effect.
    pub supply_scale: f64,
    /// The rig's true moving mass over the declared one (a gripper or payload heavier than
    /// the rig TOML says): a setting, not an effect of the vocabulary.
    pub mass_scale: f64,
    /// The rig's position sensor against the declared one: its reading is
    /// `sensor_scale x + sensor_offset` (a gain calibrated otherwise, a sensor zeroed off
    /// the stroke's centre); the loop closes on that reading. Settings, not effects.
    pub sensor_scale: f64,
    pub sensor_offset: f64,
    /// The truth's seal friction as a smooth law of the velocity without a stick phase
    /// (`true_wrist::smooth_friction`, as a simulator written elsewhere would have it), not
    /// the model's Fig. 4 law with stick and slip: the baseline's form, not an effect.
    pub smooth_friction: bool,
    /// Relative uncertainties the experimenter declares in the rig TOML's `[uncertainty]`
    /// table, by FMU name.
    pub uncertainty: Vec<(String, f64)>,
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
            supply_scale: 1.0,
            mass_scale: 1.0,
            sensor_scale: 1.0,
            sensor_offset: 0.0,
            smooth_friction: false,
            uncertainty: Vec::new(),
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
        let mut text = "# Synthetic rig (build-tools/src/rig_generator/): the paper's Fig. 7 \
             settings.\n[parameters]\n\"x.kp\" = 1.54\n\"y.kp\" = 1.54\n"
            .to_string();
        if let Some(f) = self.carrier_frequency {
            let _ = writeln!(
                text,
                "\"x.carrier_frequency\" = {f}\n\"y.carrier_frequency\" = {f}"
            );
        }
        if !self.uncertainty.is_empty() {
            text.push_str("\n[uncertainty]\n");
            for (name, u) in &self.uncertainty {
                let _ = writeln!(text, "\"{name}\" = {u}");
            }
        }
        text
    }

    /// The case's true parameters: `baseline` with the carrier it runs and the flow-control
    /// orifice, supply pressure and moving mass it really has.
    fn true_params(&self, mut params: WristParams) -> WristParams {
        if self.supply_scale != 1.0 {
            params.supply_pressure = params.atmospheric_pressure
                + self.supply_scale * (params.supply_pressure - params.atmospheric_pressure);
        }
        for a in [&mut params.x, &mut params.y] {
            a.orifice_area *= self.orifice_scale;
            a.mass *= self.mass_scale;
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
