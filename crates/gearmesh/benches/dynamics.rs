//! Criterion benchmarks of the dynamic model (issue 15; numbers in BENCHMARKS.md).
//!
//! Case: the paper's Table 1 pair (360 positions per cycle), steel-disk inertias, ζ = 0.07,
//! backlash 100 µm, default settings (360 steps per mesh cycle, one revolution recorded,
//! steady tolerance 1e-6), one speed per iteration: below resonance (3000 rpm), at the primary
//! resonance with contact loss (15,500 rpm), above it (30,000 rpm), and a quasi-static 10 rpm
//! (the time step then follows the natural period), plus a 35-speed sweep on both cores.

use criterion::{criterion_group, criterion_main, Criterion};
use gearmesh::dynamics::{self, DynamicModel, Excitation, Settings, Start};
use gearmesh::{Analysis, InputSpec};
use std::hint::black_box;

fn setup() -> (Excitation, DynamicModel) {
    let a = Analysis::try_from(&InputSpec::paper_table1()).unwrap();
    let run = a.run().unwrap();
    let ex = Excitation::from_run(a.pair(), a.force(), &run).unwrap();
    let p = &a.pair().pinion;
    let j =
        dynamics::model::disk_inertia(7850.0, p.pitch_radius, p.bore_radius, a.pair().face_width);
    let model = DynamicModel {
        pinion_inertia: j,
        gear_inertia: j,
        damping_ratio: 0.07,
        backlash: 1e-4,
        bearings: None,
    };
    (ex, model)
}

fn benches(c: &mut Criterion) {
    let (ex, model) = setup();
    let s = Settings::default();
    let mut g = c.benchmark_group("dynamics_table1_one_speed");
    g.sample_size(10);
    for rpm in [3000.0, 15500.0, 30000.0] {
        g.bench_function(format!("{rpm} rpm"), |b| {
            b.iter(|| {
                black_box(
                    dynamics::simulate(&ex, &model, &s, black_box(rpm), None, false)
                        .unwrap()
                        .0
                        .dynamic_factor,
                )
            })
        });
    }
    let quasi = Settings {
        revolutions: 1.0 / 40.0,
        ..s
    };
    g.bench_function("10 rpm, one mesh cycle recorded", |b| {
        b.iter(|| {
            black_box(
                dynamics::simulate(&ex, &model, &quasi, 10.0, None, false)
                    .unwrap()
                    .0
                    .dynamic_factor,
            )
        })
    });
    g.finish();
    let speeds: Vec<f64> = (1..=35).map(|i| 1000.0 * i as f64).collect();
    let mut g = c.benchmark_group("dynamics_table1_sweep");
    g.sample_size(10);
    g.bench_function("35 speeds, static starts, both cores", |b| {
        b.iter(|| {
            black_box(
                dynamics::sweep(&ex, &model, &s, &speeds, Start::Static, &[])
                    .unwrap()
                    .len(),
            )
        })
    });
    g.finish();
}

criterion_group!(dynamics_benches, benches);
criterion_main!(dynamics_benches);
