//! The FMI 2.0 library as a C importer sees it, loaded with `libloading`: every function of
//! `fmi2Functions.h` in every state (legal calls succeed, illegal ones return Error with a
//! message naming the call and the state, none crashes), wrong GUID, unknown value
//! references, state round trips, the calling orders real importers use, reset, several
//! instances, and the logger contract.
//!
//! `unsafe` is needed to call a C library; the FMU's own code keeps its `unsafe` in its C
//! layers.

use crate::common;

use crate::state_walk::{self, ALL, S};
use common::fmi2::*;

use std::ffi::{c_char, c_int, c_uint, c_void, CString};
use std::path::PathBuf;
use std::sync::OnceLock;

use vibratory_wrist::fmi::model_description::guid;
fn fmu() -> &'static Fmu {
    static FMU: OnceLock<Fmu> = OnceLock::new();
    FMU.get_or_init(|| {
        let (fmi2, _) = common::fmus("fmi2_c_api");
        open(&fmi2)
    })
}

// ------------------------------------------------------------------ the state-machine walk

fn reach(fmu: &Fmu, state: S) -> (Component, usize) {
    let (c, e) = fmu.new_instance();
    if state == S::Instantiated {
        return (c, e);
    }
    assert_eq!(fmu.setup(c, Some(10.0)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    if state == S::Initialization {
        return (c, e);
    }
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    if state == S::Step {
        return (c, e);
    }
    assert_eq!(fmu.call0("fmi2Terminate", c), OK);
    (c, e)
}

type Call = state_walk::Call<Fmu>;

/// Every function of fmi2Functions.h that takes an instance, with valid arguments, and the
/// states in which FMI 2.0 (section 4.2.4) allows it for a co-simulation FMU. Functions of
/// capabilities this FMU does not declare for co-simulation (model exchange, directional
/// and output derivatives, asynchronous steps) are allowed nowhere.
fn calls() -> Vec<(&'static str, &'static [S], Call)> {
    use S::*;
    let input = [vr("x.ref")];
    let output = [vr("x.position")];
    macro_rules! f {
        ($fmu:expr, $name:literal, $t:ty) => {
            $fmu.symbol::<$t>($name)
        };
    }
    type V = *mut c_void;
    let none: &'static [S] = &[];
    vec![
        (
            "fmi2SetDebugLogging",
            ALL,
            Box::new(|fmu: &Fmu, c: Component| {
                let cat = CString::new("logAll").unwrap();
                let cats = [cat.as_ptr()];
                unsafe {
                    f!(
                        fmu,
                        "fmi2SetDebugLogging",
                        unsafe extern "C" fn(V, c_int, usize, *const *const c_char) -> Status
                    )(c, 1, 1, cats.as_ptr())
                }
            }) as Call,
        ),
        (
            "fmi2SetupExperiment",
            &[Instantiated],
            Box::new(|fmu: &Fmu, c: Component| fmu.setup(c, Some(1.0))),
        ),
        (
            "fmi2EnterInitializationMode",
            &[Instantiated],
            Box::new(|fmu: &Fmu, c: Component| fmu.call0("fmi2EnterInitializationMode", c)),
        ),
        (
            "fmi2ExitInitializationMode",
            &[Initialization],
            Box::new(|fmu: &Fmu, c: Component| fmu.call0("fmi2ExitInitializationMode", c)),
        ),
        (
            "fmi2Terminate",
            &[Step],
            Box::new(|fmu: &Fmu, c: Component| fmu.call0("fmi2Terminate", c)),
        ),
        (
            "fmi2Reset",
            ALL,
            Box::new(|fmu: &Fmu, c: Component| fmu.call0("fmi2Reset", c)),
        ),
        (
            "fmi2GetReal",
            &[Initialization, Step, Terminated],
            Box::new(move |fmu: &Fmu, c: Component| fmu.get_real(c, &output).0),
        ),
        (
            "fmi2GetInteger",
            &[Initialization, Step, Terminated],
            Box::new(|fmu: &Fmu, c: Component| {
                let mut v = [0 as c_int; 1];
                unsafe {
                    f!(
                        fmu,
                        "fmi2GetInteger",
                        unsafe extern "C" fn(V, *const c_uint, usize, *mut c_int) -> Status
                    )(c, std::ptr::null(), 0, v.as_mut_ptr())
                }
            }),
        ),
        (
            "fmi2GetBoolean",
            &[Initialization, Step, Terminated],
            Box::new(|fmu: &Fmu, c: Component| {
                let mut v = [0 as c_int; 1];
                unsafe {
                    f!(
                        fmu,
                        "fmi2GetBoolean",
                        unsafe extern "C" fn(V, *const c_uint, usize, *mut c_int) -> Status
                    )(c, std::ptr::null(), 0, v.as_mut_ptr())
                }
            }),
        ),
        (
            "fmi2GetString",
            &[Initialization, Step, Terminated],
            Box::new(|fmu: &Fmu, c: Component| {
                let mut v = [std::ptr::null::<c_char>(); 1];
                unsafe {
                    f!(
                        fmu,
                        "fmi2GetString",
                        unsafe extern "C" fn(V, *const c_uint, usize, *mut *const c_char) -> Status
                    )(c, std::ptr::null(), 0, v.as_mut_ptr())
                }
            }),
        ),
        (
            "fmi2SetReal",
            &[Instantiated, Initialization, Step],
            Box::new(move |fmu: &Fmu, c: Component| fmu.set_real(c, &input, &[1e-3])),
        ),
        (
            "fmi2SetInteger",
            &[Instantiated, Initialization, Step],
            Box::new(|fmu: &Fmu, c: Component| {
                let v = [0 as c_int; 1];
                unsafe {
                    f!(
                        fmu,
                        "fmi2SetInteger",
                        unsafe extern "C" fn(V, *const c_uint, usize, *const c_int) -> Status
                    )(c, std::ptr::null(), 0, v.as_ptr())
                }
            }),
        ),
        (
            "fmi2SetBoolean",
            &[Instantiated, Initialization, Step],
            Box::new(|fmu: &Fmu, c: Component| {
                let v = [0 as c_int; 1];
                unsafe {
                    f!(
                        fmu,
                        "fmi2SetBoolean",
                        unsafe extern "C" fn(V, *const c_uint, usize, *const c_int) -> Status
                    )(c, std::ptr::null(), 0, v.as_ptr())
                }
            }),
        ),
        (
            "fmi2SetString",
            &[Instantiated, Initialization, Step],
            Box::new(|fmu: &Fmu, c: Component| {
                let v = [std::ptr::null::<c_char>(); 1];
                unsafe {
                    f!(
                        fmu,
                        "fmi2SetString",
                        unsafe extern "C" fn(
                            V,
                            *const c_uint,
                            usize,
                            *const *const c_char,
                        ) -> Status
                    )(c, std::ptr::null(), 0, v.as_ptr())
                }
            }),
        ),
        (
            "fmi2GetFMUstate",
            ALL,
            Box::new(|fmu: &Fmu, c: Component| with_state(fmu, c, |_, _| OK)),
        ),
        (
            "fmi2SetFMUstate",
            ALL,
            Box::new(|fmu: &Fmu, c: Component| {
                with_state(fmu, c, |s, c| unsafe {
                    f!(fmu, "fmi2SetFMUstate", unsafe extern "C" fn(V, V) -> Status)(c, s)
                })
            }),
        ),
        (
            "fmi2FreeFMUstate",
            ALL,
            Box::new(|fmu: &Fmu, c: Component| with_state(fmu, c, |_, _| OK)),
        ),
        (
            "fmi2SerializedFMUstateSize",
            ALL,
            Box::new(|fmu: &Fmu, c: Component| {
                with_state(fmu, c, |s, c| {
                    let mut size = 0usize;
                    unsafe {
                        f!(
                            fmu,
                            "fmi2SerializedFMUstateSize",
                            unsafe extern "C" fn(V, V, *mut usize) -> Status
                        )(c, s, &mut size)
                    }
                })
            }),
        ),
        (
            "fmi2SerializeFMUstate",
            ALL,
            Box::new(|fmu: &Fmu, c: Component| with_state(fmu, c, |s, c| serialize(fmu, c, s).0)),
        ),
        (
            "fmi2DeSerializeFMUstate",
            ALL,
            Box::new(|fmu: &Fmu, c: Component| {
                with_state(fmu, c, |s, c| {
                    let (status, bytes) = serialize(fmu, c, s);
                    if status != OK {
                        return status;
                    }
                    let mut restored: V = std::ptr::null_mut();
                    let status = unsafe {
                        f!(
                            fmu,
                            "fmi2DeSerializeFMUstate",
                            unsafe extern "C" fn(V, *const c_char, usize, *mut V) -> Status
                        )(
                            c, bytes.as_ptr().cast(), bytes.len(), &mut restored
                        )
                    };
                    if !restored.is_null() {
                        unsafe {
                            f!(
                                fmu,
                                "fmi2FreeFMUstate",
                                unsafe extern "C" fn(V, *mut V) -> Status
                            )(c, &mut restored)
                        };
                    }
                    status
                })
            }),
        ),
        (
            "fmi2GetDirectionalDerivative",
            none,
            Box::new(|fmu: &Fmu, c: Component| {
                let (u, k) = ([vr("der(x.state.position)")], [vr("x.state.position")]);
                let (dk, mut du) = ([1.0], [0.0]);
                unsafe {
                    f!(
                        fmu,
                        "fmi2GetDirectionalDerivative",
                        unsafe extern "C" fn(
                            V,
                            *const c_uint,
                            usize,
                            *const c_uint,
                            usize,
                            *const f64,
                            *mut f64,
                        ) -> Status
                    )(
                        c,
                        u.as_ptr(),
                        1,
                        k.as_ptr(),
                        1,
                        dk.as_ptr(),
                        du.as_mut_ptr(),
                    )
                }
            }),
        ),
        (
            "fmi2EnterEventMode",
            none,
            Box::new(|fmu: &Fmu, c: Component| fmu.call0("fmi2EnterEventMode", c)),
        ),
        (
            "fmi2NewDiscreteStates",
            none,
            Box::new(|fmu: &Fmu, c: Component| {
                let mut info = [0u8; 32];
                unsafe {
                    f!(
                        fmu,
                        "fmi2NewDiscreteStates",
                        unsafe extern "C" fn(V, *mut u8) -> Status
                    )(c, info.as_mut_ptr())
                }
            }),
        ),
        (
            "fmi2EnterContinuousTimeMode",
            none,
            Box::new(|fmu: &Fmu, c: Component| fmu.call0("fmi2EnterContinuousTimeMode", c)),
        ),
        (
            "fmi2CompletedIntegratorStep",
            none,
            Box::new(|fmu: &Fmu, c: Component| {
                let (mut a, mut b) = (0 as c_int, 0 as c_int);
                unsafe {
                    f!(
                        fmu,
                        "fmi2CompletedIntegratorStep",
                        unsafe extern "C" fn(V, c_int, *mut c_int, *mut c_int) -> Status
                    )(c, 1, &mut a, &mut b)
                }
            }),
        ),
        (
            "fmi2SetTime",
            none,
            Box::new(|fmu: &Fmu, c: Component| unsafe {
                f!(fmu, "fmi2SetTime", unsafe extern "C" fn(V, f64) -> Status)(c, 0.1)
            }),
        ),
        (
            "fmi2SetContinuousStates",
            none,
            Box::new(|fmu: &Fmu, c: Component| array_call(fmu, c, "fmi2SetContinuousStates")),
        ),
        (
            "fmi2GetDerivatives",
            none,
            Box::new(|fmu: &Fmu, c: Component| array_call(fmu, c, "fmi2GetDerivatives")),
        ),
        (
            "fmi2GetEventIndicators",
            none,
            Box::new(|fmu: &Fmu, c: Component| array_call(fmu, c, "fmi2GetEventIndicators")),
        ),
        (
            "fmi2GetContinuousStates",
            none,
            Box::new(|fmu: &Fmu, c: Component| array_call(fmu, c, "fmi2GetContinuousStates")),
        ),
        (
            "fmi2GetNominalsOfContinuousStates",
            none,
            Box::new(|fmu: &Fmu, c: Component| {
                array_call(fmu, c, "fmi2GetNominalsOfContinuousStates")
            }),
        ),
        (
            "fmi2SetRealInputDerivatives",
            &[Instantiated, Initialization, Step],
            Box::new(move |fmu: &Fmu, c: Component| {
                let (order, value) = ([1 as c_int], [0.5]);
                unsafe {
                    f!(
                        fmu,
                        "fmi2SetRealInputDerivatives",
                        unsafe extern "C" fn(
                            V,
                            *const c_uint,
                            usize,
                            *const c_int,
                            *const f64,
                        ) -> Status
                    )(c, input.as_ptr(), 1, order.as_ptr(), value.as_ptr())
                }
            }),
        ),
        (
            "fmi2GetRealOutputDerivatives",
            none,
            Box::new(move |fmu: &Fmu, c: Component| {
                let (order, mut value) = ([1 as c_int], [0.0]);
                unsafe {
                    f!(
                        fmu,
                        "fmi2GetRealOutputDerivatives",
                        unsafe extern "C" fn(
                            V,
                            *const c_uint,
                            usize,
                            *const c_int,
                            *mut f64,
                        ) -> Status
                    )(c, output.as_ptr(), 1, order.as_ptr(), value.as_mut_ptr())
                }
            }),
        ),
        (
            "fmi2DoStep",
            &[Step],
            Box::new(|fmu: &Fmu, c: Component| fmu.do_step(c, 0.0, 1e-3)),
        ),
        (
            "fmi2CancelStep",
            none,
            Box::new(|fmu: &Fmu, c: Component| fmu.call0("fmi2CancelStep", c)),
        ),
        (
            "fmi2GetStatus",
            none,
            Box::new(|fmu: &Fmu, c: Component| {
                let mut s = 0 as c_int;
                unsafe {
                    f!(
                        fmu,
                        "fmi2GetStatus",
                        unsafe extern "C" fn(V, c_int, *mut c_int) -> Status
                    )(c, 0, &mut s)
                }
            }),
        ),
        (
            "fmi2GetRealStatus",
            &[Step, Terminated],
            Box::new(|fmu: &Fmu, c: Component| {
                let mut t = f64::NAN;
                unsafe {
                    f!(
                        fmu,
                        "fmi2GetRealStatus",
                        unsafe extern "C" fn(V, c_int, *mut f64) -> Status
                    )(c, 2, &mut t)
                }
            }),
        ),
        (
            "fmi2GetIntegerStatus",
            none,
            Box::new(|fmu: &Fmu, c: Component| {
                let mut s = 0 as c_int;
                unsafe {
                    f!(
                        fmu,
                        "fmi2GetIntegerStatus",
                        unsafe extern "C" fn(V, c_int, *mut c_int) -> Status
                    )(c, 2, &mut s)
                }
            }),
        ),
        (
            "fmi2GetBooleanStatus",
            &[Step, Terminated],
            Box::new(|fmu: &Fmu, c: Component| {
                let mut b = 1 as c_int;
                unsafe {
                    f!(
                        fmu,
                        "fmi2GetBooleanStatus",
                        unsafe extern "C" fn(V, c_int, *mut c_int) -> Status
                    )(c, 3, &mut b)
                }
            }),
        ),
        (
            "fmi2GetStringStatus",
            none,
            Box::new(|fmu: &Fmu, c: Component| {
                let mut s = std::ptr::null::<c_char>();
                unsafe {
                    f!(
                        fmu,
                        "fmi2GetStringStatus",
                        unsafe extern "C" fn(V, c_int, *mut *const c_char) -> Status
                    )(c, 1, &mut s)
                }
            }),
        ),
    ]
}

/// A model-exchange array function called with as many values as the FMU has states (or
/// event indicators); `fmi2SetContinuousStates` gets the states of a fresh instance.
fn array_call(fmu: &Fmu, c: Component, name: &str) -> Status {
    let f: unsafe extern "C" fn(Component, *mut f64, usize) -> Status = fmu.symbol(name);
    let n = if name == "fmi2GetEventIndicators" {
        INDICATORS
    } else {
        STATES
    };
    let mut x = initial_states();
    unsafe { f(c, x.as_mut_ptr(), n) }
}

/// The number of continuous states and of event indicators (of the model description).
const STATES: usize = vibratory_wrist::model::wrist::STATES;
const INDICATORS: usize = vibratory_wrist::model::wrist::INDICATORS;

/// The continuous states a fresh instance starts from, read from a fresh instance.
fn initial_states() -> Vec<f64> {
    let fmu = fmu();
    let (c, _) = fmu.new_me_instance();
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    let mut x = vec![0.0; STATES];
    let f: unsafe extern "C" fn(Component, *mut f64, usize) -> Status =
        fmu.symbol("fmi2GetContinuousStates");
    assert_eq!(unsafe { f(c, x.as_mut_ptr(), STATES) }, OK);
    fmu.free(c);
    x
}

#[test]
fn every_function_in_every_state_is_accepted_or_refused_as_the_standard_says() {
    let fmu = fmu();
    let calls = calls();
    assert_eq!(
        calls.len(),
        40,
        "every function of fmi2Functions.h with an instance"
    );
    state_walk::every_call_in_every_state(fmu, &calls, reach, |f, c| f.free(c));
}

#[test]
fn null_instances_and_null_arrays_are_refused_without_a_crash() {
    let fmu = fmu();
    for (name, _, call) in calls() {
        assert_eq!(call(fmu, std::ptr::null_mut()), ERROR, "{name}(NULL)");
    }
    fmu.free(std::ptr::null_mut());
    let (c, _) = fmu.initialized();
    let f: unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> Status =
        fmu.symbol("fmi2GetReal");
    assert_eq!(
        unsafe { f(c, std::ptr::null(), 3, std::ptr::null_mut()) },
        ERROR
    );
    fmu.free(c);
}

#[test]
fn unknown_value_references_and_bad_values_are_refused_naming_the_variable() {
    let fmu = fmu();
    let (c, environment) = fmu.new_instance();
    assert_eq!(fmu.set_real(c, &[999_999], &[1.0]), ERROR);
    assert_eq!(fmu.set_real(c, &[vr("x.mass")], &[f64::NAN]), ERROR);
    assert_eq!(fmu.set_real(c, &[vr("x.mass")], &[-1.0]), ERROR);
    assert_eq!(fmu.set_real(c, &[vr("x.ref")], &[f64::INFINITY]), ERROR);
    assert_eq!(fmu.set_real(c, &[vr("x.position")], &[0.0]), ERROR);
    let texts: Vec<String> = messages_of(environment)
        .into_iter()
        .map(|m| m.text)
        .collect();
    assert!(texts.iter().any(|t| t.contains("999999")), "{texts:#?}");
    assert!(
        texts.iter().filter(|t| t.contains("x.mass")).count() >= 2,
        "{texts:#?}"
    );
    assert!(texts.iter().any(|t| t.contains("x.ref")), "{texts:#?}");
    assert!(texts.iter().any(|t| t.contains("x.position")), "{texts:#?}");
    // Inconsistent parameters are refused at exitInitializationMode, naming them.
    assert_eq!(fmu.set_real(c, &[vr("supply_pressure")], &[50_000.0]), OK);
    assert_eq!(fmu.setup(c, None), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), ERROR);
    assert!(messages_of(environment).iter().any(
        |m| m.text.contains("supply_pressure") && m.text.contains("fmi2ExitInitializationMode")
    ));
    fmu.free(c);
}

#[test]
fn a_wrong_guid_is_refused_with_a_message() {
    let fmu = fmu();
    let (c, environment) = fmu.instantiate(
        "wrist",
        "{00000000-0000-0000-0000-000000000000}",
        &fmu.resources,
    );
    assert!(c.is_null());
    let messages = messages_of(environment);
    assert!(
        messages
            .iter()
            .any(|m| m.status == ERROR && m.text.contains("GUID")),
        "{messages:#?}"
    );
    // Model exchange (0) and co-simulation (1) are offered, no other type.
    let f: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const Callbacks,
        c_int,
        c_int,
    ) -> Component = fmu.symbol("fmi2Instantiate");
    let callbacks = Callbacks {
        logger: Some(logger),
        allocate: None,
        free: None,
        step_finished: None,
        environment: std::ptr::null_mut(),
    };
    let (name, token) = (CString::new("me").unwrap(), CString::new(guid()).unwrap());
    let other = unsafe {
        f(
            name.as_ptr(),
            2,
            token.as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            1,
        )
    };
    assert!(other.is_null(), "fmuType 2 is neither interface");
    let none = unsafe {
        f(
            name.as_ptr(),
            1,
            token.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            1,
        )
    };
    assert!(none.is_null(), "no callbacks: refused");
}

// ---------------------------------------------------------------------- behaviour

#[test]
fn state_round_trip_gives_identical_outputs_in_place_and_in_a_fresh_instance() {
    let fmu = fmu();
    let (c, _) = fmu.initialized();
    assert_eq!(fmu.set_real(c, &[vr("x.load")], &[4.0]), OK);
    fmu.run(c, 0.0, 0.3, 1e-3);
    let get: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status =
        fmu.symbol("fmi2GetFMUstate");
    let set: unsafe extern "C" fn(Component, *mut c_void) -> Status = fmu.symbol("fmi2SetFMUstate");
    let free: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status =
        fmu.symbol("fmi2FreeFMUstate");
    let deserialize: unsafe extern "C" fn(
        Component,
        *const c_char,
        usize,
        *mut *mut c_void,
    ) -> Status = fmu.symbol("fmi2DeSerializeFMUstate");
    let mut saved: *mut c_void = std::ptr::null_mut();
    assert_eq!(unsafe { get(c, &mut saved) }, OK);
    let (status, bytes) = serialize(fmu, c, saved);
    assert_eq!(status, OK);
    let first = fmu.run(c, 0.3, 0.5, 1e-3);
    assert_eq!(unsafe { set(c, saved) }, OK);
    let again = fmu.run(c, 0.3, 0.5, 1e-3);
    assert_eq!(first, again, "restored in place");
    // A fresh instance from the serialized bytes.
    let (fresh, _) = fmu.new_instance();
    let mut restored: *mut c_void = std::ptr::null_mut();
    assert_eq!(
        unsafe { deserialize(fresh, bytes.as_ptr().cast(), bytes.len(), &mut restored) },
        OK
    );
    assert_eq!(unsafe { set(fresh, restored) }, OK);
    let from_bytes = fmu.run(fresh, 0.3, 0.5, 1e-3);
    assert_eq!(first, from_bytes, "restored from bytes in a fresh instance");
    // Corrupt bytes are refused.
    let mut broken: *mut c_void = std::ptr::null_mut();
    assert_eq!(
        unsafe { deserialize(fresh, bytes.as_ptr().cast(), bytes.len() / 2, &mut broken) },
        ERROR
    );
    assert!(broken.is_null());
    unsafe {
        free(c, &mut saved);
        free(fresh, &mut restored);
    }
    fmu.free(c);
    fmu.free(fresh);
}

#[test]
fn values_set_before_or_after_setup_experiment_give_the_same_run() {
    let fmu = fmu();
    let settings = [vr("x.mass"), vr("x.ref"), vr("y.load")];
    let values = [3.15, 0.8e-3, -6.0];
    let (before, _) = fmu.new_instance();
    assert_eq!(fmu.set_real(before, &settings, &values), OK);
    assert_eq!(fmu.setup(before, Some(1.0)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", before), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", before), OK);
    let (after, _) = fmu.new_instance();
    assert_eq!(fmu.setup(after, Some(1.0)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", after), OK);
    assert_eq!(fmu.set_real(after, &settings, &values), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", after), OK);
    let a = fmu.run(before, 0.0, 0.3, 2e-3);
    let b = fmu.run(after, 0.0, 0.3, 2e-3);
    assert_eq!(a, b);
    // The settings took effect: x moved towards its reference.
    let (_, position) = fmu.get_real(before, &[vr("x.position")]);
    assert!(position[0] > 0.3e-3, "x = {}", position[0]);
    fmu.free(before);
    fmu.free(after);
}

#[test]
fn stop_time_undefined_allows_steps_up_to_the_limit_and_a_defined_one_refuses_steps_past_it() {
    let fmu = fmu();
    let (c, _) = fmu.new_instance();
    assert_eq!(fmu.setup(c, None), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    // Variable step sizes, past the default experiment's stop time.
    assert_eq!(fmu.do_step(c, 0.0, 0.0123), OK);
    assert_eq!(fmu.do_step(c, 0.0123, 2.5), OK);
    assert_eq!(fmu.do_step(c, 2.5123, 0.5), OK);
    assert_eq!(fmu.do_step(c, 3.0123, 0.0), ERROR, "zero step");
    assert_eq!(fmu.do_step(c, 3.0123, -1e-3), ERROR, "negative step");
    assert_eq!(fmu.do_step(c, 1.0, 1e-3), ERROR, "not the FMU's time");
    fmu.free(c);
    // Issue 6: a huge step without a stop time to refuse it is a defined error naming the
    // limit (README, "Robustness"), not an eternity of simulation; the instance goes on.
    let (c, environment) = fmu.new_instance();
    assert_eq!(fmu.setup(c, None), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    for huge in [1000.0, 1e300, f64::MAX] {
        assert_eq!(fmu.do_step(c, 0.0, huge), ERROR, "step of {huge} s");
    }
    assert!(messages_of(environment)
        .iter()
        .any(|m| m.text.contains("longer than the 100 s")));
    assert_eq!(
        fmu.do_step(c, 0.0, 0.01),
        OK,
        "a refused step changes nothing"
    );
    fmu.free(c);
    let (c, environment) = fmu.new_instance();
    assert_eq!(fmu.setup(c, Some(0.5)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    assert_eq!(fmu.do_step(c, 0.0, 0.4), OK);
    assert_eq!(fmu.do_step(c, 0.4, 0.2), ERROR);
    assert!(messages_of(environment)
        .iter()
        .any(|m| m.text.contains("stopTime")));
    assert_eq!(
        fmu.do_step(c, 0.4, 0.1),
        OK,
        "a refused step changes nothing"
    );
    fmu.free(c);
}

#[test]
fn reset_gives_a_fresh_instance_and_instances_share_nothing() {
    let fmu = fmu();
    let (solo, _) = fmu.initialized();
    let reference = fmu.run(solo, 0.0, 0.2, 1e-3);
    // Reset after a run with other settings.
    let (c, _) = fmu.new_instance();
    assert_eq!(
        fmu.set_real(c, &[vr("x.mass"), vr("x.ref")], &[3.15, 1e-3]),
        OK
    );
    assert_eq!(fmu.setup(c, Some(10.0)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    fmu.run(c, 0.0, 0.1, 1e-3);
    assert_eq!(fmu.call0("fmi2Reset", c), OK);
    assert_eq!(fmu.setup(c, Some(10.0)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    assert_eq!(fmu.run(c, 0.0, 0.2, 1e-3), reference, "reset");
    // Two instances stepped in turns, one of them with other inputs.
    let (a, _) = fmu.initialized();
    let (b, _) = fmu.initialized();
    assert_eq!(
        fmu.set_real(b, &[vr("x.load"), vr("y.ref")], &[10.0, 1e-3]),
        OK
    );
    let mut from_a = Vec::new();
    for k in 0..200 {
        let t = k as f64 * 1e-3;
        from_a.extend(fmu.run(a, t, t + 1e-3, 1e-3));
        fmu.run(b, t, t + 1e-3, 1e-3);
    }
    assert_eq!(from_a, reference, "interleaved with another instance");
    for c in [solo, c, a, b] {
        fmu.free(c);
    }
}

/// Errors always reach the logger, with logging off and whatever the categories (as in the
/// Reference FMUs); events only with logging on and `logEvents` enabled.
#[test]
fn the_logger_gets_errors_always_and_events_only_when_logging_is_on() {
    let fmu = fmu();
    let name = String::from("arm.wrist");
    let (c, environment) = fmu.instantiate(&name, guid(), &fmu.resources);
    drop(name); // the FMU keeps its own copy
    assert_eq!(fmu.set_real(c, &[999_999], &[0.0]), ERROR);
    let messages = messages_of(environment);
    assert!(!messages.is_empty());
    assert!(
        messages.iter().all(|m| m.instance == "arm.wrist"),
        "{messages:#?}"
    );
    let set_logging: unsafe extern "C" fn(Component, c_int, usize, *const *const c_char) -> Status =
        fmu.symbol("fmi2SetDebugLogging");
    assert_eq!(unsafe { set_logging(c, 0, 0, std::ptr::null()) }, OK);
    let before = messages_of(environment).len();
    assert_eq!(fmu.call0("fmi2Reset", c), OK);
    assert_eq!(
        messages_of(environment).len(),
        before,
        "logging off: no events"
    );
    // A bad value with logging off: the message that names it still reaches the logger.
    let mass = vr("x.mass");
    assert_eq!(fmu.set_real(c, &[mass], &[-1.0]), ERROR);
    let messages = messages_of(environment);
    assert_eq!(
        messages.len(),
        before + 1,
        "logging off: errors still logged"
    );
    let last = messages.last().unwrap();
    assert!(
        last.text.contains("x.mass") && last.text.contains("outside its range"),
        "{last:#?}"
    );
    assert_eq!(last.status, ERROR);
    assert_eq!(fmu.call0("fmi2Reset", c), OK);
    // On again, events only: errors are still reported, events now too.
    let events = CString::new("logEvents").unwrap();
    assert_eq!(
        unsafe { set_logging(c, 1, 1, [events.as_ptr()].as_ptr()) },
        OK
    );
    let before = messages_of(environment).len();
    assert_eq!(fmu.call0("fmi2Reset", c), OK);
    assert!(messages_of(environment).len() > before, "logEvents is on");
    // Errors only: events are not reported, errors are.
    let errors = CString::new("logStatusError").unwrap();
    assert_eq!(
        unsafe { set_logging(c, 1, 1, [errors.as_ptr()].as_ptr()) },
        OK
    );
    let before = messages_of(environment).len();
    assert_eq!(fmu.call0("fmi2Reset", c), OK);
    assert_eq!(messages_of(environment).len(), before, "logEvents is off");
    assert_eq!(fmu.set_real(c, &[999_999], &[0.0]), ERROR);
    assert_eq!(messages_of(environment).len(), before + 1);
    let unknown = CString::new("logNothing").unwrap();
    assert_eq!(
        unsafe { set_logging(c, 1, 1, [unknown.as_ptr()].as_ptr()) },
        ERROR
    );
    fmu.free(c);
}

/// An FMU with rig settings baked in: the binary starts from them, the XML declares them,
/// and the resource URI is found with and without a trailing slash.
#[test]
fn baked_rig_settings_are_read_from_resources_with_or_without_trailing_slash() {
    let rig = tempfile::NamedTempFile::new().unwrap();
    std::fs::write(
        rig.path(),
        "[parameters]\n\"x.mass\" = 3.15\n\"y.carrier_frequency\" = 20.0\n",
    )
    .unwrap();
    let (fmi2, _) = common::build("fmi2_c_api_rig", Some(rig.path()));
    let baked = open(&fmi2);
    let dir = common::unzip(&fmi2);
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml")).unwrap();
    let mass = xml.find("name=\"x.mass\"").unwrap();
    assert!(
        xml[mass..mass + 400].contains("start=\"3.15\""),
        "XML start value baked"
    );
    let resources: PathBuf = PathBuf::from(baked.resources.trim_start_matches("file://"));
    for uri in [url_of(&resources), format!("{}/", url_of(&resources))] {
        let (c, _) = baked.instantiate("wrist", guid(), &uri);
        assert!(!c.is_null(), "{uri}");
        assert_eq!(baked.setup(c, None), OK);
        assert_eq!(baked.call0("fmi2EnterInitializationMode", c), OK);
        let (status, values) =
            baked.get_real(c, &[vr("x.mass"), vr("y.carrier_frequency"), vr("y.mass")]);
        assert_eq!(status, OK);
        assert_eq!(values, [3.15, 20.0, 1.7], "{uri}");
        baked.free(c);
    }
}

/// What an importer's user reads in the FMUs: the packaging date in the model description,
/// and documentation that names the default solver (the event solver, not RK4 sub-steps).
#[test]
fn the_packaged_fmus_are_dated_and_document_the_default_solver() {
    for fmu in <[PathBuf; 2]>::from(common::fmus("fmi2_c_api")) {
        let dir = common::unzip(&fmu);
        let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml")).unwrap();
        let at = xml
            .find("generationDateAndTime=\"")
            .expect("a generation date");
        let date = &xml[at + 23..at + 23 + 20];
        assert!(
            date.len() == 20 && date.ends_with('Z') && &date[4..5] == "-" && &date[10..11] == "T",
            "{date}"
        );
        let html = std::fs::read_to_string(dir.path().join("documentation/index.html")).unwrap();
        assert!(!html.contains("sub-steps"), "{}", fmu.display());
        assert!(html.contains("event-accurate Dormand-Prince 5(4)"));
        assert!(html.contains("Warnings and errors always reach"));
    }
}

// ------------------------------------------------------------------ model exchange

/// A model-exchange instance brought to `state` (FMI 2.0 section 3.2.3): initialization
/// ends in Event Mode, `fmi2EnterContinuousTimeMode` leads to Continuous-Time Mode.
fn reach_me(fmu: &Fmu, state: S) -> (Component, usize) {
    let (c, e) = fmu.new_me_instance();
    if state == S::Instantiated {
        return (c, e);
    }
    assert_eq!(fmu.setup(c, Some(10.0)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    if state == S::Initialization {
        return (c, e);
    }
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    match state {
        S::Event => {}
        S::Continuous => assert_eq!(fmu.call0("fmi2EnterContinuousTimeMode", c), OK),
        _ => assert_eq!(fmu.call0("fmi2Terminate", c), OK),
    }
    (c, e)
}

/// The states in which FMI 2.0 (section 3.2.3) allows each function for a model-exchange
/// instance; the co-simulation functions are allowed in none.
fn me_allowed(name: &str) -> &'static [S] {
    use S::*;
    const ANY: &[S] = state_walk::ME_ALL;
    const GET: &[S] = &[Initialization, Event, Continuous, Terminated];
    const SET: &[S] = &[Instantiated, Initialization, Event, Continuous];
    match name {
        "fmi2SetDebugLogging"
        | "fmi2Reset"
        | "fmi2GetFMUstate"
        | "fmi2SetFMUstate"
        | "fmi2FreeFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate" => ANY,
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => &[Instantiated],
        "fmi2ExitInitializationMode" => &[Initialization],
        "fmi2Terminate" => &[Event, Continuous],
        "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" => GET,
        "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => SET,
        "fmi2GetEventIndicators" | "fmi2GetContinuousStates" => GET,
        "fmi2GetDirectionalDerivative" => GET,
        // Neither before initialization ends (the Reference FMUs' masks agree).
        "fmi2GetDerivatives" => &[Event, Continuous, Terminated],
        "fmi2GetNominalsOfContinuousStates" => &[Instantiated, Event, Continuous, Terminated],
        "fmi2SetTime" => &[Event, Continuous],
        "fmi2EnterEventMode" | "fmi2SetContinuousStates" | "fmi2CompletedIntegratorStep" => {
            &[Continuous]
        }
        "fmi2NewDiscreteStates" | "fmi2EnterContinuousTimeMode" => &[Event],
        _ => &[],
    }
}

#[test]
fn every_function_in_every_model_exchange_state_is_accepted_or_refused() {
    let fmu = fmu();
    let calls: Vec<_> = calls()
        .into_iter()
        .map(|(name, _, call)| (name, me_allowed(name), call))
        .collect();
    let allowed_somewhere = calls.iter().filter(|(_, a, _)| !a.is_empty()).count();
    assert_eq!(
        allowed_somewhere, 31,
        "all but the co-simulation and output-derivative calls"
    );
    state_walk::every_call_in_each_of(state_walk::ME_ALL, fmu, &calls, reach_me, |f, c| f.free(c));
}

/// `fmi2GetDerivatives` & co. with `n` values.
fn me_array(fmu: &Fmu, c: Component, name: &str, x: &mut [f64]) -> Status {
    let f: unsafe extern "C" fn(Component, *mut f64, usize) -> Status = fmu.symbol(name);
    unsafe { f(c, x.as_mut_ptr(), x.len()) }
}

/// The event information of `fmi2NewDiscreteStates`, as `fmi2Functions.h` lays it out.
#[repr(C)]
#[derive(Default)]
struct EventInfo {
    new_discrete_states_needed: c_int,
    terminate_simulation: c_int,
    nominals_changed: c_int,
    values_changed: c_int,
    next_event_time_defined: c_int,
    next_event_time: f64,
}

fn new_discrete_states(fmu: &Fmu, c: Component) -> EventInfo {
    let f: unsafe extern "C" fn(Component, *mut EventInfo) -> Status =
        fmu.symbol("fmi2NewDiscreteStates");
    let mut info = EventInfo::default();
    assert_eq!(unsafe { f(c, &mut info) }, OK);
    info
}

/// The event iteration: discrete updates until none is needed, then continuous time.
/// Returns the next time event.
fn event_iteration(fmu: &Fmu, c: Component) -> f64 {
    loop {
        let info = new_discrete_states(fmu, c);
        assert_eq!(info.terminate_simulation, 0);
        if info.new_discrete_states_needed == 0 {
            assert_eq!(fmu.call0("fmi2EnterContinuousTimeMode", c), OK);
            return if info.next_event_time_defined != 0 {
                info.next_event_time
            } else {
                f64::INFINITY
            };
        }
    }
}

/// A model-exchange master of the simplest kind: explicit Euler with step `h` from `t0`
/// to `t1`, stopping at time events, an event wherever an indicator changes sign. The
/// instance is in Continuous-Time Mode at `t0` with its next time event `next`. Returns
/// x.position and y.position after each step and the next time event at `t1`.
fn euler(fmu: &Fmu, c: Component, t0: f64, t1: f64, h: f64, mut next: f64) -> (Vec<[f64; 2]>, f64) {
    let set_time: unsafe extern "C" fn(Component, f64) -> Status = fmu.symbol("fmi2SetTime");
    let set_states: unsafe extern "C" fn(Component, *const f64, usize) -> Status =
        fmu.symbol("fmi2SetContinuousStates");
    let (mut x, mut dx) = (vec![0.0; STATES], vec![0.0; STATES]);
    let mut z = vec![0.0; INDICATORS];
    assert_eq!(me_array(fmu, c, "fmi2GetContinuousStates", &mut x), OK);
    assert_eq!(me_array(fmu, c, "fmi2GetEventIndicators", &mut z), OK);
    let mut t = t0;
    let mut positions = Vec::new();
    while t < t1 - 1e-12 {
        let t_next = (t + h).min(next).min(t1);
        assert_eq!(me_array(fmu, c, "fmi2GetDerivatives", &mut dx), OK);
        for (xi, di) in x.iter_mut().zip(&dx) {
            *xi += (t_next - t) * di;
        }
        t = t_next;
        assert_eq!(unsafe { set_time(c, t) }, OK);
        assert_eq!(unsafe { set_states(c, x.as_ptr(), STATES) }, OK);
        let before = z.clone();
        assert_eq!(me_array(fmu, c, "fmi2GetEventIndicators", &mut z), OK);
        let crossed = z.iter().zip(&before).any(|(a, b)| (*a > 0.0) != (*b > 0.0));
        if crossed || t >= next {
            assert_eq!(fmu.call0("fmi2EnterEventMode", c), OK);
            next = event_iteration(fmu, c);
            assert_eq!(me_array(fmu, c, "fmi2GetContinuousStates", &mut x), OK);
            assert_eq!(me_array(fmu, c, "fmi2GetEventIndicators", &mut z), OK);
        }
        let (_, p) = fmu.get_real(c, &[vr("x.position"), vr("y.position")]);
        positions.push([p[0], p[1]]);
    }
    (positions, next)
}

/// A model-exchange instance through initialization and the initial event iteration, in
/// Continuous-Time Mode at 0; returns it with its first time event.
fn me_started(fmu: &Fmu) -> (Component, usize, f64) {
    let (c, e) = reach_me(fmu, S::Event);
    let next = event_iteration(fmu, c);
    (c, e, next)
}

#[test]
fn model_exchange_state_round_trip_continues_identically_in_place_and_in_a_fresh_instance() {
    let fmu = fmu();
    let (c, _, next) = me_started(fmu);
    let (_, next) = euler(fmu, c, 0.0, 0.1, 1e-5, next);
    let get: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status =
        fmu.symbol("fmi2GetFMUstate");
    let set: unsafe extern "C" fn(Component, *mut c_void) -> Status = fmu.symbol("fmi2SetFMUstate");
    let mut saved: *mut c_void = std::ptr::null_mut();
    assert_eq!(unsafe { get(c, &mut saved) }, OK);
    let (first, _) = euler(fmu, c, 0.1, 0.2, 1e-5, next);
    assert_eq!(unsafe { set(c, saved) }, OK);
    let (again, _) = euler(fmu, c, 0.1, 0.2, 1e-5, next);
    assert_eq!(first, again, "restored in place");
    // Through bytes into a fresh model-exchange instance.
    let (status, bytes) = serialize(fmu, c, saved);
    assert_eq!(status, OK);
    let (fresh, _) = fmu.new_me_instance();
    let deserialize: unsafe extern "C" fn(
        Component,
        *const c_char,
        usize,
        *mut *mut c_void,
    ) -> Status = fmu.symbol("fmi2DeSerializeFMUstate");
    let mut restored: *mut c_void = std::ptr::null_mut();
    assert_eq!(
        unsafe { deserialize(fresh, bytes.as_ptr().cast(), bytes.len(), &mut restored) },
        OK
    );
    assert_eq!(unsafe { set(fresh, restored) }, OK);
    let (third, _) = euler(fmu, fresh, 0.1, 0.2, 1e-5, next);
    assert_eq!(first, third, "restored in a fresh instance");
    // The run vibrates: the x axis moved by more than 0.1 mm.
    let span = first.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max)
        - first.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
    assert!(span > 1e-4, "x moved {span} m");
    fmu.free(fresh);
    fmu.free(c);
}

#[test]
fn model_exchange_derivatives_follow_the_papers_equations_and_bad_arrays_are_refused() {
    let fmu = fmu();
    let (c, environment) = fmu.new_me_instance();
    assert_eq!(fmu.set_real(c, &[vr("x.ref")], &[1e-3]), OK);
    assert_eq!(fmu.setup(c, None), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    let stroke = fmu.get_real(c, &[vr("x.stroke")]).1[0];
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    let mut nominals = vec![0.0; STATES];
    assert_eq!(
        me_array(fmu, c, "fmi2GetNominalsOfContinuousStates", &mut nominals),
        OK
    );
    assert_eq!(nominals[0], stroke / 2.0, "x is scaled by the half stroke");
    assert!(nominals.iter().all(|&n| n > 0.0));
    event_iteration(fmu, c);
    // Move the piston to 0 while the reference stays at 1 mm: eq. 1's integral grows at
    // Ks (x_d - x).
    let mut x = vec![0.0; STATES];
    assert_eq!(me_array(fmu, c, "fmi2GetContinuousStates", &mut x), OK);
    assert_eq!(x[0], 1e-3, "the piston starts at its reference");
    x[0] = 0.0;
    let set_states: unsafe extern "C" fn(Component, *const f64, usize) -> Status =
        fmu.symbol("fmi2SetContinuousStates");
    assert_eq!(unsafe { set_states(c, x.as_ptr(), STATES) }, OK);
    let mut dx = vec![0.0; STATES];
    assert_eq!(me_array(fmu, c, "fmi2GetDerivatives", &mut dx), OK);
    let ks = fmu.get_real(c, &[vr("x.sensor_gain")]).1[0];
    let integral = vr("der(x.state.integral)");
    assert_eq!(fmu.get_real(c, &[integral]).1[0], dx[4]);
    assert!(
        (dx[4] - ks * 1e-3).abs() <= 1e-12 * ks,
        "{} vs {}",
        dx[4],
        ks * 1e-3
    );
    // The states the master set are the states the variables show.
    assert_eq!(fmu.get_real(c, &[vr("x.state.position")]).1[0], 0.0);
    // Wrong lengths and non-finite states are refused, naming the argument or the state.
    let mut short = vec![0.0; 10];
    assert_eq!(me_array(fmu, c, "fmi2GetDerivatives", &mut short), ERROR);
    x[2] = f64::NAN;
    assert_eq!(unsafe { set_states(c, x.as_ptr(), STATES) }, ERROR);
    assert_eq!(fmu.set_real(c, &[vr("x.state.p1")], &[2e5]), ERROR);
    let texts: Vec<String> = messages_of(environment)
        .into_iter()
        .map(|m| m.text)
        .collect();
    let has = |a: &str, b: &str| texts.iter().any(|t| t.contains(a) && t.contains(b));
    assert!(has("fmi2GetDerivatives", "nx"), "{texts:#?}");
    assert!(has("fmi2SetContinuousStates", "x.state.p1"), "{texts:#?}");
    assert!(has("fmi2SetReal", "x.state.p1"), "{texts:#?}");
    fmu.free(c);
}
