//! A 3-way solenoid valve with pure opening and closing delays (section "Solenoid Valve
//! Model" and Fig. 3(b), (c) of the paper).
//!
//! On (energized): chamber connected to the supply; off: chamber connected to the
//! atmosphere. The spool follows the command `tau_on` after it turns on and `tau_off` after
//! it turns off. Because `tau_off > tau_on` (the return spring is slower than the solenoid),
//! an off pulse shorter than `tau_off - tau_on` would make the opening come before the
//! closing: such a pulse is swallowed (the valve stays open), never reordered. In general a
//! newly scheduled transition cancels every pending one that would come after it.

/// Pending transitions a valve can hold. Each one is a command change less than
/// `max(tau_on, tau_off)` ago, so a PWM carrier period longer than `max(tau)` needs two;
/// should a command chatter faster than that, the oldest short pulses are swallowed.
pub const MAX_PENDING: usize = 8;

/// One scheduled spool movement.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Transition {
    pub time: f64,
    pub open: bool,
}

/// Spool position plus the transitions already under way. Plain data: copied by value for
/// FMU state snapshots.
#[derive(Debug, Clone, Copy, Default, serde::Serialize, serde::Deserialize)]
pub struct Valve {
    /// Whether the spool connects the chamber to the supply now.
    pub open: bool,
    /// Last commanded state (what the spool will end up in).
    pub command: bool,
    pending: [Transition; MAX_PENDING],
    len: usize,
}

/// Two valves are equal when the spool, the command and the transitions under way are:
/// the slots past `len` hold spent transitions, which say nothing.
impl PartialEq for Valve {
    fn eq(&self, other: &Self) -> bool {
        self.open == other.open
            && self.command == other.command
            && self.pending() == other.pending()
    }
}

impl Valve {
    /// A valve already in the state its command asks for (no delay on the initial state).
    pub fn settled(command: bool) -> Self {
        Self {
            open: command,
            command,
            ..Self::default()
        }
    }

    /// The command changes (or not) at time `t`; schedules the spool movement.
    pub fn command(&mut self, t: f64, on: bool, tau_on: f64, tau_off: f64) {
        if on == self.command {
            return;
        }
        self.command = on;
        let time = t + if on { tau_on } else { tau_off };
        // Transitions that would land after this one are overtaken: swallowed.
        while self.len > 0 && self.pending[self.len - 1].time > time {
            self.len -= 1;
        }
        if self.final_state() == on {
            return;
        }
        if self.len == MAX_PENDING {
            // The last pending transition is opposite to `on`: dropping it swallows the
            // shortest pulse and leaves the valve heading for `on` already.
            self.len -= 1;
            return;
        }
        self.pending[self.len] = Transition { time, open: on };
        self.len += 1;
    }

    /// Applies every transition due at or before `t`. Returns whether the spool moved.
    pub fn advance(&mut self, t: f64) -> bool {
        let due = self.pending[..self.len]
            .iter()
            .take_while(|tr| tr.time <= t)
            .count();
        if due == 0 {
            return false;
        }
        let before = self.open;
        self.open = self.pending[due - 1].open;
        self.pending.copy_within(due..self.len, 0);
        self.len -= due;
        self.open != before
    }

    /// Time of the next spool movement, if one is under way.
    pub fn next_transition(&self) -> Option<f64> {
        (self.len > 0).then(|| self.pending[0].time)
    }

    /// The transitions under way, earliest first.
    pub fn pending(&self) -> &[Transition] {
        &self.pending[..self.len]
    }

    fn final_state(&self) -> bool {
        self.pending()
            .last()
            .map_or(self.open, |transition| transition.open)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Equality is the valve's state, not its history: a valve whose transitions are spent
    /// equals one that never had any.
    #[test]
    fn spent_transitions_do_not_make_valves_differ() {
        let (tau_on, tau_off) = (5e-3, 10e-3);
        let mut cycled = Valve::settled(false);
        cycled.command(0.0, true, tau_on, tau_off);
        let mut pending = cycled;
        assert!(cycled.advance(tau_on));
        assert_eq!(cycled, Valve::settled(true));
        assert_ne!(pending, Valve::settled(true));
        assert!(pending.advance(1.0));
        assert_eq!(pending, cycled);
    }
}
