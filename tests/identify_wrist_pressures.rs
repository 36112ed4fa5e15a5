//! Wrist records with measured pressures (issue 4): how visible the generator's
//! pressure-dependent friction is in a record, and what equation error sees of it.

mod common;

use common::rig_generator::{generate_csv, simulate_truth, true_baseline, truth, Case, TrueEffect};
use vibratory_wrist::identify::wrist::equation_error::{piston_forces, AxisSignals, Settings};

fn record(case: &Case) -> vibratory_wrist::io::data::Record {
    let text = generate_csv(case);
    vibratory_wrist::io::data::parse(text.as_bytes(), std::path::Path::new("case.csv")).unwrap()
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), e| (s + e * e, n + 1));
    (s / n.max(1) as f64).sqrt()
}

/// Not a check: prints the size of the generator's pressure-dependent friction against
/// the Coulomb level, its variation over the record, and how far the truth moves when the
/// pressure-dependent part is replaced by its record mean.
#[test]
#[ignore = "a diagnostic, not a check"]
fn pressure_friction_visibility() {
    let case = Case::new(Some(TrueEffect::NonlinearPressureFriction), 2, true, 208);
    let with = simulate_truth(&case, true_baseline(), false);
    let patm = true_baseline().atmospheric_pressure;
    let mut folded = true_baseline();
    for (i, name) in ["x", "y"].iter().enumerate() {
        let (mut c, mut s) = (Vec::new(), Vec::new());
        for k in 0..with.times.len() {
            let (mut cc, mut ss) = (0.0, 0.0);
            for p in [with.p1[i][k], with.p2[i][k]] {
                let g = (p - patm).max(0.0);
                cc += truth::FRICTION_COULOMB_GROWTH * g.powf(0.8);
                ss += truth::FRICTION_STICTION_GROWTH * g;
            }
            c.push(cc);
            s.push(ss);
        }
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let sd = |v: &[f64]| {
            let m = mean(v);
            rms(v.iter().map(|x| x - m))
        };
        let a = if i == 0 { &mut folded.x } else { &mut folded.y };
        eprintln!(
            "{name}: Coulomb {:.3} N, stiction {:.3} N; pressure part of Coulomb mean {:.3} N sd {:.3} N, of stiction mean {:.3} N sd {:.3} N",
            a.coulomb_friction, a.stiction_friction, mean(&c), sd(&c), mean(&s), sd(&s)
        );
        a.coulomb_friction += mean(&c);
        a.stiction_friction += mean(&s);
    }
    let none = Case {
        effect: None,
        ..case.clone()
    };
    let without = simulate_truth(&none, folded, false);
    for i in 0..2 {
        eprintln!(
            "axis {i}: truth vs truth with the pressure part at its mean: position RMS {:.2} um, p1 {:.0} Pa, p2 {:.0} Pa",
            1e6 * rms(with.position[i].iter().zip(&without.position[i]).map(|(a, b)| a - b)),
            rms(with.p1[i].iter().zip(&without.p1[i]).map(|(a, b)| a - b)),
            rms(with.p2[i].iter().zip(&without.p2[i]).map(|(a, b)| a - b)),
        );
    }
    let r = record(&case);
    for i in 0..2 {
        let s = AxisSignals::from_record(&r, i).unwrap();
        let a = piston_forces(
            &s.data(&r.times),
            &vibratory_wrist::model::WristParams::default(),
            i,
            &Settings::default(),
        )
        .unwrap();
        for t in &a.terms {
            eprintln!(
                "axis {i} {:32} {:+.4e} +- {:.2e} (t {:.1})",
                t.name,
                t.coefficient,
                t.standard_error,
                t.t()
            );
        }
        eprintln!(
            "axis {i} rms {:.3} -> {:.3} N over {} samples",
            a.fit.rms_before, a.fit.rms_after, a.fit.samples
        );
    }
}
