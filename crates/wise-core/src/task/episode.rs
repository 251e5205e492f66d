//! One craft's episode: its start, its rewards, its end.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::config::{SpeedReference, StartConfig, TaskConfig, TaskKind};
use super::observation::{clearance_sc, hull_clearance_in, hull_water_line};
use crate::dynamics::Model;
use crate::state::{earth_velocity, StateVector, H, Q, THETA, U, W, X};
use crate::weather::{air_relative_velocity, Local};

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
    /// Landing: slowed to taxi speed on the water after a touchdown outside the success
    /// criteria or a bounce (an end, neither a success nor a crash).
    Landed = 10,
}

impl Reason {
    /// Every reason, in code order.
    pub const ALL: [Reason; 11] = [
        Reason::None,
        Reason::Success,
        Reason::NoseDive,
        Reason::Porpoising,
        Reason::WaterImpact,
        Reason::PitchLimit,
        Reason::LeftGroundEffect,
        Reason::NonFinite,
        Reason::TimeLimit,
        Reason::WaterContact,
        Reason::Landed,
    ];

    /// Whether it is a failure: an end that is neither a success, the time limit nor a landing
    /// short of the success criteria.
    pub fn is_failure(self) -> bool {
        !matches!(
            self,
            Reason::None | Reason::Success | Reason::TimeLimit | Reason::Landed
        )
    }
}

/// The reward terms of one control step, by name; [`RewardTerms::to_array`] gives them in
/// [`TERM_NAMES`] order. The reward is their sum.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RewardTerms {
    /// Potential-based shaping γΦ(s′) − Φ(s).
    pub shaping: f64,
    /// In the band / on target.
    pub band: f64,
    /// Height-error penalty.
    pub height_error: f64,
    /// Speed-error penalty.
    pub speed_error: f64,
    /// Pitch-rate penalty.
    pub pitch_rate: f64,
    /// Control-change penalty.
    pub effort: f64,
    /// Water-contact penalty (in flight).
    pub water_contact: f64,
    /// Hull-in-the-water penalty (from the start).
    pub hull_wet: f64,
    /// Success bonus.
    pub success: f64,
    /// Failure penalty.
    pub crash: f64,
    /// Landing: the touchdown's sink-rate penalty.
    pub touchdown: f64,
}

/// Names of the reward terms, in the order of [`RewardTerms::to_array`].
pub const TERM_NAMES: [&str; 11] = [
    "shaping",
    "band",
    "height_error",
    "speed_error",
    "pitch_rate",
    "effort",
    "water_contact",
    "hull_wet",
    "success",
    "crash",
    "touchdown",
];

impl RewardTerms {
    /// The terms in [`TERM_NAMES`] order.
    pub fn to_array(&self) -> [f64; TERM_NAMES.len()] {
        [
            self.shaping,
            self.band,
            self.height_error,
            self.speed_error,
            self.pitch_rate,
            self.effort,
            self.water_contact,
            self.hull_wet,
            self.success,
            self.crash,
            self.touchdown,
        ]
    }

    /// The reward: the sum of the terms (in [`TERM_NAMES`] order).
    pub fn total(&self) -> f64 {
        self.to_array().iter().sum()
    }
}

/// Names of the episode summary entries (valid when the episode ends).
pub const EPISODE_NAMES: [&str; 11] = [
    "return",
    "length",
    "liftoff_time",
    "liftoff_distance",
    "height_rmse",
    "pitch_rms_deg",
    "control_effort",
    "touched_water",
    "wet_time",
    "touchdown_sink_rate",
    "touchdown_pitch_deg",
];

/// The lower edge of a take-off's band (`target.height_range_m`, required for the take-off).
fn tr_lo(cfg: &TaskConfig) -> f64 {
    cfg.target.height_range_m.unwrap_or_default()[0]
}

/// Lift-off height of the take-off task, m (the paper's definition: the CG at 1 m).
pub const LIFTOFF_HEIGHT_M: f64 = 1.0;

/// A craft's episode bookkeeping (its random stream is the engine's, passed in).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Episode {
    /// Time since the start, s.
    pub t: f64,
    /// Control steps taken.
    pub steps: u32,
    /// Target CG height, m.
    pub target_height: f64,
    /// Lift-off (h ≥ [`LIFTOFF_HEIGHT_M`]) reached, with its time (s) and distance (m).
    pub liftoff: Option<(f64, f64)>,
    /// Landing: the touchdown (the hull's first contact with the water), with its sink rate
    /// (m/s, into the water under the hull) and trim (rad, against that water).
    pub touchdown: Option<(f64, f64)>,
    /// Landing: the touchdown met the success criteria.
    pub clean_touchdown: bool,
    /// Landing: the hull left the water for longer than `success.max_bounce_s` after touchdown.
    pub bounced: bool,
    /// Landing: time with the hull clear of the water since the last contact after
    /// touchdown, s.
    pub dry_time: f64,
    /// The episode started in trimmed flight (ground effect, landing, a take-off's airborne
    /// start).
    #[serde(default)]
    pub trimmed_start: bool,
    /// Time held inside the success band, s.
    pub hold: f64,
    /// Φ at the current state.
    pub potential: f64,
    /// The previous action (for the effort penalty).
    pub prev_action: [f64; 2],
    /// Sum of the rewards so far.
    pub ret: f64,
    sq_height_error: f64,
    sq_pitch: f64,
    effort: f64,
    samples: u32,
    touched_water: bool,
    contact_time: f64,
    wet_time: f64,
}

impl Episode {
    /// Start a new episode: draw the start state (and target) from `rng` under the start
    /// distribution `sc` (the task file's `[start]`, or a curriculum's); `fallback` is the
    /// state used when a drawn ground-effect start cannot be trimmed.
    pub fn start(
        &mut self,
        model: &Model,
        cfg: &TaskConfig,
        sc: &StartConfig,
        fallback: &StateVector,
        rng: &mut ChaCha8Rng,
    ) -> StateVector {
        let mut uni = |lo: f64, hi: f64| lo + (hi - lo) * rng.random::<f64>();
        let (dh, dth, dq) = (
            uni(-sc.height_perturbation_m, sc.height_perturbation_m),
            uni(-sc.pitch_perturbation_deg, sc.pitch_perturbation_deg).to_radians(),
            uni(-sc.pitch_rate_perturbation_dps, sc.pitch_rate_perturbation_dps).to_radians(),
        );
        let tr = cfg.target.height_range_m.unwrap_or_default();
        let mut trimmed = cfg.kind != TaskKind::Takeoff;
        let s = match (cfg.kind, sc.speed_range_ms.zip(sc.height_range_m)) {
            (TaskKind::GroundEffect | TaskKind::Landing, Some((vr, hr))) => {
                let v = uni(vr[0], vr[1]);
                let h = uni(hr[0], hr[1]);
                self.target_height = if cfg.kind == TaskKind::Landing {
                    // The water: the CG's height floating at rest.
                    model.craft.static_float.height
                } else {
                    let d = cfg.target.max_offset_m.unwrap_or(0.0);
                    let (lo, hi) = ((h - d).max(tr[0]), (h + d).min(tr[1]));
                    if lo <= hi {
                        uni(lo, hi)
                    } else {
                        uni(tr[0], tr[1])
                    }
                };
                let mut s = crate::trim::trim(model, v, h).map(|p| p.state).unwrap_or(*fallback);
                s[H] += dh;
                s[THETA] += dth;
                s[Q] += dq;
                s
            }
            _ => {
                // v1 draws the target per episode; v0's is the band's middle (no draw, so its
                // random streams are as they were).
                self.target_height = match cfg.target.height_tolerance_m {
                    Some(_) => uni(tr[0], tr[1]),
                    None => 0.5 * (tr[0] + tr[1]),
                };
                let mut s = model.craft.rest_state();
                s[H] += dh;
                s[THETA] += dth;
                s[Q] = dq;
                // A moving start on the water (a curriculum), along the body axis.
                if let Some(vr) = sc.speed_range_ms {
                    s[U] = uni(vr[0], vr[1]);
                }
                // An airborne start (a reverse curriculum): trimmed near the target. Drawn
                // only when asked for, so the streams of a task without one are as they were.
                if let Some(a) = &sc.airborne {
                    let airborne = rng.random::<f64>() < a.fraction;
                    let mut uni = |lo: f64, hi: f64| lo + (hi - lo) * rng.random::<f64>();
                    let v = uni(a.speed_range_ms[0], a.speed_range_ms[1]);
                    let h = self.target_height + uni(-a.height_offset_m, a.height_offset_m);
                    if let Some(p) = airborne.then(|| crate::trim::trim(model, v, h).ok()).flatten() {
                        s = p.state;
                        s[H] += dh;
                        s[THETA] += dth;
                        s[Q] += dq;
                        trimmed = true;
                    }
                }
                s
            }
        };
        *self = Episode {
            target_height: self.target_height,
            trimmed_start: trimmed,
            ..Episode::default()
        };
        self.potential = self.potential_of(model, cfg, &s);
        s
    }

    /// The start in the weather drawn for the episode (after [`Episode::start`]): a trimmed
    /// start (ground effect) keeps its trim airspeed and angle of attack in the mean wind at the
    /// wing's height, so its velocity over the ground is the trim's plus the wind's (the gust
    /// and turbulence are the disturbance); then Φ of the start again.
    pub fn start_in(&mut self, model: &Model, cfg: &TaskConfig, s: &mut StateVector, local: &Local<'_>) {
        if self.trimmed_start && local.wind.is_some() {
            let (st, ct) = s[THETA].sin_cos();
            let vh = local.mean_wind(model.craft.wing_height_sc(s[H], st, ct));
            s[U] += vh * ct;
            s[W] += vh * st;
        }
        self.potential = self.potential_in(model, cfg, s, local);
    }

    /// Φ(s), the progress potential of the task, over calm water.
    pub fn potential_of(&self, model: &Model, cfg: &TaskConfig, s: &StateVector) -> f64 {
        self.potential_in(model, cfg, s, &Local::CALM)
    }

    /// Φ(s) in the weather `local` sees (the hull's clearance is over the local surface).
    pub fn potential_in(&self, model: &Model, cfg: &TaskConfig, s: &StateVector, local: &Local<'_>) -> f64 {
        let sh = &cfg.rewards.shaping;
        // No potential (the take-off v1): nothing to evaluate, in particular no second hull
        // clearance per step.
        if sh.weight == 0.0 {
            return 0.0;
        }
        match cfg.kind {
            TaskKind::Takeoff => {
                let v = earth_velocity(s).0.max(0.0);
                let h_f = model.craft.static_float.height;
                let speed = (v / cfg.target.speed_ms).min(1.0);
                let height = match cfg.target.height_tolerance_m {
                    // v1: nothing while the hull is wet (planing high on the hump is no
                    // progress); once clear, full at the target, falling off linearly over
                    // the target's height above the float.
                    Some(_) if hull_clearance_in(model, s, local) <= 0.0 => 0.0,
                    Some(_) => {
                        let rise = (self.target_height - h_f).max(1e-6);
                        (1.0 - (s[H] - self.target_height).abs() / rise).clamp(0.0, 1.0)
                    }
                    // v0: rises from the float to the band's floor, then stays full.
                    None => {
                        let band_lo = tr_lo(cfg);
                        ((s[H] - h_f) / (band_lo - h_f)).clamp(0.0, 1.0)
                    }
                };
                sh.weight * 0.5 * (speed + height)
            }
            // Ground effect: the height error; landing: the height above the float.
            TaskKind::GroundEffect | TaskKind::Landing => {
                let scale = sh.scale_m.unwrap_or(1.0);
                -sh.weight * ((s[H] - self.target_height).abs() / scale).min(1.0)
            }
        }
    }

    /// Score the control step that led to `s` (after `dt` s) under `action` over calm water:
    /// the reward terms, whether it terminated or was truncated, and why.
    pub fn step(
        &mut self,
        model: &Model,
        cfg: &TaskConfig,
        s: &StateVector,
        action: [f64; 2],
        dt: f64,
        faulted: bool,
    ) -> (RewardTerms, bool, bool, Reason) {
        self.step_in(model, cfg, s, &Local::CALM, action, dt, faulted)
    }

    /// [`Episode::step`] in the weather `local` sees. The water is the local surface: the hull
    /// is in it when a keel corner is below the surface ([`hull_clearance_in`]); the nose dive
    /// and the impact's sink rate are the trim from, and the sink into, the water line under
    /// the hull ([`hull_water_line`]); the wing's height out of ground effect is over
    /// the sea's mean under its chord. Heights, targets and speeds stay in the Earth frame.
    #[allow(clippy::too_many_arguments)]
    pub fn step_in(
        &mut self,
        model: &Model,
        cfg: &TaskConfig,
        s: &StateVector,
        local: &Local<'_>,
        action: [f64; 2],
        dt: f64,
        faulted: bool,
    ) -> (RewardTerms, bool, bool, Reason) {
        self.t += dt;
        self.steps += 1;
        let lim = &cfg.limits;
        let r = &cfg.rewards;
        let craft = &*model.craft;
        let (v, climb) = earth_velocity(s);
        let (st, ct) = s[THETA].sin_cos();
        let in_water = clearance_sc(model, s, st, ct, local) < 0.0;
        let wing_height_mean = craft.wing_height_sc(s[H], st, ct);
        let wing_height = wing_height_mean - local.elevation_under_wing(craft, s[X], st, ct);
        let wing_over_span = wing_height / craft.span();
        let q = s[Q];
        // Trim and sink rate against the water the hull meets.
        let (trim, sink_climb) = match hull_water_line(model, s, st, ct, local) {
            None => (s[THETA], climb),
            Some((slope, w_water)) => (s[THETA] - slope, climb - w_water),
        };
        let theta = s[THETA];
        if cfg.kind == TaskKind::Takeoff && self.liftoff.is_none() && s[H] >= LIFTOFF_HEIGHT_M {
            self.liftoff = Some((self.t, s[X]));
        }
        let flying = match cfg.kind {
            TaskKind::Takeoff => self.liftoff.is_some(),
            TaskKind::GroundEffect => true,
            TaskKind::Landing => self.touchdown.is_none(),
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
        } else if in_water && trim < -lim.nose_dive_pitch_deg.to_radians() {
            Reason::NoseDive
        } else if in_water && v > lim.porpoising_min_speed_ms && q.abs() > lim.porpoising_rate_dps.to_radians() {
            Reason::Porpoising
        } else if in_water && flying && sink_climb < -lim.impact_sink_rate_ms {
            Reason::WaterImpact
        } else if wing_over_span > lim.max_wing_height_over_span {
            Reason::LeftGroundEffect
        } else if lim.max_water_contact_s.is_some_and(|m| self.contact_time > m + 1e-9) {
            Reason::WaterContact
        } else {
            Reason::None
        };
        let mut terms = RewardTerms::default();
        let mut landed = false;
        if cfg.kind == TaskKind::Landing {
            let k = &cfg.success;
            if in_water && flying {
                let sink = -sink_climb;
                self.touchdown = Some((sink, trim));
                let band = k.touchdown_pitch_deg.unwrap_or([-90.0, 90.0]);
                self.clean_touchdown = sink <= k.max_touchdown_sink_ms.unwrap_or(f64::INFINITY)
                    && trim >= band[0].to_radians()
                    && trim <= band[1].to_radians();
                if let Some(p) = &r.touchdown {
                    terms.touchdown = p.over(sink, 1.0);
                }
            } else if self.touchdown.is_some() {
                self.dry_time = if in_water { 0.0 } else { self.dry_time + dt };
                if self.dry_time > k.max_bounce_s.unwrap_or(f64::INFINITY) + 1e-9 {
                    self.bounced = true;
                }
            }
            landed = reason == Reason::None && self.touchdown.is_some() && in_water && v <= cfg.target.speed_ms;
        }
        let reason = match reason {
            Reason::None if landed && self.clean_touchdown && !self.bounced => Reason::Success,
            Reason::None if landed => Reason::Landed,
            r => r,
        };
        let err = s[H] - self.target_height;
        let mut success = reason == Reason::Success;
        match cfg.kind {
            TaskKind::Takeoff => {
                let k = &cfg.success;
                let band = match cfg.target.height_tolerance_m {
                    Some(tol) => [self.target_height - tol, self.target_height + tol],
                    None => [tr_lo(cfg), cfg.target.height_range_m.unwrap_or_default()[1]],
                };
                let attitude_ok = theta.abs() <= k.max_pitch_deg.unwrap_or(90.0).to_radians()
                    && q.abs() <= k.max_pitch_rate_dps.unwrap_or(1000.0).to_radians();
                let in_band = flying && !in_water && s[H] >= band[0] && s[H] <= band[1] && attitude_ok;
                self.hold = if in_band { self.hold + dt } else { 0.0 };
                if let (true, Some(b)) = (in_band, &r.band) {
                    terms.band = b.weight * dt;
                }
                success = reason == Reason::None && self.hold >= k.hold_time_s.unwrap_or(0.0) - 1e-9;
            }
            TaskKind::GroundEffect => {
                if let Some(b) = &r.band {
                    if err.abs() < b.tolerance_m.unwrap_or(0.0) {
                        terms.band = b.weight * dt;
                    }
                }
            }
            TaskKind::Landing => {}
        }
        // The take-off charges the height error only once airborne and clear of the water
        // (on the water it is the hull's cost, `hull_wet`, that counts).
        let airborne = flying && !in_water;
        if let (Some(p), true) = (&r.height_error, cfg.kind == TaskKind::GroundEffect || airborne) {
            terms.height_error = p.over(err, dt);
        }
        if let Some(p) = &r.speed_error {
            let speed = match cfg.target.speed_reference {
                SpeedReference::Ground => v,
                SpeedReference::Air => {
                    let (ua, wa) = air_relative_velocity(s, st, ct, model.env.head_wind, local, wing_height_mean);
                    (ua * ua + wa * wa).sqrt()
                }
            };
            terms.speed_error = p.over(speed - cfg.target.speed_ms, dt);
        }
        if let Some(p) = &r.pitch_rate {
            terms.pitch_rate = p.over(q, dt);
        }
        let da = [action[0] - self.prev_action[0], action[1] - self.prev_action[1]];
        let effort = da[0] * da[0] + da[1] * da[1];
        if let Some(w) = &r.effort {
            terms.effort = -w.weight * effort;
        }
        if in_water {
            self.wet_time += dt;
            if let Some(w) = &r.hull_wet {
                terms.hull_wet = -w.rate(v, cfg.target.speed_ms) * dt;
            }
        }
        if in_water && flying {
            if let Some(w) = &r.water_contact {
                terms.water_contact = -w.weight * dt;
            }
            self.touched_water = true;
        }
        let failed = reason.is_failure();
        let terminated = failed || success || reason == Reason::Landed;
        // Potential-based shaping: the absorbing terminal state has Φ = 0.
        let phi = if terminated {
            0.0
        } else {
            self.potential_in(model, cfg, s, local)
        };
        terms.shaping = cfg.shaping_gamma * phi - self.potential;
        self.potential = phi;
        if let (true, Some(b)) = (success, &r.success) {
            terms.success = b.at(self.t, cfg.time_limit_s);
        }
        if let (true, Some(b)) = (failed, &r.crash) {
            terms.crash = -b.at(self.t, cfg.time_limit_s);
        }
        let truncated = !terminated && self.t >= cfg.time_limit_s - 1e-9;
        self.prev_action = action;
        if airborne {
            self.sq_height_error += err * err;
            self.samples += 1;
        }
        self.sq_pitch += theta * theta;
        self.effort += effort;
        self.ret += terms.total();
        let reason = match (failed, success, truncated) {
            (true, _, _) => reason,
            (_, true, _) => Reason::Success,
            (_, _, true) => Reason::TimeLimit,
            _ => reason,
        };
        (terms, terminated, truncated, reason)
    }

    /// Whether the ending episode counts as a success (`reason` from [`Episode::step`]).
    pub fn is_success(&self, cfg: &TaskConfig, reason: Reason) -> bool {
        match cfg.kind {
            TaskKind::Takeoff | TaskKind::Landing => reason == Reason::Success,
            TaskKind::GroundEffect => {
                reason == Reason::TimeLimit
                    && !self.touched_water
                    && self.height_rmse() <= cfg.success.max_height_rmse_m.unwrap_or(f64::INFINITY)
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
    pub fn summary(&self) -> [f64; EPISODE_NAMES.len()] {
        let n = self.steps.max(1) as f64;
        let (lt, lx) = self.liftoff.unwrap_or((f64::NAN, f64::NAN));
        let (sink, trim) = self.touchdown.unwrap_or((f64::NAN, f64::NAN));
        [
            self.ret,
            self.steps as f64,
            lt,
            lx,
            self.height_rmse(),
            (self.sq_pitch / n).sqrt().to_degrees(),
            self.effort / n,
            if self.touched_water { 1.0 } else { 0.0 },
            self.wet_time,
            sink,
            trim.to_degrees(),
        ]
    }
}
