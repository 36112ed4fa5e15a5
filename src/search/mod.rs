//! The search for a chamferless hole: from the wrist's vibration to the time it takes to
//! find the hole (the use the paper's conclusion (2) points to).
//!
//! # Model and sign convention
//! The wrist starts at rest at its reference (0, 0) and vibrates; its (x, y) position is
//! p(t), with p(0) = 0. The peg tip rides on the wrist, so relative to the wrist frame it
//! is at p(t). The hole's centre is unknown: the initial position error e0 is the tip's
//! position relative to the hole centre at t = 0. So at time t the tip is at p(t) + e0
//! relative to the hole centre, and the hole is found at the first t with
//! `|p(t) + e0| <= c` (c the radial clearance): the moment the peg's axis comes within the
//! clearance, the insertion force pushes it in. Equivalently the hole centre sits at -e0 in
//! the wrist frame and is found when the path comes within c of -e0. The code keeps this
//! one convention: [`times_to_find`] takes offsets e0 and queries the path at -e0.
//!
//! While searching, the peg slides on the surface and friction mu F_i opposes the motion
//! ([`surface`]); this slows the vibration but does not depend on e0, so one path serves
//! every offset.
//!
//! # Figures
//! For offsets uniform on the disc |e0| <= R (Monte Carlo, seeded):
//! - probability of finding the hole within the duration S, with its Wilson interval;
//! - median and 90th percentile of the time-to-find with distribution-free intervals (a
//!   trial that never finds the hole counts as +infinity, so a quantile is "not reached"
//!   when fewer than that fraction of the trials find it);
//! - coverage: the fraction of the disc's area within c of the path over [0, S], counted on
//!   a deterministic grid. Coverage is the probability the Monte Carlo estimates (the disc
//!   is symmetric, so e0 and -e0 are alike), computed without random numbers.

pub mod design;
pub mod geometry;
pub mod offsets;
pub mod statistics;
pub mod surface;

use serde::Serialize;

pub use geometry::{HitIndex, Point, SampledPath};
pub use statistics::QuantileEstimate;
pub use surface::{search_path, SurfaceFriction};

/// Time-to-find of each offset e0 (s), `None` when the hole is not found on the path.
/// The hole of offset e0 is at -e0 in the wrist frame (see the module docs).
pub fn times_to_find(path: &SampledPath, offsets: &[Point], clearance: f64) -> Vec<Option<f64>> {
    let index = HitIndex::new(path, clearance);
    let holes: Vec<Point> = offsets.iter().map(|e| [-e[0], -e[1]]).collect();
    index.first_hits(&holes)
}

/// Monte-Carlo figures of a set of times-to-find.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Summary {
    pub trials: usize,
    pub found: usize,
    /// Fraction of the trials that found the hole, 0..1.
    pub probability: f64,
    /// 95 % Wilson interval of the probability.
    pub probability_ci: [f64; 2],
    /// Median time-to-find, s; None when fewer than half the trials find the hole.
    pub median_time_s: Option<f64>,
    /// 95 % distribution-free interval of the median; an end is None when unbounded.
    pub median_time_ci: [Option<f64>; 2],
    /// 90th percentile of the time-to-find, s; None when fewer than 90 % find the hole.
    pub p90_time_s: Option<f64>,
    pub p90_time_ci: [Option<f64>; 2],
}

/// Probability, median and p90 with their intervals (`times` not empty).
pub fn summarise(times: &[Option<f64>]) -> Summary {
    assert!(!times.is_empty(), "need at least one trial");
    let mut sorted: Vec<f64> = times.iter().map(|t| t.unwrap_or(f64::INFINITY)).collect();
    sorted.sort_by(f64::total_cmp);
    let found = times.iter().filter(|t| t.is_some()).count();
    let median = statistics::quantile(&sorted, 0.5);
    let p90 = statistics::quantile(&sorted, 0.9);
    Summary {
        trials: times.len(),
        found,
        probability: found as f64 / times.len() as f64,
        probability_ci: statistics::wilson_interval(found, times.len()),
        median_time_s: median.value,
        median_time_ci: median.interval,
        p90_time_s: p90.value,
        p90_time_ci: p90.interval,
    }
}

/// Cells per radius of the coverage grid for clearance `c` and error radius `r`: a quarter
/// of the clearance per cell, between 100 and 600 per radius (at most about 1.1 million
/// points).
pub fn coverage_resolution(clearance: f64, error_radius: f64) -> usize {
    ((4.0 * error_radius / clearance.max(f64::MIN_POSITIVE)).ceil() as usize).clamp(100, 600)
}

/// The coverage grid: offsets on a grid over the disc and the time-to-find of each.
#[derive(Debug, Clone, PartialEq)]
pub struct CoverageMap {
    pub error_radius: f64,
    pub per_radius: usize,
    pub offsets: Vec<Point>,
    pub times: Vec<Option<f64>>,
}

impl CoverageMap {
    /// Fraction of the grid (so of the disc's area) within the clearance of the path.
    pub fn coverage(&self) -> f64 {
        let found = self.times.iter().filter(|t| t.is_some()).count();
        found as f64 / self.offsets.len().max(1) as f64
    }
}

/// The coverage map of `path` for clearance `c` over the disc of radius `error_radius`.
pub fn coverage_map(path: &SampledPath, clearance: f64, error_radius: f64) -> CoverageMap {
    let per_radius = coverage_resolution(clearance, error_radius);
    let offsets = offsets::grid_on_disc(error_radius, per_radius);
    let times = times_to_find(path, &offsets, clearance);
    CoverageMap {
        error_radius,
        per_radius,
        offsets,
        times,
    }
}

/// Peak-to-peak amplitude of each axis over the samples with t >= `from`, m.
pub fn peak_to_peak(path: &SampledPath, from: f64) -> [f64; 2] {
    std::array::from_fn(|k| {
        let values = path
            .times
            .iter()
            .zip(&path.points)
            .filter(|(&t, _)| t >= from)
            .map(|(_, p)| p[k]);
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        if hi >= lo {
            hi - lo
        } else {
            0.0
        }
    })
}
