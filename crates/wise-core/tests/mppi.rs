//! MPPI on the batch engine: its settings checked, its actions reproducible whatever the
//! threads, bound to its batch, and better than holding the trim in calm ground effect.

mod common;

use wise_core::batch::BatchConfig;
use wise_core::mppi::{Mppi, MppiConfig, MppiModel};
use wise_core::state::{Controls, ELEVATOR, THROTTLE};
use wise_core::task::batch::controls_to_action;
use wise_core::task::{AutoReset, TaskBatch, TaskConfig};
use wise_core::HydroMethod;

fn batch(task: &str, n: usize, threads: usize) -> TaskBatch {
    let config = BatchConfig {
        num_craft: n,
        num_threads: Some(threads),
        ..BatchConfig::default()
    };
    let mut b = TaskBatch::new(
        common::model(HydroMethod::Planing),
        TaskConfig::load(task).unwrap(),
        config,
        AutoReset::Disabled,
    )
    .unwrap();
    let seeds: Vec<Option<u64>> = (0..n as u64).map(|i| Some(100 + i)).collect();
    b.reset(Some(&seeds), None).unwrap();
    b
}

fn small() -> MppiConfig {
    MppiConfig {
        samples: 16,
        horizon: 6,
        ..MppiConfig::default()
    }
}

#[test]
fn bad_settings_are_refused_by_name() {
    let b = batch("ground_effect", 1, 1);
    for (cfg, field) in [
        (MppiConfig { samples: 0, ..small() }, "samples"),
        (MppiConfig { horizon: 0, ..small() }, "horizon"),
        (
            MppiConfig {
                temperature: 0.0,
                ..small()
            },
            "temperature",
        ),
        (
            MppiConfig {
                temperature: f64::NAN,
                ..small()
            },
            "temperature",
        ),
        (
            MppiConfig {
                noise: [0.1, 3.0],
                ..small()
            },
            "noise",
        ),
    ] {
        let e = Mppi::new(&b, cfg, Some(1)).unwrap_err().to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
    assert!("perfect"
        .parse::<MppiModel>()
        .unwrap_err()
        .to_string()
        .contains("model"));
}

#[test]
fn actions_are_the_same_with_one_or_two_threads_and_stay_in_range() {
    for model in [MppiModel::True, MppiModel::Nominal] {
        let cfg = MppiConfig { model, ..small() };
        let (mut one, mut two) = (batch("ground_effect_rough", 3, 1), batch("ground_effect_rough", 3, 2));
        let (mut m1, mut m2) = (
            Mppi::new(&one, cfg, Some(1)).unwrap(),
            Mppi::new(&two, cfg, Some(2)).unwrap(),
        );
        for _ in 0..5 {
            let (a1, a2) = (m1.act(&one).unwrap(), m2.act(&two).unwrap());
            assert_eq!(a1, a2, "{model:?}");
            assert!(a1.iter().flatten().all(|v| (-1.0..=1.0).contains(v)));
            one.step(&a1).unwrap();
            two.step(&a2).unwrap();
        }
        assert_eq!(one.engine().states(), two.engine().states());
    }
}

#[test]
fn it_is_bound_to_its_batch_and_leaves_the_batch_untouched() {
    let b = batch("ground_effect", 2, 1);
    let other = batch("ground_effect", 3, 1);
    let mut m = Mppi::new(&b, small(), Some(1)).unwrap();
    assert!(m.act(&other).unwrap_err().to_string().contains("env"));
    let before = b.engine().states().to_vec();
    m.act(&b).unwrap();
    assert_eq!(
        b.engine().states(),
        &before[..],
        "acting reads the batch, never steps it"
    );
    assert!(m.reset(Some(&[true])).unwrap_err().to_string().contains("mask"));
    m.reset(Some(&[true, false])).unwrap();
}

#[test]
fn it_earns_more_than_holding_the_start_commands_in_calm_ground_effect() {
    // The plan starts from the actuators' commands (the trim of the start); MPPI must improve
    // on flying them open loop, measured by the task's own return over 4 s.
    let steps = 80;
    let ret = |use_mppi: bool| {
        let mut b = batch("ground_effect", 2, 2);
        let mut m = Mppi::new(
            &b,
            MppiConfig {
                samples: 64,
                horizon: 20,
                ..MppiConfig::default()
            },
            Some(2),
        )
        .unwrap();
        let held: Vec<[f64; 2]> = b
            .engine()
            .states()
            .iter()
            .map(|s| controls_to_action(b.model(), &Controls::new(s[THROTTLE], s[ELEVATOR])))
            .collect();
        let mut total = 0.0;
        for _ in 0..steps {
            let a = if use_mppi { m.act(&b).unwrap() } else { held.clone() };
            b.step(&a).unwrap();
            total += b.outputs().map(|o| o.reward).sum::<f64>();
        }
        total
    };
    let (mppi, held) = (ret(true), ret(false));
    assert!(mppi > held, "MPPI {mppi:.3} against the held start commands {held:.3}");
}
