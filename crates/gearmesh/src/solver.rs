//! The equilibrium of the contacts at one mesh position (docs/model.md §8, Eqs. 10–16).
//!
//! Unknowns: the contact forces F_i ≥ 0 and the loaded transmission error δ. For a loaded
//! contact F_i c_i + Σ_{j≠i} C_ij F_j + δ_h,i(F_i) + e_i = δ; an open contact (F_i = 0) has a gap
//! e_i + Σ_j C_ij F_j ≥ δ; Σ F_i = F. Any number of contacts: the compliance matrix is n × n.
//! One contact is a closed form, two a bracketed one-dimensional Newton solve; more use an active
//! set around a damped Newton method whose unknowns are the contact deflections z_i = δ_h,i(F_i)
//! (so an infinite slope of the law at F = 0 never enters the Jacobian: ∂(residual)/∂z_i ≥ 1).
//! Two [`Strategy`]s change the active set (docs/model.md §18, §22.3): one contact at a time with
//! an exhaustive search over the sets as a safeguard for small n (the unsliced mesh), or the
//! primal–dual active-set method of Hintermüller, Ito & Kunisch (SIAM J. Optim. 13 (2002)
//! 865–888) for the tens of contacts of a sliced face. Both share the validation, the
//! equalities' Newton solve, the violation check and the finish step.
//!
//! The contact law enters only through [`ContactLaw`]: the solver has no special cases of it.

use smallvec::SmallVec;

use crate::numerics::chains::{ChainCoupling, ChainFactors};
use crate::numerics::dense::{dot_from, solve_flat, BorderedBlocks, Lu};
use crate::stiffness::hertz::ContactLaw;

/// Contacts stored inline (no allocation) before a small vector spills to the heap: four tooth
/// pairs (contact ratio < 4; a position's data is copied a few times, so inline space is kept
/// to what real spur meshes use).
pub const INLINE_CONTACTS: usize = 4;

/// A per-contact vector, inline up to [`INLINE_CONTACTS`].
pub type ContactVec<T> = SmallVec<[T; INLINE_CONTACTS]>;

/// A [`ContactVec`] of the first `len` (≤ 2) of `values`, written inline in one go.
#[inline]
fn inline<T: Copy + Default>(values: [T; 2], len: usize) -> ContactVec<T> {
    const { assert!(INLINE_CONTACTS >= 2) };
    let mut buf = [T::default(); INLINE_CONTACTS];
    buf[..2].copy_from_slice(&values);
    ContactVec::from_buf_and_len(buf, len)
}

/// n zeros, inline up to 64 (from a zeroed buffer: no element-wise pushes).
#[inline]
fn zeros(n: usize) -> SmallVec<[f64; 64]> {
    if n <= 64 {
        SmallVec::from_buf_and_len([0.0; 64], n)
    } else {
        SmallVec::from_vec(vec![0.0; n])
    }
}

/// A row-major matrix over contacts, inline up to [`INLINE_CONTACTS`]² entries.
type Matrix = SmallVec<[f64; (INLINE_CONTACTS + 1) * (INLINE_CONTACTS + 1)]>;

/// Relative tolerance of the solve: max |displacement residual| ≤ TOL · (F · max c_i + |δ|)
/// and |Σ F_i − F| ≤ TOL · F. 1e-12 is ~10⁴ ulps: tight enough to be exact for any output
/// digit, loose enough to be reached from every start in double precision.
pub const SOLVE_TOLERANCE: f64 = 1e-12;

/// The residual the chord steps of [`Jacobian::Frozen`] reach, as a fraction of the tolerance.
pub const CHORD_MARGIN: f64 = 0.01;

/// How the active set changes with more than two contacts (docs/model.md §18, §22.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Strategy {
    /// The single worst violation changes per step; the equalities' line search accepts a step
    /// when the largest scaled residual falls; every active set is tried as a safeguard up to
    /// [`SolverOptions::exhaustive_limit`] contacts. For the few contacts of an unsliced mesh.
    #[default]
    SingleChange,
    /// Primal–dual active set (Hintermüller, Ito & Kunisch 2002): every contact with a negative
    /// force leaves and every open contact that overlaps enters at once, the single worst change
    /// when a set repeats; Armijo line search on the sum of squared scaled residuals, for which
    /// Newton's direction is a descent direction (Nocedal & Wright, *Numerical Optimization*,
    /// 2nd ed., §11.2). For the tens of contacts of a sliced face, where one change at a time
    /// and a max-norm line search stall.
    PrimalDual,
}

/// How the Newton steps of one active set are solved (docs/model.md §22.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Jacobian {
    /// The Jacobian at every iterate, factored anew each step (quadratic convergence).
    #[default]
    Exact,
    /// The chord (simplified Newton) method: the bordered matrix [C + E₀, −1; 1ᵀ, 0] with
    /// E₀ = diag(dδ_h/dF) at the start forces is factored once per active set; its first solve
    /// is the tangent start (Newton's step in the forces from the start), every later step
    /// Δz = E₀ y with [C + E₀, −1; 1ᵀ, 0] y = −r (linear convergence, rate ≈ the change of
    /// dδ_h/dF over the iteration relative to the compliance; Kelley, *Solving Nonlinear
    /// Equations with Newton's Method*, SIAM 2003). The matrix is factored as its block lower
    /// triangle over the tooth pairs ([`BorderedBlocks`], docs/model.md §22.3). A step that the
    /// line search rejects or that reduces the residual less than fourfold refactors at the
    /// current forces (block-wise, then whole), then falls back to the exact Jacobian. The
    /// steps go on to [`CHORD_MARGIN`] × the tolerance. With the chain structure of a sliced
    /// face ([`Problem::structure`]) the blocks are the tooth pairs, factored on their chains
    /// ([`ChainCoupling::factor`], O(n) each), and the steps are Anderson-accelerated (depth
    /// 5, Walker & Ni, SIAM J. Numer. Anal. 49 (2011) 1715–1735; docs/model.md §22.3).
    Frozen,
}

/// Limits of the equilibrium solve (named, with the defaults the engine uses).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverOptions {
    /// How the active set changes with more than two contacts.
    pub strategy: Strategy,
    /// How the Newton steps of one active set are solved.
    pub jacobian: Jacobian,
    /// Scaled residual to reach ([`SOLVE_TOLERANCE`]).
    pub tolerance: f64,
    /// Newton iterations per active set (100: the damped Newton converges quadratically in
    /// 3–8 steps from the secant start; 100 only bounds a pathological case).
    pub max_newton_iterations: u32,
    /// Bracketed Newton/bisection steps of the two-contact closed form (200 > the 64 bisections
    /// that exhaust double precision).
    pub max_bracket_iterations: u32,
    /// Active-set changes before the exhaustive safeguard: this many per contact, plus four.
    pub active_set_changes_per_contact: u32,
    /// Largest number of contacts for which every active set is tried as a safeguard (2ⁿ sets).
    pub exhaustive_limit: usize,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            strategy: Strategy::SingleChange,
            jacobian: Jacobian::Exact,
            tolerance: SOLVE_TOLERANCE,
            max_newton_iterations: 100,
            max_bracket_iterations: 200,
            active_set_changes_per_contact: 4,
            exhaustive_limit: 12,
        }
    }
}

/// How the solver reached its answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// One contact: F_1 = F, no iteration.
    #[default]
    SingleContact,
    /// Two contacts: one of them open (decided at the bracket ends), no iteration.
    TwoContactsOneOpen,
    /// Two contacts: the bracketed Newton iteration reached the tolerance.
    TwoContactsConverged,
    /// The active-set Newton method reached the tolerance with complementarity satisfied.
    ActiveSetConverged,
    /// The exhaustive search over active sets found the solution.
    ExhaustiveSearch,
}

/// The equilibrium problem at one position: borrowed per-contact data (no allocation).
#[derive(Debug, Clone, Copy)]
pub struct Problem<'a, L: ContactLaw> {
    /// Linear compliance of each contact c_i: tooth (bending, shear, axial) and fillet of both
    /// gears (m/N).
    pub compliance: &'a [f64],
    /// Coupling compliances C_ij, row-major n × n (`coupling[i * n + j]`): displacement at
    /// contact i due to a unit force on contact j (m/N); the diagonal is unused.
    pub coupling: &'a [f64],
    /// Deviation (unloaded gap) of each contact e_i (m).
    pub deviation: &'a [f64],
    /// The contact law of each contact.
    pub laws: &'a [L],
    /// Transmitted force F (N), > 0.
    pub force: f64,
    /// The chain structure of `coupling` when the contacts are the slices of a sliced face with
    /// coupled slices (docs/model.md §22.4): C F, the gaps and the chord matrix then go through
    /// it in O(n) ([`ChainCoupling`]) instead of the dense rows, and `compliance` must be its
    /// diagonal. `coupling` may then be empty: the steps that need the dense C (the exact
    /// Jacobian, the whole chord matrix, the two-contact closed form) are left out, and a
    /// solve that does not converge without them is repeated once with C from
    /// [`ChainCoupling::dense`].
    pub structure: Option<&'a ChainCoupling>,
}

/// Why the solver could not return an answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// No active set satisfied the complementarity conditions to tolerance.
    #[error(
        "the tooth-pair equilibrium did not converge (best residual {residual:.3e} after {iterations} Newton iterations)"
    )]
    NotConverged {
        /// Best scaled residual reached.
        residual: f64,
        /// Newton iterations spent.
        iterations: u32,
    },
    /// The problem itself is malformed (no contacts, non-positive force, non-finite data).
    #[error("invalid equilibrium problem: {0}")]
    Invalid(&'static str),
}

/// The solver's outcome: forces, δ_LSTE, which contacts carry load, and what it did.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// F_i (N); 0 for open contacts.
    pub forces: ContactVec<f64>,
    /// Loaded static transmission error δ_LSTE (m).
    pub lste: f64,
    /// Contact deflection δ_h,i(F_i) of each contact (m), as the solve evaluated it at the final
    /// forces (0 for open contacts): equal to the law's `deflection(F_i)` to a few ulps, so the
    /// caller need not evaluate the law again.
    pub deflections: ContactVec<f64>,
    /// Which contacts carry load.
    pub loaded: ContactVec<bool>,
    /// Newton iterations, all active sets together.
    pub newton_iterations: u32,
    /// Active sets tried.
    pub active_sets_tried: u32,
    /// Final scaled residual (see [`SOLVE_TOLERANCE`]).
    pub residual: f64,
    /// How the answer was reached.
    pub stop: StopReason,
}

impl Solution {
    /// Number of loaded contacts.
    pub fn loaded_count(&self) -> usize {
        self.loaded.iter().filter(|&&l| l).count()
    }
}

/// Equalities solved for one active set: forces (possibly negative), δ, iterations, residual.
struct Equalities {
    forces: ContactVec<f64>,
    lste: f64,
    iterations: u32,
    residual: f64,
}

impl<'a, L: ContactLaw> Problem<'a, L> {
    /// Number of contacts.
    pub fn len(&self) -> usize {
        self.compliance.len()
    }

    /// True without contacts.
    pub fn is_empty(&self) -> bool {
        self.compliance.is_empty()
    }

    #[inline]
    fn c(&self, i: usize, j: usize) -> f64 {
        self.coupling[i * self.len() + j]
    }

    /// True when the dense C is given (see [`Problem::structure`]).
    #[inline]
    fn has_dense(&self) -> bool {
        self.coupling.len() == self.len() * self.len()
    }

    /// δ_h,i(F) of every contact, each law evaluated once (neighbours with the same law share it).
    fn deflections_at_force(&self) -> ContactVec<f64> {
        let mut out: ContactVec<f64> = ContactVec::with_capacity(self.len());
        for (i, law) in self.laws.iter().enumerate() {
            let d = if i > 0 && self.laws[i - 1] == *law {
                out[i - 1]
            } else {
                law.deflection(self.force)
            };
            out.push(d);
        }
        out
    }

    /// The checks of the data; `rows`: no chain structure, the dense C required (a constant
    /// at the one- and two-contact call sites, whose checks are then the dense ones alone).
    #[inline]
    fn validate(&self, deflections: &[f64], rows: bool) -> Result<(), SolveError> {
        let n = self.len();
        if n == 0 {
            return Err(SolveError::Invalid("no contacts"));
        }
        if self.deviation.len() != n
            || self.laws.len() != n
            || !(self.has_dense() || !rows && self.coupling.is_empty())
        {
            return Err(SolveError::Invalid("per-contact data of different lengths"));
        }
        if !(self.force > 0.0 && self.force.is_finite()) {
            return Err(SolveError::Invalid("transmitted force must be positive"));
        }
        for i in 0..n {
            let c = self.compliance[i];
            if !(c.is_finite() && c >= 0.0 && self.deviation[i].is_finite()) {
                return Err(SolveError::Invalid(
                    "pair compliance or deviation not finite",
                ));
            }
            let d = deflections[i];
            if !(d.is_finite() && d > 0.0) {
                return Err(SolveError::Invalid("contact law"));
            }
            if rows {
                for j in 0..n {
                    if i != j && !self.c(i, j).is_finite() {
                        return Err(SolveError::Invalid("coupling compliance not finite"));
                    }
                }
            }
        }
        if !rows && self.structure.is_some_and(|c| !c.is_valid_for(n)) {
            return Err(SolveError::Invalid(
                "coupling structure not finite or not of these contacts",
            ));
        }
        Ok(())
    }

    /// Deflection scale used to make displacement residuals relative: F·max c_i + max δ_h,i(F).
    fn displacement_scale(&self, deflections: &[f64]) -> f64 {
        let mut s = 0.0_f64;
        for i in 0..self.len() {
            s = s.max(self.force * self.compliance[i] + deflections[i]);
        }
        s
    }

    /// Solves the complementarity problem at one position with the default options.
    pub fn solve(&self) -> Result<Solution, SolveError> {
        self.solve_with(&SolverOptions::default())
    }

    /// Solves the complementarity problem at one position.
    pub fn solve_with(&self, options: &SolverOptions) -> Result<Solution, SolveError> {
        match self.len() {
            0 => Err(SolveError::Invalid("no contacts")),
            // One and two contacts (every spur position): the law's deflections at F on the
            // stack, no per-contact vectors before the solution.
            1 if self.laws.len() == 1 && self.structure.is_none() => {
                let deflections = [self.laws[0].deflection(self.force)];
                self.validate(&deflections, true)?;
                Ok(self.solve_single(deflections[0]))
            }
            2 if self.laws.len() == 2 && self.structure.is_none() => {
                let (l1, l2) = (self.laws[0], self.laws[1]);
                let h1 = l1.deflection(self.force);
                let h2 = if l2 == l1 {
                    h1
                } else {
                    l2.deflection(self.force)
                };
                let deflections = [h1, h2];
                self.validate(&deflections, true)?;
                // The closed form, else one change at a time (two contacts have four sets).
                match self.solve_two(options, &deflections) {
                    Some(sol) => Ok(sol),
                    None => self.general(
                        &SolverOptions {
                            strategy: Strategy::SingleChange,
                            ..*options
                        },
                        &deflections,
                    ),
                }
            }
            _ => {
                let deflections = self.deflections_at_force();
                self.validate(&deflections, self.structure.is_none())?;
                self.general(options, &deflections)
                    .or_else(|e| self.with_dense(e, options))
            }
        }
    }

    /// One contact: F_1 = F and δ = c F + δ_h(F) + e (no iteration).
    fn solve_single(&self, deflection: f64) -> Solution {
        let f = self.force;
        let lste = self.compliance[0] * f + deflection + self.deviation[0];
        Solution {
            forces: inline([f, 0.0], 1),
            lste,
            deflections: inline([deflection, 0.0], 1),
            loaded: inline([true, false], 1),
            newton_iterations: 0,
            active_sets_tried: 1,
            residual: 0.0,
            stop: StopReason::SingleContact,
        }
    }

    /// Two contacts, reduced to one unknown F_1 (F_2 = F − F_1): the difference of the two
    /// contacts' deflection-plus-gap g(F_1) = r_1 − r_2 is increasing when
    /// D = c_1 + c_2 − C_12 − C_21 > 0, so g(0) ≥ 0 means contact 1 is open, g(F) ≤ 0 contact 2
    /// is open, and otherwise the root is found by Newton's method safeguarded by bisection on the
    /// bracket. Returns None (the general solver takes over) when D ≤ 0 or the iteration stalls.
    fn solve_two(&self, options: &SolverOptions, deflections: &[f64]) -> Option<Solution> {
        let (c1, c2) = (self.compliance[0], self.compliance[1]);
        let (c12, c21) = (self.c(0, 1), self.c(1, 0));
        let (e1, e2) = (self.deviation[0], self.deviation[1]);
        let (l1, l2) = (self.laws[0], self.laws[1]);
        let f = self.force;
        let d = c1 + c2 - c12 - c21;
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let scale = self.displacement_scale(deflections);
        let r1 = |f1: f64, h1: f64| c1 * f1 + c12 * (f - f1) + h1 + e1;
        let r2 = |f1: f64, h2: f64| c2 * (f - f1) + c21 * f1 + h2 + e2;
        let (h1f, h2f) = (deflections[0], deflections[1]);
        let done = |forces: [f64; 2], h: [f64; 2], lste, it, residual, stop| Solution {
            forces: inline(forces, 2),
            lste,
            deflections: inline(h, 2),
            loaded: inline([forces[0] > 0.0, forces[1] > 0.0], 2),
            newton_iterations: it,
            active_sets_tried: 1,
            residual,
            stop,
        };
        if r1(0.0, 0.0) - r2(0.0, h2f) >= 0.0 {
            return Some(done(
                [0.0, f],
                [0.0, h2f],
                r2(0.0, h2f),
                0,
                0.0,
                StopReason::TwoContactsOneOpen,
            ));
        }
        if r1(f, h1f) - r2(f, 0.0) <= 0.0 {
            return Some(done(
                [f, 0.0],
                [h1f, 0.0],
                r1(f, h1f),
                0,
                0.0,
                StopReason::TwoContactsOneOpen,
            ));
        }
        // Start from the linear problem with the secant contact compliances at F/2.
        let s1 = l1.secant(0.5 * f);
        let s2 = if l2 == l1 { s1 } else { l2.secant(0.5 * f) };
        let mut f1 = ((c2 + s2 - c12) * f + e2 - e1) / (d + s1 + s2);
        let (mut lo, mut hi) = (0.0, f);
        if !(f1 > lo && f1 < hi) {
            f1 = 0.5 * f;
        }
        for it in 1..=options.max_bracket_iterations {
            let f2 = f - f1;
            let (h1, h2) = (l1.deflection(f1), l2.deflection(f2));
            let (a, b) = (r1(f1, h1), r2(f1, h2));
            let g = a - b;
            let residual = g.abs() / (scale + a.abs());
            if residual <= options.tolerance {
                return Some(done(
                    [f1, f2],
                    [h1, h2],
                    0.5 * (a + b),
                    it,
                    residual,
                    StopReason::TwoContactsConverged,
                ));
            }
            if g > 0.0 {
                hi = f1;
            } else {
                lo = f1;
            }
            let slope = d + l1.slope_with_deflection(f1, h1) + l2.slope_with_deflection(f2, h2);
            let next = f1 - g / slope;
            f1 = if next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo <= f64::EPSILON * f {
                break;
            }
        }
        None
    }

    /// Initial forces for the active set `idx`: the linear problem with the contact replaced by
    /// its secant compliance at the current share (exact for linear contact).
    fn secant_guess(&self, idx: &[usize], guess: &[f64]) -> ContactVec<f64> {
        let m = idx.len();
        if !self.has_dense() {
            return self.equal_shares(m);
        }
        let (mut a, mut b) = self.bordered(
            idx,
            |i, share| (self.laws[i].secant(share), -self.deviation[i]),
            guess,
        );
        if solve_flat(&mut a, &mut b, m + 1) {
            b
        } else {
            self.equal_shares(m)
        }
    }

    /// F/m on each of m contacts, δ = 0.
    fn equal_shares(&self, m: usize) -> ContactVec<f64> {
        let mut f: ContactVec<f64> = smallvec::smallvec![self.force / m as f64; m + 1];
        f[m] = 0.0;
        f
    }

    /// The bordered matrix [C + E, −1; 1ᵀ, 0] of the active set `idx` (row-major, (m + 1)²)
    /// and its right-hand side (b_k, F), with (E_k, b_k) = `diag(i, share)` at each contact's
    /// share of `guess` (at least F/m · 10⁻²).
    #[inline]
    fn bordered(
        &self,
        idx: &[usize],
        diag: impl Fn(usize, f64) -> (f64, f64),
        guess: &[f64],
    ) -> (Matrix, ContactVec<f64>) {
        let m = idx.len();
        let dim = m + 1;
        let mut a: Matrix = smallvec::smallvec![0.0; dim * dim];
        let mut b: ContactVec<f64> = smallvec::smallvec![0.0; dim];
        for (k, &i) in idx.iter().enumerate() {
            let share = guess[i].max(self.force / m as f64 * 1e-2);
            let (e, rhs) = diag(i, share);
            for (l, &j) in idx.iter().enumerate() {
                a[k * dim + l] = if k == l {
                    self.compliance[i] + e
                } else {
                    self.c(i, j)
                };
            }
            a[k * dim + m] = -1.0;
            a[m * dim + k] = 1.0;
            b[k] = rhs;
        }
        b[m] = self.force;
        (a, b)
    }

    /// The tangent start of [`Jacobian::Frozen`]: Newton's step in the forces from the shares
    /// of `guess`, (C + E₀) F − δ = −e − δ_h(F₀) + E₀ F₀ with E₀ = dδ_h/dF(F₀) (the secant start
    /// for a linear law), with the block lower-triangular chord matrix, and its factors.
    fn tangent_guess(&self, idx: &[usize], guess: &[f64]) -> Option<(ContactVec<f64>, Chord<'a>)> {
        let (chord, mut b) = self.chord(idx, guess, true)?;
        chord.solve(&mut b);
        Some((b, chord))
    }

    /// The chord matrix of the active set `idx` at the shares of `forces` (indexed by contact),
    /// factored whole or (`blocked`, with more than one run) as its block lower triangle, and
    /// the right-hand side of the tangent start there.
    fn chord(
        &self,
        idx: &[usize],
        forces: &[f64],
        blocked: bool,
    ) -> Option<(Chord<'a>, ContactVec<f64>)> {
        let m = idx.len();
        let tangent = |i: usize, share: f64| {
            let e = self.laws[i].slope(share);
            (
                e,
                -self.deviation[i] - self.laws[i].deflection(share) + e * share,
            )
        };
        if let (Some(c), true) = (self.structure, blocked) {
            // The chain structure: E and the right-hand side on every contact (0 off the set).
            let n = self.len();
            let mut active: SmallVec<[bool; 64]> = smallvec::smallvec![false; n];
            let mut all: SmallVec<[f64; 64]> = smallvec::smallvec![1.0; n];
            let (mut slopes, mut b): (ContactVec<f64>, ContactVec<f64>) = (
                ContactVec::with_capacity(m),
                ContactVec::with_capacity(m + 1),
            );
            for &i in idx {
                let (e, rhs) = tangent(i, forces[i].max(self.force / m as f64 * 1e-2));
                active[i] = true;
                all[i] = e;
                slopes.push(e);
                b.push(rhs);
            }
            b.push(self.force);
            let factors = c.factor(&active, &all)?;
            return Some((
                Chord {
                    factors: Factors::Chains(factors, idx.iter().copied().collect()),
                    slopes,
                },
                b,
            ));
        }
        if !self.has_dense() {
            return None;
        }
        let runs = if blocked {
            self.coupled_runs(idx)
        } else {
            ContactVec::new()
        };
        if runs.len() <= 1 {
            let (a, b) = self.bordered(idx, tangent, forces);
            let slopes = (0..m)
                .map(|k| a[k * (m + 1) + k] - self.compliance[idx[k]])
                .collect();
            let lu = Lu::new(a.into_vec(), m + 1)?;
            return Some((
                Chord {
                    factors: Factors::Whole(lu),
                    slopes,
                },
                b,
            ));
        }
        let (slopes, mut b): (ContactVec<f64>, ContactVec<f64>) = idx
            .iter()
            .map(|&i| tangent(i, forces[i].max(self.force / m as f64 * 1e-2)))
            .unzip();
        b.push(self.force);
        let entry = |k: usize, l: usize| {
            if k == l {
                self.compliance[idx[k]] + slopes[k]
            } else {
                self.c(idx[k], idx[l])
            }
        };
        let blocks = BorderedBlocks::new(entry, m, &runs)?;
        Some((
            Chord {
                factors: Factors::Blocks(blocks),
                slopes,
            },
            b,
        ))
    }

    /// The runs of the active set `idx` whose neighbours are strongly coupled,
    /// |C_kl| ≥ 0.3 √(c_k c_l) (the slices of one tooth pair under the Pasternak coupling; a
    /// sliced mesh lists a tooth pair's slices together): the first index of each run. The
    /// block chord matrix keeps the coupling within runs (a tooth pair) and that of each run
    /// on the later ones, and leaves out the weaker coupling of a run on the earlier ones (the
    /// gear bodies', block Gauss–Seidel).
    fn coupled_runs(&self, idx: &[usize]) -> ContactVec<usize> {
        let mut starts: ContactVec<usize> = ContactVec::new();
        starts.push(0);
        for k in 1..idx.len() {
            let (i, j) = (idx[k - 1], idx[k]);
            let strong = 0.3 * (self.compliance[i] * self.compliance[j]).sqrt();
            if self.c(i, j).abs() < strong || self.c(j, i).abs() < strong {
                starts.push(k);
            }
        }
        starts
    }

    /// The chord matrix (`blocked` or whole) at the forces `f` of the active set `idx` (`f[k]`
    /// on contact idx[k]).
    fn chord_at(&self, idx: &[usize], f: &[f64], blocked: bool) -> Option<Chord<'a>> {
        let mut all: SmallVec<[f64; 64]> = smallvec::smallvec![0.0; self.len()];
        for (k, &i) in idx.iter().enumerate() {
            all[i] = f[k];
        }
        self.chord(idx, &all, blocked).map(|(c, _)| c)
    }

    /// Residuals, forces, dF/dz, the largest scaled residual and the sum of squared scaled
    /// residuals at the deflections z (δ last).
    fn residuals(&self, idx: &[usize], z: &[f64], scale: f64) -> Residuals {
        let (m, n) = (idx.len(), self.len());
        let mut f: ContactVec<f64> = smallvec::smallvec![0.0; m];
        let mut df: ContactVec<f64> = smallvec::smallvec![0.0; m];
        // The forces on every contact (0 off the set): the coupling sum runs over whole rows.
        let mut all = zeros(n);
        for (k, &i) in idx.iter().enumerate() {
            (f[k], df[k]) = self.laws[i].force(z[k]);
            all[i] = f[k];
        }
        let mut r: ContactVec<f64> = smallvec::smallvec![0.0; m + 1];
        let (mut max, mut squares) = (0.0_f64, 0.0);
        let mut total = 0.0;
        let dscale = scale + z[m].abs();
        // With the chain structure, C F on every contact in O(n) (the diagonal included).
        let mut moved = SmallVec::new();
        if let Some(c) = self.structure {
            moved = zeros(n);
            c.apply(&all, &mut moved);
        }
        for (k, &i) in idx.iter().enumerate() {
            let v = if self.structure.is_some() {
                moved[i] + z[k] + self.deviation[i] - z[m]
            } else {
                let row = &self.coupling[i * n..i * n + n];
                let v = self.compliance[i] * f[k] + z[k] + self.deviation[i] - z[m];
                let v = dot_from(v, &row[..i], &all[..i]);
                dot_from(v, &row[i + 1..], &all[i + 1..])
            };
            r[k] = v;
            max = max.max(v.abs() / dscale);
            squares += (v / dscale).powi(2);
            total += f[k];
        }
        r[m] = total - self.force;
        max = max.max(r[m].abs() / self.force);
        squares += (r[m] / self.force).powi(2);
        Residuals {
            r,
            f,
            df,
            max,
            squares,
        }
    }

    /// Newton's step at `at` with the exact Jacobian [C D + I, −1; dFᵀ, 0] (D = diag dF/dz);
    /// None when it is singular.
    #[inline]
    fn newton_step(&self, idx: &[usize], at: &Residuals) -> Option<ContactVec<f64>> {
        let m = idx.len();
        if !self.has_dense() {
            return None;
        }
        let dim = m + 1;
        let mut jac: Matrix = smallvec::smallvec![0.0; dim * dim];
        for (k, &i) in idx.iter().enumerate() {
            for (l, &j) in idx.iter().enumerate() {
                jac[k * dim + l] = if k == l {
                    self.compliance[i] * at.df[l] + 1.0
                } else {
                    self.c(i, j) * at.df[l]
                };
            }
            jac[k * dim + m] = -1.0;
            jac[m * dim + k] = at.df[k];
        }
        let mut step: ContactVec<f64> = at.r.iter().map(|v| -v).collect();
        solve_flat(&mut jac, &mut step, dim).then_some(step)
    }

    /// The line search of `strategy` along `step` from z (Armijo on the largest or on the
    /// squared scaled residuals, halving up to 60 times, any point within `target` accepted);
    /// the accepted point, if any.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn line_search(
        &self,
        idx: &[usize],
        z: &[f64],
        at: &Residuals,
        step: &[f64],
        scale: f64,
        options: &SolverOptions,
        target: f64,
    ) -> Option<(ContactVec<f64>, Residuals)> {
        let mut t = 1.0;
        for _ in 0..60 {
            let trial: ContactVec<f64> = z.iter().zip(step).map(|(zk, sk)| zk + t * sk).collect();
            let next = self.residuals(idx, &trial, scale);
            let descent = match options.strategy {
                Strategy::SingleChange => {
                    next.max.is_finite() && next.max < at.max * (1.0 - 1e-4 * t)
                }
                Strategy::PrimalDual => {
                    next.squares.is_finite() && next.squares <= at.squares * (1.0 - 2e-4 * t)
                }
            };
            if descent || (next.squares.is_finite() && next.max <= target) {
                return Some((trial, next));
            }
            t *= 0.5;
        }
        None
    }

    /// Solves the equalities of the active set `set` (loaded contacts) by damped Newton in the
    /// contact deflections z_i, starting from the secant-linear solution seeded by `f0` (the
    /// tangent start and chord steps with [`Jacobian::Frozen`]); the line search of `strategy`.
    fn solve_equalities(
        &self,
        set: &[bool],
        f0: &[f64],
        scale: f64,
        options: &SolverOptions,
    ) -> Option<Equalities> {
        let idx: ContactVec<usize> = (0..self.len()).filter(|&i| set[i]).collect();
        let m = idx.len();
        if m == 0 {
            return None;
        }
        // Unknowns: z_k (k < m) and δ (index m).
        let (guess, mut chord) = match options.jacobian {
            Jacobian::Exact => (self.secant_guess(&idx, f0), None),
            Jacobian::Frozen => match self.tangent_guess(&idx, f0) {
                Some((g, c)) => (g, Some(c)),
                None => (self.equal_shares(m), None),
            },
        };
        let mut z: ContactVec<f64> = smallvec::smallvec![0.0; m + 1];
        for (k, &i) in idx.iter().enumerate() {
            let fk = guess[k];
            z[k] = self.laws[i].deflection(fk.abs()).copysign(fk);
        }
        z[m] = guess[m];
        let mut at = self.residuals(&idx, &z, scale);
        let (mut iterations, mut refactored) = (0, 0);
        // The chord converges linearly and would stop just below the tolerance, where Newton's
        // last step lands far below it: it goes two digits further (CHORD_MARGIN).
        let target = match options.jacobian {
            Jacobian::Exact => options.tolerance,
            Jacobian::Frozen => options.tolerance * CHORD_MARGIN,
        };
        // The chord on the chain structure is accelerated (Anderson): its block Gauss–Seidel
        // matrix leaves out the earlier pairs' coupling from the later ones, a linear rate of
        // ≈ 10 per step that the acceleration turns into GMRES's.
        let mut anderson = Anderson::default();
        let mut plain = None;
        while at.max > target && iterations < options.max_newton_iterations {
            iterations += 1;
            let step = match &chord {
                Some(
                    c @ Chord {
                        factors: Factors::Chains(..),
                        ..
                    },
                ) => {
                    let step = c.step(&at.r);
                    match anderson.step(&z, &step) {
                        Some(fast) => {
                            plain = Some(step);
                            fast
                        }
                        None => step,
                    }
                }
                Some(c) => c.step(&at.r),
                None => match self.newton_step(&idx, &at) {
                    Some(step) => step,
                    // The exact Jacobian needs the dense C.
                    None if !self.has_dense() => break,
                    None => {
                        // Singular Jacobian (every z at 0): nudge the z up and retry.
                        for (k, &i) in idx.iter().enumerate() {
                            let nudge = self.laws[i].deflection(self.force / m as f64) * 1e-3;
                            z[k] = z[k].abs().max(nudge);
                        }
                        at = self.residuals(&idx, &z, scale);
                        continue;
                    }
                },
            };
            let before = at.max;
            let mut next = self.line_search(&idx, &z, &at, &step, scale, options, target);
            if let (None, Some(step)) = (&next, plain.take()) {
                // The accelerated step failed: the chord's own, and a fresh history.
                anderson = Anderson::default();
                next = self.line_search(&idx, &z, &at, &step, scale, options, target);
            }
            let accepted = match next {
                Some(next) => {
                    (z, at) = next;
                    true
                }
                None if chord.is_none() => break,
                None => false,
            };
            // A chord step rejected or slow (gaining less than 4×, the first from the start
            // nothing): the chord matrix at the current forces, block-wise, then whole, then
            // the exact Jacobian.
            let slow = at.max
                > if iterations == 1 {
                    before
                } else {
                    0.25 * before
                };
            if chord.is_some() && (!accepted || slow) {
                refactored += 1;
                anderson = Anderson::default();
                chord = (refactored <= 2)
                    .then(|| self.chord_at(&idx, &at.f, refactored == 1))
                    .flatten();
            }
        }
        let mut forces: ContactVec<f64> = smallvec::smallvec![0.0; self.len()];
        for (k, &i) in idx.iter().enumerate() {
            forces[i] = at.f[k];
        }
        Some(Equalities {
            forces,
            lste: z[m],
            iterations,
            residual: at.max,
        })
    }

    /// Checks the complementarity conditions of a candidate: loaded forces ≥ 0, open gaps ≥ δ.
    /// Returns the worst violation (scaled), or None when they hold; with `flip`, every violated
    /// contact is toggled in it (the primal–dual step).
    fn violation(
        &self,
        scale: f64,
        set: &[bool],
        eq: &Equalities,
        tolerance: f64,
        mut flip: Option<&mut [bool]>,
    ) -> Option<(usize, f64)> {
        let scale = scale + eq.lste.abs();
        let mut worst: Option<(usize, f64)> = None;
        // With the chain structure, C F once for every gap (an open contact carries nothing, so
        // the diagonal adds nothing).
        let mut moved = SmallVec::new();
        match self.structure {
            // No open contact, no gap to check.
            Some(c) if set.iter().any(|&s| !s) => {
                moved = zeros(self.len());
                c.apply(&eq.forces, &mut moved);
            }
            _ => {}
        }
        for i in 0..self.len() {
            let v = if set[i] {
                -eq.forces[i] / self.force
            } else if self.structure.is_some() {
                (eq.lste - (self.deviation[i] + moved[i])) / scale
            } else {
                let mut gap = self.deviation[i];
                for j in 0..self.len() {
                    if j != i {
                        gap += self.c(i, j) * eq.forces[j];
                    }
                }
                (eq.lste - gap) / scale
            };
            if v > tolerance {
                if let Some(next) = flip.as_deref_mut() {
                    next[i] = !set[i];
                }
                if worst.is_none_or(|(_, w)| v > w) {
                    worst = Some((i, v));
                }
            }
        }
        worst
    }

    /// Any number of contacts with the default options.
    pub fn solve_general(&self) -> Result<Solution, SolveError> {
        self.solve_general_with(&SolverOptions::default())
    }

    /// Any number of contacts, by the active-set strategy of `options` (no closed forms).
    pub fn solve_general_with(&self, options: &SolverOptions) -> Result<Solution, SolveError> {
        if self.is_empty() {
            return Err(SolveError::Invalid("no contacts"));
        }
        let deflections = self.deflections_at_force();
        self.validate(&deflections, self.structure.is_none())?;
        self.general(options, &deflections)
            .or_else(|e| self.with_dense(e, options))
    }

    /// After a solve on the chain structure alone that did not converge: the same with the
    /// dense C from the chains beside them, for the steps that need it (the whole chord matrix,
    /// the exact Jacobian); `error` otherwise.
    #[cold]
    fn with_dense(
        &self,
        error: SolveError,
        options: &SolverOptions,
    ) -> Result<Solution, SolveError> {
        match (&error, self.structure) {
            (SolveError::NotConverged { .. }, Some(c)) if !self.has_dense() && !c.is_empty() => {
                let dense = c.dense();
                Problem {
                    coupling: &dense,
                    ..*self
                }
                .solve_with(options)
            }
            _ => Err(error),
        }
    }

    /// The first active set: contacts whose deviation is within reach of the load (a generous
    /// estimate, twice the deflection scale), each with an equal share of F.
    fn start(&self, scale: f64) -> (ContactVec<bool>, ContactVec<f64>, f64) {
        let emin = self.deviation.iter().fold(f64::INFINITY, |m, &e| m.min(e));
        let set: ContactVec<bool> = self
            .deviation
            .iter()
            .map(|&e| e - emin <= 2.0 * scale)
            .collect();
        let count = set.iter().filter(|&&s| s).count().max(1) as f64;
        let f0 = set
            .iter()
            .map(|&s| if s { self.force / count } else { 0.0 })
            .collect();
        (set, f0, count)
    }

    fn general(
        &self,
        options: &SolverOptions,
        deflections: &[f64],
    ) -> Result<Solution, SolveError> {
        let scale = self.displacement_scale(deflections);
        let mut account = Account::default();
        let found = match options.strategy {
            Strategy::SingleChange => self
                .single_change(options, scale, &mut account)
                .or_else(|| self.exhaustive(options, scale, &mut account)),
            Strategy::PrimalDual => self.primal_dual(options, scale, &mut account),
        };
        found.ok_or(SolveError::NotConverged {
            residual: account.best,
            iterations: account.iterations,
        })
    }

    /// One change at a time: the worst violation enters or leaves.
    fn single_change(
        &self,
        options: &SolverOptions,
        scale: f64,
        account: &mut Account,
    ) -> Option<Solution> {
        let n = self.len();
        let (mut set, mut f0, _) = self.start(scale);
        let changes = options.active_set_changes_per_contact as usize * n + 4;
        for _ in 0..changes {
            let eq = account.try_set(self.solve_equalities(&set, &f0, scale, options))?;
            if eq.residual > options.tolerance {
                return None;
            }
            let Some((i, _)) = self.violation(scale, &set, &eq, options.tolerance, None) else {
                return Some(self.finish(&set, eq, account, StopReason::ActiveSetConverged));
            };
            set[i] = !set[i];
            if !set.iter().any(|&s| s) {
                return None;
            }
            f0 = eq.forces;
            for k in 0..n {
                if set[k] && f0[k] <= 0.0 {
                    f0[k] = self.force * 1e-3;
                }
            }
        }
        None
    }

    /// The safeguard: every non-empty active set, smallest mask first, up to
    /// [`SolverOptions::exhaustive_limit`] contacts.
    fn exhaustive(
        &self,
        options: &SolverOptions,
        scale: f64,
        account: &mut Account,
    ) -> Option<Solution> {
        let n = self.len();
        if n > options.exhaustive_limit {
            return None;
        }
        for mask in 1u64..(1 << n) {
            let s: ContactVec<bool> = (0..n).map(|i| mask & (1 << i) != 0).collect();
            let c = s.iter().filter(|&&x| x).count() as f64;
            let start: ContactVec<f64> = s
                .iter()
                .map(|&x| if x { self.force / c } else { 0.0 })
                .collect();
            let Some(eq) = account.try_set(self.solve_equalities(&s, &start, scale, options))
            else {
                continue;
            };
            if eq.residual <= options.tolerance
                && self
                    .violation(scale, &s, &eq, options.tolerance, None)
                    .is_none()
            {
                return Some(self.finish(&s, eq, account, StopReason::ExhaustiveSearch));
            }
        }
        None
    }

    /// The primal–dual active-set method: every violation changes at once, the single worst
    /// change when the next set was visited before.
    fn primal_dual(
        &self,
        options: &SolverOptions,
        scale: f64,
        account: &mut Account,
    ) -> Option<Solution> {
        let n = self.len();
        let (mut set, mut f0, count) = self.start(scale);
        let mut visited: Vec<ContactVec<bool>> = Vec::new();
        for _ in 0..(options.active_set_changes_per_contact as usize * n + 4) {
            visited.push(set.clone());
            let eq = account.try_set(self.solve_equalities(&set, &f0, scale, options))?;
            if eq.residual > options.tolerance {
                return None;
            }
            let mut next = set.clone();
            let Some((w, _)) = self.violation(scale, &set, &eq, options.tolerance, Some(&mut next))
            else {
                return Some(self.finish(&set, eq, account, StopReason::ActiveSetConverged));
            };
            if !next.iter().any(|&s| s) || visited.contains(&next) {
                next = set.clone();
                next[w] = !next[w];
            }
            if !next.iter().any(|&s| s) {
                return None;
            }
            f0 = eq.forces;
            for i in 0..n {
                if next[i] && f0[i] <= 0.0 {
                    f0[i] = self.force * 1e-3 / count;
                }
            }
            set = next;
        }
        None
    }

    /// The solution of a converged active set: loaded forces within tolerance of zero clamped,
    /// each contact's deflection at its force, the account of the search.
    fn finish(
        &self,
        set: &[bool],
        eq: Equalities,
        account: &Account,
        stop: StopReason,
    ) -> Solution {
        let forces: ContactVec<f64> = (0..self.len())
            .map(|i| if set[i] { eq.forces[i].max(0.0) } else { 0.0 })
            .collect();
        let loaded = (0..self.len()).map(|i| set[i] && forces[i] > 0.0).collect();
        let deflections = forces
            .iter()
            .zip(self.laws)
            .map(|(&f, law)| law.deflection(f))
            .collect();
        Solution {
            forces,
            lste: eq.lste,
            deflections,
            loaded,
            newton_iterations: account.iterations,
            active_sets_tried: account.tried,
            residual: eq.residual,
            stop,
        }
    }
}

/// The residuals of the equalities of one active set at z (see [`Problem::residuals`]).
struct Residuals {
    r: ContactVec<f64>,
    f: ContactVec<f64>,
    df: ContactVec<f64>,
    max: f64,
    squares: f64,
}

/// The factored bordered matrix of [`Jacobian::Frozen`] and its E₀ = dδ_h/dF at the start.
struct Chord<'c> {
    factors: Factors<'c>,
    slopes: ContactVec<f64>,
}

/// The factors of a chord matrix: the whole bordered matrix, or its block lower triangle (the
/// blocks the runs of strongly coupled contacts, [`Problem::coupled_runs`]) with the border.
enum Factors<'c> {
    Whole(Lu),
    Blocks(BorderedBlocks),
    /// The chain structure's factors over every contact, and the active contacts.
    Chains(ChainFactors<'c>, ContactVec<usize>),
}

impl Chord<'_> {
    /// Solves the chord matrix's system in place.
    fn solve(&self, b: &mut [f64]) {
        match &self.factors {
            Factors::Whole(lu) => lu.solve(b),
            Factors::Blocks(blocks) => blocks.solve(b),
            Factors::Chains(factors, idx) => {
                let n = factors.len();
                let mut all: SmallVec<[f64; 64]> = smallvec::smallvec![0.0; n + 1];
                for (k, &i) in idx.iter().enumerate() {
                    all[i] = b[k];
                }
                all[n] = b[idx.len()];
                factors.solve(&mut all);
                for (k, &i) in idx.iter().enumerate() {
                    b[k] = all[i];
                }
                b[idx.len()] = all[n];
            }
        }
    }

    /// The chord step at the residuals r: [C + E₀, −1; 1ᵀ, 0] y = −r, Δz_k = E₀_k y_k, Δδ = y_m.
    fn step(&self, r: &[f64]) -> ContactVec<f64> {
        let mut y: ContactVec<f64> = r.iter().map(|v| -v).collect();
        self.solve(&mut y);
        for (yk, e) in y.iter_mut().zip(&self.slopes) {
            *yk *= e;
        }
        y
    }
}

/// Depth of the Anderson acceleration of the chord: the last this many differences.
const ANDERSON_DEPTH: usize = 5;

/// Anderson acceleration (type II) of the fixed-point iteration z ← z + f(z), f the chord step
/// (D. G. Anderson, J. ACM 12 (1965) 547–560; H. F. Walker & P. Ni, SIAM J. Numer. Anal. 49
/// (2011) 1715–1735): with the differences ΔZ, ΔF of the last [`ANDERSON_DEPTH`] iterates and
/// their steps, γ = argmin ‖f_k − ΔF γ‖₂ (by the normal equations ΔFᵀΔF γ = ΔFᵀ f_k, the Gram
/// matrix kept from step to step) and the step f_k − (ΔZ + ΔF) γ. On a linear problem it is
/// GMRES preconditioned by the chord matrix (Walker & Ni, Theorem 2.2). Every step is checked by
/// the line search on the true residuals, a failed one replaced by the chord's own.
#[derive(Default)]
struct Anderson {
    /// z_{k−1} and f_{k−1}.
    last: Option<(ContactVec<f64>, ContactVec<f64>)>,
    /// Columns z_k − z_{k−1} and f_k − f_{k−1}, oldest first.
    dz: Vec<ContactVec<f64>>,
    df: Vec<ContactVec<f64>>,
    /// (ΔFᵀΔF)_ij of the columns.
    gram: [[f64; ANDERSON_DEPTH]; ANDERSON_DEPTH],
}

impl Anderson {
    /// Records the iterate z and its step f; the accelerated step, None without history or
    /// with a (numerically) singular ΔFᵀΔF.
    fn step(&mut self, z: &[f64], f: &[f64]) -> Option<ContactVec<f64>> {
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        if let Some((z0, f0)) = self.last.take() {
            if self.df.len() == ANDERSON_DEPTH {
                self.dz.remove(0);
                self.df.remove(0);
                for i in 1..ANDERSON_DEPTH {
                    for j in 1..ANDERSON_DEPTH {
                        self.gram[i - 1][j - 1] = self.gram[i][j];
                    }
                }
            }
            let col: ContactVec<f64> = f.iter().zip(&f0).map(|(a, b)| a - b).collect();
            let p = self.df.len();
            for (i, c) in self.df.iter().enumerate() {
                let g = dot(c, &col);
                (self.gram[i][p], self.gram[p][i]) = (g, g);
            }
            self.gram[p][p] = dot(&col, &col);
            self.dz
                .push(z.iter().zip(&z0).map(|(a, b)| a - b).collect());
            self.df.push(col);
        }
        self.last = Some((z.into(), f.into()));
        let p = self.df.len();
        if p == 0 {
            return None;
        }
        let mut a = [0.0; ANDERSON_DEPTH * ANDERSON_DEPTH];
        let mut gamma = [0.0; ANDERSON_DEPTH];
        for i in 0..p {
            a[i * p..i * p + p].copy_from_slice(&self.gram[i][..p]);
            gamma[i] = dot(&self.df[i], f);
        }
        if !solve_flat(&mut a[..p * p], &mut gamma[..p], p) {
            // Dependent columns: a fresh history from here.
            self.dz.clear();
            self.df.clear();
            return None;
        }
        let mut out: ContactVec<f64> = f.into();
        for (j, g) in gamma[..p].iter().enumerate() {
            for ((o, a), b) in out.iter_mut().zip(&self.dz[j]).zip(&self.df[j]) {
                *o -= g * (a + b);
            }
        }
        out.iter().all(|x| x.is_finite()).then_some(out)
    }
}

/// What an active-set search spent: Newton iterations, sets tried, best residual.
struct Account {
    iterations: u32,
    tried: u32,
    best: f64,
}

impl Default for Account {
    fn default() -> Self {
        Self {
            iterations: 0,
            tried: 0,
            best: f64::INFINITY,
        }
    }
}

impl Account {
    /// Counts one active set tried and its equalities' iterations and residual.
    fn try_set(&mut self, eq: Option<Equalities>) -> Option<Equalities> {
        self.tried += 1;
        let eq = eq?;
        self.iterations += eq.iterations;
        self.best = self.best.min(eq.residual);
        Some(eq)
    }
}
