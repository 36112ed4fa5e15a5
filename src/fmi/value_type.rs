//! The type of an FMU variable's value, as an SSP connector declares it: a leaf, so that
//! the SSP reader (`ssp/`) and its errors (`error.rs`) can both name it.

/// Type of a connector's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type {
    Real,
    Integer,
    Boolean,
    String,
}
