//! The error cases of the command line: exit code 2 for bad input (one message listing every
//! problem, with key, value, what is allowed, and line/column for TOML errors), exit code 1 for
//! other failures, never a panic, and no partial output.

mod common;
use common::{gearmesh, text};

const GOOD: &str = "[pair]\nmodule_mm = 1.0\npressure_angle_deg = 20.0\nface_width_mm = 20.0\n[pinion]\nteeth = 40\nbore_radius_mm = 6.0\n[gear]\nteeth = 40\nbore_radius_mm = 6.0\n[sweep]\npositions_per_cycle = 24\n";

/// Runs `gearmesh run` on `input`; returns (exit code, stderr) and checks the invariants of a
/// failed run: no output folder, no staging folder, no panic.
fn run_bad(input: &str, extra: &[&str]) -> (i32, String) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.toml"), input).unwrap();
    let mut args = vec!["run", "in.toml", "-o", "out"];
    args.extend(extra);
    let out = gearmesh(&args, dir.path());
    let err = text(&out.stderr);
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{err}"
    );
    assert!(!dir.path().join("out").exists(), "no output on failure");
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "in.toml")
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    assert_eq!(text(&out.stdout), "");
    (out.status.code().unwrap(), err)
}

#[test]
fn toml_syntax_error_has_line_and_column() {
    let (code, err) = run_bad("[pair]\nmodule_mm = 1.0\nface_width_mm = = 20\n", &[]);
    assert_eq!(code, 2);
    assert!(err.contains("line 3, column"), "{err}");
}

#[test]
fn type_error_has_line_and_column() {
    let input = GOOD.replace(
        "teeth = 40\nbore_radius_mm = 6.0\n[gear]",
        "teeth = \"forty\"\nbore_radius_mm = 6.0\n[gear]",
    );
    let (code, err) = run_bad(&input, &[]);
    assert_eq!(code, 2);
    assert!(err.contains("line 6, column"), "{err}");
}

#[test]
fn every_problem_is_listed_once() {
    let input = GOOD
        .replace("module_mm = 1.0", "module_mm = -1.0")
        .replace("positions_per_cycle = 24", "positions_per_cycle = 1");
    let (code, err) = run_bad(&input, &[]);
    assert_eq!(code, 2);
    assert!(
        err.starts_with("error: invalid input (2 problems):"),
        "{err}"
    );
    assert!(
        err.contains("pair.module_mm = -1: must be a finite number in [0.01, 1000] mm"),
        "{err}"
    );
    assert!(err.contains("sweep.positions_per_cycle = 1"), "{err}");
}

#[test]
fn unknown_key_suggests_the_nearest() {
    let input = GOOD.replace("face_width_mm", "face_widht_mm");
    let (code, err) = run_bad(&input, &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("pair.face_widht_mm: unknown key (did you mean `pair.face_width_mm`?)"),
        "{err}"
    );
    assert!(err.contains("line 4, column 1"), "{err}");
}

#[test]
fn study_errors() {
    let (code, err) = run_bad(
        &format!("{GOOD}[study]\nkey = \"pinion.tip_relief.amplitud_um\"\nvalues = [1, 2]\n"),
        &[],
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("did you mean `pinion.tip_relief.amplitude_um`?"),
        "{err}"
    );
    let (code, err) = run_bad(
        &format!("{GOOD}[study]\nkey = \"load.torque_nm\"\nvalue = [1, 2]\n"),
        &[],
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("study.value: unknown key (did you mean `study.values`?)"),
        "{err}"
    );
    assert!(err.contains("study.values: is required"), "{err}");
    let (code, err) = run_bad(
        &format!("{GOOD}[study]\nkey = \"pinion.teeth\"\nvalues = [40, 3, 2]\n"),
        &[],
    );
    assert_eq!(code, 2);
    assert!(err.contains("(2 problems)"), "{err}");
    assert!(err.contains("study variant 2: pinion.teeth = 3"), "{err}");
    assert!(err.contains("study variant 3: pinion.teeth = 2"), "{err}");
}

#[test]
fn export_arguments_are_checked() {
    let (code, err) = run_bad(GOOD, &["--export", "fourier:x"]);
    assert_eq!(code, 2);
    assert!(err.contains("fourier:N"), "{err}");
    let (code, err) = run_bad(GOOD, &["--export", "spline"]);
    assert_eq!(code, 2, "{err}");
    // 24 samples per cycle resolve at most 11 harmonics.
    let (code, err) = run_bad(GOOD, &["--export", "fourier:12"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--export = fourier:12") && err.contains("at most 11"),
        "{err}"
    );
}

/// A missing input file, a folder given as input and a file that is not UTF-8 are invalid
/// input (exit 2) with the reason, for `run` and `check`, and nothing is written.
#[test]
fn unreadable_input_is_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("folder.toml")).unwrap();
    // Latin-1 "é" (0xE9) in a comment on line 2.
    std::fs::write(
        dir.path().join("latin1.toml"),
        b"[pair]\n# r\xe9duction\nmodule_mm = 1.0\n",
    )
    .unwrap();
    for (file, why) in [
        ("nope.toml", "no such file"),
        ("folder.toml", "it is a folder"),
        (
            "latin1.toml",
            "not UTF-8 text (invalid byte at offset 10, line 2)",
        ),
    ] {
        for cmd in ["run", "check"] {
            let out = gearmesh(&[cmd, file], dir.path());
            assert_eq!(out.status.code(), Some(2), "{cmd} {file}");
            let e = text(&out.stderr);
            assert!(
                e.contains(&format!(
                    "input file = {file}: cannot read input file: {why}"
                )),
                "{e}"
            );
        }
    }
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["folder.toml", "latin1.toml"], "nothing written");
}

#[test]
fn check_reports_bad_input_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("in.toml"),
        GOOD.replace("teeth = 40", "teeth = 3"),
    )
    .unwrap();
    let out = gearmesh(&["check", "in.toml"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("pinion.teeth = 3: must be an integer in [6, 10000]"));
}

/// A folder that is not an earlier result is never overwritten; an earlier result is replaced.
#[test]
fn foreign_output_folder_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("mine")).unwrap();
    std::fs::write(dir.path().join("mine/notes.txt"), "keep").unwrap();
    let out = gearmesh(&["run", "-o", "mine", "--no-plots"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("is not exactly an earlier gearmesh result"));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("mine/notes.txt")).unwrap(),
        "keep"
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no staging left"
    );
    let first = gearmesh(&["run", "-o", "res", "--no-plots", "-q"], dir.path());
    assert!(first.status.success());
    let again = gearmesh(&["run", "-o", "res", "--no-plots", "-q"], dir.path());
    assert!(again.status.success());
}

#[test]
fn usage_errors_are_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = gearmesh(&["frobnicate"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    let out = gearmesh(&["run", "--bogus"], dir.path());
    assert_eq!(out.status.code(), Some(2));
}

/// The total work of a run is bounded before anything is written: the refusal gives the
/// estimate and the option that raises the limit; raising it lets the run through.
#[test]
fn total_work_is_bounded() {
    let dir = tempfile::tempdir().unwrap();
    // A study of 2 variants × 1000 positions; then (a tolerance study cannot be combined with a
    // study) a file with a 1000-position sweep and 3 samples × 1000 positions per cycle.
    std::fs::write(
        dir.path().join("study.toml"),
        format!(
            "{}[study]\nkey = \"load.torque_nm\"\nvalues = [20, 40]\n",
            GOOD.replace("= 24", "= 1000")
        ),
    )
    .unwrap();
    let out = gearmesh(
        &[
            "run",
            "study.toml",
            "--no-plots",
            "-q",
            "--max-positions",
            "1999",
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(2));
    let e = text(&out.stderr);
    assert!(
        e.contains("--max-positions = 1999: this run would solve 2000 positions of up to 3 contacts each (2 variant(s)), about 0 s of one core"),
        "{e}"
    );
    assert!(
        e.contains("raise the limit with --max-positions 2000"),
        "{e}"
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "nothing written"
    );
    let out = gearmesh(
        &[
            "run",
            "study.toml",
            "--no-plots",
            "-q",
            "--max-positions",
            "2000",
        ],
        dir.path(),
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    std::fs::write(
        dir.path().join("tol.toml"),
        format!(
            "{}[pinion.tip_relief]\namplitude_um = 10.0\nlength_mm = 0.3\n[tolerance]\nsamples = 3\nvary = [{{ parameter = \"pinion.tip_relief.amplitude_um\", distribution = \"uniform\", low = 5.0, high = 15.0 }}]\n",
            GOOD.replace("= 24", "= 1000")
        ),
    )
    .unwrap();
    let out = gearmesh(
        &[
            "run",
            "tol.toml",
            "-o",
            "t",
            "--no-plots",
            "-q",
            "--max-positions",
            "3999",
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("would solve 4000 positions of up to 3 contacts each (1 variant(s), tolerance samples included)"),
        "{}",
        text(&out.stderr)
    );
    // Issue 22: slices count. A 40-slice pair (3 pairs × 40 = 120 contacts) over 1000
    // positions: 1000 × (1.5 µs + 3e-8 s × 120²) = 0.4335 s, the work of 289 000 spur positions.
    std::fs::write(
        dir.path().join("sliced.toml"),
        GOOD.replace("= 24", "= 1000") + "[model]\nslices = 40\n",
    )
    .unwrap();
    let out = gearmesh(
        &[
            "run",
            "sliced.toml",
            "--no-plots",
            "-q",
            "--max-positions",
            "100000",
        ],
        dir.path(),
    );
    assert_eq!(out.status.code(), Some(2));
    let e = text(&out.stderr);
    assert!(
        e.contains("1000 positions of up to 120 contacts each"),
        "{e}"
    );
    assert!(e.contains("the work of 289000 spur positions"), "{e}");
    // 1000 × 150 B of mesh.csv + 1000 × 120 × 160 B of components.csv = 19.35 MB.
    assert!(
        e.contains("19 MB of tables (19 MB of them components.csv)"),
        "{e}"
    );
}
