//! The FMI 3.0 Model Exchange functions: the master integrates the continuous states
//! and handles the events; each call only checks its arguments and state and hands them
//! to `crate::fmi::exchange` (the physics stays in the model and the event solver).

use super::*;

/// [`call_of`] for model exchange.
pub(super) unsafe fn me_call(
    instance: fmi3Instance,
    name: &str,
    allowed: &'static [State],
    body: impl FnOnce(&mut Component) -> Result<Status, Refusal>,
) -> fmi3Status {
    call_of(instance, name, Interface::ModelExchange, allowed, body)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    me_call(
        instance,
        "fmi3EnterContinuousTimeMode",
        EVENT,
        |component| {
            component.core.state = ContinuousTimeMode;
            Ok(Status::Ok)
        },
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    me_call(instance, "fmi3CompletedIntegratorStep", CONTINUOUS, |_| {
        non_null(enterEventMode, "enterEventMode")?;
        non_null(terminateSimulation, "terminateSimulation")?;
        // Every switch is a state or time event: a completed step never needs one.
        *enterEventMode = false;
        *terminateSimulation = false;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    me_call(instance, "fmi3SetTime", TIME, |component| {
        component.core.set_time(time)?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *const fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    me_call(
        instance,
        "fmi3SetContinuousStates",
        CONTINUOUS,
        |component| {
            let x = slice(continuousStates, nContinuousStates, "continuousStates")?;
            component.core.set_continuous_states(x)?;
            Ok(Status::Ok)
        },
    )
}

/// A model-exchange getter of `n` values into `values` (argument `what`).
unsafe fn me_get(
    instance: fmi3Instance,
    name: &str,
    allowed: &'static [State],
    values: *mut fmi3Float64,
    n: usize,
    what: &str,
    get: impl FnOnce(&Instance, &mut [f64]) -> Result<(), Refusal>,
) -> fmi3Status {
    me_call(instance, name, allowed, |component| {
        get(&component.core, slice_mut(values, n, what)?)?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    me_get(
        instance,
        "fmi3GetContinuousStateDerivatives",
        MODEL,
        derivatives,
        nContinuousStates,
        "derivatives",
        Instance::derivatives,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    eventIndicators: *mut fmi3Float64,
    nEventIndicators: usize,
) -> fmi3Status {
    me_get(
        instance,
        "fmi3GetEventIndicators",
        MODEL,
        eventIndicators,
        nEventIndicators,
        "eventIndicators",
        Instance::event_indicators,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    me_get(
        instance,
        "fmi3GetContinuousStates",
        MODEL,
        continuousStates,
        nContinuousStates,
        "continuousStates",
        Instance::continuous_states,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    me_get(
        instance,
        "fmi3GetNominalsOfContinuousStates",
        NOMINALS,
        nominals,
        nContinuousStates,
        "nominals",
        Instance::nominals,
    )
}

/// A count of the model-exchange interface into `n` (argument `what`).
unsafe fn me_count(
    instance: fmi3Instance,
    name: &str,
    n: *mut usize,
    what: &str,
    count: usize,
) -> fmi3Status {
    me_call(instance, name, NOMINALS, |_| {
        non_null(n, what)?;
        *n = count;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    nEventIndicators: *mut usize,
) -> fmi3Status {
    me_count(
        instance,
        "fmi3GetNumberOfEventIndicators",
        nEventIndicators,
        "nEventIndicators",
        crate::model::wrist::INDICATORS,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    nContinuousStates: *mut usize,
) -> fmi3Status {
    me_count(
        instance,
        "fmi3GetNumberOfContinuousStates",
        nContinuousStates,
        "nContinuousStates",
        crate::model::wrist::STATES,
    )
}
