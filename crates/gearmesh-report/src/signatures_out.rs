//! Run-up maps and fault signatures as tables (docs/model.md §27): the order spectra of every
//! speed (`dynamics_spectra`), the sidebands f_m ± k f_r of both shafts per speed
//! (`dynamics_sidebands`), and the same signatures of the quasi-static LSTE of a revolution or
//! hunting-period run (`sidebands`, and a `signatures` block in `summary.json`). With faults,
//! the healthy twin's amplitudes and indicators stand beside the faulty run's.

use gearmesh::dynamics::SpeedResult;
use gearmesh::signatures::{self, Indicators, OrderSpectrum, Record, Sideband, Signature};

use anyhow::Context;

use crate::output_dir::Folder;
use crate::table::{write_all, Chunk, Column, Columns, Rows, TableFormat};

/// `dynamics_spectra`: per speed and pinion order, the amplitude and phase of the DTE, the
/// dynamic mesh force and (with bearings) both bearing forces; with faults, the healthy DTE.
#[derive(Debug, Clone, Copy)]
pub struct SpectraTable {
    /// The bearing model's forces are present.
    pub bearings: bool,
    /// A healthy twin stands beside the run.
    pub healthy: bool,
}

/// One speed of the faulty (or only) run and its healthy twin's.
#[derive(Debug, Clone, Copy)]
pub struct SpeedPair<'a> {
    /// The run's result.
    pub run: &'a SpeedResult,
    /// The healthy twin's at the same speed.
    pub healthy: Option<&'a SpeedResult>,
}

impl Columns for SpectraTable {
    fn columns(&self) -> Vec<Column> {
        let mut c: Vec<Column> = [
            "speed_rpm",
            "order",
            "frequency_hz",
            "mesh_harmonic",
            "dte_amplitude_um",
            "dte_phase_deg",
            "mesh_force_amplitude_n",
            "mesh_force_phase_deg",
        ]
        .map(Column::float)
        .into();
        if self.bearings {
            c.extend(
                [
                    "bearing_force_pinion_amplitude_n",
                    "bearing_force_pinion_phase_deg",
                    "bearing_force_gear_amplitude_n",
                    "bearing_force_gear_phase_deg",
                ]
                .map(Column::float),
            );
        }
        if self.healthy {
            c.push(Column::float("dte_amplitude_healthy_um"));
        }
        c
    }
}

impl Rows<SpeedPair<'_>> for SpectraTable {
    fn rows(&self, p: &SpeedPair<'_>, chunk: &mut Chunk) {
        let Some(s) = &p.run.spectra else { return };
        let healthy = p.healthy.and_then(|h| h.spectra.as_ref());
        let shaft_hz = p.run.speed_rpm / 60.0;
        let zp = f64::from(s.record.pinion_teeth);
        let sp = &s.dte.spectrum;
        for h in 1..sp.len() {
            let order = sp.order(h);
            let mut row = chunk.row();
            row.float(p.run.speed_rpm)
                .float(order)
                .float(order * shaft_hz)
                .float(order / zp)
                .float(sp.amplitude(h) * 1e6)
                .float(sp.phase(h).to_degrees())
                .float(s.mesh_force.amplitude(h))
                .float(s.mesh_force.phase(h).to_degrees());
            if self.bearings {
                for b in [&s.bearing_force_pinion, &s.bearing_force_gear] {
                    row.opt(b.as_ref().map(|b| b.amplitude(h)))
                        .opt(b.as_ref().map(|b| b.phase(h).to_degrees()));
                }
            }
            if self.healthy {
                row.opt(healthy.map(|t| t.dte.spectrum.amplitude_at(&t.record, order) * 1e6));
            }
        }
    }
}

/// The sideband tables: one row per shaft, mesh harmonic and sideband k; `dynamics_sidebands`
/// (per speed, with `speed_rpm` and `frequency_hz`) or `sidebands` (the quasi-static LSTE).
#[derive(Debug, Clone, Copy)]
pub struct SidebandTable {
    /// Per speed of a dynamic run (else the quasi-static record).
    pub dynamic: bool,
    /// A healthy twin stands beside the run.
    pub healthy: bool,
}

/// The sidebands of one record (its signature, in m) and the twin's, at a speed (rpm) if any.
#[derive(Debug, Clone, Copy)]
pub struct SidebandSet<'a> {
    /// Pinion speed (rpm) of a dynamic record.
    pub speed_rpm: Option<f64>,
    /// The run's signature.
    pub run: &'a Signature,
    /// The healthy twin's.
    pub healthy: Option<&'a Signature>,
}

impl Columns for SidebandTable {
    fn columns(&self) -> Vec<Column> {
        let mut c = Vec::new();
        if self.dynamic {
            c.push(Column::float("speed_rpm"));
        }
        c.push(Column::text("shaft"));
        c.extend(["mesh_harmonic", "sideband"].map(Column::int));
        c.push(Column::float("order"));
        if self.dynamic {
            c.push(Column::float("frequency_hz"));
        }
        let signal = if self.dynamic { "dte" } else { "lste" };
        c.push(Column::float(format!("{signal}_amplitude_um")));
        c.push(Column::float("relative_to_mesh_db"));
        if self.healthy {
            c.push(Column::float(format!("{signal}_amplitude_healthy_um")));
        }
        c
    }
}

/// 20 log10(a / mesh) (dB), missing when either is zero.
pub fn relative_db(a: f64, mesh: f64) -> Option<f64> {
    (a > 0.0 && mesh > 0.0).then(|| 20.0 * (a / mesh).log10())
}

impl Rows<SidebandSet<'_>> for SidebandTable {
    fn rows(&self, set: &SidebandSet<'_>, chunk: &mut Chunk) {
        for (i, b) in set.run.sidebands.iter().enumerate() {
            let mut row = chunk.row();
            if let Some(s) = set.speed_rpm.filter(|_| self.dynamic) {
                row.float(s);
            }
            row.text(b.shaft)
                .int(i64::from(b.mesh_harmonic))
                .int(i64::from(b.sideband))
                .float(b.order);
            if let Some(s) = set.speed_rpm.filter(|_| self.dynamic) {
                row.float(b.order * s / 60.0);
            }
            row.float(b.amplitude * 1e6)
                .opt(relative_db(b.amplitude, b.mesh_amplitude));
            if self.healthy {
                let twin: Option<&Sideband> = set.healthy.and_then(|h| h.sidebands.get(i));
                row.opt(twin.map(|t| t.amplitude * 1e6));
            }
        }
    }
}

/// The indicators of one record as JSON, RMS values in µm (the record in m).
pub fn indicators_json(i: &Indicators) -> serde_json::Value {
    serde_json::json!({
        "fm0": i.fm0,
        "fm4": i.fm4,
        "na4": i.na4,
        "residual_rms_um": i.residual_rms * 1e6,
        "difference_rms_um": i.difference_rms * 1e6,
        "sideband_level_pinion": i.sideband_level_pinion,
        "sideband_level_gear": i.sideband_level_gear,
    })
}

/// The largest amplitudes of a spectrum in µm (at most `n`, descending), as `[order, µm]`.
pub fn top_orders(s: &OrderSpectrum, n: usize) -> Vec<[f64; 2]> {
    let mut v: Vec<[f64; 2]> = (1..s.len())
        .map(|h| [s.order(h), s.amplitude(h) * 1e6])
        .collect();
    v.sort_by(|a, b| b[1].total_cmp(&a[1]));
    v.truncate(n);
    v
}

/// The quasi-static signature of a run over whole revolutions: `sidebands` (CSV or Parquet)
/// and the `signatures` block of `summary.json`, the healthy twin's beside it (LSTE in m, the
/// sweep's positions from θ = 0).
pub fn write_quasi_static(
    staging: &Folder,
    format: TableFormat,
    record: &Record,
    lste: &[f64],
    healthy: Option<&[f64]>,
) -> anyhow::Result<()> {
    let run = Signature::new(lste, record, 0.0);
    let twin = healthy.map(|h| Signature::new(h, record, 0.0));
    let file = format!("sidebands.{}", format.extension());
    let table = SidebandTable {
        dynamic: false,
        healthy: twin.is_some(),
    };
    let set = SidebandSet {
        speed_rpm: None,
        run: &run,
        healthy: twin.as_ref(),
    };
    write_all(staging.create(&file)?, format, table, [&set])
        .with_context(|| format!("writing {file}"))?;
    write_signals(staging, format, record, lste, healthy)?;
    let doc = serde_json::json!({
        "signal": "lste",
        "record_pinion_revolutions": record.revolutions,
        "lste": indicators_json(&run.indicators),
        "lste_healthy": twin.as_ref().map(|t| indicators_json(&t.indicators)),
        "largest_orders_um": top_orders(&run.spectrum, 10),
    });
    crate::export::amend_summary(staging, |o| {
        o.insert("signatures".into(), doc);
    })
    .context("writing summary.json")
}

/// `lste_signals`: the quasi-static LSTE's residual and difference signals over the span, one
/// row per position (θ_i = i · span / N), the healthy twin's beside them with faults.
#[derive(Debug, Clone, Copy)]
pub struct SignalsTable {
    /// A healthy twin stands beside the run.
    pub healthy: bool,
}

/// One position of [`SignalsTable`]: the angle (degrees) and the signals (m).
#[derive(Debug, Clone, Copy)]
pub struct SignalsRow {
    /// Pinion angle (degrees).
    pub angle_deg: f64,
    /// Residual and difference of the run (m).
    pub run: (f64, f64),
    /// The healthy twin's (m).
    pub healthy: Option<(f64, f64)>,
}

impl Columns for SignalsTable {
    fn columns(&self) -> Vec<Column> {
        let mut c: Vec<Column> = ["angle_deg", "lste_residual_um", "lste_difference_um"]
            .map(Column::float)
            .into();
        if self.healthy {
            c.extend(["lste_residual_healthy_um", "lste_difference_healthy_um"].map(Column::float));
        }
        c
    }
}

impl Rows<SignalsRow> for SignalsTable {
    fn rows(&self, r: &SignalsRow, chunk: &mut Chunk) {
        let mut row = chunk.row();
        row.float(r.angle_deg)
            .float(r.run.0 * 1e6)
            .float(r.run.1 * 1e6);
        if self.healthy {
            row.opt(r.healthy.map(|h| h.0 * 1e6))
                .opt(r.healthy.map(|h| h.1 * 1e6));
        }
    }
}

fn write_signals(
    staging: &Folder,
    format: TableFormat,
    record: &Record,
    lste: &[f64],
    healthy: Option<&[f64]>,
) -> anyhow::Result<()> {
    let (r, d) = signatures::residual_and_difference(lste, record);
    let twin = healthy.map(|h| signatures::residual_and_difference(h, record));
    let step = 360.0 * record.revolutions / lste.len().max(1) as f64;
    let rows: Vec<SignalsRow> = (0..lste.len())
        .map(|i| SignalsRow {
            angle_deg: i as f64 * step,
            run: (r[i], d[i]),
            healthy: twin.as_ref().map(|(hr, hd)| (hr[i], hd[i])),
        })
        .collect();
    let file = format!("lste_signals.{}", format.extension());
    let table = SignalsTable {
        healthy: twin.is_some(),
    };
    write_all(staging.create(&file)?, format, table, &rows)
        .with_context(|| format!("writing {file}"))?;
    Ok(())
}
