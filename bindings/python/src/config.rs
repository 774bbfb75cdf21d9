//! Reading a configuration given as a dict, a TOML string or a path, exactly as the CLI reads a
//! file: the text goes through `gearmesh::spec::parse_toml` (syntax, types, unknown keys with the
//! nearest-key suggestion) and then `Analysis::try_from` (every range check).

use std::path::PathBuf;

use gearmesh::spec::parse_toml;
use gearmesh::{Analysis, InputError, InputSpec};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::convert::dict_to_table;
use crate::errors::{BindError, BindResult};

/// Where a configuration came from.
pub enum Source {
    /// The built-in default (`InputSpec::paper_table1()`).
    Default,
    /// A Python dict, already converted.
    Table(toml::Table),
    /// TOML text.
    Text(String),
    /// A file.
    Path(PathBuf),
}

/// Classifies a Python config: `None` → default; dict → table; `os.PathLike` → path; str →
/// path when it names an existing file or looks like a single path (no newline, `=` or `[`),
/// TOML text otherwise.
pub fn source(obj: Option<&Bound<'_, PyAny>>) -> BindResult<Source> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Source::Default);
    };
    if obj.is_instance_of::<PyDict>() {
        return Ok(Source::Table(dict_to_table(obj, "")?));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        let s = s.to_string();
        let path = PathBuf::from(&s);
        let looks_like_text =
            s.trim().is_empty() || s.contains('\n') || s.contains('=') || s.contains('[');
        return Ok(if path.is_file() || !looks_like_text {
            Source::Path(path)
        } else {
            Source::Text(s)
        });
    }
    if obj.hasattr("__fspath__")? {
        let path: PathBuf = obj.extract()?;
        return Ok(Source::Path(path));
    }
    Err(BindError::BadValue(format!(
        "config: expected a dict, a TOML string, a path or None (got a value of Python type {})",
        obj.get_type().name()?
    )))
}

/// Drops the line/column of every problem: they would point into TOML text generated from a
/// dict, which the user never saw.
fn without_locations(mut e: InputError) -> InputError {
    for p in &mut e.problems {
        p.location = None;
    }
    e
}

/// Parses a TOML table built from a dict (through its text, so every check of the CLI applies).
pub fn parse_table(table: &toml::Table) -> BindResult<InputSpec> {
    let text = toml::to_string(table)
        .map_err(|e| BindError::BadValue(format!("config: cannot be written as TOML: {e}")))?;
    parse_toml(&text).map_err(|e| BindError::Input(without_locations(e)))
}

/// The input spec of a source.
pub fn spec(src: Source) -> BindResult<InputSpec> {
    match src {
        Source::Default => Ok(InputSpec::paper_table1()),
        Source::Table(t) => parse_table(&t),
        Source::Text(s) => Ok(parse_toml(&s)?),
        Source::Path(p) => {
            let text = std::fs::read_to_string(&p).map_err(|e| BindError::Io(p.clone(), e))?;
            Ok(parse_toml(&text)?)
        }
    }
}

/// The spec as a TOML table (the keys of the input file; absent optional keys omitted).
pub fn spec_table(spec: &InputSpec) -> BindResult<toml::Table> {
    toml::Table::try_from(spec)
        .map_err(|e| BindError::Internal(format!("input spec cannot be written as TOML: {e}")))
}

/// Validates a spec.
pub fn analysis(spec: &InputSpec) -> BindResult<Analysis> {
    Ok(Analysis::try_from(spec)?)
}

/// The deviation keys `solve(deviations=...)` takes (the input-file format of these tables).
pub const DEVIATION_KEYS: &str = "pinion.tip_relief, pinion.profile_deviation, gear.tip_relief, \
     gear.profile_deviation, profile_error";

/// A spec whose deviations are replaced by `deviations` (a dict in the input-file format:
/// `{"pinion": {"tip_relief": {...}}, "gear": {...}, "profile_error": {"harmonics": [...]}}`;
/// deviations not given are removed), re-validated from scratch.
pub fn with_deviations(spec: &InputSpec, deviations: &Bound<'_, PyAny>) -> BindResult<InputSpec> {
    let dev = dict_to_table(deviations, "deviations")?;
    let mut table = spec_table(spec)?;
    for gear in ["pinion", "gear"] {
        if let Some(toml::Value::Table(g)) = table.get_mut(gear) {
            g.remove("tip_relief");
            g.remove("profile_deviation");
        }
    }
    table.remove("profile_error");
    for (k, v) in dev {
        match (k.as_str(), v) {
            ("profile_error", v) => {
                table.insert(k, v);
            }
            (gear @ ("pinion" | "gear"), toml::Value::Table(sub)) => {
                for (sk, sv) in sub {
                    if sk != "tip_relief" && sk != "profile_deviation" {
                        return Err(BindError::BadValue(format!(
                            "deviations.{gear}.{sk}: not a deviation key (the deviation keys are \
                             {DEVIATION_KEYS})"
                        )));
                    }
                    let entry = table
                        .entry(gear)
                        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                    if let toml::Value::Table(g) = entry {
                        g.insert(sk, sv);
                    }
                }
            }
            (gear @ ("pinion" | "gear"), _) => {
                return Err(BindError::BadValue(format!(
                    "deviations.{gear}: expected a dict such as {{\"tip_relief\": {{...}}}}"
                )))
            }
            (other, _) => {
                return Err(BindError::BadValue(format!(
                    "deviations.{other}: not a deviation key (the deviation keys are \
                     {DEVIATION_KEYS})"
                )))
            }
        }
    }
    parse_table(&table)
}
