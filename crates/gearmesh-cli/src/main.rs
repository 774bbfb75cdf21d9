//! `gearmesh`: spur-gear mesh excitations from a TOML file (or the built-in Table 1 case).
//!
//! Exit codes: 0 success, 2 invalid input, 1 any other failure.

mod export;
mod outline;
mod output_dir;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::{Parser, Subcommand};
use gearmesh::deviations::PreparedDeviations;
use gearmesh::mesh_cycle::{for_each_position, SummaryBuilder};
use gearmesh::{Analysis, InputError, InputSpec};

#[derive(Debug, Parser)]
#[command(
    name = "gearmesh",
    version,
    about = "Spur-gear mesh stiffness, static transmission error and load sharing (Chen et al. 2020 model)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Solve the mesh over the sweep and write mesh.csv, components.csv and summary.json.
    Run(RunArgs),
    /// Write the modelled tooth outline of each gear (CSV and an SVG drawing with its root,
    /// base and form circles) into a folder.
    ToothOutline(ToothOutlineArgs),
}

#[derive(Debug, clap::Args)]
struct ToothOutlineArgs {
    /// Input file (TOML); without it, the built-in Table 1 case.
    config: Option<PathBuf>,
    /// Folder to write pinion_tooth.{csv,svg} and gear_tooth.{csv,svg} into.
    #[arg(long, short, default_value = "gearmesh-tooth")]
    out: PathBuf,
}

fn tooth_outline(args: &ToothOutlineArgs) -> Result<(), Failure> {
    let (_, analysis) = load(args.config.as_deref())?;
    for path in outline::write_tooth_outlines(&analysis, &args.out)? {
        println!("wrote {}", path.display());
    }
    Ok(())
}

#[derive(Debug, clap::Args)]
struct RunArgs {
    /// Input file (TOML). Without it, the built-in default: the paper's Table 1 pair,
    /// r_int = 6 mm, T0 = 40 N·m, nonlinear contact, coupling on, 360 positions.
    config: Option<PathBuf>,
    /// Output folder (replaced if it holds an earlier gearmesh result; refused otherwise).
    #[arg(long, short, default_value = "gearmesh-out")]
    out: PathBuf,
    /// Print nothing but errors.
    #[arg(long, short)]
    quiet: bool,
}

/// An error with its exit code.
enum Failure {
    Input(InputError),
    Other(anyhow::Error),
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Self::Other(e)
    }
}

fn load(config: Option<&Path>) -> Result<(InputSpec, Analysis), Failure> {
    let spec = match config {
        None => InputSpec::paper_table1(),
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read input file {}", path.display()))?;
            gearmesh::spec::parse_toml(&text).map_err(Failure::Input)?
        }
    };
    let analysis = Analysis::try_from(&spec).map_err(Failure::Input)?;
    Ok((spec, analysis))
}

fn run(args: &RunArgs) -> Result<(), Failure> {
    let (spec, analysis) = load(args.config.as_deref())?;
    let prepared = analysis.prepare();
    let deviations = PreparedDeviations::new(&analysis.pair, &analysis.deviations);
    let force = analysis.force();
    let pair_columns = prepared.pairs_in_zone(0.0).0;
    let staging = output_dir::Staging::new(&args.out)?;
    let mut mesh = export::MeshCsv::new(staging.create("mesh.csv")?, pair_columns)
        .context("writing mesh.csv")?;
    let mut comps = export::ComponentsCsv::new(staging.create("components.csv")?)
        .context("writing components.csv")?;
    let mut summary = SummaryBuilder::new(&prepared, &analysis.sweep);
    let mut io_error: Option<csv::Error> = None;
    for_each_position(&prepared, &deviations, force, &analysis.sweep, |p| {
        summary.push(p);
        if io_error.is_none() {
            if let Err(e) = mesh.push(p).and_then(|()| comps.push(p)) {
                io_error = Some(e);
            }
        }
    })
    .context("solving the mesh")?;
    if let Some(e) = io_error {
        return Err(anyhow::Error::from(e)
            .context("writing the CSV files")
            .into());
    }
    mesh.finish().context("writing mesh.csv")?;
    comps.finish().context("writing components.csv")?;
    let warnings = analysis.warnings(&prepared, &summary);
    let summary = summary.finish();
    export::write_summary_json(
        staging.create("summary.json")?,
        &analysis,
        &prepared,
        &summary,
        &spec,
        &warnings,
    )
    .context("writing summary.json")?;
    staging.commit()?;
    for w in &warnings {
        eprintln!("warning: {}", w.message);
    }
    if !args.quiet {
        println!(
            "gearmesh: {} positions, contact ratio {:.4}, K_mesh mean {:.4e} N/m (min {:.4e}, max {:.4e}), LSTE p-p {:.4} µm",
            analysis.sweep.len(),
            summary.contact_ratio,
            summary.k_mesh_mean_n_per_m,
            summary.k_mesh_min_n_per_m,
            summary.k_mesh_max_n_per_m,
            summary.lste_pp_um
        );
        println!("results in {}", args.out.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Run(args) => run(args),
        Command::ToothOutline(args) => tooth_outline(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(e)) => {
            eprint!("error: {e}");
            ExitCode::from(2)
        }
        Err(Failure::Other(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}
