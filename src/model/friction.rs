//! Seal friction, the law of Fig. 4: Coulomb plus stiction with an exponential
//! (Stribeck-type) decay,
//!
//! ```text
//! |Fr| = Fcoul + Fstic                         for |v| <= fv
//! |Fr| = Fcoul + Fstic exp(-fs (|v| - fv))     for |v| >  fv
//! ```
//!
//! acting against the velocity. While the piston sticks (see `piston.rs`) the friction is
//! whatever holds it, up to the breakaway force `Fcoul + Fstic`.

use super::dual::Real;

/// Parameters of the Fig. 4 law, SI. The levels are of the model's scalar: under
/// `pressure_dependent_friction` they follow the chamber pressures (states).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionLaw<S = f64> {
    /// Fcoul, N.
    pub coulomb: S,
    /// Fstic, N.
    pub stiction: S,
    /// fs, s/m (the paper's 3.5 s/cm is 350 s/m).
    pub decay_rate: f64,
    /// fv, m/s: below this speed the full breakaway force acts.
    pub plateau_velocity: f64,
}

impl<S: Real> FrictionLaw<S> {
    /// The breakaway force `Fcoul + Fstic`: the largest force static friction holds.
    #[inline]
    pub fn breakaway(&self) -> S {
        self.coulomb + self.stiction
    }
}

impl FrictionLaw {
    /// Magnitude of the sliding friction at speed `speed >= 0` (Fig. 4).
    #[inline]
    pub fn magnitude(&self, speed: f64) -> f64 {
        if speed <= self.plateau_velocity {
            self.breakaway()
        } else {
            self.coulomb
                + self.stiction * (-self.decay_rate * (speed - self.plateau_velocity)).exp()
        }
    }

    /// Signed sliding friction force for velocity `v`. At `v == 0` (the instant of breakaway)
    /// it opposes the driving force `drive`.
    #[inline]
    pub fn sliding_force(&self, v: f64, drive: f64) -> f64 {
        let direction = if v != 0.0 { v.signum() } else { drive.signum() };
        direction * self.magnitude(v.abs())
    }
}

/// Effect `pressure_dependent_friction` (issue 4): seal friction that grows with chamber
/// pressure. Not in the paper, whose Fig. 4 law is the same at every pressure. A lip seal is
/// pressed against its running surface by the pressure behind it, so its Coulomb friction
/// grows with the gauge pressures of the chambers it seals; measurements on pneumatic
/// cylinders show a friction that rises about linearly with pressure (G. Belforte et al.,
/// "Measurement of friction force in pneumatic cylinders", Tribotest 10(1), 2003; the
/// friction-rig data of `docs/formats.md` section 4):
///
/// ```text
/// Fcoul(P1, P2) = Fcoul + c_p (max(P1 - Patm, 0) + max(P2 - Patm, 0))
/// Fstic(P1, P2) = Fstic + c_s (max(P1 - Patm, 0) + max(P2 - Patm, 0))
/// ```
///
/// with `c_p` and `c_s` in N/Pa (`friction_pressure_coefficient`,
/// `stiction_pressure_coefficient`: effective seal areas). The friction-rig data show both:
/// an O-ring's pressure dependence sits mostly in the stiction level (the friction-rig kind
/// of `wrist identify` fits c_s = 8.1e-6 against c_p = 0.9e-6 N/Pa). `c_p = c_s = 0` is the
/// paper's law.
impl FrictionLaw {
    /// The law with its Coulomb level raised by `coulomb_coefficient * gauge_sum` and its
    /// stiction excess by `stiction_coefficient * gauge_sum`, where `gauge_sum` is the sum of
    /// the (non-negative) gauge pressures of both chambers, Pa.
    #[inline]
    pub fn pressure_loaded<S: Real>(
        self,
        coulomb_coefficient: f64,
        stiction_coefficient: f64,
        gauge_sum: S,
    ) -> FrictionLaw<S> {
        FrictionLaw {
            coulomb: S::constant(self.coulomb) + gauge_sum * coulomb_coefficient,
            stiction: S::constant(self.stiction) + gauge_sum * stiction_coefficient,
            decay_rate: self.decay_rate,
            plateau_velocity: self.plateau_velocity,
        }
    }

    /// The law with its levels as constants of the scalar `S`.
    #[inline]
    pub fn constant<S: Real>(self) -> FrictionLaw<S> {
        FrictionLaw {
            coulomb: S::constant(self.coulomb),
            stiction: S::constant(self.stiction),
            decay_rate: self.decay_rate,
            plateau_velocity: self.plateau_velocity,
        }
    }
}

/// The gauge pressure that loads the seals of a piston whose chambers stand at the gauge
/// pressures `g1` and `g2`, Pa: their sum (each below the atmosphere counted as 0), or
/// under the power-law form `(g1^m + g2^m) P_ref^(1-m)` with `P_ref` = 1 bar
/// (`WristParams::friction_pressure_exponent`), equal to the sum at 1 bar each.
#[inline]
pub fn gauge_load<S: Real>(g1: S, g2: S, exponent: f64) -> S {
    let (g1, g2) = (g1.max(0.0), g2.max(0.0));
    if exponent == 1.0 {
        return g1 + g2;
    }
    const P_REF: f64 = 1e5;
    ((g1 / P_REF).powf(exponent) + (g2 / P_REF).powf(exponent)) * P_REF
}
