//! Tolerance studies: determinism, parallel = serial bit for bit, the sampled distributions, and
//! the validation of `[tolerance]`.

use gearmesh::monte_carlo::run_study;
use gearmesh::tolerance::{normal_cdf, SampleStream, MIN_NORMAL_BAND_MASS};
use gearmesh::{Analysis, InputSpec};

const TEXT: &str = r#"
[pair]
module_mm = 1.0
face_width_mm = 20.0
[pinion]
teeth = 40
bore_radius_mm = 6.0
[pinion.tip_relief]
amplitude_um = 12.0
length_mm = 0.3
[gear]
teeth = 40
bore_radius_mm = 6.0
[profile_error]
harmonics = [{ order = 2, amplitude_um = 1.0, phase_rad = 0.0 }]
[sweep]
positions_per_cycle = 60
[tolerance]
samples = 64
seed = 11
vary = [
  { parameter = "pinion.tip_relief.amplitude_um", distribution = "normal", mean = 12.0, std = 2.0, low = 8.0, high = 16.0 },
  { parameter = "pinion.tip_relief.length_mm", distribution = "uniform", low = 0.2, high = 0.4 },
  { parameter = "profile_error.harmonics[0].phase_rad", distribution = "uniform", low = 0.0, high = 6.0 },
]
"#;

#[test]
fn parallel_study_is_bit_identical_to_serial_and_reproducible() {
    let a = Analysis::from_toml(TEXT).unwrap();
    let study = a.tolerance().unwrap();
    let p = a.prepare();
    let par = run_study(&a, &p, study, true).unwrap();
    let ser = run_study(&a, &p, study, false).unwrap();
    assert_eq!(par.samples.len(), 64);
    for (x, y) in par.samples.iter().zip(&ser.samples) {
        assert_eq!(x.lste_pp_um.to_bits(), y.lste_pp_um.to_bits());
        assert_eq!(
            x.k_mesh_mean_n_per_m.to_bits(),
            y.k_mesh_mean_n_per_m.to_bits()
        );
        assert_eq!(x.values, y.values);
    }
    // The same seed gives the same study; the sampled values lie in their bands.
    let again = run_study(&a, &p, study, true).unwrap();
    assert_eq!(again, par);
    for s in &par.samples {
        assert!((8.0..=16.0).contains(&s.values[0]) && (0.2..=0.4).contains(&s.values[1]));
    }
    // The samples really differ (the deviations are varied), and the statistics are ordered.
    let d = &par.lste_pp_um;
    assert!(
        d.min < d.p5 && d.p5 <= d.p50 && d.p50 <= d.p95 && d.p95 < d.max,
        "{d:?}"
    );
}

#[test]
fn a_sample_equals_a_plain_run_with_its_drawn_values() {
    let a = Analysis::from_toml(TEXT).unwrap();
    let study = a.tolerance().cloned().unwrap();
    let p = a.prepare();
    let r = gearmesh::monte_carlo::run_sample(&a, &p, &study, 5).unwrap();
    // Re-run through the ordinary path with the sample's deviations.
    let (dev, values) = study.sample(a.deviations(), 5);
    assert_eq!(values, r.values);
    let dev = gearmesh::deviations::PreparedDeviations::new(a.pair(), &dev);
    let run = a
        .driver_with(&p, &dev, a.force())
        .run(&mut |_: &gearmesh::SweepPoint| {})
        .unwrap();
    assert!((run.summary.lste_pp_um - r.lste_pp_um).abs() <= 1e-12 * r.lste_pp_um);
    assert!(
        (run.summary.k_mesh_mean_n_per_m - r.k_mesh_mean_n_per_m).abs()
            <= 1e-12 * r.k_mesh_mean_n_per_m
    );
}

#[test]
fn sampled_distributions_have_the_stated_moments() {
    // 200 000 draws: the standard error of a uniform mean on [0, 1] is 0.29/√n = 6.5e-4; test at
    // 5e-3 (≈ 8 σ). The truncated normal N(0, 1) on [−1, 1] has mean 0 and variance
    // 1 − 2φ(1)/(2Φ(1) − 1) = 0.29112; test at 1e-2.
    let mut rng = SampleStream::new(42, 0);
    let n = 200_000;
    let (mut su, mut st, mut st2) = (0.0, 0.0, 0.0);
    for _ in 0..n {
        su += rng.uniform();
        let v = loop {
            let x = rng.normal();
            if (-1.0..=1.0).contains(&x) {
                break x;
            }
        };
        st += v;
        st2 += v * v;
    }
    let nf = n as f64;
    assert!((su / nf - 0.5).abs() < 5e-3);
    assert!((st / nf).abs() < 1e-2);
    assert!((st2 / nf - 0.29112).abs() < 1e-2, "{}", st2 / nf);
}

#[test]
fn bad_tolerance_input_is_reported_with_keys() {
    let bad = TEXT
        .replace("samples = 64", "samples = 0")
        .replace("pinion.tip_relief.length_mm", "gear.tip_relief.length_mm")
        .replace("low = 0.0, high = 6.0", "low = 6.0, high = 0.0");
    let err = Analysis::from_toml(&bad).unwrap_err();
    let keys: Vec<&str> = err.problems.iter().map(|p| p.key.as_str()).collect();
    assert!(keys.contains(&"tolerance.samples"), "{err}");
    // The gear has no relief to vary.
    assert!(keys.contains(&"tolerance.vary[1].parameter"), "{err}");
    assert!(keys.contains(&"tolerance.vary[2].low"), "{err}");
    // Unknown fields inside a vary entry are errors too.
    let typo = TEXT.replace("std = 2.0", "stdev = 2.0");
    assert!(Analysis::from_toml(&typo).is_err());
    // The default case has no tolerance study.
    assert!(Analysis::try_from(&InputSpec::paper_table1())
        .unwrap()
        .tolerance()
        .is_none());
}

#[test]
fn parallel_sweep_is_bit_identical_to_serial() {
    // 2500 positions: more than one parallel chunk.
    let a = Analysis::from_toml(
        &TEXT.replace("positions_per_cycle = 60", "positions_per_cycle = 2500"),
    )
    .unwrap();
    let p = a.prepare();
    let d = gearmesh::deviations::PreparedDeviations::new(a.pair(), a.deviations());
    let mut serial = Vec::new();
    let rs = a
        .driver_with(&p, &d, a.force())
        .run(&mut |x: &gearmesh::SweepPoint| serial.push(x.clone()))
        .unwrap();
    let mut parallel = Vec::new();
    let rp = a
        .driver_with(&p, &d, a.force())
        .parallel(true)
        .run(&mut |x: &gearmesh::SweepPoint| parallel.push(x.clone()))
        .unwrap();
    assert_eq!(rs, rp, "the run reports agree");
    assert_eq!(serial.len(), 2500);
    for (s, q) in serial.iter().zip(&parallel) {
        assert_eq!(s.index, q.index);
        assert_eq!(s.result.k_mesh.to_bits(), q.result.k_mesh.to_bits());
        assert_eq!(s.result.lste.to_bits(), q.result.lste.to_bits());
        assert_eq!(s.result, q.result);
    }
}

#[test]
fn parallel_advance_in_uneven_slices_streams_the_serial_positions_in_order() {
    // The parallel path pipelines two reused chunk buffers (docs: driver.rs); slices that end
    // inside a chunk, a slice longer than two chunks and the remainder must hand the sink the
    // serial run's positions bit for bit, in index order, and give the same report.
    // 2500 positions: more than one parallel chunk.
    let a = Analysis::from_toml(
        &TEXT.replace("positions_per_cycle = 60", "positions_per_cycle = 2500"),
    )
    .unwrap();
    let p = a.prepare();
    let d = gearmesh::deviations::PreparedDeviations::new(a.pair(), a.deviations());
    let mut serial = Vec::new();
    let rs = a
        .driver_with(&p, &d, a.force())
        .run(&mut |x: &gearmesh::SweepPoint| serial.push(x.clone()))
        .unwrap();
    let mut parallel = Vec::new();
    let mut drv = a.driver_with(&p, &d, a.force()).parallel(true);
    let mut sink = |x: &gearmesh::SweepPoint| parallel.push(x.clone());
    for slice in [700, 300, 2100, usize::MAX] {
        let before = drv.done();
        let n = drv.advance(slice, &mut sink).unwrap();
        assert_eq!(n, slice.min(2500 - before));
    }
    assert!(drv.is_finished());
    assert_eq!(drv.advance(10, &mut sink).unwrap(), 0);
    let rp = drv.finish();
    assert_eq!(rs, rp, "the run reports agree");
    assert_eq!(parallel.len(), 2500);
    for (k, (s, q)) in serial.iter().zip(&parallel).enumerate() {
        assert_eq!(q.index, k);
        assert_eq!(s.result.k_mesh.to_bits(), q.result.k_mesh.to_bits());
        assert_eq!(s, q);
    }
}

#[test]
fn cached_grid_gives_bit_identical_positions() {
    let a = Analysis::from_toml(TEXT).unwrap();
    let plain = a.prepare();
    let mut cached = a.prepare();
    cached.cache_grid(a.sweep().positions_per_cycle);
    let d = gearmesh::deviations::PreparedDeviations::new(a.pair(), a.deviations());
    let sweep = gearmesh::Sweep::cycles(a.sweep().positions_per_cycle, 3);
    for i in 0..sweep.len() {
        let x = gearmesh::mesh_cycle::solve_position(&plain, &d, a.force(), &sweep, i).unwrap();
        let y = gearmesh::mesh_cycle::solve_position(&cached, &d, a.force(), &sweep, i).unwrap();
        assert_eq!(x, y, "position {i}");
    }
}

/// Three uniform parameters on [0, 1] (relief amplitude and length rescaled below) for the
/// stream tests: only `study.sample` is called, nothing is solved.
fn stream_study(samples: usize) -> (Analysis, gearmesh::tolerance::ToleranceStudy) {
    let text = TEXT
        .replace("samples = 64", &format!("samples = {samples}"))
        .replace(
            "distribution = \"normal\", mean = 12.0, std = 2.0, low = 8.0, high = 16.0",
            "distribution = \"uniform\", low = 8.0, high = 16.0",
        );
    let a = Analysis::from_toml(&text).unwrap();
    let study = a.tolerance().cloned().unwrap();
    (a, study)
}

/// Uniform draws of sample k mapped back to [0, 1] (bands 8–16 µm, 0.2–0.4 mm, 0–6 rad).
fn unit_draws(a: &Analysis, study: &gearmesh::tolerance::ToleranceStudy, k: usize) -> [f64; 3] {
    let (_, v) = study.sample(a.deviations(), k);
    [(v[0] - 8.0) / 8.0, (v[1] - 0.2) / 0.2, v[2] / 6.0]
}

fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    sxy / (sxx * syy).sqrt()
}

#[test]
fn sample_streams_share_no_numbers_and_are_uncorrelated() {
    // n = 4000 samples. For independent draws the sample correlation has standard error 1/√n =
    // 0.0158; the test allows 5/√n = 0.079 (a 5σ band: a false alarm has probability < 1e-6
    // per coefficient). The shifted-copy defect of the old seeding (sample k+1's first value =
    // sample k's second) gave a lag correlation of exactly 1.
    let n = 4000;
    let (a, study) = stream_study(n);
    let draws: Vec<[f64; 3]> = (0..n).map(|k| unit_draws(&a, &study, k)).collect();
    let tol = 5.0 / (n as f64).sqrt();
    let col = |j: usize| draws.iter().map(|d| d[j]).collect::<Vec<_>>();
    // Between the parameters of one sample.
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        let r = correlation(&col(i), &col(j));
        assert!(r.abs() < tol, "params {i},{j}: r = {r}");
    }
    // Between consecutive samples, every pair of positions (the lag the old seeding aliased).
    for i in 0..3 {
        for j in 0..3 {
            let x: Vec<f64> = draws[..n - 1].iter().map(|d| d[i]).collect();
            let y: Vec<f64> = draws[1..].iter().map(|d| d[j]).collect();
            let r = correlation(&x, &y);
            assert!(r.abs() < tol, "lag 1, params {i},{j}: r = {r}");
        }
    }
    // No number is re-used anywhere in the study: 12 000 draws with 53 random bits each, a
    // chance collision has probability ≈ n²/2⁵⁴ < 1e-8.
    let mut bits: Vec<u64> = draws.iter().flatten().map(|v| v.to_bits()).collect();
    bits.sort_unstable();
    let before = bits.len();
    bits.dedup();
    assert_eq!(bits.len(), before, "a drawn value appears twice");
    // Each coordinate is uniform: mean 1/2 within 5 standard errors (0.289/√n).
    for j in 0..3 {
        let m = col(j).iter().sum::<f64>() / n as f64;
        assert!(
            (m - 0.5).abs() < 5.0 * 0.2887 / (n as f64).sqrt(),
            "mean {m}"
        );
    }
}

#[test]
fn sample_streams_are_reproducible_and_depend_on_seed_and_index_only() {
    let (a, study) = stream_study(10);
    // The same (seed, k) gives the same draws whatever was drawn before or in which order.
    let forward: Vec<[f64; 3]> = (0..10).map(|k| unit_draws(&a, &study, k)).collect();
    let backward: Vec<[f64; 3]> = (0..10).rev().map(|k| unit_draws(&a, &study, k)).collect();
    for k in 0..10 {
        assert_eq!(forward[k], backward[9 - k]);
    }
    // The stream itself: equal for equal (seed, stream), different otherwise.
    let first = |seed, k| SampleStream::new(seed, k).next_u64();
    assert_eq!(first(11, 3), first(11, 3));
    assert_ne!(first(11, 3), first(11, 4));
    assert_ne!(first(11, 3), first(12, 3));
    // Another seed gives other samples.
    let other = Analysis::from_toml(&TEXT.replace("seed = 11", "seed = 12"))
        .unwrap()
        .tolerance()
        .cloned()
        .unwrap();
    assert_eq!(other.seed(), study.seed() + 1);
    let (_, v0) = study.sample(a.deviations(), 0);
    let (_, v1) = other.sample(a.deviations(), 0);
    assert_ne!(v0, v1);
}

#[test]
fn normal_cdf_matches_tabulated_values() {
    // Φ from tables (Abramowitz & Stegun 26.2): Φ(0) = 0.5, Φ(1) = 0.841344746,
    // Φ(−3) = 0.001349898, Φ(2.5) = 0.993790335. erfcc's fractional error is < 1.2e-7.
    for (x, p) in [
        (0.0, 0.5),
        (1.0, 0.841_344_746),
        (-3.0, 0.001_349_898),
        (2.5, 0.993_790_335),
    ] {
        assert!((normal_cdf(x) - p).abs() <= 2e-7 * p.max(1e-3), "Φ({x})");
    }
}

#[test]
fn a_normal_band_without_mass_and_a_parameter_listed_twice_are_errors() {
    // Band 8..16 µm with mean 40, std 2: the band is 12σ below the mean (mass ≈ 1e-33).
    let far = TEXT.replace("mean = 12.0, std = 2.0", "mean = 40.0, std = 2.0");
    let err = Analysis::from_toml(&far).unwrap_err();
    let p = err
        .problems
        .iter()
        .find(|p| p.key == "tolerance.vary[0].mean")
        .unwrap_or_else(|| panic!("{err}"));
    assert!(p.message.contains("of the probability"), "{}", p.message);
    assert!(p.message.contains("uniform"), "{}", p.message);
    // Just enough mass is accepted: band [mean + 3σ, mean + 7σ] holds Φ(7) − Φ(3) = 1.35e-3.
    let edge = TEXT.replace("mean = 12.0, std = 2.0", "mean = 2.0, std = 2.0");
    assert!(normal_cdf(7.0) - normal_cdf(3.0) > MIN_NORMAL_BAND_MASS);
    let a = Analysis::from_toml(&edge).unwrap();
    // ... and every draw lies in the band (rejection, never a constant).
    let study = a.tolerance().cloned().unwrap();
    let draws: Vec<f64> = (0..200)
        .map(|k| study.sample(a.deviations(), k).1[0])
        .collect();
    assert!(draws.iter().all(|v| (8.0..=16.0).contains(v)));
    assert!(draws.windows(2).all(|w| w[0] != w[1]));
    // A band [mean + 3.5σ, mean + 4σ] holds 2.0e-4 < 1e-3: refused.
    let thin = TEXT.replace(
        "mean = 12.0, std = 2.0, low = 8.0, high = 16.0",
        "mean = 1.0, std = 2.0, low = 8.0, high = 9.0",
    );
    assert!(Analysis::from_toml(&thin)
        .unwrap_err()
        .problems
        .iter()
        .any(|p| p.key == "tolerance.vary[0].mean"));
    // The same parameter twice (also spelled differently: harmonics[00] is harmonics[0]).
    let twice = TEXT.replace(
        "  { parameter = \"pinion.tip_relief.length_mm\"",
        "  { parameter = \"pinion.tip_relief.amplitude_um\", distribution = \"uniform\", low = 10.0, high = 14.0 },\n  { parameter = \"pinion.tip_relief.length_mm\"",
    );
    let err = Analysis::from_toml(&twice).unwrap_err();
    let p = err
        .problems
        .iter()
        .find(|p| p.key == "tolerance.vary[1].parameter")
        .unwrap_or_else(|| panic!("{err}"));
    assert!(
        p.message.contains("already varied by tolerance.vary[0]"),
        "{}",
        p.message
    );
    let twice = TEXT.replace(
        "low = 0.0, high = 6.0 },",
        "low = 0.0, high = 6.0 },\n  { parameter = \"profile_error.harmonics[00].phase_rad\", distribution = \"uniform\", low = 0.0, high = 1.0 },",
    );
    let err = Analysis::from_toml(&twice).unwrap_err();
    assert!(
        err.problems
            .iter()
            .any(|p| p.key == "tolerance.vary[3].parameter"
                && p.message.contains("tolerance.vary[2]")),
        "{err}"
    );
}

/// ISO 1328-1:2013 single pitch tolerance f_pT = (0.001 d + 0.4 m + 5)·√2^(A−5) µm, by hand:
/// d = 40 mm, m = 1 mm: class 5 → 0.04 + 0.4 + 5 = 5.44 µm; each class step multiplies by √2.
#[test]
fn iso1328_single_pitch_tolerance_by_hand() {
    use gearmesh::tolerance::iso1328_single_pitch_tolerance_um as fpt;
    assert!((fpt(40.0, 1.0, 5) - 5.44).abs() < 1e-12);
    assert!((fpt(40.0, 1.0, 7) - 10.88).abs() < 1e-12);
    assert!((fpt(40.0, 1.0, 4) - 5.44 / 2f64.sqrt()).abs() < 1e-12);
}

const PITCH: &str = r#"
[pair]
module_mm = 1.0
face_width_mm = 20.0
[pinion]
teeth = 40
bore_radius_mm = 6.0
[gear]
teeth = 40
bore_radius_mm = 6.0
[gear.runout]
eccentricity_um = 5.0
[sweep]
positions_per_cycle = 24
span = "pinion_revolution"
[tolerance]
samples = 24
seed = 5
vary = [
  { parameter = "pinion.pitch_deviation.single_um", distribution = "iso1328", class = 6 },
  { parameter = "gear.runout.phase_deg", distribution = "uniform", low = 0.0, high = 360.0 },
]
"#;

/// Per-tooth draws: every sample's single pitch deviations close around the gear (the last
/// tooth's cumulative deviation is the nominal 0 again, to round-off), lie within ±f_pT, differ
/// from sample to sample, and the study over a pinion revolution is reproducible; every sample's
/// LSTE peak-to-peak exceeds the perfect gear's (pitch errors and runout only add to it).
#[test]
fn pitch_and_runout_are_drawn_per_tooth_over_a_revolution() {
    let a = Analysis::from_toml(PITCH).unwrap();
    let study = a.tolerance().unwrap();
    let fpt = gearmesh::tolerance::iso1328_single_pitch_tolerance_um(40.0, 1.0, 6);
    let (d0, v0) = study.sample(a.deviations(), 0);
    let (d1, _) = study.sample(a.deviations(), 1);
    let p0 = &d0.pinion_teeth.pitch;
    assert_eq!(p0.len(), 40);
    assert!(p0[39].abs() < 1e-18, "closed: {}", p0[39]);
    for k in 0..40 {
        let f = (p0[k] - if k == 0 { 0.0 } else { p0[k - 1] }) * 1e6;
        // Each drawn f lies in ±f_pT; removing the mean moves it by at most f_pT.
        assert!(f.abs() <= 2.0 * fpt + 1e-9, "tooth {}: {f}", k + 1);
    }
    assert_ne!(p0, &d1.pinion_teeth.pitch);
    let (lo, hi) = p0
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    assert!((v0[0] - (hi - lo) * 1e6).abs() < 1e-9, "recorded F_p");
    let p = a.prepare();
    let r1 = run_study(&a, &p, study, true).unwrap();
    let r2 = run_study(&a, &p, study, false).unwrap();
    assert_eq!(r1, r2);
    let perfect = gearmesh::deviations::PreparedDeviations::new(a.pair(), &Default::default());
    let base = a
        .driver_with(&p, &perfect, a.force())
        .run(&mut |_: &gearmesh::SweepPoint| {})
        .unwrap()
        .summary
        .lste_pp_um;
    for s in &r1.samples {
        assert!(
            s.lste_pp_um > base,
            "sample {}: {} vs {base}",
            s.index,
            s.lste_pp_um
        );
    }
}

#[test]
fn per_tooth_parameters_need_a_revolution() {
    let text = PITCH.replace("span = \"pinion_revolution\"", "");
    let e = Analysis::from_toml(&text).unwrap_err().to_string();
    assert!(e.contains("sweep.span"), "{e}");
    let text = PITCH.replace("[gear.runout]\neccentricity_um = 5.0\n", "");
    let e = Analysis::from_toml(&text).unwrap_err().to_string();
    assert!(e.contains("does not define"), "{e}");
    let text = PITCH.replace("class = 6", "class = 14");
    let e = Analysis::from_toml(&text).unwrap_err().to_string();
    assert!(e.contains("tolerance class in [1, 11]"), "{e}");
}
