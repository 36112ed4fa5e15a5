//! `wrist identify` on several records of one rig fitted together (src/identify/wrist/
//! records.rs), through the built binary: runs of the synthetic rig (tests/common/
//! rig_generator/) at several supply pressures, each declared in its own rig TOML.
//!
//! Facts asserted (issue 4): a seal friction that grows with the chamber pressures (the
//! generator's per-chamber gauge^0.8 law, not the candidate's linear one) cannot be told
//! from a Coulomb level within one run at a fixed supply (tests/identify/identify_wrist_pressures.rs
//! measures why), but across runs at 3, 4.5 and 6 kgf/cm^2 it is named, with pressures and
//! from the position only, with a validation error at least 30 % below the calibrated
//! baseline's; runs with only friction drift and noise name none, either way; records that cannot be fitted together give an error naming the file.

use crate::common;

use std::path::{Path, PathBuf};

use build_tools::rig_generator::{generate_csv_with, true_baseline, truth, Case, TrueEffect};
use common::wrist;
use serde_json::Value;

/// kgf/cm^2 in Pa (Table 1's unit).
const KGF_PER_CM2: f64 = 98_066.5;

fn scratch(name: &str) -> PathBuf {
    common::scratch("wrist-identify-records", name)
}

/// Writes one run of `effect` per supply pressure (kgf/cm^2, absolute) with its rig TOML
/// declaring that pressure; returns the `--data`/`--config` arguments.
fn runs(
    dir: &Path,
    effect: Option<TrueEffect>,
    axes: usize,
    pressures: bool,
    supplies: &[f64],
) -> Vec<PathBuf> {
    let mut args = Vec::new();
    for (k, &ps) in supplies.iter().enumerate() {
        let case = Case::new(effect, axes, pressures, 500 + k as u64);
        let mut truth = true_baseline();
        truth.supply_pressure = ps * KGF_PER_CM2;
        let csv = dir.join(format!("{}-{ps}.csv", case.name));
        let toml = dir.join(format!("{}-{ps}.toml", case.name));
        std::fs::write(&csv, generate_csv_with(&case, truth)).unwrap();
        std::fs::write(
            &toml,
            format!(
                "{}\"supply_pressure\" = {:e}\n",
                case.rig_toml(),
                ps * KGF_PER_CM2
            ),
        )
        .unwrap();
        args.extend(["--data".into(), csv, "--config".into(), toml]);
    }
    args
}

/// Runs `wrist identify` on `data` (the `--data`/`--config` arguments); the report.
fn identify(dir: &Path, data: &[PathBuf]) -> Value {
    let report = dir.join("report.json");
    let mut args: Vec<&std::ffi::OsStr> = vec!["identify".as_ref()];
    args.extend(data.iter().map(|p| p.as_os_str()));
    args.extend(["--report".as_ref(), report.as_os_str()]);
    let out = wrist(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!("{}", String::from_utf8_lossy(&out.stdout));
    serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap()
}

fn validation(summary: &Value, c: &str) -> f64 {
    summary["validation_rmse"][c].as_f64().unwrap()
}

/// Runs of the generator's pressure-dependent friction at 3, 4.5 and 6 kgf/cm^2, identified
/// together: the effect is named with a validation error of `x.position` at least 30 %
/// below the calibrated baseline's. Returns the report and the `--data`/`--config`
/// arguments.
fn assert_friction_named(axes: usize, pressures: bool) -> (Value, Vec<PathBuf>) {
    let dir = scratch(&format!("friction-{axes}-{pressures}"));
    let effect = Some(TrueEffect::NonlinearPressureFriction);
    let data = runs(&dir, effect, axes, pressures, &[3.0, 4.5, 6.0]);
    let report = identify(&dir, &data);
    assert_eq!(report["effect"], "pressure_dependent_friction");
    let before = validation(&report["baseline"], "x.position");
    let after = validation(&report["after"], "x.position");
    assert!(
        after <= 0.7 * before,
        "x.position validation RMSE {before:.3e} -> {after:.3e}"
    );
    (report, data)
}

#[test]
fn pressure_dependent_friction_is_named_across_three_supply_pressures() {
    let (report, data) = assert_friction_named(1, true);
    // One window per record, in the records' order.
    assert_eq!(report["data"].as_array().unwrap().len(), 3);
    assert_eq!(report["validation_window"].as_array().unwrap().len(), 3);
    // How much the friction grows per Pa of one chamber's gauge pressure: the generator's
    // law linearised at the records' mean chamber gauge g, a 0.8 g^-0.2 (Coulomb) + b
    // (stiction), against the fitted law linearised there, (c_p + c_s) m (g / 1 bar)^(m-1)
    // (m = 1 in the linear form; the Stribeck curve at the wrist's sliding speeds does not
    // split the Coulomb and stiction coefficients).
    let g = mean_chamber_gauge(&data);
    let truth =
        truth::FRICTION_COULOMB_GROWTH * 0.8 * g.powf(-0.2) + truth::FRICTION_STICTION_GROWTH;
    let parameters = &report["after"]["parameters"];
    let coefficients: f64 = [
        "x.friction_pressure_coefficient",
        "x.stiction_pressure_coefficient",
    ]
    .iter()
    .map(|n| parameters[n].as_f64().unwrap())
    .sum();
    let m = parameters["x.friction_pressure_exponent"]
        .as_f64()
        .unwrap_or(1.0);
    let fitted = coefficients * m * (g / 1e5).powf(m - 1.0);
    assert!(
        (fitted / truth - 1.0).abs() < 0.3,
        "friction growth {fitted:.3e} N/Pa, generator's {truth:.3e} N/Pa at {g:.0} Pa gauge"
    );
}

/// The mean chamber gauge pressure of the records (the `.csv` arguments), Pa.
fn mean_chamber_gauge(data: &[PathBuf]) -> f64 {
    let atmosphere = vibratory_wrist::model::WristParams::default().atmospheric_pressure;
    let (mut sum, mut n) = (0.0, 0.0);
    for csv in data
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
    {
        let text = std::fs::read_to_string(csv).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let columns: Vec<usize> = ["x.p1", "x.p2"]
            .iter()
            .map(|c| header.iter().position(|h| h == c).unwrap())
            .collect();
        for line in lines {
            let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
            for &c in &columns {
                sum += cells[c] - atmosphere;
                n += 1.0;
            }
        }
    }
    sum / n
}

#[test]
fn pressure_dependent_friction_is_named_across_three_supply_pressures_on_two_axes() {
    assert_friction_named(2, true);
}

#[test]
fn pressure_dependent_friction_is_named_across_three_supply_pressures_from_position_only() {
    assert_friction_named(1, false);
}

#[test]
fn runs_at_three_supply_pressures_with_only_drift_and_noise_name_no_effect() {
    for pressures in [true, false] {
        let dir = scratch(&format!("null-{pressures}"));
        let data = runs(&dir, None, 1, pressures, &[3.0, 4.5, 6.0]);
        let report = identify(&dir, &data);
        assert!(report["effect"].is_null(), "named {}", report["effect"]);
    }
}

#[test]
fn records_that_cannot_be_fitted_together_are_an_error_naming_the_file() {
    let dir = scratch("bad");
    let data = runs(&dir, None, 1, true, &[4.5, 6.0]);
    let report = dir.join("report.json");
    let run = |extra: &[&std::ffi::OsStr]| {
        let mut args: Vec<&std::ffi::OsStr> = vec!["identify".as_ref()];
        args.extend(extra);
        args.extend(["--report".as_ref(), report.as_os_str()]);
        let out = wrist(&args);
        assert!(!out.status.success());
        assert!(!report.exists(), "no report after an error");
        String::from_utf8_lossy(&out.stderr).to_string()
    };
    let os = |v: &[PathBuf]| {
        v.iter()
            .map(|p| p.as_os_str().to_owned())
            .collect::<Vec<_>>()
    };
    let with = |mut v: Vec<std::ffi::OsString>, extra: &[&Path]| {
        v.extend(extra.iter().map(|p| p.as_os_str().to_owned()));
        v
    };
    let refs = |v: &[std::ffi::OsString]| -> String {
        run(&v.iter().map(|s| s.as_os_str()).collect::<Vec<_>>())
    };
    // Two records, three configs.
    let err = refs(&with(os(&data), &["--config".as_ref(), &data[3]]));
    assert!(err.contains("--config"), "{err}");
    // The second record's rig gives a fitted parameter another value.
    let fitted = dir.join("fitted.toml");
    std::fs::write(
        &fitted,
        format!(
            "{}\"x.coulomb_friction\" = 5.0\n",
            std::fs::read_to_string(&data[7]).unwrap()
        ),
    )
    .unwrap();
    let err = refs(&with(os(&data[..6]), &["--config".as_ref(), &fitted]));
    let second = data[5].display().to_string();
    assert!(
        err.contains(&second) && err.contains("x.coulomb_friction"),
        "{err}"
    );
    // The second record measures other columns (its pressures dropped).
    let text = std::fs::read_to_string(&data[5]).unwrap();
    let position_only: String = text
        .lines()
        .map(|l| l.split(',').take(4).collect::<Vec<_>>().join(",") + "\n")
        .collect();
    let short = dir.join("position-only.csv");
    std::fs::write(&short, position_only).unwrap();
    let err = refs(&with(
        os(&data[..4]),
        &["--data".as_ref(), &short, "--config".as_ref(), &data[7]],
    ));
    assert!(
        err.contains(&short.display().to_string()) && err.contains("same columns"),
        "{err}"
    );
}
