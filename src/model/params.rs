//! Parameters of the wrist, SI, with the paper's values as defaults (Table 1, the table of
//! Fig. 4, the captions of Figs. 6 and 7). Every assumption the paper leaves open is written
//! here (the air's in `gas.rs`), once, next to the parameter it concerns.

// The air is its own module, which orifice.rs reads without the parameters (the consistency
// check below uses the orifice law).
pub use super::gas::Gas;
use super::units::{CM, CM2, CM3, KGF, KGF_PER_CM2};

/// Which row of the Fig. 4 table an axis uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrictionRow {
    /// x axis with the 2.15 kg gripper.
    X2150g,
    /// x axis with the 3.15 kg gripper (Fig. 6(b)).
    X3150g,
    /// y axis, 1.7 kg.
    Y,
}

/// Parameters of one axis: cylinder, valves, flow control valve, PWM and PI controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisParams {
    /// Moving mass M, kg (Fig. 4 table).
    pub mass: f64,
    /// Piston area A, m^2 (Table 1: 1.131 cm^2, a 12 mm bore, both sides: the paper's
    /// eq. (7) and (9) use one A for both chambers).
    pub piston_area: f64,
    /// V0, m^3: volume of each chamber at mid-stroke including its line (Table 1: 1.806 cm^3).
    pub dead_volume: f64,
    /// Stroke, m. Not in the paper: the FESTO ADV-12-10 has a 10 mm stroke, so the end stops
    /// are at +-5 mm around the mid-stroke origin.
    pub stroke: f64,
    /// Effective orifice area Ae of the flow control valve, m^2. Assumption: the GRO-M5
    /// throttles both directions, so the same Ae acts on the supply path and on the exhaust
    /// path of both valves of the axis. Uncertain on another rig (a throttle set by hand):
    /// `wrist identify` calibrates it within its declared uncertainty (default +-10 %, a
    /// rig TOML's `[uncertainty]` table, docs/identification.md).
    pub orifice_area: f64,
    /// Viscous friction B, N s/m (Table 1: Bx = 0.075, By = 0.085 kgf/(cm/s)).
    pub viscous_friction: f64,
    /// Fcoul of Fig. 4, N.
    pub coulomb_friction: f64,
    /// Fstic of Fig. 4, N.
    pub stiction_friction: f64,
    /// fs of Fig. 4, s/m (3.5 s/cm).
    pub stribeck_rate: f64,
    /// fv of Fig. 4, m/s (0.54 cm/s).
    pub stribeck_velocity: f64,
    /// tau_on, s (Table 1). Uncertain for another batch of valves: `wrist identify`
    /// calibrates it within its declared uncertainty (a rig TOML's `[uncertainty]` table).
    pub valve_delay_on: f64,
    /// tau_off, s (Table 1).
    pub valve_delay_off: f64,
    /// Em, V (Table 1: +-10 V).
    pub carrier_amplitude: f64,
    /// 1/Tc, Hz.
    pub carrier_frequency: f64,
    /// Kp of eq. (1) (Fig. 6 caption: 1.54).
    pub kp: f64,
    /// Ki of eq. (1) (Fig. 6 caption: 0).
    pub ki: f64,
    /// tau_i of eq. (1), s (Fig. 6 caption: 0.25 s).
    pub tau_i: f64,
    /// Ks, V/m. Not in the paper: 10 V/cm, which maps the +-5 mm stroke onto +-5 V, inside
    /// the +-10 V range of the carrier.
    pub sensor_gain: f64,
    /// The position sensor's reading per metre of the piston's travel, over the declared
    /// Ks: the reading the PI controller (eq. 1) and a rig see is `sensor_scale x +
    /// sensor_offset` (`sensor.rs`). Not in the paper, whose sensor is ideal. Default 1: a
    /// gap sensor's gain depends on its target's material and is calibrated on the rig; a
    /// rig whose calibration is doubtful declares it uncertain.
    pub sensor_scale: f64,
    /// The sensor's reading with the piston at mid-stroke, m (a sensor zeroed by hand).
    /// Default 0: zeroed at the stroke's centre, the paper's origin.
    pub sensor_offset: f64,
    /// Initial pressure of chamber 1, Pa absolute. Not in the paper: (Ps + Patm)/2 for the
    /// default supply, the pressure both chambers settle at under a 50 % duty cycle.
    pub p1_initial: f64,
    /// Initial pressure of chamber 2, Pa absolute (as `p1_initial`).
    pub p2_initial: f64,
    // Optional effects (issue 4, `docs/formats.md` section 3). Each is off at its default, which
    // is exactly the paper's model; the physics is in the file named in each comment.
    /// Effect `internal_leakage`: conductance C_i of the leak across the piston seal,
    /// kg/(s Pa) (`leakage.rs`). Default 0: sealed piston.
    pub internal_leakage: f64,
    /// Effect `external_leakage`: conductance C_e of the leak of each chamber to the
    /// atmosphere, kg/(s Pa), the same for both chambers (`leakage.rs`). Default 0.
    pub external_leakage: f64,
    /// Effect `heat_transfer`: polytropic exponent n replacing k in eq. (7), between 1
    /// (isothermal) and k (adiabatic) (`heat_transfer.rs`). Default 0: the paper's k.
    pub polytropic_exponent: f64,
    /// Effect `tube_dynamics`: volume V_t of each valve-chamber line, m^3, taken out of V0
    /// (`tube.rs`). Default 0: the paper's lumped volume.
    pub tube_volume: f64,
    /// Effect `tube_dynamics`: time constant tau_t of each line against its resistance, s
    /// (`tube.rs`). Used only when `tube_volume > 0`; default 1 ms (a line of some 0.3 m).
    pub tube_time_constant: f64,
    /// Effect `valve_dynamics`: time constant tau_v of the spool travel, s (`spool.rs`).
    /// Default 0: the paper's instantaneous switch after the delay.
    pub valve_time_constant: f64,
    /// Effect `valve_dynamics`, opening/closing form: time constant of the spool's travel
    /// back to closed, s (`spool.rs`), where `valve_time_constant` is then the opening's:
    /// the solenoid pulls the spool open, the return spring against the chamber air
    /// closes it, and the two take different times. Default 0: the opening's.
    pub valve_closing_time_constant: f64,
    /// Effect `sensor_lag`: time constant tau_s of the gap sensor, s (`sensor.rs`).
    /// Default 0: the paper's ideal sensor.
    pub sensor_time_constant: f64,
    /// Effect `sensor_lag`, second-order form: time constant tau_f of a filter stage before
    /// the sensor's own lag (two real poles), s (`sensor.rs`). Used only with
    /// `sensor_time_constant > 0`. Default 0: first order.
    pub sensor_filter_time_constant: f64,
    /// Effect `constant_load`: undeclared constant force F_c added to the load F_l of
    /// eq. (9), N, positive pushes towards + (`load.rs`). Default 0.
    pub constant_load: f64,
    /// Effect `constant_load`, spring form: stiffness k_l of an undeclared pull back towards
    /// the stroke's centre (a hose or cable bending with the stroke), N/m (`load.rs`).
    /// Default 0.
    pub load_stiffness: f64,
    /// Effect `pressure_dependent_friction`: growth c_p of the Coulomb friction with the sum
    /// of the chambers' gauge pressures, N/Pa (`friction.rs`). Default 0: Fig. 4 as is.
    pub friction_pressure_coefficient: f64,
    /// Effect `heat_transfer`, wall form: heat conductance h A between each chamber's air
    /// and its walls (at Ts), W/K; gives each chamber a temperature state
    /// (`heat_transfer.rs`). Default 0: adiabatic, the paper. Not together with
    /// `polytropic_exponent`.
    pub wall_heat_conductance: f64,
    /// Effect `pressure_dependent_friction`: growth c_s of the stiction excess Fstic with
    /// the sum of the chambers' gauge pressures, N/Pa (`friction.rs`). Default 0: Fig. 4 as
    /// is. The friction rig of `docs/formats.md` section 4 puts most of the pressure dependence
    /// of an O-ring here (c_s = 8.1e-6 against c_p = 0.9e-6 N/Pa).
    pub stiction_pressure_coefficient: f64,
    /// Effect `pressure_dependent_friction`, power-law form: exponent m of each chamber's
    /// gauge pressure in the friction's growth, `c (g1^m + g2^m) P_ref^(1-m)` in place of
    /// `c (g1 + g2)` for both c_p and c_s (`friction.rs`). Default 1: the linear form.
    /// Assumption (the paper has no pressure-dependent friction): each side of a seal is
    /// loaded by its own chamber's gauge pressure, with a contact that stiffens or yields
    /// (m above or below 1); P_ref = 1 bar keeps c in N/Pa at 1 bar gauge. With m = 1 the
    /// sum of two chambers that fill as the other empties barely moves, and a friction
    /// that grows with each chamber otherwise (m < 1) shows only through m.
    pub friction_pressure_exponent: f64,
    /// Effect `external_leakage`, one-chamber form: conductance of chamber 1 alone to the
    /// atmosphere, kg/(s Pa), added to `external_leakage` there (`leakage.rs`): a worn
    /// fitting or a cracked port leaks out of one chamber, not both. Default 0.
    pub external_leakage_1: f64,
    /// The same for chamber 2. Default 0.
    pub external_leakage_2: f64,
    /// Effect `internal_leakage`, orifice form: effective area of a leak across the piston
    /// through a short passage (a scored seal, a cracked piston), which flows as eq. (8)
    /// does, m^2 (`leakage.rs`). Default 0.
    pub internal_leak_area: f64,
    /// Effect `external_leakage`, orifice form: effective area of the leak of each chamber
    /// to the atmosphere through eq. (8), m^2 (`leakage.rs`). Default 0.
    pub external_leak_area: f64,
    /// Effect `external_leakage`, one-chamber orifice form: effective area of a leak of
    /// chamber 1 alone to the atmosphere through eq. (8), m^2, added to
    /// `external_leak_area` there (a worn fitting on one port). Default 0.
    pub external_leak_area_1: f64,
    /// The same for chamber 2. Default 0.
    pub external_leak_area_2: f64,
    /// Effect `heat_transfer`, charging/discharging form: the exponent of the air let into
    /// a chamber (net inflow), between 1 and k (`heat_transfer.rs`). Default 0: the
    /// chamber's exponent (`polytropic_exponent`, or k).
    pub charging_exponent: f64,
    /// The same for the air let out (net outflow). Default 0.
    pub discharging_exponent: f64,
}

impl AxisParams {
    /// The x axis of Fig. 7 (2.15 kg, 14 Hz, Ae = 5.089e-4 cm^2).
    pub fn paper_x() -> Self {
        Self {
            orifice_area: 5.089e-4 * CM2,
            carrier_frequency: 14.0,
            viscous_friction: 0.075 * KGF / CM,
            ..Self::common(FrictionRow::X2150g)
        }
    }

    /// The y axis of Fig. 7 (1.7 kg, 16 Hz, Ae = 8.461e-4 cm^2).
    pub fn paper_y() -> Self {
        Self {
            orifice_area: 8.461e-4 * CM2,
            carrier_frequency: 16.0,
            viscous_friction: 0.085 * KGF / CM,
            ..Self::common(FrictionRow::Y)
        }
    }

    /// Mass and friction of one row of the Fig. 4 table.
    pub fn with_friction_row(self, row: FrictionRow) -> Self {
        let (mass, coulomb, stiction) = friction_row(row);
        Self {
            mass,
            coulomb_friction: coulomb,
            stiction_friction: stiction,
            ..self
        }
    }

    fn common(row: FrictionRow) -> Self {
        let (mass, coulomb, stiction) = friction_row(row);
        let mid_pressure = 0.5 * (SUPPLY_PRESSURE + ATMOSPHERIC_PRESSURE);
        Self {
            mass,
            piston_area: 1.131 * CM2,
            dead_volume: 1.806 * CM3,
            stroke: 0.010,
            orifice_area: 5.089e-4 * CM2,
            viscous_friction: 0.075 * KGF / CM,
            coulomb_friction: coulomb,
            stiction_friction: stiction,
            stribeck_rate: 3.5 / CM,
            stribeck_velocity: 0.54 * CM,
            valve_delay_on: 0.005,
            valve_delay_off: 0.010,
            carrier_amplitude: 10.0,
            carrier_frequency: 14.0,
            kp: 1.54,
            ki: 0.0,
            tau_i: 0.25,
            sensor_gain: 10.0 / CM,
            sensor_scale: 1.0,
            sensor_offset: 0.0,
            p1_initial: mid_pressure,
            p2_initial: mid_pressure,
            internal_leakage: 0.0,
            external_leakage: 0.0,
            polytropic_exponent: 0.0,
            tube_volume: 0.0,
            tube_time_constant: 1e-3,
            valve_time_constant: 0.0,
            valve_closing_time_constant: 0.0,
            sensor_time_constant: 0.0,
            sensor_filter_time_constant: 0.0,
            constant_load: 0.0,
            load_stiffness: 0.0,
            friction_pressure_coefficient: 0.0,
            wall_heat_conductance: 0.0,
            stiction_pressure_coefficient: 0.0,
            friction_pressure_exponent: 1.0,
            external_leakage_1: 0.0,
            external_leakage_2: 0.0,
            internal_leak_area: 0.0,
            external_leak_area: 0.0,
            external_leak_area_1: 0.0,
            external_leak_area_2: 0.0,
            charging_exponent: 0.0,
            discharging_exponent: 0.0,
        }
    }
}

/// (mass kg, Fcoul N, Fstic N) of a row of the Fig. 4 table.
fn friction_row(row: FrictionRow) -> (f64, f64, f64) {
    match row {
        FrictionRow::X2150g => (2.15, 0.37 * KGF, 0.27 * KGF),
        FrictionRow::X3150g => (3.15, 0.42 * KGF, 0.34 * KGF),
        FrictionRow::Y => (1.7, 0.79 * KGF, 0.42 * KGF),
    }
}

/// Ps of Table 1, 6 kgf/cm^2, taken as absolute (as the paper's simulation does).
pub const SUPPLY_PRESSURE: f64 = 6.0 * KGF_PER_CM2;
/// Patm of Table 1, 1 kgf/cm^2.
pub const ATMOSPHERIC_PRESSURE: f64 = 1.0 * KGF_PER_CM2;

/// Every parameter of the two-axis wrist.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WristParams {
    pub gas: Gas,
    /// Ps, Pa absolute.
    pub supply_pressure: f64,
    /// Patm, Pa absolute.
    pub atmospheric_pressure: f64,
    pub x: AxisParams,
    pub y: AxisParams,
    /// Effect `supply_dynamics`: volume V_s behind the regulator that both axes' valves draw
    /// from, m^3 (`supply.rs`). Default 0: the paper's ideal supply at Ps.
    pub supply_volume: f64,
    /// Effect `supply_dynamics`: effective orifice area A_r through which the regulator
    /// refills V_s from Ps, m^2 (`supply.rs`). Used only when `supply_volume > 0`; default
    /// 1e-6 m^2 (about 20 times the flow control valves' Ae).
    pub supply_orifice_area: f64,
    /// Effect `supply_dynamics`, pressure-regulator form: conductance G_r of a regulator
    /// whose delivery grows in proportion to the droop of V_s below its set point Ps (and
    /// relieves in proportion above it), kg/(s Pa) (`supply.rs`). It adds to the orifice's
    /// refill; the form sets `supply_orifice_area` to 0. Used only when `supply_volume > 0`;
    /// default 0. At most [`MAX_SUPPLY_REGULATOR_CONDUCTANCE`].
    pub supply_regulator_conductance: f64,
}

/// Shortest time constant an effect may have (sensor, spool), s. The paper's RK4 step of
/// 0.2 ms is stable on a lag of `tau` only for `h / tau` below 2.78, so a shorter `tau`
/// would make the explicit integrator blow up; lags that short are also invisible at the
/// rig's 3 ms sampling. With a step longer than 0.2 ms, keep every time constant above
/// half the step.
pub const MIN_EFFECT_TIME_CONSTANT: f64 = 1e-4;
/// Shortest line time constant, s: the line's fastest mode is `(1 + V_t / V_chamber) /
/// tau_t`, at most `2 / tau_t` under the volume bound below, so twice the shortest lag.
pub const MIN_TUBE_TIME_CONSTANT: f64 = 2.0 * MIN_EFFECT_TIME_CONSTANT;
/// Smallest finite supply volume, m^3 (10 cm^3, a couple of metres of 2.5 mm line): a
/// smaller one would refill faster than the 0.2 ms step can follow at the largest legal
/// regulator orifice.
pub const MIN_SUPPLY_VOLUME: f64 = 1e-5;
/// Largest regulator conductance, kg/(s Pa): with [`MIN_SUPPLY_VOLUME`] the supply then
/// recovers at a rate k R Ts G_r / V_s of about 1 200 /s, a quarter of what the 0.2 ms RK4
/// step can follow; a regulator delivering 1e-7 kg/s per Pa of droop holds the supply
/// within a few Pa of Ps at the valves' largest demand, i.e. it is the ideal supply.
pub const MAX_SUPPLY_REGULATOR_CONDUCTANCE: f64 = 1e-7;

impl Default for WristParams {
    /// The Fig. 7 configuration: Table 1 with x at 14 Hz, y at 16 Hz.
    fn default() -> Self {
        Self {
            gas: Gas::default(),
            supply_pressure: SUPPLY_PRESSURE,
            atmospheric_pressure: ATMOSPHERIC_PRESSURE,
            x: AxisParams::paper_x(),
            y: AxisParams::paper_y(),
            supply_volume: 0.0,
            supply_orifice_area: 1e-6,
            supply_regulator_conductance: 0.0,
        }
    }
}

impl WristParams {
    /// The parameters of axis `i` (0 = x, 1 = y).
    pub fn axis(&self, i: usize) -> &AxisParams {
        if i == 0 {
            &self.x
        } else {
            &self.y
        }
    }

    pub fn axis_mut(&mut self, i: usize) -> &mut AxisParams {
        if i == 0 {
            &mut self.x
        } else {
            &mut self.y
        }
    }

    /// Constraints between parameters that no single range can state. `Err` names the
    /// parameters (by their FMU names) and says why.
    pub fn check_consistency(&self) -> Result<(), Inconsistent> {
        if self.supply_pressure <= self.atmospheric_pressure {
            return Err(Inconsistent::SupplyBelowAtmosphere {
                supply: self.supply_pressure,
                atmosphere: self.atmospheric_pressure,
            });
        }
        for (prefix, a) in [("x", &self.x), ("y", &self.y)] {
            let swept = 0.5 * a.stroke * a.piston_area;
            if a.dead_volume <= swept {
                return Err(Inconsistent::DeadVolumeTooSmall {
                    axis: prefix,
                    dead_volume: a.dead_volume,
                    swept,
                });
            }
            a.check_effects(prefix, self.gas.heat_capacity_ratio)?;
            a.check_tube_filling(
                prefix,
                &self.gas,
                self.supply_pressure,
                self.atmospheric_pressure,
            )?;
        }
        if self.supply_volume != 0.0 && self.supply_volume < MIN_SUPPLY_VOLUME {
            return Err(Inconsistent::SupplyVolumeTooSmall(self.supply_volume));
        }
        Ok(())
    }
}

/// A constraint between parameters that no single range can state, broken; its message
/// names the parameters by their FMU names (`axis` is `x` or `y`) and says why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Inconsistent {
    #[error("supply_pressure ({supply} Pa) must exceed atmospheric_pressure ({atmosphere} Pa): no air would flow into the chambers")]
    SupplyBelowAtmosphere { supply: f64, atmosphere: f64 },
    #[error("{axis}.dead_volume ({dead_volume} m3) must exceed {axis}.piston_area * {axis}.stroke / 2 ({swept} m3): a chamber would vanish at the end stop (eq. 7: V0 - A x > 0)")]
    DeadVolumeTooSmall {
        axis: &'static str,
        dead_volume: f64,
        swept: f64,
    },
    #[error("supply_volume ({0} m3) must be 0 (ideal supply) or at least {MIN_SUPPLY_VOLUME} m3")]
    SupplyVolumeTooSmall(f64),
    #[error("{axis}.tube_volume ({volume} m3) must be 0 (lumped, the paper) or at least {smallest:.3e} m3: a smaller line fills through {axis}.orifice_area in less than {MIN_EFFECT_TIME_CONSTANT} s")]
    LineFillsTooFast {
        axis: &'static str,
        volume: f64,
        smallest: f64,
    },
    #[error("{axis}.{name} ({value}) must be 0 (adiabatic, the paper) or between 1 (isothermal) and heat_capacity_ratio ({heat_capacity_ratio})")]
    ExponentOutsideRange {
        axis: &'static str,
        name: &'static str,
        value: f64,
        heat_capacity_ratio: f64,
    },
    #[error(
        "{axis}.wall_heat_conductance and {axis}.{other} are two forms of heat_transfer: give one"
    )]
    TwoHeatForms {
        axis: &'static str,
        other: &'static str,
    },
    #[error("{axis}.{name} ({value} s) must be 0 (off) or at least {MIN_EFFECT_TIME_CONSTANT} s")]
    TimeConstantTooShort {
        axis: &'static str,
        name: &'static str,
        value: f64,
    },
    #[error("{axis}.sensor_filter_time_constant needs {axis}.sensor_time_constant (the sensor's own lag): the sensor is ideal while that is 0")]
    SensorFilterWithoutLag { axis: &'static str },
    #[error("{axis}.valve_closing_time_constant needs {axis}.valve_time_constant (the opening's): the spool's travel is off while that is 0")]
    ClosingWithoutOpening { axis: &'static str },
    #[error("{axis}.tube_volume ({volume} m3) must be at most half the smallest chamber volume {axis}.dead_volume - {axis}.piston_area * {axis}.stroke / 2 ({chamber} m3): the line is part of V0")]
    LineTooLarge {
        axis: &'static str,
        volume: f64,
        chamber: f64,
    },
    #[error("{axis}.tube_time_constant ({value} s) must be at least {MIN_TUBE_TIME_CONSTANT} s when {axis}.tube_volume > 0")]
    LineTimeConstantTooShort { axis: &'static str, value: f64 },
}

impl AxisParams {
    /// Effect `tube_dynamics`: the line must not fill through its valve faster than
    /// [`MIN_EFFECT_TIME_CONSTANT`]. Its filling time V_t Ps / (k R Ts m_max) (eq. 7 for a
    /// rigid volume, with m_max the choked flow of eq. 8 from Ps) falls with V_t: a line of
    /// a fraction of a mm^3 is a mode far faster than any solver step, which stalled the
    /// event solver (1e-12 m^3) or overflowed (1e-300 m^3) in the parameter sweep of the
    /// robustness tests, while it changes nothing measurable (the paper lumps it into V0).
    /// At Table 1 the bound is about 1.4 mm^3.
    fn check_tube_filling(
        &self,
        prefix: &'static str,
        gas: &Gas,
        ps: f64,
        patm: f64,
    ) -> Result<(), Inconsistent> {
        if self.tube_volume == 0.0 {
            return Ok(());
        }
        let choked = super::orifice::OrificeLaw::new(gas).mass_flow(self.orifice_area, ps, patm);
        let k_r_ts = gas.heat_capacity_ratio * gas.gas_constant * gas.supply_temperature;
        let smallest = MIN_EFFECT_TIME_CONSTANT * k_r_ts * choked / ps;
        if self.tube_volume < smallest {
            return Err(Inconsistent::LineFillsTooFast {
                axis: prefix,
                volume: self.tube_volume,
                smallest,
            });
        }
        Ok(())
    }

    /// The constraints of the optional effects that a range cannot state ("0 = off, else at
    /// least ..."). `Err` names the parameter.
    fn check_effects(&self, prefix: &'static str, k: f64) -> Result<(), Inconsistent> {
        let n = self.polytropic_exponent;
        for (name, n) in [
            ("polytropic_exponent", n),
            ("charging_exponent", self.charging_exponent),
            ("discharging_exponent", self.discharging_exponent),
        ] {
            if n != 0.0 && !(1.0..=k).contains(&n) {
                return Err(Inconsistent::ExponentOutsideRange {
                    axis: prefix,
                    name,
                    value: n,
                    heat_capacity_ratio: k,
                });
            }
        }
        let directional = self.charging_exponent != 0.0 || self.discharging_exponent != 0.0;
        if self.wall_heat_conductance > 0.0 && (n != 0.0 || directional) {
            return Err(Inconsistent::TwoHeatForms {
                axis: prefix,
                other: if n != 0.0 {
                    "polytropic_exponent"
                } else {
                    "charging_exponent"
                },
            });
        }
        for (name, tau) in [
            ("valve_time_constant", self.valve_time_constant),
            (
                "valve_closing_time_constant",
                self.valve_closing_time_constant,
            ),
            ("sensor_time_constant", self.sensor_time_constant),
            (
                "sensor_filter_time_constant",
                self.sensor_filter_time_constant,
            ),
        ] {
            if tau != 0.0 && tau < MIN_EFFECT_TIME_CONSTANT {
                return Err(Inconsistent::TimeConstantTooShort {
                    axis: prefix,
                    name,
                    value: tau,
                });
            }
        }
        if self.sensor_filter_time_constant != 0.0 && self.sensor_time_constant == 0.0 {
            return Err(Inconsistent::SensorFilterWithoutLag { axis: prefix });
        }
        if self.valve_closing_time_constant != 0.0 && self.valve_time_constant == 0.0 {
            return Err(Inconsistent::ClosingWithoutOpening { axis: prefix });
        }
        if self.tube_volume > 0.0 {
            let chamber = self.dead_volume - 0.5 * self.stroke * self.piston_area;
            if self.tube_volume > 0.5 * chamber {
                return Err(Inconsistent::LineTooLarge {
                    axis: prefix,
                    volume: self.tube_volume,
                    chamber,
                });
            }
            if self.tube_time_constant < MIN_TUBE_TIME_CONSTANT {
                return Err(Inconsistent::LineTimeConstantTooShort {
                    axis: prefix,
                    value: self.tube_time_constant,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The messages name the parameters and the limits by value, as users read them in
    /// the FMU's log and the rig TOML's errors.
    #[test]
    fn an_inconsistency_names_its_parameters_and_limits() {
        let p = WristParams {
            supply_volume: 1e-6,
            ..Default::default()
        };
        assert_eq!(
            p.check_consistency().unwrap_err().to_string(),
            "supply_volume (0.000001 m3) must be 0 (ideal supply) or at least 0.00001 m3"
        );
        let mut p = WristParams::default();
        p.y.sensor_time_constant = 1e-5;
        assert_eq!(
            p.check_consistency().unwrap_err().to_string(),
            "y.sensor_time_constant (0.00001 s) must be 0 (off) or at least 0.0001 s"
        );
        let mut p = WristParams::default();
        p.x.tube_volume = 1e-12;
        let message = p.check_consistency().unwrap_err().to_string();
        assert!(
            message.starts_with(
                "x.tube_volume (0.000000000001 m3) must be 0 (lumped, the paper) or at least 1."
            ) && message.ends_with(
                "e-9 m3: a smaller line fills through x.orifice_area in less than 0.0001 s"
            ),
            "{message}"
        );
        assert!(WristParams::default().check_consistency().is_ok());
    }
}
