//! The FMI 3.0 library as a C importer sees it, loaded with `libloading`: every function of
//! `fmi3Functions.h` in every state (legal calls succeed, illegal ones return Error with a
//! message naming the call and the state, none crashes), wrong instantiation token, other
//! interface types, state round trips, resource paths and the logger's environment.
//!
//! Behaviour that lives in the shared core (values, steps, reset, several instances) is
//! tested through FMI 2.0 in `fmi2_c_api/`.

use crate::common;

use crate::state_walk::{self, ALL, S};
use common::fmi3::*;

use std::ffi::{c_char, CString};
use std::sync::OnceLock;

use vibratory_wrist::fmi::model_description::guid;
use vibratory_wrist::variables;

fn fmu() -> &'static Fmu {
    static FMU: OnceLock<Fmu> = OnceLock::new();
    FMU.get_or_init(|| open(&common::fmus("fmi3_c_api").1))
}

const GET: &[S] = &[S::Initialization, S::Step, S::Terminated];
const SET: &[S] = &[S::Instantiated, S::Initialization, S::Step];
const NONE: &[S] = &[];

fn reach(fmu: &Fmu, state: S) -> (Instance, usize) {
    let (c, e) = fmu.instantiate(guid(), &fmu.resources, false);
    assert!(!c.is_null());
    if state == S::Instantiated {
        return (c, e);
    }
    assert_eq!(fmu.enter_initialization(c, Some(10.0)), OK);
    if state == S::Initialization {
        return (c, e);
    }
    assert_eq!(fmu.call0("fmi3ExitInitializationMode", c), OK);
    if state == S::Step {
        return (c, e);
    }
    assert_eq!(fmu.call0("fmi3Terminate", c), OK);
    (c, e)
}

type Call = state_walk::Call<Fmu>;

/// A getter or setter called for no variable (valid in any type).
fn empty_array_call(name: &'static str) -> Call {
    Box::new(move |fmu: &Fmu, c: Instance| {
        let f: unsafe extern "C" fn(Instance, *const u32, usize, V, usize) -> Status =
            fmu.symbol(name);
        let mut buffer = [0u64; 1];
        unsafe { f(c, std::ptr::null(), 0, buffer.as_mut_ptr().cast(), 0) }
    })
}

/// Any function called with zeroed pointer-sized arguments after the instance: for
/// functions this FMU refuses everywhere, before it looks at any argument.
fn refused(name: &'static str) -> Call {
    Box::new(move |fmu: &Fmu, c: Instance| {
        let f: unsafe extern "C" fn(
            Instance,
            usize,
            usize,
            usize,
            usize,
            usize,
            usize,
            usize,
        ) -> Status = fmu.symbol(name);
        unsafe { f(c, 0, 0, 0, 0, 0, 0, 0) }
    })
}

/// Every function of fmi3Functions.h that takes an instance and the states in which FMI
/// 3.0 allows it for a co-simulation FMU without event mode, clocks, structural parameters,
/// dependencies or derivatives (those functions are allowed nowhere).
fn calls() -> Vec<(&'static str, &'static [S], Call)> {
    let mut calls: Vec<(&'static str, &'static [S], Call)> = vec![
        (
            "fmi3SetDebugLogging",
            ALL,
            Box::new(|fmu: &Fmu, c: Instance| {
                let f: unsafe extern "C" fn(Instance, bool, usize, *const *const c_char) -> Status =
                    fmu.symbol("fmi3SetDebugLogging");
                let all = CString::new("logAll").unwrap();
                unsafe { f(c, true, 1, [all.as_ptr()].as_ptr()) }
            }),
        ),
        (
            "fmi3EnterInitializationMode",
            &[S::Instantiated],
            Box::new(|fmu: &Fmu, c: Instance| fmu.enter_initialization(c, Some(1.0))),
        ),
        (
            "fmi3ExitInitializationMode",
            &[S::Initialization],
            Box::new(|fmu: &Fmu, c: Instance| fmu.call0("fmi3ExitInitializationMode", c)),
        ),
        (
            "fmi3Terminate",
            &[S::Step],
            Box::new(|fmu: &Fmu, c: Instance| fmu.call0("fmi3Terminate", c)),
        ),
        (
            "fmi3Reset",
            ALL,
            Box::new(|fmu: &Fmu, c: Instance| fmu.call0("fmi3Reset", c)),
        ),
        (
            "fmi3GetFloat64",
            GET,
            Box::new(|fmu: &Fmu, c: Instance| fmu.get_f64(c, &[vr("x.position"), vr("x.mass")]).0),
        ),
        (
            "fmi3SetFloat64",
            SET,
            Box::new(|fmu: &Fmu, c: Instance| fmu.set_f64(c, &[vr("x.ref")], &[1e-3])),
        ),
        (
            "fmi3DoStep",
            &[S::Step],
            Box::new(|fmu: &Fmu, c: Instance| fmu.do_step(c, 0.0, 1e-3)),
        ),
        (
            "fmi3GetFMUState",
            ALL,
            Box::new(|fmu: &Fmu, c: Instance| with_state(fmu, c, |_, _| OK)),
        ),
        (
            "fmi3FreeFMUState",
            ALL,
            Box::new(|fmu: &Fmu, c: Instance| with_state(fmu, c, |_, _| OK)),
        ),
        (
            "fmi3SetFMUState",
            ALL,
            Box::new(|fmu: &Fmu, c: Instance| {
                with_state(fmu, c, |s, c| {
                    let f: unsafe extern "C" fn(Instance, V) -> Status =
                        fmu.symbol("fmi3SetFMUState");
                    unsafe { f(c, s) }
                })
            }),
        ),
        (
            "fmi3SerializedFMUStateSize",
            ALL,
            Box::new(|fmu: &Fmu, c: Instance| with_state(fmu, c, |s, c| serialize(fmu, c, s).0)),
        ),
        (
            "fmi3SerializeFMUState",
            ALL,
            Box::new(|fmu: &Fmu, c: Instance| with_state(fmu, c, |s, c| serialize(fmu, c, s).0)),
        ),
        (
            "fmi3DeserializeFMUState",
            ALL,
            Box::new(|fmu: &Fmu, c: Instance| {
                with_state(fmu, c, |s, c| {
                    let (status, bytes) = serialize(fmu, c, s);
                    if status != OK {
                        return status;
                    }
                    let f: unsafe extern "C" fn(Instance, *const u8, usize, *mut V) -> Status =
                        fmu.symbol("fmi3DeserializeFMUState");
                    let free: unsafe extern "C" fn(Instance, *mut V) -> Status =
                        fmu.symbol("fmi3FreeFMUState");
                    let mut restored: V = std::ptr::null_mut();
                    let status = unsafe { f(c, bytes.as_ptr(), bytes.len(), &mut restored) };
                    unsafe { free(c, &mut restored) };
                    status
                })
            }),
        ),
        (
            "fmi3GetBinary",
            GET,
            Box::new(|fmu: &Fmu, c: Instance| {
                let f: unsafe extern "C" fn(
                    Instance,
                    *const u32,
                    usize,
                    *mut usize,
                    *mut *const u8,
                    usize,
                ) -> Status = fmu.symbol("fmi3GetBinary");
                unsafe {
                    f(
                        c,
                        std::ptr::null(),
                        0,
                        std::ptr::null_mut(),
                        std::ptr::null_mut(),
                        0,
                    )
                }
            }),
        ),
        (
            "fmi3SetBinary",
            SET,
            Box::new(|fmu: &Fmu, c: Instance| {
                let f: unsafe extern "C" fn(
                    Instance,
                    *const u32,
                    usize,
                    *const usize,
                    *const *const u8,
                    usize,
                ) -> Status = fmu.symbol("fmi3SetBinary");
                unsafe {
                    f(
                        c,
                        std::ptr::null(),
                        0,
                        std::ptr::null(),
                        std::ptr::null(),
                        0,
                    )
                }
            }),
        ),
    ];
    for name in [
        "fmi3GetFloat32",
        "fmi3GetInt8",
        "fmi3GetUInt8",
        "fmi3GetInt16",
        "fmi3GetUInt16",
        "fmi3GetInt32",
        "fmi3GetUInt32",
        "fmi3GetInt64",
        "fmi3GetUInt64",
        "fmi3GetBoolean",
        "fmi3GetString",
    ] {
        calls.push((name, GET, empty_array_call(name)));
    }
    for name in [
        "fmi3SetFloat32",
        "fmi3SetInt8",
        "fmi3SetUInt8",
        "fmi3SetInt16",
        "fmi3SetUInt16",
        "fmi3SetInt32",
        "fmi3SetUInt32",
        "fmi3SetInt64",
        "fmi3SetUInt64",
        "fmi3SetBoolean",
        "fmi3SetString",
    ] {
        calls.push((name, SET, empty_array_call(name)));
    }
    for name in [
        "fmi3EnterEventMode",
        "fmi3GetClock",
        "fmi3SetClock",
        "fmi3GetNumberOfVariableDependencies",
        "fmi3GetVariableDependencies",
        "fmi3GetDirectionalDerivative",
        "fmi3GetAdjointDerivative",
        "fmi3EnterConfigurationMode",
        "fmi3ExitConfigurationMode",
        "fmi3GetIntervalDecimal",
        "fmi3GetIntervalFraction",
        "fmi3GetShiftDecimal",
        "fmi3GetShiftFraction",
        "fmi3SetIntervalDecimal",
        "fmi3SetIntervalFraction",
        "fmi3SetShiftDecimal",
        "fmi3SetShiftFraction",
        "fmi3EvaluateDiscreteStates",
        "fmi3UpdateDiscreteStates",
        "fmi3EnterContinuousTimeMode",
        "fmi3CompletedIntegratorStep",
        "fmi3SetTime",
        "fmi3SetContinuousStates",
        "fmi3GetContinuousStateDerivatives",
        "fmi3GetEventIndicators",
        "fmi3GetContinuousStates",
        "fmi3GetNominalsOfContinuousStates",
        "fmi3GetNumberOfEventIndicators",
        "fmi3GetNumberOfContinuousStates",
        "fmi3EnterStepMode",
        "fmi3GetOutputDerivatives",
        "fmi3ActivateModelPartition",
    ] {
        calls.push((name, NONE, refused(name)));
    }
    calls
}

#[test]
fn every_function_in_every_state_is_accepted_or_refused_as_the_standard_says() {
    let fmu = fmu();
    let calls = calls();
    assert_eq!(
        calls.len(),
        70,
        "every function of fmi3Functions.h with an instance"
    );
    state_walk::every_call_in_every_state(fmu, &calls, reach, |f, c| f.free(c));
    for (name, _, call) in &calls {
        assert_eq!(call(fmu, std::ptr::null_mut()), ERROR, "{name}(NULL)");
    }
}

#[test]
fn wrong_token_event_mode_and_other_interface_types_are_refused_with_a_message() {
    let fmu = fmu();
    let (c, environment) = fmu.instantiate("{not-this-fmu}", &fmu.resources, false);
    assert!(c.is_null());
    assert!(messages_of(environment)
        .iter()
        .any(|m| m.status == ERROR && m.text.contains("instantiationToken")));
    let (c, environment) = fmu.instantiate(guid(), &fmu.resources, true);
    assert!(
        c.is_null(),
        "hasEventMode = false: eventModeUsed is refused"
    );
    assert!(messages_of(environment)
        .iter()
        .any(|m| m.text.contains("eventModeUsed")));
    // Model exchange is offered: its instantiation gives an instance.
    let (c, _) = fmu.instantiate_me();
    assert!(!c.is_null());
    fmu.free(c);
}

#[test]
fn a_huge_step_is_an_error_naming_the_limit_and_the_instance_goes_on() {
    let fmu = fmu();
    let (c, environment) = fmu.instantiate(guid(), &fmu.resources, false);
    assert_eq!(fmu.enter_initialization(c, None), OK);
    assert_eq!(fmu.call0("fmi3ExitInitializationMode", c), OK);
    for huge in [1000.0, 1e300, f64::MAX] {
        assert_eq!(fmu.do_step(c, 0.0, huge), ERROR, "step of {huge} s");
    }
    assert!(messages_of(environment)
        .iter()
        .any(|m| m.status == ERROR && m.text.contains("longer than the 100 s")));
    assert_eq!(
        fmu.do_step(c, 0.0, 0.01),
        OK,
        "a refused step changes nothing"
    );
    fmu.free(c);
}

#[test]
fn state_round_trip_and_resource_paths_with_or_without_trailing_slash() {
    let fmu = fmu();
    let without_slash = fmu.resources.trim_end_matches('/').to_string();
    let mut runs = Vec::new();
    for resources in [
        fmu.resources.clone(),
        without_slash,
        format!("file://{}", fmu.resources),
    ] {
        let (c, _) = fmu.instantiate(guid(), &resources, false);
        assert!(!c.is_null(), "{resources}");
        assert_eq!(fmu.set_f64(c, &[vr("y.load")], &[-3.0]), OK);
        assert_eq!(fmu.enter_initialization(c, None), OK);
        assert_eq!(fmu.call0("fmi3ExitInitializationMode", c), OK);
        fmu.run(c, 0.0, 0.25, 1e-3);
        let get: unsafe extern "C" fn(Instance, *mut V) -> Status = fmu.symbol("fmi3GetFMUState");
        let set: unsafe extern "C" fn(Instance, V) -> Status = fmu.symbol("fmi3SetFMUState");
        let deserialize: unsafe extern "C" fn(Instance, *const u8, usize, *mut V) -> Status =
            fmu.symbol("fmi3DeserializeFMUState");
        let mut saved: V = std::ptr::null_mut();
        assert_eq!(unsafe { get(c, &mut saved) }, OK);
        let (status, bytes) = serialize(fmu, c, saved);
        assert_eq!(status, OK);
        let first = fmu.run(c, 0.25, 0.4, 1e-3);
        assert_eq!(unsafe { set(c, saved) }, OK);
        assert_eq!(fmu.run(c, 0.25, 0.4, 1e-3), first);
        let (fresh, _) = fmu.instantiate(guid(), &fmu.resources, false);
        let mut restored: V = std::ptr::null_mut();
        assert_eq!(
            unsafe { deserialize(fresh, bytes.as_ptr(), bytes.len(), &mut restored) },
            OK
        );
        assert_eq!(unsafe { set(fresh, restored) }, OK);
        assert_eq!(fmu.run(fresh, 0.25, 0.4, 1e-3), first);
        let free: unsafe extern "C" fn(Instance, *mut V) -> Status = fmu.symbol("fmi3FreeFMUState");
        unsafe {
            free(c, &mut saved);
            free(fresh, &mut restored);
        }
        fmu.free(c);
        fmu.free(fresh);
        runs.push(first);
    }
    assert!(runs.windows(2).all(|w| w[0] == w[1]));
}

#[test]
fn the_fmi3_and_fmi2_layers_step_the_same_model() {
    // The time independent variable is readable, and the FMI 3.0 run equals the native one.
    let fmu = fmu();
    let (c, _) = fmu.instantiate(guid(), &fmu.resources, false);
    assert_eq!(fmu.enter_initialization(c, Some(1.0)), OK);
    assert_eq!(fmu.call0("fmi3ExitInitializationMode", c), OK);
    let outputs = fmu.run(c, 0.0, 0.2, 1e-3);
    let (status, time) = fmu.get_f64(c, &[vibratory_wrist::fmi::TIME_VALUE_REFERENCE]);
    assert_eq!((status, time[0]), (OK, 199.0 * 1e-3 + 1e-3));
    let c0 = vibratory_wrist::simulation::Configuration::default();
    let mut sim = vibratory_wrist::simulation::Simulation::new(
        c0.params,
        c0.solver,
        0.0,
        &Default::default(),
    );
    let position = vr("x.position") as usize;
    let index = variables::of_causality(variables::Causality::Output)
        .position(|v| v.value_reference as usize == position)
        .unwrap();
    for (k, row) in outputs.iter().enumerate() {
        let t = k as f64 * 1e-3;
        let inputs = vibratory_wrist::model::Inputs::default();
        sim.advance_to(t + 1e-3, &inputs)
            .expect("stays in the model's domain");
        assert_eq!(
            row[index],
            sim.outputs(&inputs).axes[0].position,
            "step {k}"
        );
    }
    fmu.free(c);
}

// ------------------------------------------------------------------ model exchange

/// A model-exchange instance brought to `state` (FMI 3.0 section 3.2): initialization ends
/// in Event Mode, `fmi3EnterContinuousTimeMode` leads to Continuous-Time Mode.
fn reach_me(fmu: &Fmu, state: S) -> (Instance, usize) {
    let (c, e) = fmu.instantiate_me();
    assert!(!c.is_null());
    if state == S::Instantiated {
        return (c, e);
    }
    assert_eq!(fmu.enter_initialization(c, Some(10.0)), OK);
    if state == S::Initialization {
        return (c, e);
    }
    assert_eq!(fmu.call0("fmi3ExitInitializationMode", c), OK);
    match state {
        S::Event => {}
        S::Continuous => assert_eq!(fmu.call0("fmi3EnterContinuousTimeMode", c), OK),
        _ => assert_eq!(fmu.call0("fmi3Terminate", c), OK),
    }
    (c, e)
}

const STATES: usize = vibratory_wrist::model::wrist::STATES;
const INDICATORS: usize = vibratory_wrist::model::wrist::INDICATORS;

/// A model-exchange array function with the right number of values; the states given to
/// `fmi3SetContinuousStates` are a fresh instance's.
fn me_array_call(name: &'static str) -> Call {
    Box::new(move |fmu: &Fmu, c: Instance| {
        let f: unsafe extern "C" fn(Instance, *mut f64, usize) -> Status = fmu.symbol(name);
        let n = if name == "fmi3GetEventIndicators" {
            INDICATORS
        } else {
            STATES
        };
        let mut x = initial_states(fmu);
        unsafe { f(c, x.as_mut_ptr(), n) }
    })
}

fn initial_states(fmu: &Fmu) -> Vec<f64> {
    let (c, _) = fmu.instantiate_me();
    assert_eq!(fmu.enter_initialization(c, None), OK);
    let f: unsafe extern "C" fn(Instance, *mut f64, usize) -> Status =
        fmu.symbol("fmi3GetContinuousStates");
    let mut x = vec![0.0; STATES];
    assert_eq!(unsafe { f(c, x.as_mut_ptr(), STATES) }, OK);
    fmu.free(c);
    x
}

/// The model-exchange functions with valid arguments, for the walk.
fn me_call(name: &'static str) -> Option<Call> {
    Some(match name {
        "fmi3SetContinuousStates"
        | "fmi3GetContinuousStateDerivatives"
        | "fmi3GetEventIndicators"
        | "fmi3GetContinuousStates"
        | "fmi3GetNominalsOfContinuousStates" => me_array_call(name),
        "fmi3GetNumberOfEventIndicators" | "fmi3GetNumberOfContinuousStates" => {
            Box::new(move |fmu: &Fmu, c: Instance| {
                let f: unsafe extern "C" fn(Instance, *mut usize) -> Status = fmu.symbol(name);
                let mut n = 0;
                unsafe { f(c, &mut n) }
            })
        }
        "fmi3EnterEventMode" | "fmi3EnterContinuousTimeMode" => {
            Box::new(move |fmu: &Fmu, c: Instance| fmu.call0(name, c))
        }
        "fmi3SetTime" => Box::new(|fmu: &Fmu, c: Instance| {
            let f: unsafe extern "C" fn(Instance, f64) -> Status = fmu.symbol("fmi3SetTime");
            unsafe { f(c, 0.1) }
        }),
        "fmi3CompletedIntegratorStep" => Box::new(|fmu: &Fmu, c: Instance| {
            let f: unsafe extern "C" fn(Instance, bool, *mut bool, *mut bool) -> Status =
                fmu.symbol("fmi3CompletedIntegratorStep");
            let (mut event, mut terminate) = (true, true);
            unsafe { f(c, true, &mut event, &mut terminate) }
        }),
        "fmi3UpdateDiscreteStates" => Box::new(|fmu: &Fmu, c: Instance| update(fmu, c).0),
        "fmi3GetDirectionalDerivative" => Box::new(|fmu: &Fmu, c: Instance| {
            let f: unsafe extern "C" fn(
                Instance,
                *const u32,
                usize,
                *const u32,
                usize,
                *const f64,
                usize,
                *mut f64,
                usize,
            ) -> Status = fmu.symbol("fmi3GetDirectionalDerivative");
            let (u, k) = ([vr("der(x.state.position)")], [vr("x.state.velocity")]);
            let (seed, mut sensitivity) = ([1.0], [0.0]);
            unsafe {
                f(
                    c,
                    u.as_ptr(),
                    1,
                    k.as_ptr(),
                    1,
                    seed.as_ptr(),
                    1,
                    sensitivity.as_mut_ptr(),
                    1,
                )
            }
        }),
        _ => return None,
    })
}

/// `fmi3UpdateDiscreteStates`: status, whether another update is needed, the next time
/// event.
fn update(fmu: &Fmu, c: Instance) -> (Status, bool, Option<f64>) {
    let f: unsafe extern "C" fn(
        Instance,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut f64,
    ) -> Status = fmu.symbol("fmi3UpdateDiscreteStates");
    let (mut again, mut terminate, mut nominals, mut values, mut defined, mut next) =
        (false, false, false, false, false, f64::NAN);
    let status = unsafe {
        f(
            c,
            &mut again,
            &mut terminate,
            &mut nominals,
            &mut values,
            &mut defined,
            &mut next,
        )
    };
    (status, again, defined.then_some(next))
}

/// The states in which FMI 3.0 (section 3.2) allows each function for a model-exchange
/// instance; the co-simulation functions and the capabilities not offered in none.
fn me_allowed(name: &str) -> &'static [S] {
    use S::*;
    const ANY: &[S] = state_walk::ME_ALL;
    const GET: &[S] = &[Initialization, Event, Continuous, Terminated];
    const SET: &[S] = &[Instantiated, Initialization, Event, Continuous];
    match name {
        "fmi3SetDebugLogging"
        | "fmi3Reset"
        | "fmi3GetFMUState"
        | "fmi3SetFMUState"
        | "fmi3FreeFMUState"
        | "fmi3SerializedFMUStateSize"
        | "fmi3SerializeFMUState"
        | "fmi3DeserializeFMUState" => ANY,
        "fmi3EnterInitializationMode" => &[Instantiated],
        "fmi3ExitInitializationMode" => &[Initialization],
        "fmi3Terminate" => &[Event, Continuous],
        "fmi3GetContinuousStateDerivatives"
        | "fmi3GetEventIndicators"
        | "fmi3GetContinuousStates" => GET,
        "fmi3GetNominalsOfContinuousStates"
        | "fmi3GetNumberOfEventIndicators"
        | "fmi3GetNumberOfContinuousStates" => {
            &[Instantiated, Initialization, Event, Continuous, Terminated]
        }
        "fmi3SetTime" => &[Event, Continuous],
        "fmi3EnterEventMode" | "fmi3SetContinuousStates" | "fmi3CompletedIntegratorStep" => {
            &[Continuous]
        }
        "fmi3UpdateDiscreteStates" | "fmi3EnterContinuousTimeMode" => &[Event],
        "fmi3GetDirectionalDerivative" => GET,
        n if n.starts_with("fmi3Get")
            && n != "fmi3GetClock"
            && !n.contains("Interval")
            && !n.contains("Shift")
            && !n.contains("Dependencies")
            && !n.contains("Derivative") =>
        {
            GET
        }
        n if n.starts_with("fmi3Set")
            && n != "fmi3SetClock"
            && !n.contains("Interval")
            && !n.contains("Shift") =>
        {
            SET
        }
        _ => &[],
    }
}

#[test]
fn every_function_in_every_model_exchange_state_is_accepted_or_refused() {
    let fmu = fmu();
    let calls: Vec<_> = calls()
        .into_iter()
        .map(|(name, _, call)| (name, me_allowed(name), me_call(name).unwrap_or(call)))
        .collect();
    state_walk::every_call_in_each_of(state_walk::ME_ALL, fmu, &calls, reach_me, |f, c| f.free(c));
}

#[test]
fn a_model_exchange_instance_runs_its_events_and_its_state_round_trips() {
    let fmu = fmu();
    let (c, _) = reach_me(fmu, S::Event);
    let (status, again, next) = update(fmu, c);
    assert_eq!((status, again), (OK, false));
    // The first time event is the first carrier corner (Tc / 4 of the 16 Hz y carrier)
    // or a spool movement before it.
    let fy = fmu.get_f64(c, &[vr("y.carrier_frequency")]).1[0];
    let next = next.expect("a time event");
    assert!(next > 0.0 && next <= 0.25 / fy, "{next}");
    assert_eq!(fmu.call0("fmi3EnterContinuousTimeMode", c), OK);
    let count: unsafe extern "C" fn(Instance, *mut usize) -> Status =
        fmu.symbol("fmi3GetNumberOfContinuousStates");
    let mut n = 0;
    assert_eq!(unsafe { count(c, &mut n) }, OK);
    assert_eq!(n, STATES);
    let get: unsafe extern "C" fn(Instance, *mut V) -> Status = fmu.symbol("fmi3GetFMUState");
    let set: unsafe extern "C" fn(Instance, V) -> Status = fmu.symbol("fmi3SetFMUState");
    let derivatives = |c: Instance| {
        let f: unsafe extern "C" fn(Instance, *mut f64, usize) -> Status =
            fmu.symbol("fmi3GetContinuousStateDerivatives");
        let mut dx = vec![0.0; STATES];
        assert_eq!(unsafe { f(c, dx.as_mut_ptr(), STATES) }, OK);
        dx
    };
    let mut saved: V = std::ptr::null_mut();
    assert_eq!(unsafe { get(c, &mut saved) }, OK);
    let before = derivatives(c);
    let set_time: unsafe extern "C" fn(Instance, f64) -> Status = fmu.symbol("fmi3SetTime");
    assert_eq!(unsafe { set_time(c, 0.5) }, OK);
    assert_eq!(fmu.call0("fmi3EnterEventMode", c), OK);
    assert_eq!(unsafe { set(c, saved) }, OK);
    assert_eq!(
        derivatives(c),
        before,
        "restored Continuous-Time Mode at t = 0"
    );
    assert_eq!(
        fmu.get_f64(c, &[vibratory_wrist::fmi::TIME_VALUE_REFERENCE])
            .1[0],
        0.0
    );
    let free: unsafe extern "C" fn(Instance, *mut V) -> Status = fmu.symbol("fmi3FreeFMUState");
    unsafe { free(c, &mut saved) };
    fmu.free(c);
}
