//! Issue 22's regressions: inputs that gave a silent wrong number, a crash after acceptance, an
//! unbounded cost or a wrong refusal. Each test reproduces the reported input and asserts the
//! refusal (key, value, reason) or the corrected behaviour.

use gearmesh::{Analysis, InputError};

const BASE: &str = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n[pinion]\nteeth = 40\nbore_radius_mm = 6.0\n[gear]\nteeth = 40\nbore_radius_mm = 6.0\n";

fn refused(text: &str) -> InputError {
    Analysis::from_toml(text).expect_err("accepted")
}

fn problem<'a>(e: &'a InputError, key: &str) -> &'a gearmesh::spec::InputProblem {
    e.problems
        .iter()
        .find(|p| p.key == key)
        .unwrap_or_else(|| panic!("no problem for {key}: {e}"))
}

#[test]
fn a_quoted_key_with_a_dot_is_refused_not_dropped() {
    // Formerly: `"load.torque_nm" = 400.0` ran at the default 40 N·m without a word.
    let e = refused(&format!("\"load.torque_nm\" = 400.0\n{BASE}"));
    let p = &e.problems[0];
    assert!(p.message.contains("name contains a dot"), "{e}");
    assert!(p.message.contains("load.torque_nm"), "{e}");
    // Inside a table (Python's cfg["pinion"]["tip_relief.amplitude_um"] becomes this).
    let text = BASE.replace(
        "[pinion]\nteeth = 40\n",
        "[pinion]\nteeth = 40\n\"tip_relief.amplitude_um\" = 10.0\n",
    );
    let e = refused(&text);
    assert!(
        e.problems
            .iter()
            .any(|p| p.key == "pinion.\"tip_relief.amplitude_um\""
                && p.message.contains("pinion.tip_relief.amplitude_um")),
        "{e}"
    );
    // The unquoted dotted key is the real key and is read.
    let a = Analysis::from_toml(&format!("load.torque_nm = 80.0\n{BASE}")).unwrap();
    assert_eq!(a.torque(), 80.0);
}

#[test]
fn unknown_keys_are_reported_in_linear_time_and_bounded_in_number() {
    // 20 000 unknown keys: formerly 5.5 s (each located in the whole text); now the first
    // MAX_UNKNOWN_REPORTED one by one and a count of the rest.
    let mut text = String::from(BASE);
    text.push_str("[model]\n");
    for i in 0..20_000 {
        text.push_str(&format!("k{i} = 1\n"));
    }
    let e = refused(&text);
    let n = gearmesh::keys::MAX_UNKNOWN_REPORTED;
    assert_eq!(e.problems.len(), n + 1, "{}", e.problems.len());
    let last = e.problems.last().unwrap();
    assert!(
        last.message
            .contains(&format!("and {} more unknown", 20_000 - n)),
        "{}",
        last.message
    );
}

#[test]
fn an_input_larger_than_the_limit_is_refused_before_parsing() {
    let big = format!(
        "{BASE}[profile_error]\nharmonics = []\n# {}\n",
        "x".repeat(gearmesh::spec::MAX_INPUT_BYTES)
    );
    let e = gearmesh::spec::parse_toml(&big).expect_err("accepted");
    assert_eq!(e.problems[0].key, "input");
    assert!(e.problems[0].message.contains("8 MiB"), "{e}");
}

#[test]
fn an_extrapolated_body_coupling_never_stiffens_the_mesh() {
    // z = 200, sainsot2004, coupling on, bore 0.4–0.65 R_f: the Xie coupling fit extrapolated
    // to a negative gear coupling (−5.4e-9 m/N reported) whose compliance matrix is still
    // positive definite; it made the mesh 2× stiffer than ISO. Coupling can only soften: the
    // negative part is taken as zero, so K_mean with coupling ≤ K_mean without it.
    for bore_mm in [40.0, 50.0, 60.0] {
        let text = BASE.replacen(
            "[gear]\nteeth = 40\nbore_radius_mm = 6.0",
            &format!("[gear]\nteeth = 200\nbore_radius_mm = {bore_mm}"),
            1,
        ) + "[model]\nfillet = \"sainsot2004\"\ncoupling = true\n[sweep]\npositions_per_cycle = 60\n";
        let k_mean = |t: &str| match Analysis::from_toml(t) {
            Ok(a) => {
                let p = a.prepare();
                let pair = p.pair();
                for i in 0..=20 {
                    let s =
                        pair.s_a + (pair.s_e - pair.base_pitch - pair.s_a) * f64::from(i) / 20.0;
                    let c = p.adjacent_coupling(s, s + pair.base_pitch);
                    for v in [
                        c.pinion_at_earlier,
                        c.pinion_at_later,
                        c.gear_at_earlier,
                        c.gear_at_later,
                    ] {
                        assert!(v >= 0.0, "bore {bore_mm}: coupling {v} at s = {s}");
                    }
                }
                Some(a.run().unwrap().summary.k_mesh_mean_n_per_m)
            }
            Err(e) => {
                // Refused by another guard (the stiffness bound): never a negative coupling.
                assert!(!e.to_string().contains("negative"), "bore {bore_mm}: {e}");
                None
            }
        };
        let with = k_mean(&text);
        let without = k_mean(&text.replace("coupling = true", "coupling = false"));
        if let (Some(w), Some(wo)) = (with, without) {
            assert!(w <= wo * (1.0 + 1e-12), "bore {bore_mm}: {w} > {wo}");
        }
    }
}

#[test]
fn internal_pairs_one_tooth_apart_are_refused() {
    // The pinion's tip circle swallows the ring's: the teeth overlap all around.
    for (zp, zg) in [(30, 31), (60, 61), (100, 101)] {
        let text = format!(
            "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n[pinion]\nteeth = {zp}\nbore_radius_mm = 6.0\n\
             [gear]\ninternal = true\nteeth = {zg}\naddendum_coeff = 0.9\nprofile_shift = -0.25\nrim_outer_radius_mm = {}\n",
            f64::from(zg) * 0.5 + 8.0
        );
        let e = refused(&text);
        assert!(
            e.problems
                .iter()
                .any(|p| p.message.contains("tip interference")
                    || p.message.contains("trochoid")
                    || p.message.contains("overlap")),
            "{zp}/{zg}: {e}"
        );
    }
    // The overlap r_a1 − a − r_a2 by hand for 30/31 (standard tip of the pinion, the ring's tip
    // radius from its addendum and shift): positive, so refused by the tip-circle rule.
    let text = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n[pinion]\nteeth = 30\nbore_radius_mm = 6.0\n\
                [gear]\ninternal = true\nteeth = 31\naddendum_coeff = 0.9\nprofile_shift = -0.25\nrim_outer_radius_mm = 23.5\n";
    let e = refused(text);
    assert!(
        e.problems
            .iter()
            .any(|p| p.message.contains("lies wholly inside")),
        "{e}"
    );
}

#[test]
fn per_tooth_overrides_obey_the_deviation_rule() {
    // Formerly: 1e10 µm in a [[pinion.tooth]] table exited 0 with LSTE p-p 7.27e9 µm.
    for amp in ["1e10", "9999.0"] {
        let text = format!(
            "{BASE}[[pinion.tooth]]\nindex = 3\ntip_relief = {{ amplitude_um = {amp}, length_mm = 0.3 }}\n[sweep]\nspan = \"pinion_revolution\"\npositions_per_cycle = 8\n"
        );
        let e = refused(&text);
        let p = e
            .problems
            .iter()
            .find(|p| p.key.starts_with("pinion.tooth[0]"))
            .unwrap_or_else(|| panic!("{e}"));
        // 1e10 fails the key's fixed range, 9999 µm the deviation rule (0.5·m = 500 µm).
        assert!(
            p.message.contains("0.5·m") || p.message.contains("[0, 10000]"),
            "{e}"
        );
    }
    // A physical per-tooth relief (12 µm on m = 1 mm) is accepted.
    let ok = format!(
        "{BASE}[[pinion.tooth]]\nindex = 3\ntip_relief = {{ amplitude_um = 12.0, length_mm = 0.3 }}\n[sweep]\nspan = \"pinion_revolution\"\npositions_per_cycle = 8\n"
    );
    Analysis::from_toml(&ok).unwrap();
}

#[test]
fn a_spall_deeper_than_half_a_module_is_refused() {
    let text = format!(
        "{BASE}[pinion.spall]\ntooth = 1\nstart_roll_mm = 6.0\nlength_mm = 0.5\nwidth_mm = 20.0\ndepth_um = 999.0\n"
    );
    let e = refused(&text);
    let p = problem(&e, "pinion.spall.depth_um");
    assert!(p.message.contains("half the module"), "{}", p.message);
    // 20 µm (a real pit on m = 1 mm) is accepted as far as the depth goes.
    let ok = text.replace("999.0", "20.0");
    if let Err(e) = Analysis::from_toml(&ok) {
        assert!(
            !e.problems.iter().any(|p| p.key.ends_with("depth_um")),
            "{e}"
        );
    }
}

#[test]
fn a_helical_pair_meshes_on_its_total_contact_ratio() {
    // ε_α < 1 with ε_β large: a helical pair meshes continuously when ε_γ = ε_α + ε_β ≥ 1
    // (ISO 21771). Short teeth (h_a* = 0.35) on 40/40, m_n = 1 mm, β = 30°, b = 20 mm:
    // ε_β = b sin β/(π m_n) = 3.18.
    let text = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\nhelix_angle_deg = 30.0\n\
                [pinion]\nteeth = 40\nbore_radius_mm = 6.0\naddendum_coeff = 0.35\n\
                [gear]\nteeth = 40\nbore_radius_mm = 6.0\naddendum_coeff = 0.35\n[sweep]\npositions_per_cycle = 24\n";
    let a = Analysis::from_toml(text).unwrap_or_else(|e| panic!("{e}"));
    let pair = a.pair();
    assert!(pair.contact_ratio < 1.0, "ε_α = {}", pair.contact_ratio);
    let eb = 20.0 * 30f64.to_radians().sin() / std::f64::consts::PI;
    assert!(
        (pair.helix.overlap_ratio - eb).abs() < 1e-9,
        "{}",
        pair.helix.overlap_ratio
    );
    let run = a.run().unwrap();
    for p in &run.points {
        assert!(p.result.k_mesh.is_finite() && p.result.k_mesh > 0.0);
        let total: f64 = p.result.pairs.iter().map(|q| q.force).sum();
        assert!((total - a.force()).abs() < 1e-9 * a.force());
    }
    // The same teeth on a spur pair (ε_γ = ε_α < 1) are refused, naming the contact ratio.
    let spur = text.replace("helix_angle_deg = 30.0\n", "");
    let e = refused(&spur);
    assert!(
        problem(&e, "pair")
            .message
            .contains("cannot mesh continuously"),
        "{e}"
    );
}

fn dynamics_problems(table: &str) -> Vec<gearmesh::spec::InputProblem> {
    let text = format!("{BASE}[dynamics]\n{table}");
    let spec = gearmesh::spec::parse_toml(&text).unwrap_or_else(|e| panic!("{e}"));
    let a = Analysis::try_from(&spec).unwrap();
    match spec.dynamics.as_ref().unwrap().resolve(&a) {
        Ok(_) => Vec::new(),
        Err(e) => e.problems,
    }
}

#[test]
fn dynamics_parameters_that_cannot_hold_the_gears_in_mesh_are_refused() {
    // Formerly: 1e-6 N/m bearings gave a DTE of 90 m and a dynamic factor of 1.80 (exit 0);
    // 1e-300 exited 1 "not finite". F = 40 N·m / R_bp = 2128.5 N on the 40/40 pair, 0.2·m =
    // 200 µm: the least bearing stiffness is F/(0.2·m) = 1.064e7 N/m.
    for k in ["1e-6", "1e-300", "1.0e7"] {
        let p = dynamics_problems(&format!(
            "speed_rpm = 3000.0\nbearing_stiffness_n_per_m = {k}\n"
        ));
        let p = p
            .iter()
            .find(|p| p.key == "dynamics.bearing_stiffness_n_per_m")
            .unwrap_or_else(|| panic!("{k}: {p:?}"));
        assert!(p.message.contains("give at least 1.06"), "{}", p.message);
    }
    assert!(
        dynamics_problems("speed_rpm = 3000.0\nbearing_stiffness_n_per_m = 1.1e7\n").is_empty()
    );
    // An inertia of 1e-300 kg·m² was blamed on the speed; it is named now.
    let p = dynamics_problems("speed_rpm = 3000.0\npinion_inertia_kg_m2 = 1e-300\n");
    assert!(
        p.iter()
            .any(|p| p.key == "dynamics.pinion_inertia_kg_m2" && p.message.contains("steel disk")),
        "{p:?}"
    );
}

#[test]
fn a_dynamics_run_has_a_bounded_number_of_time_steps() {
    // Formerly: 2000 speeds × 1e5 settling revolutions (≈ 40 h) was accepted.
    let speeds: Vec<String> = (1..=2000).map(|i| format!("{}.0", 100 * i)).collect();
    let p = dynamics_problems(&format!(
        "speed_rpm = [{}]\nmax_settling_revolutions = 100000.0\n",
        speeds.join(", ")
    ));
    let p = p
        .iter()
        .find(|p| p.key == "dynamics.max_settling_revolutions")
        .unwrap_or_else(|| panic!("{p:?}"));
    // 2000 × (1e5 + 1) × 40 teeth × 360 steps = 2.88e12 steps.
    assert!(p.message.contains("2.880e12"), "{}", p.message);
    assert!(p.message.contains(" h of one core"), "{}", p.message);
    assert!(dynamics_problems("speed_rpm = [1000.0, 2000.0]\n").is_empty());
}

#[test]
fn extreme_numbers_are_quoted_short_and_finite() {
    use gearmesh::problems::shown;
    // Formerly 1e308 was quoted with 309 digits and f64::MAX as "inf".
    assert_eq!(shown(1e308), "1e308");
    assert_eq!(shown(f64::MAX), "1.797693135e308");
    assert_eq!(shown(1e-300), "1e-300");
    assert_eq!(shown(40.0), "40");
    assert_eq!(shown(0.1 + 0.2), "0.3");
    assert_eq!(shown(-2.5e20), "-2.5e20");
    let e = refused(&format!(
        "{BASE}[load]\ntorque_nm = 1.7976931348623157e308\n"
    ));
    assert!(
        e.to_string()
            .contains("load.torque_nm = 1.797693135e308: must be"),
        "{e}"
    );
}

#[test]
fn a_misspelt_key_does_not_hide_the_other_problems() {
    // Issue 28: "every problem at once" did not hold: the unknown key was the only problem
    // named, hiding the missing module and the negative torque.
    let text = "[pair]\nmodul_mm = 1.0\nface_width_mm = 20.0\n[pinion]\nteeth = 40\nbore_radius_mm = 6.0\n[gear]\nteeth = 40\nbore_radius_mm = 6.0\n[load]\ntorque_nm = -5.0\n";
    let e = gearmesh::Analysis::from_toml(text).unwrap_err();
    let keys: Vec<&str> = e.problems.iter().map(|p| p.key.as_str()).collect();
    assert_eq!(
        keys,
        ["pair.modul_mm", "pair.module_mm", "load.torque_nm"],
        "{e}"
    );
    // A mistyped value is named once (by the type check), not again by the range check.
    let text = "[pair]\nmodule_mm = \"one\"\nface_width_mm = 20.0\n[pinion]\nteeth = 40\nbore_radius_mm = 6.0\n[gear]\nteeth = 40\nbore_radius_mm = 6.0\n[load]\ntorque_nm = -5.0\n";
    let e = gearmesh::Analysis::from_toml(text).unwrap_err();
    let keys: Vec<&str> = e.problems.iter().map(|p| p.key.as_str()).collect();
    assert_eq!(keys, ["pair.module_mm", "load.torque_nm"], "{e}");
}
