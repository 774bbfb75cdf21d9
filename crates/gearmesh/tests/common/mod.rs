//! Inputs shared by the engine's tests.

#![allow(dead_code)]

/// The paper's Table 1 pair as TOML (z = 40/40, m = 1 mm, W = 20 mm, r_int = 6 mm; every other
/// key at its default, as `InputSpec::paper_table1()`), the input most tests start from. Further
/// tables (`[sweep]`, `[model]`, `[pinion.tip_relief]`, …) may follow it.
pub const TABLE1: &str = "[pair]\nmodule_mm = 1.0\nface_width_mm = 20.0\n\
                          [pinion]\nteeth = 40\nbore_radius_mm = 6.0\n\
                          [gear]\nteeth = 40\nbore_radius_mm = 6.0\n";
