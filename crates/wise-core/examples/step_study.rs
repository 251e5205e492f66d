//! Convergence study of the physics step over the whole scripted take-off: RK4 with
//! 1 to 20 substeps per 20 Hz control step against adaptive Dormand–Prince 5(4) at
//! rtol = atol = 1e-10 (restarted at each control step, with the same held commands).
//!
//! ```text
//! cargo run --release -p wise-core --example step_study
//! ```
//! Prints a Markdown table per hydro method: the error in x and h at the reference's
//! lift-off (the nearest control instant), and in lift-off time and distance.

use std::sync::Arc;

use wise_core::integrator::Dopri5;
use wise_core::scenario::{run_takeoff, Stepper, TakeoffSpec};
use wise_core::state::{H, X};
use wise_core::{Craft, Environment, HydroMethod, Model};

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
        for substeps in [1usize, 2, 4, 5, 10, 20] {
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
                0.05 / substeps as f64,
                (s[X] - s_ref[X]).abs(),
                (s[H] - s_ref[H]).abs()
            );
        }
    }
}
