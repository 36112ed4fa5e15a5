//! An undeclared steady external force (effect `constant_load`, issue 4).
//!
//! Eq. (9) has an external load F_l, which the FMU takes as an input. A rig may carry a
//! load nobody declared: gravity on a tilted axis (M g sin(theta)), the pull of the hoses or
//! of a cable, a preloaded spring near its working point. Its simplest description is a
//! constant force F_c added to F_l (N, positive pushes towards +x). `F_c = 0` is the paper's
//! model.

/// The external force on the piston: the declared load plus the undeclared constant one.
#[inline]
pub fn total(declared: f64, constant: f64) -> f64 {
    if constant != 0.0 {
        declared + constant
    } else {
        // Kept apart so that the paper's model sees its load unchanged, sign of zero and all.
        declared
    }
}
