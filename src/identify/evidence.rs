//! Out-of-sample evidence with an error bar: the decision rule of every identification kind.
//!
//! Two models are compared on the validation data cut into blocks (a wrist record: its
//! multiple-shooting predictions, each restarted from the measured state; the friction
//! rig: its strokes). Per block `b` the log ratio `d_b = ln(SSE_model,b / SSE_reference,b)`
//! of the two noise-normalised sums of squares is one paired observation; their mean and
//! its standard error give a one-sided Student t statistic over the `B` blocks. A model is
//! better when
//!
//! - its pooled validation RMSE is at least [`Rule::min_gain`] lower (the effect size: a
//!   wrong candidate that takes up a sliver of a real effect gains a little everywhere),
//! - the mean log ratio is significantly negative (`t < -t_{B-1}(1 - alpha)`), and
//! - it is lower in at least [`Rule::min_share_improved`] of the blocks (a gain that one
//!   stretch of the record carries is not a property of the rig).
//!
//! Two rivals are told apart only when their difference is significant in the same test.
//! The test is consistent: the same effect recorded longer gives more blocks of the same
//! expected log ratio, so `t` grows like `sqrt(B)` and the verdict can only firm up, while
//! the effect-size floor stays where it is.
//!
//! Blocks are not exactly independent (a position-only observer carries the pressures
//! from one prediction into the next; sensor noise is white, model error is not), so the
//! error bar is a lower bound; the threshold `alpha` = 1 % leaves room for that.

use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, StudentsT};

/// The thresholds of the rule.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rule {
    /// Least relative drop of the pooled validation RMSE (0.10 = 10 % lower).
    pub min_gain: f64,
    /// One-sided significance level of the blocked t test.
    pub alpha: f64,
    /// Least share of the blocks in which the better model is lower.
    pub min_share_improved: f64,
    /// Fewest blocks a verdict can rest on.
    pub min_blocks: usize,
}

impl Default for Rule {
    /// 10 %: far above what a wrong candidate's extra parameters gain on data they did not
    /// see, small enough not to miss an effect of half the size of the 20-30 % cases the
    /// survey draws. 1 %: a named effect is a claim about the rig a user acts on. Two
    /// thirds of the blocks: the gain is the rig's, not one stretch's. Six blocks: with
    /// fewer the t test has four degrees of freedom or less, its 1 % point rests on the
    /// log ratios being normal, and those of a model that is not the rig's are not (on a
    /// null survey record of 2.2 s from one position, four blocks gave t = -9.1 for a
    /// preloaded spring that was not there; no record of the seed-3 survey with fewer than
    /// six blocks had an effect named right).
    fn default() -> Self {
        Self {
            min_gain: 0.10,
            alpha: 0.01,
            min_share_improved: 2.0 / 3.0,
            min_blocks: 6,
        }
    }
}

/// The comparison of a model with a reference model on the same validation blocks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Evidence {
    pub blocks: usize,
    /// Relative drop of the pooled validation RMSE, `1 - sqrt(sum SSE_model / sum
    /// SSE_reference)` (negative: the model is worse).
    pub gain: f64,
    /// Mean over blocks of `ln(SSE_model / SSE_reference)`.
    pub mean_log_ratio: f64,
    /// Its standard error over the blocks.
    pub standard_error: f64,
    /// `mean_log_ratio / standard_error` (negative: the model is lower).
    pub t: f64,
    /// One-sided p value of "the model is not lower" (Student t, B - 1 degrees of freedom).
    pub p_lower: f64,
    /// Blocks in which the model's SSE is lower.
    pub improved: usize,
}

impl Evidence {
    /// `model` against `reference`: both the per-block sums of squares of the same blocks.
    pub fn between(reference: &[f64], model: &[f64]) -> Self {
        let pairs: Vec<(f64, f64)> = reference
            .iter()
            .zip(model)
            .map(|(&r, &m)| (r, m))
            .filter(|(r, m)| r.is_finite() && m.is_finite() && *r > 0.0 && *m > 0.0)
            .collect();
        let blocks = pairs.len();
        let d: Vec<f64> = pairs.iter().map(|(r, m)| (m / r).ln()).collect();
        let (mean, standard_error, t) = mean_and_t(&d);
        let sum = |f: fn(&(f64, f64)) -> f64| pairs.iter().map(f).sum::<f64>();
        let gain = if blocks > 0 {
            1.0 - (sum(|p| p.1) / sum(|p| p.0)).sqrt()
        } else {
            0.0
        };
        Self {
            blocks,
            gain,
            mean_log_ratio: mean,
            standard_error,
            t,
            p_lower: p_lower(t, blocks),
            improved: pairs.iter().filter(|(r, m)| m < r).count(),
        }
    }

    /// Whether the model is lower than the reference beyond chance (the t test alone).
    pub fn significantly_lower(&self, rule: &Rule) -> bool {
        self.blocks >= rule.min_blocks && self.p_lower < rule.alpha
    }

    /// Whether the model is higher than the reference beyond chance.
    pub fn significantly_higher(&self, rule: &Rule) -> bool {
        self.blocks >= rule.min_blocks && 1.0 - self.p_lower < rule.alpha
    }

    /// Whether the model earns its place over the reference: every part of the rule, or
    /// the parts it falls short of.
    pub fn verdict(&self, rule: &Rule) -> Verdict {
        let mut failed = Vec::new();
        if self.blocks < rule.min_blocks {
            failed.push(Shortfall::TooFewBlocks {
                blocks: self.blocks,
                needs: rule.min_blocks,
            });
        }
        if self.gain < rule.min_gain {
            failed.push(Shortfall::TooSmall {
                gain: self.gain,
                needs: rule.min_gain,
            });
        }
        if !self.significantly_lower(rule) {
            failed.push(Shortfall::NotSignificant {
                t: self.t,
                p: self.p_lower,
                alpha: rule.alpha,
            });
        }
        let share = self.improved as f64 / self.blocks.max(1) as f64;
        if share + 1e-12 < rule.min_share_improved {
            failed.push(Shortfall::RarelyLower {
                improved: self.improved,
                blocks: self.blocks,
                needs: rule.min_share_improved,
            });
        }
        if failed.is_empty() {
            Verdict::Passes
        } else {
            Verdict::Fails(failed)
        }
    }

    /// The figures in words.
    pub fn describe(&self) -> String {
        format!(
            "validation RMSE {:.1} % lower, lower in {} of {} blocks, t = {:.2} (p = {:.1e})",
            100.0 * self.gain,
            self.improved,
            self.blocks,
            self.t,
            self.p_lower
        )
    }
}

/// Power of the test at which [`Evidence::blocks_to_decide`] is asked: a record of the
/// length it gives decides nine times in ten if the rig is as this record shows it.
pub const DECIDING_POWER: f64 = 0.9;

/// Most blocks [`Evidence::blocks_to_decide`] looks for; beyond, no record would decide.
const MOST_BLOCKS: usize = 100_000;

impl Evidence {
    /// The fewest validation blocks with which a model that falls short of the rule only by
    /// its t test (or its number of blocks) would pass, with probability `power`, if the
    /// blocks to come have the mean log ratio and scatter of these: the smallest `B` with
    /// `sqrt(B) |mean| / sd >= t_{B-1}(1 - alpha) + t_{B-1}(power)` (the non-central t
    /// approximated by a shifted central one, as sample-size formulas do). The test's
    /// consistency is what makes this a prediction: the mean log ratio of a longer record
    /// is the same, its standard error shrinks like `1 / sqrt(B)`. `None` when more blocks
    /// would not change the verdict: the gain or the share of blocks improved falls short,
    /// the model is not lower on average, it passes already, or it would take more than
    /// 100 000 blocks.
    pub fn blocks_to_decide(&self, rule: &Rule, power: f64) -> Option<usize> {
        let Verdict::Fails(failed) = self.verdict(rule) else {
            return None;
        };
        let more_blocks_help = failed.iter().all(|f| {
            matches!(
                f,
                Shortfall::TooFewBlocks { .. } | Shortfall::NotSignificant { .. }
            )
        });
        let lower_on_average = self.mean_log_ratio < 0.0; // (false for NaN)
        if !more_blocks_help || !lower_on_average || self.blocks < 2 {
            return None;
        }
        let sd = self.standard_error * (self.blocks as f64).sqrt();
        let effect = -self.mean_log_ratio / sd;
        let quantile = |n: usize, p: f64| {
            StudentsT::new(0.0, 1.0, (n - 1) as f64)
                .map(|d| d.inverse_cdf(p))
                .unwrap_or(f64::INFINITY)
        };
        let decides = |n: usize| {
            effect * (n as f64).sqrt() >= quantile(n, 1.0 - rule.alpha) + quantile(n, power)
        };
        // The normal quantiles are below Student's: their sample size is a lower bound.
        let normal = statrs::distribution::Normal::standard();
        let z = normal.inverse_cdf(1.0 - rule.alpha) + normal.inverse_cdf(power);
        let lower = ((z / effect).powi(2).ceil() as usize).min(MOST_BLOCKS);
        let first = lower.max(rule.min_blocks).max(self.blocks + 1);
        (first..=MOST_BLOCKS).find(|&n| decides(n))
    }
}

/// A part of the [`Rule`] a model falls short of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shortfall {
    /// Fewer validation blocks than [`Rule::min_blocks`].
    TooFewBlocks { blocks: usize, needs: usize },
    /// A pooled gain below [`Rule::min_gain`].
    TooSmall { gain: f64, needs: f64 },
    /// The blocked t test not significant at [`Rule::alpha`].
    NotSignificant { t: f64, p: f64, alpha: f64 },
    /// Lower in fewer than [`Rule::min_share_improved`] of the blocks.
    RarelyLower {
        improved: usize,
        blocks: usize,
        needs: f64,
    },
}

impl std::fmt::Display for Shortfall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Shortfall::TooFewBlocks { blocks, needs } => {
                write!(f, "{blocks} validation blocks, needs {needs}")
            }
            Shortfall::TooSmall { gain, needs } => write!(
                f,
                "validation RMSE {:.1} % lower, needs {:.0} %",
                100.0 * gain,
                100.0 * needs
            ),
            Shortfall::NotSignificant { t, p, alpha } => write!(
                f,
                "not significant over the blocks (t = {t:.2}, p = {p:.2e}, needs p < {alpha})"
            ),
            Shortfall::RarelyLower {
                improved,
                blocks,
                needs,
            } => write!(
                f,
                "lower in {improved} of {blocks} blocks, needs {:.0} %",
                100.0 * needs
            ),
        }
    }
}

/// What the rule says of a model against its reference.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Every part of the rule holds: the model earns its place.
    Passes,
    /// The parts it falls short of (at least one).
    Fails(Vec<Shortfall>),
}

impl Verdict {
    pub fn passes(&self) -> bool {
        matches!(self, Verdict::Passes)
    }

    /// Why it fails, in words (`None` when it passes).
    pub fn reasons(&self) -> Option<String> {
        match self {
            Verdict::Passes => None,
            Verdict::Fails(failed) => Some(
                failed
                    .iter()
                    .map(Shortfall::to_string)
                    .collect::<Vec<_>>()
                    .join("; "),
            ),
        }
    }
}

/// The mean of the paired observations `d`, its standard error and its Student t (0 for
/// a mean of 0, infinite for a nonzero mean without scatter).
pub(crate) fn mean_and_t(d: &[f64]) -> (f64, f64, f64) {
    let n = d.len();
    let mean = d.iter().sum::<f64>() / n.max(1) as f64;
    let variance = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n.max(2) - 1) as f64;
    let standard_error = (variance / n.max(1) as f64).sqrt();
    let t = if standard_error > 0.0 {
        mean / standard_error
    } else if mean == 0.0 {
        0.0
    } else {
        mean.signum() * f64::INFINITY
    };
    (mean, standard_error, t)
}

/// One-sided p value of a t statistic over `blocks` paired observations: the probability
/// of a statistic this low or lower if the two models were equally good.
pub(crate) fn p_lower(t: f64, blocks: usize) -> f64 {
    if blocks < 2 || t.is_nan() {
        return 1.0;
    }
    if t == f64::NEG_INFINITY {
        return 0.0;
    }
    if t == f64::INFINITY {
        return 1.0;
    }
    StudentsT::new(0.0, 1.0, (blocks - 1) as f64)
        .map(|d| d.cdf(t))
        .unwrap_or(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Per-block sums of squares of white noise of unit variance, `n` samples a block,
    /// scaled by `scale`.
    fn blocks(count: usize, n: usize, scale: f64, seed: u64) -> Vec<f64> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..count)
            .map(|_| {
                (0..n)
                    .map(|_| {
                        // Box-Muller from two uniforms.
                        let (u, v): (f64, f64) = (rng.random(), rng.random());
                        let z = (-2.0 * (1.0 - u).ln()).sqrt() * (std::f64::consts::TAU * v).cos();
                        (scale * z).powi(2)
                    })
                    .sum()
            })
            .collect()
    }

    #[test]
    fn student_t_p_values_match_the_table() {
        // t_{0.99} with 9 and 30 degrees of freedom: 2.821 and 2.457 (any statistics table).
        assert!((p_lower(-2.821, 10) - 0.01).abs() < 2e-4);
        assert!((p_lower(-2.457, 31) - 0.01).abs() < 2e-4);
        assert!((p_lower(0.0, 10) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn equal_models_are_accepted_at_the_significance_level_only() {
        // Two models with the same error: the t test alone passes about alpha of the
        // time, the whole rule (with its effect-size floor) less often.
        let rule = Rule::default();
        let (mut significant, mut accepted) = (0, 0);
        let trials = 4000;
        for seed in 0..trials {
            let a = blocks(12, 30, 1.0, 2 * seed);
            let b = blocks(12, 30, 1.0, 2 * seed + 1);
            let e = Evidence::between(&a, &b);
            significant += usize::from(e.significantly_lower(&rule));
            accepted += usize::from(e.verdict(&rule).passes());
        }
        let rate = significant as f64 / trials as f64;
        assert!(
            (0.005..0.02).contains(&rate),
            "t test false positive rate {rate}"
        );
        let rate = accepted as f64 / trials as f64;
        assert!(rate < rule.alpha, "rule false positive rate {rate}");
    }

    #[test]
    fn a_model_that_is_lower_in_every_block_is_accepted_and_firmer_with_more_blocks() {
        let rule = Rule::default();
        let short = Evidence::between(&blocks(8, 30, 1.3, 1), &blocks(8, 30, 1.0, 2));
        let long = Evidence::between(&blocks(32, 30, 1.3, 3), &blocks(32, 30, 1.0, 4));
        assert!(short.verdict(&rule).passes(), "{short:?}");
        assert!(long.verdict(&rule).passes(), "{long:?}");
        // Same effect size (RMSE ratio 1/1.3, gain 23 %), four times the blocks: a larger |t|.
        assert!((short.gain - 0.23).abs() < 0.05 && (long.gain - 0.23).abs() < 0.03);
        assert!(long.t < short.t, "short {short:?}, long {long:?}");
    }

    #[test]
    fn a_gain_carried_by_one_block_is_refused() {
        let rule = Rule::default();
        let mut reference = vec![30.0; 12];
        let mut model = vec![30.5; 12];
        (reference[0], model[0]) = (300.0, 1.0);
        let e = Evidence::between(&reference, &model);
        assert!(e.gain > 0.1, "{e:?}");
        let why = e.verdict(&rule).reasons().expect("fails");
        assert!(
            why.contains("not significant") && why.contains("1 of 12"),
            "{why}"
        );
    }

    #[test]
    fn rivals_apart_only_when_their_difference_is_significant() {
        let rule = Rule::default();
        let a = blocks(20, 30, 1.0, 5);
        let close = blocks(20, 30, 1.02, 6);
        let far = blocks(20, 30, 1.5, 7);
        assert!(!Evidence::between(&a, &close).significantly_higher(&rule));
        assert!(Evidence::between(&a, &far).significantly_higher(&rule));
    }

    /// Evidence of 5 blocks whose log ratios have mean `mean` and standard deviation `sd`,
    /// lower in 4 of them with a 40 % gain: short of the rule by its blocks and t test only.
    fn short_of_blocks(mean: f64, sd: f64) -> Evidence {
        let (blocks, improved) = (5, 4);
        let standard_error = sd / (blocks as f64).sqrt();
        let t = mean / standard_error;
        Evidence {
            blocks,
            gain: 0.4,
            mean_log_ratio: mean,
            standard_error,
            t,
            p_lower: p_lower(t, blocks),
            improved,
        }
    }

    #[test]
    fn the_blocks_to_decide_give_the_power_asked_for() {
        // Monte Carlo: records of the suggested number of blocks, their log ratios drawn
        // normal with the evidence's mean and scatter, pass the t test at the asked power.
        let rule = Rule::default();
        let (mean, sd) = (-0.5, 1.0);
        let needed = short_of_blocks(mean, sd)
            .blocks_to_decide(&rule, DECIDING_POWER)
            .expect("more blocks decide");
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut normal = || {
            let (u, v): (f64, f64) = (rng.random(), rng.random());
            (-2.0 * (1.0 - u).ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        };
        let mut power = |n: usize| {
            let trials = 4000;
            let passed = (0..trials)
                .filter(|_| {
                    let d: Vec<f64> = (0..n).map(|_| mean + sd * normal()).collect();
                    let (_, _, t) = mean_and_t(&d);
                    p_lower(t, n) < rule.alpha
                })
                .count();
            passed as f64 / trials as f64
        };
        let at_needed = power(needed);
        assert!(
            (0.87..0.95).contains(&at_needed),
            "{needed} blocks: power {at_needed}"
        );
        let at_fewer = power(needed * 2 / 3);
        assert!(
            at_fewer < 0.85,
            "{} blocks: power {at_fewer}",
            needed * 2 / 3
        );
        // For a small effect the count approaches the normal sample-size formula
        // ((z_0.99 + z_0.9) sd / |mean|)^2 = (3.6079 / 0.05)^2 = 5207.
        let small = short_of_blocks(-0.05, 1.0)
            .blocks_to_decide(&rule, DECIDING_POWER)
            .expect("decidable");
        assert!((5207..5230).contains(&small), "{small}");
    }

    #[test]
    fn more_blocks_are_not_asked_for_where_they_would_not_decide() {
        let rule = Rule::default();
        // Worse on average, a gain below the floor, or already passing: no count.
        assert_eq!(
            short_of_blocks(0.2, 1.0).blocks_to_decide(&rule, DECIDING_POWER),
            None
        );
        let small_gain = Evidence {
            gain: 0.05,
            ..short_of_blocks(-0.5, 1.0)
        };
        assert_eq!(small_gain.blocks_to_decide(&rule, DECIDING_POWER), None);
        let passing = Evidence::between(&blocks(12, 30, 1.5, 8), &blocks(12, 30, 1.0, 9));
        assert!(passing.verdict(&rule).passes());
        assert_eq!(passing.blocks_to_decide(&rule, DECIDING_POWER), None);
    }
}
