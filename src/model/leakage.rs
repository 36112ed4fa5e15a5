//! Seal leakage (effects `internal_leakage` and `external_leakage`, issue 4). Not in the
//! paper, whose chambers are sealed.
//!
//! Air leaks through the narrow gap a worn or imperfect seal leaves: across the piston seal
//! from one chamber to the other (internal), and past the rod seal and the fittings to the
//! atmosphere (external). Flow through such a gap is viscous (Hagen-Poiseuille flow in a thin
//! annulus, `q = pi d h^3 dp / (12 mu L)`), so the mass flow is linear in the pressure
//! difference once the density is taken at a mean pressure:
//!
//! ```text
//! m_internal = C_i (P1 - P2)          from chamber 1 to chamber 2
//! m_external = C_e (P - Patm)         from a chamber to the atmosphere
//! ```
//!
//! with the conductances C (kg/(s Pa)) as the parameters. This linear (laminar) leakage law
//! is the usual one in servo-pneumatic models that include leakage (see e.g. P. Beater,
//! *Pneumatic Drives*, Springer 2007). A leak through a short passage instead (a scored
//! seal, a loose fitting) flows as an orifice: eq. (8) with the leak's effective area
//! ([`orifice_flow`], the orifice form of both effects). A coefficient or area of 0 is the
//! paper's sealed chamber.

use super::dual::Real;
use super::orifice::OrificeLaw;

/// Orifice form. A leak through a short passage rather than a long thin gap (a scored
/// seal, a cracked piston, a loose fitting) is not viscous: its flow is that of an orifice,
/// eq. (8) with the leak's effective area, choked below the critical pressure ratio and
/// growing with the upstream pressure rather than with the difference. Mass flow (kg/s)
/// from `p_from` to `p_to` through such a leak of effective area `area` (m^2); zero, with no
/// evaluation of eq. (8), for a leak that is not there.
#[inline]
pub fn orifice_flow<S: Real>(law: &OrificeLaw, area: f64, p_from: S, p_to: S) -> S {
    if area > 0.0 {
        law.mass_flow(S::constant(area), p_from, p_to)
    } else {
        S::constant(0.0)
    }
}

/// Mass flow (kg/s) through a laminar leak of conductance `conductance` (kg/(s Pa)) from the
/// side at `p_from` to the side at `p_to`; negative when the flow goes the other way.
#[inline]
pub fn laminar_flow<S: Real>(conductance: f64, p_from: S, p_to: S) -> S {
    (p_from - p_to) * conductance
}
