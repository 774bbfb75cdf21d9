//! `gearmesh check CONFIG`: validates the input (and every study variant) and prints the
//! report of [`gearmesh_report::check`], without solving.
//!
//! Extending `check` with a further output (such as the tooth-outline writer, `--tooth-outline
//! DIR`): add the option to [`CheckArgs`] and act on it in [`run`] after the report is printed;
//! [`run`] hands every validated [`gearmesh_report::config::Variant`] over, so the option sees
//! the same inputs the report describes.

use std::path::PathBuf;

use gearmesh_report::unit::{self, Input, LoadedUnit};
use gearmesh_report::{check, outline, Failure};

use crate::term::print;

/// Output format of `check`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum CheckFormat {
    /// A table for people.
    Text,
    /// One JSON document for scripts.
    Json,
}

/// Arguments of `gearmesh check`.
#[derive(Debug, Clone, clap::Args)]
pub struct CheckArgs {
    /// Input file (TOML): a pair, or a gear unit (`[unit]` and `[[stage]]`: every stage's report
    /// with its torque and speed). Without it, the built-in default case (the paper's Table 1
    /// pair).
    pub config: Option<PathBuf>,
    /// Report format.
    #[arg(long, value_enum, default_value_t = CheckFormat::Text)]
    pub format: CheckFormat,
    /// Also write the modelled tooth of each gear into DIR: `pinion_tooth.{csv,svg}` and
    /// `gear_tooth.{csv,svg}` (outline points, and a drawing with the root, base, form, pitch and
    /// tip circles). With a `[study]`, the first variant's teeth. DIR follows the rules of
    /// `run --out`: replaced only if it holds exactly an earlier gearmesh output (by its
    /// manifest), refused (exit 2, untouched) if it holds anything else or is a link.
    #[arg(long, value_name = "DIR")]
    pub tooth_outline: Option<PathBuf>,
}

/// Validates and prints the report (to `out`): of the pair, or of every stage of a unit file.
pub fn run(args: &CheckArgs, out: &mut dyn std::io::Write) -> Result<(), Failure> {
    let loaded = match unit::load_input(args.config.as_deref())? {
        Input::Pair(loaded) => loaded,
        Input::Unit(u) => return check_unit(args, &u, out),
        Input::Planetary(set) => return check_planetary(args, &set, out),
    };
    let text = match args.format {
        CheckFormat::Text => check::report_text(&loaded),
        CheckFormat::Json => {
            serde_json::to_string_pretty(&check::report_json(&loaded))
                .map_err(anyhow::Error::from)?
                + "\n"
        }
    };
    print(out, &text)?;
    if let (Some(dir), Some(v)) = (&args.tooth_outline, loaded.variants.first()) {
        let files = outline::write_tooth_outlines(&v.analysis, dir)?;
        if args.format == CheckFormat::Text {
            let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
            print(out, &format!("tooth outlines: {}\n", names.join(", ")))?;
        }
    }
    Ok(())
}

/// The check of a planetary set file: the set (assembly, phases) and its two meshes.
fn check_planetary(
    args: &CheckArgs,
    set: &gearmesh::planetary::PlanetarySet,
    out: &mut dyn std::io::Write,
) -> Result<(), Failure> {
    if args.tooth_outline.is_some() {
        return Err(Failure::input(
            "--tooth-outline",
            "",
            "is for one pair: write the sun–planet or planet–ring mesh as a pair file",
        ));
    }
    let text = match args.format {
        CheckFormat::Text => gearmesh_report::planetary::check_text(set),
        CheckFormat::Json => {
            serde_json::to_string_pretty(&gearmesh_report::planetary::check_json(set))
                .map_err(anyhow::Error::from)?
                + "\n"
        }
    };
    Ok(print(out, &text)?)
}

/// The check of a unit file: every stage's report (no tooth outlines: give a stage's file).
fn check_unit(
    args: &CheckArgs,
    u: &LoadedUnit,
    out: &mut dyn std::io::Write,
) -> Result<(), Failure> {
    if args.tooth_outline.is_some() {
        return Err(Failure::input(
            "--tooth-outline",
            "",
            "is for one pair: give the pair file of the stage instead of the unit file",
        ));
    }
    let text = match args.format {
        CheckFormat::Text => unit::check_text(u),
        CheckFormat::Json => {
            serde_json::to_string_pretty(&unit::check_json(u)).map_err(anyhow::Error::from)? + "\n"
        }
    };
    Ok(print(out, &text)?)
}
