//! Equation error on one axis: what eq. (7) and eq. (9) leave unexplained in measured data,
//! regressed on each candidate effect's terms.
//!
//! Chambers (eq. 7 solved for the mass flow, with smoothed P, dP/dt, x, dx/dt):
//!
//! ```text
//! m_measured = (V dP/dt + k P dV/dt) / (k R Ts),   V = V0 +- A x
//! r = m_measured - W(Ae, source, P)                              (eq. 8, valve state known)
//!   ~ s W                                        orifice area off by (1 + s)
//!   + C_i (-(P1 - P2) in chamber 1, +(P1 - P2) in chamber 2)      internal_leakage
//!   + C_e (-(P - Patm))                                           external_leakage
//!   + q (W - P dV/dt / (R Ts))                                    heat_transfer, q = n/k - 1
//! ```
//!
//! (a polytropic exponent n in place of k turns eq. (7) into `V dP/dt + n P dV/dt =
//! n R Ts m`, whence the last term). Piston (eq. 9 with smoothed d2x/dt2, sliding samples):
//!
//! ```text
//! r = M a - A (P1 - P2) - Fl + B v + Fr(v)        (Fr of Fig. 4, against v)
//!   ~ F_c                                         constant_load
//!   - dFcoul sign(v) - dB v - dFstic sign(v) exp(-fs (|v| - fv))     baseline errors
//!   - c_p sign(v) (gauge1 + gauge2)               pressure_dependent_friction
//! ```
//!
//! Samples near a valve transition (where dP/dt jumps and no smoothing window may straddle
//! it) and near the end stops are left out.

use super::regression::{least_squares, Fit};
use super::smoothing::{local_quadratic, Local};
use super::valves::{reconstruct, ValveTrack};
use crate::model::friction::FrictionLaw;
use crate::model::orifice::OrificeLaw;
use crate::model::WristParams;

/// The measured signals of one axis, one value per time.
#[derive(Debug, Clone, Copy)]
pub struct AxisData<'a> {
    pub times: &'a [f64],
    pub reference: &'a [f64],
    pub load: &'a [f64],
    pub position: &'a [f64],
    pub p1: &'a [f64],
    pub p2: &'a [f64],
}

/// Settings of the analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Half-width of the smoothing window, samples.
    pub half_window: usize,
    /// Extra margin around a valve transition, s (timing uncertainty of the reconstruction).
    pub transition_guard: f64,
    /// Comparator grid of the valve reconstruction, s.
    pub comparator_grid: f64,
    /// Smallest speed of a sample in the force regression, m/s.
    pub min_speed: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            half_window: 2,
            transition_guard: 1.5e-3,
            comparator_grid: 1e-4,
            min_speed: 8e-3,
        }
    }
}

/// One regressor's estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// Effect name (`docs/formats.md` section 3) or `baseline:...` for a baseline correction.
    pub name: &'static str,
    pub coefficient: f64,
    pub standard_error: f64,
}

impl Term {
    /// `coefficient / standard_error`: how many standard errors from zero.
    pub fn t(&self) -> f64 {
        self.coefficient / self.standard_error
    }
}

/// The result of one regression.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    pub terms: Vec<Term>,
    pub fit: Fit,
}

impl Analysis {
    pub fn term(&self, name: &str) -> Option<&Term> {
        self.terms.iter().find(|t| t.name == name)
    }
}

fn analysis(
    names: &[&'static str],
    columns: &[Vec<f64>],
    y: &[f64],
    lags: usize,
) -> Option<Analysis> {
    let fit = least_squares(columns, y, lags)?;
    let terms = names
        .iter()
        .enumerate()
        .map(|(j, &name)| Term {
            name,
            coefficient: fit.coefficients[j],
            standard_error: fit.standard_errors[j],
        })
        .collect();
    Some(Analysis { terms, fit })
}

/// Smoothed signals and the reconstructed valves of one axis.
struct Prepared {
    x: Vec<Local>,
    p: [Vec<Local>; 2],
    valves: ValveTrack,
}

fn prepare(data: &AxisData, params: &WristParams, axis: usize, s: &Settings) -> Prepared {
    let a = params.axis(axis);
    let h = s.half_window;
    Prepared {
        x: local_quadratic(data.times, data.position, h),
        p: [
            local_quadratic(data.times, data.p1, h),
            local_quadratic(data.times, data.p2, h),
        ],
        valves: reconstruct(
            data.times,
            data.reference,
            data.position,
            a,
            s.comparator_grid,
        ),
    }
}

/// Indices of the samples whose smoothing window is clear of valve `side`'s transitions and
/// of the end stops.
fn clear_samples(
    data: &AxisData,
    prep: &Prepared,
    side: usize,
    half_stroke: f64,
    s: &Settings,
) -> Vec<usize> {
    let n = data.times.len();
    let h = s.half_window;
    (h..n - h)
        .filter(|&i| {
            let from = data.times[i - h] - s.transition_guard;
            let to = data.times[i + h] + s.transition_guard;
            !prep.valves.moved_within(side, from, to) && prep.x[i].value.abs() < half_stroke - 1e-4
        })
        .collect()
}

/// The chamber-flow regression of axis `axis` (0 = x, 1 = y) of `params`.
pub fn chamber_flows(
    data: &AxisData,
    params: &WristParams,
    axis: usize,
    s: &Settings,
) -> Option<Analysis> {
    let a = params.axis(axis);
    let g = &params.gas;
    let (k, r, ts) = (g.heat_capacity_ratio, g.gas_constant, g.supply_temperature);
    let (ps, patm) = (params.supply_pressure, params.atmospheric_pressure);
    let orifice = OrificeLaw::new(g);
    let prep = prepare(data, params, axis, s);
    let names = [
        "baseline:orifice_area",
        "internal_leakage",
        "external_leakage",
        "heat_transfer",
    ];
    let mut columns = vec![Vec::new(); names.len()];
    let mut y = Vec::new();
    for side in 0..2 {
        let sign = if side == 0 { 1.0 } else { -1.0 };
        for i in clear_samples(data, &prep, side, 0.5 * a.stroke, s) {
            let (x, p) = (prep.x[i], prep.p[side][i]);
            let volume = a.dead_volume + sign * a.piston_area * x.value;
            let volume_rate = sign * a.piston_area * x.rate;
            let measured = (volume * p.rate + k * p.value * volume_rate) / (k * r * ts);
            let source = if prep.valves.open[i][side] { ps } else { patm };
            let valve = orifice.mass_flow(a.orifice_area, source, p.value);
            let across = prep.p[0][i].value - prep.p[1][i].value;
            columns[0].push(valve);
            columns[1].push(-sign * across);
            columns[2].push(-(p.value - patm));
            columns[3].push(valve - p.value * volume_rate / (r * ts));
            y.push(measured - valve);
        }
    }
    analysis(&names, &columns, &y, 2 * s.half_window + 2)
}

/// The terms of the force regression (eq. 9), in the order of [`piston_forces`].
pub const FORCE_TERMS: [&str; 5] = [
    "constant_load",
    "baseline:coulomb_friction",
    "baseline:viscous_friction",
    "baseline:stiction_friction",
    "pressure_dependent_friction",
];

/// The force regression (eq. 9) of axis `axis` on sliding samples, on every term of
/// [`FORCE_TERMS`].
pub fn piston_forces(
    data: &AxisData,
    params: &WristParams,
    axis: usize,
    s: &Settings,
) -> Option<Analysis> {
    piston_forces_with(data, params, axis, s, &FORCE_TERMS)
}

/// One sliding sample of eq. (9): the smoothed motion, the pressures' drive and the
/// summed chamber gauge pressure.
#[derive(Debug, Clone, Copy)]
struct Sliding {
    time: f64,
    x: Local,
    /// `A (P1 - P2) + Fl`, N.
    drive: f64,
    /// `max(P1 - Patm, 0) + max(P2 - Patm, 0)`, Pa (`friction.rs`).
    gauge: f64,
}

/// The samples of axis `axis` faster than `min_speed` and clear of the end stops.
fn sliding(data: &AxisData, params: &WristParams, axis: usize, s: &Settings) -> Vec<Sliding> {
    let a = params.axis(axis);
    let patm = params.atmospheric_pressure;
    let h = s.half_window;
    let x = local_quadratic(data.times, data.position, h);
    let p = [
        local_quadratic(data.times, data.p1, h),
        local_quadratic(data.times, data.p2, h),
    ];
    (h..data.times.len() - h)
        .filter(|&i| x[i].rate.abs() >= s.min_speed && x[i].value.abs() <= 0.5 * a.stroke - 1e-4)
        .map(|i| {
            let (p1, p2) = (p[0][i].value, p[1][i].value);
            Sliding {
                time: data.times[i],
                x: x[i],
                drive: a.piston_area * (p1 - p2) + data.load[i],
                gauge: (p1 - patm).max(0.0) + (p2 - patm).max(0.0),
            }
        })
        .collect()
}

/// The force regression (eq. 9) of axis `axis` on sliding samples, on the terms `terms`
/// (a subset of [`FORCE_TERMS`], in that order): the baseline's corrections alone, or with
/// one candidate's term, give that model's equation-error start.
pub fn piston_forces_with(
    data: &AxisData,
    params: &WristParams,
    axis: usize,
    s: &Settings,
    terms: &[&str],
) -> Option<Analysis> {
    let a = params.axis(axis);
    let law = FrictionLaw {
        coulomb: a.coulomb_friction,
        stiction: a.stiction_friction,
        decay_rate: a.stribeck_rate,
        plateau_velocity: a.stribeck_velocity,
    };
    let chosen: Vec<usize> = (0..FORCE_TERMS.len())
        .filter(|&j| terms.contains(&FORCE_TERMS[j]))
        .collect();
    let mut columns = vec![Vec::new(); chosen.len()];
    let mut y = Vec::new();
    for sample in sliding(data, params, axis, s) {
        let v = sample.x.rate;
        let friction = law.sliding_force(v, sample.drive);
        let direction = v.signum();
        let decay = (-a.stribeck_rate * (v.abs() - a.stribeck_velocity).max(0.0)).exp();
        let all = [
            1.0,
            -direction,
            -v,
            -direction * decay,
            -direction * sample.gauge,
        ];
        for (column, &j) in columns.iter_mut().zip(&chosen) {
            column.push(all[j]);
        }
        y.push(a.mass * sample.x.curvature - sample.drive + a.viscous_friction * v + friction);
    }
    let names: Vec<&'static str> = chosen.iter().map(|&j| FORCE_TERMS[j]).collect();
    analysis(&names, &columns, &y, 2 * s.half_window + 2)
}

/// The sliding samples of axis `axis` as friction-rig samples
/// ([`crate::identify::friction_rig::Sample`]): velocity, summed chamber gauge pressure and
/// the force against the motion that eq. (9) leaves, `Fr + B v = A (P1 - P2) + Fl - M a`,
/// so that the friction-rig fits (Fig. 4 law, pressure-dependent friction) run on wrist
/// records as they are.
pub fn friction_samples(
    data: &AxisData,
    params: &WristParams,
    axis: usize,
    s: &Settings,
) -> Vec<crate::identify::friction_rig::Sample> {
    let mass = params.axis(axis).mass;
    sliding(data, params, axis, s)
        .into_iter()
        .map(|sample| crate::identify::friction_rig::Sample {
            time: sample.time,
            position: sample.x.value,
            velocity: sample.x.rate,
            pressure: sample.gauge,
            friction: sample.drive - mass * sample.x.curvature,
            file: 0,
            run: 0,
            validation: false,
            used: true,
        })
        .collect()
}

/// The signals of one axis of a measured record, owned (see [`AxisSignals::data`]).
#[derive(Debug, Clone, PartialEq)]
pub struct AxisSignals {
    pub reference: Vec<f64>,
    pub load: Vec<f64>,
    pub position: Vec<f64>,
    pub p1: Vec<f64>,
    pub p2: Vec<f64>,
}

impl AxisSignals {
    /// Axis `axis` (0 = x, 1 = y) of `record`; `None` when its position or either chamber
    /// pressure was not measured (equation error needs the pressures).
    pub fn from_record(record: &crate::io::data::Record, axis: usize) -> Option<Self> {
        let prefix = crate::variables::AXIS_NAMES[axis];
        let column = |name: &str| {
            record
                .column(&format!("{prefix}.{name}"))
                .map(<[f64]>::to_vec)
        };
        Some(Self {
            reference: record
                .inputs
                .iter()
                .map(|i| i.axes[axis].reference)
                .collect(),
            load: record.inputs.iter().map(|i| i.axes[axis].load).collect(),
            position: column("position")?,
            p1: column("p1")?,
            p2: column("p2")?,
        })
    }

    /// The borrowed view the analyses take, with the record's `times`.
    pub fn data<'a>(&'a self, times: &'a [f64]) -> AxisData<'a> {
        AxisData {
            times,
            reference: &self.reference,
            load: &self.load,
            position: &self.position,
            p1: &self.p1,
            p2: &self.p2,
        }
    }
}
