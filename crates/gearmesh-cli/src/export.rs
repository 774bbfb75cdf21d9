//! Exporters: each writes to any `io::Write`, so every format is testable with a `Vec<u8>`.

use std::io::Write;

use gearmesh::model::PairResult;
use gearmesh::{Analysis, PreparedPair, Summary, SweepPoint};

/// A number rounded to 10 significant digits, printed in its shortest form: plain for
/// magnitudes in [1e-4, 1e12), scientific otherwise (compliances read as 6.005845788e-12).
pub fn num(v: f64) -> String {
    let rounded: f64 = format!("{v:.9e}").parse().unwrap_or(v);
    let a = rounded.abs();
    if rounded == 0.0 {
        "0".to_string()
    } else if (1e-4..1e12).contains(&a) {
        format!("{rounded}")
    } else {
        format!("{rounded:e}")
    }
}

/// Streams `mesh.csv`: `angle_deg,k_mesh_n_per_m,nste_um,lste_um,loaded_pairs`, then
/// `s{k}_mm,f{k}_n,lsr{k}` for k = 1..=pair_columns (blank outside the zone).
pub struct MeshCsv<W: Write> {
    out: csv::Writer<W>,
    pair_columns: usize,
}

impl<W: Write> MeshCsv<W> {
    /// Writes the header.
    pub fn new(w: W, pair_columns: usize) -> csv::Result<Self> {
        let mut out = csv::Writer::from_writer(w);
        let mut header: Vec<String> = [
            "angle_deg",
            "k_mesh_n_per_m",
            "nste_um",
            "lste_um",
            "loaded_pairs",
        ]
        .map(String::from)
        .to_vec();
        for k in 1..=pair_columns {
            header.extend([format!("s{k}_mm"), format!("f{k}_n"), format!("lsr{k}")]);
        }
        out.write_record(&header)?;
        Ok(Self { out, pair_columns })
    }

    /// Writes one position.
    pub fn push(&mut self, p: &SweepPoint) -> csv::Result<()> {
        let r = &p.result;
        let mut row = vec![
            num(p.theta.to_degrees()),
            num(r.k_mesh),
            num(r.nste * 1e6),
            num(r.lste * 1e6),
            r.loaded_pairs.to_string(),
        ];
        for k in 0..self.pair_columns {
            match r.pairs().get(k) {
                Some(pr) => row.extend([num(pr.s * 1e3), num(pr.force), num(pr.load_share)]),
                None => row.extend([String::new(), String::new(), String::new()]),
            }
        }
        self.out.write_record(&row)
    }

    /// Flushes.
    pub fn finish(mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

/// Column names of `components.csv` (compliances in m/N, deviations in µm).
pub const COMPONENT_COLUMNS: [&str; 24] = [
    "angle_deg",
    "pair",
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
    "deviation_total_um",
    "gap_um",
];

/// Streams `components.csv`: one row per position and pair in the zone.
pub struct ComponentsCsv<W: Write> {
    out: csv::Writer<W>,
}

fn opt(v: Option<f64>) -> String {
    v.map(num).unwrap_or_default()
}

impl<W: Write> ComponentsCsv<W> {
    /// Writes the header.
    pub fn new(w: W) -> csv::Result<Self> {
        let mut out = csv::Writer::from_writer(w);
        out.write_record(COMPONENT_COLUMNS)?;
        Ok(Self { out })
    }

    /// Writes the pairs of one position.
    pub fn push(&mut self, p: &SweepPoint) -> csv::Result<()> {
        let r = &p.result;
        for (k, pr) in r.pairs().iter().enumerate() {
            let PairResult { pinion, gear, .. } = pr;
            // Gap to δ_LSTE: zero for loaded pairs; ≥ 0 for open ones.
            let mut moved = pr.deviation() + pr.contact_deflection;
            moved += (pinion.total() + gear.total()) * pr.force;
            if k > 0 {
                moved += pr.coupling_prev.map_or(0.0, |(a, b)| a + b) * r.pairs[k - 1].force;
            }
            if k + 1 < r.n_pairs {
                moved += pr.coupling_next.map_or(0.0, |(a, b)| a + b) * r.pairs[k + 1].force;
            }
            let gap = (moved - r.lste).max(0.0);
            let row = [
                num(p.theta.to_degrees()),
                (k + 1).to_string(),
                num(pr.s * 1e3),
                u8::from(pr.loaded).to_string(),
                num(pr.force),
                num(pinion.beam.bending),
                num(pinion.beam.shear),
                num(pinion.beam.axial),
                num(pinion.fillet),
                num(gear.beam.bending),
                num(gear.beam.shear),
                num(gear.beam.axial),
                num(gear.fillet),
                opt(pr.coupling_prev.map(|c| c.0)),
                opt(pr.coupling_next.map(|c| c.0)),
                opt(pr.coupling_prev.map(|c| c.1)),
                opt(pr.coupling_next.map(|c| c.1)),
                opt(pr.contact_compliance),
                num(pr.contact_deflection * 1e6),
                num(pr.deviation_pinion * 1e6),
                num(pr.deviation_gear * 1e6),
                num(pr.profile_error * 1e6),
                num(pr.deviation() * 1e6),
                num(if pr.loaded { 0.0 } else { gap * 1e6 }),
            ];
            self.out.write_record(row)?;
        }
        Ok(())
    }

    /// Flushes.
    pub fn finish(mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

/// The geometry block of `summary.json` and `gearmesh check` (mm, degrees).
pub fn geometry_json(prepared: &PreparedPair) -> serde_json::Value {
    let p = prepared.pair();
    let gear = |g: &gearmesh::geometry::Gear| {
        serde_json::json!({
            "teeth": g.teeth,
            "pitch_radius_mm": g.pitch_radius * 1e3,
            "base_radius_mm": g.base_radius * 1e3,
            "tip_radius_mm": g.tip_radius * 1e3,
            "root_radius_mm": g.root_radius * 1e3,
            "bore_radius_mm": g.bore_radius * 1e3,
            "half_tooth_angle_base_rad": g.alpha2,
            "root_half_angle_rad": g.theta_f,
            "root_thickness_mm": g.root_thickness * 1e3,
            "hf": g.hf(),
            "root_below_base_circle": g.root_radius < g.base_radius,
        })
    };
    serde_json::json!({
        "center_distance_mm": p.center_distance * 1e3,
        "working_pressure_angle_deg": p.working_pressure_angle.to_degrees(),
        "n1n2_mm": p.n1n2 * 1e3,
        "s_a_mm": p.s_a * 1e3,
        "s_e_mm": p.s_e * 1e3,
        "base_pitch_mm": p.base_pitch * 1e3,
        "contact_ratio": p.contact_ratio,
        "pinion": gear(&p.pinion),
        "gear": gear(&p.gear),
    })
}

/// Writes `summary.json`: the summary, the geometry, the settings, the warnings (all of them:
/// [`Analysis::warnings`]) and the input.
pub fn write_summary_json<W: Write>(
    w: W,
    analysis: &Analysis,
    prepared: &PreparedPair,
    summary: &Summary,
    input: &gearmesh::InputSpec,
    warnings: &[gearmesh::Warning],
) -> serde_json::Result<()> {
    let mut v = serde_json::to_value(summary)?;
    let obj = v.as_object_mut().expect("summary is an object");
    obj.insert("torque_nm".into(), serde_json::json!(analysis.torque));
    obj.insert("mesh_force_n".into(), serde_json::json!(analysis.force()));
    obj.insert("positions".into(), serde_json::json!(analysis.sweep.len()));
    obj.insert("settings".into(), serde_json::to_value(analysis.settings)?);
    obj.insert("geometry".into(), geometry_json(prepared));
    obj.insert("warnings".into(), serde_json::to_value(warnings)?);
    obj.insert("input".into(), serde_json::to_value(input)?);
    obj.insert(
        "gearmesh_version".into(),
        serde_json::json!(env!("CARGO_PKG_VERSION")),
    );
    serde_json::to_writer_pretty(w, &v)
}
