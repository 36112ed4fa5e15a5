//! The physics of the paper, and nothing else: no FMI, no files, no command line.
//!
//! One file per physical part, each citing the equation it implements.

pub mod axis;
pub mod chamber;
pub mod controller;
pub mod friction;
pub mod orifice;
pub mod params;
pub mod piston;
pub mod pwm;
pub mod units;
pub mod valve;
pub mod wrist;

pub use axis::{AxisInput, AxisSignals};
pub use params::{AxisParams, FrictionRow, Gas, WristParams};
pub use wrist::{Inputs, Wrist, WristState};
