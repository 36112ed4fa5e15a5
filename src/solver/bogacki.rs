//! Bogacki-Shampine 3(2) (Bogacki & Shampine 1989; Hairer, Norsett & Wanner, Solving ODE I,
//! section II.4): an explicit Runge-Kutta pair of orders 3 and 2 with the FSAL property
//! (three new evaluations per step against six for Dormand-Prince 5(4)) and the cubic
//! Hermite interpolant of the step as its dense output (3rd order, no extra evaluation).
//!
//! The event loop takes it for the steps an event limits (`event/`): they end short of
//! the step the error controller would allow, where the higher order of DP5 buys nothing.
//! It writes into a [`dopri::Attempt`] (stages k1..k3 in `k[0..3]`, the FSAL derivative
//! f(t0 + h, y1) in `k[6]`, where the event loop takes the next step's first stage), so
//! the loop handles both pairs alike.

use super::dopri::{scaled_rms, Attempt, Dense};

/// Nodes c2, c3 and the coefficients a21, a32 (a31 = 0).
const C2: f64 = 1.0 / 2.0;
const C3: f64 = 3.0 / 4.0;
/// Weights of the 3rd-order solution.
const B: [f64; 3] = [2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0];
/// Error weights: b_i (order 3) minus b*_i (order 2: 7/24, 1/4, 1/3, 1/8).
const E: [f64; 4] = [-5.0 / 72.0, 1.0 / 12.0, 1.0 / 9.0, -1.0 / 8.0];

/// Attempts one step from `(t0, y0)` over `h` with `k1 = f(t0, y0)` given: three
/// evaluations of `f`, components `[0, active)` integrated (the others must have zero
/// derivative and are carried along). The error norm is the RMS over the integrated
/// components ([`scaled_rms`]), as for Dormand-Prince.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn attempt_into<const N: usize>(
    a: &mut Attempt<N>,
    f: &mut impl FnMut(f64, &[f64; N], &mut [f64; N]),
    t0: f64,
    y0: &[f64; N],
    k1: &[f64; N],
    h: f64,
    scale: &[f64; N],
    rtol: f64,
    active: usize,
) {
    let active = active.min(N);
    a.t0 = t0;
    a.h = h;
    a.y0 = *y0;
    a.k[0] = *k1;
    let mut stage = *y0;
    for i in 0..active {
        stage[i] = y0[i] + h * C2 * a.k[0][i];
    }
    f(t0 + C2 * h, &stage, &mut a.k[1]);
    for i in 0..active {
        stage[i] = y0[i] + h * C3 * a.k[1][i];
    }
    f(t0 + C3 * h, &stage, &mut a.k[2]);
    for i in 0..active {
        stage[i] = y0[i] + h * (B[0] * a.k[0][i] + B[1] * a.k[1][i] + B[2] * a.k[2][i]);
    }
    f(t0 + h, &stage, &mut a.k[6]);
    a.y1 = stage;
    let k = &a.k;
    a.error = scaled_rms(a, scale, rtol, active, |i| {
        E[0] * k[0][i] + E[1] * k[1][i] + E[2] * k[2][i] + E[3] * k[6][i]
    });
}

/// The cubic Hermite interpolant of a step of [`attempt_into`] (values and derivatives
/// at both ends), written into `d` for the components `[0, active)`.
#[inline(always)]
pub fn dense_into<const N: usize>(a: &Attempt<N>, d: &mut Dense<N>, active: usize) {
    d.set_hermite(a.t0, a.h, &a.y0, &a.y1, &a.k[0], &a.k[6], active);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = -y: the local error of one 3rd-order step falls as h^4, and the Hermite dense
    /// output matches exp(-t) inside the step to 3rd order (local error h^4); the embedded
    /// estimate is of the 2nd-order solution, so it falls as h^3.
    #[test]
    fn exponential_decay_is_third_order_with_a_hermite_dense_output() {
        let mut f = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = -y[0];
        let mut run = |h: f64| {
            let mut a = Attempt::zeroed();
            attempt_into(&mut a, &mut f, 0.0, &[1.0], &[-1.0], h, &[0.0], 1.0, 1);
            let mut d = Dense::zeroed();
            dense_into(&a, &mut d, 1);
            let mid = d.at(0.5 * h)[0];
            assert_eq!(a.k[6][0], -a.y1[0], "FSAL stage is f(t0 + h, y1)");
            (
                (a.y1[0] - (-h).exp()).abs(),
                (mid - (-0.5 * h).exp()).abs(),
                a.error,
            )
        };
        let (e1, d1, r1) = run(0.1);
        let (e2, d2, r2) = run(0.05);
        assert!(
            e1 / e2 > 14.0 && e1 / e2 < 18.0,
            "step error ratio {}",
            e1 / e2
        );
        assert!(d1 / d2 > 12.0, "dense error ratio {}", d1 / d2);
        assert!(r1 / r2 > 7.0 && r1 / r2 < 9.0, "estimate ratio {}", r1 / r2);
    }
}
