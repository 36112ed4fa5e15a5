//! Serialized FMU state (`canSerializeFMUstate`): everything an [`Instance`] needs to go on
//! exactly where it was, as bytes.
//!
//! Layout: the magic `VWFS`, a little-endian `u16` format version, the little-endian `u32`
//! length of the body, the body (a postcard encoding of [`Data`]), then zeros up to
//! [`SIZE`] bytes. Every serialized state has the same size, [`SIZE`], however long the
//! instance has run: postcard writes integers as varints and options by presence, so the
//! body alone moves by a few bytes as counters grow and the event solver's optional parts
//! come and go; a master that allocates its buffer once (or compares sizes over a long run)
//! sees one number. Parameters and inputs are stored by value reference through the
//! variable table and the model state through its serde derive, so neither list is
//! written out here: a variable or a model state added later is serialized without a
//! change to this file. The GUID of the variable table is stored too, so a state of
//! another build of the FMU is refused instead of misread.

use serde::{Deserialize, Serialize};

use super::error::SnapshotError;
use super::{model_description, Experiment, Instance, Interface, State};
use crate::model::{Inputs, WristState};
use crate::simulation::{Configuration, Simulation};
use crate::solver::event::{EventIntegrator, Exchange};
use crate::variables::{self, Causality};

const MAGIC: &[u8; 4] = b"VWFS";
const VERSION: u16 = 5;
/// Bytes of every serialized state. A state of the running two-axis wrist needs about
/// 4.6 KiB (the event solver's dense output is most of it); the rest is headroom for the
/// varint widths and optional parts, far more than they can take (checked by a test).
pub const SIZE: usize = 8192;
/// Magic, version and body length.
const HEADER: usize = 4 + 2 + 4;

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
    interface: Interface,
    /// Model exchange: the friction branches held since the last event.
    exchange: Option<Exchange>,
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

fn restore_parameters(values: &Values) -> Result<Configuration, SnapshotError> {
    let mut configuration = Configuration::default();
    for &(vr, value) in values {
        let variable = variables::by_value_reference(vr)
            .filter(|v| v.causality() == Causality::Parameter)
            .ok_or(SnapshotError::NoParameter(vr))?;
        variable.check(value)?;
        variable.set_parameter(&mut configuration, value);
    }
    Ok(configuration)
}

fn restore_inputs(values: &Values, checked: bool) -> Result<Inputs, SnapshotError> {
    let mut restored = Inputs::default();
    for &(vr, value) in values {
        let variable = variables::by_value_reference(vr)
            .filter(|v| v.causality() == Causality::Input)
            .ok_or(SnapshotError::NoInput(vr))?;
        if checked {
            variable.check(value)?;
        }
        variable.set_input(&mut restored, value);
    }
    Ok(restored)
}

/// The instance as [`SIZE`] bytes; an error only if the body outgrew them (a defect of
/// this build, reported instead of written truncated).
pub fn to_bytes(instance: &Instance) -> Result<Vec<u8>, SnapshotError> {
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
        interface: instance.interface,
        exchange: instance.exchange,
    };
    let body =
        postcard::to_stdvec(&data).map_err(|e| SnapshotError::NotSerializable(e.to_string()))?;
    if body.len() > SIZE - HEADER {
        return Err(SnapshotError::TooLarge {
            needed: body.len() + HEADER,
            size: SIZE,
        });
    }
    let mut bytes = Vec::with_capacity(SIZE);
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&VERSION.to_le_bytes());
    bytes.extend_from_slice(&(body.len() as u32).to_le_bytes());
    bytes.extend(body);
    bytes.resize(SIZE, 0);
    Ok(bytes)
}

/// An instance from bytes written by [`to_bytes`]; an error says what does not fit.
pub fn from_bytes(bytes: &[u8]) -> Result<Instance, SnapshotError> {
    let body = bytes
        .strip_prefix(MAGIC.as_slice())
        .ok_or(SnapshotError::BadMagic)?;
    let (version, body) = body
        .split_first_chunk::<2>()
        .ok_or(SnapshotError::Truncated)?;
    let version = u16::from_le_bytes(*version);
    if version != VERSION {
        return Err(SnapshotError::Version {
            found: version,
            reads: VERSION,
        });
    }
    if bytes.len() != SIZE {
        return Err(SnapshotError::Corrupt(format!(
            "{} bytes, this FMU's states have {SIZE}",
            bytes.len()
        )));
    }
    let (length, body) = body
        .split_first_chunk::<4>()
        .ok_or(SnapshotError::Truncated)?;
    let body = body
        .get(..u32::from_le_bytes(*length) as usize)
        .ok_or_else(|| SnapshotError::Corrupt("body length past the end".into()))?;
    let data: Data =
        postcard::from_bytes(body).map_err(|e| SnapshotError::Corrupt(e.to_string()))?;
    if data.guid != model_description::guid() {
        return Err(SnapshotError::OtherFmu {
            found: data.guid,
            this: model_description::guid().to_string(),
        });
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
        interface: data.interface,
        exchange: data.exchange,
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
        let mut b = from_bytes(&to_bytes(&a).unwrap()).unwrap();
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
        let bytes = to_bytes(&Instance::new(Configuration::default())).unwrap();
        assert!(from_bytes(&bytes[..bytes.len() - 3])
            .unwrap_err()
            .to_string()
            .contains("corrupt"));
        let mut long = bytes.clone();
        long[6..10].copy_from_slice(&(SIZE as u32).to_le_bytes());
        assert!(from_bytes(&long)
            .unwrap_err()
            .to_string()
            .contains("past the end"));
    }

    /// The body of a running instance stays far below [`SIZE`]: what can still vary (the
    /// counters' varints, at most 10 bytes each, and the optional parts of the event
    /// solver, a few hundred bytes) fits the headroom many times.
    #[test]
    fn a_running_state_leaves_headroom_in_the_fixed_size() {
        let mut a = Instance::new(Configuration::default());
        a.exit_initialization().unwrap();
        a.state = State::StepMode;
        let mut largest = 0;
        for k in 0..2000 {
            a.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
            let bytes = to_bytes(&a).unwrap();
            assert_eq!(bytes.len(), SIZE);
            let body = u32::from_le_bytes(bytes[6..10].try_into().unwrap()) as usize;
            largest = largest.max(body + HEADER);
        }
        assert!(largest + 2048 <= SIZE, "largest state {largest} bytes");
    }
}
