//! The noise level of a measured column, which weighs every column of the multiple-shooting
//! score (`pipeline/problem.rs`: each residual is divided by it) and sets the floor the whiteness
//! test compares against.
//!
//! The m-th difference of white noise of standard deviation sigma has variance
//! `C(2m, m) sigma^2` (the squared binomial coefficients sum to it); its median absolute
//! value, divided by `0.6745 sqrt(C(2m, m))`, estimates sigma, and the median ignores the
//! few samples where the PWM makes a pressure jump. The signal adds to every order: a
//! vibration of amplitude A and angular frequency w sampled every h contributes about
//! `A (w h)^m` to the m-th difference. At the paper's 3 ms and 14 Hz carrier, w h = 0.26:
//! a 100 um vibration adds 7 um to the second difference, 0.5 um to the fourth and 0.03
//! um to the sixth. On the synthetic records (2 um, 500 Pa) the second difference alone
//! put the position noise at 4-8 um, which weighted the positions 4-16 times too little
//! against the pressures. Each order's estimate is biased upwards by the signal only, so
//! the smallest over m = 2..=6 is kept.

/// The orders of difference tried.
const ORDERS: std::ops::RangeInclusive<usize> = 2..=6;

/// Binomial coefficient C(n, k).
fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |c, i| c * (n - i) as f64 / (i + 1) as f64)
}

/// The m-th differences of `values`.
fn differences(values: &[f64], m: usize) -> Vec<f64> {
    let mut d = values.to_vec();
    for _ in 0..m {
        d = d.windows(2).map(|w| w[1] - w[0]).collect();
    }
    d
}

/// Sigma from the median absolute m-th difference; `None` when too few samples.
fn from_order(values: &[f64], m: usize) -> Option<f64> {
    let mut d: Vec<f64> = differences(values, m).into_iter().map(f64::abs).collect();
    if d.is_empty() {
        return None;
    }
    let mid = d.len() / 2;
    d.select_nth_unstable_by(mid, f64::total_cmp);
    Some(d[mid] / (0.6745 * binomial(2 * m, m).sqrt()))
}

/// The noise standard deviation of `values` (SI), at least `f64::MIN_POSITIVE`; 1 when
/// there are too few samples to tell.
pub fn level(values: &[f64]) -> f64 {
    ORDERS
        .filter_map(|m| from_order(values, m))
        .fold(None, |best: Option<f64>, s| {
            Some(best.map_or(s, |b| b.min(s)))
        })
        .map_or(1.0, |s| s.max(f64::MIN_POSITIVE))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    fn noisy(signal: impl Fn(f64) -> f64, sigma: f64, seed: u64) -> Vec<f64> {
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let noise = Normal::new(0.0, sigma).unwrap();
        (0..1300)
            .map(|k| signal(0.003 * k as f64) + noise.sample(&mut rng))
            .collect()
    }

    #[test]
    fn the_variance_of_a_difference_of_white_noise_is_the_central_binomial() {
        // Sum of squared binomial coefficients C(m, j)^2 over j = C(2m, m).
        for m in 1..8 {
            let sum: f64 = (0..=m).map(|j| binomial(m, j).powi(2)).sum();
            assert!((sum - binomial(2 * m, m)).abs() < 1e-9, "{m}");
        }
    }

    #[test]
    fn white_noise_under_a_carrier_vibration_is_measured_at_its_level() {
        // 2 um of noise under a 100 um, 14 Hz vibration sampled at 3 ms (the wrist's
        // position): the second difference alone reads the vibration as 3 um of noise
        // (its amplitude of 7 um, through the median).
        let w = 2.0 * std::f64::consts::PI * 14.0;
        let v = noisy(|t| 1e-4 * (w * t).sin(), 2e-6, 7);
        let s = level(&v);
        assert!((s / 2e-6 - 1.0).abs() < 0.1, "{s}");
        let second = from_order(&v, 2).unwrap();
        assert!(second > 1.3 * 2e-6, "{second}");
        // Noise alone: every order estimates it (each within 15 %: about three of its
        // standard errors at 1300 samples, 4 % over 40 seeds).
        let v = noisy(|_| 0.0, 500.0, 8);
        for m in ORDERS {
            let s = from_order(&v, m).unwrap();
            assert!((s / 500.0 - 1.0).abs() < 0.15, "order {m}: {s}");
        }
    }
}
