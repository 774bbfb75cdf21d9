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
    let l = gearmesh_cli::config::load_text(text).unwrap();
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
    let l = gearmesh_cli::config::load_text(&load("high_contact_ratio.toml")).unwrap();
    let a = &l.variants[0].analysis;
    assert!(a.pair.contact_ratio > 2.0);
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
    let l = gearmesh_cli::config::load_text(&load("torque_study.toml")).unwrap();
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
