//! Rig settings (docs/formats.md s.2), data files (s.1) and `wrist simulate`: values are applied,
//! every bad file is an error naming the file and the line or key, and nothing partial is
//! left behind.

use std::path::{Path, PathBuf};
use std::process::Command;

use vibratory_wrist::io::{data, rig, Location};
use vibratory_wrist::simulation::{Configuration, InputSignal};
use vibratory_wrist::variables::{self, Causality};

/// A new empty scratch directory, kept after the test.
fn scratch(name: &str) -> PathBuf {
    crate::common::scratch("wrist-files", name)
}

fn parse_rig(text: &str) -> Result<Configuration, vibratory_wrist::io::FileError> {
    rig::parse(text, Path::new("rig.toml"), Configuration::default())
}

#[test]
fn rig_settings_override_the_defaults() {
    let c = parse_rig("[parameters]\n\"x.mass\" = 3.15\n\"y.carrier_frequency\" = 12\n\"supply_pressure\" = 5e5\n").unwrap();
    assert_eq!(c.params.x.mass, 3.15);
    assert_eq!(c.params.y.carrier_frequency, 12.0);
    assert_eq!(c.params.supply_pressure, 5e5);
    assert_eq!(c.params.y.mass, Configuration::default().params.y.mass);
}

#[test]
fn every_parameter_of_the_table_can_be_set_from_a_rig_file() {
    for v in variables::of_causality(Causality::Parameter) {
        let start = v.start().unwrap();
        let value = if v.in_range(start * 1.01) {
            start * 1.01
        } else {
            start
        };
        let c = parse_rig(&format!("[parameters]\n\"{}\" = {value:?}\n", v.name));
        match c {
            Ok(c) => assert_eq!(v.parameter(&c), Some(value), "{}", v.name),
            // A 1 % change may break a constraint between parameters; the message says which.
            Err(e) => assert!(e.message.contains("must exceed"), "{}: {e}", v.name),
        }
    }
}

#[test]
fn rig_errors_name_the_key() {
    for (text, key, words) in [
        (
            "[parameters]\n\"x.wingspan\" = 1.0\n",
            "x.wingspan",
            "unknown parameter",
        ),
        (
            "[parameters]\n\"x.mass\" = \"heavy\"\n",
            "x.mass",
            "expected a number",
        ),
        (
            "[parameters]\n\"x.mass\" = -1.0\n",
            "x.mass",
            "outside its range",
        ),
        (
            "[parameters]\n\"x.position\" = 0.0\n",
            "x.position",
            "unknown parameter",
        ),
        ("[solver]\nstep = 1\n", "solver", "unknown section"),
        (
            "\"x.mass\" = 2.0\n",
            "x.mass",
            "outside the [parameters] table",
        ),
        ("x.mass = 2.0\n", "x", "outside the [parameters] table"),
    ] {
        let e = parse_rig(text).unwrap_err();
        assert_eq!(e.location, Location::Key(key.into()), "{text}: {e}");
        assert!(
            e.to_string().contains(words) && e.to_string().contains("rig.toml"),
            "{e}"
        );
    }
    let e = parse_rig("[parameters]\n\"supply_pressure\" = 9e4\n").unwrap_err();
    assert!(
        e.message.contains("supply_pressure") && e.message.contains("atmospheric_pressure"),
        "{e}"
    );
    let e = parse_rig("[parameters]\n\"x.mass\" = \n").unwrap_err();
    assert_eq!(e.location, Location::Line(2), "{e}");
}

fn parse_data(text: &str) -> Result<data::Record, vibratory_wrist::io::FileError> {
    data::parse(text.as_bytes(), Path::new("data.csv"))
}

#[test]
fn data_columns_are_mapped_by_name_and_interpolated() {
    let text = "time,x.ref,x.position,extra\n0,0,1e-6,7\n1,1e-3,2e-6,8\n";
    let e = parse_data(text).unwrap_err();
    assert_eq!(
        e.location,
        Location::Line(1),
        "an unknown column is an error: {e}"
    );
    let options = data::Options {
        ignore_unknown_columns: true,
    };
    let r = data::parse_with(text.as_bytes(), Path::new("data.csv"), options).unwrap();
    assert_eq!(r.times, vec![0.0, 1.0]);
    assert_eq!(r.column("x.position"), Some(&[1e-6, 2e-6][..]));
    assert_eq!(r.notices.len(), 1, "the ignored column is noticed");
    let signal = r.input_table();
    assert!((signal.at(0.25).axes[0].reference - 0.25e-3).abs() < 1e-15);
    assert_eq!(
        signal.at(0.5).axes[0].load,
        0.0,
        "missing load column means zero load"
    );
    assert_eq!(
        signal.at(7.0).axes[0].reference,
        1e-3,
        "held after the last row"
    );
}

#[test]
fn data_errors_name_the_line() {
    for (text, location, words) in [
        (
            "time,x.ref\n0,0\n0.1,abc\n",
            Location::Line(3),
            "not a finite number",
        ),
        (
            "time,x.ref\n0,0\n0.2,0\n0.1,0\n",
            Location::Line(4),
            "goes back",
        ),
        (
            "time,x.ref,x.load\n0,0,0\n0.1,0\n",
            Location::Line(3),
            "values where the header has",
        ),
        (
            "time,x.load\n0,0\n",
            Location::Line(1),
            "missing required column `x.ref`",
        ),
        (
            "x.ref,time\n0,0\n",
            Location::Line(1),
            "first column must be `time`",
        ),
        ("", Location::File, "empty file"),
        ("time,x.ref\n", Location::File, "no data rows"),
        (
            "time,x.ref\n0,nan\n",
            Location::Line(2),
            "not a finite number",
        ),
    ] {
        let e = parse_data(text).unwrap_err();
        assert_eq!(e.location, location, "{text:?}: {e}");
        assert!(
            e.to_string().contains(words) && e.to_string().contains("data.csv"),
            "{e}"
        );
    }
}

fn wrist(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wrist"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn simulate_follows_a_reference_step_from_an_input_file() {
    let dir = scratch("step");
    let input = dir.join("in.csv");
    std::fs::write(
        &input,
        "time,x.ref,y.ref\n0,0,0\n0.5,0,0\n0.5001,2e-3,-1e-3\n2,2e-3,-1e-3\n",
    )
    .unwrap();
    let output = dir.join("out.csv");
    let run = wrist(&[
        "simulate",
        "--input",
        input.to_str().unwrap(),
        "--duration",
        "2",
        "--output",
        output.to_str().unwrap(),
        "--plot",
        dir.join("out.png").to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let mut reader = csv::Reader::from_path(&output).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let expected: Vec<String> = std::iter::once("time".to_string())
        .chain(variables::of_causality(Causality::Input).map(|v| v.name.clone()))
        .chain(variables::of_causality(Causality::Output).map(|v| v.name.clone()))
        .collect();
    assert_eq!(header, expected, "time, the inputs and every FMU output");
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (t, x, y) = (column("time"), column("x.position"), column("y.position"));
    let rows: Vec<Vec<f64>> = reader
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    let mean = |c: usize, from: f64, to: f64| {
        let v: Vec<f64> = rows
            .iter()
            .filter(|r| r[t] >= from && r[t] < to)
            .map(|r| r[c])
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    assert!(mean(x, 0.0, 0.5).abs() < 0.3e-3 && mean(y, 0.0, 0.5).abs() < 0.3e-3);
    assert!(
        (mean(x, 1.5, 2.0) - 2e-3).abs() < 0.5e-3,
        "x follows its step: {}",
        mean(x, 1.5, 2.0)
    );
    assert!(
        (mean(y, 1.5, 2.0) + 1e-3).abs() < 0.5e-3,
        "y follows its step: {}",
        mean(y, 1.5, 2.0)
    );
    assert!(
        std::fs::metadata(dir.join("out.png")).unwrap().len() > 10_000,
        "a real PNG"
    );
}

#[test]
fn simulate_with_a_bad_file_fails_and_leaves_the_old_output_untouched() {
    let dir = scratch("bad");
    let output = dir.join("out.csv");
    std::fs::write(&output, "previous results\n").unwrap();
    let bad_input = dir.join("in.csv");
    std::fs::write(&bad_input, "time,x.ref\n0,0\n0.1,zero\n").unwrap();
    let bad_rig = dir.join("rig.toml");
    std::fs::write(&bad_rig, "[parameters]\n\"x.mas\" = 2.0\n").unwrap();
    for (args, words) in [
        (vec!["--input", bad_input.to_str().unwrap()], "line 3"),
        (vec!["--config", bad_rig.to_str().unwrap()], "\"x.mas\""),
    ] {
        let mut all = vec![
            "simulate",
            "--duration",
            "0.1",
            "--output",
            output.to_str().unwrap(),
        ];
        all.extend(args);
        let run = wrist(&all);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success() && stderr.contains(words), "{stderr}");
    }
    assert_eq!(
        std::fs::read_to_string(&output).unwrap(),
        "previous results\n"
    );
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 3, "no temporary files left: {leftovers:?}");
}

/// A 1 GiB file (sparse: no disk is used) is refused at once, naming the file and the line,
/// without being buffered whole; as rig settings it is refused by its size.
#[test]
fn a_one_gigabyte_file_is_refused_quickly_with_its_name() {
    use std::io::Write;
    let dir = scratch("huge");
    let huge = dir.join("huge.csv");
    let mut file = std::fs::File::create(&huge).unwrap();
    file.write_all(b"time,x.ref\n0,0\n").unwrap();
    file.set_len(1 << 30).unwrap();
    let started = std::time::Instant::now();
    let e = data::load(&huge).unwrap_err();
    assert_eq!(e.location, Location::Line(3), "{e}");
    assert!(
        e.to_string().contains("huge.csv") && e.to_string().contains("longer than"),
        "{e}"
    );
    let e = rig::load(&huge).unwrap_err();
    assert!(
        e.to_string().contains("huge.csv") && e.to_string().contains("bytes"),
        "{e}"
    );
    assert!(
        started.elapsed().as_secs() < 10,
        "refusing took {:?}",
        started.elapsed()
    );
    let output = dir.join("out.csv");
    let run = wrist(&[
        "simulate",
        "--input",
        huge.to_str().unwrap(),
        "--duration",
        "0.1",
        "--output",
        output.to_str().unwrap(),
    ]);
    assert!(!run.status.success() && !output.exists());
}

/// The event solver stops only where an input table's slope changes: constant stretches
/// and straight ramps through several samples are smooth.
#[test]
fn input_tables_report_only_their_kinks_as_time_events() {
    let r = parse_data("time,x.ref\n0,0\n1,0\n2,1e-3\n3,2e-3\n4,2e-3\n5,2e-3\n").unwrap();
    let table = r.input_table();
    let events: Vec<f64> = std::iter::successors(table.next_change_after(-1.0), |&t| {
        table.next_change_after(t)
    })
    .collect();
    assert_eq!(events, vec![1.0, 3.0]);
    let flat = parse_data("time,x.ref,x.load\n0,1e-3,2\n0.5,1e-3,2\n1,1e-3,2\n").unwrap();
    assert_eq!(flat.input_table().next_change_after(-1.0), None);
}
