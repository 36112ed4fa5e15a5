//! Why a call of the FMI layers was refused: the one error type of the instance
//! (`fmi/mod.rs`), its snapshots (`snapshot.rs`) and the two C layers (`ffi.rs`, `fmi2/`,
//! `fmi3/`). Every message names the call's argument, variable or state at fault; the C
//! layers log it, prefixed with the function and the instance's state.

use crate::fmi::State;
use crate::model::params::Inconsistent;
use crate::solver::OutOfDomain;
use crate::variables::{BadValue, ValueKind};

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Refusal {
    #[error("{call} is not allowed in state {state:?} (allowed in: {allowed:?})")]
    IllegalCall {
        call: String,
        state: State,
        allowed: &'static [State],
    },
    #[error("unknown log category \"{name}\"; the categories are {categories}")]
    UnknownLogCategory { name: String, categories: String },
    #[error("a category is NULL")]
    NullCategory,
    #[error("unknown value reference {0}")]
    UnknownValueReference(u32),
    #[error("no variable of this type has value reference {0}")]
    NoVariableOfType(u32),
    #[error("{name} (value reference {vr}) is {is:?}, not {asked:?}")]
    WrongType {
        name: String,
        vr: u32,
        is: ValueKind,
        asked: ValueKind,
    },
    #[error("{0} is an output: it cannot be set")]
    OutputSet(String),
    #[error("{0} is a local variable (model exchange): it cannot be set by value; continuous states are set with SetContinuousStates")]
    LocalSet(String),
    #[error("{call} is a function of {needs:?}, but this instance was instantiated for {is:?} (state {state:?})")]
    OtherInterface {
        call: String,
        state: State,
        needs: crate::fmi::Interface,
        is: crate::fmi::Interface,
    },
    #[error("{what}: {given} values given, but the FMU has {expected} {of}")]
    WrongCount {
        what: &'static str,
        given: usize,
        expected: usize,
        of: &'static str,
    },
    #[error("{name} = {value}: a continuous state must be finite")]
    StateNotFinite { name: String, value: f64 },
    #[error("time must be finite, got {0}")]
    TimeNotFinite(f64),
    #[error("{name} is a fixed parameter: it can be set only before exitInitializationMode (state is {state:?})")]
    FixedParameter { name: String, state: State },
    #[error(transparent)]
    Value(#[from] BadValue),
    #[error("{0} is not an input")]
    NotAnInput(String),
    #[error("{what} = {given} but {of} = {expected}: one value each")]
    LengthMismatch {
        what: &'static str,
        given: usize,
        of: &'static str,
        expected: usize,
    },
    #[error("{name} (value reference {vr}) is not the derivative of a continuous state: directional derivatives are of the der(...) variables")]
    NotAnUnknown { name: String, vr: u32 },
    #[error("{name} (value reference {vr}) is neither a continuous state nor a real input: directional derivatives are with respect to those")]
    NotAKnown { name: String, vr: u32 },
    #[error("the seed of {name} must be finite, got {value}")]
    SeedNotFinite { name: String, value: f64 },
    #[error("input derivatives of order {0} are not supported (maxOrder is 1)")]
    DerivativeOrder(i32),
    #[error("derivative of {name} must be finite, got {value}")]
    DerivativeNotFinite { name: String, value: f64 },
    #[error("nValues = {values} but {references} scalar variables were {asked}")]
    CountMismatch {
        values: usize,
        references: usize,
        /// "asked for" (get) or "given" (set).
        asked: &'static str,
    },
    #[error("startTime must be finite, got {0}")]
    StartNotFinite(f64),
    #[error("stopTime {stop} is before startTime {start}")]
    StopBeforeStart { stop: f64, start: f64 },
    #[error("tolerance must be positive, got {0}")]
    ToleranceNotPositive(f64),
    #[error(transparent)]
    Inconsistent(#[from] Inconsistent),
    #[error("communicationStepSize must be positive and finite, got {0}")]
    StepNotPositive(f64),
    #[error("communicationStepSize {step} s is longer than the {longest} s one doStep may take; take several steps")]
    StepTooLong { step: f64, longest: f64 },
    #[error("currentCommunicationPoint {current} is not the FMU's time {now}")]
    NotAtTime { current: f64, now: f64 },
    #[error("the step ends at {end}, past the stopTime {stop} set at initialization")]
    PastStop { end: f64, stop: f64 },
    #[error("no simulation: exitInitializationMode was not called")]
    NotInitialized,
    #[error(transparent)]
    OutOfDomain(#[from] OutOfDomain),
    #[error("{what} is not supported by this FMU ({offered})")]
    Unsupported {
        what: String,
        /// What the FMU offers instead, as this standard names it.
        offered: &'static str,
    },
    #[error("no step is pending: fmi2DoStep never returns fmi2Pending")]
    NoPendingStep,
    #[error("status kind {kind} has no {of} value")]
    NoStatusValue { kind: i32, of: &'static str },
    #[error("{what} is NULL but {n} values were announced")]
    NullArray { what: String, n: usize },
    #[error("{0} is NULL")]
    Null(String),
    #[error("{0} was not made by this FMU")]
    ForeignState(String),
    #[error("size {size} is too small: the state needs {needed} bytes ({size_call})")]
    BufferTooSmall {
        size: usize,
        needed: usize,
        size_call: String,
    },
    #[error(transparent)]
    Snapshot(#[from] SnapshotError),
    #[error("{0}")]
    Panic(Panic),
}

/// A panic caught at the C boundary (`guarded`): its message and, when the hook saw it,
/// where it happened.
#[derive(Debug, Clone, PartialEq)]
pub struct Panic {
    pub message: String,
    pub place: Option<String>,
}

impl std::fmt::Display for Panic {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.place {
            Some(place) => write!(f, "internal error at {place}: {}", self.message),
            None => write!(f, "internal error: {}", self.message),
        }
    }
}

/// Why a model description or SSP file cannot be written or read (`model_description/`,
/// `ssp/`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DescriptionError {
    #[error(
        "{variable}unit \"{unit}\" has no SI base-unit definition in model_description::base_unit"
    )]
    NoBaseUnit {
        /// The variable that uses it, with ": " after it, or empty.
        variable: String,
        unit: String,
    },
    #[error("cannot write the {what}: {message}")]
    NotWritten { what: &'static str, message: String },
    #[error("modelDescription.xml cannot be read: {0}")]
    NotRead(String),
    #[error("modelDescription.xml: fmiVersion is \"{0}\"; an SSP 1.0 component must be an FMI 2.0 FMU (libcosim and fmpy.ssp load FMI 1.0 and 2.0 only)")]
    NotFmi2(String),
    #[error("modelDescription.xml: the FMU has no CoSimulation interface")]
    NoCoSimulation,
    #[error("modelDescription.xml: variable `{0}` has no Real, Integer, Boolean or String type")]
    NoType(String),
    #[error("modelDescription.xml: unit \"{0}\" is used but not in UnitDefinitions")]
    UndeclaredUnit(String),
    #[error("`{component}` has no output `{name}` ({unit}) to feed the wrist's input of that name; the wrist needs {needed}")]
    MissingOutput {
        component: String,
        name: String,
        unit: String,
        needed: String,
    },
    #[error("`{component}.{name}` is {theirs:?}, the wrist's `{ours_name}` is {ours:?}")]
    OtherType {
        component: String,
        name: String,
        theirs: crate::fmi::value_type::Type,
        ours_name: String,
        ours: crate::fmi::value_type::Type,
    },
    #[error("`{component}.{name}` is in {theirs}, the wrist's `{ours_name}` in {ours}: give it in {ours} (the SSP engines here convert no units)")]
    OtherUnit {
        component: String,
        name: String,
        theirs: String,
        ours_name: String,
        ours: String,
    },
    #[error("unit \"{unit}\" of `{component}` differs from the one of the same name in another component")]
    UnitDiffers { unit: String, component: String },
    #[error("connection to `{element}.{connector}`: no such connector")]
    NoSuchConnector { element: String, connector: String },
}

/// Why a serialized state cannot be written or read (`snapshot.rs`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SnapshotError {
    #[error("state not serializable: {0}")]
    NotSerializable(String),
    #[error(
        "the state needs {needed} bytes, more than the {size} of this FMU's serialized states"
    )]
    TooLarge { needed: usize, size: usize },
    #[error("not a serialized state of this FMU (bad magic)")]
    BadMagic,
    #[error("serialized state truncated")]
    Truncated,
    #[error("serialized state has format version {found}, this FMU reads {reads}")]
    Version { found: u16, reads: u16 },
    #[error("serialized state is corrupt: {0}")]
    Corrupt(String),
    #[error("serialized state belongs to the FMU with GUID {found}, this is {this}")]
    OtherFmu { found: String, this: String },
    #[error("serialized state: {0} is no parameter")]
    NoParameter(u32),
    #[error("serialized state: {0} is no input")]
    NoInput(u32),
    #[error(transparent)]
    Value(#[from] BadValue),
}
