//! Wrist records with measured pressures (issue 4): the report's certainty figures
//! (standard errors of every fitted parameter), the initial pressures taken from the data,
//! a sensor lag found on both axes, and a diagnostic of how visible the generator's
//! pressure-dependent friction is in a record.

mod common;

use std::path::PathBuf;
use std::process::Command;

use common::rig_generator::{
    generate_csv, generate_csv_with, simulate_truth, true_baseline, truth, write_case, Case,
    TrueEffect,
};
use serde_json::Value;
use vibratory_wrist::identify::wrist::equation_error::{piston_forces, AxisSignals, Settings};
use vibratory_wrist::model::WristParams;

/// Runs `wrist identify` on `case`; the report and the calibrated TOML's text.
fn identify(case: &Case) -> (Value, String) {
    identify_with(case, true_baseline())
}

/// [`identify`] on the record of `case` simulated with the true parameters `params`.
fn identify_with(case: &Case, params: WristParams) -> (Value, String) {
    let dir: PathBuf = std::env::temp_dir().join(format!(
        "wrist-identify-pressures-{}-{}",
        std::process::id(),
        case.name
    ));
    let (csv, toml) = write_case(case, &dir).unwrap();
    std::fs::write(&csv, generate_csv_with(case, params)).unwrap();
    let report = dir.join("report.json");
    let calibrated = dir.join("calibrated.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_wrist"))
        .args(["identify", "--data"])
        .arg(&csv)
        .arg("--config")
        .arg(&toml)
        .arg("--report")
        .arg(&report)
        .arg("--calibrated")
        .arg(&calibrated)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!("{}", String::from_utf8_lossy(&out.stdout));
    let value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let text = std::fs::read_to_string(&calibrated).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    (value, text)
}

/// The value of `"name" = value  # unit` in a rig TOML, and whether it is a setting (false:
/// the line is commented out, the parameter keeps its default).
fn toml_value(text: &str, name: &str) -> (f64, bool) {
    let key = format!("\"{name}\"");
    let line = text
        .lines()
        .find(|l| l.trim_start_matches("# ").starts_with(&key))
        .unwrap_or_else(|| panic!("no {name}"));
    let setting = line.starts_with(&key);
    let cell = line.split('=').nth(1).unwrap();
    (
        cell.split('#').next().unwrap().trim().parse().unwrap(),
        setting,
    )
}

/// Every fitted parameter of the baseline and of every candidate has a positive standard
/// error, smaller than the value for the baseline friction (the record determines it),
/// and the calibrated settings start at the chamber pressures the (noise-free) truth had
/// at the first sample, within the 500 Pa noise: a record that starts at 2.5 and 4.5 bar,
/// not at the rig's assumed (Ps + Patm) / 2.
#[test]
fn standard_errors_are_reported_and_the_start_pressures_come_from_the_data() {
    let case = Case::new(None, 1, true, 405);
    let mut params = true_baseline();
    (params.x.p1_initial, params.x.p2_initial) = (2.5e5, 4.5e5);
    let (report, calibrated) = identify_with(&case, params);
    let baseline = &report["baseline"];
    for (name, value) in baseline["parameters"].as_object().unwrap() {
        let se = baseline["standard_errors"][name]
            .as_f64()
            .unwrap_or_else(|| panic!("no standard error of {name}"));
        let v = value.as_f64().unwrap();
        assert!(se > 0.0 && se < v.abs(), "{name}: {v} +- {se}");
    }
    for c in report["candidates"].as_array().unwrap() {
        for name in c["parameters"].as_object().unwrap().keys() {
            if let Some(se) = c["standard_errors"].get(name) {
                assert!(se.as_f64().unwrap() > 0.0, "{}: {name}", c["effect"]);
            }
        }
        // The baseline's friction is determined in every candidate's fit too.
        assert!(
            c["standard_errors"]["x.coulomb_friction"].is_number(),
            "{}",
            c["effect"]
        );
    }
    let truth = simulate_truth(&case, params, true);
    for (name, want) in [
        ("x.p1_initial", truth.p1[0][0]),
        ("x.p2_initial", truth.p2[0][0]),
    ] {
        let (got, setting) = toml_value(&calibrated, name);
        assert!(setting, "{name} is not among the settings");
        assert!(
            (got - want).abs() < 1500.0,
            "{name}: {got} vs the truth's {want}"
        );
    }
    // y has no measured pressures: the rig's assumption stays.
    let rig = vibratory_wrist::model::WristParams::default();
    assert_eq!(
        toml_value(&calibrated, "y.p1_initial"),
        (rig.y.p1_initial, false)
    );
}

/// A second-order sensor on both axes, with pressures: named as sensor_lag, with the
/// validation error of both positions at least 30 % below the calibrated baseline's
/// (issue 4). With the positions weighted by their true noise level (`noise.rs`) the
/// calibration put the Coulomb friction at twice the rig's; until the fit starts were kept
/// inside the bounds (`pipeline.rs`) every candidate fit kept it there and the y position
/// gained 11 %.
#[test]
fn second_order_sensor_is_named_as_sensor_lag_on_both_axes_with_pressures() {
    let case = Case::new(Some(TrueEffect::SecondOrderSensor), 2, true, 206);
    let (report, _) = identify(&case);
    assert_eq!(report["effect"], "sensor_lag");
    for column in ["x.position", "y.position"] {
        let before = report["baseline"]["validation_rmse"][column]
            .as_f64()
            .unwrap();
        let after = report["after"]["validation_rmse"][column].as_f64().unwrap();
        assert!(
            after <= 0.7 * before,
            "{column}: {before:.3e} -> {after:.3e}"
        );
    }
}

fn record(case: &Case) -> vibratory_wrist::io::data::Record {
    let text = generate_csv(case);
    vibratory_wrist::io::data::parse(text.as_bytes(), std::path::Path::new("case.csv")).unwrap()
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), e| (s + e * e, n + 1));
    (s / n.max(1) as f64).sqrt()
}

/// Not a check: prints the size of the generator's pressure-dependent friction against
/// the Coulomb level, its variation over the record, and how far the truth moves when the
/// pressure-dependent part is replaced by its record mean.
#[test]
#[ignore = "a diagnostic, not a check"]
fn pressure_friction_visibility() {
    let case = Case::new(Some(TrueEffect::NonlinearPressureFriction), 2, true, 208);
    let with = simulate_truth(&case, true_baseline(), false);
    let patm = true_baseline().atmospheric_pressure;
    let mut folded = true_baseline();
    for (i, name) in ["x", "y"].iter().enumerate() {
        let (mut c, mut s) = (Vec::new(), Vec::new());
        for k in 0..with.times.len() {
            let (mut cc, mut ss) = (0.0, 0.0);
            for p in [with.p1[i][k], with.p2[i][k]] {
                let g = (p - patm).max(0.0);
                cc += truth::FRICTION_COULOMB_GROWTH * g.powf(0.8);
                ss += truth::FRICTION_STICTION_GROWTH * g;
            }
            c.push(cc);
            s.push(ss);
        }
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let sd = |v: &[f64]| {
            let m = mean(v);
            rms(v.iter().map(|x| x - m))
        };
        let a = if i == 0 { &mut folded.x } else { &mut folded.y };
        eprintln!(
            "{name}: Coulomb {:.3} N, stiction {:.3} N; pressure part of Coulomb mean {:.3} N sd {:.3} N, of stiction mean {:.3} N sd {:.3} N",
            a.coulomb_friction, a.stiction_friction, mean(&c), sd(&c), mean(&s), sd(&s)
        );
        a.coulomb_friction += mean(&c);
        a.stiction_friction += mean(&s);
    }
    let none = Case {
        effect: None,
        ..case.clone()
    };
    let without = simulate_truth(&none, folded, false);
    for i in 0..2 {
        eprintln!(
            "axis {i}: truth vs truth with the pressure part at its mean: position RMS {:.2} um, p1 {:.0} Pa, p2 {:.0} Pa",
            1e6 * rms(with.position[i].iter().zip(&without.position[i]).map(|(a, b)| a - b)),
            rms(with.p1[i].iter().zip(&without.p1[i]).map(|(a, b)| a - b)),
            rms(with.p2[i].iter().zip(&without.p2[i]).map(|(a, b)| a - b)),
        );
    }
    let r = record(&case);
    for i in 0..2 {
        let s = AxisSignals::from_record(&r, i).unwrap();
        let a = piston_forces(
            &s.data(&r.times),
            &vibratory_wrist::model::WristParams::default(),
            i,
            &Settings::default(),
        )
        .unwrap();
        for t in &a.terms {
            eprintln!(
                "axis {i} {:32} {:+.4e} +- {:.2e} (t {:.1})",
                t.name,
                t.coefficient,
                t.standard_error,
                t.t()
            );
        }
        eprintln!(
            "axis {i} rms {:.3} -> {:.3} N over {} samples",
            a.fit.rms_before, a.fit.rms_after, a.fit.samples
        );
    }
}
