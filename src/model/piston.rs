//! Piston mechanics, eq. (9): `M a = A (P1 - P2) - B v - Fr + Fl`, with the end stops of the
//! stroke and a stick mode for static friction.
//!
//! Stick/slip is a discrete mode, not a steep friction curve, so the stick band neither
//! chatters (no stiff friction slope for the integrator to resolve) nor drifts (a stuck
//! piston has exactly v = 0 and dx/dt = 0):
//! - slip -> stick when the velocity passes through zero while the driving force
//!   `A (P1 - P2) + Fl` is within the breakaway force `Fcoul + Fstic`;
//! - stick -> slip when the driving force exceeds the breakaway force (and, at an end stop,
//!   points away from the stop);
//! - reaching an end stop (|x| = stroke / 2) is a fully inelastic impact: v = 0, stuck.

use super::dual::Real;
use super::friction::FrictionLaw;

/// Whether the piston slides or is held (by static friction or an end stop).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Mode {
    #[default]
    Slip,
    Stick,
}

/// The mechanical constants of one axis, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piston {
    pub mass: f64,
    pub area: f64,
    pub viscous: f64,
    /// Half the stroke: the end stops sit at +-`half_stroke`.
    pub half_stroke: f64,
    pub friction: FrictionLaw,
}

impl Piston {
    /// Driving force `A (P1 - P2) + Fl` of eq. (9), N.
    #[inline]
    pub fn drive<S: Real>(&self, p1: S, p2: S, load: S) -> S {
        (p1 - p2) * self.area + load
    }

    /// Acceleration of eq. (9) in slip mode.
    #[inline]
    pub fn acceleration(&self, v: f64, drive: f64) -> f64 {
        (drive - self.viscous * v - self.friction.sliding_force(v, drive)) / self.mass
    }

    /// Whether a stuck piston at `x` breaks loose under `drive`.
    pub fn breaks_loose(&self, x: f64, drive: f64) -> bool {
        if drive.abs() <= self.friction.breakaway() {
            return false;
        }
        // At an end stop only a force pulling away from the stop frees the piston.
        let pressed_into_stop =
            (x >= self.half_stroke && drive > 0.0) || (x <= -self.half_stroke && drive < 0.0);
        !pressed_into_stop
    }

    /// Whether a sliding piston whose velocity went from `v_before` to `v_after` comes to
    /// rest: the velocity passed through zero and static friction can hold the drive.
    pub fn sticks(&self, v_before: f64, v_after: f64, drive: f64) -> bool {
        v_before * v_after <= 0.0 && drive.abs() <= self.friction.breakaway()
    }
}
