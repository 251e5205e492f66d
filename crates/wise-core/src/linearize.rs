//! Linearisation of the dynamics: ẋ ≈ A δx + B δu about any state and controls, by
//! central differences on the state derivative.

use nalgebra::{SMatrix, SVector};

use crate::dynamics::Model;
use crate::state::{Controls, StateVector, CONTROL_DIM, STATE_DIM};

/// The Jacobians of the state derivative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linearization {
    /// ∂f/∂x, STATE_DIM × STATE_DIM.
    pub a: SMatrix<f64, STATE_DIM, STATE_DIM>,
    /// ∂f/∂u (throttle command, elevator command), STATE_DIM × CONTROL_DIM.
    pub b: SMatrix<f64, STATE_DIM, CONTROL_DIM>,
}

/// Relative perturbation of the central differences (with a floor of the same size in
/// absolute terms): about the cube root of machine epsilon, the optimum for a central
/// difference of a smooth function.
pub const RELATIVE_STEP: f64 = 6e-6;

/// A and B at `state` under `controls`. A perturbation that would cross an actuator
/// command limit still differences the model as written (limits make B zero there).
pub fn linearize(model: &Model, state: &StateVector, controls: &Controls) -> Linearization {
    let mut a = SMatrix::<f64, STATE_DIM, STATE_DIM>::zeros();
    for j in 0..STATE_DIM {
        let h = RELATIVE_STEP * state[j].abs().max(1.0);
        let mut xp = *state;
        let mut xm = *state;
        xp[j] += h;
        xm[j] -= h;
        let col = (model.derivatives(&xp, controls) - model.derivatives(&xm, controls)) / (2.0 * h);
        a.set_column(j, &col);
    }
    let mut b = SMatrix::<f64, STATE_DIM, CONTROL_DIM>::zeros();
    let u = SVector::<f64, CONTROL_DIM>::new(controls.throttle, controls.elevator);
    for j in 0..CONTROL_DIM {
        let h = RELATIVE_STEP * u[j].abs().max(1.0);
        let mut up = u;
        let mut um = u;
        up[j] += h;
        um[j] -= h;
        let fp = model.derivatives(state, &Controls::new(up[0], up[1]));
        let fm = model.derivatives(state, &Controls::new(um[0], um[1]));
        b.set_column(j, &((fp - fm) / (2.0 * h)));
    }
    Linearization { a, b }
}
