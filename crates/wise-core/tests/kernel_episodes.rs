//! Whole episode batches with the kernel against the scalar path: the ground-effect task, the
//! take-off from airborne starts (the climb and the band) and the take-off from rest (the water
//! run through the hump, planing, lift-off), through `TaskBatch` with NEXT_STEP autoresets, on
//! the same open-loop actions. With the kernel the outputs agree with the
//! scalar path's to [`TOL`], and they stay bit for bit the same across 1, 2 and 3 threads and
//! batch sizes (a craft's trajectory depends only on its seed, its index and its actions).

mod common;

use wise_core::batch::BatchConfig;
use wise_core::kernel::Isa;
use wise_core::task::{AutoReset, CraftOutput, TaskBatch, TaskConfig, OBS_NAMES, OBS_SCALES};
use wise_core::HydroMethod;

/// Largest difference between the kernel's and the scalar path's observations and rewards over
/// whole episodes, relative to max(1, |scalar|). One step differs by about 1e-15
/// (tests/kernel_step.rs); over an episode of a stable craft the differences grow no faster than
/// the flight's own sensitivity to its initial state, and 1e-9 bounds them with room while any
/// flip of a termination test would show as an O(1) difference.
const TOL: f64 = 1e-9;

const STEPS: usize = 240;

/// A smooth open-loop action of craft `i` at step `k`: throttle near cruise, elevator sweeping
/// about trim, different for every craft, the same for every run.
fn action(i: usize, k: usize) -> [f64; 2] {
    let (t, p) = (k as f64 * 0.05, i as f64 * 0.7);
    [
        0.35 + 0.3 * (0.9 * t + p).sin(),
        -0.05 + 0.12 * (1.7 * t + 0.3 * p).sin(),
    ]
}

/// A take-off's open-loop action: full throttle, and an elevator held at one of a spread of
/// settings from nose down to well nose up (a different one for every craft), so that the batch
/// holds craft stuck behind the hump, planing, porpoising, lifting off and climbing.
fn takeoff_action(i: usize, _k: usize) -> [f64; 2] {
    [1.0, -0.30 + 0.35 * ((i * 7) % 48) as f64 / 47.0]
}

/// The task `name`; the take-off starts airborne in 80 % of the episodes, so that its craft fly.
fn task(name: &str) -> TaskConfig {
    let mut cfg = TaskConfig::load(name).unwrap();
    if name.starts_with("takeoff") {
        cfg.start.airborne = Some(wise_core::task::config::AirborneStart {
            fraction: 0.8,
            speed_range_ms: [34.0, 40.0],
            height_offset_m: 0.3,
        });
    }
    cfg
}

fn batch(cfg: &TaskConfig, n: usize, threads: usize, kernel: bool) -> TaskBatch {
    let mut b = TaskBatch::new(
        common::model(HydroMethod::Planing),
        cfg.clone(),
        BatchConfig {
            num_craft: n,
            num_threads: Some(threads),
            seed: 21,
            ..BatchConfig::default()
        },
        AutoReset::NextStep,
    )
    .unwrap();
    b.set_kernel(kernel);
    b.reset(None, None).unwrap();
    b
}

/// Every output of every step, craft-major within a step.
fn run(cfg: &TaskConfig, n: usize, threads: usize, kernel: bool) -> Vec<CraftOutput> {
    run_with(cfg, n, threads, kernel, STEPS, action)
}

/// As [`run`], for `steps` steps of the actions `act(craft, step)`.
fn run_with(
    cfg: &TaskConfig,
    n: usize,
    threads: usize,
    kernel: bool,
    steps: usize,
    act: fn(usize, usize) -> [f64; 2],
) -> Vec<CraftOutput> {
    let mut b = batch(cfg, n, threads, kernel);
    assert_eq!(b.engine().kernel_isa().is_some(), kernel);
    let mut out = Vec::with_capacity(steps * n);
    for k in 0..steps {
        let actions: Vec<[f64; 2]> = (0..n).map(|i| act(i, k)).collect();
        b.step(&actions).unwrap();
        out.extend(b.outputs().copied());
    }
    out
}

fn bits(outs: &[CraftOutput]) -> Vec<u64> {
    outs.iter()
        .flat_map(|o| {
            o.obs
                .iter()
                .chain(std::iter::once(&o.reward))
                .chain(o.terms.iter())
                .map(|v| v.to_bits())
                .chain([o.terminated as u64, o.truncated as u64, o.reason as u64, o.reset as u64])
                .collect::<Vec<_>>()
        })
        .collect()
}

/// (largest relative difference, share of outputs not bit-identical).
fn compare(kernel: &[CraftOutput], scalar: &[CraftOutput]) -> (f64, f64) {
    let mut worst: f64 = 0.0;
    let mut differ = 0;
    for (a, b) in kernel.iter().zip(scalar) {
        assert_eq!(
            (a.terminated, a.truncated, a.reason, a.reset),
            (b.terminated, b.truncated, b.reason, b.reset),
            "the episodes end alike"
        );
        let mut same = true;
        for (x, y) in a.obs.iter().chain([&a.reward]).zip(b.obs.iter().chain([&b.reward])) {
            let e = (x - y).abs() / y.abs().max(1.0);
            worst = worst.max(e);
            same &= x.to_bits() == y.to_bits();
        }
        differ += !same as usize;
    }
    (worst, differ as f64 / kernel.len() as f64)
}

/// Runs `cfg` for `steps` steps of `act` with the kernel and on the scalar path, 48 craft on 2
/// threads, and asserts that they agree to [`TOL`] and that more than `traces` of the outputs
/// differ in their bits (the kernel did run: its transcendental functions leave ulp-level traces).
/// Returns the scalar path's outputs.
fn kernel_and_scalar_agree(
    label: &str,
    cfg: &TaskConfig,
    steps: usize,
    act: fn(usize, usize) -> [f64; 2],
    traces: f64,
) -> Vec<CraftOutput> {
    let n = 48;
    let kernel = run_with(cfg, n, 2, true, steps, act);
    let scalar = run_with(cfg, n, 2, false, steps, act);
    let (worst, differ) = compare(&kernel, &scalar);
    let ends = kernel.iter().filter(|o| o.terminated || o.truncated).count();
    println!(
        "{label}: {} craft-steps, {ends} episode ends, largest relative difference {worst:e}, \
         {:.1} % of the outputs not bit-identical",
        kernel.len(),
        100.0 * differ
    );
    assert!(worst <= TOL, "{label}: {worst:e}");
    assert!(differ > traces, "{label}: the kernel path left no trace ({differ})");
    scalar
}

#[test]
fn ground_effect_episodes_agree_with_the_scalar_path() {
    kernel_and_scalar_agree("ground_effect", &task("ground_effect"), STEPS, action, 0.05);
}

#[test]
fn airborne_takeoff_episodes_agree_with_the_scalar_path() {
    kernel_and_scalar_agree("takeoff_v1", &task("takeoff_v1"), STEPS, action, 0.05);
}

#[test]
fn takeoff_episodes_from_rest_agree_with_the_scalar_path() {
    // The task file's own start (at rest or taxiing, on the water), 50 s: the whole water run of
    // every craft through the kernel's wet equations, then the climb of those that lift off.
    let cfg = TaskConfig::load("takeoff_v1").unwrap();
    let (n, steps) = (48, 1000);
    let scalar = kernel_and_scalar_agree("take-off from rest", &cfg, steps, takeoff_action, 0.5);
    // Which craft left the water at some point (the observed hull clearance 5 cm or more).
    let clearance = OBS_NAMES.iter().position(|&name| name == "hull_clearance").unwrap();
    let lifted = (0..n)
        .filter(|&i| (0..steps).any(|k| scalar[k * n + i].obs[clearance] * OBS_SCALES[clearance] > 0.05))
        .count();
    println!("take-off from rest: {lifted} of {n} craft off the water");
    assert!(
        lifted >= n / 8 && lifted < n,
        "the spread of elevators covers stuck and flying craft: {lifted}"
    );
}

#[test]
fn with_the_kernel_episodes_do_not_depend_on_threads_or_batch_size() {
    for name in ["ground_effect", "takeoff_v1"] {
        let cfg = task(name);
        let reference = bits(&run(&cfg, 40, 1, true));
        let per_step = reference.len() / STEPS;
        for (n, threads) in [(40, 2), (40, 3), (61, 2), (61, 3)] {
            let other = bits(&run(&cfg, n, threads, true));
            let width = other.len() / STEPS;
            for k in 0..STEPS {
                assert_eq!(
                    &other[k * width..k * width + per_step],
                    &reference[k * per_step..(k + 1) * per_step],
                    "{name}: step {k}, {n} craft on {threads} threads against 40 on one"
                );
            }
        }
        // A batch below the serial threshold is its first craft.
        let small = bits(&run(&cfg, 9, 2, true));
        let width = small.len() / STEPS;
        for k in 0..STEPS {
            assert_eq!(
                &small[k * width..(k + 1) * width],
                &reference[k * per_step..k * per_step + width],
                "{name}: 9 craft (serial) at step {k}"
            );
        }
    }
}

/// The derivative a kept water step leaves at a craft's state is the next step's first stage
/// (crate docs of `kernel::flight::step_lanes`): a take-off batch that keeps it from step to
/// step gives the same bits as one that must evaluate every first stage itself, a fresh batch
/// restored from the first's snapshot before each of its steps, in both precisions, over the
/// water run from rest and the climb.
#[test]
fn a_batch_that_keeps_its_end_derivatives_steps_as_one_without_them_to_the_bit() {
    use wise_core::kernel::Precision;
    let cfg = TaskConfig::load("takeoff_v1").unwrap();
    let (n, steps) = (12, 700);
    for precision in [Precision::F64, Precision::F32] {
        let mut kept = batch(&cfg, n, 1, true);
        kept.set_precision(precision);
        for k in 0..steps {
            let snap = kept.snapshot(None).unwrap();
            let mut fresh = batch(&cfg, n, 1, true);
            fresh.set_precision(precision);
            fresh.restore(&snap, None).unwrap();
            let actions: Vec<[f64; 2]> = (0..n).map(|i| takeoff_action(i, k)).collect();
            kept.step(&actions).unwrap();
            fresh.step(&actions).unwrap();
            let (a, b): (Vec<CraftOutput>, Vec<CraftOutput>) =
                (kept.outputs().copied().collect(), fresh.outputs().copied().collect());
            assert_eq!(bits(&a), bits(&b), "{precision:?}: step {k}");
        }
    }
}

#[test]
fn the_kernel_is_off_for_models_it_does_not_cover_and_on_by_default() {
    let cfg = task("ground_effect");
    let b = batch(&cfg, 4, 1, true);
    assert_eq!(b.engine().kernel_isa(), Some(Isa::detect()));
    let table = TaskBatch::new(
        wise_core::Model::new(
            std::sync::Arc::new(wise_core::Craft::load("wise18-table").unwrap()),
            wise_core::Environment::default(),
            HydroMethod::Planing,
        ),
        cfg,
        BatchConfig::default(),
        AutoReset::NextStep,
    )
    .unwrap();
    assert_eq!(table.engine().kernel_isa(), None);
}
