//! `wrist identify --data` on synthetic rig records whose settings are off their declared
//! values (the flow-control orifice, the supply pressure, the moving mass, the position
//! sensor), with no effect or one beside them: a setting is calibrated within its declared
//! uncertainty and reported, never named as an effect; and a rig whose seal friction
//! follows another law than Fig. 4's, which the calibrated baseline takes up (the helpers
//! are those of `identify_wrist_data.rs`).

use super::identify_wrist_data::{
    assert_found, assert_leak_of_chamber_1, assert_none, assert_one_effect, eight_seconds,
    identify, survey_record,
};
use crate::common;
use build_tools::rig_generator::{Case, TrueEffect};
use serde_json::Value;

/// The entry of the report's `settings` list for the setting `name`.
fn setting<'r>(report: &'r Value, name: &str) -> &'r Value {
    report["settings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == name)
        .unwrap_or_else(|| panic!("no {name} in {}", report["settings"]))
}

/// That the orifice of each of `axes` is reported outside its uncertainty, within 0.05
/// of `ratio` times its declared area.
fn assert_orifices_reported_off(report: &Value, axes: &[&str], ratio: f64) {
    for axis in axes {
        let setting = setting(report, &format!("{axis}.orifice_area"));
        assert_eq!(setting["outside"], true, "{setting}");
        let calibrated = setting["ratio"].as_f64().unwrap();
        assert!((calibrated - ratio).abs() < 0.05, "{setting}");
    }
}

/// The flow-control orifice set 20 % tighter than declared, nothing else: a setting that
/// is off is calibrated and reported outside its +-10 % uncertainty, and no effect is named
/// for it.
#[test]
fn an_orifice_set_tighter_than_declared_is_a_setting_outside_its_uncertainty_not_an_effect() {
    let mut case = Case::new(None, 2, true, 411);
    case.name = "orifice-off-xy-pressures".into();
    case.friction_drift = 0.0;
    case.orifice_scale = 0.8;
    let (report, _, _) = assert_none(&case);
    for axis in ["x", "y"] {
        let setting = setting(&report, &format!("{axis}.orifice_area"));
        assert_eq!(setting["outside"], true, "{setting}");
        let ratio = setting["ratio"].as_f64().unwrap();
        assert!((0.72..0.88).contains(&ratio), "{setting}");
    }
}

/// The supply regulator set 5 % below its declared gauge pressure (4.2 % of the absolute
/// Ps), nothing else, two axes with pressures, 8 s, the rig TOML declaring the supply
/// pressure uncertain by +-5 % (`[uncertainty]`): the chambers never reach the declared Ps,
/// which a drooping supply volume would also explain. The setting is calibrated within its
/// uncertainty to the rig's value and reported, and no effect is named.
#[test]
fn a_supply_set_lower_than_declared_uncertain_is_calibrated_not_named_supply_dynamics() {
    let mut case = eight_seconds(Case::new(None, 2, true, 416));
    case.name = "supply-low-xy-pressures".into();
    case.supply_scale = 0.95;
    case.uncertainty = vec![("supply_pressure".into(), 0.05)];
    let (report, _, _) = assert_none(&case);
    let setting = setting(&report, "supply_pressure");
    assert_eq!(setting["outside"], false, "{setting}");
    // The truth: Patm + 0.95 (Ps - Patm) over Ps, Table 1's 1 and 6 kgf/cm^2.
    let truth = (1.0 + 0.95 * 5.0) / 6.0;
    let ratio = setting["ratio"].as_f64().unwrap();
    assert!((ratio - truth).abs() < 0.01, "{setting}");
}

/// A payload half as heavy again as the rig TOML's moving mass (a gripper and its part),
/// nothing else, two axes with the pressures, the masses declared uncertain by +-20 %:
/// calibrated to the rig's (within 10 % of the true 1.5), reported outside their
/// uncertainty, and no effect named. Held at the declared mass the same record is named
/// `sensor_lag` (docs/identification.md): a heavier piston lags its drive as a slow
/// sensor lags the piston.
#[test]
fn a_payload_heavier_than_declared_uncertain_is_calibrated_not_named_an_effect() {
    let mut case = eight_seconds(Case::new(None, 2, true, 420));
    case.name = "payload-xy-pressures".into();
    case.mass_scale = 1.5;
    case.uncertainty = vec![("x.mass".into(), 0.2), ("y.mass".into(), 0.2)];
    let (report, _, _) = assert_none(&case);
    for name in ["x.mass", "y.mass"] {
        let setting = setting(&report, name);
        assert_eq!(setting["outside"], true, "{setting}");
        let ratio = setting["ratio"].as_f64().unwrap();
        assert!((ratio / 1.5 - 1.0).abs() < 0.1, "{setting}");
    }
}

/// Survey record 3-162 (`build-tools survey --seed 3 --first 162 --cases 1`): a leak out of
/// chamber 1 alone (ISO 6358, a worn fitting, 0.57 of the generator's nominal area) on both
/// axes, seen from the two positions alone, 12.2 s, both orifices set at 0.815 of their
/// declared areas. With the orifices held at their declared areas the preloaded spring
/// validated best (78.6 % lower, the leak 73.7 %) and `constant_load` was named; from the
/// settings' rival the leak is named in a form of chamber 1 alone and the orifices are
/// reported off, near their true 0.815.
#[test]
fn survey_record_of_a_one_chamber_leak_beside_tight_orifices_is_named_from_two_positions() {
    let case = survey_record(3, 162, TrueEffect::OneChamberOrificeLeak, (2, false));
    let report = assert_found(&case);
    assert_leak_of_chamber_1(&report);
    assert_orifices_reported_off(&report, &["x", "y"], 0.815);
}

/// Survey record 3-186 (`build-tools survey --seed 3 --first 186 --cases 1`): a leak out of
/// chamber 1 alone on one axis with the pressures, 6.8 s, the orifice at 0.82 of its
/// declared area. With the orifice calibrated at the 0.90 edge of its +-10 %, the leak was
/// named, then a sensor lag and a seal leak on top of it, neither in the rig. From the
/// settings' rival the same leak alone validates as well: it is the one effect named, and
/// the orifice is reported off, near its true 0.82.
#[test]
fn survey_record_of_a_one_chamber_leak_beside_a_tight_orifice_names_the_leak_alone() {
    let case = survey_record(3, 186, TrueEffect::OneChamberOrificeLeak, (1, true));
    let report = assert_found(&case);
    assert_one_effect(&report);
    assert_leak_of_chamber_1(&report);
    assert_orifices_reported_off(&report, &["x"], case.orifice_scale);
}

/// Survey record 17-104 of a seed no rule was tuned on: a leak out of chamber 1 on two
/// axes with the pressures, 2.4 s, both orifices at 0.84 of their declared areas. The leak
/// was named, then a polytropic heat exchange beside it, which took up what the orifices
/// held at the 0.90 edge of their +-10 % left. Against the leak's model with the orifices
/// calibrated within three uncertainties the heat exchange validates worse (27 % higher):
/// the leak is the one effect named, and the orifices are reported off, near their true
/// 0.84 (`pipeline/beside_settings.rs`).
#[test]
fn survey_record_of_a_leak_beside_tight_orifices_names_no_heat_exchange_for_the_orifices() {
    let case = survey_record(17, 104, TrueEffect::OneChamberOrificeLeak, (2, true));
    let report = assert_found(&case);
    assert_one_effect(&report);
    assert_leak_of_chamber_1(&report);
    assert_orifices_reported_off(&report, &["x", "y"], case.orifice_scale);
}

/// A line of four segments on both axes with pressures, 4 s, both orifices 1.2 times their
/// declared areas. The baseline left the orifices inside their +-10 %, and the fits with
/// the line and an external leak took them to the 1.10 edge: the line and the leak were
/// named. The final model's settings at their edge call for the settings' rival too, and
/// from it the line alone is named, with the orifices reported off, near their true 1.2.
#[test]
fn a_line_beside_wide_orifices_is_named_alone_with_the_orifices_reported() {
    let mut case = Case::new(Some(TrueEffect::SegmentedLine), 2, true, 904);
    case.name = "line-wide-orifices-xy-pressures".into();
    case.orifice_scale = 1.2;
    let report = assert_found(&case);
    assert_one_effect(&report);
    assert_orifices_reported_off(&report, &["x", "y"], 1.2);
}

/// A tilt with a stiffening hose spring on one axis seen from the position, behind a sensor
/// filter of four equal stages (6 ms in all), 8 s, the orifice as declared. The load is
/// named first; the lag then stays undecided between the sensor and the valves. The
/// settings' rival (the orifice free within three uncertainties) named a leak out of
/// chamber 1 with the orifice at 0.77 of declared: the orifice's freedom took up the lag,
/// and the leak validated better than the load without it. Against the load with the
/// lag its selection needs, the rival's model is far worse: the load stands, no leak is
/// named and no setting is reported off.
#[test]
fn a_tilt_behind_a_lagging_sensor_is_named_a_load_not_a_leak_with_the_orifice_off() {
    let mut case = eight_seconds(Case::new(Some(TrueEffect::TiltAndSpring), 1, false, 936));
    case.second = Some(TrueEffect::SensorFilterChain);
    case.name = "tilt-sensor-filter-x-position".into();
    let (report, _, _) = identify(&case);
    assert_eq!(
        report["effect"], "constant_load",
        "{}",
        report["confidence"]
    );
    let names = common::effect_names(&report);
    assert!(!names.contains(&"external_leakage"), "{names:?}");
    // With the orifice held (position only) the report has no settings list.
    for s in report["settings"].as_array().into_iter().flatten() {
        assert_eq!(s["outside"], false, "{s}");
    }
}

/// An isothermal process (the polytropic process at twice its strength: n = 1), two axes
/// with the pressures, 4 s: named heat_transfer in its polytropic form, the exponent at
/// the isothermal end. The settings' rival explained it as well with both orifices at
/// 0.70 of declared, the edge of the three uncertainties it may use, and nothing was
/// named: a rival that needs its settings at the edge of its reach is not used.
#[test]
fn an_isothermal_process_is_named_heat_transfer_not_orifices_at_the_edge_of_their_reach() {
    let mut case = Case::new(Some(TrueEffect::PolytropicProcess), 2, true, 973);
    case.strength = 2.0;
    case.name = "isothermal-xy-pressures".into();
    let report = assert_found(&case);
    let first = &report["effects"][0];
    assert_eq!(first["form"], "polytropic", "{first}");
    for axis in ["x", "y"] {
        let n = first["parameters"][format!("{axis}.polytropic_exponent")]
            .as_f64()
            .unwrap();
        assert!(n <= 1.1, "{axis}: n = {n}");
    }
}

/// A position sensor zeroed 1.2 mm off the stroke's centre on both axes, nothing else, two
/// axes with the pressures, 8 s, the rig TOML declaring the offsets uncertain by +-0.5 mm
/// (an absolute uncertainty: the declared offset is 0): the piston runs 1.2 mm off where
/// the reading says, its chambers' volumes with it. The offsets are calibrated within 0.1
/// mm of the truth, reported outside their uncertainty, and no effect is named. Held at
/// the declared zero the same record is named `external_leakage` (docs/identification.md).
#[test]
fn a_sensor_zeroed_off_centre_declared_uncertain_is_calibrated_not_named_an_effect() {
    let mut case = eight_seconds(Case::new(None, 2, true, 609));
    case.name = "sensor-offset-xy-pressures".into();
    case.sensor_offset = 1.2e-3;
    case.uncertainty = vec![
        ("x.sensor_offset".into(), 5e-4),
        ("y.sensor_offset".into(), 5e-4),
    ];
    let (report, _, _) = assert_none(&case);
    for name in ["x.sensor_offset", "y.sensor_offset"] {
        let setting = setting(&report, name);
        assert_eq!(setting["outside"], true, "{setting}");
        assert!(setting["ratio"].is_null(), "{setting}");
        let offset = setting["calibrated"].as_f64().unwrap();
        assert!((offset - 1.2e-3).abs() < 1e-4, "{setting}");
    }
}

/// A position sensor reading 10 % more per metre than declared on both axes (a gap
/// sensor calibrated on another target), nothing else, two axes with the pressures, 8 s,
/// declared uncertain by +-5 %: calibrated and reported outside its uncertainty on the
/// axis the record shows it best, above declared on both, and no effect named. Held as
/// declared the same record is named `heat_transfer` (docs/identification.md).
#[test]
fn a_sensor_reading_more_than_declared_uncertain_is_calibrated_not_named_an_effect() {
    let mut case = eight_seconds(Case::new(None, 2, true, 610));
    case.name = "sensor-scale-xy-pressures".into();
    case.sensor_scale = 1.1;
    case.uncertainty = vec![
        ("x.sensor_scale".into(), 0.05),
        ("y.sensor_scale".into(), 0.05),
    ];
    let (report, _, _) = assert_none(&case);
    let ratios: Vec<f64> = ["x.sensor_scale", "y.sensor_scale"]
        .iter()
        .map(|n| setting(&report, n)["ratio"].as_f64().unwrap())
        .collect();
    assert!(ratios.iter().all(|r| *r > 1.03), "{ratios:?}");
    assert!(ratios.iter().any(|r| (r - 1.1).abs() < 0.02), "{ratios:?}");
}

/// The truth's seal friction by a smooth law without a stick phase (Simscape's
/// translational friction, the generator's `smooth_friction`), as a simulator written
/// elsewhere would have it, nothing else, two axes with the pressures, 8 s: the model's
/// Fig. 4 law sticks at every reversal where the truth creeps through, and the calibrated
/// Coulomb, stiction and viscous levels take the difference up: no effect is named, and
/// the report's method says which candidate came nearest and what it fell short of.
#[test]
fn a_smooth_friction_law_without_a_stick_phase_is_not_named_an_effect() {
    let mut case = eight_seconds(Case::new(None, 2, true, 701));
    case.name = "smooth-friction-xy-pressures".into();
    case.friction_drift = 0.0;
    case.smooth_friction = true;
    let (report, _, _) = assert_none(&case);
    let method: Vec<&str> = report["method"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert!(
        method
            .iter()
            .any(|m| m.starts_with("step 1: none added; the best, ") && m.contains("needs")),
        "{method:#?}"
    );
}
