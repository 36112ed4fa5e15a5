//! The model's parts against the paper's equations: eq. (8)'s constants, eq. (7)'s adiabatic
//! law, the modulator of eqs. (2)-(3) against eq. (5), the valve delays.

use vibratory_wrist::model::orifice::OrificeLaw;
use vibratory_wrist::model::params::Gas;
use vibratory_wrist::model::pwm::{carrier, s1};
use vibratory_wrist::model::units::{CM2, KGF_PER_CM2};
use vibratory_wrist::model::valve::Valve;
use vibratory_wrist::model::{AxisInput, Inputs, WristParams};
use vibratory_wrist::simulation::{simulate, InputSignal};
use vibratory_wrist::solver::SolverSettings;

const T_S: f64 = 298.15;
const K: f64 = 1.4;

/// Eq. (8) in the paper's units: W (kgf/s) for Ae (cm^2), P (kgf/cm^2), from our SI mass flow.
/// A mass flow of 1 kg/s weighs 1 kgf, so W = m numerically.
fn paper_units_flow(ae_cm2: f64, pu: f64, pd: f64) -> f64 {
    OrificeLaw::new(&Gas::default()).mass_flow(ae_cm2 * CM2, pu * KGF_PER_CM2, pd * KGF_PER_CM2)
}

#[test]
fn eq8_choked_constant_is_0_3965() {
    // W = 0.3965 Ae Pu / sqrt(Ts) below the critical ratio.
    for (pu, pd) in [(6.0, 1.0), (6.0, 3.0), (3.5, 1.0)] {
        let c = paper_units_flow(1.0, pu, pd) * T_S.sqrt() / pu;
        assert!(
            (c - 0.3965).abs() < 0.0005,
            "choked constant {c} at {pd}/{pu}"
        );
    }
}

#[test]
fn eq8_subsonic_constant_is_1_532() {
    // W = 1.532 Ae Pu/sqrt(Ts) (Pd/Pu)^(1/k) sqrt(1 - (Pd/Pu)^((k-1)/k)) above it.
    for r in [0.55f64, 0.7, 0.9, 0.99] {
        let pu = 6.0;
        let shape = r.powf(1.0 / K) * (1.0 - r.powf((K - 1.0) / K)).sqrt();
        let c = paper_units_flow(1.0, pu, r * pu) * T_S.sqrt() / (pu * shape);
        assert!(
            (c - 1.532).abs() < 0.0015,
            "subsonic constant {c} at ratio {r}"
        );
    }
}

#[test]
fn eq8_branches_meet_at_the_critical_ratio() {
    let law = OrificeLaw::new(&Gas::default());
    assert!(
        (law.critical_ratio - 0.528).abs() < 0.0005,
        "critical ratio {}",
        law.critical_ratio
    );
    let pu = 6.0 * KGF_PER_CM2;
    let below = law.mass_flow(1e-8, pu, pu * law.critical_ratio * (1.0 - 1e-9));
    let above = law.mass_flow(1e-8, pu, pu * law.critical_ratio * (1.0 + 1e-9));
    assert!(((below - above) / below).abs() < 1e-8, "{below} vs {above}");
    // Subsonic flow falls monotonically to zero as the ratio goes to 1.
    let flows: Vec<f64> = (53..=100)
        .map(|i| law.mass_flow(1e-8, pu, pu * i as f64 / 100.0))
        .collect();
    assert!(flows.windows(2).all(|w| w[1] < w[0]) && flows[flows.len() - 1] == 0.0);
}

#[test]
fn eq8_flow_reverses_with_the_pressure_ratio() {
    let law = OrificeLaw::new(&Gas::default());
    let (a, b) = (5.0e5, 2.0e5);
    assert!(law.mass_flow(1e-8, a, b) > 0.0);
    assert_eq!(law.mass_flow(1e-8, a, b), -law.mass_flow(1e-8, b, a));
}

/// Closed chambers (Ae = 0), no friction, the piston moved by a sinusoidal load: eq. (7)
/// with W = 0 is the adiabat, P V^k = const.
#[test]
fn eq7_closed_chamber_keeps_p_v_to_the_k_constant() {
    struct SineLoad;
    impl InputSignal for SineLoad {
        fn at(&self, t: f64) -> Inputs {
            let mut i = Inputs::default();
            i.axes[0] = AxisInput {
                reference: 0.0,
                load: 15.0 * (2.0 * std::f64::consts::PI * 3.0 * t).sin(),
            };
            i
        }
    }
    let mut p = WristParams::default();
    p.x.orifice_area = 0.0;
    p.x.coulomb_friction = 0.0;
    p.x.stiction_friction = 0.0;
    p.x.viscous_friction = 5.0;
    let trajectory = simulate(p, SolverSettings::default(), &SineLoad, 1.0, 1e-3)
        .expect("stays in the model's domain");
    let (a, v0) = (p.x.piston_area, p.x.dead_volume);
    let invariant = |o: &vibratory_wrist::simulation::AxisOutputs| {
        [
            o.p1 * (v0 + a * o.position).powf(K),
            o.p2 * (v0 - a * o.position).powf(K),
        ]
    };
    let first = invariant(&trajectory.outputs[0].axes[0]);
    let travel = trajectory
        .signal(0, |o| o.position)
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(
        travel > 1e-3,
        "the piston must move for the test to mean anything: {travel}"
    );
    for o in &trajectory.outputs {
        let now = invariant(&o.axes[0]);
        for c in 0..2 {
            assert!(
                ((now[c] - first[c]) / first[c]).abs() < 1e-6,
                "P V^k drifted: {} vs {}",
                now[c],
                first[c]
            );
        }
    }
}

/// Fraction of time S1 = +1 over whole periods for a constant u (fine sampling).
fn duty_cycle(u: f64, em: f64, f: f64) -> f64 {
    let n = 200_000;
    let on = (0..n)
        .filter(|&k| s1(u, carrier((k as f64 + 0.5) / (n as f64 * f), em, f)))
        .count();
    on as f64 / n as f64
}

#[test]
fn eq2_3_duty_cycle_is_one_plus_u_over_em_halved() {
    let em = 10.0;
    for u in [-9.0, -5.0, -1.0, 0.0, 2.5, 7.0] {
        let expected = 0.5 * (1.0 + u / em);
        let d = duty_cycle(u, em, 14.0);
        assert!(
            (d - expected).abs() < 1e-4,
            "u = {u}: duty {d}, expected {expected}"
        );
    }
    assert_eq!(duty_cycle(10.5, em, 14.0), 1.0);
    assert_eq!(duty_cycle(-10.5, em, 14.0), 0.0);
}

#[test]
fn eq2_carrier_is_the_symmetric_triangle() {
    let (em, f) = (10.0, 14.0);
    let tc = 1.0 / f;
    assert_eq!(carrier(0.0, em, f), 0.0);
    assert!((carrier(tc / 4.0, em, f) - em).abs() < 1e-9);
    assert!((carrier(3.0 * tc / 4.0, em, f) + em).abs() < 1e-9);
    assert!(
        (carrier(tc / 8.0, em, f) - em / 2.0).abs() < 1e-9,
        "rising from 0 at t = 0"
    );
    assert!(
        (carrier(5.0 * tc + tc / 8.0, em, f) - em / 2.0).abs() < 1e-9,
        "periodic"
    );
}

/// Zero-order Bessel function of the first kind, by its power series.
fn bessel_j0(x: f64) -> f64 {
    let (mut term, mut sum) = (1.0, 1.0);
    for k in 1..40 {
        term *= -(x * x / 4.0) / (k as f64 * k as f64);
        sum += term;
    }
    sum
}

/// Eq. (5): for u = u_bar + u_a cos(w' t) the modulated signal has DC u_bar/Em and a carrier
/// line of amplitude (4/pi) J0(pi u_a / 2Em) cos(pi u_bar / 2Em).
#[test]
fn eq5_dc_and_carrier_line_of_the_modulated_signal() {
    let (em, f, f_input) = (10.0, 14.5, 1.0);
    let duration = 2.0; // 29 carrier periods, 2 input periods: no leakage at either.
    let n = 2_000_000;
    for (u_bar, u_a) in [(0.0, 0.0), (3.0, 0.0), (2.0, 4.0), (-4.0, 3.0), (0.0, 8.0)] {
        let (mut dc, mut re, mut im) = (0.0, 0.0, 0.0);
        for k in 0..n {
            let t = (k as f64 + 0.5) * duration / n as f64;
            let u = u_bar + u_a * (2.0 * std::f64::consts::PI * f_input * t).cos();
            let s = if s1(u, carrier(t, em, f)) { 1.0 } else { -1.0 };
            let phase = 2.0 * std::f64::consts::PI * f * t;
            dc += s;
            re += s * phase.cos();
            im += s * phase.sin();
        }
        let dc = dc / n as f64;
        let amplitude = 2.0 * (re * re + im * im).sqrt() / n as f64;
        let pi = std::f64::consts::PI;
        let expected: f64 =
            4.0 / pi * bessel_j0(pi * u_a / (2.0 * em)) * (pi * u_bar / (2.0 * em)).cos();
        assert!((dc - u_bar / em).abs() < 0.02, "DC {dc} vs {}", u_bar / em);
        assert!(
            ((amplitude - expected) / expected).abs() < 0.02,
            "({u_bar}, {u_a}): carrier line {amplitude} vs eq. 5 {expected}"
        );
    }
}

#[test]
fn valve_opens_tau_on_late_and_closes_tau_off_late() {
    let (tau_on, tau_off) = (0.005, 0.010);
    let mut v = Valve::settled(false);
    v.command(1.0, true, tau_on, tau_off);
    assert!(!v.advance(1.0 + tau_on - 1e-9) && !v.open);
    assert!(v.advance(1.0 + tau_on) && v.open);
    v.command(1.02, false, tau_on, tau_off);
    assert!(!v.advance(1.02 + tau_off - 1e-9) && v.open);
    assert!(v.advance(1.02 + tau_off) && !v.open);
}

#[test]
fn off_pulse_shorter_than_the_delay_difference_is_swallowed() {
    let (tau_on, tau_off) = (0.005, 0.010);
    let mut v = Valve::settled(true);
    v.command(2.0, false, tau_on, tau_off);
    v.command(2.003, true, tau_on, tau_off); // 3 ms < tau_off - tau_on = 5 ms
    for k in 0..400 {
        v.advance(2.0 + k as f64 * 1e-4);
        assert!(
            v.open,
            "swallowed pulse must never close the valve (t = {})",
            2.0 + k as f64 * 1e-4
        );
    }
    assert!(v.pending().is_empty());
    // A longer off pulse (7 ms) closes at 2.1 + tau_off and opens again at 2.107 + tau_on.
    v.command(2.1, false, tau_on, tau_off);
    v.command(2.107, true, tau_on, tau_off);
    v.advance(2.1 + tau_off);
    assert!(!v.open);
    v.advance(2.107 + tau_on - 1e-9);
    assert!(!v.open);
    v.advance(2.107 + tau_on);
    assert!(v.open);
}
