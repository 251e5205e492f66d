//! N episodes of one task stepped together, with Gymnasium's autoreset modes.

use serde::{Deserialize, Serialize};

use super::config::{StartConfig, TaskConfig};
use super::episode::{Episode, Reason, EPISODE_NAMES, TERM_NAMES};
use super::observation::{physical_in, scaled, OBS_DIM};
use super::rows::OutputRows;
use super::sensors::{Instruments, SENSED};
use crate::batch::{craft_rng, BatchConfig, BatchEngine, CraftMut, EngineSnapshot, Interrupt};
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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

/// One craft's task bookkeeping beside its physics in the engine.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
struct TaskCraft {
    episode: Episode,
    /// Its sensors' delay line (empty without `[sensors]`).
    instruments: Instruments,
    /// NEXT_STEP: the episode ended on the previous step.
    pending_reset: bool,
    /// What its last step or reset produced.
    out: CraftOutput,
}

/// The task's part of a snapshot: the engine's craft and their episodes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaskSnapshot {
    /// The physics and the random streams.
    pub engine: EngineSnapshot,
    crafts: Vec<TaskCraft>,
}

/// N episodes of one task: the craft of a [`BatchEngine`] and their episodes.
pub struct TaskBatch {
    engine: BatchEngine,
    cfg: TaskConfig,
    /// The start distribution of every reset: the task file's, or a curriculum's.
    start: StartConfig,
    autoreset: AutoReset,
    fallback: StateVector,
    sensing: Sensing,
    crafts: Vec<TaskCraft>,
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

/// The inverse of [`action_to_controls`]: the action (clipped to [−1, 1]²) that commands
/// `controls` (throttle in [0, 1], elevator in rad).
pub fn controls_to_action(model: &Model, c: &Controls) -> [f64; 2] {
    let act = &model.craft.actuators;
    [
        (2.0 * c.throttle - 1.0).clamp(-1.0, 1.0),
        (2.0 * (c.elevator - act.elevator_min) / (act.elevator_max - act.elevator_min) - 1.0).clamp(-1.0, 1.0),
    ]
}

/// What the sensors of a task add: noise deviations per sensed entry and the latency, steps
/// (`None`: the observation is exact).
type Sensing = Option<([f64; SENSED], usize)>;

/// The observation of a craft at `s` in `local`, through the sensors when the task has them
/// (`reset`: a new episode's first).
#[allow(clippy::too_many_arguments)]
fn observation<R: rand::Rng + ?Sized>(
    model: &Model,
    s: &StateVector,
    local: &crate::weather::Local<'_>,
    ep: &Episode,
    time_fraction: f64,
    sensing: &Sensing,
    instruments: &mut Instruments,
    reset: bool,
    rng: &mut R,
) -> [f64; OBS_DIM] {
    let raw = physical_in(model, s, local, ep.target_height, time_fraction);
    match sensing {
        None => scaled(&raw),
        Some((dev, latency)) if reset => instruments.reset(dev, *latency, &raw, rng),
        Some((dev, latency)) => instruments.read(dev, *latency, &raw, rng),
    }
}

/// Start a new episode for `craft` and report its first observation.
fn restart(
    mut craft: CraftMut<'_>,
    tc: &mut TaskCraft,
    model: &Model,
    (cfg, start, sensing): (&TaskConfig, &StartConfig, &Sensing),
    fallback: &StateVector,
) {
    *craft.state = tc.episode.start(model, cfg, start, fallback, craft.rng);
    *craft.faulted = false;
    craft.new_episode(model);
    let local = craft.weather.local(0.0);
    tc.episode.start_in(model, cfg, craft.state, &local);
    tc.pending_reset = false;
    let obs = observation(
        model,
        craft.state,
        &local,
        &tc.episode,
        0.0,
        sensing,
        &mut tc.instruments,
        true,
        craft.rng,
    );
    tc.out = CraftOutput {
        obs,
        reset: true,
        potential: tc.episode.potential,
        ..CraftOutput::default()
    };
}

impl TaskBatch {
    /// `config.num_craft` episodes of `cfg` on `model`, integrated as `config` says
    /// (`config.seed` seeds the craft's streams as in the engine; `reset` may reseed each).
    pub fn new(model: Model, mut cfg: TaskConfig, config: BatchConfig, autoreset: AutoReset) -> Result<Self> {
        cfg.validate()?;
        // Ranges that draw only the file's craft are no randomisation.
        cfg.randomize = cfg.randomize.filter(|r| !r.is_nominal());
        let mut engine = BatchEngine::named(model, config, "num_envs")?;
        engine.set_weather(Some(cfg.weather()))?;
        engine.set_randomize(cfg.randomize.clone())?;
        let model = engine.model();
        // The trimmed state at the middle of the start box: a fallback for a draw that does
        // not trim (and a check that the task can start at all).
        let fallback = match cfg.trimmed_start() {
            Some((v, h)) => crate::trim::trim(model, 0.5 * (v[0] + v[1]), 0.5 * (h[0] + h[1]))?.state,
            None => model.craft.rest_state(),
        };
        let n = engine.len();
        let sensing = cfg.sensors.as_ref().map(|c| (c.deviations(), c.latency_steps));
        Ok(TaskBatch {
            engine,
            sensing,
            start: cfg.start.clone(),
            cfg,
            autoreset,
            fallback,
            crafts: vec![TaskCraft::default(); n],
        })
    }

    /// Number of episodes.
    pub fn len(&self) -> usize {
        self.engine.len()
    }

    /// Always false.
    pub fn is_empty(&self) -> bool {
        self.engine.is_empty()
    }

    /// The task configuration.
    pub fn config(&self) -> &TaskConfig {
        &self.cfg
    }

    /// The engine that integrates the craft.
    pub fn engine(&self) -> &BatchEngine {
        &self.engine
    }

    /// The engine, to change its craft in place (MPPI's copies).
    pub(crate) fn engine_mut(&mut self) -> &mut BatchEngine {
        &mut self.engine
    }

    /// Where a step runs: see [`BatchEngine::set_serial_below`] (no result changes).
    pub fn set_serial_below(&mut self, craft: usize) {
        self.engine.set_serial_below(craft);
    }

    /// Whether steps run the craft the SIMD kernel covers through it (default) or every
    /// craft through the scalar path: see [`BatchEngine::set_kernel`].
    pub fn set_kernel(&mut self, enabled: bool) {
        self.engine.set_kernel(enabled);
    }

    /// The precision of the kernel's derivative: see [`BatchEngine::set_precision`].
    pub fn set_precision(&mut self, precision: crate::kernel::Precision) {
        self.engine.set_precision(precision);
    }

    /// The model.
    pub fn model(&self) -> &Model {
        self.engine.model()
    }

    /// Control step, s.
    pub fn control_dt(&self) -> f64 {
        self.engine.control_dt()
    }

    /// Worker threads.
    pub fn num_threads(&self) -> usize {
        self.engine.num_threads()
    }

    /// The autoreset mode.
    pub fn autoreset(&self) -> AutoReset {
        self.autoreset
    }

    /// Physical states.
    pub fn states(&self) -> &[StateVector] {
        self.engine.states()
    }

    /// The outputs of the last `step` (or the observations of the last `reset`), one per craft.
    pub fn outputs(&self) -> impl ExactSizeIterator<Item = &CraftOutput> {
        self.crafts.iter().map(|c| &c.out)
    }

    /// The outputs of the craft in `range`.
    pub(super) fn outputs_in(&self, range: std::ops::Range<usize>) -> impl Iterator<Item = &CraftOutput> {
        self.crafts[range].iter().map(|c| &c.out)
    }

    /// The start distribution of every reset from now on (explicit and automatic): `Some` a
    /// curriculum's, validated as the task file's `[start]` would be; `None` the task file's.
    pub fn set_start(&mut self, start: Option<StartConfig>) -> Result<()> {
        let start = start.unwrap_or_else(|| self.cfg.start.clone());
        start.validate(self.cfg.kind)?;
        self.start = start;
        Ok(())
    }

    /// The start distribution in force.
    pub fn start(&self) -> &StartConfig {
        &self.start
    }

    /// The episode bookkeeping of craft `i`.
    pub fn episode(&self, i: usize) -> &Episode {
        &self.crafts[i].episode
    }

    /// Reset the episodes selected by `mask` (all if `None`). `seeds`, if given, first
    /// gives each selected craft with a seed a stream of its own (Gymnasium semantics:
    /// stream 0 of that seed); the others continue on their streams.
    pub fn reset(&mut self, seeds: Option<&[Option<u64>]>, mask: Option<&[bool]>) -> Result<()> {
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
        let plan: Vec<(bool, Option<u64>)> = (0..n)
            .map(|i| (mask.is_none_or(|m| m[i]), seeds.and_then(|s| s[i])))
            .collect();
        let model = self.engine.model().clone();
        let (task, fallback) = ((&self.cfg, &self.start, &self.sensing), &self.fallback);
        self.engine
            .for_each_craft(&mut self.crafts, &plan, |craft, tc, &(chosen, seed)| {
                if chosen {
                    if let Some(seed) = seed {
                        *craft.rng = craft_rng(seed, 0);
                    }
                    restart(craft, tc, &model, task, fallback);
                }
            });
        Ok(())
    }

    /// One control step for every episode under `actions` (n rows of [−1, 1]², clipped).
    pub fn step(&mut self, actions: &[[f64; 2]]) -> Result<()> {
        self.step_interruptible(actions, None)
    }

    /// [`TaskBatch::step`], asking `interrupt` between blocks of a long step: the step
    /// happens for every craft or, interrupted, for none.
    pub fn step_interruptible(&mut self, actions: &[[f64; 2]], interrupt: Option<Interrupt<'_>>) -> Result<()> {
        self.step_into(actions, None, interrupt)
    }

    /// [`TaskBatch::step_interruptible`], writing the step's outputs and states into `rows`
    /// (as [`TaskBatch::write_rows`] would after it) in the step's own parallel pass, each craft
    /// as it is finished. `InvalidArgument` naming the buffer if one holds the wrong number of
    /// values (then nothing is stepped). Interrupted, the craft are put back and `rows` may be
    /// partly written.
    pub fn step_into(
        &mut self,
        actions: &[[f64; 2]],
        rows: Option<OutputRows<'_>>,
        interrupt: Option<Interrupt<'_>>,
    ) -> Result<()> {
        let n = self.len();
        if let Some(rows) = &rows {
            rows.check(n)?;
        }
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
        let model = self.engine.model().clone();
        let (cfg, start, fallback, sensing) = (&self.cfg, &self.start, &self.fallback, &self.sensing);
        let (dt, sub, mode) = (self.engine.config().dt, self.engine.config().substeps, self.autoreset);
        let control_dt = dt * sub as f64;
        let limit = cfg.time_limit_s;
        // Before the physics: a pending reset (then no step), else the action's commands.
        let prepare = |craft: CraftMut<'_>, tc: &mut TaskCraft, a: &[f64; 2]| {
            if mode == AutoReset::NextStep && tc.pending_reset {
                restart(craft, tc, &model, (cfg, start, sensing), fallback);
                return None;
            }
            Some(action_to_controls(&model, *a))
        };
        // After the engine advanced the craft: the episode's step, the observation, the autoreset.
        let finish = |mut craft: CraftMut<'_>, tc: &mut TaskCraft, a: &[f64; 2]| {
            let ep = &mut tc.episode;
            let local = craft.weather.local(0.0);
            let (terms, terminated, truncated, reason) =
                ep.step_in(&model, cfg, craft.state, &local, *a, control_dt, *craft.faulted);
            let done = terminated || truncated;
            let tf = (ep.t / limit).min(1.0);
            let obs = observation(
                &model,
                craft.state,
                &local,
                ep,
                tf,
                sensing,
                &mut tc.instruments,
                false,
                craft.rng,
            );
            tc.out = CraftOutput {
                obs,
                reward: terms.total(),
                terminated,
                truncated,
                terms: terms.to_array(),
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
                    AutoReset::NextStep => tc.pending_reset = true,
                    AutoReset::SameStep => {
                        *craft.state = ep.start(&model, cfg, start, fallback, craft.rng);
                        *craft.faulted = false;
                        craft.new_episode(&model);
                        let local = craft.weather.local(0.0);
                        ep.start_in(&model, cfg, craft.state, &local);
                        tc.out.obs = observation(
                            &model,
                            craft.state,
                            &local,
                            ep,
                            0.0,
                            sensing,
                            &mut tc.instruments,
                            true,
                            craft.rng,
                        );
                        tc.out.reset = true;
                        tc.out.potential = ep.potential;
                    }
                    AutoReset::Disabled => {}
                }
            }
        };
        let emit = |rows: &mut Option<OutputRows<'_>>, k: usize, tc: &TaskCraft, state: &StateVector| {
            if let Some(rows) = rows {
                rows.fill_one(k, &tc.out, state);
            }
        };
        self.engine
            .for_each_craft_staged(&mut self.crafts, actions, rows, prepare, finish, emit, interrupt)
    }

    /// The physics, random streams and episodes of the craft `craft` (all if `None`).
    pub fn snapshot(&self, craft: Option<&[usize]>) -> Result<TaskSnapshot> {
        let engine = self.engine.snapshot(craft)?;
        let crafts = engine.craft.iter().map(|&i| self.crafts[i].clone()).collect();
        Ok(TaskSnapshot { engine, crafts })
    }

    /// The identity of the configuration (engine and task) that snapshots carry.
    pub fn identity(&self) -> u64 {
        let task =
            serde_json::to_string(&(&self.cfg, format!("{:?}", self.autoreset))).expect("configurations serialise");
        crate::snapshot::fingerprint(format!("{}:{task}", crate::snapshot::engine_identity(&self.engine)).as_bytes())
    }

    /// Put a snapshot back (see [`BatchEngine::restore`] for `into`); stepping on from it
    /// is bit-identical to stepping on from the moment it was taken.
    pub fn restore(&mut self, snap: &TaskSnapshot, into: Option<&[usize]>) -> Result<()> {
        if snap.crafts.len() != snap.engine.len() {
            return Err(WiseError::argument("data", "the snapshot is damaged"));
        }
        for (dst, src) in self.engine.restore(&snap.engine, into)? {
            self.crafts[dst] = snap.crafts[src].clone();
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
pub const REASON_NAMES: [&str; 11] = [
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
    "landed",
];

const _: () = assert!(Reason::Landed as usize == REASON_NAMES.len() - 1 && Reason::ALL.len() == REASON_NAMES.len());
