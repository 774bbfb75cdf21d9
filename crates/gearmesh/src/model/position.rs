//! The one position pipeline (docs/model.md §22.0): the contacts of a position are built once
//! (the geometry's list with identity and deviations, [`PreparedPair::contacts_into`]); faults
//! are transforms of that list (scale compliances, narrow laws, add gaps, drop the unreachable);
//! one solve takes the reachable subset and one write-back puts forces, deflections, gaps and
//! the position's totals into the result. Face slices, lead gaps and contacts outside the path
//! are in the list already (the geometry builds them); nothing here branches on them beyond the
//! gaps a sliced coupling needs reported.

use std::borrow::Cow;

use super::{MeshGeometry, PairResult, PositionResult, PreparedPair};
use crate::geometry::Side;
use crate::numerics::chains::ChainCoupling;
use crate::solver::{ContactVec, Problem, Solution, SolveError};
use crate::stiffness::hertz::{ContactLaw, Law};
use smallvec::SmallVec;

/// The numbers the solver sees at one position after the transforms: the geometry's, or the
/// fault step's where it changed them.
pub(super) struct ContactSet<'g> {
    /// Linear compliance of each contact (m/N).
    compliance: Cow<'g, [f64]>,
    /// Contact law of each contact.
    laws: Cow<'g, [Law]>,
    /// Coupling C_ij (m/N), row-major n × n.
    coupling: &'g [f64],
    /// Its chain structure (a sliced face with coupled slices).
    structure: Option<&'g ChainCoupling>,
    /// Which contacts can touch; None: all (boxed: the healthy path moves only a null pointer).
    reachable: Option<Box<[bool]>>,
}

impl PreparedPair {
    /// The fault step on the contacts of a position (docs/model.md §19, §22.5): an unsliced
    /// cracked tooth takes its prepared compliances (a sliced one has them from
    /// [`Self::cracked_slices`]); a spall narrows an unsliced contact (beam compliances of both
    /// teeth × W/(W − w_s), the law over W − w_s), takes a slice within its width out of
    /// contact, or, across the whole face with a depth, adds that gap; a broken tooth drops the
    /// contacts its remaining height does not reach. The geometry's numbers, borrowed, when no
    /// contact is on a faulty tooth (the healthy path unchanged).
    pub(super) fn fault_transform<'g>(
        &self,
        geometry: &'g MeshGeometry,
        pairs: &mut [PairResult],
    ) -> ContactSet<'g> {
        let mut set = ContactSet {
            compliance: Cow::Borrowed(&geometry.compliance),
            laws: Cow::Borrowed(&geometry.laws),
            coupling: &geometry.coupling,
            structure: geometry.structure.as_ref(),
            reachable: None,
        };
        let Some(faults) = self.faults() else {
            return set;
        };
        let sliced = self.slicing.is_some();
        if sliced && !faults.has_surface_faults() {
            return set;
        }
        let w = self.pair.face_width;
        let mut changed = false;
        let mut reachable: SmallVec<[bool; 64]> = smallvec::smallvec![true; pairs.len()];
        for (k, pr) in pairs.iter_mut().enumerate() {
            let mut lost = 0.0_f64;
            for side in [Side::Pinion, Side::Gear] {
                let tooth = match side {
                    Side::Pinion => pr.pinion_tooth,
                    Side::Gear => pr.gear_tooth,
                };
                let s_side = pr.s_on(side);
                let tc = match side {
                    Side::Pinion => &mut pr.pinion,
                    Side::Gear => &mut pr.gear,
                };
                if !sliced {
                    if let Some(c) = faults.compliance(&self.pair, side, tooth, s_side, *tc) {
                        *tc = c;
                        changed = true;
                    }
                }
                let slice = sliced.then_some(pr.face_position);
                let effect = faults.surface(&self.pair, side, tooth, s_side, slice);
                if effect.is_none() {
                    continue;
                }
                changed = true;
                lost = lost.max(effect.lost_width);
                match side {
                    Side::Pinion => pr.deviation_pinion += effect.gap,
                    Side::Gear => pr.deviation_gear += effect.gap,
                }
                reachable[k] &= effect.reachable;
            }
            if lost > 0.0 {
                // The face opposite the spall carries nothing on either tooth: both teeth and
                // the contact work on W − w_s.
                let scale = w / (w - lost);
                for tc in [&mut pr.pinion, &mut pr.gear] {
                    tc.beam.bending *= scale;
                    tc.beam.shear *= scale;
                    tc.beam.axial *= scale;
                }
                set.laws.to_mut()[k] = self.law_at(pr.s, w - lost).scaled(pr.lever());
            }
        }
        if changed && !sliced {
            set.compliance = Cow::Owned(
                pairs
                    .iter()
                    .map(|pr| pr.lever().powi(2) * (pr.pinion.total() + pr.gear.total()))
                    .collect(),
            );
        }
        if reachable.iter().any(|&r| !r) {
            set.reachable = Some(reachable.into_vec().into_boxed_slice());
        }
        set
    }

    /// Solves the reachable contacts of `set` (the contacts themselves in `out.pairs`) and
    /// writes the solution back once: force, load share, contact deflection and secant of every
    /// contact (the unreachable unloaded), each sliced contact's gap to δ_LSTE, and the
    /// position's totals (docs/model.md §8, Eqs. 10–16).
    pub(super) fn solve_contacts(
        &self,
        set: &ContactSet<'_>,
        theta_loc: f64,
        force: f64,
        out: &mut PositionResult,
    ) -> Result<(), SolveError> {
        let deviation: ContactVec<f64> = out.pairs.iter().map(PairResult::deviation).collect();
        let sol = match &set.reachable {
            None => Problem {
                compliance: &set.compliance,
                coupling: set.coupling,
                deviation: &deviation,
                laws: &set.laws,
                force,
                structure: set.structure,
            }
            .solve_with(&self.solver)?,
            Some(keep) => self.solve_subset(set, keep, &deviation, force)?,
        };
        let pairs = &mut out.pairs;
        apply_forces(pairs, &set.laws, &sol, force);
        if self.slicing.is_some() {
            // The coupling of a sliced mesh is not between neighbouring list entries: each
            // contact's remaining gap is reported here.
            let n = pairs.len();
            // C F at once through the chains (O(n)) when the set has them.
            // (A loaded contact's gap is 0: nothing to compute when every contact is loaded.)
            let open = pairs.iter().any(|pr| !pr.loaded);
            let chained: Option<SmallVec<[f64; 64]>> = set.structure.map(|c| {
                let mut out: SmallVec<[f64; 64]> = smallvec::smallvec![0.0; n];
                if open {
                    c.apply(&sol.forces, &mut out);
                }
                out
            });
            for i in 0..n {
                if set.reachable.as_ref().is_some_and(|r| !r[i]) {
                    pairs[i].gap = None;
                    continue;
                }
                let mut moved = deviation[i] + pairs[i].contact_deflection;
                if let Some(cf) = &chained {
                    moved += cf[i];
                } else {
                    moved += set.compliance[i] * pairs[i].force;
                    for j in (0..n).filter(|&j| j != i) {
                        moved += set.coupling[i * n + j] * pairs[j].force;
                    }
                }
                pairs[i].gap = Some(if pairs[i].loaded {
                    0.0
                } else {
                    (moved - sol.lste).max(0.0)
                });
            }
        }
        // Loaded tooth pairs: a pair's contacts (slices) are neighbours in the list; unsliced,
        // each contact is a tooth pair.
        let loaded = if self.slicing.is_some() {
            let mut count = 0;
            let mut last = None;
            for pr in pairs.iter().filter(|pr| pr.loaded) {
                if last != Some(pr.mesh_index) {
                    count += 1;
                    last = Some(pr.mesh_index);
                }
            }
            count
        } else {
            sol.loaded_count()
        };
        out.set_totals(theta_loc, &deviation, &sol, force, loaded);
        (out.k_h_beta, out.line_load_max) = match self.slicing() {
            Some(sl) => face_load(&out.pairs, sl.count(), self.pair.face_width, force),
            None => (1.0, force / self.pair.face_width),
        };
        Ok(())
    }

    /// The solution over the reachable contacts `keep` of `set` (their coupling rows and
    /// columns with them), scattered back to all contacts: the unreachable carry nothing.
    fn solve_subset(
        &self,
        set: &ContactSet<'_>,
        keep: &[bool],
        deviation: &[f64],
        force: f64,
    ) -> Result<Solution, SolveError> {
        let n = keep.len();
        let idx: SmallVec<[usize; 64]> = (0..n).filter(|&i| keep[i]).collect();
        if idx.is_empty() {
            return Err(SolveError::Invalid(
                "no contact can touch at this position (a broken tooth's remaining height or a spall takes every contact)",
            ));
        }
        let m = idx.len();
        let pick = |v: &[f64]| -> ContactVec<f64> { idx.iter().map(|&i| v[i]).collect() };
        let laws: ContactVec<Law> = idx.iter().map(|&i| set.laws[i]).collect();
        // The subset's rows and columns of C (the chains' dense C when they hold it).
        let chained: Vec<f64>;
        let full = match set.structure {
            Some(c) if set.coupling.is_empty() => {
                chained = c.dense();
                &chained[..]
            }
            _ => set.coupling,
        };
        let mut coupling: SmallVec<[f64; 36]> = smallvec::smallvec![0.0; m * m];
        for (a, &i) in idx.iter().enumerate() {
            for (b, &j) in idx.iter().enumerate() {
                coupling[a * m + b] = if a == b { 0.0 } else { full[i * n + j] };
            }
        }
        let sub = Problem {
            compliance: &pick(&set.compliance),
            coupling: &coupling,
            deviation: &pick(deviation),
            laws: &laws,
            force,
            structure: None,
        }
        .solve_with(&self.solver)?;
        let mut sol = Solution {
            forces: smallvec::smallvec![0.0; n],
            deflections: smallvec::smallvec![0.0; n],
            loaded: smallvec::smallvec![false; n],
            ..sub.clone()
        };
        for (a, &i) in idx.iter().enumerate() {
            sol.forces[i] = sub.forces[a];
            sol.deflections[i] = sub.deflections[a];
            sol.loaded[i] = sub.loaded[a];
        }
        Ok(sol)
    }
}

/// Writes a solution into the contacts of a position: force, load share, loaded, and the contact
/// deflection (the solver's) and secant compliance of each contact's law.
fn apply_forces(pairs: &mut [PairResult], laws: &[Law], sol: &Solution, force: f64) {
    for (k, pr) in pairs.iter_mut().enumerate() {
        let f = sol.forces[k];
        pr.force = f;
        pr.load_share = f / force;
        pr.loaded = sol.loaded[k];
        pr.contact_deflection = sol.deflections[k];
        pr.contact_compliance = ContactLaw::secant_from(&laws[k], f, sol.deflections[k]);
    }
}

/// Face strips over which the face load distribution is averaged for K_Hβ (docs/model.md
/// §22.6): b/20, the 1 mm strips of the finite-element reference for b = 20 mm. A strip average
/// converges with the slices where the line load itself does not (a contact line shrinking to a
/// point at a face end or a tooth edge).
pub const FACE_STRIPS: usize = 20;

/// ISO 6336-1's face load distribution at one position (docs/model.md §22.6): the load per unit
/// face width w(y) = Σ_k F_kj / w of slice j (summed over the contact lines of every tooth pair
/// there), averaged over [`FACE_STRIPS`] equal strips (each slice's load spread uniformly over
/// its width), and K_Hβ = max w / mean w with mean w = F/b. Returns (K_Hβ, max w in N/m).
pub(crate) fn face_load(
    pairs: &[PairResult],
    slices: usize,
    face_width: f64,
    force: f64,
) -> (f64, f64) {
    let mut strips = [0.0_f64; FACE_STRIPS];
    let per_slice = FACE_STRIPS as f64 / slices as f64;
    for pr in pairs.iter().filter(|pr| pr.force > 0.0) {
        // Slice j covers strips [j·r, (j + 1)·r) with r = strips per slice.
        let (lo, hi) = (
            f64::from(pr.slice) * per_slice,
            f64::from(pr.slice + 1) * per_slice,
        );
        let mut x = lo;
        while x < hi {
            let k = (x.floor() as usize).min(FACE_STRIPS - 1);
            let end = ((k + 1) as f64).min(hi);
            strips[k] += pr.force * (end - x) / per_slice;
            if end <= x {
                break;
            }
            x = end;
        }
    }
    let max = strips.iter().fold(0.0_f64, |m, &f| m.max(f));
    let strip_width = face_width / FACE_STRIPS as f64;
    (max * FACE_STRIPS as f64 / force, max / strip_width)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn loaded(slice: u16, force: f64) -> PairResult {
        PairResult {
            slice,
            force,
            ..PairResult::default()
        }
    }

    /// Hand values: a uniform load gives K_Hβ = 1 and w = F/b; the whole load on one slice of 40
    /// (half a strip) puts F in one strip: K_Hβ = F/(F/20) = 20; the loads of two tooth pairs at
    /// one slice add; a slice over two strips halves its load between them.
    #[test]
    fn strip_face_load_matches_hand_values() {
        let (b, f) = (0.02, 1000.0);
        let uniform: Vec<PairResult> = (0..40).map(|j| loaded(j, f / 40.0)).collect();
        let (k, w) = face_load(&uniform, 40, b, f);
        assert!((k - 1.0).abs() < 1e-12, "{k}");
        assert!((w - f / b).abs() < 1e-9 * f / b, "{w}");
        let (k, _) = face_load(&[loaded(7, f)], 40, b, f);
        assert!((k - 20.0).abs() < 1e-12, "{k}");
        // 10 slices, each over two strips: a load on slice 3 fills strips 6 and 7 with F/2 each.
        let (k, _) = face_load(&[loaded(3, 0.6 * f), loaded(3, 0.4 * f)], 10, b, f);
        assert!((k - 10.0).abs() < 1e-12, "{k}");
        // 30 slices (2/3 strip each): slice 1 covers [2/3, 4/3): strip 0 gets ½, strip 1 ½.
        let (k, _) = face_load(&[loaded(1, f)], 30, b, f);
        assert!((k - 10.0).abs() < 1e-9, "{k}");
    }
}
