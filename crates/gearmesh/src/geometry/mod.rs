//! Involute gear geometry and the kinematics of the pair (docs/model.md §2, §3).
//!
//! Everything here is SI (m, rad) and derived once from the validated input.

pub mod extended;
pub mod helical;
mod involute;
mod report;
pub mod rounding;
mod tooth_form;

pub use helical::Helix;
pub use involute::{inv, inv_inverse};
pub use report::{GearReport, HelixReport, PairReport};
pub use tooth_form::{
    tooth_outline, GeneratedTooth, Point, RackProfile, ToothForm, ToothFormProblem, ToothOutline,
};

use std::f64::consts::PI;

/// Which gear of the pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// The driving gear (torque T0 acts on it).
    Pinion,
    /// The driven gear.
    Gear,
}

/// The part of the tooth below the base circle (docs/model.md §3, Chen & Shao 2011).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RootForm {
    /// R_f < R_b: a straight segment of half thickness h_b = R_b sin α2 from the root chord to
    /// the base circle; `alpha3 = asin(R_b sin α2 / R_f)`, `d1 = R_b cos α2 − R_f cos α3`.
    Straight { alpha3: f64, d1: f64 },
    /// R_f ≥ R_b: the involute extended down to the root circle, upper limit α5 with
    /// (R_f/R_b)² = 1 + (α2 − α5)².
    ExtendedInvolute { alpha5: f64 },
    /// The rack-generated tooth (docs/model.md §12, `tooth_form = "generated"`): involute above the
    /// form circle, the rack's tip-circle envelope below it down to the root circle.
    Generated(GeneratedTooth),
    /// The tooth of an internal gear (ring, docs/model.md §24): the involute from the tip circle
    /// (inside) out to the root circle (outside), t_f = sqrt((R_f/R_b)² − 1) its roll angle there.
    Internal { t_f: f64 },
}

/// The data that define one gear of the pair (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearBlank {
    /// Number of teeth z.
    pub teeth: u32,
    /// Profile shift coefficient x.
    pub profile_shift: f64,
    /// Addendum coefficient ha*.
    pub addendum_coeff: f64,
    /// Tip clearance coefficient c*.
    pub tip_clearance_coeff: f64,
    /// Hub bore radius r_int (m).
    pub bore_radius: f64,
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio ν.
    pub poisson_ratio: f64,
}

/// One gear of the pair with its derived tooth geometry (docs/model.md §2–3).
#[derive(Debug, Clone, PartialEq)]
pub struct Gear {
    /// Number of teeth z.
    pub teeth: u32,
    /// Profile shift coefficient x.
    pub profile_shift: f64,
    /// Addendum coefficient ha*.
    pub addendum_coeff: f64,
    /// Tip clearance coefficient c*.
    pub tip_clearance_coeff: f64,
    /// Hub bore radius r_int (m); for an internal gear the rim's outer radius R_o (m).
    pub bore_radius: f64,
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio ν.
    pub poisson_ratio: f64,
    /// An internal gear (ring, docs/model.md §24): teeth inside the rim, tip circle inside the
    /// reference circle.
    pub internal: bool,
    /// Pitch radius R = m z / 2 (m).
    pub pitch_radius: f64,
    /// Base radius R_b = R cos α0 (m).
    pub base_radius: f64,
    /// Tip (addendum) radius R_a = R + (ha* + x) m (m).
    pub tip_radius: f64,
    /// Root (dedendum) radius R_f = R − (ha* + c* − x) m (m).
    pub root_radius: f64,
    /// Half tooth angle on the base circle α2 = π/(2z) + 2 x tan α0 / z + inv α0 (rad): the half
    /// angular thickness at radius r is α2 − inv α_r. For an internal gear α2 = π/(2z) +
    /// 2 x tan α0 / z − inv α0 and the half angular thickness is α2 + inv α_r (docs/model.md §24.1).
    pub alpha2: f64,
    /// Root segment form.
    pub root_form: RootForm,
    /// Distance of the root chord from the gear centre along the tooth centre line, x_r (m).
    pub root_chord: f64,
    /// Half angle of the tooth at the root circle θf (rad).
    pub theta_f: f64,
    /// Tooth thickness at the root circle S_f = 2 R_f sin θf (m).
    pub root_thickness: f64,
}

impl Gear {
    /// Derives the tooth geometry of one gear (docs/model.md §2 and the root cases of §3).
    pub fn new(blank: GearBlank, module: f64, pressure_angle: f64) -> Self {
        let GearBlank {
            teeth,
            profile_shift,
            addendum_coeff,
            tip_clearance_coeff,
            bore_radius,
            youngs_modulus,
            poisson_ratio,
        } = blank;
        let z = f64::from(teeth);
        let pitch_radius = module * z / 2.0;
        let base_radius = pitch_radius * pressure_angle.cos();
        let tip_radius = pitch_radius + (addendum_coeff + profile_shift) * module;
        let root_radius =
            pitch_radius - (addendum_coeff + tip_clearance_coeff - profile_shift) * module;
        let alpha2 =
            PI / (2.0 * z) + 2.0 * profile_shift * pressure_angle.tan() / z + inv(pressure_angle);
        let (root_form, root_chord, theta_f, root_thickness) = if root_radius < base_radius {
            let alpha3 = (base_radius * alpha2.sin() / root_radius).asin();
            let d1 = base_radius * alpha2.cos() - root_radius * alpha3.cos();
            (
                RootForm::Straight { alpha3, d1 },
                root_radius * alpha3.cos(),
                alpha3,
                2.0 * root_radius * alpha3.sin(),
            )
        } else {
            let alpha5 = alpha2 - ((root_radius / base_radius).powi(2) - 1.0).sqrt();
            let xr = base_radius * (alpha5.cos() - (alpha2 - alpha5) * alpha5.sin());
            let hr = base_radius * (alpha5.sin() + (alpha2 - alpha5) * alpha5.cos());
            (
                RootForm::ExtendedInvolute { alpha5 },
                xr,
                (hr / xr).atan(),
                2.0 * hr,
            )
        };
        Self {
            teeth,
            profile_shift,
            addendum_coeff,
            tip_clearance_coeff,
            bore_radius,
            youngs_modulus,
            poisson_ratio,
            internal: false,
            pitch_radius,
            base_radius,
            tip_radius,
            root_radius,
            alpha2,
            root_form,
            root_chord,
            theta_f,
            root_thickness,
        }
    }

    /// Derives the tooth geometry of an internal gear (ring; docs/model.md §24.1, the signs of
    /// ISO 21771 with z > 0): `blank.bore_radius` is the rim's outer radius R_o; tip R_a = R −
    /// (ha* + x) m (inside the reference circle), root R_f = R + (ha* + c* − x) m; x > 0 thickens
    /// the tooth, s = m(π/2 + 2x tan α0). The involute runs from the tip out to the root circle:
    /// root half angle θf = α2 + inv α_f (cos α_f = R_b/R_f), root chord x_f = R_f cos θf.
    pub fn new_internal(blank: GearBlank, module: f64, pressure_angle: f64) -> Self {
        let z = f64::from(blank.teeth);
        let (x, ha, c) = (
            blank.profile_shift,
            blank.addendum_coeff,
            blank.tip_clearance_coeff,
        );
        let pitch_radius = module * z / 2.0;
        let base_radius = pitch_radius * pressure_angle.cos();
        let tip_radius = pitch_radius - (ha + x) * module;
        let root_radius = pitch_radius + (ha + c - x) * module;
        let alpha2 = PI / (2.0 * z) + 2.0 * x * pressure_angle.tan() / z - inv(pressure_angle);
        let t_f = ((root_radius / base_radius).powi(2) - 1.0).max(0.0).sqrt();
        let theta_f = alpha2 + t_f - t_f.atan();
        Self {
            teeth: blank.teeth,
            profile_shift: x,
            addendum_coeff: ha,
            tip_clearance_coeff: c,
            bore_radius: blank.bore_radius,
            youngs_modulus: blank.youngs_modulus,
            poisson_ratio: blank.poisson_ratio,
            internal: true,
            pitch_radius,
            base_radius,
            tip_radius,
            root_radius,
            alpha2,
            root_form: RootForm::Internal { t_f },
            root_chord: root_radius * theta_f.cos(),
            theta_f,
            root_thickness: 2.0 * root_radius * theta_f.sin(),
        }
    }

    /// The radius `d` from radius `r` toward this gear's root: r − d (external), r + d (internal).
    pub fn toward_root(&self, r: f64, d: f64) -> f64 {
        if self.internal {
            r + d
        } else {
            r - d
        }
    }

    /// The gear body below the teeth as (inner, outer) radius of its annulus for masses and
    /// inertias: (r_int, R) for an external gear, (R, R_o) for a ring (docs/model.md §24).
    pub fn body_annulus(&self) -> (f64, f64) {
        if self.internal {
            (self.pitch_radius, self.bore_radius)
        } else {
            (self.bore_radius, self.pitch_radius)
        }
    }

    /// Upper limit of the involute integration variable: α2 (straight root), α5 (R_f ≥ R_b) or
    /// α_form (generated form: the involute ends at the form circle).
    pub fn alpha_top(&self) -> f64 {
        match self.root_form {
            RootForm::Straight { .. } => self.alpha2,
            RootForm::ExtendedInvolute { alpha5 } => alpha5,
            RootForm::Generated(t) => t.alpha_form,
            RootForm::Internal { t_f } => t_f,
        }
    }

    /// Shear modulus G = E / (2(1 + ν)).
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// hf = R_f / r_int, the fillet-foundation and coupling fit variable (docs/model.md §4). For
    /// an internal gear the external gear with the same body thickness R_o − R_f below its root:
    /// hf = R_f / (2 R_f − R_o) (docs/model.md §24.3).
    pub fn hf(&self) -> f64 {
        if self.internal {
            self.root_radius / (2.0 * self.root_radius - self.bore_radius)
        } else {
            self.root_radius / self.bore_radius
        }
    }

    /// Lever arm of the fillet-foundation load, u_f = R_b / cos α1 − x_r (docs/model.md §3): the
    /// distance from the root chord to where the line of action crosses the tooth centre line
    /// (at R_b / cos α1 for either gear type); x_f − R_b / cos α1 for an internal gear, whose
    /// root lies outside.
    pub fn fillet_lever(&self, alpha1: f64) -> f64 {
        let crossing = self.base_radius / alpha1.cos();
        if self.internal {
            self.root_chord - crossing
        } else {
            crossing - self.root_chord
        }
    }

    /// Half tooth thickness at the load point h = R_b[(α1 + α2) cos α1 − sin α1] (m); for an
    /// internal gear h = R_b[sin α1 − (α1 − α2) cos α1] (docs/model.md §24.3).
    pub fn half_thickness_at_load(&self, alpha1: f64) -> f64 {
        if self.internal {
            self.base_radius * (alpha1.sin() - (alpha1 - self.alpha2) * alpha1.cos())
        } else {
            self.base_radius * ((alpha1 + self.alpha2) * alpha1.cos() - alpha1.sin())
        }
    }

    /// Half tooth thickness on the tip circle (m), from the involute: R_a (α2 − inv α_a) with
    /// cos α_a = R_b/R_a. Negative means a pointed (impossible) tooth.
    pub fn tip_half_thickness(&self) -> f64 {
        let alpha_a = (self.base_radius / self.tip_radius).min(1.0).acos();
        if self.internal {
            self.tip_radius * (self.alpha2 + inv(alpha_a))
        } else {
            self.tip_radius * (self.alpha2 - inv(alpha_a))
        }
    }
}

/// The zero-backlash working pressure angle: inv α_w = inv α0 + 2 tan α0 (x_p + x_g)/(z_p + z_g);
/// for an internal gear inv α_w = inv α0 − 2 tan α0 (x_p + x_g)/(z_g − z_p) (ISO 21771 with the
/// ring's z < 0; docs/model.md §24.2). None when inv α_w ≤ 0 or z_g ≤ z_p for a ring.
pub fn zero_backlash_pressure_angle(
    pinion: &Gear,
    gear: &Gear,
    pressure_angle: f64,
) -> Option<f64> {
    let shifts = 2.0 * pressure_angle.tan() * (pinion.profile_shift + gear.profile_shift);
    let v = if gear.internal {
        let dz = f64::from(gear.teeth) - f64::from(pinion.teeth);
        if dz <= 0.0 {
            return None;
        }
        inv(pressure_angle) - shifts / dz
    } else {
        inv(pressure_angle) + shifts / f64::from(pinion.teeth + gear.teeth)
    };
    (v > 0.0).then(|| inv_inverse(v))
}

/// The base radii that fix the centre distance, a cos α_w: R_bp + R_bg for an external pair,
/// R_bg − R_bp for an internal one (docs/model.md §24.2).
pub fn centre_base_radii(pinion: &Gear, gear: &Gear) -> f64 {
    if gear.internal {
        gear.base_radius - pinion.base_radius
    } else {
        pinion.base_radius + gear.base_radius
    }
}

/// A validated gear pair: the two gears, the face width and the operating kinematics (docs/model.md §2).
#[derive(Debug, Clone, PartialEq)]
pub struct GearPair {
    /// Module m (m).
    pub module: f64,
    /// Standard pressure angle α0 (rad).
    pub pressure_angle: f64,
    /// Face width W (m).
    pub face_width: f64,
    /// The driving gear.
    pub pinion: Gear,
    /// The driven gear.
    pub gear: Gear,
    /// Operating centre distance a (m).
    pub center_distance: f64,
    /// Working pressure angle α_w (rad), cos α_w = (R_bp + R_bg)/a; (R_bg − R_bp)/a for a ring.
    pub working_pressure_angle: f64,
    /// Length N1N2 = a sin α_w of the line of action between the base tangent points (m). For an
    /// internal gear N2 lies on the same side of the pitch point as N1, at s = −N1N2.
    pub n1n2: f64,
    /// Start of contact A on the LOA, s_A = N1N2 − sqrt(R_ag² − R_bg²) (m); for an internal gear
    /// sqrt(R_ag² − R_bg²) − N1N2 (the ring's tip, docs/model.md §24.2).
    pub s_a: f64,
    /// End of contact E on the LOA, s_E = sqrt(R_ap² − R_bp²) (m).
    pub s_e: f64,
    /// Base pitch p_b = 2π R_bp / z_p (m).
    pub base_pitch: f64,
    /// Transverse contact ratio ε = (s_E − s_A)/p_b.
    pub contact_ratio: f64,
    /// A given centre distance short of the zero-backlash distance a0 by no more than the
    /// rounding of the inputs explains (m): the pair is built at a0, the teeth just touching
    /// (docs/model.md §2.1; `spec::rounding`). `None` otherwise.
    pub rounded_center_distance: Option<f64>,
    /// The helix ([`Helix::spur`] for a spur pair). For a helical pair `module` and
    /// `pressure_angle` are the transverse m_t and α_t and the gears are transverse sections
    /// (docs/model.md §22.1).
    pub helix: Helix,
}

impl GearPair {
    /// Builds the pair kinematics. Without a centre distance the zero-backlash distance is used:
    /// inv α_w = inv α0 + 2 tan α0 (x_p + x_g)/(z_p + z_g), a = (R_bp + R_bg)/cos α_w.
    pub fn new(
        module: f64,
        pressure_angle: f64,
        face_width: f64,
        pinion: Gear,
        gear: Gear,
        center_distance: Option<f64>,
    ) -> Self {
        let rb_sum = centre_base_radii(&pinion, &gear);
        let (center_distance, working_pressure_angle) = match center_distance {
            Some(a) => (a, (rb_sum / a).clamp(-1.0, 1.0).acos()),
            None => {
                // Validation refuses shifts without a working angle; 0 keeps this total.
                let aw =
                    zero_backlash_pressure_angle(&pinion, &gear, pressure_angle).unwrap_or(0.0);
                (rb_sum / aw.cos(), aw)
            }
        };
        let n1n2 = center_distance * working_pressure_angle.sin();
        let tip_roll_g = (gear.tip_radius.powi(2) - gear.base_radius.powi(2))
            .max(0.0)
            .sqrt();
        let s_a = if gear.internal {
            tip_roll_g - n1n2
        } else {
            n1n2 - tip_roll_g
        };
        let s_e = (pinion.tip_radius.powi(2) - pinion.base_radius.powi(2)).sqrt();
        let base_pitch = 2.0 * PI * pinion.base_radius / f64::from(pinion.teeth);
        let contact_ratio = (s_e - s_a) / base_pitch;
        Self {
            module,
            pressure_angle,
            face_width,
            pinion,
            gear,
            center_distance,
            working_pressure_angle,
            n1n2,
            s_a,
            s_e,
            base_pitch,
            contact_ratio,
            rounded_center_distance: None,
            helix: Helix::spur(),
        }
    }

    /// The same pair with its helix (the gears and kinematics must already be the transverse
    /// ones, see [`helical`]).
    pub fn with_helix(mut self, helix: Helix) -> Self {
        self.helix = helix;
        self
    }

    /// Total contact ratio ε_γ = ε_α + ε_β (ISO 21771 Eq. 81).
    pub fn total_contact_ratio(&self) -> f64 {
        self.contact_ratio + self.helix.overlap_ratio
    }

    /// Length on the line of action spanned by one contact line across the face, b tan β_b
    /// (= ε_β p_bt; 0 for a spur pair).
    pub fn contact_line_span(&self) -> f64 {
        self.face_width * self.helix.base_helix_angle.tan()
    }

    /// The gear on `side`.
    pub fn gear_on(&self, side: Side) -> &Gear {
        match side {
            Side::Pinion => &self.pinion,
            Side::Gear => &self.gear,
        }
    }

    /// Force angle α1 of the tooth of `side` in contact at LOA position s (docs/model.md §2):
    /// α1,p = s/R_bp − α2,p, α1,g = (N1N2 − s)/R_bg − α2,g; for an internal gear
    /// α1,g = (N1N2 + s)/R_bg + α2,g (docs/model.md §24.3). Either way the angle between the
    /// force and the normal to the tooth centre line, positive when it compresses the tooth.
    pub fn force_angle(&self, side: Side, s: f64) -> f64 {
        match side {
            Side::Pinion => s / self.pinion.base_radius - self.pinion.alpha2,
            Side::Gear if self.gear.internal => {
                self.roll_length(side, s) / self.gear.base_radius + self.gear.alpha2
            }
            Side::Gear => self.roll_length(side, s) / self.gear.base_radius - self.gear.alpha2,
        }
    }

    /// Roll length of the tooth of `side` at LOA position s: its distance from that gear's
    /// base tangent point (s for the pinion, N1N2 − s for the gear, N1N2 + s for a ring).
    #[inline]
    pub fn roll_length(&self, side: Side, s: f64) -> f64 {
        match side {
            Side::Pinion => s,
            Side::Gear if self.gear.internal => self.n1n2 + s,
            Side::Gear => self.n1n2 - s,
        }
    }

    /// The LOA position where the tooth of `side` is touched at roll length `roll` (the inverse
    /// of [`GearPair::roll_length`]).
    #[inline]
    pub fn s_at_roll(&self, side: Side, roll: f64) -> f64 {
        match side {
            Side::Pinion => roll,
            Side::Gear if self.gear.internal => roll - self.n1n2,
            Side::Gear => self.n1n2 - roll,
        }
    }

    /// True for an internal (ring) gear pair (docs/model.md §24).
    pub fn is_internal(&self) -> bool {
        self.gear.internal
    }

    /// Radius on the tooth of `side` at LOA position s, sqrt(R_b² + roll²).
    pub fn radius_at(&self, side: Side, s: f64) -> f64 {
        let rb = self.gear_on(side).base_radius;
        rb.hypot(self.roll_length(side, s))
    }

    /// One mesh cycle of pinion rotation, 2π/z_p (rad).
    pub fn mesh_cycle_angle(&self) -> f64 {
        2.0 * PI / f64::from(self.pinion.teeth)
    }

    /// Transmitted force along the LOA, F = T0 / R_bp (N).
    pub fn mesh_force(&self, torque: f64) -> f64 {
        torque / self.pinion.base_radius
    }

    /// Radius on the gear reached by the pinion tip, and radius on the pinion reached by the gear
    /// tip: the start of active profile of each gear (m).
    pub fn start_of_active_profile(&self, side: Side) -> f64 {
        match side {
            Side::Pinion => self.radius_at(Side::Pinion, self.s_a),
            Side::Gear => self.radius_at(Side::Gear, self.s_e),
        }
    }
}
