//! `flightmech check VEHICLE.toml [--format table|json]`: load and validate a vehicle file and
//! print what was derived from it. Warnings go to stderr (table) or a `warnings` array (JSON).

use super::common::Format;
use super::{CliError, Outcome};
use crate::input::vehicle::load_vehicle;
use crate::model::planform::{control_tau, planform};
use crate::model::polar::PolarSet;
use crate::model::*;
use crate::report::table::{num, Table};
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use serde_json::{json, Value as Json};
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Vehicle file (TOML).
    pub vehicle: PathBuf,
    /// Output format (csv is not offered: the report is not one table).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

pub fn run(args: Args) -> Result<Outcome, CliError> {
    if args.format == Format::Csv {
        return Err(CliError::input_msg(
            "`check` prints several tables: use --format table or --format json",
        ));
    }
    let vehicle = load_vehicle(&args.vehicle).map_err(CliError::input)?;
    let report = match &vehicle {
        Vehicle::Aircraft(a) => aircraft_json(a),
        Vehicle::Rocket(r) => rocket_json(r),
    };
    // A rocket with a geometry: CP, CNα, CG and the static margin at lift-off, rail exit and
    // burnout (the analysis' typed result; rendered by `cli::rocket`).
    let stability = match &vehicle {
        Vehicle::Rocket(r) => {
            crate::analysis::rocket::report::check_stability(r).unwrap_or_else(|e| {
                eprintln!("warning: stability: {e}");
                None
            })
        }
        Vehicle::Aircraft(_) => None,
    };
    let warnings = match &vehicle {
        Vehicle::Aircraft(a) => &a.warnings,
        Vehicle::Rocket(r) => &r.warnings,
    };
    let out = match args.format {
        Format::Json => {
            let mut j = report;
            if let Some(s) = &stability {
                j["stability"] = serde_json::to_value(s).unwrap_or(Json::Null);
            }
            j["warnings"] = Json::Array(
                warnings
                    .iter()
                    .map(|w| json!({"location": w.location, "message": w.message}))
                    .collect(),
            );
            serde_json::to_string_pretty(&j).expect("JSON of plain values") + "\n"
        }
        _ => {
            for w in warnings {
                eprintln!("warning: {}: {}", w.location, w.message);
            }
            match &vehicle {
                Vehicle::Aircraft(a) => aircraft_table(a, &report),
                Vehicle::Rocket(r) => {
                    let mut t = rocket_table(r, &report);
                    if let Some(s) = &stability {
                        t.push('\n');
                        t.push_str(&super::rocket::stability_table(s));
                    }
                    t
                }
            }
        }
    };
    std::io::stdout()
        .write_all(out.as_bytes())
        .map_err(|e| CliError::io("writing the report", e))?;
    Ok(Outcome::Success)
}

/// Significant digits in tables for people (JSON carries full precision).
const SIG: usize = 7;

/// `num` with trailing zeros removed.
fn human(x: f64) -> String {
    if x.abs() < 1e-12 {
        return "0".into();
    }
    let s = num(x, SIG);
    if s.contains('e') || !s.contains('.') {
        return s;
    }
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}
const CLASS_NAMES: [&str; 4] = ["I", "II", "III", "IV"];

fn v3(v: &Vector3<f64>) -> Json {
    json!([v.x, v.y, v.z])
}

fn m3(m: &Matrix3<f64>) -> Json {
    json!([
        [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
        [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
        [m[(2, 0)], m[(2, 1)], m[(2, 2)]]
    ])
}

/// Principal moments (ascending) and unit axes (body frame), each axis signed so that its
/// largest component is positive.
pub fn principal(j: &Matrix3<f64>) -> (Vector3<f64>, [Vector3<f64>; 3]) {
    let e = SymmetricEigen::new(*j);
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&a, &b| e.eigenvalues[a].total_cmp(&e.eigenvalues[b]));
    let axes = idx.map(|i| {
        let mut v: Vector3<f64> = e.eigenvectors.column(i).into();
        let k = v.iamax();
        if v[k] < 0.0 {
            v = -v;
        }
        v
    });
    (
        Vector3::new(
            e.eigenvalues[idx[0]],
            e.eigenvalues[idx[1]],
            e.eigenvalues[idx[2]],
        ),
        axes,
    )
}

fn mass_json(m: &MassProperties) -> Json {
    let (pm, axes) = principal(&m.inertia_body_kg_m2);
    json!({
        "mass_kg": m.mass_kg,
        "cg_geom_m": v3(&m.cg_geom_m),
        "inertia_body_kg_m2": m3(&m.inertia_body_kg_m2),
        "principal_moments_kg_m2": v3(&pm),
        "principal_axes_body": [v3(&axes[0]), v3(&axes[1]), v3(&axes[2])],
    })
}

fn polar_json(p: &PolarSet) -> Json {
    let (a0, a1) = p.alpha_range_rad();
    json!({
        "files": p.polars.iter().map(|x| x.file.display().to_string()).collect::<Vec<_>>(),
        "kind": p.kind(),
        "is_3d": p.is_3d(),
        "reynolds": p.polars.iter().map(|x| x.reynolds).collect::<Vec<_>>(),
        "mach": p.polars.iter().map(|x| x.mach).collect::<Vec<_>>(),
        "alpha_min_deg": a0.to_degrees(),
        "alpha_max_deg": a1.to_degrees(),
        "cl_max": p.cl_max(),
        "alpha_cl_max_deg": p.alpha_cl_max_rad().to_degrees(),
        "lift_slope_per_rad": p.lift_slope_per_rad(),
        "zero_lift_alpha_deg": p.zero_lift_alpha_rad().to_degrees(),
    })
}

fn snake<T: std::fmt::Debug>(x: T) -> String {
    let s = format!("{x:?}");
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if c.is_uppercase() && i > 0 {
            out.push('_');
        }
        out.push(c.to_ascii_lowercase());
    }
    out
}

fn surface_json(s: &Surface) -> Json {
    let p = planform(s);
    json!({
        "name": s.name,
        "role": snake(s.role),
        "area_m2": p.area_m2,
        "span_m": p.span_m,
        "aspect_ratio": p.aspect_ratio,
        "taper": p.taper,
        "mac_m": p.mac_m,
        "mac_station_m": p.mac_station_m,
        "mac_le_geom_m": v3(&p.mac_le_geom_m),
        "mac_quarter_chord_geom_m": v3(&p.mac_quarter_chord_geom_m),
        "root_le_geom_m": v3(&s.root_le_geom_m),
        "root_chord_m": s.root_chord_m,
        "tip_chord_m": s.tip_chord_m,
        "sweep_le_deg": s.sweep_rad.to_degrees(),
        "dihedral_deg": s.dihedral_rad.to_degrees(),
        "incidence_deg": s.incidence_rad.to_degrees(),
        "twist_deg": s.twist_rad.to_degrees(),
        "symmetric": s.symmetric,
        "vertical": s.vertical,
        "sections": s.sections.len(),
        "oswald": s.oswald,
        "downwash_gradient": s.downwash_gradient,
        "polar": polar_json(&s.polar),
        "controls": s.controls.iter().map(|c| json!({
            "kind": snake(c.kind),
            "span_fraction": c.span_fraction,
            "chord_fraction": c.chord_fraction,
            "tau": control_tau(c),
            "tau_source": if c.effectiveness.is_some() { "given" } else { "thin_aerofoil" },
            "limits_deg": [c.limits_rad[0].to_degrees(), c.limits_rad[1].to_degrees()],
        })).collect::<Vec<_>>(),
    })
}

fn derivatives_json(d: &Derivatives) -> Json {
    let deg = |l: [f64; 2]| json!([l[0].to_degrees(), l[1].to_degrees()]);
    json!({
        "reference_airspeed_m_s": d.reference_airspeed_m_s,
        "CL0": d.cl0, "CL_alpha": d.cl_alpha, "CL_alphadot": d.cl_alphadot, "CL_q": d.cl_q,
        "CL_de": d.cl_de, "CL_u": d.cl_u,
        "CD0": d.cd0, "CD_k": d.cd_k, "CD_u": d.cd_u,
        "Cm0": d.cm0, "Cm_alpha": d.cm_alpha, "Cm_alphadot": d.cm_alphadot, "Cm_q": d.cm_q,
        "Cm_de": d.cm_de, "Cm_u": d.cm_u,
        "CY_beta": d.cy_beta, "CY_p": d.cy_p, "CY_r": d.cy_r, "CY_da": d.cy_da, "CY_dr": d.cy_dr,
        "Cl_beta": d.croll_beta, "Cl_p": d.croll_p, "Cl_r": d.croll_r, "Cl_da": d.croll_da, "Cl_dr": d.croll_dr,
        "Cn_beta": d.cn_beta, "Cn_p": d.cn_p, "Cn_r": d.cn_r, "Cn_da": d.cn_da, "Cn_dr": d.cn_dr,
        "CL_max": d.cl_max,
        "elevator_limits_deg": deg(d.elevator_limits_rad),
        "aileron_limits_deg": deg(d.aileron_limits_rad),
        "rudder_limits_deg": deg(d.rudder_limits_rad),
    })
}

fn propulsion_json(p: &Propulsion) -> Json {
    let mut j = json!({
        "lapse": p.lapse,
        "position_geom_m": v3(&p.position_geom_m),
        "thrust_angle_deg": p.thrust_angle_rad.to_degrees(),
        "fuel_kg": p.fuel_kg,
    });
    match &p.kind {
        EngineKind::None => j["kind"] = json!("none"),
        EngineKind::Propeller {
            max_power_w,
            propeller_efficiency,
            psfc_kg_w_s,
            static_thrust_n,
        } => {
            j["kind"] = json!("propeller");
            j["max_power_w"] = json!(max_power_w);
            j["propeller_efficiency"] = json!(propeller_efficiency);
            j["psfc_kg_w_s"] = json!(psfc_kg_w_s);
            j["static_thrust_n"] = json!(static_thrust_n);
        }
        EngineKind::Jet {
            max_thrust_n,
            tsfc_kg_n_s,
        } => {
            j["kind"] = json!("jet");
            j["max_thrust_n"] = json!(max_thrust_n);
            j["tsfc_kg_n_s"] = json!(tsfc_kg_n_s);
        }
        EngineKind::Tables(m) => {
            j["kind"] = json!("tables");
            j["tables"] = bound_model_json(m);
        }
    }
    j
}

fn aircraft_json(a: &Aircraft) -> Json {
    let (speed_kind, speed) = match a.condition.airspeed {
        AirspeedSpec::Tas(v) => ("airspeed_m_s", v),
        AirspeedSpec::Eas(v) => ("eas_m_s", v),
        AirspeedSpec::Mach(m) => ("mach", m),
    };
    let mut cond = json!({
        "altitude_m": a.condition.altitude_m,
        "gamma_deg": a.condition.gamma_rad.to_degrees(),
        "bank_deg": a.condition.bank_rad.to_degrees(),
        "temperature_offset_k": a.condition.temperature_offset_k,
    });
    cond[speed_kind] = json!(speed);
    let mut j = json!({
        "version": env!("CARGO_PKG_VERSION"),
        "vehicle": {"kind": "aircraft", "name": a.name, "description": a.description, "file": a.source.display().to_string()},
        "reference": {"area_m2": a.reference.area_m2, "span_m": a.reference.span_m, "chord_m": a.reference.chord_m},
        "mass": mass_json(&a.mass),
        "condition": cond,
        "propulsion": propulsion_json(&a.propulsion),
        "limits": {"load_factor": a.limits.load_factor, "max_airspeed_m_s": a.limits.max_airspeed_m_s},
        "flying_qualities": a.flying_qualities.map(|f| json!({
            "class": CLASS_NAMES[(f.class as usize).clamp(1, 4) - 1],
            "category": f.category.to_string(),
        })),
    });
    match &a.aero {
        AeroModel::Surfaces(s) => {
            j["aero_model"] = json!("surfaces");
            j["surfaces"] = Json::Array(s.surfaces.iter().map(surface_json).collect());
            j["bodies"] = Json::Array(
                s.bodies
                    .iter()
                    .map(|b| json!({"name": b.name, "drag_area_m2": b.drag_area_m2, "Cm_alpha": b.cm_alpha, "Cn_beta": b.cn_beta}))
                    .collect(),
            );
        }
        AeroModel::Derivatives(d) => {
            j["aero_model"] = json!("derivatives");
            j["derivatives"] = derivatives_json(d);
        }
        AeroModel::Tables(t) => {
            j["aero_model"] = json!("tables");
            let mut tj = bound_model_json(&t.model);
            tj["moment_reference_geom_m"] = v3(&t.moment_reference_geom_m);
            for (k, l) in [
                ("elevator_limits_deg", t.elevator_limits_rad),
                ("aileron_limits_deg", t.aileron_limits_rad),
                ("rudder_limits_deg", t.rudder_limits_rad),
            ] {
                tj[k] = json!([l[0].to_degrees(), l[1].to_degrees()]);
            }
            j["tables"] = tj;
        }
    }
    j
}

/// A tabular model: its source, size and the binding of every input and output.
fn bound_model_json(m: &crate::model::tables::binding::BoundModel) -> Json {
    use crate::model::tables::binding::InputSource;
    let vars = m.plan.variables();
    let inputs: serde_json::Map<String, Json> = m
        .plan
        .inputs()
        .iter()
        .zip(&m.inputs)
        .map(|(&slot, s)| {
            let v = match s {
                InputSource::Quantity { quantity, .. } => json!(quantity.name()),
                InputSource::Constant(c) => json!(c),
            };
            (vars[slot].id.clone(), v)
        })
        .collect();
    let outputs: serde_json::Map<String, Json> = m
        .outputs
        .iter()
        .map(|b| (vars[b.slot].id.clone(), json!(b.quantity.name())))
        .collect();
    json!({
        "source": m.source,
        "model": m.plan.name,
        "variables": vars.len(),
        "tables": m.plan.table_count(),
        "breakpoint_lookups": m.plan.lookup_count(),
        "evaluation_steps": m.plan.step_count(),
        "inputs": inputs,
        "outputs": outputs,
    })
}

/// Trapezoid impulse of a curve, N·s.
fn impulse(t: &[f64], f: &[f64]) -> f64 {
    t.windows(2)
        .zip(f.windows(2))
        .map(|(t, f)| 0.5 * (t[1] - t[0]) * (f[0] + f[1]))
        .sum()
}

fn drag_json(d: &Drag) -> Json {
    match d {
        Drag::Constant(cd) => json!({"kind": "constant", "cd": cd}),
        Drag::Table { mach, cd, file } => json!({
            "kind": "table",
            "file": file.display().to_string(),
            "points": mach.len(),
            "mach_min": mach.first(),
            "mach_max": mach.last(),
            "cd_min": cd.iter().copied().fold(f64::INFINITY, f64::min),
            "cd_max": cd.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }),
    }
}

fn dist_json(d: Option<Distribution>, to_deg: bool) -> Json {
    let k = if to_deg {
        180.0 / std::f64::consts::PI
    } else {
        1.0
    };
    match d {
        None => Json::Null,
        Some(Distribution::Normal { mean, sd }) => {
            json!({"distribution": "normal", "mean": mean * k, "sd": sd * k})
        }
        Some(Distribution::Uniform { min, max }) => {
            json!({"distribution": "uniform", "min": min * k, "max": max * k})
        }
    }
}

fn rocket_json(r: &Rocket) -> Json {
    let propellant: f64 = r.stages.iter().map(|s| s.propellant_mass_kg).sum();
    let stages: Vec<Json> = r
        .stages
        .iter()
        .map(|s| {
            let (total_impulse_n_s, kind) = match &s.thrust {
                Thrust::Curve { t_s, thrust_n } => (impulse(t_s, thrust_n), "curve"),
                Thrust::Constant { thrust_n, .. } => (thrust_n * s.burn_time_s, "constant"),
            };
            let (max_thrust_n, isp_s) = match &s.thrust {
                Thrust::Curve { thrust_n, .. } => (
                    thrust_n.iter().copied().fold(0.0, f64::max),
                    total_impulse_n_s / (s.propellant_mass_kg * crate::units::G0_M_S2),
                ),
                Thrust::Constant { thrust_n, isp_s } => (*thrust_n, *isp_s),
            };
            json!({
                "thrust": kind,
                "motor": s.motor_name,
                "motor_file": s.motor_file.as_ref().map(|p| p.display().to_string()),
                "propellant_mass_kg": s.propellant_mass_kg,
                "burn_time_s": s.burn_time_s,
                "total_impulse_n_s": total_impulse_n_s,
                "average_thrust_n": total_impulse_n_s / s.burn_time_s,
                "max_thrust_n": max_thrust_n,
                "isp_s": isp_s,
                "separation_mass_kg": s.separation_mass_kg,
                "drag": s.drag.as_ref().map(drag_json),
                "diameter_m": s.diameter_m,
            })
        })
        .collect();
    let disp = r.dispersion.as_ref().map(|d| {
        json!({
            "thrust_scale": dist_json(d.thrust_scale, false),
            "cd_scale": dist_json(d.cd_scale, false),
            "dry_mass_kg": dist_json(d.dry_mass_kg, false),
            "elevation_deg": dist_json(d.elevation_rad, true),
            "heading_deg": dist_json(d.heading_rad, true),
            "wind_speed_m_s": dist_json(d.wind_speed_m_s, false),
            "wind_direction_deg": dist_json(d.wind_from_rad, true),
        })
    });
    json!({
        "version": env!("CARGO_PKG_VERSION"),
        "vehicle": {"kind": "rocket", "name": r.name, "description": r.description, "file": r.source.display().to_string()},
        "diameter_m": r.diameter_m,
        "area_m2": r.area_m2,
        "dry_mass_kg": r.dry_mass_kg,
        "propellant_mass_kg": propellant,
        "liftoff_mass_kg": r.dry_mass_kg + propellant,
        "drag": drag_json(&r.drag),
        "stages": stages,
        "launch": {
            "altitude_m": r.launch.altitude_m,
            "rail_length_m": r.launch.rail_length_m,
            "elevation_deg": r.launch.elevation_rad.to_degrees(),
            "heading_deg": r.launch.heading_rad.to_degrees(),
            // The surface row of the wind profile (a constant wind's only row).
            "wind_speed_m_s": r.launch.wind.rows()[0].speed_m_s,
            "wind_from_deg": r.launch.wind.rows()[0].from_rad.to_degrees(),
            "pitch_program": r.launch.pitch_program.iter().map(|(t, g)| json!({"t_s": t, "gamma_deg": g.to_degrees()})).collect::<Vec<_>>(),
            "temperature_offset_k": r.launch.temperature_offset_k,
        },
        "dispersion": disp,
    })
}

// ---- tables ----

fn f(j: &Json) -> String {
    match j {
        Json::Number(n) if n.is_i64() || n.is_u64() => n.to_string(),
        Json::Number(n) => n.as_f64().map(human).unwrap_or_default(),
        Json::Null => "—".into(),
        Json::String(s) => s.clone(),
        Json::Bool(b) => b.to_string(),
        other => other.to_string(),
    }
}

fn kv(title: &str, rows: &[(&str, String)]) -> String {
    let mut t = Table::new(["quantity", "value"]).with_title(title);
    for (k, v) in rows {
        t.push([k.to_string(), v.clone()]);
    }
    t.render()
}

fn vec_str(j: &Json) -> String {
    match j {
        Json::Array(a) => a.iter().map(f).collect::<Vec<_>>().join(", "),
        other => f(other),
    }
}

fn aircraft_table(a: &Aircraft, j: &Json) -> String {
    let mut out = format!("{} ({})\n\n", a.name, a.source.display());
    let m = &j["mass"];
    out += &kv(
        "Reference geometry",
        &[
            ("area_m2", f(&j["reference"]["area_m2"])),
            ("span_m", f(&j["reference"]["span_m"])),
            ("chord_m", f(&j["reference"]["chord_m"])),
        ],
    );
    out += "\n";
    out += &kv(
        "Mass (CG in the geometry frame, inertia in body axes about the CG)",
        &[
            ("mass_kg", f(&m["mass_kg"])),
            ("cg_x_m, cg_y_m, cg_z_m", vec_str(&m["cg_geom_m"])),
        ],
    );
    let mut t = Table::new(["inertia_kg_m2", "x", "y", "z"]);
    for (i, row) in ["x", "y", "z"].iter().enumerate() {
        let r = &m["inertia_body_kg_m2"][i];
        t.push([row.to_string(), f(&r[0]), f(&r[1]), f(&r[2])]);
    }
    out += &t.render();
    let mut t = Table::new(["principal", "moment_kg_m2", "axis_x", "axis_y", "axis_z"]);
    for i in 0..3 {
        let ax = &m["principal_axes_body"][i];
        t.push([
            format!("I{}", i + 1),
            f(&m["principal_moments_kg_m2"][i]),
            f(&ax[0]),
            f(&ax[1]),
            f(&ax[2]),
        ]);
    }
    out += &t.render();
    out += "\n";
    let c = &j["condition"];
    let speed = if !c["airspeed_m_s"].is_null() {
        ("airspeed_tas_m_s", f(&c["airspeed_m_s"]))
    } else if !c["eas_m_s"].is_null() {
        ("airspeed_eas_m_s", f(&c["eas_m_s"]))
    } else {
        ("mach", f(&c["mach"]))
    };
    out += &kv(
        "Default condition",
        &[
            ("altitude_m", f(&c["altitude_m"])),
            speed,
            ("gamma_deg", f(&c["gamma_deg"])),
            ("bank_deg", f(&c["bank_deg"])),
            ("temperature_offset_k", f(&c["temperature_offset_k"])),
        ],
    );
    out += "\n";
    if let Some(surfaces) = j["surfaces"].as_array() {
        let mut t = Table::new([
            "surface",
            "role",
            "area_m2",
            "span_m",
            "aspect_ratio",
            "taper",
            "mac_m",
            "mac_le_x_m",
            "mac_le_y_m",
            "mac_le_z_m",
        ])
        .with_title("Surfaces (geometry frame)");
        for s in surfaces {
            t.push([
                f(&s["name"]),
                f(&s["role"]),
                f(&s["area_m2"]),
                f(&s["span_m"]),
                f(&s["aspect_ratio"]),
                f(&s["taper"]),
                f(&s["mac_m"]),
                f(&s["mac_le_geom_m"][0]),
                f(&s["mac_le_geom_m"][1]),
                f(&s["mac_le_geom_m"][2]),
            ]);
        }
        out += &t.render();
        out += "\n";
        let mut t = Table::new([
            "surface",
            "polar_kind",
            "reynolds",
            "alpha_min_deg",
            "alpha_max_deg",
            "cl_max",
            "alpha_cl_max_deg",
            "lift_slope_per_rad",
            "zero_lift_alpha_deg",
        ])
        .with_title("Polars");
        for s in surfaces {
            let p = &s["polar"];
            t.push([
                f(&s["name"]),
                f(&p["kind"]),
                vec_str(&p["reynolds"]),
                f(&p["alpha_min_deg"]),
                f(&p["alpha_max_deg"]),
                f(&p["cl_max"]),
                f(&p["alpha_cl_max_deg"]),
                f(&p["lift_slope_per_rad"]),
                f(&p["zero_lift_alpha_deg"]),
            ]);
        }
        out += &t.render();
        for s in surfaces {
            for file in s["polar"]["files"].as_array().into_iter().flatten() {
                out += &format!("  {}: {}\n", f(&s["name"]), f(file));
            }
        }
        out += "\n";
        let mut t = Table::new([
            "surface",
            "control",
            "span_from",
            "span_to",
            "chord_fraction",
            "tau",
            "tau_source",
            "min_deg",
            "max_deg",
        ])
        .with_title("Controls (tau = 1 - (theta_f - sin theta_f)/pi, Anderson §4.11)");
        for s in surfaces {
            for c in s["controls"].as_array().into_iter().flatten() {
                t.push([
                    f(&s["name"]),
                    f(&c["kind"]),
                    f(&c["span_fraction"][0]),
                    f(&c["span_fraction"][1]),
                    f(&c["chord_fraction"]),
                    f(&c["tau"]),
                    f(&c["tau_source"]),
                    f(&c["limits_deg"][0]),
                    f(&c["limits_deg"][1]),
                ]);
            }
        }
        out += &t.render();
        out += "\n";
        if let Some(bodies) = j["bodies"].as_array().filter(|b| !b.is_empty()) {
            let mut t = Table::new([
                "body",
                "drag_area_m2",
                "cm_alpha_per_rad",
                "cn_beta_per_rad",
            ])
            .with_title("Bodies");
            for b in bodies {
                t.push([
                    f(&b["name"]),
                    f(&b["drag_area_m2"]),
                    f(&b["Cm_alpha"]),
                    f(&b["Cn_beta"]),
                ]);
            }
            out += &t.render();
            out += "\n";
        }
    }
    if let Some(t) = j["tables"].as_object() {
        let mut t2 = Table::new(["tables", "value"])
            .with_title("Tables (model units; moments about moment_reference_geom_m)");
        for (k, v) in t {
            let shown = match v.as_object() {
                Some(o) => o
                    .iter()
                    .map(|(a, b)| format!("{a} = {}", f(b)))
                    .collect::<Vec<_>>()
                    .join(", "),
                None => vec_str(v),
            };
            t2.push([k.clone(), shown]);
        }
        out += &t2.render();
        out += "\n";
    }
    if let Some(d) = j["derivatives"].as_object() {
        let mut t = Table::new(["derivative", "value"])
            .with_title("Stability derivatives (per rad, stability axes; limits in deg)");
        for (k, v) in d {
            t.push([k.clone(), vec_str(v)]);
        }
        out += &t.render();
        out += "\n";
    }
    let p = &j["propulsion"];
    let mut rows = vec![("kind", f(&p["kind"]))];
    for k in [
        "max_power_w",
        "propeller_efficiency",
        "psfc_kg_w_s",
        "static_thrust_n",
        "max_thrust_n",
        "tsfc_kg_n_s",
    ] {
        if p.get(k).is_some() {
            rows.push((k, f(&p[k])));
        }
    }
    rows.push(("lapse", f(&p["lapse"])));
    rows.push(("position_geom_m", vec_str(&p["position_geom_m"])));
    rows.push(("thrust_angle_deg", f(&p["thrust_angle_deg"])));
    rows.push(("fuel_kg", f(&p["fuel_kg"])));
    out += &kv("Propulsion", &rows);
    out += "\n";
    let l = &j["limits"];
    let mut rows = vec![
        ("load_factor_g", vec_str(&l["load_factor"])),
        ("max_airspeed_m_s", f(&l["max_airspeed_m_s"])),
    ];
    if let Some(fq) = j["flying_qualities"].as_object() {
        rows.push(("flying_qualities_class", f(&fq["class"])));
        rows.push(("flying_qualities_category", f(&fq["category"])));
    }
    out += &kv("Limits", &rows);
    out
}

fn rocket_table(r: &Rocket, j: &Json) -> String {
    let mut out = format!("{} ({})\n\n", r.name, r.source.display());
    out += &kv(
        "Rocket",
        &[
            ("diameter_m", f(&j["diameter_m"])),
            ("area_m2", f(&j["area_m2"])),
            ("dry_mass_kg", f(&j["dry_mass_kg"])),
            ("propellant_mass_kg", f(&j["propellant_mass_kg"])),
            ("liftoff_mass_kg", f(&j["liftoff_mass_kg"])),
        ],
    );
    out += "\n";
    let d = &j["drag"];
    let rows: Vec<(&str, String)> = if d["kind"] == "constant" {
        vec![("cd", f(&d["cd"]))]
    } else {
        vec![
            ("file", f(&d["file"])),
            ("points", f(&d["points"])),
            (
                "mach_range",
                format!("{} … {}", f(&d["mach_min"]), f(&d["mach_max"])),
            ),
            (
                "cd_range",
                format!("{} … {}", f(&d["cd_min"]), f(&d["cd_max"])),
            ),
        ]
    };
    out += &kv("Drag (linear in Mach, clamped outside the table)", &rows);
    out += "\n";
    let mut t = Table::new([
        "stage",
        "motor",
        "propellant_kg",
        "burn_time_s",
        "impulse_n_s",
        "average_thrust_n",
        "max_thrust_n",
        "isp_s",
        "separation_kg",
    ])
    .with_title("Stages");
    for (i, s) in j["stages"].as_array().into_iter().flatten().enumerate() {
        t.push([
            (i + 1).to_string(),
            f(&s["motor"]),
            f(&s["propellant_mass_kg"]),
            f(&s["burn_time_s"]),
            f(&s["total_impulse_n_s"]),
            f(&s["average_thrust_n"]),
            f(&s["max_thrust_n"]),
            f(&s["isp_s"]),
            f(&s["separation_mass_kg"]),
        ]);
    }
    out += &t.render();
    out += "\n";
    let l = &j["launch"];
    out += &kv(
        "Launch",
        &[
            ("site_altitude_m", f(&l["altitude_m"])),
            ("rail_length_m", f(&l["rail_length_m"])),
            ("elevation_deg", f(&l["elevation_deg"])),
            ("heading_deg", f(&l["heading_deg"])),
            ("wind_speed_m_s", f(&l["wind_speed_m_s"])),
            ("wind_from_deg", f(&l["wind_from_deg"])),
            (
                "pitch_program_points",
                l["pitch_program"]
                    .as_array()
                    .map(|a| a.len())
                    .unwrap_or(0)
                    .to_string(),
            ),
        ],
    );
    if let Some(d) = j["dispersion"].as_object() {
        out += "\n";
        let mut t = Table::new(["dispersed", "distribution", "a", "b"]).with_title(
            "Dispersion (normal: a = mean, b = sd; uniform: a = min, b = max; angles in deg)",
        );
        for (k, v) in d {
            if v.is_null() {
                continue;
            }
            let (a, b) = if v["distribution"] == "normal" {
                (f(&v["mean"]), f(&v["sd"]))
            } else {
                (f(&v["min"]), f(&v["max"]))
            };
            t.push([k.clone(), f(&v["distribution"]), a, b]);
        }
        out += &t.render();
    }
    let _ = r;
    out
}
