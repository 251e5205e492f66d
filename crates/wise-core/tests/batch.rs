//! The batch engine: determinism whatever the threads or the batch, masked resets,
//! rollouts, fault isolation.

mod common;

use wise_core::batch::{BatchConfig, BatchEngine};
use wise_core::state::{Controls, StateVector, STATE_DIM, U, X};
use wise_core::HydroMethod;

fn engine(n: usize, threads: usize, seed: u64) -> BatchEngine {
    BatchEngine::new(
        common::model(HydroMethod::Planing),
        BatchConfig {
            num_craft: n,
            num_threads: Some(threads),
            seed,
            ..BatchConfig::default()
        },
    )
    .expect("valid config")
}

/// Deterministic, varied controls for craft `i` at step `k`.
fn controls(n: usize, k: usize) -> Vec<Controls> {
    (0..n)
        .map(|i| Controls::new(1.0, 0.1 * (((i * 7 + k * 3) % 11) as f64 / 10.0 - 0.5)))
        .collect()
}

#[test]
fn trajectories_do_not_depend_on_threads_or_batch_size() {
    let mut one = engine(1, 1, 7);
    let mut serial = engine(300, 1, 7);
    let mut parallel = engine(300, 2, 7);
    for e in [&mut one, &mut serial, &mut parallel] {
        e.reset_sampled(None).unwrap();
    }
    for k in 0..200 {
        let c = controls(300, k);
        one.step(&c[..1]).unwrap();
        serial.step(&c).unwrap();
        parallel.step(&c).unwrap();
    }
    assert_eq!(serial.states(), parallel.states(), "1 vs 2 threads");
    assert_eq!(one.states()[0], serial.states()[0], "N = 1 vs craft 0 of N = 300");
    assert!(serial.states()[0][X] > 10.0, "the craft moved");
}

#[test]
fn a_small_batch_on_the_pool_equals_it_on_the_calling_thread() {
    // Below the serial threshold by default (calm craft of the file: the kernel's); forced onto
    // two threads, in items of 1-2 craft.
    for n in [2, 5, 8, 13] {
        let mut serial = engine(n, 2, 3);
        let mut pooled = engine(n, 2, 3);
        pooled.set_serial_below(1);
        assert_eq!(
            (serial.serial_below(), pooled.serial_below()),
            (wise_core::batch::SERIAL_BELOW_KERNEL, 1)
        );
        for e in [&mut serial, &mut pooled] {
            e.reset_sampled(None).unwrap();
        }
        for k in 0..100 {
            let c = controls(n, k);
            serial.step(&c).unwrap();
            pooled.step(&c).unwrap();
        }
        assert_eq!(serial.states(), pooled.states(), "N = {n}");
        assert!(serial.states()[n - 1][X] > 1.0, "the craft moved");
    }
}

#[test]
fn each_craft_has_its_own_stream() {
    let mut a = engine(4, 1, 1);
    let mut b = engine(4, 1, 2);
    a.reset_sampled(None).unwrap();
    b.reset_sampled(None).unwrap();
    assert_ne!(a.states()[0], a.states()[1], "craft differ");
    assert_ne!(a.states()[0], b.states()[0], "seeds differ");
    let first: Vec<StateVector> = a.states().to_vec();
    a.reseed(1);
    a.reset_sampled(None).unwrap();
    assert_eq!(a.states(), &first[..], "reseeding restarts the streams");
}

#[test]
fn masked_reset_touches_only_the_selected_craft() {
    let mut e = engine(3, 1, 0);
    e.reset_sampled(None).unwrap();
    for k in 0..20 {
        e.step(&controls(3, k)).unwrap();
    }
    let before = e.states().to_vec();
    e.reset_sampled(Some(&[false, true, false])).unwrap();
    assert_eq!(e.states()[0], before[0]);
    assert_eq!(e.states()[2], before[2]);
    assert_ne!(e.states()[1], before[1]);
    let mut rows = vec![0.0; 3 * STATE_DIM];
    e.copy_states_to(&mut rows);
    rows[STATE_DIM + U] = 5.0;
    e.reset_to(&rows, Some(&[false, true, false])).unwrap();
    assert_eq!(e.states()[1][U], 5.0);
    assert!(e.reset_sampled(Some(&[true])).is_err(), "mask of the wrong length");
}

#[test]
fn rollout_equals_repeated_steps() {
    let (n, t) = (70, 40);
    let mut a = engine(n, 2, 3);
    let mut b = engine(n, 2, 3);
    a.reset_sampled(None).unwrap();
    b.reset_sampled(None).unwrap();
    let all: Vec<Controls> = (0..t).flat_map(|k| controls(n, k)).collect();
    let hist = a.rollout(&all, t).unwrap();
    assert_eq!(hist.len(), (t + 1) * n);
    for k in 0..t {
        assert_eq!(&hist[k * n..(k + 1) * n], b.states(), "step {k}");
        b.step(&controls(n, k)).unwrap();
    }
    assert_eq!(&hist[t * n..], b.states());
    assert_eq!(a.states(), b.states());
}

#[test]
fn a_failing_craft_is_held_and_flagged_and_the_others_go_on() {
    let n = 80;
    let mut bad = engine(n, 2, 5);
    let mut good = engine(n, 2, 5);
    bad.reset_sampled(None).unwrap();
    good.reset_sampled(None).unwrap();
    let mut rows = vec![0.0; n * STATE_DIM];
    bad.copy_states_to(&mut rows);
    rows[3 * STATE_DIM + U] = 1e200; // overflows the aerodynamic forces
    bad.reset_to(&rows, None).unwrap();
    let held = bad.states()[3];
    for k in 0..30 {
        bad.step(&controls(n, k)).unwrap();
        good.step(&controls(n, k)).unwrap();
    }
    assert!(bad.faulted()[3]);
    assert_eq!(bad.faulted().iter().filter(|f| **f).count(), 1);
    assert_eq!(bad.states()[3], held, "held at its last finite state");
    for i in (0..n).filter(|&i| i != 3) {
        assert_eq!(bad.states()[i], good.states()[i], "craft {i} untouched");
    }
    bad.reset_sampled(Some(&(0..n).map(|i| i == 3).collect::<Vec<_>>()))
        .unwrap();
    assert!(!bad.faulted()[3], "a reset clears the flag");
}

#[test]
fn bad_configuration_and_input_are_rejected() {
    let m = || common::model(HydroMethod::Planing);
    for (cfg, arg) in [
        (
            BatchConfig {
                num_craft: 0,
                ..BatchConfig::default()
            },
            "num_craft",
        ),
        (
            BatchConfig {
                dt: -1.0,
                ..BatchConfig::default()
            },
            "dt",
        ),
        (
            BatchConfig {
                dt: f64::NAN,
                ..BatchConfig::default()
            },
            "dt",
        ),
        (
            BatchConfig {
                substeps: 0,
                ..BatchConfig::default()
            },
            "substeps",
        ),
        (
            BatchConfig {
                num_threads: Some(0),
                ..BatchConfig::default()
            },
            "num_threads",
        ),
    ] {
        let e = BatchEngine::new(m(), cfg).unwrap_err();
        assert!(e.to_string().contains(arg), "{e}");
    }
    let mut e = engine(2, 1, 0);
    assert!(e.step(&controls(1, 0)).unwrap_err().to_string().contains("controls"));
    let nan = vec![Controls::new(f64::NAN, 0.0); 2];
    assert!(e.step(&nan).unwrap_err().to_string().contains("not finite"));
    let mut rows = vec![0.0; 2 * STATE_DIM];
    rows[5] = f64::INFINITY;
    assert!(e.reset_to(&rows, None).is_err());
}
