//! Numerical building blocks: quadrature rules, Chebyshev interpolants, a tiny dense solver, the
//! chain structure of a sliced face's coupling, a
//! symmetric eigen-solver, the power x^0.9 of the contact law, bisection.

pub mod chains;
pub mod chebyshev;
pub mod dense;
pub mod eigen;
pub mod power;
pub mod quadrature;

/// The point where `f` changes sign on [lo, hi], by bisection down to the last representable
/// midpoint (at most 200 halvings); the half with f's sign at `lo` is kept as the lower end. The
/// caller ensures the signs at the ends differ.
pub fn bisect(f: &dyn Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let negative_at_lo = f(lo) < 0.0;
    let (mut a, mut b) = (lo, hi);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if (f(m) < 0.0) == negative_at_lo {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}
