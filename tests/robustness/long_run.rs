//! One simulated hour at the Fig. 7 settings stays physical with a constant state size.

use super::*;

/// Simulated time of the long run, s: one hour, as issue 6 asks.
const LONG_RUN: f64 = 3600.0;
/// Communication step of the long run, s.
const LONG_STEP: f64 = 0.01;
/// Steps between two checks of the serialized state size (every simulated second).
const SIZE_EVERY: usize = 100;

fn state_size(fmu: &Fmu, c: Component) -> usize {
    let size_of: unsafe extern "C" fn(Component, *mut c_void, *mut usize) -> c_int =
        fmu.symbol("fmi2SerializedFMUstateSize");
    let size = std::cell::Cell::new(0);
    let status = fmi2::with_state(fmu, c, |state, c| {
        let mut n = 0;
        let status = unsafe { size_of(c, state, &mut n) };
        size.set(n);
        status
    });
    assert_eq!(status, OK);
    size.get()
}

#[test]
fn one_hour_at_the_fig7_settings_stays_physical_with_a_constant_state_size() {
    let fmu = fmu2();
    let (c, _) = fmu.new_instance();
    assert_eq!(fmu.setup(c, Some(LONG_RUN)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    // The limits, read from the instance (the defaults are the Fig. 7 configuration).
    let (status, p) = fmu.get_real(
        c,
        &[
            "supply_pressure",
            "atmospheric_pressure",
            "x.stroke",
            "y.stroke",
        ]
        .map(fmi2::vr),
    );
    assert_eq!(status, OK);
    let (ps, patm, half_stroke) = (p[0], p[1], [p[2] / 2.0, p[3] / 2.0]);
    let watched = ["x.position", "y.position", "x.p1", "x.p2", "y.p1", "y.p2"].map(fmi2::vr);
    let size0 = state_size(fmu, c);
    let steps = (LONG_RUN / LONG_STEP).round() as usize;
    let mut sizes = std::collections::BTreeSet::new();
    let start = Instant::now();
    for k in 0..steps {
        let t = k as f64 * LONG_STEP;
        assert_eq!(fmu.do_step(c, t, LONG_STEP), OK, "step at {t} s");
        let (status, v) = fmu.get_real(c, &watched);
        assert_eq!(status, OK);
        assert!(
            v.iter().all(|v| v.is_finite()),
            "non-finite output at {t} s: {v:?}"
        );
        for axis in 0..2 {
            assert!(
                v[axis].abs() <= half_stroke[axis],
                "position {v:?} at {t} s"
            );
        }
        for &p in &v[2..] {
            assert!(
                (patm / 2.0..=1.05 * ps).contains(&p),
                "pressure {p} Pa outside [Patm/2, 1.05 Ps] at {t} s"
            );
        }
        if k % SIZE_EVERY == SIZE_EVERY - 1 {
            sizes.insert(state_size(fmu, c));
        }
    }
    let wall = start.elapsed().as_secs_f64();
    fmu.free(c);
    println!(
        "long run: {LONG_RUN} s simulated ({steps} steps of {LONG_STEP} s) in {wall:.1} s \
         wall; serialized state {size0} bytes before the first step, {sizes:?} bytes at every \
         simulated second after"
    );
    // Issue 6: the state size stays constant, from before the first step to the hour's end.
    sizes.insert(size0);
    assert_eq!(
        sizes.len(),
        1,
        "serialized state sizes over the run: {sizes:?}"
    );
}
