//! A gear unit run (`gearmesh run UNIT.toml`, docs/input.md §7): every stage of a
//! [`gearmesh::unit::Unit`] solved by [`run::solve_into`] into its own sub-folder `stage{k}/`
//! (exactly what a single-pair run writes there, without a manifest of its own), plus the unit
//! summary `unit_summary.json` and `unit_summary.csv`. The whole unit is one staging folder,
//! moved into place once (docs/input.md §5).

use std::io::Write;
use std::path::Path;

use anyhow::Context;
use gearmesh::unit::{Unit, UnitStage};
use gearmesh::InputError;
use serde::Serialize;

use crate::config::{self, Loaded, Variant};
use crate::dynamics_out::{DynamicsRun, ExcitationSamples};
use crate::output_dir::Staging;
use crate::run::{self, RunOptions, RunOutcome};
use crate::runner::Progress;
use crate::table::{Chunk, Column, Columns, Rows};
use crate::Failure;

/// A loaded gear unit: the validated unit and each stage as a single-pair input.
#[derive(Debug, Clone)]
pub struct LoadedUnit {
    /// The validated unit (stages, carried torques and speeds).
    pub unit: Unit,
    /// Each stage as the input of a single-pair run, in order.
    pub stages: Vec<Loaded>,
}

/// An input file: one pair (with its study) or a gear unit.
#[derive(Debug, Clone)]
pub enum Input {
    /// A pair file (boxed: a pair's input is large, a unit's is a few pointers).
    Pair(Box<Loaded>),
    /// A unit file (`[unit]`, `[[stage]]`).
    Unit(LoadedUnit),
    /// A planetary set file (`[planetary]`, docs/input.md §8).
    Planetary(Box<gearmesh::planetary::PlanetarySet>),
}

/// Loads `config` (the built-in default without one): a unit file when it has `[unit]` or
/// `[[stage]]`, a planetary set when it has `[planetary]`, else a pair file.
pub fn load_input(config: Option<&Path>) -> Result<Input, Failure> {
    let Some(path) = config else {
        return Ok(Input::Pair(Box::new(config::load(None)?)));
    };
    let text = config::read_input(path)?;
    if gearmesh::unit::is_unit_text(&text) {
        let base = path.parent().unwrap_or(Path::new(""));
        return Ok(Input::Unit(load_text(&text, base)?));
    }
    if gearmesh::planetary::is_planetary_text(&text) {
        return Ok(Input::Planetary(Box::new(crate::planetary::load_text(
            &text,
        )?)));
    }
    Ok(Input::Pair(Box::new(config::load_text(&text)?)))
}

/// Loads a unit's text, its stage files read relative to `base` (the unit file's folder).
pub fn load_text(text: &str, base: &Path) -> Result<LoadedUnit, InputError> {
    let mut read = |rel: &str| config::read_text(&base.join(rel));
    let unit = Unit::parse(text, &mut read)?;
    let stages = unit.stages().iter().map(single).collect();
    Ok(LoadedUnit { unit, stages })
}

/// A stage as the input of a single-pair run.
fn single(s: &UnitStage) -> Loaded {
    Loaded {
        base: s.spec().clone(),
        study: None,
        variants: vec![Variant {
            number: 1,
            value: None,
            spec: s.spec().clone(),
            analysis: s.analysis().clone(),
        }],
    }
}

/// The name of stage `k`'s sub-folder (1-based).
pub fn stage_folder(k: usize) -> String {
    format!("stage{k}")
}

/// One row of the unit summary: a stage's kinematics and its results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StageRow {
    /// 1-based stage number.
    pub stage: usize,
    /// Its sub-folder, `stage{k}`.
    pub folder: String,
    /// The stage's name.
    pub name: String,
    /// The pair file of the stage ("" when inline).
    pub input: String,
    /// z1 and z2.
    pub pinion_teeth: u32,
    /// z2.
    pub gear_teeth: u32,
    /// u = z2/z1.
    pub ratio: f64,
    /// Pinion torque (N·m), carried through the ratios (ideal, lossless).
    pub pinion_torque_nm: f64,
    /// Pinion speed (rpm), when the unit has an input speed.
    pub pinion_speed_rpm: Option<f64>,
    /// Mesh frequency f_z = z1·n1/60 (Hz), when the speed is known.
    pub mesh_frequency_hz: Option<f64>,
    /// Transverse contact ratio ε_α.
    pub contact_ratio: f64,
    /// Overlap ratio ε_β.
    pub overlap_ratio: f64,
    /// Total contact ratio ε_γ.
    pub total_contact_ratio: f64,
    /// Mean mesh stiffness (N/m).
    pub k_mesh_mean_n_per_m: f64,
    /// Peak-to-peak loaded static transmission error (µm).
    pub lste_pp_um: f64,
    /// ISO 6336-1 face load factor K_Hβ over b/20 strips (largest over the sweep).
    pub k_h_beta_max: f64,
    /// ISO 6336-1:2019 method C face load factor K_Hβ (the engine's, as in summary.json's
    /// `iso6336.k_h_beta`), beside the model's `k_h_beta_max`.
    pub iso_k_h_beta: f64,
    /// ISO 6336-1 method B mesh stiffness c_γα (N/(mm·µm)).
    pub iso_c_gamma_alpha_n_per_mm_um: f64,
    /// ISO 6336-1 method B dynamic factor K_v at the stage's speed: only with `[dynamics]`
    /// (it needs the pair's equivalent mass); None otherwise.
    pub iso_kv: Option<f64>,
    /// The dynamic model's dynamic factor (largest dynamic mesh force over the static one,
    /// docs/dynamics.md) at the stage's speed, with `[dynamics]`; None otherwise.
    pub dynamic_factor: Option<f64>,
}

/// What the unit summary reads of a stage's run: its summary and its dynamics.
#[derive(Debug, Clone, Copy)]
pub struct StageResults<'a> {
    /// The sweep's summary.
    pub summary: &'a gearmesh::Summary,
    /// The dynamic response at the stage's speed, with `[dynamics]`.
    pub dynamics: Option<&'a DynamicsRun>,
}

impl<'a> From<&'a RunOutcome> for StageResults<'a> {
    fn from(o: &'a RunOutcome) -> Self {
        Self {
            summary: &o.results[0].summary,
            dynamics: o.dynamics.as_ref(),
        }
    }
}

/// One stage solved in memory (the Python `run_unit`): the sweep's result and the dynamics.
#[derive(Debug)]
pub struct StageSolve {
    /// The sweep.
    pub result: crate::runner::VariantResult,
    /// The dynamic response, with `[dynamics]`.
    pub dynamics: Option<DynamicsRun>,
}

impl<'a> From<&'a StageSolve> for StageResults<'a> {
    fn from(s: &'a StageSolve) -> Self {
        Self {
            summary: &s.result.summary,
            dynamics: s.dynamics.as_ref(),
        }
    }
}

/// Solves every stage of `u` without writing anything: the sweep (through the report's
/// runner, as `gearmesh run` does) and, with `[dynamics]`, the dynamic model on its excitation.
pub fn solve_stages(
    u: &LoadedUnit,
    progress: &mut dyn Progress,
) -> Result<Vec<StageSolve>, Failure> {
    let mut out = Vec::new();
    for l in &u.stages {
        let v = &l.variants[0];
        let mut x = v
            .spec
            .dynamics
            .is_some()
            .then(|| ExcitationSamples::new(&v.analysis));
        let result = crate::runner::solve(v, progress, |p| {
            if let Some(x) = x.as_mut() {
                x.push(p);
            }
            Ok(())
        })?;
        let dynamics = match (&v.spec.dynamics, x) {
            (Some(d), Some(x)) => Some(crate::dynamics_out::solve(&v.analysis, d, x, None)?),
            _ => None,
        };
        out.push(StageSolve { result, dynamics });
    }
    Ok(out)
}

/// The unit summary's rows from the stages and what their runs produced.
pub fn summary_rows(unit: &Unit, results: &[StageResults<'_>]) -> Vec<StageRow> {
    unit.stages()
        .iter()
        .zip(results)
        .enumerate()
        .map(|(i, (s, o))| {
            let a = s.analysis();
            let sum = o.summary;
            let p = a.pair();
            let iso = gearmesh::iso6336::method_b(p, a.torque());
            let dynamics = o.dynamics.and_then(|d| {
                let r = d.results.first()?;
                Some((d.iso.kv(r.speed_rpm), r.dynamic_factor))
            });
            StageRow {
                stage: i + 1,
                folder: stage_folder(i + 1),
                name: s.name().to_string(),
                input: s.source().unwrap_or_default().to_string(),
                pinion_teeth: p.pinion.teeth,
                gear_teeth: p.gear.teeth,
                ratio: s.ratio(),
                pinion_torque_nm: s.torque_nm(),
                pinion_speed_rpm: s.speed_rpm(),
                mesh_frequency_hz: s.mesh_frequency_hz(),
                contact_ratio: sum.contact_ratio,
                overlap_ratio: sum.overlap_ratio,
                total_contact_ratio: sum.total_contact_ratio,
                k_mesh_mean_n_per_m: sum.k_mesh_mean_n_per_m,
                lste_pp_um: sum.lste_pp_um,
                k_h_beta_max: sum.k_h_beta_max,
                iso_k_h_beta: a.iso_face_load_factor().k_h_beta,
                iso_c_gamma_alpha_n_per_mm_um: iso.c_mesh,
                iso_kv: dynamics.map(|d| d.0),
                dynamic_factor: dynamics.map(|d| d.1),
            }
        })
        .collect()
}

/// Columns of `unit_summary.csv` (the fields of [`StageRow`], in order).
pub const UNIT_SUMMARY_COLUMNS: [&str; 20] = [
    "stage",
    "folder",
    "name",
    "input",
    "pinion_teeth",
    "gear_teeth",
    "ratio",
    "pinion_torque_nm",
    "pinion_speed_rpm",
    "mesh_frequency_hz",
    "contact_ratio",
    "overlap_ratio",
    "total_contact_ratio",
    "k_mesh_mean_n_per_m",
    "lste_pp_um",
    "k_h_beta_max",
    "iso_k_h_beta",
    "iso_c_gamma_alpha_n_per_mm_um",
    "iso_kv",
    "dynamic_factor",
];

/// The table definition of `unit_summary.csv`.
pub struct UnitSummaryTable;

impl Columns for UnitSummaryTable {
    fn columns(&self) -> Vec<Column> {
        UNIT_SUMMARY_COLUMNS
            .iter()
            .enumerate()
            .map(|(i, n)| match i {
                0 | 4 | 5 => Column::int(*n),
                1..=3 => Column::text(*n),
                _ => Column::float(*n),
            })
            .collect()
    }
}

impl Rows<StageRow> for UnitSummaryTable {
    fn rows(&self, r: &StageRow, chunk: &mut Chunk) {
        chunk
            .row()
            .int(r.stage as i64)
            .text(&r.folder)
            .text(&r.name)
            .text(&r.input)
            .int(i64::from(r.pinion_teeth))
            .int(i64::from(r.gear_teeth))
            .float(r.ratio)
            .float(r.pinion_torque_nm)
            .opt(r.pinion_speed_rpm)
            .opt(r.mesh_frequency_hz)
            .float(r.contact_ratio)
            .float(r.overlap_ratio)
            .float(r.total_contact_ratio)
            .float(r.k_mesh_mean_n_per_m)
            .float(r.lste_pp_um)
            .float(r.k_h_beta_max)
            .float(r.iso_k_h_beta)
            .float(r.iso_c_gamma_alpha_n_per_mm_um)
            .opt(r.iso_kv)
            .opt(r.dynamic_factor);
    }
}

/// What the torques and speeds assume, stated in `unit_summary.json`.
pub const LOSSES: &str =
    "none: ideal stages, T_{k+1} = T_k·z2/z1 and n_{k+1} = n_k·z1/z2 (docs/model.md §25)";

/// `unit_summary.json`: the unit (input and output torque and speed), every stage's row and
/// the notes of the loading.
pub fn summary_json(unit: &Unit, rows: &[StageRow]) -> serde_json::Value {
    let (t_out, n_out) = unit.output();
    serde_json::json!({
        "unit": {
            "name": unit.name(),
            "stages": rows.len(),
            "input_torque_nm": unit.input_torque_nm(),
            "input_speed_rpm": unit.input_speed_rpm(),
            "output_torque_nm": t_out,
            "output_speed_rpm": n_out,
            "overall_ratio": t_out / unit.input_torque_nm(),
            "losses": LOSSES,
        },
        "stages": rows,
        "notes": unit.notes(),
    })
}

/// What a unit run produced.
#[derive(Debug)]
pub struct UnitOutcome {
    /// Each stage's run, in order.
    pub stages: Vec<RunOutcome>,
    /// The unit summary's rows.
    pub rows: Vec<StageRow>,
    /// Files written into the output folder (a stage's as `stage{k}/NAME`), sorted.
    pub files: Vec<String>,
    /// Notes of the commit and of the loading.
    pub notes: Vec<String>,
}

/// The stages as one input for the checks of [`run::check`] (exports, the total work).
fn all_stages(u: &LoadedUnit) -> Loaded {
    Loaded {
        base: u.stages[0].base.clone(),
        study: None,
        variants: u.stages.iter().flat_map(|l| l.variants.clone()).collect(),
    }
}

/// `gearmesh run UNIT.toml`: checks every stage and the total work up front, solves every stage
/// into its sub-folder of one staging folder, writes the unit summary and moves the folder into
/// place once.
pub fn run_unit(
    u: &LoadedUnit,
    opts: &RunOptions,
    progress: &mut dyn Progress,
) -> Result<UnitOutcome, Failure> {
    run::check(&all_stages(u), opts)?;
    let staging = Staging::new(&opts.out, "gearmesh run")?;
    let mut stages = Vec::new();
    for (i, l) in u.stages.iter().enumerate() {
        let folder = staging.sub_folder(&stage_folder(i + 1))?;
        let o = run::solve_into(l, opts, &folder, progress).map_err(|e| match e {
            Failure::Other(e) => Failure::Other(e.context(format!("stage {}", i + 1))),
            e => e,
        })?;
        stages.push(o);
    }
    let results: Vec<StageResults<'_>> = stages.iter().map(StageResults::from).collect();
    let rows = summary_rows(&u.unit, &results);
    let mut w = staging.create("unit_summary.json")?;
    serde_json::to_writer_pretty(&mut w, &summary_json(&u.unit, &rows))
        .map_err(anyhow::Error::from)
        .and_then(|()| w.flush().map_err(anyhow::Error::from))
        .context("writing unit_summary.json")?;
    drop(w);
    crate::table::write_all(
        staging.create("unit_summary.csv")?,
        crate::table::TableFormat::Csv,
        UnitSummaryTable,
        &rows,
    )
    .context("writing unit_summary.csv")?;
    let files = staging.files().context("listing the results")?;
    let mut notes = u.unit.notes().to_vec();
    notes.extend(staging.commit("gearmesh run")?);
    Ok(UnitOutcome {
        stages,
        rows,
        files,
        notes,
    })
}

/// The text `gearmesh run` prints after a unit run: one line per stage.
pub fn summary_text(u: &LoadedUnit, opts: &RunOptions, rows: &[StageRow]) -> String {
    let (t_out, n_out) = u.unit.output();
    let speed = |n: Option<f64>| n.map_or(String::new(), |n| format!(" at {n:.4} rpm"));
    let mut t = format!(
        "gearmesh: unit of {} stage(s), input {:.4} N·m{}, output {:.4} N·m{} (ideal, no losses)\n",
        rows.len(),
        u.unit.input_torque_nm(),
        speed(u.unit.input_speed_rpm()),
        t_out,
        speed(n_out)
    );
    for r in rows {
        t.push_str(&format!(
            "  stage {} (z = {}/{}): T1 = {:.4} N·m{}{}, ε_α = {:.4}, ε_β = {:.4}, K_mesh mean {:.4e} N/m, LSTE p-p {:.4} µm, K_Hβ {:.4}, c_γα {:.4} N/(mm·µm){}\n",
            r.stage,
            r.pinion_teeth,
            r.gear_teeth,
            r.pinion_torque_nm,
            speed(r.pinion_speed_rpm),
            r.mesh_frequency_hz.map_or(String::new(), |f| format!(", f_z = {f:.4} Hz")),
            r.contact_ratio,
            r.overlap_ratio,
            r.k_mesh_mean_n_per_m,
            r.lste_pp_um,
            r.k_h_beta_max,
            r.iso_c_gamma_alpha_n_per_mm_um,
            r.iso_kv.map_or(String::new(), |k| format!(", K_v {k:.4}")),
        ));
    }
    t.push_str(&format!(
        "results in {} (unit_summary.csv; stage{{k}}/ per stage)\n",
        opts.out.display()
    ));
    t
}

/// The `gearmesh check` report of a unit: the unit line, then each stage's torque and speed
/// and its pair report ([`crate::check::report_text`]).
pub fn check_text(u: &LoadedUnit) -> String {
    let (t_out, n_out) = u.unit.output();
    let speed = |n: Option<f64>| n.map_or(String::new(), |n| format!(" at {n:.4} rpm"));
    let mut t = format!(
        "gear unit \"{}\": {} stage(s), input {:.4} N·m{}, output {:.4} N·m{} (ideal, no losses)\n",
        u.unit.name(),
        u.stages.len(),
        u.unit.input_torque_nm(),
        speed(u.unit.input_speed_rpm()),
        t_out,
        speed(n_out)
    );
    for (k, (s, l)) in u.unit.stages().iter().zip(&u.stages).enumerate() {
        t.push_str(&format!(
            "\n== stage {} ({}{}): z = {}/{}, u = {:.6}, T1 = {:.4} N·m{}{}\n",
            k + 1,
            s.name(),
            s.source().map_or(String::new(), |f| format!(", {f}")),
            s.analysis().pair().pinion.teeth,
            s.analysis().pair().gear.teeth,
            s.ratio(),
            s.torque_nm(),
            speed(s.speed_rpm()),
            s.mesh_frequency_hz()
                .map_or(String::new(), |f| format!(", f_z = {f:.4} Hz")),
        ));
        t.push_str(&crate::check::report_text(l));
    }
    for n in u.unit.notes() {
        t.push_str(&format!("note: {n}\n"));
    }
    t
}

/// The `gearmesh check --format json` report of a unit: the unit and each stage's pair report
/// ([`crate::check::report_json`]) with its torque and speed.
pub fn check_json(u: &LoadedUnit) -> serde_json::Value {
    let (t_out, n_out) = u.unit.output();
    let stages: Vec<serde_json::Value> = u
        .unit
        .stages()
        .iter()
        .zip(&u.stages)
        .enumerate()
        .map(|(k, (s, l))| {
            serde_json::json!({
                "stage": k + 1,
                "name": s.name(),
                "input": s.source(),
                "ratio": s.ratio(),
                "pinion_torque_nm": s.torque_nm(),
                "pinion_speed_rpm": s.speed_rpm(),
                "mesh_frequency_hz": s.mesh_frequency_hz(),
                "check": crate::check::report_json(l),
            })
        })
        .collect();
    serde_json::json!({
        "unit": {
            "name": u.unit.name(),
            "input_torque_nm": u.unit.input_torque_nm(),
            "input_speed_rpm": u.unit.input_speed_rpm(),
            "output_torque_nm": t_out,
            "output_speed_rpm": n_out,
            "losses": LOSSES,
        },
        "stages": stages,
        "notes": u.unit.notes(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAIR: &str = "[pair]\nmodule_mm = 2.0\nface_width_mm = 20.0\n[pinion]\nteeth = 20\nbore_radius_mm = 8.0\n[gear]\nteeth = 40\nbore_radius_mm = 15.0\n[sweep]\npositions_per_cycle = 24\n";

    #[test]
    fn stage_files_are_read_beside_the_unit_and_each_stage_gets_its_folder() {
        let tmp = tempfile::tempdir().unwrap();
        std::fs::create_dir(tmp.path().join("pairs")).unwrap();
        std::fs::write(tmp.path().join("pairs/first.toml"), PAIR).unwrap();
        let text = "[unit]\ninput_torque_nm = 50.0\ninput_speed_rpm = 600.0\n[[stage]]\ninput = \"pairs/first.toml\"\n[[stage]]\ninput = \"pairs/first.toml\"\n";
        let u = load_text(text, tmp.path()).unwrap_or_else(|e| panic!("{e}"));
        // Both stages 20/40: the second at 100 N·m and 300 rpm.
        assert!((u.stages[1].variants[0].analysis.torque() - 100.0).abs() < 1e-12);
        let mut opts = RunOptions::new(tmp.path().join("out"));
        opts.plots = false;
        opts.components = run::Components::Never;
        let o = run_unit(&u, &opts, &mut ()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            o.files,
            [
                "stage1/mesh.csv",
                "stage1/summary.json",
                "stage2/mesh.csv",
                "stage2/summary.json",
                "unit_summary.csv",
                "unit_summary.json"
            ]
        );
        let f = o.rows[1].mesh_frequency_hz.unwrap();
        assert!((f - 20.0 * 300.0 / 60.0).abs() < 1e-9, "{f}");
        // The in-memory path (Python's run_unit) gives the same rows.
        let solved = solve_stages(&u, &mut ()).unwrap();
        let results: Vec<StageResults<'_>> = solved.iter().map(StageResults::from).collect();
        assert_eq!(summary_rows(&u.unit, &results), o.rows);
        // A stage file that is not there is named with its stage.
        let e = load_text(
            &text.replace("pairs/first.toml\"\n[[", "pairs/none.toml\"\n[["),
            tmp.path(),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains(
                "stage[1].input = \"pairs/none.toml\": cannot read input file: no such file"
            ),
            "{e}"
        );
    }
}
