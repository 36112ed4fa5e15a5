//! What a solver asks of the inputs: their value at a time and where they stop being
//! smooth. Defined here, beside the solvers that read it, so that the solvers import
//! nothing from `simulation`; [`crate::simulation::InputTable`] is the table that implements
//! it.

use crate::model::Inputs;

/// Inputs `I` as a function of time (the wrist's [`Inputs`] unless said otherwise).
pub trait InputSignal<I = Inputs> {
    fn at(&self, t: f64) -> I;

    /// The first instant after `t` where the signal is not smooth (a sample of a
    /// piecewise-linear table), if any: a time event for the event solver. `None`: smooth.
    fn next_change_after(&self, _t: f64) -> Option<f64> {
        None
    }
}

impl InputSignal for Inputs {
    fn at(&self, _t: f64) -> Inputs {
        *self
    }
}
