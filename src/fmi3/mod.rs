//! The FMI 3.0 C ABI: every function of `fmi3Functions.h`; co-simulation without event
//! mode and model exchange are offered (the instantiation function decides which);
//! scheduled execution, clocks and the other types' getters and setters return Error with
//! a log message.
//!
//! Each function checks the FMI 3.0 state machine of its interface (section 4.2 of the
//! standard for co-simulation, with `hasEventMode = false`, so Initialization Mode leads
//! straight to Step Mode; section 3.2 for model exchange) and that it belongs to the
//! instance's interface, translates its arguments onto [`crate::fmi::Instance`] and
//! catches every panic. No physics here.

#![allow(
    non_snake_case,
    non_camel_case_types,
    non_upper_case_globals,
    clippy::missing_safety_doc,
    clippy::too_many_arguments
)]

use std::ffi::{c_char, c_void};

use crate::ffi::{c_string, non_null, slice, slice_mut, string, SavedStates};
use crate::fmi::Refusal;
use crate::fmi::{
    guarded, model_description, resources, snapshot, Component, Experiment, Instance, Interface,
    LogSink, Logger, State, Status,
};
use crate::variables::ValueKind;

mod exchange;
use exchange::me_call;
pub mod states;
pub mod types;
pub mod values;

pub use states::*;
pub use types::*;
pub use values::*;

fn code(status: Status) -> fmi3Status {
    match status {
        Status::Ok => fmi3OK,
        Status::Warning => fmi3Warning,
        Status::Discard => fmi3Discard,
        Status::Error => fmi3Error,
        Status::Fatal => fmi3Fatal,
    }
}

// States in which each group of calls is allowed.
use crate::fmi::allowed::{
    ANY, CONTINUOUS, EVENT, GET, INIT, MODEL, NOMINALS, SET, SETUP, STEP, TERMINATE, TIME,
};
use State::{ContinuousTimeMode, EventMode, InitializationMode, StepMode, Terminated};
/// fmi3GetDirectionalDerivative of model exchange (section 3.2): Initialization, Event and
/// Continuous-Time Mode, and after termination.
const DIRECTIONAL: &[State] = &[
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
];

/// [`crate::ffi::call`] with this standard's status codes.
unsafe fn call(
    instance: fmi3Instance,
    name: &str,
    allowed: &'static [State],
    body: impl FnOnce(&mut Component) -> Result<Status, Refusal>,
) -> fmi3Status {
    code(crate::ffi::call(instance, name, allowed, body))
}

/// [`call`] of a function of one interface only: on an instance of the other, Error.
unsafe fn call_of(
    instance: fmi3Instance,
    name: &str,
    interface: Interface,
    allowed: &'static [State],
    body: impl FnOnce(&mut Component) -> Result<Status, Refusal>,
) -> fmi3Status {
    call(instance, name, allowed, |component| {
        component.check_interface(name, interface)?;
        body(component)
    })
}

/// Calls of capabilities this FMU does not offer.
unsafe fn unsupported(instance: fmi3Instance, name: &str, what: &str) -> fmi3Status {
    call(instance, name, ANY, |_| {
        Err(Refusal::Unsupported {
            what: what.to_string(),
            offered: "co-simulation without event mode and model exchange only",
        })
    })
}

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    call(instance, "fmi3SetDebugLogging", ANY, |component| {
        let names = slice(categories, nCategories, "categories")?
            .iter()
            .map(|&p| string(p).ok_or(Refusal::NullCategory))
            .collect::<Result<Vec<_>, _>>()?;
        component
            .logger
            .set_debug_logging(loggingOn, &names)
            .map(|()| Status::Ok)
    })
}

/// The importer's logger as a sink, with the environment pointer handed back.
fn sink(logger: fmi3LogMessageCallback, environment: fmi3InstanceEnvironment) -> LogSink {
    Box::new(move |status, category, message| {
        let category = c_string(category);
        let message = c_string(message);
        unsafe {
            logger(
                environment,
                code(status),
                category.as_ptr(),
                message.as_ptr(),
            )
        }
    })
}

/// Logs the failure of an instantiation (whether or not logging is on: the importer has
/// no instance to ask) and returns NULL.
fn failed(
    logger: Option<fmi3LogMessageCallback>,
    environment: fmi3InstanceEnvironment,
    call: &str,
    message: &str,
) -> fmi3Instance {
    let loud = Logger::new(logger.map(|l| sink(l, environment)), true);
    loud.log(
        Status::Error,
        crate::fmi::Category::StatusError,
        &format!("{call}: {message}"),
    );
    std::ptr::null_mut()
}

/// The resources folder of an FMI 3.0 `resourcePath` (a path, usually with a trailing
/// separator; a `file:` URI is accepted too).
fn resource_folder(path: Option<String>) -> Option<std::path::PathBuf> {
    let path = path?;
    if path.starts_with("file:") {
        return resources::folder_of_uri(&path);
    }
    Some(std::path::PathBuf::from(path))
}

/// What both instantiation functions do: check the name and the token, read the
/// resources, and make an instance of `interface`, or log why not and return NULL.
#[allow(clippy::too_many_arguments)]
unsafe fn instantiate(
    call: &str,
    interface: Interface,
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    let fail = |message: String| failed(logMessage, instanceEnvironment, call, &message);
    let Some(name) = string(instanceName) else {
        return fail("instanceName is NULL".into());
    };
    let token = string(instantiationToken).unwrap_or_default();
    if token != model_description::guid() {
        return fail(format!(
            "instantiationToken \"{token}\" does not match this FMU's {}: the model description and the binary are of different builds",
            model_description::guid()
        ));
    }
    let folder = resource_folder(string(resourcePath));
    let base = match resources::base_configuration(folder.as_deref()) {
        Ok(base) => base,
        Err(error) => return fail(error.to_string()),
    };
    let component = Component {
        name: name.clone(),
        logger: Logger::new(logMessage.map(|l| sink(l, instanceEnvironment)), loggingOn),
        core: match interface {
            Interface::CoSimulation => Instance::new(base),
            Interface::ModelExchange => Instance::model_exchange(base),
        },
    };
    component.event(&format!("{call}: instance \"{name}\" created"));
    Box::into_raw(Box::new(component)).cast::<c_void>()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    guarded(|| {
        instantiate(
            "fmi3InstantiateModelExchange",
            Interface::ModelExchange,
            instanceName,
            instantiationToken,
            resourcePath,
            loggingOn,
            instanceEnvironment,
            logMessage,
        )
    })
    .unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<fmi3LogMessageCallback>,
    _clockUpdate: Option<fmi3ClockUpdateCallback>,
    _lockPreemption: Option<fmi3LockPreemptionCallback>,
    _unlockPreemption: Option<fmi3UnlockPreemptionCallback>,
) -> fmi3Instance {
    guarded(|| {
        failed(
            logMessage,
            instanceEnvironment,
            "fmi3InstantiateScheduledExecution",
            "this FMU offers co-simulation and model exchange only",
        )
    })
    .unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    _nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<fmi3LogMessageCallback>,
    _intermediateUpdate: Option<fmi3IntermediateUpdateCallback>,
) -> fmi3Instance {
    const CALL: &str = "fmi3InstantiateCoSimulation";
    guarded(|| {
        if eventModeUsed {
            return failed(
                logMessage,
                instanceEnvironment,
                CALL,
                "eventModeUsed: this FMU has no event mode (hasEventMode = false)",
            );
        }
        instantiate(
            CALL,
            Interface::CoSimulation,
            instanceName,
            instantiationToken,
            resourcePath,
            loggingOn,
            instanceEnvironment,
            logMessage,
        )
    })
    .unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    if instance.is_null() {
        return;
    }
    let _ = guarded(|| drop(Box::from_raw(instance.cast::<Component>())));
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    call(
        instance,
        "fmi3EnterInitializationMode",
        SETUP,
        |component| {
            component.core.setup_experiment(Experiment {
                start: startTime,
                stop: stopTimeDefined.then_some(stopTime),
                tolerance: toleranceDefined.then_some(tolerance),
            })?;
            component.core.state = InitializationMode;
            component.event("fmi3EnterInitializationMode");
            Ok(Status::Ok)
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    call(instance, "fmi3ExitInitializationMode", INIT, |component| {
        component.core.exit_initialization()?;
        // Model exchange goes on in Event Mode (the initial event), co-simulation steps.
        component.core.state = match component.core.interface {
            Interface::CoSimulation => StepMode,
            Interface::ModelExchange => EventMode,
        };
        component.event("fmi3ExitInitializationMode");
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    // Co-simulation has no event mode here: only model exchange enters it.
    me_call(instance, "fmi3EnterEventMode", CONTINUOUS, |component| {
        component.core.state = EventMode;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    call(instance, "fmi3Terminate", TERMINATE, |component| {
        component.core.state = Terminated;
        component.event("fmi3Terminate");
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    call(instance, "fmi3Reset", ANY, |component| {
        component.core.reset();
        component.event("fmi3Reset");
        Ok(Status::Ok)
    })
}

/// Model exchange only (`providesDirectionalDerivative` of `<ModelExchange>`).
#[no_mangle]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    nUnknowns: usize,
    knowns: *const fmi3ValueReference,
    nKnowns: usize,
    seed: *const fmi3Float64,
    nSeed: usize,
    sensitivity: *mut fmi3Float64,
    nSensitivity: usize,
) -> fmi3Status {
    let name = "fmi3GetDirectionalDerivative";
    me_call(instance, name, DIRECTIONAL, |component| {
        component.core.directional_derivative(
            slice(unknowns, nUnknowns, "unknowns")?,
            slice(knowns, nKnowns, "knowns")?,
            slice(seed, nSeed, "seed")?,
            slice_mut(sensitivity, nSensitivity, "sensitivity")?,
        )?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _nUnknowns: usize,
    _knowns: *const fmi3ValueReference,
    _nKnowns: usize,
    _seed: *const fmi3Float64,
    _nSeed: usize,
    _sensitivity: *mut fmi3Float64,
    _nSensitivity: usize,
) -> fmi3Status {
    unsupported(instance, "fmi3GetAdjointDerivative", "adjoint derivatives")
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    unsupported(
        instance,
        "fmi3EnterConfigurationMode",
        "configuration mode (there are no structural parameters)",
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    unsupported(
        instance,
        "fmi3ExitConfigurationMode",
        "configuration mode (there are no structural parameters)",
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetIntervalDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _intervals: *mut fmi3Float64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    unsupported(instance, "fmi3GetIntervalDecimal", "clocks")
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetIntervalFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    unsupported(instance, "fmi3GetIntervalFraction", "clocks")
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetShiftDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _shifts: *mut fmi3Float64,
) -> fmi3Status {
    unsupported(instance, "fmi3GetShiftDecimal", "clocks")
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetShiftFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
) -> fmi3Status {
    unsupported(instance, "fmi3GetShiftFraction", "clocks")
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetIntervalDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _intervals: *const fmi3Float64,
) -> fmi3Status {
    unsupported(instance, "fmi3SetIntervalDecimal", "clocks")
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetIntervalFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> fmi3Status {
    unsupported(instance, "fmi3SetIntervalFraction", "clocks")
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetShiftDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _shifts: *const fmi3Float64,
) -> fmi3Status {
    unsupported(instance, "fmi3SetShiftDecimal", "clocks")
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetShiftFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> fmi3Status {
    unsupported(instance, "fmi3SetShiftFraction", "clocks")
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    unsupported(instance, "fmi3EvaluateDiscreteStates", "event mode")
}

#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    me_call(instance, "fmi3UpdateDiscreteStates", EVENT, |component| {
        non_null(discreteStatesNeedUpdate, "discreteStatesNeedUpdate")?;
        non_null(terminateSimulation, "terminateSimulation")?;
        non_null(
            nominalsOfContinuousStatesChanged,
            "nominalsOfContinuousStatesChanged",
        )?;
        non_null(
            valuesOfContinuousStatesChanged,
            "valuesOfContinuousStatesChanged",
        )?;
        non_null(nextEventTimeDefined, "nextEventTimeDefined")?;
        non_null(nextEventTime, "nextEventTime")?;
        let update = component.core.update_discrete_states()?;
        *discreteStatesNeedUpdate = update.again;
        *terminateSimulation = false;
        *nominalsOfContinuousStatesChanged = false;
        *valuesOfContinuousStatesChanged = update.states_changed;
        *nextEventTimeDefined = update.next_event.is_finite();
        *nextEventTime = if update.next_event.is_finite() {
            update.next_event
        } else {
            0.0
        };
        Ok(Status::Ok)
    })
}

// ------------------------------------------------------------------------ co-simulation

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    unsupported(
        instance,
        "fmi3EnterStepMode",
        "event mode (Step Mode follows initialization directly)",
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    _nValues: usize,
) -> fmi3Status {
    unsupported(
        instance,
        "fmi3GetOutputDerivatives",
        "output derivatives (maxOutputDerivativeOrder = 0)",
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    call_of(
        instance,
        "fmi3DoStep",
        Interface::CoSimulation,
        STEP,
        |component| {
            non_null(eventHandlingNeeded, "eventHandlingNeeded")?;
            non_null(terminateSimulation, "terminateSimulation")?;
            non_null(earlyReturn, "earlyReturn")?;
            non_null(lastSuccessfulTime, "lastSuccessfulTime")?;
            let result = component
                .core
                .do_step(currentCommunicationPoint, communicationStepSize);
            *eventHandlingNeeded = false;
            *terminateSimulation = false;
            *earlyReturn = false;
            *lastSuccessfulTime = component.core.time();
            result.map(|()| Status::Ok)
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    _clockReference: fmi3ValueReference,
    _activationTime: fmi3Float64,
) -> fmi3Status {
    unsupported(
        instance,
        "fmi3ActivateModelPartition",
        "scheduled execution",
    )
}
