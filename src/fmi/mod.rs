//! The FMI-agnostic core of one FMU instance: the configuration, the current inputs, the
//! simulation, the state of the standard's state machine, logging, get/set through the
//! variable table ([`crate::variables`]) and state snapshots.
//!
//! The C layers (`crate::fmi2`, `crate::fmi3`) translate each standard's calls onto this
//! core and decide which call is legal in which [`State`]; the core checks values (range,
//! NaN, causality, variability) and runs the model. Nothing here is `unsafe` and nothing
//! here is physics.

pub mod error;
pub mod exchange;
pub mod model_description;
pub mod resources;
pub mod snapshot;
pub mod ssp;
pub mod value_type;

use crate::model::Inputs;
use crate::simulation::{Configuration, InputSignal, Outputs, Simulation};
use crate::solver::event::Exchange;
use crate::variables::{self, Causality, ValueKind, Variable};
pub use error::{Panic, Refusal};

/// Name of the model and of its shared library (`binaries/<platform>/VibratoryWrist.so`).
pub const MODEL_IDENTIFIER: &str = "VibratoryWrist";

/// The package version: the model's `version` in the model descriptions, and the tool
/// version of the FMI cross-check folders.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Value reference of the independent variable `time` of the FMI 3.0 model description
/// (FMI 3.0 requires one). It lies far past the variable table, which grows by appending.
pub const TIME_VALUE_REFERENCE: u32 = 1_000_000;

/// The states of the FMI state machines: those a co-simulation FMU without event mode goes
/// through (FMI 2.0 section 4.2.4, FMI 3.0 section 4.2; `StepMode` is FMI 2.0's
/// "stepComplete" and FMI 3.0's "Step Mode"), and model exchange's Event Mode and
/// Continuous-Time Mode (FMI 2.0 section 3.2.3, FMI 3.0 section 3.2). Which interface an
/// instance has decides which it can reach ([`Interface`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepMode,
    Terminated,
    /// A call failed with Error: only get, reset, free and logging are allowed.
    Error,
    /// A call failed with Fatal: only free is allowed.
    Fatal,
    /// Model exchange: discrete states are updated (after initialization and at events).
    EventMode,
    /// Model exchange: the master integrates the continuous states.
    ContinuousTimeMode,
}

/// The interface an instance was instantiated for: one binary offers both.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

/// Status of a call, common to both standards (same order and numbers as `fmi2Status` /
/// `fmi3Status` for the values used here).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

/// Log categories of both model descriptions (the standard's names).
pub const LOG_CATEGORIES: [(&str, &str); 5] = [
    (
        "logEvents",
        "Instantiation, initialization, steps, resets, state snapshots",
    ),
    ("logStatusWarning", "Calls that return Warning"),
    (
        "logStatusError",
        "Calls that return Error: rejected calls and bad values",
    ),
    ("logStatusFatal", "Calls that return Fatal"),
    ("logAll", "Every message"),
];

/// Index of a log category in [`LOG_CATEGORIES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    StatusWarning = 1,
    StatusError = 2,
    StatusFatal = 3,
    All = 4,
}

impl Category {
    pub fn name(self) -> &'static str {
        LOG_CATEGORIES[self as usize].0
    }

    /// The category a message of this status goes to.
    pub fn of_status(status: Status) -> Self {
        match status {
            Status::Ok | Status::Discard => Category::Events,
            Status::Warning => Category::StatusWarning,
            Status::Error => Category::StatusError,
            Status::Fatal => Category::StatusFatal,
        }
    }
}

/// Where log messages go: the importer's callback, wrapped by the C layer.
pub type LogSink = Box<dyn Fn(Status, &'static str, &str)>;

/// The logger of one instance: the importer's callback. Warnings, errors and fatal errors
/// always reach it, whatever `loggingOn` and the categories say (as in the Reference FMUs: a
/// master that leaves logging off still learns why a call failed); the chatter of
/// `logEvents` (status OK) only when logging is on and its category is enabled.
pub struct Logger {
    sink: Option<LogSink>,
    on: bool,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    pub fn new(sink: Option<LogSink>, on: bool) -> Self {
        Self {
            sink,
            on,
            enabled: [true; LOG_CATEGORIES.len()],
        }
    }

    /// `setDebugLogging`: logging on or off; with categories, only those (and `logAll`
    /// means every one); without, all. An unknown category is an error naming it.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), Refusal> {
        let mut enabled = [categories.is_empty(); LOG_CATEGORIES.len()];
        for name in categories {
            let index = LOG_CATEGORIES
                .iter()
                .position(|(n, _)| n == name)
                .ok_or_else(|| Refusal::UnknownLogCategory {
                    name: name.clone(),
                    categories: LOG_CATEGORIES.map(|(n, _)| n).join(", "),
                })?;
            if index == Category::All as usize {
                enabled = [true; LOG_CATEGORIES.len()];
            }
            enabled[index] = true;
        }
        self.on = on;
        self.enabled = enabled;
        Ok(())
    }

    pub fn log(&self, status: Status, category: Category, message: &str) {
        let always = matches!(status, Status::Warning | Status::Error | Status::Fatal);
        let enabled = self.enabled[category as usize] || self.enabled[Category::All as usize];
        if !(always || (self.on && enabled)) {
            return;
        }
        if let Some(sink) = &self.sink {
            sink(status, category.name(), message);
        }
    }
}

/// Start, stop and tolerance of the experiment (`setupExperiment` in FMI 2.0,
/// `enterInitializationMode` in FMI 3.0).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Experiment {
    pub start: f64,
    pub stop: Option<f64>,
    /// Relative tolerance the importer asked for. The fixed-step RK4 has no use for it; it
    /// is kept for an error-controlled solver.
    pub tolerance: Option<f64>,
}

/// Inputs held over a communication step, or extrapolated linearly from the derivatives
/// an FMI 2.0 importer gave with `fmi2SetRealInputDerivatives` (`canInterpolateInputs`).
struct StepInputs {
    t0: f64,
    at_t0: Inputs,
    derivatives: Inputs,
}

impl InputSignal for StepInputs {
    fn at(&self, t: f64) -> Inputs {
        let dt = t - self.t0;
        let mut inputs = self.at_t0;
        for (axis, d) in inputs.axes.iter_mut().zip(&self.derivatives.axes) {
            axis.reference += d.reference * dt;
            axis.load += d.load * dt;
        }
        inputs
    }
}

/// One FMU instance, without the C ABI.
#[derive(Debug, Clone)]
pub struct Instance {
    /// The configuration an instance starts from: the defaults, or the rig settings baked
    /// into the FMU's resources. `reset` goes back to it.
    pub base: Configuration,
    pub configuration: Configuration,
    pub inputs: Inputs,
    /// Time derivatives of the inputs (FMI 2.0 input derivatives of order 1), zero unless set.
    pub input_derivatives: Inputs,
    pub experiment: Experiment,
    pub state: State,
    /// The running simulation, from `exitInitializationMode` on.
    pub simulation: Option<Simulation>,
    pub interface: Interface,
    /// Model exchange: the friction branches held since the last event (from
    /// `exitInitializationMode` on).
    pub exchange: Option<Exchange>,
}

impl Instance {
    /// A co-simulation instance.
    pub fn new(base: Configuration) -> Self {
        Self {
            base,
            configuration: base,
            inputs: Inputs::default(),
            input_derivatives: Inputs::default(),
            experiment: Experiment::default(),
            state: State::Instantiated,
            simulation: None,
            interface: Interface::CoSimulation,
            exchange: None,
        }
    }

    /// `reset`: the instance as it was just after instantiation, of the same interface.
    pub fn reset(&mut self) {
        *self = Self {
            interface: self.interface,
            ..Self::new(self.base)
        };
    }

    /// The current time: the simulation's, or the start time before it runs.
    pub fn time(&self) -> f64 {
        self.simulation
            .as_ref()
            .map_or(self.experiment.start, |s| s.time)
    }

    /// The variable with value reference `vr` and the expected kind, or an error naming why.
    pub fn variable(vr: u32, kind: ValueKind) -> Result<&'static Variable, Refusal> {
        let variable =
            variables::by_value_reference(vr).ok_or(Refusal::UnknownValueReference(vr))?;
        if variable.kind != kind {
            return Err(Refusal::WrongType {
                name: variable.name.clone(),
                vr,
                is: variable.kind,
                asked: kind,
            });
        }
        Ok(variable)
    }

    /// The value of variable `vr` (of `kind`).
    pub fn get(&self, vr: u32, kind: ValueKind) -> Result<f64, Refusal> {
        if vr == TIME_VALUE_REFERENCE && kind == ValueKind::Real {
            return Ok(self.time());
        }
        let variable = Self::variable(vr, kind)?;
        let value = match variable.causality() {
            Causality::Parameter => variable.parameter(&self.configuration),
            Causality::Input => variable.input(&self.inputs),
            Causality::Output => variable.output(&self.outputs()),
            Causality::Local => variable.local(&self.locals().view()),
        };
        Ok(value.expect("the accessor of the variable's causality"))
    }

    /// Sets variable `vr` (of `kind`) to `value`: parameters before `exitInitializationMode`
    /// only (variability fixed), inputs in Instantiated, Initialization and Step Mode, outputs
    /// never; NaN, infinite or out-of-range values are refused naming the variable.
    pub fn set(&mut self, vr: u32, kind: ValueKind, value: f64) -> Result<(), Refusal> {
        let variable = Self::variable(vr, kind)?;
        let before_exit = matches!(self.state, State::Instantiated | State::InitializationMode);
        match variable.causality() {
            Causality::Output => return Err(Refusal::OutputSet(variable.name.clone())),
            Causality::Local => return Err(Refusal::LocalSet(variable.name.clone())),
            Causality::Parameter if !before_exit => {
                return Err(Refusal::FixedParameter {
                    name: variable.name.clone(),
                    state: self.state,
                })
            }
            _ => {}
        }
        variable.check(value)?;
        match variable.causality() {
            Causality::Parameter => variable.set_parameter(&mut self.configuration, value),
            _ => variable.set_input(&mut self.inputs, value),
        };
        Ok(())
    }

    /// Sets the time derivative of input `vr` (FMI 2.0 `fmi2SetRealInputDerivatives`, order 1).
    pub fn set_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<(), Refusal> {
        let variable = Self::variable(vr, ValueKind::Real)?;
        if variable.causality() != Causality::Input {
            return Err(Refusal::NotAnInput(variable.name.clone()));
        }
        if order != 1 {
            return Err(Refusal::DerivativeOrder(order));
        }
        if !value.is_finite() {
            return Err(Refusal::DerivativeNotFinite {
                name: variable.name.clone(),
                value,
            });
        }
        variable.set_input(&mut self.input_derivatives, value);
        Ok(())
    }

    /// The outputs now: of the running simulation, or, during initialization, of the
    /// initial state the current parameters and inputs give.
    pub fn outputs(&self) -> Outputs {
        match &self.simulation {
            Some(simulation) => simulation.outputs(&self.inputs),
            None => self.initial_simulation().outputs(&self.inputs),
        }
    }

    pub(crate) fn initial_simulation(&self) -> Simulation {
        Simulation::new(
            self.configuration.params,
            self.configuration.solver,
            self.experiment.start,
            &self.inputs,
        )
    }

    /// Start, stop time and tolerance; refused when they contradict each other.
    pub fn setup_experiment(&mut self, experiment: Experiment) -> Result<(), Refusal> {
        if !experiment.start.is_finite() {
            return Err(Refusal::StartNotFinite(experiment.start));
        }
        if let Some(stop) = experiment.stop {
            if stop.is_nan() || stop < experiment.start {
                return Err(Refusal::StopBeforeStart {
                    stop,
                    start: experiment.start,
                });
            }
        }
        if let Some(tolerance) = experiment.tolerance {
            if !(tolerance > 0.0 && tolerance.is_finite()) {
                return Err(Refusal::ToleranceNotPositive(tolerance));
            }
        }
        self.experiment = experiment;
        Ok(())
    }

    /// `exitInitializationMode`: checks the parameters as a whole and starts the simulation
    /// at the start time in the default initial state for the current inputs.
    pub fn exit_initialization(&mut self) -> Result<(), Refusal> {
        self.configuration.params.check_consistency()?;
        let simulation = self.initial_simulation();
        if self.interface == Interface::ModelExchange {
            self.exchange = Some(Exchange::new(
                &simulation.wrist,
                &simulation.state,
                &self.inputs,
            ));
        }
        self.simulation = Some(simulation);
        Ok(())
    }

    /// `doStep`: advances from `current` (which must be the instance's time) by `step` with
    /// the model's own solver in sub-steps, inputs held (or extrapolated with their
    /// derivatives) over the step. A step ending past the stop time is refused.
    pub fn do_step(&mut self, current: f64, step: f64) -> Result<(), Refusal> {
        if !(step > 0.0 && step.is_finite()) {
            return Err(Refusal::StepNotPositive(step));
        }
        if step > MAX_COMMUNICATION_STEP {
            return Err(Refusal::StepTooLong {
                step,
                longest: MAX_COMMUNICATION_STEP,
            });
        }
        let now = self.time();
        if !current.is_finite() || (current - now).abs() > time_slack(now) {
            return Err(Refusal::NotAtTime { current, now });
        }
        let end = current + step;
        if let Some(stop) = self.experiment.stop {
            if end > stop + time_slack(stop) {
                return Err(Refusal::PastStop { end, stop });
            }
        }
        let signal = StepInputs {
            t0: current,
            at_t0: self.inputs,
            derivatives: self.input_derivatives,
        };
        let simulation = self.simulation.as_mut().ok_or(Refusal::NotInitialized)?;
        Ok(simulation.advance_to(end, &signal)?)
    }
}

/// The states in which each group of calls is allowed, common to FMI 2.0 (section 4.2.4;
/// its stepComplete, stepFailed and stepCanceled are [`State::StepMode`] here, since steps
/// never fail asynchronously) and FMI 3.0 (section 4.2, co-simulation without event mode).
pub mod allowed {
    use super::State::{self, *};
    pub const ANY: &[State] = &[
        Instantiated,
        InitializationMode,
        StepMode,
        EventMode,
        ContinuousTimeMode,
        Terminated,
        Error,
    ];
    pub const SETUP: &[State] = &[Instantiated];
    pub const INIT: &[State] = &[InitializationMode];
    pub const STEP: &[State] = &[StepMode];
    pub const GET: &[State] = &[
        InitializationMode,
        StepMode,
        EventMode,
        ContinuousTimeMode,
        Terminated,
        Error,
    ];
    pub const SET: &[State] = &[
        Instantiated,
        InitializationMode,
        StepMode,
        EventMode,
        ContinuousTimeMode,
    ];
    /// terminate: after a step (co-simulation), in either mode of model exchange.
    pub const TERMINATE: &[State] = &[StepMode, EventMode, ContinuousTimeMode];
    /// Model exchange (FMI 2.0 section 3.2.3, FMI 3.0 section 3.2): the event updates and
    /// the switch to continuous time...
    pub const EVENT: &[State] = &[EventMode];
    /// ...the integrator's calls that change the state, and the switch to Event Mode...
    pub const CONTINUOUS: &[State] = &[ContinuousTimeMode];
    /// ...the time...
    pub const TIME: &[State] = &[EventMode, ContinuousTimeMode];
    /// ...the states, derivatives and event indicators (of the initial state during
    /// initialization)...
    pub const MODEL: &[State] = &[
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        Terminated,
        Error,
    ];
    /// ...and the nominal values of the states, known from the parameters.
    pub const NOMINALS: &[State] = &[
        Instantiated,
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        Terminated,
        Error,
    ];
}

/// One instance as the C layers hold it: its name (copied at instantiation), its logger and
/// the core.
pub struct Component {
    pub name: String,
    pub logger: Logger,
    pub core: Instance,
}

impl Component {
    /// `Err` naming the call and the state when `call` is not allowed in the current state.
    pub fn check_state(&self, call: &str, allowed: &'static [State]) -> Result<(), Refusal> {
        if allowed.contains(&self.core.state) {
            Ok(())
        } else {
            Err(Refusal::IllegalCall {
                call: call.to_string(),
                state: self.core.state,
                allowed,
            })
        }
    }

    /// `Err` naming the call, the state and the interface when `call` belongs to the other
    /// interface than the one this instance was instantiated for.
    pub fn check_interface(&self, call: &str, interface: Interface) -> Result<(), Refusal> {
        if self.core.interface == interface {
            Ok(())
        } else {
            Err(Refusal::OtherInterface {
                call: call.to_string(),
                state: self.core.state,
                needs: interface,
                is: self.core.interface,
            })
        }
    }

    /// Reads the variables `vrs` of `kind` (`None`: a type no variable has) into `values`,
    /// converted to the caller's type.
    pub fn get_values<T>(
        &self,
        kind: Option<ValueKind>,
        vrs: &[u32],
        values: &mut [T],
        convert: impl Fn(f64) -> T,
    ) -> Result<Status, Refusal> {
        for (&vr, value) in vrs.iter().zip(values) {
            *value = convert(self.core.get(vr, Self::kind_of(kind, vr)?)?);
        }
        Ok(Status::Ok)
    }

    /// Sets the variables `vrs` of `kind` (`None`: a type no variable has) from `values`.
    pub fn set_values<T: Copy>(
        &mut self,
        kind: Option<ValueKind>,
        vrs: &[u32],
        values: &[T],
        convert: impl Fn(T) -> f64,
    ) -> Result<Status, Refusal> {
        for (&vr, &value) in vrs.iter().zip(values) {
            self.core
                .set(vr, Self::kind_of(kind, vr)?, convert(value))?;
        }
        Ok(Status::Ok)
    }

    fn kind_of(kind: Option<ValueKind>, vr: u32) -> Result<ValueKind, Refusal> {
        kind.ok_or(Refusal::NoVariableOfType(vr))
    }

    /// Logs a message of `status` in the category of that status.
    pub fn log(&self, status: Status, message: &str) {
        self.logger
            .log(status, Category::of_status(status), message);
    }

    /// Logs an event (category `logEvents`).
    pub fn event(&self, message: &str) {
        self.logger.log(Status::Ok, Category::Events, message);
    }
}

/// Runs `f`, turning a panic into `Err` with the panic's message and place, so that no
/// panic unwinds into the importer's C code. The message reaches the importer through its
/// logger; the default hook's stderr output and backtrace (symbolizing one costs the
/// process ~100 MB of debug information) are no business of a library inside somebody
/// else's simulator, so the first call installs a hook that, inside `guarded`, only notes
/// where the panic happened (and elsewhere defers to the hook it replaced).
pub fn guarded<R>(f: impl FnOnce() -> R) -> Result<R, Panic> {
    static QUIET: std::sync::Once = std::sync::Once::new();
    QUIET.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if GUARDED.with(|g| g.get()) {
                let place = info
                    .location()
                    .map(|l| format!("{}:{}", l.file(), l.line()));
                PANIC_PLACE.with(|p| p.replace(place));
            } else {
                previous(info);
            }
        }))
    });
    let outer = GUARDED.with(|g| g.replace(true));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    GUARDED.with(|g| g.set(outer));
    result.map_err(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        Panic {
            message,
            place: PANIC_PLACE.with(|p| p.take()),
        }
    })
}

thread_local! {
    /// Whether this thread runs inside [`guarded`].
    static GUARDED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    /// Where the last guarded panic of this thread happened, for [`guarded`]'s message.
    static PANIC_PLACE: std::cell::RefCell<Option<String>> =
        const { std::cell::RefCell::new(None) };
}

/// Longest communication step, s. A doStep must return in bounded time: at the Fig. 7
/// settings one simulated second costs about 2 ms of wall time, so 100 s is a fraction of
/// a second, while a 1000 s or 1e300 s step (no stop time to refuse it) would hold the
/// master for seconds or forever. Neither standard has an attribute for it, so it is
/// documented in the README and named in the error.
pub const MAX_COMMUNICATION_STEP: f64 = 100.0;

/// Rounding an importer may accumulate when it adds up step sizes: 1e-9 relative.
fn time_slack(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vr(name: &str) -> u32 {
        variables::by_name(name).unwrap().value_reference
    }

    #[test]
    fn refuses_values_outside_the_declared_range_naming_the_variable() {
        let mut instance = Instance::new(Configuration::default());
        let error = instance
            .set(vr("x.mass"), ValueKind::Real, f64::NAN)
            .unwrap_err()
            .to_string();
        assert!(error.contains("x.mass"), "{error}");
        let error = instance
            .set(vr("x.ref"), ValueKind::Real, f64::INFINITY)
            .unwrap_err()
            .to_string();
        assert!(error.contains("x.ref"), "{error}");
        assert!(instance
            .set(vr("x.position"), ValueKind::Real, 0.0)
            .is_err());
    }

    #[test]
    fn parameters_are_fixed_after_initialization_but_inputs_are_not() {
        let mut instance = Instance::new(Configuration::default());
        instance.set(vr("x.mass"), ValueKind::Real, 3.15).unwrap();
        instance.exit_initialization().unwrap();
        instance.state = State::StepMode;
        assert!(instance.set(vr("x.mass"), ValueKind::Real, 2.0).is_err());
        instance.set(vr("x.ref"), ValueKind::Real, 1e-3).unwrap();
        assert_eq!(instance.get(vr("x.mass"), ValueKind::Real), Ok(3.15));
    }

    #[test]
    fn step_past_stop_time_and_non_positive_steps_are_refused() {
        let mut instance = Instance::new(Configuration::default());
        instance
            .setup_experiment(Experiment {
                start: 0.0,
                stop: Some(0.01),
                tolerance: None,
            })
            .unwrap();
        instance.exit_initialization().unwrap();
        assert!(instance.do_step(0.0, 0.0).is_err());
        assert!(instance.do_step(0.0, -1e-3).is_err());
        assert!(instance.do_step(0.0, 0.02).is_err());
        instance.do_step(0.0, 0.01).unwrap();
        assert!(instance.do_step(0.0, 1e-3).is_err(), "time is now 0.01");
    }

    #[test]
    fn a_variable_is_read_only_as_its_own_type() {
        let instance = Instance::new(Configuration::default());
        let error = instance
            .get(vr("x.position"), ValueKind::Integer)
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("x.position") && error.contains("Real"),
            "{error}"
        );
    }

    #[test]
    fn input_derivatives_extrapolate_the_inputs_over_a_step() {
        let mut instance = Instance::new(Configuration::default());
        instance.set(vr("x.load"), ValueKind::Real, 4.0).unwrap();
        instance.set_input_derivative(vr("x.load"), 1, 2.0).unwrap();
        assert!(instance.set_input_derivative(vr("x.load"), 2, 1.0).is_err());
        assert!(instance.set_input_derivative(vr("x.mass"), 1, 1.0).is_err());
        let signal = StepInputs {
            t0: 1.0,
            at_t0: instance.inputs,
            derivatives: instance.input_derivatives,
        };
        assert_eq!(signal.at(1.0).axes[0].load, 4.0);
        assert_eq!(signal.at(1.25).axes[0].load, 4.5);
        assert_eq!(signal.at(1.25).axes[1].load, 0.0);
    }

    #[test]
    fn a_panic_becomes_an_error_message() {
        let result: Result<(), Panic> = guarded(|| panic!("boom {}", 42));
        let message = result.unwrap_err().to_string();
        assert!(
            message.starts_with("internal error at src/fmi/mod.rs:"),
            "{message}"
        );
        assert!(message.ends_with(": boom 42"), "{message}");
        assert_eq!(guarded(|| 7), Ok(7));
    }

    #[test]
    fn unknown_log_category_is_named() {
        let mut logger = Logger::new(None, true);
        let error = logger
            .set_debug_logging(true, &["logNothing".to_string()])
            .unwrap_err()
            .to_string();
        assert!(error.contains("logNothing"));
        logger
            .set_debug_logging(true, &["logEvents".to_string()])
            .unwrap();
    }
}
