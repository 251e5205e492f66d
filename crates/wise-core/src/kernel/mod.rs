//! A SIMD kernel of the equations of motion over lanes of craft (structure of arrays), a second
//! implementation of the scalar right-hand side for the regime it covers; the scalar path stays
//! the reference and `tests/kernel_*.rs` hold the two together.
//!
//! It covers calm water, still air, the file's craft, the analytic aerodynamics and air density
//! above 0: with the `planing` hull (the default) every state, on the water and off it; with the
//! other hull methods free flight only, the hull clear of the water at every RK stage. Files, each
//! with one job:
//! - [`lanes`]: four f64 lanes as plain arrays with element-wise operators, selects and bits;
//! - [`lanes32`]: their twin of eight f32 lanes, for the single-precision derivative;
//! - [`math`], [`math32`]: exp, sin/cos, atan/atan2, cbrt, ln and powers over lanes (branch-free);
//! - [`vector`]: the interface the equations are written against, so that one text of them
//!   serves both precisions (the state and the RK4 sums in f64 in both);
//! - [`flight`]: the derivative and RK4 over lanes, and the hoisted constants;
//! - [`water`]: the calm water's forces on the `planing` hull over lanes;
//! - [`dispatch`]: the AVX2 + FMA and baseline instantiations, chosen at run time.

pub mod dispatch;
pub mod flight;
pub mod lanes;
pub mod lanes32;
pub mod math;
pub mod math32;
pub mod vector;
pub mod water;

pub use dispatch::{FlightKernel, Isa, Precision};
pub use flight::{FlightConstants, LaneBlock, LaneStep, Plan, Regime, CLEARANCE_MARGIN, WATER_ESTIMATE_BAND};
pub use lanes::{F4, LANES, M4};
pub use lanes32::{F8, LANES32, M8};
pub use vector::{LaneMask, Vector, Wide8};
