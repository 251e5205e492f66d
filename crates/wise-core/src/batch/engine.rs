//! The engine itself: storage, stepping, resets, rollouts.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::StartDistribution;
use crate::dynamics::{ForceBreakdown, Model};
use crate::error::{Result, WiseError};
use crate::integrator::rk4_step;
use crate::state::{Controls, StateVector, CONTROL_DIM, STATE_DIM};

/// Below this many craft a step runs on the calling thread: the threads cost more than
/// they give (measured in `benchmarks/`).
pub const SERIAL_BELOW: usize = 64;
/// Craft per parallel work item.
const CHUNK: usize = 32;
/// Largest batch, craft.
pub const MAX_CRAFT: usize = 1 << 22;

/// How the engine integrates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchConfig {
    /// Number of craft, 1 ..= 4 194 304.
    pub num_craft: usize,
    /// Physics step, s, in (0, 1]. Default 0.025 (the step study).
    pub dt: f64,
    /// Physics steps per control step, ≥ 1. Default 2 (20 Hz control).
    pub substeps: usize,
    /// Worker threads of the engine's own pool; `None`: all cores.
    pub num_threads: Option<usize>,
    /// Seed of the per-craft random streams.
    pub seed: u64,
}

impl Default for BatchConfig {
    fn default() -> Self {
        BatchConfig {
            num_craft: 1,
            dt: 0.025,
            substeps: 2,
            num_threads: None,
            seed: 0,
        }
    }
}

/// Many craft of one type, stepped together.
pub struct BatchEngine {
    model: Model,
    config: BatchConfig,
    states: Vec<StateVector>,
    faulted: Vec<bool>,
    rngs: Vec<ChaCha8Rng>,
    start: StartDistribution,
    pool: rayon::ThreadPool,
}

impl std::fmt::Debug for BatchEngine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BatchEngine")
            .field("config", &self.config)
            .field("threads", &self.pool.current_num_threads())
            .finish()
    }
}

/// The random stream of craft `index` under `seed`: ChaCha8 keyed by the seed, on the
/// craft's own 64-bit stream.
pub fn craft_rng(seed: u64, index: usize) -> ChaCha8Rng {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(index as u64);
    r
}

/// Advance one craft by one control step of `substeps` RK4 steps; `false` (and the state
/// left as it was) if the result is not finite.
#[inline]
pub(crate) fn advance(model: &Model, s: &mut StateVector, c: &Controls, dt: f64, substeps: usize) -> bool {
    let mut y = *s;
    for _ in 0..substeps {
        y = rk4_step(|x| model.derivatives(x, c), &y, dt);
    }
    if y.iter().all(|v| v.is_finite()) {
        *s = y;
        true
    } else {
        false
    }
}

fn check_controls(controls: &[Controls], n: usize) -> Result<()> {
    if controls.len() != n {
        return Err(WiseError::argument(
            "controls",
            format!("expected {n} rows (one per craft), got {}", controls.len()),
        ));
    }
    if let Some(i) = controls
        .iter()
        .position(|c| !(c.throttle.is_finite() && c.elevator.is_finite()))
    {
        return Err(WiseError::argument(
            "controls",
            format!(
                "row {i} is not finite ({:?}, {:?})",
                controls[i].throttle, controls[i].elevator
            ),
        ));
    }
    Ok(())
}

impl BatchEngine {
    /// An engine of `config.num_craft` craft of `model`, all at the static float at rest.
    pub fn new(model: Model, config: BatchConfig) -> Result<Self> {
        if config.num_craft < 1 || config.num_craft > MAX_CRAFT {
            return Err(WiseError::argument(
                "num_craft",
                format!("must be between 1 and {MAX_CRAFT}, got {}", config.num_craft),
            ));
        }
        if !(config.dt.is_finite() && config.dt > 0.0 && config.dt <= 1.0) {
            return Err(WiseError::argument(
                "dt",
                format!("must be in (0, 1] s, got {}", config.dt),
            ));
        }
        if config.substeps < 1 || config.substeps > 10_000 {
            return Err(WiseError::argument(
                "substeps",
                format!("must be between 1 and 10000, got {}", config.substeps),
            ));
        }
        if config.num_threads == Some(0) {
            return Err(WiseError::argument(
                "num_threads",
                "must be at least 1 (or None for all cores)",
            ));
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(config.num_threads.unwrap_or(0))
            .thread_name(|i| format!("wise-batch-{i}"))
            .build()
            .map_err(|e| WiseError::argument("num_threads", e.to_string()))?;
        let rest = crate::scenario::takeoff::rest_state(&model, 0.0, 0.0);
        let n = config.num_craft;
        Ok(BatchEngine {
            states: vec![rest; n],
            faulted: vec![false; n],
            rngs: (0..n).map(|i| craft_rng(config.seed, i)).collect(),
            start: StartDistribution::default(),
            model,
            config,
            pool,
        })
    }

    /// The model every craft follows.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The configuration.
    pub fn config(&self) -> &BatchConfig {
        &self.config
    }

    /// Number of craft.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Always false: an engine has at least one craft.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// Worker threads of the engine's pool.
    pub fn num_threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// Control step, s: dt × substeps.
    pub fn control_dt(&self) -> f64 {
        self.config.dt * self.config.substeps as f64
    }

    /// The states, one per craft.
    pub fn states(&self) -> &[StateVector] {
        &self.states
    }

    /// Which craft have been held because their state turned non-finite.
    pub fn faulted(&self) -> &[bool] {
        &self.faulted
    }

    /// The distribution sampled by [`BatchEngine::reset_sampled`].
    pub fn set_start_distribution(&mut self, start: StartDistribution) {
        self.start = start;
    }

    /// Write the states into `out` (`num_craft × STATE_DIM`, row-major).
    pub fn copy_states_to(&self, out: &mut [f64]) {
        for (row, s) in out.chunks_exact_mut(STATE_DIM).zip(&self.states) {
            row.copy_from_slice(s.as_slice());
        }
    }

    fn mask_check(&self, mask: Option<&[bool]>) -> Result<()> {
        match mask {
            Some(m) if m.len() != self.len() => Err(WiseError::argument(
                "mask",
                format!("expected {} entries (one per craft), got {}", self.len(), m.len()),
            )),
            _ => Ok(()),
        }
    }

    /// Set the craft selected by `mask` (all if `None`) to the rows of `states`
    /// (`num_craft × STATE_DIM`, row-major; rows of unselected craft are ignored).
    /// Clears their fault flags.
    pub fn reset_to(&mut self, states: &[f64], mask: Option<&[bool]>) -> Result<()> {
        self.mask_check(mask)?;
        if states.len() != self.len() * STATE_DIM {
            return Err(WiseError::argument(
                "state",
                format!("expected {} × {STATE_DIM} values, got {}", self.len(), states.len()),
            ));
        }
        for (i, row) in states.chunks_exact(STATE_DIM).enumerate() {
            if mask.is_none_or(|m| m[i]) {
                if let Some(v) = row.iter().find(|v| !v.is_finite()) {
                    return Err(WiseError::argument(
                        "state",
                        format!("row {i} has a non-finite value {v}"),
                    ));
                }
            }
        }
        for (i, row) in states.chunks_exact(STATE_DIM).enumerate() {
            if mask.is_none_or(|m| m[i]) {
                self.states[i] = StateVector::from_column_slice(row);
                self.faulted[i] = false;
            }
        }
        Ok(())
    }

    /// Reset the craft selected by `mask` (all if `None`) to a start drawn from each one's
    /// own random stream. Clears their fault flags.
    pub fn reset_sampled(&mut self, mask: Option<&[bool]>) -> Result<()> {
        self.mask_check(mask)?;
        let craft = &*self.model.craft;
        for i in 0..self.len() {
            if mask.is_none_or(|m| m[i]) {
                self.states[i] = self.start.sample(craft, &mut self.rngs[i]);
                self.faulted[i] = false;
            }
        }
        Ok(())
    }

    /// Reseed every craft's stream: craft i continues on stream i of `seed`.
    pub fn reseed(&mut self, seed: u64) {
        self.config.seed = seed;
        for (i, r) in self.rngs.iter_mut().enumerate() {
            *r = craft_rng(seed, i);
        }
    }

    /// One control step for every craft: `controls[i]` is held over craft i's substeps.
    /// A craft whose new state would not be finite keeps its old state and is flagged.
    pub fn step(&mut self, controls: &[Controls]) -> Result<()> {
        check_controls(controls, self.len())?;
        let (model, dt, sub) = (&self.model, self.config.dt, self.config.substeps);
        let work = |(s, f): (&mut StateVector, &mut bool), c: &Controls| {
            if !*f && !advance(model, s, c, dt, sub) {
                *f = true;
            }
        };
        if self.len() < SERIAL_BELOW {
            self.states
                .iter_mut()
                .zip(self.faulted.iter_mut())
                .zip(controls)
                .for_each(|(p, c)| work(p, c));
        } else {
            let (states, faulted) = (&mut self.states, &mut self.faulted);
            self.pool.install(|| {
                states
                    .par_iter_mut()
                    .zip(faulted.par_iter_mut())
                    .zip(controls.par_iter())
                    .with_min_len(CHUNK)
                    .for_each(|(p, c)| work(p, c));
            });
        }
        Ok(())
    }

    /// An open-loop rollout from the current states: `controls` holds `steps × num_craft`
    /// rows (step-major). Returns `(steps + 1) × num_craft` states (step-major), the first
    /// being the current ones; the engine's states end at the last. Each craft runs its
    /// whole sequence on one thread. A craft that turns non-finite is held and flagged.
    pub fn rollout(&mut self, controls: &[Controls], steps: usize) -> Result<Vec<StateVector>> {
        let n = self.len();
        if controls.len() != steps * n {
            return Err(WiseError::argument(
                "controls",
                format!("expected {steps} × {n} rows, got {}", controls.len()),
            ));
        }
        if let Some(i) = controls
            .iter()
            .position(|c| !(c.throttle.is_finite() && c.elevator.is_finite()))
        {
            return Err(WiseError::argument(
                "controls",
                format!("controls[{}, {}] is not finite", i / n, i % n),
            ));
        }
        let mut out = vec![StateVector::zeros(); (steps + 1) * n];
        let (model, dt, sub) = (&self.model, self.config.dt, self.config.substeps);
        // Work craft-major, then transpose into step-major output.
        let mut per_craft = vec![StateVector::zeros(); (steps + 1) * n];
        let run = |i: usize, (s, f): (&mut StateVector, &mut bool), hist: &mut [StateVector]| {
            hist[0] = *s;
            for k in 0..steps {
                if !*f && !advance(model, s, &controls[k * n + i], dt, sub) {
                    *f = true;
                }
                hist[k + 1] = *s;
            }
        };
        let (states, faulted) = (&mut self.states, &mut self.faulted);
        if n < SERIAL_BELOW {
            for (i, ((s, f), hist)) in states
                .iter_mut()
                .zip(faulted.iter_mut())
                .zip(per_craft.chunks_mut(steps + 1))
                .enumerate()
            {
                run(i, (s, f), hist);
            }
        } else {
            self.pool.install(|| {
                states
                    .par_iter_mut()
                    .zip(faulted.par_iter_mut())
                    .zip(per_craft.par_chunks_mut(steps + 1))
                    .enumerate()
                    .for_each(|(i, ((s, f), hist))| run(i, (s, f), hist));
            });
        }
        for i in 0..n {
            for k in 0..=steps {
                out[k * n + i] = per_craft[i * (steps + 1) + k];
            }
        }
        Ok(out)
    }

    /// The force breakdown of every craft at its current state.
    pub fn forces(&self) -> Vec<ForceBreakdown> {
        let model = &self.model;
        if self.len() < SERIAL_BELOW {
            self.states.iter().map(|s| model.forces(s)).collect()
        } else {
            self.pool.install(|| {
                self.states
                    .par_iter()
                    .with_min_len(CHUNK)
                    .map(|s| model.forces(s))
                    .collect()
            })
        }
    }

    /// d(state)/dt for arbitrary states and controls (`m × STATE_DIM` and
    /// `m × CONTROL_DIM`, row-major), written to `out` (`m × STATE_DIM`).
    pub fn derivatives(&self, states: &[f64], controls: &[f64], out: &mut [f64]) -> Result<()> {
        let m = states.len() / STATE_DIM;
        if states.len() != m * STATE_DIM || controls.len() != m * CONTROL_DIM || out.len() != states.len() {
            return Err(WiseError::argument(
                "controls",
                format!(
                    "states ({} values) and controls ({} values) must hold the same number of rows of {STATE_DIM} and {CONTROL_DIM}",
                    states.len(),
                    controls.len()
                ),
            ));
        }
        if let Some(i) = states.iter().position(|v| !v.is_finite()) {
            return Err(WiseError::argument(
                "state",
                format!("row {} is not finite", i / STATE_DIM),
            ));
        }
        if let Some(i) = controls.iter().position(|v| !v.is_finite()) {
            return Err(WiseError::argument(
                "controls",
                format!("row {} is not finite", i / CONTROL_DIM),
            ));
        }
        let model = &self.model;
        let one = |(o, (s, c)): (&mut [f64], (&[f64], &[f64]))| {
            let d = model.derivatives(&StateVector::from_column_slice(s), &Controls::new(c[0], c[1]));
            o.copy_from_slice(d.as_slice());
        };
        let rows = out
            .chunks_exact_mut(STATE_DIM)
            .zip(states.chunks_exact(STATE_DIM).zip(controls.chunks_exact(CONTROL_DIM)));
        if m < SERIAL_BELOW {
            rows.for_each(one);
        } else {
            let rows: Vec<_> = rows.collect();
            self.pool.install(|| rows.into_par_iter().for_each(one));
        }
        Ok(())
    }
}
