//! The stability- and control-derivative table of an aerodynamic model at one point, by
//! central finite differences of the full model (`AeroModel::forces`), in stability and
//! body axes; the neutral point, the span efficiency and the spanwise load of a lattice.
//!
//! Non-dimensional rates (Etkin & Reid, *Dynamics of Flight*, 3rd ed., §4.3):
//! p̂ = pb/2V, q̂ = qc̄/2V, r̂ = rb/2V, α̇̂ = α̇c̄/2V; in the stability table the rates are about
//! the stability axes (p_s, q, r_s) and the moments too, exactly as the `derivatives` model
//! reads them back (vehicle-format.md), so that an exported file reproduces the model.
//! Steps: 0.5° in α and β, 0.005 in the rates, 1° in the controls (the lattice is linear in
//! all of them below stall, so the step only matters where a polar's limit acts).

use crate::model::polar::OutOfRange;
use crate::model::Aircraft;
use crate::physics::aero::vlm::StripLoad;
use crate::physics::aero::{lift_drag_side_n, AeroError, AeroModel, AirState, Controls};
use crate::physics::atmosphere;
use nalgebra::Vector3;
use serde::Serialize;

/// The point the table is taken at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    pub airspeed_m_s: f64,
    pub altitude_m: f64,
    pub temperature_offset_k: f64,
    pub alpha_rad: f64,
    pub beta_rad: f64,
    pub controls: Controls,
}

/// Names of the variables (columns), per rad (rates: per unit of the non-dimensional rate).
pub const VARIABLES: [&str; 10] = [
    "alpha",
    "beta",
    "p_hat",
    "q_hat",
    "r_hat",
    "alphadot_hat",
    "de",
    "da",
    "dr",
    "df",
];

/// One coefficient's derivatives, in the order of `variables`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    pub coefficient: String,
    /// Its value at the point.
    pub value: f64,
    pub derivatives_per_rad: Vec<f64>,
}

/// A derivative table in one set of axes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table {
    /// "stability" or "body".
    pub axes: String,
    pub variables: Vec<String>,
    pub rows: Vec<Row>,
}

impl Table {
    /// d(coefficient)/d(variable), per rad.
    pub fn get(&self, coefficient: &str, variable: &str) -> Option<f64> {
        let j = self.variables.iter().position(|v| v == variable)?;
        let r = self.rows.iter().find(|r| r.coefficient == coefficient)?;
        Some(r.derivatives_per_rad[j])
    }
    /// The coefficient's value at the point.
    pub fn value(&self, coefficient: &str) -> Option<f64> {
        self.rows
            .iter()
            .find(|r| r.coefficient == coefficient)
            .map(|r| r.value)
    }
}

/// Where the first wing strip reaches its polar's c_l,max as α rises.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StallOnset {
    pub surface: String,
    /// Geometry y of the strip, m.
    pub y_m: f64,
    pub alpha_deg: f64,
}

/// The whole report of `flightmech derivatives`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DerivativesReport {
    pub vehicle: String,
    /// "vlm", "strip", "derivatives" or "tables".
    pub model: String,
    pub airspeed_m_s: f64,
    pub altitude_m: f64,
    pub mach: f64,
    pub alpha_deg: f64,
    pub beta_deg: f64,
    pub elevator_deg: f64,
    pub aileron_deg: f64,
    pub rudder_deg: f64,
    pub reference_area_m2: f64,
    pub reference_span_m: f64,
    pub reference_chord_m: f64,
    pub cg_x_m: f64,
    pub stability: Table,
    pub body: Table,
    /// x_np = x_cg − (Cm_α/CL_α)·c̄, geometry x, m.
    pub neutral_point_x_m: f64,
    /// Neutral point in % of the main wing's MAC (surfaces models).
    pub neutral_point_pct_mac: Option<f64>,
    /// (x_np − x_cg)/c̄, %.
    pub static_margin_pct: f64,
    /// Lattice: e = CL²/(πA·CDi) with CDi from the Trefftz plane, A = b²/S of [reference].
    pub span_efficiency: Option<f64>,
    pub induced_drag_coefficient_trefftz: Option<f64>,
    pub panels: Option<usize>,
    pub spanwise_load: Vec<StripLoad>,
    pub stall_onset: Option<StallOnset>,
}

/// Force and moment coefficients in the requested axes.
fn coefficients(
    model: &AeroModel,
    air: &AirState,
    c: &Controls,
    stability: bool,
) -> Result<[f64; 6], AeroError> {
    let f = model.forces(air, c, OutOfRange::Clamp)?;
    let q = air.dynamic_pressure_pa();
    let (s, b, cb) = (model.area_m2, model.span_m, model.chord_m);
    let m = f.moment_body_n_m;
    if stability {
        let (l, d, y) = lift_drag_side_n(&f.force_body_n, air);
        let (sa, ca) = air.alpha_rad.sin_cos();
        // Body → stability axes: turn by −α about y.
        let ms = Vector3::new(ca * m.x + sa * m.z, m.y, -sa * m.x + ca * m.z);
        Ok([
            l / (q * s),
            d / (q * s),
            y / (q * s),
            ms.x / (q * s * b),
            ms.y / (q * s * cb),
            ms.z / (q * s * b),
        ])
    } else {
        let fb = f.force_body_n;
        Ok([
            fb.x / (q * s),
            fb.y / (q * s),
            fb.z / (q * s),
            m.x / (q * s * b),
            m.y / (q * s * cb),
            m.z / (q * s * b),
        ])
    }
}

fn table(
    model: &AeroModel,
    air: &AirState,
    c: &Controls,
    stability: bool,
) -> Result<Table, AeroError> {
    let names: [&str; 6] = if stability {
        ["CL", "CD", "CY", "Cl", "Cm", "Cn"]
    } else {
        ["CX", "CY", "CZ", "Cl", "Cm", "Cn"]
    };
    let v = air.airspeed_m_s;
    let (b, cb) = (model.span_m, model.chord_m);
    let base = coefficients(model, air, c, stability)?;
    let (sa, ca) = air.alpha_rad.sin_cos();
    let mut cols = Vec::with_capacity(VARIABLES.len());
    for var in VARIABLES {
        let h = match var {
            "alpha" | "beta" => 0.5f64.to_radians(),
            "de" | "da" | "dr" | "df" => 1f64.to_radians(),
            _ => 0.005,
        };
        let at = |sgn: f64| -> (AirState, Controls) {
            let (mut a, mut k) = (*air, *c);
            let d = sgn * h;
            match var {
                "alpha" => a.alpha_rad += d,
                "beta" => a.beta_rad += d,
                "p_hat" | "r_hat" => {
                    let rate = d * 2.0 * v / b;
                    let (ps, rs) = if var == "p_hat" {
                        (rate, 0.0)
                    } else {
                        (0.0, rate)
                    };
                    if stability {
                        // Stability → body rates.
                        a.p_rad_s += ca * ps - sa * rs;
                        a.r_rad_s += sa * ps + ca * rs;
                    } else {
                        a.p_rad_s += ps;
                        a.r_rad_s += rs;
                    }
                }
                "q_hat" => a.q_rad_s += d * 2.0 * v / cb,
                "alphadot_hat" => a.alpha_dot_rad_s += d * 2.0 * v / cb,
                "de" => k.elevator_rad += d,
                "da" => k.aileron_rad += d,
                "dr" => k.rudder_rad += d,
                _ => k.flap_rad += d,
            }
            (a, k)
        };
        let (ap, kp) = at(1.0);
        let (am, km) = at(-1.0);
        let p = coefficients(model, &ap, &kp, stability)?;
        let m = coefficients(model, &am, &km, stability)?;
        cols.push(
            (0..6)
                .map(|i| (p[i] - m[i]) / (2.0 * h))
                .collect::<Vec<_>>(),
        );
    }
    Ok(Table {
        axes: if stability { "stability" } else { "body" }.into(),
        variables: VARIABLES.iter().map(|s| s.to_string()).collect(),
        rows: (0..6)
            .map(|i| Row {
                coefficient: names[i].into(),
                value: base[i],
                derivatives_per_rad: cols.iter().map(|c| c[i]).collect(),
            })
            .collect(),
    })
}

/// The air state of a point (ISA + ΔT).
pub fn air_state(p: &Point) -> Result<AirState, AeroError> {
    let atm = atmosphere::us1976(p.altitude_m, p.temperature_offset_k)
        .map_err(|e| AeroError::InvalidState(format!("altitude {} m: {e}", p.altitude_m)))?;
    Ok(AirState {
        airspeed_m_s: p.airspeed_m_s,
        alpha_rad: p.alpha_rad,
        beta_rad: p.beta_rad,
        p_rad_s: 0.0,
        q_rad_s: 0.0,
        r_rad_s: 0.0,
        alpha_dot_rad_s: 0.0,
        density_kg_m3: atm.density_kg_m3,
        speed_of_sound_m_s: atm.speed_of_sound_m_s,
        kinematic_viscosity_m2_s: atm.kinematic_viscosity_m2_s,
        altitude_m: p.altitude_m,
    })
}

/// The α (rising from the point's, up to 30°, 0.25° steps then bisection to 0.001°) where the
/// first wing strip's lattice c_l reaches its polar's c_l,max; None if none does.
fn stall_onset(
    model: &AeroModel,
    air: &AirState,
    c: &Controls,
) -> Result<Option<StallOnset>, AeroError> {
    let Some(l) = model.surfaces().and_then(|s| s.lattice()) else {
        return Ok(None);
    };
    let wings: Vec<String> = model
        .surfaces()
        .map(|s| {
            s.summaries()
                .filter(|x| x.role == crate::model::SurfaceRole::Wing)
                .map(|x| x.name.clone())
                .collect()
        })
        .unwrap_or_default();
    let first_stalled = |alpha: f64| -> Result<Option<StripLoad>, AeroError> {
        let mut a = *air;
        a.alpha_rad = alpha;
        let loads = l
            .strip_loads(&a, c, OutOfRange::Clamp)
            .map_err(AeroError::Model)?;
        Ok(loads
            .into_iter()
            .filter(|s| wings.contains(&s.surface) && s.cl_lattice >= s.cl_max)
            .max_by(|x, y| (x.cl_lattice - x.cl_max).total_cmp(&(y.cl_lattice - y.cl_max))))
    };
    let step = 0.25f64.to_radians();
    let top = 30f64.to_radians();
    if let Some(s) = first_stalled(air.alpha_rad)? {
        return Ok(Some(StallOnset {
            surface: s.surface,
            y_m: s.y_m,
            alpha_deg: air.alpha_rad.to_degrees(),
        }));
    }
    let mut lo = air.alpha_rad;
    let mut hi = None;
    while lo < top {
        let a = lo + step;
        if first_stalled(a)?.is_some() {
            hi = Some(a);
            break;
        }
        lo = a;
    }
    let Some(mut hi) = hi else { return Ok(None) };
    for _ in 0..40 {
        if hi - lo < 1e-5 {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if first_stalled(mid)?.is_some() {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(first_stalled(hi)?.map(|s| StallOnset {
        surface: s.surface,
        y_m: s.y_m,
        alpha_deg: hi.to_degrees(),
    }))
}

/// The full report at a point.
pub fn derivatives(
    ac: &Aircraft,
    model: &AeroModel,
    p: &Point,
) -> Result<DerivativesReport, AeroError> {
    let air = air_state(p)?;
    let c = p.controls;
    let stability = table(model, &air, &c, true)?;
    let body = table(model, &air, &c, false)?;
    let cla = stability.get("CL", "alpha").unwrap_or(f64::NAN);
    let cma = stability.get("Cm", "alpha").unwrap_or(f64::NAN);
    if !(cla.abs() > 1e-9) {
        return Err(AeroError::Model(format!(
            "CL_alpha is {cla}: no neutral point (no lift response to α)"
        )));
    }
    let sm = -cma / cla;
    let x_cg = ac.mass.cg_geom_m.x;
    let x_np = x_cg + sm * model.chord_m;
    let surf = model.surfaces();
    let np_pct = surf
        .and_then(|s| s.main_wing())
        .map(|w| 100.0 * (x_np - w.mac_le_x_m) / w.mac_m);
    let lattice = surf.and_then(|s| s.lattice());
    let (mut e, mut cdi, mut panels, mut loads) = (None, None, None, Vec::new());
    if let Some(l) = lattice {
        let q = air.dynamic_pressure_pa();
        let di = l.trefftz_drag_n(&air, &c).map_err(AeroError::Model)?;
        let c_di = di / (q * model.area_m2);
        let cl = stability.value("CL").unwrap_or(f64::NAN);
        let ar = model.span_m * model.span_m / model.area_m2;
        cdi = Some(c_di);
        if c_di > 1e-12 {
            e = Some(cl * cl / (std::f64::consts::PI * ar * c_di));
        }
        panels = Some(l.panel_count());
        loads = l
            .strip_loads(&air, &c, OutOfRange::Clamp)
            .map_err(AeroError::Model)?;
    }
    let stall = stall_onset(model, &air, &c)?;
    Ok(DerivativesReport {
        vehicle: ac.name.clone(),
        model: match (&ac.aero, lattice.is_some()) {
            (crate::model::AeroModel::Surfaces(_), true) => "vlm",
            (crate::model::AeroModel::Surfaces(_), false) => "strip",
            (crate::model::AeroModel::Derivatives(_), _) => "derivatives",
            (crate::model::AeroModel::Tables(_), _) => "tables",
        }
        .into(),
        airspeed_m_s: p.airspeed_m_s,
        altitude_m: p.altitude_m,
        mach: air.airspeed_m_s / air.speed_of_sound_m_s,
        alpha_deg: p.alpha_rad.to_degrees(),
        beta_deg: p.beta_rad.to_degrees(),
        elevator_deg: c.elevator_rad.to_degrees(),
        aileron_deg: c.aileron_rad.to_degrees(),
        rudder_deg: c.rudder_rad.to_degrees(),
        reference_area_m2: model.area_m2,
        reference_span_m: model.span_m,
        reference_chord_m: model.chord_m,
        cg_x_m: x_cg,
        stability,
        body,
        neutral_point_x_m: x_np,
        neutral_point_pct_mac: np_pct,
        static_margin_pct: 100.0 * sm,
        span_efficiency: e,
        induced_drag_coefficient_trefftz: cdi,
        panels,
        spanwise_load: loads,
        stall_onset: stall,
    })
}

/// The report's stability-axis table as the `[derivatives]` of a `model = "derivatives"`
/// vehicle (vehicle-format.md): the linear model through the point — CL0 = CL − CL_α·α −
/// CL_δe·δe (and Cm0 alike), CD_k = (∂CD/∂α)/(2·CL·CL_α) and CD0 = CD − CD_k·CL² (the
/// parabolic polar through the point with its slope; CD_k = 0 when |CL| < 0.05), the
/// u-derivatives 0 (the lattice's loads scale with q̄; its Prandtl–Glauert change with speed
/// is not carried over). The rest of the source file (reference, mass, condition,
/// propulsion, limits, flying qualities) is kept; its surfaces and bodies are dropped.
pub fn export_toml(ac: &Aircraft, source: &std::path::Path, r: &DerivativesReport) -> String {
    use std::fmt::Write as _;
    let t = &r.stability;
    let g = |c: &str, v: &str| t.get(c, v).unwrap_or(0.0);
    let val = |c: &str| t.value(c).unwrap_or(0.0);
    let a = r.alpha_deg.to_radians();
    let de = r.elevator_deg.to_radians();
    let cl0 = val("CL") - g("CL", "alpha") * a - g("CL", "de") * de;
    let cm0 = val("Cm") - g("Cm", "alpha") * a - g("Cm", "de") * de;
    let cl = val("CL");
    let cd_k = if cl.abs() >= 0.05 && g("CL", "alpha").abs() > 1e-9 {
        (g("CD", "alpha") / (2.0 * cl * g("CL", "alpha"))).max(0.0)
    } else {
        0.0
    };
    let cd0 = (val("CD") - cd_k * cl * cl).max(0.0);
    let mut d = String::new();
    let _ = writeln!(
        d,
        "# Stability-axis derivatives of `{}` ({} aerodynamics) at V = {} m/s, h = {} m,",
        ac.name, r.model, r.airspeed_m_s, r.altitude_m
    );
    let _ = writeln!(
        d,
        "# alpha = {:.4} deg, elevator = {:.4} deg, written by `flightmech derivatives --export`.",
        r.alpha_deg, r.elevator_deg
    );
    let _ = writeln!(d, "[derivatives]");
    let _ = writeln!(d, "reference_airspeed = \"{} m/s\"", r.airspeed_m_s);
    let mut kv = |k: &str, v: f64| {
        let _ = writeln!(d, "{k} = {v:.6e}");
    };
    kv("CL0", cl0);
    kv("CL_alpha", g("CL", "alpha"));
    kv("CL_alphadot", g("CL", "alphadot_hat"));
    kv("CL_q", g("CL", "q_hat"));
    kv("CL_de", g("CL", "de"));
    kv("CD0", cd0);
    kv("CD_k", cd_k);
    kv("Cm0", cm0);
    kv("Cm_alpha", g("Cm", "alpha"));
    kv("Cm_alphadot", g("Cm", "alphadot_hat"));
    kv("Cm_q", g("Cm", "q_hat"));
    kv("Cm_de", g("Cm", "de"));
    for c in ["CY", "Cl", "Cn"] {
        for (v, k) in [
            ("beta", "beta"),
            ("p_hat", "p"),
            ("r_hat", "r"),
            ("da", "da"),
            ("dr", "dr"),
        ] {
            kv(&format!("{c}_{k}"), g(c, v));
        }
    }
    let _ = &mut kv;
    if let Some(cl_max) = crate::physics::aero::AeroModel::new(ac)
        .ok()
        .and_then(|m| m.cl_max())
    {
        let _ = writeln!(d, "CL_max = {cl_max:.4}");
    }
    // Control limits from the surfaces.
    if let crate::model::AeroModel::Surfaces(s) = &ac.aero {
        for (kind, key) in [
            (crate::model::ControlKind::Elevator, "elevator_limits"),
            (crate::model::ControlKind::Aileron, "aileron_limits"),
            (crate::model::ControlKind::Rudder, "rudder_limits"),
        ] {
            if let Some(c) = s
                .surfaces
                .iter()
                .flat_map(|x| x.controls.iter())
                .find(|c| c.kind == kind)
            {
                let _ = writeln!(
                    d,
                    "{key} = [\"{:.4} deg\", \"{:.4} deg\"]",
                    c.limits_rad[0].to_degrees(),
                    c.limits_rad[1].to_degrees()
                );
            }
        }
    }
    // The rest of the source file, without the geometry model.
    let mut rest = String::new();
    if let Ok(text) = std::fs::read_to_string(source) {
        if let Ok(mut tab) = text.parse::<toml::Table>() {
            tab.remove("surface");
            tab.remove("body");
            tab.remove("derivatives");
            tab.remove("tables");
            let mut aero = toml::Table::new();
            aero.insert("model".into(), toml::Value::String("derivatives".into()));
            tab.insert("aero".into(), toml::Value::Table(aero));
            if let Some(toml::Value::String(n)) = tab.get("name").cloned() {
                tab.insert(
                    "name".into(),
                    toml::Value::String(format!("{n} (derivatives at one point)")),
                );
            }
            rest = toml::to_string(&tab).unwrap_or_default();
        }
    }
    format!("{rest}\n{d}")
}
