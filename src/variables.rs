//! The one table of every variable of the wrist: parameters, inputs and outputs, with name,
//! value reference, causality, variability, unit, range and description.
//!
//! Both FMI layers get and set through this table, the model-description generator writes
//! it, the rig-settings TOML is keyed by it and the output CSV takes its columns from it.
//! Nothing else lists variables. Value references are the position in the table: append new
//! variables at the end of their group, never reorder.

use std::sync::OnceLock;

use crate::model::params::AxisParams;
use crate::model::{AxisInput, Inputs};
use crate::simulation::{AxisOutputs, Configuration, Outputs};
use crate::solver::SolverKind;

/// FMI causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

/// FMI variability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Parameters: settable before initialization only.
    Fixed,
    /// Inputs and outputs that change continuously.
    Continuous,
    /// Outputs that change at events only (valve states).
    Discrete,
}

/// FMI type of a variable's value. Integer variables are held as `f64` with an integral
/// value in the configuration accessors.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueKind {
    Real,
    Integer,
}

/// Where a variable's value lives. Per-axis variables carry the axis index (0 = x, 1 = y)
/// and a field accessor of the axis; wrist-wide ones an accessor of the configuration.
#[derive(Clone, Copy)]
pub enum Access {
    Parameter {
        get: fn(&Configuration) -> f64,
        set: fn(&mut Configuration, f64),
    },
    AxisParameter {
        axis: usize,
        get: fn(&AxisParams) -> f64,
        set: fn(&mut AxisParams, f64),
    },
    Input {
        axis: usize,
        get: fn(&AxisInput) -> f64,
        set: fn(&mut AxisInput, f64),
    },
    Output {
        axis: usize,
        get: fn(&AxisOutputs) -> f64,
    },
}

/// One variable of the table.
#[derive(Clone)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub variability: Variability,
    pub kind: ValueKind,
    /// Unit symbol as in the model description's `UnitDefinitions` (`"1"` for none).
    pub unit: &'static str,
    pub description: &'static str,
    /// Declared range, inclusive; infinite when unbounded.
    pub min: f64,
    pub max: f64,
    pub access: Access,
}

impl Variable {
    pub fn causality(&self) -> Causality {
        match self.access {
            Access::Parameter { .. } | Access::AxisParameter { .. } => Causality::Parameter,
            Access::Input { .. } => Causality::Input,
            Access::Output { .. } => Causality::Output,
        }
    }

    /// Start value: the default configuration's value for parameters, zero for inputs,
    /// none for outputs (they are computed).
    pub fn start(&self) -> Option<f64> {
        match self.access {
            Access::Output { .. } => None,
            Access::Input { .. } => self.input(&Inputs::default()),
            _ => self.parameter(&Configuration::default()),
        }
    }

    /// The value of a parameter in `c`; `None` for inputs and outputs.
    pub fn parameter(&self, c: &Configuration) -> Option<f64> {
        match self.access {
            Access::Parameter { get, .. } => Some(get(c)),
            Access::AxisParameter { axis, get, .. } => Some(get(c.params.axis(axis))),
            _ => None,
        }
    }

    /// Sets a parameter in `c` (unchecked: see [`Variable::check`]); `false` when this is no
    /// parameter.
    pub fn set_parameter(&self, c: &mut Configuration, value: f64) -> bool {
        match self.access {
            Access::Parameter { set, .. } => set(c, value),
            Access::AxisParameter { axis, set, .. } => set(c.params.axis_mut(axis), value),
            _ => return false,
        }
        true
    }

    /// The value of an input in `inputs`; `None` for other variables.
    pub fn input(&self, inputs: &Inputs) -> Option<f64> {
        match self.access {
            Access::Input { axis, get, .. } => Some(get(&inputs.axes[axis])),
            _ => None,
        }
    }

    /// Sets an input; `false` when this is no input.
    pub fn set_input(&self, inputs: &mut Inputs, value: f64) -> bool {
        match self.access {
            Access::Input { axis, set, .. } => set(&mut inputs.axes[axis], value),
            _ => return false,
        }
        true
    }

    /// The value of an output in `outputs`; `None` for other variables.
    pub fn output(&self, outputs: &Outputs) -> Option<f64> {
        match self.access {
            Access::Output { axis, get } => Some(get(&outputs.axes[axis])),
            _ => None,
        }
    }

    /// Whether `value` is within the declared range (NaN never is).
    pub fn in_range(&self, value: f64) -> bool {
        value >= self.min && value <= self.max
    }

    /// `Err` with a message naming the variable when `value` is NaN or out of range.
    pub fn check(&self, value: f64) -> Result<(), String> {
        if self.kind == ValueKind::Integer && value.fract() != 0.0 {
            return Err(format!("{} = {value} must be an integer", self.name));
        }
        if self.in_range(value) {
            Ok(())
        } else {
            Err(format!(
                "{} = {value} is outside its range [{}, {}] {}",
                self.name, self.min, self.max, self.unit
            ))
        }
    }
}

const INF: f64 = f64::INFINITY;

/// A per-axis parameter: field accessors on `AxisParams`, made into one variable per axis.
struct AxisParameter {
    name: &'static str,
    unit: &'static str,
    description: &'static str,
    min: f64,
    max: f64,
    get: fn(&AxisParams) -> f64,
    set: fn(&mut AxisParams, f64),
}

macro_rules! axis_parameter {
    ($field:ident, $unit:expr, $min:expr, $max:expr, $description:expr) => {
        AxisParameter {
            name: stringify!($field),
            unit: $unit,
            description: $description,
            min: $min,
            max: $max,
            get: |p| p.$field,
            set: |p, v| p.$field = v,
        }
    };
}

/// Per-axis parameters, in value-reference order (append only).
fn axis_parameters() -> Vec<AxisParameter> {
    vec![
        axis_parameter!(mass, "kg", 1e-3, 1e3, "moving mass M (eq. 9, Fig. 4)"),
        axis_parameter!(
            orifice_area,
            "m2",
            0.0,
            1e-4,
            "effective orifice area Ae of the flow control valve, supply and exhaust paths (eq. 8)"
        ),
        axis_parameter!(
            carrier_frequency,
            "Hz",
            1e-3,
            1e3,
            "PWM carrier frequency 1/Tc (eq. 2)"
        ),
        axis_parameter!(kp, "1", 0.0, 1e3, "proportional gain Kp (eq. 1)"),
        axis_parameter!(ki, "1", 0.0, 1e3, "integral gain Ki (eq. 1)"),
        axis_parameter!(
            tau_i,
            "s",
            1e-6,
            1e6,
            "integral time constant tau_i (eq. 1)"
        ),
        axis_parameter!(
            sensor_gain,
            "V/m",
            1e-3,
            1e7,
            "gap sensor gain Ks (eq. 1; not in the paper, 10 V/cm assumed)"
        ),
        axis_parameter!(
            piston_area,
            "m2",
            1e-7,
            1e-1,
            "piston area A (eqs. 7, 9; Table 1)"
        ),
        axis_parameter!(
            dead_volume,
            "m3",
            1e-9,
            1e-1,
            "chamber volume at mid-stroke V0, line included (eq. 7; Table 1)"
        ),
        axis_parameter!(
            stroke,
            "m",
            1e-4,
            1.0,
            "stroke; end stops at +-stroke/2 (ADV-12-10: 10 mm)"
        ),
        axis_parameter!(
            viscous_friction,
            "N.s/m",
            0.0,
            1e6,
            "viscous friction coefficient B (eq. 9; Table 1)"
        ),
        axis_parameter!(
            coulomb_friction,
            "N",
            0.0,
            1e4,
            "Coulomb friction Fcoul (Fig. 4)"
        ),
        axis_parameter!(
            stiction_friction,
            "N",
            0.0,
            1e4,
            "stiction Fstic above Coulomb (Fig. 4)"
        ),
        axis_parameter!(
            stribeck_rate,
            "s/m",
            0.0,
            1e6,
            "decay rate fs of the stiction (Fig. 4)"
        ),
        axis_parameter!(
            stribeck_velocity,
            "m/s",
            0.0,
            10.0,
            "plateau velocity fv of the breakaway force (Fig. 4)"
        ),
        axis_parameter!(
            valve_delay_on,
            "s",
            0.0,
            1.0,
            "solenoid valve opening delay tau_on (Table 1)"
        ),
        axis_parameter!(
            valve_delay_off,
            "s",
            0.0,
            1.0,
            "solenoid valve closing delay tau_off (Table 1)"
        ),
        axis_parameter!(
            carrier_amplitude,
            "V",
            1e-6,
            1e3,
            "carrier amplitude Em (eq. 2; Table 1)"
        ),
        axis_parameter!(
            p1_initial,
            "Pa",
            1.0,
            1e8,
            "initial absolute pressure of chamber 1"
        ),
        axis_parameter!(
            p2_initial,
            "Pa",
            1.0,
            1e8,
            "initial absolute pressure of chamber 2"
        ),
    ]
}

/// Wrist-wide parameters: (name, unit, min, max, description, get, set).
type GlobalParameter = (
    &'static str,
    &'static str,
    f64,
    f64,
    &'static str,
    fn(&Configuration) -> f64,
    fn(&mut Configuration, f64),
);

fn global_parameters() -> Vec<GlobalParameter> {
    vec![
        (
            "supply_pressure",
            "Pa",
            1.0,
            1e8,
            "supply pressure Ps, absolute (Table 1)",
            |c| c.params.supply_pressure,
            |c, v| c.params.supply_pressure = v,
        ),
        (
            "atmospheric_pressure",
            "Pa",
            1.0,
            1e8,
            "atmospheric pressure Patm, absolute (Table 1)",
            |c| c.params.atmospheric_pressure,
            |c, v| c.params.atmospheric_pressure = v,
        ),
        (
            "supply_temperature",
            "K",
            1.0,
            1e4,
            "stagnation temperature Ts of the air (section 3)",
            |c| c.params.gas.supply_temperature,
            |c, v| c.params.gas.supply_temperature = v,
        ),
        (
            "heat_capacity_ratio",
            "1",
            1.0001,
            2.0,
            "specific heat ratio k of the air (section 3)",
            |c| c.params.gas.heat_capacity_ratio,
            |c, v| c.params.gas.heat_capacity_ratio = v,
        ),
        (
            "gas_constant",
            "J/(kg.K)",
            1.0,
            1e5,
            "gas constant R of the air",
            |c| c.params.gas.gas_constant,
            |c, v| c.params.gas.gas_constant = v,
        ),
        (
            "step_size",
            "s",
            1e-7,
            1e-1,
            "step of the paper's fixed-step RK4 (section 3: 0.2 ms)",
            |c| c.solver.step_size,
            |c, v| c.solver.step_size = v,
        ),
        (
            "solver",
            "1",
            0.0,
            1.0,
            "integrator: 0 = event-accurate Dormand-Prince 5(4) (default), 1 = the paper's fixed-step RK4",
            |c| c.solver.kind.code(),
            |c, v| c.solver.kind = SolverKind::from_code(v),
        ),
        (
            "tolerance",
            "1",
            1e-14,
            1e-1,
            "relative tolerance of the event-accurate solver (default 1e-4)",
            |c| c.solver.tolerance,
            |c, v| c.solver.tolerance = v,
        ),
    ]
}

/// Parameters whose FMI type is Integer (held as `f64` with an integral value).
const INTEGER_PARAMETERS: [&str; 1] = ["solver"];

/// A per-axis output: (name, unit, description, variability, accessor).
type AxisSignal = (
    &'static str,
    &'static str,
    &'static str,
    Variability,
    fn(&AxisOutputs) -> f64,
);

fn axis_outputs() -> Vec<AxisSignal> {
    use Variability::{Continuous, Discrete};
    vec![
        (
            "position",
            "m",
            "piston position x from mid-stroke",
            Continuous,
            |o| o.position,
        ),
        (
            "p1",
            "Pa",
            "absolute pressure of chamber 1",
            Continuous,
            |o| o.p1,
        ),
        (
            "p2",
            "Pa",
            "absolute pressure of chamber 2",
            Continuous,
            |o| o.p2,
        ),
        ("velocity", "m/s", "piston velocity", Continuous, |o| {
            o.velocity
        }),
        (
            "control",
            "V",
            "control input u of the PI controller (eq. 1)",
            Continuous,
            |o| o.control,
        ),
        (
            "valve1",
            "1",
            "valve 1 spool: 1 open to supply, 0 open to atmosphere",
            Discrete,
            |o| o.valve1,
        ),
        (
            "valve2",
            "1",
            "valve 2 spool: 1 open to supply, 0 open to atmosphere",
            Discrete,
            |o| o.valve2,
        ),
        (
            "friction",
            "N",
            "friction force Fr on the piston (Fig. 4)",
            Continuous,
            |o| o.friction,
        ),
    ]
}

/// Axis prefixes, in the order of `Inputs::axes` and `Outputs::axes`.
pub const AXIS_NAMES: [&str; 2] = ["x", "y"];

fn build() -> Vec<Variable> {
    let mut table: Vec<Variable> = Vec::new();
    let mut push = |name: String, variability, unit, description, (min, max), access| {
        let value_reference = table.len() as u32;
        let kind = if INTEGER_PARAMETERS.contains(&name.as_str()) {
            ValueKind::Integer
        } else {
            ValueKind::Real
        };
        table.push(Variable {
            name,
            value_reference,
            variability,
            kind,
            unit,
            description,
            min,
            max,
            access,
        });
    };
    // Inputs (docs/fmu.md: x.ref, x.load, y.ref, y.load).
    for (axis, prefix) in AXIS_NAMES.iter().enumerate() {
        push(
            format!("{prefix}.ref"),
            Variability::Continuous,
            "m",
            "reference position x_d (eq. 1)",
            (-1.0, 1.0),
            Access::Input {
                axis,
                get: |i| i.reference,
                set: |i, v| i.reference = v,
            },
        );
        push(
            format!("{prefix}.load"),
            Variability::Continuous,
            "N",
            "external load F_l (eq. 9), positive pushes towards +",
            (-1e5, 1e5),
            Access::Input {
                axis,
                get: |i| i.load,
                set: |i, v| i.load = v,
            },
        );
    }
    for (axis, prefix) in AXIS_NAMES.iter().enumerate() {
        for (name, unit, description, variability, get) in axis_outputs() {
            push(
                format!("{prefix}.{name}"),
                variability,
                unit,
                description,
                (-INF, INF),
                Access::Output { axis, get },
            );
        }
    }
    push_global_group(&mut push, global_parameters);
    push_axis_group(&mut push, axis_parameters);
    append_effects(&mut push);
    // Per-axis groups added later, each after every earlier variable (both axes of one
    // group before the next) so that no value reference moves.
    let later: [fn() -> Vec<AxisParameter>; 5] = [
        later_axis_parameters,
        leak_axis_parameters,
        heat_axis_parameters,
        load_axis_parameters,
        friction_axis_parameters,
    ];
    for group in later {
        push_axis_group(&mut push, group);
    }
    push_global_group(&mut push, regulator_global_parameters);
    table
}

/// Wrist-wide parameters of the pressure-regulator form of the supply, appended after every
/// earlier variable so that no value reference moves.
fn regulator_global_parameters() -> Vec<GlobalParameter> {
    vec![(
        "supply_regulator_conductance",
        "kg/(s.Pa)",
        0.0,
        crate::model::params::MAX_SUPPLY_REGULATOR_CONDUCTANCE,
        "effect supply_dynamics, pressure-regulator form: delivery per Pa of the supply volume's droop below Ps (0: none; with supply_orifice_area 0)",
        |c| c.params.supply_regulator_conductance,
        |c, v| c.params.supply_regulator_conductance = v,
    )]
}

/// Per-axis parameters added after the effects, appended after every earlier variable so
/// that no value reference moves.
fn later_axis_parameters() -> Vec<AxisParameter> {
    vec![axis_parameter!(
        stiction_pressure_coefficient,
        "N/Pa",
        0.0,
        1e-4,
        "effect pressure_dependent_friction: stiction excess growth per Pa of chamber gauge pressure (sum of both chambers)"
    )]
}

/// Per-axis parameters of the spring form of the undeclared load, appended after every
/// earlier variable so that no value reference moves.
fn load_axis_parameters() -> Vec<AxisParameter> {
    vec![axis_parameter!(
        load_stiffness,
        "N/m",
        -1e5,
        1e5,
        "effect constant_load, spring form: stiffness of an undeclared pull towards the stroke's centre (0: none)"
    )]
}

/// Per-axis parameters of the power-law form of pressure-dependent friction, appended after
/// every earlier variable so that no value reference moves.
fn friction_axis_parameters() -> Vec<AxisParameter> {
    vec![axis_parameter!(
        friction_pressure_exponent,
        "1",
        0.2,
        3.0,
        "effect pressure_dependent_friction, power-law form: exponent m of each chamber's gauge pressure, c (g1^m + g2^m) (1 bar)^(1-m) (1: linear in the gauge sum)"
    )]
}

/// Per-axis parameters of the one-chamber leak form, appended after every earlier variable
/// so that no value reference moves.
fn leak_axis_parameters() -> Vec<AxisParameter> {
    vec![
    axis_parameter!(
        external_leakage_1,
        "kg/(s.Pa)",
        0.0,
        1e-8,
        "effect external_leakage, one-chamber form: laminar conductance of chamber 1 alone to the atmosphere (0: sealed)"
    ),
    axis_parameter!(
        external_leakage_2,
        "kg/(s.Pa)",
        0.0,
        1e-8,
        "effect external_leakage, one-chamber form: laminar conductance of chamber 2 alone to the atmosphere (0: sealed)"
    )]
}

/// Per-axis parameters of the charging/discharging form of heat transfer, appended after
/// every earlier variable so that no value reference moves.
fn heat_axis_parameters() -> Vec<AxisParameter> {
    vec![
    axis_parameter!(
        charging_exponent,
        "1",
        0.0,
        2.0,
        "effect heat_transfer, charging/discharging form: exponent of the air let in, 1 to k (0: polytropic_exponent or k)"
    ),
    axis_parameter!(
        discharging_exponent,
        "1",
        0.0,
        2.0,
        "effect heat_transfer, charging/discharging form: exponent of the air let out, 1 to k (0: polytropic_exponent or k)"
    )]
}

/// Per-axis parameters of the optional effects (issue 4, `docs/formats.md` section 3), appended
/// after every earlier variable so that no value reference moves. Each is off at its
/// default; `WristParams::check_consistency` states the "0 = off, else at least ..." rules
/// a range cannot.
fn effect_axis_parameters() -> Vec<AxisParameter> {
    vec![
        axis_parameter!(
            internal_leakage,
            "kg/(s.Pa)",
            0.0,
            1e-8,
            "effect internal_leakage: laminar conductance of the piston seal, chamber 1 to 2 (0: sealed)"
        ),
        axis_parameter!(
            external_leakage,
            "kg/(s.Pa)",
            0.0,
            1e-8,
            "effect external_leakage: laminar conductance of each chamber to the atmosphere (0: sealed)"
        ),
        axis_parameter!(
            polytropic_exponent,
            "1",
            0.0,
            2.0,
            "effect heat_transfer: polytropic exponent n in eq. 7, 1 (isothermal) to k (0: adiabatic k, the paper)"
        ),
        axis_parameter!(
            tube_volume,
            "m3",
            0.0,
            1e-3,
            "effect tube_dynamics: volume of each valve-chamber line, taken out of V0 (0: lumped, the paper)"
        ),
        axis_parameter!(
            tube_time_constant,
            "s",
            0.0,
            1.0,
            "effect tube_dynamics: time constant of each line against its resistance (used when tube_volume > 0)"
        ),
        axis_parameter!(
            valve_time_constant,
            "s",
            0.0,
            1.0,
            "effect valve_dynamics: first-order spool travel time constant after the delay (0: instantaneous)"
        ),
        axis_parameter!(
            sensor_time_constant,
            "s",
            0.0,
            1.0,
            "effect sensor_lag: first-order time constant of the gap sensor (0: ideal sensor)"
        ),
        axis_parameter!(
            constant_load,
            "N",
            -1e3,
            1e3,
            "effect constant_load: undeclared steady force added to the load, positive pushes towards +"
        ),
        axis_parameter!(
            friction_pressure_coefficient,
            "N/Pa",
            0.0,
            1e-4,
            "effect pressure_dependent_friction: Coulomb friction growth per Pa of chamber gauge pressure (sum of both chambers)"
        ),
        axis_parameter!(
            wall_heat_conductance,
            "W/K",
            0.0,
            1.0,
            "effect heat_transfer, wall form: heat conductance hA of each chamber's air to its walls (0: adiabatic)"
        ),
    ]
}

/// Wrist-wide parameters of the optional effects, appended like `effect_axis_parameters`.
fn effect_global_parameters() -> Vec<GlobalParameter> {
    vec![
        (
            "supply_volume",
            "m3",
            0.0,
            1.0,
            "effect supply_dynamics: volume behind the regulator shared by all valves (0: ideal supply)",
            |c| c.params.supply_volume,
            |c, v| c.params.supply_volume = v,
        ),
        (
            "supply_orifice_area",
            "m2",
            0.0,
            1e-6,
            "effect supply_dynamics: effective orifice area of the regulator refilling the supply volume",
            |c| c.params.supply_orifice_area,
            |c, v| c.params.supply_orifice_area = v,
        ),
    ]
}

/// Per-axis outputs of the optional effects, appended like `effect_axis_parameters`.
fn effect_axis_outputs() -> Vec<AxisSignal> {
    vec![
        (
            "sensor_position",
            "m",
            "gap sensor reading: the position, lagging under sensor_lag (what a rig records)",
            Variability::Continuous,
            |o| o.sensor_position,
        ),
        (
            "p_supply",
            "Pa",
            "absolute pressure at the valves' supply ports: supply_pressure, or the supply volume's under supply_dynamics",
            Variability::Continuous,
            |o| o.p_supply,
        ),
    ]
}

/// Appends the variables of the optional effects: outputs, wrist-wide parameters, per-axis
/// parameters.
/// Pushes the parameters of `group` for each axis in turn (`x.` then `y.`).
fn push_axis_group(
    push: &mut impl FnMut(String, Variability, &'static str, &'static str, (f64, f64), Access),
    group: fn() -> Vec<AxisParameter>,
) {
    for (axis, prefix) in AXIS_NAMES.iter().enumerate() {
        for p in group() {
            push(
                format!("{prefix}.{}", p.name),
                Variability::Fixed,
                p.unit,
                p.description,
                (p.min, p.max),
                Access::AxisParameter {
                    axis,
                    get: p.get,
                    set: p.set,
                },
            );
        }
    }
}

fn push_global_group(
    push: &mut impl FnMut(String, Variability, &'static str, &'static str, (f64, f64), Access),
    group: fn() -> Vec<GlobalParameter>,
) {
    for (name, unit, min, max, description, get, set) in group() {
        push(
            name.to_string(),
            Variability::Fixed,
            unit,
            description,
            (min, max),
            Access::Parameter { get, set },
        );
    }
}

fn append_effects(
    push: &mut impl FnMut(String, Variability, &'static str, &'static str, (f64, f64), Access),
) {
    for (axis, prefix) in AXIS_NAMES.iter().enumerate() {
        for (name, unit, description, variability, get) in effect_axis_outputs() {
            let access = Access::Output { axis, get };
            push(
                format!("{prefix}.{name}"),
                variability,
                unit,
                description,
                (-INF, INF),
                access,
            );
        }
    }
    push_global_group(push, effect_global_parameters);
    for (axis, prefix) in AXIS_NAMES.iter().enumerate() {
        for p in effect_axis_parameters() {
            let access = Access::AxisParameter {
                axis,
                get: p.get,
                set: p.set,
            };
            let name = format!("{prefix}.{}", p.name);
            push(
                name,
                Variability::Fixed,
                p.unit,
                p.description,
                (p.min, p.max),
                access,
            );
        }
    }
}

/// The table, built once.
pub fn table() -> &'static [Variable] {
    static TABLE: OnceLock<Vec<Variable>> = OnceLock::new();
    TABLE.get_or_init(build)
}

/// The variable with this value reference.
pub fn by_value_reference(vr: u32) -> Option<&'static Variable> {
    table().get(vr as usize)
}

/// The variable with this name.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    table().iter().find(|v| v.name == name)
}

/// The name of the variable (among those `keep` accepts) nearest to `name`, when it is near
/// enough to be a typo: at most 2 edits, and fewer than a third of the name's length for
/// short names. For "did you mean" hints.
pub fn closest_name(name: &str, keep: impl Fn(&Variable) -> bool) -> Option<&'static str> {
    let limit = (name.chars().count() / 3).clamp(1, 2);
    table()
        .iter()
        .filter(|v| keep(v))
        .map(|v| {
            let distance = strsim::levenshtein(&name.to_lowercase(), &v.name.to_lowercase());
            (distance, v.name.as_str())
        })
        .filter(|&(distance, _)| distance <= limit)
        .min_by_key(|&(distance, _)| distance)
        .map(|(_, n)| n)
}

/// The variables of one causality, in table order.
pub fn of_causality(causality: Causality) -> impl Iterator<Item = &'static Variable> {
    table().iter().filter(move |v| v.causality() == causality)
}
