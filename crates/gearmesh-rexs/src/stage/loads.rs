//! Loads of the stages: the torques of the external loads and the speeds of the shafts, carried
//! through the stages by their ratios (lossless: T_2 = T_1 z_2/z_1, n_2 = n_1 z_1/z_2), for the
//! static model and each case of the load spectrum.

use std::collections::BTreeMap;

use crate::document::{Component, Document};
use crate::stage::{value, Note, NoteKind, Stage};
use crate::units::Quantity;
use crate::RexsError;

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

/// Torques (N·m, magnitude) and speeds (rpm, magnitude) given on shafts by `components` (the
/// model's components or a load case's).
fn seeds(
    doc: &Document,
    components: &[&Component],
    gear_shaft: &BTreeMap<u64, u64>,
) -> Result<(BTreeMap<u64, f64>, BTreeMap<u64, f64>), RexsError> {
    let load_shaft: BTreeMap<u64, u64> = gear_shaft.clone();
    let mut torques = BTreeMap::new();
    let mut speeds = BTreeMap::new();
    let defining: Vec<&&Component> = components
        .iter()
        .filter(|c| c.kind == "external_load")
        .filter(|c| doc.component(c.id).and_then(|m| m.flag("defines_torque")) != Some(false))
        .collect();
    for c in defining {
        if let (Some(t), Some(s)) = (value(c, "torque_around_u_axis", Quantity::Torque)?, load_shaft.get(&c.id)) {
            if t != 0.0 && torques.is_empty() {
                torques.insert(*s, t.abs());
            }
        }
    }
    for c in components.iter().filter(|c| c.kind == "shaft") {
        if let Some(n) = value(c, "rotational_speed", Quantity::Speed)? {
            if n != 0.0 && speeds.is_empty() {
                speeds.insert(c.id, n.abs());
            }
        }
    }
    Ok((torques, speeds))
}

/// Carries shaft torques and speeds through the stages until nothing changes.
fn propagate(stages: &[Stage], gear_shaft: &BTreeMap<u64, u64>, torques: &mut BTreeMap<u64, f64>, speeds: &mut BTreeMap<u64, f64>) {
    for _ in 0..=stages.len() {
        let mut changed = false;
        for s in stages {
            let (Some(&sp), Some(&sg)) = (gear_shaft.get(&s.pinion.id), gear_shaft.get(&s.gear.id)) else { continue };
            let ratio = f64::from(s.gear.teeth) / f64::from(s.pinion.teeth);
            for (map, up) in [(&mut *torques, ratio), (&mut *speeds, 1.0 / ratio)] {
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

/// Sets each stage's torque, speed and load cases.
pub(crate) fn apply(doc: &Document, stages: &mut [Stage], notes: &mut Vec<Note>) -> Result<(), RexsError> {
    let gear_shaft = shafts(doc);
    let all: Vec<&Component> = doc.components.values().collect();
    let (mut t, mut n) = seeds(doc, &all, &gear_shaft)?;
    propagate(stages, &gear_shaft, &mut t, &mut n);
    let mut cases: Vec<(u64, BTreeMap<u64, f64>, BTreeMap<u64, f64>, Option<f64>)> = Vec::new();
    for case in &doc.load_cases {
        let comps: Vec<&Component> = case.components.iter().collect();
        let (mut ct, mut cn) = seeds(doc, &comps, &gear_shaft)?;
        // A case without its own speed or torque keeps the model's.
        if ct.is_empty() {
            ct = t.clone();
        }
        if cn.is_empty() {
            cn = n.clone();
        }
        propagate(stages, &gear_shaft, &mut ct, &mut cn);
        let duration = case
            .components
            .iter()
            .filter(|c| c.kind == "gear_unit")
            .find_map(|c| value(c, "load_duration_fraction", Quantity::Percent).transpose())
            .transpose()?;
        cases.push((case.id, ct, cn, duration));
    }
    for s in stages.iter_mut() {
        let shaft = gear_shaft.get(&s.pinion.id);
        s.speed_rpm = shaft.and_then(|sh| n.get(sh)).copied();
        for (id, ct, cn, duration) in &cases {
            match shaft.and_then(|sh| ct.get(sh)) {
                Some(&torque) => s.load_cases.push(LoadCaseLoad {
                    id: *id,
                    torque_nm: torque,
                    speed_rpm: shaft.and_then(|sh| cn.get(sh)).copied(),
                    duration_percent: *duration,
                }),
                None => s.notes.push(Note::new(NoteKind::Info, None, None, format!("load case {id}: no torque reaches this stage"))),
            }
        }
        match shaft.and_then(|sh| t.get(sh)).copied().or(s.load_cases.first().map(|c| c.torque_nm)) {
            Some(torque) => {
                s.torque_nm = torque;
                s.torque_given = true;
            }
            None => {
                let d1 = s.pinion.reference_diameter_mm();
                s.torque_nm = (DEFAULT_LINE_LOAD_N_PER_MM * s.face_width_mm * d1 / 2.0 * 1e-3 * 1e3).round() / 1e3;
                let c = doc.component(s.id);
                s.notes.push(Note::new(NoteKind::Default, c, Some("torque_around_u_axis"), format!("no torque reaches this stage from an external load: T = {DEFAULT_LINE_LOAD_N_PER_MM} N/mm · b · d_1/2 = {} N·m on the pinion", s.torque_nm)));
            }
        }
    }
    let _ = notes;
    Ok(())
}
