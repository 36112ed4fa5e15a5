//! The FMUs as importers see them: the generated model descriptions, the FMI 2.0 and 3.0 C APIs, and independent masters.
//! One test binary, a module per file.

#[path = "../common/mod.rs"]
mod common;
mod directional;
mod fmi2_c_api;
mod fmi3_c_api;
mod fmu_importers;
mod model_description;
mod state_walk;
