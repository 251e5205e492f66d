//! Task configuration as data: what a task file (TOML) holds, with units, and its
//! validation. Every field a task kind uses is required for it and every field it does not
//! use is refused, so a task file never carries a value that is silently ignored. Each
//! field's range is written once, in [`TaskConfig::validate`].

use serde::{Deserialize, Deserializer, Serialize};

use super::sensors::SensorConfig;
use crate::error::{Result, WiseError};
use crate::variation::RandomizeConfig;
use crate::weather::{SeaSpec, WeatherConfig, WindSpec};

/// Which task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TaskKind {
    /// From a static float at rest: through the hump, lift off, settle in ground effect.
    Takeoff,
    /// From trimmed flight in ground effect: hold a target height and speed.
    GroundEffect,
    /// From trimmed flight in ground effect: alight on the water and slow to taxi speed.
    Landing,
}

impl TaskKind {
    /// The name used in task files (`takeoff`, `ground_effect`, `landing`).
    pub fn name(self) -> &'static str {
        match self {
            TaskKind::Takeoff => "takeoff",
            TaskKind::GroundEffect => "ground_effect",
            TaskKind::Landing => "landing",
        }
    }

    /// Whether its episodes start in trimmed flight (ground effect, landing).
    pub fn starts_trimmed(self) -> bool {
        matches!(self, TaskKind::GroundEffect | TaskKind::Landing)
    }
}

/// A task: episode limits, start distribution, success, failure and reward terms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskConfig {
    /// The task.
    pub kind: TaskKind,
    /// Episode length before truncation, s.
    pub time_limit_s: f64,
    /// Discount of the potential-based shaping F = γΦ(s') − Φ(s); match the agent's γ.
    pub shaping_gamma: f64,
    /// Where episodes start.
    pub start: StartConfig,
    /// The target (ground-effect task) or the height band to settle in (take-off).
    pub target: TargetConfig,
    /// Failure limits.
    pub limits: LimitConfig,
    /// Success criterion.
    pub success: SuccessConfig,
    /// Reward terms.
    pub rewards: RewardConfig,
    /// The sea each episode draws its own from (`[sea]`, [`SeaSpec`]); absent: flat calm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sea: Option<SeaSpec>,
    /// The wind each episode draws its own from (`[wind]`, [`WindSpec`]); absent: still air.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind: Option<WindSpec>,
    /// Noise and latency of the observation (`[sensors]`, [`SensorConfig`]); absent: exact.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensors: Option<SensorConfig>,
    /// The ranges each episode's craft is drawn from (`[randomize]`, [`RandomizeConfig`]);
    /// absent: the craft file's craft.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub randomize: Option<RandomizeConfig>,
}

/// Start distribution: uniform in [lo, hi] for each range, uniform in [−a, a] for each amplitude.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartConfig {
    /// Height perturbation about the nominal start (static float or trim), m.
    pub height_perturbation_m: f64,
    /// Pitch perturbation, deg.
    pub pitch_perturbation_deg: f64,
    /// Pitch-rate perturbation, deg/s.
    pub pitch_rate_perturbation_dps: f64,
    /// Speed range of the start, m/s: ground effect and landing, the trimmed start's (required);
    /// take-off, optional: the craft starts moving on the water at its static float attitude (a
    /// curriculum).
    #[serde(default, deserialize_with = "optional_range")]
    pub speed_range_ms: Option<[f64; 2]>,
    /// Ground effect and landing only: CG-height range of the trimmed start, m.
    #[serde(default, deserialize_with = "optional_range")]
    pub height_range_m: Option<[f64; 2]>,
    /// Take-off only, optional: a share of the episodes starts in trimmed flight near the
    /// drawn target instead of on the water (a reverse curriculum, [`AirborneStart`]). Absent:
    /// every episode starts on the water, and nothing is drawn for it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub airborne: Option<AirborneStart>,
}

/// The take-off's airborne starts: in a share `fraction` of the episodes the craft starts
/// trimmed in level flight (thrust and elevator at their trim, [`crate::trim::trim`]) at a speed
/// drawn from `speed_range_ms` and a CG height drawn within `height_offset_m` of the episode's
/// target, then perturbed as any start (`height_perturbation_m`, ...). A reverse curriculum
/// (Florensa et al. 2017, "Reverse Curriculum Generation for Reinforcement Learning", CoRL):
/// the agent meets the end of the task, holding the band, from the first updates, so the value
/// of getting clear of the water is learned before the run through the hump finds it. A draw
/// that does not trim starts on the water.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AirborneStart {
    /// Probability that an episode starts airborne, in [0, 1].
    pub fraction: f64,
    /// Airspeed range of the trimmed start, m/s (wise18 trims level at 1.6-2.6 m from 37 m/s).
    #[serde(deserialize_with = "range")]
    pub speed_range_ms: [f64; 2],
    /// The start's CG height is the target plus a uniform draw in [−a, a], m (default 0).
    #[serde(default)]
    pub height_offset_m: f64,
}

/// Targets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetConfig {
    /// Range the per-episode target CG height is drawn from, m (take-off: the band to
    /// settle in; the target is its middle). Take-off and ground effect only: the landing's
    /// target is the craft's static float height.
    #[serde(
        default,
        deserialize_with = "optional_range",
        skip_serializing_if = "Option::is_none"
    )]
    pub height_range_m: Option<[f64; 2]>,
    /// Target speed, m/s (take-off: the speed at which the shaping's speed part is full;
    /// landing: the taxi speed, ground speed, that ends an episode on the water).
    pub speed_ms: f64,
    /// Ground effect only: the target lies within this distance of the start height, m
    /// (and inside `height_range_m`).
    #[serde(default)]
    pub max_offset_m: Option<f64>,
    /// Take-off only, optional: the target CG height is drawn per episode from
    /// `height_range_m` (and observed), and the band to settle in is the target ± this, m.
    /// Absent (v0), the band is `height_range_m` itself and the target its middle.
    #[serde(default)]
    pub height_tolerance_m: Option<f64>,
    /// The speed that `speed_ms` and the `speed_error` term measure: `"ground"` (dx/dt; default)
    /// or `"air"` (the airspeed at the wing, through the wind: what a craft in wind holds).
    #[serde(default, skip_serializing_if = "SpeedReference::is_ground")]
    pub speed_reference: SpeedReference,
}

/// What a target speed is measured against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedReference {
    /// The ground speed dx/dt.
    #[default]
    Ground,
    /// The airspeed at the wing.
    Air,
}

impl SpeedReference {
    fn is_ground(&self) -> bool {
        *self == SpeedReference::Ground
    }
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
    /// Porpoising counts only above this ground speed, m/s.
    pub porpoising_min_speed_ms: f64,
    /// Water impact: sink rate above this when the hull meets the water in flight, m/s.
    pub impact_sink_rate_ms: f64,
    /// Leaving ground effect: wing height over span above this.
    pub max_wing_height_over_span: f64,
    /// Longest continuous hull contact with the water in flight, s; absent: no limit.
    #[serde(default)]
    pub max_water_contact_s: Option<f64>,
}

/// Success.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuccessConfig {
    /// Take-off only: time to hold the band, s.
    #[serde(default)]
    pub hold_time_s: Option<f64>,
    /// Take-off only: |pitch| bound while holding the band, deg.
    #[serde(default)]
    pub max_pitch_deg: Option<f64>,
    /// Take-off only: |pitch rate| bound while holding the band, deg/s.
    #[serde(default)]
    pub max_pitch_rate_dps: Option<f64>,
    /// Ground effect only: RMS height error over the episode at most this, m.
    #[serde(default)]
    pub max_height_rmse_m: Option<f64>,
    /// Landing only: the sink rate at touchdown (into the water under the hull) at most this, m/s.
    #[serde(default)]
    pub max_touchdown_sink_ms: Option<f64>,
    /// Landing only: the trim at touchdown (pitch against the water under the hull) inside
    /// [low, high], deg: the hull's safe band.
    #[serde(default, deserialize_with = "optional_range")]
    pub touchdown_pitch_deg: Option<[f64; 2]>,
    /// Landing only: after touchdown the hull may leave the water for at most this long, s;
    /// longer is a bounce (no success).
    #[serde(default)]
    pub max_bounce_s: Option<f64>,
}

/// A reward term with a weight only.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Weight {
    /// The weight (≥ 0; penalties enter with a minus sign).
    pub weight: f64,
}

/// The cost of a second with the hull in the water: −weight · (1 − speed_relief · min(V/V_t, 1)),
/// V the ground speed and V_t `target.speed_ms`. With `speed_relief` > 0 the cost falls as the
/// craft gathers speed, so the long run through the hump is not a plateau of equal costs; it never
/// falls below (1 − speed_relief) · weight, so any second on the water costs more than one in the air.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WetCost {
    /// Cost per second at rest (≥ 0).
    pub weight: f64,
    /// Fraction of it relieved at `target.speed_ms` and above, in [0, 1); default 0.
    #[serde(default)]
    pub speed_relief: f64,
}

impl WetCost {
    /// The cost rate at ground speed `v` (m/s) with full relief at `v_full` (m/s), per second (≥ 0).
    #[inline]
    pub fn rate(&self, v: f64, v_full: f64) -> f64 {
        self.weight * (1.0 - self.speed_relief * (v.max(0.0) / v_full).min(1.0))
    }
}

/// A one-off reward: `weight`, plus `per_second_left` per second left before the time limit
/// (a success bonus: reaching it sooner pays; a crash penalty: the time it cuts short is charged).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bonus {
    /// The bonus (≥ 0).
    pub weight: f64,
    /// Extra bonus per second left before the time limit (≥ 0; default 0).
    #[serde(default)]
    pub per_second_left: f64,
}

impl Bonus {
    /// The bonus when reached at `t` s of an episode of `limit` s.
    #[inline]
    pub fn at(&self, t: f64, limit: f64) -> f64 {
        self.weight + self.per_second_left * (limit - t).max(0.0)
    }
}

/// A capped quadratic penalty per second: −weight · dt · min((x / scale)², cap).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Penalty {
    /// Weight per second.
    pub weight: f64,
    /// The error that costs `weight` per second, in the unit of the error (m, m/s, rad/s).
    pub scale: f64,
    /// Largest value of (x / scale)².
    pub cap: f64,
}

impl Penalty {
    /// The term over `dt` seconds at error `x`.
    #[inline]
    pub fn over(&self, x: f64, dt: f64) -> f64 {
        -self.weight * dt * (x / self.scale).powi(2).min(self.cap)
    }
}

/// The progress potential Φ and its weight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shaping {
    /// Weight of Φ.
    pub weight: f64,
    /// Ground effect only: the height error at which Φ = −weight (Φ = −weight · min(|e|/scale, 1)), m.
    #[serde(default)]
    pub scale_m: Option<f64>,
}

/// Reward for being where the task wants the craft, per second.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Band {
    /// Weight per second.
    pub weight: f64,
    /// Ground effect only: within this distance of the target height, m. (The take-off's band
    /// is `target.height_range_m`, airborne, with the success attitude bounds.)
    #[serde(default)]
    pub tolerance_m: Option<f64>,
}

/// The reward terms, each by name; an absent term contributes 0. Their sum is the reward.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RewardConfig {
    /// Potential-based shaping γΦ(s′) − Φ(s) (Ng, Harada & Russell 1999).
    pub shaping: Shaping,
    /// Landing only, once at touchdown: −weight · min((sink rate / scale)², cap) (sink in m/s).
    #[serde(default)]
    pub touchdown: Option<Penalty>,
    /// Time in the band or on target.
    #[serde(default)]
    pub band: Option<Band>,
    /// Height error from the target, m (take-off: only while airborne with the hull clear).
    #[serde(default)]
    pub height_error: Option<Penalty>,
    /// Speed error from `target.speed_ms`, m/s.
    #[serde(default)]
    pub speed_error: Option<Penalty>,
    /// Pitch rate, rad/s.
    #[serde(default)]
    pub pitch_rate: Option<Penalty>,
    /// −weight · |Δaction|² per step.
    #[serde(default)]
    pub effort: Option<Weight>,
    /// −weight per second of hull contact with the water in flight (take-off: after lift-off).
    #[serde(default)]
    pub water_contact: Option<Weight>,
    /// Per second with the hull in the water, from the start: the take-off's cost of time on
    /// the water (lifting off sooner and skimming less both pay).
    #[serde(default)]
    pub hull_wet: Option<WetCost>,
    /// Once, at success: +weight, plus `per_second_left` for each second left before the time limit.
    #[serde(default)]
    pub success: Option<Bonus>,
    /// Once, at a failure: −weight, less `per_second_left` for each second left before the time
    /// limit (with it equal to `hull_wet`'s weight, a crash costs more than idling on the water
    /// for the rest of the episode, so ending an episode on purpose never pays).
    #[serde(default)]
    pub crash: Option<Bonus>,
}

fn to_pair<E: serde::de::Error>(v: Vec<f64>) -> std::result::Result<[f64; 2], E> {
    match v[..] {
        [lo, hi] => Ok([lo, hi]),
        _ => Err(E::invalid_length(v.len(), &"two numbers [low, high]")),
    }
}

fn range<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<[f64; 2], D::Error> {
    to_pair(Vec::<f64>::deserialize(d)?)
}

fn optional_range<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<Option<[f64; 2]>, D::Error> {
    Option::<Vec<f64>>::deserialize(d)?.map(to_pair).transpose()
}

/// Collects the offences of a task file; the first is reported.
struct Checker {
    kind: TaskKind,
    errors: Vec<WiseError>,
}

impl Checker {
    fn value(&mut self, field: &str, v: f64, lo: f64, hi: f64) {
        if !(v.is_finite() && v >= lo && v <= hi) {
            self.errors
                .push(WiseError::invalid(field, v, format!("a finite number in [{lo}, {hi}]")));
        }
    }

    fn range(&mut self, field: &str, r: [f64; 2], lo: f64, hi: f64) {
        self.value(field, r[0], lo, hi);
        self.value(field, r[1], lo, hi);
        if r[0] > r[1] {
            self.errors.push(WiseError::invalid(
                field,
                format!("{r:?}"),
                "[low, high] with low <= high",
            ));
        }
    }

    /// A field that `uses` kinds need and the others must not carry.
    fn presence<T>(&mut self, field: &str, v: &Option<T>, uses: &[TaskKind]) -> bool {
        let needed = uses.contains(&self.kind);
        match (needed, v.is_some()) {
            (true, false) => self.errors.push(WiseError::invalid(
                field,
                "missing",
                format!("a value (the {} task uses it)", self.kind.name()),
            )),
            (false, true) => self.errors.push(WiseError::invalid(
                field,
                "given",
                format!("no value (the {} task does not use it)", self.kind.name()),
            )),
            _ => {}
        }
        needed && v.is_some()
    }

    fn optional(&mut self, field: &str, v: Option<f64>, uses: &[TaskKind], lo: f64, hi: f64) {
        if self.presence(field, &v, uses) {
            self.value(field, v.unwrap_or_default(), lo, hi);
        }
    }

    fn weight(&mut self, field: &str, w: f64) {
        self.value(&format!("{field}.weight"), w, 0.0, 1e6);
    }

    fn penalty(&mut self, field: &str, p: &Option<Penalty>) {
        if let Some(p) = p {
            self.weight(field, p.weight);
            self.value(&format!("{field}.scale"), p.scale, 1e-9, 1e6);
            self.value(&format!("{field}.cap"), p.cap, 0.0, 1e6);
        }
    }
}

impl Checker {
    /// The start distribution's fields. The take-off may start moving on the water
    /// (`speed_range_ms`, a curriculum); the ground effect needs both trimmed-start ranges.
    fn start(&mut self, s: &StartConfig) {
        self.value("start.height_perturbation_m", s.height_perturbation_m, 0.0, 1.0);
        self.value("start.pitch_perturbation_deg", s.pitch_perturbation_deg, 0.0, 10.0);
        self.value(
            "start.pitch_rate_perturbation_dps",
            s.pitch_rate_perturbation_dps,
            0.0,
            30.0,
        );
        let speed_given = self.kind == TaskKind::Takeoff && s.speed_range_ms.is_some();
        if speed_given || self.presence("start.speed_range_ms", &s.speed_range_ms, TRIMMED) {
            let lo = if self.kind == TaskKind::Takeoff { 0.0 } else { 1.0 };
            self.range("start.speed_range_ms", s.speed_range_ms.unwrap_or_default(), lo, 200.0);
        }
        if self.presence("start.height_range_m", &s.height_range_m, TRIMMED) {
            self.range("start.height_range_m", s.height_range_m.unwrap_or_default(), 0.0, 50.0);
        }
        // Optional for the take-off, refused elsewhere (the others start airborne anyway).
        let airborne = s.airborne.as_ref().filter(|_| self.kind == TaskKind::Takeoff);
        match airborne {
            Some(a) => {
                self.value("start.airborne.fraction", a.fraction, 0.0, 1.0);
                self.range("start.airborne.speed_range_ms", a.speed_range_ms, 1.0, 200.0);
                self.value("start.airborne.height_offset_m", a.height_offset_m, 0.0, 5.0);
            }
            None => {
                self.presence("start.airborne", &s.airborne, &[]);
            }
        }
    }
}

impl StartConfig {
    /// Validate a start distribution for a task of kind `kind` (as a task file's `[start]`).
    pub fn validate(&self, kind: TaskKind) -> Result<()> {
        let mut c = Checker {
            kind,
            errors: Vec::new(),
        };
        c.start(self);
        c.errors.into_iter().next().map_or(Ok(()), |e| Err(e.task()))
    }
}

const GE: &[TaskKind] = &[TaskKind::GroundEffect];
const TAKEOFF: &[TaskKind] = &[TaskKind::Takeoff];
const LANDING: &[TaskKind] = &[TaskKind::Landing];
const TRIMMED: &[TaskKind] = &[TaskKind::GroundEffect, TaskKind::Landing];
const WITH_TARGET_HEIGHTS: &[TaskKind] = &[TaskKind::Takeoff, TaskKind::GroundEffect];

impl TaskConfig {
    /// Validate every field against its range and the kind; the first offence is returned.
    pub fn validate(&self) -> Result<()> {
        let mut c = Checker {
            kind: self.kind,
            errors: Vec::new(),
        };
        c.value("time_limit_s", self.time_limit_s, 0.05, 3600.0);
        c.value("shaping_gamma", self.shaping_gamma, 1e-6, 1.0);
        c.start(&self.start);
        let t = &self.target;
        if c.presence("target.height_range_m", &t.height_range_m, WITH_TARGET_HEIGHTS) {
            c.range("target.height_range_m", t.height_range_m.unwrap_or_default(), 0.0, 50.0);
        }
        c.value("target.speed_ms", t.speed_ms, 1.0, 200.0);
        c.optional("target.max_offset_m", t.max_offset_m, GE, 0.0, 50.0);
        if let Some(tol) = t.height_tolerance_m {
            if c.presence("target.height_tolerance_m", &t.height_tolerance_m, TAKEOFF) {
                c.value("target.height_tolerance_m", tol, 1e-3, 50.0);
            }
        }
        let l = &self.limits;
        c.value("limits.max_pitch_deg", l.max_pitch_deg, 1.0, 90.0);
        c.value("limits.nose_dive_pitch_deg", l.nose_dive_pitch_deg, 0.0, 90.0);
        c.value("limits.porpoising_rate_dps", l.porpoising_rate_dps, 1.0, 1000.0);
        c.value("limits.porpoising_min_speed_ms", l.porpoising_min_speed_ms, 0.0, 200.0);
        c.value("limits.impact_sink_rate_ms", l.impact_sink_rate_ms, 0.1, 100.0);
        c.value(
            "limits.max_wing_height_over_span",
            l.max_wing_height_over_span,
            0.01,
            10.0,
        );
        if let Some(v) = l.max_water_contact_s {
            c.value("limits.max_water_contact_s", v, 0.05, 3600.0);
        }
        let k = &self.success;
        c.optional("success.hold_time_s", k.hold_time_s, TAKEOFF, 0.0, 3600.0);
        c.optional("success.max_pitch_deg", k.max_pitch_deg, TAKEOFF, 0.0, 90.0);
        c.optional("success.max_pitch_rate_dps", k.max_pitch_rate_dps, TAKEOFF, 0.0, 1000.0);
        c.optional("success.max_height_rmse_m", k.max_height_rmse_m, GE, 0.0, 50.0);
        c.optional(
            "success.max_touchdown_sink_ms",
            k.max_touchdown_sink_ms,
            LANDING,
            0.0,
            100.0,
        );
        c.optional("success.max_bounce_s", k.max_bounce_s, LANDING, 0.0, 3600.0);
        if c.presence("success.touchdown_pitch_deg", &k.touchdown_pitch_deg, LANDING) {
            c.range(
                "success.touchdown_pitch_deg",
                k.touchdown_pitch_deg.unwrap_or_default(),
                -90.0,
                90.0,
            );
        }
        let r = &self.rewards;
        c.weight("rewards.shaping", r.shaping.weight);
        match (self.kind, r.shaping.scale_m) {
            // The landing's potential is optional: its scale only when given.
            (TaskKind::Landing, Some(v)) => c.value("rewards.shaping.scale_m", v, 1e-6, 50.0),
            (TaskKind::Landing, None) => {}
            _ => c.optional("rewards.shaping.scale_m", r.shaping.scale_m, GE, 1e-6, 50.0),
        }
        if r.touchdown.is_some() && c.presence("rewards.touchdown", &r.touchdown, LANDING) {
            c.penalty("rewards.touchdown", &r.touchdown);
        }
        if let Some(b) = &r.band {
            c.weight("rewards.band", b.weight);
            c.optional("rewards.band.tolerance_m", b.tolerance_m, GE, 0.0, 50.0);
        }
        c.penalty("rewards.height_error", &r.height_error);
        c.penalty("rewards.speed_error", &r.speed_error);
        c.penalty("rewards.pitch_rate", &r.pitch_rate);
        for (name, w) in [("rewards.effort", r.effort), ("rewards.water_contact", r.water_contact)] {
            if let Some(w) = w {
                c.weight(name, w.weight);
            }
        }
        if let Some(w) = &r.hull_wet {
            c.weight("rewards.hull_wet", w.weight);
            c.value("rewards.hull_wet.speed_relief", w.speed_relief, 0.0, 0.99);
        }
        for (name, b) in [("rewards.success", r.success), ("rewards.crash", r.crash)] {
            if let Some(b) = b {
                c.weight(name, b.weight);
                c.value(&format!("{name}.per_second_left"), b.per_second_left, 0.0, 1e6);
            }
        }
        if let Err(e) = self.weather().validate() {
            c.errors.push(e);
        }
        if let Some(Err(e)) = self.sensors.as_ref().map(SensorConfig::validate) {
            c.errors.push(e);
        }
        if let Some(Err(e)) = self.randomize.as_ref().map(RandomizeConfig::validate) {
            c.errors.push(e);
        }
        c.errors.into_iter().next().map_or(Ok(()), |e| Err(e.task()))
    }

    /// The weather of its episodes: its `[sea]` and `[wind]` (both absent: calm).
    pub fn weather(&self) -> WeatherConfig {
        WeatherConfig {
            sea: self.sea,
            wind: self.wind,
        }
    }

    /// Parse and validate TOML text; `source` names it in errors.
    pub fn from_toml_str(text: &str, source: &str) -> Result<Self> {
        let cfg: TaskConfig = toml::from_str(text).map_err(|e| {
            WiseError::Parse {
                source_name: source.to_string(),
                message: e.to_string(),
            }
            .task()
        })?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// A shipped task (see [`SHIPPED`]) or a TOML file by path.
    pub fn load(name_or_path: &str) -> Result<Self> {
        if let Some(t) = SHIPPED.iter().find(|t| t.name == name_or_path) {
            return Self::from_toml_str(t.text, t.name);
        }
        if name_or_path.ends_with(".toml") {
            let text = crate::files::read_text_file(std::path::Path::new(name_or_path)).map_err(WiseError::task)?;
            return Self::from_toml_str(&text, name_or_path);
        }
        let known: Vec<&str> = SHIPPED.iter().map(|t| t.name).collect();
        Err(WiseError::argument(
            "task",
            format!("unknown task `{name_or_path}` (expected one of {known:?} or a .toml path)"),
        ))
    }

    /// Ground effect and landing: the start ranges (speed m/s, height m); `None` for the take-off.
    pub fn trimmed_start(&self) -> Option<([f64; 2], [f64; 2])> {
        self.start.speed_range_ms.zip(self.start.height_range_m)
    }
}

/// A task file shipped with the library.
#[derive(Debug, Clone, Copy)]
pub struct ShippedTask {
    /// Its name (`TaskConfig::load(name)`).
    pub name: &'static str,
    /// The Gymnasium id it is registered under.
    pub env_id: &'static str,
    /// The TOML text.
    pub text: &'static str,
}

/// The task files shipped with the library.
pub const SHIPPED: [ShippedTask; 6] = [
    ShippedTask {
        name: "takeoff",
        env_id: "WiSE-TakeOff-v0",
        text: include_str!("../../tasks/takeoff.toml"),
    },
    ShippedTask {
        name: "takeoff_v1",
        env_id: "WiSE-TakeOff-v1",
        text: include_str!("../../tasks/takeoff_v1.toml"),
    },
    ShippedTask {
        name: "ground_effect",
        env_id: "WiSE-GroundEffect-v0",
        text: include_str!("../../tasks/ground_effect.toml"),
    },
    ShippedTask {
        name: "takeoff_rough",
        env_id: "WiSE-TakeOffRough-v0",
        text: include_str!("../../tasks/takeoff_rough.toml"),
    },
    ShippedTask {
        name: "ground_effect_rough",
        env_id: "WiSE-GroundEffectRough-v0",
        text: include_str!("../../tasks/ground_effect_rough.toml"),
    },
    ShippedTask {
        name: "landing",
        env_id: "WiSE-Landing-v0",
        text: include_str!("../../tasks/landing.toml"),
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    fn shipped(name: &str) -> String {
        SHIPPED.iter().find(|t| t.name == name).unwrap().text.to_string()
    }

    fn err(text: &str) -> WiseError {
        TaskConfig::from_toml_str(text, "test").unwrap_err()
    }

    #[test]
    fn shipped_tasks_load() {
        for t in SHIPPED {
            TaskConfig::load(t.name).unwrap();
        }
    }

    #[test]
    fn negative_or_nan_contact_limit_is_refused() {
        let base = shipped("ground_effect");
        for bad in ["-1.0", "nan", "inf"] {
            let text = base.replace("max_water_contact_s = 1.0", &format!("max_water_contact_s = {bad}"));
            let e = err(&text);
            assert!(matches!(e, WiseError::Task(_)), "{e}");
            assert!(e.to_string().contains("limits.max_water_contact_s"), "{e}");
        }
    }

    #[test]
    fn ranges_of_three_numbers_are_refused() {
        let text = shipped("ground_effect").replace("[37.0, 42.0]", "[37.0, 42.0, 999.0]");
        let e = err(&text);
        assert!(e.to_string().contains("two numbers"), "{e}");
    }

    #[test]
    fn fields_of_the_other_kind_are_refused_and_needed_ones_required() {
        let text = shipped("takeoff").replace("[start]", "[start]\nheight_range_m = [0.0, 1.0]");
        let e = err(&text);
        assert!(e.to_string().contains("start.height_range_m"), "{e}");
        assert!(e.to_string().contains("does not use it"), "{e}");
        let text = shipped("ground_effect").replace("max_offset_m = 0.3", "");
        let e = err(&text);
        assert!(e.to_string().contains("target.max_offset_m"), "{e}");
        assert!(e.to_string().contains("uses it"), "{e}");
    }

    #[test]
    fn unknown_task_names_the_argument() {
        let e = TaskConfig::load("hovering").unwrap_err();
        assert!(matches!(e, WiseError::InvalidArgument { ref argument, .. } if argument == "task"));
    }
}
