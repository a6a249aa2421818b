//! Validation of caking against the seed, exact solutions and peer codes (being written).

/// Runs `cargo xtask validate` (being written).
pub fn run_validate(_args: &[String]) -> anyhow::Result<()> {
    Ok(())
}
