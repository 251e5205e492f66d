//! Model-predictive path integral control (MPPI; Williams, Aldrich & Theodorou, "Model
//! Predictive Path Integral Control: From Theory to Parallel Computation", J. Guidance,
//! Control, and Dynamics 40(2), 2017; the information-theoretic form of Williams et al.,
//! ICRA 2017) on the batch engine itself.
//!
//! At every control step, for each craft of a task batch: `samples` (K) sequences of actions
//! over `horizon` (H) control steps are drawn about the plan, ε ~ N(0, diag σ²) per step and
//! action, clipped to [−1, 1]; each is flown from a copy of the craft (its snapshot: physics,
//! episode, weather and random stream) by the task's own step, and scored by the task's own
//! reward: the cost of a sample is S = −Σ r over its horizon, up to its episode's end (the
//! end's own reward, a crash penalty say, counted). The plan moves by the importance-weighted
//! mean of the perturbations, u_t ← u_t + Σ_k w_k ε_{k,t} with
//! w_k ∝ exp(−(S_k − min S)/λ) (λ the temperature), its first action is applied, and the
//! plan is shifted by one step for the next call (warm start), the last action repeated.
//! All craft × samples are flown in one parallel pass of the engine per horizon step.
//!
//! The model the samples are flown on ([`MppiModel`]) is either the truth (the craft as the
//! task drew it, its weather and its random stream: every gust and sensor noise to come, an
//! upper bound on what a model can know), or the file's nominal craft with a fresh random
//! stream per sample: what a controller would have in practice while the task randomises the
//! real craft (the sea, being deterministic once drawn, stays known to both).

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use crate::batch::{craft_rng, BatchConfig, Interrupt};
use crate::error::{Result, WiseError};
use crate::state::{Controls, ELEVATOR, THROTTLE};
use crate::task::batch::{controls_to_action, AutoReset, TaskBatch};
use crate::variation::Variation;

/// The model MPPI's samples are flown on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MppiModel {
    /// The real craft, its weather and its random stream (perfect knowledge).
    #[default]
    True,
    /// The file's craft (no randomisation), each sample with its own random stream.
    Nominal,
}

impl MppiModel {
    /// The name [`MppiModel`]'s `from_str` reads: `"true"` or `"nominal"`.
    pub fn name(self) -> &'static str {
        match self {
            MppiModel::True => "true",
            MppiModel::Nominal => "nominal",
        }
    }
}

impl std::str::FromStr for MppiModel {
    type Err = WiseError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "true" => Ok(MppiModel::True),
            "nominal" => Ok(MppiModel::Nominal),
            other => Err(WiseError::argument(
                "model",
                format!("expected \"true\" or \"nominal\", got {other:?}"),
            )),
        }
    }
}

/// MPPI's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MppiConfig {
    /// Sampled action sequences per craft and control step, K ≥ 1. Default 256.
    pub samples: usize,
    /// Control steps per sequence, H ≥ 1. Default 30 (1.5 s at 20 Hz).
    pub horizon: usize,
    /// Temperature λ > 0 of the weights, in units of return. Default 0.05.
    pub temperature: f64,
    /// Standard deviation of the perturbation of (throttle, elevator) actions, each in
    /// (0, 2]. Default (0.03, 0.03).
    pub noise: [f64; 2],
    /// What the samples are flown on. Default the truth.
    pub model: MppiModel,
    /// Seed of the perturbations (craft i draws from stream i).
    pub seed: u64,
}

impl Default for MppiConfig {
    fn default() -> Self {
        // Chosen on WiSE-GroundEffect-v0 and its rough version (seeds 10000+): with K = 64 or
        // σ = 0.2 the weighted update chases the noise and the craft meets the water; K = 256,
        // σ = 0.03-0.05 and λ ≤ 0.1 hold the band on every seed tried.
        MppiConfig {
            samples: 256,
            horizon: 30,
            temperature: 0.05,
            noise: [0.03, 0.03],
            model: MppiModel::True,
            seed: 0,
        }
    }
}

/// Most samples × craft of one controller (the rollout batch's size).
pub const MAX_ROLLOUTS: usize = 1 << 20;
/// Longest horizon, control steps.
pub const MAX_HORIZON: usize = 1000;

impl MppiConfig {
    /// Check every field, naming the one that is wrong.
    pub fn validate(&self) -> Result<()> {
        if self.samples < 1 {
            return Err(WiseError::argument(
                "samples",
                format!("must be ≥ 1, got {}", self.samples),
            ));
        }
        if self.horizon < 1 || self.horizon > MAX_HORIZON {
            return Err(WiseError::argument(
                "horizon",
                format!(
                    "must be between 1 and {MAX_HORIZON} control steps, got {}",
                    self.horizon
                ),
            ));
        }
        if !(self.temperature.is_finite() && self.temperature > 0.0) {
            return Err(WiseError::argument(
                "temperature",
                format!("must be finite and > 0, got {}", self.temperature),
            ));
        }
        if let Some(s) = self.noise.iter().find(|s| !(s.is_finite() && **s > 0.0 && **s <= 2.0)) {
            return Err(WiseError::argument(
                "noise",
                format!("each standard deviation must be in (0, 2] (actions span [−1, 1]), got {s}"),
            ));
        }
        Ok(())
    }
}

/// MPPI for every craft of a task batch (see the module docs).
#[derive(Debug)]
pub struct Mppi {
    cfg: MppiConfig,
    num_craft: usize,
    /// The plan of each craft: `horizon` actions, craft-major.
    plans: Vec<[f64; 2]>,
    /// Whether craft i's plan starts from its actuators at the next call.
    fresh: Vec<bool>,
    /// Craft i's perturbation stream.
    rngs: Vec<ChaCha8Rng>,
    /// num_craft × samples copies, flown without auto-reset.
    rollout: TaskBatch,
    /// The identity of the batch it was made for.
    identity: u64,
    /// Reseeds of the nominal model's sample streams so far.
    draws: u64,
}

impl Mppi {
    /// A controller for the craft of `real` (its model, task and integration step).
    pub fn new(real: &TaskBatch, cfg: MppiConfig, num_threads: Option<usize>) -> Result<Self> {
        cfg.validate()?;
        let n = real.len();
        let rollouts = n
            .checked_mul(cfg.samples)
            .filter(|&r| r <= MAX_ROLLOUTS)
            .ok_or_else(|| {
                WiseError::argument(
                    "samples",
                    format!("{} samples for {n} craft exceed {MAX_ROLLOUTS} rollouts", cfg.samples),
                )
            })?;
        let mut task = real.config().clone();
        if cfg.model == MppiModel::Nominal {
            task.randomize = None;
        }
        let engine = real.engine().config();
        let config = BatchConfig {
            num_craft: rollouts,
            num_threads,
            ..*engine
        };
        let rollout = TaskBatch::new(real.model().clone(), task, config, AutoReset::Disabled)?;
        Ok(Mppi {
            cfg,
            num_craft: n,
            plans: vec![[0.0; 2]; n * cfg.horizon],
            fresh: vec![true; n],
            rngs: (0..n).map(|i| craft_rng(cfg.seed, i)).collect(),
            rollout,
            identity: real.identity(),
            draws: 0,
        })
    }

    /// The settings.
    pub fn config(&self) -> &MppiConfig {
        &self.cfg
    }

    /// Forget the plans of the craft selected by `mask` (all if `None`): the next call starts
    /// them from their actuators' current commands (a new episode).
    pub fn reset(&mut self, mask: Option<&[bool]>) -> Result<()> {
        if let Some(m) = mask {
            if m.len() != self.num_craft {
                return Err(WiseError::argument(
                    "mask",
                    format!("expected {} entries, got {}", self.num_craft, m.len()),
                ));
            }
        }
        for (i, f) in self.fresh.iter_mut().enumerate() {
            if mask.is_none_or(|m| m[i]) {
                *f = true;
            }
        }
        Ok(())
    }

    /// The actions (one per craft, in [−1, 1]²) for the current state of `real`, which must
    /// be the batch the controller was made for (same task and size).
    pub fn act(&mut self, real: &TaskBatch) -> Result<Vec<[f64; 2]>> {
        self.act_interruptible(real, None)
    }

    /// [`Mppi::act`], asking `interrupt` between blocks of the rollouts; interrupted, the
    /// plans are as they were (the perturbation streams have moved on).
    pub fn act_interruptible(
        &mut self,
        real: &TaskBatch,
        mut interrupt: Option<Interrupt<'_>>,
    ) -> Result<Vec<[f64; 2]>> {
        if real.len() != self.num_craft || real.identity() != self.identity {
            return Err(WiseError::argument(
                "env",
                "not the batch this controller was made for (task, craft, step and size must match)",
            ));
        }
        let (k, h) = (self.cfg.samples, self.cfg.horizon);
        let model = real.model().clone();
        // Start fresh plans from the actuators' commands.
        for i in 0..self.num_craft {
            if self.fresh[i] {
                let s = real.engine().states()[i];
                let a = controls_to_action(&model, &Controls::new(s[THROTTLE], s[ELEVATOR]));
                self.plans[i * h..(i + 1) * h].fill(a);
                self.fresh[i] = false;
            }
        }
        // Copies of each craft into its samples.
        for i in 0..self.num_craft {
            let snap = real.snapshot(Some(&[i]))?;
            let into: Vec<usize> = (i * k..(i + 1) * k).collect();
            self.rollout.restore(&snap, Some(&into))?;
        }
        if self.cfg.model == MppiModel::Nominal {
            self.draws += 1;
            let engine = self.rollout.engine_mut();
            for j in 0..self.num_craft * k {
                engine.set_variation(j, Variation::NOMINAL);
                // A stream of its own per call and sample (none shared with the real craft's).
                let seed = self.cfg.seed.wrapping_add(self.draws << 32).wrapping_add(j as u64);
                engine.reseed_craft(j, seed);
            }
        }
        // Perturbations ε (craft, sample, step), each craft from its own stream.
        let noise = self.cfg.noise;
        let mut eps = vec![[0.0f64; 2]; self.num_craft * k * h];
        for (i, rng) in self.rngs.iter_mut().enumerate() {
            for e in &mut eps[i * k * h..(i + 1) * k * h] {
                *e = [
                    noise[0] * rng.sample::<f64, _>(StandardNormal),
                    noise[1] * rng.sample::<f64, _>(StandardNormal),
                ];
            }
        }
        // Fly every sample over the horizon; the applied perturbation is the one after clipping.
        let rollouts = self.num_craft * k;
        let mut cost = vec![0.0f64; rollouts];
        let mut done = vec![false; rollouts];
        let mut actions = vec![[0.0f64; 2]; rollouts];
        for t in 0..h {
            for (j, a) in actions.iter_mut().enumerate() {
                let (i, s) = (j / k, j % k);
                let u = self.plans[i * h + t];
                let e = &mut eps[(i * k + s) * h + t];
                for c in 0..2 {
                    let v = (u[c] + e[c]).clamp(-1.0, 1.0);
                    e[c] = v - u[c];
                    a[c] = v;
                }
            }
            let stop: Option<Interrupt<'_>> = match interrupt {
                Some(ref mut f) => Some(&mut **f),
                None => None,
            };
            self.rollout.step_interruptible(&actions, stop)?;
            for (out, (c, d)) in self.rollout.outputs().zip(cost.iter_mut().zip(done.iter_mut())) {
                if !*d {
                    *c -= out.reward;
                    *d = out.terminated || out.truncated;
                }
            }
        }
        // The importance-weighted update, the first action out, the plan shifted.
        let lambda = self.cfg.temperature;
        let mut out = Vec::with_capacity(self.num_craft);
        for i in 0..self.num_craft {
            let costs = &cost[i * k..(i + 1) * k];
            let best = costs.iter().copied().fold(f64::INFINITY, f64::min);
            let weights: Vec<f64> = costs
                .iter()
                .map(|&c| {
                    if c.is_finite() {
                        (-(c - best) / lambda).exp()
                    } else {
                        0.0
                    }
                })
                .collect();
            let total: f64 = weights.iter().sum();
            let plan = &mut self.plans[i * h..(i + 1) * h];
            if total > 0.0 && total.is_finite() {
                for (t, u) in plan.iter_mut().enumerate() {
                    for c in 0..2 {
                        let shift: f64 = (0..k).map(|s| weights[s] * eps[(i * k + s) * h + t][c]).sum();
                        u[c] = (u[c] + shift / total).clamp(-1.0, 1.0);
                    }
                }
            }
            out.push(plan[0]);
            // Warm start: shift by one step, the last action repeated.
            plan.rotate_left(1);
            if h >= 2 {
                plan[h - 1] = plan[h - 2];
            }
        }
        Ok(out)
    }
}
