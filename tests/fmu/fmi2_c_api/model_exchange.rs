//! A model-exchange instance: every function in every state, its state round trip, its
//! derivatives and the refusal of bad arrays.

use super::*;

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
