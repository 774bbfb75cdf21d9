//! Every input key, figure and output file the README and `docs/` name exists: the keys in the
//! engine's key table, the figures and files in the folders of real runs (the default case,
//! exports, JSON and Parquet, a speed sweep and a single speed, a cracked revolution, a
//! tolerance study, a torque study, a helical pair, a gear unit, a planetary set, a tooth outline,
//! an import).
//! A renamed or removed output fails here until the documents follow.

mod common;
use common::{gearmesh, text, TABLE1};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The documents: README.md and docs/*.md.
fn documents() -> Vec<(String, String)> {
    let mut out = vec![(
        "README.md".to_string(),
        std::fs::read_to_string(root().join("README.md")).unwrap(),
    )];
    for e in std::fs::read_dir(root().join("docs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            let name = format!("docs/{}", p.file_name().unwrap().to_string_lossy());
            out.push((name, std::fs::read_to_string(&p).unwrap()));
        }
    }
    out
}

/// The words of `text` made of `[A-Za-z0-9_.{}-]` that satisfy `keep`; words with capitals
/// (the shared finite-element files, `table1_r6_T40.csv`) are not gearmesh's.
fn words(text: &str, keep: impl Fn(&str) -> bool) -> BTreeSet<String> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || "_.{}-".contains(c)))
        .map(|w| w.trim_matches(|c| c == '.' || c == '-'))
        .filter(|w| !w.chars().any(|c| c.is_ascii_uppercase()))
        .filter(|w| keep(w))
        .map(String::from)
        .collect()
}

/// Every file name of every folder below `dir`.
fn names_below(dir: &Path, out: &mut BTreeSet<String>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            names_below(&p, out);
        } else {
            out.insert(p.file_name().unwrap().to_string_lossy().into_owned());
        }
    }
}

/// Runs `args` in `dir`; the command must succeed.
fn ok(dir: &Path, args: &[&str]) {
    let out = gearmesh(args, dir);
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
}

/// The files real runs write.
fn produced() -> BTreeSet<String> {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let ex = |name: &str| root().join("examples").join(name).display().to_string();
    let single = d.join("single.toml");
    std::fs::write(
        &single,
        format!("{TABLE1}[dynamics]\nspeed_rpm = 3000.0\nhistory_speeds_rpm = [3000.0]\n"),
    )
    .unwrap();
    let runs: Vec<Vec<String>> = vec![
        vec![
            "run".into(),
            "-o".into(),
            "a".into(),
            "--export".into(),
            "fourier:10".into(),
            "--export".into(),
            "table".into(),
        ],
        vec![
            "run".into(),
            "-o".into(),
            "b".into(),
            "--format".into(),
            "json".into(),
        ],
        vec![
            "run".into(),
            "-o".into(),
            "c".into(),
            "--format".into(),
            "parquet".into(),
        ],
        vec![
            "run".into(),
            ex("dynamics_table1.toml"),
            "-o".into(),
            "d".into(),
        ],
        vec![
            "run".into(),
            single.display().to_string(),
            "-o".into(),
            "e".into(),
        ],
        vec![
            "run".into(),
            ex("cracked_tooth.toml"),
            "-o".into(),
            "f".into(),
        ],
        vec![
            "run".into(),
            ex("tolerance_relief.toml"),
            "-o".into(),
            "g".into(),
        ],
        vec![
            "run".into(),
            ex("tolerance_relief.toml"),
            "-o".into(),
            "g2".into(),
            "--format".into(),
            "parquet".into(),
            "--no-plots".into(),
        ],
        vec![
            "run".into(),
            ex("torque_study.toml"),
            "-o".into(),
            "h".into(),
        ],
        vec![
            "run".into(),
            ex("torque_study.toml"),
            "-o".into(),
            "h2".into(),
            "--format".into(),
            "parquet".into(),
            "--no-plots".into(),
        ],
        vec![
            "run".into(),
            ex("helical_automotive.toml"),
            "-o".into(),
            "i".into(),
        ],
        vec![
            "run".into(),
            ex("two_stage_unit.toml"),
            "-o".into(),
            "j".into(),
        ],
        vec![
            "check".into(),
            ex("high_contact_ratio.toml"),
            "--tooth-outline".into(),
            "k".into(),
        ],
        vec![
            "run".into(),
            ex("planetary_runup.toml"),
            "-o".into(),
            "m".into(),
        ],
        vec![
            "import".into(),
            ex("two_stage_unit.rexs"),
            "-o".into(),
            "l".into(),
        ],
    ];
    for args in &runs {
        let mut a: Vec<&str> = args.iter().map(String::as_str).collect();
        if a[0] == "run" {
            a.push("-q");
        }
        ok(d, &a);
    }
    let mut names = BTreeSet::new();
    names_below(d, &mut names);
    names
}

#[test]
fn every_documented_figure_and_file_exists() {
    let names = produced();
    let stems: BTreeSet<String> = names
        .iter()
        .filter_map(|n| n.rsplit_once('.').map(|(s, _)| s.to_string()))
        .collect();
    let mut missing = Vec::new();
    for (doc, text) in documents() {
        for fig in words(&text, |w| w.starts_with("fig_") && w.len() > 6) {
            let stem = fig.split('.').next().unwrap_or(&fig);
            // `fig_{a,b,c,d}_…` and `fig_x` shorthands name a set, not one file.
            if stem.contains('{') || stem.matches('_').count() < 2 {
                continue;
            }
            if !stems.contains(stem) {
                missing.push(format!("{doc}: figure {fig}"));
            }
        }
        for file in words(&text, |w| {
            let w = w.trim_start_matches('.');
            [".csv", ".json", ".parquet", ".txt"]
                .iter()
                .any(|e| w.ends_with(e))
                && !w.contains('/')
                && !w.contains('{')
        }) {
            if !names.contains(&file) && !names.contains(&format!(".{file}")) {
                missing.push(format!("{doc}: file {file}"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "documented but never written:\n{}",
        missing.join("\n")
    );
}

#[test]
fn every_documented_key_exists() {
    let tables = [
        "pair",
        "pinion",
        "gear",
        "load",
        "model",
        "sweep",
        "dynamics",
        "tolerance",
        "study",
        "profile_error",
    ];
    // The generated key reference: the engine's key table and the study keys.
    let reference = gearmesh_report::reference::keys_markdown();
    let known = |w: &str| {
        let generic = w
            .strip_prefix("pinion.")
            .or_else(|| w.strip_prefix("gear."))
            .map(|r| format!("{{gear}}.{r}"));
        let listed = |p: &str| {
            reference.contains(&format!("`{p}`"))
                || reference.contains(&format!("`{p}."))
                || reference.contains(&format!("`{p}["))
        };
        gearmesh::keys::KEYS.iter().any(|k| {
            let is = |p: &str| k.path == p || k.path.starts_with(&format!("{p}."));
            is(w) || generic.as_deref().is_some_and(is)
        }) || listed(w)
            || generic.as_deref().is_some_and(listed)
    };
    let files = [
        ".csv", ".json", ".parquet", ".toml", ".rs", ".md", ".txt", ".svg", ".png",
    ];
    let mut missing = Vec::new();
    for (doc, text) in documents() {
        // Keys are quoted in backticks: `dynamics.speed_rpm`.
        for quoted in text.split('`').skip(1).step_by(2) {
            let w = quoted.split([' ', '=', '[']).next().unwrap_or("");
            let Some((table, rest)) = w.split_once('.') else {
                continue;
            };
            let plain = rest
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || "_.".contains(c));
            if !tables.contains(&table)
                || !plain
                || rest.is_empty()
                || files.iter().any(|e| w.ends_with(e))
            {
                continue;
            }
            if !known(w) {
                missing.push(format!("{doc}: key {w}"));
            }
        }
    }
    missing.sort();
    missing.dedup();
    assert!(
        missing.is_empty(),
        "documented keys the engine does not know:\n{}",
        missing.join("\n")
    );
}
