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

/// Rate of the spool opening `opening` towards the delayed valve state `open`, 1/s.
#[inline]
pub fn opening_rate(time_constant: f64, open: bool, opening: f64) -> f64 {
    (f64::from(u8::from(open)) - opening) / time_constant
}
