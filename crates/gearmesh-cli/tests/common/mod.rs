//! Helpers shared by the CLI tests: running the binary and comparing with golden files.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The paper's Table 1 pair (z = 40/40, m = 1 mm, W = 20 mm, r_int = 6 mm; every other key at
/// its default, as `InputSpec::paper_table1()`), the input most tests start from. Further tables
/// (`[sweep]`, `[pinion.tip_relief]`, …) may follow it.
pub const TABLE1: &str = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n\
                          [pinion]\nteeth = 40\nbore_radius_mm = 6.0\n\
                          [gear]\nteeth = 40\nbore_radius_mm = 6.0\n";

/// Runs the `gearmesh` binary with `args` in `cwd`.
pub fn gearmesh(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gearmesh"))
        .args(args)
        .current_dir(cwd)
        .env_remove("GEARMESH_UPDATE_GOLDEN")
        .output()
        .expect("the gearmesh binary runs")
}

/// A file of `tests/data/`.
pub fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// The text of the output.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Compares `actual` with `tests/golden/<name>`; with `GEARMESH_UPDATE_GOLDEN=1` rewrites it
/// instead (review the diff before committing).
pub fn golden(name: &str, actual: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name);
    if std::env::var_os("GEARMESH_UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, actual).unwrap();
        return;
    }
    let expected = std::fs::read_to_string(&path).unwrap_or_else(|_| {
        panic!(
            "missing golden file {}: run with GEARMESH_UPDATE_GOLDEN=1",
            path.display()
        )
    });
    if expected != actual {
        let line = expected
            .lines()
            .zip(actual.lines())
            .position(|(a, b)| a != b)
            .map_or_else(|| "length".to_string(), |n| format!("line {}", n + 1));
        panic!(
            "{name} differs from its golden file at {line} (rerun with GEARMESH_UPDATE_GOLDEN=1 to accept the change)\n--- expected\n{expected}\n--- actual\n{actual}"
        );
    }
}

/// The names in `dir`, sorted.
pub fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}
