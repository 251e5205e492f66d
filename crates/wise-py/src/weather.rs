//! The `sea=` and `wind=` arguments: Python dicts in the form of a task file's `[sea]` and
//! `[wind]` sections, read by the core's own (serde) definitions, so that the two forms
//! cannot drift apart.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wise_core::batch::BatchEngine;
use wise_core::weather::{Drawn, SeaSpec, WeatherConfig, WindSpec};

use crate::error::{argument, IntoPy};

/// One section from a dict (via JSON, so that the core's serde definitions read it).
pub fn section<T: serde::de::DeserializeOwned>(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<T> {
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

/// A value or a `[low, high]` range (a task file's drawn field) from Python, via JSON.
fn drawn<T: serde::de::DeserializeOwned>(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
    what: &str,
) -> PyResult<Drawn<T>> {
    let text: String = py
        .import("json")?
        .call_method1("dumps", (obj,))
        .and_then(|t| t.extract())
        .map_err(|_| argument(name, format!("expected {what} or a [low, high] pair of them")))?;
    serde_json::from_str(&text).map_err(|_| {
        argument(
            name,
            format!("expected {what} or a [low, high] pair of them, got {text}"),
        )
    })
}

/// A task's weather with the environment's overrides `[sea, sea_state, wind]`: `sea` (a dict: the whole `[sea]`
/// section), `sea_state` (a WMO code or a range: only the sea state of the task's sea, or of
/// the default sea), `wind` (a dict: the whole `[wind]` section; a number or a range: only the
/// mean wind at 20 ft, m/s, of the task's wind or of the default wind). None keeps the task's.
pub fn task_weather<'py>(
    py: Python<'py>,
    (sea, wind): (Option<SeaSpec>, Option<WindSpec>),
    overrides: [Option<&Bound<'py, PyAny>>; 3],
) -> PyResult<(Option<SeaSpec>, Option<WindSpec>)> {
    let given = |o: Option<&Bound<'py, PyAny>>| o.filter(|o| !o.is_none()).cloned();
    let (sea_arg, sea_state, wind_arg) = (given(overrides[0]), given(overrides[1]), given(overrides[2]));
    let sea = match (sea_arg, sea_state) {
        (Some(_), Some(_)) => {
            return Err(argument(
                "sea_state",
                "give either `sea` (the whole [sea] section) or `sea_state`, not both",
            ))
        }
        (Some(d), None) => Some(section(py, &d, "sea")?),
        (None, Some(k)) => Some(SeaSpec::at_sea_state(
            sea,
            drawn(py, &k, "sea_state", "a WMO sea state 0-5")?,
        )),
        (None, None) => sea,
    };
    let wind = match wind_arg {
        None => wind,
        Some(d) if d.is_instance_of::<PyDict>() => Some(section(py, &d, "wind")?),
        Some(w) => Some(WindSpec::at_w20(
            wind,
            drawn(
                py,
                &w,
                "wind",
                "a dict like the [wind] section, a mean wind at 20 ft in m/s",
            )?,
        )),
    };
    Ok((sea, wind))
}

/// The `sea` and `wind` sections (each a dict or None), read but not yet checked together.
pub fn sections(
    py: Python<'_>,
    sea: Option<&Bound<'_, PyAny>>,
    wind: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Option<SeaSpec>, Option<WindSpec>)> {
    let sea: Option<SeaSpec> = sea
        .filter(|o| !o.is_none())
        .map(|o| section(py, o, "sea"))
        .transpose()?;
    let wind: Option<WindSpec> = wind
        .filter(|o| !o.is_none())
        .map(|o| section(py, o, "wind"))
        .transpose()?;
    Ok((sea, wind))
}

/// The weather of `sea` and `wind` (each a dict or None), checked; `None` when both are None.
pub fn weather_arg(
    py: Python<'_>,
    sea: Option<&Bound<'_, PyAny>>,
    wind: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<WeatherConfig>> {
    let (sea, wind) = sections(py, sea, wind)?;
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

/// Each craft's weather now, as (N,) float64 arrays in a dict (the columns are documented on
/// `Simulator.weather`).
pub fn weather_now<'py>(py: Python<'py>, engine: &BatchEngine) -> PyResult<Bound<'py, PyDict>> {
    let n = engine.len();
    let craft = &engine.model().craft;
    let mut cols: [Vec<f64>; 7] = std::array::from_fn(|_| Vec::with_capacity(n));
    for (s, w) in engine.states().iter().zip(engine.weather()) {
        let (st, ct) = s[wise_core::state::THETA].sin_cos();
        let local = w.local(0.0);
        let sea = w.sea();
        let (gu, gw) = w.gust();
        let row = [
            w.time(),
            sea.map_or(0.0, |sea| sea.elevation(s[wise_core::state::X], w.time())),
            local.elevation_under_wing(craft, s[wise_core::state::X], st, ct),
            sea.map_or(0.0, |sea| 4.0 * sea.variance().sqrt()),
            w.w20(),
            gu,
            gw,
        ];
        for (c, v) in cols.iter_mut().zip(row) {
            c.push(v);
        }
    }
    let d = PyDict::new(py);
    let names = [
        "time_s",
        "elevation_m",
        "elevation_under_wing_m",
        "hs_m",
        "w20_ms",
        "gust_u_ms",
        "gust_w_ms",
    ];
    for (name, c) in names.into_iter().zip(cols) {
        d.set_item(name, PyArray1::from_vec(py, c))?;
    }
    Ok(d)
}
