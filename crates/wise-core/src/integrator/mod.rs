//! Integrators of the equations of motion: fixed-step RK4 for simulation, adaptive
//! Dormand–Prince 5(4) as the high-accuracy reference.

pub mod dopri5;
pub mod rk4;

pub use dopri5::{Dopri5, Dopri5Stats};
pub use rk4::rk4_step;
