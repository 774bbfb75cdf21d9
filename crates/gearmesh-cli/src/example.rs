//! `gearmesh example`: a complete, commented input file generated from
//! [`gearmesh::keys::KEYS`], every key with its default and unit. Its active lines are the
//! built-in default case (the paper's Table 1 pair), so the output runs unchanged; optional
//! tables are shown commented out with an example value.

use gearmesh::keys::KEYS;
use gearmesh::InputSpec;

/// Example values for keys that the default case leaves out (shown commented out); otherwise
/// the documented default when it is a TOML value.
fn example_value<'a>(key: &str, default: &'a str) -> &'a str {
    let last = key.rsplit('.').next().unwrap_or(key);
    let documented = || {
        toml::from_str::<toml::Table>(&format!("v = {default}"))
            .map(|_| default)
            .unwrap_or("…")
    };
    // Fault tables (docs/model.md §19) share last components with other keys.
    for (suffix, value) in [
        ("crack.tooth", "3"),
        ("crack.depth_mm", "0.5"),
        ("crack.width_mm", "10.0"),
        ("spall.tooth", "5"),
        ("spall.start_roll_mm", "6.0"),
        ("spall.length_mm", "0.6"),
        ("spall.width_mm", "8.0"),
        ("spall.depth_um", "5.0"),
        ("broken_tooth.tooth", "9"),
        ("broken_tooth.fraction", "0.2"),
    ] {
        if key.ends_with(suffix) {
            return value;
        }
    }
    match last {
        "center_distance_mm" => "40.0",
        "rim_outer_radius_mm" => "48.0",
        "amplitude_um" => "10.0",
        "length_mm" => "0.5",
        "length_measure" => "\"radial\"",
        "shape" => "\"linear\"",
        "roll_mm" => "[7.0, 8.0, 9.0]",
        "radius_mm" => "[19.5, 20.0, 20.5]",
        "deviation_um" => "[0.0, 1.0, 3.0]",
        "harmonics" => "[{ order = 1, amplitude_um = 1.0, phase_rad = 0.0 }]",
        "samples" => "1000",
        // [model] keys whose default comes from model.fidelity: the paper's values.
        "contact" => "\"nonlinear\"",
        "tooth_modulus" => "\"E\"",
        "tooth_form" => "\"chen_shao\"",
        "extended_contact" => "false",
        "slices" => "30",
        // One value per tooth of the default case (z = 40).
        "cumulative_um" => "[0.0, 0.8, 1.9, 2.4, 2.1, 1.0, -0.4, -1.2, 0.0, 0.8, 1.9, 2.4, 2.1, 1.0, -0.4, -1.2, 0.0, 0.8, 1.9, 2.4, 2.1, 1.0, -0.4, -1.2, 0.0, 0.8, 1.9, 2.4, 2.1, 1.0, -0.4, -1.2, 0.0, 0.8, 1.9, 2.4, 2.1, 1.0, -0.4, -1.2]",
        "single_um" => "[…one value per tooth, summing to 0…]",
        "tooth" => "[{ index = 7, tip_relief = { amplitude_um = 14.0, length_mm = 0.3 } }]",
        "speed_rpm" => "[1000.0, 2000.0, 3000.0]",
        "pinion_inertia_kg_m2" | "gear_inertia_kg_m2" => "4.0e-5",
        "pinion_mass_kg" | "gear_mass_kg" => "0.18",
        "steps_per_mesh_cycle" => "360",
        "bearing_stiffness_n_per_m" => "5.0e8",
        "spectrum_speed_rpm" => "2000.0",
        "history_speeds_rpm" => "[1000.0, 3000.0]",
        "iso_tip_relief_um" => "10.0",
        "vary" => "[{ parameter = \"pinion.tip_relief.amplitude_um\", distribution = \"uniform\", low = 8.0, high = 16.0 }]",
        _ => documented(),
    }
}

fn get<'a>(table: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut parts = key.split('.');
    let mut v = table.get(parts.next()?)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}

/// The commented example file.
pub fn example_toml() -> String {
    let defaults = toml::Table::try_from(InputSpec::paper_table1()).unwrap_or_default();
    // (table, key, doc line) in KEYS order, `{gear}` expanded per gear.
    let mut entries: Vec<(String, String, String, String, &str)> = Vec::new();
    let mut order: Vec<String> = Vec::new();
    for k in KEYS {
        let concrete: Vec<String> = if k.path.contains("{gear}") {
            vec![
                k.path.replace("{gear}", "pinion"),
                k.path.replace("{gear}", "gear"),
            ]
        } else {
            vec![k.path.to_string()]
        };
        for path in concrete {
            let (table, key) = path.rsplit_once('.').unwrap_or(("", &path));
            if !order.iter().any(|t| t == table) {
                order.push(table.to_string());
            }
            entries.push((
                table.to_string(),
                key.to_string(),
                path.clone(),
                match k.range {
                    Some(r) => format!("{}; default: {}; range: {r}", k.doc, k.default),
                    None => format!("{}; default: {}", k.doc, k.default),
                },
                k.default,
            ));
        }
    }
    // Sub-tables follow their parent table.
    let top = |t: &str| t.split('.').next().unwrap_or(t).to_string();
    let mut tops: Vec<String> = Vec::new();
    for t in &order {
        if !tops.contains(&top(t)) {
            tops.push(top(t));
        }
    }
    let mut out = String::from(
        "# gearmesh input file: every key with its default and unit, generated from\n\
         # gearmesh::keys::KEYS (`gearmesh example`). Keys marked `required` must be given; the\n\
         # others may be left out. The active lines are the built-in default case (the paper's\n\
         # Table 1 pair, Chen et al. 2020), so this file runs unchanged: `gearmesh run FILE`.\n\
         # Commented-out tables are optional; remove the leading `# ` to use them.\n",
    );
    for t0 in &tops {
        for table in order.iter().filter(|t| top(t) == *t0) {
            let rows: Vec<_> = entries.iter().filter(|e| &e.0 == table).collect();
            let active = rows.iter().any(|e| get(&defaults, &e.2).is_some());
            let c = if active { "" } else { "# " };
            out.push_str(&format!("\n{c}[{table}]\n"));
            for (_, key, path, doc, default) in rows {
                out.push_str(&format!("# {doc}\n"));
                match get(&defaults, path) {
                    Some(v) => out.push_str(&format!("{key} = {v}\n")),
                    None => out.push_str(&format!("# {key} = {}\n", example_value(path, default))),
                }
            }
        }
    }
    out.push_str(
        "\n# [study]\n\
         # One parameter study: `key` is any dotted key above, each of `values` (1 to 16) replaces\n\
         # it in turn; the run overlays the variants in one figure set and writes study.csv and\n\
         # study_summary.csv.\n\
         # key = \"load.torque_nm\"\n\
         # values = [20, 40, 80, 120]\n",
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The example parses, validates, and is exactly the built-in default case.
    #[test]
    fn example_is_the_default_case() {
        let text = example_toml();
        let spec = gearmesh::parse_toml(&text).unwrap();
        assert_eq!(spec, InputSpec::paper_table1());
        gearmesh::Analysis::try_from(&spec).unwrap();
    }

    /// Every documented key appears, active or commented.
    #[test]
    fn example_names_every_key() {
        let text = example_toml();
        for k in gearmesh::keys::known_keys() {
            let (table, key) = k.rsplit_once('.').unwrap();
            assert!(text.contains(&format!("[{table}]")), "table of {k}");
            assert!(
                text.contains(&format!("\n{key} = ")) || text.contains(&format!("\n# {key} = ")),
                "{k}"
            );
        }
    }

    /// Uncommenting every optional table still gives a valid input (the examples are sane).
    #[test]
    fn uncommented_example_is_valid() {
        // The rack tables belong to the generated tooth form only: leave them commented. So are
        // the lead tables (they need face slicing, which the fault tables exclude; docs/model.md
        // §22.5).
        let mut in_rack = false;
        let text: String = example_toml()
            .lines()
            .filter(|l| {
                if l.starts_with("# [") || l.starts_with('[') {
                    in_rack = l.ends_with(".rack]")
                        || l.ends_with(".lead_crowning]")
                        || l.ends_with(".end_relief]")
                        || l.ends_with(".misalignment]");
                }
                !in_rack
            })
            .filter(|l| {
                !l.starts_with("# slices = ")
                    && !l.contains("radius_mm = [")
                    && !l.contains("single_um = [")
                    // A spall's depth belongs to a spall across the whole face only.
                    && !l.contains("depth_um = ")
                    // Only an internal gear has a rim radius.
                    && !l.contains("rim_outer_radius_mm = ")
                    && !l.starts_with("# [study]")
            })
            .map(|l| {
                let t = l.strip_prefix("# ").unwrap_or(l);
                if t.starts_with('[') || t.contains(" = ") && !t.contains(';') {
                    t
                } else {
                    ""
                }
            })
            .filter(|l| !l.starts_with("key =") && !l.starts_with("values ="))
            .collect::<Vec<_>>()
            .join("\n");
        gearmesh::Analysis::from_toml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    }
}
