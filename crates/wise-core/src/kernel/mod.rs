//! A SIMD kernel of the equations of motion over lanes of craft (structure of arrays), a second
//! implementation of the scalar right-hand side for the regime it covers; the scalar path stays
//! the reference and `tests/kernel_*.rs` hold the two together.
//!
//! This first slice covers free flight: calm water, still air, the file's craft, the analytic
//! aerodynamics, air density above 0 and the hull clear of the water at every RK stage. Files,
//! each with one job:
//! - [`lanes`]: four f64 lanes as plain arrays with element-wise operators, selects and bits;
//! - [`math`]: exp, sin/cos, atan/atan2 and cbrt over lanes (Cephes, branch-free);
//! - [`flight`]: the flight derivative and RK4 over lanes, and the hoisted constants;
//! - [`dispatch`]: the AVX2 + FMA and baseline instantiations, chosen at run time.

pub mod dispatch;
pub mod flight;
pub mod lanes;
pub mod math;

pub use dispatch::{FlightKernel, Isa};
pub use flight::{FlightConstants, LaneBlock, CLEARANCE_MARGIN};
pub use lanes::{F4, LANES, M4};
