//! The state estimator of a position-only axis: an extended Kalman filter of the piston
//! position, its velocity and the two chamber pressures, `z = [x, v, p1, p2]`, from the
//! measured position alone (issue 11: "estimate the unmeasured pressures with a state
//! estimator on the model, with its covariance").
//!
//! The model's own simulation over one sample is the time update of the mean; its
//! Jacobian `F` (by finite differences of that simulation, `shooting/observer.rs`)
//! carries the covariance, `P <- F P F' + Q dt`; the measured position corrects all four
//! through their covariance with x (R. E. Kalman, "A new approach to linear filtering and
//! prediction problems", J. Basic Eng. 82, 1960; the extended form and the Joseph update
//! as in D. Simon, *Optimal State Estimation*, Wiley 2006, sections 13.2 and 5.1). The
//! force balance (eq. 9) is what makes the pressures observable: the acceleration the
//! position shows is `(p1 - p2) A` less friction and load, so the filter corrects their
//! difference, and the flow equations (eq. 7, with the valve flows of eq. 8) tie their sum
//! to it. Where the piston sticks, `F` has no path from the pressures to x and only `Q`
//! moves their covariance.

use nalgebra::{Matrix4, Vector4};

/// Indices into `z`.
pub const X: usize = 0;
pub const V: usize = 1;
pub const P1: usize = 2;
pub const P2: usize = 3;

/// Process noise spectral densities, per component of `z` (SI units squared per second).
///
/// Assumptions (the paper has no estimator): the model's error is taken as white noise on
/// the velocity and the pressures, not on the position (x only integrates v).
/// - velocity: an unmodelled force of 0.5 N (an eighth of Table 1's Coulomb friction)
///   correlated over 10 ms, on a 1 kg moving mass: `(0.5 / 1)^2 * 0.01 = 2.5e-3 (m/s)^2/s`;
/// - pressures: an unmodelled flow that moves a chamber by 0.05 bar in 1 s,
///   `5e3^2 / 1 = 2.5e7 Pa^2/s`.
pub const PROCESS_NOISE: [f64; 4] = [0.0, 2.5e-3, 2.5e7, 2.5e7];

/// Standard deviations of the first estimate: the position as measured, the velocity
/// within 5 mm/s, each pressure within 0.5 bar of the rig's initial pressures (an
/// assumption of `params.rs` on a position-only record).
pub const INITIAL_SIGMA: [f64; 4] = [1e-5, 5e-3, 5e4, 5e4];

/// The estimate of `z` and its covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    pub mean: Vector4<f64>,
    pub covariance: Matrix4<f64>,
}

impl Estimate {
    /// The first estimate: `mean` with [`INITIAL_SIGMA`], uncorrelated.
    pub fn initial(mean: [f64; 4]) -> Self {
        Self {
            mean: Vector4::from(mean),
            covariance: Matrix4::from_diagonal(&Vector4::from(INITIAL_SIGMA.map(|s| s * s))),
        }
    }

    /// Time update over `dt`: the propagated mean `predicted` (the model's simulation of
    /// [`Self::mean`]) and `jacobian`, its derivative with respect to the mean.
    pub fn predict(&mut self, predicted: [f64; 4], jacobian: &Matrix4<f64>, dt: f64) {
        let q = Matrix4::from_diagonal(&Vector4::from(PROCESS_NOISE.map(|q| q * dt)));
        self.mean = Vector4::from(predicted);
        let carried: Matrix4<f64> = jacobian * self.covariance * jacobian.transpose();
        self.covariance = carried + q;
    }

    /// Measurement update with the position `measured`, of variance `variance`; returns the
    /// innovation (measured less predicted). The Joseph form keeps the covariance
    /// symmetric and positive semi-definite whatever rounding does.
    pub fn update(&mut self, measured: f64, variance: f64) -> f64 {
        let p = self.covariance;
        let innovation = measured - self.mean[X];
        let s = p[(X, X)] + variance;
        let gain: Vector4<f64> = p.column(X) / s;
        self.mean += gain * innovation;
        let mut i_kh: Matrix4<f64> = Matrix4::identity();
        for r in 0..4 {
            i_kh[(r, X)] -= gain[r];
        }
        let kept: Matrix4<f64> = i_kh * p * i_kh.transpose();
        let added: Matrix4<f64> = gain * gain.transpose() * variance;
        self.covariance = kept + added;
        innovation
    }

    /// Standard deviation of component `i`.
    pub fn sigma(&self, i: usize) -> f64 {
        self.covariance[(i, i)].max(0.0).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A constant-velocity track with its position measured, white velocity increments:
    /// the filter's gain must reach the fixed point of the discrete Riccati recursion of
    /// that model, written out here in scalar arithmetic (Simon, eqs. 5.19).
    #[test]
    fn a_constant_velocity_track_reaches_the_riccati_fixed_point() {
        let (dt, r) = (0.003, 4e-12);
        let q = PROCESS_NOISE[V];
        let mut f = Matrix4::identity();
        f[(X, V)] = dt;
        let mut e = Estimate::initial([0.0, 0.0, 3e5, 3e5]);
        let mut gain = [0.0; 2];
        for _ in 0..5000 {
            let m = e.mean;
            e.predict([m[X] + dt * m[V], m[V], m[P1], m[P2]], &f, dt);
            let (pxx, pvx) = (e.covariance[(X, X)], e.covariance[(V, X)]);
            gain = [pxx / (pxx + r), pvx / (pxx + r)];
            e.update(0.0, r);
        }
        let (mut pxx, mut pxv, mut pvv) = (1e-10f64, 0.0f64, 2.5e-5f64);
        let mut k = [0.0; 2];
        for _ in 0..50000 {
            let (a, b, c) = (
                pxx + 2.0 * dt * pxv + dt * dt * pvv,
                pxv + dt * pvv,
                pvv + q * dt,
            );
            k = [a / (a + r), b / (a + r)];
            (pxx, pxv, pvv) = ((1.0 - k[0]) * a, (1.0 - k[0]) * b, c - k[1] * b);
        }
        for i in 0..2 {
            assert!(
                (gain[i] - k[i]).abs() < 1e-6 * k[i].abs(),
                "gain {gain:?} against {k:?}"
            );
        }
        assert!(k[0] > 0.0 && k[0] < 1.0 && k[1] > 0.0);
    }

    #[test]
    fn a_measurement_shrinks_the_position_variance_and_moves_correlated_states() {
        let mut e = Estimate::initial([0.0, 0.0, 3e5, 3e5]);
        // x and p1 correlated: a higher p1 has pushed the piston further.
        e.covariance[(X, P1)] = 0.5 * e.sigma(X) * e.sigma(P1);
        e.covariance[(P1, X)] = e.covariance[(X, P1)];
        let before = e.covariance;
        let innovation = e.update(2e-5, 1e-10);
        assert_eq!(innovation, 2e-5);
        assert!(e.covariance[(X, X)] < before[(X, X)]);
        assert!(e.mean[P1] > 3e5, "p1 moved with x: {}", e.mean[P1]);
        assert_eq!(e.mean[P2], 3e5, "p2 uncorrelated, unmoved");
        assert!((e.covariance - e.covariance.transpose()).norm() < 1e-6 * e.covariance.norm());
    }
}
