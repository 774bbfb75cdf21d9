//! Beam compliances, Eqs. (1)–(3), of an internal gear's tooth (docs/model.md §24.3): the
//! potential-energy cantilever of Chen & Shao (2011) applied to the ring tooth as Chen & Shao
//! (2013) do, a non-uniform beam on the rim from its root circle (outside) in to the load point.
//!
//! The ring's flank is the involute of its base circle with half angular thickness α2 + inv α_r.
//! In the roll angle t of the involute, with φ = α2 + t, the flank point on the tooth centre-line
//! axis x (radial, outward) and its half thickness h are
//!
//! x = R_b (cos φ + t sin φ),   h = R_b (sin φ − t cos φ),   dx/dt = R_b t cos φ.
//!
//! The line of action touches the base circle at angle α1 = α2 + t_c from the centre line (t_c
//! the contact's roll angle), so a unit force along it has the moment arm x cos α1 − R_b about
//! the centre-line point x and, as for the external tooth,
//!
//! 1/K_b = ∫ 3 (R_b − x cos α1)² / (2 E W h³) dx,
//! 1/K_s = ∫ 1.2 (1 + ν) cos²α1 / (E W h) dx,   1/K_a = ∫ sin²α1 / (2 E W h) dx,
//!
//! over t ∈ [t_c, t_f] (load point to root circle). The axial part compresses the tooth toward
//! the rim (α1 > 0). The parametrisation is analytic, so Gauss–Legendre converges geometrically
//! (tested), and in the rack limit z → ∞ the ring tooth and the external tooth coincide (tested).

use crate::geometry::{Gear, RootForm};
use crate::numerics::quadrature::Integrator;
use crate::stiffness::beam::{section_factors, section_integrand, BeamCompliance};

/// The integrand of the ring tooth at roll angle t per unit dt, without 1/(EW), and the section's
/// half thickness h.
#[inline]
fn ring_integrand(gear: &Gear, t: f64, alpha1: f64) -> ([f64; 3], f64) {
    let rb = gear.base_radius;
    let (s, c) = (gear.alpha2 + t).sin_cos();
    let x = rb * (c + t * s);
    let h = rb * (s - t * c);
    (
        section_integrand(x, h, rb, alpha1, gear.poisson_ratio).map(|v| v * rb * t * c),
        h,
    )
}

/// Beam compliances of the internal gear's tooth loaded at force angle `alpha1` (from
/// [`crate::geometry::GearPair::force_angle`]), beam modulus `e_beam`, face width `w` (m/N).
/// Zero for a gear that is not internal.
pub fn beam_compliance<I: Integrator>(
    gear: &Gear,
    alpha1: f64,
    e_beam: f64,
    w: f64,
    rule: &I,
) -> BeamCompliance {
    let RootForm::Internal { t_f } = gear.root_form else {
        return BeamCompliance::default();
    };
    let t_c = alpha1 - gear.alpha2;
    let f = |t: f64| ring_integrand(gear, t, alpha1).0;
    let [b, sh, a] = rule.integrate(&f, t_c, t_f);
    let ew = e_beam * w;
    BeamCompliance {
        bending: b / ew,
        shear: sh / ew,
        axial: a / ew,
    }
}

/// Beam compliances (m/N) of the ring tooth with a root crack whose tip lies at the signed
/// distance `hq` from the centre line: the rule of [`crate::stiffness::crack`] (Chen & Shao 2011,
/// past the centre line Mohammed et al. 2013) on the ring tooth's sections — a section of half
/// thickness h_x > h_q keeps only the part between the crack-tip line and the opposite flank,
/// the integrand × [`section_factors`]. The ring tooth thickens toward its root, so the cracked
/// sections run from the root chord in to where h_x = h_q (found by bisection; the integral is
/// split there) or, for h_q below the load point's h, over the whole beam.
pub fn cracked_beam_compliance<I: Integrator>(
    gear: &Gear,
    alpha1: f64,
    e_beam: f64,
    w: f64,
    hq: f64,
    rule: &I,
) -> BeamCompliance {
    let RootForm::Internal { t_f } = gear.root_form else {
        return BeamCompliance::default();
    };
    let t_c = alpha1 - gear.alpha2;
    let healthy = |t: f64| ring_integrand(gear, t, alpha1).0;
    let cracked = |t: f64| {
        let (v, h) = ring_integrand(gear, t, alpha1);
        let f = section_factors(h, hq);
        [v[0] * f[0], v[1] * f[1], v[2] * f[2]]
    };
    let h_at = |t: f64| ring_integrand(gear, t, alpha1).1;
    let [b, sh, a] = if h_at(t_c) >= hq {
        rule.integrate(&cracked, t_c, t_f)
    } else if h_at(t_f) <= hq {
        rule.integrate(&healthy, t_c, t_f)
    } else {
        let t_q = crate::numerics::bisect(&|t| h_at(t) - hq, t_c, t_f);
        let u = rule.integrate(&healthy, t_c, t_q);
        let v = rule.integrate(&cracked, t_q, t_f);
        [u[0] + v[0], u[1] + v[1], u[2] + v[2]]
    };
    let ew = e_beam * w;
    BeamCompliance {
        bending: b / ew,
        shear: sh / ew,
        axial: a / ew,
    }
}
