//! The dynamic mesh model against independent truths: the closed-form steady response of the
//! linear oscillator, the quasi-static limit, the primary resonance at sqrt(k_mean/m_e)/(2π),
//! damping, the energy balance of the undamped case, separation with its run-up/run-down jump.

use std::f64::consts::PI;

use gearmesh::dynamics::*;
use gearmesh::{Analysis, InputSpec};

/// Base radius of the synthetic pair (m) and its pinion teeth.
const RB: f64 = 0.02;
const Z: u32 = 40;
/// J = 4e-5 kg·m² on both gears with R_b = 20 mm: m_e = J/(2 R_b²) = 0.05 kg.
const J: f64 = 4.0e-5;
const M_E: f64 = 0.05;

/// One mesh cycle of k(θ) = k0 (1 + ripple cos z θ), e(θ) = amp sin z θ on n samples.
fn synthetic(n: usize, k0: f64, ripple: f64, amp: f64, force: f64) -> Excitation {
    let phase = |j: usize| 2.0 * PI * j as f64 / n as f64;
    let k: Vec<f64> = (0..n)
        .map(|j| k0 * (1.0 + ripple * phase(j).cos()))
        .collect();
    let e: Vec<f64> = (0..n).map(|j| amp * phase(j).sin()).collect();
    let l: Vec<f64> = k.iter().zip(&e).map(|(k, e)| e + force / k).collect();
    Excitation::new(2.0 * PI / f64::from(Z), k, e, l, force, RB, RB, Z).unwrap()
}

fn torsional(damping_ratio: f64, backlash: f64) -> DynamicModel {
    DynamicModel {
        pinion_inertia: J,
        gear_inertia: J,
        damping_ratio,
        backlash,
        bearings: None,
    }
}

/// Pinion speed (rpm) at which the mesh frequency is `ratio` × sqrt(k/m_e)/(2π).
fn speed_at(ratio: f64, k: f64) -> f64 {
    ratio * (k / M_E).sqrt() / (2.0 * PI) * 60.0 / f64::from(Z)
}

fn table1() -> (Analysis, Excitation) {
    let a = Analysis::try_from(&InputSpec::paper_table1()).unwrap();
    let run = a.run().unwrap();
    let ex = Excitation::from_run(a.pair(), a.force(), &run).unwrap();
    (a, ex)
}

#[test]
fn adapter_takes_the_sweep_as_one_period() {
    let (a, ex) = table1();
    let run = a.run().unwrap();
    assert_eq!(ex.samples(), 360);
    assert!((ex.period_angle() - 2.0 * PI / 40.0).abs() < 1e-12);
    assert!((ex.mesh_cycles_per_period() - 1.0).abs() < 1e-12);
    assert!((ex.force() - a.force()).abs() < 1e-12);
    // At the sweep's angles the interpolation returns the samples.
    for i in [0, 17, 359] {
        let p = ex.at(run.points[i].theta);
        assert!((p.k - run.points[i].result.k_mesh).abs() < 1e-6 * p.k);
        assert!((p.lste - run.points[i].result.lste).abs() < 1e-15);
    }
    // Periodic: a period later, the same values.
    let p0 = ex.at(0.3 * ex.period_angle());
    let p1 = ex.at(1.3 * ex.period_angle());
    assert!((p0.k - p1.k).abs() < 1e-6 * p0.k);
}

#[test]
fn linear_steady_response_matches_the_closed_form() {
    // Constant k, e = a sin ωt, ζ = 0.05: m p'' + c(ṗ − ė) + k(p − e) = F has the steady
    // amplitude |P| = a |k + icω| / |k − mω² + icω|. Tolerance 1e-3 relative: Newmark's period
    // error at 360 steps per cycle is (ωh)²/12 ≈ 2.5e-5, the sampled peak-to-peak misses the peak
    // by at most 1 − cos(π/360) = 4e-5 and the 4096-sample interpolation of the sine 3e-7; the
    // amplitude's sensitivity to the frequency is at most ~1/(2ζ) = 10.
    let (k, a, f) = (2.5e8, 0.5e-6, 2000.0);
    let ex = synthetic(4096, k, 0.0, a, f);
    let zeta = 0.05;
    let model = torsional(zeta, 1e-4);
    let c = 2.0 * zeta * (k * M_E).sqrt();
    for ratio in [0.3, 0.9, 1.0, 1.1, 2.5] {
        let n = speed_at(ratio, k);
        let w = 2.0 * PI * f64::from(Z) * n / 60.0;
        let num = k.hypot(c * w);
        let den = (k - M_E * w * w).hypot(c * w);
        let expect = a * num / den;
        let (r, _) = simulate(&ex, &model, &Settings::default(), n, None, false).unwrap();
        assert!(r.steady);
        assert_eq!(r.contact_loss_fraction, 0.0);
        let amp = r.dte_pp_um * 1e-6 / 2.0;
        assert!(
            (amp / expect - 1.0).abs() < 1e-3,
            "ratio {ratio}: {amp:e} vs closed form {expect:e}"
        );
        // The mean is the static deflection F/k (the excitation has zero mean).
        assert!((r.dte_mean_um * 1e-6 - f / k).abs() < 1e-3 * f / k);
        // The order spectrum reads the same amplitude at the mesh order Z, and the phase of
        // H = (k + icω)/(k − mω² + icω) on e = a cos(Zθ − π/2): arg H − π/2 (2e-3 rad: the
        // phase's sensitivity to the frequency error, at most 1/ζ times (ωh)²/12).
        let sp = r.spectra.as_ref().unwrap();
        let h = sp.dte.spectrum.order_step();
        let bin = (f64::from(Z) / h).round() as usize;
        let (amp_s, phase_s) = (sp.dte.spectrum.amplitude(bin), sp.dte.spectrum.phase(bin));
        assert!(
            (amp_s / expect - 1.0).abs() < 1e-3,
            "{amp_s:e} vs {expect:e}"
        );
        let arg_h = (c * w).atan2(k) - (c * w).atan2(k - M_E * w * w);
        let dphi = (phase_s - (arg_h - PI / 2.0) + PI).rem_euclid(2.0 * PI) - PI;
        assert!(dphi.abs() < 2e-3, "ratio {ratio}: phase off by {dphi} rad");
    }
}

#[test]
fn quasi_static_limit_follows_the_lste() {
    // Table 1 at 1 rpm: the mesh period (1.5 s) is 16,000 natural periods; the steepest ramp of
    // the interpolated K_mesh (one sample, 4.2 ms) lasts ~45 natural periods, so the residual
    // ringing after it is ≲ 1/(π·45) of the LSTE jump (~3 µm): 0.02 µm. Tolerances: 0.05 µm on the
    // DTE (0.5 % of the mean LSTE) and 1 % on the dynamic factor.
    let (_, ex) = table1();
    let model = torsional(0.05, 1e-4);
    let settings = Settings {
        revolutions: 1.0 / 40.0,
        ..Settings::default()
    };
    let (r, _) = simulate(&ex, &model, &settings, 1.0, None, true).unwrap();
    let h = r.history.unwrap();
    let worst = h
        .dte
        .iter()
        .zip(&h.quasi_static)
        .map(|(d, q)| (d - q).abs())
        .fold(0.0, f64::max);
    assert!(worst < 0.05e-6, "max |DTE − LSTE| = {worst:e} m");
    assert!(
        (r.dynamic_factor - 1.0).abs() < 0.01,
        "{}",
        r.dynamic_factor
    );
    assert_eq!(r.contact_loss_fraction, 0.0);
    // At the sweep's own angles the quasi-static reference is the engine's LSTE.
    let lste_mean = ex.lste().iter().sum::<f64>() / ex.samples() as f64;
    assert!((r.dte_mean_um * 1e-6 - lste_mean).abs() < 0.01e-6);
}

/// The speed of the largest DTE RMS over a grid, refined by a parabola through the top three.
fn peak(results: &[SpeedResult]) -> (f64, f64) {
    let i = (1..results.len() - 1)
        .max_by(|&a, &b| results[a].dte_rms_um.total_cmp(&results[b].dte_rms_um))
        .unwrap();
    let (x0, x1, x2) = (
        results[i - 1].speed_rpm,
        results[i].speed_rpm,
        results[i + 1].speed_rpm,
    );
    let (y0, y1, y2) = (
        results[i - 1].dte_rms_um,
        results[i].dte_rms_um,
        results[i + 1].dte_rms_um,
    );
    let d = (y0 - 2.0 * y1 + y2) / 2.0;
    let s = (x2 - x0) / 2.0;
    let x = x1 - s * (y2 - y0) / (4.0 * d);
    (x, y1)
}

fn resonance_sweep(zeta: f64) -> (f64, f64, f64) {
    let (_, ex) = table1();
    let model = torsional(zeta, 1e-4);
    let m = modal(&ex, &model);
    let n_r = m.resonance_speeds[0].speed_rpm;
    let speeds: Vec<f64> = (0..=30).map(|i| n_r * (0.85 + 0.01 * i as f64)).collect();
    let rs = sweep(
        &ex,
        &model,
        &Settings::default(),
        &speeds,
        Start::Static,
        &[],
    )
    .unwrap();
    assert!(rs
        .iter()
        .all(|r| r.steady && r.contact_loss_fraction == 0.0));
    let (x, y) = peak(&rs);
    (x, y, n_r)
}

#[test]
fn primary_resonance_lies_at_the_mesh_mode_frequency() {
    // Table 1 pair, J = 4e-5 kg·m² on both gears, ζ = 0.1 (the teeth stay in contact):
    // f_n = sqrt(k_mean/m_e)/(2π) = 10.67 kHz, the primary resonance at n = 60 f_n / z_p =
    // 16,001 rpm. The DTE RMS peaks at 0.972 of it (15,554 rpm): the damped peak sits
    // sqrt(1 − 2ζ²) = 0.99 lower, and the ±17 % stiffness ripple with its jumps softens the mode
    // further. Tolerance 4 %.
    let (x, _, n_r) = resonance_sweep(0.1);
    println!(
        "peak {x:.0} rpm, formula {n_r:.0} rpm, ratio {:.4}",
        x / n_r
    );
    assert!((x / n_r - 1.0).abs() < 0.04, "peak {x} rpm vs {n_r} rpm");
    assert!(x < n_r, "the softened, damped peak lies below the formula");
}

#[test]
fn more_damping_lowers_the_resonant_response() {
    let (_, y1, _) = resonance_sweep(0.1);
    let (_, y2, _) = resonance_sweep(0.15);
    let (_, y3, _) = resonance_sweep(0.2);
    println!("peaks {y1} {y2} {y3}");
    assert!(y1 > y2 && y2 > y3);
    // Linear theory: the resonant amplitude scales as 1/ζ (ratio 2 from 0.1 to 0.2).
    assert!((y1 / y3) > 1.6 && (y1 / y3) < 2.4, "{}", y1 / y3);
}

#[test]
fn undamped_linear_case_balances_energy() {
    // ζ = 0, drive-side contact throughout: E = ½ m v² + ½ k (p − e)² − F p changes only by the
    // work of the time-varying excitation, dE/dt = ½ k̇ d² − k d ė (d = p − e). Newmark's average
    // acceleration conserves E exactly when k and e are constant (round-off: 1e-9 of ½ k δ_s²);
    // with k and e varying the trapezoid-rule balance closes as h² (ratio ≥ 3 on halving h).
    let (k0, f) = (2.5e8, 2000.0);
    let residual = |ripple: f64, amp: f64, steps: usize| {
        let ex = synthetic(4096, k0, ripple, amp, f);
        let model = torsional(0.0, 1e-4);
        let settings = Settings {
            steps_per_mesh_cycle: steps,
            revolutions: 10.0 / 40.0,
            max_settling_revolutions: 1e-3,
            ..Settings::default()
        };
        let n = speed_at(0.7, k0);
        let (r, _) = simulate(&ex, &model, &settings, n, None, true).unwrap();
        assert_eq!(r.contact_loss_fraction, 0.0);
        let h = r.history.unwrap();
        assert_eq!(h.stride, 1);
        let omega = n * PI / 30.0;
        // The excitation's analytic form (its 4096-sample interpolation differs by ~(2π/4096)²/8
        // = 3e-7 relative; the interpolant's one-sided slopes would bias the power by half a
        // sample, ~1e-3, whatever h).
        let zf = f64::from(Z);
        let at = |i: usize| {
            let th = h.theta_rad[i];
            let (k, dk) = (
                k0 * (1.0 + ripple * (zf * th).cos()),
                -k0 * ripple * zf * (zf * th).sin(),
            );
            let (e, de) = (amp * (zf * th).sin(), amp * zf * (zf * th).cos());
            let d = h.dte[i] - e;
            let energy = 0.5 * M_E * h.dte_velocity[i].powi(2) + 0.5 * k * d * d - f * h.dte[i];
            let power = 0.5 * dk * omega * d * d - k * d * de * omega;
            (energy, power)
        };
        let dt = h.time_s[1] - h.time_s[0];
        let (e0, mut g_prev) = at(0);
        let mut work = 0.0;
        let mut worst: f64 = 0.0;
        for i in 1..h.dte.len() {
            let (e, g) = at(i);
            work += 0.5 * dt * (g_prev + g);
            g_prev = g;
            worst = worst.max((e - e0 - work).abs());
        }
        worst / (0.5 * k0 * (f / k0).powi(2))
    };
    let constant = residual(0.0, 0.0, 256);
    assert!(constant < 1e-9, "constant k: {constant:e}");
    let coarse = residual(0.2, 1e-6, 256);
    let fine = residual(0.2, 1e-6, 512);
    println!("energy residual {coarse:e} → {fine:e}");
    assert!(coarse < 2e-4, "{coarse:e}");
    assert!(coarse / fine > 3.0, "order: {coarse:e} / {fine:e}");
}

#[test]
fn separation_and_the_jump_between_run_up_and_run_down() {
    // The case: constant k = 2.5e8 N/m, NSTE = 2 µm sin(z θ) (a quarter of the static deflection
    // F/k = 8 µm), ζ = 0.02, backlash 100 µm, m_e = 0.05 kg. Near resonance the linear response
    // (≈ a/(2ζ) = 50 µm) would exceed F/k, so the teeth separate and the softening backlash law
    // bends the resonance to lower speeds: the run-down (from above, continuation) stays on the
    // large-amplitude branch below the speed where the run-up (from below) is still on the small
    // one. Far from resonance both agree.
    let (k, f) = (2.5e8, 2000.0);
    let ex = synthetic(1024, k, 0.0, 2e-6, f);
    let model = torsional(0.02, 1e-4);
    let up: Vec<f64> = (0..=50)
        .map(|i| speed_at(0.3 + 0.02 * i as f64, k))
        .collect();
    let down: Vec<f64> = up.iter().rev().copied().collect();
    let s = Settings::default();
    let ru = sweep(&ex, &model, &s, &up, Start::Continuation, &[]).unwrap();
    let mut rd = sweep(&ex, &model, &s, &down, Start::Continuation, &[]).unwrap();
    rd.reverse();
    for (a, b) in ru.iter().zip(&rd) {
        println!(
            "{:.3} up pp {:.3} loss {:.3} | down pp {:.3} loss {:.3} {} {}",
            a.mesh_frequency_hz / ((k / M_E).sqrt() / (2.0 * PI)),
            a.dte_pp_um,
            a.contact_loss_fraction,
            b.dte_pp_um,
            b.contact_loss_fraction,
            a.steady,
            b.steady
        );
    }
    assert!(ru.iter().any(|r| r.contact_loss_fraction > 0.05));
    let jump = ru
        .iter()
        .zip(&rd)
        .map(|(a, b)| (b.dte_pp_um - a.dte_pp_um) / a.dte_pp_um)
        .fold(0.0, f64::max);
    assert!(jump > 0.5, "largest branch difference {jump}");
    for i in [0, ru.len() - 1] {
        assert!((ru[i].dte_pp_um / rd[i].dte_pp_um - 1.0).abs() < 1e-3);
    }
}

/// A complex number for the frequency-response oracle.
#[derive(Clone, Copy)]
struct C(f64, f64);
impl C {
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn sub(self, o: C) -> C {
        C(self.0 - o.0, self.1 - o.1)
    }
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    fn abs(self) -> f64 {
        self.0.hypot(self.1)
    }
}

fn det3(m: &[[C; 3]; 3]) -> C {
    let t = |a: C, b: C, c: C, d: C| a.mul(b).sub(c.mul(d));
    m[0][0]
        .mul(t(m[1][1], m[2][2], m[1][2], m[2][1]))
        .sub(m[0][1].mul(t(m[1][0], m[2][2], m[1][2], m[2][0])))
        .add(m[0][2].mul(t(m[1][0], m[2][1], m[1][1], m[2][0])))
}

#[test]
fn bearing_model_matches_its_frequency_response() {
    // Constant k, e = a sin ωt, bearings k_b = 5e8 N/m, m_p = 0.2 kg, m_g = 0.5 kg, ζ = 0.05,
    // ζ_b = 0.02: the steady DTE amplitude is |Q_0| of [K − ω²M + iωC] Q = w (k + iωc) a
    // (Cramer's rule), K = K_b + k w wᵀ, C = C_b + c w wᵀ, w = (1, 1, −1). Tolerance 2e-3
    // relative: Newmark's period error at ≥ 360 steps per cycle and ≥ 32 per period of the
    // highest mode, times the amplitude's sensitivity near the modes (1/(2ζ_b) = 25 at most).
    let (k, a, f) = (2.5e8, 0.3e-6, 2000.0);
    let ex = synthetic(4096, k, 0.0, a, f);
    let (kb, mp, mg, zeta, zb) = (5e8, 0.2, 0.5, 0.05, 0.02);
    let model = DynamicModel {
        bearings: Some(Bearings {
            stiffness: kb,
            damping_ratio: zb,
            pinion_mass: mp,
            gear_mass: mg,
        }),
        ..torsional(zeta, 1e-4)
    };
    let m = [M_E, mp, mg];
    let w = [1.0, 1.0, -1.0];
    let c = 2.0 * zeta * (k * M_E).sqrt();
    let cb = [
        0.0,
        2.0 * zb * (kb * mp).sqrt(),
        2.0 * zb * (kb * mg).sqrt(),
    ];
    let kbv = [0.0, kb, kb];
    let modal = modal(&ex, &model);
    assert_eq!(modal.natural_frequencies_hz.len(), 3);
    for ratio in [0.3, 0.8, 1.0, 1.6] {
        let n = speed_at(ratio, k);
        let om = 2.0 * PI * f64::from(Z) * n / 60.0;
        let mut dyn_m = [[C(0.0, 0.0); 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let diag = if i == j {
                    C(kbv[i] - om * om * m[i], om * cb[i])
                } else {
                    C(0.0, 0.0)
                };
                dyn_m[i][j] = diag.add(C(k * w[i] * w[j], om * c * w[i] * w[j]));
            }
        }
        let rhs: Vec<C> = (0..3).map(|i| C(k * w[i] * a, om * c * w[i] * a)).collect();
        let mut num = dyn_m;
        for i in 0..3 {
            num[i][0] = rhs[i];
        }
        let expect = det3(&num).div(det3(&dyn_m)).abs();
        let (r, _) = simulate(&ex, &model, &Settings::default(), n, None, false).unwrap();
        assert!(r.steady);
        assert_eq!(r.contact_loss_fraction, 0.0);
        let amp = r.dte_pp_um * 1e-6 / 2.0;
        assert!(
            (amp / expect - 1.0).abs() < 2e-3,
            "ratio {ratio}: {amp:e} vs frequency response {expect:e}"
        );
        // The pinion bearing force (k_b + iω c_b) Y_p at the mesh order, Y_p by Cramer's rule.
        let mut num_p = dyn_m;
        for i in 0..3 {
            num_p[i][1] = rhs[i];
        }
        let y_p = det3(&num_p).div(det3(&dyn_m)).abs();
        let bearing = y_p * kb.hypot(om * cb[1]);
        let sp = r.spectra.as_ref().unwrap();
        let bin = (f64::from(Z) / sp.mesh_force.order_step()).round() as usize;
        let got = sp.bearing_force_pinion.as_ref().unwrap().amplitude(bin);
        assert!(
            (got / bearing - 1.0).abs() < 2e-3,
            "ratio {ratio}: bearing force {got} vs {bearing} N"
        );
        // The mean DTE includes the bearings' static deflections: F/k + 2F/k_b.
        let mean = f / k + 2.0 * f / kb;
        assert!((r.dte_mean_um * 1e-6 / mean - 1.0).abs() < 1e-3);
    }
}
