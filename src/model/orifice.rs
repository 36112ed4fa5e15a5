//! Orifice flow, eq. (8) of the paper, in SI.
//!
//! The paper writes the *weight* flow W (kgf/s) as
//! `W = 1.532 Ae Pu/sqrt(Ts) (Pd/Pu)^(1/k) sqrt(1 - (Pd/Pu)^((k-1)/k))` for Pd/Pu >= 0.528 and
//! `W = 0.3965 Ae Pu/sqrt(Ts)` below, with Ae in cm^2 and P in kgf/cm^2. Those constants are
//! `sqrt(2 g^2 k / (R (k-1)))` and the subsonic branch evaluated at the critical ratio, for
//! R in kgf m/(kg K). Here the flow is the *mass* flow (kg/s) with SI Ae and P, so the constants
//! are `sqrt(2k / (R (k-1)))` and its value at the critical ratio; the paper's constants come
//! back by multiplying with `g * 1e-4 * 98066.5 / g = 9.80665` (tested in `tests/model/paper_equations.rs`).

use super::params::Gas;

/// Constants of eq. (8) for one gas, computed once per parameter set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrificeLaw {
    /// `sqrt(2k / (R (k-1)))`, the subsonic coefficient (the paper's 1.532 in SI).
    pub subsonic: f64,
    /// Flow coefficient of the choked branch (the paper's 0.3965 in SI).
    pub choked: f64,
    /// Critical pressure ratio `(2/(k+1))^(k/(k-1))`, 0.528 for k = 1.4.
    pub critical_ratio: f64,
    inv_k: f64,
    inv_sqrt_ts: f64,
}

impl OrificeLaw {
    pub fn new(gas: &Gas) -> Self {
        let k = gas.heat_capacity_ratio;
        let subsonic = (2.0 * k / (gas.gas_constant * (k - 1.0))).sqrt();
        let critical_ratio = (2.0 / (k + 1.0)).powf(k / (k - 1.0));
        // The choked coefficient is the subsonic branch at the critical ratio, so the two
        // branches of eq. (8) meet exactly (the paper rounds both to four digits).
        let choked = subsonic * subsonic_shape(critical_ratio, 1.0 / k);
        Self {
            subsonic,
            choked,
            critical_ratio,
            inv_k: 1.0 / k,
            inv_sqrt_ts: 1.0 / gas.supply_temperature.sqrt(),
        }
    }

    /// Mass flow (kg/s) through an orifice of effective area `ae` (m^2) from `p_a` to `p_b`
    /// (Pa absolute), eq. (8). Negative when `p_b > p_a`: the flow reverses, with the roles of
    /// upstream and downstream swapped (back-flow). Both sides are taken at the stagnation
    /// temperature Ts, as the paper does.
    #[inline]
    pub fn mass_flow(&self, ae: f64, p_a: f64, p_b: f64) -> f64 {
        if p_a >= p_b {
            self.forward_flow(ae, p_a, p_b)
        } else {
            -self.forward_flow(ae, p_b, p_a)
        }
    }

    /// Eq. (8) for `pu >= pd`.
    #[inline]
    fn forward_flow(&self, ae: f64, pu: f64, pd: f64) -> f64 {
        if pu <= 0.0 {
            return 0.0;
        }
        let ratio = pd / pu;
        let coefficient = if ratio < self.critical_ratio {
            self.choked
        } else {
            self.subsonic * subsonic_shape(ratio, self.inv_k)
        };
        coefficient * ae * pu * self.inv_sqrt_ts
    }
}

/// `r^(1/k) sqrt(1 - r^((k-1)/k))` with one `ln` and one `exp`: `r^((k-1)/k) = r / r^(1/k)`.
#[inline]
fn subsonic_shape(ratio: f64, inv_k: f64) -> f64 {
    let r_inv_k = (ratio.ln() * inv_k).exp();
    let r_km1_k = ratio / r_inv_k;
    r_inv_k * (1.0 - r_km1_k).max(0.0).sqrt()
}
