//! `gearmesh run`: loads the input, runs [`gearmesh_report::run::run`] (a pair) or
//! [`gearmesh_report::unit::run_unit`] (a gear unit) with a progress bar, and prints the
//! warnings and the summary (or `result.json`, `unit_summary.json` for a unit, with
//! `--format json`).

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

use anyhow::Context;
use gearmesh::planetary::PlanetarySet;
use gearmesh_report::planetary::{self, PlanetaryOutcome};
use gearmesh_report::run::{self, RunOutcome};
use gearmesh_report::runner::Progress;
use gearmesh_report::unit::{self, Input, LoadedUnit, UnitOutcome};
use gearmesh_report::{tolerance, Failure};

use crate::cli::{Format, RunArgs};
use crate::term::print;

/// The indicatif bar of each stage (the sweeps' positions, the tolerance samples): drawn on
/// stderr only after the stage has taken half a second, only when stderr is a terminal, never
/// with `--quiet`.
struct Bar {
    bar: indicatif::ProgressBar,
    start: Instant,
    allowed: bool,
    shown: bool,
}

impl Bar {
    fn new(quiet: bool) -> Self {
        Self {
            bar: indicatif::ProgressBar::hidden(),
            start: Instant::now(),
            allowed: !quiet && std::io::stderr().is_terminal(),
            shown: false,
        }
    }
}

impl Progress for Bar {
    fn start(&mut self, total: u64, unit: &'static str) {
        let bar = indicatif::ProgressBar::with_draw_target(
            Some(total),
            indicatif::ProgressDrawTarget::hidden(),
        );
        if let Ok(style) = indicatif::ProgressStyle::with_template(&format!(
            "{{spinner}} [{{elapsed_precise}}] {{wide_bar}} {{human_pos}}/{{human_len}} {unit} ({{eta}} left)"
        )) {
            bar.set_style(style);
        }
        self.bar = bar;
        self.start = Instant::now();
        self.shown = false;
    }

    fn advance(&mut self, n: u64) {
        self.bar.inc(n);
        if self.allowed && !self.shown && self.start.elapsed() > Duration::from_millis(500) {
            self.bar
                .set_draw_target(indicatif::ProgressDrawTarget::stderr());
            self.shown = true;
        }
    }

    fn finish(&mut self) {
        self.bar.finish_and_clear();
    }
}

/// Streams `name` (`result.json`) from the output folder to `out` (it can be GBs: never read
/// whole).
fn print_json(args: &RunArgs, name: &str, out: &mut dyn Write) -> Result<(), Failure> {
    let f =
        std::fs::File::open(args.out.join(name)).with_context(|| format!("reading {name} back"))?;
    match std::io::copy(&mut std::io::BufReader::new(f), out) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(anyhow::Error::from(e)
            .context(format!("printing {name}"))
            .into()),
        _ => Ok(()),
    }
}

/// What `gearmesh run` produced: one pair's run or a unit's.
#[derive(Debug)]
pub enum Outcome {
    /// A pair file's run (boxed: the larger of the two).
    Pair(Box<RunOutcome>),
    /// A unit file's run.
    Unit(UnitOutcome),
    /// A planetary set's run.
    Planetary(Box<PlanetaryOutcome>),
}

/// `gearmesh run`: a pair file (or the default) by [`run_pair`], a unit file by [`run_unit`].
pub fn run(args: &RunArgs, out: &mut dyn Write) -> Result<Outcome, Failure> {
    match unit::load_input(args.config.as_deref())? {
        Input::Pair(loaded) => run_pair(&loaded, args, out).map(|o| Outcome::Pair(Box::new(o))),
        Input::Unit(u) => run_unit(&u, args, out).map(Outcome::Unit),
        Input::Planetary(set) => {
            run_planetary(&set, args, out).map(|o| Outcome::Planetary(Box::new(o)))
        }
    }
}

/// A planetary set: the report's set run, its notes, and the summary lines (`summary.json`
/// with `--format json`).
pub fn run_planetary(
    set: &PlanetarySet,
    args: &RunArgs,
    out: &mut dyn Write,
) -> Result<PlanetaryOutcome, Failure> {
    let opts = args.options();
    let outcome = planetary::run_planetary(set, &opts)?;
    for n in &outcome.notes {
        eprintln!("warning: {n}");
    }
    match args.format {
        Format::Json => print_json(args, "summary.json", out)?,
        Format::Csv | Format::Parquet if !args.quiet => {
            print(out, &planetary::summary_text(set, &opts, &outcome))?
        }
        Format::Csv | Format::Parquet => {}
    }
    Ok(outcome)
}

/// A gear unit: the report's unit run, then its notes, every stage's warnings (named by stage)
/// and one line per stage (`unit_summary.json` with `--format json`).
pub fn run_unit(
    u: &LoadedUnit,
    args: &RunArgs,
    out: &mut dyn Write,
) -> Result<UnitOutcome, Failure> {
    let opts = args.options();
    let outcome = unit::run_unit(u, &opts, &mut Bar::new(args.quiet))?;
    for n in &outcome.notes {
        eprintln!("warning: {n}");
    }
    if !args.quiet {
        for (k, o) in outcome.stages.iter().enumerate() {
            for w in o.warnings() {
                eprintln!("warning: stage {}: {w}", k + 1);
            }
        }
    }
    match args.format {
        Format::Json => print_json(args, "unit_summary.json", out)?,
        Format::Csv | Format::Parquet if !args.quiet => {
            print(out, &unit::summary_text(u, &opts, &outcome.rows))?
        }
        Format::Csv | Format::Parquet => {}
    }
    Ok(outcome)
}

/// A pair: the report's run, then the notes, warnings and summary on the terminal (nothing but
/// the notes, and result.json for `--format json`, with `--quiet`).
pub fn run_pair(
    loaded: &gearmesh_report::config::Loaded,
    args: &RunArgs,
    out: &mut dyn Write,
) -> Result<RunOutcome, Failure> {
    let opts = args.options();
    let outcome = run::run(loaded, &opts, &mut Bar::new(args.quiet))?;
    for n in &outcome.notes {
        eprintln!("warning: {n}");
    }
    if args.quiet {
        // The requested output is printed with --quiet too (it silences only the progress bar,
        // the summary line and the warnings).
        if args.format == Format::Json {
            print_json(args, "result.json", out)?;
        }
        return Ok(outcome);
    }
    for w in outcome.warnings() {
        eprintln!("warning: {w}");
    }
    if let Some(t) = &outcome.tolerance {
        for w in tolerance::sample_warnings(t) {
            eprintln!("warning: {w}");
        }
    }
    match args.format {
        Format::Json => print_json(args, "result.json", out)?,
        Format::Csv | Format::Parquet => print(out, &run::summary_text(loaded, &opts, &outcome))?,
    }
    Ok(outcome)
}
