//! The state estimator of position-only records: the chamber pressures the extended Kalman
//! filter (`kalman.rs`, `shooting/observer.rs`) estimates from the position alone, against
//! the pressures the independent generator recorded beside it and then hidden.

use crate::common;

use build_tools::rig_generator::write_case;
use build_tools::survey::draw;
use vibratory_wrist::identify::wrist::shooting::{observed_pressures, Observer, Settings};
use vibratory_wrist::io::data::Record;

/// A null survey record (the paper's wrist as the generator has it, friction drifting by
/// 3 %) with its pressures, loaded with the rig's declared settings.
fn null_record(index: usize) -> (Record, vibratory_wrist::simulation::Configuration) {
    let mut case = draw(17, index);
    (case.effect, case.second, case.pressures) = (None, None, true);
    case.orifice_scale = 1.0;
    let dir = common::scratch("wrist-observer", &case.name);
    let (csv, toml) = write_case(&case, &dir).unwrap();
    let record = vibratory_wrist::io::data::load(&csv).unwrap();
    let rig = vibratory_wrist::io::rig::load(&toml).unwrap();
    (record, rig)
}

/// Root-mean-square error of `estimate` against `truth` after the first `skip` samples
/// (the observers' start from the rig's assumed initial pressures), NaN samples left out.
fn rms(estimate: &[f64], truth: &[f64], skip: usize) -> f64 {
    let e: Vec<f64> = estimate
        .iter()
        .zip(truth)
        .skip(skip)
        .filter(|(e, _)| e.is_finite())
        .map(|(e, t)| (e - t).powi(2))
        .collect();
    (e.iter().sum::<f64>() / e.len() as f64).sqrt()
}

#[test]
fn the_kalman_filter_estimates_hidden_pressures_within_its_covariance_and_better_than_the_reconstruction(
) {
    let skip = 100;
    for index in [0, 28] {
        let (full, rig) = null_record(index);
        let mut position_only = full.clone();
        position_only
            .measured
            .retain(|(c, _)| c.ends_with(".position"));
        let estimate = |observer| {
            let s = Settings {
                observer,
                ..Settings::default()
            };
            observed_pressures(&position_only, &rig.params, Default::default(), &s).unwrap()
        };
        let (motion, kalman) = (estimate(Observer::Motion), estimate(Observer::Kalman));
        assert!(!kalman.is_empty() && kalman.len() == motion.len());
        for (m, k) in motion.iter().zip(&kalman) {
            assert_eq!(m.axis, k.axis);
            assert!(m.sigma.is_empty(), "the reconstruction has no covariance");
            let prefix = ["x", "y"][k.axis];
            for (chamber, truth) in [(0, "p1"), (1, "p2")] {
                let truth = full.column(&format!("{prefix}.{truth}")).unwrap();
                let pick = |o: &vibratory_wrist::identify::wrist::shooting::ObservedPressures| {
                    if chamber == 0 {
                        o.p1.clone()
                    } else {
                        o.p2.clone()
                    }
                };
                let (em, ek) = (rms(&pick(m), truth, skip), rms(&pick(k), truth, skip));
                // Measured: 762 -> 578 Pa (record 0), 772 -> 559 and 939 -> 599 Pa (28).
                assert!(
                    ek < 0.9 * em,
                    "record {index} axis {prefix} chamber {chamber}: filter {ek:.0} Pa, \
                     reconstruction {em:.0} Pa"
                );
                // Consistent: the truth within two standard deviations at nine samples in
                // ten at least (a Gaussian error: 95 %).
                let (inside, counted) = k
                    .sigma
                    .iter()
                    .zip(pick(k))
                    .zip(truth)
                    .skip(skip)
                    .filter(|((s, e), _)| e.is_finite() && s[chamber].is_finite())
                    .fold((0, 0), |(i, n), ((s, e), t)| {
                        (i + usize::from((e - t).abs() < 2.0 * s[chamber]), n + 1)
                    });
                let share = inside as f64 / counted as f64;
                assert!(
                    share >= 0.9,
                    "record {index} axis {prefix} chamber {chamber}: {share:.2} within 2 sigma"
                );
            }
        }
    }
}

#[test]
fn identify_plots_the_estimated_pressures_of_a_position_only_axis() {
    let mut case = draw(17, 0);
    (case.effect, case.second, case.pressures) = (None, None, false);
    case.duration = 2.4 - 1e-3;
    case.name = "observer-plots".into();
    let (report, _, dir) = crate::identify_wrist_data::identify(&case);
    assert!(report["effect"].is_null(), "{}", report["confidence"]);
    let plots = dir.join("plots");
    let png = std::fs::read(plots.join("x.pressures_estimated.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert!(png.len() > 10_000, "{} bytes: an empty frame?", png.len());
    assert!(
        !plots.join("y.pressures_estimated.png").exists(),
        "one axis measured"
    );
}
