//! What a `Result` offers beyond its arrays, each through the CLI's own code (the
//! `gearmesh-report` library), so that Python and `gearmesh run` agree by construction:
//!
//! - `to_pandas()` and `components`: the `mesh.csv` / `components.csv` tables (their column
//!   names with units, `lste_um`; blank cells as NaN) as pandas DataFrames;
//! - `fourier(n)` and `table()`: `fourier.json` (a dict) and `table.csv` (a DataFrame);
//! - `save(dir, format=...)`: the output folder of `gearmesh run` (CSV or Parquet tables,
//!   `summary.json`, optionally figures and exports);
//! - pickling (`__reduce__`), so that results travel between Dask workers.
//!
//! A `Result` keeps the input it was solved from; these methods solve it again with the engine
//! (deterministic: the same numbers as the arrays, bit for bit) rather than keeping every
//! per-pair compliance of every position in memory.

use gearmesh::{Analysis, InputSpec};
use gearmesh_report::config::Variant;
use gearmesh_report::export::{ComponentsTable, MeshTable};
use gearmesh_report::runner::VariantResult;
use gearmesh_report::table::{Chunk, Rows, Values};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::errors::{BindError, BindResult};
use crate::solve::Solved;
use crate::{config, convert, RunResult};

/// The `Result` of a finished sweep of `spec`: its columns and the CLI's summary.json.
pub fn result(
    py: Python<'_>,
    spec: &InputSpec,
    analysis: &Analysis,
    solved: Solved,
) -> BindResult<RunResult> {
    let summary = crate::summary_json(analysis, &solved.summary, spec, &solved.warnings)?;
    let summary = convert::json_to_py(py, &summary)?
        .cast_into::<PyDict>()
        .map_err(PyErr::from)?;
    RunResult::new(py, solved.columns, summary, spec.clone())
}

fn variant(spec: &InputSpec) -> BindResult<Variant> {
    Ok(Variant {
        number: 1,
        value: None,
        spec: spec.clone(),
        analysis: config::analysis(spec)?,
    })
}

fn cli_error(e: impl std::fmt::Display) -> BindError {
    BindError::Internal(e.to_string())
}

/// Solves `spec` again as `gearmesh run` does, handing every position to `sink`.
fn resolve(
    py: Python<'_>,
    spec: &InputSpec,
    mut sink: impl FnMut(&gearmesh::SweepPoint) + Send,
) -> BindResult<VariantResult> {
    let v = variant(spec)?;
    py.detach(|| {
        gearmesh_report::runner::solve(&v, &mut (), |p| {
            sink(p);
            Ok(())
        })
    })
    .map_err(|e| cli_error(format!("{e:#}")))
}

/// A pandas DataFrame from a table chunk: floats (NaN where the CSV cell is blank), int64, str.
fn frame<'py>(
    py: Python<'py>,
    columns: &[gearmesh_report::table::Column],
    chunk: Chunk,
    what: &'static str,
) -> BindResult<Bound<'py, PyAny>> {
    let pandas = py
        .import("pandas")
        .map_err(|e| BindError::MissingPackage("pandas", what, e))?;
    let data = PyDict::new(py);
    for (c, values) in columns.iter().zip(chunk.values) {
        match values {
            Values::Float(v, ok) => {
                let v: Vec<f64> = v
                    .into_iter()
                    .zip(ok)
                    .map(|(x, ok)| if ok { x } else { f64::NAN })
                    .collect();
                data.set_item(&c.name, v.into_pyarray(py))?;
            }
            Values::Int(v) => data.set_item(&c.name, v.into_pyarray(py))?,
            Values::Text(v) => data.set_item(&c.name, PyList::new(py, v)?)?,
        }
    }
    Ok(pandas.getattr("DataFrame")?.call1((data,))?)
}

/// A pandas DataFrame of the rows `def` makes of `items` (the table a file would hold).
pub fn rows_frame<'py, T, D: Rows<T>>(
    py: Python<'py>,
    def: &D,
    items: &[T],
    what: &'static str,
) -> BindResult<Bound<'py, PyAny>> {
    let columns = def.columns();
    let mut chunk = Chunk::new(&columns);
    for item in items {
        def.rows(item, &mut chunk);
    }
    frame(py, &columns, chunk, what)
}

fn table_frame<'py, D: Rows<gearmesh::SweepPoint> + Sync>(
    py: Python<'py>,
    spec: &InputSpec,
    def: D,
    what: &'static str,
) -> BindResult<Bound<'py, PyAny>> {
    let columns = def.columns();
    let mut chunk = Chunk::new(&columns);
    resolve(py, spec, |p| def.rows(p, &mut chunk))?;
    frame(py, &columns, chunk, what)
}

/// `Result.to_pandas()`: the `mesh.csv` table.
pub fn mesh_frame<'py>(py: Python<'py>, spec: &InputSpec) -> BindResult<Bound<'py, PyAny>> {
    let analysis = config::analysis(spec)?;
    let def = MeshTable {
        pair_columns: gearmesh_report::export::pair_columns(&analysis),
    };
    let df = table_frame(py, spec, def, "Result.to_pandas()")?;
    Ok(df.call_method1("set_index", ("angle_deg",))?)
}

/// The index of `Result.components`: one row per position, contact and slice.
pub const COMPONENTS_INDEX: [&str; 3] = ["angle_deg", "pair", "slice"];

/// `Result.components`: the `components.csv` table.
pub fn components_frame<'py>(py: Python<'py>, spec: &InputSpec) -> BindResult<Bound<'py, PyAny>> {
    let df = table_frame(py, spec, ComponentsTable, "Result.components")?;
    Ok(df.call_method1("set_index", (COMPONENTS_INDEX.to_vec(),))?)
}

/// `Result.fourier(n)`: the variant entry of `fourier.json` with the document's definitions.
pub fn fourier<'py>(
    py: Python<'py>,
    spec: &InputSpec,
    harmonics: usize,
) -> BindResult<Bound<'py, PyAny>> {
    let r = resolve(py, spec, |_| {})?;
    let m = r.uniform_cycle().1.len();
    let max = gearmesh_report::fourier::max_harmonics(m);
    if harmonics < 1 || harmonics > max {
        return Err(BindError::BadValue(format!(
            "fourier: n = {harmonics} harmonics: must be in [1, {max}] (⌊(M − 1)/2⌋ for the M = {m} samples of a mesh cycle; raise sweep.positions_per_cycle for more)"
        )));
    }
    let mut buf = Vec::new();
    gearmesh_report::export::write_fourier(&mut buf, std::slice::from_ref(&r), harmonics, None)
        .map_err(cli_error)?;
    let mut doc: serde_json::Value = serde_json::from_slice(&buf).map_err(cli_error)?;
    let variant = doc["variants"][0].take();
    let mut out = doc;
    if let Some(o) = out.as_object_mut() {
        o.remove("variants");
        o.remove("study_key");
        if let Some(v) = variant.as_object() {
            for (k, x) in v {
                o.insert(k.clone(), x.clone());
            }
        }
    }
    Ok(convert::json_to_py(py, &out)?)
}

/// `Result.table()`: `table.csv` as a DataFrame (pandas reads the CLI's own text).
pub fn table<'py>(py: Python<'py>, spec: &InputSpec) -> BindResult<Bound<'py, PyAny>> {
    let r = resolve(py, spec, |_| {})?;
    let mut buf = Vec::new();
    gearmesh_report::export::write_table(&mut buf, std::slice::from_ref(&r), false)
        .map_err(cli_error)?;
    csv_frame(py, buf, "Result.table()")
}

/// A DataFrame from CSV text written by the CLI's exporters.
pub fn csv_frame<'py>(
    py: Python<'py>,
    csv: Vec<u8>,
    what: &'static str,
) -> BindResult<Bound<'py, PyAny>> {
    let pandas = py
        .import("pandas")
        .map_err(|e| BindError::MissingPackage("pandas", what, e))?;
    let text = String::from_utf8(csv).map_err(cli_error)?;
    let io = py.import("io")?.getattr("StringIO")?.call1((text,))?;
    Ok(pandas.call_method1("read_csv", (io,))?)
}

/// `Result.save(dir, format, plots, components, exports)`: `gearmesh run` of this result's
/// input into `dir` (replaced if it holds an earlier gearmesh result, refused otherwise).
pub fn save(
    py: Python<'_>,
    spec: &InputSpec,
    dir: std::path::PathBuf,
    format: &str,
    plots: bool,
    components: Option<bool>,
    exports: Vec<String>,
) -> BindResult<Vec<String>> {
    use gearmesh_report::run::{self, Format, RunOptions};
    let format = match format {
        "csv" => Format::Csv,
        "parquet" => Format::Parquet,
        "json" => Format::Json,
        other => {
            return Err(BindError::BadValue(format!(
                "format: {other:?} is not an output format: use \"csv\", \"parquet\" or \"json\""
            )))
        }
    };
    let exports = exports
        .iter()
        .map(|e| {
            e.parse()
                .map_err(|m: String| BindError::BadValue(format!("exports: {e:?}: {m}")))
        })
        .collect::<BindResult<Vec<_>>>()?;
    // The input as `gearmesh run` would read it from a file: the same text, the same loading.
    let text = toml::to_string(&config::spec_table(spec)?).map_err(cli_error)?;
    let loaded = gearmesh_report::config::load_text(&text)?;
    let opts = RunOptions {
        exports,
        format,
        plots,
        components: match components {
            None => run::Components::Auto,
            Some(true) => run::Components::Always,
            Some(false) => run::Components::Never,
        },
        ..RunOptions::new(dir)
    };
    match py.detach(|| run::run(&loaded, &opts, &mut ())) {
        Ok(o) => Ok(o.files),
        Err(gearmesh_report::Failure::Input(e)) => Err(BindError::Input(e)),
        Err(gearmesh_report::Failure::Refused(e)) => {
            Err(BindError::BadValue(format!("save: {e:#}")))
        }
        Err(gearmesh_report::Failure::Other(e)) => Err(BindError::BadValue(format!("save: {e:#}"))),
    }
}

/// The picklable state of a result: its arrays, summary and input (as TOML text).
pub fn state<'py>(py: Python<'py>, r: &RunResult) -> BindResult<Bound<'py, PyTuple>> {
    let state = PyDict::new(py);
    for (name, arr) in [
        ("angle_deg", r.angle_deg.bind(py).as_any()),
        ("k_mesh", r.k_mesh.bind(py).as_any()),
        ("nste", r.nste.bind(py).as_any()),
        ("lste", r.lste.bind(py).as_any()),
        ("loaded_pairs", r.loaded_pairs.bind(py).as_any()),
        ("k_h_beta", r.k_h_beta.bind(py).as_any()),
        ("pairs_in_zone", r.pairs_in_zone.bind(py).as_any()),
        ("force", r.force.bind(py).as_any()),
        ("lsr", r.lsr.bind(py).as_any()),
        ("s", r.s.bind(py).as_any()),
        ("pinion_tooth", r.pinion_tooth.bind(py).as_any()),
        ("gear_tooth", r.gear_tooth.bind(py).as_any()),
        ("summary", r.summary.bind(py).as_any()),
    ] {
        state.set_item(name, arr)?;
    }
    let text = toml::to_string(&config::spec_table(&r.spec)?).map_err(cli_error)?;
    state.set_item("input_toml", text)?;
    let module = py.import("gearmesh._gearmesh")?;
    let rebuild = module.getattr("_result_from_state")?;
    Ok(PyTuple::new(
        py,
        [rebuild, PyTuple::new(py, [state])?.into_any()],
    )?)
}

/// Rebuilds a result from [`state`] (pickle's constructor).
pub fn from_state(state: &Bound<'_, PyDict>) -> BindResult<RunResult> {
    let get = |k: &str| -> BindResult<Bound<'_, PyAny>> {
        state
            .get_item(k)?
            .ok_or_else(|| BindError::BadValue(format!("result state: missing {k}")))
    };
    let text: String = get("input_toml")?.extract()?;
    let spec = gearmesh::parse_toml(&text)?;
    Ok(RunResult {
        angle_deg: get("angle_deg")?
            .extract()
            .map_err(|e| BindError::Py(PyErr::from(e)))?,
        k_mesh: get("k_mesh")?
            .extract()
            .map_err(|e| BindError::Py(PyErr::from(e)))?,
        nste: get("nste")?
            .extract()
            .map_err(|e| BindError::Py(PyErr::from(e)))?,
        lste: get("lste")?
            .extract()
            .map_err(|e| BindError::Py(PyErr::from(e)))?,
        loaded_pairs: get("loaded_pairs")?
            .extract()
            .map_err(|e| BindError::Py(PyErr::from(e)))?,
        k_h_beta: get("k_h_beta")?
            .extract()
            .map_err(|e| BindError::Py(PyErr::from(e)))?,
        pairs_in_zone: get("pairs_in_zone")?
            .extract()
            .map_err(|e| BindError::Py(PyErr::from(e)))?,
        force: get("force")?
            .extract()
            .map_err(|e| BindError::Py(PyErr::from(e)))?,
        lsr: get("lsr")?
            .extract()
            .map_err(|e| BindError::Py(PyErr::from(e)))?,
        s: get("s")?
            .extract()
            .map_err(|e| BindError::Py(PyErr::from(e)))?,
        pinion_tooth: get("pinion_tooth")?
            .extract()
            .map_err(|e| BindError::Py(PyErr::from(e)))?,
        gear_tooth: get("gear_tooth")?
            .extract()
            .map_err(|e| BindError::Py(PyErr::from(e)))?,
        summary: get("summary")?
            .cast_into::<PyDict>()
            .map_err(PyErr::from)?
            .unbind(),
        spec,
    })
}
