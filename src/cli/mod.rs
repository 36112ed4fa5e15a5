//! The `wrist` command: one file per subcommand. The CLI parses arguments, reads files and
//! calls the library; it holds no physics.

pub mod bench;
pub mod design;
pub mod error;
pub mod identify;
pub mod parameters;
pub mod phase;
pub mod search;
pub mod simulate;
pub mod sweep;

use clap::{Parser, Subcommand};
pub use error::{fail, CliError};

/// The pneumatic vibratory wrist for robotic assembly: simulate it and reproduce the paper.
///
/// Units are SI everywhere (m, s, N, Pa absolute, kg). Parameters are named as the FMU's
/// variables (`x.mass`, `x.orifice_area`, `supply_pressure`, ...); any of them can be set in a
/// rig-settings TOML (`[parameters]` table) given with --config. Without one, every value is
/// the paper's (Table 1, Fig. 4, Fig. 7).
///
/// Start with:
///   wrist simulate --duration 2 --output run.csv --plot run.png
///   wrist sweep --output-dir out      (Fig. 6)
///   wrist phase --output-dir out      (Fig. 7)
///   wrist search --clearance 20e-6 --error-radius 0.5e-3   (time to find a hole)
///   wrist parameters                  (every parameter, input and output)
///   wrist identify --friction-rig FILE... --bore 0.025 --report report.json   (friction from rig data)
///   wrist bench --output-dir out      (work-precision study of the solvers)
#[derive(Debug, Parser)]
#[command(name = "wrist", version, verbatim_doc_comment)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    Simulate(simulate::Args),
    Identify(identify::Args),
    Sweep(sweep::Args),
    Phase(phase::Args),
    Parameters(parameters::Args),
    Search(search::Args),
    Design(design::Args),
    Bench(bench::Args),
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Identify(args) => identify::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Phase(args) => phase::run(args),
        Command::Parameters(args) => parameters::run(args),
        Command::Search(args) => search::run(args),
        Command::Design(args) => design::run(args),
        Command::Bench(args) => bench::run(args),
    }
}
