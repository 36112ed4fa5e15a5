//! The stick band of eq. (9) with the Fig. 4 law: static friction holds the piston exactly
//! (no drift), lets go above the breakaway force Fcoul + Fstic, and switches a few times per
//! load cycle, not at every step (no chatter).

use vibratory_wrist::model::piston::Mode;
use vibratory_wrist::model::{AxisInput, Inputs, WristParams};
use vibratory_wrist::simulation::{InputSignal, Simulation};
use vibratory_wrist::solver::SolverSettings;

/// Closed chambers at equal pressure, so only the load drives the x piston.
fn closed_chambers() -> WristParams {
    let mut p = WristParams::default();
    p.x.orifice_area = 0.0;
    p
}

struct Load(fn(f64) -> f64);

impl InputSignal for Load {
    fn at(&self, t: f64) -> Inputs {
        let mut inputs = Inputs::default();
        inputs.axes[0] = AxisInput {
            reference: 0.0,
            load: (self.0)(t),
        };
        inputs
    }
}

/// Runs 2 s in 1 ms pieces; returns the x positions and the number of mode changes.
fn run(load: &Load) -> (Vec<f64>, usize) {
    let mut sim = Simulation::new(
        closed_chambers(),
        SolverSettings::default(),
        0.0,
        &load.at(0.0),
    );
    let (mut positions, mut changes, mut mode) = (Vec::new(), 0, sim.state.discrete[0].mode);
    for k in 1..=2000 {
        sim.advance_to(k as f64 * 1e-3, load)
            .expect("stays in the model's domain");
        positions.push(sim.state.y[0]);
        if sim.state.discrete[0].mode != mode {
            changes += 1;
            mode = sim.state.discrete[0].mode;
        }
    }
    (positions, changes)
}

fn breakaway() -> f64 {
    let x = WristParams::default().x;
    x.coulomb_friction + x.stiction_friction
}

#[test]
fn a_load_below_breakaway_holds_the_piston_exactly() {
    let (positions, changes) = run(&Load(|_| 0.95 * breakaway()));
    assert!(
        positions.iter().all(|&x| x == 0.0),
        "the stuck piston drifted to {:?}",
        positions.iter().fold(0.0f64, |m, x| m.max(x.abs()))
    );
    assert_eq!(changes, 0);
}

#[test]
fn a_load_above_breakaway_moves_the_piston() {
    let (positions, _) = run(&Load(|_| 1.2 * breakaway()));
    let last = *positions.last().unwrap();
    assert!(last > 1e-4, "the load pushes towards +x: x = {last}");
}

#[test]
fn an_oscillating_load_sticks_and_slips_a_few_times_per_cycle() {
    // 2 Hz, twice the breakaway force, for 2 s: 8 half cycles, each can break loose once and
    // stick once near the reversal. Chatter would switch at a large share of the 10 000 steps.
    let (positions, changes) = run(&Load(|t| {
        2.0 * breakaway() * (2.0 * std::f64::consts::PI * 2.0 * t).sin()
    }));
    let travel = positions.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(travel > 1e-4, "the piston must move: {travel}");
    assert!(
        (2..=20).contains(&changes),
        "{changes} stick/slip changes in 8 half cycles"
    );
}

#[test]
fn the_piston_sticks_when_the_velocity_passes_zero_under_a_small_force() {
    // A push above breakaway for 50 ms, then no load: the piston slides, the air spring of
    // the closed chambers throws it back, it slows and is held where it comes to rest.
    let (positions, _) = run(&Load(|t| if t < 0.05 { 3.0 * breakaway() } else { 0.0 }));
    let settled = &positions[1000..];
    assert!(
        settled[0] != 0.0 && settled.iter().all(|&x| x == settled[0]),
        "after the push the piston rests"
    );
    let mut sim = Simulation::new(
        closed_chambers(),
        SolverSettings::default(),
        0.0,
        &Inputs::default(),
    );
    sim.advance_to(
        0.5,
        &Load(|t| if t < 0.05 { 3.0 * breakaway() } else { 0.0 }),
    )
    .expect("stays in the model's domain");
    assert_eq!(sim.state.discrete[0].mode, Mode::Stick);
    assert_eq!(sim.state.y[1], 0.0);
}
