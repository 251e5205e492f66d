//! The outputs of a step written into flat row-major buffers (a binding's arrays), in
//! parallel on the engine's pool: one job, so that the binding only borrows its buffers.

use super::batch::{CraftOutput, TaskBatch};
use super::episode::{EPISODE_NAMES, TERM_NAMES};
use super::observation::OBS_DIM;
use crate::batch::Sink;
use crate::error::{Result, WiseError};
use crate::state::{StateVector, STATE_DIM};

/// Destination of [`TaskBatch::write_rows`]: for N craft, N rows in each buffer (row-major),
/// in [`CraftOutput`]'s units and orders; `states` takes the physical states.
pub struct OutputRows<'a> {
    /// N × [`OBS_DIM`] observations (f32: what the policies read).
    pub obs: &'a mut [f32],
    /// N × [`OBS_DIM`] last observations of the episodes that ended (SAME_STEP).
    pub final_obs: &'a mut [f32],
    /// N rewards.
    pub reward: &'a mut [f64],
    /// N terminated flags.
    pub terminated: &'a mut [bool],
    /// N truncated flags.
    pub truncated: &'a mut [bool],
    /// N × [`TERM_NAMES`] reward terms.
    pub terms: &'a mut [f64],
    /// N end codes.
    pub reason: &'a mut [u8],
    /// N success flags.
    pub success: &'a mut [bool],
    /// N × [`EPISODE_NAMES`] episode summaries.
    pub episode: &'a mut [f64],
    /// N reset flags.
    pub reset: &'a mut [bool],
    /// N potentials.
    pub potential: &'a mut [f64],
    /// N potentials of the last states of the episodes that ended.
    pub final_potential: &'a mut [f64],
    /// N × [`STATE_DIM`] physical states.
    pub states: &'a mut [f64],
}

/// Owned buffers for the outputs of N craft, laid out as [`OutputRows`] lends them: what a Rust
/// caller of [`TaskBatch::step_into`] keeps between steps. Rows not yet written read NaN (255 for
/// `reason`, false for the flags).
#[derive(Debug, Clone, PartialEq)]
pub struct OutputBuffers {
    /// N × [`OBS_DIM`] observations.
    pub obs: Vec<f32>,
    /// N × [`OBS_DIM`] last observations of the episodes that ended (SAME_STEP).
    pub final_obs: Vec<f32>,
    /// N rewards.
    pub reward: Vec<f64>,
    /// N terminated flags.
    pub terminated: Vec<bool>,
    /// N truncated flags.
    pub truncated: Vec<bool>,
    /// N × [`TERM_NAMES`] reward terms.
    pub terms: Vec<f64>,
    /// N end codes.
    pub reason: Vec<u8>,
    /// N success flags.
    pub success: Vec<bool>,
    /// N × [`EPISODE_NAMES`] episode summaries.
    pub episode: Vec<f64>,
    /// N reset flags.
    pub reset: Vec<bool>,
    /// N potentials.
    pub potential: Vec<f64>,
    /// N potentials of the last states of the episodes that ended.
    pub final_potential: Vec<f64>,
    /// N × [`STATE_DIM`] physical states.
    pub states: Vec<f64>,
}

impl OutputBuffers {
    /// Buffers for `n` craft, unwritten.
    pub fn new(n: usize) -> Self {
        OutputBuffers {
            obs: vec![f32::NAN; n * OBS_DIM],
            final_obs: vec![f32::NAN; n * OBS_DIM],
            reward: vec![f64::NAN; n],
            terminated: vec![false; n],
            truncated: vec![false; n],
            terms: vec![f64::NAN; n * TERM_NAMES.len()],
            reason: vec![255; n],
            success: vec![false; n],
            episode: vec![f64::NAN; n * EPISODE_NAMES.len()],
            reset: vec![false; n],
            potential: vec![f64::NAN; n],
            final_potential: vec![f64::NAN; n],
            states: vec![f64::NAN; n * STATE_DIM],
        }
    }

    /// The buffers lent as [`OutputRows`], for [`TaskBatch::step_into`] or
    /// [`TaskBatch::write_rows`].
    pub fn rows(&mut self) -> OutputRows<'_> {
        OutputRows {
            obs: &mut self.obs,
            final_obs: &mut self.final_obs,
            reward: &mut self.reward,
            terminated: &mut self.terminated,
            truncated: &mut self.truncated,
            terms: &mut self.terms,
            reason: &mut self.reason,
            success: &mut self.success,
            episode: &mut self.episode,
            reset: &mut self.reset,
            potential: &mut self.potential,
            final_potential: &mut self.final_potential,
            states: &mut self.states,
        }
    }
}

impl<'a> OutputRows<'a> {
    /// Check that every buffer holds `n` rows; the error names the buffer.
    pub(super) fn check(&self, n: usize) -> Result<()> {
        let sizes = [
            ("obs", self.obs.len(), OBS_DIM),
            ("final_obs", self.final_obs.len(), OBS_DIM),
            ("reward", self.reward.len(), 1),
            ("terminated", self.terminated.len(), 1),
            ("truncated", self.truncated.len(), 1),
            ("terms", self.terms.len(), TERM_NAMES.len()),
            ("reason", self.reason.len(), 1),
            ("success", self.success.len(), 1),
            ("episode", self.episode.len(), EPISODE_NAMES.len()),
            ("reset", self.reset.len(), 1),
            ("potential", self.potential.len(), 1),
            ("final_potential", self.final_potential.len(), 1),
            ("states", self.states.len(), STATE_DIM),
        ];
        match sizes.iter().find(|(_, len, width)| *len != n * width) {
            Some((name, len, width)) => Err(WiseError::argument(
                *name,
                format!("expected {n} × {width} values, got {len}"),
            )),
            None => Ok(()),
        }
    }

    /// The first `craft` rows, and the rest.
    fn split_at(self, craft: usize) -> (OutputRows<'a>, OutputRows<'a>) {
        fn cut<T>(s: &mut [T], at: usize) -> (&mut [T], &mut [T]) {
            s.split_at_mut(at)
        }
        let (obs, obs2) = cut(self.obs, craft * OBS_DIM);
        let (final_obs, final_obs2) = cut(self.final_obs, craft * OBS_DIM);
        let (reward, reward2) = cut(self.reward, craft);
        let (terminated, terminated2) = cut(self.terminated, craft);
        let (truncated, truncated2) = cut(self.truncated, craft);
        let (terms, terms2) = cut(self.terms, craft * TERM_NAMES.len());
        let (reason, reason2) = cut(self.reason, craft);
        let (success, success2) = cut(self.success, craft);
        let (episode, episode2) = cut(self.episode, craft * EPISODE_NAMES.len());
        let (reset, reset2) = cut(self.reset, craft);
        let (potential, potential2) = cut(self.potential, craft);
        let (final_potential, final_potential2) = cut(self.final_potential, craft);
        let (states, states2) = cut(self.states, craft * STATE_DIM);
        (
            OutputRows {
                obs,
                final_obs,
                reward,
                terminated,
                truncated,
                terms,
                reason,
                success,
                episode,
                reset,
                potential,
                final_potential,
                states,
            },
            OutputRows {
                obs: obs2,
                final_obs: final_obs2,
                reward: reward2,
                terminated: terminated2,
                truncated: truncated2,
                terms: terms2,
                reason: reason2,
                success: success2,
                episode: episode2,
                reset: reset2,
                potential: potential2,
                final_potential: final_potential2,
                states: states2,
            },
        )
    }

    /// Write the rows of `outputs` and `states` (as many as this holds rows).
    fn fill<'o>(mut self, outputs: impl Iterator<Item = &'o CraftOutput>, states: &[StateVector]) {
        for (i, (o, s)) in outputs.zip(states).enumerate() {
            self.fill_one(i, o, s);
        }
    }

    /// Write row `i` from `o` and `s`.
    #[inline]
    pub(super) fn fill_one(&mut self, i: usize, o: &CraftOutput, s: &StateVector) {
        let (nt, ne) = (TERM_NAMES.len(), EPISODE_NAMES.len());
        for k in 0..OBS_DIM {
            self.obs[i * OBS_DIM + k] = o.obs[k] as f32;
            self.final_obs[i * OBS_DIM + k] = o.final_obs[k] as f32;
        }
        self.reward[i] = o.reward;
        self.terminated[i] = o.terminated;
        self.truncated[i] = o.truncated;
        self.terms[i * nt..(i + 1) * nt].copy_from_slice(&o.terms);
        self.reason[i] = o.reason;
        self.success[i] = o.success;
        self.episode[i * ne..(i + 1) * ne].copy_from_slice(&o.episode);
        self.reset[i] = o.reset;
        self.potential[i] = o.potential;
        self.final_potential[i] = o.final_potential;
        self.states[i * STATE_DIM..(i + 1) * STATE_DIM].copy_from_slice(s.as_slice());
    }
}

impl Sink for OutputRows<'_> {
    fn split_at(self, craft: usize) -> (Self, Self) {
        OutputRows::split_at(self, craft)
    }
}

impl TaskBatch {
    /// Write the outputs of the last step or reset, and the states, into `rows` (N rows in
    /// each buffer), in parallel on the engine's pool from as many craft as a step is
    /// ([`crate::batch::BatchEngine::serial_below`]). `InvalidArgument` naming the buffer if one
    /// holds the wrong number of values.
    pub fn write_rows(&self, rows: OutputRows<'_>) -> Result<()> {
        let n = self.len();
        rows.check(n)?;
        let engine = self.engine();
        let threads = engine.num_threads();
        if n < engine.serial_below() || threads == 1 {
            rows.fill(self.outputs(), self.states());
            return Ok(());
        }
        // One part per thread, split off the front.
        let per = n.div_ceil(threads);
        let mut parts = Vec::with_capacity(threads);
        let mut rest = rows;
        let mut start = 0;
        while start < n {
            let len = per.min(n - start);
            let (part, tail) = rest.split_at(len);
            parts.push((start, len, part));
            rest = tail;
            start += len;
        }
        let states = self.states();
        engine.install(|| {
            use rayon::prelude::*;
            parts.into_par_iter().for_each(|(start, len, part)| {
                part.fill(self.outputs_in(start..start + len), &states[start..start + len]);
            });
        });
        Ok(())
    }
}
