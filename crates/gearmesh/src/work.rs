//! The cost of an accepted input before any work is done (docs/input.md §5, "Bounded cost"):
//! positions × contacts per position (tooth pairs in the zone × face slices, with the tip-corner
//! candidates beyond the path), studies × variants and tolerance samples, as time on one core
//! and bytes of tables, so a front end can refuse a run that would not finish or would not fit,
//! with the estimate in the message. Memory stays bounded whatever the run: the driver streams
//! every position to its sinks, the figures keep a bounded sample and the sliced grid cache is
//! capped (`model::MAX_SLICED_CACHE_ENTRIES`).

use crate::analysis::Analysis;

/// Time per spur position with its output (s): the measured ≈ 1.5 µs of BENCHMARKS.md.
pub const SECONDS_PER_SPUR_POSITION: f64 = 1.5e-6;

/// Time per squared contact of a sliced position (s): the active-set solve is a dense system of
/// the contacts, ≈ 0.15 ms for the 90 contacts of the issue-23 automotive pair at 30 slices
/// (0.15e-3/90² = 1.9e-8), 3e-8 with the margin of the 200-slice measurement (11 ms for 600).
pub const SECONDS_PER_CONTACT_SQUARED: f64 = 3e-8;

/// Bytes of `components.csv` per contact (one row of 28 columns: ≈ 160 B; 37 GB for the
/// reported 389,160 positions of 600 contacts).
pub const BYTES_PER_CONTACT: f64 = 160.0;

/// Bytes of `mesh.csv` per position (≈ 150 for the Table 1 pair with its per-pair columns).
pub const BYTES_PER_POSITION: f64 = 150.0;

/// What a run will cost, counted before it starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkEstimate {
    /// Position solves (sweep positions over every variant, plus samples × positions per cycle).
    pub positions: u64,
    /// Most contacts one position may hold (tooth pairs × slices, corners included).
    pub contacts_per_position: u64,
    /// Time on one core (s).
    pub seconds: f64,
    /// Bytes of the mesh table of the kept positions.
    pub mesh_bytes: f64,
    /// Bytes of the components table (one row per contact) of the kept positions.
    pub components_bytes: f64,
}

impl WorkEstimate {
    /// Nothing yet.
    pub const ZERO: Self = Self {
        positions: 0,
        contacts_per_position: 0,
        seconds: 0.0,
        mesh_bytes: 0.0,
        components_bytes: 0.0,
    };

    /// The estimate of `positions` solves of `analysis`'s pair, of which `kept` are written as
    /// table rows (a tolerance sample writes only its summary). An unsliced position costs
    /// [`SECONDS_PER_SPUR_POSITION`] (its few pairs by the closed form or a small Newton); a
    /// sliced one adds [`SECONDS_PER_CONTACT_SQUARED`] per squared contact.
    pub fn of(analysis: &Analysis, positions: u64, kept: u64) -> Self {
        let contacts = contacts_per_position(analysis);
        let per_position = if analysis.settings().slices <= 1 {
            SECONDS_PER_SPUR_POSITION
        } else {
            SECONDS_PER_SPUR_POSITION + SECONDS_PER_CONTACT_SQUARED * (contacts * contacts) as f64
        };
        Self {
            positions,
            contacts_per_position: contacts,
            seconds: positions as f64 * per_position,
            mesh_bytes: kept as f64 * BYTES_PER_POSITION,
            components_bytes: kept as f64 * BYTES_PER_CONTACT * contacts as f64,
        }
    }

    /// The sum of two estimates (variants of a study).
    pub fn plus(self, other: Self) -> Self {
        Self {
            positions: self.positions.saturating_add(other.positions),
            contacts_per_position: self.contacts_per_position.max(other.contacts_per_position),
            seconds: self.seconds + other.seconds,
            mesh_bytes: self.mesh_bytes + other.mesh_bytes,
            components_bytes: self.components_bytes + other.components_bytes,
        }
    }

    /// The run's estimate in spur-position equivalents (the unit of `--max-positions`): its time
    /// over the time of one spur position.
    pub fn position_equivalents(&self) -> u64 {
        (self.seconds / SECONDS_PER_SPUR_POSITION)
            .round()
            .min(u64::MAX as f64) as u64
    }

    /// "about 72 min of one core and 37.4 GB of tables (37.3 GB of them components.csv)" (the
    /// components table counted only when `components` is true).
    pub fn describe(&self, components: bool) -> String {
        let t = self.seconds;
        let time = if t < 120.0 {
            format!("{t:.0} s")
        } else if t < 7200.0 {
            format!("{:.0} min", t / 60.0)
        } else {
            format!("{:.1} h", t / 3600.0)
        };
        let size = |b: f64| {
            if b >= 1e9 {
                format!("{:.1} GB", b / 1e9)
            } else {
                format!("{:.0} MB", b / 1e6)
            }
        };
        let bytes = self.mesh_bytes
            + if components {
                self.components_bytes
            } else {
                0.0
            };
        format!(
            "about {time} of one core and {} of tables{}",
            size(bytes),
            if components {
                format!(" ({} of them components.csv)", size(self.components_bytes))
            } else {
                String::new()
            }
        )
    }
}

/// Most contacts one position of `analysis` may hold: the tooth pairs that can be in the zone
/// (⌈ε_γ⌉ + 1, two more tip-corner candidates with extended contact) times the face slices.
pub fn contacts_per_position(analysis: &Analysis) -> u64 {
    let pair = analysis.pair();
    let settings = analysis.settings();
    let pairs = pair.total_contact_ratio().ceil() as u64
        + 1
        + if settings.extended_contact { 2 } else { 0 };
    pairs * u64::from(settings.slices.max(1))
}

/// The whole run of one analysis: its sweep, and its tolerance samples (one mesh cycle each,
/// summaries only).
pub fn estimate(analysis: &Analysis) -> WorkEstimate {
    let sweep = analysis.sweep().len() as u64;
    let run = WorkEstimate::of(analysis, sweep, sweep);
    match analysis.tolerance() {
        None => run,
        Some(t) => {
            let n =
                (t.samples() as u64).saturating_mul(analysis.sweep().positions_per_cycle as u64);
            run.plus(WorkEstimate::of(analysis, n, 0))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_estimate_counts_slices_and_pairs() {
        // Table 1 (ε_α = 1.80, unsliced): ⌈1.80⌉ + 1 = 3 pairs of one contact, 360 positions
        // at 1.5 µs.
        let a = Analysis::try_from(&crate::InputSpec::paper_table1()).unwrap();
        let e = estimate(&a);
        assert_eq!(e.positions, 360);
        assert_eq!(e.contacts_per_position, 3);
        assert!((e.seconds - 360.0 * SECONDS_PER_SPUR_POSITION).abs() < 1e-15);
        assert!((e.components_bytes - 360.0 * 3.0 * BYTES_PER_CONTACT).abs() < 1e-9);
        // The same pair in 200 slices: 600 contacts, 1.5 µs + 3e-8 · 600² = 10.8 ms each.
        let mut spec = crate::InputSpec::paper_table1();
        spec.model.slices = Some(200);
        let a = Analysis::try_from(&spec).unwrap();
        let e = estimate(&a);
        assert_eq!(e.contacts_per_position, 600);
        let per = SECONDS_PER_SPUR_POSITION + SECONDS_PER_CONTACT_SQUARED * 360_000.0;
        assert!((e.seconds - 360.0 * per).abs() < 1e-9, "{}", e.seconds);
        assert!(
            e.describe(true).contains("components.csv"),
            "{}",
            e.describe(true)
        );
        assert!(!e.describe(false).contains("components.csv"));
    }
}
