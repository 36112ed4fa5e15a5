//! Serialized FMU state (`canSerializeFMUstate`): everything an [`Instance`] needs to go on
//! exactly where it was, as bytes.
//!
//! Layout: the magic `VWFS`, a little-endian `u16` format version, then a postcard
//! encoding of [`Data`]. Parameters and inputs are stored by value reference through the
//! variable table and the model state through its serde derive, so neither list is
//! written out here: a variable or a model state added later is serialized without a
//! change to this file. The GUID of the variable table is stored too, so a state of
//! another build of the FMU is refused instead of misread.

use serde::{Deserialize, Serialize};

use super::{model_description, Experiment, Instance, State};
use crate::model::{Inputs, WristState};
use crate::simulation::{Configuration, Simulation};
use crate::solver::event::EventIntegrator;
use crate::variables::{self, Causality};

const MAGIC: &[u8; 4] = b"VWFS";
const VERSION: u16 = 3;

/// Values by value reference.
type Values = Vec<(u32, f64)>;

#[derive(Serialize, Deserialize)]
struct Data {
    guid: String,
    state: State,
    experiment: Experiment,
    base: Values,
    configuration: Values,
    inputs: Values,
    input_derivatives: Values,
    /// Time, model state and event-solver integration of the running simulation.
    simulation: Option<(f64, WristState, EventIntegrator)>,
}

fn parameters(configuration: &Configuration) -> Values {
    variables::of_causality(Causality::Parameter)
        .map(|v| {
            (
                v.value_reference,
                v.parameter(configuration).expect("parameter"),
            )
        })
        .collect()
}

fn inputs(inputs: &Inputs) -> Values {
    variables::of_causality(Causality::Input)
        .map(|v| (v.value_reference, v.input(inputs).expect("input")))
        .collect()
}

fn restore_parameters(values: &Values) -> Result<Configuration, String> {
    let mut configuration = Configuration::default();
    for &(vr, value) in values {
        let variable = variables::by_value_reference(vr)
            .filter(|v| v.causality() == Causality::Parameter)
            .ok_or_else(|| format!("serialized state: {vr} is no parameter"))?;
        variable.check(value)?;
        variable.set_parameter(&mut configuration, value);
    }
    Ok(configuration)
}

fn restore_inputs(values: &Values, checked: bool) -> Result<Inputs, String> {
    let mut restored = Inputs::default();
    for &(vr, value) in values {
        let variable = variables::by_value_reference(vr)
            .filter(|v| v.causality() == Causality::Input)
            .ok_or_else(|| format!("serialized state: {vr} is no input"))?;
        if checked {
            variable.check(value)?;
        }
        variable.set_input(&mut restored, value);
    }
    Ok(restored)
}

/// The instance as bytes.
pub fn to_bytes(instance: &Instance) -> Vec<u8> {
    let data = Data {
        guid: model_description::guid().to_string(),
        state: instance.state,
        experiment: instance.experiment,
        base: parameters(&instance.base),
        configuration: parameters(&instance.configuration),
        inputs: inputs(&instance.inputs),
        input_derivatives: inputs(&instance.input_derivatives),
        simulation: instance
            .simulation
            .as_ref()
            .map(|s| (s.time, s.state, *s.event_integrator())),
    };
    let mut bytes = MAGIC.to_vec();
    bytes.extend_from_slice(&VERSION.to_le_bytes());
    bytes.extend(postcard::to_stdvec(&data).expect("plain data serializes"));
    bytes
}

/// An instance from bytes written by [`to_bytes`]; an error says what does not fit.
pub fn from_bytes(bytes: &[u8]) -> Result<Instance, String> {
    let body = bytes
        .strip_prefix(MAGIC.as_slice())
        .ok_or("not a serialized state of this FMU (bad magic)")?;
    let (version, body) = body
        .split_first_chunk::<2>()
        .ok_or("serialized state truncated")?;
    let version = u16::from_le_bytes(*version);
    if version != VERSION {
        return Err(format!(
            "serialized state has format version {version}, this FMU reads {VERSION}"
        ));
    }
    let data: Data =
        postcard::from_bytes(body).map_err(|e| format!("serialized state is corrupt: {e}"))?;
    if data.guid != model_description::guid() {
        return Err(format!(
            "serialized state belongs to the FMU with GUID {}, this is {}",
            data.guid,
            model_description::guid()
        ));
    }
    let configuration = restore_parameters(&data.configuration)?;
    let inputs = restore_inputs(&data.inputs, true)?;
    let simulation = data.simulation.map(|(time, state, event)| {
        let mut simulation =
            Simulation::new(configuration.params, configuration.solver, time, &inputs);
        simulation.restore(time, state, event);
        simulation
    });
    Ok(Instance {
        base: restore_parameters(&data.base)?,
        configuration,
        inputs,
        input_derivatives: restore_inputs(&data.input_derivatives, false)?,
        experiment: data.experiment,
        state: data.state,
        simulation,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::ValueKind;

    #[test]
    fn a_deserialized_instance_continues_bit_identically() {
        let mut a = Instance::new(Configuration::default());
        let load = variables::by_name("x.load").unwrap().value_reference;
        a.set(load, ValueKind::Real, 5.0).unwrap();
        a.exit_initialization().unwrap();
        a.state = State::StepMode;
        a.do_step(0.0, 0.0317).unwrap();
        let mut b = from_bytes(&to_bytes(&a)).unwrap();
        for _ in 0..50 {
            let t = a.time();
            a.do_step(t, 1e-3).unwrap();
            b.do_step(t, 1e-3).unwrap();
        }
        assert_eq!(a.outputs(), b.outputs());
        assert_eq!(a.simulation.unwrap().state, b.simulation.unwrap().state);
    }

    #[test]
    fn garbage_is_refused_with_a_reason() {
        assert!(from_bytes(b"nonsense").is_err());
        let mut bytes = to_bytes(&Instance::new(Configuration::default()));
        bytes.truncate(bytes.len() - 3);
        assert!(from_bytes(&bytes).unwrap_err().contains("corrupt"));
    }
}
