//! `wrist bench`: the work-precision study of the solvers on the Fig. 7 two-axis case.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use crate::cli::error::{fail, CliError};
use crate::io::write_atomically;
use crate::model::{Inputs, WristParams};
use crate::plot::{self, Series, PALETTE};
use crate::simulation::{Simulation, Trajectory};
use crate::solver::{SolverKind, SolverSettings, DEFAULT_TOLERANCE};

/// Work-precision study: the Fig. 7 two-axis case (default parameters, references at
/// mid-stroke) over --duration, positions compared every --interval with a reference
/// solution (the event solver at --reference-tolerance, itself checked against RK4 at
/// 1 us). Rows: RK4 at 1, 0.5, 0.2, 0.1, 0.05 ms and the event solver at several
/// tolerances; columns: max position error, right-hand-side evaluations, wall time,
/// simulated seconds per wall second (best of repeated runs).
///
/// Writes work_precision.csv and work_precision.png to --output-dir and prints the
/// table and the target ratios against RK4 at 0.2 ms (the paper's solver).
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Simulated time, s.
    #[arg(long, value_name = "S", default_value_t = 2.0)]
    pub duration: f64,
    /// Interval of the compared output points (communication points), s.
    #[arg(long, value_name = "S", default_value_t = 1e-3)]
    pub interval: f64,
    /// Tolerance of the reference solution.
    #[arg(long, value_name = "T", default_value_t = 1e-12)]
    pub reference_tolerance: f64,
    /// Skip the RK4 1 us check of the reference (it takes a few seconds).
    #[arg(long)]
    pub skip_reference_check: bool,
    /// Wall time spent per row for the timing, s (rows interleaved, the best run counts).
    #[arg(long, value_name = "S", default_value_t = 0.3)]
    pub timing: f64,
    /// Directory for work_precision.csv and work_precision.png (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub output_dir: PathBuf,
    /// Only time this many right-hand-side evaluations (on states of a Fig. 7 run) and
    /// print the cost of one; no study, no files. For profilers:
    /// `valgrind --tool=callgrind --toggle-collect='*rhs_probe*' wrist bench --rhs-only N`.
    #[arg(long, value_name = "N")]
    pub rhs_only: Option<u64>,
}

/// Times `n` evaluations of the right-hand side the event solver uses
/// (`Wrist::derivatives_held`) on 64 states of the Fig. 7 run (one every 31.25 ms over
/// 2 s: every valve, friction and stick/slip branch, few enough to stay in cache);
/// returns ns per evaluation.
pub fn rhs_cost(n: u64) -> f64 {
    let params = WristParams::default();
    let inputs = Inputs::default();
    let mut sim = Simulation::new(params, SolverSettings::default(), 0.0, &inputs);
    let mut states = Vec::with_capacity(64);
    for k in 1..=64 {
        sim.advance_to(k as f64 * 2.0 / 64.0, &inputs)
            .expect("the paper's wrist stays in the model's domain");
        states.push(sim.state);
    }
    let wrist = &sim.wrist;
    let holds: Vec<_> = states
        .iter()
        .map(|s| wrist.slip_holds(s, &inputs))
        .collect();
    let mut dy = [0.0; crate::model::wrist::STATES];
    let started = Instant::now();
    for k in 0..n as usize {
        let i = k % states.len();
        rhs_probe(wrist, &states[i], &inputs, &holds[i], &mut dy);
    }
    let elapsed = started.elapsed().as_secs_f64();
    std::hint::black_box(dy);
    elapsed / n as f64 * 1e9
}

/// One evaluation, kept out of line so a profiler can count it alone.
#[inline(never)]
fn rhs_probe(
    wrist: &crate::model::Wrist,
    state: &crate::model::WristState,
    inputs: &Inputs,
    holds: &[crate::model::axis::SlipHold; 2],
    dy: &mut [f64; crate::model::wrist::STATES],
) {
    wrist.derivatives_held(
        std::hint::black_box(&state.y),
        &state.discrete,
        inputs,
        holds,
        dy,
    );
}

/// RK4 steps of the study, s.
pub const RK4_STEPS: [f64; 5] = [1e-3, 0.5e-3, 0.2e-3, 0.1e-3, 0.05e-3];
/// Event-solver tolerances of the study.
pub const TOLERANCES: [f64; 7] = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9];

/// One row of the study.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub solver: SolverSettings,
    pub max_position_error: f64,
    pub rhs_evaluations: u64,
    pub events: u64,
    pub wall_time: f64,
    pub sim_per_wall: f64,
}

impl Row {
    fn label(&self) -> String {
        match self.solver.kind {
            SolverKind::Rk4 => format!("rk4 h={:e} s", self.solver.step_size),
            SolverKind::Event => format!("event tol={:e}", self.solver.tolerance),
        }
    }
}

/// One run: the trajectory at the output points, the RHS evaluations and the events.
pub fn run_once(solver: SolverSettings, duration: f64, interval: f64) -> (Trajectory, u64, u64) {
    let inputs = Inputs::default();
    let mut sim = Simulation::new(WristParams::default(), solver, 0.0, &inputs);
    let n = (duration / interval).round() as usize;
    let mut trajectory = Trajectory::default();
    trajectory.times.push(0.0);
    trajectory.inputs.push(inputs);
    trajectory.outputs.push(sim.outputs(&inputs));
    for k in 1..=n {
        let t = duration * k as f64 / n as f64;
        sim.advance_to(t, &inputs)
            .expect("the paper's wrist stays in the model's domain");
        trajectory.times.push(t);
        trajectory.inputs.push(inputs);
        trajectory.outputs.push(sim.outputs(&inputs));
    }
    let events = sim.event_integrator().events();
    (trajectory, sim.rhs_evaluations(), events)
}

/// Largest position difference of either axis over the output points, m.
pub fn max_position_difference(a: &Trajectory, b: &Trajectory) -> f64 {
    a.outputs
        .iter()
        .zip(&b.outputs)
        .flat_map(|(p, q)| (0..2).map(move |i| (p.axes[i].position - q.axes[i].position).abs()))
        .fold(0.0, f64::max)
}

fn row(solver: SolverSettings, reference: &Trajectory, args: &Args) -> Row {
    let (trajectory, rhs_evaluations, events) = run_once(solver, args.duration, args.interval);
    Row {
        solver,
        max_position_error: max_position_difference(&trajectory, reference),
        rhs_evaluations,
        events,
        wall_time: f64::INFINITY,
        sim_per_wall: 0.0,
    }
}

/// Best wall time of each row over interleaved rounds (every row once per round, until
/// each has had `args.timing` seconds), so a change of the machine's load affects all
/// rows alike.
fn time_rows(rows: &mut [Row], args: &Args) {
    let started = Instant::now();
    let budget = args.timing * rows.len() as f64;
    while rows.iter().any(|r| r.wall_time.is_infinite()) || started.elapsed().as_secs_f64() < budget
    {
        for r in rows.iter_mut() {
            let t0 = Instant::now();
            std::hint::black_box(run_once(r.solver, args.duration, args.interval));
            r.wall_time = r.wall_time.min(t0.elapsed().as_secs_f64());
        }
    }
    for r in rows.iter_mut() {
        r.sim_per_wall = args.duration / r.wall_time;
    }
}

pub fn run(args: Args) -> Result<(), CliError> {
    if let Some(n) = args.rhs_only {
        println!(
            "one right-hand-side evaluation (both axes): {:.1} ns (mean of {n})",
            rhs_cost(n.max(1))
        );
        return Ok(());
    }
    for (name, v) in [
        ("--duration", args.duration),
        ("--interval", args.interval),
        ("--reference-tolerance", args.reference_tolerance),
    ] {
        if !(v > 0.0 && v.is_finite()) {
            return fail(format!("{name} must be positive, got {v}"));
        }
    }
    let event = |tolerance| SolverSettings {
        tolerance,
        ..SolverSettings::default()
    };
    let rk4 = |step_size| SolverSettings {
        step_size,
        ..SolverSettings::paper()
    };
    let (reference, ref_evals, _) = run_once(
        event(args.reference_tolerance),
        args.duration,
        args.interval,
    );
    println!(
        "reference: event solver at tolerance {:e} ({ref_evals} RHS evaluations)",
        args.reference_tolerance
    );
    let check = (!args.skip_reference_check).then(|| {
        let (fine, _, _) = run_once(rk4(1e-6), args.duration, args.interval);
        let d = max_position_difference(&fine, &reference);
        println!("reference check: max |x_ref - x_rk4(1 us)| = {d:.3e} m");
        d
    });
    let mut rows: Vec<Row> = RK4_STEPS
        .iter()
        .map(|&h| rk4(h))
        .chain(TOLERANCES.iter().map(|&t| event(t)))
        .map(|s| row(s, &reference, &args))
        .collect();
    time_rows(&mut rows, &args);
    println!(
        "{:<22} {:>12} {:>10} {:>8} {:>11} {:>10}",
        "solver", "max err (m)", "RHS evals", "events", "wall (s)", "sim-s/s"
    );
    for r in &rows {
        println!(
            "{:<22} {:>12.3e} {:>10} {:>8} {:>11.4e} {:>10.1}",
            r.label(),
            r.max_position_error,
            r.rhs_evaluations,
            r.events,
            r.wall_time,
            r.sim_per_wall
        );
    }
    print_targets(&rows);
    std::fs::create_dir_all(&args.output_dir)
        .map_err(|e| format!("{}: cannot create: {e}", args.output_dir.display()))?;
    let csv = args.output_dir.join("work_precision.csv");
    write_atomically(&csv, |w| write_csv(w, &rows, check, &args))?;
    let png = args.output_dir.join("work_precision.png");
    plot_rows(&png, &rows)?;
    println!("wrote {} and {}", csv.display(), png.display());
    Ok(())
}

/// The targets, as ratios measured in this run against RK4 at 0.2 ms.
fn print_targets(rows: &[Row]) {
    let paper = rows
        .iter()
        .find(|r| r.solver.kind == SolverKind::Rk4 && r.solver.step_size == 0.2e-3);
    let Some(paper) = paper else { return };
    let default = rows
        .iter()
        .find(|r| r.solver.kind == SolverKind::Event && r.solver.tolerance == DEFAULT_TOLERANCE);
    if let Some(d) = default {
        println!(
            "default tolerance {:e} vs RK4 0.2 ms: error {:.0}x smaller, {:.1}x fewer RHS evaluations, {:.1}x the simulated seconds per wall second",
            DEFAULT_TOLERANCE,
            paper.max_position_error / d.max_position_error,
            paper.rhs_evaluations as f64 / d.rhs_evaluations as f64,
            d.sim_per_wall / paper.sim_per_wall
        );
    }
    // The cheapest event row that is 100x more accurate than the paper's solver.
    let cheapest = rows
        .iter()
        .filter(|r| r.solver.kind == SolverKind::Event)
        .filter(|r| r.max_position_error * 100.0 <= paper.max_position_error)
        .min_by_key(|r| r.rhs_evaluations);
    match cheapest {
        Some(c) => println!(
            "cheapest event row with >= 100x smaller error: tol {:e}, {:.1}x fewer RHS evaluations",
            c.solver.tolerance,
            paper.rhs_evaluations as f64 / c.rhs_evaluations as f64
        ),
        None => println!("no event row reaches 100x smaller error than RK4 at 0.2 ms"),
    }
}

fn write_csv(
    w: &mut dyn Write,
    rows: &[Row],
    check: Option<f64>,
    args: &Args,
) -> std::io::Result<()> {
    writeln!(
        w,
        "# Fig. 7 case, {} s, outputs every {} s; reference: event solver at tolerance {:e}{}",
        args.duration,
        args.interval,
        args.reference_tolerance,
        check.map_or(String::new(), |d| format!(
            "; max difference to RK4 at 1 us: {d:e} m"
        ))
    )?;
    writeln!(w, "solver,step_size,tolerance,max_position_error,rhs_evaluations,events,wall_time,sim_seconds_per_wall_second")?;
    for r in rows {
        let (name, step, tol) = match r.solver.kind {
            SolverKind::Rk4 => ("rk4", r.solver.step_size.to_string(), String::new()),
            SolverKind::Event => ("event", String::new(), r.solver.tolerance.to_string()),
        };
        writeln!(
            w,
            "{name},{step},{tol},{},{},{},{},{}",
            r.max_position_error, r.rhs_evaluations, r.events, r.wall_time, r.sim_per_wall
        )?;
    }
    Ok(())
}

/// Two panels: log10 error against log10 RHS evaluations and against log10 wall time.
fn plot_rows(path: &std::path::Path, rows: &[Row]) -> Result<(), CliError> {
    let series = |kind: SolverKind, x: fn(&Row) -> f64, label, color| Series {
        label,
        points: rows
            .iter()
            .filter(|r| r.solver.kind == kind)
            .map(|r| (x(r).log10(), r.max_position_error.max(1e-16).log10()))
            .collect(),
        color,
    };
    let panel = |x_label, x: fn(&Row) -> f64| plot::Panel {
        title: "Work-precision, Fig. 7 case".to_string(),
        x_label,
        y_label: "log10 max position error (m)",
        series: vec![
            series(SolverKind::Rk4, x, "RK4 (1 .. 0.05 ms)", PALETTE[0]),
            series(
                SolverKind::Event,
                x,
                "event DP5 (tol 1e-3 .. 1e-9)",
                PALETTE[1],
            ),
        ],
    };
    let panels = [
        panel("log10 RHS evaluations", |r| r.rhs_evaluations as f64),
        panel("log10 wall time (s)", |r| r.wall_time),
    ];
    Ok(plot::panels(path, (1200, 550), (1, 2), &panels)?)
}
