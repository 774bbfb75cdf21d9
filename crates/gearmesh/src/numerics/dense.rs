//! Gaussian elimination with partial pivoting on a small dense system (row-major, in place),
//! and its LU factors kept for repeated solves (Golub & Van Loan, *Matrix Computations*, 4th ed.,
//! §3.4).

use smallvec::SmallVec;

/// Eliminates column `col` below the diagonal of the row-major n×n `a` (rows `col + 1..n`):
/// row r −= (a_r,col / a_col,col) · row col over columns col..n; `each` sees every row and its
/// multiplier (to apply it to a right-hand side); with `keep` the multiplier replaces a_r,col.
#[inline]
fn eliminate(a: &mut [f64], n: usize, col: usize, keep: bool, mut each: impl FnMut(usize, f64)) {
    let (head, tail) = a.split_at_mut((col + 1) * n);
    let pivot_row = &head[col * n + col..col * n + n];
    let pivot = pivot_row[0];
    for (k, row) in tail.chunks_exact_mut(n).enumerate() {
        let f = row[col] / pivot;
        if f != 0.0 {
            for (x, p) in row[col..].iter_mut().zip(pivot_row) {
                *x -= f * p;
            }
        }
        if keep {
            row[col] = f;
        }
        each(col + 1 + k, f);
    }
}

/// The row of the largest |a_r,col| for r ≥ col, or None when that is 0 or not finite.
#[inline]
fn pivot_row(a: &[f64], n: usize, col: usize) -> Option<usize> {
    let mut piv = col;
    for r in col + 1..n {
        if a[r * n + col].abs() > a[piv * n + col].abs() {
            piv = r;
        }
    }
    let p = a[piv * n + col];
    (p != 0.0 && p.is_finite()).then_some(piv)
}

/// Swaps rows `i` and `j` of the row-major n-column `a`.
#[inline]
fn swap_rows(a: &mut [f64], n: usize, i: usize, j: usize) {
    if i != j {
        let (lo, hi) = (i.min(j), i.max(j));
        let (head, tail) = a.split_at_mut(hi * n);
        head[lo * n..lo * n + n].swap_with_slice(&mut tail[..n]);
    }
}

/// Rows at least this long are summed in four interleaved partial sums by [`dot_from`].
pub const LANES_FROM: usize = 16;

/// init + Σ a_k b_k: in order for fewer than [`LANES_FROM`] terms (as a plain loop), else in
/// four partial sums (k mod 4) added at the end, which breaks the chain of dependent additions
/// that bounds a long sum's speed.
#[inline]
pub fn dot_from(init: f64, a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    if n < LANES_FROM {
        return a.iter().zip(b).fold(init, |s, (x, y)| s + x * y);
    }
    let mut lanes = [0.0; 4];
    let (ac, bc) = (a[..n].chunks_exact(4), b[..n].chunks_exact(4));
    let (ar, br) = (ac.remainder(), bc.remainder());
    for (x, y) in ac.zip(bc) {
        for k in 0..4 {
            lanes[k] += x[k] * y[k];
        }
    }
    let tail = ar.iter().zip(br).fold(0.0, |s, (x, y)| s + x * y);
    init + ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + tail)
}

/// Back substitution U x = b in place (U the upper triangle of the row-major n×n `a`).
#[inline]
fn back_substitute(a: &[f64], b: &mut [f64], n: usize) {
    for col in (0..n).rev() {
        let row = &a[col * n..col * n + n];
        let (done, rest) = b.split_at_mut(col + 1);
        // s − Σ u x in order, as −((−s) + Σ u x) (negation is exact).
        let s = -dot_from(-done[col], &row[col + 1..], &rest[..n - col - 1]);
        done[col] = s / row[col];
    }
}

/// Solves A x = b in place for a row-major n×n matrix `a` (`a[r * n + c]`); returns false if A
/// is singular. Gaussian elimination with partial pivoting.
pub fn solve_flat(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    for col in 0..n {
        let Some(piv) = pivot_row(a, n, col) else {
            return false;
        };
        swap_rows(a, n, col, piv);
        b.swap(col, piv);
        let bc = b[col];
        eliminate(a, n, col, false, |r, f| {
            if f != 0.0 {
                b[r] -= f * bc;
            }
        });
    }
    back_substitute(a, b, n);
    true
}

/// The LU factors of a square matrix with partial pivoting, P A = L U, for repeated solves
/// (each O(n²) against O(n³) for the factorisation).
#[derive(Debug, Clone)]
pub struct Lu {
    /// U on and above the diagonal, the multipliers of L below it (row-major n × n).
    a: Vec<f64>,
    /// The row exchanged with row k at step k.
    swaps: SmallVec<[usize; 8]>,
    n: usize,
}

impl Lu {
    /// Factors the row-major n×n `a`; None when it is singular.
    pub fn new(mut a: Vec<f64>, n: usize) -> Option<Self> {
        let mut swaps = SmallVec::with_capacity(n);
        for col in 0..n {
            let piv = pivot_row(&a, n, col)?;
            swap_rows(&mut a, n, col, piv);
            swaps.push(piv);
            eliminate(&mut a, n, col, true, |_, _| ());
        }
        Some(Self { a, swaps, n })
    }

    /// Solves A x = b in place.
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        // P b, then L y = P b (the multipliers were exchanged with their rows), then U x = y.
        for (col, &piv) in self.swaps.iter().enumerate() {
            b.swap(col, piv);
        }
        for r in 1..n {
            let (done, rest) = b.split_at_mut(r);
            rest[0] = -dot_from(-rest[0], &self.a[r * n..r * n + r], done);
        }
        back_substitute(&self.a, b, n);
    }
}

/// The bordered block lower-triangular system [A, −1; 1ᵀ, 0] y = b of order m + 1, A the
/// diagonal blocks A_11 … A_pp of a row-major m × m matrix and everything below them (the block
/// Gauss–Seidel part of the matrix), solved by the LU factors of each diagonal block, block
/// forward substitution x_q = A_qq⁻¹ (b_q − Σ_{r<q} A_qr x_r), and the Schur complement of the
/// border: with w = A⁻¹ 1 and x = A⁻¹ b_{1..m}, y_{m+1} = (b_{m+1} − 1ᵀx)/(1ᵀw) and
/// y_{1..m} = x + y_{m+1} w (block Gaussian elimination, Golub & Van Loan, *Matrix
/// Computations*, 4th ed., §3.1.6 (block triangular systems), §3.4 (the blocks), §4.5 (block
/// elimination of a bordered system)).
#[derive(Debug, Clone)]
pub struct BorderedBlocks {
    /// Per block: its first row, its factors and its rows left of the block (row-major).
    blocks: Vec<(usize, Lu, Vec<f64>)>,
    /// w = A⁻¹ 1.
    w: Vec<f64>,
    /// 1ᵀ w.
    wsum: f64,
}

impl BorderedBlocks {
    /// Factors the blocks that start at `starts` (ascending, from 0) of the m × m matrix with
    /// entries `a(r, c)` (only those on and below the diagonal blocks are asked for); None when
    /// a block or the border's Schur complement is singular.
    pub fn new(a: impl Fn(usize, usize) -> f64, m: usize, starts: &[usize]) -> Option<Self> {
        let mut blocks = Vec::with_capacity(starts.len());
        for (b, &lo) in starts.iter().enumerate() {
            let hi = starts.get(b + 1).copied().unwrap_or(m);
            let k = hi - lo;
            let (mut block, mut left) = (Vec::with_capacity(k * k), Vec::with_capacity(k * lo));
            for r in lo..hi {
                left.extend((0..lo).map(|c| a(r, c)));
                block.extend((lo..hi).map(|c| a(r, c)));
            }
            blocks.push((lo, Lu::new(block, k)?, left));
        }
        let mut out = Self {
            blocks,
            w: vec![1.0; m],
            wsum: 0.0,
        };
        let mut w = std::mem::take(&mut out.w);
        out.forward(&mut w);
        out.wsum = w.iter().sum();
        out.w = w;
        (out.wsum != 0.0 && out.wsum.is_finite()).then_some(out)
    }

    /// x = A⁻¹ x in place (block forward substitution).
    fn forward(&self, x: &mut [f64]) {
        for (lo, lu, left) in &self.blocks {
            let (done, rest) = x.split_at_mut(*lo);
            let part = &mut rest[..lu.n];
            if *lo > 0 {
                for (xr, row) in part.iter_mut().zip(left.chunks_exact(*lo)) {
                    *xr = -dot_from(-*xr, row, done);
                }
            }
            lu.solve(part);
        }
    }

    /// Solves [A, −1; 1ᵀ, 0] y = b in place (b of length m + 1).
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

    #[test]
    fn solves_a_pivoting_system() {
        let mut a = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let mut b = [5.0, 3.0, 6.0];
        let lu = Lu::new(a.to_vec(), 3).unwrap();
        assert!(solve_flat(&mut a, &mut b, 3));
        let mut c = [5.0, 3.0, 6.0];
        lu.solve(&mut c);
        for ((x, y), e) in b.iter().zip(c).zip([1.4, 1.6, 1.8]) {
            assert!((x - e).abs() < 1e-14 && (y - e).abs() < 1e-14);
        }
        assert!(Lu::new(vec![1.0, 2.0, 2.0, 4.0], 2).is_none());
    }

    /// The bordered block lower-triangular solve equals the dense solve of the same system (a
    /// random matrix with dominant diagonal blocks, its part above them left out of both).
    #[test]
    fn bordered_blocks_equal_the_dense_solve() {
        use proptest::prelude::*;
        let case = (1usize..5, 1usize..6, any::<u64>());
        proptest!(ProptestConfig::with_cases(200), |((p, size, seed) in case)| {
            let mut state = seed | 1;
            let mut next = || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            };
            let starts: Vec<usize> = (0..p).map(|b| b * size).collect();
            let m = p * size;
            let mut a = vec![0.0; m * m];
            for r in 0..m {
                for c in 0..m {
                    if r / size >= c / size {
                        a[r * m + c] = next() + if r == c { 3.0 } else { 0.0 };
                    }
                }
            }
            let b: Vec<f64> = (0..=m).map(|_| next()).collect();
            let mut dense = vec![0.0; (m + 1) * (m + 1)];
            for r in 0..m {
                dense[r * (m + 1)..r * (m + 1) + m].copy_from_slice(&a[r * m..r * m + m]);
                dense[r * (m + 1) + m] = -1.0;
                dense[m * (m + 1) + r] = 1.0;
            }
            let mut want = b.clone();
            prop_assert!(solve_flat(&mut dense, &mut want, m + 1));
            let blocks = BorderedBlocks::new(|r, c| a[r * m + c], m, &starts).unwrap();
            let mut got = b.clone();
            blocks.solve(&mut got);
            for (g, w) in got.iter().zip(&want) {
                prop_assert!((g - w).abs() <= 1e-11 * (1.0 + w.abs()), "{g} vs {w}");
            }
        });
    }
}
