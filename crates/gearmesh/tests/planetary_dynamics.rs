//! The set's dynamics (issue 27 item 4, docs/model.md §26.6): equilibrium of the time averages,
//! the linear response against the harmonic solution of the same equations, the phasing rules in
//! the dynamic response, the rigid-pin limit against the load-sharing model, contact loss, and the
//! `[dynamics]` checks of a set file.

use std::f64::consts::PI;

use gearmesh::dynamics::model::viscous_damping;
use gearmesh::numerics::dense::solve_flat;
use gearmesh::planetary::dynamics::{SetDynamicsConfig, SetModel, SetSpeedResult};
use gearmesh::planetary::modes::{LumpedSet, ModeType};
use gearmesh::planetary::{MeshKind, PlanetarySet, SetResult};

mod common;

fn example() -> String {
    common::planetary_example()
}

fn parse(text: &str) -> PlanetarySet {
    common::parse_set(text)
}

fn with_dynamics(text: &str, table: &str) -> PlanetarySet {
    parse(&format!("{text}\n[dynamics]\n{table}\n"))
}

fn channel<'a>(s: &'a SetSpeedResult, member: &str, direction: &str) -> &'a [f64] {
    &s.channels
        .iter()
        .find(|c| c.member == member && c.direction == direction)
        .unwrap_or_else(|| panic!("no channel {member} {direction}"))
        .amplitudes
}

/// The z = 22/29/80 set of N = 3 (22/3 not whole: sequentially phased), no pin errors.
fn sequential() -> String {
    example()
        .replace("teeth = 24", "teeth = 22")
        .replace("teeth = 36", "teeth = 29")
        .replace("teeth = 96", "teeth = 80")
        .replace("[15.0, 0.0, 0.0]", "[0.0, 0.0, 0.0]")
}

#[test]
fn time_averages_balance_the_sun_torque() {
    // Over whole periods of a steady response the mean acceleration is zero (Newmark's
    // trapezoidal velocity update summed over a period), so the sun's and each planet's
    // rotational balance hold exactly for the mean forces: Σ_n F̄_sn = T_s/r_bs, F̄_sn = F̄_rn,
    // and the fixed ring's mean reaction is −Σ F̄_rn r_br = −T_s r_br/r_bs (−1200 N·m here:
    // standard teeth, r_br/r_bs = 96/24). Tolerance 1e-6: the steady test's 1e-6 of F/k̄.
    let set = with_dynamics(&example(), "speed_rpm = 1500.0");
    let r = set.solve().unwrap();
    let model = set.dynamic_model(&r, set.dynamics().unwrap()).unwrap();
    let s = &model.sweep(set.dynamics().unwrap()).unwrap()[0];
    assert!(s.steady);
    let g = set.set_geometry();
    let total = set.torque_nm() / g.sun_base_radius;
    let sum: f64 = s.meshes[..3].iter().map(|m| m.mean_force_n).sum();
    assert!((sum / total - 1.0).abs() < 1e-6, "{sum} vs {total}");
    for n in 0..3 {
        let (a, b) = (s.meshes[n].mean_force_n, s.meshes[n + 3].mean_force_n);
        assert!((a / b - 1.0).abs() < 1e-6, "planet {}: {a} vs {b}", n + 1);
    }
    let torque = s.channels.iter().find(|c| c.direction == "torque").unwrap();
    assert_eq!(torque.member, "ring");
    let want = -set.torque_nm() * g.ring_base_radius / g.sun_base_radius;
    assert!((torque.mean / want - 1.0).abs() < 1e-6, "{}", torque.mean);
    assert!((want + 1200.0).abs() < 1e-9);
    // The pin error of planet 1 (15 µm ahead) unloads it, statically and dynamically.
    assert!(s.static_load_sharing_factor > 1.01);
    assert!(s.load_sharing_factor >= s.static_load_sharing_factor);
    assert!(s.meshes[0].static_force_n < s.meshes[1].static_force_n);
}

#[test]
fn stiff_supports_share_the_load_as_the_rigid_pin_model() {
    // With pins, bearings and the ring's support 10⁵ times stiffer than the meshes, the lumped
    // model's static planet loads are those of the load-sharing model of §26.3 (rigid pins,
    // ring and carrier as datum, fixed sun) at the same mean mesh stiffnesses: an independent
    // implementation of the same statics. Tolerance 1e-3 (the supports' compliance, ~1e-4).
    let text = example().replace(
        "input_speed_rpm = 1500.0",
        "input_speed_rpm = 1500.0\nbearing_stiffness_n_per_m = 1e13\nplanet_bearing_stiffness_n_per_m = 1e13\nfixed_torsional_stiffness_n_per_m = 1e13",
    );
    let set = with_dynamics(&text, "speed_rpm = 1500.0");
    let r = set.solve().unwrap();
    let model = SetModel::new(&set, &equal_share(&set, &r), set.dynamics().unwrap()).unwrap();
    let loads = model.static_loads();
    for (n, want) in r.sharing.loads.iter().enumerate() {
        assert!(
            (loads[n] / want - 1.0).abs() < 1e-3,
            "planet {}: {} vs {want}",
            n + 1,
            loads[n]
        );
        assert!((loads[n + 3] / want - 1.0).abs() < 1e-3);
    }
    assert!(r.sharing.factor > 1.1, "the example's pin error matters");
}

/// `r` with every mesh at the equal share's curves.
fn equal_share(set: &PlanetarySet, r: &SetResult) -> SetResult {
    let mut out = r.clone();
    for m in &mut out.meshes {
        let c = &r.nominal_curves[usize::from(m.kind == MeshKind::PlanetRing)];
        m.k_mesh = c[0].clone();
        m.nste = c[2].clone();
        m.force_n = set.sun_planet().force();
    }
    out
}

/// `r` with constant mesh springs (each mesh's mean) and a sinusoidal NSTE of order `l` and
/// amplitude `amp` (m) in each mesh's own cycle: a linear, time-invariant set.
fn linear(set: &PlanetarySet, r: &SetResult, l: usize, amp: f64) -> SetResult {
    let mut out = equal_share(set, r);
    for m in &mut out.meshes {
        let n = m.k_mesh.len();
        let k = m.k_mesh.iter().sum::<f64>() / n as f64;
        m.k_mesh = vec![k; n];
        m.nste = (0..n)
            .map(|j| amp * (2.0 * PI * (l * j) as f64 / n as f64).sin())
            .collect();
    }
    out
}

/// The harmonic solution of the same equations: X = (K − ω²M + iωC)⁻¹ F̂ (a real system of
/// twice the size), F̂ = Σ_i b_i (k_i + iω c_i) ê_i with ê_i = −i A e^{−i2πlγ_i} for
/// e_i(τ) = A sin 2πl(τ − γ_i). Returns (Re X, Im X).
fn harmonic(
    set: &PlanetarySet,
    r: &SetResult,
    cfg: &SetDynamicsConfig,
    l: usize,
    amp: f64,
    fm: f64,
) -> (Vec<f64>, Vec<f64>) {
    let lumped: &LumpedSet = &r.lumped;
    let n = lumped.dof();
    let w = 2.0 * PI * l as f64 * fm;
    let mass = lumped.mass_diagonal();
    let (mut k, mut c) = (vec![0.0; n * n], vec![0.0; n * n]);
    let add = |mat: &mut Vec<f64>, s: f64, b: &[(usize, f64)]| {
        for &(i, bi) in b {
            for &(j, bj) in b {
                mat[i * n + j] += s * bi * bj;
            }
        }
    };
    for s in lumped.supports() {
        add(&mut k, s.k, &s.b);
        add(
            &mut c,
            viscous_damping(cfg.bearing_damping_ratio, s.k, s.mass),
            &s.b,
        );
    }
    let im = lumped.inertia_mass;
    let (mut fr, mut fi) = (vec![0.0; n], vec![0.0; n]);
    for (m, b) in r.meshes.iter().zip(lumped.mesh_vectors()) {
        let km = m.k_mesh[0];
        let meq = match m.kind {
            MeshKind::SunPlanet => im[2] * im[3] / (im[2] + im[3]),
            MeshKind::PlanetRing => im[1] * im[3] / (im[1] + im[3]),
        };
        let cm = viscous_damping(cfg.damping_ratio, km, meq);
        add(&mut k, km, &b);
        add(&mut c, cm, &b);
        // ê = −i A e^{−iφ}, φ = 2πlγ: (A sin φ, −A cos φ) as (re, im).
        let phi = 2.0 * PI * l as f64 * m.phase_mesh_cycles;
        let (er, ei) = (-amp * phi.sin(), -amp * phi.cos());
        // (k + iωc)(er + i ei).
        let (gr, gi) = (km * er - w * cm * ei, km * ei + w * cm * er);
        for &(i, bi) in &b {
            fr[i] += bi * gr;
            fi[i] += bi * gi;
        }
    }
    let m2 = 2 * n;
    let mut a = vec![0.0; m2 * m2];
    for i in 0..n {
        for j in 0..n {
            let re = k[i * n + j] - if i == j { w * w * mass[i] } else { 0.0 };
            let imv = w * c[i * n + j];
            a[i * m2 + j] = re;
            a[i * m2 + n + j] = -imv;
            a[(n + i) * m2 + j] = imv;
            a[(n + i) * m2 + n + j] = re;
        }
    }
    let mut rhs: Vec<f64> = fr.into_iter().chain(fi).collect();
    assert!(solve_flat(&mut a, &mut rhs, m2));
    let _ = set;
    (rhs[..n].to_vec(), rhs[n..].to_vec())
}

#[test]
fn a_linear_set_responds_as_its_harmonic_solution() {
    // Constant mesh springs and a sinusoidal NSTE (2 µm, mesh orders 1 and 3) on the
    // sequentially phased 22/29/80 set: after the transient the time integration must give the
    // steady harmonic response of the same equations, solved directly. Tolerance 2e-3 of the
    // largest channel: Newmark's period error (ωh)²/12 < 1e-4 at ≥ 180 steps per cycle and the
    // sampled sinusoid's linear interpolation (1 − (πl/n)²/3, 3e-3 at l = 3, n = 180 samples).
    for l in [1usize, 3] {
        let set = with_dynamics(&sequential(), "speed_rpm = 2000.0\nsteady_tolerance = 1e-9");
        let cfg = set.dynamics().unwrap();
        let r = linear(&set, &set.solve().unwrap(), l, 2e-6);
        let model = SetModel::new(&set, &r, cfg).unwrap();
        let s = &model.sweep(cfg).unwrap()[0];
        assert!(s.steady);
        let (xr, xi) = harmonic(&set, &r, cfg, l, 2e-6, s.mesh_frequency_hz);
        let w = 2.0 * PI * l as f64 * s.mesh_frequency_hz;
        let supports = r.lumped.supports();
        let g = set.set_geometry();
        let mut largest = 0.0_f64;
        let mut pairs = Vec::new();
        for (member, m) in [("carrier", 0usize), ("ring", 1), ("sun", 2)] {
            for (direction, d) in [("x", 0usize), ("y", 1), ("torque", 2)] {
                if direction == "torque" && member != "ring" {
                    continue;
                }
                let sp = supports.iter().find(|s| s.b[0].0 == 3 * m + d).unwrap();
                let cs = viscous_damping(cfg.bearing_damping_ratio, sp.k, sp.mass);
                let dof = 3 * m + d;
                let scale = if direction == "torque" {
                    g.ring_base_radius
                } else {
                    1.0
                };
                let want = (sp.k * xr[dof] - w * cs * xi[dof])
                    .hypot(sp.k * xi[dof] + w * cs * xr[dof])
                    * scale;
                let got = channel(s, member, direction)[l - 1];
                largest = largest.max(want);
                pairs.push((member, direction, got, want));
            }
        }
        for (member, direction, got, want) in pairs {
            assert!(
                (got - want).abs() < 2e-3 * largest,
                "l = {l} {member} {direction}: {got} vs {want} (largest {largest})"
            );
        }
        // Parker (2000): for 22·l/3 not whole the ring's torque cancels and its translation
        // remains ((22 l ± 1)/3 whole for l = 1; l = 3 the reverse).
        let torque = channel(s, "ring", "torque")[l - 1] / g.ring_base_radius;
        let force = channel(s, "ring", "x")[l - 1].hypot(channel(s, "ring", "y")[l - 1]);
        if l == 1 {
            assert!(torque < 1e-6 * force && force > 1.0, "{torque} {force}");
        } else {
            assert!(force < 1e-6 * torque && torque > 1.0, "{torque} {force}");
        }
    }
}

#[test]
fn an_in_phase_set_without_errors_never_translates() {
    // z_s/N = 8 whole, no pin errors: every planet sees the same excitation at the same time, so
    // the response keeps the set's cyclic symmetry and its central members only rotate (Lin &
    // Parker 1999; Parker 2000), with the real time-varying meshes. Tolerance 1e-9 of the ring's
    // torque line (rounding).
    let text = example().replace("[15.0, 0.0, 0.0]", "[0.0, 0.0, 0.0]");
    let set = with_dynamics(&text, "speed_rpm = [1500.0, 4000.0]");
    let r = set.solve().unwrap();
    let model = set.dynamic_model(&r, set.dynamics().unwrap()).unwrap();
    for s in model.sweep(set.dynamics().unwrap()).unwrap() {
        let scale = channel(&s, "ring", "torque")
            .iter()
            .copied()
            .fold(0.0, f64::max)
            / set.set_geometry().ring_base_radius;
        assert!(scale > 1.0);
        for member in ["sun", "ring", "carrier"] {
            for d in ["x", "y"] {
                let top = channel(&s, member, d).iter().copied().fold(0.0, f64::max);
                assert!(
                    top < 1e-9 * scale,
                    "{} rpm {member} {d}: {top}",
                    s.speed_rpm
                );
            }
        }
        assert!((s.load_sharing_factor - 1.0).abs() < 1e-9);
        assert!(s.dynamic_factor > 1.0);
    }
}

#[test]
fn a_large_error_near_resonance_opens_the_meshes() {
    // A light load (20 N·m: 0.7 µm static mesh deflection) and a 4 µm NSTE of order 1 just
    // below the lowest elastic rotational mode: the drive flanks part, the teeth fly through the
    // backlash and strike again (the vibro-impact of Kahraman & Singh 1990), the mesh force
    // peaks far above the linear response's, and such a response need not repeat (it is
    // flagged unsteady, a warning of the run). 3 % above the mode the same error stays in
    // contact and steady (the linear regime).
    let text = example()
        .replace("torque_nm = 300.0", "torque_nm = 20.0")
        .replace("[15.0, 0.0, 0.0]", "[0.0, 0.0, 0.0]");
    let probe = parse(&text);
    let r = probe.solve().unwrap();
    let rot = r
        .modes
        .iter()
        .find(|m| m.frequency_hz > 1.0 && m.kind == ModeType::Rotational)
        .unwrap()
        .frequency_hz;
    let speed = rot / probe.mesh_cycles_per_input_revolution() * 60.0;
    let run = |f: f64| {
        let set = with_dynamics(&text, &format!("speed_rpm = {}", speed * f));
        let cfg = set.dynamics().unwrap();
        let r = linear(&set, &set.solve().unwrap(), 1, 4e-6);
        SetModel::new(&set, &r, cfg)
            .unwrap()
            .sweep(cfg)
            .unwrap()
            .remove(0)
    };
    let (near, above) = (run(0.97), run(1.03));
    assert!(
        near.meshes.iter().any(|m| m.contact_loss_fraction > 0.0),
        "{near:?}"
    );
    assert!(near.dynamic_factor > 3.0 * above.dynamic_factor.max(1.0) / 2.0);
    assert!(above.steady && above.meshes.iter().all(|m| m.contact_loss_fraction == 0.0));
    let total = 20.0 / probe.set_geometry().sun_base_radius;
    let sum: f64 = above.meshes[..3].iter().map(|m| m.mean_force_n).sum();
    assert!((sum / total - 1.0).abs() < 1e-6, "{sum} vs {total}");
}

#[test]
fn a_sets_dynamics_table_is_checked_whole() {
    let text = format!(
        "{}\n[dynamics]\nspeed_rpm = -5.0\ndamping_ratio = 3.0\npinion_inertia_kg_m2 = 1.0\nbearing_stiffness_n_per_m = 1e8\n",
        example()
    );
    let e = PlanetarySet::parse(&text).unwrap_err();
    let keys: Vec<&str> = e.problems.iter().map(|p| p.key.as_str()).collect();
    for k in [
        "dynamics.speed_rpm",
        "dynamics.damping_ratio",
        "dynamics.pinion_inertia_kg_m2",
        "dynamics.bearing_stiffness_n_per_m",
    ] {
        assert!(keys.contains(&k), "{k} missing from {keys:?}");
    }
    let p = e
        .problems
        .iter()
        .find(|p| p.key == "dynamics.bearing_stiffness_n_per_m")
        .unwrap();
    assert!(p.message.contains("planetary.bearing_stiffness_n_per_m"));
    // Without speed_rpm the input speed is the speed.
    let set = with_dynamics(&example(), "damping_ratio = 0.03");
    assert_eq!(set.dynamics().unwrap().speeds_rpm, vec![1500.0]);
    let e = PlanetarySet::parse(
        &(example().replace("input_speed_rpm = 1500.0", "") + "\n[dynamics]\nrevolutions = 2\n"),
    )
    .unwrap_err();
    assert!(e.problems[0].message.contains("planetary.input_speed_rpm"));
}

#[test]
fn the_response_converges_with_the_time_step() {
    // The example at 3000 rpm (the real time-varying meshes, the pin error) from the default
    // 441 steps per mesh cycle (32 per period of the 13.2 kHz top mode) to 5760. The ring's
    // torque line at mesh order 1 converges with Newmark's second order (each halving of the
    // step cuts the change ≥ 3×; measured 3.8–4.0×). The dynamic factor is a sampled maximum:
    // it converges once the force peaks are resolved (2880 → 5760: < 1e-4) and is within 1 %
    // of that at the default step (measured −0.54 %; docs/model.md §26.6).
    let run = |steps: Option<usize>| {
        let extra = steps.map_or(String::new(), |n| format!("\nsteps_per_mesh_cycle = {n}"));
        let set = with_dynamics(&example(), &format!("speed_rpm = 3000.0{extra}"));
        let r = set.solve().unwrap();
        let cfg = set.dynamics().unwrap();
        let s = set
            .dynamic_model(&r, cfg)
            .unwrap()
            .sweep(cfg)
            .unwrap()
            .remove(0);
        assert!(s.steady);
        (
            s.dynamic_factor,
            channel(&s, "ring", "torque")[0],
            s.steps_per_mesh_cycle,
        )
    };
    let default = run(None);
    assert_eq!(default.2, 441);
    let runs: Vec<_> = [720, 1440, 2880, 5760].map(|n| run(Some(n))).into();
    for w in runs.windows(3) {
        let (d1, d2) = ((w[1].1 - w[0].1).abs(), (w[2].1 - w[1].1).abs());
        assert!(d1 >= 3.0 * d2, "ring torque: changes {d1} then {d2}");
    }
    let finest = runs[3];
    assert!((runs[2].0 / finest.0 - 1.0).abs() < 1e-4, "{runs:?}");
    assert!(
        (default.0 / finest.0 - 1.0).abs() < 1e-2,
        "{default:?} {finest:?}"
    );
    assert!(
        (default.1 / finest.1 - 1.0).abs() < 1e-3,
        "{default:?} {finest:?}"
    );
}
