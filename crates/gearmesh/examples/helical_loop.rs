//! The sliced position of issue 23 (benches/mesh.rs `issue23`: 23/41, m_n = 2 mm, β = 25°,
//! b = 22 mm, 5 µm crowning, 10 µm misalignment, 200 N·m, default slices, 60 positions) as a
//! plain loop of N cycles, cold (`cold`: validate, prepare, solve) or warm (cached grid), for
//! profiles and instruction counts (BENCHMARKS.md):
//!
//! ```sh
//! cargo build --release -p gearmesh --example helical_loop
//! valgrind --tool=callgrind target/release/examples/helical_loop 20 warm   # and 40
//! ```

use gearmesh::deviations::PreparedDeviations;
use gearmesh::Analysis;

/// The issue-23 pair (the same text as the benchmark's).
const ISSUE23_HELICAL: &str =
    "[pair]\nmodule_mm = 2.0\nface_width_mm = 22.0\nhelix_angle_deg = 25.0\n\
    [pair.misalignment]\nslope_um = 10.0\n\
    [pinion]\nteeth = 23\nbore_radius_mm = 10.0\n[pinion.lead_crowning]\namplitude_um = 5.0\n\
    [gear]\nteeth = 41\nbore_radius_mm = 20.0\n[load]\ntorque_nm = 200.0\n\
    [sweep]\npositions_per_cycle = 60\n";

fn main() {
    let mut args = std::env::args().skip(1);
    let cycles: u32 = args.next().and_then(|s| s.parse().ok()).unwrap_or(100);
    let cold = args.next().is_some_and(|s| s == "cold");
    let spec = gearmesh::parse_toml(ISSUE23_HELICAL).expect("the benchmark case parses");
    let a = Analysis::try_from(&spec).expect("the benchmark case is valid");
    let mut warm = a.prepare();
    warm.cache_grid(a.sweep().positions_per_cycle);
    let d = PreparedDeviations::new(a.pair(), a.deviations());
    let mut acc = 0.0;
    for _ in 0..cycles {
        let fresh;
        let p = if cold {
            fresh = a.prepare();
            &fresh
        } else {
            &warm
        };
        a.driver_with(p, &d, a.force())
            .parallel(false)
            .run(&mut |pt: &gearmesh::SweepPoint| acc += pt.result.k_mesh)
            .expect("every position solves");
    }
    println!("sum of K_mesh over {cycles} cycles: {acc:.12e} N/m");
}
