//! `caking pack`: random sphere packings at a target porosity (being written).

use crate::CliError;

/// Arguments of `caking pack`.
#[derive(Debug, clap::Args)]
pub struct PackArgs {}

/// Runs `caking pack`.
pub fn main(_args: PackArgs) -> Result<(), CliError> {
    Err(crate::usage!("caking pack is not available yet"))
}
