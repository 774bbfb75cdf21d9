//! Tooth profile deviations along the line of action (MODEL.md §7): tip relief (Chen & Shao
//! 2013), the harmonic profile error of Eq. (23), and tabulated (measured) deviations.
//!
//! Convention: e ≥ 0 is material removed (contact delayed), in metres along the LOA.

use crate::geometry::{GearPair, Side};

/// Where the relief length La is measured (MODEL.md §7, setting `length_measure`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LengthMeasure {
    /// Relief starts at radius R_a − La (default; reproduces the paper's optimum length).
    #[default]
    Radial,
    /// Relief starts La before the tip on the line of action.
    LineOfAction,
    /// Relief starts La of involute arc length below the tip.
    ProfileArc,
}

/// Relief shape e = Ca ξ^n.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReliefShape {
    /// n = 1 (default).
    #[default]
    Linear,
    /// n = 2.
    Parabolic,
}

impl ReliefShape {
    fn exponent(self) -> i32 {
        match self {
            Self::Linear => 1,
            Self::Parabolic => 2,
        }
    }
}

/// Tip relief of one gear.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TipRelief {
    /// Amplitude at the tip Ca (m).
    pub amplitude: f64,
    /// Length La (m), measured as `measure` says.
    pub length: f64,
    /// Where La is measured.
    pub measure: LengthMeasure,
    /// Linear or parabolic.
    pub shape: ReliefShape,
}

/// One harmonic of the profile error of Eq. (23).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Harmonic {
    /// Order j.
    pub order: u32,
    /// Amplitude A_j (m).
    pub amplitude: f64,
    /// Phase φ_j (rad).
    pub phase: f64,
}

/// A measured deviation of one gear: roll length of that gear (m, distance from its own base
/// tangent point, ascending) → deviation (m), linearly interpolated, constant beyond the ends.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ProfileTable {
    /// Roll lengths (m), strictly increasing.
    pub roll: Vec<f64>,
    /// Deviations (m).
    pub deviation: Vec<f64>,
}

impl ProfileTable {
    /// Linear interpolation at roll length `r`, clamped to the end values.
    pub fn eval(&self, r: f64) -> f64 {
        let n = self.roll.len();
        if n == 0 {
            return 0.0;
        }
        if r <= self.roll[0] {
            return self.deviation[0];
        }
        if r >= self.roll[n - 1] {
            return self.deviation[n - 1];
        }
        let k = self.roll.partition_point(|&x| x <= r);
        let (x0, x1) = (self.roll[k - 1], self.roll[k]);
        let (y0, y1) = (self.deviation[k - 1], self.deviation[k]);
        y0 + (y1 - y0) * (r - x0) / (x1 - x0)
    }
}

/// Every deviation of the pair (all teeth of a gear identical).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct Deviations {
    /// Tip relief of the pinion.
    pub pinion_relief: Option<TipRelief>,
    /// Tip relief of the gear.
    pub gear_relief: Option<TipRelief>,
    /// Measured deviation of the pinion.
    pub pinion_table: Option<ProfileTable>,
    /// Measured deviation of the gear.
    pub gear_table: Option<ProfileTable>,
    /// Profile error of Eq. (23), per tooth pair.
    pub profile_error: Vec<Harmonic>,
}

impl Deviations {
    /// True when no deviation is present.
    pub fn is_empty(&self) -> bool {
        self.pinion_relief.is_none()
            && self.gear_relief.is_none()
            && self.pinion_table.is_none()
            && self.gear_table.is_none()
            && self.profile_error.iter().all(|h| h.amplitude == 0.0)
    }
}

/// Relief start on the LOA for the pinion (MODEL.md §7): radial sqrt((R_ap − La)² − R_bp²),
/// LOA s_E − La, arc sqrt(s_E² − 2 R_bp La). May fall below s_A for an over-long relief.
pub fn pinion_relief_start(pair: &GearPair, relief: &TipRelief) -> f64 {
    let rb = pair.pinion.base_radius;
    let la = relief.length;
    match relief.measure {
        LengthMeasure::Radial => ((pair.pinion.tip_radius - la).powi(2) - rb * rb)
            .max(0.0)
            .sqrt(),
        LengthMeasure::LineOfAction => pair.s_e - la,
        LengthMeasure::ProfileArc => (pair.s_e * pair.s_e - 2.0 * rb * la).max(0.0).sqrt(),
    }
}

/// Relief start on the LOA for the gear (MODEL.md §7): radial N1N2 − sqrt((R_ag − La)² − R_bg²),
/// LOA s_A + La, arc N1N2 − sqrt((N1N2 − s_A)² − 2 R_bg La).
pub fn gear_relief_start(pair: &GearPair, relief: &TipRelief) -> f64 {
    let rb = pair.gear.base_radius;
    let la = relief.length;
    match relief.measure {
        LengthMeasure::Radial => {
            pair.n1n2
                - ((pair.gear.tip_radius - la).powi(2) - rb * rb)
                    .max(0.0)
                    .sqrt()
        }
        LengthMeasure::LineOfAction => pair.s_a + la,
        LengthMeasure::ProfileArc => {
            pair.n1n2
                - ((pair.n1n2 - pair.s_a).powi(2) - 2.0 * rb * la)
                    .max(0.0)
                    .sqrt()
        }
    }
}

/// A relief with its start on the LOA resolved, ready to evaluate.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PreparedRelief {
    amplitude: f64,
    start: f64,
    tip: f64,
    exponent: i32,
}

impl PreparedRelief {
    /// e = Ca ξ^n with ξ = (s − start)/(tip − start) clamped to [0, 1] (works for either
    /// direction: the pinion's tip is at s_E, the gear's at s_A).
    #[inline]
    fn eval(&self, s: f64) -> f64 {
        let xi = ((s - self.start) / (self.tip - self.start)).clamp(0.0, 1.0);
        self.amplitude * xi.powi(self.exponent)
    }
}

/// Deviations resolved against a gear pair: evaluate e_p(s), e_g(s) and the profile error.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedDeviations {
    pinion_relief: Option<PreparedRelief>,
    gear_relief: Option<PreparedRelief>,
    pinion_table: Option<ProfileTable>,
    gear_table: Option<ProfileTable>,
    harmonics: Vec<Harmonic>,
    s_a: f64,
    n1n2: f64,
    /// 2π/θ_max scaled to LOA length: 2π R_bp/(θ_max R_bp) with θ_max = ε 2π/z_p.
    phase_per_metre: f64,
}

impl PreparedDeviations {
    /// Resolves `dev` for `pair`.
    pub fn new(pair: &GearPair, dev: &Deviations) -> Self {
        let prep = |r: &TipRelief, start: f64, tip: f64| PreparedRelief {
            amplitude: r.amplitude,
            start,
            tip,
            exponent: r.shape.exponent(),
        };
        let theta_max = pair.contact_ratio * pair.mesh_cycle_angle();
        Self {
            pinion_relief: dev
                .pinion_relief
                .as_ref()
                .map(|r| prep(r, pinion_relief_start(pair, r), pair.s_e)),
            gear_relief: dev
                .gear_relief
                .as_ref()
                .map(|r| prep(r, gear_relief_start(pair, r), pair.s_a)),
            pinion_table: dev.pinion_table.clone(),
            gear_table: dev.gear_table.clone(),
            harmonics: dev.profile_error.clone(),
            s_a: pair.s_a,
            n1n2: pair.n1n2,
            phase_per_metre: 2.0 * std::f64::consts::PI / (theta_max * pair.pinion.base_radius),
        }
    }

    /// Deviation of the pinion tooth at LOA position s (m).
    #[inline]
    pub fn pinion(&self, s: f64) -> f64 {
        self.pinion_relief.map_or(0.0, |r| r.eval(s))
            + self.pinion_table.as_ref().map_or(0.0, |t| t.eval(s))
    }

    /// Deviation of the gear tooth at LOA position s (m).
    #[inline]
    pub fn gear(&self, s: f64) -> f64 {
        self.gear_relief.map_or(0.0, |r| r.eval(s))
            + self
                .gear_table
                .as_ref()
                .map_or(0.0, |t| t.eval(self.n1n2 - s))
    }

    /// Eq. (23): e(θ) = Σ A_j sin(2π j θ/θ_max + φ_j), θ = (s − s_A)/R_bp the pinion rotation
    /// since the pair entered contact, θ_max = ε 2π/z_p (m). Added to the pair, not to a gear.
    #[inline]
    pub fn profile_error(&self, s: f64) -> f64 {
        let x = (s - self.s_a) * self.phase_per_metre;
        self.harmonics
            .iter()
            .map(|h| h.amplitude * (f64::from(h.order) * x + h.phase).sin())
            .sum()
    }

    /// Total deviation of a tooth pair in contact at s, split as (pinion, gear, profile error).
    #[inline]
    pub fn split(&self, s: f64) -> (f64, f64, f64) {
        (self.pinion(s), self.gear(s), self.profile_error(s))
    }

    /// The deviation of `side` at s (relief plus table; the pair's profile error excluded).
    pub fn of(&self, side: Side, s: f64) -> f64 {
        match side {
            Side::Pinion => self.pinion(s),
            Side::Gear => self.gear(s),
        }
    }
}
