//! The samples of a rig file prepared for the fit: the position median-filtered, the
//! velocity from a local quadratic fit, the runs through the stroke, the validation runs.

use super::*;

/// One prepared sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub time: f64,
    pub position: f64,
    pub velocity: f64,
    /// Gauge pressure, Pa.
    pub pressure: f64,
    /// `Fr = F - p A`, N (the force against the motion).
    pub friction: f64,
    pub file: usize,
    /// Run index within the file, 0-based.
    pub run: usize,
    pub validation: bool,
    /// Fast enough to be fitted (|v| >= Options::min_speed).
    pub used: bool,
}

/// Median of the position over +-MEDIAN_HALF_WIDTH samples (shrinking at the ends).
pub(super) fn median_filter(x: &[f64]) -> Vec<f64> {
    (0..x.len())
        .map(|i| {
            let lo = i.saturating_sub(MEDIAN_HALF_WIDTH);
            let hi = (i + MEDIAN_HALF_WIDTH + 1).min(x.len());
            let mut w = x[lo..hi].to_vec();
            w.sort_by(f64::total_cmp);
            w[w.len() / 2]
        })
        .collect()
}

/// Derivative at each sample of a local quadratic least-squares fit over
/// +-DERIVATIVE_HALF_WIDTH samples at the actual times (Savitzky-Golay for uneven sampling).
pub(super) fn local_quadratic_derivative(t: &[f64], x: &[f64]) -> Vec<f64> {
    (0..x.len())
        .map(|i| {
            let lo = i.saturating_sub(DERIVATIVE_HALF_WIDTH);
            let hi = (i + DERIVATIVE_HALF_WIDTH + 1).min(x.len());
            let mut normal = nalgebra::Matrix3::<f64>::zeros();
            let mut rhs = nalgebra::Vector3::<f64>::zeros();
            for j in lo..hi {
                let d = t[j] - t[i];
                let basis = nalgebra::Vector3::new(1.0, d, d * d);
                normal += basis * basis.transpose();
                rhs += basis * x[j];
            }
            normal
                .lu()
                .solve(&rhs)
                .map_or(0.0, |coefficients| coefficients[1])
        })
        .collect()
}

/// Run boundaries (start index of each run, plus the end) from the smoothed position: a run
/// is one stroke up and back down; it ends at the lowest point after the position falls
/// through mid-stroke, i.e. at the lower reversal. The last run ends at the end of the file.
pub fn split_runs(position: &[f64]) -> Vec<usize> {
    let (lo, hi) = position
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let mid = 0.5 * (lo + hi);
    let crossings = |down: bool| -> Vec<usize> {
        (1..position.len())
            .filter(|&i| {
                let (a, b) = (position[i - 1], position[i]);
                if down {
                    a >= mid && b < mid
                } else {
                    a < mid && b >= mid
                }
            })
            .collect()
    };
    let (downs, ups) = (crossings(true), crossings(false));
    let mut bounds = vec![0];
    for &d in downs.iter().take(downs.len().saturating_sub(1)) {
        let next_up = ups
            .iter()
            .copied()
            .find(|&u| u > d)
            .unwrap_or(position.len());
        let lowest = (d..next_up)
            .min_by(|&a, &b| position[a].total_cmp(&position[b]))
            .unwrap_or(d);
        bounds.push(lowest);
    }
    bounds.push(position.len());
    bounds
}

/// Friction, velocity, runs and fit/validation split of one file.
pub(super) fn prepare(
    file: &RigFile,
    index: usize,
    area: f64,
    min_speed: f64,
) -> Result<(Vec<Sample>, usize), FileError> {
    let t: Vec<f64> = file.rows.iter().map(|r| r.time).collect();
    let x: Vec<f64> = file.rows.iter().map(|r| r.position).collect();
    let smooth = median_filter(&x);
    let v = local_quadratic_derivative(&t, &smooth);
    let bounds = split_runs(&smooth);
    let runs = bounds.len() - 1;
    if runs < 2 {
        return Err(FileError::new(
            &file.path,
            Location::File,
            format!(
                "found {runs} run(s) in the position signal; at least 2 strokes in and out \
                 are needed to hold some out for validation"
            ),
        ));
    }
    let validation_runs = ((runs as f64 * VALIDATION_FRACTION).round() as usize).clamp(1, runs - 1);
    let first_validation = runs - validation_runs;
    let mut samples = Vec::with_capacity(file.rows.len());
    for run in 0..runs {
        let range = bounds[run]..bounds[run + 1];
        for (row, &velocity) in file.rows[range.clone()].iter().zip(&v[range]) {
            samples.push(Sample {
                time: row.time,
                position: row.position,
                velocity,
                pressure: row.pressure,
                friction: row.force - row.pressure * area,
                file: index,
                run,
                validation: run >= first_validation,
                used: velocity.abs() >= min_speed,
            });
        }
    }
    Ok((samples, runs))
}
