//! The one table of every variable of the wrist: parameters, inputs and outputs, with name,
//! value reference, causality, variability, unit, range and description.
//!
//! Long file: the table is one list by design (nothing else lists variables), a row a line.
//!
//! Both FMI layers get and set through this table, the model-description generator writes
//! it, the rig-settings TOML is keyed by it and the output CSV takes its columns from it.
//! Nothing else lists variables. The table is [`ROWS`], one row per variable or per pair of
//! axis variables (`x.` and `y.`), grouped by what they belong to; each row states its value
//! references. A new variable takes the next free value reference, and none is ever
//! renumbered or reused, so that a master's saved references stay valid; the table is
//! checked to hold every reference from 0 up, once (`build`).

use std::sync::OnceLock;

use crate::model::axis::{self, AXIS_INDICATORS, AXIS_STATES};
use crate::model::params::AxisParams;
use crate::model::wrist;
use crate::model::{AxisInput, Inputs, WristParams};
use crate::simulation::{AxisOutputs, Configuration, Outputs};
use crate::solver::{SolverKind, SolverSettings};

/// FMI causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    /// The model-exchange interface: continuous states, their derivatives and the event
    /// indicators (computed, never set by value).
    Local,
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
/// and a field accessor of the axis; wrist-wide ones an accessor of the model's parameters
/// or of the solver's settings.
#[derive(Clone, Copy)]
pub enum Access {
    Parameter {
        get: fn(&WristParams) -> f64,
        set: fn(&mut WristParams, f64),
    },
    /// A setting of the integrator: a parameter of the FMU, but not of the model.
    Solver {
        get: fn(&SolverSettings) -> f64,
        set: fn(&mut SolverSettings, f64),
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
    /// Component `index` of the wrist's continuous state vector (`model::wrist`).
    State { index: usize },
    /// The time derivative of state component `index`.
    Derivative { index: usize },
    /// Event indicator `index` of the wrist (`Wrist::event_indicators`).
    Indicator { index: usize },
}

/// The model-exchange quantities of one instant, by index: the continuous states, their
/// derivatives and the event indicators, which the `Local` variables read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Locals<'a> {
    pub states: &'a [f64],
    pub derivatives: &'a [f64],
    pub indicators: &'a [f64],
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
            Access::Parameter { .. } | Access::Solver { .. } | Access::AxisParameter { .. } => {
                Causality::Parameter
            }
            Access::Input { .. } => Causality::Input,
            Access::Output { .. } => Causality::Output,
            Access::State { .. } | Access::Derivative { .. } | Access::Indicator { .. } => {
                Causality::Local
            }
        }
    }

    /// The state this variable is the derivative of (its index in the state vector).
    pub fn derivative_of(&self) -> Option<usize> {
        match self.access {
            Access::Derivative { index } => Some(index),
            _ => None,
        }
    }

    /// The state-vector index of a continuous-state variable.
    pub fn state_index(&self) -> Option<usize> {
        match self.access {
            Access::State { index } => Some(index),
            _ => None,
        }
    }

    /// The index of an event-indicator variable.
    pub fn indicator_index(&self) -> Option<usize> {
        match self.access {
            Access::Indicator { index } => Some(index),
            _ => None,
        }
    }

    /// The value of a local variable in `locals`; `None` for other variables.
    pub fn local(&self, locals: &Locals) -> Option<f64> {
        match self.access {
            Access::State { index } => locals.states.get(index).copied(),
            Access::Derivative { index } => locals.derivatives.get(index).copied(),
            Access::Indicator { index } => locals.indicators.get(index).copied(),
            _ => None,
        }
    }

    /// Start value: the default configuration's value for parameters, zero for inputs,
    /// none for outputs (they are computed).
    pub fn start(&self) -> Option<f64> {
        match self.access {
            Access::Output { .. }
            | Access::State { .. }
            | Access::Derivative { .. }
            | Access::Indicator { .. } => None,
            Access::Input { .. } => self.input(&Inputs::default()),
            _ => self.parameter(&Configuration::default()),
        }
    }

    /// The value of a parameter in `c`; `None` for inputs and outputs.
    pub fn parameter(&self, c: &Configuration) -> Option<f64> {
        match self.access {
            Access::Solver { get, .. } => Some(get(&c.solver)),
            _ => self.model_parameter(&c.params),
        }
    }

    /// Sets a parameter in `c` (unchecked: see [`Variable::check`]); `false` when this is no
    /// parameter.
    pub fn set_parameter(&self, c: &mut Configuration, value: f64) -> bool {
        match self.access {
            Access::Solver { set, .. } => {
                set(&mut c.solver, value);
                true
            }
            _ => self.set_model_parameter(&mut c.params, value),
        }
    }

    /// The value of a parameter of the model in `p`; `None` for the solver's settings,
    /// inputs and outputs.
    pub fn model_parameter(&self, p: &WristParams) -> Option<f64> {
        match self.access {
            Access::Parameter { get, .. } => Some(get(p)),
            Access::AxisParameter { axis, get, .. } => Some(get(p.axis(axis))),
            _ => None,
        }
    }

    /// Sets a parameter of the model in `p` (unchecked: see [`Variable::check`]); `false`
    /// when this is no parameter of the model.
    pub fn set_model_parameter(&self, p: &mut WristParams, value: f64) -> bool {
        match self.access {
            Access::Parameter { set, .. } => set(p, value),
            Access::AxisParameter { axis, set, .. } => set(p.axis_mut(axis), value),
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

    /// `Err` naming the variable when `value` is NaN or out of range.
    pub fn check(&self, value: f64) -> Result<(), BadValue> {
        if self.kind == ValueKind::Integer && value.fract() != 0.0 {
            return Err(BadValue::NotInteger {
                name: self.name.clone(),
                value,
            });
        }
        if self.in_range(value) {
            Ok(())
        } else {
            Err(BadValue::OutOfRange {
                name: self.name.clone(),
                value,
                min: self.min,
                max: self.max,
                unit: self.unit,
            })
        }
    }
}

/// A value a variable cannot take.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BadValue {
    #[error("{name} = {value} must be an integer")]
    NotInteger { name: String, value: f64 },
    #[error("{name} = {value} is outside its range [{min}, {max}] {unit}")]
    OutOfRange {
        name: String,
        value: f64,
        min: f64,
        max: f64,
        unit: &'static str,
    },
}

const INF: f64 = f64::INFINITY;

/// Where a row's value lives: an accessor of the model's parameters or of the solver's
/// settings (wrist-wide) or, for the rows of both axes, a field accessor of one axis,
/// applied to the axis of each variable.
#[derive(Clone, Copy)]
enum Place {
    Parameter {
        get: fn(&WristParams) -> f64,
        set: fn(&mut WristParams, f64),
    },
    Solver {
        get: fn(&SolverSettings) -> f64,
        set: fn(&mut SolverSettings, f64),
    },
    AxisParameter {
        get: fn(&AxisParams) -> f64,
        set: fn(&mut AxisParams, f64),
    },
    Input {
        get: fn(&AxisInput) -> f64,
        set: fn(&mut AxisInput, f64),
    },
    Output {
        get: fn(&AxisOutputs) -> f64,
    },
    /// Component `index` of an axis's state (`axis/mod.rs` layout), or of the wrist's
    /// state vector on a wrist-wide row.
    State {
        index: usize,
    },
    Derivative {
        index: usize,
    },
    /// Indicator `index` of an axis (`AxisModel::event_indicators`).
    Indicator {
        index: usize,
    },
}

/// The value references of a row's variables: one wrist-wide, or those of `x.` and `y.`.
#[derive(Clone, Copy)]
enum References {
    Wrist(u32),
    Axes([u32; 2]),
}

/// One row of the table.
struct Row {
    /// The name; an axis row's variables are `x.{name}` and `y.{name}`.
    name: &'static str,
    references: References,
    variability: Variability,
    kind: ValueKind,
    unit: &'static str,
    description: &'static str,
    range: (f64, f64),
    place: Place,
}

/// A wrist-wide parameter: value reference, name, unit, range, description, accessors of
/// `WristParams`.
macro_rules! parameter {
    (@$place:ident $vr:literal, $name:literal, $unit:literal, [$min:expr, $max:expr], $description:literal, $get:expr, $set:expr) => {
        Row {
            name: $name,
            references: References::Wrist($vr),
            variability: Variability::Fixed,
            kind: ValueKind::Real,
            unit: $unit,
            description: $description,
            range: ($min, $max),
            place: Place::$place {
                get: $get,
                set: $set,
            },
        }
    };
    ($($row:tt)*) => {
        parameter!(@Parameter $($row)*)
    };
}

/// A setting of the solver, as `parameter!` with accessors of `SolverSettings`.
macro_rules! solver_setting {
    ($($row:tt)*) => {
        parameter!(@Solver $($row)*)
    };
}

/// A setting of the solver of FMI type Integer, held as `f64` with an integral value.
macro_rules! integer_solver_setting {
    ($($row:tt)*) => {
        Row {
            kind: ValueKind::Integer,
            ..solver_setting!($($row)*)
        }
    };
}

/// A parameter of each axis, the `AxisParams` field of its name: the value references of
/// `x.` and `y.`, unit, range, description.
macro_rules! axis_parameter {
    ([$x:literal, $y:literal], $field:ident, $unit:literal, [$min:expr, $max:expr], $description:literal) => {
        Row {
            name: stringify!($field),
            references: References::Axes([$x, $y]),
            variability: Variability::Fixed,
            kind: ValueKind::Real,
            unit: $unit,
            description: $description,
            range: ($min, $max),
            place: Place::AxisParameter {
                get: |p| p.$field,
                set: |p, v| p.$field = v,
            },
        }
    };
}

/// An input of each axis, the `AxisInput` field `$field`.
macro_rules! input {
    ([$x:literal, $y:literal], $name:literal, $field:ident, $unit:literal, [$min:expr, $max:expr], $description:literal) => {
        Row {
            name: $name,
            references: References::Axes([$x, $y]),
            variability: Variability::Continuous,
            kind: ValueKind::Real,
            unit: $unit,
            description: $description,
            range: ($min, $max),
            place: Place::Input {
                get: |i| i.$field,
                set: |i, v| i.$field = v,
            },
        }
    };
}

/// An output of each axis, the `AxisOutputs` field of its name.
macro_rules! output {
    ([$x:literal, $y:literal], $field:ident, $unit:literal, $variability:ident, $description:literal) => {
        Row {
            name: stringify!($field),
            references: References::Axes([$x, $y]),
            variability: Variability::$variability,
            kind: ValueKind::Real,
            unit: $unit,
            description: $description,
            range: (-INF, INF),
            place: Place::Output { get: |o| o.$field },
        }
    };
}

/// A model-exchange variable of each axis (a state, its derivative or an event indicator)
/// at `$place`: continuous, unbounded, computed (never set by value).
macro_rules! local {
    ([$x:literal, $y:literal], $name:expr, $unit:literal, $description:expr, $place:expr) => {
        Row {
            name: $name,
            references: References::Axes([$x, $y]),
            variability: Variability::Continuous,
            kind: ValueKind::Real,
            unit: $unit,
            description: $description,
            range: (-INF, INF),
            place: $place,
        }
    };
}

/// A continuous state of each axis, component `$index` of the axis layout (`axis/mod.rs`),
/// for model exchange: `x.state.{name}`.
macro_rules! state {
    ([$x:literal, $y:literal], $name:literal, $index:expr, $unit:literal, $description:literal) => {
        local!(
            [$x, $y],
            concat!("state.", $name),
            $unit,
            $description,
            Place::State { index: $index }
        )
    };
}

/// The time derivative of each axis's state `$index`: `der(x.state.{name})`.
macro_rules! derivative {
    ([$x:literal, $y:literal], $name:literal, $index:expr, $unit:literal) => {
        local!(
            [$x, $y],
            concat!("state.", $name),
            $unit,
            "time derivative of the state of the same name (model exchange)",
            Place::Derivative { index: $index }
        )
    };
}

/// Event indicator `$index` of each axis: `x.indicator.{name}`.
macro_rules! indicator {
    ([$x:literal, $y:literal], $name:literal, $index:expr, $description:literal) => {
        local!(
            [$x, $y],
            concat!("indicator.", $name),
            "1",
            $description,
            Place::Indicator { index: $index }
        )
    };
}

/// The supply-pressure state, component `$index` of the wrist's state vector.
macro_rules! wrist_state {
    ($vr:literal, $name:literal, $index:expr, $unit:literal, $description:literal) => {
        Row {
            references: References::Wrist($vr),
            ..state!([0, 0], $name, $index, $unit, $description)
        }
    };
}

/// The time derivative of the wrist-wide state `$index`.
macro_rules! wrist_derivative {
    ($vr:literal, $name:literal, $index:expr, $unit:literal) => {
        Row {
            references: References::Wrist($vr),
            ..derivative!([0, 0], $name, $index, $unit)
        }
    };
}

/// Every variable. The effects beyond the paper (issue 4, `docs/formats.md` section 3) are
/// each off at their default; `WristParams::check_consistency` states the "0 = off, else at
/// least ..." rules a range cannot.
#[rustfmt::skip]
static ROWS: &[Row] = &[
    // Inputs (docs/fmu.md).
    input!([0, 2], "ref", reference, "m", [-1.0, 1.0], "reference position x_d (eq. 1)"),
    input!([1, 3], "load", load, "N", [-1e5, 1e5], "external load F_l (eq. 9), positive pushes towards +"),
    // Outputs of the paper's model.
    output!([4, 12], position, "m", Continuous, "piston position x from mid-stroke"),
    output!([5, 13], p1, "Pa", Continuous, "absolute pressure of chamber 1"),
    output!([6, 14], p2, "Pa", Continuous, "absolute pressure of chamber 2"),
    output!([7, 15], velocity, "m/s", Continuous, "piston velocity"),
    output!([8, 16], control, "V", Continuous, "control input u of the PI controller (eq. 1)"),
    output!([9, 17], valve1, "1", Discrete, "valve 1 spool: 1 open to supply, 0 open to atmosphere"),
    output!([10, 18], valve2, "1", Discrete, "valve 2 spool: 1 open to supply, 0 open to atmosphere"),
    output!([11, 19], friction, "N", Continuous, "friction force Fr on the piston (Fig. 4)"),
    // Outputs of the optional effects.
    output!([68, 70], sensor_position, "m", Continuous, "gap sensor reading: the position, lagging under sensor_lag (what a rig records)"),
    output!([69, 71], p_supply, "Pa", Continuous, "absolute pressure at the valves' supply ports: supply_pressure, or the supply volume's under supply_dynamics"),
    // The air, the supply and the solver (Table 1, section 3).
    parameter!(20, "supply_pressure", "Pa", [1.0, 1e8], "supply pressure Ps, absolute (Table 1)", |p| p.supply_pressure, |p, v| p.supply_pressure = v),
    parameter!(21, "atmospheric_pressure", "Pa", [1.0, 1e8], "atmospheric pressure Patm, absolute (Table 1)", |p| p.atmospheric_pressure, |p, v| p.atmospheric_pressure = v),
    parameter!(22, "supply_temperature", "K", [1.0, 1e4], "stagnation temperature Ts of the air (section 3)", |p| p.gas.supply_temperature, |p, v| p.gas.supply_temperature = v),
    parameter!(23, "heat_capacity_ratio", "1", [1.0001, 2.0], "specific heat ratio k of the air (section 3)", |p| p.gas.heat_capacity_ratio, |p, v| p.gas.heat_capacity_ratio = v),
    parameter!(24, "gas_constant", "J/(kg.K)", [1.0, 1e5], "gas constant R of the air", |p| p.gas.gas_constant, |p, v| p.gas.gas_constant = v),
    solver_setting!(25, "step_size", "s", [1e-7, 1e-1], "step of the paper's fixed-step RK4 (section 3: 0.2 ms)", |s| s.step_size, |s, v| s.step_size = v),
    integer_solver_setting!(26, "solver", "1", [0.0, 1.0], "integrator: 0 = event-accurate Dormand-Prince 5(4) (default), 1 = the paper's fixed-step RK4", |s| s.kind.code(), |s, v| s.kind = SolverKind::from_code(v)),
    solver_setting!(27, "tolerance", "1", [1e-14, 1e-1], "relative tolerance of the event-accurate solver (default 1e-4)", |s| s.tolerance, |s, v| s.tolerance = v),
    // Each axis: the paper's parameters (eqs. 1-9, Fig. 4, Table 1).
    axis_parameter!([28, 48], mass, "kg", [1e-3, 1e3], "moving mass M (eq. 9, Fig. 4)"),
    axis_parameter!([29, 49], orifice_area, "m2", [0.0, 1e-4], "effective orifice area Ae of the flow control valve, supply and exhaust paths (eq. 8)"),
    axis_parameter!([30, 50], carrier_frequency, "Hz", [1e-3, 1e3], "PWM carrier frequency 1/Tc (eq. 2)"),
    axis_parameter!([31, 51], kp, "1", [0.0, 1e3], "proportional gain Kp (eq. 1)"),
    axis_parameter!([32, 52], ki, "1", [0.0, 1e3], "integral gain Ki (eq. 1)"),
    axis_parameter!([33, 53], tau_i, "s", [1e-6, 1e6], "integral time constant tau_i (eq. 1)"),
    axis_parameter!([34, 54], sensor_gain, "V/m", [1e-3, 1e7], "gap sensor gain Ks (eq. 1; not in the paper, 10 V/cm assumed)"),
    axis_parameter!([183, 184], sensor_scale, "1", [0.5, 2.0], "position sensor's reading per metre of piston travel over the declared Ks: the reading is sensor_scale x + sensor_offset (1: as declared)"),
    axis_parameter!([185, 186], sensor_offset, "m", [-5e-3, 5e-3], "position sensor's reading with the piston at mid-stroke (0: zeroed at the stroke's centre)"),
    axis_parameter!([35, 55], piston_area, "m2", [1e-7, 1e-1], "piston area A (eqs. 7, 9; Table 1)"),
    axis_parameter!([36, 56], dead_volume, "m3", [1e-9, 1e-1], "chamber volume at mid-stroke V0, line included (eq. 7; Table 1)"),
    axis_parameter!([37, 57], stroke, "m", [1e-4, 1.0], "stroke; end stops at +-stroke/2 (ADV-12-10: 10 mm)"),
    axis_parameter!([38, 58], viscous_friction, "N.s/m", [0.0, 1e6], "viscous friction coefficient B (eq. 9; Table 1)"),
    axis_parameter!([39, 59], coulomb_friction, "N", [0.0, 1e4], "Coulomb friction Fcoul (Fig. 4)"),
    axis_parameter!([40, 60], stiction_friction, "N", [0.0, 1e4], "stiction Fstic above Coulomb (Fig. 4)"),
    axis_parameter!([41, 61], stribeck_rate, "s/m", [0.0, 1e6], "decay rate fs of the stiction (Fig. 4)"),
    axis_parameter!([42, 62], stribeck_velocity, "m/s", [0.0, 10.0], "plateau velocity fv of the breakaway force (Fig. 4)"),
    axis_parameter!([43, 63], valve_delay_on, "s", [0.0, 1.0], "solenoid valve opening delay tau_on (Table 1)"),
    axis_parameter!([44, 64], valve_delay_off, "s", [0.0, 1.0], "solenoid valve closing delay tau_off (Table 1)"),
    axis_parameter!([45, 65], carrier_amplitude, "V", [1e-6, 1e3], "carrier amplitude Em (eq. 2; Table 1)"),
    axis_parameter!([46, 66], p1_initial, "Pa", [1.0, 1e8], "initial absolute pressure of chamber 1"),
    axis_parameter!([47, 67], p2_initial, "Pa", [1.0, 1e8], "initial absolute pressure of chamber 2"),
    // Effect supply_dynamics (wrist-wide).
    parameter!(72, "supply_volume", "m3", [0.0, 1.0], "effect supply_dynamics: volume behind the regulator shared by all valves (0: ideal supply)", |p| p.supply_volume, |p, v| p.supply_volume = v),
    parameter!(73, "supply_orifice_area", "m2", [0.0, 1e-6], "effect supply_dynamics: effective orifice area of the regulator refilling the supply volume", |p| p.supply_orifice_area, |p, v| p.supply_orifice_area = v),
    parameter!(108, "supply_regulator_conductance", "kg/(s.Pa)", [0.0, crate::model::params::MAX_SUPPLY_REGULATOR_CONDUCTANCE], "effect supply_dynamics, pressure-regulator form: delivery per Pa of the supply volume's droop below Ps (0: none; with supply_orifice_area 0)", |p| p.supply_regulator_conductance, |p, v| p.supply_regulator_conductance = v),
    // Effect internal_leakage.
    axis_parameter!([74, 84], internal_leakage, "kg/(s.Pa)", [0.0, 1e-8], "effect internal_leakage: laminar conductance of the piston seal, chamber 1 to 2 (0: sealed)"),
    // Effect external_leakage.
    axis_parameter!([75, 85], external_leakage, "kg/(s.Pa)", [0.0, 1e-8], "effect external_leakage: laminar conductance of each chamber to the atmosphere (0: sealed)"),
    axis_parameter!([96, 98], external_leakage_1, "kg/(s.Pa)", [0.0, 1e-8], "effect external_leakage, one-chamber form: laminar conductance of chamber 1 alone to the atmosphere (0: sealed)"),
    axis_parameter!([109, 110], internal_leak_area, "m2", [0.0, 1e-7], "effect internal_leakage, orifice form: effective area of a leak across the piston, flowing as eq. 8 (0: sealed)"),
    axis_parameter!([111, 112], external_leak_area, "m2", [0.0, 1e-7], "effect external_leakage, orifice form: effective area of the leak of each chamber to the atmosphere, flowing as eq. 8 (0: sealed)"),
    axis_parameter!([113, 114], external_leak_area_1, "m2", [0.0, 1e-7], "effect external_leakage, one-chamber orifice form: effective area of a leak of chamber 1 alone to the atmosphere, flowing as eq. 8 (0: sealed)"),
    axis_parameter!([115, 116], external_leak_area_2, "m2", [0.0, 1e-7], "effect external_leakage, one-chamber orifice form: effective area of a leak of chamber 2 alone to the atmosphere, flowing as eq. 8 (0: sealed)"),
    axis_parameter!([97, 99], external_leakage_2, "kg/(s.Pa)", [0.0, 1e-8], "effect external_leakage, one-chamber form: laminar conductance of chamber 2 alone to the atmosphere (0: sealed)"),
    // Effect heat_transfer.
    axis_parameter!([76, 86], polytropic_exponent, "1", [0.0, 2.0], "effect heat_transfer: polytropic exponent n in eq. 7, 1 (isothermal) to k (0: adiabatic k, the paper)"),
    axis_parameter!([83, 93], wall_heat_conductance, "W/K", [0.0, 1.0], "effect heat_transfer, wall form: heat conductance hA of each chamber's air to its walls (0: adiabatic)"),
    axis_parameter!([100, 102], charging_exponent, "1", [0.0, 2.0], "effect heat_transfer, charging/discharging form: exponent of the air let in, 1 to k (0: polytropic_exponent or k)"),
    axis_parameter!([101, 103], discharging_exponent, "1", [0.0, 2.0], "effect heat_transfer, charging/discharging form: exponent of the air let out, 1 to k (0: polytropic_exponent or k)"),
    // Effect tube_dynamics.
    axis_parameter!([77, 87], tube_volume, "m3", [0.0, 1e-3], "effect tube_dynamics: volume of each valve-chamber line, taken out of V0 (0: lumped, the paper)"),
    axis_parameter!([78, 88], tube_time_constant, "s", [0.0, 1.0], "effect tube_dynamics: time constant of each line against its resistance (used when tube_volume > 0)"),
    // Effect valve_dynamics.
    axis_parameter!([79, 89], valve_time_constant, "s", [0.0, 1.0], "effect valve_dynamics: first-order spool travel time constant after the delay (0: instantaneous)"),
    axis_parameter!([117, 118], valve_closing_time_constant, "s", [0.0, 1.0], "effect valve_dynamics, opening/closing form: time constant of the spool's travel back to closed (0: valve_time_constant's)"),
    // Effect sensor_lag.
    axis_parameter!([119, 120], sensor_filter_time_constant, "s", [0.0, 1.0], "effect sensor_lag, second-order form: time constant of a filter stage before the sensor's own lag (0: first order)"),
    axis_parameter!([80, 90], sensor_time_constant, "s", [0.0, 1.0], "effect sensor_lag: first-order time constant of the gap sensor (0: ideal sensor)"),
    // Effect constant_load.
    axis_parameter!([81, 91], constant_load, "N", [-1e3, 1e3], "effect constant_load: undeclared steady force added to the load, positive pushes towards +"),
    axis_parameter!([104, 105], load_stiffness, "N/m", [-1e5, 1e5], "effect constant_load, spring form: stiffness of an undeclared pull towards the stroke's centre (0: none)"),
    // Effect pressure_dependent_friction.
    axis_parameter!([82, 92], friction_pressure_coefficient, "N/Pa", [0.0, 1e-4], "effect pressure_dependent_friction: Coulomb friction growth per Pa of chamber gauge pressure (sum of both chambers)"),
    axis_parameter!([94, 95], stiction_pressure_coefficient, "N/Pa", [0.0, 1e-4], "effect pressure_dependent_friction: stiction excess growth per Pa of chamber gauge pressure (sum of both chambers)"),
    axis_parameter!([106, 107], friction_pressure_exponent, "1", [0.2, 3.0], "effect pressure_dependent_friction, power-law form: exponent m of each chamber's gauge pressure, c (g1^m + g2^m) (1 bar)^(1-m) (1: linear in the gauge sum)"),
    // Model exchange: the continuous states of each axis (layout of model/axis/mod.rs), the
    // supply pressure, their derivatives and the event indicators (Wrist::event_indicators).
    state!([121, 134], "position", axis::X, "m", "continuous state: piston position x (eq. 9)"),
    state!([122, 135], "velocity", axis::V, "m/s", "continuous state: piston velocity v (eq. 9)"),
    state!([123, 136], "p1", axis::P1, "Pa", "continuous state: absolute pressure of chamber 1 (eq. 7)"),
    state!([124, 137], "p2", axis::P2, "Pa", "continuous state: absolute pressure of chamber 2 (eq. 7)"),
    state!([125, 138], "integral", axis::INTEGRAL, "V.s", "continuous state: PI integral of Ks (x_d - x) (eq. 1)"),
    state!([126, 139], "sensor", axis::SENSOR, "m", "continuous state: gap sensor reading, effect sensor_lag (constant while off)"),
    state!([127, 140], "sensor_filter", axis::SENSOR_FILTER, "m", "continuous state: sensor filter stage, effect sensor_lag second-order form (constant while off)"),
    state!([128, 141], "line1", axis::LINE1, "Pa", "continuous state: pressure of the line to chamber 1, effect tube_dynamics (constant while off)"),
    state!([129, 142], "line2", axis::LINE2, "Pa", "continuous state: pressure of the line to chamber 2, effect tube_dynamics (constant while off)"),
    state!([130, 143], "spool1", axis::SPOOL1, "1", "continuous state: opening of valve 1's spool, effect valve_dynamics (constant while off)"),
    state!([131, 144], "spool2", axis::SPOOL2, "1", "continuous state: opening of valve 2's spool, effect valve_dynamics (constant while off)"),
    state!([132, 145], "t1", axis::T1, "K", "continuous state: air temperature of chamber 1, effect heat_transfer wall form (constant while off)"),
    state!([133, 146], "t2", axis::T2, "K", "continuous state: air temperature of chamber 2, effect heat_transfer wall form (constant while off)"),
    wrist_state!(147, "supply_pressure", wrist::SUPPLY, "Pa", "continuous state: pressure of the supply volume, effect supply_dynamics (Ps while off)"),
    derivative!([148, 161], "position", axis::X, "m/s"),
    derivative!([149, 162], "velocity", axis::V, "m/s2"),
    derivative!([150, 163], "p1", axis::P1, "Pa/s"),
    derivative!([151, 164], "p2", axis::P2, "Pa/s"),
    derivative!([152, 165], "integral", axis::INTEGRAL, "V"),
    derivative!([153, 166], "sensor", axis::SENSOR, "m/s"),
    derivative!([154, 167], "sensor_filter", axis::SENSOR_FILTER, "m/s"),
    derivative!([155, 168], "line1", axis::LINE1, "Pa/s"),
    derivative!([156, 169], "line2", axis::LINE2, "Pa/s"),
    derivative!([157, 170], "spool1", axis::SPOOL1, "1/s"),
    derivative!([158, 171], "spool2", axis::SPOOL2, "1/s"),
    derivative!([159, 172], "t1", axis::T1, "K/s"),
    derivative!([160, 173], "t2", axis::T2, "K/s"),
    wrist_derivative!(174, "supply_pressure", wrist::SUPPLY, "Pa/s"),
    indicator!([175, 179], "comparator", 0, "event indicator: PWM comparator (eq. 3): u - E(t) while S1 = +1, E(t) - u while S1 = -1; an event where it falls below 0"),
    indicator!([176, 180], "motion", 1, "event indicator: sliding: v in the direction of the held friction branch (stick or reversal, Fig. 4); stuck: breakaway force minus the freeing force"),
    indicator!([177, 181], "end_stop", 2, "event indicator: sliding: half stroke minus |x| (end stop); stuck: 1"),
    indicator!([178, 182], "plateau", 3, "event indicator: sliding: distance of |v| from the plateau velocity fv of Fig. 4 on the held side; stuck: 1"),
];

/// Axis prefixes, in the order of `Inputs::axes` and `Outputs::axes`.
pub const AXIS_NAMES: [&str; 2] = ["x", "y"];

impl Row {
    /// The row's variables: the one wrist-wide variable, or one per axis.
    fn variables(&self) -> Vec<Variable> {
        let variable = |name: String, value_reference: u32, access: Access| Variable {
            name,
            value_reference,
            variability: self.variability,
            kind: self.kind,
            unit: self.unit,
            description: self.description,
            min: self.range.0,
            max: self.range.1,
            access,
        };
        match (self.references, self.place) {
            (References::Wrist(vr), Place::Parameter { get, set }) => {
                vec![variable(
                    self.name.to_string(),
                    vr,
                    Access::Parameter { get, set },
                )]
            }
            (References::Wrist(vr), Place::Solver { get, set }) => {
                vec![variable(
                    self.name.to_string(),
                    vr,
                    Access::Solver { get, set },
                )]
            }
            (References::Wrist(vr), Place::State { index }) => {
                vec![variable(self.name.to_string(), vr, Access::State { index })]
            }
            (References::Wrist(vr), Place::Derivative { index }) => vec![variable(
                format!("der({})", self.name),
                vr,
                Access::Derivative { index },
            )],
            (References::Axes(vrs), place) => (0..AXIS_NAMES.len())
                .map(|axis| {
                    let name = format!("{}.{}", AXIS_NAMES[axis], self.name);
                    let (name, access) = Self::axis_access(place, axis, name);
                    variable(name, vrs[axis], access)
                })
                .collect(),
            (References::Wrist(_), _) => {
                unreachable!("an axis accessor on wrist-wide row {}", self.name)
            }
        }
    }

    /// The name and accessor of the variable of axis `axis` (named `name`) of a row with
    /// `place`: an axis's state and indicator indices become indices of the wrist's vectors.
    fn axis_access(place: Place, axis: usize, name: String) -> (String, Access) {
        match place {
            Place::AxisParameter { get, set } => (name, Access::AxisParameter { axis, get, set }),
            Place::Input { get, set } => (name, Access::Input { axis, get, set }),
            Place::Output { get } => (name, Access::Output { axis, get }),
            Place::State { index } => (
                name,
                Access::State {
                    index: axis * AXIS_STATES + index,
                },
            ),
            Place::Derivative { index } => (
                format!("der({name})"),
                Access::Derivative {
                    index: axis * AXIS_STATES + index,
                },
            ),
            Place::Indicator { index } => (
                name,
                Access::Indicator {
                    index: axis * AXIS_INDICATORS + index,
                },
            ),
            Place::Parameter { .. } | Place::Solver { .. } => {
                unreachable!("a wrist-wide accessor on axis row {name}")
            }
        }
    }
}

/// The rows made into variables, in value-reference order; panics unless the references
/// are exactly 0, 1, ... each once (a table error, caught by every test that reads it).
fn build() -> Vec<Variable> {
    let mut table: Vec<Variable> = ROWS.iter().flat_map(Row::variables).collect();
    table.sort_by_key(|v| v.value_reference);
    for (i, v) in table.iter().enumerate() {
        assert_eq!(
            v.value_reference, i as u32,
            "variable table: {} has value reference {} where {i} is missing or doubled",
            v.name, v.value_reference
        );
    }
    table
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

/// Parameters whose uncertainty (a rig TOML's `[uncertainty]`, `wrist identify`) is
/// absolute, in the parameter's own unit, not relative: a sensor zeroed at the stroke's
/// centre is declared 0, which no relative uncertainty moves (`"x.sensor_offset" = 5e-4`:
/// +-0.5 mm).
const ABSOLUTE_UNCERTAINTY: [&str; 1] = ["sensor_offset"];

/// Whether the parameter `name` (`x.sensor_offset`) has an absolute uncertainty.
pub fn uncertainty_is_absolute(name: &str) -> bool {
    let base = name.split_once('.').map_or(name, |(_, b)| b);
    ABSOLUTE_UNCERTAINTY.contains(&base)
}

/// The variable with this name.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    table().iter().find(|v| v.name == name)
}

/// The value of the model parameter `name` (wrist-wide or `x.`/`y.`, not a solver setting)
/// in `params`; `None` when `name` is none.
pub fn parameter(params: &WristParams, name: &str) -> Option<f64> {
    by_name(name)?.model_parameter(params)
}

/// Sets the model parameter `name` in `params` (unchecked: see [`Variable::check`]);
/// `false` when `name` is no parameter of the model.
pub fn set_parameter(params: &mut WristParams, name: &str, value: f64) -> bool {
    by_name(name).is_some_and(|v| v.set_model_parameter(params, value))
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

/// The continuous states of model exchange in state-vector order (index `i` of
/// `fmi2GetContinuousStates` is the variable whose `state_index` is `i`).
pub fn states() -> Vec<&'static Variable> {
    let mut states: Vec<_> = table()
        .iter()
        .filter(|v| v.state_index().is_some())
        .collect();
    states.sort_by_key(|v| v.state_index());
    states
}

/// The variables of one causality, in table order.
pub fn of_causality(causality: Causality) -> impl Iterator<Item = &'static Variable> {
    table().iter().filter(move |v| v.causality() == causality)
}
