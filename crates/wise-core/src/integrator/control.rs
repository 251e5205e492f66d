//! One control step of a craft: RK4 over the body's states with the actuators on their exact
//! paths ([`crate::actuators::LagPath`]), and the longer steps of free flight and of smooth runs
//! on calm water.
//!
//! **The actuators.** Each RK4 step of `h` takes the throttle and the elevator at its stage
//! times (0, h/2, h/2, h) and at its end from their closed-form paths under the held commands,
//! and RK4 integrates the other six states with them as a known input. The actuators are
//! decoupled from the body (their rates depend on their own state and the command only), so
//! this is exact for them and leaves RK4 the body's modes alone.
//!
//! **The long steps.** A control step of `substeps` physics steps may be flown in
//! [`long_substeps`] RK4 steps instead, each up to [`LONG_STEP_FACTOR`] physics steps long (one
//! step of 0.05 s at the defaults), in two ways:
//! - *the flight step*, while the hull is clear of calm water: tried when the craft starts at
//!   least [`FLIGHT_START_CLEARANCE`] clear of the water, kept when no stage state of it touches
//!   the water. The water's forces are where the equations lose smoothness (the wetted length
//!   and the regime blends are only once differentiable); in flight the step study measured the
//!   longer step holding the same error bound (README, *The integration step*).
//! - *the water step*, on calm water: kept when the local error estimate of each of its RK4
//!   steps is within [`WATER_STEP_TOLERANCE`] on every body state. The estimate is that of the
//!   third-order solution embedded in RK4 with one more stage k₅ = f(t + h, y₁) at the step's
//!   end (b̂ = (1/6, 1/3, 1/3, 0, 1/6), which meets the four conditions of order 3; Hairer,
//!   Nørsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., §II.4 on embedded
//!   formulas): y₁ − ŷ₁ = h/6 (k₄ − k₅), an overestimate of RK4's own error. Through a water impact
//!   or porpoising it refuses the step and the physics steps are flown; on a smooth planing run
//!   it keeps nearly every step (the step study: 98–99 % of the water run of a take-off).
//!   The SIMD kernel keeps each craft's k₅ of a kept water step for the next control step's k₁
//!   (the same value: the body's derivative depends on the state alone), so that there a water
//!   step after a kept one costs four evaluations ([`crate::kernel::flight::step_lanes`]); this
//!   scalar path, the reference, evaluates every k₁.
//!
//! Otherwise, or over a sea (whose surface is not the calm plane these tests measure from), the
//! control step is flown in `substeps` steps of `dt` from its start.

use crate::actuators::Actuators;
use crate::state::{Controls, StateVector, STATE_DIM};

/// How many physics steps long the RK4 steps of the flight and water steps may be: 2 (the step
/// study).
pub const LONG_STEP_FACTOR: usize = 2;

/// Least height of the hull's lowest point above calm water, m, at which a control step may
/// start with the flight step: 1 µm, so that the SIMD kernel, whose sines can differ from the
/// scalar path's by an ulp, groups craft exactly as the scalar path decides
/// ([`crate::kernel::FlightConstants::regime`]).
pub const FLIGHT_START_CLEARANCE: f64 = 1e-6;

/// Largest local error estimate of an RK4 step of the water step (module docs), per state
/// entry: 1 µm in x and h, 1 µrad in pitch, 10 µm/s in u and w, 10 µrad/s in the pitch rate;
/// none on the actuators, whose paths are exact. Chosen by the step study (`make study`,
/// README *The integration step*): at it the water impact and porpoising keep the largest
/// errors of the physics steps (1.6e-4 m in h, 1.4e-3° in pitch, within the bound of 2e-4 m and
/// 1.5e-3°), and a take-off's water run keeps 98–99 % of its water steps.
pub const WATER_STEP_TOLERANCE: [f64; STATE_DIM] = [1e-6, 1e-6, 1e-5, 1e-5, 1e-6, 1e-5, f64::INFINITY, f64::INFINITY];

/// The local error estimate of an RK4 step of `h` s whose last stage is `k4` and whose end's
/// derivative is `k5`: h/6 (k₄ − k₅) (module docs), per state entry.
#[inline]
pub fn rk4_error_estimate(k4: &StateVector, k5: &StateVector, h: f64) -> StateVector {
    (k4 - k5) * (h / 6.0)
}

/// Whether an error estimate is within [`WATER_STEP_TOLERANCE`] on every entry (`false` for NaN).
#[inline]
pub fn within_water_tolerance(estimate: &StateVector) -> bool {
    estimate.iter().zip(WATER_STEP_TOLERANCE).all(|(e, tol)| e.abs() <= tol)
}

/// RK4 steps of the flight and water steps of a control step of `substeps` physics steps:
/// ⌈substeps / [`LONG_STEP_FACTOR`]⌉, so that each is at most [`LONG_STEP_FACTOR`] physics steps
/// long (1 at the default 2).
#[inline]
pub fn long_substeps(substeps: usize) -> usize {
    substeps.div_ceil(LONG_STEP_FACTOR)
}

/// What one RK4 step of [`rk4_actuated`] checks besides advancing.
#[derive(Clone, Copy)]
enum Check<'a> {
    /// Nothing.
    None,
    /// That `clear` holds at the four stage states.
    Clear(&'a dyn Fn(&StateVector) -> bool),
    /// That the local error estimate is within [`WATER_STEP_TOLERANCE`].
    Estimate,
}

/// One RK4 step of `h` s from `y` at `t0` s into the control step for ẏ = f(t, y) (t the
/// time into the control step), the actuators on their exact paths from `y` under `c`, and
/// whether `check` held.
#[inline]
fn rk4_actuated(
    f: &impl Fn(f64, &StateVector) -> StateVector,
    check: Check<'_>,
    act: &Actuators,
    c: &Controls,
    y: &StateVector,
    t0: f64,
    h: f64,
) -> (StateVector, bool) {
    let paths = act.paths(y, c);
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
    let ok = match check {
        Check::None => true,
        Check::Clear(clear) => clear(y) && clear(&y2) && clear(&y3) && clear(&y4),
        Check::Estimate => within_water_tolerance(&rk4_error_estimate(&k4, &f(t0 + h, &out), h)),
    };
    (out, ok)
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
        s = rk4_actuated(&f, Check::None, act, c, &s, dt * k as f64, dt).0;
    }
    s
}

/// [`long_substeps`] RK4 steps of `substeps` · `dt` / [`long_substeps`] s from `y`, each
/// checked by `check`; `None` when a check fails or the long steps are no longer than the
/// physics steps (`substeps` = 1).
#[inline]
#[allow(clippy::too_many_arguments)]
fn long_step(
    f: &impl Fn(f64, &StateVector) -> StateVector,
    check: Check<'_>,
    act: &Actuators,
    c: &Controls,
    y: &StateVector,
    dt: f64,
    substeps: usize,
) -> Option<StateVector> {
    let n = long_substeps(substeps);
    if n >= substeps {
        return None;
    }
    let h = dt * substeps as f64 / n as f64;
    let mut s = *y;
    for k in 0..n {
        let (next, ok) = rk4_actuated(f, check, act, c, &s, h * k as f64, h);
        if !ok {
            return None;
        }
        s = next;
    }
    Some(s)
}

/// The flight step of a control step of `substeps` physics steps of `dt` s from `y` (module
/// docs): [`long_substeps`] RK4 steps, `None` when `clear` fails at one of their stage states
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
    long_step(&f, Check::Clear(clear), act, c, y, dt, substeps)
}

/// The water step of a control step of `substeps` physics steps of `dt` s from `y` (module
/// docs): [`long_substeps`] RK4 steps, `None` when the error estimate of one of them is beyond
/// [`WATER_STEP_TOLERANCE`] or the water step is no longer than the physics steps.
#[inline]
pub fn water_step(
    f: impl Fn(f64, &StateVector) -> StateVector,
    act: &Actuators,
    c: &Controls,
    y: &StateVector,
    dt: f64,
    substeps: usize,
) -> Option<StateVector> {
    long_step(&f, Check::Estimate, act, c, y, dt, substeps)
}

/// Where a control step starts, which decides the long step it tries (module docs).
#[derive(Clone, Copy)]
pub enum Start<'a> {
    /// At least [`FLIGHT_START_CLEARANCE`] clear of calm water: the flight step, `clear` telling
    /// whether a state's hull is at or above the water.
    Clear(&'a dyn Fn(&StateVector) -> bool),
    /// On calm water (or within the clearance of it): the water step.
    CalmWater,
    /// Over a sea: the physics steps only.
    Sea,
}

/// One control step of `substeps` physics steps of `dt` s from `y` (module docs): the
/// [`flight_step`] from [`Start::Clear`], the [`water_step`] from [`Start::CalmWater`], each if
/// it is kept, and otherwise (a flight step that met the water too) [`rk4_steps`].
#[inline]
pub fn control_step(
    f: impl Fn(f64, &StateVector) -> StateVector,
    start: Start<'_>,
    act: &Actuators,
    c: &Controls,
    y: &StateVector,
    dt: f64,
    substeps: usize,
) -> StateVector {
    let long = match start {
        Start::Clear(clear) => long_step(&f, Check::Clear(clear), act, c, y, dt, substeps),
        Start::CalmWater => long_step(&f, Check::Estimate, act, c, y, dt, substeps),
        Start::Sea => None,
    };
    long.unwrap_or_else(|| rk4_steps(f, act, c, y, dt, substeps))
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
            let got = control_step(fall(&act, c), Start::Clear(&above), &act, &c, &y, 0.025, 2);
            let one = rk4_actuated(&fall(&act, c), Check::None, &act, &c, &y, 0.0, 0.05).0;
            let two = rk4_steps(fall(&act, c), &act, &c, &y, 0.025, 2);
            assert_eq!(got, if expect_flight { one } else { two }, "from h = {h0}");
            // Over a sea it is always the physics steps.
            assert_eq!(control_step(fall(&act, c), Start::Sea, &act, &c, &y, 0.025, 2), two);
        }
    }

    /// Heave as a linear oscillator of `omega` rad/s about h = 0 (h in the height, its rate in
    /// w), and the actuators' rates.
    fn oscillator(act: &Actuators, c: Controls, omega: f64) -> impl Fn(f64, &StateVector) -> StateVector + '_ {
        move |_, s: &StateVector| {
            let mut d = StateVector::zeros();
            d[H] = s[crate::state::W];
            d[crate::state::W] = -omega * omega * s[H];
            d[THROTTLE] = act.throttle_rate_of(s[THROTTLE], c.throttle);
            d[ELEVATOR] = act.elevator_rate_of(s[ELEVATOR], c.elevator);
            d
        }
    }

    #[test]
    fn the_estimate_is_rk4_less_the_embedded_third_order_solution() {
        // The embedded solution written out with its own weights (1/6, 1/3, 1/3, 0, 1/6), on the
        // oscillator at 1 rad/s, whose exact solution is h₀ cos ωt: its local error falls as h⁴
        // (third order), and h/6 (k₄ − k₅) is RK4's result less it.
        let act = actuators();
        let c = Controls::new(0.5, 0.0);
        let f = oscillator(&act, c, 1.0);
        let y = state(0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0);
        let embedded_error = |h: f64| {
            let k1 = f(0.0, &y);
            let k2 = f(0.0, &(y + k1 * (0.5 * h)));
            let k3 = f(0.0, &(y + k2 * (0.5 * h)));
            let k4 = f(0.0, &(y + k3 * h));
            let rk4 = y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            let k5 = f(0.0, &rk4);
            let third = y + (k1 / 6.0 + k2 / 3.0 + k3 / 3.0 + k5 / 6.0) * h;
            let estimate = rk4_error_estimate(&k4, &k5, h);
            assert!(((rk4 - third) - estimate)[H].abs() < 1e-15, "h = {h}");
            (third[H] - h.cos()).abs()
        };
        let ratio = embedded_error(0.1) / embedded_error(0.05);
        assert!((ratio - 16.0).abs() < 0.5, "local error ratio {ratio}, expected 2⁴");
    }

    #[test]
    fn water_step_is_kept_on_smooth_motion_and_refused_on_stiff() {
        let act = actuators();
        let c = Controls::new(0.5, 0.1);
        let y = state(0.0, 0.1, 20.0, 0.0, 0.0, 0.0, 0.2, 0.0);
        // 1 rad/s: the estimate is about h⁴ω⁴ h₀/24 = 3e-8 m, kept; 40 rad/s (h ω = 2) is not.
        for (omega, kept) in [(1.0, true), (40.0, false)] {
            let f = oscillator(&act, c, omega);
            let got = control_step(&f, Start::CalmWater, &act, &c, &y, 0.025, 2);
            let one = rk4_actuated(&f, Check::None, &act, &c, &y, 0.0, 0.05).0;
            let two = rk4_steps(&f, &act, &c, &y, 0.025, 2);
            assert_eq!(got, if kept { one } else { two }, "at {omega} rad/s");
            assert_eq!(water_step(&f, &act, &c, &y, 0.025, 2).is_some(), kept);
        }
        // One physics step per control step leaves nothing to lengthen.
        assert!(water_step(oscillator(&act, c, 1.0), &act, &c, &y, 0.05, 1).is_none());
    }

    #[test]
    fn long_substeps_are_at_most_twice_as_long() {
        assert_eq!(long_substeps(1), 1);
        assert_eq!(long_substeps(2), 1);
        assert_eq!(long_substeps(3), 2);
        assert_eq!(long_substeps(10), 5);
    }
}
