//! Helical pairs from the command line (docs/model.md §22): the helical example writes a row per
//! slice contact in components.csv, the per-tooth-pair columns and face load factor in mesh.csv,
//! the contact ratios in summary.json and the contact-pattern figure.

mod common;
use common::{gearmesh, text};
use std::collections::BTreeMap;
use std::path::Path;

fn columns(csv: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = csv.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn the_helical_example_writes_slices_pairs_and_the_pattern() {
    let dir = tempfile::tempdir().unwrap();
    let example = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/helical_automotive.toml"),
    )
    .unwrap()
    .replace("positions_per_cycle = 120", "positions_per_cycle = 12");
    std::fs::write(dir.path().join("h.toml"), example).unwrap();
    let out = gearmesh(&["run", "h.toml", "-o", "out"], dir.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let o = dir.path().join("out");
    for f in ["fig_k_contact_pattern.png", "fig_k_contact_pattern.svg"] {
        assert!(o.join(f).exists(), "{f}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(o.join("summary.json")).unwrap()).unwrap();
    // ε_β = 20 sin 25°/(π 2.5) = 1.076189, ε_γ = 1.455614 + 1.076189 (crates/gearmesh/tests/helical.rs).
    assert!((summary["overlap_ratio"].as_f64().unwrap() - 1.076189).abs() < 1e-6);
    assert!((summary["total_contact_ratio"].as_f64().unwrap() - 2.531803).abs() < 1e-6);
    let force = summary["mesh_force_n"].as_f64().unwrap();

    // components.csv: one row per slice contact; the forces of a position sum to F.
    let (h, rows) = columns(&std::fs::read_to_string(o.join("components.csv")).unwrap());
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let (angle, slice, force_n, y) = (
        col("angle_deg"),
        col("slice"),
        col("force_n"),
        col("face_position_mm"),
    );
    let mut per_angle: BTreeMap<String, (usize, f64)> = BTreeMap::new();
    for r in &rows {
        let e = per_angle.entry(r[angle].clone()).or_default();
        e.0 += 1;
        e.1 += r[force_n].parse::<f64>().unwrap();
        let j: usize = r[slice].parse().unwrap();
        assert!((1..=30).contains(&j));
        // Slice centre −b/2 + (j − ½) b/n, b = 20 mm, n = 30.
        let want = -10.0 + (j as f64 - 0.5) * 20.0 / 30.0;
        assert!((r[y].parse::<f64>().unwrap() - want).abs() < 1e-9);
    }
    assert_eq!(per_angle.len(), 12);
    for (a, (n, total)) in &per_angle {
        // ε_α = 1.456 transverse pairs' worth of slices: about 1.456 × 30 ≈ 44 contacts.
        assert!((35..=55).contains(n), "{a}: {n} contacts");
        assert!(
            (total - force).abs() < 1e-6 * force,
            "{a}: {total} vs {force}"
        );
    }

    // mesh.csv: per tooth pair, the pair forces sum to F, face_load_factor ≥ 1.
    let (h, rows) = columns(&std::fs::read_to_string(o.join("mesh.csv")).unwrap());
    let flf = h.iter().position(|c| c == "face_load_factor").unwrap();
    let fk: Vec<usize> = (0..h.len())
        .filter(|&i| h[i].starts_with('f') && h[i].ends_with("_n"))
        .collect();
    assert_eq!(fk.len(), 3, "{h:?}");
    for r in &rows {
        assert!(r[flf].parse::<f64>().unwrap() >= 1.0);
        let total: f64 = fk.iter().filter_map(|&i| r[i].parse::<f64>().ok()).sum();
        assert!((total - force).abs() < 1e-6 * force);
    }
}

#[test]
fn summary_and_check_carry_the_iso_method_c_face_load_factor() {
    // The Table 1 pair misaligned by f_ma = 15 µm at 40 N·m: F_m/b = 100 N/mm,
    // c_γβ = 0.85 × 20.88173 N/(mm·µm), x = F_βy c_γβ/(F_m/b) = 2.662421 > 2, so
    // K_Hβ = √(2x) = 2.307562 (ISO 6336-1:2019 Eq. 42; hand value, docs/model.md §22.6).
    let dir = tempfile::tempdir().unwrap();
    let input = format!(
        "{}\n[pair.misalignment]\nslope_um = 15.0\n[sweep]\npositions_per_cycle = 4\n",
        common::TABLE1
    );
    std::fs::write(dir.path().join("m.toml"), input).unwrap();
    let out = gearmesh(&["run", "m.toml", "-o", "out"], dir.path());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap(),
    )
    .unwrap();
    let k = summary["iso6336"]["k_h_beta"].as_f64().unwrap();
    assert!((k - 2.307562).abs() < 1e-5, "{k}");
    assert_eq!(summary["iso6336"]["method_c_face_load"]["b2"], 1.0);
    let check = gearmesh(&["check", "m.toml"], dir.path());
    assert!(check.status.success(), "{}", text(&check.stderr));
    assert!(
        text(&check.stdout).contains("ISO 6336-1 method C: K_Hβ = 2.3076"),
        "{}",
        text(&check.stdout)
    );
}
