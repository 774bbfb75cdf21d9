//! Chebyshev interpolants: prepare once from samples, evaluate many times (Clenshaw).
//!
//! Smooth functions on [a, b] are sampled at the n + 1 Chebyshev–Lobatto points
//! x_j = cos(πj/n) and represented by their Chebyshev series. The degree is doubled (8, 16, …,
//! 256), reusing the samples of the coarser grid (the grids nest), until the trailing
//! coefficients fall below a relative tolerance: spectral accuracy for analytic functions.
//! [`VectorChebyshev`] interpolates N functions on one grid and evaluates them together.

/// N Chebyshev series on [a, b] sharing one degree.
#[derive(Debug, Clone, PartialEq)]
pub struct VectorChebyshev<const N: usize> {
    a: f64,
    b: f64,
    /// coeffs[k][c]: coefficient k of component c.
    coeffs: Vec<[f64; N]>,
}

/// A single Chebyshev series.
pub type Chebyshev = VectorChebyshev<1>;

const MAX_DEGREE: usize = 256;

fn coefficients<const N: usize>(values: &[[f64; N]]) -> Vec<[f64; N]> {
    let n = values.len() - 1;
    let nf = n as f64;
    let cos: Vec<f64> = (0..2 * n)
        .map(|m| (std::f64::consts::PI * m as f64 / nf).cos())
        .collect();
    (0..=n)
        .map(|k| {
            let mut s = [0.0; N];
            for (j, v) in values.iter().enumerate() {
                let w = if j == 0 || j == n { 0.5 } else { 1.0 };
                let c = cos[(k * j) % (2 * n)];
                for i in 0..N {
                    s[i] += w * v[i] * c;
                }
            }
            let scale = if k == 0 || k == n { 1.0 / nf } else { 2.0 / nf };
            s.map(|x| x * scale)
        })
        .collect()
}

impl<const N: usize> VectorChebyshev<N> {
    /// Interpolates `f` at the n + 1 Chebyshev–Lobatto points of [a, b].
    pub fn interpolate(f: &dyn Fn(f64) -> [f64; N], a: f64, b: f64, n: usize) -> Self {
        let n = n.max(1);
        let values: Vec<[f64; N]> = (0..=n).map(|j| f(Self::node(a, b, j, n))).collect();
        Self {
            a,
            b,
            coeffs: coefficients(&values),
        }
    }

    fn node(a: f64, b: f64, j: usize, n: usize) -> f64 {
        let x = (std::f64::consts::PI * j as f64 / n as f64).cos();
        0.5 * (a + b) + 0.5 * (b - a) * x
    }

    /// Interpolates with the smallest degree in 8, 16, …, 256 whose last three coefficients are,
    /// for every component, below `rel_tol` times that component's largest coefficient.
    /// Samples of the coarser grids are reused.
    pub fn adaptive(f: &dyn Fn(f64) -> [f64; N], a: f64, b: f64, rel_tol: f64) -> Self {
        let mut n = 8;
        let mut values: Vec<[f64; N]> = (0..=n).map(|j| f(Self::node(a, b, j, n))).collect();
        loop {
            let coeffs = coefficients(&values);
            let converged = (0..N).all(|c| {
                let scale = coeffs.iter().fold(0.0_f64, |m, v| m.max(v[c].abs()));
                let tail = coeffs[n - 2..]
                    .iter()
                    .fold(0.0_f64, |m, v| m.max(v[c].abs()));
                tail <= rel_tol * scale
            });
            if converged || n >= MAX_DEGREE {
                return Self { a, b, coeffs }.chopped(0.1 * rel_tol);
            }
            // Refine: the 2n grid's even nodes are the n grid's nodes.
            let m = 2 * n;
            let mut refined = Vec::with_capacity(m + 1);
            for j in 0..=m {
                refined.push(if j % 2 == 0 {
                    values[j / 2]
                } else {
                    f(Self::node(a, b, j, m))
                });
            }
            values = refined;
            n = m;
        }
    }

    /// Drops trailing coefficients below `rel` times each component's largest coefficient (the
    /// dropped terms add at most their sum to the error).
    fn chopped(mut self, rel: f64) -> Self {
        let scale: [f64; N] =
            std::array::from_fn(|c| self.coeffs.iter().fold(0.0_f64, |m, v| m.max(v[c].abs())));
        while self.coeffs.len() > 2 {
            let last = self.coeffs[self.coeffs.len() - 1];
            if (0..N).all(|c| last[c].abs() <= rel * scale[c]) {
                self.coeffs.pop();
            } else {
                break;
            }
        }
        self
    }

    /// Degree of the series.
    pub fn degree(&self) -> usize {
        self.coeffs.len() - 1
    }

    /// The interval [a, b].
    pub fn domain(&self) -> (f64, f64) {
        (self.a, self.b)
    }

    /// Evaluates every component at x by Clenshaw's recurrence (no allocation).
    #[inline]
    pub fn eval(&self, x: f64) -> [f64; N] {
        let t = (2.0 * x - self.a - self.b) / (self.b - self.a);
        let t2 = 2.0 * t;
        let mut b1 = [0.0; N];
        let mut b2 = [0.0; N];
        for c in self.coeffs[1..].iter().rev() {
            for i in 0..N {
                let b0 = c[i] + t2 * b1[i] - b2[i];
                b2[i] = b1[i];
                b1[i] = b0;
            }
        }
        let mut out = [0.0; N];
        for i in 0..N {
            out[i] = self.coeffs[0][i] + t * b1[i] - b2[i];
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_analytic_functions_spectrally() {
        let f = |x: f64| [(3.0 * x).sin() / (2.0 + x), (x * x).exp()];
        let c = VectorChebyshev::<2>::adaptive(&f, 0.1, 0.9, 1e-14);
        for i in 0..=100 {
            let x = 0.1 + 0.8 * i as f64 / 100.0;
            let (got, want) = (c.eval(x), f(x));
            for k in 0..2 {
                assert!(
                    (got[k] - want[k]).abs() < 2e-14 * want[k].abs().max(1.0),
                    "x = {x}"
                );
            }
        }
        assert!(c.degree() <= 32, "degree {}", c.degree());
    }

    #[test]
    fn a_cubic_is_exact_at_the_first_degree() {
        let c = Chebyshev::interpolate(&|x| [x * x * x - 2.0 * x], -1.0, 3.0, 8);
        assert!((c.eval(2.5)[0] - (15.625 - 5.0)).abs() < 1e-13);
    }
}
