//! The air supply (effect `supply_dynamics`, issue 4).
//!
//! The paper takes the supply pressure Ps as constant (Table 1: "regulated by an air
//! regulator") and names the supply's dynamics as the likely cause of the difference
//! between Fig. 7.1 and Fig. 7.2 ("un-modeled dynamics e.g. that of the air supply").
//! With the effect on, the valves of both axes draw from one finite volume V_s behind the
//! regulator, which refills it through an effective orifice A_r from the regulated pressure
//! Ps (eq. 8 again):
//!
//! ```text
//! dP_sup/dt = n R Ts (m_regulator - sum m_valves) / V_s     (eq. 7, rigid volume)
//! m_regulator = W(A_r, Ps, P_sup)                           (eq. 8)
//! ```
//!
//! The valves see P_sup instead of Ps. `supply_volume = 0` is the paper's ideal supply.
//!
//! The pressure-regulator form replaces the fixed orifice by a regulator's droop
//! characteristic, a delivery proportional to the pressure error (a proportional
//! regulator; a relieving one vents in proportion when P_sup exceeds its set point):
//!
//! ```text
//! m_regulator = W(A_r, Ps, P_sup) + G_r (Ps - P_sup)           (A_r = 0 in this form)
//! ```

use super::dual::Real;
use super::orifice::OrificeLaw;

/// The supply volume and its regulator orifice, precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Supply {
    /// Ps, the regulated pressure upstream of the regulator orifice, Pa.
    pub regulated_pressure: f64,
    /// V_s, m^3 (0: ideal supply).
    pub volume: f64,
    /// A_r, m^2.
    pub orifice_area: f64,
    /// G_r, kg/(s Pa).
    pub regulator_conductance: f64,
    /// `k R Ts / V_s` (0 when the supply is ideal).
    gain: f64,
    orifice: OrificeLaw,
}

impl Supply {
    pub fn new(
        regulated_pressure: f64,
        volume: f64,
        orifice_area: f64,
        regulator_conductance: f64,
        k_r_ts: f64,
        orifice: OrificeLaw,
    ) -> Self {
        Self {
            regulated_pressure,
            volume,
            orifice_area,
            regulator_conductance,
            gain: if volume > 0.0 { k_r_ts / volume } else { 0.0 },
            orifice,
        }
    }

    /// Whether the supply has a finite volume (the effect is on).
    #[inline]
    pub fn is_dynamic(&self) -> bool {
        self.volume > 0.0
    }

    /// Rate of the supply pressure `p` when the valves draw `drawn` kg/s, Pa/s.
    #[inline]
    pub fn pressure_rate<S: Real>(&self, p: S, drawn: S) -> S {
        let regulated = S::constant(self.regulated_pressure);
        let refill = self
            .orifice
            .mass_flow(S::constant(self.orifice_area), regulated, p)
            + (regulated - p) * self.regulator_conductance;
        (refill - drawn) * self.gain
    }
}
