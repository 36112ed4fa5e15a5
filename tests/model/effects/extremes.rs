//! Extreme but legal effect settings stay physical; illegal ones are errors naming the
//! parameter; every effect parameter round-trips through the rig TOML and the table.

use super::*;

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
        p.supply_volume = vibratory_wrist::model::params::MIN_SUPPLY_VOLUME;
        p.supply_orifice_area = max("supply_orifice_area");
    });
    add("smallest supply, stiffest proportional regulator", &|p| {
        p.supply_volume = vibratory_wrist::model::params::MIN_SUPPLY_VOLUME;
        p.supply_orifice_area = 0.0;
        p.supply_regulator_conductance = max("supply_regulator_conductance");
    });
    add("supply without regulator", &|p| {
        p.supply_volume = vibratory_wrist::model::params::MIN_SUPPLY_VOLUME;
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
