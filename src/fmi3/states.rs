//! FMU states: get, set, free, serialize and deserialize (section 2.2.6.4).

use super::*;

/// The FMU states of this layer (see [`SavedStates`]).
const STATES: SavedStates = SavedStates {
    tag: 0x5657_4649_3353_5441,
    name: "FMUState",
};

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    call(instance, "fmi3GetFMUState", ANY, |component| {
        STATES.store(FMUState, component.core.clone())?;
        component.event("fmi3GetFMUState");
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    call(instance, "fmi3SetFMUState", ANY, |component| {
        component.core = STATES.saved(FMUState)?.clone();
        component.event("fmi3SetFMUState");
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    call(instance, "fmi3FreeFMUState", ANY, |_| {
        STATES.free(FMUState)?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    call(instance, "fmi3SerializedFMUStateSize", ANY, |_| {
        non_null(size, "size")?;
        *size = STATES.serialized_size(FMUState)?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    call(instance, "fmi3SerializeFMUState", ANY, |_| {
        STATES.serialize_into(
            FMUState,
            serializedState,
            size,
            "fmi3SerializedFMUStateSize",
        )?;
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    call(instance, "fmi3DeserializeFMUState", ANY, |_| {
        let bytes = slice(serializedState, size, "serializedState")?;
        STATES.store(FMUState, snapshot::from_bytes(bytes)?)?;
        Ok(Status::Ok)
    })
}
