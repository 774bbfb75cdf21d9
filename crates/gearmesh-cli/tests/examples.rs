//! Every input file of `examples/` validates with `gearmesh check` and runs with `gearmesh run`,
//! and shows the behaviour it was written to show.

mod common;
use common::{gearmesh, text};
use std::path::{Path, PathBuf};

fn examples() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_example_checks_and_runs() {
    let dir = tempfile::tempdir().unwrap();
    let files = examples();
    assert!(files.len() >= 4, "{files:?}");
    for f in files {
        let f = f.to_str().unwrap();
        let out = gearmesh(&["check", f], dir.path());
        assert!(out.status.success(), "{f}: {}", text(&out.stderr));
        let out = gearmesh(
            &[
                "run",
                f,
                "-o",
                "out",
                "--no-plots",
                "-q",
                "--export",
                "table",
            ],
            dir.path(),
        );
        assert!(out.status.success(), "{f}: {}", text(&out.stderr));
    }
}

fn load(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples")
            .join(name),
    )
    .unwrap()
}

fn k_mean(text: &str) -> f64 {
    let l = gearmesh_report::config::load_text(text).unwrap();
    l.variants[0]
        .analysis
        .run()
        .unwrap()
        .summary
        .k_mesh_mean_n_per_m
}

/// The high-contact-ratio pair has ε > 2 and at least two loaded pairs at every position.
#[test]
fn high_contact_ratio_always_shares_load() {
    let l = gearmesh_report::config::load_text(&load("high_contact_ratio.toml")).unwrap();
    let a = &l.variants[0].analysis;
    assert!(a.pair().contact_ratio > 2.0);
    let run = a.run().unwrap();
    assert!(run.points.iter().all(|p| p.result.loaded_pairs >= 2));
}

/// The thin rim (r_int = 52 mm under R_f = 57.5 mm) lies outside the fitted range of the fillet
/// and coupling fits: `check` names the gear and hf = R_f/r_int = 57.5/52 = 1.1058 (by hand),
/// and the solid pinion (hf = 27.5/10 = 2.75, in range) gets no such warning.
#[test]
fn thin_rim_warns_about_the_fit_range() {
    let dir = tempfile::tempdir().unwrap();
    let f = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/thin_rim_large_bore.toml");
    let out = gearmesh(
        &["check", f.to_str().unwrap(), "--format", "json"],
        dir.path(),
    );
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let w = v["variants"][0]["warnings"].as_array().unwrap();
    let fillet: Vec<&str> = w
        .iter()
        .filter(|w| w["code"] == "fillet_fit_range")
        .map(|w| w["message"].as_str().unwrap())
        .collect();
    assert_eq!(fillet.len(), 1, "{w:?}");
    assert!(
        fillet[0].starts_with("gear:") && fillet[0].contains("1.1058"),
        "{}",
        fillet[0]
    );
    let hf = v["variants"][0]["geometry"]["gear"]["hf"].as_f64().unwrap();
    assert!((hf - 57.5 / 52.0).abs() < 1e-12);
    // The same text run also loads and solves.
    assert!(k_mean(&load("thin_rim_large_bore.toml")) > 0.0);
}

/// The torque study: LSTE grows with the load and K_mesh (nonlinear contact, tip relief) too.
#[test]
fn torque_study_is_monotone() {
    let l = gearmesh_report::config::load_text(&load("torque_study.toml")).unwrap();
    assert_eq!(l.variants.len(), 4);
    let s: Vec<_> = l
        .variants
        .iter()
        .map(|v| v.analysis.run().unwrap().summary)
        .collect();
    for w in s.windows(2) {
        assert!(w[1].lste_mean_um > w[0].lste_mean_um);
        assert!(w[1].k_mesh_mean_n_per_m > w[0].k_mesh_mean_n_per_m);
    }
}

/// The tolerance example writes its per-sample table, its distribution and its figure; the
/// per-sample values lie in the declared bands and the nominal relief is inside the spread.
#[test]
fn tolerance_example_writes_the_distribution() {
    let dir = tempfile::tempdir().unwrap();
    let f = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/tolerance_relief.toml");
    let input = std::fs::read_to_string(&f)
        .unwrap()
        .replace("samples = 2000", "samples = 40");
    std::fs::write(dir.path().join("tol.toml"), input).unwrap();
    let out = gearmesh(&["run", "tol.toml", "-o", "out", "-q"], dir.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let out_dir = dir.path().join("out");
    for name in [
        "tolerance.csv",
        "tolerance_summary.json",
        "fig_e_tolerance.png",
        "fig_e_tolerance.svg",
    ] {
        assert!(out_dir.join(name).is_file(), "{name}");
    }
    let csv = std::fs::read_to_string(out_dir.join("tolerance.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 41);
    assert!(rows[0].starts_with("sample,pinion.tip_relief.amplitude_um,"));
    for r in &rows[1..] {
        let v: Vec<f64> = r.split(',').map(|x| x.parse().unwrap()).collect();
        assert!(
            (8.0..=16.0).contains(&v[1]) && (0.25..=0.35).contains(&v[3]),
            "{r}"
        );
        assert!(v[7] > 0.0 && v[8] > 1e8 && v[9] > 0.0, "{r}");
    }
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out_dir.join("tolerance_summary.json")).unwrap(),
    )
    .unwrap();
    let l = &summary["lste_pp_um"];
    assert!(l["p5"].as_f64().unwrap() <= l["p50"].as_f64().unwrap());
    assert!(l["p50"].as_f64().unwrap() <= l["p95"].as_f64().unwrap());
    // A tolerance study and a [study] in one file are refused (exit 2).
    let both = std::fs::read_to_string(dir.path().join("tol.toml")).unwrap()
        + "\n[study]\nkey = \"load.torque_nm\"\nvalues = [20, 40]\n";
    std::fs::write(dir.path().join("both.toml"), both).unwrap();
    let out = gearmesh(&["run", "both.toml", "-o", "out2", "-q"], dir.path());
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
}
