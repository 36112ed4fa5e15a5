//! The paper's conclusions, on the model with the paper's parameters and the paper's RK4:
//! vibration at the carrier frequency; Fig. 6 trends with carrier frequency, orifice area and
//! mass; a 2-D search region with 14/16 Hz (Fig. 7); and the integration's soundness.

use vibratory_wrist::model::params::{FrictionRow, ATMOSPHERIC_PRESSURE, SUPPLY_PRESSURE};
use vibratory_wrist::model::{Inputs, WristParams};
use vibratory_wrist::simulation::{simulate, Configuration, Trajectory};
use vibratory_wrist::solver::SolverSettings;
use vibratory_wrist::studies::fig6::{self, Point};
use vibratory_wrist::studies::{fig7, signal};

/// The paper's solver, pinned: RK4 at 0.2 ms.
fn paper() -> Configuration {
    Configuration {
        params: WristParams::default(),
        solver: SolverSettings {
            step_size: 0.2e-3,
            ..SolverSettings::paper()
        },
    }
}

fn grid() -> Vec<Point> {
    fig6::sweep(&paper(), &fig6::FREQUENCIES, || {}).expect("stays in the model's domain")
}

fn magnitude(points: &[Point], row: FrictionRow, area: f64, f: f64) -> f64 {
    let mass = WristParams::default().x.with_friction_row(row).mass;
    points
        .iter()
        .find(|p| p.mass == mass && p.orifice_area == area && p.carrier_frequency == f)
        .expect("grid point")
        .magnitude
}

/// Below 1 um peak-to-peak the piston is stuck: the magnitude has nothing left to fall.
const STUCK: f64 = 1e-6;

#[test]
fn fig6_magnitude_falls_as_the_carrier_frequency_rises() {
    let points = grid();
    for row in fig6::MASSES {
        for area in fig6::ORIFICE_AREAS {
            let m: Vec<f64> = fig6::FREQUENCIES
                .iter()
                .map(|&f| magnitude(&points, row, area, f))
                .collect();
            for w in m.windows(2) {
                assert!(w[1] < w[0] || w[0] < STUCK, "{row:?}, Ae {area:e}: {m:?}");
            }
            assert!(
                m[0] > 1e-3,
                "{row:?}, Ae {area:e}: at 6 Hz the wrist vibrates by millimetres: {m:?}"
            );
        }
    }
}

#[test]
fn fig6_magnitude_rises_with_the_orifice_area() {
    let points = grid();
    for row in fig6::MASSES {
        for f in fig6::FREQUENCIES {
            let m: Vec<f64> = fig6::ORIFICE_AREAS
                .iter()
                .map(|&a| magnitude(&points, row, a, f))
                .collect();
            for w in m.windows(2) {
                assert!(w[1] > w[0] || w[1] < STUCK, "{row:?} at {f} Hz: {m:?}");
            }
        }
    }
}

#[test]
fn fig6_magnitude_falls_with_the_mass_at_10_hz_and_above() {
    let points = grid();
    for area in fig6::ORIFICE_AREAS {
        for f in fig6::FREQUENCIES.iter().filter(|&&f| f >= 10.0) {
            let light = magnitude(&points, FrictionRow::X2150g, area, *f);
            let heavy = magnitude(&points, FrictionRow::X3150g, area, *f);
            assert!(
                heavy < light || light < STUCK,
                "Ae {area:e} at {f} Hz: 3.15 kg {heavy} vs 2.15 kg {light}"
            );
        }
    }
}

#[test]
fn the_wrist_vibrates_at_the_carrier_frequency() {
    let s = fig7::summarize(&fig7::run(&paper()).expect("stays in the model's domain"));
    assert!(
        (s.dominant_frequency[0] - 14.0).abs() <= 0.5,
        "x: {} Hz",
        s.dominant_frequency[0]
    );
    assert!(
        (s.dominant_frequency[1] - 16.0).abs() <= 0.5,
        "y: {} Hz",
        s.dominant_frequency[1]
    );
    // Other carriers on the x axis of Fig. 6 too.
    for f in [6.0, 9.0, 12.0] {
        let mut c = paper();
        c.params.x.carrier_frequency = f;
        let s = fig7::summarize(&fig7::run(&c).expect("stays in the model's domain"));
        assert!(
            (s.dominant_frequency[0] - f).abs() <= 0.5,
            "carrier {f} Hz: line at {} Hz",
            s.dominant_frequency[0]
        );
    }
}

/// Conclusion (2): with 14/16 Hz the x-y path covers a 2-D region. Over the settled 1.5 s of
/// the 2 s run the path visits 58 % of the 40 x 40 cells of its bounding box (see README);
/// with equal carriers (14/14 Hz) it stays on a curve and visits far fewer.
#[test]
fn fig7_trajectory_covers_an_area_with_different_carriers() {
    let different =
        fig7::summarize(&fig7::run(&paper()).expect("stays in the model's domain")).coverage;
    let mut c = paper();
    c.params.y.carrier_frequency = 14.0;
    let equal = fig7::summarize(&fig7::run(&c).expect("stays in the model's domain")).coverage;
    assert!(
        different >= 0.45,
        "14/16 Hz covers only {different} of its bounding box"
    );
    assert!(
        equal < 0.5 * different,
        "14/14 Hz covers {equal}, 14/16 Hz {different}"
    );
}

fn max_position_difference(a: &Trajectory, b: &Trajectory) -> f64 {
    a.outputs
        .iter()
        .zip(&b.outputs)
        .flat_map(|(p, q)| (0..2).map(move |i| (p.axes[i].position - q.axes[i].position).abs()))
        .fold(0.0, f64::max)
}

/// Halving the RK4 step moves every switch by up to half a step, so differences are O(h),
/// not O(h^4). Measured on the 2 s Fig. 7 run (README): 0.2 -> 0.1 ms changes x by 33 um,
/// 0.1 -> 0.05 ms by 20 um. Bound: 50 um (under 4 % of x's 1.34 mm peak-to-peak), and the
/// change shrinks with the step.
#[test]
fn halving_the_rk4_step_changes_fig7_by_less_than_50_um() {
    let run = |h| {
        simulate(
            WristParams::default(),
            SolverSettings {
                step_size: h,
                ..SolverSettings::paper()
            },
            &Inputs::default(),
            2.0,
            1e-3,
        )
        .expect("stays in the model's domain")
    };
    let (coarse, paper, fine) = (run(0.2e-3), run(0.1e-3), run(0.05e-3));
    let first = max_position_difference(&coarse, &paper);
    let second = max_position_difference(&paper, &fine);
    assert!(first < 50e-6, "0.2 -> 0.1 ms: max |dx| = {first} m");
    assert!(
        second < first,
        "0.1 -> 0.05 ms: {second} m is not below {first} m"
    );
}

fn assert_physical(trajectory: &Trajectory, params: &WristParams, case: &str) {
    for (t, o) in trajectory.times.iter().zip(&trajectory.outputs) {
        for (i, a) in o.axes.iter().enumerate() {
            let half_stroke = 0.5 * params.axis(i).stroke;
            for v in [a.position, a.velocity, a.p1, a.p2, a.control] {
                assert!(v.is_finite(), "{case}: non-finite output at t = {t}");
            }
            assert!(
                a.position.abs() <= half_stroke,
                "{case}: x = {} at t = {t}",
                a.position
            );
            for p in [a.p1, a.p2] {
                assert!(
                    p > 0.5 * ATMOSPHERIC_PRESSURE && p < 1.05 * SUPPLY_PRESSURE,
                    "{case}: P = {p} at t = {t}"
                );
            }
        }
    }
}

#[test]
fn states_stay_finite_and_physical_across_the_studies() {
    let c = paper();
    assert_physical(
        &fig7::run(&c).expect("stays in the model's domain"),
        &c.params,
        "Fig. 7",
    );
    // 4 Hz with the largest orifice drives the piston into its end stops.
    for (f, area) in [
        (4.0, fig6::ORIFICE_AREAS[2]),
        (6.0, fig6::ORIFICE_AREAS[0]),
        (16.0, fig6::ORIFICE_AREAS[1]),
    ] {
        let c = fig6::configuration(&paper(), FrictionRow::X2150g, area, f);
        let t = simulate(c.params, c.solver, &Inputs::default(), 2.0, 0.2e-3)
            .expect("stays in the model's domain");
        assert_physical(&t, &c.params, &format!("{f} Hz, Ae {area:e}"));
        if f == 4.0 {
            let reach = t
                .signal(0, |o| o.position)
                .iter()
                .fold(0.0f64, |m, x| m.max(x.abs()));
            assert_eq!(reach, 0.5 * c.params.x.stroke, "4 Hz reaches the end stops");
        }
    }
}

#[test]
fn peak_to_peak_of_a_known_signal() {
    let times: Vec<f64> = (0..10_000).map(|k| k as f64 * 1e-4).collect();
    let values: Vec<f64> = times
        .iter()
        .map(|t| 2e-3 * (2.0 * std::f64::consts::PI * 10.0 * t).sin() + 1e-3 * t)
        .collect();
    let pp = signal::peak_to_peak_per_period(&times, &values, 0.0, 0.1);
    // Max at T/4, min at 3T/4 of each period: the drift takes 1e-3 m/s * T/2 off 4 mm.
    assert!((pp - (4e-3 - 1e-3 * 0.05)).abs() < 1e-6, "{pp}");
    assert!((signal::dominant_frequency(&values, 1e-4, 1.0, 50.0, 0.05) - 10.0).abs() < 0.06);
}
