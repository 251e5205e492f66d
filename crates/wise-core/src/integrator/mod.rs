//! Integrators of the equations of motion: fixed-step RK4 for simulation, adaptive
//! Dormand–Prince 5(4) as the high-accuracy reference; in [`control`], the control step of a
//! craft (RK4 with the actuators on their exact paths, and the flight step).

pub mod control;
pub mod dopri5;
pub mod rk4;

pub use control::{control_step, flight_step, long_substeps, rk4_steps, water_step, Start};
pub use dopri5::{Dopri5, Dopri5Stats};
pub use rk4::rk4_step;
