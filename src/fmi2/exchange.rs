//! The FMI 2.0 Model Exchange functions: the master integrates the continuous states
//! and handles the events; each call only checks its arguments and state and hands them
//! to `crate::fmi::exchange` (the physics stays in the model and the event solver).

use super::*;

/// [`call_of`] for model exchange.
pub(super) unsafe fn me_call(
    c: fmi2Component,
    name: &str,
    allowed: &'static [State],
    body: impl FnOnce(&mut Component) -> Result<Status, Refusal>,
) -> fmi2Status {
    call_of(c, name, Interface::ModelExchange, allowed, body)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    me_call(c, "fmi2EnterEventMode", CONTINUOUS, |component| {
        component.core.state = EventMode;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    me_call(c, "fmi2NewDiscreteStates", EVENT, |component| {
        non_null(eventInfo, "eventInfo")?;
        let update = component.core.update_discrete_states()?;
        let info = &mut *eventInfo;
        info.newDiscreteStatesNeeded = update.again.into();
        info.terminateSimulation = 0;
        info.nominalsOfContinuousStatesChanged = 0;
        info.valuesOfContinuousStatesChanged = update.states_changed.into();
        info.nextEventTimeDefined = update.next_event.is_finite().into();
        info.nextEventTime = if update.next_event.is_finite() {
            update.next_event
        } else {
            0.0
        };
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    me_call(c, "fmi2EnterContinuousTimeMode", EVENT, |component| {
        component.core.state = ContinuousTimeMode;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    me_call(c, "fmi2CompletedIntegratorStep", CONTINUOUS, |_| {
        non_null(enterEventMode, "enterEventMode")?;
        non_null(terminateSimulation, "terminateSimulation")?;
        // Every switch is a state or time event: a completed step never needs one.
        *enterEventMode = 0;
        *terminateSimulation = 0;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    me_call(c, "fmi2SetTime", TIME, |component| {
        component.core.set_time(time)?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    me_call(c, "fmi2SetContinuousStates", CONTINUOUS, |component| {
        component.core.set_continuous_states(slice(x, nx, "x")?)?;
        Ok(Status::Ok)
    })
}

/// A model-exchange getter of `n` values into `values` (argument `what`).
unsafe fn me_get(
    c: fmi2Component,
    name: &str,
    allowed: &'static [State],
    values: *mut fmi2Real,
    n: usize,
    what: &str,
    get: impl FnOnce(&Instance, &mut [f64]) -> Result<(), Refusal>,
) -> fmi2Status {
    me_call(c, name, allowed, |component| {
        get(&component.core, slice_mut(values, n, what)?)?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    me_get(
        c,
        "fmi2GetDerivatives",
        DERIVATIVES,
        derivatives,
        nx,
        "derivatives",
        Instance::derivatives,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    me_get(
        c,
        "fmi2GetEventIndicators",
        MODEL,
        eventIndicators,
        ni,
        "eventIndicators",
        Instance::event_indicators,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    me_get(
        c,
        "fmi2GetContinuousStates",
        MODEL,
        x,
        nx,
        "x",
        Instance::continuous_states,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    me_get(
        c,
        "fmi2GetNominalsOfContinuousStates",
        STATE_NOMINALS,
        x_nominal,
        nx,
        "x_nominal",
        Instance::nominals,
    )
}
