//! The validation rules and warnings of `docs/input.md`, each on both sides of its limit.
//!
//! Expected numbers (tip thicknesses, form-circle roll lengths, contact ratios) were computed
//! independently in Python from the textbook formulas of docs/model.md §2 (double precision); the
//! tolerances are stated at each assertion.

use gearmesh::spec::InputProblem;
use gearmesh::validation::{
    form_roll_length, min_shift_without_undercut, normal_backlash, tip_thickness,
};
use gearmesh::{Analysis, InputError};

/// The Table 1 pair as TOML, with `extra` lines appended to the tables they name.
fn table1_with(pinion: &str, gear: &str, pair: &str, rest: &str) -> String {
    format!(
        "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n{pair}\n\
         [pinion]\nteeth = 40\nbore_radius_mm = 6.0\n{pinion}\n\
         [gear]\nteeth = 40\nbore_radius_mm = 6.0\n{gear}\n{rest}"
    )
}

fn errors(text: &str) -> Vec<InputProblem> {
    match Analysis::from_toml(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(InputError { problems }) => problems,
    }
}

fn accepted(text: &str) -> Analysis {
    Analysis::from_toml(text).unwrap_or_else(|e| panic!("refused: {e}\n{text}"))
}

fn find<'a>(problems: &'a [InputProblem], key: &str) -> &'a InputProblem {
    problems
        .iter()
        .find(|p| p.key == key)
        .unwrap_or_else(|| panic!("no problem for {key}: {problems:?}"))
}

fn codes(a: &Analysis) -> Vec<&'static str> {
    a.run().unwrap().warnings.iter().map(|w| w.code).collect()
}

#[test]
fn undercut_names_teeth_shift_and_the_remedy() {
    let text = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n\
                [pinion]\nteeth = 12\nbore_radius_mm = 3.0\n\
                [gear]\nteeth = 40\nbore_radius_mm = 6.0\n";
    let p = errors(text);
    let u = find(&p, "pinion.teeth");
    assert_eq!(u.value, "12");
    assert!(
        u.message.contains(
            "undercuts with profile_shift = 0 (need at least 17 teeth or profile_shift ≥ 0.298"
        ),
        "{}",
        u.message
    );
    // x_min = 1 − 12 sin²20°/2 = 0.298133 (Python), to 1e-12.
    let x_min = min_shift_without_undercut(12, 1.0, 20f64.to_radians());
    assert!((x_min - 0.298_133_329_356_933_9).abs() < 1e-12, "{x_min}");
}

fn pinion_case(teeth: u32, shift: f64) -> String {
    format!(
        "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n\
         [pinion]\nteeth = {teeth}\nprofile_shift = {shift}\nbore_radius_mm = 2.0\n\
         [gear]\nteeth = 40\nbore_radius_mm = 6.0\n"
    )
}

#[test]
fn undercut_limit_on_both_sides() {
    // Exact limits: z = 17.10 at x = 0; x = 0.2981 at z = 12; tolerance 0.01 in x.
    accepted(&pinion_case(17, 0.0));
    errors(&pinion_case(16, 0.0));
    accepted(&pinion_case(12, 0.29));
    let p = errors(&pinion_case(12, 0.28));
    assert_eq!(find(&p, "pinion.teeth").value, "12");
}

#[test]
fn pointed_tip_is_refused_below_a_fifth_of_the_module() {
    // z = 12, x = 0.8: s_a = 0.019564 mm (Python) < 0.2 mm.
    let p = errors(&pinion_case(12, 0.8));
    let t = find(&p, "pinion.profile_shift");
    assert!(
        t.message
            .contains("pointed tooth: tip thickness s_a = 0.0196 mm < 0.2·m = 0.2000 mm"),
        "{}",
        t.message
    );
    // z = 12, x = 0.3: s_a = 0.435738 mm, accepted.
    let a = accepted(&pinion_case(12, 0.3));
    assert!((tip_thickness(&a.pair().pinion) * 1e3 - 0.435_738_051_667_132).abs() < 1e-9);
    // Table 1 gear: s_a = 0.760664 mm (Python), to 1e-9 mm.
    let t1 = accepted(&table1_with("", "", "", ""));
    assert!((tip_thickness(&t1.pair().gear) * 1e3 - 0.760_664_481_514_135).abs() < 1e-9);
}

#[test]
fn tip_inside_base_circle_is_refused_not_nan() {
    let text = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n\
                [pinion]\nteeth = 12\nprofile_shift = -1.0\naddendum_coeff = 0.1\ntip_clearance_coeff = 0.0\nbore_radius_mm = 1.0\n\
                [gear]\nteeth = 40\nbore_radius_mm = 6.0\n";
    let p = errors(text);
    assert!(find(&p, "pinion.addendum_coeff")
        .message
        .contains("inside the base circle"));
}

#[test]
fn gear_tip_below_the_pinion_form_circle_is_interference() {
    // z = 20/100, x = 0, gear ha* = 1.2: s_A = 0.17706 mm but the pinion involute starts at roll
    // length ρ_F = 0.49640 mm (Python): the gear tip digs into the pinion fillet.
    let text = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n\
                [pinion]\nteeth = 20\nbore_radius_mm = 4.0\n\
                [gear]\nteeth = 100\naddendum_coeff = 1.2\nbore_radius_mm = 20.0\n";
    let p = errors(text);
    let i = find(&p, "gear.addendum_coeff");
    assert_eq!(i.value, "1.2");
    assert!(i.message.contains("s_A = 0.1771 mm"), "{}", i.message);
    assert!(i.message.contains("roll length 0.4964 mm"), "{}", i.message);
    // The same pair with standard addenda: s_A = 0.8116 mm > ρ_F, accepted.
    let ok = accepted(&text.replace("addendum_coeff = 1.2\n", ""));
    let rho = form_roll_length(
        &ok.pair().pinion,
        ok.pair().module,
        ok.pair().pressure_angle,
    );
    assert!((rho * 1e3 - 0.496_397_033_093_599_4).abs() < 1e-9, "{rho}");
    assert!(ok.pair().s_a > rho);
    // z = 18/150, x = 0: s_A = 0.28677 mm > ρ_F = 0.15438 mm (Python): no interference. (The
    // 150-tooth gear needs the Sainsot fit: see `fillet_fit_that_turns_negative_is_refused`.)
    accepted(
        "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n\
         [pinion]\nteeth = 18\nbore_radius_mm = 3.0\n\
         [gear]\nteeth = 150\nbore_radius_mm = 30.0\n[model]\nfillet = \"sainsot2004\"\n",
    );
}

#[test]
fn fillet_fit_that_turns_negative_is_refused() {
    // z = 150, hf = 2.46, θf = 0.0161 rad: Table A.1 (fitted for 0.04 ≤ θf ≤ 0.08) extrapolates
    // to a negative fillet compliance; the Sainsot fit (0.01 ≤ θf ≤ 0.12) stays positive.
    let text = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n\
                [pinion]\nteeth = 18\nbore_radius_mm = 3.0\n\
                [gear]\nteeth = 150\nbore_radius_mm = 30.0\n";
    let p = errors(text);
    let b = find(&p, "gear.bore_radius_mm");
    assert!(
        b.message.contains("non-positive compliance"),
        "{}",
        b.message
    );
    assert!(!p.iter().any(|p| p.key.starts_with("pinion")));
    // The Table 1 gear at the same hf is far inside the fit and accepted.
    accepted(&table1_with("", "", "", ""));
}

#[test]
fn centre_distance_below_zero_backlash_is_refused_above_is_a_note() {
    // Table 1: a0 = 40 mm exactly.
    let p = errors(&table1_with("", "", "center_distance_mm = 39.99", ""));
    let c = find(&p, "pair.center_distance_mm");
    assert!(c.message.contains("negative backlash"), "{}", c.message);
    let exact = accepted(&table1_with("", "", "center_distance_mm = 40.0", ""));
    assert!(normal_backlash(exact.pair()).abs() < 1e-15);
    assert!(!codes(&exact).contains(&"backlash"));
    // a = 40.01 mm: j_n ≈ 2 Δa sin α0 = 6.8404 µm to first order in Δa; the second-order term
    // is of relative size Δa/(a tan²α0) ≈ 2e-3, hence the 3e-3 tolerance.
    let wide = accepted(&table1_with("", "", "center_distance_mm = 40.01", ""));
    let jn = normal_backlash(wide.pair());
    let first_order = 2.0 * 0.01e-3 * 20f64.to_radians().sin();
    assert!(
        (jn / first_order - 1.0).abs() < 3e-3,
        "{jn} vs {first_order}"
    );
    assert!(codes(&wide).contains(&"backlash"));
    // A shifted pair at its default (zero-backlash) distance has zero backlash.
    let shifted = accepted(&table1_with(
        "profile_shift = 0.4",
        "profile_shift = -0.1",
        "",
        "",
    ));
    assert!(normal_backlash(shifted.pair()).abs() < 1e-15);
}

/// docs/model.md §2.1: a centre distance short of a0 by no more than the rounding of the given
/// numbers explains, δ = 0.5 µm + 2 · 0.0005 · m_n sin α_t / sin α_wt0, is taken as a0 with the
/// `backlash_rounding` note. Table 1 (m = 1 mm, x = 0): α_wt0 = α_t, δ = 0.5 + 1.0 = 1.5 µm.
#[test]
fn centre_distance_within_rounding_of_a0_is_taken_as_a0_beyond_it_refused() {
    let inside = accepted(&table1_with("", "", "center_distance_mm = 39.9986", ""));
    assert!((inside.pair().center_distance - 40e-3).abs() < 1e-15);
    assert_eq!(inside.pair().rounded_center_distance, Some(39.9986e-3));
    let codes: Vec<&str> = inside.input_warnings().iter().map(|w| w.code).collect();
    assert_eq!(codes, ["backlash_rounding"]);
    assert!(normal_backlash(inside.pair()).abs() < 1e-15);
    let p = errors(&table1_with("", "", "center_distance_mm = 39.9984", ""));
    let c = find(&p, "pair.center_distance_mm");
    assert!(c.message.contains("1.500 µm"), "{}", c.message);
}

#[test]
fn nan_and_infinity_literals_are_refused_by_range_or_type() {
    // TOML 1.0 has nan and inf float literals: the parser accepts them, validation refuses them.
    for lit in ["nan", "+nan", "-nan", "inf", "+inf", "-inf"] {
        let text = table1_with("", "", "", &format!("[load]\ntorque_nm = {lit}\n"));
        let p = errors(&text);
        let t = find(&p, "load.torque_nm");
        assert!(
            t.message.contains("must be a finite number"),
            "{lit}: {t:?}"
        );
        let text = format!(
            "[pair]\nmodule_mm = {lit}\nface_width_mm = 20.0\n[pinion]\nteeth = 40\nbore_radius_mm = 6.0\n[gear]\nteeth = 40\nbore_radius_mm = 6.0\n"
        );
        assert_eq!(find(&errors(&text), "pair.module_mm").key, "pair.module_mm");
    }
    // In an integer key it is a type error, named by its key, with a location.
    let p = errors("[pinion]\nteeth = nan\n");
    assert_eq!(p[0].key, "pinion.teeth");
    assert_eq!(p[0].message, "expected an integer, got nan");
    assert!(p[0].location.is_some());
    // Inside a measured chart.
    let p = errors(&table1_with(
        "[pinion.profile_deviation]\nroll_mm = [5.0, inf]\ndeviation_um = [0.0, 1.0]",
        "",
        "",
        "",
    ));
    find(&p, "pinion.profile_deviation.deviation_um");
}

#[test]
fn every_problem_is_reported_at_once() {
    let text = "[pair]\nface_width_mm = 20.0\n\
                [pinion]\nteeth = 40\nbore_radius_mm = 6.0\npoisson_ratio = 0.6\n\
                [gear]\nteeth = 5\nbore_radius_mm = 6.0\n\
                [load]\ntorque_nm = -1.0\n\
                [sweep]\npositions_per_cycle = 100000\ncycles = 10000\n";
    let p = errors(text);
    let keys: Vec<&str> = p.iter().map(|p| p.key.as_str()).collect();
    for k in [
        "pair.module_mm",
        "pinion.poisson_ratio",
        "gear.teeth",
        "load.torque_nm",
        "sweep.cycles",
    ] {
        assert!(keys.contains(&k), "{k} missing from {keys:?}");
    }
    assert!(find(&p, "pinion.poisson_ratio")
        .message
        .contains("(0, 0.5)"));
    assert!(find(&p, "sweep.cycles")
        .message
        .contains("1000000000 positions"));
}

#[test]
fn fitted_range_warnings_reach_the_run_result() {
    // bore 2 mm: hf = 18.75/2 = 9.375 > 5, outside both the fillet and the coupling fits.
    let a = accepted(&table1_with("", "", "", "").replacen(
        "bore_radius_mm = 6.0",
        "bore_radius_mm = 2.0",
        1,
    ));
    let c = codes(&a);
    assert!(
        c.contains(&"fillet_fit_range") && c.contains(&"coupling_fit_range"),
        "{c:?}"
    );
    // Table 1 with r_int = 6 mm (hf = 3.125, θf = 0.0543) is inside both fits.
    assert!(codes(&accepted(&table1_with("", "", "", ""))).is_empty());
}

#[test]
fn contact_ratio_two_with_coupling_warns_adjacency() {
    // α0 = 14°, z = 100/100, ha* = 1.2: ε = 2.79 ≥ 2 (computed by the engine, checked below).
    let text = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\npressure_angle_deg = 14.0\n\
                [pinion]\nteeth = 100\nbore_radius_mm = 30.0\naddendum_coeff = 1.2\n\
                [gear]\nteeth = 100\nbore_radius_mm = 30.0\naddendum_coeff = 1.2\n\
                [sweep]\npositions_per_cycle = 20\n";
    let a = accepted(text);
    assert!(a.pair().contact_ratio >= 2.0, "{}", a.pair().contact_ratio);
    assert!(codes(&a).contains(&"coupling_adjacent_only"));
    let off = accepted(&format!("{text}[model]\ncoupling = false\n"));
    assert!(!codes(&off).contains(&"coupling_adjacent_only"));
}

#[test]
fn a_pair_that_never_carries_load_is_reported() {
    // Pinion relief of 0.5 mm (the 0.5·m bound of the guards) starting 0.1 mm before s_A + p_b
    // (on the LOA): pair 2 always sits on the relief, at least 22 µm deep, while the single-pair
    // deflection at 40 N·m is ~10 µm.
    let t1 = accepted(&table1_with("", "", "", ""));
    let p = t1.pair();
    let la_mm = (p.s_e - (p.s_a + p.base_pitch)) * 1e3 + 0.1;
    let relief = format!(
        "[pinion.tip_relief]\namplitude_um = 500.0\nlength_mm = {la_mm}\nlength_measure = \"line_of_action\""
    );
    let a = accepted(&table1_with(&relief, "", "", ""));
    let run = a.run().unwrap();
    let w: Vec<_> = run
        .warnings
        .iter()
        .filter(|w| w.code == "pair_never_loaded")
        .collect();
    assert_eq!(w.len(), 1, "{:?}", run.warnings);
    assert!(
        w[0].message.starts_with("tooth pair 2 "),
        "{}",
        w[0].message
    );
    assert!(run.points.iter().all(|p| p.result.loaded_pairs == 1));
    // A paper-sized relief (Cn = 0.6, Ln = 0.5: 12 µm over 0.3 mm) leaves both pairs loaded.
    let paper = "[pinion.tip_relief]\namplitude_um = 12.0\nlength_mm = 0.3";
    assert!(!codes(&accepted(&table1_with(paper, "", "", ""))).contains(&"pair_never_loaded"));
}

#[test]
fn relief_longer_than_the_active_profile_is_a_warning() {
    // s_E − s_A = 5.0586 mm: a 5.1 mm relief on the LOA starts before s_A.
    let long = "[pinion.tip_relief]\namplitude_um = 5.0\nlength_mm = 5.1\nlength_measure = \"line_of_action\"";
    let a = accepted(&table1_with(long, "", "", ""));
    assert!(a
        .input_warnings()
        .iter()
        .any(|w| w.code == "relief_beyond_active_profile"));
    let short = long.replace("5.1", "5.0");
    let a = accepted(&table1_with(&short, "", "", ""));
    assert!(a.input_warnings().is_empty());
    // Longer than the flank above the base circle (s_E = 9.3697 mm) is an error.
    let p = errors(&table1_with(&long.replace("5.1", "9.5"), "", "", ""));
    find(&p, "pinion.tip_relief.length_mm");
}

/// `ModelSettings::default()` is what an input file without a `[model]` table gets (the
/// documented defaults of every `model.*` key).
#[test]
fn model_settings_default_is_the_documented_default() {
    let a = gearmesh::Analysis::try_from(&gearmesh::InputSpec::paper_table1()).unwrap();
    assert_eq!(*a.settings(), gearmesh::ModelSettings::default());
    assert!(a.settings().coupling);
}

/// A known table given as a plain value says "expected a table", not "did you mean" itself.
#[test]
fn a_table_given_as_a_value_is_named_as_such() {
    let e = gearmesh::Analysis::from_toml("pinion = [1, 2]\n").unwrap_err();
    let p = e
        .problems
        .iter()
        .find(|p| p.key == "pinion")
        .expect("pinion reported");
    assert!(
        p.message
            .starts_with("expected a table ([pinion] with keys such as teeth"),
        "{}",
        p.message
    );
    assert!(p.message.ends_with("got an array"), "{}", p.message);
    assert!(!p.message.contains("did you mean"), "{}", p.message);
    let e = gearmesh::Analysis::from_toml("[pinion]\ntip_relief = 3.0\n").unwrap_err();
    let p = e
        .problems
        .iter()
        .find(|p| p.key == "pinion.tip_relief")
        .expect("reported");
    assert!(
        p.message
            .contains("[pinion.tip_relief] with keys such as amplitude_um"),
        "{}",
        p.message
    );
}
