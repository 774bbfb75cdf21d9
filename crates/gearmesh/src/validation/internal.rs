//! The checks of an internal mesh that an external one does not need (docs/model.md §24.2):
//! where the pinion tip meets the ring, and the tip (trochoid) interference of the leaving
//! pinion tooth with the ring's tooth tips.

use crate::geometry::{inv, GearPair, Side};
use crate::problems::InputProblem;

/// The trochoid-interference margin of an internal pair (rad; ≥ 0 is free of interference):
///
/// θ1 z_p/z_g + inv α_w − inv α_a2 − θ2, with
/// θ1 = acos[(r_a2² − r_a1² − a²)/(2 a r_a1)] + inv α_a1 − inv α_w,
/// θ2 = acos[(a² + r_a2² − r_a1²)/(2 a r_a2)]
///
/// (KHK Technical Reference, internal gears; Colbourne, *The Geometry of Involute Gears*, 1987):
/// the angle by which the ring's tooth tip has passed the point where the two tip circles cross
/// when the pinion's tip corner, leaving the mesh, reaches it. `None` when the tip circles do not
/// cross (see [`tip_circle_overlap`] for the one way that happens in a mesh) or a tip circle lies
/// inside its base circle. Checked against rolling the teeth through the mesh
/// (`crates/gearmesh/tests/internal.rs`).
pub fn trochoid_margin(pair: &GearPair) -> Option<f64> {
    let (p, g) = (&pair.pinion, &pair.gear);
    let (ra1, ra2, a) = (p.tip_radius, g.tip_radius, pair.center_distance);
    let c1 = (ra2 * ra2 - ra1 * ra1 - a * a) / (2.0 * a * ra1);
    let c2 = (a * a + ra2 * ra2 - ra1 * ra1) / (2.0 * a * ra2);
    if !(c1.abs() <= 1.0 && c2.abs() <= 1.0) {
        return None;
    }
    let inv_w = inv(pair.working_pressure_angle);
    let inv_a1 = inv((p.base_radius / ra1).acos());
    let inv_a2 = inv((g.base_radius / ra2).acos());
    let theta1 = c1.acos() + inv_a1 - inv_w;
    let theta2 = c2.acos();
    let margin = theta1 * f64::from(p.teeth) / f64::from(g.teeth) + inv_w - inv_a2 - theta2;
    // NaN when a tip circle lies inside its base circle (refused by the tooth-form checks).
    margin.is_finite().then_some(margin)
}

/// How far the pinion's tip circle reaches beyond the ring's tip circle all around (m), when the
/// ring's tip circle lies wholly inside the pinion's: r_a1 − a − r_a2 > 0. Then every ring tooth,
/// wherever it stands, reaches into the pinion's tip circle, and the pinion's tip corners cut
/// through the ring's tips on every revolution (rolling the teeth shows the overlap; the tip
/// circles never cross, so the trochoid formula has no crossing point to measure from). Seen
/// with tooth differences of one (30/31 … 100/101, ring h_a* 0.9, x −0.25). `None` otherwise.
pub fn tip_circle_overlap(pair: &GearPair) -> Option<f64> {
    let (ra1, ra2, a) = (
        pair.pinion.tip_radius,
        pair.gear.tip_radius,
        pair.center_distance,
    );
    let overlap = ra1 - a - ra2;
    (pair.is_internal() && overlap > 0.0).then_some(overlap)
}

/// Checks an internal pair: the pinion tip must meet the ring on its involute (inside its root
/// circle), and the leaving pinion tooth must clear the ring's tooth tips (trochoid interference,
/// [`trochoid_margin`]). Nothing for an external pair.
pub(crate) fn check_internal(out: &mut Vec<InputProblem>, pair: &GearPair) {
    if !pair.is_internal() {
        return;
    }
    let g = &pair.gear;
    let roll_e = pair.roll_length(Side::Gear, pair.s_e);
    let r_e = g.base_radius.hypot(roll_e);
    if r_e > g.root_radius {
        out.push(InputProblem {
            key: "pinion.addendum_coeff".into(),
            value: crate::problems::shown(pair.pinion.addendum_coeff),
            message: format!(
                "the pinion tip meets the ring at radius {:.4} mm, beyond its root circle R_f = {:.4} mm: the ring's involute ends there; reduce the pinion addendum or the ring's dedendum shift",
                r_e * 1e3,
                g.root_radius * 1e3
            ),
            location: None,
        });
    }
    if let Some(overlap) = tip_circle_overlap(pair) {
        out.push(InputProblem {
            key: "gear.teeth".into(),
            value: g.teeth.to_string(),
            message: format!(
                "with pinion.teeth = {}: the ring's tip circle (r_a2 = {:.4} mm) lies wholly inside the pinion's tip circle (it reaches r_a1 − a = {:.4} mm from the ring's centre), so the teeth overlap by {:.4} mm all around (tip interference, docs/model.md §24.2); use a larger tooth difference, a shorter pinion addendum or a larger ring profile shift",
                pair.pinion.teeth,
                g.tip_radius * 1e3,
                (pair.pinion.tip_radius - pair.center_distance) * 1e3,
                overlap * 1e3
            ),
            location: None,
        });
    } else if let Some(margin) = trochoid_margin(pair) {
        if margin < 0.0 {
            out.push(InputProblem {
                key: "gear.teeth".into(),
                value: g.teeth.to_string(),
                message: format!(
                    "with pinion.teeth = {}: the leaving pinion tooth hits the ring's tooth tips (trochoid interference, margin {:.5} rad < 0, docs/model.md §24.2); use a larger tooth difference, a shorter pinion addendum or ring profile shift",
                    pair.pinion.teeth, margin
                ),
                location: None,
            });
        }
    }
}
