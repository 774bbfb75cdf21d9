//! A gear unit as one input: its `[[stage]]` tables (each a gear pair, inline or a reference to
//! a pair file) and the `[unit]` input torque and speed, carried through the stages by their
//! ratios (docs/model.md §25, docs/input.md §7).
//!
//! ```toml
//! [unit]
//! name = "two-stage reducer"
//! input_torque_nm = 100.0   # on the first stage's pinion
//! input_speed_rpm = 3000.0  # of the first stage's pinion
//!
//! [[stage]]
//! input = "stage1.toml"     # a pair file, relative to the unit file
//!
//! [[stage]]                 # or the pair inline
//! pair = { module_mm = 2.0, face_width_mm = 20.0 }
//! pinion = { teeth = 17, bore_radius_mm = 8.0 }
//! gear = { teeth = 51, bore_radius_mm = 20.0 }
//! ```
//!
//! Stage k + 1's pinion sits on stage k's gear shaft: T_{k+1} = T_k · z2_k/z1_k and
//! n_{k+1} = n_k · z1_k/z2_k (ideal: no losses). Every problem of every stage is reported at
//! once, its key prefixed with the stage (1-based, as the output sub-folders): `stage[2].pinion.teeth`.
//! The stages' `load.torque_nm` and `dynamics.speed_rpm` are set by the unit; a pair file's own
//! values are replaced (with a note), its `[study]` is not run in the unit (a note; inline, a
//! `[study]` is an error).

use crate::keys;
use crate::problems::{InputError, InputProblem, Range};
use crate::spec::InputSpec;
use crate::Analysis;

/// Most stages of one unit.
pub const MAX_STAGES: usize = 16;
/// Range of `unit.input_torque_nm` (N·m): that of `load.torque_nm`.
pub const INPUT_TORQUE_RANGE: Range = keys::range("load.torque_nm");
/// Range of `unit.input_speed_rpm` (rpm): that of `dynamics.speed_rpm`.
pub const INPUT_SPEED_RANGE: Range = keys::range("dynamics.speed_rpm");
/// Tables of a unit file shared by every stage (a stage's own keys win).
pub const SHARED_TABLES: [&str; 3] = ["model", "sweep", "dynamics"];
/// The keys of `[unit]`.
const UNIT_KEYS: [&str; 3] = ["name", "input_torque_nm", "input_speed_rpm"];
/// Relative difference below which a stage file's own torque is the carried one (the import
/// writes 12 significant digits).
const SAME_TORQUE: f64 = 1e-9;

/// One validated stage of a unit.
#[derive(Debug, Clone)]
pub struct UnitStage {
    name: String,
    source: Option<String>,
    spec: InputSpec,
    analysis: Analysis,
    speed_rpm: Option<f64>,
}

impl UnitStage {
    /// The stage's name (`stage.name`, else `stage k`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The pair file as written in `stage.input` (None for an inline stage).
    pub fn source(&self) -> Option<&str> {
        self.source.as_deref()
    }

    /// The stage's input, with the carried torque (and speed in its `[dynamics]`) applied.
    pub fn spec(&self) -> &InputSpec {
        &self.spec
    }

    /// The validated pair.
    pub fn analysis(&self) -> &Analysis {
        &self.analysis
    }

    /// Pinion torque (N·m), carried from the unit's input torque.
    pub fn torque_nm(&self) -> f64 {
        self.analysis.torque()
    }

    /// Pinion speed (rpm), carried from the unit's input speed (None without one).
    pub fn speed_rpm(&self) -> Option<f64> {
        self.speed_rpm
    }

    /// Ratio u = z2/z1 of the stage.
    pub fn ratio(&self) -> f64 {
        let p = self.analysis.pair();
        f64::from(p.gear.teeth) / f64::from(p.pinion.teeth)
    }

    /// Mesh frequency f_z = z1·n1/60 (Hz), when the speed is known.
    pub fn mesh_frequency_hz(&self) -> Option<f64> {
        let z1 = f64::from(self.analysis.pair().pinion.teeth);
        self.speed_rpm.map(|n| z1 * n / 60.0)
    }
}

/// A validated gear unit: its stages in order, each with its torque and speed.
#[derive(Debug, Clone)]
pub struct Unit {
    name: String,
    input_torque_nm: f64,
    input_speed_rpm: Option<f64>,
    stages: Vec<UnitStage>,
    notes: Vec<String>,
}

impl Unit {
    /// `unit.name` ("" when not given).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Torque on the first stage's pinion (N·m).
    pub fn input_torque_nm(&self) -> f64 {
        self.input_torque_nm
    }

    /// Speed of the first stage's pinion (rpm), if given.
    pub fn input_speed_rpm(&self) -> Option<f64> {
        self.input_speed_rpm
    }

    /// The stages, first (input) to last (output).
    pub fn stages(&self) -> &[UnitStage] {
        &self.stages
    }

    /// Notes of the loading: a stage file's own torque or speed replaced by the unit's.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// Output torque (N·m) and speed (rpm) of the last stage's gear (ideal: no losses).
    pub fn output(&self) -> (f64, Option<f64>) {
        let u: f64 = self.stages.iter().map(UnitStage::ratio).product();
        (
            self.input_torque_nm * u,
            self.input_speed_rpm.map(|n| n / u),
        )
    }
}

/// Pinion torque and speed of every stage from the input ones and the stages' teeth (z1, z2):
/// T_{k+1} = T_k z2_k/z1_k, n_{k+1} = n_k z1_k/z2_k (ideal, lossless; docs/model.md §25).
pub fn carry(
    torque_nm: f64,
    speed_rpm: Option<f64>,
    teeth: &[(u32, u32)],
) -> Vec<(f64, Option<f64>)> {
    let mut out = Vec::with_capacity(teeth.len());
    let (mut t, mut n) = (torque_nm, speed_rpm);
    for &(z1, z2) in teeth {
        out.push((t, n));
        let u = f64::from(z2) / f64::from(z1);
        t *= u;
        n = n.map(|n| n / u);
    }
    out
}

/// True when TOML `text` is a unit file (it has `[unit]` or `[[stage]]`).
pub fn is_unit_text(text: &str) -> bool {
    text.len() <= crate::spec::MAX_INPUT_BYTES
        && toml::from_str::<toml::Table>(text)
            .is_ok_and(|t| t.contains_key("unit") || t.contains_key("stage"))
}

/// A problem with the stage prefix: `stage[k].KEY`, the file named in the message.
fn in_stage(k: usize, file: Option<&str>, mut p: InputProblem) -> InputProblem {
    p.key = format!("stage[{k}].{}", p.key);
    if let Some(f) = file {
        p.message = format!("{} (in {f})", p.message);
    }
    p
}

fn problem(key: &str, value: impl Into<String>, message: impl Into<String>) -> InputProblem {
    InputProblem {
        key: key.into(),
        value: value.into(),
        message: message.into(),
        location: None,
    }
}

/// Reads a referenced pair file: its path as written (relative to the unit file) to its text,
/// or why it cannot be read.
pub type Reader<'a> = dyn FnMut(&str) -> Result<String, String> + 'a;

/// The `[unit]` table, read.
struct Header {
    name: String,
    torque: Option<f64>,
    speed: Option<f64>,
}

fn number(v: Option<&toml::Value>) -> Option<Result<f64, String>> {
    match v? {
        toml::Value::Float(f) => Some(Ok(*f)),
        toml::Value::Integer(i) => Some(Ok(*i as f64)),
        other => Some(Err(other.to_string())),
    }
}

fn ranged(
    key: &str,
    v: Option<&toml::Value>,
    range: Range,
    unit: &str,
    out: &mut Vec<InputProblem>,
) -> Option<f64> {
    match number(v)? {
        Ok(x) if range.contains(x) => Some(x),
        Ok(x) => {
            out.push(problem(
                key,
                crate::problems::shown(x),
                format!("must be a finite number in {range} {unit}"),
            ));
            None
        }
        Err(s) => {
            out.push(problem(
                key,
                s,
                format!("must be a number in {range} {unit}"),
            ));
            None
        }
    }
}

fn header(table: &toml::Table, out: &mut Vec<InputProblem>) -> Header {
    let empty = toml::Table::new();
    let unit = match table.get("unit") {
        None => &empty,
        Some(toml::Value::Table(t)) => t,
        Some(v) => {
            out.push(problem(
                "unit",
                v.to_string(),
                "must be a table: [unit] with input_torque_nm, input_speed_rpm, name",
            ));
            &empty
        }
    };
    for k in unit.keys().filter(|k| !UNIT_KEYS.contains(&k.as_str())) {
        let near = UNIT_KEYS
            .iter()
            .min_by_key(|u| keys::edit_distance(k, u))
            .unwrap_or(&"name");
        out.push(problem(
            &format!("unit.{k}"),
            "",
            format!(
                "unknown key (did you mean `unit.{near}`?); [unit] has {}",
                UNIT_KEYS.join(", ")
            ),
        ));
    }
    let name = match unit.get("name") {
        None => String::new(),
        Some(toml::Value::String(s)) => s.clone(),
        Some(v) => {
            out.push(problem("unit.name", v.to_string(), "must be a string"));
            String::new()
        }
    };
    let torque = ranged(
        "unit.input_torque_nm",
        unit.get("input_torque_nm"),
        INPUT_TORQUE_RANGE,
        "N·m",
        out,
    );
    if unit.get("input_torque_nm").is_none() {
        out.push(problem(
            "unit.input_torque_nm",
            "",
            "is required (the torque on the first stage's pinion, N·m)",
        ));
    }
    let speed = ranged(
        "unit.input_speed_rpm",
        unit.get("input_speed_rpm"),
        INPUT_SPEED_RANGE,
        "rpm",
        out,
    );
    Header {
        name,
        torque,
        speed,
    }
}

/// The keys of the unit file outside `[unit]` and `[[stage]]`: only the shared tables.
fn check_top_level(table: &toml::Table, text: &str, out: &mut Vec<InputProblem>) {
    let mut shared = toml::Table::new();
    for (k, v) in table {
        match k.as_str() {
            "unit" | "stage" => {}
            k if SHARED_TABLES.contains(&k) => {
                shared.insert(k.into(), v.clone());
            }
            k => out.push(problem(k, "", format!(
                "is not a key of a unit file: it holds [unit], [[stage]] (each a pair, inline as stage.pair, stage.pinion, … or `input = \"FILE\"`) and the shared tables [{}]",
                SHARED_TABLES.join("], [")
            ))),
        }
    }
    keys::check_unknown_keys(&shared, text, out);
    keys::check_types(&shared, text, out);
    if let Some(toml::Value::Table(d)) = table.get("dynamics") {
        for k in ["speed_rpm", "spectrum_speed_rpm", "history_speeds_rpm"]
            .into_iter()
            .filter(|k| d.contains_key(*k))
        {
            out.push(problem(&format!("dynamics.{k}"), "", "cannot be given in a unit file: each stage runs at its own speed, [unit] input_speed_rpm carried through the ratios"));
        }
    }
}

/// A stage's own table as written (inline, or read from its file) and that file's name and text.
struct RawStage {
    name: String,
    file: Option<String>,
    table: toml::Table,
    text: String,
}

fn raw_stage(
    k: usize,
    v: &toml::Value,
    read: &mut Reader<'_>,
    out: &mut Vec<InputProblem>,
) -> Option<RawStage> {
    let key = format!("stage[{k}]");
    let toml::Value::Table(t) = v else {
        out.push(problem(&key, v.to_string(), "must be a table ([[stage]])"));
        return None;
    };
    let mut t = t.clone();
    let name = match t.remove("name") {
        None => format!("stage {k}"),
        Some(toml::Value::String(s)) => s,
        Some(v) => {
            out.push(problem(
                &format!("{key}.name"),
                v.to_string(),
                "must be a string",
            ));
            format!("stage {k}")
        }
    };
    let Some(input) = t.remove("input") else {
        // No locations: in the unit file they would point at the first stage's key of that name.
        return Some(RawStage {
            name,
            file: None,
            table: t,
            text: String::new(),
        });
    };
    let toml::Value::String(file) = input else {
        out.push(problem(
            &format!("{key}.input"),
            input.to_string(),
            "must be the path of a pair file (a string, relative to the unit file)",
        ));
        return None;
    };
    if !t.is_empty() {
        let extra: Vec<&str> = t.keys().map(String::as_str).collect();
        out.push(problem(&format!("{key}.input"), format!("{file:?}"), format!(
            "a stage is either `input = FILE` or the pair's tables inline, not both (it also has {})", extra.join(", "))));
        return None;
    }
    let text = match read(&file) {
        Ok(text) => text,
        Err(why) => {
            out.push(problem(&format!("{key}.input"), format!("{file:?}"), why));
            return None;
        }
    };
    match crate::spec::parse_toml(&text) {
        Err(e) => {
            out.extend(e.problems.into_iter().map(|p| in_stage(k, Some(&file), p)));
            None
        }
        Ok(_) => {
            let table = toml::from_str(&text).unwrap_or_default();
            Some(RawStage {
                name,
                file: Some(file),
                table,
                text,
            })
        }
    }
}

/// Writes `shared`'s keys into `own` where `own` does not have them (tables merged key by key).
fn merge(own: &mut toml::Table, shared: &toml::Table) {
    for (k, v) in shared {
        match (own.get_mut(k), v) {
            (Some(toml::Value::Table(o)), toml::Value::Table(s)) => merge(o, s),
            (Some(_), _) => {}
            (None, v) => {
                own.insert(k.clone(), v.clone());
            }
        }
    }
}

/// The stage's input: its own table with the shared tables filled in, checked as a pair file.
fn stage_spec(
    k: usize,
    raw: &RawStage,
    shared: &toml::Table,
    out: &mut Vec<InputProblem>,
) -> Option<InputSpec> {
    let file = raw.file.as_deref();
    let mut own = Vec::new();
    if file.is_none() {
        keys::check_unknown_keys(&raw.table, &raw.text, &mut own);
        keys::check_types(&raw.table, &raw.text, &mut own);
    }
    let mut table = raw.table.clone();
    if file.is_none() && table.contains_key("study") {
        own.push(problem("study", "", "a [study] cannot be part of a unit stage: the unit sets each stage's torque; run the study from a pair file"));
    }
    // A pair file's study (an imported load spectrum) is the file's alone: not run in the unit.
    table.remove("study");
    merge(&mut table, shared);
    let spec = match toml::Value::Table(table).try_into::<InputSpec>() {
        Ok(s) => Some(s),
        Err(e) => {
            own.push(problem("toml", "", e.message().trim().to_string()));
            None
        }
    };
    let ok = own.is_empty();
    out.extend(own.into_iter().map(|p| in_stage(k, file, p)));
    spec.filter(|_| ok)
}

/// The teeth (z1, z2) of a parsed stage, when both are given and positive.
fn teeth(spec: &InputSpec) -> Option<(u32, u32)> {
    let z = |t: Option<i64>| t.and_then(|t| u32::try_from(t).ok()).filter(|&t| t > 0);
    Some((z(spec.pinion.teeth)?, z(spec.gear.teeth)?))
}

/// Applies the carried torque and speed to a stage's input; notes a replaced value of its file.
fn apply_load(
    k: usize,
    raw: &RawStage,
    spec: &mut InputSpec,
    load: (f64, Option<f64>),
    notes: &mut Vec<String>,
) {
    let (t, n) = load;
    if raw.file.is_some() && raw.table.contains_key("study") {
        notes.push(format!("stage[{k}] ({}): the [study] of its file is not run in the unit (the unit sets the stage's torque); run the file alone for it", raw.name));
    }
    let own_torque = raw
        .table
        .get("load")
        .and_then(|l| l.get("torque_nm"))
        .and_then(|v| number(Some(v))?.ok());
    if let Some(own) = own_torque.filter(|o| (o - t).abs() > SAME_TORQUE * t.abs()) {
        notes.push(format!("stage[{k}] ({}): its load.torque_nm = {own} N·m is replaced by the unit's carried torque {t} N·m", raw.name));
    }
    spec.load.torque_nm = t;
    if let (Some(d), Some(n)) = (spec.dynamics.as_mut(), n) {
        if raw
            .table
            .get("dynamics")
            .and_then(|d| d.get("speed_rpm"))
            .is_some()
        {
            notes.push(format!("stage[{k}] ({}): its dynamics.speed_rpm is replaced by the unit's carried speed {n} rpm", raw.name));
        }
        d.speed_rpm = Some(crate::dynamics::spec::Speeds::One(n));
        d.spectrum_speed_rpm = None;
        d.history_speeds_rpm = None;
    }
}

impl Unit {
    /// Parses and validates a unit file's `text`, reading referenced pair files with `read`:
    /// every problem of the header and of every stage at once (keys `unit.…`, `stage[k].…`).
    pub fn parse(text: &str, read: &mut Reader<'_>) -> Result<Self, InputError> {
        let table: toml::Table = crate::spec::parse_table(text)?;
        let mut out = Vec::new();
        let head = header(&table, &mut out);
        check_top_level(&table, text, &mut out);
        let stages = stage_values(&table, &mut out);
        let shared: toml::Table = table
            .iter()
            .filter(|(k, _)| SHARED_TABLES.contains(&k.as_str()))
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        let parsed: Vec<Option<(RawStage, InputSpec)>> = (1..)
            .zip(&stages)
            .map(|(k, v)| {
                let raw = raw_stage(k, v, read, &mut out)?;
                let spec = stage_spec(k, &raw, &shared, &mut out)?;
                Some((raw, spec))
            })
            .collect();
        let speed_given = table
            .get("unit")
            .is_some_and(|u| u.get("input_speed_rpm").is_some());
        if parsed.iter().flatten().any(|(_, s)| s.dynamics.is_some()) && !speed_given {
            out.push(problem("unit.input_speed_rpm", "", "is required with [dynamics] (each stage runs at its own speed, this one carried through the ratios)"));
        }
        if stages.is_empty() {
            return Err(InputError { problems: out });
        }
        // The design checks of every stage that parsed too, so that every problem is reported at
        // once (a missing or invalid input torque replaced by 1 N·m, a stage that did not parse
        // by the ratio 1 in the chain: only the torque-dependent checks can differ then).
        match Self::validate(head, parsed) {
            Ok(unit) if out.is_empty() => Ok(unit),
            Ok(_) => Err(InputError { problems: out }),
            Err(e) => {
                out.extend(e.problems);
                Err(InputError { problems: out })
            }
        }
    }

    /// The stages' analyses at their carried torque and speed.
    fn validate(
        head: Header,
        parsed: Vec<Option<(RawStage, InputSpec)>>,
    ) -> Result<Self, InputError> {
        let mut out = Vec::new();
        let torque = head.torque.unwrap_or(1.0);
        let teeth: Vec<(u32, u32)> = parsed
            .iter()
            .map(|p| p.as_ref().and_then(|(_, s)| teeth(s)).unwrap_or((1, 1)))
            .collect();
        let complete = parsed.iter().all(Option::is_some);
        let loads = carry(torque, head.speed, &teeth);
        let mut notes = Vec::new();
        let mut stages = Vec::new();
        for (k, (p, load)) in (1..).zip(parsed.into_iter().zip(loads)) {
            let Some((raw, mut spec)) = p else { continue };
            apply_load(k, &raw, &mut spec, load, &mut notes);
            match Analysis::try_from(&spec) {
                Ok(analysis) => stages.push(UnitStage {
                    name: raw.name,
                    source: raw.file,
                    spec,
                    analysis,
                    speed_rpm: load.1,
                }),
                Err(e) => out.extend(
                    e.problems
                        .into_iter()
                        .map(|p| in_stage(k, raw.file.as_deref(), p)),
                ),
            }
        }
        if !out.is_empty() || !complete {
            return Err(InputError { problems: out });
        }
        Ok(Self {
            name: head.name,
            input_torque_nm: torque,
            input_speed_rpm: head.speed,
            stages,
            notes,
        })
    }
}

/// The `[[stage]]` array: 1 to [`MAX_STAGES`] tables.
fn stage_values(table: &toml::Table, out: &mut Vec<InputProblem>) -> Vec<toml::Value> {
    match table.get("stage") {
        Some(toml::Value::Array(a)) if (1..=MAX_STAGES).contains(&a.len()) => a.clone(),
        Some(toml::Value::Array(a)) => {
            out.push(problem(
                "stage",
                format!("{} stages", a.len()),
                format!("a unit has 1 to {MAX_STAGES} [[stage]] tables"),
            ));
            Vec::new()
        }
        None => {
            out.push(problem(
                "stage",
                "",
                "is required: one [[stage]] table per gear pair, input side first",
            ));
            Vec::new()
        }
        Some(v) => {
            out.push(problem(
                "stage",
                v.to_string(),
                "must be an array of tables: [[stage]]",
            ));
            Vec::new()
        }
    }
}
