//! Gear units from Python (issue 26): `import_rexs(path)` — the cylindrical stages of a REXS file
//! as configs (`gearmesh-rexs`, the mapping of `gearmesh import`, docs/rexs.md), each validated by
//! the engine — and `run_unit(config)` — a unit config (docs/input.md §7) solved as `gearmesh run`
//! solves it (`gearmesh_report::unit`: the same parsing, ratios and unit summary).

use std::path::{Path, PathBuf};

use gearmesh::Analysis;
use gearmesh_report::unit::{self, StageResults};
use gearmesh_rexs::toml_out::{
    planetary_file_name, planetary_toml, stage_file_name, stage_toml, unit_toml,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::config::{self, Source};
use crate::convert::{json_to_py, table_to_py};
use crate::errors::{failure, BindError, BindResult};

/// Every stage's input text of `unit`, validated, with the warnings of the import (the file's,
/// then each stage's, named by its file).
fn stage_texts(unit: &gearmesh_rexs::Unit, source: &str) -> BindResult<(Vec<String>, Vec<String>)> {
    let mut texts = Vec::new();
    let mut problems = Vec::new();
    let mut warnings: Vec<String> = unit.notes.iter().map(ToString::to_string).collect();
    for (i, s) in unit.stages.iter().enumerate() {
        let name = stage_file_name(i + 1, s);
        let text = stage_toml(unit, i + 1, source);
        if let Err(e) = Analysis::from_toml(&text) {
            problems.extend(e.problems.into_iter().map(|mut p| {
                p.key = format!("{name}: {}", p.key);
                p
            }));
        }
        warnings.extend(
            s.notes
                .iter()
                .map(|n| format!("stage {} ({name}): {n}", i + 1)),
        );
        texts.push(text);
    }
    if !problems.is_empty() {
        return Err(BindError::Input(gearmesh::InputError { problems }));
    }
    Ok((texts, warnings))
}

/// The unit config of the import: `unit.toml`'s `[unit]` with the stages inline (their
/// `[study]` left out: a unit sets each stage's torque), or None with a warning when the stages
/// are not one chain.
fn unit_table(
    unit: &gearmesh_rexs::Unit,
    source: &str,
    stages: &[toml::Table],
    warnings: &mut Vec<String>,
) -> BindResult<Option<toml::Table>> {
    let text = match unit_toml(unit, source) {
        Ok(t) => t,
        Err(m) => {
            warnings.push(format!("no unit config: {m}"));
            return Ok(None);
        }
    };
    let mut table: toml::Table = toml::from_str(&text)
        .map_err(|e| BindError::Internal(format!("the unit input does not read back: {e}")))?;
    let inline: Vec<toml::Value> = unit
        .stages
        .iter()
        .zip(stages)
        .map(|(s, t)| {
            let mut t = t.clone();
            if t.remove("study").is_some() {
                warnings.push(format!(
                    "unit: the load spectrum study of cylindrical_stage {} is not part of the unit config (run its stage config for it)",
                    s.id
                ));
            }
            t.insert("name".into(), toml::Value::String(s.name.clone()));
            toml::Value::Table(t)
        })
        .collect();
    table.insert("stage".into(), toml::Value::Array(inline));
    Ok(Some(table))
}

/// The planetary set configs of `unit` (the set files of `gearmesh import`), each validated by
/// the engine's set parser; every problem of every set at once.
fn planetary_tables(unit: &gearmesh_rexs::Unit, source: &str) -> BindResult<Vec<toml::Table>> {
    let mut problems = Vec::new();
    let mut out = Vec::new();
    for k in 1..=unit.planetary.len() {
        let text = planetary_toml(unit, k, source);
        let name = planetary_file_name(unit, k);
        match gearmesh::planetary::PlanetarySet::parse_named(&name, &text) {
            Ok(_) => out.push(
                toml::from_str::<toml::Table>(&text)
                    .map_err(|e| BindError::Internal(format!("{name} does not read back: {e}")))?,
            ),
            Err(e) => problems.extend(e),
        }
    }
    if !problems.is_empty() {
        return Err(BindError::Input(gearmesh::InputError { problems }));
    }
    Ok(out)
}

/// Imports the cylindrical and planetary stages of a REXS file (`.rexs` XML or `.rexsj` JSON,
/// REXS 1.0–1.5) as `gearmesh import` does: a dict with `stages` (one config per cylindrical
/// stage, as `gearmesh.run` takes it), `planetary` (one set config per planetary stage, as
/// `gearmesh.planetary` takes it), `warnings` (the defaults, placeholders and skipped
/// components, as strings) and `unit` (the cylindrical stages as one unit config for
/// `gearmesh.run_unit`, or None when they are not one chain). A file that cannot be imported,
/// or a stage or set the engine refuses, raises `ValueError` (every problem).
#[pyfunction]
pub fn import_rexs<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let unit = gearmesh_rexs::read_file(&path)
        .map_err(|e| BindError::BadValue(format!("import_rexs: {}: {e}", path.display())))?;
    let source = path.file_name().map_or(path.display().to_string(), |n| {
        n.to_string_lossy().into_owned()
    });
    let (texts, mut warnings) = stage_texts(&unit, &source)?;
    let tables = texts
        .iter()
        .map(|t| toml::from_str::<toml::Table>(t))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| BindError::Internal(format!("a stage input does not read back: {e}")))?;
    let sets = planetary_tables(&unit, &source)?;
    for (k, p) in unit.planetary.iter().enumerate() {
        let name = planetary_file_name(&unit, k + 1);
        warnings.extend(
            p.notes
                .iter()
                .map(|n| format!("planetary set {} ({name}): {n}", k + 1)),
        );
    }
    let unit_config = if tables.is_empty() {
        None
    } else {
        unit_table(&unit, &source, &tables, &mut warnings)?
    };
    let out = PyDict::new(py);
    let stages = PyList::empty(py);
    for t in &tables {
        stages.append(table_to_py(py, t)?)?;
    }
    out.set_item("stages", stages)?;
    let planetary = PyList::empty(py);
    for t in &sets {
        planetary.append(table_to_py(py, t)?)?;
    }
    out.set_item("planetary", planetary)?;
    out.set_item("warnings", warnings)?;
    match &unit_config {
        Some(t) => out.set_item("unit", table_to_py(py, t)?)?,
        None => out.set_item("unit", py.None())?,
    }
    Ok(out)
}

/// The unit text of a config and the folder its stage files are relative to.
fn unit_text(config: Option<&Bound<'_, PyAny>>) -> BindResult<(String, PathBuf)> {
    match config::source(config)? {
        Source::Default => Err(BindError::BadValue(
            "run_unit: needs a unit config (a dict with \"unit\" and \"stage\", TOML text or a path; docs/input.md §7)".into(),
        )),
        Source::Table(t) => Ok((
            toml::to_string(&t)
                .map_err(|e| BindError::BadValue(format!("config: cannot be written as TOML: {e}")))?,
            PathBuf::new(),
        )),
        Source::Text(s) => Ok((s, PathBuf::new())),
        Source::Path(p) => {
            let text = std::fs::read_to_string(&p).map_err(|e| BindError::Io(p.clone(), e))?;
            Ok((text, p.parent().map(Path::to_path_buf).unwrap_or_default()))
        }
    }
}

/// Solves a gear unit (a dict with `unit` and `stage`, TOML text, or a path; docs/input.md §7)
/// as `gearmesh run` does: private half of `gearmesh.run_unit`, returning the unit summary
/// (`unit_summary.json` as a dict) and every stage's config with its carried torque (and speed).
#[pyfunction]
#[pyo3(signature = (config=None))]
pub fn _run_unit<'py>(
    py: Python<'py>,
    config: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyList>)> {
    let (text, base) = unit_text(config)?;
    let loaded = unit::load_text(&text, &base).map_err(BindError::Input)?;
    let solved = py
        .detach(|| unit::solve_stages(&loaded, &mut ()))
        .map_err(failure)?;
    let results: Vec<StageResults<'_>> = solved.iter().map(StageResults::from).collect();
    let rows = unit::summary_rows(&loaded.unit, &results);
    let summary = json_to_py(py, &unit::summary_json(&loaded.unit, &rows))?;
    let stages = PyList::empty(py);
    for s in loaded.unit.stages() {
        stages.append(table_to_py(py, &config::spec_table(s.spec())?)?)?;
    }
    Ok((summary, stages))
}
