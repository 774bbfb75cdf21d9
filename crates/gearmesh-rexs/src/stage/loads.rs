//! Loads of the stages: the torques of the external loads and the speeds of the shafts, carried
//! through the stages by their ratios (lossless: T_2 = T_1 z_2/z_1, n_2 = n_1 z_1/z_2), for the
//! static model and each case of the load spectrum.

use std::collections::BTreeMap;

use crate::document::{Component, Document};
use crate::stage::{value, Note, NoteKind, Stage};
use crate::units::Quantity;
use crate::RexsError;

/// Most values of a gearmesh `[study]` (docs/input.md §1).
pub const MAX_STUDY_VALUES: usize = 16;

/// Nominal line load for a stage without a torque in the file (N/mm): T = w b d_1 / 2, a light
/// to moderate load (ISO 6336 method B needs F_t/b ≥ 100 N/mm for its stiffness values).
pub const DEFAULT_LINE_LOAD_N_PER_MM: f64 = 100.0;

/// One load case at a stage.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCaseLoad {
    /// The load case id.
    pub id: u64,
    /// Pinion torque (N·m).
    pub torque_nm: f64,
    /// Pinion speed (rpm), if the case gives a speed.
    pub speed_rpm: Option<f64>,
    /// Share of the operating time (%), if given.
    pub duration_percent: Option<f64>,
}

/// Which shaft carries each gear or load (`assembly` relations shaft → part), for the
/// planetary sets of [`super::planetary`].
pub(crate) fn part_shafts(doc: &Document) -> BTreeMap<u64, u64> {
    shafts(doc)
}

/// Which shaft carries each gear (`assembly` relations shaft → gear).
fn shafts(doc: &Document) -> BTreeMap<u64, u64> {
    doc.relations
        .iter()
        .filter(|r| r.kind == "assembly")
        .filter_map(|r| {
            let a = doc.component(r.role("assembly")?)?;
            let p = r.role("part")?;
            (a.kind == "shaft").then_some((p, a.id))
        })
        .collect()
}

/// Torques (N·m, magnitude) and speeds (rpm, magnitude) by shaft id.
#[derive(Debug, Clone, Default)]
struct ShaftLoads {
    torques: BTreeMap<u64, f64>,
    speeds: BTreeMap<u64, f64>,
}

/// The torque and speed given by `components` (the model's or a load case's): the first
/// external load with a torque (and `defines_torque` not false in the model) on the shaft it is
/// part of, and the first shaft with a speed.
fn seeds(
    doc: &Document,
    components: &[&Component],
    part_shaft: &BTreeMap<u64, u64>,
) -> Result<ShaftLoads, RexsError> {
    let mut loads = ShaftLoads::default();
    for c in components.iter().filter(|c| c.kind == "external_load") {
        if doc.component(c.id).and_then(|m| m.flag("defines_torque")) == Some(false) {
            continue;
        }
        let torque = value(c, "torque_around_u_axis", Quantity::Torque)?;
        if let (Some(t), Some(s)) = (torque, part_shaft.get(&c.id)) {
            if t != 0.0 && loads.torques.is_empty() {
                loads.torques.insert(*s, t.abs());
            }
        }
    }
    for c in components.iter().filter(|c| c.kind == "shaft") {
        if let Some(n) = value(c, "rotational_speed", Quantity::Speed)? {
            if n != 0.0 && loads.speeds.is_empty() {
                loads.speeds.insert(c.id, n.abs());
            }
        }
    }
    Ok(loads)
}

/// Carries shaft torques and speeds through the stages until nothing changes.
fn propagate(stages: &[Stage], part_shaft: &BTreeMap<u64, u64>, loads: &mut ShaftLoads) {
    for _ in 0..=stages.len() {
        let mut changed = false;
        for s in stages {
            let (Some(&sp), Some(&sg)) = (part_shaft.get(&s.pinion.id), part_shaft.get(&s.gear.id))
            else {
                continue;
            };
            let ratio = f64::from(s.gear.teeth) / f64::from(s.pinion.teeth);
            for (map, up) in [
                (&mut loads.torques, ratio),
                (&mut loads.speeds, 1.0 / ratio),
            ] {
                match (map.get(&sp).copied(), map.get(&sg).copied()) {
                    (Some(v), None) => {
                        map.insert(sg, v * up);
                        changed = true;
                    }
                    (None, Some(v)) => {
                        map.insert(sp, v / up);
                        changed = true;
                    }
                    _ => {}
                }
            }
        }
        if !changed {
            break;
        }
    }
}

/// One load case carried through the stages.
struct Case {
    id: u64,
    loads: ShaftLoads,
    duration: Option<f64>,
}

fn cases(
    doc: &Document,
    stages: &[Stage],
    part_shaft: &BTreeMap<u64, u64>,
    model: &ShaftLoads,
) -> Result<Vec<Case>, RexsError> {
    let mut out = Vec::new();
    for case in &doc.load_cases {
        let comps: Vec<&Component> = case.components.iter().collect();
        let mut loads = seeds(doc, &comps, part_shaft)?;
        // A case without its own speed or torque keeps the model's.
        if loads.torques.is_empty() {
            loads.torques = model.torques.clone();
        }
        if loads.speeds.is_empty() {
            loads.speeds = model.speeds.clone();
        }
        propagate(stages, part_shaft, &mut loads);
        let duration = case
            .components
            .iter()
            .filter(|c| c.kind == "gear_unit")
            .find_map(|c| value(c, "load_duration_fraction", Quantity::Percent).transpose())
            .transpose()?;
        out.push(Case {
            id: case.id,
            loads,
            duration,
        });
    }
    Ok(out)
}

/// Sets each stage's torque, speed and load cases.
pub(crate) fn apply(doc: &Document, stages: &mut [Stage]) -> Result<(), RexsError> {
    let part_shaft = shafts(doc);
    let all: Vec<&Component> = doc.components.values().collect();
    let mut model = seeds(doc, &all, &part_shaft)?;
    propagate(stages, &part_shaft, &mut model);
    let cases = cases(doc, stages, &part_shaft, &model)?;
    for s in stages.iter_mut() {
        let shaft = part_shaft.get(&s.pinion.id);
        s.speed_rpm = shaft.and_then(|sh| model.speeds.get(sh)).copied();
        for c in &cases {
            match shaft.and_then(|sh| c.loads.torques.get(sh)) {
                Some(&torque) => s.load_cases.push(LoadCaseLoad {
                    id: c.id,
                    torque_nm: torque,
                    speed_rpm: shaft.and_then(|sh| c.loads.speeds.get(sh)).copied(),
                    duration_percent: c.duration,
                }),
                None => s.notes.push(Note::new(
                    NoteKind::Info,
                    None,
                    None,
                    format!("load case {}: no torque reaches this stage", c.id),
                )),
            }
        }
        let mut distinct: Vec<f64> = s.load_cases.iter().map(|c| c.torque_nm).collect();
        distinct.sort_by(f64::total_cmp);
        distinct.dedup();
        if distinct.len() > MAX_STUDY_VALUES {
            s.notes.push(Note::new(
                NoteKind::Info,
                None,
                None,
                format!(
                    "the load spectrum has {} distinct torques at this stage; the [study] takes the first {} load cases' torques (gearmesh's limit of a study)",
                    distinct.len(),
                    MAX_STUDY_VALUES
                ),
            ));
        }
        let torque = shaft.and_then(|sh| model.torques.get(sh)).copied();
        match torque.or(s.load_cases.first().map(|c| c.torque_nm)) {
            Some(torque) => {
                s.torque_nm = torque;
                s.torque_given = true;
            }
            None => default_torque(doc, s),
        }
    }
    Ok(())
}

/// T = w b d_1 / 2 at the default line load w, rounded to 1 mN·m.
fn default_torque(doc: &Document, s: &mut Stage) {
    let d1 = s.pinion.reference_diameter_mm();
    s.torque_nm = (DEFAULT_LINE_LOAD_N_PER_MM * s.face_width_mm * d1 / 2.0).round() / 1e3;
    s.notes.push(Note::new(
        NoteKind::Default,
        doc.component(s.id),
        Some("torque_around_u_axis"),
        format!(
            "no torque reaches this stage from an external load: T = {DEFAULT_LINE_LOAD_N_PER_MM} N/mm · b · d_1/2 = {} N·m on the pinion",
            s.torque_nm
        ),
    ));
}
