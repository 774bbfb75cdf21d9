//! The command-line interface: the argument definitions (the source of `--help` and of the
//! shell completions). The commands themselves are in [`crate::run`] and [`crate::check`].

use std::path::PathBuf;

use clap::{Parser, Subcommand};
use gearmesh_report::run::{self, Export};

use crate::check::CheckArgs;

/// The `gearmesh` command.
#[derive(Debug, Parser)]
#[command(
    name = "gearmesh",
    version,
    about = "Gear mesh stiffness, static transmission error and load sharing of spur, helical and internal pairs (Chen et al. 2020 model)",
    long_about = "Gear mesh stiffness, static transmission error and load sharing of spur, helical and internal pairs by the analytical model of \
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
    /// Import the cylindrical and planetary stages of a REXS gear unit (.rexs XML or .rexsj JSON)
    /// as one commented input file per stage (docs/rexs.md).
    Import(crate::import::ImportArgs),
    /// Print the Markdown reference of the input keys and output columns.
    Reference,
    /// Print a shell completion script (e.g. `gearmesh completions bash > /etc/bash_completion.d/gearmesh`).
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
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
    /// The report's format.
    pub fn report(self) -> run::Format {
        match self {
            Self::Csv => run::Format::Csv,
            Self::Json => run::Format::Json,
            Self::Parquet => run::Format::Parquet,
        }
    }
}

/// Arguments of `gearmesh run`.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Input file (TOML): a pair, or a gear unit (`[unit]` and `[[stage]]` tables, docs/input.md
    /// §7: every stage at its carried torque and speed into `OUT/stage{k}/`, plus
    /// `unit_summary.csv`). Without it, the built-in default: the paper's Table 1 pair,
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
    #[arg(long, value_name = "N", default_value_t = run::DEFAULT_MAX_POSITIONS)]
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
    #[arg(long, conflicts_with = "components")]
    pub no_components: bool,
    /// Write components.csv even above 100,000 positions (where it is left out by default).
    #[arg(long)]
    pub components: bool,
    /// Print nothing but errors (no progress bar, summary or warnings).
    #[arg(long, short)]
    pub quiet: bool,
}

impl RunArgs {
    /// What the report writes, and where.
    pub fn options(&self) -> run::RunOptions {
        run::RunOptions {
            out: self.out.clone(),
            max_positions: self.max_positions,
            exports: self.export.clone(),
            format: self.format.report(),
            plots: !self.no_plots,
            components: match (self.components, self.no_components) {
                (true, _) => run::Components::Always,
                (_, true) => run::Components::Never,
                _ => run::Components::Auto,
            },
        }
    }
}
