//! Gear units (`[unit]` + `[[stage]]`, docs/model.md §25): the ratios carried through the
//! stages against a hand calculation, and the problems of every stage reported at once, each
//! named by its stage.

use gearmesh::unit::{carry, is_unit_text, Unit};

/// Two stages 20/40 (m = 2 mm) and 17/51 (m = 3 mm) at 100 N·m and 3000 rpm.
const TWO_STAGES: &str = r#"
[unit]
name = "hand calculation"
input_torque_nm = 100.0
input_speed_rpm = 3000.0

[[stage]]
name = "input"
pair = { module_mm = 2.0, face_width_mm = 20.0 }
pinion = { teeth = 20, bore_radius_mm = 8.0 }
gear = { teeth = 40, bore_radius_mm = 15.0 }

[[stage]]
input = "stage2.toml"

[sweep]
positions_per_cycle = 32
"#;

const STAGE2: &str = r#"
[pair]
module_mm = 3.0
face_width_mm = 30.0
[pinion]
teeth = 17
bore_radius_mm = 8.0
[gear]
teeth = 51
bore_radius_mm = 20.0
[load]
torque_nm = 200.0
"#;

fn files(name: &str) -> Result<String, String> {
    match name {
        "stage2.toml" => Ok(STAGE2.into()),
        _ => Err("cannot read input file: no such file".into()),
    }
}

/// Relative tolerance of the hand calculation: the products of two ratios in f64.
const REL: f64 = 1e-12;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= REL * b.abs()
}

#[test]
fn ratios_carry_torque_and_speed_as_by_hand() {
    // By hand: u1 = 40/20 = 2, so stage 2's pinion has 100·2 = 200 N·m at 3000/2 = 1500 rpm;
    // f_z1 = 20·3000/60 = 1000 Hz, f_z2 = 17·1500/60 = 425 Hz; u2 = 51/17 = 3, so the output
    // shaft has 600 N·m at 500 rpm.
    let c = carry(100.0, Some(3000.0), &[(20, 40), (17, 51)]);
    assert!(
        close(c[1].0, 200.0) && close(c[1].1.unwrap(), 1500.0),
        "{c:?}"
    );
    let unit = Unit::parse(TWO_STAGES, &mut files).unwrap_or_else(|e| panic!("{e}"));
    let s = unit.stages();
    assert_eq!(s.len(), 2);
    assert_eq!((s[0].name(), s[1].name()), ("input", "stage 2"));
    assert_eq!(s[1].source(), Some("stage2.toml"));
    assert!(close(s[0].torque_nm(), 100.0) && close(s[1].torque_nm(), 200.0));
    assert!(close(s[0].speed_rpm().unwrap(), 3000.0));
    assert!(close(s[1].speed_rpm().unwrap(), 1500.0));
    assert!(close(s[0].mesh_frequency_hz().unwrap(), 1000.0));
    assert!(close(s[1].mesh_frequency_hz().unwrap(), 425.0));
    let (t_out, n_out) = unit.output();
    assert!(close(t_out, 600.0) && close(n_out.unwrap(), 500.0));
    // The shared [sweep] reached both stages; stage 2's own torque equals the carried one.
    assert!(s.iter().all(|s| s.analysis().sweep().len() == 32));
    assert!(unit.notes().is_empty(), "{:?}", unit.notes());
    assert!(is_unit_text(TWO_STAGES) && !is_unit_text(STAGE2));
}

#[test]
fn a_stage_files_own_torque_is_replaced_with_a_note() {
    let text = TWO_STAGES.replace("100.0", "50.0");
    let unit = Unit::parse(&text, &mut files).unwrap_or_else(|e| panic!("{e}"));
    assert!(close(unit.stages()[1].torque_nm(), 100.0));
    assert_eq!(unit.notes().len(), 1);
    assert!(unit.notes()[0].contains("stage[2]"), "{:?}", unit.notes());
}

#[test]
fn every_problem_of_every_stage_is_reported_at_once() {
    let text = r#"
[unit]
input_torque_nm = -1.0
input_speed = 3000.0

[[stage]]
pair = { module_mm = 2.0, face_width_mm = 20.0 }
pinion = { teeth = 5, bore_radius_mm = 8.0 }
gear = { teeth = 40, bore_radius_mm = 15.0 }

[[stage]]
pair = { module_mm = 3.0, face_width_mm = 30.0 }
pinion = { teeth = 17, bore_radius_mm = 8.0 }
gear = { teeth = 51 }
"#;
    let e = Unit::parse(text, &mut files).unwrap_err();
    let keys: Vec<&str> = e.problems.iter().map(|p| p.key.as_str()).collect();
    for k in [
        "unit.input_torque_nm",
        "unit.input_speed",
        "stage[1].pinion.teeth",
        "stage[2].gear.bore_radius_mm",
    ] {
        assert!(keys.contains(&k), "{k} missing from {e}");
    }
    let msg = e.to_string();
    assert!(
        msg.contains(
            "unit.input_torque_nm = -1: must be a finite number in [0.000001, 1000000000] N·m"
        ),
        "{msg}"
    );
    assert!(
        msg.contains("did you mean `unit.input_speed_rpm`?"),
        "{msg}"
    );
}

#[test]
fn unreadable_and_bad_stage_files_are_named_with_their_stage() {
    let text = r#"
[unit]
input_torque_nm = 10.0
[[stage]]
input = "missing.toml"
[[stage]]
input = "stage2.toml"
pair = { module_mm = 2.0 }
[[stage]]
input = "bad.toml"
[dynamics]
speed_rpm = 1000.0
[pair]
module_mm = 1.0
"#;
    let mut read = |n: &str| match n {
        "bad.toml" => Ok("[pinion]\nteth = 20\n".to_string()),
        n => files(n),
    };
    let e = Unit::parse(text, &mut read).unwrap_err();
    let msg = e.to_string();
    for part in [
        "stage[1].input = \"missing.toml\": cannot read input file: no such file",
        "stage[2].input = \"stage2.toml\": a stage is either `input = FILE` or the pair's tables inline",
        "stage[3].pinion.teth",
        "(in bad.toml)",
        "dynamics.speed_rpm: cannot be given in a unit file",
        "pair: is not a key of a unit file",
    ] {
        assert!(msg.contains(part), "{part:?} not in {msg}");
    }
}

#[test]
fn dynamics_needs_the_input_speed_and_a_study_is_refused() {
    let text =
        TWO_STAGES.replace("input_speed_rpm = 3000.0", "") + "[dynamics]\ndamping_ratio = 0.05\n";
    let e = Unit::parse(&text, &mut files).unwrap_err().to_string();
    assert!(
        e.contains("unit.input_speed_rpm: is required with [dynamics]"),
        "{e}"
    );
    let with_speed = TWO_STAGES.to_string() + "[dynamics]\ndamping_ratio = 0.05\n";
    let unit = Unit::parse(&with_speed, &mut files).unwrap_or_else(|e| panic!("{e}"));
    let d = unit.stages()[1].spec().dynamics.as_ref().unwrap();
    assert_eq!(
        d.speed_rpm,
        Some(gearmesh::dynamics::spec::Speeds::One(1500.0))
    );
    assert!(close(d.damping_ratio, 0.05));
    let study = TWO_STAGES.replace(
        "name = \"input\"",
        "name = \"input\"\nstudy = { key = \"load.torque_nm\", values = [1.0] }",
    );
    let e = Unit::parse(&study, &mut files).unwrap_err().to_string();
    assert!(
        e.contains("stage[1].study: a [study] cannot be part of a unit stage"),
        "{e}"
    );
}
