//! Helpers shared by the integration tests.

pub mod rig_generator;
