//! Solving one variant while its positions stream past: the exporters get every position, and
//! bounded in-memory copies are kept for the figures and the dynamics exports.

use gearmesh::{ContactVec, ContactZone, Summary, SweepPoint, Warning};

use crate::config::Variant;

/// Most points kept for the figures over the whole sweep (runs may have 10⁶ positions).
pub const MAX_TRACE_POINTS: usize = 20_000;
/// Most samples of one mesh cycle kept for the spectra and the dynamics exports.
pub const MAX_CYCLE_SAMPLES: usize = 1 << 16;

/// Every `stride`-th position of a sequence, as columns.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Samples {
    /// Index step between kept positions.
    pub stride: usize,
    /// Pinion angle θ (degrees); for [`VariantResult::cycle`] the local angle in the cycle.
    pub angle_deg: Vec<f64>,
    /// K_mesh (N/m).
    pub k_mesh: Vec<f64>,
    /// NSTE (µm).
    pub nste_um: Vec<f64>,
    /// LSTE (µm).
    pub lste_um: Vec<f64>,
    /// Loaded pairs.
    pub loaded: Vec<u8>,
    /// Load share of pair k on the path of contact (index in the zone, 0 = the pair that entered
    /// last; absent when out).
    pub load_share: Vec<ContactVec<f64>>,
    /// Pinion tooth (1 … z_p) of each entry of `load_share`.
    pub pinion_tooth: Vec<ContactVec<u32>>,
    /// Load share of the approaching pair's tip-corner contact before A (0 when none or open;
    /// `model.extended_contact`, docs/model.md §23.2).
    pub before_entry_share: Vec<f64>,
    /// Load share of the leaving pair's tip-corner contact after E.
    pub after_exit_share: Vec<f64>,
    /// Smallest and largest K_mesh (N/m) of the positions each kept one stands for (the
    /// positions since the previous kept one): the min/max decimation of the figures.
    pub k_mesh_range: Vec<(f64, f64)>,
    /// The same of the NSTE (µm).
    pub nste_um_range: Vec<(f64, f64)>,
    /// The same of the LSTE (µm).
    pub lste_um_range: Vec<(f64, f64)>,
}

/// Running smallest and largest values of K_mesh, NSTE and LSTE since the last kept position.
#[derive(Debug, Clone, Copy)]
struct Bucket([(f64, f64); 3]);

impl Default for Bucket {
    fn default() -> Self {
        Self([(f64::INFINITY, f64::NEG_INFINITY); 3])
    }
}

impl Bucket {
    fn add(&mut self, p: &SweepPoint) {
        let r = &p.result;
        for (b, v) in self
            .0
            .iter_mut()
            .zip([r.k_mesh, r.nste * 1e6, r.lste * 1e6])
        {
            *b = (b.0.min(v), b.1.max(v));
        }
    }
}

/// Load shares of the contacts on the path, the pair that entered last first.
fn share_in_path(pairs: &[gearmesh::PairResult]) -> impl Iterator<Item = f64> + '_ {
    pairs
        .iter()
        .filter(|pr| pr.zone == ContactZone::OnPath)
        .map(|pr| pr.load_share)
}

impl Samples {
    fn with_stride(stride: usize) -> Self {
        Self {
            stride: stride.max(1),
            ..Self::default()
        }
    }

    fn push_range(&mut self, b: &Bucket) {
        self.k_mesh_range.push(b.0[0]);
        self.nste_um_range.push(b.0[1]);
        self.lste_um_range.push(b.0[2]);
    }

    fn push(&mut self, angle_deg: f64, p: &SweepPoint) {
        let r = &p.result;
        self.angle_deg.push(angle_deg);
        self.k_mesh.push(r.k_mesh);
        self.nste_um.push(r.nste * 1e6);
        self.lste_um.push(r.lste * 1e6);
        self.loaded.push(r.loaded_pairs.min(255) as u8);
        let share_in = |zone: ContactZone| {
            r.pairs()
                .iter()
                .filter(|pr| pr.zone == zone)
                .map(|pr| pr.load_share)
                .sum::<f64>()
        };
        let outside = r.pairs().iter().any(|pr| pr.zone != ContactZone::OnPath);
        if outside {
            // Contacts outside the path exist only for unsliced pairs (validation): the contacts
            // on the path are the tooth pairs.
            self.load_share.push(share_in_path(r.pairs()).collect());
            self.pinion_tooth.push(
                r.pairs()
                    .iter()
                    .filter(|pr| pr.zone == ContactZone::OnPath)
                    .map(|pr| pr.pinion_tooth)
                    .collect(),
            );
        } else {
            // Per tooth pair (a sliced pair's slices summed; unsliced: the contacts unchanged).
            let pairs = r.tooth_pairs();
            self.load_share
                .push(pairs.iter().map(|pr| pr.load_share).collect());
            self.pinion_tooth
                .push(pairs.iter().map(|pr| pr.pinion_tooth).collect());
        }
        self.before_entry_share
            .push(share_in(ContactZone::BeforeEntry));
        self.after_exit_share.push(share_in(ContactZone::AfterExit));
    }

    /// Number of kept positions.
    pub fn len(&self) -> usize {
        self.angle_deg.len()
    }

    /// True when nothing is kept.
    pub fn is_empty(&self) -> bool {
        self.angle_deg.is_empty()
    }
}

/// Every position of a sweep of several mesh cycles, for the span spectra (kept up to
/// [`gearmesh::mesh_cycle::MAX_SPAN_SPECTRUM_SAMPLES`] positions).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SpanSeries {
    /// K_mesh (N/m).
    pub k_mesh: Vec<f64>,
    /// NSTE (µm).
    pub nste_um: Vec<f64>,
    /// LSTE (µm).
    pub lste_um: Vec<f64>,
    /// Pinion revolutions of the span (mesh cycles / z_p).
    pub pinion_revolutions: f64,
    /// Gear revolutions of the span (mesh cycles / z_g).
    pub gear_revolutions: f64,
}

/// The contact pattern of a sliced pair over the first mesh cycle (figure k, docs/model.md §22):
/// line loads q_j = F_j / (w / cos β_b) (N/mm).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactPattern {
    /// Face width (mm).
    pub face_width_mm: f64,
    /// Start and end of the path of contact (mm).
    pub s_a_mm: f64,
    /// End of the path of contact (mm).
    pub s_e_mm: f64,
    /// Slices across the face.
    pub slices: usize,
    /// Bins along the path of contact of the envelope.
    pub bins: usize,
    /// Largest line load per (slice, bin) over the first mesh cycle (N/mm), slice-major.
    pub envelope: Vec<f64>,
    /// The contacts (face position mm, s mm, line load N/mm) at the position of the largest face
    /// load factor.
    pub worst: Vec<(f64, f64, f64)>,
    /// Its pinion angle (degrees) and face load factor.
    pub worst_angle_deg: f64,
    /// The face load factor there.
    pub worst_factor: f64,
}

impl ContactPattern {
    /// Bins of the envelope along the path of contact.
    pub const BINS: usize = 48;

    fn new(a: &gearmesh::Analysis) -> Self {
        let p = a.pair();
        let n = usize::from(a.settings().slices);
        Self {
            face_width_mm: p.face_width * 1e3,
            s_a_mm: p.s_a * 1e3,
            s_e_mm: p.s_e * 1e3,
            slices: n,
            bins: Self::BINS,
            envelope: vec![0.0; n * Self::BINS],
            worst: Vec::new(),
            worst_angle_deg: 0.0,
            worst_factor: 0.0,
        }
    }

    fn push(&mut self, p: &SweepPoint, length_mm: f64) {
        let r = &p.result;
        let span = self.s_e_mm - self.s_a_mm;
        for c in r.pairs() {
            let q = c.force / length_mm;
            let b =
                (((c.s * 1e3 - self.s_a_mm) / span * self.bins as f64) as usize).min(self.bins - 1);
            let j = usize::from(c.slice).min(self.slices - 1);
            let e = &mut self.envelope[j * self.bins + b];
            *e = e.max(q);
        }
        let f = r.face_load_factor();
        if f > self.worst_factor {
            self.worst_factor = f;
            self.worst_angle_deg = p.theta.to_degrees();
            self.worst = r
                .pairs()
                .iter()
                .map(|c| (c.face_position * 1e3, c.s * 1e3, c.force / length_mm))
                .collect();
        }
    }
}

/// The result of one variant, with bounded copies of its positions.
#[derive(Debug, Clone)]
pub struct VariantResult {
    /// 1-based variant number.
    pub number: usize,
    /// The study value as TOML text ("" without a study).
    pub value: String,
    /// Summary statistics (engine).
    pub summary: Summary,
    /// Warnings of the prepared pair.
    pub warnings: Vec<Warning>,
    /// The whole sweep, decimated to at most [`MAX_TRACE_POINTS`].
    pub trace: Samples,
    /// The first mesh cycle, every position when it has at most [`MAX_CYCLE_SAMPLES`], else
    /// every `stride`-th (stride dividing nothing in particular: see [`VariantResult::uniform_cycle`]).
    pub cycle: Samples,
    /// Positions per mesh cycle of the sweep.
    pub positions_per_cycle: usize,
    /// Mesh cycles of the sweep.
    pub cycles: usize,
    /// Pinion and gear teeth.
    pub teeth: (u32, u32),
    /// One mesh cycle of pinion rotation (rad).
    pub cycle_angle: f64,
    /// Total contact ratio ε_γ = ε_α + ε_β: one tooth pair's engagement in mesh cycles (ε_α for a
    /// spur pair; a helical pair's contact line needs ε_β cycles more to cross the face).
    pub total_contact_ratio: f64,
    /// The whole sweep when it spans several mesh cycles (None for one cycle, or beyond the
    /// sample limit).
    pub span: Option<SpanSeries>,
    /// Input torque on the pinion T₀ (N·m) the variant was solved at.
    pub torque_nm: f64,
    /// The mesh force along the line of action F = T₀ / r_b,p (N): K_mesh is the secant
    /// stiffness at this force.
    pub mesh_force_n: f64,
    /// The contact pattern of a sliced pair (None unsliced).
    pub pattern: Option<ContactPattern>,
}

impl VariantResult {
    /// The first cycle on a uniform grid of M points θ_j = j·(2π/z_p)/M: the sweep grid itself
    /// when every position of the cycle was kept or the stride divides the cycle; otherwise
    /// periodic linear interpolation of the kept samples onto M = ⌊n/stride⌋ points.
    pub fn uniform_cycle(&self) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let c = &self.cycle;
        let exact = c.stride == 1 || self.positions_per_cycle.is_multiple_of(c.stride);
        let cycle_deg = self.cycle_angle.to_degrees();
        if exact {
            return (
                c.angle_deg.clone(),
                c.k_mesh.clone(),
                c.nste_um.clone(),
                c.lste_um.clone(),
            );
        }
        let m = self.positions_per_cycle / c.stride;
        let grid: Vec<f64> = (0..m).map(|j| j as f64 / m as f64 * cycle_deg).collect();
        let interp = |v: &[f64]| -> Vec<f64> {
            grid.iter()
                .map(|&x| periodic_interp(&c.angle_deg, v, cycle_deg, x))
                .collect()
        };
        let (k, n, l) = (interp(&c.k_mesh), interp(&c.nste_um), interp(&c.lste_um));
        (grid, k, n, l)
    }
}

/// Linear interpolation of samples (xs ascending in [0, period)) of a periodic function at x.
pub fn periodic_interp(xs: &[f64], ys: &[f64], period: f64, x: f64) -> f64 {
    let n = xs.len();
    if n == 0 {
        return 0.0;
    }
    let x = x.rem_euclid(period);
    let j = xs.partition_point(|&v| v <= x);
    let (x0, y0, x1, y1) = if j == 0 {
        (xs[n - 1] - period, ys[n - 1], xs[0], ys[0])
    } else if j == n {
        (xs[n - 1], ys[n - 1], xs[0] + period, ys[0])
    } else {
        (xs[j - 1], ys[j - 1], xs[j], ys[j])
    };
    if x1 - x0 <= 0.0 {
        return y0;
    }
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// Progress reporting (implemented by the indicatif bar in the binary; a no-op in tests and in
/// Python). A run has stages (the sweeps' positions, then the tolerance samples), each begun by
/// [`Progress::start`] and ended by [`Progress::finish`].
pub trait Progress {
    /// A stage of `total` units (`"positions"`, `"samples"`) begins.
    fn start(&mut self, _total: u64, _unit: &'static str) {}
    /// `n` more units are done.
    fn advance(&mut self, n: u64);
    /// The stage is over.
    fn finish(&mut self) {}
}

impl Progress for () {
    fn advance(&mut self, _n: u64) {}
}

/// Refuses a position whose numbers are not all finite (K_mesh, NSTE, LSTE, every pair's force,
/// load share and compliances): nothing non-finite is ever written or plotted. The physical
/// guards of the engine make this unreachable for accepted inputs; it is the last line.
pub fn check_finite(p: &SweepPoint) -> anyhow::Result<()> {
    let r = &p.result;
    let bad = [("K_mesh", r.k_mesh), ("NSTE", r.nste), ("LSTE", r.lste)]
        .into_iter()
        .chain(r.pairs().iter().flat_map(|pr| {
            [
                ("pair force", pr.force),
                ("load share", pr.load_share),
                ("pinion compliance", pr.pinion.total()),
                ("gear compliance", pr.gear.total()),
            ]
        }))
        .find(|(_, v)| !v.is_finite());
    if let Some((name, v)) = bad {
        anyhow::bail!(
            "position {} (θ = {:.6}°) has a non-finite {name} ({v}): no result was written; please report this input",
            p.index,
            p.theta.to_degrees()
        );
    }
    Ok(())
}

/// Why a run through [`solve`] stopped: a position did not solve (reported with the fitted
/// ranges' note, [`solve_failure`]) or a sink failed.
enum Stop {
    Position(gearmesh::PositionError),
    Sink(anyhow::Error),
}

impl From<gearmesh::PositionError> for Stop {
    fn from(e: gearmesh::PositionError) -> Self {
        Self::Position(e)
    }
}

/// The bounded copies of a variant kept for the figures and the exports, filled position by
/// position in front of the caller's sink.
struct Keep<F> {
    n: usize,
    ppc: usize,
    trace: Samples,
    bucket: Bucket,
    cycle: Samples,
    span: Option<SpanSeries>,
    pattern: Option<ContactPattern>,
    /// Contact-line length of one slice w / cos β_b (mm).
    slice_length_mm: f64,
    sink: F,
}

impl<F> Keep<F> {
    fn new(a: &gearmesh::Analysis, sink: F) -> Self {
        let sweep = a.sweep();
        let n = sweep.len();
        let ppc = sweep.positions_per_cycle;
        let (zp, zg) = (a.pair().pinion.teeth, a.pair().gear.teeth);
        let span =
            (sweep.cycles > 1 && n <= gearmesh::mesh_cycle::MAX_SPAN_SPECTRUM_SAMPLES).then(|| {
                SpanSeries {
                    k_mesh: Vec::with_capacity(n),
                    nste_um: Vec::with_capacity(n),
                    lste_um: Vec::with_capacity(n),
                    pinion_revolutions: sweep.cycles as f64 / f64::from(zp),
                    gear_revolutions: sweep.cycles as f64 / f64::from(zg),
                }
            });
        let sliced = a.settings().slices > 1 || !a.pair().helix.is_spur();
        Self {
            n,
            ppc,
            trace: Samples::with_stride(n.div_ceil(MAX_TRACE_POINTS)),
            bucket: Bucket::default(),
            cycle: Samples::with_stride(ppc.div_ceil(MAX_CYCLE_SAMPLES)),
            span,
            pattern: sliced.then(|| ContactPattern::new(a)),
            slice_length_mm: a.pair().face_width * 1e3
                / f64::from(a.settings().slices)
                / a.pair().helix.base_helix_angle.cos(),
            sink,
        }
    }
}

impl<F: FnMut(&SweepPoint) -> anyhow::Result<()>> gearmesh::Sink for Keep<F> {
    type Error = Stop;

    fn position(&mut self, p: &SweepPoint) -> Result<gearmesh::Flow, Stop> {
        check_finite(p).map_err(Stop::Sink)?;
        let i = p.index;
        self.bucket.add(p);
        if i.is_multiple_of(self.trace.stride) || i + 1 == self.n {
            self.trace.push(p.theta.to_degrees(), p);
            self.trace.push_range(&self.bucket);
            self.bucket = Bucket::default();
        }
        if i < self.ppc && i.is_multiple_of(self.cycle.stride) {
            self.cycle.push(p.result.theta_loc.to_degrees(), p);
        }
        if let (Some(pt), true) = (self.pattern.as_mut(), i < self.ppc) {
            pt.push(p, self.slice_length_mm);
        }
        if let Some(s) = self.span.as_mut() {
            s.k_mesh.push(p.result.k_mesh);
            s.nste_um.push(p.result.nste * 1e6);
            s.lste_um.push(p.result.lste * 1e6);
        }
        (self.sink)(p).map_err(Stop::Sink)?;
        Ok(gearmesh::Flow::Continue)
    }
}

/// Solves every position of `variant`, handing each to `sink`, and keeps the bounded copies.
/// The first error of `sink` (an export failing) or of [`check_finite`] stops the driver.
pub fn solve(
    variant: &Variant,
    progress: &mut dyn Progress,
    sink: impl FnMut(&SweepPoint) -> anyhow::Result<()>,
) -> anyhow::Result<VariantResult> {
    const BATCH: usize = 4096;
    let a = &variant.analysis;
    let mut keep = Keep::new(a, sink);
    // The engine's one driver solves the positions (in parallel chunks, bit-identical to serial)
    // and hands them over in order.
    let mut driver = a.driver().parallel(true);
    while !driver.is_finished() {
        match driver.advance(BATCH, &mut keep) {
            Ok(done) => progress.advance(done as u64),
            Err(Stop::Sink(e)) => return Err(e),
            Err(Stop::Position(e)) => return Err(solve_failure(&e, driver.prepared().warnings())),
        }
    }
    // Every warning: fitted ranges, input notes and run-level findings (a pair never loaded).
    let report = driver.finish();
    let sweep = a.sweep();
    Ok(VariantResult {
        number: variant.number,
        value: variant.value_text(),
        summary: report.summary,
        warnings: report.warnings,
        trace: keep.trace,
        cycle: keep.cycle,
        positions_per_cycle: keep.ppc,
        cycles: sweep.cycles,
        teeth: (a.pair().pinion.teeth, a.pair().gear.teeth),
        cycle_angle: a.pair().mesh_cycle_angle(),
        total_contact_ratio: a.pair().total_contact_ratio(),
        span: keep.span,
        torque_nm: a.torque(),
        mesh_force_n: a.force(),
        pattern: keep.pattern,
    })
}

/// The error of a position that did not solve, with a note when the pair lies outside a fitted
/// range: there the extrapolated fillet-foundation or gear-body coupling compliances can make
/// the equilibrium ill-posed (an indefinite compliance matrix has no or many solutions).
fn solve_failure(e: &gearmesh::PositionError, warnings: &[gearmesh::Warning]) -> anyhow::Error {
    let mut fits: Vec<&str> = warnings
        .iter()
        .filter(|w| w.code.ends_with("_fit_range"))
        .map(|w| w.code)
        .collect();
    fits.sort_unstable();
    fits.dedup();
    if fits.is_empty() {
        anyhow::anyhow!("solving the mesh: {e}")
    } else {
        anyhow::anyhow!(
            "solving the mesh: {e}\nnote: this pair lies outside a fitted range ({}): the extrapolated compliances there can make the equilibrium ill-posed; `gearmesh check` shows the values (model.coupling = false leaves the gear-body coupling out)",
            fits.join(", ")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_solve_outside_a_fit_names_the_fit() {
        // A 50/90 pair with 5 and 10 mm bores (hf ≈ 9, far outside both fits): the prepared pair
        // warns, and a solver failure then carries the note naming the fits once each.
        let text = "[pair]\nmodule_mm = 2.0\nface_width_mm = 30.0\n[pinion]\nteeth = 50\nbore_radius_mm = 5.0\n[gear]\nteeth = 90\nbore_radius_mm = 10.0\n[load]\ntorque_nm = 120.0\n";
        let a = gearmesh::Analysis::from_toml(text).unwrap();
        let p = a.prepare();
        let e = gearmesh::PositionError {
            index: 3,
            angle_deg: 0.5,
            source: gearmesh::SolveError::NotConverged {
                residual: 1e-3,
                iterations: 100,
            },
        };
        let m = solve_failure(&e, p.warnings()).to_string();
        assert!(
            m.contains("position 3")
                && m.contains("outside a fitted range (coupling_fit_range, fillet_fit_range)"),
            "{m}"
        );
        // Inside the fits (Table 1): the solver's message alone.
        let t1 = gearmesh::Analysis::try_from(&gearmesh::InputSpec::paper_table1()).unwrap();
        let m = solve_failure(&e, t1.prepare().warnings()).to_string();
        assert!(!m.contains("note:"), "{m}");
    }

    #[test]
    fn non_finite_positions_are_refused() {
        let a = gearmesh::Analysis::try_from(&gearmesh::InputSpec::paper_table1()).unwrap();
        let p = a.prepare();
        let d = gearmesh::PreparedDeviations::new(a.pair(), a.deviations());
        let good = gearmesh::mesh_cycle::solve_position(&p, &d, a.force(), a.sweep(), 7).unwrap();
        assert!(check_finite(&good).is_ok());
        for f in [f64::INFINITY, f64::NAN] {
            let mut bad = good.clone();
            bad.result.k_mesh = f;
            let e = check_finite(&bad).unwrap_err().to_string();
            assert!(
                e.contains("position 7") && e.contains("non-finite K_mesh"),
                "{e}"
            );
            let mut bad = good.clone();
            bad.result.lste = f;
            assert!(check_finite(&bad).unwrap_err().to_string().contains("LSTE"));
        }
    }

    #[test]
    fn periodic_interp_wraps() {
        let xs = [0.0, 1.0, 2.0];
        let ys = [0.0, 10.0, 20.0];
        // Between the last sample (2 → 20) and the first one a period later (3 → 0).
        assert!((periodic_interp(&xs, &ys, 3.0, 2.5) - 10.0).abs() < 1e-12);
        assert!((periodic_interp(&xs, &ys, 3.0, 0.5) - 5.0).abs() < 1e-12);
        assert!((periodic_interp(&xs, &ys, 3.0, 3.5) - 5.0).abs() < 1e-12);
    }
}
