//! Linear least squares with standard errors that survive correlated residuals.
//!
//! The problems here are tiny (a handful of regressors), so the normal equations are solved
//! directly (LU with partial pivoting, nalgebra), with the columns scaled to unit norm
//! first. The standard errors are the Newey-West
//! heteroskedasticity- and autocorrelation-consistent (HAC) ones (W. K. Newey, K. D. West,
//! Econometrica 55(3), 1987) with a Bartlett kernel: the smoothing filter makes residuals of
//! neighbouring samples correlated, and ordinary least-squares standard errors would then
//! be too small.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// A pivot of the LU factors below this share of the matrix's largest entry makes it
/// singular here: the columns are scaled to unit norm, so that is collinearity to
/// rounding.
const SINGULAR: f64 = 1e-13;

/// Whether the LU factors' `pivots` (the diagonal of U) of a matrix whose largest entry is
/// `scale` in magnitude are all usable.
fn regular(mut pivots: impl Iterator<Item = f64>, scale: f64) -> bool {
    pivots.all(|p| p.is_finite() && p.abs() > SINGULAR * scale)
}

/// The largest magnitude among `entries`.
fn largest<'a>(entries: impl Iterator<Item = &'a f64>) -> f64 {
    entries.fold(0.0f64, |a, v| a.max(v.abs()))
}

/// Solves the 3 x 3 system `m c = b` (a local quadratic fit, `smoothing.rs`); `None` when
/// singular.
pub fn solve3(m: &[[f64; 3]; 3], b: &[f64; 3]) -> Option<[f64; 3]> {
    let lu = Matrix3::from_fn(|i, j| m[i][j]).lu();
    if !regular(
        lu.u().diagonal().iter().copied(),
        largest(m.iter().flatten()),
    ) {
        return None;
    }
    let c = lu.solve(&Vector3::from_column_slice(b))?;
    Some([c[0], c[1], c[2]])
}

/// The square matrix given as rows, and its LU factors when it is regular.
fn factors(m: &[Vec<f64>]) -> Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>> {
    let k = m.len();
    let lu = DMatrix::from_fn(k, k, |i, j| m[i][j]).lu();
    regular(
        lu.u().diagonal().iter().copied(),
        largest(m.iter().flatten()),
    )
    .then_some(lu)
}

/// Solves a square system given as rows; `None` when singular.
pub fn solve_dense(m: &[Vec<f64>], b: &[f64]) -> Option<Vec<f64>> {
    let c = factors(m)?.solve(&DVector::from_column_slice(b))?;
    Some(c.iter().copied().collect())
}

/// The inverse of a small square matrix, as rows; `None` when singular.
fn inverse(m: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let inverse = factors(m)?.try_inverse()?;
    Some(
        (0..m.len())
            .map(|i| inverse.row(i).iter().copied().collect())
            .collect(),
    )
}

/// A least-squares fit `y ~ X c`.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    pub coefficients: Vec<f64>,
    /// HAC standard error of each coefficient.
    pub standard_errors: Vec<f64>,
    /// Root mean square of the residual before and after the fit.
    pub rms_before: f64,
    pub rms_after: f64,
    pub samples: usize,
}

impl Fit {
    /// `coefficient / standard error` of column `j`.
    pub fn t_statistic(&self, j: usize) -> f64 {
        self.coefficients[j] / self.standard_errors[j]
    }
}

/// Least squares of `y` on the columns `x` (each as long as `y`), with Newey-West standard
/// errors of `lags` lags. Rows are taken in the order given (time order within runs).
/// `None` when the columns are collinear or there are fewer rows than columns.
pub fn least_squares(x: &[Vec<f64>], y: &[f64], lags: usize) -> Option<Fit> {
    let (k, n) = (x.len(), y.len());
    if n <= k || x.iter().any(|c| c.len() != n) {
        return None;
    }
    let norms: Vec<f64> = x
        .iter()
        .map(|c| {
            c.iter()
                .map(|v| v * v)
                .sum::<f64>()
                .sqrt()
                .max(f64::MIN_POSITIVE)
        })
        .collect();
    let z: Vec<Vec<f64>> = x
        .iter()
        .zip(&norms)
        .map(|(c, s)| c.iter().map(|v| v / s).collect())
        .collect();
    let gram: Vec<Vec<f64>> = (0..k)
        .map(|i| (0..k).map(|j| dot(&z[i], &z[j])).collect())
        .collect();
    let rhs: Vec<f64> = (0..k).map(|i| dot(&z[i], y)).collect();
    let scaled = solve_dense(&gram, &rhs)?;
    let residual: Vec<f64> = (0..n)
        .map(|r| y[r] - (0..k).map(|j| z[j][r] * scaled[j]).sum::<f64>())
        .collect();
    // Newey-West: S = sum_l w_l sum_t e_t e_{t-l} (z_t z_{t-l}' + z_{t-l} z_t').
    let mut s = vec![vec![0.0; k]; k];
    for lag in 0..=lags {
        let w = if lag == 0 {
            1.0
        } else {
            1.0 - lag as f64 / (lags + 1) as f64
        };
        for t in lag..n {
            let e = residual[t] * residual[t - lag];
            for i in 0..k {
                for j in 0..k {
                    let term = z[i][t] * z[j][t - lag]
                        + if lag > 0 {
                            z[j][t] * z[i][t - lag]
                        } else {
                            0.0
                        };
                    s[i][j] += w * e * term;
                }
            }
        }
    }
    let g_inv = inverse(&gram)?;
    let covariance: Vec<Vec<f64>> = (0..k)
        .map(|i| {
            (0..k)
                .map(|j| {
                    (0..k)
                        .map(|a| {
                            (0..k)
                                .map(|b| g_inv[i][a] * s[a][b] * g_inv[b][j])
                                .sum::<f64>()
                        })
                        .sum::<f64>()
                })
                .collect()
        })
        .collect();
    let rms = |v: &[f64]| (v.iter().map(|e| e * e).sum::<f64>() / v.len() as f64).sqrt();
    Some(Fit {
        coefficients: scaled.iter().zip(&norms).map(|(c, s)| c / s).collect(),
        standard_errors: (0..k)
            .map(|j| covariance[j][j].max(0.0).sqrt() / norms[j])
            .collect(),
        rms_before: rms(y),
        rms_after: rms(&residual),
        samples: n,
    })
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(p, q)| p * q).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_known_coefficients_and_their_uncertainty() {
        // y = 2 a - 3 b + noise of known size, with a deterministic pseudo-random noise.
        let n = 2000;
        let mut state = 12345u64;
        let mut noise = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * 3f64.sqrt()
            // sd 1
        };
        let a: Vec<f64> = (0..n).map(|i| (i as f64 * 0.01).sin()).collect();
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.037).cos()).collect();
        let y: Vec<f64> = (0..n)
            .map(|i| 2.0 * a[i] - 3.0 * b[i] + 0.1 * noise())
            .collect();
        let fit = least_squares(&[a.clone(), b.clone()], &y, 0).unwrap();
        // With unit-variance-like columns the standard error is about 0.1 / sqrt(n / 2).
        for (j, truth) in [(0, 2.0), (1, -3.0)] {
            assert!((fit.coefficients[j] - truth).abs() < 4.0 * fit.standard_errors[j]);
            assert!(fit.standard_errors[j] > 0.002 && fit.standard_errors[j] < 0.006);
        }
        assert!((fit.rms_after - 0.1).abs() < 0.01);
    }

    #[test]
    fn collinear_columns_are_refused() {
        let a: Vec<f64> = (0..50).map(|i| i as f64).collect();
        let b: Vec<f64> = a.iter().map(|v| 2.0 * v).collect();
        assert!(least_squares(&[a.clone(), b], &a, 0).is_none());
    }
}
