//! Model exchange on one instance: the master sets the time and the continuous states,
//! reads the derivatives and the event indicators, and calls for the discrete updates at
//! events. Everything the model computes comes from the event solver's model functions
//! ([`Exchange`]); this file only checks the calls' arguments and moves values. No physics.

use super::{Instance, Interface, Refusal};
use crate::model::wrist::{INDICATORS, STATES};
use crate::model::Wrist;
use crate::simulation::Simulation;
use crate::solver::event::{Exchange, Update};
use crate::variables::{self, Locals};

/// The model-exchange quantities of one instant, owned (see [`Locals`]).
pub struct LocalValues {
    pub states: [f64; STATES],
    pub derivatives: [f64; STATES],
    pub indicators: [f64; INDICATORS],
}

impl LocalValues {
    pub fn view(&self) -> Locals<'_> {
        Locals {
            states: &self.states,
            derivatives: &self.derivatives,
            indicators: &self.indicators,
        }
    }
}

/// `Err` unless `given` values are the `expected` number of `of` (argument `what`).
fn check_count(
    what: &'static str,
    given: usize,
    expected: usize,
    of: &'static str,
) -> Result<(), Refusal> {
    if given == expected {
        Ok(())
    } else {
        Err(Refusal::WrongCount {
            what,
            given,
            expected,
            of,
        })
    }
}

impl Instance {
    /// A model-exchange instance.
    pub fn model_exchange(base: crate::simulation::Configuration) -> Self {
        Self {
            interface: Interface::ModelExchange,
            ..Self::new(base)
        }
    }

    /// Runs `f` on the running simulation and its held branches, or, during
    /// initialization, on the initial state the current parameters and inputs give.
    fn with_model<R>(&self, f: impl FnOnce(&Simulation, &Exchange) -> R) -> R {
        let fresh = |s: &Simulation| Exchange::new(&s.wrist, &s.state, &self.inputs);
        match &self.simulation {
            Some(s) => f(s, &self.exchange.unwrap_or_else(|| fresh(s))),
            None => {
                let s = self.initial_simulation();
                f(&s, &fresh(&s))
            }
        }
    }

    /// States, derivatives and event indicators now.
    pub fn locals(&self) -> LocalValues {
        self.with_model(|s, exchange| LocalValues {
            states: s.state.y,
            derivatives: exchange.derivatives(&s.wrist, &s.state, &self.inputs),
            indicators: exchange.indicators(&s.wrist, s.time, &s.state, &self.inputs),
        })
    }

    fn running(&mut self) -> Result<&mut Simulation, Refusal> {
        self.simulation.as_mut().ok_or(Refusal::NotInitialized)
    }

    /// `setTime`.
    pub fn set_time(&mut self, time: f64) -> Result<(), Refusal> {
        if !time.is_finite() {
            return Err(Refusal::TimeNotFinite(time));
        }
        self.running()?.time = time;
        Ok(())
    }

    /// `setContinuousStates`: every state, finite.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), Refusal> {
        check_count("nx", x.len(), STATES, "continuous states")?;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(Refusal::StateNotFinite {
                name: variables::states()[i].name.clone(),
                value: x[i],
            });
        }
        self.running()?.state.y.copy_from_slice(x);
        Ok(())
    }

    /// `getContinuousStates`.
    pub fn continuous_states(&self, x: &mut [f64]) -> Result<(), Refusal> {
        check_count("nx", x.len(), STATES, "continuous states")?;
        x.copy_from_slice(&self.with_model(|s, _| s.state.y));
        Ok(())
    }

    /// `getDerivatives` / `getContinuousStateDerivatives`.
    pub fn derivatives(&self, dx: &mut [f64]) -> Result<(), Refusal> {
        check_count("nx", dx.len(), STATES, "continuous states")?;
        dx.copy_from_slice(&self.locals().derivatives);
        Ok(())
    }

    /// `getEventIndicators`.
    pub fn event_indicators(&self, z: &mut [f64]) -> Result<(), Refusal> {
        check_count("ni", z.len(), INDICATORS, "event indicators")?;
        z.copy_from_slice(&self.locals().indicators);
        Ok(())
    }

    /// `getNominalsOfContinuousStates`: they follow from the parameters alone.
    pub fn nominals(&self, nominals: &mut [f64]) -> Result<(), Refusal> {
        check_count("nx", nominals.len(), STATES, "continuous states")?;
        let wrist = Wrist::new(self.configuration.params);
        nominals.copy_from_slice(&Exchange::nominals(&wrist));
        Ok(())
    }

    /// `newDiscreteStates` / `updateDiscreteStates`: the discrete updates at the current
    /// time for the current inputs.
    pub fn update_discrete_states(&mut self) -> Result<Update, Refusal> {
        let inputs = self.inputs;
        let exchange = self.exchange.as_mut().ok_or(Refusal::NotInitialized)?;
        let s = self.simulation.as_mut().ok_or(Refusal::NotInitialized)?;
        Ok(exchange.update(&s.wrist, s.time, &mut s.state, &inputs))
    }
}
