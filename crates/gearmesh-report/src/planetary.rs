//! A planetary set run (`gearmesh run SET.toml`, docs/input.md §8): the set solved by
//! [`gearmesh::planetary::PlanetarySet::solve`] and written into one output folder through the
//! staging folder of [`crate::output_dir`] and the table writer of [`crate::table`]:
//!
//! | file | rows |
//! |---|---|
//! | `planetary_meshes.csv` | one per mesh: phase, force, mean K_mesh, LSTE peak-to-peak |
//! | `planetary_trace.csv` | one per mesh and position of the set's mesh cycle: K_mesh, LSTE at set time τ |
//! | `planet_loads.csv` | one per planet: angle, pin errors, load, load over the mean |
//! | `net_excitation.csv` | member (sun, ring, carrier), direction (torque, x, y), mesh_order, amplitude |
//! | `modes.csv` | one per natural frequency: frequency_hz, type, multiplicity, energy shares |
//! | `load_sharing.csv` | K_γ against planet 1's tangential pin error, fixed and floating sun |
//! | `summary.json` | `planetary.mesh_phases`, `planetary.load_sharing_factor`, `planetary.modes`, … |
//!
//! and the figures `fig_p1_phasing`, `fig_p2_net_excitation`, `fig_p3_load_sharing` (PNG, SVG);
//! with `[dynamics]` also the tables of [`crate::planetary_dynamics`] and `fig_p4_dynamics`.

use std::io::Write;

use anyhow::Context;
use gearmesh::planetary::excitation::NetHarmonic;
use gearmesh::planetary::modes::Mode;
use gearmesh::planetary::{MeshResult, PlanetarySet, SetResult};
use gearmesh::InputError;

use crate::output_dir::Staging;
use crate::plots::planetary::{render_planetary, sharing_errors_um};
use crate::run::RunOptions;
use crate::table::{write_all, Chunk, Column, Columns, Rows, TableFormat};
use crate::Failure;

/// Parses and validates a set file's text.
pub fn load_text(text: &str) -> Result<PlanetarySet, InputError> {
    PlanetarySet::parse(text)
}

/// `planetary_meshes.csv`.
pub struct MeshTable;

impl Columns for MeshTable {
    fn columns(&self) -> Vec<Column> {
        vec![
            Column::text("mesh"),
            Column::int("planet"),
            Column::float("phase_mesh_cycles"),
            Column::float("force_n"),
            Column::float("k_mesh_mean_n_per_m"),
            Column::float("k_mesh_min_n_per_m"),
            Column::float("k_mesh_max_n_per_m"),
            Column::float("lste_mean_um"),
            Column::float("lste_pp_um"),
        ]
    }
}

fn min_max(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        })
}

impl Rows<MeshResult> for MeshTable {
    fn rows(&self, m: &MeshResult, chunk: &mut Chunk) {
        let (lo, hi) = min_max(&m.k_mesh);
        let lste_mean = m.lste.iter().sum::<f64>() / m.lste.len().max(1) as f64;
        chunk
            .row()
            .text(&m.name)
            .int(m.planet as i64)
            .float(m.phase_mesh_cycles)
            .float(m.force_n)
            .float(m.k_mean)
            .float(lo)
            .float(hi)
            .float(lste_mean * 1e6)
            .float(m.lste_peak_to_peak() * 1e6);
    }
}

/// `planetary_trace.csv`: every mesh over one mesh cycle of the set (τ = i/n), each sampled
/// at its own phase.
pub struct TraceTable;

impl Columns for TraceTable {
    fn columns(&self) -> Vec<Column> {
        vec![
            Column::int("position"),
            Column::float("tau_mesh_cycles"),
            Column::text("mesh"),
            Column::float("k_mesh_n_per_m"),
            Column::float("lste_um"),
        ]
    }
}

impl Rows<MeshResult> for TraceTable {
    fn rows(&self, m: &MeshResult, chunk: &mut Chunk) {
        let n = m.k_mesh.len();
        for i in 0..n {
            let tau = i as f64 / n as f64;
            chunk
                .row()
                .int(i as i64)
                .float(tau)
                .text(&m.name)
                .float(MeshResult::at_set_time(&m.k_mesh, m.phase_mesh_cycles, tau))
                .float(MeshResult::at_set_time(&m.lste, m.phase_mesh_cycles, tau) * 1e6);
        }
    }
}

/// One planet's load.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlanetLoad {
    /// 1-based.
    pub planet: usize,
    /// ψ_n (°).
    pub angle_deg: f64,
    /// Pin errors (µm).
    pub pin_error_tangential_um: f64,
    /// See `pin_error_tangential_um`.
    pub pin_error_radial_um: f64,
    /// Mesh force (N).
    pub load_n: f64,
    /// Load over the mean.
    pub load_ratio: f64,
}

/// The planets' loads of a solved set.
pub fn planet_loads(set: &PlanetarySet, r: &SetResult) -> Vec<PlanetLoad> {
    let h = set.header();
    let loads = &r.sharing.loads;
    let mean = loads.iter().sum::<f64>() / loads.len().max(1) as f64;
    (0..loads.len())
        .map(|i| PlanetLoad {
            planet: i + 1,
            angle_deg: h.angles[i].to_degrees(),
            pin_error_tangential_um: h.pin_tangential[i] * 1e6,
            pin_error_radial_um: h.pin_radial[i] * 1e6,
            load_n: loads[i],
            load_ratio: loads[i] / mean,
        })
        .collect()
}

/// `planet_loads.csv`.
pub struct PlanetLoadTable;

impl Columns for PlanetLoadTable {
    fn columns(&self) -> Vec<Column> {
        [
            "angle_deg",
            "pin_error_tangential_um",
            "pin_error_radial_um",
            "load_n",
            "load_ratio",
        ]
        .into_iter()
        .fold(vec![Column::int("planet")], |mut v, c| {
            v.push(Column::float(c));
            v
        })
    }
}

impl Rows<PlanetLoad> for PlanetLoadTable {
    fn rows(&self, p: &PlanetLoad, chunk: &mut Chunk) {
        chunk
            .row()
            .int(p.planet as i64)
            .float(p.angle_deg)
            .float(p.pin_error_tangential_um)
            .float(p.pin_error_radial_um)
            .float(p.load_n)
            .float(p.load_ratio);
    }
}

/// `net_excitation.csv` (the contract: member, direction, mesh_order, amplitude; the
/// amplitude's unit and, with an input speed, the frequency beside them).
pub struct NetTable {
    /// Mesh frequency (Hz), if known.
    pub mesh_frequency_hz: Option<f64>,
}

impl Columns for NetTable {
    fn columns(&self) -> Vec<Column> {
        vec![
            Column::text("member"),
            Column::text("direction"),
            Column::int("mesh_order"),
            Column::float("amplitude"),
            Column::text("unit"),
            Column::float("frequency_hz"),
        ]
    }
}

impl Rows<NetHarmonic> for NetTable {
    fn rows(&self, h: &NetHarmonic, chunk: &mut Chunk) {
        chunk
            .row()
            .text(h.member.name())
            .text(h.direction.name())
            .int(h.mesh_order as i64)
            .float(h.amplitude)
            .text(h.direction.unit())
            .opt(self.mesh_frequency_hz.map(|f| f * h.mesh_order as f64));
    }
}

/// `modes.csv`.
pub struct ModeTable;

impl Columns for ModeTable {
    fn columns(&self) -> Vec<Column> {
        vec![
            Column::float("frequency_hz"),
            Column::text("type"),
            Column::int("multiplicity"),
            Column::float("central_rotation_share"),
            Column::float("central_translation_share"),
        ]
    }
}

impl Rows<Mode> for ModeTable {
    fn rows(&self, m: &Mode, chunk: &mut Chunk) {
        chunk
            .row()
            .float(m.frequency_hz)
            .text(m.kind.name())
            .int(m.multiplicity as i64)
            .float(m.central_rotation_share)
            .float(m.central_translation_share);
    }
}

/// `load_sharing.csv`: [pin error µm, K_γ fixed sun, K_γ floating sun].
pub struct SharingTable;

impl Columns for SharingTable {
    fn columns(&self) -> Vec<Column> {
        vec![
            Column::float("pin_error_tangential_um"),
            Column::float("load_sharing_factor_fixed_sun"),
            Column::float("load_sharing_factor_floating_sun"),
        ]
    }
}

impl Rows<[f64; 3]> for SharingTable {
    fn rows(&self, r: &[f64; 3], chunk: &mut Chunk) {
        chunk.row().float(r[0]).float(r[1]).float(r[2]);
    }
}

/// K_γ against planet 1's tangential pin error: rows [e µm, fixed, floating].
pub fn sharing_rows(set: &PlanetarySet, r: &SetResult) -> Vec<[f64; 3]> {
    let e = sharing_errors_um(set);
    let m: Vec<f64> = e.iter().map(|x| x * 1e-6).collect();
    e.iter()
        .zip(set.sharing_curve(r.nominal_k, &m))
        .map(|(x, k)| [*x, k[0], k[1]])
        .collect()
}

/// `summary.json` of a set: the contract keys `planetary.mesh_phases` (mesh, phase_mesh_cycles),
/// `planetary.load_sharing_factor` and `planetary.modes` (frequency_hz, type, multiplicity),
/// with the set's teeth, kinematics and mean mesh stiffnesses.
pub fn summary_json(set: &PlanetarySet, r: &SetResult) -> serde_json::Value {
    let (zs, zp, zr) = set.teeth();
    let h = set.header();
    let phases: Vec<_> = r
        .meshes
        .iter()
        .map(|m| serde_json::json!({"mesh": m.name, "phase_mesh_cycles": m.phase_mesh_cycles}))
        .collect();
    let modes: Vec<_> = r
        .modes
        .iter()
        .map(|m| serde_json::json!({"frequency_hz": m.frequency_hz, "type": m.kind.name(), "multiplicity": m.multiplicity}))
        .collect();
    serde_json::json!({
        "planetary": {
            "planets": set.planets(),
            "planet_angles_deg": h.angles.iter().map(|a| a.to_degrees()).collect::<Vec<_>>(),
            "fixed": h.fixed.name(),
            "floating_sun": h.floating_sun,
            "sun_teeth": zs, "planet_teeth": zp, "ring_teeth": zr,
            "carrier_radius_mm": set.carrier_radius() * 1e3,
            "sun_torque_nm": set.torque_nm(),
            "ratio": set.ratio(),
            "input_speed_rpm": h.input_speed_rpm,
            "mesh_frequency_hz": set.mesh_frequency_hz(),
            "mesh_phases": phases,
            "sun_ring_pitch_phase_mesh_cycles": set.phases().sun_ring_pitch,
            "sun_ring_phase_mesh_cycles": set.phases().sun_ring,
            "load_sharing_factor": r.sharing.factor,
            "planet_loads_n": r.sharing.loads,
            "k_sun_planet_mean_n_per_m": r.nominal_k[0],
            "k_planet_ring_mean_n_per_m": r.nominal_k[1],
            "modes": modes,
        },
        "warnings": r.warnings,
    })
}

/// `summary.json` of a run with its dynamics (`planetary.dynamics`) and every warning (the
/// solve's and the unsteady speeds'), which it also returns: the CLI's and Python's one summary.
pub fn full_summary(
    set: &PlanetarySet,
    r: &SetResult,
    dynamics: Option<&[gearmesh::planetary::dynamics::SetSpeedResult]>,
) -> (serde_json::Value, Vec<String>) {
    let mut summary = summary_json(set, r);
    let mut notes = r.warnings.clone();
    if let Some(speeds) = dynamics {
        use crate::planetary_dynamics as pd;
        let w = pd::warnings(set, speeds);
        summary["planetary"]["dynamics"] = pd::summary_json(speeds);
        if let Some(list) = summary["warnings"].as_array_mut() {
            list.extend(w.iter().cloned().map(serde_json::Value::String));
        }
        notes.extend(w);
    }
    (summary, notes)
}

/// What a set run produced.
#[derive(Debug)]
pub struct PlanetaryOutcome {
    /// The solved set.
    pub result: SetResult,
    /// Its dynamics at every speed of `[dynamics]`, if the file has one.
    pub dynamics: Option<Vec<gearmesh::planetary::dynamics::SetSpeedResult>>,
    /// Files written, sorted.
    pub files: Vec<String>,
    /// Notes of the commit and the run's warnings.
    pub notes: Vec<String>,
}

fn table<T, D: Rows<T>>(staging: &Staging, name: &str, def: D, items: &[T]) -> Result<(), Failure> {
    write_all(staging.create(name)?, TableFormat::Csv, def, items)
        .with_context(|| format!("writing {name}"))?;
    Ok(())
}

/// `gearmesh run SET.toml`: solves the set and writes its folder (one staging folder, moved
/// into place once: a failed run leaves the user's folder as it was).
pub fn run_planetary(set: &PlanetarySet, opts: &RunOptions) -> Result<PlanetaryOutcome, Failure> {
    check_work(set, opts)?;
    let staging = Staging::new(&opts.out, "gearmesh run")?;
    let result = set
        .solve()
        .map_err(|e| Failure::Other(anyhow::anyhow!("solving the set: {e}")))?;
    table(&staging, "planetary_meshes.csv", MeshTable, &result.meshes)?;
    table(&staging, "planetary_trace.csv", TraceTable, &result.meshes)?;
    table(
        &staging,
        "planet_loads.csv",
        PlanetLoadTable,
        &planet_loads(set, &result),
    )?;
    table(
        &staging,
        "net_excitation.csv",
        NetTable {
            mesh_frequency_hz: set.mesh_frequency_hz(),
        },
        &result.net,
    )?;
    table(&staging, "modes.csv", ModeTable, &result.modes)?;
    table(
        &staging,
        "load_sharing.csv",
        SharingTable,
        &sharing_rows(set, &result),
    )?;
    let dynamics = crate::planetary_dynamics::run_dynamics(set, &result)?;
    if let Some(speeds) = &dynamics {
        use crate::planetary_dynamics as pd;
        table(&staging, "planetary_dynamics.csv", pd::SpeedTable, speeds)?;
        table(
            &staging,
            "planetary_dynamic_meshes.csv",
            pd::MeshTable,
            speeds,
        )?;
        table(
            &staging,
            "planetary_dynamic_spectra.csv",
            pd::SpectrumTable,
            speeds,
        )?;
    }
    let (summary, mut notes) = full_summary(set, &result, dynamics.as_deref());
    let mut w = staging.create("summary.json")?;
    serde_json::to_writer_pretty(&mut w, &summary)
        .map_err(anyhow::Error::from)
        .and_then(|()| w.flush().map_err(anyhow::Error::from))
        .context("writing summary.json")?;
    drop(w);
    if opts.plots {
        render_planetary(staging.dir(), set, &result, dynamics.as_deref())
            .context("drawing the set's figures")?;
    }
    let files = staging.files().context("listing the results")?;
    notes.extend(staging.commit("gearmesh run")?);
    Ok(PlanetaryOutcome {
        result,
        dynamics,
        files,
        notes,
    })
}

/// At most 2(N + 1) mesh-cycle sweeps (both meshes at the equal share, then at each planet's
/// load): refused before anything is written when that exceeds `--max-positions`.
fn check_work(set: &PlanetarySet, opts: &RunOptions) -> Result<(), Failure> {
    let per = set.sun_planet().sweep().positions_per_cycle as u64;
    let n = set.planets() as u64;
    // With [dynamics] every mesh once more, at the lumped model's planet loads.
    let cycles = 2 * (n + 1) + if set.dynamics().is_some() { 2 * n } else { 0 };
    let work = per.saturating_mul(cycles);
    if work <= opts.max_positions {
        return Ok(());
    }
    Err(Failure::input(
        "--max-positions",
        &opts.max_positions.to_string(),
        format!("this set would solve up to {work} positions ({cycles} mesh cycles of {per}: 2(N + 1), and 2N more with [dynamics]); reduce sweep.positions_per_cycle or raise the limit with --max-positions {work}"),
    ))
}

/// The lines `gearmesh run` prints after a set run.
pub fn summary_text(set: &PlanetarySet, opts: &RunOptions, outcome: &PlanetaryOutcome) -> String {
    let r = &outcome.result;
    let (zs, zp, zr) = set.teeth();
    let mut t = format!(
        "gearmesh: planetary set z = {zs}/{zp}/{zr}, {} planets, {} fixed, ratio {:.4}, {:.4} N·m on the sun\n",
        set.planets(),
        set.header().fixed.name(),
        set.ratio(),
        set.torque_nm()
    );
    t.push_str(&format!(
        "  K_γ = {:.4}; mean K_mesh sun–planet {:.4e} N/m, planet–ring {:.4e} N/m\n",
        r.sharing.factor, r.nominal_k[0], r.nominal_k[1]
    ));
    let first: Vec<String> = r
        .modes
        .iter()
        .filter(|m| m.frequency_hz > 1.0)
        .take(4)
        .map(|m| {
            format!(
                "{:.1} Hz {} ×{}",
                m.frequency_hz,
                m.kind.name(),
                m.multiplicity
            )
        })
        .collect();
    t.push_str(&format!("  modes: {}, …\n", first.join(", ")));
    if let Some(speeds) = &outcome.dynamics {
        if let Some(top) = speeds
            .iter()
            .max_by(|a, b| a.dynamic_factor.total_cmp(&b.dynamic_factor))
        {
            t.push_str(&format!(
                "  dynamics: {} speeds, largest dynamic factor {:.4} at {} rpm; K_γ of the dynamic model (compliant pins and bearings) {:.4} static, {:.4} dynamic at most (planetary_dynamics.csv, fig_p4_dynamics)\n",
                speeds.len(),
                top.dynamic_factor,
                crate::export::num(top.speed_rpm),
                top.static_load_sharing_factor,
                speeds.iter().map(|s| s.load_sharing_factor).fold(0.0, f64::max)
            ));
        }
    }
    t.push_str(&format!(
        "results in {} (planetary_meshes.csv, net_excitation.csv, modes.csv, summary.json)\n",
        opts.out.display()
    ));
    t
}

/// The `gearmesh check` report of a set: teeth, kinematics, the assembly check and the phases.
pub fn check_text(set: &PlanetarySet) -> String {
    let (zs, zp, zr) = set.teeth();
    let h = set.header();
    let n = set.planets();
    let angles: Vec<String> = h
        .angles
        .iter()
        .map(|a| format!("{:.4}°", a.to_degrees()))
        .collect();
    let mut t = format!(
        "planetary set: sun {zs}, planet {zp} (×{n}), ring {zr} (internal); carrier radius {:.4} mm; {} fixed, ratio {:.6}{}\n",
        set.carrier_radius() * 1e3,
        h.fixed.name(),
        set.ratio(),
        set.mesh_frequency_hz().map_or(String::new(), |f| format!(", mesh frequency {f:.4} Hz")),
    );
    t.push_str(&format!(
        "planets at {} ({})\n",
        angles.join(", "),
        if h.angles_given {
            "given"
        } else {
            "equally spaced"
        }
    ));
    t.push_str(&format!(
        "assembly: (z_s + z_r)·ψ_n/360° integer for every planet: ok ((z_s + z_r)/N = {}/{n} = {})\n",
        zs + zr,
        gearmesh::problems::shown(f64::from(zs + zr) / n as f64)
    ));
    let in_phase = if !h.angles_given && zs % n as u32 == 0 {
        "in phase (z_s/N integer)"
    } else {
        "sequentially phased"
    };
    t.push_str(&format!(
        "sun–planet meshes {in_phase}; sun–ring phase (pitch points, Parker & Lin 2004) {:.6} mesh cycles, of the engine cycles γ_rs = {:.6}\n",
        set.phases().sun_ring_pitch,
        set.phases().sun_ring
    ));
    t.push_str("mesh phases (mesh cycles, lag behind sun-planet 1):\n");
    for (name, p) in set
        .mesh_names()
        .iter()
        .zip(set.phases().sun.iter().chain(&set.phases().ring))
    {
        t.push_str(&format!("  {name:<16} {p:.6}\n"));
    }
    t.push_str(&format!(
        "\n== sun–planet mesh (at T_s/N = {:.4} N·m on the sun)\n",
        set.torque_nm() / n as f64
    ));
    t.push_str(&mesh_line(set.sun_planet()));
    t.push_str("== planet–ring mesh\n");
    t.push_str(&mesh_line(set.planet_ring()));
    if let Some(d) = set.dynamics() {
        let per_rev = set.mesh_cycles_per_input_revolution();
        let (lo, hi) = d
            .speeds_rpm
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &s| (a.min(s), b.max(s)));
        t.push_str(&format!(
            "== dynamics (docs/model.md §26.6): {} speed(s) {}–{} rpm of the input member, mesh frequency {:.4}–{:.4} Hz; damping ζ = {} (meshes), {} (supports); backlash {} µm; {} start\n",
            d.speeds_rpm.len(),
            crate::export::num(lo),
            crate::export::num(hi),
            lo * per_rev / 60.0,
            hi * per_rev / 60.0,
            crate::export::num(d.damping_ratio),
            crate::export::num(d.bearing_damping_ratio),
            gearmesh::problems::shown(d.backlash * 1e6),
            match d.start {
                gearmesh::dynamics::Start::Static => "static",
                gearmesh::dynamics::Start::Continuation => "continuation",
            }
        ));
    }
    t
}

fn mesh_line(a: &gearmesh::Analysis) -> String {
    let p = a.pair();
    format!(
        "  z = {}/{}, a = {:.4} mm, α_w = {:.4}°, ε_α = {:.4}\n",
        p.pinion.teeth,
        p.gear.teeth,
        p.center_distance * 1e3,
        p.working_pressure_angle.to_degrees(),
        p.contact_ratio
    )
}

/// The `gearmesh check --format json` report of a set.
pub fn check_json(set: &PlanetarySet) -> serde_json::Value {
    let (zs, zp, zr) = set.teeth();
    let phases: Vec<_> = set
        .mesh_names()
        .iter()
        .zip(set.phases().sun.iter().chain(&set.phases().ring))
        .map(|(m, p)| serde_json::json!({"mesh": m, "phase_mesh_cycles": p}))
        .collect();
    serde_json::json!({
        "planetary": {
            "planets": set.planets(),
            "sun_teeth": zs, "planet_teeth": zp, "ring_teeth": zr,
            "carrier_radius_mm": set.carrier_radius() * 1e3,
            "fixed": set.header().fixed.name(),
            "ratio": set.ratio(),
            "mesh_frequency_hz": set.mesh_frequency_hz(),
            "assembly": "ok",
            "mesh_phases": phases,
            "sun_ring_pitch_phase_mesh_cycles": set.phases().sun_ring_pitch,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_set_run_writes_the_contract_files() {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/planetary.toml"
        ))
        .unwrap();
        let set = load_text(&text).unwrap_or_else(|e| panic!("{e}"));
        let tmp = tempfile::tempdir().unwrap();
        let mut opts = RunOptions::new(tmp.path().join("out"));
        opts.plots = false;
        let o = run_planetary(&set, &opts).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            o.files,
            [
                "load_sharing.csv",
                "modes.csv",
                "net_excitation.csv",
                "planet_loads.csv",
                "planetary_meshes.csv",
                "planetary_trace.csv",
                "summary.json"
            ]
        );
        let s: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(tmp.path().join("out/summary.json")).unwrap(),
        )
        .unwrap();
        let p = &s["planetary"];
        assert_eq!(p["mesh_phases"].as_array().unwrap().len(), 6);
        assert_eq!(p["mesh_phases"][4]["mesh"], "planet 2-ring");
        for m in p["mesh_phases"].as_array().unwrap() {
            let g = m["phase_mesh_cycles"].as_f64().unwrap();
            assert!((0.0..1.0).contains(&g));
        }
        assert!(p["load_sharing_factor"].as_f64().unwrap() > 1.0);
        let modes = p["modes"].as_array().unwrap();
        assert_eq!(
            modes
                .iter()
                .map(|m| m["multiplicity"].as_u64().unwrap())
                .sum::<u64>(),
            18
        );
        assert!(modes
            .iter()
            .all(|m| ["rotational", "translational", "planet"]
                .contains(&m["type"].as_str().unwrap())));
        let net = std::fs::read_to_string(tmp.path().join("out/net_excitation.csv")).unwrap();
        assert!(
            net.starts_with("member,direction,mesh_order,amplitude,"),
            "{net}"
        );
        assert_eq!(net.lines().count(), 1 + 9 * 10);
        assert!(net.lines().nth(1).unwrap().starts_with("sun,torque,1,"));
        // 2(3 + 1) sweeps of 180 positions = 1440: refused below that, nothing written.
        let mut small = RunOptions::new(tmp.path().join("small"));
        small.max_positions = 1439;
        let e = run_planetary(&set, &small).unwrap_err().to_string();
        assert!(e.contains("up to 1440 positions"), "{e}");
        assert!(!tmp.path().join("small").exists());
    }
}
