//! Model exchange on one instance: the master sets the time and the continuous states,
//! reads the derivatives and the event indicators, and calls for the discrete updates at
//! events. Everything the model computes comes from the event solver's model functions
//! ([`Exchange`]); this file only checks the calls' arguments and moves values. No physics.

use super::{Instance, Interface, Refusal};
use crate::model::wrist::{INDICATORS, STATES};
use crate::model::Wrist;
use crate::simulation::Simulation;
use crate::solver::event::{Exchange, Seed, Update};
use crate::variables::{self, Locals, Variable};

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

/// `Err` unless the array `what` has as many values (`given`) as the array `of`.
fn same_length(
    what: &'static str,
    given: usize,
    of: &'static str,
    expected: usize,
) -> Result<(), Refusal> {
    if given == expected {
        Ok(())
    } else {
        Err(Refusal::LengthMismatch {
            what,
            given,
            of,
            expected,
        })
    }
}

/// The variable of value reference `vr`.
fn variable(vr: u32) -> Result<&'static Variable, Refusal> {
    variables::by_value_reference(vr).ok_or(Refusal::UnknownValueReference(vr))
}

/// The direction of a directional derivative: `seed[k]` along the state or input `knowns[k]`
/// (a known listed twice counts twice).
fn seed_of(knowns: &[u32], seed: &[f64]) -> Result<Seed, Refusal> {
    let mut direction = Seed::default();
    for (&vr, &s) in knowns.iter().zip(seed) {
        let v = variable(vr)?;
        if !s.is_finite() {
            let name = v.name.clone();
            return Err(Refusal::SeedNotFinite { name, value: s });
        }
        if let Some(i) = v.state_index() {
            direction.states[i] += s;
        } else if let Some(now) = v.input(&direction.inputs) {
            v.set_input(&mut direction.inputs, now + s);
        } else {
            let name = v.name.clone();
            return Err(Refusal::NotAKnown { name, vr });
        }
    }
    Ok(direction)
}

/// The state index of the derivative each unknown is.
fn derivative_indices(unknowns: &[u32]) -> Result<Vec<usize>, Refusal> {
    unknowns
        .iter()
        .map(|&vr| {
            let v = variable(vr)?;
            v.derivative_of().ok_or_else(|| Refusal::NotAnUnknown {
                name: v.name.clone(),
                vr,
            })
        })
        .collect()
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

    /// `getDirectionalDerivative`: `sensitivity = J seed` for the derivatives `unknowns` of
    /// the continuous states and the `knowns` among the states and the inputs, on the held
    /// discrete state ([`Exchange::directional_derivative`]).
    pub fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Result<(), Refusal> {
        same_length("nSeed", seed.len(), "nKnowns", knowns.len())?;
        same_length(
            "nSensitivity",
            sensitivity.len(),
            "nUnknowns",
            unknowns.len(),
        )?;
        let rows = derivative_indices(unknowns)?;
        let direction = seed_of(knowns, seed)?;
        let jvp = self.with_model(|s, exchange| {
            exchange.directional_derivative(&s.wrist, &s.state, &self.inputs, &direction)
        });
        for (out, row) in sensitivity.iter_mut().zip(rows) {
            *out = jvp[row];
        }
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
