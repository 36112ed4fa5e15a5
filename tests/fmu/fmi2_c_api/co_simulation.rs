//! A co-simulation instance: every function in every state, NULL instances, unknown value
//! references and bad values, a wrong GUID; then its behaviour: state round trips, calling
//! orders, reset, several instances, the logger, baked rig settings and packaging.

use super::*;

#[test]
fn every_function_in_every_state_is_accepted_or_refused_as_the_standard_says() {
    let fmu = fmu();
    let calls = calls();
    assert_eq!(
        calls.len(),
        40,
        "every function of fmi2Functions.h with an instance"
    );
    state_walk::every_call_in_every_state(fmu, &calls, reach, |f, c| f.free(c));
}

#[test]
fn null_instances_and_null_arrays_are_refused_without_a_crash() {
    let fmu = fmu();
    for (name, _, call) in calls() {
        assert_eq!(call(fmu, std::ptr::null_mut()), ERROR, "{name}(NULL)");
    }
    fmu.free(std::ptr::null_mut());
    let (c, _) = fmu.initialized();
    let f: unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> Status =
        fmu.symbol("fmi2GetReal");
    assert_eq!(
        unsafe { f(c, std::ptr::null(), 3, std::ptr::null_mut()) },
        ERROR
    );
    fmu.free(c);
}

#[test]
fn unknown_value_references_and_bad_values_are_refused_naming_the_variable() {
    let fmu = fmu();
    let (c, environment) = fmu.new_instance();
    assert_eq!(fmu.set_real(c, &[999_999], &[1.0]), ERROR);
    assert_eq!(fmu.set_real(c, &[vr("x.mass")], &[f64::NAN]), ERROR);
    assert_eq!(fmu.set_real(c, &[vr("x.mass")], &[-1.0]), ERROR);
    assert_eq!(fmu.set_real(c, &[vr("x.ref")], &[f64::INFINITY]), ERROR);
    assert_eq!(fmu.set_real(c, &[vr("x.position")], &[0.0]), ERROR);
    let texts: Vec<String> = messages_of(environment)
        .into_iter()
        .map(|m| m.text)
        .collect();
    assert!(texts.iter().any(|t| t.contains("999999")), "{texts:#?}");
    assert!(
        texts.iter().filter(|t| t.contains("x.mass")).count() >= 2,
        "{texts:#?}"
    );
    assert!(texts.iter().any(|t| t.contains("x.ref")), "{texts:#?}");
    assert!(texts.iter().any(|t| t.contains("x.position")), "{texts:#?}");
    // Inconsistent parameters are refused at exitInitializationMode, naming them.
    assert_eq!(fmu.set_real(c, &[vr("supply_pressure")], &[50_000.0]), OK);
    assert_eq!(fmu.setup(c, None), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), ERROR);
    assert!(messages_of(environment).iter().any(
        |m| m.text.contains("supply_pressure") && m.text.contains("fmi2ExitInitializationMode")
    ));
    fmu.free(c);
}

#[test]
fn a_wrong_guid_is_refused_with_a_message() {
    let fmu = fmu();
    let (c, environment) = fmu.instantiate(
        "wrist",
        "{00000000-0000-0000-0000-000000000000}",
        &fmu.resources,
    );
    assert!(c.is_null());
    let messages = messages_of(environment);
    assert!(
        messages
            .iter()
            .any(|m| m.status == ERROR && m.text.contains("GUID")),
        "{messages:#?}"
    );
    // Model exchange (0) and co-simulation (1) are offered, no other type.
    let f: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const Callbacks,
        c_int,
        c_int,
    ) -> Component = fmu.symbol("fmi2Instantiate");
    let callbacks = Callbacks {
        logger: Some(logger),
        allocate: None,
        free: None,
        step_finished: None,
        environment: std::ptr::null_mut(),
    };
    let (name, token) = (CString::new("me").unwrap(), CString::new(guid()).unwrap());
    let other = unsafe {
        f(
            name.as_ptr(),
            2,
            token.as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            1,
        )
    };
    assert!(other.is_null(), "fmuType 2 is neither interface");
    let none = unsafe {
        f(
            name.as_ptr(),
            1,
            token.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            1,
        )
    };
    assert!(none.is_null(), "no callbacks: refused");
}

// ---------------------------------------------------------------------- behaviour

#[test]
fn state_round_trip_gives_identical_outputs_in_place_and_in_a_fresh_instance() {
    let fmu = fmu();
    let (c, _) = fmu.initialized();
    assert_eq!(fmu.set_real(c, &[vr("x.load")], &[4.0]), OK);
    fmu.run(c, 0.0, 0.3, 1e-3);
    let get: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status =
        fmu.symbol("fmi2GetFMUstate");
    let set: unsafe extern "C" fn(Component, *mut c_void) -> Status = fmu.symbol("fmi2SetFMUstate");
    let free: unsafe extern "C" fn(Component, *mut *mut c_void) -> Status =
        fmu.symbol("fmi2FreeFMUstate");
    let deserialize: unsafe extern "C" fn(
        Component,
        *const c_char,
        usize,
        *mut *mut c_void,
    ) -> Status = fmu.symbol("fmi2DeSerializeFMUstate");
    let mut saved: *mut c_void = std::ptr::null_mut();
    assert_eq!(unsafe { get(c, &mut saved) }, OK);
    let (status, bytes) = serialize(fmu, c, saved);
    assert_eq!(status, OK);
    let first = fmu.run(c, 0.3, 0.5, 1e-3);
    assert_eq!(unsafe { set(c, saved) }, OK);
    let again = fmu.run(c, 0.3, 0.5, 1e-3);
    assert_eq!(first, again, "restored in place");
    // A fresh instance from the serialized bytes.
    let (fresh, _) = fmu.new_instance();
    let mut restored: *mut c_void = std::ptr::null_mut();
    assert_eq!(
        unsafe { deserialize(fresh, bytes.as_ptr().cast(), bytes.len(), &mut restored) },
        OK
    );
    assert_eq!(unsafe { set(fresh, restored) }, OK);
    let from_bytes = fmu.run(fresh, 0.3, 0.5, 1e-3);
    assert_eq!(first, from_bytes, "restored from bytes in a fresh instance");
    // Corrupt bytes are refused.
    let mut broken: *mut c_void = std::ptr::null_mut();
    assert_eq!(
        unsafe { deserialize(fresh, bytes.as_ptr().cast(), bytes.len() / 2, &mut broken) },
        ERROR
    );
    assert!(broken.is_null());
    unsafe {
        free(c, &mut saved);
        free(fresh, &mut restored);
    }
    fmu.free(c);
    fmu.free(fresh);
}

#[test]
fn values_set_before_or_after_setup_experiment_give_the_same_run() {
    let fmu = fmu();
    let settings = [vr("x.mass"), vr("x.ref"), vr("y.load")];
    let values = [3.15, 0.8e-3, -6.0];
    let (before, _) = fmu.new_instance();
    assert_eq!(fmu.set_real(before, &settings, &values), OK);
    assert_eq!(fmu.setup(before, Some(1.0)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", before), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", before), OK);
    let (after, _) = fmu.new_instance();
    assert_eq!(fmu.setup(after, Some(1.0)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", after), OK);
    assert_eq!(fmu.set_real(after, &settings, &values), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", after), OK);
    let a = fmu.run(before, 0.0, 0.3, 2e-3);
    let b = fmu.run(after, 0.0, 0.3, 2e-3);
    assert_eq!(a, b);
    // The settings took effect: x moved towards its reference.
    let (_, position) = fmu.get_real(before, &[vr("x.position")]);
    assert!(position[0] > 0.3e-3, "x = {}", position[0]);
    fmu.free(before);
    fmu.free(after);
}

#[test]
fn stop_time_undefined_allows_steps_up_to_the_limit_and_a_defined_one_refuses_steps_past_it() {
    let fmu = fmu();
    let (c, _) = fmu.new_instance();
    assert_eq!(fmu.setup(c, None), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    // Variable step sizes, past the default experiment's stop time.
    assert_eq!(fmu.do_step(c, 0.0, 0.0123), OK);
    assert_eq!(fmu.do_step(c, 0.0123, 2.5), OK);
    assert_eq!(fmu.do_step(c, 2.5123, 0.5), OK);
    assert_eq!(fmu.do_step(c, 3.0123, 0.0), ERROR, "zero step");
    assert_eq!(fmu.do_step(c, 3.0123, -1e-3), ERROR, "negative step");
    assert_eq!(fmu.do_step(c, 1.0, 1e-3), ERROR, "not the FMU's time");
    fmu.free(c);
    // Issue 6: a huge step without a stop time to refuse it is a defined error naming the
    // limit (README, "Robustness"), not an eternity of simulation; the instance goes on.
    let (c, environment) = fmu.new_instance();
    assert_eq!(fmu.setup(c, None), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    for huge in [1000.0, 1e300, f64::MAX] {
        assert_eq!(fmu.do_step(c, 0.0, huge), ERROR, "step of {huge} s");
    }
    assert!(messages_of(environment)
        .iter()
        .any(|m| m.text.contains("longer than the 100 s")));
    assert_eq!(
        fmu.do_step(c, 0.0, 0.01),
        OK,
        "a refused step changes nothing"
    );
    fmu.free(c);
    let (c, environment) = fmu.new_instance();
    assert_eq!(fmu.setup(c, Some(0.5)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    assert_eq!(fmu.do_step(c, 0.0, 0.4), OK);
    assert_eq!(fmu.do_step(c, 0.4, 0.2), ERROR);
    assert!(messages_of(environment)
        .iter()
        .any(|m| m.text.contains("stopTime")));
    assert_eq!(
        fmu.do_step(c, 0.4, 0.1),
        OK,
        "a refused step changes nothing"
    );
    fmu.free(c);
}

#[test]
fn reset_gives_a_fresh_instance_and_instances_share_nothing() {
    let fmu = fmu();
    let (solo, _) = fmu.initialized();
    let reference = fmu.run(solo, 0.0, 0.2, 1e-3);
    // Reset after a run with other settings.
    let (c, _) = fmu.new_instance();
    assert_eq!(
        fmu.set_real(c, &[vr("x.mass"), vr("x.ref")], &[3.15, 1e-3]),
        OK
    );
    assert_eq!(fmu.setup(c, Some(10.0)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    fmu.run(c, 0.0, 0.1, 1e-3);
    assert_eq!(fmu.call0("fmi2Reset", c), OK);
    assert_eq!(fmu.setup(c, Some(10.0)), OK);
    assert_eq!(fmu.call0("fmi2EnterInitializationMode", c), OK);
    assert_eq!(fmu.call0("fmi2ExitInitializationMode", c), OK);
    assert_eq!(fmu.run(c, 0.0, 0.2, 1e-3), reference, "reset");
    // Two instances stepped in turns, one of them with other inputs.
    let (a, _) = fmu.initialized();
    let (b, _) = fmu.initialized();
    assert_eq!(
        fmu.set_real(b, &[vr("x.load"), vr("y.ref")], &[10.0, 1e-3]),
        OK
    );
    let mut from_a = Vec::new();
    for k in 0..200 {
        let t = k as f64 * 1e-3;
        from_a.extend(fmu.run(a, t, t + 1e-3, 1e-3));
        fmu.run(b, t, t + 1e-3, 1e-3);
    }
    assert_eq!(from_a, reference, "interleaved with another instance");
    for c in [solo, c, a, b] {
        fmu.free(c);
    }
}

/// Errors always reach the logger, with logging off and whatever the categories (as in the
/// Reference FMUs); events only with logging on and `logEvents` enabled.
#[test]
fn the_logger_gets_errors_always_and_events_only_when_logging_is_on() {
    let fmu = fmu();
    let name = String::from("arm.wrist");
    let (c, environment) = fmu.instantiate(&name, guid(), &fmu.resources);
    drop(name); // the FMU keeps its own copy
    assert_eq!(fmu.set_real(c, &[999_999], &[0.0]), ERROR);
    let messages = messages_of(environment);
    assert!(!messages.is_empty());
    assert!(
        messages.iter().all(|m| m.instance == "arm.wrist"),
        "{messages:#?}"
    );
    let set_logging: unsafe extern "C" fn(Component, c_int, usize, *const *const c_char) -> Status =
        fmu.symbol("fmi2SetDebugLogging");
    assert_eq!(unsafe { set_logging(c, 0, 0, std::ptr::null()) }, OK);
    let before = messages_of(environment).len();
    assert_eq!(fmu.call0("fmi2Reset", c), OK);
    assert_eq!(
        messages_of(environment).len(),
        before,
        "logging off: no events"
    );
    // A bad value with logging off: the message that names it still reaches the logger.
    let mass = vr("x.mass");
    assert_eq!(fmu.set_real(c, &[mass], &[-1.0]), ERROR);
    let messages = messages_of(environment);
    assert_eq!(
        messages.len(),
        before + 1,
        "logging off: errors still logged"
    );
    let last = messages.last().unwrap();
    assert!(
        last.text.contains("x.mass") && last.text.contains("outside its range"),
        "{last:#?}"
    );
    assert_eq!(last.status, ERROR);
    assert_eq!(fmu.call0("fmi2Reset", c), OK);
    // On again, events only: errors are still reported, events now too.
    let events = CString::new("logEvents").unwrap();
    assert_eq!(
        unsafe { set_logging(c, 1, 1, [events.as_ptr()].as_ptr()) },
        OK
    );
    let before = messages_of(environment).len();
    assert_eq!(fmu.call0("fmi2Reset", c), OK);
    assert!(messages_of(environment).len() > before, "logEvents is on");
    // Errors only: events are not reported, errors are.
    let errors = CString::new("logStatusError").unwrap();
    assert_eq!(
        unsafe { set_logging(c, 1, 1, [errors.as_ptr()].as_ptr()) },
        OK
    );
    let before = messages_of(environment).len();
    assert_eq!(fmu.call0("fmi2Reset", c), OK);
    assert_eq!(messages_of(environment).len(), before, "logEvents is off");
    assert_eq!(fmu.set_real(c, &[999_999], &[0.0]), ERROR);
    assert_eq!(messages_of(environment).len(), before + 1);
    let unknown = CString::new("logNothing").unwrap();
    assert_eq!(
        unsafe { set_logging(c, 1, 1, [unknown.as_ptr()].as_ptr()) },
        ERROR
    );
    fmu.free(c);
}

/// An FMU with rig settings baked in: the binary starts from them, the XML declares them,
/// and the resource URI is found with and without a trailing slash.
#[test]
fn baked_rig_settings_are_read_from_resources_with_or_without_trailing_slash() {
    let rig = tempfile::NamedTempFile::new().unwrap();
    std::fs::write(
        rig.path(),
        "[parameters]\n\"x.mass\" = 3.15\n\"y.carrier_frequency\" = 20.0\n",
    )
    .unwrap();
    let (fmi2, _) = common::build("fmi2_c_api_rig", Some(rig.path()));
    let baked = open(&fmi2);
    let dir = common::unzip(&fmi2);
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml")).unwrap();
    let mass = xml.find("name=\"x.mass\"").unwrap();
    assert!(
        xml[mass..mass + 400].contains("start=\"3.15\""),
        "XML start value baked"
    );
    let resources: PathBuf = PathBuf::from(baked.resources.trim_start_matches("file://"));
    for uri in [url_of(&resources), format!("{}/", url_of(&resources))] {
        let (c, _) = baked.instantiate("wrist", guid(), &uri);
        assert!(!c.is_null(), "{uri}");
        assert_eq!(baked.setup(c, None), OK);
        assert_eq!(baked.call0("fmi2EnterInitializationMode", c), OK);
        let (status, values) =
            baked.get_real(c, &[vr("x.mass"), vr("y.carrier_frequency"), vr("y.mass")]);
        assert_eq!(status, OK);
        assert_eq!(values, [3.15, 20.0, 1.7], "{uri}");
        baked.free(c);
    }
}

/// What an importer's user reads in the FMUs: the packaging date in the model description,
/// and documentation that names the default solver (the event solver, not RK4 sub-steps).
#[test]
fn the_packaged_fmus_are_dated_and_document_the_default_solver() {
    for fmu in <[PathBuf; 2]>::from(common::fmus("fmi2_c_api")) {
        let dir = common::unzip(&fmu);
        let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml")).unwrap();
        let at = xml
            .find("generationDateAndTime=\"")
            .expect("a generation date");
        let date = &xml[at + 23..at + 23 + 20];
        assert!(
            date.len() == 20 && date.ends_with('Z') && &date[4..5] == "-" && &date[10..11] == "T",
            "{date}"
        );
        let html = std::fs::read_to_string(dir.path().join("documentation/index.html")).unwrap();
        assert!(!html.contains("sub-steps"), "{}", fmu.display());
        assert!(html.contains("event-accurate Dormand-Prince 5(4)"));
        assert!(html.contains("Warnings and errors always reach"));
    }
}
