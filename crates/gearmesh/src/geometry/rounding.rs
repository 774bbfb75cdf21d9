//! The part of the zero-backlash centre distance a0 that the rounding of the given numbers
//! explains (docs/model.md §2.1), used by `spec::rounding` and the backlash messages.

use super::{zero_backlash_pressure_angle, Gear};

/// Half a unit in the third decimal: shift coefficients as design reports and REXS files give
/// them (x to three decimals or more).
pub const SHIFT_ROUNDING: f64 = 0.0005;

/// Half a micrometre: a centre distance given to the micrometre (m).
pub const CENTER_DISTANCE_ROUNDING: f64 = 0.5e-6;

/// The part of a0 that rounding explains (m): δ = 0.5 µm + 2 · 0.0005 · |∂a0/∂x|, with
/// ∂a0/∂x = m_n sin α_t / sin α_wt0 for either gear's normal shift (differentiating
/// a0 = (R_b1 + R_b2)/cos α_wt0, inv α_wt0 = inv α_t ± 2 tan α_n Σx/(z2 ± z1), ISO 21771).
/// `module` and `pressure_angle` are transverse, `cos_beta` = cos β.
pub fn rounding_allowance(
    pinion: &Gear,
    gear: &Gear,
    module: f64,
    pressure_angle: f64,
    cos_beta: f64,
) -> Option<f64> {
    let aw = zero_backlash_pressure_angle(pinion, gear, pressure_angle)?;
    let da0_dx = module * cos_beta * pressure_angle.sin() / aw.sin();
    Some(CENTER_DISTANCE_ROUNDING + 2.0 * SHIFT_ROUNDING * da0_dx.abs())
}
