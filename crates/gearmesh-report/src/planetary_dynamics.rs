//! The outputs of a set's dynamics (`[dynamics]` in a set file, docs/input.md §8.3,
//! docs/model.md §26.6), written by [`crate::planetary::run_planetary`]:
//!
//! | file | rows |
//! |---|---|
//! | `planetary_dynamics.csv` | one per speed: mesh frequency, dynamic factor, dynamic and static load sharing, contact loss, steady state |
//! | `planetary_dynamic_meshes.csv` | one per speed and mesh: static, mean, largest and smallest force, dynamic factor, contact loss |
//! | `planetary_dynamic_spectra.csv` | one per speed, member (sun, ring, carrier), direction (x, y, torque) and mesh order: the support force's amplitude |
//!
//! with `planetary.dynamics` in `summary.json` and the figure `fig_p4_dynamics`.

use gearmesh::planetary::dynamics::{SetSpeedResult, ORDERS};
use gearmesh::planetary::{PlanetarySet, SetResult};

use crate::export::num;
use crate::table::{Chunk, Column, Columns, Rows};
use crate::Failure;

/// Most time steps a set's dynamics may take (counted at the least, [`gearmesh::planetary::dynamics::SetModel::least_steps`]):
/// 5·10⁸, about a quarter of an hour of one core at the measured ≈ 1.8 µs per step of a
/// three-planet set (BENCHMARKS.md; more planets cost more per step).
pub const MAX_SET_STEPS: f64 = 5e8;

/// Runs the set's `[dynamics]`, if it has one: refused before any step when it would take more
/// than [`MAX_SET_STEPS`]; every speed's steady response otherwise.
pub fn run_dynamics(
    set: &PlanetarySet,
    r: &SetResult,
) -> Result<Option<Vec<SetSpeedResult>>, Failure> {
    let Some(cfg) = set.dynamics() else {
        return Ok(None);
    };
    let model = set
        .dynamic_model(r, cfg)
        .map_err(|e| Failure::Other(anyhow::anyhow!("the set's dynamic model: {e}")))?;
    let steps = model.least_steps(cfg);
    let slowest = cfg.speeds_rpm.iter().copied().fold(f64::INFINITY, f64::min);
    let per_cycle = model.steps_per_mesh_cycle(cfg, slowest);
    if per_cycle > gearmesh::dynamics::MAX_STEPS_PER_PERIOD {
        let least = slowest * per_cycle as f64 / gearmesh::dynamics::MAX_STEPS_PER_PERIOD as f64;
        return Err(Failure::input(
            "dynamics.speed_rpm",
            &num(slowest),
            format!(
                "needs {per_cycle} time steps per mesh cycle at {} rpm (at most {}: 32 per period of the set's highest mode, {:.0} Hz); the lowest speed allowed is {} rpm",
                num(slowest),
                gearmesh::dynamics::MAX_STEPS_PER_PERIOD,
                model.highest_frequency_hz(),
                num((least * 1.001).ceil())
            ),
        ));
    }
    if steps > MAX_SET_STEPS {
        return Err(Failure::input(
            "dynamics.speed_rpm",
            &num(slowest),
            format!(
                "the set's dynamics would take at least {steps:.3e} time steps (at most {MAX_SET_STEPS:e}): {} per mesh cycle at {} rpm, to hold 32 steps per period of its highest mode ({:.0} Hz); use fewer or higher speeds, or fewer dynamics.revolutions",
                per_cycle,
                num(slowest),
                model.highest_frequency_hz()
            ),
        ));
    }
    model
        .sweep(cfg)
        .map(Some)
        .map_err(|e| Failure::Other(anyhow::anyhow!("the set's dynamics: {e}")))
}

/// The warning of every speed that did not reach a steady state.
pub fn warnings(set: &PlanetarySet, speeds: &[SetSpeedResult]) -> Vec<String> {
    let cap = set.dynamics().map_or(0.0, |c| c.max_settling_revolutions);
    speeds
        .iter()
        .filter(|s| !s.steady)
        .map(|s| {
            format!(
                "set dynamics at {} rpm: no steady state within {} settling revolutions of the input member (dynamics.max_settling_revolutions); the recorded response may still be transient, quasi-periodic or chaotic (contact loss in {} of the meshes)",
                num(s.speed_rpm),
                num(cap),
                s.meshes.iter().filter(|m| m.contact_loss_fraction > 0.0).count()
            )
        })
        .collect()
}

/// Largest contact-loss fraction of a speed's meshes.
fn contact_loss(s: &SetSpeedResult) -> f64 {
    s.meshes
        .iter()
        .map(|m| m.contact_loss_fraction)
        .fold(0.0, f64::max)
}

/// `planetary_dynamics.csv`.
pub struct SpeedTable;

impl Columns for SpeedTable {
    fn columns(&self) -> Vec<Column> {
        vec![
            Column::float("speed_rpm"),
            Column::float("mesh_frequency_hz"),
            Column::float("dynamic_factor"),
            Column::float("load_sharing_factor_dynamic"),
            Column::float("load_sharing_factor_static"),
            Column::float("contact_loss_fraction"),
            Column::text("steady"),
            Column::float("response_periods"),
            Column::int("steps_per_mesh_cycle"),
        ]
    }
}

impl Rows<SetSpeedResult> for SpeedTable {
    fn rows(&self, s: &SetSpeedResult, chunk: &mut Chunk) {
        chunk
            .row()
            .float(s.speed_rpm)
            .float(s.mesh_frequency_hz)
            .float(s.dynamic_factor)
            .float(s.load_sharing_factor)
            .float(s.static_load_sharing_factor)
            .float(contact_loss(s))
            .text(if s.steady { "true" } else { "false" })
            .opt(s.response_periods.map(|p| p as f64))
            .int(s.steps_per_mesh_cycle as i64);
    }
}

/// `planetary_dynamic_meshes.csv`.
pub struct MeshTable;

impl Columns for MeshTable {
    fn columns(&self) -> Vec<Column> {
        vec![
            Column::float("speed_rpm"),
            Column::text("mesh"),
            Column::float("static_force_n"),
            Column::float("mean_force_n"),
            Column::float("max_force_n"),
            Column::float("min_force_n"),
            Column::float("dynamic_factor"),
            Column::float("contact_loss_fraction"),
        ]
    }
}

impl Rows<SetSpeedResult> for MeshTable {
    fn rows(&self, s: &SetSpeedResult, chunk: &mut Chunk) {
        for m in &s.meshes {
            chunk
                .row()
                .float(s.speed_rpm)
                .text(&m.name)
                .float(m.static_force_n)
                .float(m.mean_force_n)
                .float(m.max_force_n)
                .float(m.min_force_n)
                .float(m.dynamic_factor)
                .float(m.contact_loss_fraction);
        }
    }
}

/// `planetary_dynamic_spectra.csv`.
pub struct SpectrumTable;

impl Columns for SpectrumTable {
    fn columns(&self) -> Vec<Column> {
        vec![
            Column::float("speed_rpm"),
            Column::text("member"),
            Column::text("direction"),
            Column::int("mesh_order"),
            Column::float("frequency_hz"),
            Column::float("amplitude"),
            Column::text("unit"),
            Column::float("mean"),
            Column::float("rms"),
        ]
    }
}

impl Rows<SetSpeedResult> for SpectrumTable {
    fn rows(&self, s: &SetSpeedResult, chunk: &mut Chunk) {
        for c in &s.channels {
            let unit = if c.direction == "torque" { "N·m" } else { "N" };
            for (o, a) in c.amplitudes.iter().enumerate() {
                chunk
                    .row()
                    .float(s.speed_rpm)
                    .text(c.member)
                    .text(c.direction)
                    .int(o as i64 + 1)
                    .float(s.mesh_frequency_hz * (o + 1) as f64)
                    .float(*a)
                    .text(unit)
                    .float(c.mean)
                    .float(c.rms);
            }
        }
    }
}

/// `planetary.dynamics` of `summary.json`: the speeds, the largest dynamic factor and load
/// sharing factor with their speeds, the speeds with contact loss and those without a steady
/// state.
pub fn summary_json(speeds: &[SetSpeedResult]) -> serde_json::Value {
    let top = |f: &dyn Fn(&SetSpeedResult) -> f64| {
        speeds
            .iter()
            .max_by(|a, b| f(a).total_cmp(&f(b)))
            .map(|s| (f(s), s.speed_rpm))
    };
    let kv = top(&|s| s.dynamic_factor);
    let ls = top(&|s| s.load_sharing_factor);
    serde_json::json!({
        "speeds_rpm": speeds.iter().map(|s| s.speed_rpm).collect::<Vec<_>>(),
        "dynamic_factor_max": kv.map(|x| x.0),
        "speed_of_dynamic_factor_max_rpm": kv.map(|x| x.1),
        "load_sharing_factor_dynamic_max": ls.map(|x| x.0),
        "speed_of_load_sharing_factor_dynamic_max_rpm": ls.map(|x| x.1),
        "load_sharing_factor_static": speeds.first().map(|s| s.static_load_sharing_factor),
        "contact_loss_speeds_rpm": speeds.iter().filter(|s| contact_loss(s) > 0.0).map(|s| s.speed_rpm).collect::<Vec<_>>(),
        "unsteady_speeds_rpm": speeds.iter().filter(|s| !s.steady).map(|s| s.speed_rpm).collect::<Vec<_>>(),
        "mesh_orders": ORDERS,
    })
}
