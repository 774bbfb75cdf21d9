//! The REXS mapping: the cylindrical stages of a [`Document`] as typed gear pairs in gearmesh's
//! units and its planetary stages as sets ([`planetary`]), with a [`Note`] for every attribute that was defaulted, every placeholder that was
//! refused and every component that was skipped. The mapping table is `docs/rexs.md`; the
//! geometry formulas are ISO 21771 (reference diameter d = z m_n / cos β, tip d_a = d +
//! 2 (h_a* + x) m_n, root d_f = d − 2 (h_a* + c* − x) m_n).

use std::collections::BTreeMap;

use crate::document::{Component, Document};
use crate::units::{factor, Quantity};
use crate::RexsError;

mod gear;
mod loads;
pub mod planetary;

pub use gear::{backlash_mm, zero_backlash_center_distance, EndRelief, GearData, Rack, TipRelief};
pub use loads::{LoadCaseLoad, MAX_STUDY_VALUES};
pub use planetary::PlanetarySet;

/// Why a note was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoteKind {
    /// An attribute the file lacks, replaced by the documented default.
    Default,
    /// A value that cannot be physical (a tip below the root circle, a zero face width): named
    /// and not used.
    Placeholder,
    /// A component or stage gearmesh does not mesh, listed and skipped.
    Skipped,
    /// Anything else worth knowing (a choice the import made).
    Info,
}

/// One note of the import, naming the component and attribute it is about.
#[derive(Debug, Clone, PartialEq)]
pub struct Note {
    /// What kind of note.
    pub kind: NoteKind,
    /// The component id, when the note is about one.
    pub component: Option<u64>,
    /// The REXS attribute id, when the note is about one.
    pub attribute: Option<String>,
    /// The message.
    pub message: String,
}

impl Note {
    pub(crate) fn new(
        kind: NoteKind,
        c: Option<&Component>,
        attribute: Option<&str>,
        message: impl Into<String>,
    ) -> Self {
        Self {
            kind,
            component: c.map(|c| c.id),
            attribute: attribute.map(str::to_string),
            message: match c {
                Some(c) => format!("{}: {}", c.label(), message.into()),
                None => message.into(),
            },
        }
    }
}

impl std::fmt::Display for Note {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let tag = match self.kind {
            NoteKind::Default => "default",
            NoteKind::Placeholder => "placeholder",
            NoteKind::Skipped => "skipped",
            NoteKind::Info => "note",
        };
        write!(f, "{tag}: {}", self.message)
    }
}

/// One cylindrical stage (an external pair of parallel-axis gears), in gearmesh's units.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// The REXS id of the `cylindrical_stage` component.
    pub id: u64,
    /// Its name.
    pub name: String,
    /// The gear with fewer teeth (gear_1 when equal): gearmesh's pinion, which takes the torque.
    pub pinion: GearData,
    /// The other gear.
    pub gear: GearData,
    /// Normal module m_n (mm).
    pub normal_module_mm: f64,
    /// Normal pressure angle α_n (degrees).
    pub pressure_angle_deg: f64,
    /// Helix angle |β| on the reference circle (degrees; the pinion's hand is in [`GearData`]).
    pub helix_angle_deg: f64,
    /// The face width in mesh (mm): `common_face_width`, else the overlap of the two faces.
    pub face_width_mm: f64,
    /// Axial offset of the gear's face centre from the pinion's (mm), when the file places both.
    pub face_offset_mm: Option<f64>,
    /// Centre distance a (mm), when the file gives it.
    pub center_distance_mm: Option<f64>,
    /// Pinion torque (N·m) of the static load, and whether it came from the file.
    pub torque_nm: f64,
    /// Whether `torque_nm` was read (else the documented default).
    pub torque_given: bool,
    /// Pinion speed (rpm), when the file gives a speed in the chain.
    pub speed_rpm: Option<f64>,
    /// The load spectrum's cases at this stage (pinion torque and speed).
    pub load_cases: Vec<LoadCaseLoad>,
    /// Backlash along the transverse line of action from the centre distance and the
    /// tooth-thickness allowances (µm, [`gear::backlash_mm`]), when the file gives both allowances.
    pub backlash_um: Option<f64>,
    /// Zero-backlash centre distance a0 of the nominal teeth (mm, ISO 21771).
    pub zero_backlash_center_distance_mm: f64,
    /// Notes about this stage.
    pub notes: Vec<Note>,
}

/// A gear unit read from a REXS file.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    /// REXS version of the file.
    pub version: String,
    /// The application that wrote it.
    pub application: String,
    /// The gear unit's name (the `gear_unit` component), if any.
    pub name: String,
    /// The cylindrical stages, in the order of the file's stage relations.
    pub stages: Vec<Stage>,
    /// The planetary stages (`planetary_stage` components, in id order), each one gearmesh set.
    pub planetary: Vec<PlanetarySet>,
    /// Notes about the file as a whole: skipped components and stages.
    pub notes: Vec<Note>,
}

/// Component types the import reads as part of a cylindrical stage (the others are skipped).
const READ_TYPES: &[&str] = &[
    "gear_unit",
    "cylindrical_stage",
    "planetary_stage",
    "ring_gear",
    "cylindrical_gear",
    "cylindrical_stage_gear_data",
    "stage_gear_data",
    "cylindrical_gear_flank",
    "flank_geometry",
    "material",
    "rack_shaped_tool",
    "tip_relief",
    "helix_crowning",
    "end_relief_datum_face",
    "end_relief_non_datum_face",
];

impl Unit {
    /// Maps a document to its stages. A file with no importable cylindrical stage is an error
    /// that lists why each stage was skipped.
    pub fn from_document(doc: &Document) -> Result<Self, RexsError> {
        let mut notes = Vec::new();
        check_version(&doc.version, &mut notes)?;
        let mut stages = Vec::new();
        let (planetary, mut used, in_sets) = read_sets(doc, &mut notes)?;
        for rel in doc.relations.iter().filter(|r| r.kind == "stage") {
            let Some(stage) = rel.role("stage").and_then(|id| doc.component(id)) else {
                continue;
            };
            if in_sets.contains(&stage.id) {
                continue;
            }
            if stage.kind != "cylindrical_stage" {
                notes.push(Note::new(
                    NoteKind::Skipped,
                    Some(stage),
                    None,
                    "not a cylindrical stage: gearmesh meshes parallel-axis involute gears only",
                ));
                continue;
            }
            match read_stage(doc, stage, rel.role("gear_1"), rel.role("gear_2"))? {
                Ok(s) => {
                    used.extend([s.id, s.pinion.id, s.gear.id]);
                    stages.push(s);
                }
                Err(note) => notes.push(note),
            }
        }
        loads::apply(doc, &mut stages)?;
        list_skipped(doc, &used, &mut notes);
        if stages.is_empty() && planetary.is_empty() {
            let why: Vec<String> = notes
                .iter()
                .filter(|n| n.kind != NoteKind::Info)
                .map(|n| format!("  - {n}"))
                .collect();
            return Err(RexsError::NothingToImport(why.join("\n")));
        }
        let name = doc
            .components
            .values()
            .find(|c| c.kind == "gear_unit")
            .map(|c| c.name.clone())
            .unwrap_or_default();
        Ok(Self {
            version: doc.version.clone(),
            application: doc.application.clone(),
            name,
            stages,
            planetary,
            notes,
        })
    }
}

/// The sets, the ids they use, the ids of the cylindrical stages inside planetary stages.
type Sets = (Vec<PlanetarySet>, Vec<u64>, Vec<u64>);

/// The planetary stages of `doc` as sets, the gear and stage ids they use, and the ids of
/// every `cylindrical_stage` that is part of a planetary stage (not imported as a pair).
fn read_sets(doc: &Document, notes: &mut Vec<Note>) -> Result<Sets, RexsError> {
    let (mut sets, mut used, mut parts) = (Vec::new(), Vec::new(), Vec::new());
    for p in doc
        .components
        .values()
        .filter(|c| c.kind == "planetary_stage")
    {
        let inner: Vec<u64> = planetary::parts(doc, p).iter().map(|c| c.id).collect();
        match planetary::read(doc, p)? {
            Ok(s) => {
                used.extend([s.id, s.sun.id, s.ring.id]);
                used.extend(s.planet_ids.iter().copied());
                used.extend(inner.iter().copied());
                sets.push(s);
            }
            Err(note) => notes.push(note),
        }
        parts.extend(inner);
    }
    Ok((sets, used, parts))
}

fn check_version(version: &str, notes: &mut Vec<Note>) -> Result<(), RexsError> {
    let mut parts = version.trim().split('.');
    let major = parts.next().and_then(|p| p.parse::<u32>().ok());
    let minor = parts.next().and_then(|p| p.parse::<u32>().ok());
    match (major, minor) {
        (Some(1), Some(0..=5)) => Ok(()),
        (Some(1), Some(6..=7)) => {
            notes.push(Note::new(
                NoteKind::Info,
                None,
                None,
                format!("REXS {version} is newer than the 1.0–1.5 the import was written for; the attributes it reads are unchanged there, check the result"),
            ));
            Ok(())
        }
        _ => Err(RexsError::Version(version.into())),
    }
}

/// Lists every component that is not part of an imported stage, by type.
fn list_skipped(doc: &Document, used: &[u64], notes: &mut Vec<Note>) {
    let mut by_type: BTreeMap<&str, Vec<u64>> = BTreeMap::new();
    let noted: Vec<u64> = notes.iter().filter_map(|n| n.component).collect();
    for c in doc.components.values().filter(|c| !noted.contains(&c.id)) {
        let meshed = READ_TYPES.contains(&c.kind.as_str());
        if !meshed || (c.kind.ends_with("_gear") && !used.contains(&c.id)) {
            by_type.entry(c.kind.as_str()).or_default().push(c.id);
        }
    }
    for (kind, ids) in by_type {
        let ids: Vec<String> = ids.iter().map(u64::to_string).collect();
        notes.push(Note {
            kind: NoteKind::Skipped,
            component: None,
            attribute: None,
            message: format!(
                "{} {kind} (id {}): not meshed by gearmesh",
                ids.len(),
                ids.join(", ")
            ),
        });
    }
}

/// A length, angle, … of `c` in gearmesh's unit, or `None` when absent; an unknown unit is an
/// error naming the component and attribute.
pub(crate) fn value(c: &Component, id: &str, q: Quantity) -> Result<Option<f64>, RexsError> {
    let Some((v, unit)) = c.number(id)? else {
        return Ok(None);
    };
    let f = factor(unit, q).ok_or_else(|| {
        RexsError::attribute(
            c,
            id,
            format!(
                "unit `{unit}` is not a unit of this quantity (expected e.g. `{}`)",
                q.unit()
            ),
        )
    })?;
    Ok(Some(v * f))
}

/// Reads one stage; `Ok(Err(note))` when the stage is skipped (a gear gearmesh does not mesh, a
/// required attribute missing, a placeholder where a value is needed).
fn read_stage(
    doc: &Document,
    stage: &Component,
    g1: Option<u64>,
    g2: Option<u64>,
) -> Result<Result<Stage, Note>, RexsError> {
    let skip = |msg: String| Ok(Err(Note::new(NoteKind::Skipped, Some(stage), None, msg)));
    let (Some(c1), Some(c2)) = (
        g1.and_then(|i| doc.component(i)),
        g2.and_then(|i| doc.component(i)),
    ) else {
        return skip("the stage relation does not name gear_1 and gear_2".into());
    };
    for c in [c1, c2] {
        if c.kind != "cylindrical_gear" {
            return skip(format!(
                "{} is a {}: an internal gear outside a planetary stage is not imported (enter it by hand, docs/model.md §24)",
                c.label(),
                c.kind
            ));
        }
    }
    let mut notes = Vec::new();
    let a = match gear::read(doc, c1, &mut notes)? {
        Ok(g) => g,
        Err(n) => return Ok(Err(n)),
    };
    let b = match gear::read(doc, c2, &mut notes)? {
        Ok(g) => g,
        Err(n) => return Ok(Err(n)),
    };
    gear::pair(doc, stage, a, b, notes)
}
