//! Numerical building blocks: quadrature rules, Chebyshev interpolants, a tiny dense solver.

pub mod chebyshev;
pub mod dense;
pub mod quadrature;
