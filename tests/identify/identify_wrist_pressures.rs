//! Wrist records with measured pressures (issue 4): the report's certainty figures
//! (standard errors of every fitted parameter), the initial pressures taken from the data,
//! a sensor lag found on both axes, a weak wall heat exchange told from a seal leak, and
//! two leaks on one axis told from a regulator's sag.

use crate::common;

use std::path::PathBuf;
use std::process::Command;

use build_tools::rig_generator::{
    generate_csv_with, simulate_truth, true_baseline, write_case, Case, TrueEffect,
};
use serde_json::Value;
use vibratory_wrist::model::WristParams;

/// Runs `wrist identify` on `case`; the report and the calibrated TOML's text.
fn identify(case: &Case) -> (Value, String) {
    identify_with(case, true_baseline())
}

/// [`identify`] on the record of `case` simulated with the true parameters `params`.
fn identify_with(case: &Case, params: WristParams) -> (Value, String) {
    let dir: PathBuf = common::scratch("wrist-identify-pressures", &case.name);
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
/// inside the bounds (`pipeline/problem.rs`, `interior`) every candidate fit kept it there and the y position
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

/// Survey record 17-023 (`build-tools survey --seed 17 --first 23 --cases 1`): a weak wall
/// heat exchange (a third of the generator's conductance, which grows with the flow), one
/// axis with pressures, 4.2 s. The calibration takes most of it up with the
/// friction and the orifice together, so from the calibrated baseline alone the wall
/// conductance's best is its floor and a seal leak, fitted with the friction back near the
/// rig's, validated 53 % lower and was named (survey record 17-023). Each candidate's fit
/// also starts from the settings at their declared values where that grid's best point is
/// another (`pipeline/candidate_fit.rs`): the heat exchange is named, and validates better
/// than the leak.
#[test]
fn a_weak_wall_heat_exchange_is_named_heat_transfer_not_a_seal_leak() {
    let case = build_tools::survey::draw(17, 23);
    assert_eq!(case.effects(), [TrueEffect::WallHeatTransfer]);
    let (report, _) = identify(&case);
    assert_eq!(
        common::effect_names(&report),
        ["heat_transfer"],
        "{}",
        report["confidence"]
    );
    let gain = |effect: &str| {
        report["candidates"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|c| c["effect"] == effect)
            .map(|c| c["evidence"]["gain"].as_f64().unwrap())
            .fold(f64::NEG_INFINITY, f64::max)
    };
    assert!(
        gain("heat_transfer") > gain("internal_leakage"),
        "heat {} against the leak {}",
        gain("heat_transfer"),
        gain("internal_leakage")
    );
}

/// Survey record 17-085 (`build-tools survey --seed 17 --first 85 --cases 1`): a seal leak and a leak of both chambers to the atmosphere on one
/// axis with the pressures, 17.7 s. A regulator's sag lowers the pressures as the two
/// leaks together do and validated best alone (65.9 % lower, the leak to the atmosphere
/// 45 %); the seal leak was named after it, and the leak to the atmosphere then added
/// nothing. The first effect exchanged (`pipeline/select.rs`, `exchange_first`), the
/// selection from the seal leak alone names the leak to the atmosphere too, and that model
/// validates significantly better: both leaks are named, and no supply.
#[test]
fn two_leaks_on_one_axis_are_named_not_a_regulators_sag() {
    let case = build_tools::survey::draw(17, 85);
    assert_eq!(
        case.effects(),
        [
            TrueEffect::OrificeInternalLeak,
            TrueEffect::OrificeExternalLeak
        ]
    );
    let (report, _) = identify(&case);
    let mut named = common::effect_names(&report);
    named.sort_unstable();
    assert_eq!(
        named,
        ["external_leakage", "internal_leakage"],
        "{}",
        report["confidence"]
    );
    let method = report["method"].as_array().unwrap();
    assert!(
        method
            .iter()
            .any(|m| m.as_str().unwrap().contains("exchange of the first effect")),
        "the exchange adopted: {method:?}"
    );
}
