//! XFLR5 / XFOIL polar reader. The format rules, the quirks handled and their sources are
//! in `docs/polars.md` (from `xflr5_formats.md`: XFLR5 `Polar::exportPolar`,
//! `Miarex::exportToTextStream`, XFOIL `iopol.f` `POLWRIT`, and real exported files).
//!
//! The format is detected from the **content**, never the extension:
//! * `Calculated polar for:` → foil polar. XFLR5-style (`Top Xtr` headers, `xflr5`/`flow5`
//!   version line) is mapped **by position**, keyed on the number of values per row (XFLR5
//!   v6.57+ writes 12 values under 10 names); XFOIL PACC (`Top_Xtr`) is mapped **by name**.
//! * `Plane name :` / `Wing name :` or a `CDi`/`ICd` header → XFLR5 plane polar, by position
//!   (13 values v6.11+, 12 values v6.10 or ≤ v6.09 with `ICd PCd TCd … Cm Rm Ym`).
//! * `Polar key,` → airfoiltools.com CSV, by name.
//! * OpPoint exports, stability text and graph exports are refused with a message saying
//!   what the file is.

use std::fmt;
use std::path::{Path, PathBuf};

use miette::{LabeledSpan, NamedSource, SourceSpan};

use crate::model::polar::{Polar, PolarKind};
use crate::units::{self, Dim};

/// What went wrong, for callers and tests that need to tell errors apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolarErrorKind {
    /// The file could not be read.
    Io,
    /// The file is something else (OpPoint export, graph export, binary, …).
    NotAPolar,
    /// No column header line starting with `alpha`.
    NoHeader,
    /// A header but no data rows (nothing converged).
    NoDataRows,
    /// Fewer than two usable rows.
    TooFewRows,
    /// A data row with a value that is not a number.
    BadValue,
    /// A number written with a decimal comma (spreadsheet locale).
    DecimalComma,
    /// A Fortran overflow field (`*******`).
    Overflow,
    /// Rows with different numbers of values, or a header that does not match the rows.
    ColumnCount,
    /// A required column (alpha, CL, CD, Cm) is not in the header.
    MissingColumn,
    /// A polar type that is not a table over α (T4 fixed α, T5 sideslip).
    UnsupportedType,
    /// A value outside what a polar can hold (|α| ≥ 90°).
    BadRange,
}

impl PolarErrorKind {
    fn code(self) -> &'static str {
        match self {
            PolarErrorKind::Io => "polar::io",
            PolarErrorKind::NotAPolar => "polar::not_a_polar",
            PolarErrorKind::NoHeader => "polar::no_header",
            PolarErrorKind::NoDataRows => "polar::no_data_rows",
            PolarErrorKind::TooFewRows => "polar::too_few_rows",
            PolarErrorKind::BadValue => "polar::bad_value",
            PolarErrorKind::DecimalComma => "polar::decimal_comma",
            PolarErrorKind::Overflow => "polar::overflow",
            PolarErrorKind::ColumnCount => "polar::column_count",
            PolarErrorKind::MissingColumn => "polar::missing_column",
            PolarErrorKind::UnsupportedType => "polar::unsupported_type",
            PolarErrorKind::BadRange => "polar::bad_range",
        }
    }
}

/// A polar file that cannot be used: file, line and column (1-based; 0 when the error is
/// about the whole file), what was expected, and how to fix it. Rendered by miette with the
/// offending line underlined.
#[derive(Debug)]
pub struct PolarError {
    pub kind: PolarErrorKind,
    pub file: PathBuf,
    pub line: usize,
    pub column: usize,
    pub message: String,
    detail: Box<Detail>,
}

/// The larger parts of an error, boxed to keep `Result<_, PolarError>` small.
#[derive(Debug)]
struct Detail {
    expected: Option<String>,
    help: Option<String>,
    src: NamedSource<String>,
    span: Option<SourceSpan>,
}

impl PolarError {
    #[allow(clippy::too_many_arguments)]
    fn new(
        kind: PolarErrorKind,
        file: &Path,
        line: usize,
        column: usize,
        message: String,
        expected: Option<String>,
        help: Option<String>,
        src: NamedSource<String>,
        span: Option<SourceSpan>,
    ) -> PolarError {
        PolarError {
            kind,
            file: file.to_path_buf(),
            line,
            column,
            message,
            detail: Box::new(Detail {
                expected,
                help,
                src,
                span,
            }),
        }
    }

    /// What the reader expected at that place.
    pub fn expected(&self) -> Option<&str> {
        self.detail.expected.as_deref()
    }

    /// How to fix it.
    pub fn fix(&self) -> Option<&str> {
        self.detail.help.as_deref()
    }
}

impl fmt::Display for PolarError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line > 0 {
            write!(
                f,
                "{}:{}:{}: {}",
                self.file.display(),
                self.line,
                self.column,
                self.message
            )?;
        } else {
            write!(f, "{}: {}", self.file.display(), self.message)?;
        }
        if let Some(e) = &self.detail.expected {
            write!(f, " (expected {e})")?;
        }
        Ok(())
    }
}

impl std::error::Error for PolarError {}

impl miette::Diagnostic for PolarError {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(self.kind.code()))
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
            .map(|_| &self.detail.src as &dyn miette::SourceCode)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let span = self.detail.span?;
        let label = self
            .detail
            .expected
            .as_ref()
            .map(|e| format!("expected {e}"));
        Some(Box::new(std::iter::once(LabeledSpan::new_with_span(
            label, span,
        ))))
    }
}

/// Read and parse a polar file (any layout of `docs/polars.md`).
pub fn read_polar_file(path: &Path) -> Result<Polar, PolarError> {
    match crate::input::read_capped(path, crate::input::MAX_DATA_BYTES) {
        Ok(bytes) => parse_polar(&bytes, path),
        Err(e) => Err(PolarError::new(
            PolarErrorKind::Io,
            path,
            0,
            0,
            format!("cannot read the polar file: {e}"),
            None,
            Some("check the path; paths in a vehicle file are relative to the vehicle file".into()),
            NamedSource::new(path.display().to_string(), String::new()),
            None,
        )),
    }
}

/// Parse polar bytes; `path` is used for messages and recorded in the result.
pub fn parse_polar(bytes: &[u8], path: &Path) -> Result<Polar, PolarError> {
    let mut warnings = Vec::new();
    let text = decode(bytes, &mut warnings).map_err(|msg| {
        PolarError::new(
            PolarErrorKind::NotAPolar,
            path,
            0,
            0,
            msg,
            Some("a text file (an XFLR5 or XFOIL polar export)".into()),
            None,
            NamedSource::new(path.display().to_string(), String::new()),
            None,
        )
    })?;
    let doc = Doc::new(&text, path);
    doc.parse(warnings)
}

// ---------------------------------------------------------------------------------------
// Decoding

/// Bytes → text: UTF-16 (with BOM), UTF-8 (BOM stripped), else Windows-1252.
fn decode(bytes: &[u8], warnings: &mut Vec<String>) -> Result<String, String> {
    if bytes.len() >= 2 && (bytes[..2] == [0xFF, 0xFE] || bytes[..2] == [0xFE, 0xFF]) {
        let le = bytes[0] == 0xFF;
        let units = bytes[2..].chunks_exact(2).map(|c| {
            if le {
                u16::from_le_bytes([c[0], c[1]])
            } else {
                u16::from_be_bytes([c[0], c[1]])
            }
        });
        let s: String = char::decode_utf16(units)
            .map(|r| r.unwrap_or(char::REPLACEMENT_CHARACTER))
            .collect();
        warnings
            .push("the file is UTF-16 text (a spreadsheet \"Unicode text\" save); decoded".into());
        return Ok(s);
    }
    let bytes = bytes.strip_prefix(&[0xEF, 0xBB, 0xBF]).unwrap_or(bytes);
    if bytes.contains(&0) {
        return Err("this is a binary file, not a polar text export".into());
    }
    match std::str::from_utf8(bytes) {
        Ok(s) => Ok(s.to_string()),
        Err(_) => {
            warnings.push(
                "the file is not UTF-8; decoded as Windows-1252 (XFLR5 on Windows with Qt 5 writes the locale code page, e.g. ° as byte 0xB0)".into(),
            );
            Ok(bytes.iter().map(|&b| cp1252(b)).collect())
        }
    }
}

/// Windows-1252 byte → char (0x80–0x9F from the code page table, the rest as Latin-1).
fn cp1252(b: u8) -> char {
    const HIGH: [u16; 32] = [
        0x20AC, 0x0081, 0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021, 0x02C6, 0x2030, 0x0160,
        0x2039, 0x0152, 0x008D, 0x017D, 0x008F, 0x0090, 0x2018, 0x2019, 0x201C, 0x201D, 0x2022,
        0x2013, 0x2014, 0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0x009D, 0x017E, 0x0178,
    ];
    if (0x80..0xA0).contains(&b) {
        char::from_u32(HIGH[(b - 0x80) as usize] as u32).unwrap_or(char::REPLACEMENT_CHARACTER)
    } else {
        b as char
    }
}

// ---------------------------------------------------------------------------------------
// Lines and fields

/// One line of the decoded text, without its terminator and trailing whitespace.
struct Line<'a> {
    /// Byte offset of the line in the text.
    start: usize,
    text: &'a str,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Delim {
    Whitespace,
    Comma,
    Semicolon,
    Tab,
}

impl Delim {
    fn of_row(line: &str) -> Delim {
        if line.contains(';') {
            Delim::Semicolon
        } else if line.contains('\t') {
            Delim::Tab
        } else if line.contains(',') {
            Delim::Comma
        } else {
            Delim::Whitespace
        }
    }

    /// Fields of a line, trimmed. Whitespace splitting never yields empty fields; the
    /// other delimiters keep empty cells in place (empty columns are removed later).
    fn split(self, line: &str) -> Vec<&str> {
        match self {
            Delim::Whitespace => line.split_whitespace().collect(),
            Delim::Comma => line.split(',').map(str::trim).collect(),
            Delim::Semicolon => line.split(';').map(str::trim).collect(),
            Delim::Tab => line.split('\t').map(str::trim).collect(),
        }
    }

    fn name(self) -> &'static str {
        match self {
            Delim::Whitespace => "spaces",
            Delim::Comma => "`,`",
            Delim::Semicolon => "`;`",
            Delim::Tab => "TAB",
        }
    }
}

/// Split on LF, CRLF or a lone CR.
fn split_lines(text: &str) -> Vec<Line<'_>> {
    let mut lines = Vec::new();
    let b = text.as_bytes();
    let (mut start, mut i) = (0, 0);
    while i < b.len() {
        if b[i] == b'\n' || b[i] == b'\r' {
            lines.push(Line {
                start,
                text: text[start..i].trim_end(),
            });
            if b[i] == b'\r' && i + 1 < b.len() && b[i + 1] == b'\n' {
                i += 1;
            }
            start = i + 1;
        }
        i += 1;
    }
    if start < b.len() {
        lines.push(Line {
            start,
            text: text[start..].trim_end(),
        });
    }
    lines
}

/// A line with nothing but whitespace and delimiters.
fn is_blank(s: &str) -> bool {
    s.chars().all(|c| c.is_whitespace() || c == ',' || c == ';')
}

/// A dash/underscore separator line (`------- --------`, `-------,--------`).
fn is_separator(s: &str) -> bool {
    s.chars().any(|c| c == '-' || c == '_')
        && s.chars()
            .all(|c| c == '-' || c == '_' || c.is_whitespace() || c == ',' || c == ';')
}

/// First field of a line, splitting on whitespace, `,`, `;` and TAB.
fn first_field(s: &str) -> &str {
    s.split(|c: char| c.is_whitespace() || c == ',' || c == ';')
        .find(|f| !f.is_empty())
        .unwrap_or("")
}

/// A spreadsheet error cell: `#NAME?`, `#NAAM?`, `#VALUE!`, `#DIV/0!`, `#N/A`, `#REF!`.
fn is_spreadsheet_error(s: &str) -> bool {
    s.len() >= 3
        && s.starts_with('#')
        && (s.ends_with('?') || s.ends_with('!') || s.ends_with("/A"))
}

/// `1,5`-style number (decimal comma).
fn is_decimal_comma(s: &str) -> bool {
    let s = s.strip_prefix(['-', '+']).unwrap_or(s);
    match s.split_once(',') {
        Some((a, b)) => {
            !a.is_empty()
                && !b.is_empty()
                && a.bytes().all(|c| c.is_ascii_digit())
                && b.bytes().all(|c| c.is_ascii_digit())
        }
        None => false,
    }
}

/// One cell of a data row.
#[derive(Clone, Copy, Debug)]
enum Cell {
    Value(f64),
    /// `nan`, `inf`, an empty cell or a spreadsheet error: no value.
    Missing,
    /// A number mangled by a spreadsheet thousands separator (`1.009.820` from 1.009820):
    /// the decimal point is lost, so the value is unknown.
    Corrupt,
}

/// `1.009.820`: digit groups of three joined by dots, as a locale with `.` as thousands
/// separator displays 1009820 (xflr5_formats.md §7).
fn is_thousands_grouped(s: &str) -> bool {
    let s = s.strip_prefix(['-', '+']).unwrap_or(s);
    let groups: Vec<&str> = s.split('.').collect();
    groups.len() >= 3
        && (1..=3).contains(&groups[0].len())
        && groups.iter().all(|g| g.bytes().all(|c| c.is_ascii_digit()))
        && groups[1..].iter().all(|g| g.len() == 3)
}

/// Parse a number cell. Err(kind, expected) for a cell that is not a number.
fn parse_cell(s: &str) -> Result<Cell, (PolarErrorKind, &'static str)> {
    if s.is_empty() || is_spreadsheet_error(s) {
        return Ok(Cell::Missing);
    }
    // Fast path: a plain finite number (the common case) needs no lower-casing.
    if s.bytes()
        .all(|c| c.is_ascii_digit() || matches!(c, b'.' | b'-' | b'+' | b'e' | b'E'))
    {
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() => return Ok(Cell::Value(v)),
            Ok(_) => return Ok(Cell::Missing),
            Err(_) => {}
        }
    }
    let l = s.to_ascii_lowercase();
    let l = l.strip_prefix(['+', '-']).unwrap_or(&l);
    if matches!(
        l,
        "nan" | "inf" | "infinity" | "nan(ind)" | "1.#inf" | "1.#ind" | "1.#qnan"
    ) {
        return Ok(Cell::Missing);
    }
    if is_thousands_grouped(s) {
        return Ok(Cell::Corrupt);
    }
    if s.contains('*') {
        return Err((
            PolarErrorKind::Overflow,
            "a number, not a Fortran overflow field `***`",
        ));
    }
    if is_decimal_comma(s) {
        return Err((
            PolarErrorKind::DecimalComma,
            "a number with a `.` decimal point",
        ));
    }
    // Rust accepts "inf"/"nan" spellings handled above; everything else must be a plain
    // decimal or exponent number.
    if !s
        .bytes()
        .all(|c| c.is_ascii_digit() || matches!(c, b'.' | b'-' | b'+' | b'e' | b'E'))
    {
        return Err((PolarErrorKind::BadValue, "a number"));
    }
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(Cell::Value(v)),
        Ok(_) => Ok(Cell::Missing),
        Err(_) => Err((PolarErrorKind::BadValue, "a number")),
    }
}

/// Tokens of a metadata line, splitting on whitespace, `,`, `;` and around `=`.
fn meta_tokens(s: &str) -> Vec<String> {
    s.replace('=', " = ")
        .split(|c: char| c.is_whitespace() || c == ';' || c == ',')
        .filter(|t| !t.is_empty())
        .map(str::to_string)
        .collect()
}

/// The number after `key =` in a token list; for `Re` also the `e 6` exponent.
fn meta_number(tokens: &[String], key: &str) -> Option<f64> {
    let i = tokens.windows(2).position(|w| w[0] == key && w[1] == "=")?;
    let v: f64 = tokens.get(i + 2)?.parse().ok()?;
    match (tokens.get(i + 3).map(String::as_str), tokens.get(i + 4)) {
        (Some("e" | "E"), Some(exp)) => exp.parse::<i32>().ok().map(|e| v * 10f64.powi(e)),
        _ => Some(v),
    }
}

/// Clean a preamble line damaged by a fixed-width spreadsheet import: a TAB inside a word
/// (`windtunn<TAB>el`) is removed, other TABs become spaces.
fn clean_meta(s: &str) -> String {
    let c: Vec<char> = s.chars().collect();
    let mut out = String::with_capacity(s.len());
    for (i, &ch) in c.iter().enumerate() {
        if ch == '\t' {
            let prev = i.checked_sub(1).map(|j| c[j]);
            let next = c.get(i + 1);
            if prev.is_some_and(char::is_alphabetic) && next.is_some_and(|n| n.is_alphabetic()) {
                continue;
            }
            out.push(' ');
        } else {
            out.push(ch);
        }
    }
    out
}

/// Text after the first `:`, trimmed of spaces and delimiters.
fn after_colon(s: &str) -> &str {
    s.split_once(':')
        .map(|(_, v)| v)
        .unwrap_or("")
        .trim_matches(|c: char| c.is_whitespace() || c == ',' || c == ';')
}

// ---------------------------------------------------------------------------------------
// The parser

/// Metadata gathered from the preamble.
#[derive(Default)]
struct Meta {
    program: Option<String>,
    name: Option<String>,
    foil: bool,
    plane: bool,
    airfoiltools: bool,
    reynolds: Option<f64>,
    mach: Option<f64>,
    ncrit: Option<f64>,
    re_type: Option<u8>,
    polar_type: Option<u8>,
    freestream_m_s: Option<f64>,
}

/// How the columns of the rows are mapped.
#[derive(Clone, Copy, Debug)]
struct Columns {
    alpha: usize,
    cl: usize,
    cd: usize,
    cm: usize,
    /// Plane polars.
    cy: Option<usize>,
    croll: Option<usize>,
    cn: Option<usize>,
    qinf: Option<usize>,
    beta: Option<usize>,
    cdv: Option<usize>,
}

/// One usable data row, in file order.
#[derive(Clone, Copy, Debug)]
struct Row {
    line: usize,
    alpha_deg: f64,
    cl: f64,
    cd: f64,
    cm: f64,
    cy: f64,
    croll: f64,
    cn: f64,
    qinf: f64,
    beta: f64,
    cdv: f64,
}

struct Doc<'a> {
    text: &'a str,
    path: &'a Path,
    lines: Vec<Line<'a>>,
}

impl<'a> Doc<'a> {
    fn new(text: &'a str, path: &'a Path) -> Doc<'a> {
        Doc {
            text,
            path,
            lines: split_lines(text),
        }
    }

    /// An error at line index `li` (0-based), byte `col` of that line, `len` bytes long.
    #[allow(clippy::too_many_arguments)]
    fn err(
        &self,
        kind: PolarErrorKind,
        li: Option<usize>,
        col: usize,
        len: usize,
        message: String,
        expected: Option<&str>,
        help: Option<&str>,
    ) -> PolarError {
        let (line, column, span) = match li.and_then(|i| self.lines.get(i)) {
            Some(l) => {
                let col = col.min(l.text.len());
                let column = l.text[..col].chars().count() + 1;
                let len = len
                    .min(l.text.len() - col)
                    .max(usize::from(l.text.len() > col));
                (
                    li.unwrap_or(0) + 1,
                    column,
                    Some(SourceSpan::from((l.start + col, len))),
                )
            }
            None => (0, 0, None),
        };
        PolarError::new(
            kind,
            self.path,
            line,
            column,
            message,
            expected.map(str::to_string),
            help.map(str::to_string),
            NamedSource::new(self.path.display().to_string(), self.text.to_string()),
            span,
        )
    }

    fn err_line(
        &self,
        kind: PolarErrorKind,
        li: usize,
        message: String,
        expected: Option<&str>,
        help: Option<&str>,
    ) -> PolarError {
        let len = self.lines.get(li).map_or(0, |l| l.text.len());
        self.err(kind, Some(li), 0, len, message, expected, help)
    }

    /// Byte offset of `field` (a sub-slice of line `li`) in that line.
    fn offset_in_line(&self, li: usize, field: &str) -> usize {
        let line = self.lines[li].text;
        let off = (field.as_ptr() as usize).wrapping_sub(line.as_ptr() as usize);
        if off <= line.len() {
            off
        } else {
            0
        }
    }

    fn parse(&self, mut warnings: Vec<String>) -> Result<Polar, PolarError> {
        self.reject_other_exports()?;
        let header_li = self.find_header()?;
        let meta = self.read_meta(header_li, &mut warnings)?;
        let header_text = self.lines[header_li].text;

        // ---- data rows: from the header to the first blank line
        let mut raw: Vec<(usize, Vec<&str>)> = Vec::new();
        let mut delim: Option<Delim> = None;
        let mut ended_at: Option<usize> = None;
        let mut ignored_after = 0usize;
        let mut skipped_text = 0usize;
        for li in header_li + 1..self.lines.len() {
            let t = self.lines[li].text;
            if ended_at.is_some() {
                if !is_blank(t)
                    && parse_cell(first_field(t)).is_ok_and(|c| matches!(c, Cell::Value(_)))
                {
                    ignored_after += 1;
                }
                continue;
            }
            if is_blank(t) {
                if !raw.is_empty() {
                    ended_at = Some(li);
                }
                continue;
            }
            if is_separator(t) {
                continue;
            }
            let d = *delim.get_or_insert_with(|| Delim::of_row(t));
            let fields = d.split(t);
            let first = fields.iter().find(|f| !f.is_empty()).copied().unwrap_or("");
            match parse_cell(first) {
                Ok(Cell::Value(_)) => raw.push((li, fields)),
                Err((PolarErrorKind::DecimalComma, _)) => {
                    return Err(self.decimal_comma(li, first));
                }
                _ if d == Delim::Comma && is_decimal_comma_row(t) => {
                    return Err(self.decimal_comma(li, first));
                }
                _ => {
                    if raw.is_empty() {
                        skipped_text += 1;
                    } else {
                        ended_at = Some(li);
                    }
                }
            }
        }
        if skipped_text > 0 {
            warnings.push(format!(
                "{skipped_text} text line(s) between the column header and the first data row were ignored"
            ));
        }
        if ignored_after > 0 {
            warnings.push(format!(
                "{ignored_after} numeric line(s) after the end of the data (line {}) were ignored: the file may hold several polars; split it",
                ended_at.map_or(0, |l| l + 1)
            ));
        }
        if raw.is_empty() {
            return Err(self.err_line(
                PolarErrorKind::NoDataRows,
                header_li,
                "no data rows: the file has a column header but no data (XFOIL writes the header even when no point converged)".into(),
                Some("rows of numbers after this header"),
                Some("rerun the polar: more iterations (ITER 200), a smaller α step, start the sequence near α = 0, or check the Reynolds number"),
            ));
        }
        let delim = delim.unwrap_or(Delim::Whitespace);
        if matches!(delim, Delim::Semicolon | Delim::Tab) {
            warnings.push(format!(
                "the rows are separated by {}: the file was re-saved by a spreadsheet (XFLR5 and XFOIL never write that); check the numbers",
                delim.name()
            ));
        }

        // ---- remove empty columns (spreadsheet padding, `alpha;;Beta`)
        let width = raw.iter().map(|(_, f)| f.len()).max().unwrap_or(0);
        let keep: Vec<bool> = (0..width)
            .map(|j| {
                raw.iter()
                    .any(|(_, f)| f.get(j).is_some_and(|c| !c.is_empty()))
            })
            .collect();
        let raw: Vec<(usize, Vec<&str>)> = raw
            .into_iter()
            .map(|(li, f)| {
                let kept: Vec<&str> = f
                    .into_iter()
                    .enumerate()
                    .filter(|(j, _)| keep[*j])
                    .map(|(_, c)| c)
                    .collect();
                (li, kept)
            })
            .collect();
        let header: Vec<&str> = match delim {
            Delim::Whitespace => header_text.split_whitespace().collect(),
            _ => Delim::of_row(header_text)
                .split(header_text)
                .into_iter()
                .filter(|h| !h.is_empty())
                .collect(),
        };
        let n_values = raw[0].1.len();
        for (li, f) in &raw {
            if f.len() != n_values {
                return Err(self.err_line(
                    PolarErrorKind::ColumnCount,
                    *li,
                    format!(
                        "this row has {} values but the first data row (line {}) has {n_values}",
                        f.len(),
                        raw[0].0 + 1
                    ),
                    Some(&format!("{n_values} values")),
                    Some("every row of a polar has the same columns; repair or delete this row"),
                ));
            }
        }

        // ---- classify and map the columns
        let has = |name: &str| header.iter().any(|h| h.eq_ignore_ascii_case(name));
        let program_lc = meta.program.as_deref().unwrap_or("").to_ascii_lowercase();
        let kind;
        let cols;
        if meta.airfoiltools {
            kind = PolarKind::AirfoiltoolsCsv;
            cols = self.by_name(header_li, &header, n_values, raw[0].0)?;
        } else if meta.plane || has("CDi") || has("ICd") || has("TCd") {
            kind = PolarKind::Xflr5Plane;
            cols = self.plane_columns(header_li, &header, n_values, &mut warnings)?;
        } else {
            let xflr5_style = program_lc.starts_with("xflr5")
                || program_lc.starts_with("flow5")
                || header.windows(2).any(|w| w[0] == "Top" && w[1] == "Xtr")
                || has("TopXtr")
                || has("Top Xtr");
            if xflr5_style {
                kind = if program_lc.contains("xfoil") || program_lc.contains("xoptfoil") {
                    PolarKind::Xfoil
                } else {
                    PolarKind::Xflr5Foil
                };
                cols = self.foil_columns(header_li, &header, n_values, &mut warnings)?;
            } else {
                kind = PolarKind::Xfoil;
                cols = self.by_name(header_li, &header, n_values, raw[0].0)?;
            }
        }

        // ---- convert the cells
        let mut rows = Vec::with_capacity(raw.len());
        let mut missing_rows = 0usize;
        let mut corrupt_rows = 0usize;
        let mut spreadsheet_cells = 0usize;
        for (li, f) in &raw {
            let mut vals = [0.0f64; 10];
            let idx = [
                Some(cols.alpha),
                Some(cols.cl),
                Some(cols.cd),
                Some(cols.cm),
                cols.cy,
                cols.croll,
                cols.cn,
                cols.qinf,
                cols.beta,
                cols.cdv,
            ];
            let mut missing = false;
            let mut corrupt = false;
            for (cell, _) in f.iter().zip(0..) {
                if is_spreadsheet_error(cell) {
                    spreadsheet_cells += 1;
                }
            }
            for (k, j) in idx.iter().enumerate() {
                let Some(j) = *j else { continue };
                let s = f[j];
                match parse_cell(s) {
                    Ok(Cell::Value(v)) => vals[k] = v,
                    Ok(Cell::Missing) => missing = true,
                    Ok(Cell::Corrupt) => corrupt = true,
                    Err((PolarErrorKind::DecimalComma, _)) => {
                        return Err(self.decimal_comma(*li, s))
                    }
                    Err((ek, exp)) => {
                        let off = self.offset_in_line(*li, s);
                        return Err(self.err(
                            ek,
                            Some(*li),
                            off,
                            s.len(),
                            format!("malformed polar row: `{s}` in column {} is not a number", j + 1),
                            Some(exp),
                            Some(if ek == PolarErrorKind::Overflow {
                                "XFOIL wrote `***` because a value did not fit its field; rerun that point or delete the row"
                            } else {
                                "every cell of a data row must be a number; repair or delete this row"
                            }),
                        ));
                    }
                }
            }
            // The unused cells must still be numbers (or missing): a typo anywhere is an error.
            for s in f {
                if let Err((ek, exp)) = parse_cell(s) {
                    if ek == PolarErrorKind::DecimalComma {
                        return Err(self.decimal_comma(*li, s));
                    }
                    let off = self.offset_in_line(*li, s);
                    return Err(self.err(
                        ek,
                        Some(*li),
                        off,
                        s.len(),
                        format!("malformed polar row: `{s}` is not a number"),
                        Some(exp),
                        Some(
                            "every cell of a data row must be a number; repair or delete this row",
                        ),
                    ));
                }
            }
            if corrupt {
                corrupt_rows += 1;
                continue;
            }
            if missing {
                missing_rows += 1;
                continue;
            }
            if vals[0].abs() >= 90.0 {
                let s = f[cols.alpha];
                let off = self.offset_in_line(*li, s);
                return Err(self.err(
                    PolarErrorKind::BadRange,
                    Some(*li),
                    off,
                    s.len(),
                    format!("angle of attack {}° is not a polar angle", vals[0]),
                    Some("|α| < 90° (α in degrees)"),
                    None,
                ));
            }
            rows.push(Row {
                line: *li,
                alpha_deg: vals[0],
                cl: vals[1],
                cd: vals[2],
                cm: vals[3],
                cy: vals[4],
                croll: vals[5],
                cn: vals[6],
                qinf: vals[7],
                beta: vals[8],
                cdv: vals[9],
            });
        }
        if spreadsheet_cells > 0 {
            warnings.push(format!(
                "{spreadsheet_cells} spreadsheet error cell(s) (`#NAME?`-like) in the data were treated as missing"
            ));
        }
        if corrupt_rows > 0 {
            warnings.push(format!(
                "{corrupt_rows} row(s) dropped: a value like `1.009.820` shows that a spreadsheet with `.` as thousands separator destroyed the decimal point (1.009820 → 1009820); re-export the polar from XFLR5"
            ));
        }
        if missing_rows > 0 {
            warnings.push(format!(
                "{missing_rows} row(s) with a missing value (nan, inf, empty or spreadsheet error) in alpha, CL, CD or Cm were dropped"
            ));
        }

        // ---- checks over the rows
        if rows.len() > 1
            && rows
                .iter()
                .all(|r| (r.alpha_deg - rows[0].alpha_deg).abs() < 5e-4)
        {
            return Err(self.err_line(
                PolarErrorKind::UnsupportedType,
                rows[0].line,
                format!(
                    "every row has α = {}°: this is a fixed-α polar (XFLR5 type 4, Re or speed varying; or type 5, sideslip varying), not a table over α",
                    rows[0].alpha_deg
                ),
                Some("a polar over a range of α (type 1, 2, 3 or 7)"),
                Some("export a fixed-speed (T1) or fixed-lift (T2) polar"),
            ));
        }
        if kind == PolarKind::Xflr5Plane {
            self.plane_checks(&rows, &meta, &mut warnings);
        }
        if rows.iter().any(|r| r.cd <= 0.0) {
            let n = rows.iter().filter(|r| r.cd <= 0.0).count();
            warnings.push(format!("{n} row(s) have CD ≤ 0 (inviscid points?)"));
        }

        // ---- sort by α, de-duplicate (keep the last row of a duplicate, as XFLR5 does)
        if rows.windows(2).any(|w| w[1].alpha_deg <= w[0].alpha_deg) {
            let unsorted = rows.windows(2).any(|w| w[1].alpha_deg < w[0].alpha_deg);
            rows.sort_by(|a, b| a.alpha_deg.total_cmp(&b.alpha_deg));
            if unsorted {
                warnings.push(
                    "the rows were not in increasing α (sweep run twice, a CL sweep, or a T7 polar); sorted by α".into(),
                );
            }
            let before = rows.len();
            let mut dedup: Vec<Row> = Vec::with_capacity(before);
            let mut dups = Vec::new();
            for r in rows {
                match dedup.last_mut() {
                    Some(last) if (r.alpha_deg - last.alpha_deg).abs() < 5e-4 => {
                        dups.push(r.alpha_deg);
                        if r.line > last.line {
                            *last = r;
                        }
                    }
                    _ => dedup.push(r),
                }
            }
            rows = dedup;
            if !dups.is_empty() {
                let list: Vec<String> = dups.iter().take(8).map(|a| format!("{a}°")).collect();
                warnings.push(format!(
                    "{} duplicate α value(s) removed, keeping the last row of each: {}{}",
                    dups.len(),
                    list.join(", "),
                    if dups.len() > 8 { ", …" } else { "" }
                ));
            }
        }
        if rows.len() < 2 {
            let li = rows.first().map_or(header_li, |r| r.line);
            return Err(self.err_line(
                PolarErrorKind::TooFewRows,
                li,
                format!(
                    "only {} usable data row(s); a polar needs at least 2 distinct α",
                    rows.len()
                ),
                Some("two or more data rows"),
                Some("rerun the polar over a range of α"),
            ));
        }
        if meta.re_type == Some(2) {
            warnings.push("type 2 polar: the header Re is Re·√CL (fixed lift); each point's Re is that value / √CL".into());
        } else if meta.re_type == Some(3) {
            warnings.push(
                "type 3 polar: the header Re is Re·CL; each point's Re is that value / CL".into(),
            );
        }

        let plane = kind == PolarKind::Xflr5Plane;
        let col = |f: fn(&Row) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
        Ok(Polar {
            file: self.path.to_path_buf(),
            kind,
            name: meta.name.unwrap_or_default(),
            program: meta.program,
            reynolds: meta.reynolds,
            mach: meta.mach,
            ncrit: meta.ncrit,
            polar_type: meta.polar_type.or(meta.re_type),
            freestream_m_s: meta.freestream_m_s,
            alpha_rad: col(|r| r.alpha_deg.to_radians()),
            cl: col(|r| r.cl),
            cd: col(|r| r.cd),
            cm: col(|r| r.cm),
            cy: (plane && cols.cy.is_some()).then(|| col(|r| r.cy)),
            croll: (plane && cols.croll.is_some()).then(|| col(|r| r.croll)),
            cn: (plane && cols.cn.is_some()).then(|| col(|r| r.cn)),
            warnings,
        })
    }

    fn decimal_comma(&self, li: usize, cell: &str) -> PolarError {
        let off = self.offset_in_line(li, cell);
        self.err(
            PolarErrorKind::DecimalComma,
            Some(li),
            off,
            cell.len(),
            format!("`{cell}` uses a decimal comma: a spreadsheet in a European locale re-saved this file"),
            Some("numbers with a `.` decimal point, as XFLR5 and XFOIL write them"),
            Some("re-export the polar from XFLR5/XFOIL, or save it from the spreadsheet with `.` as the decimal separator"),
        )
    }

    /// Refuse files that are other XFLR5 exports.
    fn reject_other_exports(&self) -> Result<(), PolarError> {
        for (li, l) in self.lines.iter().enumerate() {
            let t = l.text.trim_start();
            let tokens: Vec<&str> = t
                .split(|c: char| c.is_whitespace() || c == ',' || c == ';')
                .filter(|s| !s.is_empty())
                .collect();
            let what = if t.starts_with("Reynolds =") || t.starts_with("Reynolds=") {
                Some("an XFLR5 \"export all OpPoints\" file (one block per operating point, `Reynolds = …` lines, header `Alpha Cd Cl …`)")
            } else if tokens.len() >= 3 && tokens[0] == "x" && tokens[1] == "Cpi" {
                Some("an XFLR5 foil operating-point export (x, Cpi, Cpv, …: a pressure distribution)")
            } else if t.contains("Longitudinal modes")
                || t.contains("Lateral modes")
                || t.starts_with("Non-dimensional Stability Derivatives")
            {
                Some("XFLR5 stability text (a plane OpPoint export or the analysis log), not a polar")
            } else {
                None
            };
            if let Some(what) = what {
                return Err(self.err_line(
                    PolarErrorKind::NotAPolar,
                    li,
                    format!("this is {what}, not a polar"),
                    Some("a polar export (a table of CL, CD, Cm against alpha)"),
                    Some("in XFLR5 use Polars ▸ Export (foil: Foil direct analysis ▸ Polars ▸ Export; plane: Plane analysis ▸ Polars ▸ Export); in XFOIL save with PACC"),
                ));
            }
        }
        Ok(())
    }

    /// The column header: the first line whose first field is `alpha` (any case) and that
    /// is not a `key = value` line.
    fn find_header(&self) -> Result<usize, PolarError> {
        let found = self.lines.iter().position(|l| {
            first_field(l.text).eq_ignore_ascii_case("alpha")
                && !l.text.contains('=')
                && !l.text.contains(':')
        });
        let Some(li) = found else {
            let numeric = self
                .lines
                .iter()
                .filter(|l| {
                    parse_cell(first_field(l.text)).is_ok_and(|c| matches!(c, Cell::Value(_)))
                })
                .count();
            let hint = if numeric > 0 {
                "the file has rows of numbers but no column header line starting with `alpha`; if the header was deleted, put it back (e.g. `alpha CL CD CDp Cm Top_Xtr Bot_Xtr` for XFOIL)"
            } else {
                "an XFLR5 or XFOIL polar has a line of column names starting with `alpha`"
            };
            return Err(PolarError::new(
                PolarErrorKind::NoHeader,
                self.path,
                0,
                0,
                "not a polar: no column header line starting with `alpha`".into(),
                Some("a header line `alpha CL CD …`".into()),
                Some(hint.into()),
                NamedSource::new(self.path.display().to_string(), self.text.to_string()),
                None,
            ));
        };
        let toks: Vec<&str> = self.lines[li]
            .text
            .split(|c: char| c.is_whitespace() || c == ',' || c == ';')
            .filter(|s| !s.is_empty())
            .collect();
        let alpha_count = toks
            .iter()
            .filter(|t| t.eq_ignore_ascii_case("alpha"))
            .count();
        if alpha_count > 1 || !toks.iter().any(|t| t.eq_ignore_ascii_case("cl")) {
            return Err(self.err_line(
                PolarErrorKind::NotAPolar,
                li,
                "this header has no CL column: the file looks like an XFLR5 graph export (x, y pairs of each curve) or another table, not a polar".into(),
                Some("a polar header `alpha CL CD …`"),
                Some("export the polar itself (Polars ▸ Export), not the graph data"),
            ));
        }
        Ok(li)
    }

    /// Metadata from the lines before the header.
    fn read_meta(&self, header_li: usize, warnings: &mut Vec<String>) -> Result<Meta, PolarError> {
        let mut m = Meta::default();
        for (li, l) in self.lines[..header_li].iter().enumerate() {
            if is_blank(l.text) {
                continue;
            }
            let clean = clean_meta(l.text);
            let t = clean.trim();
            let damaged: Vec<&str> = t
                .split_whitespace()
                .filter(|w| is_spreadsheet_error(w))
                .collect();
            if !damaged.is_empty() {
                warnings.push(format!(
                    "line {}: spreadsheet formula error {} in the header text (a cell that began with `-` or `=`): the file was damaged by a spreadsheet",
                    li + 1,
                    damaged.join(" ")
                ));
            }
            let strip_err = |s: &str| -> String {
                s.split_whitespace()
                    .filter(|w| !is_spreadsheet_error(w))
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            if m.program.is_none()
                && m.name.is_none()
                && !t.contains(':')
                && !t.contains('=')
                && !t.starts_with(|c: char| c.is_ascii_digit())
                && !t.starts_with("Polar key")
            {
                m.program = Some(t.split_whitespace().collect::<Vec<_>>().join(" "));
                continue;
            }
            if let Some(pos) = t.find("Calculated polar for:") {
                m.foil = true;
                let name = &t[pos + "Calculated polar for:".len()..];
                m.name = Some(
                    name.trim_matches(|c: char| c.is_whitespace() || c == ',' || c == ';')
                        .to_string(),
                );
                continue;
            }
            let lower = t.to_ascii_lowercase();
            if lower.starts_with("plane name") || lower.starts_with("wing name") {
                m.plane = true;
                m.name = Some(strip_err(after_colon(t)));
                continue;
            }
            if lower.starts_with("polar name") || lower.starts_with("wing polar name") {
                m.plane = true;
                let v = after_colon(t);
                if let Some(d) = v
                    .strip_prefix('T')
                    .and_then(|r| r.chars().next())
                    .and_then(|c| c.to_digit(10))
                {
                    m.polar_type = Some(d as u8);
                }
                continue;
            }
            if lower.starts_with("freestream speed") {
                let v = after_colon(t);
                match units::parse_expect(v, Dim::VELOCITY) {
                    Ok(s) => m.freestream_m_s = Some(s),
                    Err(_) => warnings.push(format!(
                        "line {}: freestream speed `{v}` not understood; ignored",
                        li + 1
                    )),
                }
                continue;
            }
            if lower.starts_with("alpha") && t.contains('=') {
                // T4 plane polar preamble `Alpha = 2°`.
                m.polar_type = Some(4);
                continue;
            }
            if lower.starts_with("polar key") {
                m.airfoiltools = true;
                if m.program
                    .as_deref()
                    .is_some_and(|p| !p.to_ascii_lowercase().contains("airfoiltools"))
                {
                    m.program = Some(format!(
                        "{} (airfoiltools.com)",
                        m.program.take().unwrap_or_default()
                    ));
                }
                continue;
            }
            if m.airfoiltools {
                if let Some((k, v)) = l.text.split_once([',', ';', '\t']) {
                    let v = v.trim_matches(|c: char| c.is_whitespace() || c == ',' || c == ';');
                    match k.trim().to_ascii_lowercase().as_str() {
                        "airfoil" => m.name = Some(v.to_string()),
                        "reynolds number" => m.reynolds = v.parse().ok(),
                        "ncrit" => m.ncrit = v.parse().ok(),
                        "mach" => m.mach = v.parse().ok(),
                        _ => {}
                    }
                }
                continue;
            }
            let toks: Vec<&str> = t.split_whitespace().collect();
            if toks.len() >= 3
                && toks[0].len() == 1
                && toks[1].len() == 1
                && toks[2].starts_with("Reynolds")
            {
                m.re_type = toks[0].parse().ok();
                continue;
            }
            if t.contains("Re =")
                || t.contains("Mach =")
                || t.contains("Ncrit =")
                || t.contains("Re=")
            {
                if let Some(pos) = t.find(',').filter(|&p| {
                    let b = t.as_bytes();
                    p > 0
                        && p + 1 < b.len()
                        && b[p - 1].is_ascii_digit()
                        && b[p + 1].is_ascii_digit()
                }) {
                    let raw_line = l.text;
                    let _ = pos;
                    let cell = raw_line
                        .split_whitespace()
                        .find(|w| is_decimal_comma(w.trim_matches(|c| c == ';')))
                        .unwrap_or(raw_line);
                    return Err(self.decimal_comma(li, cell));
                }
                let tk = meta_tokens(t);
                m.mach = meta_number(&tk, "Mach").or(m.mach);
                m.reynolds = meta_number(&tk, "Re").or(m.reynolds);
                if let Some(i) = tk.windows(2).position(|w| w[0] == "Ncrit" && w[1] == "=") {
                    let vals: Vec<f64> = tk[i + 2..].iter().map_while(|s| s.parse().ok()).collect();
                    if let Some(&n0) = vals.first() {
                        m.ncrit = Some(n0);
                        if vals.iter().any(|&v| (v - n0).abs() > 1e-9) {
                            warnings.push(format!(
                                "top and bottom Ncrit differ ({}); the top value {n0} is recorded",
                                vals.iter()
                                    .map(|v| v.to_string())
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ));
                        }
                    }
                }
                if (t.contains("Re =") || t.contains("Re=")) && m.reynolds.is_none() {
                    warnings.push(format!(
                        "line {}: the Reynolds number could not be read",
                        li + 1
                    ));
                }
            }
        }
        Ok(m)
    }

    /// XFOIL-style mapping by header name (case-insensitive; foil polars only).
    fn by_name(
        &self,
        header_li: usize,
        header: &[&str],
        n_values: usize,
        first_row: usize,
    ) -> Result<Columns, PolarError> {
        if header.len() != n_values {
            return Err(self.err_line(
                PolarErrorKind::ColumnCount,
                first_row,
                format!(
                    "the header (line {}) names {} columns but the data rows have {n_values} values",
                    header_li + 1,
                    header.len()
                ),
                Some(&format!("{} values, one per column name", header.len())),
                Some("repair the header or the rows so that each value has a column name"),
            ));
        }
        let find = |names: &[&str]| {
            header
                .iter()
                .position(|h| names.iter().any(|n| h.eq_ignore_ascii_case(n)))
        };
        let need = |names: &[&str], what: &str| {
            find(names).ok_or_else(|| {
                self.err_line(
                    PolarErrorKind::MissingColumn,
                    header_li,
                    format!("the header has no {what} column"),
                    Some("columns alpha, CL, CD and CM"),
                    Some("export the polar with its CL, CD and CM columns"),
                )
            })
        };
        Ok(Columns {
            alpha: need(&["alpha"], "alpha")?,
            cl: need(&["CL"], "CL")?,
            cd: need(&["CD"], "CD")?,
            cm: need(&["CM"], "CM")?,
            cy: None,
            croll: None,
            cn: None,
            qinf: None,
            beta: None,
            cdv: None,
        })
    }

    /// XFLR5 foil polar: by position, keyed on the number of values (xflr5_formats.md §2.3).
    fn foil_columns(
        &self,
        header_li: usize,
        header: &[&str],
        n_values: usize,
        warnings: &mut Vec<String>,
    ) -> Result<Columns, PolarError> {
        let t4 = header.get(1).is_some_and(|h| h.eq_ignore_ascii_case("Re"));
        let off = usize::from(t4);
        if t4 {
            // A T4 polar is at one α; it is refused later when all α are equal.
            warnings.push("type 4 foil polar (Re in column 2)".into());
        }
        if n_values < 5 + off {
            return Err(self.err_line(
                PolarErrorKind::ColumnCount,
                header_li,
                format!("the rows have {n_values} values; an XFLR5 foil polar has at least alpha, CL, CD, CDp, Cm"),
                Some("7, 8, 10 or 12 values per row"),
                None,
            ));
        }
        if !matches!(n_values - off, 7 | 8 | 10 | 12) {
            warnings.push(format!(
                "{n_values} values per row is not an XFLR5 foil layout (7, 8, 10 or 12); the first five (alpha, CL, CD, CDp, Cm) were used by position"
            ));
        }
        let expect = ["alpha", "CL", "CD", "CDp", "Cm"];
        let names: Vec<&str> = header
            .iter()
            .copied()
            .filter(|h| !h.eq_ignore_ascii_case("Re"))
            .collect();
        if names.len() >= 5
            && !expect
                .iter()
                .zip(&names)
                .all(|(e, h)| h.eq_ignore_ascii_case(e))
        {
            warnings.push(format!(
                "header begins `{}`, not `alpha CL CD CDp Cm`; the columns were mapped by position as XFLR5 writes them",
                names[..5].join(" ")
            ));
        }
        Ok(Columns {
            alpha: 0,
            cl: 1 + off,
            cd: 2 + off,
            cm: 4 + off,
            cy: None,
            croll: None,
            cn: None,
            qinf: None,
            beta: None,
            cdv: None,
        })
    }

    /// XFLR5 plane polar by position (xflr5_formats.md §3.1, §3.3).
    fn plane_columns(
        &self,
        header_li: usize,
        header: &[&str],
        n_values: usize,
        warnings: &mut Vec<String>,
    ) -> Result<Columns, PolarError> {
        let has = |n: &str| header.iter().any(|h| h.eq_ignore_ascii_case(n));
        let old = has("ICd") || has("TCd") || has("GCm") || has("Rm");
        let (cols, names): (Columns, &[&str]) = match (old, n_values) {
            // ≤ v6.09 and v4: alpha CL ICd PCd TCd CY Cm Rm Ym IYm QInf XCP (pitch before roll).
            (true, 12) => (
                Columns { alpha: 0, cl: 1, cd: 4, cm: 6, cy: Some(5), croll: Some(7), cn: Some(8), qinf: Some(10), beta: None, cdv: Some(3) },
                &["alpha", "CL", "ICd", "PCd", "TCd", "CY", "Cm", "Rm", "Ym", "IYm", "QInf", "XCP"],
            ),
            // v6.11+: alpha Beta CL CDi CDv CD CY Cl Cm Cn Cni QInf XCP.
            (false, 13) => (
                Columns { alpha: 0, cl: 2, cd: 5, cm: 8, cy: Some(6), croll: Some(7), cn: Some(9), qinf: Some(11), beta: Some(1), cdv: Some(4) },
                &["alpha", "Beta", "CL", "CDi", "CDv", "CD", "CY", "Cl", "Cm", "Cn", "Cni", "QInf", "XCP"],
            ),
            // v6.10: alpha CL CDi CDv CD CY Cl Cm Cn Cni QInf XCP.
            (false, 12) => (
                Columns { alpha: 0, cl: 1, cd: 4, cm: 7, cy: Some(5), croll: Some(6), cn: Some(8), qinf: Some(10), beta: None, cdv: Some(3) },
                &["alpha", "CL", "CDi", "CDv", "CD", "CY", "Cl", "Cm", "Cn", "Cni", "QInf", "XCP"],
            ),
            _ => {
                return Err(self.err_line(
                    PolarErrorKind::ColumnCount,
                    header_li,
                    format!("an XFLR5 plane polar row has 13 values (v6.11+) or 12 (v6.10 and older); these rows have {n_values}"),
                    Some("13 values `alpha Beta CL CDi CDv CD CY Cl Cm Cn Cni QInf XCP`"),
                    None,
                ))
            }
        };
        // Sanity check of the header, case-sensitive for CL (lift) vs Cl (roll); other
        // names case-insensitive (spreadsheets rename `CDi` to `Cdi`). Older versions used
        // GCm/GRm/GYm for Cm/Rm/Ym.
        if header.len() == names.len() {
            let bad: Vec<String> = header
                .iter()
                .zip(names)
                .filter(|(h, n)| {
                    let n: &str = n;
                    let h = h.trim_start_matches('G');
                    if n == "CL" || n == "Cl" {
                        h != n
                    } else {
                        !h.eq_ignore_ascii_case(n)
                    }
                })
                .map(|(h, n)| format!("`{h}` where `{n}` was expected"))
                .collect();
            if !bad.is_empty() {
                warnings.push(format!(
                    "plane-polar header differs from XFLR5's: {}; mapped by position",
                    bad.join(", ")
                ));
            }
        } else {
            warnings.push(format!(
                "the header has {} names for {n_values} values; mapped by position",
                header.len()
            ));
        }
        Ok(cols)
    }

    /// Plane-polar checks: QInf against the header speed (spreadsheet locale corruption),
    /// sideslip, inviscid drag.
    fn plane_checks(&self, rows: &[Row], meta: &Meta, warnings: &mut Vec<String>) {
        let t1 = matches!(meta.polar_type, None | Some(1));
        let q: Vec<f64> = rows.iter().map(|r| r.qinf).collect();
        let qmax = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let qmean = q.iter().sum::<f64>() / q.len() as f64;
        let mut flagged = false;
        if let (Some(v), true) = (meta.freestream_m_s, t1) {
            let ratio = qmean / v;
            if (ratio - 1.0).abs() > 0.01 {
                flagged = true;
                let l = ratio.log10();
                if ratio > 1.0 && l.round() >= 1.0 && (l - l.round()).abs() < 0.01 {
                    warnings.push(format!(
                        "QInf column ({qmean} m/s) is {:.0}× the header freestream speed ({v} m/s): a spreadsheet read the `.` as a thousands separator (e.g. 49.0000 → 490.000); the numbers of this file may be corrupted",
                        ratio
                    ));
                } else {
                    warnings.push(format!(
                        "QInf column ({qmean} m/s) disagrees with the header freestream speed ({v} m/s)"
                    ));
                }
            }
        }
        if !flagged && qmax > 340.0 {
            warnings.push(format!(
                "QInf up to {qmax} m/s is implausible for an XFLR5 polar: a spreadsheet may have read the `.` as a thousands separator (49.0000 → 490.000); the true speed is probably {} m/s",
                qmax / 10.0
            ));
        }
        let b0 = rows[0].beta;
        if rows.iter().any(|r| (r.beta - b0).abs() > 1e-6) {
            warnings.push(
                "the sideslip β varies between rows; the coefficients are used as given".into(),
            );
        } else if b0.abs() > 1e-6 {
            warnings.push(format!("the polar is at sideslip β = {b0}°, not 0"));
        }
        if rows.iter().all(|r| r.cdv == 0.0) {
            warnings.push("CDv = 0 in every row: an inviscid polar, CD is induced drag only (add the profile drag elsewhere)".into());
        }
    }
}

/// A comma-delimited row that only makes sense with decimal commas: `0,5 1,2` style with
/// spaces between the numbers.
fn is_decimal_comma_row(t: &str) -> bool {
    let ws: Vec<&str> = t.split_whitespace().collect();
    ws.len() >= 2 && ws.iter().all(|w| is_decimal_comma(w))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reynolds_in_millions_with_spaced_exponent() {
        let t = meta_tokens(" Mach =   0.000     Re =     0.100 e 6     Ncrit =   9.000  9.000");
        assert_eq!(meta_number(&t, "Re"), Some(100_000.0));
        assert_eq!(meta_number(&t, "Mach"), Some(0.0));
        assert_eq!(meta_number(&t, "Ncrit"), Some(9.0));
        let t = meta_tokens("Mach=0.2 Re=30.000 e 6");
        assert_eq!(meta_number(&t, "Re"), Some(30.0e6));
    }

    #[test]
    fn line_ends_lf_crlf_cr_and_no_final_newline() {
        let l: Vec<&str> = split_lines("a\r\nb\rc\nd  ")
            .iter()
            .map(|l| l.text)
            .collect();
        assert_eq!(l, ["a", "b", "c", "d"]);
    }

    #[test]
    fn windows_1252_fallback_and_utf16() {
        let mut w = Vec::new();
        assert_eq!(decode(b"10\xb0 \x80", &mut w).unwrap(), "10° €");
        assert_eq!(w.len(), 1);
        let utf16: Vec<u8> = [0xFF, 0xFE, b'a', 0, b'=', 0].to_vec();
        assert_eq!(decode(&utf16, &mut w).unwrap(), "a=");
        assert!(decode(b"\xef\xbb\xbfalpha", &mut w).unwrap() == "alpha");
        assert!(decode(b"a\0b", &mut w).is_err());
    }

    #[test]
    fn cells() {
        assert!(matches!(parse_cell("-0.0515"), Ok(Cell::Value(v)) if v == -0.0515));
        assert!(matches!(parse_cell("NaN"), Ok(Cell::Missing)));
        assert!(matches!(parse_cell("-inf"), Ok(Cell::Missing)));
        assert!(matches!(parse_cell("#NAME?"), Ok(Cell::Missing)));
        assert!(matches!(parse_cell("1.009.820"), Ok(Cell::Corrupt)));
        assert!(matches!(
            parse_cell("0,5"),
            Err((PolarErrorKind::DecimalComma, _))
        ));
        assert!(matches!(
            parse_cell("*******"),
            Err((PolarErrorKind::Overflow, _))
        ));
        assert!(matches!(
            parse_cell("0x10"),
            Err((PolarErrorKind::BadValue, _))
        ));
        assert!(is_separator(" ------- --------") && is_separator("-----,----,,"));
        assert!(!is_separator("-1.0 2.0"));
    }

    #[test]
    fn tab_split_words_are_rejoined() {
        assert_eq!(
            clean_meta("Plane name :\t\t3D windtunn\tel model\t"),
            "Plane name :  3D windtunnel model "
        );
    }
}
