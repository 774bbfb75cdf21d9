//! The one place where engine and binding errors become Python exceptions.
//!
//! - bad input ([`gearmesh::InputError`], a config of the wrong Python type, a deviation key
//!   that is not a deviation) → `ValueError`, with the CLI's message text (the `Display` of
//!   `InputError`, so every problem is listed with its key, value and allowed range);
//! - an input file that cannot be read → `FileNotFoundError` / `OSError`;
//! - a solver failure at a position ([`gearmesh::PositionError`]), a non-finite
//!   result (never returned as an array) or an internal inconsistency → `RuntimeError`;
//! - a config nested deeper than [`crate::convert::MAX_DEPTH`] or containing itself →
//!   `ValueError`;
//! - an optional package (pandas) that is not installed → `ImportError`.

use gearmesh::InputError;
use gearmesh::PositionError;
use pyo3::exceptions::{
    PyFileNotFoundError, PyImportError, PyOSError, PyRuntimeError, PyValueError,
};
use pyo3::PyErr;

/// Everything the binding can fail with (before it is a Python exception).
#[derive(Debug)]
pub enum BindError {
    /// Invalid input, every problem listed (the CLI's exit code 2).
    Input(InputError),
    /// Input of a Python type or shape the binding cannot take (message names the key).
    BadValue(String),
    /// The input file cannot be read.
    Io(std::path::PathBuf, std::io::Error),
    /// The equilibrium failed at a position.
    Solve(PositionError),
    /// An invariant of the binding broke (a bug).
    Internal(String),
    /// A result holds NaN or ±inf (never returned as an array).
    NonFinite(String),
    /// An optional Python package is not installed (name, what needs it, the import error).
    MissingPackage(&'static str, &'static str, PyErr),
    /// A Python exception raised while reading the input (passed through unchanged).
    Py(PyErr),
}

impl BindError {
    /// Wraps a Python exception.
    pub fn from_py(e: PyErr) -> Self {
        Self::Py(e)
    }
}

impl From<PyErr> for BindError {
    fn from(e: PyErr) -> Self {
        Self::Py(e)
    }
}

impl From<InputError> for BindError {
    fn from(e: InputError) -> Self {
        Self::Input(e)
    }
}

impl From<PositionError> for BindError {
    fn from(e: PositionError) -> Self {
        Self::Solve(e)
    }
}

impl From<gearmesh::Error> for BindError {
    fn from(e: gearmesh::Error) -> Self {
        match e {
            gearmesh::Error::Input(e) => Self::Input(e),
            gearmesh::Error::Solve(e) => Self::Solve(e),
        }
    }
}

impl From<BindError> for PyErr {
    fn from(e: BindError) -> Self {
        match e {
            // The CLI prints "error: {InputError}"; Python shows "ValueError: {InputError}".
            BindError::Input(e) => PyValueError::new_err(e.to_string().trim_end().to_string()),
            BindError::BadValue(m) => PyValueError::new_err(m),
            BindError::Io(path, e) => {
                let msg = format!("cannot read input file {}: {e}", path.display());
                if e.kind() == std::io::ErrorKind::NotFound {
                    PyFileNotFoundError::new_err(msg)
                } else {
                    PyOSError::new_err(msg)
                }
            }
            BindError::Solve(e) => PyRuntimeError::new_err(format!("solving the mesh: {e}")),
            BindError::NonFinite(m) => PyRuntimeError::new_err(format!("gearmesh: {m}")),
            BindError::Internal(m) => {
                PyRuntimeError::new_err(format!("gearmesh internal error: {m}"))
            }
            BindError::MissingPackage(name, what, e) => {
                PyImportError::new_err(format!("{what} needs {name} (pip install {name}): {e}"))
            }
            BindError::Py(e) => e,
        }
    }
}

/// Result alias of the binding.
pub type BindResult<T> = Result<T, BindError>;

/// A `gearmesh_report::Failure` as the binding's error.
pub fn failure(e: gearmesh_report::Failure) -> BindError {
    match e {
        gearmesh_report::Failure::Input(e) => BindError::Input(e),
        e => BindError::Internal(
            format!("{e}")
                .trim_start_matches("error: ")
                .trim_end()
                .to_string(),
        ),
    }
}
