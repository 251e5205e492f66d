//! `Simulator`: the batch engine as a Python class over numpy arrays.

use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods, PyUntypedArrayMethods, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use wise_core::batch::{BatchConfig, BatchEngine};
use wise_core::linearize::linearize;
use wise_core::state::{Controls, StateVector, CONTROL_DIM, STATE_DIM, STATE_NAMES};
use wise_core::{Environment, HydroMethod, Model, FORCE_NAMES};

use crate::arrays;
use crate::error::{argument, IntoPy};

/// Many craft of one type, stepped together in parallel (see the `wise_gym` docs).
#[pyclass(module = "wise_gym._core", name = "Simulator")]
pub struct Simulator {
    engine: BatchEngine,
    craft: String,
    hydro: HydroMethod,
    requested_threads: Option<usize>,
    /// The preallocated (N, S) state array handed to Python; updated in place.
    state: Py<PyArray2<f64>>,
}

fn positive(name: &str, v: i64) -> PyResult<usize> {
    if v < 1 {
        return Err(argument(name, format!("must be at least 1, got {v}")));
    }
    Ok(v as usize)
}

fn to_controls(flat: &[f64]) -> Vec<Controls> {
    flat.chunks_exact(CONTROL_DIM)
        .map(|c| Controls::new(c[0], c[1]))
        .collect()
}

impl Simulator {
    /// Copy the engine's states into the Python-visible buffer.
    fn publish(&self, py: Python<'_>) -> PyResult<()> {
        // The buffer is read-only to Python (writing to it would not change the craft):
        // lift the flag for the copy, then set it again.
        let arr = self.state.bind(py);
        arr.getattr("flags")?.setattr("writeable", true)?;
        let copied = arr
            .readwrite()
            .as_slice_mut()
            .map(|out| self.engine.copy_states_to(out))
            .map_err(|e| argument("state", e.to_string()));
        arr.getattr("flags")?.setattr("writeable", false)?;
        copied
    }
}

#[pymethods]
impl Simulator {
    #[new]
    #[pyo3(signature = (craft = "wise18", num_craft = 1, hydro = "planing", dt = 0.025, substeps = 2, num_threads = None, seed = 0))]
    fn new(
        py: Python<'_>,
        craft: &str,
        num_craft: i64,
        hydro: &str,
        dt: f64,
        substeps: i64,
        num_threads: Option<i64>,
        seed: i128,
    ) -> PyResult<Self> {
        let seed = u64::try_from(seed).map_err(|_| argument("seed", format!("must be in [0, 2**64), got {seed}")))?;
        let num_craft = positive("num_craft", num_craft)?;
        let substeps = positive("substeps", substeps)?;
        let num_threads = num_threads.map(|t| positive("num_threads", t)).transpose()?;
        let method: HydroMethod = hydro.parse().py()?;
        let name = craft.to_string();
        let engine = py
            .detach(|| -> wise_core::Result<BatchEngine> {
                let model = Model::new(crate::crafts::load(&name)?, Environment::default(), method);
                BatchEngine::new(
                    model,
                    BatchConfig {
                        num_craft,
                        dt,
                        substeps,
                        num_threads,
                        seed,
                    },
                )
            })
            .py()?;
        let state = PyArray2::<f64>::zeros(py, [num_craft, STATE_DIM], false).unbind();
        let sim = Simulator {
            engine,
            craft: craft.to_string(),
            hydro: method,
            requested_threads: num_threads,
            state,
        };
        sim.publish(py)?;
        Ok(sim)
    }

    /// Number of craft.
    #[getter]
    fn num_craft(&self) -> usize {
        self.engine.len()
    }

    /// Physics step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.engine.config().dt
    }

    /// Physics steps per control step.
    #[getter]
    fn substeps(&self) -> usize {
        self.engine.config().substeps
    }

    /// Control step dt × substeps, s.
    #[getter]
    fn control_dt(&self) -> f64 {
        self.engine.control_dt()
    }

    /// Worker threads of the engine's pool.
    #[getter]
    fn num_threads(&self) -> usize {
        self.engine.num_threads()
    }

    /// Seed of the per-craft random streams.
    #[getter]
    fn seed(&self) -> u64 {
        self.engine.config().seed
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

    /// Names of the force columns.
    #[getter]
    fn force_names(&self) -> Vec<&'static str> {
        FORCE_NAMES.to_vec()
    }

    /// The (N, S) float64 state array, updated in place by every step and reset.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.state.bind(py).clone()
    }

    /// (N,) bool: craft held because their state turned non-finite.
    #[getter]
    fn faulted<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        self.engine.faulted().to_pyarray(py)
    }

    /// Static float (height m, pitch rad) of the craft.
    #[getter]
    fn static_float(&self) -> (f64, f64) {
        let f = self.engine.model().craft.static_float;
        (f.height, f.pitch)
    }

    /// Reset craft: to `state` rows (N, S) if given, else to sampled starts; only those
    /// selected by `mask` (N,) bool, if given. Returns `state`.
    #[pyo3(signature = (state = None, mask = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        state: Option<&Bound<'py, PyAny>>,
        mask: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.engine.len();
        let mask = mask.map(|m| arrays::mask(m, "mask", n)).transpose()?;
        match state {
            Some(s) => {
                let rows = arrays::matrix(s, "state", Some(n), STATE_DIM)?;
                let flat = rows.as_slice().map_err(|e| argument("state", e.to_string()))?;
                self.engine.reset_to(flat, mask.as_deref()).py()?;
            }
            None => self.engine.reset_sampled(mask.as_deref()).py()?,
        }
        self.publish(py)?;
        Ok(self.state(py))
    }

    /// Restart every craft's random stream from `seed` (stream i for craft i).
    fn reseed(&mut self, seed: i128) -> PyResult<()> {
        let seed = u64::try_from(seed).map_err(|_| argument("seed", format!("must be in [0, 2**64), got {seed}")))?;
        self.engine.reseed(seed);
        Ok(())
    }

    /// One control step: `controls` (N, 2) = throttle command in [0, 1], elevator command
    /// in rad. Returns `state`. The GIL is released while the craft are stepped.
    fn step<'py>(&mut self, py: Python<'py>, controls: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.engine.len();
        let controls = {
            // Copy the commands out and release the borrow: they may be a view of `state`.
            let c = arrays::matrix(controls, "controls", Some(n), CONTROL_DIM)?;
            to_controls(c.as_slice().map_err(|e| argument("controls", e.to_string()))?)
        };
        let engine = &mut self.engine;
        py.detach(|| engine.step(&controls)).py()?;
        self.publish(py)?;
        Ok(self.state(py))
    }

    /// Open-loop rollout: `controls` (T, N, 2) in, states (T + 1, N, S) out, the first
    /// being the current ones; the simulator ends at the last.
    fn rollout<'py>(&mut self, py: Python<'py>, controls: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let n = self.engine.len();
        let (controls, steps) = {
            let c = arrays::tensor3(controls, "controls", n, CONTROL_DIM)?;
            let steps = c.shape()[0];
            (
                to_controls(c.as_slice().map_err(|e| argument("controls", e.to_string()))?),
                steps,
            )
        };
        let engine = &mut self.engine;
        let out = py.detach(|| engine.rollout(&controls, steps)).py()?;
        self.publish(py)?;
        let flat: Vec<f64> = out.iter().flat_map(|s| s.iter().copied()).collect();
        PyArray1::from_vec(py, flat).reshape([steps + 1, n, STATE_DIM])
    }

    /// The force breakdown of every craft, (N, K) with columns `force_names`.
    fn forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let engine = &self.engine;
        let f = py.detach(|| engine.forces());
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
        let s = arrays::matrix(state, "state", None, STATE_DIM)?;
        let m = s.shape()[0];
        let c = arrays::matrix(controls, "controls", Some(m), CONTROL_DIM)?;
        let (sf, cf) = (
            s.as_slice().map_err(|e| argument("state", e.to_string()))?,
            c.as_slice().map_err(|e| argument("controls", e.to_string()))?,
        );
        let mut out = vec![0.0; m * STATE_DIM];
        let engine = &self.engine;
        py.detach(|| engine.derivatives(sf, cf, &mut out)).py()?;
        PyArray1::from_vec(py, out).reshape([m, STATE_DIM])
    }

    /// Level-flight trim at ground speed `speed` (m/s) with the CG at `height` (m):
    /// a dict with `state` (S,), `controls` (2,) and `residual`. Raises `NoTrimError`.
    fn trim<'py>(&self, py: Python<'py>, speed: f64, height: f64) -> PyResult<Bound<'py, PyDict>> {
        let model = self.engine.model().clone();
        let tp = py.detach(|| wise_core::trim::trim(&model, speed, height)).py()?;
        let d = PyDict::new(py);
        d.set_item("state", tp.state.as_slice().to_pyarray(py))?;
        d.set_item("controls", [tp.controls.throttle, tp.controls.elevator].to_pyarray(py))?;
        d.set_item("residual", tp.residual)?;
        Ok(d)
    }

    /// The Jacobians (A (S, S), B (S, 2)) of the dynamics at `state` (S,) under
    /// `controls` (2,), by central differences.
    fn linearize<'py>(
        &self,
        py: Python<'py>,
        state: &Bound<'py, PyAny>,
        controls: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let s = arrays::vector(state, "state", STATE_DIM)?;
        let c = arrays::vector(controls, "controls", CONTROL_DIM)?;
        if let Some(v) = s.iter().find(|v| !v.is_finite()) {
            return Err(argument("state", format!("must be finite, got {v}")));
        }
        if let Some(v) = c.iter().find(|v| !v.is_finite()) {
            return Err(argument("controls", format!("must be finite, got {v}")));
        }
        let l = linearize(
            self.engine.model(),
            &StateVector::from_column_slice(&s),
            &Controls::new(c[0], c[1]),
        );
        // nalgebra is column-major: transpose into numpy's row-major order.
        let a: Vec<f64> = l.a.transpose().iter().copied().collect();
        let b: Vec<f64> = l.b.transpose().iter().copied().collect();
        let a = PyArray1::from_vec(py, a).reshape([STATE_DIM, STATE_DIM])?;
        let b = PyArray1::from_vec(py, b).reshape([STATE_DIM, CONTROL_DIM])?;
        PyTuple::new(py, [a.into_any(), b.into_any()])
    }

    /// Pickle the configuration (not the native engine nor its states).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let s = slf.borrow();
        let args = (
            s.craft.clone(),
            s.engine.len(),
            s.hydro.name(),
            s.engine.config().dt,
            s.engine.config().substeps,
            s.requested_threads,
            s.engine.config().seed,
        );
        PyTuple::new(py, [slf.get_type().into_any(), args.into_pyobject(py)?.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "Simulator(craft={:?}, num_craft={}, hydro={:?}, dt={}, substeps={}, num_threads={})",
            self.craft,
            self.engine.len(),
            self.hydro.name(),
            self.engine.config().dt,
            self.engine.config().substeps,
            self.engine.num_threads()
        )
    }
}
