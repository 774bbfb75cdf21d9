//! A gear unit run through the report (`gearmesh run examples/two_stage_unit.toml`): the unit
//! parsed and validated, both stages solved into their sub-folders of one staging folder (CSV
//! tables, no figures), the unit summary written, the folder committed. With and without the
//! example's `[dynamics]`. `cargo bench -p gearmesh-report --bench unit` (BENCHMARKS.md).

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use gearmesh_report::run::RunOptions;
use gearmesh_report::unit::{load_text, run_unit};

fn example() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/two_stage_unit.toml"),
    )
    .expect("the example unit")
}

fn unit(c: &mut Criterion) {
    let text = example();
    let without = text
        .split("[dynamics]")
        .next()
        .map(str::to_string)
        .unwrap_or_default();
    let tmp = tempfile::tempdir().expect("a temporary folder");
    let mut g = c.benchmark_group("two_stage_unit_180_positions");
    g.sample_size(10);
    g.bench_function("load + validate", |b| {
        b.iter(|| load_text(black_box(&text), Path::new("")).unwrap())
    });
    for (name, t) in [
        ("run, no dynamics", &without),
        ("run, with dynamics", &text),
    ] {
        let loaded = load_text(t, Path::new("")).unwrap();
        let mut opts = RunOptions::new(tmp.path().join("out"));
        opts.plots = false;
        g.bench_function(name, |b| {
            b.iter(|| {
                run_unit(black_box(&loaded), &opts, &mut ())
                    .unwrap()
                    .rows
                    .len()
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    // The report's plotters features (ab_glyph text) leave criterion's own charts without a
    // font: no charts, the numbers only.
    config = Criterion::default().without_plots();
    targets = unit
}
criterion_main!(benches);
