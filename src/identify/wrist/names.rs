//! Parameters by FMU name (`variables.rs`): reading and setting them on a parameter set,
//! and the names, ranges and probe strengths of a candidate's parameters.

use crate::identify::wrist::candidates::{Candidate, Scale, LIBRARY};
use crate::model::WristParams;
use crate::variables::{self, AXIS_NAMES};

/// The parameters `names` (FMU names) of `base` set to `values`.
pub fn with_values(base: &WristParams, names: &[String], values: &[f64]) -> WristParams {
    let mut params = *base;
    for (name, &v) in names.iter().zip(values) {
        variables::by_name(name)
            .expect("a parameter of the table")
            .set_model_parameter(&mut params, v);
    }
    params
}

pub(crate) fn value_of(params: &WristParams, name: &str) -> f64 {
    variables::parameter(params, name).unwrap_or(f64::NAN)
}

/// The names of `candidate`'s strength parameter on the measured axes.
pub(crate) fn candidate_names(candidate: &Candidate, axes: &[usize]) -> Vec<String> {
    if candidate.per_axis {
        axes.iter()
            .map(|&i| format!("{}.{}", AXIS_NAMES[i], candidate.parameter))
            .collect()
    } else {
        vec![candidate.parameter.to_string()]
    }
}

/// A moderate strength of the candidate, where its sensitivity is taken for the ranking:
/// the geometric (or arithmetic) middle of its range, a tenth of the way for rates.
pub(crate) fn probe(candidate: &Candidate) -> f64 {
    let (lo, hi) = candidate.range;
    match candidate.scale {
        Scale::Logarithmic => (lo * hi).sqrt(),
        // A force either way: a tenth of the way from "off" (0); a positive range (the
        // polytropic exponent, off at its upper end k): its middle.
        Scale::Linear if lo < 0.0 => 0.1 * hi,
        Scale::Linear => 0.5 * (lo + hi),
    }
}

/// The names of every parameter that `c` fits (strength and companions) on any axis.
pub fn own_names(c: &Candidate, names: &[String]) -> Vec<String> {
    names
        .iter()
        .filter(|n| {
            let base = n.split_once('.').map_or(n.as_str(), |(_, b)| b);
            base == c.parameter || c.free.iter().any(|f| f.name == base)
        })
        .cloned()
        .collect()
}

/// The range a fitted parameter stays in: a candidate's strength or companion range, by
/// its name without the axis prefix; `None` for the baseline's (bounded by the problem).
pub(crate) fn range_of(name: &str) -> Option<(f64, f64)> {
    let base = name.split_once('.').map_or(name, |(_, b)| b);
    LIBRARY.iter().find_map(|c| {
        if c.parameter == base {
            Some(c.range)
        } else {
            c.free.iter().find(|f| f.name == base).map(|f| f.range)
        }
    })
}

/// `params` with candidate `c` at `value` on `names` (and its fixed companions); an axis
/// without a measured position keeps its strength as it was.
pub(crate) fn with_fixed(
    c: &Candidate,
    params: &WristParams,
    names: &[String],
    value: f64,
) -> WristParams {
    let mut out = c.apply(params, value);
    if c.per_axis {
        for prefix in AXIS_NAMES {
            let name = format!("{prefix}.{}", c.parameter);
            if !names.contains(&name) {
                out = with_values(
                    &out,
                    std::slice::from_ref(&name),
                    &[value_of(params, &name)],
                );
            }
        }
    }
    out
}
