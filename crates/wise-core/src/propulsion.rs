//! Propeller thrust and the engine's lag.
//!
//! Two thrust laws, chosen by the craft file:
//!
//! - the paper's (eqs. 29–30), T = η P /(V + V_s): static thrust η P / V_s, and T V → η P only
//!   as V → ∞ (at V = V_s half the power is lost);
//! - Rankine–Froude momentum theory of an actuator disk of area A (McCormick, *Aerodynamics,
//!   Aeronautics and Flight Mechanics*, 2nd ed. 1995, §6.2; Glauert 1935): the power η P goes
//!   into the slipstream, η P = T (V + v), with T = 2 ρ A v (V + v) and v the induced velocity
//!   at the disk. Static thrust (2ρA)^{1/3} (ηP)^{2/3}; T → η P / V at speed. η plays the part
//!   of the figure of merit (profile and swirl losses).

use crate::craft::config::PropulsionConfig;

/// How thrust falls with speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ThrustLaw {
    /// The paper's T = η P /(V + V_s), with V_s in m/s.
    Paper {
        /// V_s, m/s.
        speed_constant: f64,
    },
    /// Momentum theory of an actuator disk of this total area, m².
    ActuatorDisk {
        /// A, m².
        disk_area: f64,
    },
}

/// Most Newton steps of the momentum equation: from the upper bound it starts at, the error after
/// six is below 1e-12 of v over 0 ≤ V ≤ 100 m/s for any craft file's disk loading; it stops sooner
/// once a step is below 1e-12 of v (the next would be at rounding).
pub(crate) const MOMENTUM_NEWTON_STEPS: usize = 6;

/// The engine and propellers of a craft.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Propulsion {
    /// η P at full throttle, W.
    pub power: f64,
    /// The thrust law.
    pub law: ThrustLaw,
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
            law: match (c.disk_area_m2, c.speed_constant_ms) {
                (Some(disk_area), _) => ThrustLaw::ActuatorDisk { disk_area },
                (None, v) => ThrustLaw::Paper {
                    speed_constant: v.unwrap_or(f64::INFINITY),
                },
            },
            thrust_z: c.thrust_z_m,
            thrust_angle: c.thrust_angle_deg.to_radians(),
            thrust_angle_sin_cos: c.thrust_angle_deg.to_radians().sin_cos(),
            time_constant: c.engine_time_constant_s,
        }
    }

    /// Thrust, N, at throttle setting `throttle` ∈ [0, 1], forward airspeed `v` (m/s) and air
    /// density `rho` (kg/m³): the throttle scales the power. Without air (ρ ≤ 0) the actuator
    /// disk gives nothing and the paper's law its static value.
    #[inline]
    pub fn thrust(&self, throttle: f64, v: f64, rho: f64) -> f64 {
        self.thrust_at_power(throttle, 1.0, v, rho)
    }

    /// [`Propulsion::thrust`] of an engine whose power is `power_factor` times the file's
    /// (domain randomisation, [`crate::variation`]; 1 gives `thrust` bit for bit).
    #[inline]
    pub fn thrust_at_power(&self, throttle: f64, power_factor: f64, v: f64, rho: f64) -> f64 {
        let p = throttle.clamp(0.0, 1.0) * self.power * power_factor;
        let v = v.max(0.0);
        match self.law {
            // The paper's law knows no density; without air it gives the static thrust.
            ThrustLaw::Paper { speed_constant } => p / (if rho > 0.0 { v } else { 0.0 } + speed_constant),
            ThrustLaw::ActuatorDisk { disk_area } => {
                let k = 2.0 * rho * disk_area;
                if p <= 0.0 || k <= 0.0 {
                    return 0.0;
                }
                // f(w) = k w (V + w)² − P is increasing and convex in w ≥ 0, and both the static
                // induced velocity (P/k)^{1/3} and P/(k V²) bound its root from above, so Newton
                // from the smaller of the two falls monotonically onto it.
                // The smaller bound without a cube root where it is not the smaller:
                // P/(k V²) < (P/k)^{1/3} exactly when P/k < V³ (flight and fast planing).
                let pk = p / k;
                let mut w = if v > 0.0 && pk < v * v * v {
                    pk / (v * v)
                } else {
                    pk.cbrt()
                };
                for _ in 0..MOMENTUM_NEWTON_STEPS {
                    let s = v + w;
                    let f = k * w * s * s - p;
                    let df = k * s * (s + 2.0 * w);
                    let step = f / df;
                    w -= step;
                    // Quadratic convergence: a step this small leaves w at its root to rounding.
                    if step.abs() <= 1e-12 * w {
                        break;
                    }
                }
                p / (v + w)
            }
        }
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
            law: ThrustLaw::Paper { speed_constant: 30.0 },
            thrust_z: -1.0,
            thrust_angle: 0.0,
            thrust_angle_sin_cos: (0.0, 1.0),
            time_constant: 1.0,
        };
        assert!((p.thrust(1.0, 0.0, 1.225) - 8e5 / 30.0).abs() < 1e-9);
        assert!((p.thrust(1.0, 1e-12, 1.225) - p.thrust(1.0, 0.0, 1.225)).abs() < 1e-6);
        assert!(p.thrust(1.0, 40.0, 1.225) < p.thrust(1.0, 20.0, 1.225));
        assert_eq!(p.thrust(0.0, 10.0, 1.225), 0.0);
        let (fx, fz, m) = p.force(1000.0);
        assert_eq!((fx, fz, m), (1000.0, 0.0, -1000.0));
    }

    #[test]
    fn momentum_theory_balances_power_and_momentum() {
        let (rho, area, power) = (1.225, 12.0, 8e5);
        let p = Propulsion {
            power,
            law: ThrustLaw::ActuatorDisk { disk_area: area },
            thrust_z: 0.0,
            thrust_angle: 0.0,
            thrust_angle_sin_cos: (0.0, 1.0),
            time_constant: 1.0,
        };
        // Static thrust in closed form (McCormick 1995, eq. 6.19): T0 = (2 ρ A)^{1/3} P^{2/3}.
        let t0 = (2.0 * rho * area).cbrt() * power.powf(2.0 / 3.0);
        assert!((p.thrust(1.0, 0.0, rho) / t0 - 1.0).abs() < 1e-12);
        let mut prev = f64::INFINITY;
        for i in 0..=100 {
            let v = i as f64;
            let t = p.thrust(1.0, v, rho);
            // Both equations hold: T = 2 ρ A w (V + w) with w from the power balance P = T (V + w).
            let w = power / t - v;
            assert!((2.0 * rho * area * w * (v + w) / t - 1.0).abs() < 1e-10, "V = {v}");
            assert!(t < prev && t * v < power, "V = {v}");
            prev = t;
        }
        // Half throttle is half the power, and no air gives no thrust.
        let half = p.thrust(0.5, 20.0, rho);
        let w = 0.5 * power / half - 20.0;
        assert!((2.0 * rho * area * w * (20.0 + w) / half - 1.0).abs() < 1e-10);
        assert_eq!(p.thrust(1.0, 20.0, 0.0), 0.0);
    }

    /// The root of k w (V + w)² = P by bisection on [0, (P/k)^{1/3}] (f increasing there, the
    /// static induced velocity above the root), to the last bit.
    fn induced_velocity_by_bisection(k: f64, power: f64, v: f64) -> f64 {
        let (mut lo, mut hi) = (0.0_f64, (power / k).cbrt() * (1.0 + 1e-12));
        while hi - lo > 1e-15 * hi {
            let mid = 0.5 * (lo + hi);
            if k * mid * (v + mid) * (v + mid) > power {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    }

    #[test]
    fn the_iteration_meets_bisection_at_every_throttle_and_speed() {
        let (rho, area) = (1.225, 10.0);
        let p = Propulsion {
            power: 1.6e6,
            law: ThrustLaw::ActuatorDisk { disk_area: area },
            thrust_z: 0.0,
            thrust_angle: 0.0,
            thrust_angle_sin_cos: (0.0, 1.0),
            time_constant: 1.0,
        };
        let k = 2.0 * rho * area;
        let mut worst: f64 = 0.0;
        // Both starts: P/(k V²) at speed, the static value at and near rest.
        for throttle in [1e-6, 0.01, 0.1, 0.3, 0.5, 0.8, 1.0] {
            for v in [
                0.0, 1e-9, 1e-3, 0.5, 2.0, 5.0, 10.0, 20.0, 30.0, 38.0, 45.0, 60.0, 80.0, 120.0,
            ] {
                let power = throttle * p.power;
                let w = induced_velocity_by_bisection(k, power, v);
                let t = p.thrust(throttle, v, rho);
                let err = (t / (power / (v + w)) - 1.0).abs();
                worst = worst.max(err);
                assert!(
                    err < 1e-13,
                    "throttle {throttle}, V = {v}: {t} N, relative error {err:e}"
                );
            }
        }
        println!("largest relative difference from bisection {worst:e}");
    }
}
