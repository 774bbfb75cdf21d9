//! REXS import for gearmesh: the cylindrical stages of a gear unit described in a REXS file
//! (Reusable Engineering EXchange Standard, versions 1.0–1.5; XML `.rexs` or JSON `.rexsj`) as
//! gearmesh inputs, one commented TOML file per stage, and each planetary stage as one
//! `[planetary]` set file ([`stage::planetary`], [`toml_out::planetary_toml`]).
//!
//! Data flows one way: text → [`document::Document`] (the file as written, by [`xml`] or
//! [`json`]) → [`stage::Unit`] (typed stages in gearmesh's units, with the notes of what was
//! defaulted, refused or skipped) → [`toml_out::stage_toml`]. The mapping of every attribute is
//! in `docs/rexs.md`.

pub mod document;
pub mod json;
pub mod stage;
pub mod toml_out;
pub mod units;
pub mod xml;

use std::path::Path;

pub use stage::{GearData, Note, PlanetarySet, Stage, Unit};

/// A file that cannot be imported: it is not REXS, is truncated or malformed, or an attribute
/// gearmesh needs has a value that is not a number or has a unit it cannot convert.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RexsError {
    /// The file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The path as given.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// Malformed or truncated XML/JSON, or a structure that is not REXS.
    #[error("not a readable REXS file: {0}")]
    Format(String),
    /// A readable file without a cylindrical or planetary stage gearmesh can import (worm or
    /// bevel units): every skipped stage and component listed.
    #[error("no cylindrical stage to import (gearmesh meshes external parallel-axis involute pairs):\n{0}")]
    NothingToImport(String),
    /// A version outside 1.0–1.x.
    #[error("REXS version {0} is not supported (gearmesh reads REXS 1.0 to 1.5; 1.6 and 1.7 with a warning)")]
    Version(String),
    /// A bad attribute value, named with its component.
    #[error("{component}, attribute `{attribute}`: {message}")]
    Attribute {
        /// The component as `type id "name"`.
        component: String,
        /// The REXS attribute id.
        attribute: String,
        /// What is wrong.
        message: String,
    },
}

impl RexsError {
    /// An error about attribute `attribute` of component `c`.
    pub fn attribute(c: &document::Component, attribute: &str, message: String) -> Self {
        Self::Attribute {
            component: c.label(),
            attribute: attribute.into(),
            message,
        }
    }
}

/// The format of a REXS file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// XML (`.rexs`).
    Xml,
    /// JSON (`.rexsj`).
    Json,
}

impl Format {
    /// The format of `path` from its extension (`.rexsj` JSON, anything else XML), or from the
    /// first character of its text when the extension says nothing.
    pub fn of(path: &Path, text: &str) -> Self {
        match path.extension().and_then(|e| e.to_str()) {
            Some("rexsj") | Some("json") => Self::Json,
            Some("rexs") | Some("xml") => Self::Xml,
            _ if text.trim_start().starts_with('{') => Self::Json,
            _ => Self::Xml,
        }
    }
}

/// Parses REXS text in `format` into the typed unit.
pub fn parse_str(text: &str, format: Format) -> Result<Unit, RexsError> {
    let doc = match format {
        Format::Xml => xml::parse(text)?,
        Format::Json => json::parse(text)?,
    };
    stage::Unit::from_document(&doc)
}

/// Reads and parses a `.rexs` or `.rexsj` file.
pub fn read_file(path: &Path) -> Result<Unit, RexsError> {
    if path.extension().is_some_and(|e| e == "rexsz") {
        return Err(RexsError::Format(
            "a .rexsz file is a zip archive of a REXS file: unzip it and import the .rexs or .rexsj inside".into(),
        ));
    }
    let text = std::fs::read_to_string(path).map_err(|e| RexsError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    parse_str(&text, Format::of(path, &text))
}
