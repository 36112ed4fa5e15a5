//! The identification: the synthetic rig generator, equation error, `wrist identify --data` on one and several records, and `--friction-rig` on measured data.
//! One test binary, a module per file.

#[path = "../common/mod.rs"]
mod common;
mod identify_friction_rig;
mod identify_wrist;
mod identify_wrist_data;
mod identify_wrist_length;
mod identify_wrist_observer;
mod identify_wrist_pressures;
mod identify_wrist_records;
mod identify_wrist_settings;
mod rig_generator;
