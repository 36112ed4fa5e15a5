//! The pulse width modulator, eqs. (2)-(3): a symmetric triangular carrier E(t) of amplitude
//! Em and period Tc, starting at E(0) = 0 rising, compared with the control input u.

/// Carrier E(t) of eq. (2), V.
#[inline]
pub fn carrier(t: f64, amplitude: f64, frequency: f64) -> f64 {
    // h = t - n Tc expressed in periods, in [0, 1): exactly `rem_euclid(1.0)` (the
    // subtraction of the integer part is exact), without the fmod call.
    let periods = t * frequency;
    let mut phase = periods - (periods as i64) as f64;
    if phase < 0.0 {
        phase += 1.0;
    }
    let slope = 4.0 * amplitude;
    if phase < 0.25 {
        slope * phase
    } else if phase < 0.75 {
        amplitude - slope * (phase - 0.25)
    } else {
        slope * (phase - 0.75) - amplitude
    }
}

/// Comparator of eq. (3): S1 = +1 (valve 1 commanded on) when u >= E(t), else -1.
/// S2 = -S1, so valve 2 is commanded on exactly when valve 1 is not.
#[inline]
pub fn s1(u: f64, carrier: f64) -> bool {
    u >= carrier
}
