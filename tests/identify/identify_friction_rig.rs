//! `wrist identify --friction-rig` on measured data (Zillen et al., CC0, tests/data/zillen-friction)
//! and on synthetic rig files, through the built binary.
//!
//! Facts asserted: on both seal types the Fig. 4 law leaves a pressure-dependent residual,
//! the tool names `pressure_dependent_friction` and the validation RMSE (runs the fit never
//! saw) drops by at least 20 % (issue 4); data generated from the pure Fig. 4 law give
//! `"effect": null`; data generated with a friction that grows with pressure by a law that is
//! not the candidate's linear one give `pressure_dependent_friction`; bad files give an error
//! naming the line, a non-zero exit and no report.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

const BORE: f64 = 0.025;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/zillen-friction")
        .join(name)
}

fn scratch(name: &str) -> PathBuf {
    common::scratch("wrist-identify-friction", name)
}

fn identify(files: &[PathBuf], report: &Path, plots: Option<&Path>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_wrist"));
    command.arg("identify").arg("--friction-rig").args(files);
    command
        .args(["--bore", &BORE.to_string()])
        .arg("--report")
        .arg(report);
    if let Some(dir) = plots {
        command.arg("--plots").arg(dir);
    }
    command.output().unwrap()
}

fn read_report(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn friction_rmse(block: &Value, key: &str) -> f64 {
    block[key]["friction"].as_f64().unwrap()
}

fn check_seal(seal: &str) {
    let dir = scratch(seal);
    let files: Vec<PathBuf> = [1, 3, 5, 7]
        .iter()
        .map(|bar| data(&format!("{seal}_{bar}bar.csv")))
        .collect();
    let report_path = dir.join("report.json");
    let plots = dir.join("plots");
    let out = identify(&files, &report_path, Some(&plots));
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = read_report(&report_path);
    // The printed table: every fitted parameter with its unit, a standard error where the
    // fit determines it, a value held at its bound 0 printed as such.
    let stdout = String::from_utf8_lossy(&out.stdout);
    let table: Vec<&str> = stdout
        .lines()
        .skip_while(|l| !l.starts_with("fitted parameters"))
        .skip(2)
        .take_while(|l| l.starts_with("  "))
        .collect();
    assert_eq!(
        table.len(),
        report["after"]["parameters"].as_object().unwrap().len(),
        "{stdout}"
    );
    for row in &table {
        let unit = row.split_whitespace().last().unwrap();
        assert!(
            ["N", "s/m", "m/s", "m^2", "N/Pa", "N/m"].contains(&unit) || row.ends_with("N s/m"),
            "{row}"
        );
        assert!(
            row.contains("+- ") || row.contains(" 0  (at bound)"),
            "{row}"
        );
        assert!(!row.contains("+- -"), "{row}");
    }
    for (name, se) in report["after"]["standard_errors"].as_object().unwrap() {
        assert!(se.as_f64().unwrap() > 0.0, "{seal}: {name}");
    }
    // Every field docs/formats.md section 3 requires.
    for key in [
        "data",
        "samples",
        "fit_window",
        "validation_window",
        "baseline",
        "candidates",
        "effect",
        "after",
        "calibrated_parameters",
    ] {
        assert!(report.get(key).is_some(), "{seal}: no {key}");
    }
    for block in [&report["baseline"], &report["after"]] {
        for key in [
            "parameters",
            "rmse",
            "validation_rmse",
            "residual_whiteness",
        ] {
            assert!(block.get(key).is_some(), "{seal}: no {key}");
        }
        let w = block["residual_whiteness"]["friction"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&w));
    }
    for c in report["candidates"].as_array().unwrap() {
        for key in ["effect", "parameters", "validation_rmse", "bic", "accepted"] {
            assert!(c.get(key).is_some(), "{seal}: candidate without {key}");
        }
    }
    assert_eq!(report["effect"], "pressure_dependent_friction", "{seal}");
    let before = friction_rmse(&report["baseline"], "validation_rmse");
    let after = friction_rmse(&report["after"], "validation_rmse");
    assert!(
        after <= 0.8 * before,
        "{seal}: validation RMSE {before} -> {after}, less than 20 % lower"
    );
    // The measured friction grows with pressure (tests/data README: the same seal at 1 to
    // 7 bar), so the fitted running-friction level must too: Fcoul + c_c p rises from 1 to
    // 7 bar, or the breakaway level Fstic + c_s p does.
    let parameters = &report["after"]["parameters"];
    let c_c = parameters["x.friction_pressure_coefficient"]
        .as_f64()
        .unwrap();
    let c_s = parameters["x.stiction_pressure_coefficient"]
        .as_f64()
        .unwrap();
    assert!(c_c + c_s > 0.0, "{seal}: {parameters}");
    // Validation = runs not used in the fit, in every file.
    assert_eq!(
        report["fit_window"]["runs"],
        serde_json::json!([1, 2, 3, 4, 5, 6, 7])
    );
    assert_eq!(
        report["validation_window"]["runs"],
        serde_json::json!([8, 9, 10])
    );
    check_two_effects(seal, &report);
    let accepted: Vec<&Value> = report["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["accepted"] == true)
        .collect();
    assert_eq!(accepted.len(), 1);
    for name in [
        "friction_vs_velocity.png",
        "residual_vs_pressure.png",
        "residual_autocorrelation.png",
    ] {
        let bytes = std::fs::read(plots.join(name)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{name}");
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("validation RMSE"), "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The real seals carry two corrections to the bore-area model at once (issue: an ordinary
/// least-squares check with a Coulomb + viscous law cut the validation error by 37 % / 10 %
/// (NAPN) and 20 % / 24 % (O-ring) with either alone and by 63 % / 50 % with both): the
/// forward selection must hold both, each step significant against the one before, and
/// together clearly lower than the better one alone.
fn check_two_effects(seal: &str, report: &Value) {
    let effects = report["effects"].as_array().expect("an effects list");
    let names: Vec<&str> = effects
        .iter()
        .map(|e| e["effect"].as_str().unwrap())
        .collect();
    assert!(
        names.contains(&"pressure_dependent_friction") && names.contains(&"effective_area"),
        "{seal}: effects {names:?}"
    );
    assert_eq!(report["effect"], effects[0]["effect"], "{seal}");
    let before = friction_rmse(&report["baseline"], "validation_rmse");
    let alone = |name: &str| -> f64 {
        let c = report["candidates"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["effect"] == name)
            .unwrap();
        friction_rmse(c, "validation_rmse")
    };
    let together = friction_rmse(&report["after"], "validation_rmse");
    let last = effects.last().unwrap()["validation_rmse"]["friction"]
        .as_f64()
        .unwrap();
    assert!((last - together).abs() < 1e-9 * before, "{seal}");
    let best_alone = alone("pressure_dependent_friction").min(alone("effective_area"));
    eprintln!(
        "{seal}: validation RMSE {before:.3} N; pressure_dependent_friction alone {:.3}, \
         effective_area alone {:.3}, together {together:.3}",
        alone("pressure_dependent_friction"),
        alone("effective_area")
    );
    assert!(
        together <= 0.8 * best_alone && together <= 0.6 * before,
        "{seal}: {before} -> alone {best_alone} -> together {together}"
    );
    for e in effects {
        let evidence = &e["evidence"];
        assert!(evidence["p_lower"].as_f64().unwrap() < 0.01, "{seal}: {e}");
        assert!(evidence["blocks"].as_u64().unwrap() >= 8, "{seal}: {e}");
    }
}

#[test]
fn napn_seal_friction_grows_with_pressure() {
    check_seal("NAPN");
}

#[test]
fn o_ring_friction_grows_with_pressure() {
    check_seal("O-ring");
}

/// Deterministic noise: xorshift, the sum of four uniforms (near Gaussian), unit variance.
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    fn gaussian(&mut self) -> f64 {
        (0..4).map(|_| self.uniform()).sum::<f64>() * 3f64.sqrt()
    }
}

/// Writes one synthetic rig file in the measured files' format (time ms, three voltages,
/// position mm, pressure bar gauge, force N): a test machine drives the piston through a
/// 35 mm stroke ten times, in at `speed_in` and out at `speed_out` with a first-order
/// approach to each speed (time constant 50 ms), sampled every 10 ms. The machine force is
/// p A + the friction `friction(v, p, t)` + coloured force noise (AR(1), coefficient 0.95
/// per sample, 0.5 N standard deviation: seal stick-slip texture and machine vibration, as
/// coloured as the real rig's residual); the pressure wanders by about 0.02 bar (regulator)
/// and is read with 0.003 bar noise; the position with 2 um.
fn synthetic_file(
    path: &Path,
    bar: f64,
    speeds: (f64, f64),
    seed: u64,
    friction: impl Fn(f64, f64, f64) -> f64,
) {
    let area = std::f64::consts::PI * (BORE / 2.0).powi(2);
    let mut noise = Noise(seed);
    let (dt, tau, stroke) = (0.01, 0.05, 0.035);
    let (mut x, mut v, mut t) = (0.0, 0.0, 0.0);
    let mut inward = true;
    let mut runs = 0;
    let mut text = String::new();
    let mut wander = 0.0;
    let mut coloured = 0.0;
    while runs < 10 {
        let target = if inward { speeds.0 } else { -speeds.1 };
        v += (target - v) * dt / tau;
        x += v * dt;
        if inward && x >= stroke {
            inward = false;
        } else if !inward && x <= 0.0 {
            inward = true;
            runs += 1;
        }
        wander = 0.98 * wander + 0.02 * 0.02e5 * noise.gaussian() * 7.0;
        let p = bar * 1e5 + wander;
        coloured = 0.95 * coloured + (1.0f64 - 0.95 * 0.95).sqrt() * 0.5 * noise.gaussian();
        let force = p * area + friction(v, p, t) + coloured;
        let p_read = p + 0.003e5 * noise.gaussian();
        let x_read = x + 2e-6 * noise.gaussian();
        text += &format!(
            "{:.3}\t3.5\t0.5\t1.0\t{:.4}\t{:.4}\t{:.3}\n",
            t * 1e3,
            x_read * 1e3,
            p_read * 1e-5,
            force
        );
        t += dt;
    }
    std::fs::write(path, text).unwrap();
}

/// The Fig. 4 law plus B v (eq. 9), with levels given per pressure.
fn fig4(v: f64, coulomb: f64, stiction: f64) -> f64 {
    let (rate, plateau, viscous) = (400.0, 3e-3, 150.0);
    let speed = v.abs();
    let magnitude = if speed <= plateau {
        coulomb + stiction
    } else {
        coulomb + stiction * (-rate * (speed - plateau)).exp()
    };
    v.signum() * magnitude + viscous * v
}

fn synthetic_set(
    name: &str,
    friction: impl Fn(f64, f64, f64) -> f64 + Copy,
) -> (PathBuf, Vec<PathBuf>) {
    let dir = scratch(name);
    // Different machine speeds per file and direction, as on the real rig.
    let speeds = [
        (0.010, 0.012),
        (0.008, 0.012),
        (0.0055, 0.011),
        (0.007, 0.014),
    ];
    let files: Vec<PathBuf> = [1.0, 3.0, 5.0, 7.0]
        .iter()
        .zip(speeds)
        .enumerate()
        .map(|(i, (&bar, speed))| {
            let path = dir.join(format!("synthetic_{bar}bar.csv"));
            synthetic_file(&path, bar, speed, 17 + i as u64, friction);
            path
        })
        .collect();
    (dir, files)
}

/// `wrist identify` on a synthetic set in `dir`: its report (the run must succeed).
fn identify_synthetic(dir: &Path, files: &[PathBuf]) -> Value {
    let report_path = dir.join("report.json");
    let out = identify(files, &report_path, None);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    read_report(&report_path)
}

#[test]
fn pure_fig4_friction_names_no_effect() {
    // Coulomb 4 N, stiction 2 N at every pressure, drifting by +-4 % over a file (seal
    // warming up, lubricant spreading): parameter drift and coloured noise only, nothing for
    // any candidate to find.
    let (dir, files) = synthetic_set("null", |v, _p, t| {
        let drift = 1.0 + 0.04 * (2.0 * std::f64::consts::PI * t / 70.0).sin();
        fig4(v, 4.0 * drift, 2.0 * drift)
    });
    let report = identify_synthetic(&dir, &files);
    assert!(report["effect"].is_null(), "{}", report["confidence"]);
    for c in report["candidates"].as_array().unwrap() {
        assert_eq!(c["accepted"], false);
        assert!(
            c["validation_improvement"].as_f64().unwrap() < 0.05,
            "{}: {}",
            c["effect"],
            c["validation_improvement"]
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn friction_growing_with_pressure_by_a_power_law_is_traced() {
    // Friction levels growing as p^0.6 (not the candidate's linear law), the seal preload
    // setting the level at zero pressure.
    let (dir, files) = synthetic_set("power", |v, p, _t| {
        let bar = p.max(0.0) * 1e-5;
        fig4(v, 2.0 + 2.5 * bar.powf(0.6), 1.0 + 0.8 * bar.powf(0.6))
    });
    let report = identify_synthetic(&dir, &files);
    assert_eq!(
        report["effect"], "pressure_dependent_friction",
        "{}",
        report["confidence"]
    );
    let before = friction_rmse(&report["baseline"], "validation_rmse");
    let after = friction_rmse(&report["after"], "validation_rmse");
    assert!(after <= 0.8 * before, "{before} -> {after}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn friction_growing_with_pressure_and_an_area_offset_are_both_traced() {
    // Friction growing as p^0.6 and a force offset of 1e-5 m^2 times p in either direction
    // of motion (the seal's effective area is not the bore's): the forward selection must
    // name both, and no third.
    let (dir, files) = synthetic_set("two", |v, p, _t| {
        let bar = p.max(0.0) * 1e-5;
        fig4(v, 2.0 + 2.5 * bar.powf(0.6), 1.0 + 0.8 * bar.powf(0.6)) + 1e-5 * p
    });
    let report = identify_synthetic(&dir, &files);
    let names = common::effect_names(&report);
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(
        sorted,
        ["effective_area", "pressure_dependent_friction"],
        "{}",
        report["confidence"]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A bad copy of a real file: `edit` changes the rows; the error must name `line`.
fn bad_file(name: &str, line: usize, edit: impl FnOnce(&mut Vec<String>)) {
    let dir = scratch(name);
    let text = std::fs::read_to_string(data("NAPN_1bar.csv")).unwrap();
    let mut rows: Vec<String> = text.lines().map(str::to_string).collect();
    edit(&mut rows);
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, rows.join("\n")).unwrap();
    let report = dir.join("report.json");
    let out = identify(
        &[data("NAPN_3bar.csv"), bad.clone()],
        &report,
        Some(&dir.join("plots")),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{name}: exit 0");
    assert!(stderr.contains("bad.csv"), "{name}: {stderr}");
    if line > 0 {
        assert!(
            stderr.contains(&format!("line {line}:")),
            "{name}: {stderr}"
        );
    }
    assert!(!report.exists(), "{name}: a report was written");
    assert!(
        std::fs::read_dir(&dir).unwrap().all(|e| !e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .contains("partial")),
        "{name}: a partial file was left"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_non_numeric_cell_names_its_line() {
    bad_file("cell", 200, |rows| {
        let mut cells: Vec<&str> = rows[199].split('\t').collect();
        cells[3] = "abc";
        rows[199] = cells.join("\t");
    });
}

#[test]
fn time_going_backwards_names_its_line() {
    bad_file("time", 301, |rows| rows.swap(299, 300));
}

#[test]
fn a_missing_column_names_its_line() {
    bad_file("column", 1000, |rows| {
        let cells: Vec<&str> = rows[999].split('\t').collect();
        rows[999] = cells[..6].join("\t");
    });
}

#[test]
fn an_empty_file_is_an_error() {
    bad_file("empty", 0, |rows| rows.clear());
}

#[test]
fn a_missing_wrist_record_is_named_and_nothing_is_written() {
    let dir = scratch("wrist-data");
    let report = dir.join("report.json");
    let out = Command::new(env!("CARGO_BIN_EXE_wrist"))
        .args([
            "identify", "--data", "m.csv", "--config", "rig.toml", "--report",
        ])
        .arg(&report)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("m.csv"));
    assert!(!report.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_file_without_line_breaks_is_refused_at_line_1() {
    bad_file("no-breaks", 1, |rows| *rows = vec!["1".repeat(2 << 20)]);
}
