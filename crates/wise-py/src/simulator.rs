//! `Simulator`: the batch engine as a Python class over numpy arrays.

use std::sync::Mutex;

use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyTuple};
use wise_core::batch::{BatchConfig, BatchEngine, DEFAULT_DT, DEFAULT_SUBSTEPS};
use wise_core::kernel::Precision;
use wise_core::linearize::linearize;
use wise_core::state::{Controls, StateVector, CONTROL_DIM, STATE_DIM, STATE_NAMES};
use wise_core::{snapshot, Environment, HydroMethod, Model, FORCE_NAMES};

use crate::arrays::{self, write_readonly};
use crate::error::{argument, IntoPy};
use crate::guard::{interruptible, lock};

const CLASS: &str = "Simulator";
/// Snapshot kind of a `Simulator`.
const KIND: &str = "simulator";

/// Many craft of one type, stepped together in parallel (see the `wise_gym` docs).
#[pyclass(module = "wise_gym._core", name = "Simulator", frozen)]
pub struct Simulator {
    engine: Mutex<BatchEngine>,
    craft: String,
    hydro: HydroMethod,
    config: BatchConfig,
    num_threads: usize,
    identity: u64,
    /// The preallocated (N, S) state array handed to Python; updated in place.
    state: Py<PyArray2<f64>>,
    /// The preallocated (N,) fault flags handed to Python; updated in place.
    faulted: Py<PyArray1<bool>>,
}

fn to_controls(flat: &[f64]) -> Vec<Controls> {
    flat.chunks_exact(CONTROL_DIM)
        .map(|c| Controls::new(c[0], c[1]))
        .collect()
}

/// A seed for the random streams: an integer in [0, 2**64).
pub fn seed_arg(name: &str, seed: i128) -> PyResult<u64> {
    u64::try_from(seed).map_err(|_| argument(name, format!("must be an integer in [0, 2**64), got {seed}")))
}

/// A count argument ≥ 1 (the core checks the upper bound).
pub fn count_arg(name: &str, v: i64) -> PyResult<usize> {
    if v < 1 {
        return Err(argument(name, format!("must be at least 1, got {v}")));
    }
    Ok(usize::try_from(v).unwrap_or(usize::MAX))
}

impl Simulator {
    /// Copy the engine's states and fault flags into the Python-visible arrays.
    fn publish(&self, py: Python<'_>, engine: &BatchEngine) -> PyResult<()> {
        write_readonly(self.state.bind(py), |out| engine.copy_states_to(out))?;
        write_readonly(self.faulted.bind(py), |out| out.copy_from_slice(engine.faulted()))
    }
}

#[pymethods]
impl Simulator {
    #[new]
    #[pyo3(signature = (craft = "wise18", num_craft = 1, hydro = "planing", dt = DEFAULT_DT, substeps = DEFAULT_SUBSTEPS as i64, num_threads = None, seed = 0, sea = None, wind = None, precision = "f64"))]
    fn new(
        py: Python<'_>,
        craft: &str,
        num_craft: i64,
        hydro: &str,
        dt: f64,
        substeps: i64,
        num_threads: Option<i64>,
        seed: i128,
        sea: Option<&Bound<'_, PyAny>>,
        wind: Option<&Bound<'_, PyAny>>,
        precision: &str,
    ) -> PyResult<Self> {
        let seed = seed_arg("seed", seed)?;
        let precision = Precision::parse(precision).py()?;
        let config = BatchConfig {
            num_craft: count_arg("num_craft", num_craft)?,
            dt,
            substeps: count_arg("substeps", substeps)?,
            num_threads: num_threads.map(|t| count_arg("num_threads", t)).transpose()?,
            seed,
        };
        // Bounds first: nothing is allocated for an impossible batch.
        config.validate("num_craft").py()?;
        let method: HydroMethod = hydro.parse().py()?;
        let weather = crate::weather::weather_arg(py, sea, wind)?;
        let name = craft.to_string();
        let engine = py
            .detach(|| -> wise_core::Result<BatchEngine> {
                let model = Model::new(crate::crafts::load(&name)?, Environment::default(), method);
                let mut engine = BatchEngine::new(model, config)?;
                engine.set_weather(weather)?;
                engine.set_precision(precision);
                Ok(engine)
            })
            .py()?;
        let n = config.num_craft;
        let sim = Simulator {
            craft: craft.to_string(),
            hydro: method,
            config,
            num_threads: engine.num_threads(),
            identity: snapshot::engine_identity(&engine),
            state: PyArray2::<f64>::zeros(py, [n, STATE_DIM], false).unbind(),
            faulted: PyArray1::<bool>::zeros(py, n, false).unbind(),
            engine: Mutex::new(engine),
        };
        sim.publish(py, &*lock(&sim.engine, CLASS)?)?;
        Ok(sim)
    }

    /// Number of craft.
    #[getter]
    fn num_craft(&self) -> usize {
        self.config.num_craft
    }

    /// Physics step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.config.dt
    }

    /// Physics steps per control step.
    #[getter]
    fn substeps(&self) -> usize {
        self.config.substeps
    }

    /// Control step dt × substeps, s.
    #[getter]
    fn control_dt(&self) -> f64 {
        self.config.dt * self.config.substeps as f64
    }

    /// Worker threads of the engine's pool.
    #[getter]
    fn num_threads(&self) -> usize {
        self.num_threads
    }

    /// Step the calm craft of the file through the SIMD kernel (`True`, the default: four at a
    /// time, in free flight, and on the water too with the `planing` hull) or every craft through
    /// the scalar reference path (`False`); results agree to about 1e-15 relative per step. For benchmarks and tests that compare the two.
    fn set_kernel(&self, enabled: bool) -> PyResult<()> {
        lock(&self.engine, CLASS)?.set_kernel(enabled);
        Ok(())
    }

    /// The instruction set the SIMD kernel runs on (`"avx2+fma"` or `"baseline"`), `None`
    /// when every craft takes the scalar path (switched off, or a model it does not cover).
    #[getter]
    fn kernel(&self) -> PyResult<Option<&'static str>> {
        Ok(lock(&self.engine, CLASS)?.kernel_isa().map(|i| i.name()))
    }

    /// The precision the SIMD kernel evaluates the derivative in: `"f64"` (the default) or
    /// `"f32"` (eight craft a call; the state and the integration stay f64, and the craft stay
    /// within 1e-4 m of f64 over the take-off and the flight).
    #[getter]
    fn precision(&self) -> PyResult<&'static str> {
        Ok(lock(&self.engine, CLASS)?.precision().name())
    }

    /// Seed of the per-craft random streams (the last `reseed`).
    #[getter]
    fn seed(&self) -> PyResult<u64> {
        Ok(lock(&self.engine, CLASS)?.config().seed)
    }

    /// Craft preset name or file path.
    #[getter]
    fn craft(&self) -> &str {
        &self.craft
    }

    /// Hydro method name.
    #[getter]
    fn hydro(&self) -> &'static str {
        self.hydro.name()
    }

    /// Names of the state columns.
    #[getter]
    fn state_names(&self) -> Vec<&'static str> {
        STATE_NAMES.to_vec()
    }

    /// The sea every reset draws from, as the dict given (None: calm water).
    #[getter]
    fn sea<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let engine = lock(&self.engine, CLASS)?;
        crate::weather::section_to_py(py, engine.weather_config().and_then(|w| w.sea.as_ref()))
    }

    /// The wind every reset draws from, as the dict given (None: still air).
    #[getter]
    fn wind<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let engine = lock(&self.engine, CLASS)?;
        crate::weather::section_to_py(py, engine.weather_config().and_then(|w| w.wind.as_ref()))
    }

    /// Each craft's weather now, as (N,) float64 arrays in a dict: `time_s` (since its
    /// reset), `elevation_m` (the sea under its CG), `elevation_under_wing_m` (the mean over
    /// its chord, what the ground effect sees), `hs_m` (4√m₀ of its sea realisation),
    /// `w20_ms` (its mean wind at 20 ft), `gust_u_ms` and `gust_w_ms` (the gust held over the
    /// next step, along +x and up). Calm craft give zeros.
    fn weather<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        crate::weather::weather_now(py, &*lock(&self.engine, CLASS)?)
    }

    /// Names of the force columns.
    #[getter]
    fn force_names(&self) -> Vec<&'static str> {
        FORCE_NAMES.to_vec()
    }

    /// The (N, S) float64 state array (read-only), updated in place by every step and reset.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.state.bind(py).clone()
    }

    /// (N,) bool (read-only): craft held because their state turned non-finite.
    #[getter]
    fn faulted<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        self.faulted.bind(py).clone()
    }

    /// Static float (height m, pitch rad) of the craft.
    #[getter]
    fn static_float(&self) -> PyResult<(f64, f64)> {
        let f = lock(&self.engine, CLASS)?.model().craft.static_float;
        Ok((f.height, f.pitch))
    }

    /// Reset craft: to `state` rows (N, S) if given, else to sampled starts; only those
    /// selected by `mask` (N,) bool, if given. Returns `state`.
    #[pyo3(signature = (state = None, mask = None))]
    fn reset<'py>(
        &self,
        py: Python<'py>,
        state: Option<&Bound<'py, PyAny>>,
        mask: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut engine = lock(&self.engine, CLASS)?;
        let n = engine.len();
        let mask = mask.map(|m| arrays::mask(m, "mask", n)).transpose()?;
        match state {
            Some(s) => {
                let rows = arrays::matrix(s, "state", Some(n), STATE_DIM)?;
                let flat = rows.as_slice().map_err(|e| argument("state", e.to_string()))?.to_vec();
                drop(rows);
                engine.reset_to(&flat, mask.as_deref()).py()?;
            }
            None => engine.reset_sampled(mask.as_deref()).py()?,
        }
        self.publish(py, &engine)?;
        Ok(self.state(py))
    }

    /// Restart every craft's random stream from `seed` (stream i for craft i).
    fn reseed(&self, seed: i128) -> PyResult<()> {
        let seed = seed_arg("seed", seed)?;
        lock(&self.engine, CLASS)?.reseed(seed);
        Ok(())
    }

    /// One control step: `controls` (N, 2) = throttle command in [0, 1], elevator command
    /// in rad. Returns `state`. The GIL is released while the craft are stepped; Ctrl-C
    /// stops a long step with nothing changed.
    fn step<'py>(&self, py: Python<'py>, controls: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut engine = lock(&self.engine, CLASS)?;
        let n = engine.len();
        let controls = {
            // Copy the commands out and release the borrow before the GIL is released.
            let c = arrays::matrix(controls, "controls", Some(n), CONTROL_DIM)?;
            to_controls(c.as_slice().map_err(|e| argument("controls", e.to_string()))?)
        };
        let e = &mut *engine;
        let result = interruptible(py, |stop| e.step_interruptible(&controls, Some(stop)));
        self.publish(py, &engine)?;
        result?;
        Ok(self.state(py))
    }

    /// Open-loop rollout: `controls` (T, N, 2) in, states (T + 1, N, S) out, the first
    /// being the current ones; the simulator ends at the last. Ctrl-C stops it between
    /// chunks of steps, the craft left (all at the same step) where the last chunk ended.
    fn rollout<'py>(&self, py: Python<'py>, controls: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let mut engine = lock(&self.engine, CLASS)?;
        let n = engine.len();
        let (controls, steps) = {
            let c = arrays::tensor3(controls, "controls", n, CONTROL_DIM)?;
            let steps = c.shape()[0];
            (
                to_controls(c.as_slice().map_err(|e| argument("controls", e.to_string()))?),
                steps,
            )
        };
        // numpy allocates the output (a MemoryError when it can't), written in place.
        let out = py
            .import("numpy")?
            .call_method1("empty", ((steps + 1, n, STATE_DIM), "float64"))?
            .cast_into::<PyArray3<f64>>()?;
        let result = {
            let mut rw = out.try_readwrite().map_err(|e| argument("controls", e.to_string()))?;
            let flat = rw.as_slice_mut().map_err(|e| argument("controls", e.to_string()))?;
            let e = &mut *engine;
            interruptible(py, |stop| e.rollout_into(&controls, steps, flat, Some(stop)))
        };
        self.publish(py, &engine)?;
        result?;
        Ok(out)
    }

    /// The force breakdown of every craft, (N, K) with columns `force_names`.
    fn forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let engine = lock(&self.engine, CLASS)?;
        let e = &*engine;
        let f = py.detach(|| e.forces());
        let flat: Vec<f64> = f.iter().flat_map(|b| b.to_array()).collect();
        PyArray1::from_vec(py, flat).reshape([f.len(), FORCE_NAMES.len()])
    }

    /// d(state)/dt for states (M, S) under controls (M, 2), as (M, S).
    fn derivatives<'py>(
        &self,
        py: Python<'py>,
        state: &Bound<'py, PyAny>,
        controls: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let engine = lock(&self.engine, CLASS)?;
        let (sf, cf) = {
            let s = arrays::matrix(state, "state", None, STATE_DIM)?;
            let m = s.shape()[0];
            let c = arrays::matrix(controls, "controls", Some(m), CONTROL_DIM)?;
            (
                s.as_slice().map_err(|e| argument("state", e.to_string()))?.to_vec(),
                c.as_slice().map_err(|e| argument("controls", e.to_string()))?.to_vec(),
            )
        };
        let m = sf.len() / STATE_DIM;
        let mut out = vec![0.0; sf.len()];
        let e = &*engine;
        py.detach(|| e.derivatives(&sf, &cf, &mut out)).py()?;
        PyArray1::from_vec(py, out).reshape([m, STATE_DIM])
    }

    /// Level-flight trim at ground speed `speed` (m/s) with the CG at `height` (m):
    /// a dict with `state` (S,), `controls` (2,) and `residual`. Raises `NoTrimError`.
    fn trim<'py>(&self, py: Python<'py>, speed: f64, height: f64) -> PyResult<Bound<'py, PyDict>> {
        let model = lock(&self.engine, CLASS)?.model().clone();
        crate::facts::trim_dict(py, &model, speed, height)
    }

    /// The Jacobians (A (S, S), B (S, 2)) of the dynamics at `state` (S,) under
    /// `controls` (2,), by central differences.
    fn linearize<'py>(
        &self,
        py: Python<'py>,
        state: &Bound<'py, PyAny>,
        controls: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let model = lock(&self.engine, CLASS)?.model().clone();
        let s = arrays::vector(state, "state", STATE_DIM)?;
        let c = arrays::vector(controls, "controls", CONTROL_DIM)?;
        if let Some(v) = s.iter().find(|v| !v.is_finite()) {
            return Err(argument("state", format!("must be finite, got {v}")));
        }
        if let Some(v) = c.iter().find(|v| !v.is_finite()) {
            return Err(argument("controls", format!("must be finite, got {v}")));
        }
        let l = linearize(&model, &StateVector::from_column_slice(&s), &Controls::new(c[0], c[1]));
        // nalgebra is column-major: transpose into numpy's row-major order.
        let a: Vec<f64> = l.a.transpose().iter().copied().collect();
        let b: Vec<f64> = l.b.transpose().iter().copied().collect();
        let a = PyArray1::from_vec(py, a).reshape([STATE_DIM, STATE_DIM])?;
        let b = PyArray1::from_vec(py, b).reshape([STATE_DIM, CONTROL_DIM])?;
        PyTuple::new(py, [a.into_any(), b.into_any()])
    }

    /// The state of the craft `craft` (a sequence of indices; all if None) as bytes: their
    /// states, fault flags and random-stream positions, with a versioned header naming the
    /// configuration. `restore` of it continues bit for bit.
    #[pyo3(signature = (craft = None))]
    fn snapshot<'py>(&self, py: Python<'py>, craft: Option<Vec<i64>>) -> PyResult<Bound<'py, PyBytes>> {
        let engine = lock(&self.engine, CLASS)?;
        let craft = crate::arrays::indices(craft, "craft")?;
        let snap = engine.snapshot(craft.as_deref()).py()?;
        let bytes = snapshot::encode(KIND, self.identity, &snap).py()?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Put a `snapshot` back: into the craft it was taken from, or into `craft` (as many
    /// indices as it holds; a one-craft snapshot is copied into every index given).
    #[pyo3(signature = (data, craft = None))]
    fn restore(&self, py: Python<'_>, data: &[u8], craft: Option<Vec<i64>>) -> PyResult<()> {
        let mut engine = lock(&self.engine, CLASS)?;
        let snap: wise_core::batch::EngineSnapshot = snapshot::decode(data, KIND, self.identity).py()?;
        let craft = crate::arrays::indices(craft, "craft")?;
        engine.restore(&snap, craft.as_deref()).py()?;
        self.publish(py, &engine)
    }

    /// Pickle the configuration and the state of every craft.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let s = slf.get();
        let (seed, sea, wind) = {
            let engine = lock(&s.engine, CLASS)?;
            let w = engine.weather_config();
            (
                engine.config().seed,
                crate::weather::section_to_py(py, w.and_then(|w| w.sea.as_ref()))?,
                crate::weather::section_to_py(py, w.and_then(|w| w.wind.as_ref()))?,
            )
        };
        let args = (
            s.craft.clone(),
            s.config.num_craft,
            s.hydro.name(),
            s.config.dt,
            s.config.substeps,
            s.config.num_threads,
            seed,
            sea,
            wind,
        );
        let state = s.snapshot(py, None)?;
        PyTuple::new(
            py,
            [
                slf.get_type().into_any(),
                args.into_pyobject(py)?.into_any(),
                state.into_any(),
            ],
        )
    }

    fn __setstate__(&self, py: Python<'_>, state: &[u8]) -> PyResult<()> {
        self.restore(py, state, None)
    }

    fn __repr__(&self) -> String {
        format!(
            "Simulator(craft={:?}, num_craft={}, hydro={:?}, dt={}, substeps={}, num_threads={})",
            self.craft,
            self.config.num_craft,
            self.hydro.name(),
            self.config.dt,
            self.config.substeps,
            self.num_threads
        )
    }
}
