//! DAVE-ML (AIAA S-119) reader: a `DAVEfunc` XML file → a compiled
//! [`Plan`](crate::model::tables::Plan) plus the file's own check-cases.
//!
//! Supported (the subset the NASA NESC check-case models use, and the rest of the
//! static-function part of S-119 that has one meaning):
//! - `variableDef` with `initialValue`, `minValue`, `maxValue`, `isInput`, `isOutput`, and a
//!   MathML `calculation`;
//! - `breakpointDef`, `griddedTableDef` (top level, or inside a `functionDefn`),
//!   `function` with `independentVarRef`s + `dependentVarRef` + `griddedTableRef`/`Def`, and
//!   the simple form `independentVarPts` + `dependentVarPts`;
//! - MathML 2 content markup (see [`mathml`]);
//! - `checkData` `staticShot`s (run by [`DaveModel::run_check_cases`]).
//!
//! Refused with an error naming file, line and element: `ungriddedTableDef` (S-119 leaves
//! its interpolation to the implementer), spline interpolation, MathML elements outside
//! [`mathml`]'s list. Ignored (with a warning): elements of other schemas.
//!
//! Size limits: the file at most [`MAX_FILE_BYTES`], at most [`MAX_XML_NODES`] XML
//! nodes, and the plan's own limits ([`crate::model::tables`]).

mod check;
mod mathml;
mod parse;
pub mod units;

pub use check::{CheckCase, CheckFailure, Signal};

use crate::model::tables::Plan;
use miette::{LabeledSpan, NamedSource, SourceSpan};
use std::fmt;
use std::path::{Path, PathBuf};

/// Largest DAVE-ML file read (the NESC F-16 aerodynamics is 175 kB).
pub const MAX_FILE_BYTES: usize = 32 * 1024 * 1024;
/// Largest number of XML nodes (elements, text, comments) of one file.
pub const MAX_XML_NODES: u32 = 4_000_000;

/// Where something was defined in the file (1-based line and column).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Origin {
    pub line: usize,
    pub column: usize,
    /// The element, e.g. `<variableDef varID="cx">`.
    pub element: String,
}

/// A DAVE-ML model read and compiled.
#[derive(Clone, Debug)]
pub struct DaveModel {
    pub path: PathBuf,
    /// `fileHeader name`.
    pub name: String,
    pub plan: Plan,
    /// The file's `checkData` static shots.
    pub check_cases: Vec<CheckCase>,
    /// Origins of the variables, by the tag the plan carries ([`crate::model::tables::Variable::tag`]).
    pub origins: Vec<Origin>,
    /// Things that were ignored or could not be checked.
    pub warnings: Vec<String>,
}

impl DaveModel {
    /// Where the variable in `slot` was defined.
    pub fn origin(&self, slot: usize) -> Option<&Origin> {
        self.origins.get(self.plan.variables()[slot].tag)
    }
}

/// What kind of problem a DAVE-ML file has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DavemlErrorKind {
    Io,
    /// Not well-formed XML, or not UTF-8.
    Xml,
    /// Too large.
    Limit,
    /// Valid XML, but not a DAVE-ML model this reader can use.
    Model,
    /// An element or option outside the supported subset.
    Unsupported,
    /// The model's own check-cases fail.
    CheckCase,
}

/// An error in a DAVE-ML file: `file:line:col: <element>: what`, with the line shown and a
/// fix where one can be suggested.
#[derive(Debug)]
pub struct DavemlError {
    pub kind: DavemlErrorKind,
    pub file: PathBuf,
    pub line: usize,
    pub column: usize,
    /// The element concerned (empty for file-level errors).
    pub element: String,
    pub message: String,
    detail: Box<Detail>,
}

/// The larger parts of an error, boxed to keep `Result<_, DavemlError>` small.
#[derive(Debug, Default)]
pub(crate) struct Detail {
    pub help: Option<String>,
    pub src: Option<NamedSource<String>>,
    pub span: Option<SourceSpan>,
}

impl DavemlError {
    pub(crate) fn file_level(kind: DavemlErrorKind, file: &Path, message: String) -> Self {
        DavemlError {
            kind,
            file: file.to_path_buf(),
            line: 0,
            column: 0,
            element: String::new(),
            message,
            detail: Box::default(),
        }
    }
    pub(crate) fn with_help(mut self, help: impl Into<String>) -> Self {
        self.detail.help = Some(help.into());
        self
    }
    /// The suggested fix.
    pub fn help_text(&self) -> Option<&str> {
        self.detail.help.as_deref()
    }
}

impl fmt::Display for DavemlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if self.line > 0 {
            write!(f, ":{}:{}", self.line, self.column)?;
        }
        if !self.element.is_empty() {
            write!(f, ": {}", self.element)?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for DavemlError {}

impl miette::Diagnostic for DavemlError {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        let c = match self.kind {
            DavemlErrorKind::Io => "daveml::io",
            DavemlErrorKind::Xml => "daveml::xml",
            DavemlErrorKind::Limit => "daveml::limit",
            DavemlErrorKind::Model => "daveml::model",
            DavemlErrorKind::Unsupported => "daveml::unsupported",
            DavemlErrorKind::CheckCase => "daveml::check_case",
        };
        Some(Box::new(c))
    }
    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.detail
            .help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display + 'a>)
    }
    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        self.detail
            .span
            .and(self.detail.src.as_ref())
            .map(|s| s as &dyn miette::SourceCode)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let span = self.detail.span?;
        Some(Box::new(std::iter::once(LabeledSpan::new_with_span(
            Some("here".to_string()),
            span,
        ))))
    }
}

/// Read and compile a DAVE-ML file.
pub fn read_file(path: &Path) -> Result<DaveModel, DavemlError> {
    let meta = std::fs::metadata(path).map_err(|e| {
        DavemlError::file_level(
            DavemlErrorKind::Io,
            path,
            format!("cannot read the DAVE-ML file: {e}"),
        )
        .with_help("check the path (relative to the vehicle file's folder)")
    })?;
    if meta.len() > MAX_FILE_BYTES as u64 {
        return Err(too_large(path, meta.len() as usize));
    }
    let bytes = crate::input::read_capped(path, MAX_FILE_BYTES as u64).map_err(|e| {
        DavemlError::file_level(
            DavemlErrorKind::Io,
            path,
            format!("cannot read the DAVE-ML file: {e}"),
        )
    })?;
    parse_bytes(&bytes, path)
}

fn too_large(path: &Path, n: usize) -> DavemlError {
    DavemlError::file_level(
        DavemlErrorKind::Limit,
        path,
        format!("the file has {n} bytes, more than the {MAX_FILE_BYTES} accepted"),
    )
    .with_help("a DAVE-ML model of an aircraft is a few hundred kilobytes; check that this is the right file")
}

/// Compile DAVE-ML `bytes` as if read from `path` (which names the file in errors).
pub fn parse_bytes(bytes: &[u8], path: &Path) -> Result<DaveModel, DavemlError> {
    if bytes.len() > MAX_FILE_BYTES {
        return Err(too_large(path, bytes.len()));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let pos = e.valid_up_to();
        let before = &bytes[..pos];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let col = pos
            - before
                .iter()
                .rposition(|&b| b == b'\n')
                .map_or(0, |i| i + 1)
            + 1;
        DavemlError {
            line,
            column: col,
            ..DavemlError::file_level(
                DavemlErrorKind::Xml,
                path,
                "the file is not valid UTF-8".into(),
            )
        }
        .with_help("save the file as UTF-8 (the XML declaration's default encoding)")
    })?;
    parse::parse(text, path)
}

#[cfg(test)]
mod tests;
