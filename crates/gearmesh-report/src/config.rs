//! Loading an input file and its optional `[study]`: one validated [`Variant`] per study value
//! (or the single input when there is no study), every problem of every variant reported at once.
//!
//! The study syntax:
//! ```toml
//! [study]
//! key = "load.torque_nm"       # any dotted input key of `gearmesh::keys::KEYS`
//! values = [20, 40, 80, 120]   # 1 to 16 values, each replacing that key in the file
//! ```
//! Several keys can be varied together, each variant writing its one value into every key (the
//! tip relief of pinion and gear, say):
//! ```toml
//! [study]
//! keys = ["pinion.tip_relief.amplitude_um", "gear.tip_relief.amplitude_um"]
//! values = [0, 6, 12, 18]
//! ```
//! A study has either `key` or `keys`; with `keys`, [`Study::key`] (the name in the output
//! files and figure legends) is `pinion+gear.REST` when the keys are the same key of both gears,
//! else the keys joined by `+` ([`study_name`]).
//!
//! Each value is written into the parsed TOML table at `key` (creating the tables on the way,
//! e.g. `[pinion.tip_relief]`) before the table is deserialised and validated, so a study value
//! is checked exactly as if it had been written in the file.

use std::path::Path;

use gearmesh::InputProblem;
use gearmesh::{Analysis, InputError, InputSpec};

use crate::Failure;

/// Most variants one study may have (figures stay readable, colours stay distinct).
pub const MAX_VARIANTS: usize = 16;

/// The `[study]` table: the key (or keys varied together) and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// Dotted input key, e.g. `load.torque_nm`; with `keys`, [`study_name`] of them.
    pub key: String,
    /// Every key a value is written into (one with `key`, several with `keys`).
    pub keys: Vec<String>,
    /// The values, in order.
    pub values: Vec<toml::Value>,
}

/// One case to solve: the input with the study value applied, validated.
#[derive(Debug, Clone)]
pub struct Variant {
    /// 1-based variant number (1 without a study).
    pub number: usize,
    /// The study value of this variant (None without a study).
    pub value: Option<toml::Value>,
    /// The input of this variant.
    pub spec: InputSpec,
    /// The validated analysis.
    pub analysis: Analysis,
}

impl Variant {
    /// The study value as written in TOML (`20`, `"linear"`, `true`), or "" without a study.
    pub fn value_text(&self) -> String {
        self.value.as_ref().map(value_text).unwrap_or_default()
    }
}

/// A TOML value as it would be written (`20`, `0.5`, `"linear"`, `true`).
pub fn value_text(v: &toml::Value) -> String {
    v.to_string()
}

/// A loaded input: the text (if from a file), the study (if any) and the variants.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The parsed input file (for a study, the file as written, before any value is applied).
    pub base: InputSpec,
    /// The study, if the file declares one.
    pub study: Option<Study>,
    /// The variants, in study order (exactly one without a study).
    pub variants: Vec<Variant>,
}

/// Loads `config`, or the built-in default (the paper's Table 1 case) when None.
pub fn load(config: Option<&Path>) -> Result<Loaded, Failure> {
    match config {
        None => {
            let spec = InputSpec::paper_table1();
            let analysis = Analysis::try_from(&spec)?;
            Ok(Loaded {
                base: spec.clone(),
                study: None,
                variants: vec![Variant {
                    number: 1,
                    value: None,
                    spec,
                    analysis,
                }],
            })
        }
        Some(path) => Ok(load_text(&read_input(path)?)?),
    }
}

/// Reads the input file; a missing file, a folder, an unreadable file or one that is not UTF-8
/// is invalid input (exit 2), with the reason.
pub fn read_input(path: &Path) -> Result<String, Failure> {
    let shown = path.display().to_string();
    read_text(path).map_err(|why| Failure::input("input file", &shown, why))
}

/// Reads an input file as [`read_input`] does; the error is the reason alone (for the stage
/// files of a unit, named by their stage).
pub fn read_text(path: &Path) -> Result<String, String> {
    let bad = |why: String| why;
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(bad("cannot read input file: no such file".into()))
        }
        Err(e) => return Err(bad(format!("cannot read input file: {e}"))),
    };
    if meta.is_dir() {
        return Err(bad(
            "cannot read input file: it is a folder; give a TOML file (e.g. `gearmesh example > pair.toml`)".into(),
        ));
    }
    let max = gearmesh::spec::MAX_INPUT_BYTES;
    if meta.len() > max as u64 {
        return Err(bad(format!(
            "cannot read input file: {} bytes is larger than the largest input gearmesh reads, {max} bytes (8 MiB; a real input is a few kB)",
            meta.len()
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| bad(format!("cannot read input file: {e}")))?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        bad(format!(
            "cannot read input file: not UTF-8 text (invalid byte at offset {at}, line {line}); TOML files are UTF-8: re-save it as UTF-8"
        ))
    })
}

fn problem(key: &str, value: String, message: String, text: &str) -> InputProblem {
    let location = locate(text, key);
    InputProblem {
        key: key.into(),
        value,
        message,
        location,
    }
}

/// Line and column (1-based) of the line assigning the last component of `key`, best effort.
fn locate(text: &str, key: &str) -> Option<(usize, usize)> {
    let last = key.rsplit('.').next()?;
    for (n, line) in text.lines().enumerate() {
        let t = line.trim_start();
        if let Some(rest) = t.strip_prefix(last) {
            if rest.trim_start().starts_with('=') {
                return Some((n + 1, line.len() - t.len() + 1));
            }
        }
    }
    None
}

/// Tables that run once per run, for the first variant of a study: their keys cannot be studied.
const ONCE_PER_RUN: [&str; 2] = ["tolerance.", "dynamics."];

/// Parses and validates the `[study]` table against the known keys.
pub fn parse_study(table: &toml::Table, text: &str) -> Result<Study, Vec<InputProblem>> {
    let mut problems = Vec::new();
    unknown_study_keys(table, text, &mut problems);
    let keys = study_keys(table, text, &mut problems);
    let values = study_values(table, text, &mut problems);
    match (keys, values) {
        (Some(keys), Some(values)) if problems.is_empty() => Ok(Study {
            key: study_name(&keys),
            keys,
            values,
        }),
        _ => Err(problems),
    }
}

/// Every key of the `[study]` table that is not `key`, `keys` or `values`.
fn unknown_study_keys(table: &toml::Table, text: &str, problems: &mut Vec<InputProblem>) {
    for k in table.keys() {
        if k != "key" && k != "keys" && k != "values" {
            let hint = if gearmesh::keys::edit_distance(k, "values")
                <= gearmesh::keys::edit_distance(k, "key")
            {
                "values"
            } else {
                "key"
            };
            problems.push(problem(
                &format!("study.{k}"),
                String::new(),
                format!("unknown key (did you mean `study.{hint}`?); a study has `key` (or `keys`) and `values`"),
                text,
            ));
        }
    }
}

/// The dotted input key `v` of `study.key` (or an entry of `study.keys`), if it is one a study
/// can vary.
fn study_key(
    name: &str,
    v: &toml::Value,
    text: &str,
    problems: &mut Vec<InputProblem>,
) -> Option<String> {
    let known = gearmesh::keys::known_keys();
    match v {
        toml::Value::String(k) if ONCE_PER_RUN.iter().any(|t| k.starts_with(t)) => {
            problems.push(problem(
                name,
                format!("{k:?}"),
                format!(
                    "cannot be varied by a study: the [{}] table runs once per run, for the first variant; vary it in separate runs",
                    k.split('.').next().unwrap_or_default()
                ),
                text,
            ));
            None
        }
        toml::Value::String(k) if known.iter().any(|kk| kk == k) => Some(k.clone()),
        toml::Value::String(k) if known.iter().any(|kk| kk.starts_with(&format!("{k}."))) => {
            let examples: Vec<&str> = known
                .iter()
                .filter(|kk| kk.starts_with(&format!("{k}.")))
                .take(3)
                .map(String::as_str)
                .collect();
            problems.push(problem(
                name,
                format!("{k:?}"),
                format!(
                    "names a table, not a key: give one of its keys, e.g. {}",
                    examples.join(", ")
                ),
                text,
            ));
            None
        }
        toml::Value::String(k) => {
            let hint = gearmesh::keys::nearest_key(k)
                .map(|n| format!(" (did you mean `{n}`?)"))
                .unwrap_or_default();
            problems.push(problem(
                name,
                format!("{k:?}"),
                format!("is not a known input key{hint}; see `gearmesh example` for every key"),
                text,
            ));
            None
        }
        v => {
            problems.push(problem(
                name,
                value_text(v),
                "must be a string naming a dotted input key, e.g. \"load.torque_nm\"".into(),
                text,
            ));
            None
        }
    }
}

/// `study.key` or `study.keys`: the keys the study writes its values into.
fn study_keys(
    table: &toml::Table,
    text: &str,
    problems: &mut Vec<InputProblem>,
) -> Option<Vec<String>> {
    match (table.get("key"), table.get("keys")) {
        (None, None) => {
            problems.push(problem(
                "study.key",
                String::new(),
                "is required (the dotted input key to vary, e.g. \"load.torque_nm\", or `keys = [...]` for several keys varied together)".into(),
                text,
            ));
            None
        }
        (Some(_), Some(_)) => {
            problems.push(problem(
                "study.keys",
                String::new(),
                "cannot be given together with `study.key`: use one of them".into(),
                text,
            ));
            None
        }
        (Some(v), None) => study_key("study.key", v, text, problems).map(|k| vec![k]),
        (None, Some(toml::Value::Array(a))) if !a.is_empty() => {
            let ks: Vec<Option<String>> = a
                .iter()
                .enumerate()
                .map(|(i, v)| study_key(&format!("study.keys[{i}]"), v, text, problems))
                .collect();
            let ks: Option<Vec<String>> = ks.into_iter().collect();
            match ks {
                Some(ks) if (1..ks.len()).any(|i| ks[..i].contains(&ks[i])) => {
                    problems.push(problem(
                        "study.keys",
                        format!("{ks:?}"),
                        "names a key twice".into(),
                        text,
                    ));
                    None
                }
                ks => ks,
            }
        }
        (None, Some(v)) => {
            problems.push(problem(
                "study.keys",
                value_text(v),
                "must be a non-empty list of dotted input keys, e.g. [\"pinion.tip_relief.amplitude_um\", \"gear.tip_relief.amplitude_um\"]".into(),
                text,
            ));
            None
        }
    }
}

/// `study.values`: 1 to [`MAX_VARIANTS`] values.
fn study_values(
    table: &toml::Table,
    text: &str,
    problems: &mut Vec<InputProblem>,
) -> Option<Vec<toml::Value>> {
    match table.get("values") {
        None => {
            problems.push(problem(
                "study.values",
                String::new(),
                "is required (a list of values for the key, e.g. [20, 40, 80])".into(),
                text,
            ));
            None
        }
        Some(toml::Value::Array(a)) if (1..=MAX_VARIANTS).contains(&a.len()) => Some(a.clone()),
        Some(toml::Value::Array(a)) => {
            problems.push(problem(
                "study.values",
                format!("{} values", a.len()),
                format!("must hold 1 to {MAX_VARIANTS} values"),
                text,
            ));
            None
        }
        Some(v) => {
            problems.push(problem(
                "study.values",
                value_text(v),
                "must be a list of values, e.g. [20, 40, 80]".into(),
                text,
            ));
            None
        }
    }
}

/// The name of a study of `keys`: the key itself; `pinion+gear.REST` for the same key of both
/// gears; otherwise the keys joined by `+`.
pub fn study_name(keys: &[String]) -> String {
    if let [a, b] = keys {
        let rest = |k: &str, g: &str| k.strip_prefix(g).map(str::to_string);
        let same = rest(a, "pinion.")
            .zip(rest(b, "gear."))
            .or_else(|| rest(a, "gear.").zip(rest(b, "pinion.")));
        if let Some((x, y)) = same {
            if x == y {
                return format!("pinion+gear.{x}");
            }
        }
    }
    keys.join("+")
}

/// True when `key` holds an integer in the input (teeth, positions): integer study values stay
/// integers there and become floats everywhere else (so `values = [20, 40]` works for torque).
fn is_integer_key(key: &str) -> bool {
    // The key table's types (keys not in the default input too: model.slices, tolerance.samples).
    gearmesh::keys::expected_type(key) == Some(gearmesh::keys::Expected::Integer)
}

/// Writes `value` at dotted `key` in `table`, creating tables on the way.
pub fn set_path(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    let (last, tables) = parts.split_last().ok_or("empty key")?;
    let mut t = table;
    for p in tables {
        let entry = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = entry
            .as_table_mut()
            .ok_or_else(|| format!("`{p}` is not a table in the input file"))?;
    }
    t.insert(last.to_string(), value);
    Ok(())
}

/// The input of one study variant: `base` with `key = value` applied for every key of `keys`.
pub fn apply(
    base: &toml::Table,
    keys: &[String],
    value: &toml::Value,
) -> Result<InputSpec, String> {
    let mut table = base.clone();
    table.remove("study");
    for key in keys {
        let value = match value {
            toml::Value::Integer(i) if !is_integer_key(key) => toml::Value::Float(*i as f64),
            v => v.clone(),
        };
        set_path(&mut table, key, value)?;
    }
    toml::Value::Table(table)
        .try_into::<InputSpec>()
        .map_err(|e| e.message().trim().to_string())
}

/// Parses and validates input text and its study.
pub fn load_text(text: &str) -> Result<Loaded, InputError> {
    let base = gearmesh::parse_toml(text)?;
    let Some(study_table) = &base.study else {
        let analysis = Analysis::try_from(&base)?;
        return Ok(Loaded {
            base: base.clone(),
            study: None,
            variants: vec![Variant {
                number: 1,
                value: None,
                spec: base,
                analysis,
            }],
        });
    };
    let study = parse_study(study_table, text).map_err(|problems| InputError { problems })?;
    // parse_toml succeeded, so the text is a valid TOML table.
    let table: toml::Table = toml::from_str(text).map_err(|_| InputError {
        problems: Vec::new(),
    })?;
    let mut per_variant: Vec<Vec<InputProblem>> = Vec::new();
    let mut variants = Vec::new();
    for (i, value) in study.values.iter().enumerate() {
        let result = apply(&table, &study.keys, value)
            .map_err(|message| {
                vec![problem(
                    &format!("study.values[{i}]"),
                    value_text(value),
                    format!("cannot be used for `{}`: {message}", study.key),
                    text,
                )]
            })
            .and_then(|spec| match Analysis::try_from(&spec) {
                Ok(analysis) => Ok((spec, analysis)),
                Err(e) => Err(e.problems),
            });
        match result {
            Ok((spec, analysis)) => {
                per_variant.push(Vec::new());
                variants.push(Variant {
                    number: i + 1,
                    value: Some(value.clone()),
                    spec,
                    analysis,
                });
            }
            Err(p) => per_variant.push(p),
        }
    }
    if per_variant.iter().all(Vec::is_empty) {
        return Ok(Loaded {
            base,
            study: Some(study),
            variants,
        });
    }
    // A problem every variant has is a problem of the file: report it once; the others name
    // the variant.
    let common: Vec<InputProblem> = per_variant[0]
        .iter()
        .filter(|p| per_variant.iter().all(|v| v.contains(p)))
        .cloned()
        .collect();
    let mut problems = common.clone();
    for (i, ps) in per_variant.iter().enumerate() {
        for p in ps.iter().filter(|p| !common.contains(p)) {
            let mut p = p.clone();
            p.message = format!(
                "{} (study variant {}: {} = {})",
                p.message,
                i + 1,
                study.key,
                value_text(&study.values[i])
            );
            problems.push(p);
        }
    }
    Err(InputError { problems })
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "[pair]\nmodule_mm = 1.0\npressure_angle_deg = 20.0\nface_width_mm = 20.0\n[pinion]\nteeth = 40\nbore_radius_mm = 6.0\n[gear]\nteeth = 40\nbore_radius_mm = 6.0\n";

    #[test]
    fn study_values_become_variants() {
        let text = format!("{BASE}[study]\nkey = \"load.torque_nm\"\nvalues = [20, 40.5]\n");
        let l = load_text(&text).unwrap();
        assert_eq!(l.variants.len(), 2);
        assert_eq!(l.variants[0].analysis.torque(), 20.0);
        assert_eq!(l.variants[1].analysis.torque(), 40.5);
    }

    #[test]
    fn study_creates_missing_tables() {
        let text = format!("{BASE}[study]\nkey = \"gear.tip_relief.length_mm\"\nvalues = [0.5]\n");
        let l = load_text(&text).unwrap();
        let r = l.variants[0].analysis.deviations().gear_relief.unwrap();
        assert!((r.length - 0.5e-3).abs() < 1e-15);
        assert!(l.variants[0].analysis.deviations().pinion_relief.is_none());
    }

    #[test]
    fn unknown_study_key_is_suggested() {
        let text = format!("{BASE}[study]\nkey = \"load.torque\"\nvalues = [20]\n");
        let e = load_text(&text).unwrap_err().to_string();
        assert!(e.contains("did you mean `load.torque_nm`?"), "{e}");
        assert!(e.contains("line 12"), "{e}");
    }

    #[test]
    fn a_study_of_a_table_or_a_once_per_run_key_says_why() {
        // Issue 22: `key = "pinion"` suggested `pinion`; a study of tolerance.samples reported
        // a type error (its integer values became floats).
        let text = format!("{BASE}[study]\nkey = \"pinion\"\nvalues = [1]\n");
        let e = load_text(&text).unwrap_err().to_string();
        assert!(
            e.contains("names a table, not a key: give one of its keys, e.g. pinion.teeth"),
            "{e}"
        );
        let text = format!("{BASE}[study]\nkey = \"tolerance.samples\"\nvalues = [10, 20]\n");
        let e = load_text(&text).unwrap_err().to_string();
        assert!(e.contains("the [tolerance] table runs once per run"), "{e}");
        assert!(!e.contains("invalid type"), "{e}");
        // An integer key that the default input leaves out keeps integer values.
        let text = format!("{BASE}[study]\nkey = \"model.slices\"\nvalues = [2, 4]\n");
        let loaded = load_text(&text).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(loaded.variants.len(), 2);
    }

    #[test]
    fn bad_variant_is_named() {
        let text = format!("{BASE}[study]\nkey = \"load.torque_nm\"\nvalues = [20, -5]\n");
        let e = load_text(&text).unwrap_err();
        assert_eq!(e.problems.len(), 1, "{e}");
        assert!(
            e.to_string()
                .contains("study variant 2: load.torque_nm = -5"),
            "{e}"
        );
    }

    #[test]
    fn keys_vary_together() {
        let text = format!("{BASE}[pinion.tip_relief]\nlength_mm = 0.3\n[gear.tip_relief]\nlength_mm = 0.3\n[study]\nkeys = [\"pinion.tip_relief.amplitude_um\", \"gear.tip_relief.amplitude_um\"]\nvalues = [0, 12]\n");
        let l = load_text(&text).unwrap();
        let st = l.study.as_ref().unwrap();
        assert_eq!(st.key, "pinion+gear.tip_relief.amplitude_um");
        let k = |v: &[&str]| study_name(&v.iter().map(|s| s.to_string()).collect::<Vec<_>>());
        assert_eq!(k(&["load.torque_nm"]), "load.torque_nm");
        assert_eq!(
            k(&["gear.bore_radius_mm", "pinion.bore_radius_mm"]),
            "pinion+gear.bore_radius_mm"
        );
        assert_eq!(
            k(&["pinion.bore_radius_mm", "gear.teeth"]),
            "pinion.bore_radius_mm+gear.teeth"
        );
        assert_eq!(l.variants.len(), 2);
        let d = l.variants[1].analysis.deviations();
        assert!((d.pinion_relief.unwrap().amplitude - 12e-6).abs() < 1e-18);
        assert!((d.gear_relief.unwrap().amplitude - 12e-6).abs() < 1e-18);
        let d0 = l.variants[0].analysis.deviations();
        assert!(d0.pinion_relief.map_or(0.0, |r| r.amplitude) == 0.0);
        assert!(d0.gear_relief.map_or(0.0, |r| r.amplitude) == 0.0);
    }

    #[test]
    fn keys_problems_are_reported() {
        let both = format!(
            "{BASE}[study]\nkey = \"load.torque_nm\"\nkeys = [\"load.torque_nm\"]\nvalues = [20]\n"
        );
        let e = load_text(&both).unwrap_err().to_string();
        assert!(e.contains("cannot be given together"), "{e}");
        let bad =
            format!("{BASE}[study]\nkeys = [\"load.torque_nm\", \"gear.teth\"]\nvalues = [20]\n");
        let e = load_text(&bad).unwrap_err().to_string();
        assert!(e.contains("study.keys[1]"), "{e}");
        assert!(e.contains("did you mean `gear.teeth`?"), "{e}");
        let twice = format!(
            "{BASE}[study]\nkeys = [\"load.torque_nm\", \"load.torque_nm\"]\nvalues = [20]\n"
        );
        let e = load_text(&twice).unwrap_err().to_string();
        assert!(e.contains("names a key twice"), "{e}");
        let empty = format!("{BASE}[study]\nkeys = []\nvalues = [20]\n");
        let e = load_text(&empty).unwrap_err().to_string();
        assert!(e.contains("non-empty list"), "{e}");
    }

    #[test]
    fn wrong_type_is_reported() {
        let text = format!("{BASE}[study]\nkey = \"model.coupling\"\nvalues = [true, \"yes\"]\n");
        let e = load_text(&text).unwrap_err().to_string();
        assert!(e.contains("study.values[1] = \"yes\""), "{e}");
    }
}
