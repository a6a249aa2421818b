//! The run folder of `caking run`: its manifest (`manifest.json`: the scene's hash, the
//! program version, the status running/complete/failed/interrupted and the files), the
//! refusal to write a new run over another run's files unless `--force`, and the observer
//! that writes a run's files ([`Files`], [`open`]). The `caking` binary and the Python
//! package both write run folders through this module, so their files are the same.

pub mod curve;
mod files;
pub mod snapshots;

pub use files::{open, run_error, Execute, Files};

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use caking_atomic::write as write_atomic;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// Why a run folder cannot be used or written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FolderError {
    /// Bad input: the folder holds another run's files, a checkpoint does not fit (the
    /// command line's exit code 2).
    #[error("{0}")]
    Usage(String),
    /// A failure while working: a file cannot be written (exit code 1).
    #[error("{0}")]
    Failure(String),
}

/// The warning of a time step above [`caking_engine::sim::DT_WARNING_FRACTION`] of the
/// critical one (`caking check` and `caking run` print it), or `None`.
pub fn dt_warning(sim: &dyn caking_engine::Dynamics) -> Option<String> {
    let c = sim.time_step_check();
    c.warning.then(|| {
        format!(
            "dt = {:.3e} s is {:.2} of the critical time step {:.3e} s (more than {}): contacts are resolved \
             with few steps",
            c.dt,
            c.dt / c.critical,
            c.critical,
            caking_engine::sim::DT_WARNING_FRACTION
        )
    })
}

fn failure(e: impl std::fmt::Display) -> FolderError {
    FolderError::Failure(e.to_string())
}

/// The manifest's file name.
pub const MANIFEST: &str = "manifest.json";

/// Files a run writes whatever its scene (snapshots `snapshot_*.vtu` besides).
pub const OUTPUTS: [&str; 17] = [
    "budget.json",
    "series.csv",
    "checkpoint.txt",
    "tensile.csv",
    "tensile.svg",
    "tensile.json",
    "start.vtu",
    "peak.vtu",
    "failure.vtu",
    "end.vtu",
    "start_bridges.vtu",
    "peak_bridges.vtu",
    "failure_bridges.vtu",
    "end_bridges.vtu",
    snapshots::PARTICLES_PVD,
    snapshots::BRIDGES_PVD,
    MANIFEST,
];

/// How far a run got.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Started and not ended: still running, or killed (a checkpoint may resume it).
    Running,
    /// Every phase ran; the files are a result.
    Complete,
    /// Stopped by an error; the files are not a result.
    Failed,
    /// Stopped by SIGINT or SIGTERM after writing a checkpoint.
    Interrupted,
}

/// `manifest.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// `caking <version>`.
    pub program: String,
    /// The scene file, as given.
    pub scene: String,
    /// SHA-256 of the scene file's text (hex).
    pub scene_sha256: String,
    /// How far the run got.
    pub status: Status,
    /// Step of the simulation when the manifest was last written.
    pub step: u64,
    /// How many times the run was resumed from a checkpoint.
    pub restarts: u32,
    /// The files of this run in the folder, sorted.
    pub files: BTreeSet<String>,
}

/// SHA-256 of `text`, hex.
pub fn sha256_hex(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The run folder of one run.
#[derive(Debug)]
pub struct RunFolder {
    /// The folder.
    pub dir: PathBuf,
    /// Its manifest as last written.
    pub manifest: Manifest,
}

fn is_output(name: &str) -> bool {
    OUTPUTS.contains(&name) || snapshots::is_snapshot_file(name)
}

/// Output files of a run already in `dir`.
fn outputs_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|r| {
            r.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| is_output(n))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

fn read_manifest(dir: &Path) -> Option<Manifest> {
    let text = std::fs::read_to_string(dir.join(MANIFEST)).ok()?;
    serde_json::from_str(&text).ok()
}

/// Refuses a folder holding another run's files, unless `force`.
pub fn refuse_taken(dir: &Path, force: bool) -> Result<(), FolderError> {
    let old = outputs_in(dir);
    if old.is_empty() || force {
        return Ok(());
    }
    Err(FolderError::Usage(format!(
        "--out {}: holds the files of another run ({}): give --force to replace them, or another --out",
        dir.display(),
        old.join(", ")
    )))
}

impl RunFolder {
    /// Opens `dir` for a new run of the scene `scene` (whose text is `text`): refused where
    /// the folder holds another run's files, unless `force`, which removes them first.
    pub fn start(dir: &Path, scene: &Path, text: &str, force: bool) -> Result<Self, FolderError> {
        std::fs::create_dir_all(dir).map_err(|e| failure(format!("cannot create {}: {e}", dir.display())))?;
        refuse_taken(dir, force)?;
        let old = outputs_in(dir);
        {
            for name in &old {
                std::fs::remove_file(dir.join(name))
                    .map_err(|e| failure(format!("--force: cannot remove {name}: {e}")))?;
            }
        }
        let mut f = RunFolder {
            dir: dir.to_path_buf(),
            manifest: Manifest {
                program: format!("caking {}", env!("CARGO_PKG_VERSION")),
                scene: scene.display().to_string(),
                scene_sha256: sha256_hex(text),
                status: Status::Running,
                step: 0,
                restarts: 0,
                files: BTreeSet::new(),
            },
        };
        f.write(Status::Running, 0)?;
        Ok(f)
    }

    /// Opens `dir` to resume a run of `scene` from a checkpoint: the folder's manifest, if
    /// any, must be of the same scene text (else refused unless `force`); a folder with
    /// no manifest starts a new one. Returns whether the folder holds the run's series to
    /// append to.
    pub fn resume(dir: &Path, scene: &Path, text: &str, force: bool) -> Result<(Self, bool), FolderError> {
        std::fs::create_dir_all(dir).map_err(|e| failure(format!("cannot create {}: {e}", dir.display())))?;
        let hash = sha256_hex(text);
        match read_manifest(dir) {
            Some(m) if m.scene_sha256 == hash => {
                let series = dir.join("series.csv").exists();
                let mut f = RunFolder {
                    dir: dir.to_path_buf(),
                    manifest: Manifest {
                        restarts: m.restarts + 1,
                        ..m
                    },
                };
                let step = f.manifest.step;
                f.write(Status::Running, step)?;
                Ok((f, series))
            }
            Some(m) if !force => Err(FolderError::Usage(format!(
                "--out {}: holds a run of another scene ({}, sha256 {}), not of {}: give --force to replace it",
                dir.display(),
                m.scene,
                &m.scene_sha256[..12.min(m.scene_sha256.len())],
                scene.display()
            ))),
            None if !force && !outputs_in(dir).is_empty() => Err(FolderError::Usage(format!(
                "--out {}: holds files of a run without a manifest ({}): give --force to replace them",
                dir.display(),
                outputs_in(dir).join(", ")
            ))),
            _ => Ok((RunFolder::start(dir, scene, text, true)?, false)),
        }
    }

    /// Records `name` as a file of this run (written in the folder).
    pub fn add(&mut self, name: &str) {
        self.manifest.files.insert(name.to_string());
    }

    /// Forgets `name` (removed from the folder).
    pub fn remove(&mut self, name: &str) {
        self.manifest.files.remove(name);
    }

    /// Writes the manifest with `status` at `step`.
    pub fn write(&mut self, status: Status, step: u64) -> Result<(), FolderError> {
        self.manifest.status = status;
        self.manifest.step = step;
        self.manifest.files.insert(MANIFEST.to_string());
        let json =
            serde_json::to_string_pretty(&self.manifest).map_err(|e| failure(format!("manifest: {e}")))?;
        write_atomic(&self.dir.join(MANIFEST), json.as_bytes()).map_err(failure)
    }
}
