//! Import speed: parsing a REXS file and mapping its stages (`read`), and writing every stage's
//! input (`toml`). `cargo bench -p gearmesh-rexs --bench import`.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use gearmesh_rexs::{parse_str, toml_out::stage_toml, Format};

fn text(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data")
            .join(name),
    )
    .expect("test data")
}

fn import(c: &mut Criterion) {
    let sew = text("SEW_3-stage_cylindrical_gearbox_1.0.rexs");
    let fva = text("FVA-Industriegetriebe_2stufig_1-4.rexsj");
    c.bench_function("read SEW 3-stage .rexs (86 kB XML)", |b| {
        b.iter(|| parse_str(black_box(&sew), Format::Xml).unwrap())
    });
    c.bench_function("read FVA 2-stage .rexsj (109 kB JSON)", |b| {
        b.iter(|| parse_str(black_box(&fva), Format::Json).unwrap())
    });
    let unit = parse_str(&sew, Format::Xml).unwrap();
    c.bench_function("write the 3 stage inputs (TOML)", |b| {
        b.iter(|| {
            (1..=unit.stages.len())
                .map(|k| stage_toml(black_box(&unit), k, "SEW").len())
                .sum::<usize>()
        })
    });
}

criterion_group!(benches, import);
criterion_main!(benches);
