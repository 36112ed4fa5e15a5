//! One event-accurate integration: the step loop between events, the dense output, time
//! events, and the state handed to the caller at output points.

use super::*;

/// The last step: its dense output (valid up to where the step ended, an event may have
/// cut it short), the discrete state held at its start and, per axis, a discrete change
/// inside it that left the right-hand side alone (a comparator crossing: the step goes on
/// through it; a second one on the same axis ends the step like any other event).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(bound(
    serialize = "D: serde::Serialize",
    deserialize = "D: serde::de::DeserializeOwned"
))]
pub(super) struct Segment<const N: usize, const A: usize, D> {
    pub(super) dense: Dense<N>,
    #[serde(with = "dopri::array")]
    pub(super) discrete: [D; A],
    #[serde(with = "dopri::array")]
    pub(super) switches: [Option<(f64, D)>; A],
}

/// One event-accurate integration of a system of `N` states and `A` parts, with the
/// discrete state `D` and held branch `H` of its parts (by default the wrist's axes').
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(bound(
    serialize = "D: serde::Serialize, H: serde::Serialize",
    deserialize = "D: serde::de::DeserializeOwned, H: serde::de::DeserializeOwned"
))]
pub(super) struct Core<const N: usize, const A: usize, D = AxisDiscrete, H = SlipHold> {
    /// Where the integration is (may be ahead of the caller's time).
    pub(super) t: f64,
    pub(super) state: State<N, A, D>,
    /// f(t, state) with the current discrete state (first stage of the next step, FSAL).
    #[serde(with = "dopri::array")]
    pub(super) k1: [f64; N],
    /// Friction branches held over the steps until the next event.
    #[serde(with = "dopri::array")]
    pub(super) holds: [H; A],
    /// Step the controller proposes next.
    pub(super) h: f64,
    pub(super) controller: Controller,
    pub(super) segment: Option<Segment<N, A, D>>,
    pub(super) evaluations: u64,
    pub(super) events: u64,
    pub(super) steps: u64,
    pub(super) rejected: u64,
    pub(super) zeno: ZenoGuard,
    /// Per axis, which discrete state the caller was last given. On a continuation the
    /// caller still holds it (`EventIntegrator::advance` checked), and it changes only at
    /// events: an output point inside the same step copies nothing but the continuous
    /// state. Not part of a snapshot: a restored integrator writes afresh.
    #[serde(skip, default = "nothing_written")]
    pub(super) written: [Option<Written>; A],
}

/// Which discrete state of the integration an output point got: the one held at the
/// start of accepted step `step`, its switch inside that step, or the state at its end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Written {
    Start(u64),
    Switch(u64),
    End(u64),
}

pub(super) fn nothing_written<const A: usize>() -> [Option<Written>; A] {
    [None; A]
}

/// Runs `f` with the number of integrated components; the paper's count as a constant, so
/// the loops of the stage arithmetic and the dense output over it unroll.
#[inline(always)]
pub(super) fn with_active<R>(active: usize, f: impl FnOnce(usize) -> R) -> R {
    if active == PAPER_STATES {
        f(PAPER_STATES)
    } else {
        f(active)
    }
}

impl<
        const N: usize,
        const A: usize,
        D: Copy + PartialEq + Default,
        H: Copy + PartialEq + Default,
    > Core<N, A, D, H>
{
    pub(super) fn new() -> Self {
        Self {
            t: 0.0,
            state: State {
                y: [0.0; N],
                discrete: [D::default(); A],
            },
            k1: [0.0; N],
            holds: [H::default(); A],
            h: FIRST_STEP,
            controller: Controller::default(),
            segment: None,
            evaluations: 0,
            events: 0,
            steps: 0,
            rejected: 0,
            zeno: ZenoGuard::default(),
            written: [None; A],
        }
    }

    /// Evaluations, events, accepted and rejected steps, Zeno-guard steps.
    pub(super) fn counts(&self) -> (u64, u64, u64, u64, u64) {
        (
            self.evaluations,
            self.events,
            self.steps,
            self.rejected,
            self.zeno.triggered,
        )
    }

    /// Starts from `(t, state)`, its discrete updates at `t` already applied.
    pub(super) fn restart<const M: usize, I>(
        &mut self,
        model: &impl EventModel<N, M, A, Discrete = D, Hold = H, Input = I>,
        t: f64,
        state: State<N, A, D>,
        at: &I,
    ) {
        self.t = t;
        self.state = state;
        self.segment = None;
        self.written = [None; A];
        self.k1 = self.rhs(model, at);
    }

    /// Takes the friction branches from the current state and evaluates the right-hand
    /// side there (after a restart or an event).
    pub(super) fn rhs<const M: usize, I>(
        &mut self,
        model: &impl EventModel<N, M, A, Discrete = D, Hold = H, Input = I>,
        at: &I,
    ) -> [f64; N] {
        self.holds = model.holds(&self.state, at);
        let mut dy = [0.0; N];
        let s = &self.state;
        model.derivatives_held(&s.y, &s.discrete, at, &self.holds, &mut dy);
        self.evaluations += 1;
        dy
    }

    pub(super) fn advance_to<const M: usize, I>(
        &mut self,
        model: &impl EventModel<N, M, A, Discrete = D, Hold = H, Input = I>,
        inputs: &impl InputSignal<I>,
        rtol: f64,
        t_end: f64,
    ) -> Result<(), OutOfDomain> {
        while self.t < t_end {
            self.step(model, inputs, rtol)?;
        }
        Ok(())
    }

    /// Where the step should end, at most `h`: a little past the nearest crossing that
    /// the indicators, linearised along the current derivative, predict for an event that
    /// changes the right-hand side. The step would be cut there anyway, and its error
    /// estimate would see the branch continued beyond the crossing and reject it. Never
    /// below `MIN_PREDICTED` of `h`, so a poor prediction cannot stall the integration.
    /// Also returns the indicators at the start of the step.
    pub(super) fn predicted_crossing<
        const M: usize,
        S: EventModel<N, M, A, Discrete = D, Hold = H>,
    >(
        &self,
        model: &S,
        inputs: &impl InputSignal<S::Input>,
        h: f64,
    ) -> (f64, [f64; M]) {
        let (t, y) = (self.t, &self.state.y);
        let discrete = &self.state.discrete;
        let g0 = model.event_indicators(t, y, discrete, &inputs.at(t), &self.holds);
        let dt = PROBE * h;
        let mut probe = *y;
        for (p, k) in probe.iter_mut().zip(&self.k1).take(model.active()) {
            *p += dt * k;
        }
        let at = inputs.at(t + dt);
        let g1 = model.event_indicators(t + dt, &probe, discrete, &at, &self.holds);
        let mut limit = h;
        for i in (0..M).filter(|&i| S::switches_dynamics(i)) {
            let rate = (g1[i] - g0[i]) / dt;
            if rate < 0.0 && g0[i] > 0.0 {
                limit = limit.min(PREDICTION_MARGIN * g0[i] / -rate);
            }
        }
        (limit.max(MIN_PREDICTED * h), g0)
    }

    /// Writes the state at `t` in the last step (or the current state at its end). An
    /// interpolated state is confined to the model's domain (`confine`). `discrete` is
    /// the caller's discrete state as written last (a continuation): only an axis whose
    /// discrete state is another one than the one written last is copied, and it is
    /// marked in `copied`.
    pub(super) fn write_state_at<const M: usize>(
        &mut self,
        model: &impl EventModel<N, M, A, Discrete = D, Hold = H>,
        t: f64,
        y: &mut [f64; N],
        discrete: &mut [D; A],
        copied: &mut [bool; A],
    ) {
        let step = self.steps;
        for (i, d) in discrete.iter_mut().enumerate() {
            let (which, from) = match &self.segment {
                Some(s) if t < self.t => match &s.switches[i] {
                    Some((ts, switched)) if *ts <= t => (Written::Switch(step), switched),
                    _ => (Written::Start(step), &s.discrete[i]),
                },
                _ => (Written::End(step), &self.state.discrete[i]),
            };
            if self.written[i] != Some(which) {
                *d = *from;
                self.written[i] = Some(which);
                copied[i] = true;
            }
        }
        match &self.segment {
            Some(s) if t < self.t => {
                *y = with_active(model.active(), |n| s.dense.at_active(t, n));
                model.confine(y);
            }
            _ => *y = self.state.y,
        }
    }

    /// One accepted step, ending at the first event in it, if any.
    pub(super) fn step<const M: usize, S: EventModel<N, M, A, Discrete = D, Hold = H>>(
        &mut self,
        model: &S,
        inputs: &impl InputSignal<S::Input>,
        rtol: f64,
    ) -> Result<(), OutOfDomain> {
        let t = self.t;
        let active = model.active();
        let time_event = next_time_event(model, &self.state.discrete, inputs, t);
        let holds = self.holds;
        // Borrowed, not copied: the discrete state is a few hundred bytes (the valves'
        // pending transitions).
        let discrete = &self.state.discrete;
        let mut f = |ts: f64, y: &[f64; N], dy: &mut [f64; N]| {
            model.derivatives_held(y, discrete, &inputs.at(ts), &holds, dy);
        };
        let scale = model.state_scales();
        let mut h = self.h.min(MAX_STEP);
        // Shortened steps (to a predicted crossing or a time event) say nothing against
        // the controller's step, which is kept for the next one.
        let mut shortened = false;
        let (predicted, g_start) = self.predicted_crossing(model, inputs, h);
        if predicted < h {
            h = predicted;
            shortened = true;
        }
        let mut to_time_event = false;
        if t + h >= time_event {
            h = time_event - t;
            shortened = true;
            to_time_event = true;
        }
        let mut rejected = false;
        let mut attempt = Attempt::zeroed();
        // An event-limited step (shortened well below the controller's step) first tries
        // Bogacki-Shampine 3(2): half the evaluations, and at this length its error is
        // within tolerance; if not, the step is taken by DP5 as any other.
        let cheap = shortened && h <= CHEAP_FRACTION * self.h && {
            let (y0, k1) = (&self.state.y, &self.k1);
            with_active(active, |n| {
                bogacki::attempt_into(&mut attempt, &mut f, t, y0, k1, h, &scale, rtol, n);
            });
            self.evaluations += 3;
            attempt.error <= 1.0
        };
        if !cheap {
            loop {
                let y0 = &self.state.y;
                let k1 = &self.k1;
                with_active(active, |n| {
                    dopri::attempt_into(&mut attempt, &mut f, t, y0, k1, h, &scale, rtol, n);
                });
                self.evaluations += 6;
                if attempt.error <= 1.0 || (h <= MIN_STEP && attempt.error.is_finite()) {
                    break;
                }
                // Only a state outside the model's domain (a negative pressure or volume)
                // gives a non-finite error even on the shortest step: the integration
                // cannot go on, and the caller decides what that means (a trial parameter
                // set of a fit is one that cannot be simulated, an FMU step an error).
                if h <= MIN_STEP {
                    return Err(OutOfDomain {
                        time: t,
                        step: h,
                        state: self.state.y.to_vec(),
                    });
                }
                h = self.controller.rejected(h, attempt.error).max(MIN_STEP);
                shortened = false;
                to_time_event = false;
                rejected = true;
                self.rejected += 1;
            }
        }
        self.steps += 1;
        // A cheap step says nothing to the DP5 controller: its step stays as it was.
        if !cheap {
            let proposed = self.controller.accepted(h, attempt.error);
            self.h = if shortened && !rejected {
                proposed.max(self.h)
            } else {
                proposed
            };
        }
        let t1 = if to_time_event { time_event } else { t + h };
        let segment = self.segment.get_or_insert_with(|| Segment {
            dense: Dense::zeroed(),
            discrete: *discrete,
            switches: [None; A],
        });
        if cheap {
            with_active(active, |n| {
                bogacki::dense_into(&attempt, &mut segment.dense, n)
            });
        } else {
            with_active(active, |n| attempt.dense_into(&mut segment.dense, n));
        }
        segment.discrete = *discrete;
        segment.switches = [None; A];
        let detect = !self.zeno.suspended();
        let mut from = (t, g_start);
        let mut current = *discrete;
        let mut switched = false;
        // The first event that changes the right-hand side ends the step; comparator
        // crossings before it are applied where they are and the search goes on.
        let event = loop {
            let search = Search {
                model,
                dense: &segment.dense,
                discrete: &current,
                holds: &holds,
                active,
            };
            let Some(te) = detect
                .then(|| search.first_crossing(inputs, from, t1, &attempt.y1))
                .flatten()
            else {
                break None;
            };
            let y = if te < t1 {
                with_active(active, |n| segment.dense.at_active(te, n))
            } else {
                attempt.y1
            };
            let before = State {
                y,
                discrete: current,
            };
            let mut after = before;
            let at = inputs.at(te);
            model.apply_events(te, &mut after, &at, &holds);
            self.events += 1;
            self.zeno.record(te);
            let changed: [bool; A] = std::array::from_fn(|i| after.discrete[i] != current[i]);
            let goes_on = te < t1
                && (0..A).all(|i| !changed[i] || segment.switches[i].is_none())
                && model.same_dynamics(&before, &after)
                && model.holds(&after, &at) == holds
                && next_time_event(model, &after.discrete, inputs, te) > t1;
            if !goes_on {
                break Some((te, after));
            }
            for i in (0..A).filter(|&i| changed[i]) {
                segment.switches[i] = Some((te, after.discrete[i]));
            }
            current = after.discrete;
            switched = true;
            let g = model.event_indicators(te, &y, &current, &at, &holds);
            from = (te, g);
        };
        match event {
            Some((te, after)) => {
                self.t = te;
                self.state = after;
                self.k1 = self.rhs(model, &inputs.at(te));
            }
            None if to_time_event => {
                self.t = t1;
                self.state = State {
                    y: attempt.y1,
                    discrete: current,
                };
                let at = inputs.at(t1);
                model.apply_events(t1, &mut self.state, &at, &holds);
                self.events += 1;
                self.zeno.record(t1);
                self.k1 = self.rhs(model, &at);
            }
            None => {
                self.t = t1;
                self.state.y = attempt.y1;
                if switched {
                    self.state.discrete = current;
                }
                self.k1 = attempt.k[6];
            }
        }
        Ok(())
    }
}

/// The earliest time event after `t`: one the discrete state scheduled (a spool
/// movement) or an input sample.
pub(super) fn next_time_event<const N: usize, const M: usize, const A: usize, S>(
    model: &S,
    discrete: &[S::Discrete; A],
    inputs: &impl InputSignal<S::Input>,
    t: f64,
) -> f64
where
    S: EventModel<N, M, A>,
{
    let scheduled = model
        .next_scheduled_event(discrete)
        .unwrap_or(f64::INFINITY);
    let input = inputs.next_change_after(t).unwrap_or(f64::INFINITY);
    scheduled.min(input)
}
