//! The `caking` Python extension (`caking._caking`): the bridge laws vectorised over numpy
//! arrays, seeded packings with their statistics, and scenes (TOML text, file or dict) run
//! through the library's experiment runner with Python callbacks, and campaigns (their runs,
//! a run executed into its run folder, the gathered tables) for executors written in
//! Python. The Python package
//! `caking` (python/caking/) wraps these in result objects; see python/README.md.

use pyo3::prelude::*;

mod bridge;
mod campaign;
mod pack;
mod scene;
mod values;

pyo3::create_exception!(
    caking,
    SceneError,
    pyo3::exceptions::PyValueError,
    "A scene that cannot be used: the message is the one `caking check` prints (file:line, key, value)."
);

/// The `caking._caking` module.
#[pymodule]
fn _caking(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(bridge::bridge, m)?)?;
    m.add_function(wrap_pyfunction!(bridge::laws, m)?)?;
    m.add_function(wrap_pyfunction!(pack::pack, m)?)?;
    m.add_class::<scene::Scene>()?;
    m.add_class::<campaign::Campaign>()?;
    m.add_class::<campaign::Lock>()?;
    m.add_function(wrap_pyfunction!(campaign::run_folder, m)?)?;
    m.add("SceneError", m.py().get_type::<SceneError>())?;
    m.add("REV_TENSILE", caking_scene::seed::REV_TENSILE)?;
    m.add("VERSION", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
