//! The identification survey: `wrist identify` on generator records drawn at random over
//! the effect (none, one or two), its strength (from barely to clearly visible), a
//! flow-control orifice set otherwise than declared, the carrier frequency, one or two axes,
//! with or without the chamber pressures, and the record's length; each answer scored
//! against the truth the generator put in.
//!
//! Record `k` of seed `s` is the same whatever the number of records drawn, so a failing
//! record of a survey is reproduced by drawing it alone (`--first k --cases 1`).
//!
//! A record's outcome (`Outcome`): **right** when the named effects are the true ones,
//! **partial** when they are some of them and nothing else, **missed** when none is named
//! although the record has one, **wrong** when a name is not among the true ones (on a null
//! record: any name).

use crate::error::ToolError;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use rand::{Rng, SeedableRng};

use crate::rig_generator::{write_case, Case, TrueEffect};
use vibratory_wrist::identify::report::Report;
use vibratory_wrist::identify::wrist::pipeline::{identify, Options, DEFAULT_UNCERTAINTY};

/// How the records are drawn.
pub mod draws {
    /// Shares of null, one-effect and two-effect records (the rest).
    pub const NULL_SHARE: f64 = 0.2;
    pub const ONE_EFFECT_SHARE: f64 = 0.6;
    /// Strength over the generator's nominal, drawn log-uniformly.
    pub const STRENGTH: (f64, f64) = (0.25, 2.0);
    /// Share of records whose flow-control orifice is off its declared area, and by how
    /// much at most (relative, either way).
    pub const SETTING_OFF_SHARE: f64 = 0.3;
    pub const SETTING_OFF: f64 = 0.25;
    /// Carrier frequency, Hz (uniform, to 0.5 Hz).
    pub const CARRIER: (f64, f64) = (8.0, 18.0);
    /// Record length, s (log-uniform).
    pub const LENGTH: (f64, f64) = (2.0, 40.0);
}

/// Record `index` of the survey of `seed`.
pub fn draw(seed: u64, index: usize) -> Case {
    use draws::*;
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed.wrapping_mul(1_000_003) ^ index as u64);
    let kind: f64 = rng.random();
    let mut effects = Vec::new();
    let count = if kind < NULL_SHARE {
        0
    } else if kind < NULL_SHARE + ONE_EFFECT_SHARE {
        1
    } else {
        2
    };
    while effects.len() < count {
        let e = TrueEffect::SURVEYED[rng.random_range(0..TrueEffect::SURVEYED.len())];
        // Two forms of one effect (a wall heat flow and directional exponents) are one
        // effect to name; the generator holds one form per effect.
        if effects
            .iter()
            .all(|f: &TrueEffect| f.candidate() != e.candidate())
        {
            effects.push(e);
        }
    }
    let axes = rng.random_range(1..=2);
    let pressures = rng.random_bool(0.5);
    let mut case = Case::new(effects.first().copied(), axes, pressures, rng.random());
    case.second = effects.get(1).copied();
    case.friction_drift = if effects.is_empty() { 0.03 } else { 0.0 };
    let log_uniform = |rng: &mut rand::rngs::StdRng, (lo, hi): (f64, f64)| {
        (lo.ln() + rng.random::<f64>() * (hi / lo).ln()).exp()
    };
    case.strength = log_uniform(&mut rng, STRENGTH);
    if rng.random_bool(SETTING_OFF_SHARE) {
        case.orifice_scale = 1.0 + SETTING_OFF * (2.0 * rng.random::<f64>() - 1.0);
    }
    let carrier = CARRIER.0 + rng.random::<f64>() * (CARRIER.1 - CARRIER.0);
    case.carrier_frequency = Some((2.0 * carrier).round() / 2.0);
    let length = log_uniform(&mut rng, LENGTH);
    // A whole number of 3 ms samples, ending just before the last one as the standard cases.
    case.duration = (length / case.interval).round() * case.interval - 1e-3;
    case.name = format!("{seed}-{index:03}");
    case
}

/// What the identification made of one record.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Copy)]
pub enum Verdict {
    Right,
    Partial,
    Missed,
    Wrong,
}

impl Verdict {
    pub const ALL: [Verdict; 4] = [
        Verdict::Right,
        Verdict::Partial,
        Verdict::Missed,
        Verdict::Wrong,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Verdict::Right => "right",
            Verdict::Partial => "partial",
            Verdict::Missed => "missed",
            Verdict::Wrong => "wrong",
        }
    }

    /// The verdict on naming `named` where the truth is `truth` (effect names).
    pub fn of(truth: &[&str], named: &[String]) -> Verdict {
        if named.iter().any(|n| !truth.contains(&n.as_str())) {
            Verdict::Wrong
        } else if named.is_empty() {
            if truth.is_empty() {
                Verdict::Right
            } else {
                Verdict::Missed
            }
        } else if truth.iter().all(|t| named.iter().any(|n| n == t)) {
            Verdict::Right
        } else {
            Verdict::Partial
        }
    }
}

/// One surveyed record and its outcome.
#[derive(Debug, Clone)]
pub struct Outcome {
    pub case: Case,
    /// The effects named, in the order they were added.
    pub named: Vec<String>,
    pub verdict: Verdict,
    /// Whether the report states a setting outside its declared uncertainty.
    pub setting_reported: bool,
    pub seconds: f64,
}

impl Outcome {
    /// The true effects' names.
    pub fn truth(&self) -> Vec<&'static str> {
        self.case.effects().iter().map(|e| e.candidate()).collect()
    }

    /// The class it is counted in: the true effect (or "null", or "two effects") and what
    /// was measured.
    pub fn class(&self) -> String {
        let truth = match self.truth().as_slice() {
            [] => "null",
            [one] => one,
            _ => "two effects",
        };
        let measured = if self.case.pressures {
            "with pressures"
        } else {
            "position only"
        };
        format!("{truth}, {measured}")
    }

    /// Whether the record's orifice is off by more than the default uncertainty the
    /// identification calibrates it within (`DEFAULT_UNCERTAINTY`, +-10 %).
    pub fn setting_off(&self) -> bool {
        let (name, uncertainty) = DEFAULT_UNCERTAINTY[0];
        debug_assert_eq!(name, "orifice_area");
        (self.case.orifice_scale - 1.0).abs() > uncertainty
    }
}

/// Writes record `case` into `dir`, identifies it as `wrist identify --data` does (the files
/// read back through the project's readers) and scores the answer.
pub fn survey_one(case: &Case, dir: &Path) -> Result<Outcome, ToolError> {
    let (csv, toml) = write_case(case, dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let record = vibratory_wrist::io::data::load(&csv).map_err(|e| e.to_string())?;
    let rig = vibratory_wrist::io::rig::load(&toml).map_err(|e| e.to_string())?;
    let options = Options {
        uncertainty: vibratory_wrist::io::rig::uncertainties(&toml).map_err(|e| e.to_string())?,
        ..Options::default()
    };
    let start = Instant::now();
    let id = identify(&record, &rig.params, &options).map_err(|e| e.to_string())?;
    let seconds = start.elapsed().as_secs_f64();
    let report: Report = id.report(
        &[csv.display().to_string()],
        None,
        options.criteria.whiteness_lags,
    );
    let report_path = dir.join(format!("{}.json", case.name));
    report.write(&report_path).map_err(|e| e.to_string())?;
    let named: Vec<String> = report.effects.iter().map(|e| e.effect.clone()).collect();
    let truth: Vec<&str> = case.effects().iter().map(|e| e.candidate()).collect();
    Ok(Outcome {
        case: case.clone(),
        verdict: Verdict::of(&truth, &named),
        named,
        setting_reported: report.settings.iter().any(|s| s.outside),
        seconds,
    })
}

/// Runs records `first..first + cases` of the survey of `seed`, writing each record, its
/// report and the running results into `out`; prints a line per record.
pub fn run(seed: u64, first: usize, cases: usize, out: &Path) -> Result<Vec<Outcome>, ToolError> {
    let records = out.join("records");
    std::fs::create_dir_all(&records).map_err(|e| format!("{}: {e}", records.display()))?;
    let mut outcomes = Vec::new();
    for index in first..first + cases {
        let case = draw(seed, index);
        let outcome = survey_one(&case, &records)?;
        println!("{}", line(&outcome));
        outcomes.push(outcome);
        write_results(out, &outcomes)?;
    }
    println!("\n{}", table(&outcomes));
    Ok(outcomes)
}

/// One record in a line: name, truth, strength, settings, answer, verdict, time.
pub fn line(o: &Outcome) -> String {
    let c = &o.case;
    let truth: Vec<String> = c
        .effects()
        .iter()
        .map(|e| format!("{} ({e:?})", e.candidate()))
        .collect();
    format!(
        "{}: {} (strength {:.2}) {} axis {}, {:.1} s, {:.1} Hz, orifice x{:.2} -> [{}] {}{} ({:.0} s)",
        c.name,
        truth.join(" + "),
        c.strength,
        c.axes,
        if c.pressures { "pressures" } else { "position" },
        c.duration,
        c.carrier_frequency.unwrap_or(f64::NAN),
        c.orifice_scale,
        o.named.join(", "),
        o.verdict.name(),
        if o.setting_reported {
            ", setting outside reported"
        } else {
            ""
        },
        o.seconds
    )
}

/// The results so far: `survey.csv` (one row per record) and `confusion.png` (single-effect
/// and null records: truth against the first name).
pub fn write_results(out: &Path, outcomes: &[Outcome]) -> Result<(), ToolError> {
    let mut csv = String::from(
        "record,truth,strength,axes,pressures,duration_s,carrier_hz,orifice_scale,named,verdict,setting_reported,seconds\n",
    );
    for o in outcomes {
        let c = &o.case;
        let _ = writeln!(
            csv,
            "{},{},{:.3},{},{},{:.3},{},{:.3},{},{},{},{:.1}",
            c.name,
            o.truth().join("+"),
            c.strength,
            c.axes,
            c.pressures,
            c.duration,
            c.carrier_frequency.unwrap_or(f64::NAN),
            c.orifice_scale,
            o.named.join("+"),
            o.verdict.name(),
            o.setting_reported,
            o.seconds
        );
    }
    vibratory_wrist::io::write_atomically(&out.join("survey.csv"), |w| {
        std::io::Write::write_all(w, csv.as_bytes())
    })
    .map_err(|e| e.to_string())?;
    Ok(confusion(&out.join("confusion.png"), outcomes)?)
}

/// Counts per class and verdict as a Markdown table, with the totals the targets are
/// stated in.
pub fn table(outcomes: &[Outcome]) -> String {
    let mut classes: BTreeMap<String, [usize; 4]> = BTreeMap::new();
    for o in outcomes {
        classes.entry(o.class()).or_default()[o.verdict as usize] += 1;
    }
    let mut text = String::from(
        "| class | records | right | partial | missed | wrong |\n|---|---|---|---|---|---|\n",
    );
    for (class, n) in &classes {
        let total: usize = n.iter().sum();
        let _ = writeln!(
            text,
            "| {class} | {total} | {} | {} | {} | {} |",
            n[0], n[1], n[2], n[3]
        );
    }
    let rate = |keep: &dyn Fn(&Outcome) -> bool, verdict: Verdict| {
        let chosen: Vec<&Outcome> = outcomes.iter().filter(|o| keep(o)).collect();
        let hits = chosen.iter().filter(|o| o.verdict == verdict).count();
        format!(
            "{hits} of {} ({:.0} %)",
            chosen.len(),
            100.0 * hits as f64 / chosen.len().max(1) as f64
        )
    };
    let effects = |o: &Outcome| o.truth().len();
    let _ = writeln!(
        text,
        "\nWrong names: {}. Null records named null: {}. One effect named right, with \
         pressures: {}; from position only: {}. Both effects of a two-effect record: {}. \
         Orifice off by more than 10 % reported as a setting outside its uncertainty: {}.",
        rate(&|_| true, Verdict::Wrong),
        rate(&|o| effects(o) == 0, Verdict::Right),
        rate(&|o| effects(o) == 1 && o.case.pressures, Verdict::Right),
        rate(&|o| effects(o) == 1 && !o.case.pressures, Verdict::Right),
        rate(&|o| effects(o) == 2, Verdict::Right),
        {
            let off: Vec<&Outcome> = outcomes.iter().filter(|o| o.setting_off()).collect();
            let hits = off.iter().filter(|o| o.setting_reported).count();
            format!("{hits} of {}", off.len())
        },
    );
    text
}

/// The confusion matrix of the single-effect and null records: true effect (rows) against
/// the first effect named (columns), as a PNG.
fn confusion(path: &Path, outcomes: &[Outcome]) -> Result<(), vibratory_wrist::io::FileError> {
    let mut names: Vec<&str> = vec!["null"];
    for e in TrueEffect::SURVEYED {
        if !names.contains(&e.candidate()) {
            names.push(e.candidate());
        }
    }
    let mut columns = names.clone();
    let mut counts = vec![vec![0usize; names.len() + 1]; names.len()];
    columns.push("other");
    for o in outcomes.iter().filter(|o| o.truth().len() < 2) {
        let row = names
            .iter()
            .position(|n| *n == o.truth().first().copied().unwrap_or("null"))
            .unwrap_or(0);
        let first = o.named.first().map_or("null", String::as_str);
        let column = names
            .iter()
            .position(|n| *n == first)
            .unwrap_or(names.len());
        counts[row][column] += 1;
    }
    vibratory_wrist::plot::count_table(
        path,
        "wrist identify: true effect (rows) against the first effect named (columns)",
        &names,
        &columns,
        &counts,
    )
}
