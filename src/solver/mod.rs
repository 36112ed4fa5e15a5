//! Integrators for the wrist. The model supplies derivatives, event indicators and discrete
//! updates; a solver decides when to call them.
//!
//! - [`rk4`]: the paper's fixed-step RK4 (section 3: 0.2 ms); every switch lands on the grid.
//! - [`dopri`] + [`event`]: Dormand-Prince 5(4) with error control and dense output, stepping
//!   exactly to every event (PWM crossings, valve transitions, stick/slip, end stops, input
//!   samples); [`bogacki`]: Bogacki-Shampine 3(2) for the short steps an event limits.
//! - [`input`]: the inputs as a solver reads them.

pub mod bogacki;
pub mod dopri;
pub mod event;
pub mod input;
pub mod rk4;

pub use input::InputSignal;

/// The state left the model's domain (a pressure or a volume below zero, from parameters
/// far from the rig's): the right-hand side is not finite even on the shortest step, so the
/// integration cannot go on. The state is the last one inside the domain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "the simulation left the model's domain at t = {time} s (no finite right-hand side on a \
     {step:e} s step; last state {state:?})"
)]
pub struct OutOfDomain {
    /// Simulated time of the last state inside the domain, s.
    pub time: f64,
    /// The shortest step tried from it, s.
    pub step: f64,
    /// The last state inside the domain.
    pub state: Vec<f64>,
}

/// Which integrator advances the wrist.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolverKind {
    /// Event-accurate Dormand-Prince 5(4) (the default).
    #[default]
    Event,
    /// The paper's fixed-step RK4.
    Rk4,
}

impl SolverKind {
    /// The FMU's integer code of the `solver` parameter: 0 = event, 1 = rk4.
    pub fn code(self) -> f64 {
        match self {
            SolverKind::Event => 0.0,
            SolverKind::Rk4 => 1.0,
        }
    }

    /// Inverse of [`SolverKind::code`]; any value other than 1 selects the event solver
    /// (the variable table restricts the range to {0, 1}).
    pub fn from_code(code: f64) -> Self {
        if code == 1.0 {
            SolverKind::Rk4
        } else {
            SolverKind::Event
        }
    }
}

/// Which integrator advances the wrist, and its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    pub kind: SolverKind,
    /// The fixed step of the paper's RK4, s (section 3: 0.2 ms). Unused by the event solver.
    pub step_size: f64,
    /// Relative tolerance of the event solver's error control (the absolute tolerance of
    /// each state is this times the state's nominal magnitude, `Wrist::state_scales`).
    /// Unused by RK4. Default [`DEFAULT_TOLERANCE`].
    pub tolerance: f64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            kind: SolverKind::Event,
            step_size: 0.2e-3,
            tolerance: DEFAULT_TOLERANCE,
        }
    }
}

/// Default relative tolerance of the event solver: 1e-4, the loosest tolerance of the
/// work-precision study (`wrist bench`, Fig. 7 case over 2 s) whose position error is at
/// least 100 times below the paper's RK4 at 0.2 ms (0.41 um against 51 um, with 8 times
/// fewer right-hand-side evaluations). Tighter tolerances buy more accuracy at moderate
/// cost (1e-8: 0.3 nm with 2.4 times fewer evaluations than RK4 at 0.2 ms); looser ones
/// save little, since the work is dominated by the ~390 events per second.
pub const DEFAULT_TOLERANCE: f64 = 1e-4;

impl SolverSettings {
    /// The paper's solver: RK4 at 0.2 ms.
    pub fn paper() -> Self {
        Self {
            kind: SolverKind::Rk4,
            ..Self::default()
        }
    }
}
