//! `gearmesh run` as a library: one loaded input solved into one output folder, for every front
//! end (the `gearmesh` binary and the Python `Result.save`). The steps, in order:
//!
//! 1. [`check`]: the exports, the size of the work and the combinations, before anything is
//!    written;
//! 2. a [`Staging`] folder;
//! 3. the sweep: one variant ([`solve_single`]: `mesh`, `components`, `summary.json`, faults,
//!    the dynamics' excitation) or a study ([`solve_study`]: `study`, `study_summary.csv`,
//!    `summary.json`), every position streamed into its tables as the driver hands it on;
//! 4. the exports (`fourier.json`, `table.csv`), the tolerance study, the dynamics;
//! 5. the figures;
//! 6. the commit (the staging folder moved into place).
//!
//! Nothing here prints: the front end shows the [`RunOutcome`] ([`summary_text`],
//! [`RunOutcome::warnings`]).

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use gearmesh::SweepPoint;

use crate::config::{Loaded, Variant};
use crate::dynamics_out::{DynamicsRun, ExcitationSamples};
use crate::export::{self, JsonResult};
use crate::faults_out::{self, FaultComparison, PassTracker};
use crate::output_dir::{Folder, Staging};
use crate::runner::{self, Progress, VariantResult};
use crate::table::{TableFormat, TableStream};
use crate::{plots, Failure};

/// Format of the full result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `mesh.csv` and `components.csv` (`study.csv` for a study).
    Csv,
    /// The CSV tables and `result.json` (every position, summary, geometry, settings, input).
    Json,
    /// The tables as Apache Parquet instead of CSV.
    Parquet,
}

impl Format {
    /// The format of the result tables.
    pub fn tables(self) -> TableFormat {
        match self {
            Self::Parquet => TableFormat::Parquet,
            Self::Csv | Self::Json => TableFormat::Csv,
        }
    }
}

/// An extra export.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Export {
    /// `fourier:N`: the first N harmonics of K_mesh, NSTE and LSTE over a mesh cycle.
    Fourier(usize),
    /// `table`: K_mesh, NSTE and LSTE on a uniform angle grid over a mesh cycle.
    Table,
}

impl std::str::FromStr for Export {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        if s == "table" {
            return Ok(Self::Table);
        }
        if let Some(n) = s.strip_prefix("fourier:") {
            return match n.parse::<usize>() {
                Ok(n) if n >= 1 => Ok(Self::Fourier(n)),
                _ => Err(format!(
                    "`{n}` is not a number of harmonics: use fourier:N with an integer N ≥ 1, e.g. fourier:10"
                )),
            };
        }
        Err("expected `fourier:N` (N harmonics, e.g. fourier:10) or `table`".into())
    }
}

/// Default of the work limit: 10⁸ position solves (the largest single sweep the input allows,
/// `gearmesh::spec::MAX_POSITIONS`), about 2–3 minutes on one core at the measured ≈ 1.5 µs per
/// position with CSV output (BENCHMARKS.md), and ≈ 15 GB of `mesh.csv`.
pub const DEFAULT_MAX_POSITIONS: u64 = 100_000_000;

/// What to write, and where.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The output folder (replaced only if it holds exactly an earlier gearmesh result).
    pub out: PathBuf,
    /// Most positions the run may solve (sweeps and tolerance samples together).
    pub max_positions: u64,
    /// Extra exports.
    pub exports: Vec<Export>,
    /// Format of the tables (and `result.json`).
    pub format: Format,
    /// Draw the figures.
    pub plots: bool,
    /// Whether `components` (every compliance of every pair) is written.
    pub components: Components,
}

/// Above this many positions `components` is written only when asked: a hunting period of a
/// 23/41 pair at 360 positions per cycle would otherwise write ~190 MB unasked.
pub const LEAN_POSITIONS: usize = 100_000;

/// When `components` is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Components {
    /// Up to [`LEAN_POSITIONS`] positions (the default).
    #[default]
    Auto,
    /// Always (`--components`).
    Always,
    /// Never (`--no-components`).
    Never,
}

impl Components {
    /// Whether a run of `positions` positions writes it.
    pub fn writes(self, positions: usize) -> bool {
        match self {
            Self::Auto => positions <= LEAN_POSITIONS,
            Self::Always => true,
            Self::Never => false,
        }
    }

    /// The note of a run that left it out by the lean default, if this one did.
    pub fn lean_note(self, positions: usize) -> Option<String> {
        (self == Self::Auto && !self.writes(positions)).then(|| {
            format!("components.csv was not written: {positions} positions exceed {LEAN_POSITIONS} (it would take about {} MB); pass --components (Python: components=True) to write it", positions * 400 / 1_000_000)
        })
    }
}

impl RunOptions {
    /// The defaults of `gearmesh run --out OUT`: CSV, figures and components, no exports.
    pub fn new(out: impl Into<PathBuf>) -> Self {
        Self {
            out: out.into(),
            max_positions: DEFAULT_MAX_POSITIONS,
            exports: Vec::new(),
            format: Format::Csv,
            plots: true,
            components: Components::Auto,
        }
    }
}

/// What a run produced.
#[derive(Debug)]
pub struct RunOutcome {
    /// One result per variant.
    pub results: Vec<VariantResult>,
    /// Files written into the output folder, sorted.
    pub files: Vec<String>,
    /// The tolerance study, if the input has one.
    pub tolerance: Option<gearmesh::ToleranceResult>,
    /// The healthy twin of a run with faults.
    pub fault: Option<FaultComparison>,
    /// The dynamic response, if the input has a `[dynamics]` table.
    pub dynamics: Option<DynamicsRun>,
    /// Notes of the commit (leftovers of earlier runs that could not be removed).
    pub notes: Vec<String>,
}

impl RunOutcome {
    /// Every warning to show, once each: the variants', then the dynamics'.
    pub fn warnings(&self) -> Vec<String> {
        let mut warned: Vec<&gearmesh::Warning> = Vec::new();
        for w in self.results.iter().flat_map(|r| &r.warnings) {
            if !warned.contains(&w) {
                warned.push(w);
            }
        }
        warned
            .into_iter()
            .map(|w| w.message.clone())
            .chain(
                self.dynamics
                    .iter()
                    .flat_map(|d| d.warnings.iter().cloned()),
            )
            .collect()
    }
}

/// Checks the requested exports against the sweeps.
fn check_exports(opts: &RunOptions, loaded: &Loaded) -> Result<(), Failure> {
    for e in &opts.exports {
        let Export::Fourier(n) = e else { continue };
        for v in &loaded.variants {
            let ppc = v.analysis.sweep().positions_per_cycle;
            let stride = ppc.div_ceil(runner::MAX_CYCLE_SAMPLES);
            let m = ppc / stride;
            let max = crate::fourier::max_harmonics(m);
            if *n > max {
                return Err(Failure::input(
                    "--export",
                    &format!("fourier:{n}"),
                    format!(
                        "asks for more harmonics than {m} samples per mesh cycle resolve (at most {max} = ⌊(M − 1)/2⌋); raise sweep.positions_per_cycle or ask for fewer"
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Checks the total work of the run (`gearmesh::work`: positions × contacts per position over
/// every variant and tolerance sample) against the limit, counted in spur-position equivalents
/// (the run's estimated time over that of one spur position), before anything is written; the
/// refusal says how long it would take and how many GB of tables it would write.
fn check_work(opts: &RunOptions, loaded: &Loaded) -> Result<(), Failure> {
    let work = loaded
        .variants
        .iter()
        .map(|v| gearmesh::work::estimate(&v.analysis))
        .fold(
            gearmesh::work::WorkEstimate::ZERO,
            gearmesh::work::WorkEstimate::plus,
        );
    let equivalents = work.position_equivalents();
    if equivalents <= opts.max_positions {
        return Ok(());
    }
    Err(Failure::input(
        "--max-positions",
        &opts.max_positions.to_string(),
        format!(
            "this run would solve {} positions of up to {} contacts each ({} variant(s){}), {}: the work of {equivalents} spur positions; reduce sweep.positions_per_cycle, sweep.cycles, sweep.span, model.slices, the study values or tolerance.samples, or raise the limit with --max-positions {equivalents}",
            work.positions,
            work.contacts_per_position,
            loaded.variants.len(),
            if loaded.variants.iter().any(|v| v.analysis.tolerance().is_some()) {
                ", tolerance samples included"
            } else {
                ""
            },
            work.describe(opts.components.writes(work.positions as usize))
        ),
    ))
}

/// Refuses a `[study]` combined with a `[tolerance]` or a `[dynamics]` table.
fn check_combinations(loaded: &Loaded) -> Result<(), Failure> {
    if loaded.study.is_none() {
        return Ok(());
    }
    if loaded
        .variants
        .iter()
        .any(|v| v.analysis.tolerance().is_some())
    {
        return Err(Failure::input(
            "tolerance",
            "",
            "a [tolerance] study cannot be combined with a [study]: run them from separate files",
        ));
    }
    if loaded.variants[0].spec.dynamics.is_some() {
        return Err(Failure::input(
            "dynamics",
            "",
            "a [dynamics] run cannot be combined with a [study]: run them from separate files",
        ));
    }
    Ok(())
}

/// Everything checked before anything is written: the exports, the work, the combinations.
pub fn check(loaded: &Loaded, opts: &RunOptions) -> Result<(), Failure> {
    check_exports(opts, loaded)?;
    check_work(opts, loaded)?;
    check_combinations(loaded)
}

/// A table file being streamed, with its name for the error context.
struct NamedTable<'a, D> {
    name: String,
    stream: TableStream<'a, D>,
}

impl<'a, D: crate::table::Columns> NamedTable<'a, D> {
    fn create(staging: &Folder, stem: &str, format: TableFormat, def: D) -> anyhow::Result<Self> {
        let name = format!("{stem}.{}", format.extension());
        let stream = TableStream::new(staging.create(&name)?, format, def)
            .with_context(|| format!("writing {name}"))?;
        Ok(Self { name, stream })
    }

    fn push<T: ?Sized>(&mut self, item: &T) -> anyhow::Result<()>
    where
        D: crate::table::Rows<T>,
    {
        self.stream
            .push(item)
            .with_context(|| format!("writing {}", self.name))
    }

    fn finish(self) -> anyhow::Result<()> {
        let name = self.name;
        self.stream
            .finish()
            .with_context(|| format!("writing {name}"))
    }
}

/// `result.json` (with `--format json`).
type Json = JsonResult<std::io::BufWriter<std::fs::File>>;

fn json_context<T>(r: std::io::Result<T>) -> anyhow::Result<T> {
    r.context("writing result.json")
}

/// What one sweep without a study produced.
struct Single {
    result: VariantResult,
    fault: Option<FaultComparison>,
    excitation: Option<ExcitationSamples>,
}

/// The sweep's span as a signature record: whole pinion revolutions (a pinion revolution or the
/// hunting period), else None (a mesh-cycle record holds no shaft orders).
pub fn signature_record(a: &gearmesh::Analysis) -> Option<gearmesh::signatures::Record> {
    use gearmesh::mesh_cycle::Span;
    let sw = a.sweep();
    let (zp, zg) = (a.pair().pinion.teeth, a.pair().gear.teeth);
    matches!(sw.span, Span::PinionRevolution | Span::HuntingPeriod).then(|| {
        gearmesh::signatures::Record {
            pinion_teeth: zp,
            gear_teeth: zg,
            revolutions: sw.len() as f64 / sw.positions_per_cycle as f64 / f64::from(zp),
        }
    })
}

/// The sinks of a run without a study: the tables, `result.json`, the passes of faulty teeth
/// and the dynamics' excitation, fed position by position.
struct SingleSinks<'a> {
    mesh: NamedTable<'a, export::MeshTable>,
    components: Option<NamedTable<'a, export::ComponentsTable>>,
    passes: Option<PassTracker>,
    excitation: Option<ExcitationSamples>,
    lste: Option<Vec<f64>>,
}

impl SingleSinks<'_> {
    fn push(&mut self, p: &SweepPoint, json: Option<&mut Json>) -> anyhow::Result<()> {
        if let Some(t) = self.passes.as_mut() {
            t.push(p);
        }
        if let Some(l) = self.lste.as_mut() {
            l.push(p.result.lste);
        }
        if let Some(x) = self.excitation.as_mut() {
            x.push(p);
        }
        self.mesh.push(p)?;
        if let Some(c) = self.components.as_mut() {
            c.push(p)?;
        }
        if let Some(j) = json {
            json_context(j.push(p))?;
        }
        Ok(())
    }
}

/// One variant without a study: `mesh`, `components`, `summary.json` and, with faults, the
/// healthy twin's `faults.csv` and `faults_summary.json`.
fn solve_single(
    v: &Variant,
    opts: &RunOptions,
    staging: &Folder,
    json: &mut Option<Json>,
    progress: &mut dyn Progress,
) -> Result<Single, Failure> {
    let tables = opts.format.tables();
    let mut sinks = SingleSinks {
        mesh: NamedTable::create(
            staging,
            "mesh",
            tables,
            export::MeshTable {
                pair_columns: export::pair_columns(&v.analysis),
            },
        )?,
        components: match opts.components.writes(v.analysis.sweep().len()) {
            true => Some(NamedTable::create(
                staging,
                "components",
                tables,
                export::ComponentsTable,
            )?),
            false => None,
        },
        passes: PassTracker::new(&v.analysis),
        excitation: v
            .spec
            .dynamics
            .is_some()
            .then(|| ExcitationSamples::new(&v.analysis)),
        lste: signature_record(&v.analysis).map(|_| Vec::with_capacity(v.analysis.sweep().len())),
    };
    if let Some(j) = json.as_mut() {
        json_context(j.begin_variant(1, ""))?;
    }
    let r = runner::solve(v, progress, |p| sinks.push(p, json.as_mut()))?;
    sinks.mesh.finish()?;
    if let Some(c) = sinks.components {
        c.finish()?;
    }
    export::write_summary_json(
        staging.create("summary.json")?,
        &v.analysis,
        &r.summary,
        &v.spec,
        &r.warnings,
    )
    .context("writing summary.json")?;
    if let Some(j) = json.as_mut() {
        json_context(j.end_variant(&v.analysis, &r.summary, &r.warnings, &v.spec))?;
    }
    let fault = match sinks.passes {
        Some(t) => Some(write_faults(v, t, &r, staging, sinks.lste.is_some())?),
        None => None,
    };
    if let (Some(lste), Some(record)) = (&sinks.lste, signature_record(&v.analysis)) {
        let healthy = fault.as_ref().and_then(|f| f.healthy_lste.as_deref());
        crate::signatures_out::write_quasi_static(staging, tables, &record, lste, healthy)?;
    }
    Ok(Single {
        result: r,
        fault,
        excitation: sinks.excitation,
    })
}

/// The healthy twin of a run with faults, `faults.csv` and `faults_summary.json`.
fn write_faults(
    v: &Variant,
    passes: PassTracker,
    r: &VariantResult,
    staging: &Folder,
    lste: bool,
) -> Result<FaultComparison, Failure> {
    let cmp = faults_out::compare(v, passes, lste)?;
    faults_out::write_csv(staging.create("faults.csv")?, r, &cmp).context("writing faults.csv")?;
    faults_out::write_summary(staging.create("faults_summary.json")?, &v.analysis, r, &cmp)
        .context("writing faults_summary.json")?;
    Ok(cmp)
}

/// A `[study]`: every variant into `study`, then `study_summary.csv` and `summary.json`.
fn solve_study(
    loaded: &Loaded,
    opts: &RunOptions,
    staging: &Folder,
    json: &mut Option<Json>,
    progress: &mut dyn Progress,
) -> Result<Vec<VariantResult>, Failure> {
    let key = loaded.study.as_ref().map_or("", |s| s.key.as_str());
    let cols = loaded
        .variants
        .iter()
        .map(|v| export::pair_columns(&v.analysis))
        .max()
        .unwrap_or(1);
    let mut table = NamedTable::create(
        staging,
        "study",
        opts.format.tables(),
        export::StudyTable {
            pair_columns: cols,
            numeric_values: loaded.variants.iter().all(|v| {
                matches!(
                    v.value,
                    Some(toml::Value::Integer(_) | toml::Value::Float(_))
                )
            }),
        },
    )?;
    let mut results = Vec::new();
    for v in &loaded.variants {
        let value = v.value_text();
        if let Some(j) = json.as_mut() {
            json_context(j.begin_variant(v.number, &value))?;
        }
        let r = runner::solve(v, progress, |p| {
            table.push(&export::StudyRow {
                variant: v.number,
                value: &value,
                point: p,
            })?;
            if let Some(j) = json.as_mut() {
                json_context(j.push(p))?;
            }
            Ok(())
        })
        .with_context(|| format!("study variant {} ({key} = {value})", v.number))?;
        if let Some(j) = json.as_mut() {
            json_context(j.end_variant(&v.analysis, &r.summary, &r.warnings, &v.spec))?;
        }
        results.push(r);
    }
    table.finish()?;
    export::write_study_summary(
        staging.create("study_summary.csv")?,
        key,
        results.iter().map(export::StudySummaryRow::from),
    )
    .context("writing study_summary.csv")?;
    let doc = export::study_summary_json(loaded, &results);
    serde_json::to_writer_pretty(staging.create("summary.json")?, &doc)
        .context("writing summary.json")?;
    Ok(results)
}

/// `fourier.json` and `table.csv`, as requested.
fn write_exports(
    opts: &RunOptions,
    results: &[VariantResult],
    study_key: Option<&str>,
    staging: &Folder,
) -> Result<(), Failure> {
    for e in &opts.exports {
        match e {
            Export::Fourier(n) => {
                let mut w = staging.create("fourier.json")?;
                export::write_fourier(&mut w, results, *n, study_key)
                    .context("writing fourier.json")?;
                w.flush().context("writing fourier.json")?;
            }
            Export::Table => {
                export::write_table(staging.create("table.csv")?, results, study_key.is_some())
                    .context("writing table.csv")?;
            }
        }
    }
    Ok(())
}

/// Runs the `[tolerance]` Monte Carlo study of `variant` (all rayon threads, bit-identical to a
/// serial run) and writes `tolerance` (one row per sample) and `tolerance_summary.json`.
fn run_tolerance(
    variant: &Variant,
    study: &gearmesh::ToleranceStudy,
    opts: &RunOptions,
    staging: &Folder,
    progress: &mut dyn Progress,
) -> Result<gearmesh::ToleranceResult, Failure> {
    let result = crate::tolerance::run(&variant.analysis, study, progress)?;
    let def = export::ToleranceTable::new(study);
    let mut table = NamedTable::create(staging, "tolerance", opts.format.tables(), def)?;
    for s in &result.samples {
        table.push(s)?;
    }
    table.finish()?;
    let doc = crate::tolerance::summary_json(&variant.analysis, study, &result);
    serde_json::to_writer_pretty(staging.create("tolerance_summary.json")?, &doc)
        .context("writing tolerance_summary.json")?;
    Ok(result)
}

/// The figures of everything the run produced.
fn render_figures(loaded: &Loaded, out: &RunOutcome, staging: &Folder) -> Result<(), Failure> {
    let dir = staging.path(".");
    let study_key = loaded.study.as_ref().map(|s| s.key.as_str());
    let first = &loaded.variants[0];
    let settings = plots::settings_line(first, study_key);
    if let Some(d) = &out.dynamics {
        crate::dynamics_plots::render(&dir, d, &settings)?;
    }
    if let (Some(t), Some(study)) = (&out.tolerance, first.analysis.tolerance()) {
        let parameters: Vec<String> = study.vary().iter().map(|(k, _, _)| k.clone()).collect();
        plots::render_tolerance(&dir, t, &parameters, &settings)?;
    }
    let set = plots::FigureSet {
        variants: &out.results,
        study_key,
        settings: &settings,
    };
    plots::render_all(&dir, &set)?;
    plots::render_span(&dir, &set)?;
    if let Some(cmp) = &out.fault {
        plots::render_faults(&dir, &set, &out.results[0], cmp)?;
    }
    // The contact pattern of a sliced pair (its first variant; docs/model.md §22).
    if let Some(pt) = out.results.first().and_then(|r| r.pattern.as_ref()) {
        plots::render_pattern(&dir, &set, pt)?;
    }
    Ok(())
}

/// `gearmesh run`: checks everything up front, solves every variant while streaming the results
/// into a staging folder, writes the exports, the tolerance study and the dynamics, draws the
/// figures and moves the folder into place.
pub fn run(
    loaded: &Loaded,
    opts: &RunOptions,
    progress: &mut dyn Progress,
) -> Result<RunOutcome, Failure> {
    check(loaded, opts)?;
    let staging = Staging::new(&opts.out, "gearmesh run")?;
    let mut outcome = solve_into(loaded, opts, &staging.root(), progress)?;
    outcome.files = staging.files().context("listing the results")?;
    outcome.notes = staging.commit("gearmesh run")?;
    if loaded.study.is_none() {
        let n = loaded.variants[0].analysis.sweep().len();
        outcome.notes.extend(opts.components.lean_note(n));
    }
    Ok(outcome)
}

/// Everything a run writes, into `folder` of a staging folder (the folder itself, or a stage's
/// sub-folder of a gear unit): the sweep's tables and summary, the exports, the tolerance
/// study, the dynamics and the figures. [`check`] must have passed; `files` and `notes` of the
/// outcome are left empty (they belong to the commit).
pub fn solve_into(
    loaded: &Loaded,
    opts: &RunOptions,
    folder: &Folder,
    progress: &mut dyn Progress,
) -> Result<RunOutcome, Failure> {
    let study_key = loaded.study.as_ref().map(|s| s.key.as_str());
    let mut json = match opts.format {
        Format::Json => Some(json_context(JsonResult::new(
            folder.create("result.json")?,
            loaded.study.as_ref(),
        ))?),
        Format::Csv | Format::Parquet => None,
    };
    let total = loaded
        .variants
        .iter()
        .map(|v| v.analysis.sweep().len() as u64)
        .sum();
    progress.start(total, "positions");
    let (results, fault, excitation) = match loaded.study {
        None => {
            let s = solve_single(&loaded.variants[0], opts, folder, &mut json, progress)?;
            (vec![s.result], s.fault, s.excitation)
        }
        Some(_) => {
            let r = solve_study(loaded, opts, folder, &mut json, progress)?;
            (r, None, None)
        }
    };
    progress.finish();
    if let Some(j) = json {
        json_context(j.finish())?;
    }
    write_exports(opts, &results, study_key, folder)?;
    let first = &loaded.variants[0];
    let tolerance = match first.analysis.tolerance() {
        Some(study) => Some(run_tolerance(first, study, opts, folder, progress)?),
        None => None,
    };
    let healthy = fault.as_ref().and_then(|f| f.healthy_excitation.clone());
    let dynamics = match (&first.spec.dynamics, excitation) {
        (Some(d), Some(x)) => Some(crate::dynamics_out::run(
            first,
            d,
            x,
            healthy,
            folder,
            opts.format.tables(),
        )?),
        _ => None,
    };
    let outcome = RunOutcome {
        results,
        files: Vec::new(),
        tolerance,
        fault,
        dynamics,
        notes: Vec::new(),
    };
    if opts.plots {
        render_figures(loaded, &outcome, folder)?;
    }
    Ok(outcome)
}

/// One line summarising a tolerance study.
pub fn tolerance_line(t: &gearmesh::ToleranceResult) -> String {
    let (l, k) = (&t.lste_pp_um, &t.k_mesh_mean_n_per_m);
    format!(
        "tolerance: {} samples, LSTE p-p median {:.4} µm (p5 {:.4}, p95 {:.4}), K_mesh mean median {:.4e} N/m (p5 {:.4e}, p95 {:.4e})\n",
        t.samples.len(),
        l.p50,
        l.p5,
        l.p95,
        k.p50,
        k.p5,
        k.p95
    )
}

/// One line for a run with faults.
fn fault_line(faulty: &VariantResult, cmp: &FaultComparison) -> String {
    let f = faults_out::summary(faulty, cmp);
    format!(
        "faults ({}): K_mesh drop max {:.3} %, mean {:.3} %; LSTE rise max {:.4} µm (healthy twin in faults.csv)\n",
        cmp.label, f.k_mesh_drop_max_percent, f.k_mesh_mean_drop_percent, f.lste_rise_max_um
    )
}

/// The text `gearmesh run` prints after a run with CSV or Parquet tables.
pub fn summary_text(loaded: &Loaded, opts: &RunOptions, out: &RunOutcome) -> String {
    let shown = opts.out.display();
    if let Some(st) = &loaded.study {
        return format!(
            "gearmesh: study of {} ({} variants)\n{}results in {shown}\n",
            st.key,
            out.results.len(),
            export::study_table(&st.key, &out.results),
        );
    }
    let s = &out.results[0].summary;
    let mut extra = out
        .tolerance
        .as_ref()
        .map(tolerance_line)
        .unwrap_or_default();
    if let Some(cmp) = &out.fault {
        extra += &fault_line(&out.results[0], cmp);
    }
    if let Some(d) = &out.dynamics {
        extra += &crate::dynamics_out::line(d);
    }
    format!(
        "gearmesh: {} positions, contact ratio {:.4}, K_mesh mean {:.4e} N/m (min {:.4e}, max {:.4e}), LSTE p-p {:.4} µm\n{extra}results in {shown}\n",
        loaded.variants[0].analysis.sweep().len(),
        s.contact_ratio,
        s.k_mesh_mean_n_per_m,
        s.k_mesh_min_n_per_m,
        s.k_mesh_max_n_per_m,
        s.lste_pp_um,
    )
}
