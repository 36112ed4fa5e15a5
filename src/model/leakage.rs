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
//! with the conductances C (kg/(s Pa)) as the parameters. This linear (laminar) leakage law is
//! the usual one in servo-pneumatic models that include leakage (see e.g. P. Beater,
//! *Pneumatic Drives*, Springer 2007). A coefficient of 0 is the paper's sealed
//! chamber.

/// Mass flow (kg/s) through a laminar leak of conductance `conductance` (kg/(s Pa)) from the
/// side at `p_from` to the side at `p_to`; negative when the flow goes the other way.
#[inline]
pub fn laminar_flow(conductance: f64, p_from: f64, p_to: f64) -> f64 {
    conductance * (p_from - p_to)
}
