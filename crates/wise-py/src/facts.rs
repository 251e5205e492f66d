//! What the core knows that Python presents: craft geometry and limits, the action mapping
//! and its inverse, the hull's regime, the defaults, the end reasons, the scripted elevator
//! schedule. Python asks for these; it never keeps copies.

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wise_core::batch::{
    DEFAULT_DT, DEFAULT_SUBSTEPS, MAX_CRAFT, MAX_SUBSTEPS, MAX_THREADS, SERIAL_BELOW, SERIAL_BELOW_KERNEL,
};
use wise_core::craft::presets;
use wise_core::hydro::{regime, PLANING_CV_BLEND, REGIME_NAMES};
use wise_core::integrator::control::WATER_STEP_TOLERANCE;
use wise_core::scenario::takeoff::ElevatorSchedule;
use wise_core::state::{Controls, StateVector, CONTROL_DIM, STATE_DIM};
use wise_core::task::episode::LIFTOFF_HEIGHT_M;
use wise_core::task::observation::quantities;
use wise_core::task::{action_to_controls, controls_to_action, Reason, REASON_NAMES};
use wise_core::{Environment, HydroMethod, Model};

use crate::arrays;
use crate::error::{argument, IntoPy};

/// A JSON text as Python objects (dicts, lists, floats).
pub fn json_to_py<'py>(py: Python<'py>, json: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (json,))
}

fn model(craft: &str, hydro: &str) -> PyResult<Model> {
    let method: HydroMethod = hydro.parse().py()?;
    Ok(Model::new(
        crate::crafts::load(craft).py()?,
        Environment::default(),
        method,
    ))
}

/// `trim` of `model` as the dict the Python API returns.
pub fn trim_dict<'py>(py: Python<'py>, model: &Model, speed: f64, height: f64) -> PyResult<Bound<'py, PyDict>> {
    let m = model.clone();
    let tp = py.detach(|| wise_core::trim::trim(&m, speed, height)).py()?;
    let d = PyDict::new(py);
    d.set_item("state", PyArray1::from_slice(py, tp.state.as_slice()))?;
    d.set_item(
        "controls",
        PyArray1::from_slice(py, &[tp.controls.throttle, tp.controls.elevator]),
    )?;
    d.set_item("residual", tp.residual)?;
    Ok(d)
}

/// Everything the core knows of a craft that a picture, a plot or a controller needs: the
/// validated craft file (`config`, the TOML's sections and fields), and derived in body axes
/// (x forward of the CG, z down, m): `keel_corners`, the hull `profile` (rows of x, keel z,
/// chine z, half beam), the wing's aerodynamic centre and ground-effect reference, the
/// tail chord, the elevator limits (rad), the static float, the mass and the weight.
#[pyfunction]
#[pyo3(signature = (craft = "wise18"))]
fn craft_info<'py>(py: Python<'py>, craft: &str) -> PyResult<Bound<'py, PyDict>> {
    let c = crate::crafts::load(craft).py()?;
    let cfg = &c.config;
    let d = PyDict::new(py);
    d.set_item("name", &cfg.name)?;
    d.set_item(
        "config",
        json_to_py(py, &serde_json::to_string(cfg).expect("configurations serialise"))?,
    )?;
    d.set_item("mass_kg", c.mass())?;
    d.set_item("weight_n", c.weight(Environment::default().gravity))?;
    d.set_item("chord_m", c.chord())?;
    d.set_item("span_m", c.span())?;
    d.set_item("beam_m", c.hull.beam)?;
    d.set_item("keel_corners", c.keel_corners.to_vec())?;
    let profile = c.hull.profile(40);
    let rows = profile.len();
    d.set_item(
        "profile",
        PyArray1::from_vec(py, profile.into_iter().flatten().collect()).reshape([rows, 4])?,
    )?;
    d.set_item("profile_columns", ["x", "keel_z", "chine_z", "half_beam"])?;
    let (bow, stern, step) = (c.hull.bow_x, c.hull.stern_x, c.hull.step_x);
    d.set_item("bow_x", bow)?;
    d.set_item("stern_x", stern)?;
    d.set_item("step_x", step)?;
    d.set_item("deck_z", c.hull.deck_z)?;
    d.set_item("wing_ac", (cfg.wing.ac_x_m, cfg.wing.ac_z_m))?;
    d.set_item("wing_ge_ref", c.ge_ref)?;
    d.set_item("wing_incidence_rad", cfg.wing.incidence_deg.to_radians())?;
    d.set_item("tail_ac", (cfg.tail.x_m, cfg.tail.z_m))?;
    d.set_item("tail_chord_m", (cfg.tail.area_m2 / cfg.tail.aspect_ratio).sqrt())?;
    d.set_item("tail_incidence_rad", cfg.tail.incidence_deg.to_radians())?;
    d.set_item("thrust_z_m", cfg.propulsion.thrust_z_m)?;
    d.set_item(
        "elevator_limits_rad",
        (c.actuators.elevator_min, c.actuators.elevator_max),
    )?;
    d.set_item("static_float", (c.static_float.height, c.static_float.pitch))?;
    Ok(d)
}

/// What a picture shows of craft states (M, 8) under a hydro method, per row: `hull_clearance`
/// (m, lowest hull point above the calm water), `wing_height_over_chord`, `cv` (speed
/// coefficient of the ground speed), `airspeed` (m/s), `ground_speed` (m/s), `climb_rate`
/// (m/s) and `regime` (an index into `REGIME_NAMES`).
#[pyfunction]
#[pyo3(signature = (states, craft = "wise18", hydro = "planing"))]
fn describe<'py>(
    py: Python<'py>,
    states: &Bound<'py, PyAny>,
    craft: &str,
    hydro: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let m = model(craft, hydro)?;
    let flat = {
        let s = arrays::matrix(states, "states", None, STATE_DIM)?;
        s.as_slice().map_err(|e| argument("states", e.to_string()))?.to_vec()
    };
    if let Some(v) = flat.iter().find(|v| !v.is_finite()) {
        return Err(argument("states", format!("must be finite, got {v}")));
    }
    let rows: Vec<StateVector> = flat
        .chunks_exact(STATE_DIM)
        .map(StateVector::from_column_slice)
        .collect();
    let mut cols: [Vec<f64>; 6] = Default::default();
    let mut regimes = Vec::with_capacity(rows.len());
    for s in &rows {
        let k = quantities(&m, s);
        for (col, value) in cols.iter_mut().zip([
            k.hull_clearance,
            k.wing_height_over_chord,
            k.cv,
            k.airspeed,
            k.ground_speed,
            k.climb_rate,
        ]) {
            col.push(value);
        }
        regimes.push(regime(m.hydro, k.cv, k.hull_clearance) as u8);
    }
    let d = PyDict::new(py);
    let names = [
        "hull_clearance",
        "wing_height_over_chord",
        "cv",
        "airspeed",
        "ground_speed",
        "climb_rate",
    ];
    for (name, col) in names.into_iter().zip(cols) {
        d.set_item(name, PyArray1::from_vec(py, col))?;
    }
    d.set_item("regime", PyArray1::from_vec(py, regimes))?;
    Ok(d)
}

/// Actions (M, 2) in [−1, 1] (clipped) to actuator commands (M, 2): throttle in [0, 1],
/// elevator in rad, for `craft`; the environments' mapping.
#[pyfunction]
#[pyo3(signature = (actions, craft = "wise18"))]
fn action_to_command<'py>(
    py: Python<'py>,
    actions: &Bound<'py, PyAny>,
    craft: &str,
) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    let m = model(craft, "planing")?;
    let flat = finite_rows(actions, "actions")?;
    let out: Vec<f64> = flat
        .chunks_exact(CONTROL_DIM)
        .flat_map(|a| {
            let c = action_to_controls(&m, [a[0], a[1]]);
            [c.throttle, c.elevator]
        })
        .collect();
    PyArray1::from_vec(py, out).reshape([flat.len() / CONTROL_DIM, CONTROL_DIM])
}

/// The inverse: actuator commands (M, 2) (throttle, elevator rad) to the actions (M, 2)
/// that command them, clipped to [−1, 1].
#[pyfunction]
#[pyo3(signature = (commands, craft = "wise18"))]
fn command_to_action<'py>(
    py: Python<'py>,
    commands: &Bound<'py, PyAny>,
    craft: &str,
) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    let m = model(craft, "planing")?;
    let flat = finite_rows(commands, "commands")?;
    let out: Vec<f64> = flat
        .chunks_exact(CONTROL_DIM)
        .flat_map(|c| controls_to_action(&m, &Controls::new(c[0], c[1])))
        .collect();
    PyArray1::from_vec(py, out).reshape([flat.len() / CONTROL_DIM, CONTROL_DIM])
}

fn finite_rows(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let flat = {
        let a = arrays::matrix(obj, name, None, CONTROL_DIM)?;
        a.as_slice().map_err(|e| argument(name, e.to_string()))?.to_vec()
    };
    if let Some(v) = flat.iter().find(|v| !v.is_finite()) {
        return Err(argument(name, format!("must be finite, got {v}")));
    }
    Ok(flat)
}

/// The scripted take-off's elevator command (rad) at times `t` (s, an array).
#[pyfunction]
fn takeoff_elevator<'py>(py: Python<'py>, t: Vec<f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    if let Some(v) = t.iter().find(|v| !v.is_finite()) {
        return Err(argument("t", format!("must be finite, got {v}")));
    }
    let s = ElevatorSchedule::paper();
    Ok(PyArray1::from_vec(py, t.iter().map(|&x| s.at(x)).collect()))
}

/// The shipped craft presets' TOML text, by name (a template for your own craft file).
/// A task's configuration as a dict (the task file's fields, validated): `task` is a shipped
/// task's name (`TASKS`) or a path to a task `.toml` file.
#[pyfunction]
fn task_config<'py>(py: Python<'py>, task: &str) -> PyResult<Bound<'py, PyAny>> {
    let cfg = wise_core::task::TaskConfig::load(task).py()?;
    json_to_py(py, &serde_json::to_string(&cfg).expect("configurations serialise"))
}

#[pyfunction]
fn craft_preset_toml(name: &str) -> PyResult<&'static str> {
    presets::get(name).map(|p| p.toml).ok_or_else(|| {
        argument(
            "name",
            format!("unknown preset `{name}` (expected one of {:?})", presets::NAMES),
        )
    })
}

/// Register the facts on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_function(wrap_pyfunction!(craft_info, m)?)?;
    m.add_function(wrap_pyfunction!(describe, m)?)?;
    m.add_function(wrap_pyfunction!(action_to_command, m)?)?;
    m.add_function(wrap_pyfunction!(command_to_action, m)?)?;
    m.add_function(wrap_pyfunction!(takeoff_elevator, m)?)?;
    m.add_function(wrap_pyfunction!(craft_preset_toml, m)?)?;
    m.add_function(wrap_pyfunction!(task_config, m)?)?;
    m.add("CRAFT_PRESETS", presets::NAMES.to_vec())?;
    m.add("REGIME_NAMES", REGIME_NAMES.to_vec())?;
    m.add("HYDRO_METHODS", HydroMethod::ALL.map(HydroMethod::name).to_vec())?;
    m.add("PLANING_CV_BLEND", PLANING_CV_BLEND)?;
    m.add("REASON_NAMES", REASON_NAMES.to_vec())?;
    // The end reasons that are failures (not none, success, the time limit or a landing).
    let failures: Vec<i64> = Reason::ALL
        .iter()
        .filter(|r| r.is_failure())
        .map(|&r| i64::from(r as u8))
        .collect();
    m.add("FAILURE_REASONS", failures)?;
    m.add("LIFTOFF_HEIGHT_M", LIFTOFF_HEIGHT_M)?;
    let shipped = wise_core::task::config::SHIPPED;
    m.add("TASKS", shipped.iter().map(|t| t.name).collect::<Vec<_>>())?;
    // Gymnasium id -> shipped task name, in the core's order.
    let ids = PyDict::new(py);
    for t in shipped {
        ids.set_item(t.env_id, t.name)?;
    }
    m.add("TASK_IDS", ids)?;
    let s = ElevatorSchedule::paper();
    let schedule = PyDict::new(py);
    schedule.set_item("initial_deg", s.initial_deg)?;
    schedule.set_item("rotate_at_s", s.rotate_at_s)?;
    schedule.set_item("rotate_deg", s.rotate_deg)?;
    schedule.set_item("ramp_s", s.ramp_s)?;
    m.add("TAKEOFF_SCHEDULE", schedule)?;
    m.add("WATER_STEP_TOLERANCE", WATER_STEP_TOLERANCE.to_vec())?;
    let env = Environment::default();
    let e = PyDict::new(py);
    e.set_item("gravity", env.gravity)?;
    e.set_item("air_density", env.air_density)?;
    e.set_item("water_density", env.water_density)?;
    e.set_item("water_viscosity", env.water_viscosity)?;
    m.add("ENVIRONMENT", e)?;
    let d = PyDict::new(py);
    d.set_item("craft", presets::NAMES[0])?;
    d.set_item("hydro", HydroMethod::default().name())?;
    d.set_item("dt", DEFAULT_DT)?;
    d.set_item("substeps", DEFAULT_SUBSTEPS)?;
    d.set_item("control_dt", DEFAULT_DT * DEFAULT_SUBSTEPS as f64)?;
    m.add("DEFAULTS", d)?;
    let l = PyDict::new(py);
    l.set_item("num_craft", MAX_CRAFT)?;
    l.set_item("substeps", MAX_SUBSTEPS)?;
    l.set_item("num_threads", MAX_THREADS)?;
    l.set_item("serial_below", SERIAL_BELOW)?;
    l.set_item("serial_below_kernel", SERIAL_BELOW_KERNEL)?;
    m.add("LIMITS", l)?;
    Ok(())
}
