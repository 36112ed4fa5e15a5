//! What the baseline calibrates and within which bounds: the Fig. 4 friction of each
//! measured axis, and the rig settings that are uncertain (step 1, `calibrate.rs`; the
//! candidates' starts, `starts.rs`, keep to the same bounds).

/// The baseline parameters calibrated on each measured axis.
pub const CALIBRATED: [&str; 3] = ["coulomb_friction", "stiction_friction", "viscous_friction"];

/// Rig settings a rig may not match as declared, with the relative uncertainty each is
/// taken to have unless the rig TOML's `[uncertainty]` table says otherwise: the flow
/// control valve's effective orifice area (a needle valve set by hand and read off a scale;
/// +-10 %). Table 1's valve delays, the sensor gain, the position sensor's scale and
/// offset, the supply pressure and the moving masses are taken as declared by default
/// (docs/identification.md says why): a user who doubts them declares an uncertainty and
/// they are calibrated too. A setting calibrated outside its uncertainty is reported as
/// such, never as an effect (`Identification::settings`).
pub const DEFAULT_UNCERTAINTY: [(&str, f64); 1] = [("orifice_area", 0.10)];

/// How far beyond its declared uncertainty a setting may be calibrated to explain a record
/// no effect explains better, in units of the uncertainty. The baseline and every
/// candidate calibrate the settings within their uncertainty (a setting free over a wider
/// range stands in for the effects that act on the same flows: an orifice area at 0.8
/// of declared took a line's restriction and most of a leak); when the baseline leaves a
/// setting at the edge of its uncertainty, the settings are calibrated again within this
/// many uncertainties, and that model (no effect, settings off) is a rival every effect
/// must beat significantly (`settings_rival`). When the rival explains the record as well
/// as the first effect named, the selection runs again with the rival as its baseline, so
/// that a setting that is off and an effect can both be found.
pub const SETTING_REACH: f64 = 3.0;

/// The calibrated baseline parameters stay within these factors of the rig's values: Fig. 4
/// measured the friction on this rig, so a factor 2 either way is generous for another
/// unit, and unbounded the friction and viscous coefficients trade against an undeclared
/// load or leak (a Coulomb level of 0 and a viscous one 8 times the paper's on a tilted
/// record), which the candidate fits then cannot undo.
pub(super) const BOUND_LOW: f64 = 0.5;
pub(super) const BOUND_HIGH: f64 = 2.0;
