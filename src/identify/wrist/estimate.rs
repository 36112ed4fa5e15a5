//! Position-only records (issue 4: "position-only data needs output error with a state
//! estimate"): what the identification does differently when no chamber pressure is
//! measured.
//!
//! The state estimate is the model itself run as an observer of the pressures
//! ([`super::shooting`]): x and v held to the measured motion, the chamber pressures free.
//! Two consequences for the fit, both here:
//!
//! - the observer starts from the rig's initial pressures, so the fit window leaves out its
//!   warm-up ([`super::pipeline::OBSERVER_WARM_UP`]);
//! - the calibrated baseline has already traded its friction against whatever the paper's
//!   model lacks (a leak looks like more damping and less Coulomb friction through the
//!   position), and with no equation error to start a candidate elsewhere, the
//!   Levenberg-Marquardt run of a candidate from that baseline stays in its basin. The
//!   second start is the rig's own friction ([`rig_starts`]).

use super::candidates::LIBRARY;
use crate::identify::report::Values;
use crate::model::WristParams;
use crate::variables;

/// Second start of every candidate's fit on a position-only record: the calibrated
/// baseline parameters `names` at the rig's values (the candidate's strength as the first
/// start has it), by effect.
pub fn rig_starts(
    rig: &WristParams,
    names: &[String],
) -> std::collections::BTreeMap<&'static str, Values> {
    let values: Values = names
        .iter()
        .filter_map(|n| {
            let v = variables::parameter(rig, n)?;
            Some((n.clone(), v))
        })
        .collect();
    LIBRARY.iter().map(|c| (c.effect, values.clone())).collect()
}

/// Pairs of candidates that the position alone may not tell apart: a first-order spool
/// (`valve_dynamics`) and a first-order sensor (`sensor_lag`) each add one lag inside the
/// position loop, one in the forward path, one in the feedback path, and linearised the
/// closed loop from the reference to the recorded position is the same with either. Only
/// the loop's nonlinear parts (the PWM switching, the friction) tell them apart. On the
/// synthetic records a ramped valve gave sensor_lag 52 % and the first-order spool 14 %
/// lower validation errors: the ranking of one form of each says little. So from the
/// position alone, when one is best and a form of its partner lowers the validation error
/// at all, the record names neither, and every form of the partner is fitted
/// (refinements included) for the report (`pipeline/decide.rs`, `untried_forms`). A
/// second-order sensor: sensor_lag 91.2 %, the valve's delays form 91.3 %; a regulator's
/// sag on a survey record: the first-order spool 36.8 %, sensor_lag 6.6 %, the true
/// effect's refill-orifice form 21.1 % (held to "significantly worse", the spool was named).
pub const POSITION_ALIASES: [(&str, &str); 1] = [("sensor_lag", "valve_dynamics")];

/// The lags in the position loop: a line between valve and chamber (`tube_dynamics`) is a
/// third, in the forward path where the spool's is. From the position alone, when one of
/// them is best, every form of the others is fitted before the decision, so that each
/// stands as a rival by its best form (on a survey record of a four-segment line and a
/// tilt, from the position alone, `sensor_lag` was named beside the load in a round that
/// never fitted the line). The line's lumped form is not fitted as poorly as the spool's
/// and the sensor's forms are to each other's records, so it is held to the ordinary
/// rival test ("not significantly worse"), not to [`POSITION_ALIASES`]' "lower at all".
pub const POSITION_LAGS: [&str; 3] = ["sensor_lag", "valve_dynamics", "tube_dynamics"];
