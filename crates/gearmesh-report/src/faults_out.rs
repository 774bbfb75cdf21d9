//! Runs with tooth faults (docs/model.md §19): the healthy twin (the same input without its
//! faults, solved by the same driver), the passes of the faulty teeth through the mesh, and the
//! comparison written as `faults.csv` and `faults_summary.json` (figure: `plots::render_faults`).

use std::io::Write;

use anyhow::Context;
use gearmesh::{Analysis, Side, SweepPoint};

use crate::config::Variant;
use crate::dynamics_out::ExcitationSamples;
use crate::runner::{self, VariantResult, MAX_TRACE_POINTS};
use crate::table::{Chunk, Column, Columns, Rows};

/// Which positions of the figures' decimated trace have a faulty tooth in the zone; collected
/// while the faulty run streams past (the same decimation as [`runner::Samples`]).
#[derive(Debug, Clone)]
pub struct PassTracker {
    stride: usize,
    n: usize,
    pinion: Vec<u32>,
    gear: Vec<u32>,
    /// Per kept trace position: a faulty tooth is in the theoretical zone.
    pub in_mesh: Vec<bool>,
}

impl PassTracker {
    /// A tracker for `a`'s sweep; None when the gears have no fault.
    pub fn new(a: &Analysis) -> Option<Self> {
        if a.faults().is_empty() {
            return None;
        }
        let n = a.sweep().len();
        Some(Self {
            stride: n.div_ceil(MAX_TRACE_POINTS).max(1),
            n,
            pinion: a.faults().faulty_teeth(Side::Pinion),
            gear: a.faults().faulty_teeth(Side::Gear),
            in_mesh: Vec::new(),
        })
    }

    /// One position of the faulty run.
    pub fn push(&mut self, p: &SweepPoint) {
        let i = p.index;
        if i.is_multiple_of(self.stride) || i + 1 == self.n {
            let on = p.result.pairs().iter().any(|c| {
                self.pinion.contains(&c.pinion_tooth) || self.gear.contains(&c.gear_tooth)
            });
            self.in_mesh.push(on);
        }
    }
}

/// The faulty run beside its healthy twin.
#[derive(Debug, Clone)]
pub struct FaultComparison {
    /// The same input without faults.
    pub healthy: VariantResult,
    /// Per trace position of the faulty run: a faulty tooth is in the zone.
    pub in_mesh: Vec<bool>,
    /// The faults, for the legend (`pinion tooth 3: crack 0.5 mm at 45°`).
    pub label: String,
    /// The twin's excitation for its dynamics, when the run has `[dynamics]`.
    pub healthy_excitation: Option<ExcitationSamples>,
    /// The twin's LSTE at every position (m), when the run keeps its signature.
    pub healthy_lste: Option<Vec<f64>>,
}

/// Relative drop of K_mesh and rise of LSTE against the healthy twin (over the trace).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FaultSummary {
    /// Largest K_mesh drop (%), (K_healthy − K_faulty)/K_healthy.
    pub k_mesh_drop_max_percent: f64,
    /// Drop of the mean K_mesh over the sweep (%).
    pub k_mesh_mean_drop_percent: f64,
    /// Largest LSTE increase (µm).
    pub lste_rise_max_um: f64,
    /// Peak-to-peak LSTE of the faulty and of the healthy run (µm).
    pub lste_pp_um: (f64, f64),
}

/// Solves the healthy twin of `v` (its faults removed), collecting its excitation for the
/// dynamics (with `[dynamics]`) and its LSTE (when `lste` asks).
pub fn compare(v: &Variant, tracker: PassTracker, lste: bool) -> anyhow::Result<FaultComparison> {
    let mut twin = v.clone();
    twin.analysis = v.analysis.without_faults();
    let mut excitation = v
        .spec
        .dynamics
        .is_some()
        .then(|| ExcitationSamples::new(&v.analysis));
    let mut series = lste.then(|| Vec::with_capacity(v.analysis.sweep().len()));
    let healthy = runner::solve(&twin, &mut (), |p| {
        if let Some(x) = excitation.as_mut() {
            x.push(p);
        }
        if let Some(l) = series.as_mut() {
            l.push(p.result.lste);
        }
        Ok(())
    })
    .context("solving the healthy twin")?;
    Ok(FaultComparison {
        healthy,
        in_mesh: tracker.in_mesh,
        label: label(&v.analysis),
        healthy_excitation: excitation,
        healthy_lste: series,
    })
}

/// A short description of every fault of `a`.
pub fn label(a: &Analysis) -> String {
    let mut items = Vec::new();
    for (side, name) in [(Side::Pinion, "pinion"), (Side::Gear, "gear")] {
        let f = a.faults().on(side);
        for c in f.cracks() {
            items.push(format!(
                "{name} tooth {}: crack {} mm at {}°",
                c.tooth,
                trim(c.depth * 1e3),
                trim(c.angle.to_degrees())
            ));
        }
        for s in f.spalls() {
            items.push(format!(
                "{name} tooth {}: spall {} × {} mm",
                s.tooth,
                trim(s.length * 1e3),
                trim(s.width * 1e3)
            ));
        }
        for b in f.broken() {
            items.push(format!(
                "{name} tooth {}: {} % broken",
                b.tooth,
                trim(b.fraction * 100.0)
            ));
        }
    }
    items.join("; ")
}

fn trim(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The comparison's summary numbers.
pub fn summary(faulty: &VariantResult, cmp: &FaultComparison) -> FaultSummary {
    let (f, h) = (&faulty.trace, &cmp.healthy.trace);
    let drop = f
        .k_mesh
        .iter()
        .zip(&h.k_mesh)
        .map(|(kf, kh)| 1.0 - kf / kh)
        .fold(f64::NEG_INFINITY, f64::max);
    let rise = f
        .lste_um
        .iter()
        .zip(&h.lste_um)
        .map(|(lf, lh)| lf - lh)
        .fold(f64::NEG_INFINITY, f64::max);
    FaultSummary {
        k_mesh_drop_max_percent: 100.0 * drop,
        k_mesh_mean_drop_percent: 100.0
            * (1.0 - faulty.summary.k_mesh_mean_n_per_m / cmp.healthy.summary.k_mesh_mean_n_per_m),
        lste_rise_max_um: rise,
        lste_pp_um: (faulty.summary.lste_pp_um, cmp.healthy.summary.lste_pp_um),
    }
}

/// `faults.csv`: per trace position the angle, K_mesh and LSTE of the healthy and the faulty
/// run, and whether a faulty tooth is in the zone.
#[derive(Debug, Clone, Copy)]
pub struct FaultsTable;

/// One row of [`FaultsTable`]: trace position `j` of the faulty run and its healthy twin.
#[derive(Debug, Clone, Copy)]
pub struct FaultsRow<'a> {
    faulty: &'a runner::Samples,
    healthy: &'a runner::Samples,
    in_mesh: bool,
    j: usize,
}

impl Columns for FaultsTable {
    fn columns(&self) -> Vec<Column> {
        let mut c: Vec<Column> = [
            "angle_deg",
            "k_mesh_healthy_n_per_m",
            "k_mesh_faulty_n_per_m",
            "lste_healthy_um",
            "lste_faulty_um",
        ]
        .map(Column::float)
        .into();
        c.push(Column::int("faulty_tooth_in_mesh"));
        c
    }
}

impl Rows<FaultsRow<'_>> for FaultsTable {
    fn rows(&self, r: &FaultsRow<'_>, chunk: &mut Chunk) {
        let (f, h, j) = (r.faulty, r.healthy, r.j);
        chunk
            .row()
            .float(f.angle_deg[j])
            .float(h.k_mesh[j])
            .float(f.k_mesh[j])
            .float(h.lste_um[j])
            .float(f.lste_um[j])
            .int(i64::from(r.in_mesh));
    }
}

/// Writes `faults.csv` through the table writer ([`FaultsTable`]).
pub fn write_csv(
    w: impl Write + Send,
    faulty: &VariantResult,
    cmp: &FaultComparison,
) -> anyhow::Result<()> {
    let (f, h) = (&faulty.trace, &cmp.healthy.trace);
    let rows: Vec<FaultsRow<'_>> = (0..f.len().min(h.len()))
        .map(|j| FaultsRow {
            faulty: f,
            healthy: h,
            in_mesh: cmp.in_mesh.get(j).copied().unwrap_or(false),
            j,
        })
        .collect();
    crate::table::write_all(w, crate::table::TableFormat::Csv, FaultsTable, &rows)?;
    Ok(())
}

/// `faults_summary.json`: the faults and [`FaultSummary`].
pub fn write_summary(
    w: impl Write,
    a: &Analysis,
    faulty: &VariantResult,
    cmp: &FaultComparison,
) -> anyhow::Result<()> {
    let mut list = Vec::new();
    for (side, name) in [(Side::Pinion, "pinion"), (Side::Gear, "gear")] {
        let f = a.faults().on(side);
        for c in f.cracks() {
            list.push(serde_json::json!({"gear": name, "kind": "crack", "tooth": c.tooth,
                "depth_mm": c.depth * 1e3, "angle_deg": c.angle.to_degrees(), "width_mm": c.width * 1e3}));
        }
        for s in f.spalls() {
            list.push(serde_json::json!({"gear": name, "kind": "spall", "tooth": s.tooth,
                "start_roll_mm": s.start_roll * 1e3, "length_mm": s.length * 1e3, "width_mm": s.width * 1e3,
                "depth_um": s.depth.map(|d| d * 1e6)}));
        }
        for b in f.broken() {
            list.push(
                serde_json::json!({"gear": name, "kind": "broken_tooth", "tooth": b.tooth,
                "fraction": b.fraction, "remaining_tip_radius_mm": b.tip_radius * 1e3}),
            );
        }
    }
    let doc = serde_json::json!({
        "faults": list,
        "description": cmp.label,
        "comparison": summary(faulty, cmp),
        "k_mesh_mean_n_per_m": { "faulty": faulty.summary.k_mesh_mean_n_per_m, "healthy": cmp.healthy.summary.k_mesh_mean_n_per_m },
        "k_mesh_min_n_per_m": { "faulty": faulty.summary.k_mesh_min_n_per_m, "healthy": cmp.healthy.summary.k_mesh_min_n_per_m },
    });
    serde_json::to_writer_pretty(w, &doc)?;
    Ok(())
}
