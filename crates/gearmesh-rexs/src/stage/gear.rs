//! One cylindrical gear of a stage (`cylindrical_gear` with its flanks, tool, material and
//! modifications) and the pair built from two of them.

use crate::document::{Component, Document};
use crate::stage::{value, Note, NoteKind, Stage};
use crate::units::Quantity;
use crate::RexsError;

/// Default normal pressure angle α_n when a flank lacks it (degrees; ISO 53).
pub const DEFAULT_PRESSURE_ANGLE_DEG: f64 = 20.0;
/// Default addendum coefficient h_a* without a tip diameter or basic profile (ISO 53).
pub const DEFAULT_ADDENDUM_COEFF: f64 = 1.0;
/// Default tip clearance c* without a root diameter or tool (ISO 53 profile A: 0.25).
pub const DEFAULT_TIP_CLEARANCE_COEFF: f64 = 0.25;
/// Default Young's modulus (MPa) and Poisson's ratio without a material: steel, gearmesh's own
/// defaults (`gearmesh example`).
pub const DEFAULT_E_MPA: f64 = 206_800.0;
/// See [`DEFAULT_E_MPA`].
pub const DEFAULT_POISSON: f64 = 0.3;
/// Default bore without `inner_diameter`: r_int = R_f / 3, so that h_f = R_f / r_int = 3 lies in
/// the middle of the fillet-foundation fit (2 ≤ h_f ≤ 5, docs/input.md §4).
pub const DEFAULT_ROOT_TO_BORE: f64 = 3.0;

/// A tip relief (ISO 21771 C_αa over L_Ca or from d_Ca).
#[derive(Debug, Clone, PartialEq)]
pub struct TipRelief {
    /// Depth C_αa at the tip (µm).
    pub amplitude_um: f64,
    /// Length (mm), measured as `measure` says.
    pub length_mm: f64,
    /// gearmesh's `length_measure`: "radial" (from d_Ca) or "line_of_action" (L_Ca, a roll
    /// length).
    pub measure: &'static str,
    /// gearmesh's `shape`: "linear" or "parabolic".
    pub shape: &'static str,
    /// The REXS component.
    pub id: u64,
}

/// An end relief (C_I over L_I at each face end).
#[derive(Debug, Clone, PartialEq)]
pub struct EndRelief {
    /// Depth (µm).
    pub amplitude_um: f64,
    /// Length from the face end (mm).
    pub length_mm: f64,
}

/// A rack-shaped tool (the generating rack of the gear), in units of m_n.
#[derive(Debug, Clone, PartialEq)]
pub struct Rack {
    /// The tool's addendum h_aP0* (it cuts the gear's root: gearmesh `rack.dedendum_coeff`).
    pub tool_addendum: f64,
    /// The tool's dedendum h_fP0* (gearmesh `rack.addendum_coeff`), if given.
    pub tool_dedendum: Option<f64>,
    /// Tip radius factor ρ_aP0* (gearmesh `rack.tip_radius_coeff`), if given.
    pub tip_radius: Option<f64>,
    /// The REXS component.
    pub id: u64,
}

/// One gear in gearmesh's units with the derived gearmesh coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct GearData {
    /// REXS component id.
    pub id: u64,
    /// Component name.
    pub name: String,
    /// Number of teeth z.
    pub teeth: u32,
    /// Normal module m_n (mm).
    pub normal_module_mm: f64,
    /// Signed helix angle as the file states it (degrees; the sign is the hand, + read as right
    /// hand as in DIN 3960: only a comment, the hand does not change one pair's mesh).
    pub helix_deg: f64,
    /// Normal pressure angle α_n (degrees).
    pub pressure_angle_deg: f64,
    /// Face width b (mm).
    pub face_width_mm: f64,
    /// Axial position of the face centre along the shaft axis (mm), when the file places it.
    pub axial_position_mm: Option<f64>,
    /// Profile shift coefficient x.
    pub profile_shift: f64,
    /// Tip diameter d_a as read and used (mm).
    pub tip_diameter_mm: Option<f64>,
    /// Root diameter d_f as read and used (mm).
    pub root_diameter_mm: Option<f64>,
    /// gearmesh addendum coefficient h_a* (from d_a, else the basic profile, else 1).
    pub addendum_coeff: f64,
    /// gearmesh tip clearance coefficient c* (from d_f, else the tool, else 0.25).
    pub tip_clearance_coeff: f64,
    /// Bore radius (mm).
    pub bore_radius_mm: f64,
    /// Young's modulus (MPa).
    pub youngs_modulus_mpa: f64,
    /// Poisson's ratio.
    pub poisson_ratio: f64,
    /// Where E and ν came from (`material 57 "…"`), if read.
    pub material: Option<String>,
    /// The generating rack, if the file has one.
    pub rack: Option<Rack>,
    /// Tip relief, if any.
    pub tip_relief: Option<TipRelief>,
    /// Lead crowning C_β (µm), if any.
    pub crowning_um: Option<f64>,
    /// End relief, if any.
    pub end_relief: Option<EndRelief>,
    /// Upper tooth-thickness allowance A_sne (mm, ≤ 0), if given.
    pub thickness_allowance_mm: Option<f64>,
    /// DIN 3967 deviation series (e.g. `c25`), if given (not converted, see docs/rexs.md).
    pub tolerance_series: Option<String>,
}

impl GearData {
    /// Reference diameter d = z m_n / cos β (mm).
    pub fn reference_diameter_mm(&self) -> f64 {
        f64::from(self.teeth) * self.normal_module_mm / self.helix_deg.to_radians().cos()
    }

    /// Tip diameter of the gearmesh input, d + 2 (h_a* + x) m_n (mm).
    pub fn model_tip_diameter_mm(&self) -> f64 {
        self.reference_diameter_mm()
            + 2.0 * (self.addendum_coeff + self.profile_shift) * self.normal_module_mm
    }

    /// Root diameter of the gearmesh input, d − 2 (h_a* + c* − x) m_n (mm).
    pub fn model_root_diameter_mm(&self) -> f64 {
        self.reference_diameter_mm()
            - 2.0
                * (self.addendum_coeff + self.tip_clearance_coeff - self.profile_shift)
                * self.normal_module_mm
    }

    /// Base diameter d_b = d cos α_t (mm).
    pub fn base_diameter_mm(&self) -> f64 {
        let (alpha_t, _) = transverse(self.pressure_angle_deg, self.helix_deg.abs());
        self.reference_diameter_mm() * alpha_t.cos()
    }
}

/// Transverse pressure angle α_t and cos β (tan α_t = tan α_n / cos β).
pub fn transverse(alpha_n_deg: f64, beta_deg: f64) -> (f64, f64) {
    let cb = beta_deg.to_radians().cos();
    ((alpha_n_deg.to_radians().tan() / cb).atan(), cb)
}

/// inv α = tan α − α.
pub fn inv(a: f64) -> f64 {
    a.tan() - a
}

/// The angle whose involute is `v` (Newton from Cheng's start; |error| < 1e-15 rad).
pub fn inv_inverse(v: f64) -> f64 {
    let mut a = (3.0 * v).cbrt();
    for _ in 0..30 {
        let step = (inv(a) - v) / a.tan().powi(2);
        a -= step;
        if step.abs() < 1e-16 {
            break;
        }
    }
    a
}

fn skipped(c: &Component, attribute: &str, msg: impl Into<String>) -> Note {
    Note::new(NoteKind::Skipped, Some(c), Some(attribute), msg)
}

/// Reads the gear `c`: `Ok(Err(note))` when a required value is missing or a placeholder.
pub(crate) fn read(
    doc: &Document,
    c: &Component,
    notes: &mut Vec<Note>,
) -> Result<Result<GearData, Note>, RexsError> {
    let Some(z) = c.number("number_of_teeth")?.map(|v| v.0) else {
        return Ok(Err(skipped(
            c,
            "number_of_teeth",
            "no number_of_teeth: the stage is not imported",
        )));
    };
    if z.fract() != 0.0 || !(1.0..=10_000.0).contains(&z) {
        return Ok(Err(skipped(
            c,
            "number_of_teeth",
            format!("number_of_teeth = {z} is not a number of teeth: the stage is not imported"),
        )));
    }
    let Some(mn) = value(c, "normal_module", Quantity::Length)? else {
        return Ok(Err(skipped(
            c,
            "normal_module",
            "no normal_module: the stage is not imported",
        )));
    };
    let Some(b) = value(c, "face_width", Quantity::Length)? else {
        return Ok(Err(skipped(
            c,
            "face_width",
            "no face_width: the stage is not imported",
        )));
    };
    for (attr, v) in [("normal_module", mn), ("face_width", b)] {
        if v <= 0.0 {
            return Ok(Err(Note::new(NoteKind::Placeholder, Some(c), Some(attr), format!("{attr} = {v} mm cannot be physical (a placeholder?): not used, the stage is not imported"))));
        }
    }
    let helix = match value(c, "helix_angle_reference_diameter", Quantity::Angle)? {
        Some(v) => v,
        None => {
            notes.push(Note::new(
                NoteKind::Default,
                Some(c),
                Some("helix_angle_reference_diameter"),
                "no helix angle: spur (β = 0)",
            ));
            0.0
        }
    };
    let (flank, x, alpha_n) = flank_data(doc, c, mn, notes)?;
    let position = axial_position(c);
    let mut g = GearData {
        id: c.id,
        name: c.name.clone(),
        teeth: z as u32,
        normal_module_mm: mn,
        helix_deg: helix,
        pressure_angle_deg: alpha_n,
        face_width_mm: b,
        axial_position_mm: position,
        profile_shift: x,
        tip_diameter_mm: None,
        root_diameter_mm: None,
        addendum_coeff: DEFAULT_ADDENDUM_COEFF,
        tip_clearance_coeff: DEFAULT_TIP_CLEARANCE_COEFF,
        bore_radius_mm: 0.0,
        youngs_modulus_mpa: DEFAULT_E_MPA,
        poisson_ratio: DEFAULT_POISSON,
        material: None,
        rack: rack(doc, c, flank)?,
        tip_relief: None,
        crowning_um: None,
        end_relief: None,
        thickness_allowance_mm: value(
            c,
            "chordal_tooth_thickness_upper_deviation",
            Quantity::Length,
        )?,
        tolerance_series: c
            .text("tooth_thickness_deviation_tolerance_series_din_3967_1978")
            .or_else(|| c.text("din_3967_deviation_tolerance_series")),
    };
    profile(c, flank.and_then(|f| doc.component(f)), &mut g, notes)?;
    bore(c, &mut g, notes)?;
    material(doc, c, &mut g, notes)?;
    if let Some(f) = flank.and_then(|f| doc.component(f)) {
        modifications(doc, f, &mut g, notes)?;
    }
    Ok(Ok(g))
}

/// The face centre along the gear's axis: `support_vector` · `u_axis_vector` when the gear has
/// both (REXS 1.2 and later place each gear).
fn axial_position(c: &Component) -> Option<f64> {
    let s = c.array("support_vector")?;
    let u = c.array("u_axis_vector")?;
    (s.len() == 3 && u.len() == 3).then(|| {
        let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
        (s[0] * u[0] + s[1] * u[1] + s[2] * u[2]) / n
    })
}

/// The flank used (left, else right) with its profile shift and normal pressure angle. When the
/// two flanks differ the left one is used, with a note.
fn flank_data(
    doc: &Document,
    c: &Component,
    mn: f64,
    notes: &mut Vec<Note>,
) -> Result<(Option<u64>, f64, f64), RexsError> {
    let rel = doc.relations_with("flank", "gear", c.id).next();
    let flanks: Vec<&Component> = ["left", "right"]
        .iter()
        .filter_map(|r| {
            rel.and_then(|rel| rel.role(r))
                .and_then(|id| doc.component(id))
        })
        .collect();
    let read = |f: &Component| -> Result<(Option<f64>, Option<f64>), RexsError> {
        let x = match f.number("addendum_modification_coefficient")? {
            Some((v, _)) => Some(v),
            None => value(f, "addendum_modification", Quantity::Length)?.map(|v| v / mn),
        };
        Ok((x, value(f, "normal_pressure_angle", Quantity::Angle)?))
    };
    let values: Vec<(Option<f64>, Option<f64>)> =
        flanks.iter().map(|f| read(f)).collect::<Result<_, _>>()?;
    if values.len() == 2 && values[0] != values[1] {
        notes.push(Note::new(NoteKind::Info, Some(flanks[0]), None, format!("the left and right flanks differ ({:?} / {:?} as (x, α_n)): the left flank is used", values[0], values[1])));
    }
    let first = values.first().copied().unwrap_or((None, None));
    let target = flanks.first().copied().unwrap_or(c);
    let x = first.0.unwrap_or_else(|| {
        notes.push(Note::new(
            NoteKind::Default,
            Some(target),
            Some("addendum_modification_coefficient"),
            "no profile shift: x = 0",
        ));
        0.0
    });
    let alpha = first.1.unwrap_or_else(|| {
        notes.push(Note::new(
            NoteKind::Default,
            Some(target),
            Some("normal_pressure_angle"),
            format!("no normal pressure angle: α_n = {DEFAULT_PRESSURE_ANGLE_DEG}°"),
        ));
        DEFAULT_PRESSURE_ANGLE_DEG
    });
    Ok((flanks.first().map(|f| f.id), x, alpha))
}

/// The rack-shaped tool of the gear: referenced from the gear (REXS 1.1) or the tool of a
/// `manufacturing_step` whose workpiece is its flank (REXS 1.2 and later).
fn rack(doc: &Document, c: &Component, flank: Option<u64>) -> Result<Option<Rack>, RexsError> {
    let tool = doc.referenced(c.id, "rack_shaped_tool").or_else(|| {
        doc.relations
            .iter()
            .filter(|r| {
                r.kind == "manufacturing_step" && flank.is_some() && r.role("workpiece") == flank
            })
            .filter_map(|r| r.role("tool").and_then(|t| doc.component(t)))
            .find(|t| t.kind == "rack_shaped_tool")
    });
    let Some(t) = tool else { return Ok(None) };
    let Some((ha0, _)) = t.number("addendum_coefficient_reference_profile")? else {
        return Ok(None);
    };
    Ok(Some(Rack {
        tool_addendum: ha0,
        tool_dedendum: t
            .number("dedendum_coefficient_reference_profile")?
            .map(|v| v.0),
        tip_radius: t.number("tip_radius_factor")?.map(|v| v.0),
        id: t.id,
    }))
}

/// h_a* from the tip diameter (else the basic profile's h_aP*), c* from the root diameter (else
/// the tool's h_aP0* − h_a*); a diameter that cannot be physical is named and not used.
fn profile(
    c: &Component,
    flank: Option<&Component>,
    g: &mut GearData,
    notes: &mut Vec<Note>,
) -> Result<(), RexsError> {
    let d = g.reference_diameter_mm();
    let mn = g.normal_module_mm;
    let da = value(c, "tip_diameter", Quantity::Length)?;
    let df = value(c, "root_diameter", Quantity::Length)?;
    let db = g.base_diameter_mm();
    let basic = match flank {
        Some(f) => f.number("addendum_coefficient_basic_profile")?.map(|v| v.0),
        None => None,
    };
    match da {
        Some(da) if da > db && df.is_none_or(|df| da > df) && (da - d) / (2.0 * mn) - g.profile_shift > 0.0 => {
            g.addendum_coeff = (da - d) / (2.0 * mn) - g.profile_shift;
            g.tip_diameter_mm = Some(da);
        }
        Some(da) => notes.push(Note::new(NoteKind::Placeholder, Some(c), Some("tip_diameter"), format!("tip_diameter = {da} mm cannot be physical (at or below the base circle {db:.4} mm, the root circle or the reference circle less the shift): not used"))),
        None => {}
    }
    if g.tip_diameter_mm.is_none() {
        match basic {
            Some(h) if h > 0.0 => g.addendum_coeff = h,
            _ => notes.push(Note::new(
                NoteKind::Default,
                Some(c),
                Some("tip_diameter"),
                format!(
                    "no tip diameter or basic-profile addendum: h_a* = {DEFAULT_ADDENDUM_COEFF}"
                ),
            )),
        }
    }
    match df {
        Some(df) if df > 0.0 && g.tip_diameter_mm.is_none_or(|da| df < da) => {
            let cs = (d - df) / (2.0 * mn) + g.profile_shift - g.addendum_coeff;
            if (0.0..=1.0).contains(&cs) {
                g.tip_clearance_coeff = cs;
                g.root_diameter_mm = Some(df);
            } else {
                notes.push(Note::new(NoteKind::Placeholder, Some(c), Some("root_diameter"), format!("root_diameter = {df} mm gives a tip clearance c* = {cs:.4} outside [0, 1]: not used")));
            }
        }
        Some(df) => notes.push(Note::new(
            NoteKind::Placeholder,
            Some(c),
            Some("root_diameter"),
            format!("root_diameter = {df} mm cannot be physical (not below the tip): not used"),
        )),
        None => {}
    }
    if g.root_diameter_mm.is_none() {
        match &g.rack {
            Some(r)
                if r.tool_addendum - g.addendum_coeff >= 0.0
                    && r.tool_addendum - g.addendum_coeff <= 1.0 =>
            {
                g.tip_clearance_coeff = r.tool_addendum - g.addendum_coeff;
            }
            _ => notes.push(Note::new(
                NoteKind::Default,
                Some(c),
                Some("root_diameter"),
                format!("no root diameter or tool addendum: c* = {DEFAULT_TIP_CLEARANCE_COEFF}"),
            )),
        }
    }
    Ok(())
}

fn bore(c: &Component, g: &mut GearData, notes: &mut Vec<Note>) -> Result<(), RexsError> {
    let rf = g.model_root_diameter_mm() / 2.0;
    let default = (rf / DEFAULT_ROOT_TO_BORE * 100.0).round() / 100.0;
    g.bore_radius_mm = match value(c, "inner_diameter", Quantity::Length)? {
        Some(di) if di > 0.0 && di / 2.0 < rf => di / 2.0,
        Some(di) => {
            notes.push(Note::new(NoteKind::Placeholder, Some(c), Some("inner_diameter"), format!("inner_diameter = {di} mm cannot be physical (not inside the root circle {:.4} mm): not used, bore radius R_f/{DEFAULT_ROOT_TO_BORE} = {default} mm", 2.0 * rf)));
            default
        }
        None => {
            notes.push(Note::new(NoteKind::Default, Some(c), Some("inner_diameter"), format!("no bore (inner_diameter): bore radius R_f/{DEFAULT_ROOT_TO_BORE} = {default} mm (a gear on a solid shaft; it sets the fillet-foundation compliance)")));
            default
        }
    };
    Ok(())
}

/// E and ν of the gear's material, else of its shaft's (an integral pinion), else steel.
fn material(
    doc: &Document,
    c: &Component,
    g: &mut GearData,
    notes: &mut Vec<Note>,
) -> Result<(), RexsError> {
    let shaft = doc
        .relations
        .iter()
        .filter(|r| r.kind == "assembly" && r.role("part") == Some(c.id))
        .find_map(|r| {
            r.role("assembly")
                .and_then(|a| doc.component(a))
                .filter(|a| a.kind == "shaft")
        });
    let m = doc
        .referenced(c.id, "material")
        .map(|m| (m, ""))
        .or_else(|| {
            shaft
                .and_then(|s| doc.referenced(s.id, "material"))
                .map(|m| (m, " (the material of its shaft)"))
        });
    let Some((m, via)) = m else {
        notes.push(Note::new(
            NoteKind::Default,
            Some(c),
            Some("elastic_modulus"),
            format!("no material: steel, E = {DEFAULT_E_MPA} MPa, ν = {DEFAULT_POISSON}"),
        ));
        return Ok(());
    };
    g.material = Some(format!("{}{via}", m.label()));
    match value(m, "elastic_modulus", Quantity::Stress)? {
        Some(e) => g.youngs_modulus_mpa = e,
        None => notes.push(Note::new(
            NoteKind::Default,
            Some(m),
            Some("elastic_modulus"),
            format!("no elastic_modulus: E = {DEFAULT_E_MPA} MPa"),
        )),
    }
    match m.number("poisson_ratio")? {
        Some((v, _)) => g.poisson_ratio = v,
        None => notes.push(Note::new(
            NoteKind::Default,
            Some(m),
            Some("poisson_ratio"),
            format!("no poisson_ratio: ν = {DEFAULT_POISSON}"),
        )),
    }
    Ok(())
}

fn mean_pair(a: Option<f64>, b: Option<f64>) -> Option<(f64, bool)> {
    match (a, b) {
        (Some(a), Some(b)) => Some(((a + b) / 2.0, (a - b).abs() > 1e-12)),
        (Some(v), None) | (None, Some(v)) => Some((v, true)),
        (None, None) => None,
    }
}

/// Tip relief, helix crowning and end reliefs referenced from the flank.
fn modifications(
    doc: &Document,
    f: &Component,
    g: &mut GearData,
    notes: &mut Vec<Note>,
) -> Result<(), RexsError> {
    if let Some(t) = doc.referenced(f.id, "tip_relief") {
        let depth = value(t, "tip_relief_depth", Quantity::Length)?;
        let radial = match (
            value(t, "tip_relief_datum_diameter", Quantity::Length)?,
            g.tip_diameter_mm,
        ) {
            (Some(dc), da) => Some((da.unwrap_or_else(|| g.model_tip_diameter_mm()) - dc) / 2.0),
            _ => None,
        };
        let length = radial.map(|l| (l, "radial")).or(value(
            t,
            "tip_relief_datum_length",
            Quantity::Length,
        )?
        .map(|l| (l, "line_of_action")));
        let shape = match t.text("shape_of_relief").as_deref() {
            None | Some("linear") => "linear",
            Some(s) if s.contains("arc") || s.contains("parab") || s.contains("progressive") => {
                "parabolic"
            }
            Some(s) => {
                notes.push(Note::new(
                    NoteKind::Info,
                    Some(t),
                    Some("shape_of_relief"),
                    format!("shape `{s}` read as linear"),
                ));
                "linear"
            }
        };
        match (depth, length) {
            (Some(d), Some((l, measure))) if d >= 0.0 && l > 0.0 => {
                g.tip_relief = Some(TipRelief { amplitude_um: d * 1e3, length_mm: l, measure, shape, id: t.id });
            }
            _ => notes.push(Note::new(NoteKind::Placeholder, Some(t), Some("tip_relief_depth"), "a tip relief without a positive depth and a length (tip_relief_datum_diameter or tip_relief_datum_length): not used")),
        }
    }
    if let Some(h) = doc.referenced(f.id, "helix_crowning") {
        let v = mean_pair(
            value(h, "helix_crowning_amount_datum_face", Quantity::Length)?,
            value(h, "helix_crowning_amount_non_datum_face", Quantity::Length)?,
        );
        if let Some((c, uneven)) = v {
            if uneven {
                notes.push(Note::new(NoteKind::Info, Some(h), Some("helix_crowning_amount_datum_face"), format!("gearmesh's crowning is symmetric: the mean of the two faces, {:.3} µm, is used", c * 1e3)));
            }
            g.crowning_um = Some(c * 1e3);
        }
    }
    let datum = doc.referenced(f.id, "end_relief_datum_face");
    let other = doc.referenced(f.id, "end_relief_non_datum_face");
    if datum.is_some() || other.is_some() {
        let depth = mean_pair(
            datum
                .map(|d| value(d, "end_relief_depth_datum_face", Quantity::Length))
                .transpose()?
                .flatten(),
            other
                .map(|d| value(d, "end_relief_depth_non_datum_face", Quantity::Length))
                .transpose()?
                .flatten(),
        );
        let length = mean_pair(
            datum
                .map(|d| value(d, "end_relief_length_datum_face", Quantity::Length))
                .transpose()?
                .flatten(),
            other
                .map(|d| value(d, "end_relief_length_non_datum_face", Quantity::Length))
                .transpose()?
                .flatten(),
        );
        let c = datum.or(other);
        match (depth, length) {
            (Some((d, u1)), Some((l, u2))) if d > 0.0 && l > 0.0 => {
                if u1 || u2 {
                    notes.push(Note::new(NoteKind::Info, c, None, "gearmesh's end relief is the same at both face ends: the mean of the two is used"));
                }
                g.end_relief = Some(EndRelief {
                    amplitude_um: d * 1e3,
                    length_mm: l,
                });
            }
            _ => notes.push(Note::new(
                NoteKind::Placeholder,
                c,
                Some("end_relief_depth_datum_face"),
                "an end relief without a positive depth and length: not used",
            )),
        }
    }
    Ok(())
}

/// Builds the stage from its two gears: one module, pressure angle and helix (opposite hands),
/// the face width in mesh, the centre distance and the zero-backlash distance.
pub(crate) fn pair(
    _doc: &Document,
    stage: &Component,
    a: GearData,
    b: GearData,
    mut notes: Vec<Note>,
) -> Result<Result<Stage, Note>, RexsError> {
    let skip = |msg: String| Ok(Err(Note::new(NoteKind::Skipped, Some(stage), None, msg)));
    if (a.normal_module_mm - b.normal_module_mm).abs() > 1e-9 * a.normal_module_mm {
        return skip(format!(
            "the gears have different normal modules ({} and {} mm)",
            a.normal_module_mm, b.normal_module_mm
        ));
    }
    if (a.pressure_angle_deg - b.pressure_angle_deg).abs() > 1e-9 {
        return skip(format!(
            "the gears have different normal pressure angles ({}° and {}°)",
            a.pressure_angle_deg, b.pressure_angle_deg
        ));
    }
    if (a.helix_deg + b.helix_deg).abs() > 1e-9 && !(a.helix_deg == 0.0 && b.helix_deg == 0.0) {
        return skip(format!("helix angles {}° and {}° are not equal and of opposite hand (crossed helical gears are not modelled)", a.helix_deg, b.helix_deg));
    }
    let (pinion, gear) = if b.teeth < a.teeth { (b, a) } else { (a, b) };
    let center = value(stage, "center_distance", Quantity::Length)?;
    let center = match center {
        Some(v) if v > 0.0 => Some(v),
        Some(v) => {
            notes.push(Note::new(NoteKind::Placeholder, Some(stage), Some("center_distance"), format!("center_distance = {v} mm cannot be physical: not used, the zero-backlash distance is")));
            None
        }
        None => {
            notes.push(Note::new(
                NoteKind::Default,
                Some(stage),
                Some("center_distance"),
                "no centre distance: the zero-backlash distance",
            ));
            None
        }
    };
    let (face, offset) = face_width(stage, &pinion, &gear, &mut notes)?;
    if face <= 0.0 {
        return Ok(Err(Note::new(
            NoteKind::Placeholder,
            Some(stage),
            Some("common_face_width"),
            "the two faces do not overlap (common face width 0): the stage is not imported",
        )));
    }
    let a0 = zero_backlash_center_distance(&pinion, &gear);
    let backlash_um = match (pinion.thickness_allowance_mm, gear.thickness_allowance_mm) {
        (Some(s1), Some(s2)) => {
            Some(backlash_mm(&pinion, &gear, center.unwrap_or(a0).max(a0), s1, s2) * 1e3)
        }
        _ => {
            if pinion.tolerance_series.is_some() || gear.tolerance_series.is_some() {
                notes.push(Note::new(NoteKind::Info, Some(stage), Some("tooth_thickness_deviation_tolerance_series_din_3967_1978"), "a DIN 3967 tolerance series is given but not tooth-thickness allowances in mm: the series' tables are not built in, the allowances are not applied (give chordal_tooth_thickness_upper_deviation)"));
            }
            None
        }
    };
    Ok(Ok(Stage {
        id: stage.id,
        name: stage.name.clone(),
        normal_module_mm: pinion.normal_module_mm,
        pressure_angle_deg: pinion.pressure_angle_deg,
        helix_angle_deg: pinion.helix_deg.abs(),
        face_width_mm: face,
        face_offset_mm: offset,
        center_distance_mm: center,
        torque_nm: 0.0,
        torque_given: false,
        speed_rpm: None,
        load_cases: Vec::new(),
        backlash_um,
        zero_backlash_center_distance_mm: a0,
        pinion,
        gear,
        notes,
    }))
}

/// The face width in mesh: `common_face_width`, else the overlap of the two faces placed along
/// their axes (both placed), else the smaller face width.
fn face_width(
    stage: &Component,
    p: &GearData,
    g: &GearData,
    notes: &mut Vec<Note>,
) -> Result<(f64, Option<f64>), RexsError> {
    let offset = match (p.axial_position_mm, g.axial_position_mm) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    if let Some(bw) = value(stage, "common_face_width", Quantity::Length)? {
        if bw > 0.0 {
            return Ok((bw, offset));
        }
        notes.push(Note::new(
            NoteKind::Placeholder,
            Some(stage),
            Some("common_face_width"),
            format!("common_face_width = {bw} mm cannot be physical: not used"),
        ));
    }
    let (bp, bg) = (p.face_width_mm, g.face_width_mm);
    let width = match offset {
        Some(e) => ((bp / 2.0).min(e + bg / 2.0) - (-bp / 2.0).max(e - bg / 2.0)).max(0.0),
        None => bp.min(bg),
    };
    if (bp - bg).abs() > 1e-12 || offset.is_some_and(|e| e.abs() > 1e-9) {
        notes.push(Note::new(
            NoteKind::Info,
            Some(stage),
            Some("common_face_width"),
            format!(
                "face widths {bp} and {bg} mm{}: the face width in mesh is {width} mm",
                offset
                    .map(|e| format!(", face centres {e} mm apart"))
                    .unwrap_or_default()
            ),
        ));
    }
    Ok((width, offset))
}

/// Zero-backlash centre distance a0 = (d_b1 + d_b2) / (2 cos α_wt), inv α_wt = inv α_t +
/// 2 tan α_n (x1 + x2)/(z1 + z2) (ISO 21771 Eqs. 63–64), in mm.
pub fn zero_backlash_center_distance(p: &GearData, g: &GearData) -> f64 {
    let (alpha_t, _) = transverse(p.pressure_angle_deg, p.helix_deg.abs());
    let z = f64::from(p.teeth + g.teeth);
    let inv_w = inv(alpha_t)
        + 2.0 * p.pressure_angle_deg.to_radians().tan() * (p.profile_shift + g.profile_shift) / z;
    (p.base_diameter_mm() + g.base_diameter_mm()) / (2.0 * inv_inverse(inv_w).cos())
}

/// Backlash along the transverse line of action (mm; gearmesh's `j_n` and
/// `dynamics.backlash_um`): j = p_bt − s_bt1 − s_bt2 on the base circle at the operating
/// pressure angle, j = 2π r_b1/z1 − 2 r_b1 (ψ_b1 − inv α_wt) − 2 r_b2 (ψ_b2 − inv α_wt), with the
/// base half angle ψ_b = π/(2z) + 2 x tan α_n/z + inv α_t + A_sn/(d cos β) (ISO 21771: the
/// thickness allowance A_sn is normal, A_st = A_sn/cos β on the reference circle d).
pub fn backlash_mm(p: &GearData, g: &GearData, a: f64, allowance_p: f64, allowance_g: f64) -> f64 {
    let (alpha_t, cb) = transverse(p.pressure_angle_deg, p.helix_deg.abs());
    let (rb1, rb2) = (p.base_diameter_mm() / 2.0, g.base_diameter_mm() / 2.0);
    let inv_w = inv(((rb1 + rb2) / a).clamp(-1.0, 1.0).acos());
    let tan_n = p.pressure_angle_deg.to_radians().tan();
    let psi = |x: &GearData, allowance: f64| {
        let z = f64::from(x.teeth);
        std::f64::consts::PI / (2.0 * z)
            + 2.0 * x.profile_shift * tan_n / z
            + inv(alpha_t)
            + allowance / (x.reference_diameter_mm() * cb)
    };
    2.0 * std::f64::consts::PI * rb1 / f64::from(p.teeth)
        - 2.0 * rb1 * (psi(p, allowance_p) - inv_w)
        - 2.0 * rb2 * (psi(g, allowance_g) - inv_w)
}
