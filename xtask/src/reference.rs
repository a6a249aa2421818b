//! `cargo xtask reference`: runs LIGGGHTS and YADE on the reference cases (being written).

/// Runs `cargo xtask reference [--case NAME] [--check]`.
pub fn main(_args: &[String]) -> anyhow::Result<()> {
    anyhow::bail!("cargo xtask reference is not available yet")
}
