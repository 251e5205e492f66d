//! The integrator on the full model: exact free fall in vacuum, fourth order in flight.

mod common;

use wise_core::integrator::rk4_step;
use wise_core::state::{earth_velocity, state, Controls, H, THETA, U, W, X};
use wise_core::{Environment, HydroMethod, Model};

#[test]
fn free_fall_in_vacuum_is_exact() {
    let model = Model::new(common::wise18(), Environment::vacuum(), HydroMethod::Planing);
    let theta = 0.3_f64;
    let (u0, w0) = (12.0, -3.0);
    let s0 = state(5.0, 100.0, u0, w0, theta, 0.0, 0.0, 0.0);
    let (vx, vh) = earth_velocity(&s0);
    let c = Controls::new(0.0, 0.0);
    let dt = 0.05;
    let mut s = s0;
    for _ in 0..100 {
        s = rk4_step(|y| model.derivatives(y, &c), &s, dt);
    }
    let t = 5.0;
    let g = model.env.gravity;
    assert!((s[X] - (5.0 + vx * t)).abs() < 1e-9);
    assert!((s[H] - (100.0 + vh * t - 0.5 * g * t * t)).abs() < 1e-9);
    assert!((s[THETA] - theta).abs() < 1e-15);
    assert!((s[U] - (u0 - g * theta.sin() * t)).abs() < 1e-9);
    assert!((s[W] - (w0 + g * theta.cos() * t)).abs() < 1e-9);
}

#[test]
fn rk4_is_fourth_order_in_smooth_flight() {
    // Out of ground effect, away from the stall, actuators at rest: everything smooth.
    let model = common::model(HydroMethod::Planing);
    let s0 = state(0.0, 30.0, 40.0, 2.0, 0.05, 0.02, 0.8, -0.05);
    let c = Controls::new(0.8, -0.05);
    let run = |n: usize| {
        let dt = 2.0 / n as f64;
        let mut s = s0;
        for _ in 0..n {
            s = rk4_step(|y| model.derivatives(y, &c), &s, dt);
        }
        s
    };
    let reference = run(3200);
    let err = |n: usize| (run(n) - reference).abs().max();
    let (e1, e2, e3) = (err(20), err(40), err(80));
    for (a, b) in [(e1, e2), (e2, e3)] {
        let ratio = a / b;
        assert!(
            (ratio - 16.0).abs() < 3.0,
            "error ratio {ratio} (errors {e1:e}, {e2:e}, {e3:e})"
        );
    }
}
