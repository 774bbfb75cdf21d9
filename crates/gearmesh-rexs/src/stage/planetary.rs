//! Planetary stages: a REXS `planetary_stage` (its `assembly` parts are the sun–planet and
//! planet–ring `cylindrical_stage`s, each with a `stage` relation naming `gear_1` and `gear_2`)
//! as one gearmesh set (`[planetary]`, docs/input.md §8): the sun, one planet (all planets are
//! identical in gearmesh), the internal `ring_gear`, the number of planets and their angular
//! positions, the fixed member and the sun's torque. The mapping is docs/rexs.md §"Planetary
//! stages".

use crate::document::{Component, Document};
use crate::stage::gear::{self, GearData};
use crate::stage::{value, Note, NoteKind};
use crate::units::Quantity;
use crate::RexsError;

/// Default rim of a ring without `outer_diameter`: R_o = R_f + this × m_n (a rim three modules
/// thick, the usual minimum of a ring gear; gearmesh needs R_f < R_o < 2 R_f).
pub const DEFAULT_RIM_MODULES: f64 = 3.0;

/// Default addendum coefficient of a ring without `tip_diameter` or basic-profile addendum: a
/// shortened ring (h_a* = 1 puts the tip of most rings below the planet's form circle, which
/// gearmesh refuses; docs/input.md §3 internal gears).
pub const DEFAULT_RING_ADDENDUM_COEFF: f64 = 0.8;

/// Tolerance of the angular positions read from the file (degrees): a planet within it of a
/// multiple of 360°/N counts as equally spaced, and the angles are written rounded to it.
const ANGLE_TOLERANCE_DEG: f64 = 1e-6;

/// One planetary stage, in gearmesh's units.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanetarySet {
    /// The REXS id of the `planetary_stage` component.
    pub id: u64,
    /// Its name.
    pub name: String,
    /// The sun (external, meshing with every planet).
    pub sun: GearData,
    /// The first planet (the others are checked to have its teeth and module).
    pub planet: GearData,
    /// The internal ring (`ring_gear`).
    pub ring: GearData,
    /// The REXS ids of the planets, planet 1 first (the order of the file's stage relations).
    pub planet_ids: Vec<u64>,
    /// The planets' angles from planet 1 (degrees, in [0, 360), increasing), when the file
    /// places every planet (`support_vector`); `None`: equally spaced (gearmesh's default).
    pub planet_angles_deg: Option<Vec<f64>>,
    /// The fixed member: `"ring"`, `"carrier"` or `"sun"`.
    pub fixed: &'static str,
    /// Whether `fixed` was read from the file (else the ring, noted).
    pub fixed_given: bool,
    /// Normal module m_n (mm).
    pub normal_module_mm: f64,
    /// Normal pressure angle α_n (degrees).
    pub pressure_angle_deg: f64,
    /// Helix angle |β| (degrees).
    pub helix_angle_deg: f64,
    /// Face width of both meshes (mm): the smallest `common_face_width` of the stage's
    /// cylindrical stages, else the smallest face width of the gears.
    pub face_width_mm: f64,
    /// The ring's rim outer radius R_o (mm): `outer_diameter` / 2 or the default.
    pub ring_rim_outer_radius_mm: f64,
    /// The torque on the sun (N·m).
    pub torque_nm: f64,
    /// Whether `torque_nm` came from an external load (else the noted default).
    pub torque_given: bool,
    /// The sun's speed (rpm; the carrier's when the sun is fixed), when the file gives it.
    pub speed_rpm: Option<f64>,
    /// Notes about this set.
    pub notes: Vec<Note>,
}

/// The gears of a planetary stage as its cylindrical stages name them.
struct Members<'a> {
    sun: &'a Component,
    ring: &'a Component,
    planets: Vec<&'a Component>,
    stages: Vec<&'a Component>,
}

/// The cylindrical stages that are `assembly` parts of the planetary stage `p`.
pub(crate) fn parts<'a>(doc: &'a Document, p: &Component) -> Vec<&'a Component> {
    doc.relations
        .iter()
        .filter(|r| r.kind == "assembly" && r.role("assembly") == Some(p.id))
        .filter_map(|r| doc.component(r.role("part")?))
        .filter(|c| c.kind == "cylindrical_stage")
        .collect()
}

/// Sun, ring and planets from the `stage` relations of the parts: the ring is the `ring_gear`,
/// a planet meshes with it, the sun is the external gear meshing with a planet that is not one.
fn members<'a>(doc: &'a Document, p: &Component) -> Result<Members<'a>, String> {
    let stages = parts(doc, p);
    let mut pairs = Vec::new();
    for s in &stages {
        let rel = doc
            .relations
            .iter()
            .find(|r| r.kind == "stage" && r.role("stage") == Some(s.id));
        let gears = rel.and_then(|r| {
            Some((
                doc.component(r.role("gear_1")?)?,
                doc.component(r.role("gear_2")?)?,
            ))
        });
        match gears {
            Some(g) => pairs.push(g),
            None => {
                return Err(format!(
                    "{} has no stage relation naming gear_1 and gear_2",
                    s.label()
                ))
            }
        }
    }
    let is_ring = |c: &Component| c.kind == "ring_gear";
    let ring = pairs
        .iter()
        .flat_map(|(a, b)| [*a, *b])
        .find(|c| is_ring(c))
        .ok_or("no ring_gear among its stages' gears")?;
    let mut planets: Vec<&Component> = Vec::new();
    for (a, b) in &pairs {
        let other = if is_ring(a) {
            Some(*b)
        } else if is_ring(b) {
            Some(*a)
        } else {
            None
        };
        if let Some(o) = other.filter(|o| !planets.iter().any(|q| q.id == o.id)) {
            planets.push(o);
        }
    }
    let planet_ids: Vec<u64> = planets.iter().map(|c| c.id).collect();
    let suns: Vec<&Component> = pairs
        .iter()
        .flat_map(|(a, b)| [*a, *b])
        .filter(|c| !is_ring(c) && !planet_ids.contains(&c.id))
        .collect();
    let sun = *suns
        .first()
        .ok_or("no sun: no gear meshes with the planets other than the ring")?;
    if suns.iter().any(|c| c.id != sun.id) {
        return Err(
            "more than one sun gear (a stepped or compound set): not a simple planetary stage"
                .into(),
        );
    }
    if planets.len() < 2 {
        return Err(format!(
            "{} planet(s): gearmesh's sets have 2 to 16",
            planets.len()
        ));
    }
    Ok(Members {
        sun,
        ring,
        planets,
        stages,
    })
}

/// Reads the planetary stage `p`: `Ok(Err(note))` when it is skipped (a missing gear, an
/// attribute gearmesh needs, planets that differ).
pub(crate) fn read(doc: &Document, p: &Component) -> Result<Result<PlanetarySet, Note>, RexsError> {
    let skip = |msg: String| Ok(Err(Note::new(NoteKind::Skipped, Some(p), None, msg)));
    let m = match members(doc, p) {
        Ok(m) => m,
        Err(msg) => return skip(format!("{msg}: not imported")),
    };
    let mut notes = Vec::new();
    let sun = match gear::read(doc, m.sun, &mut notes)? {
        Ok(g) => g,
        Err(n) => return Ok(Err(n)),
    };
    let planet = match gear::read(doc, m.planets[0], &mut notes)? {
        Ok(g) => g,
        Err(n) => return Ok(Err(n)),
    };
    let ring = match read_ring(doc, m.ring, &mut notes)? {
        Ok(g) => g,
        Err(n) => return Ok(Err(n)),
    };
    if let Some(msg) = mismatch(&m, &sun, &planet, &ring)? {
        return skip(msg);
    }
    let face_width_mm = face_width(&m, &[&sun, &planet, &ring], &mut notes)?;
    let ring_rim_outer_radius_mm = rim(m.ring, &ring, &mut notes)?;
    let planet_angles_deg = angles(&m, &mut notes);
    let (fixed, fixed_given) = fixed(doc, &m, p, &mut notes);
    let mut set = PlanetarySet {
        id: p.id,
        name: p.name.clone(),
        normal_module_mm: sun.normal_module_mm,
        pressure_angle_deg: sun.pressure_angle_deg,
        helix_angle_deg: sun.helix_deg.abs(),
        planet_ids: m.planets.iter().map(|c| c.id).collect(),
        sun,
        planet,
        ring,
        planet_angles_deg,
        fixed,
        fixed_given,
        face_width_mm,
        ring_rim_outer_radius_mm,
        torque_nm: 0.0,
        torque_given: false,
        speed_rpm: None,
        notes,
    };
    load(doc, p, &mut set)?;
    Ok(Ok(set))
}

/// The sun's torque and speed from the file's external loads and shaft speeds (lossless
/// equilibrium T_s + T_r + T_c = 0 with T_r = (z_r/z_s) T_s: |T_s| = |T_c| z_s/(z_s + z_r) =
/// |T_r| z_s/z_r), else the default w b d_s/2 per planet, noted.
fn load(doc: &Document, p: &Component, set: &mut PlanetarySet) -> Result<(), RexsError> {
    let part_shaft = super::loads::part_shafts(doc);
    let (zs, zr) = (f64::from(set.sun.teeth), f64::from(set.ring.teeth));
    let carrier: Vec<u64> = doc
        .relations
        .iter()
        .filter(|r| r.kind == "planet_carrier_shaft" && r.role("planetary_stage") == Some(p.id))
        .filter_map(|r| r.role("shaft"))
        .collect();
    let sun_shaft = part_shaft.get(&set.sun.id).copied();
    let ring_shaft = part_shaft.get(&set.ring.id).copied();
    let member = |shaft: u64| -> Option<(&'static str, f64)> {
        if Some(shaft) == sun_shaft {
            Some(("the sun's shaft", 1.0))
        } else if Some(shaft) == ring_shaft {
            Some(("the ring's shaft: T_s = T_r z_s/z_r", zs / zr))
        } else if carrier.contains(&shaft) {
            Some((
                "the carrier's shaft: T_s = T_c z_s/(z_s + z_r)",
                zs / (zs + zr),
            ))
        } else {
            None
        }
    };
    for c in doc
        .components
        .values()
        .filter(|c| c.kind == "external_load" && c.flag("defines_torque") != Some(false))
    {
        let (Some(t), Some(on)) = (
            value(c, "torque_around_u_axis", Quantity::Torque)?,
            part_shaft.get(&c.id).and_then(|s| member(*s)),
        ) else {
            continue;
        };
        if t != 0.0 {
            set.torque_nm = t.abs() * on.1;
            set.torque_given = true;
            set.notes.push(Note::new(
                NoteKind::Info,
                Some(c),
                Some("torque_around_u_axis"),
                format!(
                    "|T| = {} N·m on {}: T_s = {} N·m",
                    t.abs(),
                    on.0,
                    set.torque_nm
                ),
            ));
            break;
        }
    }
    if !set.torque_given {
        let w = super::loads::DEFAULT_LINE_LOAD_N_PER_MM;
        let n = set.planet_ids.len() as f64;
        set.torque_nm =
            (n * w * set.face_width_mm * set.sun.reference_diameter_mm() / 2.0).round() / 1e3;
        set.notes.push(Note::new(NoteKind::Default, Some(p), Some("torque_around_u_axis"), format!("no external load's torque on the sun, ring or carrier shaft: T_s = N · {w} N/mm · b · d_s/2 = {} N·m", set.torque_nm)));
    }
    speed(doc, &carrier, sun_shaft, set)
}

/// `input_speed_rpm`: the sun shaft's `rotational_speed` (the carrier's when the sun is fixed;
/// with the ring fixed a carrier speed is carried to the sun, n_s = n_c (1 + z_r/z_s)).
fn speed(
    doc: &Document,
    carrier: &[u64],
    sun_shaft: Option<u64>,
    set: &mut PlanetarySet,
) -> Result<(), RexsError> {
    let of = |id: u64| -> Result<Option<f64>, RexsError> {
        match doc.component(id) {
            Some(c) => Ok(value(c, "rotational_speed", Quantity::Speed)?
                .filter(|n| *n != 0.0)
                .map(f64::abs)),
            None => Ok(None),
        }
    };
    let mut nc = None;
    for c in carrier {
        nc = nc.or(of(*c)?);
    }
    let ns = match sun_shaft {
        Some(s) => of(s)?,
        None => None,
    };
    let ratio = 1.0 + f64::from(set.ring.teeth) / f64::from(set.sun.teeth);
    set.speed_rpm = match set.fixed {
        "sun" => nc,
        "ring" => ns.or(nc.map(|n| n * ratio)),
        _ => ns,
    };
    if set.speed_rpm.is_none() {
        set.notes.push(Note::new(NoteKind::Info, None, Some("rotational_speed"), "no speed of the input member in the file: input_speed_rpm not written (the mesh frequencies need it)"));
    }
    Ok(())
}

/// The ring: read as a gear without its tip and root diameters (the external formulas of
/// [`gear::read`] do not hold), then h_a* = (d − d_a)/(2 m_n) − x and c* = (d_f − d)/(2 m_n) + x
/// − h_a* from them (ISO 21771 for an internal gear; docs/input.md §3 internal gears).
fn read_ring(
    doc: &Document,
    c: &Component,
    notes: &mut Vec<Note>,
) -> Result<Result<GearData, Note>, RexsError> {
    let mut bare = c.clone();
    bare.attributes.retain(|a| {
        !matches!(
            a.id.as_str(),
            "tip_diameter" | "root_diameter" | "inner_diameter"
        )
    });
    let mut own = Vec::new();
    let mut g = match gear::read(doc, &bare, &mut own)? {
        Ok(g) => g,
        Err(n) => return Ok(Err(n)),
    };
    own.retain(|n| n.attribute.as_deref() != Some("inner_diameter"));
    let defaulted =
        |n: &Note| n.kind == NoteKind::Default && n.attribute.as_deref() == Some("tip_diameter");
    if own.iter().any(defaulted) && value(c, "tip_diameter", Quantity::Length)?.is_none() {
        own.retain(|n| !defaulted(n));
        g.addendum_coeff = DEFAULT_RING_ADDENDUM_COEFF;
        own.push(Note::new(NoteKind::Default, Some(c), Some("tip_diameter"), format!("no tip diameter or basic-profile addendum for the ring: h_a* = {DEFAULT_RING_ADDENDUM_COEFF}, a shortened ring addendum (a full-depth ring's tip usually reaches below the planet's form circle, docs/model.md §24.2; examples/planetary.toml)")));
    }
    let (d, mn, x) = (
        g.reference_diameter_mm(),
        g.normal_module_mm,
        g.profile_shift,
    );
    if let Some(da) = value(c, "tip_diameter", Quantity::Length)? {
        let ha = (d - da) / (2.0 * mn) - x;
        if ha > 0.0 && da > g.base_diameter_mm() {
            g.addendum_coeff = ha;
            g.tip_diameter_mm = Some(da);
            own.retain(|n| n.attribute.as_deref() != Some("tip_diameter"));
        } else {
            own.push(Note::new(NoteKind::Placeholder, Some(c), Some("tip_diameter"), format!("tip_diameter = {da} mm of the ring gives h_a* = {ha:.4} (or is inside the base circle): not used")));
        }
    }
    if let Some(df) = value(c, "root_diameter", Quantity::Length)? {
        let cs = (df - d) / (2.0 * mn) + x - g.addendum_coeff;
        if (0.0..=1.0).contains(&cs) {
            g.tip_clearance_coeff = cs;
            g.root_diameter_mm = Some(df);
            own.retain(|n| n.attribute.as_deref() != Some("root_diameter"));
        } else {
            own.push(Note::new(NoteKind::Placeholder, Some(c), Some("root_diameter"), format!("root_diameter = {df} mm of the ring gives c* = {cs:.4} outside [0, 1]: not used")));
        }
    }
    notes.extend(own);
    Ok(Ok(g))
}

/// A message when the gears cannot form one gearmesh set: planets with other teeth or module
/// than planet 1, or a module, pressure or helix angle that differs between the gears.
fn mismatch(
    m: &Members,
    sun: &GearData,
    planet: &GearData,
    ring: &GearData,
) -> Result<Option<String>, RexsError> {
    for c in &m.planets[1..] {
        let z = c.number("number_of_teeth")?.map(|v| v.0);
        if z != Some(f64::from(planet.teeth)) {
            return Ok(Some(format!(
                "{} has {z:?} teeth, planet 1 {}: gearmesh's planets are identical, not imported",
                c.label(),
                planet.teeth
            )));
        }
    }
    let off = |a: f64, b: f64| (a - b).abs() > 1e-9 * a.abs().max(1.0);
    for g in [planet, ring] {
        if off(g.normal_module_mm, sun.normal_module_mm)
            || off(g.pressure_angle_deg, sun.pressure_angle_deg)
            || off(g.helix_deg.abs(), sun.helix_deg.abs())
        {
            return Ok(Some(format!("{} (m_n = {} mm, α_n = {}°, β = {}°) does not match the sun (m_n = {} mm, α_n = {}°, β = {}°): not imported", g.name, g.normal_module_mm, g.pressure_angle_deg, g.helix_deg, sun.normal_module_mm, sun.pressure_angle_deg, sun.helix_deg)));
        }
    }
    Ok(None)
}

/// The face width of both meshes: the smallest `common_face_width` of the parts, else the
/// smallest gear face width.
fn face_width(m: &Members, gears: &[&GearData], notes: &mut Vec<Note>) -> Result<f64, RexsError> {
    let mut common: Vec<f64> = Vec::new();
    for s in &m.stages {
        common.extend(value(s, "common_face_width", Quantity::Length)?.filter(|b| *b > 0.0));
    }
    let min = |v: &mut dyn Iterator<Item = f64>| v.fold(f64::INFINITY, f64::min);
    let b = if common.is_empty() {
        min(&mut gears.iter().map(|g| g.face_width_mm))
    } else {
        min(&mut common.iter().copied())
    };
    if common.is_empty() || common.iter().any(|c| *c != b) {
        notes.push(Note::new(NoteKind::Info, None, Some("common_face_width"), format!("one face width for both meshes: b = {b} mm, the smallest of the stages' common_face_width or of the gears' face_width")));
    }
    Ok(b)
}

/// R_o of the ring: `outer_diameter` / 2 when inside (R_f, 2 R_f), else R_f + 3 m_n.
fn rim(c: &Component, ring: &GearData, notes: &mut Vec<Note>) -> Result<f64, RexsError> {
    let mn = ring.normal_module_mm;
    let rf = (ring.reference_diameter_mm()
        + 2.0 * (ring.addendum_coeff + ring.tip_clearance_coeff - ring.profile_shift) * mn)
        / 2.0;
    let default = ((rf + DEFAULT_RIM_MODULES * mn) * 1e3).round() / 1e3;
    match value(c, "outer_diameter", Quantity::Length)? {
        Some(d) if d / 2.0 > rf && d / 2.0 < 2.0 * rf => Ok(d / 2.0),
        Some(d) => {
            notes.push(Note::new(NoteKind::Placeholder, Some(c), Some("outer_diameter"), format!("outer_diameter = {d} mm is not outside the ring's root circle {:.4} mm (or beyond 2 R_f): not used, rim R_o = R_f + {DEFAULT_RIM_MODULES} m_n = {default} mm", 2.0 * rf)));
            Ok(default)
        }
        None => {
            notes.push(Note::new(NoteKind::Default, Some(c), Some("outer_diameter"), format!("no outer_diameter: the ring's rim R_o = R_f + {DEFAULT_RIM_MODULES} m_n = {default} mm (it sets the ring's fillet-foundation compliance)")));
            Ok(default)
        }
    }
}

/// The planets' angles from planet 1 about the sun's axis (`u_axis_vector`, right-handed), from
/// the gears' `support_vector`s; `None` (equally spaced) when a position is missing.
fn angles(m: &Members, notes: &mut Vec<Note>) -> Option<Vec<f64>> {
    let centre = m.sun.array("support_vector").filter(|v| v.len() == 3);
    let axis = m.sun.array("u_axis_vector").filter(|v| v.len() == 3);
    let offsets: Option<Vec<[f64; 3]>> = m
        .planets
        .iter()
        .map(|c| {
            let (s, o, u) = (c.array("support_vector")?, centre?, axis?);
            let r = [s.first()? - o[0], s.get(1)? - o[1], s.get(2)? - o[2]];
            let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
            let along = (r[0] * u[0] + r[1] * u[1] + r[2] * u[2]) / (n * n);
            Some([
                r[0] - along * u[0],
                r[1] - along * u[1],
                r[2] - along * u[2],
            ])
        })
        .collect();
    let (Some(r), Some(u)) = (offsets, axis) else {
        notes.push(Note::new(
            NoteKind::Default,
            None,
            Some("support_vector"),
            "the planets' positions are not all given: equally spaced (gearmesh's default)",
        ));
        return None;
    };
    let mut deg: Vec<f64> = r.iter().map(|rn| angle_between(&r[0], rn, u)).collect();
    for a in &mut deg {
        *a = ((*a / ANGLE_TOLERANCE_DEG).round() * ANGLE_TOLERANCE_DEG).rem_euclid(360.0);
        if (*a - 360.0).abs() < ANGLE_TOLERANCE_DEG {
            *a = 0.0;
        }
    }
    deg.sort_by(f64::total_cmp);
    notes.push(Note::new(NoteKind::Info, None, Some("support_vector"), "the planets' angles from planet 1 about the sun's u_axis_vector (right-handed) from their support_vector; gearmesh measures them in the sense the sun turns relative to the carrier: for unequal spacing check that sense"));
    Some(deg)
}

/// The angle (degrees, [0, 360)) from `a` to `b` about `u`, both perpendicular to it.
fn angle_between(a: &[f64; 3], b: &[f64; 3], u: &[f64]) -> f64 {
    let cross = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    let sin = (cross[0] * u[0] + cross[1] * u[1] + cross[2] * u[2]) / n;
    let cos = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    sin.atan2(cos).to_degrees().rem_euclid(360.0)
}

/// The fixed member: the one whose shaft (`central_shaft` carrying the sun or the ring,
/// `planet_carrier_shaft` the carrier) is joined to the `gear_casing` by a coupling (a `side`
/// relation whose assembly is a `coupling` or an engaged `switchable_coupling`); else the ring,
/// noted.
fn fixed(
    doc: &Document,
    m: &Members,
    p: &Component,
    notes: &mut Vec<Note>,
) -> (&'static str, bool) {
    let shafts = |kind: &str| -> Vec<u64> {
        doc.relations
            .iter()
            .filter(|r| r.kind == kind && r.role("planetary_stage") == Some(p.id))
            .filter_map(|r| r.role("shaft"))
            .collect()
    };
    let carries = |shaft: u64, gear: u64| {
        doc.relations.iter().any(|r| {
            r.kind == "assembly"
                && r.role("assembly") == Some(shaft)
                && r.role("part") == Some(gear)
        })
    };
    let central = shafts("central_shaft");
    let mut found = Vec::new();
    for (member, list) in [
        (
            "sun",
            central
                .iter()
                .copied()
                .filter(|s| carries(*s, m.sun.id))
                .collect::<Vec<_>>(),
        ),
        (
            "ring",
            central
                .iter()
                .copied()
                .filter(|s| carries(*s, m.ring.id))
                .collect(),
        ),
        ("carrier", shafts("planet_carrier_shaft")),
    ] {
        if list.iter().any(|s| grounded(doc, *s)) {
            found.push(member);
        }
    }
    match found.as_slice() {
        [one] => {
            notes.push(Note::new(
                NoteKind::Info,
                None,
                None,
                format!("fixed = \"{one}\": its shaft is coupled to the gear_casing"),
            ));
            (one, true)
        }
        _ => {
            notes.push(Note::new(
                NoteKind::Default,
                Some(p),
                None,
                format!(
                    "{}: fixed = \"ring\" (gearmesh's default)",
                    if found.is_empty() {
                        "no member's shaft is coupled to the gear_casing"
                    } else {
                        "more than one member is coupled to the gear_casing"
                    }
                ),
            ));
            ("ring", false)
        }
    }
}

/// Whether `shaft` is joined to the gear casing by a coupling (not a bearing).
fn grounded(doc: &Document, shaft: u64) -> bool {
    doc.relations
        .iter()
        .filter(|r| r.kind == "side" && r.role("inner_part") == Some(shaft))
        .any(|r| {
            let casing = r
                .role("outer_part")
                .and_then(|c| doc.component(c))
                .is_some_and(|c| c.kind == "gear_casing");
            let coupling = r
                .role("assembly")
                .and_then(|c| doc.component(c))
                .is_some_and(|c| {
                    c.kind == "coupling"
                        || (c.kind == "switchable_coupling"
                            && c.text("is_engaged").is_none_or(|e| e != "false"))
                });
            casing && coupling
        })
}
