//! The synthetic rig-data generator of `build-tools/src/rig_generator/`: its files are valid
//! measured data, its baseline is the paper's model, its noise is what it claims, and each
//! true effect leaves a mark in the data larger than the noise.

use crate::common;

use build_tools::rig_generator::{
    generate_csv, sampled_inputs, simulate_truth, standard_cases, true_baseline, write_case, Case,
    TrueEffect,
};
use vibratory_wrist::io::{data, rig};
use vibratory_wrist::model::WristParams;
use vibratory_wrist::simulation::{simulate, InputTable};
use vibratory_wrist::solver::SolverSettings;

fn rms(a: &[f64], b: &[f64]) -> f64 {
    (a.iter().zip(b).map(|(p, q)| (p - q).powi(2)).sum::<f64>() / a.len() as f64).sqrt()
}

#[test]
fn every_generated_file_is_valid_measured_data() {
    // `RIG_GENERATOR_OUT=DIR` keeps the files (CSV + rig TOML per case) in DIR.
    let keep = std::env::var_os("RIG_GENERATOR_OUT").map(std::path::PathBuf::from);
    let dir = keep
        .clone()
        .unwrap_or_else(|| common::scratch("rig-generator", "cases"));
    for case in standard_cases() {
        let (csv, toml) = write_case(&case, &dir).expect("written");
        let record = data::load(&csv).unwrap_or_else(|e| panic!("{}: {e}", case.name));
        rig::load(&toml).unwrap_or_else(|e| panic!("{}: {e}", case.name));
        assert!(
            record.notices.is_empty(),
            "{}: {:?}",
            case.name,
            record.notices
        );
        assert_eq!(
            record.times.len(),
            1334,
            "{}: 0 to 3.999 s every 3 ms",
            case.name
        );
        assert!((record.times[1] - 3e-3).abs() < 1e-12);
        let mut expected = vec!["x.position"];
        if case.pressures {
            expected.extend(["x.p1", "x.p2"]);
        }
        if case.axes == 2 {
            expected.push("y.position");
            if case.pressures {
                expected.extend(["y.p1", "y.p2"]);
            }
        }
        let names: Vec<&str> = record.measured.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, expected, "{}", case.name);
        // Physical: positions within the stroke (noise aside), pressures between the
        // atmosphere and the supply (noise aside).
        for (name, values) in &record.measured {
            for &v in values {
                assert!(v.is_finite());
                if name.ends_with("position") {
                    assert!(v.abs() < 5e-3 + 1e-5, "{}: {name} = {v}", case.name);
                } else {
                    assert!(v > 0.9e5 && v < 6.1e5, "{}: {name} = {v}", case.name);
                }
            }
        }
    }
    if keep.is_none() {
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn generator_without_effects_at_the_model_step_is_the_paper_model() {
    // The generator's structure (valves, PWM, PI, friction, stick/slip, eq. 7-9) is the
    // model's: with no effect, no drift and the model's own step it must give the model's
    // trajectory, so that whatever differs in the other cases is the effect.
    let mut case = Case::new(None, 2, true, 1);
    case.step = 2e-4;
    case.duration = 1.5;
    let params = true_baseline();
    let truth = simulate_truth(&case, params, false);
    let (times, inputs) = sampled_inputs(&case);
    let table = InputTable::new(times, inputs);
    // The model on the paper's solver (RK4 at 0.2 ms = the generator's step).
    let model = simulate(params, SolverSettings::paper(), &table, 1.5, 3e-3)
        .expect("stays in the model's domain");
    for axis in 0..2 {
        let x = model.signal(axis, |o| o.position);
        let p1 = model.signal(axis, |o| o.p1);
        let first = x
            .iter()
            .zip(&truth.position[axis])
            .position(|(a, b)| (a - b).abs() > 1e-12);
        eprintln!(
            "axis {axis}: rms {} first diff at {first:?}",
            rms(&x, &truth.position[axis])
        );
        assert!(rms(&x, &truth.position[axis]) < 1e-12, "axis {axis}");
        assert!(rms(&p1, &truth.p1[axis]) < 1e-6, "axis {axis}");
    }
}

#[test]
fn noise_is_seeded_and_of_the_stated_size() {
    let case = Case::new(None, 2, true, 7);
    let text = generate_csv(&case);
    assert_eq!(text, generate_csv(&case), "same seed, same file");
    let mut other = case.clone();
    other.seed = 8;
    assert_ne!(text, generate_csv(&other));
    let record = data::parse(text.as_bytes(), std::path::Path::new("null.csv")).expect("parses");
    let truth = simulate_truth(&case, true_baseline(), true);
    let position = record.column("x.position").unwrap();
    let p2 = record.column("y.p2").unwrap();
    let sigma_x = rms(position, &truth.position[0]);
    let sigma_p = rms(p2, &truth.p2[1]);
    assert!(
        (sigma_x / 2e-6 - 1.0).abs() < 0.1,
        "position noise {sigma_x}"
    );
    assert!(
        (sigma_p / 500.0 - 1.0).abs() < 0.1,
        "pressure noise {sigma_p}"
    );
}

#[test]
fn each_true_effect_leaves_a_mark_well_above_the_noise() {
    let mut report = String::new();
    for effect in TrueEffect::ALL {
        let case = Case::new(Some(effect), 2, true, 1);
        let with = simulate_truth(&case, true_baseline(), false);
        let without = simulate_truth(&Case::new(None, 2, true, 1), true_baseline(), false);
        let dx = rms(&with.position[0], &without.position[0]);
        let dp = rms(&with.p1[0], &without.p1[0]);
        report.push_str(&format!(
            "{:<28} x: {:.2} um  p1: {:.0} Pa\n",
            effect.candidate(),
            dx * 1e6,
            dp
        ));
        assert!(
            dx > 5.0 * 2e-6 || dp > 5.0 * 500.0,
            "{effect:?}: {dx} m, {dp} Pa"
        );
    }
    eprintln!("{report}");
}

#[test]
fn the_null_case_differs_from_the_paper_defaults_only_by_baseline_offsets_and_drift() {
    let case = Case::new(None, 1, false, 3);
    let drifted = simulate_truth(&case, true_baseline(), true);
    let steady = simulate_truth(&case, true_baseline(), false);
    let nominal = simulate_truth(&case, WristParams::default(), false);
    let drift = rms(&drifted.position[0], &steady.position[0]);
    let offsets = rms(&steady.position[0], &nominal.position[0]);
    eprintln!("null: drift {drift} m, baseline offsets {offsets} m");
    assert!(
        drift > 0.0 && offsets > 2e-6,
        "the baseline is off its defaults"
    );
}
