//! Propeller thrust (paper eqs. 29–30) and the engine's lag.

use crate::craft::config::PropulsionConfig;

/// The engine and propellers of a craft.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Propulsion {
    /// η P at full throttle, W.
    pub power: f64,
    /// Speed constant V_s of T = η P /(V + V_s), m/s.
    pub speed_constant: f64,
    /// Thrust-line depth below the CG, m.
    pub thrust_z: f64,
    /// Thrust-line inclination to body x, rad, positive up.
    pub thrust_angle: f64,
    /// (sin, cos) of the inclination.
    pub thrust_angle_sin_cos: (f64, f64),
    /// Engine time constant, s.
    pub time_constant: f64,
}

impl Propulsion {
    /// From a validated configuration.
    pub fn from_config(c: &PropulsionConfig) -> Self {
        Propulsion {
            power: c.efficiency * c.power_w,
            speed_constant: c.speed_constant_ms,
            thrust_z: c.thrust_z_m,
            thrust_angle: c.thrust_angle_deg.to_radians(),
            thrust_angle_sin_cos: c.thrust_angle_deg.to_radians().sin_cos(),
            time_constant: c.engine_time_constant_s,
        }
    }

    /// Thrust, N, at throttle setting `throttle` ∈ [0, 1] and forward airspeed `v` (m/s):
    /// static T = ηP/V_s at rest, T = ηP/(V + V_s) moving (continuous at V = 0).
    #[inline]
    pub fn thrust(&self, throttle: f64, v: f64) -> f64 {
        throttle.clamp(0.0, 1.0) * self.power / (v.max(0.0) + self.speed_constant)
    }

    /// Body-axis force (F_x, F_z) and moment M about the CG of a thrust `t`.
    #[inline]
    pub fn force(&self, t: f64) -> (f64, f64, f64) {
        let (s, c) = self.thrust_angle_sin_cos;
        let fx = t * c;
        let fz = -t * s;
        // The thrust acts on its line through (0, thrust_z): M = z F_x − x F_z.
        (fx, fz, self.thrust_z * fx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thrust_law_is_continuous_and_falls_with_speed() {
        let p = Propulsion {
            power: 8e5,
            speed_constant: 30.0,
            thrust_z: -1.0,
            thrust_angle: 0.0,
            thrust_angle_sin_cos: (0.0, 1.0),
            time_constant: 1.0,
        };
        assert!((p.thrust(1.0, 0.0) - 8e5 / 30.0).abs() < 1e-9);
        assert!((p.thrust(1.0, 1e-12) - p.thrust(1.0, 0.0)).abs() < 1e-6);
        assert!(p.thrust(1.0, 40.0) < p.thrust(1.0, 20.0));
        assert_eq!(p.thrust(0.0, 10.0), 0.0);
        let (fx, fz, m) = p.force(1000.0);
        assert_eq!((fx, fz, m), (1000.0, 0.0, -1000.0));
    }
}
