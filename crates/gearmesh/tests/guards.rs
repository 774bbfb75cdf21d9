//! Physical guards (`gearmesh::validation::guards`): designs whose answers cannot be true are
//! refused with the key, the value, the rule and the alternative; physical designs pass.

use gearmesh::validation::guards::{single_pair_stiffness, MAX_DEVIATION_MODULE, STIFFNESS_FACTOR};
use gearmesh::{Analysis, InputError};

mod common;
use common::TABLE1 as BASE;

fn refused(text: &str) -> InputError {
    Analysis::from_toml(text).expect_err("accepted")
}

fn problem<'a>(e: &'a InputError, key: &str) -> &'a gearmesh::spec::InputProblem {
    e.problems
        .iter()
        .find(|p| p.key == key)
        .unwrap_or_else(|| panic!("no problem for {key}: {e}"))
}

/// K₁ at the pitch point over ISO 6336-1 method B's c′·b.
fn iso_ratio(a: &Analysis) -> f64 {
    let p = a.prepare();
    let pair = p.pair();
    let s = (pair.pinion.base_radius * pair.working_pressure_angle.tan()).clamp(pair.s_a, pair.s_e);
    let iso = gearmesh::iso6336::method_b(pair, a.torque());
    single_pair_stiffness(&p, s, a.force()) / (iso.c_single_n_per_m / iso.low_load_factor)
}

#[test]
fn the_reported_impossible_designs_are_refused() {
    // z = 400 on a 6 mm bore: K ≈ 1e7 N/m, 25× below any physical value.
    let e = refused(
        &BASE
            .replace("teeth = 40\nbore_radius_mm = 6.0\n[model]", "")
            .replacen("[gear]\nteeth = 40", "[gear]\nteeth = 400", 1),
    );
    let p = problem(&e, "pair");
    assert!(
        p.message.contains("0.030 × ISO 6336-1 method B"),
        "{}",
        p.message
    );
    assert!(
        p.message.contains("[1/5, 5]") && p.message.contains("extrapolated"),
        "{}",
        p.message
    );
    // z = 200, sainsot2004 with coupling: the Xie coupling fit extrapolated to a compliance
    // matrix that is not positive definite (formerly a negative mesh stiffness with exit 0).
    let text = BASE.replacen("[gear]\nteeth = 40", "[gear]\nteeth = 200", 1)
        + "[model]\nfillet = \"sainsot2004\"\ncoupling = true\n";
    let e = refused(&text);
    let p = problem(&e, "model.coupling");
    assert!(p.message.contains("not positive definite"), "{}", p.message);
    assert!(
        p.message.contains("set model.coupling = false"),
        "{}",
        p.message
    );
    assert!(p.message.contains("gear hf = 16.4583"), "{}", p.message);
    // Without coupling, hf = 16.5 is still far outside the fillet fit (1.4 ≤ hf ≤ 7): Sainsot
    // extrapolated gives 0.197 × ISO, below the bound. A bore within the fillet fit (20 mm,
    // hf = 4.9) but with θf = 0.012 outside the coupling fit (0.04–0.08): the extrapolated gear
    // coupling is negative (−2.9e-9 m/N, formerly used: 2× ISO's stiffness); since issue 22 it
    // is taken as zero there, and the pair runs with positive, finite stiffness either way.
    let e = refused(&text.replace("coupling = true", "coupling = false"));
    assert!(problem(&e, "pair").message.contains("0.197 ×"), "{e}");
    let bore20 = text.replace(
        "[gear]\nteeth = 200\nbore_radius_mm = 6.0",
        "[gear]\nteeth = 200\nbore_radius_mm = 20.0",
    );
    // Where the extrapolated fit turns negative it is taken as zero (stiffness::coupling), so
    // the pair runs, no stiffer than without coupling.
    let with = Analysis::from_toml(&bore20).unwrap().run().unwrap();
    let ok = bore20.replace("coupling = true", "coupling = false");
    let without = Analysis::from_toml(&ok).unwrap().run().unwrap();
    assert!(
        with.summary.k_mesh_mean_n_per_m <= without.summary.k_mesh_mean_n_per_m,
        "{} > {}",
        with.summary.k_mesh_mean_n_per_m,
        without.summary.k_mesh_mean_n_per_m
    );
    let a = Analysis::from_toml(&ok).unwrap();
    let r = a.run().unwrap();
    assert!(r
        .points
        .iter()
        .all(|p| p.result.k_mesh > 0.0 && p.result.k_mesh.is_finite()));
}

#[test]
fn physical_designs_pass_within_the_stated_bound() {
    // 40/40 teeth, m = 1 mm, 6 mm bores: K₁/c′b = 0.735 (the model is below ISO's solid-disc
    // value, as the paper's Fig. 12 comparison shows); well inside [1/5, 5].
    let a = Analysis::from_toml(BASE).unwrap();
    let r = iso_ratio(&a);
    assert!((0.73..0.74).contains(&r), "{r}");
    assert!(r > 1.0 / STIFFNESS_FACTOR && r < STIFFNESS_FACTOR);
    // Every shipped example (first study variant) passes the guards, its ratio in 0.4..0.9.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut n = 0;
    for dir in [root.clone(), root.join("paper")] {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_none_or(|x| x != "toml") {
                continue;
            }
            let text = std::fs::read_to_string(&p).unwrap();
            for a in example_analyses(&p, &text) {
                let r = iso_ratio(&a);
                // A helical pair (docs/model.md §22.7): the whole-face transverse section against
                // c′ = c′_th … cos β — 0.97 for examples/helical_automotive.toml; the guard's bound
                // [1/5, 5] is the same for both.
                // An internal pair (docs/model.md §24): 1.02 for examples/internal_planetary.toml —
                // the ring tooth and the concave contact are stiffer, while ISO's q′ only sets
                // z_n2 = ∞.
                let hi = if a.pair().helix.is_spur() && !a.pair().is_internal() {
                    0.9
                } else {
                    1.1
                };
                assert!((0.4..hi).contains(&r), "{}: {r}", p.display());
                n += 1;
            }
        }
    }
    assert!(n >= 15, "{n} examples");
}

/// The pair of an example file (its first study variant), or every stage of a unit file.
fn example_analyses(path: &std::path::Path, text: &str) -> Vec<Analysis> {
    if gearmesh::unit::is_unit_text(text) {
        let dir = path.parent().unwrap().to_path_buf();
        let mut read = |f: &str| std::fs::read_to_string(dir.join(f)).map_err(|e| e.to_string());
        let unit = gearmesh::unit::Unit::parse(text, &mut read)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        return unit.stages().iter().map(|s| s.analysis().clone()).collect();
    }
    if gearmesh::planetary::is_planetary_text(text) {
        // A planetary set: its sun–planet and planet–ring meshes.
        let set = gearmesh::planetary::PlanetarySet::parse(text)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        return vec![set.sun_planet().clone(), set.planet_ring().clone()];
    }
    let mut t: toml::Table = toml::from_str(text).unwrap();
    t.remove("study");
    vec![Analysis::from_toml(&toml::to_string(&t).unwrap())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))]
}

#[test]
fn unit_mistakes_are_refused_or_warned() {
    // GPa typed into the MPa field.
    let e = refused(&BASE.replacen(
        "bore_radius_mm = 6.0",
        "bore_radius_mm = 6.0\nyoungs_modulus_mpa = 206.8",
        1,
    ));
    let p = problem(&e, "pinion.youngs_modulus_mpa");
    assert!(
        p.message.contains("typed in GPa? 206.8 GPa is 206800 MPa"),
        "{}",
        p.message
    );
    // A polymer (POM, 2 800 MPa) is an engineering material: accepted.
    let pom = BASE.replace(
        "bore_radius_mm = 6.0",
        "bore_radius_mm = 6.0\nyoungs_modulus_mpa = 2800.0",
    );
    let a = Analysis::from_toml(&(pom.clone() + "[load]\ntorque_nm = 1.0\n")).unwrap();
    assert!(a
        .check_warnings(&a.prepare())
        .iter()
        .all(|w| w.code != "large_deflection"));
    // N·mm typed as N·m on a 2 mm module: the reported 16 mm transmission error.
    let m2 = BASE
        .replace("module_mm = 1.0", "module_mm = 2.0")
        .replace("bore_radius_mm = 6.0", "bore_radius_mm = 12.0");
    let e = refused(&(m2.clone() + "[load]\ntorque_nm = 100000.0\n"));
    let p = problem(&e, "load.torque_nm");
    assert!(
        p.message.contains("typed in N·mm? (100000 N·mm = 100 N·m)"),
        "{}",
        p.message
    );
    // The default 40 N·m on this pair: no warning (deflection ≈ 0.003·m).
    let a = Analysis::from_toml(&m2).unwrap();
    assert!(a
        .check_warnings(&a.prepare())
        .iter()
        .all(|w| w.code != "large_deflection"));
    // Between the warning (0.02·m) and the refusal (0.2·m): a warning with the numbers. Table 1
    // at 40 N·m deflects 0.0134·m; at 200 N·m ≈ 0.06·m.
    let a = Analysis::from_toml(&(BASE.to_string() + "[load]\ntorque_nm = 200.0\n")).unwrap();
    let w = a
        .check_warnings(&a.prepare())
        .into_iter()
        .find(|w| w.code == "large_deflection")
        .expect("warned");
    assert!(
        w.message.contains("T0 = 200 N·m") && w.message.contains("·m"),
        "{}",
        w.message
    );
    // The polymer at a steel load: refused (its modulus is 74× lower).
    let e = refused(&(pom + "[load]\ntorque_nm = 40.0\n"));
    problem(&e, "load.torque_nm");
}

#[test]
fn deviations_are_bounded_relative_to_the_module() {
    let max_um = MAX_DEVIATION_MODULE * 1000.0; // module 1 mm
                                                // The reported 1e20 µm profile deviation (harmonic and tabulated) and an oversized relief.
    let harmonic = |um: &str| {
        BASE.to_string()
            + &format!("[profile_error]\nharmonics = [{{ order = 2, amplitude_um = {um}, phase_rad = 0.0 }}]\n")
    };
    problem(
        &refused(&harmonic("1e20")),
        "profile_error.harmonics[0].amplitude_um",
    );
    let e = refused(&harmonic("600.0"));
    let p = problem(&e, "profile_error.harmonics[0].amplitude_um");
    assert!(
        p.message.contains("at most 0.5·m = 500.0 µm for m = 1 mm"),
        "{}",
        p.message
    );
    let text = BASE.replacen(
        "bore_radius_mm = 6.0\n",
        "bore_radius_mm = 6.0\n[pinion.profile_deviation]\nroll_mm = [4.0, 5.0, 6.0]\ndeviation_um = [0.0, 1e20, 0.0]\n",
        1,
    );
    let e = refused(&text);
    problem(&e, "pinion.profile_deviation.deviation_um[1]");
    let relief = |um: f64| {
        BASE.replacen(
            "bore_radius_mm = 6.0\n",
            &format!(
                "bore_radius_mm = 6.0\n[pinion.tip_relief]\namplitude_um = {um}\nlength_mm = 0.5\n"
            ),
            1,
        )
    };
    problem(
        &refused(&relief(max_um + 1.0)),
        "pinion.tip_relief.amplitude_um",
    );
    let a = Analysis::from_toml(&relief(max_um)).unwrap();
    let r = a.run().unwrap();
    assert!(r
        .points
        .iter()
        .all(|p| p.result.k_mesh.is_finite() && p.result.lste.is_finite()));
    // A tolerance band beyond the bound is refused as well.
    let t = relief(10.0) + "[tolerance]\nsamples = 2\nvary = [{ parameter = \"pinion.tip_relief.amplitude_um\", distribution = \"uniform\", low = 0.0, high = 600.0 }]\n";
    let e = refused(&t);
    let p = problem(&e, "tolerance.vary[0].low");
    assert!(p.message.contains("[0, 500]"), "{}", p.message);
}

#[test]
fn a_helical_guard_names_the_transverse_module() {
    // m_n = 2 mm, β = 30°: the guards scale with m_t = 2/cos 30° = 2.3094 mm and say so.
    let text = "[pair]\nmodule_mm = 2.0\nface_width_mm = 20.0\nhelix_angle_deg = 30.0\n[pinion]\nteeth = 30\nbore_radius_mm = 10.0\n[pinion.tip_relief]\namplitude_um = 5000.0\nlength_mm = 1.0\n[gear]\nteeth = 60\nbore_radius_mm = 20.0\n";
    let e = gearmesh::Analysis::from_toml(text).unwrap_err().to_string();
    assert!(
        e.contains("m_t = 2.3094 mm, the transverse module m_n/cos β"),
        "{e}"
    );
}
