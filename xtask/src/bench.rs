//! `cargo xtask bench`: caking against the peer codes on the same scene (being written).

/// Runs `cargo xtask bench [--peers]`.
pub fn main(_args: &[String]) -> anyhow::Result<()> {
    anyhow::bail!("cargo xtask bench is not available yet")
}
