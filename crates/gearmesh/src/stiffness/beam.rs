//! Tooth bending, shear and axial compression compliances, Eqs. (1)–(3), for the non-uniform
//! cantilever of Chen & Shao (2011) (docs/model.md §3).

use crate::geometry::{Gear, RootForm};
use crate::numerics::quadrature::Integrator;

/// The three beam compliances of one tooth at one load point (m/N).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct BeamCompliance {
    /// Bending, 1/K_b.
    pub bending: f64,
    /// Shear, 1/K_s.
    pub shear: f64,
    /// Axial compression, 1/K_a.
    pub axial: f64,
}

impl BeamCompliance {
    /// 1/K_b + 1/K_s + 1/K_a.
    pub fn total(&self) -> f64 {
        self.bending + self.shear + self.axial
    }
}

/// Factors on the healthy integrands of a section of half thickness h_x with the crack tip at
/// h_q: [bending, shear, axial] = [8h_x³/(h_q + h_x)³, 2h_x/(h_q + h_x), 2h_x/(h_q + h_x)] when
/// h_x > h_q, else 1 (Chen & Shao 2011; the ratio of the intact to the reduced I_x and A_x).
/// h_q may be negative (a crack past the centre line, Mohammed et al. 2013); the caller keeps
/// h_q + h_x > 0 ([`crate::stiffness::crack::max_crack_depth`]).
#[inline]
pub fn section_factors(hx: f64, hq: f64) -> [f64; 3] {
    if hx > hq {
        let r = 2.0 * hx / (hq + hx);
        [r * r * r, r, r]
    } else {
        [1.0; 3]
    }
}

/// Integrands per unit dy, without 1/(EW): [bending, shear, axial] at centre-line coordinate y
/// with half thickness h.
#[inline]
pub(crate) fn section_integrand(y: f64, h: f64, rb: f64, alpha1: f64, nu: f64) -> [f64; 3] {
    let (s1, c1) = alpha1.sin_cos();
    let arm = rb - y * c1;
    [
        3.0 * arm * arm / (2.0 * h * h * h),
        1.2 * (1.0 + nu) * c1 * c1 / h,
        s1 * s1 / (2.0 * h),
    ]
}

/// Integrands of the involute part in the variable α ∈ [−α1, α_top], without the factor 1/(EW):
/// bending 3{1 + cos α1[(α2 − α) sin α − cos α]}² (α2 − α) cos α / (2[sin α + (α2 − α) cos α]³),
/// shear 1.2(1 + ν)(α2 − α) cos α cos²α1 / [sin α + (α2 − α) cos α],
/// axial (α2 − α) cos α sin²α1 / (2[sin α + (α2 − α) cos α]).
#[inline]
pub(crate) fn involute_integrand(alpha: f64, alpha1: f64, alpha2: f64, nu: f64) -> [f64; 3] {
    let (s, c) = alpha.sin_cos();
    let (s1, c1) = alpha1.sin_cos();
    let arm = alpha2 - alpha;
    let hx = s + arm * c; // h_x / R_b
    let jac = arm * c; // |dx/dα| / R_b
    let moment = 1.0 + c1 * (arm * s - c);
    [
        3.0 * moment * moment * jac / (2.0 * hx * hx * hx),
        1.2 * (1.0 + nu) * jac * c1 * c1 / hx,
        jac * s1 * s1 / (2.0 * hx),
    ]
}

/// Beam compliances of `gear`'s tooth loaded at force angle `alpha1`, with beam modulus
/// `e_beam` (E, or E/(1−ν²) for `tooth_modulus = "plane_strain"`) and face width `w`.
///
/// Involute part by the quadrature `rule` over α ∈ [−α1, α_top]; when R_f < R_b the straight root
/// segment is added in closed form (docs/model.md §3):
/// 1/K_b,root = [(1 − (R_f/R_b) cos α1 cos α3)³ − (1 − cos α1 cos α2)³] / (2EW cos α1 sin³α2),
/// 1/K_s,root = 1.2(1 + ν) cos²α1 d1 / (EW R_b sin α2), 1/K_a,root = sin²α1 d1 / (2EW R_b sin α2).
pub fn beam_compliance<I: Integrator>(
    gear: &Gear,
    alpha1: f64,
    e_beam: f64,
    w: f64,
    rule: &I,
) -> BeamCompliance {
    let alpha2 = gear.alpha2;
    let nu = gear.poisson_ratio;
    let ew = e_beam * w;
    let f = |a: f64| involute_integrand(a, alpha1, alpha2, nu);
    let [ib, is, ia] = rule.integrate(&f, -alpha1, gear.alpha_top());
    let mut out = BeamCompliance {
        bending: ib / ew,
        shear: is / ew,
        axial: ia / ew,
    };
    if let RootForm::Straight { alpha3, d1 } = gear.root_form {
        let (s1, c1) = alpha1.sin_cos();
        let rb = gear.base_radius;
        let rf = gear.root_radius;
        let sa2 = alpha2.sin();
        let top = 1.0 - (rf / rb) * c1 * alpha3.cos();
        let bottom = 1.0 - c1 * alpha2.cos();
        out.bending += (top.powi(3) - bottom.powi(3)) / (2.0 * ew * c1 * sa2.powi(3));
        out.shear += 1.2 * (1.0 + nu) * c1 * c1 * d1 / (ew * rb * sa2);
        out.axial += s1 * s1 * d1 / (2.0 * ew * rb * sa2);
    }
    out
}
