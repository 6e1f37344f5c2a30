//! One renderer for every command's typed report: the tables for people are generated from
//! the same serialised fields as the JSON and the CSV, so the three cannot drift apart.
//!
//! * A report is a `#[derive(Serialize)]` struct built by the analysis layer, SI inside with
//!   unit-suffixed field names (`airspeed_m_s`, `bank_deg`).
//! * JSON is [`super::output::to_json`] of the report (envelope: `schema_version`, `command`).
//! * The summary table walks the report's serialised scalar fields in order; [`Render::fields`]
//!   gives each one a label and a [`Kind`], which decides the display unit (`--units
//!   si|imperial|pilot`) and the precision ([`format()`]). Lists of strings become bullet lists.
//!   Arrays of rows (sweeps) are rendered by [`Render::extra_tables`] with [`Column`]s.
//! * CSV rows are row structs serialised by `csv::Writer::serialize` into an
//!   [`super::output::AtomicFile`] ([`write_csv_rows`]); the one-row summary CSV
//!   (`--format csv`) is the same scalar fields as the summary table, at full precision.
//!
//! `--units` changes the tables only; JSON and CSV are always SI.

use super::table::Table;
use crate::physics::atmosphere::{us1976, GAMMA, P0_PA, RHO0_KG_M3};
use crate::units::{FT_M, HP_W, KT_M_S, LBF_N, LB_KG, SLUG_KG};
use serde::Serialize;
use serde_json::Value;
use std::path::Path;

/// Display units of the tables for people.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Units {
    /// SI (m, m/s, kg, N, Pa, K); angles in degrees.
    #[default]
    Si,
    /// ft, kt, lb, lbf, ft/min, lbf/ft², °R, statute miles.
    Imperial,
    /// kt, ft, ft/min, nm, lb; calibrated and equivalent airspeed (KCAS, KEAS) beside KTAS.
    Pilot,
}

/// How the tables for people are drawn: display units, and `wide` for every column and
/// every row of the sweeps (by default a sweep shows about a dozen rows and the columns that
/// fit 120 characters; JSON and `-o` always carry everything).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct View {
    pub units: Units,
    pub wide: bool,
}

impl View {
    /// The default view in `units`.
    pub fn units(units: Units) -> View {
        View { units, wide: false }
    }
    /// The step between the sweep rows shown out of `n` (1 when wide).
    pub fn every(&self, n: usize) -> usize {
        if self.wide {
            1
        } else {
            (n / SHOWN_ROWS).max(1)
        }
    }
}

/// Most sweep rows shown by default.
pub const SHOWN_ROWS: usize = 12;

/// What a number measures: decides its display unit in each [`Units`] system and its
/// precision. SI value in, display value out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A count (steps, rows, iterations): an integer.
    Count,
    /// A dimensionless ratio or coefficient (CL, L/D, Mach, σ, throttle 0…1).
    Ratio,
    /// A percentage (of the MAC, a difference).
    Percent,
    /// A load factor, g.
    LoadFactor,
    /// A length or altitude, m.
    Length,
    /// A distance flown, m (km, statute mi, nm).
    Distance,
    /// An airspeed (true), m/s; pilot units add KEAS and KCAS in summaries.
    Airspeed,
    /// Another speed (speed of sound, specific excess power as a speed), m/s.
    Speed,
    /// A vertical speed, m/s (ft/min outside SI).
    VerticalSpeed,
    /// A mass, kg.
    Mass,
    /// A force, N.
    Force,
    /// A power, W.
    Power,
    /// A pressure, Pa.
    Pressure,
    /// A temperature, K.
    Temperature,
    /// A temperature difference, K.
    TemperatureDifference,
    /// A density, kg/m³.
    Density,
    /// A time, s.
    Time,
    /// An angle, deg (already degrees in the report: `_deg` keys).
    AngleDeg,
    /// An angular rate, deg/s (already deg/s in the report: `_deg_s` keys).
    AngularRateDeg,
    /// A mass flow, kg/s.
    MassFlow,
    /// Specific range, m/kg.
    SpecificRange,
    /// Dynamic viscosity, Pa·s.
    DynamicViscosity,
    /// Kinematic viscosity, m²/s.
    KinematicViscosity,
    /// A solver residual: 4 significant digits.
    Residual,
}

/// A display unit: label and the SI value of one display unit (`display = si / factor`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplayUnit {
    pub label: &'static str,
    pub factor: f64,
}

const fn du(label: &'static str, factor: f64) -> DisplayUnit {
    DisplayUnit { label, factor }
}

/// Statute mile, m (exact: 5280 ft).
const MI_M: f64 = 5280.0 * FT_M;
/// Nautical mile, m (exact).
const NM_M: f64 = 1852.0;
/// Foot per minute, m/s.
const FPM_M_S: f64 = FT_M / 60.0;

impl Kind {
    /// Significant digits of this kind in a table (0: an integer). The models behind the
    /// numbers are not better than about 1e-6 relative, so six digits show everything they
    /// know; residuals only need their size.
    pub fn significant_digits(self) -> usize {
        match self {
            Kind::Count => 0,
            Kind::Residual => 4,
            _ => 6,
        }
    }

    /// The display unit in `units`. Temperatures in imperial units are °R (a factor, no
    /// offset), so every conversion is a division.
    pub fn unit(self, units: Units) -> DisplayUnit {
        use Units::{Imperial, Pilot, Si};
        let lbf_ft2 = LBF_N / (FT_M * FT_M);
        match (self, units) {
            (Kind::Count | Kind::Ratio | Kind::Residual, _) => du("", 1.0),
            (Kind::Percent, _) => du("%", 1.0),
            (Kind::LoadFactor, _) => du("g", 1.0),
            (Kind::AngleDeg, _) => du("deg", 1.0),
            (Kind::AngularRateDeg, _) => du("deg/s", 1.0),
            (Kind::Time, _) => du("s", 1.0),
            (Kind::Length, Si) => du("m", 1.0),
            (Kind::Length, _) => du("ft", FT_M),
            (Kind::Distance, Si) => du("km", 1000.0),
            (Kind::Distance, Imperial) => du("mi", MI_M),
            (Kind::Distance, Pilot) => du("nm", NM_M),
            (Kind::Airspeed, Si) => du("m/s", 1.0),
            (Kind::Airspeed, Imperial) => du("kt", KT_M_S),
            (Kind::Airspeed, Pilot) => du("KTAS", KT_M_S),
            (Kind::Speed, Si) => du("m/s", 1.0),
            (Kind::Speed, _) => du("kt", KT_M_S),
            (Kind::VerticalSpeed, Si) => du("m/s", 1.0),
            (Kind::VerticalSpeed, _) => du("ft/min", FPM_M_S),
            (Kind::Mass, Si) => du("kg", 1.0),
            (Kind::Mass, _) => du("lb", LB_KG),
            (Kind::Force, Si) => du("N", 1.0),
            (Kind::Force, _) => du("lbf", LBF_N),
            (Kind::Power, Si) => du("W", 1.0),
            (Kind::Power, _) => du("hp", HP_W),
            (Kind::Pressure, Si) => du("Pa", 1.0),
            (Kind::Pressure, _) => du("lbf/ft²", lbf_ft2),
            (Kind::Temperature | Kind::TemperatureDifference, Si) => du("K", 1.0),
            (Kind::Temperature | Kind::TemperatureDifference, _) => du("°R", 1.0 / 1.8),
            (Kind::Density, Si) => du("kg/m³", 1.0),
            (Kind::Density, _) => du("slug/ft³", SLUG_KG / (FT_M * FT_M * FT_M)),
            (Kind::MassFlow, Si) => du("kg/s", 1.0),
            (Kind::MassFlow, _) => du("lb/h", LB_KG / 3600.0),
            (Kind::SpecificRange, Si) => du("m/kg", 1.0),
            (Kind::SpecificRange, Imperial) => du("mi/lb", MI_M / LB_KG),
            (Kind::SpecificRange, Pilot) => du("nm/lb", NM_M / LB_KG),
            (Kind::DynamicViscosity, Si) => du("Pa·s", 1.0),
            (Kind::DynamicViscosity, _) => du("lbf·s/ft²", lbf_ft2),
            (Kind::KinematicViscosity, Si) => du("m²/s", 1.0),
            (Kind::KinematicViscosity, _) => du("ft²/s", FT_M * FT_M),
        }
    }

    /// The kind a unit-suffixed key implies (`_m_s` airspeed, `_m` length, `_deg` angle …);
    /// `None` for a key without a unit suffix. Used for a field without a [`Field`] entry.
    pub fn from_key(key: &str) -> Option<Kind> {
        const SUFFIXES: [(&str, Kind); 16] = [
            ("_deg_s", Kind::AngularRateDeg),
            ("_kg_m3", Kind::Density),
            ("_m2_s", Kind::KinematicViscosity),
            ("_pa_s", Kind::DynamicViscosity),
            ("_kg_s", Kind::MassFlow),
            ("_m_kg", Kind::SpecificRange),
            ("_m_s", Kind::Airspeed),
            ("_deg", Kind::AngleDeg),
            ("_kg", Kind::Mass),
            ("_pa", Kind::Pressure),
            ("_k", Kind::Temperature),
            ("_n", Kind::Force),
            ("_w", Kind::Power),
            ("_s", Kind::Time),
            ("_m", Kind::Length),
            ("_percent", Kind::Percent),
        ];
        SUFFIXES
            .iter()
            .find(|(s, _)| key.ends_with(s))
            .map(|&(_, k)| k)
    }
}

/// The precision rule of every table: `sig` significant digits with trailing zeros dropped
/// (`60` not `60.0000`), an integer when `sig` is 0 (counts), exactly `0` for zero (never
/// `0.000e0`), exponent form (`3.79021e-5`) below 1e-4 and from 1e9 on, `—` for a value that
/// does not exist (NaN or ±∞: never printed as an answer).
pub fn number(v: f64, sig: usize) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    if sig == 0 {
        return format!("{v:.0}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-4..9).contains(&mag) {
        let s = format!("{:.*e}", sig - 1, v);
        let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
        return format!("{}e{exp}", strip_zeros(mantissa));
    }
    let decimals = (sig as i32 - 1 - mag).max(0) as usize;
    let s = format!("{v:.decimals$}");
    // Rounding may carry into a new digit (9.999995 → 10.00000): still `sig` digits.
    strip_zeros(&s).to_string()
}

fn strip_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// A table cell: the SI value `v` of `kind` in `units`, by the precision rule.
pub fn format(v: f64, kind: Kind, units: Units) -> String {
    number(v / kind.unit(units).factor, kind.significant_digits())
}

/// Air data for the pilot's KEAS and KCAS beside a true airspeed.
#[derive(Clone, Copy, Debug)]
pub struct AirData {
    pub altitude_m: f64,
    pub temperature_offset_k: f64,
}

impl AirData {
    /// (EAS, CAS) in m/s of the true airspeed `tas`: EAS = V √σ; CAS from the impact
    /// pressure q_c = p[(1 + (γ−1)/2 M²)^(γ/(γ−1)) − 1] (subsonic), inverted at sea level:
    /// V_c = a0 √(2/(γ−1) [(q_c/p0 + 1)^((γ−1)/γ) − 1]) (Anderson, *Introduction to
    /// Flight*, 8th ed., §3.12). `None` outside the atmosphere or above Mach 1.
    pub fn eas_cas_m_s(&self, tas: f64) -> Option<(f64, f64)> {
        let air = us1976(self.altitude_m, self.temperature_offset_k).ok()?;
        let eas = tas * (air.density_kg_m3 / RHO0_KG_M3).sqrt();
        let mach = tas / air.speed_of_sound_m_s;
        if !(mach.is_finite() && mach < 1.0) {
            return None;
        }
        let e = GAMMA / (GAMMA - 1.0);
        let qc = air.pressure_pa * ((1.0 + 0.5 * (GAMMA - 1.0) * mach * mach).powf(e) - 1.0);
        let a0 = us1976(0.0, 0.0).ok()?.speed_of_sound_m_s;
        let cas = a0 * (2.0 / (GAMMA - 1.0) * ((qc / P0_PA + 1.0).powf(1.0 / e) - 1.0)).sqrt();
        Some((eas, cas))
    }
}

/// Label and kind of one scalar field of a report's summary.
#[derive(Clone, Copy, Debug)]
pub struct Field {
    pub key: &'static str,
    pub label: &'static str,
    pub kind: Kind,
}

/// Shorthand for a [`Field`] table entry.
pub const fn field(key: &'static str, label: &'static str, kind: Kind) -> Field {
    Field { key, label, kind }
}

/// Labels of the fields many reports share (the echoed inputs); a report's own
/// [`Render::fields`] entry for the same key wins.
pub const COMMON_FIELDS: [Field; 7] = [
    field("vehicle", "vehicle", Kind::Ratio),
    field("vehicle_file", "vehicle file", Kind::Ratio),
    field("drag_model", "drag model", Kind::Ratio),
    field("engine", "engine", Kind::Ratio),
    field("mass_kg", "mass", Kind::Mass),
    field(
        "temperature_offset_k",
        "ISA temperature offset",
        Kind::TemperatureDifference,
    ),
    field("altitude_m", "altitude (geopotential)", Kind::Length),
];

/// A column of a sweep table: header label and kind (the unit is appended).
#[derive(Clone, Copy, Debug)]
pub struct Column {
    pub label: &'static str,
    pub kind: Kind,
}

/// Shorthand for a [`Column`].
pub const fn column(label: &'static str, kind: Kind) -> Column {
    Column { label, kind }
}

impl Column {
    /// Header with its unit: `airspeed (m/s)`, `n sustained (g)`; a ratio has none.
    pub fn header(&self, units: Units) -> String {
        match self.kind.unit(units).label {
            "" => self.label.to_string(),
            u => format!("{} ({u})", self.label),
        }
    }
}

/// A table with one column per [`Column`], headers carrying their units.
pub fn sweep_table(title: impl Into<String>, columns: &[Column], units: Units) -> Table {
    Table::new(columns.iter().map(|c| c.header(units))).with_title(title)
}

/// A sweep row: each SI value formatted by its column's kind (`None`: `—`).
pub fn sweep_row(columns: &[Column], values: &[Option<f64>], units: Units) -> Vec<String> {
    columns
        .iter()
        .zip(values)
        .map(|(c, v)| format(v.unwrap_or(f64::NAN), c.kind, units))
        .collect()
}

/// A sweep table of `rows` in `view`: the columns whose flag is set (all when wide), every
/// [`View::every`]-th row. `values` gives a row's SI values, one per column.
pub fn sweep<T>(
    title: impl Into<String>,
    columns: &[(Column, bool)],
    rows: &[T],
    values: impl Fn(&T) -> Vec<Option<f64>>,
    view: View,
) -> Table {
    sweep_every(title, columns, rows, values, view, view.every(rows.len()))
}

/// [`sweep`] showing every `every`-th row.
pub fn sweep_every<T>(
    title: impl Into<String>,
    columns: &[(Column, bool)],
    rows: &[T],
    values: impl Fn(&T) -> Vec<Option<f64>>,
    view: View,
    every: usize,
) -> Table {
    let keep: Vec<usize> = (0..columns.len())
        .filter(|&i| view.wide || columns[i].1)
        .collect();
    let cols: Vec<Column> = keep.iter().map(|&i| columns[i].0).collect();
    let mut t = sweep_table(title, &cols, view.units);
    for r in rows.iter().step_by(every.max(1)) {
        let v = values(r);
        let v: Vec<Option<f64>> = keep.iter().map(|&i| v.get(i).copied().flatten()).collect();
        t.push(sweep_row(&cols, &v, view.units));
    }
    t
}

/// A command's typed report, rendered for people from its serialised fields.
pub trait Render: Serialize {
    /// The command (the JSON envelope's `command`).
    const COMMAND: &'static str;
    /// Title of the summary table.
    fn title(&self) -> String;
    /// Labels and kinds of the scalar fields (a field missing here is shown under its key,
    /// its kind taken from its unit suffix).
    fn fields(&self) -> &'static [Field];
    /// Air data for KEAS/KCAS beside airspeeds in pilot units.
    fn air(&self) -> Option<AirData> {
        None
    }
    /// Tables after the summary (sweeps, envelopes).
    fn extra_tables(&self, _view: View) -> Vec<Table> {
        Vec::new()
    }
    /// Every table for people: the summary, its lists, then [`Render::extra_tables`].
    fn tables(&self, view: View) -> Vec<Table> {
        let mut out = summary_tables(self, view.units);
        out.extend(self.extra_tables(view));
        out
    }
    /// The tables as text, separated by blank lines.
    fn render_text(&self, view: View) -> String {
        self.tables(view)
            .iter()
            .map(Table::render)
            .collect::<Vec<_>>()
            .join("\n")
    }
}

/// The report's top-level fields, serialised (an object; anything else yields no fields).
fn object<R: Serialize + ?Sized>(report: &R) -> serde_json::Map<String, Value> {
    match serde_json::to_value(report) {
        Ok(Value::Object(m)) => m,
        _ => serde_json::Map::new(),
    }
}

/// The summary table (quantity, value, unit) of the report's scalar fields, then one bullet
/// list per list of strings (`Assumptions:`). Arrays of objects and nested objects are left
/// to [`Render::extra_tables`]. `version` is not repeated for people.
pub fn summary_tables<R: Render + ?Sized>(report: &R, units: Units) -> Vec<Table> {
    let fields = report.fields();
    let mut t = Table::new(["quantity", "value", "unit"]).with_title(report.title());
    let mut lists = Vec::new();
    for (key, v) in object(report) {
        if key == "version" {
            continue;
        }
        let spec = fields
            .iter()
            .chain(COMMON_FIELDS.iter())
            .find(|f| f.key == key);
        let label = spec.map_or(key.as_str(), |f| f.label).to_string();
        match &v {
            Value::Number(n) => {
                let x = n.as_f64().unwrap_or(f64::NAN);
                let kind = spec
                    .map(|f| f.kind)
                    .or_else(|| Kind::from_key(&key))
                    .unwrap_or(Kind::Ratio);
                let kind = if (n.is_u64() || n.is_i64()) && spec.is_none() {
                    Kind::Count
                } else {
                    kind
                };
                push_quantity(&mut t, &label, x, kind, units, report.air());
            }
            Value::Null => t.push([label, "—".into(), String::new()]),
            Value::String(s) => t.push([label, s.clone(), String::new()]),
            Value::Bool(b) => t.push([label, if *b { "yes" } else { "no" }.into(), String::new()]),
            Value::Array(items) if items.iter().all(Value::is_string) => {
                let mut l =
                    Table::new(Vec::<String>::new()).with_title(format!("{}:", capitalise(&label)));
                for it in items {
                    l.push([format!("  - {}", it.as_str().unwrap_or_default())]);
                }
                lists.push(l);
            }
            _ => {}
        }
    }
    let mut out = vec![t];
    out.extend(lists);
    out
}

fn push_quantity(
    t: &mut Table,
    label: &str,
    x: f64,
    kind: Kind,
    units: Units,
    air: Option<AirData>,
) {
    t.push([
        label.to_string(),
        format(x, kind, units),
        kind.unit(units).label.to_string(),
    ]);
    if kind == Kind::Airspeed && units == Units::Pilot {
        if let Some((eas, cas)) = air.and_then(|a| a.eas_cas_m_s(x)) {
            t.push([
                format!("{label}, equivalent"),
                number(eas / KT_M_S, 6),
                "KEAS".into(),
            ]);
            t.push([
                format!("{label}, calibrated"),
                number(cas / KT_M_S, 6),
                "KCAS".into(),
            ]);
        }
    }
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}

/// Every number of the report, one row per JSON path (`condition.mass_kg`,
/// `control_margins[1].margin_deg`), SI as in the JSON, by the precision rule with the kind
/// its key implies: the `--wide` detail of a report whose tables show a selection.
pub fn detail_table<R: Serialize + ?Sized>(report: &R) -> Table {
    fn walk(v: &Value, path: String, t: &mut Table) {
        match v {
            Value::Number(n) => {
                let x = n.as_f64().unwrap_or(f64::NAN);
                let key = path.rsplit('.').next().unwrap_or(&path);
                let kind = if n.is_u64() || n.is_i64() {
                    Kind::Count
                } else {
                    Kind::from_key(key).unwrap_or(Kind::Ratio)
                };
                t.push([path.clone(), format(x, kind, Units::Si)]);
            }
            Value::Array(a) => a
                .iter()
                .enumerate()
                .for_each(|(i, x)| walk(x, format!("{path}[{i}]"), t)),
            Value::Object(m) => m.iter().for_each(|(k, x)| {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                walk(x, p, t)
            }),
            _ => {}
        }
    }
    let mut t =
        Table::new(["JSON key", "value (SI)"]).with_title("\nEvery number (as in the JSON)");
    if let Ok(v) = serde_json::to_value(report) {
        walk(&v, String::new(), &mut t);
    }
    t
}

/// The one-row summary CSV (`--format csv`): the report's scalar fields (lists and arrays
/// of rows left out), SI, full precision (shortest round-trip form), an empty
/// cell for a value that does not exist.
pub fn summary_csv<R: Serialize + ?Sized>(report: &R) -> Result<String, csv::Error> {
    let mut head = Vec::new();
    let mut row = Vec::new();
    for (key, v) in object(report) {
        let cell = match &v {
            Value::Number(n) => n.to_string(),
            Value::Null => String::new(),
            Value::String(s) => s.clone(),
            Value::Bool(b) => b.to_string(),
            _ => continue,
        };
        head.push(key);
        row.push(cell);
    }
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&head)?;
    w.write_record(&row)?;
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Write `rows` as CSV (a header row of the row type's unit-suffixed field names, SI, full
/// precision) to `path`, atomically: `csv::Writer::serialize` into an
/// [`super::output::AtomicFile`] renamed over `path` only when every row is written.
pub fn write_csv_rows<T: Serialize>(
    path: &Path,
    rows: impl IntoIterator<Item = T>,
) -> Result<(), csv::Error> {
    let file = super::output::AtomicFile::create(path)?;
    let mut w = csv::Writer::from_writer(file);
    for r in rows {
        w.serialize(r)?;
    }
    let file = w.into_inner().map_err(|e| e.into_error())?;
    file.commit()?;
    Ok(())
}

/// `rows` as CSV text (header row from the row type's field names), for stdout.
pub fn csv_string<T: Serialize>(rows: impl IntoIterator<Item = T>) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// `serde(serialize_with)` for an `f64` that is NaN when it does not exist: `null` in JSON,
/// an empty CSV cell.
pub fn nan_as_none<S: serde::Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.is_finite() {
        s.serialize_f64(*v)
    } else {
        s.serialize_none()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precision_rule() {
        assert_eq!(number(60.0, 6), "60");
        assert_eq!(number(3000.0, 6), "3000");
        assert_eq!(number(0.741014, 6), "0.741014");
        assert_eq!(number(10723.2249, 6), "10723.2");
        assert_eq!(number(3.790214e-5, 6), "3.79021e-5");
        assert_eq!(number(1.158e-14, 4), "1.158e-14");
        assert_eq!(number(2.0e-14, 4), "2e-14");
        assert_eq!(number(0.0, 4), "0");
        assert_eq!(number(-0.0, 6), "0");
        assert_eq!(number(64.0, 0), "64");
        assert_eq!(number(3223257.4, 6), "3223257");
        assert_eq!(number(9.9999996, 6), "10");
        assert_eq!(number(f64::NAN, 6), "—");
        assert_eq!(number(f64::INFINITY, 0), "—");
    }

    #[test]
    fn display_units() {
        // 100 kt = 51.444… m/s; 1000 ft = 304.8 m; 600 ft/min = 3.048 m/s; 1 nm = 1852 m.
        assert_eq!(format(100.0 * KT_M_S, Kind::Airspeed, Units::Pilot), "100");
        assert_eq!(format(304.8, Kind::Length, Units::Imperial), "1000");
        assert_eq!(format(3.048, Kind::VerticalSpeed, Units::Pilot), "600");
        assert_eq!(format(1852.0, Kind::Distance, Units::Pilot), "1");
        assert_eq!(format(1852.0, Kind::Distance, Units::Si), "1.852");
        assert_eq!(format(288.15, Kind::Temperature, Units::Imperial), "518.67");
        assert_eq!(
            Kind::from_key("turn_rate_deg_s"),
            Some(Kind::AngularRateDeg)
        );
        assert_eq!(Kind::from_key("airspeed_m_s"), Some(Kind::Airspeed));
        assert_eq!(Kind::from_key("radius_m"), Some(Kind::Length));
        assert_eq!(Kind::from_key("cl"), None);
    }

    /// At sea level in the standard day CAS = TAS (same p and a in both directions of the
    /// impact-pressure formula) and EAS = TAS·√σ0 with σ0 = ρ(0)/1.225 equal to 1 within the
    /// 1e-6 of US1976's five-digit 1.2250 kg/m³ (hence 1e-4 m/s). At 10 000 ft, 200 KTAS is
    /// 200·√0.73848 = 171.9 KEAS (σ = 0.73848 at 3048 m, US1976 table) and about 172.6 KCAS:
    /// CAS above EAS by the compressibility correction, ≈ 0.7 kt at M 0.31 (Anderson §3.12).
    /// Tolerance 0.1 kt on KEAS: σ is quoted to five digits.
    #[test]
    fn keas_and_kcas() {
        let sl = AirData {
            altitude_m: 0.0,
            temperature_offset_k: 0.0,
        };
        let (e, c) = sl.eas_cas_m_s(60.0).unwrap();
        assert!(
            (e - 60.0).abs() < 1e-4 && (c - 60.0).abs() < 1e-9,
            "{e} {c}"
        );
        let hi = AirData {
            altitude_m: 3048.0,
            temperature_offset_k: 0.0,
        };
        let (e, c) = hi.eas_cas_m_s(200.0 * KT_M_S).unwrap();
        let (e, c) = (e / KT_M_S, c / KT_M_S);
        assert!((e - 200.0 * 0.73848f64.sqrt()).abs() < 0.1, "{e}");
        assert!(c > e && c - e < 1.5, "{c} {e}");
        assert!(hi.eas_cas_m_s(400.0).is_none());
    }

    #[derive(Serialize)]
    struct Demo {
        version: &'static str,
        airspeed_m_s: f64,
        steps: usize,
        #[serde(serialize_with = "nan_as_none")]
        ceiling_m: f64,
        ok: bool,
        assumptions: Vec<String>,
    }

    impl Render for Demo {
        const COMMAND: &'static str = "demo";
        fn title(&self) -> String {
            "demo".into()
        }
        fn fields(&self) -> &'static [Field] {
            const F: [Field; 1] = [field("airspeed_m_s", "airspeed (true)", Kind::Airspeed)];
            &F
        }
        fn air(&self) -> Option<AirData> {
            Some(AirData {
                altitude_m: 0.0,
                temperature_offset_k: 0.0,
            })
        }
    }

    #[test]
    fn summary_from_fields() {
        let d = Demo {
            version: "x",
            airspeed_m_s: 60.0,
            steps: 64,
            ceiling_m: f64::NAN,
            ok: true,
            assumptions: vec!["still air".into()],
        };
        let text = d.render_text(View::units(Units::Si));
        assert!(text.contains("airspeed (true)     60   m/s"), "{text}");
        assert!(text.contains("steps               64"), "{text}");
        assert!(text.contains("ceiling_m            —"), "{text}");
        assert!(text.contains("\nAssumptions:\n  - still air\n"), "{text}");
        assert!(!text.contains("version"));
        let pilot = d.render_text(View::units(Units::Pilot));
        assert!(pilot.contains("KTAS") && pilot.contains("KEAS") && pilot.contains("KCAS"));
        let csv = summary_csv(&d).unwrap();
        assert_eq!(
            csv,
            "version,airspeed_m_s,steps,ceiling_m,ok\nx,60.0,64,,true\n"
        );
    }

    #[test]
    fn csv_rows_written_atomically() {
        #[derive(Serialize)]
        struct Row {
            t_s: f64,
            alt_m: f64,
        }
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.csv");
        write_csv_rows(
            &p,
            [
                Row {
                    t_s: 0.0,
                    alt_m: 1.5,
                },
                Row {
                    t_s: 1.0,
                    alt_m: 2.0,
                },
            ],
        )
        .unwrap();
        assert_eq!(
            std::fs::read_to_string(&p).unwrap(),
            "t_s,alt_m\n0.0,1.5\n1.0,2.0\n"
        );
    }
}
