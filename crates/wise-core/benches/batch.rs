//! Pure-Rust throughput of the batch engine: one block = a sampled reset at the static
//! float, then `BLOCK_STEPS` control steps at full throttle (the water run of a take-off,
//! the costliest regime), default step (dt = 0.025 s, 2 substeps).
//!
//! `cargo bench -p wise-core --bench batch` (or `python benchmarks/bench_simulator.py`,
//! which runs it beside the Python measurements and reads its medians).
#![allow(missing_docs)] // criterion_group! generates undocumented items

use std::sync::Arc;

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use wise_core::batch::{BatchConfig, BatchEngine};
use wise_core::state::Controls;
use wise_core::{Craft, Environment, HydroMethod, Model};

/// Control steps per measured block (1 s of simulated time at 20 Hz).
const BLOCK_STEPS: usize = 20;

fn sizes() -> Vec<usize> {
    match std::env::var("WISE_BENCH_SIZES") {
        Ok(s) => s.split(',').filter_map(|v| v.trim().parse().ok()).collect(),
        Err(_) => vec![1, 64, 1024, 4096, 65536],
    }
}

fn bench(c: &mut Criterion) {
    let craft = Arc::new(Craft::load("wise18").expect("preset"));
    let model = Model::new(craft, Environment::default(), HydroMethod::Planing);
    let mut group = c.benchmark_group("batch_step");
    group.sample_size(10);
    for n in sizes() {
        for threads in [1usize, 2] {
            let mut engine = BatchEngine::new(
                model.clone(),
                BatchConfig {
                    num_craft: n,
                    num_threads: Some(threads),
                    ..BatchConfig::default()
                },
            )
            .expect("config");
            let controls = vec![Controls::new(1.0, 0.0); n];
            group.throughput(Throughput::Elements((n * BLOCK_STEPS) as u64));
            group.bench_with_input(BenchmarkId::new(format!("threads={threads}"), n), &n, |b, _| {
                b.iter_batched_ref(
                    || (),
                    |_| {
                        engine.reset_sampled(None).expect("reset");
                        for _ in 0..BLOCK_STEPS {
                            engine.step(&controls).expect("step");
                        }
                    },
                    BatchSize::PerIteration,
                )
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
