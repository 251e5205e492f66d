//! The landing task's judgement, on scripted states over calm water: a touchdown is the hull's
//! first contact with the water; it is clean when the sink rate into the water is within the
//! success limit and the pitch inside the hull's safe band; a slam (sinking faster than the impact
//! limit) and a nose-in are crashes; a bounce (the hull clear of the water for longer than the
//! task allows after touchdown) voids the success; the episode ends when the craft has slowed to
//! taxi speed on the water: a success after a clean touchdown without a bounce, "landed" after
//! any other. The return orders crash < landed < success.

mod common;

use wise_core::state::{state, StateVector};
use wise_core::task::episode::Episode;
use wise_core::task::observation::hull_clearance;
use wise_core::task::{Reason, RewardTerms, TaskConfig, EPISODE_NAMES, TERM_NAMES};
use wise_core::{HydroMethod, Model};

const DT: f64 = 0.05;

fn model() -> Model {
    common::model(HydroMethod::Planing)
}

/// The landing task in calm air over calm water, with exact sensors and the file's craft (the
/// judgement is what is under test, not the weather).
fn task() -> TaskConfig {
    let mut cfg = TaskConfig::load("landing").expect("the shipped landing task");
    (cfg.sea, cfg.wind, cfg.sensors, cfg.randomize) = (None, None, None, None);
    cfg
}

/// A state at CG height `h` m with ground speed `vx` m/s, climb rate `climb` m/s (negative:
/// sinking) and pitch `theta_deg`.
fn earth(h: f64, vx: f64, climb: f64, theta_deg: f64) -> StateVector {
    let (st, ct) = theta_deg.to_radians().sin_cos();
    state(
        0.0,
        h,
        vx * ct + climb * st,
        vx * st - climb * ct,
        theta_deg.to_radians(),
        0.0,
        0.1,
        0.0,
    )
}

/// The CG height at which the hull's lowest point is `clearance` m above calm water at `theta_deg`.
fn height_for(m: &Model, theta_deg: f64, clearance: f64) -> f64 {
    clearance - hull_clearance(m, &earth(0.0, 0.0, 0.0, theta_deg))
}

fn airborne(m: &Model, vx: f64, theta_deg: f64) -> StateVector {
    earth(height_for(m, theta_deg, 0.5), vx, 0.0, theta_deg)
}

fn wet(m: &Model, vx: f64, climb: f64, theta_deg: f64) -> StateVector {
    earth(height_for(m, theta_deg, -0.05), vx, climb, theta_deg)
}

type Step = (RewardTerms, bool, bool, Reason);

/// Drive a fresh landing episode through `states`, up to the step that ends it; every step's
/// result and the episode.
fn run(m: &Model, cfg: &TaskConfig, states: &[StateVector]) -> (Vec<Step>, Episode) {
    let mut ep = Episode::default();
    ep.target_height = m.craft.static_float.height;
    let mut out = Vec::new();
    for s in states {
        let r = ep.step(m, cfg, s, [0.0, 0.0], DT, false);
        let done = r.1 || r.2;
        out.push(r);
        if done {
            break;
        }
    }
    (out, ep)
}

/// A landing: two steps in the air, a touchdown at `sink` m/s and `pitch` deg, `dry` s clear of
/// the water after it, then the run-out on the water down to 5 m/s.
fn landing(m: &Model, sink: f64, pitch: f64, dry: f64) -> Vec<StateVector> {
    let mut s = vec![
        airborne(m, 36.0, 4.0),
        airborne(m, 35.0, 4.0),
        wet(m, 34.0, -sink, pitch),
    ];
    let dry_steps = (dry / DT).round() as usize;
    s.extend((0..dry_steps).map(|_| airborne(m, 33.0, 4.0)));
    s.extend([30.0, 20.0, 10.0, 5.0].map(|v| wet(m, v, 0.0, 3.0)));
    s
}

fn summary(ep: &Episode, name: &str) -> f64 {
    ep.summary()[EPISODE_NAMES.iter().position(|n| *n == name).unwrap()]
}

fn term(t: &RewardTerms, name: &str) -> f64 {
    t.to_array()[TERM_NAMES.iter().position(|n| *n == name).unwrap()]
}

/// Every step but the last runs on; the last ends the episode (terminated) for `reason`.
fn assert_ends(steps: &[Step], reason: Reason) {
    let (last, before) = steps.split_last().unwrap();
    for (k, r) in before.iter().enumerate() {
        assert_eq!(r.3, Reason::None, "step {k} ended early: {:?}", r.3);
    }
    assert_eq!(last.3, reason);
    assert!(last.1 && !last.2, "terminated, not truncated");
}

#[test]
fn a_soft_touchdown_in_the_band_then_taxi_speed_is_a_success() {
    let (m, cfg) = (model(), task());
    let (steps, ep) = run(&m, &cfg, &landing(&m, 0.5, 4.0, 0.0));
    assert_ends(&steps, Reason::Success);
    assert!((summary(&ep, "touchdown_sink_rate") - 0.5).abs() < 1e-9);
    assert!((summary(&ep, "touchdown_pitch_deg") - 4.0).abs() < 1e-9);
    // The touchdown's penalty at its step: 10 (0.5 / 1)^2.
    assert!((term(&steps[2].0, "touchdown") + 2.5).abs() < 1e-9);
    assert!(steps
        .iter()
        .enumerate()
        .all(|(k, s)| k == 2 || term(&s.0, "touchdown") == 0.0));
    assert!(term(&steps.last().unwrap().0, "success") > 50.0);
    assert!(ep.is_success(&cfg, Reason::Success));
}

#[test]
fn a_hard_or_out_of_band_touchdown_lands_without_success_or_crash() {
    let (m, cfg) = (model(), task());
    let band = cfg.success.touchdown_pitch_deg.unwrap();
    for (sink, pitch) in [(1.5, 4.0), (0.5, band[0] - 0.5), (0.5, band[1] + 0.5)] {
        let (steps, ep) = run(&m, &cfg, &landing(&m, sink, pitch, 0.0));
        assert_ends(&steps, Reason::Landed);
        assert!(!Reason::Landed.is_failure());
        assert!(steps.iter().all(|s| s.0.crash == 0.0 && s.0.success == 0.0));
        assert!(!ep.is_success(&cfg, Reason::Landed));
    }
}

#[test]
fn a_slam_and_a_nose_in_are_crashes() {
    let (m, cfg) = (model(), task());
    let slam = cfg.limits.impact_sink_rate_ms + 0.2;
    let (steps, _) = run(&m, &cfg, &landing(&m, slam, 4.0, 0.0));
    assert_ends(&steps, Reason::WaterImpact);
    assert_eq!(steps.len(), 3, "at touchdown");
    assert!(steps[2].0.crash < -50.0);
    // After a clean touchdown, the bow dug in under way.
    let dive = -(cfg.limits.nose_dive_pitch_deg + 0.5);
    let mut s = landing(&m, 0.5, 4.0, 0.0)[..4].to_vec();
    s.push(wet(&m, 25.0, 0.0, dive));
    let (steps, _) = run(&m, &cfg, &s);
    assert_ends(&steps, Reason::NoseDive);
}

#[test]
fn a_bounce_voids_the_success() {
    let (m, cfg) = (model(), task());
    let limit = cfg.success.max_bounce_s.unwrap();
    let (steps, _) = run(&m, &cfg, &landing(&m, 0.5, 4.0, limit - DT));
    assert_ends(&steps, Reason::Success);
    let (steps, ep) = run(&m, &cfg, &landing(&m, 0.5, 4.0, limit + 2.0 * DT));
    assert_ends(&steps, Reason::Landed);
    assert!(ep.bounced);
}

#[test]
fn the_return_orders_crash_below_landed_below_success() {
    let (m, cfg) = (model(), task());
    let ret = |sink: f64| {
        let s = landing(&m, sink, 4.0, 0.0);
        let (steps, ep) = run(&m, &cfg, &s);
        (steps.last().unwrap().3, ep.ret)
    };
    let (success, landed, crash) = (ret(0.5), ret(1.5), ret(cfg.limits.impact_sink_rate_ms + 0.2));
    assert_eq!(
        (success.0, landed.0, crash.0),
        (Reason::Success, Reason::Landed, Reason::WaterImpact)
    );
    assert!(
        crash.1 < landed.1 && landed.1 < success.1,
        "{crash:?} {landed:?} {success:?}"
    );
    // A soft touchdown pays more than a firm one.
    assert!(ret(0.2).1 > ret(0.8).1);
}

#[test]
fn staying_in_the_air_runs_to_the_time_limit() {
    let (m, cfg) = (model(), task());
    let n = (cfg.time_limit_s / DT).round() as usize;
    let (steps, ep) = run(&m, &cfg, &vec![airborne(&m, 36.0, 4.0); n]);
    let last = steps.last().unwrap();
    assert_eq!(last.3, Reason::TimeLimit);
    assert!(!last.1 && last.2, "truncated");
    assert!(summary(&ep, "touchdown_sink_rate").is_nan());
    // Every airborne second at 36 m/s costs the speed error's weight: ((36 - 6) / 30)^2 = 1.
    let w = cfg.rewards.speed_error.unwrap().weight;
    assert!(
        (ep.ret + w * cfg.time_limit_s).abs() < 1e-6 * cfg.time_limit_s,
        "{}",
        ep.ret
    );
}

#[test]
fn landing_fields_are_refused_elsewhere_and_required_here() {
    let landing = wise_core::task::config::SHIPPED
        .iter()
        .find(|t| t.name == "landing")
        .unwrap()
        .text;
    let e = TaskConfig::from_toml_str(&landing.replace("max_bounce_s = 0.5", ""), "test").unwrap_err();
    assert!(e.to_string().contains("success.max_bounce_s"), "{e}");
    let e = TaskConfig::from_toml_str(
        &landing.replace("[target]", "[target]\nheight_range_m = [1.0, 2.0]"),
        "test",
    )
    .unwrap_err();
    assert!(e.to_string().contains("target.height_range_m"), "{e}");
    let ge = wise_core::task::config::SHIPPED
        .iter()
        .find(|t| t.name == "ground_effect")
        .unwrap()
        .text;
    let e = TaskConfig::from_toml_str(&ge.replace("[success]", "[success]\nmax_bounce_s = 0.5"), "test").unwrap_err();
    assert!(e.to_string().contains("does not use it"), "{e}");
}
