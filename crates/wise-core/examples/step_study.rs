//! Convergence study of the physics step over the whole scripted take-off: RK4 with
//! 1 to 20 substeps per 20 Hz control step against adaptive Dormand–Prince 5(4) at
//! rtol = atol = 1e-10 (restarted at each control step, with the same held commands).
//!
//! ```text
//! cargo run --release -p wise-core --example step_study
//! ```
//! Prints a Markdown table per hydro method: the error in x and h at the reference's
//! lift-off (the nearest control instant), and in lift-off time and distance. Then the
//! violent cases a learning policy causes, on the tasks' `planing` hull, each flown with
//! commands held over 20 Hz control steps: a water impact (level flight at 35 m/s sinking
//! at 3 m/s onto the water, throttle idle: the touchdown, the bounce and the run-out) and
//! porpoising (planing at 22 m/s thrown nose-up at 20 deg/s, full throttle, the elevator
//! nose-up). For them the table gives the largest error over the whole run, at every control
//! instant, in x, h and pitch.

use std::sync::Arc;

use wise_core::integrator::{rk4_step, Dopri5, Dopri5Stats};
use wise_core::scenario::{run_takeoff, violent_cases, Stepper, TakeoffSpec};
use wise_core::state::{Controls, StateVector, H, THETA, X};
use wise_core::{Craft, Environment, HydroMethod, Model};

/// RK4 substeps per 20 Hz control step that the study compares.
const SUBSTEPS: [usize; 6] = [1, 2, 4, 5, 10, 20];
/// The control step, s.
const CONTROL_DT: f64 = 0.05;

/// The states at every control instant of a run from `s0` under `controls` for `duration`
/// s: RK4 with `substeps` per control step, or the reference (`None`).
fn fly(model: &Model, s0: StateVector, controls: Controls, duration: f64, substeps: Option<usize>) -> Vec<StateVector> {
    let mut s = s0;
    let mut out = vec![s];
    let f = |y: &StateVector| model.derivatives(y, &controls);
    let reference = Dopri5::reference();
    let mut stats = Dopri5Stats::default();
    for _ in 0..(duration / CONTROL_DT).round() as usize {
        s = match substeps {
            Some(n) => {
                let dt = CONTROL_DT / n as f64;
                (0..n).fold(s, |y, _| rk4_step(f, &y, dt))
            }
            None => reference.integrate(f, &s, CONTROL_DT, &mut stats),
        };
        out.push(s);
    }
    out
}

/// One violent case: its largest errors in x (m), h (m) and pitch (deg) over the run, per
/// substep count.
fn violent_case(model: &Model, name: &str, s0: StateVector, controls: Controls, duration: f64) {
    let reference = fly(model, s0, controls, duration, None);
    let h_range = reference
        .iter()
        .map(|s| s[H])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), h| (lo.min(h), hi.max(h)));
    let pitch_range = reference
        .iter()
        .map(|s| s[THETA].to_degrees())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p), hi.max(p)));
    let weight = model.craft.mass() * model.env.gravity;
    let peak_water = reference
        .iter()
        .map(|s| model.forces(s).hydro().fz.abs() / weight)
        .fold(0.0, f64::max);
    println!(
        "\n### {name} ({duration} s; the reference's h from {:.2} to {:.2} m, pitch from {:.1} to {:.1} deg, \
         peak water force {peak_water:.2} of the weight)\n",
        h_range.0, h_range.1, pitch_range.0, pitch_range.1
    );
    println!("| dt (s) | substeps | largest error x (m) | largest error h (m) | largest error pitch (deg) |");
    println!("|---|---|---|---|---|");
    for n in SUBSTEPS {
        let run = fly(model, s0, controls, duration, Some(n));
        let worst = |k: usize, scale: f64| {
            run.iter()
                .zip(&reference)
                .map(|(a, b)| ((a[k] - b[k]) * scale).abs())
                .fold(0.0, f64::max)
        };
        println!(
            "| {:.4} | {n} | {:.2e} | {:.2e} | {:.2e} |",
            CONTROL_DT / n as f64,
            worst(X, 1.0),
            worst(H, 1.0),
            worst(THETA, 1f64.to_degrees())
        );
    }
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
        }
    }
    let model = Model::new(craft, Environment::default(), HydroMethod::Planing);
    for case in violent_cases(&model) {
        violent_case(&model, case.name, case.start, case.controls, case.duration_s);
    }
}
