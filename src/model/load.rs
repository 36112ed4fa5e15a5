//! An undeclared external force (effect `constant_load`, issue 4).
//!
//! Eq. (9) has an external load F_l, which the FMU takes as an input. A rig may carry a
//! load nobody declared: gravity on a tilted axis (M g sin(theta)), the pull of the hoses or
//! of a cable, a preloaded spring near its working point. Its simplest description is a
//! constant force F_c added to F_l (N, positive pushes towards +x), the `constant` form. A
//! hose or a cable that bends with the stroke also pulls back in proportion to the
//! displacement: the `spring` form adds -k_l x (k_l in N/m, about the stroke's centre,
//! where the paper's x = 0 is). `F_c = 0`, `k_l = 0` is the paper's model.

use super::dual::Real;

/// The external force on the piston at position `x`: the declared load plus the
/// undeclared constant one and the spring's pull.
#[inline]
pub fn total<S: Real>(declared: S, constant: f64, stiffness: f64, x: S) -> S {
    if constant != 0.0 || stiffness != 0.0 {
        declared + constant - x * stiffness
    } else {
        // Kept apart so that the paper's model sees its load unchanged, sign of zero and all.
        declared
    }
}
