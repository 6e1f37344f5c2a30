//! Rocket trajectories over a flat Earth (ENU axes at the launch site): a point mass, or a
//! rigid body (6-DOF) with Barrowman aerodynamics from the geometry; thrust from a RASP
//! curve or a constant-Isp motor, drag C_D(M)·q̄·A, inverse-square gravity, US1976 air, a
//! wind profile; rail, powered, coasting and recovery (parachute) phases with located
//! events; the static margin over the flight; the Tsiolkovsky ΔV budget with gravity and
//! drag losses; Monte Carlo dispersions.
//! Theory and sources: `docs/rocket.md`.

pub mod aero;
pub mod drag;
pub mod dynamics;
pub mod mass;
pub mod motor;

pub use drag::{CdLaw, DragError};
pub use motor::{tsiolkovsky_delta_v_m_s, Motor, MotorError, ThrustLaw};
pub mod flight;
pub mod montecarlo;
pub mod report;

pub use flight::{
    fly, AirModel, Flight, FlightError, FlightEvent, FlightMode, Gravity, RocketModel, RunParams,
    Settings,
};
