//! The coupling of a sliced face applied in O(m) (docs/model.md §22.4): the compliance matrix C
//! of the contacts of a sliced mesh, kept as the tridiagonal stiffness of each tooth's chain of
//! slices instead of its dense inverse, and the chord (simplified Newton) matrix of the sliced
//! equilibrium factored in O(m) on the same structure.
//!
//! The slices j = 0 … n − 1 of the tooth of one side in tooth pair g form a chain of springs to
//! ground coupled by springs between neighbours: stiffness K = tridiag(−k_{j−1}, a_j, −k_j),
//! a_j = 1/c_j + k_{j−1} + k_j. The contacts of the pair (a subset of its slices, with levers
//! λ_c, the load-point lever of a tip corner, 1 on the path) see
//!
//! - within the pair: C_ab = λ_a λ_b (K_p⁻¹ + K_g⁻¹)_{j_a j_b};
//! - from the previous pair's contact b on slice j_b: λ_a λ_b Σ_s w⁻_{s,j_b} (T_s)_{j_a j_b},
//!   from the next pair's: λ_a λ_b Σ_s w⁺_{s,j_b} (T_s)_{j_a j_b}, with T_s = D_s⁻¹ K_s⁻¹ the
//!   row-normalised chain compliance (D_s = diag(K_s⁻¹ 1)) of the receiving tooth and w the
//!   gear-body coupling of slice j (docs/model.md §22.4).
//!
//! So C F needs, per pair and side, two tridiagonal solves (the pair's own forces, and the
//! neighbours' forces weighted by w), each O(n) by the Thomas algorithm with the pivots kept
//! (Golub & Van Loan, *Matrix Computations*, 4th ed., §4.3): O(m) against the dense O(m²).

/// A chain of n springs to ground coupled by springs between neighbours, its stiffness
/// K = tridiag(−k_{j−1}, a_j, −k_j) factored: pivots δ_0 = a_0, δ_j = a_j − k_{j−1}²/δ_{j−1}.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// a_j = 1/c_j + k_{j−1} + k_j.
    diag: Vec<f64>,
    /// k_j between slices j and j + 1 (n − 1).
    links: Vec<f64>,
    /// 1/δ_j.
    inv_pivot: Vec<f64>,
    /// k_j/δ_j (n − 1): the upper factor of the back substitution.
    ratio: Vec<f64>,
    /// (K⁻¹)_jj.
    compliance: Vec<f64>,
    /// 1/(K⁻¹ 1)_j: the row normalisation of T = D⁻¹ K⁻¹.
    inv_row_sum: Vec<f64>,
}

impl Chain {
    /// The chain of ground compliances `ground` (c_j > 0, m/N) and links `links` (k_j ≥ 0, N/m,
    /// one fewer): K = diag(1/c_j) + Σ k_j (e_j − e_{j+1})(e_j − e_{j+1})ᵀ. The diagonal of K⁻¹
    /// is 1/(δ_j + d_j − a_j) with d the pivots of the elimination from the bottom (G. Meurant,
    /// SIAM J. Matrix Anal. Appl. 13 (1992) 707–728). K is diagonally dominant with a positive
    /// diagonal: every pivot is positive, no pivoting.
    pub fn new(ground: &[f64], links: &[f64]) -> Self {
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
        let inv_pivot: Vec<f64> = top.iter().map(|d| 1.0 / d).collect();
        let ratio = (0..n.saturating_sub(1))
            .map(|j| link(j) * inv_pivot[j])
            .collect();
        let compliance = (0..n)
            .map(|j| 1.0 / (top[j] + bottom[j] - diag[j]))
            .collect();
        let mut out = Self {
            diag,
            links: (0..n.saturating_sub(1)).map(link).collect(),
            inv_pivot,
            ratio,
            compliance,
            inv_row_sum: Vec::new(),
        };
        let mut sums = vec![1.0; n];
        out.solve(&mut sums);
        out.inv_row_sum = sums.iter().map(|s| 1.0 / s).collect();
        out
    }

    /// Number of slices n.
    pub fn len(&self) -> usize {
        self.diag.len()
    }

    /// True for a chain of no slices.
    pub fn is_empty(&self) -> bool {
        self.diag.is_empty()
    }

    /// x = K⁻¹ x in place (Thomas: y_j = (x_j + k_{j−1} y_{j−1})/δ_j, then
    /// x_j = y_j + (k_j/δ_j) x_{j+1}).
    #[inline]
    pub fn solve(&self, x: &mut [f64]) {
        let x = &mut x[..self.diag.len()];
        let mut prev = 0.0;
        for (j, (xj, ip)) in x.iter_mut().zip(&self.inv_pivot).enumerate() {
            let k = if j > 0 { self.links[j - 1] } else { 0.0 };
            prev = (*xj + k * prev) * ip;
            *xj = prev;
        }
        let (head, last) = x.split_at_mut(x.len() - 1);
        let mut next = last[0];
        for (xj, r) in head.iter_mut().zip(&self.ratio).rev() {
            next = *xj + r * next;
            *xj = next;
        }
    }

    /// x = A⁻¹ x and y = B⁻¹ y for two chains of the same length, in one pass (two independent
    /// recurrences side by side).
    #[inline]
    fn solve_two(a: &Self, b: &Self, x: &mut [f64], y: &mut [f64]) {
        let n = a.diag.len();
        let (x, y) = (&mut x[..n], &mut y[..n]);
        let (mut px, mut py) = (x[0] * a.inv_pivot[0], y[0] * b.inv_pivot[0]);
        (x[0], y[0]) = (px, py);
        let pivots = a.inv_pivot[1..].iter().zip(&b.inv_pivot[1..]);
        let links = a.links.iter().zip(&b.links);
        for (((xj, yj), (ka, kb)), (ia, ib)) in x[1..]
            .iter_mut()
            .zip(y[1..].iter_mut())
            .zip(links)
            .zip(pivots)
        {
            px = (*xj + ka * px) * ia;
            py = (*yj + kb * py) * ib;
            (*xj, *yj) = (px, py);
        }
        let (mut nx, mut ny) = (px, py);
        let ratios = a.ratio.iter().zip(&b.ratio);
        for ((xj, yj), (ra, rb)) in x[..n - 1]
            .iter_mut()
            .zip(y[..n - 1].iter_mut())
            .zip(ratios)
            .rev()
        {
            nx = *xj + ra * nx;
            ny = *yj + rb * ny;
            (*xj, *yj) = (nx, ny);
        }
    }

    /// (K⁻¹)_jj: the compliance of slice j under a load on slice j alone (m/N).
    pub fn compliance(&self, j: usize) -> f64 {
        self.compliance[j]
    }

    /// 1/(K⁻¹ 1)_j.
    pub fn inv_row_sum(&self, j: usize) -> f64 {
        self.inv_row_sum[j]
    }

    /// True when every stored number is finite.
    fn is_finite(&self) -> bool {
        [
            &self.diag,
            &self.links,
            &self.inv_pivot,
            &self.compliance,
            &self.inv_row_sum,
        ]
        .iter()
        .all(|v| v.iter().all(|x| x.is_finite()))
    }
}

/// The contacts of one tooth pair: its chains and its gear-body coupling with its neighbours.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainGroup {
    /// First contact of the pair in the position's list (its contacts follow in slice order).
    pub start: usize,
    /// Slice j_c of each of its contacts (ascending).
    pub slices: Vec<usize>,
    /// Lever λ_c of each of its contacts.
    pub levers: Vec<f64>,
    /// The chains of the pinion's and the gear's tooth.
    pub chains: [Chain; 2],
    /// Body coupling w⁻_{s,j} of the previous pair's slice j onto this pair's pinion and gear
    /// tooth (m/N, slice-scaled); None when the previous pair is not adjacent.
    pub from_prev: Option<[Vec<f64>; 2]>,
    /// Body coupling w⁺_{s,j} of the next pair's slice j onto this pair's teeth.
    pub from_next: Option<[Vec<f64>; 2]>,
}

impl ChainGroup {
    fn len(&self) -> usize {
        self.slices.len()
    }

    /// The n-vector of λ_c x_c on the slices of the pair's contacts (0 elsewhere).
    #[inline]
    fn scatter(&self, x: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        let x = &x[self.start..self.start + self.len()];
        for ((&j, &l), &v) in self.slices.iter().zip(&self.levers).zip(x) {
            out[j] = l * v;
        }
    }
}

/// The compliance C of the contacts of a sliced mesh in its chain structure (see the module).
#[derive(Debug, Clone, PartialEq)]
pub struct ChainCoupling {
    /// Slices per tooth n.
    n: usize,
    /// Contacts m.
    m: usize,
    /// The tooth pairs, in the order of their contacts.
    groups: Vec<ChainGroup>,
    /// The structure is consistent (the pairs' contacts in order, slices within n, lengths n)
    /// and every number finite: checked once, the fields being private.
    consistent: bool,
}

impl ChainCoupling {
    /// The coupling of `m` contacts in the tooth pairs `groups` of `n` slices each.
    pub fn new(n: usize, m: usize, groups: Vec<ChainGroup>) -> Self {
        let mut out = Self {
            n,
            m,
            groups,
            consistent: false,
        };
        out.consistent = out.check();
        out
    }

    /// The checks of [`Self::is_valid_for`] on the whole structure.
    fn check(&self) -> bool {
        let mut next = 0;
        for g in &self.groups {
            if g.start != next
                || g.levers.len() != g.len()
                || g.chains.iter().any(|c| c.len() != self.n || !c.is_finite())
                || g.slices.iter().any(|&j| j >= self.n)
                || !g.levers.iter().all(|l| l.is_finite())
            {
                return false;
            }
            for w in g.from_prev.iter().chain(&g.from_next).flatten() {
                if w.len() != self.n || !w.iter().all(|x| x.is_finite()) {
                    return false;
                }
            }
            next += g.len();
        }
        next == self.m
    }

    /// Number of contacts m.
    pub fn len(&self) -> usize {
        self.m
    }

    /// True without contacts.
    pub fn is_empty(&self) -> bool {
        self.m == 0
    }

    /// The tooth pairs.
    pub fn groups(&self) -> &[ChainGroup] {
        &self.groups
    }

    /// C_ii = λ_i² (K_p⁻¹ + K_g⁻¹)_{j_i j_i} of every contact (m/N), in list order.
    pub fn diagonal(&self) -> Vec<f64> {
        let mut out = vec![0.0; self.m];
        for g in &self.groups {
            for (k, (&j, &l)) in g.slices.iter().zip(&g.levers).enumerate() {
                out[g.start + k] = l * l * (g.chains[0].compliance(j) + g.chains[1].compliance(j));
            }
        }
        out
    }

    /// True when the structure covers `m` contacts in order and every number is finite.
    pub fn is_valid_for(&self, m: usize) -> bool {
        self.consistent && m == self.m
    }

    /// out = C f (all m contacts, the diagonal included).
    pub fn apply(&self, f: &[f64], out: &mut [f64]) {
        let n = self.n;
        let p = self.groups.len();
        // The slice loads λ f of every pair, then four n-vectors of scratch.
        let mut buf = vec![0.0; (p + 4) * n];
        let (loads, scratch) = buf.split_at_mut(p * n);
        let (own, body) = scratch.split_at_mut(2 * n);
        let (own_p, own_g) = own.split_at_mut(n);
        let (body_p, body_g) = body.split_at_mut(n);
        for (g, q) in self.groups.iter().zip(loads.chunks_exact_mut(n)) {
            g.scatter(f, q);
        }
        let loads = &*loads;
        for (gi, g) in self.groups.iter().enumerate() {
            let [cp, cg] = &g.chains;
            let q = &loads[gi * n..gi * n + n];
            own_p.copy_from_slice(q);
            own_g.copy_from_slice(q);
            Chain::solve_two(cp, cg, own_p, own_g);
            let prev = g.from_prev.as_ref().filter(|_| gi > 0);
            let next = g.from_next.as_ref().filter(|_| gi + 1 < p);
            let body = match (prev, next) {
                (None, None) => false,
                _ => {
                    body_p.fill(0.0);
                    body_g.fill(0.0);
                    for (w, other) in [(prev, gi.wrapping_sub(1)), (next, gi + 1)] {
                        let Some([wp, wg]) = w else { continue };
                        let q = &loads[other * n..other * n + n];
                        for (((bp, bg), (wp, wg)), q) in body_p
                            .iter_mut()
                            .zip(body_g.iter_mut())
                            .zip(wp.iter().zip(wg))
                            .zip(q)
                        {
                            *bp += wp * q;
                            *bg += wg * q;
                        }
                    }
                    Chain::solve_two(cp, cg, body_p, body_g);
                    true
                }
            };
            let out = &mut out[g.start..g.start + g.len()];
            for ((o, &j), &l) in out.iter_mut().zip(&g.slices).zip(&g.levers) {
                let mut t = own_p[j] + own_g[j];
                if body {
                    t += body_p[j] * cp.inv_row_sum[j] + body_g[j] * cg.inv_row_sum[j];
                }
                *o = l * t;
            }
        }
    }

    /// The dense C, row-major m × m (the diagonal included): column by column from
    /// [`Self::apply`] (O(m²), for a fallback and for tests).
    pub fn dense(&self) -> Vec<f64> {
        let m = self.m;
        let mut out = vec![0.0; m * m];
        let mut e = vec![0.0; m];
        let mut col = vec![0.0; m];
        for c in 0..m {
            e[c] = 1.0;
            self.apply(&e, &mut col);
            e[c] = 0.0;
            for (r, v) in col.iter().enumerate() {
                out[r * m + c] = *v;
            }
        }
        out
    }

    /// Factors the chord matrix [C̃ + E, −1; 1ᵀ, 0] of the contacts `active` (the others carry
    /// nothing and have no row) with E = diag(`slopes`) (> 0, per contact, only the active read),
    /// C̃ the block lower triangle of C over the tooth pairs (each pair's own coupling, and that
    /// of the previous pair's forces on it: block Gauss–Seidel); None when it is singular.
    pub fn factor(&self, active: &[bool], slopes: &[f64]) -> Option<ChainFactors<'_>> {
        let n = self.n;
        let mut blocks = Vec::with_capacity(self.groups.len());
        let mut lam = vec![0.0; n];
        for g in &self.groups {
            // Per slice: λ²/E of an active contact (0 elsewhere), then the 2 × 2 block Thomas
            // pivots S_j⁻¹ of [K_p + Λ, Λ; Λ, K_g + Λ].
            lam.fill(0.0);
            for (k, (&j, &l)) in g.slices.iter().zip(&g.levers).enumerate() {
                let c = g.start + k;
                if active[c] {
                    lam[j] = l * l / slopes[c];
                }
            }
            let [cp, cg] = &g.chains;
            let mut inv = Vec::with_capacity(n);
            let (mut p, mut q, mut r) = (0.0, 0.0, 0.0);
            for j in 0..n {
                let (mut s11, mut s12, mut s22) =
                    (cp.diag[j] + lam[j], lam[j], cg.diag[j] + lam[j]);
                if j > 0 {
                    let (kp, kg) = (cp.links[j - 1], cg.links[j - 1]);
                    s11 -= kp * kp * p;
                    s12 -= kp * kg * q;
                    s22 -= kg * kg * r;
                }
                let det = s11 * s22 - s12 * s12;
                if !(det > 0.0 && det.is_finite()) {
                    return None;
                }
                (p, q, r) = (s22 / det, -s12 / det, s11 / det);
                inv.push([p, q, r]);
            }
            blocks.push(inv);
        }
        let mut out = ChainFactors {
            coupling: self,
            active: active.to_vec(),
            slopes: slopes.to_vec(),
            blocks,
            w: Vec::new(),
            wsum: 0.0,
        };
        let mut w: Vec<f64> = active.iter().map(|&a| f64::from(u8::from(a))).collect();
        out.forward(&mut w);
        out.wsum = w.iter().sum();
        out.w = w;
        (out.wsum != 0.0 && out.wsum.is_finite()).then_some(out)
    }
}

/// The factored chord matrix of [`ChainCoupling::factor`].
#[derive(Debug, Clone)]
pub struct ChainFactors<'c> {
    coupling: &'c ChainCoupling,
    active: Vec<bool>,
    slopes: Vec<f64>,
    /// Per tooth pair and slice: S_j⁻¹ = [p, q; q, r] of the 2 × 2 block Thomas elimination.
    blocks: Vec<Vec<[f64; 3]>>,
    /// w = C̃⁻¹ 1 (on the active contacts).
    w: Vec<f64>,
    /// 1ᵀ w.
    wsum: f64,
}

impl ChainFactors<'_> {
    /// Number of contacts m.
    pub fn len(&self) -> usize {
        self.w.len()
    }

    /// True without contacts.
    pub fn is_empty(&self) -> bool {
        self.w.is_empty()
    }

    /// x = (C̃ + E)⁻¹ x on the active contacts (x over all contacts, 0 returned off the set):
    /// block forward substitution over the tooth pairs, each pair's block
    /// λ Pᵀ(K_p⁻¹ + K_g⁻¹)P λ + E solved through u_s = K_s⁻¹ q, q = Pλx: with ρ = Pλ E⁻¹ b and
    /// Λ = Pλ E⁻¹ λPᵀ, (K_p + Λ) u_p + Λ u_g = ρ, Λ u_p + (K_g + Λ) u_g = ρ (block tridiagonal
    /// in the slices, 2 × 2 blocks), then x = E⁻¹ (b − λ Pᵀ(u_p + u_g)).
    fn forward(&self, x: &mut [f64]) {
        let c = self.coupling;
        let n = c.n;
        let mut buf = vec![0.0; 4 * n];
        let (load, rest) = buf.split_at_mut(n);
        let (body_p, rest) = rest.split_at_mut(n);
        let (body_g, u) = rest.split_at_mut(n);
        for (gi, g) in c.groups.iter().enumerate() {
            let [cp, cg] = &g.chains;
            let (start, len) = (g.start, g.len());
            // The previous pair's (solved) forces on this pair's rows.
            if let (Some([wp, wg]), true) = (&g.from_prev, gi > 0) {
                c.groups[gi - 1].scatter(x, load);
                for (((bp, bg), (wp, wg)), q) in body_p
                    .iter_mut()
                    .zip(body_g.iter_mut())
                    .zip(wp.iter().zip(wg))
                    .zip(load.iter())
                {
                    (*bp, *bg) = (wp * q, wg * q);
                }
                Chain::solve_two(cp, cg, body_p, body_g);
                for ((xc, &j), &l) in x[start..start + len]
                    .iter_mut()
                    .zip(&g.slices)
                    .zip(&g.levers)
                {
                    *xc -= l * (body_p[j] * cp.inv_row_sum[j] + body_g[j] * cg.inv_row_sum[j]);
                }
            }
            // ρ on the slices.
            load.fill(0.0);
            let active = &self.active[start..start + len];
            let slopes = &self.slopes[start..start + len];
            for ((((xc, &j), &l), &a), &e) in x[start..start + len]
                .iter_mut()
                .zip(&g.slices)
                .zip(&g.levers)
                .zip(active)
                .zip(slopes)
            {
                if a {
                    load[j] = l * *xc / e;
                } else {
                    *xc = 0.0;
                }
            }
            // Block Thomas: forward g_j = S_j⁻¹ (ρ_j (1, 1) + D_{j−1} g_{j−1}), back
            // u_j = g_j + S_j⁻¹ D_j u_{j+1} (u_j = (u_p + u_g)_j kept, with the parts a, b).
            let inv = &self.blocks[gi];
            let (mut a, mut b) = (0.0, 0.0);
            let (ua, ub) = (&mut body_p[..], &mut body_g[..]);
            for (j, ((&r, &[p, q, s]), (oa, ob))) in load
                .iter()
                .zip(inv)
                .zip(ua.iter_mut().zip(ub.iter_mut()))
                .enumerate()
            {
                let (mut r1, mut r2) = (r, r);
                if j > 0 {
                    r1 += cp.links[j - 1] * a;
                    r2 += cg.links[j - 1] * b;
                }
                (a, b) = (p * r1 + q * r2, q * r1 + s * r2);
                (*oa, *ob) = (a, b);
            }
            u[n - 1] = a + b;
            let links = cp.links.iter().zip(&cg.links);
            for ((((&[p, q, s], (kp, kg)), oa), ob), uj) in inv[..n - 1]
                .iter()
                .zip(links)
                .zip(&ua[..n - 1])
                .zip(&ub[..n - 1])
                .zip(u[..n - 1].iter_mut())
                .rev()
            {
                let (d1, d2) = (kp * a, kg * b);
                a = oa + p * d1 + q * d2;
                b = ob + q * d1 + s * d2;
                *uj = a + b;
            }
            for ((((xc, &j), &l), &a), &e) in x[start..start + len]
                .iter_mut()
                .zip(&g.slices)
                .zip(&g.levers)
                .zip(active)
                .zip(slopes)
            {
                if a {
                    *xc = (*xc - l * u[j]) / e;
                }
            }
        }
    }

    /// Solves [C̃ + E, −1; 1ᵀ, 0] y = b in place: b over all m contacts and the border last
    /// (the inactive entries are ignored and returned 0); the border by its Schur complement,
    /// y_{m+1} = (b_{m+1} − 1ᵀx)/(1ᵀw), y = x + y_{m+1} w, x = C̃⁻¹ b, w = C̃⁻¹ 1.
    pub fn solve(&self, b: &mut [f64]) {
        let m = self.w.len();
        let (x, border) = b.split_at_mut(m);
        self.forward(x);
        let last = (border[0] - x.iter().sum::<f64>()) / self.wsum;
        for (xk, wk) in x.iter_mut().zip(&self.w) {
            *xk += last * wk;
        }
        border[0] = last;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::dense::solve_flat;

    /// xorshift numbers in [0, 1).
    fn numbers(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed | 1;
        move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// A random structure: `pairs` tooth pairs of n slices, each with a contiguous run of
    /// contacts (helical), levers 1 or a corner's, body coupling between neighbours.
    fn random(n: usize, pairs: usize, seed: u64) -> ChainCoupling {
        let mut next = numbers(seed);
        let mut groups = Vec::new();
        let mut start = 0;
        for g in 0..pairs {
            let lo = (next() * n as f64 * 0.5) as usize;
            let hi = (lo + 1 + (next() * n as f64) as usize).min(n);
            let slices: Vec<usize> = (lo..hi).filter(|_| next() > 0.1).collect();
            let slices = if slices.is_empty() { vec![lo] } else { slices };
            let levers = slices
                .iter()
                .map(|_| if next() < 0.1 { 0.5 + next() } else { 1.0 })
                .collect();
            let chain = |next: &mut dyn FnMut() -> f64| {
                let ground: Vec<f64> = (0..n).map(|_| 1e-8 * (0.5 + next())).collect();
                let links: Vec<f64> = (1..n)
                    .map(|_| 1e8 * 10f64.powf(2.0 * next() - 1.0))
                    .collect();
                Chain::new(&ground, &links)
            };
            let chains = [chain(&mut next), chain(&mut next)];
            let body = |next: &mut dyn FnMut() -> f64| {
                [0, 1].map(|_| (0..n).map(|_| -2e-10 * next()).collect::<Vec<f64>>())
            };
            let from_prev = (g > 0).then(|| body(&mut next));
            let from_next = (g + 1 < pairs).then(|| body(&mut next));
            let len = slices.len();
            groups.push(ChainGroup {
                start,
                slices,
                levers,
                chains,
                from_prev,
                from_next,
            });
            start += len;
        }
        ChainCoupling::new(n, start, groups)
    }

    /// Dense K⁻¹ of a chain by Gaussian elimination, row-major.
    fn dense_inverse(ch: &Chain) -> Vec<f64> {
        let n = ch.len();
        let mut out = vec![0.0; n * n];
        for col in 0..n {
            let mut k = vec![0.0; n * n];
            for j in 0..n {
                k[j * n + j] = ch.diag[j];
                if j + 1 < n {
                    k[j * n + j + 1] = -ch.links[j];
                    k[(j + 1) * n + j] = -ch.links[j];
                }
            }
            let mut x: Vec<f64> = (0..n).map(|r| f64::from(u8::from(r == col))).collect();
            assert!(solve_flat(&mut k, &mut x, n));
            for r in 0..n {
                out[r * n + col] = x[r];
            }
        }
        out
    }

    /// C assembled entry by entry from the dense chain inverses (the formulas of the module).
    fn assembled(c: &ChainCoupling) -> Vec<f64> {
        let (n, m) = (c.n, c.m);
        let mut out = vec![0.0; m * m];
        let inv: Vec<[Vec<f64>; 2]> = c
            .groups
            .iter()
            .map(|g| [dense_inverse(&g.chains[0]), dense_inverse(&g.chains[1])])
            .collect();
        for (gi, g) in c.groups.iter().enumerate() {
            for (ka, (&ja, &la)) in g.slices.iter().zip(&g.levers).enumerate() {
                let a = g.start + ka;
                for (kb, (&jb, &lb)) in g.slices.iter().zip(&g.levers).enumerate() {
                    let b = g.start + kb;
                    out[a * m + b] = la * lb * (inv[gi][0][ja * n + jb] + inv[gi][1][ja * n + jb]);
                }
                for (other, w) in [(gi.wrapping_sub(1), &g.from_prev), (gi + 1, &g.from_next)] {
                    let (Some(w), Some(h)) = (w, c.groups.get(other)) else {
                        continue;
                    };
                    for (kb, (&jb, &lb)) in h.slices.iter().zip(&h.levers).enumerate() {
                        let b = h.start + kb;
                        let mut v = 0.0;
                        for s in 0..2 {
                            let row: f64 = inv[gi][s][ja * n..ja * n + n].iter().sum();
                            v += w[s][jb] * inv[gi][s][ja * n + jb] / row;
                        }
                        out[a * m + b] = la * lb * v;
                    }
                }
            }
        }
        out
    }

    /// C f by the chains equals the dense C assembled from the chains' inverses, and the
    /// diagonal is C's; 1 to 40 slices, 1 to 4 tooth pairs.
    #[test]
    fn chain_coupling_applies_the_dense_compliance() {
        use proptest::prelude::*;
        proptest!(ProptestConfig::with_cases(100), |((n, pairs, seed) in (1usize..41, 1usize..5, any::<u64>()))| {
            let c = random(n, pairs, seed);
            prop_assert!(c.is_valid_for(c.len()));
            let want = assembled(&c);
            let got = c.dense();
            let top = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for (g, w) in got.iter().zip(&want) {
                prop_assert!((g - w).abs() <= 1e-12 * top, "{g} vs {w}");
            }
            let m = c.len();
            for (i, d) in c.diagonal().iter().enumerate() {
                prop_assert!((d - want[i * m + i]).abs() <= 1e-13 * top);
            }
        });
    }

    /// A structure with a non-finite number or contacts out of order is not valid, nor one
    /// asked about a different number of contacts.
    #[test]
    fn chain_coupling_checks_its_structure() {
        let c = random(10, 3, 7);
        assert!(c.is_valid_for(c.len()) && !c.is_valid_for(c.len() + 1));
        let mut groups = c.groups.clone();
        groups[1].levers[0] = f64::NAN;
        assert!(!ChainCoupling::new(10, c.len(), groups).is_valid_for(c.len()));
        let mut groups = c.groups.clone();
        groups[2].start += 1;
        assert!(!ChainCoupling::new(10, c.len(), groups).is_valid_for(c.len()));
    }

    /// The chord factors solve the bordered system of the block lower triangle of C + E (the
    /// dense solve of the same matrix), with some contacts off the active set.
    #[test]
    fn chain_factors_solve_the_block_lower_triangle() {
        use proptest::prelude::*;
        proptest!(ProptestConfig::with_cases(100), |((n, pairs, seed) in (2usize..41, 1usize..5, any::<u64>()))| {
            let c = random(n, pairs, seed);
            let m = c.len();
            let mut next = numbers(seed ^ 0x5555);
            let mut active: Vec<bool> = (0..m).map(|_| next() > 0.2).collect();
            active[0] = true;
            let slopes: Vec<f64> = (0..m).map(|_| 1e-9 * (0.2 + next())).collect();
            let f = c.factor(&active, &slopes).unwrap();
            let full = c.dense();
            let idx: Vec<usize> = (0..m).filter(|&i| active[i]).collect();
            let group = |i: usize| c.groups.iter().rposition(|g| g.start <= i).unwrap();
            let k = idx.len();
            let mut a = vec![0.0; (k + 1) * (k + 1)];
            for (r, &i) in idx.iter().enumerate() {
                for (s, &j) in idx.iter().enumerate() {
                    if group(j) <= group(i) {
                        a[r * (k + 1) + s] = full[i * m + j] + if i == j { slopes[i] } else { 0.0 };
                    }
                }
                a[r * (k + 1) + k] = -1.0;
                a[k * (k + 1) + r] = 1.0;
            }
            // Displacements of µm against compliances of 10⁻⁸ m/N, a force of kN on the border
            // (the scales of the solve: the Schur complement adds forces of that size).
            let rhs: Vec<f64> = (0..=m)
                .map(|i| if i < m { 1e-6 * (next() - 0.5) } else { 1e3 * (0.5 + next()) })
                .collect();
            let mut got = rhs.clone();
            f.solve(&mut got);
            // The residual of the bordered system with the dense matrix, relative to the
            // sizes of its terms (the rows mix compliances and a unit border: backward error).
            let y: Vec<f64> = idx.iter().map(|&i| got[i]).chain([got[m]]).collect();
            let b: Vec<f64> = idx.iter().map(|&i| rhs[i]).chain([rhs[m]]).collect();
            for r in 0..=k {
                let row = &a[r * (k + 1)..(r + 1) * (k + 1)];
                let v: f64 = row.iter().zip(&y).map(|(a, y)| a * y).sum();
                let size: f64 = row.iter().zip(&y).map(|(a, y)| (a * y).abs()).sum::<f64>() + b[r].abs();
                prop_assert!((v - b[r]).abs() <= 1e-12 * size, "row {r}: {v} vs {}", b[r]);
            }
            let mut want = b.clone();
            prop_assert!(solve_flat(&mut a, &mut want, k + 1));
            let top = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for (r, &i) in idx.iter().enumerate() {
                prop_assert!((got[i] - want[r]).abs() <= 1e-6 * top, "{} vs {}", got[i], want[r]);
            }
            for i in (0..m).filter(|&i| !active[i]) {
                prop_assert!(got[i] == 0.0);
            }
        });
    }
}
