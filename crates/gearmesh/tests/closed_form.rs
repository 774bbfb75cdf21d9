//! The paper's closed forms for linear contact with two loaded pairs (Eqs. 17, 19–22; docs/model.md
//! §8) against the general complementarity solver, to 1e-9 relative.
//!
//! The solver works in double precision to a scaled residual of 1e-12 (SOLVE_TOLERANCE); for
//! linear contact the Newton step is exact, so 1e-9 leaves three orders of margin for the
//! cancellation in D = 1/K1 + 1/K2 − 1/K12 − 1/K21.

use gearmesh::deviations::{Deviations, Harmonic, PreparedDeviations};
use gearmesh::geometry::Side;
use gearmesh::solver::Problem;
use gearmesh::stiffness::hertz::ContactModel;
use gearmesh::stiffness::hertz::PowerLaw;
use gearmesh::{Analysis, InputSpec};

const TOL: f64 = 1e-9;

fn close(name: &str, got: f64, want: f64) {
    let r = (got - want).abs() / want.abs();
    assert!(
        r <= TOL,
        "{name}: solver {got:.12e} vs closed form {want:.12e} (rel {r:.2e})"
    );
}

/// Eq. (17)/(19)/(20) with "1" the pair of smaller deviation.
struct ClosedForm {
    f1: f64,
    f2: f64,
    k_mesh: f64,
    lsr1: f64,
}

fn closed_form(k1: f64, k2: f64, k12: f64, k21: f64, e12: f64, f: f64) -> ClosedForm {
    let d = 1.0 / k1 + 1.0 / k2 - 1.0 / k12 - 1.0 / k21;
    let f1 = f * (1.0 / k2 - 1.0 / k12 + e12 / f) / d;
    let f2 = f * (1.0 / k1 - 1.0 / k21 - e12 / f) / d;
    let k_mesh = (k1 + k2 - k1 * k2 * (1.0 / k12 + 1.0 / k21))
        / (1.0 + k2 * e12 * (1.0 - k1 / k12) / f - k1 * k2 / (k12 * k21));
    let lsr1 = (1.0 / k2 - 1.0 / k12 + e12 / f) / d;
    ClosedForm {
        f1,
        f2,
        k_mesh,
        lsr1,
    }
}

/// The data of a two-contact problem, owned (the solver borrows it).
struct TwoPair {
    compliance: Vec<f64>,
    coupling: Vec<f64>,
    deviation: Vec<f64>,
    laws: Vec<PowerLaw>,
    force: f64,
}

impl TwoPair {
    fn problem(&self) -> Problem<'_, PowerLaw> {
        Problem {
            compliance: &self.compliance,
            coupling: &self.coupling,
            deviation: &self.deviation,
            laws: &self.laws,
            force: self.force,
            structure: None,
        }
    }

    fn solve(&self) -> Result<gearmesh::solver::Solution, gearmesh::SolveError> {
        self.problem().solve()
    }

    /// Keeps only the first `n` contacts.
    fn truncate(&mut self, n: usize) {
        let c = [
            self.coupling[0],
            self.coupling[1],
            self.coupling[2],
            self.coupling[3],
        ];
        self.compliance.truncate(n);
        self.deviation.truncate(n);
        self.laws.truncate(n);
        self.coupling = if n == 1 { vec![0.0] } else { c.to_vec() };
    }

    fn set_kappa(&mut self, c_h: f64, kappa: f64) {
        for l in &mut self.laws {
            *l = PowerLaw::with_exponent(c_h, kappa);
        }
    }
}

fn two_pair_problem(c: [f64; 2], c12: f64, c21: f64, e: [f64; 2], c_h: f64, f: f64) -> TwoPair {
    TwoPair {
        compliance: c.to_vec(),
        coupling: vec![0.0, c12, c21, 0.0],
        deviation: e.to_vec(),
        laws: vec![PowerLaw::with_exponent(c_h, 1.0); 2],
        force: f,
    }
}

#[test]
fn eq17_19_20_match_the_solver_over_a_range_of_deviations() {
    // Table-1-like magnitudes: c ~ 4e-9 m/N, coupling ~ 1.6e-9 m/N, C_h = 2.8e-10 m/N, F = 2128 N.
    let (c1, c2, ch, f) = (3.9e-9, 4.6e-9, 2.8e-10, 2128.4);
    let (c12, c21) = (1.62e-9, 1.58e-9);
    let (k1, k2) = (1.0 / (c1 + ch), 1.0 / (c2 + ch));
    for e12_um in [0.0, 0.5, 1.0, 2.0, 3.0] {
        let e12 = e12_um * 1e-6;
        let cf = closed_form(k1, k2, 1.0 / c12, 1.0 / c21, e12, f);
        let sol = two_pair_problem([c1, c2], c12, c21, [0.3e-6, 0.3e-6 + e12], ch, f)
            .solve()
            .unwrap();
        if cf.f2 >= 0.0 {
            close("F1", sol.forces[0], cf.f1);
            close("F2", sol.forces[1], cf.f2);
            close("Lsr1", sol.forces[0] / f, cf.lsr1);
            close("K_mesh", f / (sol.lste - 0.3e-6), cf.k_mesh);
        } else {
            // Beyond the validity of Eq. 17: F1 = F and K_mesh = K1.
            close("F1 = F", sol.forces[0], f);
            assert_eq!(sol.forces[1], 0.0);
            close("K_mesh = K1", f / (sol.lste - 0.3e-6), k1);
        }
    }
}

#[test]
fn eq21_22_without_coupling() {
    let (c1, c2, ch, f) = (3.0e-9, 5.0e-9, 2.8e-10, 1000.0);
    let (k1, k2) = (1.0 / (c1 + ch), 1.0 / (c2 + ch));
    for e12_um in [0.0, 0.7, 1.5] {
        let e12 = e12_um * 1e-6;
        let sol = two_pair_problem([c1, c2], 0.0, 0.0, [0.0, e12], ch, f)
            .solve()
            .unwrap();
        let k_mesh = (k1 + k2) / (1.0 + k2 * e12 / f);
        let lsr1 = k1 / (k1 + k2) * (1.0 + k2 * e12 / f);
        if lsr1 <= 1.0 {
            close("K_mesh (21)", f / sol.lste, k_mesh);
            close("Lsr1 (22)", sol.forces[0] / f, lsr1);
        } else {
            close("K_mesh = K1", f / sol.lste, k1);
        }
    }
}

#[test]
fn pair_with_larger_deviation_may_be_pair_two_or_pair_one() {
    // "1" in Eq. 17 is the pair with the smaller deviation, not pair 1 of the cycle: swap.
    let (c1, c2, ch, f) = (3.9e-9, 4.6e-9, 2.8e-10, 2128.4);
    let (c12, c21) = (1.62e-9, 1.58e-9);
    let e12 = 0.8e-6;
    // Physical pair A (index 0) has the larger deviation here.
    let sol = two_pair_problem([c2, c1], c21, c12, [e12, 0.0], ch, f)
        .solve()
        .unwrap();
    let cf = closed_form(
        1.0 / (c1 + ch),
        1.0 / (c2 + ch),
        1.0 / c12,
        1.0 / c21,
        e12,
        f,
    );
    close("F(smaller e)", sol.forces[1], cf.f1);
    close("F(larger e)", sol.forces[0], cf.f2);
    close("K_mesh", f / sol.lste, cf.k_mesh);
}

/// The whole engine (Table 1, linear contact, coupling on, tip relief and a profile error) at
/// double-contact positions against Eq. 19 built from the engine's own components.
#[test]
fn engine_double_contact_matches_eq19() {
    let mut spec = InputSpec::paper_table1();
    spec.model.contact = Some(ContactModel::Linear);
    let analysis = Analysis::try_from(&spec).unwrap();
    let prepared = analysis.prepare();
    let pair = analysis.pair();
    let devs = Deviations {
        profile_error: vec![Harmonic {
            order: 2,
            amplitude: 1.0e-6,
            phase: 0.7,
        }],
        ..Deviations::default()
    };
    let dev = PreparedDeviations::new(pair, &devs);
    let f = analysis.force();
    let c_h = prepared.contact_law().c_h;
    let mut checked = 0;
    for i in 0..40 {
        let theta = i as f64 / 40.0 * 0.6 * pair.mesh_cycle_angle();
        let r = prepared.evaluate(theta, &dev, f).unwrap();
        if r.n_pairs != 2 || r.loaded_pairs != 2 {
            continue;
        }
        let (a, b) = (&r.pairs[0], &r.pairs[1]);
        let k = |p: &gearmesh::model::PairResult| 1.0 / (p.pinion.total() + p.gear.total() + c_h);
        let cpl = prepared.adjacent_coupling(a.s, b.s);
        // C_ab: displacement at a due to a force on b.
        let c_ab = cpl.pinion_at_earlier + cpl.gear_at_earlier;
        let c_ba = cpl.pinion_at_later + cpl.gear_at_later;
        let (ea, eb) = (a.deviation(), b.deviation());
        // Order as Eq. 17 wants: "1" has the smaller deviation.
        let (k1, k2, k12, k21, e12, lo) = if ea <= eb {
            (k(a), k(b), 1.0 / c_ab, 1.0 / c_ba, eb - ea, ea)
        } else {
            (k(b), k(a), 1.0 / c_ba, 1.0 / c_ab, ea - eb, eb)
        };
        let cf = closed_form(k1, k2, k12, k21, e12, f);
        close("K_mesh vs Eq. 19", r.k_mesh, cf.k_mesh);
        close("NSTE", r.nste, lo);
        let f_small = if ea <= eb { a.force } else { b.force };
        close("F1 vs Eq. 17", f_small, cf.f1);
        checked += 1;
    }
    assert!(
        checked >= 10,
        "only {checked} double-contact positions checked"
    );
    // Sanity: the pinion component really is the pinion's.
    assert!(
        prepared
            .tooth_compliance(Side::Pinion, pair.s_a)
            .beam
            .bending
            < 1e-10
    );
}

/// The specialised one- and two-pair solvers against the general active-set Newton solver on
/// random problems (linear and nonlinear, with and without coupling, open and loaded pairs):
/// both are converged to SOLVE_TOLERANCE, so they agree to 1e-9 relative.
#[test]
fn fast_paths_equal_the_general_solver() {
    let mut x: u64 = 0x1234_5678_9abc_def1;
    let mut rnd = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut both_loaded = 0;
    let mut one_open = 0;
    for case in 0..2000 {
        let kappa = if case % 2 == 0 { 0.9 } else { 1.0 };
        let c_h = if kappa == 1.0 { 2.8e-10 } else { 1.2e-8 };
        let n = 1 + case % 2;
        let mut p = two_pair_problem(
            [2e-9 + 4e-9 * rnd(), 2e-9 + 4e-9 * rnd()],
            if case % 3 == 0 { 0.0 } else { 1.8e-9 * rnd() },
            if case % 3 == 0 { 0.0 } else { 1.8e-9 * rnd() },
            [20e-6 * rnd() - 5e-6, 20e-6 * rnd() - 5e-6],
            c_h,
            10f64.powf(1.0 + 3.5 * rnd()),
        );
        p.set_kappa(c_h, kappa);
        p.truncate(n);
        let fast = p.solve().unwrap();
        let slow = p.problem().solve_general().unwrap();
        for i in 0..n {
            assert!(
                (fast.forces[i] - slow.forces[i]).abs() <= 1e-9 * p.force,
                "case {case}: F{i}"
            );
            assert_eq!(fast.loaded[i], slow.loaded[i], "case {case}: loaded {i}");
        }
        assert!(
            (fast.lste - slow.lste).abs() <= 1e-9 * slow.lste.abs().max(1e-9),
            "case {case}: δ"
        );
        if n == 2 {
            if fast.loaded_count() == 2 {
                both_loaded += 1;
            } else {
                one_open += 1;
            }
        }
    }
    assert!(
        both_loaded > 100 && one_open > 100,
        "{both_loaded} / {one_open}"
    );
}
