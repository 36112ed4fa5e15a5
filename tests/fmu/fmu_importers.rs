//! Each built FMU loaded by an independent master (the `fmi-rs` crate, the Rust sibling of
//! fmpy): its model description validates, it instantiates, initializes and steps, and its
//! outputs equal the native simulator's for the same parameters and inputs.
//!
//! Inputs are held over each communication step by a co-simulation master, so the native
//! reference is driven the same way: `Simulation::advance_to` over each communication
//! interval with the inputs of its start, to the end time the master computes (current
//! time plus step size). The model is sensitive to the last bit of the step end times: the
//! comparator is sampled on the RK4 grid, so `(k + 1) * h` instead of `k * h + h` changes
//! the valve timing and moves x by ~2e-5 m within a second.

use crate::common;

use fmi_rs::fmi2::builder::FMU2Builder;
use fmi_rs::fmi2::types::fmi2Status;
use fmi_rs::fmi3::builder::FMU3Builder;
use fmi_rs::fmi3::types::fmi3Status;
use vibratory_wrist::model::{AxisInput, Inputs};
use vibratory_wrist::simulation::{Configuration, Simulation};

const STEP: f64 = 1e-3;

/// fmi-rs 0.3.4 checks structured variable names with a bison/flex parser that keeps
/// global state: two threads validating at once crashed this test binary (SIGSEGV in
/// `yysyntax_error`). Validation is serialized.
static VALIDATION: std::sync::Mutex<()> = std::sync::Mutex::new(());
const STEPS: usize = 800;

/// The input schedule of the comparison: reference steps on both axes and a load on x.
fn inputs_at(t: f64) -> Inputs {
    Inputs {
        axes: [
            AxisInput {
                reference: if t >= 0.2 { 1.0e-3 } else { 0.0 },
                load: if t >= 0.45 { 8.0 } else { 0.0 },
            },
            AxisInput {
                reference: if t >= 0.1 { -0.5e-3 } else { 0.0 },
                load: 0.0,
            },
        ],
    }
}

/// Parameters set through the FMU (by the names of its model description) and the same
/// parameters set directly in the native configuration.
const PARAMETERS: [(&str, f64); 3] = [
    ("x.mass", 3.15),
    ("x.carrier_frequency", 10.0),
    ("y.orifice_area", 8.461e-8),
];

fn native_configuration() -> Configuration {
    let mut c = Configuration::default();
    c.params.x.mass = 3.15;
    c.params.x.carrier_frequency = 10.0;
    c.params.y.orifice_area = 8.461e-8;
    c
}

const OUTPUTS: [&str; 4] = ["x.position", "y.position", "x.p1", "y.p2"];

/// The native outputs at every communication point (after each step).
fn native() -> Vec<[f64; 4]> {
    let c = native_configuration();
    let mut sim = Simulation::new(c.params, c.solver, 0.0, &inputs_at(0.0));
    (0..STEPS)
        .map(|k| {
            let t = k as f64 * STEP;
            // The end of the step as a master computes it: current time plus step size.
            sim.advance_to(t + STEP, &inputs_at(t))
                .expect("stays in the model's domain");
            let o = sim.outputs(&inputs_at(t));
            [
                o.axes[0].position,
                o.axes[1].position,
                o.axes[0].p1,
                o.axes[1].p2,
            ]
        })
        .collect()
}

fn input_values(t: f64) -> [f64; 4] {
    let i = inputs_at(t);
    [
        i.axes[0].reference,
        i.axes[0].load,
        i.axes[1].reference,
        i.axes[1].load,
    ]
}

const INPUTS: [&str; 4] = ["x.ref", "x.load", "y.ref", "y.load"];

fn assert_matches_native(fmu: &[[f64; 4]]) {
    let native = native();
    assert_eq!(fmu.len(), native.len());
    let max_dx = fmu
        .iter()
        .zip(&native)
        .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
        .fold(0.0, f64::max);
    assert!(max_dx <= 1e-12, "max |dx| = {max_dx} m");
    let max_dp = fmu
        .iter()
        .zip(&native)
        .map(|(a, b)| (a[2] - b[2]).abs().max((a[3] - b[3]).abs()))
        .fold(0.0, f64::max);
    assert!(max_dp <= 1e-6, "max |dp| = {max_dp} Pa");
    // The run exercises the model: the x axis followed its reference step and the load.
    let x_end = native.last().unwrap()[0];
    assert!(x_end > 0.3e-3, "x ends at {x_end} m");
}

#[test]
fn fmi2_fmu_in_fmi_rs_reproduces_the_native_simulator() {
    let (fmu2, _) = common::fmus("importers");
    let builder = FMU2Builder::new(&fmu2).expect("fmi-rs opens the FMU");
    let problems = {
        let _one_at_a_time = VALIDATION.lock().unwrap_or_else(|e| e.into_inner());
        builder.model_description.validate()
    };
    assert!(
        problems.is_empty(),
        "fmi-rs finds problems: {:?}",
        problems.iter().map(|p| &p.message).collect::<Vec<_>>()
    );
    let md = &builder.model_description;
    let vr = |name: &str| md.variable_by_name(name).unwrap().valueReference;
    let fmu = builder.instantiate_cs("wrist").expect("instantiates");
    assert_eq!(fmu.setupExperiment(None, 0.0, Some(1.0)), fmi2Status::Ok);
    assert_eq!(fmu.enterInitializationMode(), fmi2Status::Ok);
    for (name, value) in PARAMETERS {
        assert_eq!(fmu.setReal(&[vr(name)], &[value]), fmi2Status::Ok);
    }
    let input_vrs = INPUTS.map(vr);
    let output_vrs = OUTPUTS.map(vr);
    assert_eq!(fmu.setReal(&input_vrs, &input_values(0.0)), fmi2Status::Ok);
    assert_eq!(fmu.exitInitializationMode(), fmi2Status::Ok);
    let mut results = Vec::new();
    for k in 0..STEPS {
        let t = k as f64 * STEP;
        assert_eq!(fmu.setReal(&input_vrs, &input_values(t)), fmi2Status::Ok);
        assert_eq!(fmu.doStep(t, STEP, 1), fmi2Status::Ok, "step at {t}");
        let mut values = [0.0; 4];
        assert_eq!(fmu.getReal(&output_vrs, &mut values), fmi2Status::Ok);
        results.push(values);
    }
    assert_eq!(fmu.terminate(), fmi2Status::Ok);
    assert_matches_native(&results);
}

#[test]
fn fmi3_fmu_in_fmi_rs_reproduces_the_native_simulator() {
    let (_, fmu3) = common::fmus("importers");
    let mut builder = FMU3Builder::new(&fmu3).expect("fmi-rs opens the FMU");
    // The model description says hasEventMode = false; FMI 3.0 requires the FMU to refuse
    // eventModeUsed = true then (fmi-rs asks for it by default).
    assert_eq!(
        builder
            .model_description
            .coSimulation
            .as_ref()
            .map(|cs| cs.hasEventMode),
        Some(false)
    );
    builder.eventModeUsed = false;
    let problems = {
        let _one_at_a_time = VALIDATION.lock().unwrap_or_else(|e| e.into_inner());
        builder.model_description.validate()
    };
    assert!(
        problems.is_empty(),
        "fmi-rs finds problems: {:?}",
        problems.iter().map(|p| &p.message).collect::<Vec<_>>()
    );
    let md = &builder.model_description;
    let vr = |name: &str| md.variable_by_name(name).unwrap().valueReference;
    let fmu = builder.instantiate_cs("wrist").expect("instantiates");
    assert_eq!(
        fmu.enterInitializationMode(None, 0.0, Some(1.0)),
        fmi3Status::Ok
    );
    for (name, value) in PARAMETERS {
        assert_eq!(fmu.setFloat64(&[vr(name)], &[value]), fmi3Status::Ok);
    }
    let input_vrs = INPUTS.map(vr);
    let output_vrs = OUTPUTS.map(vr);
    assert_eq!(
        fmu.setFloat64(&input_vrs, &input_values(0.0)),
        fmi3Status::Ok
    );
    assert_eq!(fmu.exitInitializationMode(), fmi3Status::Ok);
    let mut results = Vec::new();
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    for k in 0..STEPS {
        let t = k as f64 * STEP;
        assert_eq!(fmu.setFloat64(&input_vrs, &input_values(t)), fmi3Status::Ok);
        let status = fmu.doStep(
            t,
            STEP,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        );
        assert_eq!(status, fmi3Status::Ok, "step at {t}");
        assert!(!event && !terminate && !early);
        assert_eq!(last, t + STEP);
        let mut values = [0.0; 4];
        assert_eq!(fmu.getFloat64(&output_vrs, &mut values), fmi3Status::Ok);
        results.push(values);
    }
    assert_eq!(fmu.terminate(), fmi3Status::Ok);
    assert_matches_native(&results);
}

/// Runtime dependencies of the packaged library, from its ELF dynamic section.
fn needed_libraries(fmu: &std::path::Path, platform: &str) -> Vec<String> {
    let dir = common::unzip(fmu);
    let library = dir
        .path()
        .join(format!("binaries/{platform}/VibratoryWrist.so"));
    let output = std::process::Command::new("readelf")
        .arg("-d")
        .arg(&library)
        .output()
        .expect("readelf (binutils) runs");
    assert!(output.status.success());
    String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter(|line| line.contains("(NEEDED)"))
        .filter_map(|line| line.split('[').nth(1))
        .map(|rest| rest.trim_end_matches(']').to_string())
        .collect()
}

#[test]
fn the_libraries_need_only_glibc() {
    // glibc's own parts: since glibc 2.34 libpthread, libdl and librt are inside libc.so.6.
    const GLIBC: [&str; 6] = [
        "libc.so.6",
        "libm.so.6",
        "libpthread.so.0",
        "libdl.so.2",
        "librt.so.1",
        "ld-linux-x86-64.so.2",
    ];
    let (fmu2, fmu3) = common::fmus("importers");
    for (fmu, platform) in [(fmu2, "linux64"), (fmu3, "x86_64-linux")] {
        let needed = needed_libraries(&fmu, platform);
        assert!(needed.contains(&"libc.so.6".to_string()), "{needed:?}");
        for library in &needed {
            assert!(
                GLIBC.contains(&library.as_str()),
                "{} needs {library} (all: {needed:?})",
                fmu.display()
            );
        }
    }
}

/// The model-exchange calls an Euler master makes, over fmi-rs's bindings of either
/// standard; each returns whether the call succeeded.
trait ModelExchange {
    fn states(&self, x: &mut [f64]) -> bool;
    fn set_states(&self, x: &[f64]) -> bool;
    fn derivatives(&self, dx: &mut [f64]) -> bool;
    fn indicators(&self, z: &mut [f64]) -> bool;
    fn set_time(&self, t: f64) -> bool;
    fn enter_event_mode(&self) -> bool;
    /// One discrete update: (another needed, next time event).
    fn update(&self) -> (bool, Option<f64>);
    fn enter_continuous_time_mode(&self) -> bool;
    /// x.position, y.position, x.valve1, y.valve1.
    fn watched(&self) -> [f64; 4];
}

const WATCHED: [&str; 4] = ["x.position", "y.position", "x.valve1", "y.valve1"];

/// The event iteration: updates until none is needed, then Continuous-Time Mode; the next
/// time event.
fn event_iteration(fmu: &impl ModelExchange) -> f64 {
    loop {
        let (again, next) = fmu.update();
        if !again {
            assert!(fmu.enter_continuous_time_mode());
            return next.unwrap_or(f64::INFINITY);
        }
    }
}

/// Explicit Euler at step `h` from 0 to `stop`, stopping on each time event the FMU
/// announces and entering Event Mode wherever an indicator changes sign (after the initial
/// event iteration). The watched outputs after each step.
fn euler_master(
    fmu: &impl ModelExchange,
    nx: usize,
    nz: usize,
    h: f64,
    stop: f64,
) -> Vec<(f64, [f64; 4])> {
    let mut next = event_iteration(fmu);
    let (mut x, mut dx) = (vec![0.0; nx], vec![0.0; nx]);
    let (mut z, mut z_before) = (vec![0.0; nz], vec![0.0; nz]);
    assert!(fmu.states(&mut x) && fmu.indicators(&mut z));
    let mut t: f64 = 0.0;
    let mut rows = Vec::new();
    while t < stop - 1e-12 {
        let t_next = (t + h).min(next).min(stop);
        assert!(fmu.derivatives(&mut dx));
        for (xi, di) in x.iter_mut().zip(&dx) {
            *xi += (t_next - t) * di;
        }
        t = t_next;
        assert!(fmu.set_time(t) && fmu.set_states(&x));
        z_before.copy_from_slice(&z);
        assert!(fmu.indicators(&mut z));
        let crossed = z
            .iter()
            .zip(&z_before)
            .any(|(a, b)| (*a > 0.0) != (*b > 0.0));
        if crossed || t >= next {
            assert!(fmu.enter_event_mode());
            next = event_iteration(fmu);
            assert!(fmu.states(&mut x) && fmu.indicators(&mut z));
        }
        rows.push((t, fmu.watched()));
    }
    rows
}

/// The Euler master's run against the native event-accurate solver at the same times:
/// positions within 0.1 mm (Euler's error at h = 10 us), the same spool switchings per
/// axis, at least 10 of them (the PWM runs).
fn assert_keeps_the_native_switchings(rows: &[(f64, [f64; 4])]) {
    let c = Configuration::default();
    let mut sim = Simulation::new(c.params, c.solver, 0.0, &Inputs::default());
    let native: Vec<[f64; 4]> = rows
        .iter()
        .map(|&(t, _)| {
            sim.advance_to(t, &Inputs::default())
                .expect("in the domain");
            let o = sim.outputs(&Inputs::default());
            [
                o.axes[0].position,
                o.axes[1].position,
                o.axes[0].valve1,
                o.axes[1].valve1,
            ]
        })
        .collect();
    let switches = |column: &mut dyn Iterator<Item = f64>| {
        let v: Vec<f64> = column.collect();
        v.windows(2).filter(|w| w[0] != w[1]).count()
    };
    for axis in 0..2 {
        let dx = rows
            .iter()
            .zip(&native)
            .map(|((_, a), b)| (a[axis] - b[axis]).abs())
            .fold(0.0, f64::max);
        assert!(dx <= 1e-4, "axis {axis}: max |dx| = {dx} m");
        let fmu = switches(&mut rows.iter().map(|(_, r)| r[2 + axis]));
        let reference = switches(&mut native.iter().map(|n| n[2 + axis]));
        assert_eq!(fmu, reference, "axis {axis}: spool 1 switchings");
        assert!(fmu >= 10, "axis {axis}: the PWM runs ({fmu} switchings)");
    }
}

struct Me2(
    std::sync::Arc<fmi_rs::fmi2::FMU2<fmi_rs::fmi2::ME>>,
    [u32; 4],
);

impl ModelExchange for Me2 {
    fn states(&self, x: &mut [f64]) -> bool {
        self.0.getContinuousStates(x) == fmi2Status::Ok
    }
    fn set_states(&self, x: &[f64]) -> bool {
        self.0.setContinuousStates(x) == fmi2Status::Ok
    }
    fn derivatives(&self, dx: &mut [f64]) -> bool {
        self.0.getDerivatives(dx) == fmi2Status::Ok
    }
    fn indicators(&self, z: &mut [f64]) -> bool {
        self.0.getEventIndicators(z) == fmi2Status::Ok
    }
    fn set_time(&self, t: f64) -> bool {
        self.0.setTime(t) == fmi2Status::Ok
    }
    fn enter_event_mode(&self) -> bool {
        self.0.enterEventMode() == fmi2Status::Ok
    }
    fn update(&self) -> (bool, Option<f64>) {
        let (mut again, mut stop, mut nominals, mut values, mut next) =
            (false, false, false, false, None);
        let status =
            self.0
                .newDiscreteStates(&mut again, &mut stop, &mut nominals, &mut values, &mut next);
        assert_eq!(status, fmi2Status::Ok);
        assert!(!stop);
        (again, next)
    }
    fn enter_continuous_time_mode(&self) -> bool {
        self.0.enterContinuousTimeMode() == fmi2Status::Ok
    }
    fn watched(&self) -> [f64; 4] {
        let mut values = [0.0; 4];
        assert_eq!(self.0.getReal(&self.1, &mut values), fmi2Status::Ok);
        values
    }
}

struct Me3(std::sync::Arc<fmi_rs::fmi3::FMU3>, [u32; 4]);

impl ModelExchange for Me3 {
    fn states(&self, x: &mut [f64]) -> bool {
        self.0.getContinuousStates(x) == fmi3Status::Ok
    }
    fn set_states(&self, x: &[f64]) -> bool {
        self.0.setContinuousStates(x) == fmi3Status::Ok
    }
    fn derivatives(&self, dx: &mut [f64]) -> bool {
        self.0.getContinuousStateDerivatives(dx) == fmi3Status::Ok
    }
    fn indicators(&self, z: &mut [f64]) -> bool {
        self.0.getEventIndicators(z) == fmi3Status::Ok
    }
    fn set_time(&self, t: f64) -> bool {
        self.0.setTime(t) == fmi3Status::Ok
    }
    fn enter_event_mode(&self) -> bool {
        self.0.enterEventMode() == fmi3Status::Ok
    }
    fn update(&self) -> (bool, Option<f64>) {
        let (mut again, mut stop, mut nominals, mut values, mut next) =
            (false, false, false, false, None);
        let status = self.0.updateDiscreteStates(
            &mut again,
            &mut stop,
            &mut nominals,
            &mut values,
            &mut next,
        );
        assert_eq!(status, fmi3Status::Ok);
        assert!(!stop);
        (again, next)
    }
    fn enter_continuous_time_mode(&self) -> bool {
        self.0.enterContinuousTimeMode() == fmi3Status::Ok
    }
    fn watched(&self) -> [f64; 4] {
        let mut values = [0.0; 4];
        assert_eq!(self.0.getFloat64(&self.1, &mut values), fmi3Status::Ok);
        values
    }
}

/// The FMI 2.0 FMU instantiated for model exchange by fmi-rs (`instantiate_me`, its
/// bindings of every call) and integrated through them by explicit Euler at h = 10 us for
/// 0.5 s of the Fig. 7 settings (`euler_master`): a master that knows nothing of the wrist
/// keeps its PWM (`assert_keeps_the_native_switchings`). (fmi-rs's own
/// `sim::fmi2::me::simulate` cannot run it: its Euler refuses a time event off its fixed
/// grid, "Next time ... is too close to current time".)
#[test]
fn fmi2_fmu_runs_as_model_exchange_through_fmi_rs_with_the_native_switchings() {
    let (fmu2, _) = common::fmus("importers");
    let builder = FMU2Builder::new(&fmu2).expect("fmi-rs opens the FMU");
    let md = &builder.model_description;
    let (nx, nz) = (md.derivatives.len(), md.numberOfEventIndicators as usize);
    let watched = WATCHED.map(|name| md.variable_by_name(name).unwrap().valueReference);
    let fmu = builder
        .instantiate_me("wrist")
        .expect("instantiates for model exchange");
    assert_eq!(fmu.setupExperiment(None, 0.0, None), fmi2Status::Ok);
    assert_eq!(fmu.enterInitializationMode(), fmi2Status::Ok);
    assert_eq!(fmu.exitInitializationMode(), fmi2Status::Ok);
    let me = Me2(fmu, watched);
    let rows = euler_master(&me, nx, nz, 1e-5, 0.5);
    assert_eq!(me.0.terminate(), fmi2Status::Ok);
    assert_keeps_the_native_switchings(&rows);
}

/// The same through fmi-rs's FMI 3.0 bindings (`FMU3Builder::instantiate_me`).
#[test]
fn fmi3_fmu_runs_as_model_exchange_through_fmi_rs_with_the_native_switchings() {
    let (_, fmu3) = common::fmus("importers");
    let builder = FMU3Builder::new(&fmu3).expect("fmi-rs opens the FMU");
    let md = &builder.model_description;
    let vr = |name: &str| md.variable_by_name(name).unwrap().valueReference;
    let watched = WATCHED.map(vr);
    let fmu = builder
        .instantiate_me("wrist")
        .expect("instantiates for model exchange");
    assert_eq!(fmu.enterInitializationMode(None, 0.0, None), fmi3Status::Ok);
    assert_eq!(fmu.exitInitializationMode(), fmi3Status::Ok);
    let (mut nx, mut nz) = (0, 0);
    assert_eq!(fmu.getNumberOfContinuousStates(&mut nx), fmi3Status::Ok);
    assert_eq!(fmu.getNumberOfEventIndicators(&mut nz), fmi3Status::Ok);
    let me = Me3(fmu, watched);
    let rows = euler_master(&me, nx, nz, 1e-5, 0.5);
    assert_eq!(me.0.terminate(), fmi3Status::Ok);
    assert_keeps_the_native_switchings(&rows);
}
