//! The paper's case studies (examples/paper/*.toml, Chen et al. 2020 Figs. 7–13) reproduce the
//! quantities the paper states, with the tolerances justified in docs/validation.md, and their
//! summaries match the golden master `tests/golden/paper/<example>.csv`
//! (`GEARMESH_UPDATE_GOLDEN=1 cargo test -p gearmesh-cli --test paper` rewrites it; review the
//! diff). The runs use 90 positions per mesh cycle (the report uses the files' 360) to keep CI
//! fast; the asserted quantities move by less than their tolerances between the two.

mod common;
#[path = "../examples/paper_common/mod.rs"]
mod paper_common;

use paper_common::*;

const PPC: Option<usize> = Some(90);

#[test]
fn golden_master_of_every_example() {
    let files = example_files();
    assert_eq!(
        files.len(),
        10,
        "one file per case study of Figs. 7-13 (Fig. 12: four)"
    );
    for file in files {
        let stem = file.file_stem().unwrap().to_string_lossy().into_owned();
        let runs = run(&stem, &[], false, PPC);
        let mut text = format!("{SUMMARY_HEADER}\n");
        for r in &runs {
            text.push_str(&summary_line(r));
            text.push('\n');
        }
        common::golden(&format!("paper/{stem}.csv"), &text);
    }
}

#[test]
fn every_example_names_its_bore_and_settings() {
    for file in example_files() {
        let text = std::fs::read_to_string(&file).unwrap();
        for key in [
            "bore_radius_mm",
            "torque_nm",
            "contact",
            "coupling",
            "coupling_side",
            "positions_per_cycle",
        ] {
            assert!(text.contains(key), "{} lacks {key}", file.display());
        }
        assert!(
            text.contains("r_int"),
            "{} does not explain r_int",
            file.display()
        );
    }
}

#[test]
fn coupling_overestimation_matches_the_paper() {
    // Paper: ≈ 43.9 %; ours 42.9 % at 360 positions (r_int = 4 mm). ±3 points: the paper's
    // value is read off its own curves and r_int is not stated (6 mm gives 29 %).
    let ce = coupling_effect(&[], PPC);
    assert!((ce.max_pct - 43.9).abs() < 3.0, "{ce:?}");
    assert!(
        ce.multi_mean_pct > 38.0 && ce.multi_mean_pct < 46.0,
        "{ce:?}"
    );
}

#[test]
fn linear_contact_overestimates_more_at_low_load() {
    // Ours 8.1 % (120 N·m) and 11.7 % (20 N·m) at 360 positions; paper 12 % and 16 % (which
    // r_int = 8 mm reproduces: docs/validation.md). ±1 point around our values.
    let l120 = linear_over_nonlinear(120.0, &[], PPC);
    let l20 = linear_over_nonlinear(20.0, &[], PPC);
    assert!((l120 - 8.1).abs() < 1.0, "{l120}");
    assert!((l20 - 11.7).abs() < 1.0, "{l20}");
    assert!(l20 > l120 + 2.0, "{l20} vs {l120}");
}

#[test]
fn double_tooth_zone_shrinks_with_relief_and_widens_with_load() {
    let cn: Vec<f64> = run("fig08_relief_amplitude", &[], false, PPC)
        .iter()
        .map(|r| r.summary.multi_contact_fraction)
        .collect();
    assert!(cn.windows(2).all(|w| w[1] <= w[0]), "{cn:?}");
    assert!(cn[3] < cn[0] - 0.2, "{cn:?}");
    let t: Vec<f64> = run("fig10_torque", &[], false, PPC)
        .iter()
        .map(|r| r.summary.multi_contact_fraction)
        .collect();
    assert!(t.windows(2).all(|w| w[1] >= w[0]), "{t:?}");
    assert!(t[3] > t[0] + 0.2, "{t:?}");
    // The theoretical double-tooth fraction ε − 1 = 0.7135 bounds it, up to one position of
    // the 90-position grid.
    assert!(t[3] <= 0.7136 + 1.0 / 90.0, "{t:?}");
}

#[test]
fn an_optimum_relief_length_exists_near_ln_1() {
    // Radial measure, Cn = 0.6, T0 = 40: the LSTE p-p falls, then rises; minimum near
    // Ln = 1.01 in the report's fine scan. Scan step 0.1 here.
    let scan = relief_length_scan(&ln_grid("radial", 0.1), "radial", &[], PPC);
    let (ln, pp) = scan_minimum(&scan);
    assert!(ln > 0.9 && ln < 1.1, "{scan:?}");
    assert!(pp < 0.5 * scan[0].1, "{scan:?}");
    assert!(pp < 0.5 * scan.last().unwrap().1, "{scan:?}");
}

#[test]
fn profile_errors_leave_the_single_tooth_stiffness_unchanged() {
    let (worst, n) = profile_error_single_tooth(PPC);
    assert!(n > 20, "{n} single-contact positions");
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn coupling_resolve_reproduces_the_engine_and_bounds_the_t1_u1_reading() {
    // Re-solving the two-pair equilibrium from the engine's compliances with the engine's
    // coupling tables reproduces its K_mesh to rounding (an independent check of the solve and
    // of the coupling assignment); the other T1/U1 reading moves the double-tooth K_mesh by
    // 1-2 % (report: -1.2 % at r_int = 4 mm), never by more than 3 %.
    let (alt8, alt9) = t1u1_other_reading();
    let (check, used, alt) = resolve_with_coupling(4.0, &alt8, &alt9, PPC);
    assert!(check < 1e-9, "{check}");
    let change = pct(alt, used);
    assert!(change < -0.5 && change > -3.0, "{change}");
}
