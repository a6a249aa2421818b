//! Value parsers shared by the subcommands: whole numbers with their bounds, so that a
//! negative, fractional or huge count is refused by clap with the flag and its rule
//! (exit code 2), and the writer of standard output that treats a closed pipe as the end.

use std::io::Write as _;

use crate::CliError;

/// Most gaps a `caking bridge` sweep evaluates: more rows than any plot needs, and a bound
/// on the work of the slowest law (the exact Young-Laplace solve).
pub const MAX_POINTS: usize = 10_000;

/// Parses a whole number in `min ..= max`, as Rust reads a `u64` (digits, an optional `+`;
/// no blank, fraction or exponent); the error states the rule and the value typed.
fn whole(text: &str, min: u64, max: u64) -> Result<u64, String> {
    let rule = || format!("must be a whole number from {min} to {max}, got {text:?}");
    let value: u64 = text.parse().map_err(|_| rule())?;
    if value < min || value > max {
        return Err(rule());
    }
    Ok(value)
}

/// A count of worker threads: 1 ..= the engine's `MAX_THREADS`.
pub fn threads(text: &str) -> Result<usize, String> {
    whole(text, 1, caking_engine::exec::MAX_THREADS as u64).map(|v| v as usize)
}

/// The number of gaps of a sweep: 2 ..= [`MAX_POINTS`].
pub fn points(text: &str) -> Result<usize, String> {
    whole(text, 2, MAX_POINTS as u64).map(|v| v as usize)
}

/// A number of spheres: 1 ..= the packing generator's `MAX_COUNT`.
pub fn spheres(text: &str) -> Result<usize, String> {
    whole(text, 1, caking_packing::MAX_COUNT as u64).map(|v| v as usize)
}

/// A number of packings of an error budget: 2 ..= 100.
pub fn packings(text: &str) -> Result<usize, String> {
    whole(text, 2, 100).map(|v| v as usize)
}

/// A number of gap-histogram bins: 1 ..= 100 000.
pub fn bins(text: &str) -> Result<usize, String> {
    whole(text, 1, 100_000).map(|v| v as usize)
}

/// A seed of a random stream: 0 ..= 2^63 - 1 (a scene file's TOML integer holds no more, and
/// `caking tensile` writes its seed into one).
pub fn seed(text: &str) -> Result<u64, String> {
    whole(text, 0, i64::MAX as u64)
}

/// A number as a user would type it: plain for ordinary magnitudes, with an exponent for
/// tiny and huge ones (`-1e-9`, not `-0.000000001`); both forms read back to the same value.
pub fn shown(value: f64) -> String {
    let magnitude = value.abs();
    if value != 0.0 && value.is_finite() && !(1e-4..1e6).contains(&magnitude) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// Writes `text` to standard output. A closed pipe (`caking check s.toml | head -1`) ends the
/// output quietly: the reader has what it wanted.
pub fn print(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(CliError::Failure(anyhow::anyhow!(
            "writing to standard output: {e}"
        ))),
        _ => Ok(()),
    }
}

/// The files `caking run` and `caking tensile` may write into their output folder: a run
/// folder's outputs, and the scene text `caking tensile` writes beside them.
fn folder_outputs() -> impl Iterator<Item = &'static str> {
    std::iter::once("scene.toml").chain(caking_scene::folder::OUTPUTS)
}

/// Checks, before any work, that the output folder given by `flag` is a folder or missing
/// and that none of its output names is taken by a directory, link or device (VTK series
/// `snapshot_*.vtu` and their bridge files are checked as they are written).
pub fn check_output_folder(flag: &str, dir: &std::path::Path) -> Result<(), CliError> {
    if let Ok(m) = std::fs::symlink_metadata(dir) {
        if !m.is_dir() && !std::fs::metadata(dir).is_ok_and(|m| m.is_dir()) {
            return Err(crate::usage!(
                "{flag} {}: not a folder (the outputs go into a folder)",
                dir.display()
            ));
        }
    }
    for name in folder_outputs() {
        caking_atomic::check_target(&dir.join(name)).map_err(|e| crate::usage!("{flag}: {e}"))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_name_the_rule_and_the_value_typed() {
        assert_eq!(threads("2"), Ok(2));
        for bad in [
            "-1",
            "0",
            "1.5",
            "1e3",
            "100000",
            "18446744073709551616",
            "",
            " 2",
            "2\n",
        ] {
            let e = threads(bad).unwrap_err();
            assert!(
                e.contains("from 1 to 1024") && e.contains(&format!("{bad:?}")),
                "{bad}: {e}"
            );
        }
        assert!(points("1").is_err() && points("10001").is_err() && points("10000").is_ok());
        assert!(seed("-1").is_err() && seed("9223372036854775808").is_err() && seed("0").is_ok());
    }
}
