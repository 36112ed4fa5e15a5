//! The optional effects of the model (issue 4, `docs/formats.md` section 3): the default model
//! is the paper's as it was written before the effects existed, each effect off is the
//! default model bit for bit, each one on does what its physics says, and at extreme legal
//! parameters everything stays physical.
//!
//! Here the effects against the paper's model (off = the baseline bit for bit, on = its
//! axis only); `physics.rs` each effect's physics, `extremes.rs` extreme and illegal
//! settings.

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

mod extremes;
mod physics;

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
