//! The sweep, run with the GIL released and interruptible: positions are solved in slices of at
//! most [`SLICE`] of wall time outside the GIL; between slices the GIL is taken back and
//! `check_signals()` raises `KeyboardInterrupt` on Ctrl-C.

use std::time::{Duration, Instant};

use gearmesh::{Analysis, PreparedDeviations, PreparedPair, Summary, SweepPoint, Warning};
use pyo3::prelude::*;

use crate::errors::BindError;

/// Longest stretch solved without looking at signals.
pub const SLICE: Duration = Duration::from_millis(50);

/// The sweep as columns (SI), ready to become numpy arrays.
#[derive(Debug, Clone, Default)]
pub struct Columns {
    /// Tooth-pair columns (pairs in the zone at the start of the cycle, as in the CLI's mesh.csv).
    pub pair_columns: usize,
    /// Pinion angle θ (degrees).
    pub angle_deg: Vec<f64>,
    /// K_mesh (N/m).
    pub k_mesh: Vec<f64>,
    /// δ_NSTE (m).
    pub nste: Vec<f64>,
    /// δ_LSTE (m).
    pub lste: Vec<f64>,
    /// Pairs carrying load.
    pub loaded_pairs: Vec<i64>,
    /// ISO 6336-1 K_Hβ over b/20 face strips (1 unsliced; docs/model.md §22.6).
    pub k_h_beta: Vec<f64>,
    /// Pairs in the theoretical zone.
    pub pairs_in_zone: Vec<i64>,
    /// F_k (N), row-major positions × pair_columns, 0 outside the zone.
    pub force: Vec<f64>,
    /// Lsr_k, same layout.
    pub lsr: Vec<f64>,
    /// s_k (m), same layout, 0 outside the zone.
    pub s: Vec<f64>,
    /// Pinion tooth of slot k (1-based), same layout, 0 outside the zone.
    pub pinion_tooth: Vec<i64>,
    /// Gear tooth of slot k, same layout, 0 outside the zone.
    pub gear_tooth: Vec<i64>,
}

impl Columns {
    fn new(pair_columns: usize, n: usize) -> Self {
        let cap = n.min(1 << 22);
        Self {
            pair_columns,
            angle_deg: Vec::with_capacity(cap),
            k_mesh: Vec::with_capacity(cap),
            nste: Vec::with_capacity(cap),
            lste: Vec::with_capacity(cap),
            loaded_pairs: Vec::with_capacity(cap),
            k_h_beta: Vec::with_capacity(cap),
            pairs_in_zone: Vec::with_capacity(cap),
            force: Vec::with_capacity(cap * pair_columns),
            lsr: Vec::with_capacity(cap * pair_columns),
            s: Vec::with_capacity(cap * pair_columns),
            pinion_tooth: Vec::with_capacity(cap * pair_columns),
            gear_tooth: Vec::with_capacity(cap * pair_columns),
        }
    }

    fn push(&mut self, p: &SweepPoint) {
        let r = &p.result;
        self.angle_deg.push(p.theta.to_degrees());
        self.k_mesh.push(r.k_mesh);
        self.nste.push(r.nste);
        self.lste.push(r.lste);
        self.loaded_pairs.push(r.loaded_pairs as i64);
        self.k_h_beta.push(r.k_h_beta);
        // Per tooth pair (a sliced pair's contacts summed; unsliced: the contacts unchanged).
        let pairs = r.tooth_pairs();
        self.pairs_in_zone.push(pairs.len() as i64);
        for k in 0..self.pair_columns {
            let pr = pairs.get(k);
            self.force.push(pr.map_or(0.0, |q| q.force));
            self.lsr.push(pr.map_or(0.0, |q| q.load_share));
            self.s.push(pr.map_or(0.0, |q| q.s));
            self.pinion_tooth
                .push(pr.map_or(0, |q| i64::from(q.pinion_tooth)));
            self.gear_tooth
                .push(pr.map_or(0, |q| i64::from(q.gear_tooth)));
        }
    }

    /// Number of positions.
    pub fn len(&self) -> usize {
        self.k_mesh.len()
    }
}

/// What to keep of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Keep {
    /// Every position as columns plus the summary.
    Columns,
    /// The summary only (plus K_mesh, LSTE and loaded pairs when `full`).
    Summary { full: bool },
}

/// A finished sweep.
pub struct Solved {
    /// The columns (empty in `Keep::Summary { full: false }`).
    pub columns: Columns,
    /// Summary statistics, as `gearmesh run` computes them.
    pub summary: Summary,
    /// Every warning of the run, from the engine's one report ([`Analysis::warnings`]), as the
    /// CLI prints them.
    pub warnings: Vec<Warning>,
}

/// Solves every position of `analysis`'s sweep through the engine's one driver, in slices of at
/// most [`SLICE`] of wall time with the GIL released, checking for Ctrl-C between slices.
pub fn sweep(
    py: Python<'_>,
    analysis: &Analysis,
    prepared: &PreparedPair,
    deviations: &PreparedDeviations,
    keep: Keep,
) -> Result<Solved, BindError> {
    let n = analysis.sweep().len();
    // Tooth pairs at θ_loc = 0, the most over the cycle (a helical contact line spans b tan β_b
    // more of the line of action): the CLI's mesh.csv columns.
    let pair_columns = gearmesh_report::export::pair_columns(analysis);
    let mut columns = match keep {
        Keep::Columns => Columns::new(pair_columns, n),
        Keep::Summary { full: true } => Columns::new(0, n),
        Keep::Summary { full: false } => Columns::new(0, 0),
    };
    let store = keep != Keep::Summary { full: false };
    let mut driver = analysis
        .driver_with(prepared, deviations, analysis.force())
        .parallel(true);
    /// Positions between clock readings inside a slice.
    const STEP: usize = 1024;
    while !driver.is_finished() {
        py.detach(|| -> Result<(), gearmesh::PositionError> {
            let t0 = Instant::now();
            let mut sink = |p: &SweepPoint| {
                if store {
                    columns.push(p);
                }
            };
            while !driver.is_finished() {
                driver.advance(STEP, &mut sink)?;
                if t0.elapsed() >= SLICE {
                    break;
                }
            }
            Ok(())
        })?;
        py.check_signals()?;
    }
    let report = driver.finish();
    Ok(Solved {
        columns,
        summary: report.summary,
        warnings: report.warnings,
    })
}
