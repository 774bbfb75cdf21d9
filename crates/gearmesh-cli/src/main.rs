//! `gearmesh`: spur, helical and internal gear mesh excitations from a TOML file (or the built-in Table 1 case).
//!
//! Exit codes: 0 success, 2 invalid input or a refused output folder, 1 any other failure (never
//! a panic trace), 130 interrupted (the unfinished results removed).

use std::process::ExitCode;

use clap::{CommandFactory, Parser};
use gearmesh_cli::cli::{Cli, Command};
use gearmesh_cli::term::print;
use gearmesh_cli::Failure;

fn dispatch(cli: &Cli) -> Result<(), Failure> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    match &cli.command {
        Command::Run(args) => gearmesh_cli::run::run(args, &mut out).map(|_| ()),
        Command::Check(args) => gearmesh_cli::check::run(args, &mut out),
        Command::Example => Ok(print(&mut out, &gearmesh_cli::example::example_toml())?),
        Command::Import(args) => gearmesh_cli::import::run(args, &mut out),
        Command::Reference => Ok(print(
            &mut out,
            &format!(
                "## Input keys\n\n{}\n## Output columns\n\n{}",
                gearmesh_report::reference::keys_markdown(),
                gearmesh_report::reference::columns_markdown()
            ),
        )?),
        Command::Completions { shell } => {
            let mut buf = Vec::new();
            clap_complete::generate(*shell, &mut Cli::command(), "gearmesh", &mut buf);
            Ok(print(&mut out, &String::from_utf8_lossy(&buf))?)
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // Ctrl-C / SIGTERM / SIGHUP remove the unfinished staging folder and the lock file.
    if let Err(e) = gearmesh_report::output_dir::install_signal_cleanup() {
        eprintln!("warning: no clean-up on interrupt: {e}");
    }
    // A panic is a bug: report it in one line with exit code 1, never as a stack trace.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("error: internal error (a bug in gearmesh, please report it): {info}");
    }));
    match std::panic::catch_unwind(|| dispatch(&cli)) {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(e)) => {
            eprint!("{e}");
            ExitCode::from(e.exit_code())
        }
        Err(_) => ExitCode::from(1),
    }
}
