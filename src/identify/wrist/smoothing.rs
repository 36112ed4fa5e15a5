//! Smoothing and differentiation of sampled signals by local quadratic least squares: at
//! each sample, a parabola fitted to the `2 half + 1` samples around it (by their actual
//! times, so non-uniform sampling is fine) gives the value, the first and the second
//! derivative. On uniform samples this is the Savitzky-Golay filter of order 2.

/// Value, first and second derivative of a signal at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Local {
    pub value: f64,
    pub rate: f64,
    pub curvature: f64,
}

/// Local quadratic fits of `values` at `times` with half-width `half` samples. The first and
/// last `half` samples use the nearest full window (the parabola is evaluated off-centre).
pub fn local_quadratic(times: &[f64], values: &[f64], half: usize) -> Vec<Local> {
    assert_eq!(times.len(), values.len());
    let n = times.len();
    let width = 2 * half + 1;
    assert!(n >= width, "need at least {width} samples");
    (0..n)
        .map(|i| {
            let start = i.saturating_sub(half).min(n - width);
            fit(
                &times[start..start + width],
                &values[start..start + width],
                times[i],
            )
        })
        .collect()
}

/// Least-squares parabola through the points, evaluated at `t0`.
fn fit(times: &[f64], values: &[f64], t0: f64) -> Local {
    // Normal equations of c0 + c1 s + c2 s^2 with s = t - t0, scaled by the window span so
    // the matrix is well conditioned.
    let span = (times[times.len() - 1] - times[0]).max(f64::MIN_POSITIVE);
    let mut m = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    for (&t, &v) in times.iter().zip(values) {
        let s = (t - t0) / span;
        let basis = [1.0, s, s * s];
        for r in 0..3 {
            for c in 0..3 {
                m[r][c] += basis[r] * basis[c];
            }
            b[r] += basis[r] * v;
        }
    }
    let c = super::regression::solve3(&m, &b).unwrap_or([values[values.len() / 2], 0.0, 0.0]);
    Local {
        value: c[0],
        rate: c[1] / span,
        curvature: 2.0 * c[2] / (span * span),
    }
}
