//! Exporters: each writes to any `io::Write`, so every format is testable with a `Vec<u8>`.

use std::io::Write;

use gearmesh::model::{ContactZone, PairResult};
use gearmesh::GearPair;
use gearmesh::{Analysis, Summary, SweepPoint};

use crate::table::{Chunk, Column, Columns, Rows};

/// A number in its shortest round-trip form (plain, or scientific outside about [1e-5, 1e16)),
/// `0` for zero, blank for a non-finite value: the same text as the CSV tables
/// ([`crate::table::format_float`]).
pub fn num(v: f64) -> String {
    crate::table::format_float(v)
}

/// `mesh.csv` / `mesh.parquet`: `angle_deg,k_mesh_n_per_m,nste_um,lste_um,loaded_pairs`, then
/// `s{k}_mm,f{k}_n,lsr{k}` for k = 1..=pair_columns, then `pinion_tooth{k},gear_tooth{k}` (the
/// teeth of slot k, docs/conventions.md); blank outside the zone. One row per position. The tooth
/// numbers are nullable numeric columns (whole numbers; blank or null outside the zone).
#[derive(Debug, Clone, Copy)]
pub struct MeshTable {
    /// Tooth-pair columns (see [`pair_columns`]).
    pub pair_columns: usize,
}

impl Columns for MeshTable {
    fn columns(&self) -> Vec<Column> {
        let mut c = vec![
            Column::float("angle_deg"),
            Column::float("k_mesh_n_per_m"),
            Column::float("nste_um"),
            Column::float("lste_um"),
            Column::int("loaded_pairs"),
            Column::float("face_load_factor"),
            Column::float("k_h_beta"),
        ];
        for k in 1..=self.pair_columns {
            c.extend([
                Column::float(format!("s{k}_mm")),
                Column::float(format!("f{k}_n")),
                Column::float(format!("lsr{k}")),
            ]);
        }
        for k in 1..=self.pair_columns {
            c.extend([
                Column::float(format!("pinion_tooth{k}")),
                Column::float(format!("gear_tooth{k}")),
            ]);
        }
        c
    }
}

impl Rows<SweepPoint> for MeshTable {
    fn rows(&self, p: &SweepPoint, chunk: &mut Chunk) {
        let r = &p.result;
        let mut row = chunk.row();
        row.float(p.theta.to_degrees())
            .float(r.k_mesh)
            .float(r.nste * 1e6)
            .float(r.lste * 1e6)
            .int(r.loaded_pairs as i64)
            .float(r.face_load_factor())
            .float(r.k_h_beta);
        // Tooth pairs (an unsliced pair's contacts are its tooth pairs, values unchanged).
        let pairs = r.tooth_pairs();
        for k in 0..self.pair_columns {
            let pr = pairs.get(k);
            row.opt(pr.map(|pr| pr.s * 1e3))
                .opt(pr.map(|pr| pr.force))
                .opt(pr.map(|pr| pr.load_share));
        }
        for k in 0..self.pair_columns {
            let pr = pairs.get(k);
            row.opt(pr.map(|pr| f64::from(pr.pinion_tooth)))
                .opt(pr.map(|pr| f64::from(pr.gear_tooth)));
        }
    }
}

/// Column names of `components.csv` (compliances in m/N, deviations in µm).
pub const COMPONENT_COLUMNS: [&str; 28] = [
    "angle_deg",
    "pair",
    "slice",
    "face_position_mm",
    "s_mm",
    "loaded",
    "force_n",
    "bending_pinion_m_per_n",
    "shear_pinion_m_per_n",
    "axial_pinion_m_per_n",
    "fillet_pinion_m_per_n",
    "bending_gear_m_per_n",
    "shear_gear_m_per_n",
    "axial_gear_m_per_n",
    "fillet_gear_m_per_n",
    "coupling_pinion_prev_m_per_n",
    "coupling_pinion_next_m_per_n",
    "coupling_gear_prev_m_per_n",
    "coupling_gear_next_m_per_n",
    "contact_m_per_n",
    "contact_deflection_um",
    "deviation_pinion_um",
    "deviation_gear_um",
    "profile_error_um",
    "lead_gap_um",
    "deviation_total_um",
    "gap_um",
    "zone",
];

/// `components.csv` / `components.parquet`: one row per position and pair in the zone, the
/// columns [`COMPONENT_COLUMNS`].
#[derive(Debug, Clone, Copy)]
pub struct ComponentsTable;

impl Columns for ComponentsTable {
    fn columns(&self) -> Vec<Column> {
        COMPONENT_COLUMNS
            .iter()
            .map(|&n| match n {
                "pair" | "slice" | "loaded" | "zone" => Column::int(n),
                _ => Column::float(n),
            })
            .collect()
    }
}

impl Rows<SweepPoint> for ComponentsTable {
    fn rows(&self, p: &SweepPoint, chunk: &mut Chunk) {
        let r = &p.result;
        let newest = r.pairs().first().map_or(0, |pr| pr.mesh_index);
        for (k, pr) in r.pairs().iter().enumerate() {
            let PairResult { pinion, gear, .. } = pr;
            // Gap to δ_LSTE: zero for loaded pairs; ≥ 0 for open ones (a sliced solve reports
            // it, its coupling is not between neighbouring rows).
            let gap = pr.gap.unwrap_or_else(|| {
                let mut moved = pr.deviation() + pr.contact_deflection;
                moved += (pinion.total() + gear.total()) * pr.force;
                if k > 0 {
                    moved += pr.coupling_prev.map_or(0.0, |(a, b)| a + b) * r.pairs[k - 1].force;
                }
                if k + 1 < r.n_pairs {
                    moved += pr.coupling_next.map_or(0.0, |(a, b)| a + b) * r.pairs[k + 1].force;
                }
                (moved - r.lste).max(0.0)
            });
            chunk
                .row()
                .float(p.theta.to_degrees())
                .int(newest - pr.mesh_index + 1)
                .int(i64::from(pr.slice) + 1)
                .float(pr.face_position * 1e3)
                .float(pr.s * 1e3)
                .int(i64::from(pr.loaded))
                .float(pr.force)
                .float(pinion.beam.bending)
                .float(pinion.beam.shear)
                .float(pinion.beam.axial)
                .float(pinion.fillet)
                .float(gear.beam.bending)
                .float(gear.beam.shear)
                .float(gear.beam.axial)
                .float(gear.fillet)
                .opt(pr.coupling_prev.map(|c| c.0))
                .opt(pr.coupling_next.map(|c| c.0))
                .opt(pr.coupling_prev.map(|c| c.1))
                .opt(pr.coupling_next.map(|c| c.1))
                .opt(pr.contact_compliance)
                .float(pr.contact_deflection * 1e6)
                .float(pr.deviation_pinion * 1e6)
                .float(pr.deviation_gear * 1e6)
                .float(pr.profile_error * 1e6)
                .float(pr.lead_gap * 1e6)
                .float(pr.deviation() * 1e6)
                .float(if pr.loaded { 0.0 } else { gap * 1e6 })
                .int(match pr.zone {
                    ContactZone::OnPath => 0,
                    ContactZone::BeforeEntry => -1,
                    ContactZone::AfterExit => 1,
                });
        }
    }
}

/// The geometry block of `summary.json` and `gearmesh check` (mm, degrees), from
/// [`gearmesh::geometry::PairReport`].
pub fn geometry_json(p: &GearPair) -> serde_json::Value {
    serde_json::to_value(gearmesh::geometry::PairReport::from(p)).unwrap_or_default()
}

/// Writes `summary.json`: the summary, the geometry, the settings, the warnings (all of them:
/// [`gearmesh::Analysis::warnings`]) and the input.
pub fn write_summary_json<W: Write>(
    w: W,
    analysis: &Analysis,
    summary: &Summary,
    input: &gearmesh::InputSpec,
    warnings: &[gearmesh::Warning],
) -> serde_json::Result<()> {
    serde_json::to_writer_pretty(w, &summary_json(analysis, summary, input, warnings)?)
}

/// The content of `summary.json` (the one builder, for the CLI and Python alike).
pub fn summary_json(
    analysis: &Analysis,
    summary: &Summary,
    input: &gearmesh::InputSpec,
    warnings: &[gearmesh::Warning],
) -> serde_json::Result<serde_json::Value> {
    let mut v = serde_json::to_value(summary)?;
    let obj = v.as_object_mut().expect("summary is an object");
    obj.insert("torque_nm".into(), serde_json::json!(analysis.torque()));
    obj.insert("mesh_force_n".into(), serde_json::json!(analysis.force()));
    obj.insert(
        "positions".into(),
        serde_json::json!(analysis.sweep().len()),
    );
    obj.insert(
        "settings".into(),
        serde_json::to_value(analysis.settings())?,
    );
    obj.insert("geometry".into(), geometry_json(analysis.pair()));
    obj.insert(
        "iso6336".into(),
        serde_json::json!({
            "method_b": gearmesh::iso6336::method_b(analysis.pair(), analysis.torque()),
            "k_h_beta": analysis.iso_face_load_factor().k_h_beta,
            "method_c_face_load": analysis.iso_face_load_factor(),
        }),
    );
    obj.insert("warnings".into(), serde_json::to_value(warnings)?);
    obj.insert("input".into(), serde_json::to_value(input)?);
    obj.insert(
        "gearmesh_version".into(),
        serde_json::json!(env!("CARGO_PKG_VERSION")),
    );
    Ok(v)
}

/// The `summary.json` of a `[study]`: the study's key and values and each variant's summary
/// ([`summary_json`]) with its number and value.
pub fn study_summary_json(
    loaded: &crate::config::Loaded,
    results: &[crate::runner::VariantResult],
) -> serde_json::Value {
    let key = loaded.study.as_ref().map_or("", |s| s.key.as_str());
    let summaries: Vec<serde_json::Value> = loaded
        .variants
        .iter()
        .zip(results)
        .map(|(v, r)| {
            let mut val =
                summary_json(&v.analysis, &r.summary, &v.spec, &r.warnings).unwrap_or_default();
            if let Some(o) = val.as_object_mut() {
                o.insert("variant".into(), v.number.into());
                o.insert("value".into(), v.value_text().into());
            }
            val
        })
        .collect();
    serde_json::json!({
        "study": { "key": key, "values": loaded.variants.iter().map(crate::config::Variant::value_text).collect::<Vec<_>>() },
        "variants": summaries,
        "gearmesh_version": env!("CARGO_PKG_VERSION"),
    })
}

/// Pair columns a result table needs: the pairs in the zone at θ_loc = 0, the most over the
/// cycle (a helical pair's contact line spans b tan β_b more of the line of action), and with
/// `model.extended_contact` the two tip-corner candidates outside the path.
pub fn pair_columns(a: &Analysis) -> usize {
    path_pair_columns(a.pair()) + if a.settings().extended_contact { 2 } else { 0 }
}

/// Pairs in the zone at θ_loc = 0, the most over the cycle.
fn path_pair_columns(p: &GearPair) -> usize {
    let tol = 1e-9 * p.base_pitch;
    let span = p.contact_line_span();
    let mut n = 0;
    while n < gearmesh::model::MAX_CONTACTS_IN_ZONE
        && p.s_a + n as f64 * p.base_pitch - span <= p.s_e + tol
    {
        n += 1;
    }
    n.max(1)
}

/// `study.csv` / `study.parquet` (long format): `variant,value,index,angle_deg,k_mesh_n_per_m,
/// nste_um,lste_um,loaded_pairs,lsr1…lsrK` (load share blank outside the zone).
#[derive(Debug, Clone, Copy)]
pub struct StudyTable {
    /// Load-share columns (the most of any variant).
    pub pair_columns: usize,
    /// Every study value is a number: the `value` column is a float column (Parquet) instead
    /// of text.
    pub numeric_values: bool,
}

/// One position of one study variant.
#[derive(Debug, Clone, Copy)]
pub struct StudyRow<'a> {
    /// 1-based variant number.
    pub variant: usize,
    /// The study value as TOML text.
    pub value: &'a str,
    /// The position.
    pub point: &'a SweepPoint,
}

/// Fixed columns of `study.csv` before the `lsr{k}` columns.
pub const STUDY_COLUMNS: [&str; 8] = [
    "variant",
    "value",
    "index",
    "angle_deg",
    "k_mesh_n_per_m",
    "nste_um",
    "lste_um",
    "loaded_pairs",
];

impl Columns for StudyTable {
    fn columns(&self) -> Vec<Column> {
        let mut c: Vec<Column> = STUDY_COLUMNS
            .iter()
            .map(|&n| match n {
                "variant" | "index" | "loaded_pairs" => Column::int(n),
                "value" if self.numeric_values => Column::float(n),
                "value" => Column::text(n),
                _ => Column::float(n),
            })
            .collect();
        c.extend((1..=self.pair_columns).map(|k| Column::float(format!("lsr{k}"))));
        c
    }
}

impl Rows<StudyRow<'_>> for StudyTable {
    fn rows(&self, s: &StudyRow<'_>, chunk: &mut Chunk) {
        let (p, r) = (s.point, &s.point.result);
        let mut row = chunk.row();
        row.int(s.variant as i64);
        match s.value.parse::<f64>() {
            Ok(v) if self.numeric_values && v.is_finite() => row.float(v),
            _ => row.text(s.value),
        };
        row.int(p.index as i64)
            .float(p.theta.to_degrees())
            .float(r.k_mesh)
            .float(r.nste * 1e6)
            .float(r.lste * 1e6)
            .int(r.loaded_pairs as i64);
        for k in 0..self.pair_columns {
            row.opt(r.pairs().get(k).map(|pr| pr.load_share));
        }
    }
}

/// `tolerance.csv` / `tolerance.parquet`: `sample`, one column per varied parameter (its dotted
/// key, in the key's unit), then `lste_pp_um,k_mesh_mean_n_per_m,k_mesh_ripple_n_per_m`.
#[derive(Debug, Clone)]
pub struct ToleranceTable {
    /// The varied parameters' keys, in the study's order.
    pub parameters: Vec<String>,
}

impl ToleranceTable {
    /// The table of `study`'s samples.
    pub fn new(study: &gearmesh::ToleranceStudy) -> Self {
        Self {
            parameters: study.vary().iter().map(|(k, _, _)| k.clone()).collect(),
        }
    }
}

impl Columns for ToleranceTable {
    fn columns(&self) -> Vec<Column> {
        let mut c = vec![Column::int("sample")];
        c.extend(self.parameters.iter().map(Column::float));
        c.extend(["lste_pp_um", "k_mesh_mean_n_per_m", "k_mesh_ripple_n_per_m"].map(Column::float));
        c
    }
}

impl Rows<gearmesh::monte_carlo::SampleResult> for ToleranceTable {
    fn rows(&self, s: &gearmesh::monte_carlo::SampleResult, chunk: &mut Chunk) {
        let mut row = chunk.row();
        row.int(s.index as i64);
        for &v in &s.values {
            row.float(v);
        }
        row.float(s.lste_pp_um)
            .float(s.k_mesh_mean_n_per_m)
            .float(s.k_mesh_ripple_n_per_m);
    }
}

/// Columns of `study_summary.csv` (and of the printed table).
pub const STUDY_SUMMARY_COLUMNS: [&str; 11] = [
    "variant",
    "key",
    "value",
    "k_mesh_mean_n_per_m",
    "k_mesh_min_n_per_m",
    "k_mesh_max_n_per_m",
    "lste_mean_um",
    "lste_pp_um",
    "nste_pp_um",
    "contact_ratio",
    "multi_contact_fraction",
];

/// `study_summary.csv`: one row per variant (its number, the study key and value, and the
/// summary's headline numbers).
#[derive(Debug, Clone, Copy)]
pub struct StudySummaryTable<'k> {
    /// The study key, repeated on every row.
    pub key: &'k str,
}

/// One row of [`StudySummaryTable`].
#[derive(Debug, Clone, Copy)]
pub struct StudySummaryRow<'a> {
    /// 1-based variant number.
    pub variant: usize,
    /// The study value as TOML text.
    pub value: &'a str,
    /// The variant's summary.
    pub summary: &'a Summary,
}

impl<'a> From<&'a crate::runner::VariantResult> for StudySummaryRow<'a> {
    fn from(r: &'a crate::runner::VariantResult) -> Self {
        Self {
            variant: r.number,
            value: &r.value,
            summary: &r.summary,
        }
    }
}

impl Columns for StudySummaryTable<'_> {
    fn columns(&self) -> Vec<Column> {
        let mut c = vec![
            Column::int(STUDY_SUMMARY_COLUMNS[0]),
            Column::text(STUDY_SUMMARY_COLUMNS[1]),
            Column::text(STUDY_SUMMARY_COLUMNS[2]),
        ];
        c.extend(STUDY_SUMMARY_COLUMNS[3..].iter().map(|n| Column::float(*n)));
        c
    }
}

impl Rows<StudySummaryRow<'_>> for StudySummaryTable<'_> {
    fn rows(&self, r: &StudySummaryRow<'_>, chunk: &mut Chunk) {
        let s = r.summary;
        chunk
            .row()
            .int(r.variant as i64)
            .text(self.key)
            .text(r.value)
            .float(s.k_mesh_mean_n_per_m)
            .float(s.k_mesh_min_n_per_m)
            .float(s.k_mesh_max_n_per_m)
            .float(s.lste_mean_um)
            .float(s.lste_pp_um)
            .float(s.nste_pp_um)
            .float(s.contact_ratio)
            .float(s.multi_contact_fraction);
    }
}

/// Writes `study_summary.csv` through the table writer: one row per variant.
pub fn write_study_summary<'a, W: Write + Send>(
    w: W,
    key: &str,
    rows: impl IntoIterator<Item = StudySummaryRow<'a>>,
) -> std::io::Result<()> {
    let rows: Vec<StudySummaryRow<'a>> = rows.into_iter().collect();
    crate::table::write_all(
        w,
        crate::table::TableFormat::Csv,
        StudySummaryTable { key },
        &rows,
    )
}

/// The per-variant summary as an aligned text table (printed after a study).
pub fn study_table(key: &str, results: &[crate::runner::VariantResult]) -> String {
    let header = [
        "variant".to_string(),
        key.to_string(),
        "K_mean (N/m)".into(),
        "K_min (N/m)".into(),
        "K_max (N/m)".into(),
        "LSTE mean (µm)".into(),
        "LSTE p-p (µm)".into(),
    ];
    let rows: Vec<[String; 7]> = results
        .iter()
        .map(|r| {
            let s = &r.summary;
            [
                r.number.to_string(),
                r.value.clone(),
                format!("{:.4e}", s.k_mesh_mean_n_per_m),
                format!("{:.4e}", s.k_mesh_min_n_per_m),
                format!("{:.4e}", s.k_mesh_max_n_per_m),
                format!("{:.4}", s.lste_mean_um),
                format!("{:.4}", s.lste_pp_um),
            ]
        })
        .collect();
    let mut width = header.clone().map(|h| h.chars().count());
    for r in &rows {
        for (w, c) in width.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: &[String]| {
        cells
            .iter()
            .zip(width)
            .map(|(c, w)| format!("{c:>w$}"))
            .collect::<Vec<_>>()
            .join("  ")
            .trim_end()
            .to_string()
    };
    let mut out = line(&header) + "\n";
    for r in &rows {
        out += &line(r);
        out.push('\n');
    }
    out
}

/// `table.csv` (`--export table`): K_mesh, NSTE and LSTE on the uniform grid
/// θ_j = j·(2π/z_p)/M, j = 0 … M, over one mesh cycle; the last row (θ = 2π/z_p) repeats the
/// first so that linear interpolation needs no wrap-around. A study prefixes `variant,value`.
#[derive(Debug, Clone, Copy)]
pub struct UniformTable {
    /// Prefix the `variant,value` columns.
    pub study: bool,
}

impl Columns for UniformTable {
    fn columns(&self) -> Vec<Column> {
        let mut c = Vec::new();
        if self.study {
            c.extend([Column::int("variant"), Column::text("value")]);
        }
        c.extend(TABLE_COLUMNS.iter().map(|n| Column::float(*n)));
        c
    }
}

impl Rows<crate::runner::VariantResult> for UniformTable {
    fn rows(&self, r: &crate::runner::VariantResult, chunk: &mut Chunk) {
        let (_, k, n, l) = r.uniform_cycle();
        let m = k.len();
        for j in 0..=m {
            let jj = j % m.max(1);
            let theta = j as f64 / m as f64 * r.cycle_angle;
            let mut row = chunk.row();
            if self.study {
                row.int(r.number as i64).text(&r.value);
            }
            row.float(theta)
                .float(theta.to_degrees())
                .float(k[jj])
                .float(n[jj])
                .float(l[jj])
                .float(r.torque_nm)
                .float(r.mesh_force_n);
        }
    }
}

/// Writes `table.csv` through the table writer ([`UniformTable`]).
pub fn write_table<W: Write + Send>(
    w: W,
    results: &[crate::runner::VariantResult],
    study: bool,
) -> std::io::Result<()> {
    crate::table::write_all(
        w,
        crate::table::TableFormat::Csv,
        UniformTable { study },
        results,
    )
}

/// Columns of `table.csv` (the torque and mesh force repeat on every row: K_mesh is the secant
/// stiffness at that load, so a table belongs to one load).
pub const TABLE_COLUMNS: [&str; 7] = [
    "theta_rad",
    "angle_deg",
    "k_mesh_n_per_m",
    "nste_um",
    "lste_um",
    "torque_nm",
    "mesh_force_n",
];

/// Writes `fourier.json` (`--export fourier:N`): the first N harmonics of K_mesh, NSTE and LSTE
/// over one mesh cycle for every variant (see [`crate::fourier`] for the series).
pub fn write_fourier<W: Write>(
    w: W,
    results: &[crate::runner::VariantResult],
    harmonics: usize,
    study_key: Option<&str>,
) -> serde_json::Result<()> {
    let variants: Vec<serde_json::Value> = results
        .iter()
        .map(|r| {
            let (_, k, n, l) = r.uniform_cycle();
            let (zp, zg) = r.teeth;
            let span = r.span.as_ref().map(|s| {
                let order = (harmonics as f64 + 0.5) * f64::from(zp);
                let series = |v: &[f64]| {
                    crate::fourier::span_series(v, order, s.pinion_revolutions, s.gear_revolutions)
                };
                serde_json::json!({
                    "mesh_cycles": r.cycles,
                    "pinion_revolutions": s.pinion_revolutions,
                    "gear_revolutions": s.gear_revolutions,
                    "samples": s.k_mesh.len(),
                    "definition": "x(theta) = mean + sum_b [cos_b cos(order_pinion_b theta) + sin_b sin(order_pinion_b theta)], theta = pinion angle (rad) from the start of the span; every bin up to harmonics + 1/2 mesh orders, the mesh orders with all their sidebands",
                    "k_mesh_n_per_m": series(&s.k_mesh),
                    "nste_um": series(&s.nste_um),
                    "lste_um": series(&s.lste_um),
                })
            });
            serde_json::json!({
                "span": span,
                "variant": r.number,
                "value": r.value,
                "pinion_teeth": zp,
                "gear_teeth": zg,
                "torque_nm": r.torque_nm,
                "mesh_force_n": r.mesh_force_n,
                "mesh_cycle_angle_rad": r.cycle_angle,
                "samples": k.len(),
                "k_mesh_n_per_m": crate::fourier::series(&k, harmonics, zp, zg),
                "nste_um": crate::fourier::series(&n, harmonics, zp, zg),
                "lste_um": crate::fourier::series(&l, harmonics, zp, zg),
            })
        })
        .collect();
    let v = serde_json::json!({
        "gearmesh_version": env!("CARGO_PKG_VERSION"),
        "definition": "x(theta) = mean + sum_h [cos_h cos(h z_p theta) + sin_h sin(h z_p theta)], theta = pinion angle (rad), theta = 0 where a tooth pair enters contact at A; amplitude_h cos(h z_p theta - phase_h) is the same term",
        "load": "k_mesh_n_per_m is the secant mesh stiffness F / (LSTE - NSTE) at the variant's mesh_force_n (N, along the line of action; torque_nm on the pinion): a dynamic model at another load needs a run at that load",
        "revolution": if results.iter().any(|r| r.span.is_some()) {
            "the variants' `span` series cover the whole sweep (its pinion and gear revolutions): individual teeth make the excitation repeat only over the span, with orders between the mesh orders; the mesh-cycle series (`k_mesh_n_per_m` …) are of the first mesh cycle"
        } else {
            "every tooth pair is modelled alike, so the excitation repeats every mesh cycle: over one pinion (gear) revolution its only orders are order_pinion = h z_p (order_gear = h z_g) with these coefficients; all other orders are zero"
        },
        "harmonics": harmonics,
        "study_key": study_key,
        "variants": variants,
    });
    serde_json::to_writer_pretty(w, &v)
}

/// Streams `result.json` (`--format json`): every position of every variant with its summary,
/// geometry, settings, warnings and input.
pub struct JsonResult<W: Write> {
    w: W,
    first_variant: bool,
    first_point: bool,
}

impl<W: Write> JsonResult<W> {
    /// Writes the opening of the document.
    pub fn new(mut w: W, study: Option<&crate::config::Study>) -> std::io::Result<Self> {
        let study = study.map(|s| {
            serde_json::json!({
                "key": s.key,
                "values": s.values.iter().map(crate::config::value_text).collect::<Vec<_>>(),
            })
        });
        write!(
            w,
            "{{\"gearmesh_version\":{},\"study\":{},\"variants\":[",
            serde_json::json!(env!("CARGO_PKG_VERSION")),
            serde_json::Value::from(study)
        )?;
        Ok(Self {
            w,
            first_variant: true,
            first_point: true,
        })
    }

    /// Opens a variant.
    pub fn begin_variant(&mut self, number: usize, value: &str) -> std::io::Result<()> {
        if !self.first_variant {
            self.w.write_all(b",")?;
        }
        self.first_variant = false;
        self.first_point = true;
        write!(
            self.w,
            "\n{{\"variant\":{number},\"value\":{},\"points\":[",
            serde_json::json!(value)
        )
    }

    /// Writes one position.
    pub fn push(&mut self, p: &SweepPoint) -> std::io::Result<()> {
        let r = &p.result;
        let pairs: Vec<serde_json::Value> = r
            .pairs()
            .iter()
            .map(|pr| {
                serde_json::json!({
                    "s_mm": pr.s * 1e3,
                    "force_n": pr.force,
                    "load_share": pr.load_share,
                    "loaded": pr.loaded,
                })
            })
            .collect();
        let v = serde_json::json!({
            "index": p.index,
            "angle_deg": p.theta.to_degrees(),
            "k_mesh_n_per_m": r.k_mesh,
            "nste_um": r.nste * 1e6,
            "lste_um": r.lste * 1e6,
            "loaded_pairs": r.loaded_pairs,
            "pairs": pairs,
        });
        if !self.first_point {
            self.w.write_all(b",")?;
        }
        self.first_point = false;
        self.w.write_all(b"\n")?;
        serde_json::to_writer(&mut self.w, &v)?;
        Ok(())
    }

    /// Closes a variant with its summary and context.
    pub fn end_variant(
        &mut self,
        analysis: &Analysis,
        summary: &Summary,
        warnings: &[gearmesh::Warning],
        input: &gearmesh::InputSpec,
    ) -> std::io::Result<()> {
        let rest = serde_json::json!({
            "summary": summary,
            "torque_nm": analysis.torque(),
            "mesh_force_n": analysis.force(),
            "positions": analysis.sweep().len(),
            "settings": analysis.settings(),
            "geometry": geometry_json(analysis.pair()),
            "warnings": warnings,
            "input": input,
        });
        // `rest` is an object: splice its members after "points".
        let text = serde_json::to_string(&rest)?;
        write!(self.w, "\n],{}", &text[1..])
    }

    /// Closes the document.
    pub fn finish(mut self) -> std::io::Result<()> {
        self.w.write_all(b"\n]}\n")?;
        self.w.flush()
    }
}

/// Rewrites the staging folder's `summary.json` with `edit` applied to its top-level object
/// (the staging folder and its summary are this run's own: files are created exclusively).
pub fn amend_summary(
    staging: &crate::output_dir::Folder,
    edit: impl FnOnce(&mut serde_json::Map<String, serde_json::Value>),
) -> anyhow::Result<()> {
    let path = staging.path("summary.json");
    let text = std::fs::read_to_string(&path)?;
    let mut doc: serde_json::Value = serde_json::from_str(&text)?;
    if let Some(o) = doc.as_object_mut() {
        edit(o);
    }
    std::fs::remove_file(&path)?;
    let mut w = staging.create("summary.json")?;
    serde_json::to_writer_pretty(&mut w, &doc)?;
    std::io::Write::flush(&mut w)?;
    Ok(())
}
