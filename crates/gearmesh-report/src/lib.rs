//! gearmesh's outputs as a library, shared by the `gearmesh` command and the Python module:
//! input loading and studies, the sweep runner, the output folder and its safety rules, the
//! tables and exporters, the Fourier series, faults and dynamics output, the figures and the
//! generated reference text.

pub mod check;
pub mod config;
pub mod dynamics_out;
pub mod dynamics_plots;
pub mod export;
pub mod faults_out;
pub mod fourier;
pub mod outline;
pub mod output_dir;
pub mod planetary;
pub mod planetary_dynamics;
pub mod plots;
pub mod reference;
pub mod run;
pub mod runner;
pub mod signatures_out;
pub mod table;
pub mod tolerance;
pub mod unit;

/// An error with its exit code: bad input or a refused output folder (2), or anything else (1).
#[derive(Debug)]
pub enum Failure {
    /// Invalid input: every problem, already formatted by the engine.
    Input(gearmesh::InputError),
    /// The output folder was refused (it holds files gearmesh did not write, is a link, …):
    /// nothing was touched.
    Refused(String),
    /// Any other failure (I/O, a solve that did not converge), with context.
    Other(anyhow::Error),
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Self::Other(e)
    }
}

impl From<output_dir::OutputError> for Failure {
    fn from(e: output_dir::OutputError) -> Self {
        match e {
            output_dir::OutputError::Refused(m) => Self::Refused(m),
            output_dir::OutputError::Busy(m) => Self::Other(anyhow::anyhow!(m)),
            output_dir::OutputError::Io(e) => Self::Other(e),
        }
    }
}

impl From<gearmesh::InputError> for Failure {
    fn from(e: gearmesh::InputError) -> Self {
        Self::Input(e)
    }
}

impl Failure {
    /// The process exit code: 2 for bad input and refused output folders, 1 otherwise.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Input(_) | Self::Refused(_) => 2,
            Self::Other(_) => 1,
        }
    }

    /// A single input problem (for argument errors found after parsing).
    pub fn input(key: &str, value: &str, message: impl Into<String>) -> Self {
        Self::Input(gearmesh::InputError {
            problems: vec![gearmesh::InputProblem {
                key: key.into(),
                value: value.into(),
                message: message.into(),
                location: None,
            }],
        })
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Input(e) => write!(f, "error: {e}"),
            Self::Refused(m) => writeln!(f, "error: {m}"),
            Self::Other(e) => writeln!(f, "error: {e:#}"),
        }
    }
}
