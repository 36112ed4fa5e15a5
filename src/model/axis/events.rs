//! The event interface of one axis: the indicators whose sign change marks a switch of
//! the discrete state or of a branch of the right-hand side, the friction branch held over
//! a solver step, and the carrier's kinks.

use super::*;

/// Number of event indicators of one axis (see [`AxisModel::event_indicators`]).
pub const AXIS_INDICATORS: usize = 4;

/// Whether the event of each indicator changes the right-hand side at once: the comparator
/// (`[0]`) only commands the valves, whose spools move tau_on / tau_off later; the others
/// switch the friction branch or the stick/slip mode where they cross.
pub const INDICATOR_SWITCHES_DYNAMICS: [bool; AXIS_INDICATORS] = [false, true, true, true];

/// The branch of the Fig. 4 friction law a sliding piston is on, held over a solver step
/// so the right-hand side is smooth within it: the direction of the friction (sign of v)
/// and whether the speed is on the plateau `|v| <= fv` of the breakaway force. Leaving
/// either branch is an event (indicators `[1]` and `[3]`).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct SlipHold {
    /// +1 or -1: the sign of v, or at v = 0 (breakaway) the sign of the drive.
    pub direction: f64,
    /// Whether `|v| <= fv`: the full breakaway force acts.
    pub plateau: bool,
}

/// What an event-accurate solver needs from an axis: indicators whose sign change marks a
/// switch of the discrete state or of a branch of the right-hand side, the carrier's kinks,
/// the right-hand side on held branches, and the discrete updates at an event. The physics
/// of each switch stays here; the solver only locates the zero crossings.
impl AxisModel {
    /// The friction branch at the start of a step (see [`SlipHold`]).
    pub fn slip_hold(&self, y: &AxisState, input: AxisInput) -> SlipHold {
        let direction = if y[V] != 0.0 {
            y[V].signum()
        } else {
            self.drive(y, input).signum()
        };
        SlipHold {
            direction,
            plateau: y[V].abs() <= self.piston_at(y).friction.plateau_velocity,
        }
    }

    /// Fig. 4 friction on a held branch (the law `law` of the current chamber pressures):
    /// the analytic continuation of that branch, so a step that overshoots a branch change
    /// by a little stays smooth until the event.
    #[inline]
    pub(super) fn held_friction<S: Real>(law: &FrictionLaw<S>, v: S, hold: &SlipHold) -> S {
        let magnitude = if hold.plateau {
            law.breakaway()
        } else {
            // Below fv (past the event, before the solver has found it) the exponential is
            // continued by its 2nd-order Taylor polynomial: C2 at fv, but bounded, where
            // exp(+fs |v|) would overflow on a long step through v = 0.
            let z = (v * hold.direction - law.plateau_velocity) * -law.decay_rate;
            let decay = if z.value() <= 0.0 {
                z.exp()
            } else {
                z * (z * 0.5 + 1.0) + 1.0
            };
            law.coulomb + law.stiction * decay
        };
        magnitude * hold.direction
    }

    /// The acceleration of eq. (9) on the held friction branch while sliding (`None` while
    /// stuck: the model's zero stands).
    #[inline]
    pub fn held_acceleration<S: Real>(
        &self,
        y: &[S; AXIS_STATES],
        d: &AxisDiscrete,
        input: AxisInput<S>,
        hold: &SlipHold,
    ) -> Option<S> {
        if d.mode == Mode::Stick {
            return None;
        }
        let p = &self.piston;
        let v = y[V];
        let friction = Self::held_friction(&self.friction_at(y), v, hold);
        Some((self.drive(y, input) - v * p.viscous - friction) / p.mass)
    }

    /// Event indicators at `(t, y)` for the discrete state `d` and the branch `hold` of the
    /// step: each is >= 0 while both agree with the continuous state, and an event is where
    /// one falls below zero.
    /// - `[0]` comparator (eq. 3): `u - E(t)` while S1 = +1, `E(t) - u` while S1 = -1;
    /// - `[1]` sliding: `v * direction` (the velocity passes through zero: the piston
    ///   sticks or the friction reverses, Fig. 4); stuck: breakaway force minus the force
    ///   that would free the piston (`Piston::breaks_loose`);
    /// - `[2]` sliding: `half_stroke - |x|` (end stop); stuck: 1 (none);
    /// - `[3]` sliding: the speed leaves the plateau `|v| <= fv` of Fig. 4 or comes back to
    ///   it (a kink of the friction law, no discrete change); stuck: 1 (none).
    pub fn event_indicators(
        &self,
        t: f64,
        y: &AxisState,
        input: AxisInput,
        d: &AxisDiscrete,
        hold: &SlipHold,
    ) -> [f64; AXIS_INDICATORS] {
        std::array::from_fn(|i| self.event_indicator(i, t, y, input, d, hold))
    }

    /// Indicator `i` of [`event_indicators`](Self::event_indicators) alone: the root
    /// finding refines one indicator at a time, and the comparator's (the one refined most)
    /// needs neither the friction law nor the drive.
    #[inline]
    pub fn event_indicator(
        &self,
        i: usize,
        t: f64,
        y: &AxisState,
        input: AxisInput,
        d: &AxisDiscrete,
        hold: &SlipHold,
    ) -> f64 {
        if i == 0 {
            let g = self.control(y, input) - self.carrier(t);
            return if d.s1 { g } else { -g };
        }
        let h = self.piston.half_stroke;
        match (d.mode, i) {
            (Mode::Slip, 1) => y[V] * hold.direction,
            (Mode::Slip, 2) => h - y[X].abs(),
            (Mode::Slip, _) => {
                let speed = y[V] * hold.direction;
                let fv = self.friction_at(y).plateau_velocity;
                if hold.plateau {
                    fv - speed
                } else {
                    speed - fv
                }
            }
            (Mode::Stick, 1) => {
                let drive = self.drive(y, input);
                // At an end stop only a force pulling away from it frees the piston.
                let freeing = if y[X] >= h {
                    -drive
                } else if y[X] <= -h {
                    drive
                } else {
                    drive.abs()
                };
                self.friction_at(y).breakaway() - freeing
            }
            (Mode::Stick, _) => 1.0,
        }
    }

    /// Discrete updates of the piston at an event, given the branch of the step that led
    /// to it: a stuck piston driven hard enough breaks loose; a sliding one that reached an
    /// end stop stops there (inelastic impact); one whose velocity passed through zero
    /// under a force static friction can hold sticks. Returns whether the mode changed.
    pub fn apply_motion_event(
        &self,
        y: &mut AxisState,
        input: AxisInput,
        d: &mut AxisDiscrete,
        hold: &SlipHold,
    ) -> bool {
        if d.mode == Mode::Stick {
            return self.release_if_driven(y, input, d);
        }
        let h = self.piston.half_stroke;
        let piston = self.piston_at(y);
        if y[X].abs() >= h || piston.sticks(hold.direction, y[V], self.drive(y, input)) {
            y[X] = y[X].clamp(-h, h);
            y[V] = 0.0;
            d.mode = Mode::Stick;
            return true;
        }
        false
    }
    /// The first kink of the carrier E(t) (eq. 2: its peaks at Tc/4 and troughs at 3Tc/4)
    /// strictly after `t`. Between kinks E is linear, so the comparator indicator is as
    /// smooth as u there.
    pub fn next_carrier_kink(&self, t: f64) -> f64 {
        // Kinks sit at phases n/2 + 1/4: integers of q = 2 t f - 1/2.
        let q = 2.0 * t * self.carrier_frequency - 0.5;
        let next = (q.floor() + 1.0 + 0.5) / (2.0 * self.carrier_frequency);
        if next > t {
            next
        } else {
            (q.floor() + 2.0 + 0.5) / (2.0 * self.carrier_frequency)
        }
    }
}
