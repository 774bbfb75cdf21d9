//! Beam compliances of a tooth with a root crack (docs/model.md §19): the potential-energy integrals
//! of Eqs. (1)–(3) over the cracked section of Tian (2004), Wu, Zuo & Parey (2008) and Chen &
//! Shao (2011), continued past the tooth centre line as in Mohammed, Rantatalo & Aidanpää (2013).
//!
//! The crack starts on the root chord (the clamped section of docs/model.md §3) at the root of the
//! loaded flank, the tension side of the bent tooth, and runs into the tooth at the angle ν to
//! the centre line, straight, to the depth q. Its tip lies at the signed distance
//!
//! h_q = h_c − q sin ν,      h_c = S_f/2 (the half thickness of the root chord),
//!
//! from the centre line, positive on the loaded side. Following those authors, the material
//! between the crack and the "limit line" — the line through the crack tip parallel to the
//! centre line, up to where it meets the loaded flank — carries no stress. A section whose half
//! thickness h_x exceeds h_q is therefore reduced to the part between the crack-tip line and the
//! opposite flank:
//!
//! I_x = (h_q + h_x)³ W / 12,   A_x = (h_q + h_x) W              (h_x > h_q)
//! I_x = 2 h_x³ W / 3,          A_x = 2 h_x W                    (h_x ≤ h_q, intact)
//!
//! (Chen & Shao 2011, case h_q ≥ 0), with the moment arm of Eq. (1) unchanged (the neutral-axis
//! shift of the reduced section is neglected, as in those papers). The integrand of the healthy
//! tooth is multiplied by 8 h_x³/(h_q + h_x)³ (bending) and 2 h_x/(h_q + h_x) (shear, axial) on
//! the cracked sections.
//!
//! **Past the centre line** (h_q < 0, q > h_c / sin ν): the crack continues straight on the
//! other side and its tip lies at h_q2 = −h_q = q sin ν − h_c beyond the centre line. The
//! crack-tip line parallel to the centre line now never meets the loaded flank, so every section
//! from the root chord to the load point keeps only the part between that line and the opposite
//! flank, of height h_x − h_q2 = h_x + h_q: the same formulas with h_q < 0 on the whole tooth,
//! I_x = (h_x − h_q2)³W/12 (after Mohammed et al. 2013, reviewed by Ma et al. 2015; written from
//! the description of that model, not checked against the original, docs/model.md §19). Both cases are one expression in q, so the compliances are continuous
//! in the depth across the centre line. The model ends where the crack-tip line leaves the
//! tooth: a section with h_x + h_q ≤ 0 would have no material, the tooth above it being cut
//! off. [`max_crack_depth`] is that limit, h_q > −h_min with h_min the thinnest section from the
//! root chord to the tip circle; validation refuses cracks at or beyond it.

use crate::geometry::{Gear, RootForm};
use crate::numerics::quadrature::Integrator;
use crate::stiffness::beam::{involute_integrand, BeamCompliance};

/// Half thickness of the root chord h_c = S_f / 2 (m), where the crack starts.
pub fn crack_start_half_thickness(gear: &Gear) -> f64 {
    0.5 * gear.root_thickness
}

/// Distance of the crack tip from the tooth centre line, h_q = h_c − q sin ν (m), for a crack
/// of depth q (m) at the angle ν (rad) to the centre line (Chen & Shao 2011).
pub fn crack_tip_offset(gear: &Gear, depth: f64, angle: f64) -> f64 {
    crack_start_half_thickness(gear) - depth * angle.sin()
}

/// Depth (m) at which the crack tip reaches the tooth centre line at the angle ν,
/// q = h_c / sin ν (h_q = 0; "crack level 100 %" of Wu et al. 2008).
pub fn centre_line_crack_depth(gear: &Gear, angle: f64) -> f64 {
    crack_start_half_thickness(gear) / angle.sin()
}

/// Half thickness (m) of the thinnest section of the beam model of docs/model.md §3 from the
/// root chord to the tip circle: h = R_b[sin α + (α2 − α) cos α] is unimodal on the involute
/// (largest at α = 0, dh/dα = −R_b(α2 − α) sin α), so the smallest value lies at the tip
/// (α = −α1,tip, tan of the tip pressure angle minus α2), at the base circle (α = α2, also the
/// straight root segment's h_b) or at the lower end α_top of the integration (extended
/// involute).
pub fn min_section_half_thickness(gear: &Gear) -> f64 {
    if gear.internal {
        // A ring tooth thickens monotonically from its tip out to its root.
        return gear.tip_half_thickness();
    }
    let rb = gear.base_radius;
    let a2 = gear.alpha2;
    let h = |a: f64| rb * (a.sin() + (a2 - a) * a.cos());
    let ra = gear.tip_radius;
    let alpha1_tip = (ra * ra - rb * rb).max(0.0).sqrt() / rb - a2;
    let top = gear.alpha_top();
    let mut m = h(-alpha1_tip).min(h(top));
    if top >= a2 {
        m = m.min(h(a2));
    }
    m
}

/// Smallest ligament the cracked-beam model is used for, as a fraction of the thinnest
/// section's half thickness h_min: 1 %. The section factors grow as (h_q + h_x)⁻³, so as the
/// ligament h_q + h_min vanishes the compliance integrals are dominated by round-off (seen on
/// the Table 1 pinion at 45°: K_mesh non-monotonic from 99.95 % of the geometric limit and not
/// finite from 99.99 %, accepted and then a crash); a tooth hanging on 1 % of its thinnest
/// section has as good as broken off (`broken_tooth` models that).
pub const MIN_LIGAMENT_FRACTION: f64 = 0.01;

/// Deepest crack (m) the limit-line model describes at the angle ν (exclusive): the crack-tip
/// line must stay inside every section up to the tip circle with a ligament of at least
/// [`MIN_LIGAMENT_FRACTION`] of the thinnest, h_q = h_c − q sin ν > −(1 − 0.01) h_min, so
/// q < (h_c + 0.99 h_min) / sin ν ([`min_section_half_thickness`]). Up to h_c / sin ν the tip is
/// on the loaded side of the centre line ([`centre_line_crack_depth`]); beyond, it has passed it.
pub fn max_crack_depth(gear: &Gear, angle: f64) -> f64 {
    (crack_start_half_thickness(gear)
        + (1.0 - MIN_LIGAMENT_FRACTION) * min_section_half_thickness(gear))
        / angle.sin()
}

pub use crate::stiffness::beam::section_factors;

/// Involute parameter α_g ∈ [−α1, min(0, α_top)] where the flank's half thickness
/// h_x = R_b[sin α + (α2 − α) cos α] equals h_q (h_x grows with α for α < 0), by bisection;
/// None when the whole involute interval is cracked (h at the load point ≥ h_q, always the case
/// for a crack past the centre line, h_q < 0).
fn limit_line_parameter(gear: &Gear, alpha1: f64, hq: f64) -> Option<f64> {
    let rb = gear.base_radius;
    let a2 = gear.alpha2;
    let hx = |a: f64| rb * (a.sin() + (a2 - a) * a.cos());
    let lo0 = -alpha1;
    let hi0 = gear.alpha_top().min(0.0);
    if hx(lo0) >= hq || hi0 <= lo0 {
        return None;
    }
    if hx(hi0) <= hq {
        // Not reached on the rising branch: every section above is thinner than h_q (cannot
        // happen for h_q < h_c, kept total).
        return Some(gear.alpha_top());
    }
    Some(crate::numerics::bisect(&|a| hx(a) - hq, lo0, hi0))
}

/// Beam compliances (m/N) of `gear`'s tooth loaded at force angle `alpha1`, with a root crack
/// whose tip lies at the signed distance `hq` from the centre line (see the module docs; Chen &
/// Shao 2011; h_q < 0 past the centre line, Mohammed et al. 2013): Eqs. (1)–(3) with I_x, A_x
/// of the cracked section where h_x > h_q. Involute part by `rule`,
/// split at the limit line α_g; the straight root segment (R_f < R_b, constant h_x = h_b = h_c)
/// in the closed forms of docs/model.md §3 times the constant factors of [`section_factors`].
/// With h_q = h_c the factors are 1 on the root segment and the result is the healthy tooth's
/// up to round-off. An internal gear's tooth: [`crate::stiffness::internal::cracked_beam_compliance`].
pub fn cracked_beam_compliance<I: Integrator>(
    gear: &Gear,
    alpha1: f64,
    e_beam: f64,
    w: f64,
    hq: f64,
    rule: &I,
) -> BeamCompliance {
    if gear.internal {
        return crate::stiffness::internal::cracked_beam_compliance(
            gear, alpha1, e_beam, w, hq, rule,
        );
    }
    let alpha2 = gear.alpha2;
    let nu = gear.poisson_ratio;
    let rb = gear.base_radius;
    let ew = e_beam * w;
    let healthy = |a: f64| involute_integrand(a, alpha1, alpha2, nu);
    let cracked = |a: f64| {
        let hx = rb * (a.sin() + (alpha2 - a) * a.cos());
        let f = section_factors(hx, hq);
        let v = involute_integrand(a, alpha1, alpha2, nu);
        [v[0] * f[0], v[1] * f[1], v[2] * f[2]]
    };
    let top = gear.alpha_top();
    let [ib, is, ia] = match limit_line_parameter(gear, alpha1, hq) {
        None => rule.integrate(&cracked, -alpha1, top),
        Some(ag) => {
            let h = rule.integrate(&healthy, -alpha1, ag);
            let c = if top > ag {
                rule.integrate(&cracked, ag, top)
            } else {
                [0.0; 3]
            };
            [h[0] + c[0], h[1] + c[1], h[2] + c[2]]
        }
    };
    let mut out = BeamCompliance {
        bending: ib / ew,
        shear: is / ew,
        axial: ia / ew,
    };
    if let RootForm::Straight { alpha3, d1 } = gear.root_form {
        let (s1, c1) = alpha1.sin_cos();
        let rf = gear.root_radius;
        let sa2 = alpha2.sin();
        let f = section_factors(rb * sa2, hq);
        let top = 1.0 - (rf / rb) * c1 * alpha3.cos();
        let bottom = 1.0 - c1 * alpha2.cos();
        out.bending += f[0] * (top.powi(3) - bottom.powi(3)) / (2.0 * ew * c1 * sa2.powi(3));
        out.shear += f[1] * 1.2 * (1.0 + nu) * c1 * c1 * d1 / (ew * rb * sa2);
        out.axial += f[2] * s1 * s1 * d1 / (2.0 * ew * rb * sa2);
    }
    out
}

/// A crack over part of the face (width w_c of W, from one end, uniform depth): the face slices
/// act in parallel (Chen & Shao 2011, who slice the tooth along its width), so each stiffness
/// 1/c is the width-weighted mean of the cracked and intact stiffness per unit width:
/// 1/c_j = (w_c/W)/c_j,cracked + (1 − w_c/W)/c_j,intact, for j = bending, shear, axial
/// separately. `fraction` = w_c/W ∈ (0, 1]; 1 returns the cracked compliances unchanged.
pub fn face_averaged(
    cracked: BeamCompliance,
    intact: BeamCompliance,
    fraction: f64,
) -> BeamCompliance {
    if fraction >= 1.0 {
        return cracked;
    }
    let mix = |c: f64, h: f64| 1.0 / (fraction / c + (1.0 - fraction) / h);
    BeamCompliance {
        bending: mix(cracked.bending, intact.bending),
        shear: mix(cracked.shear, intact.shear),
        axial: mix(cracked.axial, intact.axial),
    }
}
