//! Robustness of the FMUs as a co-simulation master drives them for hours (issue 6): several
//! instances in several threads, a long run at the Fig. 7 settings, many instantiate/free
//! cycles, and random call sequences through the C APIs of both FMI versions.
//!
//! Every test is bounded in time; the figures they measure are printed (`--nocapture`).
//!
//! A module per concern: `threads.rs`, `long_run.rs`, `memory.rs`, `fuzzing.rs`,
//! `sweep.rs`; the FMUs and the resident-set reading are shared here.

#[path = "../common/mod.rs"]
mod common;

use std::ffi::{c_char, c_int, c_uint, c_void};
use std::sync::OnceLock;
use std::time::Instant;

use common::fmi2::{self, Component, Fmu, OK};
use common::fmi3;
use vibratory_wrist::variables;

mod fuzzing;
mod long_run;
mod memory;
mod sweep;
mod threads;

fn fmu2() -> &'static Fmu {
    static FMU: OnceLock<Fmu> = OnceLock::new();
    FMU.get_or_init(|| fmi2::open(&common::fmus("robustness").0))
}

fn fmu3() -> &'static fmi3::Fmu {
    static FMU: OnceLock<fmi3::Fmu> = OnceLock::new();
    FMU.get_or_init(|| fmi3::open(&common::fmus("robustness").1))
}

/// Resident set size of this process, bytes (`/proc/self/statm`, field 2, in pages).
fn rss() -> usize {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap();
    let pages: usize = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}
