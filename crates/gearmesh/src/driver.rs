//! The one sweep driver: the only loop over the positions of a run. Every front end (the CLI's
//! exporters and figures, the Python arrays, the tolerance study) is a sink it feeds, and every
//! run ends in one [`RunReport`]: the summary and *all* warnings.
//!
//! The driver is resumable ([`SweepDriver::advance`] solves the next positions and returns), so a
//! caller can interleave its own work (Python takes the GIL back between slices to look for
//! Ctrl-C); parallel and serial runs hand the positions to the sinks in the same order with
//! bit-identical results (every position is independent).

use std::borrow::Cow;

use crate::analysis::Analysis;
use crate::deviations::PreparedDeviations;
use crate::mesh_cycle::{
    solve_position_into, PositionError, Summary, SummaryBuilder, Sweep, SweepPoint,
};
use crate::model::{PreparedPair, Warning};

/// What a sink tells the driver after a position.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Hand on the next position.
    Continue,
    /// Stop the run here (the positions handed on so far are reported).
    Stop,
}

/// Receives every position of a sweep, in index order (ripgrep's `Sink` shape: a sink can stop
/// the run early or fail, and its first error stops the driver and reaches the caller).
///
/// The error type must hold a [`PositionError`], so that a run through a sink fails with one
/// error type whether a position did not solve or the sink failed (a closure
/// `FnMut(&SweepPoint)` is an infallible sink whose error is the [`PositionError`] itself).
pub trait Sink {
    /// What the sink fails with (an export's I/O error, say).
    type Error: From<PositionError>;

    /// One solved position.
    fn position(&mut self, point: &SweepPoint) -> Result<Flow, Self::Error>;
}

impl<F: FnMut(&SweepPoint)> Sink for F {
    type Error = PositionError;

    fn position(&mut self, point: &SweepPoint) -> Result<Flow, PositionError> {
        self(point);
        Ok(Flow::Continue)
    }
}

/// What a finished run reports: the summary and every warning (fitted ranges, coupling
/// adjacency, input notes, and what the sweep found).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunReport {
    /// Summary statistics.
    pub summary: Summary,
    /// Every warning, in this order: the prepared pair's, the input's, the sweep's.
    pub warnings: Vec<Warning>,
}

/// Positions solved together per parallel chunk (bounded memory: two chunks of ~1 kB per
/// position are alive at a time).
pub const PARALLEL_CHUNK: usize = 1024;

/// Fewest positions a rayon task of the parallel path solves (a position takes ~0.3 µs, so
/// smaller tasks cost more in scheduling than they save in balance).
const PARALLEL_MIN_LEN: usize = 64;

/// One chunk buffer of the parallel path: reused points (their contact lists keep their
/// capacity, so after the first chunk nothing is allocated) and each position's failure.
struct ChunkBuffer {
    points: Vec<SweepPoint>,
    errors: Vec<Option<PositionError>>,
}

impl ChunkBuffer {
    fn new(len: usize) -> Self {
        Self {
            points: (0..len).map(|_| SweepPoint::default()).collect(),
            errors: (0..len).map(|_| None).collect(),
        }
    }
}

/// What the worker threads share to solve positions (all read-only).
struct ChunkSolver<'s> {
    prepared: &'s PreparedPair,
    deviations: &'s PreparedDeviations,
    force: f64,
    sweep: &'s Sweep,
}

impl ChunkSolver<'_> {
    /// Solves positions lo … lo + n − 1 into the first n slots of `buf` on the rayon threads
    /// (every position is independent; each slot is written by [`solve_position_into`] exactly
    /// as the serial path writes its one reused point).
    fn fill(&self, buf: &mut ChunkBuffer, lo: usize, n: usize) {
        use rayon::prelude::*;
        buf.points[..n]
            .par_iter_mut()
            .zip(buf.errors[..n].par_iter_mut())
            .enumerate()
            .with_min_len(PARALLEL_MIN_LEN)
            .for_each(|(k, (p, e))| {
                *e = solve_position_into(
                    self.prepared,
                    self.deviations,
                    self.force,
                    self.sweep,
                    lo + k,
                    p,
                )
                .err();
            });
    }

    /// Positions start … end − 1 in index order to `summary` and `sink`, pipelined: while the
    /// calling thread hands chunk k on (the sink need not be `Send`), the rayon threads solve
    /// chunk k + 1 into the other of two reused buffers. Stops at the first failing position
    /// in index order, after handing on every position before it (as the serial path), and at
    /// the first position the sink stops at or fails on. Returns the positions handed on and
    /// whether the sink stopped.
    fn stream<S: Sink + ?Sized>(
        &self,
        start: usize,
        end: usize,
        summary: &mut SummaryBuilder,
        sink: &mut S,
    ) -> Result<Handed, S::Error> {
        if start >= end {
            return Ok(Handed::all(0));
        }
        let chunk = PARALLEL_CHUNK.min(end - start);
        let mut cur = ChunkBuffer::new(chunk);
        let mut next = ChunkBuffer::new(chunk.min(end - start - chunk));
        let mut lo = start;
        let mut len = chunk;
        self.fill(&mut cur, lo, len);
        loop {
            let next_lo = lo + len;
            let next_len = chunk.min(end - next_lo);
            let stopped = rayon::in_place_scope(|scope| -> Result<Option<usize>, S::Error> {
                if next_len > 0 {
                    let next = &mut next;
                    scope.spawn(move |_| self.fill(next, next_lo, next_len));
                }
                for k in 0..len {
                    if let Some(e) = cur.errors[k].take() {
                        return Err(e.into());
                    }
                    summary.push(&cur.points[k]);
                    if sink.position(&cur.points[k])? == Flow::Stop {
                        return Ok(Some(lo + k + 1));
                    }
                }
                Ok(None)
            })?;
            if let Some(handed_to) = stopped {
                return Ok(Handed::stopped(handed_to - start));
            }
            if next_len == 0 {
                return Ok(Handed::all(end - start));
            }
            std::mem::swap(&mut cur, &mut next);
            lo = next_lo;
            len = next_len;
        }
    }
}

/// How far a stretch of positions went: how many were handed on, and whether the sink stopped.
#[derive(Debug, Clone, Copy)]
struct Handed {
    count: usize,
    stopped: bool,
}

impl Handed {
    fn all(count: usize) -> Self {
        Self {
            count,
            stopped: false,
        }
    }

    fn stopped(count: usize) -> Self {
        Self {
            count,
            stopped: true,
        }
    }
}

/// Drives one sweep of an analysis (see the module docs).
#[derive(Debug)]
pub struct SweepDriver<'a> {
    analysis: &'a Analysis,
    prepared: Cow<'a, PreparedPair>,
    deviations: Cow<'a, PreparedDeviations>,
    force: f64,
    sweep: Sweep,
    summary: SummaryBuilder,
    next: usize,
    parallel: bool,
    stopped: bool,
}

impl<'a> SweepDriver<'a> {
    /// A driver over `analysis`'s sweep with a prepared pair and deviations (both may come from a
    /// cache or a Monte Carlo sample). The geometry of the sweep grid is cached when the sweep
    /// has more than one mesh cycle (every later cycle reuses it: the teeth differ only by their
    /// deviations).
    pub fn new(
        analysis: &'a Analysis,
        prepared: Cow<'a, PreparedPair>,
        deviations: Cow<'a, PreparedDeviations>,
        force: f64,
    ) -> Self {
        Self::over(analysis, prepared, deviations, force, *analysis.sweep())
    }

    /// A driver over another sweep of the same pair (a Monte Carlo sample solves one mesh cycle
    /// of the analysis's grid).
    pub fn over(
        analysis: &'a Analysis,
        prepared: Cow<'a, PreparedPair>,
        deviations: Cow<'a, PreparedDeviations>,
        force: f64,
        sweep: Sweep,
    ) -> Self {
        let mut prepared = prepared;
        if sweep.cycles > 1 && !prepared.has_grid(sweep.positions_per_cycle) {
            prepared.to_mut().cache_grid(sweep.positions_per_cycle);
        }
        let summary = SummaryBuilder::new(&prepared, &sweep);
        Self {
            analysis,
            prepared,
            deviations,
            force,
            sweep,
            summary,
            next: 0,
            parallel: false,
            stopped: false,
        }
    }

    /// Solve chunks of positions on all rayon threads (same results, same order).
    pub fn parallel(mut self, on: bool) -> Self {
        self.parallel = on;
        self
    }

    /// The prepared pair.
    pub fn prepared(&self) -> &PreparedPair {
        &self.prepared
    }

    /// The sweep.
    pub fn sweep(&self) -> &Sweep {
        &self.sweep
    }

    /// Positions in the sweep.
    pub fn len(&self) -> usize {
        self.sweep.len()
    }

    /// True for an empty sweep.
    pub fn is_empty(&self) -> bool {
        self.sweep.is_empty()
    }

    /// Positions solved so far.
    pub fn done(&self) -> usize {
        self.next
    }

    /// True when every position is solved, or a sink stopped the run.
    pub fn is_finished(&self) -> bool {
        self.stopped || self.next >= self.len()
    }

    /// True when a sink stopped the run before its end ([`Flow::Stop`]).
    pub fn is_stopped(&self) -> bool {
        self.stopped
    }

    /// Solves up to `max_positions` more positions, handing each to `sink` in order; returns how
    /// many were handed on (0 when finished). Stops at the first position that does not solve,
    /// at the first sink error (both returned) and where the sink says [`Flow::Stop`] (then
    /// [`SweepDriver::is_finished`]).
    pub fn advance<S: Sink + ?Sized>(
        &mut self,
        max_positions: usize,
        sink: &mut S,
    ) -> Result<usize, S::Error> {
        if self.stopped {
            return Ok(0);
        }
        let start = self.next;
        let end = start.saturating_add(max_positions).min(self.len());
        let handed = if self.parallel {
            let solver = ChunkSolver {
                prepared: &self.prepared,
                deviations: &self.deviations,
                force: self.force,
                sweep: &self.sweep,
            };
            solver.stream(start, end, &mut self.summary, sink)
        } else {
            self.serial(start, end, sink)
        };
        let handed = match handed {
            Ok(h) => h,
            Err(e) => {
                // A failed run is over: nothing more is handed on.
                self.stopped = true;
                return Err(e);
            }
        };
        self.next = start + handed.count;
        self.stopped = handed.stopped;
        Ok(handed.count)
    }

    /// Positions start … end − 1 solved on this thread into one reused point.
    fn serial<S: Sink + ?Sized>(
        &mut self,
        start: usize,
        end: usize,
        sink: &mut S,
    ) -> Result<Handed, S::Error> {
        let mut p = SweepPoint::default();
        for i in start..end {
            crate::mesh_cycle::solve_position_into(
                &self.prepared,
                &self.deviations,
                self.force,
                &self.sweep,
                i,
                &mut p,
            )?;
            self.summary.push(&p);
            if sink.position(&p)? == Flow::Stop {
                return Ok(Handed::stopped(i + 1 - start));
            }
        }
        Ok(Handed::all(end - start))
    }

    /// Solves every remaining position (or up to where the sink stops) and reports.
    pub fn run<S: Sink + ?Sized>(mut self, sink: &mut S) -> Result<RunReport, S::Error> {
        self.advance(usize::MAX, sink)?;
        Ok(self.finish())
    }

    /// The report of the positions solved so far (the whole run once finished).
    pub fn finish(&self) -> RunReport {
        RunReport {
            summary: self.summary.finish(),
            warnings: self.analysis.warnings(&self.prepared, &self.summary),
        }
    }
}

impl Analysis {
    /// The driver of this analysis's sweep: prepares the pair and resolves the deviations.
    pub fn driver(&self) -> SweepDriver<'_> {
        SweepDriver::new(
            self,
            Cow::Owned(self.prepare()),
            Cow::Owned(PreparedDeviations::new(self.pair(), self.deviations())),
            self.force(),
        )
    }

    /// The driver of this analysis's sweep on a pair and deviations prepared by the caller
    /// (borrowed: a warm path or a Monte Carlo sample re-solves without copying the geometry).
    pub fn driver_with<'a>(
        &'a self,
        prepared: &'a PreparedPair,
        deviations: &'a PreparedDeviations,
        force: f64,
    ) -> SweepDriver<'a> {
        SweepDriver::new(
            self,
            Cow::Borrowed(prepared),
            Cow::Borrowed(deviations),
            force,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::InputSpec;

    /// Counts positions and stops after `stop_after`, or fails on position `fail_at`.
    struct Counting {
        seen: Vec<usize>,
        stop_after: Option<usize>,
        fail_at: Option<usize>,
    }

    #[derive(Debug, PartialEq)]
    enum TestError {
        Position(usize),
        Sink(usize),
    }

    impl From<PositionError> for TestError {
        fn from(e: PositionError) -> Self {
            Self::Position(e.index)
        }
    }

    impl Sink for Counting {
        type Error = TestError;

        fn position(&mut self, p: &SweepPoint) -> Result<Flow, TestError> {
            if self.fail_at == Some(p.index) {
                return Err(TestError::Sink(p.index));
            }
            self.seen.push(p.index);
            Ok(match self.stop_after {
                Some(n) if self.seen.len() >= n => Flow::Stop,
                _ => Flow::Continue,
            })
        }
    }

    fn table1() -> Analysis {
        Analysis::try_from(&InputSpec::paper_table1()).unwrap()
    }

    #[test]
    fn a_sink_that_stops_ends_the_run_there() {
        let a = table1();
        for parallel in [false, true] {
            // 3000 positions: the stop falls inside the third parallel chunk of 1024.
            let mut spec = InputSpec::paper_table1();
            spec.sweep.positions_per_cycle = 3000;
            let a3 = Analysis::try_from(&spec).unwrap();
            for (analysis, stop) in [(&a, 7), (&a3, 2100)] {
                let mut sink = Counting {
                    seen: Vec::new(),
                    stop_after: Some(stop),
                    fail_at: None,
                };
                let mut d = analysis.driver().parallel(parallel);
                assert_eq!(d.advance(usize::MAX, &mut sink).unwrap(), stop);
                assert!(d.is_finished() && d.is_stopped());
                assert_eq!(d.done(), stop);
                assert_eq!(sink.seen, (0..stop).collect::<Vec<_>>());
                // Nothing more after a stop.
                assert_eq!(d.advance(10, &mut sink).unwrap(), 0);
                assert_eq!(sink.seen.len(), stop);
            }
        }
    }

    #[test]
    fn the_first_sink_error_stops_the_driver_and_reaches_the_caller() {
        let mut spec = InputSpec::paper_table1();
        spec.sweep.positions_per_cycle = 3000;
        let a = Analysis::try_from(&spec).unwrap();
        for (parallel, fail) in [(false, 5), (true, 5), (true, 1500)] {
            let mut sink = Counting {
                seen: Vec::new(),
                stop_after: None,
                fail_at: Some(fail),
            };
            let err = a.driver().parallel(parallel).run(&mut sink).unwrap_err();
            assert_eq!(err, TestError::Sink(fail));
            // Every position before the failing one was handed on, none after it.
            assert_eq!(sink.seen, (0..fail).collect::<Vec<_>>());
        }
    }

    #[test]
    fn a_closure_is_an_infallible_sink() {
        let a = table1();
        let mut n = 0;
        let report = a.driver().run(&mut |_: &SweepPoint| n += 1).unwrap();
        assert_eq!(n, 360);
        // The parallel path reports the same run, bit for bit.
        let parallel = a.driver().parallel(true).run(&mut |_: &SweepPoint| {});
        assert_eq!(parallel.unwrap(), report);
    }
}
