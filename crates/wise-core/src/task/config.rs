//! Task configuration as data: what a task file (TOML) holds, with units and ranges.

use serde::{Deserialize, Serialize};

use crate::error::{Result, WiseError};

/// Which task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TaskKind {
    /// From a static float at rest: through the hump, lift off, settle in ground effect.
    Takeoff,
    /// From trimmed flight in ground effect: hold a target height and speed.
    GroundEffect,
}

/// A task: episode limits, start distribution, success, failure and reward weights.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskConfig {
    /// The task.
    pub kind: TaskKind,
    /// Episode length before truncation, s, in (0, 3600].
    pub time_limit_s: f64,
    /// Discount of the potential-based shaping F = γΦ(s') − Φ(s), in (0, 1]; match the agent's γ.
    pub shaping_gamma: f64,
    /// Where episodes start.
    pub start: StartConfig,
    /// The target (ground-effect task) or the height band to settle in (take-off).
    pub target: TargetConfig,
    /// Failure limits.
    pub limits: LimitConfig,
    /// Success criterion.
    pub success: SuccessConfig,
    /// Reward weights.
    pub rewards: RewardConfig,
}

/// Start distribution: uniform in [lo, hi] for each range, uniform in [−a, a] for each amplitude.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartConfig {
    /// Take-off: height perturbation about the static float, m.
    pub height_perturbation_m: f64,
    /// Pitch perturbation, deg.
    pub pitch_perturbation_deg: f64,
    /// Pitch-rate perturbation, deg/s.
    pub pitch_rate_perturbation_dps: f64,
    /// Ground effect: speed range of the trimmed start, m/s.
    pub speed_range_ms: [f64; 2],
    /// Ground effect: CG-height range of the trimmed start, m.
    pub height_range_m: [f64; 2],
}

/// Targets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetConfig {
    /// Range the per-episode target CG height is drawn from, m (take-off: the band to settle in).
    pub height_range_m: [f64; 2],
    /// Target ground speed, m/s.
    pub speed_ms: f64,
    /// Ground effect: the target lies within this distance of the start height, m (and inside
    /// `height_range_m`).
    pub max_offset_m: f64,
}

/// Failure limits (an episode terminates when one is crossed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitConfig {
    /// |pitch| limit anywhere, deg.
    pub max_pitch_deg: f64,
    /// Nose-dive: pitch below −this while the hull is in the water, deg.
    pub nose_dive_pitch_deg: f64,
    /// Porpoising: |pitch rate| above this while the hull is in the water at speed, deg/s.
    pub porpoising_rate_dps: f64,
    /// Water impact: sink rate above this when the hull meets the water, m/s.
    pub impact_sink_rate_ms: f64,
    /// Leaving ground effect: wing height over span above this.
    pub max_wing_height_over_span: f64,
    /// Longest continuous hull contact with the water in flight, s (after lift-off).
    pub max_water_contact_s: f64,
}

/// Success.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuccessConfig {
    /// Time to hold the band (take-off), s.
    pub hold_time_s: f64,
    /// |pitch| bound while holding, deg.
    pub max_pitch_deg: f64,
    /// |pitch rate| bound while holding, deg/s.
    pub max_pitch_rate_dps: f64,
    /// Ground effect: RMS height error over the episode at most this, m.
    pub max_height_rmse_m: f64,
}

/// Reward weights (all ≥ 0; penalties enter with a minus sign).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RewardConfig {
    /// Weight of the progress potential Φ.
    pub potential: f64,
    /// Reward per second inside the target band (take-off) / on target (ground effect).
    pub band: f64,
    /// Penalty on (height error / 0.5 m)² per second (ground effect).
    pub height_error: f64,
    /// Penalty on (speed error / 5 m/s)² per second.
    pub speed_error: f64,
    /// Penalty on (pitch rate / 0.2 rad/s)² per second.
    pub pitch_rate: f64,
    /// Penalty on |Δaction|² per step.
    pub effort: f64,
    /// Penalty per second of hull contact with the water after lift-off / in flight.
    pub water_contact: f64,
    /// Bonus at success.
    pub success: f64,
    /// Penalty at a failure.
    pub crash: f64,
}

fn check(errs: &mut Vec<WiseError>, field: &str, v: f64, lo: f64, hi: f64) {
    if !(v.is_finite() && v >= lo && v <= hi) {
        errs.push(WiseError::invalid(field, v, format!("a finite number in [{lo}, {hi}]")));
    }
}

fn check_range(errs: &mut Vec<WiseError>, field: &str, r: [f64; 2], lo: f64, hi: f64) {
    check(errs, field, r[0], lo, hi);
    check(errs, field, r[1], lo, hi);
    if r[0] > r[1] {
        errs.push(WiseError::invalid(
            field,
            format!("{r:?}"),
            "[low, high] with low <= high",
        ));
    }
}

impl TaskConfig {
    /// Validate every field against its range; the first offence is returned.
    pub fn validate(&self) -> Result<()> {
        let mut e = Vec::new();
        check(&mut e, "time_limit_s", self.time_limit_s, 0.05, 3600.0);
        check(&mut e, "shaping_gamma", self.shaping_gamma, 1e-6, 1.0);
        let s = &self.start;
        check(&mut e, "start.height_perturbation_m", s.height_perturbation_m, 0.0, 1.0);
        check(
            &mut e,
            "start.pitch_perturbation_deg",
            s.pitch_perturbation_deg,
            0.0,
            10.0,
        );
        check(
            &mut e,
            "start.pitch_rate_perturbation_dps",
            s.pitch_rate_perturbation_dps,
            0.0,
            30.0,
        );
        check_range(&mut e, "start.speed_range_ms", s.speed_range_ms, 0.0, 200.0);
        check_range(&mut e, "start.height_range_m", s.height_range_m, 0.0, 50.0);
        check_range(&mut e, "target.height_range_m", self.target.height_range_m, 0.0, 50.0);
        check(&mut e, "target.speed_ms", self.target.speed_ms, 0.0, 200.0);
        check(&mut e, "target.max_offset_m", self.target.max_offset_m, 0.0, 50.0);
        let l = &self.limits;
        check(&mut e, "limits.max_pitch_deg", l.max_pitch_deg, 1.0, 90.0);
        check(&mut e, "limits.nose_dive_pitch_deg", l.nose_dive_pitch_deg, 0.0, 90.0);
        check(&mut e, "limits.porpoising_rate_dps", l.porpoising_rate_dps, 1.0, 1000.0);
        check(&mut e, "limits.impact_sink_rate_ms", l.impact_sink_rate_ms, 0.1, 100.0);
        check(
            &mut e,
            "limits.max_wing_height_over_span",
            l.max_wing_height_over_span,
            0.01,
            10.0,
        );
        let c = &self.success;
        check(&mut e, "success.hold_time_s", c.hold_time_s, 0.0, 3600.0);
        check(&mut e, "success.max_pitch_deg", c.max_pitch_deg, 0.0, 90.0);
        check(&mut e, "success.max_pitch_rate_dps", c.max_pitch_rate_dps, 0.0, 1000.0);
        check(&mut e, "success.max_height_rmse_m", c.max_height_rmse_m, 0.0, 50.0);
        let r = &self.rewards;
        for (n, v) in [
            ("rewards.potential", r.potential),
            ("rewards.band", r.band),
            ("rewards.height_error", r.height_error),
            ("rewards.speed_error", r.speed_error),
            ("rewards.pitch_rate", r.pitch_rate),
            ("rewards.effort", r.effort),
            ("rewards.water_contact", r.water_contact),
            ("rewards.success", r.success),
            ("rewards.crash", r.crash),
        ] {
            check(&mut e, n, v, 0.0, 1e6);
        }
        e.into_iter().next().map_or(Ok(()), Err)
    }

    /// Parse and validate TOML text; `source` names it in errors.
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self> {
        let cfg: TaskConfig = toml::from_str(text).map_err(|e| WiseError::Parse {
            source_name: source.to_string(),
            message: e.to_string(),
        })?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// A shipped task (`takeoff`, `ground_effect`) or a TOML file by path.
    pub fn load(name_or_path: &str) -> Result<Self> {
        match name_or_path {
            "takeoff" => Self::from_toml_str(include_str!("../../tasks/takeoff.toml"), "takeoff"),
            "ground_effect" => Self::from_toml_str(include_str!("../../tasks/ground_effect.toml"), "ground_effect"),
            path if path.ends_with(".toml") => {
                let text = std::fs::read_to_string(path).map_err(|e| WiseError::Io {
                    path: path.to_string(),
                    message: e.to_string(),
                })?;
                Self::from_toml_str(&text, path)
            }
            other => Err(WiseError::argument(
                "task",
                format!("unknown task `{other}` (expected \"takeoff\", \"ground_effect\" or a .toml path)"),
            )),
        }
    }
}
