//! The `gearmesh` command as a library, so that its pieces (input loading and studies, the
//! sweep runner, exporters, figures, the generated reference text) are tested in-process; the
//! binary in `main.rs` only parses arguments and maps failures to exit codes.
//!
//! Exit codes: 0 success, 2 invalid input (the input file — unreadable, not UTF-8, a folder, or
//! invalid —, a `[study]` or an argument such as `--export fourier:N`) or a refused output
//! folder, 1 any other failure (including an output folder locked by another run), 130 when
//! interrupted by a signal.

pub mod check;
pub mod cli;
pub mod example;

pub use gearmesh_report::{
    config, dynamics_out, dynamics_plots, export, faults_out, fourier, outline, output_dir, plots,
    reference, runner, table, Failure,
};
