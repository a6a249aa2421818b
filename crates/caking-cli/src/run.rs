//! `caking run` and `caking check`: scene files (being written).

use crate::CliError;

/// Arguments of `caking run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {}

/// Arguments of `caking check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {}

/// Runs `caking run`.
pub fn run_main(_args: RunArgs) -> Result<(), CliError> {
    Err(crate::usage!("caking run is not available yet"))
}

/// Runs `caking check`.
pub fn check_main(_args: CheckArgs) -> Result<(), CliError> {
    Err(crate::usage!("caking check is not available yet"))
}
