//! The state machine walk both C-API tests make, for co-simulation (FMI 2.0 section 4.2.4,
//! FMI 3.0 section 4.2.5) and for model exchange (FMI 2.0 section 3.2.3, FMI 3.0 section
//! 3.2): every function with an instance argument called in every state of a fresh
//! instance, answered OK where the standard allows the call and Error with a message
//! naming the call and the state where it does not.

use std::ffi::c_void;

use crate::common::loaded::{messages_of, Message};

/// The states an importer can put an instance in (Step: co-simulation only; Event and
/// Continuous: model exchange only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum S {
    Instantiated,
    Initialization,
    Step,
    Event,
    Continuous,
    Terminated,
}

/// The states of a co-simulation instance.
pub const ALL: &[S] = &[S::Instantiated, S::Initialization, S::Step, S::Terminated];
/// The states of a model-exchange instance.
pub const ME_ALL: &[S] = &[
    S::Instantiated,
    S::Initialization,
    S::Event,
    S::Continuous,
    S::Terminated,
];

/// The state's name as the FMUs' messages spell it.
pub fn state_name(s: S) -> &'static str {
    match s {
        S::Instantiated => "Instantiated",
        S::Initialization => "InitializationMode",
        S::Step => "StepMode",
        S::Event => "EventMode",
        S::Continuous => "ContinuousTimeMode",
        S::Terminated => "Terminated",
    }
}

/// A call of one exported function on an instance of `F`'s FMU, returning its status.
pub type Call<F> = Box<dyn Fn(&F, *mut c_void) -> i32>;

/// Calls each of `calls` (name, states it is allowed in, call) in every co-simulation
/// state, on an instance `reach` brings there (returning it and its environment) and
/// `free` frees.
pub fn every_call_in_every_state<F>(
    fmu: &F,
    calls: &[(&'static str, &'static [S], Call<F>)],
    reach: impl Fn(&F, S) -> (*mut c_void, usize),
    free: impl Fn(&F, *mut c_void),
) {
    every_call_in_each_of(ALL, fmu, calls, reach, free);
}

/// [`every_call_in_every_state`] over the given `states`.
pub fn every_call_in_each_of<F>(
    states: &[S],
    fmu: &F,
    calls: &[(&'static str, &'static [S], Call<F>)],
    reach: impl Fn(&F, S) -> (*mut c_void, usize),
    free: impl Fn(&F, *mut c_void),
) {
    const OK: i32 = 0;
    const ERROR: i32 = 3;
    for &state in states {
        for (name, allowed, call) in calls {
            let (c, environment) = reach(fmu, state);
            let status = call(fmu, c);
            let messages = messages_of(environment);
            if allowed.contains(&state) {
                assert_eq!(status, OK, "{name} in {state:?}: {messages:#?}");
            } else {
                assert_eq!(status, ERROR, "{name} in {state:?} must be refused");
                let named = |m: &Message| {
                    m.status == ERROR
                        && m.category == "logStatusError"
                        && m.text.contains(name)
                        && m.text.contains(state_name(state))
                };
                assert!(
                    messages.iter().any(named),
                    "{name} in {state:?}: no message naming call and state: {messages:#?}"
                );
            }
            free(fmu, c);
        }
    }
}
