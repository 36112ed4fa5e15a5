//! The physics of the paper, and nothing else: no FMI, no files, no command line.
//!
//! One file per physical part, each citing the equation it implements.

pub mod axis;
pub mod chamber;
pub mod controller;
pub mod dual;
pub mod effects;
pub mod friction;
pub mod gas;
pub mod heat_transfer;
pub mod leakage;
pub mod load;
pub mod orifice;
pub mod params;
pub mod piston;
pub mod pwm;
pub mod sensor;
pub mod spool;
pub mod supply;
pub mod tube;
pub mod units;
pub mod valve;
pub mod wrist;

pub use axis::{AxisInput, AxisSignals};
pub use params::{AxisParams, FrictionRow, Gas, WristParams};
pub use wrist::{Inputs, Wrist, WristState};
