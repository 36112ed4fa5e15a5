//! The FMI 2.0 C ABI: every function of `fmi2Functions.h`, co-simulation and model
//! exchange from one binary (the instance's `fmuType` decides which).
//!
//! Each function checks the FMI 2.0 state machine of its interface (section 4.2.4 of the
//! standard for co-simulation, section 3.2.3 for model exchange) and that it belongs to
//! the instance's interface, translates its arguments onto [`crate::fmi::Instance`] and
//! catches every panic. No physics here.

#![allow(
    non_snake_case,
    non_camel_case_types,
    non_upper_case_globals,
    clippy::missing_safety_doc
)]

mod exchange;
use exchange::me_call;

use std::ffi::{c_char, c_int, c_uint, c_void};

use crate::ffi::{c_string, non_null, slice, slice_mut, string, SavedStates};
use crate::fmi::Refusal;
use crate::fmi::{
    guarded, model_description, resources, snapshot, Component, Experiment, Instance, Interface,
    LogSink, Logger, State, Status,
};
use crate::variables::ValueKind;

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2String = *const c_char;
pub type fmi2Byte = c_char;
pub type fmi2Status = c_int;
pub type fmi2Type = c_int;
pub type fmi2StatusKind = c_int;

pub const fmi2OK: fmi2Status = 0;
pub const fmi2Warning: fmi2Status = 1;
pub const fmi2Discard: fmi2Status = 2;
pub const fmi2Error: fmi2Status = 3;
pub const fmi2Fatal: fmi2Status = 4;
pub const fmi2ModelExchange: fmi2Type = 0;
pub const fmi2CoSimulation: fmi2Type = 1;
const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
const fmi2Terminated: fmi2StatusKind = 3;

pub type fmi2CallbackLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);

#[repr(C)]
pub struct fmi2CallbackFunctions {
    pub logger: Option<fmi2CallbackLogger>,
    pub allocateMemory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub freeMemory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub stepFinished: Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

#[repr(C)]
pub struct fmi2EventInfo {
    pub newDiscreteStatesNeeded: fmi2Boolean,
    pub terminateSimulation: fmi2Boolean,
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    pub nextEventTimeDefined: fmi2Boolean,
    pub nextEventTime: fmi2Real,
}

fn code(status: Status) -> fmi2Status {
    match status {
        Status::Ok => fmi2OK,
        Status::Warning => fmi2Warning,
        Status::Discard => fmi2Discard,
        Status::Error => fmi2Error,
        Status::Fatal => fmi2Fatal,
    }
}

// States in which each group of calls is allowed: the common sets, and FMI 2.0's own ones.
use crate::fmi::allowed::{
    ANY, CONTINUOUS, EVENT, GET, INIT, MODEL, SET, SETUP, STEP, TERMINATE, TIME,
};
use State::{ContinuousTimeMode, EventMode, InitializationMode, StepMode, Terminated};
/// fmi2Get*Status (section 4.2.4).
const STATUS: &[State] = &[StepMode, Terminated];
/// fmi2GetDerivatives (section 3.2.3): not in Initialization Mode, unlike the states and
/// the event indicators.
const DERIVATIVES: &[State] = &[EventMode, ContinuousTimeMode, Terminated, State::Error];
/// fmi2GetNominalsOfContinuousStates (section 3.2.3): from instantiation on, but not in
/// Initialization Mode.
const STATE_NOMINALS: &[State] = &[
    State::Instantiated,
    EventMode,
    ContinuousTimeMode,
    Terminated,
    State::Error,
];
/// Calls of capabilities this FMU does not offer: allowed nowhere.
const NEVER: &[State] = &[];

/// [`crate::ffi::call`] with this standard's status codes.
unsafe fn call(
    c: fmi2Component,
    name: &str,
    allowed: &'static [State],
    body: impl FnOnce(&mut Component) -> Result<Status, Refusal>,
) -> fmi2Status {
    code(crate::ffi::call(c, name, allowed, body))
}

/// [`call`] of a function of one interface only: on an instance of the other, Error.
unsafe fn call_of(
    c: fmi2Component,
    name: &str,
    interface: Interface,
    allowed: &'static [State],
    body: impl FnOnce(&mut Component) -> Result<Status, Refusal>,
) -> fmi2Status {
    call(c, name, allowed, |component| {
        component.check_interface(name, interface)?;
        body(component)
    })
}

/// Calls of capabilities this FMU does not offer (output derivatives).
unsafe fn unsupported(c: fmi2Component, name: &str, what: &str) -> fmi2Status {
    call(c, name, ANY, |_| {
        Err(Refusal::Unsupported {
            what: what.to_string(),
            offered: "co-simulation and model exchange without it",
        })
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call(c, "fmi2SetDebugLogging", ANY, |component| {
        let names = slice(categories, nCategories, "categories")?
            .iter()
            .map(|&p| string(p).ok_or(Refusal::NullCategory))
            .collect::<Result<Vec<_>, _>>()?;
        component
            .logger
            .set_debug_logging(loggingOn != 0, &names)
            .map(|()| Status::Ok)
    })
}

/// The importer's logger as a sink: instance name and environment pointer handed back,
/// the message passed as `%s` argument so that `%` in it is printed, not interpreted.
fn sink(logger: fmi2CallbackLogger, environment: fmi2ComponentEnvironment, name: &str) -> LogSink {
    let name = c_string(name);
    Box::new(move |status, category, message| {
        let category = c_string(category);
        let message = c_string(message);
        unsafe {
            logger(
                environment,
                name.as_ptr(),
                code(status),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    guarded(|| {
        let functions = functions.as_ref()?;
        let name = string(instanceName).unwrap_or_default();
        let logger = Logger::new(
            functions
                .logger
                .map(|l| sink(l, functions.componentEnvironment, &name)),
            loggingOn != 0,
        );
        // Messages of a failed instantiation are logged whether or not logging is on: the
        // importer has no instance to ask.
        let fail = |message: String| {
            let mut loud = Logger::new(
                functions
                    .logger
                    .map(|l| sink(l, functions.componentEnvironment, &name)),
                true,
            );
            let _ = loud.set_debug_logging(true, &[]);
            loud.log(
                Status::Error,
                crate::fmi::Category::StatusError,
                &format!("fmi2Instantiate: {message}"),
            );
            None
        };
        if instanceName.is_null() {
            return fail("instanceName is NULL".into());
        }
        let interface = match fmuType {
            fmi2CoSimulation => Interface::CoSimulation,
            fmi2ModelExchange => Interface::ModelExchange,
            _ => {
                return fail(format!(
                    "fmuType {fmuType}: this FMU offers fmi2ModelExchange (0) and fmi2CoSimulation (1)"
                ))
            }
        };
        let token = string(fmuGUID).unwrap_or_default();
        if token != model_description::guid() {
            return fail(format!(
                "GUID \"{token}\" does not match this FMU's {}: the model description and the binary are of different builds",
                model_description::guid()
            ));
        }
        let folder = string(fmuResourceLocation).and_then(|uri| resources::folder_of_uri(&uri));
        let base = match resources::base_configuration(folder.as_deref()) {
            Ok(base) => base,
            Err(error) => return fail(error.to_string()),
        };
        let component = Component {
            name: name.clone(),
            logger,
            core: match interface {
                Interface::CoSimulation => Instance::new(base),
                Interface::ModelExchange => Instance::model_exchange(base),
            },
        };
        component.event(&format!(
            "fmi2Instantiate: instance \"{name}\" created for {interface:?}"
        ));
        Some(Box::into_raw(Box::new(component)).cast::<c_void>())
    })
    .ok()
    .flatten()
    .unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = guarded(|| drop(Box::from_raw(c.cast::<Component>())));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetupExperiment", SETUP, |component| {
        component.core.setup_experiment(Experiment {
            start: startTime,
            stop: (stopTimeDefined != 0).then_some(stopTime),
            tolerance: (toleranceDefined != 0).then_some(tolerance),
        })?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2EnterInitializationMode", SETUP, |component| {
        component.core.state = InitializationMode;
        component.event("fmi2EnterInitializationMode");
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2ExitInitializationMode", INIT, |component| {
        component.core.exit_initialization()?;
        // Model exchange goes on in Event Mode (the initial event), co-simulation steps.
        component.core.state = match component.core.interface {
            Interface::CoSimulation => StepMode,
            Interface::ModelExchange => EventMode,
        };
        component.event("fmi2ExitInitializationMode");
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Terminate", TERMINATE, |component| {
        component.core.state = Terminated;
        component.event("fmi2Terminate");
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Reset", ANY, |component| {
        component.core.reset();
        component.event("fmi2Reset");
        Ok(Status::Ok)
    })
}

/// Gets values of `kind` into `value` through the core, converted by `convert`.
unsafe fn get<T>(
    c: fmi2Component,
    name: &str,
    kind: Option<ValueKind>,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    convert: impl Fn(f64) -> T,
) -> fmi2Status {
    call(c, name, GET, |component| {
        let vrs = slice(vr, nvr, "vr")?;
        let values = slice_mut(value, nvr, "value")?;
        component.get_values(kind, vrs, values, convert)
    })
}

/// Sets values of `kind` from `value` through the core.
unsafe fn set<T: Copy>(
    c: fmi2Component,
    name: &str,
    kind: Option<ValueKind>,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    convert: impl Fn(T) -> f64,
) -> fmi2Status {
    call(c, name, SET, |component| {
        let vrs = slice(vr, nvr, "vr")?;
        let values = slice(value, nvr, "value")?;
        component.set_values(kind, vrs, values, convert)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    get(
        c,
        "fmi2GetReal",
        Some(ValueKind::Real),
        vr,
        nvr,
        value,
        |v| v,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    get(
        c,
        "fmi2GetInteger",
        Some(ValueKind::Integer),
        vr,
        nvr,
        value,
        |v| v as fmi2Integer,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    get(c, "fmi2GetBoolean", None, vr, nvr, value, |_| 0)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    get(c, "fmi2GetString", None, vr, nvr, value, |_| {
        std::ptr::null()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    set(
        c,
        "fmi2SetReal",
        Some(ValueKind::Real),
        vr,
        nvr,
        value,
        |v| v,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    set(
        c,
        "fmi2SetInteger",
        Some(ValueKind::Integer),
        vr,
        nvr,
        value,
        f64::from,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    set(c, "fmi2SetBoolean", None, vr, nvr, value, f64::from)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    set(c, "fmi2SetString", None, vr, nvr, value, |_| f64::NAN)
}

/// The FMU states of this layer (see [`SavedStates`]).
const STATES: SavedStates = SavedStates {
    tag: 0x5657_4649_3253_5441,
    name: "FMUstate",
};

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2GetFMUstate", ANY, |component| {
        STATES.store(FMUstate, component.core.clone())?;
        component.event("fmi2GetFMUstate");
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    call(c, "fmi2SetFMUstate", ANY, |component| {
        component.core = STATES.saved(FMUstate)?.clone();
        component.event("fmi2SetFMUstate");
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2FreeFMUstate", ANY, |_| {
        STATES.free(FMUstate)?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    call(c, "fmi2SerializedFMUstateSize", ANY, |_| {
        non_null(size, "size")?;
        *size = STATES.serialized_size(FMUstate)?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    call(c, "fmi2SerializeFMUstate", ANY, |_| {
        STATES.serialize_into(
            FMUstate,
            serializedState.cast::<u8>(),
            size,
            "fmi2SerializedFMUstateSize",
        )?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2DeSerializeFMUstate", ANY, |_| {
        let bytes = slice(serializedState.cast::<u8>(), size, "serializedState")?;
        STATES.store(FMUstate, snapshot::from_bytes(bytes)?)?;
        Ok(Status::Ok)
    })
}

/// Model exchange only (`providesDirectionalDerivative` of `<ModelExchange>`), in the
/// states of section 3.2.3: Initialization, Event and Continuous-Time Mode, after
/// termination and after an error.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    me_call(c, "fmi2GetDirectionalDerivative", MODEL, |component| {
        component.core.directional_derivative(
            slice(vUnknown_ref, nUnknown, "vUnknown_ref")?,
            slice(vKnown_ref, nKnown, "vKnown_ref")?,
            slice(dvKnown, nKnown, "dvKnown")?,
            slice_mut(dvUnknown, nUnknown, "dvUnknown")?,
        )?;
        Ok(Status::Ok)
    })
}

// ------------------------------------------------------------------------ co-simulation

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    call_of(
        c,
        "fmi2SetRealInputDerivatives",
        Interface::CoSimulation,
        SET,
        |component| {
            let vrs = slice(vr, nvr, "vr")?;
            let orders = slice(order, nvr, "order")?;
            let values = slice(value, nvr, "value")?;
            for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
                component.core.set_input_derivative(vr, order, value)?;
            }
            Ok(Status::Ok)
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsupported(
        c,
        "fmi2GetRealOutputDerivatives",
        "output derivatives (maxOutputDerivativeOrder = 0)",
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    call_of(
        c,
        "fmi2DoStep",
        Interface::CoSimulation,
        STEP,
        |component| {
            component
                .core
                .do_step(currentCommunicationPoint, communicationStepSize)?;
            Ok(Status::Ok)
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2CancelStep", NEVER, |_| Ok(Status::Ok))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    call_of(c, "fmi2GetStatus", Interface::CoSimulation, STATUS, |_| {
        Err(Refusal::NoPendingStep)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    call_of(
        c,
        "fmi2GetRealStatus",
        Interface::CoSimulation,
        STATUS,
        |component| {
            non_null(value, "value")?;
            if s != fmi2LastSuccessfulTime {
                return Err(Refusal::NoStatusValue {
                    kind: s,
                    of: "Real",
                });
            }
            *value = component.core.time();
            Ok(Status::Ok)
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    call_of(
        c,
        "fmi2GetIntegerStatus",
        Interface::CoSimulation,
        STATUS,
        |_| {
            Err(Refusal::NoStatusValue {
                kind: s,
                of: "Integer",
            })
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call_of(
        c,
        "fmi2GetBooleanStatus",
        Interface::CoSimulation,
        STATUS,
        |_| {
            non_null(value, "value")?;
            if s != fmi2Terminated {
                return Err(Refusal::NoStatusValue {
                    kind: s,
                    of: "Boolean",
                });
            }
            // The wrist never asks to end the simulation.
            *value = 0;
            Ok(Status::Ok)
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    call_of(
        c,
        "fmi2GetStringStatus",
        Interface::CoSimulation,
        STATUS,
        |_| {
            Err(Refusal::NoStatusValue {
                kind: s,
                of: "String",
            })
        },
    )
}
