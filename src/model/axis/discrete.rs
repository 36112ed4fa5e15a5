//! The discrete updates of one axis: the spools reaching their commanded positions after
//! the delays, the comparator sampled (eqs. 2-3), stick/slip and the end stops after a step.

use super::*;

impl AxisModel {
    /// Applies the spool movements due at or before `t`. Returns whether a spool moved.
    pub fn advance_valves(&self, t: f64, d: &mut AxisDiscrete) -> bool {
        let moved1 = d.valve1.advance(t);
        let moved2 = d.valve2.advance(t);
        moved1 || moved2
    }

    /// Samples the comparator of eq. (3) at `t` and commands the valves (S2 = -S1).
    /// Returns whether S1 changed.
    pub fn sample_comparator(
        &self,
        t: f64,
        y: &AxisState,
        input: AxisInput,
        d: &mut AxisDiscrete,
    ) -> bool {
        let s1 = pwm::s1(self.control(y, input), self.carrier(t));
        if s1 == d.s1 {
            return false;
        }
        d.s1 = s1;
        d.valve1.command(t, s1, self.tau_on, self.tau_off);
        d.valve2.command(t, !s1, self.tau_on, self.tau_off);
        true
    }

    /// Stick -> slip when the driving force exceeds the breakaway force. Returns whether the
    /// mode changed.
    pub fn release_if_driven(&self, y: &AxisState, input: AxisInput, d: &mut AxisDiscrete) -> bool {
        if d.mode == Mode::Stick && self.piston_at(y).breaks_loose(y[X], self.drive(y, input)) {
            d.mode = Mode::Slip;
            return true;
        }
        false
    }

    /// After a step from `v_before`: an end stop reached is an inelastic impact, and a
    /// velocity that passed through zero under a force static friction can hold sticks.
    /// Returns whether the mode changed.
    pub fn settle_after_step(
        &self,
        v_before: f64,
        y: &mut AxisState,
        input: AxisInput,
        d: &mut AxisDiscrete,
    ) -> bool {
        if d.mode == Mode::Stick {
            return false;
        }
        let h = self.piston.half_stroke;
        if y[X].abs() >= h {
            y[X] = y[X].clamp(-h, h);
            y[V] = 0.0;
            d.mode = Mode::Stick;
            return true;
        }
        if self
            .piston_at(y)
            .sticks(v_before, y[V], self.drive(y, input))
        {
            y[V] = 0.0;
            d.mode = Mode::Stick;
            return true;
        }
        false
    }

    /// Earliest spool movement under way, if any (a time event).
    pub fn next_valve_transition(&self, d: &AxisDiscrete) -> Option<f64> {
        match (d.valve1.next_transition(), d.valve2.next_transition()) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }
}
