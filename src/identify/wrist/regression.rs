//! Linear least squares with standard errors that survive correlated residuals.
//!
//! The problems here are tiny (a handful of regressors), so the normal equations are solved
//! directly, with the columns scaled to unit norm first; a general linear-algebra crate
//! would add a dependency for a few lines. The standard errors are the Newey-West
//! heteroskedasticity- and autocorrelation-consistent (HAC) ones (W. K. Newey, K. D. West,
//! Econometrica 55(3), 1987) with a Bartlett kernel: the smoothing filter makes residuals of
//! neighbouring samples correlated, and ordinary least-squares standard errors would then
//! be too small.

/// Solves `m c = b` by Gaussian elimination with partial pivoting. `None` when singular.
pub fn solve<const K: usize>(m: &mut [[f64; K]; K], b: &mut [f64; K]) -> Option<[f64; K]> {
    let mut rows: Vec<Vec<f64>> = m.iter().map(|r| r.to_vec()).collect();
    let mut rhs = b.to_vec();
    let c = solve_dense(&mut rows, &mut rhs)?;
    c.try_into().ok()
}

/// Solves a square system given as rows; `None` when singular.
pub fn solve_dense(m: &mut [Vec<f64>], b: &mut [f64]) -> Option<Vec<f64>> {
    let k = b.len();
    let scale = m
        .iter()
        .flat_map(|r| r.iter())
        .fold(0.0f64, |a, v| a.max(v.abs()));
    for col in 0..k {
        let pivot = (col..k).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
        if m[pivot][col].abs() <= 1e-13 * scale || !m[pivot][col].is_finite() {
            return None;
        }
        m.swap(col, pivot);
        b.swap(col, pivot);
        let (upper, lower) = m.split_at_mut(col + 1);
        let pivot_row = &upper[col];
        for (offset, row) in lower.iter_mut().enumerate() {
            let f = row[col] / pivot_row[col];
            for (value, above) in row[col..k].iter_mut().zip(&pivot_row[col..k]) {
                *value -= f * above;
            }
            b[col + 1 + offset] -= f * b[col];
        }
    }
    let mut x = vec![0.0; k];
    for row in (0..k).rev() {
        let s: f64 = (row + 1..k).map(|c| m[row][c] * x[c]).sum();
        x[row] = (b[row] - s) / m[row][row];
    }
    Some(x)
}

/// The inverse of a small symmetric positive definite matrix, column by column.
fn inverse(m: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let k = m.len();
    let mut columns = Vec::with_capacity(k);
    for j in 0..k {
        let mut a = m.to_vec();
        let mut e = vec![0.0; k];
        e[j] = 1.0;
        columns.push(solve_dense(&mut a, &mut e)?);
    }
    Some(
        (0..k)
            .map(|i| (0..k).map(|j| columns[j][i]).collect())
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
    let mut rhs: Vec<f64> = (0..k).map(|i| dot(&z[i], y)).collect();
    let scaled = solve_dense(&mut gram.clone(), &mut rhs)?;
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
