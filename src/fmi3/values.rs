//! Getting and setting variables: the scalar getters and setters of every type (through
//! the variable table), binaries, clocks and variable dependencies.

use super::*;

/// Gets scalars of `kind` (`None`: a type no variable has) into `values`.
unsafe fn get<T>(
    instance: fmi3Instance,
    name: &str,
    kind: Option<ValueKind>,
    (vr, nvr): (*const fmi3ValueReference, usize),
    (values, n_values): (*mut T, usize),
    convert: impl Fn(f64) -> T,
) -> fmi3Status {
    call(instance, name, GET, |component| {
        if n_values != nvr {
            return Err(Refusal::CountMismatch {
                values: n_values,
                references: nvr,
                asked: "asked for",
            });
        }
        let vrs = slice(vr, nvr, "valueReferences")?;
        let values = slice_mut(values, nvr, "values")?;
        component.get_values(kind, vrs, values, convert)
    })
}

/// Sets scalars of `kind` (`None`: a type no variable has) from `values`.
unsafe fn set<T: Copy>(
    instance: fmi3Instance,
    name: &str,
    kind: Option<ValueKind>,
    (vr, nvr): (*const fmi3ValueReference, usize),
    (values, n_values): (*const T, usize),
    convert: impl Fn(T) -> f64,
) -> fmi3Status {
    call(instance, name, SET, |component| {
        if n_values != nvr {
            return Err(Refusal::CountMismatch {
                values: n_values,
                references: nvr,
                asked: "given",
            });
        }
        let vrs = slice(vr, nvr, "valueReferences")?;
        let values = slice(values, nvr, "values")?;
        component.set_values(kind, vrs, values, convert)
    })
}

macro_rules! getters_and_setters {
    ($(($get:ident, $set:ident, $t:ty, $kind:expr, $from:expr, $to:expr)),* $(,)?) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $get(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: *mut $t,
            nValues: usize,
        ) -> fmi3Status {
            get(instance, stringify!($get), $kind, (valueReferences, nValueReferences), (values, nValues), $from)
        }

        #[no_mangle]
        pub unsafe extern "C" fn $set(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: *const $t,
            nValues: usize,
        ) -> fmi3Status {
            set(instance, stringify!($set), $kind, (valueReferences, nValueReferences), (values, nValues), $to)
        }
    )*};
}

getters_and_setters!(
    (
        fmi3GetFloat64,
        fmi3SetFloat64,
        fmi3Float64,
        Some(ValueKind::Real),
        |v| v,
        |v| v
    ),
    (
        fmi3GetInt32,
        fmi3SetInt32,
        fmi3Int32,
        Some(ValueKind::Integer),
        |v| v as fmi3Int32,
        f64::from
    ),
    (
        fmi3GetFloat32,
        fmi3SetFloat32,
        fmi3Float32,
        None,
        |v| v as f32,
        f64::from
    ),
    (fmi3GetInt8, fmi3SetInt8, fmi3Int8, None, |_| 0, f64::from),
    (
        fmi3GetUInt8,
        fmi3SetUInt8,
        fmi3UInt8,
        None,
        |_| 0,
        f64::from
    ),
    (
        fmi3GetInt16,
        fmi3SetInt16,
        fmi3Int16,
        None,
        |_| 0,
        f64::from
    ),
    (
        fmi3GetUInt16,
        fmi3SetUInt16,
        fmi3UInt16,
        None,
        |_| 0,
        f64::from
    ),
    (
        fmi3GetUInt32,
        fmi3SetUInt32,
        fmi3UInt32,
        None,
        |_| 0,
        f64::from
    ),
    (
        fmi3GetInt64,
        fmi3SetInt64,
        fmi3Int64,
        None,
        |_| 0,
        |v| v as f64
    ),
    (
        fmi3GetUInt64,
        fmi3SetUInt64,
        fmi3UInt64,
        None,
        |_| 0,
        |v| v as f64
    ),
    (
        fmi3GetBoolean,
        fmi3SetBoolean,
        fmi3Boolean,
        None,
        |_| false,
        |v| f64::from(u8::from(v))
    ),
    (
        fmi3GetString,
        fmi3SetString,
        fmi3String,
        None,
        |_| std::ptr::null(),
        |_| f64::NAN
    ),
);

#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *mut usize,
    values: *mut fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    get(
        instance,
        "fmi3GetBinary",
        None,
        (valueReferences, nValueReferences),
        (values, nValues),
        |_| std::ptr::null(),
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *const usize,
    values: *const fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    set(
        instance,
        "fmi3SetBinary",
        None,
        (valueReferences, nValueReferences),
        (values, nValues),
        |_| f64::NAN,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *mut fmi3Clock,
) -> fmi3Status {
    unsupported(instance, "fmi3GetClock", "clocks")
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _values: *const fmi3Clock,
) -> fmi3Status {
    unsupported(instance, "fmi3SetClock", "clocks")
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    _valueReference: fmi3ValueReference,
    _nDependencies: *mut usize,
) -> fmi3Status {
    unsupported(
        instance,
        "fmi3GetNumberOfVariableDependencies",
        "variable dependencies",
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    _dependent: fmi3ValueReference,
    _elementIndicesOfDependent: *mut usize,
    _independents: *mut fmi3ValueReference,
    _elementIndicesOfIndependents: *mut usize,
    _dependencyKinds: *mut fmi3DependencyKind,
    _nDependencies: usize,
) -> fmi3Status {
    unsupported(
        instance,
        "fmi3GetVariableDependencies",
        "variable dependencies",
    )
}
