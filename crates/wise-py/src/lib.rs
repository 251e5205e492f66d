//! The compiled module `wise_gym._core`: thin PyO3 bindings to `wise-core`.

mod arrays;
mod crafts;
mod error;
mod facts;
mod guard;
mod mppi;
mod outputs;
mod physics;
mod simulator;
mod surroundings;
mod takeoff;
mod task;
mod variation;
mod weather;

use pyo3::prelude::*;

/// The compiled core of `wise_gym`; use the `wise_gym` package, which re-exports it.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("OBS_NAMES", wise_core::task::OBS_NAMES.to_vec())?;
    m.add("OBS_SCALES", wise_core::task::OBS_SCALES.to_vec())?;
    m.add("OBS_CLIP", wise_core::task::observation::OBS_CLIP)?;
    m.add_class::<simulator::Simulator>()?;
    m.add_class::<task::TaskBatch>()?;
    m.add_class::<mppi::Mppi>()?;
    facts::register(m)?;
    physics::register(m)?;
    takeoff::register(m)?;
    surroundings::register(m)?;
    m.add_function(wrap_pyfunction!(error::debug_panic, m)?)?;
    Ok(())
}
