//! The candidate library on wrist data: each effect of `docs/formats.md` section 3 with the
//! parameter that sets its strength, fitted by the multiple-shooting score ([`shooting`]).
//!
//! The fit of one candidate is one-dimensional: a coarse grid over the parameter's range
//! (logarithmic for rates and conductances), then golden-section refinement around the best
//! grid point. Candidates run in parallel (rayon). A candidate's score is its
//! prediction error relative to the baseline's, averaged over the measured columns (1:
//! no better; below 1: better). Calibrating the baseline parameters (friction, viscous, ...)
//! comes before this and is not done here.
//!
//! [`shooting`]: super::shooting

use crate::model::WristParams;

/// How a candidate's parameter is searched.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    Linear,
    Logarithmic,
}

/// One candidate: its effect name, the parameter that sets its strength on both axes, the
/// range searched, and the other parameters it needs (fixed).
#[derive(Debug, Clone, Copy)]
pub struct Candidate {
    pub effect: &'static str,
    /// Which of the effect's forms (the report's `form`): an effect name of the vocabulary
    /// covers the forms engineers meet, each its own entry here.
    pub form: &'static str,
    /// What the form adds, in words (the report's `description`).
    pub description: &'static str,
    /// Parameter name without the axis prefix (`internal_leakage`) or a wrist-wide one.
    pub parameter: &'static str,
    pub per_axis: bool,
    pub range: (f64, f64),
    pub scale: Scale,
    /// Fixed companions: (name, per_axis, value).
    pub fixed: &'static [(&'static str, bool, f64)],
    /// Companions freed in the joint fit of the pipeline (`pipeline/candidate_fit.rs`), with their start
    /// values and ranges ([`Candidate::apply`] leaves them as they are); per axis like the
    /// candidate's own parameter, or wrist-wide when that is.
    pub free: &'static [Free],
}

/// A companion parameter freed in the joint fit, with its start and the range the
/// fit keeps it in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Free {
    pub name: &'static str,
    pub start: f64,
    pub range: (f64, f64),
}

/// The library. Ranges are the physically plausible ones for the paper's rig; fixed
/// companions are typical values (the line's and the supply's second parameter), which a
/// later joint fit may free.
pub const LIBRARY: [Candidate; 24] = [
    Candidate {
        effect: "supply_dynamics",
        form: "refill_orifice",
        description: "supply volume Vs refilled from Ps through a regulator orifice (eq. 8): the supply sags under demand",
        parameter: "supply_orifice_area",
        per_axis: false,
        range: (1e-9, 1e-6),
        scale: Scale::Logarithmic,
        // The one-dimensional grid fit (tests/identify/identify_wrist.rs) holds the volume at its start; the joint
        // fit frees it.
        fixed: &[("supply_volume", false, 1e-4)],
        // The volume behind the regulator is freed from 0.1 L (a regulator outlet plus
        // manifold; not the synthetic records' 30 cm^3, which the test must not be
        // handed) within 10 cm^3 (`MIN_SUPPLY_VOLUME`) to 1 L: held at a guess, the sag's
        // time constant V / (area c) and its depth (area alone) cannot both be met, and an
        // external leak took the record.
        free: &[Free {
            name: "supply_volume",
            start: 1e-4,
            range: (crate::model::params::MIN_SUPPLY_VOLUME, 1e-3),
        }],
    },
    Candidate {
        effect: "supply_dynamics",
        form: "pressure_regulator",
        description: "supply volume Vs refilled by a proportional regulator, G_r (Ps - Psup): the supply sags under demand",
        // A regulator's droop characteristic (`supply.rs`): its delivery grows in proportion
        // to the supply's pressure error, where a fixed orifice's grows with its square
        // root and saturates when choked. At the two axes' mean demand of some 1.2e-4
        // kg/s (Table 1, vibrating at rest), from 1e-10 kg/(s Pa) (a sag beyond Ps: the
        // supply gone) to 1e-7 (1.2 kPa, about twice the pressure sensors' noise).
        parameter: "supply_regulator_conductance",
        per_axis: false,
        range: (1e-10, 1e-7),
        scale: Scale::Logarithmic,
        // The orifice of the other form is shut; the volume as in that form.
        fixed: &[
            ("supply_orifice_area", false, 0.0),
            ("supply_volume", false, 1e-4),
        ],
        free: &[Free {
            name: "supply_volume",
            start: 1e-4,
            range: (crate::model::params::MIN_SUPPLY_VOLUME, 1e-3),
        }],
    },
    Candidate {
        effect: "internal_leakage",
        form: "laminar",
        description: "laminar leak across the piston seal, m = C_i (P1 - P2)",
        parameter: "internal_leakage",
        per_axis: true,
        range: (1e-13, 1e-9),
        scale: Scale::Logarithmic,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "external_leakage",
        form: "laminar_both_chambers",
        description: "laminar leak of each chamber to the atmosphere, m = C_e (P - Patm)",
        parameter: "external_leakage",
        per_axis: true,
        range: (1e-13, 1e-9),
        scale: Scale::Logarithmic,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "internal_leakage",
        form: "orifice",
        description: "leak across the piston seal through an orifice by eq. (8), effective area A_i",
        // A short passage across the piston (a scored seal, a cracked piston): eq. (8) with
        // the leak's effective area, choked at a large pressure difference. From a
        // hundredth to some ten times the area of a 0.1 mm hole: 1e-10 to 3e-8 m^2.
        parameter: "internal_leak_area",
        per_axis: true,
        range: (1e-10, 3e-8),
        scale: Scale::Logarithmic,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "external_leakage",
        form: "orifice_both_chambers",
        description: "leak of each chamber to the atmosphere through an orifice by eq. (8), effective area A_e",
        // A loose fitting or a worn rod seal on each side, flowing as eq. (8).
        parameter: "external_leak_area",
        per_axis: true,
        range: (1e-10, 3e-8),
        scale: Scale::Logarithmic,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "external_leakage",
        form: "chamber_1",
        description: "laminar leak of chamber 1 alone to the atmosphere, m = C_e1 (P1 - Patm)",
        // A worn fitting or a cracked port leaks out of one chamber only.
        parameter: "external_leakage_1",
        per_axis: true,
        range: (1e-13, 1e-9),
        scale: Scale::Logarithmic,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "external_leakage",
        form: "chamber_2",
        description: "laminar leak of chamber 2 alone to the atmosphere, m = C_e2 (P2 - Patm)",
        parameter: "external_leakage_2",
        per_axis: true,
        range: (1e-13, 1e-9),
        scale: Scale::Logarithmic,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "external_leakage",
        form: "orifice_chamber_1",
        description: "leak of chamber 1 alone to the atmosphere through an orifice by eq. (8), effective area A_e1",
        // A worn fitting on one port, flowing as eq. (8): choked, its flow grows with the
        // chamber's absolute pressure, not with its gauge pressure as the laminar leak's.
        parameter: "external_leak_area_1",
        per_axis: true,
        range: (1e-10, 3e-8),
        scale: Scale::Logarithmic,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "external_leakage",
        form: "orifice_chamber_2",
        description: "leak of chamber 2 alone to the atmosphere through an orifice by eq. (8), effective area A_e2",
        parameter: "external_leak_area_2",
        per_axis: true,
        range: (1e-10, 3e-8),
        scale: Scale::Logarithmic,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "heat_transfer",
        form: "wall_conductance",
        description: "wall heat flow h A (Ts - T) into each chamber's air (a temperature state per chamber)",
        parameter: "wall_heat_conductance",
        per_axis: true,
        range: (1e-3, 1.0),
        scale: Scale::Logarithmic,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "heat_transfer",
        form: "polytropic",
        description: "a polytropic exponent n in place of k in eq. (7)",
        // n between 1 (isothermal) and k (adiabatic, the paper's): the classical reduced
        // model of heat exchange in a pneumatic chamber (`heat_transfer.rs`).
        parameter: "polytropic_exponent",
        per_axis: true,
        range: (1.0, 1.4),
        scale: Scale::Linear,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "heat_transfer",
        form: "charging_discharging",
        description: "exponents of their own for the air let in and the air let out, on the net flow, and for the volume work (eq. 7)",
        // Richer & Hurmuzlu's coefficients (`heat_transfer.rs`): the air let out at its own
        // exponent (the strength, off at k), the air let in and the volume work at theirs.
        parameter: "discharging_exponent",
        per_axis: true,
        range: (1.0, 1.4),
        scale: Scale::Linear,
        fixed: &[],
        free: &[
            Free {
                name: "charging_exponent",
                start: 1.4,
                range: (1.0, 1.4),
            },
            Free {
                name: "polytropic_exponent",
                start: 1.4,
                range: (1.0, 1.4),
            },
        ],
    },
    Candidate {
        effect: "tube_dynamics",
        form: "lumped_line",
        description: "a lumped line between valve and chamber: volume V_t and time constant tau_t",
        parameter: "tube_volume",
        per_axis: true,
        // The line switches itself practically off through its time constant: at 0.3 ms,
        // a tenth of the sampling interval, it follows the chamber within a sample.
        // (Down to 2 mm^3 here, the grid of the one-dimensional fit of tests/identify/identify_wrist.rs landed on
        // a line of 0.17 cm^3 on the 4-segment record of 0.4 cm^3.)
        range: (2e-8, 6e-7),
        scale: Scale::Logarithmic,
        fixed: &[],
        // The line's time constant is freed from the model's default, 1 ms (some 0.3 m
        // of tube; the synthetic records' 2.5 ms is not handed over), within 0.3-10 ms:
        // from 0.3 m to some 1 m of a 4 mm tube. Unbounded, the fit drove it towards
        // its floor (0.2 ms), where the adaptive solver crawls (minutes per record).
        free: &[Free {
            name: "tube_time_constant",
            start: 1e-3,
            range: (3e-4, 1e-2),
        }],
    },
    Candidate {
        effect: "valve_dynamics",
        form: "first_order_spool",
        description: "first-order spool travel after the delay, time constant tau_v",
        parameter: "valve_time_constant",
        per_axis: true,
        range: (1e-4, 2e-2),
        scale: Scale::Logarithmic,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "valve_dynamics",
        form: "opening_closing",
        description: "first-order spool travel after the delay, its own closing time constant",
        // A spool whose return spring closes it in another time than the solenoid opens
        // it (`spool.rs`): the closing's time constant beside the first-order spool's,
        // which the model has when this form refines it.
        parameter: "valve_closing_time_constant",
        per_axis: true,
        range: (1e-4, 2e-2),
        scale: Scale::Logarithmic,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "valve_dynamics",
        form: "delays",
        description: "valve delays other than Table 1's, tau_on and tau_off",
        // Valve delays other than the declared (Table 1's 5 ms on, 10 ms off): a spool whose
        // return spring works against the chamber air closes later than its data sheet
        // says, a worn coil opens later. Both delays per axis, from 2 to 30 ms off and 1 to
        // 20 ms on (the model's time events, eqs. 2-3, `valve.rs`); "off" is the declared
        // value, where the forward selection starts.
        parameter: "valve_delay_off",
        per_axis: true,
        range: (2e-3, 3e-2),
        scale: Scale::Linear,
        fixed: &[],
        free: &[Free {
            name: "valve_delay_on",
            start: 5e-3,
            range: (1e-3, 2e-2),
        }],
    },
    Candidate {
        effect: "sensor_lag",
        form: "first_order",
        description: "first-order gap sensor, time constant tau_s",
        parameter: "sensor_time_constant",
        per_axis: true,
        range: (1e-4, 2e-2),
        scale: Scale::Logarithmic,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "sensor_lag",
        form: "second_order",
        description: "gap sensor with a second real pole, a filter stage after the first-order lag",
        // A sensor lag and a filter stage before it (its conditioning's anti-alias filter):
        // two real poles (`sensor.rs`): the filter's time constant, in the first-order
        // form's range, beside the sensor's own lag, which the model has when this form
        // refines it.
        parameter: "sensor_filter_time_constant",
        per_axis: true,
        range: (1e-4, 2e-2),
        scale: Scale::Logarithmic,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "constant_load",
        form: "constant",
        description: "an undeclared steady force F_c added to the load of eq. (9)",
        parameter: "constant_load",
        per_axis: true,
        range: (-20.0, 20.0),
        scale: Scale::Linear,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "constant_load",
        form: "spring",
        description: "an undeclared spring k x added to the load of eq. (9)",
        // A hose or cable that pulls back with the displacement (`load.rs`): up to some
        // 3 kN/m either way (a 4 mm hose bent over the stroke is some 0.1-1 kN/m).
        parameter: "load_stiffness",
        per_axis: true,
        range: (-3000.0, 3000.0),
        scale: Scale::Linear,
        fixed: &[],
        free: &[],
    },
    Candidate {
        effect: "constant_load",
        form: "preloaded_spring",
        description: "an undeclared preloaded spring F_c + k x added to the load of eq. (9)",
        // A force with a pull-back about it (`load.rs`): gravity on a tilted axis with a
        // hose or cable bending with the stroke, or a spring that does not sit at rest at
        // the centre. Neither the constant nor the spring alone fits it, and each lost to a
        // one-chamber leak on records of the survey (a tilt with a stiffening hose, from
        // the position alone: the leak lowered the error 84.5 %, the constant 82.5 %).
        parameter: "constant_load",
        per_axis: true,
        range: (-20.0, 20.0),
        scale: Scale::Linear,
        fixed: &[],
        free: &[Free {
            name: "load_stiffness",
            start: 0.0,
            range: (-3000.0, 3000.0),
        }],
    },
    Candidate {
        effect: "pressure_dependent_friction",
        form: "linear",
        description: "Fcoul + c_p (gauge P1 + gauge P2) and Fstic + c_s (gauge P1 + gauge P2) in the Fig. 4 law",
        parameter: "friction_pressure_coefficient",
        per_axis: true,
        range: (1e-8, 1e-4),
        scale: Scale::Logarithmic,
        fixed: &[],
        // The friction rig puts most of an O-ring's pressure dependence in the stiction
        // level (c_s = 8.1e-6 against c_c = 0.9e-6 N/Pa): both are freed.
        // Non-negative, unbounded above (the friction rig's fit gives it its own start).
        free: &[Free {
            name: "stiction_pressure_coefficient",
            start: 1e-6,
            range: (0.0, f64::INFINITY),
        }],
    },
    Candidate {
        effect: "pressure_dependent_friction",
        form: "power_law",
        description: "Fcoul + c_p (g1^m + g2^m) P_ref^(1-m) and Fstic + c_s (g1^m + g2^m) P_ref^(1-m) in the Fig. 4 law, g the chambers' gauge pressures, P_ref 1 bar",
        // Each chamber's gauge pressure to a power of its own (`friction.rs`,
        // `gauge_load`): with the linear form the sum of two chambers that fill as the
        // other empties barely moves, so a seal that loads less than in proportion
        // (m < 1) is seen only through m. m from 0.3 to 2.
        parameter: "friction_pressure_coefficient",
        per_axis: true,
        range: (1e-8, 1e-4),
        scale: Scale::Logarithmic,
        // The exponent is set off 1 for the score test's probe and the grid (at 1 the form
        // is the linear one, whose growth the baseline's Coulomb level absorbs), and freed
        // in the joint fit.
        fixed: &[("friction_pressure_exponent", true, 0.7)],
        free: &[
            Free {
                name: "stiction_pressure_coefficient",
                start: 1e-6,
                range: (0.0, f64::INFINITY),
            },
            Free {
                name: "friction_pressure_exponent",
                start: 0.7,
                range: (0.3, 2.0),
            },
        ],
    },
];

/// Forms named only where the chamber pressures are measured. The charging/discharging
/// form has three exponents per axis that act on the chamber pressures alone; from the
/// position, which sees the pressures only through the motion they drive, it fitted the
/// shape of every other chamber effect (a leak across the piston 77 % lower against the
/// leak's own 83 %, a line 49 % against 81 %, tests/identify/identify_wrist_data.rs). It is fitted
/// there all the same, as a rival that cannot be named: directional heat exchange seen
/// from the position alone looked like a seal leak (-54 %) to every form that may be named
/// (the single polytropic exponent gained nothing), and only this form could object.
pub const NEEDS_PRESSURES: [&str; 1] = ["charging_discharging"];

/// Forms tried only as a refinement of their effect once it is named (`pipeline/select.rs`,
/// `select`), never to open one: valve delays other than the declared ones move the
/// paper's own switching times, which on their own mimic whatever lags the pressures. As
/// a first-round candidate the delays took two heat-exchange records of the survey from
/// the position alone and rivalled the wall conductance with pressures; as a refinement
/// they explain what a first-order spool leaves of a ramped valve, where the heat exchange
/// had been added on top. The spool's own closing time and the sensor's filter stage
/// likewise only refine the first-order lag they extend: as openers they would be two more
/// lags in the loop, which the position alone cannot tell from the others.
pub const REFINEMENTS_ONLY: [&str; 3] = ["delays", "opening_closing", "second_order"];

impl Candidate {
    /// Whether this candidate may open its effect (a first form of it in the model), not
    /// only refine it ([`REFINEMENTS_ONLY`]).
    pub fn opens(&self) -> bool {
        !REFINEMENTS_ONLY.contains(&self.form)
    }

    /// Whether this candidate is a model of its own on the paper's wrist, not only an
    /// extension of another form of its effect (the sensor's filter stage needs the
    /// sensor's lag, the spool's closing time its opening time): only such a form can stand
    /// as a rival of another effect.
    pub fn stands_alone(&self) -> bool {
        self.apply(&WristParams::default(), self.range.1)
            .check_consistency()
            .is_ok()
    }

    /// Whether this candidate may be named on a record with or without measured chamber
    /// pressures ([`NEEDS_PRESSURES`]). A form that may not is still fitted, as a rival:
    /// if it explains the record as well as the best, the record cannot tell them apart.
    pub fn named(&self, observation: super::Observation) -> bool {
        observation.pressures() || !NEEDS_PRESSURES.contains(&self.form)
    }

    /// `params` with this candidate at `value` (and its fixed companions), through the
    /// variable table, on every axis.
    pub fn apply(&self, params: &WristParams, value: f64) -> WristParams {
        let mut params = *params;
        let mut set = |name: &str, per_axis: bool, v: f64| {
            let names: Vec<String> = if per_axis {
                crate::variables::AXIS_NAMES
                    .iter()
                    .map(|prefix| format!("{prefix}.{name}"))
                    .collect()
            } else {
                vec![name.to_string()]
            };
            for n in names {
                let variable = crate::variables::by_name(&n).expect("a parameter of the table");
                variable.set_model_parameter(&mut params, v);
            }
        };
        for &(name, per_axis, v) in self.fixed {
            set(name, per_axis, v);
        }
        set(self.parameter, self.per_axis, value);
        params
    }
}
