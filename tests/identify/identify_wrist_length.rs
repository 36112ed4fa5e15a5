//! A record too short to decide (issue 11, item 7: when the record cannot decide, say what
//! would): the report's `longer_record` gives the length at which the blocked test would
//! pass (`Evidence::blocks_to_decide`), and a record of the same rig of that length,
//! identified as `wrist identify --data` does (`survey::survey_one`), decides.

use crate::common;

use build_tools::rig_generator::{Case, TrueEffect};
use build_tools::survey::{draw, survey_one};
use serde_json::Value;

/// Identifies `case`; the effects named and the report.
fn identify(case: &Case) -> (Vec<String>, Value) {
    let dir = common::scratch("wrist-identify-length", &case.name);
    let outcome = survey_one(case, &dir).expect("identifies");
    let text = std::fs::read_to_string(dir.join(format!("{}.json", case.name))).unwrap();
    (outcome.named, serde_json::from_str(&text).unwrap())
}

/// Survey record 17-000 (`build-tools survey --seed 17 --first 0 --cases 1`): a leak of
/// both chambers to the atmosphere on one axis, seen from the position alone, 3.6 s. Its
/// validation window holds six predictions; the leak validates 68 % lower, in most of
/// them, but the t test over six blocks does not reach p < 0.01, and nothing is named.
/// The report says how long a record would decide; on the same rig recorded that long (the
/// generator's 4 s pattern of steps repeats, the noise is new) the leak passes the test.
#[test]
fn a_record_too_short_to_decide_says_how_long_one_would_and_that_one_decides() {
    let case = draw(17, 0);
    assert_eq!(case.effects(), [TrueEffect::OrificeExternalLeak]);
    assert!(!case.pressures);
    let (named, report) = identify(&case);
    assert!(named.is_empty(), "named {named:?} on the short record");
    let longer = &report["longer_record"];
    assert_eq!(longer["effect"], "external_leakage", "{report:#}");
    let seconds = longer["record_seconds"].as_f64().unwrap();
    let (blocks, needed) = (
        longer["blocks"].as_u64().unwrap(),
        longer["blocks_needed"].as_u64().unwrap(),
    );
    assert!(needed > blocks, "{longer}");
    assert!(
        seconds > case.duration && seconds < 4.0 * case.duration,
        "{seconds} s asked for a {} s record",
        case.duration
    );
    let long = Case {
        duration: seconds,
        name: format!("{}-long", case.name),
        ..case.clone()
    };
    // The longer record takes the leak past the test against the model without it: it
    // is named, or it passes and the record cannot tell it from a rival (from the
    // position alone a leak and a directional heat exchange lower the pressures alike,
    // docs/identification.md, "Limits"), which the report then says with the experiment
    // that would separate them.
    let (named, report) = identify(&long);
    let passes = report["candidates"].as_array().unwrap().iter().any(|c| {
        c["effect"] == "external_leakage" && !c["verdict"].as_str().unwrap().starts_with("rejected")
    });
    assert!(passes, "{:#}", report["candidates"]);
    if named.is_empty() {
        let rivals = &report["confidence"]["not_distinguishable"];
        assert!(
            rivals
                .as_array()
                .unwrap()
                .iter()
                .any(|e| e == "external_leakage"),
            "{}",
            report["confidence"]
        );
        assert!(!report["suggested_experiment"].is_null(), "{report:#}");
    } else {
        assert_eq!(named, ["external_leakage"], "{}", report["confidence"]);
    }
    assert!(
        report["longer_record"].is_null(),
        "{}",
        report["longer_record"]
    );
}
