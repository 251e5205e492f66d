//! Domain randomisation (`[randomize]`, `wise_core::variation`): each factor against the law
//! it stands for, the nominal craft unchanged bit for bit, and the draws per episode from the
//! craft's own stream, carried by snapshots.
//!
//! - Momentum theory (McCormick 1995, §6.2): the static thrust of an actuator disk grows as
//!   (η P)^{2/3}, and T → η P / V at speed; the power factor must follow both.
//! - Archimedes with the moment of the weight: a craft floating at rest settles where the
//!   buoyancy carries its weight and its line of action passes through its CG; with the mass
//!   scaled by k the buoyancy carries k W, with the CG moved Δx forward the buoyancy's moment
//!   about the file's CG is Δx k W cosθ, and the craft trims nose down.
//! - At the file's static float the only unbalanced moment of a shifted CG is the weight's,
//!   so the pitch acceleration is −Δx m g cosθ / I_yy (closed form).

mod common;

use wise_core::batch::{BatchConfig, BatchEngine};
use wise_core::integrator::rk4_step;
use wise_core::state::{Controls, StateVector, H, Q, THETA, U, W};
use wise_core::task::{AutoReset, TaskBatch, TaskConfig};
use wise_core::variation::{RandomizeConfig, Variation};
use wise_core::weather::{Drawn, Local};
use wise_core::HydroMethod;

fn varied(f: impl FnOnce(&mut Variation)) -> Variation {
    let mut v = Variation::NOMINAL;
    f(&mut v);
    v
}

#[test]
fn the_nominal_variation_changes_no_bit() {
    let model = common::model(HydroMethod::Planing);
    let c = Controls::new(0.8, 0.02);
    let mut s = model.craft.rest_state();
    for k in 0..400 {
        let a = model.derivatives(&s, &c);
        let b = model.derivatives_varied(&s, &c, &Local::CALM, &Variation::NOMINAL);
        assert_eq!(a, b, "step {k}");
        s = rk4_step(|y| model.derivatives(y, &c), &s, 0.05);
    }
}

#[test]
fn the_power_factor_follows_momentum_theory() {
    let p = &common::wise18().propulsion;
    let rho = 1.225;
    for k in [0.7, 1.0, 1.3] {
        let ratio = p.thrust_at_power(1.0, k, 0.0, rho) / p.thrust(1.0, 0.0, rho);
        assert!(
            (ratio - f64::powf(k, 2.0 / 3.0)).abs() < 1e-9,
            "static: {ratio} at k = {k}"
        );
        // Fast enough that the induced velocity is small: T V → η P.
        let v = 400.0;
        let tv = p.thrust_at_power(1.0, k, v, rho) * v / (k * p.power);
        assert!((tv - 1.0).abs() < 0.02, "T V / ηP = {tv} at k = {k}");
    }
}

#[test]
fn aero_and_hydro_factors_scale_their_forces_only() {
    let model = common::model(HydroMethod::Planing);
    let mut s = model.craft.rest_state();
    s[U] = 20.0;
    s[H] -= 0.1;
    let base = model.forces_in(&s, &Local::CALM);
    let v = varied(|v| {
        v.aero_factor = 1.2;
        v.hydro_factor = 0.9;
    });
    let f = model.forces_varied(&s, &Local::CALM, &v);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    for (x, y, k) in [
        (f.aero.fz, base.aero.fz, 1.2),
        (f.aero.m, base.aero.m, 1.2),
        (f.planing.fz, base.planing.fz, 0.9),
        (f.friction.fx, base.friction.fx, 0.9),
        (f.damping.fz, base.damping.fz, 0.9),
    ] {
        assert!(close(x, k * y), "{x} vs {k} x {y}");
    }
    assert_eq!(f.hydrostatic, base.hydrostatic, "buoyancy is Archimedes'");
    assert_eq!(f.thrust, base.thrust);
    assert!(
        base.planing.fz.abs() > 1e3 && base.aero.fz.abs() > 1e2,
        "both regimes act"
    );
}

#[test]
fn a_shifted_cg_pitches_the_file_float_by_the_weight_moment() {
    let model = common::model(HydroMethod::Hydrostatic);
    let s = model.craft.rest_state();
    let c = Controls::new(0.0, 0.0);
    let q0 = model.derivatives(&s, &c)[Q];
    for (dx, k) in [(0.1, 1.0), (-0.2, 1.1)] {
        let v = varied(|v| {
            v.cg_shift_m = dx;
            v.mass_factor = k;
            v.iyy_factor = 1.25;
        });
        let q = model.derivatives_varied(&s, &c, &Local::CALM, &v)[Q];
        let m = k * model.craft.mass();
        let expected = q0 / 1.25 - dx * m * model.env.gravity * s[THETA].cos() / (1.25 * model.craft.iyy());
        assert!(
            (q - expected).abs() < 1e-12 * expected.abs().max(1.0),
            "{q} vs {expected}"
        );
        assert!(q * dx < 0.0, "a forward CG pitches nose down");
    }
}

/// Settle a craft varied by `v` at rest on the water from the file's float.
fn settle(v: &Variation) -> (StateVector, wise_core::ForceBreakdown) {
    let model = common::model(HydroMethod::Hydrostatic);
    let c = Controls::new(0.0, 0.0);
    let mut s = model.craft.rest_state();
    for _ in 0..12_000 {
        s = rk4_step(|y| model.derivatives_varied(y, &c, &Local::CALM, v), &s, 0.01);
    }
    (s, model.forces_varied(&s, &Local::CALM, v))
}

#[test]
fn a_varied_craft_floats_where_archimedes_puts_it() {
    let model = common::model(HydroMethod::Hydrostatic);
    let weight = model.craft.mass() * model.env.gravity;
    let (s0, _) = settle(&Variation::NOMINAL);
    for v in [
        varied(|v| v.mass_factor = 1.1),
        varied(|v| v.cg_shift_m = 0.15),
        varied(|v| v.cg_shift_m = -0.15),
    ] {
        let (s, f) = settle(&v);
        assert!(
            s[U].abs() < 1e-3 && s[W].abs() < 1e-3 && s[Q].abs() < 1e-4,
            "{v:?}: at rest"
        );
        let (_, up) = f.hydrostatic.to_earth(s[THETA]);
        let k = v.mass_factor;
        assert!(
            (up / (k * weight) - 1.0).abs() < 2e-3,
            "{v:?}: buoyancy / weight {}",
            up / (k * weight)
        );
        // The buoyancy's moment about the file's CG balances the weight's.
        let expected = v.cg_shift_m * k * weight * s[THETA].cos();
        let tolerance = 2e-3 * k * weight * 0.15;
        assert!(
            (f.hydrostatic.m - expected).abs() < tolerance,
            "{v:?}: M_B {} vs {expected}",
            f.hydrostatic.m
        );
        if v.mass_factor > 1.0 {
            assert!(s[H] < s0[H] - 0.005, "heavier floats deeper: {} vs {}", s[H], s0[H]);
        } else {
            assert_eq!(
                (s[THETA] - s0[THETA]).signum(),
                -v.cg_shift_m.signum(),
                "trim follows the CG"
            );
        }
    }
}

/// Time, s, for the hull to clear the water at full throttle and neutral elevator from rest.
fn lift_off_times(randomize: Vec<RandomizeConfig>) -> Vec<f64> {
    let model = common::model(HydroMethod::Planing);
    let keel_clear = model.craft.config.hull.step_keel_z_m;
    randomize
        .into_iter()
        .map(|r| {
            let mut engine = BatchEngine::new(model.clone(), BatchConfig::default()).unwrap();
            engine.set_randomize(Some(r)).unwrap();
            engine.reset_sampled(None).unwrap();
            let c = [Controls::new(1.0, 0.0)];
            (1..=1600)
                .find_map(|k| {
                    engine.step(&c).unwrap();
                    (engine.states()[0][H] > keel_clear + 0.05).then(|| k as f64 * engine.control_dt())
                })
                .unwrap_or(f64::INFINITY)
        })
        .collect()
}

#[test]
fn a_heavier_craft_lifts_off_later_and_more_power_sooner() {
    let with = |f: fn(&mut RandomizeConfig)| {
        let mut r = RandomizeConfig::default();
        f(&mut r);
        r
    };
    let t = lift_off_times(vec![
        RandomizeConfig::default(),
        with(|r| r.mass_factor = Some(Drawn::Fixed(1.1))),
        with(|r| r.power_factor = Some(Drawn::Fixed(1.2))),
    ]);
    assert!(t[0].is_finite(), "the file's craft lifts off: {t:?}");
    assert!(t[1] > t[0] + 0.5, "heavier later: {t:?}");
    assert!(t[2] < t[0] - 0.5, "more power sooner: {t:?}");
}

const TASK: &str = include_str!("../tasks/ground_effect.toml");

fn task_batch(randomize: &str, n: usize, threads: usize) -> TaskBatch {
    let text = format!("{TASK}\n[randomize]\n{randomize}\n");
    let cfg = TaskConfig::from_toml_str(&text, "test").unwrap();
    let config = BatchConfig {
        num_craft: n,
        num_threads: Some(threads),
        seed: 11,
        ..BatchConfig::default()
    };
    TaskBatch::new(common::model(HydroMethod::Planing), cfg, config, AutoReset::SameStep).unwrap()
}

const RANGES: &str = "mass_factor = [0.9, 1.1]\ncg_shift_m = [-0.1, 0.1]\niyy_factor = [0.8, 1.2]\npower_factor = [0.9, 1.1]\naero_factor = [0.95, 1.05]\nhydro_factor = [0.8, 1.2]";

#[test]
fn each_episode_draws_its_own_craft_inside_the_ranges() {
    let mut b = task_batch(RANGES, 128, 2);
    b.reset(None, None).unwrap();
    let first: Vec<Variation> = b.engine().variations().to_vec();
    let bounds = [
        (0.9, 1.1),
        (-0.1, 0.1),
        (0.8, 1.2),
        (0.9, 1.1),
        (0.95, 1.05),
        (0.8, 1.2),
    ];
    for v in &first {
        for (x, (lo, hi)) in v.to_array().into_iter().zip(bounds) {
            assert!((lo..=hi).contains(&x), "{x} outside [{lo}, {hi}]");
        }
    }
    // Spread over the range, not one value.
    let masses: Vec<f64> = first.iter().map(|v| v.mass_factor).collect();
    let (lo, hi) = masses
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &m| (a.min(m), b.max(m)));
    assert!(lo < 0.92 && hi > 1.08, "mass factors in [{lo}, {hi}]");
    // A new reset draws a new craft.
    b.reset(None, None).unwrap();
    assert!(b.engine().variations().iter().zip(&first).all(|(a, b)| a != b));
}

#[test]
fn randomised_episodes_are_reproducible_across_threads_and_snapshots() {
    let run = |threads: usize| {
        let mut b = task_batch(RANGES, 80, threads);
        let seeds: Vec<Option<u64>> = (0..80).map(|i| Some(100 + i)).collect();
        b.reset(Some(&seeds), None).unwrap();
        let actions = vec![[0.4, -0.1]; 80];
        for _ in 0..30 {
            b.step(&actions).unwrap();
        }
        b
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.states(), two.states());
    assert_eq!(one.engine().variations(), two.engine().variations());

    // A snapshot carries each craft's variation: restored into a batch of fresh draws, the
    // craft continue exactly as the original.
    let mut a = run(2);
    let snap = a.snapshot(None).unwrap();
    let mut b = task_batch(RANGES, 80, 2);
    b.reset(None, None).unwrap();
    assert_ne!(b.engine().variations(), a.engine().variations());
    b.restore(&snap, None).unwrap();
    assert_eq!(b.engine().variations(), a.engine().variations());
    let actions = vec![[0.6, 0.1]; 80];
    for _ in 0..20 {
        a.step(&actions).unwrap();
        b.step(&actions).unwrap();
    }
    assert_eq!(a.states(), b.states());
}

#[test]
fn nominal_ranges_draw_nothing() {
    let plain = || {
        let cfg = TaskConfig::from_toml_str(TASK, "test").unwrap();
        let config = BatchConfig {
            num_craft: 8,
            num_threads: Some(1),
            seed: 11,
            ..BatchConfig::default()
        };
        TaskBatch::new(common::model(HydroMethod::Planing), cfg, config, AutoReset::SameStep).unwrap()
    };
    let mut a = plain();
    let mut b = task_batch("mass_factor = 1.0\ncg_shift_m = [0.0, 0.0]", 8, 1);
    a.reset(None, None).unwrap();
    b.reset(None, None).unwrap();
    let actions = vec![[0.3, 0.0]; 8];
    for _ in 0..200 {
        a.step(&actions).unwrap();
        b.step(&actions).unwrap();
    }
    assert_eq!(a.states(), b.states());
    assert!(b.engine().randomize().is_none());
}
