//! `TaskBatch::write_rows` and `TaskBatch::step_into`: the outputs written into flat buffers are
//! the outputs, row for row, the same on one thread and on several, whether written after the step
//! or in its own pass, and a buffer of the wrong size is refused by name.

use std::sync::Arc;

use wise_core::batch::BatchConfig;
use wise_core::state::STATE_DIM;
use wise_core::task::rows::OutputBuffers as Buffers;
use wise_core::task::{AutoReset, TaskBatch, TaskConfig, EPISODE_NAMES, OBS_DIM, TERM_NAMES};
use wise_core::{Craft, Environment, HydroMethod, Model, WiseError};

/// The buffers' bit patterns, so that NaN compares equal to itself.
trait Bits {
    fn bits(&self) -> Vec<u64>;
}

impl Bits for Buffers {
    fn bits(&self) -> Vec<u64> {
        let f32s = self.obs.iter().chain(&self.final_obs).map(|v| v.to_bits() as u64);
        let f64s = [
            &self.reward,
            &self.terms,
            &self.episode,
            &self.potential,
            &self.final_potential,
            &self.states,
        ]
        .into_iter()
        .flat_map(|v| v.iter().map(|x| x.to_bits()));
        let flags = [&self.terminated, &self.truncated, &self.success, &self.reset]
            .into_iter()
            .flat_map(|v| v.iter().map(|&b| b as u64));
        f32s.chain(f64s)
            .chain(flags)
            .chain(self.reason.iter().map(|&r| r as u64))
            .collect()
    }
}

fn batch(n: usize, threads: usize, serial_below: usize) -> TaskBatch {
    batch_in(n, threads, serial_below, AutoReset::SameStep)
}

fn batch_in(n: usize, threads: usize, serial_below: usize, mode: AutoReset) -> TaskBatch {
    let craft = Arc::new(Craft::load("wise18").unwrap());
    let model = Model::new(craft, Environment::default(), HydroMethod::Planing);
    let config = BatchConfig {
        num_craft: n,
        num_threads: Some(threads),
        seed: 9,
        ..BatchConfig::default()
    };
    let mut cfg = TaskConfig::load("ground_effect").unwrap();
    // Short episodes, so that some craft end and reset within the steps below.
    cfg.time_limit_s = 0.5;
    let mut b = TaskBatch::new(model, cfg, config, mode).unwrap();
    b.set_serial_below(serial_below);
    b.reset(None, None).unwrap();
    b
}

#[test]
fn written_rows_are_the_outputs_on_any_number_of_threads() {
    let n = 37; // not a multiple of the thread count: a short last part
    let mut serial = batch(n, 1, 1);
    let mut parallel = batch(n, 3, 1);
    let mut resets = 0;
    for step in 0..12 {
        let actions: Vec<[f64; 2]> = (0..n).map(|i| [((i + step) % 5) as f64 / 2.0 - 1.0, 0.1]).collect();
        serial.step(&actions).unwrap();
        parallel.step(&actions).unwrap();
        let (mut a, mut b) = (Buffers::new(n), Buffers::new(n));
        serial.write_rows(a.rows()).unwrap();
        parallel.write_rows(b.rows()).unwrap();
        assert_eq!(a.bits(), b.bits(), "step {step}: one thread and three");
        resets += a.reset.iter().filter(|&&r| r).count();
        for (i, (o, s)) in serial.outputs().zip(serial.states()).enumerate() {
            assert_eq!(a.reward[i].to_bits(), o.reward.to_bits());
            assert_eq!(
                (a.terminated[i], a.truncated[i], a.reset[i]),
                (o.terminated, o.truncated, o.reset)
            );
            assert_eq!((a.reason[i], a.success[i]), (o.reason, o.success));
            for k in 0..OBS_DIM {
                assert_eq!(a.obs[i * OBS_DIM + k], o.obs[k] as f32, "craft {i} obs {k}");
                assert_eq!(a.final_obs[i * OBS_DIM + k], o.final_obs[k] as f32);
            }
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let (nt, ne) = (TERM_NAMES.len(), EPISODE_NAMES.len());
            assert_eq!(bits(&a.terms[i * nt..(i + 1) * nt]), bits(&o.terms));
            // NaN where the episode has not ended.
            assert_eq!(bits(&a.episode[i * ne..(i + 1) * ne]), bits(&o.episode));
            assert_eq!(a.potential[i].to_bits(), o.potential.to_bits());
            assert_eq!(a.final_potential[i].to_bits(), o.final_potential.to_bits());
            assert_eq!(&a.states[i * STATE_DIM..(i + 1) * STATE_DIM], s.as_slice());
        }
    }
    assert!(resets > 0, "some episodes ended and reset");
}

#[test]
fn a_buffer_of_the_wrong_size_is_refused_by_name() {
    let b = batch(4, 2, 1);
    let mut buffers = Buffers::new(4);
    buffers.episode.pop();
    let before = buffers.clone();
    match b.write_rows(buffers.rows()) {
        Err(WiseError::InvalidArgument { argument, message }) => {
            assert_eq!(argument, "episode");
            assert!(message.contains(&format!("4 × {}", EPISODE_NAMES.len())), "{message}");
        }
        other => panic!("expected InvalidArgument, got {other:?}"),
    }
    assert_eq!(buffers.bits(), before.bits(), "nothing written");
}

#[test]
fn rows_written_in_the_step_are_those_written_after_it() {
    // 300 craft on 3 threads: several blocks, each writing its own part; both autoreset modes
    // (with NEXT_STEP, a craft that resets instead of stepping is written too).
    let n = 300;
    for mode in [AutoReset::SameStep, AutoReset::NextStep] {
        for threads in [1, 3] {
            let mut after = batch_in(n, threads, 1, mode);
            let mut fused = batch_in(n, threads, 1, mode);
            let mut resets = 0;
            for step in 0..14 {
                let actions: Vec<[f64; 2]> = (0..n).map(|i| [((i + step) % 7) as f64 / 3.0 - 1.0, -0.2]).collect();
                after.step(&actions).unwrap();
                let mut a = Buffers::new(n);
                after.write_rows(a.rows()).unwrap();
                let mut b = Buffers::new(n);
                fused.step_into(&actions, Some(b.rows()), None).unwrap();
                assert_eq!(a.bits(), b.bits(), "{mode:?}, {threads} threads, step {step}");
                resets += a.reset.iter().filter(|&&r| r).count();
            }
            assert!(resets > 0, "some episodes ended and reset");
        }
    }
}

#[test]
fn a_step_into_a_buffer_of_the_wrong_size_steps_nothing() {
    let mut b = batch(4, 2, 1);
    // Compared as text: the unfinished episodes' summaries are NaN.
    let before = format!("{:?}", b.snapshot(None).unwrap());
    let mut buffers = Buffers::new(4);
    buffers.obs.pop();
    match b.step_into(&[[0.5, 0.0]; 4], Some(buffers.rows()), None) {
        Err(WiseError::InvalidArgument { argument, .. }) => assert_eq!(argument, "obs"),
        other => panic!("expected InvalidArgument, got {other:?}"),
    }
    assert_eq!(format!("{:?}", b.snapshot(None).unwrap()), before, "nothing stepped");
}
