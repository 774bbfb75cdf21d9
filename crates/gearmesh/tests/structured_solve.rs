//! The sliced position's solve (docs/model.md §22.3): the chord steps on the block
//! lower-triangular matrix of the tooth pairs ([`Jacobian::Frozen`], the engine's choice for a
//! sliced face) reach the same loads as Newton's method with the dense Jacobian factored at
//! every step ([`Jacobian::Exact`]), on the helical misaligned pair of issue 23 and on a lightly
//! loaded, strongly misaligned variant whose contact lines open over part of the face.

use gearmesh::solver::{Jacobian, Problem, SolverOptions};
use gearmesh::Analysis;

/// The issue-23 pair (benches/mesh.rs) with `slope` µm misalignment at `torque` N·m.
fn pair(slope: f64, torque: f64) -> String {
    format!(
        "[pair]\nmodule_mm = 2.0\nface_width_mm = 22.0\nhelix_angle_deg = 25.0\n\
         [pair.misalignment]\nslope_um = {slope}\n\
         [pinion]\nteeth = 23\nbore_radius_mm = 10.0\n[pinion.lead_crowning]\namplitude_um = 5.0\n\
         [gear]\nteeth = 41\nbore_radius_mm = 20.0\n[load]\ntorque_nm = {torque}\n"
    )
}

#[test]
fn chord_solve_equals_the_dense_newton_solve_on_a_misaligned_helical_pair() {
    for (slope, torque, some_open) in [(10.0, 200.0, false), (40.0, 20.0, true)] {
        let a = Analysis::try_from(&gearmesh::parse_toml(&pair(slope, torque)).unwrap()).unwrap();
        let p = a.prepare();
        let fast_options = *p.solver_options();
        assert_eq!(fast_options.jacobian, Jacobian::Frozen);
        let dense_options = SolverOptions {
            jacobian: Jacobian::Exact,
            ..fast_options
        };
        let pitch = 2.0 * std::f64::consts::PI / f64::from(a.pair().pinion.teeth);
        let mut opened = 0;
        for k in 0..24 {
            let g = p.mesh_geometry_dense(pitch * f64::from(k) / 24.0);
            let deviation: Vec<f64> = g.pairs.iter().map(|pr| pr.deviation()).collect();
            let problem = Problem {
                compliance: &g.compliance,
                coupling: &g.coupling,
                deviation: &deviation,
                laws: &g.laws,
                force: a.force(),
                structure: None,
            };
            let fast = problem.solve_with(&fast_options).unwrap();
            let dense = problem.solve_with(&dense_options).unwrap();
            assert_eq!(fast.loaded, dense.loaded, "position {k}");
            let top = dense.forces.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
            for (i, (f, d)) in fast.forces.iter().zip(&dense.forces).enumerate() {
                assert!(
                    (f - d).abs() <= 1e-9 * top,
                    "position {k} contact {i}: {f} vs {d}"
                );
            }
            let rel = (fast.lste - dense.lste).abs() / dense.lste.abs();
            assert!(
                rel <= 1e-9,
                "position {k}: δ {} vs {}",
                fast.lste,
                dense.lste
            );
            opened += dense.loaded.iter().filter(|&&l| !l).count();
        }
        assert_eq!(
            opened > 0,
            some_open,
            "{slope} µm, {torque} N·m: {opened} open"
        );
    }
}

/// The O(m) chain path (docs/model.md §22.4: the geometry keeps C as the tridiagonal chain
/// stiffness of each tooth's slices, C F by Thomas solves, the chord matrix factored on the
/// chains, Anderson-accelerated steps) against the dense reference (C assembled entry by entry
/// from the chains' inverses, `mesh_geometry_dense`, every residual, gap and chord matrix on
/// it) on the issue-23 pair and its strongly misaligned light-load variant. The chains' C
/// equals the assembled one to 10⁻¹² of its largest entry (rounding of two inversions). Both
/// solves stop at a scaled residual of 10⁻¹⁴ (`CHORD_MARGIN` × the tolerance); the force
/// problem's conditioning (tooth compliance against the contact law's slope, ≲ 10³) bounds
/// their difference by ~10⁻¹¹ of the largest force (measured: 1.1·10⁻¹²): 10⁻¹⁰ is asserted,
/// for the forces, δ_LSTE and the reported gaps, with the same loaded sets.
#[test]
fn chain_path_equals_the_dense_path_on_the_issue_23_pair() {
    let mut worst: f64 = 0.0;
    for (slope, torque) in [(10.0, 200.0), (40.0, 20.0)] {
        let a = Analysis::try_from(&gearmesh::parse_toml(&pair(slope, torque)).unwrap()).unwrap();
        let p = a.prepare();
        let options = *p.solver_options();
        let pitch = 2.0 * std::f64::consts::PI / f64::from(a.pair().pinion.teeth);
        let d = gearmesh::deviations::PreparedDeviations::new(a.pair(), a.deviations());
        for k in 0..24 {
            let theta = pitch * f64::from(k) / 24.0;
            let (g, reference) = (p.mesh_geometry(theta), p.mesh_geometry_dense(theta));
            let chains = g
                .structure
                .as_ref()
                .expect("a sliced, coupled face has chains");
            assert!(g.coupling.is_empty() && reference.structure.is_none());
            let m = g.len();
            assert_eq!(m, reference.len());
            let dense = chains.dense();
            let top = dense.iter().fold(0.0_f64, |t, v| t.max(v.abs()));
            for i in 0..m {
                assert!((g.compliance[i] - reference.compliance[i]).abs() <= 1e-12 * top);
                for j in 0..m {
                    let want = if i == j {
                        reference.compliance[i]
                    } else {
                        reference.coupling[i * m + j]
                    };
                    assert!(
                        (dense[i * m + j] - want).abs() <= 1e-12 * top,
                        "position {k} C[{i},{j}]: {} vs {want}",
                        dense[i * m + j]
                    );
                }
            }
            let deviation: Vec<f64> = g.pairs.iter().map(|pr| pr.deviation()).collect();
            let fast = Problem {
                compliance: &g.compliance,
                coupling: &g.coupling,
                deviation: &deviation,
                laws: &g.laws,
                force: a.force(),
                structure: Some(chains),
            }
            .solve_with(&options)
            .unwrap_or_else(|e| panic!("{slope} µm, {torque} N·m, position {k}: {e}"));
            let slow = Problem {
                compliance: &reference.compliance,
                coupling: &reference.coupling,
                deviation: &deviation,
                laws: &reference.laws,
                force: a.force(),
                structure: None,
            }
            .solve_with(&options)
            .unwrap();
            assert_eq!(fast.loaded, slow.loaded, "position {k}");
            let top = slow.forces.iter().fold(0.0_f64, |t, f| t.max(f.abs()));
            for (f, d) in fast.forces.iter().zip(&slow.forces) {
                worst = worst.max((f - d).abs() / top);
            }
            worst = worst.max((fast.lste - slow.lste).abs() / slow.lste.abs());
            // The whole position (write-back, gaps through the chains or the dense rows).
            let at = gearmesh::MeshPosition::in_first_cycle(theta);
            let (x, y) = (
                p.solve_geometry(&g, at, &d, a.force()).unwrap(),
                p.solve_geometry(&reference, at, &d, a.force()).unwrap(),
            );
            assert!((x.k_mesh - y.k_mesh).abs() <= 1e-10 * y.k_mesh);
            for (u, v) in x.pairs.iter().zip(&y.pairs) {
                assert_eq!(u.loaded, v.loaded);
                let (gu, gv) = (u.gap.unwrap(), v.gap.unwrap());
                assert!((gu - gv).abs() <= 1e-10 * y.lste.abs(), "gap {gu} vs {gv}");
            }
        }
    }
    assert!(worst <= 1e-10, "largest relative difference {worst:.3e}");
}
