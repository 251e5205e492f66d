//! The paper's scripted take-off, from Python.

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wise_core::scenario::{run_takeoff, TakeoffSpec};
use wise_core::state::STATE_DIM;
use wise_core::{Environment, HydroMethod, Model};

use crate::error::{argument, IntoPy};

/// Run the scripted take-off; returns the summary as a dict, with the time history when
/// `history` is true: `t` (K,) and `states` (K, S) at the start and the end of each RK4 step (one
/// per control step that kept its flight or water step of 0.05 s, two where the physics steps
/// were flown), `commands` (C, 2) per control step.
#[pyfunction]
#[pyo3(signature = (craft = "wise18", hydro = "planing", substeps = 2, history = false))]
fn takeoff<'py>(
    py: Python<'py>,
    craft: &str,
    hydro: &str,
    substeps: i64,
    history: bool,
) -> PyResult<Bound<'py, PyDict>> {
    if substeps < 1 {
        return Err(argument("substeps", format!("must be at least 1, got {substeps}")));
    }
    let method: HydroMethod = hydro.parse().py()?;
    let name = craft.to_string();
    let (result, spec) = py
        .detach(|| -> wise_core::Result<_> {
            let model = Model::new(crate::crafts::load(&name)?, Environment::default(), method);
            let spec = TakeoffSpec::paper(substeps as usize);
            Ok((run_takeoff(&model, &spec), spec))
        })
        .py()?;
    let json = wise_core::scenario::takeoff::summary_json(&result.summary);
    let summary = py
        .import("json")?
        .call_method1("loads", (json,))?
        .cast_into::<PyDict>()?;
    if history {
        let t: Vec<f64> = result.samples.iter().map(|s| s.t).collect();
        let k = t.len();
        let states: Vec<f64> = result.samples.iter().flat_map(|s| s.state.iter().copied()).collect();
        let steps = (spec.duration_s / spec.control_dt).round() as usize;
        let commands: Vec<f64> = (0..steps)
            .flat_map(|i| [spec.throttle, spec.schedule.at(i as f64 * spec.control_dt)])
            .collect();
        summary.set_item("t", PyArray1::from_vec(py, t))?;
        summary.set_item("states", PyArray1::from_vec(py, states).reshape([k, STATE_DIM])?)?;
        summary.set_item("commands", PyArray1::from_vec(py, commands).reshape([steps, 2])?)?;
    }
    Ok(summary)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(takeoff, m)?)
}
