//! ISO 6336-1:2006 method B tooth stiffness of a spur pair (clause 9, "Tooth stiffness
//! parameters c′ and c_γ"): a familiar anchor for the analytical model's mesh stiffness.
//!
//! - Theoretical single stiffness (9.3.1, Eq. 94/95): c′_th = 1/q′ with the minimum flexibility
//!   q′ = C1 + C2/z_n1 + C3/z_n2 + C4 x1 + C5 x1/z_n1 + C6 x2 + C7 x2/z_n2 + C8 x1² + C9 x2²
//!   (mm·µm/N; Table 8 coefficients; z_n = z for spur gears).
//! - Single stiffness (9.3.1, Eq. 96): c′ = c′_th C_M C_R C_B cos β, with C_M = 0.8 (9.3.2,
//!   measured-to-theoretical correction), C_R the gear-blank factor (9.3.3), C_B the basic-rack
//!   factor (9.3.4): C_B = [1 + 0.5(1.2 − h_fP/m)][1 − 0.02(20° − α_Pn)], the mean of pinion and
//!   gear when their racks differ. β = 0 here (spur).
//! - Material (9.3.1 note / 9.1): the values hold for steel/steel; other materials scale by
//!   E/E_st, E = 2E1E2/(E1 + E2), E_st = 206 000 N/mm². (This ratio, 206.8/206 for the paper's
//!   Table 1, is what turns the standard's 13.55 into the 13.60 N/(mm·µm) quoted in docs/model.md §10.)
//! - Low load (9.3.1, Eq. 97): for F_t K_A/b < 100 N/mm, c′ is multiplied by
//!   (F_t K_A/b / 100 N/mm)^0.25; F_t = T0/R (nominal tangential force at the reference circle),
//!   K_A = 1 here.
//! - Mesh stiffness (9.4, Eq. 99): c_γα = c′(0.75 ε_α + 0.25) (spur: c_γ = c_γα).
//!
//! C_R (9.3.3): C_R = 1 + ln(b_s/b)/(5 e^{s_R/(5 m_n)}) for webbed blanks (0.2 ≤ b_s/b ≤ 1.2,
//! s_R/m_n ≥ 1), 1 for solid discs. gearmesh's gears are solid discs with a hub bore: the web is
//! the full face width (b_s = b), so C_R = 1 whatever the rim thickness s_R = R_f − r_int. The
//! standard has no bore term; [`rim_factor`] evaluates the formula for a webbed blank if needed.

use crate::geometry::GearPair;

/// Table 8 of ISO 6336-1:2006: C1 … C9 of q′ (mm·µm/N).
pub const Q_COEFFS: [f64; 9] = [
    0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182,
];
/// C_M, the correction of the theoretical to the measured stiffness (9.3.2).
pub const C_M: f64 = 0.8;
/// E_st, the modulus the standard's stiffness values assume (N/mm² → Pa).
pub const E_STEEL: f64 = 206_000e6;
/// The line load below which the low-load correction applies (N/mm).
pub const LOW_LOAD_N_PER_MM: f64 = 100.0;

/// Minimum tooth flexibility q′ (mm·µm/N), ISO 6336-1 Eq. 95 (external gears, z_n = z).
pub fn flexibility_q(z1: f64, z2: f64, x1: f64, x2: f64) -> f64 {
    let c = Q_COEFFS;
    c[0] + c[1] / z1
        + c[2] / z2
        + c[3] * x1
        + c[4] * x1 / z1
        + c[5] * x2
        + c[6] * x2 / z2
        + c[7] * x1 * x1
        + c[8] * x2 * x2
}

/// Basic-rack factor C_B = [1 + 0.5(1.2 − h_fP/m)][1 − 0.02(20° − α_Pn)] (9.3.4, Eq. 98), α in
/// degrees.
pub fn rack_factor(dedendum_coeff: f64, pressure_angle_deg: f64) -> f64 {
    (1.0 + 0.5 * (1.2 - dedendum_coeff)) * (1.0 - 0.02 * (20.0 - pressure_angle_deg))
}

/// Gear-blank factor C_R = 1 + ln(b_s/b)/(5 e^{s_R/(5 m_n)}) (9.3.3) for a web of thickness b_s in
/// a face width b with rim thickness s_R (lengths in one unit, module m_n in the same); 1 for
/// b_s = b (a solid disc).
pub fn rim_factor(web_over_face: f64, rim_thickness: f64, module: f64) -> f64 {
    1.0 + web_over_face.ln() / (5.0 * (rim_thickness / (5.0 * module)).exp())
}

/// The ISO 6336-1 method B stiffness of a pair and the factors it is built from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct IsoStiffness {
    /// q′ (mm·µm/N).
    pub q_min: f64,
    /// c′_th = 1/q′ (N/(mm·µm)).
    pub c_th: f64,
    /// C_M.
    pub c_m: f64,
    /// C_R (1: solid discs).
    pub c_r: f64,
    /// C_B (mean of pinion and gear).
    pub c_b: f64,
    /// E/E_st (material ratio, 1 for steel of 206 GPa).
    pub material_ratio: f64,
    /// Line load F_t/b (N/mm), F_t = T0/R_p.
    pub line_load_n_per_mm: f64,
    /// Low-load factor (F_t/b/100)^0.25 below 100 N/mm, else 1.
    pub low_load_factor: f64,
    /// Single stiffness c′ (N/(mm·µm)).
    pub c_single: f64,
    /// Mesh stiffness c_γα = c′(0.75 ε_α + 0.25) (N/(mm·µm)).
    pub c_mesh: f64,
    /// c′ for the face width (N/m).
    pub c_single_n_per_m: f64,
    /// c_γα for the face width (N/m).
    pub c_mesh_n_per_m: f64,
    /// c_γβ = 0.85 c_γα (N/(mm·µm)) of a helical pair (ISO 6336-1:2019 Eq. 116); None for spur.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub c_gamma_beta: Option<f64>,
}

/// ISO 6336-1:2006 method B for `pair` under pinion torque `torque` (N·m), K_A = 1, solid discs.
/// h_fP/m of each gear is its dedendum coefficient ha* + c* (the rack that cuts its root circle);
/// ε_α is the pair's transverse contact ratio.
///
/// Helical pairs (docs/model.md §22.7): q′ with the virtual numbers of teeth z_n = z/(cos² β_b
/// cos β) (Eq. 95 note) and the normal profile shifts, C_B with the normal pressure angle and the
/// normal dedendum coefficient, c′ × cos β (Eq. 96); c_γα = c′(0.75 ε_α + 0.25) (Eq. 99) and
/// c_γβ = 0.85 c_γα (ISO 6336-1:2019 Eq. 116). The gears' coefficients are stored transverse
/// (× cos β, [`crate::geometry::helical`]), so they are divided by cos β here.
pub fn method_b(pair: &GearPair, torque: f64) -> IsoStiffness {
    let (p, g) = (&pair.pinion, &pair.gear);
    let h = &pair.helix;
    let (zn, normal, alpha) = if h.is_spur() {
        (1.0, 1.0, pair.pressure_angle.to_degrees())
    } else {
        let cb = h.base_helix_angle.cos();
        (
            cb * cb * h.helix_angle.cos(),
            h.helix_angle.cos(),
            h.normal_pressure_angle.to_degrees(),
        )
    };
    // An internal gear enters q′ with z_n2 = ∞ (ISO 6336-1:2006 §9.3.1).
    let z2 = if g.internal {
        f64::INFINITY
    } else {
        f64::from(g.teeth) / zn
    };
    let q_min = flexibility_q(
        f64::from(p.teeth) / zn,
        z2,
        p.profile_shift / normal,
        g.profile_shift / normal,
    );
    let c_th = 1.0 / q_min;
    let c_b = 0.5
        * (rack_factor((p.addendum_coeff + p.tip_clearance_coeff) / normal, alpha)
            + rack_factor((g.addendum_coeff + g.tip_clearance_coeff) / normal, alpha));
    let e = 2.0 * p.youngs_modulus * g.youngs_modulus / (p.youngs_modulus + g.youngs_modulus);
    let material_ratio = e / E_STEEL;
    let width_mm = pair.face_width * 1e3;
    let line_load = torque.abs() / p.pitch_radius / width_mm;
    let low_load_factor = if line_load < LOW_LOAD_N_PER_MM {
        (line_load / LOW_LOAD_N_PER_MM).powf(0.25)
    } else {
        1.0
    };
    let c_r = 1.0;
    let c_single = c_th * C_M * c_r * c_b * material_ratio * low_load_factor * normal;
    let c_mesh = c_single * (0.75 * pair.contact_ratio + 0.25);
    let c_face = (!h.is_spur()).then_some(0.85 * c_mesh);
    // N/(mm·µm) × mm of face = N/µm = 1e6 N/m.
    let to_n_per_m = width_mm * 1e6;
    IsoStiffness {
        q_min,
        c_th,
        c_m: C_M,
        c_r,
        c_b,
        material_ratio,
        line_load_n_per_mm: line_load,
        low_load_factor,
        c_single,
        c_mesh,
        c_single_n_per_m: c_single * to_n_per_m,
        c_mesh_n_per_m: c_mesh * to_n_per_m,
        c_gamma_beta: c_face,
    }
}

/// Helix-modification factor B2 of ISO 6336-1:2019 Table 7 (Eq. 50) on the mesh misalignment f_ma:
/// 1 without lead modification, 0.5 with crowning (with or without end relief), 0.7 with end
/// relief only. gearmesh has no helix correction or shaft bending (f_sh = 0), so B1 does not enter.
pub fn helix_modification_factor(crowned: bool, end_relieved: bool) -> f64 {
    match (crowned, end_relieved) {
        (true, _) => 0.5,
        (false, true) => 0.7,
        (false, false) => 1.0,
    }
}

/// ISO 6336-1:2019 method C face load factor K_Hβ and the quantities it is built from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FaceLoadFactorC {
    /// Mesh misalignment f_ma: the given `[pair.misalignment] slope_um` (µm).
    pub f_ma_um: f64,
    /// B2 of Table 7 ([`helix_modification_factor`]).
    pub b2: f64,
    /// Initial equivalent misalignment F_βx = max(B2 f_ma, F_βx,min) (µm), F_βx,min = 0.005 F_m/b.
    pub f_beta_x_um: f64,
    /// Effective equivalent misalignment F_βy = F_βx − y_β with y_β = 0 (no running-in) (µm).
    pub f_beta_y_um: f64,
    /// c_γβ = 0.85 c_γα (N/(mm·µm)).
    pub c_gamma_beta: f64,
    /// F_m/b = F_t K_A K_v/b with K_A = K_v = 1 (N/mm).
    pub line_load_n_per_mm: f64,
    /// K_Hβ: 1 + F_βy c_γβ/(2F_m/b) up to 2 (Eq. 41), √(2F_βy c_γβ/(F_m/b)) beyond (Eq. 42).
    pub k_h_beta: f64,
}

/// ISO 6336-1:2019 method C (§7.6) K_Hβ of `pair` under pinion torque `torque` (N·m) with the
/// mesh misalignment `f_ma` (m) and the lead modifications: F_βx = B2 f_ma (Eq. 50 with f_sh = 0,
/// B2 from Table 7), at least F_βx,min = 0.005 F_m/b µm (Eq. 51, the 0.5 f_Hβ bound not applied:
/// gearmesh has no helix tolerance), F_βy = F_βx (y_β = 0: the model's flanks are not run in),
/// c_γβ = 0.85 c_γα ([`method_b`]), then Eq. 41/42 (docs/model.md §22.6).
pub fn face_load_factor_c(
    pair: &GearPair,
    torque: f64,
    f_ma: f64,
    crowned: bool,
    end_relieved: bool,
) -> FaceLoadFactorC {
    let iso = method_b(pair, torque);
    let line_load = iso.line_load_n_per_mm;
    let c_gamma_beta = 0.85 * iso.c_mesh;
    let f_ma_um = f_ma.abs() * 1e6;
    let b2 = helix_modification_factor(crowned, end_relieved);
    let f_beta_x_um = (b2 * f_ma_um).max(0.005 * line_load);
    let f_beta_y_um = f_beta_x_um;
    let x = f_beta_y_um * c_gamma_beta / line_load;
    let k_h_beta = if x <= 2.0 {
        1.0 + 0.5 * x
    } else {
        (2.0 * x).sqrt()
    };
    FaceLoadFactorC {
        f_ma_um,
        b2,
        f_beta_x_um,
        f_beta_y_um,
        c_gamma_beta,
        line_load_n_per_mm: line_load,
        k_h_beta,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Analysis, InputSpec};

    fn table1() -> Analysis {
        Analysis::try_from(&InputSpec::paper_table1()).unwrap()
    }

    #[test]
    fn table1_matches_the_quoted_values() {
        // docs/model.md §10: c′ = 13.60, c_γα = 20.88 N/(mm·µm), 2.72e8 and 4.18e8 N/m (W = 20 mm).
        // Independent hand calculation: q′ = 0.04723 + (0.15551 + 0.25791)/40 = 0.0575655,
        // c′ = 0.8·0.975·(206.8/206)/q′ = 13.60240; ε_α = 1.7135336 → ×1.5351502 = 20.88173.
        let a = table1();
        let iso = method_b(a.pair(), 40.0);
        assert!((iso.q_min - 0.0575655).abs() < 1e-9, "{iso:?}");
        assert!((iso.c_b - 0.975).abs() < 1e-12);
        assert_eq!(
            iso.low_load_factor, 1.0,
            "F_t/b = 100 N/mm exactly: no correction"
        );
        assert!((iso.c_single - 13.60240).abs() < 1e-4, "{iso:?}");
        assert!((iso.c_mesh - 20.88173).abs() < 1e-4, "{iso:?}");
        // The quoted rounded values, to their last digit.
        assert!((iso.c_single - 13.60).abs() < 0.005);
        assert!((iso.c_mesh - 20.88).abs() < 0.005);
        assert!((iso.c_single_n_per_m - 2.72e8).abs() < 0.005e8);
        assert!((iso.c_mesh_n_per_m - 4.18e8).abs() < 0.005e8);
    }

    #[test]
    fn low_load_correction_below_100_n_per_mm() {
        // 20 N·m: F_t/b = 50 N/mm, factor 0.5^0.25 = 0.840896.
        let a = table1();
        let full = method_b(a.pair(), 40.0);
        let low = method_b(a.pair(), 20.0);
        assert!((low.line_load_n_per_mm - 50.0).abs() < 1e-9);
        assert!((low.c_single / full.c_single - 0.5f64.powf(0.25)).abs() < 1e-12);
        // Above 100 N/mm the stiffness does not depend on the load.
        assert_eq!(method_b(a.pair(), 120.0).c_single, full.c_single);
    }

    #[test]
    fn factors_follow_the_standard() {
        // C_B = 1 for h_fP/m = 1.2 and α = 20°; 0.975·0.9 for 1.25 and 15°.
        assert!((rack_factor(1.2, 20.0) - 1.0).abs() < 1e-15);
        assert!((rack_factor(1.25, 15.0) - 0.975 * 0.9).abs() < 1e-15);
        // C_R = 1 for a solid disc, < 1 for a thin web on a thin rim: ln 0.5/(5 e^0.6).
        assert_eq!(rim_factor(1.0, 3.0, 1.0), 1.0);
        let cr = rim_factor(0.5, 3.0, 1.0);
        assert!((cr - (1.0 + 0.5f64.ln() / (5.0 * 0.6f64.exp()))).abs() < 1e-15);
        // q′ with shifts: the C4..C9 terms enter with their signs.
        let q = flexibility_q(20.0, 50.0, 0.5, -0.5);
        let hand = 0.04723 + 0.15551 / 20.0 + 0.25791 / 50.0 - 0.00635 * 0.5 - 0.11654 * 0.5 / 20.0
            + 0.00193 * 0.5
            + 0.24188 * 0.5 / 50.0
            + 0.00529 * 0.25
            + 0.00182 * 0.25;
        assert!((q - hand).abs() < 1e-15);
    }
    #[test]
    fn method_c_face_load_factor_by_hand() {
        // Table 1 pair at 40 N·m: F_m/b = 100 N/mm, c_γα = 20.88173 (above), c_γβ = 17.74947.
        // 10 µm, no modification: x = 10·17.74947/100 = 1.774947 ≤ 2, K_Hβ = 1.8874735 (Eq. 41).
        let a = table1();
        let k = face_load_factor_c(a.pair(), 40.0, 10e-6, false, false);
        assert!((k.c_gamma_beta - 0.85 * 20.88173).abs() < 1e-4, "{k:?}");
        assert!((k.k_h_beta - 1.8874735).abs() < 1e-5, "{k:?}");
        // 15 µm: x = 2.662421 > 2, K_Hβ = √5.324842 = 2.307562 (Eq. 42); the two branches meet
        // at x = 2 (K_Hβ = 2 on both).
        let k = face_load_factor_c(a.pair(), 40.0, 15e-6, false, false);
        assert!((k.k_h_beta - 2.307562).abs() < 1e-5, "{k:?}");
        // Crowned: B2 = 0.5 halves F_βx (15 → 7.5 µm): K_Hβ = 1 + 7.5·17.74947/200 = 1.665605.
        let k = face_load_factor_c(a.pair(), 40.0, 15e-6, true, false);
        assert_eq!(k.f_beta_x_um, 7.5);
        assert!((k.k_h_beta - 1.665605).abs() < 1e-5, "{k:?}");
        // Aligned: F_βx,min = 0.005·100 = 0.5 µm, K_Hβ = 1 + 0.5·17.74947/200 = 1.0443737.
        let k = face_load_factor_c(a.pair(), 40.0, 0.0, false, false);
        assert_eq!(k.f_beta_x_um, 0.5);
        assert!((k.k_h_beta - 1.0443737).abs() < 1e-6, "{k:?}");
        assert_eq!(helix_modification_factor(false, true), 0.7);
    }
}
