//! Why records cannot be identified: found before any fit, each naming the record (by its
//! place, 1-based, when several are identified together) and what it lacks.

/// Why the identification of a set of records cannot start or go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentifyError {
    #[error("no record to identify")]
    NoRecord,
    #[error(
        "no measured position column (x.position or y.position): identification compares \
         the model's sensor position with it"
    )]
    NoPosition,
    /// Record `record` (1-based) of several.
    #[error("record {record}: {problem}")]
    Record {
        record: usize,
        problem: RecordProblem,
    },
    /// The one record given.
    #[error("{0}")]
    Only(RecordProblem),
    #[error("the records' predictions do not join")]
    NotJoined,
    #[error("the calibrated baseline cannot be simulated")]
    BaselineNotSimulated,
}

/// What one record lacks.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RecordProblem {
    #[error(
        "measures {columns:?}, record 1 {first:?}; records identified together must measure \
         the same columns"
    )]
    OtherColumns {
        columns: Vec<String>,
        first: Vec<String>,
    },
    #[error(
        "its rig settings give {0} another value than record 1's; identify fits {0}, so \
         every record must start from the same value"
    )]
    FittedSettingDiffers(String),
    #[error(
        "the record is too short: {samples} samples, both the fit ({fit_percent:.0} %) and the \
         validation window need more than {least} samples"
    )]
    TooShort {
        samples: usize,
        fit_percent: f64,
        least: usize,
    },
}

impl IdentifyError {
    /// `problem` of record `k` (0-based) of `count` records.
    pub fn of_record(k: usize, count: usize, problem: RecordProblem) -> Self {
        if count > 1 {
            IdentifyError::Record {
                record: k + 1,
                problem,
            }
        } else {
            IdentifyError::Only(problem)
        }
    }
}
