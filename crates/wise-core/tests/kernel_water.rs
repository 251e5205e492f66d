//! The kernel's wet regime against the scalar path: the calm water's forces on the `planing` hull
//! over lanes ([`wise_core::kernel::water`]) against [`wise_core::hydro::hydro_forces_sc`] on
//! random states of the whole water run (displacement, the blend into planing, planing, Shuford's
//! low trim, short wetted lengths), one control step of wet craft through the kernel against the
//! scalar step, mixed wet and flying lanes independent of each other, and which hull methods the
//! kernel takes on the water.

mod common;

use common::kernel::{assert_lane_close, block, clearance, lane, scalar_step};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wise_core::hydro::{hydro_forces_sc, HydroForces};
use wise_core::kernel::water::{forces, WaterConstants};
use wise_core::kernel::{FlightKernel, LaneBlock, Plan, F4, LANES};
use wise_core::state::{state, Controls, StateVector, H, THETA};
use wise_core::{HydroMethod, Model};

/// Largest difference allowed between the kernel's water force and the scalar one, as a share of
/// the craft's weight (N; N m over 1 m for the moment). The two differ in their sin/cos, atan2
/// and powers (a few ulp each, tests/kernel_math.rs), about 1e-15 of forces of the order of the
/// weight.
const FORCE_TOL: f64 = 1e-10;

/// Largest difference after one control step, per state entry, relative to max(1, |scalar|), as
/// in tests/kernel_step.rs.
const TOL: f64 = 1e-9;

const DT: f64 = 0.025;
const SUBSTEPS: usize = 2;

/// A random state of a take-off's water run, hull in the water: from the static float to the
/// hull nearly clear, at rest to beyond lift-off speed, trimmed nose down to well nose up,
/// heaving and pitching; with random commands.
fn wet_state(model: &Model, rng: &mut ChaCha8Rng) -> (StateVector, Controls) {
    let rest = model.craft.rest_state();
    let act = &model.craft.actuators;
    loop {
        let s = state(
            rng.random_range(0.0..1500.0),
            rest[H] + rng.random_range(-0.25..1.1),
            rng.random_range(0.0..45.0),
            rng.random_range(-1.5..1.5),
            rng.random_range(-0.06..0.22),
            rng.random_range(-0.4..0.4),
            rng.random_range(0.0..1.0),
            rng.random_range(act.elevator_min..act.elevator_max),
        );
        let c = Controls::new(
            rng.random_range(0.0..1.0),
            rng.random_range(act.elevator_min..act.elevator_max),
        );
        if clearance(model, &s) < 0.0 {
            return (s, c);
        }
    }
}

/// How many of the states met each part of the model: (displacement, blend, planing, Shuford's
/// low trim while planing, a wetted length under one beam while planing, a trim above
/// Savitsky's box while planing).
#[derive(Debug, Default)]
struct Coverage {
    displacement: usize,
    blend: usize,
    planing: usize,
    shuford: usize,
    short: usize,
    steep: usize,
}

impl Coverage {
    fn count(&mut self, hf: &HydroForces) {
        let w = hf.planing_weight;
        if w == 0.0 {
            self.displacement += 1;
        } else if w < 1.0 {
            self.blend += 1;
        } else {
            self.planing += 1;
        }
        if w > 0.0 && hf.trim_deg < 5.0 {
            self.shuford += 1;
        }
        if w > 0.0 && hf.lambda > 0.0 && hf.lambda < 1.0 {
            self.short += 1;
        }
        if w > 0.0 && hf.trim_deg > wise_core::hydro::planing::validity::TRIM_MAX_DEG {
            self.steep += 1;
        }
    }
}

#[test]
fn water_forces_match_the_scalar_hull_over_the_whole_water_run() {
    let model = common::model(HydroMethod::Planing);
    let k = WaterConstants::new(&model).expect("the planing hull is covered");
    let weight = model.craft.mass() * model.env.gravity;
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut seen = Coverage::default();
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        let states: Vec<StateVector> = (0..LANES).map(|_| wet_state(&model, &mut rng).0).collect();
        let s: [F4; 8] = std::array::from_fn(|j| F4(std::array::from_fn(|l| states[l][j])));
        let sc: Vec<(f64, f64)> = states.iter().map(|x| x[THETA].sin_cos()).collect();
        let st = F4(std::array::from_fn(|l| sc[l].0));
        let ct = F4(std::array::from_fn(|l| sc[l].1));
        let low = F4(std::array::from_fn(|l| clearance(&model, &states[l])));
        let f = forces(&k, &s, st, ct, low);
        for l in 0..LANES {
            let hf = hydro_forces_sc(
                &model.craft,
                &model.env,
                HydroMethod::Planing,
                &states[l],
                sc[l].0,
                sc[l].1,
            );
            seen.count(&hf);
            let t = hf.total();
            for (name, got, want) in [("X", f.fx.0[l], t.fx), ("Z", f.fz.0[l], t.fz), ("M", f.m.0[l], t.m)] {
                let err = (got - want).abs() / weight;
                worst = worst.max(err);
                assert!(
                    err <= FORCE_TOL,
                    "{name}: kernel {got} scalar {want} ({err:e} of the weight) at {:?} (weight {}, λ {}, trim {} deg)",
                    states[l],
                    hf.planing_weight,
                    hf.lambda,
                    hf.trim_deg
                );
            }
        }
    }
    println!("largest difference {worst:e} of the weight over 8000 wet states; {seen:?}");
    // Every part of the model was met, many times.
    for (part, n) in [
        ("displacement", seen.displacement),
        ("blend", seen.blend),
        ("planing", seen.planing),
        ("Shuford", seen.shuford),
        ("short surface", seen.short),
        ("steep trim", seen.steep),
    ] {
        assert!(n >= 100, "{part}: only {n} states");
    }
    // A dry lane gets no water force.
    let mut s = model.craft.rest_state();
    s[H] += 3.0;
    let dry: [F4; 8] = std::array::from_fn(|j| F4::splat(s[j]));
    let (st, ct) = s[THETA].sin_cos();
    let f = forces(&k, &dry, F4::splat(st), F4::splat(ct), F4::splat(clearance(&model, &s)));
    assert_eq!((f.fx.0, f.fz.0, f.m.0), ([0.0; 4], [0.0; 4], [0.0; 4]));
}

#[test]
fn kernel_step_on_the_water_matches_the_scalar_step() {
    let model = common::model(HydroMethod::Planing);
    let kernel = FlightKernel::new(&model).unwrap();
    assert!(kernel.constants().covers_water());
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let mut worst: f64 = 0.0;
    for _ in 0..500 {
        let (states, controls): (Vec<_>, Vec<_>) = (0..LANES).map(|_| wet_state(&model, &mut rng)).unzip();
        let (y, good) = kernel.step(&block(&states, &controls), DT, SUBSTEPS);
        assert_eq!(good, [true; LANES], "every wet lane is kept: {states:?}");
        for l in 0..LANES {
            let expected = scalar_step(&model, &states[l], &controls[l], DT, SUBSTEPS);
            worst = worst.max(assert_lane_close(
                &lane(&y, l),
                &expected,
                TOL,
                &states[l],
                &controls[l],
            ));
        }
    }
    println!("one control step on the water: largest relative difference {worst:e}");
}

#[test]
fn wet_and_flying_lanes_do_not_depend_on_their_neighbours() {
    let model = common::model(HydroMethod::Planing);
    let kernel = FlightKernel::new(&model).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    let (wet, wet_c): (Vec<_>, Vec<_>) = (0..LANES).map(|_| wet_state(&model, &mut rng)).unzip();
    let mut fly = model.craft.rest_state();
    fly[H] += 2.5;
    fly[2] = 40.0;
    let fly_c = Controls::new(0.6, -0.05);
    let (alone, _) = kernel.step(&block(&wet, &wet_c), DT, SUBSTEPS);
    let (flying, _) = kernel.step(&block(&[fly; LANES], &[fly_c; LANES]), DT, SUBSTEPS);
    for l in 0..LANES {
        // Lane l's wet craft beside flying ones, in every place.
        let mut s = vec![fly; LANES];
        let mut c = vec![fly_c; LANES];
        s[3 - l] = wet[l];
        c[3 - l] = wet_c[l];
        let (mixed, good) = kernel.step(&block(&s, &c), DT, SUBSTEPS);
        assert_eq!(good, [true; LANES]);
        assert_eq!(
            lane(&mixed, 3 - l),
            lane(&alone, l),
            "wet lane {l} moved to {} beside flying lanes",
            3 - l
        );
        for m in (0..LANES).filter(|&m| m != 3 - l) {
            assert_eq!(lane(&mixed, m), lane(&flying, 0), "flying lane {m} beside a wet one");
        }
    }
}

/// Lane `l` of the kernel's result `y`, entry by entry as bits.
fn bits(y: &[F4; wise_core::state::STATE_DIM], l: usize) -> Vec<u64> {
    lane(y, l).iter().map(|v| v.to_bits()).collect()
}

/// The water step's end derivative (its k₅) as the next step's k₁: given to the kernel with
/// the states it was evaluated at, every plan that may take it gives the same bits as a kernel
/// that evaluates k₁ itself, through many water steps in a row (the engine keeps it per craft);
/// a derivative that is not the state's moves the water and physics steps, so the kernel does
/// take it there, and the flight step, which checks the clearance at k₁'s own evaluation,
/// ignores it.
#[test]
fn a_water_steps_end_derivative_is_the_next_steps_first_stage_to_the_bit() {
    let model = common::model(HydroMethod::Planing);
    let kernel = FlightKernel::new(&model).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let (dt, substeps) = (2.0 * DT, 1);
    let mut kept = 0;
    for _ in 0..60 {
        let (states, controls): (Vec<_>, Vec<_>) = (0..LANES).map(|_| wet_state(&model, &mut rng)).unzip();
        let mut lanes = block(&states, &controls);
        for _ in 0..10 {
            let fresh = kernel.step_with(&lanes, dt, substeps, Plan::Water);
            let end = fresh.end_derivative.expect("the water step evaluates its end");
            kept += fresh.good.to_bools().iter().filter(|&&g| g).count();
            lanes.state = fresh.state;
            for plan in [Plan::Water, Plan::Physics, Plan::Flight] {
                let (sub_dt, n) = if plan == Plan::Physics {
                    (DT, SUBSTEPS)
                } else {
                    (dt, substeps)
                };
                let without = kernel.step_with(&lanes, sub_dt, n, plan);
                let with = kernel.step_with(
                    &LaneBlock {
                        derivative: Some(end),
                        ..lanes
                    },
                    sub_dt,
                    n,
                    plan,
                );
                for l in 0..LANES {
                    assert_eq!(bits(&with.state, l), bits(&without.state, l), "{plan:?}, lane {l}");
                }
                assert_eq!(with.good.to_bools(), without.good.to_bools(), "{plan:?}");
                assert_eq!(with.again.to_bools(), without.again.to_bools(), "{plan:?}");
                let wrong = kernel.step_with(
                    &LaneBlock {
                        derivative: Some(end.map(|d| d * 1.5)),
                        ..lanes
                    },
                    sub_dt,
                    n,
                    plan,
                );
                let moved = (0..LANES).any(|l| bits(&wrong.state, l) != bits(&without.state, l));
                assert_eq!(moved, plan != Plan::Flight, "{plan:?} takes the derivative it is given");
            }
        }
    }
    // The random states heave and pitch hard, so most water steps are refused; both outcomes are
    // met (the engine's test in tests/kernel_episodes.rs runs the smooth water run of take-offs).
    let total = 60 * 10 * LANES;
    println!("{kept} of {total} water steps kept");
    assert!(
        kept > 50 && kept < total,
        "kept and refused water steps: {kept} of {total}"
    );
}

#[test]
fn only_the_planing_hull_is_taken_on_the_water() {
    let rest = common::wise18().rest_state();
    for (method, water) in [
        (HydroMethod::Planing, true),
        (HydroMethod::Hydrostatic, false),
        (HydroMethod::Strip, false),
    ] {
        let model = common::model(method);
        let kernel = FlightKernel::new(&model).unwrap();
        assert_eq!(kernel.constants().covers_water(), water, "{method:?}");
        assert_eq!(
            kernel.constants().regime(&rest).is_some(),
            water,
            "{method:?} at rest on the water"
        );
        assert_eq!(WaterConstants::new(&model).is_some(), water);
        let controls = [Controls::new(1.0, 0.0); LANES];
        let (_, good) = kernel.step(&block(&[rest; LANES], &controls), DT, SUBSTEPS);
        assert_eq!(good, [water; LANES], "{method:?}");
    }
}
