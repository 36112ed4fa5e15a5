//! The physics of each effect on: leaks, heat transfer, lines, spool travel, sensor lag,
//! loads, pressure-dependent friction and supply dynamics, each against its analytic rate
//! or an independent computation.

use super::*;

/// Both chambers sealed (flow control valve shut) and the piston held by friction.
fn sealed_and_held() -> WristParams {
    let mut p = WristParams::default();
    for a in [&mut p.x, &mut p.y] {
        a.orifice_area = 0.0;
        a.coulomb_friction = 1e3;
    }
    p
}

fn rest() -> Inputs {
    Inputs::default()
}

/// Pressures of axis x every `interval` up to `duration`.
fn pressures(p: WristParams, inputs: &InputTable, duration: f64, interval: f64) -> Trajectory {
    simulate(p, SolverSettings::default(), inputs, duration, interval)
        .expect("stays in the model's domain")
}

fn constant(inputs: Inputs) -> InputTable {
    InputTable::new(vec![0.0], vec![inputs])
}

#[test]
fn internal_leakage_equalises_sealed_chambers_at_the_laminar_rate() {
    let mut p = sealed_and_held();
    let (p1, p2) = (5.0e5, 2.0e5);
    (p.x.p1_initial, p.x.p2_initial) = (p1, p2);
    p.x.internal_leakage = 5e-11;
    let t = pressures(p, &constant(rest()), 1.0, 1e-2);
    // Eq. (7) with m = C (P1 - P2) out of 1 and into 2, V fixed: the difference decays with
    // rate C k R Ts (1/V1 + 1/V2), and the air (P1 V1 + P2 V2) is conserved.
    let g = p.gas;
    let v0 = p.x.dead_volume;
    let rate = 5e-11 * g.heat_capacity_ratio * g.gas_constant * g.supply_temperature * 2.0 / v0;
    for (k, o) in t.outputs.iter().enumerate() {
        let dp = o.axes[0].p1 - o.axes[0].p2;
        let expected = (p1 - p2) * (-rate * t.times[k]).exp();
        assert!(
            (dp - expected).abs() <= 1e-3 * (p1 - p2),
            "t = {}",
            t.times[k]
        );
        assert!((o.axes[0].p1 + o.axes[0].p2 - (p1 + p2)).abs() < 1e-6 * p1);
    }
    let last = t.outputs.last().unwrap().axes[0];
    assert!((last.p1 - last.p2).abs() < 0.01 * (p1 - p2), "equalised");
}

#[test]
fn external_leakage_empties_a_sealed_chamber_to_the_atmosphere() {
    let mut p = sealed_and_held();
    (p.x.p1_initial, p.x.p2_initial) = (5.0e5, 3.0e5);
    p.x.external_leakage = 5e-11;
    let t = pressures(p, &constant(rest()), 1.5, 1e-2);
    let g = p.gas;
    let rate =
        5e-11 * g.heat_capacity_ratio * g.gas_constant * g.supply_temperature / p.x.dead_volume;
    let patm = p.atmospheric_pressure;
    for (k, o) in t.outputs.iter().enumerate() {
        for (p0, now) in [(5.0e5, o.axes[0].p1), (3.0e5, o.axes[0].p2)] {
            let expected = patm + (p0 - patm) * (-rate * t.times[k]).exp();
            assert!((now - expected).abs() < 1e-3 * (p0 - patm));
            // The flow goes as sqrt(P - Patm) at the atmosphere, a slope the steps cannot
            // follow exactly: within the solver's relative tolerance (1e-4) of it.
            assert!(
                now >= patm * (1.0 - 1e-4),
                "never below the atmosphere: {now}"
            );
        }
    }
    let last = t.outputs.last().unwrap().axes[0];
    assert!(last.p1 - patm < 0.01 * (5.0e5 - patm));
}

/// Eq. 8's law of `p`'s gas and the rate `k R Ts C A / (sqrt(Ts) V)` at which a chamber of
/// the dead volume leaking through an orifice of area `area` empties while choked.
fn choked_emptying(
    p: &WristParams,
    area: f64,
) -> (vibratory_wrist::model::orifice::OrificeLaw, f64) {
    let g = p.gas;
    let law = vibratory_wrist::model::orifice::OrificeLaw::new(&g);
    let rate = g.heat_capacity_ratio * g.gas_constant * g.supply_temperature * law.choked * area
        / (g.supply_temperature.sqrt() * p.x.dead_volume);
    (law, rate)
}

/// The orifice form: a chamber leaking through an orifice of area A to the atmosphere is
/// choked while P > Patm / 0.528 (eq. 8), its flow then `C A P / sqrt(Ts)`, so eq. 7 at
/// fixed volume makes P itself decay exponentially, at the rate `k R Ts C A / (sqrt(Ts) V)`
/// (where the laminar leak makes P - Patm decay), and below that it slows down to the
/// atmosphere, never crossing it.
#[test]
fn an_orifice_leak_empties_a_sealed_chamber_exponentially_while_choked() {
    let mut p = sealed_and_held();
    (p.x.p1_initial, p.x.p2_initial) = (5.0e5, 3.0e5);
    let area = 2e-8;
    p.x.external_leak_area = area;
    let t = pressures(p, &constant(rest()), 2.0, 1e-2);
    let (law, rate) = choked_emptying(&p, area);
    let patm = p.atmospheric_pressure;
    let mut checked = 0;
    for (k, o) in t.outputs.iter().enumerate() {
        for (p0, now) in [(5.0e5, o.axes[0].p1), (3.0e5, o.axes[0].p2)] {
            let expected = p0 * (-rate * t.times[k]).exp();
            if expected > 1.05 * patm / law.critical_ratio {
                assert!(
                    (now - expected).abs() < 1e-3 * p0,
                    "t = {}: {now} against {expected}",
                    t.times[k]
                );
                checked += 1;
            }
            // The flow goes as sqrt(P - Patm) at the atmosphere, a slope the steps cannot
            // follow exactly: within the solver's relative tolerance (1e-4) of it.
            assert!(
                now >= patm * (1.0 - 1e-4),
                "never below the atmosphere: {now}"
            );
        }
    }
    assert!(
        checked > 20,
        "the choked stretch is long enough to check ({checked})"
    );
    let last = t.outputs.last().unwrap().axes[0];
    assert!(
        last.p1 - patm < 0.05 * (5.0e5 - patm),
        "emptied: {}",
        last.p1
    );
}

#[test]
fn a_one_chamber_orifice_leak_empties_that_chamber_alone() {
    let mut p = sealed_and_held();
    (p.x.p1_initial, p.x.p2_initial) = (5.0e5, 5.0e5);
    let area = 2e-8;
    p.x.external_leak_area_2 = area;
    let t = pressures(p, &constant(rest()), 0.5, 1e-2);
    // Chamber 2 empties at the choked rate of eq. 8 (as in the test above), chamber 1 is
    // sealed and stays where it was.
    let (law, rate) = choked_emptying(&p, area);
    for (k, o) in t.outputs.iter().enumerate() {
        let expected = 5.0e5 * (-rate * t.times[k]).exp();
        assert!(
            (o.axes[0].p1 - 5.0e5).abs() < 1.0,
            "chamber 1: {}",
            o.axes[0].p1
        );
        if expected > 1.05 * p.atmospheric_pressure / law.critical_ratio {
            assert!(
                (o.axes[0].p2 - expected).abs() < 5e-4 * 5.0e5,
                "t = {}: {} against {expected}",
                t.times[k],
                o.axes[0].p2
            );
        }
    }
    assert!(t.outputs.last().unwrap().axes[0].p2 < 0.9 * 5.0e5);
}

#[test]
fn heat_transfer_makes_a_sealed_compression_polytropic() {
    // Sealed chambers, no friction, a load pushes the piston: with n the air follows
    // P V^n = const (eq. 7 with m = 0), between the isothermal (n = 1) and the adiabatic k.
    let mut finals = Vec::new();
    for n in [1.0, 1.2, 0.0] {
        let mut p = WristParams::default();
        p.x.orifice_area = 0.0;
        (p.x.coulomb_friction, p.x.stiction_friction) = (0.0, 0.0);
        p.x.viscous_friction = 200.0;
        p.x.polytropic_exponent = n;
        let load = Inputs {
            axes: [
                AxisInput {
                    reference: 0.0,
                    load: -15.0,
                },
                AxisInput::default(),
            ],
        };
        let t = pressures(p, &constant(load), 0.5, 1e-3);
        let exponent = if n == 0.0 { 1.4 } else { n };
        let (a, v0, p0) = (p.x.piston_area, p.x.dead_volume, p.x.p1_initial);
        for o in &t.outputs {
            let x = o.axes[0].position;
            let c1 = o.axes[0].p1 * (v0 + a * x).powf(exponent) / (p0 * v0.powf(exponent));
            let c2 = o.axes[0].p2 * (v0 - a * x).powf(exponent) / (p0 * v0.powf(exponent));
            assert!(
                (c1 - 1.0).abs() < 1e-6 && (c2 - 1.0).abs() < 1e-6,
                "n = {n}"
            );
        }
        let last = t.outputs.last().unwrap().axes[0];
        // At rest the pressures balance the load.
        assert!((a * (last.p1 - last.p2) - 15.0).abs() < 0.05);
        finals.push(last.position);
    }
    // The stiffer the gas (larger n), the less the load compresses it.
    assert!(finals[0] < finals[1] && finals[1] < finals[2], "{finals:?}");
}

#[test]
fn wall_heat_flow_brings_a_sealed_compression_to_the_isothermal_state() {
    // Sealed chambers, no friction, a load pushes the piston: at first the air is
    // compressed nearly adiabatically and warms, then the walls take the heat away and
    // the air ends isothermal at Ts with P V = P0 V0 (its mass is sealed in), at the
    // position of the isothermal (n = 1) polytropic model.
    let settle = |configure: &dyn Fn(&mut WristParams)| {
        let mut p = WristParams::default();
        p.x.orifice_area = 0.0;
        (p.x.coulomb_friction, p.x.stiction_friction) = (0.0, 0.0);
        p.x.viscous_friction = 200.0;
        configure(&mut p);
        let load = Inputs {
            axes: [
                AxisInput {
                    reference: 0.0,
                    load: -15.0,
                },
                AxisInput::default(),
            ],
        };
        let mut sim = Simulation::new(p, SolverSettings::default(), 0.0, &load);
        let mut hottest: f64 = 0.0;
        for k in 1..=800 {
            sim.advance_to(k as f64 * 1e-2, &load)
                .expect("stays in the model's domain");
            hottest = hottest.max(sim.state.axis(0)[T1]);
        }
        (p, *sim.state.axis(0), hottest)
    };
    let (p, walled, hottest) = settle(&|p| p.x.wall_heat_conductance = 0.02);
    let (_, isothermal, _) = settle(&|p| p.x.polytropic_exponent = 1.0);
    let ts = p.gas.supply_temperature;
    assert!(
        hottest > ts + 1.0,
        "the compressed chamber warms first: {hottest} K"
    );
    assert!((walled[T1] - ts).abs() < 1e-3 && (walled[T2] - ts).abs() < 1e-3);
    let (a, v0, p0) = (p.x.piston_area, p.x.dead_volume, p.x.p1_initial);
    let x = walled[X];
    assert!((walled[P1] * (v0 + a * x) / (p0 * v0) - 1.0).abs() < 1e-6);
    assert!((walled[P2] * (v0 - a * x) / (p0 * v0) - 1.0).abs() < 1e-6);
    assert!((x - isothermal[X]).abs() < 1e-7, "{x} vs {}", isothermal[X]);
}

/// Chamber 1 charged from the atmosphere, piston held: the time P1 needs to reach
/// `Patm + fraction (Ps - Patm)`. The run starts a quarter carrier period in (E = +Em, so
/// valve 1 starts closed), then a huge positive control error commands it open for good.
fn charge_time(p: WristParams, fraction: f64) -> f64 {
    switch_time(p, fraction, true)
}

/// Chamber 1 vented from the supply, piston held: the time P1 needs to fall to
/// `Patm + (1 - fraction) (Ps - Patm)`. The run starts three quarters of a carrier period in
/// (E = -Em, so valve 1 starts open), then a huge negative control error commands it off
/// for good.
fn vent_time(p: WristParams, fraction: f64) -> f64 {
    switch_time(p, fraction, false)
}

/// [`charge_time`] (`charge`) or [`vent_time`].
fn switch_time(p: WristParams, fraction: f64, charge: bool) -> f64 {
    let mut p = p;
    p.x.kp = 100.0;
    p.x.coulomb_friction = 1e3;
    let (patm, ps) = (p.atmospheric_pressure, p.supply_pressure);
    let (from, target, reference, phase) = if charge {
        (patm, patm + fraction * (ps - patm), 0.004, 0.25)
    } else {
        (ps, patm + (1.0 - fraction) * (ps - patm), -0.004, 0.75)
    };
    (p.x.p1_initial, p.x.p2_initial) = (from, from);
    let step = |r| Inputs {
        axes: [
            AxisInput {
                reference: r,
                load: 0.0,
            },
            AxisInput::default(),
        ],
    };
    let t0 = phase / p.x.carrier_frequency;
    let inputs = InputTable::new(vec![t0, t0 + 1e-9], vec![step(0.0), step(reference)]);
    let mut sim = Simulation::new(p, SolverSettings::default(), t0, &inputs.at(t0));
    assert_eq!(
        sim.state.discrete[0].valve1.open, !charge,
        "valve 1 at the start"
    );
    let interval = 2e-5;
    let mut before = (t0, sim.state.axis(0)[P1]);
    for k in 1..=5000 {
        let t = t0 + k as f64 * interval;
        sim.advance_to(t, &inputs)
            .expect("stays in the model's domain");
        let now = sim.state.axis(0)[P1];
        if (now >= target) == charge {
            // Linear interpolation between the samples around the crossing.
            return before.0 + interval * (target - before.1) / (now - before.1);
        }
        before = (t, now);
    }
    panic!("P1 never reached {target} Pa");
}

#[test]
fn tube_delays_the_chamber_pressure_by_its_time_constant() {
    let base = WristParams::default();
    let (vt, tau) = (0.3e-6, 2e-3);
    let mut lined = base;
    (lined.x.tube_volume, lined.x.tube_time_constant) = (vt, tau);
    // While the valve flow is choked it does not depend on the line pressure, so line and
    // chamber fill as in the lumped model and the chamber lags the line: by
    // tau Vc / (Vc + Vt) (the RC lag of a series line volume).
    let vc = base.x.dead_volume - vt;
    let expected = tau * vc / (vc + vt);
    let delay = charge_time(lined, 0.25) - charge_time(base, 0.25);
    eprintln!("tube: delay {delay} s, expected {expected} s");
    assert!(
        (delay - expected).abs() < 0.02 * expected,
        "delay {delay} s, expected {expected} s"
    );
}

#[test]
fn spool_travel_delays_the_charge_by_its_time_constant() {
    let base = WristParams::default();
    let tau = 3e-3;
    let mut slow = base;
    slow.x.valve_time_constant = tau;
    // The choked supply flow is proportional to the opening 1 - exp(-t/tau), whose deficit
    // integrates to tau: the charge lags by tau, a little more because the closing exhaust
    // path still vents some air.
    let mut settled = slow;
    settled.x.valve_time_constant = 0.0;
    let delay = charge_time(slow, 0.25) - charge_time(settled, 0.25);
    eprintln!("spool: delay {delay} s for tau {tau} s");
    assert!(
        delay > 0.9 * tau && delay < 1.5 * tau,
        "delay {delay} s for tau {tau} s"
    );
}

#[test]
fn sensor_lag_delays_what_the_controller_sees() {
    let mut p = WristParams::default();
    let tau = 4e-3;
    p.x.sensor_time_constant = tau;
    let interval = 1e-4;
    let t = pressures(p, &constant(rest()), 0.6, interval);
    let x = t.signal(0, |o| o.position);
    let s = t.signal(0, |o| o.sensor_position);
    let u = t.signal(0, |o| o.control);
    // The reading is the first-order low-pass of the position (trapezoidal filter of the
    // recorded position as an independent check).
    let mut filtered = s[0];
    let mut worst: f64 = 0.0;
    let amplitude = x.iter().cloned().fold(0.0, |m: f64, v| m.max(v.abs()));
    for k in 1..x.len() {
        let a = interval / tau;
        filtered = (filtered * (1.0 - 0.5 * a) + 0.5 * a * (x[k] + x[k - 1])) / (1.0 + 0.5 * a);
        worst = worst.max((filtered - s[k]).abs());
    }
    assert!(
        worst < 0.01 * amplitude,
        "filter error {worst} of {amplitude}"
    );
    // The controller (Ki = 0) acts on the reading, not on the position: u = -Kp Ks x_s.
    let gain = p.x.kp * p.x.sensor_gain;
    for k in 0..x.len() {
        assert!((u[k] + gain * s[k]).abs() < 1e-9 * gain * amplitude.max(1e-6));
    }
    // And the reading lags: the cross-correlation of x and x_s peaks at a positive lag.
    let lag = best_lag(&x[2000..], &s[2000..], 100);
    let lag = lag as f64 * interval;
    eprintln!("sensor: lag {lag} s for tau {tau} s, filter error {worst} m");
    assert!(lag > 0.3 * tau && lag < 1.5 * tau, "lag {lag} s");
}

/// Axis x's reading and position under a sensor of scale `s` and offset `o`, the PI's
/// Ki set to `ki`, after asserting that the reading is `s` times the position of the
/// equivalent ideal-sensor loop plus `o` to 1e-9 m.
fn sensor_loop_against_its_equivalent(s: f64, o: f64, xd: f64, ki: f64) -> (Vec<f64>, Vec<f64>) {
    let mut sensor = WristParams::default();
    sensor.x.ki = ki;
    sensor.x.sensor_scale = s;
    sensor.x.sensor_offset = o;
    let (reading, position) = reading_and_position(sensor, xd);
    let mut ideal = WristParams::default();
    ideal.x.ki = ki;
    ideal.x.sensor_gain *= s;
    let (_, equivalent) = reading_and_position(ideal, (xd - o) / s);
    let worst = reading
        .iter()
        .zip(&equivalent)
        .map(|(r, x)| (r - (s * x + o)).abs())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-9,
        "Ki = {ki}: reading against the equivalent loop: {worst:e} m"
    );
    (reading, position)
}

/// Axis x's sensor reading of `p` under the constant reference `reference`, and its
/// position, every 1 ms for 0.5 s, by the paper's RK4 (a fixed step: two runs of one
/// equation differ by rounding alone, as the event solver's tolerances would not).
fn reading_and_position(p: WristParams, reference: f64) -> (Vec<f64>, Vec<f64>) {
    let mut inputs = rest();
    inputs.axes[0].reference = reference;
    let t = simulate(p, SolverSettings::paper(), &constant(inputs), 0.5, 1e-3)
        .expect("stays in the model's domain");
    (
        t.signal(0, |o| o.sensor_position),
        t.signal(0, |o| o.position),
    )
}

/// The controller of eq. (1) closes the loop on the sensor's reading `s x + o`: with the
/// sensor zeroed `o` off the centre and reading `s` per metre, the reading under a
/// reference `xd` is `s` times the position of an ideal sensor's loop of gain `s Ks`
/// under the reference `(xd - o) / s`, plus `o` (eq. 1 with x replaced by the reading;
/// the chambers see the piston, eq. 7). The integral term of eq. (1) integrates the
/// same reading, so the equivalence holds with Ki > 0 as well.
#[test]
fn the_loop_closes_on_the_sensors_reading_with_its_gain_and_offset() {
    let (s, o, xd) = (1.1, 1.2e-3, 0.5e-3);
    let (reading, position) = sensor_loop_against_its_equivalent(s, o, xd, 0.0);
    let (integrating, _) = sensor_loop_against_its_equivalent(s, o, xd, 0.5);
    assert!(
        reading
            .iter()
            .zip(&integrating)
            .any(|(a, b)| (a - b).abs() > 1e-6),
        "Ki = 0.5 changes the reading's course"
    );
    // The piston itself settles where the reading meets the reference: about (xd - o) / s,
    // 1.14 mm behind where an ideal sensor's loop holds it, near xd.
    let settled = |v: &[f64]| v[300..].iter().sum::<f64>() / v[300..].len() as f64;
    let (_, at_reference) = reading_and_position(WristParams::default(), xd);
    let shift = settled(&at_reference) - settled(&position);
    let expected = xd - (xd - o) / s;
    assert!(
        (shift - expected).abs() < 0.1 * expected,
        "piston {shift:e} m off the ideal sensor's, expected about {expected:e} m"
    );
}

#[test]
fn a_second_order_sensor_is_a_first_order_lag_of_a_filtered_position() {
    let mut p = WristParams::default();
    let (tau, filter) = (3e-3, 2e-3);
    (p.x.sensor_time_constant, p.x.sensor_filter_time_constant) = (tau, filter);
    let interval = 1e-4;
    let t = pressures(p, &constant(rest()), 0.6, interval);
    let x = t.signal(0, |o| o.position);
    let s = t.signal(0, |o| o.sensor_position);
    // Two first-order stages in series (trapezoidal filters of the recorded position, an
    // independent check of the two real poles).
    let stage = |input: &[f64], tau: f64, start: f64| {
        let a = interval / tau;
        let mut out = vec![start];
        for k in 1..input.len() {
            let last = out[k - 1];
            out.push(
                (last * (1.0 - 0.5 * a) + 0.5 * a * (input[k] + input[k - 1])) / (1.0 + 0.5 * a),
            );
        }
        out
    };
    let twice = stage(&stage(&x, filter, s[0]), tau, s[0]);
    let amplitude = x.iter().cloned().fold(0.0, |m: f64, v| m.max(v.abs()));
    let worst = twice
        .iter()
        .zip(&s)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let once = stage(&x, tau, s[0]);
    let first_order = once
        .iter()
        .zip(&s)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("second-order sensor: error {worst} m, a first-order lag's {first_order} m");
    assert!(
        worst < 0.01 * amplitude,
        "filter error {worst} of {amplitude}"
    );
    assert!(
        first_order > 5.0 * worst,
        "first-order {first_order}, second {worst}"
    );
    // The lag of two poles is the sum of their time constants at low frequency.
    let lag = best_lag(&x[2000..], &s[2000..], 150) as f64 * interval;
    assert!(
        lag > 0.3 * (tau + filter) && lag < 1.5 * (tau + filter),
        "lag {lag} s"
    );
}

#[test]
fn a_spool_opens_with_its_time_constant_and_closes_with_its_closing_one() {
    let base = WristParams::default();
    let (opening, closing) = (2e-3, 6e-3);
    let mut spool = base;
    (
        spool.x.valve_time_constant,
        spool.x.valve_closing_time_constant,
    ) = (opening, closing);
    // As in `spool_travel_delays_the_charge_by_its_time_constant`: the charge lags by about
    // the opening's time constant, the venting (the exhaust path opening as the spool
    // closes) by about the closing's.
    let charge = charge_time(spool, 0.25) - charge_time(base, 0.25);
    let vent = vent_time(spool, 0.25) - vent_time(base, 0.25);
    eprintln!("spool: charge {charge} s for {opening} s, vent {vent} s for {closing} s");
    assert!(
        charge > 0.9 * opening && charge < 1.5 * opening,
        "charge delay {charge} s for an opening of {opening} s"
    );
    assert!(
        vent > 0.9 * closing && vent < 1.5 * closing,
        "vent delay {vent} s for a closing of {closing} s"
    );
}

/// The shift (in samples, 0..max) of `b` behind `a` that correlates them best.
fn best_lag(a: &[f64], b: &[f64], max: usize) -> usize {
    let n = a.len() - max;
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (ma, mb) = (mean(a), mean(b));
    (0..max)
        .max_by(|&i, &j| {
            let c = |lag: usize| -> f64 {
                (0..n).map(|k| (a[k] - ma) * (b[k + lag] - mb)).sum::<f64>()
            };
            c(i).total_cmp(&c(j))
        })
        .unwrap()
}

fn mean_position(p: WristParams, axis: usize) -> f64 {
    let t = pressures(p, &constant(rest()), 2.0, 1e-3);
    let x = t.signal(axis, |o| o.position);
    let tail = &x[1000..];
    tail.iter().sum::<f64>() / tail.len() as f64
}

#[test]
fn constant_load_shifts_the_mean_position_its_way_and_acts_as_a_load() {
    let base = mean_position(WristParams::default(), 0);
    let mut pushed = WristParams::default();
    pushed.x.constant_load = 5.0;
    let mut pulled = WristParams::default();
    pulled.x.constant_load = -5.0;
    let (up, down) = (mean_position(pushed, 0), mean_position(pulled, 0));
    assert!(up > base + 1e-5 && down < base - 1e-5, "{down} {base} {up}");
    // The undeclared force is a load: the same as declaring it in x.load (eq. 9's F_l).
    let declared = Inputs {
        axes: [
            AxisInput {
                reference: 0.0,
                load: 5.0,
            },
            AxisInput::default(),
        ],
    };
    let a = pressures(pushed, &constant(rest()), 0.5, 1e-3);
    let b = pressures(WristParams::default(), &constant(declared), 0.5, 1e-3);
    assert_eq!(a.signal(0, |o| o.position), b.signal(0, |o| o.position));
}

/// Where the x piston stands after 0.2 s with both chambers of `p` sealed at `chamber`
/// (Pa absolute, no net pressure force) under a load of 1.2 times the paper's breakaway
/// force, m: exactly 0 while the seals hold it.
fn x_under_breakaway_load(mut p: WristParams, chamber: f64) -> f64 {
    p.x.orifice_area = 0.0;
    (p.x.p1_initial, p.x.p2_initial) = (chamber, chamber);
    let load = Inputs {
        axes: [
            AxisInput {
                reference: 0.0,
                load: 1.2 * breakaway(&p),
            },
            AxisInput::default(),
        ],
    };
    let t = pressures(p, &constant(load), 0.2, 1e-3);
    t.signal(0, |o| o.position).last().copied().unwrap()
}

/// The paper's breakaway force of the x axis, Fcoul + Fstic (Fig. 4), N.
fn breakaway(p: &WristParams) -> f64 {
    p.x.coulomb_friction + p.x.stiction_friction
}

#[test]
fn pressure_dependent_friction_holds_a_load_the_paper_friction_cannot() {
    // Sealed chambers at 5 bar each: no net pressure force; a load a little above the
    // paper's breakaway force moves the piston, unless friction grows with pressure.
    let mut p = WristParams::default();
    let moved = x_under_breakaway_load(p, 5e5);
    assert!(moved > 1e-4, "paper friction lets go: x = {moved}");
    // c_p * gauge = 0.3 breakaway: the raised breakaway exceeds the load.
    let gauge = 2.0 * (5e5 - p.atmospheric_pressure);
    p.x.friction_pressure_coefficient = 0.3 * breakaway(&p) / gauge;
    let held = x_under_breakaway_load(p, 5e5);
    assert_eq!(held, 0.0, "pressure-loaded seals hold");
}

/// The power-law form: each chamber's gauge pressure g to the power m, in units of 1 bar
/// (`friction_pressure_exponent`). Sealed at 4 bar gauge each, the seals are loaded by
/// 2 * 4^m bar: 8 bar linear, 4 bar at m = 0.5, 16 bar at m = 1.5. The coefficient that
/// raises the breakaway force by 0.3 of itself when linear (and holds a load of 1.2
/// breakaways) raises it by 0.15 at m = 0.5, and the load moves the piston (some 50 um,
/// until the sealed air stops it); at m = 1.5 by 0.6, and it holds.
#[test]
fn a_power_law_seal_loads_by_each_chambers_pressure_to_its_exponent() {
    let run = |m: f64| {
        let mut p = WristParams::default();
        p.x.friction_pressure_coefficient = 0.3 * breakaway(&p) / 8e5;
        p.x.friction_pressure_exponent = m;
        x_under_breakaway_load(p, p.atmospheric_pressure + 4e5)
    };
    assert_eq!(run(1.0), 0.0, "linear: held");
    let moved = run(0.5);
    assert!(
        moved > 1e-6,
        "m = 0.5: the load moves the piston: x = {moved}"
    );
    assert_eq!(run(1.5), 0.0, "m = 1.5: held");
}

#[test]
fn supply_pressure_sags_while_valves_draw_and_more_through_a_smaller_regulator() {
    let sag = |area: f64| {
        let p = WristParams {
            supply_volume: 2e-5,
            supply_orifice_area: area,
            ..WristParams::default()
        };
        let t = pressures(p, &constant(rest()), 1.0, 1e-3);
        let ps = t.signal(0, |o| o.p_supply);
        assert_eq!(ps[0], p.supply_pressure, "starts at Ps");
        assert_eq!(ps, t.signal(1, |o| o.p_supply), "one supply for both axes");
        let tail = &ps[500..];
        let mean = tail.iter().sum::<f64>() / tail.len() as f64;
        assert!(tail
            .iter()
            .all(|&v| v <= p.supply_pressure && v > p.atmospheric_pressure));
        p.supply_pressure - mean
    };
    let (narrow, wide) = (sag(1e-8), sag(1e-7));
    eprintln!("supply: mean sag {narrow} Pa (A_r 1e-8 m2), {wide} Pa (1e-7 m2)");
    assert!(narrow > 0.05 * 5e5, "a narrow regulator sags: {narrow} Pa");
    assert!(wide > 0.0 && wide < 0.5 * narrow, "{wide} vs {narrow}");
}

/// The pressure-regulator form: a delivery G_r (Ps - P_sup) in place of the orifice. At the
/// steady mean the delivery equals the valves' mean demand, which hardly depends on a sag of
/// a few per cent of Ps, so the mean sag goes as 1 / G_r: doubling the conductance halves it
/// (an orifice's sag goes as 1 / A_r^2 near equal pressures instead).
#[test]
fn a_proportional_regulator_sags_in_inverse_proportion_to_its_conductance() {
    let sag = |conductance: f64| {
        let p = WristParams {
            supply_volume: 2e-5,
            supply_orifice_area: 0.0,
            supply_regulator_conductance: conductance,
            ..WristParams::default()
        };
        let t = pressures(p, &constant(rest()), 1.0, 1e-3);
        let tail = &t.signal(0, |o| o.p_supply)[500..];
        p.supply_pressure - tail.iter().sum::<f64>() / tail.len() as f64
    };
    let (soft, stiff) = (sag(4e-9), sag(8e-9));
    eprintln!("regulator: mean sag {soft} Pa (G_r 4e-9), {stiff} Pa (8e-9)");
    assert!(
        soft > 2e3 && soft < 0.1 * 5e5,
        "a visible sag of a few per cent: {soft} Pa"
    );
    let ratio = soft / stiff;
    assert!(
        (ratio - 2.0).abs() < 0.2,
        "sag ratio {ratio}, expected about 2"
    );
}
