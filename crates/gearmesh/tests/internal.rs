//! Internal gears (docs/model.md §24): the mesh geometry against the textbook formulas, the ring
//! tooth's compliance against its rack limit and quadrature, the trochoid-interference check, and
//! whole internal meshes through the engine.

use gearmesh::geometry::{inv, inv_inverse, Gear, GearBlank, GearPair, Side};
use gearmesh::numerics::quadrature::{AdaptiveGaussKronrod, GradedGaussLegendre};
use gearmesh::stiffness::generated::tooth_beam_compliance;
use gearmesh::validation::internal::trochoid_margin;
use gearmesh::Analysis;
use std::f64::consts::PI;

fn blank(z: u32, x: f64, ha: f64, body: f64) -> GearBlank {
    GearBlank {
        teeth: z,
        profile_shift: x,
        addendum_coeff: ha,
        tip_clearance_coeff: 0.25,
        bore_radius: body,
        youngs_modulus: 206.8e9,
        poisson_ratio: 0.3,
    }
}

fn ring_pair(m: f64, z1: u32, z2: u32, x1: f64, x2: f64, ha2: f64) -> GearPair {
    let pa = 20f64.to_radians();
    let p = Gear::new(blank(z1, x1, 1.0, 0.2 * m * f64::from(z1)), m, pa);
    let g = Gear::new_internal(blank(z2, x2, ha2, 0.6 * m * f64::from(z2)), m, pa);
    GearPair::new(m, pa, 20e-3, p, g, None)
}

/// KHK Technical Reference, "profile shifted internal gear and external gear" example: m = 3,
/// α = 20°, z = 16/24, x1 = 0, x2 = +0.516 in KHK's sign (a shorter ring tooth), i.e.
/// x2 = −0.516 with the ISO 21771 sign used here: inv α_w = 0.061857 (α_w = 31.3209°),
/// ring tip diameter 69.096 mm. Centre distance and contact ratio by the textbook formulas
/// a = (z2 − z1) m cos α / (2 cos α_w) and ε = [√(r_a1² − r_b1²) − √(r_a2² − r_b2²) + a sin α_w]/(π m cos α).
#[test]
fn internal_mesh_geometry_matches_the_textbook() {
    let m = 3e-3;
    let p = ring_pair(m, 16, 24, 0.0, -0.516, 1.0);
    assert!((inv(p.working_pressure_angle) - 0.061857).abs() < 1e-6);
    assert!((p.working_pressure_angle.to_degrees() - 31.3209).abs() < 1e-4);
    assert!((2.0 * p.gear.tip_radius - 69.096e-3).abs() < 1e-9);
    let (a20, aw) = (20f64.to_radians(), p.working_pressure_angle);
    let a = 8.0 * m * a20.cos() / (2.0 * aw.cos());
    assert!(
        (p.center_distance - a).abs() < 1e-12,
        "{}",
        p.center_distance
    );
    let (ra1, rb1) = (p.pinion.tip_radius, p.pinion.base_radius);
    let (ra2, rb2) = (p.gear.tip_radius, p.gear.base_radius);
    let eps = ((ra1 * ra1 - rb1 * rb1).sqrt() - (ra2 * ra2 - rb2 * rb2).sqrt() + a * aw.sin())
        / (PI * m * a20.cos());
    assert!(
        (p.contact_ratio - eps).abs() < 1e-12,
        "{} vs {eps}",
        p.contact_ratio
    );
    // Without shifts: a = (z2 − z1) m / 2 and α_w = α0.
    let p = ring_pair(1e-3, 40, 80, 0.0, 0.0, 0.8);
    assert!((p.center_distance - 20e-3).abs() < 1e-15);
    assert!((p.working_pressure_angle - a20).abs() < 1e-12);
    // The roll lengths: the ring's is N1N2 + s, the pinion's s, and they meet at the pitch point.
    let s_p = p.pinion.base_radius * a20.tan();
    assert!((p.roll_length(Side::Gear, s_p) - p.gear.base_radius * a20.tan()).abs() < 1e-15);
    assert!((p.s_at_roll(Side::Gear, p.roll_length(Side::Gear, 4e-3)) - 4e-3).abs() < 1e-15);
}

/// The zero-backlash working angle solves s_w1 = e_w2 on the working pitch circles (the pinion
/// tooth fills the ring's space), checked here by the tooth thicknesses directly: the pinion's
/// 2 r_w1 (α2p − inv α_w) plus the ring's 2 r_w2 (α2r + inv α_w) fill the working circular pitch.
#[test]
fn zero_backlash_angle_closes_the_working_pitch() {
    for (x1, x2) in [(0.0, 0.0), (0.3, -0.2), (-0.2, 0.4), (0.2, 0.1)] {
        let p = ring_pair(2e-3, 23, 61, x1, x2, 1.0);
        let aw = p.working_pressure_angle;
        let (rw1, rw2) = (
            p.pinion.base_radius / aw.cos(),
            p.gear.base_radius / aw.cos(),
        );
        let s1 = 2.0 * rw1 * (p.pinion.alpha2 - inv(aw));
        let s2 = 2.0 * rw2 * (p.gear.alpha2 + inv(aw));
        let pw = 2.0 * PI * rw1 / 23.0;
        assert!(
            (s1 + s2 - pw).abs() < 1e-14,
            "x = ({x1}, {x2}): {}",
            s1 + s2 - pw
        );
        assert!((gearmesh::validation::normal_backlash(&p)).abs() < 1e-14);
        let expect = inv_inverse(
            inv(20f64.to_radians()) - 2.0 * 20f64.to_radians().tan() * (x1 + x2) / 38.0,
        );
        assert!((aw - expect).abs() < 1e-14);
    }
}

/// Compliances of the external and the internal tooth of z teeth (m = 1 mm, α0 = 20°) loaded at
/// the same height d above the reference circle toward the tip.
fn external_and_internal(z: u32, d: f64) -> ([f64; 3], [f64; 3]) {
    let (m, pa) = (1e-3, 20f64.to_radians());
    let ext = Gear::new(blank(z, 0.0, 1.0, 1e-3), m, pa);
    let int = Gear::new_internal(blank(z, 0.0, 1.0, 1.0), m, pa);
    let t = |g: &Gear, r: f64| ((r / g.base_radius).powi(2) - 1.0).sqrt();
    let a_ext = t(&ext, ext.pitch_radius + d) - ext.alpha2;
    let a_int = t(&int, int.pitch_radius - d) + int.alpha2;
    let c = |g: &Gear, a: f64| {
        let b = tooth_beam_compliance(g, a, g.youngs_modulus, 0.02, &GradedGaussLegendre);
        [b.bending, b.shear, b.axial]
    };
    (c(&ext, a_ext), c(&int, a_int))
}

/// As z → ∞ the ring tooth and the external tooth both become the rack tooth: their bending,
/// shear and axial compliances at the same height converge to one limit from either side, their
/// difference falling as 1/z (it halves with every doubling of z, within 3 %), and the
/// Richardson limits 2c(2z) − c(z) of the two agree to 1e-4 at z = 1600/3200. The ring tooth,
/// thicker toward its root, is the stiffer one.
#[test]
fn ring_tooth_tends_to_the_rack_tooth() {
    let d = 0.5e-3;
    let mut previous: Option<[f64; 3]> = None;
    for z in [200u32, 400, 800, 1600, 3200] {
        let (e, i) = external_and_internal(z, d);
        let rel = [0, 1, 2].map(|k| i[k] / e[k] - 1.0);
        assert!(
            rel.iter().all(|r| *r < 0.0),
            "z = {z}: ring not stiffer {rel:?}"
        );
        if let Some(p) = previous {
            for k in 0..3 {
                let ratio = p[k] / rel[k];
                assert!(
                    (ratio - 2.0).abs() < 0.06,
                    "z = {z}, term {k}: ratio {ratio}"
                );
            }
        }
        previous = Some(rel);
    }
    let (e1, i1) = external_and_internal(1600, d);
    let (e2, i2) = external_and_internal(3200, d);
    for k in 0..3 {
        let le = 2.0 * e2[k] - e1[k];
        let li = 2.0 * i2[k] - i1[k];
        assert!((li / le - 1.0).abs() < 1e-4, "term {k}: {le} vs {li}");
    }
}

/// The ring tooth integral by the graded Gauss–Legendre rule of the fast path equals adaptive
/// Gauss–Kronrod at 1e-13 to 1e-10 relative along the whole path of contact.
#[test]
fn ring_tooth_quadrature_converges() {
    let p = ring_pair(1e-3, 40, 80, 0.0, 0.0, 0.8);
    let g = &p.gear;
    for k in 0..=8 {
        let s = p.s_a + (p.s_e - p.s_a) * f64::from(k) / 8.0;
        let a = p.force_angle(Side::Gear, s);
        let f = tooth_beam_compliance(g, a, g.youngs_modulus, p.face_width, &GradedGaussLegendre);
        let r = tooth_beam_compliance(
            g,
            a,
            g.youngs_modulus,
            p.face_width,
            &AdaptiveGaussKronrod::default(),
        );
        for (x, y) in [
            (f.bending, r.bending),
            (f.shear, r.shear),
            (f.axial, r.axial),
        ] {
            assert!(
                x > 0.0 && (x / y - 1.0).abs() < 1e-10,
                "s = {s}: {x} vs {y}"
            );
        }
    }
}

/// The ring's half tooth thickness at any radius is α2 + inv α_r of the involute; on the
/// reference circle it is m(π/2 + 2x tan α0)/2 (ISO 21771, x > 0 thickens the ring tooth).
#[test]
fn ring_tooth_thickness_follows_the_iso_sign() {
    let (m, pa) = (2e-3, 20f64.to_radians());
    for x in [-0.4, 0.0, 0.3] {
        let g = Gear::new_internal(blank(71, x, 1.0, 0.1), m, pa);
        let half = g.pitch_radius * (g.alpha2 + inv(pa));
        assert!((2.0 * half - m * (PI / 2.0 + 2.0 * x * pa.tan())).abs() < 1e-15);
        assert!((g.tip_radius - (g.pitch_radius - (1.0 + x) * m)).abs() < 1e-15);
        assert!((g.root_radius - (g.pitch_radius + (1.25 - x) * m)).abs() < 1e-15);
    }
}

/// Trochoid interference (KHK): a tooth difference of a few teeth with full-depth teeth
/// interferes, the margin grows with the tooth difference, and the KHK design example (16/24
/// with a shortened ring tooth) is free of it.
#[test]
fn trochoid_interference_needs_a_tooth_difference() {
    let margin = |z2: u32| trochoid_margin(&ring_pair(1e-3, 30, z2, 0.0, 0.0, 1.0));
    let m4 = margin(34).expect("tip circles cross");
    assert!(m4 < 0.0, "{m4}");
    let mut last = m4;
    for z2 in [36u32, 40, 45, 50] {
        let m = margin(z2).expect("tip circles cross");
        assert!(m > last, "z2 = {z2}: {m} ≤ {last}");
        last = m;
    }
    assert!(last > 0.0, "{last}");
    let khk = trochoid_margin(&ring_pair(3e-3, 16, 24, 0.0, -0.516, 1.0)).unwrap();
    assert!(khk > 0.0, "{khk}");
}

fn ring_toml(extra_model: &str, gear_extra: &str) -> String {
    format!(
        "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n\
         [pinion]\nteeth = 40\nbore_radius_mm = 6.0\n\
         [gear]\ninternal = true\nteeth = 80\naddendum_coeff = 0.8\nrim_outer_radius_mm = 48.0\n{gear_extra}\
         [load]\ntorque_nm = 40.0\n[model]\n{extra_model}"
    )
}

/// A whole internal mesh: the pair forces add up to F at every position, the internal pair is
/// stiffer than the external pair of the same pinion (the ring tooth is thicker at its root and
/// its flank conforms), and cut into 7 slices it equals the unsliced mesh to 1e-9.
#[test]
fn internal_mesh_solves_and_slices_consistently() {
    let a = Analysis::from_toml(&ring_toml("", "")).unwrap();
    let run = a.run().unwrap();
    let f = a.force();
    for p in &run.points {
        let total: f64 = p.result.pairs.iter().map(|q| q.force).sum();
        assert!((total - f).abs() < 1e-9 * f, "{total} vs {f}");
        assert!(p.result.k_mesh.is_finite() && p.result.k_mesh > 0.0);
    }
    let ext = Analysis::from_toml(
        "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n[pinion]\nteeth = 40\nbore_radius_mm = 6.0\n\
         [gear]\nteeth = 80\nbore_radius_mm = 12.0\n[load]\ntorque_nm = 40.0\n",
    )
    .unwrap()
    .run()
    .unwrap();
    let (ki, ke) = (
        run.summary.k_mesh_single_mean_n_per_m.unwrap(),
        ext.summary.k_mesh_single_mean_n_per_m.unwrap(),
    );
    assert!(ki > ke, "{ki} vs {ke}");
    let sliced = Analysis::from_toml(&ring_toml("slices = 7\n", ""))
        .unwrap()
        .run()
        .unwrap();
    for (u, s) in run.points.iter().zip(&sliced.points) {
        let rel = (s.result.k_mesh / u.result.k_mesh - 1.0).abs();
        assert!(rel < 1e-9, "θ = {}: {rel}", u.theta);
        assert!((s.result.lste - u.result.lste).abs() < 1e-9 * u.result.lste);
    }
}

/// A tip relief on the ring starts at the radius R_a + L_a (its tip is inside) and reaches C_a
/// at the ring's tip, where the contact starts (s_A).
#[test]
fn ring_tip_relief_starts_outside_its_tip() {
    let a = Analysis::from_toml(&ring_toml(
        "",
        "[gear.tip_relief]\namplitude_um = 10.0\nlength_mm = 0.3\n",
    ))
    .unwrap();
    let p = a.pair();
    let r = a.deviations().gear_relief.as_ref().unwrap();
    let start = gearmesh::deviations::gear_relief_start(p, r);
    let expect =
        ((p.gear.tip_radius + 0.3e-3).powi(2) - p.gear.base_radius.powi(2)).sqrt() - p.n1n2;
    assert!((start - expect).abs() < 1e-15, "{start} vs {expect}");
    assert!(start > p.s_a && start < p.s_e);
    let run = a.run().unwrap();
    // NSTE at the start of the cycle (pair entering at s_A on the relief tip) is the relief
    // shared with the pair in mesh; positive and at most C_a.
    let nste = run.points[0].result.nste;
    assert!((0.0..=10e-6 + 1e-12).contains(&nste), "{nste}");
}

/// The Weber law on a ring: the concave flank enters with ρ_g < 0, so the Hertz half-width uses
/// 1/ρ = 1/ρ_p − 1/|ρ_g| and the deflection at the same load is smaller than for a convex mate.
#[test]
fn weber_law_on_a_ring_uses_the_relative_curvature() {
    use gearmesh::{ContactLaw, WeberLaw};
    let steel = (206.8e9, 0.3);
    let w = 20e-3;
    let (rp, rg, h) = (6e-3, 14e-3, 0.8e-3);
    let convex = WeberLaw::new(steel, steel, w, (rp, rg), (h, h));
    let concave = WeberLaw::new(steel, steel, w, (rp, -rg), (h, h));
    let f = 2000.0;
    // b = sqrt(4 F R/(π E* w)) with R = ρp ρg/(ρg − ρp) = 10.5 mm for the concave mate.
    let e_star = 206.8e9 / (2.0 * (1.0 - 0.09));
    let b = (4.0 * f * 10.5e-3 / (PI * e_star * w)).sqrt();
    let c = 2.0 * (1.0 - 0.09) / (PI * 206.8e9 * w);
    let expect = 2.0 * c * f * ((2.0 * h / b).ln() - 0.3 / (2.0 * 0.7));
    assert!(
        (concave.deflection(f) / expect - 1.0).abs() < 1e-12,
        "{} vs {expect}",
        concave.deflection(f)
    );
    assert!(concave.deflection(f) < convex.deflection(f));
}

/// What an internal pair combines with, and what it refuses by name.
#[test]
fn internal_limits_are_keyed_errors() {
    // The high-fidelity preset works on a ring (contact outside the path included).
    assert!(Analysis::from_toml(&ring_toml("fidelity = \"high\"\n", "")).is_ok());
    // A crack on the ring is modelled (tests below).
    assert!(
        Analysis::from_toml(&ring_toml("", "[gear.crack]\ntooth = 3\ndepth_mm = 0.5\n")).is_ok()
    );
    let e = Analysis::from_toml(
        &ring_toml("", "")
            .replace("teeth = 80", "teeth = 40")
            .replace("= 48.0", "= 25.0"),
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("gear.teeth = 40: an internal gear needs more teeth than its pinion"),
        "{e}"
    );
}

/// The deepest penetration (m, arc length at its radius) of the pinion's tip land into the ring's
/// teeth, found by rolling the pair through three pinion pitches in steps of 1/4000 pitch: the
/// pinion's tip points (its tip arc between the two corners) are carried into the ring's frame and
/// tested against the ring's tooth at that radius (half angle α2 + inv α_r about its centre line).
/// The teeth are phased by the pitch point: a pinion flank and a ring flank both pass through it.
fn tip_penetration(pair: &GearPair) -> f64 {
    let (p, g) = (&pair.pinion, &pair.gear);
    let aw = pair.working_pressure_angle;
    let psi_p = |r: f64| p.alpha2 - inv((p.base_radius / r).min(1.0).acos());
    let psi_g = |r: f64| g.alpha2 + inv((g.base_radius / r).min(1.0).acos());
    let (rw1, rw2) = (p.base_radius / aw.cos(), g.base_radius / aw.cos());
    let a = pair.center_distance;
    let beta0 = PI / 2.0 - psi_p(rw1);
    let gamma0 = PI / 2.0 + psi_g(rw2);
    let (z1, z2) = (f64::from(p.teeth), f64::from(g.teeth));
    let (pitch1, pitch2) = (2.0 * PI / z1, 2.0 * PI / z2);
    let tip_half = psi_p(p.tip_radius);
    let mut worst: f64 = 0.0;
    let steps = 12_000;
    for i in 0..=steps {
        let phi1 = -1.5 * pitch1 + 3.0 * pitch1 * f64::from(i) / f64::from(steps);
        let phi2 = phi1 * z1 / z2;
        for j in 0..p.teeth {
            for k in 0..=8 {
                let local = -tip_half + 2.0 * tip_half * f64::from(k) / 8.0;
                let ang = beta0 + f64::from(j) * pitch1 + local + phi1;
                let (x, y) = (p.tip_radius * ang.cos(), a + p.tip_radius * ang.sin());
                let (r, th) = (x.hypot(y), y.atan2(x) - phi2);
                if r <= g.tip_radius || r >= g.root_radius {
                    continue;
                }
                let d = (th - gamma0).rem_euclid(pitch2);
                let d = d.min(pitch2 - d);
                worst = worst.max((psi_g(r) - d) * r);
            }
        }
    }
    worst
}

/// The KHK trochoid condition against the rolled geometry: where the margin is clearly negative
/// the rolled pinion tip cuts into the ring's teeth by more than 1 µm, where it is clearly positive
/// it does not enter them (the drive flanks touch at the tip corner at zero backlash, so "not
/// entering" is ≤ 1e-9 m).
#[test]
fn trochoid_condition_agrees_with_rolling_the_teeth() {
    let mut seen = (0, 0);
    for z2 in [34u32, 35, 36, 38, 40, 44, 50] {
        let pair = ring_pair(1e-3, 30, z2, 0.0, 0.0, 1.0);
        let margin = trochoid_margin(&pair).unwrap();
        let depth = tip_penetration(&pair);
        if margin < -2e-3 {
            assert!(depth > 1e-6, "z2 = {z2}: margin {margin}, depth {depth}");
            seen.0 += 1;
        } else if margin > 2e-3 {
            assert!(depth < 1e-9, "z2 = {z2}: margin {margin}, depth {depth}");
            seen.1 += 1;
        }
    }
    assert!(seen.0 >= 2 && seen.1 >= 2, "{seen:?}");
    // And the input check refuses the interfering pair by name.
    let text = "[pair]\nmodule_mm = 1.0\nface_width_mm = 10.0\n[pinion]\nteeth = 30\nbore_radius_mm = 5.0\n\
                [gear]\ninternal = true\nteeth = 36\nrim_outer_radius_mm = 22.0\n";
    let e = Analysis::from_toml(text).unwrap_err().to_string();
    assert!(e.contains("gear.teeth = 36: with pinion.teeth = 30: the leaving pinion tooth hits the ring's tooth tips"), "{e}");
}

/// The ring tooth integrals by an independent construction: the flank in its polar form (half
/// angle α2 + inv α_r at radius r), sections at x = r cos ψ with half thickness r sin ψ, the arm
/// and force components of a unit load along the contact normal (the flank's tangent turned,
/// not the base-circle tangency), composite Simpson in r with `n` intervals and a
/// central-difference dx/dr; a section with h > h_q (a crack, `hq`; +∞ for the intact tooth)
/// keeps h + h_q (I = (h + h_q)³W/12, A = (h + h_q)W). Returns [bending, shear, axial] (m/N) and
/// the normal's axial component n_x.
fn polar_simpson(p: &GearPair, s: f64, hq: f64, n: usize) -> ([f64; 3], f64) {
    let g = &p.gear;
    let (e, nu, w) = (g.youngs_modulus, g.poisson_ratio, p.face_width);
    let gs = e / (2.0 * (1.0 + nu));
    let psi = |r: f64| g.alpha2 + inv((g.base_radius / r).acos());
    let rc = p.radius_at(Side::Gear, s);
    let (xc, yc) = (rc * psi(rc).cos(), rc * psi(rc).sin());
    let d = 1e-9;
    let (x1, y1) = ((rc + d) * psi(rc + d).cos(), (rc + d) * psi(rc + d).sin());
    let (x0, y0) = ((rc - d) * psi(rc - d).cos(), (rc - d) * psi(rc - d).sin());
    let (tx, ty) = (x1 - x0, y1 - y0);
    let len = tx.hypot(ty);
    let (nx, ny) = (ty / len, -tx / len); // points to −y (into the tooth) for a flank at +y
    let (a, b) = (rc, g.root_radius);
    let hstep = (b - a) / n as f64;
    let mut acc = [0.0; 3];
    for i in 0..=n {
        let r = a + hstep * i as f64;
        let wgt = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let x = r * psi(r).cos();
        let h = r * psi(r).sin();
        let dxdr = ((r + d) * psi(r + d).cos() - (r - d) * psi(r - d).cos()) / (2.0 * d);
        let height = if h > hq { h + hq } else { 2.0 * h };
        // Moment about (x, 0) of the unit force n at (xc, yc); axial = n_x, transverse = n_y.
        let moment = (xc - x) * ny - yc * nx;
        acc[0] += wgt * moment * moment / (e * height.powi(3) * w / 12.0) * dxdr;
        acc[1] += wgt * 1.2 * ny * ny / (gs * height * w) * dxdr;
        acc[2] += wgt * nx * nx / (e * height * w) * dxdr;
    }
    (acc.map(|v| v * hstep / 3.0), nx)
}

/// The ring tooth integrals against [`polar_simpson`]: agreement to 1e-7 relative (the Simpson
/// and difference error).
#[test]
fn ring_tooth_integrals_match_an_independent_construction() {
    let p = ring_pair(1e-3, 40, 80, 0.0, 0.0, 0.8);
    let g = &p.gear;
    let s = 0.5 * (p.s_a + p.s_e);
    let (simpson, nx) = polar_simpson(&p, s, f64::INFINITY, 20_000);
    let alpha1 = p.force_angle(Side::Gear, s);
    let c = tooth_beam_compliance(
        g,
        alpha1,
        g.youngs_modulus,
        p.face_width,
        &AdaptiveGaussKronrod::default(),
    );
    for (name, got, want) in [
        ("bending", c.bending, simpson[0]),
        ("shear", c.shear, simpson[1]),
        ("axial", c.axial, simpson[2]),
    ] {
        assert!((got / want - 1.0).abs() < 1e-7, "{name}: {got} vs {want}");
    }
    // The force angle is the angle of that normal to the centre line's normal, and it
    // compresses the tooth toward the rim (n_x > 0).
    assert!(
        nx > 0.0 && (nx.asin() - alpha1).abs() < 1e-6,
        "{nx} vs {alpha1}"
    );
}

/// Contact outside the path on a ring (docs/model.md §24.4): the tip-corner gaps against an
/// independent construction from the tooth-thickness polar form (as for the external pair in
/// tests/fe_reference.rs): at the pitch point the pinion tooth's centre line is at ψ_p(r_w1)
/// about O1 and the ring's at −ψ_r(r_w2) about O2 = (−a, 0) (its flank through P on its
/// counter-clockwise side, half angle ψ_r(r) = α2 + inv α_r); a pair that would be at s_v is
/// turned clockwise by Δ = (s_v − s_P)/R_bp (the ring by Δ z_p/z_g, the same way). The gap is the
/// pinion advance, found by bisection, that puts the corner on the mating flank, × R_bp.
#[test]
fn ring_corner_gaps_agree_with_an_independent_construction() {
    use gearmesh::ContactZone;
    let a = Analysis::from_toml(&ring_toml("extended_contact = true\n", "")).unwrap();
    let prepared = a.prepare();
    let p = a.pair();
    let (z1, z2) = (f64::from(p.pinion.teeth), f64::from(p.gear.teeth));
    let (rb1, rb2) = (p.pinion.base_radius, p.gear.base_radius);
    let (ra1, ra2) = (p.pinion.tip_radius, p.gear.tip_radius);
    let aw = p.working_pressure_angle;
    let (rw1, rw2) = (rb1 / aw.cos(), rb2 / aw.cos());
    let s_p = rb1 * aw.tan();
    let o2 = [-p.center_distance, 0.0];
    let psi_p = |r: f64| p.pinion.alpha2 - inv((rb1 / r).acos());
    let psi_r = |r: f64| p.gear.alpha2 + inv((rb2 / r).acos());
    let polar = |q: [f64; 2], o: [f64; 2]| (q[1] - o[1]).atan2(q[0] - o[0]);
    let pinion_line = |s_v: f64| psi_p(rw1) - (s_v - s_p) / rb1;
    let ring_line = |s_v: f64| -psi_r(rw2) - (s_v - s_p) / rb1 * z1 / z2;
    // The advance in ±0.3 rad where the corner meets the flank (a sign change there).
    let bisect = |f: &dyn Fn(f64) -> f64| {
        assert!(f(-0.3) * f(0.3) < 0.0);
        gearmesh::numerics::bisect(f, -0.3, 0.3)
    };
    let mut checked = [0, 0];
    for i in 0..90 {
        let theta_loc = (f64::from(i) + 0.5) / 90.0 * p.mesh_cycle_angle();
        let g = prepared.mesh_geometry(theta_loc);
        for pr in g.pairs.iter().filter(|pr| pr.zone != ContactZone::OnPath) {
            let s_v = pr.s;
            let want = if pr.zone == ContactZone::BeforeEntry {
                // The ring's tip corner, fixed; the pinion's driving flank turned by −δ.
                let phi = ring_line(s_v) + psi_r(ra2);
                let c = [o2[0] + ra2 * phi.cos(), o2[1] + ra2 * phi.sin()];
                let rc = c[0].hypot(c[1]);
                let f = |d: f64| pinion_line(s_v) - d - psi_p(rc) - polar(c, [0.0; 2]);
                rb1 * bisect(&f)
            } else {
                // The pinion's tip corner turned by −δ against the ring's flank, fixed.
                let f = |d: f64| {
                    let phi = pinion_line(s_v) - d - psi_p(ra1);
                    let q = [ra1 * phi.cos(), ra1 * phi.sin()];
                    let r = (q[0] - o2[0]).hypot(q[1] - o2[1]);
                    polar(q, o2) - (ring_line(s_v) + psi_r(r))
                };
                rb1 * bisect(&f)
            };
            assert!(
                (pr.corner_gap - want).abs() < 1e-12,
                "{:?} at s_v = {s_v}: {} vs {want}",
                pr.zone,
                pr.corner_gap
            );
            checked[usize::from(pr.zone == ContactZone::AfterExit)] += 1;
        }
    }
    assert!(checked[0] > 10 && checked[1] > 10, "{checked:?}");
}

/// With contact outside the path a ring's K_mesh is continuous where a pair enters and leaves
/// the path (the path-only model steps there), and without load nothing outside the path closes.
#[test]
fn ring_contact_outside_the_path_is_continuous() {
    let with = Analysis::from_toml(&ring_toml("extended_contact = true\n", "")).unwrap();
    let prepared = with.prepare();
    let dev = gearmesh::PreparedDeviations::new(with.pair(), with.deviations());
    let f = with.force();
    let cycle = with.pair().mesh_cycle_angle();
    let k = |t: f64| prepared.evaluate(t, &dev, f).unwrap().k_mesh;
    // Entry at θ_loc = 0 ≡ the cycle's end; exit where the oldest pair reaches s_E.
    let exit = (with.pair().s_e - with.pair().s_a - with.pair().base_pitch)
        / with.pair().pinion.base_radius;
    for t in [exit, cycle] {
        let (before, after) = (k(t - 1e-7 * cycle), k((t + 1e-7 * cycle) % cycle));
        assert!(
            (after / before - 1.0).abs() < 1e-4,
            "at θ = {t}: {before} vs {after}"
        );
    }
    let path = Analysis::from_toml(&ring_toml("", "")).unwrap();
    let path_prep = path.prepare();
    let tiny = 1e-6;
    for i in 0..24 {
        let t = (f64::from(i) + 0.5) / 24.0 * cycle;
        let a = prepared.evaluate(t, &dev, tiny).unwrap();
        let b = path_prep.evaluate(t, &dev, tiny).unwrap();
        assert!(a
            .pairs
            .iter()
            .filter(|p| p.zone != gearmesh::ContactZone::OnPath)
            .all(|p| p.force == 0.0));
        assert!(
            (a.k_mesh / b.k_mesh - 1.0).abs() < 1e-12,
            "{} vs {}",
            a.k_mesh,
            b.k_mesh
        );
    }
}

/// The dynamic model on a ring: the default ring inertia is the steel annulus from the pitch
/// circle to the rim, J = ρπ(R_o² − R²)W (R_o² + R²)/2 (hand formula); the CLI's tests run the
/// speed sweep of the planet–ring example.
#[test]
fn ring_dynamics_uses_the_rim_annulus() {
    let text = ring_toml("", "") + "[dynamics]\nspeed_rpm = 1500.0\n";
    let spec = gearmesh::spec::parse_toml(&text).unwrap();
    let a = Analysis::try_from(&spec).unwrap();
    let cfg = spec.dynamics.as_ref().unwrap().resolve(&a).unwrap();
    let (r, ro, w) = (40e-3, 48e-3, 20e-3);
    let j = 7850.0 * PI * (ro * ro - r * r) * w * (ro * ro + r * r) / 2.0;
    assert!(
        (cfg.model.gear_inertia / j - 1.0).abs() < 1e-12,
        "{} vs {j}",
        cfg.model.gear_inertia
    );
}

/// A broken ring tooth (docs/model.md §19, §24.5): the missing part is at the ring's tip, which
/// is inside, so the remaining flank lies outside R_a + f (R_f − R_a); where the contact would be
/// nearer the tip than that the pair carries nothing, elsewhere the mesh equals the healthy one
/// exactly (the beam from the contact to the root is unchanged).
#[test]
fn a_broken_ring_tooth_loses_the_contacts_near_its_tip() {
    let faulty = Analysis::from_toml(&ring_toml(
        "",
        "[gear.broken_tooth]\ntooth = 1\nfraction = 0.3\n",
    ))
    .unwrap();
    let healthy = Analysis::from_toml(&ring_toml("", "")).unwrap();
    let g = &faulty.pair().gear;
    let remaining = g.tip_radius + 0.3 * (g.root_radius - g.tip_radius);
    let (rf, rh) = (faulty.run().unwrap(), healthy.run().unwrap());
    let (mut dropped, mut same) = (0, 0);
    for (f, h) in rf.points.iter().zip(&rh.points) {
        let broken = f
            .result
            .pairs
            .iter()
            .find(|p| p.gear_tooth == 1 && p.mesh_index == 0);
        match broken {
            Some(p) if faulty.pair().radius_at(Side::Gear, p.s) < remaining => {
                assert_eq!(p.force, 0.0, "θ = {}", f.theta);
                dropped += 1;
            }
            _ => {
                assert_eq!(f.result.k_mesh, h.result.k_mesh, "θ = {}", f.theta);
                same += 1;
            }
        }
    }
    assert!(
        dropped > 10 && same > 10,
        "{dropped} dropped, {same} unchanged"
    );
}

/// A root crack on the ring tooth (docs/model.md §19, §24.5): the cracked-section integrals
/// against the independent construction [`polar_simpson`] with the section of half thickness
/// h > h_q reduced to h + h_q; a crack of depth 0 is the healthy tooth; the compliance is
/// continuous as the crack tip crosses the centre line and grows with the depth.
#[test]
fn ring_crack_integrals_match_an_independent_construction() {
    use gearmesh::stiffness::crack::{crack_tip_offset, cracked_beam_compliance};
    let p = ring_pair(1e-3, 40, 80, 0.0, 0.0, 0.8);
    let g = &p.gear;
    let (e, w) = (g.youngs_modulus, p.face_width);
    let s = 0.5 * (p.s_a + p.s_e);
    let alpha1 = p.force_angle(Side::Gear, s);
    let rule = AdaptiveGaussKronrod::default();
    let simpson = |hq: f64| polar_simpson(&p, s, hq, 40_000).0;
    let angle = 45f64.to_radians();
    let healthy = tooth_beam_compliance(g, alpha1, e, w, &rule);
    let none = cracked_beam_compliance(g, alpha1, e, w, crack_tip_offset(g, 0.0, angle), &rule);
    assert!((none.total() / healthy.total() - 1.0).abs() < 1e-12);
    let mut last = healthy.total();
    for depth in [0.3e-3, 0.8e-3, 1.5e-3, 2.2e-3] {
        let hq = crack_tip_offset(g, depth, angle);
        let c = cracked_beam_compliance(g, alpha1, e, w, hq, &rule);
        let want = simpson(hq);
        for (name, got, want) in [
            ("bending", c.bending, want[0]),
            ("shear", c.shear, want[1]),
            ("axial", c.axial, want[2]),
        ] {
            // The kink at h = h_q costs Simpson accuracy: 1e-6.
            assert!(
                (got / want - 1.0).abs() < 1e-6,
                "q = {depth}: {name} {got} vs {want}"
            );
        }
        assert!(c.total() > last, "q = {depth}");
        last = c.total();
    }
    // Across the centre line (h_q = 0) the compliance is continuous.
    let q0 = gearmesh::stiffness::crack::centre_line_crack_depth(g, angle);
    let below = cracked_beam_compliance(
        g,
        alpha1,
        e,
        w,
        crack_tip_offset(g, q0 * (1.0 - 1e-9), angle),
        &rule,
    );
    let above = cracked_beam_compliance(
        g,
        alpha1,
        e,
        w,
        crack_tip_offset(g, q0 * (1.0 + 1e-9), angle),
        &rule,
    );
    assert!((above.total() / below.total() - 1.0).abs() < 1e-6);
}

/// A cracked ring tooth through the engine: the stiffness drop while it is in mesh grows with
/// the crack depth, and a pass of a healthy tooth is unchanged.
#[test]
fn a_cracked_ring_tooth_drops_the_mesh_stiffness() {
    let k_mean = |crack: &str| {
        let a = Analysis::from_toml(&ring_toml("", crack)).unwrap();
        a.run().unwrap().summary.k_mesh_mean_n_per_m
    };
    let healthy = k_mean("");
    let mut last = healthy;
    for depth in ["0.2", "0.5", "1.0"] {
        let k = k_mean(&format!("[gear.crack]\ntooth = 1\ndepth_mm = {depth}\n"));
        assert!(k < last, "depth {depth}: {k} ≥ {last}");
        last = k;
    }
    // Tooth 2 does not mesh in the first mesh cycle: the run is the healthy one.
    let other = k_mean("[gear.crack]\ntooth = 2\ndepth_mm = 1.0\n");
    assert_eq!(other, healthy);
}
