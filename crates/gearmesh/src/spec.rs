//! The input a user writes (`PairSpec` and friends, deserialised from TOML) and the checks of its
//! keys, from which [`crate::analysis`] builds an [`crate::Analysis`] whose
//! values already hold every invariant.
//!
//! Engineering units at the edge (mm, µm, MPa, N·m, degrees), converted to SI once here.

use serde::{Deserialize, Serialize};

use crate::deviations::{
    Deviations, Harmonic, LengthMeasure, ProfileTable, ReliefShape, Runout, TipRelief,
    ToothDeviations, ToothOverride,
};
use crate::geometry::{Gear, GearBlank, GearPair, RackProfile, Side, ToothForm};
use crate::mesh_cycle::{Span, Sweep};
use crate::model::{Evaluation, ModelSettings, ToothModulus};
pub(crate) use crate::problems::{line_col, Collector, Range};
pub use crate::problems::{shown, InputError, InputProblem};
use crate::stiffness::coupling::CouplingSide;
use crate::stiffness::foundation::FilletModel;
use crate::stiffness::hertz::ContactModel;

mod fault_checks;
mod helical_checks;
mod rounding;
mod tooth_form_checks;
pub use fault_checks::{BrokenToothSpec, CrackSpec, OneOrMany, SpallSpec};
pub use helical_checks::{EndReliefSpec, LeadCrowningSpec, MisalignmentSpec, DEFAULT_SLICES};
use tooth_form_checks::{check_form_circles, generate_gear, rack_gear_spec};

/// `[pair]`: data common to both gears.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PairSpec {
    /// Module m (mm). Required.
    pub module_mm: Option<f64>,
    /// Standard pressure angle α0 (degrees). Default 20.
    pub pressure_angle_deg: f64,
    /// Face width W (mm). Required.
    pub face_width_mm: Option<f64>,
    /// Operating centre distance a (mm). Default: the zero-backlash distance.
    pub center_distance_mm: Option<f64>,
    /// Helix angle β on the reference circle (degrees). Default 0 (spur). For β ≠ 0 `module_mm`
    /// and `pressure_angle_deg` are the normal module and normal pressure angle. Not echoed when 0
    /// (a spur input's echo is unchanged).
    #[serde(skip_serializing_if = "helical_checks::is_zero")]
    pub helix_angle_deg: f64,
    /// `[pair.misalignment]` (docs/model.md §22.5).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub misalignment: Option<MisalignmentSpec>,
}

impl Default for PairSpec {
    /// The documented defaults: α0 = 20°, everything else unset (a missing `pressure_angle_deg`
    /// must mean 20°, not 0).
    fn default() -> Self {
        Self {
            module_mm: None,
            pressure_angle_deg: 20.0,
            face_width_mm: None,
            center_distance_mm: None,
            helix_angle_deg: 0.0,
            misalignment: None,
        }
    }
}

/// `[pinion.tip_relief]` / `[gear.tip_relief]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TipReliefSpec {
    /// Amplitude at the tip Ca (µm).
    pub amplitude_um: f64,
    /// Length La (mm), measured as `length_measure` says; required (`None` when the input
    /// leaves it out, reported as missing).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub length_mm: Option<f64>,
    /// "radial" (default) | "line_of_action" | "profile_arc".
    pub length_measure: LengthMeasure,
    /// "linear" (default) | "parabolic".
    pub shape: ReliefShape,
}

impl Default for TipReliefSpec {
    fn default() -> Self {
        Self {
            amplitude_um: 0.0,
            length_mm: None,
            length_measure: LengthMeasure::Radial,
            shape: ReliefShape::Linear,
        }
    }
}

/// `[pinion.profile_deviation]`: a measured profile chart, roll length or radius → deviation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default)]
pub struct ProfileDeviationSpec {
    /// Roll lengths of this gear (mm, distance from its base tangent point), ascending.
    pub roll_mm: Option<Vec<f64>>,
    /// Alternatively, radii (mm), ascending.
    pub radius_mm: Option<Vec<f64>>,
    /// Deviations (µm), positive = material removed.
    pub deviation_um: Vec<f64>,
}

/// `[pinion.rack]` / `[gear.rack]`: the basic rack of the generated tooth form (docs/model.md §12),
/// in units of the module; ISO 53 profile A by default. The pressure angle is the pair's α0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RackSpec {
    /// Basic-rack addendum h_aP/m. Default 1.
    pub addendum_coeff: f64,
    /// Basic-rack dedendum h_fP/m (gives the root circle). Default 1.25.
    pub dedendum_coeff: f64,
    /// Cutting-rack tip radius ρ/m. Default 0.38.
    pub tip_radius_coeff: f64,
}

impl Default for RackSpec {
    fn default() -> Self {
        let r = RackProfile::ISO53_A;
        Self {
            addendum_coeff: r.addendum_coeff,
            dedendum_coeff: r.dedendum_coeff,
            tip_radius_coeff: r.tip_radius_coeff,
        }
    }
}

/// `[pinion]` / `[gear]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GearSpec {
    /// Number of teeth z. Required.
    pub teeth: Option<i64>,
    /// Profile shift coefficient x. Default 0.
    pub profile_shift: f64,
    /// Addendum coefficient ha*. Default 1.
    pub addendum_coeff: f64,
    /// Tip clearance coefficient c*. Default 0.25.
    pub tip_clearance_coeff: f64,
    /// Hub bore radius r_int (mm). Required for an external gear.
    pub bore_radius_mm: Option<f64>,
    /// An internal gear (ring, docs/model.md §24); only the gear can be one. Default false.
    pub internal: bool,
    /// Outer radius of an internal gear's rim R_o (mm). Required for an internal gear, in place
    /// of `bore_radius_mm`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rim_outer_radius_mm: Option<f64>,
    /// Young's modulus E (MPa). Default 206800.
    pub youngs_modulus_mpa: f64,
    /// Poisson's ratio ν. Default 0.3.
    pub poisson_ratio: f64,
    /// Optional tip relief.
    pub tip_relief: Option<TipReliefSpec>,
    /// Optional measured deviation.
    pub profile_deviation: Option<ProfileDeviationSpec>,
    /// The basic rack (only with `model.tooth_form = "generated"`; ISO 53 A when absent).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rack: Option<RackSpec>,
    /// Pitch deviations of the individual teeth.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pitch_deviation: Option<PitchDeviationSpec>,
    /// Runout (eccentricity) of the gear.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub runout: Option<RunoutSpec>,
    /// `[[pinion.tooth]]`: per-tooth overrides of the flank.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub tooth: Vec<ToothSpec>,
    /// `[pinion.crack]` or `[[pinion.crack]]`: root cracks (docs/model.md §19).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crack: Option<OneOrMany<CrackSpec>>,
    /// `[gear.spall]` or `[[gear.spall]]`: spalls on the loaded flank (docs/model.md §19).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spall: Option<OneOrMany<SpallSpec>>,
    /// `[pinion.broken_tooth]` or `[[pinion.broken_tooth]]` (docs/model.md §19).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub broken_tooth: Option<OneOrMany<BrokenToothSpec>>,
    /// `[pinion.lead_crowning]` (docs/model.md §22.5).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lead_crowning: Option<LeadCrowningSpec>,
    /// `[pinion.end_relief]` (docs/model.md §22.5).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_relief: Option<EndReliefSpec>,
}

/// Where pitch deviations are measured (`pitch_deviation.measured_on`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PitchReference {
    /// Along the line of action, + = material removed (the engine's convention). Default.
    #[default]
    LineOfAction,
    /// ISO 1328-1 pitch chart of the loaded flank: arc length on the reference circle, + = the
    /// flank lies behind its theoretical position in the sense of rotation (contact later);
    /// converted to the line of action by × cos α0 (docs/model.md §17).
    ReferenceCircle,
}

/// `[pinion.pitch_deviation]`: one value per tooth, tooth 1 first.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct PitchDeviationSpec {
    /// Cumulative pitch deviation of every tooth (µm).
    pub cumulative_um: Option<Vec<f64>>,
    /// Or the single pitch deviations f_p,k (µm); cumulative F_k = f_1 + … + f_k, which must
    /// close (Σ f = 0).
    pub single_um: Option<Vec<f64>>,
    /// "line_of_action" (default) | "reference_circle".
    pub measured_on: PitchReference,
}

/// `[pinion.runout]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct RunoutSpec {
    /// Eccentricity along the line of action (µm).
    pub eccentricity_um: f64,
    /// Phase (degrees): e(φ) = eccentricity · sin(φ + phase).
    pub phase_deg: f64,
}

/// `[[pinion.tooth]]`: what differs on one tooth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct ToothSpec {
    /// Tooth number (1 … z).
    pub index: i64,
    /// Tip relief of this tooth (replaces the gear's).
    pub tip_relief: Option<TipReliefSpec>,
    /// Measured profile of this tooth (replaces the gear's).
    pub profile_deviation: Option<ProfileDeviationSpec>,
}

impl Default for GearSpec {
    fn default() -> Self {
        Self {
            teeth: None,
            profile_shift: 0.0,
            addendum_coeff: 1.0,
            tip_clearance_coeff: 0.25,
            bore_radius_mm: None,
            internal: false,
            rim_outer_radius_mm: None,
            youngs_modulus_mpa: 206_800.0,
            poisson_ratio: 0.3,
            tip_relief: None,
            profile_deviation: None,
            rack: None,
            pitch_deviation: None,
            runout: None,
            tooth: Vec::new(),
            crack: None,
            spall: None,
            broken_tooth: None,
            lead_crowning: None,
            end_relief: None,
        }
    }
}

/// One harmonic of `[profile_error]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HarmonicSpec {
    /// Order j (≥ 0).
    pub order: i64,
    /// Amplitude A_j (µm).
    pub amplitude_um: f64,
    /// Phase φ_j (rad). Default 0.
    #[serde(default)]
    pub phase_rad: f64,
}

/// `[profile_error]`: the harmonic profile error of Eq. (23), identical for all tooth pairs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default)]
pub struct ProfileErrorSpec {
    /// The harmonics.
    pub harmonics: Vec<HarmonicSpec>,
}

/// `[load]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LoadSpec {
    /// Torque on the pinion T0 (N·m). Default 40.
    pub torque_nm: f64,
}

impl Default for LoadSpec {
    fn default() -> Self {
        Self { torque_nm: 40.0 }
    }
}

/// A preset of the `[model]` keys (docs/model.md §23.5): `"paper"` (default, the paper's model
/// that gearmesh reproduces) or `"high"` (the closest to a real pair: generated tooth form, plane
/// strain in every term, Weber contact, extended contact). A key given in `[model]` overrides
/// its preset value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Fidelity {
    /// The paper's model.
    #[default]
    Paper,
    /// Generated form, `plane_strain_full`, `weber`, extended contact.
    High,
}

/// The model keys a [`Fidelity`] preset sets, after the overrides of `[model]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ResolvedModel {
    /// Contact law.
    pub contact: ContactModel,
    /// Modulus reading.
    pub tooth_modulus: ToothModulus,
    /// Tooth form.
    pub tooth_form: ToothForm,
    /// Contact outside the path.
    pub extended_contact: bool,
}

/// `[model]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ModelSpec {
    /// "paper" (default) | "high": the defaults of `contact`, `tooth_modulus`, `tooth_form` and
    /// `extended_contact`.
    pub fidelity: Fidelity,
    /// "nonlinear" (the paper's) | "linear" | "weber"; default from `fidelity`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact: Option<ContactModel>,
    /// Gear-body coupling on (default) or off.
    pub coupling: bool,
    /// "xie2018" (default) | "sainsot2004".
    pub fillet: FilletModel,
    /// "E" (the paper's) | "plane_strain" | "plane_strain_full"; default from `fidelity`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tooth_modulus: Option<ToothModulus>,
    /// "opposite" (default) | "loaded_flank".
    pub coupling_side: CouplingSide,
    /// "interpolated" (default) | "reference".
    pub evaluation: Evaluation,
    /// "chen_shao" (the paper's tooth) | "generated" (rack-generated, docs/model.md §12); default
    /// from `fidelity`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tooth_form: Option<ToothForm>,
    /// Contact outside the path of contact (docs/model.md §23.2); default from `fidelity`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub extended_contact: Option<bool>,
    /// Slices across the face (docs/model.md §22). Default: 1 for a spur pair without lead
    /// modifications, 30 otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slices: Option<i64>,
    /// Elastic coupling of the slices of one tooth (docs/model.md §22.4). Default true (not
    /// echoed when true).
    #[serde(skip_serializing_if = "helical_checks::is_true")]
    pub slice_coupling: bool,
}

impl ModelSpec {
    /// The preset's values with the keys given in `[model]` in their place.
    pub fn resolved(&self) -> ResolvedModel {
        let preset = match self.fidelity {
            Fidelity::Paper => ResolvedModel {
                contact: ContactModel::Nonlinear,
                tooth_modulus: ToothModulus::E,
                tooth_form: ToothForm::ChenShao,
                extended_contact: false,
            },
            Fidelity::High => ResolvedModel {
                contact: ContactModel::Weber,
                tooth_modulus: ToothModulus::PlaneStrainFull,
                tooth_form: ToothForm::Generated,
                extended_contact: true,
            },
        };
        ResolvedModel {
            contact: self.contact.unwrap_or(preset.contact),
            tooth_modulus: self.tooth_modulus.unwrap_or(preset.tooth_modulus),
            tooth_form: self.tooth_form.unwrap_or(preset.tooth_form),
            extended_contact: self.extended_contact.unwrap_or(preset.extended_contact),
        }
    }
}

impl Default for ModelSpec {
    fn default() -> Self {
        Self {
            fidelity: Fidelity::Paper,
            contact: None,
            coupling: true,
            fillet: FilletModel::Xie2018,
            tooth_modulus: None,
            coupling_side: CouplingSide::Opposite,
            evaluation: Evaluation::Interpolated,
            tooth_form: None,
            extended_contact: None,
            slices: None,
            slice_coupling: true,
        }
    }
}

/// `[sweep]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SweepSpec {
    /// Positions per mesh cycle. Default 360.
    pub positions_per_cycle: i64,
    /// Mesh cycles. Default 1 (only with `span = "mesh_cycle"`).
    pub cycles: i64,
    /// What the sweep spans. Default "mesh_cycle".
    pub span: Span,
}

impl Default for SweepSpec {
    fn default() -> Self {
        Self {
            positions_per_cycle: 360,
            cycles: 1,
            span: Span::MeshCycle,
        }
    }
}

/// The whole input file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default)]
pub struct InputSpec {
    /// `[pair]`.
    pub pair: PairSpec,
    /// `[pinion]`.
    pub pinion: GearSpec,
    /// `[gear]`.
    pub gear: GearSpec,
    /// `[profile_error]`.
    pub profile_error: Option<ProfileErrorSpec>,
    /// `[load]`.
    pub load: LoadSpec,
    /// `[model]`.
    pub model: ModelSpec,
    /// `[sweep]`.
    pub sweep: SweepSpec,
    /// `[tolerance]`: a Monte Carlo tolerance study over the deviations.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<crate::tolerance::ToleranceSpec>,
    /// `[study]`: one parameter study, interpreted by the front end (not by the engine).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub study: Option<toml::Table>,
    /// `[dynamics]`: the dynamic mesh model (validated here, resolved by
    /// [`crate::dynamics::DynamicsSpec::resolve`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dynamics: Option<crate::dynamics::DynamicsSpec>,
}

impl InputSpec {
    /// The built-in default case: the paper's Table 1 pair (m = 1 mm, α0 = 20°, W = 20 mm,
    /// z = 40/40, standard, E = 206.8 GPa, ν = 0.3), r_int = 6 mm, T0 = 40 N·m, nonlinear
    /// contact, coupling on, no deviations, 360 positions per cycle.
    pub fn paper_table1() -> Self {
        let gear = GearSpec {
            teeth: Some(40),
            bore_radius_mm: Some(6.0),
            ..GearSpec::default()
        };
        Self {
            pair: PairSpec {
                module_mm: Some(1.0),
                pressure_angle_deg: 20.0,
                face_width_mm: Some(20.0),
                ..PairSpec::default()
            },
            pinion: gear.clone(),
            gear,
            ..Self::default()
        }
    }
}

/// Limits on the number of teeth (from [`crate::keys::KEYS`]).
pub const TEETH_RANGE: (i64, i64) = int_range(crate::keys::range("{gear}.teeth"));
/// Limits on positions per cycle (from [`crate::keys::KEYS`]).
pub const POSITIONS_RANGE: (i64, i64) = int_range(crate::keys::range("sweep.positions_per_cycle"));
/// Limits on the mesh cycles of a `mesh_cycle` sweep (from [`crate::keys::KEYS`]).
const CYCLES_RANGE: (i64, i64) = int_range(crate::keys::range("sweep.cycles"));

/// The closed integer interval of an integer key's range.
const fn int_range(r: Range) -> (i64, i64) {
    (r.lo() as i64, r.hi() as i64)
}
/// Limit on positions_per_cycle × cycles (a run keeps every position in memory).
pub const MAX_POSITIONS: i64 = 100_000_000;
/// Module m (mm): from fine-pitch instrument gears to the largest mill gears. These bounds, like
/// those below, also keep every derived quantity many decades away from f64 under- and overflow.
const MODULE_RANGE_MM: Range = crate::keys::range("pair.module_mm");
/// Face width W (mm).
const FACE_WIDTH_RANGE_MM: Range = crate::keys::range("pair.face_width_mm");
/// Young's modulus E (MPa): from soft polymers (~100 MPa) to carbides and diamond (~1e6 MPa).
const YOUNGS_MODULUS_RANGE_MPA: Range = crate::keys::range("{gear}.youngs_modulus_mpa");
/// Torque T0 (N·m).
const TORQUE_RANGE_NM: Range = crate::keys::range("load.torque_nm");

fn validate_gear(
    c: &mut Collector,
    name: &str,
    g: &GearSpec,
    module: Option<f64>,
    pa: Option<f64>,
    check_undercut: bool,
    transverse_scale: f64,
) -> Option<Gear> {
    let key = |k: &str| format!("{name}.{k}");
    let teeth = match g.teeth {
        None => {
            c.missing(&key("teeth"), "number of teeth");
            None
        }
        Some(z) if z < 0 => {
            c.push(
                key("teeth"),
                z,
                "must be positive: an internal gear is given with its positive tooth number and [gear] internal = true (docs/model.md §24)",
            );
            None
        }
        Some(z) if !(TEETH_RANGE.0..=TEETH_RANGE.1).contains(&z) => {
            c.push(
                key("teeth"),
                z,
                format!(
                    "must be an integer in [{}, {}]",
                    TEETH_RANGE.0, TEETH_RANGE.1
                ),
            );
            None
        }
        Some(z) => Some(z as u32),
    };
    let x = c.number(
        &key("profile_shift"),
        g.profile_shift,
        const { crate::keys::range("{gear}.profile_shift") },
        "",
    );
    let ha = c.number(
        &key("addendum_coeff"),
        g.addendum_coeff,
        const { crate::keys::range("{gear}.addendum_coeff") },
        "",
    );
    let cs = c.number(
        &key("tip_clearance_coeff"),
        g.tip_clearance_coeff,
        const { crate::keys::range("{gear}.tip_clearance_coeff") },
        "",
    );
    if g.internal && name == "pinion" {
        c.push(
            key("internal"),
            true,
            "only the gear of a pair can be internal: the pinion (driving, inside the ring) is external; put the ring in [gear]",
        );
        return None;
    }
    // An external gear stands on its hub bore, a ring on its rim's outer radius (docs/model.md §24):
    // the body key, its value, what it is, its range; the other type's key, given or not, and why
    // it does not apply.
    let (body_key, body_value, what, range, other_key, other_given, why) = if g.internal {
        (
            "rim_outer_radius_mm",
            g.rim_outer_radius_mm,
            "outer radius of the ring's rim in mm (internal = true)",
            const { crate::keys::range("{gear}.rim_outer_radius_mm") },
            "bore_radius_mm",
            g.bore_radius_mm.is_some(),
            "an internal gear has no hub bore: give its rim's outer radius rim_outer_radius_mm instead",
        )
    } else {
        (
            "bore_radius_mm",
            g.bore_radius_mm,
            "hub bore radius in mm",
            const { crate::keys::range("{gear}.bore_radius_mm") },
            "rim_outer_radius_mm",
            g.rim_outer_radius_mm.is_some(),
            "only an internal gear (internal = true) has a rim outer radius; an external gear needs bore_radius_mm",
        )
    };
    if other_given {
        c.push(key(other_key), "given", why);
    }
    let bore = match body_value {
        None => {
            c.missing(&key(body_key), what);
            None
        }
        Some(b) => c.number(&key(body_key), b, range, "mm"),
    };
    let e = c.number(
        &key("youngs_modulus_mpa"),
        g.youngs_modulus_mpa,
        YOUNGS_MODULUS_RANGE_MPA,
        "MPa",
    );
    let nu = c.number(
        &key("poisson_ratio"),
        g.poisson_ratio,
        const { crate::keys::range("{gear}.poisson_ratio") },
        "",
    );
    let (teeth, x, ha, cs, bore, e, nu, m, pa) =
        (teeth?, x?, ha?, cs?, bore?, e?, nu?, module?, pa?);
    // Helical pairs: the normal-plane coefficients in units of the transverse module (× cos β,
    // docs/model.md §22.1); 1 for spur (the values unchanged).
    let t = |v: f64| {
        if transverse_scale == 1.0 {
            v
        } else {
            v * transverse_scale
        }
    };
    let blank = GearBlank {
        teeth,
        profile_shift: t(x),
        addendum_coeff: t(ha),
        tip_clearance_coeff: t(cs),
        bore_radius: bore * 1e-3,
        youngs_modulus: e * 1e6,
        poisson_ratio: nu,
    };
    let gear = if g.internal {
        Gear::new_internal(blank, m, pa)
    } else {
        Gear::new(blank, m, pa)
    };
    let mut ok = true;
    if gear.internal {
        let rf = gear.root_radius;
        if !(gear.bore_radius > rf && gear.bore_radius < 2.0 * rf) {
            c.push(
                key("rim_outer_radius_mm"),
                bore,
                format!(
                    "must lie in ({:.4}, {:.4}) mm: outside the ring's root circle R_f = {:.4} mm, with a rim thinner than R_f",
                    rf * 1e3,
                    2.0 * rf * 1e3,
                    rf * 1e3
                ),
            );
            ok = false;
        }
    } else if gear.root_radius <= 0.0 {
        c.push(
            key("profile_shift"),
            x,
            format!(
                "gives a non-positive root radius R_f = {:.4} mm",
                gear.root_radius * 1e3
            ),
        );
        ok = false;
    } else if gear.bore_radius >= gear.root_radius {
        c.push(
            key("bore_radius_mm"),
            bore,
            format!(
                "must be smaller than the root radius R_f = {:.4} mm",
                gear.root_radius * 1e3
            ),
        );
        ok = false;
    }
    // Undercut (for the paper's form; the generated form checks its own, exact, undercut) and
    // pointed tips (crate::validation, docs/input.md).
    // A ring is cut by a pinion-type cutter: the rack undercut rule does not apply to it.
    let check_undercut = check_undercut && !gear.internal;
    ok &= crate::validation::check_tooth_form(&mut c.0, name, &gear, m, pa, check_undercut);
    ok.then_some(gear)
}

fn validate_relief(
    c: &mut Collector,
    name: &str,
    r: &TipReliefSpec,
    pair: &GearPair,
    side: Side,
) -> Option<TipRelief> {
    let key = |k: &str| format!("{name}.tip_relief.{k}");
    let amp = c.number(
        &key("amplitude_um"),
        r.amplitude_um,
        const { crate::keys::range("{gear}.tip_relief.amplitude_um") },
        "µm",
    )?;
    let Some(length_mm) = r.length_mm else {
        c.missing(
            &key("length_mm"),
            "the relief length La in mm, e.g. length_mm = 0.3, whenever a tip_relief table is given",
        );
        return None;
    };
    let len = c.number(
        &key("length_mm"),
        length_mm,
        const { crate::keys::range("{gear}.tip_relief.length_mm") },
        "mm",
    )?;
    let g = pair.gear_on(side);
    let la = len * 1e-3;
    // The relief must start above the base circle (else the radial/arc start is undefined).
    let root_roll = ((g.root_radius / g.base_radius).powi(2) - 1.0)
        .max(0.0)
        .sqrt()
        * g.base_radius;
    let max = match r.length_measure {
        // A ring's tip is inside: its relief must end before its root circle.
        LengthMeasure::Radial if g.internal => g.root_radius - g.tip_radius,
        LengthMeasure::LineOfAction if g.internal => root_roll - pair.roll_length(side, pair.s_a),
        LengthMeasure::ProfileArc if g.internal => {
            let tip = pair.roll_length(side, pair.s_a);
            (root_roll * root_roll - tip * tip) / (2.0 * g.base_radius)
        }
        LengthMeasure::Radial => g.tip_radius - g.base_radius,
        LengthMeasure::LineOfAction => pair.roll_length(
            side,
            match side {
                Side::Pinion => pair.s_e,
                Side::Gear => pair.s_a,
            },
        ),
        LengthMeasure::ProfileArc => {
            let roll = pair.roll_length(
                side,
                match side {
                    Side::Pinion => pair.s_e,
                    Side::Gear => pair.s_a,
                },
            );
            roll * roll / (2.0 * g.base_radius)
        }
    };
    if la >= max {
        c.push(
            key("length_mm"),
            len,
            format!(
                "must be smaller than {:.4} mm (the tooth above the base circle, measured {})",
                max * 1e3,
                measure_words(r.length_measure)
            ),
        );
        return None;
    }
    Some(TipRelief {
        amplitude: amp * 1e-6,
        length: la,
        measure: r.length_measure,
        shape: r.shape,
    })
}

/// How a relief length measure reads in a message (the input's words, not the Rust name).
fn measure_words(m: LengthMeasure) -> &'static str {
    match m {
        LengthMeasure::Radial => "radially",
        LengthMeasure::LineOfAction => "along the line of action",
        LengthMeasure::ProfileArc => "along the profile arc",
    }
}

fn validate_table(
    c: &mut Collector,
    name: &str,
    t: &ProfileDeviationSpec,
    g: &Gear,
) -> Option<ProfileTable> {
    let key = |k: &str| format!("{name}.profile_deviation.{k}");
    let (abscissa, akey, is_radius) = match (&t.roll_mm, &t.radius_mm) {
        (Some(r), None) => (r, key("roll_mm"), false),
        (None, Some(r)) => (r, key("radius_mm"), true),
        _ => {
            c.push(
                key("roll_mm"),
                "",
                "give exactly one of roll_mm or radius_mm",
            );
            return None;
        }
    };
    let mut ok = true;
    if abscissa.len() < 2 || abscissa.len() != t.deviation_um.len() {
        c.push(
            key("deviation_um"),
            format!("{} values", t.deviation_um.len()),
            format!(
                "must have as many values as {akey} ({}) and at least 2",
                abscissa.len()
            ),
        );
        ok = false;
    }
    if abscissa
        .iter()
        .chain(&t.deviation_um)
        .any(|v| !v.is_finite())
    {
        c.push(key("deviation_um"), "", "values must be finite numbers");
        ok = false;
    }
    if abscissa.windows(2).any(|w| w[1] <= w[0]) {
        c.push(
            akey.clone(),
            format!("{abscissa:?}"),
            "must be strictly increasing",
        );
        ok = false;
    }
    if is_radius && abscissa.iter().any(|&r| r * 1e-3 < g.base_radius) {
        c.push(
            akey,
            format!("{abscissa:?}"),
            format!(
                "radii must be ≥ the base radius {:.4} mm",
                g.base_radius * 1e3
            ),
        );
        ok = false;
    }
    if !ok {
        return None;
    }
    let roll = abscissa
        .iter()
        .map(|&v| {
            if is_radius {
                ((v * 1e-3).powi(2) - g.base_radius.powi(2)).max(0.0).sqrt()
            } else {
                v * 1e-3
            }
        })
        .collect();
    Some(ProfileTable {
        roll,
        deviation: t.deviation_um.iter().map(|v| v * 1e-6).collect(),
    })
}

/// The parts of an input that passed every check of this module (ranges, geometry, deviations,
/// faults, lead): what [`crate::analysis`] assembles into an [`crate::Analysis`] after the
/// physical guards and the tolerance study.
pub(crate) struct CheckedInput {
    pub(crate) pair: GearPair,
    pub(crate) settings: ModelSettings,
    pub(crate) deviations: Deviations,
    pub(crate) torque: f64,
    pub(crate) sweep: Sweep,
    pub(crate) faults: crate::faults::Faults,
    pub(crate) lead: crate::lead::LeadModifications,
}

/// The `[pair]` keys in SI, transverse (a helical pair is computed in the transverse plane,
/// docs/model.md §22.1), with the normal module and pressure angle beside them.
struct PairKeys {
    /// Transverse module m_t (m).
    module: Option<f64>,
    /// Transverse pressure angle α_t (rad).
    pa: Option<f64>,
    /// Face width (mm).
    width: Option<f64>,
    /// `pair.center_distance_mm`: None when not given, Some(None) when out of range.
    center: Option<Option<f64>>,
    /// Helix angle β (rad).
    beta: Option<f64>,
    /// Normal module (m) and pressure angle (rad).
    normal: (Option<f64>, Option<f64>),
    /// cos β (1 for spur), the scale from normal to transverse lengths.
    scale: f64,
}

impl InputSpec {
    /// Checks every key of the input, reporting every problem at once (the physical guards and
    /// the tolerance study follow in `TryFrom<&InputSpec> for Analysis`). The steps: the pair
    /// keys, the gears, the load and sweep, the profile error, the pair itself, its deviations
    /// and faults, the span, the lead and slices, the dynamics.
    pub(crate) fn check(&self) -> Result<CheckedInput, InputError> {
        let mut c = Collector(Vec::new());
        let keys = self.check_pair_keys(&mut c);
        let (pinion, gear) = self.check_gears(&mut c, &keys);
        let torque = c.number(
            "load.torque_nm",
            self.load.torque_nm,
            TORQUE_RANGE_NM,
            "N·m",
        );
        let ppc = self.check_sweep_keys(&mut c);
        let harmonics = self.check_profile_error(&mut c);
        let pair = match (pinion, gear) {
            (Some(p), Some(g)) => self.build_pair(&mut c, &keys, p, g),
            _ => None,
        };
        let mut deviations = Deviations {
            profile_error: harmonics,
            ..Deviations::default()
        };
        let mut faults = crate::faults::Faults::default();
        if let Some(pair) = &pair {
            self.check_deviations(&mut c, pair, &mut deviations);
            faults = self.check_faults(&mut c, pair);
        }
        let cycles = self.check_span(&mut c, pair.as_ref(), ppc);
        let lead = helical_checks::lead(&mut c, self);
        let slices = helical_checks::slices(&mut c, self, keys.beta.unwrap_or(0.0), &lead);
        if let Some(d) = &self.dynamics {
            c.0.extend(d.problems());
        }
        if !c.0.is_empty() {
            return Err(InputError { problems: c.0 });
        }
        let (Some(pair), Some(torque)) = (pair, torque) else {
            return Err(InputError { problems: c.0 });
        };
        Ok(CheckedInput {
            pair,
            settings: self.model_settings(slices),
            deviations,
            torque,
            sweep: Sweep {
                positions_per_cycle: ppc as usize,
                cycles: cycles as usize,
                span: self.sweep.span,
            },
            faults,
            lead,
        })
    }

    /// The `[pair]` keys and the helix angle.
    fn check_pair_keys(&self, c: &mut Collector) -> PairKeys {
        let module = match self.pair.module_mm {
            None => {
                c.missing("pair.module_mm", "module in mm");
                None
            }
            Some(m) => c.number("pair.module_mm", m, MODULE_RANGE_MM, "mm"),
        };
        let pa = c.number(
            "pair.pressure_angle_deg",
            self.pair.pressure_angle_deg,
            const { crate::keys::range("pair.pressure_angle_deg") },
            "degrees",
        );
        let width = match self.pair.face_width_mm {
            None => {
                c.missing("pair.face_width_mm", "face width in mm");
                None
            }
            Some(w) => c.number("pair.face_width_mm", w, FACE_WIDTH_RANGE_MM, "mm"),
        };
        let center = self.pair.center_distance_mm.map(|a| {
            c.number(
                "pair.center_distance_mm",
                a,
                const { crate::keys::range("pair.center_distance_mm") },
                "mm",
            )
        });
        let (module, pa) = (module.map(|m| m * 1e-3), pa.map(f64::to_radians));
        // Helical pairs are computed in the transverse plane (docs/model.md §22.1).
        let beta = helical_checks::helix_angle(c, self);
        let normal = (module, pa);
        let (module, pa) = helical_checks::transverse(module, pa, beta);
        let scale = match beta {
            Some(b) if b != 0.0 => b.cos(),
            _ => 1.0,
        };
        PairKeys {
            module,
            pa,
            width,
            center,
            beta,
            normal,
            scale,
        }
    }

    /// The pinion and the gear: their keys, the rack (checked in its own, normal plane) and the
    /// generated or given tooth form.
    fn check_gears(&self, c: &mut Collector, k: &PairKeys) -> (Option<Gear>, Option<Gear>) {
        let form = self.model.resolved().tooth_form;
        let (pinion_spec, gear_spec) = (
            rack_gear_spec(c, "pinion", &self.pinion, form, k.normal.1),
            rack_gear_spec(c, "gear", &self.gear, form, k.normal.1),
        );
        let pinion = validate_gear(
            c,
            "pinion",
            &pinion_spec.0,
            k.module,
            k.pa,
            pinion_spec.1.is_none(),
            k.scale,
        );
        let gear = validate_gear(
            c,
            "gear",
            &gear_spec.0,
            k.module,
            k.pa,
            gear_spec.1.is_none(),
            k.scale,
        );
        let helix = match (k.beta, k.normal.1) {
            (Some(b), Some(an)) if b != 0.0 => Some((an, b.cos())),
            _ => None,
        };
        (
            generate_gear(c, "pinion", pinion, pinion_spec.1, k.module, k.pa, helix),
            generate_gear(c, "gear", gear, gear_spec.1, k.module, k.pa, helix),
        )
    }

    /// `sweep.positions_per_cycle` and `sweep.cycles`; returns the positions per cycle.
    fn check_sweep_keys(&self, c: &mut Collector) -> i64 {
        let ppc = self.sweep.positions_per_cycle;
        if !(POSITIONS_RANGE.0..=POSITIONS_RANGE.1).contains(&ppc) {
            c.push(
                "sweep.positions_per_cycle",
                ppc,
                format!(
                    "must be an integer in [{}, {}]",
                    POSITIONS_RANGE.0, POSITIONS_RANGE.1
                ),
            );
        }
        if !(CYCLES_RANGE.0..=CYCLES_RANGE.1).contains(&self.sweep.cycles) {
            c.push(
                "sweep.cycles",
                self.sweep.cycles,
                format!(
                    "must be an integer in [{}, {}]",
                    CYCLES_RANGE.0, CYCLES_RANGE.1
                ),
            );
        } else if ppc.saturating_mul(self.sweep.cycles) > MAX_POSITIONS {
            c.push(
                "sweep.cycles",
                self.sweep.cycles,
                format!(
                    "with positions_per_cycle = {ppc} gives {} positions; at most {MAX_POSITIONS} are allowed",
                    ppc.saturating_mul(self.sweep.cycles)
                ),
            );
        }
        ppc
    }

    /// The `[profile_error]` harmonics (SI).
    fn check_profile_error(&self, c: &mut Collector) -> Vec<Harmonic> {
        let mut harmonics = Vec::new();
        let Some(pe) = &self.profile_error else {
            return harmonics;
        };
        for (i, h) in pe.harmonics.iter().enumerate() {
            let key = |k: &str| format!("profile_error.harmonics[{i}].{k}");
            let order = if (0..=10_000).contains(&h.order) {
                Some(h.order as u32)
            } else {
                c.push(key("order"), h.order, "must be an integer in [0, 10000]");
                None
            };
            let a = c.number(
                &key("amplitude_um"),
                h.amplitude_um,
                Range::closed(-1e4, 1e4),
                "µm",
            );
            let p = c.number(
                &key("phase_rad"),
                h.phase_rad,
                Range::closed(-1e6, 1e6),
                "rad",
            );
            if let (Some(order), Some(a), Some(phase)) = (order, a, p) {
                harmonics.push(Harmonic {
                    order,
                    amplitude: a * 1e-6,
                    phase,
                });
            }
        }
        harmonics
    }

    /// The pair of two valid gears: the internal-gear and centre-distance rules, the helix, the
    /// kinematics, the mesh, the fits and the form circles.
    fn build_pair(&self, c: &mut Collector, k: &PairKeys, p: Gear, g: Gear) -> Option<GearPair> {
        let (Some(m), Some(pa), Some(w), Some(_)) =
            (k.module, k.pa, k.width, k.center.unwrap_or(Some(0.0)))
        else {
            return None;
        };
        let a = self.pair.center_distance_mm.map(|a| a * 1e-3);
        if g.internal && g.teeth <= p.teeth {
            c.push(
                "gear.teeth",
                g.teeth,
                format!(
                    "an internal gear needs more teeth than its pinion (pinion.teeth = {})",
                    p.teeth
                ),
            );
            return None;
        }
        if let Some(a) = a {
            let rb = crate::geometry::centre_base_radii(&p, &g);
            let what = if g.internal {
                "the difference"
            } else {
                "the sum"
            };
            if a <= rb {
                c.push(
                    "pair.center_distance_mm",
                    shown(a * 1e3),
                    format!("must exceed {what} of the base radii {:.4} mm", rb * 1e3),
                );
            }
        }
        let (a_used, rounded) = rounding::settle(a, &p, &g, m, pa, k.beta.map_or(1.0, f64::cos));
        let mut pair = GearPair::new(m, pa, w * 1e-3, p, g, a_used);
        pair.rounded_center_distance = rounded;
        if let (Some(b), (Some(mn), Some(an))) = (k.beta, k.normal) {
            if b != 0.0 {
                pair = pair.with_helix(crate::geometry::Helix::new(b, mn, an, w * 1e-3));
            }
        }
        check_kinematics(c, &pair, a.is_some());
        helical_checks::check_overlap(c, self, &pair);
        crate::validation::check_mesh(&mut c.0, &pair, a.is_some());
        crate::validation::internal::check_internal(&mut c.0, &pair);
        crate::validation::check_fits(&mut c.0, &pair, self.model.fillet);
        check_form_circles(c, &pair);
        Some(pair)
    }

    /// Tip reliefs, measured profile tables and per-tooth deviations of both gears.
    fn check_deviations(&self, c: &mut Collector, pair: &GearPair, d: &mut Deviations) {
        if let Some(r) = &self.pinion.tip_relief {
            d.pinion_relief = validate_relief(c, "pinion", r, pair, Side::Pinion);
        }
        if let Some(r) = &self.gear.tip_relief {
            d.gear_relief = validate_relief(c, "gear", r, pair, Side::Gear);
        }
        if let Some(t) = &self.pinion.profile_deviation {
            d.pinion_table = validate_table(c, "pinion", t, &pair.pinion);
        }
        if let Some(t) = &self.gear.profile_deviation {
            d.gear_table = validate_table(c, "gear", t, &pair.gear);
        }
        d.pinion_teeth = validate_teeth(c, "pinion", &self.pinion, pair, Side::Pinion);
        d.gear_teeth = validate_teeth(c, "gear", &self.gear, pair, Side::Gear);
    }

    /// Cracks, spalls and broken teeth of both gears.
    fn check_faults(&self, c: &mut Collector, pair: &GearPair) -> crate::faults::Faults {
        let mut faults = crate::faults::Faults::default();
        for (name, g, side) in [
            ("pinion", &self.pinion, Side::Pinion),
            ("gear", &self.gear, Side::Gear),
        ] {
            let mut f = fault_checks::validate_faults(c, name, g.crack.as_ref(), pair, side);
            fault_checks::validate_spalls(c, name, g.spall.as_ref(), pair, side, &mut f);
            fault_checks::validate_broken(c, name, g.broken_tooth.as_ref(), pair, side, &mut f);
            match side {
                Side::Pinion => faults.pinion = f,
                Side::Gear => faults.gear = f,
            }
        }
        faults
    }

    /// The mesh cycles of `sweep.span` (fixed by the span unless it is one mesh cycle), and the
    /// total positions it implies.
    fn check_span(&self, c: &mut Collector, pair: Option<&GearPair>, ppc: i64) -> i64 {
        let sweep = &self.sweep;
        let cycles = match (pair, sweep.span) {
            (_, Span::MeshCycle) => sweep.cycles,
            (Some(p), span) => {
                if sweep.cycles != 1 {
                    c.push(
                        "sweep.cycles",
                        sweep.cycles,
                        format!(
                            "cannot be combined with span = \"{}\" (the span fixes the number of mesh cycles); remove it or use span = \"mesh_cycle\"",
                            span.name()
                        ),
                    );
                }
                span.mesh_cycles(p.pinion.teeth, p.gear.teeth, 1) as i64
            }
            (None, _) => 1,
        };
        if sweep.span != Span::MeshCycle
            && ppc.saturating_mul(cycles) > MAX_POSITIONS
            && (POSITIONS_RANGE.0..=POSITIONS_RANGE.1).contains(&ppc)
        {
            c.push(
                "sweep.span",
                format!("\"{}\"", sweep.span.name()),
                format!(
                    "is {cycles} mesh cycles: with positions_per_cycle = {ppc} that is {} positions; at most {MAX_POSITIONS} are allowed (lower positions_per_cycle)",
                    ppc.saturating_mul(cycles)
                ),
            );
        }
        cycles
    }

    /// The model settings of `[model]`, with the checked number of slices.
    fn model_settings(&self, slices: u16) -> ModelSettings {
        let m = &self.model;
        let r = m.resolved();
        ModelSettings {
            contact: r.contact,
            coupling: m.coupling,
            fillet: m.fillet,
            tooth_modulus: r.tooth_modulus,
            coupling_side: m.coupling_side,
            evaluation: m.evaluation,
            extended_contact: r.extended_contact,
            slices,
            slice_coupling: m.slice_coupling,
        }
    }
}

/// Largest transverse contact ratio accepted: the equilibrium's exhaustive safeguard covers up to
/// 12 contacts (2¹² active sets), and no real spur or transverse helical mesh comes near 10.
pub const MAX_CONTACT_RATIO: f64 = 10.0;

/// Largest per-tooth pitch offset or runout accepted, as a fraction of the module (a pitch error of
/// a whole module is a different gear, not a deviation).
pub const MAX_TOOTH_OFFSET_MODULES: f64 = 0.5;

/// Closure tolerance of a single-pitch list: |Σ f_p| ≤ 1e-3 µm per tooth (the rounding of
/// charts printed to 0.001 µm), so rounded measured lists close and real gaps are caught.
pub const PITCH_CLOSURE_UM_PER_TOOTH: f64 = 1e-3;

/// The per-tooth deviations of one gear: pitch (cumulative or single, LOA or ISO reference circle),
/// runout and per-tooth flank overrides, each checked against the tooth count.
fn validate_teeth(
    c: &mut Collector,
    name: &str,
    g: &GearSpec,
    pair: &GearPair,
    side: Side,
) -> ToothDeviations {
    let gear = pair.gear_on(side);
    let z = gear.teeth as usize;
    let bound_um = MAX_TOOTH_OFFSET_MODULES * pair.module * 1e6;
    let mut out = ToothDeviations::default();
    if let Some(p) = &g.pitch_deviation {
        let key = |k: &str| format!("{name}.pitch_deviation.{k}");
        let to_loa = match p.measured_on {
            PitchReference::LineOfAction => 1.0,
            PitchReference::ReferenceCircle => pair.pressure_angle.cos(),
        };
        let check_len = |c: &mut Collector, k: &str, v: &[f64]| -> bool {
            if v.len() != z {
                c.push(
                    key(k),
                    format!("[{} values]", v.len()),
                    format!("needs one value per tooth: {z} values for z = {z}"),
                );
                return false;
            }
            let mut ok = true;
            for (i, &x) in v.iter().enumerate() {
                if !(x.is_finite() && x.abs() <= bound_um) {
                    c.push(
                        format!("{}[{i}]", key(k)),
                        x,
                        format!(
                            "must be a finite number in [−{bound_um:.1}, {bound_um:.1}] µm (half a module)"
                        ),
                    );
                    ok = false;
                }
            }
            ok
        };
        let cumulative: Option<Vec<f64>> = match (&p.cumulative_um, &p.single_um) {
            (Some(cum), None) => check_len(c, "cumulative_um", cum).then(|| cum.clone()),
            (None, Some(single)) => {
                if check_len(c, "single_um", single) {
                    let sum: f64 = single.iter().sum();
                    let tol = PITCH_CLOSURE_UM_PER_TOOTH * z as f64;
                    if sum.abs() > tol {
                        c.push(
                            key("single_um"),
                            format!("[sum {sum:.4} µm]"),
                            format!(
                                "single pitch deviations must close around the gear: their sum must be 0 within {tol:.3} µm"
                            ),
                        );
                        None
                    } else {
                        let mut run = 0.0;
                        Some(
                            single
                                .iter()
                                .map(|f| {
                                    run += f;
                                    run
                                })
                                .collect(),
                        )
                    }
                } else {
                    None
                }
            }
            (Some(_), Some(_)) => {
                c.push(
                    key("single_um"),
                    "",
                    "give either cumulative_um or single_um, not both",
                );
                None
            }
            (None, None) => {
                c.missing(&key("cumulative_um"), "or single_um: one value per tooth");
                None
            }
        };
        if let Some(cum) = cumulative {
            out.pitch = cum.iter().map(|v| v * 1e-6 * to_loa).collect();
        }
    }
    if let Some(r) = &g.runout {
        let key = |k: &str| format!("{name}.runout.{k}");
        let e = c.number(
            &key("eccentricity_um"),
            r.eccentricity_um,
            Range::closed(0.0, bound_um),
            "µm (half a module)",
        );
        let ph = c.number(
            &key("phase_deg"),
            r.phase_deg,
            const { crate::keys::range("{gear}.runout.phase_deg") },
            "degrees",
        );
        if let (Some(e), Some(ph)) = (e, ph) {
            out.runout = Some(Runout {
                eccentricity: e * 1e-6,
                phase: ph.to_radians(),
            });
        }
    }
    let mut seen = vec![false; z];
    for (k, t) in g.tooth.iter().enumerate() {
        let tname = format!("{name}.tooth[{k}]");
        if !(1..=z as i64).contains(&t.index) {
            c.push(
                format!("{tname}.index"),
                t.index,
                format!("must be a tooth number in [1, {z}]"),
            );
            continue;
        }
        let i = t.index as usize - 1;
        if seen[i] {
            c.push(
                format!("{tname}.index"),
                t.index,
                "is listed twice: give each tooth one [[tooth]] table",
            );
            continue;
        }
        seen[i] = true;
        if t.tip_relief.is_none() && t.profile_deviation.is_none() {
            c.push(
                tname.clone(),
                "",
                "overrides nothing: give tip_relief or profile_deviation",
            );
            continue;
        }
        let relief = t
            .tip_relief
            .as_ref()
            .and_then(|r| validate_relief(c, &tname, r, pair, side));
        let table = t
            .profile_deviation
            .as_ref()
            .and_then(|d| validate_table(c, &tname, d, gear));
        out.overrides.push(ToothOverride {
            tooth: t.index as u32,
            relief,
            table,
        });
    }
    out
}

fn check_kinematics(c: &mut Collector, pair: &GearPair, center_given: bool) {
    if pair.s_a <= 0.0 {
        c.push(
            "gear.addendum_coeff",
            pair.gear.addendum_coeff,
            format!(
                "the gear tip reaches below the pinion base circle (s_A = {:.4} mm < 0: involute interference); reduce the gear addendum or add pinion profile shift",
                pair.s_a * 1e3
            ),
        );
    }
    if !pair.is_internal() && pair.s_e >= pair.n1n2 {
        c.push(
            "pinion.addendum_coeff",
            pair.pinion.addendum_coeff,
            format!(
                "the pinion tip reaches below the gear base circle (s_E = {:.4} mm ≥ N1N2 = {:.4} mm: involute interference)",
                pair.s_e * 1e3,
                pair.n1n2 * 1e3
            ),
        );
    }
    if pair.s_e <= pair.s_a {
        // The tip circles cut the line of action in the wrong order: no point of the line is
        // reached by both flanks, so there is no path of contact (the "contact ratio" formula
        // would be negative).
        let (key, value) = if center_given {
            ("pair.center_distance_mm", shown(pair.center_distance * 1e3))
        } else {
            ("pair", String::new())
        };
        c.push(
            key,
            value,
            format!(
                "at this centre distance the tips never reach the line of action together: the tip circles leave no path of contact (its length would be {} mm); bring the gears closer (the zero-backlash distance, by leaving pair.center_distance_mm out) or raise the addenda",
                shown(((pair.s_e - pair.s_a) * 1e3 * 1e4).round() / 1e4)
            ),
        );
    } else if pair.total_contact_ratio() < 1.0 {
        // Continuous meshing needs the total contact ratio ε_γ = ε_α + ε_β ≥ 1 (ISO 21771:2007
        // §5.4.5); for a spur pair ε_β = 0 and ε_γ = ε_α.
        let eb = pair.helix.overlap_ratio;
        c.push(
            "pair",
            if eb > 0.0 {
                format!(
                    "total contact ratio ε_γ = ε_α + ε_β = {:.4} + {eb:.4} = {:.4}",
                    pair.contact_ratio,
                    pair.total_contact_ratio()
                )
            } else {
                format!("contact ratio {:.4}", pair.contact_ratio)
            },
            "the gears cannot mesh continuously: the (total) contact ratio must be at least 1",
        );
    } else if pair.contact_ratio >= MAX_CONTACT_RATIO {
        c.push(
            "pair",
            format!("contact ratio {:.4}", pair.contact_ratio),
            format!("contact ratios below {MAX_CONTACT_RATIO} are supported"),
        );
    }
}

/// Largest input text (bytes): 8 MiB. A real input is a few kB; with per-tooth charts of a
/// thousand-tooth gear it stays well below 1 MiB. The TOML value tree takes about 60 bytes of
/// memory per byte of a long array, so the bound keeps parsing under about half a GB.
pub const MAX_INPUT_BYTES: usize = 8 << 20;

/// Parses TOML text into an [`InputSpec`]; syntax and type errors carry line and column, and
/// unknown keys are reported with the nearest known key. Text longer than [`MAX_INPUT_BYTES`]
/// is refused before it is parsed.
pub fn parse_toml(text: &str) -> Result<InputSpec, InputError> {
    let table = parse_table(text)?;
    let mut problems = Vec::new();
    crate::keys::check_unknown_keys(&table, text, &mut problems);
    crate::keys::check_types(&table, text, &mut problems);
    if !problems.is_empty() {
        let further = problems_past_the_keys(table, &problems);
        problems.extend(further);
        return Err(InputError { problems });
    }
    toml::from_str::<InputSpec>(text).map_err(|e| toml_error(text, &e))
}

/// Parses TOML text into its table (syntax errors with line and column), refusing text longer
/// than [`MAX_INPUT_BYTES`] before it is parsed.
pub fn parse_table(text: &str) -> Result<toml::Table, InputError> {
    if text.len() > MAX_INPUT_BYTES {
        return Err(InputError {
            problems: vec![InputProblem {
                key: "input".into(),
                value: format!("{} bytes", text.len()),
                message: format!(
                    "is larger than the largest input gearmesh reads, {MAX_INPUT_BYTES} bytes (8 MiB; a real input is a few kB): check that this is the gear input file"
                ),
                location: None,
            }],
        });
    }
    toml::from_str(text).map_err(|e| toml_error(text, &e))
}

/// Every problem at once: with the unknown and mistyped keys of `found` taken out of `table`,
/// what the rest of the input still lacks (a missing required key) or gets wrong (a value out
/// of its range, a rule of the pair), so that a misspelt key does not hide them. A problem
/// already named by key in `found` is not repeated.
fn problems_past_the_keys(mut table: toml::Table, found: &[InputProblem]) -> Vec<InputProblem> {
    for p in found {
        remove_path(&mut table, &p.key);
    }
    let named = |key: &str| found.iter().any(|p| p.key == key);
    match InputSpec::deserialize(toml::Value::Table(table)) {
        Ok(spec) => match spec.check() {
            Ok(_) => Vec::new(),
            Err(e) => e.problems.into_iter().filter(|p| !named(&p.key)).collect(),
        },
        // Only what the key checks cannot see: a required key that is missing.
        Err(e) if e.message().contains("missing field") => vec![InputProblem {
            key: "toml".into(),
            value: String::new(),
            message: e.message().trim().to_string(),
            location: None,
        }],
        Err(_) => Vec::new(),
    }
}

/// Removes the dotted `path` (plain table keys only) from `table`; nothing when it is not there.
fn remove_path(table: &mut toml::Table, path: &str) {
    let mut parts: Vec<&str> = path.split('.').collect();
    let Some(last) = parts.pop() else { return };
    let mut t = table;
    for part in parts {
        match t.get_mut(part) {
            Some(toml::Value::Table(inner)) => t = inner,
            _ => return,
        }
    }
    t.remove(last);
}

fn toml_error(text: &str, e: &toml::de::Error) -> InputError {
    let location = e.span().map(|s| line_col(text, s.start));
    InputError {
        problems: vec![InputProblem {
            key: "toml".into(),
            value: String::new(),
            message: e.message().trim().to_string(),
            location,
        }],
    }
}
