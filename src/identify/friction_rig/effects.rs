//! The candidate effects of the friction rig and the friction they predict (Fig. 4 and
//! eq. 9's viscous term, plus each effect's terms).

use super::*;

/// Candidate effects for this experiment. Each adds terms to the Fig. 4 law plus eq. 9's
/// viscous `B v`; `None` is the baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Effect {
    /// Coulomb and stiction levels linear in the chamber gauge pressure:
    /// `Fcoul(p) = Fcoul + c_c p`, `Fstic(p) = Fstic + c_s p`. The seal's normal force is its
    /// pre-squeeze plus the pressure acting on the seal's flank, so Coulomb friction
    /// `mu N` grows linearly with p (Parker O-Ring Handbook ORD 5700: running friction =
    /// compression part + `f_H` times the projected area; Belforte, Mattiazzo, Mauro and
    /// Tokashiki, "Measurement of friction force in pneumatic cylinders", Tribotest 10
    /// (2003): friction of pneumatic seals rises about linearly with pressure). Both levels
    /// get a coefficient because breakaway and running friction need not scale alike.
    /// They are reported under the model's FMU names, `x.friction_pressure_coefficient`
    /// (c_c) and `x.stiction_pressure_coefficient` (c_s): the rig pressurises one chamber
    /// and vents the other, so its p is the model's sum of both chambers' gauge pressures
    /// (`friction.rs`), and the fitted values carry over to the FMU parameters as they are.
    PressureDependentFriction,
    /// An undeclared steady force `F0` (a spring, gravity, a sensor offset). While sliding
    /// it is the same as friction that is stronger in one direction than the other.
    ConstantLoad,
    /// The pressure acts on an area other than the nominal bore: `(A_eff - A) p`, a force
    /// that grows with pressure but does not change sign with the motion (bore tolerance of
    /// a printed cylinder, a gauge error). The honest rival of pressure-dependent friction.
    EffectiveArea,
    /// Coulomb friction varying along the stroke: `Fcoul + c_x (x - x_mid)` (bore taper,
    /// wear, rod bending).
    PositionDependentFriction,
    /// An undeclared spring: `k (x - x_mid)`, a force along the stroke that does not change
    /// sign with the motion (a hose or cable pulling on the rod, a pressure that changes
    /// with the chamber volume faster than the regulator follows).
    SpringLoad,
}

impl Effect {
    pub const ALL: [Effect; 5] = [
        Effect::PressureDependentFriction,
        Effect::ConstantLoad,
        Effect::EffectiveArea,
        Effect::PositionDependentFriction,
        Effect::SpringLoad,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Effect::PressureDependentFriction => "pressure_dependent_friction",
            Effect::ConstantLoad => "constant_load",
            Effect::EffectiveArea => "effective_area",
            Effect::PositionDependentFriction => "position_dependent_friction",
            Effect::SpringLoad => "spring_load",
        }
    }

    /// The form of the effect this candidate takes (the report's `form`).
    pub fn form(self) -> &'static str {
        match self {
            Effect::PressureDependentFriction => "linear",
            Effect::ConstantLoad => "constant",
            Effect::EffectiveArea => "linear",
            Effect::PositionDependentFriction => "linear",
            Effect::SpringLoad => "linear",
        }
    }

    pub fn description(self) -> &'static str {
        match self {
            Effect::PressureDependentFriction => {
                "Fcoul + c_c p and Fstic + c_s p in the Fig. 4 law (p gauge chamber pressure)"
            }
            Effect::ConstantLoad => {
                "Fr(v) + F0: a steady undeclared force (or a direction asymmetry)"
            }
            Effect::EffectiveArea => {
                "Fr(v) + dA p: the pressure acts on A + dA, not on the bore area"
            }
            Effect::PositionDependentFriction => "Fcoul + c_x (x - x_mid) in the Fig. 4 law",
            Effect::SpringLoad => "Fr(v) + k (x - x_mid): an undeclared spring along the stroke",
        }
    }

    /// The effect's own parameters (fitted along with the baseline's), starting at "absent".
    /// How many parameters the effect adds (the length of [`Effect::parameters`], without
    /// building their names: [`predict`] asks for it at every sample).
    pub(super) fn parameter_count(self) -> usize {
        match self {
            Effect::PressureDependentFriction => 2,
            _ => 1,
        }
    }

    pub(super) fn parameters(self) -> Vec<Parameter> {
        match self {
            Effect::PressureDependentFriction => vec![
                Parameter::free("x.friction_pressure_coefficient", 0.0, 1e-5),
                Parameter::free("x.stiction_pressure_coefficient", 0.0, 1e-5),
            ],
            Effect::ConstantLoad => vec![Parameter::free("constant_load", 0.0, 1.0)],
            Effect::EffectiveArea => vec![Parameter::free("area_correction", 0.0, 1e-5)],
            Effect::PositionDependentFriction => {
                vec![Parameter::free("coulomb_position_coefficient", 0.0, 100.0)]
            }
            Effect::SpringLoad => vec![Parameter::free("spring_stiffness", 0.0, 100.0)],
        }
    }
}

/// Baseline parameters: the Fig. 4 law and eq. 9's viscous coefficient, all >= 0, named as
/// the FMU parameters of an axis.
/// The number of [`baseline_parameters`].
pub(super) const BASELINE_COUNT: usize = 5;

pub(super) fn baseline_parameters() -> Vec<Parameter> {
    vec![
        Parameter::non_negative("coulomb_friction", 3.0, 5.0),
        Parameter::non_negative("stiction_friction", 3.0, 5.0),
        Parameter::non_negative("stribeck_rate", 350.0, 300.0),
        Parameter::non_negative("stribeck_velocity", 5.4e-3, 5e-3),
        Parameter::non_negative("viscous_friction", 100.0, 300.0),
    ]
}

/// Model of `Fr = F - p A` for one sample: Fig. 4 (sign of v times the magnitude) + B v
/// (eq. 9), with the terms of every effect in `effects`. `theta` holds the baseline
/// parameters, then each effect's in the order of `effects`.
pub(super) fn predict(effects: &[Effect], theta: &[f64], s: &Sample, mid_position: f64) -> f64 {
    let mut coulomb = theta[0];
    let mut stiction = theta[1];
    let mut offset = 0.0;
    let mut k = BASELINE_COUNT;
    for effect in effects {
        let own = &theta[k..];
        match effect {
            Effect::PressureDependentFriction => {
                coulomb += own[0] * s.pressure;
                stiction += own[1] * s.pressure;
            }
            Effect::ConstantLoad => offset += own[0],
            Effect::EffectiveArea => offset += own[0] * s.pressure,
            Effect::PositionDependentFriction => coulomb += own[0] * (s.position - mid_position),
            Effect::SpringLoad => offset += own[0] * (s.position - mid_position),
        }
        k += effect.parameter_count();
    }
    let law = FrictionLaw {
        coulomb,
        stiction,
        decay_rate: theta[2],
        plateau_velocity: theta[3],
    };
    law.sliding_force(s.velocity, s.velocity) + theta[4] * s.velocity + offset
}

/// A fitted model's prediction of `Fr` for a sample.
pub fn prediction(model: &Fitted, s: &Sample, mid_position: f64) -> f64 {
    predict(&model.effects, &model.params, s, mid_position)
}

/// The unit of a fitted friction-rig parameter (the baseline's and every effect's).
pub fn unit_of(name: &str) -> Option<&'static str> {
    Some(match name {
        "coulomb_friction" | "stiction_friction" | "constant_load" => "N",
        "stribeck_rate" => "s/m",
        "stribeck_velocity" => "m/s",
        "viscous_friction" => "N s/m",
        "area_correction" => "m^2",
        "x.friction_pressure_coefficient" | "x.stiction_pressure_coefficient" => "N/Pa",
        "coulomb_position_coefficient" | "spring_stiffness" => "N/m",
        _ => return None,
    })
}
