//! The PI controller of eq. (1):
//! `u = Kp Ks (xd - x) + (Ki / tau_i) * integral_0^t Ks (xd - x) dt`.
//! The integral `I = integral Ks (xd - x) dt` (V s) is a continuous state of the axis.

use super::dual::Real;

/// Gains of eq. (1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiController {
    pub kp: f64,
    pub ki: f64,
    /// Integral time constant tau_i, s.
    pub tau_i: f64,
    /// Gap sensor gain Ks, V/m.
    pub sensor_gain: f64,
}

impl PiController {
    /// Control input u (V) for reference `xd`, position `x` and integral state `integral`.
    #[inline]
    pub fn output(&self, xd: f64, x: f64, integral: f64) -> f64 {
        self.kp * self.sensor_gain * (xd - x) + self.ki / self.tau_i * integral
    }

    /// Time derivative of the integral state, `Ks (xd - x)`.
    #[inline]
    pub fn integral_rate<S: Real>(&self, xd: S, x: S) -> S {
        (xd - x) * self.sensor_gain
    }
}
