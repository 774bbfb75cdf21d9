//! The `[planetary]` table of a set file, read and checked (docs/input.md §8): every problem at
//! once, each naming its key, the value and the valid range.

use std::f64::consts::PI;

use crate::problems::{shown, InputProblem, Range};

/// Most planets of one set.
pub const MAX_PLANETS: usize = 16;
/// Range of `planetary.pin_error_tangential_um` and `pin_error_radial_um` (µm).
pub const PIN_ERROR_RANGE: Range = Range::closed(-1000.0, 1000.0);
/// Range of the stiffness keys (N/m): `bearing_stiffness_n_per_m`, …
pub const STIFFNESS_RANGE: Range = Range::closed(0.0, 1e13);
/// Range of `carrier_mass_kg` and `carrier_inertia_kg_m2`.
pub const MASS_RANGE: Range = Range::left_open(0.0, 1e6);
/// Range of `planetary.input_speed_rpm`: that of `dynamics.speed_rpm`.
pub const SPEED_RANGE: Range = crate::keys::range("dynamics.speed_rpm");
/// Default central-member bearing and planet pin stiffness (N/m), the order of Lin & Parker
/// (1999)'s example system.
pub const DEFAULT_BEARING_STIFFNESS: f64 = 1e8;
/// Default torsional support of the fixed member (N/m on u = θ r), Lin & Parker's order.
pub const DEFAULT_FIXED_TORSIONAL_STIFFNESS: f64 = 1e9;

/// The keys of `[planetary]` (besides the gear tables `sun`, `planet`, `ring`).
pub const PLANETARY_KEYS: [&str; 12] = [
    "planets",
    "planet_angles_deg",
    "fixed",
    "floating_sun",
    "pin_error_tangential_um",
    "pin_error_radial_um",
    "input_speed_rpm",
    "bearing_stiffness_n_per_m",
    "planet_bearing_stiffness_n_per_m",
    "fixed_torsional_stiffness_n_per_m",
    "carrier_mass_kg",
    "carrier_inertia_kg_m2",
];
/// The gear tables of `[planetary]`.
pub const GEAR_TABLES: [&str; 3] = ["sun", "planet", "ring"];

/// Which member is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Fixed {
    /// The ring (sun in, carrier out: a planetary reduction).
    #[default]
    Ring,
    /// The carrier (sun in, ring out: a star set).
    Carrier,
    /// The sun (ring or carrier in).
    Sun,
}

impl Fixed {
    /// `ring`, `carrier`, `sun`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Ring => "ring",
            Self::Carrier => "carrier",
            Self::Sun => "sun",
        }
    }
}

/// The `[planetary]` header, in SI.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Header {
    /// Planet angles ψ_n (rad), planet 1 first.
    pub angles: Vec<f64>,
    /// Whether the angles were given (else equally spaced).
    pub angles_given: bool,
    /// The held member.
    pub fixed: Fixed,
    /// The sun without radial bearing stiffness.
    pub floating_sun: bool,
    /// Tangential pin errors (m).
    pub pin_tangential: Vec<f64>,
    /// Radial pin errors (m).
    pub pin_radial: Vec<f64>,
    /// Speed of the input member (rpm): the sun, or the carrier when the sun is fixed.
    pub input_speed_rpm: Option<f64>,
    /// Central bearing stiffness (N/m).
    pub bearing_stiffness: f64,
    /// Planet pin stiffness (N/m).
    pub planet_bearing_stiffness: f64,
    /// Torsional support of the fixed member (N/m on u).
    pub fixed_torsional_stiffness: f64,
    /// Carrier mass (kg), if given.
    pub carrier_mass: Option<f64>,
    /// Carrier inertia (kg·m²), if given.
    pub carrier_inertia: Option<f64>,
}

pub(crate) fn problem(
    key: &str,
    value: impl Into<String>,
    message: impl Into<String>,
) -> InputProblem {
    InputProblem {
        key: key.into(),
        value: value.into(),
        message: message.into(),
        location: None,
    }
}

fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// An optional number in `range`.
fn ranged(
    t: &toml::Table,
    key: &str,
    range: Range,
    unit: &str,
    out: &mut Vec<InputProblem>,
) -> Option<f64> {
    let v = t.get(key)?;
    let full = format!("planetary.{key}");
    match number(v) {
        Some(x) if range.contains(x) => Some(x),
        Some(x) => {
            out.push(problem(
                &full,
                shown(x),
                format!("must be a finite number in {range} {unit}"),
            ));
            None
        }
        None => {
            out.push(problem(
                &full,
                v.to_string(),
                format!("must be a number in {range} {unit}"),
            ));
            None
        }
    }
}

/// A list of `n` numbers in `range` (None: absent or wrong).
fn list(
    t: &toml::Table,
    key: &str,
    n: usize,
    range: Range,
    unit: &str,
    out: &mut Vec<InputProblem>,
) -> Option<Vec<f64>> {
    let v = t.get(key)?;
    let full = format!("planetary.{key}");
    let toml::Value::Array(a) = v else {
        out.push(problem(
            &full,
            v.to_string(),
            format!("must be a list of {n} numbers (one per planet) in {range} {unit}"),
        ));
        return None;
    };
    if a.len() != n {
        out.push(problem(
            &full,
            v.to_string(),
            format!(
                "must have one value per planet: {n} (planetary.planets), not {}",
                a.len()
            ),
        ));
        return None;
    }
    let mut ok = true;
    let vals: Vec<f64> = a
        .iter()
        .enumerate()
        .map(|(i, x)| match number(x) {
            Some(x) if range.contains(x) => x,
            _ => {
                ok = false;
                out.push(problem(
                    &format!("{full}[{}]", i + 1),
                    x.to_string(),
                    format!("must be a finite number in {range} {unit}"),
                ));
                0.0
            }
        })
        .collect();
    ok.then_some(vals)
}

fn unknown_keys(t: &toml::Table, out: &mut Vec<InputProblem>) {
    let known: Vec<&str> = PLANETARY_KEYS.iter().chain(&GEAR_TABLES).copied().collect();
    for k in t.keys().filter(|k| !known.contains(&k.as_str())) {
        let near = known
            .iter()
            .min_by_key(|u| crate::keys::edit_distance(k, u))
            .unwrap_or(&"planets");
        out.push(problem(&format!("planetary.{k}"), "", format!("unknown key (did you mean `planetary.{near}`?); [planetary] has {}, and the tables [planetary.sun], [planetary.planet], [planetary.ring]", PLANETARY_KEYS.join(", "))));
    }
}

/// The number of planets: 2 … [`MAX_PLANETS`].
fn planets(t: &toml::Table, out: &mut Vec<InputProblem>) -> Option<usize> {
    let range = format!("an integer in [2, {MAX_PLANETS}]");
    match t.get("planets") {
        None => {
            out.push(problem(
                "planetary.planets",
                "",
                format!("is required: the number of planets N, {range}"),
            ));
            None
        }
        Some(toml::Value::Integer(n)) if (2..=MAX_PLANETS as i64).contains(n) => Some(*n as usize),
        Some(v) => {
            out.push(problem(
                "planetary.planets",
                v.to_string(),
                format!("must be {range}"),
            ));
            None
        }
    }
}

/// Planet angles: given (strictly increasing in [0, 360) °) or equally spaced 2π(n − 1)/N.
fn angles(t: &toml::Table, n: usize, out: &mut Vec<InputProblem>) -> (Vec<f64>, bool) {
    let equal = (0..n).map(|i| 2.0 * PI * i as f64 / n as f64).collect();
    let Some(deg) = list(
        t,
        "planet_angles_deg",
        n,
        Range::right_open(0.0, 360.0),
        "°",
        out,
    ) else {
        return (equal, false);
    };
    if deg.windows(2).any(|w| w[1] <= w[0]) {
        out.push(problem("planetary.planet_angles_deg", format!("{deg:?}"), "must increase strictly from planet 1 (planets numbered in the sense the sun turns relative to the carrier)"));
        return (equal, false);
    }
    (deg.iter().map(|d| d.to_radians()).collect(), true)
}

fn fixed(t: &toml::Table, out: &mut Vec<InputProblem>) -> Fixed {
    match t.get("fixed") {
        None => Fixed::Ring,
        Some(toml::Value::String(s)) if s == "ring" => Fixed::Ring,
        Some(toml::Value::String(s)) if s == "carrier" => Fixed::Carrier,
        Some(toml::Value::String(s)) if s == "sun" => Fixed::Sun,
        Some(v) => {
            out.push(problem(
                "planetary.fixed",
                v.to_string(),
                "must be \"ring\", \"carrier\" or \"sun\" (the member held)",
            ));
            Fixed::Ring
        }
    }
}

fn boolean(t: &toml::Table, key: &str, out: &mut Vec<InputProblem>) -> bool {
    match t.get(key) {
        None => false,
        Some(toml::Value::Boolean(b)) => *b,
        Some(v) => {
            out.push(problem(
                &format!("planetary.{key}"),
                v.to_string(),
                "must be true or false",
            ));
            false
        }
    }
}

/// Reads `[planetary]` (without its gear tables); `None` without a valid number of planets.
pub fn header(t: &toml::Table, out: &mut Vec<InputProblem>) -> Option<Header> {
    unknown_keys(t, out);
    let n = planets(t, out);
    let fixed = fixed(t, out);
    let floating_sun = boolean(t, "floating_sun", out);
    let speed = ranged(t, "input_speed_rpm", SPEED_RANGE, "rpm", out);
    let stiff = |k: &str, d: f64, out: &mut Vec<InputProblem>| {
        ranged(t, k, STIFFNESS_RANGE, "N/m", out).unwrap_or(d)
    };
    let bearing_stiffness = stiff("bearing_stiffness_n_per_m", DEFAULT_BEARING_STIFFNESS, out);
    let planet_bearing_stiffness = stiff(
        "planet_bearing_stiffness_n_per_m",
        DEFAULT_BEARING_STIFFNESS,
        out,
    );
    let fixed_torsional_stiffness = stiff(
        "fixed_torsional_stiffness_n_per_m",
        DEFAULT_FIXED_TORSIONAL_STIFFNESS,
        out,
    );
    let carrier_mass = ranged(t, "carrier_mass_kg", MASS_RANGE, "kg", out);
    let carrier_inertia = ranged(t, "carrier_inertia_kg_m2", MASS_RANGE, "kg·m²", out);
    let n = n?;
    let (angles, angles_given) = angles(t, n, out);
    let pin = |k: &str, out: &mut Vec<InputProblem>| {
        list(t, k, n, PIN_ERROR_RANGE, "µm", out)
            .map_or(vec![0.0; n], |v| v.iter().map(|e| e * 1e-6).collect())
    };
    let pin_tangential = pin("pin_error_tangential_um", out);
    let pin_radial = pin("pin_error_radial_um", out);
    Some(Header {
        angles,
        angles_given,
        fixed,
        floating_sun,
        pin_tangential,
        pin_radial,
        input_speed_rpm: speed,
        bearing_stiffness,
        planet_bearing_stiffness,
        fixed_torsional_stiffness,
        carrier_mass,
        carrier_inertia,
    })
}
