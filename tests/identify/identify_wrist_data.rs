//! `wrist identify --data` on synthetic rig records (build-tools/src/rig_generator/: a wrist
//! of higher fidelity than the model, with one undeclared effect, baseline friction and
//! viscous coefficients off the paper's, 2 um / 500 Pa noise, 3 ms sampling), through the
//! built binary, starting from the paper's (nominal) parameters.
//!
//! Facts asserted (issue 4): the right effect is named, with a validation error at least
//! 30 % below the calibrated baseline's; the null record (only parameter drift and noise)
//! names none; a calibrated rig TOML is written that `wrist simulate --config` accepts; bad
//! data give an error naming the line or key, a non-zero exit and no report.

use crate::common;

use std::path::{Path, PathBuf};
use std::time::Instant;

use build_tools::rig_generator::{self, write_case, Case, TrueEffect};
use common::wrist;
use serde_json::Value;

fn scratch(name: &str) -> PathBuf {
    common::scratch("wrist-identify-data", name)
}

/// Runs `wrist identify` on `case`; returns the report, the elapsed time and the paths of
/// the scratch directory.
pub(crate) fn identify(case: &Case) -> (Value, f64, PathBuf) {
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

/// The named effect, and its validation error at least 30 % below the calibrated
/// baseline's: the mean over the measured columns of each column's validation RMSE with the
/// effect over the baseline's (with pressures an effect on the air shows mostly in them: an
/// external leak lowers the chamber pressures' error by 90 %, the position's by 18 %), and no
/// column more than 10 % worse.
pub(crate) fn assert_found(case: &Case) -> Value {
    let (report, _, _) = identify(case);
    let want = case.effect.unwrap().candidate();
    assert_eq!(report["effect"], want, "{}", case.name);
    let columns = report["baseline"]["validation_rmse"].as_object().unwrap();
    let ratios: Vec<(String, f64)> = columns
        .keys()
        .map(|c| {
            let r = validation(&report["after"], c) / validation(&report["baseline"], c);
            (c.clone(), r)
        })
        .collect();
    let mean = ratios.iter().map(|r| r.1).sum::<f64>() / ratios.len() as f64;
    assert!(
        mean <= 0.7,
        "{}: validation RMSE after / before {ratios:?}",
        case.name
    );
    assert!(
        ratios.iter().all(|r| r.1 <= 1.1),
        "{}: a column got worse: {ratios:?}",
        case.name
    );
    // The baseline was calibrated from the paper's values, not from the truth: its
    // friction moved away from the nominal values it started at.
    let nominal = vibratory_wrist::model::WristParams::default()
        .x
        .viscous_friction;
    let calibrated = report["baseline"]["parameters"]["x.viscous_friction"]
        .as_f64()
        .unwrap();
    assert!(
        (calibrated / nominal - 1.0).abs() > 0.02,
        "{}: viscous {calibrated} left at {nominal}",
        case.name
    );
    report
}

/// No effect named.
pub(crate) fn assert_none(case: &Case) -> (Value, f64, PathBuf) {
    let (report, elapsed, dir) = identify(case);
    assert!(
        report["effect"].is_null(),
        "{}: named {}",
        case.name,
        report["effect"]
    );
    (report, elapsed, dir)
}

#[test]
fn internal_leak_is_named_with_pressures_on_two_axes() {
    assert_found(&Case::new(
        Some(TrueEffect::OrificeInternalLeak),
        2,
        true,
        201,
    ));
}

/// A leak to the atmosphere through an orifice (turbulent, eq. 8 of a small area) on both
/// axes, with pressures: the candidate is a laminar leak.
#[test]
fn orifice_leak_to_atmosphere_is_named_as_external_leakage_with_pressures_on_two_axes() {
    assert_found(&Case::new(
        Some(TrueEffect::OrificeExternalLeak),
        2,
        true,
        202,
    ));
}

/// Heat exchange with the cylinder wall (a conductance that grows with the flow) on both
/// axes, with pressures: the candidate is a constant wall conductance.
#[test]
fn wall_heat_transfer_is_named_as_heat_transfer_with_pressures_on_two_axes() {
    assert_found(&Case::new(Some(TrueEffect::WallHeatTransfer), 2, true, 203));
}

/// A regulator that cannot meet the demand of two axes (fully open through the record, its
/// outlet floating with the demand), with pressures: the supply pressure is no rig's
/// measurement, so each validation prediction takes it over from the data before it
/// (`shooting.rs`); it is named, not the external leak that also lowers the chambers.
#[test]
fn regulator_sag_is_named_as_supply_dynamics_with_pressures_on_two_axes() {
    assert_found(&Case::new(Some(TrueEffect::RegulatorSupply), 2, true, 200));
}

/// Survey record 3-146 (`build-tools survey --seed 3 --first 146 --cases 1`): a weak
/// regulator's sag (0.35 of the generator's nominal) shared by two axes, with pressures,
/// 3.6 s. The supply and a lumped line on each axis validate alike (75.5 % and 75.2 %
/// lower, not significantly apart), but only the supply is shared: the line leaves a
/// common part between the two axes' pressure residuals (`cross_axis.rs`) that the supply
/// does not, and the tie is settled by it. The method says so.
#[test]
fn weak_regulator_sag_on_two_axes_is_told_from_a_line_by_what_the_axes_share() {
    let case = survey_record(3, 146, TrueEffect::RegulatorSupply, (2, true));
    let report = assert_found(&case);
    assert_one_effect(&report);
    let method = report["method"].as_array().unwrap();
    assert!(
        method.iter().any(|m| {
            let m = m.as_str().unwrap();
            m.contains("residual structure") && m.contains("tube_dynamics")
        }),
        "{method:?}"
    );
    // The baseline leaves the sag in both axes' pressures; the supply takes it out.
    let shared = |model: &str| report[model]["residual_cross_axis"].as_f64().unwrap();
    assert!(
        shared("baseline") > 1.0 && shared("after") < 0.3,
        "common part {} -> {}",
        shared("baseline"),
        shared("after")
    );
}

/// A supply behind a hose without volume (at the valves `Ps - R m`, m what both axes draw;
/// twice the nominal R, some 0.4 bar at the mean demand), two axes with pressures, 16 s:
/// no form has it (both refill a volume); the regulator form, its volume at the 10 cm^3
/// floor (`MIN_SUPPLY_VOLUME`) and its conductance 1 / R, is named (82.8 % lower), not the
/// external leak (61.9 %) that also lowers the chambers.
#[test]
fn a_supply_hose_without_volume_on_two_axes_is_named_supply_dynamics() {
    let mut case = Case::new(Some(TrueEffect::SupplyHoseDrop), 2, true, 935);
    case.strength = 2.0;
    case.duration = 15.999;
    case.name = "supply-hose-xy-pressures-16s".into();
    assert_found(&case);
}

/// A 15 degree tilt plus a hose spring on both axes, with pressures: the calibration alone
/// trades friction against the load; the candidate's fit from the equation-error estimate
/// of eq. (9) with the load (`pipeline/starts.rs`) undoes it on both axes.
#[test]
fn tilt_and_spring_are_named_as_a_constant_load_with_pressures_on_two_axes() {
    let case = Case::new(Some(TrueEffect::TiltAndSpring), 2, true, 207);
    let report = assert_found(&case);
    let before = validation(&report["baseline"], "y.position");
    let after = validation(&report["after"], "y.position");
    assert!(
        after <= 0.7 * before,
        "y.position validation RMSE {before:.3e} -> {after:.3e}"
    );
}

/// A line of four segments between each valve and its chamber on both axes, with
/// pressures: named tube_dynamics in its lumped form (one volume and lag per line), with
/// no other effect. No rig measures a line's pressures: each restart of the multiple
/// shooting carries them over from the prediction before (`shooting.rs`, `restart`); reset
/// to the chamber's, the lumped line lowered the validation error by a fifth, no more than
/// a spool lag or the directional heat form, and was not named.
#[test]
fn segmented_line_with_pressures_on_two_axes_is_named_tube_dynamics() {
    let report = assert_found(&Case::new(Some(TrueEffect::SegmentedLine), 2, true, 204));
    let effects = report["effects"].as_array().unwrap();
    assert_eq!(effects.len(), 1, "{effects:?}");
    assert_eq!(effects[0]["form"], "lumped_line");
}

/// A valve whose spool ramps and closes later at high pressure, one axis, with pressures:
/// named; and the baseline's residual says where to look, as the report gives it: the
/// chamber pressure residual's strongest spectral line is the carrier frequency (Table 1's
/// 14 Hz on x: the valves switch once per carrier period), and it follows the valve
/// states.
#[test]
fn ramped_valve_is_named_as_valve_dynamics_with_pressures_on_one_axis() {
    let report = assert_found(&Case::new(Some(TrueEffect::RampedValve), 1, true, 402));
    let carrier = vibratory_wrist::model::WristParams::default()
        .x
        .carrier_frequency;
    let line = report["residual_spectrum"]["x.p1"][0]["frequency"]
        .as_f64()
        .unwrap();
    assert!(
        (line - carrier).abs() < 0.3,
        "strongest x.p1 line {line} Hz"
    );
    let valve = report["residual_correlations"]["x.p1"]["x.valve1"]
        .as_f64()
        .unwrap();
    assert!(valve.abs() > 0.3, "x.p1 residual vs x.valve1: {valve}");
}

/// A leak and a directional heat exchange, seen from the position alone, are told apart
/// by no record: the charging/discharging heat form (fitted as a rival there, never named)
/// fits a leak's shape, and a directional heat exchange was named a seal leak before it
/// stood as a rival. The leak's candidate lowers the x validation error by at least 30 %,
/// no effect is named, the two are reported not distinguishable and an experiment that
/// would separate them is suggested.
fn assert_leak_not_told_apart_from_heat(case: &Case, leak: &str) {
    let (report, _, _) = assert_none(case);
    assert_eq!(
        report["confidence"]["not_distinguishable"],
        serde_json::json!([leak, "heat_transfer"]),
        "{}",
        report["confidence"]
    );
    let before = validation(&report["baseline"], "x.position");
    let fitted = report["candidates"].as_array().unwrap();
    let best = fitted
        .iter()
        .filter(|c| c["effect"] == leak)
        .map(|c| validation(c, "x.position"))
        .fold(f64::INFINITY, f64::min);
    assert!(best <= 0.7 * before, "{before:.3e} -> {best:.3e}");
    assert_eq!(
        report["suggested_experiment"]["between"],
        serde_json::json!([leak, "heat_transfer"])
    );
}

/// The orifice leak across the piston on both axes, position only (4 s): the leak lowers
/// the validation error by 83 %, the directional heat form by 78 %, over 7 blocks.
#[test]
fn orifice_leak_from_two_positions_only_is_not_told_apart_from_directional_heat() {
    let case = Case::new(Some(TrueEffect::OrificeInternalLeak), 2, false, 500);
    assert_leak_not_told_apart_from_heat(&case, "internal_leakage");
}

/// A second-order sensor, one axis, position only: the sensor_lag candidate lowers the x
/// validation error by at least 30 % with a calibrated baseline, but a first-order spool
/// lowers it too, and through the position alone the two lags are not told apart (on a
/// ramped-valve record sensor_lag wins as clearly; `estimate.rs`): no effect is named and
/// the report says which two the record leaves open.
#[test]
fn second_order_sensor_from_position_only_is_a_lag_not_told_apart_from_a_valve_lag() {
    let case = Case::new(Some(TrueEffect::SecondOrderSensor), 1, false, 106);
    let (report, _, _) = assert_none(&case);
    assert_eq!(
        report["confidence"]["not_distinguishable"],
        serde_json::json!(["sensor_lag", "valve_dynamics"])
    );
    let before = validation(&report["baseline"], "x.position");
    let lag = report["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["effect"] == "sensor_lag")
        .unwrap();
    let after = validation(lag, "x.position");
    assert!(after <= 0.7 * before, "{before:.3e} -> {after:.3e}");
}

/// A ramped valve, one axis, position only: sensor_lag validates best (52 % lower against
/// valve_dynamics' 14 %), which without the lag check named the wrong effect.
#[test]
fn ramped_valve_from_position_only_is_not_named_sensor_lag() {
    let case = Case::new(Some(TrueEffect::RampedValve), 1, false, 105);
    let (report, _, _) = assert_none(&case);
    let open = report["confidence"]["not_distinguishable"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    assert!(
        open.contains(&serde_json::json!("valve_dynamics")),
        "{open:?}"
    );
}

/// `case` run twice as long (8 s): from one position alone a 4 s record has seven
/// validation blocks of 60 samples, too few for the blocked rule (a leak lower in 6 of 7
/// blocks, 42 % lower in all, is not significant at p < 0.01: t = -1.2, one block far off
/// where the observer's pressures were).
pub(crate) fn eight_seconds(mut case: Case) -> Case {
    case.duration = 2.0 * case.duration + 0.002;
    case.name = format!("{}-8s", case.name);
    case
}

/// A turbulent leak through an orifice across the piston (the candidate is laminar), one
/// axis, position only: the pressures are the model's own estimate (`shooting.rs`), so the
/// leak shows only through the motion. Named, with the x validation error at least 30 %
/// below the calibrated baseline's (before the position-only horizon was 60 samples it
/// came out at 29 %, and null), and a conductance within the laminar equivalents of the
/// generator's orifice: its secant conductance m / (P1 - P2) (eq. 8, area 4e-9 m^2) for
/// chamber pressures of 0.3-0.5 MPa and drops of 0.01-0.1 MPa is 2.7e-11 to 1.4e-10
/// kg/(s Pa).
#[test]
fn orifice_leak_is_named_as_internal_leakage_from_one_position_only_with_the_leak_conductance() {
    let report = assert_found(&eight_seconds(Case::new(
        Some(TrueEffect::OrificeInternalLeak),
        1,
        false,
        101,
    )));
    // Either form stands for the generator's leak path (ISO 6358): the laminar one by its
    // equivalent conductance, the orifice one (eq. 8, the same choked flow per area) by an
    // area near the path's.
    let after = &report["after"]["parameters"];
    match report["effects"][0]["form"].as_str() {
        Some("laminar") => {
            let leak = after["x.internal_leakage"].as_f64().unwrap();
            assert!((2.5e-11..1.5e-10).contains(&leak), "{leak}");
        }
        Some("orifice") => {
            let area = after["x.internal_leak_area"].as_f64().unwrap();
            let truth = rig_generator::truth::INTERNAL_LEAK_AREA;
            assert!((0.5 * truth..2.0 * truth).contains(&area), "{area}");
        }
        other => panic!("internal_leakage in another form: {other:?}"),
    }
}

/// An external leak (turbulent, through an orifice to the atmosphere; the candidate is
/// laminar), one axis, position only (8 s): the leak lowers the validation error by 59 %,
/// the directional heat form by 57 %, over 27 blocks: not told apart.
#[test]
fn orifice_leak_to_atmosphere_from_one_position_only_is_not_told_apart_from_directional_heat() {
    let case = eight_seconds(Case::new(
        Some(TrueEffect::OrificeExternalLeak),
        1,
        false,
        102,
    ));
    assert_leak_not_told_apart_from_heat(&case, "external_leakage");
}

/// A line of four volumes and four resistances (the candidate is one lumped line, its
/// time constant fitted within 0.3-10 ms from the model's 1 ms, not handed the
/// generator's 2.5 ms), one axis, position only: named, x validation error at least 30 %
/// lower. Before the restarts took the line pressures from the observer (`shooting.rs`)
/// the line's fit was worse than the baseline's and the record was named internal_leakage.
#[test]
fn segmented_line_is_named_as_tube_dynamics_from_one_position_only() {
    assert_found(&eight_seconds(Case::new(
        Some(TrueEffect::SegmentedLine),
        1,
        false,
        104,
    )));
}

/// A tilt and a hose spring, both axes, position only. The one-chamber leak out of the
/// chamber the load pushes against lowers the validation error nearly as much as a
/// constant load or a spring alone (91 % against 93 % on 8 s): from the motion alone a
/// force on the piston and a pressure lost from one chamber both shift the PI
/// controller's duty. Only the force with its pull-back (gravity on the tilt plus the
/// hose, the preloaded-spring form) fits the position's excursions, and it is named;
/// the leak is not. With the pressures measured the load is named too
/// (`tilt_and_spring_are_named_as_a_constant_load_with_pressures_on_two_axes`).
#[test]
fn tilt_and_spring_from_two_positions_only_are_named_a_load_in_its_preloaded_spring_form() {
    let case = Case::new(Some(TrueEffect::TiltAndSpring), 2, false, 503);
    let report = assert_found(&case);
    let first = &report["effects"][0];
    assert_eq!(first["form"], "preloaded_spring", "{first}");
    for axis in ["x", "y"] {
        let k = first["parameters"][format!("{axis}.load_stiffness")]
            .as_f64()
            .unwrap();
        // The generator's hose: 300 N/m at the centre, stiffening with the displacement.
        assert!(k > 0.0, "{axis}: a pull-back, not a push: {first}");
    }
    assert!(
        !report["effects"]
            .as_array()
            .unwrap()
            .iter()
            .any(|e| e["effect"] == "external_leakage"),
        "{}",
        report["effects"]
    );
}

/// Records of the generator in forms other than the candidates': a chamber whose air
/// enters near adiabatically and leaves nearer isothermally (exponents 1.3 and 1.1, each
/// flow at its own, the volume work at their mean): heat_transfer, in the form with
/// exponents of their own for charging and discharging (Richer & Hurmuzlu's, on the net
/// flow), the charging one the higher on both axes, and the orifice areas not calibrated
/// outside their uncertainty to stand in for it.
#[test]
fn directional_heat_exchange_is_named_heat_transfer_in_its_charging_discharging_form() {
    let case = Case::new(Some(TrueEffect::DirectionalPolytropic), 2, true, 410);
    let report = assert_found(&case);
    let first = &report["effects"][0];
    assert_eq!(first["form"], "charging_discharging", "{first}");
    for axis in ["x", "y"] {
        let n = |name: &str| {
            first["parameters"][format!("{axis}.{name}")]
                .as_f64()
                .unwrap()
        };
        let (charging, discharging) = (n("charging_exponent"), n("discharging_exponent"));
        assert!(
            (1.0..=1.4).contains(&discharging) && charging > discharging + 0.05,
            "{axis}: charging {charging}, discharging {discharging}"
        );
    }
    for setting in report["settings"].as_array().unwrap() {
        assert_eq!(setting["outside"], false, "{setting}");
    }
}

/// `report`'s first effect must be `heat_transfer` in its `polytropic` form, with the
/// exponent on each of `axes` between isothermal (1) and 1.35, short of the adiabatic
/// k = 1.4, and their mean within 0.1 of the truth's 1.2: the model's form takes the
/// inflow at the supply's temperature, the truth's at the chamber's, so the fitted n is
/// the truth's only to within the forms' difference (and the orifice area, calibrated
/// with it, takes part of the flow's).
fn assert_polytropic(report: &Value, axes: &[&str]) {
    let first = &report["effects"][0];
    assert_eq!(first["effect"], "heat_transfer", "{first}");
    assert_eq!(first["form"], "polytropic", "{first}");
    let exponents: Vec<f64> = axes
        .iter()
        .map(|axis| {
            first["parameters"][format!("{axis}.polytropic_exponent")]
                .as_f64()
                .unwrap()
        })
        .collect();
    let mean = exponents.iter().sum::<f64>() / exponents.len() as f64;
    assert!(
        exponents.iter().all(|n| (1.0..=1.35).contains(n)) && (mean - 1.2).abs() <= 0.1,
        "{axes:?}: n = {exponents:?}"
    );
}

/// One polytropic process of the chamber air, n = 1.2, in the textbook form (the air at
/// the temperature the polytropic relation gives at its pressure, the inflow's energy
/// too): heat_transfer in its polytropic form with the exponent near 1.2, from two axes
/// with the pressures, 8 s (at 4 s the baseline's friction barely leaves the paper's, which
/// `assert_found` refuses: the viscous friction is weakly seen in a short record).
#[test]
fn a_polytropic_process_is_named_heat_transfer_in_its_polytropic_form_with_pressures() {
    let case = eight_seconds(Case::new(Some(TrueEffect::PolytropicProcess), 2, true, 410));
    assert_polytropic(&assert_found(&case), &["x", "y"]);
}

/// The same polytropic process seen from the two positions alone, 8 s: named, in the
/// same form, with the exponent near 1.2.
#[test]
fn a_polytropic_process_is_named_heat_transfer_from_two_positions_only() {
    let case = eight_seconds(Case::new(
        Some(TrueEffect::PolytropicProcess),
        2,
        false,
        410,
    ));
    assert_polytropic(&assert_found(&case), &["x", "y"]);
}

/// A leak out of chamber 1 alone (a worn fitting, ISO 6358), one axis, position only: the
/// leak is named external_leakage in a form of chamber 1 alone (laminar or eq. 8), not the
/// load its one-sidedness resembles. On the
/// standard 4 s the two stay "not distinguishable" (both lower the validation error by
/// more than 90 %, over 7 blocks their difference is not significant); the record here is
/// the same experiment run three times as long, which the rule must then decide.
#[test]
fn a_leak_out_of_one_chamber_is_named_external_leakage_from_one_position_only() {
    let mut case = Case::new(Some(TrueEffect::OneChamberOrificeLeak), 1, false, 412);
    case.duration = 3.0 * case.duration + 0.002;
    case.name = "one-chamber-leak-x-position-12s".into();
    assert_leak_of_chamber_1(&assert_found(&case));
}

/// Record `index` of the survey of `seed` (`build-tools survey --seed S --first K --cases
/// 1`), checked to be the one-effect record of `effect` on `axes` axes, with the pressures
/// or not, that its test describes, and named after it.
pub(crate) fn survey_record(
    seed: u64,
    index: usize,
    effect: TrueEffect,
    (axes, pressures): (usize, bool),
) -> Case {
    let mut case = build_tools::survey::draw(seed, index);
    assert_eq!(case.effect, Some(effect));
    assert_eq!(
        (case.axes, case.pressures, case.second),
        (axes, pressures, None)
    );
    case.name = format!("survey-{seed}-{index:03}");
    case
}

/// That the report names exactly one effect (one step of `effects`).
pub(crate) fn assert_one_effect(report: &Value) {
    let effects = report["effects"].as_array().unwrap();
    assert_eq!(effects.len(), 1, "{effects:?}");
}

/// The first effect of `report` is a leak of chamber 1 alone (laminar or eq. 8).
pub(crate) fn assert_leak_of_chamber_1(report: &Value) {
    let form = &report["effects"][0]["form"];
    assert!(
        form == "chamber_1" || form == "orifice_chamber_1",
        "a leak of chamber 1 alone: {}",
        report["effects"]
    );
}

/// A seal leak across the piston and a tilt with a stiffening hose spring at once, two axes
/// with pressures, 8 s: both are named, in the `effects` list, each step significant
/// against the model before it. (Of the first 4 s alone: the constant load, then its spring
/// form, then the leak validates best but not significantly better than a wall heat
/// exchange over 14 blocks, and the selection stops.)
#[test]
fn a_seal_leak_and_a_tilt_together_are_both_named() {
    let mut case = eight_seconds(Case::new(
        Some(TrueEffect::OrificeInternalLeak),
        2,
        true,
        413,
    ));
    case.second = Some(TrueEffect::TiltAndSpring);
    case.name = "leak-and-tilt-xy-pressures".into();
    let (report, _, _) = identify(&case);
    let names = common::effect_names(&report);
    assert!(
        names.contains(&"internal_leakage") && names.contains(&"constant_load"),
        "{names:?}: {}",
        report["confidence"]
    );
    for e in report["effects"].as_array().unwrap() {
        assert!(e["evidence"]["p_lower"].as_f64().unwrap() < 0.01, "{e}");
    }
}

/// The same rig with the same leak recorded four times longer (the 4 s experiment
/// repeated): the same effect, on evidence at least as firm.
#[test]
fn the_same_leak_recorded_four_times_longer_gives_the_same_verdict() {
    let short = Case::new(Some(TrueEffect::OrificeInternalLeak), 2, true, 414);
    let mut long = short.clone();
    long.duration = 4.0 * short.duration + 0.003;
    long.name = "internal_leakage-xy-pressures-16s".into();
    let (a, _, _) = identify(&short);
    let (b, _, _) = identify(&long);
    assert_eq!(a["effect"], "internal_leakage", "{}", a["confidence"]);
    assert_eq!(b["effect"], a["effect"], "{}", b["confidence"]);
    let p = |r: &Value| r["effects"][0]["evidence"]["p_lower"].as_f64().unwrap();
    assert!(p(&b) <= p(&a), "p {} (4 s) -> {} (16 s)", p(&a), p(&b));
}

#[test]
fn null_records_name_no_effect() {
    assert_none(&Case::new(None, 1, true, 404));
    assert_none(&Case::new(None, 1, false, 300));
}

#[test]
fn null_two_axis_record_names_none_and_its_calibration_simulates() {
    // The cost of this record is measured by `cargo bench --bench identify`, not here.
    let case = Case::new(None, 2, true, 301);
    let (report, _, dir) = assert_none(&case);
    // The report has the format's fields, per measured column.
    for key in [
        "baseline",
        "after",
        "candidates",
        "fit_window",
        "validation_window",
    ] {
        assert!(report.get(key).is_some(), "no {key}");
    }
    for column in ["x.position", "x.p1", "x.p2", "y.position", "y.p1", "y.p2"] {
        assert!(
            report["baseline"]["validation_rmse"][column].is_number(),
            "{column}"
        );
    }
    // Every form of the library that may open an effect is in the first round: fitted, or
    // screened out by a score below every fitted one's.
    let fitted = report["candidates"].as_array().unwrap();
    let screened = report["screened_out"].as_array().unwrap();
    let library = vibratory_wrist::identify::wrist::candidates::LIBRARY;
    assert_eq!(
        fitted.len() + screened.len(),
        library.iter().filter(|c| c.opens()).count()
    );
    assert!(!fitted.is_empty() && !screened.is_empty());
    // Screened out: a form with at least six fitted forms scoring as high, one of them of
    // its own effect (the first round fits the six best and every effect's best form).
    let score = |c: &Value| c["residual_score"].as_f64().unwrap();
    for c in screened {
        let higher: Vec<&Value> = fitted.iter().filter(|f| score(f) >= score(c)).collect();
        assert!(higher.len() >= 6, "{c}");
        assert!(higher.iter().any(|f| f["effect"] == c["effect"]), "{c}");
    }
    for plot in ["autocorrelation", "residual_spectrum"] {
        assert!(dir.join(format!("plots/x.position_{plot}.png")).exists());
    }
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
    // The calibrated friction is in the TOML.
    let text = std::fs::read_to_string(&calibrated).unwrap();
    let viscous = report["after"]["parameters"]["x.viscous_friction"]
        .as_f64()
        .unwrap();
    assert!(text.contains("\"x.viscous_friction\""), "{text}");
    let line = text
        .lines()
        .find(|l| l.starts_with("\"x.viscous_friction\""))
        .unwrap();
    let cell = line.split('=').nth(1).unwrap();
    let value: f64 = cell.split('#').next().unwrap().trim().parse().unwrap();
    assert!((value / viscous - 1.0).abs() < 1e-9, "{line} vs {viscous}");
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

/// The survey's fixed subset (`cargo run --release -p build-tools -- survey`,
/// docs/identification.md): records 0-5 of seed 2026, drawn at random over the effect (none,
/// one, two), its strength, an orifice set otherwise than declared, the carrier, the axes,
/// the pressures and the length, in the generator's forms, not the candidates'. Not one of
/// them may be given a wrong name; each leaves its report, and the survey its tables.
#[test]
fn survey_subset_gives_no_wrong_name() {
    use build_tools::survey::{self, Verdict};
    let dir = scratch("survey");
    let outcomes = survey::run(2026, 0, 6, &dir).unwrap();
    let wrong: Vec<String> = outcomes
        .iter()
        .filter(|o| o.verdict == Verdict::Wrong)
        .map(survey::line)
        .collect();
    assert!(wrong.is_empty(), "wrong names:\n{}", wrong.join("\n"));
    let csv = std::fs::read_to_string(dir.join("survey.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + outcomes.len(), "{csv}");
    for o in &outcomes {
        assert!(dir
            .join("records")
            .join(format!("{}.json", o.case.name))
            .is_file());
    }
    assert!(dir.join("confusion.png").metadata().unwrap().len() > 1000);
}

/// A ramped spool and a leak out of one chamber at once, two axes with pressures, 5.3 s:
/// in the first round neither stands out (the valve's forms and a line take up the spool's
/// ramp alike, and the leak, hidden under it, gains little), so the selection looks one
/// step further from each contender (`pipeline/select.rs`, `settle`): the continuation
/// with the valve and then the leak validates significantly better than the line's. Both
/// are named, each step significant against the model before it.
#[test]
fn a_ramped_valve_and_a_one_chamber_leak_together_are_both_named() {
    let mut case = Case::new(Some(TrueEffect::RampedValve), 2, true, 415);
    case.duration = 5.3;
    case.second = Some(TrueEffect::OneChamberOrificeLeak);
    case.strength = 1.8;
    case.carrier_frequency = Some(17.5);
    case.name = "ramped-valve-and-one-chamber-leak-xy-pressures".into();
    let (report, _, _) = identify(&case);
    let names = common::effect_names(&report);
    assert!(
        names.contains(&"valve_dynamics") && names.contains(&"external_leakage"),
        "{names:?}: {}",
        report["confidence"]
    );
    for e in report["effects"].as_array().unwrap() {
        assert!(e["evidence"]["p_lower"].as_f64().unwrap() < 0.01, "{e}");
    }
}
