//! Faults on individual teeth (docs/model.md §19): a root crack changes the beam compliances of one
//! tooth. The healthy geometry of the sweep is shared by every tooth; a fault is a per-tooth
//! modification applied to the contacts of that tooth only, from compliances prepared once as
//! functions of s (Chebyshev interpolants, like the healthy ones), never per position.

use crate::contact::ToothCompliance;
use crate::geometry::{GearPair, Side};
use crate::numerics::chebyshev::VectorChebyshev;
use crate::numerics::quadrature::{AdaptiveGaussKronrod, GradedGaussLegendre, Integrator};
use crate::stiffness::beam::BeamCompliance;
use crate::stiffness::crack::{crack_tip_offset, cracked_beam_compliance, face_averaged};
use crate::stiffness::generated::tooth_beam_compliance;

/// A root crack on one tooth (validated, SI).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RootCrack {
    /// Tooth number (1 … z, docs/conventions.md).
    pub tooth: u32,
    /// Crack depth q along its path (m).
    pub depth: f64,
    /// Angle ν of the crack path to the tooth centre line (rad).
    pub angle: f64,
    /// Cracked part of the face, measured from one end (m); the face width for a crack through
    /// the whole face.
    pub width: f64,
}

/// A spall (pitting) on the loaded flank of one tooth (validated, SI): a region of roll length
/// × face width that carries no contact (Chaari et al. 2008, docs/model.md §19).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Spall {
    /// Tooth number (1 … z).
    pub tooth: u32,
    /// Roll length of this gear where the spall starts (m, from its base tangent point, as a
    /// tabulated deviation's `roll_mm`).
    pub start_roll: f64,
    /// Extent along the roll length (m).
    pub length: f64,
    /// Extent across the face (m), ≤ the face width.
    pub width: f64,
    /// Depth (m): only for a spall across the whole face, where the mating flank reaches the
    /// spall's floor with this gap; None leaves the narrower spall's remaining width in contact.
    pub depth: Option<f64>,
}

impl Spall {
    /// True when roll length `roll` (m) of this gear lies on the spall.
    #[inline]
    pub fn covers(&self, roll: f64) -> bool {
        roll >= self.start_roll && roll <= self.start_roll + self.length
    }
}

/// A broken tooth (validated, SI): the outer `fraction` of the tooth height (tip circle to root
/// circle) is missing; contact on it exists only below the remaining tip radius.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BrokenTooth {
    /// Tooth number (1 … z).
    pub tooth: u32,
    /// Missing fraction of the tooth height, (0, 1].
    pub fraction: f64,
    /// Remaining tip radius R_a − fraction (R_a − R_f) (m); for a ring, whose tip is inside, it
    /// lies outside R_a.
    pub tip_radius: f64,
    /// The tooth is a ring's: the remaining flank lies outside `tip_radius`, not inside.
    #[serde(skip)]
    pub internal: bool,
}

impl BrokenTooth {
    /// True where the remaining tooth reaches a contact at `radius` of its gear.
    pub fn reaches(&self, radius: f64) -> bool {
        if self.internal {
            radius >= self.tip_radius
        } else {
            radius <= self.tip_radius
        }
    }
}

/// The faults of one gear (validated: built only by the input checks; empty by default).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct GearFaults {
    pub(crate) cracks: Vec<RootCrack>,
    pub(crate) spalls: Vec<Spall>,
    pub(crate) broken: Vec<BrokenTooth>,
}

impl GearFaults {
    /// Root cracks, at most one per tooth.
    pub fn cracks(&self) -> &[RootCrack] {
        &self.cracks
    }

    /// Spalls (several per tooth allowed).
    pub fn spalls(&self) -> &[Spall] {
        &self.spalls
    }

    /// Broken teeth, at most one entry per tooth.
    pub fn broken(&self) -> &[BrokenTooth] {
        &self.broken
    }

    /// True when the gear has no fault that changes anything (cracks of depth 0 change nothing
    /// and are dropped by validation).
    pub fn is_empty(&self) -> bool {
        self.cracks.is_empty() && self.spalls.is_empty() && self.broken.is_empty()
    }
}

/// The faults of both gears (validated: built only by the input checks; empty by default).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Faults {
    pub(crate) pinion: GearFaults,
    pub(crate) gear: GearFaults,
}

impl Faults {
    /// True when neither gear has a fault.
    pub fn is_empty(&self) -> bool {
        self.pinion.is_empty() && self.gear.is_empty()
    }

    /// The faults of one gear.
    pub fn on(&self, side: Side) -> &GearFaults {
        match side {
            Side::Pinion => &self.pinion,
            Side::Gear => &self.gear,
        }
    }

    /// The teeth of `side` that carry a fault (sorted, without repeats).
    pub fn faulty_teeth(&self, side: Side) -> Vec<u32> {
        let f = self.on(side);
        let mut t: Vec<u32> = f
            .cracks
            .iter()
            .map(|c| c.tooth)
            .chain(f.spalls.iter().map(|s| s.tooth))
            .chain(f.broken.iter().map(|b| b.tooth))
            .collect();
        t.sort_unstable();
        t.dedup();
        t
    }
}

/// Beam (bending, shear, axial) and fillet compliance of a faulty tooth along s, in two
/// Chebyshev pieces split where the load point crosses the crack's limit line (the compliance
/// has a kink there: the lower limit of the cracked integral changes form).
#[derive(Debug, Clone, PartialEq)]
enum FaultyEvaluator {
    Interpolated(Vec<VectorChebyshev<4>>),
    Reference,
}

/// One faulty tooth, prepared.
#[derive(Debug, Clone, PartialEq)]
struct FaultyTooth {
    side: Side,
    tooth: u32,
    crack: RootCrack,
    hq: f64,
    moduli: BeamModuli,
    eval: FaultyEvaluator,
}

/// The faulty teeth of a pair, prepared once (see [`crate::PreparedPair::with_faults`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedFaults {
    faults: Faults,
    teeth: Vec<FaultyTooth>,
}

/// Tolerance of the faulty-tooth interpolants (as the healthy ones, docs/model.md §16).
const TOLERANCE: f64 = 1e-13;

/// The beam moduli of one tooth: the modulus of the beam terms and the factor on the shear term
/// (1/(1 − ν²) for `tooth_modulus = "plane_strain_full"`, whose shear uses G; see
/// [`crate::model::ToothModulus`]), as the healthy tooth of the prepared pair has them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BeamModuli {
    /// Modulus of the beam terms (Pa).
    pub e_beam: f64,
    /// Factor on the shear compliance.
    pub shear_scale: f64,
}

/// The direct beam compliance of a cracked tooth: the cracked section over the cracked part of
/// the face, face-averaged with the intact tooth (module [`crate::stiffness::crack`]).
fn cracked_direct<I: Integrator>(
    pair: &GearPair,
    side: Side,
    crack: &RootCrack,
    hq: f64,
    moduli: BeamModuli,
    s: f64,
    rule: &I,
) -> BeamCompliance {
    let g = pair.gear_on(side);
    let w = pair.face_width;
    let a1 = pair.force_angle(side, s);
    let e_beam = moduli.e_beam;
    let cracked = cracked_beam_compliance(g, a1, e_beam, w, hq, rule);
    let fraction = crack.width / w;
    let mut out = if fraction >= 1.0 {
        cracked
    } else {
        face_averaged(
            cracked,
            tooth_beam_compliance(g, a1, e_beam, w, rule),
            fraction,
        )
    };
    out.shear *= moduli.shear_scale;
    out
}

impl PreparedFaults {
    /// Prepares every faulty tooth of `faults` on `pair`: `healthy(side, s)` gives the healthy
    /// tooth's compliances (the fillet term is taken from it unchanged: Chen & Shao 2011, 2013
    /// keep the fillet-foundation of the intact tooth), `moduli(side)` the beam moduli,
    /// `domain(side)` the interpolation domain of that gear on the LOA (wider than the path with
    /// contact outside it) and `interpolated` the evaluation mode.
    pub(crate) fn new(
        pair: &GearPair,
        faults: &Faults,
        domain: &dyn Fn(Side) -> (f64, f64),
        interpolated: bool,
        moduli: &dyn Fn(Side) -> BeamModuli,
        healthy: &dyn Fn(Side, f64) -> ToothCompliance,
    ) -> Self {
        let mut teeth = Vec::new();
        for side in [Side::Pinion, Side::Gear] {
            let g = pair.gear_on(side);
            for crack in &faults.on(side).cracks {
                let hq = crack_tip_offset(g, crack.depth, crack.angle);
                let eb = moduli(side);
                let eval = if interpolated {
                    let direct = |s: f64| {
                        let b = cracked_direct(pair, side, crack, hq, eb, s, &GradedGaussLegendre);
                        [b.bending, b.shear, b.axial, healthy(side, s).fillet]
                    };
                    let pieces = split_points(pair, side, hq, domain(side))
                        .windows(2)
                        .map(|w| VectorChebyshev::adaptive(&direct, w[0], w[1], TOLERANCE))
                        .collect();
                    FaultyEvaluator::Interpolated(pieces)
                } else {
                    FaultyEvaluator::Reference
                };
                teeth.push(FaultyTooth {
                    side,
                    tooth: crack.tooth,
                    crack: *crack,
                    hq,
                    moduli: eb,
                    eval,
                });
            }
        }
        Self {
            faults: faults.clone(),
            teeth,
        }
    }

    /// The faults.
    pub fn faults(&self) -> &Faults {
        &self.faults
    }

    /// The prepared crack of tooth `tooth` of `side`, if it has one.
    #[inline]
    fn cracked_tooth(&self, side: Side, tooth: u32) -> Option<&FaultyTooth> {
        self.teeth
            .iter()
            .find(|t| t.side == side && t.tooth == tooth)
    }

    /// True when tooth `tooth` of `side` carries a crack.
    #[inline]
    pub fn is_cracked(&self, side: Side, tooth: u32) -> bool {
        self.cracked_tooth(side, tooth).is_some()
    }

    /// The compliances of one face slice of tooth `tooth` of `side` at s, the slice centred at
    /// face position `y` (from the face centre), when the tooth is cracked there (docs/model.md
    /// §22, §19): the crack runs across the face from the end y = −W/2 over its width, so a slice
    /// centred inside it has the full cracked section (the whole-face crack's compliances) and a
    /// slice outside it is intact (None, as for a healthy tooth). The fillet term stays the
    /// healthy tooth's.
    pub(crate) fn slice_compliance(
        &self,
        pair: &GearPair,
        side: Side,
        tooth: u32,
        s: f64,
        y: f64,
        healthy: ToothCompliance,
    ) -> Option<ToothCompliance> {
        let t = self.cracked_tooth(side, tooth)?;
        let w = pair.face_width;
        if y + 0.5 * w > t.crack.width {
            return None;
        }
        if t.crack.width >= w {
            return self.compliance(pair, side, tooth, s, healthy);
        }
        let whole = RootCrack {
            width: w,
            ..t.crack
        };
        Some(ToothCompliance {
            beam: cracked_direct(pair, side, &whole, t.hq, t.moduli, s, &GradedGaussLegendre),
            fillet: healthy.fillet,
        })
    }

    /// True when some tooth has a spall or is broken.
    pub fn has_surface_faults(&self) -> bool {
        [Side::Pinion, Side::Gear].iter().any(|&side| {
            let f = self.faults.on(side);
            !f.spalls.is_empty() || !f.broken.is_empty()
        })
    }

    /// What the surface faults (spalls, broken teeth) do to the contact of tooth `tooth` of
    /// `side` at LOA position s (its roll length and radius on that gear): the lost face width
    /// (m), the added gap (m) and whether the tooth can touch at all there. A broken tooth cannot
    /// touch beyond its remaining flank; a spall across the whole face with a depth adds that gap.
    /// A spall without depth narrows the whole-face contact by its width (`slice` = None), or,
    /// for one face slice centred at face position `slice` = Some(y) (from the face centre,
    /// docs/model.md §19 with §22.5), takes the slice out of contact when its centre lies within
    /// the spall's width from the face end y = −W/2 (a slice is in or out: `lost_width` stays 0).
    pub fn surface(
        &self,
        pair: &GearPair,
        side: Side,
        tooth: u32,
        s: f64,
        slice: Option<f64>,
    ) -> SurfaceEffect {
        let f = self.faults.on(side);
        let mut out = SurfaceEffect {
            lost_width: 0.0,
            gap: 0.0,
            reachable: true,
        };
        let radius = pair.radius_at(side, s);
        for b in f.broken.iter().filter(|b| b.tooth == tooth) {
            out.reachable &= b.reaches(radius);
        }
        let roll = pair.roll_length(side, s);
        for sp in f
            .spalls
            .iter()
            .filter(|sp| sp.tooth == tooth && sp.covers(roll))
        {
            match (sp.depth, slice) {
                (Some(d), _) => out.gap = out.gap.max(d),
                (None, None) => out.lost_width = out.lost_width.max(sp.width),
                (None, Some(y)) => out.reachable &= y + 0.5 * pair.face_width > sp.width,
            }
        }
        out
    }

    /// The compliances of tooth `tooth` of `side` at s when it is faulty, None otherwise.
    /// `pair` and `healthy` as in [`Self::new`] (reference mode evaluates directly).
    pub(crate) fn compliance(
        &self,
        pair: &GearPair,
        side: Side,
        tooth: u32,
        s: f64,
        healthy: ToothCompliance,
    ) -> Option<ToothCompliance> {
        let t = self.cracked_tooth(side, tooth)?;
        Some(match &t.eval {
            FaultyEvaluator::Interpolated(pieces) => {
                let piece = pieces
                    .iter()
                    .find(|p| s <= p.domain().1)
                    .unwrap_or_else(|| &pieces[pieces.len() - 1]);
                let (lo, hi) = piece.domain();
                let [bending, shear, axial, fillet] = piece.eval(s.clamp(lo, hi));
                ToothCompliance {
                    beam: BeamCompliance {
                        bending,
                        shear,
                        axial,
                    },
                    fillet,
                }
            }
            FaultyEvaluator::Reference => ToothCompliance {
                beam: cracked_direct(
                    pair,
                    side,
                    &t.crack,
                    t.hq,
                    t.moduli,
                    s,
                    &AdaptiveGaussKronrod::default(),
                ),
                fillet: healthy.fillet,
            },
        })
    }
}

/// The effect of spalls and breakage on one tooth's contact (see [`PreparedFaults::surface`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceEffect {
    /// Face width lost to a spall (m); spalls of one contact are taken to overlap across the
    /// face (the largest counts).
    pub lost_width: f64,
    /// Gap added by the floor of a full-width spall (m).
    pub gap: f64,
    /// False where a broken tooth's remaining height does not reach the contact.
    pub reachable: bool,
}

impl SurfaceEffect {
    /// True when the contact is unchanged.
    pub fn is_none(&self) -> bool {
        self.lost_width == 0.0 && self.gap == 0.0 && self.reachable
    }
}

/// The ends of the interpolation pieces on [lo, hi]: split at the s where the half thickness at
/// the load point equals h_q (monotone in s: the load point moves toward the tip of the pinion
/// as s grows, toward the root of the gear), when that s lies inside.
fn split_points(pair: &GearPair, side: Side, hq: f64, (lo, hi): (f64, f64)) -> Vec<f64> {
    let g = pair.gear_on(side);
    let f = |s: f64| g.half_thickness_at_load(pair.force_angle(side, s)) - hq;
    let (flo, fhi) = (f(lo), f(hi));
    // No sign change inside (or a NaN): one piece.
    let changes_sign = flo * fhi < 0.0;
    if !changes_sign {
        return vec![lo, hi];
    }
    let m = crate::numerics::bisect(&f, lo, hi);
    // Keep both pieces non-degenerate.
    let min_len = 1e-9 * (hi - lo);
    if m - lo < min_len || hi - m < min_len {
        vec![lo, hi]
    } else {
        vec![lo, m, hi]
    }
}
