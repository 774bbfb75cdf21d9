//! Criterion benchmarks of issue 5 (see BENCHMARKS.md for the numbers and the command).
//!
//! Case: the paper's Table 1 pair with everything on — nonlinear contact, coupling, radial tip
//! relief Cn = 0.6, Ln = 0.5 on both gears, the Eq. 23 profile error — 1000 positions per cycle.

use criterion::{criterion_group, criterion_main, Criterion};
use gearmesh::deviations::PreparedDeviations;
use gearmesh::mesh_cycle::Sweep;
use gearmesh::spec::{HarmonicSpec, ProfileErrorSpec, TipReliefSpec};
use gearmesh::{Analysis, InputSpec};
use std::hint::black_box;

/// The benchmark case of issue 5.
pub fn everything_on() -> InputSpec {
    let mut s = InputSpec::paper_table1();
    let r = TipReliefSpec {
        amplitude_um: 12.0,
        length_mm: Some(0.3),
        ..Default::default()
    };
    s.pinion.tip_relief = Some(r.clone());
    s.gear.tip_relief = Some(r);
    s.profile_error = Some(ProfileErrorSpec {
        harmonics: [(2, 3.0, 0.25), (4, 2.0, 0.5), (8, 1.5, 1.0)]
            .map(|(order, a, p)| HarmonicSpec {
                order,
                amplitude_um: a,
                phase_rad: p * std::f64::consts::PI,
            })
            .to_vec(),
    });
    s.sweep.positions_per_cycle = 1000;
    s
}

fn cycle_sum(
    analysis: &Analysis,
    prepared: &gearmesh::PreparedPair,
    dev: &PreparedDeviations,
    force: f64,
) -> f64 {
    let mut acc = 0.0;
    analysis
        .driver_with(prepared, dev, force)
        .run(&mut |p: &gearmesh::SweepPoint| acc += p.result.k_mesh)
        .unwrap();
    acc
}

fn benches(c: &mut Criterion) {
    let spec = everything_on();
    let analysis = Analysis::try_from(&spec).unwrap();
    let mut g = c.benchmark_group("table1_everything_on_1000_positions");
    g.bench_function("cold: validate + prepare + solve cycle", |b| {
        b.iter(|| {
            let a = Analysis::try_from(black_box(&spec)).unwrap();
            let p = a.prepare();
            let d = PreparedDeviations::new(a.pair(), a.deviations());
            black_box(cycle_sum(&a, &p, &d, a.force()))
        })
    });
    let mut prepared = analysis.prepare();
    prepared.cache_grid(analysis.sweep().positions_per_cycle);
    g.bench_function("prepare only", |b| b.iter(|| black_box(analysis.prepare())));
    g.bench_function(
        "warm: new torque and deviations, solve cycle (cached grid)",
        |b| {
            let mut k = 0u32;
            b.iter(|| {
                k = k.wrapping_add(1);
                let torque = 40.0 + f64::from(k % 7);
                let mut dev = analysis.deviations().clone();
                if let Some(r) = dev.pinion_relief.as_mut() {
                    r.amplitude = 12e-6 + 1e-7 * f64::from(k % 5);
                }
                let d = PreparedDeviations::new(analysis.pair(), &dev);
                let force = analysis.pair().mesh_force(torque);
                black_box(cycle_sum(&analysis, &prepared, &d, force))
            })
        },
    );
    g.finish();
    let mut r = c.benchmark_group("reference_mode_1000_positions");
    r.sample_size(10);
    let mut slow_spec = spec.clone();
    slow_spec.model.evaluation = gearmesh::model::Evaluation::Reference;
    let slow = Analysis::try_from(&slow_spec).unwrap();
    assert_eq!(*slow.sweep(), Sweep::cycles(1000, 1));
    r.bench_function("reference: adaptive quadrature per position", |b| {
        b.iter(|| {
            let p = slow.prepare();
            let d = PreparedDeviations::new(slow.pair(), slow.deviations());
            black_box(cycle_sum(&slow, &p, &d, slow.force()))
        })
    });
    r.finish();
    // Issue 12: the high-fidelity model (generated form, plane strain, Weber contact, contact
    // outside the path) on the same 1000 positions, cold and warm.
    let mut hs = everything_on();
    hs.model.fidelity = gearmesh::spec::Fidelity::High;
    let high = Analysis::try_from(&hs).unwrap();
    let mut h = c.benchmark_group("table1_high_fidelity_1000_positions");
    h.bench_function("cold: validate + prepare + solve cycle", |b| {
        b.iter(|| {
            let a = Analysis::try_from(black_box(&hs)).unwrap();
            let p = a.prepare();
            let d = PreparedDeviations::new(a.pair(), a.deviations());
            black_box(cycle_sum(&a, &p, &d, a.force()))
        })
    });
    let mut hp = high.prepare();
    hp.cache_grid(high.sweep().positions_per_cycle);
    let hd = PreparedDeviations::new(high.pair(), high.deviations());
    h.bench_function("warm: solve cycle (cached grid)", |b| {
        b.iter(|| black_box(cycle_sum(&high, &hp, &hd, high.force())))
    });
    h.finish();
    // Issue 13: the planet–ring example (examples/internal_planetary.toml: 23/77, the high
    // preset with contact outside the path), 1000 positions, the paper model and the high one.
    let ring_text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples/internal_planetary.toml"),
    )
    .unwrap()
    .replace("positions_per_cycle = 360", "positions_per_cycle = 1000")
    .replace("cycles = 2", "cycles = 1");
    let mut i = c.benchmark_group("internal_planetary_1000_positions");
    for (name, text) in [
        (
            "paper",
            ring_text.replace("fidelity = \"high\"", "fidelity = \"paper\""),
        ),
        ("high", ring_text.clone()),
    ] {
        let spec = gearmesh::parse_toml(&text).unwrap();
        let a = Analysis::try_from(&spec).unwrap();
        i.bench_function(
            format!("{name}: cold (validate + prepare + solve cycle)"),
            |b| {
                b.iter(|| {
                    let a = Analysis::try_from(black_box(&spec)).unwrap();
                    let p = a.prepare();
                    let d = PreparedDeviations::new(a.pair(), a.deviations());
                    black_box(cycle_sum(&a, &p, &d, a.force()))
                })
            },
        );
        let mut p = a.prepare();
        p.cache_grid(a.sweep().positions_per_cycle);
        let d = PreparedDeviations::new(a.pair(), a.deviations());
        i.bench_function(format!("{name}: warm (cached grid)"), |b| {
            b.iter(|| black_box(cycle_sum(&a, &p, &d, a.force())))
        });
    }
    i.finish();
    // Issue 13: the helical automotive example (examples/helical_automotive.toml: 23/47, β = 25°,
    // 30 coupled slices, crowning and misalignment), 120 positions of one mesh cycle, the paper
    // model and the high preset (generated transverse tooth, Weber, plane strain, tip corners
    // on every slice).
    let helical_text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples/helical_automotive.toml"),
    )
    .unwrap();
    let mut h = c.benchmark_group("helical_automotive_120_positions");
    h.sample_size(10);
    for (name, text) in [
        ("paper", helical_text.clone()),
        (
            "high",
            helical_text.replace("[model]\n", "[model]\nfidelity = \"high\"\n"),
        ),
    ] {
        let spec = gearmesh::parse_toml(&text).unwrap();
        let a = Analysis::try_from(&spec).unwrap();
        assert_eq!(a.sweep().len(), 120);
        h.bench_function(
            format!("{name}: cold (validate + prepare + solve cycle)"),
            |b| {
                b.iter(|| {
                    let a = Analysis::try_from(black_box(&spec)).unwrap();
                    let p = a.prepare();
                    let d = PreparedDeviations::new(a.pair(), a.deviations());
                    black_box(cycle_sum(&a, &p, &d, a.force()))
                })
            },
        );
        let mut p = a.prepare();
        p.cache_grid(a.sweep().positions_per_cycle);
        let d = PreparedDeviations::new(a.pair(), a.deviations());
        h.bench_function(format!("{name}: warm (cached grid)"), |b| {
            b.iter(|| black_box(cycle_sum(&a, &p, &d, a.force())))
        });
    }
    h.finish();
}

/// Issue 23: the automotive helical pair of the issue (z = 23/41, m_n = 2 mm, β = 25°, b = 22 mm,
/// 5 µm lead crowning on the pinion, 10 µm misalignment, 200 N·m) at the default slicing, 60
/// positions of one mesh cycle on one thread: cold (validate, prepare, solve) and warm (cached
/// grid, the solve alone). Per position = the time / 60.
pub const ISSUE23_HELICAL: &str =
    "[pair]\nmodule_mm = 2.0\nface_width_mm = 22.0\nhelix_angle_deg = 25.0\n\
    [pair.misalignment]\nslope_um = 10.0\n\
    [pinion]\nteeth = 23\nbore_radius_mm = 10.0\n[pinion.lead_crowning]\namplitude_um = 5.0\n\
    [gear]\nteeth = 41\nbore_radius_mm = 20.0\n[load]\ntorque_nm = 200.0\n\
    [sweep]\npositions_per_cycle = 60\n";

fn issue23(c: &mut Criterion) {
    let spec = gearmesh::parse_toml(ISSUE23_HELICAL).unwrap();
    let a = Analysis::try_from(&spec).unwrap();
    assert_eq!(a.sweep().len(), 60);
    let mut g = c.benchmark_group("issue23_helical_default_slices_60_positions");
    g.sample_size(10);
    let cycle = |a: &Analysis, p: &gearmesh::PreparedPair, d: &PreparedDeviations| {
        let mut acc = 0.0;
        a.driver_with(p, d, a.force())
            .parallel(false)
            .run(&mut |pt: &gearmesh::SweepPoint| acc += pt.result.k_mesh)
            .unwrap();
        acc
    };
    g.bench_function("cold: validate + prepare + solve cycle", |b| {
        b.iter(|| {
            let a = Analysis::try_from(black_box(&spec)).unwrap();
            let p = a.prepare();
            let d = PreparedDeviations::new(a.pair(), a.deviations());
            black_box(cycle(&a, &p, &d))
        })
    });
    let mut p = a.prepare();
    p.cache_grid(a.sweep().positions_per_cycle);
    assert!(p.has_grid(60));
    let d = PreparedDeviations::new(a.pair(), a.deviations());
    g.bench_function("warm: solve cycle (cached grid)", |b| {
        b.iter(|| black_box(cycle(&a, &p, &d)))
    });
    g.finish();
}

/// Issue 5's tolerance target: 10,000 samples × 360 positions, on both cores and on one.
fn tolerance(c: &mut Criterion) {
    let mut spec = everything_on();
    spec.sweep.positions_per_cycle = 360;
    let samples: i64 = std::env::var("GEARMESH_BENCH_SAMPLES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000);
    spec.tolerance = Some(gearmesh::tolerance::ToleranceSpec {
        samples,
        seed: 3,
        vary: [
            ("pinion.tip_relief.amplitude_um", 8.0, 16.0),
            ("gear.tip_relief.amplitude_um", 8.0, 16.0),
            ("pinion.tip_relief.length_mm", 0.2, 0.4),
            (
                "profile_error.harmonics[0].phase_rad",
                0.0,
                std::f64::consts::TAU,
            ),
        ]
        .map(|(p, low, high)| gearmesh::tolerance::VarySpec {
            parameter: p.into(),
            distribution: gearmesh::tolerance::Distribution::Uniform { low, high },
        })
        .to_vec(),
    });
    let a = Analysis::try_from(&spec).unwrap();
    let study = a.tolerance().cloned().unwrap();
    let prepared = a.prepare();
    let mut g = c.benchmark_group(format!("tolerance_{samples}_samples_x_360_positions"));
    g.sample_size(10);
    let study_run = || gearmesh::monte_carlo::run_study(&a, &prepared, &study, true).unwrap();
    g.bench_function("parallel (all cores)", |b| b.iter(study_run));
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    g.bench_function("one thread", |b| b.iter(|| one.install(study_run)));
    // The same samples by a plain loop over solve_position (the path before every sample went
    // through the sweep driver): the driver's cost per sample, summary and warnings included.
    let mut cached = prepared.clone();
    cached.cache_grid(360);
    let one_cycle = gearmesh::Sweep::cycles(360, 1);
    let plain = |k: usize| {
        let (dev, _) = study.sample(a.deviations(), k);
        let dev = gearmesh::PreparedDeviations::new(cached.pair(), &dev);
        let mut acc = 0.0;
        for i in 0..one_cycle.len() {
            let p = gearmesh::mesh_cycle::solve_position(&cached, &dev, a.force(), &one_cycle, i);
            acc += p.unwrap().result.k_mesh;
        }
        acc
    };
    g.bench_function("plain position loop, one thread (reference)", |b| {
        b.iter(|| (0..study.samples()).map(plain).sum::<f64>())
    });
    g.finish();
}

/// Issue 11's revolution target: the hunting period of the 22/41 automotive example
/// (examples/revolution_hunting.toml: 902 mesh cycles × 360 positions = 324,720 positions, pitch
/// deviations, runout and a per-tooth relief), through the engine's one driver.
fn revolution(c: &mut Criterion) {
    let text = include_str!("../../../examples/revolution_hunting.toml");
    let a = Analysis::from_toml(text).unwrap();
    let mut g = c.benchmark_group(format!(
        "hunting_period_22_41_{}_positions",
        a.sweep().len()
    ));
    g.sample_size(10);
    let sweep = |parallel: bool| {
        let mut acc = 0.0;
        let report = a
            .driver()
            .parallel(parallel)
            .run(&mut |p: &gearmesh::SweepPoint| acc += p.result.k_mesh)
            .unwrap();
        black_box((acc, report))
    };
    g.bench_function("prepare + solve, both cores", |b| b.iter(|| sweep(true)));
    g.bench_function("prepare + solve, one thread", |b| b.iter(|| sweep(false)));
    g.finish();
}

criterion_group!(mesh, benches, tolerance, revolution, issue23);
criterion_main!(mesh);
