//! The flight kernel against the scalar path: one control step of random flight states within
//! [`TOL`] per state entry, a lane that touches the water given back to the scalar path, both
//! instruction sets bit for bit the same, and the kernel's coverage (which models it takes).

mod common;

use common::kernel::{assert_lane_close, block, clearance, lane, scalar_step};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wise_core::kernel::{FlightKernel, Isa, LANES};
use wise_core::state::{state, Controls, StateVector};
use wise_core::{Craft, Environment, HydroMethod, Model};

/// Largest difference allowed between the kernel and the scalar path after one control step, per
/// state entry, relative to max(1, |scalar|). The two differ only in their transcendental
/// functions (a few ulp each, tests/kernel_math.rs); propagated through one step of two RK4
/// substeps that is some 1e-15 relative, so 1e-9 leaves six orders for the chaotic corners of
/// the state space (the stall's steep σ(α), Newton's stopping test of the actuator disk).
const TOL: f64 = 1e-9;

const DT: f64 = 0.025;
const SUBSTEPS: usize = 2;

/// A random flight state of the ground-effect and climb envelope (and beyond: deep stall, fast
/// pitching, idle and full throttle), hull at least 0.5 m clear at the start.
fn flight_state(model: &Model, rng: &mut ChaCha8Rng) -> (StateVector, Controls) {
    let act = &model.craft.actuators;
    loop {
        let s = state(
            rng.random_range(-100.0..2000.0),
            rng.random_range(1.0..12.0),
            rng.random_range(12.0..70.0),
            rng.random_range(-8.0..8.0),
            rng.random_range(-0.3..0.45),
            rng.random_range(-0.8..0.8),
            rng.random_range(0.0..1.0),
            rng.random_range(act.elevator_min..act.elevator_max),
        );
        let c = Controls::new(
            rng.random_range(-0.2..1.2),
            rng.random_range(act.elevator_min - 0.1..act.elevator_max + 0.1),
        );
        if clearance(model, &s) > 0.5 {
            return (s, c);
        }
    }
}

/// The kernel's step of many random flight states against the scalar path, for every hydro
/// method (all give zero water forces off the water) and both thrust laws.
fn kernel_matches_scalar_on(model: &Model, seed: u64) -> f64 {
    let kernel = FlightKernel::new(model).expect("the analytic wise18 is covered");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut worst: f64 = 0.0;
    let mut kept = 0;
    for _ in 0..500 {
        let (states, controls): (Vec<_>, Vec<_>) = (0..LANES).map(|_| flight_state(model, &mut rng)).unzip();
        let (y, good) = kernel.step(&block(&states, &controls), DT, SUBSTEPS);
        for l in 0..LANES {
            let expected = scalar_step(model, &states[l], &controls[l], DT, SUBSTEPS);
            if !good[l] {
                // Only a lane whose hull came within the margin of the water may be refused.
                assert!(
                    clearance(model, &expected) < 0.1 || clearance(model, &states[l]) < 0.1,
                    "lane refused in free flight: {:?}",
                    states[l]
                );
                continue;
            }
            kept += 1;
            worst = worst.max(assert_lane_close(
                &lane(&y, l),
                &expected,
                TOL,
                &states[l],
                &controls[l],
            ));
        }
    }
    assert!(kept > 1900, "the kernel kept only {kept} of 2000 flight lanes");
    worst
}

#[test]
fn kernel_step_matches_the_scalar_step_in_flight() {
    let mut worst: f64 = 0.0;
    for (i, hydro) in HydroMethod::ALL.into_iter().enumerate() {
        worst = worst.max(kernel_matches_scalar_on(&common::model(hydro), i as u64));
    }
    println!("largest relative difference over 6000 lanes: {worst:e} (bound {TOL:e})");
}

#[test]
fn kernel_step_matches_the_scalar_step_with_the_papers_thrust_law_and_a_head_wind() {
    let mut cfg = Craft::load("wise18").unwrap().config.clone();
    cfg.propulsion.disk_area_m2 = None;
    cfg.propulsion.speed_constant_ms = Some(30.0);
    let craft = Craft::build(cfg, &|f: &str| -> wise_core::Result<String> {
        unreachable!("reads no file: {f}")
    })
    .unwrap();
    let env = Environment {
        head_wind: 7.5,
        ..Environment::default()
    };
    let model = Model::new(std::sync::Arc::new(craft), env, HydroMethod::Strip);
    let worst = kernel_matches_scalar_on(&model, 11);
    println!("paper's law, 7.5 m/s head wind: largest relative difference {worst:e}");
}

#[test]
fn a_lane_that_reaches_the_water_is_refused_and_the_others_are_not() {
    let model = common::model(HydroMethod::Strip);
    let kernel = FlightKernel::new(&model).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut states, controls): (Vec<_>, Vec<_>) = (0..LANES).map(|_| flight_state(&model, &mut rng)).unzip();
    // Lane 2 sinks onto the water within the step: 0.3 m clear, sinking at 10 m/s (body w down).
    states[2] = state(0.0, 0.0, 40.0, 10.0, 0.0, 0.0, 0.5, 0.0);
    let clear0 = clearance(&model, &states[2]);
    states[2][1] = 0.3 - clear0;
    assert!((clearance(&model, &states[2]) - 0.3).abs() < 1e-12);
    let (y, good) = kernel.step(&block(&states, &controls), DT, SUBSTEPS);
    assert_eq!(good, [true, true, false, true]);
    // The scalar path meets the water there: its step differs from the dry equations'.
    let wet = scalar_step(&model, &states[2], &controls[2], DT, SUBSTEPS);
    assert_ne!(lane(&y, 2), wet);
    // A lane already on the water is refused too.
    states[0] = model.craft.rest_state();
    let (_, good) = kernel.step(&block(&states, &controls), DT, SUBSTEPS);
    assert_eq!(good, [false, true, false, true]);
    // A non-finite lane is refused, the others are not touched by it.
    states[1][2] = f64::NAN;
    let (y2, good) = kernel.step(&block(&states, &controls), DT, SUBSTEPS);
    assert_eq!(good, [false, false, false, true]);
    assert_eq!(
        lane(&y2, 3),
        lane(&y, 3),
        "a lane's result depends on its own state only"
    );
}

#[test]
fn a_lanes_result_does_not_depend_on_its_neighbours_or_its_place() {
    let model = common::model(HydroMethod::Planing);
    let kernel = FlightKernel::new(&model).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let (states, controls): (Vec<_>, Vec<_>) = (0..8).map(|_| flight_state(&model, &mut rng)).unzip();
    let (a, _) = kernel.step(&block(&states[..4], &controls[..4]), DT, SUBSTEPS);
    for l in 0..LANES {
        // The same craft in every lane, beside other craft.
        let mut s = states[4..].to_vec();
        let mut c = controls[4..].to_vec();
        s[3 - l] = states[l];
        c[3 - l] = controls[l];
        let (b, _) = kernel.step(&block(&s, &c), DT, SUBSTEPS);
        assert_eq!(lane(&b, 3 - l), lane(&a, l), "lane {l} moved to {}", 3 - l);
    }
}

#[test]
fn both_instruction_sets_give_the_same_bits() {
    let model = common::model(HydroMethod::Strip);
    let base = FlightKernel::with_isa(&model, Isa::Baseline).unwrap();
    let Some(avx) = FlightKernel::with_isa(&model, Isa::Avx2Fma) else {
        println!("no AVX2+FMA on this CPU: only the baseline ran");
        return;
    };
    assert_eq!(FlightKernel::new(&model).unwrap().isa(), Isa::Avx2Fma);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..500 {
        let (states, controls): (Vec<_>, Vec<_>) = (0..LANES).map(|_| flight_state(&model, &mut rng)).unzip();
        let b = block(&states, &controls);
        let (ya, ga) = avx.step(&b, DT, SUBSTEPS);
        let (yb, gb) = base.step(&b, DT, SUBSTEPS);
        assert_eq!(ga, gb);
        for j in 0..8 {
            for l in 0..LANES {
                assert_eq!(ya[j].0[l].to_bits(), yb[j].0[l].to_bits(), "entry {j} lane {l}");
            }
        }
    }
}

#[test]
fn the_kernel_covers_the_analytic_model_in_air_only() {
    let table = Model::new(
        std::sync::Arc::new(Craft::load("wise18-table").unwrap()),
        Environment::default(),
        HydroMethod::Planing,
    );
    assert!(FlightKernel::new(&table).is_none(), "table aerodynamics");
    let vacuum = Model::new(common::wise18(), Environment::vacuum(), HydroMethod::Planing);
    assert!(FlightKernel::new(&vacuum).is_none(), "no air");
    assert!(FlightKernel::new(&common::model(HydroMethod::Hydrostatic)).is_some());
}
