//! Planetary sets end to end (docs/input.md §8): `gearmesh check` prints the set (assembly,
//! phases), `gearmesh run` writes the contract files, a bad set file exits 2 naming every
//! problem and leaves no folder behind.

mod common;
use common::{entries, gearmesh, text};
use std::path::{Path, PathBuf};

fn example() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/planetary.toml")
}

#[test]
fn check_prints_the_assembly_and_the_phases() {
    let dir = tempfile::tempdir().unwrap();
    let out = gearmesh(&["check", example().to_str().unwrap()], dir.path());
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let t = text(&out.stdout);
    assert!(t.contains("(z_s + z_r)/N = 120/3 = 40"), "{t}");
    assert!(t.contains("sun-planet 3     0.000000"), "{t}");
    assert!(t.contains("planet 1-ring"), "{t}");
    assert!(
        t.contains("ratio 5.000000, mesh frequency 480.0000 Hz"),
        "{t}"
    );
    let out = gearmesh(
        &["check", example().to_str().unwrap(), "--format", "json"],
        dir.path(),
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["planetary"]["mesh_phases"].as_array().unwrap().len(), 6);
}

#[test]
fn run_writes_the_set_folder() {
    let dir = tempfile::tempdir().unwrap();
    let out = gearmesh(
        &["run", example().to_str().unwrap(), "-o", "out"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("K_γ = 1.3424"),
        "{}",
        text(&out.stdout)
    );
    let files = entries(&dir.path().join("out"));
    for f in [
        "net_excitation.csv",
        "modes.csv",
        "planet_loads.csv",
        "planetary_meshes.csv",
        "summary.json",
        "fig_p1_phasing.svg",
        "fig_p2_net_excitation.png",
        "fig_p3_load_sharing.svg",
    ] {
        assert!(files.iter().any(|x| x == f), "{f} not in {files:?}");
    }
    // --format json prints summary.json.
    let out = gearmesh(
        &[
            "run",
            example().to_str().unwrap(),
            "-o",
            "out",
            "--no-plots",
            "--format",
            "json",
            "-q",
        ],
        dir.path(),
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["planetary"]["load_sharing_factor"].as_f64().unwrap() > 1.3);
}

#[test]
fn a_bad_set_exits_2_with_every_problem() {
    let dir = tempfile::tempdir().unwrap();
    let bad = std::fs::read_to_string(example())
        .unwrap()
        .replace("planets = 3", "planets = 7")
        .replace("[15.0, 0.0, 0.0]", "[15.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]")
        .replace("fixed = \"ring\"", "fixed = \"case\"");
    std::fs::write(dir.path().join("bad.toml"), bad).unwrap();
    let out = gearmesh(&["run", "bad.toml", "-o", "out"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    let e = text(&out.stderr);
    assert!(e.contains("planetary.fixed"), "{e}");
    assert!(e.contains("(24 + 96)/7"), "{e}");
    assert!(e.contains("collide"), "{e}");
    assert!(!dir.path().join("out").exists());
}

/// The run-up example with `speeds` in place of its speed list.
fn runup(dir: &Path, speeds: &str) -> PathBuf {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/planetary_runup.toml"),
    )
    .unwrap();
    let start = text.find("speed_rpm = [").unwrap();
    let end = start + text[start..].find(']').unwrap() + 1;
    let path = dir.join("set.toml");
    std::fs::write(
        &path,
        format!("{}speed_rpm = {speeds}{}", &text[..start], &text[end..]),
    )
    .unwrap();
    path
}

#[test]
fn a_set_with_dynamics_writes_its_response() {
    let dir = tempfile::tempdir().unwrap();
    let set = runup(dir.path(), "[2000.0, 4500.0]");
    let out = gearmesh(&["run", set.to_str().unwrap(), "-o", "out"], dir.path());
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let t = text(&out.stdout);
    assert!(
        t.contains("dynamics: 2 speeds, largest dynamic factor"),
        "{t}"
    );
    let files = entries(&dir.path().join("out"));
    for f in [
        "planetary_dynamics.csv",
        "planetary_dynamic_meshes.csv",
        "planetary_dynamic_spectra.csv",
        "fig_p4_dynamics.png",
        "fig_p4_dynamics.svg",
    ] {
        assert!(files.iter().any(|x| x == f), "{f} not in {files:?}");
    }
    let v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap(),
    )
    .unwrap();
    let d = &v["planetary"]["dynamics"];
    assert_eq!(d["speeds_rpm"], serde_json::json!([2000.0, 4500.0]));
    // 4500 rpm: mesh order 2 (2880 Hz) meets the 2887 Hz rotational mode.
    assert_eq!(
        d["speed_of_dynamic_factor_max_rpm"],
        serde_json::json!(4500.0)
    );
    assert!(d["dynamic_factor_max"].as_f64().unwrap() > 1.5);
    let csv = std::fs::read_to_string(dir.path().join("out/planetary_dynamic_meshes.csv")).unwrap();
    // A header and 2 speeds × 6 meshes.
    assert_eq!(csv.lines().count(), 13, "{csv}");
}

#[test]
fn a_set_too_slow_for_its_modes_is_refused_before_anything_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let set = runup(dir.path(), "[0.1, 1000.0]");
    let out = gearmesh(&["run", set.to_str().unwrap(), "-o", "out"], dir.path());
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    let e = text(&out.stderr);
    assert!(
        e.contains("dynamics.speed_rpm") && e.contains("lowest speed allowed"),
        "{e}"
    );
    assert!(!dir.path().join("out").exists());
}
