//! Reconstruction of the valve states from measured data: the PI controller (eq. 1) acting
//! on the measured position, the comparator (eq. 3) against the known carrier (eq. 2), and
//! the valve delays (`model/valve.rs`). The comparator is evaluated on a fine grid between
//! the samples (position and reference interpolated linearly), so a 3 ms record still gives
//! switch times to a fraction of a millisecond.

use crate::model::controller::PiController;
use crate::model::params::AxisParams;
use crate::model::pwm;
use crate::model::valve::Valve;

/// The controller and valve state at one sample, enough to restart the model there.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Snapshot {
    /// Comparator output S1.
    pub s1: bool,
    /// Both valves, with the transitions under way.
    pub valves: [Valve; 2],
    /// The PI integral state, V s.
    pub integral: f64,
}

/// The reconstructed valve states of one axis.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ValveTrack {
    /// At each sample: whether valve 1 and valve 2 connect their chamber to the supply.
    pub open: Vec<[bool; 2]>,
    /// At each sample: the full controller and valve state.
    pub snapshots: Vec<Snapshot>,
    /// The times at which each valve's spool moved.
    pub transitions: [Vec<f64>; 2],
}

impl ValveTrack {
    /// Whether valve `side` moved within `[from, to]`.
    pub fn moved_within(&self, side: usize, from: f64, to: f64) -> bool {
        let list = &self.transitions[side];
        let i = list.partition_point(|&t| t < from);
        i < list.len() && list[i] <= to
    }
}

/// Reconstructs the valve states of an axis with parameters `axis` from the sampled
/// reference and measured position. `grid` is the comparator's evaluation step, s.
pub fn reconstruct(
    times: &[f64],
    reference: &[f64],
    position: &[f64],
    axis: &AxisParams,
    grid: f64,
) -> ValveTrack {
    let controller = PiController {
        kp: axis.kp,
        ki: axis.ki,
        tau_i: axis.tau_i,
        sensor_gain: axis.sensor_gain,
    };
    let carrier = |t| pwm::carrier(t, axis.carrier_amplitude, axis.carrier_frequency);
    let (tau_on, tau_off) = (axis.valve_delay_on, axis.valve_delay_off);
    let mut track = ValveTrack::default();
    let u0 = controller.output(reference[0], position[0], 0.0);
    let mut s1 = pwm::s1(u0, carrier(times[0]));
    let mut valves = [Valve::settled(s1), Valve::settled(!s1)];
    let mut integral = 0.0;
    track.open.push([valves[0].open, valves[1].open]);
    track.snapshots.push(Snapshot {
        s1,
        valves,
        integral,
    });
    for k in 1..times.len() {
        let (t0, t1) = (times[k - 1], times[k]);
        let steps = ((t1 - t0) / grid).ceil().max(1.0) as usize;
        let error = |w: f64| {
            let xd = reference[k - 1] + w * (reference[k] - reference[k - 1]);
            let x = position[k - 1] + w * (position[k] - position[k - 1]);
            (xd, x)
        };
        for j in 1..=steps {
            let w = j as f64 / steps as f64;
            let t = t0 + w * (t1 - t0);
            let (xd_prev, x_prev) = error((j - 1) as f64 / steps as f64);
            let (xd, x) = error(w);
            // Trapezoidal integral of Ks (xd - x), as the PI's integral state.
            integral += 0.5 * (t1 - t0) / steps as f64
                * (controller.integral_rate(xd_prev, x_prev) + controller.integral_rate(xd, x));
            for (side, valve) in valves.iter_mut().enumerate() {
                while let Some(due) = valve.next_transition().filter(|&due| due <= t) {
                    if valve.advance(due) {
                        track.transitions[side].push(due);
                    }
                }
            }
            let now = pwm::s1(controller.output(xd, x, integral), carrier(t));
            if now != s1 {
                s1 = now;
                valves[0].command(t, s1, tau_on, tau_off);
                valves[1].command(t, !s1, tau_on, tau_off);
            }
        }
        track.open.push([valves[0].open, valves[1].open]);
        track.snapshots.push(Snapshot {
            s1,
            valves,
            integral,
        });
    }
    track
}
