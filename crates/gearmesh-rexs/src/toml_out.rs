//! One complete, commented gearmesh input per stage: every value with the REXS component and
//! attribute it came from, the defaults and placeholders named in the header.

use std::fmt::Write;

use crate::stage::{GearData, Stage, Unit};

/// Shortest decimal text that reads back as `v` (Rust's `Display` for f64), always with a
/// decimal point so that TOML reads a float.
fn num(v: f64) -> String {
    let s = format!("{v}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

pub use crate::stage::MAX_STUDY_VALUES;

/// The file name of stage `k` (1-based) in the output folder.
pub fn stage_file_name(k: usize, stage: &Stage) -> String {
    format!("stage{k}_rexs{}.toml", stage.id)
}

/// The gearmesh input of stage `k` (1-based) of `unit`, as TOML text with comments.
pub fn stage_toml(unit: &Unit, k: usize, source: &str) -> String {
    let s = &unit.stages[k - 1];
    let mut t = String::new();
    header(&mut t, unit, k, source);
    pair(&mut t, s);
    gear(&mut t, "pinion", &s.pinion);
    gear(&mut t, "gear", &s.gear);
    load(&mut t, s);
    defaults(&mut t);
    t
}

fn defaults(t: &mut String) {
    let _ = writeln!(
        t,
        "\n# Every other key keeps its default (`gearmesh example` lists them all), e.g."
    );
    let _ = writeln!(t, "# [model]");
    let _ = writeln!(t, "# fidelity = \"high\"   # Weber contact, generated tooth form (then the [*.rack] tables above apply)");
    let _ = writeln!(t, "# [sweep]");
    let _ = writeln!(t, "# positions_per_cycle = 360");
}

fn header(t: &mut String, unit: &Unit, k: usize, source: &str) {
    let s = &unit.stages[k - 1];
    let _ = writeln!(
        t,
        "# gearmesh input imported from {source} (REXS {}{})",
        unit.version,
        if unit.application.is_empty() {
            String::new()
        } else {
            format!(", written by {}", unit.application)
        }
    );
    let _ = writeln!(
        t,
        "# stage {k} of {}: cylindrical_stage {} \"{}\"{}",
        unit.stages.len(),
        s.id,
        s.name,
        if unit.name.is_empty() {
            String::new()
        } else {
            format!(" of gear unit \"{}\"", unit.name)
        }
    );
    let _ = writeln!(t, "# pinion = cylindrical_gear {} \"{}\" (z = {}), gear = cylindrical_gear {} \"{}\" (z = {})",
        s.pinion.id, s.pinion.name, s.pinion.teeth, s.gear.id, s.gear.name, s.gear.teeth);
    let _ = writeln!(
        t,
        "# The mapping of every key: docs/rexs.md. Check it with `gearmesh check FILE`."
    );
    if !s.notes.is_empty() {
        let _ = writeln!(
            t,
            "#\n# Import notes (defaults used, placeholders refused):"
        );
        for n in &s.notes {
            let _ = writeln!(t, "#   {n}");
        }
    }
    let _ = writeln!(t);
}

fn pair(t: &mut String, s: &Stage) {
    let _ = writeln!(t, "[pair]");
    let _ = writeln!(
        t,
        "# normal module m_n: cylindrical_gear {} normal_module",
        s.pinion.id
    );
    let _ = writeln!(t, "module_mm = {}", num(s.normal_module_mm));
    let _ = writeln!(
        t,
        "# normal pressure angle α_n: the gears' left flanks, normal_pressure_angle"
    );
    let _ = writeln!(t, "pressure_angle_deg = {}", num(s.pressure_angle_deg));
    let _ = writeln!(
        t,
        "# face width in mesh: {}",
        match s.face_offset_mm {
            Some(e) => format!(
                "b = {} and {} mm, face centres {} mm apart (support_vector along u_axis_vector)",
                s.pinion.face_width_mm,
                s.gear.face_width_mm,
                num(e)
            ),
            None => format!(
                "common_face_width or the smaller of face_width {} and {} mm",
                s.pinion.face_width_mm, s.gear.face_width_mm
            ),
        }
    );
    let _ = writeln!(t, "face_width_mm = {}", num(s.face_width_mm));
    let _ = writeln!(
        t,
        "# zero-backlash centre distance of these teeth (ISO 21771): a0 = {:.6} mm",
        s.zero_backlash_center_distance_mm
    );
    match s.center_distance_mm {
        Some(a) => {
            let _ = writeln!(t, "# cylindrical_stage {} center_distance", s.id);
            let _ = writeln!(t, "center_distance_mm = {}", num(a));
        }
        None => {
            let _ = writeln!(
                t,
                "# the file gives no center_distance: the zero-backlash distance is used"
            );
        }
    }
    if s.helix_angle_deg != 0.0 {
        let hand = if s.pinion.helix_deg > 0.0 {
            "right"
        } else {
            "left"
        };
        let _ = writeln!(
            t,
            "# helix_angle_reference_diameter: pinion {}° ({hand} hand), gear {}°",
            num(s.pinion.helix_deg),
            num(s.gear.helix_deg)
        );
        let _ = writeln!(t, "helix_angle_deg = {}", num(s.helix_angle_deg));
    }
    let _ = writeln!(t);
}

fn gear(t: &mut String, name: &str, g: &GearData) {
    let _ = writeln!(t, "[{name}]");
    let _ = writeln!(t, "# cylindrical_gear {} \"{}\"", g.id, g.name);
    let _ = writeln!(t, "teeth = {}", g.teeth);
    let _ = writeln!(t, "# addendum_modification_coefficient (left flank)");
    let _ = writeln!(t, "profile_shift = {}", num(g.profile_shift));
    let _ = writeln!(
        t,
        "# {}",
        match g.tip_diameter_mm {
            Some(da) => format!(
                "from tip_diameter d_a = {da} mm: h_a* = (d_a − d)/(2 m_n) − x, d = {:.6} mm",
                g.reference_diameter_mm()
            ),
            None => "no usable tip_diameter: the basic profile's addendum or the default".into(),
        }
    );
    let _ = writeln!(t, "addendum_coeff = {}", num(g.addendum_coeff));
    let _ = writeln!(t, "# {}", match g.root_diameter_mm {
        Some(df) => format!("from root_diameter d_f = {df} mm: c* = (d − d_f)/(2 m_n) + x − h_a*"),
        None => match &g.rack {
            Some(r) => format!("from the tool's addendum h_aP0* = {} (rack_shaped_tool {}): c* = h_aP0* − h_a*", r.tool_addendum, r.id),
            None => "no usable root_diameter or tool: the default".into(),
        },
    });
    let _ = writeln!(t, "tip_clearance_coeff = {}", num(g.tip_clearance_coeff));
    let _ = writeln!(
        t,
        "# inner_diameter / 2, or the default R_f/3 (see the notes above)"
    );
    let _ = writeln!(t, "bore_radius_mm = {}", num(g.bore_radius_mm));
    let _ = writeln!(
        t,
        "# {}",
        g.material
            .as_deref()
            .map_or("no material: steel".to_string(), |m| format!(
                "elastic_modulus, poisson_ratio of {m}"
            ))
    );
    let _ = writeln!(t, "youngs_modulus_mpa = {}", num(g.youngs_modulus_mpa));
    let _ = writeln!(t, "poisson_ratio = {}", num(g.poisson_ratio));
    if let Some(a) = g.thickness_allowance_mm {
        let _ = writeln!(t, "# chordal_tooth_thickness_upper_deviation A_sne = {a} mm (applied to the backlash, [dynamics] below)");
    }
    if let Some(s) = &g.tolerance_series {
        let _ = writeln!(
            t,
            "# DIN 3967 tooth-thickness deviation series {s} (tables not built in: not applied)"
        );
    }
    if let Some(r) = &g.rack {
        let _ = writeln!(
            t,
            "# rack_shaped_tool {}: for model.tooth_form = \"generated\" remove the leading `# `",
            r.id
        );
        let _ = writeln!(t, "# [{name}.rack]");
        let _ = writeln!(t, "# dedendum_coeff = {}", num(r.tool_addendum));
        if let Some(d) = r.tool_dedendum {
            let _ = writeln!(t, "# addendum_coeff = {}", num(d));
        }
        if let Some(rho) = r.tip_radius {
            let _ = writeln!(t, "# tip_radius_coeff = {}", num(rho));
        }
    }
    let _ = writeln!(t);
    if let Some(r) = &g.tip_relief {
        let _ = writeln!(
            t,
            "# tip_relief {}: tip_relief_depth, {}",
            r.id,
            if r.measure == "radial" {
                "length (d_a − tip_relief_datum_diameter)/2"
            } else {
                "tip_relief_datum_length (a roll length)"
            }
        );
        let _ = writeln!(t, "[{name}.tip_relief]");
        let _ = writeln!(t, "amplitude_um = {}", num(r.amplitude_um));
        let _ = writeln!(t, "length_mm = {}", num(r.length_mm));
        let _ = writeln!(t, "length_measure = \"{}\"", r.measure);
        let _ = writeln!(t, "shape = \"{}\"\n", r.shape);
    }
    if let Some(c) = g.crowning_um {
        let _ = writeln!(
            t,
            "# helix_crowning: helix_crowning_amount_datum_face / _non_datum_face"
        );
        let _ = writeln!(t, "[{name}.lead_crowning]\namplitude_um = {}\n", num(c));
    }
    if let Some(e) = &g.end_relief {
        let _ = writeln!(
            t,
            "# end_relief_datum_face / end_relief_non_datum_face: depth and length"
        );
        let _ = writeln!(
            t,
            "[{name}.end_relief]\namplitude_um = {}\nlength_mm = {}\n",
            num(e.amplitude_um),
            num(e.length_mm)
        );
    }
}

fn load(t: &mut String, s: &Stage) {
    let _ = writeln!(t, "[load]");
    let _ = writeln!(
        t,
        "# {}",
        if s.torque_given {
            "torque of the external load carried to this stage's pinion through the stage ratios (lossless)"
        } else {
            "no torque in the file: the default of docs/rexs.md (see the notes above)"
        }
    );
    let _ = writeln!(t, "torque_nm = {}", num((s.torque_nm * 1e9).round() / 1e9));
    let _ = writeln!(t);
    let mut torques: Vec<f64> = Vec::new();
    for c in &s.load_cases {
        let v = (c.torque_nm * 1e9).round() / 1e9;
        if v > 0.0 && !torques.contains(&v) && torques.len() < MAX_STUDY_VALUES {
            torques.push(v);
        }
    }
    if torques.len() > 1 {
        let _ = writeln!(t, "# the load spectrum as a study over the pinion torque:");
        for c in &s.load_cases {
            let _ = writeln!(
                t,
                "#   load case {}: {} N·m{}{}",
                c.id,
                num((c.torque_nm * 1e9).round() / 1e9),
                c.speed_rpm
                    .map(|n| format!(" at {} rpm", num((n * 1e6).round() / 1e6)))
                    .unwrap_or_default(),
                c.duration_percent
                    .map(|d| format!(", {} % of the time", num(d)))
                    .unwrap_or_default()
            );
        }
        let values: Vec<String> = torques.iter().map(|v| num(*v)).collect();
        let _ = writeln!(
            t,
            "[study]\nkey = \"load.torque_nm\"\nvalues = [{}]\n",
            values.join(", ")
        );
    }
    let mut speeds: Vec<f64> = s
        .load_cases
        .iter()
        .filter_map(|c| c.speed_rpm)
        .map(|n| (n * 1e6).round() / 1e6)
        .collect();
    if speeds.is_empty() {
        speeds.extend(s.speed_rpm.map(|n| (n * 1e6).round() / 1e6));
    }
    speeds.dedup();
    if !speeds.is_empty() || s.backlash_um.is_some() {
        let _ = writeln!(
            t,
            "# dynamics at the file's pinion speeds: remove the leading `# ` to run it"
        );
        let _ = writeln!(t, "# [dynamics]");
        if !speeds.is_empty() {
            let v: Vec<String> = speeds.iter().map(|v| num(*v)).collect();
            let _ = writeln!(t, "# speed_rpm = [{}]", v.join(", "));
        }
        if let Some(j) = s.backlash_um {
            let _ = writeln!(t, "# backlash along the line of action from the centre distance and the thickness allowances A_sne (docs/rexs.md)");
            let _ = writeln!(t, "# backlash_um = {}", num((j * 1e4).round() / 1e4));
        }
    }
}

/// Every note of the import (`import_notes.txt`), file-level first, then per stage.
pub fn notes_text(unit: &Unit, source: &str) -> String {
    let mut t = format!(
        "gearmesh import of {source} (REXS {}{})\n\n",
        unit.version,
        if unit.application.is_empty() {
            String::new()
        } else {
            format!(", written by {}", unit.application)
        }
    );
    for n in &unit.notes {
        t.push_str(&format!("{n}\n"));
    }
    for (k, s) in unit.stages.iter().enumerate() {
        t.push_str(&format!(
            "\nstage {} ({}): cylindrical_stage {} \"{}\"\n",
            k + 1,
            stage_file_name(k + 1, s),
            s.id,
            s.name
        ));
        for n in &s.notes {
            t.push_str(&format!("  {n}\n"));
        }
    }
    for (k, s) in unit.planetary.iter().enumerate() {
        t.push_str(&format!(
            "\nstage {} ({}): planetary_stage {} \"{}\", a [planetary] set (docs/input.md §8)\n",
            unit.stages.len() + k + 1,
            planetary_file_name(unit, k + 1),
            s.id,
            s.name
        ));
        for n in &s.notes {
            t.push_str(&format!("  {n}\n"));
        }
    }
    t
}

/// The file name of the unit input written by `gearmesh import --unit`.
pub const UNIT_FILE: &str = "unit.toml";

/// Relative tolerance of the check that the stages form one chain (the file's torques, carried
/// by the import in f64, against the chain's ratios).
const CHAIN_TOLERANCE: f64 = 1e-9;

/// Checks that `unit`'s stages, in order, form one chain: stage k + 1's pinion torque (and
/// speed) is stage k's times its ratio z2/z1 (over z2/z1) wherever the file gives both. The
/// unit input of gearmesh models exactly that chain (docs/input.md §7).
fn check_chain(unit: &Unit) -> Result<(), String> {
    for (k, w) in unit.stages.windows(2).enumerate() {
        let (a, b) = (&w[0], &w[1]);
        let u = f64::from(a.gear.teeth) / f64::from(a.pinion.teeth);
        let off = |x: f64, y: f64| (x - y).abs() > CHAIN_TOLERANCE * y.abs();
        let torque = a.torque_given && b.torque_given && off(a.torque_nm * u, b.torque_nm);
        let speed = matches!((a.speed_rpm, b.speed_rpm), (Some(x), Some(y)) if off(x / u, y));
        if torque || speed {
            return Err(format!(
                "stage {} (cylindrical_stage {}) is not driven by stage {}'s gear: its pinion torque {} N·m is not {} N·m × {}/{} (or its speed not the carried one); a gearmesh unit is one chain of stages, input first: import without --unit and run the stages one by one",
                k + 2, b.id, k + 1, num(b.torque_nm), num(a.torque_nm), a.gear.teeth, a.pinion.teeth
            ));
        }
    }
    Ok(())
}

/// The unit input of `gearmesh import --unit` (`unit.toml`): one `[[stage]]` per stage file,
/// input first, with the input torque and speed of the first stage's pinion from the file's
/// loads (where given). An error when the stages do not form one chain ([`check_chain`]).
pub fn unit_toml(unit: &Unit, source: &str) -> Result<String, String> {
    check_chain(unit)?;
    let first = unit.stages.first().ok_or("no stage to write")?;
    let mut t = String::new();
    let _ = writeln!(t, "# gearmesh gear unit imported from {source} (REXS {}): {} cylindrical stage(s), input first", unit.version, unit.stages.len());
    let _ = writeln!(t, "# Run it with `gearmesh run unit.toml -o OUT`: every stage at its own torque and speed, carried");
    let _ = writeln!(t, "# through the ratios (ideal, lossless: T_k+1 = T_k z2/z1, n_k+1 = n_k z1/z2), one sub-folder per");
    let _ = writeln!(t, "# stage and unit_summary.csv (docs/input.md §7). The stage files' own [study] (a load spectrum)");
    let _ = writeln!(
        t,
        "# is not run in the unit: run a stage file alone for it.\n"
    );
    let _ = writeln!(t, "[unit]");
    let name = if unit.name.is_empty() {
        source
    } else {
        &unit.name
    };
    let _ = writeln!(t, "name = {}", toml_string(name));
    let _ = writeln!(
        t,
        "# {}",
        if first.torque_given {
            "the file's torque at the first stage's pinion (external_load torque_around_u_axis, carried)"
        } else {
            "no torque in the file: the first stage's default (100 N/mm · b · d_1/2, see its notes)"
        }
    );
    let _ = writeln!(t, "input_torque_nm = {}", num(first.torque_nm));
    match first.speed_rpm {
        Some(n) => {
            let _ = writeln!(
                t,
                "# shaft rotational_speed, carried to the first stage's pinion"
            );
            let _ = writeln!(t, "input_speed_rpm = {}", num((n * 1e6).round() / 1e6));
        }
        None => {
            let _ = writeln!(t, "# no speed in the file: give the input speed for the mesh frequencies and [dynamics]");
            let _ = writeln!(t, "# input_speed_rpm = 1500.0");
        }
    }
    for (k, s) in unit.stages.iter().enumerate() {
        let _ = writeln!(
            t,
            "\n[[stage]]\n# cylindrical_stage {} \"{}\", z = {}/{}",
            s.id, s.name, s.pinion.teeth, s.gear.teeth
        );
        let _ = writeln!(t, "name = {}", toml_string(&s.name));
        let _ = writeln!(t, "input = {}", toml_string(&stage_file_name(k + 1, s)));
    }
    let _ = writeln!(
        t,
        "\n# each stage's dynamic response at its own speed: remove the leading `# ` to run it"
    );
    let _ = writeln!(t, "# [dynamics]\n# damping_ratio = 0.05");
    Ok(t)
}

/// A TOML basic string.
fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The file name of planetary set `k` (1-based) of `unit`: numbered after the cylindrical
/// stages, `stage{N}_rexs{ID}.toml` with the `planetary_stage`'s id.
pub fn planetary_file_name(unit: &Unit, k: usize) -> String {
    format!(
        "stage{}_rexs{}.toml",
        unit.stages.len() + k,
        unit.planetary[k - 1].id
    )
}

/// The gearmesh set input (`[planetary]`, docs/input.md §8) of planetary set `k` (1-based) of
/// `unit`, as TOML text with comments naming where each value came from.
pub fn planetary_toml(unit: &Unit, k: usize, source: &str) -> String {
    let s = &unit.planetary[k - 1];
    let mut t = String::new();
    let _ = writeln!(
        t,
        "# gearmesh planetary set imported from {source} (REXS {}{})",
        unit.version,
        if unit.application.is_empty() {
            String::new()
        } else {
            format!(", written by {}", unit.application)
        }
    );
    let _ = writeln!(t, "# planetary_stage {} \"{}\": sun {} (z = {}), {} planets ({}, z = {}), ring_gear {} (z = {})",
        s.id, s.name, s.sun.id, s.sun.teeth, s.planet_ids.len(),
        s.planet_ids.iter().map(u64::to_string).collect::<Vec<_>>().join(", "), s.planet.teeth, s.ring.id, s.ring.teeth);
    let _ = writeln!(
        t,
        "# The mapping of every key: docs/rexs.md. Check it with `gearmesh check FILE`."
    );
    if !s.notes.is_empty() {
        let _ = writeln!(
            t,
            "#\n# Import notes (defaults used, placeholders refused):"
        );
        for n in &s.notes {
            let _ = writeln!(t, "#   {n}");
        }
    }
    planetary_header(&mut t, s);
    gear(&mut t, "planetary.sun", &s.sun);
    gear(&mut t, "planetary.planet", &s.planet);
    ring(&mut t, s);
    planetary_pair(&mut t, s);
    let _ = writeln!(t, "[load]");
    let _ = writeln!(
        t,
        "# {}",
        if s.torque_given {
            "the torque on the sun from the file's external load (see the notes above)"
        } else {
            "no torque in the file: the default of docs/rexs.md (see the notes above)"
        }
    );
    let _ = writeln!(t, "torque_nm = {}", num((s.torque_nm * 1e9).round() / 1e9));
    t
}

fn planetary_header(t: &mut String, s: &crate::PlanetarySet) {
    let _ = writeln!(t, "\n[planetary]");
    let _ = writeln!(t, "# the planets: planet_shaft / the ring_gear's stages");
    let _ = writeln!(t, "planets = {}", s.planet_ids.len());
    match &s.planet_angles_deg {
        Some(a) => {
            let _ = writeln!(
                t,
                "# from the planets' support_vector about the sun's u_axis_vector, planet 1 first"
            );
            let v: Vec<String> = a.iter().map(|x| num(*x)).collect();
            let _ = writeln!(t, "planet_angles_deg = [{}]", v.join(", "));
        }
        None => {
            let _ = writeln!(
                t,
                "# no positions in the file: equally spaced (the default)"
            );
        }
    }
    let _ = writeln!(
        t,
        "# {}",
        if s.fixed_given {
            "the member whose shaft is coupled to the gear_casing"
        } else {
            "no member coupled to the casing in the file: the default"
        }
    );
    let _ = writeln!(t, "fixed = \"{}\"", s.fixed);
    if let Some(n) = s.speed_rpm {
        let _ = writeln!(t, "# rotational_speed of the input member's shaft");
        let _ = writeln!(t, "input_speed_rpm = {}", num((n * 1e6).round() / 1e6));
    }
    let _ = writeln!(t);
}

fn ring(t: &mut String, s: &crate::PlanetarySet) {
    let mut text = String::new();
    gear(&mut text, "planetary.ring", &s.ring);
    let bore = format!("bore_radius_mm = {}\n", num(s.ring.bore_radius_mm));
    let rim = format!(
        "# outer_diameter / 2 or R_f + 3 m_n (see the notes above)\nrim_outer_radius_mm = {}\n",
        num(s.ring_rim_outer_radius_mm)
    );
    let label = format!("# cylindrical_gear {} ", s.ring.id);
    let text = text
        .replacen(&label, &format!("# ring_gear {} ", s.ring.id), 1)
        .replace("# inner_diameter / 2, or the default R_f/3 (see the notes above)\n", "")
        .replace(&bore, &rim)
        .replace(
            "# addendum_modification_coefficient (left flank)\n",
            "# internal gear: the ring's tip and root use R_a = R − (h_a* + x) m, R_f = R + (h_a* + c* − x) m\n# addendum_modification_coefficient (left flank)\n",
        )
        .replace("h_a* = (d_a − d)/(2 m_n) − x", "h_a* = (d − d_a)/(2 m_n) − x")
        .replace("c* = (d − d_f)/(2 m_n) + x − h_a*", "c* = (d_f − d)/(2 m_n) + x − h_a*");
    t.push_str(&text);
}

fn planetary_pair(t: &mut String, s: &crate::PlanetarySet) {
    let _ = writeln!(t, "[pair]");
    let _ = writeln!(
        t,
        "# normal module m_n: cylindrical_gear {} normal_module (the same on every gear)",
        s.sun.id
    );
    let _ = writeln!(t, "module_mm = {}", num(s.normal_module_mm));
    let _ = writeln!(
        t,
        "# normal pressure angle α_n: the sun's left flank, normal_pressure_angle"
    );
    let _ = writeln!(t, "pressure_angle_deg = {}", num(s.pressure_angle_deg));
    let _ = writeln!(
        t,
        "# face width of both meshes: the smallest common_face_width (or face_width)"
    );
    let _ = writeln!(t, "face_width_mm = {}", num(s.face_width_mm));
    if s.helix_angle_deg != 0.0 {
        let _ = writeln!(t, "# helix_angle_reference_diameter of the sun");
        let _ = writeln!(t, "helix_angle_deg = {}", num(s.helix_angle_deg));
    }
    let _ = writeln!(t);
}
