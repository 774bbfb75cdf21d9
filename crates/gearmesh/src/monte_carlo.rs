//! Runs a [`ToleranceStudy`] (the validated Monte Carlo study of [`crate::tolerance`]): each
//! sample's deviations through the one sweep driver, the per-sample LSTE peak-to-peak and K_mesh
//! mean and ripple, and their distributions over the samples. Samples are independent (their own
//! random streams), so the parallel run (rayon) is bit-identical to the serial one.

use rayon::prelude::*;
use serde::Serialize;
use std::borrow::Cow;

use crate::analysis::Analysis;
use crate::deviations::PreparedDeviations;
use crate::driver::{Flow, Sink, SweepDriver};
use crate::mesh_cycle::{PositionError, Span, Sweep, SweepPoint};
use crate::model::{PreparedPair, Warning};
use crate::tolerance::ToleranceStudy;

/// The outcome of one sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampleResult {
    /// Sample index.
    pub index: usize,
    /// The drawn values, in the order of `vary`, in the parameters' input units.
    pub values: Vec<f64>,
    /// Peak-to-peak LSTE (µm).
    pub lste_pp_um: f64,
    /// Mean K_mesh (N/m).
    pub k_mesh_mean_n_per_m: f64,
    /// K_mesh ripple max − min (N/m).
    pub k_mesh_ripple_n_per_m: f64,
    /// What this sample's sweep found beyond the nominal pair's warnings (a pair never loaded,
    /// say), from the driver's report.
    pub warnings: Vec<Warning>,
}

/// Percentiles and moments of one metric over the samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Distribution1 {
    /// Mean.
    pub mean: f64,
    /// Standard deviation (n − 1).
    pub std: f64,
    /// Minimum.
    pub min: f64,
    /// 5th percentile.
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Maximum.
    pub max: f64,
}

impl Distribution1 {
    /// Statistics of `values` (percentiles by linear interpolation between order statistics).
    pub fn of(values: &[f64]) -> Self {
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let pct = |p: f64| {
            if n == 1 {
                return v[0];
            }
            let x = p * (n - 1) as f64;
            let (i, f) = (x.floor() as usize, x - x.floor());
            if i + 1 < n {
                v[i] + f * (v[i + 1] - v[i])
            } else {
                v[n - 1]
            }
        };
        let mean = v.iter().sum::<f64>() / n as f64;
        let var = if n > 1 {
            v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64
        } else {
            0.0
        };
        Self {
            mean,
            std: var.sqrt(),
            min: v[0],
            p5: pct(0.05),
            p50: pct(0.5),
            p95: pct(0.95),
            max: v[n - 1],
        }
    }
}

/// A finished study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToleranceResult {
    /// Every sample, in index order.
    pub samples: Vec<SampleResult>,
    /// Distribution of the LSTE peak-to-peak (µm).
    pub lste_pp_um: Distribution1,
    /// Distribution of the mean K_mesh (N/m).
    pub k_mesh_mean_n_per_m: Distribution1,
    /// Distribution of the K_mesh ripple (N/m).
    pub k_mesh_ripple_n_per_m: Distribution1,
}

/// Samples solved per batch of the parallel path: progress is reported after each batch (the
/// samples are independent, so the batches change nothing in the results).
const SAMPLES_PER_BATCH: usize = 64;

/// Runs the study; `parallel` uses every rayon thread (results identical to the serial run).
pub fn run_study(
    analysis: &Analysis,
    prepared: &PreparedPair,
    study: &ToleranceStudy,
    parallel: bool,
) -> Result<ToleranceResult, PositionError> {
    run_study_with_progress(analysis, prepared, study, parallel, &mut |_| {})
}

/// [`run_study`], calling `done(n)` on the calling thread as each batch of n samples finishes.
pub fn run_study_with_progress(
    analysis: &Analysis,
    prepared: &PreparedPair,
    study: &ToleranceStudy,
    parallel: bool,
    done: &mut dyn FnMut(usize),
) -> Result<ToleranceResult, PositionError> {
    // Every sample solves the same grid: cache its geometry once (identical results).
    let mut cached = prepared.clone();
    cached.cache_grid(analysis.sweep().positions_per_cycle);
    let nominal = analysis.check_warnings(&cached);
    let one = |k| sample_on(analysis, &cached, &nominal, study, k);
    let mut samples: Vec<SampleResult> = Vec::with_capacity(study.samples());
    let mut start = 0;
    while start < study.samples() {
        let end = (start + SAMPLES_PER_BATCH).min(study.samples());
        let batch: Vec<SampleResult> = if parallel {
            (start..end)
                .into_par_iter()
                .map(one)
                .collect::<Result<_, _>>()?
        } else {
            (start..end).map(one).collect::<Result<_, _>>()?
        };
        samples.extend(batch);
        done(end - start);
        start = end;
    }
    let pick =
        |f: fn(&SampleResult) -> f64| Distribution1::of(&samples.iter().map(f).collect::<Vec<_>>());
    Ok(ToleranceResult {
        lste_pp_um: pick(|s| s.lste_pp_um),
        k_mesh_mean_n_per_m: pick(|s| s.k_mesh_mean_n_per_m),
        k_mesh_ripple_n_per_m: pick(|s| s.k_mesh_ripple_n_per_m),
        samples,
    })
}

/// The extremes and the sum a sample reports, gathered as the driver hands its positions on.
struct SampleStats {
    k_min: f64,
    k_max: f64,
    k_sum: f64,
    l_min: f64,
    l_max: f64,
}

impl Sink for SampleStats {
    type Error = PositionError;

    fn position(&mut self, p: &SweepPoint) -> Result<Flow, PositionError> {
        let r = &p.result;
        self.k_min = self.k_min.min(r.k_mesh);
        self.k_max = self.k_max.max(r.k_mesh);
        self.k_sum += r.k_mesh;
        self.l_min = self.l_min.min(r.lste);
        self.l_max = self.l_max.max(r.lste);
        Ok(Flow::Continue)
    }
}

/// Solves sample `k` of `study` through the driver over one mesh cycle of `analysis`'s sweep,
/// or over its whole span when it spans revolutions (constant memory).
pub fn run_sample(
    analysis: &Analysis,
    prepared: &PreparedPair,
    study: &ToleranceStudy,
    k: usize,
) -> Result<SampleResult, PositionError> {
    sample_on(
        analysis,
        prepared,
        &analysis.check_warnings(prepared),
        study,
        k,
    )
}

fn sample_on(
    analysis: &Analysis,
    prepared: &PreparedPair,
    nominal: &[Warning],
    study: &ToleranceStudy,
    k: usize,
) -> Result<SampleResult, PositionError> {
    let (dev, values) = study.sample(analysis.deviations(), k);
    let dev = PreparedDeviations::new(prepared.pair(), &dev);
    let sweep = analysis.sweep();
    // One mesh cycle when all teeth are alike (later cycles repeat it); the whole span when the
    // sweep spans revolutions (the teeth differ from cycle to cycle).
    let one = match sweep.span {
        Span::MeshCycle => Sweep::cycles(sweep.positions_per_cycle, 1),
        _ => *sweep,
    };
    let mut stats = SampleStats {
        k_min: f64::INFINITY,
        k_max: f64::NEG_INFINITY,
        k_sum: 0.0,
        l_min: f64::INFINITY,
        l_max: f64::NEG_INFINITY,
    };
    let mut driver = SweepDriver::over(
        analysis,
        Cow::Borrowed(prepared),
        Cow::Owned(dev),
        analysis.force(),
        one,
    );
    driver.advance(usize::MAX, &mut stats)?;
    Ok(SampleResult {
        index: k,
        values,
        lste_pp_um: (stats.l_max - stats.l_min) * 1e6,
        k_mesh_mean_n_per_m: stats.k_sum / one.len() as f64,
        k_mesh_ripple_n_per_m: stats.k_max - stats.k_min,
        warnings: driver
            .findings()
            .into_iter()
            .filter(|w| !nominal.contains(w))
            .collect(),
    })
}
