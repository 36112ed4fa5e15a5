//! The FMI 3.0 library as a C importer sees it, loaded with `libloading`: every function of
//! `fmi3Functions.h` in every state (legal calls succeed, illegal ones return Error with a
//! message naming the call and the state, none crashes), wrong instantiation token, other
//! interface types, state round trips, resource paths and the logger's environment.
//!
//! Behaviour that lives in the shared core (values, steps, reset, several instances) is
//! tested through FMI 2.0 in `fmi2_c_api.rs`.

use crate::common;

use crate::state_walk::{self, ALL, S};
use common::fmi3::*;

use std::ffi::{c_char, c_void, CString};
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
    let me: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        bool,
        bool,
        *mut c_void,
        Option<LogMessage>,
    ) -> Instance = fmu.symbol("fmi3InstantiateModelExchange");
    let (name, token) = (CString::new("me").unwrap(), CString::new(guid()).unwrap());
    let env = self::environment();
    let c = unsafe {
        me(
            name.as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            true,
            env,
            Some(log_message),
        )
    };
    assert!(c.is_null());
    assert!(!messages_of(env as usize).is_empty());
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
