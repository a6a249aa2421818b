//! The observer that writes a run's files into its folder ([`Files`]): `series.csv`
//! (appended), VTK snapshots with their `.pvd` collections ([`super::snapshots`]),
//! `checkpoint.txt`, the tensile curve (`tensile.csv`, `tensile.svg`, `tensile.json`) and
//! `manifest.json`; and [`open`], which starts or resumes a run folder with its experiment.
//! It shows nothing: the command line wraps it with its progress bars.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use caking_atomic::write as write_atomic;
use caking_engine::{Dynamics, VtkSnapshot};

use super::snapshots::Collection;
use super::{FolderError, RunFolder, Status};
use crate::experiment::{Experiment, Observer, RunError, RunOutcome, RunState, Snapshot, TensileResult};
use crate::phases::Phase;
use crate::series::SeriesFile;
use crate::Scene;

/// Writes a run's files.
pub struct Files {
    folder: RunFolder,
    series: SeriesFile,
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

/// How [`open`] opens a run folder.
#[derive(Debug, Clone, Copy)]
pub struct Execute<'a> {
    /// Worker threads (overriding the scene's).
    pub threads: Option<usize>,
    /// The run folder.
    pub out: &'a Path,
    /// Resume from this checkpoint.
    pub restart: Option<&'a Path>,
    /// Replace another run's files in the folder.
    pub force: bool,
}

fn usage(e: impl std::fmt::Display) -> FolderError {
    FolderError::Usage(e.to_string())
}

fn failure(e: impl std::fmt::Display) -> FolderError {
    FolderError::Failure(e.to_string())
}

/// The error of a run as the command line classes it: a scene or checkpoint error is bad
/// input, anything else a failure.
pub fn run_error(e: RunError) -> FolderError {
    match e {
        RunError::Scene(e) => usage(e),
        RunError::Checkpoint(m) => usage(format!("checkpoint: {m}")),
        e => failure(e),
    }
}

/// Starts (or with `o.restart`, resumes from a checkpoint) the run of `scene` in the folder
/// `o.out`: the experiment, and the observer writing its files; `stop` is the flag that
/// makes the run checkpoint and stop. The scene's plot title is set for a tensile scene.
pub fn open<'s>(
    scene: &'s Scene,
    o: &Execute,
    stop: Arc<AtomicBool>,
) -> Result<(Experiment<'s>, Files), FolderError> {
    if o.threads == Some(0) {
        return Err(usage("--threads must be at least 1"));
    }
    let series_path = o.out.join("series.csv");
    let (experiment, folder, series) = match o.restart {
        None => {
            let experiment = Experiment::new(scene, o.threads).map_err(run_error)?;
            let folder = RunFolder::start(o.out, &scene.path, scene.text(), o.force)?;
            let walls = experiment.sim().walls().len();
            let series = SeriesFile::create(&series_path, walls).map_err(failure)?;
            (experiment, folder, series)
        }
        Some(r) => {
            let text = std::fs::read_to_string(r)
                .map_err(|e| usage(format!("--restart {}: cannot read: {e}", r.display())))?;
            let experiment = Experiment::resume(scene, o.threads, &text)
                .map_err(|e| usage(format!("--restart {}: {e}", r.display())))?;
            let (folder, has_series) = RunFolder::resume(o.out, &scene.path, scene.text(), o.force)?;
            let walls = experiment.sim().walls().len();
            let series = if has_series {
                SeriesFile::resume(&series_path, walls, experiment.state().series_rows)
                    .map_err(|e| usage(format!("--restart {}: {e}", r.display())))?
            } else {
                SeriesFile::create(&series_path, walls).map_err(failure)?
            };
            (experiment, folder, series)
        }
    };
    let mut files = Files::new(folder, series, stop);
    if let Some(v) = scene.phases.iter().find_map(|p| match p {
        Phase::Tensile { options, .. } => Some(options.velocity),
        _ => None,
    }) {
        files.title = format!(
            "Tensile test: {} particles, {} m/s",
            experiment.sim().particles().len(),
            v
        );
    }
    Ok((experiment, files))
}

impl Files {
    /// The observer writing into `folder`; `series` is the series file (new, or reopened
    /// for a resumed run).
    pub fn new(folder: RunFolder, series: SeriesFile, stop: Arc<AtomicBool>) -> Self {
        let collection = Collection::open(&folder.dir);
        let mut f = Files {
            folder,
            collection,
            series,
            peak: None,
            failure: None,
            stop,
            title: String::new(),
        };
        f.folder.add("series.csv");
        f
    }

    /// The run folder.
    pub fn dir(&self) -> &Path {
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
    pub fn close(&mut self, status: Status, step: u64) -> Result<(), FolderError> {
        self.series.flush().map_err(failure)?;
        self.flush_snapshots().map_err(failure)?;
        self.folder.write(status, step)
    }

    /// Closes the folder after `experiment.run` returned `result` at `step`: the manifest
    /// says complete, interrupted (a signal stopped the run after its checkpoint: the
    /// error is [`RunError::Stopped`], left to the caller to word) or failed.
    pub fn finish(
        &mut self,
        result: Result<RunOutcome, RunError>,
        step: u64,
    ) -> Result<Result<RunOutcome, RunError>, FolderError> {
        let status = match &result {
            Ok(_) => Status::Complete,
            Err(RunError::Stopped { .. }) => Status::Interrupted,
            // The manifest says the files are not a result; the error is the run's.
            Err(_) => Status::Failed,
        };
        self.close(status, step)?;
        Ok(result)
    }
}

impl Observer for Files {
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
        self.folder
            .write(Status::Running, step)
            .map_err(|e| e.to_string())
    }

    fn tensile(&mut self, result: &TensileResult) -> Result<(), String> {
        self.flush_snapshots()?;
        let csv = super::curve::csv_text(&result.curve)?;
        self.write("tensile.csv", csv.as_bytes())?;
        let svg = super::curve::svg_text(&result.curve, &self.title)?;
        self.write("tensile.svg", svg.as_bytes())?;
        let json = serde_json::to_string_pretty(&result.summary).map_err(|e| e.to_string())?;
        self.write("tensile.json", json.as_bytes())
    }

    fn stop_requested(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }
}
