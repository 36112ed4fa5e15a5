//! The FMI 2.0 library as a C importer sees it, loaded with `libloading`: every function of
//! `fmi2Functions.h` in every state (legal calls succeed, illegal ones return Error with a
//! message naming the call and the state, none crashes), wrong GUID, unknown value
//! references, state round trips, the calling orders real importers use, reset, several
//! instances, and the logger contract.
//!
//! `unsafe` is needed to call a C library; the FMU's own code keeps its `unsafe` in its C
//! layers.
//!
//! Here the harness both walks share: reaching each state, every function with valid
//! arguments (`calls`); `co_simulation.rs` and `model_exchange.rs` the tests of each kind
//! of instance.

use crate::common;

use crate::state_walk::{self, ALL, S};
use common::fmi2::*;

use std::ffi::{c_char, c_int, c_uint, c_void, CString};
use std::path::PathBuf;
use std::sync::OnceLock;

use vibratory_wrist::fmi::model_description::guid;

mod co_simulation;
mod model_exchange;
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
