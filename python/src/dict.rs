//! A world from a Python dict (`World.from_dict`): the dict's values turned into TOML's, each
//! refusal naming the key path of the value it refuses, then the world's own text path.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// Deepest nesting of dicts and lists taken (a world file's is 4).
const MAX_DEPTH: usize = 32;

/// The TOML table of `d`; `TypeError` for a key that is not a `str` or a value TOML has no
/// type for, `ValueError` for an integer beyond 64 bits or nesting beyond [`MAX_DEPTH`].
pub(crate) fn table(d: &Bound<'_, PyDict>) -> PyResult<toml::Table> {
    table_at(d, "", 0)
}

fn table_at(d: &Bound<'_, PyDict>, path: &str, depth: usize) -> PyResult<toml::Table> {
    if depth > MAX_DEPTH {
        return Err(PyValueError::new_err(format!(
            "world dict: `{path}` nests deeper than {MAX_DEPTH} levels"
        )));
    }
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let key: String = k.cast::<PyString>().map(|s| s.to_string()).map_err(|_| {
            PyTypeError::new_err(format!(
                "world dict: a key under `{}` is a {}, not a str",
                if path.is_empty() { "(top)" } else { path },
                type_name(&k)
            ))
        })?;
        let here = if path.is_empty() {
            key.clone()
        } else {
            format!("{path}.{key}")
        };
        t.insert(key, value(&v, &here, depth + 1)?);
    }
    Ok(t)
}

fn value(v: &Bound<'_, PyAny>, path: &str, depth: usize) -> PyResult<toml::Value> {
    // bool before int: a Python bool is an int
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if v.is_instance_of::<PyInt>() {
        return v.extract::<i64>().map(toml::Value::Integer).map_err(|_| {
            PyValueError::new_err(format!("world dict: `{path}` is an integer beyond 64 bits"))
        });
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract::<f64>()?));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_string()));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return table_at(d, path, depth).map(toml::Value::Table);
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        if depth > MAX_DEPTH {
            return Err(PyValueError::new_err(format!(
                "world dict: `{path}` nests deeper than {MAX_DEPTH} levels"
            )));
        }
        let mut out = Vec::new();
        for (i, x) in v.try_iter()?.enumerate() {
            out.push(value(&x?, &format!("{path}[{i}]"), depth + 1)?);
        }
        return Ok(toml::Value::Array(out));
    }
    // numpy scalars and the like: a float or an integer through their own conversions
    if let Ok(i) = v.call_method0("__index__").and_then(|i| i.extract::<i64>()) {
        return Ok(toml::Value::Integer(i));
    }
    if let Ok(f) = v.call_method0("__float__").and_then(|f| f.extract::<f64>()) {
        return Ok(toml::Value::Float(f));
    }
    Err(PyTypeError::new_err(format!(
        "world dict: `{path}` is a {}, which a world file cannot hold (bool, int, float, str, \
         list, dict)",
        type_name(v)
    )))
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "value".into())
}
