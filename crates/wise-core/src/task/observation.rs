//! The observation vector: normalised physical quantities (value / scale), clipped to ±10.

use crate::dynamics::Model;
use crate::hydro::hull::lowest_point_height;
use crate::state::{earth_velocity, StateVector, ELEVATOR, H, Q, THETA, THROTTLE, U, W, X};
use crate::weather::{air_relative_velocity, hull_water_plane, station, Local};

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

/// Physical quantities of a craft's state that the observation, the pictures and the
/// hull's regime use, computed in one place. Over waves the heights are above the local
/// surface and the airspeed is through the moving air ([`quantities_in`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantities {
    /// Lowest hull point above the water surface, m (negative: in the water).
    pub hull_clearance: f64,
    /// Height of the wing's reference point over the water surface under it (the mean
    /// over the chord), over the chord: h/c.
    pub wing_height_over_chord: f64,
    /// Airspeed, m/s.
    pub airspeed: f64,
    /// Ground speed dx/dt, m/s.
    pub ground_speed: f64,
    /// Climb rate dh/dt, m/s.
    pub climb_rate: f64,
    /// Speed coefficient C_v = max(dx/dt, 0)/√(g b) of the hull.
    pub cv: f64,
}

/// The [`Quantities`] of a craft at `s` over calm water in still air.
pub fn quantities(model: &Model, s: &StateVector) -> Quantities {
    quantities_in(model, s, &Local::CALM)
}

/// The [`Quantities`] of a craft at `s` in the weather `local` sees: the hull's clearance
/// over the local surface ([`hull_clearance_in`]), the wing's height over the sea's mean under
/// its chord (what its ground effect sees), the airspeed through the wind and gust at the
/// wing's height (what its aerodynamics sees; [`crate::dynamics::Model::forces_in`]).
pub fn quantities_in(model: &Model, s: &StateVector, local: &Local<'_>) -> Quantities {
    let craft = &*model.craft;
    let (v, climb) = earth_velocity(s);
    let (st, ct) = s[THETA].sin_cos();
    let wing_height = craft.wing_height_sc(s[H], st, ct);
    let (ua, wa) = air_relative_velocity(s, st, ct, model.env.head_wind, local, wing_height);
    Quantities {
        hull_clearance: clearance_sc(model, s, st, ct, local),
        wing_height_over_chord: (wing_height - local.elevation_under_wing(craft, s[X], st, ct)) / craft.chord(),
        airspeed: (ua * ua + wa * wa).sqrt(),
        ground_speed: v,
        climb_rate: climb,
        cv: v.max(0.0) / (model.env.gravity * craft.hull.beam).sqrt(),
    }
}

/// The observation of a craft at `s` with target height `target` (m) at `t / limit`, over
/// calm water in still air.
pub fn observe(model: &Model, s: &StateVector, target: f64, time_fraction: f64) -> [f64; OBS_DIM] {
    observe_in(model, s, &Local::CALM, target, time_fraction)
}

/// [`observe`] in the weather `local` sees ([`quantities_in`]). The height, the target and
/// the height error stay above the mean water level: the task holds a height, not a wave's
/// contour.
pub fn observe_in(
    model: &Model,
    s: &StateVector,
    local: &Local<'_>,
    target: f64,
    time_fraction: f64,
) -> [f64; OBS_DIM] {
    scaled(&physical_in(model, s, local, target, time_fraction))
}

/// The observation's entries in their units ([`OBS_UNITS`]), before scaling: what
/// [`observe_in`] scales, and what the sensors ([`super::sensors`]) delay and perturb.
pub fn physical_in(
    model: &Model,
    s: &StateVector,
    local: &Local<'_>,
    target: f64,
    time_fraction: f64,
) -> [f64; OBS_DIM] {
    let k = quantities_in(model, s, local);
    [
        s[U],
        s[W],
        s[THETA],
        s[Q],
        s[H],
        k.climb_rate,
        k.wing_height_over_chord,
        k.airspeed,
        s[THROTTLE],
        s[ELEVATOR],
        k.hull_clearance,
        target,
        s[H] - target,
        time_fraction,
    ]
}

/// The observation of physical entries `raw`: each divided by its scale, clipped to ±[`OBS_CLIP`].
#[inline]
pub fn scaled(raw: &[f64; OBS_DIM]) -> [f64; OBS_DIM] {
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

/// Lowest hull point above the water surface `local` sees, m (negative: in the water): the
/// least height of the keel's corners over the surface at their own stations (over calm water
/// [`hull_clearance`]). Between corners the keel is straight and the surface is taken as
/// straight too, which holds for waves long against the hull (the sea states of the tasks).
#[inline]
pub fn hull_clearance_in(model: &Model, s: &StateVector, local: &Local<'_>) -> f64 {
    let (st, ct) = s[THETA].sin_cos();
    clearance_sc(model, s, st, ct, local)
}

/// [`hull_clearance_in`] with sinθ and cosθ of the state given.
#[inline]
pub fn clearance_sc(model: &Model, s: &StateVector, st: f64, ct: f64, local: &Local<'_>) -> f64 {
    let corners = &model.craft.keel_corners;
    match local.sea {
        None => lowest_point_height(corners, s[H], st, ct),
        Some(sea) => corners
            .iter()
            .map(|&(x, z)| s[H] + x * st - z * ct - sea.elevation(station(s, x, z, st, ct), local.t))
            .fold(f64::INFINITY, f64::min),
    }
}

/// The water the whole hull meets over waves, as the task judges it: the slope of the sea's
/// mean plane under the keel (rad, positive rising towards +x) and the vertical velocity of its
/// water (m/s, up) ([`crate::weather::hull_water_plane`], what the `planing` and `hydrostatic`
/// hulls meet). A wave shorter than the hull tilts this plane little, as it tilts the hull
/// little; the slope at one point grows with the spectrum's tail and would judge a craft at
/// rest in a small sea as diving. `None` over calm water.
/// sinθ and cosθ of the state are given.
pub fn hull_water_line(model: &Model, s: &StateVector, st: f64, ct: f64, local: &Local<'_>) -> Option<(f64, f64)> {
    let (k, _) = hull_water_plane(&model.craft, s, st, ct, local)?;
    Some((k.slope.atan(), k.w))
}
