//! What single precision would cost in accuracy, before any f32 kernel is written: the
//! f64 trajectories of the tasks' motions against the same RK4 (2 substeps of 0.025 s per 20 Hz
//! control step) with the derivative's input and output rounded to f32.
//!
//! ```text
//! cargo run --release -p wise-core --example precision_study
//! ```
//! Two single-precision cases, each the most favourable of its kind:
//! - **f32 derivative, f64 state**: every stage's state is rounded to f32 before the
//!   derivative sees it and the derivative is rounded to f32, while the RK4 sums stay f64. Any
//!   kernel that computes the derivative in f32 does at least this much rounding (it must read
//!   its inputs and write its outputs as f32; the operations in between add their own errors
//!   on top), so its trajectory differs from f64 by at least about this much.
//! - **f32 state**: the same, and the state itself kept in f32 (every stage and step rounded),
//!   as an f32x8 kernel over f32 lanes holds it.
//!
//! The motions are the ones the take-off and ground-effect tasks fly, on the tasks' `planing`
//! hull: the scripted take-off (30 s, the water run, lift-off and climb), a water impact (30 m/s
//! sinking at 3 m/s onto the water, throttle idle, 8 s), porpoising (planing at 22 m/s thrown
//! nose-up at 20 deg/s, 10 s) and flight in ground effect (trimmed at 38 m/s with the CG at
//! 1.8 m, disturbed by 2 deg of pitch, 30 s). For each the table gives the largest difference
//! from f64 over the run, at every control instant, in x, h and pitch. The issue's gate for an
//! f32 option is the take-off within 1e-4 m of f64.

use std::sync::Arc;

use wise_core::integrator::rk4_step;
use wise_core::scenario::{violent_cases, ElevatorSchedule};
use wise_core::state::{Controls, StateVector, H, THETA, X};
use wise_core::trim::trim;
use wise_core::{Craft, Environment, HydroMethod, Model};

/// The control step, s (20 Hz).
const CONTROL_DT: f64 = 0.05;
/// RK4 substeps per control step (the default).
const SUBSTEPS: usize = 2;

/// Which arithmetic a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Precision {
    /// f64 throughout (the reference).
    F64,
    /// The derivative's input and output rounded to f32; the RK4 sums in f64.
    F32Derivative,
    /// As [`Precision::F32Derivative`], and the state kept in f32.
    F32State,
}

impl Precision {
    fn name(self) -> &'static str {
        match self {
            Precision::F64 => "f64",
            Precision::F32Derivative => "f32 derivative, f64 state",
            Precision::F32State => "f32 state",
        }
    }
}

/// Every entry rounded to the nearest f32.
fn to_f32(y: &StateVector) -> StateVector {
    y.map(|v| v as f32 as f64)
}

/// The states at every control instant of a run from `s0` for `duration` s, the commands of
/// control step k given by `controls(t)` at its start.
fn fly(
    model: &Model,
    s0: StateVector,
    controls: impl Fn(f64) -> Controls,
    duration: f64,
    precision: Precision,
) -> Vec<StateVector> {
    let dt = CONTROL_DT / SUBSTEPS as f64;
    let mut s = if precision == Precision::F32State {
        to_f32(&s0)
    } else {
        s0
    };
    let mut out = vec![s];
    for k in 0..(duration / CONTROL_DT).round() as usize {
        let c = controls(k as f64 * CONTROL_DT);
        let f = |y: &StateVector| match precision {
            Precision::F64 => model.derivatives(y, &c),
            _ => to_f32(&model.derivatives(&to_f32(y), &c)),
        };
        for _ in 0..SUBSTEPS {
            s = rk4_step(f, &s, dt);
            if precision == Precision::F32State {
                s = to_f32(&s);
            }
        }
        out.push(s);
    }
    out
}

/// One motion: its largest differences from f64 in x (m), h (m) and pitch (deg), per
/// single-precision case.
fn case(model: &Model, name: &str, s0: StateVector, controls: impl Fn(f64) -> Controls + Copy, duration: f64) {
    let reference = fly(model, s0, controls, duration, Precision::F64);
    let (h_lo, h_hi) = reference
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s[H]), hi.max(s[H]))
        });
    let x_end = reference.last().map_or(0.0, |s| s[X]);
    for precision in [Precision::F32Derivative, Precision::F32State] {
        let run = fly(model, s0, controls, duration, precision);
        let worst = |k: usize, scale: f64| {
            run.iter()
                .zip(&reference)
                .map(|(a, b)| ((a[k] - b[k]) * scale).abs())
                .fold(0.0, f64::max)
        };
        println!(
            "| {name} ({duration} s; h {h_lo:.2} to {h_hi:.2} m, x to {x_end:.0} m) | {} | {:.1e} | {:.1e} | {:.1e} |",
            precision.name(),
            worst(X, 1.0),
            worst(H, 1.0),
            worst(THETA, 1f64.to_degrees())
        );
    }
}

fn main() {
    let craft = Arc::new(Craft::load("wise18").expect("preset loads"));
    let model = Model::new(craft, Environment::default(), HydroMethod::Planing);
    println!("| motion | single precision | largest difference x (m) | h (m) | pitch (deg) |");
    println!("|---|---|---|---|---|");

    let schedule = ElevatorSchedule::paper();
    let mut rest = model.craft.rest_state();
    rest[wise_core::state::THROTTLE] = 1.0;
    rest[wise_core::state::ELEVATOR] = schedule.at(0.0);
    case(
        &model,
        "scripted take-off",
        rest,
        move |t| Controls::new(1.0, schedule.at(t)),
        30.0,
    );

    for v in violent_cases(&model) {
        case(&model, v.name, v.start, move |_| v.controls, v.duration_s);
    }

    let cruise = trim(&model, 38.0, 1.8).expect("wise18 trims at 38 m/s, 1.8 m");
    let mut disturbed = cruise.state;
    disturbed[THETA] += 2f64.to_radians();
    let held = cruise.controls;
    case(&model, "ground-effect flight", disturbed, move |_| held, 30.0);
}
