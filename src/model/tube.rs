//! The line between a valve and its chamber (effect `tube_dynamics`, issue 4).
//!
//! The paper lumps the pipe volume into V0 ("cylinder volume including the air pipe
//! volume", section 3), so a valve acts on the chamber at once. A real line delays and
//! smooths the pressure wave and stores air of its own (Richer & Hurmuzlu 2000, Part I,
//! model the tube by a delay L/c and an attenuation). The lumped model here is one line
//! volume V_t at pressure P_t between the valve and the chamber, connected to the chamber
//! through the line's viscous resistance:
//!
//! ```text
//! dP_t/dt = n R Ts (m_valve - m_line) / V_t           (eq. 7 with a rigid volume)
//! m_line  = G (P_t - P)                               (into the chamber)
//! G       = V_t / (n R Ts tau_t)
//! ```
//!
//! The parameters are the line volume V_t (`tube_volume`, taken out of V0 so that the total
//! volume stays the paper's) and the line time constant tau_t (`tube_time_constant`, the
//! RC time of the line volume against its resistance: it plays the part of the delay).
//! `tube_volume = 0` is the paper's lumped volume.

use super::dual::Real;

/// Line constants of one axis, precomputed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Line {
    /// V_t, m^3.
    pub volume: f64,
    /// G, kg/(s Pa).
    pub conductance: f64,
}

impl Line {
    /// The line of volume `volume` and time constant `time_constant` for the gas constant
    /// product `n_r_ts = n R Ts`.
    pub fn new(volume: f64, time_constant: f64, n_r_ts: f64) -> Self {
        Self {
            volume,
            conductance: volume / (n_r_ts * time_constant),
        }
    }

    /// Mass flow from the line at `p_line` into the chamber at `p_chamber`, kg/s.
    #[inline]
    pub fn flow<S: Real>(&self, p_line: S, p_chamber: S) -> S {
        (p_line - p_chamber) * self.conductance
    }
}
