//! `fmi2GetDirectionalDerivative` and `fmi3GetDirectionalDerivative` of model exchange as
//! an importer calls them: the Jacobian-vector product of the state derivatives with
//! respect to the continuous states and the real inputs equals central differences of
//! `GetDerivatives` at random states in each friction mode (stuck at the start, sliding
//! forwards after a breakaway, sliding backwards after a reversal), with every effect off
//! and with effects on; value references that are no derivative or no state or input,
//! non-finite seeds, NULL arrays and (FMI 3.0) wrong lengths are refused with a message
//! naming them.
//!
//! `unsafe` is needed to call a C library.

use crate::common;
use common::loaded::messages_of;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use vibratory_wrist::model::axis::{self, AXIS_STATES};
use vibratory_wrist::model::wrist::{AXES, STATES, SUPPLY};
use vibratory_wrist::variables;

type Status = i32;
const OK: Status = 0;
const ERROR: Status = 3;

/// The inputs, in the order of the seed's last four components.
const INPUTS: [&str; 4] = ["x.ref", "y.ref", "x.load", "y.load"];

fn vr(name: &str) -> u32 {
    variables::by_name(name)
        .unwrap_or_else(|| panic!("{name}"))
        .value_reference
}

/// The value references of the continuous states, and of their derivatives, in state
/// order.
fn state_references() -> (Vec<u32>, Vec<u32>) {
    let states: Vec<u32> = variables::states()
        .iter()
        .map(|v| v.value_reference)
        .collect();
    let derivatives = (0..STATES)
        .map(|i| {
            variables::table()
                .iter()
                .find(|v| v.derivative_of() == Some(i))
                .expect("every state has its derivative")
                .value_reference
        })
        .collect();
    (states, derivatives)
}

/// A model-exchange instance of either standard, in Continuous-Time Mode.
trait Exchange {
    fn states(&self) -> Vec<f64>;
    fn set_states(&self, x: &[f64]);
    fn derivatives(&self) -> Vec<f64>;
    fn nominals(&self) -> Vec<f64>;
    fn set_real(&self, vrs: &[u32], values: &[f64]);
    /// GetDirectionalDerivative with `n_sensitivity` results (FMI 2.0: as many as
    /// unknowns) and `n_seed` seed values (FMI 2.0: as many as knowns).
    fn directional(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        n_sensitivity: usize,
    ) -> (Status, Vec<f64>);
    /// Event Mode, the discrete updates until none is needed, Continuous-Time Mode again.
    fn event(&self);
    fn messages(&self) -> Vec<String>;
}

struct Fmi2 {
    fmu: &'static common::fmi2::Fmu,
    c: common::fmi2::Component,
    environment: usize,
}

struct Fmi3 {
    fmu: &'static common::fmi3::Fmu,
    c: common::fmi3::Instance,
    environment: usize,
}

fn fmi2_fmu() -> &'static common::fmi2::Fmu {
    static FMU: std::sync::OnceLock<common::fmi2::Fmu> = std::sync::OnceLock::new();
    FMU.get_or_init(|| common::fmi2::open(&common::fmus("directional").0))
}

fn fmi3_fmu() -> &'static common::fmi3::Fmu {
    static FMU: std::sync::OnceLock<common::fmi3::Fmu> = std::sync::OnceLock::new();
    FMU.get_or_init(|| common::fmi3::open(&common::fmus("directional").1))
}

impl Fmi2 {
    /// An instance with the parameters `settings`, in Initialization Mode.
    fn initializing(settings: &[(&str, f64)]) -> Self {
        let fmu = fmi2_fmu();
        let (c, environment) = fmu.new_me_instance();
        for &(name, value) in settings {
            assert_eq!(fmu.set_real(c, &[vr(name)], &[value]), OK, "{name}");
        }
        assert_eq!(fmu.setup(c, Some(10.0)), OK);
        assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
        Self {
            fmu,
            c,
            environment,
        }
    }

    /// Through initialization and the first event iteration.
    fn started(settings: &[(&str, f64)]) -> Self {
        let me = Self::initializing(settings);
        assert_eq!(me.fmu.call0("fmi2ExitInitializationMode", me.c), OK);
        me.iterate();
        me
    }

    fn array(&self, name: &str, x: &mut [f64]) -> Status {
        let f: unsafe extern "C" fn(common::fmi2::Component, *mut f64, usize) -> Status =
            self.fmu.symbol(name);
        unsafe { f(self.c, x.as_mut_ptr(), x.len()) }
    }

    fn iterate(&self) {
        let f: unsafe extern "C" fn(common::fmi2::Component, *mut EventInfo) -> Status =
            self.fmu.symbol("fmi2NewDiscreteStates");
        loop {
            let mut info = EventInfo::default();
            assert_eq!(unsafe { f(self.c, &mut info) }, OK);
            if info.flags[0] == 0 {
                break;
            }
        }
        assert_eq!(self.fmu.call0("fmi2EnterContinuousTimeMode", self.c), OK);
    }
}

/// `fmi2EventInfo`: five `fmi2Boolean`s (the first: new discrete states needed), then the
/// next event time.
#[repr(C)]
#[derive(Default)]
struct EventInfo {
    flags: [i32; 5],
    next_event_time: f64,
}

impl Drop for Fmi2 {
    fn drop(&mut self) {
        self.fmu.free(self.c);
    }
}

impl Exchange for Fmi2 {
    fn states(&self) -> Vec<f64> {
        let mut x = vec![0.0; STATES];
        assert_eq!(self.array("fmi2GetContinuousStates", &mut x), OK);
        x
    }
    fn set_states(&self, x: &[f64]) {
        let f: unsafe extern "C" fn(common::fmi2::Component, *const f64, usize) -> Status =
            self.fmu.symbol("fmi2SetContinuousStates");
        assert_eq!(unsafe { f(self.c, x.as_ptr(), x.len()) }, OK);
    }
    fn derivatives(&self) -> Vec<f64> {
        let mut dx = vec![0.0; STATES];
        assert_eq!(self.array("fmi2GetDerivatives", &mut dx), OK);
        dx
    }
    fn nominals(&self) -> Vec<f64> {
        let mut n = vec![0.0; STATES];
        assert_eq!(self.array("fmi2GetNominalsOfContinuousStates", &mut n), OK);
        n
    }
    fn set_real(&self, vrs: &[u32], values: &[f64]) {
        assert_eq!(self.fmu.set_real(self.c, vrs, values), OK);
    }
    fn directional(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        n_sensitivity: usize,
    ) -> (Status, Vec<f64>) {
        fmi2_directional(self.fmu, self.c, unknowns, knowns, seed, n_sensitivity)
    }
    fn event(&self) {
        assert_eq!(self.fmu.call0("fmi2EnterEventMode", self.c), OK);
        self.iterate();
    }
    fn messages(&self) -> Vec<String> {
        messages_of(self.environment)
            .into_iter()
            .map(|m| m.text)
            .collect()
    }
}

/// `fmi2GetDirectionalDerivative`, its arrays as given (NULL when empty).
fn fmi2_directional(
    fmu: &common::fmi2::Fmu,
    c: common::fmi2::Component,
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
    n_sensitivity: usize,
) -> (Status, Vec<f64>) {
    let f: unsafe extern "C" fn(
        common::fmi2::Component,
        *const u32,
        usize,
        *const u32,
        usize,
        *const f64,
        *mut f64,
    ) -> Status = fmu.symbol("fmi2GetDirectionalDerivative");
    let mut sensitivity = vec![f64::NAN; n_sensitivity];
    let status = unsafe {
        f(
            c,
            pointer(unknowns),
            unknowns.len(),
            pointer(knowns),
            knowns.len(),
            pointer(seed),
            pointer_mut(&mut sensitivity),
        )
    };
    (status, sensitivity)
}

/// The array's data, or NULL when it is empty (an importer with nothing to pass).
fn pointer<T>(values: &[T]) -> *const T {
    if values.is_empty() {
        std::ptr::null()
    } else {
        values.as_ptr()
    }
}

fn pointer_mut<T>(values: &mut [T]) -> *mut T {
    if values.is_empty() {
        std::ptr::null_mut()
    } else {
        values.as_mut_ptr()
    }
}

impl Fmi3 {
    fn initializing(settings: &[(&str, f64)]) -> Self {
        let fmu = fmi3_fmu();
        let (c, environment) = fmu.instantiate_me();
        assert!(!c.is_null());
        for &(name, value) in settings {
            assert_eq!(fmu.set_f64(c, &[vr(name)], &[value]), OK, "{name}");
        }
        assert_eq!(fmu.enter_initialization(c, Some(10.0)), OK);
        Self {
            fmu,
            c,
            environment,
        }
    }

    fn started(settings: &[(&str, f64)]) -> Self {
        let me = Self::initializing(settings);
        assert_eq!(me.fmu.call0("fmi3ExitInitializationMode", me.c), OK);
        me.iterate();
        me
    }

    fn array(&self, name: &str, x: &mut [f64]) -> Status {
        let f: unsafe extern "C" fn(common::fmi3::Instance, *mut f64, usize) -> Status =
            self.fmu.symbol(name);
        unsafe { f(self.c, x.as_mut_ptr(), x.len()) }
    }

    fn iterate(&self) {
        let f: unsafe extern "C" fn(
            common::fmi3::Instance,
            *mut bool,
            *mut bool,
            *mut bool,
            *mut bool,
            *mut bool,
            *mut f64,
        ) -> Status = self.fmu.symbol("fmi3UpdateDiscreteStates");
        loop {
            let mut flags = [false; 5];
            let mut next = 0.0;
            let [again, terminate, nominals, values, defined] = &mut flags;
            let status = unsafe {
                f(
                    self.c, again, terminate, nominals, values, defined, &mut next,
                )
            };
            assert_eq!(status, OK);
            if !flags[0] {
                break;
            }
        }
        assert_eq!(self.fmu.call0("fmi3EnterContinuousTimeMode", self.c), OK);
    }
}

impl Drop for Fmi3 {
    fn drop(&mut self) {
        self.fmu.free(self.c);
    }
}

impl Exchange for Fmi3 {
    fn states(&self) -> Vec<f64> {
        let mut x = vec![0.0; STATES];
        assert_eq!(self.array("fmi3GetContinuousStates", &mut x), OK);
        x
    }
    fn set_states(&self, x: &[f64]) {
        let f: unsafe extern "C" fn(common::fmi3::Instance, *const f64, usize) -> Status =
            self.fmu.symbol("fmi3SetContinuousStates");
        assert_eq!(unsafe { f(self.c, x.as_ptr(), x.len()) }, OK);
    }
    fn derivatives(&self) -> Vec<f64> {
        let mut dx = vec![0.0; STATES];
        assert_eq!(self.array("fmi3GetContinuousStateDerivatives", &mut dx), OK);
        dx
    }
    fn nominals(&self) -> Vec<f64> {
        let mut n = vec![0.0; STATES];
        assert_eq!(self.array("fmi3GetNominalsOfContinuousStates", &mut n), OK);
        n
    }
    fn set_real(&self, vrs: &[u32], values: &[f64]) {
        assert_eq!(self.fmu.set_f64(self.c, vrs, values), OK);
    }
    fn directional(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        n_sensitivity: usize,
    ) -> (Status, Vec<f64>) {
        fmi3_directional(self.fmu, self.c, unknowns, knowns, seed, n_sensitivity)
    }
    fn event(&self) {
        assert_eq!(self.fmu.call0("fmi3EnterEventMode", self.c), OK);
        self.iterate();
    }
    fn messages(&self) -> Vec<String> {
        messages_of(self.environment)
            .into_iter()
            .map(|m| m.text)
            .collect()
    }
}

/// `fmi3GetDirectionalDerivative`, its arrays as given (NULL when empty).
fn fmi3_directional(
    fmu: &common::fmi3::Fmu,
    c: common::fmi3::Instance,
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
    n_sensitivity: usize,
) -> (Status, Vec<f64>) {
    let f: unsafe extern "C" fn(
        common::fmi3::Instance,
        *const u32,
        usize,
        *const u32,
        usize,
        *const f64,
        usize,
        *mut f64,
        usize,
    ) -> Status = fmu.symbol("fmi3GetDirectionalDerivative");
    let mut sensitivity = vec![f64::NAN; n_sensitivity];
    let status = unsafe {
        f(
            c,
            pointer(unknowns),
            unknowns.len(),
            pointer(knowns),
            knowns.len(),
            pointer(seed),
            seed.len(),
            pointer_mut(&mut sensitivity),
            n_sensitivity,
        )
    };
    (status, sensitivity)
}

/// Effects switched on through the FMU's parameters: leaks, the line, the spool, the
/// two-stage sensor, a spring load, pressure-loaded friction and wall heat flow on x; the
/// charging/discharging exponents and an orifice leak on y; the supply volume.
const EFFECTS_ON: &[(&str, f64)] = &[
    ("x.internal_leakage", 5e-11),
    ("x.external_leak_area", 1e-9),
    ("x.tube_volume", 0.4e-6),
    ("x.tube_time_constant", 3e-3),
    ("x.valve_time_constant", 2e-3),
    ("x.sensor_time_constant", 3e-3),
    ("x.sensor_filter_time_constant", 1e-3),
    ("x.load_stiffness", 200.0),
    ("x.friction_pressure_coefficient", 5e-6),
    ("x.friction_pressure_exponent", 0.8),
    ("x.wall_heat_conductance", 0.05),
    ("y.charging_exponent", 1.35),
    ("y.discharging_exponent", 1.1),
    ("y.internal_leak_area", 2e-9),
    ("supply_volume", 2e-5),
    ("supply_orifice_area", 2e-8),
];

/// A random state near the instance's (its velocities kept, so the friction mode and
/// branch stay those of the last event): pressures between the atmosphere and the
/// supply, spools part open.
fn random_state(base: &[f64], rng: &mut ChaCha8Rng) -> Vec<f64> {
    let defaults = vibratory_wrist::model::WristParams::default();
    let (patm, ps) = (defaults.atmospheric_pressure, defaults.supply_pressure);
    let mut x = base.to_vec();
    for a in 0..AXES {
        let y = &mut x[a * AXIS_STATES..(a + 1) * AXIS_STATES];
        let h = 0.5 * defaults.axis(a).stroke;
        y[axis::X] = h * rng.random_range(-0.8..0.8);
        for p in [axis::P1, axis::P2] {
            y[p] = rng.random_range(1.3 * patm..0.93 * ps);
        }
        y[axis::LINE1] = y[axis::P1] + rng.random_range(-2e4..2e4);
        y[axis::LINE2] = y[axis::P2] + rng.random_range(-2e4..2e4);
        for s in [axis::SENSOR, axis::SENSOR_FILTER] {
            y[s] = y[axis::X] + 0.1 * h * rng.random_range(-1.0..1.0);
        }
        for s in [axis::SPOOL1, axis::SPOOL2] {
            y[s] = rng.random_range(0.1..0.9);
        }
        for t in [axis::T1, axis::T2] {
            y[t] = rng.random_range(280.0..320.0);
        }
    }
    x[SUPPLY] = ps * rng.random_range(0.95..0.99);
    x
}

/// Central differences of the derivatives along `seed` (states, then the four inputs at
/// `inputs`), step `h` of it.
fn central_difference(
    me: &dyn Exchange,
    x: &[f64],
    inputs: &[f64],
    seed: &[f64],
    h: f64,
) -> Vec<f64> {
    let input_vrs: Vec<u32> = INPUTS.iter().map(|n| vr(n)).collect();
    let at = |sign: f64| {
        let shifted = |values: &[f64], from: usize| -> Vec<f64> {
            values
                .iter()
                .enumerate()
                .map(|(i, v)| v + sign * h * seed[from + i])
                .collect()
        };
        me.set_states(&shifted(x, 0));
        me.set_real(&input_vrs, &shifted(inputs, STATES));
        me.derivatives()
    };
    let (plus, minus) = (at(1.0), at(-1.0));
    me.set_states(x);
    me.set_real(&input_vrs, inputs);
    plus.iter()
        .zip(&minus)
        .map(|(p, m)| (p - m) / (2.0 * h))
        .collect()
}

/// The largest difference of `a` and `b` relative to the largest component of `a`, each
/// component divided by its state's nominal.
fn scaled_difference(nominals: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let size = a
        .iter()
        .zip(nominals)
        .map(|(x, n)| (x / n).abs())
        .fold(0.0, f64::max);
    let error = a
        .iter()
        .zip(b)
        .zip(nominals)
        .map(|((x, y), n)| ((x - y) / n).abs())
        .fold(0.0, f64::max);
    error / size.max(f64::MIN_POSITIVE)
}

/// `samples` random states near the instance's: the directional derivative of every
/// derivative along a random seed of every state and input equals central differences,
/// and a few derivatives along a few knowns, reordered, are the matching entries.
fn check_states(me: &dyn Exchange, samples: usize, rng: &mut ChaCha8Rng, label: &str) {
    let (states, derivatives) = state_references();
    let knowns: Vec<u32> = states
        .iter()
        .copied()
        .chain(INPUTS.iter().map(|n| vr(n)))
        .collect();
    let nominals = me.nominals();
    let scales: Vec<f64> = nominals
        .iter()
        .copied()
        .chain([2e-3, 2e-3, 5.0, 5.0])
        .collect();
    let base = me.states();
    for sample in 0..samples {
        let x = random_state(&base, rng);
        let inputs: Vec<f64> = scales[STATES..]
            .iter()
            .map(|s| 0.5 * s * rng.random_range(-1.0..1.0))
            .collect();
        me.set_states(&x);
        me.set_real(&INPUTS.map(vr), &inputs);
        let seed: Vec<f64> = scales
            .iter()
            .map(|s| s * rng.random_range(-1.0..1.0))
            .collect();
        let (status, exact) = me.directional(&derivatives, &knowns, &seed, STATES);
        assert_eq!(status, OK, "{label}: {:?}", me.messages());
        let fd = central_difference(me, &x, &inputs, &seed, 1e-6);
        let error = scaled_difference(&nominals, &exact, &fd);
        assert!(
            error <= 1e-6,
            "{label}, sample {sample}: relative error {error:e}\nexact {exact:?}\nfd {fd:?}"
        );
        // der(y.p2) and der(x.velocity) along x.load and x.p1 only.
        let (p2, v) = (AXIS_STATES + axis::P2, axis::V);
        let few = [derivatives[p2], derivatives[v]];
        let (status, part) =
            me.directional(&few, &[vr("x.load"), states[axis::P1]], &[1.0, 2.0], 2);
        assert_eq!(status, OK);
        let mut single = vec![0.0; STATES + 4];
        (single[STATES + 2], single[axis::P1]) = (1.0, 2.0);
        let (_, full) = me.directional(&derivatives, &knowns, &single, STATES);
        assert_eq!(part, [full[p2], full[v]], "{label}");
    }
}

/// Whether axis `a` is stuck: its position and velocity do not move.
fn stuck(me: &dyn Exchange, a: usize) -> bool {
    let dx = me.derivatives();
    dx[a * AXIS_STATES + axis::X] == 0.0 && dx[a * AXIS_STATES + axis::V] == 0.0
}

/// Sets chamber pressures driving both pistons hard towards `direction` at velocity `v`,
/// and makes the event that follows (a breakaway, a reversal).
fn drive(me: &dyn Exchange, direction: f64, v: f64) {
    let mut x = me.states();
    for a in 0..AXES {
        let y = &mut x[a * AXIS_STATES..(a + 1) * AXIS_STATES];
        let (high, low) = (5.0e5, 1.3e5);
        (y[axis::P1], y[axis::P2]) = if direction > 0.0 {
            (high, low)
        } else {
            (low, high)
        };
        y[axis::V] = v;
    }
    me.set_states(&x);
    me.event();
}

/// The walk through the friction modes of one instance, checked in each.
fn check_every_mode(me: &dyn Exchange, label: &str) {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    assert!(
        (0..AXES).all(|a| stuck(me, a)),
        "{label}: at rest at the start"
    );
    check_states(me, 5, &mut rng, &format!("{label}, stuck"));
    drive(me, 1.0, 0.0);
    assert!((0..AXES).all(|a| !stuck(me, a)), "{label}: broken loose");
    check_states(me, 5, &mut rng, &format!("{label}, sliding forwards"));
    drive(me, -1.0, -0.05);
    assert!((0..AXES).all(|a| !stuck(me, a)), "{label}: reversed");
    check_states(me, 5, &mut rng, &format!("{label}, sliding backwards"));
}

#[test]
fn fmi2_directional_derivatives_match_central_differences_in_each_friction_mode() {
    check_every_mode(&Fmi2::started(&[]), "FMI 2.0");
    check_every_mode(&Fmi2::started(EFFECTS_ON), "FMI 2.0, effects on");
}

#[test]
fn fmi3_directional_derivatives_match_central_differences_in_each_friction_mode() {
    check_every_mode(&Fmi3::started(&[]), "FMI 3.0");
    check_every_mode(&Fmi3::started(EFFECTS_ON), "FMI 3.0, effects on");
}

/// The refusals both standards share, each with a message naming what is wrong.
fn check_refusals(me: &dyn Exchange, label: &str) {
    let (states, derivatives) = state_references();
    let d = [derivatives[0]];
    let k = [states[0]];
    let cases: [(&[u32], &[u32], &str); 4] = [
        (&[vr("x.mass")], &k, "x.mass"),
        (&d, &[vr("x.position")], "x.position"),
        (&[states[1]], &k, "x.state.velocity"),
        (&d, &[99_999], "99999"),
    ];
    for (unknowns, knowns, named) in cases {
        let (status, _) = me.directional(unknowns, knowns, &[1.0], unknowns.len());
        assert_eq!(status, ERROR, "{label}: {named}");
        let texts = me.messages();
        assert!(
            texts
                .iter()
                .any(|t| t.contains("DirectionalDerivative") && t.contains(named)),
            "{label}: {named}: {texts:#?}"
        );
    }
    let mass = format!("x.mass (value reference {})", vr("x.mass"));
    assert!(me.messages().iter().any(|t| t.contains(&mass)), "{label}");
    let (status, _) = me.directional(&d, &[vr("x.load")], &[f64::NAN], 1);
    assert_eq!(status, ERROR, "{label}: a NaN seed");
    let texts = me.messages();
    assert!(
        texts
            .iter()
            .any(|t| t.contains("seed of x.load must be finite")),
        "{label}: {texts:#?}"
    );
}

#[test]
fn fmi2_directional_derivatives_refuse_what_is_no_derivative_state_or_input_and_null_arrays() {
    let me = Fmi2::started(&[]);
    check_refusals(&me, "FMI 2.0");
    let (_, derivatives) = state_references();
    // A NULL seed for one known.
    let f: unsafe extern "C" fn(
        common::fmi2::Component,
        *const u32,
        usize,
        *const u32,
        usize,
        *const f64,
        *mut f64,
    ) -> Status = me.fmu.symbol("fmi2GetDirectionalDerivative");
    let mut out = [0.0];
    let known = [vr("x.ref")];
    let status = unsafe {
        f(
            me.c,
            derivatives.as_ptr(),
            1,
            known.as_ptr(),
            1,
            std::ptr::null(),
            out.as_mut_ptr(),
        )
    };
    assert_eq!(status, ERROR);
    assert!(
        me.messages().iter().any(|t| t.contains("dvKnown")),
        "{:#?}",
        me.messages()
    );
    // No unknowns, no knowns: nothing to compute, nothing wrong.
    assert_eq!(me.directional(&[], &[], &[], 0).0, OK);
}

#[test]
fn fmi3_directional_derivatives_refuse_wrong_references_wrong_lengths_and_null_arrays() {
    let me = Fmi3::started(&[]);
    check_refusals(&me, "FMI 3.0");
    let (states, derivatives) = state_references();
    let (d, k) = ([derivatives[0]], [states[0]]);
    assert_eq!(me.directional(&d, &k, &[1.0, 2.0], 1).0, ERROR);
    assert_eq!(me.directional(&d, &k, &[1.0], 2).0, ERROR);
    let f: unsafe extern "C" fn(
        common::fmi3::Instance,
        *const u32,
        usize,
        *const u32,
        usize,
        *const f64,
        usize,
        *mut f64,
        usize,
    ) -> Status = me.fmu.symbol("fmi3GetDirectionalDerivative");
    let mut out = [0.0];
    let null_seed = unsafe {
        f(
            me.c,
            d.as_ptr(),
            1,
            k.as_ptr(),
            1,
            std::ptr::null(),
            1,
            out.as_mut_ptr(),
            1,
        )
    };
    assert_eq!(null_seed, ERROR);
    let texts = me.messages();
    for named in [
        "nSeed = 2 but nKnowns = 1",
        "nSensitivity = 2 but nUnknowns = 1",
        "seed is NULL",
    ] {
        assert!(
            texts.iter().any(|t| t.contains(named)),
            "{named}: {texts:#?}"
        );
    }
}

/// In Initialization Mode the directional derivatives are of the initial state; FMI 2.0
/// gives no derivatives there (section 3.2.3) and no nominals, as the standard says.
#[test]
fn in_initialization_mode_directional_derivatives_are_given_and_fmi2_derivatives_are_not() {
    let (states, derivatives) = state_references();
    let two = Fmi2::initializing(&[]);
    let (status, at_start) = two.directional(&derivatives, &states, &[1.0; STATES], STATES);
    assert_eq!(status, OK, "{:#?}", two.messages());
    let mut dx = vec![0.0; STATES];
    assert_eq!(two.array("fmi2GetDerivatives", &mut dx), ERROR);
    assert_eq!(
        two.array("fmi2GetNominalsOfContinuousStates", &mut dx),
        ERROR
    );
    let texts = two.messages();
    for call in ["fmi2GetDerivatives", "fmi2GetNominalsOfContinuousStates"] {
        assert!(
            texts
                .iter()
                .any(|t| t.contains(call) && t.contains("InitializationMode")),
            "{call}: {texts:#?}"
        );
    }
    let three = Fmi3::initializing(&[]);
    let (status, also) = three.directional(&derivatives, &states, &[1.0; STATES], STATES);
    assert_eq!(status, OK);
    assert_eq!(at_start, also, "both standards, one model");
}
