//! The search for a chamferless hole (issue 7): time-to-find, probability, coverage, against
//! geometric facts, the paper's conclusion (2) and independent brute-force counts.

use clap::Parser;
use vibratory_wrist::cli::{run, Cli, CliError};
use vibratory_wrist::search::geometry::first_hit_brute_force;
use vibratory_wrist::search::{
    self, coverage_map, offsets, peak_to_peak, search_path, summarise, times_to_find, SampledPath,
    SurfaceFriction,
};
use vibratory_wrist::simulation::Configuration;
use vibratory_wrist::solver::SolverSettings;

const FREE: SurfaceFriction = SurfaceFriction {
    insertion_force: 0.0,
    coefficient: 0.0,
};

/// The paper's configuration with its solver, RK4 at 0.2 ms, pinned: the thresholds of
/// these tests were set on its paths. (With the event solver, the default since issue 5,
/// the path agrees with RK4 at 10 us, and the probabilities of the 0.3 mm and 0.5 mm
/// discs differ by less than their Monte-Carlo intervals: 0.444 against 0.438 for the
/// 14/16 Hz path, where RK4 at 0.2 ms gives 0.652 and 0.620.)
fn paper() -> Configuration {
    Configuration {
        solver: SolverSettings::paper(),
        ..Configuration::default()
    }
}

fn configuration(fx: f64, fy: f64) -> Configuration {
    let mut c = paper();
    c.params.x.carrier_frequency = fx;
    c.params.y.carrier_frequency = fy;
    c
}

/// The steady search path: 1 s of vibration in the air, then `duration` of search.
fn steady_path(fx: f64, fy: f64, duration: f64) -> SampledPath {
    search_path(&configuration(fx, fy), &FREE, 1.0, duration)
}

/// A scratch directory, removed when dropped.
fn temp_dir(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("wrist-search-{name}-"))
        .tempdir()
        .expect("a scratch directory")
}

/// Why a `wrist` command line failed: clap refused its arguments, or the command failed;
/// its text is the message the user reads.
#[derive(Debug, thiserror::Error)]
enum WristError {
    #[error(transparent)]
    Arguments(#[from] clap::Error),
    #[error(transparent)]
    Command(#[from] CliError),
}

fn wrist(args: &[&str]) -> Result<(), WristError> {
    let mut all = vec!["wrist"];
    all.extend_from_slice(args);
    Ok(run(Cli::try_parse_from(all)?)?)
}

fn read_json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn zero_offset_is_found_at_time_zero() {
    // From rest the wrist is at its reference, so a hole with no position error is under the
    // peg from the start.
    let path = search_path(&paper(), &FREE, 0.0, 0.5);
    assert_eq!(path.points[0], [0.0, 0.0]);
    let times = times_to_find(&path, &[[0.0, 0.0]], 5e-6);
    assert_eq!(times, vec![Some(0.0)]);
    // And through the command line: one offset at 0 gives probability 1 and times 0.
    let scratch = temp_dir("zero");
    let dir = scratch.path();
    let offsets = dir.join("offsets.csv");
    std::fs::write(&offsets, "dx,dy\n0,0\n").unwrap();
    let report = dir.join("report.json");
    let times_csv = dir.join("times.csv");
    wrist(&[
        "search",
        "--clearance",
        "5e-6",
        "--error-radius",
        "1e-4",
        "--duration",
        "0.5",
        "--offsets",
        offsets.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--times",
        times_csv.to_str().unwrap(),
    ])
    .unwrap();
    let r = read_json(&report);
    assert_eq!(r["trials"], 1);
    assert_eq!(r["probability"], 1.0);
    assert_eq!(r["median_time_s"], 0.0);
    assert_eq!(r["p90_time_s"], 0.0);
    let csv = std::fs::read_to_string(&times_csv).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("dx,dy,time_s"));
    let row: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(row, vec![0.0, 0.0, 0.0]);
}

#[test]
fn the_tip_is_at_the_path_plus_the_offset() {
    // Sign convention: the tip is at p(t) + e0 relative to the hole, so the offset
    // e0 = -p(t*) puts the hole on the path at t*; it is found then or earlier, and by the
    // first pass of the path within the clearance (checked against the samples themselves).
    let clearance = 5e-6;
    let path = search_path(&paper(), &FREE, 1.0, 1.0);
    for k in [250, 777, 1500, 2400] {
        let (t_star, p) = (path.times[k], path.points[k]);
        let e0 = [-p[0], -p[1]];
        let t = times_to_find(&path, &[e0], clearance)[0].expect("on the path");
        assert!(t <= t_star, "found at {t} after passing at {t_star}");
        let first_sample = path
            .points
            .iter()
            .position(|q| (q[0] + e0[0]).hypot(q[1] + e0[1]) <= clearance)
            .unwrap();
        assert!(t <= path.times[first_sample]);
        assert!(t >= path.times[first_sample.saturating_sub(1)]);
    }
}

#[test]
fn offset_beyond_reach_is_never_found_and_the_report_says_so() {
    // The vibration's reach: half its peak-to-peak amplitude plus the clearance, on each axis,
    // with the transient from rest included.
    let clearance = 20e-6;
    let path = search_path(&paper(), &FREE, 0.0, 2.0);
    let reach = path
        .points
        .iter()
        .map(|p| p[0].hypot(p[1]))
        .fold(0.0, f64::max)
        + clearance;
    let far = 1.5 * reach;
    let ring: Vec<[f64; 2]> = (0..64)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 64.0;
            [far * a.cos(), far * a.sin()]
        })
        .collect();
    assert!(times_to_find(&path, &ring, clearance)
        .iter()
        .all(Option::is_none));

    let scratch = temp_dir("far");
    let dir = scratch.path();
    let offsets = dir.join("offsets.csv");
    let mut text = String::from("dx,dy\n");
    for e in &ring {
        text.push_str(&format!("{},{}\n", e[0], e[1]));
    }
    std::fs::write(&offsets, text).unwrap();
    let report = dir.join("report.json");
    let times = dir.join("times.csv");
    wrist(&[
        "search",
        "--clearance",
        "20e-6",
        "--error-radius",
        &format!("{far}"),
        "--duration",
        "2",
        "--offsets",
        offsets.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--times",
        times.to_str().unwrap(),
    ])
    .unwrap();
    let r = read_json(&report);
    assert_eq!(r["trials"], 64);
    assert_eq!(r["probability"], 0.0);
    assert!(r["median_time_s"].is_null());
    assert!(r["p90_time_s"].is_null());
    assert_eq!(r["probability_ci"][0], 0.0);
    assert!(r["probability_ci"][1].as_f64().unwrap() < 0.1);
    let csv = std::fs::read_to_string(&times).unwrap();
    assert_eq!(csv.lines().count(), 65);
    assert!(
        csv.lines().skip(1).all(|l| l.ends_with(',')),
        "empty times: not found"
    );
}

#[test]
fn probability_rises_with_clearance_and_falls_with_error_radius() {
    let path = steady_path(14.0, 16.0, 2.0);
    // Independent draws for every setting, so each step must beat Monte-Carlo noise.
    let estimate = |clearance: f64, radius: f64, seed: u64| {
        let offsets = offsets::uniform_on_disc(20_000, radius, seed);
        summarise(&times_to_find(&path, &offsets, clearance))
    };
    let clearances = [5e-6, 10e-6, 20e-6, 40e-6];
    let by_clearance: Vec<_> = clearances
        .iter()
        .zip(1..)
        .map(|(&c, seed)| estimate(c, 0.5e-3, seed))
        .collect();
    for w in by_clearance.windows(2) {
        assert!(
            w[1].probability_ci[0] > w[0].probability_ci[1],
            "clearance: {:?} then {:?}",
            w[0].probability_ci,
            w[1].probability_ci
        );
    }
    let radii = [0.3e-3, 0.5e-3, 0.8e-3, 1.2e-3];
    let by_radius: Vec<_> = radii
        .iter()
        .zip(10..)
        .map(|(&r, seed)| estimate(20e-6, r, seed))
        .collect();
    for w in by_radius.windows(2) {
        assert!(
            w[1].probability_ci[1] < w[0].probability_ci[0],
            "radius: {:?} then {:?}",
            w[0].probability_ci,
            w[1].probability_ci
        );
    }
}

/// RMS distance between the path and itself shifted by `lag` samples, over samples from
/// `from`.
fn shift_rms(path: &SampledPath, lag: usize, from: usize, count: usize) -> f64 {
    let sum: f64 = (from..from + count)
        .map(|i| {
            let (a, b) = (path.points[i], path.points[i + lag]);
            (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
        })
        .sum();
    (sum / count as f64).sqrt()
}

/// RMS distance of the path from its mean position (the size of the vibration).
fn rms_size(path: &SampledPath) -> f64 {
    let n = path.len() as f64;
    let mean = |k: usize| path.points.iter().map(|p| p[k]).sum::<f64>() / n;
    let (mx, my) = (mean(0), mean(1));
    let sum: f64 = path
        .points
        .iter()
        .map(|p| (p[0] - mx).powi(2) + (p[1] - my).powi(2))
        .sum();
    (sum / n).sqrt()
}

#[test]
fn pattern_repeats_with_period_one_over_gcd_of_the_carriers() {
    let step = search::surface::STEP;
    // (fx, fy, expected period 1 / gcd(fx, fy)).
    for (fx, fy, period) in [
        (14.0, 16.0, 0.5),
        (15.0, 18.0, 1.0 / 3.0),
        (14.0, 14.0, 1.0 / 14.0),
    ] {
        let path = steady_path(fx, fy, 2.5);
        let size = rms_size(&path);
        let count = (0.5 / step) as usize;
        // Search every lag from 0.2 to 1.4 periods: the best repeat is at the period.
        let lags = (0.2 * period / step) as usize..(1.4 * period / step) as usize;
        let (best_lag, best) = lags
            .map(|lag| (lag, shift_rms(&path, lag, 0, count)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        let best_time = best_lag as f64 * step;
        assert!(
            (best_time - period).abs() <= 1.5 * step,
            "{fx}/{fy} Hz: best repeat at {best_time} s, expected {period} s"
        );
        // The repeat is close (the fixed-step solver's switching grid leaves a jitter of a
        // few percent), while half a period away the pattern is far from itself.
        assert!(
            best < 0.05 * size,
            "{fx}/{fy} Hz: repeat error {best} vs size {size}"
        );
        let half = shift_rms(&path, (0.5 * period / step).round() as usize, 0, count);
        assert!(
            half > 0.5 * size,
            "{fx}/{fy} Hz: half-period shift {half} vs size {size}"
        );
    }
}

#[test]
fn probability_converges_to_the_coverage_of_one_period() {
    // 14/16 Hz repeats every 0.5 s (gcd 2 Hz): after one period the search has seen the whole
    // pattern, so searching longer adds (almost) nothing, and what it converges to is the
    // coverage of one period.
    let (clearance, radius, period) = (100e-6, 0.6e-3, 0.5);
    let long = steady_path(14.0, 16.0, 5.0 * period);
    let one_period = coverage_map(&long.window(0.0, period), clearance, radius).coverage();
    let offsets = offsets::uniform_on_disc(20_000, radius, 5);
    let probability_within =
        |s: f64| summarise(&times_to_find(&long.window(0.0, s), &offsets, clearance));
    let quarter = probability_within(0.25 * period);
    let one = probability_within(period);
    let five = probability_within(5.0 * period);
    // Within a period the probability still grows a lot ...
    assert!(
        one.probability - quarter.probability > 0.15,
        "quarter period {} vs one period {}",
        quarter.probability,
        one.probability
    );
    // ... after it, four more periods add little: the residue is the solver's switching
    // jitter, which shifts later passes by a few tens of micrometres.
    assert!(
        five.probability - one.probability < 0.04,
        "one period {} vs five {}",
        one.probability,
        five.probability
    );
    assert!(
        one.probability_ci[0] <= one_period && one_period <= one.probability_ci[1],
        "coverage of one period {one_period} outside {:?}",
        one.probability_ci
    );
    assert!((five.probability - one_period).abs() < 0.04);
}

/// Fraction of the path's own bounding box within `clearance` of the path (a grid of
/// 200 x 200 points): near 1 for a path that fills an area, small for one that traces a
/// curve.
fn filled_fraction(path: &SampledPath, clearance: f64) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &path.points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let n = 200;
    let at = |k: usize, i: usize| lo[k] + (i as f64 + 0.5) / n as f64 * (hi[k] - lo[k]);
    // times_to_find takes offsets e0 and looks at -e0: pass the negated points.
    let offsets: Vec<[f64; 2]> = (0..n * n).map(|i| [-at(0, i % n), -at(1, i / n)]).collect();
    let found = times_to_find(path, &offsets, clearance)
        .iter()
        .filter(|t| t.is_some())
        .count();
    found as f64 / offsets.len() as f64
}

#[test]
fn equal_carrier_frequencies_cover_a_curve_not_an_area() {
    // The paper's conclusion (2): with fx = fy the wrist traces one closed curve; with 14/16 Hz
    // it covers a large area.
    let (clearance, radius) = (20e-6, 0.5e-3);
    let equal = steady_path(14.0, 14.0, 2.0);
    let different = steady_path(14.0, 16.0, 2.0);
    let (equal_fill, different_fill) = (
        filled_fraction(&equal, clearance),
        filled_fraction(&different, clearance),
    );
    assert!(
        equal_fill < 0.5 * different_fill,
        "filled fraction of the bounding box: fx = fy {equal_fill}, 14/16 Hz {different_fill}"
    );
    let coverage = |p: &SampledPath| coverage_map(p, clearance, radius).coverage();
    let (equal_cover, different_cover) = (coverage(&equal), coverage(&different));
    assert!(
        equal_cover < 0.6 * different_cover,
        "coverage of the disc: fx = fy {equal_cover}, 14/16 Hz {different_cover}"
    );
    // And the success probability, each from its own draws, is clearly lower.
    let estimate = |p: &SampledPath, seed| {
        summarise(&times_to_find(
            p,
            &offsets::uniform_on_disc(10_000, radius, seed),
            clearance,
        ))
    };
    let (e, d) = (estimate(&equal, 21), estimate(&different, 22));
    assert!(
        e.probability_ci[1] < d.probability_ci[0] && e.probability < 0.7 * d.probability,
        "fx = fy {:?}, 14/16 {:?}",
        e.probability_ci,
        d.probability_ci
    );
}

#[test]
fn surface_friction_lowers_the_amplitude_and_the_probability() {
    let (clearance, radius) = (20e-6, 0.5e-3);
    let configuration = paper();
    let offsets = offsets::uniform_on_disc(20_000, radius, 31);
    let run = |mu: f64| {
        let friction = SurfaceFriction {
            insertion_force: 10.0,
            coefficient: mu,
        };
        let path = search_path(&configuration, &friction, 1.0, 3.0);
        let amplitude = peak_to_peak(&path, 1.5);
        (
            amplitude,
            summarise(&times_to_find(&path, &offsets, clearance)),
        )
    };
    let runs: Vec<_> = [0.0, 0.2, 0.4].into_iter().map(run).collect();
    for w in runs.windows(2) {
        let ((a0, s0), (a1, s1)) = (&w[0], &w[1]);
        assert!(
            a1[0] < 0.9 * a0[0] && a1[1] < 0.9 * a0[1],
            "amplitude {a0:?} -> {a1:?}"
        );
        assert!(
            s1.probability_ci[1] < s0.probability_ci[0],
            "probability {:?} -> {:?}",
            s0.probability_ci,
            s1.probability_ci
        );
    }
}

#[test]
fn monte_carlo_agrees_with_a_brute_force_count_on_a_grid() {
    // Independent of the grid index and the random draws: every offset of a deterministic
    // grid over the disc against every segment of the path.
    let (clearance, radius) = (20e-6, 0.5e-3);
    let path = steady_path(14.0, 16.0, 1.0);
    let grid = offsets::grid_on_disc(radius, 60);
    let mut grid_times: Vec<f64> = grid
        .iter()
        .map(|e| first_hit_brute_force(&path, [-e[0], -e[1]], clearance).unwrap_or(f64::INFINITY))
        .collect();
    let grid_probability =
        grid_times.iter().filter(|t| t.is_finite()).count() as f64 / grid.len() as f64;
    grid_times.sort_by(f64::total_cmp);
    let grid_median = grid_times[grid_times.len() / 2];
    assert!(grid_median.is_finite(), "the test needs a reached median");

    let mc = summarise(&times_to_find(
        &path,
        &offsets::uniform_on_disc(4_000, radius, 41),
        clearance,
    ));
    let [lo, hi] = mc.probability_ci;
    assert!(
        lo <= grid_probability && grid_probability <= hi,
        "grid {grid_probability} outside [{lo}, {hi}]"
    );
    let [mlo, mhi] = mc.median_time_ci;
    assert!(
        mlo.unwrap() <= grid_median && grid_median <= mhi.unwrap(),
        "grid median {grid_median} outside [{mlo:?}, {mhi:?}]"
    );
    // The fine coverage grid measures the same area.
    let coverage = coverage_map(&path, clearance, radius).coverage();
    assert!(
        lo <= coverage && coverage <= hi,
        "coverage {coverage} outside [{lo}, {hi}]"
    );
}

#[test]
fn search_command_writes_report_times_and_plots() {
    let scratch = temp_dir("cli");
    let dir = scratch.path();
    let report = dir.join("report.json");
    let times = dir.join("times.csv");
    let plots = dir.join("plots");
    wrist(&[
        "search",
        "--clearance",
        "20e-6",
        "--error-radius",
        "0.5e-3",
        "--duration",
        "1",
        "--trials",
        "2000",
        "--seed",
        "3",
        "--report",
        report.to_str().unwrap(),
        "--times",
        times.to_str().unwrap(),
        "--plots",
        plots.to_str().unwrap(),
    ])
    .unwrap();
    let r = read_json(&report);
    for key in [
        "trials",
        "probability",
        "probability_ci",
        "median_time_s",
        "p90_time_s",
        "coverage",
    ] {
        assert!(r.get(key).is_some(), "report lacks {key}");
    }
    let p = r["probability"].as_f64().unwrap();
    let ci = [
        r["probability_ci"][0].as_f64().unwrap(),
        r["probability_ci"][1].as_f64().unwrap(),
    ];
    assert!(ci[0] <= p && p <= ci[1] && (0.0..=1.0).contains(&p));
    let rows: Vec<String> = std::fs::read_to_string(&times)
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    assert_eq!(rows.len(), 2001);
    let found = rows[1..].iter().filter(|l| !l.ends_with(',')).count();
    assert_eq!(found as f64 / 2000.0, p, "the times agree with the report");
    for png in ["trajectory.png", "coverage.png"] {
        let bytes = std::fs::read(plots.join(png)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{png}");
    }
}

#[test]
fn bad_arguments_and_files_give_clear_errors() {
    let scratch = temp_dir("bad");
    let dir = scratch.path();
    let check = |args: &[&str], needle: &str| {
        let e = wrist(args).expect_err("must fail").to_string();
        assert!(e.contains(needle), "{e:?} lacks {needle:?}");
    };
    check(
        &["search", "--clearance", "-1e-6", "--error-radius", "1e-3"],
        "--clearance",
    );
    check(
        &["search", "--clearance", "1e-5", "--error-radius", "0"],
        "--error-radius",
    );
    check(
        &[
            "search",
            "--clearance",
            "1e-5",
            "--error-radius",
            "1e-3",
            "--duration",
            "nan",
        ],
        "--duration",
    );
    check(
        &[
            "search",
            "--clearance",
            "1e-5",
            "--error-radius",
            "1e-3",
            "--surface-friction",
            "0.3",
        ],
        "--insertion-force",
    );
    check(
        &[
            "search",
            "--clearance",
            "1e-5",
            "--error-radius",
            "1e-3",
            "--trials",
            "0",
        ],
        "--trials",
    );
    let missing = dir.join("missing.toml");
    check(
        &[
            "search",
            "--config",
            missing.to_str().unwrap(),
            "--clearance",
            "1e-5",
            "--error-radius",
            "1e-3",
        ],
        "missing.toml",
    );
    let offsets = dir.join("offsets.csv");
    std::fs::write(&offsets, "dx,dy\n1e-4,2e-4\n1e-4,abc\n").unwrap();
    let report = dir.join("report.json");
    check(
        &[
            "search",
            "--clearance",
            "1e-5",
            "--error-radius",
            "1e-3",
            "--offsets",
            offsets.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ],
        "line 3",
    );
    assert!(!report.exists(), "no partial output");
    std::fs::write(&offsets, "x,y\n1,2\n").unwrap();
    check(
        &[
            "search",
            "--clearance",
            "1e-5",
            "--error-radius",
            "1e-3",
            "--offsets",
            offsets.to_str().unwrap(),
        ],
        "dx",
    );
    let best = dir.join("best.toml");
    let map = dir.join("map.png");
    let design = |fx: &str| {
        vec![
            "design".to_string(),
            "--clearance".into(),
            "2e-5".into(),
            "--error-radius".into(),
            "5e-4".into(),
            "--fx".into(),
            fx.to_string(),
            "--heat-map".into(),
            map.to_str().unwrap().into(),
            "--best".into(),
            best.to_str().unwrap().into(),
        ]
    };
    for (fx, needle) in [("14,x", "--fx"), ("20:10:2", "--fx"), ("1:2", "--fx")] {
        let args = design(fx);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        check(&refs, needle);
    }
    assert!(!best.exists() && !map.exists());
}

#[test]
fn design_finds_differing_frequencies_and_writes_a_loadable_rig() {
    let scratch = temp_dir("design");
    let dir = scratch.path();
    let best = dir.join("best.toml");
    let map = dir.join("map.png");
    let report = dir.join("design.json");
    wrist(&[
        "design",
        "--clearance",
        "30e-6",
        "--error-radius",
        "0.4e-3",
        "--fx",
        "14,16",
        "--fy",
        "14,16",
        "--duration",
        "2",
        "--settle",
        "1",
        "--trials",
        "3000",
        "--heat-map",
        map.to_str().unwrap(),
        "--best",
        best.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ])
    .unwrap();
    let rig = vibratory_wrist::io::rig::load(&best).unwrap();
    let (fx, fy) = (
        rig.params.x.carrier_frequency,
        rig.params.y.carrier_frequency,
    );
    // Conclusion (2): equal frequencies trace one curve, so the best pair differs.
    assert!(fx != fy, "best {fx}/{fy} Hz");
    let r = read_json(&report);
    assert_eq!(r["candidates"].as_array().unwrap().len(), 4);
    assert_eq!(r["best"]["fx"], fx);
    assert_eq!(&std::fs::read(&map).unwrap()[1..4], b"PNG");
}
