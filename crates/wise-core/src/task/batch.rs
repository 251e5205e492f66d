//! N episodes of one task stepped together, with Gymnasium's autoreset modes.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::config::{TaskConfig, TaskKind};
use super::episode::{Episode, Reason, EPISODE_NAMES, TERM_NAMES};
use super::observation::{observe, OBS_DIM};
use crate::batch::{advance, SERIAL_BELOW};
use crate::dynamics::Model;
use crate::error::{Result, WiseError};
use crate::state::{Controls, StateVector};

/// When ended episodes restart (Gymnasium's `AutoresetMode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AutoReset {
    /// The step after an episode ends resets it (its action is ignored, reward 0).
    NextStep,
    /// The ending step resets at once; the last observation goes to `final_obs`.
    SameStep,
    /// Never: the caller resets with a mask.
    Disabled,
}

impl std::str::FromStr for AutoReset {
    type Err = WiseError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "next_step" | "NextStep" | "NEXT_STEP" => Ok(AutoReset::NextStep),
            "same_step" | "SameStep" | "SAME_STEP" => Ok(AutoReset::SameStep),
            "disabled" | "Disabled" | "DISABLED" => Ok(AutoReset::Disabled),
            other => Err(WiseError::argument(
                "autoreset_mode",
                format!("unknown mode `{other}` (expected next_step, same_step or disabled)"),
            )),
        }
    }
}

/// What one craft's step produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CraftOutput {
    /// Observation after the step (after the reset under SAME_STEP, the reset one).
    pub obs: [f64; OBS_DIM],
    /// Reward.
    pub reward: f64,
    /// Terminated.
    pub terminated: bool,
    /// Truncated.
    pub truncated: bool,
    /// Reward terms, [`TERM_NAMES`] order.
    pub terms: [f64; TERM_NAMES.len()],
    /// Why the episode ended (0 if it did not).
    pub reason: u8,
    /// Success of the ending episode.
    pub success: bool,
    /// Episode summary (valid when it ended), [`EPISODE_NAMES`] order.
    pub episode: [f64; EPISODE_NAMES.len()],
    /// SAME_STEP: the last observation of the episode that ended.
    pub final_obs: [f64; OBS_DIM],
    /// Whether this step reset the craft (NEXT_STEP's reset step, or SAME_STEP's end).
    pub reset: bool,
    /// Φ of the observed state (0 at a terminal state); after a reset, Φ of the start.
    pub potential: f64,
    /// SAME_STEP: Φ of the last state of the episode that ended.
    pub final_potential: f64,
}

impl Default for CraftOutput {
    fn default() -> Self {
        CraftOutput {
            obs: [0.0; OBS_DIM],
            reward: 0.0,
            terminated: false,
            truncated: false,
            terms: [0.0; TERM_NAMES.len()],
            reason: 0,
            success: false,
            episode: [f64::NAN; EPISODE_NAMES.len()],
            final_obs: [0.0; OBS_DIM],
            reset: false,
            potential: 0.0,
            final_potential: 0.0,
        }
    }
}

struct Slot {
    state: StateVector,
    episode: Episode,
    faulted: bool,
    /// NEXT_STEP: the episode ended on the previous step.
    pending_reset: bool,
}

/// N episodes of one task.
pub struct TaskBatch {
    model: Model,
    cfg: TaskConfig,
    dt: f64,
    substeps: usize,
    autoreset: AutoReset,
    fallback: StateVector,
    slots: Vec<Slot>,
    out: Vec<CraftOutput>,
    pool: rayon::ThreadPool,
}

/// Map an action in [−1, 1]² (clipped) to actuator commands: throttle (a₀ + 1)/2, elevator
/// linear from the nose-up limit (a₁ = −1) to the nose-down limit (a₁ = +1).
pub fn action_to_controls(model: &Model, a: [f64; 2]) -> Controls {
    let act = &model.craft.actuators;
    let (a0, a1) = (a[0].clamp(-1.0, 1.0), a[1].clamp(-1.0, 1.0));
    Controls::new(
        0.5 * (a0 + 1.0),
        act.elevator_min + 0.5 * (a1 + 1.0) * (act.elevator_max - act.elevator_min),
    )
}

/// Start a new episode in `slot` and report its first observation in `out`.
fn restart(slot: &mut Slot, out: &mut CraftOutput, model: &Model, cfg: &TaskConfig, fallback: &StateVector) {
    slot.state = slot.episode.start(model, cfg, fallback);
    slot.faulted = false;
    slot.pending_reset = false;
    *out = CraftOutput {
        obs: observe(model, &slot.state, slot.episode.target_height, 0.0),
        reset: true,
        potential: slot.episode.potential,
        ..CraftOutput::default()
    };
}

impl TaskBatch {
    /// `n` episodes of `cfg` on `model`, integrated with `dt` × `substeps` per control step.
    pub fn new(
        model: Model,
        cfg: TaskConfig,
        n: usize,
        dt: f64,
        substeps: usize,
        num_threads: Option<usize>,
        autoreset: AutoReset,
    ) -> Result<Self> {
        cfg.validate()?;
        if n < 1 {
            return Err(WiseError::argument("num_envs", format!("must be at least 1, got {n}")));
        }
        if !(dt.is_finite() && dt > 0.0 && dt <= 1.0) || substeps < 1 {
            return Err(WiseError::argument(
                "dt",
                format!("dt must be in (0, 1] s and substeps >= 1, got {dt}, {substeps}"),
            ));
        }
        if num_threads == Some(0) {
            return Err(WiseError::argument(
                "num_threads",
                "must be at least 1 (or None for all cores)",
            ));
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(num_threads.unwrap_or(0))
            .build()
            .map_err(|e| WiseError::argument("num_threads", e.to_string()))?;
        // The trimmed state at the middle of the start box: a fallback for a draw that does
        // not trim (and a check that the task can start at all).
        let fallback = match cfg.kind {
            TaskKind::GroundEffect => {
                let (v, h) = (cfg.start.speed_range_ms, cfg.start.height_range_m);
                crate::trim::trim(&model, 0.5 * (v[0] + v[1]), 0.5 * (h[0] + h[1]))?.state
            }
            TaskKind::Takeoff => crate::scenario::takeoff::rest_state(&model, 0.0, 0.0),
        };
        let slots = (0..n)
            .map(|i| Slot {
                state: fallback,
                episode: Episode::new(ChaCha8Rng::seed_from_u64(i as u64)),
                faulted: false,
                pending_reset: false,
            })
            .collect();
        Ok(TaskBatch {
            model,
            cfg,
            dt,
            substeps,
            autoreset,
            fallback,
            slots,
            out: vec![CraftOutput::default(); n],
            pool,
        })
    }

    /// Number of episodes.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Always false.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// The task configuration.
    pub fn config(&self) -> &TaskConfig {
        &self.cfg
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Control step, s.
    pub fn control_dt(&self) -> f64 {
        self.dt * self.substeps as f64
    }

    /// Worker threads.
    pub fn num_threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// The autoreset mode.
    pub fn autoreset(&self) -> AutoReset {
        self.autoreset
    }

    /// Physical states.
    pub fn states(&self) -> Vec<StateVector> {
        self.slots.iter().map(|s| s.state).collect()
    }

    /// The outputs of the last `step` (or the observations of the last `reset`).
    pub fn outputs(&self) -> &[CraftOutput] {
        &self.out
    }

    /// Reset the episodes selected by `mask` (all if `None`). `seeds`, if given, reseeds
    /// each selected craft's stream with its own seed first (Gymnasium semantics).
    pub fn reset(&mut self, seeds: Option<&[u64]>, mask: Option<&[bool]>) -> Result<()> {
        let n = self.len();
        if let Some(m) = mask {
            if m.len() != n {
                return Err(WiseError::argument(
                    "reset_mask",
                    format!("expected {n} entries, got {}", m.len()),
                ));
            }
        }
        if let Some(s) = seeds {
            if s.len() != n {
                return Err(WiseError::argument(
                    "seed",
                    format!("expected {n} seeds, got {}", s.len()),
                ));
            }
        }
        let (model, cfg, fallback) = (&self.model, &self.cfg, &self.fallback);
        for (i, (slot, out)) in self.slots.iter_mut().zip(self.out.iter_mut()).enumerate() {
            if mask.is_some_and(|m| !m[i]) {
                continue;
            }
            if let Some(s) = seeds {
                slot.episode.rng = ChaCha8Rng::seed_from_u64(s[i]);
            }
            restart(slot, out, model, cfg, fallback);
        }
        Ok(())
    }

    /// One control step for every episode under `actions` (n rows of [−1, 1]², clipped).
    pub fn step(&mut self, actions: &[[f64; 2]]) -> Result<()> {
        let n = self.len();
        if actions.len() != n {
            return Err(WiseError::argument(
                "actions",
                format!("expected {n} rows, got {}", actions.len()),
            ));
        }
        if let Some(i) = actions.iter().position(|a| !(a[0].is_finite() && a[1].is_finite())) {
            return Err(WiseError::argument(
                "actions",
                format!("row {i} is not finite: {:?}", actions[i]),
            ));
        }
        let (model, cfg, fallback) = (&self.model, &self.cfg, &self.fallback);
        let (dt, sub, mode) = (self.dt, self.substeps, self.autoreset);
        let limit = cfg.time_limit_s;
        let work = |(slot, out): (&mut Slot, &mut CraftOutput), a: &[f64; 2]| {
            if mode == AutoReset::NextStep && slot.pending_reset {
                restart(slot, out, model, cfg, fallback);
                return;
            }
            let c = action_to_controls(model, *a);
            if !slot.faulted && !advance(model, &mut slot.state, &c, dt, sub) {
                slot.faulted = true;
            }
            let ep = &mut slot.episode;
            let (terms, terminated, truncated, reason) =
                ep.step(model, cfg, &slot.state, *a, dt * sub as f64, slot.faulted);
            let done = terminated || truncated;
            let obs = observe(model, &slot.state, ep.target_height, (ep.t / limit).min(1.0));
            *out = CraftOutput {
                obs,
                reward: terms.iter().sum(),
                terminated,
                truncated,
                terms,
                reason: reason as u8,
                success: done && ep.is_success(cfg, reason),
                episode: if done {
                    ep.summary()
                } else {
                    [f64::NAN; EPISODE_NAMES.len()]
                },
                final_obs: obs,
                reset: false,
                potential: ep.potential,
                final_potential: ep.potential,
            };
            if done {
                match mode {
                    AutoReset::NextStep => slot.pending_reset = true,
                    AutoReset::SameStep => {
                        slot.state = ep.start(model, cfg, fallback);
                        slot.faulted = false;
                        out.obs = observe(model, &slot.state, ep.target_height, 0.0);
                        out.reset = true;
                        out.potential = ep.potential;
                    }
                    AutoReset::Disabled => {}
                }
            }
        };
        if n < SERIAL_BELOW {
            self.slots
                .iter_mut()
                .zip(self.out.iter_mut())
                .zip(actions)
                .for_each(|(p, a)| work(p, a));
        } else {
            let (slots, out) = (&mut self.slots, &mut self.out);
            self.pool.install(|| {
                slots
                    .par_iter_mut()
                    .zip(out.par_iter_mut())
                    .zip(actions.par_iter())
                    .with_min_len(16)
                    .for_each(|(p, a)| work(p, a));
            });
        }
        Ok(())
    }
}

impl std::fmt::Debug for TaskBatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TaskBatch")
            .field("kind", &self.cfg.kind)
            .field("n", &self.len())
            .finish()
    }
}

/// Reasons as names, indexed by their code.
pub const REASON_NAMES: [&str; 10] = [
    "none",
    "success",
    "nose_dive",
    "porpoising",
    "water_impact",
    "pitch_limit",
    "left_ground_effect",
    "non_finite",
    "time_limit",
    "water_contact",
];

const _: () = assert!(Reason::WaterContact as usize == REASON_NAMES.len() - 1);
