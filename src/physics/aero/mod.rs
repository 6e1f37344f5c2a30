//! Aerodynamic forces and moments about the CG, in body axes (x forward, y right, z down).
//!
//! Two models, chosen by the vehicle file (`[aero] model`):
//! - [`derivatives`]: a stability-derivative model in stability axes at the current α
//!   (vehicle-format.md, "model = derivatives"; Stevens & Lewis, *Aircraft Control and
//!   Simulation*, 2nd ed., §2.3).
//! - [`surfaces`]: a strip build-up of every lifting surface from its polar, with the local
//!   velocity V + ω × r at each strip (see `docs/theory.md`, "Surfaces build-up").
//! - [`tables`]: coefficient tables of any dimension (a DAVE-ML file or inline tables),
//!   compiled once into an evaluation plan (`docs/theory.md`, "Tabular aerodynamics").
//!
//! Build an [`AeroModel`] once from the [`Aircraft`] (it precomputes the strip geometry) and
//! evaluate it as often as needed: [`AeroModel::forces`] does not allocate.
//! [`aero_forces`] is the one-shot convenience (it builds the model each call).
//!
//! Out-of-range polar α: every evaluation takes an [`OutOfRange`] policy chosen by the call
//! site: `Error` returns [`AeroError::Polar`]; `Clamp` uses the edge value and sets
//! [`AeroForces::clamped`] so the caller can warn. `aero_forces` clamps.

pub mod clamp_log;
pub mod derivatives;
pub mod surfaces;
pub mod tables;
pub mod vlm;

pub use surfaces::{Half, PartContribution, PartKind};

use crate::model::polar::OutOfRange;
use crate::model::{AeroModel as AeroSpec, Aircraft};
use nalgebra::{Matrix3, Vector3};

/// Control deflections (conventions.md): δe > 0 trailing edge down (nose down), δa > 0 right
/// aileron trailing edge down (left-wing-down roll), δr > 0 trailing edge left (nose left),
/// throttle in [0, 1], flap > 0 trailing edge down.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Controls {
    pub elevator_rad: f64,
    pub aileron_rad: f64,
    pub rudder_rad: f64,
    pub throttle: f64,
    pub flap_rad: f64,
}

/// The air-relative state the aerodynamics need. Rates are body rates (p, q, r about body
/// x, y, z); α = atan2(w, u), β = asin(v/V) of body x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AirState {
    pub airspeed_m_s: f64,
    pub alpha_rad: f64,
    pub beta_rad: f64,
    pub p_rad_s: f64,
    pub q_rad_s: f64,
    pub r_rad_s: f64,
    pub alpha_dot_rad_s: f64,
    pub density_kg_m3: f64,
    pub speed_of_sound_m_s: f64,
    pub kinematic_viscosity_m2_s: f64,
    /// Geometric altitude above mean sea level, m (tabular models may depend on it).
    pub altitude_m: f64,
}

impl AirState {
    /// Body-axis velocity of the aircraft relative to the air: V·(cos α cos β, sin β, sin α cos β).
    pub fn velocity_body_m_s(&self) -> Vector3<f64> {
        let (sa, ca) = self.alpha_rad.sin_cos();
        let (sb, cb) = self.beta_rad.sin_cos();
        self.airspeed_m_s * Vector3::new(ca * cb, sb, sa * cb)
    }
    /// Body rates (p, q, r), rad/s.
    pub fn omega_body_rad_s(&self) -> Vector3<f64> {
        Vector3::new(self.p_rad_s, self.q_rad_s, self.r_rad_s)
    }
    /// Dynamic pressure q̄ = ½ρV², Pa.
    pub fn dynamic_pressure_pa(&self) -> f64 {
        0.5 * self.density_kg_m3 * self.airspeed_m_s * self.airspeed_m_s
    }
}

/// Aerodynamic force and moment about the CG, body axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AeroForces {
    pub force_body_n: Vector3<f64>,
    pub moment_body_n_m: Vector3<f64>,
    /// A polar (α or Re) was clamped at the edge of its table.
    pub clamped: bool,
    /// A strip's α was outside its polar's α range (the serious case: the polar does not
    /// describe the flow there). Re outside the polars' range only sets `clamped`.
    pub alpha_clamped: bool,
    /// A wing strip is beyond the α of its polar's CL_max (surfaces), or the static CL
    /// exceeds `CL_max` (derivatives).
    pub stalled: bool,
}

impl AeroForces {
    /// Lift, drag and side force (wind-axis lift ⟂ V in the body x–z plane, drag against V,
    /// side force along body y — the decomposition of vehicle-format.md), N.
    pub fn lift_drag_side_n(&self, air: &AirState) -> (f64, f64, f64) {
        lift_drag_side_n(&self.force_body_n, air)
    }
}

impl PartContribution<'_> {
    /// The part's lift, drag and side force in the aircraft's wind axes (freestream V, not
    /// the local flow at the part), as [`AeroForces::lift_drag_side_n`], N.
    pub fn lift_drag_side_n(&self, air: &AirState) -> (f64, f64, f64) {
        lift_drag_side_n(&self.force_body_n, air)
    }
}

/// Body-axis force → (lift, drag, side force), N: wind-axis lift ⟂ V in the body x–z plane,
/// drag against V, side force along body y.
pub fn lift_drag_side_n(f: &Vector3<f64>, air: &AirState) -> (f64, f64, f64) {
    let (sa, ca) = air.alpha_rad.sin_cos();
    let (sb, cb) = air.beta_rad.sin_cos();
    // F = −D·v̂ + Y·ŷ + L·l̂ with v̂ = (cαcβ, sβ, sαcβ), ŷ = (0,1,0), l̂ = (sα, 0, −cα).
    // Solve the 3×3 system (the three directions are independent for |β| < 90°).
    let m = Matrix3::new(-ca * cb, 0.0, sa, -sb, 1.0, 0.0, -sa * cb, 0.0, -ca);
    match m.try_inverse() {
        Some(mi) => {
            let x = mi * f;
            (x[2], x[0], x[1])
        }
        None => (f64::NAN, f64::NAN, f64::NAN),
    }
}

#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum AeroError {
    /// A polar was asked for an α (or Re) outside its table under `OutOfRange::Error`.
    #[error("surface `{surface}`: {message}")]
    Polar { surface: String, message: String },
    /// The air state cannot give aerodynamic forces (V ≤ 0, non-finite values, …).
    #[error("invalid air state: {0}")]
    InvalidState(String),
    /// The aircraft description cannot be turned into a model.
    #[error("aerodynamic model: {0}")]
    Model(String),
}

/// The evaluated aerodynamic model of one aircraft, ready for repeated, allocation-free
/// evaluation.
#[derive(Clone, Debug)]
pub struct AeroModel {
    kind: Kind,
    /// Reference geometry.
    pub area_m2: f64,
    pub span_m: f64,
    pub chord_m: f64,
}

#[derive(Clone, Debug)]
enum Kind {
    Derivatives(Box<derivatives::DerivativeModel>),
    Surfaces(Box<surfaces::SurfaceModel>),
    Tables(Box<tables::TablesModel>),
}

impl AeroModel {
    /// Build from an aircraft (strip geometry, reference airspeed, moment reference point).
    pub fn new(ac: &Aircraft) -> Result<AeroModel, AeroError> {
        let kind = match &ac.aero {
            AeroSpec::Derivatives(d) => {
                Kind::Derivatives(Box::new(derivatives::DerivativeModel::new(ac, d)?))
            }
            AeroSpec::Surfaces(s) => Kind::Surfaces(Box::new(surfaces::SurfaceModel::new(ac, s)?)),
            AeroSpec::Tables(t) => Kind::Tables(Box::new(tables::TablesModel::new(ac, t))),
        };
        Ok(AeroModel {
            kind,
            area_m2: ac.reference.area_m2,
            span_m: ac.reference.span_m,
            chord_m: ac.reference.chord_m,
        })
    }

    /// Move the CG (geometry frame) about which moments are returned. For the derivative
    /// model the derivatives stay referred to the file's CG and the moment is transferred:
    /// M_cg = M_ref + r_ref × F (r_ref from the new CG to the old one, body axes).
    pub fn set_cg(&mut self, cg_geom_m: &Vector3<f64>) {
        match &mut self.kind {
            Kind::Derivatives(d) => d.set_cg(cg_geom_m),
            Kind::Surfaces(s) => s.set_cg(cg_geom_m),
            Kind::Tables(t) => t.set_cg(cg_geom_m),
        }
    }

    /// True for the strip build-up.
    pub fn is_surfaces(&self) -> bool {
        matches!(self.kind, Kind::Surfaces(_))
    }

    /// The surface model, if this is one (geometry queries for static stability).
    pub fn surfaces(&self) -> Option<&surfaces::SurfaceModel> {
        match &self.kind {
            Kind::Surfaces(s) => Some(s),
            _ => None,
        }
    }

    /// The derivative model, if this is one.
    pub fn derivatives(&self) -> Option<&derivatives::DerivativeModel> {
        match &self.kind {
            Kind::Derivatives(d) => Some(d),
            _ => None,
        }
    }

    /// False when the force and moment cannot depend on α̇ (a tables model with no input
    /// bound to `alpha_dot`/`alpha_dot_hat`): then the equations of motion need one
    /// evaluation, not the α̇ fixed point.
    pub fn depends_on_alpha_dot(&self) -> bool {
        use crate::model::tables::binding::InputQuantity;
        match &self.kind {
            Kind::Tables(t) => {
                let m = &t.spec().model;
                m.reads(InputQuantity::AlphaDot) || m.reads(InputQuantity::AlphaDotHat)
            }
            Kind::Derivatives(_) | Kind::Surfaces(_) => true,
        }
    }

    /// The tables model, if this is one.
    pub fn tables(&self) -> Option<&tables::TablesModel> {
        match &self.kind {
            Kind::Tables(t) => Some(t),
            _ => None,
        }
    }

    /// Descriptions of the table look-ups outside their data at this state (tables model;
    /// empty for the others, whose out-of-range polars are reported through
    /// [`AeroForces::clamped`]). Not for the hot path.
    pub fn out_of_table(&self, air: &AirState, c: &Controls) -> Vec<String> {
        match &self.kind {
            Kind::Tables(t) => t.out_of_table(air, c),
            _ => Vec::new(),
        }
    }

    /// Force and moment about the CG in body axes. Allocation-free.
    pub fn forces(
        &self,
        air: &AirState,
        c: &Controls,
        policy: OutOfRange,
    ) -> Result<AeroForces, AeroError> {
        check_air(air)?;
        match &self.kind {
            Kind::Derivatives(d) => Ok(d.forces(air, c)),
            Kind::Surfaces(s) => s.forces(air, c, policy),
            Kind::Tables(t) => Ok(t.forces(air, c)),
        }
    }

    /// As [`AeroModel::forces`], reporting each part's contribution (surface halves, single
    /// surfaces, bodies) to `on_part` from within the one evaluation; a derivative model
    /// reports itself as one part. The parts sum to the total up to rounding.
    /// Allocation-free.
    pub fn forces_by_part(
        &self,
        air: &AirState,
        c: &Controls,
        policy: OutOfRange,
        on_part: &mut dyn FnMut(&PartContribution),
    ) -> Result<AeroForces, AeroError> {
        check_air(air)?;
        let whole =
            |name: &'static str, f: AeroForces, on_part: &mut dyn FnMut(&PartContribution)| {
                on_part(&PartContribution {
                    name,
                    kind: PartKind::Derivatives,
                    half: Half::Whole,
                    force_body_n: f.force_body_n,
                    moment_body_n_m: f.moment_body_n_m,
                    arm_body_m: Vector3::zeros(),
                    area_m2: self.area_m2,
                    downwash_rad: None,
                });
                f
            };
        match &self.kind {
            Kind::Tables(t) => Ok(whole("tables", t.forces(air, c), on_part)),
            Kind::Derivatives(d) => Ok(whole("stability derivatives", d.forces(air, c), on_part)),
            Kind::Surfaces(s) => s.forces_by_part(air, c, policy, on_part),
        }
    }

    /// Maximum lift coefficient of the aircraft if known (derivatives: `CL_max`; surfaces:
    /// the wing polar's CL_max corrected for finite span — an estimate for stall speeds).
    pub fn cl_max(&self) -> Option<f64> {
        match &self.kind {
            Kind::Derivatives(d) => d.cl_max(),
            Kind::Surfaces(s) => s.cl_max_estimate(),
            Kind::Tables(_) => None,
        }
    }
}

fn check_air(air: &AirState) -> Result<(), AeroError> {
    let vals = [
        air.airspeed_m_s,
        air.alpha_rad,
        air.beta_rad,
        air.p_rad_s,
        air.q_rad_s,
        air.r_rad_s,
        air.alpha_dot_rad_s,
        air.density_kg_m3,
    ];
    if vals.iter().any(|v| !v.is_finite()) {
        return Err(AeroError::InvalidState("non-finite value".into()));
    }
    if air.airspeed_m_s <= 0.0 {
        return Err(AeroError::InvalidState(format!(
            "airspeed {} m/s must be positive",
            air.airspeed_m_s
        )));
    }
    if air.density_kg_m3 <= 0.0 {
        return Err(AeroError::InvalidState(format!(
            "density {} kg/m^3 must be positive",
            air.density_kg_m3
        )));
    }
    Ok(())
}

/// One-shot evaluation (builds the model each call; use [`AeroModel`] in loops). Polars are
/// clamped at the edge of their tables and the result says so.
pub fn aero_forces(ac: &Aircraft, air: &AirState, c: &Controls) -> Result<AeroForces, AeroError> {
    AeroModel::new(ac)?.forces(air, c, OutOfRange::Clamp)
}

/// Rotation of a stability-axis vector into body axes (stability axes = body axes turned by
/// α about y): v_b = (cos α·v_x − sin α·v_z, v_y, sin α·v_x + cos α·v_z).
pub fn stability_to_body(alpha_rad: f64, v: &Vector3<f64>) -> Vector3<f64> {
    let (sa, ca) = alpha_rad.sin_cos();
    Vector3::new(ca * v.x - sa * v.z, v.y, sa * v.x + ca * v.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn air(alpha: f64, beta: f64) -> AirState {
        AirState {
            airspeed_m_s: 100.0,
            alpha_rad: alpha,
            beta_rad: beta,
            p_rad_s: 0.0,
            q_rad_s: 0.0,
            r_rad_s: 0.0,
            alpha_dot_rad_s: 0.0,
            density_kg_m3: 1.0,
            speed_of_sound_m_s: 340.0,
            kinematic_viscosity_m2_s: 1.5e-5,
            altitude_m: 0.0,
        }
    }

    #[test]
    fn lift_drag_side_roundtrip() {
        let a = air(0.1, 0.05);
        let (sa, ca) = a.alpha_rad.sin_cos();
        let (sb, cb) = a.beta_rad.sin_cos();
        let (l, d, y) = (1000.0, 80.0, -30.0);
        let f = -d * Vector3::new(ca * cb, sb, sa * cb)
            + y * Vector3::new(0.0, 1.0, 0.0)
            + l * Vector3::new(sa, 0.0, -ca);
        let af = AeroForces {
            force_body_n: f,
            moment_body_n_m: Vector3::zeros(),
            clamped: false,
            alpha_clamped: false,
            stalled: false,
        };
        let (l2, d2, y2) = af.lift_drag_side_n(&a);
        assert!((l2 - l).abs() < 1e-9 && (d2 - d).abs() < 1e-9 && (y2 - y).abs() < 1e-9);
    }

    #[test]
    fn stability_axes() {
        // Stability x is the projection of the airspeed on the symmetry plane.
        let a: f64 = 0.2;
        let xs = stability_to_body(a, &Vector3::new(1.0, 0.0, 0.0));
        assert!((xs - Vector3::new(a.cos(), 0.0, a.sin())).norm() < 1e-15);
    }

    #[test]
    fn bad_air_is_an_error() {
        let mut a = air(0.0, 0.0);
        a.airspeed_m_s = 0.0;
        assert!(check_air(&a).is_err());
        a.airspeed_m_s = f64::NAN;
        assert!(check_air(&a).is_err());
    }
}
