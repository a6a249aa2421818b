//! `caking tensile`: the seed's REV tensile test at a saturation (being written).

use crate::CliError;

/// Arguments of `caking tensile`.
#[derive(Debug, clap::Args)]
pub struct TensileArgs {}

/// Runs `caking tensile`.
pub fn main(_args: TensileArgs) -> Result<(), CliError> {
    Err(crate::usage!("caking tensile is not available yet"))
}
