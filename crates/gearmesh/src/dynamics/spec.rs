//! The `[dynamics]` input table (what a user writes) and its validation into a
//! [`DynamicsConfig`] (SI, every invariant held).

use serde::{Deserialize, Serialize};

use super::iso::IsoDeviations;
use super::model::{disk_inertia, disk_mass, Bearings, DynamicModel, STEEL_DENSITY};
use super::{Settings, Start};
use crate::deviations::Deviations;
use crate::geometry::GearPair;
use crate::mesh_cycle::Sweep;
use crate::problems::{InputProblem, Range};

/// One speed or a list of speeds (rpm).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Speeds {
    /// A single speed.
    One(f64),
    /// A speed sweep.
    Many(Vec<f64>),
}

/// `[dynamics]`: the dynamic model and its run. Defaults are documented in `keys.rs`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicsSpec {
    /// Pinion speed (rpm), or a list (a speed sweep).
    pub speed_rpm: Option<Speeds>,
    /// Pinion polar inertia (kg·m²); default from the geometry.
    pub pinion_inertia_kg_m2: Option<f64>,
    /// Gear polar inertia (kg·m²); default from the geometry.
    pub gear_inertia_kg_m2: Option<f64>,
    /// Pinion mass (kg), bearing model only; default from the geometry.
    pub pinion_mass_kg: Option<f64>,
    /// Gear mass (kg), bearing model only; default from the geometry.
    pub gear_mass_kg: Option<f64>,
    /// Density of the default disks (kg/m³).
    #[serde(default = "default_density")]
    pub density_kg_m3: f64,
    /// Mesh damping ratio ζ.
    #[serde(default = "default_damping")]
    pub damping_ratio: f64,
    /// Normal backlash along the line of action (µm).
    #[serde(default = "default_backlash")]
    pub backlash_um: f64,
    /// Pinion revolutions recorded after the steady state.
    #[serde(default = "default_revolutions")]
    pub revolutions: f64,
    /// Most pinion revolutions spent settling.
    #[serde(default = "default_settling")]
    pub max_settling_revolutions: f64,
    /// Time steps per mesh cycle; default: the sweep's positions per cycle.
    pub steps_per_mesh_cycle: Option<i64>,
    /// Steady-state tolerance, a fraction of F/k_mean.
    #[serde(default = "default_tolerance")]
    pub steady_tolerance: f64,
    /// Bearing stiffness along the LOA (N/m): adds the translational DOFs.
    pub bearing_stiffness_n_per_m: Option<f64>,
    /// Bearing damping ratio.
    #[serde(default = "default_bearing_damping")]
    pub bearing_damping_ratio: f64,
    /// How each speed of a list starts: "static" | "continuation".
    #[serde(default)]
    pub start: Start,
    /// The speed whose time history and DTE spectrum are written (nearest listed speed).
    pub spectrum_speed_rpm: Option<f64>,
    /// Further speeds whose histories are written to `dynamics_histories.csv` (nearest listed).
    pub history_speeds_rpm: Option<Vec<f64>>,
    /// ISO 6336-1 K_v: effective base-pitch deviation f_pb,eff (µm).
    #[serde(default)]
    pub iso_pitch_deviation_um: f64,
    /// ISO 6336-1 K_v: effective profile form deviation f_fα,eff (µm).
    #[serde(default)]
    pub iso_profile_deviation_um: f64,
    /// ISO 6336-1 K_v: tip relief C_a (µm); default the larger tip-relief amplitude of the pair.
    pub iso_tip_relief_um: Option<f64>,
}

fn default_density() -> f64 {
    STEEL_DENSITY
}
fn default_damping() -> f64 {
    0.05
}
fn default_backlash() -> f64 {
    100.0
}
fn default_revolutions() -> f64 {
    1.0
}
fn default_settling() -> f64 {
    50.0
}
fn default_tolerance() -> f64 {
    1e-6
}
fn default_bearing_damping() -> f64 {
    0.02
}

/// Most speeds in one list.
pub const MAX_SPEEDS: usize = 2000;
/// Most speeds whose histories are kept (each up to `MAX_HISTORY` samples).
pub const MAX_HISTORY_SPEEDS: usize = 50;

/// A validated `[dynamics]`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DynamicsConfig {
    /// Speeds (rpm), in the order given.
    pub speeds_rpm: Vec<f64>,
    /// True when `speed_rpm` was a list.
    pub is_sweep: bool,
    /// The model (SI).
    pub model: DynamicModel,
    /// Whether the inertias came from the geometry.
    pub inertia_from_geometry: bool,
    /// Numerical settings.
    pub settings: Settings,
    /// How speeds start.
    pub start: Start,
    /// Index of the speed whose history is kept.
    pub history_index: usize,
    /// Indices of every speed whose history is kept (ascending; `history_index` among them).
    pub history_indices: Vec<usize>,
    /// True when `history_speeds_rpm` asked for histories (`dynamics_histories.csv`).
    pub histories_asked: bool,
    /// ISO 6336-1 K_v inputs.
    pub iso: IsoDeviations,
}

struct Check<'a>(&'a mut Vec<InputProblem>);

impl Check<'_> {
    /// `v` in `range` (the key's range in [`crate::keys::KEYS`]), else a problem quoting it.
    fn num(&mut self, key: &str, v: f64, range: Range, unit: &str) -> bool {
        let ok = range.contains(v);
        if !ok {
            self.0.push(InputProblem {
                key: format!("dynamics.{key}"),
                value: crate::problems::shown(v),
                message: format!("must be a finite number in {range} {unit}"),
                location: None,
            });
        }
        ok
    }
}

impl DynamicsSpec {
    /// Every problem of the table, each naming the key, the value and the valid range.
    pub fn problems(&self) -> Vec<InputProblem> {
        let mut out = Vec::new();
        let mut c = Check(&mut out);
        match &self.speed_rpm {
            None => c.0.push(InputProblem {
                key: "dynamics.speed_rpm".into(),
                value: String::new(),
                message: "is required with [dynamics] (pinion speed in rpm, or a list)".into(),
                location: None,
            }),
            Some(Speeds::One(s)) => {
                c.num(
                    "speed_rpm",
                    *s,
                    const { crate::keys::range("dynamics.speed_rpm") },
                    "rpm",
                );
            }
            Some(Speeds::Many(v)) => {
                if v.is_empty() || v.len() > MAX_SPEEDS {
                    c.0.push(InputProblem {
                        key: "dynamics.speed_rpm".into(),
                        value: format!("a list of {}", v.len()),
                        message: format!("a speed list needs 1 to {MAX_SPEEDS} speeds"),
                        location: None,
                    });
                }
                for (i, s) in v.iter().enumerate() {
                    c.num(
                        &format!("speed_rpm[{i}]"),
                        *s,
                        const { crate::keys::range("dynamics.speed_rpm") },
                        "rpm",
                    );
                }
            }
        }
        for (k, v, r) in [
            (
                "pinion_inertia_kg_m2",
                self.pinion_inertia_kg_m2,
                const { crate::keys::range("dynamics.pinion_inertia_kg_m2") },
            ),
            (
                "gear_inertia_kg_m2",
                self.gear_inertia_kg_m2,
                const { crate::keys::range("dynamics.gear_inertia_kg_m2") },
            ),
        ] {
            if let Some(v) = v {
                c.num(k, v, r, "kg·m²");
            }
        }
        for (k, v, r) in [
            (
                "pinion_mass_kg",
                self.pinion_mass_kg,
                const { crate::keys::range("dynamics.pinion_mass_kg") },
            ),
            (
                "gear_mass_kg",
                self.gear_mass_kg,
                const { crate::keys::range("dynamics.gear_mass_kg") },
            ),
        ] {
            if let Some(v) = v {
                c.num(k, v, r, "kg");
            }
        }
        c.num(
            "density_kg_m3",
            self.density_kg_m3,
            const { crate::keys::range("dynamics.density_kg_m3") },
            "kg/m³",
        );
        c.num(
            "damping_ratio",
            self.damping_ratio,
            const { crate::keys::range("dynamics.damping_ratio") },
            "",
        );
        c.num(
            "backlash_um",
            self.backlash_um,
            const { crate::keys::range("dynamics.backlash_um") },
            "µm",
        );
        c.num(
            "revolutions",
            self.revolutions,
            const { crate::keys::range("dynamics.revolutions") },
            "revolutions",
        );
        c.num(
            "max_settling_revolutions",
            self.max_settling_revolutions,
            const { crate::keys::range("dynamics.max_settling_revolutions") },
            "revolutions",
        );
        if let Some(s) = self.steps_per_mesh_cycle {
            c.num(
                "steps_per_mesh_cycle",
                s as f64,
                const { crate::keys::range("dynamics.steps_per_mesh_cycle") },
                "steps",
            );
        }
        c.num(
            "steady_tolerance",
            self.steady_tolerance,
            const { crate::keys::range("dynamics.steady_tolerance") },
            "",
        );
        if let Some(k) = self.bearing_stiffness_n_per_m {
            c.num(
                "bearing_stiffness_n_per_m",
                k,
                const { crate::keys::range("dynamics.bearing_stiffness_n_per_m") },
                "N/m",
            );
        }
        c.num(
            "bearing_damping_ratio",
            self.bearing_damping_ratio,
            const { crate::keys::range("dynamics.bearing_damping_ratio") },
            "",
        );
        if let Some(s) = self.spectrum_speed_rpm {
            c.num(
                "spectrum_speed_rpm",
                s,
                const { crate::keys::range("dynamics.spectrum_speed_rpm") },
                "rpm",
            );
        }
        if let Some(list) = &self.history_speeds_rpm {
            if list.is_empty() || list.len() > MAX_HISTORY_SPEEDS {
                c.0.push(InputProblem {
                    key: "dynamics.history_speeds_rpm".into(),
                    value: format!("{} speeds", list.len()),
                    message: format!("a history list needs 1 to {MAX_HISTORY_SPEEDS} speeds"),
                    location: None,
                });
            }
            for (i, &s) in list.iter().enumerate() {
                c.num(
                    &format!("history_speeds_rpm[{i}]"),
                    s,
                    const { crate::keys::range("dynamics.history_speeds_rpm") },
                    "rpm",
                );
            }
        }
        c.num(
            "iso_pitch_deviation_um",
            self.iso_pitch_deviation_um,
            const { crate::keys::range("dynamics.iso_pitch_deviation_um") },
            "µm",
        );
        c.num(
            "iso_profile_deviation_um",
            self.iso_profile_deviation_um,
            const { crate::keys::range("dynamics.iso_profile_deviation_um") },
            "µm",
        );
        if let Some(v) = self.iso_tip_relief_um {
            c.num(
                "iso_tip_relief_um",
                v,
                const { crate::keys::range("dynamics.iso_tip_relief_um") },
                "µm",
            );
        }
        out
    }

    /// Validates the table against a validated analysis (defaults from its geometry): the fixed
    /// ranges of [`Self::problems`], then the physical rules of [`physical_problems`] (bearings
    /// that hold the gears in mesh, bodies no lighter than a thousandth of their steel disks, a
    /// bounded number of time steps).
    pub fn resolve(
        &self,
        analysis: &crate::Analysis,
    ) -> Result<DynamicsConfig, crate::problems::InputError> {
        let problems = self.problems();
        if !problems.is_empty() {
            return Err(crate::problems::InputError { problems });
        }
        let config = self.resolve_checked(analysis.pair(), analysis.deviations(), analysis.sweep());
        let problems = physical_problems(self, &config, analysis.pair(), analysis.torque());
        if !problems.is_empty() {
            return Err(crate::problems::InputError { problems });
        }
        Ok(config)
    }

    /// The configuration of a table whose fixed ranges hold, for the pair, deviations and sweep.
    fn resolve_checked(
        &self,
        pair: &GearPair,
        deviations: &Deviations,
        sweep: &Sweep,
    ) -> DynamicsConfig {
        let (speeds_rpm, is_sweep) = match &self.speed_rpm {
            Some(Speeds::One(s)) => (vec![*s], false),
            Some(Speeds::Many(v)) => (v.clone(), true),
            None => (Vec::new(), false),
        };
        let rho = self.density_kg_m3;
        let w = pair.face_width;
        let (p, g) = (&pair.pinion, &pair.gear);
        // The steel annulus of each gear: bore to pitch circle, or pitch circle to rim for a ring.
        let disk = |g: &crate::geometry::Gear| {
            let (inner, outer) = g.body_annulus();
            (
                disk_inertia(rho, outer, inner, w),
                disk_mass(rho, outer, inner, w),
            )
        };
        let (dp, dg) = (disk(p), disk(g));
        let j_p = self.pinion_inertia_kg_m2.unwrap_or(dp.0);
        let j_g = self.gear_inertia_kg_m2.unwrap_or(dg.0);
        let bearings = self.bearing_stiffness_n_per_m.map(|k| Bearings {
            stiffness: k,
            damping_ratio: self.bearing_damping_ratio,
            pinion_mass: self.pinion_mass_kg.unwrap_or(dp.1),
            gear_mass: self.gear_mass_kg.unwrap_or(dg.1),
        });
        let nearest = |s: f64| {
            speeds_rpm
                .iter()
                .enumerate()
                .min_by(|a, b| (a.1 - s).abs().total_cmp(&(b.1 - s).abs()))
                .map_or(0, |(i, _)| i)
        };
        let history_index = self.spectrum_speed_rpm.map_or(0, nearest);
        let mut history_indices: Vec<usize> = self
            .history_speeds_rpm
            .iter()
            .flatten()
            .map(|&s| nearest(s))
            .chain([history_index])
            .collect();
        history_indices.sort_unstable();
        history_indices.dedup();
        let d = deviations;
        let relief = [&d.pinion_relief, &d.gear_relief]
            .into_iter()
            .flatten()
            .map(|r| r.amplitude * 1e6)
            .fold(0.0, f64::max);
        DynamicsConfig {
            speeds_rpm,
            is_sweep,
            model: DynamicModel {
                pinion_inertia: j_p,
                gear_inertia: j_g,
                damping_ratio: self.damping_ratio,
                backlash: self.backlash_um * 1e-6,
                bearings,
            },
            inertia_from_geometry: self.pinion_inertia_kg_m2.is_none()
                || self.gear_inertia_kg_m2.is_none(),
            settings: Settings {
                steps_per_mesh_cycle: self
                    .steps_per_mesh_cycle
                    .map_or(sweep.positions_per_cycle, |s| s as usize),
                revolutions: self.revolutions,
                max_settling_revolutions: self.max_settling_revolutions,
                steady_tolerance: self.steady_tolerance,
            },
            start: self.start,
            history_index,
            history_indices,
            histories_asked: self.history_speeds_rpm.is_some(),
            iso: IsoDeviations {
                pitch_um: self.iso_pitch_deviation_um,
                profile_um: self.iso_profile_deviation_um,
                tip_relief_um: self.iso_tip_relief_um.unwrap_or(relief),
            },
        }
    }
}

/// Largest static deflection of a bearing under the mesh force, F/k_b, as a fraction of the
/// module: the tooth rule of `validation::guards` (`MAX_DEFLECTION_MODULE`, 0.2·m). A bearing
/// that gives way further moves the gears out of mesh, which the model (gears on their centres,
/// small translations) does not describe: the reported 1e-6 N/m gave a DTE of 90 m.
pub const MAX_BEARING_DEFLECTION_MODULE: f64 = crate::validation::guards::MAX_DEFLECTION_MODULE;

/// Smallest inertia or mass of a gear body as a fraction of its solid steel disk (bore to pitch
/// circle, [`disk_inertia`]): 1/1000. A polymer disk (ρ ≈ 1000 kg/m³) is 1/8 of the steel one and a
/// lightened web rarely below 1/3; a thousandth is no gear, and a mesh mode that fast makes the
/// time step vanish (the reported 1e-300 kg·m²).
pub const MIN_BODY_FRACTION: f64 = 1e-3;

/// Most time steps a dynamics run may take over all its speeds (counted at the least: settling
/// plus recorded revolutions × z_p × steps per mesh cycle): 10¹⁰, about half an hour of one core
/// at the measured 0.15–0.2 µs per step (BENCHMARKS.md).
pub const MAX_DYNAMICS_STEPS: f64 = 1e10;

/// Time per step for the estimate in the refusal (s; BENCHMARKS.md, torsional model).
const SECONDS_PER_STEP: f64 = 0.2e-6;

/// The physical rules on a resolved configuration under pinion torque `torque` (N·m).
pub fn physical_problems(
    spec: &DynamicsSpec,
    cfg: &DynamicsConfig,
    pair: &GearPair,
    torque: f64,
) -> Vec<InputProblem> {
    let mut out = Vec::new();
    let push = |out: &mut Vec<InputProblem>, key: &str, value: String, message: String| {
        out.push(InputProblem {
            key: format!("dynamics.{key}"),
            value,
            message,
            location: None,
        })
    };
    let m = pair.module;
    let force = pair.mesh_force(torque);
    if let Some(b) = &cfg.model.bearings {
        let k_min = force / (MAX_BEARING_DEFLECTION_MODULE * m);
        if b.stiffness < k_min {
            push(&mut out, "bearing_stiffness_n_per_m", crate::problems::shown(b.stiffness), format!(
                "lets each bearing deflect by F/k_b = {:.4e} µm under the mesh force F = {force:.1} N, more than {MAX_BEARING_DEFLECTION_MODULE}·m = {:.1} µm: the gears would leave the mesh; give at least {k_min:.3e} N/m (rolling bearings: 1e8–1e9 N/m)",
                force / b.stiffness * 1e6,
                MAX_BEARING_DEFLECTION_MODULE * m * 1e6
            ));
        }
    }
    let w = pair.face_width;
    for (name, g, inertia, mass) in [
        (
            "pinion",
            &pair.pinion,
            spec.pinion_inertia_kg_m2,
            spec.pinion_mass_kg,
        ),
        (
            "gear",
            &pair.gear,
            spec.gear_inertia_kg_m2,
            spec.gear_mass_kg,
        ),
    ] {
        let (inner, outer) = g.body_annulus();
        let (j_disk, m_disk) = (
            disk_inertia(STEEL_DENSITY, outer, inner, w),
            disk_mass(STEEL_DENSITY, outer, inner, w),
        );
        if let Some(j) = inertia.filter(|j| *j < MIN_BODY_FRACTION * j_disk) {
            push(&mut out, &format!("{name}_inertia_kg_m2"), crate::problems::shown(j), format!(
                "is below {MIN_BODY_FRACTION} × the solid steel disk of this gear (J = {j_disk:.4e} kg·m²): no gear body is that light (a polymer disk is about 1/8); check the value and its unit (kg·m²)"
            ));
        }
        if cfg.model.bearings.is_some() {
            if let Some(v) = mass.filter(|v| *v < MIN_BODY_FRACTION * m_disk) {
                push(&mut out, &format!("{name}_mass_kg"), crate::problems::shown(v), format!(
                    "is below {MIN_BODY_FRACTION} × the solid steel disk of this gear ({m_disk:.4e} kg): no gear body is that light; check the value and its unit (kg)"
                ));
            }
        }
    }
    let steps = cfg.speeds_rpm.len() as f64
        * (cfg.settings.max_settling_revolutions + cfg.settings.revolutions)
        * f64::from(pair.pinion.teeth)
        * cfg.settings.steps_per_mesh_cycle as f64;
    if steps > MAX_DYNAMICS_STEPS {
        push(&mut out, "max_settling_revolutions", format!("{}", cfg.settings.max_settling_revolutions), format!(
            "with {} speeds, {} recorded revolutions, z_p = {} and {} steps per mesh cycle the run may take {steps:.3e} time steps, about {:.1} h of one core, more than the {MAX_DYNAMICS_STEPS:e} steps gearmesh runs: reduce the speeds, max_settling_revolutions, revolutions or steps_per_mesh_cycle",
            cfg.speeds_rpm.len(),
            cfg.settings.revolutions,
            pair.pinion.teeth,
            cfg.settings.steps_per_mesh_cycle,
            steps * SECONDS_PER_STEP / 3600.0
        ));
    }
    out
}
