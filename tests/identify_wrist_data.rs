//! `wrist identify --data` on synthetic rig records (tests/common/rig_generator.rs: a wrist
//! of higher fidelity than the model, with one undeclared effect, baseline friction and
//! viscous coefficients off the paper's, 2 um / 500 Pa noise, 3 ms sampling), through the
//! built binary, starting from the paper's (nominal) parameters.
//!
//! Facts asserted (issue 4): the right effect is named, with a validation error at least
//! 30 % below the calibrated baseline's; the null record (only parameter drift and noise)
//! names none; a calibrated rig TOML is written that `wrist simulate --config` accepts; bad
//! data give an error naming the line or key, a non-zero exit and no report.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Instant;

use common::rig_generator::{write_case, Case, TrueEffect};
use serde_json::Value;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "wrist-identify-data-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn wrist(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wrist"))
        .args(args)
        .output()
        .expect("runs")
}

/// Runs `wrist identify` on `case`; returns the report, the elapsed time and the paths of
/// the scratch directory.
fn identify(case: &Case) -> (Value, f64, PathBuf) {
    let dir = scratch(&case.name);
    let (csv, toml) = write_case(case, &dir).unwrap();
    let report = dir.join("report.json");
    let calibrated = dir.join("calibrated.toml");
    let plots = dir.join("plots");
    let start = Instant::now();
    let out = wrist(&[
        "identify".as_ref(),
        "--data".as_ref(),
        csv.as_os_str(),
        "--config".as_ref(),
        toml.as_os_str(),
        "--report".as_ref(),
        report.as_os_str(),
        "--calibrated".as_ref(),
        calibrated.as_os_str(),
        "--plots".as_ref(),
        plots.as_os_str(),
    ]);
    let elapsed = start.elapsed().as_secs_f64();
    assert!(
        out.status.success(),
        "{}: {}",
        case.name,
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!(
        "{} ({elapsed:.1} s):\n{}",
        case.name,
        String::from_utf8_lossy(&out.stdout)
    );
    let text = std::fs::read_to_string(&report).unwrap();
    (serde_json::from_str(&text).unwrap(), elapsed, dir)
}

/// Validation RMSE of column `c` in a model summary.
fn validation(summary: &Value, c: &str) -> f64 {
    summary["validation_rmse"][c].as_f64().unwrap()
}

fn short(effect: Option<TrueEffect>, axes: usize, pressures: bool, seed: u64) -> Case {
    Case::new(effect, axes, pressures, seed)
}

/// The named effect, the position's validation error 30 % lower.
fn assert_found(case: &Case) {
    let (report, _, _) = identify(case);
    let want = case.effect.unwrap().candidate();
    assert_eq!(report["effect"], want, "{}", case.name);
    for axis in ["x", "y"].iter().take(case.axes) {
        let column = format!("{axis}.position");
        let before = validation(&report["baseline"], &column);
        let after = validation(&report["after"], &column);
        assert!(
            after <= 0.7 * before,
            "{}: {column} validation RMSE {before:.3e} -> {after:.3e}",
            case.name
        );
    }
}

#[test]
fn internal_leak_is_named_with_pressures_on_two_axes() {
    assert_found(&short(Some(TrueEffect::OrificeInternalLeak), 2, true, 201));
}

#[test]
fn null_record_names_no_effect_and_the_calibrated_toml_simulates() {
    let case = short(None, 2, true, 301);
    let (report, elapsed, dir) = identify(&case);
    assert!(report["effect"].is_null(), "{}", report["effect"]);
    // Performance (issue 4): a 4 s two-axis record in under a minute on two cores.
    assert!(elapsed < 60.0, "{elapsed} s");
    let calibrated = dir.join("calibrated.toml");
    let out = dir.join("sim.csv");
    let run = wrist(&[
        "simulate".as_ref(),
        "--config".as_ref(),
        calibrated.as_os_str(),
        "--duration".as_ref(),
        "0.1".as_ref(),
        "--output".as_ref(),
        out.as_os_str(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
}

fn bad(name: &str, csv: &str, toml: &str) -> (String, bool) {
    let dir = scratch(name);
    let data = dir.join("data.csv");
    let rig = dir.join("rig.toml");
    std::fs::write(&data, csv).unwrap();
    std::fs::write(&rig, toml).unwrap();
    let report = dir.join("report.json");
    let out = wrist(&[
        "identify".as_ref(),
        "--data".as_ref(),
        data.as_os_str(),
        "--config".as_ref(),
        rig.as_os_str(),
        "--report".as_ref(),
        report.as_os_str(),
    ]);
    assert!(!out.status.success(), "{name}: succeeded");
    (
        String::from_utf8_lossy(&out.stderr).to_string(),
        Path::new(&report).exists(),
    )
}

#[test]
fn bad_data_gives_an_error_naming_the_line_or_key_and_no_report() {
    let good_rig = "[parameters]\n\"x.kp\" = 1.54\n";
    let header = "time,x.ref,x.position\n";
    let cases = [
        (
            "non-numeric",
            format!("{header}0,0,0\n0.003,0,abc\n"),
            good_rig,
            "line 3",
        ),
        (
            "backwards",
            format!("{header}0,0,0\n0.003,0,0\n0.001,0,0\n"),
            good_rig,
            "line 4",
        ),
        (
            "no-position",
            "time,x.ref\n0,0\n0.003,0\n".to_string(),
            good_rig,
            "x.position",
        ),
        (
            "unknown-key",
            format!("{header}0,0,0\n0.003,0,0\n"),
            "[parameters]\n\"x.kpp\" = 1.0\n",
            "x.kpp",
        ),
        ("empty", String::new(), good_rig, "data.csv"),
    ];
    for (name, csv, toml, needle) in cases {
        let (stderr, report) = bad(name, &csv, toml);
        assert!(stderr.contains(needle), "{name}: {stderr}");
        assert!(!report, "{name}: a report was written");
    }
}

/// Not a check: the survey behind the README table (every standard case, with its
/// outcome and time). Run with `cargo test --release --test identify_wrist_data survey --
/// --ignored --nocapture`.
#[test]
#[ignore = "a survey of all 20 cases (several minutes), not a check"]
fn survey_every_standard_case() {
    let mut lines = String::new();
    for case in common::rig_generator::standard_cases() {
        let (report, elapsed, _) = identify(&case);
        let want = case.effect.map_or("null", TrueEffect::candidate);
        let got = report["effect"].as_str().unwrap_or("null").to_string();
        let before = validation(&report["baseline"], "x.position");
        let after = validation(&report["after"], "x.position");
        lines.push_str(&format!(
            "| {} | {want} | {got} | {:.2} | {:.2} | {:.0} % | {elapsed:.0} s |\n",
            case.name,
            before * 1e6,
            after * 1e6,
            100.0 * (1.0 - after / before)
        ));
        eprintln!("{lines}");
    }
    eprintln!("| case | true | named | baseline x.position valid. RMSE (um) | extended (um) | drop | time |\n|---|---|---|---|---|---|---|\n{lines}");
}
