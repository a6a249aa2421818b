//! The CLI's observer of a scene run ([`caking_scene::experiment::Observer`]): progress
//! bars and phase reports on stderr around the library's writer of the run folder's files
//! ([`caking_scene::folder::Files`]), and the SIGINT/SIGTERM flag that stops a run after a
//! checkpoint.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use anyhow::anyhow;
use caking_engine::Dynamics;
use caking_scene::experiment::{Observer, RunState, Snapshot, TensileResult};
use caking_scene::folder::Files;
use caking_scene::phases::Phase;

use crate::CliError;

/// Shows a run's progress and has `files` write its files.
pub struct Shown<'f> {
    files: &'f mut Files,
    quiet: bool,
    bar: indicatif::ProgressBar,
}

fn bar(quiet: bool, template: &str) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::new(1000);
    b.set_style(
        indicatif::ProgressStyle::with_template(template)
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    b
}

impl<'f> Shown<'f> {
    /// The observer showing progress (none if `quiet`) around `files`.
    pub fn new(files: &'f mut Files, quiet: bool) -> Self {
        Shown {
            files,
            quiet,
            bar: bar(quiet, "{bar:40} {percent:>3}% {elapsed} eta {eta} {msg}"),
        }
    }
}

impl Drop for Shown<'_> {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}

impl Observer for Shown<'_> {
    fn phase_start(&mut self, index: usize, count: usize, phase: &Phase) {
        self.bar.finish_and_clear();
        if !self.quiet {
            eprintln!("phase {}/{count}: {phase}", index + 1);
        }
        let template = match phase {
            Phase::Equilibrate { .. } => {
                "{spinner} equilibrate [{bar:40}] {percent:>3}% of the time limit {elapsed} {msg}"
            }
            Phase::Tensile { .. } => "{spinner} tensile [{bar:40}] {percent:>3}% {elapsed} eta {eta} {msg}",
            _ => "{bar:40} {percent:>3}% {elapsed} eta {eta} {msg}",
        };
        self.bar = bar(self.quiet, template);
    }

    fn phase_end(&mut self, _index: usize, _phase: &Phase, seconds: f64) {
        self.bar.finish_and_clear();
        self.report(&format!("  ({seconds:.2} s)"));
    }

    fn report(&mut self, line: &str) {
        if !self.quiet {
            self.bar.suspend(|| eprintln!("{line}"));
        }
    }

    fn warning(&mut self, line: &str) {
        self.bar.suspend(|| eprintln!("warning: {line}"));
    }

    fn progress(&mut self, fraction: f64, status: &str) {
        self.bar.set_position((fraction.clamp(0.0, 1.0) * 1000.0) as u64);
        self.bar.set_message(status.to_string());
    }

    fn series(&mut self, sim: &dyn Dynamics, phase: &str) -> Result<(), String> {
        self.files.series(sim, phase)
    }

    fn snapshot(&mut self, which: Snapshot, sim: &dyn Dynamics) -> Result<(), String> {
        self.files.snapshot(which, sim)
    }

    fn checkpoint(&mut self, text: &str, state: &RunState) -> Result<(), String> {
        self.files.checkpoint(text, state)
    }

    fn tensile(&mut self, result: &TensileResult) -> Result<(), String> {
        self.files.tensile(result)
    }

    fn stop_requested(&self) -> bool {
        self.files.stop_requested()
    }
}

/// A flag raised by SIGINT or SIGTERM (the run then writes a checkpoint and stops).
pub fn stop_flag() -> Result<Arc<AtomicBool>, CliError> {
    let flag = Arc::new(AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register(sig, Arc::clone(&flag))
            .map_err(|e| anyhow!("cannot handle signal {sig}: {e}"))?;
    }
    Ok(flag)
}

/// Whether the flag is raised.
pub fn raised(flag: &AtomicBool) -> bool {
    flag.load(Ordering::SeqCst)
}
