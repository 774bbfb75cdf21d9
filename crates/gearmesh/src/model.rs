//! Model settings and the prepared pair: everything that depends only on the geometry and the
//! settings, computed once, then evaluated at any mesh position for any load and deviations.

use crate::deviations::PreparedDeviations;
use crate::faults::{Faults, PreparedFaults};
use crate::geometry::extended::{approaching_corner, involute_start_roll, leaving_corner};
use crate::geometry::{GearPair, Side};
use crate::numerics::chains::ChainCoupling;
use crate::numerics::chebyshev::VectorChebyshev;
use crate::numerics::quadrature::{AdaptiveGaussKronrod, GradedGaussLegendre};
use crate::solver::{
    ContactVec, Jacobian, Solution, SolveError, SolverOptions, StopReason, Strategy,
};
use crate::stiffness::beam::BeamCompliance;
use crate::stiffness::coupling::{
    adjacent_pair_coupling, CouplingCoefficients, CouplingSide, ToothLoad,
};
use crate::stiffness::foundation::{fillet_compliance, FilletCoefficients, FilletModel};
use crate::stiffness::generated::tooth_beam_compliance;
use crate::stiffness::hertz::{ContactModel, Law, PowerLaw, WeberLaw};
use smallvec::SmallVec;

mod position;
mod slicing;
pub use position::FACE_STRIPS;
pub use slicing::{chain_compliance, FaceSlicing};

/// Modulus used in the three beam terms (docs/model.md §3, setting `tooth_modulus`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum ToothModulus {
    /// E as written (plane stress; the paper). Default.
    #[default]
    #[serde(rename = "E")]
    E,
    /// E/(1 − ν²) (plane strain) in bending, shear and axial terms; fillet and coupling fits are
    /// plane-strain fits already and are unchanged.
    #[serde(rename = "plane_strain")]
    PlaneStrain,
    /// Plane strain in every elastic term (docs/model.md §23.3): E/(1 − ν²) in bending, axial
    /// compression, the fillet foundation (Eq. 5) and the coupling (Eqs. 8–9), whose fits are
    /// read as plane-stress forms; shear with G = E/(2(1 + ν)), which plane strain leaves unchanged.
    #[serde(rename = "plane_strain_full")]
    PlaneStrainFull,
}

/// How the beam integrals are evaluated along the path of contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Evaluation {
    /// Chebyshev interpolants over the path of contact, built once from graded Gauss–Legendre
    /// quadrature (agrees with `reference` to ≤ 1e-9 relative, tested). Default.
    #[default]
    Interpolated,
    /// Adaptive Gauss–Kronrod quadrature (rel. tol. 1e-13) at every position: slow, obviously
    /// correct.
    Reference,
}

/// The settings that make the paper's four methods (its Fig. 12) and the options of
/// docs/model.md. `Default` is the documented default of every `model.*` key (the paper's full
/// model: nonlinear contact, coupling on, Table A.1, E, `opposite`, interpolated).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct ModelSettings {
    /// Linear or nonlinear Hertzian contact.
    pub contact: ContactModel,
    /// Gear-body coupling between adjacent loaded teeth (Eqs. 8–9) on or off.
    pub coupling: bool,
    /// Fillet-foundation coefficient fit.
    pub fillet: FilletModel,
    /// Modulus of the beam terms.
    pub tooth_modulus: ToothModulus,
    /// Which neighbour Xie's tooth 2 is.
    pub coupling_side: CouplingSide,
    /// Interpolated (fast) or reference evaluation of the beam terms.
    pub evaluation: Evaluation,
    /// Candidate contacts outside the path of contact: the tip corners of the approaching and
    /// the leaving tooth against the mating flanks (docs/model.md §23.2). Off in the paper.
    pub extended_contact: bool,
    /// Slices across the face (docs/model.md §22): 1 = the unsliced spur model.
    pub slices: u16,
    /// Elastic (Pasternak) coupling of the slices of one tooth (docs/model.md §22.4).
    pub slice_coupling: bool,
}

impl Default for ModelSettings {
    fn default() -> Self {
        Self {
            contact: ContactModel::default(),
            coupling: true,
            fillet: FilletModel::default(),
            tooth_modulus: ToothModulus::default(),
            coupling_side: CouplingSide::default(),
            evaluation: Evaluation::default(),
            extended_contact: false,
            slices: 1,
            slice_coupling: true,
        }
    }
}

impl ModelSettings {
    /// The paper's full model: nonlinear contact, coupling on, Table A.1, E, `opposite` (the
    /// defaults).
    pub fn paper() -> Self {
        Self::default()
    }
}

pub use crate::problems::Warning;

pub use crate::contact::ToothCompliance;

/// Bending, shear, axial and fillet compliance of one gear's tooth along s.
type ToothInterpolant = VectorChebyshev<4>;

#[derive(Debug, Clone, PartialEq)]
enum BeamEvaluator {
    Interpolated(ToothInterpolant),
    Reference,
}

#[derive(Debug, Clone, PartialEq)]
struct PreparedGear {
    side: Side,
    e_beam: f64,
    /// Modulus of the fillet-foundation and coupling formulas (E, or E/(1 − ν²) with
    /// `plane_strain_full`).
    e_body: f64,
    /// Factor on the shear term: 1, or 1/(1 − ν²) with `plane_strain_full` (shear with G).
    shear_scale: f64,
    /// LOA-equivalent positions s at which this gear's tooth may be loaded: [s_A, s_E], widened
    /// to the extended contacts' reach with `extended_contact`.
    domain: (f64, f64),
    beam: BeamEvaluator,
    fillet: FilletCoefficients,
    coupling: CouplingCoefficients,
    /// Xie's tooth 1 is the tooth of the later pair (k+1) — see docs/model.md §5.
    xie_tooth1_is_later: bool,
}

/// Relative tolerance of the Chebyshev coefficient tail: 1e-13 of the largest coefficient keeps
/// the interpolants within ~1e-12 of the direct evaluation (tested ≤ 1e-9), a little above the
/// round-off floor of the sampled quadrature.
const INTERPOLANT_TOLERANCE: f64 = 1e-13;

/// A gear pair prepared for evaluation under fixed settings (docs/model.md §3–6).
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedPair {
    pair: GearPair,
    settings: ModelSettings,
    contact: PowerLaw,
    solver: SolverOptions,
    pinion: PreparedGear,
    gear: PreparedGear,
    warnings: Vec<Warning>,
    /// Interpolation domain on the LOA (slightly wider than [s_A, s_E]).
    domain: (f64, f64),
    /// Coupling of adjacent pairs as a function of the earlier pair's s (the later one is one
    /// base pitch further): pinion/gear at earlier/later. None when coupling is off or in
    /// reference mode.
    coupling_interpolant: Option<VectorChebyshev<4>>,
    /// Cached geometry of one sweep grid: (positions per cycle, geometry per position).
    grid: Option<(usize, Vec<MeshGeometry>)>,
    /// The faulty teeth (docs/model.md §19), prepared once; None for a healthy pair (the fast path).
    faults: Option<Box<PreparedFaults>>,
    /// The face slicing (docs/model.md §22) of a helical pair or of more than one slice; None for
    /// the unsliced spur model.
    slicing: Option<Box<FaceSlicing>>,
}

/// Coupling compliances between the teeth of adjacent pairs k and k+1 (m/N).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct AdjacentCoupling {
    /// Pinion: displacement at pair k due to a unit force on pair k+1.
    pub pinion_at_earlier: f64,
    /// Pinion: displacement at pair k+1 due to a unit force on pair k.
    pub pinion_at_later: f64,
    /// Gear: displacement at pair k due to a unit force on pair k+1.
    pub gear_at_earlier: f64,
    /// Gear: displacement at pair k+1 due to a unit force on pair k.
    pub gear_at_later: f64,
}

impl PreparedPair {
    /// Prepares `pair` under `settings`: fillet and coupling coefficients per gear, the beam
    /// interpolants over the path of contact, the contact law, and the fitted-range warnings.
    pub fn new(pair: GearPair, settings: ModelSettings) -> Self {
        let pad = 1e-6 * pair.base_pitch;
        let domain = (pair.s_a - pad, pair.s_e + pad);
        let prepare = |side: Side| {
            let g = pair.gear_on(side);
            let plane = 1.0 - g.poisson_ratio.powi(2);
            let (e_beam, e_body, shear_scale) = match settings.tooth_modulus {
                ToothModulus::E => (g.youngs_modulus, g.youngs_modulus, 1.0),
                ToothModulus::PlaneStrain => (g.youngs_modulus / plane, g.youngs_modulus, 1.0),
                ToothModulus::PlaneStrainFull => (
                    g.youngs_modulus / plane,
                    g.youngs_modulus / plane,
                    1.0 / plane,
                ),
            };
            // With extended contact the flank of this gear may be touched below its start of
            // active profile, down to the start of its involute (at most one base pitch).
            let gear_domain = if settings.extended_contact {
                let start = involute_start_roll(&pair, side);
                match side {
                    Side::Pinion => (start.max(pair.s_a - pair.base_pitch) - pad, domain.1),
                    Side::Gear => (
                        domain.0,
                        pair.s_at_roll(Side::Gear, start)
                            .min(pair.s_e + pair.base_pitch)
                            + pad,
                    ),
                }
            } else {
                domain
            };
            let beam = match settings.evaluation {
                Evaluation::Reference => BeamEvaluator::Reference,
                Evaluation::Interpolated => {
                    let fillet = FilletCoefficients::for_gear(settings.fillet, g);
                    let direct = |s: f64| {
                        let alpha1 = pair.force_angle(side, s);
                        let b = tooth_beam_compliance(
                            g,
                            alpha1,
                            e_beam,
                            pair.face_width,
                            &GradedGaussLegendre,
                        );
                        let f = fillet_compliance(
                            &fillet,
                            alpha1,
                            g.fillet_lever(alpha1),
                            g.root_thickness,
                            e_body,
                            pair.face_width,
                        );
                        [b.bending, b.shear * shear_scale, b.axial, f]
                    };
                    BeamEvaluator::Interpolated(VectorChebyshev::adaptive(
                        &direct,
                        gear_domain.0,
                        gear_domain.1,
                        INTERPOLANT_TOLERANCE,
                    ))
                }
            };
            let opposite = settings.coupling_side == CouplingSide::Opposite;
            PreparedGear {
                side,
                e_beam,
                e_body,
                shear_scale,
                domain: gear_domain,
                beam,
                fillet: FilletCoefficients::for_gear(settings.fillet, g),
                coupling: CouplingCoefficients::for_gear(g),
                xie_tooth1_is_later: match side {
                    Side::Pinion => opposite,
                    Side::Gear => !opposite,
                },
            }
        };
        let pinion = prepare(Side::Pinion);
        let gear = prepare(Side::Gear);
        let contact = PowerLaw::new(
            settings.contact,
            pair.pinion.youngs_modulus,
            pair.pinion.poisson_ratio,
            pair.gear.youngs_modulus,
            pair.gear.poisson_ratio,
            pair.face_width,
        );
        let mut out = Self {
            pair,
            settings,
            contact,
            solver: SolverOptions::default(),
            pinion,
            gear,
            warnings: Vec::new(),
            domain,
            coupling_interpolant: None,
            grid: None,
            faults: None,
            slicing: None,
        };
        if settings.slices > 1 || !out.pair.helix.is_spur() {
            out.slicing = Some(Box::new(FaceSlicing::new(
                &out.pair,
                usize::from(settings.slices),
                &out.contact,
                settings.slice_coupling,
            )));
            // Tens of contacts: the primal–dual active set (docs/model.md §22.3).
            out.solver.strategy = Strategy::PrimalDual;
            // One factorisation per active set: the chord steps (docs/model.md §22.3).
            out.solver.jacobian = Jacobian::Frozen;
        }
        if settings.coupling && settings.evaluation == Evaluation::Interpolated {
            let (lo, hi) = (domain.0, domain.1 - out.pair.base_pitch);
            if hi > lo {
                let pb = out.pair.base_pitch;
                let direct = |s: f64| {
                    let c = out.direct_adjacent_coupling(s, s + pb);
                    [
                        c.pinion_at_earlier,
                        c.pinion_at_later,
                        c.gear_at_earlier,
                        c.gear_at_later,
                    ]
                };
                out.coupling_interpolant = Some(VectorChebyshev::adaptive(
                    &direct,
                    lo,
                    hi,
                    INTERPOLANT_TOLERANCE,
                ));
            }
        }
        out.warnings = out.collect_warnings();
        out
    }

    /// Adds the tooth faults (docs/model.md §19): each faulty tooth's compliances are prepared once
    /// as functions of s. No faults leaves the pair exactly as it was.
    pub fn with_faults(mut self, faults: &Faults) -> Self {
        if faults.is_empty() {
            self.faults = None;
            return self;
        }
        let interpolated = self.settings.evaluation == Evaluation::Interpolated;
        let prepared = PreparedFaults::new(
            &self.pair,
            faults,
            &|side| self.prepared(side).domain,
            interpolated,
            &|side| {
                let pg = self.prepared(side);
                crate::faults::BeamModuli {
                    e_beam: pg.e_beam,
                    shear_scale: pg.shear_scale,
                }
            },
            &|side, s| self.tooth_compliance(side, s),
        );
        self.faults = Some(Box::new(prepared));
        self
    }

    /// Adds the lead modifications and misalignment (docs/model.md §22.5) as gaps of the slices;
    /// an unsliced pair is left as it is (validation requires slices for them).
    pub fn with_lead(mut self, lead: &crate::lead::LeadModifications) -> Self {
        if let Some(sl) = self.slicing.take() {
            let w = self.pair.face_width;
            self.slicing = Some(Box::new(sl.with_lead(*lead, w)));
            self.grid = None;
        }
        self
    }

    /// The face slicing, None for the unsliced spur model.
    pub fn slicing(&self) -> Option<&FaceSlicing> {
        self.slicing.as_deref()
    }

    /// The prepared faults, None for a healthy pair.
    pub fn faults(&self) -> Option<&PreparedFaults> {
        self.faults.as_deref()
    }

    fn collect_warnings(&self) -> Vec<Warning> {
        let mut w = Vec::new();
        for pg in [&self.pinion, &self.gear] {
            let g = self.pair.gear_on(pg.side);
            let name = match pg.side {
                Side::Pinion => "pinion",
                Side::Gear => "gear",
            };
            // Texts (and the suggestion of the other fillet fit): stiffness::fits::fit_range_warning.
            if !pg.fillet.in_fitted_range {
                w.push(crate::stiffness::foundation::fit_range_warning(
                    name,
                    g,
                    self.settings.fillet,
                    false,
                ));
            }
            if self.settings.coupling && !pg.coupling.in_fitted_range {
                w.push(crate::stiffness::foundation::fit_range_warning(
                    name,
                    g,
                    self.settings.fillet,
                    true,
                ));
            }
        }
        if self.settings.coupling && self.pair.contact_ratio >= 2.0 {
            w.push(Warning {
                code: "coupling_adjacent_only",
                message: format!(
                    "contact ratio {:.4} ≥ 2: coupling is applied between adjacent pairs only; non-adjacent coupling is taken as zero",
                    self.pair.contact_ratio
                ),
            });
        }
        w
    }

    /// The gear pair.
    pub fn pair(&self) -> &GearPair {
        &self.pair
    }

    /// The settings.
    pub fn settings(&self) -> &ModelSettings {
        &self.settings
    }

    /// The contact law.
    pub fn contact_law(&self) -> &PowerLaw {
        &self.contact
    }

    /// Warnings raised while preparing (fitted ranges, coupling adjacency).
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// Fillet coefficients of one gear.
    pub fn fillet_coefficients(&self, side: Side) -> &FilletCoefficients {
        &self.prepared(side).fillet
    }

    /// Coupling coefficients of one gear.
    pub fn coupling_coefficients(&self, side: Side) -> &CouplingCoefficients {
        &self.prepared(side).coupling
    }

    /// Degree of the beam interpolants of one gear (bending, shear, axial); None in reference mode.
    pub fn interpolant_degrees(&self, side: Side) -> Option<[usize; 3]> {
        match &self.prepared(side).beam {
            BeamEvaluator::Interpolated(c) => Some([c.degree(); 3]),
            BeamEvaluator::Reference => None,
        }
    }

    fn prepared(&self, side: Side) -> &PreparedGear {
        match side {
            Side::Pinion => &self.pinion,
            Side::Gear => &self.gear,
        }
    }

    /// Compliances of the tooth of `side` in contact at LOA position s.
    #[inline]
    pub fn tooth_compliance(&self, side: Side, s: f64) -> ToothCompliance {
        let pg = self.prepared(side);
        match &pg.beam {
            BeamEvaluator::Interpolated(c) => {
                let [bending, shear, axial, fillet] = c.eval(s.clamp(pg.domain.0, pg.domain.1));
                ToothCompliance {
                    beam: BeamCompliance {
                        bending,
                        shear,
                        axial,
                    },
                    fillet,
                }
            }
            BeamEvaluator::Reference => {
                let g = self.pair.gear_on(side);
                let alpha1 = self.pair.force_angle(side, s);
                let mut beam = tooth_beam_compliance(
                    g,
                    alpha1,
                    pg.e_beam,
                    self.pair.face_width,
                    &AdaptiveGaussKronrod::default(),
                );
                beam.shear *= pg.shear_scale;
                let fillet = fillet_compliance(
                    &pg.fillet,
                    alpha1,
                    g.fillet_lever(alpha1),
                    g.root_thickness,
                    pg.e_body,
                    self.pair.face_width,
                );
                ToothCompliance { beam, fillet }
            }
        }
    }

    /// Coupling between adjacent pairs in the sweep (the later pair one base pitch further):
    /// interpolated when prepared, direct otherwise.
    #[inline]
    fn sweep_adjacent_coupling(&self, s_earlier: f64) -> AdjacentCoupling {
        match &self.coupling_interpolant {
            Some(c) => {
                let (lo, hi) = c.domain();
                let [pe, pl, ge, gl] = c.eval(s_earlier.clamp(lo, hi));
                AdjacentCoupling {
                    pinion_at_earlier: pe,
                    pinion_at_later: pl,
                    gear_at_earlier: ge,
                    gear_at_later: gl,
                }
            }
            None => self.adjacent_coupling(s_earlier, s_earlier + self.pair.base_pitch),
        }
    }

    /// Coupling compliances between the teeth of adjacent pairs at s_earlier < s_later
    /// (docs/model.md §5); zero when coupling is off.
    pub fn adjacent_coupling(&self, s_earlier: f64, s_later: f64) -> AdjacentCoupling {
        if !self.settings.coupling {
            return AdjacentCoupling::default();
        }
        self.direct_adjacent_coupling(s_earlier, s_later)
    }

    /// Coupling between adjacent contacts given by the LOA-equivalent load positions
    /// (s_pinion, s_gear) of each (contacts outside the path load a tooth elsewhere than at s);
    /// zero when coupling is off.
    pub fn adjacent_coupling_at(&self, earlier: (f64, f64), later: (f64, f64)) -> AdjacentCoupling {
        if !self.settings.coupling {
            return AdjacentCoupling::default();
        }
        self.coupling_between(earlier, later)
    }

    /// The contact law of a contact at LOA position s over face width `width` (docs/model.md §6,
    /// §23.1). The Weber law takes the flank curvatures (the roll lengths ρ_p = s, ρ_g = N1N2 − s;
    /// ρ_g = −(N1N2 + s) for the concave flank of a ring, docs/model.md §24.4) and the distances h = r sin(α_r − α1)/cos α1 from the contact to the two tooth centre
    /// lines along the line of action (α_r = atan(ρ/R_b), r = R_b/cos α_r); outside the path it is
    /// taken at the nearer end of the path (the contact there is the tip corner).
    pub fn law_at(&self, s: f64, width: f64) -> Law {
        let p = &self.pair;
        match self.settings.contact {
            ContactModel::Weber => {
                let s = s.clamp(p.s_a, p.s_e);
                // A ring's flank is concave (ρ < 0) and its half angle is α1 − α_r.
                let at = |side: Side| {
                    let g = p.gear_on(side);
                    let roll = p.roll_length(side, s);
                    let alpha_r = (roll / g.base_radius).atan();
                    let alpha1 = p.force_angle(side, s);
                    let r = g.base_radius.hypot(roll);
                    let sign = if g.internal { -1.0 } else { 1.0 };
                    (
                        sign * roll,
                        r * (sign * (alpha_r - alpha1)).sin() / alpha1.cos(),
                    )
                };
                let ((rho_p, h_p), (rho_g, h_g)) = (at(Side::Pinion), at(Side::Gear));
                Law::Weber(WeberLaw::new(
                    (p.pinion.youngs_modulus, p.pinion.poisson_ratio),
                    (p.gear.youngs_modulus, p.gear.poisson_ratio),
                    width,
                    (rho_p, rho_g),
                    (h_p, h_g),
                ))
            }
            _ if width == p.face_width => Law::Power(self.contact),
            model => Law::Power(PowerLaw::new(
                model,
                p.pinion.youngs_modulus,
                p.pinion.poisson_ratio,
                p.gear.youngs_modulus,
                p.gear.poisson_ratio,
                width,
            )),
        }
    }

    fn direct_adjacent_coupling(&self, s_earlier: f64, s_later: f64) -> AdjacentCoupling {
        self.coupling_between((s_earlier, s_earlier), (s_later, s_later))
    }

    /// Coupling between the teeth of two adjacent contacts whose load points on the pinion and
    /// on the gear tooth are at the LOA-equivalent positions (s_pinion, s_gear) of each.
    fn coupling_between(&self, earlier: (f64, f64), later: (f64, f64)) -> AdjacentCoupling {
        let w = self.pair.face_width;
        let one = |side: Side| {
            let pg = self.prepared(side);
            let g = self.pair.gear_on(side);
            let pick = |(sp, sg): (f64, f64)| match side {
                Side::Pinion => sp,
                Side::Gear => sg,
            };
            let load = |s: f64| {
                let a = self.pair.force_angle(side, s);
                ToothLoad {
                    alpha: a,
                    u: g.fillet_lever(a),
                }
            };
            adjacent_pair_coupling(
                &pg.coupling,
                load(pick(earlier)),
                load(pick(later)),
                pg.xie_tooth1_is_later,
                g.root_thickness,
                pg.e_body,
                w,
            )
        };
        let (pe, pl) = one(Side::Pinion);
        let (ge, gl) = one(Side::Gear);
        AdjacentCoupling {
            pinion_at_earlier: pe,
            pinion_at_later: pl,
            gear_at_earlier: ge,
            gear_at_later: gl,
        }
    }

    /// The solver's limits.
    pub fn solver_options(&self) -> &SolverOptions {
        &self.solver
    }

    /// The LOA positions s_k = s_A + R_bp θ_loc + (k − 1) p_b ≤ s_E of the pairs in the
    /// theoretical zone at local mesh angle θ_loc ∈ [0, 2π/z_p) (docs/model.md §1), the pair that
    /// entered last first. As many as the contact ratio allows.
    pub fn pairs_in_zone(&self, theta_loc: f64) -> ContactVec<f64> {
        let p = &self.pair;
        let tol = 1e-9 * p.base_pitch;
        let mut s = ContactVec::new();
        // The contact ratio is validated finite; the bound only guards a corrupted pair.
        for n in 0..MAX_CONTACTS_IN_ZONE {
            let sk = p.s_a + p.pinion.base_radius * theta_loc + n as f64 * p.base_pitch;
            if sk > p.s_e + tol {
                break;
            }
            s.push(sk.min(p.s_e));
        }
        s
    }

    /// The tip-corner candidate of the tooth pair in `slot` whose flanks would meet the line of
    /// action at s_v outside the path (docs/model.md §23.2): the gear's tip corner on the pinion
    /// flank before A, the pinion's on the gear flank after E, with its zone, load points, gap
    /// and λ (compliances and deviations left to the caller). None where no corner is a
    /// candidate (beyond its reach, or s_v on the path).
    pub(crate) fn corner_contact(&self, s_v: f64, slot: i64) -> Option<PairResult> {
        let (zone, c) = if s_v < self.pair.s_a {
            (
                ContactZone::BeforeEntry,
                approaching_corner(&self.pair, s_v)?,
            )
        } else {
            (ContactZone::AfterExit, leaving_corner(&self.pair, s_v)?)
        };
        Some(PairResult {
            mesh_index: slot,
            s: s_v,
            zone,
            s_pinion: c.s_pinion,
            s_gear: c.s_gear,
            corner_gap: c.gap,
            lever_ratio: c.lever_ratio,
            ..PairResult::default()
        })
    }

    /// [`Self::mesh_geometry`] with the coupling of coupled slices as the dense C, assembled entry
    /// by entry from the inverses of the slice chains (docs/model.md §22.4) and without the
    /// chain structure: the reference the O(m) chain path is compared with. Unsliced or with
    /// independent slices, the same as [`Self::mesh_geometry`].
    pub fn mesh_geometry_dense(&self, theta_loc: f64) -> MeshGeometry {
        match &self.slicing {
            Some(sl) => self.sliced_mesh_geometry(sl, theta_loc, true),
            None => self.mesh_geometry(theta_loc),
        }
    }

    /// Everything at local angle θ_loc that depends on the geometry only: the pairs in the
    /// zone, their positions, tooth compliances and the coupling between adjacent pairs (for
    /// coupled face slices as its chain structure, [`MeshGeometry::structure`], `coupling`
    /// empty).
    pub fn mesh_geometry(&self, theta_loc: f64) -> MeshGeometry {
        if let Some(sl) = &self.slicing {
            return self.sliced_mesh_geometry(sl, theta_loc, false);
        }
        let s = self.pairs_in_zone(theta_loc);
        let w = self.pair.face_width;
        let pb = self.pair.base_pitch;
        let mut g = MeshGeometry {
            theta_loc,
            pairs: ContactVec::with_capacity(s.len() + 2),
            compliance: ContactVec::with_capacity(s.len() + 2),
            laws: ContactVec::with_capacity(s.len() + 2),
            coupling: SmallVec::new(),
            structure: None,
        };
        let extended = self.settings.extended_contact;
        // The slot of a contact (0 = the pair that entered last) is kept in `mesh_index` until
        // `contacts_into` turns it into the mesh index: the approaching pair is slot −1, the
        // leaving one slot N (N pairs on the path).
        let corner = |g: &mut MeshGeometry, s_v: f64, slot: i64| {
            let Some(mut pr) = self.corner_contact(s_v, slot) else {
                return;
            };
            pr.pinion = self.tooth_compliance(Side::Pinion, pr.s_pinion);
            pr.gear = self.tooth_compliance(Side::Gear, pr.s_gear);
            let l2 = pr.lever_ratio * pr.lever_ratio;
            g.compliance
                .push(l2 * (pr.pinion.total() + pr.gear.total()));
            g.laws.push(self.law_at(s_v, w).scaled(pr.lever_ratio));
            g.pairs.push(pr);
        };
        if extended {
            corner(&mut g, s[0] - pb, -1);
        }
        for (k, &sk) in s.iter().enumerate() {
            let pr = PairResult {
                mesh_index: k as i64,
                s: sk,
                s_pinion: sk,
                s_gear: sk,
                lever_ratio: 1.0,
                pinion: self.tooth_compliance(Side::Pinion, sk),
                gear: self.tooth_compliance(Side::Gear, sk),
                ..PairResult::default()
            };
            g.compliance.push(pr.pinion.total() + pr.gear.total());
            g.laws.push(self.law_at(sk, w));
            g.pairs.push(pr);
        }
        if extended {
            corner(&mut g, s[s.len() - 1] + pb, s.len() as i64);
        }
        let n = g.pairs.len();
        g.coupling = smallvec::smallvec![0.0; n * n];
        for k in 0..n.saturating_sub(1) {
            let (a, b) = (&g.pairs[k], &g.pairs[k + 1]);
            let c = if a.zone == ContactZone::OnPath && b.zone == ContactZone::OnPath {
                self.sweep_adjacent_coupling(a.s)
            } else {
                self.adjacent_coupling_at((a.s_pinion, a.s_gear), (b.s_pinion, b.s_gear))
            };
            let lever = a.lever_ratio * b.lever_ratio;
            g.coupling[k * n + k + 1] = lever * (c.pinion_at_earlier + c.gear_at_earlier);
            g.coupling[(k + 1) * n + k] = lever * (c.pinion_at_later + c.gear_at_later);
            g.pairs[k].coupling_next = Some((c.pinion_at_earlier, c.gear_at_earlier));
            g.pairs[k + 1].coupling_prev = Some((c.pinion_at_later, c.gear_at_later));
        }
        g
    }

    /// Caches [`Self::mesh_geometry`] at the `positions_per_cycle` grid positions of a sweep, so
    /// that re-solving for a new torque or new deviations (the warm path) and every later mesh
    /// cycle of a long span skip the compliance evaluation. Grids finer than
    /// [`MAX_CACHED_POSITIONS`] are not cached (memory).
    pub fn cache_grid(&mut self, positions_per_cycle: usize) {
        if positions_per_cycle == 0 || positions_per_cycle > MAX_CACHED_POSITIONS {
            self.grid = None;
            return;
        }
        if let Some(sl) = &self.slicing {
            // Sliced meshes: m contacts cost m² coupling entries per position; keep the cache
            // under MAX_SLICED_CACHE_ENTRIES (the results are identical without it).
            let p = &self.pair;
            // Tooth pairs with a slice on the path, and the two beyond it with tip corners.
            let beyond = if self.settings.extended_contact {
                2.0
            } else {
                0.0
            };
            let pairs =
                ((p.s_e - p.s_a + p.contact_line_span()) / p.base_pitch).ceil() + 1.0 + beyond;
            let m = pairs * sl.count() as f64;
            if positions_per_cycle as f64 * m * m > MAX_SLICED_CACHE_ENTRIES {
                self.grid = None;
                return;
            }
        }
        let cycle = self.pair.mesh_cycle_angle();
        let n = positions_per_cycle as f64;
        let grid = (0..positions_per_cycle)
            .map(|i| self.mesh_geometry(i as f64 / n * cycle))
            .collect();
        self.grid = Some((positions_per_cycle, grid));
    }

    /// True when a grid of `positions_per_cycle` is cached.
    pub fn has_grid(&self, positions_per_cycle: usize) -> bool {
        matches!(&self.grid, Some((ppc, _)) if *ppc == positions_per_cycle)
    }

    /// Solves grid position `local` of a grid of `positions_per_cycle` at `position`, from the
    /// cached geometry when [`Self::cache_grid`] prepared that grid; identical results either way.
    pub fn evaluate_on_grid(
        &self,
        local: usize,
        positions_per_cycle: usize,
        position: MeshPosition,
        deviations: &PreparedDeviations,
        force: f64,
    ) -> Result<PositionResult, SolveError> {
        let mut out = PositionResult::default();
        self.evaluate_on_grid_into(
            local,
            positions_per_cycle,
            position,
            deviations,
            force,
            &mut out,
        )?;
        Ok(out)
    }

    /// [`Self::evaluate_on_grid`] into a reused result.
    pub fn evaluate_on_grid_into(
        &self,
        local: usize,
        positions_per_cycle: usize,
        position: MeshPosition,
        deviations: &PreparedDeviations,
        force: f64,
        out: &mut PositionResult,
    ) -> Result<(), SolveError> {
        match &self.grid {
            Some((ppc, grid)) if *ppc == positions_per_cycle => {
                self.solve_geometry_into(&grid[local], position, deviations, force, out)
            }
            _ => {
                let g = self.mesh_geometry(position.theta_loc);
                self.solve_geometry_into(&g, position, deviations, force, out)
            }
        }
    }

    /// Solves the mesh at local angle θ_loc of the first mesh cycle (the pair that entered last is
    /// mesh index 0) for transmitted force F and the deviations.
    pub fn evaluate(
        &self,
        theta_loc: f64,
        deviations: &PreparedDeviations,
        force: f64,
    ) -> Result<PositionResult, SolveError> {
        self.evaluate_at(MeshPosition::in_first_cycle(theta_loc), deviations, force)
    }

    /// Solves the mesh at any position of a sweep.
    pub fn evaluate_at(
        &self,
        position: MeshPosition,
        deviations: &PreparedDeviations,
        force: f64,
    ) -> Result<PositionResult, SolveError> {
        self.solve_geometry(
            &self.mesh_geometry(position.theta_loc),
            position,
            deviations,
            force,
        )
    }

    /// The contacts at `position`: the geometry's pairs with their identity (mesh index, pinion
    /// and gear tooth, docs/conventions.md) and their deviations.
    pub fn contacts(
        &self,
        geometry: &MeshGeometry,
        position: MeshPosition,
        deviations: &PreparedDeviations,
    ) -> ContactVec<PairResult> {
        let mut pairs = ContactVec::new();
        self.contacts_into(geometry, position, deviations, &mut pairs);
        pairs
    }

    /// The mesh index n and the pinion and gear teeth (docs/conventions.md) of the contact in
    /// tooth-pair slot k (0 = the newest pair, −1 the approaching one) at a position whose newest
    /// pair has mesh index `newest`: slot k is k teeth back on both gears.
    #[inline]
    pub(crate) fn slot_teeth(&self, newest: i64, slot: i64) -> (i64, u32, u32) {
        let index = newest - slot;
        (
            index,
            index.rem_euclid(i64::from(self.pair.pinion.teeth)) as u32 + 1,
            index.rem_euclid(i64::from(self.pair.gear.teeth)) as u32 + 1,
        )
    }

    /// [`Self::contacts`] into a reused buffer.
    pub fn contacts_into(
        &self,
        geometry: &MeshGeometry,
        position: MeshPosition,
        deviations: &PreparedDeviations,
        pairs: &mut ContactVec<PairResult>,
    ) {
        pairs.clear();
        pairs.extend_from_slice(&geometry.pairs);
        let tooth_aware = deviations.is_tooth_aware();
        // The geometry holds each contact's tooth-pair slot k (0 = the newest pair, −1 the
        // approaching pair outside the path).
        let (s_a, s_e) = (self.pair.s_a, self.pair.s_e);
        for pr in pairs.iter_mut() {
            (pr.mesh_index, pr.pinion_tooth, pr.gear_tooth) =
                self.slot_teeth(position.newest_mesh_index, pr.mesh_index);
            (pr.deviation_pinion, pr.deviation_gear, pr.profile_error) = if pr.zone
                != ContactZone::OnPath
            {
                // Each flank where it is touched; the pair's profile error held at the end
                // of its passage.
                let e = deviations.contact_at(
                    (pr.s_pinion, pr.s_gear),
                    pr.s.clamp(s_a, s_e),
                    pr.pinion_tooth,
                    pr.gear_tooth,
                    position.theta,
                );
                (e.pinion, e.gear, e.profile_error)
            } else if tooth_aware {
                let e = deviations.contact(pr.s, pr.pinion_tooth, pr.gear_tooth, position.theta);
                (e.pinion, e.gear, e.profile_error)
            } else {
                // All teeth alike: the common flanks (bit-identical to `contact` without
                // per-tooth terms).
                deviations.split(pr.s)
            };
        }
    }

    /// The equilibrium of Eqs. (10)–(16) on a prepared geometry at `position`.
    pub fn solve_geometry(
        &self,
        geometry: &MeshGeometry,
        position: MeshPosition,
        deviations: &PreparedDeviations,
        force: f64,
    ) -> Result<PositionResult, SolveError> {
        let mut out = PositionResult::default();
        self.solve_geometry_into(geometry, position, deviations, force, &mut out)?;
        Ok(out)
    }

    /// [`Self::solve_geometry`] into a reused result (the sweep's hot path: no copy of the
    /// contacts beyond the one from the geometry). The one position pipeline of docs/model.md
    /// §22.0: the contacts built once, the fault transforms, one solve, one write-back.
    pub fn solve_geometry_into(
        &self,
        geometry: &MeshGeometry,
        position: MeshPosition,
        deviations: &PreparedDeviations,
        force: f64,
        out: &mut PositionResult,
    ) -> Result<(), SolveError> {
        let cracked;
        let geometry = match self.cracked_slices(geometry, position) {
            Some(g) => {
                cracked = g;
                &cracked
            }
            None => geometry,
        };
        self.contacts_into(geometry, position, deviations, &mut out.pairs);
        let set = self.fault_transform(geometry, &mut out.pairs);
        self.solve_contacts(&set, geometry.theta_loc, force, out)
    }
}

/// Finest grid (positions per cycle) that [`PreparedPair::cache_grid`] keeps (~1.3 kB each).
pub const MAX_CACHED_POSITIONS: usize = 8192;

/// Largest number of coupling entries (positions × contacts²) a sliced grid cache holds (8·10⁶
/// doubles, 64 MB).
pub const MAX_SLICED_CACHE_ENTRIES: f64 = 8e6;

/// Most tooth pairs listed in the theoretical zone (a contact ratio below 64: validation
/// refuses far less).
pub const MAX_CONTACTS_IN_ZONE: usize = 64;

/// Where a position lies in a whole sweep: the pinion angle θ from the start (rad, not wrapped),
/// the local angle θ_loc in its mesh cycle, and the mesh index of the pair that entered contact
/// last (at or after A): the q-th mesh cycle of the sweep has newest mesh index q.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshPosition {
    /// Pinion angle from the start of the sweep (rad).
    pub theta: f64,
    /// Angle in the mesh cycle, θ − q·2π/z_p (rad).
    pub theta_loc: f64,
    /// Mesh index q of the newest pair (pair k, 0-based, has index q − k).
    pub newest_mesh_index: i64,
}

impl MeshPosition {
    /// A position of the first mesh cycle (θ = θ_loc, q = 0).
    pub fn in_first_cycle(theta_loc: f64) -> Self {
        Self {
            theta: theta_loc,
            theta_loc,
            newest_mesh_index: 0,
        }
    }
}

/// The geometry-only part of one mesh position (see [`PreparedPair::mesh_geometry`]).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshGeometry {
    /// Local angle θ_loc (rad).
    pub theta_loc: f64,
    /// Per pair: s, tooth compliances and coupling (identity, forces and deviations not yet set).
    pub pairs: ContactVec<PairResult>,
    /// Linear compliance c_i of each pair (m/N).
    pub compliance: ContactVec<f64>,
    /// The contact law of each pair.
    pub laws: ContactVec<Law>,
    /// Coupling C_ij (m/N), row-major n × n; empty when `structure` holds it.
    pub coupling: SmallVec<[f64; 36]>,
    /// The coupling in its chain structure, for a sliced face with coupled slices
    /// (docs/model.md §22.4, [`ChainCoupling`]; C itself by [`ChainCoupling::dense`]); None
    /// otherwise.
    pub structure: Option<ChainCoupling>,
}

impl MeshGeometry {
    /// Number of pairs in the zone.
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// True when no pair is in the zone.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }
}

/// One contact at one position: which teeth, where, its compliances, deviations and force.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct PairResult {
    /// Mesh index n of the tooth pair: the n-th pair to enter contact at A from the start of the
    /// sweep (n = 0 enters at θ = 0; pairs already in contact then have n < 0).
    pub mesh_index: i64,
    /// Pinion tooth number (n mod z_p) + 1.
    pub pinion_tooth: u32,
    /// Gear tooth number (n mod z_g) + 1.
    pub gear_tooth: u32,
    /// Face slice (0 for a spur pair).
    pub slice: u16,
    /// Face-width coordinate of the contact from the face centre (m; 0 for a spur pair).
    pub face_position: f64,
    /// LOA position s_k (m): where the pair's flanks would meet the line of action (outside
    /// [s_A, s_E] for a contact outside the path).
    pub s: f64,
    /// On the path of contact, or a tip corner outside it (docs/model.md §23.2).
    pub zone: ContactZone,
    /// LOA-equivalent position of the pinion tooth's load point outside the path (its roll
    /// length, or s_E for its tip corner); s on the path (see [`PairResult::s_on`]) (m).
    pub s_pinion: f64,
    /// LOA-equivalent position of the gear tooth's load point outside the path (N1N2 − its roll
    /// length, or s_A for its tip corner) (m).
    pub s_gear: f64,
    /// Unloaded gap of a tip-corner contact from the exact geometry (m); 0 on the path.
    pub corner_gap: f64,
    /// λ = R_bp/d of a tip-corner contact (the force on the teeth is λ × `force`); 1 or 0
    /// (unset) on the path.
    pub lever_ratio: f64,
    /// Contact force F_k (N): its share of F = T0/R_bp.
    pub force: f64,
    /// Load share Lsr_k = F_k/F.
    pub load_share: f64,
    /// Whether the pair carries load.
    pub loaded: bool,
    /// Pinion tooth deviation (flank relief + table, pitch, runout) (m).
    pub deviation_pinion: f64,
    /// Gear tooth deviation (flank relief + table, pitch, runout) (m).
    pub deviation_gear: f64,
    /// Profile error of Eq. (23) (m).
    pub profile_error: f64,
    /// Pinion tooth compliances.
    pub pinion: ToothCompliance,
    /// Gear tooth compliances.
    pub gear: ToothCompliance,
    /// Coupling with the previous pair k−1 (pinion, gear): displacement here per unit force
    /// there (m/N).
    pub coupling_prev: Option<(f64, f64)>,
    /// Coupling with the next pair k+1 (pinion, gear) (m/N).
    pub coupling_next: Option<(f64, f64)>,
    /// Contact deflection C_h F^κ (m).
    pub contact_deflection: f64,
    /// Secant contact compliance C_h F^(κ−1) (m/N); None when unloaded under the nonlinear law.
    pub contact_compliance: Option<f64>,
    /// Gap of the lead modifications and the misalignment at this slice (m; 0 unsliced,
    /// docs/model.md §22.5).
    pub lead_gap: f64,
    /// Gap to δ_LSTE (m; 0 when loaded), set by the sliced solve (whose coupling is not between
    /// neighbouring list entries); None for the unsliced model.
    pub gap: Option<f64>,
}

impl PairResult {
    /// Total deviation e_p + e_g + profile error, plus the corner gap outside the path and the
    /// lead gap of a slice (m).
    pub fn deviation(&self) -> f64 {
        let d = self.deviation_pinion + self.deviation_gear + self.profile_error + self.corner_gap;
        if self.lead_gap == 0.0 {
            d
        } else {
            d + self.lead_gap
        }
    }

    /// LOA-equivalent position of the load point on the tooth of `side` (s on the path).
    #[inline]
    pub fn s_on(&self, side: Side) -> f64 {
        match (self.zone, side) {
            (ContactZone::OnPath, _) => self.s,
            (_, Side::Pinion) => self.s_pinion,
            (_, Side::Gear) => self.s_gear,
        }
    }

    /// λ of the contact (1 on the path).
    #[inline]
    pub fn lever(&self) -> f64 {
        if self.zone == ContactZone::OnPath {
            1.0
        } else {
            self.lever_ratio
        }
    }
}

/// Where a contact is (docs/model.md §23.2).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactZone {
    /// On the theoretical path of contact [s_A, s_E].
    #[default]
    OnPath,
    /// The approaching pair before A: the gear's tip corner on the pinion flank.
    BeforeEntry,
    /// The leaving pair after E: the pinion's tip corner on the gear flank.
    AfterExit,
}

/// One tooth pair of a position: its contacts (slices) summed (docs/model.md §22).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct ToothPairLoad {
    /// Mesh index of the pair.
    pub mesh_index: i64,
    /// Pinion tooth number.
    pub pinion_tooth: u32,
    /// Gear tooth number.
    pub gear_tooth: u32,
    /// Centre of load on the line of action, Σ F_j s_j / Σ F_j (the mean s of its contacts when
    /// unloaded) (m).
    pub s: f64,
    /// Force of the pair Σ F_j (N).
    pub force: f64,
    /// Load share of the pair.
    pub load_share: f64,
    /// Contacts (slices) of the pair in the zone.
    pub contacts: usize,
}

/// The mesh at one position.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PositionResult {
    /// Local angle in the mesh cycle θ_loc (rad).
    pub theta_loc: f64,
    /// Contacts in the theoretical zone.
    pub n_pairs: usize,
    /// Per contact, the pair that entered last first.
    pub pairs: ContactVec<PairResult>,
    /// δ_NSTE = min_i e_i (m), Eq. (10).
    pub nste: f64,
    /// δ_LSTE (m).
    pub lste: f64,
    /// K_mesh = F/(δ_LSTE − δ_NSTE) (N/m), Eq. (14).
    pub k_mesh: f64,
    /// Contacts carrying load.
    pub loaded_pairs: usize,
    /// Newton iterations spent.
    pub newton_iterations: u32,
    /// Final scaled residual.
    pub residual: f64,
    /// How the solver reached the answer.
    pub stop: StopReason,
    /// ISO 6336-1 face load factor K_Hβ = max w / mean w of the load per unit face width w(y)
    /// summed over the contact lines, over face strips of b/20 (docs/model.md §22.6); 1 for an
    /// unsliced pair (its load is uniform across the face).
    pub k_h_beta: f64,
    /// The largest load per unit face width w(y) over the face strips (N/m).
    pub line_load_max: f64,
}

impl PositionResult {
    /// The contacts.
    pub fn pairs(&self) -> &[PairResult] {
        &self.pairs
    }

    /// The position's totals from a solution over all its contacts (deviations `deviation`):
    /// NSTE = min e (Eq. 10), LSTE, K_mesh = F/(LSTE − NSTE) (Eq. 14), the solver's account, and
    /// `loaded_pairs` as the caller counts them (contacts, or tooth pairs of a sliced mesh).
    pub(crate) fn set_totals(
        &mut self,
        theta_loc: f64,
        deviation: &[f64],
        sol: &Solution,
        force: f64,
        loaded_pairs: usize,
    ) {
        let nste = deviation.iter().fold(f64::INFINITY, |m, &e| m.min(e));
        self.theta_loc = theta_loc;
        self.n_pairs = deviation.len();
        self.nste = nste;
        self.lste = sol.lste;
        self.k_mesh = force / (sol.lste - nste);
        self.loaded_pairs = loaded_pairs;
        self.newton_iterations = sol.newton_iterations;
        self.residual = sol.residual;
        self.stop = sol.stop;
    }

    /// The tooth pairs, the one that entered last first: each pair's contacts summed (for an
    /// unsliced pair each contact is a tooth pair and its values are returned unchanged).
    pub fn tooth_pairs(&self) -> ContactVec<ToothPairLoad> {
        let mut out: ContactVec<ToothPairLoad> = ContactVec::new();
        let mut moments: ContactVec<(f64, f64)> = ContactVec::new();
        for pr in &self.pairs {
            if out.last().map(|t| t.mesh_index) != Some(pr.mesh_index) {
                out.push(ToothPairLoad {
                    mesh_index: pr.mesh_index,
                    pinion_tooth: pr.pinion_tooth,
                    gear_tooth: pr.gear_tooth,
                    ..ToothPairLoad::default()
                });
                moments.push((0.0, 0.0));
            }
            let (t, m) = (out.last_mut(), moments.last_mut());
            if let (Some(t), Some(m)) = (t, m) {
                t.force += pr.force;
                t.load_share += pr.load_share;
                t.contacts += 1;
                m.0 += pr.force * pr.s;
                m.1 += pr.s;
            }
        }
        for (t, m) in out.iter_mut().zip(&moments) {
            t.s = if t.contacts == 1 {
                m.1
            } else if t.force > 0.0 {
                m.0 / t.force
            } else {
                m.1 / t.contacts as f64
            };
        }
        out
    }

    /// The face load factor of the position (docs/model.md §22.6): the largest line load over the
    /// mean line load F / (total length of the contact lines in the zone). Every contact has the
    /// same length (the face width unsliced, w / cos β_b sliced), so this is N max F_i / Σ F_i for
    /// N contacts in the zone.
    pub fn face_load_factor(&self) -> f64 {
        let total: f64 = self.pairs.iter().map(|p| p.force).sum();
        let max = self.pairs.iter().fold(0.0_f64, |m, p| m.max(p.force));
        if total > 0.0 {
            // Contacts outside the path count only while they carry load (docs/model.md §23.2).
            let n = self
                .pairs
                .iter()
                .filter(|p| p.zone == ContactZone::OnPath || p.loaded)
                .count();
            n as f64 * max / total
        } else {
            1.0
        }
    }
}
