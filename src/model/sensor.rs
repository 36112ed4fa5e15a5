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

/// Rate of the sensor reading `reading` following the position `x` with time constant
/// `time_constant` (> 0), m/s.
#[inline]
pub fn reading_rate(time_constant: f64, x: f64, reading: f64) -> f64 {
    (x - reading) / time_constant
}
