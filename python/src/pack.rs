//! `caking.pack`: a seeded random packing at a target porosity (caking-packing's `pack`)
//! with the statistics `caking pack` prints (caking-packing's `statistics`, default
//! options), as numpy arrays and dicts.

use caking_packing::{
    pack as generate, statistics, PackRequest, Shell, SizeDistribution, StatsOptions, MAX_COUNT,
};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyInt};

use crate::values::{array, shown, shown_py};

/// A whole-number argument `name` within `lo..=hi`.
pub fn whole(value: &Bound<'_, PyAny>, name: &str, lo: u64, hi: u64) -> PyResult<u64> {
    let bad = || {
        PyValueError::new_err(format!(
            "{name} must be a whole number from {lo} to {hi}, got {}",
            shown_py(value)
        ))
    };
    if !value.is_instance_of::<PyInt>() {
        return Err(bad());
    }
    let v: i128 = value.extract().map_err(|_| bad())?;
    if v < lo as i128 || v > hi as i128 {
        return Err(bad());
    }
    Ok(v as u64)
}

fn shell<'py>(py: Python<'py>, s: &Shell) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("cutoff", s.cutoff)?;
    d.set_item("pairs", s.pairs)?;
    d.set_item("coordination", s.coordination)?;
    d.set_item("isolated_fraction", s.isolated_fraction)?;
    let fabric = match &s.fabric {
        Some(f) => {
            let fd = PyDict::new(py);
            fd.set_item(
                "tensor",
                f.tensor.iter().map(|row| row.to_vec()).collect::<Vec<_>>(),
            )?;
            fd.set_item("eigenvalues", f.eigenvalues.to_vec())?;
            fd.set_item("anisotropy", f.anisotropy)?;
            fd.into_any().unbind()
        }
        None => py.None(),
    };
    d.set_item("fabric", fabric)?;
    let order = match &s.order {
        Some(o) => {
            let od = PyDict::new(py);
            od.set_item("q6_global", o.q6_global)?;
            od.set_item("q6_local_mean", o.q6_local_mean)?;
            od.set_item("crystalline_fraction", o.crystalline_fraction)?;
            od.into_any().unbind()
        }
        None => py.None(),
    };
    d.set_item("order", order)?;
    Ok(d)
}

/// Packs `n` spheres at `porosity`: monosized of `radius`, or of the distribution `psd`
/// (`mono:R`, `uniform:MIN,MAX`, `lognormal:MEDIAN,SIGMA`, as `caking pack --psd`); the
/// axes in `periodic` are periodic, the others walled. Returns a dict: positions (n, 3),
/// radii (n,), box_min, box_max, periodic, statistics, generation.
#[pyfunction]
#[pyo3(signature = (n, porosity, radius=None, seed=None, psd=None, periodic=(true, true, true)))]
pub fn pack<'py>(
    py: Python<'py>,
    n: &Bound<'py, PyAny>,
    porosity: f64,
    radius: Option<f64>,
    seed: Option<&Bound<'py, PyAny>>,
    psd: Option<&str>,
    periodic: (bool, bool, bool),
) -> PyResult<Bound<'py, PyDict>> {
    let count = whole(n, "n", 1, MAX_COUNT as u64)? as usize;
    let seed = match seed {
        Some(s) => whole(s, "seed", 0, i64::MAX as u64)?,
        None => 1,
    };
    let sizes = match (psd, radius) {
        (Some(_), Some(_)) => return Err(PyValueError::new_err("give radius or psd, not both")),
        (Some(text), None) => text
            .parse::<SizeDistribution>()
            .map_err(|e| PyValueError::new_err(format!("psd: {e}")))?,
        (None, Some(radius)) => SizeDistribution::Mono { radius },
        (None, None) => return Err(PyValueError::new_err("give radius=R or psd=DISTRIBUTION")),
    };
    if !porosity.is_finite() {
        return Err(PyValueError::new_err(format!(
            "invalid porosity = {}: must be finite",
            shown(py, porosity)
        )));
    }
    let request = PackRequest {
        count,
        porosity,
        sizes,
        periodic: [periodic.0, periodic.1, periodic.2],
        seed,
    };
    caking_packing::validate(&request).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let result = py.detach(|| {
        let (packing, report) = generate(&request, &mut |_| {})?;
        let stats = statistics(&packing, &StatsOptions::default())?;
        Ok::<_, caking_packing::PackingError>((packing, report, stats))
    });
    let (packing, report, stats) = result.map_err(|e| match e {
        caking_packing::PackingError::BoxTooSmall { .. } => {
            PyValueError::new_err(format!("n = {count}: {e}"))
        }
        e => PyRuntimeError::new_err(e.to_string()),
    })?;
    let d = PyDict::new(py);
    let positions: Vec<f64> = packing.centres().iter().flatten().copied().collect();
    d.set_item("positions", array(py, &[count, 3], positions)?)?;
    d.set_item("radii", array(py, &[count], packing.radii().to_vec())?)?;
    let domain = packing.domain();
    d.set_item("box_min", domain.min.to_array().to_vec())?;
    d.set_item("box_max", domain.max.to_array().to_vec())?;
    d.set_item("periodic", domain.periodic().to_vec())?;
    d.set_item("seed", seed)?;
    let s = PyDict::new(py);
    s.set_item("count", stats.count)?;
    s.set_item("target_porosity", porosity)?;
    s.set_item("porosity", stats.porosity)?;
    s.set_item("box_volume", stats.box_volume)?;
    s.set_item("mean_radius", stats.mean_radius)?;
    s.set_item("radius_range", stats.radius_range.to_vec())?;
    s.set_item("max_overlap", stats.max_overlap)?;
    s.set_item("contacts", shell(py, &stats.contacts)?)?;
    let shells = stats
        .shells
        .iter()
        .map(|x| shell(py, x))
        .collect::<PyResult<Vec<_>>>()?;
    s.set_item("shells", shells)?;
    let h = PyDict::new(py);
    h.set_item("bin_width", stats.gap_histogram.bin_width)?;
    h.set_item(
        "counts",
        array(
            py,
            &[stats.gap_histogram.counts.len()],
            stats.gap_histogram.counts.iter().map(|&c| c as i64).collect(),
        )?,
    )?;
    h.set_item("overlapping", stats.gap_histogram.overlapping)?;
    s.set_item("gap_histogram", h)?;
    d.set_item("statistics", s)?;
    let g = PyDict::new(py);
    g.set_item("growth_steps", report.growth_steps)?;
    g.set_item("iterations", report.iterations)?;
    g.set_item("neighbour_rebuilds", report.neighbour_rebuilds)?;
    d.set_item("generation", g)?;
    Ok(d)
}
