//! The wrist's motion while it searches: the peg is pressed on the part's surface with the
//! insertion force F_i, so sliding friction mu F_i acts on the wrist against its velocity in
//! the plane. The friction enters the model through the load inputs (`x.load`, `y.load`,
//! F_l of eq. 9), and the model is otherwise untouched.
//!
//! The load depends on the state, so the search runs the simulation as a co-simulation
//! loop: every `step` the velocity is read, the load set from it and held until the next
//! step (`Simulation::advance_to`, whatever the solver). The path is recorded at every step.
//!
//! Until the hole is found the peg slides on a flat surface, so the motion does not depend
//! on where the hole is: one path serves every offset, with or without friction.

use super::geometry::{Point, SampledPath};
use crate::model::{Inputs, WristParams};
use crate::simulation::{Configuration, Simulation};

/// Co-simulation step, s. 0.4 ms because
/// - the load is held over a step, a delay of step / 2 = 0.2 ms: 0.02 rad of the 16 Hz
///   carrier and small beside the valve delays (5 and 10 ms, Table 1);
/// - at the paper's vibration (about 60 mm/s peak) a step moves the tip 25 um, and the chord
///   of a 14 Hz, 0.7 mm sinusoid over a step departs from the curve by A (w h)^2 / 8 = 0.1 um,
///   far below any clearance worth studying, so straight segments between samples are exact
///   enough;
/// - it is a whole number of the paper's 0.2 ms RK4 steps, so a fixed-step solver keeps the
///   paper's grid (an event solver steps to the switchings whatever the step).
pub const STEP: f64 = 0.4e-3;

/// Smallest regularisation speed of the friction law, m/s (see [`SurfaceFriction`]).
pub const MIN_REGULARISATION_SPEED: f64 = 1e-3;

/// Sliding friction between the peg and the surface.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SurfaceFriction {
    /// Insertion force F_i pressing the peg on the surface, N.
    pub insertion_force: f64,
    /// Coefficient of sliding friction mu between peg and surface (0 = free wrist).
    pub coefficient: f64,
}

impl SurfaceFriction {
    /// mu F_i, N.
    pub fn force(&self) -> f64 {
        self.insertion_force * self.coefficient
    }

    /// Speed below which the friction law is linear in the velocity, m/s. Coulomb friction
    /// `-mu F_i v / |v|` is discontinuous at v = 0; held over a co-simulation step it would
    /// overshoot and chatter at every reversal. Below `v_eps` it is `-mu F_i v / v_eps`: a
    /// damper of rate mu F_i / v_eps, which a held load keeps stable and free of overshoot
    /// while (mu F_i / v_eps) step / M <= 1/2 (explicit update of v over a step). So v_eps is
    /// that bound for the lighter axis, but at least 1 mm/s (a fiftieth of the search
    /// vibration's peak speed; the wrist's own friction has its Stribeck speed at 5.4 mm/s).
    pub fn regularisation_speed(&self, params: &WristParams, step: f64) -> f64 {
        let lightest = params.x.mass.min(params.y.mass);
        (2.0 * self.force() * step / lightest).max(MIN_REGULARISATION_SPEED)
    }

    /// Load (F_x, F_y) on the wrist for velocity `v`: opposing the velocity in the plane,
    /// magnitude mu F_i (regularised below `v_eps`). When both axes are at rest (the
    /// model's stick mode sets v = 0 exactly) the surface holds, as static friction with the
    /// sliding coefficient, the pneumatic drive `drive` up to mu F_i.
    pub fn load(&self, v: Point, drive: Point, v_eps: f64) -> Point {
        let f = self.force();
        if f == 0.0 {
            return [0.0; 2];
        }
        let speed = v[0].hypot(v[1]);
        if speed == 0.0 {
            let d = drive[0].hypot(drive[1]);
            let scale = if d <= f { 1.0 } else { f / d };
            return [-drive[0] * scale, -drive[1] * scale];
        }
        let scale = f / speed.max(v_eps);
        [-v[0] * scale, -v[1] * scale]
    }
}

/// The wrist's (x, y) path while it searches, sampled every [`STEP`], with times from the
/// contact (t = 0) to `duration`. The simulation starts at rest at the reference 0 (the
/// default initial state, carrier at E(0) = 0); for `settle` seconds the wrist vibrates in the
/// air (no friction), then the peg is pressed on the surface, the search clock starts and the
/// friction acts. `settle = 0` searches from rest.
/// Non-finite states (a failed solver) end the path early: the caller sees a shorter path.
pub fn search_path(
    configuration: &Configuration,
    friction: &SurfaceFriction,
    settle: f64,
    duration: f64,
) -> SampledPath {
    assert!(
        duration > 0.0 && duration.is_finite(),
        "duration must be > 0"
    );
    assert!(settle >= 0.0 && settle.is_finite(), "settle must be >= 0");
    let params = configuration.params;
    let v_eps = friction.regularisation_speed(&params, STEP);
    let area = [params.x.piston_area, params.y.piston_area];
    let mut inputs = Inputs::default();
    let mut sim = Simulation::new(params, configuration.solver, 0.0, &inputs);
    let settle_steps = (settle / STEP).round() as usize;
    for k in 1..=settle_steps {
        if sim
            .advance_to(settle * k as f64 / settle_steps as f64, &inputs)
            .is_err()
        {
            return SampledPath::default();
        }
    }
    let steps = (duration / STEP).round().max(1.0) as usize;
    let mut path = SampledPath::default();
    for k in 0..=steps {
        let t = duration * k as f64 / steps as f64;
        if k > 0 && sim.advance_to(settle + t, &inputs).is_err() {
            break;
        }
        let out = sim.outputs(&inputs);
        let position = [out.axes[0].position, out.axes[1].position];
        if !(position[0].is_finite() && position[1].is_finite()) {
            break;
        }
        path.times.push(t);
        path.points.push(position);
        let velocity = [out.axes[0].velocity, out.axes[1].velocity];
        let drive: Point = std::array::from_fn(|i| area[i] * (out.axes[i].p1 - out.axes[i].p2));
        let load = friction.load(velocity, drive, v_eps);
        for (axis, f) in inputs.axes.iter_mut().zip(load) {
            axis.load = f;
        }
    }
    path
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_opposes_velocity_with_magnitude_mu_fi() {
        let f = SurfaceFriction {
            insertion_force: 10.0,
            coefficient: 0.3,
        };
        let load = f.load([0.03, -0.04], [0.0; 2], 1e-3);
        assert!((load[0].hypot(load[1]) - 3.0).abs() < 1e-12);
        assert!(load[0] < 0.0 && load[1] > 0.0);
        assert!((load[0] / load[1] + 0.75).abs() < 1e-12, "antiparallel");
        // Regularised: half the force at half the regularisation speed.
        let slow = f.load([0.5e-3, 0.0], [0.0; 2], 1e-3);
        assert!((slow[0] + 1.5).abs() < 1e-12);
        // At rest: holds a small drive exactly, caps a large one at mu F_i.
        assert_eq!(f.load([0.0; 2], [1.0, -2.0], 1e-3), [-1.0, 2.0]);
        let capped = f.load([0.0; 2], [30.0, 40.0], 1e-3);
        assert!((capped[0] + 1.8).abs() < 1e-12 && (capped[1] + 2.4).abs() < 1e-12);
        assert_eq!(
            SurfaceFriction::default().load([1.0, 1.0], [5.0; 2], 1e-3),
            [0.0; 2]
        );
    }
}
