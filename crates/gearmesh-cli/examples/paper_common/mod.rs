//! The paper's case studies (examples/paper/*.toml) as numbers: shared by the validation report
//! (`cargo run --release -p gearmesh-cli --example validation_report`) and the CI test
//! `tests/paper.rs`, so the report and the test assert the same quantities.
//!
//! Every run goes through the CLI library (`config::load_text` → `runner::solve`, the code path
//! of `gearmesh run`); alternative readings are the same files with keys edited in the TOML table.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use gearmesh::Summary;
use gearmesh_report::config::{self, Loaded};
use gearmesh_report::runner;

/// The folder of the paper examples.
pub fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/paper")
}

/// The example files, sorted.
pub fn example_files() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(examples_dir())
        .expect("examples/paper exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

/// A key edit: dotted key and TOML value.
pub type Edit<'a> = (&'a str, toml::Value);

/// Float TOML value.
pub fn f(x: f64) -> toml::Value {
    toml::Value::Float(x)
}

/// String TOML value.
pub fn s(x: &str) -> toml::Value {
    toml::Value::String(x.into())
}

/// Loads example `name` (file stem) with `edits` applied to the file's keys (a study still
/// overrides its own keys), optionally without its study and with another sweep resolution.
pub fn load_with(name: &str, edits: &[Edit], drop_study: bool, ppc: Option<usize>) -> Loaded {
    let path = examples_dir().join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).expect("example readable");
    let mut table: toml::Table = toml::from_str(&text).expect("example is TOML");
    if drop_study {
        table.remove("study");
    }
    for (k, v) in edits {
        config::set_path(&mut table, k, v.clone()).expect("edit applies");
    }
    if let Some(n) = ppc {
        config::set_path(
            &mut table,
            "sweep.positions_per_cycle",
            toml::Value::Integer(n as i64),
        )
        .expect("edit applies");
    }
    let text = toml::to_string(&table).expect("serialises");
    config::load_text(&text).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// One solved variant: its study value, summary and per-position K_mesh and loaded pairs.
#[derive(Debug, Clone)]
pub struct Run {
    /// Study value as TOML text ("" without a study).
    pub value: String,
    /// The engine's summary.
    pub summary: Summary,
    /// K_mesh per position (N/m).
    pub k: Vec<f64>,
    /// Loaded pairs per position.
    pub loaded: Vec<usize>,
}

/// Solves every variant of `loaded`.
pub fn solve(loaded: &Loaded) -> Vec<Run> {
    loaded
        .variants
        .iter()
        .map(|v| {
            let (mut k, mut loaded) = (Vec::new(), Vec::new());
            let r = runner::solve(v, &mut (), |p| {
                k.push(p.result.k_mesh);
                loaded.push(p.result.loaded_pairs);
                Ok(())
            })
            .expect("solves");
            Run {
                value: v.value_text(),
                summary: r.summary,
                k,
                loaded,
            }
        })
        .collect()
}

/// Solves example `name` with edits (see [`load_with`]).
pub fn run(name: &str, edits: &[Edit], drop_study: bool, ppc: Option<usize>) -> Vec<Run> {
    solve(&load_with(name, edits, drop_study, ppc))
}

/// Percent by which `a` exceeds `b`.
pub fn pct(a: f64, b: f64) -> f64 {
    100.0 * (a / b - 1.0)
}

/// The method names of Fig. 12, in order.
pub const METHODS: [&str; 4] = [
    "fig12_method1_chen_shao_2011",
    "fig12_method2_chen_shao_2013",
    "fig12_method3_xie_2018",
    "fig12_method4_chen_2020",
];

/// Overestimation of the double-tooth stiffness without coupling (%): (mean over the
/// double-tooth positions, maximum) of K_mesh, coupling off vs on, for the methods without
/// relief (1 vs 3) and with relief (2 vs 4), each with `edits`.
#[derive(Debug, Clone, Copy)]
pub struct CouplingEffect {
    /// Mean double-tooth K_mesh, no relief, method 1 over method 3 (%).
    pub multi_mean_pct: f64,
    /// Maximum K_mesh, no relief (%).
    pub max_pct: f64,
    /// Mean double-tooth K_mesh, with relief, method 2 over method 4 (%).
    pub relief_multi_mean_pct: f64,
    /// Maximum K_mesh, with relief (%).
    pub relief_max_pct: f64,
}

/// See [`CouplingEffect`].
pub fn coupling_effect(edits: &[Edit], ppc: Option<usize>) -> CouplingEffect {
    let m: Vec<Summary> = METHODS
        .iter()
        .map(|n| run(n, edits, true, ppc).remove(0).summary)
        .collect();
    let multi = |s: &Summary| s.k_mesh_multi_mean_n_per_m.unwrap_or(f64::NAN);
    CouplingEffect {
        multi_mean_pct: pct(multi(&m[0]), multi(&m[2])),
        max_pct: pct(m[0].k_mesh_max_n_per_m, m[2].k_mesh_max_n_per_m),
        relief_multi_mean_pct: pct(multi(&m[1]), multi(&m[3])),
        relief_max_pct: pct(m[1].k_mesh_max_n_per_m, m[3].k_mesh_max_n_per_m),
    }
}

/// Mean K_mesh of linear over nonlinear contact (%) at `torque` (Fig. 11 file, with `edits`).
pub fn linear_over_nonlinear(torque: f64, edits: &[Edit], ppc: Option<usize>) -> f64 {
    let mut e: Vec<Edit> = edits.to_vec();
    e.push(("load.torque_nm", f(torque)));
    let r = run("fig11_contact_law", &e, false, ppc);
    assert_eq!(r[0].value, "\"nonlinear\"");
    pct(
        r[1].summary.k_mesh_mean_n_per_m,
        r[0].summary.k_mesh_mean_n_per_m,
    )
}

/// LSTE peak-to-peak (µm) against the normalised relief length Ln (La = 0.6 m Ln) at Cn = 0.6
/// (the Fig. 9 file), for `ln` values, with `measure` and further `edits`.
pub fn relief_length_scan(
    ln: &[f64],
    measure: &str,
    edits: &[Edit],
    ppc: Option<usize>,
) -> Vec<(f64, f64)> {
    ln.iter()
        .map(|&l| {
            let la = 0.6 * l;
            let mut e: Vec<Edit> = edits.to_vec();
            e.extend([
                ("pinion.tip_relief.length_mm", f(la)),
                ("gear.tip_relief.length_mm", f(la)),
                ("pinion.tip_relief.length_measure", s(measure)),
                ("gear.tip_relief.length_measure", s(measure)),
            ]);
            let r = run("fig09_relief_length", &e, true, ppc);
            (l, r[0].summary.lste_pp_um)
        })
        .collect()
}

/// Largest normalised relief length Ln (La = 0.6 m Ln) for which the pinion's relief starts at
/// or above the highest point of single-tooth contact (s_A + p_b on the LOA): longer reliefs
/// reach into the single-tooth zone, beyond what a tip relief is (Table 1 pair, equal gears).
pub fn max_tip_relief_ln(pair: &gearmesh::geometry::GearPair, measure: &str) -> f64 {
    let p = &pair.pinion;
    let s_h = pair.s_a + pair.base_pitch;
    let la = match measure {
        "radial" => p.tip_radius - (p.base_radius.powi(2) + s_h * s_h).sqrt(),
        "line_of_action" => pair.s_e - s_h,
        _ => (pair.s_e.powi(2) - s_h * s_h) / (2.0 * p.base_radius),
    };
    la / (0.6 * pair.module)
}

/// The Ln grid of the relief-length scans: `step`, 2·`step`, … up to [`max_tip_relief_ln`].
pub fn ln_grid(measure: &str, step: f64) -> Vec<f64> {
    let pair = load_with("fig09_relief_length", &[], true, Some(8)).variants[0]
        .analysis
        .pair()
        .clone();
    let max = max_tip_relief_ln(&pair, measure);
    (1..)
        .map(|i| i as f64 * step)
        .take_while(|l| *l <= max + 1e-12)
        .collect()
}

/// The Ln of the smallest LSTE peak-to-peak of a scan, refined by a parabola through the
/// smallest sample and its neighbours (the sample itself at an end of the scan).
pub fn scan_minimum(scan: &[(f64, f64)]) -> (f64, f64) {
    let (i, _) = scan
        .iter()
        .enumerate()
        .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
        .expect("non-empty scan");
    if i == 0 || i + 1 == scan.len() {
        return scan[i];
    }
    let ((x0, y0), (x1, y1), (x2, y2)) = (scan[i - 1], scan[i], scan[i + 1]);
    let d = (x0 - x1) * (x0 - x2) * (x1 - x2);
    let a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
    let b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
    if a <= 0.0 {
        return scan[i];
    }
    let xv = -b / (2.0 * a);
    let yv = y1 + (xv - x1) * (b + a * (xv + x1));
    (xv, yv)
}

/// Largest relative difference of K_mesh between the profile-error run (Fig. 13) and the same
/// case without profile error (Fig. 12 method 4), over the positions where both have exactly one
/// loaded pair; and the number of such positions.
pub fn profile_error_single_tooth(ppc: Option<usize>) -> (f64, usize) {
    let with = run("fig13_profile_error", &[], false, ppc).remove(0);
    let without = run("fig12_method4_chen_2020", &[], false, ppc).remove(0);
    let mut worst = 0.0f64;
    let mut n = 0;
    for i in 0..with.k.len() {
        if with.loaded[i] == 1 && without.loaded[i] == 1 {
            worst = worst.max((with.k[i] / without.k[i] - 1.0).abs());
            n += 1;
        }
    }
    (worst, n)
}

/// One line of a golden summary table: the study value and the summary values that matter.
pub fn summary_line(r: &Run) -> String {
    let s = &r.summary;
    let o = |x: Option<f64>| x.map_or("".into(), |v| format!("{v:.6e}"));
    format!(
        "{},{:.6e},{:.6e},{:.6e},{},{},{:.6},{:.6},{:.6},{:.6}",
        r.value,
        s.k_mesh_mean_n_per_m,
        s.k_mesh_min_n_per_m,
        s.k_mesh_max_n_per_m,
        o(s.k_mesh_single_mean_n_per_m),
        o(s.k_mesh_multi_mean_n_per_m),
        s.multi_contact_fraction,
        s.lste_mean_um,
        s.lste_pp_um,
        s.nste_pp_um
    )
}

/// Header of [`summary_line`].
pub const SUMMARY_HEADER: &str = "value,k_mesh_mean_n_per_m,k_mesh_min_n_per_m,k_mesh_max_n_per_m,k_mesh_single_mean_n_per_m,k_mesh_multi_mean_n_per_m,multi_contact_fraction,lste_mean_um,lste_pp_um,nste_pp_um";

/// K_mesh over the double-tooth positions of Fig. 12 method 3 (coupling, no relief) at `r_int`,
/// re-solved here for the two-pair equilibrium (Eq. 12–13, nonlinear contact C_h F^0.9) with the
/// coupling of Eqs. 8–9 from `table8`/`table9` (Tables A.2/A.3 or a modified copy), every other
/// compliance taken from the engine's result. Returns (largest relative difference between the
/// re-solve with the engine's tables and the engine's K_mesh — the self-check —, mean K_mesh
/// with the engine's tables, mean K_mesh with the modified tables).
pub fn resolve_with_coupling(
    r_int: f64,
    alt8: &[gearmesh::stiffness::fits::Row9; 9],
    alt9: &[gearmesh::stiffness::fits::Row9; 9],
    ppc: Option<usize>,
) -> (f64, f64, f64) {
    use gearmesh::stiffness::coupling::{
        adjacent_pair_coupling, CouplingCoefficients, CouplingRow, ToothLoad,
    };
    use gearmesh::stiffness::fits;
    let e: Vec<Edit> = vec![
        ("pinion.bore_radius_mm", f(r_int)),
        ("gear.bore_radius_mm", f(r_int)),
    ];
    let loaded = load_with("fig12_method3_xie_2018", &e, true, ppc);
    let v = &loaded.variants[0];
    let pair = v.analysis.pair();
    let force = v.analysis.force();
    let mut points = Vec::new();
    gearmesh_report::runner::solve(v, &mut (), |p| {
        points.push(p.result.clone());
        Ok(())
    })
    .expect("solves");
    let coeffs = |g: &gearmesh::geometry::Gear, t8: &[fits::Row9; 9], t9: &[fits::Row9; 9]| {
        CouplingCoefficients {
            eq8: CouplingRow::evaluate(t8, g.hf(), g.theta_f),
            eq9: CouplingRow::evaluate(t9, g.hf(), g.theta_f),
            in_fitted_range: true,
        }
    };
    let used = (
        coeffs(&pair.pinion, &fits::TABLE_A2, &fits::TABLE_A3),
        coeffs(&pair.gear, &fits::TABLE_A2, &fits::TABLE_A3),
    );
    let alt = (
        coeffs(&pair.pinion, alt8, alt9),
        coeffs(&pair.gear, alt8, alt9),
    );
    let load = |g: &gearmesh::geometry::Gear, alpha: f64| ToothLoad {
        alpha,
        u: g.base_radius / alpha.cos() - g.root_chord,
    };
    // (displacement at pair 0 per force at 1, at 1 per force at 0), pinion + gear, `opposite`.
    let coupling = |c: &(CouplingCoefficients, CouplingCoefficients), s0: f64, s1: f64| {
        let (p, g) = (&pair.pinion, &pair.gear);
        let ap = |s: f64| s / p.base_radius - p.alpha2;
        let ag = |s: f64| (pair.n1n2 - s) / g.base_radius - g.alpha2;
        let sf = |g: &gearmesh::geometry::Gear| 2.0 * g.root_radius * g.theta_f.sin();
        let cp = adjacent_pair_coupling(
            &c.0,
            load(p, ap(s0)),
            load(p, ap(s1)),
            true,
            sf(p),
            p.youngs_modulus,
            pair.face_width,
        );
        let cg = adjacent_pair_coupling(
            &c.1,
            load(g, ag(s0)),
            load(g, ag(s1)),
            false,
            sf(g),
            g.youngs_modulus,
            pair.face_width,
        );
        (cp.0 + cg.0, cp.1 + cg.1)
    };
    let (mut check, mut k_used, mut k_alt, mut n) = (0.0f64, 0.0, 0.0, 0usize);
    for r in points
        .iter()
        .filter(|r| r.loaded_pairs == 2 && r.n_pairs == 2)
    {
        let (a, b) = (&r.pairs()[0], &r.pairs()[1]);
        let c0 = a.pinion.total() + a.gear.total();
        let c1 = b.pinion.total() + b.gear.total();
        let ch = a.contact_deflection / a.force.powf(0.9);
        let solve = |k01: f64, k10: f64| {
            // δ at pair 0 minus δ at pair 1 as a function of F0, F1 = F − F0: bisection.
            let d = |f0: f64| {
                let f1 = force - f0;
                (f0 * c0 + f1 * k01 + ch * f0.powf(0.9)) - (f1 * c1 + f0 * k10 + ch * f1.powf(0.9))
            };
            let (mut lo, mut hi) = (0.0, force);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if d(mid) > 0.0 {
                    hi = mid
                } else {
                    lo = mid
                }
            }
            let f0 = 0.5 * (lo + hi);
            force / (f0 * c0 + (force - f0) * k01 + ch * f0.powf(0.9))
        };
        let (u01, u10) = coupling(&used, a.s, b.s);
        let (a01, a10) = coupling(&alt, a.s, b.s);
        let ku = solve(u01, u10);
        check = check.max((ku / r.k_mesh - 1.0).abs());
        k_used += ku;
        k_alt += solve(a01, a10);
        n += 1;
    }
    (check, k_used / n as f64, k_alt / n as f64)
}

/// Tables A.2/A.3 with the other reading of the T1/U1 C cells (−615.1/608.6, mirrored in A.3).
pub fn t1u1_other_reading() -> ([[f64; 9]; 9], [[f64; 9]; 9]) {
    use gearmesh::stiffness::fits;
    let mut alt8 = fits::TABLE_A2;
    alt8[6][2] = -615.1;
    alt8[7][2] = 608.6;
    let mut alt9 = fits::TABLE_A3;
    alt9[6][2] = 615.1;
    alt9[7][2] = -608.6;
    (alt8, alt9)
}
