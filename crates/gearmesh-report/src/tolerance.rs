//! The `[tolerance]` Monte Carlo study of a run: the engine's study (every sample through the
//! sweep driver, on all rayon threads, bit-identical to a serial run) with progress per batch of
//! samples, its non-finite guard and `tolerance_summary.json`.

use gearmesh::{Analysis, ToleranceResult, ToleranceStudy};

use crate::runner::Progress;
use crate::Failure;

/// Runs `study` of `a`, reporting the samples to `progress` as they finish (a stage of
/// `study.samples()` units). A sample with a non-finite result is refused: nothing is written.
pub fn run(
    a: &Analysis,
    study: &ToleranceStudy,
    progress: &mut dyn Progress,
) -> Result<ToleranceResult, Failure> {
    let prepared = a.prepare();
    progress.start(study.samples() as u64, "samples");
    let result =
        gearmesh::monte_carlo::run_study_with_progress(a, &prepared, study, true, &mut |n| {
            progress.advance(n as u64)
        })
        .map_err(|e| anyhow::anyhow!("tolerance study: {e}"))?;
    progress.finish();
    if let Some(s) = result.samples.iter().find(|s| {
        ![s.lste_pp_um, s.k_mesh_mean_n_per_m, s.k_mesh_ripple_n_per_m]
            .iter()
            .chain(&s.values)
            .all(|v| v.is_finite())
    }) {
        return Err(anyhow::anyhow!(
            "tolerance sample {} has a non-finite result: nothing was written; please report this input",
            s.index
        )
        .into());
    }
    Ok(result)
}

/// `tolerance_summary.json`: the study's definition and the distributions of its metrics.
pub fn summary_json(
    a: &Analysis,
    study: &ToleranceStudy,
    result: &ToleranceResult,
) -> serde_json::Value {
    serde_json::json!({
        "samples": study.samples(),
        "seed": study.seed(),
        "positions_per_cycle": a.sweep().positions_per_cycle,
        "vary": study.vary().iter().map(|(k, _, d)| serde_json::json!({"parameter": k, "distribution": d})).collect::<Vec<_>>(),
        "lste_pp_um": result.lste_pp_um,
        "k_mesh_mean_n_per_m": result.k_mesh_mean_n_per_m,
        "k_mesh_ripple_n_per_m": result.k_mesh_ripple_n_per_m,
    })
}

/// Every warning of the samples, once each, with the samples that raised it (`sample 3, 7: …`).
pub fn sample_warnings(result: &ToleranceResult) -> Vec<String> {
    let mut seen: Vec<(&gearmesh::Warning, Vec<usize>)> = Vec::new();
    for s in &result.samples {
        for w in &s.warnings {
            match seen.iter_mut().find(|(x, _)| *x == w) {
                Some((_, idx)) => idx.push(s.index),
                None => seen.push((w, vec![s.index])),
            }
        }
    }
    seen.into_iter()
        .map(|(w, idx)| {
            let shown: Vec<String> = idx.iter().take(8).map(usize::to_string).collect();
            let more = if idx.len() > 8 { ", …" } else { "" };
            format!(
                "tolerance sample{} {}{more}: {}",
                if idx.len() == 1 { "" } else { "s" },
                shown.join(", "),
                w.message
            )
        })
        .collect()
}
