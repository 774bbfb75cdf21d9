//! Mesh phasing of a planetary set (docs/model.md §26.2): the phase of every sun–planet and
//! planet–ring mesh relative to the sun–planet mesh of planet 1, after Parker & Lin (2004),
//! "Mesh phasing relationships in planetary and epicyclic gears", J. Mech. Des. 126:365–370.
//!
//! Conventions. Planet angles ψ_n (rad) are measured from planet 1 in the sense in which the sun
//! turns relative to the carrier. A phase γ (mesh cycles, in [0, 1)) is a lag: the mesh's
//! function of time is that of the reference mesh delayed by γ mesh periods,
//! k_n(τ) = k_1(τ − γ), τ in mesh cycles of the set.

use std::f64::consts::PI;

use crate::geometry::GearPair;

/// Two phases closer than this (mesh cycles) to a whole number are that whole number: ψ_n given
/// in degrees with a few digits makes z ψ_n/(2π) an integer only to rounding.
pub const WHOLE_CYCLE: f64 = 1e-9;

/// x mod 1 in [0, 1), with values within [`WHOLE_CYCLE`] of an integer taken as 0.
pub fn cycle_fraction(x: f64) -> f64 {
    let f = x - x.floor();
    if f < WHOLE_CYCLE || 1.0 - f < WHOLE_CYCLE {
        0.0
    } else {
        f
    }
}

/// Sun–planet mesh n relative to sun–planet mesh 1: γ_sn = z_s ψ_n/(2π) mod 1 (Parker & Lin
/// 2004, the sign for the sun turning in the sense of increasing ψ relative to the
/// carrier). The sun's tooth pattern seen from planet n at time t is the one planet 1 saw when
/// the sun was ψ_n behind, i.e. z_s ψ_n/(2π) mesh cycles earlier.
pub fn sun_phase(sun_teeth: u32, psi: f64) -> f64 {
    cycle_fraction(f64::from(sun_teeth) * psi / (2.0 * PI))
}

/// Planet–ring mesh n relative to planet–ring mesh 1: γ_rn = −z_r ψ_n/(2π) mod 1 (Parker & Lin
/// 2004): the ring turns relative to the carrier against the sun, so its pattern reaches
/// planet n z_r ψ_n/(2π) mesh cycles before planet 1.
pub fn ring_phase(ring_teeth: u32, psi: f64) -> f64 {
    cycle_fraction(-f64::from(ring_teeth) * psi / (2.0 * PI))
}

/// The assembly condition for a planet at ψ (Parker & Lin 2004; Müller, Epicyclic Drive Trains,
/// 1982): (z_s + z_r) ψ/(2π) an integer, i.e. γ_sn ≡ γ_rn. Returns
/// (z_s + z_r) ψ/(2π) and whether it is whole (to [`WHOLE_CYCLE`] times the tooth sum, so that
/// degrees given to 6 digits pass).
pub fn assembly(sun_teeth: u32, ring_teeth: u32, psi: f64) -> (f64, bool) {
    let q = f64::from(sun_teeth + ring_teeth) * psi / (2.0 * PI);
    let tol = 1e-6_f64.max(WHOLE_CYCLE * q.abs());
    (q, (q - q.round()).abs() < tol)
}

/// Where in the engine's mesh cycle (which starts when a pair enters contact at A, docs/model.md
/// §1) a tooth pair passes the operating pitch point P: c_P = (s_P − s_A)/p_b mod 1 with
/// s_P = R_bp tan α_w (for an external and an internal pair alike: s runs from N1 toward P).
pub fn pitch_point_cycle(pair: &GearPair) -> f64 {
    let s_p = pair.pinion.base_radius * pair.working_pressure_angle.tan();
    cycle_fraction((s_p - pair.s_a) / pair.base_pitch)
}

/// Parker & Lin's sun–ring phase of one planet, from pitch-point passages: the ring–planet mesh
/// passes its pitch point Δ = z_p/2 − z_p (β_s + β_r)/(2π) mesh cycles (mod 1) after the
/// sun–planet mesh, where β = α2 − inv α_w is the planet's half tooth angle on the operating
/// pitch circle of each mesh (docs/model.md §2: α2 = π/(2z) + 2x tan α0/z + inv α0).
///
/// Derivation (docs/model.md §26.2): the two pitch points lie on the line of centres, π apart
/// on the planet; the sun drives the planet's flank that faces against its rotation, the planet
/// drives the ring with the flank that faces along it. A tooth with its centre at u passes P_s
/// with its trailing flank when u − β_s = U, and P_r with its leading flank when u + β_r = U + π,
/// a planet rotation π − β_s − β_r later, modulo the pitch 2π/z_p. Standard teeth (x = 0,
/// α_w = α0): Δ = (z_p − 1)/2 mod 1, i.e. 0 for odd and 1/2 for even z_p.
pub fn sun_ring_pitch_phase(sun_planet: &GearPair, planet_ring: &GearPair) -> f64 {
    let planet = &sun_planet.gear;
    let inv = |a: f64| a.tan() - a;
    let beta_s = planet.alpha2 - inv(sun_planet.working_pressure_angle);
    let beta_r = planet.alpha2 - inv(planet_ring.working_pressure_angle);
    let z = f64::from(planet.teeth);
    cycle_fraction(z / 2.0 - z * (beta_s + beta_r) / (2.0 * PI))
}

/// The phase of planet–ring mesh 1's engine cycle relative to sun–planet mesh 1's (both start
/// when a pair enters at A): γ_rs = c_P,s + Δ − c_P,r mod 1 with Δ of [`sun_ring_pitch_phase`]
/// and c_P of [`pitch_point_cycle`] for each pair.
pub fn sun_ring_phase(sun_planet: &GearPair, planet_ring: &GearPair) -> f64 {
    cycle_fraction(
        pitch_point_cycle(sun_planet) + sun_ring_pitch_phase(sun_planet, planet_ring)
            - pitch_point_cycle(planet_ring),
    )
}

/// The phases of a set with planets at `angles` (rad, planet 1 first): for each planet n the
/// lag of its sun–planet mesh, γ_sn, and of its planet–ring mesh, γ_rs + γ_rn (mod 1), both
/// relative to sun–planet mesh 1's engine cycle.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeshPhases {
    /// γ_sn (mesh cycles), one per planet.
    pub sun: Vec<f64>,
    /// γ_rs + γ_rn (mesh cycles), one per planet.
    pub ring: Vec<f64>,
    /// Parker & Lin's pitch-point sun–ring phase Δ of one planet (mesh cycles).
    pub sun_ring_pitch: f64,
    /// The engine-cycle sun–ring phase γ_rs (mesh cycles).
    pub sun_ring: f64,
}

impl MeshPhases {
    /// The phases of the set (teeth z_s, z_r; planets at `angles`, rad).
    pub fn new(sun_planet: &GearPair, planet_ring: &GearPair, angles: &[f64]) -> Self {
        let (zs, zr) = (sun_planet.pinion.teeth, planet_ring.gear.teeth);
        let sun_ring = sun_ring_phase(sun_planet, planet_ring);
        let psi0 = angles.first().copied().unwrap_or(0.0);
        Self {
            sun: angles.iter().map(|&a| sun_phase(zs, a - psi0)).collect(),
            ring: angles
                .iter()
                .map(|&a| cycle_fraction(sun_ring + ring_phase(zr, a - psi0)))
                .collect(),
            sun_ring_pitch: sun_ring_pitch_phase(sun_planet, planet_ring),
            sun_ring,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equally_spaced_phases_are_multiples_of_zs_over_n() {
        // z_s = 25, N = 4: ψ_n = (n−1)π/2, γ_sn = 25(n−1)/4 mod 1 = 0, 1/4, 1/2, 3/4 (sequential
        // phasing); z_r = 95: γ_rn = −95(n−1)/4 mod 1 =
        // 0, 1/4, 1/2, 3/4 too, as the assembly condition (25 + 95)/4 = 30 requires.
        for n in 0..4 {
            let psi = n as f64 * PI / 2.0;
            let want = (n as f64 * 0.25).fract();
            assert!((sun_phase(25, psi) - want).abs() < 1e-12);
            assert!((ring_phase(95, psi) - want).abs() < 1e-12);
            assert!(assembly(25, 95, psi).1);
        }
        // In phase: z_s = 24, N = 3.
        assert_eq!(sun_phase(24, 2.0 * PI / 3.0), 0.0);
        // (24 + 96)/7 is not whole: a planet at 360°/7 cannot be assembled.
        assert!(!assembly(24, 96, 2.0 * PI / 7.0).1);
    }

    #[test]
    fn degrees_with_rounding_assemble() {
        // ψ = 120.000000° for (24 + 96)/3 = 40: whole to rounding.
        assert!(assembly(24, 96, 120.000_000_1_f64.to_radians()).1);
        assert!(!assembly(24, 96, 121.0_f64.to_radians()).1);
    }
}
