//! One control step of a craft: RK4 over the body's states with the actuators on their exact
//! paths ([`crate::actuators::LagPath`]), and the longer step of free flight.
//!
//! **The actuators.** Each RK4 step of `h` takes the throttle and the elevator at its stage
//! times (0, h/2, h/2, h) and at its end from their closed-form paths under the held commands,
//! and RK4 integrates the other six states with them as a known input. The actuators are
//! decoupled from the body (their rates depend on their own state and the command only), so
//! this is exact for them and leaves RK4 the body's modes alone.
//!
//! **The flight step.** While the hull is clear of calm water, the control step is flown in
//! [`flight_substeps`] RK4 steps, each up to [`FLIGHT_STEP_FACTOR`] physics steps long; the
//! water's forces are where the equations lose smoothness (the wetted length and the regime
//! blends are only once differentiable), and the step study measured the longer step holding
//! the same error bound in flight (README, *The integration step*). The flight step is tried
//! when the craft starts at least [`FLIGHT_START_CLEARANCE`] clear of the water; it is kept
//! when no stage state of it touches the water, and otherwise the control step is flown again
//! in `substeps` steps of `dt` from the start.

use crate::actuators::Actuators;
use crate::state::{Controls, StateVector};

/// How many physics steps long the flight step may be: 2 (the step study).
pub const FLIGHT_STEP_FACTOR: usize = 2;

/// Least height of the hull's lowest point above calm water, m, at which a control step may
/// start with the flight step: 1 µm, so that the SIMD kernel, whose sines can differ from the
/// scalar path's by an ulp, groups craft exactly as the scalar path decides
/// ([`crate::kernel::FlightConstants::regime`]).
pub const FLIGHT_START_CLEARANCE: f64 = 1e-6;

/// RK4 steps of a control step of `substeps` physics steps in free flight: ⌈substeps /
/// [`FLIGHT_STEP_FACTOR`]⌉, so that each is at most [`FLIGHT_STEP_FACTOR`] physics steps long
/// (1 at the default 2).
#[inline]
pub fn flight_substeps(substeps: usize) -> usize {
    substeps.div_ceil(FLIGHT_STEP_FACTOR)
}

/// One RK4 step of `h` s from `y` at `t0` s into the control step for ẏ = f(t, y) (t the
/// time into the control step), the actuators on their exact paths from `y` under `c`, and
/// whether `clear` held at all four stage states.
#[inline]
fn rk4_actuated(
    f: &impl Fn(f64, &StateVector) -> StateVector,
    clear: Option<&dyn Fn(&StateVector) -> bool>,
    act: &Actuators,
    c: &Controls,
    y: &StateVector,
    t0: f64,
    h: f64,
) -> (StateVector, bool) {
    let paths = act.paths(y, c);
    let ok = |s: &StateVector| clear.is_none_or(|clear| clear(s));
    let k1 = f(t0, y);
    let mut y2 = y + k1 * (0.5 * h);
    paths.set(&mut y2, 0.5 * h);
    let k2 = f(t0 + 0.5 * h, &y2);
    let mut y3 = y + k2 * (0.5 * h);
    paths.set(&mut y3, 0.5 * h);
    let k3 = f(t0 + 0.5 * h, &y3);
    let mut y4 = y + k3 * h;
    paths.set(&mut y4, h);
    let k4 = f(t0 + h, &y4);
    let mut out = y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    paths.set(&mut out, h);
    (out, ok(y) && ok(&y2) && ok(&y3) && ok(&y4))
}

/// `substeps` RK4 steps of `dt` s from `y` for ẏ = f(t, y) with the actuators `act` on their
/// exact paths under the commands `c` held (module docs); no flight step.
#[inline]
pub fn rk4_steps(
    f: impl Fn(f64, &StateVector) -> StateVector,
    act: &Actuators,
    c: &Controls,
    y: &StateVector,
    dt: f64,
    substeps: usize,
) -> StateVector {
    let mut s = *y;
    for k in 0..substeps {
        s = rk4_actuated(&f, None, act, c, &s, dt * k as f64, dt).0;
    }
    s
}

/// The flight step of a control step of `substeps` physics steps of `dt` s from `y` (module
/// docs): [`flight_substeps`] RK4 steps, `None` when `clear` fails at one of their stage states
/// or the flight step is no longer than the physics steps (`substeps` = 1).
#[inline]
pub fn flight_step(
    f: impl Fn(f64, &StateVector) -> StateVector,
    clear: &dyn Fn(&StateVector) -> bool,
    act: &Actuators,
    c: &Controls,
    y: &StateVector,
    dt: f64,
    substeps: usize,
) -> Option<StateVector> {
    let flight = flight_substeps(substeps);
    if flight >= substeps {
        return None;
    }
    let h = dt * substeps as f64 / flight as f64;
    let mut s = *y;
    for k in 0..flight {
        let (next, stayed_clear) = rk4_actuated(&f, Some(clear), act, c, &s, h * k as f64, h);
        if !stayed_clear {
            return None;
        }
        s = next;
    }
    Some(s)
}

/// One control step of `substeps` physics steps of `dt` s from `y` (module docs): when
/// `clear` is given (the craft starts clear of calm water) the [`flight_step`] if it is kept,
/// otherwise [`rk4_steps`].
#[inline]
pub fn control_step(
    f: impl Fn(f64, &StateVector) -> StateVector,
    clear: Option<&dyn Fn(&StateVector) -> bool>,
    act: &Actuators,
    c: &Controls,
    y: &StateVector,
    dt: f64,
    substeps: usize,
) -> StateVector {
    clear
        .and_then(|clear| flight_step(&f, clear, act, c, y, dt, substeps))
        .unwrap_or_else(|| rk4_steps(f, act, c, y, dt, substeps))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::{state, ELEVATOR, H, THROTTLE, U, X};

    fn actuators() -> Actuators {
        Actuators {
            throttle_time_constant: 0.5,
            throttle_rate: 0.5,
            elevator_min: -0.4,
            elevator_max: 0.4,
            elevator_rate: 0.7,
            elevator_time_constant: 0.05,
        }
    }

    /// A point falling under gravity with its actuators' rates (what RK4 would integrate).
    fn fall(act: &Actuators, c: Controls) -> impl Fn(f64, &StateVector) -> StateVector + '_ {
        move |_, s: &StateVector| {
            let mut d = StateVector::zeros();
            d[X] = s[U];
            d[H] = s[crate::state::W];
            d[crate::state::W] = -9.81;
            d[THROTTLE] = act.throttle_rate_of(s[THROTTLE], c.throttle);
            d[ELEVATOR] = act.elevator_rate_of(s[ELEVATOR], c.elevator);
            d
        }
    }

    #[test]
    fn actuators_end_on_their_closed_form_paths() {
        let act = actuators();
        let c = Controls::new(1.0, -0.3);
        let y = state(0.0, 1.0, 30.0, 0.0, 0.0, 0.0, 0.2, 0.1);
        let out = rk4_steps(fall(&act, c), &act, &c, &y, 0.025, 2);
        let p = act.paths(&y, &c);
        assert!((out[THROTTLE] - p.throttle.at(0.05)).abs() < 1e-15);
        assert!((out[ELEVATOR] - p.elevator.at(0.05)).abs() < 1e-15);
        // The body is integrated as before: x advances by u t exactly (RK4 is exact on it).
        assert!((out[X] - 1.5).abs() < 1e-12);
    }

    #[test]
    fn flight_step_is_kept_when_clear_and_dropped_when_a_stage_touches() {
        let act = actuators();
        let c = Controls::new(0.5, 0.0);
        // Falling from 1 m at 1 m/s: clear for the whole 0.05 s; from 0.04 m it reaches 0 within
        // the step, so the flight step is dropped and two steps of 0.025 s flown instead.
        let above = |s: &StateVector| s[H] >= 0.0;
        for (h0, expect_flight) in [(1.0, true), (0.04, false)] {
            let y = state(0.0, h0, 30.0, -1.0, 0.0, 0.0, 0.5, 0.0);
            let got = control_step(fall(&act, c), Some(&above), &act, &c, &y, 0.025, 2);
            let one = rk4_actuated(&fall(&act, c), None, &act, &c, &y, 0.0, 0.05).0;
            let two = rk4_steps(fall(&act, c), &act, &c, &y, 0.025, 2);
            assert_eq!(got, if expect_flight { one } else { two }, "from h = {h0}");
            // Without `clear` (the craft starts on the water) it is always the physics steps.
            assert_eq!(control_step(fall(&act, c), None, &act, &c, &y, 0.025, 2), two);
        }
    }

    #[test]
    fn flight_substeps_are_at_most_twice_as_long() {
        assert_eq!(flight_substeps(1), 1);
        assert_eq!(flight_substeps(2), 1);
        assert_eq!(flight_substeps(3), 2);
        assert_eq!(flight_substeps(10), 5);
    }
}
