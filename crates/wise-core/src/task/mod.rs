//! Reinforcement-learning tasks on the batch of craft: observations, actions, shaped
//! rewards, termination and truncation, episode bookkeeping and autoreset — computed here,
//! configured from Python, presented there as Gymnasium and stable-baselines3 environments.

pub mod batch;
pub mod config;
pub mod episode;
pub mod observation;
pub mod rows;
pub mod sensors;

pub use batch::{
    action_to_controls, controls_to_action, AutoReset, CraftOutput, TaskBatch, TaskSnapshot, REASON_NAMES,
};
pub use config::{TaskConfig, TaskKind};
pub use episode::{Reason, RewardTerms, EPISODE_NAMES, LIFTOFF_HEIGHT_M, TERM_NAMES};
pub use observation::{OBS_DIM, OBS_NAMES, OBS_SCALES, OBS_UNITS};
