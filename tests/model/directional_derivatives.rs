//! The exact directional derivatives of model exchange (dual numbers through the held
//! right-hand side) against central finite differences of the same right-hand side, at
//! random states in each friction mode, with every effect off and with the effects on;
//! and the dual numbers' values are the `f64` derivatives bit for bit.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use vibratory_wrist::model::axis::{self, AXIS_STATES};
use vibratory_wrist::model::dual::Dual;
use vibratory_wrist::model::piston::Mode;
use vibratory_wrist::model::valve::Valve;
use vibratory_wrist::model::wrist::{STATES, SUPPLY};
use vibratory_wrist::model::{AxisInput, Inputs, Wrist, WristParams, WristState};
use vibratory_wrist::solver::event::{Exchange, Seed};

/// The friction modes a state is checked in: stuck, or sliding in `direction` on the
/// plateau of Fig. 4 or past it.
#[derive(Debug, Clone, Copy)]
enum Friction {
    Stick,
    Slip { direction: f64, plateau: bool },
}

const MODES: [Friction; 5] = [
    Friction::Stick,
    Friction::Slip {
        direction: 1.0,
        plateau: true,
    },
    Friction::Slip {
        direction: 1.0,
        plateau: false,
    },
    Friction::Slip {
        direction: -1.0,
        plateau: true,
    },
    Friction::Slip {
        direction: -1.0,
        plateau: false,
    },
];

/// Every effect of `docs/formats.md` section 3 on, in one of its forms on each axis: on x
/// leaks of both kinds, the line, the spool with its own closing, the two-stage sensor, a
/// spring load, power-law pressure-loaded friction and wall heat flow; on y the
/// charging/discharging exponents and orifice leaks; the supply volume with a regulator.
fn effects_on() -> WristParams {
    let mut p = WristParams::default();
    let x = &mut p.x;
    x.internal_leakage = 5e-11;
    x.external_leakage = 3e-11;
    x.external_leak_area = 1e-9;
    x.tube_volume = 0.4e-6;
    x.tube_time_constant = 3e-3;
    x.valve_time_constant = 2e-3;
    x.valve_closing_time_constant = 3e-3;
    x.sensor_time_constant = 3e-3;
    x.sensor_filter_time_constant = 1e-3;
    x.constant_load = 4.0;
    x.load_stiffness = 200.0;
    x.friction_pressure_coefficient = 5e-6;
    x.stiction_pressure_coefficient = 3e-6;
    x.friction_pressure_exponent = 0.8;
    x.wall_heat_conductance = 0.05;
    let y = &mut p.y;
    y.polytropic_exponent = 1.25;
    y.charging_exponent = 1.35;
    y.discharging_exponent = 1.1;
    y.internal_leak_area = 2e-9;
    y.friction_pressure_coefficient = 2e-6;
    p.supply_volume = 2e-5;
    p.supply_orifice_area = 2e-8;
    p.supply_regulator_conductance = 1e-9;
    p.check_consistency().expect("a legal setting");
    p
}

/// A random state of `wrist` with both axes in `mode` and random valve positions, within
/// the model's domain (pressures between the atmosphere and the supply, spools part open).
fn random_state(wrist: &Wrist, mode: Friction, rng: &mut ChaCha8Rng) -> WristState {
    let mut state = wrist.initial_state(0.0, &Inputs::default());
    let (patm, ps) = (
        wrist.params.atmospheric_pressure,
        wrist.params.supply_pressure,
    );
    let scales = wrist.state_scales();
    for (i, axis) in wrist.axes.iter().enumerate() {
        let h = axis.piston.half_stroke;
        let fv = axis.piston.friction.plateau_velocity;
        let y = &mut state.y[i * AXIS_STATES..(i + 1) * AXIS_STATES];
        y[axis::X] = h * rng.random_range(-0.8..0.8);
        y[axis::V] = match mode {
            Friction::Stick => 0.0,
            Friction::Slip { direction, plateau } if plateau => {
                direction * fv * rng.random_range(0.1..0.9)
            }
            Friction::Slip { direction, .. } => {
                direction * (fv * 1.2 + rng.random_range(0.01..0.1))
            }
        };
        for p in [axis::P1, axis::P2] {
            y[p] = rng.random_range(1.3 * patm..0.93 * ps);
        }
        y[axis::INTEGRAL] = scales[i * AXIS_STATES + axis::INTEGRAL] * rng.random_range(-1.0..1.0);
        for s in [axis::SENSOR, axis::SENSOR_FILTER] {
            y[s] = y[axis::X] + 0.1 * h * rng.random_range(-1.0..1.0);
        }
        y[axis::LINE1] = y[axis::P1] + rng.random_range(-2e4..2e4);
        y[axis::LINE2] = y[axis::P2] + rng.random_range(-2e4..2e4);
        for s in [axis::SPOOL1, axis::SPOOL2] {
            y[s] = rng.random_range(0.1..0.9);
        }
        for t in [axis::T1, axis::T2] {
            y[t] = rng.random_range(280.0..320.0);
        }
        let d = &mut state.discrete[i];
        d.valve1 = Valve::settled(rng.random_bool(0.5));
        d.valve2 = Valve::settled(rng.random_bool(0.5));
        d.mode = match mode {
            Friction::Stick => Mode::Stick,
            Friction::Slip { .. } => Mode::Slip,
        };
    }
    state.y[SUPPLY] = ps * rng.random_range(0.85..0.98);
    state
}

fn random_inputs(wrist: &Wrist, scale: f64, rng: &mut ChaCha8Rng) -> Inputs {
    Inputs {
        axes: std::array::from_fn(|i| AxisInput {
            reference: scale * wrist.axes[i].piston.half_stroke * rng.random_range(-1.0..1.0),
            load: scale * 5.0 * rng.random_range(-1.0..1.0),
        }),
    }
}

/// A random seed direction, each state component of its nominal size.
fn random_seed(wrist: &Wrist, rng: &mut ChaCha8Rng) -> Seed {
    let scales = wrist.state_scales();
    Seed {
        states: std::array::from_fn(|i| scales[i] * rng.random_range(-1.0..1.0)),
        inputs: random_inputs(wrist, 1.0, rng),
    }
}

/// Central difference of the held right-hand side along `seed`, step `h` of it.
fn central_difference(
    wrist: &Wrist,
    exchange: &Exchange,
    state: &WristState,
    inputs: &Inputs,
    seed: &Seed,
    h: f64,
) -> [f64; STATES] {
    let at = |sign: f64| {
        let mut s = *state;
        for (y, d) in s.y.iter_mut().zip(&seed.states) {
            *y += sign * h * d;
        }
        let mut u = *inputs;
        for (a, d) in u.axes.iter_mut().zip(&seed.inputs.axes) {
            a.reference += sign * h * d.reference;
            a.load += sign * h * d.load;
        }
        exchange.derivatives(wrist, &s, &u)
    };
    let (plus, minus) = (at(1.0), at(-1.0));
    std::array::from_fn(|i| (plus[i] - minus[i]) / (2.0 * h))
}

/// The largest difference of `a` and `b` relative to the largest component of `a`, each
/// component divided by its state's nominal value.
fn scaled_difference(wrist: &Wrist, a: &[f64; STATES], b: &[f64; STATES]) -> f64 {
    let scales = wrist.state_scales();
    let norm = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0_f64, f64::max);
    let size = norm(&mut a.iter().zip(&scales).map(|(x, s)| (x / s).abs()));
    let error = norm(
        &mut a
            .iter()
            .zip(b)
            .zip(&scales)
            .map(|((x, y), s)| ((x - y) / s).abs()),
    );
    if size == 0.0 {
        error
    } else {
        error / size
    }
}

/// The check of `samples` random states of `params` in each friction mode.
fn check(params: WristParams, samples: usize, seed: u64) {
    let wrist = Wrist::new(params);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for mode in MODES {
        for sample in 0..samples {
            let state = random_state(&wrist, mode, &mut rng);
            let inputs = random_inputs(&wrist, 0.5, &mut rng);
            let exchange = Exchange::new(&wrist, &state, &inputs);
            let direction = random_seed(&wrist, &mut rng);
            let exact = exchange.directional_derivative(&wrist, &state, &inputs, &direction);
            let fd = central_difference(&wrist, &exchange, &state, &inputs, &direction, 1e-6);
            let error = scaled_difference(&wrist, &exact, &fd);
            assert!(
                error <= 1e-6,
                "{mode:?}, sample {sample}: relative error {error:e}\nexact {exact:?}\nfd {fd:?}"
            );
        }
    }
}

#[test]
fn directional_derivatives_of_the_papers_model_match_central_differences_in_each_friction_mode() {
    check(WristParams::default(), 40, 1);
}

#[test]
fn directional_derivatives_with_every_effect_on_match_central_differences_in_each_friction_mode() {
    check(effects_on(), 40, 2);
}

/// The dual numbers carry the `f64` arithmetic in their values: the right-hand side in
/// dual numbers has the simulation's derivatives as its value parts, bit for bit.
#[test]
fn the_dual_right_hand_side_has_the_f64_derivatives_as_its_value() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for params in [WristParams::default(), effects_on()] {
        let wrist = Wrist::new(params);
        for mode in MODES {
            let state = random_state(&wrist, mode, &mut rng);
            let inputs = random_inputs(&wrist, 0.5, &mut rng);
            let holds = wrist.slip_holds(&state, &inputs);
            let mut real = [0.0; STATES];
            wrist.derivatives_held(&state.y, &state.discrete, &inputs, &holds, &mut real);
            let y = state.y.map(|v| Dual::new(v, 1.0));
            let dual_inputs = Inputs {
                axes: inputs.axes.map(|a| AxisInput {
                    reference: Dual::new(a.reference, 0.0),
                    load: Dual::new(a.load, 0.0),
                }),
            };
            let mut dual = [Dual::default(); STATES];
            wrist.derivatives_held(&y, &state.discrete, &dual_inputs, &holds, &mut dual);
            let values = dual.map(|d| d.re.to_bits());
            assert_eq!(values, real.map(f64::to_bits), "{mode:?}");
        }
    }
}
