//! Beam compliances, Eqs. (1)–(3), of the rack-generated tooth (docs/model.md §12): the same
//! non-uniform cantilever as Chen & Shao (2011), integrated along the tooth centre line over
//! the true half thickness, from the root circle (where the fillet meets it tangentially) to the
//! load point.
//!
//! With y the coordinate along the centre line and h(y) the half thickness there, a unit force
//! along the line of action (force angle α1, tangent to the base circle) has the moment arm
//! R_b − y cos α1 about the centre-line point y, so
//!
//! 1/K_b = ∫ 3 (R_b − y cos α1)² / (2 E W h³) dy,
//! 1/K_s = ∫ 1.2 (1 + ν) cos²α1 / (E W h) dy,   1/K_a = ∫ sin²α1 / (2 E W h) dy,
//!
//! i.e. Eqs. (1)–(3) with I = 2h³W/3, A = 2hW, G = E/(2(1 + ν)). The integral is split at the
//! form circle: the involute part in the involute parameter α ∈ [−α1, α_form] (|dy/dα| =
//! R_b (α2 − α) cos α, the integrand of docs/model.md §3), the fillet in the generating rotation
//! φ ∈ [φ_t, φ_P] with (h, y) and dy/dφ from the envelope. Both parametrisations are analytic,
//! so Gauss–Legendre converges geometrically (tested).

use crate::geometry::{Gear, GeneratedTooth, RootForm};
use crate::numerics::quadrature::Integrator;
use crate::stiffness::beam::{
    beam_compliance as chen_shao_beam, section_integrand, BeamCompliance,
};

/// The two parts of the generated tooth's beam integrals (without 1/(EW)): involute (load
/// point to form circle) and fillet (form circle to the root-circle tangency).
pub fn beam_integrals<I: Integrator>(
    tooth: &GeneratedTooth,
    alpha1: f64,
    nu: f64,
    rule: &I,
) -> ([f64; 3], [f64; 3]) {
    let rb = tooth.base_radius;
    let alpha2 = tooth.alpha2;
    let inv_part = |a: f64| {
        let p = tooth.involute_point(a);
        let jac = rb * (alpha2 - a) * a.cos();
        section_integrand(p[1], p[0], rb, alpha1, nu).map(|v| v * jac)
    };
    let involute = rule.integrate(&inv_part, -alpha1, tooth.alpha_form);
    let fil_part = |phi: f64| {
        let (q, dq) = tooth.fillet_point(phi);
        section_integrand(q[1], q[0], rb, alpha1, nu).map(|v| v * dq[1])
    };
    // Integrated from the form circle (thinner end) to the root; dy/dφ > 0, so negate.
    let fillet = rule
        .integrate(&fil_part, tooth.phi_form, tooth.phi_root)
        .map(|v| -v);
    (involute, fillet)
}

/// Beam compliances of a generated tooth loaded at force angle `alpha1` (m/N), with beam modulus
/// `e_beam` (E, or E/(1 − ν²) for `tooth_modulus = "plane_strain"`), Poisson's ratio `nu` and
/// face width `w`.
pub fn beam_compliance<I: Integrator>(
    tooth: &GeneratedTooth,
    alpha1: f64,
    e_beam: f64,
    nu: f64,
    w: f64,
    rule: &I,
) -> BeamCompliance {
    let (i, f) = beam_integrals(tooth, alpha1, nu, rule);
    let ew = e_beam * w;
    BeamCompliance {
        bending: (i[0] + f[0]) / ew,
        shear: (i[1] + f[1]) / ew,
        axial: (i[2] + f[2]) / ew,
    }
}

/// Beam compliances of `gear`'s tooth by its tooth form: the generated tooth (this module), the
/// internal gear's ([`crate::stiffness::internal`]) or the paper's (Chen & Shao 2011, [`crate::stiffness::beam::beam_compliance`]).
pub fn tooth_beam_compliance<I: Integrator>(
    gear: &Gear,
    alpha1: f64,
    e_beam: f64,
    w: f64,
    rule: &I,
) -> BeamCompliance {
    match &gear.root_form {
        RootForm::Generated(t) => beam_compliance(t, alpha1, e_beam, gear.poisson_ratio, w, rule),
        RootForm::Internal { .. } => {
            crate::stiffness::internal::beam_compliance(gear, alpha1, e_beam, w, rule)
        }
        _ => chen_shao_beam(gear, alpha1, e_beam, w, rule),
    }
}
