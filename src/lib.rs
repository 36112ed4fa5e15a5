//! The PWM-controlled pneumatic vibratory wrist for robotic assembly.
//!
//! - [`model`]: the physics of the paper (eqs. 1-9, Fig. 4), nothing else.
//! - [`solver`]: the integrators.
//! - [`simulation`]: inputs -> model -> solver -> outputs.
//! - [`io`]: rig settings, data and output files.
//! - [`variables`]: the one table of every parameter, input and output.

pub mod io;
pub mod model;
pub mod simulation;
pub mod solver;
pub mod variables;
