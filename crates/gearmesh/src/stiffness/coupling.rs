//! Gear-body structure coupling between neighbouring loaded teeth, Eqs. (8)–(9)
//! (Xie et al. 2018; docs/model.md §5).

use super::fits::{self, eq6, eq7, in_domain, Row9};
use crate::geometry::Gear;

/// Which neighbour Xie's "tooth 2" is (docs/model.md §5, setting `coupling_side`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CouplingSide {
    /// Xie's tooth 2 lies on the side that the loaded flank of Xie's tooth 1 does not face
    /// (default; the structure plane-strain finite elements show). On the pinion, Xie's tooth 1
    /// is the tooth of pair k+1 and tooth 2 that of pair k; on the gear the reverse.
    #[default]
    Opposite,
    /// The reverse assignment on both gears.
    LoadedFlank,
}

/// The nine coefficients L…V of Eq. (8) (Table A.2) or Eq. (9) (Table A.3) at one (hf, θf).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CouplingRow {
    /// L, M, P, Q, R, S, T, U, V in this order.
    pub values: [f64; 9],
}

/// Rows M, Q, T, U use Eq. (6); L, P, R, S, V use Eq. (7) (docs/model.md §5).
const USES_EQ6: [bool; 9] = [false, true, false, true, false, false, true, true, false];

impl CouplingRow {
    /// Evaluates a table at (hf, θf).
    pub fn evaluate(table: &[Row9; 9], hf: f64, theta_f: f64) -> Self {
        let mut values = [0.0; 9];
        for (k, v) in values.iter_mut().enumerate() {
            *v = if USES_EQ6[k] {
                eq6(&table[k], hf, theta_f)
            } else {
                eq7(&table[k], hf, theta_f)
            };
        }
        Self { values }
    }
}

/// Both coefficient sets of one gear.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CouplingCoefficients {
    /// Table A.2 evaluated (for 1/K_f21, Eq. 8).
    pub eq8: CouplingRow,
    /// Table A.3 evaluated (for 1/K_f12, Eq. 9).
    pub eq9: CouplingRow,
    /// Whether (hf, θf) is inside 2 ≤ hf ≤ 5, 0.04 ≤ θf ≤ 0.08.
    pub in_fitted_range: bool,
}

impl CouplingCoefficients {
    /// The coefficients of `gear` (hf = R_f/r_int, θf).
    pub fn for_gear(gear: &Gear) -> Self {
        let (hf, tf) = (gear.hf(), gear.theta_f);
        Self {
            eq8: CouplingRow::evaluate(&fits::TABLE_A2, hf, tf),
            eq9: CouplingRow::evaluate(&fits::TABLE_A3, hf, tf),
            in_fitted_range: in_domain(hf, tf, fits::XIE_HF, fits::XIE_THETA_F),
        }
    }
}

/// A loaded tooth as the coupling formulas see it: force angle α and lever arm u (docs/model.md §3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToothLoad {
    /// Force angle α_k (rad).
    pub alpha: f64,
    /// u_k = R_b/cos α_k − x_r (m).
    pub u: f64,
}

/// Eq. (8): 1/K_f21, the LOA displacement at Xie's tooth 2 due to a unit LOA force on tooth 1:
/// (cos α1 cos α2/(W E)) [L1 u1u2/S_f² + (M1 tan α2 + P1) u1/S_f + (Q1 tan α1 + R1) u2/S_f
/// + (S1 tan α1 + T1) tan α2 + U1 tan α1 + V1].
pub fn eq8_displacement_at_2(
    c: &CouplingRow,
    t1: ToothLoad,
    t2: ToothLoad,
    s_f: f64,
    e: f64,
    w: f64,
) -> f64 {
    let [l, m, p, q, r, s, t, u, v] = c.values;
    let (ta1, ta2) = (t1.alpha.tan(), t2.alpha.tan());
    let (r1, r2) = (t1.u / s_f, t2.u / s_f);
    t1.alpha.cos() * t2.alpha.cos() / (w * e)
        * (l * r1 * r2
            + (m * ta2 + p) * r1
            + (q * ta1 + r) * r2
            + (s * ta1 + t) * ta2
            + u * ta1
            + v)
}

/// Eq. (9): 1/K_f12, the LOA displacement at Xie's tooth 1 due to a unit LOA force on tooth 2:
/// (cos α1 cos α2/(W E)) [L2 u1u2/S_f² + (M2 tan α1 + P2) u2/S_f + (Q2 tan α2 + R2) u1/S_f
/// + (S2 tan α2 + T2) tan α1 + U2 tan α2 + V2].
pub fn eq9_displacement_at_1(
    c: &CouplingRow,
    t1: ToothLoad,
    t2: ToothLoad,
    s_f: f64,
    e: f64,
    w: f64,
) -> f64 {
    let [l, m, p, q, r, s, t, u, v] = c.values;
    let (ta1, ta2) = (t1.alpha.tan(), t2.alpha.tan());
    let (r1, r2) = (t1.u / s_f, t2.u / s_f);
    t1.alpha.cos() * t2.alpha.cos() / (w * e)
        * (l * r1 * r2
            + (m * ta1 + p) * r2
            + (q * ta2 + r) * r1
            + (s * ta2 + t) * ta1
            + u * ta2
            + v)
}

/// The two coupling compliances of one gear between its teeth of adjacent pairs k (earlier,
/// nearer the pinion root) and k+1: (displacement at k due to force at k+1, displacement at k+1
/// due to force at k), with Xie's tooth 1/2 assigned per docs/model.md §5.
///
/// `xie_tooth1_is_later` is true when Xie's tooth 1 is the tooth of pair k+1 (pinion with
/// `opposite`, gear with `loaded_flank`).
///
/// Outside the fitted range (`c.in_fitted_range` false) a displacement the extrapolated fit
/// gives below zero is taken as zero: a load on one tooth moves its neighbour's load point the
/// same way through the body, so coupling can only soften the mesh, and zero (no coupling) is
/// the physical bound the fit has crossed (docs/model.md §20; the reported z = 200 gear gave
/// −2.9e-9 m/N and a mesh 2× stiffer than ISO). Inside the range the fit is used as published.
pub fn adjacent_pair_coupling(
    c: &CouplingCoefficients,
    earlier: ToothLoad,
    later: ToothLoad,
    xie_tooth1_is_later: bool,
    s_f: f64,
    e: f64,
    w: f64,
) -> (f64, f64) {
    let (at_earlier, at_later) = if xie_tooth1_is_later {
        // tooth 1 = later, tooth 2 = earlier: Eq. 8 is the displacement at the earlier tooth.
        let at_earlier = eq8_displacement_at_2(&c.eq8, later, earlier, s_f, e, w);
        let at_later = eq9_displacement_at_1(&c.eq9, later, earlier, s_f, e, w);
        (at_earlier, at_later)
    } else {
        let at_later = eq8_displacement_at_2(&c.eq8, earlier, later, s_f, e, w);
        let at_earlier = eq9_displacement_at_1(&c.eq9, earlier, later, s_f, e, w);
        (at_earlier, at_later)
    };
    if c.in_fitted_range {
        (at_earlier, at_later)
    } else {
        (at_earlier.max(0.0), at_later.max(0.0))
    }
}
