//! The optional effects of the model (issue 4, `docs/formats.md` section 3): the default model
//! is the paper's as it was written before the effects existed, each effect off is the
//! default model bit for bit, each one on does what its physics says, and at extreme legal
//! parameters everything stays physical.

use std::path::Path;

use vibratory_wrist::io::{data, rig};
use vibratory_wrist::model::axis::{LINE1, LINE2, P1, P2, T1, T2, X};
use vibratory_wrist::model::wrist::SUPPLY;
use vibratory_wrist::model::{AxisInput, Inputs, WristParams};
use vibratory_wrist::simulation::{
    simulate, Configuration, InputSignal, InputTable, Simulation, Trajectory,
};
use vibratory_wrist::solver::SolverSettings;
use vibratory_wrist::variables::{self, Causality};

fn data_path(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// The run of `tests/data/baseline_main.csv` with `configuration`.
fn baseline_run(configuration: &Configuration) -> Trajectory {
    let record = data::load(&data_path("baseline_inputs.csv")).expect("inputs");
    simulate(
        configuration.params,
        configuration.solver,
        &record.input_table(),
        0.8,
        2e-3,
    )
    .expect("stays in the model's domain")
}

fn baseline_configuration() -> Configuration {
    rig::load(&data_path("baseline_rig.toml")).expect("rig settings")
}

/// The largest difference of `trajectory` from the outputs the paper's model wrote before
/// the effect library existed (`tests/data/baseline_main.csv`), relative to each column's
/// largest magnitude.
fn deviation_from_main(trajectory: &Trajectory) -> f64 {
    let mut reader = csv::Reader::from_path(data_path("baseline_main.csv")).expect("fixture");
    let headers = reader.headers().expect("header").clone();
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.expect("row")).collect();
    assert_eq!(rows.len(), trajectory.times.len(), "rows of the fixture");
    let mut worst = 0.0_f64;
    for (column, name) in headers.iter().enumerate().skip(1) {
        let variable = variables::by_name(name).expect("an output of the table");
        let expected: Vec<f64> = rows
            .iter()
            .map(|r| r[column].parse().expect("number"))
            .collect();
        let scale = expected
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()))
            .max(1e-300);
        for (row, e) in expected.iter().enumerate() {
            let t: f64 = rows[row][0].parse().expect("time");
            assert_eq!(t.to_bits(), trajectory.times[row].to_bits(), "time grid");
            let value = variable.output(&trajectory.outputs[row]).expect("output");
            worst = worst.max((value - e).abs() / scale);
        }
    }
    worst
}

/// Number of output values in which `a` and `b` differ, bit for bit.
fn differences(a: &Trajectory, b: &Trajectory) -> usize {
    assert_eq!(a.times.len(), b.times.len(), "time grids");
    let names: Vec<&variables::Variable> = variables::of_causality(Causality::Output).collect();
    a.outputs
        .iter()
        .zip(&b.outputs)
        .map(|(x, y)| {
            names
                .iter()
                .filter(|v| {
                    let (p, q) = (v.output(x).expect("output"), v.output(y).expect("output"));
                    p.to_bits() != q.to_bits() && !(p == 0.0 && q == 0.0)
                })
                .count()
        })
        .sum()
}

/// The fixture was written with eq. (8)'s subsonic shape evaluated through `ln` and `exp`;
/// the model evaluates it by a polynomial within 1e-12 relative
/// (`model::orifice::SHAPE_TOLERANCE`), and the paper's RK4 at 0.2 ms carries that to the
/// outputs of 0.8 s at about that size (1.4e-13 of a column's range). 1e-11 leaves a
/// factor of a hundred and is far below any difference an effect makes
/// (`each_effect_on_changes_its_axis_and_only_the_supply_couples_the_axes`).
#[test]
fn default_model_is_the_paper_model_of_main() {
    let trajectory = baseline_run(&baseline_configuration());
    let deviation = deviation_from_main(&trajectory);
    assert!(
        deviation < 1e-11,
        "largest relative deviation {deviation:e}"
    );
}

/// Parameter settings that switch one effect on, at a moderate strength, on axis `axis`.
fn effect_on(effect: &str, p: &mut WristParams, axis: usize) {
    let a = p.axis_mut(axis);
    match effect {
        "internal_leakage" => a.internal_leakage = 5e-11,
        "external_leakage" => a.external_leakage = 5e-11,
        "heat_transfer" => a.polytropic_exponent = 1.2,
        "tube_dynamics" => a.tube_volume = 0.4e-6,
        "valve_dynamics" => a.valve_time_constant = 2e-3,
        "sensor_lag" => a.sensor_time_constant = 3e-3,
        "constant_load" => a.constant_load = 4.0,
        "pressure_dependent_friction" => a.friction_pressure_coefficient = 5e-6,
        "supply_dynamics" => {
            p.supply_volume = 2e-5;
            p.supply_orifice_area = 2e-8;
        }
        other => panic!("unknown effect {other}"),
    }
}

/// Settings of an effect's secondary parameters that leave the effect off.
fn effect_off_but_touched(effect: &str, p: &mut WristParams) {
    match effect {
        "tube_dynamics" => {
            p.x.tube_time_constant = 7e-3;
            p.y.tube_time_constant = 0.3;
        }
        "supply_dynamics" => p.supply_orifice_area = 3e-7,
        "pressure_dependent_friction" => {
            p.x.friction_pressure_exponent = 0.5;
            p.y.friction_pressure_exponent = 1.7;
        }
        _ => {}
    }
}

const EFFECTS: [&str; 9] = [
    "supply_dynamics",
    "internal_leakage",
    "external_leakage",
    "heat_transfer",
    "tube_dynamics",
    "valve_dynamics",
    "sensor_lag",
    "constant_load",
    "pressure_dependent_friction",
];

#[test]
fn every_effect_parameter_is_an_fmu_parameter_off_by_default() {
    let defaults = Configuration::default();
    for name in [
        "supply_volume",
        "x.internal_leakage",
        "x.external_leakage",
        "x.polytropic_exponent",
        "x.tube_volume",
        "x.valve_time_constant",
        "x.sensor_time_constant",
        "x.constant_load",
        "x.friction_pressure_coefficient",
        "x.wall_heat_conductance",
        "y.internal_leakage",
        "y.friction_pressure_coefficient",
    ] {
        let v = variables::by_name(name).unwrap_or_else(|| panic!("{name} in the table"));
        assert_eq!(v.causality(), Causality::Parameter, "{name}");
        assert_eq!(
            v.parameter(&defaults),
            Some(0.0),
            "{name} is off by default"
        );
        assert!(v.in_range(0.0), "{name}: 0 (off) is legal");
    }
    for name in ["x.sensor_position", "y.p_supply"] {
        let v = variables::by_name(name).expect("effect output");
        assert_eq!(v.causality(), Causality::Output);
    }
    // Appended: the variables of the paper keep their value references.
    assert_eq!(variables::by_name("x.ref").unwrap().value_reference, 0);
    let first_effect = variables::by_name("x.sensor_position")
        .unwrap()
        .value_reference;
    let last_paper = variables::by_name("y.p2_initial").unwrap().value_reference;
    assert!(first_effect > last_paper);
}

#[test]
fn each_effect_off_with_its_other_parameters_changed_is_the_baseline() {
    let base = baseline_run(&baseline_configuration());
    for effect in EFFECTS {
        let mut c = baseline_configuration();
        effect_off_but_touched(effect, &mut c.params);
        assert_eq!(differences(&baseline_run(&c), &base), 0, "{effect}");
    }
}

#[test]
fn each_effect_on_changes_its_axis_and_only_the_supply_couples_the_axes() {
    let base = baseline_run(&baseline_configuration());
    for effect in EFFECTS {
        let mut c = baseline_configuration();
        effect_on(effect, &mut c.params, 0);
        c.params.check_consistency().expect("legal settings");
        let run = baseline_run(&c);
        let moved = |axis: usize| {
            let a = base.signal(axis, |o| o.position);
            let b = run.signal(axis, |o| o.position);
            a.iter()
                .zip(&b)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max)
        };
        assert!(moved(0) > 1e-6, "{effect} changes x by {} m", moved(0));
        if effect == "supply_dynamics" {
            assert!(moved(1) > 1e-6, "the shared supply couples y");
        } else {
            assert_eq!(moved(1), 0.0, "{effect} on x leaves y untouched");
        }
    }
}

// ---- physics of each effect -------------------------------------------------------------

/// Both chambers sealed (flow control valve shut) and the piston held by friction.
fn sealed_and_held() -> WristParams {
    let mut p = WristParams::default();
    for a in [&mut p.x, &mut p.y] {
        a.orifice_area = 0.0;
        a.coulomb_friction = 1e3;
    }
    p
}

fn rest() -> Inputs {
    Inputs::default()
}

/// Pressures of axis x every `interval` up to `duration`.
fn pressures(p: WristParams, inputs: &InputTable, duration: f64, interval: f64) -> Trajectory {
    simulate(p, SolverSettings::default(), inputs, duration, interval)
        .expect("stays in the model's domain")
}

fn constant(inputs: Inputs) -> InputTable {
    InputTable::new(vec![0.0], vec![inputs])
}

#[test]
fn internal_leakage_equalises_sealed_chambers_at_the_laminar_rate() {
    let mut p = sealed_and_held();
    let (p1, p2) = (5.0e5, 2.0e5);
    (p.x.p1_initial, p.x.p2_initial) = (p1, p2);
    p.x.internal_leakage = 5e-11;
    let t = pressures(p, &constant(rest()), 1.0, 1e-2);
    // Eq. (7) with m = C (P1 - P2) out of 1 and into 2, V fixed: the difference decays with
    // rate C k R Ts (1/V1 + 1/V2), and the air (P1 V1 + P2 V2) is conserved.
    let g = p.gas;
    let v0 = p.x.dead_volume;
    let rate = 5e-11 * g.heat_capacity_ratio * g.gas_constant * g.supply_temperature * 2.0 / v0;
    for (k, o) in t.outputs.iter().enumerate() {
        let dp = o.axes[0].p1 - o.axes[0].p2;
        let expected = (p1 - p2) * (-rate * t.times[k]).exp();
        assert!(
            (dp - expected).abs() <= 1e-3 * (p1 - p2),
            "t = {}",
            t.times[k]
        );
        assert!((o.axes[0].p1 + o.axes[0].p2 - (p1 + p2)).abs() < 1e-6 * p1);
    }
    let last = t.outputs.last().unwrap().axes[0];
    assert!((last.p1 - last.p2).abs() < 0.01 * (p1 - p2), "equalised");
}

#[test]
fn external_leakage_empties_a_sealed_chamber_to_the_atmosphere() {
    let mut p = sealed_and_held();
    (p.x.p1_initial, p.x.p2_initial) = (5.0e5, 3.0e5);
    p.x.external_leakage = 5e-11;
    let t = pressures(p, &constant(rest()), 1.5, 1e-2);
    let g = p.gas;
    let rate =
        5e-11 * g.heat_capacity_ratio * g.gas_constant * g.supply_temperature / p.x.dead_volume;
    let patm = p.atmospheric_pressure;
    for (k, o) in t.outputs.iter().enumerate() {
        for (p0, now) in [(5.0e5, o.axes[0].p1), (3.0e5, o.axes[0].p2)] {
            let expected = patm + (p0 - patm) * (-rate * t.times[k]).exp();
            assert!((now - expected).abs() < 1e-3 * (p0 - patm));
            // The flow goes as sqrt(P - Patm) at the atmosphere, a slope the steps cannot
            // follow exactly: within the solver's relative tolerance (1e-4) of it.
            assert!(
                now >= patm * (1.0 - 1e-4),
                "never below the atmosphere: {now}"
            );
        }
    }
    let last = t.outputs.last().unwrap().axes[0];
    assert!(last.p1 - patm < 0.01 * (5.0e5 - patm));
}

/// Eq. 8's law of `p`'s gas and the rate `k R Ts C A / (sqrt(Ts) V)` at which a chamber of
/// the dead volume leaking through an orifice of area `area` empties while choked.
fn choked_emptying(
    p: &WristParams,
    area: f64,
) -> (vibratory_wrist::model::orifice::OrificeLaw, f64) {
    let g = p.gas;
    let law = vibratory_wrist::model::orifice::OrificeLaw::new(&g);
    let rate = g.heat_capacity_ratio * g.gas_constant * g.supply_temperature * law.choked * area
        / (g.supply_temperature.sqrt() * p.x.dead_volume);
    (law, rate)
}

/// The orifice form: a chamber leaking through an orifice of area A to the atmosphere is
/// choked while P > Patm / 0.528 (eq. 8), its flow then `C A P / sqrt(Ts)`, so eq. 7 at
/// fixed volume makes P itself decay exponentially, at the rate `k R Ts C A / (sqrt(Ts) V)`
/// (where the laminar leak makes P - Patm decay), and below that it slows down to the
/// atmosphere, never crossing it.
#[test]
fn an_orifice_leak_empties_a_sealed_chamber_exponentially_while_choked() {
    let mut p = sealed_and_held();
    (p.x.p1_initial, p.x.p2_initial) = (5.0e5, 3.0e5);
    let area = 2e-8;
    p.x.external_leak_area = area;
    let t = pressures(p, &constant(rest()), 2.0, 1e-2);
    let (law, rate) = choked_emptying(&p, area);
    let patm = p.atmospheric_pressure;
    let mut checked = 0;
    for (k, o) in t.outputs.iter().enumerate() {
        for (p0, now) in [(5.0e5, o.axes[0].p1), (3.0e5, o.axes[0].p2)] {
            let expected = p0 * (-rate * t.times[k]).exp();
            if expected > 1.05 * patm / law.critical_ratio {
                assert!(
                    (now - expected).abs() < 1e-3 * p0,
                    "t = {}: {now} against {expected}",
                    t.times[k]
                );
                checked += 1;
            }
            // The flow goes as sqrt(P - Patm) at the atmosphere, a slope the steps cannot
            // follow exactly: within the solver's relative tolerance (1e-4) of it.
            assert!(
                now >= patm * (1.0 - 1e-4),
                "never below the atmosphere: {now}"
            );
        }
    }
    assert!(
        checked > 20,
        "the choked stretch is long enough to check ({checked})"
    );
    let last = t.outputs.last().unwrap().axes[0];
    assert!(
        last.p1 - patm < 0.05 * (5.0e5 - patm),
        "emptied: {}",
        last.p1
    );
}

#[test]
fn a_one_chamber_orifice_leak_empties_that_chamber_alone() {
    let mut p = sealed_and_held();
    (p.x.p1_initial, p.x.p2_initial) = (5.0e5, 5.0e5);
    let area = 2e-8;
    p.x.external_leak_area_2 = area;
    let t = pressures(p, &constant(rest()), 0.5, 1e-2);
    // Chamber 2 empties at the choked rate of eq. 8 (as in the test above), chamber 1 is
    // sealed and stays where it was.
    let (law, rate) = choked_emptying(&p, area);
    for (k, o) in t.outputs.iter().enumerate() {
        let expected = 5.0e5 * (-rate * t.times[k]).exp();
        assert!(
            (o.axes[0].p1 - 5.0e5).abs() < 1.0,
            "chamber 1: {}",
            o.axes[0].p1
        );
        if expected > 1.05 * p.atmospheric_pressure / law.critical_ratio {
            assert!(
                (o.axes[0].p2 - expected).abs() < 5e-4 * 5.0e5,
                "t = {}: {} against {expected}",
                t.times[k],
                o.axes[0].p2
            );
        }
    }
    assert!(t.outputs.last().unwrap().axes[0].p2 < 0.9 * 5.0e5);
}

#[test]
fn heat_transfer_makes_a_sealed_compression_polytropic() {
    // Sealed chambers, no friction, a load pushes the piston: with n the air follows
    // P V^n = const (eq. 7 with m = 0), between the isothermal (n = 1) and the adiabatic k.
    let mut finals = Vec::new();
    for n in [1.0, 1.2, 0.0] {
        let mut p = WristParams::default();
        p.x.orifice_area = 0.0;
        (p.x.coulomb_friction, p.x.stiction_friction) = (0.0, 0.0);
        p.x.viscous_friction = 200.0;
        p.x.polytropic_exponent = n;
        let load = Inputs {
            axes: [
                AxisInput {
                    reference: 0.0,
                    load: -15.0,
                },
                AxisInput::default(),
            ],
        };
        let t = pressures(p, &constant(load), 0.5, 1e-3);
        let exponent = if n == 0.0 { 1.4 } else { n };
        let (a, v0, p0) = (p.x.piston_area, p.x.dead_volume, p.x.p1_initial);
        for o in &t.outputs {
            let x = o.axes[0].position;
            let c1 = o.axes[0].p1 * (v0 + a * x).powf(exponent) / (p0 * v0.powf(exponent));
            let c2 = o.axes[0].p2 * (v0 - a * x).powf(exponent) / (p0 * v0.powf(exponent));
            assert!(
                (c1 - 1.0).abs() < 1e-6 && (c2 - 1.0).abs() < 1e-6,
                "n = {n}"
            );
        }
        let last = t.outputs.last().unwrap().axes[0];
        // At rest the pressures balance the load.
        assert!((a * (last.p1 - last.p2) - 15.0).abs() < 0.05);
        finals.push(last.position);
    }
    // The stiffer the gas (larger n), the less the load compresses it.
    assert!(finals[0] < finals[1] && finals[1] < finals[2], "{finals:?}");
}

#[test]
fn wall_heat_flow_brings_a_sealed_compression_to_the_isothermal_state() {
    // Sealed chambers, no friction, a load pushes the piston: at first the air is
    // compressed nearly adiabatically and warms, then the walls take the heat away and
    // the air ends isothermal at Ts with P V = P0 V0 (its mass is sealed in), at the
    // position of the isothermal (n = 1) polytropic model.
    let settle = |configure: &dyn Fn(&mut WristParams)| {
        let mut p = WristParams::default();
        p.x.orifice_area = 0.0;
        (p.x.coulomb_friction, p.x.stiction_friction) = (0.0, 0.0);
        p.x.viscous_friction = 200.0;
        configure(&mut p);
        let load = Inputs {
            axes: [
                AxisInput {
                    reference: 0.0,
                    load: -15.0,
                },
                AxisInput::default(),
            ],
        };
        let mut sim = Simulation::new(p, SolverSettings::default(), 0.0, &load);
        let mut hottest: f64 = 0.0;
        for k in 1..=800 {
            sim.advance_to(k as f64 * 1e-2, &load)
                .expect("stays in the model's domain");
            hottest = hottest.max(sim.state.axis(0)[T1]);
        }
        (p, *sim.state.axis(0), hottest)
    };
    let (p, walled, hottest) = settle(&|p| p.x.wall_heat_conductance = 0.02);
    let (_, isothermal, _) = settle(&|p| p.x.polytropic_exponent = 1.0);
    let ts = p.gas.supply_temperature;
    assert!(
        hottest > ts + 1.0,
        "the compressed chamber warms first: {hottest} K"
    );
    assert!((walled[T1] - ts).abs() < 1e-3 && (walled[T2] - ts).abs() < 1e-3);
    let (a, v0, p0) = (p.x.piston_area, p.x.dead_volume, p.x.p1_initial);
    let x = walled[X];
    assert!((walled[P1] * (v0 + a * x) / (p0 * v0) - 1.0).abs() < 1e-6);
    assert!((walled[P2] * (v0 - a * x) / (p0 * v0) - 1.0).abs() < 1e-6);
    assert!((x - isothermal[X]).abs() < 1e-7, "{x} vs {}", isothermal[X]);
}

/// Chamber 1 charged from the atmosphere, piston held: the time P1 needs to reach
/// `Patm + fraction (Ps - Patm)`. The run starts a quarter carrier period in (E = +Em, so
/// valve 1 starts closed), then a huge positive control error commands it open for good.
fn charge_time(p: WristParams, fraction: f64) -> f64 {
    switch_time(p, fraction, true)
}

/// Chamber 1 vented from the supply, piston held: the time P1 needs to fall to
/// `Patm + (1 - fraction) (Ps - Patm)`. The run starts three quarters of a carrier period in
/// (E = -Em, so valve 1 starts open), then a huge negative control error commands it off
/// for good.
fn vent_time(p: WristParams, fraction: f64) -> f64 {
    switch_time(p, fraction, false)
}

/// [`charge_time`] (`charge`) or [`vent_time`].
fn switch_time(p: WristParams, fraction: f64, charge: bool) -> f64 {
    let mut p = p;
    p.x.kp = 100.0;
    p.x.coulomb_friction = 1e3;
    let (patm, ps) = (p.atmospheric_pressure, p.supply_pressure);
    let (from, target, reference, phase) = if charge {
        (patm, patm + fraction * (ps - patm), 0.004, 0.25)
    } else {
        (ps, patm + (1.0 - fraction) * (ps - patm), -0.004, 0.75)
    };
    (p.x.p1_initial, p.x.p2_initial) = (from, from);
    let step = |r| Inputs {
        axes: [
            AxisInput {
                reference: r,
                load: 0.0,
            },
            AxisInput::default(),
        ],
    };
    let t0 = phase / p.x.carrier_frequency;
    let inputs = InputTable::new(vec![t0, t0 + 1e-9], vec![step(0.0), step(reference)]);
    let mut sim = Simulation::new(p, SolverSettings::default(), t0, &inputs.at(t0));
    assert_eq!(
        sim.state.discrete[0].valve1.open, !charge,
        "valve 1 at the start"
    );
    let interval = 2e-5;
    let mut before = (t0, sim.state.axis(0)[P1]);
    for k in 1..=5000 {
        let t = t0 + k as f64 * interval;
        sim.advance_to(t, &inputs)
            .expect("stays in the model's domain");
        let now = sim.state.axis(0)[P1];
        if (now >= target) == charge {
            // Linear interpolation between the samples around the crossing.
            return before.0 + interval * (target - before.1) / (now - before.1);
        }
        before = (t, now);
    }
    panic!("P1 never reached {target} Pa");
}

#[test]
fn tube_delays_the_chamber_pressure_by_its_time_constant() {
    let base = WristParams::default();
    let (vt, tau) = (0.3e-6, 2e-3);
    let mut lined = base;
    (lined.x.tube_volume, lined.x.tube_time_constant) = (vt, tau);
    // While the valve flow is choked it does not depend on the line pressure, so line and
    // chamber fill as in the lumped model and the chamber lags the line: by
    // tau Vc / (Vc + Vt) (the RC lag of a series line volume).
    let vc = base.x.dead_volume - vt;
    let expected = tau * vc / (vc + vt);
    let delay = charge_time(lined, 0.25) - charge_time(base, 0.25);
    eprintln!("tube: delay {delay} s, expected {expected} s");
    assert!(
        (delay - expected).abs() < 0.02 * expected,
        "delay {delay} s, expected {expected} s"
    );
}

#[test]
fn spool_travel_delays_the_charge_by_its_time_constant() {
    let base = WristParams::default();
    let tau = 3e-3;
    let mut slow = base;
    slow.x.valve_time_constant = tau;
    // The choked supply flow is proportional to the opening 1 - exp(-t/tau), whose deficit
    // integrates to tau: the charge lags by tau, a little more because the closing exhaust
    // path still vents some air.
    let mut settled = slow;
    settled.x.valve_time_constant = 0.0;
    let delay = charge_time(slow, 0.25) - charge_time(settled, 0.25);
    eprintln!("spool: delay {delay} s for tau {tau} s");
    assert!(
        delay > 0.9 * tau && delay < 1.5 * tau,
        "delay {delay} s for tau {tau} s"
    );
}

#[test]
fn sensor_lag_delays_what_the_controller_sees() {
    let mut p = WristParams::default();
    let tau = 4e-3;
    p.x.sensor_time_constant = tau;
    let interval = 1e-4;
    let t = pressures(p, &constant(rest()), 0.6, interval);
    let x = t.signal(0, |o| o.position);
    let s = t.signal(0, |o| o.sensor_position);
    let u = t.signal(0, |o| o.control);
    // The reading is the first-order low-pass of the position (trapezoidal filter of the
    // recorded position as an independent check).
    let mut filtered = s[0];
    let mut worst: f64 = 0.0;
    let amplitude = x.iter().cloned().fold(0.0, |m: f64, v| m.max(v.abs()));
    for k in 1..x.len() {
        let a = interval / tau;
        filtered = (filtered * (1.0 - 0.5 * a) + 0.5 * a * (x[k] + x[k - 1])) / (1.0 + 0.5 * a);
        worst = worst.max((filtered - s[k]).abs());
    }
    assert!(
        worst < 0.01 * amplitude,
        "filter error {worst} of {amplitude}"
    );
    // The controller (Ki = 0) acts on the reading, not on the position: u = -Kp Ks x_s.
    let gain = p.x.kp * p.x.sensor_gain;
    for k in 0..x.len() {
        assert!((u[k] + gain * s[k]).abs() < 1e-9 * gain * amplitude.max(1e-6));
    }
    // And the reading lags: the cross-correlation of x and x_s peaks at a positive lag.
    let lag = best_lag(&x[2000..], &s[2000..], 100);
    let lag = lag as f64 * interval;
    eprintln!("sensor: lag {lag} s for tau {tau} s, filter error {worst} m");
    assert!(lag > 0.3 * tau && lag < 1.5 * tau, "lag {lag} s");
}

#[test]
fn a_second_order_sensor_is_a_first_order_lag_of_a_filtered_position() {
    let mut p = WristParams::default();
    let (tau, filter) = (3e-3, 2e-3);
    (p.x.sensor_time_constant, p.x.sensor_filter_time_constant) = (tau, filter);
    let interval = 1e-4;
    let t = pressures(p, &constant(rest()), 0.6, interval);
    let x = t.signal(0, |o| o.position);
    let s = t.signal(0, |o| o.sensor_position);
    // Two first-order stages in series (trapezoidal filters of the recorded position, an
    // independent check of the two real poles).
    let stage = |input: &[f64], tau: f64, start: f64| {
        let a = interval / tau;
        let mut out = vec![start];
        for k in 1..input.len() {
            let last = out[k - 1];
            out.push(
                (last * (1.0 - 0.5 * a) + 0.5 * a * (input[k] + input[k - 1])) / (1.0 + 0.5 * a),
            );
        }
        out
    };
    let twice = stage(&stage(&x, filter, s[0]), tau, s[0]);
    let amplitude = x.iter().cloned().fold(0.0, |m: f64, v| m.max(v.abs()));
    let worst = twice
        .iter()
        .zip(&s)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let once = stage(&x, tau, s[0]);
    let first_order = once
        .iter()
        .zip(&s)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("second-order sensor: error {worst} m, a first-order lag's {first_order} m");
    assert!(
        worst < 0.01 * amplitude,
        "filter error {worst} of {amplitude}"
    );
    assert!(
        first_order > 5.0 * worst,
        "first-order {first_order}, second {worst}"
    );
    // The lag of two poles is the sum of their time constants at low frequency.
    let lag = best_lag(&x[2000..], &s[2000..], 150) as f64 * interval;
    assert!(
        lag > 0.3 * (tau + filter) && lag < 1.5 * (tau + filter),
        "lag {lag} s"
    );
}

#[test]
fn a_spool_opens_with_its_time_constant_and_closes_with_its_closing_one() {
    let base = WristParams::default();
    let (opening, closing) = (2e-3, 6e-3);
    let mut spool = base;
    (
        spool.x.valve_time_constant,
        spool.x.valve_closing_time_constant,
    ) = (opening, closing);
    // As in `spool_travel_delays_the_charge_by_its_time_constant`: the charge lags by about
    // the opening's time constant, the venting (the exhaust path opening as the spool
    // closes) by about the closing's.
    let charge = charge_time(spool, 0.25) - charge_time(base, 0.25);
    let vent = vent_time(spool, 0.25) - vent_time(base, 0.25);
    eprintln!("spool: charge {charge} s for {opening} s, vent {vent} s for {closing} s");
    assert!(
        charge > 0.9 * opening && charge < 1.5 * opening,
        "charge delay {charge} s for an opening of {opening} s"
    );
    assert!(
        vent > 0.9 * closing && vent < 1.5 * closing,
        "vent delay {vent} s for a closing of {closing} s"
    );
}

/// The shift (in samples, 0..max) of `b` behind `a` that correlates them best.
fn best_lag(a: &[f64], b: &[f64], max: usize) -> usize {
    let n = a.len() - max;
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (ma, mb) = (mean(a), mean(b));
    (0..max)
        .max_by(|&i, &j| {
            let c = |lag: usize| -> f64 {
                (0..n).map(|k| (a[k] - ma) * (b[k + lag] - mb)).sum::<f64>()
            };
            c(i).total_cmp(&c(j))
        })
        .unwrap()
}

fn mean_position(p: WristParams, axis: usize) -> f64 {
    let t = pressures(p, &constant(rest()), 2.0, 1e-3);
    let x = t.signal(axis, |o| o.position);
    let tail = &x[1000..];
    tail.iter().sum::<f64>() / tail.len() as f64
}

#[test]
fn constant_load_shifts_the_mean_position_its_way_and_acts_as_a_load() {
    let base = mean_position(WristParams::default(), 0);
    let mut pushed = WristParams::default();
    pushed.x.constant_load = 5.0;
    let mut pulled = WristParams::default();
    pulled.x.constant_load = -5.0;
    let (up, down) = (mean_position(pushed, 0), mean_position(pulled, 0));
    assert!(up > base + 1e-5 && down < base - 1e-5, "{down} {base} {up}");
    // The undeclared force is a load: the same as declaring it in x.load (eq. 9's F_l).
    let declared = Inputs {
        axes: [
            AxisInput {
                reference: 0.0,
                load: 5.0,
            },
            AxisInput::default(),
        ],
    };
    let a = pressures(pushed, &constant(rest()), 0.5, 1e-3);
    let b = pressures(WristParams::default(), &constant(declared), 0.5, 1e-3);
    assert_eq!(a.signal(0, |o| o.position), b.signal(0, |o| o.position));
}

/// Where the x piston stands after 0.2 s with both chambers of `p` sealed at `chamber`
/// (Pa absolute, no net pressure force) under a load of 1.2 times the paper's breakaway
/// force, m: exactly 0 while the seals hold it.
fn x_under_breakaway_load(mut p: WristParams, chamber: f64) -> f64 {
    p.x.orifice_area = 0.0;
    (p.x.p1_initial, p.x.p2_initial) = (chamber, chamber);
    let load = Inputs {
        axes: [
            AxisInput {
                reference: 0.0,
                load: 1.2 * breakaway(&p),
            },
            AxisInput::default(),
        ],
    };
    let t = pressures(p, &constant(load), 0.2, 1e-3);
    t.signal(0, |o| o.position).last().copied().unwrap()
}

/// The paper's breakaway force of the x axis, Fcoul + Fstic (Fig. 4), N.
fn breakaway(p: &WristParams) -> f64 {
    p.x.coulomb_friction + p.x.stiction_friction
}

#[test]
fn pressure_dependent_friction_holds_a_load_the_paper_friction_cannot() {
    // Sealed chambers at 5 bar each: no net pressure force; a load a little above the
    // paper's breakaway force moves the piston, unless friction grows with pressure.
    let mut p = WristParams::default();
    let moved = x_under_breakaway_load(p, 5e5);
    assert!(moved > 1e-4, "paper friction lets go: x = {moved}");
    // c_p * gauge = 0.3 breakaway: the raised breakaway exceeds the load.
    let gauge = 2.0 * (5e5 - p.atmospheric_pressure);
    p.x.friction_pressure_coefficient = 0.3 * breakaway(&p) / gauge;
    let held = x_under_breakaway_load(p, 5e5);
    assert_eq!(held, 0.0, "pressure-loaded seals hold");
}

/// The power-law form: each chamber's gauge pressure g to the power m, in units of 1 bar
/// (`friction_pressure_exponent`). Sealed at 4 bar gauge each, the seals are loaded by
/// 2 * 4^m bar: 8 bar linear, 4 bar at m = 0.5, 16 bar at m = 1.5. The coefficient that
/// raises the breakaway force by 0.3 of itself when linear (and holds a load of 1.2
/// breakaways) raises it by 0.15 at m = 0.5, and the load moves the piston (some 50 um,
/// until the sealed air stops it); at m = 1.5 by 0.6, and it holds.
#[test]
fn a_power_law_seal_loads_by_each_chambers_pressure_to_its_exponent() {
    let run = |m: f64| {
        let mut p = WristParams::default();
        p.x.friction_pressure_coefficient = 0.3 * breakaway(&p) / 8e5;
        p.x.friction_pressure_exponent = m;
        x_under_breakaway_load(p, p.atmospheric_pressure + 4e5)
    };
    assert_eq!(run(1.0), 0.0, "linear: held");
    let moved = run(0.5);
    assert!(
        moved > 1e-6,
        "m = 0.5: the load moves the piston: x = {moved}"
    );
    assert_eq!(run(1.5), 0.0, "m = 1.5: held");
}

#[test]
fn supply_pressure_sags_while_valves_draw_and_more_through_a_smaller_regulator() {
    let sag = |area: f64| {
        let p = WristParams {
            supply_volume: 2e-5,
            supply_orifice_area: area,
            ..WristParams::default()
        };
        let t = pressures(p, &constant(rest()), 1.0, 1e-3);
        let ps = t.signal(0, |o| o.p_supply);
        assert_eq!(ps[0], p.supply_pressure, "starts at Ps");
        assert_eq!(ps, t.signal(1, |o| o.p_supply), "one supply for both axes");
        let tail = &ps[500..];
        let mean = tail.iter().sum::<f64>() / tail.len() as f64;
        assert!(tail
            .iter()
            .all(|&v| v <= p.supply_pressure && v > p.atmospheric_pressure));
        p.supply_pressure - mean
    };
    let (narrow, wide) = (sag(1e-8), sag(1e-7));
    eprintln!("supply: mean sag {narrow} Pa (A_r 1e-8 m2), {wide} Pa (1e-7 m2)");
    assert!(narrow > 0.05 * 5e5, "a narrow regulator sags: {narrow} Pa");
    assert!(wide > 0.0 && wide < 0.5 * narrow, "{wide} vs {narrow}");
}

/// The pressure-regulator form: a delivery G_r (Ps - P_sup) in place of the orifice. At the
/// steady mean the delivery equals the valves' mean demand, which hardly depends on a sag of
/// a few per cent of Ps, so the mean sag goes as 1 / G_r: doubling the conductance halves it
/// (an orifice's sag goes as 1 / A_r^2 near equal pressures instead).
#[test]
fn a_proportional_regulator_sags_in_inverse_proportion_to_its_conductance() {
    let sag = |conductance: f64| {
        let p = WristParams {
            supply_volume: 2e-5,
            supply_orifice_area: 0.0,
            supply_regulator_conductance: conductance,
            ..WristParams::default()
        };
        let t = pressures(p, &constant(rest()), 1.0, 1e-3);
        let tail = &t.signal(0, |o| o.p_supply)[500..];
        p.supply_pressure - tail.iter().sum::<f64>() / tail.len() as f64
    };
    let (soft, stiff) = (sag(4e-9), sag(8e-9));
    eprintln!("regulator: mean sag {soft} Pa (G_r 4e-9), {stiff} Pa (8e-9)");
    assert!(
        soft > 2e3 && soft < 0.1 * 5e5,
        "a visible sag of a few per cent: {soft} Pa"
    );
    let ratio = soft / stiff;
    assert!(
        (ratio - 2.0).abs() < 0.2,
        "sag ratio {ratio}, expected about 2"
    );
}

// ---- extreme but legal parameters -----------------------------------------------------

/// Every state physical at every step: no NaN, Patm/2 < P < 1.05 Ps, |x| <= stroke / 2.
/// A load beyond the cylinder's force (`overload`) may compress a chamber above Ps against
/// the end stop: at most adiabatically from Ps, `Ps (V0 / (V0 - A stroke/2))^k`.
fn assert_physical(p: WristParams, label: &str, overload: bool) {
    let step = |r: f64, l: f64| Inputs {
        axes: [
            AxisInput {
                reference: r,
                load: l,
            },
            AxisInput {
                reference: -r,
                load: 0.0,
            },
        ],
    };
    let inputs = InputTable::new(
        vec![0.0, 0.3, 0.3001, 0.6, 0.6001, 0.9],
        vec![
            step(0.0, 0.0),
            step(0.0, 0.0),
            step(0.004, 0.0),
            step(0.004, 0.0),
            step(-0.006, 20.0),
            step(-0.006, 20.0),
        ],
    );
    let mut sim = Simulation::new(p, SolverSettings::default(), 0.0, &inputs.at(0.0));
    let low = 0.5 * p.atmospheric_pressure;
    let mut high = 1.05 * p.supply_pressure;
    if overload {
        let (v0, a, s) = (p.x.dead_volume, p.x.piston_area, p.x.stroke);
        high *= (v0 / (v0 - 0.5 * a * s)).powf(p.gas.heat_capacity_ratio);
    }
    for k in 1..=1200 {
        sim.advance_to(k as f64 * 1e-3, &inputs)
            .expect("stays in the model's domain");
        let y = &sim.state.y;
        assert!(
            y.iter().all(|v| v.is_finite()),
            "{label}: finite at step {k}"
        );
        assert!(
            y[SUPPLY] > low && y[SUPPLY] < high,
            "{label}: supply {}",
            y[SUPPLY]
        );
        for (axis, a) in [p.x, p.y].iter().enumerate() {
            let s = sim.state.axis(axis);
            let mut ps = vec![s[P1], s[P2]];
            if a.tube_volume > 0.0 {
                ps.extend([s[LINE1], s[LINE2]]);
            }
            for pressure in ps {
                assert!(pressure > low && pressure < high, "{label}: P = {pressure}");
            }
            assert!(s[X].abs() <= 0.5 * a.stroke, "{label}: x = {}", s[X]);
        }
    }
}

#[test]
fn extreme_legal_parameters_stay_physical() {
    let mut cases: Vec<(&str, WristParams)> = Vec::new();
    let mut add = |label, edit: &dyn Fn(&mut WristParams)| {
        let mut p = WristParams::default();
        edit(&mut p);
        p.check_consistency().expect(label);
        cases.push((label, p));
    };
    let max = |name: &str| variables::by_name(name).unwrap().max;
    add("internal leakage max", &|p| {
        p.x.internal_leakage = max("x.internal_leakage")
    });
    add("external leakage max", &|p| {
        p.x.external_leakage = max("x.external_leakage");
        p.y.external_leakage = max("y.external_leakage")
    });
    add("isothermal", &|p| p.x.polytropic_exponent = 1.0);
    add("adiabatic given", &|p| p.x.polytropic_exponent = 1.4);
    add("largest wall heat flow", &|p| {
        p.x.wall_heat_conductance = max("x.wall_heat_conductance")
    });
    add("largest line, fastest", &|p| {
        let chamber = p.x.dead_volume - 0.5 * p.x.stroke * p.x.piston_area;
        p.x.tube_volume = 0.5 * chamber;
        p.x.tube_time_constant = 2e-4;
    });
    add("largest line, slowest", &|p| {
        let chamber = p.x.dead_volume - 0.5 * p.x.stroke * p.x.piston_area;
        p.x.tube_volume = 0.5 * chamber;
        p.x.tube_time_constant = 1.0;
    });
    // Filling time V_t Ps / (k R Ts m_choked) = 0.14 ms at Table 1 (eq. 7, 8).
    add("smallest line, fastest", &|p| {
        p.x.tube_volume = 2e-9;
        p.x.tube_time_constant = 2e-4;
    });
    add("fastest spool", &|p| p.x.valve_time_constant = 1e-4);
    add("slowest spool", &|p| p.x.valve_time_constant = 1.0);
    add("fastest sensor", &|p| p.x.sensor_time_constant = 1e-4);
    add("slowest sensor", &|p| p.x.sensor_time_constant = 1.0);
    add("largest load", &|p| {
        p.x.constant_load = max("x.constant_load")
    });
    add("largest negative load", &|p| p.y.constant_load = -1e3);
    add("largest pressure friction", &|p| {
        p.x.friction_pressure_coefficient = max("x.friction_pressure_coefficient")
    });
    add("smallest supply, widest regulator", &|p| {
        p.supply_volume = 1e-5;
        p.supply_orifice_area = max("supply_orifice_area");
    });
    add("smallest supply, stiffest proportional regulator", &|p| {
        p.supply_volume = 1e-5;
        p.supply_orifice_area = 0.0;
        p.supply_regulator_conductance = max("supply_regulator_conductance");
    });
    add("supply without regulator", &|p| {
        p.supply_volume = 1e-5;
        p.supply_orifice_area = 0.0;
    });
    add("largest supply", &|p| p.supply_volume = 1.0);
    add("everything at once", &|p| {
        for axis in 0..2 {
            for effect in EFFECTS {
                effect_on(effect, p, axis);
            }
        }
    });
    for (label, p) in cases {
        assert_physical(p, label, label.contains("load"));
    }
}

#[test]
fn illegal_effect_settings_are_errors_naming_the_parameter() {
    for (key, value) in [
        ("x.polytropic_exponent", "0.5"),
        ("y.polytropic_exponent", "1.5"),
        ("x.sensor_time_constant", "1e-5"),
        ("y.valve_time_constant", "1e-6"),
        ("x.sensor_filter_time_constant", "1e-3"),
        ("y.valve_closing_time_constant", "1e-3"),
        (
            "x.wall_heat_conductance",
            "0.1\n\"x.polytropic_exponent\" = 1.2",
        ),
        ("supply_volume", "1e-7"),
        ("x.tube_volume", "1e-6"),
        ("y.tube_volume", "1e-12"),
    ] {
        let text = format!("[parameters]\n\"{key}\" = {value}\n");
        let error = rig::parse(&text, Path::new("rig.toml"), Configuration::default())
            .expect_err(key)
            .to_string();
        assert!(error.contains(key), "{error}");
    }
    let text = "[parameters]\n\"x.tube_volume\" = 1e-7\n\"x.tube_time_constant\" = 1e-4\n";
    let error = rig::parse(text, Path::new("rig.toml"), Configuration::default())
        .expect_err("too fast a line")
        .to_string();
    assert!(error.contains("x.tube_time_constant"), "{error}");
}

#[test]
fn effect_parameters_round_trip_through_the_rig_toml_and_the_variable_table() {
    let mut c = Configuration::default();
    for axis in 0..2 {
        for effect in EFFECTS {
            effect_on(effect, &mut c.params, axis);
        }
    }
    let text = rig::to_toml(&c, "all effects on");
    let back = rig::parse(
        &text,
        Path::new("calibrated.toml"),
        Configuration::default(),
    )
    .expect("the written TOML is valid rig settings");
    assert_eq!(back, c);
    // Set through the table by name, as an FMU importer or a rig TOML does.
    let mut d = Configuration::default();
    for (name, value) in [
        ("x.internal_leakage", 1e-11),
        ("y.sensor_time_constant", 2e-3),
        ("supply_volume", 1e-4),
    ] {
        let v = variables::by_name(name).unwrap();
        v.check(value).expect("in range");
        assert!(v.set_parameter(&mut d, value));
        assert_eq!(v.parameter(&d), Some(value));
    }
    assert_eq!(d.params.x.internal_leakage, 1e-11);
    assert_eq!(d.params.y.sensor_time_constant, 2e-3);
    assert_eq!(d.params.supply_volume, 1e-4);
}
