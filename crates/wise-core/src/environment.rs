//! The surroundings of a craft: air, water, gravity and wind.

use serde::{Deserialize, Serialize};

/// Physical constants of the surroundings. All SI.
///
/// The defaults are the ISA sea-level atmosphere and ITTC sea water at 15 °C.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Environment {
    /// Gravitational acceleration, m/s². Default 9.81 (the paper's value).
    pub gravity: f64,
    /// Air density, kg/m³, ≥ 0. Default 1.225 (ISA sea level). 0 removes all air forces.
    pub air_density: f64,
    /// Water density, kg/m³, ≥ 0. Default 1025 (sea water). 0 removes all water forces.
    pub water_density: f64,
    /// Kinematic viscosity of water, m²/s, > 0. Default 1.19e-6 (sea water, 15 °C, ITTC 2011).
    pub water_viscosity: f64,
    /// Steady head wind, m/s (air moving towards −x). Default 0.
    pub head_wind: f64,
}

impl Default for Environment {
    fn default() -> Self {
        Environment {
            gravity: 9.81,
            air_density: 1.225,
            water_density: 1025.0,
            water_viscosity: 1.19e-6,
            head_wind: 0.0,
        }
    }
}

impl Environment {
    /// No air, no water: a vacuum over an empty basin (for free-fall checks).
    pub fn vacuum() -> Self {
        Environment {
            air_density: 0.0,
            water_density: 0.0,
            ..Environment::default()
        }
    }
}
