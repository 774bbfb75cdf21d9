//! Face slicing: helical pairs, lead modifications and misalignment (docs/model.md §22).
//!
//! The face of width W is cut into n slices of width w = W/n with centres y_j (from the face
//! centre). Slice j of tooth pair k is a contact of its own at the line-of-action position
//! s_kj = s_k + (y_j − W/2) tan β_b (the contact line crosses the plane of action at the base
//! helix angle; s_k = s_A + R_bp θ_loc + k p_b is where the line leaves the face end y = +W/2),
//! in contact while s_A ≤ s_kj ≤ s_E. Per slice:
//!
//! - tooth and fillet compliance of each tooth: the whole-face value at s_kj × W/w (§22.2);
//! - gear-body coupling with the same slice of the adjacent tooth pair: the whole-face value × W/w;
//! - contact law δ(F_j) = C_h(W) (F_j W/w)^κ, i.e. `PowerLaw::with_exponent(C_h (W/w)^κ, κ)`, so
//!   that a uniformly loaded spur face gives the unsliced δ(F) exactly (§22.3);
//! - optionally (`model.slice_coupling`) the slices of one tooth are coupled as a discrete
//!   Pasternak foundation (§22.4): tooth stiffness matrix K = diag(1/c_j) + k_c L, L the free-end
//!   second-difference matrix, k_c = G_p/w with the shear-layer parameter from the Kirchhoff plate
//!   energy of a cantilever-shaped deflection G_p = 2D(1.2 − 1.5ν)/h, D = E t³/(12(1 − ν²)); the
//!   slice compliances are K⁻¹;
//! - the lead modifications and the misalignment as a gap at y_j (§22.5, [`crate::lead`]).

use super::{
    ContactZone, MeshGeometry, MeshPosition, PairResult, PreparedPair, ToothCompliance,
    MAX_CONTACTS_IN_ZONE,
};
use crate::geometry::{inv, GearPair, Side};
use crate::lead::LeadModifications;
use crate::numerics::chains::{Chain, ChainCoupling, ChainGroup};
use crate::solver::ContactVec;
use crate::stiffness::hertz::{Law, PowerLaw};
use smallvec::SmallVec;

/// The prepared face slicing of a pair (docs/model.md §22).
#[derive(Debug, Clone, PartialEq)]
pub struct FaceSlicing {
    /// Number of slices n.
    count: usize,
    /// Slice width w = W/n (m).
    width: f64,
    /// Slice centres y_j from the face centre (m).
    centres: Vec<f64>,
    /// tan β_b.
    tan_base_helix: f64,
    /// The contact law of one slice, C_h (W/w)^κ.
    law: PowerLaw,
    /// Elastic coupling of the slices of one tooth (Pasternak) on or off.
    coupled: bool,
    /// Pasternak numerator 2D(1.2 − 1.5ν) = E t³ (1.2 − 1.5ν)/(6(1 − ν²)) of the pinion and the
    /// gear (N·m); ÷ h gives G_p.
    pasternak: [f64; 2],
    /// The lead modifications and misalignment.
    lead: LeadModifications,
    /// Their gap at each slice centre (m).
    lead_gap: Vec<f64>,
}

impl FaceSlicing {
    /// Slices of `pair` for `count` slices, the whole-face contact law `contact` and the slice
    /// coupling on or off.
    pub fn new(pair: &GearPair, count: usize, contact: &PowerLaw, coupled: bool) -> Self {
        let count = count.max(1);
        let width = pair.face_width / count as f64;
        let centres = (0..count)
            .map(|j| (j as f64 + 0.5) * width - 0.5 * pair.face_width)
            .collect();
        let scale = (count as f64).powf(contact.kappa);
        let law = PowerLaw::with_exponent(contact.c_h * scale, contact.kappa);
        let pasternak = [Side::Pinion, Side::Gear].map(|side| {
            let g = pair.gear_on(side);
            let t = tooth_thickness_normal(pair, side);
            let nu = g.poisson_ratio;
            g.youngs_modulus * t.powi(3) * (1.2 - 1.5 * nu) / (6.0 * (1.0 - nu * nu))
        });
        Self {
            count,
            width,
            centres,
            tan_base_helix: pair.helix.base_helix_angle.tan(),
            law,
            coupled,
            pasternak,
            lead: LeadModifications::default(),
            lead_gap: vec![0.0; count],
        }
    }

    /// The same slicing with the lead modifications and misalignment of `lead`.
    pub fn with_lead(mut self, lead: LeadModifications, face_width: f64) -> Self {
        self.lead = lead;
        self.lead_gap = self
            .centres
            .iter()
            .map(|&y| lead.gap(y, face_width))
            .collect();
        self
    }

    /// Number of slices n.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Slice width w (m).
    pub fn width(&self) -> f64 {
        self.width
    }

    /// The contact law of one slice.
    pub fn law(&self) -> &PowerLaw {
        &self.law
    }

    /// True when the slices of one tooth are elastically coupled.
    pub fn is_coupled(&self) -> bool {
        self.coupled
    }

    /// The lead modifications and misalignment.
    pub fn lead(&self) -> &LeadModifications {
        &self.lead
    }

    /// Length of the contact line of one slice, w / cos β_b (m).
    pub fn contact_length(&self) -> f64 {
        self.width * (1.0 + self.tan_base_helix * self.tan_base_helix).sqrt()
    }

    /// The part of slice j of the tooth pair whose contact line leaves the face end y = +W/2 at
    /// s_k that lies on the path of contact s_A ≤ s(y) ≤ s_E, s(y) = s_k + (y − W/2) tan β_b:
    /// its fraction of the slice width and its centre y_c; None for a spur slicing (tan β_b =
    /// 0, a slice is wholly in or out).
    fn on_path(&self, pair: &GearPair, s_k: f64, j: usize) -> Option<(f64, f64)> {
        let t = self.tan_base_helix;
        if t <= 0.0 {
            return None;
        }
        let half = 0.5 * pair.face_width;
        let (y0, y1) = (half + (pair.s_a - s_k) / t, half + (pair.s_e - s_k) / t);
        let (c, hw) = (self.centres[j], 0.5 * self.width);
        let (a, b) = ((c - hw).max(y0), (c + hw).min(y1));
        if b <= a {
            return Some((0.0, c));
        }
        if a == c - hw && b == c + hw {
            return Some((1.0, c));
        }
        Some(((b - a) / self.width, 0.5 * (a + b)))
    }

    /// Coupling stiffness between neighbouring slices of the tooth of `side` loaded at height h
    /// above its root circle: k_c = G_p/w, G_p = 2D(1.2 − 1.5ν)/h (N/m).
    fn neighbour_stiffness(&self, side: Side, height: f64) -> f64 {
        let i = usize::from(side == Side::Gear);
        self.pasternak[i] / (height.max(1e-9) * self.width)
    }
}

/// Smallest fraction of a slice's width in contact that is kept as a contact (below it the
/// clipped contact carries nothing measurable and its law would be ill-conditioned).
const MIN_CONTACT_FRACTION: f64 = 1e-6;

/// Normal tooth thickness on the reference circle t = 2R(α2 − inv α_t) cos β (m): the plate
/// thickness of the Pasternak parameter (transverse chordal thickness of the involute tooth,
/// × cos β into the normal section).
fn tooth_thickness_normal(pair: &GearPair, side: Side) -> f64 {
    let g = pair.gear_on(side);
    2.0 * g.pitch_radius * (g.alpha2 - inv(pair.pressure_angle)) * pair.helix.helix_angle.cos()
}

/// The inverse of the symmetric tridiagonal stiffness matrix K = diag(1/c_j) + Σ k_j (e_j −
/// e_{j+1})(e_j − e_{j+1})ᵀ of a chain of n springs to ground (compliance c_j) coupled by springs
/// k_j between j and j + 1, row-major n × n, in O(n²) multiplications and O(n) divisions.
///
/// With K = tridiag(−k_{j−1}, a_j, −k_j), the pivots of the elimination from the top,
/// δ_0 = a_0, δ_j = a_j − k_{j−1}²/δ_{j−1}, and from the bottom, d_{n−1} = a_{n−1},
/// d_j = a_j − k_j²/d_{j+1}, give the diagonal (K⁻¹)_jj = 1/(δ_j + d_j − a_j) and, along row j,
/// (K⁻¹)_{j,i+1} = (K⁻¹)_{j,i} k_i/d_{i+1} right of it and (K⁻¹)_{j,i−1} = (K⁻¹)_{j,i}
/// k_{i−1}/δ_{i−1} left of it (G. Meurant, SIAM J. Matrix Anal. Appl. 13 (1992) 707–728).
/// K is diagonally dominant with a positive diagonal, so every pivot is positive and every
/// ratio in (0, 1): no pivoting, no overflow.
pub fn chain_compliance(ground: &[f64], links: &[f64]) -> Vec<f64> {
    let n = ground.len();
    let link = |j: usize| if j + 1 < n { links[j] } else { 0.0 };
    let diag: Vec<f64> = (0..n)
        .map(|j| 1.0 / ground[j] + link(j) + if j > 0 { link(j - 1) } else { 0.0 })
        .collect();
    let mut top = diag.clone();
    for j in 1..n {
        top[j] -= link(j - 1) * link(j - 1) / top[j - 1];
    }
    let mut bottom = diag.clone();
    for j in (0..n.saturating_sub(1)).rev() {
        bottom[j] -= link(j) * link(j) / bottom[j + 1];
    }
    // The ratios to the right (k_i/d_{i+1}) and to the left (k_{i−1}/δ_{i−1}) along a row.
    let right: Vec<f64> = (0..n.saturating_sub(1))
        .map(|i| link(i) / bottom[i + 1])
        .collect();
    let left: Vec<f64> = (0..n.saturating_sub(1)).map(|i| link(i) / top[i]).collect();
    let mut out = vec![0.0; n * n];
    for (j, row) in out.chunks_exact_mut(n).enumerate() {
        let x = 1.0 / (top[j] + bottom[j] - diag[j]);
        row[j] = x;
        let mut v = x;
        for (o, r) in row[j + 1..].iter_mut().zip(&right[j..]) {
            v *= r;
            *o = v;
        }
        v = x;
        for (o, l) in row[..j].iter_mut().zip(&left[..j]).rev() {
            v *= l;
            *o = v;
        }
    }
    out
}

/// The slices of one tooth pair at a position.
struct ToothPairSlices {
    /// Tooth-pair slot k (0 = the pair that entered last, −1 the one before A).
    slot: i64,
    /// s_k: where its contact line leaves the face end y = +W/2 (m).
    s_k: f64,
    /// Slice j → its contact in the position's list (None: not in contact).
    index: Vec<Option<usize>>,
}

impl ToothPairSlices {
    /// Slice j's contact when it is a tip corner outside the path.
    fn corner<'p>(&self, pairs: &'p [PairResult], j: usize) -> Option<&'p PairResult> {
        self.index[j]
            .map(|i| &pairs[i])
            .filter(|pr| pr.zone != ContactZone::OnPath)
    }

    /// LOA-equivalent position of slice j's load point on the tooth of `side`: its contact's
    /// own (a corner's load point, or s on the path), else the slice centre's position on the
    /// line of action within the interpolation domain.
    fn load_point(
        &self,
        pp: &PreparedPair,
        sl: &FaceSlicing,
        pairs: &[PairResult],
        side: Side,
        j: usize,
    ) -> f64 {
        match self.index[j] {
            Some(i) => pairs[i].s_on(side),
            None => (self.s_k + (sl.centres[j] - 0.5 * pp.pair.face_width) * sl.tan_base_helix)
                .clamp(pp.domain.0, pp.domain.1),
        }
    }
}

impl PreparedPair {
    /// The sliced contacts at local angle θ_loc (docs/model.md §22): every slice of every tooth
    /// pair on the path of contact, with its compliances, the coupling matrix (gear body between
    /// the same slice of adjacent pairs, Pasternak between the slices of one tooth) and the lead
    /// gap. `mesh_index` of each contact holds its tooth-pair slot k (0 = the pair that entered
    /// last).
    pub(super) fn sliced_mesh_geometry(
        &self,
        sl: &FaceSlicing,
        theta_loc: f64,
        dense: bool,
    ) -> MeshGeometry {
        self.sliced_mesh_geometry_with(
            sl,
            theta_loc,
            &|side, _, _, s| self.tooth_compliance(side, s),
            dense,
        )
    }

    /// [`Self::sliced_mesh_geometry`] with the whole-face compliances of the tooth of `side` in
    /// tooth-pair slot k at face position y and LOA position s given by `tooth` (a cracked tooth's
    /// slices, docs/model.md §19 with §22). Coupled slices keep the coupling as its chain
    /// structure ([`ChainCoupling`], O(m·n) numbers, `coupling` empty) unless `dense`, which
    /// assembles the dense C entry by entry from the chains' inverses instead (the reference).
    pub(super) fn sliced_mesh_geometry_with(
        &self,
        sl: &FaceSlicing,
        theta_loc: f64,
        tooth: &dyn Fn(Side, i64, f64, f64) -> ToothCompliance,
        dense: bool,
    ) -> MeshGeometry {
        let p = &self.pair;
        let tol = 1e-9 * p.base_pitch;
        let n = sl.count;
        let nf = n as f64;
        let half = 0.5 * p.face_width;
        let span = p.contact_line_span();
        let extended = self.settings.extended_contact;
        // With contact outside the path, the slices of the pair before A (slot −1) and of pairs
        // up to a base pitch beyond E are tip-corner candidates (docs/model.md §23.2 with §22).
        let (first, reach) = if extended {
            (-1, p.base_pitch)
        } else {
            (0, 0.0)
        };
        let mut pairs: ContactVec<PairResult> = ContactVec::new();
        // Fraction of each contact's slice width in contact (< 1 where the line ends at A or E).
        let mut fractions: SmallVec<[f64; 64]> = SmallVec::new();
        let mut groups: Vec<ToothPairSlices> = Vec::new();
        for k in first..MAX_CONTACTS_IN_ZONE as i64 {
            let sk = p.s_a + p.pinion.base_radius * theta_loc + k as f64 * p.base_pitch;
            if sk - span > p.s_e + tol + reach {
                break;
            }
            let mut index = vec![None; n];
            for (j, slot) in index.iter_mut().enumerate() {
                let y = sl.centres[j];
                let s = sk + (y - half) * sl.tan_base_helix;
                // Without contact outside the path a helical slice's contact line ends at A and
                // E: the part of the slice on the path (§22.2).
                let clip = (!extended && sl.tan_base_helix > 0.0)
                    .then(|| sl.on_path(p, sk, j))
                    .flatten();
                let mut pr = if let Some((fraction, _)) = clip {
                    if fraction <= MIN_CONTACT_FRACTION {
                        continue;
                    }
                    PairResult {
                        mesh_index: k,
                        s: s.clamp(p.s_a, p.s_e),
                        ..PairResult::default()
                    }
                } else if s < p.s_a - tol || s > p.s_e + tol {
                    match extended.then(|| self.corner_contact(s, k)).flatten() {
                        Some(pr) => pr,
                        None => continue,
                    }
                } else {
                    PairResult {
                        mesh_index: k,
                        s: s.clamp(p.s_a, p.s_e),
                        ..PairResult::default()
                    }
                };
                pr.slice = j as u16;
                pr.face_position = y;
                pr.lead_gap = sl.lead_gap[j];
                let mut fraction = 1.0;
                if let Some((f, yc)) = clip.filter(|&(f, _)| f < 1.0) {
                    // The clipped part's centre carries the contact: its s and lead gap.
                    fraction = f;
                    pr.s = (sk + (yc - half) * sl.tan_base_helix).clamp(p.s_a, p.s_e);
                    pr.lead_gap = sl.lead.gap(yc, p.face_width);
                }
                fractions.push(fraction);
                pr.pinion = tooth(Side::Pinion, k, y, pr.s_on(Side::Pinion)).scaled(nf);
                pr.gear = tooth(Side::Gear, k, y, pr.s_on(Side::Gear)).scaled(nf);
                *slot = Some(pairs.len());
                pairs.push(pr);
            }
            if index.iter().any(Option::is_some) {
                groups.push(ToothPairSlices {
                    slot: k,
                    s_k: sk,
                    index,
                });
            }
        }
        let m = pairs.len();
        // A tip corner's force on the teeth is λ times its share, its approach δ/λ (§23.2).
        let mut compliance: ContactVec<f64> = pairs
            .iter()
            .map(|pr| pr.lever() * pr.lever() * (pr.pinion.total() + pr.gear.total()))
            .collect();
        let levers: Vec<f64> = pairs.iter().map(PairResult::lever).collect();
        let lever = |i: usize| levers[i];
        // Coupled slices: the chain structure (numerics::chains), or with `dense` the dense C.
        let chained = sl.coupled && n > 1 && !dense;
        let mut coupling: SmallVec<[f64; 36]> = if chained {
            SmallVec::new()
        } else {
            smallvec::smallvec![0.0; m * m]
        };
        // Per tooth pair: the spreading T = row-normalised K⁻¹ of its pinion and gear teeth
        // (identity for independent slices), applied to the gear-body coupling (§22.4).
        let mut spread: Vec<Option<(Vec<f64>, Vec<f64>)>> = vec![None; groups.len()];
        let mut structure: Vec<ChainGroup> = Vec::new();
        if sl.coupled && n > 1 {
            for (g, group) in groups.iter().enumerate() {
                let (k, index) = (group.slot, &group.index);
                let chain = |side: Side| {
                    let s_full: Vec<f64> = (0..n)
                        .map(|j| group.load_point(self, sl, &pairs, side, j))
                        .collect();
                    // A slice in contact has its teeth's compliances already (× n).
                    let ground: Vec<f64> = (0..n)
                        .map(|j| match index[j] {
                            Some(i) => match side {
                                Side::Pinion => pairs[i].pinion.total(),
                                Side::Gear => pairs[i].gear.total(),
                            },
                            None => nf * tooth(side, k, sl.centres[j], s_full[j]).total(),
                        })
                        .collect();
                    let rf = p.gear_on(side).root_radius;
                    let links: Vec<f64> = s_full
                        .windows(2)
                        .map(|w| {
                            let h = p.radius_at(side, 0.5 * (w[0] + w[1])) - rf;
                            sl.neighbour_stiffness(side, h)
                        })
                        .collect();
                    if chained {
                        (Vec::new(), Some(Chain::new(&ground, &links)))
                    } else {
                        (chain_compliance(&ground, &links), None)
                    }
                };
                let ((cp, kp), (cg, kg)) = (chain(Side::Pinion), chain(Side::Gear));
                if let (Some(kp), Some(kg)) = (kp, kg) {
                    // C_aa = λ² (K_p⁻¹ + K_g⁻¹)_jj; the rest stays in the chains.
                    for (j, a) in index.iter().enumerate() {
                        if let Some(a) = *a {
                            compliance[a] =
                                lever(a) * lever(a) * (kp.compliance(j) + kg.compliance(j));
                        }
                    }
                    let slices: Vec<usize> = (0..n).filter(|&j| index[j].is_some()).collect();
                    structure.push(ChainGroup {
                        start: slices.first().and_then(|&j| index[j]).unwrap_or(0),
                        levers: slices.iter().filter_map(|&j| index[j]).map(lever).collect(),
                        slices,
                        chains: [kp, kg],
                        from_prev: None,
                        from_next: None,
                    });
                    continue;
                }
                for (ja, a) in index.iter().enumerate() {
                    let Some(a) = *a else { continue };
                    for (jb, b) in index.iter().enumerate() {
                        let Some(b) = *b else { continue };
                        let c = lever(a) * lever(b) * (cp[ja * n + jb] + cg[ja * n + jb]);
                        if a == b {
                            compliance[a] = c;
                        } else {
                            coupling[a * m + b] = c;
                        }
                    }
                }
                let normalised = |mut t: Vec<f64>| {
                    for row in t.chunks_mut(n) {
                        let sum: f64 = row.iter().sum();
                        row.iter_mut().for_each(|v| *v /= sum);
                    }
                    t
                };
                spread[g] = Some((normalised(cp), normalised(cg)));
            }
        }
        // Gear-body coupling between tooth pairs k and k + 1: the whole-face value at the slice
        // × W/w, spread over the receiving tooth's slices by T (same slice only when independent).
        let weight = |t: &Option<(Vec<f64>, Vec<f64>)>, side: usize, i: usize, j: usize| match t {
            Some((tp, tg)) => [tp, tg][side][i * n + j],
            None => f64::from(u8::from(i == j)),
        };
        for g in 1..groups.len() {
            let (g0, g1) = (&groups[g - 1], &groups[g]);
            if g1.slot - g0.slot != 1 {
                continue;
            }
            // On the path, the sweep's coupling at the earlier slice; with a tip corner on either
            // side, the coupling between the two load points (as unsliced, §23.2).
            let at = |j: usize| {
                if g0.corner(&pairs, j).is_none() && g1.corner(&pairs, j).is_none() {
                    self.sweep_adjacent_coupling(
                        g0.s_k + (sl.centres[j] - half) * sl.tan_base_helix,
                    )
                } else {
                    let point = |t: &ToothPairSlices| {
                        (
                            t.load_point(self, sl, &pairs, Side::Pinion, j),
                            t.load_point(self, sl, &pairs, Side::Gear, j),
                        )
                    };
                    self.adjacent_coupling_at(point(g0), point(g1))
                }
            };
            let cs: Vec<_> = (0..n).map(at).collect();
            let (early, late) = (&g0.index, &g1.index);
            if chained {
                let [earlier, later] = &mut structure[g - 1..=g] else {
                    unreachable!("one chain group per tooth pair");
                };
                // Onto the earlier pair's teeth from the later pair's slice j, and back.
                earlier.from_next = Some([
                    cs.iter().map(|c| nf * c.pinion_at_earlier).collect(),
                    cs.iter().map(|c| nf * c.gear_at_earlier).collect(),
                ]);
                later.from_prev = Some([
                    cs.iter().map(|c| nf * c.pinion_at_later).collect(),
                    cs.iter().map(|c| nf * c.gear_at_later).collect(),
                ]);
                // The same slice of both pairs: its share T_jj = (K⁻¹)_jj/(K⁻¹1)_j reported.
                let share = |t: &ChainGroup, side: usize, j: usize| {
                    t.chains[side].compliance(j) * t.chains[side].inv_row_sum(j)
                };
                for (j, c) in cs.iter().enumerate() {
                    let (Some(a), Some(b)) = (early[j], late[j]) else {
                        continue;
                    };
                    pairs[a].coupling_next = Some((
                        nf * c.pinion_at_earlier * share(earlier, 0, j),
                        nf * c.gear_at_earlier * share(earlier, 1, j),
                    ));
                    pairs[b].coupling_prev = Some((
                        nf * c.pinion_at_later * share(later, 0, j),
                        nf * c.gear_at_later * share(later, 1, j),
                    ));
                }
                continue;
            }
            for (ja, a) in early.iter().enumerate() {
                let Some(a) = *a else { continue };
                for (jb, b) in late.iter().enumerate() {
                    let Some(b) = *b else { continue };
                    let levers = lever(a) * lever(b);
                    // Displacement at the earlier pair's slice ja due to a force on the later
                    // pair's slice jb, and at the later jb due to the earlier ja.
                    let (cb, ca) = (&cs[jb], &cs[ja]);
                    let earlier = nf
                        * (cb.pinion_at_earlier * weight(&spread[g - 1], 0, ja, jb)
                            + cb.gear_at_earlier * weight(&spread[g - 1], 1, ja, jb));
                    let later = nf
                        * (ca.pinion_at_later * weight(&spread[g], 0, jb, ja)
                            + ca.gear_at_later * weight(&spread[g], 1, jb, ja));
                    coupling[a * m + b] = levers * earlier;
                    coupling[b * m + a] = levers * later;
                    if ja == jb {
                        pairs[a].coupling_next = Some((
                            nf * cb.pinion_at_earlier * weight(&spread[g - 1], 0, ja, jb),
                            nf * cb.gear_at_earlier * weight(&spread[g - 1], 1, ja, jb),
                        ));
                        pairs[b].coupling_prev = Some((
                            nf * ca.pinion_at_later * weight(&spread[g], 0, jb, ja),
                            nf * ca.gear_at_later * weight(&spread[g], 1, jb, ja),
                        ));
                    }
                }
            }
        }
        // The power law of a slice is C_h (W/w)^κ; the Weber law is per unit length, taken at
        // each slice's own position over its width (docs/model.md §22.3, §23.1).
        // A tip corner's law is scaled by its λ (§23.2).
        let weber = self.settings.contact == crate::stiffness::hertz::ContactModel::Weber;
        // A clipped slice's contact works on its part of the width.
        let laws = pairs
            .iter()
            .zip(&fractions)
            .map(|(pr, &fraction)| {
                let law = if weber {
                    self.law_at(pr.s, sl.width * fraction)
                } else if fraction < 1.0 {
                    Law::Power(PowerLaw::with_exponent(
                        sl.law.c_h * fraction.powf(-sl.law.kappa),
                        sl.law.kappa,
                    ))
                } else {
                    Law::Power(sl.law)
                };
                law.scaled(pr.lever())
            })
            .collect();
        let structure = chained.then(|| ChainCoupling::new(n, m, structure));
        MeshGeometry {
            theta_loc,
            pairs,
            compliance,
            laws,
            coupling,
            structure,
        }
    }

    /// The sliced geometry of `geometry`'s position with the cracked teeth's slice compliances
    /// (docs/model.md §19 with §22.5), when a cracked tooth is in mesh there; None otherwise (the
    /// cached grid geometry is the healthy one). The slice coupling spreads the load over the
    /// cracked and intact slices of that tooth with these compliances.
    pub(super) fn cracked_slices(
        &self,
        geometry: &MeshGeometry,
        position: MeshPosition,
    ) -> Option<MeshGeometry> {
        let (f, sl) = (self.faults()?, self.slicing()?);
        let tooth_of = |side: Side, k: i64| {
            let (_, p, g) = self.slot_teeth(position.newest_mesh_index, k);
            match side {
                Side::Pinion => p,
                Side::Gear => g,
            }
        };
        let cracked = geometry.pairs.iter().any(|pr| {
            [Side::Pinion, Side::Gear]
                .iter()
                .any(|&side| f.is_cracked(side, tooth_of(side, pr.mesh_index)))
        });
        cracked.then(|| {
            self.sliced_mesh_geometry_with(
                sl,
                geometry.theta_loc,
                &|side, k, y, s| {
                    let healthy = self.tooth_compliance(side, s);
                    f.slice_compliance(&self.pair, side, tooth_of(side, k), s, y, healthy)
                        .unwrap_or(healthy)
                },
                geometry.structure.is_none(),
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chain_compliance_is_the_inverse_of_the_chain_stiffness() {
        let ground = [2.0e-9, 3.0e-9, 2.5e-9, 4.0e-9];
        let links = [1.0e8, 3.0e8, 2.0e8];
        let c = chain_compliance(&ground, &links);
        let n = 4;
        // K · C = I with K assembled directly.
        let mut k = vec![0.0; n * n];
        for j in 0..n {
            k[j * n + j] = 1.0 / ground[j];
        }
        for (j, &l) in links.iter().enumerate() {
            k[j * n + j] += l;
            k[(j + 1) * n + j + 1] += l;
            k[j * n + j + 1] -= l;
            k[(j + 1) * n + j] -= l;
        }
        for r in 0..n {
            for col in 0..n {
                let v: f64 = (0..n).map(|i| k[r * n + i] * c[i * n + col]).sum();
                let want = if r == col { 1.0 } else { 0.0 };
                assert!((v - want).abs() < 1e-12, "({r},{col}) = {v}");
            }
        }
        // Equal ground springs: a uniform load deflects uniformly (the links carry nothing).
        let c = chain_compliance(&[2e-9; 5], &[1e9; 4]);
        for r in 0..5 {
            let row: f64 = (0..5).map(|i| c[r * 5 + i]).sum();
            assert!((row - 2e-9).abs() < 1e-21, "{row}");
        }
    }
    /// The pivot form of the chain's inverse equals the dense inverse (Gaussian elimination of
    /// K against each unit vector) for random chains: 1 to 40 slices, ground compliances and
    /// links over six decades (links from 0, independent slices, to far stiffer than the ground).
    #[test]
    fn chain_compliance_equals_the_dense_inverse() {
        use crate::numerics::dense::solve_flat;
        use proptest::prelude::*;
        let case = (1usize..41, any::<u64>());
        proptest!(ProptestConfig::with_cases(200), |((n, seed) in case)| {
            let mut state = seed | 1;
            let mut next = || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64
            };
            let ground: Vec<f64> = (0..n).map(|_| 1e-9 * 10f64.powf(2.0 * next() - 1.0)).collect();
            let links: Vec<f64> = (1..n)
                .map(|_| if next() < 0.1 { 0.0 } else { 1e9 * 10f64.powf(4.0 * next() - 2.0) })
                .collect();
            let c = chain_compliance(&ground, &links);
            let mut k = vec![0.0; n * n];
            for j in 0..n {
                k[j * n + j] = 1.0 / ground[j];
            }
            for (j, &l) in links.iter().enumerate() {
                k[j * n + j] += l;
                k[(j + 1) * n + j + 1] += l;
                k[j * n + j + 1] -= l;
                k[(j + 1) * n + j] -= l;
            }
            let top = c.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for col in 0..n {
                let mut a = k.clone();
                let mut x: Vec<f64> = (0..n).map(|r| f64::from(u8::from(r == col))).collect();
                prop_assert!(solve_flat(&mut a, &mut x, n));
                for r in 0..n {
                    let got = c[r * n + col];
                    prop_assert!((got - x[r]).abs() <= 1e-12 * top, "n {n} ({r},{col}): {got} vs {}", x[r]);
                }
            }
        });
    }
}
