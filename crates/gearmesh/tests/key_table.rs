//! The key table `gearmesh::keys::KEYS` cannot drift from the code: every literal default is what
//! an input without the key gives, every fixed range is the one the checks apply and quote (and
//! the one docs/input.md lists), and `ModelSettings::default()` is the documented default model.

mod common;

use std::path::Path;

use gearmesh::keys::KEYS;
use gearmesh::spec::parse_toml;
use gearmesh::{Analysis, InputSpec, ModelSettings};

/// Keys a table needs before serde can fill in the defaults of the others.
fn fillers(table: &str) -> &'static str {
    match table {
        "pinion.crack" | "gear.crack" => "tooth = 1\ndepth_mm = 0.1\n",
        "pinion.spall" | "gear.spall" => {
            "tooth = 1\nstart_roll_mm = 7.0\nlength_mm = 0.5\nwidth_mm = 5.0\n"
        }
        "pinion.broken_tooth" | "gear.broken_tooth" => "tooth = 1\nfraction = 0.5\n",
        "tolerance" => "samples = 1\nvary = []\n",
        _ => "",
    }
}

/// A TOML literal default (`20.0`, `"radial"`, `true`, `[]`), as opposed to words such as
/// "required" or "from fidelity (…)".
fn is_literal(default: &str) -> bool {
    default.parse::<f64>().is_ok()
        || default.starts_with('"')
        || default.starts_with('[')
        || default == "true"
        || default == "false"
}

/// Every concrete path of a key (`{gear}` for both gears).
fn concrete(path: &str) -> Vec<String> {
    if path.contains("{gear}") {
        vec![
            path.replace("{gear}", "pinion"),
            path.replace("{gear}", "gear"),
        ]
    } else {
        vec![path.to_string()]
    }
}

#[test]
fn every_literal_default_is_what_an_input_without_the_key_gives() {
    let mut checked = 0;
    for k in KEYS.iter().filter(|k| is_literal(k.default)) {
        for path in concrete(k.path) {
            let (table, key) = path.rsplit_once('.').unwrap();
            let base = format!("[{table}]\n{}", fillers(table));
            let without = parse_toml(&base).unwrap_or_else(|e| panic!("{path}: {e}"));
            let with = parse_toml(&format!("{base}{key} = {}\n", k.default))
                .unwrap_or_else(|e| panic!("{path} = {}: {e}", k.default));
            assert_eq!(
                without, with,
                "{path}: the documented default {} is not the default of the input",
                k.default
            );
            checked += 1;
        }
    }
    assert!(checked > 60, "only {checked} defaults checked");
}

#[test]
fn model_settings_default_is_the_documented_model() {
    let d = serde_json::to_value(ModelSettings::default()).unwrap();
    let mut checked = 0;
    for k in KEYS.iter().filter(|k| k.path.starts_with("model.")) {
        let field = &k.path["model.".len()..];
        let Some(value) = d.get(field) else { continue };
        // A preset key documents the paper preset's value: `from fidelity (paper: "E", …)`.
        let documented = match k.default.strip_prefix("from fidelity (paper: ") {
            Some(rest) => rest.split(',').next().unwrap(),
            None if field == "slices" => "1",
            None => k.default,
        };
        let documented: serde_json::Value = serde_json::from_str(documented)
            .unwrap_or_else(|e| panic!("{}: default {documented}: {e}", k.path));
        assert_eq!(*value, documented, "ModelSettings::default().{field}");
        checked += 1;
    }
    assert_eq!(
        checked, 9,
        "every field of ModelSettings is a documented model key"
    );
    // And the analysis of an input that sets no model key has exactly these settings.
    let a = Analysis::try_from(&InputSpec::paper_table1()).unwrap();
    assert_eq!(*a.settings(), ModelSettings::default());
}

#[test]
fn docs_input_lists_every_fixed_range_of_the_table() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let docs = std::fs::read_to_string(root.join("docs/input.md")).unwrap();
    for k in KEYS {
        let Some(r) = k.range else { continue };
        let row = format!("| `{}` |", k.path);
        let line = docs
            .lines()
            .find(|l| l.starts_with(&row))
            .unwrap_or_else(|| panic!("docs/input.md §2 has no row for {}", k.path));
        assert!(
            line.contains(&r.to_string()),
            "docs/input.md: {} must show the range {r} of keys::KEYS: {line}",
            k.path
        );
    }
}

/// A value outside `r`: above a finite upper end, else below the lower one.
fn outside(r: gearmesh::keys::Range) -> f64 {
    if r.hi().is_finite() {
        r.hi() * 2.0 + 1.0
    } else {
        r.lo() - 1.0
    }
}

/// `text` with `key = value` in `[table]`, in place of the key's line there if it has one.
fn set(text: &str, table: &str, key: &str, value: &str) -> String {
    let header = format!("[{table}]");
    let mut inside = false;
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with('[') {
            inside = line == header;
        } else if inside && line.starts_with(&format!("{key} = ")) {
            continue;
        }
        out.push_str(line);
        out.push('\n');
        if line == header {
            out.push_str(&format!("{key} = {value}\n"));
        }
    }
    out
}

#[test]
fn the_checks_refuse_outside_the_table_range_and_quote_it() {
    let base = common::TABLE1;
    let mut checked = 0;
    for k in KEYS {
        let Some(r) = k.range else { continue };
        // Only the gear can be a ring.
        let side = if k.path.ends_with("rim_outer_radius_mm") {
            "gear"
        } else {
            "pinion"
        };
        let path = k.path.replace("{gear}", side);
        let (table, key) = path.rsplit_once('.').unwrap();
        let base = if side == "gear" {
            base.replace(
                "[gear]\nteeth = 40\nbore_radius_mm = 6.0\n",
                "[gear]\ninternal = true\nteeth = 80\n",
            )
        } else {
            base.to_string()
        };
        let integer = matches!(
            gearmesh::keys::expected_type(&path),
            Some(gearmesh::keys::Expected::Integer)
        );
        let list = matches!(
            gearmesh::keys::expected_type(&path),
            Some(gearmesh::keys::Expected::Numbers)
        );
        let v = outside(r);
        let value = if integer {
            format!("{}", v as i64)
        } else if list {
            format!("[{v:?}]")
        } else {
            format!("{v:?}")
        };
        // A list's entries are quoted by index.
        let quoted = if list {
            format!("{path}[0] = ")
        } else {
            format!("{path} = ")
        };
        // The key's own table after the base (TOML allows a table and a key once: merge into it,
        // replacing the base's value).
        let text = if base.contains(&format!("[{table}]\n")) {
            set(&base, table, key, &value)
        } else {
            let extra = match table {
                "pinion.tip_relief" if key != "length_mm" => "length_mm = 0.3\n",
                "pinion.end_relief" => "length_mm = 1.0\n",
                "pinion.crack" => "tooth = 1\ndepth_mm = 0.1\n",
                "pinion.spall" if key != "length_mm" => {
                    "tooth = 1\nstart_roll_mm = 7.0\nlength_mm = 0.5\nwidth_mm = 20.0\n"
                }
                "pinion.spall" => "tooth = 1\nstart_roll_mm = 7.0\nwidth_mm = 20.0\n",
                "pinion.broken_tooth" => "tooth = 1\n",
                "tolerance" => {
                    "vary = [{ parameter = \"pinion.tip_relief.amplitude_um\", distribution = \"uniform\", low = 1.0, high = 2.0 }]\n"
                }
                _ => "",
            };
            let mut t = format!("{base}[{table}]\n{extra}{key} = {value}\n");
            if table == "pinion.rack" {
                t.push_str("[model]\ntooth_form = \"generated\"\n");
            }
            t
        };
        let e = Analysis::from_toml(&text)
            .map(|_| ())
            .expect_err(&format!("{path} = {value} accepted:\n{text}"))
            .to_string();
        assert!(
            e.contains(&quoted) && e.contains(&format!(" in {r}")),
            "{path} = {value}: the message must quote the range {r}:\n{e}"
        );
        checked += 1;
    }
    assert_eq!(checked, KEYS.iter().filter(|k| k.range.is_some()).count());
}
