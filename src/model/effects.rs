//! The constants of the optional physical effects of one axis (issue 4, `docs/formats.md`
//! section 3), precomputed once per parameter set. Every effect is off by default; an effect
//! that is off is one predictable branch in the right-hand side and leaves the paper's
//! arithmetic untouched. The physics of each effect is in the file of its physical part:
//! `leakage.rs`, `heat_transfer.rs`, `tube.rs`, `spool.rs`, `sensor.rs`, `load.rs`,
//! `friction.rs` (pressure-dependent friction) and `supply.rs` (shared by the axes).

use super::params::AxisParams;
use super::tube::Line;

/// Effect constants of one axis.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisEffects {
    /// C_i, kg/(s Pa) (`leakage.rs`).
    pub internal_leakage: f64,
    /// C_e of chamber 1 and of chamber 2, kg/(s Pa): the leak of both chambers plus each
    /// one's own (`leakage.rs`).
    pub external_leakage: [f64; 2],
    /// Effective areas of the orifice-form leaks, m^2: across the piston, and of chamber 1
    /// and of chamber 2 to the atmosphere (the leak of both plus each one's own,
    /// `leakage.rs`).
    pub internal_leak_area: f64,
    pub external_leak_area: [f64; 2],
    /// Whether any leak is there.
    pub leaks: bool,
    /// The valve-chamber lines (`tube.rs`), when modelled.
    pub line: Option<Line>,
    /// tau_v, s; 0: instantaneous spool (`spool.rs`). The opening's under the
    /// opening/closing form.
    pub valve_time_constant: f64,
    /// The closing's tau_v, s: `valve_time_constant` unless the opening/closing form
    /// gives it its own.
    pub valve_closing_time_constant: f64,
    /// tau_s, s; 0: ideal sensor (`sensor.rs`).
    pub sensor_time_constant: f64,
    /// tau_f of the sensor's filter stage, s; 0: first order (`sensor.rs`).
    pub sensor_filter_time_constant: f64,
    /// F_c, N (`load.rs`).
    pub constant_load: f64,
    /// k_l, N/m (`load.rs`, spring form).
    pub load_stiffness: f64,
    /// c_p, N/Pa (`friction.rs`).
    pub friction_pressure_coefficient: f64,
    /// c_s, N/Pa (`friction.rs`).
    pub stiction_pressure_coefficient: f64,
    /// m of the power-law form (`friction.rs`); 1: linear in the gauge sum.
    pub friction_pressure_exponent: f64,
    /// h A, W/K; 0: no chamber temperature (`heat_transfer.rs`).
    pub wall_heat_conductance: f64,
    /// Whether the air let in and the air let out have exponents of their own
    /// (`heat_transfer.rs`, charging/discharging form).
    pub directional_heat: bool,
    /// Whether every effect of the axis is off: the right-hand side then takes the paper's
    /// own short path (the polytropic exponent, folded into the constants, needs no other).
    pub none: bool,
}

impl AxisEffects {
    /// The effects of `p`; `n_r_ts` is `n R Ts` of the chambers.
    pub fn new(p: &AxisParams, n_r_ts: f64) -> Self {
        let mut effects = Self {
            internal_leakage: p.internal_leakage,
            external_leakage: [
                p.external_leakage + p.external_leakage_1,
                p.external_leakage + p.external_leakage_2,
            ],
            internal_leak_area: p.internal_leak_area,
            external_leak_area: [
                p.external_leak_area + p.external_leak_area_1,
                p.external_leak_area + p.external_leak_area_2,
            ],
            leaks: false,
            line: (p.tube_volume > 0.0)
                .then(|| Line::new(p.tube_volume, p.tube_time_constant, n_r_ts)),
            valve_time_constant: p.valve_time_constant,
            valve_closing_time_constant: if p.valve_closing_time_constant > 0.0 {
                p.valve_closing_time_constant
            } else {
                p.valve_time_constant
            },
            sensor_time_constant: p.sensor_time_constant,
            sensor_filter_time_constant: p.sensor_filter_time_constant,
            constant_load: p.constant_load,
            load_stiffness: p.load_stiffness,
            friction_pressure_coefficient: p.friction_pressure_coefficient,
            stiction_pressure_coefficient: p.stiction_pressure_coefficient,
            friction_pressure_exponent: p.friction_pressure_exponent,
            wall_heat_conductance: p.wall_heat_conductance,
            directional_heat: p.charging_exponent != 0.0 || p.discharging_exponent != 0.0,
            none: false,
        };
        // Every leak parameter is non-negative (the variable table's ranges), so a leak is
        // there when a conductance or an area of a chamber is.
        effects.leaks = effects.internal_leakage != 0.0
            || effects.internal_leak_area != 0.0
            || effects.external_leakage.iter().any(|&c| c != 0.0)
            || effects.external_leak_area.iter().any(|&a| a != 0.0);
        effects.none = !effects.leaks
            && effects.line.is_none()
            && effects.valve_time_constant == 0.0
            && effects.sensor_time_constant == 0.0
            && effects.constant_load == 0.0
            && effects.load_stiffness == 0.0
            && effects.friction_pressure_coefficient == 0.0
            && effects.stiction_pressure_coefficient == 0.0
            && effects.wall_heat_conductance == 0.0
            && !effects.directional_heat;
        effects
    }
}
