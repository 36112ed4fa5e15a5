//! The PWM-controlled pneumatic vibratory wrist for robotic assembly.
//!
//! - [`model`]: the physics of the paper (eqs. 1-9, Fig. 4), nothing else.
//! - [`solver`]: the integrators.
//! - [`simulation`]: inputs -> model -> solver -> outputs.
//! - [`io`]: rig settings, data and output files.
//! - [`identify`]: residual analysis, candidate effects, fitting, reports.
//! - [`plot`]: PNG plots (feature `cli`).
//! - [`search`]: the search for a chamferless hole: time-to-find, probability, coverage.
//! - [`cli`]: the `wrist` command (feature `cli`, on by default; the FMUs are built
//!   without it).
//! - [`variables`]: the one table of every parameter, input and output.
//! - [`fmi`]: one FMU instance without the C ABI, the model description, state snapshots.
//! - [`fmi2`], [`fmi3`]: the C ABI of FMI 2.0 and FMI 3.0 (the only `unsafe` code, with
//!   [`ffi`]).

#[cfg(feature = "cli")]
pub mod cli;
pub mod dft;
pub mod ffi;
pub mod fmi;
pub mod fmi2;
pub mod fmi3;
pub mod identify;
pub mod io;
pub mod model;
#[cfg(feature = "cli")]
pub mod plot;
pub mod search;
pub mod simulation;
pub mod solver;
pub mod studies;
pub mod variables;
