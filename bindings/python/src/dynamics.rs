//! `gearmesh.dynamics(config, speed_rpm=None)`: the engine's dynamic mesh model driven by the
//! run's own excitation, as `gearmesh run` with a `[dynamics]` table computes it, returned as
//! numpy arrays (one entry per speed, and the time history of one speed).

use gearmesh::dynamics::spec::Speeds;
use gearmesh::dynamics::{self, DynamicsSpec, Start};
use gearmesh_report::dynamics_out::{self, ExcitationSamples};
use gearmesh_report::signatures_out::{SidebandSet, SidebandTable, SpectraTable, SpeedPair};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::config;
use crate::convert;
use crate::errors::{BindError, BindResult};

/// Speeds solved per stretch without the GIL (a few ms each at running speeds).
const SPEEDS_PER_CHUNK: usize = 8;

/// The result of a dynamic run: per-speed arrays (shape (S,)), the time history of the speed
/// `history_speed_rpm` (shape (T,)), SI units unless the name says otherwise.
#[pyclass(module = "gearmesh", name = "Dynamics", frozen)]
pub struct DynamicsResult {
    /// Pinion speeds (rpm).
    #[pyo3(get)]
    speed_rpm: Py<PyArray1<f64>>,
    /// Mesh frequency f_m = z_p n/60 (Hz).
    #[pyo3(get)]
    mesh_frequency_hz: Py<PyArray1<f64>>,
    /// Dynamic factor max F_m / F.
    #[pyo3(get)]
    dynamic_factor: Py<PyArray1<f64>>,
    /// ISO 6336-1 method B K_v at the same speeds.
    #[pyo3(get)]
    iso_kv: Py<PyArray1<f64>>,
    /// Mean DTE (µm).
    #[pyo3(get)]
    dte_mean_um: Py<PyArray1<f64>>,
    /// Peak-to-peak DTE (µm).
    #[pyo3(get)]
    dte_pp_um: Py<PyArray1<f64>>,
    /// RMS of the DTE about its mean (µm).
    #[pyo3(get)]
    dte_rms_um: Py<PyArray1<f64>>,
    /// Fraction of the record without drive-side contact.
    #[pyo3(get)]
    contact_loss_fraction: Py<PyArray1<f64>>,
    /// Whether each speed reached the steady state.
    #[pyo3(get)]
    steady: Vec<bool>,
    /// The speed of the time history (rpm).
    #[pyo3(get)]
    history_speed_rpm: f64,
    /// FM0, FM4, NA4 of each speed's DTE (NaN where the residual is numerically zero).
    #[pyo3(get)]
    fm0: Py<PyArray1<f64>>,
    /// FM4 = kurtosis of the DTE's difference signal.
    #[pyo3(get)]
    fm4: Py<PyArray1<f64>>,
    /// NA4 = kurtosis of the DTE's residual signal.
    #[pyo3(get)]
    na4: Py<PyArray1<f64>>,
    /// Pinion-rate sidebands of f_m over the amplitude at f_m.
    #[pyo3(get)]
    sideband_level_pinion: Py<PyArray1<f64>>,
    /// Gear-rate sidebands of f_m over the amplitude at f_m.
    #[pyo3(get)]
    sideband_level_gear: Py<PyArray1<f64>>,
    /// Time (s), shape (T,).
    #[pyo3(get)]
    time_s: Py<PyArray1<f64>>,
    /// Dynamic transmission error (µm), shape (T,).
    #[pyo3(get)]
    dte_um: Py<PyArray1<f64>>,
    /// Quasi-static LSTE at the same angles (µm), shape (T,).
    #[pyo3(get)]
    lste_um: Py<PyArray1<f64>>,
    /// Dynamic mesh force (N), shape (T,).
    #[pyo3(get)]
    mesh_force_n: Py<PyArray1<f64>>,
    /// The DTE's residual signal (µm), shape (T,).
    #[pyo3(get)]
    dte_residual_um: Py<PyArray1<f64>>,
    /// The DTE's difference signal (µm), shape (T,).
    #[pyo3(get)]
    dte_difference_um: Py<PyArray1<f64>>,
    /// Every speed's result (spectra and sidebands for the DataFrames).
    results: Vec<dynamics::SpeedResult>,
    /// The bearing model is on.
    bearings: bool,
    /// Contact state: 1 drive side, 0 separated, −1 back side, shape (T,), int8.
    #[pyo3(get)]
    contact: Py<PyArray1<i8>>,
    /// Model, natural frequencies, resonance speeds and ISO 6336-1 facts (a dict).
    #[pyo3(get)]
    summary: Py<PyDict>,
}

#[pymethods]
impl DynamicsResult {
    /// Every speed's order spectra as a pandas DataFrame indexed by (speed_rpm, order): the
    /// columns of `dynamics_spectra.csv` (amplitudes in µm and N, phases in degrees).
    fn spectra<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let def = SpectraTable {
            bearings: self.bearings,
            healthy: false,
        };
        let pairs: Vec<SpeedPair> = self
            .results
            .iter()
            .map(|run| SpeedPair { run, healthy: None })
            .collect();
        let df = crate::export::rows_frame(py, &def, &pairs, "Dynamics.spectra")?;
        df.call_method1("set_index", (vec!["speed_rpm", "order"],))
    }

    /// Every speed's sidebands f_m ± k f_r of both shafts as a pandas DataFrame indexed by
    /// (speed_rpm, shaft, mesh_harmonic, sideband): the columns of `dynamics_sidebands.csv`.
    fn sidebands<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let def = SidebandTable {
            dynamic: true,
            healthy: false,
        };
        let sets: Vec<SidebandSet> = self
            .results
            .iter()
            .filter_map(|r| {
                Some(SidebandSet {
                    speed_rpm: Some(r.speed_rpm),
                    run: &r.spectra.as_ref()?.dte,
                    healthy: None,
                })
            })
            .collect();
        let df = crate::export::rows_frame(py, &def, &sets, "Dynamics.sidebands")?;
        df.call_method1(
            "set_index",
            (vec!["speed_rpm", "shaft", "mesh_harmonic", "sideband"],),
        )
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let s = self.summary.bind(py);
        let f: f64 = match s.get_item("mesh_mode_frequency_hz")? {
            Some(v) => v.extract()?,
            None => f64::NAN,
        };
        Ok(format!(
            "gearmesh.Dynamics({} speeds, mesh mode {:.1} Hz)",
            self.steady.len(),
            f
        ))
    }
}

fn speeds_spec(speed_rpm: &Bound<'_, PyAny>) -> BindResult<Speeds> {
    if let Ok(v) = speed_rpm.extract::<f64>() {
        return Ok(Speeds::One(v));
    }
    speed_rpm
        .extract::<Vec<f64>>()
        .map(Speeds::Many)
        .map_err(|_| {
            BindError::BadValue(
                "speed_rpm: expected a number or a sequence of numbers (rpm)".to_string(),
            )
        })
}

/// The input of `config` with `speed_rpm` (when given) in its `[dynamics]` table, which is
/// supplied with its defaults when the config has none.
fn spec_with_speeds(
    config: Option<&Bound<'_, PyAny>>,
    speed_rpm: Option<&Bound<'_, PyAny>>,
) -> BindResult<gearmesh::InputSpec> {
    let mut spec = config::spec(config::source(config)?)?;
    if let Some(s) = speed_rpm.filter(|s| !s.is_none()) {
        let speeds = speeds_spec(s)?;
        let mut d = match spec.dynamics.take() {
            Some(d) => d,
            None => toml::Value::Table(toml::Table::new())
                .try_into::<DynamicsSpec>()
                .map_err(|e| BindError::Internal(format!("default [dynamics]: {e}")))?,
        };
        d.speed_rpm = Some(speeds);
        spec.dynamics = Some(d);
    }
    Ok(spec)
}

/// The run's excitation (one sweep through the driver) and the model, as `gearmesh run`
/// prepares them ([`dynamics_out::prepare`]), without the GIL.
fn prepare(
    py: Python<'_>,
    analysis: &gearmesh::Analysis,
    cfg: gearmesh::DynamicsConfig,
) -> BindResult<dynamics_out::Prepared> {
    py.detach(|| -> BindResult<_> {
        let mut samples = ExcitationSamples::new(analysis);
        analysis
            .driver()
            .parallel(true)
            .run(&mut |p: &gearmesh::SweepPoint| samples.push(p))?;
        dynamics_out::prepare(analysis, cfg, samples).map_err(crate::errors::failure)
    })
}

/// Every speed, in chunks without the GIL; between chunks Ctrl-C raises KeyboardInterrupt.
fn solve_speeds(
    py: Python<'_>,
    p: &dynamics_out::Prepared,
) -> BindResult<Vec<dynamics::SpeedResult>> {
    let (cfg, ex) = (&p.config, &p.excitation);
    let mut results: Vec<dynamics::SpeedResult> = Vec::with_capacity(cfg.speeds_rpm.len());
    let mut state: Option<dynamics::State> = None;
    for (c, speeds) in cfg.speeds_rpm.chunks(SPEEDS_PER_CHUNK).enumerate() {
        let base = c * SPEEDS_PER_CHUNK;
        let keep: Vec<usize> = cfg
            .history_indices
            .iter()
            .filter_map(|&i| i.checked_sub(base).filter(|&j| j < speeds.len()))
            .collect();
        let part = py.detach(|| -> BindResult<Vec<dynamics::SpeedResult>> {
            let internal = |e: dynamics::DynamicsError| BindError::Internal(e.to_string());
            match cfg.start {
                Start::Static => {
                    dynamics::sweep(ex, &cfg.model, &cfg.settings, speeds, Start::Static, &keep)
                        .map_err(internal)
                }
                Start::Continuation => {
                    let mut out = Vec::with_capacity(speeds.len());
                    for (i, &s) in speeds.iter().enumerate() {
                        let (r, end) = dynamics::simulate(
                            ex,
                            &cfg.model,
                            &cfg.settings,
                            s,
                            state,
                            keep.contains(&i),
                        )
                        .map_err(internal)?;
                        out.push(r);
                        state = Some(end);
                    }
                    Ok(out)
                }
            }
        })?;
        results.extend(part);
        py.check_signals()?;
    }
    Ok(results)
}

fn run(
    py: Python<'_>,
    config: Option<&Bound<'_, PyAny>>,
    speed_rpm: Option<&Bound<'_, PyAny>>,
) -> BindResult<DynamicsResult> {
    let spec = spec_with_speeds(config, speed_rpm)?;
    let Some(dspec) = spec.dynamics.clone() else {
        return Err(BindError::BadValue(
            "dynamics: the config has no [dynamics] table; add one or pass speed_rpm=".into(),
        ));
    };
    let analysis = config::analysis(&spec)?;
    let prepared = prepare(py, &analysis, dspec.resolve(&analysis)?)?;
    let results = solve_speeds(py, &prepared)?;
    let dynamics_out::Prepared {
        config: cfg,
        modal,
        iso,
        ..
    } = prepared;
    let col =
        |f: &dyn Fn(&dynamics::SpeedResult) -> f64| -> Vec<f64> { results.iter().map(f).collect() };
    let hist = results[cfg.history_index]
        .history
        .clone()
        .unwrap_or_default();
    let internal = |e: serde_json::Error| BindError::Internal(format!("summary: {e}"));
    let um = |v: &[f64]| -> Vec<f64> { v.iter().map(|x| x * 1e6).collect() };
    let mut speeds = serde_json::to_value(&results).map_err(internal)?;
    if let Some(list) = speeds.as_array_mut() {
        for (v, r) in list.iter_mut().zip(&results) {
            if let Some(o) = v.as_object_mut() {
                let c = gearmesh_report::signatures_out::indicators_json(&r.dte_condition);
                o.insert("dte_condition".into(), c);
            }
        }
    }
    let summary = serde_json::json!({
        "model": cfg.model,
        "settings": cfg.settings,
        "start": cfg.start,
        "equivalent_mass_kg": modal.equivalent_mass_kg,
        "k_mean_n_per_m": modal.k_mean_n_per_m,
        "mesh_damping_n_s_per_m": modal.mesh_damping_n_s_per_m,
        "natural_frequencies_hz": modal.natural_frequencies_hz,
        "mesh_mode_frequency_hz": modal.mesh_mode_frequency_hz,
        "resonance_speeds": serde_json::to_value(&modal.resonance_speeds).map_err(internal)?,
        "mode_resonance_speeds_rpm": modal.mode_resonance_speeds_rpm,
        "iso6336_method_b": serde_json::to_value(iso).map_err(internal)?,
        "speeds": speeds,
    });
    let summary = convert::json_to_py(py, &summary)?
        .cast_into::<PyDict>()
        .map_err(PyErr::from)?;
    let arr = |v: Vec<f64>| v.into_pyarray(py).unbind();
    Ok(DynamicsResult {
        speed_rpm: arr(col(&|r| r.speed_rpm)),
        mesh_frequency_hz: arr(col(&|r| r.mesh_frequency_hz)),
        dynamic_factor: arr(col(&|r| r.dynamic_factor)),
        iso_kv: arr(col(&|r| iso.kv(r.speed_rpm))),
        dte_mean_um: arr(col(&|r| r.dte_mean_um)),
        dte_pp_um: arr(col(&|r| r.dte_pp_um)),
        dte_rms_um: arr(col(&|r| r.dte_rms_um)),
        contact_loss_fraction: arr(col(&|r| r.contact_loss_fraction)),
        steady: results.iter().map(|r| r.steady).collect(),
        history_speed_rpm: results[cfg.history_index].speed_rpm,
        fm0: arr(col(&|r| r.dte_condition.fm0.unwrap_or(f64::NAN))),
        fm4: arr(col(&|r| r.dte_condition.fm4.unwrap_or(f64::NAN))),
        na4: arr(col(&|r| r.dte_condition.na4.unwrap_or(f64::NAN))),
        sideband_level_pinion: arr(col(&|r| {
            r.dte_condition.sideband_level_pinion.unwrap_or(f64::NAN)
        })),
        sideband_level_gear: arr(col(&|r| {
            r.dte_condition.sideband_level_gear.unwrap_or(f64::NAN)
        })),
        time_s: arr(hist.time_s),
        dte_um: arr(um(&hist.dte)),
        lste_um: arr(um(&hist.quasi_static)),
        mesh_force_n: arr(hist.force),
        dte_residual_um: arr(um(&hist.dte_residual)),
        dte_difference_um: arr(um(&hist.dte_difference)),
        bearings: cfg.model.bearings.is_some(),
        contact: hist
            .contact
            .iter()
            .map(|c| c.code())
            .collect::<Vec<i8>>()
            .into_pyarray(py)
            .unbind(),
        summary: summary.unbind(),
        results,
    })
}

/// The dynamic mesh model of `config` (dict, TOML string, path, or None for the default case)
/// over its `[dynamics]` speeds, or over `speed_rpm` (a number or a sequence, rpm) which replaces
/// them (and supplies a `[dynamics]` table with its defaults when the config has none).
#[pyfunction]
#[pyo3(name = "dynamics", signature = (config=None, speed_rpm=None))]
pub fn dynamics_py(
    py: Python<'_>,
    config: Option<&Bound<'_, PyAny>>,
    speed_rpm: Option<&Bound<'_, PyAny>>,
) -> PyResult<DynamicsResult> {
    Ok(run(py, config, speed_rpm)?)
}
