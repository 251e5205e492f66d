//! The state vector of one craft and the controls applied to it.
//!
//! Layout (all SI, angles in radians):
//!
//! | index | name       | unit  | meaning                                           |
//! |-------|------------|-------|---------------------------------------------------|
//! | 0     | `x`        | m     | distance along the water, Earth frame             |
//! | 1     | `h`        | m     | height of the CG above the calm mean water level  |
//! | 2     | `u`        | m/s   | body-axis forward velocity (over the Earth)       |
//! | 3     | `w`        | m/s   | body-axis downward velocity (over the Earth)      |
//! | 4     | `theta`    | rad   | pitch angle, positive nose up                     |
//! | 5     | `q`        | rad/s | pitch rate                                        |
//! | 6     | `throttle` | 1     | engine power setting actually reached, [0, 1]     |
//! | 7     | `elevator` | rad   | elevator deflection reached, positive trailing edge down |

use nalgebra::SVector;

/// Number of entries in a state vector.
pub const STATE_DIM: usize = 8;
/// Number of control inputs (throttle command, elevator command).
pub const CONTROL_DIM: usize = 2;

/// The state of one craft; see the module documentation for the layout.
pub type StateVector = SVector<f64, STATE_DIM>;

/// Index of `x` in a [`StateVector`].
pub const X: usize = 0;
/// Index of `h`.
pub const H: usize = 1;
/// Index of `u`.
pub const U: usize = 2;
/// Index of `w`.
pub const W: usize = 3;
/// Index of `theta`.
pub const THETA: usize = 4;
/// Index of `q`.
pub const Q: usize = 5;
/// Index of the throttle reached.
pub const THROTTLE: usize = 6;
/// Index of the elevator deflection reached.
pub const ELEVATOR: usize = 7;

/// Names of the state entries, in order.
pub const STATE_NAMES: [&str; STATE_DIM] = ["x", "h", "u", "w", "theta", "q", "throttle", "elevator"];

/// Commands to the actuators, held constant over a control step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Controls {
    /// Throttle command, 1 = full power. Clamped to [0, 1] by the engine model.
    pub throttle: f64,
    /// Elevator command, rad, positive trailing edge down (nose down). Clamped to the
    /// craft's deflection limits by the actuator model.
    pub elevator: f64,
}

impl Controls {
    /// Controls from a throttle command and an elevator command in radians.
    pub fn new(throttle: f64, elevator: f64) -> Self {
        Controls { throttle, elevator }
    }
}

/// Build a state vector from its physical entries; actuators start at the given settings.
pub fn state(x: f64, h: f64, u: f64, w: f64, theta: f64, q: f64, throttle: f64, elevator: f64) -> StateVector {
    StateVector::from([x, h, u, w, theta, q, throttle, elevator])
}

/// Earth-frame velocity (ẋ, ḣ) of a state: ẋ = u cosθ + w sinθ, ḣ = u sinθ − w cosθ.
#[inline]
pub fn earth_velocity(s: &StateVector) -> (f64, f64) {
    let (st, ct) = s[THETA].sin_cos();
    (s[U] * ct + s[W] * st, s[U] * st - s[W] * ct)
}
