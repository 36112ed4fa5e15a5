//! Simulated seconds per wall second of the two-axis wrist with the paper's RK4 at 0.2 ms
//! (Fig. 7 settings), and right-hand-side evaluations per simulated second.
//!
//! `cargo bench --bench simulate`: the time per iteration is the wall time of one simulated
//! second, so simulated s per wall s = 1 / (time per iteration in s).

use criterion::{criterion_group, criterion_main, Criterion};
use vibratory_wrist::model::{Inputs, WristParams};
use vibratory_wrist::simulation::Simulation;
use vibratory_wrist::solver::SolverSettings;

fn one_simulated_second(c: &mut Criterion) {
    let inputs = Inputs::default();
    let solver = SolverSettings {
        step_size: 0.2e-3,
        ..SolverSettings::paper()
    };
    let mut probe = Simulation::new(WristParams::default(), solver, 0.0, &inputs);
    probe
        .advance_to(1.0, &inputs)
        .expect("stays in the model's domain");
    println!(
        "rk4 0.2 ms: {} right-hand-side evaluations per simulated second",
        probe.rhs_evaluations()
    );
    c.bench_function("two-axis wrist, rk4 0.2 ms, 1 simulated s", |b| {
        b.iter(|| {
            let mut sim = Simulation::new(WristParams::default(), solver, 0.0, &inputs);
            sim.advance_to(1.0, &inputs)
                .expect("stays in the model's domain");
            std::hint::black_box(sim.state.y[0])
        })
    });
}

criterion_group!(benches, one_simulated_second);
criterion_main!(benches);
