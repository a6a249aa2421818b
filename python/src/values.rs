//! Conversions between Rust values and Python ones: serde values to Python objects, Python
//! dicts to serde values (naming the key of a value that has no TOML form), records to
//! numpy columns, and the way a bad value is shown in an error.

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::IntoPyArray;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::Value;

/// A serde value as a Python object (objects as dicts, arrays as lists).
pub fn to_py(py: Python<'_>, value: &Value) -> PyResult<Py<PyAny>> {
    Ok(match value {
        Value::Null => py.None(),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any().unbind(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any().unbind(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any().unbind(),
            _ => n
                .as_f64()
                .unwrap_or(f64::NAN)
                .into_pyobject(py)?
                .into_any()
                .unbind(),
        },
        Value::String(s) => PyString::new(py, s).into_any().unbind(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_py(py, item)?)?;
            }
            list.into_any().unbind()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, to_py(py, v)?)?;
            }
            dict.into_any().unbind()
        }
    })
}

/// A serialisable Rust value as a Python object.
pub fn serialised<T: serde::Serialize>(py: Python<'_>, value: &T) -> PyResult<Py<PyAny>> {
    let v = serde_json::to_value(value)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("cannot convert a result: {e}")))?;
    to_py(py, &v)
}

/// A Python value of a scene dict as a serde value; `key` is its dotted path for errors.
/// Tables are dicts with string keys; values are bools, ints, floats, strings and lists of
/// them (TOML has no null).
pub fn from_py(value: &Bound<'_, PyAny>, key: &str) -> PyResult<Value> {
    let bad = |what: String| PyValueError::new_err(format!("scene key {key}: {what}"));
    if value.is_instance_of::<PyBool>() {
        return Ok(Value::Bool(value.extract()?));
    }
    if value.is_instance_of::<PyInt>() {
        let i: i64 = value
            .extract()
            .map_err(|_| bad(format!("{} does not fit a 64-bit integer", shown_py(value))))?;
        return Ok(Value::from(i));
    }
    if value.is_instance_of::<PyFloat>() {
        let f: f64 = value.extract()?;
        // TOML writes inf and nan; the scene's checks then refuse them by key.
        return Ok(
            serde_json::Number::from_f64(f).map_or_else(|| Value::String(format!("{f}")), Value::Number)
        );
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(Value::String(s.to_str()?.to_string()));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in d.iter() {
            let name: String = k
                .extract()
                .map_err(|_| bad(format!("table keys must be strings, got {}", shown_py(&k))))?;
            let path = if key.is_empty() {
                name.clone()
            } else {
                format!("{key}.{name}")
            };
            map.insert(name, from_py(&v, &path)?);
        }
        return Ok(Value::Object(map));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (k, item) in value.try_iter()?.enumerate() {
            items.push(from_py(&item?, &format!("{key}[{k}]"))?);
        }
        return Ok(Value::Array(items));
    }
    // Numbers of other types (numpy's integers and floats): by `__index__`, then `__float__`.
    if let Ok(i) = value.extract::<i64>() {
        return Ok(Value::from(i));
    }
    if let Ok(f) = value.extract::<f64>() {
        return from_py(PyFloat::new(value.py(), f).as_any(), key);
    }
    Err(bad(format!(
        "{} of type {} has no TOML form (use bool, int, float, str, list or dict)",
        shown_py(value),
        value.get_type().name()?
    )))
}

/// `repr()` of a Python value, for errors (the value as the user wrote it).
pub fn shown_py(value: &Bound<'_, PyAny>) -> String {
    value
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "<unprintable>".into())
}

/// `repr()` of a float as Python writes it.
pub fn shown(py: Python<'_>, value: f64) -> String {
    shown_py(PyFloat::new(py, value).as_any())
}

/// A flat vector as a numpy array of `shape`.
pub fn array<'py, T: numpy::Element>(py: Python<'py>, shape: &[usize], data: Vec<T>) -> PyResult<Py<PyAny>> {
    let a = ArrayD::from_shape_vec(IxDyn(shape), data)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("array shape: {e}")))?;
    Ok(a.into_pyarray(py).into_any().unbind())
}

/// Records (serialisable structs with number fields) as a dict of numpy columns named by
/// the fields: floats as float64, whole numbers as int64.
pub fn columns<T: serde::Serialize>(py: Python<'_>, records: &[T]) -> PyResult<Py<PyAny>> {
    let dict = PyDict::new(py);
    let rows: Vec<Value> = records
        .iter()
        .map(serde_json::to_value)
        .collect::<Result<_, _>>()
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    let Some(Value::Object(first)) = rows.first() else {
        return Ok(dict.into_any().unbind());
    };
    for (name, v) in first {
        let n = rows.len();
        if v.is_u64() || v.is_i64() {
            let col: Vec<i64> = rows.iter().map(|r| r[name].as_i64().unwrap_or(0)).collect();
            dict.set_item(name, array(py, &[n], col)?)?;
        } else {
            let col: Vec<f64> = rows
                .iter()
                .map(|r| r[name].as_f64().unwrap_or(f64::NAN))
                .collect();
            dict.set_item(name, array(py, &[n], col)?)?;
        }
    }
    Ok(dict.into_any().unbind())
}
