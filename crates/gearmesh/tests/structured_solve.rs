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
            let g = p.mesh_geometry(pitch * f64::from(k) / 24.0);
            let deviation: Vec<f64> = g.pairs.iter().map(|pr| pr.deviation()).collect();
            let problem = Problem {
                compliance: &g.compliance,
                coupling: &g.coupling,
                deviation: &deviation,
                laws: &g.laws,
                force: a.force(),
                structure: g.structure.as_ref(),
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

/// The O(m) chain path (docs/model.md §22.4: C F by the tridiagonal chain solves, the chord
/// matrix factored on the chains, Anderson-accelerated steps) reaches the loads of the dense
/// path (the geometry's dense C in every residual, gap and chord matrix) on the issue-23 pair,
/// and its structure applies that dense C. Both stop at a scaled residual of 10⁻¹⁴
/// (`CHORD_MARGIN` × the tolerance); the force problem's conditioning (tooth compliance
/// against the contact law's slope, ≲ 10³) bounds their difference by ~10⁻¹¹ of the largest
/// force: 10⁻¹⁰ is asserted.
#[test]
fn chain_path_equals_the_dense_path_on_the_issue_23_pair() {
    let mut worst: f64 = 0.0;
    for (slope, torque) in [(10.0, 200.0), (40.0, 20.0)] {
        let a = Analysis::try_from(&gearmesh::parse_toml(&pair(slope, torque)).unwrap()).unwrap();
        let p = a.prepare();
        let options = *p.solver_options();
        let pitch = 2.0 * std::f64::consts::PI / f64::from(a.pair().pinion.teeth);
        for k in 0..24 {
            let g = p.mesh_geometry(pitch * f64::from(k) / 24.0);
            let chains = g
                .structure
                .as_ref()
                .expect("a sliced, coupled face has chains");
            let m = g.len();
            let dense = chains.dense();
            let top = dense.iter().fold(0.0_f64, |t, v| t.max(v.abs()));
            for i in 0..m {
                for j in 0..m {
                    let want = if i == j {
                        g.compliance[i]
                    } else {
                        g.coupling[i * m + j]
                    };
                    assert!(
                        (dense[i * m + j] - want).abs() <= 1e-12 * top,
                        "position {k} C[{i},{j}]: {} vs {want}",
                        dense[i * m + j]
                    );
                }
            }
            let deviation: Vec<f64> = g.pairs.iter().map(|pr| pr.deviation()).collect();
            let problem = |structure| Problem {
                compliance: &g.compliance,
                coupling: &g.coupling,
                deviation: &deviation,
                laws: &g.laws,
                force: a.force(),
                structure,
            };
            let fast = problem(Some(chains)).solve_with(&options).unwrap();
            let reference = problem(None).solve_with(&options).unwrap();
            assert_eq!(fast.loaded, reference.loaded, "position {k}");
            let top = reference.forces.iter().fold(0.0_f64, |t, f| t.max(f.abs()));
            for (f, d) in fast.forces.iter().zip(&reference.forces) {
                worst = worst.max((f - d).abs() / top);
            }
            worst = worst.max((fast.lste - reference.lste).abs() / reference.lste.abs());
        }
    }
    assert!(worst <= 1e-10, "largest relative difference {worst:.3e}");
}
