//! `gearmesh` for Python: a thin pyo3 + numpy layer over the gearmesh engine.
//!
//! - `default_config()` — the built-in default case (`InputSpec::paper_table1()`) as a dict with
//!   the keys of the TOML input file;
//! - `run(config)` — the whole sweep, as `gearmesh run` solves it, returned as a [`RunResult`]
//!   with numpy arrays;
//! - `dynamics(config, speed_rpm=None)` — the dynamic mesh model over a speed list
//!   (`dynamics.rs`), returned as a `Dynamics` with numpy arrays;
//! - `import_rexs(path)` / `run_unit(config)` — gear units: the stages of a REXS file as
//!   configs, and a unit run as `gearmesh run UNIT.toml` (`unit.rs`);
//! - `GearPair(config)` — the prepared pair (`PreparedPair`, built once) for the warm path:
//!   `.solve(torque_nm=..., deviations=...)`, `.sweep_torque(torques)`, `.geometry()`.
//!
//! Errors are mapped to Python exceptions in `errors.rs` only. Computation runs with the GIL
//! released and checks for Ctrl-C between slices of positions (`solve.rs`).

mod config;
mod convert;
mod dynamics;
mod errors;
mod export;
mod planetary;
mod solve;
mod study;
mod unit;

use gearmesh::PreparedDeviations;
use gearmesh::{Analysis, InputSpec, PreparedPair};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{BindError, BindResult};
use crate::solve::{Columns, Keep};

pyo3::create_exception!(
    gearmesh,
    GearmeshWarning,
    pyo3::exceptions::PyUserWarning,
    "The model was evaluated outside its fitted ranges or assumptions (the CLI's `warning:` lines)."
);

/// Version of the binding (the workspace version of the engine and CLI).
const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The geometry block, as the CLI's summary.json writes it ([`gearmesh::geometry::PairReport`]).
fn geometry_json(prepared: &PreparedPair) -> serde_json::Value {
    gearmesh_report::export::geometry_json(prepared.pair())
}

/// The CLI's `summary.json` content, from its one builder ([`gearmesh_report::export::summary_json`]).
fn summary_json(
    analysis: &Analysis,
    summary: &gearmesh::Summary,
    input: &InputSpec,
    warnings: &[gearmesh::Warning],
) -> BindResult<serde_json::Value> {
    gearmesh_report::export::summary_json(analysis, summary, input, warnings)
        .map_err(|e| BindError::Internal(format!("summary: {e}")))
}

/// The result of a sweep: numpy arrays over the positions (SI units) and the summary.
#[pyclass(module = "gearmesh", name = "Result", frozen)]
pub struct RunResult {
    /// Pinion angle θ (degrees), shape (N,).
    #[pyo3(get)]
    angle_deg: Py<PyArray1<f64>>,
    /// Mesh stiffness K_mesh = F/(δ_LSTE − δ_NSTE) (N/m), shape (N,).
    #[pyo3(get)]
    k_mesh: Py<PyArray1<f64>>,
    /// Unloaded static transmission error δ_NSTE (m), shape (N,).
    #[pyo3(get)]
    nste: Py<PyArray1<f64>>,
    /// Loaded static transmission error δ_LSTE (m), shape (N,).
    #[pyo3(get)]
    lste: Py<PyArray1<f64>>,
    /// Tooth pairs carrying load, shape (N,), int64.
    #[pyo3(get)]
    loaded_pairs: Py<PyArray1<i64>>,
    /// ISO 6336-1 face load factor K_Hβ = max w / mean w over b/20 face strips (–), shape (N,);
    /// 1 for an unsliced pair (docs/model.md §22.6).
    #[pyo3(get)]
    k_h_beta: Py<PyArray1<f64>>,
    /// Tooth pairs in the theoretical contact zone, shape (N,), int64.
    #[pyo3(get)]
    pairs_in_zone: Py<PyArray1<i64>>,
    /// Contact force of each pair F_k (N), shape (N, P), 0 outside the zone.
    #[pyo3(get)]
    force: Py<PyArray2<f64>>,
    /// Load-sharing ratio Lsr_k = F_k/F, shape (N, P), 0 outside the zone.
    #[pyo3(get)]
    lsr: Py<PyArray2<f64>>,
    /// Position of each pair on the line of action s_k (m, from N1), shape (N, P), 0 outside.
    #[pyo3(get)]
    s: Py<PyArray2<f64>>,
    /// Pinion tooth of each pair column (1 … z_p; docs/conventions.md), shape (N, P), int64,
    /// 0 outside the zone.
    #[pyo3(get)]
    pinion_tooth: Py<PyArray2<i64>>,
    /// Gear tooth of each pair column (1 … z_g), shape (N, P), int64, 0 outside the zone.
    #[pyo3(get)]
    gear_tooth: Py<PyArray2<i64>>,
    /// The CLI's summary.json as a dict.
    #[pyo3(get)]
    summary: Py<PyDict>,
    /// The input this result was solved from (for the exports in `export.rs`).
    spec: InputSpec,
}

fn array2<T: numpy::Element>(
    py: Python<'_>,
    data: Vec<T>,
    rows: usize,
    cols: usize,
) -> BindResult<Py<PyArray2<T>>> {
    let a = Array2::from_shape_vec((rows, cols), data)
        .map_err(|e| BindError::Internal(format!("array shape: {e}")))?;
    Ok(a.into_pyarray(py).unbind())
}

impl RunResult {
    fn new(
        py: Python<'_>,
        c: Columns,
        summary: Bound<'_, PyDict>,
        spec: InputSpec,
    ) -> BindResult<Self> {
        let (n, p) = (c.len(), c.pair_columns);
        for (name, col) in [
            ("k_mesh", &c.k_mesh),
            ("nste", &c.nste),
            ("lste", &c.lste),
            ("k_h_beta", &c.k_h_beta),
            ("force", &c.force),
            ("lsr", &c.lsr),
        ] {
            convert::check_finite(name, col)?;
        }
        Ok(Self {
            angle_deg: c.angle_deg.into_pyarray(py).unbind(),
            k_mesh: c.k_mesh.into_pyarray(py).unbind(),
            nste: c.nste.into_pyarray(py).unbind(),
            lste: c.lste.into_pyarray(py).unbind(),
            loaded_pairs: c.loaded_pairs.into_pyarray(py).unbind(),
            k_h_beta: c.k_h_beta.into_pyarray(py).unbind(),
            pairs_in_zone: c.pairs_in_zone.into_pyarray(py).unbind(),
            force: array2(py, c.force, n, p)?,
            lsr: array2(py, c.lsr, n, p)?,
            s: array2(py, c.s, n, p)?,
            pinion_tooth: array2(py, c.pinion_tooth, n, p)?,
            gear_tooth: array2(py, c.gear_tooth, n, p)?,
            summary: summary.unbind(),
            spec,
        })
    }
}

/// `a` × `factor` as a new array (a unit conversion of an SI array).
fn scaled<'py, D: numpy::ndarray::Dimension>(
    py: Python<'py>,
    a: &Py<numpy::PyArray<f64, D>>,
    factor: f64,
) -> Bound<'py, numpy::PyArray<f64, D>> {
    use numpy::PyArrayMethods;
    (a.bind(py).to_owned_array() * factor).into_pyarray(py)
}

#[pymethods]
impl RunResult {
    /// K_mesh (N/m), shape (N,): `k_mesh` under the name with its unit.
    #[getter]
    fn k_mesh_n_per_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        scaled(py, &self.k_mesh, 1.0)
    }

    /// NSTE (µm), shape (N,).
    #[getter]
    fn nste_um<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        scaled(py, &self.nste, 1e6)
    }

    /// LSTE (µm), shape (N,).
    #[getter]
    fn lste_um<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        scaled(py, &self.lste, 1e6)
    }

    /// Contact force of each pair (N), shape (N, P).
    #[getter]
    fn force_n<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        scaled(py, &self.force, 1.0)
    }

    /// Position of each pair on the line of action (mm from N1), shape (N, P).
    #[getter]
    fn s_mm<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        scaled(py, &self.s, 1e3)
    }

    /// The warnings of the run, as the CLI prints them after `warning:`: each a
    /// `gearmesh.RunWarning` (a str, the message) with the `code` of summary.json.
    #[getter]
    fn warnings<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyAny>>> {
        let class = py.import("gearmesh._warnings")?.getattr("RunWarning")?;
        let list = self.summary.bind(py).get_item("warnings")?;
        let mut out = Vec::new();
        if let Some(list) = list {
            for w in list.cast::<PyList>()?.iter() {
                out.push(class.call1((w.get_item("message")?, w.get_item("code")?))?);
            }
        }
        Ok(out)
    }

    /// A pandas DataFrame, one row per position, the columns of the CLI's mesh.csv with their
    /// units: angle_deg, k_mesh_n_per_m, nste_um, lste_um, loaded_pairs, then s{k}_mm, f{k}_n,
    /// lsr{k} per pair column k (NaN outside the zone, as pandas reads mesh.csv).
    /// Raises ImportError when pandas is not installed.
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(export::mesh_frame(py, &self.spec)?)
    }

    /// The CLI's components.csv as a pandas DataFrame (every compliance of every pair in the
    /// zone at every position; compliances in m/N, deviations in µm).
    #[getter]
    fn components<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(export::components_frame(py, &self.spec)?)
    }

    /// The first `n` harmonics of K_mesh, NSTE and LSTE over a mesh cycle, with the torque and
    /// mesh force they belong to: the variant entry of the CLI's fourier.json (`--export
    /// fourier:n`) as a dict.
    fn fourier<'py>(&self, py: Python<'py>, n: usize) -> PyResult<Bound<'py, PyAny>> {
        Ok(export::fourier(py, &self.spec, n)?)
    }

    /// K_mesh, NSTE and LSTE on the uniform grid of one mesh cycle with the torque and mesh
    /// force: the CLI's table.csv (`--export table`) as a pandas DataFrame.
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(export::table(py, &self.spec)?)
    }

    /// Writes the output folder of `gearmesh run` for this result's input into `dir`:
    /// `format` "csv" | "parquet" | "json", figures with `plots=True`, components table up to 100,000
    /// positions unless `components=False` (above only with `components=True`), and `exports` such as ["fourier:10", "table"]. Returns the files.
    #[pyo3(signature = (dir, format="csv", plots=false, components=None, exports=Vec::new()))]
    fn save(
        &self,
        py: Python<'_>,
        dir: std::path::PathBuf,
        format: &str,
        plots: bool,
        components: Option<bool>,
        exports: Vec<String>,
    ) -> PyResult<Vec<String>> {
        Ok(export::save(
            py, &self.spec, dir, format, plots, components, exports,
        )?)
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        Ok(export::state(py, self)?)
    }

    fn __len__(&self, py: Python<'_>) -> usize {
        self.k_mesh.bind(py).len()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let s = self.summary.bind(py);
        let get = |k: &str| -> PyResult<f64> {
            Ok(match s.get_item(k)? {
                Some(v) => v.extract()?,
                None => f64::NAN,
            })
        };
        Ok(format!(
            "gearmesh.Result({} positions, K_mesh mean {:.4e} N/m, LSTE p-p {:.4} µm)",
            self.__len__(py),
            get("k_mesh_mean_n_per_m")?,
            get("lste_pp_um")?
        ))
    }
}

/// A gear pair prepared once (`PreparedPair`: fillet and coupling coefficients, beam
/// interpolants), then solved for any torque and deviations without preparing again.
#[pyclass(module = "gearmesh", name = "GearPair", frozen)]
pub struct GearPair {
    spec: InputSpec,
    analysis: Analysis,
    prepared: PreparedPair,
    deviations: PreparedDeviations,
}

impl GearPair {
    /// The prepared pair of `config`; its warnings raised as `GearmeshWarning`s when `warn`.
    fn build(py: Python<'_>, config: Option<&Bound<'_, PyAny>>, warn: bool) -> BindResult<Self> {
        let spec = config::spec(config::source(config)?)?;
        let analysis = config::analysis(&spec)?;
        let (prepared, deviations) = py.detach(|| {
            // The warm path re-solves the same grid: cache its geometry once.
            let mut prepared = analysis.prepare();
            prepared.cache_grid(analysis.sweep().positions_per_cycle);
            (
                prepared,
                PreparedDeviations::new(analysis.pair(), analysis.deviations()),
            )
        });
        let cat = py.get_type::<GearmeshWarning>();
        for w in prepared.warnings().iter().filter(|_| warn) {
            let msg =
                std::ffi::CString::new(format!("[{}] {}", w.code, w.message).replace('\0', " "))
                    .map_err(|e| BindError::Internal(e.to_string()))?;
            PyErr::warn(py, &cat, &msg, 2)?;
        }
        Ok(Self {
            spec,
            analysis,
            prepared,
            deviations,
        })
    }

    /// The spec and analysis for a new torque and/or deviations, re-validated; the pair, the
    /// settings and the sweep must be those already prepared.
    fn variant(
        &self,
        torque_nm: Option<f64>,
        deviations: Option<&Bound<'_, PyAny>>,
    ) -> BindResult<(InputSpec, Analysis, Option<PreparedDeviations>)> {
        let mut spec = match deviations.filter(|d| !d.is_none()) {
            Some(d) => config::with_deviations(&self.spec, d)?,
            None => self.spec.clone(),
        };
        if let Some(t) = torque_nm {
            spec.load.torque_nm = t;
        }
        let analysis = config::analysis(&spec)?;
        if analysis.pair() != self.analysis.pair()
            || analysis.settings() != self.analysis.settings()
            || analysis.sweep() != self.analysis.sweep()
        {
            return Err(BindError::Internal(
                "changing the torque or the deviations changed the prepared pair".into(),
            ));
        }
        let dev = (analysis.deviations() != self.analysis.deviations())
            .then(|| PreparedDeviations::new(analysis.pair(), analysis.deviations()));
        Ok((spec, analysis, dev))
    }

    fn solve_impl(
        &self,
        py: Python<'_>,
        torque_nm: Option<f64>,
        deviations: Option<&Bound<'_, PyAny>>,
    ) -> BindResult<RunResult> {
        let (spec, analysis, dev) = self.variant(torque_nm, deviations)?;
        let dev = dev.as_ref().unwrap_or(&self.deviations);
        let solved = solve::sweep(py, &analysis, &self.prepared, dev, Keep::Columns)?;
        export::result(py, &spec, &analysis, solved)
    }
}

#[pymethods]
impl GearPair {
    /// Prepares the pair of `config` (dict, TOML string, path, or None for the default case).
    #[new]
    #[pyo3(signature = (config=None))]
    fn py_new(py: Python<'_>, config: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        Ok(Self::build(py, config, true)?)
    }

    /// The geometry of the pair (mm, degrees), as in the CLI's summary.json.
    fn geometry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::json_to_py(py, &geometry_json(&self.prepared))
    }

    /// The configuration the pair was built from (a dict with the keys of the input file).
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        convert::table_to_py(py, &config::spec_table(&self.spec)?)
    }

    /// Torque on the pinion T0 (N·m) of the configuration.
    #[getter]
    fn torque_nm(&self) -> f64 {
        self.analysis.torque()
    }

    /// Number of positions of the sweep.
    #[getter]
    fn positions(&self) -> usize {
        self.analysis.sweep().len()
    }

    /// Solves the sweep reusing the prepared pair, with a new torque and/or new deviations
    /// (a dict in the input-file format of pinion.tip_relief, pinion.profile_deviation,
    /// gear.tip_relief, gear.profile_deviation and profile_error, replacing the config's
    /// deviations); both are validated as the input file is.
    #[pyo3(signature = (torque_nm=None, deviations=None))]
    fn solve(
        &self,
        py: Python<'_>,
        torque_nm: Option<f64>,
        deviations: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<RunResult> {
        Ok(self.solve_impl(py, torque_nm, deviations)?)
    }

    /// Solves the sweep at every torque of `torques` (N·m) and returns a dict of numpy arrays,
    /// one entry per torque: torque_nm, k_mesh_mean_n_per_m, k_mesh_min_n_per_m,
    /// k_mesh_max_n_per_m, lste_mean_um, lste_pp_um, nste_pp_um, multi_contact_fraction; with
    /// `full=True` also k_mesh (N/m), lste (m) and loaded_pairs of shape (torques, positions).
    #[pyo3(signature = (torques, deviations=None, full=false))]
    fn sweep_torque<'py>(
        &self,
        py: Python<'py>,
        torques: Vec<f64>,
        deviations: Option<&Bound<'py, PyAny>>,
        full: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        Ok(self.sweep_torque_impl(py, torques, deviations, full)?)
    }

    fn __repr__(&self) -> String {
        let p = self.analysis.pair().clone();
        format!(
            "gearmesh.GearPair(z = {}/{}, m = {} mm, contact ratio {:.4}, T0 = {} N·m, {} positions)",
            p.pinion.teeth,
            p.gear.teeth,
            p.module * 1e3,
            p.contact_ratio,
            self.analysis.torque(),
            self.analysis.sweep().len()
        )
    }
}

impl GearPair {
    fn sweep_torque_impl<'py>(
        &self,
        py: Python<'py>,
        torques: Vec<f64>,
        deviations: Option<&Bound<'py, PyAny>>,
        full: bool,
    ) -> BindResult<Bound<'py, PyDict>> {
        // Validate every torque before solving any.
        let mut cases = Vec::with_capacity(torques.len());
        for &t in &torques {
            cases.push(self.variant(Some(t), deviations)?);
        }
        let n = self.analysis.sweep().len();
        let mut stats: [Vec<f64>; 7] = Default::default();
        let (mut k_all, mut lste_all, mut loaded_all) = (Vec::new(), Vec::new(), Vec::new());
        for (_, analysis, dev) in &cases {
            let dev = dev.as_ref().unwrap_or(&self.deviations);
            let solved = solve::sweep(py, analysis, &self.prepared, dev, Keep::Summary { full })?;
            let s = &solved.summary;
            for (v, x) in stats.iter_mut().zip([
                s.k_mesh_mean_n_per_m,
                s.k_mesh_min_n_per_m,
                s.k_mesh_max_n_per_m,
                s.lste_mean_um,
                s.lste_pp_um,
                s.nste_pp_um,
                s.multi_contact_fraction,
            ]) {
                v.push(x);
            }
            if full {
                k_all.extend(solved.columns.k_mesh);
                lste_all.extend(solved.columns.lste);
                loaded_all.extend(solved.columns.loaded_pairs);
            }
        }
        for v in stats.iter().chain([&k_all, &lste_all]) {
            convert::check_finite("torque sweep", v)?;
        }
        let out = PyDict::new(py);
        out.set_item("torque_nm", torques.into_pyarray(py))?;
        let names = [
            "k_mesh_mean_n_per_m",
            "k_mesh_min_n_per_m",
            "k_mesh_max_n_per_m",
            "lste_mean_um",
            "lste_pp_um",
            "nste_pp_um",
            "multi_contact_fraction",
        ];
        for (name, v) in names.into_iter().zip(stats) {
            out.set_item(name, v.into_pyarray(py))?;
        }
        if full {
            let t = cases.len();
            out.set_item("k_mesh", array2(py, k_all, t, n)?)?;
            out.set_item("lste", array2(py, lste_all, t, n)?)?;
            let loaded = Array2::from_shape_vec((t, n), loaded_all)
                .map_err(|e| BindError::Internal(format!("array shape: {e}")))?;
            out.set_item("loaded_pairs", loaded.into_pyarray(py))?;
        }
        Ok(out)
    }
}

/// The built-in default case (the paper's Table 1 pair, r_int = 6 mm, T0 = 40 N·m, nonlinear
/// contact, coupling on, 360 positions) as a dict with the keys of the TOML input file.
#[pyfunction]
fn default_config(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    convert::table_to_py(py, &config::spec_table(&InputSpec::paper_table1())?)
}

/// Solves the sweep of `config` (dict, TOML string, path, or None for the default case), as
/// `gearmesh run` does; its warnings are raised as `GearmeshWarning`s unless `warn` is false
/// (`run_many` raises each distinct warning of a batch once instead).
#[pyfunction]
#[pyo3(signature = (config=None, warn=true))]
fn run<'py>(
    py: Python<'py>,
    config: Option<&Bound<'py, PyAny>>,
    warn: bool,
) -> PyResult<Bound<'py, PyAny>> {
    // A [study] or [tolerance] table is run, never ignored (study.rs).
    let spec = config::spec(config::source(config)?)?;
    if let Some(study) = study::run_if_study(py, &spec)? {
        return Ok(study.into_any());
    }
    let pair = GearPair::build(py, config, warn)?;
    Ok(Bound::new(py, pair.solve_impl(py, None, None)?)?.into_any())
}

/// Rebuilds a pickled `Result` (private: pickle's constructor, see `Result.__reduce__`).
#[pyfunction]
fn _result_from_state(state: &Bound<'_, PyDict>) -> PyResult<RunResult> {
    Ok(export::from_state(state)?)
}

/// Raises the exception that `errors.rs` maps a real engine failure of `kind` to, for the
/// tests (private): "solve" runs the engine's `solve_position` on the default pair with a zero
/// transmitted force (which the solver refuses; no valid input gets there), "input" validates
/// a negative torque.
#[pyfunction]
fn _raise_engine_error(py: Python<'_>, kind: &str) -> PyResult<()> {
    let spec = InputSpec::paper_table1();
    let e = match kind {
        "solve" => {
            let analysis = config::analysis(&spec)?;
            let prepared = analysis.prepare();
            let dev = PreparedDeviations::new(analysis.pair(), analysis.deviations());
            let sweep = *analysis.sweep();
            match py
                .detach(|| gearmesh::mesh_cycle::solve_position(&prepared, &dev, 0.0, &sweep, 7))
            {
                Err(e) => BindError::from(e),
                Ok(_) => BindError::Internal("the solver accepted a zero force".into()),
            }
        }
        "input" => {
            let mut bad = spec;
            bad.load.torque_nm = -1.0;
            match config::analysis(&bad) {
                Err(e) => e,
                Ok(_) => BindError::Internal("a negative torque was accepted".into()),
            }
        }
        other => BindError::BadValue(format!("kind: unknown error kind {other:?}")),
    };
    Err(e.into())
}

/// The native module `gearmesh._gearmesh` (re-exported by the `gearmesh` package).
#[pymodule]
fn _gearmesh(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(default_config, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(unit::import_rexs, m)?)?;
    m.add_function(wrap_pyfunction!(unit::_run_unit, m)?)?;
    m.add_function(wrap_pyfunction!(planetary::_planetary, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::dynamics_py, m)?)?;
    m.add_class::<dynamics::DynamicsResult>()?;
    m.add_function(wrap_pyfunction!(_raise_engine_error, m)?)?;
    m.add_function(wrap_pyfunction!(_result_from_state, m)?)?;
    m.add_class::<RunResult>()?;
    m.add_class::<GearPair>()?;
    m.add("GearmeshWarning", m.py().get_type::<GearmeshWarning>())?;
    m.add("__version__", VERSION)?;
    Ok(())
}
