//! The library half of build-tools: what the tests, the benchmarks and the `survey` task
//! share.
//!
//! - [`fmu`]: the FMU packager (`build-tools fmu`), which the FMU tests call to build the
//!   FMUs they load; [`commands`]: the programs it runs.
//! - [`rig_generator`]: synthetic rig records from a wrist of higher fidelity than the
//!   model, with undeclared effects in forms other than the identification's candidates.
//! - [`survey`]: `wrist identify` on randomly drawn generator records, scored right /
//!   partial / missed / wrong per class.

pub mod commands;
pub mod error;
pub mod fmu;
pub mod rig_generator;
pub mod survey;
