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
//! constant, it is folded into the chamber constants once per parameter set, so this form
//! costs nothing in the right-hand side.
//!
//! Charging/discharging form: Richer & Hurmuzlu give the air let in and the air let out
//! coefficients of their own (filling is fast and near adiabatic, exhausting slower and
//! nearer isothermal), the volume work keeping n:
//!
//! ```text
//! dP/dt = -n P (dV/dt) / V + n_m R Ts m / V,   n_m = n_c (m > 0) or n_d (m < 0)
//! ```
//!
//! with `charging_exponent` n_c and `discharging_exponent` n_d (0: n), taken on the
//! chamber's net flow m as in their model ([`flow_coefficient`]). The third form, wall heat
//! flow with a chamber temperature state, is [`wall_rates`].

use super::dual::Real;

/// The exponent of eq. (7): `polytropic_exponent` when given (> 0), else the adiabatic `k`.
#[inline]
pub fn exponent(polytropic_exponent: f64, heat_capacity_ratio: f64) -> f64 {
    if polytropic_exponent > 0.0 {
        polytropic_exponent
    } else {
        heat_capacity_ratio
    }
}

/// `n_m R Ts` of the charging/discharging form for a chamber's net inflow `mass_flow`:
/// `flow_r_ts[0]` (charging) for an inflow, `flow_r_ts[1]` (discharging) for an outflow.
/// Continuous in the pressure rate, whose flow term is 0 where the choice changes.
#[inline]
pub fn flow_coefficient<S: Real>(flow_r_ts: [f64; 2], mass_flow: S) -> f64 {
    if mass_flow.value() > 0.0 {
        flow_r_ts[0]
    } else {
        flow_r_ts[1]
    }
}

/// The third form of the effect: wall heat flow (`wall_heat_conductance`, W/K). The chamber
/// air gets a temperature T of its own (a state), exchanges `h A (Ts - T)` with the walls
/// (taken at Ts), receives inflow at Ts and loses outflow at T (first law for an open
/// volume of ideal gas; the net flow decides the direction, an approximation when leaks and
/// valve flows oppose each other). This is the chamber model Carneiro & de Almeida compare
/// the polytropic one with:
///
/// ```text
/// dP/dt = (k R T_flow m + (k - 1) hA (Ts - T) - k P dV/dt) / V,  T_flow = Ts (m > 0) or T
/// dT/dt = T (dP/dt / P + (dV/dt) / V - m / M),                   M = P V / (R T)
/// ```
///
/// With hA = 0 and T = Ts this is eq. (7). Returns `(dP/dt, dT/dt)`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn wall_rates<S: Real>(
    k: f64,
    gas_constant: f64,
    wall_temperature: f64,
    conductance: f64,
    pressure: S,
    temperature: S,
    volume: S,
    volume_rate: S,
    mass_flow: S,
) -> (S, S) {
    let carried = if mass_flow.value() > 0.0 {
        S::constant(wall_temperature)
    } else {
        temperature
    };
    let heat = (S::constant(wall_temperature) - temperature) * conductance;
    let dp = (carried * (k * gas_constant) * mass_flow + heat * (k - 1.0)
        - pressure * k * volume_rate)
        / volume;
    let mass = pressure * volume / (temperature * gas_constant);
    let dt = temperature * (dp / pressure + volume_rate / volume - mass_flow / mass);
    (dp, dt)
}
