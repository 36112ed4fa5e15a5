//! The mistakes a new user makes (issue 16, "First contact"): each is refused with a message
//! that names the fix, or runs with a warning that says what is implausible; nothing is left
//! half written. And the loop from `wrist simulate` to `wrist identify --data`.

use crate::common;

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Output;

fn scratch(name: &str) -> PathBuf {
    common::scratch("wrist-first-contact", name)
}

fn wrist<S: AsRef<OsStr>>(args: &[S]) -> Output {
    let args: Vec<&OsStr> = args.iter().map(|a| a.as_ref()).collect();
    common::wrist(&args)
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).to_string()
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// `wrist simulate` with these inputs (CSV text) for `duration`; the output is `out.csv`.
fn simulate_inputs(dir: &Path, inputs: &str, duration: &str, extra: &[&str]) -> Output {
    let input = write(dir, "inputs.csv", inputs);
    let mut args: Vec<String> = vec![
        "simulate".into(),
        "--input".into(),
        input.display().to_string(),
        "--duration".into(),
        duration.into(),
        "--output".into(),
        dir.join("out.csv").display().to_string(),
    ];
    args.extend(extra.iter().map(|s| s.to_string()));
    wrist(&args)
}

fn assert_fails_with(output: &Output, needles: &[&str]) {
    let text = stderr(output);
    assert!(!output.status.success(), "exit 0; stderr: {text}");
    for needle in needles {
        assert!(text.contains(needle), "`{needle}` not in: {text}");
    }
}

#[test]
fn a_typo_in_an_optional_column_is_an_error_with_a_suggestion() {
    let dir = scratch("typo");
    let out = simulate_inputs(&dir, "time,x.ref,x.lod\n0,0,0\n1,0,10\n", "0.5", &[]);
    assert_fails_with(
        &out,
        &[
            "inputs.csv, line 1",
            "`x.lod`",
            "did you mean `x.load`?",
            "--ignore-unknown-columns",
        ],
    );
    assert!(!dir.join("out.csv").exists(), "no output on error");
    // Explicitly ignored: a notice, and the run goes on.
    let out = simulate_inputs(
        &dir,
        "time,x.ref,x.lod\n0,0,0\n1,0,10\n",
        "0.5",
        &["--ignore-unknown-columns"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).contains("column `x.lod` is not an FMU input or output; ignored"));
    // A parameter as a column says where parameters go.
    let out = simulate_inputs(&dir, "time,x.ref,x.mass\n0,0,3\n", "0.5", &[]);
    assert_fails_with(&out, &["`x.mass` is a parameter", "--config RIG.toml"]);
}

#[test]
fn a_step_written_the_fmpy_way_is_a_discontinuity() {
    let dir = scratch("step");
    let out = simulate_inputs(
        &dir,
        "time,x.ref\n0,0\n0.6,0\n0.6,0.001\n1,0.001\n",
        "1",
        &["--output-interval", "0.1"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let record = vibratory_wrist::io::data::load(&dir.join("out.csv")).unwrap();
    let reference: Vec<f64> = record.inputs.iter().map(|i| i.axes[0].reference).collect();
    // Before 0.6 s the first row holds, from 0.6 s on the second.
    assert_eq!(reference[5], 0.0);
    assert_eq!(reference[6], 0.001);
    assert_eq!(reference[10], 0.001);
    // Decreasing time is still refused, naming the line.
    let out = simulate_inputs(&dir, "time,x.ref\n0,0\n0.6,0\n0.5,0\n", "1", &[]);
    assert_fails_with(&out, &["inputs.csv, line 4", "time 0.5 goes back"]);
}

#[test]
fn a_dotted_toml_key_says_to_quote_the_name() {
    let dir = scratch("dotted");
    let rig = write(&dir, "rig.toml", "[parameters]\nx.mass = 2.15\n");
    let out = wrist(&[
        "simulate".as_ref(),
        "--config".as_ref(),
        rig.as_os_str(),
        "--duration".as_ref(),
        "0.1".as_ref(),
        "--output".as_ref(),
        dir.join("out.csv").as_os_str(),
    ]);
    assert_fails_with(
        &out,
        &[
            "rig.toml, key \"x.mass\"",
            "TOML dotted key",
            "\"x.mass\" = 2.15",
        ],
    );
    // A misspelt quoted name gets a suggestion.
    let rig = write(&dir, "rig.toml", "[parameters]\n\"x.mas\" = 2.15\n");
    let out = wrist(&[
        "simulate".as_ref(),
        "--config".as_ref(),
        rig.as_os_str(),
        "--duration".as_ref(),
        "0.1".as_ref(),
        "--output".as_ref(),
        dir.join("out.csv").as_os_str(),
    ]);
    assert_fails_with(&out, &["key \"x.mas\"", "did you mean \"x.mass\"?"]);
}

#[test]
fn a_negative_number_is_checked_as_a_number() {
    let dir = scratch("negative");
    let output = dir.join("out.csv");
    let out = wrist(&[
        "simulate".as_ref(),
        "--duration".as_ref(),
        "-1".as_ref(),
        "--output".as_ref(),
        output.as_os_str(),
    ]);
    assert_fails_with(
        &out,
        &["--duration must be a positive number of seconds, got -1"],
    );
    assert!(!stderr(&out).contains("unexpected argument"));
    let out = wrist(&["search", "--clearance", "-1e-5", "--error-radius", "5e-4"]);
    assert_fails_with(
        &out,
        &["--clearance must be a finite number > 0 (m), got -0.00001"],
    );
}

#[test]
fn an_input_outside_its_range_is_refused_and_one_outside_the_stroke_warned() {
    let dir = scratch("range");
    // 2 meant as mm: outside the FMU's range for x.ref, refused as the FMU refuses it.
    let out = simulate_inputs(&dir, "time,x.ref\n0,0\n0.5,2\n", "0.5", &[]);
    assert_fails_with(
        &out,
        &[
            "inputs.csv, line 3",
            "x.ref = 2 is outside its range [-1, 1] m",
        ],
    );
    // 0.5 meant as mm: inside the range, outside the +-5 mm stroke: a warning, exit 0.
    let out = simulate_inputs(&dir, "time,x.ref,y.ref\n0,0,0\n0.5,0.5,0.001\n", "0.5", &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stderr(&out);
    assert!(
        text.contains("warning: ")
            && text.contains("line 3: x.ref = 0.5 m is outside the stroke")
            && text.contains("references are in m"),
        "{text}"
    );
    assert!(!text.contains("y.ref = "), "y stays inside: {text}");
}

#[test]
fn implausible_search_settings_are_warned() {
    // 0.5 meant as mm: far beyond the reach of the vibration.
    let out = wrist(&[
        "search",
        "--clearance",
        "5e-5",
        "--error-radius",
        "0.5",
        "--trials",
        "100",
        "--duration",
        "1",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stderr(&out);
    assert!(
        text.contains("warning: ") && text.contains("are never found") && text.contains("in m"),
        "{text}"
    );
    // A clearance as large as the radius: everything is found at once.
    let out = wrist(&[
        "search",
        "--clearance",
        "1e-3",
        "--error-radius",
        "5e-4",
        "--trials",
        "100",
        "--duration",
        "1",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("is not smaller than --error-radius"),
        "{}",
        stderr(&out)
    );
    // The paper's own settings warn about nothing.
    let out = wrist(&[
        "search",
        "--clearance",
        "5e-5",
        "--error-radius",
        "5e-4",
        "--trials",
        "100",
        "--duration",
        "1",
    ]);
    assert!(out.status.success());
    assert!(!stderr(&out).contains("warning"), "{}", stderr(&out));
}

#[test]
fn a_bad_output_path_fails_before_the_run_in_one_line() {
    let dir = scratch("paths");
    let csv = dir.join("out.csv");
    let out = wrist(&[
        "simulate".as_ref(),
        "--duration".as_ref(),
        "0.2".as_ref(),
        "--output".as_ref(),
        csv.as_os_str(),
        "--plot".as_ref(),
        "/nonexistent/o.png".as_ref(),
    ]);
    assert_fails_with(
        &out,
        &["--plot /nonexistent/o.png: the folder /nonexistent does not exist"],
    );
    assert_eq!(stderr(&out).lines().count(), 1, "{}", stderr(&out));
    assert!(!csv.exists(), "checked before the run: no CSV written");
    for (flag, file) in [("--heat-map", "map.png"), ("--best", "best.toml")] {
        let bad = format!("/nonexistent/{file}");
        let mut args = vec![
            "design",
            "--clearance",
            "5e-5",
            "--error-radius",
            "5e-4",
            "--heat-map",
            "map.png",
            "--best",
            "best.toml",
        ];
        let at = args.iter().position(|a| *a == flag).unwrap();
        args[at + 1] = &bad;
        let out = wrist(&args);
        assert_fails_with(&out, &[&format!("{flag} {bad}: the folder /nonexistent")]);
    }
}

#[test]
fn a_semicolon_separated_file_is_told_the_delimiter() {
    let dir = scratch("semicolon");
    let out = simulate_inputs(&dir, "time;x.ref\n0;0\n1;0.001\n", "0.5", &[]);
    assert_fails_with(
        &out,
        &[
            "inputs.csv, line 1",
            "separated by `;`",
            "separated by commas",
        ],
    );
}

#[test]
fn an_impossible_run_length_is_refused_at_once_and_success_says_what_was_written() {
    let dir = scratch("long");
    let csv = dir.join("out.csv");
    let start = std::time::Instant::now();
    let out = wrist(&[
        "simulate".as_ref(),
        "--duration".as_ref(),
        "1e9".as_ref(),
        "--output".as_ref(),
        csv.as_os_str(),
    ]);
    assert_fails_with(&out, &["1.000e12 output rows", "raise --output-interval"]);
    assert!(start.elapsed().as_secs() < 10);
    let out = wrist(&[
        "simulate".as_ref(),
        "--duration".as_ref(),
        "0.2".as_ref(),
        "--output".as_ref(),
        csv.as_os_str(),
    ]);
    assert!(out.status.success());
    assert!(
        stderr(&out).contains(&format!("wrote {} (201 rows", csv.display())),
        "{}",
        stderr(&out)
    );
}

/// Interrupted in the middle of a long run, the process ends and leaves neither the output
/// nor a partial file (the output is written whole, after the run). The signal is SIGTERM:
/// Ctrl-C's SIGINT has the same default action, but a test runner started in the
/// background (as CI may start it) passes SIGINT on ignored, and the run would go on.
#[test]
fn an_interrupted_run_leaves_no_file() {
    let dir = scratch("interrupt");
    let csv = dir.join("out.csv");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_wrist"))
        .args([
            "simulate",
            "--duration",
            "20000",
            "--output-interval",
            "0.01",
            "--output",
        ])
        .arg(&csv)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(700));
    let kill = std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let status = child.wait().unwrap();
    assert!(!status.success(), "interrupted: {status}");
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert!(left.is_empty(), "{left:?}");
}

/// The loop from simulation to identification: `wrist simulate`'s output carries the inputs,
/// so it is a record `wrist identify --data` takes.
#[test]
fn simulate_output_is_a_record_identify_takes() {
    let dir = scratch("loop");
    let inputs =
        "time,x.ref,x.load\n0,0,0\n0.8,0,0\n0.8,0.001,0\n1.6,0.001,0\n1.6,-0.001,5\n2.5,-0.001,5\n";
    let out = simulate_inputs(&dir, inputs, "2.5", &["--output-interval", "0.003"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let record = vibratory_wrist::io::data::load(&dir.join("out.csv")).unwrap();
    assert!(record.notices.is_empty(), "{:?}", record.notices);
    assert_eq!(record.inputs[400].axes[0].reference, 0.001);
    assert_eq!(record.inputs[700].axes[0].load, 5.0);
    let rig = write(&dir, "rig.toml", "[parameters]\n\"x.mass\" = 2.15\n");
    let report = dir.join("report.json");
    let out = wrist(&[
        "identify".as_ref(),
        "--data".as_ref(),
        dir.join("out.csv").as_os_str(),
        "--config".as_ref(),
        rig.as_os_str(),
        "--report".as_ref(),
        report.as_os_str(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert!(report["samples"].as_u64().unwrap() > 500, "{report}");
    assert!(report["baseline"]["validation_rmse"]["x.position"].is_number());
}

/// The README's identification quick start, on the record shipped in `examples/identify/`:
/// it runs, writes its report and names the effect the README says it names.
#[test]
fn the_shipped_sample_record_is_identified_as_the_readme_says() {
    let root = common::root();
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    assert!(readme.contains(
        "wrist identify --data examples/identify/record.csv --config examples/identify/rig.toml"
    ));
    assert!(readme.contains("It names `internal_leakage`"));
    let dir = scratch("sample");
    let report = dir.join("record.json");
    let out = wrist(&[
        "identify".as_ref(),
        "--data".as_ref(),
        root.join("examples/identify/record.csv").as_os_str(),
        "--config".as_ref(),
        root.join("examples/identify/rig.toml").as_os_str(),
        "--report".as_ref(),
        report.as_os_str(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(report["effect"], "internal_leakage", "{report}");
}
