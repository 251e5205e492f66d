//! Actuators: the throttle (engine lag and slew rate) and the elevator servo (time
//! constant, rate and deflection limits). Each is a first-order lag whose rate is
//! clamped: ẏ = clamp((y_cmd − y)/τ, −r, r), with the command clamped to its limits.
//!
//! Under a command held over a step, each lag has a closed-form path ([`LagPath`]): a ramp at
//! the rate limit while the error exceeds rτ, then the exponential decay of a first-order lag
//! (the servo model of Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed.,
//! §3.6, with the rate limit as a saturation). The control step takes the actuators from it
//! rather than from RK4 ([`crate::integrator::control`]): the elevator's 0.05 s time constant
//! is the stiffest mode of the craft, and RK4 at 0.05 s misses its decay by 2 % a step.

use crate::craft::config::{ActuatorConfig, PropulsionConfig};
use crate::state::{Controls, StateVector, ELEVATOR, THROTTLE};

/// The exact path of one rate-limited lag ẏ = clamp((c − y)/τ, −r, r) from y₀ under a command
/// c held: with e₀ = c − y₀, |e(t)| = |e₀| − r t until t₁ = max(0, (|e₀| − rτ)/r), then
/// min(|e₀|, rτ)·e^(−(t − t₁)/τ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LagPath {
    /// The (clamped) command, in the actuator's unit.
    target: f64,
    /// Sign of c − y₀ (+1 at zero).
    sign: f64,
    /// |c − y₀|.
    error: f64,
    /// Rate limit r, unit/s (> 0).
    rate: f64,
    /// Time constant τ, s (> 0).
    time_constant: f64,
    /// End of the ramp t₁, s.
    ramp_end: f64,
    /// |e(t₁)| = min(|e₀|, rτ).
    ramp_end_error: f64,
}

impl LagPath {
    /// The path from `y0` toward `target` for time constant `time_constant` s and rate limit
    /// `rate` unit/s (both > 0, as the craft file's validation holds them).
    #[inline]
    pub fn new(y0: f64, target: f64, time_constant: f64, rate: f64) -> Self {
        let e0 = target - y0;
        let error = e0.abs();
        let knee = rate * time_constant;
        LagPath {
            target,
            sign: if e0 < 0.0 { -1.0 } else { 1.0 },
            error,
            rate,
            time_constant,
            ramp_end: ((error - knee) / rate).max(0.0),
            ramp_end_error: error.min(knee),
        }
    }

    /// The actuator's value `t` s (≥ 0) into the path.
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        let e = if t < self.ramp_end {
            self.error - self.rate * t
        } else {
            self.ramp_end_error * (-(t - self.ramp_end) / self.time_constant).exp()
        };
        self.target - self.sign * e
    }
}

/// The throttle's and the elevator's paths over one step from a state under held commands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorPaths {
    /// The throttle setting's.
    pub throttle: LagPath,
    /// The elevator deflection's, rad.
    pub elevator: LagPath,
}

impl ActuatorPaths {
    /// Set the actuator entries of `y` to their values `t` s into the paths.
    #[inline]
    pub fn set(&self, y: &mut StateVector, t: f64) {
        y[THROTTLE] = self.throttle.at(t);
        y[ELEVATOR] = self.elevator.at(t);
    }
}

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

    /// The exact paths of both actuators from their values in `s` under the commands `c` held
    /// (clamped as the rates clamp them).
    #[inline]
    pub fn paths(&self, s: &StateVector, c: &Controls) -> ActuatorPaths {
        ActuatorPaths {
            throttle: LagPath::new(
                s[THROTTLE],
                self.clamp_throttle(c.throttle),
                self.throttle_time_constant,
                self.throttle_rate,
            ),
            elevator: LagPath::new(
                s[ELEVATOR],
                self.clamp_elevator(c.elevator),
                self.elevator_time_constant,
                self.elevator_rate,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::Dopri5;
    use nalgebra::SVector;

    /// The lag's ODE integrated by Dormand–Prince at 1e-12 (the independent reference).
    fn integrated(y0: f64, target: f64, tau: f64, rate: f64, t: f64) -> f64 {
        let f = |y: &SVector<f64, 1>| SVector::<f64, 1>::new(((target - y[0]) / tau).clamp(-rate, rate));
        let reference = Dopri5 {
            rtol: 1e-12,
            atol: 1e-12,
            max_step: 1e-3,
        };
        let mut stats = Default::default();
        reference.integrate(f, &SVector::<f64, 1>::new(y0), t, &mut stats)[0]
    }

    #[test]
    fn path_matches_the_integrated_lag() {
        // Elevator-like (τ 0.05 s, 40°/s) and throttle-like (τ 0.5 s, 0.5/s) lags, from far
        // (a long ramp), near (no ramp) and at the command, both ways, through the knee.
        for (tau, rate) in [(0.05, 40f64.to_radians()), (0.5, 0.5)] {
            for (y0, target) in [
                (0.0, 0.4),
                (0.4, -0.3),
                (0.1, 0.1 + 0.5 * rate * tau),
                (0.2, 0.2),
                (-0.1, -0.1 - 3.0 * rate * tau),
            ] {
                let path = LagPath::new(y0, target, tau, rate);
                assert!((path.at(0.0) - y0).abs() < 1e-15);
                for t in [0.0125, 0.025, 0.05, 0.1, 0.3, 1.0, 2.5] {
                    let (got, want) = (path.at(t), integrated(y0, target, tau, rate, t));
                    assert!(
                        (got - want).abs() < 1e-10,
                        "τ {tau} r {rate} from {y0} to {target} at {t}: {got} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn path_is_continuous_at_the_knee_and_never_passes_the_command() {
        let path = LagPath::new(0.0, 1.0, 0.5, 0.5);
        let knee = path.ramp_end;
        assert!((knee - 1.5).abs() < 1e-15, "ramp ends when the error is rτ: {knee}");
        assert!((path.at(knee - 1e-9) - path.at(knee + 1e-9)).abs() < 2e-9);
        let mut last = 0.0;
        for i in 0..1000 {
            let y = path.at(i as f64 * 0.01);
            assert!(y >= last && y <= 1.0, "monotone toward the command: {y} after {last}");
            last = y;
        }
    }
}
