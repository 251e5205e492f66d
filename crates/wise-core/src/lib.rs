//! # wise-core
//!
//! Longitudinal (3-DOF) dynamics of wing-in-surface-effect craft on and over the water:
//! ground-effect aerodynamics, hydrostatics by section integration, Savitsky planing with
//! Schoenherr friction, propeller thrust and actuator dynamics, integrated by RK4.
//!
//! Units are SI throughout; angles are radians except inside empirical fits written in
//! degrees. Body axes: x forward, z down, origin at the CG; pitch θ positive nose up;
//! height h is the CG above the calm water.
//!
//! Modules, each with one job:
//! - [`craft`]: the craft file (TOML), its validation, presets, and the built [`Craft`];
//! - [`aero`]: aerodynamic models behind one interface;
//! - [`hydro`]: hydrostatics, planing, friction, damping;
//! - [`propulsion`], [`actuators`]: thrust and the actuator lags;
//! - [`dynamics`]: forces and the state derivative;
//! - [`integrator`]: RK4 and the adaptive reference;
//! - [`kernel`]: the SIMD kernel of the free-flight regime over lanes of craft;
//! - [`trim`], [`linearize`], [`report`]: steady flight, Jacobians, the stability report;
//! - [`sea`], [`wind`]: waves and the air near the surface;
//! - [`weather`]: one craft's sea and wind over its episode, and what its equations see;
//! - [`variation`]: one craft's departure from its file over an episode (domain randomisation);
//! - [`batch`]: many craft stepped in parallel, with per-craft random streams and weather;
//! - [`scenario`]: the paper's scripted take-off;
//! - [`task`]: the reinforcement-learning tasks (observations, rewards, episodes).

pub mod actuators;
pub mod aero;
pub mod batch;
pub mod craft;
pub mod dynamics;
pub mod environment;
pub mod error;
pub mod files;
pub mod hydro;
pub mod integrator;
pub mod interp;
pub mod kernel;
pub mod linearize;
pub mod mppi;
pub mod propulsion;
pub mod report;
pub mod scenario;
pub mod sea;
pub mod smooth;
pub mod snapshot;
pub mod state;
pub mod task;
pub mod trim;
pub mod variation;
pub mod weather;
pub mod wind;

pub use craft::{Craft, CraftConfig};
pub use dynamics::{ForceBreakdown, Model, FORCE_NAMES};
pub use environment::Environment;
pub use error::{Result, WiseError};
pub use hydro::HydroMethod;
pub use state::{Controls, StateVector, STATE_DIM, STATE_NAMES};
