//! `caking`: the command line of the caking DEM simulator (thin: parsing and printing only).

mod args;
mod bridge;
mod campaign;
mod pack;
mod phases;
mod run;
mod tensile;

use std::io::Write as _;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// DEM of powder caking by capillary liquid bridges.
#[derive(Debug, Parser)]
#[command(name = "caking", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Evaluate one liquid bridge, or sweep it over gaps, with any bridge law.
    Bridge(bridge::BridgeArgs),
    /// Generate a random sphere packing at a target porosity.
    Pack(pack::PackArgs),
    /// Run a scene file.
    Run(run::RunArgs),
    /// Check a scene file: print the resolved stage schedule and derived values.
    Check(run::CheckArgs),
    /// Tensile test of a capillary-bonded REV at a saturation (the seed's figure 7).
    Tensile(tensile::TensileArgs),
    /// Campaigns of many runs: check, run (locally or on Slurm), status, collect.
    Campaign(campaign::CampaignArgs),
}

/// How a subcommand failed: bad input (exit code 2) or a failure while working (exit 1).
#[derive(Debug)]
pub enum CliError {
    /// The user asked for something invalid; the message names the bad value.
    Usage(anyhow::Error),
    /// The work itself failed.
    Failure(anyhow::Error),
    /// SIGINT or SIGTERM stopped the run after a checkpoint (exit 130, as a shell reports
    /// an interrupted command).
    Interrupted(anyhow::Error),
}

impl From<anyhow::Error> for CliError {
    fn from(e: anyhow::Error) -> Self {
        CliError::Failure(e)
    }
}

/// Shorthand for a usage error (exit code 2) with a formatted message.
#[macro_export]
macro_rules! usage {
    ($($arg:tt)*) => { $crate::CliError::Usage(anyhow::anyhow!($($arg)*)) };
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Bridge(args) => bridge::main(args),
        Command::Pack(args) => pack::main(args),
        Command::Run(args) => run::run_main(args),
        Command::Check(args) => run::check_main(args),
        Command::Tensile(args) => tensile::main(args),
        Command::Campaign(args) => campaign::main(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // A closed standard error must not turn an error report into a panic.
        Err(CliError::Usage(e)) => {
            let _ = writeln!(std::io::stderr(), "error: {e:#}");
            ExitCode::from(2)
        }
        Err(CliError::Failure(e)) => {
            let _ = writeln!(std::io::stderr(), "error: {e:#}");
            ExitCode::from(1)
        }
        Err(CliError::Interrupted(e)) => {
            eprintln!("{e:#}");
            ExitCode::from(130)
        }
    }
}
