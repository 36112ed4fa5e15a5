//! Many instantiate/step/free cycles do not grow the resident set.

use super::*;

/// FMI 2.0 callbacks with a logger that drops everything, shared by every instance (so the
/// harness allocates nothing per cycle).
struct Quiet2(fmi2::Callbacks);
// SAFETY: read-only after construction; the environment pointer is never dereferenced.
unsafe impl Sync for Quiet2 {}
unsafe extern "C" fn drop_message2(
    _: *mut c_void,
    _: *const c_char,
    _: c_int,
    _: *const c_char,
    _: *const c_char,
    _: *const c_char,
) {
}
static QUIET2: Quiet2 = Quiet2(fmi2::Callbacks {
    logger: Some(drop_message2),
    allocate: None,
    free: None,
    step_finished: None,
    environment: std::ptr::null_mut(),
});

/// Growth of the resident set over 10 000 cycles allowed, bytes: a leak of even 200 bytes
/// per cycle would exceed it.
const RSS_BOUND: usize = 2 << 20;

fn cycle2(fmu: &Fmu, name: &std::ffi::CStr, guid: &std::ffi::CStr, resources: &std::ffi::CStr) {
    let instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const fmi2::Callbacks,
        c_int,
        c_int,
    ) -> Component = fmu.symbol("fmi2Instantiate");
    let c = unsafe {
        instantiate(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            resources.as_ptr(),
            &QUIET2.0,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    assert_eq!(fmu.setup(c, Some(1.0)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    assert_eq!(fmu.do_step(c, 0.0, 0.01), OK);
    fmu.free(c);
}

fn cycle3(
    fmu: &fmi3::Fmu,
    name: &std::ffi::CStr,
    token: &std::ffi::CStr,
    resources: &std::ffi::CStr,
) {
    let instantiate: fmi3::InstantiateCs = fmu.symbol("fmi3InstantiateCoSimulation");
    let c = unsafe {
        instantiate(
            name.as_ptr(),
            token.as_ptr(),
            resources.as_ptr(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            None,
            std::ptr::null(),
        )
    };
    assert!(!c.is_null());
    assert_eq!(fmu.enter_initialization(c, Some(1.0)), OK);
    assert_eq!(fmu.call0("fmi3ExitInitializationMode", c), OK);
    assert_eq!(fmu.do_step(c, 0.0, 0.01), OK);
    fmu.free(c);
}

/// Runs `warm_up` then `cycles` cycles; the RSS before (after the warm-up) and after.
fn measure(warm_up: usize, cycles: usize, mut cycle: impl FnMut()) -> (usize, usize) {
    (0..warm_up).for_each(|_| cycle());
    let before = rss();
    (0..cycles).for_each(|_| cycle());
    (before, rss())
}

#[test]
fn ten_thousand_instantiate_step_free_cycles_do_not_grow_the_resident_set() {
    let (guid, name) = (
        std::ffi::CString::new(vibratory_wrist::fmi::model_description::guid()).unwrap(),
        std::ffi::CString::new("cycle").unwrap(),
    );
    let fmu = fmu2();
    let resources = std::ffi::CString::new(fmu.resources.clone()).unwrap();
    let (before, after) = measure(100, 10_000, || cycle2(fmu, &name, &guid, &resources));
    println!(
        "memory FMI 2.0: 10000 cycles, RSS {before} -> {after} bytes ({:+} bytes)",
        after as i64 - before as i64
    );
    assert!(
        after < before + RSS_BOUND,
        "FMI 2.0: RSS {before} -> {after}"
    );

    let fmu = fmu3();
    let resources = std::ffi::CString::new(fmu.resources.clone()).unwrap();
    let (before, after) = measure(100, 10_000, || cycle3(fmu, &name, &guid, &resources));
    println!(
        "memory FMI 3.0: 10000 cycles, RSS {before} -> {after} bytes ({:+} bytes)",
        after as i64 - before as i64
    );
    assert!(
        after < before + RSS_BOUND,
        "FMI 3.0: RSS {before} -> {after}"
    );
}
