//! `caking.Scene`: a scene from TOML text, a file or a dict (written as TOML and read by the
//! same parser, so every form meets the checks and messages of `caking check`), run through
//! `caking_scene::experiment::Experiment` with an observer that hands tensile samples and
//! series rows to Python callbacks. The engine steps with the GIL released; a callback
//! takes it for its call; an exception in a callback, or Ctrl-C (checked between chunks of
//! steps), stops the run and is raised.

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use caking_engine::observe::{csv_header, csv_row, Observables};
use caking_engine::protocol::StressSample;
use caking_engine::Dynamics;
use caking_scene::experiment::{Experiment, Observer, RunError, RunOutcome};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::values::{array, columns, serialised};
use crate::SceneError;

fn scene_error(e: caking_scene::SceneError) -> PyErr {
    SceneError::new_err(e.to_string())
}

/// A validated scene.
#[pyclass(name = "Scene", module = "caking._caking", frozen)]
pub struct Scene {
    inner: caking_scene::Scene,
}

/// The values of a series row after `step,phase`, read back from the engine's own CSV row
/// (`csv_row`: the column order written once; `{:e}` reads back to the same bits), NaN
/// where the CSV leaves a cell empty (a quantity the run does not track).
fn row_values(o: &Observables) -> Result<Vec<f64>, String> {
    csv_row(o, "-")
        .split(',')
        .skip(2)
        .map(|cell| match cell {
            "" => Ok(f64::NAN),
            _ => cell.parse().map_err(|e| format!("series cell {cell:?}: {e}")),
        })
        .collect()
}

/// The run's observer: keeps the series rows, calls the callbacks.
struct Calls {
    on_sample: Option<Py<PyAny>>,
    on_series: Option<Py<PyAny>>,
    steps: Vec<u64>,
    phases: Vec<String>,
    rows: Vec<Vec<f64>>,
    /// The first exception of a callback, or Ctrl-C's KeyboardInterrupt.
    error: RefCell<Option<PyErr>>,
}

impl Calls {
    fn call(
        &mut self,
        which: fn(&Calls) -> Option<&Py<PyAny>>,
        make: impl FnOnce(Python<'_>) -> PyResult<Py<PyAny>>,
    ) -> bool {
        let Some(f) = which(self) else { return true };
        if self.error.borrow().is_some() {
            // A callback raised: no more calls; the run stops at its next check.
            return false;
        }
        let result = Python::attach(|py| f.call1(py, (make(py)?,)).map(drop));
        match result {
            Ok(()) => true,
            Err(e) => {
                self.error.borrow_mut().get_or_insert(e);
                false
            }
        }
    }
}

fn sample_dict(py: Python<'_>, s: &StressSample) -> PyResult<Py<PyAny>> {
    serialised(py, s)
}

impl Observer for Calls {
    fn tensile_sample(&mut self, sample: &StressSample) {
        let s = *sample;
        self.call(|c| c.on_sample.as_ref(), |py| sample_dict(py, &s));
    }

    fn series(&mut self, sim: &dyn Dynamics, phase: &str) -> Result<(), String> {
        let o = sim.observe();
        let values = row_values(&o)?;
        self.steps.push(o.step);
        self.phases.push(phase.to_string());
        self.rows.push(values.clone());
        let walls = o.wall_forces.len();
        let phase = phase.to_string();
        let ok = self.call(
            |c| c.on_series.as_ref(),
            |py| {
                let d = PyDict::new(py);
                d.set_item("step", o.step)?;
                d.set_item("phase", &phase)?;
                for (name, v) in csv_header(walls).split(',').skip(2).zip(&values) {
                    d.set_item(name, *v)?;
                }
                Ok(d.into_any().unbind())
            },
        );
        if ok {
            Ok(())
        } else {
            Err("the on_series callback raised".into())
        }
    }

    fn stop_requested(&self) -> bool {
        if self.error.borrow().is_some() {
            return true;
        }
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => false,
            Err(e) => {
                *self.error.borrow_mut() = Some(e);
                true
            }
        }
    }
}

/// What the engine holds at the end of a run, copied out before the GIL is taken again.
struct Final {
    positions: Vec<f64>,
    radii: Vec<f64>,
    pairs: Vec<i64>,
    forces: Vec<f64>,
    volumes: Vec<f64>,
    gaps: Vec<f64>,
    rupture_gaps: Vec<f64>,
    step: u64,
    time: f64,
}

fn final_state(sim: &dyn Dynamics) -> Final {
    let p = sim.particles();
    let bridges = sim.bridges();
    let evals = sim.bridge_evaluations();
    Final {
        positions: p.position.iter().flat_map(|x| [x.x, x.y, x.z]).collect(),
        radii: p.radius.clone(),
        pairs: bridges.iter().flat_map(|b| [b.i as i64, b.j as i64]).collect(),
        forces: evals.iter().map(|e| e.magnitude).collect(),
        volumes: bridges.iter().map(|b| b.volume).collect(),
        gaps: evals.iter().map(|e| e.gap).collect(),
        rupture_gaps: bridges.iter().map(|b| b.rupture_gap).collect(),
        step: sim.step(),
        time: sim.observe().time,
    }
}

impl Scene {
    fn from_text(name: &Path, dir: &Path, text: &str) -> PyResult<Self> {
        let parsed = caking_scene::parse(name, text).map_err(scene_error)?;
        let inner = caking_scene::Scene::lower(name, text, dir, parsed).map_err(scene_error)?;
        Scene::checked(inner)
    }

    /// The scene once its simulation builds: `caking check` builds it too, and the engine's
    /// refusals (a time step too large, a range beyond half the box) are scene errors.
    fn checked(inner: caking_scene::Scene) -> PyResult<Self> {
        inner.build(None).map_err(scene_error)?;
        Ok(Scene { inner })
    }
}

fn result_dict<'py>(
    py: Python<'py>,
    outcome: &RunOutcome,
    calls: &Calls,
    end: &Final,
    walls: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("steps", outcome.steps)?;
    d.set_item("step", end.step)?;
    d.set_item("time", end.time)?;
    d.set_item("state", serialised(py, &outcome.state)?)?;
    let series = PyDict::new(py);
    series.set_item(
        "columns",
        csv_header(walls)
            .split(',')
            .map(str::to_string)
            .collect::<Vec<_>>(),
    )?;
    series.set_item(
        "step",
        array(
            py,
            &[calls.steps.len()],
            calls.steps.iter().map(|&s| s as i64).collect(),
        )?,
    )?;
    series.set_item("phase", calls.phases.clone())?;
    let width = calls.rows.first().map_or(0, Vec::len);
    let flat: Vec<f64> = calls.rows.iter().flatten().copied().collect();
    series.set_item("values", array(py, &[calls.rows.len(), width], flat)?)?;
    d.set_item("series", series)?;
    let tensile = match &outcome.tensile {
        Some(t) => {
            let td = PyDict::new(py);
            td.set_item("curve", columns(py, &t.curve.samples)?)?;
            td.set_item("peak", t.curve.peak)?;
            td.set_item("failure", t.failure)?;
            td.set_item("summary", serialised(py, &t.summary)?)?;
            td.into_any().unbind()
        }
        None => py.None(),
    };
    d.set_item("tensile", tensile)?;
    let m = end.volumes.len();
    let b = PyDict::new(py);
    b.set_item("pairs", array(py, &[m, 2], end.pairs.clone())?)?;
    b.set_item("forces", array(py, &[m], end.forces.clone())?)?;
    b.set_item("volumes", array(py, &[m], end.volumes.clone())?)?;
    b.set_item("gaps", array(py, &[m], end.gaps.clone())?)?;
    b.set_item("rupture_gaps", array(py, &[m], end.rupture_gaps.clone())?)?;
    d.set_item("bridges", b)?;
    let n = end.radii.len();
    let p = PyDict::new(py);
    p.set_item("positions", array(py, &[n, 3], end.positions.clone())?)?;
    p.set_item("radii", array(py, &[n], end.radii.clone())?)?;
    d.set_item("particles", p)?;
    Ok(d)
}

#[pymethods]
impl Scene {
    /// A scene from TOML text; `name` is the file name its errors carry, relative file
    /// names in it are resolved in `directory`.
    #[staticmethod]
    #[pyo3(signature = (text, name = None, directory = None))]
    fn from_toml(text: &str, name: Option<PathBuf>, directory: Option<PathBuf>) -> PyResult<Self> {
        let name = name.unwrap_or_else(|| PathBuf::from("<scene>"));
        Self::from_text(&name, &directory.unwrap_or_else(|| PathBuf::from(".")), text)
    }

    /// A scene from a file, as `caking check` and `caking run` read it.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        Scene::checked(caking_scene::load(&path).map_err(scene_error)?)
    }

    /// A scene from a dict of TOML tables: written as TOML text (`Scene.text`), then read
    /// as `from_toml` reads it.
    #[staticmethod]
    #[pyo3(signature = (value, name = None, directory = None))]
    fn from_dict(
        value: &Bound<'_, PyDict>,
        name: Option<PathBuf>,
        directory: Option<PathBuf>,
    ) -> PyResult<Self> {
        let v = crate::values::from_py(value.as_any(), "")?;
        let text =
            caking_scene::toml_text(&v).map_err(|e| PyValueError::new_err(format!("scene dict: {e}")))?;
        let name = name.unwrap_or_else(|| PathBuf::from("<dict>"));
        Self::from_text(&name, &directory.unwrap_or_else(|| PathBuf::from(".")), &text)
    }

    /// The scene's TOML text.
    #[getter]
    fn text(&self) -> &str {
        self.inner.text()
    }

    /// The file name its errors carry.
    #[getter]
    fn path(&self) -> PathBuf {
        self.inner.path.clone()
    }

    /// The phases as `caking check` lists them.
    #[getter]
    fn phases(&self) -> Vec<String> {
        self.inner.phases.iter().map(ToString::to_string).collect()
    }

    /// Number of particles.
    #[getter]
    fn particles(&self) -> usize {
        self.inner.spheres.len()
    }

    /// Runs the scene from its start; `threads` overrides `simulation.threads` (1 to
    /// 1024). `on_sample(dict)` is called with each tensile sample, `on_series(dict)` with
    /// each series row. Returns a dict (the wrapper's `RunResult`).
    #[pyo3(signature = (threads = None, on_sample = None, on_series = None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        threads: Option<&Bound<'py, PyAny>>,
        on_sample: Option<Py<PyAny>>,
        on_series: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let threads = match threads {
            Some(t) if !t.is_none() => Some(crate::pack::whole(t, "threads", 1, 1024)? as usize),
            _ => None,
        };
        for (name, f) in [("on_sample", &on_sample), ("on_series", &on_series)] {
            if let Some(f) = f {
                if !f.bind(py).is_callable() {
                    return Err(PyValueError::new_err(format!("{name} must be callable")));
                }
            }
        }
        let mut calls = Calls {
            on_sample,
            on_series,
            steps: Vec::new(),
            phases: Vec::new(),
            rows: Vec::new(),
            error: RefCell::new(None),
        };
        let scene = &self.inner;
        let run = py.detach(|| {
            let mut x = Experiment::new(scene, threads)?;
            let walls = x.sim().walls().len();
            let outcome = x.run(&mut calls);
            Ok::<_, RunError>((outcome, final_state(x.sim().as_dynamics()), walls))
        });
        let (outcome, end, walls) = run.map_err(|e| match e {
            RunError::Scene(e) => scene_error(e),
            e => PyRuntimeError::new_err(e.to_string()),
        })?;
        if let Some(e) = calls.error.borrow_mut().take() {
            return Err(e);
        }
        let outcome = outcome.map_err(|e| match e {
            RunError::Scene(e) => scene_error(e),
            e => PyRuntimeError::new_err(e.to_string()),
        })?;
        result_dict(py, &outcome, &calls, &end, walls)
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene({:?}: {} particles, {} phases)",
            self.inner.path.display().to_string(),
            self.inner.spheres.len(),
            self.inner.phases.len()
        )
    }
}
