//! `gearmesh.run(file)` with a `[study]` or `[tolerance]` table: the study is run as
//! `gearmesh run` runs it (the CLI's study expansion, the engine's Monte Carlo study) and
//! returned as a dict that `gearmesh._study` wraps into `StudyResult` / `ToleranceResult`.
//! A table is never silently ignored.

use gearmesh::InputSpec;
use gearmesh::PreparedDeviations;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{BindError, BindResult};
use crate::solve::{self, Keep};
use crate::{config, export};

/// The study of `spec`, or `None` when it has neither a `[study]` nor a `[tolerance]` table.
pub fn run_if_study<'py>(
    py: Python<'py>,
    spec: &InputSpec,
) -> BindResult<Option<Bound<'py, PyDict>>> {
    match (&spec.study, &spec.tolerance) {
        (None, None) => Ok(None),
        (Some(_), Some(_)) => Err(BindError::Input(gearmesh::InputError {
            problems: vec![gearmesh::InputProblem {
                key: "tolerance".into(),
                value: String::new(),
                message: "a [tolerance] study cannot be combined with a [study]: run them from separate files".into(),
                location: None,
            }],
        })),
        (Some(_), None) => parameter_study(py, spec).map(Some),
        (None, Some(_)) => tolerance_study(py, spec).map(Some),
    }
}

/// One solve of `analysis` (interruptible, the GIL released): the Python `Result` and the
/// study's summary row come from this one run.
fn solve_spec(
    py: Python<'_>,
    spec: &InputSpec,
    analysis: &gearmesh::Analysis,
) -> BindResult<(crate::RunResult, gearmesh::Summary)> {
    let prepared = py.detach(|| analysis.prepare());
    let dev = PreparedDeviations::new(analysis.pair(), analysis.deviations());
    let solved = solve::sweep(py, analysis, &prepared, &dev, Keep::Columns)?;
    let summary = solved.summary.clone();
    Ok((export::result(py, spec, analysis, solved)?, summary))
}

/// A `[study]`: every variant as the CLI builds it, each a `Result` (one solve each), plus
/// `study_summary.csv` from the CLI's table.
fn parameter_study<'py>(py: Python<'py>, spec: &InputSpec) -> BindResult<Bound<'py, PyDict>> {
    let text = toml::to_string(&config::spec_table(spec)?)
        .map_err(|e| BindError::Internal(e.to_string()))?;
    let loaded = gearmesh_report::config::load_text(&text)?;
    let study = loaded
        .study
        .as_ref()
        .ok_or_else(|| BindError::Internal("a [study] table without a study".into()))?;
    let results = PyList::empty(py);
    let mut summaries = Vec::new();
    for v in &loaded.variants {
        let (r, summary) = solve_spec(py, &v.spec, &v.analysis)?;
        summaries.push((v.number, v.value_text(), summary));
        results.append(Py::new(py, r)?)?;
    }
    let mut csv = Vec::new();
    gearmesh_report::export::write_study_summary(
        &mut csv,
        &study.key,
        summaries.iter().map(|(variant, value, summary)| {
            gearmesh_report::export::StudySummaryRow {
                variant: *variant,
                value,
                summary,
            }
        }),
    )
    .map_err(|e| BindError::Internal(e.to_string()))?;
    let out = PyDict::new(py);
    out.set_item("kind", "study")?;
    out.set_item("key", &study.key)?;
    out.set_item(
        "values",
        loaded
            .variants
            .iter()
            .map(gearmesh_report::config::Variant::value_text)
            .collect::<Vec<_>>(),
    )?;
    out.set_item("variants", results)?;
    out.set_item("summary_csv", String::from_utf8_lossy(&csv).into_owned())?;
    Ok(out)
}

/// A `[tolerance]` study: the nominal `Result`, `tolerance.csv` and `tolerance_summary.json`,
/// through the engine's study and the CLI's table and summary.
fn tolerance_study<'py>(py: Python<'py>, spec: &InputSpec) -> BindResult<Bound<'py, PyDict>> {
    let analysis = config::analysis(spec)?;
    let study = analysis
        .tolerance()
        .cloned()
        .ok_or_else(|| BindError::Internal("a [tolerance] table without a study".into()))?;
    let (nominal, _) = solve_spec(py, spec, &analysis)?;
    let prepared = py.detach(|| analysis.prepare());
    // The engine's study (every sample through the sweep driver), as the CLI runs it.
    let result =
        py.detach(|| gearmesh::monte_carlo::run_study(&analysis, &prepared, &study, true))?;
    let mut csv = Vec::new();
    gearmesh_report::table::write_all(
        &mut csv,
        gearmesh_report::table::TableFormat::Csv,
        gearmesh_report::export::ToleranceTable::new(&study),
        &result.samples,
    )
    .map_err(|e| BindError::Internal(e.to_string()))?;
    let summary = gearmesh_report::tolerance::summary_json(&analysis, &study, &result);
    let out = PyDict::new(py);
    out.set_item("kind", "tolerance")?;
    out.set_item("nominal", Py::new(py, nominal)?)?;
    out.set_item("samples_csv", String::from_utf8_lossy(&csv).into_owned())?;
    out.set_item("summary", crate::convert::json_to_py(py, &summary)?)?;
    Ok(out)
}
