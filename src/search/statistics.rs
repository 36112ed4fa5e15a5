//! Confidence intervals for Monte-Carlo search figures, all at the 95 % level:
//! - a success probability: the Wilson score interval (Wilson 1927; method 3 of Newcombe
//!   1998), which keeps its coverage near 0 and 1 where the normal interval collapses;
//! - a quantile of the time-to-find: a distribution-free interval between two order
//!   statistics, whose ranks come from the exact binomial distribution of the number of
//!   samples below the true quantile (Conover, Practical Nonparametric Statistics, s. 3.2).
//!
//! A trial that never finds the hole has time-to-find +infinity: it is still a sample, so a
//! quantile is "not reached" (None) exactly when its order statistic is infinite.

/// Two-sided 95 % normal quantile.
pub const Z95: f64 = 1.959_963_984_540_054;
/// Confidence level of every interval here.
pub const LEVEL: f64 = 0.95;

/// Wilson score interval of a binomial proportion `successes / trials` (`trials > 0`).
pub fn wilson_interval(successes: usize, trials: usize) -> [f64; 2] {
    assert!(
        trials > 0 && successes <= trials,
        "need 0 <= successes <= trials > 0"
    );
    let n = trials as f64;
    let p = successes as f64 / n;
    let z2 = Z95 * Z95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z95 / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    // At 0 and n successes the bound is exactly 0 (1); rounding would leave 1e-18.
    let lo = if successes == 0 {
        0.0
    } else {
        (centre - half).max(0.0)
    };
    let hi = if successes == trials {
        1.0
    } else {
        (centre + half).min(1.0)
    };
    [lo, hi]
}

/// A quantile estimate with its distribution-free interval; `None` = not reached (infinite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuantileEstimate {
    pub value: Option<f64>,
    pub interval: [Option<f64>; 2],
}

/// Sample `q`-quantile of `sorted` (ascending, may end in +inf) as the order statistic of rank
/// ceil(n q), with the 95 % interval between the order statistics of ranks `lo` and `hi`.
/// A rank beyond the sample (possible for small n) gives an open end: lower bound `None`
/// means "below the smallest sample" is not excluded, reported as `Some(0)` since times are
/// non-negative; upper bound `None` means unbounded.
pub fn quantile(sorted: &[f64], q: f64) -> QuantileEstimate {
    assert!(!sorted.is_empty() && q > 0.0 && q < 1.0);
    debug_assert!(sorted.windows(2).all(|w| w[0] <= w[1]), "sorted input");
    let n = sorted.len();
    let finite = |x: f64| x.is_finite().then_some(x);
    let rank = ((n as f64 * q).ceil() as usize).clamp(1, n);
    let (lo, hi) = order_statistic_ranks(n, q);
    QuantileEstimate {
        value: finite(sorted[rank - 1]),
        interval: [
            if lo == 0 {
                Some(0.0)
            } else {
                finite(sorted[lo - 1])
            },
            if hi > n { None } else { finite(sorted[hi - 1]) },
        ],
    }
}

/// 1-based ranks (l, u) with P(X_(l) <= xi_q < X_(u)) >= 95 % for any continuous
/// distribution: the number B of samples below xi_q is Binomial(n, q), and the interval
/// holds when l <= B < u. Chosen as symmetric in tail probability as the discreteness allows
/// (each tail <= 2.5 %). l = 0 or u = n + 1 mean the sample cannot bound that side.
pub fn order_statistic_ranks(n: usize, q: f64) -> (usize, usize) {
    let cdf = binomial_cdf(n, q);
    let tail = (1.0 - LEVEL) / 2.0;
    // Largest l with P(B < l) <= tail: P(B <= l - 1) = cdf[l - 1].
    let mut l = 0;
    while l < n && cdf[l] <= tail {
        l += 1;
    }
    // Smallest u with P(B >= u) <= tail: 1 - cdf[u - 1] <= tail.
    let mut u = n + 1;
    while u > 1 && 1.0 - cdf[u - 2] <= tail {
        u -= 1;
    }
    (l, u)
}

/// cdf[k] = P(B <= k) for B ~ Binomial(n, q), k = 0..=n. The pmf is built in log space so
/// that large n (1e5 and more) does not underflow.
fn binomial_cdf(n: usize, q: f64) -> Vec<f64> {
    let ln_ratio = (q / (1.0 - q)).ln();
    let mut ln_pmf = Vec::with_capacity(n + 1);
    let mut current = n as f64 * (1.0 - q).ln();
    ln_pmf.push(current);
    for k in 0..n {
        current += ((n - k) as f64 / (k + 1) as f64).ln() + ln_ratio;
        ln_pmf.push(current);
    }
    let peak = ln_pmf.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let weights: Vec<f64> = ln_pmf.iter().map(|&l| (l - peak).exp()).collect();
    let total: f64 = weights.iter().sum();
    let mut sum = 0.0;
    weights
        .iter()
        .map(|w| {
            sum += w / total;
            sum.min(1.0)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval_matches_newcombe_1998_table() {
        // Newcombe (1998), Stat. Med. 17:857, Table II, method 3 (score, no correction).
        let close =
            |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 5e-5 && (a[1] - b[1]).abs() < 5e-5;
        assert!(close(wilson_interval(81, 263), [0.2553, 0.3662]));
        assert!(close(wilson_interval(15, 148), [0.0624, 0.1605]));
        assert!(close(wilson_interval(0, 20), [0.0, 0.1611]));
        assert!(close(wilson_interval(1, 29), [0.0061, 0.1718]));
    }

    #[test]
    fn median_ranks_match_the_classical_table() {
        // Conover's table / the usual rule: n = 100 -> 40th to 61st observation;
        // n = 20 -> 6th to 15th.
        assert_eq!(order_statistic_ranks(100, 0.5), (40, 61));
        assert_eq!(order_statistic_ranks(20, 0.5), (6, 15));
        // Too few samples to bound a 90th percentile from above.
        assert_eq!(order_statistic_ranks(10, 0.9).1, 11);
    }

    #[test]
    fn quantile_interval_covers_the_true_quantile_95_percent_of_the_time() {
        // Exponential(1) samples: true median ln 2. Deterministic LCG draws.
        let mut state = 12345u64;
        let mut uniform = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let truth = 2f64.ln();
        let runs = 2000;
        let mut covered = 0;
        for _ in 0..runs {
            let mut x: Vec<f64> = (0..50).map(|_| -uniform().ln()).collect();
            x.sort_by(f64::total_cmp);
            let e = quantile(&x, 0.5);
            if e.interval[0].unwrap() <= truth && truth <= e.interval[1].unwrap() {
                covered += 1;
            }
        }
        let rate = covered as f64 / runs as f64;
        assert!((0.94..0.985).contains(&rate), "coverage {rate}");
    }

    #[test]
    fn unreached_quantiles_are_none() {
        let x = [0.1, 0.2, f64::INFINITY, f64::INFINITY];
        assert_eq!(quantile(&x, 0.5).value, Some(0.2));
        assert_eq!(quantile(&x, 0.9).value, None);
    }
}
