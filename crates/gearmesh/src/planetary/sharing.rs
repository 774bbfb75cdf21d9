//! Planet load sharing of a set with pin position errors (docs/model.md §26.3): a linear-spring
//! model of the set in which each planet's load path is its sun–planet and planet–ring mesh
//! springs in series, and a pin position error opens or closes a gap along that path.
//!
//! With the planet's rotation u_n eliminated (its torque balance makes both of its mesh forces
//! equal: F_n = k_sp δ_sn = k_rp δ_rn, both on the planet's base radius), the path's compression
//! is δ_sn + δ_rn = F_n/k_eq, k_eq = k_sp k_rp/(k_sp + k_rp), and from the mesh deflections of
//! Lin & Parker (1999, Eq. (1)) with the ring and carrier as datum
//!
//!   δ_sn + δ_rn = u_s + t_n·(x_s, y_s) − d_n,   t_n = (−sin ψ_sn, cos ψ_sn), ψ_sn = ψ_n − α_s,
//!   d_n = e_n (cos α_s + cos α_r) + ε_n (sin α_s − sin α_r),
//!
//! e_n the tangential pin error (positive in the sense the carrier turns when the sun drives it,
//! i.e. away from the sun's loaded flank) and ε_n the radial one (positive outward). The sun
//! turns by u_s (along its line of action) until Σ F_n = T_s/r_bs; a floating sun (no radial
//! stiffness) also translates by (x_s, y_s) until Σ F_n t_n = 0. A planet whose path opens
//! (F_n < 0) carries nothing and the others are solved again (active set). For a fixed sun this
//! gives F_n = T_s/(N r_bs) + k_eq (d̄ − d_n) while every planet is loaded.

use crate::numerics::dense::solve_flat;

/// The set as the load-sharing model sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct SharingModel {
    /// Mean sun–planet mesh stiffness k_sp (N/m).
    pub k_sun: f64,
    /// Mean planet–ring mesh stiffness k_rp (N/m).
    pub k_ring: f64,
    /// Working pressure angles α_s, α_r (rad) of the sun–planet and planet–ring meshes.
    pub alpha_sun: f64,
    /// See `alpha_sun`.
    pub alpha_ring: f64,
    /// Planet angles ψ_n (rad).
    pub angles: Vec<f64>,
    /// Tangential pin errors e_n (m).
    pub tangential: Vec<f64>,
    /// Radial pin errors ε_n (m).
    pub radial: Vec<f64>,
    /// The sun free to translate (no radial bearing stiffness).
    pub floating_sun: bool,
}

/// The planet loads and the sun's displacement.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Sharing {
    /// Mesh force F_n of each planet along its lines of action (N).
    pub loads: Vec<f64>,
    /// Sun rotation along its line of action u_s = r_bs θ_s (m).
    pub sun_rotation: f64,
    /// Sun translation (x_s, y_s) (m); zero unless floating.
    pub sun_translation: [f64; 2],
    /// K_γ = max F_n / mean F_n (ISO 6336-1:2019 §5.4 / AGMA 6123: the mesh load factor).
    pub factor: f64,
}

/// Regularisation of the floating sun's translation block (relative to k_eq): two opposite
/// planets leave one direction free; the least-norm translation is taken there.
const TRANSLATION_REGULARISATION: f64 = 1e-12;

impl SharingModel {
    /// k_eq = k_sp k_rp/(k_sp + k_rp) (N/m): the planet's two meshes in series.
    pub fn k_eq(&self) -> f64 {
        self.k_sun * self.k_ring / (self.k_sun + self.k_ring)
    }

    /// The gap d_n (m) of planet n's path from its pin errors.
    pub fn gap(&self, n: usize) -> f64 {
        let (s, r) = (self.alpha_sun, self.alpha_ring);
        self.tangential[n] * (s.cos() + r.cos()) + self.radial[n] * (s.sin() - r.sin())
    }

    fn direction(&self, n: usize) -> [f64; 2] {
        let p = self.angles[n] - self.alpha_sun;
        [-p.sin(), p.cos()]
    }

    /// Planet loads for the mesh force `total` = T_s/r_bs (N) shared by the planets.
    pub fn solve(&self, total: f64) -> Sharing {
        let n = self.angles.len();
        let mut active = vec![true; n];
        let mut x = [total / (n as f64 * self.k_eq()), 0.0, 0.0];
        for _ in 0..=n {
            x = self.solve_active(&active, total);
            let compression = |i: usize| {
                let t = self.direction(i);
                x[0] + t[0] * x[1] + t[1] * x[2] - self.gap(i)
            };
            let next: Vec<bool> = (0..n).map(|i| compression(i) > 0.0).collect();
            if next == active || !next.iter().any(|&a| a) {
                break;
            }
            active = next;
        }
        let k = self.k_eq();
        let loads: Vec<f64> = (0..n)
            .map(|i| {
                let t = self.direction(i);
                (k * (x[0] + t[0] * x[1] + t[1] * x[2] - self.gap(i))).max(0.0)
            })
            .collect();
        let mean = loads.iter().sum::<f64>() / n as f64;
        let max = loads.iter().copied().fold(0.0, f64::max);
        Sharing {
            loads,
            sun_rotation: x[0],
            sun_translation: [x[1], x[2]],
            factor: if mean > 0.0 { max / mean } else { f64::NAN },
        }
    }

    /// u_s (and x_s, y_s when floating) with the planets in `active` loaded.
    fn solve_active(&self, active: &[bool], total: f64) -> [f64; 3] {
        let k = self.k_eq();
        let dof = if self.floating_sun { 3 } else { 1 };
        let mut a = vec![0.0; dof * dof];
        let mut b = vec![0.0; dof];
        b[0] = total / k;
        for i in (0..active.len()).filter(|&i| active[i]) {
            let t = self.direction(i);
            let row = [1.0, t[0], t[1]];
            for r in 0..dof {
                for c in 0..dof {
                    a[r * dof + c] += row[r] * row[c];
                }
                if r > 0 {
                    b[r] += row[r] * self.gap(i);
                }
            }
            b[0] += self.gap(i);
        }
        for r in 1..dof {
            a[r * dof + r] += TRANSLATION_REGULARISATION * active.len() as f64;
        }
        if !solve_flat(&mut a, &mut b, dof) {
            return [0.0; 3];
        }
        let mut x = [0.0; 3];
        x[..dof].copy_from_slice(&b);
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn model(n: usize, floating: bool, e1: f64) -> SharingModel {
        let mut tangential = vec![0.0; n];
        tangential[0] = e1;
        SharingModel {
            k_sun: 4.0e8,
            k_ring: 6.0e8,
            alpha_sun: 20f64.to_radians(),
            alpha_ring: 20f64.to_radians(),
            angles: (0..n).map(|i| 2.0 * PI * i as f64 / n as f64).collect(),
            tangential,
            radial: vec![0.0; n],
            floating_sun: floating,
        }
    }

    #[test]
    fn equal_sharing_without_errors() {
        for n in 2..=6 {
            for floating in [false, true] {
                let s = model(n, floating, 0.0).solve(12_000.0);
                assert!((s.factor - 1.0).abs() < 1e-9, "N = {n}");
                assert!((s.loads.iter().sum::<f64>() - 12_000.0).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn one_pin_error_against_the_closed_form() {
        // Fixed sun, N = 4, e_1 = +5 µm, α = 20°: d_1 = 2 e cos α, d̄ = d_1/4, so
        // F_1 = F̄ − k_eq d_1 (3/4), F_2..4 = F̄ + k_eq d_1/4, K_γ = 1 + k_eq d_1/(4 F̄).
        // k_eq = 4e8·6e8/1e9 = 2.4e8 N/m, d_1 = 9.3969 µm, F̄ = 3000 N:
        // F_2 = 3000 + 563.82 = 3563.82 N, K_γ = 1.187938.
        let m = model(4, false, 5e-6);
        let s = m.solve(12_000.0);
        let d1 = 2.0 * 5e-6 * 20f64.to_radians().cos();
        let k = 2.4e8;
        assert!((m.k_eq() - k).abs() < 1e-3);
        assert!((s.loads[0] - (3000.0 - k * d1 * 0.75)).abs() < 1e-6);
        for i in 1..4 {
            assert!((s.loads[i] - (3000.0 + k * d1 / 4.0)).abs() < 1e-6);
        }
        assert!((s.factor - (1.0 + k * d1 / (4.0 * 3000.0))).abs() < 1e-12);
        assert!((s.factor - 1.187_938).abs() < 1e-6);
    }

    #[test]
    fn a_planet_that_lifts_off_carries_nothing() {
        // e_1 = 20 µm needs k_eq d_1 (3/4) = 6766 N > F̄ = 3000 N: planet 1 unloaded, the other
        // three share 12 kN equally (they have no errors): K_γ = 4000/3000.
        let s = model(4, false, 20e-6).solve(12_000.0);
        assert_eq!(s.loads[0], 0.0);
        assert!((s.factor - 4.0 / 3.0).abs() < 1e-9);
    }

    #[test]
    fn a_floating_sun_equalises_three_planets() {
        // Three forces in the sun's plane with zero net force and one torque are statically
        // determinate: equal, whatever the pin errors (the floating sun's classic property).
        let mut m = model(3, true, 30e-6);
        m.radial = vec![5e-6, -8e-6, 0.0];
        m.alpha_ring = 22f64.to_radians();
        let s = m.solve(9_000.0);
        for f in &s.loads {
            assert!((f - 3000.0).abs() < 1e-6, "{f}");
        }
        // Four planets, e_1 on planet 1: the net force on the sun vanishes only with F_1 = F_3
        // and F_2 = F_4; then 2 t_1·x = d_1 and t_2·x = 0, so F_1 = F_3 = F̄ − k_eq d_1/4 and
        // F_2 = F_4 = F̄ + k_eq d_1/4: the sun halves planet 1's deficit (fixed: −3/4 k_eq d_1)
        // and K_γ is the fixed sun's.
        let s = model(4, true, 5e-6).solve(12_000.0);
        let kd = 2.4e8 * 2.0 * 5e-6 * 20f64.to_radians().cos();
        for (i, want) in [3000.0 - kd / 4.0, 3000.0 + kd / 4.0]
            .iter()
            .cycle()
            .take(4)
            .enumerate()
        {
            assert!(
                (s.loads[i] - want).abs() < 1e-6 * 3000.0,
                "{i}: {}",
                s.loads[i]
            );
        }
        let fixed = model(4, false, 5e-6).solve(12_000.0).factor;
        assert!((s.factor - fixed).abs() < 1e-6);
    }
}
