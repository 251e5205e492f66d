//! Pure-Rust throughput of the batch engine, default step (dt = 0.025 s, 2 substeps).
//!
//! - `batch_step`: one block = a sampled reset at the static float, then `BLOCK_STEPS`
//!   control steps at full throttle: the first second from rest, displacement only (the
//!   cheapest second of the water run; the tasks' episode mix is in `benchmarks/bench_envs.py`);
//! - `regime`: the same block from the states of the paper's scripted take-off at 18 s
//!   (planing, the costliest regime) and at 30 s (flight in ground effect), commands held,
//!   N = 4096; each both through the SIMD kernel (`planing/kernel`, `flight/kernel`, the
//!   default) and through the scalar path alone (`…/scalar`, `BatchEngine::set_kernel(false)`),
//!   side by side in one run, and through the kernel with the derivative in single precision
//!   (`…/kernel-f32`, `BatchEngine::set_precision(Precision::F32)`);
//! - `kernel_call`: one kernel call (4 craft, one control step) on each instruction set against
//!   the scalar path's 4 control steps of the same craft, planing and in flight; and
//!   `kernel_call_f32`: one single-precision call (8 craft), per craft-step in the same units.
//!
//! `cargo bench -p wise-core --bench batch` (or `python benchmarks/bench_simulator.py`,
//! which runs it beside the Python measurements and reads its medians).
#![allow(missing_docs)] // criterion_group! generates undocumented items

use std::sync::Arc;

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use wise_core::batch::{BatchConfig, BatchEngine};
use wise_core::integrator::rk4_steps;
use wise_core::kernel::{FlightKernel, Isa, LaneBlock, Precision, F4, F8, LANES, LANES32};
use wise_core::scenario::{run_takeoff, TakeoffSpec, DEFAULT_SUBSTEPS};
use wise_core::state::{Controls, ELEVATOR, STATE_DIM, THROTTLE};
use wise_core::{Craft, Environment, HydroMethod, Model};

/// Control steps per measured block (1 s of simulated time at 20 Hz).
const BLOCK_STEPS: usize = 20;

fn sizes() -> Vec<usize> {
    match std::env::var("WISE_BENCH_SIZES") {
        Ok(s) => s.split(',').filter_map(|v| v.trim().parse().ok()).collect(),
        Err(_) => vec![1, 64, 1024, 4096, 65536],
    }
}

/// An engine of `n` craft on `threads` threads at the default step.
fn engine(model: &Model, n: usize, threads: usize) -> BatchEngine {
    let config = BatchConfig {
        num_craft: n,
        num_threads: Some(threads),
        ..BatchConfig::default()
    };
    BatchEngine::new(model.clone(), config).expect("config")
}

/// One measured block: `reset`, then `BLOCK_STEPS` control steps under `controls`.
fn block(engine: &mut BatchEngine, reset: impl Fn(&mut BatchEngine), controls: &[Controls]) {
    reset(engine);
    for _ in 0..BLOCK_STEPS {
        engine.step(controls).expect("step");
    }
}

fn bench(c: &mut Criterion) {
    let craft = Arc::new(Craft::load("wise18").expect("preset"));
    let model = Model::new(craft, Environment::default(), HydroMethod::Planing);
    let mut group = c.benchmark_group("batch_step");
    group.sample_size(10);
    for n in sizes() {
        for threads in [1usize, 2] {
            let mut engine = engine(&model, n, threads);
            let controls = vec![Controls::new(1.0, 0.0); n];
            let reset = |e: &mut BatchEngine| e.reset_sampled(None).expect("reset");
            group.throughput(Throughput::Elements((n * BLOCK_STEPS) as u64));
            group.bench_with_input(BenchmarkId::new(format!("threads={threads}"), n), &n, |b, _| {
                b.iter_batched_ref(|| (), |_| block(&mut engine, reset, &controls), BatchSize::PerIteration)
            });
        }
    }
    group.finish();

    let run = run_takeoff(&model, &TakeoffSpec::paper(DEFAULT_SUBSTEPS));
    let mut group = c.benchmark_group("regime");
    group.sample_size(10);
    let n = 4096;
    for (name, t, kernel, precision) in [
        ("planing/kernel", 18.0, true, Precision::F64),
        ("planing/kernel-f32", 18.0, true, Precision::F32),
        ("planing/scalar", 18.0, false, Precision::F64),
        ("flight/kernel", 30.0, true, Precision::F64),
        ("flight/kernel-f32", 30.0, true, Precision::F32),
        ("flight/scalar", 30.0, false, Precision::F64),
    ] {
        let s = run.state_at(t).expect("inside the run");
        let flat: Vec<f64> = (0..n).flat_map(|_| s.iter().copied()).collect();
        assert_eq!(flat.len(), n * STATE_DIM);
        let controls = vec![Controls::new(s[THROTTLE], s[ELEVATOR]); n];
        for threads in [1usize, 2] {
            let mut engine = engine(&model, n, threads);
            engine.set_kernel(kernel);
            engine.set_precision(precision);
            let reset = |e: &mut BatchEngine| e.reset_to(&flat, None).expect("reset");
            group.throughput(Throughput::Elements((n * BLOCK_STEPS) as u64));
            group.bench_function(BenchmarkId::new(format!("{name}/threads={threads}"), n), |b| {
                b.iter_batched_ref(|| (), |_| block(&mut engine, reset, &controls), BatchSize::PerIteration)
            });
        }
    }
    group.finish();

    // One kernel call against the scalar path on the same 4 craft, planing and in flight.
    let (dt, sub) = (wise_core::batch::DEFAULT_DT, wise_core::batch::DEFAULT_SUBSTEPS);
    let mut group = c.benchmark_group("kernel_call");
    group.throughput(Throughput::Elements(LANES as u64));
    for (regime, t) in [("planing", 18.0), ("flight", 30.0)] {
        let s = run.state_at(t).expect("inside the run");
        let u = Controls::new(s[THROTTLE], s[ELEVATOR]);
        let lanes = LaneBlock::<F4>::gather(&[&s; LANES], &[(u.throttle, u.elevator); LANES]);
        for isa in [Isa::Avx2Fma, Isa::Baseline] {
            let Some(kernel) = FlightKernel::with_isa(&model, isa) else {
                continue;
            };
            group.bench_function(format!("{regime}/kernel/{}", isa.name()), |b| {
                b.iter(|| kernel.step(std::hint::black_box(&lanes), dt, sub))
            });
        }
        group.bench_function(format!("{regime}/scalar"), |b| {
            b.iter(|| {
                let mut out = [s; LANES];
                for y in &mut out {
                    *y = rk4_steps(
                        |_, x| model.derivatives(x, &u),
                        &model.craft.actuators,
                        &u,
                        std::hint::black_box(y),
                        dt,
                        sub,
                    );
                }
                out
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("kernel_call_f32");
    group.throughput(Throughput::Elements(LANES32 as u64));
    for (regime, t) in [("planing", 18.0), ("flight", 30.0)] {
        let s = run.state_at(t).expect("inside the run");
        let lanes = LaneBlock::<F8>::gather(&[&s; LANES32], &[(s[THROTTLE], s[ELEVATOR]); LANES32]);
        for isa in [Isa::Avx2Fma, Isa::Baseline] {
            let Some(kernel) = FlightKernel::with_isa(&model, isa) else {
                continue;
            };
            group.bench_function(format!("{regime}/kernel/{}", isa.name()), |b| {
                b.iter(|| kernel.step32(std::hint::black_box(&lanes), dt, sub))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
