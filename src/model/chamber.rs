//! Chamber pressure, eq. (7): adiabatic, reversible charging and discharging of a chamber
//! whose volume the piston changes.
//!
//! `dP/dt = -k (dV/dt) P / V + k R Ts m / V` with `V = V0 + A x` for chamber 1 and
//! `V = V0 - A x` for chamber 2 (the paper's weight flow W/g is the mass flow m here).
//! As in the paper, the inflowing and the outflowing air both carry the stagnation
//! temperature Ts (one temperature for the energy term, whatever the flow direction).

use super::dual::Real;

/// Volume of a chamber (m^3) at piston position `x`, with `side` +1 for chamber 1 and -1 for
/// chamber 2 (eq. 7's `V0 +- A x`).
#[inline]
pub fn volume<S: Real>(dead_volume: f64, piston_area: f64, side: f64, x: S) -> S {
    x * (side * piston_area) + dead_volume
}

/// Eq. (7): rate of change of the chamber pressure (Pa/s).
///
/// `k_r_ts` is `k R Ts` (precomputed), `k` the heat capacity ratio, `volume` and
/// `volume_rate` the chamber volume and its time derivative, `mass_flow` the net mass flow
/// into the chamber.
#[inline]
pub fn pressure_rate<S: Real>(
    k: f64,
    k_r_ts: f64,
    pressure: S,
    volume: S,
    volume_rate: S,
    mass_flow: S,
) -> S {
    (mass_flow * k_r_ts - pressure * k * volume_rate) / volume
}
