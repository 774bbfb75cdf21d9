//! Input and validation of tooth faults (docs/model.md §19): `[pinion.crack]` (one table) or
//! `[[pinion.crack]]` (several), each checked against the tooth count and the tooth's geometry.
//! Called from `InputSpec::check`.

use serde::{Deserialize, Serialize};

use super::{Collector, Range};
use crate::faults::{BrokenTooth, GearFaults, RootCrack, Spall};
use crate::geometry::{GearPair, RootForm, Side};
use crate::stiffness::crack::{
    centre_line_crack_depth, max_crack_depth, min_section_half_thickness,
};

/// One table or an array of tables: `[pinion.crack]` or `[[pinion.crack]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum OneOrMany<T> {
    /// A single table (a `[study]` can vary its keys: `pinion.crack.depth_mm`).
    One(T),
    /// An array of tables.
    Many(Vec<T>),
}

impl<T> OneOrMany<T> {
    /// The entries, in input order.
    pub fn as_slice(&self) -> &[T] {
        match self {
            Self::One(t) => std::slice::from_ref(t),
            Self::Many(v) => v,
        }
    }
}

/// `[pinion.crack]`: a root crack on one tooth (Chen & Shao 2011; docs/model.md §19).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrackSpec {
    /// Tooth number (1 … z).
    pub tooth: i64,
    /// Crack depth q along its path (mm), from the root of the loaded flank.
    pub depth_mm: f64,
    /// Angle ν of the crack path to the tooth centre line (degrees). Default 45.
    #[serde(default = "default_crack_angle")]
    pub angle_deg: f64,
    /// Cracked part of the face width from one end (mm). Default: the whole face.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width_mm: Option<f64>,
}

/// `[gear.spall]`: a spall on the loaded flank of one tooth (Chaari et al. 2008; docs/model.md §19).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpallSpec {
    /// Tooth number (1 … z).
    pub tooth: i64,
    /// Where the spall starts: roll length of this gear (mm, from its base tangent point).
    pub start_roll_mm: f64,
    /// Extent along the roll length (mm).
    pub length_mm: f64,
    /// Extent across the face (mm).
    pub width_mm: f64,
    /// Depth (µm), for a spall across the whole face only: the gap at its floor.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_um: Option<f64>,
}

/// `[pinion.broken_tooth]`: the outer part of one tooth is missing (docs/model.md §19).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrokenToothSpec {
    /// Tooth number (1 … z).
    pub tooth: i64,
    /// Missing fraction of the tooth height from the tip (1.0 = the whole tooth).
    pub fraction: f64,
}

/// The key of entry `k` of a one-or-many list.
fn entry_key<T>(name: &str, table: &str, list: &OneOrMany<T>, k: usize) -> String {
    match list {
        OneOrMany::One(_) => format!("{name}.{table}"),
        OneOrMany::Many(_) => format!("{name}.{table}[{k}]"),
    }
}

/// A tooth number in [1, z], or a problem at `key`.
fn tooth_number(c: &mut Collector, key: &str, tooth: i64, z: u32) -> Option<u32> {
    if (1..=i64::from(z)).contains(&tooth) {
        Some(tooth as u32)
    } else {
        c.push(key, tooth, format!("must be a tooth number in [1, {z}]"));
        None
    }
}

/// Validates the spalls of one gear: on the active flank, narrower than the face unless a depth
/// gives the gap at the floor of a spall across the whole face.
pub(super) fn validate_spalls(
    c: &mut Collector,
    name: &str,
    spalls: Option<&OneOrMany<SpallSpec>>,
    pair: &GearPair,
    side: Side,
    out: &mut GearFaults,
) {
    let Some(list) = spalls else { return };
    let g = pair.gear_on(side);
    let (ra, re) = (
        pair.roll_length(side, pair.s_a),
        pair.roll_length(side, pair.s_e),
    );
    let (lo, hi) = (ra.min(re), ra.max(re));
    let (lo_mm, hi_mm) = (lo * 1e3, hi * 1e3);
    let w_mm = pair.face_width * 1e3;
    for (k, sp) in list.as_slice().iter().enumerate() {
        let base = entry_key(name, "spall", list, k);
        let key = |s: &str| format!("{base}.{s}");
        let tooth = tooth_number(c, &key("tooth"), sp.tooth, g.teeth);
        let start = c.number(
            &key("start_roll_mm"),
            sp.start_roll_mm,
            Range::closed(lo_mm, hi_mm),
            &format!("mm (the active flank of this gear, roll length {lo_mm:.4} … {hi_mm:.4} mm)"),
        );
        let length = c.number(
            &key("length_mm"),
            sp.length_mm,
            const { crate::keys::range("{gear}.spall.length_mm") },
            "mm",
        );
        if let (Some(s0), Some(l)) = (start, length) {
            // 1e-9 mm: the rounding of a flank end typed from a printout.
            if s0 + l > hi_mm + 1e-9 {
                c.push(
                    key("length_mm"),
                    l,
                    format!("runs past the end of the active flank: start_roll_mm + length_mm = {:.4} mm > {hi_mm:.4} mm", s0 + l),
                );
            }
        }
        let width = c.number(
            &key("width_mm"),
            sp.width_mm,
            Range::left_open(0.0, w_mm),
            "mm (at most the face width)",
        );
        // A pit at most as deep as the largest deviation of the flank (half a module, the
        // deviation rule of validation::guards): deeper it is no longer a flank of the tooth.
        let depth_bound_um = (crate::validation::guards::MAX_DEVIATION_MODULE * pair.module * 1e6)
            .min(const { crate::keys::range("{gear}.spall.depth_um") }.hi());
        let depth = match sp.depth_um {
            None => None,
            Some(d) => c.number(
                &key("depth_um"),
                d,
                Range::left_open(0.0, depth_bound_um),
                &format!("µm (at most half the module, {depth_bound_um:.1} µm: deeper is no longer a pit in the flank)"),
            ),
        };
        if let Some(wd) = width {
            let full = wd >= w_mm;
            if full && sp.depth_um.is_none() {
                c.push(
                    key("width_mm"),
                    wd,
                    "spans the whole face: give depth_um (the gap at the spall's floor), or a width below the face width (the rest of the face then carries the contact)",
                );
                continue;
            }
            if !full && sp.depth_um.is_some() {
                c.push(
                    key("depth_um"),
                    sp.depth_um.unwrap_or_default(),
                    format!("applies only to a spall across the whole face (width_mm = {w_mm}); a narrower spall loses contact width, its depth does not matter"),
                );
                continue;
            }
        }
        if let (Some(tooth), Some(s0), Some(l), Some(wd)) = (tooth, start, length, width) {
            out.spalls.push(Spall {
                tooth,
                start_roll: s0 * 1e-3,
                length: l * 1e-3,
                width: wd * 1e-3,
                depth: depth.map(|d| d * 1e-6),
            });
        }
    }
}

/// Validates the broken teeth of one gear: the remaining height must keep some tooth in contact
/// at every position (contact outside the path of contact is not modelled).
pub(super) fn validate_broken(
    c: &mut Collector,
    name: &str,
    broken: Option<&OneOrMany<BrokenToothSpec>>,
    pair: &GearPair,
    side: Side,
    out: &mut GearFaults,
) {
    let Some(list) = broken else { return };
    let g = pair.gear_on(side);
    let mut seen = vec![false; g.teeth as usize];
    // Lowest remaining tip radius that keeps a contact through the single-contact zone
    // (s_E − p_b, s_A + p_b): the pinion tooth must reach s_A + p_b, the gear tooth s_E − p_b.
    let r_needed = match side {
        Side::Pinion => pair.radius_at(Side::Pinion, pair.s_a + pair.base_pitch),
        Side::Gear => pair.radius_at(Side::Gear, pair.s_e - pair.base_pitch),
    };
    let height = g.tip_radius - g.root_radius;
    // With a total contact ratio ε_γ = ε_α + ε_β ≥ 2 two other tooth pairs carry the load at
    // every instant, whatever is missing of one tooth (helical pairs: over the face).
    let f_max = if pair.total_contact_ratio() >= 2.0 {
        1.0
    } else {
        ((g.tip_radius - r_needed) / height).clamp(0.0, 1.0)
    };
    for (k, b) in list.as_slice().iter().enumerate() {
        let base = entry_key(name, "broken_tooth", list, k);
        let key = |s: &str| format!("{base}.{s}");
        let tooth = tooth_number(c, &key("tooth"), b.tooth, g.teeth).and_then(|t| {
            let i = t as usize - 1;
            if seen[i] {
                c.push(
                    key("tooth"),
                    t,
                    "is listed twice: give each tooth one broken_tooth entry",
                );
                None
            } else {
                seen[i] = true;
                Some(t)
            }
        });
        let fraction = c.number(
            &key("fraction"),
            b.fraction,
            const { crate::keys::range("{gear}.broken_tooth.fraction") },
            "",
        );
        let fraction = fraction.and_then(|f| {
            if f > f_max {
                c.push(
                    key("fraction"),
                    f,
                    format!(
                        "leaves positions where no tooth is in contact (total contact ratio ε_γ = {:.4} < 2: the tooth must reach radius {:.4} mm, so fraction ≤ {f_max:.4}); contact outside the path of contact is not modelled",
                        pair.total_contact_ratio(),
                        r_needed * 1e3
                    ),
                );
                None
            } else {
                Some(f)
            }
        });
        if let (Some(tooth), Some(fraction)) = (tooth, fraction) {
            out.broken.push(BrokenTooth {
                tooth,
                fraction,
                tip_radius: g.tip_radius - fraction * height,
                internal: g.internal,
            });
        }
    }
}

fn default_crack_angle() -> f64 {
    45.0
}

/// Crack angles accepted (degrees): the crack runs into the tooth, (0, 90].
const CRACK_ANGLE_RANGE_DEG: Range = crate::keys::range("{gear}.crack.angle_deg");

/// Validates the cracks of one gear; cracks of depth 0 are dropped (they change nothing).
pub(super) fn validate_faults(
    c: &mut Collector,
    name: &str,
    cracks: Option<&OneOrMany<CrackSpec>>,
    pair: &GearPair,
    side: Side,
) -> GearFaults {
    let mut out = GearFaults::default();
    let Some(cracks) = cracks else {
        return out;
    };
    let g = pair.gear_on(side);
    let z = g.teeth;
    let list = cracks.as_slice();
    let mut seen = vec![false; z as usize];
    for (k, cr) in list.iter().enumerate() {
        let base = if list.len() == 1 && matches!(cracks, OneOrMany::One(_)) {
            format!("{name}.crack")
        } else {
            format!("{name}.crack[{k}]")
        };
        let key = |s: &str| format!("{base}.{s}");
        let tooth = if (1..=i64::from(z)).contains(&cr.tooth) {
            let i = cr.tooth as usize - 1;
            if seen[i] {
                c.push(
                    key("tooth"),
                    cr.tooth,
                    "has a crack already: give each tooth at most one crack",
                );
                None
            } else {
                seen[i] = true;
                Some(cr.tooth as u32)
            }
        } else {
            c.push(
                key("tooth"),
                cr.tooth,
                format!("must be a tooth number in [1, {z}]"),
            );
            None
        };
        let angle = c.number(
            &key("angle_deg"),
            cr.angle_deg,
            CRACK_ANGLE_RANGE_DEG,
            "degrees",
        );
        let depth = match angle {
            Some(a) => {
                let max_mm = max_crack_depth(g, a.to_radians()) * 1e3;
                if cr.depth_mm.is_finite() && cr.depth_mm >= max_mm {
                    c.push(
                        key("depth_mm"),
                        cr.depth_mm,
                        format!(
                            "would cut the tooth off at angle_deg = {a}: past the centre line (depth_mm > {:.4}) the crack-tip line must stay inside the thinnest section of the tooth with a ligament of at least 1 % of it, depth · sin(angle) < half the root thickness {:.4} mm + 0.99 × half the thinnest section {:.4} mm, so depth_mm < {max_mm:.4} (a deeper crack has as good as broken the tooth off: use broken_tooth)",
                            centre_line_crack_depth(g, a.to_radians()) * 1e3,
                            0.5 * g.root_thickness * 1e3,
                            min_section_half_thickness(g) * 1e3
                        ),
                    );
                    None
                } else {
                    c.number(
                        &key("depth_mm"),
                        cr.depth_mm,
                        Range::right_open(0.0, max_mm),
                        "mm",
                    )
                }
            }
            None => c.number(
                &key("depth_mm"),
                cr.depth_mm,
                Range::closed(0.0, f64::MAX),
                "mm",
            ),
        };
        let w_mm = pair.face_width * 1e3;
        let width = match cr.width_mm {
            None => Some(w_mm),
            Some(w) => c.number(
                &key("width_mm"),
                w,
                Range::left_open(0.0, w_mm),
                "mm (at most the face width)",
            ),
        };
        if matches!(g.root_form, RootForm::Generated(_)) {
            c.push(
                base.clone(),
                "",
                "is modelled on the paper's tooth form only (model.tooth_form = \"chen_shao\"); the generated form's cracked section is not implemented",
            );
            continue;
        }
        if let (Some(tooth), Some(depth), Some(angle), Some(width)) = (tooth, depth, angle, width) {
            if depth > 0.0 {
                out.cracks.push(RootCrack {
                    tooth,
                    depth: depth * 1e-3,
                    angle: angle.to_radians(),
                    width: width * 1e-3,
                });
            }
        }
    }
    out
}
