//! Dormand-Prince 5(4) (Dormand & Prince 1980; Hairer, Norsett & Wanner, Solving ODE I,
//! section II.5): an explicit Runge-Kutta pair of orders 5 and 4 with the FSAL property
//! (six new evaluations per accepted step), an embedded error estimate and a 4th-order
//! continuous extension (dense output) that costs no extra evaluation.
//!
//! Written here rather than taken from a crate: the event loop needs single steps it drives
//! itself (attempt, inspect the dense output, cut at an event, restart), on `[f64; N]`
//! without allocation; the ODE crates on crates.io own the integration loop or need
//! heap/`nalgebra` state per step.

/// Nodes c_i.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
/// Coefficients a_ij (row i, columns 0..i).
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    // Row 7 is the 5th-order solution itself (FSAL).
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Error weights: b_i (order 5) minus b*_i (order 4).
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// Weights of the dense-output correction term (Hairer's `contd5`).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// One attempted step from `(t0, y0)` over `h`: the 5th-order result, the stages and the
/// scaled error norm (accept when `error <= 1`).
#[derive(Debug, Clone, Copy)]
pub struct Attempt<const N: usize> {
    pub t0: f64,
    pub h: f64,
    pub y0: [f64; N],
    pub y1: [f64; N],
    /// Stage derivatives k1..k7; k7 = f(t0 + h, y1) is the next step's k1 (FSAL).
    pub k: [[f64; N]; 7],
    pub error: f64,
}

impl<const N: usize> Attempt<N> {
    /// An empty attempt, to be filled by [`attempt_into`].
    pub fn zeroed() -> Self {
        Self {
            t0: 0.0,
            h: 0.0,
            y0: [0.0; N],
            y1: [0.0; N],
            k: [[0.0; N]; 7],
            error: 0.0,
        }
    }
}

/// Attempts one step. `k1 = f(t0, y0)` is given (FSAL); six evaluations of `f`. The error
/// of component i is scaled by `rtol * (scale[i] + max(|y0_i|, |y1_i|))` (RMS norm).
pub fn attempt<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N], &mut [f64; N]),
    t0: f64,
    y0: &[f64; N],
    k1: &[f64; N],
    h: f64,
    scale: &[f64; N],
    rtol: f64,
) -> Attempt<N> {
    let mut a = Attempt::zeroed();
    attempt_into(&mut a, f, t0, y0, k1, h, scale, rtol, N);
    a
}

/// [`attempt`] written into `a` (no copy of the stages on return), integrating only the
/// components `[0, active)`: the others must have zero derivative (`f` writes zeros there)
/// and are carried along unchanged, so they cost no stage arithmetic and do not dilute the
/// error norm (the RMS is over the `active` components). With `active == N` this is
/// [`attempt`].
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
    // Inert components keep y0 in every stage.
    let mut stage = *y0;
    // Each stage combines only the stages before it with their non-zero a_ij, written out
    // so the inner loops unroll.
    for s in 1..7 {
        let row = &A[s];
        let k = &a.k;
        match s {
            1 => combine(&mut stage, y0, h, [row[0]], [&k[0]], active),
            2 => combine(&mut stage, y0, h, [row[0], row[1]], [&k[0], &k[1]], active),
            3 => combine(
                &mut stage,
                y0,
                h,
                [row[0], row[1], row[2]],
                [&k[0], &k[1], &k[2]],
                active,
            ),
            4 => combine(
                &mut stage,
                y0,
                h,
                [row[0], row[1], row[2], row[3]],
                [&k[0], &k[1], &k[2], &k[3]],
                active,
            ),
            5 => combine(
                &mut stage,
                y0,
                h,
                [row[0], row[1], row[2], row[3], row[4]],
                [&k[0], &k[1], &k[2], &k[3], &k[4]],
                active,
            ),
            // Row 7 (the 5th-order solution) has a_72 = 0.
            _ => combine(
                &mut stage,
                y0,
                h,
                [row[0], row[2], row[3], row[4], row[5]],
                [&k[0], &k[2], &k[3], &k[4], &k[5]],
                active,
            ),
        }
        f(t0 + C[s] * h, &stage, &mut a.k[s]);
    }
    a.y1 = stage;
    a.error = error_norm(a, scale, rtol, active);
}

/// `y0 + h * sum_j a_j k_j` for the components `[0, active)`.
#[inline(always)]
fn combine<const N: usize, const S: usize>(
    out: &mut [f64; N],
    y0: &[f64; N],
    h: f64,
    a: [f64; S],
    k: [&[f64; N]; S],
    active: usize,
) {
    for i in 0..active {
        let mut acc = 0.0;
        for j in 0..S {
            acc += a[j] * k[j][i];
        }
        out[i] = y0[i] + h * acc;
    }
}

/// The RMS error norm of a completed step over the components `[0, active)` (`y1` is the
/// 5th-order solution).
#[inline(always)]
fn error_norm<const N: usize>(a: &Attempt<N>, scale: &[f64; N], rtol: f64, active: usize) -> f64 {
    let k = &a.k;
    // E[1] = 0.
    scaled_rms(a, scale, rtol, active, |i| {
        E[0] * k[0][i]
            + E[2] * k[2][i]
            + E[3] * k[3][i]
            + E[4] * k[4][i]
            + E[5] * k[5][i]
            + E[6] * k[6][i]
    })
}

/// RMS over the components `[0, active)` of `h * err(i)`, each scaled by
/// `rtol * (scale[i] + max(|y0_i|, |y1_i|))`: the error norm of either embedded pair
/// (`err(i)`: the difference of its two solutions' weights applied to the stages).
#[inline(always)]
pub fn scaled_rms<const N: usize>(
    a: &Attempt<N>,
    scale: &[f64; N],
    rtol: f64,
    active: usize,
    err: impl Fn(usize) -> f64,
) -> f64 {
    let mut sum = 0.0;
    for (i, ((s, y0), y1)) in scale.iter().zip(&a.y0).zip(&a.y1).enumerate().take(active) {
        let sc = rtol * (s + y0.abs().max(y1.abs()));
        let r = a.h * err(i) / sc;
        sum += r * r;
    }
    (sum / active as f64).sqrt()
}

/// The continuous extension of an accepted step: `y(t)` for `t` in `[t0, t0 + h]`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Dense<const N: usize> {
    pub t0: f64,
    pub h: f64,
    #[serde(with = "rows")]
    r: [[f64; N]; 5],
}

/// Serde for `[[f64; N]; M]` of any `N` (serde's own arrays stop at 32 and are not const
/// generic): a flat sequence, its length checked on the way back.
mod rows {
    use serde::{de::Error, Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer, const N: usize, const M: usize>(
        rows: &[[f64; N]; M],
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(rows.iter().flatten())
    }

    pub fn deserialize<'de, D: Deserializer<'de>, const N: usize, const M: usize>(
        deserializer: D,
    ) -> Result<[[f64; N]; M], D::Error> {
        let flat = Vec::<f64>::deserialize(deserializer)?;
        if flat.len() != N * M {
            return Err(D::Error::invalid_length(flat.len(), &"N * M values"));
        }
        Ok(std::array::from_fn(|i| {
            std::array::from_fn(|j| flat[i * N + j])
        }))
    }
}

/// Serde for `[T; N]` of any `N` (serde's own arrays are not const generic): a sequence,
/// its length checked on the way back.
pub mod array {
    use serde::{de::Error, Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer, T: Serialize, const N: usize>(
        values: &[T; N],
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(values.iter())
    }

    pub fn deserialize<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
        deserializer: D,
    ) -> Result<[T; N], D::Error> {
        let values = Vec::<T>::deserialize(deserializer)?;
        let len = values.len();
        values
            .try_into()
            .map_err(|_| D::Error::invalid_length(len, &"N values"))
    }
}

impl<const N: usize> Attempt<N> {
    /// Dense output of this step (Hairer's 4th-order interpolant).
    pub fn dense(&self) -> Dense<N> {
        let mut d = Dense {
            t0: 0.0,
            h: 0.0,
            r: [[0.0; N]; 5],
        };
        self.dense_into(&mut d, N);
        d
    }

    /// [`Attempt::dense`] written into `d`, for the components `[0, active)` of
    /// [`attempt_into`]; the inert ones interpolate to their constant value.
    #[inline(always)]
    pub fn dense_into(&self, d: &mut Dense<N>, active: usize) {
        let active = active.min(N);
        let h = self.h;
        d.t0 = self.t0;
        d.h = h;
        let r = &mut d.r;
        r[0] = self.y0;
        for i in 0..active {
            let ydiff = self.y1[i] - self.y0[i];
            let bspl = h * self.k[0][i] - ydiff;
            r[1][i] = ydiff;
            r[2][i] = bspl;
            r[3][i] = ydiff - h * self.k[6][i] - bspl;
            let mut acc = 0.0;
            for (s, ks) in self.k.iter().enumerate() {
                acc += D[s] * ks[i];
            }
            r[4][i] = h * acc;
        }
        for row in &mut r[1..] {
            row[active..].fill(0.0);
        }
    }
}

impl<const N: usize> Dense<N> {
    /// An empty dense output, to be filled by [`Attempt::dense_into`] or
    /// [`Dense::set_hermite`].
    pub fn zeroed() -> Self {
        Self {
            t0: 0.0,
            h: 0.0,
            r: [[0.0; N]; 5],
        }
    }

    /// The cubic Hermite interpolant through `(t0, y0, dy0)` and `(t0 + h, y1, dy1)` for
    /// the components `[0, active)` (the others constant): Hairer's form of the dense
    /// output with the 4th-order correction term zero.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn set_hermite(
        &mut self,
        t0: f64,
        h: f64,
        y0: &[f64; N],
        y1: &[f64; N],
        dy0: &[f64; N],
        dy1: &[f64; N],
        active: usize,
    ) {
        let active = active.min(N);
        self.t0 = t0;
        self.h = h;
        let r = &mut self.r;
        r[0] = *y0;
        for i in 0..active {
            let ydiff = y1[i] - y0[i];
            let bspl = h * dy0[i] - ydiff;
            r[1][i] = ydiff;
            r[2][i] = bspl;
            r[3][i] = ydiff - h * dy1[i] - bspl;
            r[4][i] = 0.0;
        }
        for row in &mut r[1..] {
            row[active..].fill(0.0);
        }
    }

    /// End of the step.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }

    /// The interpolated state at `t` (exact at both ends of the step).
    #[inline]
    pub fn at(&self, t: f64) -> [f64; N] {
        self.at_active(t, N)
    }

    /// The interpolated state at `t`, the polynomial evaluated only for the components
    /// `[0, active)` (the others are constant over the step: `dense_into`).
    #[inline(always)]
    pub fn at_active(&self, t: f64, active: usize) -> [f64; N] {
        let s = (t - self.t0) / self.h;
        let s1 = 1.0 - s;
        let r = &self.r;
        let mut y = r[0];
        for i in 0..active.min(N) {
            y[i] = r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * r[4][i])));
        }
        y
    }

    /// Components `[from, to)` of the interpolated state at `t`, written into `y` (the
    /// others left as they are): what an event indicator of one part of the state needs.
    #[inline]
    pub fn range_at(&self, t: f64, from: usize, to: usize, y: &mut [f64; N]) {
        let s = (t - self.t0) / self.h;
        let s1 = 1.0 - s;
        let r = &self.r;
        for i in from..to.min(N) {
            y[i] = r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * r[4][i])));
        }
    }
}

/// Step-size controller of Hairer's DOPRI5 (PI control, beta = 0.04): keeps its state
/// between steps, so an event or a communication point does not reset it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Controller {
    error_old: f64,
}

impl Default for Controller {
    fn default() -> Self {
        Self { error_old: 1e-4 }
    }
}

const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;
const ALPHA: f64 = 0.2 - 0.75 * BETA;
const GROW_MAX: f64 = 10.0;
const SHRINK_MAX: f64 = 0.2;

impl Controller {
    /// The next step after an accepted step of length `h` with error norm `error`.
    pub fn accepted(&mut self, h: f64, error: f64) -> f64 {
        let error = error.max(1e-10);
        // error^-ALPHA * error_old^BETA, with one exp instead of two powf.
        let factor = SAFETY * (BETA * self.error_old.ln() - ALPHA * error.ln()).exp();
        self.error_old = error.max(1e-4);
        h * factor.clamp(SHRINK_MAX, GROW_MAX)
    }

    /// The retry after a rejected step of length `h` with error norm `error > 1`.
    pub fn rejected(&self, h: f64, error: f64) -> f64 {
        let factor = SAFETY * (-0.2 * error.ln()).exp();
        h * factor.clamp(SHRINK_MAX, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = -y: the 5th-order step error of one step h is O(h^6); the dense output matches
    /// exp(-t) to 4th order inside the step.
    #[test]
    fn exponential_decay_is_fifth_order_with_fourth_order_dense_output() {
        let mut f = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = -y[0];
        let mut err = |h: f64| {
            let a = attempt(&mut f, 0.0, &[1.0], &[-1.0], h, &[1.0], 1e-6);
            let mid = a.dense().at(0.5 * h)[0];
            ((a.y1[0] - (-h).exp()).abs(), (mid - (-0.5 * h).exp()).abs())
        };
        let (e1, d1) = err(0.1);
        let (e2, d2) = err(0.05);
        // Local error of a p-th order method falls as 2^(p+1) when h halves.
        assert!(e1 / e2 > 50.0, "step error ratio {}", e1 / e2);
        assert!(d1 / d2 > 25.0, "dense error ratio {}", d1 / d2);
    }

    /// Components with zero derivative left out of the arithmetic (`active`) change
    /// nothing in the others: the same 5th-order result and dense output bit for bit, the
    /// inert components carried unchanged, and the RMS error norm taken over the
    /// integrated components only (here sqrt(N / active) times the norm over all N, whose
    /// extra terms are zero).
    #[test]
    fn inert_components_are_carried_and_left_out_of_the_norm() {
        const N: usize = 6;
        let mut f = |_t: f64, y: &[f64; N], dy: &mut [f64; N]| {
            *dy = [0.0; N];
            dy[0] = -y[0] + y[1];
            dy[1] = -2.0 * y[1];
        };
        let y0 = [1.0, 0.5, 3.0, -4.0, 7.0, 0.25];
        let mut k1 = [0.0; N];
        f(0.0, &y0, &mut k1);
        let scale = [1.0; N];
        let full = attempt(&mut f, 0.0, &y0, &k1, 0.1, &scale, 1e-6);
        let mut part = Attempt::zeroed();
        attempt_into(&mut part, &mut f, 0.0, &y0, &k1, 0.1, &scale, 1e-6, 2);
        assert_eq!(part.y1, full.y1);
        assert_eq!(&part.y1[2..], &y0[2..]);
        let ratio = part.error / full.error;
        assert!((ratio - (N as f64 / 2.0).sqrt()).abs() < 1e-12, "{ratio}");
        let mut dense = full.dense();
        part.dense_into(&mut dense, 2);
        for s in [0.0, 0.3, 0.7, 1.0] {
            let t = 0.1 * s;
            assert_eq!(dense.at_active(t, 2), full.dense().at(t));
        }
    }
}
