//! Outputs are never half-written and never destroy a user's file: a failing, killed or
//! interrupted run leaves no result files, a folder that is not exactly an earlier gearmesh
//! result (by its manifest) is refused and left untouched, links are never written through,
//! concurrent runs are told who holds the lock, and every warning reaches `summary.json`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_gearmesh");

mod common;
use common::TABLE1;

fn write_input(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn run(input: &Path, out: &Path) -> Output {
    run_with(input, out, &["--quiet"])
}

/// `gearmesh run --no-plots EXTRA… --out OUT INPUT` (figures are tested in figures.rs).
fn run_with(input: &Path, out: &Path, extra: &[&str]) -> Output {
    Command::new(BIN)
        .args(["run", "--no-plots"])
        .args(extra)
        .arg("--out")
        .arg(out)
        .arg(input)
        .output()
        .unwrap()
}

/// Every entry of `dir` by name, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn invalid_input_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let input = write_input(
        tmp.path(),
        "bad.toml",
        &TABLE1
            .replace("teeth = 40", "teeth = 12")
            .replace("face_width_mm = 20.0", "face_width_mm = -1.0"),
    );
    let out = tmp.path().join("out");
    let o = run(&input, &out);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // Every problem at once: the face width and both undercut gears.
    let e = stderr(&o);
    assert!(
        e.contains("pair.face_width_mm") && e.contains("pinion.teeth") && e.contains("gear.teeth"),
        "{e}"
    );
    assert!(!out.exists());
    assert_eq!(listing(tmp.path()), ["bad.toml"]);
}

/// The files of the default `--no-plots` result, with its manifest.
const RESULT: [&str; 4] = [
    ".gearmesh-manifest.json",
    "components.csv",
    "mesh.csv",
    "summary.json",
];

/// Every file below `dir` (recursively, links not followed) with its bytes.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut v = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let m = std::fs::symlink_metadata(&p).unwrap();
            if m.is_dir() {
                stack.push(p.clone());
                v.push((p, Vec::new()));
            } else if m.file_type().is_symlink() {
                v.push((
                    p.clone(),
                    std::fs::read_link(&p)
                        .unwrap()
                        .into_os_string()
                        .into_encoded_bytes(),
                ));
            } else {
                let bytes = std::fs::read(&p).unwrap();
                v.push((p, bytes));
            }
        }
    }
    v.sort();
    v
}

#[test]
fn existing_foreign_folder_is_refused_and_untouched() {
    // The reported case: a folder with a summary.json, other files, a sub-folder and the input
    // file itself. Nothing of it may be touched.
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("thesis");
    std::fs::create_dir_all(out.join("figures")).unwrap();
    std::fs::write(out.join("summary.json"), "{}").unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    std::fs::write(out.join("figures/fig1.png"), "png").unwrap();
    let input = write_input(&out, "in.toml", TABLE1);
    let before = snapshot(tmp.path());
    let o = run(&input, &out);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("is not exactly an earlier gearmesh result"),
        "{e}"
    );
    assert!(e.contains("no readable .gearmesh-manifest.json"), "{e}");
    assert_eq!(snapshot(tmp.path()), before, "nothing touched");
    // A plain file as --out is refused too (exit 2), and so is the input file itself.
    let o = run(&input, &input);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("is not a folder"), "{}", stderr(&o));
    assert_eq!(snapshot(tmp.path()), before);
}

#[test]
fn an_earlier_result_is_replaced_only_when_it_matches_its_manifest() {
    let tmp = tempfile::tempdir().unwrap();
    let input = write_input(tmp.path(), "in.toml", TABLE1);
    let out = tmp.path().join("out");
    // An empty folder holds nothing to lose: used.
    std::fs::create_dir(&out).unwrap();
    let o = run(&input, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(listing(&out), RESULT);
    let manifest: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join(".gearmesh-manifest.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(manifest["written_by"], "gearmesh run");
    let names: Vec<&str> = manifest["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, &RESULT[1..]);
    // A second run replaces it whole.
    let o = run(&input, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(listing(&out), RESULT);
    assert_eq!(
        listing(tmp.path()),
        ["in.toml", "out"],
        "no aside, staging or lock left"
    );
    // A file added by the user makes the folder theirs: refused, untouched.
    std::fs::write(out.join("my_notes.txt"), "keep").unwrap();
    let before = snapshot(tmp.path());
    let o = run(&input, &out);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("my_notes.txt is not listed in its manifest"),
        "{}",
        stderr(&o)
    );
    assert_eq!(snapshot(tmp.path()), before);
    // So does a sub-folder, and a listed file edited by hand.
    std::fs::remove_file(out.join("my_notes.txt")).unwrap();
    std::fs::create_dir(out.join("sub")).unwrap();
    assert_eq!(run(&input, &out).status.code(), Some(2));
    std::fs::remove_dir(out.join("sub")).unwrap();
    std::fs::write(out.join("summary.json"), "{\"edited\": true}").unwrap();
    let o = run(&input, &out);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("summary.json has changed"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read_to_string(out.join("summary.json")).unwrap(),
        "{\"edited\": true}"
    );
    // A failing run leaves an earlier result exactly as it was.
    let out2 = tmp.path().join("out2");
    assert!(run(&input, &out2).status.success());
    let before = snapshot(&out2);
    let bad = write_input(
        tmp.path(),
        "bad.toml",
        &TABLE1.replace("teeth = 40", "teeth = 3"),
    );
    let o = run(&bad, &out2);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(snapshot(&out2), before);
    assert_eq!(listing(tmp.path()), ["bad.toml", "in.toml", "out", "out2"]);
}

#[test]
fn a_link_as_output_is_refused_and_nothing_is_written_through_it() {
    let tmp = tempfile::tempdir().unwrap();
    let input = write_input(tmp.path(), "in.toml", TABLE1);
    let real = tmp.path().join("real");
    std::fs::create_dir(&real).unwrap();
    std::fs::write(real.join("data.csv"), "mine").unwrap();
    let link = tmp.path().join("link");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let dangling = tmp.path().join("dangling");
    std::os::unix::fs::symlink(tmp.path().join("nowhere"), &dangling).unwrap();
    let before = snapshot(tmp.path());
    for l in [&link, &dangling] {
        let o = run(&input, l);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("is a symbolic link"), "{}", stderr(&o));
        let o = Command::new(BIN)
            .arg("check")
            .arg(&input)
            .arg("--tooth-outline")
            .arg(l)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    }
    assert_eq!(
        snapshot(tmp.path()),
        before,
        "the links and their targets are untouched"
    );
}

/// `gearmesh check --tooth-outline DIR` follows the rules of `run --out`.
#[test]
fn tooth_outline_folder_follows_the_output_rules() {
    let tmp = tempfile::tempdir().unwrap();
    let input = write_input(tmp.path(), "in.toml", TABLE1);
    let check = |dir: &Path| {
        Command::new(BIN)
            .arg("check")
            .arg(&input)
            .arg("--tooth-outline")
            .arg(dir)
            .output()
            .unwrap()
    };
    let teeth = tmp.path().join("teeth");
    let o = check(&teeth);
    assert!(o.status.success(), "{}", stderr(&o));
    let files = [
        ".gearmesh-manifest.json",
        "gear_tooth.csv",
        "gear_tooth.svg",
        "pinion_tooth.csv",
        "pinion_tooth.svg",
    ];
    assert_eq!(listing(&teeth), files);
    assert!(
        check(&teeth).status.success(),
        "an earlier outline is replaced"
    );
    assert_eq!(listing(&teeth), files);
    // A folder of the user's (here with a link to a file outside it, which the old code wrote
    // through): refused, nothing changed, the file outside untouched.
    let mine = tmp.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    let outside = tmp.path().join("outside.csv");
    std::fs::write(&outside, "precious").unwrap();
    std::os::unix::fs::symlink(&outside, mine.join("pinion_tooth.csv")).unwrap();
    std::fs::write(mine.join("report.md"), "mine").unwrap();
    let before = snapshot(tmp.path());
    let o = check(&mine);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(snapshot(tmp.path()), before);
    assert_eq!(std::fs::read_to_string(&outside).unwrap(), "precious");
    // The working folder is refused.
    let o = Command::new(BIN)
        .arg("check")
        .arg(&input)
        .args(["--tooth-outline", "."])
        .current_dir(&mine)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(snapshot(tmp.path()), before);
}

/// A run long enough to be caught while it writes: 20 million positions (minutes of work).
fn long_input(dir: &Path) -> PathBuf {
    write_input(
        dir,
        "long.toml",
        &format!("{TABLE1}[sweep]\npositions_per_cycle = 20000000\n"),
    )
}

/// The staging folder of the run with pid `pid` beside `out`, once it has started writing.
fn wait_for_partial(parent: &Path, name: &str, pid: u32) -> PathBuf {
    let prefix = format!(".{name}.partial-{pid}-");
    let start = Instant::now();
    // Generous: waiting for the run to start, not timing it.
    while start.elapsed() < Duration::from_secs(120) {
        for e in std::fs::read_dir(parent).unwrap().flatten() {
            let n = e.file_name().to_string_lossy().into_owned();
            if n.starts_with(&prefix) && e.path().join("mesh.csv").exists() {
                return e.path();
            }
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!("the run never started writing");
}

#[test]
fn a_killed_run_leaves_the_earlier_result_and_the_next_run_cleans_up() {
    let tmp = tempfile::tempdir().unwrap();
    let quick = write_input(tmp.path(), "quick.toml", TABLE1);
    let out = tmp.path().join("out");
    assert!(run(&quick, &out).status.success());
    let before = snapshot(&out);
    let long = long_input(tmp.path());
    let mut child = Command::new(BIN)
        .args(["run", "--quiet", "--out"])
        .arg(&out)
        .arg(&long)
        .spawn()
        .unwrap();
    let partial = wait_for_partial(tmp.path(), "out", child.id());
    let lock = tmp.path().join(".out.gearmesh-lock");
    assert!(lock.is_file(), "the run holds the lock");
    let holder: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&lock).unwrap()).unwrap();
    assert_eq!(holder["pid"], child.id());
    assert_eq!(holder["command"], "gearmesh run");
    child.kill().unwrap(); // SIGKILL: no chance to clean up
    child.wait().unwrap();
    assert_eq!(snapshot(&out), before, "the earlier result is intact");
    // The killed run left its staging folder and lock; the next run sees that their owner is
    // gone (same host, boot and PID namespace; pid absent) and removes both.
    assert!(partial.exists() && lock.exists());
    let o = run(&quick, &out);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!partial.exists() && !lock.exists());
    assert_eq!(listing(tmp.path()), ["long.toml", "out", "quick.toml"]);
}

#[test]
fn sigint_and_sigterm_remove_the_partial_folder_and_the_lock() {
    for signal in ["INT", "TERM"] {
        let tmp = tempfile::tempdir().unwrap();
        let long = long_input(tmp.path());
        let out = tmp.path().join("out");
        let child = Command::new(BIN)
            .args(["run", "--quiet", "--out"])
            .arg(&out)
            .arg(&long)
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let partial = wait_for_partial(tmp.path(), "out", child.id());
        let status = Command::new("kill")
            .arg(format!("-{signal}"))
            .arg(child.id().to_string())
            .status()
            .unwrap();
        assert!(status.success());
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(130), "SIG{signal}: {}", stderr(&o));
        assert!(stderr(&o).contains("interrupted"), "{}", stderr(&o));
        assert!(!partial.exists(), "SIG{signal}: partial folder removed");
        assert_eq!(
            listing(tmp.path()),
            ["long.toml"],
            "SIG{signal}: nothing left"
        );
    }
}

#[test]
fn two_concurrent_runs_into_one_folder() {
    // The second run finds the lock of the first, is refused with the holder's name and
    // touches nothing; the first completes. (Formerly: "Directory not empty" at random.)
    let tmp = tempfile::tempdir().unwrap();
    let long = long_input(tmp.path());
    let quick = write_input(tmp.path(), "quick.toml", TABLE1);
    let out = tmp.path().join("out");
    let mut first = Command::new(BIN)
        .args(["run", "--quiet", "--out"])
        .arg(&out)
        .arg(&long)
        .spawn()
        .unwrap();
    let partial = wait_for_partial(tmp.path(), "out", first.id());
    let o = run(&quick, &out);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("is in use by `gearmesh run` (pid ") && e.contains(&first.id().to_string()),
        "{e}"
    );
    assert!(e.contains(".out.gearmesh-lock"), "{e}");
    assert!(
        partial.exists(),
        "the live run's staging folder is untouched"
    );
    assert!(!out.exists());
    first.kill().unwrap();
    first.wait().unwrap();
    // Many quick runs at once: each either succeeds or is refused as busy; the folder ends as
    // one complete result and nothing else is left.
    let children: Vec<_> = (0..4)
        .map(|_| {
            Command::new(BIN)
                .args(["run", "--quiet", "--no-plots", "--out"])
                .arg(&out)
                .arg(&quick)
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    let mut ok = 0;
    for c in children {
        let o = c.wait_with_output().unwrap();
        match o.status.code() {
            Some(0) => ok += 1,
            // Busy: the holder is named, or (read while the holder was still writing it) the
            // lock file is reported as naming no run yet.
            Some(1) => assert!(
                stderr(&o).contains("is in use by")
                    || stderr(&o).contains("is locked")
                    || stderr(&o).contains("is contended"),
                "{}",
                stderr(&o)
            ),
            _ => panic!("{}", stderr(&o)),
        }
    }
    assert!(ok >= 1);
    assert_eq!(listing(&out), RESULT);
    assert_eq!(listing(tmp.path()), ["long.toml", "out", "quick.toml"]);
}

#[test]
fn every_warning_reaches_summary_json() {
    let tmp = tempfile::tempdir().unwrap();
    // Bore 2 mm on the pinion (hf = 9.4: outside the fillet and coupling fits), a centre
    // distance 0.1 mm wide (backlash note), and a huge pinion relief that keeps pair 2 unloaded.
    let text = TABLE1
        .replacen("bore_radius_mm = 6.0", "bore_radius_mm = 2.0", 1)
        .replace("face_width_mm = 20.0", "face_width_mm = 20.0\ncenter_distance_mm = 40.1")
        + "[pinion.tip_relief]\namplitude_um = 500.0\nlength_mm = 2.2\nlength_measure = \"line_of_action\"\n";
    let input = write_input(tmp.path(), "in.toml", &text);
    let out = tmp.path().join("out");
    // Not --quiet: the warnings are printed as well as written.
    let o = run_with(&input, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let codes: Vec<&str> = summary["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["code"].as_str().unwrap())
        .collect();
    for c in [
        "fillet_fit_range",
        "coupling_fit_range",
        "backlash",
        "pair_never_loaded",
    ] {
        assert!(codes.contains(&c), "{c} missing from {codes:?}");
    }
    // The same warnings are printed.
    assert_eq!(stderr(&o).matches("warning: ").count(), codes.len());
    // `gearmesh check` reports every warning known before solving: all of them but the sweep's.
    let c = Command::new(BIN)
        .args(["check", input.to_str().unwrap(), "--format", "json"])
        .output()
        .unwrap();
    assert!(c.status.success(), "{}", stderr(&c));
    let report: serde_json::Value = serde_json::from_slice(&c.stdout).unwrap();
    let check_codes: Vec<&str> = report["variants"][0]["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["code"].as_str().unwrap())
        .collect();
    let before_solving: Vec<&str> = codes
        .iter()
        .copied()
        .filter(|c| *c != "pair_never_loaded")
        .collect();
    assert_eq!(check_codes, before_solving);
}
