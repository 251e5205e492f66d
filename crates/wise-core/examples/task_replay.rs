//! The pure-Rust side of `benchmarks/bench_envs.py`: a task batch stepped through a recorded
//! sequence of actions, timed with no Python in the loop.
//!
//! ```text
//! cargo run --release -p wise-core --example task_replay -- --task takeoff_v1 --num-envs 4096 \
//!     --actions FILE [--craft wise18] [--threads 2] [--seed 0] [--repeats 3] [--serial-below N] \
//!     [--outputs] [--precision f64|f32]
//! ```
//!
//! `FILE` holds the actions as raw little-endian f32, T × N × 2 (step-major, then craft, then
//! throttle and elevator actions in [−1, 1]), as numpy's `tofile` writes a C-ordered
//! (T, N, 2) float32 array. Craft i is seeded with `seed + i`, as `WiseVectorEnv.reset(seed=)`
//! seeds it, and the batch auto-resets on the next step, so replaying the actions a controller
//! gave in the Python env flies the same episodes. Each repeat resets and steps through all T
//! steps; the output is one JSON line with the median wall time and env-steps per second.
//! `--serial-below N` runs batches of fewer than N craft on the calling thread (default: the
//! engine's own threshold, `wise_core::batch::BatchEngine::serial_below`). `--outputs` writes
//! each step's outputs (observations, rewards, flags, reward terms, episode summaries, states)
//! into flat buffers in the step's own pass (`TaskBatch::step_into`), as the Python binding
//! does into its arrays: the same work as `WiseVectorEnv.step` less the Python layer.
//! `--precision` sets the SIMD kernel's (`wise_core::kernel::Precision`; default f64).

use std::time::Instant;

use wise_core::batch::BatchConfig;
use wise_core::kernel::Precision;
use wise_core::task::rows::OutputBuffers;
use wise_core::task::{AutoReset, TaskBatch, TaskConfig};
use wise_core::{Craft, Environment, HydroMethod, Model};

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}

struct Args {
    task: String,
    craft: String,
    num_envs: usize,
    threads: usize,
    seed: u64,
    repeats: usize,
    actions: String,
    serial_below: Option<usize>,
    outputs: bool,
    precision: Precision,
}

fn parse() -> Result<Args, String> {
    let mut a = Args {
        task: "takeoff_v1".into(),
        craft: "wise18".into(),
        num_envs: 0,
        threads: 2,
        seed: 0,
        repeats: 3,
        actions: String::new(),
        serial_below: None,
        outputs: false,
        precision: Precision::default(),
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or_else(|| format!("{flag} needs a value"));
        match flag.as_str() {
            "--task" => a.task = value()?,
            "--craft" => a.craft = value()?,
            "--num-envs" => a.num_envs = value()?.parse().map_err(|e| format!("--num-envs: {e}"))?,
            "--threads" => a.threads = value()?.parse().map_err(|e| format!("--threads: {e}"))?,
            "--seed" => a.seed = value()?.parse().map_err(|e| format!("--seed: {e}"))?,
            "--repeats" => a.repeats = value()?.parse().map_err(|e| format!("--repeats: {e}"))?,
            "--actions" => a.actions = value()?,
            "--serial-below" => a.serial_below = Some(value()?.parse().map_err(|e| format!("--serial-below: {e}"))?),
            "--outputs" => a.outputs = true,
            "--precision" => a.precision = Precision::parse(&value()?).map_err(|e| e.to_string())?,
            other => return Err(format!("unknown argument {other}")),
        }
    }
    if a.num_envs == 0 || a.actions.is_empty() || a.repeats == 0 {
        return Err("--num-envs N (>= 1), --actions FILE and --repeats (>= 1) are required".into());
    }
    Ok(a)
}

fn run() -> Result<(), String> {
    let args = parse()?;
    let bytes = std::fs::read(&args.actions).map_err(|e| format!("--actions {}: {e}", args.actions))?;
    let row = args.num_envs * 2 * 4;
    if bytes.is_empty() || bytes.len() % row != 0 {
        return Err(format!(
            "--actions: {} bytes is not a whole number of steps of {} craft × 2 f32",
            bytes.len(),
            args.num_envs
        ));
    }
    let values: Vec<f64> = bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64)
        .collect();
    let steps: Vec<Vec<[f64; 2]>> = values
        .chunks_exact(args.num_envs * 2)
        .map(|s| s.chunks_exact(2).map(|p| [p[0], p[1]]).collect())
        .collect();

    let cfg = TaskConfig::load(&args.task).map_err(|e| e.to_string())?;
    let craft = Craft::load(&args.craft).map_err(|e| e.to_string())?;
    let model = Model::new(std::sync::Arc::new(craft), Environment::default(), HydroMethod::Planing);
    let config = BatchConfig {
        num_craft: args.num_envs,
        num_threads: Some(args.threads),
        ..BatchConfig::default()
    };
    let mut batch = TaskBatch::new(model, cfg, config, AutoReset::NextStep).map_err(|e| e.to_string())?;
    batch.set_precision(args.precision);
    if let Some(n) = args.serial_below {
        batch.set_serial_below(n);
    }
    let seeds: Vec<Option<u64>> = (0..args.num_envs as u64).map(|i| Some(args.seed + i)).collect();
    let mut buffers = args.outputs.then(|| OutputBuffers::new(args.num_envs));
    let mut times = Vec::with_capacity(args.repeats);
    for _ in 0..args.repeats {
        batch.reset(Some(&seeds), None).map_err(|e| e.to_string())?;
        let t0 = Instant::now();
        for a in &steps {
            let rows = buffers.as_mut().map(OutputBuffers::rows);
            batch.step_into(a, rows, None).map_err(|e| e.to_string())?;
        }
        times.push(t0.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    let env_steps = (steps.len() * args.num_envs) as f64;
    println!(
        "{{\"task\": \"{}\", \"num_envs\": {}, \"threads\": {}, \"steps\": {}, \"median_s\": {median}, \
         \"env_steps_per_s\": {}, \"outputs\": {}, \"precision\": \"{}\"}}",
        args.task,
        args.num_envs,
        args.threads,
        steps.len(),
        env_steps / median,
        args.outputs,
        args.precision.name()
    );
    Ok(())
}
