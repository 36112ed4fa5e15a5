//! Spool travel of the 3-way solenoid valve (effect `valve_dynamics`, issue 4).
//!
//! The paper's valve (`valve.rs`) switches its orifice fully, a pure delay after the command
//! ("Solenoid Valve Model"). A real spool takes time to travel: while it moves, the supply
//! port opens gradually and the exhaust port closes gradually. The simplest reduction of a
//! spool's mass-spring-solenoid dynamics (modelled in full by E. Richer, Y. Hurmuzlu, ASME J.
//! Dyn. Syst. Meas. Control 122(3), 2000, Part I) is a first-order lag of the spool position.
//! With the opening xi in [0, 1]:
//!
//! ```text
//! dxi/dt = (s - xi) / tau_v        s = 1 after the (delayed) switch to on, 0 after off
//! supply path area  = xi Ae        exhaust path area = (1 - xi) Ae
//! ```
//!
//! so the delays of Table 1 keep their meaning (dead time before the spool starts), and
//! tau_v adds the travel. `tau_v = 0` is the paper's instantaneous switch.
//!
//! The opening/closing form gives the travel back to closed a time constant of its own:
//! the solenoid's force opens the spool, its return spring closes it against the friction
//! and the chamber air, and data sheets give different switching times for the two
//! (tau_v while s = 1, tau_c while s = 0).

use super::dual::Real;

/// Rate of the spool opening `opening` towards the delayed valve state `open`, 1/s: with
/// the opening's time constant `opening_time` while the valve is on, the closing's
/// `closing_time` while it is off.
#[inline]
pub fn opening_rate<S: Real>(opening_time: f64, closing_time: f64, open: bool, opening: S) -> S {
    if open {
        (S::constant(1.0) - opening) / opening_time
    } else {
        -opening / closing_time
    }
}
