//! Integrators for the wrist. The model supplies derivatives and discrete updates; a solver
//! decides when to call them.

pub mod rk4;

/// Which integrator advances the wrist, and its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// The fixed step of the paper's RK4, s (section 3: 0.2 ms).
    pub step_size: f64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self { step_size: 0.2e-3 }
    }
}
