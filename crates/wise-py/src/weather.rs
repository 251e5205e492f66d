//! The `sea=` and `wind=` arguments: Python dicts in the form of a task file's `[sea]` and
//! `[wind]` sections, read by the core's own (serde) definitions, so that the two forms
//! cannot drift apart.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use wise_core::weather::{SeaSpec, WeatherConfig, WindSpec};

use crate::error::{argument, IntoPy};

/// One section from a dict (via JSON, so that the core's serde definitions read it).
fn section<T: serde::de::DeserializeOwned>(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<T> {
    if !obj.is_instance_of::<PyDict>() {
        return Err(argument(
            name,
            format!(
                "expected a dict like the task file's [{name}] section, got {}",
                obj.get_type()
                    .name()
                    .map(|n| n.to_string())
                    .unwrap_or_else(|_| "?".into())
            ),
        ));
    }
    let kwargs = PyDict::new(py);
    kwargs.set_item("allow_nan", false)?;
    let text: String = py
        .import("json")?
        .call_method("dumps", (obj,), Some(&kwargs))
        .map_err(|e| {
            argument(
                name,
                format!("must hold only finite numbers, strings, lists and dicts ({e})"),
            )
        })?
        .extract()?;
    serde_json::from_str(&text).map_err(|e| argument(name, e.to_string()))
}

/// The weather of `sea` and `wind` (each a dict or None), checked; `None` when both are None.
pub fn weather_arg(
    py: Python<'_>,
    sea: Option<&Bound<'_, PyAny>>,
    wind: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<WeatherConfig>> {
    let sea: Option<SeaSpec> = sea
        .filter(|o| !o.is_none())
        .map(|o| section(py, o, "sea"))
        .transpose()?;
    let wind: Option<WindSpec> = wind
        .filter(|o| !o.is_none())
        .map(|o| section(py, o, "wind"))
        .transpose()?;
    if sea.is_none() && wind.is_none() {
        return Ok(None);
    }
    let cfg = WeatherConfig { sea, wind };
    cfg.validate().py()?;
    Ok(Some(cfg))
}

/// A section back as a Python dict (None when absent).
pub fn section_to_py<'py, T: serde::Serialize>(py: Python<'py>, value: Option<&T>) -> PyResult<Bound<'py, PyAny>> {
    match value {
        None => Ok(py.None().into_bound(py)),
        Some(v) => {
            let text = serde_json::to_string(v).map_err(|e| argument("weather", e.to_string()))?;
            py.import("json")?.call_method1("loads", (text,))
        }
    }
}
