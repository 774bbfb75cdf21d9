//! REXS import against independent truths: the values the files state (tip and root diameters,
//! centre distance, torques), ISO 21771 hand calculations written here (zero-backlash centre
//! distance, transverse contact ratio, overlap ratio), and the engine validating every generated
//! input. Data files and their sources: tests/data/SOURCES.md.

use std::path::PathBuf;

use gearmesh::Analysis;
use gearmesh_rexs::stage::NoteKind;
use gearmesh_rexs::toml_out::{planetary_toml, stage_toml};
use gearmesh_rexs::{parse_str, read_file, Format, RexsError, Unit};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn unit(name: &str) -> Unit {
    read_file(&data(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Every stage's input, validated by the engine.
fn analyses(u: &Unit) -> Vec<Analysis> {
    (1..=u.stages.len())
        .map(|k| {
            let text = stage_toml(u, k, "test");
            Analysis::from_toml(&text).unwrap_or_else(|e| panic!("stage {k}: {e}\n{text}"))
        })
        .collect()
}

fn inv(a: f64) -> f64 {
    a.tan() - a
}

/// inv⁻¹ by bisection (independent of the importer's Newton iteration).
fn inv_inverse(v: f64) -> f64 {
    let (mut lo, mut hi) = (1e-6, 1.5);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if inv(mid) < v {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// ISO 21771 hand calculation of one external stage (lengths in mm, angles in degrees).
struct Hand {
    alpha_t: f64,
    rb: [f64; 2],
    pbt: f64,
    a0: f64,
}

fn hand(z: [u32; 2], mn: f64, alpha_n: f64, beta: f64, x: [f64; 2]) -> Hand {
    let (an, b) = (alpha_n.to_radians(), beta.to_radians());
    let alpha_t = (an.tan() / b.cos()).atan();
    let mt = mn / b.cos();
    let rb = [0, 1].map(|i| f64::from(z[i]) * mt / 2.0 * alpha_t.cos());
    let zs = f64::from(z[0] + z[1]);
    let aw = inv_inverse(inv(alpha_t) + 2.0 * an.tan() * (x[0] + x[1]) / zs);
    Hand {
        alpha_t,
        rb,
        pbt: std::f64::consts::PI * mt * alpha_t.cos(),
        a0: (rb[0] + rb[1]) / aw.cos(),
    }
}

impl Hand {
    /// ε_α = (sqrt(r_a1² − r_b1²) + sqrt(r_a2² − r_b2²) − a sin α_wt) / p_bt (ISO 21771 Eq. 80).
    fn contact_ratio(&self, ra: [f64; 2], a: f64) -> f64 {
        let awt = ((self.rb[0] + self.rb[1]) / a).acos();
        ((ra[0].powi(2) - self.rb[0].powi(2)).sqrt() + (ra[1].powi(2) - self.rb[1].powi(2)).sqrt()
            - a * awt.sin())
            / self.pbt
    }
}

#[test]
fn spur_stage_matches_the_file_and_iso_21771() {
    let u = unit("spur_stage_1.5.rexs");
    assert_eq!(u.version, "1.5");
    assert_eq!(u.stages.len(), 1);
    let s = &u.stages[0];
    // Every value was read: no default, no placeholder.
    assert!(s.notes.is_empty(), "{:?}", s.notes);
    let a = &analyses(&u)[0];
    let p = a.pair();
    // Tip and root diameters as the file states them (46.8/37.8 and 84.2/75.2 mm): the
    // coefficients derived from them rebuild the diameters to rounding.
    for (r, v) in [
        (p.pinion.tip_radius, 46.8),
        (p.pinion.root_radius, 37.8),
        (p.gear.tip_radius, 84.2),
        (p.gear.root_radius, 75.2),
        (p.pinion.bore_radius, 16.0),
        (p.gear.bore_radius, 30.0),
    ] {
        assert!((r * 2e3 - v).abs() < 1e-9, "{} vs {v}", r * 2e3);
    }
    assert!((p.center_distance * 1e3 - 61.5).abs() < 1e-12);
    assert!((p.pinion.youngs_modulus - 210e9).abs() < 1.0);
    let h = hand([21, 40], 2.0, 20.0, 0.0, [0.2, 0.05]);
    // a0 by hand 61.485789 mm; the importer states it in the file's comment.
    assert!((s.zero_backlash_center_distance_mm - h.a0).abs() < 1e-9);
    let eps = h.contact_ratio([23.4, 42.1], 61.5);
    assert!(
        (p.contact_ratio - eps).abs() < 1e-9,
        "{} vs {eps}",
        p.contact_ratio
    );
    assert!((a.torque() - 120.0).abs() < 1e-12);
    assert_eq!(s.speed_rpm, Some(1500.0));
}

#[test]
fn helical_stage_with_modifications_and_a_load_spectrum() {
    let u = unit("helical_modified_1.5.rexsj");
    let s = &u.stages[0];
    let a = &analyses(&u)[0];
    let p = a.pair();
    // Tip diameters 79.0 / 130.0 mm and root 65.7 / 116.7 mm as stated.
    for (r, v) in [
        (p.pinion.tip_radius, 79.0),
        (p.gear.tip_radius, 130.0),
        (p.pinion.root_radius, 65.7),
        (p.gear.root_radius, 116.7),
    ] {
        assert!((r * 2e3 - v).abs() < 1e-9, "{} vs {v}", r * 2e3);
    }
    let h = hand([23, 40], 3.0, 20.0, 15.0, [0.3, 0.0]);
    assert!((p.pressure_angle - h.alpha_t).abs() < 1e-12);
    let eps = h.contact_ratio([39.5, 65.0], 98.75);
    assert!(
        (p.contact_ratio - eps).abs() < 1e-9,
        "{} vs {eps}",
        p.contact_ratio
    );
    // Overlap ratio ε_β = b sin β / (π m_n) with the face width in mesh, min(30, 28) mm.
    let eb = 28.0 * 15f64.to_radians().sin() / (std::f64::consts::PI * 3.0);
    assert!((p.helix.overlap_ratio - eb).abs() < 1e-12);
    // Modifications: pinion tip relief 12 µm over (79.0 − 77.4)/2 = 0.8 mm radial, crowning
    // 8 µm (given in µm); wheel tip relief 10 µm over a 1.2 mm roll length, end relief 10 µm
    // over 3 mm.
    let r = s.pinion.tip_relief.as_ref().expect("pinion relief");
    assert!((r.amplitude_um - 12.0).abs() < 1e-12 && (r.length_mm - 0.8).abs() < 1e-12);
    assert_eq!(r.measure, "radial");
    assert!((s.pinion.crowning_um.unwrap() - 8.0).abs() < 1e-12);
    let g = s.gear.tip_relief.as_ref().expect("wheel relief");
    assert_eq!(
        (g.amplitude_um, g.length_mm, g.measure),
        (10.0, 1.2, "line_of_action")
    );
    let e = s.gear.end_relief.as_ref().expect("end relief");
    assert!((e.amplitude_um - 10.0).abs() < 1e-12 && (e.length_mm - 3.0).abs() < 1e-12);
    // The load spectrum: three cases, the study over the pinion torque.
    let torques: Vec<f64> = s.load_cases.iter().map(|c| c.torque_nm).collect();
    assert_eq!(torques, [250.0, 180.0, 400.0]);
    let text = stage_toml(&u, 1, "test");
    assert!(text.contains("values = [250.0, 180.0, 400.0]"), "{text}");
    // Backlash: without allowances the importer's base-circle formula equals the engine's j_n;
    // the allowances A_sne = −0.05/−0.07 mm add −ΣA_sn cos α_t / cos β along the line of action.
    let j0 = gearmesh_rexs::stage::backlash_mm(&s.pinion, &s.gear, 98.75, 0.0, 0.0);
    let jn = gearmesh::validation::normal_backlash(p) * 1e3;
    assert!((j0 - jn).abs() < 1e-12, "{j0} vs {jn}");
    let thick = 0.12 * h.alpha_t.cos() / 15f64.to_radians().cos();
    assert!((s.backlash_um.unwrap() / 1e3 - (jn + thick)).abs() < 1e-12);
}

#[test]
fn two_stage_unit_carries_torque_and_speed_through_the_ratio() {
    let u = unit("two_stage_1.1.rexs");
    assert_eq!(u.stages.len(), 2);
    let a = analyses(&u);
    // The motor's −85 N·m (sign: direction) drives stage 1's pinion; stage 2's pinion sits on
    // the intermediate shaft: T = 85 · 43/19, n = 1450 · 19/43.
    assert!((a[0].torque() - 85.0).abs() < 1e-9);
    assert!((a[1].torque() - 85.0 * 43.0 / 19.0).abs() < 1e-9);
    assert!((u.stages[1].speed_rpm.unwrap() - 1450.0 * 19.0 / 43.0).abs() < 1e-9);
    for (k, (z, mn, beta, x, cd)) in [
        ([19, 43], 2.5, 12.0, [0.35, 0.1], 80.5),
        ([17, 44], 4.0, 0.0, [0.4, 0.2], 125.0),
    ]
    .into_iter()
    .enumerate()
    {
        let h = hand(z, mn, 20.0, beta, x);
        let mt = mn / beta.to_radians().cos();
        // Tip radii with the default h_a* = 1: r_a = z m_t/2 + (1 + x) m_n.
        let ra = [0, 1].map(|i| f64::from(z[i]) * mt / 2.0 + (1.0 + x[i]) * mn);
        let p = a[k].pair();
        assert!((p.pinion.tip_radius * 1e3 - ra[0]).abs() < 1e-9);
        assert!((p.center_distance * 1e3 - cd).abs() < 1e-12);
        let eps = h.contact_ratio(ra, cd);
        assert!(
            (p.contact_ratio - eps).abs() < 1e-9,
            "stage {k}: {} vs {eps}",
            p.contact_ratio
        );
        // Material from the shafts (an integral pinion carries its shaft's material).
        assert!((p.pinion.youngs_modulus - 210e9).abs() < 1.0);
    }
    // The bearing and the casing are listed and skipped.
    let skipped: Vec<&str> = u.notes.iter().map(|n| n.message.as_str()).collect();
    assert!(skipped
        .iter()
        .any(|m| m.contains("rolling_bearing_with_catalog_geometry")));
    assert!(skipped.iter().any(|m| m.contains("gear_casing")));
}

#[test]
fn missing_attributes_get_defaults_and_placeholders_are_refused_with_their_ids() {
    let u = unit("missing_attributes_1.5.rexs");
    let s = &u.stages[0];
    let has = |kind: NoteKind, id: u64, attr: &str| {
        s.notes.iter().any(|n| {
            n.kind == kind && n.component == Some(id) && n.attribute.as_deref() == Some(attr)
        })
    };
    assert!(has(NoteKind::Default, 111, "normal_pressure_angle"));
    assert!(has(NoteKind::Default, 11, "elastic_modulus"));
    assert!(has(NoteKind::Placeholder, 11, "tip_diameter"));
    assert!(has(NoteKind::Placeholder, 12, "tip_diameter"));
    assert!(has(NoteKind::Placeholder, 12, "root_diameter"));
    // The placeholders are not used: the tips follow h_a* = 1 (r_a = z m/2 + m).
    let a = &analyses(&u)[0];
    assert!((a.pair().pinion.tip_radius * 1e3 - 32.5).abs() < 1e-9);
    assert!((a.pair().gear.tip_radius * 1e3 - 47.5).abs() < 1e-9);
    assert_eq!(s.pressure_angle_deg, 20.0);
    let text = stage_toml(&u, 1, "test");
    assert!(text.contains("placeholder: cylindrical_gear 11"), "{text}");
}

#[test]
fn a_zero_face_width_skips_its_stage_naming_the_component() {
    let text = std::fs::read_to_string(data("spur_stage_1.5.rexs")).unwrap();
    let bad = text.replacen(
        r#"<attribute id="face_width" unit="mm">20</attribute>"#,
        r#"<attribute id="face_width" unit="mm">0</attribute>"#,
        1,
    );
    let err = parse_str(&bad, Format::Xml).unwrap_err().to_string();
    assert!(
        err.contains("cylindrical_gear 11") && err.contains("face_width"),
        "{err}"
    );
}

#[test]
fn worm_stage_is_listed_and_skipped_the_cylindrical_stage_imported() {
    let u = unit("worm_and_helical_1.4.rexs");
    assert_eq!(u.stages.len(), 1);
    assert_eq!(u.stages[0].id, 10);
    assert!(u
        .notes
        .iter()
        .any(|n| n.kind == NoteKind::Skipped && n.component == Some(5)));
    let listed: String = u.notes.iter().map(|n| n.message.clone()).collect();
    assert!(
        listed.contains("worm_gear (id 6)") && listed.contains("worm_wheel (id 7)"),
        "{listed}"
    );
    // No centre distance: the zero-backlash distance, ISO 21771 by hand.
    let h = hand([25, 61], 2.0, 20.0, 8.0, [0.25, -0.1]);
    let a = &analyses(&u)[0];
    assert!((a.pair().center_distance * 1e3 - h.a0).abs() < 1e-9);
    // No torque: T = 100 N/mm · b · d_1/2.
    let d1 = 25.0 * 2.0 / 8f64.to_radians().cos();
    assert!((a.torque() - (100.0 * 24.0 * d1 / 2.0).round() / 1e3).abs() < 1e-12);
}

#[test]
fn worm_only_file_is_an_error_that_lists_what_was_skipped() {
    let e = read_file(&data("FVA_worm_stage_1-4.rexs"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("no cylindrical stage") && e.contains("worm_stage 3"),
        "{e}"
    );
}

/// The set file of planetary stage `k`, validated by the engine's set parser.
fn set_file(u: &Unit, k: usize) -> (String, gearmesh::planetary::PlanetarySet) {
    let text = planetary_toml(u, k, "test");
    let set = gearmesh::planetary::PlanetarySet::parse(&text)
        .unwrap_or_else(|e| panic!("set {k}: {e}\n{text}"));
    (text, set)
}

/// The FVA planetary stage (REXS 1.1), values read by hand from the file:
/// `Sonnenrad [53]` number_of_teeth 17, `Planetenrad [54]` 247/248/249 number_of_teeth 22,
/// `Hohlrad [58]` (ring_gear) number_of_teeth 61, normal_module 4.0 mm on all, face_width 50.0
/// and common_face_width 50.0 mm, helix_angle_reference_diameter 0.0, flanks
/// normal_pressure_angle 20.0°; the planets' support_vector (v, w) = (0, 78), (67.55, −39),
/// (−67.55, −39) about the sun's axis u = (1, 0, 0): 0°, 240°, 120° from planet 247; the ring
/// shaft 62 is coupled to the gear_casing (switchable_coupling 65, 66): the ring is fixed;
/// `Belastung [38]` torque_around_u_axis 1591.5494309189535 N m on the sun shaft 34, whose
/// rotational_speed is 1500 1/min. The sun–planet and planet–ring cylindrical stages (211–213,
/// 220–222) are the set's meshes, not pairs of their own.
#[test]
fn public_planetary_stage_imports_as_one_set() {
    let u = unit("FVA_Planetary_stage_-_Minus_gearing_1.1.rexs");
    assert!(u.stages.is_empty());
    assert_eq!(u.planetary.len(), 1);
    let s = &u.planetary[0];
    assert_eq!((s.id, s.sun.id, s.ring.id), (9, 53, 58));
    assert_eq!(s.planet_ids, [247, 248, 249]);
    assert_eq!((s.sun.teeth, s.planet.teeth, s.ring.teeth), (17, 22, 61));
    assert_eq!(s.normal_module_mm, 4.0);
    assert_eq!(s.pressure_angle_deg, 20.0);
    assert_eq!(s.helix_angle_deg, 0.0);
    assert_eq!(s.face_width_mm, 50.0);
    assert_eq!(
        s.planet_angles_deg.as_deref(),
        Some(&[0.0, 120.0, 240.0][..])
    );
    assert_eq!((s.fixed, s.fixed_given), ("ring", true));
    assert!(s.torque_given);
    assert!((s.torque_nm - 1591.5494309189535).abs() < 1e-9);
    assert_eq!(s.speed_rpm, Some(1500.0));
    // No ring tip diameter in the file: the named default, noted.
    assert_eq!(s.ring.addendum_coeff, 0.8);
    assert!(s.notes.iter().any(|n| n.kind == NoteKind::Default
        && n.message.contains("ring_gear 58")
        && n.message.contains("h_a* = 0.8")));
    for id in [211, 212, 213, 220, 221, 222] {
        assert!(
            !u.notes
                .iter()
                .any(|n| n.message.contains(&format!("cylindrical_stage {id}"))),
            "{:?}",
            u.notes
        );
    }
    let (text, set) = set_file(&u, 1);
    assert_eq!(set.planets(), 3);
    assert!((set.torque_nm() - 1591.549430919).abs() < 1e-9, "{text}");
    assert!(text.contains("fixed = \"ring\"") && text.contains("input_speed_rpm = 1500.0"));
}

/// The hand-written set `planetary_24_36_96_1.5.rexs`: sun 24 (d = 48 mm, d_a = 52, d_f = 43,
/// inner_diameter 20), three planets of 36 (d_a = 76, d_f = 67, inner_diameter 28) placed at
/// 0°, 117°, 240° about the sun's axis (a = m (z_s + z_p)/2 = 60 mm; (z_s + z_r) 117/360 = 39
/// and 120·240/360 = 80 are integers, so they assemble), a ring of 96 (d = 192 mm) with
/// d_a = 188.8 mm: h_a* = (192 − 188.8)/(2·2) = 0.8; d_f = 196.2 mm: c* = (196.2 − 192)/4 −
/// 0.8 = 0.25; outer_diameter 216 mm: R_o = 108 mm. The carrier shaft is coupled to the casing:
/// fixed = "carrier". 400 N·m on the ring shaft: T_s = 400 · 24/96 = 100 N·m; the sun shaft
/// turns at 1500 rpm.
#[test]
fn hand_written_planetary_stage_matches_the_hand_calculation() {
    let u = unit("planetary_24_36_96_1.5.rexs");
    let s = &u.planetary[0];
    assert_eq!((s.sun.teeth, s.planet.teeth, s.ring.teeth), (24, 36, 96));
    assert_eq!(s.planet_ids.len(), 3);
    assert_eq!(
        s.planet_angles_deg.as_deref(),
        Some(&[0.0, 117.0, 240.0][..])
    );
    assert_eq!((s.fixed, s.fixed_given), ("carrier", true));
    assert!((s.torque_nm - 100.0).abs() < 1e-12);
    assert_eq!(s.speed_rpm, Some(1500.0));
    assert_eq!(s.face_width_mm, 20.0);
    assert!((s.ring.addendum_coeff - 0.8).abs() < 1e-12);
    assert!((s.ring.tip_clearance_coeff - 0.25).abs() < 1e-12);
    assert_eq!(s.ring_rim_outer_radius_mm, 108.0);
    assert_eq!(
        (s.sun.bore_radius_mm, s.planet.bore_radius_mm),
        (10.0, 14.0)
    );
    assert!((s.sun.addendum_coeff - 1.0).abs() < 1e-12);
    let (_, set) = set_file(&u, 1);
    assert_eq!(set.planets(), 3);
    assert_eq!(set.torque_nm(), 100.0);
    // The angles the engine read back (rad).
    let back: Vec<f64> = set.header().angles.iter().map(|a| a.to_degrees()).collect();
    for (a, b) in back.iter().zip([0.0, 117.0, 240.0]) {
        assert!((a - b).abs() < 1e-9, "{back:?}");
    }
    assert!(set.header().angles_given);
    assert_eq!(set.header().fixed.name(), "carrier");
    assert_eq!(set.header().input_speed_rpm, Some(1500.0));
}

#[test]
fn truncated_and_malformed_files_are_clear_errors() {
    let xml = std::fs::read_to_string(data("spur_stage_1.5.rexs")).unwrap();
    let e = parse_str(&xml[..xml.len() / 2], Format::Xml).unwrap_err();
    assert!(matches!(e, RexsError::Format(_)), "{e}");
    assert!(e.to_string().contains("truncated"), "{e}");
    let json = std::fs::read_to_string(data("helical_modified_1.5.rexsj")).unwrap();
    let e = parse_str(&json[..json.len() - 200], Format::Json).unwrap_err();
    assert!(e.to_string().contains("not valid JSON"), "{e}");
    // A value that is not a number: the component and attribute are named.
    let bad = xml.replacen(
        r#"<attribute id="normal_module" unit="mm">2</attribute>"#,
        r#"<attribute id="normal_module" unit="mm">2,0</attribute>"#,
        1,
    );
    let e = parse_str(&bad, Format::Xml).unwrap_err().to_string();
    assert!(
        e.contains("cylindrical_gear 11") && e.contains("`normal_module`") && e.contains("\"2,0\""),
        "{e}"
    );
    // A unit that is not a length.
    let bad = xml.replacen(r#"unit="mm">46.8<"#, r#"unit="inch">46.8<"#, 1);
    let e = parse_str(&bad, Format::Xml).unwrap_err().to_string();
    assert!(e.contains("`tip_diameter`") && e.contains("inch"), "{e}");
    // A relation to a component the file does not have.
    let bad = xml.replacen(r#"id="12" role="gear_2""#, r#"id="99" role="gear_2""#, 1);
    let e = parse_str(&bad, Format::Xml).unwrap_err().to_string();
    assert!(e.contains("component 99"), "{e}");
    let e = parse_str(
        &xml.replacen(r#"version="1.5""#, r#"version="2.0""#, 1),
        Format::Xml,
    )
    .unwrap_err();
    assert!(matches!(e, RexsError::Version(_)), "{e}");
}

#[test]
fn units_as_the_file_states_them_are_converted() {
    let xml = std::fs::read_to_string(data("spur_stage_1.5.rexs")).unwrap();
    // The pinion tip diameter in metres and µm, the modulus in GPa: the same input.
    let metres = xml.replacen(r#"unit="mm">46.8<"#, r#"unit="m">0.0468<"#, 1);
    let microns = xml.replacen(r#"unit="mm">46.8<"#, r#"unit="mum">46800<"#, 1);
    let gpa = xml.replacen(r#"unit="N / mm^2">210000<"#, r#"unit="GPa">210<"#, 1);
    let reference = parse_str(&xml, Format::Xml).unwrap();
    for other in [metres, microns, gpa] {
        let u = parse_str(&other, Format::Xml).unwrap();
        let (a, b) = (&reference.stages[0].pinion, &u.stages[0].pinion);
        assert!((a.addendum_coeff - b.addendum_coeff).abs() < 1e-12);
        assert!((a.youngs_modulus_mpa - b.youngs_modulus_mpa).abs() < 1e-9);
    }
}

/// The SEW 3-stage unit (FVA Workbench, REXS 1.0): stage 2 is the issue's pair, z = 13/76,
/// m_n = 1.25 mm, β = 10°, x = 0.521/−0.094, a = 57 mm, whose a0 = 57.000055 mm lies 55 nm above
/// the rounded a: accepted by the rounding rule, the teeth just touching.
#[test]
fn public_sew_three_stage_unit() {
    let u = unit("SEW_3-stage_cylindrical_gearbox_1.0.rexs");
    assert_eq!(u.version, "1.0");
    assert_eq!(u.stages.len(), 3);
    let a = analyses(&u);
    let cases = [
        ([23, 67], 1.0, 30.0, [0.581, 0.5131], 53.0, 11.0),
        ([13, 76], 1.25, 10.0, [0.521, -0.094], 57.0, 15.0),
        ([14, 87], 1.5, 10.0, [0.536, -0.4815], 77.0, 36.0),
    ];
    let mut torque = 4.724562306435156;
    for (k, (z, mn, beta, x, cd, b)) in cases.into_iter().enumerate() {
        let s = &u.stages[k];
        let h = hand(z, mn, 20.0, beta, x);
        assert!((s.zero_backlash_center_distance_mm - h.a0).abs() < 1e-9);
        assert_eq!(s.center_distance_mm, Some(cd));
        let p = a[k].pair();
        // The rounding rule: a below a0 by less than δ is built at a0.
        let a_used = if cd < h.a0 { h.a0 } else { cd };
        assert!((p.center_distance * 1e3 - a_used).abs() < 1e-9, "stage {k}");
        let mt = mn / beta.to_radians().cos();
        let ra = [0, 1].map(|i| f64::from(z[i]) * mt / 2.0 + (1.0 + x[i]) * mn);
        let eps = h.contact_ratio(ra, a_used);
        assert!(
            (p.contact_ratio - eps).abs() < 1e-9,
            "stage {k}: {} vs {eps}",
            p.contact_ratio
        );
        assert!((p.face_width * 1e3 - b).abs() < 1e-12);
        assert!((a[k].torque() - torque).abs() < 1e-9 * torque);
        torque *= f64::from(z[1]) / f64::from(z[0]);
    }
    assert!((u.stages[1].zero_backlash_center_distance_mm - 57.000055).abs() < 5e-7);
    let codes: Vec<&str> = a[1].input_warnings().iter().map(|w| w.code).collect();
    assert!(codes.contains(&"backlash_rounding"), "{codes:?}");
}

/// The FVA two-stage industrial gearbox (Bearinx, REXS 1.4), in XML and JSON: the same stages,
/// its load spectrum's four torques carried to each stage.
#[test]
fn public_fva_two_stage_unit_in_xml_and_json() {
    let x = unit("FVA-Industriegetriebe_2stufig_1-4.rexs");
    let j = unit("FVA-Industriegetriebe_2stufig_1-4.rexsj");
    assert_eq!(x.stages, j.stages);
    assert_eq!(x.stages.len(), 2);
    let a = analyses(&x);
    let s1 = &x.stages[0];
    assert_eq!((s1.pinion.teeth, s1.gear.teeth), (27, 51));
    assert_eq!(s1.center_distance_mm, Some(190.0));
    let t1: Vec<f64> = s1.load_cases.iter().map(|c| c.torque_nm).collect();
    let t2: Vec<f64> = x.stages[1].load_cases.iter().map(|c| c.torque_nm).collect();
    assert_eq!(t1.len(), 4);
    for (a1, a2) in t1.iter().zip(&t2) {
        assert!((a2 - a1 * 51.0 / 27.0).abs() < 1e-9 * a2, "{a1} → {a2}");
    }
    let h = hand([27, 51], 4.5, 20.0, 21.0, [0.231415, 0.231415]);
    let ra = [27.0, 51.0].map(|z| z * 4.5 / 21f64.to_radians().cos() / 2.0 + 1.231415 * 4.5);
    assert!((a[0].pair().contact_ratio - h.contact_ratio(ra, 190.0)).abs() < 1e-9);
}

/// Every generated input of every file runs (a short sweep of stage 1 of each).
#[test]
fn generated_inputs_run() {
    for name in ["spur_stage_1.5.rexs", "two_stage_1.1.rexs"] {
        let u = unit(name);
        let text = stage_toml(&u, 1, "test")
            .replace("[load]", "[sweep]\npositions_per_cycle = 24\n\n[load]");
        let a = Analysis::from_toml(&text).unwrap();
        let r = a.run().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(r.summary.k_mesh_mean_n_per_m > 0.0);
    }
}

/// `gearmesh import --unit`: the unit input references every stage file in order with the input
/// torque and speed of the first stage, reads back as a unit the engine accepts with those files,
/// and is refused when the stages are not one chain.
#[test]
fn the_unit_input_is_one_chain_of_the_stage_files() {
    use gearmesh_rexs::toml_out::{stage_file_name, unit_toml};
    let u = unit("two_stage_1.1.rexs");
    let text = unit_toml(&u, "two_stage_1.1.rexs").unwrap();
    assert!(text.contains("input_torque_nm = 85.0"), "{text}");
    assert!(text.contains("input_speed_rpm = 1450.0"), "{text}");
    let files: Vec<(String, String)> = (1..=u.stages.len())
        .map(|k| (stage_file_name(k, &u.stages[k - 1]), stage_toml(&u, k, "x")))
        .collect();
    let mut read = |n: &str| {
        files
            .iter()
            .find(|f| f.0 == n)
            .map(|f| f.1.clone())
            .ok_or_else(|| format!("no {n}"))
    };
    let parsed = gearmesh::unit::Unit::parse(&text, &mut read).unwrap_or_else(|e| panic!("{e}"));
    let s = parsed.stages();
    assert_eq!(s.len(), 2);
    // 85 N·m × 43/19 on stage 2, as the import carried it into the stage file (no note).
    assert!((s[1].torque_nm() - 85.0 * 43.0 / 19.0).abs() < 1e-9);
    assert!(parsed.notes().is_empty(), "{:?}", parsed.notes());
    // Stages out of chain order: refused, naming the stage.
    let mut swapped = u.clone();
    swapped.stages.swap(0, 1);
    let e = unit_toml(&swapped, "x").unwrap_err();
    assert!(
        e.contains("stage 2 (cylindrical_stage 10) is not driven by stage 1's gear"),
        "{e}"
    );
}
