//! Inputs shared by the engine's tests.

#![allow(dead_code)]

/// The paper's Table 1 pair as TOML (z = 40/40, m = 1 mm, W = 20 mm, r_int = 6 mm; every other
/// key at its default, as `InputSpec::paper_table1()`), the input most tests start from. Further
/// tables (`[sweep]`, `[model]`, `[pinion.tip_relief]`, …) may follow it.
pub const TABLE1: &str = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n\
                          [pinion]\nteeth = 40\nbore_radius_mm = 6.0\n\
                          [gear]\nteeth = 40\nbore_radius_mm = 6.0\n";

/// `examples/planetary.toml` (24/36/96, three planets, ring fixed, 300 N·m on the sun, planet 1's
/// pin 15 µm ahead, 180 positions per cycle): the set the planetary tests start from.
pub fn planetary_example() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/planetary.toml"
    ))
    .unwrap()
}

/// A set file parsed, its problems shown on failure.
pub fn parse_set(text: &str) -> gearmesh::planetary::PlanetarySet {
    gearmesh::planetary::PlanetarySet::parse(text).unwrap_or_else(|e| panic!("{e}"))
}
