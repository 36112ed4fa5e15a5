//! Choosing the carrier frequencies (and optionally the orifice areas) for the search: a
//! grid over (fx, fy, Ae_x, Ae_y) that minimises the 90th percentile of the time-to-find
//! for a given clearance and error radius.
//!
//! Every candidate is scored on the same offsets (common random numbers), so differences
//! between candidates are not Monte-Carlo noise of different draws. A candidate whose p90 is
//! not reached within the duration (fewer than 90 % find the hole) ranks after every one
//! that reaches it, and among those by the probability of finding the hole.

use rayon::prelude::*;
use serde::Serialize;

use super::{search_path, summarise, times_to_find, Point, Summary, SurfaceFriction};
use crate::simulation::Configuration;

/// What is searched for and how long.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignProblem {
    pub clearance: f64,
    /// Vibration in the air before the contact, s (see [`search_path`]).
    pub settle: f64,
    pub duration: f64,
    pub friction: SurfaceFriction,
    /// The offsets e0 every candidate is scored on.
    pub offsets: Vec<Point>,
}

/// The candidate values; an empty list keeps the base configuration's value.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DesignGrid {
    pub fx: Vec<f64>,
    pub fy: Vec<f64>,
    pub x_orifice_areas: Vec<f64>,
    pub y_orifice_areas: Vec<f64>,
}

/// One candidate and its figures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Candidate {
    pub fx: f64,
    pub fy: f64,
    pub x_orifice_area: f64,
    pub y_orifice_area: f64,
    pub summary: Summary,
}

impl Candidate {
    /// The ranking key: smaller is better (see the module docs).
    fn key(&self) -> (f64, f64) {
        match self.summary.p90_time_s {
            Some(t) => (0.0, t),
            None => (1.0, -self.summary.probability),
        }
    }

    /// Applies the candidate to `base`.
    pub fn configure(&self, base: &Configuration) -> Configuration {
        let mut c = *base;
        c.params.x.carrier_frequency = self.fx;
        c.params.y.carrier_frequency = self.fy;
        c.params.x.orifice_area = self.x_orifice_area;
        c.params.y.orifice_area = self.y_orifice_area;
        c
    }
}

/// Every combination of the grid's values on top of `base`.
pub fn candidates(base: &Configuration, grid: &DesignGrid) -> Vec<(f64, f64, f64, f64)> {
    let or = |v: &[f64], d: f64| if v.is_empty() { vec![d] } else { v.to_vec() };
    let p = &base.params;
    let fx = or(&grid.fx, p.x.carrier_frequency);
    let fy = or(&grid.fy, p.y.carrier_frequency);
    let ax = or(&grid.x_orifice_areas, p.x.orifice_area);
    let ay = or(&grid.y_orifice_areas, p.y.orifice_area);
    let mut all = Vec::new();
    for &a in &ax {
        for &b in &ay {
            for &y in &fy {
                for &x in &fx {
                    all.push((x, y, a, b));
                }
            }
        }
    }
    all
}

/// Scores every candidate, in parallel; `done` is called once per finished candidate.
/// Returns the candidates in grid order.
pub fn evaluate(
    base: &Configuration,
    grid: &DesignGrid,
    problem: &DesignProblem,
    done: &(dyn Fn() + Sync),
) -> Vec<Candidate> {
    candidates(base, grid)
        .into_par_iter()
        .map(|(fx, fy, ax, ay)| {
            let mut configuration = *base;
            let p = &mut configuration.params;
            (p.x.carrier_frequency, p.y.carrier_frequency) = (fx, fy);
            (p.x.orifice_area, p.y.orifice_area) = (ax, ay);
            let path = search_path(
                &configuration,
                &problem.friction,
                problem.settle,
                problem.duration,
            );
            let times = times_to_find(&path, &problem.offsets, problem.clearance);
            done();
            Candidate {
                fx,
                fy,
                x_orifice_area: ax,
                y_orifice_area: ay,
                summary: summarise(&times),
            }
        })
        .collect()
}

/// The best candidate (smallest p90, see the module docs), if any.
pub fn best(candidates: &[Candidate]) -> Option<&Candidate> {
    candidates
        .iter()
        .min_by(|a, b| a.key().partial_cmp(&b.key()).expect("finite keys"))
}
