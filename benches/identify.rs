//! Cost of `wrist identify` on wrist records: one generator record (two axes, pressures
//! measured, a seal leak across the piston) at several lengths, identified once each.
//! Printed: wall time per record, seconds of wall time per second of record, and the ratio
//! to the shortest record's rate (about 1 when the cost grows linearly with length).
//!
//! A record costs tens of seconds, so this is a plain timing harness (one run per length),
//! not criterion's repeated sampling; compare the ratios of one run, not runs of different
//! days. `cargo bench --bench identify [-- 4 16 42]` (lengths in seconds, default 4 and 16).

use std::time::Instant;

use build_tools::rig_generator::{self, Case, TrueEffect};
use vibratory_wrist::identify::wrist::pipeline::{identify, Options};

fn main() {
    let lengths: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let lengths = if lengths.is_empty() {
        vec![4.0, 16.0]
    } else {
        lengths
    };
    let dir = tempfile::tempdir().expect("a scratch folder");
    println!("| record | samples | wall time | wall s per record s | rate / first |");
    println!("|---|---|---|---|---|");
    let mut first_rate = None;
    for length in lengths {
        let mut case = Case::new(Some(TrueEffect::OrificeInternalLeak), 2, true, 414);
        case.duration = length - 0.001;
        case.name = format!("bench-{length}s");
        let (csv, toml) = rig_generator::write_case(&case, dir.path()).expect("writes");
        let record = vibratory_wrist::io::data::load(&csv).expect("the generator's CSV loads");
        let rig = vibratory_wrist::io::rig::load(&toml).expect("the generator's TOML loads");
        let start = Instant::now();
        let found = identify(&record, &rig.params, &Options::default()).expect("identifies");
        let wall = start.elapsed().as_secs_f64();
        let named = found
            .accepted
            .map_or("none", |i| found.candidates[i].candidate.effect);
        let rate = wall / length;
        let first = *first_rate.get_or_insert(rate);
        println!(
            "| {length} s ({}) | {} | {wall:.1} s | {rate:.2} | {:.2} |",
            named,
            record.times.len(),
            rate / first
        );
    }
}
