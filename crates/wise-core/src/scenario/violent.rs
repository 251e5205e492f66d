//! The violent motions a learning policy causes on the tasks' `planing` hull, as the step-size
//! and single-precision studies fly them: each a start state and commands held for a while.

use crate::dynamics::Model;
use crate::state::{state, Controls, StateVector};

/// One motion: a start, the commands held over it, and how long it runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViolentCase {
    /// What it is, for tables.
    pub name: &'static str,
    /// The start state.
    pub start: StateVector,
    /// The commands, held throughout.
    pub controls: Controls,
    /// Length of the run, s.
    pub duration_s: f64,
}

/// The two cases, for `model`'s craft (its static float sets the start heights):
/// - a water impact: level flight at 30 m/s sinking at 3 m/s onto the water from 0.5 m above the
///   float, pitch 4°, throttle idle (0.1), elevator neutral, 8 s (the touchdown, the bounce and
///   the run-out);
/// - porpoising: planing at 22 m/s at the float's height, thrown 3° nose-up of the float's pitch
///   at 20°/s, full throttle, elevator 5° nose-up, 10 s.
pub fn violent_cases(model: &Model) -> [ViolentCase; 2] {
    let float = model.craft.static_float;
    let (pitch0, elevator_up) = (4f64.to_radians(), -5f64.to_radians());
    [
        ViolentCase {
            name: "planing: water impact at 3 m/s sink, 30 m/s",
            start: state(0.0, float.height + 0.5, 30.0, 3.0, pitch0, 0.0, 0.1, 0.0),
            controls: Controls::new(0.1, 0.0),
            duration_s: 8.0,
        },
        ViolentCase {
            name: "planing: porpoising, 22 m/s thrown nose-up at 20 deg/s",
            start: state(
                0.0,
                float.height,
                22.0,
                0.0,
                float.pitch + 3f64.to_radians(),
                20f64.to_radians(),
                1.0,
                elevator_up,
            ),
            controls: Controls::new(1.0, elevator_up),
            duration_s: 10.0,
        },
    ]
}
