//! The instruments between a craft and its observation (a task file's `[sensors]`): white
//! Gaussian noise on chosen entries and a latency of whole control steps.
//!
//! The sensed entries are the craft's own physical quantities, `u` to `hull_clearance`
//! ([`SENSED`] of them, in [`OBS_NAMES`] order); their observation is the value `latency_steps`
//! control steps old plus a normal draw of the entry's standard deviation (in its unit,
//! [`super::observation::OBS_UNITS`]). `height_error` is the sensed height less the target;
//! the target and the time fraction are the task's own, exact and current. At a reset the
//! delay line is filled with the start's values (nothing older exists). The noise comes from
//! the craft's own stream after its step (one normal per noisy entry, in entry order), so a
//! task without `[sensors]` draws nothing and keeps its streams.

use std::collections::{BTreeMap, VecDeque};

use rand::Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use super::observation::{scaled, OBS_DIM, OBS_NAMES};
use crate::error::{Result, WiseError};

/// Number of sensed entries: `u` to `hull_clearance`, the first of [`OBS_NAMES`].
pub const SENSED: usize = 11;
/// Index of `height` and of `height_error` in the observation.
const HEIGHT: usize = 4;
const TARGET: usize = 11;
const HEIGHT_ERROR: usize = 12;
/// Largest latency, control steps (1 s at 20 Hz).
pub const MAX_LATENCY_STEPS: usize = 20;

const _: () = assert!(HEIGHT < SENSED && TARGET == SENSED && HEIGHT_ERROR == SENSED + 1);

/// `[sensors]`: noise and latency of the sensed entries.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorConfig {
    /// Standard deviation of white Gaussian noise per sensed entry, by its observation name, in
    /// its unit (e.g. `{ height = 0.02, theta = 0.002 }`: 2 cm, 0.11°); absent entries are exact.
    #[serde(default)]
    pub noise: BTreeMap<String, f64>,
    /// Observations are this many control steps old, 0 ..= 20; default 0.
    #[serde(default)]
    pub latency_steps: usize,
}

impl SensorConfig {
    /// Check every name and value; errors name the field (`sensors.noise.<name>`).
    pub fn validate(&self) -> Result<()> {
        for (name, &std) in &self.noise {
            let field = format!("sensors.noise.{name}");
            if !OBS_NAMES[..SENSED].contains(&name.as_str()) {
                return Err(WiseError::invalid(
                    field,
                    name,
                    format!("a sensed observation entry: one of {:?}", &OBS_NAMES[..SENSED]),
                ));
            }
            if !(std.is_finite() && std >= 0.0) {
                return Err(WiseError::invalid(field, std, "a finite standard deviation >= 0"));
            }
        }
        if self.latency_steps > MAX_LATENCY_STEPS {
            return Err(WiseError::invalid(
                "sensors.latency_steps",
                self.latency_steps,
                format!("0 ..= {MAX_LATENCY_STEPS} control steps"),
            ));
        }
        Ok(())
    }

    /// The standard deviations by entry (0: exact).
    pub fn deviations(&self) -> [f64; SENSED] {
        let mut d = [0.0; SENSED];
        for (name, &std) in &self.noise {
            if let Some(i) = OBS_NAMES.iter().position(|n| n == name) {
                d[i] = std;
            }
        }
        d
    }
}

/// One craft's instruments: the delay line of its sensed entries.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Instruments {
    delayed: VecDeque<[f64; SENSED]>,
}

impl Instruments {
    /// The observation at a reset, from the start's physical entries `raw`: the delay line filled
    /// with them.
    pub fn reset<R: Rng + ?Sized>(
        &mut self,
        deviations: &[f64; SENSED],
        latency: usize,
        raw: &[f64; OBS_DIM],
        rng: &mut R,
    ) -> [f64; OBS_DIM] {
        self.delayed.clear();
        let sensed: [f64; SENSED] = raw[..SENSED].try_into().expect("SENSED entries");
        self.delayed.extend(std::iter::repeat_n(sensed, latency));
        self.read(deviations, latency, raw, rng)
    }

    /// The observation after a step, from its physical entries `raw`.
    pub fn read<R: Rng + ?Sized>(
        &mut self,
        deviations: &[f64; SENSED],
        latency: usize,
        raw: &[f64; OBS_DIM],
        rng: &mut R,
    ) -> [f64; OBS_DIM] {
        let mut out = *raw;
        if latency > 0 {
            self.delayed
                .push_back(raw[..SENSED].try_into().expect("SENSED entries"));
            let old = self.delayed.pop_front().expect("a full delay line");
            out[..SENSED].copy_from_slice(&old);
        }
        for (v, &d) in out[..SENSED].iter_mut().zip(deviations) {
            if d > 0.0 {
                *v += d * rng.sample::<f64, _>(StandardNormal);
            }
        }
        out[HEIGHT_ERROR] = out[HEIGHT] - raw[TARGET];
        scaled(&out)
    }
}
