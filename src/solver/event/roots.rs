//! The state-event search over an accepted step: indicator samples on the dense output,
//! the earliest sign change bracketed and refined by the Illinois method.

use super::*;

/// State-event search over one accepted step.
pub(super) struct Search<'a, S: EventModel<N, M, A>, const N: usize, const M: usize, const A: usize>
{
    pub(super) model: &'a S,
    pub(super) dense: &'a Dense<N>,
    pub(super) discrete: &'a [S::Discrete; A],
    pub(super) holds: &'a [S::Hold; A],
    pub(super) active: usize,
}

impl<const N: usize, const M: usize, const A: usize, S: EventModel<N, M, A>>
    Search<'_, S, N, M, A>
{
    pub(super) fn indicators(
        &self,
        inputs: &impl InputSignal<S::Input>,
        s: f64,
        y: &[f64; N],
    ) -> [f64; M] {
        self.model
            .event_indicators(s, y, self.discrete, &inputs.at(s), self.holds)
    }

    pub(super) fn state_at(&self, s: f64, t1: f64, y1: &[f64; N]) -> [f64; N] {
        if s >= t1 {
            *y1
        } else {
            with_active(self.active, |n| self.dense.at_active(s, n))
        }
    }

    /// The earliest indicator crossing in `(t0, t1]`, if any: the indicators are sampled
    /// at `SAMPLES` points and at each carrier kink, the first sub-interval where one turns
    /// negative is refined.
    /// `from` is the start `(t0, indicators at t0)`.
    pub(super) fn first_crossing(
        &self,
        inputs: &impl InputSignal<S::Input>,
        from: (f64, [f64; M]),
        t1: f64,
        y1: &[f64; N],
    ) -> Option<f64> {
        let (t0, mut g_prev) = from;
        let mut s_prev = t0;
        let mut sample = 1;
        let mut kink = self.model.next_indicator_kink(t0);
        loop {
            let uniform = if sample < SAMPLES {
                t0 + (t1 - t0) * sample as f64 / SAMPLES as f64
            } else {
                t1
            };
            let s = uniform.min(kink).min(t1);
            let y = self.state_at(s, t1, y1);
            let g = self.indicators(inputs, s, &y);
            if g.iter().any(|&v| v < 0.0) {
                // Where each indicator was last refined to (its crossing at the right end).
                let mut refined = [f64::NAN; M];
                let mut root = s;
                for i in (0..M).filter(|&i| g[i] < 0.0) {
                    refined[i] = self.refine(inputs, i, s_prev, g_prev[i], s, g[i]);
                    root = root.min(refined[i]);
                }
                // An indicator can dip below zero and come back between two samples (x
                // grazing an end stop reverses v inside the interval): whatever is
                // negative at the root crossed before it, so look again before it (not
                // the indicator whose crossing the root is: refined there already).
                for _ in 0..M {
                    let y = self.state_at(root, t1, y1);
                    let g_root = self.indicators(inputs, root, &y);
                    let mut earlier = root;
                    for i in (0..M).filter(|&i| g_root[i] < 0.0 && g_prev[i] >= 0.0) {
                        if refined[i] == root {
                            continue;
                        }
                        refined[i] = self.refine(inputs, i, s_prev, g_prev[i], root, g_root[i]);
                        earlier = earlier.min(refined[i]);
                    }
                    if earlier >= root - ROOT_TOLERANCE {
                        break;
                    }
                    root = earlier;
                }
                return Some(root);
            }
            if s >= t1 {
                return None;
            }
            if s == kink {
                kink = self.model.next_indicator_kink(s);
            }
            if s == uniform {
                sample += 1;
            }
            s_prev = s;
            g_prev = g;
        }
    }

    /// Illinois (modified regula falsi) on indicator `i` over `[a, b]` with `g(a) >= 0 >
    /// g(b)`; returns the right end of the final bracket (the indicator already negative).
    /// Only the components the indicator reads are interpolated.
    pub(super) fn refine(
        &self,
        inputs: &impl InputSignal<S::Input>,
        i: usize,
        mut a: f64,
        mut ga: f64,
        mut b: f64,
        mut gb: f64,
    ) -> f64 {
        if ga < 0.0 {
            return a;
        }
        let (from, to) = self.model.indicator_span(i);
        let mut y = self.dense.at_active(a, 0);
        let mut kept = 0i8;
        for _ in 0..200 {
            if b - a <= ROOT_TOLERANCE {
                break;
            }
            // Secant estimates close in on the root from one side while the other end of
            // the bracket stays put: kept half the tolerance inside the bracket, an
            // estimate next to the root crosses it and closes the bracket at once.
            let half = 0.5 * ROOT_TOLERANCE;
            let mut c = (b - gb * (b - a) / (gb - ga)).clamp(a + half, b - half);
            if !(c > a && c < b) {
                c = 0.5 * (a + b);
            }
            self.dense.range_at(c, from, to.min(self.active), &mut y);
            let gc = self
                .model
                .event_indicator(i, c, &y, self.discrete, &inputs.at(c), self.holds);
            if gc < 0.0 {
                b = c;
                gb = gc;
                if kept == 1 {
                    ga *= 0.5;
                }
                kept = 1;
            } else {
                a = c;
                ga = gc;
                if kept == -1 {
                    gb *= 0.5;
                }
                kept = -1;
            }
        }
        b
    }
}
