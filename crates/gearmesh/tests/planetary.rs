//! Planetary sets (issue 27, docs/model.md §26): input checks, mesh phasing rules, load sharing
//! against a hand calculation, the modal structure of Lin & Parker (1999), and a planet–ring
//! mesh against the same internal pair run alone.

use std::f64::consts::PI;

use gearmesh::planetary::excitation::{
    coefficients, net_excitation, Coefficient, Direction, Member, NetHarmonic, PhasedMeshes,
    SetGeometry,
};
use gearmesh::planetary::modes::{LumpedSet, ModeType};
use gearmesh::planetary::phasing::{ring_phase, sun_phase, sun_ring_pitch_phase};
use gearmesh::planetary::PlanetarySet;
use gearmesh::Analysis;

mod common;

fn example() -> String {
    common::planetary_example()
}

fn parse(text: &str) -> PlanetarySet {
    common::parse_set(text)
}

fn problems(text: &str) -> Vec<(String, String)> {
    match PlanetarySet::parse(text) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.problems.into_iter().map(|p| (p.key, p.message)).collect(),
    }
}

#[test]
fn the_example_is_in_phase_and_the_ring_meshes_share_one_phase() {
    // z_s/N = 24/3 = 8: γ_sn = 0 for all n; (z_s + z_r)/N = 40 so γ_rn = γ_sn = 0 and every
    // ring mesh sits at γ_rs. z_p = 36 even, no shifts: Parker & Lin's pitch-point phase 1/2.
    let set = parse(&example());
    let ph = set.phases();
    assert_eq!(ph.sun, vec![0.0; 3]);
    for &r in &ph.ring {
        assert!((r - ph.sun_ring).abs() < 1e-12);
    }
    assert!((ph.sun_ring_pitch - 0.5).abs() < 1e-12);
    assert_eq!(set.teeth(), (24, 36, 96));
    assert!((set.carrier_radius() - 0.060).abs() < 1e-12);
    // Ring fixed: i = 1 + 96/24 = 5; f_m = 1500 · 24 · 96/120/60 = 480 Hz.
    assert!((set.ratio() - 5.0).abs() < 1e-12);
    assert!((set.mesh_frequency_hz().unwrap() - 480.0).abs() < 1e-9);
}

#[test]
fn sun_ring_phase_depends_on_planet_parity() {
    // Standard teeth: Δ = (z_p − 1)/2 mod 1, 0 for odd and 1/2 for even z_p (docs/model.md §26.2).
    for (zp, want) in [(35, 0.0), (36, 0.5), (23, 0.0)] {
        let text = example()
            .replace("teeth = 36", &format!("teeth = {zp}"))
            .replace("teeth = 96", &format!("teeth = {}", 24 + 2 * zp))
            .replace("planets = 3", "planets = 2")
            .replace("[15.0, 0.0, 0.0]", "[0.0, 0.0]");
        let set = parse(&text);
        let d = sun_ring_pitch_phase(set.sun_planet().pair(), set.planet_ring().pair());
        assert!((d - want).abs() < 1e-12, "z_p = {zp}: {d}");
    }
}

#[test]
fn every_problem_of_a_set_file_at_once() {
    let text = example()
        .replace("planets = 3", "planets = 7")
        .replace("fixed = \"ring\"", "fixed = \"housing\"")
        .replace("[15.0, 0.0, 0.0]", "[15.0, 0.0]")
        .replace("addendum_coeff = 0.8", "addendum_coeff = 0.8\nfoo = 1")
        .replace("teeth = 24", "teeth = 0");
    let p = problems(&text);
    let keys: Vec<&str> = p.iter().map(|(k, _)| k.as_str()).collect();
    for want in [
        "planetary.fixed",
        "planetary.pin_error_tangential_um",
        "planetary.ring.foo",
        "planetary.sun.teeth",
    ] {
        assert!(keys.contains(&want), "{want} missing from {p:?}");
    }
    // The geometry of a set whose meshes are valid: 7 planets neither assemble nor fit.
    let p = problems(
        &example()
            .replace("planets = 3", "planets = 7")
            .replace("[15.0, 0.0, 0.0]", "[0, 0, 0, 0, 0, 0, 0]"),
    );
    let assembly = p
        .iter()
        .filter(|(k, m)| k == "planetary.planets" && m.contains("(24 + 96)/7"))
        .count();
    let collide = p
        .iter()
        .filter(|(k, m)| k == "planetary.planets" && m.contains("collide"))
        .count();
    assert_eq!((assembly, collide), (1, 1), "{p:?}");
}

#[test]
fn given_angles_must_assemble_and_the_nearest_position_is_named() {
    // (24 + 96) · 241°/360° = 80.33: not whole; nearest 80 · 3° = 240°.
    let text = example().replace(
        "planets = 3",
        "planets = 3\nplanet_angles_deg = [0.0, 117.0, 241.0]",
    );
    let p = problems(&text);
    assert_eq!(p.len(), 1, "{p:?}");
    assert_eq!(p[0].0, "planetary.planet_angles_deg[3]");
    assert!(p[0].1.contains("nearest position is 240°"), "{}", p[0].1);
    // 117° · 120/360 = 39: whole, accepted.
    parse(&example().replace(
        "planets = 3",
        "planets = 3\nplanet_angles_deg = [0.0, 117.0, 240.0]",
    ));
}

#[test]
fn one_carrier_radius_for_both_meshes() {
    // z_r = 98 ≠ z_s + 2 z_p = 96 without shifts: the ring mesh's centre distance is 61 mm.
    let p = problems(&example().replace("teeth = 96", "teeth = 98"));
    assert!(
        p.iter()
            .any(|(k, m)| k == "planetary.ring.teeth" && m.contains("z_r = z_s + 2 z_p = 96")),
        "{p:?}"
    );
    // An external ring is refused.
    let p = problems(&example().replace("teeth = 96", "teeth = 96\ninternal = false"));
    assert_eq!(p[0].0, "planetary.ring.internal");
}

#[test]
fn the_planet_ring_mesh_is_the_internal_pair_run_alone() {
    // The same pair as a pair file: planet driving the ring at T_s z_p/(N z_s) = 300 · 36/72.
    let set = parse(&example().replace("[15.0, 0.0, 0.0]", "[0.0, 0.0, 0.0]"));
    let r = set.solve().unwrap();
    let pair = "[pair]\nmodule_mm = 2.0\npressure_angle_deg = 20.0\nface_width_mm = 20.0\n\
        [pinion]\nteeth = 36\nbore_radius_mm = 14.0\n\
        [gear]\ninternal = true\nteeth = 96\naddendum_coeff = 0.8\nrim_outer_radius_mm = 108.0\n\
        [load]\ntorque_nm = 150.0\n[sweep]\npositions_per_cycle = 180\n";
    let alone = Analysis::from_toml(pair).unwrap().run().unwrap();
    let ring1 = &r.meshes[3];
    assert_eq!(ring1.name, "planet 1-ring");
    assert_eq!(ring1.k_mesh.len(), alone.points.len());
    for (a, b) in ring1.k_mesh.iter().zip(&alone.points) {
        assert!(
            (a - b.result.k_mesh).abs() < 1e-9 * a.abs(),
            "{a} {}",
            b.result.k_mesh
        );
    }
    // Equal sharing without pin errors, and the loads add up to T_s/r_bs.
    assert!((r.sharing.factor - 1.0).abs() < 1e-9);
    let r_bs = 0.024 * 20f64.to_radians().cos();
    assert!((r.sharing.loads.iter().sum::<f64>() - 300.0 / r_bs).abs() < 1e-6);
}

#[test]
fn load_sharing_with_a_pin_error_against_the_hand_calculation() {
    // Fixed sun, N = 3, e_1 = 15 µm tangential, α_s = α_r = 20° (no shifts): d_1 = 2 e cos α,
    // F_2 = F_3 = F̄ + k_eq d_1/3, F_1 = F̄ − 2 k_eq d_1/3 (docs/model.md §26.3), with k_eq from
    // the meshes' mean stiffnesses: K_γ = 1 + k_eq d_1/(3 F̄).
    let set = parse(&example());
    let r = set.solve().unwrap();
    let [ks, kr] = r.nominal_k;
    let k_eq = ks * kr / (ks + kr);
    let d1 = 2.0 * 15e-6 * 20f64.to_radians().cos();
    let f_bar = 300.0 / (3.0 * 0.024 * 20f64.to_radians().cos());
    assert!((r.sharing.loads[1] - (f_bar + k_eq * d1 / 3.0)).abs() < 1e-6 * f_bar);
    assert!((r.sharing.loads[0] - (f_bar - 2.0 * k_eq * d1 / 3.0)).abs() < 1e-6 * f_bar);
    assert!((r.sharing.factor - (1.0 + k_eq * d1 / (3.0 * f_bar))).abs() < 1e-9);
    // Each mesh solved at its own planet's load.
    assert_eq!(r.meshes[0].force_n, r.sharing.loads[0]);
    assert!(
        r.meshes[1].k_mean > r.meshes[0].k_mean,
        "a heavier mesh is stiffer (nonlinear contact)"
    );
    // A floating sun equalises three planets.
    let floating =
        parse(&example().replace("fixed = \"ring\"", "fixed = \"ring\"\nfloating_sun = true"));
    assert!((floating.solve().unwrap().sharing.factor - 1.0).abs() < 1e-9);
}

/// A mesh excitation with every harmonic present: C_l = (1 + i l)/l².
fn rich(orders: usize) -> Vec<Coefficient> {
    (1..=orders)
        .map(|l| {
            let l = l as f64;
            [1.0 / (l * l), 1.0 / l]
        })
        .collect()
}

fn geometry(angles: Vec<f64>) -> SetGeometry {
    SetGeometry {
        angles,
        alpha_sun: 21f64.to_radians(),
        alpha_ring: 19f64.to_radians(),
        sun_base_radius: 0.02,
        ring_base_radius: 0.08,
        carrier_radius: 0.05,
    }
}

/// The sun's net harmonics from its meshes only (ring meshes silent).
fn sun_net(zs: u32, angles: &[f64]) -> Vec<NetHarmonic> {
    let n = angles.len();
    let sun = vec![rich(12); n];
    let ring = vec![vec![[0.0; 2]; 12]; n];
    let lags: Vec<f64> = angles.iter().map(|&a| sun_phase(zs, a)).collect();
    net_excitation(
        &geometry(angles.to_vec()),
        &PhasedMeshes {
            sun: &sun,
            ring: &ring,
            sun_lag: &lags,
            ring_lag: &lags,
        },
    )
}

fn amp(h: &[NetHarmonic], m: Member, d: Direction, l: usize) -> f64 {
    h.iter()
        .find(|x| x.member == m && x.direction == d && x.mesh_order == l)
        .unwrap()
        .amplitude
}

#[test]
fn phasing_rules_for_equally_spaced_planets() {
    // Parker & Lin (2004), Kahraman (1994): harmonic l survives in the sun's rotation iff
    // l z_s/N is an integer (then N times one mesh's), in its translation iff l z_s ± 1 ≡ 0
    // (mod N) (then N/2 times, per component pair); else it cancels to rounding (1e-12).
    for n in 3..=6usize {
        for zs in [24u32, 25, 26, 27, 30, 31] {
            let angles: Vec<f64> = (0..n).map(|i| 2.0 * PI * i as f64 / n as f64).collect();
            let h = sun_net(zs, &angles);
            for l in 1..=12usize {
                let one = 2.0 * rich(12)[l - 1][0].hypot(rich(12)[l - 1][1]);
                let torque = amp(&h, Member::Sun, Direction::Torque, l) / 0.02;
                let lz = l * zs as usize;
                if lz % n == 0 {
                    assert!(
                        (torque - n as f64 * one).abs() < 1e-9 * one,
                        "N {n} z_s {zs} l {l}"
                    );
                } else {
                    assert!(torque < 1e-12 * one, "N {n} z_s {zs} l {l}: {torque}");
                }
                let fx = amp(&h, Member::Sun, Direction::X, l);
                let fy = amp(&h, Member::Sun, Direction::Y, l);
                let survives = (lz + 1) % n == 0 || (lz + n - 1) % n == 0;
                if survives {
                    assert!(fx.hypot(fy) > 0.1 * one, "N {n} z_s {zs} l {l}");
                } else {
                    assert!(
                        fx.hypot(fy) < 1e-12 * one,
                        "N {n} z_s {zs} l {l}: {fx} {fy}"
                    );
                }
            }
        }
    }
}

#[test]
fn in_phase_sets_have_no_net_force_sequential_ones_no_net_torque_at_the_first_harmonic() {
    // z_s/N integer (24/4): γ_sn = 0, every torque harmonic N-fold, no translation at all.
    let angles: Vec<f64> = (0..4).map(|i| PI * i as f64 / 2.0).collect();
    let h = sun_net(24, &angles);
    for l in 1..=12 {
        assert!(amp(&h, Member::Sun, Direction::X, l) < 1e-12);
        assert!(amp(&h, Member::Sun, Direction::Torque, l) > 1e-3);
    }
    // z_s = 25, N = 4 (sequential): l = 1 leaves the torque (25/4) but moves the sun
    // (25 − 1 = 24 ≡ 0 mod 4); l = 4 the reverse.
    let h = sun_net(25, &angles);
    assert!(amp(&h, Member::Sun, Direction::Torque, 1) < 1e-14);
    assert!(amp(&h, Member::Sun, Direction::X, 1) > 1e-3);
    assert!(amp(&h, Member::Sun, Direction::Torque, 4) > 1e-3);
    assert!(amp(&h, Member::Sun, Direction::X, 4) < 1e-14);
}

#[test]
fn unequal_spacing_against_the_time_domain_sum() {
    // Planets at 0°, 117°, 240° (z_s + z_r = 120): no cancellation rule; the phased sum in the
    // frequency domain must equal the DFT of the time-domain sum of the delayed mesh forces.
    let zs = 24;
    let angles: Vec<f64> = [0.0f64, 117.0, 240.0]
        .iter()
        .map(|d| d.to_radians())
        .collect();
    let c = rich(6);
    let f = |tau: f64| -> f64 {
        c.iter()
            .enumerate()
            .map(|(k, c)| {
                let a = 2.0 * PI * (k + 1) as f64 * tau;
                2.0 * (c[0] * a.cos() - c[1] * a.sin())
            })
            .sum()
    };
    let g = geometry(angles.clone());
    let m = 256;
    let torque: Vec<f64> = (0..m)
        .map(|j| {
            let tau = j as f64 / m as f64;
            angles
                .iter()
                .map(|&a| -g.sun_base_radius * f(tau - sun_phase(zs, a)))
                .sum()
        })
        .collect();
    let fx: Vec<f64> = (0..m)
        .map(|j| {
            let tau = j as f64 / m as f64;
            angles
                .iter()
                .map(|&a| (a - g.alpha_sun).sin() * f(tau - sun_phase(zs, a)))
                .sum()
        })
        .collect();
    let h = sun_net(zs, &angles);
    let (ct, cx) = (coefficients(&torque, 6), coefficients(&fx, 6));
    for l in 1..=6 {
        let want_t = 2.0 * ct[l - 1][0].hypot(ct[l - 1][1]);
        let want_x = 2.0 * cx[l - 1][0].hypot(cx[l - 1][1]);
        assert!(
            (amp(&h, Member::Sun, Direction::Torque, l) - want_t).abs() < 1e-12,
            "l {l}"
        );
        assert!(
            (amp(&h, Member::Sun, Direction::X, l) - want_x).abs() < 1e-12,
            "l {l}"
        );
    }
    // 117° breaks the in-phase cancellation: the sun translates at the first harmonic.
    assert!(amp(&h, Member::Sun, Direction::X, 1) > 1e-3);
    // The ring phase rule mirrors the sun's: γ_rn = −z_r ψ_n/2π ≡ γ_sn once assembled.
    for &a in &angles {
        assert!((ring_phase(96, a) - sun_phase(24, a)).abs() < 1e-9);
    }
}

/// A Lin & Parker-like system (masses kg, stiffnesses N/m), N planets at `angles`.
fn lumped(angles: Vec<f64>) -> LumpedSet {
    LumpedSet {
        angles,
        alpha_sun: 24.6f64.to_radians(),
        alpha_ring: 24.6f64.to_radians(),
        k_sun_mesh: 5e8,
        k_ring_mesh: 5e8,
        k_planet_bearing: 1e8,
        k_bearing: [1e8, 1e8, 1e8],
        k_torsion: [0.0, 1e9, 0.0],
        mass: [5.43, 2.35, 0.4, 0.66],
        inertia_mass: [6.29, 3.0, 0.39, 0.61],
    }
}

#[test]
fn modal_structure_of_equally_spaced_sets() {
    // Lin & Parker (1999): 3(N + 3) modes: 6 rotational (single), 6 translational pairs, and
    // for N ≥ 4 three planet frequencies of multiplicity N − 3.
    for n in 3..=6usize {
        let angles: Vec<f64> = (0..n).map(|i| 2.0 * PI * i as f64 / n as f64).collect();
        let set = lumped(angles);
        let modes = set.modes();
        assert_eq!(
            modes.iter().map(|m| m.multiplicity).sum::<usize>(),
            3 * (n + 3)
        );
        let count = |t: ModeType, mult: usize| {
            modes
                .iter()
                .filter(|m| m.kind == t && m.multiplicity == mult)
                .count()
        };
        assert_eq!(count(ModeType::Rotational, 1), 6, "N = {n}: {modes:?}");
        assert_eq!(count(ModeType::Translational, 2), 6, "N = {n}");
        assert_eq!(
            count(ModeType::Planet, n - 3),
            if n > 3 { 3 } else { 0 },
            "N = {n}"
        );
        for m in &modes {
            match m.kind {
                ModeType::Rotational => assert!(m.central_translation_share < 1e-12),
                ModeType::Translational => assert!(m.central_rotation_share < 1e-12),
                ModeType::Planet => {
                    assert!(m.central_rotation_share + m.central_translation_share < 1e-12)
                }
            }
        }
        if n > 3 {
            // Planet modes: the central members still, so each frequency is one of a single
            // planet's 3×3 problem on its springs (sun, ring, pin) held at the central members.
            let k = set.stiffness();
            let d = set.dof();
            let mut want: Vec<f64> = Vec::new();
            let p = 9;
            let block: Vec<f64> = (0..3)
                .flat_map(|i| (0..3).map(move |j| (i, j)))
                .map(|(i, j)| {
                    let m = set.mass_diagonal();
                    k[(p + i) * d + p + j] / (m[p + i] * m[p + j]).sqrt()
                })
                .collect();
            let (vals, _) = gearmesh::numerics::eigen::symmetric_eigen(&block, 3);
            want.extend(vals.iter().map(|v| v.sqrt() / (2.0 * PI)));
            let got: Vec<f64> = modes
                .iter()
                .filter(|m| m.kind == ModeType::Planet)
                .map(|m| m.frequency_hz)
                .collect();
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() < 1e-9 * w, "N = {n}: {g} {w}");
            }
        }
    }
}

#[test]
fn the_example_sets_modes() {
    let r = parse(&example()).solve().unwrap();
    assert_eq!(r.modes.iter().map(|m| m.multiplicity).sum::<usize>(), 18);
    // The ring fixed, the sun and carrier free to turn: one rigid-body rotation at 0 Hz.
    assert!(r.modes[0].frequency_hz == 0.0 && r.modes[0].kind == ModeType::Rotational);
}

#[test]
fn a_sequentially_phased_set_through_the_engine() {
    // z = 22/29/80, N = 3 ((22 + 80)/3 = 34 assembles; 22/3 is not whole): with equal loads the
    // sun's torque keeps harmonic l only for l·22/3 whole (l = 3, 6, 9) and its translation
    // only for 22 l ± 1 ≡ 0 (mod 3), i.e. l not a multiple of 3 (Parker & Lin 2004).
    let text = example()
        .replace("teeth = 24", "teeth = 22")
        .replace("teeth = 36", "teeth = 29")
        .replace("teeth = 96", "teeth = 80")
        .replace("[15.0, 0.0, 0.0]", "[0.0, 0.0, 0.0]");
    let set = parse(&text);
    assert!((set.phases().sun[1] - 1.0 / 3.0).abs() < 1e-12);
    let r = set.solve().unwrap();
    let scale = r.net.iter().map(|h| h.amplitude).fold(0.0, f64::max);
    for l in 1..=9 {
        let torque = amp(&r.net, Member::Sun, Direction::Torque, l);
        let force = amp(&r.net, Member::Sun, Direction::X, l).hypot(amp(
            &r.net,
            Member::Sun,
            Direction::Y,
            l,
        ));
        // Amplitudes that cancel do so to rounding (1e-9 of the largest line).
        if l % 3 == 0 {
            assert!(force < 1e-9 * scale, "l = {l}: {force}");
        } else {
            assert!(torque < 1e-9 * scale, "l = {l}: {torque}");
            assert!(force > 1e-6 * scale, "l = {l}");
        }
    }
    assert!(amp(&r.net, Member::Sun, Direction::Torque, 3) > 1e-6 * scale);
}
