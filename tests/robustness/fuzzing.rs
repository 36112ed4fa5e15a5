//! Random call sequences through the C APIs of both FMI versions: no crash, no hang, no
//! memory growth, and fresh instances still working.

use super::*;

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

/// Random sequences per FMI version (a few seconds each).
const SEQUENCES: u32 = 20_000;

/// The sequences to run: [`SEQUENCES`], or `WRIST_FUZZ_SEQUENCES` when set (the memcheck
/// run of `build-tools memcheck` under valgrind, some 30 times slower, runs fewer).
fn fuzz_sequences() -> u32 {
    std::env::var("WRIST_FUZZ_SEQUENCES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(SEQUENCES)
}

/// Under valgrind (`WRIST_MEMCHECK` set) the resident set is valgrind's, not the FMU's:
/// memcheck judges the memory there, so the resident-set bounds are not applied.
fn under_memcheck() -> bool {
    std::env::var_os("WRIST_MEMCHECK").is_some()
}
/// Growth of the resident set allowed over one version's fuzzing, bytes: a leaked saved
/// state (8 KiB serialized, more in memory) per thousand sequences would already exceed it,
/// while the other tests of this file, running in parallel, may move it by a little.
const FUZZ_RSS_BOUND: usize = 8 << 20;
/// Longest random sequence.
const LONGEST: usize = 30;
/// Longest ordinary step the harness draws, s, so that 5000 sequences take seconds; the
/// others are degenerate (zero, negative, NaN, infinite, 1000 s, 1e300 s), which the FMU
/// refuses: the huge ones by its 100 s limit on one doStep, with or without a stop time.
const LONGEST_STEP: f64 = 0.1;
/// Longest stop time the harness sets, s.
const STOP_MAX: f64 = 2.0;

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        -10.0..10.0f64,
        any::<f64>(),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(1e300),
        Just(-1e300),
        Just(0.0),
        Just(f64::MIN_POSITIVE),
    ]
}

fn value_reference() -> impl Strategy<Value = u32> {
    let n = variables::table().len() as u32;
    prop_oneof![4 => 0..n, 1 => n..n + 100, 1 => Just(u32::MAX)]
}

fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        0.0..LONGEST_STEP,
        Just(0.0),
        Just(-1.0),
        Just(-0.01),
        Just(1e3),
        Just(1e300),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::MIN_POSITIVE),
    ]
}

fn stop_time() -> impl Strategy<Value = Option<f64>> {
    prop_oneof![
        Just(None),
        (0.0..STOP_MAX).prop_map(Some),
        Just(Some(-1.0)),
        Just(Some(f64::NAN)),
        Just(Some(f64::INFINITY)),
    ]
}

/// One FMI call with its arguments (the same operations for both versions).
#[derive(Debug, Clone)]
enum Op {
    Setup(Option<f64>),
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    SetReal(Vec<u32>, Vec<f64>),
    GetReal(Vec<u32>),
    SetInteger(u32, i32),
    GetBoolean(u32),
    /// Step from the harness's idea of the current time (or from a random time) by h.
    DoStep(Option<f64>, f64),
    GetState,
    SetState(usize),
    FreeState(usize),
    /// Serialize state `i`, deserialize the bytes (truncated if asked).
    RoundTrip(usize, bool),
    DebugLogging(bool),
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        1 => stop_time().prop_map(Op::Setup),
        1 => Just(Op::EnterInit),
        1 => Just(Op::ExitInit),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        1 => (1usize..4)
            .prop_flat_map(|n| (
                prop::collection::vec(value_reference(), n),
                prop::collection::vec(value(), n)
            ))
            .prop_map(|(v, x)| Op::SetReal(v, x)),
        1 => prop::collection::vec(value_reference(), 0..4).prop_map(Op::GetReal),
        1 => (value_reference(), any::<i32>()).prop_map(|(v, x)| Op::SetInteger(v, x)),
        1 => value_reference().prop_map(Op::GetBoolean),
        4 => (prop::bool::weighted(0.2), value(), step_size())
            .prop_map(|(random, t, h)| Op::DoStep(random.then_some(t), h)),
        1 => Just(Op::GetState),
        1 => (0usize..4).prop_map(Op::SetState),
        1 => (0usize..4).prop_map(Op::FreeState),
        1 => (0usize..4, any::<bool>()).prop_map(|(i, t)| Op::RoundTrip(i, t)),
        1 => any::<bool>().prop_map(Op::DebugLogging),
    ]
}

static SEQUENCES_RUN: AtomicUsize = AtomicUsize::new(0);
static CALLS_RUN: AtomicUsize = AtomicUsize::new(0);

/// What the harness tracks of an instance: its time, to step from it.
struct Tracked {
    time: f64,
}

impl Tracked {
    fn fresh() -> Self {
        Self { time: 0.0 }
    }
}

/// The FMI 2.0 side of the fuzzer: runs `ops` on a fresh instance and returns every status.
fn fuzz2(fmu: &Fmu, ops: &[Op]) -> Vec<c_int> {
    type V = *mut c_void;
    let (c, environment) = fmu.new_instance();
    let mut states: Vec<V> = Vec::new();
    let mut tracked = Tracked::fresh();
    let mut statuses = Vec::new();
    let get_state: unsafe extern "C" fn(Component, *mut V) -> c_int = fmu.symbol("fmi2GetFMUstate");
    let set_state: unsafe extern "C" fn(Component, V) -> c_int = fmu.symbol("fmi2SetFMUstate");
    let free_state: unsafe extern "C" fn(Component, *mut V) -> c_int =
        fmu.symbol("fmi2FreeFMUstate");
    let deserialize: unsafe extern "C" fn(Component, *const c_char, usize, *mut V) -> c_int =
        fmu.symbol("fmi2DeSerializeFMUstate");
    let set_integer: unsafe extern "C" fn(Component, *const c_uint, usize, *const c_int) -> c_int =
        fmu.symbol("fmi2SetInteger");
    let get_boolean: unsafe extern "C" fn(Component, *const c_uint, usize, *mut c_int) -> c_int =
        fmu.symbol("fmi2GetBoolean");
    let logging: unsafe extern "C" fn(Component, c_int, usize, *const *const c_char) -> c_int =
        fmu.symbol("fmi2SetDebugLogging");
    for op in ops {
        let status = match op {
            Op::Setup(stop) => fmu.setup(c, *stop),
            Op::EnterInit => fmu.call0("fmi2EnterInitializationMode", c),
            Op::ExitInit => fmu.call0("fmi2ExitInitializationMode", c),
            Op::Terminate => fmu.call0("fmi2Terminate", c),
            Op::Reset => {
                tracked = Tracked::fresh();
                fmu.call0("fmi2Reset", c)
            }
            Op::SetReal(vrs, values) => fmu.set_real(c, vrs, values),
            Op::GetReal(vrs) => fmu.get_real(c, vrs).0,
            Op::SetInteger(vr, x) => unsafe { set_integer(c, vr, 1, x) },
            Op::GetBoolean(vr) => {
                let mut x = 0;
                unsafe { get_boolean(c, vr, 1, &mut x) }
            }
            Op::DoStep(t, h) => {
                let s = fmu.do_step(c, t.unwrap_or(tracked.time), *h);
                if s == OK {
                    tracked.time = t.unwrap_or(tracked.time) + h;
                }
                s
            }
            Op::GetState => {
                let mut s: V = std::ptr::null_mut();
                let status = unsafe { get_state(c, &mut s) };
                if status == OK {
                    states.push(s);
                }
                status
            }
            Op::SetState(i) => match states.get(*i) {
                Some(&s) => unsafe { set_state(c, s) },
                None => continue,
            },
            Op::FreeState(i) => {
                if *i >= states.len() {
                    continue;
                }
                let mut s = states.remove(*i);
                unsafe { free_state(c, &mut s) }
            }
            Op::RoundTrip(i, truncate) => match states.get(*i) {
                Some(&s) => {
                    let (status, bytes) = fmi2::serialize(fmu, c, s);
                    statuses.push(status);
                    let n = bytes.len().saturating_sub(usize::from(*truncate));
                    let mut copy: V = std::ptr::null_mut();
                    let status = unsafe { deserialize(c, bytes.as_ptr().cast(), n, &mut copy) };
                    if status == OK {
                        states.push(copy);
                    }
                    status
                }
                None => continue,
            },
            Op::DebugLogging(on) => unsafe { logging(c, c_int::from(*on), 0, std::ptr::null()) },
        };
        statuses.push(status);
    }
    for mut s in states {
        statuses.push(unsafe { free_state(c, &mut s) });
    }
    fmu.free(c);
    fmi2::discard_messages(environment);
    statuses
}

/// The FMI 3.0 side of the fuzzer.
fn fuzz3(fmu: &fmi3::Fmu, ops: &[Op]) -> Vec<c_int> {
    type V = *mut c_void;
    let (c, environment) = fmu.instantiate(
        vibratory_wrist::fmi::model_description::guid(),
        &fmu.resources,
        false,
    );
    assert!(!c.is_null());
    let mut states: Vec<V> = Vec::new();
    let mut tracked = Tracked::fresh();
    let mut statuses = Vec::new();
    let get_state: unsafe extern "C" fn(V, *mut V) -> c_int = fmu.symbol("fmi3GetFMUState");
    let set_state: unsafe extern "C" fn(V, V) -> c_int = fmu.symbol("fmi3SetFMUState");
    let free_state: unsafe extern "C" fn(V, *mut V) -> c_int = fmu.symbol("fmi3FreeFMUState");
    let deserialize: unsafe extern "C" fn(V, *const u8, usize, *mut V) -> c_int =
        fmu.symbol("fmi3DeserializeFMUState");
    let set_int32: unsafe extern "C" fn(V, *const u32, usize, *const i32, usize) -> c_int =
        fmu.symbol("fmi3SetInt32");
    let get_boolean: unsafe extern "C" fn(V, *const u32, usize, *mut bool, usize) -> c_int =
        fmu.symbol("fmi3GetBoolean");
    let logging: unsafe extern "C" fn(V, bool, usize, *const *const c_char) -> c_int =
        fmu.symbol("fmi3SetDebugLogging");
    let do_step: unsafe extern "C" fn(
        V,
        f64,
        f64,
        bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut f64,
    ) -> c_int = fmu.symbol("fmi3DoStep");
    let enter: unsafe extern "C" fn(V, bool, f64, f64, bool, f64) -> c_int =
        fmu.symbol("fmi3EnterInitializationMode");
    for op in ops {
        let status = match op {
            Op::Setup(stop) => unsafe {
                enter(c, false, 0.0, 0.0, stop.is_some(), stop.unwrap_or(0.0))
            },
            // FMI 3.0 has no fmi3SetupExperiment: enter initialization without a stop time.
            Op::EnterInit => fmu.enter_initialization(c, None),
            Op::ExitInit => fmu.call0("fmi3ExitInitializationMode", c),
            Op::Terminate => fmu.call0("fmi3Terminate", c),
            Op::Reset => {
                tracked = Tracked::fresh();
                fmu.call0("fmi3Reset", c)
            }
            Op::SetReal(vrs, values) => fmu.set_f64(c, vrs, values),
            Op::GetReal(vrs) => fmu.get_f64(c, vrs).0,
            Op::SetInteger(vr, x) => unsafe { set_int32(c, vr, 1, x, 1) },
            Op::GetBoolean(vr) => {
                let mut x = [false; 2];
                // nValues 2 for one scalar: a mismatch the FMU must refuse or handle.
                unsafe { get_boolean(c, vr, 1, x.as_mut_ptr(), 1 + (*vr as usize & 1)) }
            }
            Op::DoStep(t, h) => {
                let (mut a, mut b, mut e, mut last) = (false, false, false, 0.0);
                let t0 = t.unwrap_or(tracked.time);
                let s = unsafe { do_step(c, t0, *h, false, &mut a, &mut b, &mut e, &mut last) };
                if s == OK {
                    tracked.time = t0 + h;
                }
                s
            }
            Op::GetState => {
                let mut s: V = std::ptr::null_mut();
                let status = unsafe { get_state(c, &mut s) };
                if status == OK {
                    states.push(s);
                }
                status
            }
            Op::SetState(i) => match states.get(*i) {
                Some(&s) => unsafe { set_state(c, s) },
                None => continue,
            },
            Op::FreeState(i) => {
                if *i >= states.len() {
                    continue;
                }
                let mut s = states.remove(*i);
                unsafe { free_state(c, &mut s) }
            }
            Op::RoundTrip(i, truncate) => match states.get(*i) {
                Some(&s) => {
                    let (status, bytes) = fmi3::serialize(fmu, c, s);
                    statuses.push(status);
                    let n = bytes.len().saturating_sub(usize::from(*truncate));
                    let mut copy: V = std::ptr::null_mut();
                    let status = unsafe { deserialize(c, bytes.as_ptr(), n, &mut copy) };
                    if status == OK {
                        states.push(copy);
                    }
                    status
                }
                None => continue,
            },
            Op::DebugLogging(on) => unsafe { logging(c, *on, 0, std::ptr::null()) },
        };
        statuses.push(status);
    }
    for mut s in states {
        statuses.push(unsafe { free_state(c, &mut s) });
    }
    fmu.free(c);
    fmi3::discard_messages(environment);
    statuses
}

fn fuzz(
    name: &str,
    defined: std::ops::RangeInclusive<c_int>,
    run: impl Fn(&[Op]) -> Vec<c_int>,
    still_works: impl Fn(),
) {
    let (sequences, calls) = (SEQUENCES_RUN.load(Relaxed), CALLS_RUN.load(Relaxed));
    let start = Instant::now();
    let rss_before = rss();
    let mut runner = TestRunner::new(Config {
        cases: fuzz_sequences(),
        failure_persistence: None,
        ..Config::default()
    });
    runner
        .run(&prop::collection::vec(op(), 1..=LONGEST), |ops| {
            let statuses = run(&ops);
            SEQUENCES_RUN.fetch_add(1, Relaxed);
            CALLS_RUN.fetch_add(statuses.len(), Relaxed);
            for s in &statuses {
                prop_assert!(
                    defined.contains(s),
                    "undefined status {} in {:?}",
                    s,
                    statuses
                );
            }
            still_works();
            Ok(())
        })
        .unwrap();
    let rss_after = rss();
    println!(
        "fuzz {name}: {} sequences, {} calls in {:.1} s, RSS {rss_before} -> {rss_after} bytes",
        SEQUENCES_RUN.load(Relaxed) - sequences,
        CALLS_RUN.load(Relaxed) - calls,
        start.elapsed().as_secs_f64()
    );
    assert!(
        under_memcheck() || rss_after < rss_before + FUZZ_RSS_BOUND,
        "{name}: RSS {rss_before} -> {rss_after} over the fuzzing"
    );
}

#[test]
fn random_fmi2_and_fmi3_call_sequences_never_crash_and_leave_fresh_instances_working() {
    let f2 = fmu2();
    // fmi2OK .. fmi2Pending.
    fuzz(
        "FMI 2.0",
        0..=5,
        |ops| fuzz2(f2, ops),
        || {
            let (c, environment) = f2.initialized();
            let run = f2.run(c, 0.0, 0.1, 0.01);
            assert!(run.iter().flatten().all(|v| v.is_finite()));
            f2.free(c);
            fmi2::discard_messages(environment);
        },
    );
    let f3 = fmu3();
    // fmi3OK .. fmi3Fatal.
    fuzz(
        "FMI 3.0",
        0..=4,
        |ops| fuzz3(f3, ops),
        || {
            let (c, environment) = f3.instantiate(
                vibratory_wrist::fmi::model_description::guid(),
                &f3.resources,
                false,
            );
            assert_eq!(f3.enter_initialization(c, Some(1.0)), OK);
            assert_eq!(f3.call0("fmi3ExitInitializationMode", c), OK);
            let run = f3.run(c, 0.0, 0.1, 0.01);
            assert!(run.iter().flatten().all(|v| v.is_finite()));
            f3.free(c);
            fmi3::discard_messages(environment);
        },
    );
    println!(
        "fuzz total: {} sequences, {} calls",
        SEQUENCES_RUN.load(Relaxed),
        CALLS_RUN.load(Relaxed)
    );
}
