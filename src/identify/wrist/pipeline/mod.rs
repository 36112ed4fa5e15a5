//! The wrist-record identification: calibrate the paper's model on the fit window, rank
//! the candidate effects by what the baseline residual says, select effects one at a time
//! on top of the model, decide each round by a blocked test on the validation window the
//! fits never saw, and explain the result. One file per step:
//!
//! - [`setup`]: the measured axes, each record's fit and validation windows;
//! - [`problem`]: predictions, residuals, Levenberg-Marquardt and standard errors, shared
//!   by every step;
//! - [`calibrate`]: the baseline (friction of Fig. 4 and the settings declared uncertain)
//!   and the settings' rival;
//! - [`starts`]: equation-error starts of the fits;
//! - [`rank`]: the score test that screens the candidates;
//! - [`select`] and [`backward`]: the forward selection and its backward check;
//! - [`beside_settings`]: each effect after the first against the model before it with
//!   the settings free within their reach;
//! - [`decide`]: the decision rule of a round;
//! - [`from_rival`]: the selection again from the settings' rival, and which of the two
//!   stands;
//! - [`explain`]: the verdicts, the suggested experiment and the residual diagnostics.
//!
//! Every model is scored by multiple shooting ([`crate::identify::wrist::shooting::predict`]):
//! restarted from the measured state every `horizon` samples (position, and the pressures
//! where measured; on a position-only axis the model carries the pressures over as the
//! observer), so the error stays a smooth function of the parameters although the PWM
//! switch times depend on the state. Residuals of each column are divided by the column's
//! noise level (estimated from second differences), so position and pressure weigh alike.
//! docs/identification.md describes the method and the evidence behind each rule.

mod backward;
mod beside_settings;
mod calibrate;
mod calibrated;
mod candidate_fit;
mod decide;
pub mod error;
mod explain;
mod from_rival;
mod problem;
mod rank;
mod select;
mod setup;
mod starts;
mod state;

pub use calibrated::{CALIBRATED, DEFAULT_UNCERTAINTY, SETTING_REACH};
pub use decide::{criteria_for, validation_blocks};
pub use explain::{rmse, whiteness};
pub(crate) use problem::Problem;
pub use problem::{noise_level, Scored};
pub use select::MAX_EFFECTS;
pub use setup::OBSERVER_WARM_UP;
pub use state::{FittedCandidate, Step};

use crate::identify::evidence::Rule;
use crate::identify::report::Criteria;
use crate::identify::wrist::candidates::Candidate;
use crate::identify::wrist::measured_axes;
use crate::identify::wrist::shooting::Settings;
pub use crate::identify::wrist::Observation;
use crate::io::data::Record;
use crate::model::WristParams;
use calibrate::Baseline;
pub use error::{IdentifyError, RecordProblem};
use select::Selection;
use state::Current;

/// Settings of a wrist identification.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Share of the record (in time, from its start) used for fitting; the rest validates.
    pub fit_fraction: f64,
    /// Longest fit window of one record, s (after the observer's warm-up): a longer record
    /// gives its extra length to the validation window. The fit's cost grows with its
    /// window, every prediction of every fit; the decision's evidence grows with the
    /// validation window, whose prediction is made once per model scored. So a record
    /// recorded longer costs little more and gives a firmer verdict, where fitting 70 % of
    /// it made a 16 s record cost 4.5 times a 4 s one.
    pub max_fit_seconds: f64,
    pub shooting: Settings,
    pub criteria: Criteria,
    /// Relative uncertainties of rig settings declared in the rig TOML, by FMU name
    /// (added to, or replacing, [`DEFAULT_UNCERTAINTY`]).
    pub uncertainty: Vec<(String, f64)>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            fit_fraction: 0.7,
            max_fit_seconds: 3.0,
            shooting: Settings::default(),
            criteria: Criteria::default(),
            uncertainty: Vec::new(),
        }
    }
}

/// The result of a wrist identification.
#[derive(Debug, Clone)]
pub struct Identification {
    /// The sample times of the records joined (`records::joined_times`), s.
    pub times: Vec<f64>,
    pub columns: Vec<String>,
    /// Noise level estimated per column (SI).
    pub noise: Vec<f64>,
    /// Every record's fit and validation windows, in its own time, s.
    pub windows: Vec<[[f64; 2]; 2]>,
    pub observation: Observation,
    pub baseline: Scored,
    /// The first round of the selection: the candidates fitted on the baseline.
    pub candidates: Vec<FittedCandidate>,
    /// The first round's candidates the score test left unfitted: each with its score and
    /// rank.
    pub screened_out: Vec<(Candidate, f64, usize)>,
    /// The effects accepted, in order; the last one's model is the one recommended.
    pub steps: Vec<Step>,
    /// The settings calibrated as uncertain: FMU name, declared value, relative
    /// uncertainty.
    pub settings: Vec<(String, f64, f64)>,
    /// When rivals stay: the experiment that would tell the first two apart.
    pub suggested_experiment: Option<crate::identify::report::Suggestion>,
    /// When nothing is named and the best candidate falls short only of the blocked test:
    /// the record that would decide it.
    pub longer_record: Option<crate::identify::report::LongerRecord>,
    /// Index into `candidates` of the first accepted one.
    pub accepted: Option<usize>,
    pub verdicts: Vec<String>,
    /// Position only: the effect that passed the decision rule and the others the record
    /// does not tell apart from it (`estimate.rs`), when none is named for that reason.
    pub not_distinguishable: Vec<&'static str>,
    pub ranks: Vec<usize>,
    pub method: Vec<String>,
    /// The signals the residual is compared with, on the joined sample numbering
    /// (`signals.rs`).
    pub signals: Vec<(String, Vec<f64>)>,
}

/// Runs the identification on `record` from the rig parameters `rig`.
pub fn identify(
    record: &Record,
    rig: &WristParams,
    options: &Options,
) -> Result<Identification, IdentifyError> {
    identify_records(&[(record, *rig)], options)
}

/// Runs the identification on several records of one rig together (`records.rs`), each
/// with its rig settings; the model's shared parameters are the first record's settings.
/// Errors about one record name it by its place (1-based).
pub fn identify_records(
    records: &[(&Record, WristParams)],
    options: &Options,
) -> Result<Identification, IdentifyError> {
    let first = records.first().ok_or(IdentifyError::NoRecord)?.0;
    let (axes, observation) = measured_axes(first);
    if axes.is_empty() {
        return Err(IdentifyError::NoPosition);
    }
    setup::same_columns(records)?;
    // The initial pressures from the data where measured (`initial_pressures.rs`).
    let rigs: Vec<(WristParams, Vec<String>)> = records
        .iter()
        .map(|(r, rig)| crate::identify::wrist::initial_pressures::from_record(r, rig))
        .collect();
    let rig = &rigs[0].0;
    let mut problem = Problem::new(records, &rigs, options, observation)?;
    let mut method = explain::method_preamble(&problem, &rigs, options);

    let mut base = calibrate::baseline(&mut problem, rig, &axes, options)?;
    method.push(base.note.clone());
    let rule = criteria_for(&options.criteria, observation).rule;
    let (mut selection, mut scores, mut starts) =
        select_from(&problem, rig, &axes, &base, &rule, &mut method, "");
    if let Some(better) = calibrate::polished(&problem, rig, &base, &selection.first_round) {
        method.push(better.note.clone());
        base = better;
        (selection, scores, starts) = select_from(
            &problem,
            rig,
            &axes,
            &base,
            &rule,
            &mut method,
            "from the recalibrated baseline: ",
        );
    }
    beside_settings::check(
        &mut problem,
        rig,
        &base,
        &mut selection,
        &options.criteria.rule,
        &mut method,
    );
    let mut baseline = base.scored.clone();
    let mut settings = base.settings.clone();
    let mut ranks = rank::ranks_of(&scores);
    if let Some(retry) = from_rival::from_settings_rival(
        &mut problem,
        rig,
        &axes,
        &base,
        &selection,
        &starts,
        options,
        &mut method,
    ) {
        (selection, baseline, ranks) = retry;
        settings = base.rival_settings.clone();
    }
    Ok(explain::identification(
        &problem, records, selection, baseline, &settings, &ranks, &rule, method, rig,
    ))
}

/// The candidates' ranks and starts at the calibrated baseline `base`, and the forward
/// selection from it; its notes go to `method`, each after `prefix`.
fn select_from(
    problem: &Problem,
    rig: &WristParams,
    axes: &[usize],
    base: &Baseline,
    rule: &Rule,
    method: &mut Vec<String>,
    prefix: &str,
) -> (Selection, Vec<f64>, starts::Starts) {
    let current = Current {
        scored: base.scored.clone(),
        names: base.names.clone(),
        values: base.values.clone(),
        effects: Vec::new(),
        forms: Vec::new(),
    };
    let scores = rank::residual_scores(problem, axes, &current, &[]);
    let (starts, notes) = starts::for_candidates(
        problem,
        rig,
        &base.names,
        &base.at_bound,
        &base.second_start,
    );
    method.extend(notes.into_iter().map(|n| format!("{prefix}{n}")));
    let selection = select::select(problem, axes, current, &starts, &scores, rule);
    method.extend(selection.notes.iter().map(|n| format!("{prefix}{n}")));
    (selection, scores, starts)
}
