//! The engine's control step (`wise_core::integrator::control`: the actuators on their exact
//! paths, the flight step clear of the water, the water step on it) against adaptive
//! Dormand–Prince 5(4) at 1e-10, the independent reference of the step study, on the motions it
//! flies: ground-effect flight with the elevator stepped (the actuators' rate limit and 0.05 s
//! lag are the stiffest dynamics), a water impact and porpoising (the hull's forces are where
//! the equations lose smoothness), and a take-off's water run from rest (where the water step
//! is kept). Through the batch engine at its defaults, with the SIMD kernel and on the scalar
//! path.

mod common;

use wise_core::batch::{BatchConfig, BatchEngine};
use wise_core::integrator::{rk4_step, water_step, Dopri5, Dopri5Stats};
use wise_core::scenario::takeoff::rest_state;
use wise_core::scenario::violent_cases;
use wise_core::state::{Controls, StateVector, H, THETA};
use wise_core::trim::trim;
use wise_core::{HydroMethod, Model, STATE_DIM};

/// The step study's bound on the default step (README, *The integration step*): height within
/// 0.2 mm and pitch within 1.5e-3 deg of the reference at every control instant.
const H_BOUND_M: f64 = 2e-4;
const PITCH_BOUND_DEG: f64 = 1.5e-3;
const CONTROL_DT: f64 = 0.05;

/// Every control instant of a run from `s0` under `c` held for `duration` s: by the engine at
/// its defaults (kernel on or off), by the reference, or by plain RK4 with `plain` substeps.
fn run(model: &Model, s0: StateVector, c: Controls, duration: f64, how: How) -> Vec<StateVector> {
    let steps = (duration / CONTROL_DT).round() as usize;
    let mut out = vec![s0];
    match how {
        How::Engine { kernel } => {
            let mut e = BatchEngine::new(model.clone(), BatchConfig::default()).expect("defaults are valid");
            e.set_kernel(kernel);
            e.reset_to(s0.as_slice(), None).expect("one state of STATE_DIM entries");
            for _ in 0..steps {
                e.step(&[c]).expect("the step runs");
                out.push(e.states()[0]);
            }
        }
        How::Reference => {
            let (r, mut stats) = (Dopri5::reference(), Dopri5Stats::default());
            let mut s = s0;
            for _ in 0..steps {
                s = r.integrate(|y| model.derivatives(y, &c), &s, CONTROL_DT, &mut stats);
                out.push(s);
            }
        }
        How::PlainRk4(n) => {
            let mut s = s0;
            for _ in 0..steps {
                s = (0..n).fold(s, |y, _| {
                    rk4_step(|x| model.derivatives(x, &c), &y, CONTROL_DT / n as f64)
                });
                out.push(s);
            }
        }
    }
    out
}

#[derive(Clone, Copy, Debug)]
enum How {
    Engine { kernel: bool },
    Reference,
    PlainRk4(usize),
}

/// Largest |error| of height (m) and pitch (deg) of `got` against `want`.
fn worst(got: &[StateVector], want: &[StateVector]) -> (f64, f64) {
    assert_eq!(got.len(), want.len());
    got.iter().zip(want).fold((0.0, 0.0), |(h, p), (a, b)| {
        (
            h.max((a[H] - b[H]).abs()),
            p.max((a[THETA] - b[THETA]).abs().to_degrees()),
        )
    })
}

fn cases(model: &Model) -> Vec<(String, StateVector, Controls, f64)> {
    let t = trim(model, 40.0, 2.0).expect("wise18 trims at 40 m/s, 2 m");
    let mut v: Vec<_> = [-3.0f64, 3.0]
        .into_iter()
        .map(|de| {
            let c = Controls::new(t.controls.throttle, t.controls.elevator + de.to_radians());
            (format!("ground effect, elevator stepped {de} deg"), t.state, c, 6.0)
        })
        .collect();
    for case in violent_cases(model) {
        v.push((case.name.to_string(), case.start, case.controls, case.duration_s));
    }
    let c = Controls::new(1.0, 5f64.to_radians());
    v.push((
        "take-off from rest, full throttle, elevator 5 deg nose-down".to_string(),
        rest_state(model, c.throttle, c.elevator),
        c,
        25.0,
    ));
    v
}

#[test]
fn the_default_step_holds_the_step_studys_bound() {
    assert_eq!(STATE_DIM, 8);
    let model = common::model(HydroMethod::Planing);
    for (name, s0, c, duration) in cases(&model) {
        let reference = run(&model, s0, c, duration, How::Reference);
        for kernel in [true, false] {
            let (h, pitch) = worst(&run(&model, s0, c, duration, How::Engine { kernel }), &reference);
            assert!(
                h <= H_BOUND_M && pitch <= PITCH_BOUND_DEG,
                "{name}, kernel {kernel}: h {h:e} m, pitch {pitch:e} deg"
            );
        }
    }
}

#[test]
fn one_plain_rk4_step_per_control_step_would_not() {
    // What the exact actuators buy: plain RK4 on all eight states at the flight step's 0.05 s
    // misses the servo's decay and leaves the bound in ground effect with the elevator stepped.
    let model = common::model(HydroMethod::Planing);
    let (name, s0, c, duration) = cases(&model).remove(0);
    let reference = run(&model, s0, c, duration, How::Reference);
    let (h, _) = worst(&run(&model, s0, c, duration, How::PlainRk4(1)), &reference);
    assert!(h > 5.0 * H_BOUND_M, "{name}: plain RK4 at 0.05 s is off by {h:e} m");
}

#[test]
fn the_flight_step_in_the_air_the_water_step_on_a_smooth_run_the_physics_steps_through_an_impact() {
    // One step of the engine from four craft against one RK4 step of 0.05 s and two of 0.025 s
    // (the actuators at their commands, so that plain RK4 is the engine's arithmetic): in flight,
    // pitching; running on the water under full throttle (the water step kept);
    // and the water impact and porpoising starts (the estimate beyond the tolerance, the physics
    // steps flown).
    let model = common::model(HydroMethod::Planing);
    let flying = trim(&model, 40.0, 2.0).expect("trims");
    // Pitching at 5 deg/s and sinking at 1 m/s, so that one step and two differ.
    let mut pitching = flying.state;
    pitching[wise_core::state::Q] += 5f64.to_radians();
    pitching[wise_core::state::W] += 1.0;
    // 10 s into the take-off from rest: running on the water at full throttle.
    let full = Controls::new(1.0, 5f64.to_radians());
    let running = run(
        &model,
        rest_state(&model, full.throttle, full.elevator),
        full,
        10.0,
        How::Engine { kernel: false },
    )[200];
    assert!(wise_core::hydro::hull::clearance(&model.craft.keel_corners, &running) < 0.0);
    let [impact, porpoising] = violent_cases(&model);
    let starts = [
        (pitching, flying.controls, true),
        (running, full, true),
        (impact.start, impact.controls, false),
        (porpoising.start, porpoising.controls, false),
    ];
    for kernel in [true, false] {
        for (i, &(s0, c, long)) in starts.iter().enumerate() {
            let mut s0 = s0;
            (s0[6], s0[7]) = (c.throttle, c.elevator);
            let engine = run(&model, s0, c, CONTROL_DT, How::Engine { kernel })[1];
            let one = run(&model, s0, c, CONTROL_DT, How::PlainRk4(1))[1];
            let two = run(&model, s0, c, CONTROL_DT, How::PlainRk4(2))[1];
            let (near, far) = if long { (one, two) } else { (two, one) };
            let d = |a: &StateVector, b: &StateVector| (a - b).abs().max();
            let (to_near, apart) = (d(&engine, &near), d(&near, &far));
            assert!(
                to_near < 1e-12,
                "kernel {kernel}, start {i}: {to_near:e} from its step, {:e} from the other",
                d(&engine, &far)
            );
            assert!(
                apart > 100.0 * to_near.max(1e-14),
                "kernel {kernel}, start {i}: the steps differ by {apart:e}"
            );
            if i > 0 {
                // On the water the scalar water step decides the same.
                let f = |_: f64, y: &StateVector| model.derivatives(y, &c);
                let kept = water_step(f, &model.craft.actuators, &c, &s0, CONTROL_DT / 2.0, 2).is_some();
                assert_eq!(kept, long, "start {i}");
            }
        }
    }
}

#[test]
fn the_kernel_flies_the_touchdown_as_the_scalar_path_does() {
    // The water impact's motion, started with the hull 0.2 m clear of the water: its flight
    // steps, the one that meets the water (flown again in two steps, by the kernel's group of
    // the physics steps), the bounce and the run-out on water steps kept and refused, kernel
    // against scalar path at every control instant.
    let model = common::model(HydroMethod::Planing);
    let impact = violent_cases(&model)[0];
    let clear = |s: &StateVector| wise_core::hydro::hull::clearance(&model.craft.keel_corners, s);
    let mut start = impact.start;
    start[H] += 0.2 - clear(&start);
    let kernel = run(
        &model,
        start,
        impact.controls,
        impact.duration_s,
        How::Engine { kernel: true },
    );
    let scalar = run(
        &model,
        start,
        impact.controls,
        impact.duration_s,
        How::Engine { kernel: false },
    );
    let c: Vec<f64> = scalar.iter().map(clear).collect();
    assert!(
        c[0] > 0.0 && c[1] > 0.0 && c.iter().any(|&h| h < 0.0),
        "starts in the air, lands: {:?}",
        &c[..10]
    );
    for (i, (a, b)) in kernel.iter().zip(&scalar).enumerate() {
        let worst = (0..STATE_DIM)
            .map(|j| (a[j] - b[j]).abs() / b[j].abs().max(1.0))
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-10,
            "control instant {i}: kernel and scalar path {worst:e} apart"
        );
    }
}
