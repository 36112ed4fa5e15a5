//! Equation-error identification (`src/identify/wrist/`) on the synthetic rig data of
//! `build-tools/src/rig_generator/`.

use build_tools::rig_generator::{
    generate_csv, leak_flow, simulate_truth, standard_cases, true_baseline, truth, Case, TrueEffect,
};
use rayon::prelude::*;
use vibratory_wrist::identify::wrist::candidates::{Candidate, Scale, LIBRARY};
use vibratory_wrist::identify::wrist::equation_error::{
    chamber_flows, piston_forces, Analysis, AxisSignals, Settings,
};
use vibratory_wrist::identify::wrist::shooting::{
    prediction_error, PredictionError, Settings as ShootingSettings,
};
use vibratory_wrist::io::data::{self, Record};
use vibratory_wrist::model::orifice::OrificeLaw;
use vibratory_wrist::model::WristParams;
use vibratory_wrist::solver::SolverSettings;

fn record(case: &Case) -> Record {
    data::parse(
        generate_csv(case).as_bytes(),
        std::path::Path::new(&case.name),
    )
    .expect("parses")
}

fn analyse(record: &Record, axis: usize) -> (Analysis, Analysis) {
    let signals = AxisSignals::from_record(record, axis).expect("position and pressures");
    let data = signals.data(&record.times);
    let params = WristParams::default();
    let s = Settings::default();
    (
        chamber_flows(&data, &params, axis, &s).expect("chamber regression"),
        piston_forces(&data, &params, axis, &s).expect("force regression"),
    )
}

fn show(a: &Analysis) -> String {
    a.terms
        .iter()
        .map(|t| format!("{} = {:.3e} (t {:.1})", t.name, t.coefficient, t.t()))
        .collect::<Vec<_>>()
        .join(", ")
}

fn case(effect: Option<TrueEffect>) -> Case {
    standard_cases()
        .into_iter()
        .find(|c| c.effect == effect && c.pressures)
        .expect("a case with pressures")
}

/// The least-squares projection of a true leak flow `flow(P_a, P_b)` onto the laminar
/// candidate's regressor `P_a - P_b` over the noise-free record: the laminar conductance
/// that best stands for the true leak path (ISO 6358).
fn equivalent_conductance(pairs: &[(f64, f64)], flow: impl Fn(f64, f64) -> f64) -> f64 {
    let num: f64 = pairs.iter().map(|&(a, b)| flow(a, b) * (a - b)).sum();
    let den: f64 = pairs.iter().map(|&(a, b)| (a - b) * (a - b)).sum();
    num / den
}

#[test]
fn internal_leak_through_a_short_passage_is_found_with_its_equivalent_conductance() {
    let case = case(Some(TrueEffect::OrificeInternalLeak));
    let (flows, _) = analyse(&record(&case), 0);
    eprintln!("{}", show(&flows));
    let term = flows.term("internal_leakage").unwrap();
    let truth = simulate_truth(&case, true_baseline(), true);
    let gas = WristParams::default().gas;
    let orifice = OrificeLaw::new(&gas);
    let pairs: Vec<(f64, f64)> = truth.p1[0]
        .iter()
        .copied()
        .zip(truth.p2[0].iter().copied())
        .collect();
    let expected = equivalent_conductance(&pairs, |a, b| {
        leak_flow(
            &orifice,
            gas.supply_temperature,
            truth::INTERNAL_LEAK_AREA,
            a,
            b,
        )
    });
    eprintln!("internal: {} vs equivalent {expected}", term.coefficient);
    assert!(term.t() > 10.0, "significant");
    assert!((term.coefficient / expected - 1.0).abs() < 0.15);
    // The other effects' terms stay small next to it.
    assert!(flows.term("external_leakage").unwrap().t().abs() < term.t() / 5.0);
}

#[test]
fn external_leak_through_a_short_passage_is_found_with_its_equivalent_conductance() {
    let case = case(Some(TrueEffect::OrificeExternalLeak));
    let (flows, _) = analyse(&record(&case), 0);
    eprintln!("{}", show(&flows));
    let term = flows.term("external_leakage").unwrap();
    let truth = simulate_truth(&case, true_baseline(), true);
    let params = WristParams::default();
    let orifice = OrificeLaw::new(&params.gas);
    let patm = params.atmospheric_pressure;
    let pairs: Vec<(f64, f64)> = truth.p1[0]
        .iter()
        .chain(&truth.p2[0])
        .map(|&p| (p, patm))
        .collect();
    let expected = equivalent_conductance(&pairs, |a, b| {
        leak_flow(
            &orifice,
            params.gas.supply_temperature,
            truth::EXTERNAL_LEAK_AREA,
            a,
            b,
        )
    });
    eprintln!("external: {} vs equivalent {expected}", term.coefficient);
    assert!(term.t() > 10.0, "significant");
    assert!((term.coefficient / expected - 1.0).abs() < 0.15);
    assert!(flows.term("internal_leakage").unwrap().t().abs() < term.t() / 5.0);
}

#[test]
fn undeclared_tilt_and_spring_are_found_as_a_constant_load() {
    let case = case(Some(TrueEffect::TiltAndSpring));
    let (_, forces) = analyse(&record(&case), 0);
    eprintln!("{}", show(&forces));
    let term = forces.term("constant_load").unwrap();
    let truth = simulate_truth(&case, true_baseline(), true);
    let mean_x = truth.position[0].iter().sum::<f64>() / truth.position[0].len() as f64;
    let mass = WristParams::default().x.mass;
    let expected = -mass * 9.80665 * truth::TILT.sin() - truth::HOSE_SPRING * mean_x;
    eprintln!("load: {} N vs {expected} N", term.coefficient);
    assert!(term.t().abs() > 10.0);
    assert!((term.coefficient / expected - 1.0).abs() < 0.05);
}

#[test]
fn a_record_without_effect_shows_no_significant_leak_or_load() {
    let case = case(None);
    let (flows, forces) = analyse(&record(&case), 0);
    eprintln!("{}\n{}", show(&flows), show(&forces));
    for (analysis, name) in [
        (&flows, "internal_leakage"),
        (&flows, "external_leakage"),
        (&forces, "constant_load"),
    ] {
        let t = analysis.term(name).unwrap().t();
        assert!(t.abs() < 5.0, "{name}: t = {t}");
    }
}

/// Sets one candidate effect on both axes.
fn with_candidate(mut p: WristParams, effect: &str, value: f64) -> WristParams {
    for a in [&mut p.x, &mut p.y] {
        match effect {
            "internal_leakage" => a.internal_leakage = value,
            "external_leakage" => a.external_leakage = value,
            "heat_transfer" => a.wall_heat_conductance = value,
            "tube_dynamics" => {
                a.tube_volume = value;
                a.tube_time_constant = truth::LINE_TIME_CONSTANT;
            }
            "valve_dynamics" => a.valve_time_constant = value,
            "sensor_lag" => a.sensor_time_constant = value,
            "constant_load" => a.constant_load = value,
            "pressure_dependent_friction" => a.friction_pressure_coefficient = value,
            _ => {}
        }
    }
    if effect == "supply_dynamics" {
        p.supply_volume = truth::SUPPLY_VOLUME;
        p.supply_orifice_area = value;
    }
    p
}

/// Candidate settings of the physical size of the generator's truths (the candidates'
/// equations differ from the truths', so these are stand-ins, not the truths' values).
const CANDIDATES: [(&str, f64); 9] = [
    ("internal_leakage", 4e-11),
    ("external_leakage", 1e-11),
    ("heat_transfer", 0.2),
    ("tube_dynamics", truth::LINE_VOLUME),
    ("valve_dynamics", 2e-3),
    ("sensor_lag", 5e-3),
    ("constant_load", -5.0),
    ("pressure_dependent_friction", 3e-6),
    ("supply_dynamics", 1e-7),
];

/// Multiple-shooting error of `params` relative to the baseline's, averaged over x.position
/// and x.p1.
fn relative_score(record: &Record, params: &WristParams, base: &PredictionError) -> f64 {
    let e = prediction_error(
        record,
        params,
        SolverSettings::default(),
        &ShootingSettings::default(),
    )
    .expect("scored");
    let ratio = |c: &str| e.of(c).unwrap() / base.of(c).unwrap();
    0.5 * (ratio("x.position") + ratio("x.p1"))
}

#[test]
fn multiple_shooting_scores_the_right_candidate_best_and_none_on_the_null_record() {
    // Scored with the true baseline parameters: calibrating them is the pipeline's first
    // step and not what this test is about.
    let base_params = true_baseline();
    let mut lines = String::new();
    for effect in [
        Some(TrueEffect::OrificeInternalLeak),
        Some(TrueEffect::OrificeExternalLeak),
        Some(TrueEffect::WallHeatTransfer),
        Some(TrueEffect::RampedValve),
        Some(TrueEffect::SecondOrderSensor),
        Some(TrueEffect::TiltAndSpring),
        Some(TrueEffect::SegmentedLine),
        Some(TrueEffect::RegulatorSupply),
        Some(TrueEffect::NonlinearPressureFriction),
        None,
    ] {
        let case = case(effect);
        let record = record(&case);
        let base = prediction_error(
            &record,
            &base_params,
            SolverSettings::default(),
            &ShootingSettings::default(),
        )
        .expect("scored");
        let scores: Vec<(&str, f64)> = CANDIDATES
            .iter()
            .map(|&(name, value)| {
                (
                    name,
                    relative_score(&record, &with_candidate(base_params, name, value), &base),
                )
            })
            .collect();
        let (best, best_score) = scores
            .iter()
            .copied()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        lines.push_str(&format!(
            "{:<42} best {best} {best_score:.2}: {scores:.2?}\n",
            case.name
        ));
        match effect {
            Some(e) => {
                assert_eq!(best, e.candidate(), "{}: {scores:?}", case.name);
                assert!(best_score < 0.7, "{}: {best_score}", case.name);
            }
            None => assert!(best_score > 0.9, "null: {best} scores {best_score}"),
        }
    }
    eprintln!("{lines}");
}

#[test]
fn local_quadratic_smoothing_is_exact_on_a_parabola_with_uneven_samples() {
    use vibratory_wrist::identify::wrist::smoothing::local_quadratic;
    let times: Vec<f64> = (0..40)
        .map(|k| 0.003 * k as f64 + 1e-4 * ((k * 7) % 5) as f64)
        .collect();
    let values: Vec<f64> = times.iter().map(|t| 2.0 - 3.0 * t + 50.0 * t * t).collect();
    for (k, local) in local_quadratic(&times, &values, 2).iter().enumerate() {
        let t = times[k];
        assert!((local.value - values[k]).abs() < 1e-9);
        assert!((local.rate - (-3.0 + 100.0 * t)).abs() < 1e-7);
        assert!((local.curvature - 100.0).abs() < 1e-5);
    }
}

#[test]
fn valve_states_reconstructed_from_the_position_match_the_simulated_valves() {
    use vibratory_wrist::identify::wrist::valves::reconstruct;
    use vibratory_wrist::simulation::simulate;
    // The model's own run, sampled at 3 ms: the reconstruction from position and reference
    // alone (eqs. 1-3 and the delays) must give the spool states the model had.
    let case = Case::new(None, 1, false, 1);
    let (times, inputs) = build_tools::rig_generator::sampled_inputs(&case);
    let table = vibratory_wrist::simulation::InputTable::new(times.clone(), inputs.clone());
    let params = WristParams::default();
    let run = simulate(
        params,
        SolverSettings::default(),
        &table,
        case.duration,
        case.interval,
    )
    .expect("stays in the model's domain");
    let position = run.signal(0, |o| o.position);
    let reference: Vec<f64> = inputs.iter().map(|i| i.axes[0].reference).collect();
    let track = reconstruct(&times, &reference, &position, &params.x, 2e-4);
    let simulated: Vec<[bool; 2]> = run
        .outputs
        .iter()
        .map(|o| [o.axes[0].valve1 > 0.5, o.axes[0].valve2 > 0.5])
        .collect();
    let agree = track
        .open
        .iter()
        .zip(&simulated)
        .filter(|(a, b)| a == b)
        .count();
    let fraction = agree as f64 / times.len() as f64;
    eprintln!(
        "valve states agree on {:.1} % of the samples",
        100.0 * fraction
    );
    assert!(fraction > 0.97, "{fraction}");
    assert!(
        track.transitions[0].len() > 100,
        "the valves switch all the time"
    );
}

#[test]
fn fitted_candidates_name_every_true_effect_and_none_on_the_null_record() {
    let mut lines = String::new();
    for case in standard_cases().into_iter().filter(|c| c.pressures) {
        let record = record(&case);
        let (_, fitted) =
            fit_all(&record, &true_baseline(), &ShootingSettings::default()).expect("scored");
        let best = &fitted[0];
        lines.push_str(&format!(
            "{:<42} {} = {:.3e}: {:.2} (next {} {:.2})\n",
            case.name, best.effect, best.value, best.score, fitted[1].effect, fitted[1].score
        ));
        match case.effect {
            Some(effect) => {
                assert_eq!(best.effect, effect.candidate(), "{}", case.name);
                assert!(best.score < 0.75, "{}: {}", case.name, best.score);
            }
            None => assert!(best.score > 0.9, "null: {} {}", best.effect, best.score),
        }
        // Where the truth has a lumped equivalent, the fitted value is close to it: a
        // second-order sensor's delay 2 zeta / omega. (Not the line's volume: this fit is
        // one-dimensional, with the line's time constant at the model's 1 ms, not the
        // generator's 2.5 ms, and a lumped line of another time constant matches a
        // 4-segment one at another volume: 0.17 against 0.4 cm^3.)
        if case.effect == Some(TrueEffect::SecondOrderSensor) {
            let delay = 2.0 * truth::SENSOR_DAMPING / truth::SENSOR_OMEGA;
            assert!(
                (best.value / delay - 1.0).abs() < 0.25,
                "{} vs {delay}",
                best.value
            )
        }
    }
    eprintln!("{lines}");
}

// ---- the one-dimensional grid fit of every candidate (a test instrument) --------------

/// The search coordinate of a parameter value on `scale`.
fn coordinate(scale: Scale, value: f64) -> f64 {
    match scale {
        Scale::Linear => value,
        Scale::Logarithmic => value.ln(),
    }
}

/// The parameter value of a search coordinate on `scale`.
fn value_at(scale: Scale, u: f64) -> f64 {
    match scale {
        Scale::Linear => u,
        Scale::Logarithmic => u.exp(),
    }
}

/// A fitted candidate.
#[derive(Debug, Clone, PartialEq)]
struct Fitted {
    pub effect: &'static str,
    pub parameter: &'static str,
    pub value: f64,
    /// Prediction error relative to the baseline's (mean over measured columns).
    pub score: f64,
    pub error: PredictionError,
}

/// Mean over columns of `e / base`.
fn relative(e: &PredictionError, base: &PredictionError) -> f64 {
    let ratios: Vec<f64> = base
        .rms
        .iter()
        .filter_map(|(c, b)| e.of(c).map(|v| v / b.max(f64::MIN_POSITIVE)))
        .collect();
    ratios.iter().sum::<f64>() / ratios.len().max(1) as f64
}

/// Fits every candidate of `LIBRARY` on `record` on top of `params`, best first. `None`
/// when the record cannot be scored (no axis with position and pressures).
fn fit_all(
    record: &Record,
    params: &WristParams,
    settings: &ShootingSettings,
) -> Option<(PredictionError, Vec<Fitted>)> {
    let solver = SolverSettings::default();
    let base = prediction_error(record, params, solver, settings)?;
    let mut fitted: Vec<Fitted> = LIBRARY
        .par_iter()
        .map(|candidate| fit_one(record, params, settings, candidate, &base))
        .collect();
    fitted.sort_by(|a, b| a.score.total_cmp(&b.score));
    Some((base, fitted))
}

/// Grid then golden section on one candidate.
fn fit_one(
    record: &Record,
    params: &WristParams,
    settings: &ShootingSettings,
    candidate: &Candidate,
    base: &PredictionError,
) -> Fitted {
    let solver = SolverSettings::default();
    let (lo, hi) = candidate.range;
    let scale = candidate.scale;
    let to = |v: f64| coordinate(scale, v);
    let from = |u: f64| value_at(scale, u);
    let evaluate = |u: f64| {
        let value = from(u);
        let e = prediction_error(record, &candidate.apply(params, value), solver, settings)
            .expect("scored once, scored always");
        (relative(&e, base), e)
    };
    let (a, b) = (to(lo), to(hi));
    let points = 7;
    let grid: Vec<f64> = (0..points)
        .map(|k| a + (b - a) * k as f64 / (points - 1) as f64)
        .collect();
    let scores: Vec<(f64, PredictionError)> = grid.iter().map(|&u| evaluate(u)).collect();
    let best = (0..points)
        .min_by(|&i, &j| scores[i].0.total_cmp(&scores[j].0))
        .expect("a grid");
    let (mut left, mut right) = (
        grid[best.saturating_sub(1)],
        grid[(best + 1).min(points - 1)],
    );
    let mut best_u = grid[best];
    let (mut best_score, mut best_error) = scores[best].clone();
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = right - ratio * (right - left);
    let mut x2 = left + ratio * (right - left);
    let (mut f1, mut f2) = (evaluate(x1), evaluate(x2));
    for _ in 0..6 {
        if f1.0 < f2.0 {
            right = x2;
            (x2, f2) = (x1, f1);
            x1 = right - ratio * (right - left);
            f1 = evaluate(x1);
        } else {
            left = x1;
            (x1, f1) = (x2, f2);
            x2 = left + ratio * (right - left);
            f2 = evaluate(x2);
        }
    }
    for (u, f) in [(x1, f1), (x2, f2)] {
        if f.0 < best_score {
            (best_u, best_score, best_error) = (u, f.0, f.1);
        }
    }
    Fitted {
        effect: candidate.effect,
        parameter: candidate.parameter,
        value: from(best_u),
        score: best_score,
        error: best_error,
    }
}

/// A trial parameter set the adaptive solver could only follow in steps of a fraction of a
/// microsecond (a spool lag of 0.1 us, a thousandth of the candidate's floor: the paper's
/// wrist then takes 1.8e7 evaluations per simulated second, against 2.2e4 at the floor and
/// 2.1e3 without the lag) is one the multiple shooting does not simulate: the prediction is
/// refused, not run for minutes. The same record with the spool lag at the floor of the
/// candidate's range (0.1 ms) is predicted.
#[test]
fn a_trial_that_would_make_the_solver_crawl_is_not_predicted() {
    let r = record(&case(None));
    let predict = |tau: f64| {
        let mut p = true_baseline();
        p.x.valve_time_constant = tau;
        prediction_error(
            &r,
            &p,
            SolverSettings::default(),
            &ShootingSettings::default(),
        )
    };
    assert!(
        predict(1e-4).is_some(),
        "the candidate's floor is predicted"
    );
    assert!(predict(1e-7).is_none(), "a 0.1 us lag is refused");
}
