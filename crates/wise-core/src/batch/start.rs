//! Sampled initial conditions: a static float at rest with small random perturbations.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::craft::Craft;
use crate::state::{state, StateVector};

/// Uniform perturbations about the static float at rest, each in [−a, a].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartDistribution {
    /// Height perturbation amplitude, m. Default 0.02.
    pub height_m: f64,
    /// Pitch perturbation amplitude, rad. Default 0.5°.
    pub pitch_rad: f64,
    /// Forward speed amplitude, m/s (the speed is |perturbation|). Default 0.
    pub speed_ms: f64,
    /// Pitch-rate amplitude, rad/s. Default 0.
    pub pitch_rate_rads: f64,
}

impl Default for StartDistribution {
    fn default() -> Self {
        StartDistribution {
            height_m: 0.02,
            pitch_rad: 0.5f64.to_radians(),
            speed_ms: 0.0,
            pitch_rate_rads: 0.0,
        }
    }
}

impl StartDistribution {
    /// Draw one start for `craft` from `rng` (always four draws, in a fixed order).
    pub fn sample(&self, craft: &Craft, rng: &mut ChaCha8Rng) -> StateVector {
        let f = craft.static_float;
        let mut u = || 2.0 * rng.random::<f64>() - 1.0;
        let (dh, dt, dv, dq) = (u(), u(), u(), u());
        state(
            0.0,
            f.height + self.height_m * dh,
            (self.speed_ms * dv).abs(),
            0.0,
            f.pitch + self.pitch_rad * dt,
            self.pitch_rate_rads * dq,
            0.0,
            0.0,
        )
    }
}
