//! Fillet-foundation compliance, Eq. (5) (Sainsot, Velex & Duverger 2004; coefficients of
//! Xie et al. 2018 by default) — docs/model.md §4.

use super::fits::{self, eq6, eq7, in_domain};
use crate::geometry::Gear;

/// Which coefficient fit gives L, M, P, Q of Eq. (5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FilletModel {
    /// Table A.1 (Xie et al. 2018): Q by Eq. (6), L, M, P by Eq. (7); fitted 2 ≤ hf ≤ 5,
    /// 0.04 ≤ θf ≤ 0.08. The paper's choice and the default.
    #[default]
    Xie2018,
    /// The original fit of Sainsot et al. (2004), X* = A/θf² + B hf² + C hf/θf + D/θf + E hf + F;
    /// fitted 1.4 ≤ hf ≤ 7, 0.01 ≤ θf ≤ 0.12.
    Sainsot2004,
}

/// The L, M, P, Q coefficients of Eq. (5) for one gear.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FilletCoefficients {
    /// L.
    pub l: f64,
    /// M.
    pub m: f64,
    /// P.
    pub p: f64,
    /// Q.
    pub q: f64,
    /// Whether (hf, θf) is inside the fitted domain of the chosen model.
    pub in_fitted_range: bool,
}

impl FilletCoefficients {
    /// Evaluates the chosen fit at (hf, θf).
    pub fn new(model: FilletModel, hf: f64, theta_f: f64) -> Self {
        match model {
            FilletModel::Xie2018 => {
                let t = &fits::TABLE_A1;
                Self {
                    l: eq7(&t[0], hf, theta_f),
                    m: eq7(&t[1], hf, theta_f),
                    p: eq7(&t[2], hf, theta_f),
                    q: eq6(&t[3], hf, theta_f),
                    in_fitted_range: in_domain(hf, theta_f, fits::XIE_HF, fits::XIE_THETA_F),
                }
            }
            FilletModel::Sainsot2004 => {
                let t = &fits::SAINSOT;
                let x = |i: usize| fits::sainsot_form(&t[i], hf, theta_f);
                Self {
                    l: x(0),
                    m: x(1),
                    p: x(2),
                    q: x(3),
                    in_fitted_range: in_domain(
                        hf,
                        theta_f,
                        fits::SAINSOT_HF,
                        fits::SAINSOT_THETA_F,
                    ),
                }
            }
        }
    }

    /// The coefficients for `gear` (hf = R_f/r_int, θf of its root).
    pub fn for_gear(model: FilletModel, gear: &Gear) -> Self {
        Self::new(model, gear.hf(), gear.theta_f)
    }
}

/// Eq. (5): 1/K_f = (cos²α1/(W E)) [L (u_f/S_f)² + M (u_f/S_f) + P (1 + Q tan²α1)] (m/N).
///
/// E is the material's Young's modulus as given (the fits are plane-strain fits already).
pub fn fillet_compliance(
    c: &FilletCoefficients,
    alpha1: f64,
    u_f: f64,
    s_f: f64,
    e: f64,
    w: f64,
) -> f64 {
    let r = u_f / s_f;
    let cos1 = alpha1.cos();
    let tan1 = alpha1.tan();
    cos1 * cos1 / (w * e) * (c.l * r * r + c.m * r + c.p * (1.0 + c.q * tan1 * tan1))
}

/// The `fillet_fit_range` and `coupling_fit_range` warning texts: what lies outside which fit,
/// what that means for the numbers, and — for the fillet foundation under the Xie et al. fit —
/// that `model.fillet = "sainsot2004"` covers the gear when its wider domain does.
///
/// gearmesh does not switch fits by itself: the two fits give different compliances inside
/// both domains, so a silent switch would change results with the geometry; the warning says
/// when the other fit is the better choice and the user decides (docs/input.md).
pub fn fit_range_warning(
    name: &str,
    gear: &crate::geometry::Gear,
    fillet: FilletModel,
    coupling: bool,
) -> crate::problems::Warning {
    let (hf, tf) = (gear.hf(), gear.theta_f);
    let (fit, hr, tr) = match (coupling, fillet) {
        (true, _) => (
            "gear-body coupling fit of Xie et al. (2018)",
            fits::XIE_HF,
            fits::XIE_THETA_F,
        ),
        (false, FilletModel::Xie2018) => (
            "fillet-foundation fit of Xie et al. (2018, model.fillet = \"xie2018\")",
            fits::XIE_HF,
            fits::XIE_THETA_F,
        ),
        (false, FilletModel::Sainsot2004) => (
            "fillet-foundation fit of Sainsot et al. (2004)",
            fits::SAINSOT_HF,
            fits::SAINSOT_THETA_F,
        ),
    };
    let r = |x: f64| format!("{}", (x * 1e4).round() / 1e4);
    let hf_words = if gear.internal {
        "hf = R_f/(2R_f − R_o)"
    } else {
        "hf = R_f/r_int"
    };
    let hf_meaning = if gear.internal {
        "the ring's root radius over that of the external gear with the same rim thickness, docs/model.md §24.3"
    } else {
        "the root radius over the bore radius"
    };
    let mut message = format!(
        "{name}: {hf_words} = {} and θf = {} rad ({hf_meaning}, and half the angle of the tooth at its root) lie outside the {fit} ({} ≤ hf ≤ {}, {} ≤ θf ≤ {}); its polynomial is extrapolated there, so the {} compliance is less certain than inside the fitted range (the rest of the model is unaffected)",
        r(hf),
        r(tf),
        hr.0,
        hr.1,
        tr.0,
        tr.1,
        if coupling { "coupling" } else { "fillet-foundation" },
    );
    let sainsot_covers = in_domain(hf, tf, fits::SAINSOT_HF, fits::SAINSOT_THETA_F);
    if !coupling && fillet == FilletModel::Xie2018 && sainsot_covers {
        message.push_str(
            "; this gear lies inside the fit of Sainsot et al. (2004, 1.4 ≤ hf ≤ 7, 0.01 ≤ θf ≤ 0.12): set model.fillet = \"sainsot2004\" to use a fit that covers it",
        );
    } else if coupling {
        message.push_str(
            "; where the extrapolated fit would turn negative it is taken as zero (coupling through the body can only soften the mesh); no other coupling fit is available (model.coupling = false leaves coupling out)",
        );
    }
    crate::problems::Warning {
        code: if coupling {
            "coupling_fit_range"
        } else {
            "fillet_fit_range"
        },
        message,
    }
}
