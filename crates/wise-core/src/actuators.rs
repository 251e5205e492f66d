//! Actuators: the throttle (engine lag and slew rate) and the elevator servo (time
//! constant, rate and deflection limits). Each is a first-order lag whose rate is
//! clamped: ẏ = clamp((y_cmd − y)/τ, −r, r), with the command clamped to its limits.

use crate::craft::config::{ActuatorConfig, PropulsionConfig};

/// Actuator dynamics of a craft.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuators {
    /// Engine time constant, s.
    pub throttle_time_constant: f64,
    /// Largest throttle rate, 1/s.
    pub throttle_rate: f64,
    /// Elevator limits, rad (nose-up limit is negative).
    pub elevator_min: f64,
    /// Nose-down limit, rad.
    pub elevator_max: f64,
    /// Largest elevator rate, rad/s.
    pub elevator_rate: f64,
    /// Servo time constant, s.
    pub elevator_time_constant: f64,
}

impl Actuators {
    /// From validated configuration sections.
    pub fn from_config(a: &ActuatorConfig, p: &PropulsionConfig) -> Self {
        Actuators {
            throttle_time_constant: p.engine_time_constant_s,
            throttle_rate: a.throttle_rate_per_s,
            elevator_min: a.elevator_min_deg.to_radians(),
            elevator_max: a.elevator_max_deg.to_radians(),
            elevator_rate: a.elevator_rate_deg_s.to_radians(),
            elevator_time_constant: a.elevator_time_constant_s,
        }
    }

    /// Clamp a throttle command to [0, 1].
    #[inline]
    pub fn clamp_throttle(&self, cmd: f64) -> f64 {
        cmd.clamp(0.0, 1.0)
    }

    /// Clamp an elevator command to the deflection limits.
    #[inline]
    pub fn clamp_elevator(&self, cmd: f64) -> f64 {
        cmd.clamp(self.elevator_min, self.elevator_max)
    }

    /// Rate of the throttle setting.
    #[inline]
    pub fn throttle_rate_of(&self, state: f64, cmd: f64) -> f64 {
        ((self.clamp_throttle(cmd) - state) / self.throttle_time_constant)
            .clamp(-self.throttle_rate, self.throttle_rate)
    }

    /// Rate of the elevator deflection.
    #[inline]
    pub fn elevator_rate_of(&self, state: f64, cmd: f64) -> f64 {
        ((self.clamp_elevator(cmd) - state) / self.elevator_time_constant)
            .clamp(-self.elevator_rate, self.elevator_rate)
    }
}
