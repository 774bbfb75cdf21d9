//! Order spectra and the gear condition indicators of a periodic record (docs/model.md §27).
//!
//! A record is a signal sampled uniformly in pinion angle over a whole number of its periods
//! (the quasi-static TE of a revolution or a hunting period, or a steady dynamic response), so
//! its discrete Fourier bins fall exactly on orders `h / revolutions` of the pinion speed and no
//! window is needed; the record plays the part of the time-synchronous average (TSA) of the
//! condition-monitoring literature.
//!
//! - [`OrderSpectrum`]: one-sided amplitudes and phases, x(θ) = x̄ + Σ A_h cos(o_h θ + φ_h) with
//!   o_h the order of bin h and θ the pinion angle from the record's start.
//! - The *regular* components (Stewart 1977; Zakrajsek, Townsend & Decker 1993, NASA TM-105950;
//!   Lebold et al. 2000): the mesh order z_p and its harmonics, and the shaft orders 1 and 2 of
//!   each gear. The *residual* signal removes them; the *difference* signal removes as well the
//!   first-order sidebands (m z_p ± 1 and m z_p ± z_p/z_g) of every mesh harmonic.
//! - FM0 = peak-to-peak of the record / Σ_m A(m z_p); FM4 = kurtosis of the difference signal;
//!   NA4 = kurtosis of the residual signal, N Σ(r − r̄)⁴ / (Σ(r − r̄)²)², with the variance of
//!   the one steady record (Zakrajsek et al. 1993 average it over the records of a run, which
//!   are all equal for a steady response). A Gaussian signal gives 3, a sine 1.5.
//! - Sidebands f_m ± k f_r of both shafts, k ≤ [`MAX_SIDEBAND`], at each of the first
//!   [`SIDEBAND_HARMONICS`] mesh harmonics.

use realfft::num_complex::Complex64;

/// Sidebands reported on each side of a mesh harmonic (k = 1 … MAX_SIDEBAND).
pub const MAX_SIDEBAND: i32 = 10;
/// Mesh harmonics whose sidebands are reported.
pub const SIDEBAND_HARMONICS: u32 = 3;
/// Shaft orders of each gear counted as regular (the 1× and 2× of imbalance and misalignment).
pub const SHAFT_HARMONICS: u32 = 2;
/// A residual below this fraction of the record's own RMS is numerical noise: its kurtosis is
/// not defined (a mesh-periodic signal has no residual).
pub const RESIDUAL_FLOOR: f64 = 1e-9;

/// The gear pair of a record: tooth numbers and the record's length in pinion revolutions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Record {
    /// Pinion teeth z_p.
    pub pinion_teeth: u32,
    /// Gear teeth z_g.
    pub gear_teeth: u32,
    /// Pinion revolutions the samples cover (the bin spacing is 1/revolutions orders).
    pub revolutions: f64,
}

impl Record {
    /// The bin of pinion order `order`, when it lies on the record's grid.
    pub fn bin(&self, order: f64) -> Option<usize> {
        let h = order * self.revolutions;
        let r = h.round();
        ((h - r).abs() < 1e-6 * self.revolutions.max(1.0) && r >= 0.0).then_some(r as usize)
    }

    /// The mesh order z_p.
    pub fn mesh_order(&self) -> f64 {
        f64::from(self.pinion_teeth)
    }

    /// The gear's shaft order z_p / z_g.
    pub fn gear_order(&self) -> f64 {
        f64::from(self.pinion_teeth) / f64::from(self.gear_teeth)
    }
}

/// The one-sided amplitude and phase spectrum of a record.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderSpectrum {
    order_step: f64,
    bins: Vec<Complex64>,
}

impl OrderSpectrum {
    /// The spectrum of `samples` spread uniformly over `revolutions` pinion revolutions, the
    /// first sample at pinion angle `offset_rad` (phases refer to θ = 0). Bin h is 2 X_h / N
    /// (X_N/2 / N at Nyquist), so its modulus is the amplitude of the order's cosine.
    pub fn new(samples: &[f64], revolutions: f64, offset_rad: f64) -> Self {
        let raw = forward(samples).unwrap_or_default();
        Self::from_raw(&raw, samples.len(), revolutions, offset_rad)
    }

    /// The spectrum from the raw transform X_h of `n` samples.
    fn from_raw(raw: &[Complex64], n: usize, revolutions: f64, offset_rad: f64) -> Self {
        let order_step = 1.0 / revolutions;
        let bins = raw
            .iter()
            .enumerate()
            .map(|(h, b)| {
                let scale = if h == 0 || 2 * h == n { 1.0 } else { 2.0 } / n as f64;
                let turn = -(h as f64) * order_step * offset_rad;
                b * scale * Complex64::from_polar(1.0, turn)
            })
            .collect();
        Self { order_step, bins }
    }

    /// The bins up to pinion order `max_order`.
    pub fn truncated(mut self, max_order: f64) -> Self {
        let keep = (max_order / self.order_step).floor() as usize + 1;
        self.bins.truncate(keep);
        self
    }

    /// Orders between bins (1 / revolutions).
    pub fn order_step(&self) -> f64 {
        self.order_step
    }

    /// Bins 0 … N/2 (bin 0 is the mean).
    pub fn len(&self) -> usize {
        self.bins.len()
    }

    /// True for a record too short to transform.
    pub fn is_empty(&self) -> bool {
        self.bins.is_empty()
    }

    /// The order of bin h.
    pub fn order(&self, h: usize) -> f64 {
        h as f64 * self.order_step
    }

    /// The amplitude A_h of bin h (0 past the last bin).
    pub fn amplitude(&self, h: usize) -> f64 {
        self.bins.get(h).map_or(0.0, |b| b.norm())
    }

    /// The phase φ_h of bin h (rad): x contains A_h cos(o_h θ + φ_h).
    pub fn phase(&self, h: usize) -> f64 {
        self.bins.get(h).map_or(0.0, |b| b.arg())
    }

    /// The amplitude at pinion order `order`: its bin's when the order lies on the grid, 0
    /// otherwise (a record of whole periods has no content between its bins).
    pub fn amplitude_at(&self, record: &Record, order: f64) -> f64 {
        record.bin(order).map_or(0.0, |h| self.amplitude(h))
    }
}

type Planner = realfft::RealFftPlanner<f64>;

thread_local! {
    /// Each thread's planner: its plans (one per record length) are made once and reused by
    /// every later record of that length (every speed of a sweep has the same length).
    static PLANNER: std::cell::RefCell<Planner> = std::cell::RefCell::new(Planner::new());
}

fn forward(samples: &[f64]) -> Option<Vec<Complex64>> {
    let n = samples.len();
    if n < 4 {
        return None;
    }
    let fft = PLANNER.with(|p| p.borrow_mut().plan_fft_forward(n));
    let mut input = samples.to_vec();
    let mut spec = fft.make_output_vec();
    fft.process(&mut input, &mut spec).ok()?;
    Some(spec)
}

fn inverse(mut spec: Vec<Complex64>, n: usize) -> Option<Vec<f64>> {
    let ifft = PLANNER.with(|p| p.borrow_mut().plan_fft_inverse(n));
    spec[0].im = 0.0;
    if n % 2 == 0 {
        if let Some(last) = spec.last_mut() {
            last.im = 0.0;
        }
    }
    let mut out = ifft.make_output_vec();
    ifft.process(&mut spec, &mut out).ok()?;
    Some(out.into_iter().map(|x| x / n as f64).collect())
}

/// Which regular components a filtered signal removes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Filtered {
    /// The residual: mesh harmonics and the shaft orders removed.
    Residual,
    /// The difference: the residual with the first-order sidebands removed too.
    Difference,
}

/// The bins the `kind` signal of `record` removes (besides the mean), up to bin `last`.
fn removed_bins(record: &Record, kind: Filtered, last: usize) -> Vec<usize> {
    let mut orders = Vec::new();
    let (zp, gear) = (record.mesh_order(), record.gear_order());
    for s in 1..=SHAFT_HARMONICS {
        orders.push(f64::from(s));
        orders.push(f64::from(s) * gear);
    }
    let top = last as f64 / record.revolutions;
    let mut m = 1.0;
    while m * zp <= top + 1.0 {
        orders.push(m * zp);
        if kind == Filtered::Difference {
            orders.extend([m * zp - 1.0, m * zp + 1.0, m * zp - gear, m * zp + gear]);
        }
        m += 1.0;
    }
    orders
        .into_iter()
        .filter_map(|o| record.bin(o))
        .filter(|&h| h <= last)
        .collect()
}

/// The residual or difference signal of `samples` (the record of `record`), its mean removed.
pub fn filtered(samples: &[f64], record: &Record, kind: Filtered) -> Vec<f64> {
    match forward(samples) {
        Some(raw) => filter_raw(&raw, samples.len(), record, kind),
        None => vec![0.0; samples.len()],
    }
}

/// The residual and the difference signal of `samples` from one forward transform.
pub fn residual_and_difference(samples: &[f64], record: &Record) -> (Vec<f64>, Vec<f64>) {
    let n = samples.len();
    match forward(samples) {
        Some(raw) => (
            filter_raw(&raw, n, record, Filtered::Residual),
            filter_raw(&raw, n, record, Filtered::Difference),
        ),
        None => (vec![0.0; n], vec![0.0; n]),
    }
}

/// The `kind` signal from the raw transform of `n` samples.
fn filter_raw(raw: &[Complex64], n: usize, record: &Record, kind: Filtered) -> Vec<f64> {
    let mut spec = raw.to_vec();
    let last = spec.len() - 1;
    spec[0] = Complex64::new(0.0, 0.0);
    for h in removed_bins(record, kind, last) {
        spec[h] = Complex64::new(0.0, 0.0);
    }
    inverse(spec, n).unwrap_or_else(|| vec![0.0; n])
}

/// Kurtosis N Σ(x − x̄)⁴ / (Σ(x − x̄)²)² (Gaussian 3, sine 1.5); None for fewer than four
/// samples or a signal below `floor` RMS.
pub fn kurtosis(x: &[f64], floor: f64) -> Option<f64> {
    let n = x.len();
    if n < 4 {
        return None;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let (m2, m4) = x.iter().fold((0.0, 0.0), |(s2, s4), v| {
        let d = (v - mean) * (v - mean);
        (s2 + d, s4 + d * d)
    });
    let rms = (m2 / n as f64).sqrt();
    (rms > floor && rms.is_finite()).then(|| n as f64 * m4 / (m2 * m2))
}

fn rms(x: &[f64]) -> f64 {
    let n = x.len().max(1) as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n).sqrt()
}

/// One sideband f = m f_m + k f_r of one shaft.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Sideband {
    /// The shaft whose rate modulates: "pinion" or "gear".
    pub shaft: &'static str,
    /// Mesh harmonic m.
    pub mesh_harmonic: u32,
    /// Sideband number k (−MAX_SIDEBAND … MAX_SIDEBAND, not 0).
    pub sideband: i32,
    /// Pinion order m z_p + k (z_p/z_g for the gear).
    pub order: f64,
    /// Amplitude (the record's unit).
    pub amplitude: f64,
    /// Amplitude of the mesh harmonic m (the record's unit).
    pub mesh_amplitude: f64,
}

/// The condition indicators of a record.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Indicators {
    /// FM0 = peak-to-peak / Σ mesh-harmonic amplitudes (Stewart 1977).
    pub fm0: Option<f64>,
    /// FM4 = kurtosis of the difference signal (Stewart 1977).
    pub fm4: Option<f64>,
    /// NA4 = kurtosis of the residual signal (Zakrajsek, Townsend & Decker 1993).
    pub na4: Option<f64>,
    /// RMS of the residual signal (the record's unit).
    pub residual_rms: f64,
    /// RMS of the difference signal (the record's unit).
    pub difference_rms: f64,
    /// Σ_k≤10 of the pinion-rate sidebands of the first mesh harmonic over its amplitude.
    pub sideband_level_pinion: Option<f64>,
    /// The same for the gear-rate sidebands.
    pub sideband_level_gear: Option<f64>,
}

/// Every condition signature of one record: its spectrum, sidebands and indicators.
#[derive(Debug, Clone, PartialEq)]
pub struct Signature {
    /// The order spectrum.
    pub spectrum: OrderSpectrum,
    /// Sidebands of both shafts at the first [`SIDEBAND_HARMONICS`] mesh harmonics.
    pub sidebands: Vec<Sideband>,
    /// FM0, FM4, NA4 and the sideband levels.
    pub indicators: Indicators,
}

impl Signature {
    /// The signature of `samples` (a record of `record`, first sample at `offset_rad`).
    pub fn new(samples: &[f64], record: &Record, offset_rad: f64) -> Self {
        // One forward transform for the spectrum and both filtered signals.
        let n = samples.len();
        let raw = forward(samples).unwrap_or_default();
        let spectrum = OrderSpectrum::from_raw(&raw, n, record.revolutions, offset_rad);
        let sidebands = sidebands(&spectrum, record);
        let filter = |kind| match raw.is_empty() {
            true => vec![0.0; n],
            false => filter_raw(&raw, n, record, kind),
        };
        let residual = filter(Filtered::Residual);
        let difference = filter(Filtered::Difference);
        let indicators = indicators(
            samples,
            &spectrum,
            &sidebands,
            &residual,
            &difference,
            record,
        );
        Self {
            spectrum,
            sidebands,
            indicators,
        }
    }
}

fn sidebands(s: &OrderSpectrum, record: &Record) -> Vec<Sideband> {
    let mut out = Vec::new();
    for (shaft, rate) in [("pinion", 1.0), ("gear", record.gear_order())] {
        for m in 1..=SIDEBAND_HARMONICS {
            let centre = f64::from(m) * record.mesh_order();
            let mesh_amplitude = s.amplitude_at(record, centre);
            for k in (-MAX_SIDEBAND..=MAX_SIDEBAND).filter(|&k| k != 0) {
                let order = centre + f64::from(k) * rate;
                if order <= 0.0 {
                    continue;
                }
                out.push(Sideband {
                    shaft,
                    mesh_harmonic: m,
                    sideband: k,
                    order,
                    amplitude: s.amplitude_at(record, order),
                    mesh_amplitude,
                });
            }
        }
    }
    out
}

fn indicators(
    samples: &[f64],
    s: &OrderSpectrum,
    sidebands: &[Sideband],
    residual: &[f64],
    difference: &[f64],
    record: &Record,
) -> Indicators {
    let floor = RESIDUAL_FLOOR * rms(samples).max(f64::MIN_POSITIVE);
    let top = s.order(s.len().saturating_sub(1));
    let mesh_sum: f64 = (1..)
        .map(|m| f64::from(m) * record.mesh_order())
        .take_while(|&o| o <= top)
        .map(|o| s.amplitude_at(record, o))
        .sum();
    let (lo, hi) = samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let level = |shaft: &str| {
        let first: Vec<&Sideband> = sidebands
            .iter()
            .filter(|b| b.shaft == shaft && b.mesh_harmonic == 1)
            .collect();
        let mesh = first.first().map_or(0.0, |b| b.mesh_amplitude);
        (mesh > floor).then(|| first.iter().map(|b| b.amplitude).sum::<f64>() / mesh)
    };
    Indicators {
        fm0: (mesh_sum > floor && samples.len() >= 4).then(|| (hi - lo) / mesh_sum),
        fm4: kurtosis(difference, floor),
        na4: kurtosis(residual, floor),
        residual_rms: rms(residual),
        difference_rms: rms(difference),
        sideband_level_pinion: level("pinion"),
        sideband_level_gear: level("gear"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const REC: Record = Record {
        pinion_teeth: 20,
        gear_teeth: 40,
        revolutions: 2.0,
    };

    /// Samples of `f(θ)` over the record, N per revolution, endpoint excluded.
    fn sample(per_rev: usize, f: impl Fn(f64) -> f64) -> Vec<f64> {
        let n = per_rev * REC.revolutions as usize;
        (0..n)
            .map(|i| f(i as f64 / per_rev as f64 * 2.0 * PI))
            .collect()
    }

    #[test]
    fn spectrum_reads_amplitude_and_phase_of_each_order() {
        // x = 1 + 3 cos(20θ + 0.4) + 0.5 cos(21θ − 1) + 0.25 cos(19.5θ): exact bins, exact values.
        let x = sample(512, |t| {
            1.0 + 3.0 * (20.0 * t + 0.4).cos()
                + 0.5 * (21.0 * t - 1.0).cos()
                + 0.25 * (19.5 * t).cos()
        });
        let s = OrderSpectrum::new(&x, REC.revolutions, 0.0);
        assert_eq!(s.order_step(), 0.5);
        let h = REC.bin(20.0).unwrap();
        assert!((s.amplitude(h) - 3.0).abs() < 1e-12);
        assert!((s.phase(h) - 0.4).abs() < 1e-12);
        assert!((s.amplitude_at(&REC, 21.0) - 0.5).abs() < 1e-12);
        assert!((s.phase(REC.bin(21.0).unwrap()) + 1.0).abs() < 1e-12);
        assert!((s.amplitude_at(&REC, 19.5) - 0.25).abs() < 1e-12);
        assert!((s.amplitude(0) - 1.0).abs() < 1e-12);
        assert!(s.amplitude_at(&REC, 20.25).abs() < 1e-15, "off the grid: 0");
    }

    #[test]
    fn an_offset_record_keeps_the_phase_referred_to_zero() {
        // The same signal sampled from θ0 = 0.1 rad: the phase still refers to θ = 0.
        let theta0 = 0.1;
        let x: Vec<f64> = (0..1024)
            .map(|i| {
                let t = theta0 + i as f64 / 512.0 * 2.0 * PI;
                (20.0 * t + 0.4).cos()
            })
            .collect();
        let s = OrderSpectrum::new(&x, 2.0, theta0);
        assert!((s.phase(REC.bin(20.0).unwrap()) - 0.4).abs() < 1e-10);
    }

    #[test]
    fn kurtosis_of_a_sine_is_three_halves() {
        // E[sin⁴]/E[sin²]² = (3/8)/(1/4) = 1.5 over whole periods.
        let x = sample(256, |t| (3.0 * t).sin());
        assert!((kurtosis(&x, 0.0).unwrap() - 1.5).abs() < 1e-12);
        assert_eq!(kurtosis(&[0.0; 16], 1e-12), None);
    }

    #[test]
    fn the_residual_of_a_mesh_periodic_signal_is_empty() {
        // Mesh harmonics and shaft 1×/2× only: NA4 and FM4 undefined, FM0 = pp / ΣA.
        let x = sample(512, |t| {
            (20.0 * t).cos() + 0.3 * (40.0 * t + 1.0).cos() + 0.2 * t.cos()
        });
        let sig = Signature::new(&x, &REC, 0.0);
        assert!(sig.indicators.residual_rms < 1e-12);
        assert_eq!(sig.indicators.na4, None);
        assert_eq!(sig.indicators.fm4, None);
        let (lo, hi) = x
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
        let fm0 = sig.indicators.fm0.unwrap();
        assert!((fm0 - (hi - lo) / 1.3).abs() < 1e-9, "{fm0}");
    }

    #[test]
    fn the_difference_removes_first_order_sidebands_the_residual_keeps_them() {
        // Mesh + sidebands at 20 ± 1 (pinion) and 20 ± 0.5 (gear) + an order-7 tone.
        let x = sample(512, |t| {
            (20.0 * t).cos()
                + 0.1 * (21.0 * t).cos()
                + 0.1 * (19.0 * t).cos()
                + 0.05 * (20.5 * t).cos()
                + 0.02 * (7.0 * t).cos()
        });
        let r = filtered(&x, &REC, Filtered::Residual);
        let d = filtered(&x, &REC, Filtered::Difference);
        // Residual: 0.1, 0.1, 0.05, 0.02 cosines left: RMS² = Σ A²/2.
        let r_rms = ((0.01 + 0.01 + 0.0025 + 0.0004) / 2.0_f64).sqrt();
        assert!((rms(&r) - r_rms).abs() < 1e-12);
        assert!((rms(&d) - 0.02 / 2.0_f64.sqrt()).abs() < 1e-12);
        let sig = Signature::new(&x, &REC, 0.0);
        let lp = sig.indicators.sideband_level_pinion.unwrap();
        assert!((lp - 0.2).abs() < 1e-12, "{lp}");
        let lg = sig.indicators.sideband_level_gear.unwrap();
        // Gear rate 0.5: sidebands at 20 ± 0.5k: 20.5 (0.05), 21 (0.1), 19 (0.1).
        assert!((lg - 0.25).abs() < 1e-12, "{lg}");
    }

    #[test]
    fn an_impulse_once_per_revolution_raises_fm4_and_na4() {
        // A local dip (a cracked tooth's pass) on a mesh sine: kurtosis far above a sine's.
        let x = sample(512, |t| {
            let dip = (-((t % (2.0 * PI)) - 1.0).powi(2) / 0.002).exp();
            (20.0 * t).cos() - 0.5 * dip
        });
        let i = Signature::new(&x, &REC, 0.0).indicators;
        assert!(i.fm4.unwrap() > 5.0, "{:?}", i.fm4);
        assert!(i.na4.unwrap() > 5.0, "{:?}", i.na4);
    }
}
