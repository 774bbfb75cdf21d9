//! Planetary sets from Python (issue 27, docs/input.md §8): `gearmesh.planetary(config)` solves
//! a set file (a dict with `planetary`, TOML text or a path) as `gearmesh run SET.toml` does
//! (`gearmesh_report::planetary`): the same summary and the same tables, each as a dict of
//! columns (the report's table definitions filled in memory, never written).

use gearmesh::planetary::PlanetarySet;
use gearmesh_report::planetary as report;
use gearmesh_report::table::{Chunk, Rows, Values};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::config::{self, Source};
use crate::convert::json_to_py;
use crate::errors::{BindError, BindResult};

/// The set file's text from a config.
fn set_text(config: Option<&Bound<'_, PyAny>>) -> BindResult<String> {
    match config::source(config)? {
        Source::Default => Err(BindError::BadValue(
            "planetary: needs a set config (a dict with \"planetary\", TOML text or a path; docs/input.md §8)".into(),
        )),
        Source::Table(t) => toml::to_string(&t)
            .map_err(|e| BindError::BadValue(format!("config: cannot be written as TOML: {e}"))),
        Source::Text(s) => Ok(s),
        Source::Path(p) => std::fs::read_to_string(&p).map_err(|e| BindError::Io(p.clone(), e)),
    }
}

/// A report table as a dict {column: list} (a missing float as None).
fn columns<'py, T, D: Rows<T>>(
    py: Python<'py>,
    def: &D,
    items: &[T],
) -> PyResult<Bound<'py, PyDict>> {
    let cols = def.columns();
    let mut chunk = Chunk::new(&cols);
    for item in items {
        def.rows(item, &mut chunk);
    }
    let out = PyDict::new(py);
    for (c, v) in cols.iter().zip(&chunk.values) {
        match v {
            Values::Float(x, ok) => {
                let list: Vec<Option<f64>> =
                    x.iter().zip(ok).map(|(x, ok)| ok.then_some(*x)).collect();
                out.set_item(&c.name, list)?;
            }
            Values::Int(x) => out.set_item(&c.name, x.clone())?,
            Values::Text(x) => out.set_item(&c.name, x.clone())?,
        }
    }
    Ok(out)
}

/// Solves a planetary set: private half of `gearmesh.planetary`, returning a dict with
/// `summary` (`summary.json`), `meshes`, `trace`, `planet_loads`, `net_excitation`, `modes`
/// and `load_sharing` (each a dict of columns, as the CSV files of the CLI), `warnings`, and
/// with `[dynamics]` `dynamics`, `dynamic_meshes` and `dynamic_spectra` (else None).
#[pyfunction]
#[pyo3(signature = (config=None))]
pub fn _planetary<'py>(
    py: Python<'py>,
    config: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let text = set_text(config)?;
    let set = PlanetarySet::parse(&text).map_err(BindError::Input)?;
    let r = py.detach(|| set.solve()).map_err(BindError::Solve)?;
    let dynamics = py
        .detach(|| gearmesh_report::planetary_dynamics::run_dynamics(&set, &r))
        .map_err(crate::errors::failure)?;
    let (summary, warnings) = report::full_summary(&set, &r, dynamics.as_deref());
    let out = PyDict::new(py);
    out.set_item("summary", json_to_py(py, &summary)?)?;
    out.set_item("warnings", warnings)?;
    match &dynamics {
        Some(speeds) => {
            use gearmesh_report::planetary_dynamics as pd;
            out.set_item("dynamics", columns(py, &pd::SpeedTable, speeds)?)?;
            out.set_item("dynamic_meshes", columns(py, &pd::MeshTable, speeds)?)?;
            out.set_item("dynamic_spectra", columns(py, &pd::SpectrumTable, speeds)?)?;
        }
        None => {
            for name in ["dynamics", "dynamic_meshes", "dynamic_spectra"] {
                out.set_item(name, py.None())?;
            }
        }
    }
    out.set_item("meshes", columns(py, &report::MeshTable, &r.meshes)?)?;
    out.set_item("trace", columns(py, &report::TraceTable, &r.meshes)?)?;
    out.set_item(
        "planet_loads",
        columns(
            py,
            &report::PlanetLoadTable,
            &report::planet_loads(&set, &r),
        )?,
    )?;
    let net = report::NetTable {
        mesh_frequency_hz: set.mesh_frequency_hz(),
    };
    out.set_item("net_excitation", columns(py, &net, &r.net)?)?;
    out.set_item("modes", columns(py, &report::ModeTable, &r.modes)?)?;
    out.set_item(
        "load_sharing",
        columns(py, &report::SharingTable, &report::sharing_rows(&set, &r))?,
    )?;
    Ok(out)
}
