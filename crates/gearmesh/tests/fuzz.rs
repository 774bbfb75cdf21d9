//! Fuzzing the input parser and validation with proptest (stable toolchain, bounded): arbitrary
//! bytes, token soup close to TOML, and well-formed TOML built from the known keys with values of
//! every type (including nan, ±inf, extremes). Each must return a result or an error — never
//! panic, never hang — and an accepted input must run (8 positions) to finite numbers or to an
//! error. A fixed seed makes every run test the same inputs.
//!
//! | test | cases | input |
//! |---|---|---|
//! | `arbitrary_bytes` | 2000 | up to 600 random bytes (lossy UTF-8) |
//! | `token_soup` | 2000 | up to 80 tokens: section headers, known keys, `=`, values, brackets, quotes, newlines |
//! | `known_keys_with_arbitrary_values` | 1500 | a table of random known keys, each with a random value of a random type |
//! | `near_valid_designs` | 500 | the Table 1 input with 1–4 keys set to values of the right type, mostly near the default, sometimes special (reaches the engine) |
//! | `near_valid_designs_reach_the_engine` | 500 | at least 20 % of `near_valid_designs` inputs are accepted and run (measured: 178 of 500) |
//! | `corpus` | every file in `tests/data/fuzz_corpus/` | regression inputs; `ok_*` must be accepted and run, `err_*` refused (naming the key of an `# expect-key:` first line) |
//!
//! The whole file runs in about 2.5 s at the test profile (measured 2.4 s).

mod common;

use std::path::Path;

use gearmesh::keys::known_keys;
use gearmesh::spec::parse_toml;
use gearmesh::{Analysis, InputError, Sweep};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngSeed, TestRunner};

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(0xf022),
        failure_persistence: None,
        ..Config::default()
    }
}

/// Parses, validates and, when accepted, runs a short sweep (a solver error is an allowed outcome).
/// Panics (the failure proptest looks for) if an accepted run yields a non-finite number.
fn exercise(text: &str) -> Result<(), InputError> {
    let spec = parse_toml(text)?;
    Analysis::try_from(&spec)?;
    // Accepted: run it on a short sweep, re-validated with 8 positions of one mesh cycle (the
    // tolerance study, which may need a longer span, is not run here).
    let mut short = spec.clone();
    short.sweep = gearmesh::spec::SweepSpec {
        positions_per_cycle: 8,
        cycles: 1,
        span: gearmesh::mesh_cycle::Span::MeshCycle,
    };
    short.tolerance = None;
    let analysis =
        Analysis::try_from(&short).expect("an accepted input stays valid on a short sweep");
    assert_eq!(*analysis.sweep(), Sweep::cycles(8, 1));
    if let Ok(run) = analysis.run() {
        for p in &run.points {
            let r = &p.result;
            assert!(
                r.k_mesh.is_finite() && r.k_mesh > 0.0 && r.lste.is_finite() && r.nste.is_finite(),
                "non-finite result for accepted input:\n{text}"
            );
            for pr in r.pairs() {
                assert!(pr.force.is_finite() && pr.force >= 0.0);
            }
        }
        let s = &run.summary;
        assert!(s.k_mesh_mean_n_per_m.is_finite() && s.lste_pp_um.is_finite());
    }
    Ok(())
}

/// Every problem of a refusal names a key and says something.
fn well_formed(e: &InputError) {
    assert!(!e.problems.is_empty());
    for p in &e.problems {
        assert!(!p.key.is_empty() && !p.message.is_empty(), "{p:?}");
        let _ = p.to_string();
    }
    let _ = e.to_string();
}

fn check(text: &str) {
    if let Err(e) = exercise(text) {
        well_formed(&e);
    }
}

const SECTIONS: &[&str] = &[
    "[pair]",
    "[pinion]",
    "[gear]",
    "[load]",
    "[model]",
    "[sweep]",
    "[pinion.tip_relief]",
    "[gear.tip_relief]",
    "[pinion.profile_deviation]",
    "[[profile_error.harmonics]]",
    "[study]",
];

const VALUES: &[&str] = &[
    "1.0",
    "0",
    "-1",
    "40",
    "12",
    "0.5",
    "1e308",
    "-1e308",
    "1e-320",
    "nan",
    "-nan",
    "inf",
    "-inf",
    "true",
    "\"radial\"",
    "\"linear\"",
    "\"nonlinear\"",
    "\"E\"",
    "\"x\"",
    "[]",
    "[1.0, 2.0]",
    "[1, \"a\"]",
    "{}",
    "{ order = 2 }",
    "9223372036854775807",
    "-9223372036854775808",
    "1979-05-27",
    "'lit'",
    "\"\"\"multi\"\"\"",
    "0x10",
    "1_000",
];

const PUNCT: &[&str] = &[
    "=", "\n", " ", ".", "[", "]", "[[", "]]", "{", "}", ",", "#", "\"", "'", "\\", "é", "\u{0}",
];

fn token() -> impl Strategy<Value = String> {
    let keys: Vec<String> = known_keys()
        .into_iter()
        .flat_map(|k| {
            let leaf = k.rsplit('.').next().unwrap_or_default().to_string();
            [k, leaf]
        })
        .collect();
    prop_oneof![
        proptest::sample::select(SECTIONS).prop_map(String::from),
        proptest::sample::select(keys),
        proptest::sample::select(VALUES).prop_map(String::from),
        proptest::sample::select(PUNCT).prop_map(String::from),
        "[a-z_]{1,12}",
    ]
}

/// A random TOML value of a random type.
fn value() -> impl Strategy<Value = toml::Value> {
    let float = prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(1e-300),
        Just(1e300),
        Just(f64::MAX),
        Just(f64::MIN_POSITIVE),
        -10.0..10.0f64,
        -1e6..1e6f64,
        0.0..200.0f64,
    ];
    let leaf = prop_oneof![
        float.prop_map(toml::Value::Float),
        prop_oneof![any::<i64>(), -5i64..200].prop_map(toml::Value::Integer),
        any::<bool>().prop_map(toml::Value::Boolean),
        prop_oneof![
            Just("radial".to_string()),
            Just("line_of_action".to_string()),
            Just("profile_arc".to_string()),
            Just("parabolic".to_string()),
            Just("linear".to_string()),
            Just("sainsot2004".to_string()),
            Just("plane_strain".to_string()),
            Just("reference".to_string()),
            Just("loaded_flank".to_string()),
            ".{0,8}",
        ]
        .prop_map(toml::Value::String),
    ];
    leaf.prop_recursive(2, 12, 4, |inner| {
        prop_oneof![
            proptest::collection::vec(inner.clone(), 0..4).prop_map(toml::Value::Array),
            proptest::collection::btree_map("[a-z_]{1,8}", inner, 0..3)
                .prop_map(|m| toml::Value::Table(m.into_iter().collect())),
        ]
    })
}

/// Inserts `v` at the dotted `path` of `t`, creating tables on the way (skips a path blocked by
/// a non-table value).
fn insert(t: &mut toml::Table, path: &str, v: toml::Value) {
    let mut parts: Vec<&str> = path.split('.').collect();
    let last = parts.pop().unwrap_or_default();
    let mut cur = t;
    for p in parts {
        let entry = cur
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        match entry {
            toml::Value::Table(next) => cur = next,
            _ => return,
        }
    }
    cur.insert(last.to_string(), v);
}

fn harmonic() -> impl Strategy<Value = toml::Value> {
    (value(), value(), value(), 0usize..4).prop_map(|(o, a, p, drop)| {
        let mut t = toml::Table::new();
        for (i, (k, v)) in [("order", o), ("amplitude_um", a), ("phase_rad", p)]
            .into_iter()
            .enumerate()
        {
            if i != drop {
                t.insert(k.into(), v);
            }
        }
        toml::Value::Table(t)
    })
}

fn table1_table() -> toml::Table {
    toml::from_str(&format!(
        "{}[sweep]\npositions_per_cycle = 8\n",
        common::TABLE1
    ))
    .unwrap()
}

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn arbitrary_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        check(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn token_soup(tokens in proptest::collection::vec(token(), 0..80)) {
        check(&tokens.concat());
    }
}

proptest! {
    #![proptest_config(config(1500))]

    #[test]
    fn known_keys_with_arbitrary_values(
        entries in proptest::collection::vec(
            (proptest::sample::select(known_keys()), value()), 0..14),
        harmonics in proptest::option::of(proptest::collection::vec(harmonic(), 0..3)),
    ) {
        let mut t = toml::Table::new();
        for (k, v) in entries {
            insert(&mut t, &k, v);
        }
        if let Some(h) = harmonics {
            insert(&mut t, "profile_error.harmonics", toml::Value::Array(h));
        }
        if let Ok(text) = toml::to_string(&t) {
            check(&text);
        }
    }
}

/// Every leaf of the Table 1 input with its typed default (dotted path, value).
fn leaves() -> Vec<(String, toml::Value)> {
    fn walk(prefix: &str, t: &toml::Table, out: &mut Vec<(String, toml::Value)>) {
        for (k, v) in t {
            let path = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                toml::Value::Table(sub) => walk(&path, sub, out),
                _ => out.push((path, v.clone())),
            }
        }
    }
    let mut out = Vec::new();
    walk("", &table1_table(), &mut out);
    let full = toml::Table::try_from(gearmesh::InputSpec::paper_table1()).unwrap();
    walk("", &full, &mut out);
    out.push(("pair.center_distance_mm".into(), toml::Value::Float(40.0)));
    out.push((
        "pinion.tip_relief.amplitude_um".into(),
        toml::Value::Float(12.0),
    ));
    out.push((
        "pinion.tip_relief.length_mm".into(),
        toml::Value::Float(0.3),
    ));
    out.push((
        "gear.tip_relief.amplitude_um".into(),
        toml::Value::Float(12.0),
    ));
    out.push(("gear.tip_relief.length_mm".into(), toml::Value::Float(0.3)));
    out
}

/// A value of the same type as `default`, usually near it: floats scaled by [0, 2.5) or shifted
/// by [−1, 1), sometimes special (nan, ±inf, 0, huge); integers shifted; enum strings replaced by
/// another variant name.
fn perturb(default: &toml::Value, r: f64, q: f64, choice: u8) -> toml::Value {
    const NAMES: &[&str] = &[
        "radial",
        "line_of_action",
        "profile_arc",
        "linear",
        "parabolic",
        "nonlinear",
        "sainsot2004",
        "xie2018",
        "E",
        "plane_strain",
        "opposite",
        "loaded_flank",
        "reference",
        "interpolated",
    ];
    match default {
        toml::Value::Float(d) => toml::Value::Float(match choice % 10 {
            0 => [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, 1e300][(q * 5.0) as usize % 5],
            1..=4 => d + 2.0 * r - 1.0,
            _ => d * 2.5 * r,
        }),
        toml::Value::Integer(d) => {
            toml::Value::Integer(d.saturating_add((r * 2.0 * (*d as f64 + 5.0)) as i64 - d))
        }
        toml::Value::Boolean(_) => toml::Value::Boolean(choice % 2 == 0),
        toml::Value::String(_) => {
            toml::Value::String(NAMES[(q * NAMES.len() as f64) as usize % NAMES.len()].into())
        }
        other => other.clone(),
    }
}

fn near_valid() -> impl Strategy<Value = String> {
    let leaves = leaves();
    let n = leaves.len();
    proptest::collection::vec((0..n, 0.0..1.0f64, 0.0..1.0f64, any::<u8>()), 1..5).prop_map(
        move |edits| {
            let mut t = table1_table();
            for (i, r, q, c) in edits {
                let (path, default) = &leaves[i];
                insert(&mut t, path, perturb(default, r, q, c));
            }
            toml::to_string(&t).unwrap_or_default()
        },
    )
}

proptest! {
    #![proptest_config(config(500))]

    #[test]
    fn near_valid_designs(text in near_valid()) {
        check(&text);
    }
}

#[test]
fn near_valid_designs_reach_the_engine() {
    let mut runner = TestRunner::new(config(1));
    let strategy = near_valid();
    let n = 500;
    let mut accepted = 0;
    for _ in 0..n {
        let text = strategy.new_tree(&mut runner).unwrap().current();
        accepted += usize::from(exercise(&text).is_ok());
    }
    eprintln!("near-valid designs accepted and run: {accepted} of {n}");
    assert!(5 * accepted >= n, "only {accepted} of {n} accepted");
}

#[test]
fn corpus() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz_corpus");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    names.sort();
    assert!(names.len() >= 20, "corpus has {} files", names.len());
    for path in names {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let bytes = std::fs::read(&path).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        let outcome = exercise(&text);
        if name.starts_with("ok_") {
            assert!(outcome.is_ok(), "{name}: refused: {}", outcome.unwrap_err());
        } else if name.starts_with("err_") {
            let e = outcome.expect_err(&name);
            well_formed(&e);
            // `# expect-key: K` on the first line: one of the problems names K.
            if let Some(key) = text
                .lines()
                .next()
                .and_then(|l| l.strip_prefix("# expect-key: "))
            {
                assert!(
                    e.problems.iter().any(|p| p.key == key.trim()),
                    "{name}: no problem for {key}: {e}"
                );
            }
        } else {
            panic!("corpus file {name} must start with ok_ or err_");
        }
    }
}
