//! The `randomize=` argument (a dict in the form of a task file's `[randomize]` section, read by
//! the core's own serde definition) and each craft's drawn variation.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};
use wise_core::batch::BatchEngine;
use wise_core::variation::{RandomizeConfig, VARIATION_NAMES};

use crate::error::{argument, IntoPy};

/// A task's `[randomize]` with the environment's override: None keeps the task's; a dict replaces
/// the whole section (`{}` or `False`: the craft file's craft); checked by the core.
pub fn task_randomize(
    py: Python<'_>,
    base: Option<RandomizeConfig>,
    given: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<RandomizeConfig>> {
    let Some(obj) = given.filter(|o| !o.is_none()) else {
        return Ok(base);
    };
    if obj.is_instance_of::<PyBool>() {
        return match obj.extract::<bool>()? {
            false => Ok(None),
            true => Err(argument(
                "randomize",
                "expected a dict like the task file's [randomize] section (e.g. {\"mass_factor\": [0.9, 1.1]}), \
                 {} or False for the craft file's craft; True names no ranges",
            )),
        };
    }
    let cfg: RandomizeConfig = crate::weather::section(py, obj, "randomize")?;
    cfg.validate().py()?;
    Ok(Some(cfg))
}

/// Each craft's variation this episode, as (N,) float64 arrays in a dict keyed by
/// `wise_core::variation::VARIATION_NAMES`.
pub fn variations_now<'py>(py: Python<'py>, engine: &BatchEngine) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, name) in VARIATION_NAMES.iter().enumerate() {
        let col: Vec<f64> = engine.variations().iter().map(|v| v.to_array()[k]).collect();
        d.set_item(*name, PyArray1::from_vec(py, col))?;
    }
    Ok(d)
}
