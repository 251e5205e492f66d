//! Scripted runs: the paper's take-off and the step-size study built on it, and the violent
//! motions the studies fly besides.

pub mod takeoff;
pub mod violent;

pub use takeoff::{
    run_takeoff, ElevatorSchedule, Stepper, TakeoffResult, TakeoffSample, TakeoffSpec, TakeoffSummary, DEFAULT_SUBSTEPS,
};
pub use violent::{violent_cases, ViolentCase};
