//! The command-line interface: argument definitions (the source of `--help` and of the shell
//! completions) and the `run` command that ties loading, solving, exporting and plotting.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::{Parser, Subcommand};

use crate::check::CheckArgs;
use crate::config::{Loaded, Variant};
use crate::runner::{Progress, VariantResult};
use crate::table::TableStream;
use crate::{export, output_dir, plots, runner, Failure};

/// The `gearmesh` command.
#[derive(Debug, Parser)]
#[command(
    name = "gearmesh",
    version,
    about = "Spur-gear mesh stiffness, static transmission error and load sharing (Chen et al. 2020 model)",
    long_about = "Spur-gear mesh stiffness, static transmission error and load sharing by the analytical model of \
Chen, Zhou, Zhai & Wang (Mech. Mach. Theory 149, 2020, 103838).\n\n\
Start with `gearmesh run` (the built-in default case), `gearmesh example > pair.toml` (a complete commented \
input file) and `gearmesh check pair.toml`.\n\n\
Exit codes: 0 success, 2 invalid input or a refused output folder, 1 any other failure (including an \
output folder in use by another run), 130 interrupted (the unfinished results removed)."
)]
pub struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Solve the mesh over the sweep; write results, figures and exports into the output folder.
    Run(RunArgs),
    /// Validate an input file and print the derived geometry and contact ratio, without solving.
    Check(CheckArgs),
    /// Print a complete commented input file (every key, its default and unit) that runs unchanged.
    Example,
    /// Print the Markdown reference of the input keys and output columns.
    Reference,
    /// Print a shell completion script (e.g. `gearmesh completions bash > /etc/bash_completion.d/gearmesh`).
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
}

/// An export requested with `--export`.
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

/// Format of the full result.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// mesh.csv and components.csv (study.csv for a study) and a one-line summary on stdout.
    Csv,
    /// Also result.json (every position, summary, geometry, settings, input), printed on stdout.
    Json,
    /// The tables as Apache Parquet instead of CSV (mesh.parquet, components.parquet,
    /// study.parquet, tolerance.parquet: the CSV's columns and units, typed), for pandas, polars,
    /// Spark and MATLAB's parquetread.
    Parquet,
}

impl Format {
    /// The format of the result tables.
    pub fn tables(self) -> crate::table::TableFormat {
        match self {
            Self::Parquet => crate::table::TableFormat::Parquet,
            Self::Csv | Self::Json => crate::table::TableFormat::Csv,
        }
    }
}

/// Arguments of `gearmesh run`.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Input file (TOML). Without it, the built-in default: the paper's Table 1 pair,
    /// r_int = 6 mm, T0 = 40 N·m, nonlinear contact, coupling on, 360 positions.
    pub config: Option<PathBuf>,
    /// Output folder. Replaced only if it holds exactly an earlier gearmesh result (its
    /// `.gearmesh-manifest.json` lists every file); anything else, or a symbolic link, is
    /// refused (exit 2) and left untouched. Locked while the run writes (`.NAME.gearmesh-lock`).
    #[arg(long, short, default_value = "gearmesh-out")]
    pub out: PathBuf,
    /// Most work one run may do, in spur positions: sweep positions × study variants, plus
    /// tolerance samples × positions per cycle, a sliced position counted by its cost (its
    /// contacts). Larger runs are refused with the estimate of time and table size.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_POSITIONS)]
    pub max_positions: u64,
    /// Extra exports for dynamic models: `fourier:N` (fourier.json, the first N harmonics of
    /// K_mesh and the transmission errors over a mesh cycle) or `table` (table.csv on a uniform
    /// angle grid). Repeat for both.
    #[arg(long, value_name = "fourier:N|table")]
    pub export: Vec<Export>,
    /// Format of the full result: `json` also writes result.json and prints it on stdout.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub format: Format,
    /// Skip the figures (faster for very long sweeps).
    #[arg(long)]
    pub no_plots: bool,
    /// Skip components.csv (every compliance of every pair: the largest file by far, about
    /// 400 bytes per position).
    #[arg(long)]
    pub no_components: bool,
    /// Print nothing but errors (no progress bar, summary or warnings).
    #[arg(long, short)]
    pub quiet: bool,
}

/// Default of `--max-positions`: 10⁸ position solves (the largest single sweep the input allows,
/// `gearmesh::spec::MAX_POSITIONS`), about 2–3 minutes on one core at the measured ≈ 1.5 µs per
/// position with CSV output (BENCHMARKS.md), and ≈ 15 GB of `mesh.csv`.
pub const DEFAULT_MAX_POSITIONS: u64 = 100_000_000;

/// Checks the total work of the run (`gearmesh::work`: positions × contacts per position over
/// every variant and tolerance sample) against `--max-positions`, counted in spur-position
/// equivalents (the run's estimated time over that of one spur position), before anything is
/// written; the refusal says how long it would take and how many GB of tables it would write.
fn check_work(args: &RunArgs, loaded: &Loaded) -> Result<(), Failure> {
    let work = loaded
        .variants
        .iter()
        .map(|v| gearmesh::work::estimate(&v.analysis))
        .fold(
            gearmesh::work::WorkEstimate::ZERO,
            gearmesh::work::WorkEstimate::plus,
        );
    let equivalents = work.position_equivalents();
    if equivalents <= args.max_positions {
        return Ok(());
    }
    Err(Failure::input(
        "--max-positions",
        &args.max_positions.to_string(),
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
            work.describe(!args.no_components)
        ),
    ))
}

/// Writes `text` to `out`; a closed pipe (`gearmesh example | head`) is not an error.
pub fn print(out: &mut dyn Write, text: &str) -> anyhow::Result<()> {
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}

/// The indicatif bar: drawn on stderr only after the run has taken half a second, only when
/// stderr is a terminal, never with `--quiet`.
struct Bar {
    bar: indicatif::ProgressBar,
    start: Instant,
    allowed: bool,
    shown: bool,
}

impl Bar {
    fn new(total: u64, quiet: bool) -> Self {
        let bar = indicatif::ProgressBar::with_draw_target(
            Some(total),
            indicatif::ProgressDrawTarget::hidden(),
        );
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {wide_bar} {human_pos}/{human_len} positions ({eta} left)",
        ) {
            bar.set_style(style);
        }
        Self {
            bar,
            start: Instant::now(),
            allowed: !quiet && std::io::stderr().is_terminal(),
            shown: false,
        }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Progress for Bar {
    fn advance(&mut self, n: u64) {
        self.bar.inc(n);
        if self.allowed && !self.shown && self.start.elapsed() > Duration::from_millis(500) {
            self.bar
                .set_draw_target(indicatif::ProgressDrawTarget::stderr());
            self.shown = true;
        }
    }
}

/// The settings line under each figure title, leaving out what the study varies.
pub fn settings_line(v: &Variant, study_key: Option<&str>) -> String {
    let a = &v.analysis;
    let p = a.pair();
    let varied = |keys: &[&str]| {
        study_key.is_some_and(|k| {
            keys.iter()
                .any(|s| k == *s || k.ends_with(&format!(".{s}")))
        })
    };
    let mut items = Vec::new();
    let f = |x: f64| format!("{}", (x * 1e4).round() / 1e4);
    if !varied(&["teeth"]) {
        items.push(format!("z = {}/{}", p.pinion.teeth, p.gear.teeth));
    }
    let h = &p.helix;
    if !varied(&["module_mm"]) {
        if h.is_spur() {
            items.push(format!("m = {} mm", f(p.module * 1e3)));
        } else {
            items.push(format!("m_n = {} mm", f(h.normal_module * 1e3)));
        }
    }
    if !varied(&["pressure_angle_deg"]) {
        if h.is_spur() {
            items.push(format!("α₀ = {}°", f(p.pressure_angle.to_degrees())));
        } else {
            items.push(format!(
                "α_n = {}°",
                f(h.normal_pressure_angle.to_degrees())
            ));
        }
    }
    if !varied(&["helix_angle_deg"]) && !h.is_spur() {
        items.push(format!("β = {}°", f(h.helix_angle.to_degrees())));
    }
    if !varied(&["face_width_mm"]) {
        items.push(format!("W = {} mm", f(p.face_width * 1e3)));
    }
    if !varied(&["profile_shift"]) && (p.pinion.profile_shift != 0.0 || p.gear.profile_shift != 0.0)
    {
        items.push(format!(
            "x = {}/{}",
            f(p.pinion.profile_shift),
            f(p.gear.profile_shift)
        ));
    }
    if !varied(&["bore_radius_mm", "rim_outer_radius_mm"]) {
        let what = if p.is_internal() {
            "internal gear, r_int/R_o"
        } else {
            "r_int"
        };
        items.push(format!(
            "{what} = {}/{} mm",
            f(p.pinion.bore_radius * 1e3),
            f(p.gear.bore_radius * 1e3)
        ));
    }
    if !varied(&["torque_nm"]) {
        items.push(format!("T₀ = {} N·m", f(a.torque())));
    }
    let d = a.deviations();
    if !varied(&["amplitude_um", "length_mm", "length_measure", "shape"]) {
        let ca = |r: &Option<gearmesh::deviations::TipRelief>| r.map_or(0.0, |r| r.amplitude * 1e6);
        if d.pinion_relief.is_some() || d.gear_relief.is_some() {
            items.push(format!(
                "tip relief {}/{} µm",
                f(ca(&d.pinion_relief)),
                f(ca(&d.gear_relief))
            ));
        }
    }
    let s = a.settings();
    if !varied(&["contact"]) {
        items.push(format!("{:?} contact", s.contact).to_lowercase());
    }
    if !varied(&["coupling"]) {
        items.push(format!(
            "coupling {}",
            if s.coupling { "on" } else { "off" }
        ));
    }
    if !varied(&[
        "teeth",
        "profile_shift",
        "addendum_coeff",
        "module_mm",
        "pressure_angle_deg",
    ]) {
        if h.is_spur() {
            items.push(format!("ε = {:.3}", p.contact_ratio));
        } else {
            items.push(format!(
                "ε_α = {:.3}, ε_β = {:.3}",
                p.contact_ratio, h.overlap_ratio
            ));
        }
    }
    let l = a.lead();
    if !l.is_empty() {
        items.push(format!(
            "crowning {}/{} µm, F_βy = {} µm",
            f(l.pinion().crowning * 1e6),
            f(l.gear().crowning * 1e6),
            f(l.misalignment() * 1e6)
        ));
    }
    if s.slices > 1 {
        items.push(format!(
            "{} slices{}",
            s.slices,
            if s.slice_coupling { " (coupled)" } else { "" }
        ));
    }
    items.join(", ")
}

/// Checks the requested exports against the sweeps before anything is solved.
fn check_exports(args: &RunArgs, loaded: &Loaded) -> Result<(), Failure> {
    for e in &args.export {
        if let Export::Fourier(n) = e {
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
    }
    Ok(())
}

/// Runs the `[tolerance]` Monte Carlo study of `variant` on all rayon threads (bit-identical to
/// a serial run) and writes `tolerance.csv` (one row per sample) and `tolerance_summary.json`.
fn run_tolerance(
    variant: &Variant,
    study: &gearmesh::ToleranceStudy,
    staging: &output_dir::Staging,
    args: &RunArgs,
) -> Result<gearmesh::ToleranceResult, Failure> {
    let a = &variant.analysis;
    let prepared = a.prepare();
    let mut bar = Bar::new(study.samples() as u64, args.quiet);
    let result = gearmesh::tolerance::run_study(
        &prepared,
        study,
        a.deviations(),
        a.force(),
        a.sweep(),
        true,
    )
    .map_err(|e| anyhow::anyhow!("tolerance study: {e}"))?;
    bar.advance(study.samples() as u64);
    bar.finish();
    if let Some(s) = result.samples.iter().find(|s| {
        ![s.lste_pp_um, s.k_mesh_mean_n_per_m, s.k_mesh_ripple_n_per_m]
            .iter()
            .chain(&s.values)
            .all(|v| v.is_finite())
    }) {
        return Err(anyhow::anyhow!(
            "tolerance sample {} has a non-finite result: nothing was written; please report this input",
            s.index
        )
        .into());
    }
    let name = format!("tolerance.{}", args.format.tables().extension());
    let def = export::ToleranceTable {
        parameters: study.vary().iter().map(|(k, _, _)| k.clone()).collect(),
    };
    crate::table::write_all(
        staging.create(&name)?,
        args.format.tables(),
        def,
        &result.samples,
    )
    .with_context(|| format!("writing {name}"))?;
    let doc = serde_json::json!({
        "samples": study.samples(),
        "seed": study.seed(),
        "positions_per_cycle": a.sweep().positions_per_cycle,
        "vary": study.vary().iter().map(|(k, _, d)| serde_json::json!({"parameter": k, "distribution": d})).collect::<Vec<_>>(),
        "lste_pp_um": result.lste_pp_um,
        "k_mesh_mean_n_per_m": result.k_mesh_mean_n_per_m,
        "k_mesh_ripple_n_per_m": result.k_mesh_ripple_n_per_m,
    });
    serde_json::to_writer_pretty(staging.create("tolerance_summary.json")?, &doc)
        .context("writing tolerance_summary.json")?;
    Ok(result)
}

/// One line summarising a tolerance study.
fn tolerance_line(t: &gearmesh::ToleranceResult) -> String {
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

/// What `run` reports back (for the summary line and tests).
#[derive(Debug)]
pub struct RunOutcome {
    /// One result per variant.
    pub results: Vec<VariantResult>,
    /// Files written into the output folder, sorted.
    pub files: Vec<String>,
}

/// `gearmesh run`: loads, validates everything up front, solves every variant while streaming
/// the results into a staging folder, draws the figures, writes the exports and moves the
/// folder into place. Prints to `out` (stdout) unless `--quiet`.
pub fn run(args: &RunArgs, out: &mut dyn Write) -> Result<RunOutcome, Failure> {
    let loaded = crate::config::load(args.config.as_deref())?;
    check_exports(args, &loaded)?;
    check_work(args, &loaded)?;
    if loaded.study.is_some()
        && loaded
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
    if loaded.study.is_some() && loaded.variants[0].spec.dynamics.is_some() {
        return Err(Failure::input(
            "dynamics",
            "",
            "a [dynamics] run cannot be combined with a [study]: run them from separate files",
        ));
    }
    let staging = output_dir::Staging::new(&args.out, "gearmesh run")?;
    let total: u64 = loaded
        .variants
        .iter()
        .map(|v| v.analysis.sweep().len() as u64)
        .sum();
    let mut bar = Bar::new(total, args.quiet);
    let study_key = loaded.study.as_ref().map(|s| s.key.as_str());
    let mut json = match args.format {
        Format::Json => Some(
            export::JsonResult::new(staging.create("result.json")?, loaded.study.as_ref())
                .context("writing result.json")?,
        ),
        Format::Csv | Format::Parquet => None,
    };
    let mut results = Vec::new();
    let mut fault: Option<crate::faults_out::FaultComparison> = None;
    if loaded.study.is_none() {
        let v = &loaded.variants[0];
        let cols = export::pair_columns(&v.analysis);
        let tables = args.format.tables();
        let mesh_name = format!("mesh.{}", tables.extension());
        let comps_name = format!("components.{}", tables.extension());
        let mut mesh = TableStream::new(
            staging.create(&mesh_name)?,
            tables,
            export::MeshTable { pair_columns: cols },
        )
        .with_context(|| format!("writing {mesh_name}"))?;
        let mut comps = match args.no_components {
            true => None,
            false => Some(
                TableStream::new(
                    staging.create(&comps_name)?,
                    tables,
                    export::ComponentsTable,
                )
                .with_context(|| format!("writing {comps_name}"))?,
            ),
        };
        if let Some(j) = json.as_mut() {
            j.begin_variant(1, "").context("writing result.json")?;
        }
        let mut passes = crate::faults_out::PassTracker::new(&v.analysis);
        let r = runner::solve(v, &mut bar, |p| {
            if let Some(t) = passes.as_mut() {
                t.push(p);
            }
            mesh.push(p)
                .with_context(|| format!("writing {mesh_name}"))?;
            if let Some(c) = comps.as_mut() {
                c.push(p).with_context(|| format!("writing {comps_name}"))?;
            }
            if let Some(j) = json.as_mut() {
                j.push(p).context("writing result.json")?;
            }
            Ok(())
        })?;
        mesh.finish()
            .with_context(|| format!("writing {mesh_name}"))?;
        if let Some(c) = comps {
            c.finish()
                .with_context(|| format!("writing {comps_name}"))?;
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
            j.end_variant(&v.analysis, &r.summary, &r.warnings, &v.spec)
                .context("writing result.json")?;
        }
        if let Some(t) = passes {
            let cmp = crate::faults_out::compare(v, t)?;
            crate::faults_out::write_csv(staging.create("faults.csv")?, &r, &cmp)
                .context("writing faults.csv")?;
            crate::faults_out::write_summary(
                staging.create("faults_summary.json")?,
                &v.analysis,
                &r,
                &cmp,
            )
            .context("writing faults_summary.json")?;
            fault = Some(cmp);
        }
        results.push(r);
    } else {
        let cols = loaded
            .variants
            .iter()
            .map(|v| export::pair_columns(&v.analysis))
            .max()
            .unwrap_or(1);
        let study_name = format!("study.{}", args.format.tables().extension());
        let mut csv = TableStream::new(
            staging.create(&study_name)?,
            args.format.tables(),
            export::StudyTable {
                pair_columns: cols,
                numeric_values: loaded.variants.iter().all(|v| {
                    matches!(
                        v.value,
                        Some(toml::Value::Integer(_) | toml::Value::Float(_))
                    )
                }),
            },
        )
        .with_context(|| format!("writing {study_name}"))?;
        for v in &loaded.variants {
            let value = v.value_text();
            if let Some(j) = json.as_mut() {
                j.begin_variant(v.number, &value)
                    .context("writing result.json")?;
            }
            let r = runner::solve(v, &mut bar, |p| {
                let row = export::StudyRow {
                    variant: v.number,
                    value: &value,
                    point: p,
                };
                csv.push(&row)
                    .with_context(|| format!("writing {study_name}"))?;
                if let Some(j) = json.as_mut() {
                    j.push(p).context("writing result.json")?;
                }
                Ok(())
            })
            .with_context(|| {
                format!(
                    "study variant {} ({} = {value})",
                    v.number,
                    study_key.unwrap_or("")
                )
            })?;
            if let Some(j) = json.as_mut() {
                j.end_variant(&v.analysis, &r.summary, &r.warnings, &v.spec)
                    .context("writing result.json")?;
            }
            results.push(r);
        }
        csv.finish()
            .with_context(|| format!("writing {study_name}"))?;
        let key = study_key.unwrap_or("");
        export::write_study_summary(staging.create("study_summary.csv")?, key, &results)
            .context("writing study_summary.csv")?;
        let summaries: Vec<serde_json::Value> = loaded
            .variants
            .iter()
            .zip(&results)
            .map(|(v, r)| {
                let mut buf = Vec::new();
                export::write_summary_json(&mut buf, &v.analysis, &r.summary, &v.spec, &r.warnings)
                    .ok();
                let mut val: serde_json::Value = serde_json::from_slice(&buf).unwrap_or_default();
                if let Some(o) = val.as_object_mut() {
                    o.insert("variant".into(), v.number.into());
                    o.insert("value".into(), v.value_text().into());
                }
                val
            })
            .collect();
        let doc = serde_json::json!({
            "study": { "key": key, "values": loaded.variants.iter().map(Variant::value_text).collect::<Vec<_>>() },
            "variants": summaries,
            "gearmesh_version": env!("CARGO_PKG_VERSION"),
        });
        serde_json::to_writer_pretty(staging.create("summary.json")?, &doc)
            .context("writing summary.json")?;
    }
    bar.finish();
    if let Some(j) = json {
        j.finish().context("writing result.json")?;
    }
    for e in &args.export {
        match e {
            Export::Fourier(n) => {
                let mut w = staging.create("fourier.json")?;
                export::write_fourier(&mut w, &results, *n, study_key)
                    .context("writing fourier.json")?;
                w.flush().context("writing fourier.json")?;
            }
            Export::Table => {
                export::write_table(staging.create("table.csv")?, &results, study_key.is_some())
                    .context("writing table.csv")?;
            }
        }
    }
    let tolerance = match loaded.variants[0].analysis.tolerance() {
        Some(study) => Some(run_tolerance(&loaded.variants[0], study, &staging, args)?),
        None => None,
    };
    let dynamics = match &loaded.variants[0].spec.dynamics {
        Some(d) => Some(crate::dynamics_out::run(&loaded.variants[0], d, &staging)?),
        None => None,
    };
    if !args.no_plots {
        let settings = settings_line(&loaded.variants[0], study_key);
        if let Some(d) = &dynamics {
            crate::dynamics_plots::render(&staging.path("."), d, &settings)?;
        }
        if let Some(t) = &tolerance {
            let parameters: Vec<String> = loaded.variants[0]
                .analysis
                .tolerance()
                .map(|s| s.vary().iter().map(|(k, _, _)| k.clone()).collect())
                .unwrap_or_default();
            plots::render_tolerance(&staging.path("."), t, &parameters, &settings)?;
        }
        let set = plots::FigureSet {
            variants: &results,
            study_key,
            settings: &settings,
        };
        plots::render_all(&staging.path("."), &set)?;
        plots::render_span(&staging.path("."), &set)?;
        if let Some(cmp) = &fault {
            plots::render_faults(&staging.path("."), &set, &results[0], cmp)?;
        }
        // The contact pattern of a sliced pair (its first variant; docs/model.md §22).
        if let Some(pt) = results.first().and_then(|r| r.pattern.as_ref()) {
            plots::render_pattern(&staging.path("."), &set, pt)?;
        }
    }
    let files = staging.files().context("listing the results")?;
    let notes = staging.commit("gearmesh run")?;
    for n in &notes {
        eprintln!("warning: {n}");
    }
    if args.format == Format::Json {
        // The requested output, printed with --quiet too (which silences only the progress,
        // the summary line and the warnings). Streamed from the file, never read into memory
        // whole (it can be GBs).
        let f = std::fs::File::open(args.out.join("result.json"))
            .context("reading result.json back")?;
        match std::io::copy(&mut std::io::BufReader::new(f), out) {
            Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                return Err(anyhow::Error::from(e)
                    .context("printing result.json")
                    .into())
            }
            _ => {}
        }
    }
    if !args.quiet {
        let mut warned: Vec<&gearmesh::Warning> = Vec::new();
        for w in results.iter().flat_map(|r| &r.warnings) {
            if !warned.contains(&w) {
                warned.push(w);
                eprintln!("warning: {}", w.message);
            }
        }
        for w in dynamics.iter().flat_map(|d| &d.warnings) {
            eprintln!("warning: {w}");
        }
        let text = match (args.format, &loaded.study) {
            (Format::Json, _) => String::new(),
            (Format::Csv | Format::Parquet, None) => {
                let s = &results[0].summary;
                let tol = tolerance.as_ref().map(tolerance_line).unwrap_or_default();
                let tol = match &fault {
                    Some(cmp) => {
                        let f = crate::faults_out::summary(&results[0], cmp);
                        format!(
                            "{tol}faults ({}): K_mesh drop max {:.3} %, mean {:.3} %; LSTE rise max {:.4} µm (healthy twin in faults.csv)\n",
                            cmp.label,
                            f.k_mesh_drop_max_percent,
                            f.k_mesh_mean_drop_percent,
                            f.lste_rise_max_um
                        )
                    }
                    None => tol,
                };
                let tol = tol
                    + &dynamics
                        .as_ref()
                        .map(crate::dynamics_out::line)
                        .unwrap_or_default();
                format!(
                    "gearmesh: {} positions, contact ratio {:.4}, K_mesh mean {:.4e} N/m (min {:.4e}, max {:.4e}), LSTE p-p {:.4} µm\n{tol}results in {}\n",
                    loaded.variants[0].analysis.sweep().len(),
                    s.contact_ratio,
                    s.k_mesh_mean_n_per_m,
                    s.k_mesh_min_n_per_m,
                    s.k_mesh_max_n_per_m,
                    s.lste_pp_um,
                    args.out.display()
                )
            }
            (Format::Csv | Format::Parquet, Some(st)) => format!(
                "gearmesh: study of {} ({} variants)\n{}results in {}\n",
                st.key,
                results.len(),
                export::study_table(&st.key, &results),
                args.out.display()
            ),
        };
        print(out, &text)?;
    }
    Ok(RunOutcome { results, files })
}
