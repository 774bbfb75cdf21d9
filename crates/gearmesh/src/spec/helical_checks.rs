//! Validation of the helical and face-slicing inputs (docs/model.md §22): `pair.helix_angle_deg`,
//! `model.slices`, `model.slice_coupling`, `[{gear}.lead_crowning]`, `[{gear}.end_relief]` and
//! `[pair.misalignment]`. Kept apart from the rest of the validation; called from
//! `InputSpec::check`.

use serde::{Deserialize, Serialize};

use super::{Collector, InputSpec, Range};
use crate::geometry::helical;
use crate::lead::{LeadModifications, LeadShape};

/// `[pinion.lead_crowning]` / `[gear.lead_crowning]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct LeadCrowningSpec {
    /// Lead crowning C_β at the face ends relative to the centre (µm), parabolic.
    pub amplitude_um: f64,
}

/// `[pinion.end_relief]` / `[gear.end_relief]`: linear relief at both face ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct EndReliefSpec {
    /// End relief C_I at each face end (µm).
    pub amplitude_um: f64,
    /// Length L_I from each end (mm). Required.
    pub length_mm: Option<f64>,
}

/// `[pair.misalignment]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct MisalignmentSpec {
    /// F_βy: the gap along the line of action growing linearly over the face width, from 0 at one
    /// end to this value at the other (µm; mesh misalignment plus helix slope deviation).
    pub slope_um: f64,
}

/// True for 0 (serde: a default helix angle is not echoed).
pub(super) fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// True for true (serde: the default slice coupling is not echoed).
pub(super) fn is_true(v: &bool) -> bool {
    *v
}

/// Default number of slices of a helical pair or of a pair with lead modifications.
pub const DEFAULT_SLICES: u16 = 40;

/// Largest number of slices accepted (from [`crate::keys::KEYS`]).
pub const MAX_SLICES: i64 = crate::keys::range("model.slices").hi() as i64;

/// Largest overlap ratio accepted: every tooth pair whose contact line reaches the path is a
/// group of contacts, at most [`crate::model::MAX_CONTACTS_IN_ZONE`] pairs (ε_α + ε_β + 1).
pub const MAX_OVERLAP_RATIO: f64 = 20.0;

/// The overlap ratio of the validated pair within [`MAX_OVERLAP_RATIO`].
pub(super) fn check_overlap(c: &mut Collector, spec: &InputSpec, pair: &crate::geometry::GearPair) {
    let eb = pair.helix.overlap_ratio;
    if eb > MAX_OVERLAP_RATIO {
        c.push(
            "pair.helix_angle_deg",
            super::shown(spec.pair.helix_angle_deg),
            format!(
                "with face_width_mm = {} gives the overlap ratio ε_β = b sin β/(π m_n) = {eb:.2}; at most {MAX_OVERLAP_RATIO} is accepted (a smaller helix angle or face width)",
                super::shown(pair.face_width * 1e3)
            ),
        );
    }
}

/// The helix angle β (rad), 0 for a spur pair; None when invalid.
pub(super) fn helix_angle(c: &mut Collector, spec: &InputSpec) -> Option<f64> {
    let beta = c.number(
        "pair.helix_angle_deg",
        spec.pair.helix_angle_deg,
        const { crate::keys::range("pair.helix_angle_deg") },
        "degrees (the hand of the helix does not change the mesh of one pair: give |β|)",
    )?;
    Some(beta.to_radians())
}

/// The transverse module and pressure angle of a pair of normal module `m` and normal pressure
/// angle `pa` (SI) at helix angle β; unchanged for β = 0.
pub(super) fn transverse(
    m: Option<f64>,
    pa: Option<f64>,
    beta: Option<f64>,
) -> (Option<f64>, Option<f64>) {
    match beta {
        Some(b) if b != 0.0 => (
            m.map(|m| helical::transverse_module(m, b)),
            pa.map(|pa| helical::transverse_pressure_angle(pa, b)),
        ),
        _ => (m, pa),
    }
}

fn shape(
    c: &mut Collector,
    name: &str,
    spec: &super::GearSpec,
    width_mm: Option<f64>,
) -> LeadShape {
    let mut out = LeadShape::default();
    if let Some(cr) = &spec.lead_crowning {
        if let Some(a) = c.number(
            &format!("{name}.lead_crowning.amplitude_um"),
            cr.amplitude_um,
            const { crate::keys::range("{gear}.lead_crowning.amplitude_um") },
            "µm",
        ) {
            out.crowning = a * 1e-6;
        }
    }
    if let Some(er) = &spec.end_relief {
        let a = c.number(
            &format!("{name}.end_relief.amplitude_um"),
            er.amplitude_um,
            const { crate::keys::range("{gear}.end_relief.amplitude_um") },
            "µm",
        );
        let key = format!("{name}.end_relief.length_mm");
        let l = match er.length_mm {
            None => {
                c.missing(
                    &key,
                    "the end relief length L_I in mm from each face end, e.g. length_mm = 4.0",
                );
                None
            }
            Some(l) => match width_mm {
                Some(w) => c.number(
                    &key,
                    l,
                    Range::left_open(0.0, 0.5 * w),
                    "mm (at most half the face width)",
                ),
                None => None,
            },
        };
        if let (Some(a), Some(l)) = (a, l) {
            out.end_relief = a * 1e-6;
            out.end_relief_length = l * 1e-3;
        }
    }
    out
}

/// The lead modifications and misalignment (SI).
pub(super) fn lead(c: &mut Collector, spec: &InputSpec) -> LeadModifications {
    let width = spec.pair.face_width_mm;
    let mut out = LeadModifications {
        pinion: shape(c, "pinion", &spec.pinion, width),
        gear: shape(c, "gear", &spec.gear, width),
        misalignment: 0.0,
    };
    if let Some(m) = &spec.pair.misalignment {
        if let Some(v) = c.number(
            "pair.misalignment.slope_um",
            m.slope_um,
            const { crate::keys::range("pair.misalignment.slope_um") },
            "µm",
        ) {
            out.misalignment = v * 1e-6;
        }
    }
    out
}

/// `model.slices` resolved: the given number, or 1 for a spur pair without lead modifications
/// and [`DEFAULT_SLICES`] otherwise. Every tooth fault works on slices (docs/model.md §22.5).
pub(super) fn slices(
    c: &mut Collector,
    spec: &InputSpec,
    beta: f64,
    lead: &LeadModifications,
) -> u16 {
    let wants = beta != 0.0 || !lead.is_empty();
    let n = match spec.model.slices {
        None => {
            if wants {
                DEFAULT_SLICES
            } else {
                1
            }
        }
        Some(n) if (1..=MAX_SLICES).contains(&n) => n as u16,
        Some(n) => {
            c.push(
                "model.slices",
                n,
                format!("must be an integer in [1, {MAX_SLICES}]"),
            );
            return 1;
        }
    };
    if n == 1 && !lead.is_empty() {
        c.push(
            "model.slices",
            1,
            "cannot resolve lead modifications or misalignment across the face: use 2 or more (default 40)",
        );
    }
    n
}
