//! An interruptible step (more than one block of craft, asked between blocks whether to stop)
//! backs every craft up before it starts, to put them back if it is stopped. The sea of a craft
//! is fixed for its episode, so the backup shares its component tables instead of copying them:
//! counted by an instrumented global allocator (`stats_alloc`), in one test alone in this test
//! binary so that no other test allocates meanwhile.

use std::alloc::System;
use std::mem::size_of_val;
use std::sync::Arc;

use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};
use wise_core::batch::{BatchConfig, DEFAULT_SUBSTEPS, WORK_PER_BLOCK};
use wise_core::task::{AutoReset, TaskBatch, TaskConfig};
use wise_core::{Craft, Environment, HydroMethod, Model};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

#[test]
fn an_interruptible_step_copies_no_sea_tables() {
    // The rough take-off (sea states 0-3 drawn per episode, wind, a varied craft, sensors), and
    // the same task without its sea: the backups differ by the seas' tables if they are copied.
    let rough = TaskConfig::load("takeoff_rough").unwrap();
    let (bytes, tables) = step_bytes(rough.clone());
    assert!(tables > 256 * N, "most craft on a sea: {tables} bytes of tables");
    let (calm_bytes, none) = step_bytes(TaskConfig { sea: None, ..rough });
    assert_eq!(none, 0);
    assert!(
        bytes < calm_bytes + tables / 8,
        "the step allocated {bytes} bytes on a sea and {calm_bytes} without, against {tables} bytes of sea tables"
    );
}

/// Two blocks of craft.
const N: usize = 2 * WORK_PER_BLOCK / DEFAULT_SUBSTEPS;

/// Bytes allocated by the first interruptible step of `cfg` (N craft), and the bytes of their
/// seas' component tables (without the wing's and hull's factors beside them).
fn step_bytes(cfg: TaskConfig) -> (usize, usize) {
    let craft = Arc::new(Craft::load("wise18").unwrap());
    let model = Model::new(craft, Environment::default(), HydroMethod::Planing);
    let config = BatchConfig {
        num_craft: N,
        num_threads: Some(1),
        seed: 1,
        ..BatchConfig::default()
    };
    let mut b = TaskBatch::new(model, cfg, config, AutoReset::NextStep).unwrap();
    b.reset(None, None).unwrap();
    let tables: usize = b
        .engine()
        .weather()
        .iter()
        .map(|w| w.sea().map_or(0, |s| size_of_val(s.components())))
        .sum();
    let actions = vec![[1.0, 0.0]; N];
    let mut asked = 0;
    let mut go_on = || {
        asked += 1;
        false
    };
    let region = Region::new(GLOBAL);
    b.step_interruptible(&actions, Some(&mut go_on)).unwrap();
    let bytes = region.change().bytes_allocated;
    assert_eq!(asked, 1, "asked between the two blocks");
    // No episode ends on the first step, so nothing draws a new sea: what is allocated is the
    // backup (states, streams, episodes, the weather's small parts).
    assert!(b.engine().len() == N);
    (bytes, tables)
}
