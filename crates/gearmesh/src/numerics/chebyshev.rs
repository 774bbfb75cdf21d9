//! Chebyshev interpolants: prepare once from samples, evaluate many times (Clenshaw).
//!
//! A smooth function on [a, b] is sampled at n + 1 Chebyshev–Lobatto points and represented by
//! its Chebyshev series; the degree is doubled until the trailing coefficients fall below a
//! relative tolerance, which makes the interpolant spectrally accurate for analytic functions.

/// A Chebyshev series on [a, b].
#[derive(Debug, Clone, PartialEq)]
pub struct Chebyshev {
    a: f64,
    b: f64,
    coeffs: Vec<f64>,
}

impl Chebyshev {
    /// Interpolates `f` at the n + 1 Chebyshev–Lobatto points x_j = cos(πj/n) mapped to [a, b].
    pub fn interpolate(f: &dyn Fn(f64) -> f64, a: f64, b: f64, n: usize) -> Self {
        let n = n.max(1);
        let nf = n as f64;
        let values: Vec<f64> = (0..=n)
            .map(|j| {
                let x = (std::f64::consts::PI * j as f64 / nf).cos();
                f(0.5 * (a + b) + 0.5 * (b - a) * x)
            })
            .collect();
        let mut coeffs = vec![0.0; n + 1];
        for (k, c) in coeffs.iter_mut().enumerate() {
            let mut s = 0.0;
            for (j, v) in values.iter().enumerate() {
                let w = if j == 0 || j == n { 0.5 } else { 1.0 };
                s += w * v * (std::f64::consts::PI * (k * j) as f64 / nf).cos();
            }
            let scale = if k == 0 || k == n { 1.0 / nf } else { 2.0 / nf };
            *c = s * scale;
        }
        Self { a, b, coeffs }
    }

    /// Interpolates with the smallest degree in 8, 16, …, 256 whose last three coefficients are
    /// below `rel_tol` times the largest one.
    pub fn adaptive(f: &dyn Fn(f64) -> f64, a: f64, b: f64, rel_tol: f64) -> Self {
        let mut n = 8;
        loop {
            let c = Self::interpolate(f, a, b, n);
            let scale = c.coeffs.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let tail = c.coeffs[n - 2..]
                .iter()
                .fold(0.0_f64, |m, v| m.max(v.abs()));
            if tail <= rel_tol * scale || n >= 256 {
                return c.chopped(rel_tol * scale * 1e-3);
            }
            n *= 2;
        }
    }

    fn chopped(mut self, below: f64) -> Self {
        while self.coeffs.len() > 2 && self.coeffs.last().is_some_and(|c| c.abs() < below) {
            self.coeffs.pop();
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

    /// Evaluates the series at x by Clenshaw's recurrence (no allocation).
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        let t = (2.0 * x - self.a - self.b) / (self.b - self.a);
        let t2 = 2.0 * t;
        let (mut b1, mut b2) = (0.0, 0.0);
        for &c in self.coeffs[1..].iter().rev() {
            let b0 = c + t2 * b1 - b2;
            b2 = b1;
            b1 = b0;
        }
        self.coeffs[0] + t * b1 - b2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_an_analytic_function_spectrally() {
        let f = |x: f64| (3.0 * x).sin() / (2.0 + x);
        let c = Chebyshev::adaptive(&f, 0.1, 0.9, 1e-14);
        for i in 0..=100 {
            let x = 0.1 + 0.8 * i as f64 / 100.0;
            assert!(
                (c.eval(x) - f(x)).abs() < 1e-14,
                "x = {x} err {} deg {}",
                c.eval(x) - f(x),
                c.degree()
            );
        }
        assert!(c.degree() <= 64);
    }
}
