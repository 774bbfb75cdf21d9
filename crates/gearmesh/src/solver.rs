//! The equilibrium of the tooth pairs in contact at one mesh position (MODEL.md §8, Eqs. 10–16).
//!
//! Unknowns: the pair forces F_i ≥ 0 and the loaded transmission error δ. For a loaded pair
//! F_i c_i + Σ_{j≠i} C_ij F_j + C_h F_i^κ + e_i = δ; an open pair (F_i = 0) has a gap
//! e_i + Σ_j C_ij F_j ≥ δ; Σ F_i = F. This small nonlinear complementarity problem is solved by an
//! active set around a damped Newton method whose unknowns are the contact deflections
//! z_i = C_h F_i^κ (so the infinite slope of F^0.9 at F = 0 never enters the Jacobian:
//! ∂(residual)/∂z_i ≥ 1), with an exhaustive search over the active sets as a safeguard.

use crate::numerics::dense::solve_in_place;

/// The largest number of tooth pairs in the theoretical contact zone that the engine handles
/// (contact ratio below 5).
pub const MAX_PAIRS: usize = 5;
const M1: usize = MAX_PAIRS + 1;

/// Relative tolerance of the solve: max |displacement residual| ≤ TOL · (F · max c_i + |δ|)
/// and |Σ F_i − F| ≤ TOL · F. 1e-12 is ~10⁴ ulps: tight enough to be exact for any output
/// digit, loose enough to be reached from every start in double precision.
pub const SOLVE_TOLERANCE: f64 = 1e-12;

/// The equilibrium problem at one position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Problem {
    /// Number of pairs in the theoretical zone.
    pub n: usize,
    /// Linear compliance of each pair c_i: tooth (bending, shear, axial) and fillet of both gears
    /// (m/N).
    pub compliance: [f64; MAX_PAIRS],
    /// Coupling compliances C_ij = 1/K_p,ij + 1/K_g,ij: displacement at pair i due to a unit force
    /// on pair j (m/N); the diagonal is unused.
    pub coupling: [[f64; MAX_PAIRS]; MAX_PAIRS],
    /// Deviation of each pair e_i = e_pi + e_gi (m).
    pub deviation: [f64; MAX_PAIRS],
    /// Contact law coefficient C_h.
    pub c_h: f64,
    /// Contact law exponent κ.
    pub kappa: f64,
    /// Transmitted force F = T0/R_bp (N), > 0.
    pub force: f64,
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
    /// The problem itself is malformed (no pairs, non-positive force, non-finite data).
    #[error("invalid equilibrium problem: {0}")]
    Invalid(&'static str),
}

/// The solver's outcome: forces, δ_LSTE, which pairs carry load, and what it did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// F_i (N); 0 for open pairs.
    pub forces: [f64; MAX_PAIRS],
    /// Loaded static transmission error δ_LSTE (m).
    pub lste: f64,
    /// Which pairs carry load.
    pub loaded: [bool; MAX_PAIRS],
    /// Newton iterations, all active sets together.
    pub newton_iterations: u32,
    /// Active sets tried.
    pub active_sets_tried: u32,
    /// Final scaled residual (see [`SOLVE_TOLERANCE`]).
    pub residual: f64,
}

impl Solution {
    /// Number of loaded pairs.
    pub fn loaded_count(&self) -> usize {
        self.loaded.iter().filter(|&&l| l).count()
    }
}

impl Problem {
    fn validate(&self) -> Result<(), SolveError> {
        if self.n == 0 || self.n > MAX_PAIRS {
            return Err(SolveError::Invalid("number of pairs outside 1..=MAX_PAIRS"));
        }
        if !(self.force > 0.0 && self.force.is_finite()) {
            return Err(SolveError::Invalid("transmitted force must be positive"));
        }
        if !(self.c_h > 0.0 && self.kappa > 0.0 && self.kappa <= 1.0) {
            return Err(SolveError::Invalid("contact law"));
        }
        for i in 0..self.n {
            let c = self.compliance[i];
            if !(c.is_finite() && c >= 0.0 && self.deviation[i].is_finite()) {
                return Err(SolveError::Invalid(
                    "pair compliance or deviation not finite",
                ));
            }
            for j in 0..self.n {
                if i != j && !self.coupling[i][j].is_finite() {
                    return Err(SolveError::Invalid("coupling compliance not finite"));
                }
            }
        }
        Ok(())
    }

    /// Deflection scale used to make displacement residuals relative: F·max c_i + C_h F^κ.
    fn displacement_scale(&self) -> f64 {
        let cmax = self.compliance[..self.n]
            .iter()
            .fold(0.0_f64, |m, &c| m.max(c));
        self.force * cmax + self.c_h * self.force.powf(self.kappa)
    }

    /// Force from a contact deflection z, odd-extended below zero: sign(z)(|z|/C_h)^(1/κ), and
    /// its derivative dF/dz. For κ = 0.9, a^(10/9) = a·∛∛a (two cube roots, cheaper than pow).
    #[inline]
    fn force_of(&self, z: f64) -> (f64, f64) {
        if self.kappa == 1.0 {
            return (z / self.c_h, 1.0 / self.c_h);
        }
        let a = z.abs() / self.c_h;
        if a == 0.0 {
            return (0.0, 0.0);
        }
        let (f, p) = if self.kappa == 0.9 {
            (a * a.cbrt().cbrt(), 10.0 / 9.0)
        } else {
            (a.powf(1.0 / self.kappa), 1.0 / self.kappa)
        };
        (f.copysign(z), p * f / a / self.c_h)
    }

    /// Initial forces for the active set `idx`: the linear problem with the contact replaced by
    /// its secant compliance at the mean share F/m (exact for linear contact).
    fn secant_guess(&self, idx: &[usize], guess: &[f64; MAX_PAIRS]) -> [f64; M1] {
        let m = idx.len();
        let mut a = [[0.0; M1]; M1];
        let mut b = [0.0; M1];
        for (k, &i) in idx.iter().enumerate() {
            let share = guess[i].max(self.force / m as f64 * 1e-2);
            let secant = self.c_h * share.powf(self.kappa - 1.0);
            for (l, &j) in idx.iter().enumerate() {
                a[k][l] = if k == l {
                    self.compliance[i] + secant
                } else {
                    self.coupling[i][j]
                };
            }
            a[k][m] = -1.0;
            a[m][k] = 1.0;
            b[k] = -self.deviation[i];
        }
        b[m] = self.force;
        if solve_in_place(&mut a, &mut b, m + 1) {
            b
        } else {
            let mut f = [0.0; M1];
            for k in 0..m {
                f[k] = self.force / m as f64;
            }
            f
        }
    }

    /// Solves the equalities of the active set `set` (loaded pairs) by damped Newton in the
    /// contact deflections z_i, starting from the secant-linear solution seeded by `f0`.
    /// Returns forces (possibly negative), δ, iterations and the scaled residual.
    fn solve_equalities(
        &self,
        set: &[bool; MAX_PAIRS],
        f0: &[f64; MAX_PAIRS],
        scale: f64,
    ) -> Option<([f64; MAX_PAIRS], f64, u32, f64)> {
        let mut idx_buf = [0usize; MAX_PAIRS];
        let mut m = 0;
        for i in (0..self.n).filter(|&i| set[i]) {
            idx_buf[m] = i;
            m += 1;
        }
        let idx = &idx_buf[..m];
        if m == 0 {
            return None;
        }
        // Unknowns: z_k (k < m) and δ (index m).
        let guess = self.secant_guess(idx, f0);
        let mut z = [0.0; M1];
        for k in 0..m {
            let f = guess[k];
            z[k] = (self.c_h * f.abs().powf(self.kappa)).copysign(f);
        }
        z[m] = guess[m];
        // Residuals r, forces f, derivatives df and the scaled norm at z.
        let eval = |z: &[f64; M1]| -> ([f64; M1], [f64; M1], [f64; M1], f64) {
            let mut f = [0.0; M1];
            let mut df = [0.0; M1];
            for k in 0..m {
                (f[k], df[k]) = self.force_of(z[k]);
            }
            let mut r = [0.0; M1];
            let mut norm = 0.0_f64;
            let mut total = 0.0;
            let dscale = scale + z[m].abs();
            for (k, &i) in idx.iter().enumerate() {
                let mut v = self.compliance[i] * f[k] + z[k] + self.deviation[i] - z[m];
                for (l, &j) in idx.iter().enumerate() {
                    if l != k {
                        v += self.coupling[i][j] * f[l];
                    }
                }
                r[k] = v;
                norm = norm.max(v.abs() / dscale);
                total += f[k];
            }
            r[m] = total - self.force;
            norm = norm.max(r[m].abs() / self.force);
            (r, f, df, norm)
        };
        let (mut r, mut f, mut df, mut norm) = eval(&z);
        let mut iterations = 0;
        while norm > SOLVE_TOLERANCE && iterations < 100 {
            iterations += 1;
            let mut jac = [[0.0; M1]; M1];
            for (k, &i) in idx.iter().enumerate() {
                for (l, &j) in idx.iter().enumerate() {
                    jac[k][l] = if k == l {
                        self.compliance[i] * df[l] + 1.0
                    } else {
                        self.coupling[i][j] * df[l]
                    };
                }
                jac[k][m] = -1.0;
                jac[m][k] = df[k];
            }
            let mut step = [0.0; M1];
            for k in 0..=m {
                step[k] = -r[k];
            }
            if !solve_in_place(&mut jac, &mut step, m + 1) {
                // Singular Jacobian (every z at 0): nudge the z up and retry.
                let nudge = self.c_h * (self.force / m as f64).powf(self.kappa) * 1e-3;
                for zk in z.iter_mut().take(m) {
                    *zk = zk.abs().max(nudge);
                }
                (r, f, df, norm) = eval(&z);
                continue;
            }
            let mut t = 1.0;
            let mut accepted = false;
            for _ in 0..60 {
                let mut trial = z;
                for k in 0..=m {
                    trial[k] += t * step[k];
                }
                let (rt, ft, dft, nt) = eval(&trial);
                if nt.is_finite() && (nt < norm * (1.0 - 1e-4 * t) || nt <= SOLVE_TOLERANCE) {
                    (z, r, f, df, norm) = (trial, rt, ft, dft, nt);
                    accepted = true;
                    break;
                }
                t *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        let mut forces = [0.0; MAX_PAIRS];
        for (k, &i) in idx.iter().enumerate() {
            forces[i] = f[k];
        }
        Some((forces, z[m], iterations, norm))
    }

    /// Checks the complementarity conditions of a candidate; returns the worst violation
    /// (scaled), or None when they hold: loaded forces ≥ 0, open gaps ≥ δ.
    fn violation(
        &self,
        scale: f64,
        set: &[bool; MAX_PAIRS],
        forces: &[f64; MAX_PAIRS],
        lste: f64,
    ) -> Option<(usize, f64)> {
        let scale = scale + lste.abs();
        let mut worst: Option<(usize, f64)> = None;
        for i in 0..self.n {
            let v = if set[i] {
                -forces[i] / self.force
            } else {
                let mut gap = self.deviation[i];
                for j in 0..self.n {
                    if j != i {
                        gap += self.coupling[i][j] * forces[j];
                    }
                }
                (lste - gap) / scale
            };
            if v > SOLVE_TOLERANCE && worst.is_none_or(|(_, w)| v > w) {
                worst = Some((i, v));
            }
        }
        worst
    }

    /// Solves the complementarity problem at one position.
    pub fn solve(&self) -> Result<Solution, SolveError> {
        self.validate()?;
        match self.n {
            1 => Ok(self.solve_single()),
            2 => match self.solve_two() {
                Some(sol) => Ok(sol),
                None => self.solve_general(),
            },
            _ => self.solve_general(),
        }
    }

    /// One pair in the zone: F_1 = F and δ = c F + C_h F^κ + e (no iteration).
    fn solve_single(&self) -> Solution {
        let f = self.force;
        let lste = self.compliance[0] * f + self.c_h * f.powf(self.kappa) + self.deviation[0];
        let mut forces = [0.0; MAX_PAIRS];
        forces[0] = f;
        let mut loaded = [false; MAX_PAIRS];
        loaded[0] = true;
        Solution {
            forces,
            lste,
            loaded,
            newton_iterations: 0,
            active_sets_tried: 1,
            residual: 0.0,
        }
    }

    /// Two pairs in the zone, reduced to one unknown F_1 (F_2 = F − F_1): the difference of the
    /// two pairs' deflection-plus-gap g(F_1) = r_1 − r_2 is increasing when
    /// D = c_1 + c_2 − C_12 − C_21 > 0, so g(0) ≥ 0 means pair 1 is open, g(F) ≤ 0 pair 2 is open,
    /// and otherwise the root is found by Newton's method safeguarded by bisection on the bracket.
    /// Returns None (the general solver takes over) when D ≤ 0 or the iteration stalls.
    fn solve_two(&self) -> Option<Solution> {
        let (c1, c2) = (self.compliance[0], self.compliance[1]);
        let (c12, c21) = (self.coupling[0][1], self.coupling[1][0]);
        let (e1, e2) = (self.deviation[0], self.deviation[1]);
        let (f, ch, kappa) = (self.force, self.c_h, self.kappa);
        let d = c1 + c2 - c12 - c21;
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let linear = kappa == 1.0;
        let pow = |x: f64| if linear { x } else { x.powf(kappa) };
        let f_kappa = pow(f);
        let scale = f * c1.max(c2) + ch * f_kappa;
        let r1 = |f1: f64, p1: f64| c1 * f1 + c12 * (f - f1) + ch * p1 + e1;
        let r2 = |f1: f64, p2: f64| c2 * (f - f1) + c21 * f1 + ch * p2 + e2;
        let mut forces = [0.0; MAX_PAIRS];
        let mut loaded = [false; MAX_PAIRS];
        let done = |forces: [f64; MAX_PAIRS], loaded, lste, it, residual| Solution {
            forces,
            lste,
            loaded,
            newton_iterations: it,
            active_sets_tried: 1,
            residual,
        };
        let g0 = r1(0.0, 0.0) - r2(0.0, f_kappa);
        if g0 >= 0.0 {
            forces[1] = f;
            loaded[1] = true;
            return Some(done(forces, loaded, r2(0.0, f_kappa), 0, 0.0));
        }
        let gf = r1(f, f_kappa) - r2(f, 0.0);
        if gf <= 0.0 {
            forces[0] = f;
            loaded[0] = true;
            return Some(done(forces, loaded, r1(f, f_kappa), 0, 0.0));
        }
        // Start from the linear problem with the secant contact compliance at F/2.
        let cs = if linear {
            ch
        } else {
            ch * (0.5 * f).powf(kappa - 1.0)
        };
        let mut f1 = ((c2 + cs - c12) * f + e2 - e1) / (d + 2.0 * cs);
        let (mut lo, mut hi) = (0.0, f);
        if !(f1 > lo && f1 < hi) {
            f1 = 0.5 * f;
        }
        for it in 1..=200 {
            let (p1, p2) = (pow(f1), pow(f - f1));
            let g = r1(f1, p1) - r2(f1, p2);
            let residual = g.abs() / (scale + r1(f1, p1).abs());
            if residual <= SOLVE_TOLERANCE {
                forces[0] = f1;
                forces[1] = f - f1;
                loaded[0] = f1 > 0.0;
                loaded[1] = f - f1 > 0.0;
                return Some(done(
                    forces,
                    loaded,
                    0.5 * (r1(f1, p1) + r2(f1, p2)),
                    it,
                    residual,
                ));
            }
            if g > 0.0 {
                hi = f1;
            } else {
                lo = f1;
            }
            let slope = if linear {
                d + 2.0 * ch
            } else {
                d + kappa * ch * (p1 / f1 + p2 / (f - f1))
            };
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

    /// Any number of pairs: active set around damped Newton, with an exhaustive search over the
    /// active sets as a safeguard.
    pub fn solve_general(&self) -> Result<Solution, SolveError> {
        self.validate()?;
        let n = self.n;
        // Start: pairs whose deviation is within reach of the load (a generous estimate).
        let emin = self.deviation[..n]
            .iter()
            .fold(f64::INFINITY, |m, &e| m.min(e));
        let scale = self.displacement_scale();
        let reach = 2.0 * scale;
        let mut set = [false; MAX_PAIRS];
        for i in 0..n {
            set[i] = self.deviation[i] - emin <= reach;
        }
        let mut f0 = [0.0; MAX_PAIRS];
        let count = set.iter().filter(|&&s| s).count().max(1) as f64;
        for i in 0..n {
            f0[i] = if set[i] { self.force / count } else { 0.0 };
        }
        let mut total_iter = 0;
        let mut tried = 0;
        let mut best = f64::INFINITY;
        for _ in 0..4 * n + 4 {
            tried += 1;
            let Some((forces, lste, it, norm)) = self.solve_equalities(&set, &f0, scale) else {
                break;
            };
            total_iter += it;
            best = best.min(norm);
            if norm > SOLVE_TOLERANCE {
                break;
            }
            match self.violation(scale, &set, &forces, lste) {
                None => return Ok(self.finish(set, forces, lste, total_iter, tried, norm)),
                Some((i, _)) => {
                    set[i] = !set[i];
                    if !set.iter().any(|&s| s) {
                        break;
                    }
                    f0 = forces;
                    for k in 0..n {
                        if set[k] && f0[k] <= 0.0 {
                            f0[k] = self.force * 1e-3;
                        }
                    }
                }
            }
        }
        // Safeguard: every non-empty active set, smallest first.
        for mask in 1u32..(1 << n) {
            let mut s = [false; MAX_PAIRS];
            for (i, si) in s.iter_mut().enumerate().take(n) {
                *si = mask & (1 << i) != 0;
            }
            let c = s.iter().filter(|&&x| x).count() as f64;
            let mut start = [0.0; MAX_PAIRS];
            for i in 0..n {
                start[i] = if s[i] { self.force / c } else { 0.0 };
            }
            tried += 1;
            if let Some((forces, lste, it, norm)) = self.solve_equalities(&s, &start, scale) {
                total_iter += it;
                best = best.min(norm);
                if norm <= SOLVE_TOLERANCE && self.violation(scale, &s, &forces, lste).is_none() {
                    return Ok(self.finish(s, forces, lste, total_iter, tried, norm));
                }
            }
        }
        Err(SolveError::NotConverged {
            residual: best,
            iterations: total_iter,
        })
    }

    fn finish(
        &self,
        set: [bool; MAX_PAIRS],
        mut forces: [f64; MAX_PAIRS],
        lste: f64,
        newton_iterations: u32,
        active_sets_tried: u32,
        residual: f64,
    ) -> Solution {
        // Within tolerance a loaded force may be a hair below zero: clamp it.
        let mut loaded = [false; MAX_PAIRS];
        for i in 0..self.n {
            forces[i] = if set[i] { forces[i].max(0.0) } else { 0.0 };
            loaded[i] = set[i] && forces[i] > 0.0;
        }
        Solution {
            forces,
            lste,
            loaded,
            newton_iterations,
            active_sets_tried,
            residual,
        }
    }
}
