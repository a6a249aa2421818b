//! The run folders of a campaign, `<out>/runs/<id>/` named by the hash of the resolved
//! scene ([`super::Run::id`]): what each one holds, read from its
//! `manifest.json` (never from a scheduler), and what to do with it: skip a complete run,
//! report a failed one, resume an incomplete one from its checkpoint, start the rest.

use std::path::{Path, PathBuf};

use super::Run;
use crate::folder::{FolderError, Manifest, Status, MANIFEST};

/// A run folder's scene file.
pub const SCENE: &str = "scene.toml";
/// A run folder's log (the run's standard output and error, from the local executor).
pub const LOG: &str = "log.txt";

/// Where a run stands, from its folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum State {
    /// No manifest: never started (or killed before its first manifest).
    New,
    /// The manifest says complete: the files are a result.
    Complete,
    /// The manifest says failed.
    Failed,
    /// Started and not ended (killed, or running now), or interrupted by a signal;
    /// `checkpoint` says whether it can resume.
    Incomplete {
        /// `checkpoint.txt` is in the folder.
        checkpoint: bool,
    },
    /// The folder holds a run of another scene (its manifest's hash differs): not touched.
    Foreign(String),
}

impl State {
    /// The word `caking campaign status` prints.
    pub fn word(&self) -> &'static str {
        match self {
            State::New => "new",
            State::Complete => "complete",
            State::Failed => "failed",
            State::Incomplete { checkpoint: true } => "incomplete (checkpoint)",
            State::Incomplete { checkpoint: false } => "incomplete",
            State::Foreign(_) => "foreign",
        }
    }
}

/// What to do with a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Complete: nothing.
    Skip,
    /// Failed (without `--retry-failed`), or another scene's folder: reported, not run.
    Report,
    /// Run from the start (`--force`: leftovers of an earlier try are removed).
    Start,
    /// Resume from `checkpoint.txt`.
    Resume,
}

/// The folder of `run` under the campaign's output folder.
pub fn run_dir(out: &Path, run: &Run) -> PathBuf {
    out.join("runs").join(run.id())
}

/// Reads a run folder's state; `hash` is the run's scene hash.
pub fn state(dir: &Path, hash: &str) -> State {
    let Ok(text) = std::fs::read_to_string(dir.join(MANIFEST)) else {
        return State::New;
    };
    let Ok(m) = serde_json::from_str::<Manifest>(&text) else {
        return State::Incomplete { checkpoint: false };
    };
    if m.scene_sha256 != hash {
        return State::Foreign(m.scene_sha256);
    }
    match m.status {
        Status::Complete => State::Complete,
        Status::Failed => State::Failed,
        Status::Running | Status::Interrupted => State::Incomplete {
            checkpoint: dir.join("checkpoint.txt").is_file(),
        },
    }
}

/// What to do with a run in `state`.
pub fn action(state: &State, retry_failed: bool) -> Action {
    match state {
        State::Complete => Action::Skip,
        State::Failed if !retry_failed => Action::Report,
        State::Foreign(_) => Action::Report,
        State::Incomplete { checkpoint: true } => Action::Resume,
        State::New | State::Failed | State::Incomplete { checkpoint: false } => Action::Start,
    }
}

/// Makes the run folder and writes its `scene.toml` (the run's resolved text, whose
/// SHA-256 is the run's hash); a folder whose scene file differs is refused.
pub fn prepare(dir: &Path, run: &Run) -> Result<(), FolderError> {
    let path = dir.join(SCENE);
    match std::fs::read_to_string(&path) {
        Ok(text) if text == run.text => return Ok(()),
        Ok(_) => {
            return Err(FolderError::Failure(format!(
                "{}: holds another scene than run {} ({}): remove the folder to rerun it",
                path.display(),
                run.number,
                run.describe()
            )))
        }
        Err(_) => {}
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| FolderError::Failure(format!("cannot create {}: {e}", dir.display())))?;
    caking_atomic::write(&path, run.text.as_bytes()).map_err(|e| FolderError::Failure(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn manifest(dir: &Path, hash: &str, status: &str) {
        std::fs::write(
            dir.join(MANIFEST),
            format!(
                "{{\"program\":\"caking\",\"scene\":\"s\",\"scene_sha256\":\"{hash}\",\"status\":\"{status}\",\
                 \"step\":1,\"restarts\":0,\"files\":[]}}"
            ),
        )
        .unwrap();
    }

    /// Complete runs are skipped, failed ones reported (or retried), incomplete ones resumed
    /// where a checkpoint exists and started again where none does; another scene's folder
    /// is left alone.
    #[test]
    fn the_manifest_decides_what_a_rerun_does() {
        let dir = std::env::temp_dir().join(format!("caking-campaign-state-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let h = "ab".repeat(32);
        assert_eq!(state(&dir, &h), State::New);
        let cases = [
            ("complete", false, State::Complete, Action::Skip),
            ("failed", false, State::Failed, Action::Report),
            (
                "running",
                false,
                State::Incomplete { checkpoint: false },
                Action::Start,
            ),
            (
                "interrupted",
                false,
                State::Incomplete { checkpoint: false },
                Action::Start,
            ),
            (
                "running",
                true,
                State::Incomplete { checkpoint: true },
                Action::Resume,
            ),
            (
                "interrupted",
                true,
                State::Incomplete { checkpoint: true },
                Action::Resume,
            ),
        ];
        for (status, checkpoint, want, act) in cases {
            manifest(&dir, &h, status);
            let _ = std::fs::remove_file(dir.join("checkpoint.txt"));
            if checkpoint {
                std::fs::write(dir.join("checkpoint.txt"), "x").unwrap();
            }
            let s = state(&dir, &h);
            assert_eq!(s, want, "{status}");
            assert_eq!(action(&s, false), act, "{status}");
        }
        assert_eq!(action(&State::Failed, true), Action::Start);
        manifest(&dir, &"cd".repeat(32), "complete");
        assert_eq!(state(&dir, &h), State::Foreign("cd".repeat(32)));
        assert_eq!(action(&state(&dir, &h), true), Action::Report);
        std::fs::write(dir.join(MANIFEST), "{ not json").unwrap();
        // A manifest that does not read is not trusted, checkpoint or not: start again.
        assert_eq!(state(&dir, &h), State::Incomplete { checkpoint: false });
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
