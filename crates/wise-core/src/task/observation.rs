//! The observation vector: normalised physical quantities (value / scale), clipped to ±10.

use crate::dynamics::Model;
use crate::hydro::hull::lowest_point_height;
use crate::state::{earth_velocity, StateVector, ELEVATOR, H, Q, THETA, THROTTLE, U, W};

/// Length of the observation vector.
pub const OBS_DIM: usize = 14;
/// Largest |entry| of an observation (entries are clipped to it).
pub const OBS_CLIP: f64 = 10.0;

/// Names of the entries.
pub const OBS_NAMES: [&str; OBS_DIM] = [
    "u",
    "w",
    "theta",
    "q",
    "height",
    "climb_rate",
    "wing_height_over_chord",
    "airspeed",
    "throttle",
    "elevator",
    "hull_clearance",
    "target_height",
    "height_error",
    "time_fraction",
];
/// Units of the entries before scaling.
pub const OBS_UNITS: [&str; OBS_DIM] = [
    "m/s", "m/s", "rad", "rad/s", "m", "m/s", "1", "m/s", "1", "rad", "m", "m", "m", "1",
];
/// Scales: the observation is value / scale.
pub const OBS_SCALES: [f64; OBS_DIM] = [40.0, 5.0, 0.25, 0.5, 3.0, 3.0, 0.5, 40.0, 1.0, 0.4, 1.0, 3.0, 1.0, 1.0];

/// The observation of a craft at `s` with target height `target` (m) at `t / limit`.
pub fn observe(model: &Model, s: &StateVector, target: f64, time_fraction: f64) -> [f64; OBS_DIM] {
    let craft = &*model.craft;
    let (_, climb) = earth_velocity(s);
    let (st, ct) = s[THETA].sin_cos();
    let ua = s[U] + model.env.head_wind * ct;
    let wa = s[W] + model.env.head_wind * st;
    let clearance = lowest_point_height(&craft.keel_corners, s[H], st, ct);
    let raw = [
        s[U],
        s[W],
        s[THETA],
        s[Q],
        s[H],
        climb,
        craft.wing_height_sc(s[H], st, ct) / craft.chord,
        (ua * ua + wa * wa).sqrt(),
        s[THROTTLE],
        s[ELEVATOR],
        clearance,
        target,
        s[H] - target,
        time_fraction,
    ];
    let mut o = [0.0; OBS_DIM];
    for i in 0..OBS_DIM {
        o[i] = (raw[i] / OBS_SCALES[i]).clamp(-OBS_CLIP, OBS_CLIP);
    }
    o
}

/// Lowest hull point above the calm water, m (negative: in the water).
#[inline]
pub fn hull_clearance(model: &Model, s: &StateVector) -> f64 {
    let (st, ct) = s[THETA].sin_cos();
    lowest_point_height(&model.craft.keel_corners, s[H], st, ct)
}
