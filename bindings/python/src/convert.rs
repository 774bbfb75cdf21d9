//! Conversions between Python objects and the TOML / JSON value trees of the engine's serde types.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::errors::{BindError, BindResult};

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

fn bad(key: &str, obj: &Bound<'_, PyAny>, what: &str) -> BindError {
    let key = if key.is_empty() { "config" } else { key };
    BindError::BadValue(format!(
        "{key}: {what} (got a value of Python type {})",
        type_name(obj)
    ))
}

/// Deepest nesting of dicts and lists a config may have. The deepest real input is four levels
/// (`profile_error.harmonics[k].order`); 32 leaves room for anything sensible and stops a
/// pathological (or self-referential) structure long before the native stack is at risk.
pub const MAX_DEPTH: usize = 32;

/// Most values (numbers, strings, containers) one config may hold. A list shared by several
/// keys is converted once per use, so a structure of nested shared lists can expand
/// exponentially; the input file is limited to `gearmesh::spec::MAX_INPUT_BYTES` of text, and
/// two million values (about 16 MB of TOML) hold any real input (a profile chart of 1000 points
/// on each of 1000 teeth) while keeping the conversion under a second and a few hundred MB.
pub const MAX_VALUES: usize = 2_000_000;

/// The containers being converted (their addresses), outermost first: finds self-references and
/// bounds the depth; and the count of values converted so far ([`MAX_VALUES`]).
#[derive(Default)]
struct Path(Vec<usize>, usize);

impl Path {
    /// Counts one converted value; past [`MAX_VALUES`] a `ValueError`.
    fn count(&mut self, key: &str) -> BindResult<()> {
        self.1 += 1;
        if self.1 > MAX_VALUES {
            return Err(BindError::BadValue(format!(
                "{}: the config holds more than {MAX_VALUES} values (counting a list once per place it is used): give plain data of a real size",
                if key.is_empty() { "config" } else { key }
            )));
        }
        Ok(())
    }

    fn enter(&mut self, key: &str, obj: &Bound<'_, PyAny>) -> BindResult<()> {
        let id = obj.as_ptr() as usize;
        if self.0.contains(&id) {
            return Err(BindError::BadValue(format!(
                "{}: the config refers to itself (a dict or list that contains itself): give plain, finite data",
                if key.is_empty() { "config" } else { key }
            )));
        }
        if self.0.len() >= MAX_DEPTH {
            return Err(BindError::BadValue(format!(
                "{}: nested more than {MAX_DEPTH} levels deep (an input is at most four: profile_error.harmonics[k].order)",
                if key.is_empty() { "config" } else { key }
            )));
        }
        self.0.push(id);
        Ok(())
    }

    fn leave(&mut self) {
        self.0.pop();
    }
}

/// A Python mapping → a TOML table. `None` values are dropped (an absent optional key).
/// `key` is the dotted path of `obj`, for error messages. Nesting deeper than [`MAX_DEPTH`] or a
/// container that contains itself is a `ValueError`.
pub fn dict_to_table(obj: &Bound<'_, PyAny>, key: &str) -> BindResult<toml::Table> {
    dict_to_table_in(obj, key, &mut Path::default())
}

fn dict_to_table_in(obj: &Bound<'_, PyAny>, key: &str, path: &mut Path) -> BindResult<toml::Table> {
    let dict = obj
        .cast::<PyDict>()
        .map_err(|_| bad(key, obj, "expected a table (a dict)"))?;
    path.enter(key, obj)?;
    let table = dict_entries(dict, key, path);
    path.leave();
    table
}

fn dict_entries(
    dict: &Bound<'_, PyDict>,
    key: &str,
    path_stack: &mut Path,
) -> BindResult<toml::Table> {
    let mut table = toml::Table::new();
    for (k, v) in dict.iter() {
        let name: String = k
            .extract()
            .map_err(|_| bad(key, &k, "dict keys must be strings"))?;
        let path = if key.is_empty() {
            name.clone()
        } else {
            format!("{key}.{name}")
        };
        if let Some(value) = to_toml_in(&v, &path, path_stack)? {
            table.insert(name, value);
        }
    }
    Ok(table)
}

/// A Python value → a TOML value (`None` → absent). Accepts bool, int, float, str, dict,
/// list/tuple and anything with numpy's `tolist()` (arrays and numpy scalars). `stack` holds the
/// containers being converted (self-reference and depth, [`MAX_DEPTH`]).
fn to_toml_in(
    obj: &Bound<'_, PyAny>,
    key: &str,
    stack: &mut Path,
) -> BindResult<Option<toml::Value>> {
    if obj.is_none() {
        return Ok(None);
    }
    stack.count(key)?;
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Some(toml::Value::Boolean(b.is_true())));
    }
    if obj.is_instance_of::<PyFloat>() {
        let v: f64 = obj.extract().map_err(|_| bad(key, obj, "not a float"))?;
        return Ok(Some(toml::Value::Float(v)));
    }
    if obj.is_instance_of::<PyInt>() {
        let v: i64 = obj
            .extract()
            .map_err(|_| bad(key, obj, "integer out of the 64-bit range"))?;
        return Ok(Some(toml::Value::Integer(v)));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Some(toml::Value::String(s.to_string())));
    }
    if obj.is_instance_of::<PyDict>() {
        return Ok(Some(toml::Value::Table(dict_to_table_in(obj, key, stack)?)));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        stack.enter(key, obj)?;
        let out = list_items(obj, key, stack);
        stack.leave();
        return Ok(Some(toml::Value::Array(out?)));
    }
    // numpy arrays and numpy scalars
    if let Ok(tolist) = obj.getattr("tolist") {
        if let Ok(plain) = tolist.call0() {
            if !plain.is(obj) && !plain.hasattr("tolist").unwrap_or(true) {
                return to_toml_in(&plain, key, stack);
            }
        }
    }
    Err(bad(
        key,
        obj,
        "expected a bool, int, float, str, list, dict or numpy array",
    ))
}

fn list_items(obj: &Bound<'_, PyAny>, key: &str, stack: &mut Path) -> BindResult<Vec<toml::Value>> {
    let mut out = Vec::new();
    for (i, item) in obj.try_iter().map_err(BindError::from_py)?.enumerate() {
        let item = item.map_err(BindError::from_py)?;
        let path = format!("{key}[{i}]");
        match to_toml_in(&item, &path, stack)? {
            Some(v) => out.push(v),
            None => return Err(bad(&path, &item, "None is not allowed inside a list")),
        }
    }
    Ok(out)
}

/// Refuses a result column holding NaN or ±inf (`RuntimeError`): a non-finite number is never
/// handed to Python. The engine's physical guards make this unreachable for accepted inputs.
pub fn check_finite(name: &str, values: &[f64]) -> BindResult<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(BindError::NonFinite(format!(
            "{name}[{i}] = {}: the result is not finite; no arrays were returned (please report this input)",
            values[i]
        ))),
    }
}

/// A TOML value → a Python object (tables → dict, arrays → list).
pub fn toml_to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => PyString::new(py, s).into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => PyFloat::new(py, *f).into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        toml::Value::Array(a) => {
            let list = PyList::empty(py);
            for item in a {
                list.append(toml_to_py(py, item)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(t) => table_to_py(py, t)?.into_any(),
    })
}

/// A TOML table → a Python dict.
pub fn table_to_py<'py>(py: Python<'py>, t: &toml::Table) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (k, v) in t {
        dict.set_item(k, toml_to_py(py, v)?)?;
    }
    Ok(dict)
}

/// A JSON value → a Python object (null → None).
pub fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        serde_json::Value::Null => py.None().into_bound(py),
        serde_json::Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        serde_json::Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else {
                PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN)).into_any()
            }
        }
        serde_json::Value::String(s) => PyString::new(py, s).into_any(),
        serde_json::Value::Array(a) => {
            let list = PyList::empty(py);
            for item in a {
                list.append(json_to_py(py, item)?)?;
            }
            list.into_any()
        }
        serde_json::Value::Object(o) => {
            let dict = PyDict::new(py);
            for (k, v) in o {
                dict.set_item(k, json_to_py(py, v)?)?;
            }
            dict.into_any()
        }
    })
}
