//! Fourier series of K_mesh and the transmission errors over one mesh cycle, for dynamic models
//! (`--export fourier:N`):
//!
//! x(θ) ≈ a₀ + Σ_{h=1}^{N} [a_h cos(h z_p θ) + b_h sin(h z_p θ)],
//!
//! θ the pinion angle (rad) with θ = 0 where a pair enters contact (docs/conventions.md). The
//! coefficients come from the real FFT of the M uniform samples of the cycle:
//! a₀ = X₀/M, a_h = 2 Re X_h / M, b_h = −2 Im X_h / M (X_h = Σ_j x_j e^{−2πi h j / M}).

use serde::Serialize;

/// One harmonic of a series.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Harmonic {
    /// Harmonic number h of the mesh frequency.
    pub h: usize,
    /// Order per pinion revolution, h·z_p.
    pub order_pinion: u64,
    /// Order per gear revolution, h·z_g.
    pub order_gear: u64,
    /// Cosine coefficient a_h.
    pub cos: f64,
    /// Sine coefficient b_h.
    pub sin: f64,
    /// Amplitude sqrt(a_h² + b_h²).
    pub amplitude: f64,
    /// Phase φ_h with a_h cos + b_h sin = amplitude·cos(h z_p θ − φ_h) (rad).
    pub phase_rad: f64,
}

/// A truncated Fourier series of a signal over one mesh cycle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Series {
    /// Mean a₀.
    pub mean: f64,
    /// Harmonics h = 1 … N.
    pub harmonics: Vec<Harmonic>,
}

/// Most harmonics M uniform samples resolve unambiguously: ⌊(M − 1)/2⌋.
pub fn max_harmonics(samples: usize) -> usize {
    samples.saturating_sub(1) / 2
}

/// The first `n` harmonics of `samples` (uniform over one mesh cycle of a pinion with `z_p`
/// teeth meshing with `z_g`). `n` must not exceed [`max_harmonics`].
pub fn series(samples: &[f64], n: usize, z_p: u32, z_g: u32) -> Series {
    let m = samples.len();
    assert!(
        n <= max_harmonics(m),
        "n = {n} exceeds the resolvable harmonics of {m} samples"
    );
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(m);
    let mut input = samples.to_vec();
    let mut out = fft.make_output_vec();
    // Lengths match by construction (make_output_vec), so process cannot fail.
    fft.process(&mut input, &mut out)
        .expect("FFT buffers sized by the planner");
    let mf = m as f64;
    let harmonics = (1..=n)
        .map(|h| {
            let a = 2.0 * out[h].re / mf;
            let b = -2.0 * out[h].im / mf;
            Harmonic {
                h,
                order_pinion: h as u64 * u64::from(z_p),
                order_gear: h as u64 * u64::from(z_g),
                cos: a,
                sin: b,
                amplitude: a.hypot(b),
                phase_rad: b.atan2(a),
            }
        })
        .collect();
    Series {
        mean: out[0].re / mf,
        harmonics,
    }
}

impl Series {
    /// Evaluates the series at pinion angle θ (rad) for a pinion with `z_p` teeth.
    pub fn eval(&self, theta: f64, z_p: u32) -> f64 {
        self.mean
            + self
                .harmonics
                .iter()
                .map(|h| {
                    let x = h.h as f64 * f64::from(z_p) * theta;
                    h.cos * x.cos() + h.sin * x.sin()
                })
                .sum::<f64>()
    }
}

/// One component of a Fourier series over a span of several mesh cycles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpanHarmonic {
    /// Bin b of the discrete Fourier transform over the span.
    pub bin: usize,
    /// Order per pinion revolution, b/P (P pinion revolutions in the span).
    pub order_pinion: f64,
    /// Order per gear revolution, b/G (G gear revolutions in the span).
    pub order_gear: f64,
    /// Cosine coefficient c_b.
    pub cos: f64,
    /// Sine coefficient s_b.
    pub sin: f64,
    /// Amplitude sqrt(c_b² + s_b²).
    pub amplitude: f64,
    /// Phase φ_b with c_b cos + s_b sin = amplitude·cos(o_b θ − φ_b) (rad).
    pub phase_rad: f64,
}

/// A Fourier series over a span of P pinion revolutions:
/// x(θ) ≈ mean + Σ_b [c_b cos(o_b θ) + s_b sin(o_b θ)], o_b = b/P, θ the pinion angle (rad) from
/// the start of the span; from the real FFT of the M uniform samples as in [`series`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpanFourier {
    /// Mean.
    pub mean: f64,
    /// Every bin up to the requested order (sidebands included, however small).
    pub components: Vec<SpanHarmonic>,
}

/// The series of `samples` (uniform over a span of `pinion_revolutions` pinion and
/// `gear_revolutions` gear revolutions) up to order `max_pinion_order` per pinion revolution
/// (bins beyond the resolvable ⌊(M − 1)/2⌋ are left out).
pub fn span_series(
    samples: &[f64],
    max_pinion_order: f64,
    pinion_revolutions: f64,
    gear_revolutions: f64,
) -> SpanFourier {
    let m = samples.len();
    let last = ((max_pinion_order * pinion_revolutions).round() as usize).min(max_harmonics(m));
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(m.max(1));
    let mut input = samples.to_vec();
    input.resize(m.max(1), 0.0);
    let mut out = fft.make_output_vec();
    fft.process(&mut input, &mut out)
        .expect("FFT buffers sized by the planner");
    let mf = m.max(1) as f64;
    let components = (1..=last)
        .map(|b| {
            let c = 2.0 * out[b].re / mf;
            let s = -2.0 * out[b].im / mf;
            SpanHarmonic {
                bin: b,
                order_pinion: b as f64 / pinion_revolutions,
                order_gear: b as f64 / gear_revolutions,
                cos: c,
                sin: s,
                amplitude: c.hypot(s),
                phase_rad: s.atan2(c),
            }
        })
        .collect();
    SpanFourier {
        mean: out[0].re / mf,
        components,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A trigonometric polynomial is reproduced exactly (to round-off) by its own harmonics.
    #[test]
    fn recovers_known_coefficients() {
        let (zp, m) = (20u32, 64usize);
        let cycle = 2.0 * std::f64::consts::PI / f64::from(zp);
        let f = |t: f64| {
            3.0 + 1.5 * (f64::from(zp) * t).cos() - 0.5 * (f64::from(zp) * t).sin()
                + 0.25 * (3.0 * f64::from(zp) * t).cos()
        };
        let samples: Vec<f64> = (0..m).map(|j| f(j as f64 / m as f64 * cycle)).collect();
        let s = series(&samples, 4, zp, 31);
        // Round-off of a 64-point FFT of O(1) values: ~1e-15; 1e-12 leaves a wide margin.
        assert!((s.mean - 3.0).abs() < 1e-12);
        assert!((s.harmonics[0].cos - 1.5).abs() < 1e-12);
        assert!((s.harmonics[0].sin + 0.5).abs() < 1e-12);
        assert!(s.harmonics[1].amplitude < 1e-12);
        assert!((s.harmonics[2].cos - 0.25).abs() < 1e-12);
        assert_eq!(s.harmonics[2].order_pinion, 60);
        assert_eq!(s.harmonics[2].order_gear, 93);
        let t = 0.37 * cycle;
        assert!((s.eval(t, zp) - f(t)).abs() < 1e-12);
    }

    /// Amplitudes agree with the engine's order spectrum (same definition 2|X_h|/M).
    #[test]
    fn matches_engine_order_spectrum() {
        let samples: Vec<f64> = (0..90).map(|j| ((j * j) % 17) as f64).collect();
        let s = series(&samples, 10, 25, 25);
        let o = gearmesh::mesh_cycle::order_spectrum(&samples, 25, 10);
        for (h, o) in s.harmonics.iter().zip(&o) {
            assert_eq!(h.order_pinion, u64::from(o.order));
            assert!((h.amplitude - o.amplitude).abs() < 1e-12 * o.amplitude.max(1.0));
        }
    }
}
