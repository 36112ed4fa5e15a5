//! Fig. 7: both axes at once, x at 14 Hz (2.15 kg, Ae = 5.089e-4 cm^2) and y at 16 Hz
//! (1.7 kg, Ae = 8.461e-4 cm^2), the defaults of `WristParams`: time responses and the
//! x-y trajectory.

use super::signal::{bounding_box_coverage, dominant_frequency};
use crate::model::Inputs;
use crate::simulation::{simulate, Configuration, Trajectory};
use crate::solver::OutOfDomain;

/// Simulated time, s (the span of Fig. 7).
pub const DURATION: f64 = 2.0;
/// Output interval, s.
pub const INTERVAL: f64 = 0.2e-3;
/// Start of the settled part used for spectra and coverage, s.
pub const SETTLED_FROM: f64 = 0.5;
/// Cells per side of the grid the coverage is counted on.
pub const COVERAGE_GRID: usize = 40;

/// Figures of a Fig. 7 run.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Dominant spectral line of each axis' position, Hz.
    pub dominant_frequency: [f64; 2],
    /// Peak-to-peak of each axis' position over the settled part, m.
    pub peak_to_peak: [f64; 2],
    /// Fraction of the bounding box of the settled x-y path that the path visits.
    pub coverage: f64,
}

/// Runs Fig. 7 for a configuration (the paper's by default).
pub fn run(c: &Configuration) -> Result<Trajectory, OutOfDomain> {
    simulate(c.params, c.solver, &Inputs::default(), DURATION, INTERVAL)
}

/// Spectral lines, amplitudes and coverage of the settled part of a run.
pub fn summarize(trajectory: &Trajectory) -> Summary {
    let start = trajectory.times.partition_point(|&t| t < SETTLED_FROM);
    let dt = trajectory.times[1] - trajectory.times[0];
    let settled = |axis| trajectory.signal(axis, |o| o.position)[start..].to_vec();
    let (x, y) = (settled(0), settled(1));
    let pp = |v: &[f64]| {
        v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - v.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    Summary {
        dominant_frequency: [
            dominant_frequency(&x, dt, 1.0, 50.0, 0.05),
            dominant_frequency(&y, dt, 1.0, 50.0, 0.05),
        ],
        peak_to_peak: [pp(&x), pp(&y)],
        coverage: bounding_box_coverage(&x, &y, COVERAGE_GRID),
    }
}
