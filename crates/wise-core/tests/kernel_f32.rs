//! The kernel's single-precision derivative ([`Precision::F32`]: the equations in eight f32
//! lanes, the state and the RK4 sums in f64) against the f64 kernel, over the motions the tasks
//! fly: the scripted take-off from rest (the gate: within 1e-4 m of f64), the water
//! impact and porpoising of `scenario::violent_cases`, and flight in ground effect. Every craft of
//! a batch flies the same motion, eleven of them (a full group of eight and a padded one of
//! three), so that lanes in both kinds of group are checked. Then: f32 batches bit for bit the
//! same across thread counts and batch sizes, the AVX2 + FMA and baseline instantiations giving
//! the same bits, and a hull without the kernel's water (the `hydrostatic` method) handing the
//! lanes that reach the water to the scalar path.

mod common;

use wise_core::batch::{BatchConfig, BatchEngine};
use wise_core::kernel::{Isa, Precision};
use wise_core::scenario::{violent_cases, ElevatorSchedule};
use wise_core::state::{Controls, StateVector, ELEVATOR, H, THETA, THROTTLE, X};
use wise_core::trim::trim;
use wise_core::{HydroMethod, Model};

/// The gate for a single-precision option: within 1e-4 m of f64.
const GATE_M: f64 = 1e-4;

/// Craft per batch: a group of eight and a padded group of three.
const CRAFT: usize = 11;

fn engine(model: &Model, n: usize, threads: usize, precision: Precision) -> BatchEngine {
    let mut e = BatchEngine::new(
        model.clone(),
        BatchConfig {
            num_craft: n,
            num_threads: Some(threads),
            seed: 3,
            ..BatchConfig::default()
        },
    )
    .unwrap();
    e.set_precision(precision);
    e
}

/// The states of every craft at every control instant, all started at `s0` and commanded by
/// `controls(t)` for `duration` s.
fn fly(
    model: &Model,
    s0: StateVector,
    controls: impl Fn(f64) -> Controls,
    duration: f64,
    precision: Precision,
) -> Vec<Vec<StateVector>> {
    let mut e = engine(model, CRAFT, 1, precision);
    let starts: Vec<f64> = (0..CRAFT)
        .flat_map(|_| s0.iter().copied().collect::<Vec<_>>())
        .collect();
    e.reset_to(&starts, None).unwrap();
    let dt = e.config().dt * e.config().substeps as f64;
    let mut out = vec![e.states().to_vec()];
    for k in 0..(duration / dt).round() as usize {
        let c = controls(k as f64 * dt);
        e.step(&[c; CRAFT]).unwrap();
        assert!(e.faulted().iter().all(|f| !f), "no craft is held");
        out.push(e.states().to_vec());
    }
    out
}

/// Largest |f32 − f64| of x, h (m) and pitch (rad) over every craft and control instant.
fn worst(
    model: &Model,
    name: &str,
    s0: StateVector,
    controls: impl Fn(f64) -> Controls + Copy,
    duration: f64,
) -> [f64; 3] {
    let reference = fly(model, s0, controls, duration, Precision::F64);
    let single = fly(model, s0, controls, duration, Precision::F32);
    let mut w = [0.0f64; 3];
    for (a, b) in single.iter().zip(&reference) {
        for (sa, sb) in a.iter().zip(b) {
            for (m, j) in [X, H, THETA].into_iter().enumerate() {
                w[m] = w[m].max((sa[j] - sb[j]).abs());
            }
        }
    }
    println!(
        "{name}: f32 against f64, largest |dx| {:.2e} m, |dh| {:.2e} m, |dθ| {:.2e} deg",
        w[0],
        w[1],
        w[2].to_degrees()
    );
    // Had every lane gone to the scalar path the two would agree to the bit.
    assert!(w[0] > 0.0 && w[1] > 0.0, "{name}: the f32 kernel flew the craft");
    w
}

fn kernel_runs() -> bool {
    Isa::detect() == Isa::Avx2Fma || Isa::Baseline.available()
}

#[test]
fn scripted_takeoff_stays_within_the_gate_of_f64() {
    assert!(kernel_runs());
    let model = common::model(HydroMethod::Planing);
    let schedule = ElevatorSchedule::paper();
    let mut rest = model.craft.rest_state();
    rest[THROTTLE] = 1.0;
    rest[ELEVATOR] = schedule.at(0.0);
    let reference = fly(
        &model,
        rest,
        |t| Controls::new(1.0, schedule.at(t)),
        30.0,
        Precision::F64,
    );
    let end = reference.last().unwrap()[0];
    let float = model.craft.static_float.height;
    assert!(end[H] > float + 0.5 && end[X] > 500.0, "the take-off flies: {end:?}");
    let [dx, dh, _] = worst(
        &model,
        "scripted take-off, 30 s",
        rest,
        |t| Controls::new(1.0, schedule.at(t)),
        30.0,
    );
    assert!(
        dx <= GATE_M && dh <= GATE_M,
        "x {dx:e} m, h {dh:e} m against the gate {GATE_M:e} m"
    );
}

#[test]
fn violent_motions_on_the_water_stay_within_the_gate_of_f64() {
    let model = common::model(HydroMethod::Planing);
    for v in violent_cases(&model) {
        let [dx, dh, _] = worst(&model, v.name, v.start, move |_| v.controls, v.duration_s);
        assert!(dx <= GATE_M && dh <= GATE_M, "{}: x {dx:e} m, h {dh:e} m", v.name);
    }
}

#[test]
fn ground_effect_flight_stays_within_the_gate_of_f64() {
    let model = common::model(HydroMethod::Planing);
    let cruise = trim(&model, 38.0, 1.8).expect("wise18 trims at 38 m/s, 1.8 m");
    let mut disturbed = cruise.state;
    disturbed[THETA] += 2f64.to_radians();
    let held = cruise.controls;
    let [dx, dh, _] = worst(&model, "ground-effect flight, 30 s", disturbed, move |_| held, 30.0);
    assert!(dx <= GATE_M && dh <= GATE_M, "x {dx:e} m, h {dh:e} m");
}

/// Every craft of an f32 batch of `n` ≤ 29 after 4 s from its own start under its own commands
/// (both set by its index alone): a spread of speeds, heights and pitches from the water (craft
/// 0 floats at 12 m/s) to flight.
fn spread(n: usize, threads: usize, model: &Model) -> Vec<StateVector> {
    let mut e = engine(model, n, threads, Precision::F32);
    let float = model.craft.static_float;
    let starts: Vec<f64> = (0..n)
        .flat_map(|i| {
            let f = i as f64 / 29.0;
            let s = wise_core::state::state(
                0.0,
                float.height + 2.5 * f,
                12.0 + 28.0 * f,
                0.0,
                float.pitch * (1.0 - f),
                0.0,
                0.8,
                0.0,
            );
            s.iter().copied().collect::<Vec<_>>()
        })
        .collect();
    e.reset_to(&starts, None).unwrap();
    for k in 0..80 {
        let c: Vec<Controls> = (0..n)
            .map(|i| Controls::new(0.9, -0.05 + 0.1 * ((0.3 * k as f64) + i as f64).sin()))
            .collect();
        e.step(&c).unwrap();
    }
    e.states().to_vec()
}

#[test]
fn f32_batches_are_the_same_across_threads_and_batch_sizes() {
    let model = common::model(HydroMethod::Planing);
    let a = spread(29, 1, &model);
    assert_eq!(a, spread(29, 2, &model), "1 and 2 threads");
    assert_eq!(a, spread(29, 3, &model), "1 and 3 threads");
    // Craft 0..13 share their groups of eight with other neighbours in a batch of 13.
    assert_eq!(a[..13], spread(13, 1, &model)[..], "batches of 29 and 13");
    assert!(
        a.iter().any(|s| s[H] > model.craft.static_float.height + 1.0),
        "some craft fly"
    );
}

#[test]
fn without_the_kernels_water_lanes_that_reach_it_go_to_the_scalar_path() {
    // The `hydrostatic` hull: the kernel flies lanes clear of the water only. Craft descending
    // onto it must come out as the scalar path computes them (f64), not held or lost.
    let model = common::model(HydroMethod::Hydrostatic);
    let cruise = trim(&model, 38.0, 1.8).expect("trims");
    let n = 8;
    let mut single = engine(&model, n, 1, Precision::F32);
    let mut scalar = engine(&model, n, 1, Precision::F64);
    scalar.set_kernel(false);
    let starts: Vec<f64> = (0..n)
        .flat_map(|i| {
            let mut s = cruise.state;
            s[H] -= 0.2 * i as f64;
            s[THETA] -= 0.01 * i as f64;
            s.iter().copied().collect::<Vec<_>>()
        })
        .collect();
    single.reset_to(&starts, None).unwrap();
    scalar.reset_to(&starts, None).unwrap();
    let c = vec![Controls::new(0.2, 0.1); n];
    for _ in 0..100 {
        single.step(&c).unwrap();
        scalar.step(&c).unwrap();
    }
    let low = |s: &StateVector| s[H];
    assert!(
        scalar.states().iter().any(|s| low(s) < 2.0),
        "some craft reach the water"
    );
    for (a, b) in single.states().iter().zip(scalar.states()) {
        assert!(a.iter().all(|v| v.is_finite()));
        assert!((a[H] - b[H]).abs() < 1e-2, "f32 {a:?} against the scalar path {b:?}");
    }
}

#[test]
fn both_instruction_sets_give_the_same_bits_in_f32() {
    use wise_core::kernel::{FlightKernel, LaneBlock, F8, LANES32};
    use wise_core::scenario::{run_takeoff, TakeoffSpec, DEFAULT_SUBSTEPS};
    let model = common::model(HydroMethod::Planing);
    let base = FlightKernel::with_isa(&model, Isa::Baseline).unwrap();
    let Some(avx) = FlightKernel::with_isa(&model, Isa::Avx2Fma) else {
        println!("no AVX2+FMA on this CPU: only the baseline ran");
        return;
    };
    // Eight states of the paper's take-off a call, from the float at rest to the climb (every
    // 0.1 s of the run): the water's lanes and the flight's, mixed as they come.
    let run = run_takeoff(&model, &TakeoffSpec::paper(DEFAULT_SUBSTEPS));
    let states: Vec<StateVector> = (0..400).filter_map(|k| run.state_at(0.1 * k as f64)).collect();
    assert!(states.len() >= 250, "the run covers the lift-off at 22 s");
    let (dt, sub) = (wise_core::batch::DEFAULT_DT, wise_core::batch::DEFAULT_SUBSTEPS);
    let mut good_lanes = 0;
    for group in states.chunks_exact(LANES32) {
        let refs: Vec<&StateVector> = group.iter().collect();
        let commands: Vec<(f64, f64)> = group.iter().map(|s| (s[THROTTLE], s[ELEVATOR])).collect();
        let block = LaneBlock::<F8>::gather(&refs, &commands);
        let (ya, ga) = avx.step32(&block, dt, sub);
        let (yb, gb) = base.step32(&block, dt, sub);
        assert_eq!(ga, gb);
        good_lanes += ga.iter().filter(|g| **g).count();
        for (a, b) in ya.iter().zip(&yb) {
            for l in 0..LANES32 {
                assert_eq!(a.0[l].to_bits(), b.0[l].to_bits(), "lane {l}");
            }
        }
    }
    assert!(
        good_lanes > states.len() / 2,
        "the kernel took most lanes: {good_lanes}"
    );
}
