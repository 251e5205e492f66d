//! Scripted runs: the paper's take-off and the step-size study built on it.

pub mod takeoff;

pub use takeoff::{
    run_takeoff, ElevatorSchedule, Stepper, TakeoffResult, TakeoffSample, TakeoffSpec, TakeoffSummary, DEFAULT_SUBSTEPS,
};
