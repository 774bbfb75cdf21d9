//! Criterion benchmarks of a planetary set (issue 27; numbers in BENCHMARKS.md).
//!
//! Case: examples/planetary.toml (z = 24/36/96, m = 2 mm, b = 20 mm, three planets, 15 µm pin
//! error on planet 1, 180 positions per cycle): the parse and validation of the set (both
//! meshes' `Analysis`), the whole quasi-static solve (the two pairs prepared, the meshes at the
//! equal share and at each planet's load, sharing, net excitation, modes), and the modal
//! analysis alone (18 DOF for N = 3, 27 for N = 6); the set's dynamics (docs/model.md §26.6):
//! the dynamic model built (the lumped statics, each mesh again at its planet's load) and one
//! speed, 3000 rpm of the sun (960 Hz, 441 steps per mesh cycle), from the static state to its
//! steady state and a recorded revolution, on one thread.

use criterion::{criterion_group, criterion_main, Criterion};
use gearmesh::planetary::PlanetarySet;
use std::f64::consts::PI;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/planetary.toml"
    ))
    .unwrap();
    let set = PlanetarySet::parse(&text).unwrap();
    let mut g = c.benchmark_group("planetary");
    g.sample_size(10);
    g.bench_function("parse and validate", |b| {
        b.iter(|| black_box(PlanetarySet::parse(black_box(&text)).unwrap().planets()))
    });
    g.bench_function("quasi-static solve", |b| {
        b.iter(|| black_box(set.solve().unwrap().sharing.factor))
    });
    let k = [2.86e8, 3.71e8];
    let three = set.lumped(k);
    g.bench_function("modes N = 3 (18 DOF)", |b| {
        b.iter(|| black_box(three.modes().len()))
    });
    let mut six = three.clone();
    six.angles = (0..6).map(|i| PI * i as f64 / 3.0).collect();
    g.bench_function("modes N = 6 (27 DOF)", |b| {
        b.iter(|| black_box(six.modes().len()))
    });
    let dynamic =
        PlanetarySet::parse(&format!("{text}\n[dynamics]\nspeed_rpm = 3000.0\n")).unwrap();
    let r = dynamic.solve().unwrap();
    let cfg = dynamic.dynamics().unwrap().clone();
    g.bench_function("dynamics: build the model", |b| {
        b.iter(|| {
            black_box(
                dynamic
                    .dynamic_model(&r, &cfg)
                    .unwrap()
                    .highest_frequency_hz(),
            )
        })
    });
    let model = dynamic.dynamic_model(&r, &cfg).unwrap();
    g.bench_function("dynamics: one speed (3000 rpm)", |b| {
        b.iter(|| black_box(model.simulate(&cfg, 3000.0, None).unwrap().0.dynamic_factor))
    });
    g.finish();
}

criterion_group!(planetary, benches);
criterion_main!(planetary);
