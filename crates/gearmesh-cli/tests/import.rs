//! `gearmesh import UNIT.rexs -o DIR`: one input per cylindrical stage that `gearmesh check`
//! accepts, written by the output-folder rules (docs/input.md §5); bad files exit 2 and write
//! nothing; a folder holding anything else is refused untouched.

mod common;
use common::{entries, gearmesh, text};
use std::path::{Path, PathBuf};

fn rexs(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../gearmesh-rexs/tests/data")
        .join(name)
}

#[test]
fn imports_every_stage_and_each_input_passes_check() {
    let dir = tempfile::tempdir().unwrap();
    let file = rexs("SEW_3-stage_cylindrical_gearbox_1.0.rexs");
    let out = gearmesh(
        &["import", file.to_str().unwrap(), "-o", "unit"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("imported 3 cylindrical stage(s)"),
        "{stdout}"
    );
    assert!(stdout.contains("z = 13/76"), "{stdout}");
    let unit = dir.path().join("unit");
    assert_eq!(
        entries(&unit),
        [
            ".gearmesh-manifest.json",
            "import_notes.txt",
            "stage1_rexs6.toml",
            "stage2_rexs37.toml",
            "stage3_rexs55.toml"
        ]
    );
    for f in [
        "stage1_rexs6.toml",
        "stage2_rexs37.toml",
        "stage3_rexs55.toml",
    ] {
        let path = unit.join(f);
        let check = gearmesh(&["check", path.to_str().unwrap()], dir.path());
        assert_eq!(check.status.code(), Some(0), "{f}: {}", text(&check.stderr));
        assert!(text(&check.stdout).contains("input is valid"));
    }
    // The stage: accepted with the rounding note, not refused.
    let check = gearmesh(
        &["check", unit.join("stage2_rexs37.toml").to_str().unwrap()],
        dir.path(),
    );
    assert!(
        text(&check.stdout).contains("backlash_rounding"),
        "{}",
        text(&check.stdout)
    );
    // Importing again into the same folder replaces the earlier import.
    let again = gearmesh(
        &["import", file.to_str().unwrap(), "-o", "unit", "-q"],
        dir.path(),
    );
    assert_eq!(again.status.code(), Some(0), "{}", text(&again.stderr));
    assert_eq!(text(&again.stdout), "");
}

#[test]
fn an_imported_stage_runs() {
    let dir = tempfile::tempdir().unwrap();
    let file = rexs("spur_stage_1.5.rexs");
    let out = gearmesh(
        &["import", file.to_str().unwrap(), "-o", "unit", "-q"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let input = dir.path().join("unit/stage1_rexs10.toml");
    let short = std::fs::read_to_string(&input)
        .unwrap()
        .replace("[load]", "[sweep]\npositions_per_cycle = 24\n\n[load]");
    std::fs::write(dir.path().join("short.toml"), short).unwrap();
    let run = gearmesh(
        &["run", "short.toml", "-o", "res", "--no-plots", "-q"],
        dir.path(),
    );
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    assert!(dir.path().join("res/mesh.csv").exists());
}

#[test]
fn bad_and_truncated_files_exit_2_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let full = std::fs::read_to_string(rexs("spur_stage_1.5.rexs")).unwrap();
    std::fs::write(dir.path().join("cut.rexs"), &full[..full.len() / 2]).unwrap();
    std::fs::write(
        dir.path().join("nan.rexs"),
        full.replacen(">21<", ">abc<", 1),
    )
    .unwrap();
    for (file, expect) in [
        ("cut.rexs", "truncated"),
        ("nan.rexs", "`number_of_teeth`"),
        ("missing.rexs", "cannot read"),
    ] {
        let out = gearmesh(&["import", file, "-o", "unit"], dir.path());
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{file}: {err}");
        assert!(err.contains(expect), "{file}: {err}");
        assert!(!dir.path().join("unit").exists(), "{file}: nothing written");
    }
    let worm = rexs("FVA_worm_stage_1-4.rexs");
    let out = gearmesh(
        &["import", worm.to_str().unwrap(), "-o", "unit"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("worm_stage 3"));
    assert!(!dir.path().join("unit").exists());
}

#[test]
fn a_folder_holding_other_files_is_refused_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let unit = dir.path().join("unit");
    std::fs::create_dir(&unit).unwrap();
    std::fs::write(unit.join("my_notes.txt"), "mine").unwrap();
    let file = rexs("spur_stage_1.5.rexs");
    let out = gearmesh(
        &["import", file.to_str().unwrap(), "-o", "unit"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert_eq!(entries(&unit), ["my_notes.txt"]);
    assert_eq!(
        std::fs::read_to_string(unit.join("my_notes.txt")).unwrap(),
        "mine"
    );
}

#[test]
fn the_example_unit_imports() {
    let dir = tempfile::tempdir().unwrap();
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/two_stage_unit.rexs");
    let out = gearmesh(
        &["import", file.to_str().unwrap(), "-o", "unit"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(dir.path().join("unit/stage1_rexs10.toml").exists());
    assert!(dir.path().join("unit/stage2_rexs20.toml").exists());
}

/// The FVA planetary stage (REXS 1.1; sun 17, three planets of 22, ring 61, m_n = 4 mm, the
/// ring shaft coupled to the casing, 1591.549 N·m on the sun shaft): one `[planetary]` set file,
/// listed in the notes, that `gearmesh check` accepts and `gearmesh run` runs; `--unit` writes
/// the set alone and says so.
#[test]
fn a_planetary_stage_imports_as_a_set_that_checks_and_runs() {
    let dir = tempfile::tempdir().unwrap();
    let file = rexs("FVA_Planetary_stage_-_Minus_gearing_1.1.rexs");
    let out = gearmesh(
        &["import", file.to_str().unwrap(), "-o", "set", "--unit"],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("stage1_rexs9.toml: planetary set, z = 17/22/61, 3 planets, m_n = 4 mm, fixed ring, T_sun = 1591.549431 N·m"),
        "{stdout}"
    );
    let set = dir.path().join("set");
    assert_eq!(
        entries(&set),
        [
            ".gearmesh-manifest.json",
            "import_notes.txt",
            "stage1_rexs9.toml"
        ]
    );
    let notes = std::fs::read_to_string(set.join("import_notes.txt")).unwrap();
    assert!(
        notes.contains("stage 1 (stage1_rexs9.toml): planetary_stage 9")
            && notes.contains("no unit.toml is written"),
        "{notes}"
    );
    let input = set.join("stage1_rexs9.toml");
    let check = gearmesh(&["check", input.to_str().unwrap()], dir.path());
    assert_eq!(check.status.code(), Some(0), "{}", text(&check.stderr));
    assert!(
        text(&check.stdout).contains("sun 17, planet 22 (×3), ring 61"),
        "{}",
        text(&check.stdout)
    );
    let run = gearmesh(
        &[
            "run",
            input.to_str().unwrap(),
            "-o",
            "res",
            "--no-plots",
            "-q",
        ],
        dir.path(),
    );
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    assert!(dir.path().join("res/planetary_meshes.csv").exists());
}
