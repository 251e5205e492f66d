//! Helpers of the SIMD kernel's tests: the scalar reference step, lanes in and out, and the
//! per-entry comparison of a kernel lane with it.

use wise_core::hydro::hull::lowest_point_height;
use wise_core::integrator::rk4_steps;
use wise_core::kernel::{LaneBlock, F4};
use wise_core::state::{Controls, StateVector, H, STATE_DIM, STATE_NAMES, THETA};
use wise_core::Model;

/// The scalar reference of [`wise_core::kernel::FlightKernel::step`]: `substeps` RK4 steps of
/// the calm, nominal craft with the actuators on their exact paths (what the engine's scalar
/// `advance` does for such a craft on the water, and in the air without the flight step).
pub fn scalar_step(model: &Model, s: &StateVector, c: &Controls, dt: f64, substeps: usize) -> StateVector {
    rk4_steps(
        |_, x| model.derivatives(x, c),
        &model.craft.actuators,
        c,
        s,
        dt,
        substeps,
    )
}

/// Lowest keel corner's height above the calm water at state `s`, m.
pub fn clearance(model: &Model, s: &StateVector) -> f64 {
    let (st, ct) = s[THETA].sin_cos();
    lowest_point_height(&model.craft.keel_corners, s[H], st, ct)
}

/// The lanes of the first four `states` and `controls`.
pub fn block(states: &[StateVector], controls: &[Controls]) -> LaneBlock<F4> {
    let states: [&StateVector; 4] = std::array::from_fn(|l| &states[l]);
    let controls: [(f64, f64); 4] = std::array::from_fn(|l| (controls[l].throttle, controls[l].elevator));
    LaneBlock::gather(&states, &controls)
}

/// Lane `l` of the kernel's result `y`.
pub fn lane(y: &[F4; STATE_DIM], l: usize) -> StateVector {
    StateVector::from_fn(|j, _| y[j].0[l])
}

/// Asserts each entry of the kernel's `got` within `tol` of the scalar `expected`, relative to
/// max(1, |expected|), naming the start state `from` and the commands `under`; returns the
/// largest relative difference.
pub fn assert_lane_close(
    got: &StateVector,
    expected: &StateVector,
    tol: f64,
    from: &StateVector,
    under: &Controls,
) -> f64 {
    let mut worst: f64 = 0.0;
    for j in 0..STATE_DIM {
        let err = (got[j] - expected[j]).abs() / expected[j].abs().max(1.0);
        worst = worst.max(err);
        assert!(
            err <= tol,
            "{}: kernel {} scalar {} (relative {err:e}) from {from:?} under {under:?}",
            STATE_NAMES[j],
            got[j],
            expected[j],
        );
    }
    worst
}
