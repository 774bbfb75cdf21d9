//! Real data is rounded (docs/model.md §2.1): a given centre distance that falls short of the
//! zero-backlash distance a0 by no more than the rounding of the given numbers explains is taken
//! as a0 (the teeth just touching), with the `backlash_rounding` note.

use crate::geometry::rounding::rounding_allowance;
use crate::geometry::{centre_base_radii, zero_backlash_pressure_angle, Gear};

/// The centre distance to build the pair with, and the given one when rounding made it a0:
/// (`a`, None) unless a0 − δ ≤ a < a0 (a0 < a ≤ a0 + δ for a ring), then (a0, Some(a)).
pub fn settle(
    a: Option<f64>,
    pinion: &Gear,
    gear: &Gear,
    module: f64,
    pressure_angle: f64,
    cos_beta: f64,
) -> (Option<f64>, Option<f64>) {
    let Some(given) = a else { return (None, None) };
    let (Some(aw), Some(delta)) = (
        zero_backlash_pressure_angle(pinion, gear, pressure_angle),
        rounding_allowance(pinion, gear, module, pressure_angle, cos_beta),
    ) else {
        return (a, None);
    };
    let a0 = centre_base_radii(pinion, gear) / aw.cos();
    let overlap = if gear.internal {
        given - a0
    } else {
        a0 - given
    };
    if overlap > a0 * crate::validation::CENTER_DISTANCE_TOLERANCE && overlap <= delta {
        (Some(a0), Some(given))
    } else {
        (a, None)
    }
}
