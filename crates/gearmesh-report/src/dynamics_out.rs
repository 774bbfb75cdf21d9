//! The `[dynamics]` run of `gearmesh run`: the engine's dynamic model driven by the run's own
//! excitation, written as `dynamics.csv` (the time history at one speed), `dynamics_sweep.csv`
//! (one row per speed, for a speed list), a `dynamics` block in `summary.json` and the figures
//! (f) dynamic factor and (g) DTE over speed with the resonances marked, (h) the DTE spectrum.

use std::io::Write;

use anyhow::Context;
use gearmesh::dynamics::iso::IsoDynamic;
use gearmesh::dynamics::{
    self, DynamicsConfig, DynamicsError, DynamicsSpec, Excitation, Modal, SpeedResult,
};

use crate::config::Variant;
use crate::export::num;
use crate::output_dir::Folder;
use crate::signatures_out::{indicators_json, SidebandSet, SidebandTable, SpectraTable, SpeedPair};
use crate::table::{write_all, TableFormat};
use crate::Failure;

/// Everything a dynamic run produced.
#[derive(Debug, Clone)]
pub struct DynamicsRun {
    /// The validated configuration.
    pub config: DynamicsConfig,
    /// Natural frequencies and resonance speeds.
    pub modal: Modal,
    /// ISO 6336-1 method B.
    pub iso: IsoDynamic,
    /// One result per speed, in the order given.
    pub results: Vec<SpeedResult>,
    /// With faults: the healthy twin's result at every speed (no histories).
    pub healthy: Option<Vec<SpeedResult>>,
    /// Warnings to print (speeds that did not reach the steady state).
    pub warnings: Vec<String>,
}

impl DynamicsRun {
    /// The speed whose time history was kept.
    pub fn history_result(&self) -> &SpeedResult {
        &self.results[self.config.history_index]
    }

    /// Every speed beside its healthy twin's.
    pub fn pairs(&self) -> impl Iterator<Item = SpeedPair<'_>> {
        self.results.iter().enumerate().map(|(i, run)| SpeedPair {
            run,
            healthy: self.healthy.as_ref().and_then(|h| h.get(i)),
        })
    }
}

/// The excitation of the dynamics, collected from the run's own positions as they stream past
/// (the run is solved once: its θ, K_mesh, NSTE and LSTE are the dynamics' input).
#[derive(Debug, Clone, Default)]
pub struct ExcitationSamples {
    theta: Vec<f64>,
    k_mesh: Vec<f64>,
    nste: Vec<f64>,
    lste: Vec<f64>,
}

impl ExcitationSamples {
    /// Room for every position of `a`'s sweep.
    pub fn new(a: &gearmesh::Analysis) -> Self {
        let n = a.sweep().len();
        Self {
            theta: Vec::with_capacity(n),
            k_mesh: Vec::with_capacity(n),
            nste: Vec::with_capacity(n),
            lste: Vec::with_capacity(n),
        }
    }

    /// One position of the run.
    pub fn push(&mut self, p: &gearmesh::SweepPoint) {
        self.theta.push(p.theta);
        self.k_mesh.push(p.result.k_mesh);
        self.nste.push(p.result.nste);
        self.lste.push(p.result.lste);
    }

    /// The engine's excitation of `a`'s pair at its mesh force.
    pub fn excitation(self, a: &gearmesh::Analysis) -> Result<Excitation, DynamicsError> {
        Excitation::from_series(
            a.pair(),
            a.force(),
            &self.theta,
            self.k_mesh,
            self.nste,
            self.lste,
        )
    }
}

/// A dynamic model ready to solve its speeds: the validated configuration, the excitation, the
/// modal analysis and ISO 6336-1 method B.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The validated configuration.
    pub config: DynamicsConfig,
    /// The run's excitation.
    pub excitation: Excitation,
    /// Natural frequencies and resonance speeds.
    pub modal: Modal,
    /// ISO 6336-1 method B.
    pub iso: IsoDynamic,
}

/// The model of `a` under `config`, driven by `excitation` (the run's own positions): speeds
/// below the excitation's resolution are invalid input (all of them at once). Shared by the CLI
/// and the Python `gearmesh.dynamics`.
pub fn prepare(
    a: &gearmesh::Analysis,
    config: DynamicsConfig,
    excitation: ExcitationSamples,
) -> Result<Prepared, Failure> {
    let ex = excitation.excitation(a).map_err(anyhow::Error::from)?;
    let slow = dynamics::check_speeds(
        &ex,
        &config.model,
        &config.settings,
        &config.speeds_rpm,
        config.is_sweep,
    );
    if !slow.is_empty() {
        return Err(gearmesh::InputError { problems: slow }.into());
    }
    let modal = dynamics::modal(&ex, &config.model);
    let iso = IsoDynamic::new(a.pair(), a.torque(), modal.equivalent_mass_kg, config.iso);
    Ok(Prepared {
        config,
        excitation: ex,
        modal,
        iso,
    })
}

/// The warning of every speed that did not reach the steady state (with the reason when the
/// model is undamped).
pub fn steady_warnings(config: &DynamicsConfig, results: &[SpeedResult]) -> Vec<String> {
    let undamped = if config.model.damping_ratio == 0.0 {
        " (dynamics.damping_ratio = 0: an undamped response does not settle; 0.02–0.1 is typical of gear meshes)"
    } else {
        ""
    };
    results
        .iter()
        .filter(|r| !r.steady)
        .map(|r| {
            format!(
                "dynamics at {} rpm: no steady state within {} settling revolutions (dynamics.max_settling_revolutions); the recorded response may still be transient, quasi-periodic or chaotic{undamped}",
                num(r.speed_rpm),
                num(config.settings.max_settling_revolutions)
            )
        })
        .collect()
}

/// Solves the dynamic model of `a` ([`prepare`]) at every speed of `spec`; with `healthy`
/// (the excitation of the faults' healthy twin) the twin at the same speeds too.
pub fn solve(
    a: &gearmesh::Analysis,
    spec: &DynamicsSpec,
    excitation: ExcitationSamples,
    healthy: Option<ExcitationSamples>,
) -> Result<DynamicsRun, Failure> {
    let p = prepare(a, spec.resolve(a)?, excitation)?;
    let c = &p.config;
    let sweep = |ex: &Excitation, keep: &[usize]| {
        dynamics::sweep(ex, &c.model, &c.settings, &c.speeds_rpm, c.start, keep)
            .map_err(anyhow::Error::from)
    };
    let results = sweep(&p.excitation, &c.history_indices)?;
    let healthy = match healthy {
        Some(h) => Some(sweep(&h.excitation(a).map_err(anyhow::Error::from)?, &[])?),
        None => None,
    };
    let warnings = steady_warnings(c, &results);
    Ok(DynamicsRun {
        config: p.config,
        modal: p.modal,
        iso: p.iso,
        results,
        healthy,
        warnings,
    })
}

/// Runs the dynamic model of `variant` on the excitation of its run (and its healthy twin's)
/// and writes its files into `staging`: `dynamics.csv`, `dynamics_sweep.csv` for a list,
/// `dynamics_histories.csv` when asked, the spectra and sideband tables in `format`.
pub fn run(
    variant: &Variant,
    spec: &DynamicsSpec,
    excitation: ExcitationSamples,
    healthy: Option<ExcitationSamples>,
    staging: &Folder,
    format: TableFormat,
) -> Result<DynamicsRun, Failure> {
    let out = solve(&variant.analysis, spec, excitation, healthy)?;
    write_history(staging.create("dynamics.csv")?, out.history_result())
        .context("writing dynamics.csv")?;
    if out.config.histories_asked {
        write_histories(staging.create("dynamics_histories.csv")?, &out)
            .context("writing dynamics_histories.csv")?;
    }
    if out.config.is_sweep {
        write_sweep(staging.create("dynamics_sweep.csv")?, &out)
            .context("writing dynamics_sweep.csv")?;
    }
    write_signatures(staging, format, &out)?;
    add_to_summary(staging, &out).context("writing summary.json")?;
    Ok(out)
}

/// `dynamics_spectra` and `dynamics_sidebands` (CSV or Parquet).
fn write_signatures(
    staging: &Folder,
    format: TableFormat,
    out: &DynamicsRun,
) -> anyhow::Result<()> {
    let healthy = out.healthy.is_some();
    let name = |stem: &str| format!("{stem}.{}", format.extension());
    let spectra = SpectraTable {
        bearings: out.config.model.bearings.is_some(),
        healthy,
    };
    let pairs: Vec<SpeedPair> = out.pairs().collect();
    let file = name("dynamics_spectra");
    write_all(staging.create(&file)?, format, spectra, &pairs)
        .with_context(|| format!("writing {file}"))?;
    let sets: Vec<SidebandSet> = pairs
        .iter()
        .filter_map(|p| {
            Some(SidebandSet {
                speed_rpm: Some(p.run.speed_rpm),
                run: &p.run.spectra.as_ref()?.dte,
                healthy: p.healthy.and_then(|h| h.spectra.as_ref()).map(|s| &s.dte),
            })
        })
        .collect();
    let file = name("dynamics_sidebands");
    let table = SidebandTable {
        dynamic: true,
        healthy,
    };
    write_all(staging.create(&file)?, format, table, &sets)
        .with_context(|| format!("writing {file}"))?;
    Ok(())
}

/// Columns of `dynamics.csv`.
pub const HISTORY_COLUMNS: [&str; 8] = [
    "time_s",
    "angle_deg",
    "dte_um",
    "lste_um",
    "mesh_force_n",
    "contact",
    "dte_residual_um",
    "dte_difference_um",
];

/// Writes `dynamics.csv`: the recorded steady response at one speed, one row per kept step.
pub fn write_history<W: Write>(w: W, r: &SpeedResult) -> anyhow::Result<()> {
    let mut csv = csv::Writer::from_writer(w);
    csv.write_record(HISTORY_COLUMNS)?;
    history_rows(&mut csv, r, None)?;
    csv.flush()?;
    Ok(())
}

/// Writes `dynamics_histories.csv`: `speed_rpm` and the columns of `dynamics.csv`, for every
/// speed whose history was kept (`dynamics.history_speeds_rpm` and the spectrum speed).
pub fn write_histories<W: Write>(w: W, run: &DynamicsRun) -> anyhow::Result<()> {
    let mut csv = csv::Writer::from_writer(w);
    let mut header = vec!["speed_rpm"];
    header.extend(HISTORY_COLUMNS);
    csv.write_record(header)?;
    for &i in &run.config.history_indices {
        let r = &run.results[i];
        history_rows(&mut csv, r, Some(r.speed_rpm))?;
    }
    csv.flush()?;
    Ok(())
}

fn history_rows<W: Write>(
    csv: &mut csv::Writer<W>,
    r: &SpeedResult,
    speed: Option<f64>,
) -> anyhow::Result<()> {
    let Some(h) = &r.history else {
        return Ok(());
    };
    for i in 0..h.time_s.len() {
        let mut rec: Vec<String> = speed.map(num).into_iter().collect();
        rec.extend([
            num(h.time_s[i]),
            num(h.theta_rad[i].to_degrees()),
            num(h.dte[i] * 1e6),
            num(h.quasi_static[i] * 1e6),
            num(h.force[i]),
            h.contact[i].name().to_string(),
            h.dte_residual
                .get(i)
                .map_or(String::new(), |x| num(x * 1e6)),
            h.dte_difference
                .get(i)
                .map_or(String::new(), |x| num(x * 1e6)),
        ]);
        csv.write_record(rec)?;
    }
    Ok(())
}

/// Columns of `dynamics_sweep.csv` (the condition indicators of the DTE after the response;
/// with faults the `_healthy` twin's after them).
pub const SWEEP_COLUMNS: [&str; 19] = [
    "speed_rpm",
    "mesh_frequency_hz",
    "dynamic_factor",
    "iso_kv",
    "dte_mean_um",
    "dte_pp_um",
    "dte_rms_um",
    "contact_loss_fraction",
    "back_side_fraction",
    "force_min_n",
    "steady",
    "response_periods",
    "fm0",
    "fm4",
    "na4",
    "dte_residual_rms_um",
    "dte_difference_rms_um",
    "sideband_level_pinion",
    "sideband_level_gear",
];

/// The healthy twin's columns of `dynamics_sweep.csv`.
pub const SWEEP_HEALTHY_COLUMNS: [&str; 5] = [
    "fm4_healthy",
    "na4_healthy",
    "dte_residual_rms_healthy_um",
    "sideband_level_pinion_healthy",
    "sideband_level_gear_healthy",
];

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), num)
}

/// Writes `dynamics_sweep.csv`: one row per speed.
pub fn write_sweep<W: Write>(w: W, run: &DynamicsRun) -> anyhow::Result<()> {
    let mut csv = csv::Writer::from_writer(w);
    let mut header: Vec<&str> = SWEEP_COLUMNS.into();
    if run.healthy.is_some() {
        header.extend(SWEEP_HEALTHY_COLUMNS);
    }
    csv.write_record(header)?;
    for p in run.pairs() {
        let (r, c) = (p.run, &p.run.dte_condition);
        let mut rec = vec![
            num(r.speed_rpm),
            num(r.mesh_frequency_hz),
            num(r.dynamic_factor),
            num(run.iso.kv(r.speed_rpm)),
            num(r.dte_mean_um),
            num(r.dte_pp_um),
            num(r.dte_rms_um),
            num(r.contact_loss_fraction),
            num(r.back_side_fraction),
            num(r.force_min_n),
            r.steady.to_string(),
            r.response_periods.map_or(String::new(), |m| m.to_string()),
            opt(c.fm0),
            opt(c.fm4),
            opt(c.na4),
            num(c.residual_rms * 1e6),
            num(c.difference_rms * 1e6),
            opt(c.sideband_level_pinion),
            opt(c.sideband_level_gear),
        ];
        if let Some(h) = p.healthy.map(|h| &h.dte_condition) {
            rec.extend([
                opt(h.fm4),
                opt(h.na4),
                num(h.residual_rms * 1e6),
                opt(h.sideband_level_pinion),
                opt(h.sideband_level_gear),
            ]);
        }
        csv.write_record(rec)?;
    }
    csv.flush()?;
    Ok(())
}

/// The `dynamics` block of `summary.json`.
pub fn summary_json(run: &DynamicsRun) -> serde_json::Value {
    let c = &run.config;
    let speeds: Vec<serde_json::Value> = run
        .results
        .iter()
        .map(|r| {
            let mut v = serde_json::to_value(r).unwrap_or_default();
            if let Some(o) = v.as_object_mut() {
                o.insert("iso_kv".into(), serde_json::json!(run.iso.kv(r.speed_rpm)));
                o.insert("dte_condition".into(), indicators_json(&r.dte_condition));
            }
            v
        })
        .collect();
    let healthy: Option<Vec<serde_json::Value>> = run.healthy.as_ref().map(|h| {
        h.iter()
            .map(|r| serde_json::json!({"speed_rpm": r.speed_rpm, "dte_rms_um": r.dte_rms_um, "dynamic_factor": r.dynamic_factor, "dte_condition": indicators_json(&r.dte_condition)}))
            .collect()
    });
    let peak = run
        .results
        .iter()
        .max_by(|a, b| a.dynamic_factor.total_cmp(&b.dynamic_factor));
    serde_json::json!({
        "model": if c.model.bearings.is_some() { "torsional + bearings (LOA translations)" } else { "torsional" },
        "pinion_inertia_kg_m2": c.model.pinion_inertia,
        "gear_inertia_kg_m2": c.model.gear_inertia,
        "inertia_from_geometry": c.inertia_from_geometry,
        "damping_ratio": c.model.damping_ratio,
        "backlash_um": c.model.backlash * 1e6,
        "bearings": c.model.bearings,
        "start": c.start,
        "settings": c.settings,
        "equivalent_mass_kg": run.modal.equivalent_mass_kg,
        "k_mean_n_per_m": run.modal.k_mean_n_per_m,
        "mesh_damping_n_s_per_m": run.modal.mesh_damping_n_s_per_m,
        "natural_frequencies_hz": run.modal.natural_frequencies_hz,
        "mesh_mode_frequency_hz": run.modal.mesh_mode_frequency_hz,
        "resonance_speeds": run.modal.resonance_speeds,
        "mode_resonance_speeds_rpm": run.modal.mode_resonance_speeds_rpm,
        "iso6336_method_b": {
            "resonance_speed_rpm": run.iso.resonance_speed_rpm,
            "c_single_n_per_mm_um": run.iso.c_single,
            "c_mesh_n_per_mm_um": run.iso.c_mesh,
            "line_load_n_per_mm": run.iso.line_load_n_per_mm,
            "deviations": run.iso.deviations,
        },
        "largest_dynamic_factor": peak.map(|r| serde_json::json!({"speed_rpm": r.speed_rpm, "dynamic_factor": r.dynamic_factor, "iso_kv": run.iso.kv(r.speed_rpm)})),
        "history_speed_rpm": run.history_result().speed_rpm,
        "history_speeds_rpm": c.history_indices.iter().map(|&i| run.results[i].speed_rpm).collect::<Vec<f64>>(),
        "healthy_twin": healthy,
        "speeds": speeds,
        "warnings": run.warnings,
    })
}

/// Code of the warning of a speed without a steady state in summary.json's `warnings`.
pub const DYNAMICS_NOT_STEADY: &str = "dynamics_not_steady";

fn add_to_summary(staging: &Folder, run: &DynamicsRun) -> anyhow::Result<()> {
    crate::export::amend_summary(staging, |o| {
        o.insert("dynamics".into(), summary_json(run));
        // Every warning of the run in the one list of summary.json, with its code.
        if let Some(list) = o.get_mut("warnings").and_then(|w| w.as_array_mut()) {
            list.extend(
                run.warnings
                    .iter()
                    .map(|m| serde_json::json!({ "code": DYNAMICS_NOT_STEADY, "message": m })),
            );
        }
    })
}

/// One line for the terminal.
pub fn line(run: &DynamicsRun) -> String {
    let m = &run.modal;
    let primary = m.resonance_speeds.first().map_or(0.0, |r| r.speed_rpm);
    let peak = run
        .results
        .iter()
        .max_by(|a, b| a.dynamic_factor.total_cmp(&b.dynamic_factor));
    let peak = peak.map_or(String::new(), |r| {
        format!(
            ", largest dynamic factor {:.3} at {} rpm (ISO 6336-1 K_v {:.3})",
            r.dynamic_factor,
            num(r.speed_rpm),
            run.iso.kv(r.speed_rpm)
        )
    });
    format!(
        "dynamics: {} speed{}, mesh mode {:.1} Hz, primary resonance {:.0} rpm{peak}\n",
        run.results.len(),
        if run.results.len() == 1 { "" } else { "s" },
        m.mesh_mode_frequency_hz,
        primary
    )
}
