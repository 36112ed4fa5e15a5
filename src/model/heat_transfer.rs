//! Heat exchange with the cylinder walls (effect `heat_transfer`, issue 4).
//!
//! The paper takes charging and discharging as adiabatic and reversible (section 2.2), so
//! eq. (7) carries the heat capacity ratio k. Real chambers exchange heat with their walls:
//! slow processes tend to the isothermal (exponent 1), fast ones to the adiabatic (k). The
//! classical reduced model replaces k in the energy balance by a polytropic exponent n with
//! 1 <= n <= k (E. Richer, Y. Hurmuzlu, "A high performance pneumatic force actuator system:
//! Part I - nonlinear mathematical model", ASME J. Dyn. Syst. Meas. Control 122(3), 2000,
//! which uses such coefficients between 1 and k for charging and discharging; J. F.
//! Carneiro, F. G. de Almeida, "Reduced-order thermodynamic models for servo-pneumatic
//! actuator chambers", Proc. IMechE Part I 220, 2006, compare it with a wall heat-flow model):
//!
//! ```text
//! dP/dt = -n P (dV/dt) / V + n R Ts m / V
//! ```
//!
//! The parameter `polytropic_exponent` is n; 0 means "not given": the paper's k. Being a
//! constant, it is folded into the chamber constants once per parameter set, so this effect
//! costs nothing in the right-hand side.

/// The exponent of eq. (7): `polytropic_exponent` when given (> 0), else the adiabatic `k`.
#[inline]
pub fn exponent(polytropic_exponent: f64, heat_capacity_ratio: f64) -> f64 {
    if polytropic_exponent > 0.0 {
        polytropic_exponent
    } else {
        heat_capacity_ratio
    }
}
