//! RASP `.eng` thrust-curve reader (the format of RASP, RockSim, OpenRocket, RocketPy and
//! thrustcurve.org; see docs/propulsion.md).
//!
//! ```text
//! ; comment lines start with a semicolon (and anything after `;` on a line is a comment)
//! K828FJ  54.0 579.00 6-10-14-18 1.45000 2.25500 AT
//!    0.01    1112.06
//!    ...
//!    2.50       0.00
//! ```
//!
//! The header holds name, diameter (mm), length (mm), delays (`6-10-14`, `0`, or `P` for
//! plugged), propellant mass (kg), total mass (kg) and manufacturer. Then one `time thrust`
//! pair (s, N) per line. Validation: time ≥ 0 and strictly increasing, thrust ≥ 0 and finite,
//! the last point at zero thrust (RASP requires it; a file that does not end at zero is an
//! error, the reader does not invent a burnout time), a positive total impulse, positive
//! dimensions and total mass ≥ propellant mass. The curve is made to start at (0, 0) if the
//! file does not, and the total impulse is the trapezoid integral from there. A file holding
//! several motors yields the first, with a warning.

use miette::{Diagnostic, LabeledSpan, NamedSource, SourceCode, SourceSpan};
use std::fmt;
use std::path::{Path, PathBuf};

/// One motor read from a `.eng` file, in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct EngMotor {
    pub name: String,
    pub diameter_m: f64,
    pub length_m: f64,
    /// Ejection delays as written (`6-10-14`, `P`, `0`).
    pub delays: String,
    pub propellant_mass_kg: f64,
    /// Loaded motor mass (casing + propellant), kg.
    pub total_mass_kg: f64,
    pub manufacturer: String,
    /// Times, s, strictly increasing, starting at 0.
    pub t_s: Vec<f64>,
    /// Thrust at `t_s`, N; starts at (0, 0) if the file does not, ends at 0.
    pub thrust_n: Vec<f64>,
    /// ∫T dt by the trapezoid rule over the points, N·s.
    pub total_impulse_n_s: f64,
    pub warnings: Vec<String>,
}

impl EngMotor {
    /// Time of the last point (burnout), s.
    pub fn burn_time_s(&self) -> f64 {
        *self.t_s.last().unwrap_or(&0.0)
    }
    /// Largest thrust and its (first) time: (t s, T N).
    pub fn max_thrust(&self) -> (f64, f64) {
        let mut best = (0.0, 0.0);
        for (&t, &f) in self.t_s.iter().zip(&self.thrust_n) {
            if f > best.1 {
                best = (t, f);
            }
        }
        best
    }
    /// Total impulse over the burn time, N.
    pub fn average_thrust_n(&self) -> f64 {
        self.total_impulse_n_s / self.burn_time_s()
    }
}

/// What is wrong with a `.eng` file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EngErrorKind {
    /// The file could not be read.
    Io,
    /// No header line before the data (or no content at all).
    MissingHeader,
    /// A header field is missing or not a number of the right sign.
    BadHeader,
    /// A data line is not two numbers.
    BadPoint,
    NegativeTime,
    NonIncreasingTime,
    NegativeThrust,
    /// The header is followed by no data points.
    NoPoints,
    /// The last point does not have zero thrust.
    NotEndingAtZero,
    ZeroImpulse,
}

/// An error in a `.eng` file: `file:line:column: message`, rendered by miette with the
/// offending line and a help text.
#[derive(Debug)]
pub struct EngError(Box<Inner>);

#[derive(Debug)]
struct Inner {
    kind: EngErrorKind,
    path: PathBuf,
    message: String,
    /// 1-based line and column; 0 when the error has no position (I/O).
    line: usize,
    column: usize,
    span: Option<SourceSpan>,
    label: String,
    help: Option<String>,
    source_code: Option<NamedSource<String>>,
    io: Option<std::io::Error>,
}

impl EngError {
    pub fn kind(&self) -> EngErrorKind {
        self.0.kind
    }
    pub fn path(&self) -> &Path {
        &self.0.path
    }
    /// 1-based line (0: no position).
    pub fn line(&self) -> usize {
        self.0.line
    }
    /// 1-based column, in characters (0: no position).
    pub fn column(&self) -> usize {
        self.0.column
    }
    pub fn message(&self) -> &str {
        &self.0.message
    }
}

impl fmt::Display for EngError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = &self.0;
        if e.line > 0 {
            write!(
                f,
                "{}:{}:{}: {}",
                e.path.display(),
                e.line,
                e.column,
                e.message
            )
        } else {
            write!(f, "{}: {}", e.path.display(), e.message)
        }
    }
}

impl std::error::Error for EngError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.0
            .io
            .as_ref()
            .map(|e| e as &(dyn std::error::Error + 'static))
    }
}

impl Diagnostic for EngError {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new("flightmech::eng"))
    }
    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.0
            .help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }
    fn source_code(&self) -> Option<&dyn SourceCode> {
        self.0.source_code.as_ref().map(|s| s as &dyn SourceCode)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        let span = self.0.span?;
        Some(Box::new(std::iter::once(LabeledSpan::new_with_span(
            Some(self.0.label.clone()),
            span,
        ))))
    }
}

/// Read and validate a `.eng` file. Bytes that are not UTF-8 (Latin-1 comments) are
/// replaced, which never affects the numbers.
/// Largest thrust a curve may hold, N (100 times the largest solid motor ever flown).
pub const MAX_THRUST_N: f64 = 1e9;

pub fn read_eng_file(path: &Path) -> Result<EngMotor, EngError> {
    let bytes = crate::input::read_capped(path, crate::input::MAX_DATA_BYTES).map_err(|e| {
        EngError(Box::new(Inner {
            kind: EngErrorKind::Io,
            path: path.to_path_buf(),
            message: format!("cannot read the thrust curve: {e}"),
            line: 0,
            column: 0,
            span: None,
            label: String::new(),
            help: Some(
                "check the path (relative paths in a vehicle file are relative to that file)"
                    .into(),
            ),
            source_code: None,
            io: Some(e),
        }))
    })?;
    let text = String::from_utf8_lossy(&bytes);
    parse_eng(&text, path)
}

/// The header fields in order, for messages.
const HEADER_FIELDS: [&str; 7] = [
    "name",
    "diameter (mm)",
    "length (mm)",
    "delays",
    "propellant mass (kg)",
    "total mass (kg)",
    "manufacturer",
];
const HEADER_HELP: &str = "the first line that is not a comment must be the RASP header: \
    `name diameter_mm length_mm delays propellant_kg total_kg manufacturer`, \
    e.g. `K828FJ 54 579 6-10-14-18 1.45 2.255 AT`";

/// A whitespace-separated token: its text, byte range in the file and 1-based column.
#[derive(Clone, Copy)]
struct Token<'a> {
    text: &'a str,
    start: usize,
    column: usize,
}

/// Parse `.eng` text; `path` is used in messages only.
pub fn parse_eng(text: &str, path: &Path) -> Result<EngMotor, EngError> {
    // a UTF-8 byte-order mark (Windows editors write one) is not part of the first line
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut p = Parser { text, path };
    p.parse()
}

struct Parser<'a> {
    text: &'a str,
    path: &'a Path,
}

impl<'a> Parser<'a> {
    fn error(
        &self,
        kind: EngErrorKind,
        line: usize,
        tok: Option<(usize, usize, usize)>, // (start byte, len, column)
        message: String,
        label: &str,
        help: Option<String>,
    ) -> EngError {
        let (span, column) = match tok {
            Some((start, len, col)) => (Some(SourceSpan::new(start.into(), len)), col),
            None => (None, if line > 0 { 1 } else { 0 }),
        };
        EngError(Box::new(Inner {
            kind,
            path: self.path.to_path_buf(),
            message,
            line,
            column,
            span,
            label: label.to_string(),
            help,
            source_code: Some(NamedSource::new(
                self.path.display().to_string(),
                self.text.to_string(),
            )),
            io: None,
        }))
    }

    fn tok_error(
        &self,
        kind: EngErrorKind,
        line: usize,
        t: Token<'_>,
        message: String,
        label: &str,
        help: Option<String>,
    ) -> EngError {
        self.error(
            kind,
            line,
            Some((t.start, t.text.len().max(1), t.column)),
            message,
            label,
            help,
        )
    }

    fn number(
        &self,
        line: usize,
        t: Token<'_>,
        what: &str,
        kind: EngErrorKind,
    ) -> Result<f64, EngError> {
        match t.text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.tok_error(
                kind,
                line,
                t,
                format!("`{}` is not a number ({what} expected)", t.text),
                "not a number",
                if kind == EngErrorKind::BadHeader {
                    Some(HEADER_HELP.into())
                } else {
                    Some("each data line is `time_s thrust_n`, e.g. `0.04 1303.79`".into())
                },
            )),
        }
    }

    /// Validate the header numbers: diameter, length, masses positive, total ≥ propellant.
    fn header_numbers(&self, header_line: usize, h: &[Token<'_>]) -> Result<[f64; 4], EngError> {
        let hnum = |idx: usize| -> Result<f64, EngError> {
            let v = self.number(
                header_line,
                h[idx],
                HEADER_FIELDS[idx],
                EngErrorKind::BadHeader,
            )?;
            if v <= 0.0 {
                return Err(self.tok_error(
                    EngErrorKind::BadHeader,
                    header_line,
                    h[idx],
                    format!("{} must be positive, got {v}", HEADER_FIELDS[idx]),
                    "must be > 0",
                    Some(HEADER_HELP.into()),
                ));
            }
            Ok(v)
        };
        let diameter_mm = hnum(1)?;
        let length_mm = hnum(2)?;
        let propellant_mass_kg = hnum(4)?;
        let total_mass_kg = hnum(5)?;
        if total_mass_kg < propellant_mass_kg {
            return Err(self.tok_error(
                EngErrorKind::BadHeader,
                header_line,
                h[5],
                format!(
                    "total mass {total_mass_kg} kg is less than the propellant mass \
                     {propellant_mass_kg} kg"
                ),
                "total (loaded) motor mass",
                Some("the total mass includes the propellant and the casing".into()),
            ));
        }
        Ok([diameter_mm, length_mm, propellant_mass_kg, total_mass_kg])
    }

    fn parse(&mut self) -> Result<EngMotor, EngError> {
        let text = self.text;
        let mut header: Option<(usize, Vec<Token<'a>>)> = None;
        let mut header_values = [0.0; 4];
        let mut t_s: Vec<f64> = Vec::new();
        let mut thrust_n: Vec<f64> = Vec::new();
        let mut last_point: Option<(usize, Token<'a>)> = None;
        let mut warnings = Vec::new();
        let mut offset = 0usize;
        let mut extra_motors = 0usize;
        let mut stopped = false;
        for (i, raw) in text.split_inclusive('\n').enumerate() {
            let line_no = i + 1;
            let line_start = offset;
            offset += raw.len();
            if stopped {
                continue;
            }
            let content = raw.split(';').next().unwrap_or("");
            let tokens = tokenize(content, line_start);
            if tokens.is_empty() {
                continue;
            }
            if header.is_none() {
                // The first non-comment line: the header.
                if tokens.len() < 7 {
                    let looks_like_data = tokens.iter().all(|t| t.text.parse::<f64>().is_ok());
                    let msg = if looks_like_data {
                        "missing header: the file starts with data".to_string()
                    } else {
                        format!(
                            "the header has {} of its 7 fields; `{}` is missing",
                            tokens.len(),
                            HEADER_FIELDS[tokens.len()]
                        )
                    };
                    let first = tokens[0];
                    let last = tokens[tokens.len() - 1];
                    let len = last.start + last.text.len() - first.start;
                    return Err(self.error(
                        if looks_like_data {
                            EngErrorKind::MissingHeader
                        } else {
                            EngErrorKind::BadHeader
                        },
                        line_no,
                        Some((first.start, len, first.column)),
                        msg,
                        "expected the motor header here",
                        Some(HEADER_HELP.into()),
                    ));
                }
                if tokens.len() > 7 {
                    warnings.push(format!(
                        "line {line_no}: the header has {} fields, 7 expected; the extra ones \
                         are taken as part of the manufacturer",
                        tokens.len()
                    ));
                }
                header_values = self.header_numbers(line_no, &tokens)?;
                header = Some((line_no, tokens));
                continue;
            }
            // A data line, or the header of a second motor.
            let first_is_number = tokens[0].text.parse::<f64>().is_ok();
            if !first_is_number && tokens.len() >= 7 && !t_s.is_empty() {
                extra_motors += 1;
                stopped = true;
                continue;
            }
            if tokens.len() != 2 {
                let t = if tokens.len() > 2 {
                    tokens[2]
                } else {
                    tokens[0]
                };
                return Err(self.tok_error(
                    EngErrorKind::BadPoint,
                    line_no,
                    t,
                    format!(
                        "a data line must hold two numbers, time (s) and thrust (N); found {}",
                        tokens.len()
                    ),
                    if tokens.len() > 2 {
                        "unexpected value"
                    } else {
                        "only one value on this line"
                    },
                    Some("each data line is `time_s thrust_n`, e.g. `0.04 1303.79`".into()),
                ));
            }
            let t = self.number(line_no, tokens[0], "time in s", EngErrorKind::BadPoint)?;
            let f = self.number(line_no, tokens[1], "thrust in N", EngErrorKind::BadPoint)?;
            if t < 0.0 {
                return Err(self.tok_error(
                    EngErrorKind::NegativeTime,
                    line_no,
                    tokens[0],
                    format!("time {t} s is negative"),
                    "negative time",
                    Some("times start at ignition, t = 0".into()),
                ));
            }
            if let Some(&prev) = t_s.last() {
                if t <= prev {
                    return Err(self.tok_error(
                        EngErrorKind::NonIncreasingTime,
                        line_no,
                        tokens[0],
                        format!("time {t} s does not increase (the previous point is at {prev} s)"),
                        "not after the previous time",
                        Some(
                            "times must be strictly increasing; remove or reorder the point".into(),
                        ),
                    ));
                }
            }
            if f < 0.0 {
                return Err(self.tok_error(
                    EngErrorKind::NegativeThrust,
                    line_no,
                    tokens[1],
                    format!("thrust {f} N is negative"),
                    "negative thrust",
                    Some("thrust must be ≥ 0".into()),
                ));
            }
            if f > MAX_THRUST_N {
                return Err(self.tok_error(
                    EngErrorKind::BadPoint,
                    line_no,
                    tokens[1],
                    format!("a thrust of {f:e} N is not physically possible (the largest solid motor flown gives about 1.6e7 N)"),
                    "implausible thrust",
                    Some(format!("thrusts are in N, at most {MAX_THRUST_N:e}")),
                ));
            }
            t_s.push(t);
            thrust_n.push(f);
            last_point = Some((line_no, tokens[1]));
        }

        let Some((header_line, h)) = header else {
            return Err(self.error(
                EngErrorKind::MissingHeader,
                0,
                None,
                "no motor in the file: it holds only comments or blank lines".into(),
                "",
                Some(HEADER_HELP.into()),
            ));
        };
        let Some((last_line, last_tok)) = last_point else {
            return Err(self.error(
                EngErrorKind::NoPoints,
                header_line,
                Some((h[0].start, h[0].text.len(), h[0].column)),
                format!(
                    "motor `{}` has no thrust points after its header",
                    h[0].text
                ),
                "header of a motor without data",
                Some("add `time_s thrust_n` lines, ending with zero thrust".into()),
            ));
        };
        if *thrust_n.last().unwrap_or(&0.0) != 0.0 {
            return Err(self.tok_error(
                EngErrorKind::NotEndingAtZero,
                last_line,
                last_tok,
                format!(
                    "the thrust curve ends at {} N, not at zero (RASP requires a final \
                     zero-thrust point)",
                    thrust_n.last().unwrap_or(&0.0)
                ),
                "last point",
                Some("add a final point with zero thrust at the burnout time".into()),
            ));
        }

        let [diameter_mm, length_mm, propellant_mass_kg, total_mass_kg] = header_values;
        if t_s[0] > 0.0 {
            t_s.insert(0, 0.0);
            thrust_n.insert(0, 0.0);
        }
        let total_impulse_n_s = trapezoid(&t_s, &thrust_n);
        if total_impulse_n_s <= 0.0 {
            return Err(self.error(
                EngErrorKind::ZeroImpulse,
                header_line,
                Some((h[0].start, h[0].text.len(), h[0].column)),
                format!("motor `{}` has zero total impulse", h[0].text),
                "this motor",
                Some("at least one point must have a positive thrust".into()),
            ));
        }
        if extra_motors > 0 {
            warnings.push(format!(
                "the file holds more than one motor; the first, `{}`, is used",
                h[0].text
            ));
        }
        let manufacturer = h[6..].iter().map(|t| t.text).collect::<Vec<_>>().join(" ");
        Ok(EngMotor {
            name: h[0].text.to_string(),
            diameter_m: diameter_mm * 1e-3,
            length_m: length_mm * 1e-3,
            delays: h[3].text.to_string(),
            propellant_mass_kg,
            total_mass_kg,
            manufacturer,
            t_s,
            thrust_n,
            total_impulse_n_s,
            warnings,
        })
    }
}

/// Split a line into whitespace-separated tokens with byte positions and columns.
fn tokenize(content: &str, line_start: usize) -> Vec<Token<'_>> {
    let mut out = Vec::new();
    let mut start: Option<(usize, usize)> = None; // (byte, column)
    let mut column = 0usize;
    for (b, c) in content.char_indices() {
        column += 1;
        if c.is_whitespace() {
            if let Some((s, col)) = start.take() {
                out.push(Token {
                    text: &content[s..b],
                    start: line_start + s,
                    column: col,
                });
            }
        } else if start.is_none() {
            start = Some((b, column));
        }
    }
    if let Some((s, col)) = start {
        out.push(Token {
            text: &content[s..],
            start: line_start + s,
            column: col,
        });
    }
    out
}

/// ∫ y dx by the trapezoid rule.
fn trapezoid(x: &[f64], y: &[f64]) -> f64 {
    x.windows(2)
        .zip(y.windows(2))
        .map(|(x, y)| 0.5 * (y[0] + y[1]) * (x[1] - x[0]))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> Result<EngMotor, EngError> {
        parse_eng(s, Path::new("test.eng"))
    }

    #[test]
    fn minimal_motor() {
        let m =
            parse("; a comment\nA8 18 70 3-5 0.0033 0.0163 Estes\n0.1 10\n0.5 5 ; inline\n1.0 0\n")
                .unwrap();
        assert_eq!(m.name, "A8");
        assert_eq!(m.delays, "3-5");
        assert_eq!(m.manufacturer, "Estes");
        assert!((m.diameter_m - 0.018).abs() < 1e-15);
        assert!((m.length_m - 0.070).abs() < 1e-15);
        assert_eq!(m.t_s, vec![0.0, 0.1, 0.5, 1.0]);
        assert_eq!(m.thrust_n, vec![0.0, 10.0, 5.0, 0.0]);
        // 0.5·10·0.1 + 0.5·15·0.4 + 0.5·5·0.5 = 0.5 + 3 + 1.25
        assert!((m.total_impulse_n_s - 4.75).abs() < 1e-12);
        assert_eq!(m.max_thrust(), (0.1, 10.0));
        assert!(m.warnings.is_empty());
    }

    #[test]
    fn a_byte_order_mark_does_not_break_the_header() {
        let m = parse("\u{feff}X 10 10 P 0.1 0.2 M\n0 5\n1 0\n").unwrap();
        assert_eq!(m.name, "X");
        assert_eq!(m.thrust_n, vec![5.0, 0.0]);
    }

    #[test]
    fn starting_at_zero_time_is_kept() {
        let m = parse("X 10 10 P 0.1 0.2 M\n0 5\n1 0\n").unwrap();
        assert_eq!(m.t_s, vec![0.0, 1.0]);
        assert_eq!(m.delays, "P");
        assert!((m.total_impulse_n_s - 2.5).abs() < 1e-12);
    }

    #[test]
    fn errors_carry_line_and_column() {
        let e = parse("X 10 10 P 0.1 0.2 M\n0.1 5\n0.1 4\n0.2 0\n").unwrap_err();
        assert_eq!(e.kind(), EngErrorKind::NonIncreasingTime);
        assert_eq!((e.line(), e.column()), (3, 1));
        assert!(e.to_string().starts_with("test.eng:3:1:"), "{e}");

        let e = parse("X 10 10 P 0.1 0.2 M\n0.1 5\n  0.2   -4\n0.3 0\n").unwrap_err();
        assert_eq!(e.kind(), EngErrorKind::NegativeThrust);
        assert_eq!((e.line(), e.column()), (3, 9));

        let e = parse("0.1 5\n0.2 0\n").unwrap_err();
        assert_eq!(e.kind(), EngErrorKind::MissingHeader);
        assert_eq!(e.line(), 1);

        let e = parse("X 10 10 P 0.1 0.2 M\n0.1 5\n0.2 1\n").unwrap_err();
        assert_eq!(e.kind(), EngErrorKind::NotEndingAtZero);
        assert_eq!((e.line(), e.column()), (3, 5));

        let e = parse("X 10 10 P 0.1 0.2 M\n0.1 five\n0.2 0\n").unwrap_err();
        assert_eq!(e.kind(), EngErrorKind::BadPoint);
        assert_eq!((e.line(), e.column()), (2, 5));

        let e = parse("X 10 10 P 0.1 0.2 M\n0.1 5 7\n0.2 0\n").unwrap_err();
        assert_eq!(e.kind(), EngErrorKind::BadPoint);
        assert_eq!((e.line(), e.column()), (2, 7));

        let e = parse("X 10 ten P 0.1 0.2 M\n0.1 5\n0.2 0\n").unwrap_err();
        assert_eq!(e.kind(), EngErrorKind::BadHeader);
        assert_eq!((e.line(), e.column()), (1, 6));

        let e = parse("X 10 10 P 0.3 0.2 M\n0.1 5\n0.2 0\n").unwrap_err();
        assert_eq!(e.kind(), EngErrorKind::BadHeader);

        let e = parse("X 10 10 P 0.1 0.2 M\n0.1 0\n0.2 0\n").unwrap_err();
        assert_eq!(e.kind(), EngErrorKind::ZeroImpulse);

        let e = parse("X 10 10 P 0.1 0.2 M\n").unwrap_err();
        assert_eq!(e.kind(), EngErrorKind::NoPoints);

        let e = parse("; only a comment\n\n").unwrap_err();
        assert_eq!(e.kind(), EngErrorKind::MissingHeader);

        let e = parse("X 10 10 P 0.1 0.2 M\n-0.1 5\n0.2 0\n").unwrap_err();
        assert_eq!(e.kind(), EngErrorKind::NegativeTime);

        let e = parse("X 10 10 P 0.1 0.2 M\n0.1 inf\n0.2 0\n").unwrap_err();
        assert_eq!(e.kind(), EngErrorKind::BadPoint);
    }

    #[test]
    fn second_motor_is_ignored_with_a_warning() {
        let m = parse("A 10 10 P 0.1 0.2 M\n0.1 5\n0.2 0\nB 10 10 P 0.1 0.2 M\n0.1 9\n0.3 0\n")
            .unwrap();
        assert_eq!(m.name, "A");
        assert_eq!(m.t_s.len(), 3);
        assert_eq!(m.warnings.len(), 1);
    }

    #[test]
    fn crlf_and_no_final_newline() {
        let m = parse("X 10 10 P 0.1 0.2 M\r\n0.1 5\r\n0.2 0").unwrap();
        assert_eq!(m.t_s, vec![0.0, 0.1, 0.2]);
    }
}
