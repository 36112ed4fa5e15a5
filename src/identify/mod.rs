//! Identification: closes the loop between the model and measured data. Fits the paper's
//! model (the baseline) to data, analyses what it leaves in the residual, fits each
//! candidate effect with the baseline's parameters, scores it on data the fit never saw and
//! accepts one only when it clearly earns its place.
//!
//! - [`evidence`]: the decision rule: blocked out-of-sample comparisons with a t test.
//! - [`fit`]: nonlinear least squares (Levenberg-Marquardt, multi-start).
//! - [`residual`]: autocorrelation and whiteness, cross-correlation, spectrum, score test.
//! - [`report`]: the JSON report (`docs/formats.md` section 3) and the acceptance rule.
//! - [`friction_rig`]: the friction-rig experiment kind (`docs/formats.md` section 4).
//! - [`plots`]: PNG plots of a friction-rig identification.
//! - [`wrist`]: the wrist-record kind (`docs/formats.md` section 3): valve reconstruction,
//!   equation error, multiple shooting, baseline calibration, candidate fits, the pipeline.

pub mod evidence;
pub mod fit;
pub mod friction_rig;
pub mod report;
pub mod residual;
pub mod wrist;
