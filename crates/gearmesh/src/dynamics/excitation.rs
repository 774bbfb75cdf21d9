//! The sampled periodic excitation a dynamic run consumes: K_mesh(θ), NSTE(θ) and LSTE(θ) on a
//! uniform grid of the pinion angle over one period (a mesh cycle today; a revolution or a
//! hunting period when the sweep spans one), with the static mesh force and the base radii.

use std::f64::consts::PI;

use super::DynamicsError;
use crate::geometry::GearPair;
use crate::RunResult;

/// A periodic mesh excitation sampled on θ_j = j·P/n, j = 0 … n − 1 (pinion angle, rad, from the
/// start of the span), linearly interpolated and repeated with period P.
///
/// Linear interpolation is the excitation's definition: a jump of K_mesh where a pair enters or
/// leaves contact becomes a ramp over one sample (raise `sweep.positions_per_cycle` for sharper
/// edges). NSTE is the displacement excitation of the mesh spring; LSTE = NSTE + F/K_mesh is kept
/// as the quasi-static reference.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    period_angle: f64,
    k_mesh: Vec<f64>,
    nste: Vec<f64>,
    lste: Vec<f64>,
    force: f64,
    base_radius_pinion: f64,
    base_radius_gear: f64,
    pinion_teeth: u32,
}

/// The excitation at one angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExcitationPoint {
    /// K_mesh (N/m).
    pub k: f64,
    /// dK_mesh/dθ (N/m per rad).
    pub dk: f64,
    /// NSTE e (m).
    pub e: f64,
    /// de/dθ (m per rad).
    pub de: f64,
    /// LSTE (m).
    pub lste: f64,
}

impl Excitation {
    /// An excitation from samples (SI: N/m, m, N, m); every sample must be finite, K_mesh > 0,
    /// the force > 0, at least 4 samples, the period and the radii > 0.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        period_angle: f64,
        k_mesh: Vec<f64>,
        nste: Vec<f64>,
        lste: Vec<f64>,
        force: f64,
        base_radius_pinion: f64,
        base_radius_gear: f64,
        pinion_teeth: u32,
    ) -> Result<Self, DynamicsError> {
        let bad = |m: String| Err(DynamicsError::Excitation(m));
        let n = k_mesh.len();
        if n < 4 || nste.len() != n || lste.len() != n {
            return bad(format!(
                "need at least 4 samples of K_mesh, NSTE and LSTE of equal length (got {}, {}, {})",
                n,
                nste.len(),
                lste.len()
            ));
        }
        if !(period_angle.is_finite() && period_angle > 0.0) {
            return bad(format!("period angle {period_angle} rad must be > 0"));
        }
        if let Some(j) = k_mesh.iter().position(|k| !(k.is_finite() && *k > 0.0)) {
            return bad(format!(
                "K_mesh sample {j} = {} N/m must be finite and > 0",
                k_mesh[j]
            ));
        }
        if nste.iter().chain(&lste).any(|v| !v.is_finite()) {
            return bad("NSTE and LSTE samples must be finite".into());
        }
        if !(force.is_finite() && force > 0.0) {
            return bad(format!("static mesh force {force} N must be > 0"));
        }
        if !(base_radius_pinion > 0.0 && base_radius_gear > 0.0) || pinion_teeth == 0 {
            return bad("base radii and the pinion tooth count must be > 0".into());
        }
        Ok(Self {
            period_angle,
            k_mesh,
            nste,
            lste,
            force,
            base_radius_pinion,
            base_radius_gear,
            pinion_teeth,
        })
    }

    /// The adapter from a finished sweep: the positions' θ (uniform, from the start of the span),
    /// K_mesh, NSTE and LSTE, the force F = T0/R_bp and the base radii of `pair`. The period is
    /// the span n·Δθ (one mesh cycle for `sweep.cycles = 1`; longer spans work unchanged).
    pub fn from_run(pair: &GearPair, force: f64, run: &RunResult) -> Result<Self, DynamicsError> {
        let pts = &run.points;
        let theta: Vec<f64> = pts.iter().map(|p| p.theta).collect();
        Self::from_series(
            pair,
            force,
            &theta,
            pts.iter().map(|p| p.result.k_mesh).collect(),
            pts.iter().map(|p| p.result.nste).collect(),
            pts.iter().map(|p| p.result.lste).collect(),
        )
    }

    /// The adapter from a sweep's series, collected while it streamed past (the same as
    /// [`Excitation::from_run`] without keeping every position): θ (uniform, from the start of
    /// the span), K_mesh (N/m), NSTE and LSTE (m) of every position.
    pub fn from_series(
        pair: &GearPair,
        force: f64,
        theta: &[f64],
        k_mesh: Vec<f64>,
        nste: Vec<f64>,
        lste: Vec<f64>,
    ) -> Result<Self, DynamicsError> {
        if theta.len() < 4 {
            return Err(DynamicsError::Excitation(format!(
                "the sweep has {} positions; the dynamics need at least 4",
                theta.len()
            )));
        }
        let t0 = theta[0];
        let dtheta = theta[1] - t0;
        let uniform = theta.iter().enumerate().all(|(i, t)| {
            (t - t0 - i as f64 * dtheta).abs() <= 1e-9 * dtheta.abs() * (i as f64 + 1.0)
        });
        if dtheta.is_nan() || dtheta <= 0.0 || !uniform {
            return Err(DynamicsError::Excitation(
                "the sweep's positions are not on a uniform angle grid".into(),
            ));
        }
        Self::new(
            theta.len() as f64 * dtheta,
            k_mesh,
            nste,
            lste,
            force,
            pair.pinion.base_radius,
            pair.gear.base_radius,
            pair.pinion.teeth,
        )
    }

    /// Period P of the excitation in pinion angle (rad).
    pub fn period_angle(&self) -> f64 {
        self.period_angle
    }

    /// Number of samples n over a period.
    pub fn samples(&self) -> usize {
        self.k_mesh.len()
    }

    /// Mesh cycles per period, P/(2π/z_p).
    pub fn mesh_cycles_per_period(&self) -> f64 {
        self.period_angle * f64::from(self.pinion_teeth) / (2.0 * PI)
    }

    /// Samples per mesh cycle, n/(P/(2π/z_p)).
    pub fn samples_per_mesh_cycle(&self) -> f64 {
        self.samples() as f64 / self.mesh_cycles_per_period()
    }

    /// Static mesh force F = T0/R_bp (N).
    pub fn force(&self) -> f64 {
        self.force
    }

    /// Pinion base radius R_bp (m).
    pub fn base_radius_pinion(&self) -> f64 {
        self.base_radius_pinion
    }

    /// Gear base radius R_bg (m).
    pub fn base_radius_gear(&self) -> f64 {
        self.base_radius_gear
    }

    /// Pinion teeth z_p.
    pub fn pinion_teeth(&self) -> u32 {
        self.pinion_teeth
    }

    /// Gear teeth z_g = z_p R_bg/R_bp (both gears share the base pitch 2π R_b/z).
    pub fn gear_teeth(&self) -> u32 {
        (f64::from(self.pinion_teeth) * self.base_radius_gear / self.base_radius_pinion).round()
            as u32
    }

    /// Mean K_mesh over the samples (N/m).
    pub fn k_mean(&self) -> f64 {
        self.k_mesh.iter().sum::<f64>() / self.samples() as f64
    }

    /// The K_mesh samples (N/m).
    pub fn k_mesh(&self) -> &[f64] {
        &self.k_mesh
    }

    /// The NSTE samples (m).
    pub fn nste(&self) -> &[f64] {
        &self.nste
    }

    /// The LSTE samples (m).
    pub fn lste(&self) -> &[f64] {
        &self.lste
    }

    /// Periodic linear interpolation at pinion angle θ (rad, any real).
    pub fn at(&self, theta: f64) -> ExcitationPoint {
        let n = self.samples();
        let u = (theta / self.period_angle).rem_euclid(1.0) * n as f64;
        let j = (u.floor() as usize).min(n - 1);
        let t = u - j as f64;
        let j1 = (j + 1) % n;
        let step = self.period_angle / n as f64;
        let lin = |v: &[f64]| v[j] + t * (v[j1] - v[j]);
        ExcitationPoint {
            k: lin(&self.k_mesh),
            dk: (self.k_mesh[j1] - self.k_mesh[j]) / step,
            e: lin(&self.nste),
            de: (self.nste[j1] - self.nste[j]) / step,
            lste: lin(&self.lste),
        }
    }
}
