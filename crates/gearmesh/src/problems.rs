//! The problems of an input: [`InputProblem`] (key, value, what is allowed), [`InputError`] (every
//! problem at once), the interval [`Range`] a number must lie in, the helpers that phrase and
//! locate them, and a run's [`Warning`]. A leaf module: it depends on nothing else in the crate, so the key table
//! ([`crate::keys`]), the checks ([`crate::validation`], [`crate::tolerance`]) and the input
//! ([`crate::spec`]) all report through it without importing each other.

use serde::Serialize;

/// One problem found in the input: the key, its value, and what is allowed.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct InputProblem {
    /// Dotted key, e.g. `pinion.teeth`.
    pub key: String,
    /// The offending value as written (empty when missing).
    pub value: String,
    /// What is wrong and what is allowed.
    pub message: String,
    /// Line and column (1-based) for TOML syntax or type errors.
    pub location: Option<(usize, usize)>,
}

impl std::fmt::Display for InputProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some((l, c)) = self.location {
            write!(f, "line {l}, column {c}: ")?;
        }
        if self.value.is_empty() {
            write!(f, "{}: {}", self.key, self.message)
        } else {
            write!(f, "{} = {}: {}", self.key, self.value, self.message)
        }
    }
}

/// Every problem of an input, reported at once.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error, Serialize)]
pub struct InputError {
    /// The problems, in file order where known.
    pub problems: Vec<InputProblem>,
}

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.problems.len();
        writeln!(
            f,
            "invalid input ({n} problem{}):",
            if n == 1 { "" } else { "s" }
        )?;
        for p in &self.problems {
            writeln!(f, "  - {p}")?;
        }
        Ok(())
    }
}

/// Collects the problems of a validation, each with key, value and message.
pub(crate) struct Collector(pub(crate) Vec<InputProblem>);

impl Collector {
    pub(crate) fn push(
        &mut self,
        key: impl Into<String>,
        value: impl std::fmt::Display,
        message: impl Into<String>,
    ) {
        self.0.push(InputProblem {
            key: key.into(),
            value: value.to_string(),
            message: message.into(),
            location: None,
        });
    }

    pub(crate) fn missing(&mut self, key: &str, what: &str) {
        self.0.push(InputProblem {
            key: key.into(),
            value: String::new(),
            message: format!("is required ({what})"),
            location: None,
        });
    }

    /// A finite number in `range`; returns it when valid.
    pub(crate) fn number(&mut self, key: &str, v: f64, range: Range, unit: &str) -> Option<f64> {
        if range.contains(v) {
            return Some(v);
        }
        let u = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        self.push(
            key,
            shown(v),
            format!("must be a finite number in {range}{u}"),
        );
        None
    }
}

/// An interval of allowed values, open or closed at each end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    lo: f64,
    hi: f64,
    lo_open: bool,
    hi_open: bool,
}

impl Range {
    /// (0, ∞).
    pub const POSITIVE: Self = Self {
        lo: 0.0,
        hi: f64::INFINITY,
        lo_open: true,
        hi_open: true,
    };

    /// [lo, hi].
    pub const fn closed(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            hi,
            lo_open: false,
            hi_open: false,
        }
    }

    /// (lo, hi).
    pub const fn open(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            hi,
            lo_open: true,
            hi_open: true,
        }
    }

    /// (lo, hi].
    pub const fn left_open(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            hi,
            lo_open: true,
            hi_open: false,
        }
    }

    /// [lo, hi).
    pub const fn right_open(lo: f64, hi: f64) -> Self {
        Self {
            lo,
            hi,
            lo_open: false,
            hi_open: true,
        }
    }

    /// Lower end.
    pub const fn lo(&self) -> f64 {
        self.lo
    }

    /// Upper end (∞ for a range without one).
    pub const fn hi(&self) -> f64 {
        self.hi
    }

    /// True when the lower end is excluded.
    pub const fn lo_open(&self) -> bool {
        self.lo_open
    }

    /// True when the upper end is excluded.
    pub const fn hi_open(&self) -> bool {
        self.hi_open
    }

    /// True for a finite `v` inside the interval.
    pub fn contains(&self, v: f64) -> bool {
        let ok_lo = if self.lo_open {
            v > self.lo
        } else {
            v >= self.lo
        };
        let ok_hi = if self.hi_open {
            v < self.hi
        } else {
            v <= self.hi
        };
        v.is_finite() && ok_lo && ok_hi
    }
}

impl std::fmt::Display for Range {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let l = if self.lo_open { "(" } else { "[" };
        let h = if self.hi_open { ")" } else { "]" };
        if self.hi.is_infinite() {
            write!(f, "{l}{}, ∞)", self.lo)
        } else {
            write!(f, "{l}{}, {}{h}", self.lo, self.hi)
        }
    }
}

/// A float for a message: rounded to 10 significant digits, so that a value computed from the
/// input (59.50000000000001) reads as written (59.5).
pub fn shown(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let scientific = format!("{v:.9e}");
    let rounded: f64 = scientific.parse().unwrap_or(v);
    // Plain digits between 1e-6 and 1e15; beyond, the exponent form (1e308 is not written as
    // 309 digits, and f64::MAX, whose rounding to 10 digits overflows, not as "inf").
    if rounded.is_finite() && (1e-6..1e15).contains(&rounded.abs()) {
        return format!("{rounded}");
    }
    let (mantissa, exponent) = scientific.split_once('e').unwrap_or((&scientific, "0"));
    let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
    format!("{mantissa}e{exponent}")
}

pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Locates a dotted key in the text (best effort) for error messages.
pub(crate) fn locate_key(text: &str, key: &str) -> Option<(usize, usize)> {
    let (table, last) = key.rsplit_once('.').unwrap_or(("", key));
    // Look under the key's own `[table]` header when there is one (so that `gear.teeth` is not
    // found on the pinion's line), else anywhere.
    let header = format!("[{table}]");
    let mut start = 0;
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        offset += line.len();
        if !table.is_empty() && line.trim() == header {
            start = offset;
            break;
        }
    }
    let mut offset = start;
    for line in text[start..].split_inclusive('\n') {
        let trimmed = line.trim_start();
        if trimmed.starts_with('[') && start > 0 {
            break;
        }
        if trimmed.starts_with(last) && trimmed[last.len()..].trim_start().starts_with('=') {
            let col = line.len() - trimmed.len();
            return Some(line_col(text, offset + col));
        }
        offset += line.len();
    }
    None
}

/// A warning the caller should surface: the model evaluated but outside its fitted ranges or
/// assumptions.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Warning {
    /// Stable machine-readable code.
    pub code: &'static str,
    /// Human-readable explanation with the values.
    pub message: String,
}
