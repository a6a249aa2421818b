//! `caking.bridge`: one bridge law evaluated over numpy arrays (broadcast by the Python
//! wrapper), with the checks, the law names and the no-bridge reasons of `caking bridge`
//! (caking-capillary's `AnyLaw`, `BridgeLaw::evaluate` and `rupture_gap`).

use caking_capillary::law::AnyLaw;
use caking_capillary::{BridgeInput, BridgeLaw, BridgeOutcome, LawKind, SURFACE_TENSION_RANGE};
use caking_packing::RADIUS_RANGE;
use numpy::ndarray::{ArrayViewD, Dimension, IxDyn};
use numpy::PyReadonlyArrayDyn;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::values::{array, shown};

/// The names of the bridge laws, as `model` takes them.
#[pyfunction]
pub fn laws() -> Vec<&'static str> {
    LawKind::ALL.iter().map(|k| k.name()).collect()
}

/// Where element `index` of an argument of `shape` is, as `[i, j]` (nothing for a scalar).
fn at(index: &[usize]) -> String {
    if index.is_empty() {
        return String::new();
    }
    let parts: Vec<String> = index.iter().map(usize::to_string).collect();
    format!("[{}]", parts.join(", "))
}

/// Checks every element of argument `name`: `rule` says what is wrong with a value.
fn check(
    py: Python<'_>,
    name: &str,
    a: &ArrayViewD<f64>,
    rule: impl Fn(f64) -> Option<String>,
) -> PyResult<()> {
    for (index, &v) in a.indexed_iter() {
        if let Some(why) = rule(v) {
            return Err(PyValueError::new_err(format!(
                "{name}{} {why}, got {}",
                at(index.slice()),
                shown(py, v)
            )));
        }
    }
    Ok(())
}

fn within((lo, hi): (f64, f64), unit: &'static str) -> impl Fn(f64) -> Option<String> {
    move |v| {
        (!(v.is_finite() && (lo..=hi).contains(&v))).then(|| format!("must be from {lo:e} to {hi:e} {unit}"))
    }
}

fn non_negative(v: f64) -> Option<String> {
    (!v.is_finite() || v < 0.0).then(|| "must be a finite non-negative number".to_string())
}

/// `caking bridge`'s particle volume, 4/3 pi R^3 with `powi`, so that a `volume_star` gives
/// the volume the CLI computes, bit for bit.
fn particle_volume(radius: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * radius.powi(3)
}

/// One bridge's answers: force, whether it exists, the reason if not, filling angle [deg],
/// suction, rupture gap (NaN where the law defines none).
type Row = (f64, bool, Option<&'static str>, f64, f64, f64);

fn evaluate(law: &AnyLaw, input: &BridgeInput) -> Result<Row, String> {
    let outcome = law.evaluate(input).map_err(|e| format!("{}: {e}", law.name()))?;
    let rupture = law
        .rupture_gap(input)
        .map_err(|e| format!("{}: {e}", law.name()))?;
    let row = match outcome {
        BridgeOutcome::Bridge(b) => (
            b.force,
            true,
            None,
            b.filling_angle.map_or(f64::NAN, f64::to_degrees),
            b.suction.unwrap_or(f64::NAN),
            rupture.unwrap_or(f64::NAN),
        ),
        BridgeOutcome::NoBridge(r) => (
            0.0,
            false,
            Some(r.name()),
            f64::NAN,
            f64::NAN,
            rupture.unwrap_or(f64::NAN),
        ),
    };
    Ok(row)
}

/// Evaluates law `model` on the broadcast arguments (shape `shape`); contact angles in
/// degrees. Returns a dict of arrays of that shape (the wrapper's `BridgeResult`).
#[pyfunction]
#[pyo3(signature = (model, shape, radius, gap, volume, volume_star, contact_angle, surface_tension))]
#[allow(clippy::too_many_arguments)]
pub fn bridge<'py>(
    py: Python<'py>,
    model: &str,
    shape: Vec<usize>,
    radius: PyReadonlyArrayDyn<'py, f64>,
    gap: PyReadonlyArrayDyn<'py, f64>,
    volume: Option<PyReadonlyArrayDyn<'py, f64>>,
    volume_star: Option<PyReadonlyArrayDyn<'py, f64>>,
    contact_angle: PyReadonlyArrayDyn<'py, f64>,
    surface_tension: PyReadonlyArrayDyn<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let kind: LawKind = model
        .parse()
        .map_err(|e| PyValueError::new_err(format!("model: {e}")))?;
    let (r, g, th, ga) = (
        radius.as_array(),
        gap.as_array(),
        contact_angle.as_array(),
        surface_tension.as_array(),
    );
    check(py, "radius", &r, within(RADIUS_RANGE, "m"))?;
    check(py, "gap", &g, non_negative)?;
    check(py, "surface_tension", &ga, within(SURFACE_TENSION_RANGE, "N/m"))?;
    check(py, "contact_angle", &th, |v| {
        (!v.is_finite() || !(0.0..90.0).contains(&v)).then(|| "must be in [0, 90) degrees".to_string())
    })?;
    let (v, star) = match (&volume, &volume_star) {
        (Some(v), None) => (v.as_array(), false),
        (None, Some(v)) => (v.as_array(), true),
        _ => {
            return Err(PyValueError::new_err(
                "give the bridge volume: volume=<m^3> or volume_star=<V/V_particle>, not both",
            ))
        }
    };
    let vname = if star { "volume_star" } else { "volume" };
    check(py, vname, &v, non_negative)?;
    let dim = IxDyn(&shape);
    let spread = |a: &ArrayViewD<'_, f64>, name: &str| -> PyResult<Vec<f64>> {
        a.broadcast(dim.clone())
            .map(|b| b.iter().copied().collect())
            .ok_or_else(|| {
                PyValueError::new_err(format!(
                    "{name} of shape {:?} does not broadcast to {shape:?}",
                    a.shape()
                ))
            })
    };
    let (r, g, th, ga, v) = (
        spread(&r, "radius")?,
        spread(&g, "gap")?,
        spread(&th, "contact_angle")?,
        spread(&ga, "surface_tension")?,
        spread(&v, vname)?,
    );
    let mut volumes = Vec::with_capacity(r.len());
    for k in 0..r.len() {
        let value = if star { v[k] * particle_volume(r[k]) } else { v[k] };
        if star && (!value.is_finite() || (value == 0.0 && v[k] != 0.0)) {
            return Err(PyValueError::new_err(format!(
                "volume_star {} gives a volume of {value:e} with radius {}: out of the range of floating-point numbers",
                shown(py, v[k]),
                shown(py, r[k])
            )));
        }
        volumes.push(value);
    }
    let law = AnyLaw::new(kind);
    let rows = py.detach(|| {
        (0..r.len())
            .map(|k| {
                let input = BridgeInput::equal(r[k], g[k], volumes[k], th[k].to_radians(), ga[k]);
                evaluate(&law, &input)
            })
            .collect::<Result<Vec<Row>, String>>()
    });
    let rows = rows.map_err(PyValueError::new_err)?;
    if let Some(k) = rows.iter().position(|row| !row.0.is_finite()) {
        return Err(PyRuntimeError::new_err(format!(
            "{} returned a non-finite force at gap {:e} m: please report this as a bug",
            law.name(),
            g[k]
        )));
    }
    let out = PyDict::new(py);
    let force: Vec<f64> = rows.iter().map(|row| row.0).collect();
    let force_star: Vec<f64> = (0..r.len()).map(|k| force[k] / (ga[k] * 2.0 * r[k])).collect();
    let force_willett: Vec<f64> = (0..r.len())
        .map(|k| force[k] / (2.0 * std::f64::consts::PI * r[k] * ga[k]))
        .collect();
    let volume_star: Vec<f64> = (0..r.len()).map(|k| volumes[k] / particle_volume(r[k])).collect();
    out.set_item("model", law.name())?;
    out.set_item("force", array(py, &shape, force)?)?;
    out.set_item("force_star", array(py, &shape, force_star)?)?;
    out.set_item("force_willett", array(py, &shape, force_willett)?)?;
    out.set_item(
        "exists",
        array(py, &shape, rows.iter().map(|row| row.1).collect())?,
    )?;
    out.set_item("reason", rows.iter().map(|row| row.2).collect::<Vec<_>>())?;
    out.set_item(
        "filling_angle_deg",
        array(py, &shape, rows.iter().map(|row| row.3).collect())?,
    )?;
    out.set_item(
        "suction",
        array(py, &shape, rows.iter().map(|row| row.4).collect())?,
    )?;
    out.set_item(
        "rupture_gap",
        array(py, &shape, rows.iter().map(|row| row.5).collect())?,
    )?;
    out.set_item("volume", array(py, &shape, volumes)?)?;
    out.set_item("volume_star", array(py, &shape, volume_star)?)?;
    Ok(out)
}
