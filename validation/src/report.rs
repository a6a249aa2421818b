//! The validation report: named pass/fail checks and Markdown sections, written to
//! `target/validation/REPORT.md`.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};

/// One reference check: what was compared, whether it passed, and the numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// What is checked, with its reference and tolerance.
    pub name: String,
    /// Whether the check passed.
    pub passed: bool,
    /// The measured numbers.
    pub detail: String,
}

impl Check {
    /// A check result.
    pub fn new(name: impl Into<String>, passed: bool, detail: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            passed,
            detail: detail.into(),
        }
    }
}

/// The report under construction.
#[derive(Debug, Default)]
pub struct Report {
    body: String,
    checks: Vec<Check>,
}

impl Report {
    /// Adds a section with a heading and Markdown body.
    pub fn section(&mut self, heading: &str, body: &str) {
        let _ = write!(self.body, "\n## {heading}\n\n{body}\n");
    }

    /// Adds checks, printing each as it comes so long runs show progress.
    pub fn checks(&mut self, checks: impl IntoIterator<Item = Check>) {
        for c in checks {
            eprintln!(
                "  [{}] {} -- {}",
                if c.passed { "pass" } else { "FAIL" },
                c.name,
                c.detail
            );
            self.checks.push(c);
        }
    }

    /// Number of failed checks.
    pub fn failures(&self) -> usize {
        self.checks.iter().filter(|c| !c.passed).count()
    }

    /// Writes the report (summary of checks first) to `path`, atomically.
    pub fn write(&self, path: &Path, preamble: &str) -> Result<()> {
        let mut out = String::new();
        let _ = writeln!(out, "# caking validation report\n\n{preamble}\n");
        let _ = writeln!(
            out,
            "**{} checks, {} passed, {} failed.**\n\n| check | result | measured |\n|---|---|---|",
            self.checks.len(),
            self.checks.len() - self.failures(),
            self.failures()
        );
        for c in &self.checks {
            let _ = writeln!(
                out,
                "| {} | {} | {} |",
                c.name.replace('|', "\\|"),
                if c.passed { "pass" } else { "**FAIL**" },
                c.detail.replace('|', "\\|")
            );
        }
        out.push_str(&self.body);
        write_atomically(path, out.as_bytes())
    }
}

/// Writes `bytes` to `path` with the one atomic writer (`caking_atomic::write`), creating
/// its folder first.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    caking_atomic::write(path, bytes)?;
    Ok(())
}
