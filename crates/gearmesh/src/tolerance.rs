//! Tolerance studies: seeded Monte Carlo over the deviations (tip-relief amplitude and length,
//! profile-error amplitudes and phases), each drawn from a uniform or a band-truncated normal
//! distribution, reporting per sample and as a distribution the LSTE peak-to-peak and the K_mesh
//! mean and ripple. This is how a relief robust to manufacturing scatter is chosen.
//!
//! Determinism and independence: sample k draws from stream k of a ChaCha8 generator keyed by the
//! seed ([`SampleStream`]): the streams of one key are disjoint keystreams of the ChaCha block
//! function (Bernstein 2008), independent by construction rather than by a seed mix, so no sample
//! re-uses another's numbers. The results do not depend on the order of evaluation; the parallel
//! run ([`crate::monte_carlo`], rayon) is bit-identical to the serial one.

use serde::{Deserialize, Serialize};

use crate::deviations::Deviations;
use crate::geometry::{GearPair, Side};
use crate::mesh_cycle::{Span, Sweep};
use crate::problems::InputProblem;

/// A distribution of one varied parameter, in the parameter's own unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "distribution", rename_all = "lowercase", deny_unknown_fields)]
pub enum Distribution {
    /// Uniform on [low, high].
    Uniform {
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// Per-tooth single pitch deviations from the ISO 1328-1:2013 tolerance class `class`
    /// (1 … 11): normal with mean 0 and std = f_pT/3, truncated to ±f_pT (a capable process:
    /// the tolerance is 3σ), f_pT from [`iso1328_single_pitch_tolerance_um`]. Only for
    /// `{gear}.pitch_deviation.single_um`.
    Iso1328 {
        /// Tolerance class A (1 … 11).
        class: u32,
    },
    /// Normal N(mean, std²) truncated to [low, high] (by rejection).
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation (> 0).
        std: f64,
        /// Lower end of the band.
        low: f64,
        /// Upper end of the band.
        high: f64,
    },
}

impl Distribution {
    fn band(&self) -> (f64, f64) {
        match *self {
            Self::Uniform { low, high } | Self::Normal { low, high, .. } => (low, high),
            // Resolved against the gear by `ToleranceStudy::new` (see `resolve_iso`).
            Self::Iso1328 { .. } => (-1.0, 1.0),
        }
    }

    fn sample(&self, rng: &mut SampleStream) -> f64 {
        match *self {
            Self::Uniform { low, high } => low + (high - low) * rng.uniform(),
            // Replaced by the equivalent normal in `ToleranceStudy::new`; never sampled as such.
            Self::Iso1328 { .. } => 0.0,
            Self::Normal {
                mean,
                std,
                low,
                high,
            } => {
                // Rejection keeps the exact truncated normal. The band is validated to hold at
                // least MIN_NORMAL_BAND_MASS of the probability, so the expected number of tries
                // is ≤ 1/MIN_NORMAL_BAND_MASS = 1000 and the chance that MAX_REJECTION_TRIES all
                // fail is ≤ (1 − 10⁻³)^(10⁷) ≈ e^(−10⁴): the clamp below is never reached.
                for _ in 0..MAX_REJECTION_TRIES {
                    let v = mean + std * rng.normal();
                    if (low..=high).contains(&v) {
                        return v;
                    }
                }
                mean.clamp(low, high)
            }
        }
    }
}

/// Least probability mass Φ((high − mean)/std) − Φ((low − mean)/std) that the band of a
/// normal distribution must hold. A band with less is almost never drawn from: the study would
/// sample the tail of a distribution the user did not mean (a band placed by mistake far from
/// the mean), and rejection sampling would need more than 1000 tries per draw. Refused, with the
/// mass in the message; use a uniform distribution for such a band.
pub const MIN_NORMAL_BAND_MASS: f64 = 1e-3;

/// Cap of the rejection loop of the truncated normal (never reached, see [`MIN_NORMAL_BAND_MASS`]).
const MAX_REJECTION_TRIES: usize = 10_000_000;

/// The standard normal cumulative distribution Φ(x) = erfc(−x/√2)/2, with erfc from the
/// Chebyshev-fitted `erfcc` of Press, Teukolsky, Vetterling & Flannery, *Numerical Recipes in C*
/// (2nd ed., 1992), §6.2 (fractional error < 1.2·10⁻⁷ everywhere), ample for the band-mass test.
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * erfc(-x / std::f64::consts::SQRT_2)
}

/// Complementary error function, `erfcc` of *Numerical Recipes in C* (2nd ed.) §6.2:
/// erfc(z) ≈ t·exp(−z² + P(t)), t = 1/(1 + z/2), for z ≥ 0; erfc(−z) = 2 − erfc(z).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// One varied parameter (`parameter` is an input key, e.g. `pinion.tip_relief.amplitude_um`,
/// `gear.tip_relief.length_mm`, `profile_error.harmonics[0].amplitude_um`,
/// `profile_error.harmonics[2].phase_rad`) with its distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VarySpec {
    /// The input key of the varied parameter.
    pub parameter: String,
    /// Its distribution.
    #[serde(flatten)]
    pub distribution: Distribution,
}

/// `[tolerance]`: a Monte Carlo tolerance study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToleranceSpec {
    /// Number of samples.
    pub samples: i64,
    /// Seed of the random streams (default 1).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// The varied parameters (`[[tolerance.vary]]`).
    pub vary: Vec<VarySpec>,
}

fn default_seed() -> u64 {
    1
}

/// A resolved parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Parameter {
    /// Tip-relief amplitude of a gear (input µm).
    ReliefAmplitude(Side),
    /// Tip-relief length of a gear (input mm).
    ReliefLength(Side),
    /// Amplitude of harmonic k of Eq. 23 (input µm).
    HarmonicAmplitude(usize),
    /// Phase of harmonic k (rad).
    HarmonicPhase(usize),
    /// Single pitch deviations of every tooth of a gear (input µm), each drawn independently,
    /// then closed around the gear (their mean removed) and accumulated from tooth 1; added to the
    /// input's cumulative pitch deviation. The sample's recorded value is the resulting total
    /// cumulative pitch deviation F_p = max F_k − min F_k (µm).
    PitchSingle(Side),
    /// Runout eccentricity of a gear (input µm).
    RunoutEccentricity(Side),
    /// Runout phase of a gear (input degrees).
    RunoutPhase(Side),
}

impl Parameter {
    /// True for parameters that make the teeth of a gear differ (they need a span of at least a
    /// revolution to show).
    pub fn is_per_tooth(self) -> bool {
        matches!(
            self,
            Self::PitchSingle(_) | Self::RunoutEccentricity(_) | Self::RunoutPhase(_)
        )
    }
}

/// ISO 1328-1:2013 single pitch tolerance f_pT = (0.001 d + 0.4 m + 5)·(√2)^(A−5) µm, d the
/// reference diameter and m the module in mm, A the tolerance class (unrounded; the standard
/// rounds published values). docs/model.md §17.
pub fn iso1328_single_pitch_tolerance_um(d_mm: f64, m_mm: f64, class: u32) -> f64 {
    (0.001 * d_mm + 0.4 * m_mm + 5.0) * std::f64::consts::SQRT_2.powi(class as i32 - 5)
}

/// A validated study (built only by [`ToleranceStudy::new`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToleranceStudy {
    samples: usize,
    seed: u64,
    vary: Vec<(String, Parameter, Distribution)>,
    teeth: (usize, usize),
}

/// Most samples a study may ask for (from [`crate::keys::KEYS`]).
pub const MAX_SAMPLES: i64 = crate::keys::range("tolerance.samples").hi() as i64;

fn parse_parameter(key: &str) -> Option<Parameter> {
    let side = |s: &str| match s {
        "pinion" => Some(Side::Pinion),
        "gear" => Some(Side::Gear),
        _ => None,
    };
    if let Some(rest) = key.strip_prefix("profile_error.harmonics[") {
        let (idx, field) = rest.split_once("].")?;
        let k: usize = idx.parse().ok()?;
        return match field {
            "amplitude_um" => Some(Parameter::HarmonicAmplitude(k)),
            "phase_rad" => Some(Parameter::HarmonicPhase(k)),
            _ => None,
        };
    }
    match key.split_once('.')? {
        (g, "tip_relief.amplitude_um") => Some(Parameter::ReliefAmplitude(side(g)?)),
        (g, "tip_relief.length_mm") => Some(Parameter::ReliefLength(side(g)?)),
        (g, "pitch_deviation.single_um") => Some(Parameter::PitchSingle(side(g)?)),
        (g, "runout.eccentricity_um") => Some(Parameter::RunoutEccentricity(side(g)?)),
        (g, "runout.phase_deg") => Some(Parameter::RunoutPhase(side(g)?)),
        _ => None,
    }
}

impl ToleranceStudy {
    /// Validates a study against the checked pair, deviations and sweep it varies (every problem
    /// reported).
    pub fn new(
        spec: &ToleranceSpec,
        pair: &GearPair,
        deviations: &Deviations,
        sweep: &Sweep,
    ) -> Result<Self, Vec<InputProblem>> {
        let mut problems = Vec::new();
        let mut push = |key: String, value: String, message: String| {
            problems.push(InputProblem {
                key,
                value,
                message,
                location: None,
            });
        };
        if !(1..=MAX_SAMPLES).contains(&spec.samples) {
            push(
                "tolerance.samples".into(),
                spec.samples.to_string(),
                format!("must be an integer in [1, {MAX_SAMPLES}]"),
            );
        }
        if spec.vary.is_empty() {
            push(
                "tolerance.vary".into(),
                String::new(),
                "list at least one [[tolerance.vary]] parameter".into(),
            );
        }
        let mut vary = Vec::new();
        let mut seen: Vec<(Parameter, usize)> = Vec::new();
        for (i, v) in spec.vary.iter().enumerate() {
            let key = format!("tolerance.vary[{i}]");
            let Some(param) = parse_parameter(&v.parameter) else {
                push(
                    format!("{key}.parameter"),
                    format!("{:?}", v.parameter),
                    "must be one of {pinion,gear}.tip_relief.{amplitude_um,length_mm}, {pinion,gear}.pitch_deviation.single_um, {pinion,gear}.runout.{eccentricity_um,phase_deg} or profile_error.harmonics[K].{amplitude_um,phase_rad}".into(),
                );
                continue;
            };
            if let Some((_, first)) = seen.iter().find(|(p, _)| *p == param) {
                push(
                    format!("{key}.parameter"),
                    format!("{:?}", v.parameter),
                    format!(
                        "is already varied by tolerance.vary[{first}]: list each parameter once (a second entry would silently override the first)"
                    ),
                );
                continue;
            }
            seen.push((param, i));
            let d = deviations;
            let present = match param {
                Parameter::ReliefAmplitude(Side::Pinion)
                | Parameter::ReliefLength(Side::Pinion) => d.pinion_relief.is_some(),
                Parameter::ReliefAmplitude(Side::Gear) | Parameter::ReliefLength(Side::Gear) => {
                    d.gear_relief.is_some()
                }
                Parameter::HarmonicAmplitude(k) | Parameter::HarmonicPhase(k) => {
                    k < d.profile_error.len()
                }
                // The nominal of the sampled pitch is the input's (or a perfect gear).
                Parameter::PitchSingle(_) => true,
                Parameter::RunoutEccentricity(side) | Parameter::RunoutPhase(side) => match side {
                    Side::Pinion => d.pinion_teeth.runout.is_some(),
                    Side::Gear => d.gear_teeth.runout.is_some(),
                },
            };
            if param.is_per_tooth() && sweep.span == Span::MeshCycle {
                push(
                    format!("{key}.parameter"),
                    format!("{:?}", v.parameter),
                    "varies the individual teeth: give sweep.span = \"pinion_revolution\", \"gear_revolution\" or \"hunting_period\" so that every tooth is seen".into(),
                );
            }
            let mut distribution = v.distribution;
            if let Distribution::Iso1328 { class } = distribution {
                match param {
                    Parameter::PitchSingle(side) if (1..=11).contains(&class) => {
                        let g = pair.gear_on(side);
                        let fpt = iso1328_single_pitch_tolerance_um(
                            2.0 * g.pitch_radius * 1e3,
                            pair.module * 1e3,
                            class,
                        );
                        distribution = Distribution::Normal {
                            mean: 0.0,
                            std: fpt / 3.0,
                            low: -fpt,
                            high: fpt,
                        };
                    }
                    Parameter::PitchSingle(_) => {
                        push(
                            format!("{key}.class"),
                            class.to_string(),
                            "must be an ISO 1328-1:2013 tolerance class in [1, 11]".into(),
                        );
                        continue;
                    }
                    _ => {
                        push(
                            format!("{key}.distribution"),
                            "\"iso1328\"".into(),
                            "is for {pinion,gear}.pitch_deviation.single_um only".into(),
                        );
                        continue;
                    }
                }
            }
            let v = &VarySpec {
                parameter: v.parameter.clone(),
                distribution,
            };
            if !present {
                push(
                    format!("{key}.parameter"),
                    format!("{:?}", v.parameter),
                    "varies a deviation the input does not define: add it (its value is the nominal, replaced in each sample)".into(),
                );
            }
            let (low, high) = v.distribution.band();
            if !(low.is_finite() && high.is_finite() && low < high) {
                push(
                    format!("{key}.low"),
                    format!("{low}, high = {high}"),
                    "the band must be finite with low < high".into(),
                );
                continue;
            }
            if let Distribution::Normal { mean, std, .. } = v.distribution {
                if !(std > 0.0 && std.is_finite() && mean.is_finite()) {
                    push(
                        format!("{key}.std"),
                        std.to_string(),
                        "must be a finite number > 0 (with a finite mean)".into(),
                    );
                } else {
                    let mass = normal_cdf((high - mean) / std) - normal_cdf((low - mean) / std);
                    if mass.is_nan() || mass < MIN_NORMAL_BAND_MASS {
                        push(
                            format!("{key}.mean"),
                            format!("{mean}, std = {std}, low = {low}, high = {high}"),
                            format!(
                                "the band [low, high] holds only {mass:.3e} of the probability of N(mean, std²) (at least {MIN_NORMAL_BAND_MASS} needed): move the band towards the mean, widen std, or use distribution = \"uniform\""
                            ),
                        );
                    }
                }
            }
            // The band must keep every sample physical.
            let max_dev_um = crate::validation::guards::MAX_DEVIATION_MODULE * pair.module * 1e6;
            let allowed = match param {
                Parameter::ReliefAmplitude(_) => (0.0, max_dev_um),
                Parameter::ReliefLength(side) => {
                    let g = pair.gear_on(side);
                    (0.0, (g.tip_radius - g.base_radius) * 1e3)
                }
                Parameter::HarmonicAmplitude(_) | Parameter::PitchSingle(_) => {
                    (-max_dev_um, max_dev_um)
                }
                Parameter::HarmonicPhase(_) => (-1e6, 1e6),
                Parameter::RunoutEccentricity(_) => (0.0, max_dev_um),
                Parameter::RunoutPhase(_) => (-360.0, 360.0),
            };
            let open_low = matches!(param, Parameter::ReliefLength(_));
            if low < allowed.0 || (open_low && low <= allowed.0) || high > allowed.1 {
                push(
                    format!("{key}.low"),
                    format!("{low}, high = {high}"),
                    format!(
                        "the band must lie within {}{}, {}] for {}",
                        if open_low { "(" } else { "[" },
                        allowed.0,
                        allowed.1,
                        v.parameter
                    ),
                );
            }
            vary.push((v.parameter.clone(), param, v.distribution));
        }
        if problems.is_empty() {
            Ok(Self {
                samples: spec.samples as usize,
                seed: spec.seed,
                vary,
                teeth: (pair.pinion.teeth as usize, pair.gear.teeth as usize),
            })
        } else {
            Err(problems)
        }
    }

    /// Number of samples.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Seed of the per-sample random streams.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The varied parameters: (input key, parameter, distribution), in input order.
    pub fn vary(&self) -> &[(String, Parameter, Distribution)] {
        &self.vary
    }

    /// Teeth of the pinion and the gear (for the per-tooth parameters).
    pub fn teeth(&self) -> (usize, usize) {
        self.teeth
    }

    fn teeth_of(&self, side: Side) -> usize {
        match side {
            Side::Pinion => self.teeth.0,
            Side::Gear => self.teeth.1,
        }
    }

    /// The deviations and parameter values of sample k (deterministic in (seed, k)): the values
    /// are drawn, in the order of `vary`, from [`SampleStream::new`]`(seed, k)`.
    pub fn sample(&self, base: &Deviations, k: usize) -> (Deviations, Vec<f64>) {
        let mut rng = SampleStream::new(self.seed, k as u64);
        let mut d = base.clone();
        let mut values = Vec::with_capacity(self.vary.len());
        for (_, param, dist) in &self.vary {
            if let Parameter::PitchSingle(side) = *param {
                values.push(sample_pitch(
                    &mut d,
                    side,
                    dist,
                    &mut rng,
                    self.teeth_of(side),
                ));
                continue;
            }
            let v = dist.sample(&mut rng);
            values.push(v);
            match *param {
                Parameter::PitchSingle(_) => {}
                Parameter::RunoutEccentricity(side) => teeth(&mut d, side)
                    .runout
                    .as_mut()
                    .map_or((), |r| r.eccentricity = v * 1e-6),
                Parameter::RunoutPhase(side) => teeth(&mut d, side)
                    .runout
                    .as_mut()
                    .map_or((), |r| r.phase = v.to_radians()),
                Parameter::ReliefAmplitude(side) => {
                    relief(&mut d, side).map_or((), |r| r.amplitude = v * 1e-6)
                }
                Parameter::ReliefLength(side) => {
                    relief(&mut d, side).map_or((), |r| r.length = v * 1e-3)
                }
                Parameter::HarmonicAmplitude(i) => d.profile_error[i].amplitude = v * 1e-6,
                Parameter::HarmonicPhase(i) => d.profile_error[i].phase = v,
            }
        }
        (d, values)
    }
}

fn teeth(d: &mut Deviations, side: Side) -> &mut crate::deviations::ToothDeviations {
    match side {
        Side::Pinion => &mut d.pinion_teeth,
        Side::Gear => &mut d.gear_teeth,
    }
}

/// Draws z single pitch deviations f_k (µm), closes them (Σ f = 0 by removing their mean),
/// accumulates F_k = f_1 + … + f_k and adds F_k to the nominal cumulative pitch of the gear;
/// returns the total cumulative pitch deviation F_p = max F − min F of the sample (µm).
fn sample_pitch(
    d: &mut Deviations,
    side: Side,
    dist: &Distribution,
    rng: &mut SampleStream,
    z: usize,
) -> f64 {
    let f: Vec<f64> = (0..z).map(|_| dist.sample(rng)).collect();
    let mean = f.iter().sum::<f64>() / z.max(1) as f64;
    let t = teeth(d, side);
    if t.pitch.len() != z {
        t.pitch = vec![0.0; z];
    }
    let mut run = 0.0;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (k, fk) in f.iter().enumerate() {
        run += fk - mean;
        lo = lo.min(run);
        hi = hi.max(run);
        t.pitch[k] += run * 1e-6;
    }
    hi - lo
}

fn relief(d: &mut Deviations, side: Side) -> Option<&mut crate::deviations::TipRelief> {
    match side {
        Side::Pinion => d.pinion_relief.as_mut(),
        Side::Gear => d.gear_relief.as_mut(),
    }
}

/// The random stream of one sample: ChaCha8 (Bernstein 2008, "ChaCha, a variant of Salsa20";
/// the RustCrypto `chacha20` crate, the generator behind `rand`'s `StdRng`) keyed by the study
/// seed, on stream (nonce) k. Different streams of one key are different inputs to the ChaCha
/// block function, so their keystreams share no state: sample k never sees another sample's
/// numbers, however many it draws (2⁶⁴ streams of 2⁶⁸ words each per seed).
#[derive(Debug)]
pub struct SampleStream(chacha20::ChaCha8Rng);

impl SampleStream {
    /// Stream `stream` of the generator keyed by `seed` (the key is expanded from the seed by
    /// `rand_core::SeedableRng::seed_from_u64`).
    pub fn new(seed: u64, stream: u64) -> Self {
        use rand_core::SeedableRng;
        let mut rng = chacha20::ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        Self(rng)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        rand_core::Rng::next_u64(&mut self.0)
    }

    /// Uniform on [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal by the Box–Muller transform (one normal per two uniforms).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform(); // (0, 1]
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}
