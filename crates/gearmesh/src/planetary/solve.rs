//! The quasi-static solve of a set (docs/model.md §26.3–26.5): the pair engine's driver over one
//! mesh cycle for each mesh at its own load, the planet load sharing, the phased net excitation
//! and the modes of the lumped model at the meshes' mean stiffnesses.

use std::collections::HashMap;

use super::dynamics::{SetDynamicsConfig, SetModel};
use super::excitation::{coefficients, net_excitation, NetHarmonic, PhasedMeshes, SetGeometry};
use super::modes::{LumpedSet, Mode};
use super::sharing::{Sharing, SharingModel};
use super::{Fixed, PlanetarySet};
use crate::deviations::PreparedDeviations;
use crate::dynamics::model::{disk_inertia, disk_mass, STEEL_DENSITY};
use crate::dynamics::DynamicsError;
use crate::mesh_cycle::{PositionError, SweepPoint};
use crate::model::PreparedPair;
use crate::Analysis;

/// Orders of the mesh frequency in the net excitation spectrum (clipped below half the
/// positions per cycle).
pub const NET_ORDERS: usize = 10;

/// The two kinds of mesh of a set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MeshKind {
    /// Sun (pinion) and planet (gear).
    SunPlanet,
    /// Planet (pinion) and ring (internal gear).
    PlanetRing,
}

/// One mesh of the set, solved over one mesh cycle at its planet's load.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeshResult {
    /// `sun-planet n` or `planet n-ring`.
    pub name: String,
    /// The kind.
    pub kind: MeshKind,
    /// The planet (1-based).
    pub planet: usize,
    /// Lag of this mesh's engine cycle behind sun–planet mesh 1's (mesh cycles, [0, 1)).
    pub phase_mesh_cycles: f64,
    /// Mesh force along the line of action (N).
    pub force_n: f64,
    /// K_mesh at each position of the mesh's own cycle (N/m).
    pub k_mesh: Vec<f64>,
    /// δ_LSTE at each position (m).
    pub lste: Vec<f64>,
    /// δ_NSTE at each position (m): the unloaded transmission error, the displacement
    /// excitation of the mesh spring in the set's dynamics.
    pub nste: Vec<f64>,
    /// Mean K_mesh (N/m).
    pub k_mean: f64,
}

impl MeshResult {
    /// Peak-to-peak of δ_LSTE (m).
    pub fn lste_peak_to_peak(&self) -> f64 {
        let max = self.lste.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = self.lste.iter().copied().fold(f64::INFINITY, f64::min);
        max - min
    }

    /// The value of `series` (one of this mesh's per-position series) at set time τ (mesh
    /// cycles of sun–planet mesh 1): the sample at the own-cycle position τ − γ, nearest-grid.
    pub fn at_set_time(series: &[f64], phase: f64, tau: f64) -> f64 {
        let n = series.len();
        let c = (tau - phase).rem_euclid(1.0);
        series[((c * n as f64).round() as usize) % n.max(1)]
    }
}

/// Everything a set's run gives.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SetResult {
    /// The 2N meshes: sun–planet 1 … N, then planet 1 … N–ring.
    pub meshes: Vec<MeshResult>,
    /// The planet loads and K_γ.
    pub sharing: Sharing,
    /// Mean K_mesh (N/m) of the sun–planet and planet–ring meshes at the equal share: the
    /// springs of the load sharing and of the modes.
    pub nominal_k: [f64; 2],
    /// The net excitation spectrum on sun, ring and carrier.
    pub net: Vec<NetHarmonic>,
    /// The lumped model.
    pub lumped: LumpedSet,
    /// Its modes.
    pub modes: Vec<Mode>,
    /// Notes: planets whose path opened.
    pub warnings: Vec<String>,
    /// The sun–planet and planet–ring [`Curves`] at the equal share: the mesh springs of a
    /// planet whose path opened, in the set's dynamics (a mesh that can close again).
    #[serde(skip)]
    pub nominal_curves: [Curves; 2],
}

/// K_mesh, δ_LSTE and δ_NSTE over one mesh cycle of a pair.
pub type Curves = [Vec<f64>; 3];

/// The [`Curves`] of a pair at `force` (N), by the engine's driver.
fn curve(
    a: &Analysis,
    prep: &PreparedPair,
    dev: &PreparedDeviations,
    force: f64,
) -> Result<Curves, PositionError> {
    let n = a.sweep().positions_per_cycle;
    let (mut k, mut e, mut u) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    let sweep = crate::mesh_cycle::Sweep::cycles(n, 1);
    crate::driver::SweepDriver::over(
        a,
        std::borrow::Cow::Borrowed(prep),
        std::borrow::Cow::Borrowed(dev),
        force,
        sweep,
    )
    .parallel(true)
    .run(&mut |p: &SweepPoint| {
        k.push(p.result.k_mesh);
        e.push(p.result.lste);
        u.push(p.result.nste);
    })?;
    Ok([k, e, u])
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// One pair prepared once, its curves cached by force.
struct Pair<'a> {
    analysis: &'a Analysis,
    prepared: PreparedPair,
    deviations: PreparedDeviations,
    cache: HashMap<u64, Curves>,
}

impl<'a> Pair<'a> {
    fn new(analysis: &'a Analysis) -> Self {
        Self {
            analysis,
            prepared: analysis.prepare(),
            deviations: PreparedDeviations::new(analysis.pair(), analysis.deviations()),
            cache: HashMap::new(),
        }
    }

    fn at(&mut self, force: f64) -> Result<Curves, PositionError> {
        if let Some(c) = self.cache.get(&force.to_bits()) {
            return Ok(c.clone());
        }
        let c = curve(self.analysis, &self.prepared, &self.deviations, force)?;
        self.cache.insert(force.to_bits(), c.clone());
        Ok(c)
    }
}

impl PlanetarySet {
    /// The load-sharing model at mean mesh stiffnesses `k` (sun, ring; N/m).
    pub fn sharing_model(&self, k: [f64; 2]) -> SharingModel {
        let h = &self.header;
        SharingModel {
            k_sun: k[0],
            k_ring: k[1],
            alpha_sun: self.sun_planet.pair().working_pressure_angle,
            alpha_ring: self.planet_ring.pair().working_pressure_angle,
            angles: h.angles.clone(),
            tangential: h.pin_tangential.clone(),
            radial: h.pin_radial.clone(),
            floating_sun: h.floating_sun,
        }
    }

    /// K_γ against planet 1's tangential pin error (the other planets as given): one value per
    /// error in `errors_m` (m), for a fixed and a floating sun, at mean mesh stiffnesses `k`.
    pub fn sharing_curve(&self, k: [f64; 2], errors_m: &[f64]) -> Vec<[f64; 2]> {
        let total = self.sun_planet.force() * self.planets() as f64;
        errors_m
            .iter()
            .map(|&e| {
                let mut m = self.sharing_model(k);
                m.tangential[0] = e;
                m.floating_sun = false;
                let fixed = m.solve(total).factor;
                m.floating_sun = true;
                [fixed, m.solve(total).factor]
            })
            .collect()
    }

    /// The geometry of the net excitation sums.
    pub fn set_geometry(&self) -> SetGeometry {
        let (sp, pr) = (self.sun_planet.pair(), self.planet_ring.pair());
        SetGeometry {
            angles: self.header.angles.clone(),
            alpha_sun: sp.working_pressure_angle,
            alpha_ring: pr.working_pressure_angle,
            sun_base_radius: sp.pinion.base_radius,
            ring_base_radius: pr.gear.base_radius,
            carrier_radius: sp.center_distance,
        }
    }

    /// The lumped model of Lin & Parker (1999) with mesh springs `k` (sun, ring; N/m): steel
    /// disks for sun and planet (bore to pitch circle) and the ring (pitch circle to rim), the
    /// carrier as given or a steel disk of radius a and the face width.
    pub fn lumped(&self, k: [f64; 2]) -> LumpedSet {
        let h = &self.header;
        let (sp, pr) = (self.sun_planet.pair(), self.planet_ring.pair());
        let w = sp.face_width;
        let body = |g: &crate::geometry::Gear| {
            let (i, o) = g.body_annulus();
            (
                disk_mass(STEEL_DENSITY, o, i, w),
                disk_inertia(STEEL_DENSITY, o, i, w) / (g.base_radius * g.base_radius),
            )
        };
        let (sun, planet, ring) = (body(&sp.pinion), body(&sp.gear), body(&pr.gear));
        let a = sp.center_distance;
        let carrier_mass = h
            .carrier_mass
            .unwrap_or_else(|| disk_mass(STEEL_DENSITY, a, 0.0, w));
        let carrier_inertia = h
            .carrier_inertia
            .unwrap_or_else(|| disk_inertia(STEEL_DENSITY, a, 0.0, w));
        let kb = h.bearing_stiffness;
        let mut k_torsion = [0.0; 3];
        k_torsion[match h.fixed {
            Fixed::Carrier => 0,
            Fixed::Ring => 1,
            Fixed::Sun => 2,
        }] = h.fixed_torsional_stiffness;
        LumpedSet {
            angles: h.angles.clone(),
            alpha_sun: sp.working_pressure_angle,
            alpha_ring: pr.working_pressure_angle,
            k_sun_mesh: k[0],
            k_ring_mesh: k[1],
            k_planet_bearing: h.planet_bearing_stiffness,
            k_bearing: [kb, kb, if h.floating_sun { 0.0 } else { kb }],
            k_torsion,
            mass: [carrier_mass, ring.0, sun.0, planet.0],
            inertia_mass: [carrier_inertia / (a * a), ring.1, sun.1, planet.1],
        }
    }

    /// Solves the set: the meshes at the equal share for their mean stiffnesses, the load
    /// sharing with those, each mesh again at its planet's load, the phased net excitation and
    /// the modes. A position the engine cannot solve stops the run with its error.
    pub fn solve(&self) -> Result<SetResult, PositionError> {
        let mut pairs = [Pair::new(&self.sun_planet), Pair::new(&self.planet_ring)];
        let nominal = self.sun_planet.force();
        let nominal_k = [
            mean(&pairs[0].at(nominal)?[0]),
            mean(&pairs[1].at(nominal)?[0]),
        ];
        let sharing = self
            .sharing_model(nominal_k)
            .solve(nominal * self.planets() as f64);
        let mut meshes = Vec::with_capacity(2 * self.planets());
        let mut warnings = Vec::new();
        for (kind, pair, phases) in [
            (MeshKind::SunPlanet, 0, &self.phases.sun),
            (MeshKind::PlanetRing, 1, &self.phases.ring),
        ] {
            for (i, &f) in sharing.loads.iter().enumerate() {
                let name = match kind {
                    MeshKind::SunPlanet => format!("sun-planet {}", i + 1),
                    MeshKind::PlanetRing => format!("planet {}-ring", i + 1),
                };
                let [k_mesh, lste, nste] = if f > 0.0 {
                    pairs[pair].at(f)?
                } else {
                    if pair == 0 {
                        warnings.push(format!("planet {}: its pin error opens its load path, it carries no load (K_mesh and TE of its meshes set to 0)", i + 1));
                    }
                    let n = self.sun_planet.sweep().positions_per_cycle;
                    [vec![0.0; n], vec![0.0; n], vec![0.0; n]]
                };
                meshes.push(MeshResult {
                    name,
                    kind,
                    planet: i + 1,
                    phase_mesh_cycles: phases[i],
                    force_n: f,
                    k_mean: mean(&k_mesh),
                    k_mesh,
                    lste,
                    nste,
                });
            }
        }
        let net = self.net(&meshes);
        let lumped = self.lumped(nominal_k);
        let modes = lumped.modes();
        let nominal_curves = [pairs[0].at(nominal)?, pairs[1].at(nominal)?];
        Ok(SetResult {
            nominal_curves,
            meshes,
            sharing,
            nominal_k,
            net,
            lumped,
            modes,
            warnings,
        })
    }

    /// The set's dynamic model (docs/model.md §26.6) for a solved set `r`: the planet loads of
    /// the lumped model itself (its static solution with every mesh at the equal share's curves:
    /// compliant pins and bearings share a pin error differently from the rigid-pin §26.3), then
    /// each mesh's curves at its planet's load (the equal share's for a planet that carries none).
    pub fn dynamic_model(
        &self,
        r: &SetResult,
        cfg: &SetDynamicsConfig,
    ) -> Result<SetModel, DynamicsError> {
        let curves = |m: &MeshResult| match m.kind {
            MeshKind::SunPlanet => &r.nominal_curves[0],
            MeshKind::PlanetRing => &r.nominal_curves[1],
        };
        let mut at = r.clone();
        for m in &mut at.meshes {
            let [k, l, u] = curves(m).clone();
            (m.k_mesh, m.lste, m.nste, m.force_n) = (k, l, u, self.sun_planet.force());
        }
        let loads = SetModel::new(self, &at, cfg)?.static_loads();
        let mut pairs = [Pair::new(&self.sun_planet), Pair::new(&self.planet_ring)];
        for (m, &f) in at.meshes.iter_mut().zip(&loads) {
            m.force_n = f;
            if f > 0.0 {
                let pair = &mut pairs[usize::from(m.kind == MeshKind::PlanetRing)];
                let [k, l, u] = pair
                    .at(f)
                    .map_err(|e| DynamicsError::Excitation(format!("{}: {e}", m.name)))?;
                (m.k_mesh, m.lste, m.nste) = (k, l, u);
            }
        }
        SetModel::new(self, &at, cfg)
    }

    /// The phased net excitation of solved meshes: f = k̄ (δ_LSTE − mean) per mesh.
    fn net(&self, meshes: &[MeshResult]) -> Vec<NetHarmonic> {
        let harm = |m: &MeshResult| {
            let e = mean(&m.lste);
            let f: Vec<f64> = m.lste.iter().map(|x| m.k_mean * (x - e)).collect();
            coefficients(&f, NET_ORDERS)
        };
        let n = self.planets();
        let sun: Vec<_> = meshes[..n].iter().map(harm).collect();
        let ring: Vec<_> = meshes[n..].iter().map(harm).collect();
        net_excitation(
            &self.set_geometry(),
            &PhasedMeshes {
                sun: &sun,
                ring: &ring,
                sun_lag: &self.phases.sun,
                ring_lag: &self.phases.ring,
            },
        )
    }
}
