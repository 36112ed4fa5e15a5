//! Residual analysis: autocorrelation against the 99 % band, a whiteness number, correlation
//! and cross-correlation with other signals, and a simple spectrum.
//!
//! A residual is given as *segments*: contiguous stretches of samples (one run, one record,
//! the samples between two excluded stretches). Lagged products are summed within a segment
//! only, never across the joint between two segments, and the sums are pooled over all
//! segments (the usual pooled estimator for several records of one process).

/// Quantile of the standard normal for a two-sided 99 % band.
pub const Z_99: f64 = 2.576;

/// Number of lags over which whiteness is judged unless a caller says otherwise. At the
/// friction rig's 100 Hz this is 0.2 s; at the wrist's 3 ms sampling, 60 ms (most of a
/// carrier period at 14-16 Hz).
pub const DEFAULT_LAGS: usize = 20;

/// Normalised autocorrelation r_0..=r_max_lag of the residual (r_0 = 1), pooled over the
/// segments; the mean over all samples is removed first.
pub fn autocorrelation(segments: &[&[f64]], max_lag: usize) -> Vec<f64> {
    let n: usize = segments.iter().map(|s| s.len()).sum();
    if n == 0 {
        return vec![0.0; max_lag + 1];
    }
    let mean = segments.iter().flat_map(|s| s.iter()).sum::<f64>() / n as f64;
    let lagged = |k: usize| -> f64 {
        segments
            .iter()
            .filter(|s| s.len() > k)
            .map(|s| {
                s.iter()
                    .zip(&s[k..])
                    .map(|(a, b)| (a - mean) * (b - mean))
                    .sum::<f64>()
            })
            .sum()
    };
    let energy = lagged(0);
    if energy <= 0.0 {
        return (0..=max_lag)
            .map(|k| if k == 0 { 1.0 } else { 0.0 })
            .collect();
    }
    (0..=max_lag).map(|k| lagged(k) / energy).collect()
}

/// Half-width of the 99 % band of the autocorrelation of white noise of `n` samples:
/// 2.576 / sqrt(n).
pub fn band_99(n: usize) -> f64 {
    Z_99 / (n.max(1) as f64).sqrt()
}

/// Whiteness summary of a residual.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Whiteness {
    /// Fraction of the lags 1..=L whose autocorrelation lies inside the 99 % band
    /// +-2.576/sqrt(N): about 0.99 for white noise, 0 for a strongly coloured residual.
    pub fraction_inside: f64,
    /// Mean of r_k^2 over the lags 1..=L: a graded measure that still moves when every lag
    /// is outside the band (lower is whiter; about 1/N for white noise).
    pub mean_square: f64,
    pub lags: usize,
    pub samples: usize,
}

/// Whiteness of the residual over lags 1..=`lags`.
pub fn whiteness(segments: &[&[f64]], lags: usize) -> Whiteness {
    let samples: usize = segments.iter().map(|s| s.len()).sum();
    let r = autocorrelation(segments, lags);
    let band = band_99(samples);
    let tail = &r[1..];
    let inside = tail.iter().filter(|r| r.abs() <= band).count();
    Whiteness {
        fraction_inside: inside as f64 / lags.max(1) as f64,
        mean_square: tail.iter().map(|r| r * r).sum::<f64>() / lags.max(1) as f64,
        lags,
        samples,
    }
}

/// Pearson correlation of two equally long signals; 0 when either is constant.
pub fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    if n < 2 {
        return 0.0;
    }
    let mean = |s: &[f64]| s[..n].iter().sum::<f64>() / n as f64;
    let (ma, mb) = (mean(a), mean(b));
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a[..n].iter().zip(&b[..n]) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    if saa <= 0.0 || sbb <= 0.0 {
        0.0
    } else {
        sab / (saa * sbb).sqrt()
    }
}

/// Cross-correlation c_k = corr(residual_t, signal_{t-k}) for k = -max_lag..=max_lag, pooled
/// over segments like [`autocorrelation`]: a signal leading the residual shows at k > 0.
/// `residual` and `signal` are split into the same segments.
pub fn cross_correlation(residual: &[&[f64]], signal: &[&[f64]], max_lag: usize) -> Vec<f64> {
    let n: usize = residual.iter().map(|s| s.len()).sum();
    if n == 0 {
        return vec![0.0; 2 * max_lag + 1];
    }
    let mean = |segs: &[&[f64]]| segs.iter().flat_map(|s| s.iter()).sum::<f64>() / n as f64;
    let (me, ms) = (mean(residual), mean(signal));
    let energy = |segs: &[&[f64]], m: f64| {
        segs.iter()
            .flat_map(|s| s.iter())
            .map(|v| (v - m) * (v - m))
            .sum::<f64>()
    };
    let norm = (energy(residual, me) * energy(signal, ms)).sqrt();
    if norm <= 0.0 {
        return vec![0.0; 2 * max_lag + 1];
    }
    let lag_sum = |k: isize| -> f64 {
        residual
            .iter()
            .zip(signal)
            .map(|(e, s)| {
                let len = e.len().min(s.len());
                let shift = k.unsigned_abs();
                if shift >= len {
                    return 0.0;
                }
                (0..len - shift)
                    .map(|i| {
                        let (ie, is) = if k >= 0 {
                            (i + shift, i)
                        } else {
                            (i, i + shift)
                        };
                        (e[ie] - me) * (s[is] - ms)
                    })
                    .sum::<f64>()
            })
            .sum()
    };
    let max = max_lag as isize;
    (-max..=max).map(|k| lag_sum(k) / norm).collect()
}

/// One-sided periodogram of a uniformly sampled signal (sample interval `dt`) at `bins`
/// frequencies from 0 to Nyquist: (frequency in Hz, power density in unit^2/Hz), mean
/// removed, no window (`dft.rs`). Meant for finding a dominant line in a residual, not for
/// precision spectral estimation.
pub fn periodogram(signal: &[f64], dt: f64, bins: usize) -> Vec<(f64, f64)> {
    let n = signal.len();
    if n < 2 || bins == 0 || dt <= 0.0 {
        return Vec::new();
    }
    let mean = signal.iter().sum::<f64>() / n as f64;
    let centred: Vec<f64> = signal.iter().map(|x| x - mean).collect();
    // Bin b at b / (period dt): from 0 to Nyquist in `bins` steps.
    let period = 2 * (bins - 1).max(1);
    crate::dft::on_grid(&centred, period)
        .iter()
        .take(bins)
        .enumerate()
        .map(|(b, x)| {
            (
                b as f64 / (period as f64 * dt),
                2.0 * dt * x.norm_sqr() / n as f64,
            )
        })
        .collect()
}

/// Fraction of the residual's energy explained by a least-squares fit on the given
/// regressors: the (uncentred) R^2 of the Lagrange-multiplier (score) test for omitted
/// terms. `n R^2` is asymptotically chi^2 with `regressors.len()` degrees of freedom when
/// the terms are absent and the residual is white. Uncentred, because a residual's mean is
/// itself something a candidate (a constant load) can explain. Used to rank candidate
/// effects by how much of the baseline residual their own terms (the sensitivities of the
/// model output to the effect's parameters) can explain, before fitting any of them.
pub fn explained_fraction(residual: &[f64], regressors: &[Vec<f64>]) -> f64 {
    let n = residual.len();
    let k = regressors.len();
    if n <= k || k == 0 {
        return 0.0;
    }
    let design = nalgebra::DMatrix::from_fn(n, k, |i, j| regressors[j][i]);
    let y = nalgebra::DVector::from_column_slice(residual);
    let Ok(solution) = design.clone().svd(true, true).solve(&y, 1e-12) else {
        return 0.0;
    };
    let fitted = &design * solution;
    let total = y.norm_squared();
    let left = (&y - fitted).norm_squared();
    if total <= 0.0 {
        0.0
    } else {
        (1.0 - left / total).clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic pseudo-random sequence (xorshift), uniform in [-0.5, 0.5).
    fn noise(n: usize, mut seed: u64) -> Vec<f64> {
        (0..n)
            .map(|_| {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect()
    }

    #[test]
    fn white_noise_is_white_and_a_random_walk_is_not() {
        let e = noise(20_000, 7);
        let w = whiteness(&[&e], 20);
        // 99 % band: about one lag in a hundred outside.
        assert!(w.fraction_inside >= 0.9, "{w:?}");
        let walk: Vec<f64> = e
            .iter()
            .scan(0.0, |s, v| {
                *s += v;
                Some(*s)
            })
            .collect();
        let w = whiteness(&[&walk], 20);
        assert_eq!(w.fraction_inside, 0.0);
        assert!(w.mean_square > 0.5);
    }

    #[test]
    fn autocorrelation_of_a_moving_average_matches_theory() {
        // e_t = w_t + w_{t-1}: r_1 = 1/2, r_2 = 0.
        let w = noise(50_001, 3);
        let e: Vec<f64> = w.windows(2).map(|p| p[0] + p[1]).collect();
        let r = autocorrelation(&[&e], 2);
        assert!((r[1] - 0.5).abs() < 0.02, "{r:?}");
        assert!(r[2].abs() < 0.02, "{r:?}");
    }

    #[test]
    fn lags_never_cross_a_segment_joint() {
        // Two constant-offset segments: within each the residual alternates, so r_1 = -1
        // exactly; joining them would add a product across the joint.
        let a = [1.0, -1.0, 1.0, -1.0];
        let b = [-1.0, 1.0, -1.0, 1.0];
        let r = autocorrelation(&[&a, &b], 1);
        assert!((r[1] + 0.75).abs() < 1e-12, "{r:?}"); // 6 products of -1 over 8 samples
    }

    #[test]
    fn cross_correlation_finds_the_delay() {
        let s = noise(10_000, 11);
        // Residual = signal delayed by 3 samples.
        let e: Vec<f64> = (0..s.len())
            .map(|i| if i >= 3 { s[i - 3] } else { 0.0 })
            .collect();
        let c = cross_correlation(&[&e], &[&s], 5);
        let best = (0..c.len()).max_by(|&i, &j| c[i].total_cmp(&c[j])).unwrap();
        assert_eq!(best as isize - 5, 3);
        assert!(c[best] > 0.99);
    }

    #[test]
    fn periodogram_finds_a_sine() {
        let dt = 0.003;
        let s: Vec<f64> = (0..3000)
            .map(|i| (2.0 * std::f64::consts::PI * 14.0 * i as f64 * dt).sin())
            .collect();
        let p = periodogram(&s, dt, 801);
        let peak = p.iter().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
        assert!((peak.0 - 14.0).abs() < 0.25, "{peak:?}");
    }

    #[test]
    fn explained_fraction_sees_an_omitted_term_only_when_present() {
        let x = noise(5000, 5);
        let e = noise(5000, 9);
        let with: Vec<f64> = x.iter().zip(&e).map(|(x, e)| 3.0 * x + e).collect();
        // 3 x carries 9 / 10 of the energy (x and e have the same variance).
        assert!((explained_fraction(&with, std::slice::from_ref(&x)) - 0.9).abs() < 0.02);
        assert!(explained_fraction(&e, &[x]) < 0.01);
    }

    #[test]
    fn band_is_2_576_over_root_n() {
        assert!((band_99(10_000) - 0.02576).abs() < 1e-12);
    }
}
