//! Fig. 6: vibration magnitude of the x axis against the carrier frequency, for the three
//! orifice areas and the two masses of section 4 (Kp = 1.54, Ki = 0, tau_i = 0.25 s,
//! reference at mid-stroke).

use rayon::prelude::*;

use super::signal::peak_to_peak_per_period;
use crate::model::params::FrictionRow;
use crate::model::units::CM2;
use crate::model::{Inputs, WristParams};
use crate::simulation::{simulate, Configuration};
use crate::solver::OutOfDomain;

/// The effective orifice areas of section 4, m^2 (2.666, 3.635, 5.089 x 1e-4 cm^2).
pub const ORIFICE_AREAS: [f64; 3] = [2.666e-4 * CM2, 3.635e-4 * CM2, 5.089e-4 * CM2];
/// The two grippers of Fig. 6 (a) and (b), with their rows of the Fig. 4 friction table.
pub const MASSES: [FrictionRow; 2] = [FrictionRow::X2150g, FrictionRow::X3150g];
/// Carrier frequencies of the default grid, Hz.
pub const FREQUENCIES: [f64; 6] = [6.0, 8.0, 10.0, 12.0, 14.0, 16.0];

/// Simulated time per point, s, and the start of the window the magnitude is measured over:
/// the transient of Fig. 7 has died out after about 0.3 s.
pub const DURATION: f64 = 2.0;
pub const SETTLED_FROM: f64 = 0.8;

/// One point of Fig. 6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub mass: f64,
    pub orifice_area: f64,
    pub carrier_frequency: f64,
    /// Mean peak-to-peak excursion per carrier period, m.
    pub magnitude: f64,
}

/// The configuration of one Fig. 6 point: `base` with the x axis set to that mass (and its
/// friction row), orifice area and carrier frequency.
pub fn configuration(
    base: &Configuration,
    row: FrictionRow,
    area: f64,
    frequency: f64,
) -> Configuration {
    let mut c = *base;
    c.params.x = c.params.x.with_friction_row(row);
    c.params.x.orifice_area = area;
    c.params.x.carrier_frequency = frequency;
    c
}

/// Vibration magnitude of the x axis (mean peak-to-peak per carrier period), m.
pub fn magnitude(c: &Configuration) -> Result<f64, OutOfDomain> {
    let trajectory = simulate(c.params, c.solver, &Inputs::default(), DURATION, 0.2e-3)?;
    let x = trajectory.signal(0, |o| o.position);
    Ok(peak_to_peak_per_period(
        &trajectory.times,
        &x,
        SETTLED_FROM,
        1.0 / c.params.x.carrier_frequency,
    ))
}

/// A point of the grid whose simulation left the model's domain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("Fig. 6 point m = {mass} kg, orifice area = {orifice_area:e} m^2, carrier = {frequency} Hz: {source}")]
pub struct PointError {
    pub mass: f64,
    pub orifice_area: f64,
    pub frequency: f64,
    pub source: OutOfDomain,
}

/// The whole grid, in parallel; `progress` is called once per finished point. A point whose
/// simulation leaves the model's domain is an error that names it.
pub fn sweep(
    base: &Configuration,
    frequencies: &[f64],
    progress: impl Fn() + Sync,
) -> Result<Vec<Point>, PointError> {
    let grid: Vec<(FrictionRow, f64, f64)> = MASSES
        .iter()
        .flat_map(|&row| {
            ORIFICE_AREAS
                .iter()
                .flat_map(move |&a| frequencies.iter().map(move |&f| (row, a, f)))
        })
        .collect();
    grid.par_iter()
        .map(|&(row, area, frequency)| {
            let c = configuration(base, row, area, frequency);
            let magnitude = magnitude(&c).map_err(|source| PointError {
                mass: c.params.x.mass,
                orifice_area: area,
                frequency,
                source,
            })?;
            progress();
            Ok(Point {
                mass: c.params.x.mass,
                orifice_area: area,
                carrier_frequency: frequency,
                magnitude,
            })
        })
        .collect()
}

/// The paper's base configuration for Fig. 6: the defaults (Table 1, Kp = 1.54, Ki = 0).
pub fn paper_base() -> Configuration {
    Configuration {
        params: WristParams::default(),
        ..Configuration::default()
    }
}
