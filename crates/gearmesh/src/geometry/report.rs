//! The derived geometry in engineering units, as the front ends report it (`summary.json`,
//! `gearmesh check`, the Python `geometry()`).

use super::{Gear, GearPair};

/// One gear's derived geometry (mm, rad).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GearReport {
    /// Number of teeth z.
    pub teeth: u32,
    /// Pitch radius R (mm).
    pub pitch_radius_mm: f64,
    /// Base radius R_b (mm).
    pub base_radius_mm: f64,
    /// Tip radius R_a (mm).
    pub tip_radius_mm: f64,
    /// Root radius R_f (mm).
    pub root_radius_mm: f64,
    /// Hub bore radius r_int (mm).
    pub bore_radius_mm: f64,
    /// Half tooth angle on the base circle α2 (rad).
    pub half_tooth_angle_base_rad: f64,
    /// Half tooth angle at the root θf (rad).
    pub root_half_angle_rad: f64,
    /// Root thickness S_f (mm).
    pub root_thickness_mm: f64,
    /// hf = R_f/r_int.
    pub hf: f64,
    /// R_f < R_b (the straight root segment of Chen & Shao).
    pub root_below_base_circle: bool,
}

impl From<&Gear> for GearReport {
    fn from(g: &Gear) -> Self {
        Self {
            teeth: g.teeth,
            pitch_radius_mm: g.pitch_radius * 1e3,
            base_radius_mm: g.base_radius * 1e3,
            tip_radius_mm: g.tip_radius * 1e3,
            root_radius_mm: g.root_radius * 1e3,
            bore_radius_mm: g.bore_radius * 1e3,
            half_tooth_angle_base_rad: g.alpha2,
            root_half_angle_rad: g.theta_f,
            root_thickness_mm: g.root_thickness * 1e3,
            hf: g.hf(),
            root_below_base_circle: g.root_radius < g.base_radius,
        }
    }
}

/// The pair's derived geometry and kinematics (mm, degrees).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PairReport {
    /// Operating centre distance a (mm).
    pub center_distance_mm: f64,
    /// Working pressure angle α_w (degrees).
    pub working_pressure_angle_deg: f64,
    /// N1N2 (mm).
    pub n1n2_mm: f64,
    /// Start of contact s_A (mm).
    pub s_a_mm: f64,
    /// End of contact s_E (mm).
    pub s_e_mm: f64,
    /// Base pitch p_b (mm).
    pub base_pitch_mm: f64,
    /// Contact ratio ε.
    pub contact_ratio: f64,
    /// The pinion.
    pub pinion: GearReport,
    /// The gear.
    pub gear: GearReport,
}

impl From<&GearPair> for PairReport {
    fn from(p: &GearPair) -> Self {
        Self {
            center_distance_mm: p.center_distance * 1e3,
            working_pressure_angle_deg: p.working_pressure_angle.to_degrees(),
            n1n2_mm: p.n1n2 * 1e3,
            s_a_mm: p.s_a * 1e3,
            s_e_mm: p.s_e * 1e3,
            base_pitch_mm: p.base_pitch * 1e3,
            contact_ratio: p.contact_ratio,
            pinion: GearReport::from(&p.pinion),
            gear: GearReport::from(&p.gear),
        }
    }
}
