//! The warm path's fast power (issue 11, speed): the equilibrium solved with the engine's
//! contact law, whose F^0.9 is `numerics::power::pow_09` (tables and a short series), equals the
//! one solved with a law evaluating `powf` to 1e-12 relative — forces, δ_LSTE and the contact
//! deflections — on random problems of one, two and three contacts (linear compliances, coupling,
//! deviations that open contacts or not, forces from 1 N to 100 kN).

use gearmesh::solver::Problem;
use gearmesh::stiffness::hertz::{ContactLaw, Law, PowerLaw};

/// The reference law: δ = C_h F^0.9 by `powf`, its slope and inverse likewise.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PowfLaw {
    c_h: f64,
}

impl ContactLaw for PowfLaw {
    fn deflection(&self, force: f64) -> f64 {
        self.c_h * force.max(0.0).powf(0.9)
    }
    fn slope(&self, force: f64) -> f64 {
        0.9 * self.c_h * force.powf(-0.1)
    }
    fn force(&self, z: f64) -> (f64, f64) {
        let a = z.abs() / self.c_h;
        if a == 0.0 {
            return (0.0, 0.0);
        }
        let f = a.powf(1.0 / 0.9);
        (f.copysign(z), f / (0.9 * a * self.c_h))
    }
}

struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-12 * scale
}

#[test]
fn fast_power_law_equals_powf_law_on_random_problems() {
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let mut converged_two = 0;
    for case in 0..20_000 {
        let n = 1 + case % 3;
        let force = 10f64.powf(rng.uniform(0.0, 5.0));
        // Table 1 scale: C_h ≈ 1e-9 … 1e-8 m/N^0.9, tooth compliances ≈ 1e-11 … 1e-10 m/N.
        let c_h = 10f64.powf(rng.uniform(-9.3, -8.0));
        let compliance: Vec<f64> = (0..n).map(|_| rng.uniform(1e-11, 1e-10)).collect();
        let mut coupling = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                if i != j {
                    coupling[i * n + j] = rng.uniform(0.0, 0.2) * compliance[i].min(compliance[j]);
                }
            }
        }
        // Deviations up to a few times the deflection under the whole load.
        let reach = force * 1e-10 + c_h * force.powf(0.9);
        let deviation: Vec<f64> = (0..n).map(|_| rng.uniform(0.0, 1.5) * reach).collect();
        let fast = vec![Law::Power(PowerLaw::with_exponent(c_h, 0.9)); n];
        let reference = vec![PowfLaw { c_h }; n];
        let a = Problem {
            compliance: &compliance,
            coupling: &coupling,
            deviation: &deviation,
            laws: &fast,
            force,
            structure: None,
        }
        .solve()
        .unwrap();
        let b = Problem {
            compliance: &compliance,
            coupling: &coupling,
            deviation: &deviation,
            laws: &reference,
            force,
            structure: None,
        }
        .solve()
        .unwrap();
        assert_eq!(a.loaded, b.loaded, "case {case}");
        assert_eq!(a.stop, b.stop, "case {case}");
        converged_two += usize::from(a.stop == gearmesh::solver::StopReason::TwoContactsConverged);
        assert!(
            close(a.lste, b.lste, b.lste.abs()),
            "case {case}: {} vs {}",
            a.lste,
            b.lste
        );
        for i in 0..n {
            assert!(
                close(a.forces[i], b.forces[i], force),
                "case {case}, contact {i}"
            );
            let h = reference[i].deflection(b.forces[i]);
            assert!(
                close(a.deflections[i], h, reach),
                "case {case}, contact {i}"
            );
            assert!(close(a.deflections[i], b.deflections[i], reach));
        }
    }
    // The two-contact Newton solve was exercised, not only closed forms.
    assert!(converged_two > 2000, "{converged_two}");
}
