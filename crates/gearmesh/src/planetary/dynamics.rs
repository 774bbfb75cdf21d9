//! The set's dynamics (docs/model.md §26.6): the rotational–translational lumped model of Lin &
//! Parker (1999) ([`super::modes`]) with every mesh spring time-varying, k_i(τ − γ_i), and
//! displaced by the mesh's unloaded transmission error e_i(τ − γ_i) at its own phase γ_i (Kahraman
//! 1994; Parker 2000), integrated in time over a speed range.
//!
//!   M q̈ + C q̇ + K_s q + Σ_i F_i b_i = f,
//!   F_i = σ_i [k_i (b_iᵀq − e_i + s_i) + c_i (b_iᵀq̇ − ė_i)]   (0 while separated, s_i = b on the
//!   back flank: the backlash law of Kahraman & Singh 1990 per mesh),
//!
//! K_s the supports (bearings, the fixed member's torsional spring, the planet pins with their
//! position errors as the springs' rest offsets), f the sun torque T_s/r_bs on u_s with the
//! balancing loads on the other central members (below), τ the time in mesh cycles. Mesh
//! damping c_i = 2ζ sqrt(k̄_i m_i), m_i the mesh's torsional equivalent mass (I/r_b² of its two
//! bodies in series); each support likewise with the bearing damping ratio and the mass it carries.
//!
//! Loads: with compressive mesh forces F on every mesh, equilibrium needs f = T_s/r_bs on u_s,
//! the same on u_r and −(T_s/r_bs)(cos α_s + cos α_r) on u_c (the pins' tangential reaction); the
//! fixed member's share is left to its torsional spring. The set keeps its rigid-body rotation
//! (a null vector φ of K_s + Σ k_i b_i b_iᵀ for every k_i > 0); f is orthogonal to it, and the
//! integration adds μ (Mφ)(Mφ)ᵀ to the stiffness (μ the lowest elastic eigenvalue) so that the
//! rigid mode is a still oscillator instead of a drift, without changing any elastic mode.
//!
//! Time integration: Newmark's average acceleration (unconditionally stable, second order) with
//! a constant step, at least [`STEPS_PER_NATURAL_PERIOD`] per period of the highest mode; a
//! contact-state change inside a step is located (linear interpolation of the mesh deflection)
//! and the step restarted there in the new state, as the pair's integrator does. Steady state by the Poincaré section at each mesh cycle, as for a
//! pair ([`crate::dynamics`]): the excitation of every mesh repeats each mesh cycle (the phases
//! only shift it), so the section compares states one to [`MAX_SUBHARMONIC`] cycles apart.

use std::f64::consts::PI;

use super::input::problem;
use super::modes::{LumpedSet, SupportKind};
use super::solve::{MeshKind, SetResult};
use super::{Fixed, PlanetarySet};
use crate::dynamics::model::viscous_damping;
use crate::dynamics::{
    ContactState, DynamicsError, Start, MAX_STEPS_PER_PERIOD, MAX_SUBHARMONIC,
    STEPS_PER_NATURAL_PERIOD,
};
use crate::numerics::dense::{solve_flat, Lu};
use crate::numerics::eigen::symmetric_eigen;
use crate::problems::InputProblem;

/// Mesh orders of the response spectra.
pub const ORDERS: usize = 10;
/// A subharmonic needs the one-cycle distance above this many tolerances.
pub const SUBHARMONIC_MARGIN: f64 = 100.0;
/// Most contact-state events located in one time step.
pub const MAX_EVENTS_PER_STEP: usize = 8;
/// An eigenvalue ω² below this fraction of the largest is a rigid-body motion.
pub const RIGID: f64 = super::modes::RIGID;

/// A validated `[dynamics]` of a set file (SI).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SetDynamicsConfig {
    /// Speeds of the input member (rpm): the sun, or the carrier when the sun is fixed.
    pub speeds_rpm: Vec<f64>,
    /// Mesh damping ratio ζ.
    pub damping_ratio: f64,
    /// Damping ratio of the supports (bearings, pins, torsional support).
    pub bearing_damping_ratio: f64,
    /// Normal backlash of every mesh (m).
    pub backlash: f64,
    /// Time steps per mesh cycle, at least.
    pub steps_per_mesh_cycle: usize,
    /// Input-member revolutions recorded after the steady state.
    pub revolutions: f64,
    /// Most input-member revolutions spent settling.
    pub max_settling_revolutions: f64,
    /// Steady when the cycle-to-cycle change is below this fraction of F/k̄.
    pub steady_tolerance: f64,
    /// How each speed starts.
    pub start: Start,
}

/// One mesh's response at one speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeshDynamics {
    /// `sun-planet n` or `planet n-ring`.
    pub name: String,
    /// Its static load in the dynamic model (N): [`SetModel::static_loads`].
    pub static_force_n: f64,
    /// Mean, largest and smallest dynamic mesh force over the record (N).
    pub mean_force_n: f64,
    /// See `mean_force_n`.
    pub max_force_n: f64,
    /// See `mean_force_n`.
    pub min_force_n: f64,
    /// Largest dynamic over quasi-static force (0 for an unloaded mesh).
    pub dynamic_factor: f64,
    /// Share of the record's time steps in which the drive flanks were apart.
    pub contact_loss_fraction: f64,
}

/// A force (or torque) a central member passes to its support.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ChannelResponse {
    /// `sun`, `ring` or `carrier`.
    pub member: &'static str,
    /// `x`, `y` (bearing force, N) or `torque` (the fixed member's reaction, N·m).
    pub direction: &'static str,
    /// Its mean over the record.
    pub mean: f64,
    /// RMS of its fluctuation about the mean.
    pub rms: f64,
    /// Amplitude of mesh orders 1 … [`ORDERS`].
    pub amplitudes: Vec<f64>,
}

/// The steady response of the set at one speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SetSpeedResult {
    /// Input-member speed (rpm).
    pub speed_rpm: f64,
    /// Mesh frequency (Hz).
    pub mesh_frequency_hz: f64,
    /// Time steps per mesh cycle used.
    pub steps_per_mesh_cycle: usize,
    /// Whether the Poincaré section repeated before the settling cap.
    pub steady: bool,
    /// The response's period in mesh cycles, when steady.
    pub response_periods: Option<usize>,
    /// Mesh cycles spent settling, and recorded.
    pub settling_mesh_cycles: usize,
    /// See `settling_mesh_cycles`.
    pub recorded_mesh_cycles: usize,
    /// Each mesh, in the set's order.
    pub meshes: Vec<MeshDynamics>,
    /// Largest `dynamic_factor` of the meshes.
    pub dynamic_factor: f64,
    /// Dynamic load sharing factor max_t,n N F_sn(t)/Σ_m F_sm(t) (Kahraman 1994).
    pub load_sharing_factor: f64,
    /// The static one of the same model, max_n F_sn/mean F_sn at the static loads.
    pub static_load_sharing_factor: f64,
    /// The support forces of sun, ring, carrier (x, y) and the fixed member's torque.
    pub channels: Vec<ChannelResponse>,
}

/// The state of the integration.
#[derive(Debug, Clone, PartialEq)]
pub struct SetState {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    contact: Vec<ContactState>,
}

impl SetState {
    /// The displacements q (m).
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// Newmark's predictors over a step h: v0 + h/2 a0 and q0 + h v0 + h²/4 a0.
    fn predicted(&self, h: f64) -> (Vec<f64>, Vec<f64>) {
        let vp = self.v.iter().zip(&self.a).map(|(v, a)| v + 0.5 * h * a);
        let qp = (self.q.iter().zip(&self.v).zip(&self.a))
            .map(|((q, v), a)| q + h * v + 0.25 * h * h * a);
        (vp.collect(), qp.collect())
    }
}

/// A mesh spring of the dynamic model.
#[derive(Debug, Clone, PartialEq)]
struct MeshSpring {
    name: String,
    b: [(usize, f64); 6],
    k: Vec<f64>,
    e: Vec<f64>,
    phase: f64,
    c: f64,
    static_force: f64,
}

impl MeshSpring {
    /// (k, e, de/dτ) at set time τ (mesh cycles): the own-cycle c = τ − γ, linear between the
    /// engine's positions and periodic.
    fn at(&self, tau: f64) -> (f64, f64, f64) {
        let n = self.k.len();
        let x = (tau - self.phase).rem_euclid(1.0) * n as f64;
        let j = (x.floor() as usize).min(n - 1);
        let (t, j1) = (x - j as f64, (j + 1) % n);
        let k = self.k[j] + t * (self.k[j1] - self.k[j]);
        let e = self.e[j] + t * (self.e[j1] - self.e[j]);
        (k, e, (self.e[j1] - self.e[j]) * n as f64)
    }

    fn dot(&self, x: &[f64]) -> f64 {
        self.b.iter().map(|&(i, bi)| bi * x[i]).sum()
    }
}

/// A support channel written out.
#[derive(Debug, Clone, PartialEq)]
struct Channel {
    member: &'static str,
    direction: &'static str,
    dof: usize,
    k: f64,
    c: f64,
    /// Force on u to torque (m): the member's radius; 1 for the bearing forces.
    radius: f64,
}

/// The dynamic model of a solved set.
#[derive(Debug, Clone, PartialEq)]
pub struct SetModel {
    dof: usize,
    planets: usize,
    mass: Vec<f64>,
    k_support: Vec<f64>,
    c_support: Vec<f64>,
    load: Vec<f64>,
    meshes: Vec<MeshSpring>,
    channels: Vec<Channel>,
    backlash: f64,
    scale: f64,
    omega_low: f64,
    highest_hz: f64,
    mesh_cycles_per_revolution: f64,
}

const MEMBERS: [&str; 3] = ["carrier", "ring", "sun"];

impl SetModel {
    /// The model of `set` solved as `r`, with `cfg`'s damping and backlash. Fails when the
    /// loads drive a free motion (a member neither held nor loaded in balance).
    pub fn new(
        set: &PlanetarySet,
        r: &SetResult,
        cfg: &SetDynamicsConfig,
    ) -> Result<Self, DynamicsError> {
        let lumped = &r.lumped;
        let n = lumped.dof();
        let mut m = Self {
            dof: n,
            planets: set.planets(),
            mass: lumped.mass_diagonal(),
            k_support: vec![0.0; n * n],
            c_support: vec![0.0; n * n],
            load: vec![0.0; n],
            meshes: mesh_springs(r, cfg.damping_ratio)?,
            channels: Vec::new(),
            backlash: cfg.backlash,
            scale: 1.0,
            omega_low: 1.0,
            highest_hz: 0.0,
            mesh_cycles_per_revolution: set.mesh_cycles_per_input_revolution(),
        };
        m.add_supports(set, lumped, cfg.bearing_damping_ratio);
        m.add_loads(set);
        m.regularise_rigid_modes()?;
        let sun = &m.meshes[0];
        m.scale = sun.static_force.max(f64::MIN_POSITIVE) / mean(&sun.k);
        Ok(m)
    }

    fn add_supports(&mut self, set: &PlanetarySet, lumped: &LumpedSet, ratio: f64) {
        let (n, h, g) = (self.dof, set.header(), set.set_geometry());
        let radii = [g.carrier_radius, g.ring_base_radius, g.sun_base_radius];
        let fixed = fixed_member(h.fixed);
        for s in lumped.supports() {
            let c = viscous_damping(ratio, s.k, s.mass);
            LumpedSet::spring(&mut self.k_support, n, s.k, &s.b);
            LumpedSet::spring(&mut self.c_support, n, c, &s.b);
            let rest = match s.kind {
                SupportKind::PinRadial => h.pin_radial[s.member - 3],
                SupportKind::PinTangential => h.pin_tangential[s.member - 3],
                _ => 0.0,
            };
            for &(i, bi) in &s.b {
                self.load[i] += s.k * rest * bi;
            }
            let direction = match s.kind {
                SupportKind::X => "x",
                SupportKind::Y => "y",
                SupportKind::Torsion if s.member == fixed => "torque",
                _ => continue,
            };
            self.channels.push(Channel {
                member: MEMBERS[s.member],
                direction,
                dof: s.b[0].0,
                k: s.k,
                c,
                radius: if direction == "torque" {
                    radii[s.member]
                } else {
                    1.0
                },
            });
        }
    }

    /// T_s/r_bs on u_s and u_r, −(T_s/r_bs)(cos α_s + cos α_r) on u_c, the fixed member's left
    /// to its spring.
    fn add_loads(&mut self, set: &PlanetarySet) {
        let g = set.set_geometry();
        let total = set.torque_nm() / g.sun_base_radius;
        let cos_sum = g.alpha_sun.cos() + g.alpha_ring.cos();
        let fixed = fixed_member(set.header().fixed);
        for (member, f) in [(2, total), (1, total), (0, -total * cos_sum)] {
            if member != fixed {
                self.load[3 * member + 2] += f;
            }
        }
    }

    /// The mean stiffness's eigenvalues; the rigid motions regularised (module doc).
    fn regularise_rigid_modes(&mut self) -> Result<(), DynamicsError> {
        let n = self.dof;
        let mut k = self.k_support.clone();
        for s in &self.meshes {
            LumpedSet::spring(&mut k, n, mean(&s.k), &s.b);
        }
        let sq: Vec<f64> = self.mass.iter().map(|m| m.sqrt()).collect();
        let a: Vec<f64> = (0..n * n).map(|x| k[x] / (sq[x / n] * sq[x % n])).collect();
        let (vals, vecs) = symmetric_eigen(&a, n);
        let top = vals.last().copied().unwrap_or(0.0).abs();
        let rigid = vals.iter().take_while(|&&v| v <= RIGID * top).count();
        let low = vals.get(rigid).copied().unwrap_or(top);
        self.omega_low = low.max(f64::MIN_POSITIVE).sqrt();
        self.highest_hz = top.sqrt() / (2.0 * PI);
        let norm = self.load.iter().map(|f| f * f).sum::<f64>().sqrt();
        for c in 0..rigid {
            // Mφ with φ = M^{-1/2} v, v the unit eigenvector.
            let m_phi: Vec<f64> = (0..n).map(|i| sq[i] * vecs[i * n + c]).collect();
            let phi: Vec<f64> = (0..n).map(|i| vecs[i * n + c] / sq[i]).collect();
            let phi_norm = phi.iter().map(|x| x * x).sum::<f64>().sqrt();
            let work: f64 = self.load.iter().zip(&phi).map(|(f, p)| f * p).sum();
            if work.abs() > 1e-9 * norm * phi_norm {
                return Err(DynamicsError::Excitation(
                    "the set's loads drive a free motion: a central member is neither held (planetary.fixed_torsional_stiffness_n_per_m > 0) nor borne (bearing_stiffness_n_per_m)".into(),
                ));
            }
            for i in 0..n {
                for j in 0..n {
                    self.k_support[i * n + j] += low * m_phi[i] * m_phi[j];
                }
            }
        }
        Ok(())
    }

    /// Highest natural frequency (Hz) of the model at the mean mesh stiffnesses.
    pub fn highest_frequency_hz(&self) -> f64 {
        self.highest_hz
    }

    /// The static mesh forces (N) of the model at the mean stiffnesses and mean NSTE of its
    /// meshes, K̄ q = f + Σ b_i k̄_i ē_i, F_i = k̄_i (b_iᵀq − ē_i): the planet loads with every
    /// compliance of the lumped model (pins, bearings, supports), in the meshes' order.
    pub fn static_loads(&self) -> Vec<f64> {
        let n = self.dof;
        let mut k = self.k_support.clone();
        let mut f = self.load.clone();
        for s in &self.meshes {
            let (kb, eb) = (mean(&s.k), mean(&s.e));
            LumpedSet::spring(&mut k, n, kb, &s.b);
            for &(i, bi) in &s.b {
                f[i] += bi * kb * eb;
            }
        }
        solve_flat(&mut k, &mut f, n);
        self.meshes
            .iter()
            .map(|s| mean(&s.k) * (s.dot(&f) - mean(&s.e)))
            .collect()
    }

    /// Mesh frequency (Hz) at input speed `speed_rpm`.
    pub fn mesh_frequency_hz(&self, speed_rpm: f64) -> f64 {
        self.mesh_cycles_per_revolution * speed_rpm / 60.0
    }

    /// Time steps per mesh cycle at `speed_rpm`: at least `cfg`'s, and
    /// [`STEPS_PER_NATURAL_PERIOD`] per period of the highest mode.
    pub fn steps_per_mesh_cycle(&self, cfg: &SetDynamicsConfig, speed_rpm: f64) -> usize {
        let fm = self.mesh_frequency_hz(speed_rpm);
        let modal = (STEPS_PER_NATURAL_PERIOD as f64 * self.highest_hz / fm).ceil();
        cfg.steps_per_mesh_cycle.max(modal.min(1e15) as usize)
    }

    /// Time steps a run of `cfg` takes at the least (each speed settling [`MAX_SUBHARMONIC`] + 1
    /// cycles and recording its revolutions).
    pub fn least_steps(&self, cfg: &SetDynamicsConfig) -> f64 {
        let record = (cfg.revolutions * self.mesh_cycles_per_revolution)
            .ceil()
            .max(1.0);
        cfg.speeds_rpm
            .iter()
            .map(|&s| {
                self.steps_per_mesh_cycle(cfg, s) as f64 * (record + MAX_SUBHARMONIC as f64 + 1.0)
            })
            .sum()
    }

    /// K, C and f of M q̈ + C q̇ + K q = f at set time τ with the contact states, f_m (Hz)
    /// turning de/dτ into ė.
    fn system(&self, w: &mut Work, tau: f64, fm: f64, contact: &[ContactState]) {
        w.k.copy_from_slice(&self.k_support);
        w.c.copy_from_slice(&self.c_support);
        w.f.copy_from_slice(&self.load);
        let n = self.dof;
        for (s, &state) in self.meshes.iter().zip(contact) {
            let shift = match state {
                ContactState::Drive => 0.0,
                ContactState::Back => self.backlash,
                ContactState::Separated => continue,
            };
            let (k, e, de) = s.at(tau);
            LumpedSet::spring(&mut w.k, n, k, &s.b);
            LumpedSet::spring(&mut w.c, n, s.c, &s.b);
            let rhs = k * (e - shift) + s.c * de * fm;
            for &(i, bi) in &s.b {
                w.f[i] += bi * rhs;
            }
        }
    }

    /// The contact state of every mesh at displacements q, time τ.
    fn contact_states(&self, q: &[f64], tau: f64) -> Vec<ContactState> {
        self.meshes
            .iter()
            .map(|s| ContactState::of(s.dot(q) - s.at(tau).1, self.backlash))
            .collect()
    }

    /// The static solution at τ = 0 (every mesh on its drive flanks).
    pub fn static_state(&self) -> SetState {
        let n = self.dof;
        let mut w = Work::new(n);
        let contact = vec![ContactState::Drive; self.meshes.len()];
        self.system(&mut w, 0.0, 0.0, &contact);
        let mut q = w.f.clone();
        solve_flat(&mut w.k, &mut q, n);
        SetState {
            q,
            v: vec![0.0; n],
            a: vec![0.0; n],
            contact,
        }
    }

    /// Mesh force F_i (N) of a state at τ.
    fn mesh_force(&self, i: usize, s: &SetState, tau: f64, fm: f64) -> f64 {
        let m = &self.meshes[i];
        let (k, e, de) = m.at(tau);
        let d = m.dot(&s.q) - e;
        let d_dot = m.dot(&s.v) - de * fm;
        match s.contact[i] {
            ContactState::Drive => k * d + m.c * d_dot,
            ContactState::Back => k * (d + self.backlash) + m.c * d_dot,
            ContactState::Separated => 0.0,
        }
    }

    /// The [`Woodbury`] split of the Newmark matrix at step `h` (None if A0 is singular).
    fn woodbury(&self, h: f64) -> Option<Woodbury> {
        let (n, m) = (self.dof, self.meshes.len());
        let mut a0: Vec<f64> = (0..n * n)
            .map(|x| 0.5 * h * self.c_support[x] + 0.25 * h * h * self.k_support[x])
            .collect();
        for i in 0..n {
            a0[i * n + i] += self.mass[i];
        }
        let lu = Lu::new(a0, n)?;
        let mut z = vec![0.0; m * n];
        for (i, s) in self.meshes.iter().enumerate() {
            let col = &mut z[i * n..(i + 1) * n];
            for &(j, bj) in &s.b {
                col[j] += bj;
            }
            lu.solve(col);
        }
        let g = (0..m * m)
            .map(|x| self.meshes[x / m].dot(&z[(x % m) * n..(x % m + 1) * n]))
            .collect();
        Some(Woodbury { h, lu, z, g })
    }

    /// [`Self::newmark`] through the [`Woodbury`] split of its step.
    #[allow(clippy::too_many_arguments)]
    fn newmark_split(
        &self,
        wb: &Woodbury,
        s: &SetState,
        contact: &[ContactState],
        tau1: f64,
        h: f64,
        fm: f64,
    ) -> SetState {
        let (n, m) = (self.dof, self.meshes.len());
        let (vp, qp) = s.predicted(h);
        // r = f − C vp − K qp, the meshes' terms from their vectors.
        let mut r = self.load.clone();
        for (i, ri) in r.iter_mut().enumerate() {
            let row = i * n..(i + 1) * n;
            let (kr, cr) = (&self.k_support[row.clone()], &self.c_support[row]);
            *ri -= (0..n).map(|j| cr[j] * vp[j] + kr[j] * qp[j]).sum::<f64>();
        }
        let mut d = vec![0.0; m];
        for (i, (sp, &state)) in self.meshes.iter().zip(contact).enumerate() {
            let shift = match state {
                ContactState::Drive => 0.0,
                ContactState::Back => self.backlash,
                ContactState::Separated => continue,
            };
            let (k, e, de) = sp.at(tau1);
            let g = k * (e - shift - sp.dot(&qp)) + sp.c * (de * fm - sp.dot(&vp));
            for &(j, bj) in &sp.b {
                r[j] += bj * g;
            }
            d[i] = 0.5 * h * sp.c + 0.25 * h * h * k;
        }
        wb.lu.solve(&mut r);
        let mut mat = vec![0.0; m * m];
        let mut x: Vec<f64> = (0..m).map(|i| d[i] * self.meshes[i].dot(&r)).collect();
        for i in 0..m {
            for j in 0..m {
                mat[i * m + j] = d[i] * wb.g[i * m + j] + f64::from(u8::from(i == j));
            }
        }
        solve_flat(&mut mat, &mut x, m);
        for (j, &xj) in x.iter().enumerate().filter(|(_, v)| **v != 0.0) {
            for (rk, zk) in r.iter_mut().zip(&wb.z[j * n..(j + 1) * n]) {
                *rk -= zk * xj;
            }
        }
        SetState {
            q: (0..n).map(|i| qp[i] + 0.25 * h * h * r[i]).collect(),
            v: (0..n).map(|i| vp[i] + 0.5 * h * r[i]).collect(),
            a: r,
            contact: contact.to_vec(),
        }
    }

    /// One Newmark average-acceleration step of length h to τ1, the contact states held:
    /// [M + h/2 C + h²/4 K] a1 = f1 − C (v0 + h/2 a0) − K (q0 + h v0 + h²/4 a0).
    fn newmark(
        &self,
        w: &mut Work,
        s: &SetState,
        contact: &[ContactState],
        tau1: f64,
        h: f64,
        fm: f64,
    ) -> SetState {
        if let Some(wb) = w.woodbury.as_ref().filter(|wb| wb.h == h) {
            return self.newmark_split(wb, s, contact, tau1, h, fm);
        }
        let n = self.dof;
        self.system(w, tau1, fm, contact);
        let (vp, qp) = s.predicted(h);
        let mut r = w.f.clone();
        for i in 0..n {
            let row = i * n..(i + 1) * n;
            let (kr, cr) = (&w.k[row.clone()], &w.c[row.clone()]);
            r[i] -= (0..n).map(|j| cr[j] * vp[j] + kr[j] * qp[j]).sum::<f64>();
            for j in 0..n {
                w.a[i * n + j] = 0.5 * h * cr[j] + 0.25 * h * h * kr[j];
            }
            w.a[i * n + i] += self.mass[i];
        }
        solve_flat(&mut w.a, &mut r, n);
        SetState {
            q: (0..n).map(|i| qp[i] + 0.25 * h * h * r[i]).collect(),
            v: (0..n).map(|i| vp[i] + 0.5 * h * r[i]).collect(),
            a: r,
            contact: contact.to_vec(),
        }
    }

    /// The acceleration consistent with the equations of motion at τ.
    fn consistent(&self, w: &mut Work, mut s: SetState, tau: f64, fm: f64) -> SetState {
        let n = self.dof;
        self.system(w, tau, fm, &s.contact);
        for i in 0..n {
            let row = &w.k[i * n..(i + 1) * n];
            let crow = &w.c[i * n..(i + 1) * n];
            let r: f64 = (0..n).map(|j| crow[j] * s.v[j] + row[j] * s.q[j]).sum();
            s.a[i] = (w.f[i] - r) / self.mass[i];
        }
        s
    }

    /// One step from τ0 to τ1 (time h) with event location: when a trial step ends with a
    /// mesh in another contact state, the first crossing of a state boundary (d = 0 or d = −b,
    /// d = bᵀq − e) is placed by linear interpolation of d over the trial, the step taken to it,
    /// that mesh switched by its direction of travel, and the rest of the step taken from there
    /// (at most [`MAX_EVENTS_PER_STEP`] events).
    fn step(
        &self,
        w: &mut Work,
        s: &SetState,
        tau0: f64,
        tau1: f64,
        h: f64,
        fm: f64,
    ) -> (SetState, u64) {
        let mut touched = 0u64;
        let mut cur = s.clone();
        let mut frac = 0.0_f64;
        let at = |x: f64| tau0 + x * (tau1 - tau0);
        for _ in 0..=MAX_EVENTS_PER_STEP {
            let rest = 1.0 - frac;
            let trial = self.newmark(w, &cur, &cur.contact, tau1, rest * h, fm);
            let found = self.contact_states(&trial.q, tau1);
            if found == cur.contact {
                return (trial, touched);
            }
            // The earliest boundary crossing among the meshes that changed.
            let mut first: Option<(f64, usize, ContactState)> = None;
            for (i, m) in self.meshes.iter().enumerate() {
                if found[i] == cur.contact[i] {
                    continue;
                }
                let boundary = match (cur.contact[i], found[i]) {
                    (ContactState::Drive, _) | (ContactState::Separated, ContactState::Drive) => {
                        0.0
                    }
                    _ => -self.backlash,
                };
                let g0 = m.dot(&cur.q) - m.at(at(frac)).1 - boundary;
                let g1 = m.dot(&trial.q) - m.at(tau1).1 - boundary;
                let x = if (g0 > 0.0) != (g1 > 0.0) && g0 != g1 {
                    (g0 / (g0 - g1)).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                let next = match (boundary == 0.0, g1 > g0) {
                    (true, true) => ContactState::Drive,
                    (true, false) | (false, true) => ContactState::Separated,
                    (false, false) => ContactState::Back,
                };
                if first.is_none_or(|f| x < f.0) {
                    first = Some((x, i, next));
                }
            }
            let Some((x, i, next)) = first else {
                return (trial, touched);
            };
            touched |= 1 << i;
            let mut hit = if x >= 1.0 - 1e-12 {
                trial
            } else if x <= 1e-12 {
                cur.clone()
            } else {
                self.newmark(w, &cur, &cur.contact, at(frac + x * rest), x * rest * h, fm)
            };
            frac += x * rest;
            hit.contact[i] = next;
            cur = self.consistent(w, hit, at(frac), fm);
            if frac >= 1.0 - 1e-12 {
                return (cur, touched);
            }
        }
        // Too many events in one step: finish it with the states held.
        let rest = 1.0 - frac;
        let mut end = self.newmark(w, &cur, &cur.contact, tau1, rest * h, fm);
        end.contact = self.contact_states(&end.q, tau1);
        (self.consistent(w, end, tau1, fm), u64::MAX)
    }

    /// The distance of two section states: displacements, and velocities over the lowest
    /// elastic ω, relative to F/k̄.
    fn distance(&self, a: &SetState, b: &SetState) -> f64 {
        let dq = a.q.iter().zip(&b.q).map(|(x, y)| (x - y).abs());
        let dv =
            a.v.iter()
                .zip(&b.v)
                .map(|(x, y)| (x - y).abs() / self.omega_low);
        dq.chain(dv).fold(0.0, f64::max) / self.scale
    }

    /// The response's period in mesh cycles when `state` repeats a section state within
    /// `tol`: the smallest p that does, a subharmonic p > 1 only while the one-cycle distance
    /// is above [`SUBHARMONIC_MARGIN`] × tol (a transient passing the threshold between two
    /// cycles is no subharmonic).
    fn period(&self, state: &SetState, section: &[SetState], tol: f64) -> Option<usize> {
        let d = |p: usize| self.distance(state, &section[section.len() - p]);
        let one = d(1);
        if one <= tol {
            return Some(1);
        }
        if one <= SUBHARMONIC_MARGIN * tol {
            return None;
        }
        (2..=MAX_SUBHARMONIC.min(section.len())).find(|&p| d(p) <= tol)
    }

    /// Simulates one speed from `initial` (the static solution when None) to its steady state
    /// and records whole response periods covering `cfg.revolutions`.
    pub fn simulate(
        &self,
        cfg: &SetDynamicsConfig,
        speed_rpm: f64,
        initial: Option<SetState>,
    ) -> Result<(SetSpeedResult, SetState), DynamicsError> {
        let steps = self.steps_per_mesh_cycle(cfg, speed_rpm);
        if steps > MAX_STEPS_PER_PERIOD {
            return Err(DynamicsError::TooSlow { speed_rpm, steps });
        }
        let fm = self.mesh_frequency_hz(speed_rpm);
        let run = Cycle {
            model: self,
            steps,
            fm,
            h: 1.0 / (fm * steps as f64),
            speed_rpm,
        };
        let mut state = initial.unwrap_or_else(|| self.static_state());
        let mut w = Work::new(self.dof);
        w.woodbury = self.woodbury(run.h);
        let cap = cycles(
            cfg.max_settling_revolutions,
            self.mesh_cycles_per_revolution,
        )
        .max(MAX_SUBHARMONIC + 1);
        let mut section = vec![state.clone()];
        let mut response = None;
        let mut settled = 0;
        while settled < cap && response.is_none() {
            state = run.cycle(&mut w, state, None)?;
            settled += 1;
            response = self.period(&state, &section, cfg.steady_tolerance);
            section.push(state.clone());
            if section.len() > MAX_SUBHARMONIC {
                section.remove(0);
            }
        }
        let mut periods = cycles(cfg.revolutions, self.mesh_cycles_per_revolution).max(1);
        if let Some(p) = response {
            periods = periods.div_ceil(p) * p;
        }
        let mut rec = Recorder::new(self);
        for _ in 0..periods {
            state = run.cycle(&mut w, state, Some(&mut rec))?;
        }
        let result = rec.result(self, &run, settled, periods, response);
        Ok((result, state))
    }

    /// Every speed of `cfg`: separate steady states from the static solution (parallel over
    /// speeds) or a continuation in list order.
    pub fn sweep(&self, cfg: &SetDynamicsConfig) -> Result<Vec<SetSpeedResult>, DynamicsError> {
        use rayon::prelude::*;
        match cfg.start {
            Start::Static => cfg
                .speeds_rpm
                .par_iter()
                .map(|&s| self.simulate(cfg, s, None).map(|r| r.0))
                .collect(),
            Start::Continuation => {
                let mut out = Vec::with_capacity(cfg.speeds_rpm.len());
                let mut state = None;
                for &s in &cfg.speeds_rpm {
                    let (r, end) = self.simulate(cfg, s, state)?;
                    out.push(r);
                    state = Some(end);
                }
                Ok(out)
            }
        }
    }
}

/// Whole mesh cycles covering `revolutions` input revolutions.
fn cycles(revolutions: f64, per_revolution: f64) -> usize {
    (revolutions * per_revolution - 1e-9).ceil().max(0.0) as usize
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// Carrier 0, ring 1, sun 2.
fn fixed_member(f: Fixed) -> usize {
    match f {
        Fixed::Carrier => 0,
        Fixed::Ring => 1,
        Fixed::Sun => 2,
    }
}

/// The 2N mesh springs: each mesh's curves at its planet's load (at the equal share for a
/// planet whose path opened), its phase and its damping.
fn mesh_springs(r: &SetResult, ratio: f64) -> Result<Vec<MeshSpring>, DynamicsError> {
    let lumped = &r.lumped;
    let vectors = lumped.mesh_vectors();
    let im = lumped.inertia_mass;
    let series = |a: f64, b: f64| a * b / (a + b);
    r.meshes
        .iter()
        .zip(vectors)
        .map(|(mr, b)| {
            let (kind, m_eq) = match mr.kind {
                MeshKind::SunPlanet => (0, series(im[2], im[3])),
                MeshKind::PlanetRing => (1, series(im[1], im[3])),
            };
            let (k, e) = if mr.force_n > 0.0 {
                (mr.k_mesh.clone(), mr.nste.clone())
            } else {
                (
                    r.nominal_curves[kind][0].clone(),
                    r.nominal_curves[kind][2].clone(),
                )
            };
            if k.len() < 4
                || k.iter().any(|x| !(x.is_finite() && *x > 0.0))
                || e.iter().any(|x| !x.is_finite())
            {
                return Err(DynamicsError::Excitation(format!(
                    "{}: K_mesh must be finite and > 0 and NSTE finite at every position",
                    mr.name
                )));
            }
            Ok(MeshSpring {
                name: mr.name.clone(),
                b,
                c: viscous_damping(ratio, mean(&k), m_eq),
                k,
                e,
                phase: mr.phase_mesh_cycles,
                static_force: mr.force_n,
            })
        })
        .collect()
}

/// Scratch matrices of one integration, and the factored supports' Newmark matrix of its step.
struct Work {
    k: Vec<f64>,
    c: Vec<f64>,
    a: Vec<f64>,
    f: Vec<f64>,
    woodbury: Option<Woodbury>,
}

impl Work {
    fn new(n: usize) -> Self {
        Self {
            k: vec![0.0; n * n],
            c: vec![0.0; n * n],
            a: vec![0.0; n * n],
            f: vec![0.0; n],
            woodbury: None,
        }
    }
}

/// The Newmark matrix of one step h split as A = A0 + B D Bᵀ: A0 = M + h/2 C_s + h²/4 K_s of
/// the supports (constant, factored once per speed), B the mesh vectors as columns and
/// D = diag(σ_i (h/2 c_i + h²/4 k_i(τ))) the meshes' share (changing every step). Solved by the
/// Woodbury identity, A⁻¹r = y − Z (I + D G)⁻¹ D Bᵀy with y = A0⁻¹r, Z = A0⁻¹B, G = BᵀZ (Golub &
/// Van Loan, Matrix Computations, §2.1.4): O(n² + n·m + m³) per step for m meshes instead of
/// assembling and factoring the n × n matrix.
struct Woodbury {
    h: f64,
    lu: Lu,
    /// Row i: z_i = A0⁻¹ b_i.
    z: Vec<f64>,
    /// G_ij = b_iᵀ z_j.
    g: Vec<f64>,
}

/// One speed's stepping over mesh cycles.
struct Cycle<'a> {
    model: &'a SetModel,
    steps: usize,
    fm: f64,
    h: f64,
    speed_rpm: f64,
}

impl Cycle<'_> {
    /// Integrates one mesh cycle (τ from 0 to 1), recording each step's end when asked.
    fn cycle(
        &self,
        w: &mut Work,
        mut s: SetState,
        mut rec: Option<&mut Recorder>,
    ) -> Result<SetState, DynamicsError> {
        for j in 1..=self.steps {
            let tau = j as f64 / self.steps as f64;
            let tau0 = (j - 1) as f64 / self.steps as f64;
            let touched;
            (s, touched) = self.model.step(w, &s, tau0, tau, self.h, self.fm);
            if let Some(r) = rec.as_deref_mut() {
                r.sample(self.model, &s, tau, self.fm, touched);
            }
        }
        if s.q.iter().chain(&s.v).all(|x| x.is_finite()) {
            Ok(s)
        } else {
            Err(DynamicsError::NotFinite {
                speed_rpm: self.speed_rpm,
                time_step_s: self.h,
            })
        }
    }
}

/// Running sums over the recorded steps.
struct Recorder {
    samples: usize,
    force_sum: Vec<f64>,
    force_max: Vec<f64>,
    force_min: Vec<f64>,
    separated: Vec<usize>,
    sharing_max: f64,
    channel_sum: Vec<f64>,
    channel_sq: Vec<f64>,
    /// Σ x cos(2πkτ), Σ x sin(2πkτ) per channel and order.
    fourier: Vec<[f64; 2]>,
    forces: Vec<f64>,
}

impl Recorder {
    fn new(m: &SetModel) -> Self {
        let (meshes, ch) = (m.meshes.len(), m.channels.len());
        Self {
            samples: 0,
            force_sum: vec![0.0; meshes],
            force_max: vec![f64::NEG_INFINITY; meshes],
            force_min: vec![f64::INFINITY; meshes],
            separated: vec![0; meshes],
            sharing_max: 0.0,
            channel_sum: vec![0.0; ch],
            channel_sq: vec![0.0; ch],
            fourier: vec![[0.0; 2]; ch * ORDERS],
            forces: vec![0.0; meshes],
        }
    }

    /// Adds the step ending in `s` at τ; `touched` marks the meshes that changed contact state
    /// inside it (they count as contact loss).
    fn sample(&mut self, m: &SetModel, s: &SetState, tau: f64, fm: f64, touched: u64) {
        self.samples += 1;
        for i in 0..m.meshes.len() {
            let f = m.mesh_force(i, s, tau, fm);
            self.forces[i] = f;
            self.force_sum[i] += f;
            self.force_max[i] = self.force_max[i].max(f);
            self.force_min[i] = self.force_min[i].min(f);
            if s.contact[i] != ContactState::Drive || touched & (1 << i) != 0 {
                self.separated[i] += 1;
            }
        }
        let sun = &self.forces[..m.planets];
        let total: f64 = sun.iter().sum();
        if total > 0.0 {
            let top = sun.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            self.sharing_max = self.sharing_max.max(m.planets as f64 * top / total);
        }
        let trig: Vec<(f64, f64)> = (1..=ORDERS)
            .map(|k| (2.0 * PI * k as f64 * tau).sin_cos())
            .collect();
        for (c, ch) in m.channels.iter().enumerate() {
            let x = (ch.k * s.q[ch.dof] + ch.c * s.v[ch.dof]) * ch.radius;
            self.channel_sum[c] += x;
            self.channel_sq[c] += x * x;
            for (o, (sin, cos)) in trig.iter().enumerate() {
                let acc = &mut self.fourier[c * ORDERS + o];
                acc[0] += x * cos;
                acc[1] += x * sin;
            }
        }
    }

    fn result(
        &self,
        m: &SetModel,
        run: &Cycle,
        settled: usize,
        periods: usize,
        response: Option<usize>,
    ) -> SetSpeedResult {
        let ns = self.samples.max(1) as f64;
        let meshes: Vec<MeshDynamics> = m
            .meshes
            .iter()
            .enumerate()
            .map(|(i, s)| MeshDynamics {
                name: s.name.clone(),
                static_force_n: s.static_force,
                mean_force_n: self.force_sum[i] / ns,
                max_force_n: self.force_max[i],
                min_force_n: self.force_min[i],
                dynamic_factor: if s.static_force > 0.0 {
                    self.force_max[i] / s.static_force
                } else {
                    0.0
                },
                contact_loss_fraction: self.separated[i] as f64 / ns,
            })
            .collect();
        let channels = m
            .channels
            .iter()
            .enumerate()
            .map(|(c, ch)| {
                let mean = self.channel_sum[c] / ns;
                ChannelResponse {
                    member: ch.member,
                    direction: ch.direction,
                    mean,
                    rms: (self.channel_sq[c] / ns - mean * mean).max(0.0).sqrt(),
                    amplitudes: (0..ORDERS)
                        .map(|o| {
                            let [re, im] = self.fourier[c * ORDERS + o];
                            2.0 * re.hypot(im) / ns
                        })
                        .collect(),
                }
            })
            .collect();
        SetSpeedResult {
            speed_rpm: run.speed_rpm,
            mesh_frequency_hz: run.fm,
            steps_per_mesh_cycle: run.steps,
            steady: response.is_some(),
            response_periods: response,
            settling_mesh_cycles: settled,
            recorded_mesh_cycles: periods,
            dynamic_factor: meshes.iter().map(|x| x.dynamic_factor).fold(0.0, f64::max),
            load_sharing_factor: self.sharing_max,
            static_load_sharing_factor: {
                let sun: Vec<f64> = m.meshes[..m.planets]
                    .iter()
                    .map(|s| s.static_force)
                    .collect();
                let top = sun.iter().copied().fold(0.0, f64::max);
                top * m.planets as f64 / sun.iter().sum::<f64>().max(f64::MIN_POSITIVE)
            },
            meshes,
            channels,
        }
    }
}

/// The keys of a set file's `[dynamics]` (those of a pair's that apply to a set).
pub const SET_DYNAMICS_KEYS: [&str; 9] = [
    "speed_rpm",
    "damping_ratio",
    "bearing_damping_ratio",
    "backlash_um",
    "revolutions",
    "max_settling_revolutions",
    "steps_per_mesh_cycle",
    "steady_tolerance",
    "start",
];

/// Where a pair's `[dynamics]` key that a set does not take lives in a set file.
fn elsewhere(key: &str) -> &'static str {
    match key {
        "bearing_stiffness_n_per_m" => "a set's bearings are planetary.bearing_stiffness_n_per_m and planetary.planet_bearing_stiffness_n_per_m",
        "pinion_inertia_kg_m2" | "gear_inertia_kg_m2" | "pinion_mass_kg" | "gear_mass_kg" | "density_kg_m3" => {
            "a set's bodies are steel disks from the geometry; the carrier's are planetary.carrier_mass_kg and planetary.carrier_inertia_kg_m2"
        }
        _ => "it is not a key of a set's [dynamics]",
    }
}

/// Reads a set file's `[dynamics]` (every problem at once, keys `dynamics.…`): the pair's keys
/// and ranges ([`crate::dynamics::DynamicsSpec`]) that apply to a set, the speeds those of the
/// input member (`planetary.input_speed_rpm` when `speed_rpm` is left out), the time steps per
/// mesh cycle by default the sweep's positions per cycle.
pub fn config(
    value: &toml::Value,
    input_speed_rpm: Option<f64>,
    positions_per_cycle: usize,
    out: &mut Vec<InputProblem>,
) -> Option<SetDynamicsConfig> {
    let Some(table) = value.as_table() else {
        out.push(problem(
            "dynamics",
            value.to_string(),
            "must be a table: [dynamics]",
        ));
        return None;
    };
    let start = out.len();
    let mut kept = toml::Table::new();
    for (k, v) in table {
        if SET_DYNAMICS_KEYS.contains(&k.as_str()) {
            kept.insert(k.clone(), v.clone());
        } else {
            out.push(problem(
                &format!("dynamics.{k}"),
                v.to_string(),
                format!(
                    "{}; a set's [dynamics] takes {}",
                    elsewhere(k),
                    SET_DYNAMICS_KEYS.join(", ")
                ),
            ));
        }
    }
    if let (false, Some(s)) = (kept.contains_key("speed_rpm"), input_speed_rpm) {
        kept.insert("speed_rpm".into(), toml::Value::Float(s));
    }
    let spec: crate::dynamics::DynamicsSpec = match toml::Value::Table(kept).try_into() {
        Ok(s) => s,
        Err(e) => {
            out.push(problem(
                "dynamics",
                "",
                format!("cannot be read: {}", e.message()),
            ));
            return None;
        }
    };
    out.extend(spec.problems().into_iter().map(|mut p| {
        if p.key == "dynamics.speed_rpm" && p.value.is_empty() {
            p.message = "is required with [dynamics] (the input member's speed in rpm, or a list), or give planetary.input_speed_rpm".into();
        }
        p
    }));
    if out.len() > start {
        return None;
    }
    let speeds_rpm = match spec.speed_rpm {
        Some(crate::dynamics::spec::Speeds::One(s)) => vec![s],
        Some(crate::dynamics::spec::Speeds::Many(v)) => v,
        None => Vec::new(),
    };
    Some(SetDynamicsConfig {
        speeds_rpm,
        damping_ratio: spec.damping_ratio,
        bearing_damping_ratio: spec.bearing_damping_ratio,
        backlash: spec.backlash_um * 1e-6,
        steps_per_mesh_cycle: spec
            .steps_per_mesh_cycle
            .map_or(positions_per_cycle, |s| s as usize),
        revolutions: spec.revolutions,
        max_settling_revolutions: spec.max_settling_revolutions,
        steady_tolerance: spec.steady_tolerance,
        start: spec.start,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_woodbury_step_is_the_assembled_one() {
        // One step from a perturbed static state with two meshes apart: the split solve of
        // A = A0 + B D Bᵀ against the assembled n × n solve (rounding, 1e-10 relative).
        let text = include_str!("../../../../examples/planetary.toml").to_string()
            + "\n[dynamics]\nspeed_rpm = 3000.0\n";
        let set = PlanetarySet::parse(&text).unwrap();
        let r = set.solve().unwrap();
        let cfg = set.dynamics().unwrap();
        let model = set.dynamic_model(&r, cfg).unwrap();
        let mut s = model.static_state();
        for (i, (q, v)) in s.q.iter_mut().zip(s.v.iter_mut()).enumerate() {
            *q *= 1.0 + 0.01 * (i as f64).sin();
            *v = 1e-4 * (i as f64).cos();
        }
        s.contact[1] = ContactState::Separated;
        s.contact[4] = ContactState::Back;
        let fm = model.mesh_frequency_hz(3000.0);
        let h = 1.0 / (fm * 441.0);
        let mut w = Work::new(model.dof);
        let dense = model.newmark(&mut w, &s, &s.contact, 0.3, h, fm);
        w.woodbury = model.woodbury(h);
        let split = model.newmark(&mut w, &s, &s.contact, 0.3, h, fm);
        let scale = dense.a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        for (a, b) in dense.a.iter().zip(&split.a) {
            assert!((a - b).abs() < 1e-10 * scale, "{a} vs {b}");
        }
    }
}
