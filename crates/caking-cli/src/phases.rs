//! The CLI's observer of a scene run ([`caking_scene::experiment::Observer`]): progress
//! bars and phase reports on stderr, and the run folder's files: `series.csv` (appended),
//! VTK snapshots with their `.pvd` collections ([`crate::snapshots`]), `checkpoint.txt`, the tensile curve (`tensile.csv`, `tensile.svg`,
//! `tensile.json`) and `manifest.json`.

use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use caking_atomic::write as write_atomic;
use caking_engine::{Dynamics, VtkSnapshot};
use caking_scene::experiment::{Observer, RunState, Snapshot, TensileResult};
use caking_scene::phases::Phase;
use caking_scene::series::SeriesFile;

use crate::folder::{RunFolder, Status};
use crate::snapshots::Collection;

/// Writes a run's files and shows its progress.
pub struct Files {
    folder: RunFolder,
    quiet: bool,
    series: SeriesFile,
    bar: indicatif::ProgressBar,
    /// The snapshots written and their collections.
    collection: Collection,
    /// The latest peak snapshot, not yet written.
    peak: Option<VtkSnapshot>,
    /// The failure snapshot after that peak: `Some(None)` once a new peak voided it.
    failure: Option<Option<VtkSnapshot>>,
    stop: Arc<AtomicBool>,
    /// Title of the tensile plot.
    pub title: String,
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

impl Files {
    /// The observer writing into `folder`; `series` is the series file (new, or reopened
    /// for a resumed run).
    pub fn new(folder: RunFolder, series: SeriesFile, quiet: bool, stop: Arc<AtomicBool>) -> Self {
        let collection = Collection::open(&folder.dir);
        let mut f = Files {
            folder,
            collection,
            quiet,
            series,
            bar: bar(quiet, "{bar:40} {percent:>3}% {elapsed} eta {eta} {msg}"),
            peak: None,
            failure: None,
            stop,
            title: String::new(),
        };
        f.folder.add("series.csv");
        f
    }

    fn dir(&self) -> &Path {
        &self.folder.dir
    }

    fn write(&mut self, name: &str, bytes: &[u8]) -> Result<(), String> {
        write_atomic(&self.dir().join(name), bytes).map_err(|e| e.to_string())?;
        self.folder.add(name);
        Ok(())
    }

    /// Writes the snapshot `name` (its two files) and the collections.
    fn write_snapshot(&mut self, name: &str, snapshot: &VtkSnapshot) -> Result<(), String> {
        let dir = self.folder.dir.clone();
        for n in self.collection.write(&dir, name, snapshot)? {
            self.folder.add(&n);
        }
        Ok(())
    }

    /// Writes the peak and failure snapshots held in memory (a voided failure snapshot is
    /// removed, so that none of an earlier state survives).
    fn flush_snapshots(&mut self) -> Result<(), String> {
        if let Some(v) = self.peak.take() {
            self.write_snapshot("peak.vtu", &v)?;
        }
        match self.failure.take() {
            Some(Some(v)) => self.write_snapshot("failure.vtu", &v)?,
            Some(None) => {
                let dir = self.folder.dir.clone();
                for n in self.collection.remove(&dir, "failure.vtu")? {
                    self.folder.remove(&n);
                }
            }
            None => {}
        }
        Ok(())
    }

    /// Flushes the series and writes the manifest with `status` at `step`.
    pub fn close(&mut self, status: Status, step: u64) -> Result<(), crate::CliError> {
        self.bar.finish_and_clear();
        let failure = |e: String| crate::CliError::Failure(anyhow::anyhow!(e));
        self.series.flush().map_err(|e| failure(e.to_string()))?;
        self.flush_snapshots().map_err(failure)?;
        self.folder.write(status, step)
    }
}

impl Observer for Files {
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
        self.series.push(&sim.observe(), phase).map_err(|e| e.to_string())
    }

    fn snapshot(&mut self, which: Snapshot, sim: &dyn Dynamics) -> Result<(), String> {
        match which {
            Snapshot::Step(step) => self.write_snapshot(&format!("snapshot_{step:09}.vtu"), &sim.vtk()),
            Snapshot::Start => self.write_snapshot("start.vtu", &sim.vtk()),
            Snapshot::End => self.write_snapshot("end.vtu", &sim.vtk()),
            Snapshot::Peak => {
                self.peak = Some(sim.vtk());
                if self.failure.is_some() || self.dir().join("failure.vtu").exists() {
                    self.failure = Some(None);
                }
                Ok(())
            }
            Snapshot::Failure => {
                self.failure = Some(Some(sim.vtk()));
                Ok(())
            }
        }
    }

    fn checkpoint(&mut self, text: &str, _state: &RunState) -> Result<(), String> {
        // The series first: the checkpoint's row count must be in the file.
        self.series.flush().map_err(|e| e.to_string())?;
        self.flush_snapshots()?;
        self.write("checkpoint.txt", text.as_bytes())?;
        let step = text
            .lines()
            .nth(1)
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|s| s.parse().ok())
            .unwrap_or(0);
        self.folder.write(Status::Running, step).map_err(|e| match e {
            crate::CliError::Usage(e) | crate::CliError::Failure(e) | crate::CliError::Interrupted(e) => {
                e.to_string()
            }
        })
    }

    fn tensile(&mut self, result: &TensileResult) -> Result<(), String> {
        self.flush_snapshots()?;
        let csv = crate::curve::csv_text(&result.curve).map_err(|e| e.to_string())?;
        self.write("tensile.csv", csv.as_bytes())?;
        let svg = crate::curve::svg_text(&result.curve, &self.title).map_err(|e| e.to_string())?;
        self.write("tensile.svg", svg.as_bytes())?;
        let json = serde_json::to_string_pretty(&result.summary).map_err(|e| e.to_string())?;
        self.write("tensile.json", json.as_bytes())
    }

    fn stop_requested(&self) -> bool {
        crate::folder::raised(&self.stop)
    }
}
