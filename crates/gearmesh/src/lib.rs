//! # gearmesh — gear mesh excitations
//!
//! The time-varying mesh stiffness, the unloaded and loaded static transmission error (NSTE,
//! LSTE) and the load sharing of a gear pair — spur or helical, external or internal — by the
//! analytical model of Chen, Zhou, Zhai & Wang (Mech. Mach. Theory 149, 2020, 103838): tooth
//! bending, shear and axial compression (potential energy), fillet-foundation flexibility,
//! gear-body coupling between adjacent loaded teeth, linear or nonlinear Hertzian contact, and
//! profile deviations, solved together; beyond it individual teeth over revolutions, face slicing
//! (helical pairs, lead modifications), internal gears (docs/model.md §24), tooth faults, the
//! high-fidelity contact and the dynamic response. The model is specified in `docs/model.md`,
//! whose section numbers the code cites.
//!
//! ## Quick start
//! ```
//! use gearmesh::{Analysis, InputSpec};
//! let analysis = Analysis::try_from(&InputSpec::paper_table1()).unwrap();
//! let run = analysis.run().unwrap();
//! assert!(run.summary.k_mesh_mean_n_per_m > 2.0e8 && run.summary.k_mesh_mean_n_per_m < 4.0e8);
//! assert_eq!(run.points.len(), 360);
//! ```
//!
//! ## The pipeline
//! input TOML → [`spec::InputSpec`] (its keys checked against [`keys::KEYS`]) → validated
//! [`Analysis`] (module [`analysis`]: a [`geometry::GearPair`] with its kinematics, past the
//! physical guards of [`validation::guards`]) → [`model::PreparedPair`] (fillet/coupling
//! coefficients, beam interpolants, computed once) → the [`SweepDriver`] walks the positions: at
//! each, the contacts (mesh index, pinion and gear tooth, position on the line of action,
//! deviations) go to the [`solver`] → every [`Sink`] gets the position, and the run ends in one
//! [`RunReport`].
//!
//! ## Conventions
//! - SI inside (m, N, Pa, rad); engineering units only in [`spec`].
//! - The pinion drives; T0 acts on it. Deformations, deviations and transmission errors are
//!   along the line of action, hub bores fixed.
//! - s is measured on the LOA from N1 (pinion base tangent point) toward N2; contact from s_A
//!   to s_E. θ = 0 when a pair enters at A; pair k is at s_A + R_bp θ_loc + (k − 1) p_b.
//! - Teeth: the n-th pair to enter contact (n = 0 at θ = 0) is pinion tooth (n mod z_p) + 1 and
//!   gear tooth (n mod z_g) + 1 (docs/conventions.md).
//! - e ≥ 0 is material removed; NSTE and LSTE are positive when the driven gear lags.

pub mod analysis;
pub mod contact;
pub mod deviations;
pub mod driver;
pub mod dynamics;
pub mod faults;
pub mod geometry;
pub mod iso6336;
pub mod keys;
pub mod lead;
pub mod mesh_cycle;
pub mod model;
pub mod monte_carlo;
pub mod numerics;
pub mod planetary;
pub mod problems;
pub mod signatures;
pub mod solver;
pub mod spec;
pub mod stiffness;
pub mod tolerance;
pub mod unit;
pub mod validation;
pub mod work;

// The curated API: what a front end (the CLI, the Python package, a user's program) needs, at the
// crate root. The modules stay public for the specialised pieces (the fits, the integrators).
pub use analysis::Analysis;
pub use deviations::{Deviations, PreparedDeviations};
pub use driver::{Flow, RunReport, Sink, SweepDriver};
pub use dynamics::{DynamicsConfig, DynamicsSpec};
pub use faults::{Faults, GearFaults, RootCrack};
pub use geometry::{Gear, GearPair, Side};
pub use keys::{KeyDoc, Range, KEYS};
pub use lead::LeadModifications;
pub use mesh_cycle::{ExtendedContactSummary, PositionError, Span, Summary, Sweep, SweepPoint};
pub use model::{
    ContactZone, MeshPosition, ModelSettings, PairResult, PositionResult, PreparedPair, Warning,
};
pub use monte_carlo::ToleranceResult;
pub use problems::{InputError, InputProblem};
pub use solver::{ContactVec, SolveError, SolverOptions, StopReason};
pub use spec::{parse_toml, InputSpec};
pub use stiffness::hertz::{ContactLaw, Law, PowerLaw, WeberLaw};
pub use tolerance::{ToleranceSpec, ToleranceStudy};

/// Anything that can go wrong in the engine.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The input is invalid (every problem listed).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The equilibrium failed at a position.
    #[error(transparent)]
    Solve(#[from] PositionError),
}

/// A finished sweep: every position, the summary and the warnings.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// Every position.
    pub points: Vec<SweepPoint>,
    /// Summary statistics.
    pub summary: Summary,
    /// Warnings (fitted ranges, coupling adjacency, input notes, what the sweep found).
    pub warnings: Vec<Warning>,
}

impl Analysis {
    /// Runs the sweep through the [`SweepDriver`], keeping every position.
    pub fn run(&self) -> Result<RunResult, Error> {
        let mut points = Vec::with_capacity(self.sweep().len());
        let report = self
            .driver()
            .run(&mut |p: &SweepPoint| points.push(p.clone()))?;
        Ok(RunResult {
            points,
            summary: report.summary,
            warnings: report.warnings,
        })
    }

    /// Every warning of a run, in this order: the prepared pair's (fitted ranges, coupling
    /// adjacency), the input's ([`Analysis::input_warnings`]) and the sweep's
    /// ([`mesh_cycle::SummaryBuilder::warnings`]).
    pub fn warnings(
        &self,
        prepared: &PreparedPair,
        summary: &mesh_cycle::SummaryBuilder,
    ) -> Vec<Warning> {
        let mut w = self.check_warnings(prepared);
        w.extend(summary.warnings());
        w
    }
}
