//! Convergence study of the physics step over the whole scripted take-off: the engine's control
//! step (`wise_core::integrator::control`: RK4 with the actuators on their exact paths, the
//! flight step of up to two physics steps while the hull is clear of the water, and the water
//! step of the same length on it while its error estimate is within tolerance) with 1 to 20
//! substeps per 20 Hz control step against adaptive Dormand–Prince 5(4) at rtol = atol = 1e-10
//! (restarted at each control step, with the same held commands).
//!
//! ```text
//! cargo run --release -p wise-core --example step_study
//! ```
//! Prints a Markdown table per hydro method: the error in x and h at the reference's
//! lift-off (the nearest control instant), and in lift-off time and distance, and how many of
//! the default step's control steps on the water kept the water step. Then the
//! violent cases a learning policy causes, on the tasks' `planing` hull, each flown with
//! commands held over 20 Hz control steps: a water impact (level flight at 35 m/s sinking
//! at 3 m/s onto the water, throttle idle: the touchdown, the bounce and the run-out) and
//! porpoising (planing at 22 m/s thrown nose-up at 20 deg/s, full throttle, the elevator
//! nose-up). Then flight in ground effect on the same hull: trimmed at 40 m/s and 2 m, perturbed
//! (0.05 m, 0.5°, 1°/s) with the trim commands held 30 s, and the elevator stepped 3° either way
//! from trim and held 6 s (the stepped commands set the actuators moving, whose rate limits and
//! 0.05 s servo lag are the craft's stiffest dynamics). For them the table gives the largest
//! error over the whole run, at every control instant, in x, h and pitch, of the engine's step
//! and, for comparison, of plain RK4 on all eight states without the long steps (the first
//! release's step), and again the share of water steps kept.

use std::sync::Arc;

use wise_core::hydro::hull::clearance;
use wise_core::integrator::control::FLIGHT_START_CLEARANCE;
use wise_core::integrator::{control_step, rk4_step, water_step, Dopri5, Dopri5Stats, Start};
use wise_core::scenario::{run_takeoff, violent_cases, Stepper, TakeoffSpec};
use wise_core::state::{Controls, StateVector, H, Q, THETA, X};
use wise_core::{Craft, Environment, HydroMethod, Model};

/// RK4 substeps per 20 Hz control step that the study compares.
const SUBSTEPS: [usize; 6] = [1, 2, 4, 5, 10, 20];
/// The control step, s.
const CONTROL_DT: f64 = 0.05;

/// How a run is integrated.
#[derive(Clone, Copy)]
enum Step {
    /// The engine's control step with this many substeps.
    Engine(usize),
    /// Plain RK4 on all eight states, this many substeps, no long steps.
    Plain(usize),
    /// The reference.
    Reference,
}

/// The states at every control instant of a run from `s0` under `controls` for `duration` s.
fn fly(model: &Model, s0: StateVector, controls: Controls, duration: f64, step: Step) -> Vec<StateVector> {
    let mut s = s0;
    let mut out = vec![s];
    let f = |y: &StateVector| model.derivatives(y, &controls);
    let corners = &model.craft.keel_corners;
    let clear = |y: &StateVector| clearance(corners, y) >= 0.0;
    let reference = Dopri5::reference();
    let mut stats = Dopri5Stats::default();
    for _ in 0..(duration / CONTROL_DT).round() as usize {
        s = match step {
            Step::Engine(n) => {
                let start = if clearance(corners, &s) >= FLIGHT_START_CLEARANCE {
                    Start::Clear(&clear)
                } else {
                    Start::CalmWater
                };
                control_step(
                    |_, y| f(y),
                    start,
                    &model.craft.actuators,
                    &controls,
                    &s,
                    CONTROL_DT / n as f64,
                    n,
                )
            }
            Step::Plain(n) => {
                let dt = CONTROL_DT / n as f64;
                (0..n).fold(s, |y, _| rk4_step(f, &y, dt))
            }
            Step::Reference => reference.integrate(f, &s, CONTROL_DT, &mut stats),
        };
        out.push(s);
    }
    out
}

/// One case: its largest errors in x (m), h (m) and pitch (deg) over the run, per step.
fn case(model: &Model, name: &str, s0: StateVector, controls: Controls, duration: f64) {
    let reference = fly(model, s0, controls, duration, Step::Reference);
    let h_range = reference
        .iter()
        .map(|s| s[H])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), h| (lo.min(h), hi.max(h)));
    let pitch_range = reference
        .iter()
        .map(|s| s[THETA].to_degrees())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p), hi.max(p)));
    let peak_rate = reference.iter().map(|s| s[Q].to_degrees().abs()).fold(0.0, f64::max);
    let weight = model.craft.mass() * model.env.gravity;
    let peak_water = reference
        .iter()
        .map(|s| model.forces(s).hydro().fz.abs() / weight)
        .fold(0.0, f64::max);
    println!(
        "\n### {name} ({duration} s; the reference's h from {:.2} to {:.2} m, pitch from {:.1} to {:.1} deg, \
         pitch rate up to {peak_rate:.1} deg/s, peak water force {peak_water:.2} of the weight)\n",
        h_range.0, h_range.1, pitch_range.0, pitch_range.1
    );
    println!("| dt (s) | substeps | step | largest error x (m) | largest error h (m) | largest error pitch (deg) |");
    println!("|---|---|---|---|---|---|");
    let steps = SUBSTEPS
        .iter()
        .map(|&n| Step::Engine(n))
        .chain([Step::Plain(1), Step::Plain(2)]);
    let mut default_run = Vec::new();
    for step in steps {
        let (n, label) = match step {
            Step::Engine(n) => (n, "engine"),
            Step::Plain(n) => (n, "plain RK4"),
            Step::Reference => unreachable!(),
        };
        let run = fly(model, s0, controls, duration, step);
        let worst = |k: usize, scale: f64| {
            run.iter()
                .zip(&reference)
                .map(|(a, b)| ((a[k] - b[k]) * scale).abs())
                .fold(0.0, f64::max)
        };
        println!(
            "| {:.4} | {n} | {label} | {:.2e} | {:.2e} | {:.2e} |",
            CONTROL_DT / n as f64,
            worst(X, 1.0),
            worst(H, 1.0),
            worst(THETA, 1f64.to_degrees())
        );
        if matches!(step, Step::Engine(n) if n == wise_core::scenario::DEFAULT_SUBSTEPS) {
            default_run = run;
        }
    }
    // The engine's decisions, taken again from the default run's start states.
    let corners = &model.craft.keel_corners;
    let n = wise_core::scenario::DEFAULT_SUBSTEPS;
    let wet: Vec<&StateVector> = default_run[..default_run.len() - 1]
        .iter()
        .filter(|s| clearance(corners, s) < FLIGHT_START_CLEARANCE)
        .collect();
    let kept = wet
        .iter()
        .filter(|s| {
            let f = |_: f64, y: &StateVector| model.derivatives(y, &controls);
            water_step(f, &model.craft.actuators, &controls, s, CONTROL_DT / n as f64, n).is_some()
        })
        .count();
    if !wet.is_empty() {
        println!(
            "\nAt the default step, {kept} of the {} control steps that start on the water keep the water step ({:.1} %).",
            wet.len(),
            100.0 * kept as f64 / wet.len() as f64
        );
    }
}

/// Of a take-off's control steps that start on the water, how many kept the water step (one
/// sample of the history; the physics steps give one per RK4 step), and how many there were.
fn water_steps_kept(model: &Model, samples: &[wise_core::scenario::TakeoffSample]) -> (usize, usize) {
    let corners = &model.craft.keel_corners;
    let (mut kept, mut wet) = (0, 0);
    let mut i = 0;
    while i + 1 < samples.len() {
        // The samples of the control step that starts at samples[i]: up to the next control instant.
        let end = ((samples[i].t / CONTROL_DT).round() + 1.0) * CONTROL_DT;
        let n = samples[i + 1..].iter().take_while(|s| s.t <= end + 1e-9).count();
        if clearance(corners, &samples[i].state) < FLIGHT_START_CLEARANCE {
            wet += 1;
            kept += usize::from(n == 1);
        }
        i += n;
    }
    (kept, wet)
}

fn main() {
    let craft = Arc::new(Craft::load("wise18").expect("preset loads"));
    for hydro in [HydroMethod::Hydrostatic, HydroMethod::Planing] {
        let model = Model::new(craft.clone(), Environment::default(), hydro);
        let reference = run_takeoff(
            &model,
            &TakeoffSpec {
                stepper: Stepper::Reference(Dopri5::reference()),
                ..TakeoffSpec::paper(1)
            },
        );
        let t_ref = reference.summary.liftoff_time_s.expect("reference lifts off");
        let x_ref = reference.summary.liftoff_distance_m.expect("reference lifts off");
        let t_star = (t_ref / 0.05).round() * 0.05;
        let s_ref = reference.state_at(t_star).expect("inside the run");
        println!(
            "\n### {} (reference lift-off {t_ref:.3} s, {x_ref:.2} m; compared at t = {t_star:.2} s)\n",
            hydro.name()
        );
        println!(
            "| dt (s) | substeps | error x (m) | error h (m) | error lift-off time (s) | error lift-off distance (m) |"
        );
        println!("|---|---|---|---|---|---|");
        let mut default_run = None;
        for substeps in SUBSTEPS {
            let r = run_takeoff(&model, &TakeoffSpec::paper(substeps));
            let s = r.state_at(t_star).expect("inside the run");
            let (dt_lo, dx_lo) = match (r.summary.liftoff_time_s, r.summary.liftoff_distance_m) {
                (Some(t), Some(x)) => (
                    format!("{:.2e}", (t - t_ref).abs()),
                    format!("{:.2e}", (x - x_ref).abs()),
                ),
                _ => ("no lift-off".into(), "no lift-off".into()),
            };
            println!(
                "| {:.4} | {substeps} | {:.2e} | {:.2e} | {dt_lo} | {dx_lo} |",
                CONTROL_DT / substeps as f64,
                (s[X] - s_ref[X]).abs(),
                (s[H] - s_ref[H]).abs()
            );
            if substeps == wise_core::scenario::DEFAULT_SUBSTEPS {
                default_run = Some(r);
            }
        }
        let (kept, wet) = water_steps_kept(&model, &default_run.expect("the default is studied").samples);
        println!(
            "\nAt the default step, {kept} of the {wet} control steps that start on the water \
             keep the water step ({:.1} %).",
            100.0 * kept as f64 / wet as f64
        );
    }
    let model = Model::new(craft, Environment::default(), HydroMethod::Planing);
    for c in violent_cases(&model) {
        case(&model, c.name, c.start, c.controls, c.duration_s);
    }
    let trim = wise_core::trim::trim(&model, 40.0, 2.0).expect("wise18 trims at 40 m/s, 2 m");
    let mut perturbed = trim.state;
    perturbed[H] += 0.05;
    perturbed[THETA] += 0.5f64.to_radians();
    perturbed[Q] += 1f64.to_radians();
    case(
        &model,
        "ground effect: trimmed at 40 m/s and 2 m, perturbed, trim commands",
        perturbed,
        trim.controls,
        30.0,
    );
    for (de, what) in [(-3.0, "nose-up"), (3.0, "nose-down")] {
        let c = Controls::new(trim.controls.throttle, trim.controls.elevator + f64::to_radians(de));
        case(
            &model,
            &format!("ground effect: elevator stepped 3 deg {what} from trim at 40 m/s and 2 m"),
            trim.state,
            c,
            6.0,
        );
    }
}
