//! Tooth faults (docs/model.md §19): a root crack on one tooth of the Table 1 pair.
//!
//! Tolerances: the healthy fast path must be untouched, so "no change" is asserted bit for bit
//! (`to_bits`); the cracked-section integrals are checked against an independent composite
//! Simpson rule in the Cartesian form of Eqs. (1)–(3) to 1e-7 relative (Simpson with 20 000
//! panels on a smooth integrand, error ~h⁴ ≈ 1e-12 of the integrand scale; the limit α_g is found
//! by the test's own bisection to 1e-15 rad; 1e-7 leaves room for the kink at the straight root
//! segment handled in closed form by the engine and by quadrature here).

use gearmesh::faults::{Faults, GearFaults, RootCrack};
use gearmesh::geometry::{RootForm, Side};
use gearmesh::mesh_cycle::Span;
use gearmesh::numerics::quadrature::AdaptiveGaussKronrod;
use gearmesh::stiffness::crack::{
    centre_line_crack_depth, crack_tip_offset, cracked_beam_compliance, max_crack_depth,
    min_section_half_thickness,
};
use gearmesh::{Analysis, InputSpec, SweepPoint};

fn table1_revolution(ppc: i64) -> InputSpec {
    let mut s = InputSpec::paper_table1();
    s.sweep.positions_per_cycle = ppc;
    s.sweep.span = Span::PinionRevolution;
    s
}

fn with_crack(mut s: InputSpec, tooth: i64, depth_mm: f64, angle_deg: f64) -> InputSpec {
    s.pinion.crack = Some(gearmesh::spec::OneOrMany::One(gearmesh::spec::CrackSpec {
        tooth,
        depth_mm,
        angle_deg,
        width_mm: None,
    }));
    s
}

fn points(s: &InputSpec) -> Vec<SweepPoint> {
    Analysis::try_from(s).unwrap().run().unwrap().points
}

/// Every position of the run of the input file `text` (a refused input panics with its problems).
fn toml_points(text: &str) -> Vec<SweepPoint> {
    let a = Analysis::from_toml(text).unwrap_or_else(|e| panic!("{e}"));
    a.run().unwrap().points
}

/// K_mesh at every position of the run of `text`.
fn k_mesh_of(text: &str) -> Vec<f64> {
    toml_points(text).iter().map(|p| p.result.k_mesh).collect()
}

fn same_bits(a: &SweepPoint, b: &SweepPoint) -> bool {
    let (ra, rb) = (&a.result, &b.result);
    ra.k_mesh.to_bits() == rb.k_mesh.to_bits()
        && ra.lste.to_bits() == rb.lste.to_bits()
        && ra.nste.to_bits() == rb.nste.to_bits()
        && ra.pairs.len() == rb.pairs.len()
        && ra
            .pairs
            .iter()
            .zip(&rb.pairs)
            .all(|(x, y)| x.force.to_bits() == y.force.to_bits())
}

/// Largest relative drop of K_mesh against the healthy twin over the span.
fn max_drop(healthy: &[SweepPoint], faulty: &[SweepPoint]) -> f64 {
    healthy
        .iter()
        .zip(faulty)
        .map(|(h, f)| 1.0 - f.result.k_mesh / h.result.k_mesh)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The healthy twin of the CLI's fault comparison (`Analysis::without_faults`) is the analysis
/// of the same input without its fault tables: removing the faults keeps the analysis valid.
#[test]
fn the_healthy_twin_is_the_input_without_its_faults() {
    let mut s = with_crack(table1_revolution(12), 3, 0.4, 45.0);
    s.gear.spall = Some(gearmesh::spec::OneOrMany::One(gearmesh::spec::SpallSpec {
        tooth: 5,
        start_roll_mm: 7.0,
        length_mm: 0.4,
        width_mm: 5.0,
        depth_um: None,
    }));
    let faulty = Analysis::try_from(&s).unwrap();
    assert!(!faulty.faults().is_empty());
    s.pinion.crack = None;
    s.gear.spall = None;
    let healthy = Analysis::try_from(&s).unwrap();
    assert_eq!(faulty.without_faults(), healthy);
}

#[test]
fn a_crack_of_depth_zero_changes_nothing() {
    let healthy = points(&table1_revolution(24));
    let zero = points(&with_crack(table1_revolution(24), 3, 0.0, 45.0));
    assert_eq!(healthy.len(), zero.len());
    assert!(healthy.iter().zip(&zero).all(|(h, z)| same_bits(h, z)));
}

#[test]
fn a_vanishing_crack_tends_to_the_healthy_tooth() {
    // Continuity of the cracked-section model (not the depth-0 shortcut): q = 1 nm changes
    // K_mesh by O(q/h_c) ≈ 1e-6 at most.
    let healthy = points(&table1_revolution(24));
    let tiny = points(&with_crack(table1_revolution(24), 3, 1e-6, 45.0));
    let d = max_drop(&healthy, &tiny);
    assert!((0.0..5e-6).contains(&d), "drop {d}");
}

#[test]
fn positions_where_the_cracked_tooth_is_out_of_mesh_equal_the_healthy_run() {
    let healthy = points(&table1_revolution(24));
    let cracked = points(&with_crack(table1_revolution(24), 3, 0.5, 45.0));
    let mut untouched = 0;
    let mut touched = 0;
    for (h, c) in healthy.iter().zip(&cracked) {
        let involved = c.result.pairs.iter().any(|p| p.pinion_tooth == 3);
        if involved {
            touched += 1;
            assert!(c.result.k_mesh < h.result.k_mesh, "θ = {}", c.theta);
        } else {
            untouched += 1;
            assert!(same_bits(h, c), "θ = {}", c.theta);
        }
    }
    // Tooth 3 is in the zone for ε ≈ 1.7 of the 40 cycles.
    assert!(touched > 24 && untouched > 30 * 24, "{touched} {untouched}");
}

#[test]
fn the_stiffness_drop_grows_with_crack_depth() {
    let healthy = points(&table1_revolution(60));
    let mut last = 0.0;
    let mut drops = Vec::new();
    for depth in [0.2, 0.5, 1.0, 1.4, 1.6, 1.8] {
        let d = max_drop(
            &healthy,
            &points(&with_crack(table1_revolution(60), 3, depth, 45.0)),
        );
        assert!(d > last, "depth {depth}: {d} ≤ {last}");
        last = d;
        drops.push(d);
    }
    eprintln!("max K_mesh drops (0.2, 0.5, 1.0, 1.4, 1.6, 1.8 mm): {drops:?}");
    // The values of docs/validation.md §"Root crack" and the README (Table 1 pinion, 45°,
    // 60 positions per cycle; 1.6 and 1.8 mm have the tip past the centre line), to 1e-4
    // absolute (they are printed to 0.01 %): a regression guard of the documented numbers, not an
    // independent truth.
    for (d, want) in drops
        .iter()
        .zip([0.009760, 0.038536, 0.119754, 0.237825, 0.328377, 0.448654])
    {
        assert!((d - want).abs() < 1e-4, "{d} vs {want}");
    }
}

/// Composite Simpson on [a, b] with n (even) panels.
fn simpson(f: &dyn Fn(f64) -> [f64; 3], a: f64, b: f64, n: usize) -> [f64; 3] {
    let h = (b - a) / n as f64;
    let mut acc = [0.0; 3];
    for i in 0..=n {
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let v = f(a + i as f64 * h);
        for c in 0..3 {
            acc[c] += w * v[c];
        }
    }
    acc.map(|v| v * h / 3.0)
}

#[test]
fn the_cracked_section_integrals_match_a_hand_calculation_at_the_pitch_point() {
    // Tip on the loaded side of the centre line (h_q > 0): 0.8 mm at 45°.
    let hq = hand_calculation_at_the_pitch_point(0.8e-3, 45f64.to_radians());
    assert!(hq > 0.0, "{hq}");
}

#[test]
fn the_integrals_of_a_crack_past_the_centre_line_match_a_hand_calculation() {
    // Tip beyond the centre line (h_q < 0; Mohammed et al. 2013: section height h_x − h_q2,
    // h_q2 = q sin ν − h_c): 1.8 mm at 45° on the Table 1 pinion (h_c = 1.018 mm, q0 = h_c/sin ν = 1.439 mm).
    let hq = hand_calculation_at_the_pitch_point(1.8e-3, 45f64.to_radians());
    assert!(hq < 0.0, "{hq}");
}

/// The cracked beam compliances at the pitch point of the Table 1 pinion against an
/// independent quadrature (see the body); returns h_q.
fn hand_calculation_at_the_pitch_point(depth: f64, angle: f64) -> f64 {
    // Independent of the engine's α-parametrised integrands: integrate Eqs. (1)–(3) along the
    // centre-line coordinate y (distance from the gear centre) with the section properties of
    // Chen & Shao (2011) written out: I_x = (h_q + h_x)³W/12, A_x = (h_q + h_x)W where h_x > h_q,
    // else I_x = 2h_x³W/3, A_x = 2h_xW; moment arm of a unit LOA force R_b − y cos α1.
    // The involute point of parameter α is y = R_b[cos α − (α2 − α) sin α],
    // h = R_b[sin α + (α2 − α) cos α]; y(α) is inverted by bisection at every Simpson node.
    // For h_q < 0 every section satisfies h_x > h_q and the same expressions give the section
    // between the crack-tip line beyond the centre line and the opposite flank.
    let a = Analysis::try_from(&InputSpec::paper_table1()).unwrap();
    let g = &a.pair().pinion;
    let (rb, a2, nu, e, w) = (
        g.base_radius,
        g.alpha2,
        g.poisson_ratio,
        g.youngs_modulus,
        a.pair().face_width,
    );
    let gmod = e / (2.0 * (1.0 + nu));
    let s_pitch = rb * a.pair().working_pressure_angle.tan();
    let alpha1 = s_pitch / rb - a2;
    let hq = 0.5 * g.root_thickness - depth * angle.sin();
    assert!((hq - crack_tip_offset(g, depth, angle)).abs() < 1e-18);
    let RootForm::Straight { alpha3, .. } = g.root_form else {
        panic!("Table 1 has R_f < R_b");
    };
    let y_of = |al: f64| rb * (al.cos() - (a2 - al) * al.sin());
    let h_of = |al: f64| rb * (al.sin() + (a2 - al) * al.cos());
    let alpha_of_y = |y: f64| {
        let (mut lo, mut hi) = (-alpha1, a2); // y decreases with α
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if y_of(m) > y {
                lo = m;
            } else {
                hi = m;
            }
        }
        0.5 * (lo + hi)
    };
    let (c1, s1) = (alpha1.cos(), alpha1.sin());
    let integrand = |y: f64, hx: f64| {
        let (i, area) = if hx > hq {
            ((hq + hx).powi(3) * w / 12.0, (hq + hx) * w)
        } else {
            (2.0 * hx.powi(3) * w / 3.0, 2.0 * hx * w)
        };
        let arm = rb - y * c1;
        [
            arm * arm / (e * i),
            1.2 * c1 * c1 / (gmod * area),
            s1 * s1 / (e * area),
        ]
    };
    let involute = |y: f64| integrand(y, h_of(alpha_of_y(y)));
    // Where the flank's half thickness equals h_q (rising branch α < 0).
    let (mut lo, mut hi) = (-alpha1, 0.0);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if h_of(m) < hq {
            lo = m;
        } else {
            hi = m;
        }
    }
    let yg = y_of(0.5 * (lo + hi));
    let (y_base, y_load) = (y_of(a2), y_of(-alpha1));
    let upper = simpson(&involute, yg, y_load, 20_000);
    let lower = simpson(&involute, y_base, yg, 20_000);
    let y_root = g.root_radius * alpha3.cos();
    let hb = rb * a2.sin();
    let root = simpson(&|y| integrand(y, hb), y_root, y_base, 2_000);
    let hand: Vec<f64> = (0..3).map(|c| upper[c] + lower[c] + root[c]).collect();
    let engine = cracked_beam_compliance(g, alpha1, e, w, hq, &AdaptiveGaussKronrod::default());
    for (name, got, want) in [
        ("bending", engine.bending, hand[0]),
        ("shear", engine.shear, hand[1]),
        ("axial", engine.axial, hand[2]),
    ] {
        assert!(
            ((got - want) / want).abs() < 1e-7,
            "{name}: engine {got:e}, hand {want:e}"
        );
    }
    // And the crack matters here: bending is well above the healthy tooth's.
    let healthy = cracked_beam_compliance(
        g,
        alpha1,
        e,
        w,
        0.5 * g.root_thickness,
        &AdaptiveGaussKronrod::default(),
    );
    assert!(engine.bending > 1.05 * healthy.bending);
    assert!(max_crack_depth(g, angle) > depth);
    hq
}

#[test]
fn a_partial_crack_lies_between_the_healthy_and_the_full_width_crack() {
    // Slices in parallel (Chen & Shao 2011): half the face cracked gives a stiffness drop
    // between zero and that of the full-width crack. The parallel mean by hand: cracked 3,
    // intact 1 (any unit), half the width cracked → 1/(0.5/3 + 0.5/1) = 1.5 exactly.
    let healthy = points(&table1_revolution(24));
    let full = max_drop(
        &healthy,
        &points(&with_crack(table1_revolution(24), 3, 1.0, 45.0)),
    );
    let mut s = with_crack(table1_revolution(24), 3, 1.0, 45.0);
    if let Some(gearmesh::spec::OneOrMany::One(c)) = &mut s.pinion.crack {
        c.width_mm = Some(10.0);
    }
    let half = max_drop(&healthy, &points(&s));
    assert!(half > 0.1 * full && half < full, "{half} vs {full}");
    let b = |v: f64| gearmesh::stiffness::beam::BeamCompliance {
        bending: v,
        shear: v,
        axial: v,
    };
    let m = gearmesh::stiffness::crack::face_averaged(b(3.0), b(1.0), 0.5);
    assert!((m.bending - 1.5).abs() < 1e-15 && (m.axial - 1.5).abs() < 1e-15);
}

#[test]
fn impossible_cracks_are_refused_with_the_key() {
    let cases = [
        (
            with_crack(table1_revolution(24), 41, 0.5, 45.0),
            "pinion.crack.tooth",
        ),
        (
            with_crack(table1_revolution(24), 3, 2.5, 45.0),
            "pinion.crack.depth_mm",
        ),
        (
            with_crack(table1_revolution(24), 3, -0.1, 45.0),
            "pinion.crack.depth_mm",
        ),
        (
            with_crack(table1_revolution(24), 3, 0.5, 0.0),
            "pinion.crack.angle_deg",
        ),
        (
            with_crack(table1_revolution(24), 3, f64::NAN, 45.0),
            "pinion.crack.depth_mm",
        ),
    ];
    for (s, key) in cases {
        let e = Analysis::try_from(&s).unwrap_err();
        assert!(e.problems.iter().any(|p| p.key == key), "{key}: {e}");
    }
    let text = r#"
[pair]
module_mm = 1.0
face_width_mm = 20.0
[pinion]
teeth = 40
bore_radius_mm = 6.0
[[pinion.crack]]
tooth = 3
depth_mm = 0.5
[[pinion.crack]]
tooth = 3
depth_mm = 0.2
[gear]
teeth = 40
bore_radius_mm = 6.0
"#;
    let e = Analysis::from_toml(text).unwrap_err();
    assert!(
        e.problems.iter().any(|p| p.key == "pinion.crack[1].tooth"),
        "{e}"
    );
    let e = Analysis::from_toml(&text.replace("depth_mm = 0.2", "dept_mm = 0.2")).unwrap_err();
    assert!(
        e.problems.iter().any(|p| p.key == "pinion.crack.dept_mm"),
        "{e}"
    );
}

#[test]
fn several_cracks_and_the_reference_evaluation_agree_with_the_interpolants() {
    // Two cracked teeth (array of tables), and the slow reference path of §16 against the
    // interpolants: 1e-8 relative in K_mesh as for the healthy pair.
    let text = |evaluation: &str| {
        format!(
            r#"
[pair]
module_mm = 1.0
face_width_mm = 20.0
[pinion]
teeth = 40
bore_radius_mm = 6.0
[[pinion.crack]]
tooth = 3
depth_mm = 0.5
[gear]
teeth = 40
bore_radius_mm = 6.0
[[gear.crack]]
tooth = 2
depth_mm = 1.0
angle_deg = 30.0
width_mm = 15.0
[model]
coupling = true
evaluation = "{evaluation}"
[sweep]
positions_per_cycle = 20
cycles = 4
"#
        )
    };
    let fast = Analysis::from_toml(&text("interpolated")).unwrap();
    assert_eq!(fast.faults().on(Side::Pinion).cracks().len(), 1);
    assert_eq!(fast.faults().on(Side::Gear).cracks().len(), 1);
    let slow = Analysis::from_toml(&text("reference")).unwrap();
    let (pf, ps) = (fast.run().unwrap().points, slow.run().unwrap().points);
    for (f, s) in pf.iter().zip(&ps) {
        let r = (f.result.k_mesh / s.result.k_mesh - 1.0).abs();
        assert!(r < 1e-8, "θ = {}: {r}", f.theta);
    }
    // Both faults act: gear tooth 2 meets pinion tooth 2 (mesh index 1) in cycles 1–2.
    let healthy = Analysis::from_toml(
        &text("interpolated").replace("[[gear.crack]]\ntooth = 2", "[[gear.crack]]\ntooth = 9"),
    )
    .unwrap();
    let ph = healthy.run().unwrap().points;
    assert!(pf
        .iter()
        .zip(&ph)
        .any(|(f, h)| f.result.k_mesh < h.result.k_mesh * (1.0 - 1e-3)));
    let _ = (
        Faults::default(),
        GearFaults::default(),
        Side::Pinion,
        RootCrack {
            tooth: 1,
            depth: 0.0,
            angle: 0.0,
            width: 0.0,
        },
    );
}

/// The Table 1 pair over a pinion revolution with linear contact and no coupling: a single
/// contact's K_mesh is then the closed form 1/(c_p + c_g + C_h) (docs/model.md §6, §8).
fn linear_uncoupled(ppc: i64) -> InputSpec {
    let mut s = table1_revolution(ppc);
    s.model.contact = Some(gearmesh::stiffness::hertz::ContactModel::Linear);
    s.model.coupling = false;
    s
}

#[test]
fn a_spall_narrows_the_contact_where_the_tooth_touches_it() {
    // Chaari et al. (2008): over the spall the contact and both teeth work on W − w_s. In the
    // single-contact zone by hand: K = 1/((c_beam,p + c_beam,g) W/(W − w_s) + c_fillet,p
    // + c_fillet,g + C_h(W − w_s))
    // with C_h(W') = 2·2(1 − ν²)/(π E W') for equal materials; 1e-12 relative (round-off of a
    // four-term sum; the solver's single-contact closed form is exact).
    let base = linear_uncoupled(24);
    let a = Analysis::try_from(&base).unwrap();
    let p = a.pair();
    let (single_lo, single_hi) = (p.s_e - p.base_pitch, p.s_a + p.base_pitch);
    let mut s = base.clone();
    s.pinion.spall = Some(gearmesh::spec::OneOrMany::One(gearmesh::spec::SpallSpec {
        tooth: 3,
        start_roll_mm: single_lo * 1e3,
        length_mm: (single_hi - single_lo) * 1e3,
        width_mm: 8.0,
        depth_um: None,
    }));
    let healthy = points(&base);
    let spalled = points(&s);
    let (w, ws) = (20e-3, 8e-3);
    let (e, nu) = (206.8e9, 0.3);
    let ch = |width: f64| 4.0 * (1.0 - nu * nu) / (std::f64::consts::PI * e * width);
    let mut checked = 0;
    for (h, f) in healthy.iter().zip(&spalled) {
        let on = f
            .result
            .pairs
            .iter()
            .any(|c| c.pinion_tooth == 3 && c.s >= single_lo && c.s <= single_hi);
        if !on {
            assert!(same_bits(h, f), "θ = {}", f.theta);
            continue;
        }
        if h.result.pairs.len() == 1 {
            let c = &h.result.pairs[0];
            let want = 1.0
                / ((c.pinion.beam.total() + c.gear.beam.total()) * w / (w - ws)
                    + c.pinion.fillet
                    + c.gear.fillet
                    + ch(w - ws));
            let got = f.result.k_mesh;
            assert!(((got - want) / want).abs() < 1e-12, "{got} vs {want}");
            checked += 1;
        }
    }
    assert!(checked > 0);
}

#[test]
fn a_full_width_spall_with_a_depth_is_a_gap() {
    // Across the whole face the mating flank reaches the spall's floor: alone in the zone the
    // pair carries the load with the gap d, so NSTE = d and LSTE − NSTE (and K_mesh) are the
    // healthy ones (to 1e-12 relative / 1e-15 m).
    let base = linear_uncoupled(24);
    let a = Analysis::try_from(&base).unwrap();
    let p = a.pair();
    let (single_lo, single_hi) = (p.s_e - p.base_pitch, p.s_a + p.base_pitch);
    let mut s = base.clone();
    s.pinion.spall = Some(gearmesh::spec::OneOrMany::One(gearmesh::spec::SpallSpec {
        tooth: 3,
        start_roll_mm: p.s_a * 1e3,
        length_mm: (p.s_e - p.s_a) * 1e3,
        width_mm: 20.0,
        depth_um: Some(5.0),
    }));
    let (healthy, spalled) = (points(&base), points(&s));
    let mut checked = 0;
    for (h, f) in healthy.iter().zip(&spalled) {
        let c = &f.result.pairs;
        if c.len() == 1 && c[0].pinion_tooth == 3 && c[0].s > single_lo && c[0].s < single_hi {
            assert!((f.result.nste - 5e-6).abs() < 1e-15);
            assert!((f.result.k_mesh / h.result.k_mesh - 1.0).abs() < 1e-12);
            checked += 1;
        }
    }
    assert!(checked > 0);
}

#[test]
fn a_broken_tooth_loses_the_contact_its_remaining_height_does_not_reach() {
    // Pinion tooth 3 without its outer 25 %: beyond the remaining tip radius its pair carries
    // nothing and the other pair carries F alone, K = 1/(c + C_h) of that pair by hand.
    let base = linear_uncoupled(24);
    let mut s = base.clone();
    s.pinion.broken_tooth = Some(gearmesh::spec::OneOrMany::One(
        gearmesh::spec::BrokenToothSpec {
            tooth: 3,
            fraction: 0.25,
        },
    ));
    let a = Analysis::try_from(&s).unwrap();
    let g = &a.pair().pinion;
    let r_left = g.tip_radius - 0.25 * (g.tip_radius - g.root_radius);
    assert!((a.faults().on(Side::Pinion).broken()[0].tip_radius - r_left).abs() < 1e-15);
    let ch = 4.0 * (1.0 - 0.09) / (std::f64::consts::PI * 206.8e9 * 20e-3);
    let (healthy, broken) = (points(&base), points(&s));
    let mut lost = 0;
    for (h, f) in healthy.iter().zip(&broken) {
        let cut =
            f.result.pairs.iter().position(|c| {
                c.pinion_tooth == 3 && a.pair().radius_at(Side::Pinion, c.s) > r_left
            });
        match cut {
            None if !f.result.pairs.iter().any(|c| c.pinion_tooth == 3) => assert!(same_bits(h, f)),
            None => {}
            Some(k) => {
                lost += 1;
                assert_eq!(f.result.pairs[k].force, 0.0);
                assert!(!f.result.pairs[k].loaded);
                let other = &f.result.pairs[1 - k];
                let want = 1.0 / (other.pinion.total() + other.gear.total() + ch);
                assert!((f.result.k_mesh / want - 1.0).abs() < 1e-12);
            }
        }
    }
    assert!(lost > 0);
    // A missing tooth would leave the single-contact zone without contact (ε ≈ 1.7 < 2).
    if let Some(gearmesh::spec::OneOrMany::One(b)) = &mut s.pinion.broken_tooth {
        b.fraction = 1.0;
    }
    let e = Analysis::try_from(&s).unwrap_err();
    assert!(
        e.problems
            .iter()
            .any(|p| p.key == "pinion.broken_tooth.fraction"),
        "{e}"
    );
}

#[test]
fn impossible_spalls_are_refused_with_the_key() {
    let spall = |start: f64, length: f64, width: f64, depth: Option<f64>| {
        let mut s = table1_revolution(24);
        s.gear.spall = Some(gearmesh::spec::OneOrMany::One(gearmesh::spec::SpallSpec {
            tooth: 5,
            start_roll_mm: start,
            length_mm: length,
            width_mm: width,
            depth_um: depth,
        }));
        Analysis::try_from(&s)
    };
    assert!(spall(6.5, 0.6, 8.0, None).is_ok());
    for (r, key) in [
        (spall(1.0, 0.6, 8.0, None), "gear.spall.start_roll_mm"),
        (spall(8.5, 5.0, 8.0, None), "gear.spall.length_mm"),
        (spall(6.5, 0.6, 25.0, None), "gear.spall.width_mm"),
        (spall(6.5, 0.6, 20.0, None), "gear.spall.width_mm"),
        (spall(6.5, 0.6, 8.0, Some(5.0)), "gear.spall.depth_um"),
    ] {
        let e = r.unwrap_err();
        assert!(e.problems.iter().any(|p| p.key == key), "{key}: {e}");
    }
}

#[test]
fn a_tolerance_study_runs_with_a_crack_present() {
    // Monte Carlo over the tip relief with a cracked tooth 1 (in mesh in the first cycle): each
    // sample's mean K_mesh is below the healthy sample's with the same seed (same draws).
    let text = |crack: &str| {
        format!(
            r#"
[pair]
module_mm = 1.0
face_width_mm = 20.0
[pinion]
teeth = 40
bore_radius_mm = 6.0
[pinion.tip_relief]
amplitude_um = 5.0
length_mm = 0.3
{crack}
[gear]
teeth = 40
bore_radius_mm = 6.0
[sweep]
positions_per_cycle = 36
[tolerance]
samples = 6
seed = 3
vary = [{{ parameter = "pinion.tip_relief.amplitude_um", distribution = "uniform", low = 2.0, high = 8.0 }}]
"#
        )
    };
    let study = |t: &str| {
        let a = Analysis::from_toml(t).unwrap();
        let st = a.tolerance().cloned().unwrap();
        gearmesh::monte_carlo::run_study(&a, &a.prepare(), &st, false).unwrap()
    };
    let healthy = study(&text(""));
    let cracked = study(&text("[pinion.crack]\ntooth = 1\ndepth_mm = 0.5"));
    assert_eq!(healthy.samples.len(), 6);
    for (h, c) in healthy.samples.iter().zip(&cracked.samples) {
        assert_eq!(h.values, c.values);
        assert!(c.k_mesh_mean_n_per_m < h.k_mesh_mean_n_per_m * (1.0 - 1e-4));
    }
}

#[test]
fn a_crack_past_the_centre_line_continues_the_drop_without_a_jump() {
    // Past q0 = h_c / sin ν the tip crosses the centre line (docs/model.md §19, Mohammed et al.
    // 2013). The section formulas are one expression in q across q0, so K_mesh is continuous
    // there: the largest change over the span between q0 ± δ is below 0.2× that between
    // q0 ± 10δ (a smooth function gives 0.1×; a jump would give ≈ 1×). δ = 1 µm.
    let a = Analysis::try_from(&InputSpec::paper_table1()).unwrap();
    let g = &a.pair().pinion;
    let angle = 45f64.to_radians();
    let q0 = centre_line_crack_depth(g, angle) * 1e3;
    let qmax = max_crack_depth(g, angle) * 1e3;
    assert!(qmax > q0 * 1.05, "{q0} {qmax}");
    // Issue 22: depths within 0.01 % of the geometric limit (h_c + h_min)/sin ν passed and then
    // failed "not finite"; the 1 % ligament refuses them, and the deepest accepted crack solves.
    let geometric = (0.5 * g.root_thickness + min_section_half_thickness(g)) / angle.sin() * 1e3;
    for q in [0.99995 * geometric, 0.9999 * geometric] {
        assert!(Analysis::try_from(&with_crack(table1_revolution(24), 3, q, 45.0)).is_err());
    }
    let deepest = points(&with_crack(table1_revolution(24), 3, 0.9999 * qmax, 45.0));
    assert!(deepest
        .iter()
        .all(|p| p.result.k_mesh.is_finite() && p.result.k_mesh > 0.0));
    let run = |q: f64| points(&with_crack(table1_revolution(24), 3, q, 45.0));
    let gap = |x: &[SweepPoint], y: &[SweepPoint]| {
        x.iter()
            .zip(y)
            .map(|(a, b)| (a.result.k_mesh - b.result.k_mesh).abs() / a.result.k_mesh)
            .fold(0.0, f64::max)
    };
    let d = 1e-3;
    let near = gap(&run(q0 - d), &run(q0 + d));
    let far = gap(&run(q0 - 10.0 * d), &run(q0 + 10.0 * d));
    assert!(far > 0.0 && near < 0.2 * far, "near {near}, far {far}");
    // And the drop keeps growing with the depth up to close to the cut-off depth.
    let healthy = points(&table1_revolution(24));
    let mut last = 0.0;
    let mut drops = Vec::new();
    for f in [0.8, 1.0, 1.1, 1.3, 1.5] {
        let q = (f * q0).min(0.98 * qmax);
        let pts = run(q);
        assert!(
            pts.iter()
                .all(|p| p.result.k_mesh.is_finite() && p.result.k_mesh > 0.0),
            "q = {q}"
        );
        let drop = max_drop(&healthy, &pts);
        assert!(drop > last, "q = {q} mm: drop {drop} ≤ {last}");
        last = drop;
        drops.push((q, drop));
    }
    eprintln!("q0 = {q0} mm, q_max = {qmax} mm, drops: {drops:?}");
}

#[test]
fn a_crack_that_would_cut_the_tooth_off_is_refused_with_both_depths() {
    let a = Analysis::try_from(&InputSpec::paper_table1()).unwrap();
    let g = &a.pair().pinion;
    for angle_deg in [30.0, 45.0, 70.0] {
        let angle = f64::to_radians(angle_deg);
        let qmax = max_crack_depth(g, angle) * 1e3;
        // (h_c + h_min)/sin ν by hand from the section formula h = R_b[sin α + (α2 − α) cos α]
        // at the tip (α = −(tan α_a − α2)) and at the base circle (α = α2).
        let (rb, a2, ra) = (g.base_radius, g.alpha2, g.tip_radius);
        let h = |al: f64| rb * (al.sin() + (a2 - al) * al.cos());
        let tip = -((ra * ra - rb * rb).sqrt() / rb - a2);
        // With the 1 % ligament of stiffness::crack::MIN_LIGAMENT_FRACTION.
        let hand = (0.5 * g.root_thickness + 0.99 * h(tip).min(h(a2))) / angle.sin() * 1e3;
        assert!((qmax - hand).abs() < 1e-12, "{qmax} vs {hand}");
        let ok = Analysis::try_from(&with_crack(
            table1_revolution(24),
            3,
            0.99 * qmax,
            angle_deg,
        ));
        assert!(ok.is_ok(), "{angle_deg}°: {:?}", ok.err());
        let e =
            Analysis::try_from(&with_crack(table1_revolution(24), 3, qmax, angle_deg)).unwrap_err();
        let p = e
            .problems
            .iter()
            .find(|p| p.key == "pinion.crack.depth_mm")
            .unwrap_or_else(|| panic!("{e}"));
        let msg = p.to_string();
        assert!(msg.contains("cut the tooth off"), "{msg}");
        assert!(msg.contains(&format!("{qmax:.4}")), "{msg}");
    }
}

#[test]
fn past_the_centre_line_the_interpolants_agree_with_the_reference_evaluation() {
    // Near the cut-off depth (1.95 mm of q_max = 1.9715 mm at 45°) the compliance rises steeply
    // towards the tip; the Chebyshev pieces of §16 must still match direct integration to 1e-8
    // relative in K_mesh, as for the healthy pair.
    let text = |evaluation: &str| {
        format!(
            r#"
[pair]
module_mm = 1.0
face_width_mm = 20.0
[pinion]
teeth = 40
bore_radius_mm = 6.0
[pinion.crack]
tooth = 1
depth_mm = 1.95
[gear]
teeth = 40
bore_radius_mm = 6.0
[model]
evaluation = "{evaluation}"
[sweep]
positions_per_cycle = 30
cycles = 2
"#
        )
    };
    let fast = Analysis::from_toml(&text("interpolated"))
        .unwrap()
        .run()
        .unwrap();
    let slow = Analysis::from_toml(&text("reference"))
        .unwrap()
        .run()
        .unwrap();
    let mut cracked_in_mesh = 0;
    for (f, s) in fast.points.iter().zip(&slow.points) {
        let r = (f.result.k_mesh / s.result.k_mesh - 1.0).abs();
        assert!(r < 1e-8, "θ = {}: {r}", f.theta);
        if f.result.pairs.iter().any(|p| p.pinion_tooth == 1) {
            cracked_in_mesh += 1;
        }
    }
    assert!(cracked_in_mesh > 20, "{cracked_in_mesh}");
}

/// A crack softens the tooth under every tooth modulus: with `plane_strain_full` the cracked
/// tooth's shear term takes the same G as the healthy one (it once took E/(1 − ν²) there, so a
/// shallow crack raised K_mesh), in both evaluation modes and with contact outside the path
/// (the cracked tooth's interpolant covers the flank beyond the path as the healthy one does).
#[test]
fn a_crack_softens_under_every_tooth_modulus() {
    let base = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n[pinion]\nteeth = 40\nbore_radius_mm = 6.0\n\
                [gear]\nteeth = 40\nbore_radius_mm = 6.0\n[sweep]\npositions_per_cycle = 48\n";
    for model in [
        "tooth_modulus = \"E\"",
        "tooth_modulus = \"plane_strain\"",
        "tooth_modulus = \"plane_strain_full\"",
        "tooth_modulus = \"plane_strain_full\"\nevaluation = \"reference\"",
        "fidelity = \"high\"\ntooth_form = \"chen_shao\"",
    ] {
        let k = |crack: &str| k_mesh_of(&format!("{base}{crack}[model]\n{model}\n"));
        let healthy = k("");
        let cracked = k("[pinion.crack]\ntooth = 1\ndepth_mm = 0.2\n");
        // Tooth 1 is in mesh over the whole first cycle (it entered at θ = 0): softer everywhere.
        for (i, (c, h)) in cracked.iter().zip(&healthy).enumerate() {
            assert!(c < h, "{model}, position {i}: {c} ≥ {h}");
        }
    }
}

/// Root cracks on sliced teeth (docs/model.md §19 with §22): a spur pair cut into 7 slices with a
/// crack over the whole face equals the unsliced cracked pair (coupled or independent slices, to
/// 1e-9, as the healthy pair does); a crack over half the face (from the end y = −W/2) softens the
/// mesh less than over the whole face; on a helical pair the positions where the cracked tooth
/// has no slice in contact are the healthy ones, bit for bit, and the others are softer.
#[test]
fn cracks_on_sliced_teeth() {
    let spur = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n[pinion]\nteeth = 40\nbore_radius_mm = 6.0\n\
                [gear]\nteeth = 40\nbore_radius_mm = 6.0\n[sweep]\npositions_per_cycle = 36\n";
    let run = |text: String| k_mesh_of(&text);
    let crack = |width: &str| format!("[pinion.crack]\ntooth = 1\ndepth_mm = 0.5\n{width}");
    let unsliced = run(format!("{spur}{}", crack("")));
    for coupling in ["true", "false"] {
        let model = format!("[model]\nslices = 7\nslice_coupling = {coupling}\n");
        let sliced = run(format!("{spur}{}{model}", crack("")));
        for (a, b) in sliced.iter().zip(&unsliced) {
            assert!(
                (a / b - 1.0).abs() < 1e-9,
                "coupling {coupling}: {a} vs {b}"
            );
        }
        let healthy = run(format!("{spur}{model}"));
        let half = run(format!("{spur}{}{model}", crack("width_mm = 10.0\n")));
        for i in 0..healthy.len() {
            assert!(
                sliced[i] < half[i] && half[i] < healthy[i],
                "coupling {coupling}, {i}"
            );
        }
    }
    let helical = "[pair]\nmodule_mm = 2.5\nface_width_mm = 20.0\nhelix_angle_deg = 25.0\n\
                   [pinion]\nteeth = 23\nbore_radius_mm = 12.0\n[gear]\nteeth = 47\nbore_radius_mm = 25.0\n\
                   [load]\ntorque_nm = 150.0\n[sweep]\npositions_per_cycle = 12\ncycles = 3\n";
    let healthy = Analysis::from_toml(helical).unwrap().run().unwrap();
    let cracked = Analysis::from_toml(&format!(
        "{helical}[pinion.crack]\ntooth = 2\ndepth_mm = 1.0\n"
    ))
    .unwrap()
    .run()
    .unwrap();
    let (mut same, mut softer) = (0, 0);
    for (h, c) in healthy.points.iter().zip(&cracked.points) {
        if c.result.pairs.iter().any(|p| p.pinion_tooth == 2) {
            assert!(c.result.k_mesh < h.result.k_mesh, "θ = {}", h.theta);
            softer += 1;
        } else {
            assert_eq!(c.result.k_mesh, h.result.k_mesh, "θ = {}", h.theta);
            same += 1;
        }
    }
    assert!(same > 0 && softer > 0, "{same} {softer}");
}

/// Spalls and broken teeth on sliced teeth (docs/model.md §19 with §22.5): a broken tooth and a
/// spall with a depth across the whole face give a spur pair cut into 7 slices the unsliced
/// pair's mesh (to 1e-9); a spall over half the face takes the slices it covers (from the end
/// y = −W/2) out of contact: softer than the healthy pair where the spalled flank is in mesh,
/// the healthy pair elsewhere; a helical pair with both faults runs, equal to the healthy pair
/// bit for bit where no faulty tooth is in mesh.
#[test]
fn spalls_and_broken_teeth_on_sliced_teeth() {
    let spur = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n[pinion]\nteeth = 40\nbore_radius_mm = 6.0\n\
                [gear]\nteeth = 40\nbore_radius_mm = 6.0\n[sweep]\npositions_per_cycle = 36\n";
    let run = |text: String| toml_points(&text);
    let broken = "[pinion.broken_tooth]\ntooth = 1\nfraction = 0.2\n";
    let deep = "[gear.spall]\ntooth = 1\nstart_roll_mm = 6.0\nlength_mm = 0.6\nwidth_mm = 20.0\ndepth_um = 3.0\n";
    for fault in [broken, deep] {
        let unsliced = run(format!("{spur}{fault}"));
        let sliced = run(format!("{spur}{fault}[model]\nslices = 7\n"));
        for (a, b) in sliced.iter().zip(&unsliced) {
            assert!(
                (a.result.k_mesh / b.result.k_mesh - 1.0).abs() < 1e-9,
                "{fault}: {} vs {}",
                a.result.k_mesh,
                b.result.k_mesh
            );
        }
    }
    let half = "[gear.spall]\ntooth = 1\nstart_roll_mm = 6.0\nlength_mm = 0.6\nwidth_mm = 10.0\n";
    let model = "[model]\nslices = 10\n";
    let healthy = run(format!("{spur}{model}"));
    let spalled = run(format!("{spur}{half}{model}"));
    let (mut softer, mut same) = (0, 0);
    for (h, s) in healthy.iter().zip(&spalled) {
        let on_spall = s
            .result
            .pairs
            .iter()
            .any(|p| p.gear_tooth == 1 && p.force == 0.0);
        if on_spall {
            assert!(s.result.k_mesh < h.result.k_mesh);
            // Only the slices under the spall (centres at y < 0) are out of contact.
            for p in s
                .result
                .pairs
                .iter()
                .filter(|p| p.gear_tooth == 1 && p.force == 0.0)
            {
                assert!(p.face_position < 0.0, "{}", p.face_position);
            }
            softer += 1;
        } else {
            assert_eq!(s.result.k_mesh, h.result.k_mesh);
            same += 1;
        }
    }
    assert!(softer > 0 && same > 0, "{softer} {same}");
    let helical = "[pair]\nmodule_mm = 2.5\nface_width_mm = 20.0\nhelix_angle_deg = 25.0\n\
                   [pinion]\nteeth = 23\nbore_radius_mm = 12.0\n[gear]\nteeth = 47\nbore_radius_mm = 25.0\n\
                   [load]\ntorque_nm = 150.0\n[sweep]\npositions_per_cycle = 12\ncycles = 4\n";
    let faults = "[pinion.broken_tooth]\ntooth = 3\nfraction = 0.3\n\
                  [gear.spall]\ntooth = 2\nstart_roll_mm = 22.0\nlength_mm = 1.0\nwidth_mm = 8.0\n";
    let h = run(helical.to_string());
    let f = run(format!("{helical}{faults}"));
    let mut untouched = 0;
    for (a, b) in h.iter().zip(&f) {
        let faulty = b
            .result
            .pairs
            .iter()
            .any(|p| p.pinion_tooth == 3 || p.gear_tooth == 2);
        assert!(b.result.k_mesh.is_finite() && b.result.k_mesh > 0.0);
        if !faulty {
            assert_eq!(a.result.k_mesh, b.result.k_mesh);
            untouched += 1;
        }
    }
    assert!(untouched > 0);
}
