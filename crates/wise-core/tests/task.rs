//! The reinforcement-learning tasks: every end reason and the order in which they are
//! checked, the success criteria, telescoping of the potential-based shaping, determinism
//! and composition of the task batch, snapshots across autoresets, and all-or-nothing
//! interruption of steps and rollouts.

use std::sync::{Arc, OnceLock};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wise_core::batch::{BatchConfig, BatchEngine, DEFAULT_DT, DEFAULT_SUBSTEPS, WORK_PER_BLOCK};
use wise_core::state::{state, Controls, StateVector, H, STATE_DIM, THETA, U};
use wise_core::task::batch::controls_to_action;
use wise_core::task::config::{AirborneStart, StartConfig};
use wise_core::task::episode::{Episode, LIFTOFF_HEIGHT_M};
use wise_core::task::observation::hull_clearance;
use wise_core::task::{
    AutoReset, CraftOutput, Reason, RewardTerms, TaskBatch, TaskConfig, TaskKind, EPISODE_NAMES, REASON_NAMES,
    TERM_NAMES,
};
use wise_core::{Craft, Environment, HydroMethod, Model, WiseError};

/// The control step of the default batch configuration, s.
const CONTROL_DT: f64 = DEFAULT_DT * DEFAULT_SUBSTEPS as f64;
/// A step whose sums are exact in binary floating point, s.
const EXACT_DT: f64 = 0.25;
/// How far a hand-built hull is placed into or out of the water, m.
const WET_DEPTH_M: f64 = 0.05;
/// Clearance of a hand-built hull that is clearly out of the water, m.
const DRY_CLEARANCE_M: f64 = 0.5;
/// How far a hand-built state goes past (or stays within) an angle limit, deg (deg/s for rates).
const ANGLE_MARGIN_DEG: f64 = 2.0;
/// How far past the sink-rate limit, m/s.
const SINK_MARGIN_MS: f64 = 1.0;
/// How far past the wing-height limit, wing height over span.
const HEIGHT_OVER_SPAN_MARGIN: f64 = 0.02;
/// Telescoping sums of the shaping against the potentials, absolute.
const TELESCOPE_TOL: f64 = 1e-12;
/// Reward against the sum of its terms, and the episode return against the sum of rewards.
const SUM_TOL: f64 = 1e-12;
/// A CG height in ground-effect flight, hull clear, m.
const AIRBORNE_HEIGHT_M: f64 = 2.0;
/// How far above the porpoising minimum speed, m/s.
const SPEED_MARGIN_MS: f64 = 5.0;
/// How far outside the take-off band, m.
const BAND_MARGIN_M: f64 = 0.5;
/// Floating-point slack of lengths, heights and times computed here, m or s.
const GEOMETRY_TOL: f64 = 1e-9;
/// RMS height error against its value by hand, m.
const RMSE_TOL_M: f64 = 1e-12;
/// A speed well inside the flight envelope of `wise18`, m/s.
const CRUISE_SPEED_MS: f64 = 36.0;
/// The craft presets the batch tests run on.
const PRESETS: [&str; 2] = ["wise18", "wise18-table"];
/// The shipped tasks.
const TASKS: [&str; 4] = ["takeoff", "takeoff_v1", "ground_effect", "landing"];

fn craft(preset: &str) -> Arc<Craft> {
    static WISE18: OnceLock<Arc<Craft>> = OnceLock::new();
    static TABLE: OnceLock<Arc<Craft>> = OnceLock::new();
    let cell = match preset {
        "wise18" => &WISE18,
        "wise18-table" => &TABLE,
        other => panic!("no cache for preset {other}"),
    };
    cell.get_or_init(|| Arc::new(Craft::load(preset).expect("preset loads")))
        .clone()
}

fn model_of(preset: &str) -> Model {
    Model::new(craft(preset), Environment::default(), HydroMethod::Planing)
}

fn model() -> Model {
    model_of("wise18")
}

fn task(name: &str) -> TaskConfig {
    TaskConfig::load(name).expect("shipped task loads")
}

/// A state with the actuators at half throttle and neutral elevator.
fn at(h: f64, u: f64, w: f64, theta: f64, q: f64) -> StateVector {
    state(0.0, h, u, w, theta, q, 0.5, 0.0)
}

/// The CG height at which the lowest hull point is `clearance` above the water at pitch `theta`.
fn height_for_clearance(model: &Model, theta: f64, clearance: f64) -> f64 {
    let h = clearance - hull_clearance(model, &at(0.0, 0.0, 0.0, theta, 0.0));
    let got = hull_clearance(model, &at(h, 0.0, 0.0, theta, 0.0));
    assert!((got - clearance).abs() < GEOMETRY_TOL, "the clearance is linear in h");
    h
}

/// Hull just in the water at pitch `theta`.
fn wet_height(model: &Model, theta: f64) -> f64 {
    height_for_clearance(model, theta, -WET_DEPTH_M)
}

/// Hull clearly out of the water at pitch `theta`.
fn dry_height(model: &Model, theta: f64) -> f64 {
    height_for_clearance(model, theta, DRY_CLEARANCE_M)
}

/// A fresh episode at its start state `s0` (target in the middle of the target band; the
/// landing's, the float height).
fn episode_at(model: &Model, cfg: &TaskConfig, s0: &StateVector) -> Episode {
    // (Private bookkeeping fields: set the public ones on a default episode.)
    let mut ep = Episode::default();
    ep.target_height = match cfg.target.height_range_m {
        Some(band) => 0.5 * (band[0] + band[1]),
        None => model.craft.static_float.height,
    };
    ep.potential = ep.potential_of(model, cfg, s0);
    ep
}

type StepResult = (RewardTerms, bool, bool, Reason);

/// Drive a fresh episode through `states` (each after `dt`); the results of every step.
fn run(model: &Model, cfg: &TaskConfig, states: &[StateVector], dt: f64, faulted: bool) -> Vec<StepResult> {
    let mut ep = episode_at(model, cfg, &model.craft.rest_state());
    states
        .iter()
        .map(|s| ep.step(model, cfg, s, [0.0, 0.0], dt, faulted))
        .collect()
}

/// The result of the last of `states`, the earlier ones checked to be running episodes.
fn last(model: &Model, cfg: &TaskConfig, states: &[StateVector], faulted: bool) -> StepResult {
    last_after(model, cfg, states, CONTROL_DT, faulted)
}

/// [`last`] with steps of `dt`.
fn last_after(model: &Model, cfg: &TaskConfig, states: &[StateVector], dt: f64, faulted: bool) -> StepResult {
    let results = run(model, cfg, states, dt, faulted);
    let (last, before) = results.split_last().expect("at least one state");
    for (k, r) in before.iter().enumerate() {
        assert_eq!(
            r.3,
            Reason::None,
            "step {k} of the lead-in ended ({})",
            REASON_NAMES[r.3 as usize]
        );
    }
    *last
}

fn reason_name(r: Reason) -> &'static str {
    REASON_NAMES[r as usize]
}

/// The flags and the one-off terms of an ending step with `expected` as its reason.
fn assert_end(cfg: &TaskConfig, result: &StepResult, expected: Reason) {
    let (terms, terminated, truncated, reason) = *result;
    assert_eq!(
        reason,
        expected,
        "got {} instead of {}",
        reason_name(reason),
        reason_name(expected)
    );
    // The one-off terms: weight, plus per_second_left for each second left (exact where that
    // is 0; the tests of the take-off v1 check the time-left part exactly).
    let one_off = |b: Option<wise_core::task::config::Bonus>| {
        b.map_or((0.0, 0.0), |b| {
            (b.weight, b.weight + b.per_second_left * cfg.time_limit_s)
        })
    };
    let (crash, crash_max) = one_off(cfg.rewards.crash);
    let (bonus, bonus_max) = one_off(cfg.rewards.success);
    match expected {
        Reason::Success => {
            assert!(terminated && !truncated, "success terminates");
            assert!(
                terms.success >= bonus && terms.success <= bonus_max,
                "success bonus {} outside [{bonus}, {bonus_max}]",
                terms.success
            );
            assert_eq!(terms.crash, 0.0, "no crash at success");
        }
        Reason::TimeLimit => {
            assert!(!terminated && truncated, "the time limit truncates");
            assert_eq!(terms.success, 0.0, "no bonus at the time limit");
            assert_eq!(terms.crash, 0.0, "no crash at the time limit");
        }
        Reason::None => panic!("not an end"),
        _ => {
            assert!(terminated && !truncated, "{} terminates", reason_name(expected));
            assert!(crash > 0.0, "the task has a crash term");
            assert!(
                -terms.crash >= crash && -terms.crash <= crash_max,
                "crash penalty {} at {} outside [{crash}, {crash_max}]",
                -terms.crash,
                reason_name(expected)
            );
            assert_eq!(terms.success, 0.0, "no bonus at a failure");
        }
    }
}

/// The failure `expected` at the last of `states` (steps of the control step); with the
/// limit relaxed by `relax`, the same states run on (so they cross that limit and no other).
fn assert_failure(
    model: &Model,
    cfg: &TaskConfig,
    states: &[StateVector],
    expected: Reason,
    relax: impl Fn(&mut TaskConfig),
) {
    assert_failure_after(model, cfg, states, CONTROL_DT, expected, relax)
}

/// [`assert_failure`] with steps of `dt`.
fn assert_failure_after(
    model: &Model,
    cfg: &TaskConfig,
    states: &[StateVector],
    dt: f64,
    expected: Reason,
    relax: impl Fn(&mut TaskConfig),
) {
    let r = last_after(model, cfg, states, dt, false);
    assert_end(cfg, &r, expected);
    let mut relaxed = cfg.clone();
    relax(&mut relaxed);
    relaxed.validate().expect("the relaxed task is valid");
    let r = last_after(model, &relaxed, states, dt, false);
    // (A landing at taxi speed on the water ends as landed: no failure.)
    assert!(
        !r.3.is_failure(),
        "with the {} limit relaxed the state still ends the episode ({})",
        reason_name(expected),
        reason_name(r.3)
    );
    assert!(r.3 == Reason::Landed || (!r.1 && !r.2));
}

// ---------------------------------------------------------------------------------------
// 1. One test per end reason, and the order in which they are checked.
// ---------------------------------------------------------------------------------------

#[test]
fn nose_dive_ends_with_the_bow_down_in_the_water() {
    let m = model();
    for name in TASKS {
        let cfg = task(name);
        let theta = -(cfg.limits.nose_dive_pitch_deg + ANGLE_MARGIN_DEG).to_radians();
        assert!(
            theta.abs() < cfg.limits.max_pitch_deg.to_radians(),
            "inside the pitch limit"
        );
        let s = at(wet_height(&m, theta), 0.0, 0.0, theta, 0.0);
        assert_failure(&m, &cfg, &[s], Reason::NoseDive, |c| {
            c.limits.nose_dive_pitch_deg += 2.0 * ANGLE_MARGIN_DEG
        });
        // The same attitude out of the water is no nose-dive.
        let dry = at(dry_height(&m, theta), 0.0, 0.0, theta, 0.0);
        assert_eq!(last(&m, &cfg, &[dry], false).3, Reason::None, "{name}: dry bow-down");
    }
}

#[test]
fn porpoising_ends_with_a_fast_pitch_rate_on_the_water_under_way() {
    let m = model();
    for name in TASKS {
        let cfg = task(name);
        let f = m.craft.static_float;
        let l = &cfg.limits;
        let q = (l.porpoising_rate_dps + ANGLE_MARGIN_DEG).to_radians();
        let u = l.porpoising_min_speed_ms + SPEED_MARGIN_MS;
        let s = at(f.height, u, 0.0, f.pitch, q);
        assert!(hull_clearance(&m, &s) < 0.0, "floating");
        assert_failure(&m, &cfg, &[s], Reason::Porpoising, |c| {
            c.limits.porpoising_rate_dps += 2.0 * ANGLE_MARGIN_DEG
        });
        // Below the speed that counts, or out of the water, the same rate is no porpoising.
        let slow = at(f.height, 0.5 * l.porpoising_min_speed_ms, 0.0, f.pitch, q);
        assert!(!last(&m, &cfg, &[slow], false).3.is_failure(), "{name}: slow");
        let dry = at(dry_height(&m, f.pitch), u, 0.0, f.pitch, q);
        assert_eq!(last(&m, &cfg, &[dry], false).3, Reason::None, "{name}: dry");
    }
}

#[test]
fn water_impact_ends_when_the_hull_meets_the_water_sinking_fast_in_flight() {
    let m = model();
    for name in TASKS {
        let cfg = task(name);
        // Level, so the sink rate is w; the hull just in the water.
        let sink = cfg.limits.impact_sink_rate_ms + SINK_MARGIN_MS;
        let h = wet_height(&m, 0.0);
        assert!(h < LIFTOFF_HEIGHT_M, "the wet level hull is below the lift-off height");
        let impact = at(h, CRUISE_SPEED_MS, sink, 0.0, 0.0);
        // In flight first (the take-off counts impacts after lift-off only).
        let airborne = at(AIRBORNE_HEIGHT_M, CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
        assert!(hull_clearance(&m, &airborne) > 0.0);
        assert_failure(&m, &cfg, &[airborne, impact], Reason::WaterImpact, |c| {
            c.limits.impact_sink_rate_ms += 2.0 * SINK_MARGIN_MS
        });
        let r = last(&m, &cfg, &[impact], false);
        match cfg.kind {
            TaskKind::Takeoff => assert_eq!(r.3, Reason::None, "no impact before lift-off"),
            TaskKind::GroundEffect | TaskKind::Landing => assert_end(&cfg, &r, Reason::WaterImpact),
        }
    }
}

#[test]
fn pitch_limit_ends_anywhere() {
    let m = model();
    for name in TASKS {
        let cfg = task(name);
        for sign in [1.0, -1.0] {
            let theta = sign * (cfg.limits.max_pitch_deg + ANGLE_MARGIN_DEG).to_radians();
            let s = at(dry_height(&m, theta), CRUISE_SPEED_MS, 0.0, theta, 0.0);
            // Relaxing the pitch limit alone must let the state run on: nose-down beyond the
            // nose-dive pitch is allowed out of the water.
            assert_failure(&m, &cfg, &[s], Reason::PitchLimit, |c| {
                c.limits.max_pitch_deg += 2.0 * ANGLE_MARGIN_DEG
            });
        }
    }
}

#[test]
fn leaving_ground_effect_ends_above_the_wing_height_limit() {
    let m = model();
    let span = m.craft.span();
    for name in TASKS {
        let cfg = task(name);
        let limit = cfg.limits.max_wing_height_over_span;
        let wing_at_zero = m.craft.wing_height(0.0, 0.0);
        let h = (limit + HEIGHT_OVER_SPAN_MARGIN) * span - wing_at_zero;
        let s = at(h, CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
        assert!(m.craft.wing_height(h, 0.0) > limit * span);
        assert_failure(&m, &cfg, &[s], Reason::LeftGroundEffect, |c| {
            c.limits.max_wing_height_over_span += 2.0 * HEIGHT_OVER_SPAN_MARGIN
        });
        // Just below the limit the episode runs on.
        let below = at(
            (limit - HEIGHT_OVER_SPAN_MARGIN) * span - wing_at_zero,
            CRUISE_SPEED_MS,
            0.0,
            0.0,
            0.0,
        );
        assert_eq!(
            last(&m, &cfg, &[below], false).3,
            Reason::None,
            "{name}: below the limit"
        );
    }
}

#[test]
fn a_faulted_craft_ends_non_finite() {
    let m = model();
    for name in TASKS {
        let cfg = task(name);
        for s in [
            m.craft.rest_state(),
            at(AIRBORNE_HEIGHT_M, CRUISE_SPEED_MS, 0.0, 0.0, 0.0),
        ] {
            assert!(!last(&m, &cfg, &[s], false).3.is_failure(), "{name}: not faulted");
            let r = last(&m, &cfg, &[s], true);
            assert_end(&cfg, &r, Reason::NonFinite);
        }
    }
}

#[test]
fn the_time_limit_truncates_at_its_step_and_not_before() {
    let m = model();
    for name in TASKS {
        let mut cfg = task(name);
        cfg.time_limit_s = 1.0;
        let steps = (cfg.time_limit_s / EXACT_DT).round() as usize;
        let s = match cfg.kind {
            TaskKind::Takeoff => m.craft.rest_state(),
            TaskKind::GroundEffect | TaskKind::Landing => at(AIRBORNE_HEIGHT_M, CRUISE_SPEED_MS, 0.0, 0.0, 0.0),
        };
        let results = run(&m, &cfg, &vec![s; steps], EXACT_DT, false);
        for (k, r) in results[..steps - 1].iter().enumerate() {
            assert_eq!(r.3, Reason::None, "{name}: step {k}");
            assert!(!r.1 && !r.2);
        }
        assert_end(&cfg, &results[steps - 1], Reason::TimeLimit);
        // The same at the control step, whose sums are not exact.
        let steps = (cfg.time_limit_s / CONTROL_DT).round() as usize;
        let results = run(&m, &cfg, &vec![s; steps], CONTROL_DT, false);
        assert!(results[..steps - 1].iter().all(|r| r.3 == Reason::None), "{name}");
        assert_end(&cfg, &results[steps - 1], Reason::TimeLimit);
    }
}

#[test]
fn staying_on_the_water_in_flight_ends_after_the_contact_limit() {
    let m = model();
    let cfg = task("ground_effect");
    let limit = cfg
        .limits
        .max_water_contact_s
        .expect("the ground-effect task limits contact");
    let wet = at(wet_height(&m, 0.0), CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
    let dry = at(AIRBORNE_HEIGHT_M, CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
    // Contact of exactly the limit is allowed; one step more ends the episode.
    let within = (limit / EXACT_DT).round() as usize;
    let mut states = vec![wet; within + 1];
    let results = run(&m, &cfg, &states, EXACT_DT, false);
    assert!(results[..within].iter().all(|r| r.3 == Reason::None));
    assert_end(&cfg, &results[within], Reason::WaterContact);
    assert!(
        results.iter().all(|r| r.0.water_contact < 0.0),
        "contact is penalised while it lasts"
    );
    // A dry step in between restarts the count.
    states.insert(within / 2, dry);
    let results = run(&m, &cfg, &states, EXACT_DT, false);
    assert!(
        results.iter().all(|r| r.3 == Reason::None),
        "the contact count restarts when dry"
    );
    // Relaxing the limit lets the state run on; the take-off has no contact limit.
    assert_failure_after(&m, &cfg, &vec![wet; within + 1], EXACT_DT, Reason::WaterContact, |c| {
        c.limits.max_water_contact_s = Some(limit + 2.0 * EXACT_DT)
    });
    let takeoff = task("takeoff");
    assert!(takeoff.limits.max_water_contact_s.is_none());
    let results = run(
        &m,
        &takeoff,
        &[vec![dry; 1], vec![wet; 10 * within]].concat(),
        EXACT_DT,
        false,
    );
    assert!(
        results.iter().all(|r| r.3 == Reason::None),
        "no contact limit in the take-off"
    );
}

#[test]
fn success_is_the_takeoff_band_held_long_enough() {
    let m = model();
    let cfg = task("takeoff");
    let band = cfg.target.height_range_m.expect("a take-off band");
    let s = at(0.5 * (band[0] + band[1]), CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
    assert!(hull_clearance(&m, &s) > 0.0);
    let hold = cfg.success.hold_time_s.expect("the take-off holds");
    let n = (hold / CONTROL_DT).round() as usize;
    let r = last(&m, &cfg, &vec![s; n], false);
    assert_end(&cfg, &r, Reason::Success);
}

#[test]
fn failures_are_checked_in_the_documented_order() {
    let m = model();
    for name in TASKS {
        let cfg = task(name);
        let l = &cfg.limits;
        let beyond_pitch = (l.max_pitch_deg + ANGLE_MARGIN_DEG).to_radians();
        let nose_down = -(l.nose_dive_pitch_deg + ANGLE_MARGIN_DEG).to_radians();
        let porpoise_q = (l.porpoising_rate_dps + ANGLE_MARGIN_DEG).to_radians();
        let fast = l.porpoising_min_speed_ms + SPEED_MARGIN_MS;
        let sink = l.impact_sink_rate_ms + SINK_MARGIN_MS;
        let airborne = at(AIRBORNE_HEIGHT_M, CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
        let expect = |states: &[StateVector], faulted: bool, want: Reason| {
            let r = last(&m, &cfg, states, faulted);
            assert_eq!(
                r.3,
                want,
                "{name}: got {} instead of {}",
                reason_name(r.3),
                reason_name(want)
            );
        };
        // Non-finite before the pitch limit.
        let pitched = at(wet_height(&m, -beyond_pitch), 0.0, 0.0, -beyond_pitch, 0.0);
        expect(&[pitched], true, Reason::NonFinite);
        // The pitch limit before the nose-dive (nose down beyond both, in the water).
        expect(&[pitched], false, Reason::PitchLimit);
        // The pitch limit before leaving ground effect.
        let high = (l.max_wing_height_over_span + HEIGHT_OVER_SPAN_MARGIN) * m.craft.span() + AIRBORNE_HEIGHT_M;
        let high_pitched = at(high, CRUISE_SPEED_MS, 0.0, beyond_pitch, 0.0);
        assert!(m.craft.wing_height(high, beyond_pitch) > l.max_wing_height_over_span * m.craft.span());
        expect(&[high_pitched], false, Reason::PitchLimit);
        // The nose-dive before porpoising.
        let dive = at(wet_height(&m, nose_down), fast, 0.0, nose_down, porpoise_q);
        expect(&[dive], false, Reason::NoseDive);
        // Porpoising before the water impact (in flight, the hull wet, sinking fast).
        let level_wet = wet_height(&m, 0.0);
        let porpoise_impact = at(level_wet, fast, sink, 0.0, porpoise_q);
        expect(&[airborne, porpoise_impact], false, Reason::Porpoising);
        // The nose-dive before the water impact.
        let dive_impact = at(wet_height(&m, nose_down), 0.0, sink / nose_down.cos(), nose_down, 0.0);
        expect(&[airborne, dive_impact], false, Reason::NoseDive);
        if let Some(limit) = l.max_water_contact_s {
            // The water impact before the contact limit.
            let wet = at(level_wet, CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
            let steps = (limit / EXACT_DT).round() as usize;
            let mut states = vec![wet; steps];
            states.push(at(level_wet, CRUISE_SPEED_MS, sink, 0.0, 0.0));
            let results = run(&m, &cfg, &states, EXACT_DT, false);
            assert_eq!(results[steps].3, Reason::WaterImpact, "{name}");
        }
    }
    // A failure before success: a faulted craft in the band at the end of its hold.
    let cfg = task("takeoff");
    let band = cfg.target.height_range_m.expect("a take-off band");
    let s = at(0.5 * (band[0] + band[1]), CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
    let n = (cfg.success.hold_time_s.unwrap() / CONTROL_DT).round() as usize;
    let mut ep = episode_at(&m, &cfg, &m.craft.rest_state());
    for _ in 1..n {
        assert_eq!(ep.step(&m, &cfg, &s, [0.0; 2], CONTROL_DT, false).3, Reason::None);
    }
    let r = ep.step(&m, &cfg, &s, [0.0; 2], CONTROL_DT, true);
    assert_end(&cfg, &r, Reason::NonFinite);
    // Success before the time limit: the hold completes at the last step.
    let mut cfg = task("takeoff");
    cfg.time_limit_s = cfg.success.hold_time_s.unwrap();
    let r = last(&m, &cfg, &vec![s; n], false);
    assert_end(&cfg, &r, Reason::Success);
}

#[test]
fn a_failure_drops_the_potential_to_zero() {
    let m = model();
    for name in TASKS {
        let cfg = task(name);
        let airborne = at(AIRBORNE_HEIGHT_M, CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
        let mut ep = episode_at(&m, &cfg, &m.craft.rest_state());
        let (_, _, _, r) = ep.step(&m, &cfg, &airborne, [0.0; 2], CONTROL_DT, false);
        assert_eq!(r, Reason::None);
        let before = ep.potential;
        assert_eq!(before, ep.potential_of(&m, &cfg, &airborne));
        let (terms, terminated, _, _) = ep.step(&m, &cfg, &airborne, [0.0; 2], CONTROL_DT, true);
        assert!(terminated);
        assert_eq!(ep.potential, 0.0, "{name}: Φ of the terminal state");
        assert_eq!(terms.shaping, -before, "{name}: shaping into the terminal state");
    }
}

// ---------------------------------------------------------------------------------------
// 3. Success criteria.
// ---------------------------------------------------------------------------------------

#[test]
fn takeoff_success_needs_the_whole_hold_and_leaving_the_band_restarts_it() {
    let m = model();
    let cfg = task("takeoff");
    let k = &cfg.success;
    let band = cfg.target.height_range_m.expect("a take-off band");
    let hold = k.hold_time_s.unwrap();
    let band_weight = cfg.rewards.band.expect("a band term").weight;
    let inside = at(0.5 * (band[0] + band[1]), CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
    assert!(inside[1] >= LIFTOFF_HEIGHT_M && hull_clearance(&m, &inside) > 0.0);
    let pitch_out = (k.max_pitch_deg.unwrap() + ANGLE_MARGIN_DEG).to_radians();
    let rate_out = (k.max_pitch_rate_dps.unwrap() + ANGLE_MARGIN_DEG).to_radians();
    let outside = [
        (
            "above the band",
            at(band[1] + BAND_MARGIN_M, CRUISE_SPEED_MS, 0.0, 0.0, 0.0),
        ),
        (
            "below the band",
            at(0.5 * (LIFTOFF_HEIGHT_M + band[0]), CRUISE_SPEED_MS, 0.0, 0.0, 0.0),
        ),
        (
            "pitched",
            at(0.5 * (band[0] + band[1]), CRUISE_SPEED_MS, 0.0, pitch_out, 0.0),
        ),
        (
            "pitching",
            at(0.5 * (band[0] + band[1]), CRUISE_SPEED_MS, 0.0, 0.0, rate_out),
        ),
    ];
    let n = (hold / CONTROL_DT).round() as usize;
    for (what, out) in outside {
        assert!(out[1] < band[0] || out[1] > band[1] || out[4] != 0.0 || out[5] != 0.0);
        assert!(hull_clearance(&m, &out) > 0.0, "{what}: dry");
        let mut ep = episode_at(&m, &cfg, &m.craft.rest_state());
        // Half the hold, then out of the band: the hold restarts.
        for _ in 0..n / 2 {
            let (terms, _, _, r) = ep.step(&m, &cfg, &inside, [0.0; 2], CONTROL_DT, false);
            assert_eq!(r, Reason::None);
            assert_eq!(terms.band, band_weight * CONTROL_DT, "the band pays while held");
        }
        assert!(ep.hold > 0.0);
        let (terms, _, _, r) = ep.step(&m, &cfg, &out, [0.0; 2], CONTROL_DT, false);
        assert_eq!(r, Reason::None, "{what}: no end");
        assert_eq!(ep.hold, 0.0, "{what}: leaving the band restarts the hold");
        assert_eq!(terms.band, 0.0, "{what}: no band reward outside");
        // Then the whole hold again: success exactly at its last step, not before.
        for step in 1..=n {
            let r = ep.step(&m, &cfg, &inside, [0.0; 2], CONTROL_DT, false);
            if step < n {
                assert_eq!(r.3, Reason::None, "{what}: success after {step} of {n} steps");
                assert!(ep.hold < hold);
            } else {
                assert!(ep.hold >= hold - GEOMETRY_TOL);
                assert_end(&cfg, &r, Reason::Success);
                assert!(ep.is_success(&cfg, r.3));
            }
        }
    }
    // Floating is neither lift-off nor holding, and a time limit is no take-off success.
    let mut ep = episode_at(&m, &cfg, &m.craft.rest_state());
    let (terms, _, _, r) = ep.step(&m, &cfg, &m.craft.rest_state(), [0.0; 2], CONTROL_DT, false);
    assert_eq!(r, Reason::None);
    assert!(ep.liftoff.is_none() && ep.hold == 0.0 && terms.band == 0.0);
    assert!(!ep.is_success(&cfg, Reason::TimeLimit));
}

#[test]
fn ground_effect_success_is_a_dry_episode_on_target_to_the_time_limit() {
    let m = model();
    let mut cfg = task("ground_effect");
    cfg.time_limit_s = 1.0;
    let rmse = cfg.success.max_height_rmse_m.unwrap();
    let steps = (cfg.time_limit_s / EXACT_DT).round() as usize;
    let band = cfg.target.height_range_m.expect("a take-off band");
    let target = 0.5 * (band[0] + band[1]);
    let episode = |errors: &[f64], wet_step: Option<usize>| -> (Episode, StepResult) {
        let mut ep = Episode::default();
        ep.target_height = target;
        let mut result = None;
        for (k, e) in errors.iter().enumerate() {
            let h = if wet_step == Some(k) {
                wet_height(&m, 0.0)
            } else {
                target + e
            };
            let s = at(h, CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
            let r = ep.step(&m, &cfg, &s, [0.0; 2], EXACT_DT, false);
            if k + 1 < errors.len() {
                assert_eq!(r.3, Reason::None, "step {k}");
                assert!(!ep.is_success(&cfg, r.3), "no success before the end");
            }
            result = Some(r);
        }
        (ep, result.unwrap())
    };
    let alternating = |e: f64| -> Vec<f64> { (0..steps).map(|k| if k % 2 == 0 { e } else { -e }).collect() };
    // On target within the RMS bound, dry: success at the time limit.
    let (ep, r) = episode(&alternating(0.5 * rmse), None);
    assert_end(&cfg, &r, Reason::TimeLimit);
    assert!((ep.height_rmse() - 0.5 * rmse).abs() < RMSE_TOL_M);
    assert!(ep.is_success(&cfg, r.3), "dry and on target");
    // Beyond the RMS bound: no success.
    let (ep, r) = episode(&alternating(1.5 * rmse), None);
    assert_end(&cfg, &r, Reason::TimeLimit);
    assert!(!ep.is_success(&cfg, r.3), "RMS error {} above {rmse}", ep.height_rmse());
    // On target, but touching the water once (too short to end the episode): no success.
    let (ep, r) = episode(&alternating(0.5 * rmse), Some(1));
    assert_end(&cfg, &r, Reason::TimeLimit);
    assert!(ep.height_rmse() <= rmse, "the wet step is not an airborne sample");
    assert!(!ep.is_success(&cfg, r.3), "touched the water");
    // Only the time limit counts.
    let (ep, _) = episode(&alternating(0.5 * rmse), None);
    for reason in [Reason::None, Reason::Success, Reason::PitchLimit, Reason::WaterContact] {
        assert!(!ep.is_success(&cfg, reason), "{}", reason_name(reason));
    }
}

// ---------------------------------------------------------------------------------------
// 3b. The take-off v1: a target drawn per episode and its band, the cost of time on the
//     water, a success bonus that grows with the time left, crashes that never pay.
// ---------------------------------------------------------------------------------------

/// Draws of the v1 start distribution checked for their spread.
const START_DRAWS: usize = 2000;
/// Each drawn range must be covered to within this fraction of its width at both ends.
const SPREAD_FRACTION: f64 = 0.02;

#[test]
fn takeoff_v1_starts_differ_and_stay_inside_the_stated_distribution() {
    let m = model();
    let cfg = task("takeoff_v1");
    let sc = &cfg.start;
    let speeds = sc.speed_range_ms.expect("v1 starts at a drawn speed");
    let targets = cfg.target.height_range_m.expect("a take-off band");
    let rest = m.craft.rest_state();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut t, mut v, mut dh, mut dth) = (vec![], vec![], vec![], vec![]);
    for _ in 0..START_DRAWS {
        let mut ep = Episode::default();
        let s = ep.start(&m, &cfg, sc, &rest, &mut rng);
        t.push(ep.target_height);
        v.push(s[U]);
        dh.push(s[H] - rest[H]);
        dth.push((s[THETA] - rest[THETA]).to_degrees());
    }
    let covers = |what: &str, x: &[f64], lo: f64, hi: f64| {
        let (min, max) = x
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| (a.min(y), b.max(y)));
        let slack = SPREAD_FRACTION * (hi - lo);
        assert!(
            min >= lo - GEOMETRY_TOL && max <= hi + GEOMETRY_TOL,
            "{what}: [{min}, {max}] outside [{lo}, {hi}]"
        );
        assert!(
            min < lo + slack && max > hi - slack,
            "{what}: [{min}, {max}] does not cover [{lo}, {hi}]"
        );
    };
    covers("target height", &t, targets[0], targets[1]);
    covers("start speed", &v, speeds[0], speeds[1]);
    let (a, b) = (sc.height_perturbation_m, sc.pitch_perturbation_deg);
    covers("height perturbation", &dh, -a, a);
    covers("pitch perturbation", &dth, -b, b);
    // v0 keeps its fixed target, the band's middle, and never draws one.
    let v0 = task("takeoff");
    let mut ep = Episode::default();
    ep.start(&m, &v0, &v0.start, &rest, &mut rng);
    let band = v0.target.height_range_m.expect("a take-off band");
    assert_eq!(ep.target_height, 0.5 * (band[0] + band[1]));
}

/// Airborne starts drawn, of the take-off's reverse curriculum; their share must lie within
/// this many binomial standard deviations of the fraction asked for.
const SHARE_SIGMAS: f64 = 4.0;

#[test]
fn takeoff_airborne_starts_are_trimmed_near_the_target_in_the_share_asked_for() {
    let m = model();
    let mut cfg = task("takeoff_v1");
    let (fraction, speeds, offset) = (0.3, [37.0, 42.0], 0.2);
    let sc = StartConfig {
        airborne: Some(AirborneStart {
            fraction,
            speed_range_ms: speeds,
            height_offset_m: offset,
        }),
        ..cfg.start.clone()
    };
    sc.validate(cfg.kind).expect("a valid airborne start");
    let rest = m.craft.rest_state();
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut airborne = 0;
    for _ in 0..START_DRAWS {
        let mut ep = Episode::default();
        let s = ep.start(&m, &cfg, &sc, &rest, &mut rng);
        if !ep.trimmed_start {
            assert!(
                s[H] - rest[H] <= sc.height_perturbation_m + GEOMETRY_TOL,
                "a water start"
            );
            continue;
        }
        airborne += 1;
        let airspeed = s[U].hypot(s[wise_core::state::W]);
        assert!(
            airspeed >= speeds[0] - 0.5 && airspeed <= speeds[1] + 0.5,
            "airspeed {airspeed}"
        );
        let dh = (s[H] - ep.target_height).abs();
        assert!(
            dh <= offset + sc.height_perturbation_m + GEOMETRY_TOL,
            "{dh} m off the target"
        );
        assert!(hull_clearance(&m, &s) > 0.0, "the hull clear of the water");
    }
    let n = START_DRAWS as f64;
    let share = airborne as f64 / n;
    let sigma = (fraction * (1.0 - fraction) / n).sqrt();
    assert!(
        (share - fraction).abs() < SHARE_SIGMAS * sigma,
        "share {share} for {fraction}"
    );
    // Only the take-off takes them: the trimmed tasks start airborne anyway.
    cfg = task("ground_effect");
    let err = StartConfig {
        airborne: sc.airborne.clone(),
        ..cfg.start.clone()
    }
    .validate(cfg.kind)
    .expect_err("refused");
    assert!(err.to_string().contains("start.airborne"), "{err}");
    // A bad fraction is named.
    let mut bad = sc.clone();
    bad.airborne.as_mut().unwrap().fraction = 1.5;
    let err = bad.validate(TaskKind::Takeoff).expect_err("refused");
    assert!(err.to_string().contains("start.airborne.fraction"), "{err}");
}

#[test]
fn an_airborne_take_off_start_holding_its_trim_succeeds_after_the_hold() {
    // Unperturbed airborne starts at the target: the trim's controls, held, keep the craft in
    // the band at the success attitude, so every episode succeeds once the hold time is up.
    // From 40 m/s: slower, wise18 trims nose-up beyond the 6 deg of the success attitude at
    // the top of the band (6.2 deg at 2.46 m and 37-38 m/s).
    let mut cfg = task("takeoff_v1");
    cfg.start = StartConfig {
        height_perturbation_m: 0.0,
        pitch_perturbation_deg: 0.0,
        pitch_rate_perturbation_dps: 0.0,
        airborne: Some(AirborneStart {
            fraction: 1.0,
            speed_range_ms: [40.0, 42.0],
            height_offset_m: 0.0,
        }),
        ..cfg.start.clone()
    };
    let n = 8;
    let m = model();
    let mut b = batch(&cfg, n, 1, 5, AutoReset::Disabled);
    b.reset(None, None).unwrap();
    let trims: Vec<[f64; 2]> = b
        .states()
        .iter()
        .map(|s| {
            assert!(hull_clearance(&m, s) > 0.0, "airborne");
            let c = Controls::new(s[wise_core::state::THROTTLE], s[wise_core::state::ELEVATOR]);
            controls_to_action(&m, &c)
        })
        .collect();
    let hold = (cfg.success.hold_time_s.unwrap() / b.control_dt()).round() as usize;
    for k in 0..hold {
        b.step(&trims).unwrap();
        for (i, o) in b.outputs().enumerate() {
            let ended = k + 1 == hold;
            assert_eq!(o.success, ended, "craft {i} step {k}: success only once the hold is up");
            assert_eq!(o.terminated, ended, "craft {i} step {k}");
        }
    }
}

#[test]
fn takeoff_v1_success_is_its_target_band_held_and_pays_for_the_time_left() {
    let m = model();
    let cfg = task("takeoff_v1");
    let tol = cfg.target.height_tolerance_m.expect("v1 settles at a drawn target");
    let bonus = cfg.rewards.success.expect("a success bonus");
    assert!(bonus.per_second_left > 0.0, "sooner pays");
    let hold = cfg.success.hold_time_s.unwrap();
    let n = (hold / CONTROL_DT).round() as usize;
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..8 {
        let mut ep = Episode::default();
        ep.start(&m, &cfg, &cfg.start, &m.craft.rest_state(), &mut rng);
        let target = ep.target_height;
        // Just inside the band: success after the whole hold, with the bonus for the time left.
        let inside = at(target + 0.9 * tol, CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
        assert!(hull_clearance(&m, &inside) > 0.0);
        let mut last = None;
        for k in 0..n {
            let r = ep.step(&m, &cfg, &inside, [0.0; 2], CONTROL_DT, false);
            if k + 1 < n {
                assert_eq!(r.3, Reason::None);
            }
            last = Some(r);
        }
        let r = last.unwrap();
        assert_end(&cfg, &r, Reason::Success);
        let expected = bonus.weight + bonus.per_second_left * (cfg.time_limit_s - ep.t);
        assert!(
            (r.0.success - expected).abs() < SUM_TOL,
            "bonus {} against {expected}",
            r.0.success
        );
        // Just outside it, dry and level: never.
        let mut ep2 = Episode::default();
        ep2.target_height = target;
        let outside = at(target - 1.1 * tol, CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
        assert!(hull_clearance(&m, &outside) > 0.0);
        for _ in 0..3 * n {
            assert_eq!(
                ep2.step(&m, &cfg, &outside, [0.0; 2], CONTROL_DT, false).3,
                Reason::None
            );
        }
    }
}

#[test]
fn takeoff_v1_charges_every_second_on_the_water_and_a_crash_the_time_it_cuts_short() {
    let m = model();
    let cfg = task("takeoff_v1");
    let wet_cost = cfg.rewards.hull_wet.expect("v1 charges time on the water");
    let wet = wet_cost.weight;
    let crash = cfg.rewards.crash.expect("a crash penalty");
    assert!(
        crash.per_second_left >= wet,
        "a crash must cost at least the time on the water it saves"
    );
    // Floating at rest from the first step: charged, and counted in the summary.
    let rest = m.craft.rest_state();
    let mut ep = episode_at(&m, &cfg, &rest);
    let steps = 40;
    for _ in 0..steps {
        let (terms, _, _, r) = ep.step(&m, &cfg, &rest, [0.0; 2], EXACT_DT, false);
        assert_eq!(r, Reason::None);
        assert_eq!(terms.hull_wet, -wet * EXACT_DT);
        assert_eq!(terms.water_contact, 0.0, "v1 has no in-flight contact term");
    }
    let wet_time = ep.summary()[summary_entry("wet_time")];
    assert!((wet_time - steps as f64 * EXACT_DT).abs() < GEOMETRY_TOL);
    // Under way the charge falls with speed, to (1 - speed_relief) of it at the target speed
    // and above, and never lower.
    let relief = wet_cost.speed_relief;
    assert!(relief > 0.0 && relief < 1.0);
    let v_full = cfg.target.speed_ms;
    let mut last_rate = wet;
    for v in [0.25 * v_full, 0.5 * v_full, v_full, 1.5 * v_full] {
        let s = at(wet_height(&m, 0.0), v, 0.0, 0.0, 0.0);
        let mut e = episode_at(&m, &cfg, &s);
        let (terms, _, _, _) = e.step(&m, &cfg, &s, [0.0; 2], EXACT_DT, false);
        let rate = -terms.hull_wet / EXACT_DT;
        let expected = wet * (1.0 - relief * (v / v_full).min(1.0));
        assert!(
            (rate - expected).abs() < SUM_TOL,
            "at {v} m/s: {rate} against {expected}"
        );
        assert!(rate <= last_rate && rate >= (1.0 - relief) * wet - SUM_TOL);
        last_rate = rate;
    }
    // Dry: no charge.
    let dry = at(AIRBORNE_HEIGHT_M, CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
    let (terms, _, _, _) = ep.step(&m, &cfg, &dry, [0.0; 2], EXACT_DT, false);
    assert_eq!(terms.hull_wet, 0.0);
    // A crash at time t costs its weight plus the time left: ending early on purpose costs
    // more than floating to the limit.
    let (terms, terminated, _, r) = ep.step(&m, &cfg, &dry, [0.0; 2], EXACT_DT, true);
    assert!(terminated && r == Reason::NonFinite);
    let expected = -(crash.weight + crash.per_second_left * (cfg.time_limit_s - ep.t));
    assert!((terms.crash - expected).abs() < SUM_TOL);
    let floating_on = -wet * (cfg.time_limit_s - ep.t);
    assert!(terms.crash < floating_on);
}

#[test]
fn a_drawn_target_potential_ignores_height_while_wet_and_peaks_at_the_target() {
    // The shipped v1 pays no potential; a task file with a drawn target that does gets this one.
    let m = model();
    let mut cfg = task("takeoff_v1");
    cfg.rewards.shaping.weight = 10.0;
    let w = cfg.rewards.shaping.weight;
    let ep = episode_at(&m, &cfg, &m.craft.rest_state());
    let target = ep.target_height;
    // Beyond the speed at which the speed part is full, whatever the pitch.
    let fast = 1.2 * cfg.target.speed_ms;
    // Planing high on the hump: only the speed part counts.
    let wet = at(wet_height(&m, 0.07), fast, 0.0, 0.07, 0.0);
    assert!(wet[H] > m.craft.static_float.height);
    assert!((ep.potential_of(&m, &cfg, &wet) - 0.5 * w).abs() < SUM_TOL);
    // Clear of the water at the target and at speed: the whole weight; above or below, less.
    let on = at(target, fast, 0.0, 0.0, 0.0);
    assert!((ep.potential_of(&m, &cfg, &on) - w).abs() < SUM_TOL);
    for dh in [-0.3, 0.3] {
        let off = at(target + dh, fast, 0.0, 0.0, 0.0);
        assert!(hull_clearance(&m, &off) > 0.0);
        assert!(ep.potential_of(&m, &cfg, &off) < w - 0.1 * w * dh.abs() / target);
    }
}

#[test]
fn the_takeoff_charges_the_height_error_only_airborne_and_less_than_the_water() {
    let m = model();
    let cfg = task("takeoff_v1");
    let p = cfg.rewards.height_error.expect("v1 charges the height error");
    let wet = cfg.rewards.hull_wet.unwrap();
    // Airborne, however far off the target, costs less per second than any second on the water.
    assert!(p.weight * p.cap < wet.weight * (1.0 - wet.speed_relief));
    let mut ep = episode_at(&m, &cfg, &m.craft.rest_state());
    let float = m.craft.rest_state();
    let (terms, _, _, _) = ep.step(&m, &cfg, &float, [0.0; 2], CONTROL_DT, false);
    assert_eq!(terms.height_error, 0.0, "on the water");
    let off = at(ep.target_height + 0.5, CRUISE_SPEED_MS, 0.0, 0.0, 0.0);
    assert!(hull_clearance(&m, &off) > 0.0 && off[H] >= LIFTOFF_HEIGHT_M);
    let (terms, _, _, _) = ep.step(&m, &cfg, &off, [0.0; 2], CONTROL_DT, false);
    assert!((terms.height_error - p.over(0.5, CONTROL_DT)).abs() < SUM_TOL && terms.height_error < 0.0);
}

#[test]
fn the_target_tolerance_and_per_second_terms_are_validated() {
    let v1 = include_str!("../tasks/takeoff_v1.toml");
    let ge = include_str!("../tasks/ground_effect.toml");
    let e = TaskConfig::from_toml_str(
        &ge.replace("max_offset_m = 0.3", "max_offset_m = 0.3\nheight_tolerance_m = 0.1"),
        "t",
    )
    .unwrap_err();
    assert!(e.to_string().contains("target.height_tolerance_m"), "{e}");
    for (from, to, field) in [
        (
            "height_tolerance_m = 0.1",
            "height_tolerance_m = -0.1",
            "target.height_tolerance_m",
        ),
        (
            "crash = { weight = 5.0, per_second_left = 1.0 }",
            "crash = { weight = 5.0, per_second_left = -1.0 }",
            "rewards.crash.per_second_left",
        ),
        (
            "weight = 50.0, per_second_left = 1.0",
            "weight = 50.0, per_second_left = nan",
            "rewards.success.per_second_left",
        ),
        (
            "hull_wet = { weight = 1.0,",
            "hull_wet = { weight = -1.0,",
            "rewards.hull_wet.weight",
        ),
        (
            "speed_relief = 0.5",
            "speed_relief = 1.0",
            "rewards.hull_wet.speed_relief",
        ),
    ] {
        assert!(v1.contains(from), "{from}");
        let e = TaskConfig::from_toml_str(&v1.replace(from, to), "t").unwrap_err();
        assert!(e.to_string().contains(field), "{field}: {e}");
    }
}

// ---------------------------------------------------------------------------------------
// 2. Shaping telescopes over whole episodes of the task batch.
// ---------------------------------------------------------------------------------------

/// A fixed, varied action for craft `i` at step `k`.
fn fixed_action(i: usize, k: usize) -> [f64; 2] {
    let t = k as f64 * CONTROL_DT;
    match i % 4 {
        0 => [1.0, 0.0],
        1 => [1.0, if t < 40.0 { 0.1 } else { -1.0 }], // lift off, then pull up past the pitch limit
        2 => [-1.0, 0.3],
        _ => [(0.7 * t).sin(), 0.4 * (1.3 * t).cos()],
    }
}

fn term(name: &str) -> usize {
    TERM_NAMES.iter().position(|n| *n == name).expect("a term of that name")
}

fn summary_entry(name: &str) -> usize {
    EPISODE_NAMES
        .iter()
        .position(|n| *n == name)
        .expect("an entry of that name")
}

/// What one craft's first episode produced.
#[derive(Debug, Default)]
struct EpisodeTrace {
    potentials: Vec<f64>,
    shaping: Vec<f64>,
    rewards: Vec<f64>,
    terminated: bool,
    summary: Vec<f64>,
}

fn first_episodes(preset: &str, cfg: &TaskConfig, n: usize) -> Vec<EpisodeTrace> {
    let mut b = TaskBatch::new(
        model_of(preset),
        cfg.clone(),
        BatchConfig {
            num_craft: n,
            seed: 3,
            num_threads: Some(1),
            ..BatchConfig::default()
        },
        AutoReset::Disabled,
    )
    .expect("task batch");
    b.reset(None, None).unwrap();
    let mut traces: Vec<EpisodeTrace> = b
        .outputs()
        .map(|o| EpisodeTrace {
            potentials: vec![o.potential],
            ..EpisodeTrace::default()
        })
        .collect();
    let mut done = vec![false; n];
    let max_steps = (cfg.time_limit_s / b.control_dt()).ceil() as usize + 1;
    let shaping = term("shaping");
    for k in 0..max_steps {
        if done.iter().all(|&d| d) {
            break;
        }
        let actions: Vec<[f64; 2]> = (0..n).map(|i| fixed_action(i, k)).collect();
        b.step(&actions).unwrap();
        for (i, o) in b.outputs().enumerate() {
            if done[i] {
                continue;
            }
            let sum: f64 = o.terms.iter().sum();
            assert!(
                (o.reward - sum).abs() <= SUM_TOL,
                "{preset} {:?} craft {i} step {k}: reward {} ≠ Σ terms {sum}",
                cfg.kind,
                o.reward
            );
            let tr = &mut traces[i];
            tr.potentials.push(o.potential);
            tr.shaping.push(o.terms[shaping]);
            tr.rewards.push(o.reward);
            if o.terminated || o.truncated {
                done[i] = true;
                tr.terminated = o.terminated;
                tr.summary = o.episode.to_vec();
            }
        }
    }
    assert!(done.iter().all(|&d| d), "every episode ended within its time limit");
    traces
}

#[test]
fn shaping_telescopes_over_whole_episodes() {
    const N: usize = 4;
    for preset in PRESETS {
        for name in TASKS {
            let base = task(name);
            let (mut terminated, mut truncated, mut worst) = (0, 0, 0.0f64);
            // Whole episodes at the task's discount and undiscounted, and short ones (a 2 s limit)
            // so that some episodes of every task end by truncation.
            let runs = [
                (base.shaping_gamma, base.time_limit_s),
                (1.0, base.time_limit_s),
                (base.shaping_gamma, 2.0),
                (1.0, 2.0),
            ];
            for (gamma, limit) in runs {
                let mut cfg = base.clone();
                cfg.shaping_gamma = gamma;
                cfg.time_limit_s = limit;
                for (i, tr) in first_episodes(preset, &cfg, N).iter().enumerate() {
                    let what = format!("{preset} {name} γ = {gamma}, limit {limit} s, craft {i}");
                    let phi = &tr.potentials;
                    let steps = tr.shaping.len();
                    assert!(steps > 0);
                    // Σ_t (γΦ_{t+1} − Φ_t) from the reported potentials, step by step and summed.
                    let from_potentials: f64 = (0..steps).map(|t| gamma * phi[t + 1] - phi[t]).sum();
                    let total: f64 = tr.shaping.iter().sum();
                    if gamma == 1.0 {
                        worst = worst.max((total - (phi[steps] - phi[0])).abs());
                    }
                    assert!(
                        (total - from_potentials).abs() <= TELESCOPE_TOL,
                        "{what}: Σ shaping {total} vs {from_potentials}"
                    );
                    // Discounted: Σ_t γ^t F_t = γ^T Φ_T − Φ_0.
                    let mut discount = 1.0;
                    let mut discounted = 0.0;
                    for f in &tr.shaping {
                        discounted += discount * f;
                        discount *= gamma;
                    }
                    let expected = discount * phi[steps] - phi[0];
                    assert!(
                        (discounted - expected).abs() <= TELESCOPE_TOL,
                        "{what}: Σ γ^t F_t = {discounted} vs γ^T Φ_T − Φ_0 = {expected}"
                    );
                    if gamma == 1.0 {
                        assert!(
                            (total - (phi[steps] - phi[0])).abs() <= TELESCOPE_TOL,
                            "{what}: Σ shaping {total} vs Φ_T − Φ_0 = {}",
                            phi[steps] - phi[0]
                        );
                    }
                    if tr.terminated {
                        assert_eq!(phi[steps], 0.0, "{what}: Φ_T = 0 at a terminal state");
                        terminated += 1;
                    } else {
                        truncated += 1;
                    }
                    let ret: f64 = tr.rewards.iter().sum();
                    assert!((tr.summary[summary_entry("return")] - ret).abs() <= SUM_TOL * steps as f64);
                    assert_eq!(tr.summary[summary_entry("length")], steps as f64, "{what}");
                }
            }
            eprintln!("{preset} {name}: {terminated} terminated, {truncated} truncated, telescoping error {worst:e}");
            assert!(terminated > 0 && truncated > 0, "{preset} {name}: both ends exercised");
        }
    }
}

#[test]
fn shaping_telescopes_across_autoresets() {
    const N: usize = 4;
    const STEPS: usize = 150;
    let shaping = term("shaping");
    for name in TASKS {
        for mode in [AutoReset::NextStep, AutoReset::SameStep] {
            let mut cfg = task(name);
            cfg.time_limit_s = 2.0;
            cfg.shaping_gamma = 1.0;
            let mut b = batch(&cfg, N, 1, 12, mode);
            b.reset(None, None).unwrap();
            // Per craft: Φ at the start of its current episode and the shaping summed since.
            let mut phi0: Vec<f64> = b.outputs().map(|o| o.potential).collect();
            let mut sum = [0.0; N];
            let mut ended = 0;
            for k in 0..STEPS {
                let actions: Vec<[f64; 2]> = (0..N).map(|i| fixed_action(i, k)).collect();
                b.step(&actions).unwrap();
                for (i, o) in b.outputs().enumerate() {
                    let what = format!("{name} {mode:?} craft {i} step {k}");
                    assert_eq!(
                        o.potential.to_bits(),
                        b.episode(i).potential.to_bits(),
                        "{what}: Φ reported"
                    );
                    if mode == AutoReset::NextStep && o.reset {
                        // The reset step: no reward, no end, Φ of the new start.
                        assert!(o.reward == 0.0 && o.terms.iter().all(|&t| t == 0.0), "{what}");
                        assert!(!o.terminated && !o.truncated, "{what}");
                        phi0[i] = o.potential;
                        sum[i] = 0.0;
                        continue;
                    }
                    sum[i] += o.terms[shaping];
                    if !(o.terminated || o.truncated) {
                        assert!(!o.reset, "{what}");
                        assert_eq!(o.final_potential.to_bits(), o.potential.to_bits(), "{what}");
                        continue;
                    }
                    let last = match mode {
                        AutoReset::SameStep => o.final_potential,
                        _ => o.potential,
                    };
                    if o.terminated {
                        assert_eq!(last, 0.0, "{what}: Φ_T = 0 at a terminal state");
                    }
                    assert!(
                        (sum[i] - (last - phi0[i])).abs() <= TELESCOPE_TOL,
                        "{what}: Σ shaping {} vs Φ_T − Φ_0 = {}",
                        sum[i],
                        last - phi0[i]
                    );
                    ended += 1;
                    if mode == AutoReset::SameStep {
                        assert!(o.reset, "{what}: SAME_STEP resets at the end");
                        phi0[i] = o.potential;
                        sum[i] = 0.0;
                    }
                }
            }
            assert!(ended >= 2 * N, "{name} {mode:?}: several episodes per craft ({ended})");
        }
    }
}

// ---------------------------------------------------------------------------------------
// 4. Determinism and composition.
// ---------------------------------------------------------------------------------------

/// Every field of an output, as bits.
fn output_bits(o: &CraftOutput) -> Vec<u64> {
    let scalars = [o.reward, o.potential, o.final_potential];
    let floats = o
        .obs
        .iter()
        .chain(&o.terms)
        .chain(&o.episode)
        .chain(&o.final_obs)
        .chain(&scalars);
    let mut bits: Vec<u64> = floats.map(|x| x.to_bits()).collect();
    bits.extend([
        u64::from(o.terminated),
        u64::from(o.truncated),
        u64::from(o.reason),
        u64::from(o.success),
        u64::from(o.reset),
    ]);
    bits
}

fn state_bits(s: &StateVector) -> Vec<u64> {
    s.iter().map(|x| x.to_bits()).collect()
}

/// The states and outputs of craft `i`, as bits.
fn craft_bits(b: &TaskBatch, i: usize) -> (Vec<u64>, Vec<u64>) {
    (
        state_bits(&b.states()[i]),
        output_bits(b.outputs().nth(i).expect("craft index")),
    )
}

fn batch_bits(b: &TaskBatch) -> Vec<(Vec<u64>, Vec<u64>)> {
    (0..b.len()).map(|i| craft_bits(b, i)).collect()
}

/// The whole snapshot of a batch as bytes (bit-exact, NaN-safe).
fn snapshot_bytes(b: &TaskBatch) -> Vec<u8> {
    let snap = b.snapshot(None).unwrap();
    wise_core::snapshot::encode("test", 0, &snap).unwrap()
}

fn batch(cfg: &TaskConfig, n: usize, threads: usize, seed: u64, mode: AutoReset) -> TaskBatch {
    TaskBatch::new(
        model(),
        cfg.clone(),
        BatchConfig {
            num_craft: n,
            num_threads: Some(threads),
            seed,
            ..BatchConfig::default()
        },
        mode,
    )
    .expect("task batch")
}

/// A short episode so that autoresets happen within a few steps.
fn short(name: &str) -> TaskConfig {
    let mut cfg = task(name);
    cfg.time_limit_s = 0.5;
    cfg
}

fn random_actions(rng: &mut ChaCha8Rng, n: usize) -> Vec<[f64; 2]> {
    (0..n)
        .map(|_| [rng.random_range(-1.0..=1.0), rng.random_range(-1.0..=1.0)])
        .collect()
}

#[test]
fn outputs_do_not_depend_on_the_thread_count() {
    const N: usize = 100;
    const STEPS: usize = 50;
    for name in TASKS {
        for mode in [AutoReset::NextStep, AutoReset::SameStep] {
            let cfg = short(name);
            let mut one = batch(&cfg, N, 1, 5, mode);
            let mut two = batch(&cfg, N, 2, 5, mode);
            assert_eq!((one.num_threads(), two.num_threads()), (1, 2));
            one.reset(None, None).unwrap();
            two.reset(None, None).unwrap();
            assert_eq!(batch_bits(&one), batch_bits(&two), "{name} {mode:?}: after reset");
            let mut rng = ChaCha8Rng::seed_from_u64(17);
            let mut resets = 0;
            for k in 0..STEPS {
                let a = random_actions(&mut rng, N);
                one.step(&a).unwrap();
                two.step(&a).unwrap();
                assert_eq!(batch_bits(&one), batch_bits(&two), "{name} {mode:?}: step {k}");
                resets += one.outputs().filter(|o| o.reset).count();
            }
            assert!(resets >= N, "{name} {mode:?}: the autoresets were exercised");
            assert_eq!(snapshot_bytes(&one), snapshot_bytes(&two), "{name} {mode:?}: snapshots");
        }
    }
}

#[test]
fn a_seeded_craft_does_not_depend_on_its_batch() {
    const N: usize = 5;
    const STEPS: usize = 30;
    let seeds: Vec<Option<u64>> = (0..N as u64).map(|i| Some(1000 + 7 * i)).collect();
    for name in TASKS {
        let cfg = short(name);
        let mut many = batch(&cfg, N, 1, 1, AutoReset::SameStep);
        many.reset(Some(&seeds), None).unwrap();
        let mut singles: Vec<TaskBatch> = seeds
            .iter()
            .map(|&seed| {
                let mut b = batch(&cfg, 1, 1, 99, AutoReset::SameStep);
                b.reset(Some(&[seed]), None).unwrap();
                b
            })
            .collect();
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for k in 0..=STEPS {
            for (i, single) in singles.iter().enumerate() {
                assert_eq!(
                    craft_bits(&many, i),
                    craft_bits(single, 0),
                    "{name}: craft {i} step {k}"
                );
                assert_eq!(many.episode(i), single.episode(0), "{name}: episode {i} step {k}");
            }
            let a = random_actions(&mut rng, N);
            many.step(&a).unwrap();
            for (i, single) in singles.iter_mut().enumerate() {
                single.step(&a[i..=i]).unwrap();
            }
        }
        let first: Vec<_> = (0..N).map(|i| craft_bits(&many, i).0).collect();
        assert!(first.windows(2).all(|w| w[0] != w[1]), "{name}: the seeds differ");
    }
}

#[test]
fn snapshots_continue_bit_identically_across_autoresets() {
    const N: usize = 3;
    const AFTER: usize = 25;
    for name in TASKS {
        for mode in [AutoReset::NextStep, AutoReset::SameStep] {
            let cfg = short(name);
            let mut b = batch(&cfg, N, 1, 8, mode);
            b.reset(None, None).unwrap();
            let mut rng = ChaCha8Rng::seed_from_u64(21);
            // Step up to the step where the first episodes end: the snapshot holds them
            // ending (NEXT_STEP: with their reset pending).
            loop {
                b.step(&random_actions(&mut rng, N)).unwrap();
                if b.outputs().any(|o| o.terminated || o.truncated) {
                    break;
                }
            }
            let snap = b.snapshot(None).unwrap();
            let bytes = snapshot_bytes(&b);
            let actions: Vec<Vec<[f64; 2]>> = (0..AFTER).map(|_| random_actions(&mut rng, N)).collect();
            let play = |b: &mut TaskBatch| -> Vec<Vec<(Vec<u64>, Vec<u64>)>> {
                actions
                    .iter()
                    .map(|a| {
                        b.step(a).unwrap();
                        batch_bits(b)
                    })
                    .collect()
            };
            let first = play(&mut b);
            let resets: usize = first.iter().flatten().filter(|(_, o)| o[o.len() - 1] == 1).count();
            assert!(resets >= N, "{name} {mode:?}: autoresets after the snapshot");
            b.restore(&snap, None).unwrap();
            assert_eq!(snapshot_bytes(&b), bytes, "{name} {mode:?}: restored");
            let again = play(&mut b);
            assert_eq!(first, again, "{name} {mode:?}: continued after restore");
            // Into a fresh batch of the same configuration.
            let mut fresh = batch(&cfg, N, 2, 0, mode);
            fresh.restore(&snap, None).unwrap();
            assert_eq!(
                snapshot_bytes(&fresh),
                bytes,
                "{name} {mode:?}: restored into a fresh batch"
            );
            assert_eq!(play(&mut fresh), first, "{name} {mode:?}: a fresh batch continues");
        }
    }
}

#[test]
fn a_one_craft_snapshot_restored_into_several_makes_them_identical() {
    const N: usize = 5;
    const SOURCE: usize = 2;
    for name in TASKS {
        let cfg = short(name);
        let mut b = batch(&cfg, N, 1, 13, AutoReset::NextStep);
        b.reset(None, None).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for _ in 0..7 {
            b.step(&random_actions(&mut rng, N)).unwrap();
        }
        let others: Vec<usize> = (0..N).filter(|&i| i != SOURCE).collect();
        assert!(others.iter().any(|&i| craft_bits(&b, i) != craft_bits(&b, SOURCE)));
        let snap = b.snapshot(Some(&[SOURCE])).unwrap();
        b.restore(&snap, Some(&others)).unwrap();
        let same = |b: &TaskBatch, k: usize| {
            for i in 0..N {
                assert_eq!(craft_bits(b, i), craft_bits(b, SOURCE), "{name}: craft {i} step {k}");
                assert_eq!(b.episode(i), b.episode(SOURCE), "{name}: episode {i} step {k}");
            }
        };
        same(&b, 0);
        // The same actions keep them identical, through their autoresets (streams copied).
        let mut resets = 0;
        for k in 1..=25 {
            let a = random_actions(&mut rng, 1)[0];
            b.step(&[a; N]).unwrap();
            same(&b, k);
            resets += usize::from(b.outputs().nth(SOURCE).unwrap().reset);
        }
        assert!(resets >= 1, "{name}: an autoreset happened");
    }
}

// ---------------------------------------------------------------------------------------
// 5. Interruption.
// ---------------------------------------------------------------------------------------

/// Physics steps per control step large enough that a few craft need several blocks.
const LONG_SUBSTEPS: usize = 10_000;
/// A physics step that keeps a control step of [`LONG_SUBSTEPS`] at 1 s.
const LONG_DT: f64 = 1e-4;
/// Craft in the interruption tests.
const LONG_CRAFT: usize = 8;

fn long_config(seed: u64) -> BatchConfig {
    BatchConfig {
        num_craft: LONG_CRAFT,
        dt: LONG_DT,
        substeps: LONG_SUBSTEPS,
        num_threads: Some(2),
        seed,
    }
}

#[test]
fn an_interrupted_task_step_changes_nothing() {
    let per_block = WORK_PER_BLOCK / LONG_SUBSTEPS;
    assert!(LONG_CRAFT > per_block, "several blocks");
    let blocks = LONG_CRAFT.div_ceil(per_block);
    for name in TASKS {
        for mode in [AutoReset::NextStep, AutoReset::SameStep] {
            // Episodes of one control step: every step ends them, and the resets (which draw
            // from the craft's streams) happen inside the interrupted blocks too.
            let mut cfg = task(name);
            cfg.time_limit_s = LONG_DT * LONG_SUBSTEPS as f64;
            let new = || TaskBatch::new(model(), cfg.clone(), long_config(6), mode).unwrap();
            let mut b = new();
            b.reset(None, None).unwrap();
            for k in 0..2 {
                let what = format!("{name} {mode:?} step {k}");
                let actions: Vec<[f64; 2]> = (0..LONG_CRAFT).map(|i| fixed_action(i, k)).collect();
                let states = b.states().to_vec();
                let (bits, bytes) = (batch_bits(&b), snapshot_bytes(&b));
                let snap = b.snapshot(None).unwrap();
                let mut calls = 0;
                let mut stop = || {
                    calls += 1;
                    true
                };
                let r = b.step_interruptible(&actions, Some(&mut stop));
                assert!(matches!(r, Err(WiseError::Interrupted)), "{what}: {r:?}");
                assert_eq!(calls, 1, "{what}: asked once, after the first block");
                assert_eq!(b.states(), &states[..], "{what}: states as before");
                assert_eq!(batch_bits(&b), bits, "{what}: outputs as before");
                assert_eq!(
                    snapshot_bytes(&b),
                    bytes,
                    "{what}: snapshot (streams, episodes) as before"
                );
                // Not interrupted, it is a plain step.
                let mut plain = new();
                plain.restore(&snap, None).unwrap();
                plain.step(&actions).unwrap();
                let mut calls = 0;
                let mut go_on = || {
                    calls += 1;
                    false
                };
                b.step_interruptible(&actions, Some(&mut go_on)).unwrap();
                assert_eq!(calls, blocks - 1, "{what}: asked between blocks");
                assert_eq!(batch_bits(&b), batch_bits(&plain), "{what}: uninterrupted = plain step");
                assert_eq!(snapshot_bytes(&b), snapshot_bytes(&plain), "{what}");
                assert_ne!(batch_bits(&b), bits, "{what}: the step was taken");
                let resets = b.outputs().filter(|o| o.reset).count();
                let expected = match (mode, k) {
                    (AutoReset::NextStep, 0) => 0,
                    _ => LONG_CRAFT,
                };
                assert_eq!(resets, expected, "{what}: resets in the step");
            }
        }
    }
}

#[test]
fn an_interrupted_rollout_stops_every_craft_at_the_same_step() {
    const STEPS: usize = 2;
    let n = LONG_CRAFT;
    assert!(n * LONG_SUBSTEPS > WORK_PER_BLOCK / 2, "one step per chunk");
    let engine = || {
        let mut e = BatchEngine::new(model(), long_config(9)).unwrap();
        e.reset_sampled(None).unwrap();
        e
    };
    let controls: Vec<Controls> = (0..STEPS * n)
        .map(|j| {
            let a = fixed_action(j % n, j / n);
            Controls::new(0.5 * (a[0] + 1.0), 0.1 * a[1])
        })
        .collect();
    let rows = (STEPS + 1) * n * STATE_DIM;
    // Uninterrupted, with and without the question.
    let mut plain = engine();
    let mut expected = vec![0.0; rows];
    plain.rollout_into(&controls, STEPS, &mut expected, None).unwrap();
    let mut asked = engine();
    let mut out = vec![0.0; rows];
    let mut calls = 0;
    let mut go_on = || {
        calls += 1;
        false
    };
    asked
        .rollout_into(&controls, STEPS, &mut out, Some(&mut go_on))
        .unwrap();
    assert_eq!(calls, STEPS - 1, "asked between chunks of one step");
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&out), bits(&expected), "uninterrupted = plain rollout");
    assert_eq!(asked.states(), plain.states());
    // Interrupted at the first question: every craft after the first step, as written.
    let mut cut = engine();
    let mut out = vec![f64::NAN; rows];
    let mut stop = || true;
    let r = cut.rollout_into(&controls, STEPS, &mut out, Some(&mut stop));
    assert!(matches!(r, Err(WiseError::Interrupted)), "{r:?}");
    let row = |v: &[f64], k: usize, i: usize| v[(k * n + i) * STATE_DIM..(k * n + i + 1) * STATE_DIM].to_vec();
    for i in 0..n {
        let s = cut.states()[i];
        assert_eq!(
            bits(s.as_slice()),
            bits(&row(&out, 1, i)),
            "craft {i} at the output row of step 1"
        );
        assert_eq!(
            bits(&row(&out, 1, i)),
            bits(&row(&expected, 1, i)),
            "craft {i}: the same step 1"
        );
        assert_eq!(
            bits(&row(&out, 0, i)),
            bits(&row(&expected, 0, i)),
            "craft {i}: the start row"
        );
        assert!(
            row(&out, 2, i).iter().all(|x| x.is_nan()),
            "craft {i}: step 2 not written"
        );
    }
    assert!(cut.faulted().iter().all(|&f| !f));
}
