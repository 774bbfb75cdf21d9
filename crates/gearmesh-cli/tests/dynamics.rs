//! `gearmesh run` with `[dynamics]`: the files, the summary block against the formulas it
//! reports, ISO 6336-1 beside the model, and bad input.

mod common;
use common::{gearmesh, text, TABLE1 as PAIR};
use std::path::Path;

fn run(dir: &Path, dynamics: &str, extra: &[&str]) -> std::process::Output {
    let f = dir.join("pair.toml");
    std::fs::write(&f, format!("{PAIR}\n[dynamics]\n{dynamics}\n")).unwrap();
    let mut args = vec!["run", "pair.toml", "-o", "out", "-q"];
    args.extend_from_slice(extra);
    gearmesh(&args, dir)
}

#[test]
fn single_speed_writes_the_history_and_the_summary_block() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        dir.path(),
        "speed_rpm = 3000.0\ndamping_ratio = 0.05",
        &["--no-plots"],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let csv = std::fs::read_to_string(dir.path().join("out/dynamics.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,angle_deg,dte_um,lste_um,mesh_force_n,contact,dte_residual_um,dte_difference_um"
    );
    // One revolution of 40 mesh cycles × 360 steps.
    assert_eq!(lines.clone().count(), 40 * 360);
    assert!(lines.all(|l| l.contains(",drive,")));
    assert!(!dir.path().join("out/dynamics_sweep.csv").exists());
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap(),
    )
    .unwrap();
    let d = &s["dynamics"];
    // The mesh mode against its formula from the reported m_e and k_mean, and m_e against the
    // steel disks: J = ρπ(R² − r²)W(R² + r²)/2 with R = 20 mm, r = 6 mm, W = 20 mm.
    let (k, m) = (
        d["k_mean_n_per_m"].as_f64().unwrap(),
        d["equivalent_mass_kg"].as_f64().unwrap(),
    );
    let f_n = (k / m).sqrt() / (2.0 * std::f64::consts::PI);
    assert!((d["mesh_mode_frequency_hz"].as_f64().unwrap() / f_n - 1.0).abs() < 1e-12);
    let (r2, b2) = (0.02f64.powi(2), 0.006f64.powi(2));
    let j = 7850.0 * std::f64::consts::PI * (r2 - b2) * 0.02 * (r2 + b2) / 2.0;
    assert!((d["pinion_inertia_kg_m2"].as_f64().unwrap() / j - 1.0).abs() < 1e-12);
    let rb = 0.02 * 20f64.to_radians().cos();
    assert!((m / (j / (2.0 * rb * rb)) - 1.0).abs() < 1e-12);
    let primary = &d["resonance_speeds"][0];
    assert_eq!(primary["kind"], "primary");
    assert!((primary["speed_rpm"].as_f64().unwrap() / (60.0 * f_n / 40.0) - 1.0).abs() < 1e-12);
    // ISO's resonance speed n_E1 = 30000/(π z1) sqrt(c_γα/m_red), c_γα = 20.88 N/(mm·µm) for
    // this pair (docs/model.md §10), m_red = m_e/b per mm of face.
    let n_e1 = 30000.0 / (std::f64::consts::PI * 40.0) * (20.88173 / (m / 20.0)).sqrt();
    let iso = d["iso6336_method_b"]["resonance_speed_rpm"]
        .as_f64()
        .unwrap();
    assert!((iso / n_e1 - 1.0).abs() < 1e-5, "{iso} vs {n_e1}");
    let sp = &d["speeds"][0];
    assert_eq!(sp["steady"], true);
    assert!(sp["dynamic_factor"].as_f64().unwrap() > 1.0);
}

#[test]
fn a_speed_list_writes_one_row_per_speed_and_the_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        dir.path(),
        "speed_rpm = [2000.0, 16000.0, 30000.0]\nspectrum_speed_rpm = 15000",
        &[],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let csv = std::fs::read_to_string(dir.path().join("out/dynamics_sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(
        rows[0],
        "speed_rpm,mesh_frequency_hz,dynamic_factor,iso_kv,dte_mean_um,dte_pp_um,dte_rms_um,contact_loss_fraction,back_side_fraction,force_min_n,steady,response_periods,fm0,fm4,na4,dte_residual_rms_um,dte_difference_rms_um,sideband_level_pinion,sideband_level_gear"
    );
    assert_eq!(rows.len(), 4);
    assert!(
        rows[2].starts_with("16000,10666.666666666666,"),
        "{}",
        rows[2]
    );
    for f in [
        "fig_f_dynamic_factor.png",
        "fig_g_dte_over_speed.svg",
        "fig_h_dte_spectrum.png",
        "fig_l_campbell.png",
        "fig_l_campbell.svg",
    ] {
        assert!(dir.path().join("out").join(f).exists(), "{f}");
    }
    let s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(s["dynamics"]["history_speed_rpm"], 16000.0);
}

#[test]
fn bad_dynamics_input_names_the_key_the_value_and_the_range() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        dir.path(),
        "speed_rpm = [1000.0, -5.0]\ndamping_ratio = 1.5\nbacklash_um = 0.0",
        &["--no-plots"],
    );
    assert_eq!(out.status.code(), Some(2));
    let e = text(&out.stderr);
    assert!(
        e.contains("dynamics.speed_rpm[1] = -5: must be a finite number in (0, 1000000] rpm"),
        "{e}"
    );
    assert!(
        e.contains("dynamics.damping_ratio = 1.5: must be a finite number in [0, 1]"),
        "{e}"
    );
    assert!(e.contains("dynamics.backlash_um = 0"), "{e}");
    let out = run(dir.path(), "damping_ratio = 0.1", &["--no-plots"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("dynamics.speed_rpm: is required"));
    let out = run(
        dir.path(),
        "speed_rpm = 1000.0\ndamping = 0.1",
        &["--no-plots"],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("did you mean `dynamics.damping_ratio`"),
        "{}",
        text(&out.stderr)
    );
    // A speed too low to integrate (the step follows the 10.8 kHz mesh mode) is refused with
    // the lowest speed allowed: 5e6 steps per mesh cycle ↔ 0.104 rpm for this pair.
    let out = run(dir.path(), "speed_rpm = [0.01, 100.0]", &["--no-plots"]);
    assert_eq!(out.status.code(), Some(2));
    let e = text(&out.stderr);
    assert!(
        e.contains("dynamics.speed_rpm[0] = 0.01: too slow to integrate"),
        "{e}"
    );
    assert!(e.contains("about 0.104 rpm"), "{e}");
    // `gearmesh check` reports the same problems without running.
    std::fs::write(
        dir.path().join("bad.toml"),
        format!("{PAIR}\n[dynamics]\nspeed_rpm = 0.0\n"),
    )
    .unwrap();
    let out = gearmesh(&["check", "bad.toml"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("dynamics.speed_rpm = 0"));
}

/// Reads a CSV into its header and rows of fields.
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn a_cracked_pinion_shows_its_sidebands_and_kurtosis_beside_the_healthy_twin() {
    // Table 1 with a 1 mm root crack on pinion tooth 3 over a pinion revolution, three speeds,
    // histories of two. Independent truths: (1) at 100 rpm the response is quasi-static (the
    // 10.8 kHz mesh mode is 160× the 67 Hz mesh frequency), so each dynamic sideband equals the
    // quasi-static LSTE's of sidebands.csv, the second path through the same record (within 2 %
    // of the sideband or 1e-4 µm: the residual ringing after each pass of the crack); (2) the
    // healthy twin is mesh-periodic: no residual, so blank FM4/NA4 (a kurtosis of nothing) and
    // sideband amplitudes < 1e-6 µm; (3) the crack's once-per-revolution dip makes the difference
    // signal impulsive: FM4 > 10 (3 for Gaussian noise, 1.5 for a sine).
    let dir = tempfile::tempdir().unwrap();
    let input = format!(
        "{}\n[pinion.crack]\ntooth = 3\ndepth_mm = 1.0\n[sweep]\npositions_per_cycle = 90\nspan = \"pinion_revolution\"\n[dynamics]\nspeed_rpm = [100.0, 6000.0, 12000.0]\nhistory_speeds_rpm = [6000.0, 12000.0]\n",
        PAIR
    );
    std::fs::write(dir.path().join("crack.toml"), input).unwrap();
    let out = gearmesh(
        &["run", "crack.toml", "-o", "out", "-q", "--no-plots"],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let o = dir.path().join("out");
    let (h, rows) = table(&o.join("dynamics_sweep.csv"));
    assert_eq!(rows.len(), 3);
    for r in &rows {
        let fm4: f64 = r[col(&h, "fm4")].parse().unwrap();
        assert!(fm4 > 10.0, "FM4 {fm4} at {} rpm", r[0]);
        assert_eq!(r[col(&h, "fm4_healthy")], "", "the twin has no residual");
        let res: f64 = r[col(&h, "dte_residual_rms_healthy_um")].parse().unwrap();
        assert!(res < 1e-6, "healthy residual {res} µm");
    }
    // (1) dynamic sidebands at 100 rpm against the quasi-static ones.
    let (qh, q) = table(&o.join("sidebands.csv"));
    let (dh, d) = table(&o.join("dynamics_sidebands.csv"));
    let slow: Vec<&Vec<String>> = d.iter().filter(|r| r[0] == "100").collect();
    assert_eq!(slow.len(), q.len());
    assert_eq!(q.len(), 2 * 3 * 20, "2 shafts × 3 harmonics × 20 sidebands");
    let (qa, da) = (col(&qh, "lste_amplitude_um"), col(&dh, "dte_amplitude_um"));
    for (a, b) in q.iter().zip(&slow) {
        let (x, y): (f64, f64) = (a[qa].parse().unwrap(), b[da].parse().unwrap());
        assert!((x - y).abs() <= 0.02 * x + 1e-4, "{a:?} vs {b:?}");
        let healthy: f64 = b[col(&dh, "dte_amplitude_healthy_um")].parse().unwrap();
        assert!(healthy < 1e-6, "{b:?}");
    }
    // The spectra: 3 speeds × (4·40 + 11) orders, the mesh order's frequency z_p n/60.
    let (sh, s) = table(&o.join("dynamics_spectra.csv"));
    assert_eq!(s.len(), 3 * (4 * 40 + 11));
    let mesh = s
        .iter()
        .find(|r| r[0] == "6000" && r[col(&sh, "order")] == "40")
        .unwrap();
    assert_eq!(mesh[col(&sh, "frequency_hz")], "4000");
    // The quasi-static residual signal: its RMS is summary.json's, the twin's is zero.
    let (lh, l) = table(&o.join("lste_signals.csv"));
    assert_eq!(l.len(), 40 * 90);
    let rms = |c: usize| {
        let v: Vec<f64> = l.iter().map(|r| r[c].parse::<f64>().unwrap()).collect();
        let m = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / v.len() as f64).sqrt()
    };
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(o.join("summary.json")).unwrap()).unwrap();
    let want = summary["signatures"]["lste"]["residual_rms_um"]
        .as_f64()
        .unwrap();
    let got = rms(col(&lh, "lste_residual_um"));
    assert!(
        want > 0.01 && (got / want - 1.0).abs() < 1e-9,
        "{got} vs {want}"
    );
    assert!(rms(col(&lh, "lste_residual_healthy_um")) < 1e-9);
    // Histories of both listed speeds (one revolution of 40 cycles × 90 steps each).
    let (hh, hist) = table(&o.join("dynamics_histories.csv"));
    assert_eq!(hh[0], "speed_rpm");
    for sp in ["6000", "12000"] {
        let n = hist.iter().filter(|r| r[0] == sp).count();
        assert!(n >= 40 * 90, "{sp}: {n} rows");
    }
}
