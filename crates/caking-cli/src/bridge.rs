//! `caking bridge`: evaluate one liquid bridge or a sweep over gaps (being written).

use crate::CliError;

/// Arguments of `caking bridge`.
#[derive(Debug, clap::Args)]
pub struct BridgeArgs {}

/// Runs `caking bridge`.
pub fn main(_args: BridgeArgs) -> Result<(), CliError> {
    Err(crate::usage!("caking bridge is not available yet"))
}
