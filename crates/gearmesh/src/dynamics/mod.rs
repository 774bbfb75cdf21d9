//! The dynamic mesh model driven by gearmesh's own excitations: dynamic transmission error
//! (DTE), dynamic mesh force and dynamic factor of the pair over a speed range.
//!
//! - [`Excitation`]: the sampled periodic K_mesh(θ), NSTE(θ), LSTE(θ) over one period, the force
//!   F = T0/R_bp and the base radii, built from a [`crate::RunResult`] by
//!   [`Excitation::from_run`].
//! - [`model`]: the torsional two-inertia model along the line of action, optionally with the
//!   translational bearing DOFs (Özgüven & Houser 1988; Kahraman & Singh 1990, 1991).
//! - [`integrator`]: Newmark average acceleration with event location at contact-state changes.
//! - [`simulate`] one speed to its steady state, [`sweep`] a list of speeds (separate steady
//!   states from the static solution, or a run-up/run-down continuation).
//! - [`iso`]: ISO 6336-1 method B dynamic factor K_v beside the model's.
//! - [`spec`]: the `[dynamics]` input table and its validation.
//!
//! Steady state: the state (q, q̇) at the start of each excitation period is compared with the
//! states 1 … [`MAX_SUBHARMONIC`] periods earlier (a Poincaré section); the response is steady
//! when one of them agrees within `steady_tolerance` × F/k_mean (velocities scaled by the
//! mesh-mode ω_n), the smallest such m being the response's period in excitation periods. When
//! the cap `max_settling_revolutions` is reached first, the result is recorded anyway and marked
//! `steady = false` (a warning the caller surfaces).
//!
//! See `docs/model.md §21` for the equations and their sources.

pub mod excitation;
pub mod integrator;
pub mod iso;
pub mod model;
pub mod spec;

use std::f64::consts::PI;

pub use excitation::Excitation;
pub use integrator::{ContactState, State};
pub use model::{Bearings, DynamicModel, System};
pub use spec::{DynamicsConfig, DynamicsSpec};

use crate::signatures::{self, Indicators, OrderSpectrum, Signature, MAX_SIDEBAND};
use integrator::Integrator;

/// Most degrees of freedom of a model (torsional 1, with bearings 3).
pub const MAX_DOF: usize = 3;
/// The time step never exceeds the mesh mode's natural period over this many steps.
pub const STEPS_PER_NATURAL_PERIOD: usize = 32;
/// Longest period of a steady response looked for, in excitation periods (subharmonics).
pub const MAX_SUBHARMONIC: usize = 4;
/// Most samples a kept time history holds (longer records keep every k-th step).
pub const MAX_HISTORY: usize = 1 << 18;
/// Mesh harmonics the order spectra of a speed keep (up to MAP_MESH_HARMONICS z_p +
/// [`MAX_SIDEBAND`] + 1 pinion orders): the run-up maps.
pub const MAP_MESH_HARMONICS: u32 = 4;

/// What can go wrong in a dynamic run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// The excitation is unusable.
    #[error("dynamics excitation: {0}")]
    Excitation(String),
    /// The speed needs more than [`MAX_STEPS_PER_PERIOD`] steps per period.
    #[error("dynamics at {speed_rpm} rpm: {steps} time steps per excitation period exceed {MAX_STEPS_PER_PERIOD} (speed too low)")]
    TooSlow {
        /// The speed (rpm).
        speed_rpm: f64,
        /// Steps it would need per period.
        steps: usize,
    },
    /// The response left the finite numbers (never returned as a result).
    #[error(
        "dynamics at {speed_rpm} rpm: the response is not finite (time step {time_step_s:e} s)"
    )]
    NotFinite {
        /// The speed (rpm).
        speed_rpm: f64,
        /// The time step (s).
        time_step_s: f64,
    },
}

/// Numerical settings of a run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Settings {
    /// Time steps per mesh cycle (at least; more when the mesh mode needs them).
    pub steps_per_mesh_cycle: usize,
    /// Pinion revolutions recorded after the steady state (rounded up to whole periods).
    pub revolutions: f64,
    /// Most pinion revolutions spent settling before giving up.
    pub max_settling_revolutions: f64,
    /// Steady when the period-to-period change is below this fraction of F/k_mean.
    pub steady_tolerance: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            steps_per_mesh_cycle: 360,
            revolutions: 1.0,
            max_settling_revolutions: 50.0,
            steady_tolerance: 1e-6,
        }
    }
}

/// The recorded time history of one speed (every `stride`-th time step).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct History {
    /// Steps between kept samples.
    pub stride: usize,
    /// Time from the start of the record (s).
    pub time_s: Vec<f64>,
    /// Pinion angle from the start of the record (rad).
    pub theta_rad: Vec<f64>,
    /// Dynamic transmission error x_t = R_bp θ_p − R_bg θ_g (m).
    pub dte: Vec<f64>,
    /// Its velocity (m/s).
    pub dte_velocity: Vec<f64>,
    /// The quasi-static solution at the same angle, e(θ) + F/k(θ) of the interpolated
    /// excitation (m): the engine's LSTE at the sweep's angles.
    pub quasi_static: Vec<f64>,
    /// Dynamic mesh force F_m (N).
    pub force: Vec<f64>,
    /// Contact state.
    pub contact: Vec<ContactState>,
    /// The DTE's residual signal (mesh harmonics and shaft orders 1, 2 removed; m).
    pub dte_residual: Vec<f64>,
    /// The DTE's difference signal (the residual without first-order sidebands; m).
    pub dte_difference: Vec<f64>,
}

/// The order spectra of one speed's record (orders of the pinion speed; up to
/// [`MAP_MESH_HARMONICS`] mesh harmonics and [`MAX_SIDEBAND`] sidebands beyond).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedSpectra {
    /// The record: tooth numbers and pinion revolutions.
    pub record: signatures::Record,
    /// DTE (m): spectrum, sidebands and condition indicators.
    pub dte: Signature,
    /// Dynamic mesh force F_m (N).
    pub mesh_force: OrderSpectrum,
    /// Pinion bearing force along the LOA, k_b y_p + c_b ẏ_p (N); bearing model only.
    pub bearing_force_pinion: Option<OrderSpectrum>,
    /// Gear bearing force along the LOA (N); bearing model only.
    pub bearing_force_gear: Option<OrderSpectrum>,
}

/// The steady response at one speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SpeedResult {
    /// Pinion speed (rpm).
    pub speed_rpm: f64,
    /// Mesh frequency f_m = z_p n/60 (Hz).
    pub mesh_frequency_hz: f64,
    /// Largest dynamic mesh force over the static one, max F_m / F.
    pub dynamic_factor: f64,
    /// Smallest dynamic mesh force (N).
    pub force_min_n: f64,
    /// Mean DTE (µm).
    pub dte_mean_um: f64,
    /// Peak-to-peak DTE (µm).
    pub dte_pp_um: f64,
    /// RMS of the DTE about its mean (µm).
    pub dte_rms_um: f64,
    /// Fraction of the recorded steps without drive-side contact (separated or back side).
    pub contact_loss_fraction: f64,
    /// Fraction of the recorded steps in back-side contact.
    pub back_side_fraction: f64,
    /// Whether the steady-state criterion was met before the cap.
    pub steady: bool,
    /// Period of the steady response in excitation periods (1 = periodic with the excitation,
    /// 2 … a subharmonic); None when not steady.
    pub response_periods: Option<usize>,
    /// Excitation periods spent settling.
    pub settling_periods: usize,
    /// Recorded excitation periods.
    pub recorded_periods: usize,
    /// Time step (s).
    pub time_step_s: f64,
    /// Contact-state changes located in the record.
    pub events: usize,
    /// FM0, FM4, NA4 and sideband levels of the DTE record (RMS values in m).
    #[serde(skip)]
    pub dte_condition: Indicators,
    /// The order spectra of the record.
    #[serde(skip)]
    pub spectra: Option<SpeedSpectra>,
    /// The recorded time history, when asked for.
    #[serde(skip)]
    pub history: Option<History>,
}

/// The modal facts of a model: natural frequencies and resonance speeds.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Modal {
    /// Equivalent mass m_e (kg).
    pub equivalent_mass_kg: f64,
    /// Mean mesh stiffness k_mean (N/m).
    pub k_mean_n_per_m: f64,
    /// Mesh damping c = 2ζ sqrt(k_mean m_e) (N·s/m).
    pub mesh_damping_n_s_per_m: f64,
    /// Natural frequencies of the linearised model at k_mean (Hz, ascending).
    pub natural_frequencies_hz: Vec<f64>,
    /// The mesh mode's natural frequency (Hz); sqrt(k_mean/m_e)/(2π) for the torsional model.
    pub mesh_mode_frequency_hz: f64,
    /// Index of the mesh mode in `natural_frequencies_hz`.
    pub mesh_mode: usize,
    /// Speeds where a multiple or fraction of the mesh frequency meets the mesh mode.
    pub resonance_speeds: Vec<Resonance>,
    /// Speeds where the mesh frequency meets each natural frequency, 60 f_i / z_p (rpm).
    pub mode_resonance_speeds_rpm: Vec<f64>,
}

/// A resonance speed: f_m = ratio × f_n.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Resonance {
    /// What it is: "primary" (f_m = f_n), "superharmonic_2" (2 f_m = f_n), "superharmonic_3",
    /// "parametric" (f_m = 2 f_n, the principal parametric resonance of the stiffness ripple).
    pub kind: &'static str,
    /// f_m / f_n.
    pub mesh_to_natural: f64,
    /// Pinion speed (rpm).
    pub speed_rpm: f64,
}

/// The modal facts of `model` driven by `excitation`.
pub fn modal(excitation: &Excitation, model: &DynamicModel) -> Modal {
    let k = excitation.k_mean();
    let sys = system(excitation, model);
    let (freqs, mesh) = sys.natural_frequencies(k);
    let f_n = freqs[mesh];
    let zp = f64::from(excitation.pinion_teeth());
    let speed = |ratio: f64| 60.0 * ratio * f_n / zp;
    let resonance_speeds = [
        ("primary", 1.0),
        ("superharmonic_2", 0.5),
        ("superharmonic_3", 1.0 / 3.0),
        ("parametric", 2.0),
    ]
    .into_iter()
    .map(|(kind, r)| Resonance {
        kind,
        mesh_to_natural: r,
        speed_rpm: speed(r),
    })
    .collect();
    let mode_resonance_speeds_rpm = freqs.iter().map(|f| 60.0 * f / zp).collect();
    Modal {
        equivalent_mass_kg: sys.m_e,
        k_mean_n_per_m: k,
        mesh_damping_n_s_per_m: sys.c_mesh,
        natural_frequencies_hz: freqs,
        mesh_mode_frequency_hz: f_n,
        mesh_mode: mesh,
        resonance_speeds,
        mode_resonance_speeds_rpm,
    }
}

fn system(excitation: &Excitation, model: &DynamicModel) -> System {
    System::new(
        model,
        excitation.k_mean(),
        excitation.force(),
        excitation.base_radius_pinion(),
        excitation.base_radius_gear(),
    )
}

/// The static equilibrium at angle θ = 0 (drive-side contact, zero velocity).
pub fn static_state(excitation: &Excitation, model: &DynamicModel) -> State {
    let sys = system(excitation, model);
    let p0 = excitation.at(0.0);
    let f = excitation.force();
    // Bearings deflect by ∓F/k_b; the mesh by F/k(0) beyond the NSTE.
    let mut q = [0.0; MAX_DOF];
    q[0] = p0.lste;
    if let Some(b) = model.bearings {
        q[1] = -f / b.stiffness;
        q[2] = f / b.stiffness;
        q[0] = p0.lste + 2.0 * f / b.stiffness;
    }
    let integ = integrator_for(&sys, excitation, model, 1.0);
    integ.consistent(
        State {
            q,
            v: [0.0; MAX_DOF],
            a: [0.0; MAX_DOF],
            contact: ContactState::Drive,
        },
        0.0,
    )
}

fn integrator_for<'a>(
    sys: &'a System,
    excitation: &'a Excitation,
    model: &DynamicModel,
    omega: f64,
) -> Integrator<'a> {
    let scale = excitation.force() / excitation.k_mean();
    Integrator {
        system: sys,
        excitation,
        omega,
        backlash: model.backlash,
        event_tolerance: 1e-9 * scale.max(1e-12),
    }
}

/// Steps per excitation period at pinion speed Ω: at least `steps_per_mesh_cycle` per mesh
/// cycle and [`STEPS_PER_NATURAL_PERIOD`] per period of the highest natural frequency.
pub fn steps_per_period(
    excitation: &Excitation,
    model: &DynamicModel,
    settings: &Settings,
    speed_rpm: f64,
) -> usize {
    let omega = speed_rpm * PI / 30.0;
    let period_s = excitation.period_angle() / omega;
    let sys = system(excitation, model);
    let (freqs, _) = sys.natural_frequencies(excitation.k_mean());
    let f_max = freqs.iter().copied().fold(0.0, f64::max);
    let by_mesh = settings.steps_per_mesh_cycle as f64 * excitation.mesh_cycles_per_period();
    let by_mode = period_s * f_max * STEPS_PER_NATURAL_PERIOD as f64;
    let n = by_mesh.max(by_mode).ceil().max(4.0) as usize;
    // Whole steps per mesh cycle, so every cycle of a periodic mesh sees the same samples (a
    // healthy pair's response then has no content between the mesh harmonics).
    let cycles = excitation.mesh_cycles_per_period().round().max(1.0) as usize;
    n.div_ceil(cycles) * cycles
}

/// Most time steps in one excitation period (a speed needing more is refused by
/// [`check_speeds`]: the step follows the mesh mode, so very low speeds need very many).
pub const MAX_STEPS_PER_PERIOD: usize = 5_000_000;

/// The speeds of `speeds_rpm` that would need more than [`MAX_STEPS_PER_PERIOD`] steps per
/// period, as input problems naming `dynamics.speed_rpm[i]` (or `dynamics.speed_rpm` for a
/// single speed), the value and the lowest speed allowed.
pub fn check_speeds(
    excitation: &Excitation,
    model: &DynamicModel,
    settings: &Settings,
    speeds_rpm: &[f64],
    is_list: bool,
) -> Vec<crate::problems::InputProblem> {
    let low = speeds_rpm
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .max(f64::MIN_POSITIVE);
    // Steps per period scale as 1/speed below the speed where the mesh-mode rule takes over.
    let n_low = steps_per_period(excitation, model, settings, low) as f64;
    let min_rpm = low * n_low / MAX_STEPS_PER_PERIOD as f64;
    speeds_rpm
        .iter()
        .enumerate()
        .filter(|(_, &s)| steps_per_period(excitation, model, settings, s) > MAX_STEPS_PER_PERIOD)
        .map(|(i, &s)| crate::problems::InputProblem {
            key: if is_list {
                format!("dynamics.speed_rpm[{i}]")
            } else {
                "dynamics.speed_rpm".into()
            },
            value: format!("{s}"),
            message: format!(
                "too slow to integrate: more than {MAX_STEPS_PER_PERIOD} time steps per excitation period (the step resolves the {:.0} Hz natural frequency); the lowest speed for this pair is about {:.3} rpm",
                modal(excitation, model).natural_frequencies_hz.iter().copied().fold(0.0, f64::max),
                min_rpm
            ),
            location: None,
        })
        .collect()
}

/// The fixed quantities of one speed's integration.
struct Run<'a> {
    integ: Integrator<'a>,
    /// Steps per excitation period.
    n: usize,
    /// Excitation period (rad) and time step (s).
    period: f64,
    h: f64,
    /// F/k_mean (m) and the mesh mode ω_n (rad/s): the scales of the steady test.
    scale: f64,
    omega_n: f64,
    speed_rpm: f64,
}

impl Run<'_> {
    fn theta(&self, j: usize) -> f64 {
        j as f64 / self.n as f64 * self.period
    }

    fn not_finite(&self) -> DynamicsError {
        DynamicsError::NotFinite {
            speed_rpm: self.speed_rpm,
            time_step_s: self.h,
        }
    }

    /// Whole excitation periods covering `revolutions` pinion revolutions.
    fn periods(&self, revolutions: f64) -> usize {
        (revolutions * 2.0 * PI / self.period - 1e-9)
            .ceil()
            .max(1.0) as usize
    }
}

/// Simulates one speed from `initial` (the static solution when None) to its steady state and
/// records whole periods covering `settings.revolutions`: its summary numbers, the order spectra
/// of DTE, mesh force and bearing forces, and the condition indicators of the DTE
/// ([`crate::signatures`]). Returns the result and the final state (at a period boundary, for
/// a continuation).
pub fn simulate(
    excitation: &Excitation,
    model: &DynamicModel,
    settings: &Settings,
    speed_rpm: f64,
    initial: Option<State>,
    keep_history: bool,
) -> Result<(SpeedResult, State), DynamicsError> {
    let omega = speed_rpm * PI / 30.0;
    let sys = system(excitation, model);
    let n = steps_per_period(excitation, model, settings, speed_rpm);
    if n > MAX_STEPS_PER_PERIOD {
        return Err(DynamicsError::TooSlow {
            speed_rpm,
            steps: n,
        });
    }
    let period = excitation.period_angle();
    let (freqs, mesh_mode) = sys.natural_frequencies(excitation.k_mean());
    let run = Run {
        integ: integrator_for(&sys, excitation, model, omega),
        n,
        period,
        h: period / omega / n as f64,
        scale: excitation.force() / excitation.k_mean(),
        omega_n: 2.0 * PI * freqs[mesh_mode],
        speed_rpm,
    };
    let state = match initial {
        Some(s) => run.integ.consistent(s, 0.0),
        None => static_state(excitation, model),
    };
    let settled = settle(&run, settings, state)?;
    // Record whole periods (a multiple of the response period).
    let mut periods = run.periods(settings.revolutions);
    if let Some(m) = settled.response_periods {
        periods = periods.div_ceil(m) * m;
    }
    let (rec, state) = record(&run, settled.state, periods, keep_history)?;
    let result = rec.result(&run, settled, periods, keep_history);
    Ok((result, state))
}

/// The end of the settling: the state at a period start and the response's period.
#[derive(Debug, Clone, Copy)]
struct Settled {
    state: State,
    periods: usize,
    response_periods: Option<usize>,
}

/// Integrates whole periods until the Poincaré section repeats (the steady state) or the cap.
fn settle(run: &Run, settings: &Settings, mut state: State) -> Result<Settled, DynamicsError> {
    let integ = &run.integ;
    let max_settle = run
        .periods(settings.max_settling_revolutions)
        .max(MAX_SUBHARMONIC + 1);
    let tol = settings.steady_tolerance * run.scale;
    let mut section: Vec<State> = vec![state];
    let mut response_periods = None;
    let mut candidate: Option<(usize, usize)> = None;
    let mut one_period_change: Vec<f64> = Vec::new();
    let mut settled = 0;
    let dof = integ.system.n;
    while settled < max_settle {
        for j in 0..run.n {
            state = integ
                .advance(&state, run.theta(j), run.theta(j + 1), run.h)
                .0;
        }
        // Wrap the angle: the next period starts again at θ = 0 with the same excitation.
        state = integ.consistent(state, 0.0);
        if !state.q.iter().chain(&state.v).all(|x| x.is_finite()) {
            return Err(run.not_finite());
        }
        settled += 1;
        let change = |a: &State, b: &State| {
            (0..dof)
                .map(|i| {
                    (a.q[i] - b.q[i])
                        .abs()
                        .max((a.v[i] - b.v[i]).abs() / run.omega_n)
                })
                .fold(0.0, f64::max)
        };
        let found = (1..=MAX_SUBHARMONIC.min(section.len()))
            .find(|&m| change(&state, &section[section.len() - m]) <= tol);
        let d1 = change(&state, &section[section.len() - 1]);
        section.push(state);
        if section.len() > MAX_SUBHARMONIC + 1 {
            section.remove(0);
        }
        // Period 1 is accepted at once; a period m > 1 only after it held for 2m periods in a
        // row with the one-period change d1 not decaying (d1 now ≥ 0.999 of d1 2m periods ago):
        // a transient ringing at half the mesh frequency (a Floquet multiplier near −1, close to
        // the parametric resonance f_m = 2 f_n) passes the m = 2 test long before it has gone.
        one_period_change.push(d1);
        let decaying = |m: usize| {
            let k = one_period_change.len();
            k <= 2 * m || d1 < 0.999 * one_period_change[k - 1 - 2 * m]
        };
        match found {
            Some(1) => {
                response_periods = Some(1);
                break;
            }
            Some(m) => {
                candidate = match candidate {
                    Some((c, k)) if c == m => Some((m, k + 1)),
                    _ => Some((m, 1)),
                };
                if candidate.is_some_and(|(_, k)| k >= 2 * m) && !decaying(m) {
                    response_periods = Some(m);
                    break;
                }
            }
            None => candidate = None,
        }
    }
    Ok(Settled {
        state,
        periods: settled,
        response_periods,
    })
}

/// The smallest divisor of `total` at or above `total / MAX_HISTORY`: kept samples spread
/// uniformly over the whole record (so its Fourier bins are exact orders).
fn record_stride(total: usize) -> usize {
    let lo = total.div_ceil(MAX_HISTORY).max(1);
    (lo..=total).find(|s| total % s == 0).unwrap_or(lo)
}

/// What the recorded periods gave: running extremes and sums, and the kept samples.
#[derive(Debug, Default)]
struct Recorded {
    f_max: f64,
    f_min: f64,
    x_min: f64,
    x_max: f64,
    x0: f64,
    x_sum: f64,
    x_sq: f64,
    lost: usize,
    back: usize,
    events: usize,
    total: usize,
    hist: History,
    bearing_pinion: Vec<f64>,
    bearing_gear: Vec<f64>,
}

/// Integrates `periods` recorded periods from the steady `state`, keeping every stride-th step.
fn record(
    run: &Run,
    mut state: State,
    periods: usize,
    keep_history: bool,
) -> Result<(Recorded, State), DynamicsError> {
    let integ = &run.integ;
    let sys = integ.system;
    let excitation = integ.excitation;
    let total = periods * run.n;
    let stride = record_stride(total);
    let mut r = Recorded {
        f_max: f64::NEG_INFINITY,
        f_min: f64::INFINITY,
        x_min: f64::INFINITY,
        x_max: f64::NEG_INFINITY,
        x0: state.q[0],
        total,
        hist: History {
            stride,
            ..History::default()
        },
        ..Recorded::default()
    };
    for i in 0..total {
        let j = i % run.n;
        if i > 0 && j == 0 {
            state = integ.consistent(state, 0.0);
        }
        let (next, ev) = integ.advance(&state, run.theta(j), run.theta(j + 1), run.h);
        state = next;
        r.events += ev;
        let th = run.theta(j + 1);
        let force = integ.mesh_force(&state, th);
        let x = state.q[0];
        if !(x.is_finite() && force.is_finite()) {
            return Err(run.not_finite());
        }
        r.step(x, force, state.contact);
        if (i + 1) % stride == 0 {
            let k = (i + 1) as f64;
            let h = &mut r.hist;
            h.dte.push(x);
            h.force.push(force);
            if sys.n == 3 {
                let bearing = |d: usize| sys.k_b[d] * state.q[d] + sys.c_b[d] * state.v[d];
                r.bearing_pinion.push(bearing(1));
                r.bearing_gear.push(bearing(2));
            }
            if keep_history {
                h.time_s.push(k * run.h);
                h.theta_rad.push(k / run.n as f64 * run.period);
                h.dte_velocity.push(state.v[0]);
                let p = excitation.at(th);
                h.quasi_static.push(p.e + excitation.force() / p.k);
                h.contact.push(state.contact);
            }
        }
    }
    Ok((r, integ.consistent(state, 0.0)))
}

impl Recorded {
    fn step(&mut self, x: f64, force: f64, contact: ContactState) {
        self.f_max = self.f_max.max(force);
        self.f_min = self.f_min.min(force);
        self.x_min = self.x_min.min(x);
        self.x_max = self.x_max.max(x);
        self.x_sum += x - self.x0;
        self.x_sq += (x - self.x0) * (x - self.x0);
        match contact {
            ContactState::Drive => {}
            ContactState::Separated => self.lost += 1,
            ContactState::Back => {
                self.lost += 1;
                self.back += 1;
            }
        }
    }

    /// The spectra and signatures of the kept samples over `periods` excitation periods.
    fn spectra(&self, run: &Run, periods: usize) -> SpeedSpectra {
        let ex = run.integ.excitation;
        let record = crate::signatures::Record {
            pinion_teeth: ex.pinion_teeth(),
            gear_teeth: ex.gear_teeth(),
            revolutions: periods as f64 * run.period / (2.0 * PI),
        };
        let offset = self.hist.stride as f64 / run.n as f64 * run.period;
        let max_order =
            f64::from(MAP_MESH_HARMONICS * ex.pinion_teeth()) + f64::from(MAX_SIDEBAND) + 1.0;
        let spectrum = |x: &[f64]| {
            (!x.is_empty())
                .then(|| OrderSpectrum::new(x, record.revolutions, offset).truncated(max_order))
        };
        let mut dte = Signature::new(&self.hist.dte, &record, offset);
        dte.spectrum = dte.spectrum.truncated(max_order);
        SpeedSpectra {
            record,
            mesh_force: OrderSpectrum::new(&self.hist.force, record.revolutions, offset)
                .truncated(max_order),
            bearing_force_pinion: spectrum(&self.bearing_pinion),
            bearing_force_gear: spectrum(&self.bearing_gear),
            dte,
        }
    }

    fn result(
        mut self,
        run: &Run,
        settled: Settled,
        periods: usize,
        keep_history: bool,
    ) -> SpeedResult {
        let ex = run.integ.excitation;
        let spectra = self.spectra(run, periods);
        let m = self.total as f64;
        let mean_shift = self.x_sum / m;
        let var = (self.x_sq / m - mean_shift * mean_shift).max(0.0);
        let history = keep_history.then(|| {
            let mut h = std::mem::take(&mut self.hist);
            (h.dte_residual, h.dte_difference) =
                signatures::residual_and_difference(&h.dte, &spectra.record);
            h
        });
        SpeedResult {
            speed_rpm: run.speed_rpm,
            mesh_frequency_hz: f64::from(ex.pinion_teeth()) * run.speed_rpm / 60.0,
            dynamic_factor: self.f_max / ex.force(),
            force_min_n: self.f_min,
            dte_mean_um: (self.x0 + mean_shift) * 1e6,
            dte_pp_um: (self.x_max - self.x_min) * 1e6,
            dte_rms_um: var.sqrt() * 1e6,
            contact_loss_fraction: self.lost as f64 / m,
            back_side_fraction: self.back as f64 / m,
            steady: settled.response_periods.is_some(),
            response_periods: settled.response_periods,
            settling_periods: settled.periods,
            recorded_periods: periods,
            time_step_s: run.h,
            events: self.events,
            dte_condition: spectra.dte.indicators,
            spectra: Some(spectra),
            history,
        }
    }
}

/// How a speed list starts each speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Start {
    /// Every speed from the static solution: separate steady states (parallel over speeds).
    #[default]
    Static,
    /// Every speed from the previous speed's final state, in list order: a run-up for an
    /// ascending list, a run-down for a descending one (serial).
    Continuation,
}

/// Simulates every speed of `speeds_rpm`; the history is kept for the speeds at the indices
/// `history_at`.
pub fn sweep(
    excitation: &Excitation,
    model: &DynamicModel,
    settings: &Settings,
    speeds_rpm: &[f64],
    start: Start,
    history_at: &[usize],
) -> Result<Vec<SpeedResult>, DynamicsError> {
    use rayon::prelude::*;
    match start {
        Start::Static => speeds_rpm
            .par_iter()
            .enumerate()
            .map(|(i, &s)| {
                simulate(
                    excitation,
                    model,
                    settings,
                    s,
                    None,
                    history_at.contains(&i),
                )
                .map(|r| r.0)
            })
            .collect(),
        Start::Continuation => {
            let mut out = Vec::with_capacity(speeds_rpm.len());
            let mut state = None;
            for (i, &s) in speeds_rpm.iter().enumerate() {
                let (r, end) = simulate(
                    excitation,
                    model,
                    settings,
                    s,
                    state,
                    history_at.contains(&i),
                )?;
                out.push(r);
                state = Some(end);
            }
            Ok(out)
        }
    }
}

/// The single-sided amplitude spectrum of a uniformly sampled record (2|X_h|/N, h ≥ 1), with the
/// frequency of each bin (Hz) for sample spacing `dt` (s).
pub fn amplitude_spectrum(samples: &[f64], dt: f64) -> (Vec<f64>, Vec<f64>) {
    let n = samples.len();
    if n < 4 {
        return (Vec::new(), Vec::new());
    }
    let mean = samples.iter().sum::<f64>() / n as f64;
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut input: Vec<f64> = samples.iter().map(|x| x - mean).collect();
    let mut spec = fft.make_output_vec();
    if fft.process(&mut input, &mut spec).is_err() {
        return (Vec::new(), Vec::new());
    }
    let df = 1.0 / (n as f64 * dt);
    (1..spec.len())
        .map(|h| {
            let scale = if 2 * h == n { 1.0 } else { 2.0 };
            (h as f64 * df, scale * spec[h].norm() / n as f64)
        })
        .unzip()
}
