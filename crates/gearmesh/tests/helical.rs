//! Helical pairs by face slicing, lead modifications and misalignment (docs/model.md §22).
//!
//! Independent truths: the unsliced spur model (the spur limit), the textbook contact-ratio
//! formulas (numbers computed by hand in Python, written beside the assertions), the constant
//! contact length of an integer overlap ratio, and the closed-form face load factor of a linear
//! misalignment on independent linear slices.

use gearmesh::{Analysis, RunResult};

/// The paper's Table 1 spur pair (m = 1 mm, 40/40 teeth, W = 20 mm, 40 N·m) with extra lines.
fn table1(pair: &str, model: &str, rest: &str) -> String {
    format!(
        "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n{pair}\n\
         [pinion]\nteeth = 40\nbore_radius_mm = 6.0\n\
         [gear]\nteeth = 40\nbore_radius_mm = 6.0\n\
         [model]\n{model}\n[sweep]\npositions_per_cycle = 48\n{rest}"
    )
}

/// The automotive helical pair of issue 13: m_n = 2.5 mm, 23/47 teeth, α_n = 20°, β = 25°.
fn automotive(face_width_mm: f64, helix_deg: f64, model: &str, rest: &str) -> String {
    format!(
        "[pair]\nmodule_mm = 2.5\nface_width_mm = {face_width_mm}\nhelix_angle_deg = {helix_deg}\n\
         [pinion]\nteeth = 23\nbore_radius_mm = 12.0\n\
         [gear]\nteeth = 47\nbore_radius_mm = 25.0\n\
         [load]\ntorque_nm = 150.0\n\
         [model]\n{model}\n[sweep]\npositions_per_cycle = 64\n{rest}"
    )
}

fn run(text: &str) -> (Analysis, RunResult) {
    let a = Analysis::from_toml(text).unwrap_or_else(|e| panic!("refused: {e}\n{text}"));
    let r = a.run().unwrap_or_else(|e| panic!("failed: {e}\n{text}"));
    (a, r)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// β = 0 with any slice count is the spur pair: K_mesh, LSTE and the force of every tooth pair at
/// every position agree with the unsliced model to 1e-6 relative (the slices of a uniformly
/// loaded face share equally, and the slice law C_h (W/w)^κ (F/n)^κ = C_h F^κ; the residual
/// differences are the solver's 1e-12 tolerance).
#[test]
fn a_spur_pair_sliced_is_the_spur_pair() {
    let relief = "[pinion.tip_relief]\namplitude_um = 8.0\nlength_mm = 0.25\n";
    for contact in ["nonlinear", "linear"] {
        let base = format!("contact = \"{contact}\"\n");
        let (_, spur) = run(&table1("", &base, relief));
        for (slices, coupled) in [(2, true), (7, false), (7, true), (30, true)] {
            let model = format!("{base}slices = {slices}\nslice_coupling = {coupled}\n");
            let (a, sliced) = run(&table1("helix_angle_deg = 0.0", &model, relief));
            assert_eq!(a.settings().slices, slices);
            let mut worst = 0.0_f64;
            for (p, q) in spur.points.iter().zip(&sliced.points) {
                let (p, q) = (&p.result, &q.result);
                worst = worst.max(rel(q.k_mesh, p.k_mesh)).max(rel(q.lste, p.lste));
                assert_eq!(q.loaded_pairs, p.loaded_pairs);
                let (tp, tq) = (p.tooth_pairs(), q.tooth_pairs());
                assert_eq!(tp.len(), tq.len());
                assert!(q.pairs().len() == slices as usize * p.pairs().len());
                for (x, y) in tp.iter().zip(&tq) {
                    assert_eq!(
                        (x.pinion_tooth, x.gear_tooth),
                        (y.pinion_tooth, y.gear_tooth)
                    );
                    assert!(
                        (x.force - y.force).abs()
                            <= 1e-6 * p.pairs().iter().map(|c| c.force).sum::<f64>()
                    );
                    assert!((x.s - y.s).abs() < 1e-15);
                }
            }
            println!("{contact}, {slices} slices, coupled {coupled}: worst relative K/LSTE difference {worst:.2e}");
            assert!(worst < 1e-6, "{contact} {slices} {coupled}: {worst}");
            assert!(
                rel(
                    sliced.summary.k_mesh_mean_n_per_m,
                    spur.summary.k_mesh_mean_n_per_m
                ) < 1e-6
            );
        }
    }
}

/// Transverse, overlap and total contact ratios against the textbook formulas (ISO 21771):
/// m_n = 2.5, α_n = 20°, β = 25°, z = 23/47, b = 20 mm, x = 0, ha* = 1, zero backlash.
/// Hand computation (Python, double precision): m_t = 2.5/cos 25° = 2.758445 mm,
/// α_t = atan(tan 20°/cos 25°) = 21.880233°, r = 31.722115 / 64.823453 mm, r_b = r cos α_t =
/// 29.437009 / 60.153888 mm, r_a = r + m_n = 34.222115 / 67.323453 mm, a = 96.545568 mm,
/// ε_α = [√(r_a1² − r_b1²) + √(r_a2² − r_b2²) − a sin α_t] / (π m_t cos α_t) = 1.455614,
/// ε_β = b sin β/(π m_n) = 20 × 0.422618/(π × 2.5) = 1.076189, ε_γ = 2.531803.
#[test]
fn contact_ratios_follow_the_textbook_formulas() {
    let a = Analysis::from_toml(&automotive(20.0, 25.0, "", "")).unwrap();
    let p = a.pair();
    assert!((p.module * 1e3 - 2.758445).abs() < 1e-6);
    assert!((p.pressure_angle.to_degrees() - 21.880233).abs() < 1e-6);
    assert!((p.center_distance * 1e3 - 96.545568).abs() < 1e-6);
    assert!(
        (p.contact_ratio - 1.455614).abs() < 1e-6,
        "{}",
        p.contact_ratio
    );
    assert!(
        (p.helix.overlap_ratio - 1.076189).abs() < 1e-6,
        "{}",
        p.helix.overlap_ratio
    );
    assert!((p.total_contact_ratio() - 2.531803).abs() < 1e-6);
    assert_eq!(a.settings().slices, gearmesh::spec::DEFAULT_SLICES);
    let r = a.run().unwrap();
    assert_eq!(r.summary.contact_ratio, p.contact_ratio);
    assert!((r.summary.overlap_ratio - 1.076189).abs() < 1e-6);
    assert!((r.summary.total_contact_ratio - 2.531803).abs() < 1e-6);
}

/// Peak-to-peak K_mesh over its mean, over one mesh cycle.
fn ripple(r: &RunResult) -> f64 {
    let s = &r.summary;
    (s.k_mesh_max_n_per_m - s.k_mesh_min_n_per_m) / s.k_mesh_mean_n_per_m
}

/// With linear contact, no coupling and independent slices the mesh stiffness is the sum of the
/// slice stiffnesses along the contact lines. At ε_β = 1 the total contact length is constant
/// (the slice centres form a lattice of pitch p_b/n on the line of action), so the ripple is only
/// the slow variation of the tooth stiffness along the profile and the ±1 slice at the ends; away
/// from an integer ε_β the contact length itself varies and the ripple grows.
#[test]
fn an_integer_overlap_ratio_has_nearly_no_ripple() {
    let model = "contact = \"linear\"\ncoupling = false\nslice_coupling = false\nslices = 60\n";
    // b = π m_n ε_β / sin β (β = 25°): ε_β = 1 ↔ b = 18.584104 mm.
    let width = |eps: f64| std::f64::consts::PI * 2.5 * eps / 25f64.to_radians().sin();
    let mut rows = Vec::new();
    for eps in [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0] {
        let (a, r) = run(&automotive(width(eps), 25.0, model, ""));
        assert!((a.pair().helix.overlap_ratio - eps).abs() < 1e-12);
        rows.push((eps, ripple(&r)));
        println!(
            "ε_β = {eps}: K_mesh ripple (max − min)/mean = {:.4}",
            ripple(&r)
        );
    }
    let at = |e: f64| rows.iter().find(|r| r.0 == e).unwrap().1;
    let (_, spur) = run(&automotive(
        20.0,
        0.0,
        "contact = \"linear\"\ncoupling = false\n",
        "",
    ));
    assert!(at(1.0) < 0.03, "{}", at(1.0));
    assert!(at(2.0) < 0.03, "{}", at(2.0));
    for e in [0.25, 0.5, 0.75, 1.25, 1.5] {
        assert!(at(e) > 3.0 * at(1.0), "ε_β = {e}: {} vs {}", at(e), at(1.0));
    }
    // Ripple grows monotonically from ε_β = 1 towards 0.5 and from 1 towards 1.5; the spur pair
    // (ε_β = 0) ripples at least as much as ε_β = 0.5.
    assert!(at(0.75) < at(0.5) && at(1.0) < at(0.75));
    assert!(at(1.25) < at(1.5));
    println!("spur: {:.4}", ripple(&spur));
    assert!(ripple(&spur) > at(0.5));
}

/// A linear misalignment gap F_βy (y + b/2)/b on a spur pair in its single-pair zone, with
/// independent linear slices and no body coupling: the slice line loads are q_j = c (δ − e_j) with
/// c = K/b the stiffness per unit face width, so K_Hβ = 1 + c F_βy b/(2F) while the whole face is
/// loaded. With n slices whose centres see e_j = F_βy (j + ½)/n the largest is at e_0 = F_βy/(2n):
/// K_Hβ = 1 + K F_βy (1 − 1/n)/(2F) exactly; K is the single-pair stiffness of the unsliced
/// linear model at the same position.
#[test]
fn misalignment_gives_the_iso_face_load_factor() {
    let model = "contact = \"linear\"\ncoupling = false\nslice_coupling = false\n";
    let (_, spur) = run(&table1("", model, ""));
    let n = 40.0;
    let fby = 10e-6;
    let text = table1(
        "[pair.misalignment]\nslope_um = 10.0",
        &format!("{model}slices = 40\n"),
        "",
    );
    let (a, sliced) = run(&text);
    let force = a.force();
    let mut checked = 0;
    for (p, q) in spur.points.iter().zip(&sliced.points) {
        if p.result.pairs().len() != 1 {
            continue;
        }
        let k = force / p.result.lste;
        let continuous = 1.0 + k * fby / (2.0 * force);
        let discrete = 1.0 + k * fby * (1.0 - 1.0 / n) / (2.0 * force);
        let q = &q.result;
        assert!(q.pairs().iter().all(|c| c.loaded), "whole face loaded");
        let got = q.face_load_factor();
        assert!(rel(got, discrete) < 1e-9, "{got} vs {discrete}");
        assert!((got - continuous).abs() <= (continuous - 1.0) / n * 1.000001);
        // The line load integrates to F.
        let total: f64 = q.pairs().iter().map(|c| c.force).sum();
        assert!(rel(total, force) < 1e-12);
        if checked == 0 {
            println!("K = {k:.4e} N/m, F = {force:.2} N: K_Hβ = {got:.6} (formula {continuous:.6}, discrete {discrete:.6})");
        }
        checked += 1;
    }
    assert!(checked > 5, "{checked} single-pair positions");
}

/// A crowned helical pair: the line load integrates to F at every position and the crowning
/// loads the middle of the face more than its ends (at the position of largest face load factor
/// the most loaded slice lies in the middle half of the face), with and without slice coupling.
#[test]
fn crowned_helical_pair_line_load() {
    let crown = "[pinion.lead_crowning]\namplitude_um = 8.0\n";
    for model in ["", "slice_coupling = false\n"] {
        let (a, r) = run(&automotive(20.0, 25.0, model, crown));
        let force = a.force();
        for p in &r.points {
            let total: f64 = p.result.pairs().iter().map(|c| c.force).sum();
            assert!(rel(total, force) < 1e-10, "{total} vs {force}");
            assert!(p.result.k_mesh.is_finite() && p.result.k_mesh > 0.0);
        }
        let worst = r
            .points
            .iter()
            .max_by(|x, y| {
                x.result
                    .face_load_factor()
                    .total_cmp(&y.result.face_load_factor())
            })
            .unwrap();
        let top = worst
            .result
            .pairs()
            .iter()
            .max_by(|x, y| x.force.total_cmp(&y.force))
            .unwrap();
        assert!(
            top.face_position.abs() < 0.25 * 0.020,
            "{}",
            top.face_position
        );
        println!(
            "crowned helical ({model:?}): face load factor max {:.4}, K_mesh mean {:.4e} N/m",
            r.summary.face_load_factor_max, r.summary.k_mesh_mean_n_per_m
        );
    }
}

/// The Pasternak coupling of the slices (docs/model.md §22.4): a uniformly loaded tooth deflects
/// as without it (the links carry nothing), a point load at a face end deflects more than the same
/// load at the face centre (the end slice is supported from one side only), and both deflect far
/// less than an independent slice.
#[test]
fn slice_coupling_spreads_point_loads_and_weakens_the_ends() {
    use gearmesh::model::chain_compliance;
    let n = 30;
    let ground = vec![3.0e-8; n];
    let links = vec![2.0e8; n - 1];
    let c = chain_compliance(&ground, &links);
    let (end, centre) = (c[0], c[(n / 2) * n + n / 2]);
    assert!(end > 1.5 * centre, "{end} vs {centre}");
    assert!(end < 0.5 * ground[0]);
    // Continuous limit of the centre: 1/(2 sqrt(k_g k_c)) = 1/(2 sqrt(3.33e7 × 2e8)) = 6.124e-9.
    let want = 1.0 / (2.0 * (1.0 / 3.0e-8 * 2.0e8_f64).sqrt());
    assert!(rel(centre, want) < 0.05, "{centre} vs {want}");
}

/// Slice convergence of the helical mean mesh stiffness (the numbers of docs/model.md §22.8).
#[test]
fn helical_mean_stiffness_converges_with_slices() {
    let mut means = Vec::new();
    for n in [10, 20, 30, 60, 120] {
        let (_, r) = run(&automotive(20.0, 25.0, &format!("slices = {n}\n"), ""));
        means.push((n, r.summary.k_mesh_mean_n_per_m, ripple(&r)));
        println!(
            "slices {n}: K_mesh mean {:.6e} N/m, ripple {:.4}",
            r.summary.k_mesh_mean_n_per_m,
            ripple(&r)
        );
    }
    let fine = means.last().unwrap().1;
    let at30 = means.iter().find(|m| m.0 == 30).unwrap().1;
    // 30 slices: −0.13 % (measured); 2e-3 leaves room for the discrete contact-line ends.
    assert!(rel(at30, fine) < 2e-3, "{at30} vs {fine}");
}

/// Bad helical and lead input: every problem keyed (field, value, allowed range), all at once.
#[test]
fn bad_input_is_keyed() {
    let problems = |text: &str| match Analysis::from_toml(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.problems,
    };
    let p = problems(&automotive(
        20.0,
        60.0,
        "slices = 0\n",
        "[pinion.end_relief]\namplitude_um = 5.0\n[pair.misalignment]\nslope_um = 2000.0\n",
    ));
    let keys: Vec<&str> = p.iter().map(|p| p.key.as_str()).collect();
    for k in [
        "pair.helix_angle_deg",
        "model.slices",
        "pinion.end_relief.length_mm",
        "pair.misalignment.slope_um",
    ] {
        assert!(keys.contains(&k), "{k} missing in {keys:?}");
    }
    let shown: Vec<String> = p.iter().map(|p| p.to_string()).collect();
    assert!(
        shown
            .iter()
            .any(|s| s.contains("pair.helix_angle_deg = 60") && s.contains("[0, 45]")),
        "{shown:#?}"
    );
    assert!(
        shown
            .iter()
            .any(|s| s.contains("model.slices = 0") && s.contains("[1, 200]")),
        "{shown:#?}"
    );
    // Lead modifications need slices (faults work on slices: tests/faults.rs).
    let p = problems(&table1(
        "",
        "slices = 1\n",
        "[pinion.lead_crowning]\namplitude_um = 5.0\n",
    ));
    assert!(p
        .iter()
        .any(|p| p.key == "model.slices" && p.message.contains("lead modifications")));
    assert!(Analysis::from_toml(&table1(
        "",
        "slices = 4\n",
        "[pinion.crack]\ntooth = 1\ndepth_mm = 0.5\n",
    ))
    .is_ok());
    // The generated form works on helical pairs (the transverse tooth of docs/model.md §12.1).
    assert!(
        Analysis::from_toml(&automotive(20.0, 25.0, "tooth_form = \"generated\"\n", "")).is_ok()
    );
    // Lead modifications alone switch slicing on (30 slices) for a spur pair.
    let a = Analysis::from_toml(&table1(
        "",
        "",
        "[gear.end_relief]\namplitude_um = 5.0\nlength_mm = 3.0\n",
    ))
    .unwrap();
    assert_eq!(a.settings().slices, gearmesh::spec::DEFAULT_SLICES);
    assert!((a.lead().gear().end_relief - 5e-6).abs() < 1e-18);
}

/// An overlap ratio beyond 20 is refused on the helix angle with the ratio it gives
/// (b = 1000 mm, β = 25°, m_n = 2.5 mm: ε_β = 1000 × 0.422618/(π × 2.5) = 53.81).
#[test]
fn a_huge_overlap_ratio_is_refused() {
    let e = Analysis::from_toml(&automotive(1000.0, 25.0, "", "")).unwrap_err();
    let p = e
        .problems
        .iter()
        .find(|p| p.key == "pair.helix_angle_deg")
        .expect("keyed");
    assert!(p.message.contains("53.81"), "{}", p.message);
}

/// ISO 6336-1 method B for the helical pair (docs/model.md §22.7), by hand (Python):
/// cos² β_b cos β = 0.842... × 0.906308 = 0.763371, z_n = 23/0.763371 = 30.1295 and 47/0.763371 =
/// 61.5690; q′ = 0.04723 + 0.15551/30.1295 + 0.25791/61.5690 = 0.0565803 mm·µm/N, c′_th = 17.6740;
/// C_B = 1 + 0.5(1.2 − 1.25) = 0.975 (α_n = 20°); E/E_st = 206.8/206 = 1.003883; line load
/// 236.4 N/mm > 100 (no low-load factor); c′ = 17.6740 × 0.8 × 0.975 × 1.003883 × cos 25° =
/// 12.54261; c_γα = c′(0.75 × 1.455614 + 0.25) = 16.82856; c_γβ = 0.85 c_γα = 14.30428 N/(mm·µm).
#[test]
fn iso_6336_method_b_for_the_helical_pair() {
    let a = Analysis::from_toml(&automotive(20.0, 25.0, "", "")).unwrap();
    let iso = gearmesh::iso6336::method_b(a.pair(), a.torque());
    assert!((iso.q_min - 0.0565803).abs() < 1e-7, "{}", iso.q_min);
    assert!((iso.c_single - 12.54261).abs() < 1e-5, "{}", iso.c_single);
    assert!((iso.c_mesh - 16.82856).abs() < 1e-5, "{}", iso.c_mesh);
    assert!((iso.c_gamma_beta.unwrap() - 14.30428).abs() < 1e-5);
    assert_eq!(iso.low_load_factor, 1.0);
    // The spur pair keeps no c_γβ and its c′ (β = 0 changes nothing).
    let spur = Analysis::from_toml(&table1("", "", "")).unwrap();
    assert!(gearmesh::iso6336::method_b(spur.pair(), spur.torque())
        .c_gamma_beta
        .is_none());
}

/// K_mesh mean, LSTE peak-to-peak, K_Hβ max and the largest line load of one run.
fn converged_measures(r: &RunResult) -> [f64; 4] {
    let s = &r.summary;
    let lste: Vec<f64> = r.points.iter().map(|p| p.result.lste).collect();
    let pp = lste.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v))
        - lste.iter().fold(f64::INFINITY, |m, &v| m.min(v));
    [
        s.k_mesh_mean_n_per_m,
        pp,
        s.k_h_beta_max,
        s.line_load_max_n_per_m,
    ]
}

/// Slice convergence at the default slicing (docs/model.md §22.8): from n = 40 (the default) to
/// 80 slices K_mesh mean, LSTE peak-to-peak, K_Hβ and the largest line load change by ≤ 1 % on a
/// crowned spur pair, a misaligned spur pair and the automotive helical pair of issue 23; and
/// the order of convergence of K_mesh on the misaligned pair from 10, 20, 40 slices is one (the
/// edge of the loaded zone inside the face moves in steps of one slice: an O(w) error), measured
/// p = log2((K10 − K20)/(K20 − K40)) = 1.02.
#[test]
fn the_default_slicing_is_converged() {
    let crowned = table1("", "", "[pinion.lead_crowning]\namplitude_um = 10.0\n");
    let misaligned = table1("[pair.misalignment]\nslope_um = 15.0\n", "", "");
    let helical = "[pair]\nmodule_mm = 2.0\nface_width_mm = 22.0\nhelix_angle_deg = 25.0\n\
        [pair.misalignment]\nslope_um = 10.0\n\
        [pinion]\nteeth = 23\nbore_radius_mm = 10.0\n[pinion.lead_crowning]\namplitude_um = 5.0\n\
        [gear]\nteeth = 41\nbore_radius_mm = 20.0\n[load]\ntorque_nm = 200.0\n\
        [model]\n\n[sweep]\npositions_per_cycle = 24\n"
        .to_string();
    let at = |text: &str, n: u32| {
        let t = text.replace("[model]\n", &format!("[model]\nslices = {n}\n"));
        converged_measures(&run(&t).1)
    };
    for (name, text) in [
        ("crowned", &crowned),
        ("misaligned", &misaligned),
        ("helical", &helical),
    ] {
        let (a, _) = run(text);
        assert_eq!(a.settings().slices, gearmesh::spec::DEFAULT_SLICES);
        let (coarse, fine) = (at(text, 40), at(text, 80));
        for (k, what) in ["K_mesh", "LSTE p-p", "K_Hβ", "w max"].iter().enumerate() {
            let change = rel(coarse[k], fine[k]);
            println!(
                "{name} {what}: {:.6e} → {:.6e} ({:+.3} %)",
                coarse[k],
                fine[k],
                100.0 * change
            );
            assert!(
                change <= 0.01,
                "{name} {what}: {} vs {}",
                coarse[k],
                fine[k]
            );
        }
    }
    let k: Vec<f64> = [10, 20, 40]
        .iter()
        .map(|&n| at(&misaligned, n)[0])
        .collect();
    let order = ((k[0] - k[1]) / (k[1] - k[2])).log2();
    println!("misaligned K_mesh {k:?}: order {order:.3}");
    assert!((0.8..1.3).contains(&order), "order {order}");
}
