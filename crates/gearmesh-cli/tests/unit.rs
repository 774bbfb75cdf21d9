//! Gear units end to end (docs/input.md §7): `gearmesh import --unit` writes `unit.toml`
//! referencing the stage files; `gearmesh run unit.toml` writes one sub-folder per stage, each
//! what a single-pair run of the same stage file writes, and a unit summary whose numbers are
//! those single runs'; the hand-calculated example; a bad stage exits 2 naming the stage.

mod common;
use common::{entries, gearmesh, text};
use std::path::{Path, PathBuf};

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Relative tolerance between a stage of the unit and the single run of its file: the file
/// holds the carried torque to 12 significant digits, the unit the full f64 value, so the two
/// runs differ by one part in 10¹² of the load.
const SAME_RUN: f64 = 1e-9;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= SAME_RUN * b.abs().max(1e-300)
}

#[test]
fn an_imported_unit_runs_and_each_stage_equals_its_single_run() {
    let dir = tempfile::tempdir().unwrap();
    let rexs = repo("examples/two_stage_unit.rexs");
    let out = gearmesh(
        &["import", rexs.to_str().unwrap(), "--unit", "-o", "imp"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("the unit as one input: unit.toml"));
    let imp = dir.path().join("imp");
    assert_eq!(
        entries(&imp),
        [
            ".gearmesh-manifest.json",
            "import_notes.txt",
            "stage1_rexs10.toml",
            "stage2_rexs20.toml",
            "unit.toml"
        ]
    );
    let unit_toml = std::fs::read_to_string(imp.join("unit.toml")).unwrap();
    assert!(unit_toml.contains("input_torque_nm = 85.0"), "{unit_toml}");
    assert!(
        unit_toml.contains("input_speed_rpm = 1450.0"),
        "{unit_toml}"
    );
    assert!(
        unit_toml.contains("input = \"stage2_rexs20.toml\""),
        "{unit_toml}"
    );
    let check = gearmesh(&["check", "imp/unit.toml"], dir.path());
    assert_eq!(check.status.code(), Some(0), "{}", text(&check.stderr));
    let run = |args: &[&str]| {
        let o = gearmesh(args, dir.path());
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o.stderr));
        o
    };
    let o = run(&["run", "imp/unit.toml", "-o", "u", "--no-plots"]);
    assert!(
        text(&o.stdout).contains("unit of 2 stage(s)"),
        "{}",
        text(&o.stdout)
    );
    let u = dir.path().join("u");
    assert_eq!(
        entries(&u),
        [
            ".gearmesh-manifest.json",
            "stage1",
            "stage2",
            "unit_summary.csv",
            "unit_summary.json"
        ]
    );
    let summary = json(&u.join("unit_summary.json"));
    for (k, file) in [(1, "stage1_rexs10.toml"), (2, "stage2_rexs20.toml")] {
        let single = format!("s{k}");
        run(&["run", &format!("imp/{file}"), "-o", &single, "--no-plots"]);
        let mut stage = entries(&u.join(format!("stage{k}")));
        stage.retain(|n| n != ".gearmesh-subfolder");
        let mut alone = entries(&dir.path().join(&single));
        alone.retain(|n| n != ".gearmesh-manifest.json");
        assert_eq!(stage, alone, "stage {k}: the files of a single-pair run");
        let a = json(&dir.path().join(&single).join("summary.json"));
        let b = json(&u.join(format!("stage{k}/summary.json")));
        let row = &summary["stages"][k - 1];
        for key in [
            "k_mesh_mean_n_per_m",
            "lste_pp_um",
            "contact_ratio",
            "k_h_beta_max",
        ] {
            let (x, y) = (a[key].as_f64().unwrap(), b[key].as_f64().unwrap());
            assert!(close(x, y), "stage {k} {key}: single {x}, unit {y}");
            let r = row[key].as_f64().unwrap();
            assert!(close(x, r), "stage {k} {key}: single {x}, unit summary {r}");
        }
    }
    // The torques through the ratio: 85 N·m × 43/19 on stage 2, f_z1 = 19 · 1450/60.
    let s2 = &summary["stages"][1];
    assert!(close(
        s2["pinion_torque_nm"].as_f64().unwrap(),
        85.0 * 43.0 / 19.0
    ));
    let fz1 = summary["stages"][0]["mesh_frequency_hz"].as_f64().unwrap();
    assert!(close(fz1, 19.0 * 1450.0 / 60.0), "{fz1}");
    // Without [dynamics] K_v is absent, never invented.
    assert!(s2["iso_kv"].is_null());
    let csv = std::fs::read_to_string(u.join("unit_summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    assert!(csv.lines().all(|l| !l.contains("NaN")), "{csv}");
    // Run again: the unit folder is replaced as a whole.
    run(&[
        "run",
        "imp/unit.toml",
        "-o",
        "u",
        "--no-plots",
        "--no-components",
    ]);
    assert!(!u.join("stage1/components.csv").exists());
}

#[test]
fn the_example_unit_matches_the_hand_calculation() {
    let dir = tempfile::tempdir().unwrap();
    let ex = repo("examples/two_stage_unit.toml");
    let o = gearmesh(
        &["run", ex.to_str().unwrap(), "-o", "u", "--no-plots", "-q"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let s = json(&dir.path().join("u/unit_summary.json"));
    let st = &s["stages"];
    // By hand: u1 = 40/20 = 2 → stage 2 at 200 N·m and 1500 rpm; f_z = 20·3000/60 = 1000 Hz
    // and 17·1500/60 = 425 Hz; output 200 · 51/17 = 600 N·m at 500 rpm.
    let f = |v: &serde_json::Value| v.as_f64().unwrap();
    assert!(close(f(&st[1]["pinion_torque_nm"]), 200.0));
    assert!(close(f(&st[1]["pinion_speed_rpm"]), 1500.0));
    assert!(close(f(&st[0]["mesh_frequency_hz"]), 1000.0));
    assert!(close(f(&st[1]["mesh_frequency_hz"]), 425.0));
    assert!(close(f(&s["unit"]["output_torque_nm"]), 600.0));
    assert!(close(f(&s["unit"]["output_speed_rpm"]), 500.0));
    // [dynamics] ran per stage at its own speed: K_v present, dynamics.csv in each sub-folder.
    for k in 0..2 {
        assert!(f(&st[k]["iso_kv"]) >= 1.0, "{}", st[k]);
        assert!(dir
            .path()
            .join(format!("u/stage{}/dynamics.csv", k + 1))
            .is_file());
    }
    let stage2 = json(&dir.path().join("u/stage2/summary.json"));
    assert!(close(f(&stage2["dynamics"]["history_speed_rpm"]), 1500.0));
}

#[test]
fn a_bad_stage_exits_2_naming_it_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("unit.toml"),
        "[unit]\ninput_torque_nm = 100.0\n[[stage]]\ninput = \"pair.toml\"\n[[stage]]\ninput = \"missing.toml\"\n",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("pair.toml"),
        "[pair]\nmodule_mm = 2.0\nface_width_mm = 20.0\n[pinion]\nteeth = 5\nbore_radius_mm = 8.0\n[gear]\nteeth = 40\nbore_radius_mm = 15.0\n",
    )
    .unwrap();
    let o = gearmesh(&["run", "unit.toml", "-o", "u"], dir.path());
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o.stderr);
    assert!(err.contains("stage[1].pinion.teeth = 5"), "{err}");
    assert!(err.contains("(in pair.toml)"), "{err}");
    assert!(
        err.contains("stage[2].input = \"missing.toml\": cannot read input file: no such file"),
        "{err}"
    );
    assert!(!dir.path().join("u").exists());
}
