//! The `wrist` command: one file per subcommand. The CLI parses arguments, reads files and
//! calls the library; it holds no physics.

pub mod identify;
pub mod simulate;

use clap::{Parser, Subcommand};

/// The pneumatic vibratory wrist of Development of a Pneumatic Vibratory Wrist for Robotic
/// Assembly: simulate it, reproduce the paper's studies, and more.
///
/// Units are SI everywhere (m, s, N, Pa absolute, kg). Parameters are named as the FMU's
/// variables (`x.mass`, `supply_pressure`, ...) and can be set in a rig-settings TOML.
#[derive(Debug, Parser)]
#[command(name = "wrist", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    Simulate(simulate::Args),
    Identify(identify::Args),
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Identify(args) => identify::run(args),
    }
}
