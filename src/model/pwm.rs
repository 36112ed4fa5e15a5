//! The pulse width modulator, eqs. (2)-(3): a symmetric triangular carrier E(t) of amplitude
//! Em and period Tc, starting at E(0) = 0 rising, compared with the control input u.

/// Carrier E(t) of eq. (2), V.
#[inline]
pub fn carrier(t: f64, amplitude: f64, frequency: f64) -> f64 {
    // h = t - n Tc expressed in periods, in [0, 1): exactly `rem_euclid(1.0)` (the
    // subtraction of the integer part is exact), without the fmod call.
    // (Beyond 2^52 periods every f64 is an integer: phase 0.)
    let periods = t * frequency;
    let mut phase = if periods.abs() < 4.5e15 {
        periods - (periods as i64) as f64
    } else {
        0.0
    };
    if phase < 0.0 {
        phase += 1.0;
    }
    carrier_with_phase(phase, amplitude)
}

/// E at a phase in [0, 1) of the period (eq. 2).
#[inline]
fn carrier_with_phase(phase: f64, amplitude: f64) -> f64 {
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

#[cfg(test)]
mod tests {
    /// The cheap phase is bit for bit the `rem_euclid` of eq. (2)'s `h = t - n Tc`.
    #[test]
    fn phase_is_exactly_rem_euclid() {
        let mut t: f64 = -3.7;
        while t < 50.0 {
            for f in [1e-3_f64, 6.0, 14.0, 16.0, 999.9] {
                let reference = super::carrier_with_phase((t * f).rem_euclid(1.0), 10.0);
                assert_eq!(super::carrier(t, 10.0, f).to_bits(), reference.to_bits());
            }
            t += 0.000_123_7;
        }
    }
}
