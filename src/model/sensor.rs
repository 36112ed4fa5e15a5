//! The gap sensor's own dynamics (effect `sensor_lag`, issue 4).
//!
//! The paper feeds the measured position straight back (eq. 1 with x) and so assumes an
//! ideal sensor. An inductive gap sensor and its signal conditioning have a finite bandwidth;
//! the simplest model of that is a first-order low-pass with time constant tau_s between the
//! piston position x and the sensor reading x_s:
//!
//! ```text
//! dx_s/dt = (x - x_s) / tau_s
//! ```
//!
//! The PI controller (eq. 1) sees x_s, and a rig records x_s. `tau_s = 0` is the paper's
//! ideal sensor (x_s = x, no state used).
//!
//! The second-order form puts a filter stage x_f before it (an inductive sensor's own lag
//! and its conditioning's anti-alias filter, two real poles; an underdamped sensor has a
//! complex pair, which this form does not):
//!
//! ```text
//! dx_f/dt = (x - x_f) / tau_f        dx_s/dt = (x_f - x_s) / tau_s
//! ```

//!
//! Its reading is `scale x_s + offset` ([`Reading`]): a sensor whose gain or zero differs
//! from what the rig declares (a gap sensor's gain depends on its target's material; its
//! zero is set by hand). The controller closes the loop on the reading, so the piston
//! settles where the reading meets the reference, not at the reference.

use super::dual::Real;

/// The reading of the position sensor, m: `scale x_s + offset` of the position it senses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    pub scale: f64,
    pub offset: f64,
}

impl Reading {
    /// The reading of the sensed position `x`.
    #[inline]
    pub fn of<S: Real>(&self, x: S) -> S {
        x * self.scale + self.offset
    }

    /// The sensed position whose reading is `reading`.
    pub fn position(&self, reading: f64) -> f64 {
        (reading - self.offset) / self.scale
    }
}

/// Rate of the sensor reading `reading` following the position `x` with time constant
/// `time_constant` (> 0), m/s.
#[inline]
pub fn reading_rate<S: Real>(time_constant: f64, x: S, reading: S) -> S {
    (x - reading) / time_constant
}
