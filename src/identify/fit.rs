//! Nonlinear least squares: Levenberg-Marquardt (the `levenberg-marquardt` crate, MINPACK's
//! algorithm on nalgebra) with a finite-difference Jacobian, scaled and sign-constrained
//! parameters, and several starts where the problem is not convex.
//!
//! Parameters are fitted in scaled internal coordinates z so that every one is of order 1:
//! a free parameter is `theta = scale * z`, a non-negative one `theta = scale * z^2` (it can
//! reach 0 exactly, never go below). The caller gives each parameter a typical magnitude.

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use rayon::prelude::*;

/// One parameter to fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub start: f64,
    /// Typical magnitude (> 0); sets the finite-difference step and the conditioning.
    pub scale: f64,
    pub non_negative: bool,
}

impl Parameter {
    pub fn free(name: &str, start: f64, scale: f64) -> Self {
        Self {
            name: name.to_string(),
            start,
            scale,
            non_negative: false,
        }
    }

    pub fn non_negative(name: &str, start: f64, scale: f64) -> Self {
        Self {
            non_negative: true,
            ..Self::free(name, start, scale)
        }
    }

    /// `parameters` with their starts at `start` (one value each, in order).
    pub fn started_at(parameters: &[Parameter], start: &[f64]) -> Vec<Parameter> {
        parameters
            .iter()
            .zip(start)
            .map(|(p, &s)| Parameter {
                start: s,
                ..p.clone()
            })
            .collect()
    }

    fn to_internal(&self, theta: f64) -> f64 {
        if self.non_negative {
            (theta.max(0.0) / self.scale).sqrt()
        } else {
            theta / self.scale
        }
    }

    fn to_physical(&self, z: f64) -> f64 {
        if self.non_negative {
            self.scale * z * z
        } else {
            self.scale * z
        }
    }
}

/// Result of a fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// Fitted parameters, physical units, in the order given.
    pub params: Vec<f64>,
    /// Sum of squared residuals at the optimum.
    pub sum_of_squares: f64,
    pub residual_count: usize,
    /// Whether Levenberg-Marquardt reported a regular termination.
    pub converged: bool,
    pub evaluations: usize,
    /// Why Levenberg-Marquardt stopped (`LostPatience`: at the evaluation budget).
    pub termination: String,
}

impl Fit {
    pub fn rmse(&self) -> f64 {
        (self.sum_of_squares / self.residual_count.max(1) as f64).sqrt()
    }

    /// Bayesian information criterion `n ln(RSS/n) + k ln n` (Gaussian errors, k fitted
    /// parameters). With coloured residuals it overstates the evidence: compare BICs, do not
    /// read them as probabilities.
    pub fn bic(&self) -> f64 {
        bic(self.sum_of_squares, self.residual_count, self.params.len())
    }
}

/// BIC of a least-squares fit with `k` parameters on `n` residuals.
pub fn bic(sum_of_squares: f64, n: usize, k: usize) -> f64 {
    let n = n.max(1) as f64;
    n * (sum_of_squares.max(f64::MIN_POSITIVE) / n).ln() + k as f64 * n.ln()
}

struct Problem<'a, R> {
    residual: &'a R,
    parameters: &'a [Parameter],
    n_residuals: usize,
    z: DVector<f64>,
    /// Forward-difference step in the scaled coordinates.
    step: f64,
}

impl<R: Fn(&[f64], &mut [f64])> Problem<'_, R> {
    fn physical(&self, z: &DVector<f64>) -> Vec<f64> {
        self.parameters
            .iter()
            .zip(z.iter())
            .map(|(p, &z)| p.to_physical(z))
            .collect()
    }

    fn evaluate(&self, z: &DVector<f64>) -> Option<DVector<f64>> {
        let mut out = vec![0.0; self.n_residuals];
        (self.residual)(&self.physical(z), &mut out);
        out.iter()
            .all(|r| r.is_finite())
            .then(|| DVector::from_vec(out))
    }
}

impl<R: Fn(&[f64], &mut [f64])> LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_, R> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, z: &DVector<f64>) {
        self.z.copy_from(z);
    }

    fn params(&self) -> DVector<f64> {
        self.z.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        self.evaluate(&self.z)
    }

    /// Forward differences in the scaled coordinates (by default a step of 1e-7 of an
    /// order-1 quantity: about the square root of the residuals' relative rounding error;
    /// larger for simulated residuals with discrete events, see [`least_squares_with`]).
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let h = self.step;
        let at = self.evaluate(&self.z)?;
        let mut jacobian = DMatrix::zeros(self.n_residuals, self.z.len());
        for j in 0..self.z.len() {
            let mut plus = self.z.clone();
            plus[j] += h;
            let column = (self.evaluate(&plus)? - &at) / h;
            jacobian.set_column(j, &column);
        }
        Some(jacobian)
    }
}

/// Minimises the sum of squares of `residual(params, out)` (which fills `out`, of length
/// `n_residuals`) from the parameters' starts.
pub fn least_squares<R>(residual: &R, n_residuals: usize, parameters: &[Parameter]) -> Fit
where
    R: Fn(&[f64], &mut [f64]),
{
    least_squares_with(residual, n_residuals, parameters, 1e-7, 40, None)
}

/// [`least_squares`] with a chosen forward-difference `step` (scaled coordinates),
/// `patience` (the evaluation budget is `patience * (parameters + 1)`) and `tolerance`
/// (`None`: the crate's, a few machine epsilons). A residual that comes from a simulation
/// with discrete events (PWM switches, stick/slip) is piecewise smooth on a fine scale: a
/// step of a per cent of each parameter's magnitude sees its trend instead of its steps,
/// and a relative reduction of the sum of squares (`ftol`) or a relative parameter change
/// (`xtol`) below `tolerance` ends the fit, where the crate's default would spend the whole
/// budget on digits the simulation does not have.
pub fn least_squares_with<R>(
    residual: &R,
    n_residuals: usize,
    parameters: &[Parameter],
    step: f64,
    patience: usize,
    tolerance: Option<f64>,
) -> Fit
where
    R: Fn(&[f64], &mut [f64]),
{
    let z0 = DVector::from_iterator(
        parameters.len(),
        parameters.iter().map(|p| p.to_internal(p.start)),
    );
    let problem = Problem {
        residual,
        parameters,
        n_residuals,
        z: z0,
        step,
    };
    let mut lm = LevenbergMarquardt::new().with_patience(patience);
    if let Some(tolerance) = tolerance {
        lm = lm.with_ftol(tolerance).with_xtol(tolerance);
    }
    let (problem, report) = lm.minimize(problem);
    let params = problem.physical(&problem.z);
    let sum_of_squares = problem
        .evaluate(&problem.z)
        .map_or(f64::INFINITY, |r| r.norm_squared());
    Fit {
        params,
        sum_of_squares,
        residual_count: n_residuals,
        converged: report.termination.was_successful(),
        termination: format!("{:?}", report.termination),
        evaluations: report.number_of_evaluations,
    }
}

/// Fits from every start (each a full set of start values, in the order of `parameters`),
/// in parallel, and keeps the lowest sum of squares.
pub fn multi_start<R>(
    residual: &R,
    n_residuals: usize,
    parameters: &[Parameter],
    starts: &[Vec<f64>],
) -> Fit
where
    R: Fn(&[f64], &mut [f64]) + Sync,
{
    starts
        .par_iter()
        .map(|start| {
            let with_start = Parameter::started_at(parameters, start);
            least_squares(residual, n_residuals, &with_start)
        })
        .min_by(|a, b| a.sum_of_squares.total_cmp(&b.sum_of_squares))
        .unwrap_or_else(|| least_squares(residual, n_residuals, parameters))
}

/// Standard errors of least-squares estimates `theta` from the Jacobian at the optimum:
/// the covariance `sigma^2 (J^T J)^-1`, `sigma^2 = RSS / (n - k)` (the residual's own
/// variance estimate, k fitted parameters). `J` by forward differences with the signed
/// `steps` (a parameter at an upper bound is stepped downwards). Exact for a linear model
/// with independent errors of equal variance; where the residuals are correlated (a
/// simulated prediction error) it is a lower bound. NaN for a parameter that the
/// residual does not determine (`J^T J` singular).
pub fn standard_errors<R>(
    residual: &R,
    n_residuals: usize,
    theta: &[f64],
    steps: &[f64],
) -> Vec<f64>
where
    R: Fn(&[f64], &mut [f64]) + Sync,
{
    let k = theta.len();
    let evaluate = |t: &[f64]| {
        let mut out = vec![0.0; n_residuals];
        residual(t, &mut out);
        DVector::from_vec(out)
    };
    let at = evaluate(theta);
    let columns: Vec<DVector<f64>> = (0..k)
        .into_par_iter()
        .map(|j| {
            let mut moved = theta.to_vec();
            moved[j] += steps[j];
            (evaluate(&moved) - &at) / steps[j]
        })
        .collect();
    let nan = vec![f64::NAN; k];
    if k == 0 || n_residuals <= k || !at.iter().all(|r| r.is_finite()) {
        return nan;
    }
    // Columns scaled to unit norm before the inversion: parameters differ by orders of
    // magnitude (N, N s/m, N/Pa).
    let norms: Vec<f64> = columns.iter().map(|c| c.norm()).collect();
    if norms.iter().any(|n| !(n.is_finite() && *n > 0.0)) {
        return nan;
    }
    let jacobian = DMatrix::from_fn(n_residuals, k, |i, j| columns[j][i] / norms[j]);
    let Some(inverse) = (jacobian.transpose() * &jacobian).try_inverse() else {
        return nan;
    };
    let variance = at.norm_squared() / (n_residuals - k) as f64;
    (0..k)
        .map(|j| {
            let v = variance * inverse[(j, j)];
            if v >= 0.0 {
                v.sqrt() / norms[j]
            } else {
                f64::NAN
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_an_exponential_decay() {
        // y = 3 exp(-0.7 t) + 0.5, exact data: the fit must return the generating values.
        let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let y: Vec<f64> = t.iter().map(|t| 3.0 * (-0.7 * t).exp() + 0.5).collect();
        let residual = |p: &[f64], out: &mut [f64]| {
            for ((o, t), y) in out.iter_mut().zip(&t).zip(&y) {
                *o = p[0] * (-p[1] * t).exp() + p[2] - y;
            }
        };
        let parameters = [
            Parameter::free("a", 1.0, 1.0),
            Parameter::non_negative("k", 0.1, 1.0),
            Parameter::free("c", 0.0, 1.0),
        ];
        let fit = least_squares(&residual, t.len(), &parameters);
        for (got, want) in fit.params.iter().zip([3.0, 0.7, 0.5]) {
            assert!((got - want).abs() < 1e-6, "{:?}", fit.params);
        }
        assert!(fit.rmse() < 1e-8);
    }

    #[test]
    fn a_non_negative_parameter_stops_at_zero() {
        // The unconstrained optimum is -2; the constrained one is 0.
        let residual = |p: &[f64], out: &mut [f64]| {
            out[0] = p[0] + 2.0;
        };
        let fit = least_squares(&residual, 1, &[Parameter::non_negative("a", 1.0, 1.0)]);
        assert!(fit.params[0] >= 0.0 && fit.params[0] < 1e-6, "{:?}", fit);
    }

    #[test]
    fn multi_start_escapes_a_local_minimum() {
        // r0 = (p - 2)(p + 2.2) vanishes at 2 and -2.2; r1 = 0.3 (p - 2) makes p = 2 the only
        // zero-cost minimum, leaving a local one near -2.2 that traps a start at -3.
        let residual = |p: &[f64], out: &mut [f64]| {
            out[0] = (p[0] - 2.0) * (p[0] + 2.2);
            out[1] = 0.3 * (p[0] - 2.0);
        };
        let parameters = [Parameter::free("p", -3.0, 1.0)];
        let single = least_squares(&residual, 2, &parameters);
        let multi = multi_start(&residual, 2, &parameters, &[vec![-3.0], vec![3.0]]);
        assert!(single.sum_of_squares > 1e-3, "{single:?}");
        assert!((multi.params[0] - 2.0).abs() < 1e-6, "{multi:?}");
    }

    #[test]
    fn bic_penalises_parameters() {
        assert!(bic(1.0, 100, 3) > bic(1.0, 100, 2));
        assert!((bic(100.0, 100, 0) - 0.0).abs() < 1e-12);
    }

    #[test]
    fn standard_errors_of_a_straight_line_are_the_textbook_ones() {
        // y = a + b t + e: the closed form of simple linear regression (any statistics
        // text): s^2 = RSS / (n - 2), se(b) = s / sqrt(Sxx), se(a) = s sqrt(1/n + tbar^2 /
        // Sxx). Deterministic "noise" so that the test is repeatable.
        let t: Vec<f64> = (0..40).map(|i| 0.5 + i as f64 * 0.25).collect();
        let e: Vec<f64> = (0..40)
            .map(|i| 0.3 * ((i * 7919 % 13) as f64 / 6.0 - 1.0))
            .collect();
        let y: Vec<f64> = t.iter().zip(&e).map(|(t, e)| 2.0 - 0.8 * t + e).collect();
        let n = t.len() as f64;
        let tbar = t.iter().sum::<f64>() / n;
        let ybar = y.iter().sum::<f64>() / n;
        let sxx: f64 = t.iter().map(|t| (t - tbar).powi(2)).sum();
        let sxy: f64 = t.iter().zip(&y).map(|(t, y)| (t - tbar) * (y - ybar)).sum();
        let b = sxy / sxx;
        let a = ybar - b * tbar;
        let rss: f64 = t.iter().zip(&y).map(|(t, y)| (y - a - b * t).powi(2)).sum();
        let s = (rss / (n - 2.0)).sqrt();
        let want = [s * (1.0 / n + tbar * tbar / sxx).sqrt(), s / sxx.sqrt()];
        let residual = |p: &[f64], out: &mut [f64]| {
            for ((o, t), y) in out.iter_mut().zip(&t).zip(&y) {
                *o = p[0] + p[1] * t - y;
            }
        };
        let got = standard_errors(&residual, t.len(), &[a, b], &[1e-3, -1e-3]);
        for (g, w) in got.iter().zip(want) {
            assert!((g / w - 1.0).abs() < 1e-6, "{got:?} vs {want:?}");
        }
    }

    #[test]
    fn a_parameter_the_residual_ignores_has_no_standard_error() {
        let residual = |p: &[f64], out: &mut [f64]| {
            for (i, o) in out.iter_mut().enumerate() {
                *o = p[0] - i as f64;
            }
        };
        let got = standard_errors(&residual, 5, &[2.0, 1.0], &[1e-3, 1e-3]);
        assert!(got.iter().all(|v| v.is_nan()), "{got:?}");
    }
}
