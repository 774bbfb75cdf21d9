//! Planetary gear sets (issue 27, docs/model.md §26, docs/input.md §8): N identical planets
//! between a sun and a ring, each planet in a sun–planet (external) and a planet–ring (internal)
//! mesh, every mesh solved by the pair engine at its own phase and load.
//!
//! ```toml
//! [planetary]
//! planets = 3                  # N, equally spaced unless planet_angles_deg is given
//! fixed = "ring"               # "ring", "carrier" or "sun"
//!
//! [planetary.sun]              # the keys of [pinion]
//! teeth = 24
//! bore_radius_mm = 10.0
//! [planetary.planet]
//! teeth = 36
//! bore_radius_mm = 12.0
//! [planetary.ring]             # internal = true implied
//! teeth = 96
//! rim_outer_radius_mm = 110.0
//!
//! [pair]                       # module, pressure and helix angle, face width: both meshes
//! module_mm = 2.0
//! face_width_mm = 20.0
//!
//! [load]
//! torque_nm = 300.0            # on the sun
//! ```
//!
//! Data flow: the file → [`PlanetarySet`] (the header checked, the two meshes as validated
//! [`Analysis`] values, the set's geometry checked) → [`PlanetarySet::solve`] (the engine's
//! driver per mesh, the load sharing, the phased net excitation, the modes) → [`SetResult`].

pub mod dynamics;
pub mod excitation;
pub mod input;
pub mod modes;
pub mod phasing;
pub mod sharing;
mod solve;

use std::f64::consts::PI;

use crate::problems::{shown, InputError, InputProblem};
use crate::spec::InputSpec;
use crate::Analysis;
use input::problem;
pub use input::{Fixed, Header};
pub use phasing::MeshPhases;
pub use solve::{MeshKind, MeshResult, SetResult};

/// The top-level tables of a set file.
pub const SET_TABLES: [&str; 6] = ["planetary", "pair", "load", "model", "sweep", "dynamics"];
/// The sun–planet and planet–ring centre distances must agree to this (m).
pub const CENTRE_DISTANCE_TOLERANCE: f64 = 1e-7;

/// True when TOML `text` is a planetary set file (it has `[planetary]`).
pub fn is_planetary_text(text: &str) -> bool {
    text.len() <= crate::spec::MAX_INPUT_BYTES
        && toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("planetary"))
}

/// A validated planetary set.
#[derive(Debug, Clone)]
pub struct PlanetarySet {
    header: Header,
    torque_nm: f64,
    sun_planet: Analysis,
    planet_ring: Analysis,
    specs: [InputSpec; 2],
    phases: MeshPhases,
    dynamics: Option<dynamics::SetDynamicsConfig>,
}

impl PlanetarySet {
    /// The `[planetary]` header (angles in rad, pin errors in m).
    pub fn header(&self) -> &Header {
        &self.header
    }

    /// Number of planets N.
    pub fn planets(&self) -> usize {
        self.header.angles.len()
    }

    /// Torque on the sun T_s (N·m).
    pub fn torque_nm(&self) -> f64 {
        self.torque_nm
    }

    /// The sun–planet pair (pinion = sun, gear = planet) at the equal share T_s/N.
    pub fn sun_planet(&self) -> &Analysis {
        &self.sun_planet
    }

    /// The planet–ring pair (pinion = planet, gear = ring, internal) at the equal share.
    pub fn planet_ring(&self) -> &Analysis {
        &self.planet_ring
    }

    /// The two pairs' inputs as built from the set file (sun–planet, planet–ring).
    pub fn pair_specs(&self) -> &[InputSpec; 2] {
        &self.specs
    }

    /// The mesh phases (docs/model.md §26.2).
    pub fn phases(&self) -> &MeshPhases {
        &self.phases
    }

    /// Teeth (z_s, z_p, z_r).
    pub fn teeth(&self) -> (u32, u32, u32) {
        let (sp, pr) = (self.sun_planet.pair(), self.planet_ring.pair());
        (sp.pinion.teeth, sp.gear.teeth, pr.gear.teeth)
    }

    /// Carrier radius a (m): the common centre distance.
    pub fn carrier_radius(&self) -> f64 {
        self.sun_planet.pair().center_distance
    }

    /// Speed ratio input/output of the set with its fixed member (ideal kinematics, Willis):
    /// ring fixed 1 + z_r/z_s (sun → carrier), carrier fixed −z_r/z_s (sun → ring), sun fixed
    /// 1/(1 + z_s/z_r) (carrier → ring).
    pub fn ratio(&self) -> f64 {
        let (zs, _, zr) = self.teeth();
        let (zs, zr) = (f64::from(zs), f64::from(zr));
        match self.header.fixed {
            Fixed::Ring => 1.0 + zr / zs,
            Fixed::Carrier => -zr / zs,
            Fixed::Sun => 1.0 / (1.0 + zs / zr),
        }
    }

    /// Mesh cycles per revolution of the input member (the sun, or the carrier with the sun
    /// fixed), z_s |n_s − n_c|/n_in: ring fixed z_s z_r/(z_s + z_r), carrier fixed z_s, sun
    /// fixed z_s.
    pub fn mesh_cycles_per_input_revolution(&self) -> f64 {
        let (zs, _, zr) = self.teeth();
        let (zs, zr) = (f64::from(zs), f64::from(zr));
        match self.header.fixed {
            Fixed::Ring => zs * zr / (zs + zr),
            Fixed::Carrier | Fixed::Sun => zs,
        }
    }

    /// Mesh frequency f_m = z_s |n_s − n_c|/60 (Hz) at `planetary.input_speed_rpm`
    /// ([`Self::mesh_cycles_per_input_revolution`] × n_in/60).
    pub fn mesh_frequency_hz(&self) -> Option<f64> {
        self.header
            .input_speed_rpm
            .map(|n| self.mesh_cycles_per_input_revolution() * n / 60.0)
    }

    /// The validated `[dynamics]` of the set file, if it has one.
    pub fn dynamics(&self) -> Option<&dynamics::SetDynamicsConfig> {
        self.dynamics.as_ref()
    }

    /// Mesh names in output order: `sun-planet n` for n = 1 … N, then `planet n-ring`.
    pub fn mesh_names(&self) -> Vec<String> {
        let n = self.planets();
        (1..=n)
            .map(|i| format!("sun-planet {i}"))
            .chain((1..=n).map(|i| format!("planet {i}-ring")))
            .collect()
    }

    /// Parses and validates a set file: every problem of `[planetary]`, of the two meshes (keys
    /// `planetary.sun.…`, `planetary.planet.…`, `planetary.ring.…`) and of the set's geometry
    /// (centre distances, assembly, neighbouring planets) at once.
    pub fn parse(text: &str) -> Result<Self, InputError> {
        let table = crate::spec::parse_table(text)?;
        let mut out = Vec::new();
        check_top_level(&table, &mut out);
        let empty = toml::Table::new();
        let set = match table.get("planetary") {
            Some(toml::Value::Table(t)) => t,
            Some(v) => {
                out.push(problem(
                    "planetary",
                    v.to_string(),
                    "must be a table: [planetary]",
                ));
                &empty
            }
            None => &empty,
        };
        let header = input::header(set, &mut out);
        let torque = sun_torque(&table, &mut out);
        let n = header.as_ref().map_or(1, |h| h.angles.len());
        let pairs = pair_tables(&table, set, torque.unwrap_or(1.0), n, &mut out);
        let analyses = pairs.map(|[sp, pr]| {
            (
                analyse(sp, &SUN_PLANET, &mut out),
                analyse(pr, &PLANET_RING, &mut out),
            )
        });
        let dynamics = table.get("dynamics").and_then(|d| {
            let speed = header.as_ref().and_then(|h| h.input_speed_rpm);
            dynamics::config(d, speed, positions_per_cycle(&table), &mut out)
        });
        let (Some(header), Some(torque), Some((Some(sp), Some(pr)))) = (header, torque, analyses)
        else {
            return Err(InputError {
                problems: dedup(out),
            });
        };
        check_geometry(&header, &sp.1, &pr.1, &mut out);
        if !out.is_empty() {
            return Err(InputError {
                problems: dedup(out),
            });
        }
        let phases = MeshPhases::new(sp.1.pair(), pr.1.pair(), &header.angles);
        Ok(Self {
            header,
            torque_nm: torque,
            sun_planet: sp.1,
            planet_ring: pr.1,
            specs: [sp.0, pr.0],
            phases,
            dynamics,
        })
    }

    /// [`Self::parse`] of a file named `name` (an import's output): its problems keyed
    /// `NAME: key`, so that those of several files can be reported at once.
    pub fn parse_named(name: &str, text: &str) -> Result<Self, Vec<InputProblem>> {
        Self::parse(text).map_err(|e| {
            e.problems
                .into_iter()
                .map(|mut p| {
                    p.key = format!("{name}: {}", p.key);
                    p
                })
                .collect()
        })
    }

    /// The same set with other pin errors (m, one per planet): K_γ against pin error.
    pub fn with_pin_errors(&self, tangential_m: Vec<f64>, radial_m: Vec<f64>) -> Self {
        let mut s = self.clone();
        s.header.pin_tangential = tangential_m;
        s.header.pin_radial = radial_m;
        s
    }
}

/// `sweep.positions_per_cycle` as given, else the engine's default (its own problems are the
/// pairs').
fn positions_per_cycle(table: &toml::Table) -> usize {
    table
        .get("sweep")
        .and_then(|s| s.get("positions_per_cycle"))
        .and_then(toml::Value::as_integer)
        .and_then(|n| usize::try_from(n).ok())
        .unwrap_or(crate::spec::SweepSpec::default().positions_per_cycle as usize)
}

/// How a pair's problem keys map onto the set file.
struct Roles {
    pinion: &'static str,
    gear: &'static str,
}
const SUN_PLANET: Roles = Roles {
    pinion: "planetary.sun",
    gear: "planetary.planet",
};
const PLANET_RING: Roles = Roles {
    pinion: "planetary.planet",
    gear: "planetary.ring",
};

fn renamed(mut p: InputProblem, roles: &Roles) -> InputProblem {
    for (from, to) in [("pinion", roles.pinion), ("gear", roles.gear)] {
        if p.key == from
            || p.key.starts_with(&format!("{from}."))
            || p.key.starts_with(&format!("{from}["))
        {
            p.key = format!("{to}{}", &p.key[from.len()..]);
        }
    }
    p.location = None;
    p
}

/// Each problem once (the planet appears in both meshes).
fn dedup(problems: Vec<InputProblem>) -> Vec<InputProblem> {
    let mut out: Vec<InputProblem> = Vec::new();
    for p in problems {
        if !out.iter().any(|q| q.key == p.key && q.message == p.message) {
            out.push(p);
        }
    }
    out
}

/// A pair's table checked as a pair file and validated.
fn analyse(
    table: toml::Table,
    roles: &Roles,
    out: &mut Vec<InputProblem>,
) -> Option<(InputSpec, Analysis)> {
    let text = toml::to_string(&table).unwrap_or_default();
    let spec = match crate::spec::parse_toml(&text) {
        Ok(s) => s,
        Err(e) => {
            out.extend(e.problems.into_iter().map(|p| renamed(p, roles)));
            return None;
        }
    };
    match Analysis::try_from(&spec) {
        Ok(a) => Some((spec, a)),
        Err(e) => {
            out.extend(e.problems.into_iter().map(|p| renamed(p, roles)));
            None
        }
    }
}

fn check_top_level(table: &toml::Table, out: &mut Vec<InputProblem>) {
    for k in table.keys().filter(|k| !SET_TABLES.contains(&k.as_str())) {
        out.push(problem(k, "", format!("is not a key of a planetary set file: it holds [{}] (the gears in [planetary.sun], [planetary.planet], [planetary.ring])", SET_TABLES.join("], ["))));
    }
    if !table.contains_key("planetary") {
        out.push(problem("planetary", "", "is required in a set file"));
    }
    if let Some(toml::Value::Table(s)) = table.get("sweep") {
        for k in s.keys().filter(|k| k.as_str() != "positions_per_cycle") {
            out.push(problem(&format!("sweep.{k}"), "", "a planetary set solves one mesh cycle per mesh (the set's mesh period); [sweep] takes positions_per_cycle only"));
        }
    }
    if let Some(toml::Value::Table(l)) = table.get("load") {
        for k in l.keys().filter(|k| k.as_str() != "torque_nm") {
            out.push(problem(
                &format!("load.{k}"),
                "",
                "[load] of a planetary set has torque_nm only (the torque on the sun, N·m)",
            ));
        }
    }
}

fn sun_torque(table: &toml::Table, out: &mut Vec<InputProblem>) -> Option<f64> {
    let range = crate::keys::range("load.torque_nm");
    let v = table.get("load").and_then(|l| l.get("torque_nm"));
    let x = match v {
        None => {
            out.push(problem(
                "load.torque_nm",
                "",
                "is required: the torque on the sun (N·m)",
            ));
            return None;
        }
        Some(toml::Value::Float(f)) => *f,
        Some(toml::Value::Integer(i)) => *i as f64,
        Some(v) => {
            out.push(problem(
                "load.torque_nm",
                v.to_string(),
                format!("must be a number in {range} N·m"),
            ));
            return None;
        }
    };
    if !range.contains(x) {
        out.push(problem(
            "load.torque_nm",
            shown(x),
            format!("must be a finite number in {range} N·m"),
        ));
        return None;
    }
    Some(x)
}

fn gear_table<'a>(
    set: &'a toml::Table,
    name: &str,
    out: &mut Vec<InputProblem>,
) -> Option<&'a toml::Table> {
    match set.get(name) {
        Some(toml::Value::Table(t)) => Some(t),
        Some(v) => {
            out.push(problem(
                &format!("planetary.{name}"),
                v.to_string(),
                "must be a table with the keys of [pinion]/[gear]",
            ));
            None
        }
        None => {
            out.push(problem(
                &format!("planetary.{name}"),
                "",
                format!(
                    "is required: [planetary.{name}] with the keys of [pinion]/[gear] (teeth, …)"
                ),
            ));
            None
        }
    }
}

/// The sun–planet and planet–ring pairs' tables: the shared [pair], [model], [sweep]; the
/// pinion torque T_s/N on the sun and T_s z_p/(N z_s) on the planet (equal shares).
fn pair_tables(
    table: &toml::Table,
    set: &toml::Table,
    torque: f64,
    n: usize,
    out: &mut Vec<InputProblem>,
) -> Option<[toml::Table; 2]> {
    let sun = gear_table(set, "sun", out);
    let planet = gear_table(set, "planet", out);
    let ring = gear_table(set, "ring", out);
    let (sun, planet, ring) = (sun?.clone(), planet?.clone(), ring?);
    let mut ring = ring.clone();
    match ring.get("internal") {
        None => {
            ring.insert("internal".into(), toml::Value::Boolean(true));
        }
        Some(toml::Value::Boolean(true)) => {}
        Some(v) => {
            out.push(problem(
                "planetary.ring.internal",
                v.to_string(),
                "the ring is an internal gear: leave internal out or set it true",
            ));
            return None;
        }
    }
    let teeth = |t: &toml::Table| {
        t.get("teeth")
            .and_then(toml::Value::as_integer)
            .filter(|&z| z > 0)
            .map(|z| z as f64)
    };
    let share = torque / n as f64;
    let ratio = match (teeth(&sun), teeth(&planet)) {
        (Some(zs), Some(zp)) => zp / zs,
        _ => 1.0,
    };
    let build = |pinion: toml::Table, gear: toml::Table, t: f64| {
        let mut p = toml::Table::new();
        for k in ["pair", "model", "sweep"] {
            if let Some(v) = table.get(k) {
                p.insert(k.into(), v.clone());
            }
        }
        p.insert("pinion".into(), toml::Value::Table(pinion));
        p.insert("gear".into(), toml::Value::Table(gear));
        let mut load = toml::Table::new();
        load.insert("torque_nm".into(), toml::Value::Float(t));
        p.insert("load".into(), toml::Value::Table(load));
        p
    };
    Some([
        build(sun, planet.clone(), share),
        build(planet, ring, share * ratio),
    ])
}

/// The set's own geometry: one centre distance, the assembly condition, neighbouring planets.
fn check_geometry(h: &Header, sp: &Analysis, pr: &Analysis, out: &mut Vec<InputProblem>) {
    let (a, b) = (sp.pair(), pr.pair());
    let (zs, zp, zr) = (a.pinion.teeth, a.gear.teeth, b.gear.teeth);
    if (a.center_distance - b.center_distance).abs() > CENTRE_DISTANCE_TOLERANCE {
        out.push(problem("planetary.ring.teeth", zr.to_string(), format!(
            "the sun–planet centre distance {} mm and the planet–ring one {} mm differ: the planets need one carrier radius. Without profile shifts z_r = z_s + 2 z_p = {}; with shifts (x_s + x_p for the sun mesh, x_p + x_r for the ring mesh) the two zero-backlash distances must agree, or give pair.center_distance_mm",
            shown(a.center_distance * 1e3), shown(b.center_distance * 1e3), zs + 2 * zp)));
    }
    assembly_problems(h, zs, zr, out);
    // Neighbouring planets: their tip circles must not touch, 2a sin(Δψ/2) > 2 R_a,p.
    let n = h.angles.len();
    let gap = (0..n)
        .map(|i| {
            if i + 1 < n {
                h.angles[i + 1] - h.angles[i]
            } else {
                2.0 * PI - h.angles[i] + h.angles[0]
            }
        })
        .fold(f64::INFINITY, f64::min);
    let spacing = 2.0 * a.center_distance * (gap / 2.0).sin();
    let tip = 2.0 * a.gear.tip_radius;
    if spacing <= tip {
        let key = if h.angles_given {
            "planetary.planet_angles_deg"
        } else {
            "planetary.planets"
        };
        out.push(problem(key, format!("{n} planets"), format!(
            "neighbouring planets collide: their centres are 2a sin(Δψ/2) = {} mm apart at the closest (Δψ = {}°), less than the planet's tip diameter {} mm; use fewer planets or spread them",
            shown(spacing * 1e3), shown(gap.to_degrees()), shown(tip * 1e3))));
    }
}

/// (z_s + z_r)(ψ_n − ψ_1)/(2π) an integer for every planet (Parker & Lin 2004).
fn assembly_problems(h: &Header, zs: u32, zr: u32, out: &mut Vec<InputProblem>) {
    let n = h.angles.len();
    let sum = zs + zr;
    if !h.angles_given {
        if sum % n as u32 != 0 {
            out.push(problem("planetary.planets", n.to_string(), format!(
                "{n} equally spaced planets cannot be assembled: (z_s + z_r)/N = ({zs} + {zr})/{n} = {} is not an integer (Parker & Lin 2004). Choose N dividing {sum}, or give planet_angles_deg with (z_s + z_r) ψ_n/360° an integer (multiples of 360°/{sum} = {}°)",
                shown(f64::from(sum) / n as f64), shown(360.0 / f64::from(sum)))));
        }
        return;
    }
    for (i, &psi) in h.angles.iter().enumerate().skip(1) {
        let (q, whole) = phasing::assembly(zs, zr, psi - h.angles[0]);
        if !whole {
            let near = q.round() * 360.0 / f64::from(sum) + h.angles[0].to_degrees();
            out.push(problem(&format!("planetary.planet_angles_deg[{}]", i + 1), shown(psi.to_degrees()), format!(
                "planet {} cannot be assembled there: (z_s + z_r) ψ/360° = {sum} × {}°/360° = {} is not an integer (Parker & Lin 2004); the nearest position is {}°",
                i + 1, shown((psi - h.angles[0]).to_degrees()), shown(q), shown(near))));
        }
    }
}
