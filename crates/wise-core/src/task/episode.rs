//! One craft's episode: its start, its rewards, its end.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::config::{TaskConfig, TaskKind};
use super::observation::hull_clearance;
use crate::dynamics::Model;
use crate::state::{earth_velocity, state, StateVector, H, Q, THETA, X};

/// Why an episode ended (0: it did not).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[repr(u8)]
pub enum Reason {
    /// Still running.
    #[default]
    None = 0,
    /// The success criterion was met.
    Success = 1,
    /// The bow dug in: pitch below the nose-dive limit with the hull in the water.
    NoseDive = 2,
    /// Porpoising: pitch rate beyond its limit on the water.
    Porpoising = 3,
    /// The hull met the water sinking faster than the impact limit.
    WaterImpact = 4,
    /// Pitch beyond its limit.
    PitchLimit = 5,
    /// The wing climbed out of ground effect.
    LeftGroundEffect = 6,
    /// The state turned non-finite (the craft is held).
    NonFinite = 7,
    /// The time limit (truncation, not termination).
    TimeLimit = 8,
    /// The hull stayed in the water longer than the task allows (in flight).
    WaterContact = 9,
}

/// Names of the reward terms, in the order of [`Episode::step`]'s `terms`.
pub const TERM_NAMES: [&str; 9] = [
    "shaping",
    "band",
    "height_error",
    "speed_error",
    "pitch_rate",
    "effort",
    "water_contact",
    "success",
    "crash",
];
/// Names of the episode summary entries (valid when the episode ends).
pub const EPISODE_NAMES: [&str; 8] = [
    "return",
    "length",
    "liftoff_time",
    "liftoff_distance",
    "height_rmse",
    "pitch_rms_deg",
    "control_effort",
    "touched_water",
];

/// Lift-off height of the take-off task, m (the paper's definition).
pub const LIFTOFF_HEIGHT_M: f64 = 1.0;

/// A craft's episode bookkeeping.
#[derive(Debug, Clone)]
pub struct Episode {
    /// The craft's random stream (reseeded by `reset(seed)` as Gymnasium does).
    pub rng: ChaCha8Rng,
    /// Time since the start, s.
    pub t: f64,
    /// Control steps taken.
    pub steps: u32,
    /// Target CG height, m.
    pub target_height: f64,
    /// Lift-off (h ≥ 1 m) reached, with its time and distance.
    pub liftoff: Option<(f64, f64)>,
    /// Time held inside the success band, s.
    pub hold: f64,
    /// Φ at the current state.
    pub potential: f64,
    /// The previous action (for the effort penalty).
    pub prev_action: [f64; 2],
    /// Sum of the returns so far.
    pub ret: f64,
    sq_height_error: f64,
    sq_pitch: f64,
    effort: f64,
    samples: u32,
    touched_water: bool,
    contact_time: f64,
}

impl Episode {
    /// A fresh bookkeeping on stream `rng`.
    pub fn new(rng: ChaCha8Rng) -> Self {
        Episode {
            rng,
            t: 0.0,
            steps: 0,
            target_height: 0.0,
            liftoff: None,
            hold: 0.0,
            potential: 0.0,
            prev_action: [0.0; 2],
            ret: 0.0,
            sq_height_error: 0.0,
            sq_pitch: 0.0,
            effort: 0.0,
            samples: 0,
            touched_water: false,
            contact_time: 0.0,
        }
    }

    /// Start a new episode: draw the start state (and target) from the stream.
    pub fn start(&mut self, model: &Model, cfg: &TaskConfig, fallback: &StateVector) -> StateVector {
        let rng = &mut self.rng;
        let mut uni = |lo: f64, hi: f64| lo + (hi - lo) * rng.random::<f64>();
        let sc = &cfg.start;
        let (dh, dth, dq) = (
            uni(-sc.height_perturbation_m, sc.height_perturbation_m),
            uni(-sc.pitch_perturbation_deg, sc.pitch_perturbation_deg).to_radians(),
            uni(-sc.pitch_rate_perturbation_dps, sc.pitch_rate_perturbation_dps).to_radians(),
        );
        let tr = cfg.target.height_range_m;
        let s = match cfg.kind {
            TaskKind::Takeoff => {
                self.target_height = 0.5 * (tr[0] + tr[1]);
                let f = model.craft.static_float;
                state(0.0, f.height + dh, 0.0, 0.0, f.pitch + dth, dq, 0.0, 0.0)
            }
            TaskKind::GroundEffect => {
                let v = uni(sc.speed_range_ms[0], sc.speed_range_ms[1]);
                let h = uni(sc.height_range_m[0], sc.height_range_m[1]);
                let d = cfg.target.max_offset_m;
                let (lo, hi) = ((h - d).max(tr[0]), (h + d).min(tr[1]));
                self.target_height = if lo <= hi { uni(lo, hi) } else { uni(tr[0], tr[1]) };
                let mut s = crate::trim::trim(model, v, h).map(|p| p.state).unwrap_or(*fallback);
                s[H] += dh;
                s[THETA] += dth;
                s[Q] += dq;
                s
            }
        };
        self.t = 0.0;
        self.steps = 0;
        self.liftoff = None;
        self.hold = 0.0;
        self.prev_action = [0.0; 2];
        self.ret = 0.0;
        self.sq_height_error = 0.0;
        self.sq_pitch = 0.0;
        self.effort = 0.0;
        self.samples = 0;
        self.touched_water = false;
        self.contact_time = 0.0;
        self.potential = self.potential_of(model, cfg, &s);
        if cfg.kind == TaskKind::GroundEffect {
            // The GE task starts in flight; the first action is measured from level controls.
            self.prev_action = [0.0; 2];
        }
        s
    }

    /// Φ(s), the progress potential of the task.
    pub fn potential_of(&self, model: &Model, cfg: &TaskConfig, s: &StateVector) -> f64 {
        let w = cfg.rewards.potential;
        match cfg.kind {
            TaskKind::Takeoff => {
                let v = earth_velocity(s).0.max(0.0);
                let h_f = model.craft.static_float.height;
                let band_lo = cfg.target.height_range_m[0];
                let speed = (v / cfg.target.speed_ms).min(1.0);
                let height = ((s[H] - h_f) / (band_lo - h_f)).clamp(0.0, 1.0);
                w * 0.5 * (speed + height)
            }
            TaskKind::GroundEffect => -w * ((s[H] - self.target_height).abs() / 1.0).min(1.0),
        }
    }

    /// Score the control step that led to `s` (after `dt` s) under `action`: the reward
    /// terms (in [`TERM_NAMES`] order), whether it terminated or was truncated, and why.
    pub fn step(
        &mut self,
        model: &Model,
        cfg: &TaskConfig,
        s: &StateVector,
        action: [f64; 2],
        dt: f64,
        faulted: bool,
    ) -> ([f64; 9], bool, bool, Reason) {
        self.t += dt;
        self.steps += 1;
        let lim = &cfg.limits;
        let r = &cfg.rewards;
        let (v, climb) = earth_velocity(s);
        let in_water = hull_clearance(model, s) < 0.0;
        let wing_over_span = model.craft.wing_height(s[H], s[THETA]) / model.craft.span;
        let (theta, q) = (s[THETA], s[Q]);
        if cfg.kind == TaskKind::Takeoff && self.liftoff.is_none() && s[H] >= LIFTOFF_HEIGHT_M {
            self.liftoff = Some((self.t, s[X]));
        }
        let flying = match cfg.kind {
            TaskKind::Takeoff => self.liftoff.is_some(),
            TaskKind::GroundEffect => true,
        };
        self.contact_time = if in_water && flying {
            self.contact_time + dt
        } else {
            0.0
        };
        let reason = if faulted {
            Reason::NonFinite
        } else if theta.abs() > lim.max_pitch_deg.to_radians() {
            Reason::PitchLimit
        } else if in_water && theta < -lim.nose_dive_pitch_deg.to_radians() {
            Reason::NoseDive
        } else if in_water && v > 3.0 && q.abs() > lim.porpoising_rate_dps.to_radians() {
            Reason::Porpoising
        } else if in_water && flying && climb < -lim.impact_sink_rate_ms {
            Reason::WaterImpact
        } else if wing_over_span > lim.max_wing_height_over_span {
            Reason::LeftGroundEffect
        } else if self.contact_time > lim.max_water_contact_s {
            Reason::WaterContact
        } else {
            Reason::None
        };
        let err = s[H] - self.target_height;
        let attitude_ok = theta.abs() <= cfg.success.max_pitch_deg.to_radians()
            && q.abs() <= cfg.success.max_pitch_rate_dps.to_radians();
        let band = cfg.target.height_range_m;
        let mut terms = [0.0; 9];
        let mut success = false;
        match cfg.kind {
            TaskKind::Takeoff => {
                let in_band = flying && !in_water && s[H] >= band[0] && s[H] <= band[1] && attitude_ok;
                self.hold = if in_band { self.hold + dt } else { 0.0 };
                if in_band {
                    terms[1] = r.band * dt;
                }
                success = reason == Reason::None && self.hold >= cfg.success.hold_time_s - 1e-9;
            }
            TaskKind::GroundEffect => {
                if err.abs() < 0.1 {
                    terms[1] = r.band * dt;
                }
                terms[2] = -r.height_error * dt * (err / 0.5).powi(2).min(4.0);
                terms[3] = -r.speed_error * dt * ((v - cfg.target.speed_ms) / 5.0).powi(2).min(4.0);
            }
        }
        terms[4] = -r.pitch_rate * dt * (q / 0.2).powi(2).min(25.0);
        let da = [action[0] - self.prev_action[0], action[1] - self.prev_action[1]];
        let effort = da[0] * da[0] + da[1] * da[1];
        terms[5] = -r.effort * effort;
        if in_water && flying {
            terms[6] = -r.water_contact * dt;
            self.touched_water = true;
        }
        let failed = reason != Reason::None;
        let terminated = failed || success;
        // Potential-based shaping: the absorbing terminal state has Φ = 0.
        let phi = if terminated {
            0.0
        } else {
            self.potential_of(model, cfg, s)
        };
        terms[0] = cfg.shaping_gamma * phi - self.potential;
        self.potential = phi;
        if success {
            terms[7] = r.success;
        }
        if failed {
            terms[8] = -r.crash;
        }
        let truncated = !terminated && self.t >= cfg.time_limit_s - 1e-9;
        self.prev_action = action;
        if flying && !in_water {
            self.sq_height_error += err * err;
            self.samples += 1;
        }
        self.sq_pitch += theta * theta;
        self.effort += effort;
        self.ret += terms.iter().sum::<f64>();
        let reason = match (failed, success, truncated) {
            (true, _, _) => reason,
            (_, true, _) => Reason::Success,
            (_, _, true) => Reason::TimeLimit,
            _ => Reason::None,
        };
        (terms, terminated, truncated, reason)
    }

    /// Whether the ending episode counts as a success (`reason` from [`Episode::step`]).
    pub fn is_success(&self, cfg: &TaskConfig, reason: Reason) -> bool {
        match cfg.kind {
            TaskKind::Takeoff => reason == Reason::Success,
            TaskKind::GroundEffect => {
                reason == Reason::TimeLimit
                    && !self.touched_water
                    && self.height_rmse() <= cfg.success.max_height_rmse_m
            }
        }
    }

    /// RMS height error over the airborne samples, m (NaN if none).
    pub fn height_rmse(&self) -> f64 {
        if self.samples == 0 {
            f64::NAN
        } else {
            (self.sq_height_error / self.samples as f64).sqrt()
        }
    }

    /// The summary in [`EPISODE_NAMES`] order.
    pub fn summary(&self) -> [f64; 8] {
        let n = self.steps.max(1) as f64;
        let (lt, lx) = self.liftoff.unwrap_or((f64::NAN, f64::NAN));
        [
            self.ret,
            self.steps as f64,
            lt,
            lx,
            self.height_rmse(),
            (self.sq_pitch / n).sqrt().to_degrees(),
            self.effort / n,
            if self.touched_water { 1.0 } else { 0.0 },
        ]
    }
}
