//! `caking.Campaign` and the pieces a campaign executor in Python needs, all from the
//! library the `caking` binary uses: the campaign file expanded to its runs
//! (`caking_scene::campaign`), the plan of a run (each run folder's state read from its
//! manifest, the folders of the runs to do prepared), one run executed into its folder by
//! the library's run-folder writer (`caking_scene::folder`, the files `caking run` writes),
//! the gathering of `results.csv`, `points.csv` and `strength.svg`, and the folder's lock.
//! The Python side (`caking/campaign.py`) only hands the runs to an executor.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use caking_scene::campaign::folders::{action, prepare, run_dir, state, Action, State, LOG, SCENE};
use caking_scene::campaign::lock::CampaignLock;
use caking_scene::campaign::{gather, Campaign as Inner, Run};
use caking_scene::experiment::{Observer, RunError};
use caking_scene::folder::{Files, FolderError};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::values::serialised;

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn folder_error(e: FolderError) -> PyErr {
    match e {
        FolderError::Usage(m) => PyValueError::new_err(m),
        FolderError::Failure(m) => PyRuntimeError::new_err(m),
    }
}

/// A campaign file and the runs it expands to.
#[pyclass(name = "Campaign", module = "caking._caking", frozen)]
pub struct Campaign {
    inner: Inner,
    runs: Vec<Run>,
}

fn run_dict<'py>(py: Python<'py>, run: &Run) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("number", run.number)?;
    d.set_item("id", run.id())?;
    d.set_item("hash", &run.hash)?;
    let values = PyDict::new(py);
    for (k, v) in &run.point {
        values.set_item(k, serialised(py, v)?)?;
    }
    d.set_item("values", values)?;
    d.set_item("describe", run.describe())?;
    d.set_item("scene", &run.text)?;
    Ok(d)
}

#[pymethods]
impl Campaign {
    /// Reads and expands the campaign file `path` (errors name the key as typed).
    #[new]
    fn new(path: PathBuf) -> PyResult<Self> {
        let inner = Inner::load(&path).map_err(value_error)?;
        let runs = inner.expand().map_err(value_error)?;
        Ok(Campaign { inner, runs })
    }

    /// The campaign file.
    #[getter]
    fn path(&self) -> PathBuf {
        self.inner.path.clone()
    }

    /// The runs in order: dicts of number, id, hash, values (sweep key -> value),
    /// describe and scene (the resolved TOML text, whose SHA-256 is the hash).
    fn runs<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.runs.iter().map(|r| run_dict(py, r)).collect()
    }

    /// Checks every run's scene as `caking check` checks a scene (the GIL released).
    fn check(&self, py: Python<'_>) -> PyResult<()> {
        py.detach(|| {
            self.runs
                .iter()
                .try_for_each(|r| self.inner.check_run(r).map(drop))
        })
        .map_err(value_error)
    }

    /// The plan of `caking campaign run` in the folder `out` (made, then taken as an
    /// absolute path): each run's state from its manifest; the folders of the runs to do
    /// prepared (their `scene.toml` written). Returns a dict: `out`, `tasks` (dicts of
    /// number, id, describe, dir and action, "start" or "resume"), `skipped` (complete
    /// runs) and `reported` (dicts of number, describe, dir and state: failed runs unless
    /// `retry_failed`, and folders holding another scene's run).
    #[pyo3(signature = (out, retry_failed = false))]
    fn plan<'py>(&self, py: Python<'py>, out: PathBuf, retry_failed: bool) -> PyResult<Bound<'py, PyDict>> {
        std::fs::create_dir_all(&out)
            .map_err(|e| PyRuntimeError::new_err(format!("cannot create {}: {e}", out.display())))?;
        let out = std::fs::canonicalize(&out)
            .map_err(|e| PyRuntimeError::new_err(format!("{}: {e}", out.display())))?;
        let (mut tasks, mut reported, mut skipped) = (Vec::new(), Vec::new(), 0usize);
        for run in &self.runs {
            let dir = run_dir(&out, run);
            let st = state(&dir, &run.hash);
            let d = PyDict::new(py);
            d.set_item("number", run.number)?;
            d.set_item("id", run.id())?;
            d.set_item("describe", run.describe())?;
            d.set_item("dir", &dir)?;
            match action(&st, retry_failed) {
                Action::Skip => skipped += 1,
                Action::Report => {
                    let why = match &st {
                        State::Foreign(h) => format!(
                            "its folder holds a run of another scene (sha256 {})",
                            &h[..12.min(h.len())]
                        ),
                        _ => "failed before: give retry_failed=True to run it again".to_string(),
                    };
                    d.set_item("state", st.word())?;
                    d.set_item("why", why)?;
                    reported.push(d);
                }
                act => {
                    prepare(&dir, run).map_err(folder_error)?;
                    d.set_item("action", if act == Action::Resume { "resume" } else { "start" })?;
                    tasks.push(d);
                }
            }
        }
        let p = PyDict::new(py);
        p.set_item("out", out)?;
        p.set_item("tasks", tasks)?;
        p.set_item("skipped", skipped)?;
        p.set_item("reported", reported)?;
        Ok(p)
    }

    /// The state of every run in the folder `out`, from the manifests: a list of dicts of
    /// number, id, describe and state (the word `caking campaign status` prints).
    fn status<'py>(&self, py: Python<'py>, out: PathBuf) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.runs
            .iter()
            .map(|run| {
                let d = PyDict::new(py);
                d.set_item("number", run.number)?;
                d.set_item("id", run.id())?;
                d.set_item("describe", run.describe())?;
                d.set_item("state", state(&run_dir(&out, run), &run.hash).word())?;
                Ok(d)
            })
            .collect()
    }

    /// Gathers the folder `out` into `results.csv`, `points.csv` and `strength.svg`, with
    /// the code of `caking campaign collect`. Returns a dict: `complete`, `incomplete`
    /// (tuples of run number, sweep values, state) and `files`.
    fn collect<'py>(&self, py: Python<'py>, out: PathBuf) -> PyResult<Bound<'py, PyDict>> {
        let g = gather::collect(&self.inner, &self.runs, &out).map_err(folder_error)?;
        let d = PyDict::new(py);
        d.set_item("complete", g.complete)?;
        d.set_item("incomplete", g.incomplete)?;
        d.set_item("files", g.files)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "Campaign({:?}: {} runs)",
            self.inner.path.display().to_string(),
            self.runs.len()
        )
    }
}

/// The observer of a run executed from Python: the library's file writer, and the
/// warnings kept for the folder's log as `caking run --quiet` prints them.
struct Logged<'f> {
    files: &'f mut Files,
    log: String,
}

impl Observer for Logged<'_> {
    fn warning(&mut self, line: &str) {
        self.log.push_str(&format!("warning: {line}\n"));
    }

    fn series(&mut self, sim: &dyn caking_engine::Dynamics, phase: &str) -> Result<(), String> {
        self.files.series(sim, phase)
    }

    fn snapshot(
        &mut self,
        which: caking_scene::experiment::Snapshot,
        sim: &dyn caking_engine::Dynamics,
    ) -> Result<(), String> {
        self.files.snapshot(which, sim)
    }

    fn checkpoint(&mut self, text: &str, state: &caking_scene::experiment::RunState) -> Result<(), String> {
        self.files.checkpoint(text, state)
    }

    fn tensile(&mut self, result: &caking_scene::experiment::TensileResult) -> Result<(), String> {
        self.files.tensile(result)
    }

    fn stop_requested(&self) -> bool {
        self.files.stop_requested()
    }
}

/// Runs one prepared run folder `dir` (its `scene.toml`) as the local executor's `caking
/// run DIR/scene.toml --out DIR --quiet` with `--force` (`action` "start") or `--restart
/// DIR/checkpoint.txt` ("resume"), the GIL released: the same files and manifest. Its
/// warnings and error go to the folder's `log.txt`, as the local executor keeps the
/// child's output. Returns None when the run completed, else the error message.
#[pyfunction]
#[pyo3(signature = (dir, action, threads = None))]
pub fn run_folder(
    py: Python<'_>,
    dir: PathBuf,
    action: &str,
    threads: Option<usize>,
) -> PyResult<Option<String>> {
    let restart = match action {
        "start" => None,
        "resume" => Some(dir.join("checkpoint.txt")),
        other => {
            return Err(PyValueError::new_err(format!(
                "action {other:?}: must be \"start\" or \"resume\""
            )))
        }
    };
    let (error, mut log) = py.detach(|| execute(&dir, restart.as_deref(), threads));
    if let Some(m) = &error {
        log.push_str(&format!("error: {m}\n"));
    }
    caking_atomic::write(&dir.join(LOG), log.as_bytes())
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(error)
}

/// The run of `dir`'s scene into `dir`; returns the error message (None: complete) and
/// the log's warnings.
fn execute(
    dir: &std::path::Path,
    restart: Option<&std::path::Path>,
    threads: Option<usize>,
) -> (Option<String>, String) {
    let scene = match caking_scene::load(&dir.join(SCENE)) {
        Ok(s) => s,
        Err(e) => return (Some(e.to_string()), String::new()),
    };
    let o = caking_scene::folder::Execute {
        threads,
        out: dir,
        restart,
        force: restart.is_none(),
    };
    let (mut experiment, mut files) =
        match caking_scene::folder::open(&scene, &o, Arc::new(AtomicBool::new(false))) {
            Ok(x) => x,
            Err(e) => return (Some(e.to_string()), String::new()),
        };
    let mut log = String::new();
    if let Some(w) = caking_scene::folder::dt_warning(experiment.sim().as_dynamics()) {
        log.push_str(&format!("warning: {w}\n"));
    }
    let mut observer = Logged {
        files: &mut files,
        log,
    };
    let result = experiment.run(&mut observer);
    let log = observer.log;
    let step = experiment.sim().step();
    let message = match files.finish(result, step) {
        Err(e) => Some(e.to_string()),
        Ok(Ok(_)) => None,
        Ok(Err(RunError::Stopped { step, .. })) => Some(format!("stopped at step {step}")),
        Ok(Err(e)) => Some(caking_scene::folder::run_error(e).to_string()),
    };
    (message, log)
}

/// The lock of a campaign folder, held until `release()` (or the object's end): a second
/// holder, in this process or another, is refused with a message naming the holder.
#[pyclass(name = "CampaignLock", module = "caking._caking")]
pub struct Lock {
    held: Option<CampaignLock>,
    warning: Option<String>,
}

#[pymethods]
impl Lock {
    /// Takes the lock of the campaign folder `out` (made if missing).
    #[new]
    fn new(out: PathBuf) -> PyResult<Self> {
        let (held, warning) = CampaignLock::take(&out).map_err(folder_error)?;
        Ok(Lock {
            held: Some(held),
            warning,
        })
    }

    /// The warning of a stale lock taken over, or None.
    #[getter]
    fn warning(&self) -> Option<String> {
        self.warning.clone()
    }

    /// Releases the lock (again: nothing).
    fn release(&mut self) {
        self.held = None;
    }
}
