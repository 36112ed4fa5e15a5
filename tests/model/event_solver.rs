//! The event-accurate solver against independent facts: convergence to the solution the
//! paper's RK4 converges to, event times that eqs. (2)-(3) and the valve delays predict in
//! closed form, the Fig. 6 magnitudes of the paper's solver, physical bounds, and
//! communication points that do not disturb the integration.

use vibratory_wrist::model::axis::{AxisInput, X};
use vibratory_wrist::model::{Inputs, WristParams};
use vibratory_wrist::simulation::{InputSignal, InputTable, Simulation, Trajectory};
use vibratory_wrist::solver::SolverSettings;
use vibratory_wrist::studies::fig6;

fn event(tolerance: f64) -> SolverSettings {
    SolverSettings {
        tolerance,
        ..SolverSettings::default()
    }
}

fn rk4(step_size: f64) -> SolverSettings {
    SolverSettings {
        step_size,
        ..SolverSettings::paper()
    }
}

/// Outputs every `interval` over `duration` for constant inputs.
fn run(
    params: WristParams,
    solver: SolverSettings,
    inputs: &impl InputSignal,
    duration: f64,
    interval: f64,
) -> (Trajectory, Simulation) {
    let mut sim = Simulation::new(params, solver, 0.0, &inputs.at(0.0));
    let n = (duration / interval).round() as usize;
    let mut trajectory = Trajectory::default();
    for k in 1..=n {
        let t = duration * k as f64 / n as f64;
        sim.advance_to(t, inputs)
            .expect("stays in the model's domain");
        trajectory.times.push(t);
        trajectory.inputs.push(inputs.at(t));
        trajectory.outputs.push(sim.outputs(&inputs.at(t)));
    }
    (trajectory, sim)
}

fn max_position_difference(a: &Trajectory, b: &Trajectory) -> f64 {
    a.outputs
        .iter()
        .zip(&b.outputs)
        .flat_map(|(p, q)| (0..2).map(move |i| (p.axes[i].position - q.axes[i].position).abs()))
        .fold(0.0, f64::max)
}

/// The Fig. 7 case over 2 s: the error against a tight-tolerance solution never grows as
/// the tolerance tightens over three decades from 1e-6 and falls by more than 100 times
/// over them; and that solution is the one the paper's RK4 converges to as its step
/// shrinks (first order, since RK4 puts every switch on its grid). "Never grows" allows
/// 5 %. Above 1e-6 the maximum over the run is an error of about 1e-7 m gathered in one
/// sliding phase (the Stribeck fall after a breakaway), which local error control does
/// not order: 1e-5 gives 7e-8 m and 1e-6 gives 1e-7 m there, 1e-7 gives 8e-10 m.
#[test]
fn event_solver_converges_as_tolerance_tightens_to_the_limit_of_rk4() {
    let p = WristParams::default();
    let inputs = Inputs::default();
    let (reference, _) = run(p, event(1e-12), &inputs, 2.0, 1e-3);
    let errors: Vec<f64> = [1e-6, 1e-7, 1e-8, 1e-9]
        .iter()
        .map(|&tol| max_position_difference(&run(p, event(tol), &inputs, 2.0, 1e-3).0, &reference))
        .collect();
    for w in errors.windows(2) {
        assert!(
            w[1] < 1.05 * w[0],
            "error grows as the tolerance tightens: {errors:?}"
        );
    }
    assert!(
        errors[3] < errors[0] / 100.0,
        "three decades of tolerance buy less than two of error: {errors:?}"
    );
    let rk4_error = |h| max_position_difference(&run(p, rk4(h), &inputs, 2.0, 1e-3).0, &reference);
    let (coarse, fine) = (rk4_error(1e-5), rk4_error(2e-6));
    assert!(
        fine < coarse / 2.5 && fine < 1e-6,
        "RK4 does not converge to the event solution: {coarse:e} at 10 us, {fine:e} at 2 us"
    );
}

/// With the piston held by friction no force can overcome, x stays where it starts, so
/// u = Kp Ks (xd - x) is constant and eq. (2) gives the comparator crossings in closed
/// form: u = E on the rising flank at t = u / (4 Em f), on the falling one at
/// t = Tc/4 + (Em - u) / (4 Em f). Each crossing commands the valves (eq. 3) and the spool
/// follows tau_off (closing) or tau_on (opening) later.
#[test]
fn comparator_crossings_and_valve_transitions_fall_where_eq2_and_the_delays_put_them() {
    let mut p = WristParams::default();
    p.x.coulomb_friction = 1e3; // far above A (Ps - Patm) = 55 N: the piston never moves
    p.y.coulomb_friction = 1e3;
    let a = p.x;
    let inputs = Inputs::default();
    let mut sim = Simulation::new(p, event(1e-6), 0.0, &inputs);
    let x0 = -2e-3;
    sim.state.y[X] = x0;
    let u = a.kp * a.sensor_gain * (0.0 - x0);
    let (em, f) = (a.carrier_amplitude, a.carrier_frequency);
    let rising = u / (4.0 * em * f);
    let falling = 0.25 / f + (em - u) / (4.0 * em * f);
    for n in 0..3 {
        let tc = n as f64 / f;
        for (crossing, closing) in [(tc + rising, true), (tc + falling, false)] {
            sim.advance_to(crossing + 1e-4, &inputs)
                .expect("stays in the model's domain");
            let v1 = &sim.state.discrete[0].valve1;
            let delay = if closing {
                a.valve_delay_off
            } else {
                a.valve_delay_on
            };
            let pending = v1
                .pending()
                .iter()
                .find(|tr| tr.open != closing)
                .expect("the crossing commanded valve 1");
            assert!(
                (pending.time - (crossing + delay)).abs() < 1e-9,
                "valve 1 scheduled at {} instead of {} (crossing at {crossing})",
                pending.time,
                crossing + delay
            );
            // The spool moves exactly then: not a nanosecond before, at once after.
            let moves = crossing + delay;
            sim.advance_to(moves - 1e-9, &inputs)
                .expect("stays in the model's domain");
            assert_eq!(sim.state.discrete[0].valve1.open, closing);
            sim.advance_to(moves + 1e-9, &inputs)
                .expect("stays in the model's domain");
            assert_eq!(sim.state.discrete[0].valve1.open, !closing);
            assert_eq!(sim.state.y[X], x0, "the held piston moved");
        }
    }
}

/// Fig. 6 (both masses, the three orifice areas, the frequency grid): the event solver's
/// vibration magnitude agrees with what the paper's RK4 converges to (RK4 at 10 us, 20
/// times finer than the paper's 0.2 ms) within 5 %, so it lies within the error band of
/// RK4 at 0.2 ms, and over the grid it is closer to that limit than RK4 at 0.2 ms is.
/// (The smallest magnitudes are below 1 um, where RK4 at 0.2 ms is off by up to 100 %.)
#[test]
fn fig6_magnitudes_agree_between_the_solvers_within_the_rk4_error() {
    let base = fig6::paper_base();
    let (mut event_total, mut paper_total) = (0.0, 0.0);
    for row in fig6::MASSES {
        for area in fig6::ORIFICE_AREAS {
            for f in fig6::FREQUENCIES {
                let mut c = fig6::configuration(&base, row, area, f);
                c.solver = SolverSettings::default();
                let with_event = fig6::magnitude(&c).expect("stays in the model's domain");
                c.solver = rk4(0.2e-3);
                let paper = fig6::magnitude(&c).expect("stays in the model's domain");
                c.solver = rk4(10e-6);
                let converged = fig6::magnitude(&c).expect("stays in the model's domain");
                assert!(
                    (with_event - converged).abs() <= 0.05 * converged,
                    "{row:?} Ae {area:e} f {f}: event {with_event:e}, RK4 at 10 us {converged:e}, at 0.2 ms {paper:e}"
                );
                event_total += (with_event - converged).abs();
                paper_total += (paper - converged).abs();
            }
        }
    }
    assert!(
        event_total < paper_total,
        "summed deviation from RK4 at 10 us: event {event_total:e}, RK4 at 0.2 ms {paper_total:e}"
    );
}

/// Reference steps beyond the stroke, a ramp and a load: every output stays finite, the
/// piston inside its stroke (at an end stop, never moving into it), the pressures between the
/// atmosphere and the supply (adiabatic compression can overshoot a little).
#[test]
fn no_nan_and_physical_bounds_under_steps_ramps_and_end_stops() {
    let p = WristParams::default();
    let at = |x_ref: f64, load: f64| Inputs {
        axes: [
            AxisInput {
                reference: x_ref,
                load,
            },
            AxisInput {
                reference: -x_ref,
                load: -load,
            },
        ],
    };
    let table = InputTable::new(
        vec![0.0, 0.2, 0.2001, 0.5, 0.8, 0.8001, 1.2],
        vec![
            at(0.0, 0.0),
            at(0.0, 0.0),
            at(0.02, 0.0), // far beyond the +-5 mm stroke
            at(0.02, 0.0),
            at(-0.002, 0.0),
            at(0.0, 30.0),
            at(0.001, 30.0),
        ],
    );
    let (trajectory, sim) = run(p, SolverSettings::default(), &table, 1.5, 1e-3);
    let h = 0.5 * p.x.stroke;
    let mut reached_stop = false;
    for (t, o) in trajectory.times.iter().zip(&trajectory.outputs) {
        for a in &o.axes {
            for v in [a.position, a.velocity, a.p1, a.p2, a.control, a.friction] {
                assert!(v.is_finite(), "non-finite output at t = {t}");
            }
            assert!(
                a.position.abs() <= h,
                "x = {} beyond the stop at {t}",
                a.position
            );
            if a.position.abs() == h {
                reached_stop = true;
                assert!(
                    a.velocity * a.position <= 0.0,
                    "moving into the end stop at {t}: v = {}",
                    a.velocity
                );
            }
            for pressure in [a.p1, a.p2] {
                assert!(
                    pressure > 0.9 * p.atmospheric_pressure && pressure < 1.2 * p.supply_pressure,
                    "pressure {pressure} Pa at {t}"
                );
            }
        }
    }
    assert!(
        reached_stop,
        "a 20 mm reference never drove the piston to its stop"
    );
    assert_eq!(sim.event_integrator().zeno_steps(), 0);
}

/// Communication points are output points of one integration: stepping the Fig. 7 case
/// every 1 ms gives the positions of stepping it in one go to 1e-12 m with hardly more
/// work. A changed input at a communication point is an event: the comparator is sampled
/// there and the valve it switches moves exactly tau_off later.
#[test]
fn communication_points_do_not_restart_the_integration_but_input_changes_do() {
    let p = WristParams::default();
    let inputs = Inputs::default();
    let (stepped, sim_stepped) = run(p, SolverSettings::default(), &inputs, 1.0, 1e-3);
    let mut once = Simulation::new(p, SolverSettings::default(), 0.0, &inputs);
    once.advance_to(1.0, &inputs)
        .expect("stays in the model's domain");
    let last = stepped.outputs.last().unwrap();
    for i in 0..2 {
        let d = (last.axes[i].position - once.outputs(&inputs).axes[i].position).abs();
        assert!(
            d < 1e-12,
            "axis {i}: 1 ms communication steps change x(1 s) by {d} m"
        );
    }
    let (a, b) = (sim_stepped.rhs_evaluations(), once.rhs_evaluations());
    assert!(
        (a as f64) < 1.02 * b as f64,
        "1000 communication points cost {a} evaluations against {b} in one go"
    );

    // Find a communication point where S1 is +1, then pull the x reference far negative.
    let mut sim = once;
    let mut t = 1.0;
    while !sim.state.discrete[0].s1 {
        t += 1e-3;
        sim.advance_to(t, &inputs)
            .expect("stays in the model's domain");
    }
    let pulled = Inputs {
        axes: [
            AxisInput {
                reference: -4e-3,
                load: 0.0,
            },
            inputs.axes[1],
        ],
    };
    sim.advance_to(t + 1e-3, &pulled)
        .expect("stays in the model's domain");
    let tau_off = p.x.valve_delay_off;
    let close = sim.state.discrete[0]
        .valve1
        .pending()
        .first()
        .expect("the new reference switched the comparator");
    assert!(!close.open);
    assert!(
        (close.time - (t + tau_off)).abs() < 1e-12,
        "valve 1 closes at {} instead of {}",
        close.time,
        t + tau_off
    );
}

/// The solver settings are FMU parameters with the fixed names of the issue: `solver`
/// (Integer, 0 = event by default, 1 = rk4), `tolerance`, `step_size`; a rig file sets them
/// and a non-integer `solver` is refused naming the key.
#[test]
fn solver_settings_are_parameters_of_the_variable_table() {
    use std::path::Path;
    use vibratory_wrist::io::rig;
    use vibratory_wrist::simulation::Configuration;
    use vibratory_wrist::variables::{self, Causality, ValueKind};

    let solver = variables::by_name("solver").expect("a `solver` parameter");
    assert_eq!(solver.causality(), Causality::Parameter);
    assert_eq!(solver.kind, ValueKind::Integer);
    assert_eq!(solver.start(), Some(0.0));
    for name in ["tolerance", "step_size"] {
        let v = variables::by_name(name).expect("a solver parameter");
        assert_eq!(v.kind, ValueKind::Real);
        assert_eq!(v.causality(), Causality::Parameter);
    }
    assert_eq!(
        variables::by_name("step_size").unwrap().start(),
        Some(0.2e-3)
    );

    let path = Path::new("rig.toml");
    let text = "[parameters]\nsolver = 1\nstep_size = 1e-4\ntolerance = 1e-7\n";
    let c = rig::parse(text, path, Configuration::default()).expect("valid settings");
    assert_eq!(c.solver.kind, vibratory_wrist::solver::SolverKind::Rk4);
    assert_eq!((c.solver.step_size, c.solver.tolerance), (1e-4, 1e-7));
    let bad = rig::parse(
        "[parameters]\nsolver = 0.5\n",
        path,
        Configuration::default(),
    )
    .expect_err("a fractional solver code");
    assert!(bad.to_string().contains("solver"), "{bad}");
}

/// Without `supply_dynamics` the paper couples nothing between the axes, so nothing the
/// y axis does may change the x axis: with y at another carrier frequency, mass and
/// reference (other events at other times), x follows bit for bit the same trajectory
/// under the event solver, whose events on one axis do not cut the other's steps. The
/// shared supply volume couples them, and then y does change x.
#[test]
fn the_axes_are_integrated_independently_unless_the_supply_couples_them() {
    let base = WristParams::default();
    let mut other = base;
    other.y.carrier_frequency *= 1.37;
    other.y.mass *= 1.5;
    let at = |y_ref: f64| Inputs {
        axes: [
            AxisInput::default(),
            AxisInput {
                reference: y_ref,
                load: 0.0,
            },
        ],
    };
    let x_of = |p: WristParams, inputs: &Inputs| {
        let (trajectory, _) = run(p, SolverSettings::default(), inputs, 0.5, 1e-3);
        trajectory
            .outputs
            .iter()
            .map(|o| (o.axes[0].position, o.axes[0].p1, o.axes[0].valve1))
            .collect::<Vec<_>>()
    };
    let reference = x_of(base, &at(0.0));
    assert_eq!(x_of(other, &at(1e-3)), reference);
    let mut coupled = base;
    coupled.supply_volume = 1e-5;
    let mut coupled_other = other;
    coupled_other.supply_volume = 1e-5;
    assert_ne!(x_of(coupled_other, &at(1e-3)), x_of(coupled, &at(0.0)));
}

/// A state on which the right-hand side is not finite (a chamber pressure that is not a
/// number: what a trial parameter set of a fit once drove the pressure observer to, its
/// pressures at 1e51 Pa and growing) is an error of either solver, not a panic, and leaves
/// the simulation where it was: a fit can take such a trial as one that cannot be
/// simulated, an FMU step can fail cleanly.
#[test]
fn a_state_outside_the_domain_is_an_error_that_leaves_the_simulation_as_it_was() {
    use vibratory_wrist::model::axis::P1;
    let inputs = Inputs::default();
    for solver in [event(1e-6), rk4(0.2e-3)] {
        let mut sim = Simulation::new(WristParams::default(), solver, 0.0, &inputs);
        sim.advance_to(0.05, &inputs)
            .expect("the paper's wrist stays in the model's domain");
        sim.state.y[P1] = f64::NAN;
        // NaN is not equal to itself: the states are compared as printed.
        let before = format!("{:?}", sim.state);
        let error = sim
            .advance_to(0.1, &inputs)
            .expect_err("no finite right-hand side");
        assert!(
            error
                .to_string()
                .contains("left the model's domain at t = 0.05 s"),
            "{:?}: {error}",
            solver.kind
        );
        assert_eq!(format!("{:?}", sim.state), before, "{:?}", solver.kind);
        let mut fine = Simulation::new(WristParams::default(), solver, 0.0, &inputs);
        fine.advance_to(0.05, &inputs).expect("in the domain");
        sim.state = fine.state;
        sim.advance_to(0.1, &inputs)
            .expect("back in the domain, the simulation goes on from where it was");
    }
}
