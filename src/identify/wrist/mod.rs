//! Identification on wrist data (issue 4): equation error where pressures are measured.
//!
//! The output-error landscape of the PWM wrist is razor-sharp (the switch times depend on
//! the state), so least squares on simulated trajectories from nominal starts lands in wrong
//! minima. Equation error avoids simulating: with the chamber pressures and the position
//! measured, every term of eq. (7) and eq. (9) can be evaluated sample by sample, and
//! whatever the paper's model leaves unexplained is regressed on the terms each candidate
//! effect would add:
//!
//! 1. [`valves`]: the valve states are reconstructed from the measured position, the
//!    reference, the PI gains, the known carrier and the delays (eqs. 1-3, `valve.rs`).
//! 2. [`smoothing`]: position and pressures are smoothed and differentiated by local
//!    quadratic least squares (a Savitzky-Golay filter that also takes non-uniform times).
//! 3. [`equation_error`]: the chamber flow residual `m_measured - m_valve` (eq. 7 solved for
//!    the mass flow, eq. 8 for the valve's share) and the force residual of eq. (9), away
//!    from valve transitions and end stops, are regressed on each candidate's terms
//!    ([`regression`]: least squares with heteroskedasticity- and autocorrelation-consistent
//!    standard errors, since smoothing correlates neighbouring samples).
//!
//! 4. [`shooting`]: multiple shooting, the model restarted from the measured state every
//!    `horizon` samples (about one carrier period) and scored on its short predictions:
//!    the score that compares the baseline with each candidate, smooth in the parameters
//!    because the predictions stay phase-locked to the measured PWM.
//!
//! 5. [`pipeline`]: the whole identification of `wrist identify --data` (issue 4 steps
//!    1-6): baseline calibration on the fit window, ranking by the residual, each candidate
//!    fitted with the baseline's parameters, scored on the validation window, decision;
//!    [`output`]: the report, plots and calibrated settings.
//!
//! Equation error gives, per candidate, a coefficient with its standard error: evidence to
//! rank the candidates and a start for the multiple-shooting fit. It is not conclusive on
//! its own: a line (tube) or a sagging supply also shows up there as an apparent leak to
//! the atmosphere, which the multiple-shooting score then rejects. Position-only data: equation error
//! needs the pressures; multiple shooting restarts x and v from the position and lets the
//! model carry the pressures over between restarts (the model as the observer);
//! [`estimate`] holds what that changes: the observer's warm-up left out of the fit, a
//! second start for the candidate fits, and the check that a named effect is the only one
//! the position supports. [`kalman`] is the state estimator with its covariance (an
//! extended Kalman filter of x, v and the pressures), an alternative observer for the
//! restarts and the estimated pressures of the plots.

pub mod axis_cache;
pub mod candidates;
pub mod cross_axis;
pub mod equation_error;
pub mod estimate;
pub mod experiment;
pub mod initial_pressures;
pub mod kalman;
pub mod names;
pub mod noise;
pub mod output;
pub mod pipeline;
pub mod records;
pub mod regression;
pub mod shooting;
pub mod signals;
pub mod smoothing;
pub mod valves;

/// What a record measures, which decides how much the position alone can tell: the
/// decision rule's effect-size floor, the forms that may be named and the lags that are
/// confused (`pipeline/decide.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Observation {
    /// The position and both chamber pressures of every measured axis.
    PositionAndPressures,
    /// The position alone on at least one measured axis (the paper's rig): the model
    /// carries the pressures between restarts.
    PositionOnly,
}

impl Observation {
    /// Whether the chamber pressures are measured.
    pub fn pressures(self) -> bool {
        self == Observation::PositionAndPressures
    }
}

/// The axes of `record` with a measured position, and whether all have pressures.
pub(crate) fn measured_axes(record: &crate::io::data::Record) -> (Vec<usize>, Observation) {
    let axes: Vec<usize> = (0..2)
        .filter(|&i| {
            record
                .column(&format!("{}.position", crate::variables::AXIS_NAMES[i]))
                .is_some()
        })
        .collect();
    let observation = if axes
        .iter()
        .all(|&i| equation_error::AxisSignals::from_record(record, i).is_some())
    {
        Observation::PositionAndPressures
    } else {
        Observation::PositionOnly
    };
    (axes, observation)
}
