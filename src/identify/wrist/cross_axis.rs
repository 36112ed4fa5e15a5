//! What the two axes' residuals share: the structure that tells an effect of the common
//! supply from effects of each axis.
//!
//! Both axes draw on one supply (the paper's Fig. 2), each through its own valves, line
//! and cylinder. With a model that has every shared effect, what is left of the two axes'
//! prediction errors is each axis's own (sensor noise, each cylinder's own misfit), and
//! the two are uncorrelated. A supply that sags under the demand of both axes lowers the
//! pressures of whichever chambers are filling, on both axes at once: a model that
//! explains it per axis (a line, a leak) leaves a common part in both residuals.
//!
//! The statistic is the blocked test of `evidence.rs` (`mean_and_t`, `p_lower`) applied to it: per multiple-shooting
//! prediction of the validation window (each restarted from the measured state, so each
//! has its own error), the correlation of the two axes' residuals, Fisher-transformed
//! (`z = atanh r`, about normal whatever the residuals' own colour within a block); the
//! mean of `z` over the blocks, and a paired Student t between two models. The per-axis
//! residual is the sum of the axis's noise-normalised chamber pressure residuals: a supply
//! deficit lowers the filling chamber and leaves the exhausting one.

use super::shooting::Prediction;
use crate::identify::evidence::{mean_and_t, p_lower};

/// Per block, Fisher's z of the correlation between the two axes' residuals of `p`
/// (`noise`: each column's noise level); `None` unless both axes' chamber pressures are
/// scored. From the position alone the two motions share the reference and the carrier's
/// timing, so any misfit of either axis shows in both (a seal leak's own form left a
/// correlation of 0.9 between the two positions' residuals on a survey record).
pub fn block_correlations(p: &Prediction, noise: &[f64]) -> Option<Vec<f64>> {
    let x = axis_residual(p, noise, "x")?;
    let y = axis_residual(p, noise, "y")?;
    let mut ends: Vec<usize> = p.segment_starts.iter().skip(1).copied().collect();
    ends.push(p.samples.len());
    Some(
        p.segment_starts
            .iter()
            .zip(ends)
            .filter(|(a, b)| b - *a >= 4)
            .filter_map(|(&a, b)| correlation(&x[a..b], &y[a..b]))
            .map(|r| r.clamp(-0.999_999, 0.999_999).atanh())
            .collect(),
    )
}

/// [`block_correlations`] of a model's fit-window and validation-window predictions, in
/// that order: a residual diagnostic, taken on the estimation data too.
pub fn of_model(fit: &Prediction, validation: &Prediction, noise: &[f64]) -> Option<Vec<f64>> {
    let mut z = block_correlations(fit, noise)?;
    z.extend(block_correlations(validation, noise)?);
    Some(z)
}

/// How much common part a model leaves: the size of the mean of its blocks' z, whatever
/// its sign (a shared supply fitted too strong leaves a negative one).
pub fn common_part(z: &[f64]) -> f64 {
    mean(z).abs()
}

/// A paired one-sided test over the blocks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Paired {
    pub blocks: usize,
    pub mean: f64,
    pub t: f64,
    /// One-sided p value of "`a` leaves no more common part than `b`".
    pub p: f64,
}

/// Whether the model with blocks `a` leaves more common part than the one with `b`, block
/// by block: `d = s_a z_a - s_b z_b` with `s` the sign of each model's mean, so that the
/// mean of `d` is the difference of the two [`common_part`]s.
pub fn leaves_more(a: &[f64], b: &[f64]) -> Paired {
    let (sa, sb) = (mean(a).signum(), mean(b).signum());
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| sa * x - sb * y).collect();
    let (mean, _, t) = mean_and_t(&d);
    // The upper tail: "more" is a positive mean of `d`.
    let p = p_lower(-t, d.len());
    Paired {
        blocks: d.len(),
        mean,
        t,
        p,
    }
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// The residual of one axis (`prefix`): its two chamber pressures' noise-normalised sum.
fn axis_residual(p: &Prediction, noise: &[f64], prefix: &str) -> Option<Vec<f64>> {
    let column = |name: &str| {
        p.columns
            .iter()
            .position(|c| *c == format!("{prefix}.{name}"))
    };
    let (c1, c2) = (column("p1")?, column("p2")?);
    Some(
        (0..p.samples.len())
            .map(|k| p.residuals[c1][k] / noise[c1] + p.residuals[c2][k] / noise[c2])
            .collect(),
    )
}

/// Pearson correlation of two equally long series; `None` when either is constant.
fn correlation(a: &[f64], b: &[f64]) -> Option<f64> {
    let (ma, mb) = (mean(a), mean(b));
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma).powi(2);
        sbb += (y - mb).powi(2);
    }
    (saa > 0.0 && sbb > 0.0).then(|| sab / (saa * sbb).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_distr::StandardNormal;

    /// A two-axis prediction of `blocks` segments of 30 samples: white residuals of unit
    /// noise on every chamber, plus `common` times one shared series on x.p1 and y.p1.
    fn prediction(blocks: usize, common: f64, seed: u64) -> Prediction {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut normal = move || -> f64 { rng.sample(StandardNormal) };
        let n = 30 * blocks;
        let shared: Vec<f64> = (0..n).map(|_| normal()).collect();
        let columns = ["x.position", "x.p1", "x.p2", "y.position", "y.p1", "y.p2"];
        let residuals = columns
            .iter()
            .map(|c| {
                (0..n)
                    .map(|k| {
                        normal()
                            + if c.ends_with("p1") {
                                common * shared[k]
                            } else {
                                0.0
                            }
                    })
                    .collect()
            })
            .collect();
        Prediction {
            columns: columns.iter().map(|c| c.to_string()).collect(),
            samples: (0..n).collect(),
            predicted: vec![vec![0.0; n]; columns.len()],
            residuals,
            segment_starts: (0..blocks).map(|b| 30 * b).collect(),
        }
    }

    #[test]
    fn a_common_part_of_the_two_axes_is_seen_and_told_from_none() {
        let noise = [1.0; 6];
        let with = block_correlations(&prediction(40, 1.0, 1), &noise).unwrap();
        let without = block_correlations(&prediction(40, 0.0, 2), &noise).unwrap();
        assert_eq!((with.len(), without.len()), (40, 40));
        // x.p1 + x.p2 and y.p1 + y.p2 share one unit of variance of three: r = 1/3.
        let r = common_part(&with).tanh();
        assert!((r - 1.0 / 3.0).abs() < 0.08, "r = {r}");
        assert!(common_part(&without) < 0.08, "{}", common_part(&without));
        let more = leaves_more(&with, &without);
        assert!(more.p < 1e-4 && more.mean > 0.2, "{more:?}");
        let less = leaves_more(&without, &with);
        assert!(less.p > 0.99, "{less:?}");
    }

    #[test]
    fn independent_axes_leave_more_only_at_the_significance_level() {
        let noise = [1.0; 6];
        let trials = 400;
        let significant = (0..trials)
            .filter(|&s| {
                let a = block_correlations(&prediction(12, 0.0, 2 * s), &noise).unwrap();
                let b = block_correlations(&prediction(12, 0.0, 2 * s + 1), &noise).unwrap();
                leaves_more(&a, &b).p < 0.01
            })
            .count();
        // The sign of each mean is taken from the data, so the rate may exceed 1 % a little.
        assert!(significant <= 12, "{significant} of {trials}");
    }

    #[test]
    fn without_both_axes_pressures_there_is_no_structure_to_test() {
        let mut p = prediction(10, 1.0, 3);
        p.columns[5] = "y.velocity".into();
        assert!(block_correlations(&p, &[1.0; 6]).is_none());
    }
}
