//! The `gearmesh` command: argument parsing (clap) and wiring over `gearmesh-report`, which
//! loads the input, runs the sweeps and writes every output; the binary in `main.rs` only parses
//! arguments and maps failures to exit codes.
//!
//! Exit codes: 0 success, 2 invalid input (the input file — unreadable, not UTF-8, a folder, or
//! invalid —, a `[study]` or an argument such as `--export fourier:N`) or a refused output
//! folder, 1 any other failure (including an output folder locked by another run), 130 when
//! interrupted by a signal.

pub mod check;
pub mod cli;
pub mod example;
pub mod run;
pub mod term;

pub use gearmesh_report::Failure;
